//! Fracture sets (PFC's DFN: `dfn.create`, `fracture.create`) and
//! fragments (`fragment compute`): what crack tracking records. A fracture
//! here is a 2D segment with named properties and numbered extras (any
//! script value, kept as JSON so the set saves with the model); it does not
//! act on the bodies. Fragments are the groups of balls joined by bonded
//! contacts of the registered kinds.
//!
//! PFC's fracture logic is larger (fracture generation by statistics,
//! intersections, `dfn` commands); a new part is a method here, a FISH
//! intrinsic in [`crate::fish::intrinsics`] and, for a command, a row of
//! the command table.

use crate::math::Vec2;
use crate::model::contact::ContactKind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One fracture set.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Dfn {
    /// Id (from 1).
    pub id: u64,
    /// Name.
    pub name: String,
}

/// One fracture: a segment from `a` to `b`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Fracture {
    /// Id (from 1, never reused).
    pub id: u64,
    /// Id of its set.
    pub dfn: u64,
    /// First vertex.
    pub a: Vec2,
    /// Second vertex.
    pub b: Vec2,
    /// Named properties (`fracture.prop(f, 'age')`).
    pub props: BTreeMap<String, serde_json::Value>,
    /// Numbered extras (`fracture.extra(f, 1)`).
    pub extra: BTreeMap<i64, serde_json::Value>,
}

impl Fracture {
    /// Centre.
    pub fn pos(&self) -> Vec2 {
        (self.a + self.b) * 0.5
    }
    /// Length.
    pub fn len(&self) -> f64 {
        (self.b - self.a).length()
    }
    /// Whether both vertices coincide.
    pub fn is_empty(&self) -> bool {
        self.a == self.b
    }
    /// Dip: the segment's angle from +x in degrees, in [0, 180).
    pub fn dip(&self) -> f64 {
        let d = self.b - self.a;
        d.y.atan2(d.x).to_degrees().rem_euclid(180.0)
    }
}

/// Fracture sets, their fractures and the fragments last computed.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Dfns {
    /// Sets, by id.
    pub sets: Vec<Dfn>,
    /// Fractures, by id.
    pub fractures: Vec<Fracture>,
    next_fracture: u64,
    /// Contact kinds whose bonds join fragments (`fragment register`).
    pub fragment_kinds: Vec<ContactKind>,
    /// Fragment of each ball by ball id, from the last `fragment compute`
    /// (fragments numbered from 1 in order of their lowest ball id).
    pub fragment_of: BTreeMap<u64, u64>,
    /// Fragments found by the last `fragment compute`.
    pub fragment_count: u64,
}

