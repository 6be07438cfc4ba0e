//! Results: the bodies' state recorded at intervals while cycling
//! (`model results interval mechanical 0.2`), one file per record, which
//! `model results import` brings back, as PFC's results files; a script
//! loops over them with `model results map @m` (Itasca's Hopper tutorial
//! makes a picture of each).
//!
//! A results file (`.p2res`) is JSON: the model time and step, and the
//! balls and walls as a save holds them (contacts are found again after an
//! import). Adding a field: a field of [`ResultsFile`], read with a default.

use crate::model::bodies::Bodies;
use crate::model::{Error, World};
use serde::{Deserialize, Serialize};

/// When results are recorded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Every {
    /// Every so much model time.
    Time(f64),
    /// Every so many cycles.
    Cycles(u64),
}

/// The results settings and the files written so far (saved with the model).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// The interval; none: not recording.
    pub every: Option<Every>,
    /// Model time of the next record ([`Every::Time`]).
    pub next: f64,
    /// File names start with this (default `results/result`).
    pub prefix: String,
    /// Ball results active (`ball results active on`).
    pub balls: bool,
    /// Wall results active (`wall results active on`).
    pub walls: bool,
    /// Files written: (model time, path).
    pub files: Vec<(f64, String)>,
}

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

impl Results {
    /// The prefix of file names.
    pub fn prefix(&self) -> &str {
        if self.prefix.is_empty() {
            "results/result"
        } else {
            &self.prefix
        }
    }
}

impl World {
    /// The results settings and files.
    pub fn results(&self) -> &Results {
        &self.records.results
    }
    /// Records results from now on every `every` (none: stop).
    pub fn set_results_interval(&mut self, every: Option<Every>) {
        let r = &mut self.records.results;
        r.every = every;
        if let Some(Every::Time(t)) = every {
            // Records fall on multiples of the interval, as PFC's.
            r.next = ((self.clock.time / t).floor() + 1.0) * t;
        }
    }
    /// Sets the file-name prefix and which bodies are active.
    pub fn set_results_options(
        &mut self,
        prefix: Option<String>,
        balls: Option<bool>,
        walls: Option<bool>,
    ) {
        let r = &mut self.records.results;
        if let Some(p) = prefix {
            r.prefix = p;
        }
        if let Some(b) = balls {
            r.balls = b;
        }
        if let Some(w) = walls {
            r.walls = w;
        }
    }
    /// Whether a record is due after the cycle just completed.
    pub fn results_due(&self) -> bool {
        match self.records.results.every {
            None => false,
            Some(Every::Time(t)) => self.clock.time >= self.records.results.next - 1e-9 * t,
            Some(Every::Cycles(n)) => self.clock.step.is_multiple_of(n.max(1)),
        }
    }
    /// Writes a results file now (the next name in the series, or `path`);
    /// returns its path.
    pub fn write_results(&mut self, path: Option<&str>) -> Result<String, Error> {
        let r = &self.records.results;
        let path = match path {
            Some(p) => p.to_string(),
            None => format!("{}_{:04}.p2res", r.prefix(), r.files.len() + 1),
        };
        let file = ResultsFile {
            rpfc_results: 1,
            time: self.clock.time,
            step: self.clock.step,
            bodies: &self.bodies,
        };
        let text = serde_json::to_string(&file).map_err(|e| Error::Io(format!("{path}: {e}")))?;
        if let Some(dir) = std::path::Path::new(&path).parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| Error::Io(format!("{}: {e}", dir.display())))?;
            }
        }
        std::fs::write(&path, text).map_err(|e| Error::Io(format!("{path}: {e}")))?;
        let time = self.clock.time;
        let r = &mut self.records.results;
        r.files.push((time, path.clone()));
        if let Some(Every::Time(t)) = r.every {
            while r.next <= time + 1e-9 * t {
                r.next += t;
            }
        }
        Ok(path)
    }
    /// Brings back the balls, walls, time and step of a results file; the
    /// contacts are found again at the next cycle.
    pub fn import_results(&mut self, path: &str) -> Result<(), Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io(format!("{path}: {e}")))?;
        let f: ResultsFile<Bodies> = serde_json::from_str(&text)
            .map_err(|e| Error::Io(format!("{path}: not an rpfc results file ({e})")))?;
        if f.rpfc_results != 1 {
            return Err(Error::Io(format!(
                "{path}: results format {} is newer than this rpfc",
                f.rpfc_results
            )));
        }
        self.bodies = f.bodies;
        self.contacts = Default::default();
        self.search = Default::default();
        self.clock.time = f.time;
        self.clock.step = f.step;
        Ok(())
    }
}
