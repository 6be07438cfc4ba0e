//! A design written out for a scheduler: a Slurm job-array script or a
//! plain task list, with the same run folders as a local sweep, and the
//! shell quoting they need.
//!
//! Paths in these files are the ones the sweep was given (the script and
//! `--out`, relative or absolute as written): submit or run them from the
//! folder `rpfc sweep` ran in. The rpfc executable is `$RPFC`, `rpfc` on
//! the PATH when unset, since the cluster's copy is rarely at the same
//! place as this one.

use super::collect::EXIT_CODE_FILE;
use super::design::{sanitize, Design};
use super::SweepError;
use std::path::Path;

/// The formats of `--array`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A bash script for `sbatch`: one array task per run.
    Slurm,
    /// One shell command line per run (for GNU parallel, xargs, a task farm).
    List,
}

impl Format {
    /// The known format names, as `--array` takes them.
    pub const NAMES: &'static [&'static str] = &["slurm", "list"];

    /// The format named `s`; a usage error naming it otherwise.
    pub fn parse(s: &str) -> Result<Format, SweepError> {
        match s {
            "slurm" => Ok(Format::Slurm),
            "list" => Ok(Format::List),
            _ => Err(SweepError::usage(format!(
                "--array: unknown format '{s}' (known: {})",
                Format::NAMES.join(", ")
            ))),
        }
    }
}

