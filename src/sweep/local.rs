//! A design run on this machine: each run a child process of this rpfc
//! executable, N at a time, with its output captured in its folder and
//! `sweep.json` written when it ends (which marks it finished, so a sweep
//! started again skips it). Ctrl-C stops launching runs and lets the
//! running ones be interrupted; the table is written either way.

use super::array::command_line;
use super::collect::{self, outcome, Counts, Status, EXIT_CODE_FILE, RUN_RECORD, SWEEP_RECORD};
use super::design::{write_atomic, Design, Run};
use super::{runs, say, tell, SweepError, EXIT_FAILED, EXIT_INTERRUPTED};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Set by Ctrl-C (through [`crate::platform::on_ctrl_c`]); the sweep's
/// loop takes it back, counting presses.
static STOP: AtomicBool = AtomicBool::new(false);

/// How often the loop looks at its children: short against a run's
/// seconds, long enough to cost nothing.
const POLL: Duration = Duration::from_millis(20);

/// How a local sweep runs.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Runs at the same time (default: cores / threads).
    pub jobs: Option<usize>,
    /// Threads of each run (default: max(1, cores / runs at a time)).
    pub threads: Option<usize>,
    /// Rerun the runs recorded as failed.
    pub retry_failed: bool,
    /// Print the command lines, run nothing.
    pub dry_run: bool,
}

/// Runs at a time and threads per run: `--jobs` defaults to one run per
/// core (independent processes scale better than the threads of one run),
/// `--threads` to the cores shared among the runs at a time, which are no
/// more than the runs to do (two runs on 16 cores get 8 threads each).
pub fn shares(
    cores: usize,
    jobs: Option<usize>,
    threads: Option<usize>,
    todo: usize,
) -> (usize, usize) {
    let cores = cores.max(1);
    let jobs = jobs.unwrap_or_else(|| (cores / threads.unwrap_or(1)).max(1));
    let at_once = jobs.min(todo).max(1);
    (jobs, threads.unwrap_or_else(|| (cores / at_once).max(1)))
}

/// A run in progress.
struct Running {
    /// Its index in the design.
    index: usize,
    child: Child,
    started: Instant,
}

