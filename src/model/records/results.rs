//! Results: the bodies' state recorded at intervals while cycling
//! (`model results interval mechanical 0.2`), one file per record, which
//! `model results import` brings back, as PFC's results files; a script
//! loops over them with `model results map @m` (Itasca's Hopper tutorial
//! makes a picture of each).
//!
//! The model keeps the settings and the list of files and says when a
//! record is due; the host writes and reads the files
//! ([`crate::output::results`]), as the model touches no files.

use crate::model::bodies::Bodies;
use crate::model::World;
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
    /// The file name the next record of the series gets.
    pub fn next_results_file(&self) -> String {
        let r = &self.records.results;
        format!("{}_{:04}.p2res", r.prefix(), r.files.len() + 1)
    }
    /// Notes that the record of now went to `path` (the host wrote it).
    pub fn results_written(&mut self, path: String) {
        let time = self.clock.time;
        let r = &mut self.records.results;
        r.files.push((time, path));
        if let Some(Every::Time(t)) = r.every {
            while r.next <= time + 1e-9 * t {
                r.next += t;
            }
        }
    }
    /// Brings back the balls, walls, time and step of a record; the
    /// contacts are found again at the next cycle.
    pub fn import_bodies(&mut self, bodies: Bodies, time: f64, step: u64) {
        self.bodies = bodies;
        self.contacts = Default::default();
        self.search = Default::default();
        self.clock.time = time;
        self.clock.step = step;
    }
}