impl Dfns {
    /// The set named `name` (case-insensitive).
    pub fn find(&self, name: &str) -> Option<&Dfn> {
        self.sets.iter().find(|d| d.name.eq_ignore_ascii_case(name))
    }
    /// The set with this id.
    pub fn get(&self, id: u64) -> Option<&Dfn> {
        self.sets.iter().find(|d| d.id == id)
    }
    /// Creates a set named `name`; a name in use is refused.
    pub fn create(&mut self, name: &str) -> Result<u64, String> {
        if self.find(name).is_some() {
            return Err(format!("a fracture set named '{name}' exists"));
        }
        let id = self.sets.iter().map(|d| d.id).max().unwrap_or(0) + 1;
        self.sets.push(Dfn {
            id,
            name: name.to_string(),
        });
        Ok(id)
    }
    /// Adds a fracture from `a` to `b` to set `dfn`.
    pub fn add_fracture(&mut self, dfn: u64, a: Vec2, b: Vec2) -> Result<u64, String> {
        if self.get(dfn).is_none() {
            return Err(format!("fracture set {dfn} does not exist"));
        }
        if !(a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite()) {
            return Err("fracture vertices must be finite".into());
        }
        self.next_fracture = self
            .next_fracture
            .max(self.fractures.iter().map(|f| f.id).max().unwrap_or(0))
            + 1;
        let id = self.next_fracture;
        self.fractures.push(Fracture {
            id,
            dfn,
            a,
            b,
            props: BTreeMap::new(),
            extra: BTreeMap::new(),
        });
        Ok(id)
    }
    /// The fracture with this id.
    pub fn fracture(&self, id: u64) -> Result<&Fracture, String> {
        self.fractures
            .iter()
            .find(|f| f.id == id)
            .ok_or_else(|| format!("fracture {id} does not exist"))
    }
    /// The fracture with this id, to change.
    pub fn fracture_mut(&mut self, id: u64) -> Result<&mut Fracture, String> {
        self.fractures
            .iter_mut()
            .find(|f| f.id == id)
            .ok_or_else(|| format!("fracture {id} does not exist"))
    }
    /// Ids of the fractures of set `dfn`, in creation order.
    pub fn fractures_of(&self, dfn: u64) -> Vec<u64> {
        self.fractures
            .iter()
            .filter(|f| f.dfn == dfn)
            .map(|f| f.id)
            .collect()
    }
    /// Deletes every fracture (the sets stay, empty); returns how many.
    pub fn delete_fractures(&mut self) -> usize {
        let n = self.fractures.len();
        self.fractures.clear();
        n
    }
    /// Forgets the fragments and the registered kinds (`fragment clear`).
    pub fn clear_fragments(&mut self) {
        self.fragment_kinds.clear();
        self.fragment_of.clear();
        self.fragment_count = 0;
    }
}

impl crate::model::World {
    /// Fracture sets and fragments.
    pub fn dfns(&self) -> &Dfns {
        &self.records.dfns
    }
    /// Fracture sets and fragments, to change (no body or contact depends
    /// on them).
    pub fn dfns_mut(&mut self) -> &mut Dfns {
        &mut self.records.dfns
    }
    /// Groups the balls into fragments: balls joined by a bonded contact
    /// (one whose model holds it, [`crate::contact_models::ContactModel::persists`])
    /// of a registered kind are in one fragment; a ball without such bonds
    /// is a fragment of its own. Returns the number of fragments.
    pub fn compute_fragments(&mut self) -> u64 {
        let n = self.bodies.balls.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        let kinds = self.records.dfns.fragment_kinds.clone();
        for (k, c) in self.contacts.list.iter().enumerate() {
            if c.kind != ContactKind::BallBall || !kinds.contains(&c.kind) || !self.held(k) {
                continue;
            }
            let (a, b) = (
                root(&mut parent, c.e1 as usize),
                root(&mut parent, c.e2 as usize),
            );
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
        // Numbered in order of each fragment's lowest ball id.
        let ids = &self.bodies.balls.id;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| ids[i]);
        let mut number: BTreeMap<usize, u64> = BTreeMap::new();
        let mut of = BTreeMap::new();
        for i in order {
            let r = root(&mut parent, i);
            let next = number.len() as u64 + 1;
            let f = *number.entry(r).or_insert(next);
            of.insert(ids[i], f);
        }
        let d = &mut self.records.dfns;
        d.fragment_of = of;
        d.fragment_count = number.len() as u64;
        d.fragment_count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractures_keep_ids_and_geometry() {
        let mut d = Dfns::default();
        let s = d.create("crack").unwrap();
        assert!(d.create("CRACK").is_err());
        let f = d
            .add_fracture(s, Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0))
            .unwrap();
        let fr = d.fracture(f).unwrap();
        assert!((fr.len() - 2f64.sqrt()).abs() < 1e-15);
        assert!((fr.dip() - 45.0).abs() < 1e-12);
        assert_eq!(fr.pos(), Vec2::new(0.5, 0.5));
        assert_eq!(d.delete_fractures(), 1);
        // Ids are not reused after a deletion.
        let g = d
            .add_fracture(s, Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0))
            .unwrap();
        assert!(g > f);
        assert!(d.add_fracture(9, Vec2::ZERO, Vec2::ZERO).is_err());
    }
}