/// Runs the design's unfinished runs (see the module doc); returns the
/// exit status: 0 when every run is ok, 1 when one failed, 130 when
/// interrupted.
pub fn run(design: &Design, opts: &Options) -> Result<u8, SweepError> {
    let exe = std::env::current_exe()
        .map_err(|e| SweepError::io(format!("cannot find the rpfc executable to run: {e}")))?;
    let mut todo = Vec::new();
    for (i, r) in design.runs.iter().enumerate() {
        let o = outcome(&r.dir(&design.out));
        if o.finished {
            same_values(design, r, o.record.as_ref())?;
            if !(opts.retry_failed && o.status == Status::Failed) {
                continue;
            }
        }
        todo.push(i);
    }
    let skipped = design.runs.len() - todo.len();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (jobs, threads) = shares(cores, opts.jobs, opts.threads, todo.len());
    let threads = threads.to_string();
    if opts.dry_run {
        let exe = exe.to_string_lossy().into_owned();
        for &i in &todo {
            let mut words = vec![exe.clone()];
            words.extend(design.runs[i].args(design, &threads));
            if !super::say(&command_line(&words)) {
                return Ok(0);
            }
        }
        tell(&format!(
            "rpfc sweep: dry run: {} to start ({jobs} at a time, --threads {threads} each), {skipped} skipped (finished before); nothing was run",
            runs(todo.len())
        ));
        return Ok(0);
    }
    design.write()?;
    // Without a handler Ctrl-C would end the sweep at once and leave the
    // children's records unwritten; a failure leaves it at that.
    let _ = crate::platform::on_ctrl_c(&STOP);
    let bar = progress_bar(todo.len() as u64);
    let mut next = 0;
    let mut running: Vec<Running> = Vec::new();
    let mut presses = 0;
    let mut failed_now = 0;
    loop {
        if STOP.swap(false, Ordering::Relaxed) {
            presses += 1;
            let msg = if presses == 1 {
                format!(
                    "rpfc sweep: Ctrl-C: starting no more runs; waiting for the {} running (Ctrl-C again kills them)",
                    running.len()
                )
            } else {
                for r in &mut running {
                    let _ = r.child.kill();
                }
                format!(
                    "rpfc sweep: Ctrl-C again: killing the {} running",
                    running.len()
                )
            };
            bar.suspend(|| tell(&msg));
        }
        while presses == 0 && running.len() < jobs && next < todo.len() {
            let index = todo[next];
            next += 1;
            match start(&exe, design, &design.runs[index], &threads) {
                Ok(child) => running.push(Running {
                    index,
                    child,
                    started: Instant::now(),
                }),
                Err(e) => {
                    let r = &design.runs[index];
                    let ended = Ended::Error(e.clone());
                    if let Err(w) = record(&exe, design, r, &threads, &ended, 0.0, false) {
                        bar.suspend(|| tell(&format!("rpfc sweep: {w}")));
                    }
                    failed_now += 1;
                    bar.suspend(|| tell(&format!("rpfc sweep: failed: {}: {e}", r.name)));
                    bar.inc(1);
                }
            }
        }
        let mut k = 0;
        while k < running.len() {
            let ended = match running[k].child.try_wait() {
                Ok(Some(st)) => Ended::Exited(st),
                Ok(None) => {
                    k += 1;
                    continue;
                }
                Err(e) => {
                    // Cannot watch it: stop it rather than lose track.
                    let _ = running[k].child.kill();
                    let _ = running[k].child.wait();
                    Ended::Error(e.to_string())
                }
            };
            let r = running.swap_remove(k);
            let run = &design.runs[r.index];
            let wall = r.started.elapsed().as_secs_f64();
            // A record that cannot be written leaves the run unfinished
            // (run again on resume); the other runs go on.
            let status = record(&exe, design, run, &threads, &ended, wall, presses > 0)
                .unwrap_or_else(|w| {
                    bar.suspend(|| tell(&format!("rpfc sweep: {w}")));
                    "failed"
                });
            if status == "failed" {
                failed_now += 1;
                let dir = run.dir(&design.out);
                let why = first_line(&dir.join("stderr.txt"))
                    .map(|l| format!(": {l}"))
                    .unwrap_or_default();
                bar.suspend(|| {
                    tell(&format!(
                        "rpfc sweep: failed: {} ({}){why}; see {}",
                        run.name,
                        ended.describe(),
                        dir.join("stderr.txt").display()
                    ))
                });
            }
            bar.inc(1);
            bar.set_message(format!("{} running, {failed_now} failed", running.len()));
        }
        if running.is_empty() && (presses > 0 || next >= todo.len()) {
            break;
        }
        std::thread::sleep(POLL);
    }
    bar.finish_and_clear();
    let rows = collect::design_rows(design);
    let table = collect::write_table(Path::new(&design.out), &design.grid_columns(), &rows)?;
    let c = Counts::of(&rows);
    say(&format!(
        "rpfc sweep: {}: {} ok, {} failed, {} missing; {} ran now, {skipped} skipped (finished before); table: {}",
        runs(rows.len()),
        c.ok,
        c.failed,
        c.missing,
        next,
        table.display()
    ));
    if presses > 0 {
        tell(&format!(
            "rpfc sweep: interrupted with {} unfinished; run the same command again to resume (finished runs are skipped)",
            runs(c.missing)
        ));
        return Ok(EXIT_INTERRUPTED);
    }
    if c.failed > 0 {
        tell(&format!(
            "rpfc sweep: {} failed (stderr.txt in their folders); --retry-failed runs them again",
            runs(c.failed)
        ));
        return Ok(EXIT_FAILED);
    }
    Ok(0)
}

/// A bar of runs done on stderr when it is a terminal, else one that draws
/// nothing (its `suspend` still runs what it is given).
fn progress_bar(total: u64) -> indicatif::ProgressBar {
    if !crate::platform::stderr_is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(total);
    if let Ok(st) = indicatif::ProgressStyle::with_template(
        "{bar:30} {pos}/{len} runs  {elapsed} elapsed  eta {eta}  {msg}",
    ) {
        b.set_style(st);
    }
    b
}

