#!/usr/bin/env bash
# Side-by-side peer benchmark: rpfc and LAMMPS on the same bed2d scene
# (docs/peer-benchmark.md), run alternately, REPEATS times each, with 1
# and 2 threads (rpfc) / MPI ranks (LAMMPS).
#
#   benches/peer/run.sh [--rpfc-only] N       N a positive multiple of 10000
#
# Prints particle-steps/s of every run, the median and spread (min-max) of
# each code and thread count, and, on its last line, the ratio of the
# medians rpfc/LAMMPS. N >= 1000000 runs rpfc alone. A failed run prints
# why, no ratio is printed from it, and the script exits non-zero.
#
# Needs: cargo (builds rpfc in release), python3 (tiles the bed), and for
# the comparison LAMMPS with MPI: Debian's packages, `apt-get install lammps
# openmpi-bin` (the binary is `lmp`). Installs nothing itself.
# Knobs: REPEATS [3], THREADS ["1 2"], CYCLES [2000], RELAX [1000],
# WORK [target/peer], LMP [lmp], MPIRUN [mpirun].
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
RPFC_ONLY=0
if [[ "${1:-}" == "--rpfc-only" ]]; then RPFC_ONLY=1; shift; fi
N="${1:-}"
if ! [[ "$N" =~ ^[0-9]+$ ]] || (( N <= 0 || N % 10000 != 0 )); then
  echo "usage: benches/peer/run.sh [--rpfc-only] N   (N a positive multiple of 10000, got '${N}')" >&2
  exit 2
fi
REPEATS="${REPEATS:-3}"; THREADS="${THREADS:-1 2}"; CYCLES="${CYCLES:-2000}"; RELAX="${RELAX:-1000}"
WORK="${WORK:-$ROOT/target/peer}"; LMP="${LMP:-lmp}"; MPIRUN="${MPIRUN:-mpirun}"
K=$(( N / 10000 ))
(( N >= 1000000 )) && RPFC_ONLY=1
BASE="$ROOT/benches/data/settled-base-n10000.xyr"
[[ -s "$BASE" ]] || { echo "the base bed $BASE is missing" >&2; exit 2; }
if (( ! RPFC_ONLY )) && ! command -v "$LMP" >/dev/null 2>&1; then
  echo "LAMMPS ('$LMP') not found. Install it with: apt-get install lammps openmpi-bin" >&2
  echo "(or run rpfc alone: benches/peer/run.sh --rpfc-only $N)" >&2
  exit 2
fi
command -v python3 >/dev/null 2>&1 || { echo "python3 is needed to tile the bed" >&2; exit 2; }
mkdir -p "$WORK" || exit 2
BED="$WORK/bed-$N.xyr"
python3 "$HERE/bedtool.py" tile "$BASE" "$K" > "$BED" || { echo "tiling the bed failed" >&2; exit 2; }
if (( ! RPFC_ONLY )); then
  python3 "$HERE/bedtool.py" lammps "$BED" "$K" > "$WORK/bed-$N.data" || { echo "writing the LAMMPS data failed" >&2; exit 2; }
fi
(cd "$ROOT" && cargo build --release --quiet) || { echo "building rpfc failed" >&2; exit 2; }
RPFC="$ROOT/target/release/rpfc"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
FAILED=0

run_rpfc() {  # threads -> particle-steps/s on stdout, or nothing
  local out
  out=$("$RPFC" "$HERE/bed2d.rhai" --threads "$1" --set file="$BED" --set tiles="$K" \
        --set cycles="$CYCLES" --set relax="$RELAX" 2>&1) || { echo "rpfc failed ($1 threads): $(tail -3 <<<"$out")" >&2; return 1; }
  awk '/^particle-steps\/s: /{v=$2} END{if (v == "") exit 1; print v}' <<<"$out" \
    || { echo "rpfc printed no particle-steps/s ($1 threads)" >&2; return 1; }
}

run_lammps() {  # ranks -> particle-steps/s on stdout, or nothing
  local log="$WORK/lammps-$N-np$1.log" cmd=("$LMP")
  (( $1 > 1 )) && cmd=("$MPIRUN" -np "$1" "$LMP")
  (cd "$WORK" && "${cmd[@]}" -in "$HERE/lammps/bed2d.in" -var data "bed-$N.data" \
      -var nrelax "$RELAX" -var nbench "$CYCLES" -log "$log" -screen none) >/dev/null 2>&1 \
    || { echo "LAMMPS failed ($1 ranks), see $log" >&2; return 1; }
  awk -v n="$N" -v s="$CYCLES" '/^Loop time/{k++; if (k == 2) t=$4} END{if (t == "" || t <= 0) exit 1; printf "%.6g\n", n*s/t}' "$log" \
    || { echo "LAMMPS wrote no timed loop ($1 ranks), see $log" >&2; return 1; }
}

stats() {  # values... -> "median min max"
  python3 -c 'import sys,statistics as s; v=[float(x) for x in sys.argv[1:]]; print("%.4g %.4g %.4g" % (s.median(v), min(v), max(v)))' "$@"
}

echo "peer bed2d: N = $N ($K base cells), $CYCLES timed cycles after $RELAX, $REPEATS runs each, alternating"
echo "machine: $(getconf _NPROCESSORS_ONLN) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
SUMMARY=()
for t in $THREADS; do
  R=(); L=()
  for ((k = 1; k <= REPEATS; k++)); do
    if (( ! RPFC_ONLY )); then
      if v=$(run_lammps "$t"); then L+=("$v"); echo "  LAMMPS $t rank(s)   run $k: $v"; else FAILED=1; fi
    fi
    if v=$(run_rpfc "$t"); then R+=("$v"); echo "  rpfc   $t thread(s) run $k: $v"; else FAILED=1; fi
  done
  if (( ${#R[@]} == REPEATS )); then
    read -r rm rlo rhi < <(stats "${R[@]}")
    echo "rpfc   $t thread(s): median $rm particle-steps/s (spread $rlo-$rhi)"
  fi
  if (( ! RPFC_ONLY )) && (( ${#L[@]} == REPEATS )); then
    read -r lm llo lhi < <(stats "${L[@]}")
    echo "LAMMPS $t rank(s):   median $lm particle-steps/s (spread $llo-$lhi)"
  fi
  if (( ! RPFC_ONLY && ${#R[@]} == REPEATS && ${#L[@]} == REPEATS )); then
    SUMMARY+=("$t: $(python3 -c "print('%.2f' % ($rm / $lm))")")
  fi
done
if (( FAILED )); then
  echo "a run failed: no ratio printed" >&2
  exit 1
fi
if (( RPFC_ONLY )); then
  echo "rpfc alone: no ratio"
else
  echo "ratio rpfc/LAMMPS (threads: ratio of medians): ${SUMMARY[*]}"
fi
