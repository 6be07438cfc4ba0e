//! Results files (`.p2res`, `model results`): JSON with the model time and
//! step and the balls and walls as a save holds them; contacts are found
//! again after an import. The model says when a record is due
//! ([`crate::model::records::results`]); this module writes and reads.
//!
//! Adding a field: a field of [`ResultsFile`], read with a default.

use crate::model::bodies::Bodies;
use crate::model::World;
use serde::{Deserialize, Serialize};

/// What a results file holds.
#[derive(Serialize, Deserialize)]
pub struct ResultsFile<B> {
    /// Format version.
    pub rpfc_results: u32,
    /// Model time.
    pub time: f64,
    /// Cycles so far.
    pub step: u64,
    /// Balls and walls.
    pub bodies: B,
}

/// Writes a record of `w` to `path` (its folder made if needed).
pub fn write(w: &World, path: &str) -> Result<(), String> {
    let file = ResultsFile {
        rpfc_results: 1,
        time: w.time(),
        step: w.step(),
        bodies: w.bodies(),
    };
    let text = serde_json::to_string(&file).map_err(|e| format!("{path}: {e}"))?;
    if let Some(dir) = std::path::Path::new(path).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
    }
    std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))
}

/// Writes the next record of the series and notes it in the model.
pub fn record(w: &mut World) -> Result<String, String> {
    let path = w.next_results_file();
    write(w, &path)?;
    w.results_written(path.clone());
    Ok(path)
}

/// Reads a record: the bodies, the time and the step.
pub fn read(path: &str) -> Result<(Bodies, f64, u64), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let f: ResultsFile<Bodies> = serde_json::from_str(&text)
        .map_err(|e| format!("{path}: not an rpfc results file ({e})"))?;
    if f.rpfc_results != 1 {
        return Err(format!(
            "{path}: results format {} is newer than this rpfc",
            f.rpfc_results
        ));
    }
    Ok((f.bodies, f.time, f.step))
}
