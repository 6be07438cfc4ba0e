//! Contacts: one record per pair of pieces within the proximity distance,
//! plus a host-owned row of f64 slots per contact for its model's properties
//! and state (see [`crate::contact_models`] for the layout decision).
//!
//! Contacts are kept sorted by key (kind, end 1, end 2) so that detection
//! merges old and new lists in one pass, per-body sums run in a fixed order
//! (determinism for any thread count) and rows stream in memory.
//!
//! A new contact type (ball-pebble, pebble-facet) is a [`ContactKind`]
//! variant, a CMAT default slot (its index) and a geometry case in
//! `detect/`.

use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// What the two ends of a contact are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ContactKind {
    /// Two balls (end 1 has the lower storage index).
    BallBall,
    /// A ball (end 1) and a wall facet (end 2).
    BallFacet,
}

impl ContactKind {
    /// PFC's type name.
    pub fn name(self) -> &'static str {
        match self {
            ContactKind::BallBall => "ball-ball",
            ContactKind::BallFacet => "ball-facet",
        }
    }
    /// Parses a PFC type name.
    pub fn parse(s: &str) -> Option<ContactKind> {
        match s.to_ascii_lowercase().as_str() {
            "ball-ball" => Some(ContactKind::BallBall),
            "ball-facet" | "ball-wall" => Some(ContactKind::BallFacet),
            _ => None,
        }
    }
    /// All kinds (index = CMAT default slot).
    pub const ALL: [ContactKind; 2] = [ContactKind::BallBall, ContactKind::BallFacet];
    /// CMAT default slot index.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What the ends of a contact are, as PFC names the contact types in
/// ranges (`range contact type 'pebble-pebble'`): a [`ContactKind`] with
/// clump pebbles told apart from balls. (Saved in CMAT ranges: the
/// variants `BallBall`, `BallFacet` read those of older saves.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EndsType {
    /// Two balls.
    BallBall,
    /// A ball and a clump's pebble.
    BallPebble,
    /// Pebbles of two clumps.
    PebblePebble,
    /// A ball and a wall facet.
    BallFacet,
    /// A pebble and a wall facet.
    PebbleFacet,
}

impl EndsType {
    /// Every type.
    pub const ALL: [EndsType; 5] = [
        EndsType::BallBall,
        EndsType::BallPebble,
        EndsType::PebblePebble,
        EndsType::BallFacet,
        EndsType::PebbleFacet,
    ];
    /// PFC's name.
    pub fn name(self) -> &'static str {
        match self {
            EndsType::BallBall => "ball-ball",
            EndsType::BallPebble => "ball-pebble",
            EndsType::PebblePebble => "pebble-pebble",
            EndsType::BallFacet => "ball-facet",
            EndsType::PebbleFacet => "pebble-facet",
        }
    }
    /// Parses a PFC name (`ball-wall` and `pebble-wall` for the facet types).
    pub fn parse(s: &str) -> Option<EndsType> {
        let s = s.to_ascii_lowercase();
        let s = match s.as_str() {
            "ball-wall" => "ball-facet",
            "pebble-wall" => "pebble-facet",
            "pebble-ball" => "ball-pebble",
            other => other,
        };
        EndsType::ALL.into_iter().find(|t| t.name() == s)
    }
    /// The kind of contact of this type (ball-ball or ball-facet).
    pub fn kind(self) -> ContactKind {
        match self {
            EndsType::BallBall | EndsType::BallPebble | EndsType::PebblePebble => {
                ContactKind::BallBall
            }
            EndsType::BallFacet | EndsType::PebbleFacet => ContactKind::BallFacet,
        }
    }
    /// The type of a contact of `kind` whose ends are pebbles or not.
    pub fn of(kind: ContactKind, pebble1: bool, pebble2: bool) -> EndsType {
        match (kind, pebble1, pebble2) {
            (ContactKind::BallBall, false, false) => EndsType::BallBall,
            (ContactKind::BallBall, true, true) => EndsType::PebblePebble,
            (ContactKind::BallBall, _, _) => EndsType::BallPebble,
            (ContactKind::BallFacet, false, _) => EndsType::BallFacet,
            (ContactKind::BallFacet, true, _) => EndsType::PebbleFacet,
        }
    }
}

/// One contact (88 bytes: what the force stage reads and writes each
/// step; the contact point and the global force are derived from it, see
/// [`Contact::point_from`] and [`Contact::force`]).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Contact {
    /// Stable id.
    pub id: u64,
    /// Kind.
    pub kind: ContactKind,
    /// End 1: ball storage index.
    pub e1: u32,
    /// End 2: ball storage index or wall index.
    pub e2: u32,
    /// Model id in the registry.
    pub model: u16,
    /// Whether the model considered the contact active last step.
    pub active: bool,
    /// Inheritance on/off per property index of the model.
    pub inherit: u64,
    /// Facet of the wall holding the closest point (ball–facet).
    pub facet: u32,
    /// Gap (positive when apart).
    pub gap: f64,
    /// Unit normal from end 1 to end 2.
    pub normal: Vec2,
    /// Normal force, positive in compression.
    pub fn_: f64,
    /// Shear force along the shear direction (normal turned +90°).
    pub fs: f64,
    /// Extra moment on end 2.
    pub moment: f64,
    /// Events raised by the law this step (low byte: built-in bits; from
    /// bit 8: a plugin model's custom events).
    #[serde(skip)]
    pub events: u32,
}

