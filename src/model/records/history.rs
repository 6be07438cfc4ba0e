//! Histories: named time series sampled every `history interval` cycles.
//!
//! A history has a source ([`HistSource`]) evaluated against the model; a
//! `fish` source names a rhai function, which the session evaluates (the
//! model knows nothing of rhai). Histories are named '1', '2', … in order of
//! creation unless a name is given (reference §7.3). The quantities come
//! from the tables of [`crate::model::quantity`] (and the measurement
//! circles' own). Add a source by adding a variant and a case to
//! [`World::history_value`].

use crate::model::quantity::{BALL, CLUMP, CONTACT, MECH, WALL};
use crate::model::{HistoryError, World};

fn unknown(kind: &'static str, name: &str) -> HistoryError {
    HistoryError::UnknownQuantity {
        kind,
        name: name.to_string(),
    }
}
use serde::{Deserialize, Serialize};

/// What a history samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum HistSource {
    /// A model-level quantity (`time-total`, `ratio-average`, `timestep`, ...).
    Mech(String),
    /// A ball quantity by ball id.
    Ball(u64, String),
    /// A wall quantity by wall id.
    Wall(u64, String),
    /// A clump quantity by clump id.
    Clump(u64, String),
    /// A measurement-circle quantity by circle id.
    Measure(u64, String),
    /// A contact quantity by contact id (0 once the contact no longer exists).
    Contact(u64, String),
    /// A rhai function.
    Fish(String),
}

/// One history.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// Name.
    pub name: String,
    /// Source.
    pub source: HistSource,
    /// Step of each sample.
    pub steps: Vec<u64>,
    /// Mechanical time of each sample.
    pub times: Vec<f64>,
    /// Values (NaN allowed: saved as null).
    #[serde(with = "crate::serde_util::nan_vec")]
    pub values: Vec<f64>,
}

/// All histories.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Histories {
    /// Sampling interval in cycles.
    pub interval: u64,
    /// The histories.
    pub list: Vec<History>,
    /// Counter for default names.
    pub counter: u64,
}

impl Default for Histories {
    fn default() -> Self {
        Histories {
            interval: 10,
            list: Vec::new(),
            counter: 0,
        }
    }
}

impl Histories {
    /// Index of the history with this name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|h| h.name == name)
    }
    /// Adds a history; the name defaults to the next number.
    pub fn add(
        &mut self,
        name: Option<String>,
        source: HistSource,
    ) -> Result<String, HistoryError> {
        self.counter += 1;
        let name = name.unwrap_or_else(|| self.counter.to_string());
        if self.find(&name).is_some() {
            return Err(HistoryError::NameTaken(name));
        }
        self.list.push(History {
            name: name.clone(),
            source,
            steps: Vec::new(),
            times: Vec::new(),
            values: Vec::new(),
        });
        Ok(name)
    }
}

impl World {
    /// Current value of a (non-fish) history source.
    pub fn history_value(&self, s: &HistSource) -> Result<f64, HistoryError> {
        match s {
            HistSource::Mech(q) => {
                if let Some(e) = q.strip_prefix("energy-") {
                    return self
                        .energy_by_name(e)
                        .ok_or_else(|| HistoryError::UnknownEnergy(e.to_string()));
                }
                let (row, p) = MECH.find(q).ok_or_else(|| unknown("model", q))?;
                Ok((row.get)(self, ()).part(p))
            }
            HistSource::Ball(id, q) => {
                let i = self
                    .bodies
                    .balls
                    .index_of(*id)
                    .ok_or(HistoryError::NoObject {
                        kind: "ball",
                        id: *id,
                    })?;
                let (row, p) = BALL.find(q).ok_or_else(|| unknown("ball", q))?;
                Ok((row.get)(self, i).part(p))
            }
            HistSource::Wall(id, q) => {
                let k = self.wall_index(*id).ok_or(HistoryError::NoObject {
                    kind: "wall",
                    id: *id,
                })?;
                let (row, p) = WALL.find(q).ok_or_else(|| unknown("wall", q))?;
                Ok((row.get)(self, k).part(p))
            }
            HistSource::Clump(id, q) => {
                let k = self.bodies.clumps.id.iter().position(|x| x == id).ok_or(
                    HistoryError::NoObject {
                        kind: "clump",
                        id: *id,
                    },
                )?;
                let (row, p) = CLUMP.find(q).ok_or_else(|| unknown("clump", q))?;
                Ok((row.get)(self, k).part(p))
            }
            HistSource::Measure(id, q) => {
                let m = self.records.measures.iter().find(|m| m.id == *id).ok_or(
                    HistoryError::NoObject {
                        kind: "measure",
                        id: *id,
                    },
                )?;
                m.quantity(self, q).ok_or_else(|| unknown("measure", q))
            }
            HistSource::Contact(id, q) => {
                let Some(i) = self.contacts.index_of_id(*id) else {
                    return Ok(0.0);
                };
                let (row, p) = CONTACT.find(q).ok_or_else(|| unknown("contact", q))?;
                Ok((row.get)(self, i).part(p))
            }
            HistSource::Fish(f) => Err(HistoryError::NeedsScript(f.clone())),
        }
    }

    /// Samples every history now; `fish` evaluates script sources.
    pub fn sample_histories(
        &mut self,
        fish: &mut dyn FnMut(&str) -> Result<f64, String>,
    ) -> Result<(), HistoryError> {
        let mut vals = Vec::with_capacity(self.records.histories.list.len());
        for h in &self.records.histories.list {
            vals.push(match &h.source {
                HistSource::Fish(f) => fish(f).map_err(HistoryError::Script)?,
                s => match self.history_value(s) {
                    // A body that left the model (deleted, or destroyed at
                    // the domain's edge) keeps its last value, and the run
                    // goes on as in PFC.
                    Err(HistoryError::NoObject { .. }) => h.values.last().copied().unwrap_or(0.0),
                    other => other?,
                },
            });
        }
        let (step, time) = (self.clock.step, self.clock.time);
        for (h, v) in self.records.histories.list.iter_mut().zip(vals) {
            h.steps.push(step);
            h.times.push(time);
            h.values.push(v);
        }
        Ok(())
    }

    /// Adds a history after checking that its source can be sampled now;
    /// returns its name.
    pub fn add_history(
        &mut self,
        name: Option<String>,
        source: HistSource,
    ) -> Result<String, HistoryError> {
        if !matches!(source, HistSource::Fish(_)) {
            self.history_value(&source)?;
        }
        self.records.histories.add(name, source)
    }

    /// Sets the sampling interval (at least 1).
    pub fn set_history_interval(&mut self, every: u64) {
        self.records.histories.interval = every.max(1);
    }

    /// Deletes the histories of these names (all when `names` is empty);
    /// an unknown name is an error and nothing is deleted.
    pub fn delete_histories(&mut self, names: &[String]) -> Result<(), String> {
        let h = &mut self.records.histories;
        if names.is_empty() {
            h.list.clear();
            return Ok(());
        }
        if let Some(n) = names.iter().find(|n| h.find(n).is_none()) {
            return Err(n.clone());
        }
        h.list.retain(|x| !names.contains(&x.name));
        Ok(())
    }

    /// Clears the samples of every history.
    pub fn purge_histories(&mut self) {
        for h in &mut self.records.histories.list {
            h.steps.clear();
            h.times.clear();
            h.values.clear();
        }
    }
}
