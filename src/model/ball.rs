//! Balls (discs of unit thickness) stored as a structure of arrays.
//!
//! Storage index and id are separate: ids are stable, storage can be re-sorted
//! or compacted. Every per-ball column has the same length. Add a column by
//! adding a field: [`Balls::push`], [`Balls::retain`], [`Balls::columns_agree`]
//! and the `Clone` impl take every field apart by name, so the compiler
//! lists each place the new column must be handled. `clone_from` reuses the
//! columns' memory, which is how a rollback checkpoint copies all balls
//! without allocating in the steady cycle.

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
#[derive(Debug, Default, Serialize, Deserialize)]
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
    pub groups: Vec<Vec<GroupEntry>>,
    /// Surface properties by name (NaN = not set on that ball).
    #[serde(with = "crate::serde_util::nan_map")]
    pub props: BTreeMap<String, Vec<f64>>,
    #[serde(skip)]
    index: HashMap<u64, usize>,
}

/// One group membership of a ball: the group `name` in `slot` (saved as
/// the pair `[slot, name]`).
#[derive(Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "(String, String)", into = "(String, String)")]
pub struct GroupEntry {
    /// Slot (`Default` unless given).
    pub slot: String,
    /// Group name.
    pub name: String,
}

impl Clone for GroupEntry {
    fn clone(&self) -> Self {
        GroupEntry {
            slot: self.slot.clone(),
            name: self.name.clone(),
        }
    }
    fn clone_from(&mut self, o: &Self) {
        self.slot.clone_from(&o.slot);
        self.name.clone_from(&o.name);
    }
}

impl From<(String, String)> for GroupEntry {
    fn from((slot, name): (String, String)) -> Self {
        GroupEntry { slot, name }
    }
}

impl From<GroupEntry> for (String, String) {
    fn from(g: GroupEntry) -> Self {
        (g.slot, g.name)
    }
}

/// `dst.clone_from(src)` for a map of named values, reusing `dst`'s nodes
/// and values when both have the same names (the usual case).
pub(crate) fn clone_map_from<V: Clone>(dst: &mut BTreeMap<String, V>, src: &BTreeMap<String, V>) {
    if dst.keys().eq(src.keys()) {
        for (d, s) in dst.values_mut().zip(src.values()) {
            d.clone_from(s);
        }
    } else {
        *dst = src.clone();
    }
}

impl Clone for Balls {
    fn clone(&self) -> Self {
        let mut b = Balls::default();
        b.clone_from(self);
        b
    }
    fn clone_from(&mut self, o: &Self) {
        let Balls {
            id,
            pos,
            vel,
            spin,
            radius,
            density,
            damp,
            force_contact,
            moment_contact,
            force_app,
            moment_app,
            disp,
            rotation,
            fixed,
            mass_scale,
            moi_scale,
            force_unbal,
            groups,
            props,
            index,
        } = self;
        id.clone_from(&o.id);
        pos.clone_from(&o.pos);
        vel.clone_from(&o.vel);
        spin.clone_from(&o.spin);
        radius.clone_from(&o.radius);
        density.clone_from(&o.density);
        damp.clone_from(&o.damp);
        force_contact.clone_from(&o.force_contact);
        moment_contact.clone_from(&o.moment_contact);
        force_app.clone_from(&o.force_app);
        moment_app.clone_from(&o.moment_app);
        disp.clone_from(&o.disp);
        rotation.clone_from(&o.rotation);
        fixed.clone_from(&o.fixed);
        mass_scale.clone_from(&o.mass_scale);
        moi_scale.clone_from(&o.moi_scale);
        force_unbal.clone_from(&o.force_unbal);
        groups.clone_from(&o.groups);
        clone_map_from(props, &o.props);
        index.clone_from(&o.index);
    }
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
        let Balls {
            id,
            pos,
            vel,
            spin,
            radius,
            density,
            damp,
            force_contact,
            moment_contact,
            force_app,
            moment_app,
            disp,
            rotation,
            fixed,
            mass_scale,
            moi_scale,
            force_unbal,
            groups,
            props,
            index,
        } = self;
        index.insert(b.id, id.len());
        id.push(b.id);
        pos.push(b.pos);
        vel.push(Vec2::ZERO);
        spin.push(0.0);
        radius.push(b.radius);
        density.push(0.0);
        damp.push(0.0);
        force_contact.push(Vec2::ZERO);
        moment_contact.push(0.0);
        force_app.push(Vec2::ZERO);
        moment_app.push(0.0);
        disp.push(Vec2::ZERO);
        rotation.push(0.0);
        fixed.push(0);
        mass_scale.push(1.0);
        moi_scale.push(1.0);
        force_unbal.push(Vec2::ZERO);
        groups.push(b.group.into_iter().map(GroupEntry::from).collect());
        for col in props.values_mut() {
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
        let Balls {
            id,
            pos,
            vel,
            spin,
            radius,
            density,
            damp,
            force_contact,
            moment_contact,
            force_app,
            moment_app,
            disp,
            rotation,
            fixed,
            mass_scale,
            moi_scale,
            force_unbal,
            groups,
            props,
            index: _,
        } = self;
        filt(id, keep);
        filt(pos, keep);
        filt(vel, keep);
        filt(spin, keep);
        filt(radius, keep);
        filt(density, keep);
        filt(damp, keep);
        filt(force_contact, keep);
        filt(moment_contact, keep);
        filt(force_app, keep);
        filt(moment_app, keep);
        filt(disp, keep);
        filt(rotation, keep);
        filt(fixed, keep);
        filt(mass_scale, keep);
        filt(moi_scale, keep);
        filt(force_unbal, keep);
        filt(groups, keep);
        for col in props.values_mut() {
            filt(col, keep);
        }
        self.rebuild_index();
        map
    }
    /// Whether every column has one value per ball (a save file could say
    /// otherwise).
    pub fn columns_agree(&self) -> bool {
        let Balls {
            id,
            pos,
            vel,
            spin,
            radius,
            density,
            damp,
            force_contact,
            moment_contact,
            force_app,
            moment_app,
            disp,
            rotation,
            fixed,
            mass_scale,
            moi_scale,
            force_unbal,
            groups,
            props,
            index: _,
        } = self;
        let n = id.len();
        [
            pos.len(),
            vel.len(),
            spin.len(),
            radius.len(),
            density.len(),
            damp.len(),
            force_contact.len(),
            moment_contact.len(),
            force_app.len(),
            moment_app.len(),
            disp.len(),
            rotation.len(),
            fixed.len(),
            mass_scale.len(),
            moi_scale.len(),
            force_unbal.len(),
            groups.len(),
        ]
        .iter()
        .all(|&c| c == n)
            && props.values().all(|c| c.len() == n)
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
            .any(|e| e.name == name && slot.is_none_or(|sl| sl.eq_ignore_ascii_case(&e.slot)))
    }
    /// Puts ball `i` in group `name` in `slot` (replacing that slot's group).
    pub fn set_group(&mut self, i: usize, name: &str, slot: &str) {
        let g = &mut self.groups[i];
        if let Some(e) = g.iter_mut().find(|e| e.slot.eq_ignore_ascii_case(slot)) {
            e.name = name.to_string();
        } else {
            g.push(GroupEntry {
                slot: slot.to_string(),
                name: name.to_string(),
            });
        }
    }
    /// The group of ball `i` in the default slot (or the first one), "" if none.
    pub fn group_name(&self, i: usize) -> &str {
        let g = &self.groups[i];
        g.iter()
            .find(|e| e.slot == "Default")
            .or(g.first())
            .map(|e| e.name.as_str())
            .unwrap_or("")
    }
}
