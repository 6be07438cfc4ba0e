//! The Contact Model Assignment Table (reference §5.1): which model, with
//! which properties and methods, a new contact receives.
//!
//! Ordered entries with a range come first (the first match wins); otherwise
//! the default slot of the contact's type (PFC's ball-ball, ball-facet,
//! ball-pebble, pebble-pebble, pebble-facet; a pebble type without a slot of
//! its own takes its kind's, ball-ball or ball-facet); with neither, `null`.
//!
//! A slot stores a prototype slot row, so any model (built-in or plugin)
//! is configured the same way; new per-slot settings go in [`CmatSlot`]
//! and are applied in `World::install` (`model/assign.rs`).

use super::contact::EndsType;
use super::range::Range;
use crate::contact_models::Registry;
use serde::{Deserialize, Serialize};

/// A configured model: what a new contact gets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CmatSlot {
    /// Model id.
    pub model: usize,
    /// Prototype slot row (properties set, state zero).
    pub row: Vec<f64>,
    /// Inheritance flags per property index.
    pub inherit: u64,
    /// Methods run at creation: (method index, argument values).
    pub methods: Vec<(usize, Vec<Option<f64>>)>,
    /// Extra proximity (search) distance for contacts of this entry.
    pub proximity: f64,
}

impl CmatSlot {
    /// A slot with the model's defaults and every inheritable property inheriting.
    pub fn new(reg: &Registry, model: usize) -> CmatSlot {
        let m = reg.get(model).get();
        let mut row = vec![0.0; m.slots()];
        m.init(&mut row);
        let mut inherit = 0u64;
        for (i, p) in m.props().iter().enumerate() {
            if p.inherit.is_some() && i < 64 {
                inherit |= 1 << i;
            }
        }
        CmatSlot {
            model,
            row,
            inherit,
            methods: Vec::new(),
            proximity: 0.0,
        }
    }
}

/// The table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cmat {
    /// Default slot per contact kind (ball-ball, ball-facet).
    pub defaults: [Option<CmatSlot>; 2],
    /// Ordered entries with their ranges.
    pub entries: Vec<(CmatSlot, Range)>,
    /// Default slots of the pebble types (ball-pebble, pebble-pebble,
    /// pebble-facet; `None`: the kind's default).
    #[serde(default)]
    pub pebble_defaults: [Option<CmatSlot>; 3],
}

/// Where a pebble type's own default sits in [`Cmat::pebble_defaults`].
fn pebble_index(t: EndsType) -> Option<usize> {
    match t {
        EndsType::BallPebble => Some(0),
        EndsType::PebblePebble => Some(1),
        EndsType::PebbleFacet => Some(2),
        EndsType::BallBall | EndsType::BallFacet => None,
    }
}

impl Cmat {
    /// The default slot a contact of type `t` gets.
    pub fn default_for(&self, t: EndsType) -> Option<&CmatSlot> {
        pebble_index(t)
            .and_then(|i| self.pebble_defaults[i].as_ref())
            .or(self.defaults[t.kind().index()].as_ref())
    }
    /// The slot set for type `t` itself (`None` for a pebble type that
    /// takes its kind's).
    pub fn own_default(&self, t: EndsType) -> Option<&CmatSlot> {
        match pebble_index(t) {
            Some(i) => self.pebble_defaults[i].as_ref(),
            None => self.defaults[t.kind().index()].as_ref(),
        }
    }
    /// Sets type `t`'s default slot.
    pub fn set_default(&mut self, t: EndsType, slot: Option<CmatSlot>) {
        match pebble_index(t) {
            Some(i) => self.pebble_defaults[i] = slot,
            None => self.defaults[t.kind().index()] = slot,
        }
    }
    /// Every default slot set.
    pub fn defaults_mut(&mut self) -> impl Iterator<Item = &mut CmatSlot> {
        self.defaults
            .iter_mut()
            .chain(self.pebble_defaults.iter_mut())
            .flatten()
    }
    /// The widest slot row any slot of the table gives a new contact.
    pub fn max_slots(&self, reg: &Registry) -> usize {
        self.defaults
            .iter()
            .chain(&self.pebble_defaults)
            .flatten()
            .chain(self.entries.iter().map(|(s, _)| s))
            .map(|s| reg.get(s.model).get().slots())
            .max()
            .unwrap_or(0)
    }
}
