//! Geometry sets: named collections of 2D polylines (grain outlines,
//! vessel shapes) imported from DXF ([`dxf`]) or typed as commands, that
//! walls, clump templates and ranges are made from (`geometry import`,
//! `wall import geometry`, `clump template create … geometry`, `range
//! geometry 's' count odd`; reference §4 for PFC's Bubble Pack from a
//! geometry).
//!
//! A set is saved with the model (in [`crate::model::Setup`]). A new source
//! of polylines is a function returning `Vec<Polyline>`; a new query on a
//! set is a method of [`GeometrySet`].

pub mod dxf;

use crate::math::{closest_on_segment, Vec2};
use serde::{Deserialize, Serialize};

/// One polyline: vertices in order; a closed one joins the last to the
/// first (the first vertex is not repeated).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polyline {
    /// Vertices.
    pub points: Vec<Vec2>,
    /// The last vertex joins the first.
    pub closed: bool,
}

impl Polyline {
    /// Its edges as (start, end) pairs.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let n = self.points.len();
        let m = if self.closed && n > 2 {
            n
        } else {
            n.saturating_sub(1)
        };
        (0..m).map(move |k| (self.points[k], self.points[(k + 1) % n]))
    }
    /// Total length of its edges.
    pub fn length(&self) -> f64 {
        self.edges().map(|(a, b)| (b - a).length()).sum()
    }
}

/// A named set of polylines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometrySet {
    /// Name (`geometry import 'f.dxf' set 'name'`; the file's stem by default).
    pub name: String,
    /// Where it came from (a file name, or the command that made it).
    pub source: String,
    /// Polylines, in the order read.
    pub polylines: Vec<Polyline>,
}

/// How a point must relate to a set's edges to be in a `range geometry`
/// element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Count {
    /// An odd number of crossings of a ray towards +x: inside a closed outline.
    Odd,
    /// An even number: outside every closed outline (or inside two nested ones).
    Even,
    /// Exactly this many crossings.
    Exactly(u32),
}

impl Count {
    /// Whether `n` crossings satisfy the rule.
    pub fn holds(self, n: u32) -> bool {
        match self {
            Count::Odd => n % 2 == 1,
            Count::Even => n.is_multiple_of(2),
            Count::Exactly(k) => n == k,
        }
    }
    /// The words that give it (`count odd`).
    pub fn words(self) -> String {
        match self {
            Count::Odd => "count odd".into(),
            Count::Even => "count even".into(),
            Count::Exactly(k) => format!("count {k}"),
        }
    }
}

impl GeometrySet {
    /// Its edges, over all polylines.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        self.polylines.iter().flat_map(|p| p.edges())
    }
    /// How many edges a ray from `p` towards +x crosses (an edge counts
    /// when its ends lie on either side of the ray's line, the upper end
    /// included: a vertex on the ray is counted once).
    pub fn crossings(&self, p: Vec2) -> u32 {
        let mut n = 0;
        for (a, b) in self.edges() {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    n += 1;
                }
            }
        }
        n
    }
    /// Distance from `p` to the nearest edge (infinite for an empty set).
    pub fn distance(&self, p: Vec2) -> f64 {
        self.edges()
            .map(|(a, b)| (p - closest_on_segment(p, a, b)).length())
            .fold(f64::INFINITY, f64::min)
    }
    /// Its closed polylines.
    pub fn closed(&self) -> impl Iterator<Item = &Polyline> {
        self.polylines.iter().filter(|p| p.closed)
    }
    /// Lower-left and upper-right corners of its vertices.
    pub fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let mut it = self.polylines.iter().flat_map(|p| p.points.iter());
        let first = *it.next()?;
        Some(it.fold((first, first), |(lo, hi), q| {
            (
                Vec2::new(lo.x.min(q.x), lo.y.min(q.y)),
                Vec2::new(hi.x.max(q.x), hi.y.max(q.y)),
            )
        }))
    }
}

/// The geometry sets of a model, in the order made.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Geometries {
    /// Sets, in creation order.
    pub sets: Vec<GeometrySet>,
}

impl Geometries {
    /// The set with this name (case-insensitive, as PFC names are).
    pub fn get(&self, name: &str) -> Option<&GeometrySet> {
        self.sets.iter().find(|s| s.name.eq_ignore_ascii_case(name))
    }
    /// Adds a set, replacing one of the same name; true when it replaced.
    pub fn insert(&mut self, set: GeometrySet) -> bool {
        match self
            .sets
            .iter_mut()
            .find(|s| s.name.eq_ignore_ascii_case(&set.name))
        {
            Some(old) => {
                *old = set;
                true
            }
            None => {
                self.sets.push(set);
                false
            }
        }
    }
    /// Removes the set with this name; false when there is none.
    pub fn remove(&mut self, name: &str) -> bool {
        let n = self.sets.len();
        self.sets.retain(|s| !s.name.eq_ignore_ascii_case(name));
        self.sets.len() < n
    }
    /// Names of the sets.
    pub fn names(&self) -> Vec<String> {
        self.sets.iter().map(|s| s.name.clone()).collect()
    }
}

