//! Cycle checkpoints: what a cycle changes, copied before the cycle so a
//! failing plugin call can leave the model at the end of the last completed
//! cycle (issue 5). Only taken when plugin models are in use; the buffers
//! are reused, so the steady cycle does not allocate.
//!
//! Contacts and their rows, the largest part, are not copied up front: a
//! checkpointed force stage runs the laws on second buffers (each chunk
//! copied there just before, while it is in cache) and swaps them in only
//! when every contact succeeded, so a failure leaves the contacts as they
//! were. A spatial search inside the cycle first copies them all
//! (`World::checkpoint_rows`).
//!
//! A new piece of state that the cycle changes must be added to
//! [`Checkpoint::save`] and [`Checkpoint::restore`].

use super::ball::Balls;
use super::contact::Contacts;
use super::{Energies, Ratios, World};
use crate::math::Vec2;

/// What a cycle changes in a wall: velocity, spin, rotation centre,
/// force, moment, displacement, rotation.
type WallState = (Vec2, f64, Option<Vec2>, Vec2, f64, Vec2, f64);

/// The cycle-mutable state of a [`World`].
#[derive(Clone, Debug, Default)]
pub struct Checkpoint {
    /// Taken for the cycle now running (a stale one is never restored).
    pub(super) armed: bool,
    /// The rows before this cycle's search, when a search ran.
    pub(super) rows: Vec<f64>,
    pub(super) rows_full: bool,
    /// The force stage's second row buffer and contact list.
    pub(super) spare: Vec<f64>,
    pub(super) spare_list: Vec<super::contact::Contact>,
    n_balls: usize,
    n_vertices: usize,
    pos: Vec<Vec2>,
    vel: Vec<Vec2>,
    spin: Vec<f64>,
    force_contact: Vec<Vec2>,
    moment_contact: Vec<f64>,
    disp: Vec<Vec2>,
    rotation: Vec<f64>,
    mass_scale: Vec<f64>,
    moi_scale: Vec<f64>,
    force_unbal: Vec<Vec2>,
    /// All balls, taken only when the cycle deletes some (domain condition).
    pub(super) full_balls: Option<Balls>,
    wall_vertices: Vec<Vec2>,
    wall_state: Vec<WallState>,
    contacts: Contacts,
    dt: f64,
    time: f64,
    step: u64,
    energy: Energies,
    ratios: Ratios,
    search_ref: Vec<Vec2>,
    search_ref_walls: Vec<Vec2>,
    search_margin: f64,
    dirty: bool,
    k_tran: Vec<f64>,
    k_rot: Vec<f64>,
    f_abs: Vec<f64>,
}

impl Checkpoint {
    /// Copies the cycle-mutable state of `w`.
    pub fn save(&mut self, w: &World) {
        let b = &w.balls;
        self.n_balls = b.len();
        self.pos.clone_from(&b.pos);
        self.vel.clone_from(&b.vel);
        self.spin.clone_from(&b.spin);
        self.force_contact.clone_from(&b.force_contact);
        self.moment_contact.clone_from(&b.moment_contact);
        self.disp.clone_from(&b.disp);
        self.rotation.clone_from(&b.rotation);
        self.mass_scale.clone_from(&b.mass_scale);
        self.moi_scale.clone_from(&b.moi_scale);
        self.force_unbal.clone_from(&b.force_unbal);
        self.full_balls = None;
        self.armed = true;
        self.wall_vertices.clear();
        self.wall_state.clear();
        for wl in &w.walls {
            self.wall_vertices.extend_from_slice(&wl.vertices);
            self.wall_state.push((
                wl.vel,
                wl.spin,
                wl.rot_center,
                wl.force_contact,
                wl.moment_contact,
                wl.disp,
                wl.rotation,
            ));
        }
        self.rows_full = false;
        self.contacts.stride = w.contacts.stride;
        self.contacts.next_id = w.contacts.next_id;
        self.dt = w.dt;
        self.time = w.time;
        self.step = w.step;
        self.energy = w.energy;
        self.ratios = w.ratios;
        self.search_ref.clone_from(&w.search_ref);
        self.search_ref_walls.clone_from(&w.search_ref_walls);
        self.search_margin = w.search_margin;
        self.dirty = w.dirty;
        self.k_tran.clone_from(&w.scratch.k_tran);
        self.k_rot.clone_from(&w.scratch.k_rot);
        self.f_abs.clone_from(&w.scratch.f_abs);
        self.n_vertices = self.wall_vertices.len();
    }