/// `s` as one shell word (POSIX sh, bash): as it is when it holds only
/// characters no shell treats specially, else in single quotes, with each
/// `'` written `'\''`.
pub fn quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars().all(|c| {
            c.is_ascii_alphanumeric()
                || matches!(c, '_' | '-' | '.' | '/' | '=' | ':' | ',' | '+' | '@' | '%')
        });
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Words quoted and joined into a command line.
pub fn command_line<S: AsRef<str>>(words: &[S]) -> String {
    words
        .iter()
        .map(|w| quote(w.as_ref()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The threads of each task in the files: `--threads`, else 1 (a task
/// list or an array usually runs one task per core).
fn task_threads(threads: Option<usize>) -> usize {
    threads.unwrap_or(1)
}

/// The Slurm job-array script of a design: `#SBATCH --array=0-(n-1)`
/// (`%jobs` when `--jobs` is given), a bash array `DIRS` of the run
/// folders and `RUNS` of their command lines; task i runs `RUNS[i]` with
/// its output in `DIRS[i]/stdout.txt` and `stderr.txt` and writes its exit
/// status to `DIRS[i]/exit_code`. A task whose folder already has an
/// `exit_code` is skipped (resubmitting resumes), unless it failed and
/// `RPFC_RETRY_FAILED=1`.
pub fn slurm(design: &Design, jobs: Option<usize>, threads: Option<usize>) -> String {
    let n = design.runs.len();
    let stem = Path::new(&design.script)
        .file_stem()
        .map(|s| sanitize(&s.to_string_lossy()))
        .unwrap_or_else(|| "run".into());
    let throttle = jobs.map(|j| format!("%{j}")).unwrap_or_default();
    let log = Path::new(&design.out).join("slurm-%A_%a.out");
    let mut s = String::new();
    s.push_str("#!/bin/bash\n");
    s.push_str(&format!(
        "# rpfc sweep: {n} runs of {} as a Slurm job array, made by rpfc {}.\n",
        design.script,
        env!("CARGO_PKG_VERSION")
    ));
    for (name, values) in &design.grid {
        s.push_str(&format!("#   --grid {name}={}\n", values.join(",")));
    }
    for (name, value) in &design.fixed {
        s.push_str(&format!("#   --set {name}={value}\n"));
    }
    if let Some(k) = design.seeds {
        s.push_str(&format!("#   --seeds {k}\n"));
    }
    s.push_str(&format!(
        "#\n\
         # Submit from the folder rpfc sweep ran in (paths are relative to it):\n\
         #   sbatch FILE          (RPFC=/path/to/rpfc sbatch FILE if rpfc is not on the PATH)\n\
         # Task i runs RUNS[i] into DIRS[i] (stdout.txt, stderr.txt, run.json, exit_code).\n\
         # Submitted again, tasks whose folder has an exit_code are skipped; with\n\
         # RPFC_RETRY_FAILED=1 the failed ones run again. Afterwards:\n\
         #   rpfc sweep collect {}\n",
        quote(&design.out)
    ));
    s.push_str(&format!("#SBATCH --job-name=rpfc-{stem}\n"));
    s.push_str(&format!(
        "#SBATCH --array=0-{}{throttle}\n",
        n.saturating_sub(1)
    ));
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str(&format!(
        "#SBATCH --cpus-per-task={}\n",
        task_threads(threads)
    ));
    s.push_str(&format!("#SBATCH --output={}\n\n", log.to_string_lossy()));
    s.push_str("cd \"${SLURM_SUBMIT_DIR:-.}\" || exit 1\n");
    s.push_str("RPFC=\"${RPFC:-rpfc}\"\n");
    s.push_str(&format!(
        "THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"\n\n",
        task_threads(threads)
    ));
    s.push_str("DIRS=(\n");
    for r in &design.runs {
        s.push_str(&format!(
            "  {}\n",
            quote(&r.dir(&design.out).to_string_lossy())
        ));
    }
    s.push_str(")\n\n");
    // Each element is a command line for `eval`: `"$RPFC"` and `"$THREADS"`
    // are expanded when the task runs, the arguments are quoted words.
    s.push_str("RUNS=(\n");
    for r in &design.runs {
        let mut args = r.args(design, "");
        args.pop();
        let line = format!("\"$RPFC\" {} \"$THREADS\"", command_line(&args));
        s.push_str(&format!("  {}\n", quote(&line)));
    }
    s.push_str(")\n\n");
    s.push_str(&format!(
        r#"i="${{SLURM_ARRAY_TASK_ID:?not set: submit this script with sbatch}}"
dir="${{DIRS[$i]:?no run $i in this array}}"
if [ -e "$dir/{ec}" ]; then
  prev="$(cat "$dir/{ec}")"
  if [ "$prev" = 0 ] || [ "${{RPFC_RETRY_FAILED:-0}}" != 1 ]; then
    echo "rpfc sweep: $dir finished before (exit $prev); skipped"
    exit 0
  fi
fi
mkdir -p "$dir" || exit 1
rm -f "$dir/{ec}" "$dir/run.json"
eval "${{RUNS[$i]}}" >"$dir/stdout.txt" 2>"$dir/stderr.txt"
code=$?
echo "$code" >"$dir/{ec}"
exit "$code"
"#,
        ec = EXIT_CODE_FILE
    ));
    s
}

/// The task list of a design: per run one shell command line that skips
/// the run if its folder has an `exit_code`, else runs it with its output
/// in the folder and writes its exit status to `exit_code`, so that
/// `parallel -j N < FILE` (or `bash FILE`) resumes as a local sweep does.
pub fn list(design: &Design, threads: Option<usize>) -> String {
    let mut s = String::new();
    for r in &design.runs {
        let dir = r.dir(&design.out).to_string_lossy().into_owned();
        let q = |f: &str| quote(&Path::new(&dir).join(f).to_string_lossy());
        let args = r.args(design, &task_threads(threads).to_string());
        s.push_str(&format!(
            "test -e {ec} || {{ mkdir -p {d} && \"${{RPFC:-rpfc}}\" {cmd} >{out} 2>{err}; echo $? >{ec}; }}\n",
            ec = q(EXIT_CODE_FILE),
            d = quote(&dir),
            cmd = command_line(&args),
            out = q("stdout.txt"),
            err = q("stderr.txt"),
        ));
    }
    s
}

/// Writes the design's `format` file to `file` and `design.json` into the
/// sweep's folder (which Slurm's log goes to, so it must exist before the
/// job starts); prints what to do next.
pub fn write(
    design: &Design,
    format: Format,
    file: &Path,
    jobs: Option<usize>,
    threads: Option<usize>,
) -> Result<(), SweepError> {
    let text = match format {
        Format::Slurm => slurm(design, jobs, threads),
        Format::List => list(design, threads),
    };
    design.write()?;
    std::fs::write(file, text)
        .map_err(|e| SweepError::io(format!("--array: cannot write '{}': {e}", file.display())))?;
    let next = match format {
        Format::Slurm => format!("sbatch {}", quote(&file.to_string_lossy())),
        Format::List => format!("parallel -j N < {}", quote(&file.to_string_lossy())),
    };
    super::say(&format!(
        "rpfc sweep: {} written to {} (run from this folder: {next}; then rpfc sweep collect {})",
        super::runs(design.runs.len()),
        file.display(),
        quote(&design.out)
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_keeps_plain_words_and_protects_the_rest() {
        assert_eq!(quote("a=-30"), "a=-30");
        assert_eq!(quote("out/x_y"), "out/x_y");
        assert_eq!(quote(""), "''");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote("$HOME"), "'$HOME'");
        assert_eq!(quote("~x"), "'~x'");
    }
}
