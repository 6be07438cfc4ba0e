//! What is recorded about the model: measurement circles ([`measure`]),
//! histories ([`history`]), results files ([`results`]) and fracture sets
//! ([`dfn`]), saved with it.
//!
//! A new kind of record is a field of [`Records`] and a module here; the
//! run loop samples what must be sampled while cycling
//! ([`crate::model::run`]).

pub mod dfn;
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
    /// Contact groups (`contact group`), by contact id; ids of contacts
    /// that no longer exist are ignored.
    #[serde(default)]
    pub contact_groups: std::collections::BTreeMap<u64, String>,
    /// Fracture sets and fragments (crack tracking).
    #[serde(default)]
    pub dfns: dfn::Dfns,
}

impl crate::model::World {
    /// The group of the contact with this id ("" for none).
    pub fn contact_group(&self, id: u64) -> &str {
        self.records
            .contact_groups
            .get(&id)
            .map(|s| s.as_str())
            .unwrap_or("")
    }
    /// Puts the contacts with these ids in group `name` (`None`: out of
    /// any group); forgets contacts that no longer exist.
    pub fn set_contact_group(&mut self, ids: &[u64], name: Option<&str>) {
        let live: std::collections::BTreeSet<u64> =
            self.contacts.list.iter().map(|c| c.id).collect();
        let g = &mut self.records.contact_groups;
        g.retain(|id, _| live.contains(id));
        for id in ids {
            match name {
                Some(n) => {
                    g.insert(*id, n.to_string());
                }
                None => {
                    g.remove(id);
                }
            }
        }
    }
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
