//! Balls (discs of unit thickness) stored as a structure of arrays.
//!
//! Storage index and id are separate: ids are stable, storage can be re-sorted
//! or compacted. Every per-ball column has the same length. Add a column by
//! adding a field and its name to `with_columns!`: [`Balls::push`] (which
//! gives it its type's default; set another there), [`Balls::retain`],
//! [`Balls::columns_agree`] and the `Clone` impl take every field apart by
//! name, so a column missing from the list does not compile. `clone_from` reuses the
//! columns' memory, which is how a rollback checkpoint copies all balls
//! without allocating in the steady cycle.

use crate::math::Vec2;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use thin_vec::ThinVec;

/// Bit flags for fixed velocity components.
pub mod fix {
    /// x velocity fixed.
    pub const VX: u8 = 1;
    /// y velocity fixed.
    pub const VY: u8 = 2;
    /// spin fixed.
    pub const SPIN: u8 = 4;
    /// A clump's pebble: moved with its clump, not by the balls' law of
    /// motion (set with the three above).
    pub const PEBBLE: u8 = 8;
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
    /// Applied forces, per ball once one is set; empty (every applied
    /// force and moment zero) before, as in most scenes: 24 bytes per ball
    /// saved ([`Balls::force_app`], [`Balls::set_force_app`]).
    #[serde(default)]
    pub(crate) force_app: Vec<Vec2>,
    /// Applied moments, with `force_app` (empty: all zero).
    #[serde(default)]
    pub(crate) moment_app: Vec<f64>,
    /// Accumulated displacement.
    pub disp: Vec<Vec2>,
    /// Accumulated rotation (rad).
    pub rotation: Vec<f64>,
    /// Fixed components ([`fix`]).
    pub fixed: Vec<u8>,
    /// Inertial mass factor per ball while timestep scaling is on; empty
    /// (every factor 1) otherwise, as in most scenes: 8 bytes per ball
    /// saved ([`Balls::mass_scale`], [`Balls::set_scales`]).
    #[serde(default)]
    pub(crate) mass_scale: Vec<f64>,
    /// Inertia factor per ball, with `mass_scale` (empty: every factor 1).
    #[serde(default)]
    pub(crate) moi_scale: Vec<f64>,
    /// Groups: (slot, name) pairs (a thin vector: one pointer per ball,
    /// no allocation for a ball in no group).
    pub groups: Vec<ThinVec<GroupEntry>>,
    /// Surface properties by name (NaN = not set on that ball).
    #[serde(with = "crate::serde_util::nan_map")]
    pub props: BTreeMap<String, Vec<f64>>,
    #[serde(skip)]
    index: IdIndex,
}

/// Id → storage index (of balls, and of clumps). Ids are nearly always ascending in storage order
/// (assigned one above the largest, and deletions keep the order): then a
/// binary search of the id column finds them and no map is kept (it would
/// cost about 30 bytes per ball); a map is built only once a ball is
/// stored out of id order.
#[derive(Clone, Debug, Default)]
pub(crate) struct IdIndex {
    /// The map, while `unordered`.
    map: HashMap<u64, usize>,
    /// The ids are not ascending in storage order.
    unordered: bool,
}

