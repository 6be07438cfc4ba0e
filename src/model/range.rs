//! Range phrases: which balls, walls or contacts a command applies to.
//!
//! A [`Range`] is a list of elements, all of which must match (or any, with
//! `union`); each element may be negated with `not`, as in PFC. Parsing lives
//! in `command::range`; evaluation against the model lives here. Add an
//! element by adding a variant to [`RangeElem`] and a case to each `matches_*`.
//!
//! Besides PFC's geometric elements (which also apply to balls and contacts
//! not yet created), any number of the object's quantity table selects:
//! `range velocity-y -1 0` reads the same getter as `history` and `ball
//! attribute` (see [`super::quantity`]); a quantity needs no code here.

use super::contact::ContactKind;
use super::geometry::Geometries;
use super::quantity::{self, Table};
use super::World;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// One range element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RangeElem {
    /// Ids from lo to hi (inclusive).
    Id(u64, u64),
    /// Group name, optional slot; `both` for contacts means both ends (`matches 2`).
    Group {
        /// Group name.
        name: String,
        /// Slot restriction.
        slot: Option<String>,
        /// Both contact ends must be in the group.
        both: bool,
    },
    /// x of the position in [lo, hi].
    PositionX(f64, f64),
    /// y of the position in [lo, hi].
    PositionY(f64, f64),
    /// Position inside the box with these corners.
    Position(Vec2, Vec2),
    /// Position within the annulus r1 ≤ |p − c| ≤ r2.
    Annulus(Vec2, f64, f64),
    /// Radius of a ball in [lo, hi].
    Radius(f64, f64),
    /// Position inside the polygon with these vertices (even-odd rule).
    Polygon(Vec<Vec2>),
    /// A wall of this name (`range set name 'n'`; [`crate::model::wall::Wall::answers_to`]).
    Name(String),
    /// `range fish @f`: the balls for which the function returned true,
    /// by id (the command asks the function before it selects).
    Fish {
        /// The function.
        func: String,
        /// The ids it accepted.
        ids: std::collections::BTreeSet<u64>,
    },
    /// Contact of one of these kinds.
    ContactType(Vec<super::contact::EndsType>),
    /// Contact whose model has this name.
    ContactModel(String),
    /// Position related to geometry set `set` by a crossing count (`count
    /// odd`: inside a closed outline) or within `gap` of its edges; with
    /// both, either suffices.
    Geometry {
        /// Set name.
        set: String,
        /// Crossing rule (none: only the gap).
        count: Option<super::geometry::Count>,
        /// Distance to the edges (none: only the count).
        gap: Option<f64>,
    },
    /// Active (true) or inactive (false) contact.
    Active(bool),
    /// A number from the object's quantity table (the keyword of a scalar,
    /// a vector component, or a vector, meaning its magnitude) in [lo, hi].
    Quantity {
        /// The table's keyword (canonical spelling).
        name: String,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

/// A parsed range phrase.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Elements with their `not` flag.
    pub elems: Vec<(RangeElem, bool)>,
    /// Any element suffices (`union`) instead of all.
    pub union: bool,
}

