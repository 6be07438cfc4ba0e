//! The Contact Model Assignment Table (reference §5.1): which model, with
//! which properties and methods, a new contact receives.
//!
//! Ordered entries with a range come first (the first match wins); otherwise
//! the default slot of the contact's kind; with neither, `null`.
//!
//! A slot stores a prototype slot row, so any model (built-in or plugin)
//! is configured the same way; new per-slot settings go in [`CmatSlot`]
//! and are applied in `World::install` (`model/assign.rs`).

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
}

impl Cmat {
    /// The widest slot row any slot of the table gives a new contact.
    pub fn max_slots(&self, reg: &Registry) -> usize {
        self.defaults
            .iter()
            .flatten()
            .chain(self.entries.iter().map(|(s, _)| s))
            .map(|s| reg.get(s.model).get().slots())
            .max()
            .unwrap_or(0)
    }
}
