//! `rpfc sweep` (issue: parameter sweeps that scale out): the factorial
//! design run as child processes, the table, resume, retries, seeds, the
//! dry run, the Slurm and list files, `collect`, and bad options.
//!
//! Every test runs the real executable on a tiny script in its own folder:
//! it reads `a` and `b`, reports `prod = a*b` and the seed it got, and
//! fails when a == 2 and b == 20.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCRIPT: &str = r#"let a = param("a", 1);
let b = param("b", 10);
let seed = param("seed", 0);
report("prod", a * b);
report("seed_seen", seed);
if a == 2 && b == 20 { throw "a=2 and b=20 is the failing run"; }
"#;

/// The four folders of the 2×2 design, in design order.
const RUNS: [&str; 4] = ["a=1_b=10", "a=1_b=20", "a=2_b=10", "a=2_b=20"];

/// A fresh folder with the script `s.rhai` in it.
fn setup(tag: &str) -> PathBuf {
    let dir = common::temp_dir(tag);
    std::fs::write(dir.join("s.rhai"), SCRIPT).unwrap();
    dir
}

/// `rpfc sweep ARGS` run in `dir`.
fn sweep(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rpfc"))
        .current_dir(dir)
        .arg("sweep")
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The CSV at `path` as rows of cells (header first).
fn csv(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    r.records()
        .map(|rec| rec.unwrap().iter().map(str::to_string).collect())
        .collect()
}

/// The cell of `row` in column `col` of a table with `header`.
fn cell<'a>(header: &[String], row: &'a [String], col: &str) -> &'a str {
    let i = header
        .iter()
        .position(|h| h == col)
        .unwrap_or_else(|| panic!("no column {col} in {header:?}"));
    &row[i]
}

/// The 2×2 sweep of the issue, into `dir/out`.
fn two_by_two(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "s.rhai", "--grid", "a=1,2", "--grid", "b=10,20", "--out", "out", "--jobs", "2",
    ];
    args.extend(extra);
    sweep(dir, &args)
}

/// Each run's `sweep.json` text and modification time.
fn records(dir: &Path) -> Vec<(String, std::time::SystemTime)> {
    RUNS.iter()
        .map(|r| {
            let p = dir.join("out").join(r).join("sweep.json");
            let t = std::fs::metadata(&p).unwrap().modified().unwrap();
            (std::fs::read_to_string(&p).unwrap(), t)
        })
        .collect()
}

