//! Checkpoints: what cycling changes, copied so that a failing plugin call
//! can leave the model at the end of the last completed cycle (issue 5).
//! Only taken while plugin models are in use; the buffers are reused, so
//! the steady cycle does not allocate.
//!
//! A checkpoint need not be taken before every cycle. Cycling is
//! deterministic, so `model cycle` (`command::model::run_cycles`) takes one
//! every [`REPLAY_WINDOW`] cycles and, when a cycle fails, restores it and
//! runs the completed cycles after it again. A cycle that ran rhai code
//! (callbacks, events, fish histories, fish-halt) must not run again, so the
//! next one takes a new checkpoint; a cycle with a callback due before its
//! force stage takes one first; runs that may delete bodies (a `destroy`
//! domain condition) take one before every cycle.
//!
//! A new piece of state that the cycle changes must be added to
//! [`Checkpoint::save`] and [`Checkpoint::restore`].

use super::ball::Balls;
use super::contact::Contacts;
use super::{Energies, Ratios, World};
use crate::math::Vec2;

/// Cycles between checkpoints when failed cycles can be replayed: the cost
/// of a checkpoint is spread over this many cycles, and a failure replays
/// at most this many less one.
pub const REPLAY_WINDOW: u64 = 64;

/// What a cycle changes in a wall: velocity, spin, rotation centre,
/// force, moment, displacement, rotation.
type WallState = (Vec2, f64, Option<Vec2>, Vec2, f64, Vec2, f64);

/// The cycle-mutable state of a [`World`].
#[derive(Clone, Debug, Default)]
pub struct Checkpoint {
    /// Taken in the `model cycle` now running (a stale one is never restored).
    armed: bool,
    /// Cycles the checkpoint is kept for (1: taken before every cycle).
    pub(super) window: u64,
    /// A ball deletion in a checkpoint kept over several cycles: it can no
    /// longer be restored exactly.
    pub(super) broken: bool,
    /// Ball and wall ids: the restored arrays must land on the same bodies
    /// (a callback may have deleted one and created another).
    ball_ids: Vec<u64>,
    wall_ids: Vec<u64>,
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
    /// Lengths of each history's steps, times and values.
    histories: Vec<(usize, usize, usize)>,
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
    /// Taken in the running cycle command and not yet dropped.
    pub fn is_armed(&self) -> bool {
        self.armed
    }

    /// Copies the cycle-mutable state of `w`, to be kept for `window` cycles.
    pub fn save(&mut self, w: &World, window: u64) {
        let b = &w.balls;
        self.ball_ids.clone_from(&b.id);
        self.wall_ids.clear();
        self.wall_ids.extend(w.walls.iter().map(|wl| wl.id));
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
        self.broken = false;
        self.window = window.max(1);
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
        self.contacts.list.clone_from(&w.contacts.list);
        self.contacts.data.clone_from(&w.contacts.data);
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
        self.histories.clear();
        self.histories.extend(
            w.histories
                .list
                .iter()
                .map(|h| (h.steps.len(), h.times.len(), h.values.len())),
        );
    }

    /// Puts the saved state back into `w`; false (and `w` untouched) when
    /// there is no checkpoint of this run or the cycles since changed the
    /// set of bodies in a way it cannot undo (a callback created or deleted
    /// balls, walls or histories). The checkpoint stays: it can be restored
    /// again.
    pub fn restore(&mut self, w: &mut World) -> bool {
        let ids = self.full_balls.as_ref().map_or(&w.balls.id, |b| &b.id);
        let nv: usize = w.walls.iter().map(|wl| wl.vertices.len()).sum();
        if !self.armed
            || self.broken
            || *ids != self.ball_ids
            || !w
                .walls
                .iter()
                .map(|wl| wl.id)
                .eq(self.wall_ids.iter().copied())
            || nv != self.n_vertices
            || w.histories.list.len() != self.histories.len()
        {
            return false;
        }
        if let Some(full) = self.full_balls.take() {
            w.balls = full;
            w.balls.rebuild_index();
        }
        let b = &mut w.balls;
        if b.len() == self.ball_ids.len() {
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
        w.contacts.list.clone_from(&self.contacts.list);
        w.contacts.data.clone_from(&self.contacts.data);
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
        for (h, &(s, t, v)) in w.histories.list.iter_mut().zip(&self.histories) {
            h.steps.truncate(s);
            h.times.truncate(t);
            h.values.truncate(v);
        }
        true
    }
}

impl World {
    /// Whether a plugin model is in use (by a contact or the CMAT): cycles
    /// then take a checkpoint so a failing plugin leaves the model intact.
    pub fn plugins_in_use(&self) -> bool {
        if !self.registry.any_may_fail() {
            return false;
        }
        let is_plugin = |m: usize| self.registry.get(m).may_fail();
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

    /// Takes a checkpoint before the next cycle, kept for `window` cycles.
    pub fn take_checkpoint(&mut self, window: u64) {
        let mut cp = self.checkpoint.take().unwrap_or_default();
        cp.save(self, window);
        self.checkpoint = Some(cp);
    }

    /// Whether this run has a checkpoint to go back to.
    pub fn has_checkpoint(&self) -> bool {
        self.checkpoint.as_ref().is_some_and(|c| c.armed)
    }

    /// The run ended (or stopped taking checkpoints): its checkpoint can no
    /// longer be restored.
    pub fn drop_checkpoint(&mut self) {
        if let Some(cp) = self.checkpoint.as_mut() {
            cp.armed = false;
            cp.full_balls = None;
        }
    }

    /// Returns the model to the checkpoint of [`World::take_checkpoint`];
    /// false when there is none for this run or it cannot be restored.
    pub fn restore_checkpoint(&mut self) -> bool {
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