    /// Puts the saved state back into `w`; false (and `w` untouched) when
    /// there is no checkpoint of this cycle or the cycle changed the set of
    /// bodies in a way it cannot undo (a callback created or deleted balls
    /// or walls).
    pub fn restore(&mut self, w: &mut World) -> bool {
        let nb = self.full_balls.as_ref().map_or(w.balls.len(), |b| b.len());
        let nv: usize = w.walls.iter().map(|wl| wl.vertices.len()).sum();
        if !self.armed
            || nb != self.n_balls
            || w.walls.len() != self.wall_state.len()
            || nv != self.n_vertices
        {
            return false;
        }
        self.armed = false;
        if let Some(full) = self.full_balls.take() {
            w.balls = full;
            w.balls.rebuild_index();
        }
        let b = &mut w.balls;
        if b.len() == self.n_balls {
            b.pos.clone_from(&self.pos);
            b.vel.clone_from(&self.vel);
            b.spin.clone_from(&self.spin);
            b.force_contact.clone_from(&self.force_contact);
            b.moment_contact.clone_from(&self.moment_contact);
            b.disp.clone_from(&self.disp);
            b.rotation.clone_from(&self.rotation);
            b.mass_scale.clone_from(&self.mass_scale);
            b.moi_scale.clone_from(&self.moi_scale);
            b.force_unbal.clone_from(&self.force_unbal);
        }
        let mut k = 0;
        for (wl, st) in w.walls.iter_mut().zip(&self.wall_state) {
            let n = wl.vertices.len();
            wl.vertices.copy_from_slice(&self.wall_vertices[k..k + n]);
            k += n;
            (
                wl.vel,
                wl.spin,
                wl.rot_center,
                wl.force_contact,
                wl.moment_contact,
                wl.disp,
                wl.rotation,
            ) = *st;
        }
        // Without a search the contacts were never changed (the failed
        // force stage worked on the spare buffers).
        if self.rows_full {
            w.contacts.list.clone_from(&self.contacts.list);
            w.contacts.data.clone_from(&self.rows);
        }
        w.contacts.stride = self.contacts.stride;
        w.contacts.next_id = self.contacts.next_id;
        w.dt = self.dt;
        w.time = self.time;
        w.step = self.step;
        w.energy = self.energy;
        w.ratios = self.ratios;
        w.search_ref.clone_from(&self.search_ref);
        w.search_ref_walls.clone_from(&self.search_ref_walls);
        w.search_margin = self.search_margin;
        w.dirty = self.dirty;
        w.scratch.k_tran.clone_from(&self.k_tran);
        w.scratch.k_rot.clone_from(&self.k_rot);
        w.scratch.f_abs.clone_from(&self.f_abs);
        true
    }
}

impl World {
    /// Whether a plugin model is in use (by a contact or the CMAT): cycles
    /// then take a checkpoint so a failing plugin leaves the model intact.
    pub fn plugins_in_use(&self) -> bool {
        if !self.registry.has_plugins() {
            return false;
        }
        let is_plugin = |m: usize| {
            matches!(
                self.registry.get(m),
                crate::contact_models::Model::Plugin(_)
            )
        };
        self.contacts
            .list
            .iter()
            .any(|c| is_plugin(c.model as usize))
            || self
                .cmat
                .defaults
                .iter()
                .flatten()
                .chain(self.cmat.entries.iter().map(|(s, _)| s))
                .any(|s| is_plugin(s.model))
    }

    /// Takes the checkpoint of the cycle about to start.
    pub fn begin_cycle(&mut self) {
        let mut cp = self.checkpoint.take().unwrap_or_default();
        cp.save(self);
        self.checkpoint = Some(cp);
    }

    /// Before a spatial search changes the contact rows of a checkpointed
    /// cycle: copy them all.
    pub fn checkpoint_rows(&mut self) {
        if let Some(cp) = self.checkpoint.as_mut() {
            if cp.armed && !cp.rows_full {
                cp.contacts.list.clone_from(&self.contacts.list);
                cp.rows.clone_from(&self.contacts.data);
                cp.rows_full = true;
            }
        }
    }

    /// Whether the cycle now running has a checkpoint.
    pub fn cycle_checkpointed(&self) -> bool {
        self.checkpoint.as_ref().is_some_and(|c| c.armed)
    }

    /// The cycle completed: its checkpoint can no longer be restored.
    pub fn end_cycle(&mut self) {
        if let Some(cp) = self.checkpoint.as_mut() {
            cp.armed = false;
        }
    }

    /// Returns the model to the checkpoint of [`World::begin_cycle`];
    /// false when there is none for this cycle or it cannot be restored.
    pub fn abort_cycle(&mut self) -> bool {
        match self.checkpoint.take() {
            Some(mut cp) => {
                let ok = cp.restore(self);
                self.checkpoint = Some(cp);
                ok
            }
            None => false,
        }
    }
}
