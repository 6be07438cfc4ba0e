//! Balls (discs of unit thickness) stored as a structure of arrays.
//!
//! Storage index and id are separate: ids are stable, storage can be re-sorted
//! or compacted. Every per-ball column has the same length; add a column by
//! adding a field here and to [`Balls::push`] and [`Balls::retain`].

use crate::math::Vec2;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};

/// Bit flags for fixed velocity components.
pub mod fix {
    /// x velocity fixed.
    pub const VX: u8 = 1;
    /// y velocity fixed.
    pub const VY: u8 = 2;
    /// spin fixed.
    pub const SPIN: u8 = 4;
}

/// All balls of a model.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Balls {
    /// Stable ids.
    pub id: Vec<u64>,
    /// Centre positions.
    pub pos: Vec<Vec2>,
    /// Velocities (at the half step, as in PFC's centred differences).
    pub vel: Vec<Vec2>,
    /// Spins (rad/s, counter-clockwise).
    pub spin: Vec<f64>,
    /// Radii.
    pub radius: Vec<f64>,
    /// Densities (mass per unit area, unit thickness).
    pub density: Vec<f64>,
    /// Local damping coefficients.
    pub damp: Vec<f64>,
    /// Sum of contact forces (stage 42).
    pub force_contact: Vec<Vec2>,
    /// Sum of contact moments.
    pub moment_contact: Vec<f64>,
    /// Applied forces.
    pub force_app: Vec<Vec2>,
    /// Applied moments.
    pub moment_app: Vec<f64>,
    /// Accumulated displacement.
    pub disp: Vec<Vec2>,
    /// Accumulated rotation (rad).
    pub rotation: Vec<f64>,
    /// Fixed components ([`fix`]).
    pub fixed: Vec<u8>,
    /// Inertial mass factor (1 unless timestep scaling is on).
    pub mass_scale: Vec<f64>,
    /// Inertia factor (1 unless timestep scaling is on).
    pub moi_scale: Vec<f64>,
    /// Unbalanced force of the last law-of-motion step (for ratios, `force_unbal`).
    pub force_unbal: Vec<Vec2>,
    /// Groups: (slot, name) pairs.
    pub groups: Vec<Vec<(String, String)>>,
    /// Surface properties by name (NaN = not set on that ball).
    #[serde(with = "crate::output::save::nan_map")]
    pub props: BTreeMap<String, Vec<f64>>,
    #[serde(skip)]
    index: HashMap<u64, usize>,
}

/// What is needed to add one ball.
#[derive(Clone, Debug)]
pub struct NewBall {
    /// Id.
    pub id: u64,
    /// Position.
    pub pos: Vec2,
    /// Radius.
    pub radius: f64,
    /// Group name in the default slot, if any.
    pub group: Option<(String, String)>,
}

