//! Walls: rigid polylines of line-segment facets, moved kinematically.
//!
//! A wall has no mass; it moves by its velocity and spin (about its centroid
//! unless a rotation centre is set) and reports the force the bodies exert on
//! it. A ball meets a wall through one contact at the closest point over all
//! facets (facet ends included).
//!
//! To add a wall shape (circle, line of several facets), build its vertex
//! list in `command/wall.rs` and add a [`Wall`] with `World::add_wall`;
//! detection and the cycle only see facets. A new field goes into the
//! `Clone` impl too (it takes every field apart by name), whose
//! `clone_from` reuses memory so a rollback checkpoint does not allocate.

use super::ball::clone_map_from;
use super::servo::Servo;
use crate::math::{closest_on_segment, Vec2};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One wall.
#[derive(Debug, Serialize, Deserialize)]
pub struct Wall {
    /// Stable id.
    pub id: u64,
    /// Name (`boxWallBottom1`, ...).
    pub name: String,
    /// Group name in the default slot ("" for none).
    pub group: String,
    /// Groups in other slots: slot → name (`wall group 'g' slot 2`).
    #[serde(default)]
    pub slots: BTreeMap<String, String>,
    /// Vertices; facet k joins vertex k and k+1.
    pub vertices: Vec<Vec2>,
    /// Translational velocity.
    pub vel: Vec2,
    /// Spin (rad/s) about the rotation centre.
    pub spin: f64,
    /// Rotation centre; the centroid of the vertices when `None`.
    pub rot_center: Option<Vec2>,
    /// Force exerted on the wall by the bodies (stage 42).
    pub force_contact: Vec2,
    /// Moment about the rotation centre exerted by the bodies.
    pub moment_contact: f64,
    /// Accumulated displacement.
    pub disp: Vec2,
    /// Accumulated rotation (rad).
    pub rotation: f64,
    /// Surface properties for inheritance.
    pub props: BTreeMap<String, f64>,
    /// The built-in servo (inactive unless `wall servo activate on`).
    #[serde(default)]
    pub servo: Servo,
}

impl Clone for Wall {
    fn clone(&self) -> Self {
        let mut w = Wall::new(self.id, String::new(), Vec::new());
        w.clone_from(self);
        w
    }
    fn clone_from(&mut self, o: &Self) {
        let Wall {
            id,
            name,
            group,
            slots,
            vertices,
            vel,
            spin,
            rot_center,
            force_contact,
            moment_contact,
            disp,
            rotation,
            props,
            servo,
        } = self;
        *id = o.id;
        name.clone_from(&o.name);
        group.clone_from(&o.group);
        clone_map_from(slots, &o.slots);
        vertices.clone_from(&o.vertices);
        *vel = o.vel;
        *spin = o.spin;
        *rot_center = o.rot_center;
        *force_contact = o.force_contact;
        *moment_contact = o.moment_contact;
        *disp = o.disp;
        *rotation = o.rotation;
        clone_map_from(props, &o.props);
        servo.clone_from(&o.servo);
    }
}

