//! Balls and walls, and the `World` methods that add, edit and delete them.
//!
//! Every change that moves a body, changes its size, or adds or removes
//! one marks the contacts for a new search (the invariant the spatial
//! search relies on); a change of surface properties re-runs inheritance
//! on the contacts. Plain values (velocities, applied forces, density) are
//! set through the quantity tables ([`super::quantity`]).
//!
//! A new kind of body (clumps) is a field of [`Bodies`], its `Clone` impl,
//! and methods here that keep the same invariants.

use super::ball::{Balls, NewBall};
use super::contact::ContactKind;
use super::wall::Wall;
use super::World;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// Balls and walls.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Bodies {
    /// Balls.
    pub balls: Balls,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Clumps (their pebbles are balls).
    #[serde(default)]
    pub clumps: super::clump::Clumps,
}

impl Clone for Bodies {
    fn clone(&self) -> Self {
        let mut b = Bodies::default();
        b.clone_from(self);
        b
    }
    fn clone_from(&mut self, o: &Self) {
        let Bodies {
            balls,
            walls,
            clumps,
        } = self;
        balls.clone_from(&o.balls);
        walls.clone_from(&o.walls);
        clumps.clone_from(&o.clumps);
    }
}

impl World {
    /// Adds balls; contacts are searched again.
    pub fn add_balls(&mut self, balls: impl IntoIterator<Item = NewBall>) {
        let balls = balls.into_iter();
        // A batch at least as large as the model is reserved exactly (a bed
        // imported or generated at once); smaller ones grow by doubling, so
        // balls created one by one stay amortised O(1).
        let n = balls.size_hint().0;
        if n >= self.bodies.balls.len().max(1) {
            self.bodies.balls.reserve_exact(n);
        }
        for b in balls {
            self.bodies.balls.push(b);
        }
        self.search.invalidate();
    }

    /// The point of a contact ([`crate::model::contact::Contact::point_from`]) at the current
    /// position of its end 1.
    pub fn contact_point(&self, c: &crate::model::contact::Contact) -> Vec2 {
        let e1 = c.e1 as usize;
        let b = &self.bodies.balls;
        c.point_from(b.pos[e1], b.radius[e1])
    }

    /// The gap of contact `c` at the current positions (its record holds
    /// the gap of the last force stage).
    pub fn current_gap(&self, c: &crate::model::contact::Contact) -> f64 {
        self.pair_geometry(c.kind, c.e1 as usize, c.e2 as usize, c.facet as usize)
            .gap
    }

    /// Adds a wall; contacts are searched again.
    pub fn add_wall(&mut self, w: Wall) {
        self.bodies.walls.push(w);
        self.search.invalidate();
    }

    /// The next free wall id (one more than the largest).
    pub fn next_wall_id(&self) -> u64 {
        self.bodies.walls.iter().map(|w| w.id).max().unwrap_or(0) + 1
    }

    /// Storage index of the wall with this id.
    pub fn wall_index(&self, id: u64) -> Option<usize> {
        self.bodies.walls.iter().position(|w| w.id == id)
    }

    /// Moves wall `k` so that its centroid is at `p` (its rotation centre
    /// moves with it); contacts are searched again.
    pub fn move_wall_to(&mut self, k: usize, p: Vec2) {
        let wl = &mut self.bodies.walls[k];
        let d = p - wl.centroid();
        for v in &mut wl.vertices {
            *v += d;
        }
        if let Some(c) = &mut wl.rot_center {
            *c += d;
        }
        self.search.invalidate();
    }

    /// Fixes (`on`) or frees the velocity components `bits`
    /// ([`super::ball::fix`]) of the balls `sel`.
    pub fn set_balls_fixed(&mut self, sel: &[usize], bits: u8, on: bool) {
        let f = &mut self.bodies.balls.fixed;
        for &i in sel {
            if on {
                f[i] |= bits;
            } else {
                f[i] &= !bits;
            }
        }
    }

