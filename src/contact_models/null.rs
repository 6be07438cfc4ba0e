//! The `null` model: a contact that never carries force.
//!
//! Contacts get it when the CMAT has no entry for them (reference §5.1).

use super::{ContactModel, FdInput, FdOutput, PropDef, Stiffness};

/// No interaction; never active.
#[derive(Clone, Copy, Debug, Default)]
pub struct Null;

impl ContactModel for Null {
    fn name(&self) -> &'static str {
        "null"
    }
    fn props(&self) -> &'static [PropDef] {
        &[]
    }
    fn slots(&self) -> usize {
        0
    }
    fn help(&self) -> &'static str {
        "null: no interaction; the contact exists but is never active."
    }
    fn activity_distance(&self, _s: &[f64]) -> f64 {
        f64::NEG_INFINITY
    }
    fn is_active(&self, _s: &[f64], _gap: f64) -> bool {
        false
    }
    fn force_displacement(&self, _s: &mut [f64], _inp: &FdInput, out: &mut FdOutput) {
        *out = FdOutput::default();
    }
    fn deactivate(&self, _s: &mut [f64]) {}
    fn stiffness(&self, _s: &[f64], _dt: f64) -> Stiffness {
        Stiffness::default()
    }
}