impl Wall {
    /// A wall at rest from its vertices.
    pub fn new(id: u64, name: String, vertices: Vec<Vec2>) -> Wall {
        Wall {
            id,
            name,
            group: String::new(),
            slots: BTreeMap::new(),
            vertices,
            vel: Vec2::ZERO,
            spin: 0.0,
            rot_center: None,
            force_contact: Vec2::ZERO,
            moment_contact: 0.0,
            disp: Vec2::ZERO,
            rotation: 0.0,
            props: BTreeMap::new(),
            servo: Servo::default(),
        }
    }
    /// Whether the wall is in group `name`: in slot `slot` (`Default` is
    /// the plain group), or in any slot, its name counting as a group as
    /// PFC scripts use it.
    pub fn in_group(&self, name: &str, slot: Option<&str>) -> bool {
        match slot {
            Some(s) if s.eq_ignore_ascii_case("default") => self.group == name,
            Some(s) => self.slots.get(s).is_some_and(|g| g == name),
            None => {
                self.group == name || self.name == name || self.slots.values().any(|g| g == name)
            }
        }
    }
    /// Whether `name` names this wall: its name in any case, or its name
    /// without the trailing id digits PFC scripts leave off for box walls
    /// (`vesselLeft` for `vesselLeft4`). [`Wall::is_named`] is the first test.
    pub fn answers_to(&self, name: &str) -> bool {
        let n = &self.name;
        self.is_named(name)
            || (n.len() > name.len()
                && n.is_char_boundary(name.len())
                && n[..name.len()].eq_ignore_ascii_case(name)
                && n[name.len()..].chars().all(|c| c.is_ascii_digit()))
    }
    /// Whether `name` is this wall's name, in any case.
    pub fn is_named(&self, name: &str) -> bool {
        self.name.eq_ignore_ascii_case(name)
    }
    /// Centroid of the vertices (the wall's position).
    pub fn centroid(&self) -> Vec2 {
        let n = self.vertices.len().max(1) as f64;
        self.vertices.iter().fold(Vec2::ZERO, |a, &v| a + v) / n
    }
    /// Centre of rotation: the rotation centre if set, else the centroid.
    pub fn rotation_center(&self) -> Vec2 {
        self.rot_center.unwrap_or_else(|| self.centroid())
    }
    /// Number of facets.
    pub fn facets(&self) -> usize {
        self.vertices.len().saturating_sub(1)
    }
    /// Closest point of the wall to `p`: (facet index, point).
    pub fn closest(&self, p: Vec2) -> (usize, Vec2) {
        let mut best = (0, self.vertices.first().copied().unwrap_or(Vec2::ZERO));
        let mut bd = f64::INFINITY;
        for k in 0..self.facets() {
            let c = closest_on_segment(p, self.vertices[k], self.vertices[k + 1]);
            let d = (c - p).length_sq();
            if d < bd {
                bd = d;
                best = (k, c);
            }
        }
        best
    }
    /// The point of facet `k` closest to `p`, or `None` where that point is
    /// the facet's end vertex and the next facet (the first, on a closed
    /// wall) starts there: each vertex belongs to the facet that starts at
    /// it, so a ball at a convex corner has one contact there, not two.
    pub fn facet_point(&self, k: usize, p: Vec2) -> Option<Vec2> {
        let n = self.facets();
        if k >= n {
            return None;
        }
        let (a, b) = (self.vertices[k], self.vertices[k + 1]);
        let ab = b - a;
        let l2 = ab.length_sq();
        let t = if l2 > 0.0 { (p - a).dot(ab) / l2 } else { 0.0 };
        let closed = n >= 2 && self.vertices.first() == self.vertices.last();
        if t >= 1.0 && (k + 1 < n || closed) {
            return None;
        }
        Some(a + ab * t.clamp(0.0, 1.0))
    }
    /// Velocity of the wall's material point at `p`.
    pub fn velocity_at(&self, p: Vec2) -> Vec2 {
        self.vel + Vec2::spin_cross(self.spin, p - self.rotation_center())
    }
    /// Moves the wall by one step.
    pub fn advance(&mut self, dt: f64) {
        if self.spin != 0.0 {
            let c = self.rotation_center();
            let a = self.spin * dt;
            for v in &mut self.vertices {
                *v = c + (*v - c).rotated(a);
            }
            self.rotation += a;
        }
        if self.vel != Vec2::ZERO {
            let d = self.vel * dt;
            for v in &mut self.vertices {
                *v += d;
            }
            if let Some(c) = &mut self.rot_center {
                *c += d;
            }
            self.disp += d;
        }
    }
    /// Axis-aligned bounding box (min, max).
    pub fn bbox(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for v in &self.vertices {
            lo.x = lo.x.min(v.x);
            lo.y = lo.y.min(v.y);
            hi.x = hi.x.max(v.x);
            hi.y = hi.y.max(v.y);
        }
        (lo, hi)
    }
}