impl Range {
    /// True when the range has no elements (everything matches).
    pub fn is_all(&self) -> bool {
        self.elems.is_empty()
    }
    /// Whether it has a `range fish @f` element (to ask before selecting).
    pub fn has_fish(&self) -> bool {
        self.elems
            .iter()
            .any(|(e, _)| matches!(e, RangeElem::Fish { .. }))
    }
    fn combine(&self, f: impl Fn(&RangeElem) -> bool) -> bool {
        if self.elems.is_empty() {
            return true;
        }
        let mut it = self.elems.iter().map(|(e, not)| f(e) != *not);
        if self.union {
            it.any(|b| b)
        } else {
            it.all(|b| b)
        }
    }
    /// Whether ball `i` matches (a clump's pebble never does: ball
    /// commands pass over pebbles).
    pub fn matches_ball(&self, w: &World, i: usize) -> bool {
        if w.is_pebble(i) {
            return false;
        }
        let b = &w.bodies.balls;
        self.combine(|e| match e {
            RangeElem::Id(lo, hi) => (*lo..=*hi).contains(&b.id[i]),
            RangeElem::Group { name, slot, .. } => b.in_group(i, name, slot.as_deref()),
            RangeElem::Radius(lo, hi) => b.radius[i] >= *lo && b.radius[i] <= *hi,
            RangeElem::ContactType(_) | RangeElem::ContactModel(_) | RangeElem::Active(_) => true,
            RangeElem::Name(_) => false,
            RangeElem::Fish { ids, .. } => ids.contains(&b.id[i]),
            RangeElem::Quantity { name, lo, hi } => {
                in_bounds(&quantity::BALL, w, i, name, *lo, *hi)
            }
            other => pos_matches(other, b.pos[i], w.setup.domain.as_ref(), &w.setup.geometry),
        })
    }
    /// Whether clump `k` matches (positions are its centroid's).
    pub fn matches_clump(&self, w: &World, k: usize) -> bool {
        let c = &w.bodies.clumps;
        self.combine(|e| match e {
            RangeElem::Id(lo, hi) => (*lo..=*hi).contains(&c.id[k]),
            RangeElem::Group { name, slot, .. } => match slot {
                Some(s) => c.groups[k].get(s).is_some_and(|g| g == name),
                None => c.groups[k].values().any(|g| g == name),
            },
            RangeElem::ContactType(_) | RangeElem::ContactModel(_) | RangeElem::Active(_) => true,
            RangeElem::Name(_) | RangeElem::Radius(..) => false,
            RangeElem::Quantity { name, lo, hi } => {
                in_bounds(&quantity::CLUMP, w, k, name, *lo, *hi)
            }
            RangeElem::Fish { ids, .. } => ids.contains(&c.id[k]),
            other => pos_matches(other, c.pos[k], w.setup.domain.as_ref(), &w.setup.geometry),
        })
    }
    /// Whether wall `k` matches.
    pub fn matches_wall(&self, w: &World, k: usize) -> bool {
        let wall = &w.bodies.walls[k];
        self.combine(|e| match e {
            RangeElem::Id(lo, hi) => (*lo..=*hi).contains(&wall.id),
            RangeElem::Group { name, slot, .. } => wall.in_group(name, slot.as_deref()),
            RangeElem::Name(name) => wall.answers_to(name),
            RangeElem::Fish { ids, .. } => ids.contains(&wall.id),
            RangeElem::Radius(..) => false,
            RangeElem::ContactType(_) | RangeElem::ContactModel(_) | RangeElem::Active(_) => true,
            RangeElem::Quantity { name, lo, hi } => {
                in_bounds(&quantity::WALL, w, k, name, *lo, *hi)
            }
            other => pos_matches(
                other,
                wall.centroid(),
                w.setup.domain.as_ref(),
                &w.setup.geometry,
            ),
        })
    }
    /// Whether contact `c` matches.
    pub fn matches_contact(&self, w: &World, c: usize) -> bool {
        let ct = &w.contacts.list[c];
        self.combine(|e| match e {
            RangeElem::Id(lo, hi) => (*lo..=*hi).contains(&ct.id),
            RangeElem::Group { name, slot, both } => ends_in_group(
                w,
                ct.kind,
                (ct.e1 as usize, ct.e2 as usize),
                name,
                slot.as_deref(),
                *both,
            ),
            RangeElem::Radius(..) => false,
            RangeElem::ContactType(types) => {
                types.contains(&w.ends_type(ct.kind, ct.e1 as usize, ct.e2 as usize))
            }
            RangeElem::ContactModel(name) => w
                .models
                .registry
                .get(ct.model as usize)
                .get()
                .name()
                .eq_ignore_ascii_case(name),
            RangeElem::Active(a) => ct.active == *a,
            RangeElem::Name(_) => false,
            RangeElem::Fish { ids, .. } => ids.contains(&ct.id),
            RangeElem::Quantity { name, lo, hi } => {
                in_bounds(&quantity::CONTACT, w, c, name, *lo, *hi)
            }
            other => pos_matches(
                other,
                w.contact_point(ct),
                w.setup.domain.as_ref(),
                &w.setup.geometry,
            ),
        })
    }
    /// Whether a candidate disc at `p` with radius `rad` matches (position and
    /// radius elements only; others match), e.g. while generating balls.
    /// The command layer refuses quantity elements here: there is no ball
    /// to read them from yet.
    pub fn matches_point(
        &self,
        p: Vec2,
        rad: f64,
        dom: Option<&super::domain::Domain>,
        geo: &Geometries,
    ) -> bool {
        self.combine(|e| match e {
            RangeElem::Radius(lo, hi) => rad >= *lo && rad <= *hi,
            RangeElem::Name(_) => false,
            other => pos_matches(other, p, dom, geo),
        })
    }
    /// Whether a contact about to be created (kind, ends, point) matches (CMAT).
    pub fn matches_new_contact(
        &self,
        w: &World,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        point: Vec2,
    ) -> bool {
        self.combine(|e| match e {
            RangeElem::Group { name, slot, both } => {
                ends_in_group(w, kind, (e1, e2), name, slot.as_deref(), *both)
            }
            RangeElem::ContactType(types) => types.contains(&w.ends_type(kind, e1, e2)),
            RangeElem::Id(..)
            | RangeElem::Radius(..)
            | RangeElem::ContactModel(_)
            | RangeElem::Active(_)
            | RangeElem::Quantity { .. } => true,
            RangeElem::Name(_) => false,
            other => pos_matches(other, point, w.setup.domain.as_ref(), &w.setup.geometry),
        })
    }
}