impl Balls {
    /// Number of balls.
    #[inline]
    pub fn len(&self) -> usize {
        self.id.len()
    }
    /// True when there are no balls.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
    /// Storage index of the ball with this id.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.index.get(&id).copied()
    }
    /// Rebuilds the id → index map (after deserialising).
    pub fn rebuild_index(&mut self) {
        self.index = self.id.iter().enumerate().map(|(i, &id)| (id, i)).collect();
    }
    /// Next free id (one more than the largest).
    pub fn next_id(&self) -> u64 {
        self.id.iter().copied().max().unwrap_or(0) + 1
    }
    /// Mass ρπr² (unit thickness).
    #[inline]
    pub fn mass(&self, i: usize) -> f64 {
        self.density[i] * std::f64::consts::PI * self.radius[i] * self.radius[i]
    }
    /// Moment of inertia ½mr².
    #[inline]
    pub fn moi(&self, i: usize) -> f64 {
        0.5 * self.mass(i) * self.radius[i] * self.radius[i]
    }
    /// Appends a ball with PFC's defaults (density 0 until set, damping 0).
    pub fn push(&mut self, b: NewBall) {
        let i = self.id.len();
        self.index.insert(b.id, i);
        self.id.push(b.id);
        self.pos.push(b.pos);
        self.vel.push(Vec2::ZERO);
        self.spin.push(0.0);
        self.radius.push(b.radius);
        self.density.push(0.0);
        self.damp.push(0.0);
        self.force_contact.push(Vec2::ZERO);
        self.moment_contact.push(0.0);
        self.force_app.push(Vec2::ZERO);
        self.moment_app.push(0.0);
        self.disp.push(Vec2::ZERO);
        self.rotation.push(0.0);
        self.fixed.push(0);
        self.mass_scale.push(1.0);
        self.moi_scale.push(1.0);
        self.force_unbal.push(Vec2::ZERO);
        self.groups.push(b.group.into_iter().collect());
        for col in self.props.values_mut() {
            col.push(f64::NAN);
        }
    }
    /// Keeps the balls for which `keep[i]` is true, preserving order; returns
    /// the map old index → new index.
    pub fn retain(&mut self, keep: &[bool]) -> Vec<Option<usize>> {
        let mut map = Vec::with_capacity(keep.len());
        let mut n = 0;
        for &k in keep {
            map.push(if k {
                n += 1;
                Some(n - 1)
            } else {
                None
            });
        }
        fn filt<T>(v: &mut Vec<T>, keep: &[bool]) {
            let mut it = keep.iter();
            v.retain(|_| *it.next().unwrap_or(&false));
        }
        filt(&mut self.id, keep);
        filt(&mut self.pos, keep);
        filt(&mut self.vel, keep);
        filt(&mut self.spin, keep);
        filt(&mut self.radius, keep);
        filt(&mut self.density, keep);
        filt(&mut self.damp, keep);
        filt(&mut self.force_contact, keep);
        filt(&mut self.moment_contact, keep);
        filt(&mut self.force_app, keep);
        filt(&mut self.moment_app, keep);
        filt(&mut self.disp, keep);
        filt(&mut self.rotation, keep);
        filt(&mut self.fixed, keep);
        filt(&mut self.mass_scale, keep);
        filt(&mut self.moi_scale, keep);
        filt(&mut self.force_unbal, keep);
        filt(&mut self.groups, keep);
        for col in self.props.values_mut() {
            filt(col, keep);
        }
        self.rebuild_index();
        map
    }
    /// Surface property `name` of ball `i`, if set.
    pub fn prop(&self, name: &str, i: usize) -> Option<f64> {
        self.props
            .get(name)
            .and_then(|c| c.get(i).copied())
            .filter(|v| !v.is_nan())
    }
    /// Sets surface property `name` of ball `i`.
    pub fn set_prop(&mut self, name: &str, i: usize, v: f64) {
        let n = self.len();
        let col = self
            .props
            .entry(name.to_string())
            .or_insert_with(|| vec![f64::NAN; n]);
        col[i] = v;
    }
    /// True when ball `i` is in group `name` (in `slot`, or any slot).
    pub fn in_group(&self, i: usize, name: &str, slot: Option<&str>) -> bool {
        self.groups[i]
            .iter()
            .any(|(s, g)| g == name && slot.is_none_or(|sl| sl.eq_ignore_ascii_case(s)))
    }
    /// Puts ball `i` in group `name` in `slot` (replacing that slot's group).
    pub fn set_group(&mut self, i: usize, name: &str, slot: &str) {
        let g = &mut self.groups[i];
        if let Some(e) = g.iter_mut().find(|(s, _)| s.eq_ignore_ascii_case(slot)) {
            e.1 = name.to_string();
        } else {
            g.push((slot.to_string(), name.to_string()));
        }
    }
    /// The group of ball `i` in the default slot (or the first one), "" if none.
    pub fn group_name(&self, i: usize) -> &str {
        let g = &self.groups[i];
        g.iter()
            .find(|(s, _)| s == "Default")
            .or(g.first())
            .map(|(_, n)| n.as_str())
            .unwrap_or("")
    }
}