    /// Puts ball `i` in group `name` in `slot`.
    pub fn set_ball_group(&mut self, i: usize, name: &str, slot: &str) {
        self.bodies.balls.set_group(i, name, slot);
    }
    /// Puts wall `k` in group `name` in slot `slot` (`Default`: its
    /// plain group). CMAT entries see it at the next contacts made.
    pub fn set_wall_group(&mut self, k: usize, name: &str, slot: &str) {
        let w = &mut self.bodies.walls[k];
        if slot.eq_ignore_ascii_case("default") {
            w.group = name.to_string();
        } else {
            w.slots.insert(slot.to_string(), name.to_string());
        }
    }

    /// Sets surface properties (`ball property`) of the balls `sel`; the
    /// contacts see the new values at once (PFC's endPropertyUpdated). A
    /// value a contact model refuses is reported when cycling starts.
    pub fn set_ball_props(&mut self, sel: &[usize], pairs: &[(String, f64)]) {
        for &i in sel {
            for (n, v) in pairs {
                self.bodies.balls.set_prop(n, i, *v);
            }
        }
        let _ = self.update_inheritance();
    }

    /// Sets surface properties (`wall property`) of the walls `sel`, as
    /// [`World::set_ball_props`].
    pub fn set_wall_props(&mut self, sel: &[usize], pairs: &[(String, f64)]) {
        for &k in sel {
            for (n, v) in pairs {
                self.bodies.walls[k].props.insert(n.clone(), *v);
            }
        }
        let _ = self.update_inheritance();
    }

    /// Deletes the balls for which `kill[i]` is true, with their contacts.
    pub fn delete_balls(&mut self, kill: &[bool]) {
        if !kill.iter().any(|&k| k) {
            return;
        }
        let keep: Vec<bool> = kill.iter().map(|k| !k).collect();
        let map = self.bodies.balls.retain(&keep);
        let n = self.bodies.balls.len();
        self.bodies.clumps.remap_balls(&map, n);
        self.search.retain_balls(&keep);
        self.remap_contacts(&map, None);
        self.search.invalidate();
    }

    /// Deletes walls for which `kill[k]` is true, with their contacts.
    pub fn delete_walls(&mut self, kill: &[bool]) {
        if !kill.iter().any(|&k| k) {
            return;
        }
        let mut map = Vec::with_capacity(kill.len());
        let mut n = 0;
        for &k in kill {
            map.push(if k {
                None
            } else {
                n += 1;
                Some(n - 1)
            });
        }
        let mut it = kill.iter();
        self.bodies.walls.retain(|_| !*it.next().unwrap_or(&false));
        let ident: Vec<Option<usize>> = (0..self.bodies.balls.len()).map(Some).collect();
        self.remap_contacts(&ident, Some(&map));
        self.search.forget_walls();
        self.search.invalidate();
    }

    /// Keeps the contacts whose ends survive, with their ends renumbered by
    /// the maps old index → new index (walls unchanged when `None`).
    fn remap_contacts(&mut self, balls: &[Option<usize>], walls: Option<&[Option<usize>]>) {
        let stride = self.contacts.stride;
        let energy_on = self.tracks_energy();
        let old_list = std::mem::take(&mut self.contacts.list);
        let old_data = std::mem::take(&mut self.contacts.data);
        let mut list = Vec::with_capacity(old_list.len());
        let mut data = Vec::with_capacity(old_data.len());
        for (i, mut c) in old_list.into_iter().enumerate() {
            let row = &old_data[i * stride..(i + 1) * stride];
            let e1 = balls.get(c.e1 as usize).copied().flatten();
            let e2 = match c.kind {
                ContactKind::BallBall => balls.get(c.e2 as usize).copied().flatten(),
                ContactKind::BallFacet => match walls {
                    Some(w) => w.get(c.e2 as usize).copied().flatten(),
                    None => Some(c.e2 as usize),
                },
            };
            let (Some(e1), Some(e2)) = (e1, e2) else {
                // What the dropped contact dissipated stays in the totals.
                if energy_on {
                    let e = self.retired_energy(c.model, row);
                    self.add_retired(e);
                }
                continue;
            };
            c.e1 = e1 as u32;
            c.e2 = e2 as u32;
            list.push(c);
            data.extend_from_slice(row);
        }
        self.contacts.list = list;
        self.contacts.data = data;
        self.contacts.indexed = false;
    }
}
