//! `run.json`: the record of one script run in its output folder — the
//! rpfc version and commit, every parameter the script read with
//! `param()` (given or default), the seed, what it reported with
//! `report()`, the wall time, the outcome and the machine — so a result can
//! be traced to what made it, and `rpfc sweep collect` can tabulate a
//! folder of runs.
//!
//! To record something more, add a field to the object [`write()`] builds;
//! readers take fields by name and ignore ones they do not know.

use super::Shared;
use rhai::Dynamic;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// The commit rpfc was built from (`build.rs`; "unknown" outside git).
pub const COMMIT: &str = env!("RPFC_GIT_COMMIT");

/// A rhai value as JSON: numbers, flags and text as themselves, anything
/// else as its text.
pub fn json_value(v: &Dynamic) -> Value {
    if let Some(i) = v.clone().try_cast::<rhai::INT>() {
        return json!(i);
    }
    if let Some(f) = v.clone().try_cast::<rhai::FLOAT>() {
        return number(f);
    }
    if let Some(b) = v.clone().try_cast::<bool>() {
        return json!(b);
    }
    Value::String(v.to_string())
}

/// A float as JSON (non-finite values, which JSON cannot hold, as text).
fn number(f: f64) -> Value {
    serde_json::Number::from_f64(f)
        .map(Value::Number)
        .unwrap_or_else(|| Value::String(f.to_string()))
}

/// A reported value (kept as the text `report` printed) as JSON: a number
/// or flag when it reads as one, else the text.
fn reported(s: &str) -> Value {
    if let Ok(i) = s.parse::<i64>() {
        return json!(i);
    }
    if let Ok(f) = s.parse::<f64>() {
        return number(f);
    }
    match s {
        "true" => json!(true),
        "false" => json!(false),
        _ => Value::String(s.to_string()),
    }
}

/// What the machine is: host name, operating system, architecture, cores
/// and (on Linux) the processor's model name.
fn machine() -> Value {
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let host = read("/proc/sys/kernel/hostname")
        .or_else(|| read("/etc/hostname"))
        .map(|s| s.trim().to_string())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_default();
    let cpu = read("/proc/cpuinfo")
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_default();
    json!({
        "hostname": host,
        "os": std::env::consts::OS,
        "arch": std::env::consts::ARCH,
        "cores": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        "cpu": cpu,
    })
}

/// Writes `run.json` in the session's output folder (created if need be)
/// through a temporary file renamed into place; returns its path.
pub fn write(
    sh: &Shared,
    script: Option<&str>,
    wall_s: f64,
    error: Option<&str>,
) -> std::io::Result<PathBuf> {
    let params: Map<String, Value> = sh
        .params_read
        .lock()
        .map(|p| p.clone().into_iter().collect())
        .unwrap_or_default();
    // Given on the command line but never read: recorded apart, as text.
    let unread: Map<String, Value> = sh
        .params
        .iter()
        .filter(|(k, _)| !params.contains_key(*k))
        .map(|(k, v)| (k.clone(), Value::String(v.clone())))
        .collect();
    let mut reports = Map::new();
    for (k, v) in sh.reports.lock().map(|r| r.clone()).unwrap_or_default() {
        reports.insert(k, reported(&v));
    }
    let seed = super::lock_world(sh).setup().seed;
    let rec = json!({
        "rpfc_version": env!("CARGO_PKG_VERSION"),
        "commit": COMMIT,
        "script": script,
        "status": if error.is_some() { "error" } else { "ok" },
        "error": error,
        "params": params,
        "params_unread": unread,
        "seed": seed,
        "reports": reports,
        "wall_time_s": wall_s,
        "threads": rayon::current_num_threads(),
        "machine": machine(),
    });
    let dir = &sh.out_dir;
    std::fs::create_dir_all(dir)?;
    let path = dir.join("run.json");
    let tmp = dir.join(".run.json.tmp");
    let text = serde_json::to_string_pretty(&rec).map_err(std::io::Error::other)?;
    std::fs::write(&tmp, text + "\n")?;
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}