#[test]
fn a_two_by_two_sweep_with_one_failure_gives_four_rows() {
    let dir = setup("2x2");
    let o = two_by_two(&dir, &[]);
    let err = text(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(1),
        "a failed run fails the sweep\n{err}"
    );
    // The failure is named with its folder and stderr file, with the error.
    assert!(err.contains("failed: a=2_b=20 (exit 1)"), "{err}");
    assert!(err.contains("a=2_b=20/stderr.txt"), "{err}");
    assert!(err.contains("the failing run"), "{err}");
    let out = text(&o.stdout);
    assert!(
        out.contains("4 runs: 3 ok, 1 failed, 0 missing; 4 ran now, 0 skipped"),
        "{out}"
    );
    let t = csv(&dir.join("out/sweep.csv"));
    let h = &t[0];
    assert_eq!(
        h[..7],
        [
            "run",
            "a",
            "b",
            "seed",
            "status",
            "exit_code",
            "wall_time_s"
        ]
        .map(String::from)
    );
    assert_eq!(h[7..], ["prod", "seed_seen"].map(String::from));
    assert_eq!(t.len(), 5, "{t:?}");
    for (row, name) in t[1..].iter().zip(RUNS) {
        assert_eq!(row[0], name);
        let (a, b): (i64, i64) = (
            cell(h, row, "a").parse().unwrap(),
            cell(h, row, "b").parse().unwrap(),
        );
        assert_eq!(cell(h, row, "seed"), "");
        assert_eq!(cell(h, row, "prod"), (a * b).to_string());
        assert!(cell(h, row, "wall_time_s")
            .parse::<f64>()
            .is_ok_and(|w| w > 0.0));
        let failing = a == 2 && b == 20;
        assert_eq!(
            cell(h, row, "status"),
            if failing { "failed" } else { "ok" }
        );
        assert_eq!(cell(h, row, "exit_code"), if failing { "1" } else { "0" });
        // Each run in its own folder with its output and records.
        let run = dir.join("out").join(name);
        for f in ["run.json", "sweep.json", "stdout.txt", "stderr.txt"] {
            assert!(run.join(f).is_file(), "{name}/{f}");
        }
    }
    // The records say what ran.
    let rec: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out/a=2_b=20/sweep.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(rec["status"], "failed");
    assert_eq!(rec["exit_code"], 1);
    let cmd = rec["command_line"].as_str().unwrap();
    assert!(
        cmd.contains("s.rhai --set a=2 --set b=20 --out out/a=2_b=20 --quiet --threads 1"),
        "{cmd}"
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/a=1_b=20/run.json")).unwrap())
            .unwrap();
    assert_eq!(run["params"]["a"], 1);
    assert_eq!(run["params"]["b"], 20);
    assert!(dir.join("out/design.json").is_file());
}

#[test]
fn a_resumed_sweep_runs_nothing_twice() {
    let dir = setup("resume");
    two_by_two(&dir, &[]);
    let before = records(&dir);
    let o = two_by_two(&dir, &[]);
    assert_eq!(o.status.code(), Some(1), "the failed run is still failed");
    let out = text(&o.stdout);
    assert!(out.contains("0 ran now, 4 skipped"), "{out}");
    assert_eq!(records(&dir), before, "a finished run was run again");
    // A run killed part-way (no sweep.json) runs again, alone.
    std::fs::remove_file(dir.join("out/a=1_b=20/sweep.json")).unwrap();
    let o = two_by_two(&dir, &[]);
    let out = text(&o.stdout);
    assert!(out.contains("1 ran now, 3 skipped"), "{out}");
    let after = records(&dir);
    for i in [0, 2, 3] {
        assert_eq!(after[i], before[i], "{} ran again", RUNS[i]);
    }
    let t = csv(&dir.join("out/sweep.csv"));
    assert_eq!(t.len(), 5);
    assert_eq!(cell(&t[0], &t[2], "status"), "ok");
    assert_eq!(cell(&t[0], &t[2], "prod"), "20");
    // Other fixed values in the same folder are refused, not mixed in.
    let o = two_by_two(&dir, &["--set", "mu=0.3"]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("--out") && err.contains("other values"),
        "{err}"
    );
    assert_eq!(records(&dir), after);
}

#[test]
fn retry_failed_reruns_only_the_failed_run() {
    let dir = setup("retry");
    two_by_two(&dir, &[]);
    let before = records(&dir);
    let o = two_by_two(&dir, &["--retry-failed"]);
    assert_eq!(o.status.code(), Some(1));
    let out = text(&o.stdout);
    assert!(out.contains("1 ran now, 3 skipped"), "{out}");
    let after = records(&dir);
    assert_eq!(after[..3], before[..3], "an ok run was rerun");
    assert_ne!(after[3], before[3], "the failed run was not rerun");
}

#[test]
fn seeds_double_the_rows_and_reach_the_script() {
    let dir = setup("seeds");
    let o = sweep(
        &dir,
        &["s.rhai", "--grid", "a=1,3", "--set", "b=5", "--seeds", "2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    // The default folder: out/<script stem>-sweep.
    let t = csv(&dir.join("out/s-sweep/sweep.csv"));
    let h = &t[0];
    assert_eq!(
        h[..3],
        ["run", "a", "seed"].map(String::from),
        "b is fixed, not a column"
    );
    let got: Vec<(&str, &str, &str, &str)> = t[1..]
        .iter()
        .map(|r| {
            (
                r[0].as_str(),
                cell(h, r, "seed"),
                cell(h, r, "seed_seen"),
                cell(h, r, "prod"),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            ("a=1_seed=1", "1", "1", "5"),
            ("a=1_seed=2", "2", "2", "5"),
            ("a=3_seed=1", "1", "1", "15"),
            ("a=3_seed=2", "2", "2", "15"),
        ]
    );
}

#[test]
fn a_dry_run_prints_the_command_lines_and_runs_nothing() {
    let dir = setup("dry");
    let o = two_by_two(&dir, &["--dry-run", "--threads", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    for (l, r) in lines.iter().zip(RUNS) {
        let (a, b) = r.split_once('_').unwrap();
        assert!(
            l.contains(&format!(
                "s.rhai --set {a} --set {b} --out out/{r} --quiet --threads 3"
            )),
            "{l}"
        );
    }
    assert!(!dir.join("out").exists(), "a dry run wrote something");
}

/// Whether bash can be run (the array files are bash).
fn have_bash() -> bool {
    Command::new("bash")
        .arg("-c")
        .arg("true")
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn the_slurm_file_passes_bash_n_names_every_run_and_runs() {
    let dir = setup("slurm");
    // A fixed value that needs quoting reaches the script verbatim.
    let note = r#"it's "quoted" $HOME"#;
    let set = format!("note={note}");
    let o = two_by_two(&dir, &["--set", &set, "--array", "slurm", "job.sh"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let job = std::fs::read_to_string(dir.join("job.sh")).unwrap();
    assert!(job.starts_with("#!/bin/bash\n"));
    assert!(
        job.contains("\n#SBATCH --array=0-3%2\n"),
        "--jobs 2 throttles:\n{job}"
    );
    for r in RUNS {
        assert!(job.contains(&format!("out/{r}")), "{r} missing:\n{job}");
    }
    // Nothing ran; the design is there for collect.
    assert!(dir.join("out/design.json").is_file());
    assert!(!dir.join("out").join(RUNS[0]).exists());
    if !have_bash() {
        eprintln!("bash not found: bash -n and the tasks of job.sh are not checked");
        return;
    }
    let st = Command::new("bash")
        .arg("-n")
        .arg(dir.join("job.sh"))
        .status()
        .unwrap();
    assert!(st.success(), "bash -n job.sh failed");
    // Each array task, as Slurm would start it.
    for i in 0..4 {
        let st = Command::new("bash")
            .arg("job.sh")
            .current_dir(&dir)
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("RPFC", env!("CARGO_BIN_EXE_rpfc"))
            .status()
            .unwrap();
        assert_eq!(st.code(), Some(if i == 3 { 1 } else { 0 }), "task {i}");
    }
    for (i, r) in RUNS.iter().enumerate() {
        let code = std::fs::read_to_string(dir.join("out").join(r).join("exit_code")).unwrap();
        assert_eq!(code.trim(), if i == 3 { "1" } else { "0" });
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/a=1_b=10/run.json")).unwrap())
            .unwrap();
    assert_eq!(run["params_unread"]["note"], note);
    // Submitted again, a finished task is skipped.
    let t0 = std::fs::metadata(dir.join("out/a=1_b=10/run.json"))
        .unwrap()
        .modified()
        .unwrap();
    let o = Command::new("bash")
        .arg("job.sh")
        .current_dir(&dir)
        .env("SLURM_ARRAY_TASK_ID", "0")
        .env("RPFC", env!("CARGO_BIN_EXE_rpfc"))
        .output()
        .unwrap();
    assert!(text(&o.stdout).contains("skipped"));
    let t1 = std::fs::metadata(dir.join("out/a=1_b=10/run.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(t0, t1);
    // collect builds the table from the tasks' folders.
    let o = sweep(&dir, &["collect", "out"]);
    assert_eq!(o.status.code(), Some(1), "one run failed");
    assert!(text(&o.stdout).contains("4 runs: 3 ok, 1 failed, 0 missing"));
    let t = csv(&dir.join("out/sweep.csv"));
    assert_eq!(t.len(), 5);
    let statuses: Vec<&str> = t[1..].iter().map(|r| cell(&t[0], r, "status")).collect();
    assert_eq!(statuses, ["ok", "ok", "ok", "failed"]);
    assert_eq!(cell(&t[0], &t[3], "prod"), "20");
    // A local sweep on the same folder takes the tasks as finished.
    let o = two_by_two(&dir, &["--set", &set]);
    assert!(
        text(&o.stdout).contains("0 ran now, 4 skipped"),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn the_list_file_has_a_line_per_run_and_runs() {
    let dir = setup("list");
    let o = sweep(
        &dir,
        &[
            "s.rhai",
            "--grid",
            "a=1,2",
            "--grid",
            "b=10,20",
            "--seeds",
            "2",
            "--out",
            "out",
            "--array",
            "list",
            "tasks.txt",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let list = std::fs::read_to_string(dir.join("tasks.txt")).unwrap();
    let lines: Vec<&str> = list.lines().collect();
    assert_eq!(lines.len(), 8, "{list}");
    for r in RUNS {
        for s in 1..=2 {
            let name = format!("{r}_seed={s}");
            assert_eq!(
                lines
                    .iter()
                    .filter(|l| l.contains(&format!("out/{name} ")))
                    .count(),
                1,
                "{name}"
            );
        }
    }
    if !have_bash() {
        eprintln!("bash not found: the lines of tasks.txt are not run");
        return;
    }
    let st = Command::new("bash")
        .arg("tasks.txt")
        .current_dir(&dir)
        .env("RPFC", env!("CARGO_BIN_EXE_rpfc"))
        .status()
        .unwrap();
    assert!(st.success());
    let o = sweep(&dir, &["collect", "out"]);
    assert!(
        text(&o.stdout).contains("8 runs: 6 ok, 2 failed, 0 missing"),
        "{}",
        text(&o.stdout)
    );
    let t = csv(&dir.join("out/sweep.csv"));
    assert_eq!(t[8][0], "a=2_b=20_seed=2");
    assert_eq!(cell(&t[0], &t[8], "seed_seen"), "2");
    assert_eq!(cell(&t[0], &t[8], "status"), "failed");
}

#[test]
fn collect_rebuilds_the_same_table_from_the_folders() {
    let dir = setup("collect");
    two_by_two(&dir, &[]);
    let table = dir.join("out/sweep.csv");
    let first = std::fs::read_to_string(&table).unwrap();
    std::fs::remove_file(&table).unwrap();
    let o = sweep(&dir, &["collect", "out"]);
    assert_eq!(o.status.code(), Some(1), "one run failed");
    assert_eq!(std::fs::read_to_string(&table).unwrap(), first);
    // Without design.json, from the runs' records alone.
    std::fs::remove_file(dir.join("out/design.json")).unwrap();
    std::fs::remove_file(&table).unwrap();
    sweep(&dir, &["collect", "out"]);
    assert_eq!(std::fs::read_to_string(&table).unwrap(), first);
    // A run that never ran is missing, with empty cells.
    std::fs::remove_dir_all(dir.join("out/a=1_b=10")).unwrap();
    let o = sweep(&dir, &["collect", "out"]);
    assert!(
        text(&o.stdout).contains("3 runs: 2 ok, 1 failed"),
        "no design: only the folders"
    );
    let o = sweep(&dir, &["collect", "nowhere"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_options_exit_2_naming_the_option() {
    let dir = setup("bad");
    let cases: &[(&[&str], &str)] = &[
        (&["nope.rhai", "--grid", "a=1,2"], "nope.rhai"),
        (&["s.rhai", "--grid", "a"], "--grid"),
        (&["s.rhai", "--grid", "a="], "--grid"),
        (&["s.rhai", "--grid", "a=1,,2"], "--grid"),
        (
            &["s.rhai", "--grid", "a=1", "--grid", "a=2"],
            "'a' is given twice",
        ),
        (
            &["s.rhai", "--grid", "a=1", "--set", "a=2"],
            "'a' is given twice",
        ),
        (&["s.rhai", "--set", "b"], "--set"),
        (&["s.rhai", "--seeds", "0"], "--seeds"),
        (&["s.rhai", "--seeds", "2", "--grid", "seed=1,2"], "--seeds"),
        (&["s.rhai", "--jobs", "0"], "--jobs"),
        (&["s.rhai", "--threads", "0"], "--threads"),
        (&["s.rhai", "--jobs", "many"], "--jobs"),
        (&["s.rhai", "--array", "pbs", "x.sh"], "'pbs'"),
        (&["--grid", "a=1", "s.rhai"], "'s.rhai'"),
        (&[], "FILE"),
    ];
    for (args, needle) in cases {
        let o = sweep(&dir, args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: '{needle}' not in: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(!dir.join("out").exists(), "a refused sweep wrote something");
    assert!(!dir.join("x.sh").exists());
    // --help describes every option.
    let o = sweep(&dir, &["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let help = text(&o.stdout);
    for opt in [
        "--grid",
        "--set",
        "--seeds",
        "--jobs",
        "--threads",
        "--out",
        "--dry-run",
        "--array",
        "--retry-failed",
        "collect",
    ] {
        assert!(help.contains(opt), "--help lacks {opt}");
    }
}

#[test]
fn plain_runs_are_unchanged_by_the_sweep_dispatch() {
    let dir = setup("plain");
    let o = Command::new(env!("CARGO_BIN_EXE_rpfc"))
        .current_dir(&dir)
        .args(["s.rhai", "--set", "a=3", "--out", "one"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("report: prod = 30"));
    let o = Command::new(env!("CARGO_BIN_EXE_rpfc"))
        .current_dir(&dir)
        .args(["run", "s.rhai", "--quiet", "--set", "a=2", "--set", "b=20"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    // `sweep` after rpfc's own options is pointed to its place.
    let o = Command::new(env!("CARGO_BIN_EXE_rpfc"))
        .current_dir(&dir)
        .args(["--quiet", "sweep", "s.rhai"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("'sweep' goes first"));
}