impl IdIndex {
    /// The storage index of `id` in `ids`.
    pub(crate) fn get(&self, ids: &[u64], id: u64) -> Option<usize> {
        if self.unordered {
            self.map.get(&id).copied()
        } else {
            ids.binary_search(&id).ok()
        }
    }
    /// Entry `i` (the last, `ids[i]`) was appended.
    pub(crate) fn appended(&mut self, ids: &[u64], i: usize) {
        let id = ids[i];
        if self.unordered {
            self.map.insert(id, i);
        } else if i > 0 && ids[i - 1] >= id {
            self.rebuild(ids);
        }
    }
    /// Rebuilds the lookup from the id column.
    pub(crate) fn rebuild(&mut self, ids: &[u64]) {
        self.unordered = !ids.windows(2).all(|w| w[0] < w[1]);
        self.map = if self.unordered {
            ids.iter().enumerate().map(|(i, &id)| (id, i)).collect()
        } else {
            HashMap::new()
        };
    }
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

/// Calls `$m!(self-pattern ...)` with the name of every per-ball column
/// vector, so that each whole-column operation lists them once; the
/// destructuring in each makes a column added to [`Balls`] but not here a
/// compile error.
macro_rules! with_columns {
    ($m:ident!($($arg:tt)*)) => {
        $m!($($arg)* [id, pos, vel, spin, radius, density, damp, force_contact,
            moment_contact, disp, rotation, fixed, groups])
    };
}

impl Clone for Balls {
    fn clone(&self) -> Self {
        let mut b = Balls::default();
        b.clone_from(self);
        b
    }
    fn clone_from(&mut self, o: &Self) {
        macro_rules! copy {
            ($s:ident, $o:ident [$($c:ident),*]) => {{
                let Balls { $($c,)* force_app, moment_app, mass_scale, moi_scale, props, index } = $s;
                $( $c.clone_from(&$o.$c); )*
                force_app.clone_from(&$o.force_app);
                moment_app.clone_from(&$o.moment_app);
                mass_scale.clone_from(&$o.mass_scale);
                moi_scale.clone_from(&$o.moi_scale);
                clone_map_from(props, &$o.props);
                index.clone_from(&$o.index);
            }};
        }
        with_columns!(copy!(self, o));
    }
}

/// Two optional columns kept together (the applied loads, the inertia
/// factors): `None` while they are empty. A free function so that a caller
/// can borrow these two fields while it changes others.
pub(crate) fn optional_pair<'a, A, B>(a: &'a [A], b: &'a [B]) -> Option<(&'a [A], &'a [B])> {
    (!a.is_empty()).then_some((a, b))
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
        self.index.get(&self.id, id)
    }
    /// Rebuilds the id → index lookup (after deserialising or reordering).
    pub fn rebuild_index(&mut self) {
        self.index.rebuild(&self.id);
    }
    /// Next free id (one more than the largest).
    pub fn next_id(&self) -> u64 {
        self.id
            .iter()
            .copied()
            .filter(|&id| id < crate::model::clump::PEBBLE_ID_BASE)
            .max()
            .unwrap_or(0)
            + 1
    }
    /// Mass ρπr² (unit thickness).
    #[inline]
    pub fn mass(&self, i: usize) -> f64 {
        self.density[i] * std::f64::consts::PI * self.radius[i] * self.radius[i]
    }
    /// Unbalanced force on ball `i` under gravity `g`: the contact forces
    /// of the last force stage plus gravity and the applied force (what the
    /// law of motion accelerates the ball by, before local damping; derived,
    /// not stored).
    #[inline]
    pub fn force_unbalanced(&self, i: usize, g: Vec2) -> Vec2 {
        self.force_contact[i] + (g * self.mass(i) + self.force_app(i))
    }
    /// Moment of inertia ½mr².
    #[inline]
    pub fn moi(&self, i: usize) -> f64 {
        0.5 * self.mass(i) * self.radius[i] * self.radius[i]
    }
    /// Applied force on ball `i` (zero unless set).
    #[inline]
    pub fn force_app(&self, i: usize) -> Vec2 {
        self.force_app.get(i).copied().unwrap_or(Vec2::ZERO)
    }
    /// Applied moment on ball `i` (zero unless set).
    #[inline]
    pub fn moment_app(&self, i: usize) -> f64 {
        self.moment_app.get(i).copied().unwrap_or(0.0)
    }
    /// The applied forces and moments of every ball, `None` while none was
    /// set (no columns kept).
    #[inline]
    pub fn applied(&self) -> Option<(&[Vec2], &[f64])> {
        optional_pair(&self.force_app, &self.moment_app)
    }
    /// Makes the applied-load columns (all zero) if there are none.
    fn applied_columns(&mut self) {
        if self.force_app.is_empty() {
            let n = self.len();
            self.force_app = vec![Vec2::ZERO; n];
            self.moment_app = vec![0.0; n];
        }
    }
    /// Sets the applied force on ball `i` (the columns are made, every
    /// other load zero, the first time one is set).
    pub fn set_force_app(&mut self, i: usize, f: Vec2) {
        self.applied_columns();
        self.force_app[i] = f;
    }
    /// Every applied load back to zero (the columns given back).
    pub fn clear_applied(&mut self) {
        self.force_app = Vec::new();
        self.moment_app = Vec::new();
    }
    /// Sets the applied moment on ball `i` (as [`Balls::set_force_app`]).
    pub fn set_moment_app(&mut self, i: usize, m: f64) {
        self.applied_columns();
        self.moment_app[i] = m;
    }
    /// Inertial mass factor of ball `i` (1 unless timestep scaling set it).
    #[inline]
    pub fn mass_scale(&self, i: usize) -> f64 {
        self.mass_scale.get(i).copied().unwrap_or(1.0)
    }
    /// Inertia factor of ball `i` (1 unless timestep scaling set it).
    #[inline]
    pub fn moi_scale(&self, i: usize) -> f64 {
        self.moi_scale.get(i).copied().unwrap_or(1.0)
    }
    /// The factors of every ball, `None` while all are 1 (no columns kept).
    #[inline]
    pub fn scales(&self) -> Option<(&[f64], &[f64])> {
        optional_pair(&self.mass_scale, &self.moi_scale)
    }
    /// Sets the inertial mass and inertia factors of ball `i` (the columns
    /// are made, every other factor 1, the first time one differs from 1).
    pub fn set_scales(&mut self, i: usize, mass: f64, moi: f64) {
        if self.mass_scale.is_empty() {
            if mass == 1.0 && moi == 1.0 {
                return;
            }
            let n = self.len();
            self.mass_scale = vec![1.0; n];
            self.moi_scale = vec![1.0; n];
        }
        self.mass_scale[i] = mass;
        self.moi_scale[i] = moi;
    }
    /// Every factor back to 1 (the columns given back).
    pub fn clear_scales(&mut self) {
        self.mass_scale = Vec::new();
        self.moi_scale = Vec::new();
    }
    /// Makes room for `n` more balls in every column, exactly (so a bed
    /// imported or generated at once leaves no spare capacity from doubling).
    pub fn reserve_exact(&mut self, n: usize) {
        macro_rules! reserve {
            ($s:ident, $n:ident [$($c:ident),*]) => {{
                let Balls { $($c,)* force_app, moment_app, mass_scale, moi_scale, props, index } = $s;
                $( $c.reserve_exact($n); )*
                if !force_app.is_empty() {
                    force_app.reserve_exact($n);
                    moment_app.reserve_exact($n);
                }
                if !mass_scale.is_empty() {
                    mass_scale.reserve_exact($n);
                    moi_scale.reserve_exact($n);
                }
                for col in props.values_mut() {
                    col.reserve_exact($n);
                }
                if index.unordered {
                    index.map.reserve($n);
                }
            }};
        }
        with_columns!(reserve!(self, n));
    }
    /// Appends a ball with PFC's defaults (density 0 until set, damping 0,
    /// no inertia scaling).
    pub fn push(&mut self, b: NewBall) {
        macro_rules! push_default {
            ($s:ident [$($c:ident),*]) => {{
                let Balls { $($c,)* force_app, moment_app, mass_scale, moi_scale, props, index: _ } = $s;
                $( $c.push(Default::default()); )*
                if !force_app.is_empty() {
                    force_app.push(Vec2::ZERO);
                    moment_app.push(0.0);
                }
                if !mass_scale.is_empty() {
                    mass_scale.push(1.0);
                    moi_scale.push(1.0);
                }
                for col in props.values_mut() {
                    col.push(f64::NAN);
                }
            }};
        }
        let i = self.id.len();
        with_columns!(push_default!(self));
        self.id[i] = b.id;
        self.index.appended(&self.id, i);
        self.pos[i] = b.pos;
        self.radius[i] = b.radius;
        self.groups[i] = b.group.into_iter().map(GroupEntry::from).collect();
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
        macro_rules! keep_rows {
            ($s:ident, $keep:ident [$($c:ident),*]) => {{
                let Balls { $($c,)* force_app, moment_app, mass_scale, moi_scale, props, index: _ } = $s;
                $( filt($c, $keep); )*
                if !force_app.is_empty() {
                    filt(force_app, $keep);
                    filt(moment_app, $keep);
                }
                if !mass_scale.is_empty() {
                    filt(mass_scale, $keep);
                    filt(moi_scale, $keep);
                }
                for col in props.values_mut() {
                    filt(col, $keep);
                }
            }};
        }
        with_columns!(keep_rows!(self, keep));
        self.rebuild_index();
        map
    }
    /// Whether every column has one value per ball (a save file could say
    /// otherwise).
    pub fn columns_agree(&self) -> bool {
        macro_rules! lengths {
            ($s:ident [$($c:ident),*]) => {{
                let Balls { $($c,)* force_app, moment_app, mass_scale, moi_scale, props, index: _ } = $s;
                let n = $s.id.len();
                let scales = mass_scale.len() == moi_scale.len()
                    && (mass_scale.is_empty() || mass_scale.len() == n);
                let applied = force_app.len() == moment_app.len()
                    && (force_app.is_empty() || force_app.len() == n);
                [$( $c.len() ),*].iter().all(|&c| c == n)
                    && scales
                    && applied
                    && props.values().all(|c| c.len() == n)
            }};
        }
        with_columns!(lengths!(self))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn add(b: &mut Balls, id: u64) {
        b.push(NewBall {
            id,
            pos: Vec2::new(id as f64, 0.0),
            radius: 1.0,
            group: None,
        });
    }

    #[test]
    fn scale_columns_exist_only_while_a_factor_differs_from_one() {
        let mut b = Balls::default();
        for id in 1..=3 {
            add(&mut b, id);
        }
        b.set_scales(0, 1.0, 1.0);
        assert!(b.scales().is_none(), "factors of 1 keep no columns");
        b.set_scales(1, 2.0, 3.0);
        assert_eq!(
            b.scales(),
            Some((&[1.0, 2.0, 1.0][..], &[1.0, 3.0, 1.0][..]))
        );
        add(&mut b, 4);
        assert_eq!((b.mass_scale(3), b.moi_scale(3)), (1.0, 1.0));
        assert!(b.columns_agree());
        b.retain(&[false, true, true, true]);
        assert_eq!((b.mass_scale(0), b.moi_scale(0)), (2.0, 3.0));
        assert!(b.columns_agree());
        // A save keeps the factors; one written with full columns of 1 (as
        // before the columns were optional) reads the same.
        let back: Balls = serde_json::from_str(&serde_json::to_string(&b).unwrap()).unwrap();
        assert_eq!(back.scales(), b.scales());
        b.clear_scales();
        assert!(b.scales().is_none() && b.columns_agree());
        assert_eq!(b.mass_scale(2), 1.0);
        let mut one_columns = serde_json::to_value(&b).unwrap();
        one_columns["mass_scale"] = serde_json::json!([1.0, 1.0, 1.0]);
        one_columns["moi_scale"] = serde_json::json!([1.0, 1.0, 1.0]);
        let old: Balls = serde_json::from_value(one_columns).unwrap();
        assert!(old.columns_agree() && old.mass_scale(1) == 1.0);
        // Columns of another length are refused by the save's check.
        let mut bad = serde_json::to_value(&b).unwrap();
        bad["mass_scale"] = serde_json::json!([1.0]);
        bad["moi_scale"] = serde_json::json!([1.0]);
        let bad: Balls = serde_json::from_value(bad).unwrap();
        assert!(!bad.columns_agree());
    }

    #[test]
    fn applied_load_columns_exist_only_once_a_load_is_set() {
        let mut b = Balls::default();
        for id in 1..=3 {
            add(&mut b, id);
        }
        assert!(b.applied().is_none());
        assert_eq!((b.force_app(1), b.moment_app(1)), (Vec2::ZERO, 0.0));
        b.set_moment_app(2, 5.0);
        assert_eq!(
            b.applied(),
            Some((&[Vec2::ZERO; 3][..], &[0.0, 0.0, 5.0][..]))
        );
        b.set_force_app(0, Vec2::new(1.0, -2.0));
        add(&mut b, 4);
        assert!(b.columns_agree());
        assert_eq!((b.force_app(3), b.moment_app(3)), (Vec2::ZERO, 0.0));
        b.retain(&[true, false, true, true]);
        assert_eq!(b.force_app(0), Vec2::new(1.0, -2.0));
        assert_eq!(b.moment_app(1), 5.0);
        // The unbalanced force reads the applied force either way.
        let g = Vec2::new(0.0, -9.81);
        assert_eq!(
            b.force_unbalanced(0, g),
            b.force_contact[0] + (g * b.mass(0) + Vec2::new(1.0, -2.0))
        );
        let back: Balls = serde_json::from_str(&serde_json::to_string(&b).unwrap()).unwrap();
        assert_eq!(back.applied(), b.applied());
        b.clear_applied();
        assert!(b.applied().is_none() && b.columns_agree());
    }

    #[test]
    fn ids_are_found_in_and_out_of_storage_order() {
        let mut b = Balls::default();
        for id in [1, 2, 5, 9] {
            add(&mut b, id);
        }
        // Ascending: found by binary search, no map kept.
        assert!(!b.index.unordered && b.index.map.is_empty());
        assert_eq!(
            [1, 2, 5, 9, 3].map(|id| b.index_of(id)),
            [Some(0), Some(1), Some(2), Some(3), None]
        );
        // Stored out of order: the map takes over.
        add(&mut b, 4);
        assert!(b.index.unordered);
        assert_eq!(b.index_of(4), Some(4));
        assert_eq!(b.index_of(9), Some(3));
        // Deleting the out-of-order ball makes the ids ascending again.
        let map = b.retain(&[true, false, true, true, false]);
        assert_eq!(map, vec![Some(0), None, Some(1), Some(2), None]);
        assert!(!b.index.unordered && b.index.map.is_empty());
        assert_eq!(
            [1, 2, 5, 9].map(|id| b.index_of(id)),
            [Some(0), None, Some(1), Some(2)]
        );
    }
}