/// Whether the ends of a contact of `kind` between storage indices `ends`
/// are in group `name` (one end, or both with `matches 2`); a wall is in a
/// group by its group or its name.
fn ends_in_group(
    w: &World,
    kind: ContactKind,
    ends: (usize, usize),
    name: &str,
    slot: Option<&str>,
    both: bool,
) -> bool {
    let g1 = w.body_in_group(ends.0, name, slot);
    let g2 = match kind {
        ContactKind::BallBall => w.body_in_group(ends.1, name, slot),
        ContactKind::BallFacet => w.bodies.walls[ends.1].in_group(name, slot),
    };
    if both {
        g1 && g2
    } else {
        g1 || g2
    }
}

/// Whether quantity `name` of object `i` lies in [lo, hi] (a name the
/// table does not know, which the parser never produces, matches nothing).
fn in_bounds(t: &Table<usize>, w: &World, i: usize, name: &str, lo: f64, hi: f64) -> bool {
    t.number(w, i, name).is_some_and(|x| x >= lo && x <= hi)
}

/// Position elements; an annulus measures distance through the nearest
/// periodic image when a domain is given; a geometry element whose set is
/// gone matches nothing.
fn pos_matches(
    e: &RangeElem,
    p: Vec2,
    dom: Option<&super::domain::Domain>,
    geo: &Geometries,
) -> bool {
    match e {
        RangeElem::PositionX(lo, hi) => p.x >= *lo && p.x <= *hi,
        RangeElem::PositionY(lo, hi) => p.y >= *lo && p.y <= *hi,
        RangeElem::Position(a, b) => {
            p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
        }
        RangeElem::Annulus(c, r1, r2) => {
            let d = match dom {
                Some(dm) => dm.delta(*c, p).length(),
                None => (p - *c).length(),
            };
            d >= *r1 && d <= *r2
        }
        RangeElem::Polygon(v) => in_polygon(v, p),
        RangeElem::Geometry { set, count, gap } => geo.get(set).is_some_and(|g| {
            count.is_some_and(|c| c.holds(g.crossings(p)))
                || gap.is_some_and(|d| g.distance(p) <= d)
        }),
        RangeElem::Fish { .. } => false,
        _ => true,
    }
}

/// Whether `p` lies inside the polygon `v` (even-odd rule: a ray towards
/// +x crosses its edges an odd number of times).
fn in_polygon(v: &[Vec2], p: Vec2) -> bool {
    let mut inside = false;
    for k in 0..v.len() {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::in_polygon;
    use crate::math::Vec2;

    #[test]
    fn polygon_contains_by_even_odd() {
        // An L-shaped hexagon: the notch at the upper right is outside.
        let l: Vec<Vec2> = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]
            .iter()
            .map(|&(x, y)| Vec2::new(x, y))
            .collect();
        assert!(in_polygon(&l, Vec2::new(0.5, 0.5)));
        assert!(in_polygon(&l, Vec2::new(1.5, 0.5)));
        assert!(in_polygon(&l, Vec2::new(0.5, 1.5)));
        assert!(!in_polygon(&l, Vec2::new(1.5, 1.5)));
        assert!(!in_polygon(&l, Vec2::new(-0.1, 0.5)));
    }
}