/// Refuses to count a finished run of other values as this one: a folder
/// left by a sweep with another `--set` (the grid values are in the name)
/// would give the table results of the wrong parameters.
fn same_values(
    design: &Design,
    run: &Run,
    record: Option<&serde_json::Value>,
) -> Result<(), SweepError> {
    let Some(set) = record.and_then(|r| r["set"].as_array()) else {
        return Ok(());
    };
    let mut before: Vec<(String, String)> = set
        .iter()
        .filter_map(|p| Some((p[0].as_str()?.to_string(), p[1].as_str()?.to_string())))
        .collect();
    let mut now = run.set.clone();
    before.sort();
    now.sort();
    if before == now {
        return Ok(());
    }
    let show = |v: &[(String, String)]| {
        v.iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    Err(SweepError::usage(format!(
        "--out: {} holds a run with other values ({}; now {}): give the sweep another --out, or remove that folder",
        run.dir(&design.out).display(),
        show(&before),
        show(&now)
    )))
}

/// Starts a run: its folder made, the records of an earlier try removed
/// (so a run killed now is not taken for finished), its output going to
/// `stdout.txt` and `stderr.txt`.
fn start(exe: &Path, design: &Design, run: &Run, threads: &str) -> Result<Child, String> {
    let dir = run.dir(&design.out);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for f in [SWEEP_RECORD, EXIT_CODE_FILE, RUN_RECORD] {
        match std::fs::remove_file(dir.join(f)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("cannot remove {}: {e}", dir.join(f).display()))
            }
            _ => {}
        }
    }
    let file = |name: &str| {
        std::fs::File::create(dir.join(name))
            .map_err(|e| format!("cannot create {}: {e}", dir.join(name).display()))
    };
    Command::new(exe)
        .args(run.args(design, threads))
        .stdin(Stdio::null())
        .stdout(file("stdout.txt")?)
        .stderr(file("stderr.txt")?)
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))
}

/// How a run ended.
enum Ended {
    /// The process ended with this status.
    Exited(ExitStatus),
    /// It could not be started, or waiting for it failed (it was killed):
    /// why.
    Error(String),
}

impl Ended {
    fn code(&self) -> Option<i32> {
        match self {
            Ended::Exited(s) => s.code(),
            _ => None,
        }
    }

    fn success(&self) -> bool {
        matches!(self, Ended::Exited(s) if s.success())
    }

    /// "exit 1", "signal: 9 (SIGKILL)", or the error.
    fn describe(&self) -> String {
        match self {
            Ended::Exited(s) => match s.code() {
                Some(c) => format!("exit {c}"),
                None => s.to_string(),
            },
            Ended::Error(e) => e.clone(),
        }
    }
}

/// Writes the run's `sweep.json` and returns its status: `ok` (exit 0),
/// `failed`, or `interrupted` (ended otherwise after Ctrl-C: not
/// finished, so a resumed sweep runs it again; the table shows it
/// missing).
fn record(
    exe: &Path,
    design: &Design,
    run: &Run,
    threads: &str,
    ended: &Ended,
    wall_s: f64,
    interrupted: bool,
) -> Result<&'static str, SweepError> {
    let status = if ended.success() {
        "ok"
    } else if interrupted {
        "interrupted"
    } else {
        "failed"
    };
    let mut command = vec![exe.to_string_lossy().into_owned()];
    command.extend(run.args(design, threads));
    let error = match ended {
        Ended::Exited(_) => None,
        other => Some(other.describe()),
    };
    let rec = json!({
        "run": run.name,
        "command": command,
        "command_line": command_line(&command),
        "set": run.set,
        "grid": run.grid,
        "seed": run.seed,
        "status": status,
        "exit_code": ended.code(),
        "exit": ended.describe(),
        "error": error,
        "wall_time_s": wall_s,
        "threads": threads.parse::<u64>().ok(),
    });
    let dir: PathBuf = run.dir(&design.out);
    std::fs::create_dir_all(&dir)
        .map_err(|e| SweepError::io(format!("cannot create {}: {e}", dir.display())))?;
    let text = serde_json::to_string_pretty(&rec).map_err(|e| SweepError::io(e.to_string()))?;
    write_atomic(&dir.join(SWEEP_RECORD), &(text + "\n"))?;
    Ok(status)
}

/// The first non-empty line of a file (an rpfc error's `FILE:LINE:COL:
/// error: ...`), cut to 200 characters.
fn first_line(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().map(str::trim).find(|l| !l.is_empty())?;
    Some(line.chars().take(200).collect())
}

#[cfg(test)]
mod tests {
    use super::shares;

    #[test]
    fn runs_and_threads_share_the_cores() {
        // One run per core by default.
        assert_eq!(shares(8, None, None, 100), (8, 1));
        // Fewer runs than cores: the cores shared among them.
        assert_eq!(shares(16, None, None, 2), (16, 8));
        assert_eq!(shares(8, Some(2), None, 100), (2, 4));
        assert_eq!(shares(8, None, Some(4), 100), (2, 4));
        assert_eq!(shares(2, Some(4), None, 100), (4, 1));
        assert_eq!(shares(1, None, None, 0), (1, 1));
    }
}