impl crate::model::World {
    /// The geometry sets.
    pub fn geometry(&self) -> &Geometries {
        &self.setup.geometry
    }
    /// Adds a set, replacing one of the same name; true when it replaced.
    pub fn add_geometry(&mut self, set: GeometrySet) -> bool {
        self.setup.geometry.insert(set)
    }
    /// Removes a set; false when there is none of that name.
    pub fn remove_geometry(&mut self, name: &str) -> bool {
        self.setup.geometry.remove(name)
    }
}

/// A polyline from vertices as typed or read: consecutive duplicates are
/// dropped, a last vertex equal to the first closes it, and it must keep
/// two vertices (three if closed).
pub fn polyline(mut points: Vec<Vec2>, mut closed: bool) -> Result<Polyline, String> {
    if let Some(bad) = points.iter().find(|p| !p.is_finite()) {
        return Err(format!("vertex ({}, {}) is not finite", bad.x, bad.y));
    }
    points.dedup();
    if points.len() > 2 && points.first() == points.last() {
        points.pop();
        closed = true;
    }
    let need = if closed { 3 } else { 2 };
    if points.len() < need {
        return Err(format!(
            "a{} polyline needs at least {need} distinct vertices, found {}",
            if closed { " closed" } else { "n open" },
            points.len()
        ));
    }
    Ok(Polyline { points, closed })
}

/// The points of an arc from `a` to `b` with DXF bulge `bulge` (tan of a
/// quarter of the included angle, positive counter-clockwise), `a`
/// excluded and `b` included, at most `max_step` radians apart.
pub fn bulge_arc(a: Vec2, b: Vec2, bulge: f64, max_step: f64) -> Vec<Vec2> {
    let chord = b - a;
    let len = chord.length();
    if bulge == 0.0 || !bulge.is_finite() || len == 0.0 {
        return vec![b];
    }
    let theta = 4.0 * bulge.atan();
    let mid = a + chord * 0.5;
    // The centre sits off the chord's midpoint along its left normal by
    // (L/2)/tan(θ/2): to the left for a counter-clockwise arc under a
    // half turn, to the right beyond it or for a clockwise one.
    let centre = mid + chord.perp() * (1.0 / len) * (0.5 * len / (0.5 * theta).tan());
    let r = a - centre;
    let n = ((theta.abs() / max_step).ceil() as usize).max(1);
    (1..=n)
        .map(|k| {
            if k == n {
                b
            } else {
                centre + r.rotated(theta * k as f64 / n as f64)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_bulge_is_a_semicircle_below_a_left_to_right_chord() {
        let pts = bulge_arc(Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), 1.0, 0.1);
        for p in &pts {
            assert!(((*p - Vec2::new(1.0, 0.0)).length() - 1.0).abs() < 1e-12);
            assert!(
                p.y <= 1e-12,
                "counter-clockwise from (0,0) to (2,0) passes below"
            );
        }
        assert!(pts.len() >= 31);
        assert_eq!(*pts.last().unwrap(), Vec2::new(2.0, 0.0));
    }

    #[test]
    fn crossings_count_inside_and_nested_outlines() {
        let sq = |h: f64| {
            polyline(
                vec![
                    Vec2::new(-h, -h),
                    Vec2::new(h, -h),
                    Vec2::new(h, h),
                    Vec2::new(-h, h),
                ],
                true,
            )
            .unwrap()
        };
        let set = GeometrySet {
            name: "s".into(),
            source: String::new(),
            polylines: vec![sq(2.0), sq(1.0)],
        };
        assert_eq!(set.crossings(Vec2::new(0.0, 0.0)), 2);
        assert_eq!(set.crossings(Vec2::new(1.5, 0.3)), 1);
        assert_eq!(set.crossings(Vec2::new(3.0, 0.0)), 0);
        assert!((set.distance(Vec2::new(1.5, 0.0)) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_repeated_first_vertex_closes_and_too_few_vertices_are_refused() {
        let p = polyline(
            vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 0.0),
            ],
            false,
        )
        .unwrap();
        assert!(p.closed);
        assert_eq!(p.points.len(), 3);
        assert_eq!(p.edges().count(), 3);
        assert!(polyline(vec![Vec2::new(0.0, 0.0), Vec2::new(0.0, 0.0)], false).is_err());
    }
}
