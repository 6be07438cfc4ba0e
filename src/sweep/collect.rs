//! What a run left in its folder, read back, and the table of a sweep
//! (`DIR/sweep.csv`) built from the folders alone, so that it is the same
//! whether the runs ran locally or as array tasks on a cluster.

use super::design::{write_atomic, Design, DESIGN_FILE};
use super::{SweepError, EXIT_FAILED};
use serde_json::{Map, Value};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The table's file in the sweep's folder.
pub const TABLE_FILE: &str = "sweep.csv";
/// A local sweep's record of a finished run, in the run's folder.
pub const SWEEP_RECORD: &str = "sweep.json";
/// An array task's exit status, in the run's folder.
pub const EXIT_CODE_FILE: &str = "exit_code";
/// rpfc's own record of the run (`script::record`), in the run's folder.
pub const RUN_RECORD: &str = "run.json";

/// How a run ended, as the table's `status` column says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// It ended with exit status 0.
    Ok,
    /// It ended otherwise (an error, a crash, a signal).
    Failed,
    /// It has not run, or was interrupted: nothing to show.
    Missing,
}

impl Status {
    /// The word in the table.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Missing => "missing",
        }
    }
}

/// What a run's folder says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// ok, failed or missing.
    pub status: Status,
    /// Whether it is marked finished (`sweep.json` of a run that ended by
    /// itself, or `exit_code`): a resumed sweep skips it.
    pub finished: bool,
    /// The exit status, where known (none for a run ended by a signal).
    pub exit_code: Option<i64>,
    /// The wall time: the process's (`sweep.json`), else the script's
    /// (`run.json`).
    pub wall_time_s: Option<f64>,
    /// What the script reported with `report(name, value)` (`run.json`).
    pub reports: Map<String, Value>,
    /// `run.json`'s parameters, read and unread, by name.
    pub params: Map<String, Value>,
    /// `sweep.json` as written, if any.
    pub record: Option<Value>,
}

/// Reads a JSON file; `None` when it is absent or is not JSON (a file
/// half-written by a killed process reads as absent).
fn read_json(path: &Path) -> Option<Value> {
    let text = std::fs::read_to_string(path).ok()?;
    serde_json::from_str(&text).ok()
}

/// What the folder `dir` of a run says: `sweep.json` first (a local
/// sweep's record), then `exit_code` (an array task's), then `run.json`
/// alone (a run made by hand with `rpfc FILE --out DIR/<run>`), else the
/// run is missing. A run interrupted by Ctrl-C is missing and unfinished.
pub fn outcome(dir: &Path) -> Outcome {
    let run = read_json(&dir.join(RUN_RECORD));
    let record = read_json(&dir.join(SWEEP_RECORD));
    let exit_file = std::fs::read_to_string(dir.join(EXIT_CODE_FILE)).ok();
    let mut o = Outcome {
        status: Status::Missing,
        finished: false,
        exit_code: None,
        wall_time_s: None,
        reports: Map::new(),
        params: Map::new(),
        record: record.clone(),
    };
    if let Some(r) = &record {
        o.exit_code = r["exit_code"].as_i64();
        o.wall_time_s = r["wall_time_s"].as_f64();
        match r["status"].as_str() {
            Some("ok") => (o.status, o.finished) = (Status::Ok, true),
            Some("failed") => (o.status, o.finished) = (Status::Failed, true),
            _ => return o,
        }
    } else if let Some(t) = exit_file {
        o.exit_code = t.trim().parse().ok();
        o.finished = true;
        o.status = if o.exit_code == Some(0) {
            Status::Ok
        } else {
            Status::Failed
        };
    } else if let Some(r) = &run {
        o.status = match r["status"].as_str() {
            Some("ok") => Status::Ok,
            _ => Status::Failed,
        };
    }
    if let Some(r) = run {
        if o.wall_time_s.is_none() {
            o.wall_time_s = r["wall_time_s"].as_f64();
        }
        if let Some(m) = r["reports"].as_object() {
            o.reports = m.clone();
        }
        for key in ["params_unread", "params"] {
            if let Some(m) = r[key].as_object() {
                o.params.extend(m.clone());
            }
        }
    }
    o
}

/// One row of the table.
#[derive(Debug, Clone)]
pub struct Row {
    /// The run's folder name.
    pub run: String,
    /// Its grid values, by column name.
    pub grid: Vec<(String, String)>,
    /// Its seed, if it had one.
    pub seed: Option<String>,
    /// What its folder says.
    pub outcome: Outcome,
}

/// Counts of a sweep's runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Runs that ended with status 0.
    pub ok: usize,
    /// Runs that failed.
    pub failed: usize,
    /// Runs that have not run (or were interrupted).
    pub missing: usize,
}

impl Counts {
    /// The counts of `rows`.
    pub fn of(rows: &[Row]) -> Counts {
        let mut c = Counts::default();
        for r in rows {
            match r.outcome.status {
                Status::Ok => c.ok += 1,
                Status::Failed => c.failed += 1,
                Status::Missing => c.missing += 1,
            }
        }
        c
    }
}

/// The rows of a design's runs, in design order, read from their folders.
pub fn design_rows(design: &Design) -> Vec<Row> {
    design
        .runs
        .iter()
        .map(|r| Row {
            run: r.name.clone(),
            grid: r.grid.clone(),
            seed: r.seed.clone(),
            outcome: outcome(&r.dir(&design.out)),
        })
        .collect()
}