impl Contact {
    /// A new contact between two pieces: `null` model, inactive, no force.
    pub fn new(id: u64, kind: ContactKind, e1: usize, e2: usize) -> Contact {
        Contact {
            id,
            kind,
            e1: e1 as u32,
            e2: e2 as u32,
            model: crate::contact_models::Registry::NULL as u16,
            active: false,
            inherit: 0,
            facet: 0,
            gap: f64::INFINITY,
            normal: Vec2::new(1.0, 0.0),
            fn_: 0.0,
            fs: 0.0,
            moment: 0.0,
            events: 0,
        }
    }
    /// Force on end 2 in global axes: Fₙ along the normal and Fₛ along
    /// the shear direction (the normal turned +90°); zero while inactive.
    #[inline]
    pub fn force(&self) -> Vec2 {
        if self.active {
            self.normal * self.fn_ + self.normal.perp() * self.fs
        } else {
            Vec2::ZERO
        }
    }
    /// Contact point for end 1 at `p1` with radius `r1`: the middle of the
    /// gap (or overlap) along the normal, as the geometry of the contact
    /// search puts it (end 1 itself while the gap is not finite).
    #[inline]
    pub fn point_from(&self, p1: Vec2, r1: f64) -> Vec2 {
        if self.gap.is_finite() {
            p1 + self.normal * (r1 + 0.5 * self.gap)
        } else {
            p1
        }
    }
    /// Distance from the centre of end 1 to the contact point, and from
    /// the centre of end 2 (ball–ball), along the normal: the lever arms of
    /// the shear force.
    #[inline]
    pub fn arms(&self, r1: f64, r2: f64) -> (f64, f64) {
        (r1 + 0.5 * self.gap, r2 + 0.5 * self.gap)
    }
    /// Sort key: a ball touches each facet of a wall through a contact of
    /// its own (facet 0 for ball–ball).
    #[inline]
    pub fn key(&self) -> (ContactKind, u32, u32, u32) {
        (self.kind, self.e1, self.e2, self.facet)
    }
}

/// All contacts and their slot rows.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Contacts {
    /// Contacts, sorted by key.
    pub list: Vec<Contact>,
    /// Slot rows, `stride` values per contact, in the order of `list`.
    pub data: Vec<f64>,
    /// Row length (the largest model row in use, at least 1).
    pub stride: usize,
    /// Next contact id.
    pub next_id: u64,
    /// The force stage's index of contacts by body (`Scratch::by_body`)
    /// was built for this list; cleared by whatever replaces the list.
    #[serde(skip)]
    pub(crate) indexed: bool,
}

impl Clone for Contacts {
    fn clone(&self) -> Self {
        let mut c = Contacts::default();
        c.clone_from(self);
        c
    }
    /// Reuses the buffers (a rollback checkpoint copies the contacts).
    fn clone_from(&mut self, o: &Self) {
        let Contacts {
            list,
            data,
            stride,
            next_id,
            indexed,
        } = self;
        list.clone_from(&o.list);
        data.clone_from(&o.data);
        *stride = o.stride;
        *next_id = o.next_id;
        *indexed = false;
    }
}

impl Contacts {
    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.list.len()
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
    /// Slot row of contact `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.stride..(i + 1) * self.stride]
    }
    /// Mutable slot row of contact `i`.
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.data[i * self.stride..(i + 1) * self.stride]
    }
    /// Widens rows to at least `stride` slots (rare: a bigger model was assigned).
    pub fn ensure_stride(&mut self, stride: usize) {
        let stride = stride.max(1);
        if stride <= self.stride {
            return;
        }
        let old = self.stride.max(1);
        let mut data = vec![0.0; self.list.len() * stride];
        if self.stride > 0 {
            for i in 0..self.list.len() {
                data[i * stride..i * stride + old]
                    .copy_from_slice(&self.data[i * old..(i + 1) * old]);
            }
        }
        self.data = data;
        self.stride = stride;
    }
    /// Index of the contact with this id.
    pub fn index_of_id(&self, id: u64) -> Option<usize> {
        self.list.iter().position(|c| c.id == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_record_stays_small_and_derives_point_and_force() {
        // The force stage streams these records: 88 bytes (point and
        // global force are derived, not stored).
        assert!(std::mem::size_of::<Contact>() <= 88);
        let mut c = Contact::new(1, ContactKind::BallBall, 0, 1);
        c.normal = Vec2::new(0.6, 0.8);
        c.gap = -0.002;
        c.fn_ = 10.0;
        c.fs = -2.0;
        assert_eq!(c.force(), Vec2::ZERO, "inactive: no force");
        c.active = true;
        let f = c.force();
        assert!((f.x - (6.0 + 1.6)).abs() < 1e-12 && (f.y - (8.0 - 1.2)).abs() < 1e-12);
        // The point is in the middle of the overlap along the normal.
        let p = c.point_from(Vec2::new(1.0, 2.0), 0.5);
        assert!((p - Vec2::new(1.0 + 0.6 * 0.499, 2.0 + 0.8 * 0.499)).length() < 1e-12);
        assert_eq!(c.arms(0.5, 0.3), (0.499, 0.299));
    }
}
