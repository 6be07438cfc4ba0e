//! Histories: named time series sampled every `history interval` cycles.
//!
//! A history has a source ([`HistSource`]) evaluated against the model; a
//! `fish` source names a rhai function, which the session evaluates (the
//! model knows nothing of rhai). Histories are named '1', '2', … in order of
//! creation unless a name is given (reference §7.3). Add a source by adding
//! a variant and a case to [`World::history_value`].

use crate::model::World;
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
    #[serde(with = "crate::output::save::nan_vec")]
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

/// Model-level history quantities.
pub const MECH_QUANTITIES: &[&str] = &[
    "time-total",
    "ratio",
    "ratio-average",
    "ratio-maximum",
    "ratio-local",
    "unbalanced-average",
    "unbalanced-maximum",
    "cycles-total",
    "timestep",
];

/// Ball history quantities.
pub const BALL_QUANTITIES: &[&str] = &[
    "position-x",
    "position-y",
    "velocity-x",
    "velocity-y",
    "displacement-x",
    "displacement-y",
    "spin",
    "force-unbalanced-x",
    "force-unbalanced-y",
    "force-contact-x",
    "force-contact-y",
];

/// Contact history quantities.
pub const CONTACT_QUANTITIES: &[&str] = &[
    "force-normal",
    "force-shear",
    "force-x",
    "force-y",
    "gap",
    "position-x",
    "position-y",
    "active",
];

/// Wall history quantities.
pub const WALL_QUANTITIES: &[&str] = &[
    "position-x",
    "position-y",
    "velocity-x",
    "velocity-y",
    "displacement-x",
    "displacement-y",
    "force-contact-x",
    "force-contact-y",
];

impl Histories {
    /// Index of the history with this name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|h| h.name == name)
    }
    /// Adds a history; the name defaults to the next number.
    pub fn add(&mut self, name: Option<String>, source: HistSource) -> Result<String, String> {
        self.counter += 1;
        let name = name.unwrap_or_else(|| self.counter.to_string());
        if self.find(&name).is_some() {
            return Err(format!("a history named '{name}' already exists"));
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
    pub fn history_value(&self, s: &HistSource) -> Result<f64, String> {
        match s {
            HistSource::Mech(q) => Ok(match q.as_str() {
                "time-total" => self.time,
                "ratio" | "ratio-average" => self.ratios.average,
                "ratio-maximum" => self.ratios.maximum,
                "ratio-local" => self.ratios.local,
                "unbalanced-average" => self.ratios.unbal_average,
                "unbalanced-maximum" => self.ratios.unbal_maximum,
                "cycles-total" => self.step as f64,
                "timestep" => self.dt,
                e if e.starts_with("energy-") => self
                    .energy_by_name(&e["energy-".len()..])
                    .ok_or_else(|| format!("unknown energy '{}'", &e["energy-".len()..]))?,
                other => return Err(format!("unknown model quantity '{other}'")),
            }),
            HistSource::Ball(id, q) => {
                let i = self
                    .balls
                    .index_of(*id)
                    .ok_or_else(|| format!("ball id {id} does not exist"))?;
                let b = &self.balls;
                Ok(match q.as_str() {
                    "position-x" => b.pos[i].x,
                    "position-y" => b.pos[i].y,
                    "velocity-x" => b.vel[i].x,
                    "velocity-y" => b.vel[i].y,
                    "displacement-x" => b.disp[i].x,
                    "displacement-y" => b.disp[i].y,
                    "spin" => b.spin[i],
                    "force-unbalanced-x" => b.force_unbal[i].x,
                    "force-unbalanced-y" => b.force_unbal[i].y,
                    "force-contact-x" => b.force_contact[i].x,
                    "force-contact-y" => b.force_contact[i].y,
                    other => return Err(format!("unknown ball quantity '{other}'")),
                })
            }
            HistSource::Wall(id, q) => {
                let w = self
                    .walls
                    .iter()
                    .find(|w| w.id == *id)
                    .ok_or_else(|| format!("wall id {id} does not exist"))?;
                let p = w.centroid();
                Ok(match q.as_str() {
                    "position-x" => p.x,
                    "position-y" => p.y,
                    "velocity-x" => w.vel.x,
                    "velocity-y" => w.vel.y,
                    "displacement-x" => w.disp.x,
                    "displacement-y" => w.disp.y,
                    "force-contact-x" => w.force_contact.x,
                    "force-contact-y" => w.force_contact.y,
                    other => return Err(format!("unknown wall quantity '{other}'")),
                })
            }
            HistSource::Measure(id, q) => {
                let m = self
                    .measures
                    .iter()
                    .find(|m| m.id == *id)
                    .ok_or_else(|| format!("measure id {id} does not exist"))?;
                m.quantity(self, q)
                    .ok_or_else(|| format!("unknown measure quantity '{q}'"))
            }
            HistSource::Contact(id, q) => {
                let Some(i) = self.contacts.index_of_id(*id) else {
                    return Ok(0.0);
                };
                let c = &self.contacts.list[i];
                Ok(match q.as_str() {
                    "force-normal" => c.fn_,
                    "force-shear" => c.fs,
                    "force-x" => c.force.x,
                    "force-y" => c.force.y,
                    "gap" => c.gap,
                    "position-x" => c.point.x,
                    "position-y" => c.point.y,
                    "active" => c.active as u8 as f64,
                    other => return Err(format!("unknown contact quantity '{other}'")),
                })
            }
            HistSource::Fish(f) => Err(format!("fish history @{f} needs the script engine")),
        }
    }

    /// Samples every history now; `fish` evaluates rhai sources.
    pub fn sample_histories(
        &mut self,
        fish: &mut dyn FnMut(&str) -> Result<f64, String>,
    ) -> Result<(), String> {
        let mut vals = Vec::with_capacity(self.histories.list.len());
        for h in &self.histories.list {
            vals.push(match &h.source {
                HistSource::Fish(f) => fish(f)?,
                s => self.history_value(s)?,
            });
        }
        let (step, time) = (self.step, self.time);
        for (h, v) in self.histories.list.iter_mut().zip(vals) {
            h.steps.push(step);
            h.times.push(time);
            h.values.push(v);
        }
        Ok(())
    }
}