/// The rows of a folder without `design.json`: every subfolder holding
/// `sweep.json`, `exit_code` or `run.json`, by name. The grid comes from
/// `sweep.json`'s `grid`, or else is every parameter (but `seed`) whose
/// value differs between the runs' `run.json`; the grid's column names in
/// order are returned too.
pub fn scanned_rows(dir: &Path) -> Result<(Vec<String>, Vec<Row>), SweepError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| SweepError::usage(format!("collect: cannot read '{}': {e}", dir.display())))?;
    let mut folders: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_dir()
                && [SWEEP_RECORD, EXIT_CODE_FILE, RUN_RECORD]
                    .iter()
                    .any(|f| p.join(f).is_file())
        })
        .collect();
    folders.sort();
    let mut rows: Vec<Row> = folders
        .iter()
        .map(|p| {
            let o = outcome(p);
            let pairs = |v: &Value| -> Vec<(String, String)> {
                v.as_array()
                    .map(|a| {
                        a.iter()
                            .filter_map(|p| Some((p[0].as_str()?.into(), p[1].as_str()?.into())))
                            .collect()
                    })
                    .unwrap_or_default()
            };
            let grid = o
                .record
                .as_ref()
                .map(|r| pairs(&r["grid"]))
                .unwrap_or_default();
            // A sweep's record says whether the run had a seed; a run
            // made by hand only has the parameter it read.
            let seed = match &o.record {
                Some(r) => r["seed"].as_str().map(str::to_string),
                None => o.params.get("seed").map(cell),
            };
            Row {
                run: p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                grid,
                seed,
                outcome: o,
            }
        })
        .collect();
    let mut columns: Vec<String> = Vec::new();
    for r in &rows {
        for (k, _) in &r.grid {
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    if columns.is_empty() {
        // Folders of runs made by hand: what varies between them.
        let names: BTreeSet<&String> = rows.iter().flat_map(|r| r.outcome.params.keys()).collect();
        columns = names
            .into_iter()
            .filter(|n| *n != "seed")
            .filter(|n| {
                let vals: BTreeSet<String> = rows
                    .iter()
                    .map(|r| r.outcome.params.get(*n).map(cell).unwrap_or_default())
                    .collect();
                vals.len() > 1
            })
            .cloned()
            .collect();
        for r in &mut rows {
            r.grid = columns
                .iter()
                .filter_map(|c| Some((c.clone(), cell(r.outcome.params.get(c)?))))
                .collect();
        }
    }
    Ok((columns, rows))
}

/// A JSON value as a table cell: text as itself, null as empty, numbers
/// and flags as JSON writes them.
pub fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The table: a header `run, <grid columns>, seed, status, exit_code,
/// wall_time_s, <report names, sorted>` and a row per run; a cell is empty
/// where a run lacks the value.
pub fn table(grid_columns: &[String], rows: &[Row]) -> Vec<Vec<String>> {
    let reports: BTreeSet<&String> = rows.iter().flat_map(|r| r.outcome.reports.keys()).collect();
    let mut header = vec!["run".to_string()];
    header.extend(grid_columns.iter().cloned());
    header.extend(["seed", "status", "exit_code", "wall_time_s"].map(String::from));
    header.extend(reports.iter().map(|s| s.to_string()));
    let mut out = vec![header];
    for r in rows {
        let mut line = vec![r.run.clone()];
        for c in grid_columns {
            line.push(
                r.grid
                    .iter()
                    .find(|(k, _)| k == c)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_default(),
            );
        }
        let o = &r.outcome;
        line.push(r.seed.clone().unwrap_or_default());
        line.push(o.status.as_str().into());
        line.push(o.exit_code.map(|c| c.to_string()).unwrap_or_default());
        line.push(o.wall_time_s.map(|t| format!("{t:.3}")).unwrap_or_default());
        for k in &reports {
            line.push(o.reports.get(*k).map(cell).unwrap_or_default());
        }
        out.push(line);
    }
    out
}

/// Writes the table to `dir/sweep.csv` (through a temporary file); returns
/// its path.
pub fn write_table(
    dir: &Path,
    grid_columns: &[String],
    rows: &[Row],
) -> Result<PathBuf, SweepError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for line in table(grid_columns, rows) {
        w.write_record(&line)
            .map_err(|e| SweepError::io(format!("sweep.csv: {e}")))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| SweepError::io(format!("sweep.csv: {e}")))?;
    let path = dir.join(TABLE_FILE);
    write_atomic(&path, &String::from_utf8_lossy(&bytes))?;
    Ok(path)
}

/// `rpfc sweep collect DIR`: the table from the folders (in design order
/// with `design.json`, else by folder name), written to `DIR/sweep.csv`,
/// and the summary; exit 1 when a run failed or is missing.
pub fn collect_cmd(dir: &Path) -> Result<u8, SweepError> {
    if !dir.is_dir() {
        return Err(SweepError::usage(format!(
            "collect: no folder '{}'",
            dir.display()
        )));
    }
    let (columns, rows) = match Design::read(dir)? {
        Some(mut d) => {
            // The folder as given now, wherever the design was made from.
            d.out = dir.to_string_lossy().into_owned();
            (d.grid_columns(), design_rows(&d))
        }
        None => scanned_rows(dir)?,
    };
    if rows.is_empty() {
        return Err(SweepError::usage(format!(
            "collect: no runs in '{}' (no {DESIGN_FILE}, and no folder with {SWEEP_RECORD}, {EXIT_CODE_FILE} or {RUN_RECORD})",
            dir.display()
        )));
    }
    let path = write_table(dir, &columns, &rows)?;
    let c = Counts::of(&rows);
    super::say(&format!(
        "rpfc sweep: {}: {} ok, {} failed, {} missing; table: {}",
        super::runs(rows.len()),
        c.ok,
        c.failed,
        c.missing,
        path.display()
    ));
    Ok(if c.failed + c.missing > 0 {
        EXIT_FAILED
    } else {
        0
    })
}
