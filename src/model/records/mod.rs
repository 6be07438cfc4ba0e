//! What is recorded about the model: measurement circles ([`measure`]),
//! histories ([`history`]) and results files ([`results`]), saved with it.
//!
//! A new kind of record is a field of [`Records`] and a module here; the
//! run loop samples what must be sampled while cycling
//! ([`crate::model::run`]).

pub mod history;
pub mod measure;
pub mod results;

use history::Histories;
use measure::Measure;
use serde::{Deserialize, Serialize};

/// Measurement circles and histories.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Records {
    /// Measurement circles.
    pub measures: Vec<Measure>,
    /// Histories.
    pub histories: Histories,
    /// Results recorded while cycling.
    #[serde(default)]
    pub results: results::Results,
}

impl crate::model::World {
    /// Adds a measurement circle; an id already in use is refused.
    pub fn add_measure(&mut self, m: Measure) -> Result<(), crate::model::Error> {
        if self.records.measures.iter().any(|x| x.id == m.id) {
            return Err(crate::model::Error::MeasureExists);
        }
        self.records.measures.push(m);
        Ok(())
    }
    /// The measurement circle with this id, to move or resize it.
    pub fn measure_mut(&mut self, id: u64) -> Option<&mut Measure> {
        self.records.measures.iter_mut().find(|m| m.id == id)
    }
    /// Deletes the circle with this id (all when `None`); false when there
    /// is no such circle.
    pub fn delete_measures(&mut self, id: Option<u64>) -> bool {
        match id {
            Some(id) => {
                let n = self.records.measures.len();
                self.records.measures.retain(|m| m.id != id);
                self.records.measures.len() != n
            }
            None => {
                self.records.measures.clear();
                true
            }
        }
    }
}
