//! Checkpoints: what cycling changes, copied so that a failing plugin call
//! can leave the model at the end of the last completed cycle (issue 5).
//! Only taken while plugin models are in use; the buffers are reused, so
//! the steady cycle does not allocate.
//!
//! A checkpoint need not be taken before every cycle. Cycling is
//! deterministic, so `model cycle` (the loop of `model::run`) takes one
//! every [`REPLAY_WINDOW`] cycles and, when a cycle fails, restores it and
//! runs the completed cycles after it again. A cycle that ran rhai code
//! (callbacks, events, fish histories, fish-halt) must not run again, so the
//! next one takes a new checkpoint; a cycle with a callback due before its
//! force stage takes one first; runs that may delete bodies (a `destroy`
//! domain condition) take one before every cycle.
//!
//! A checkpoint copies whole parts of the world (bodies, contacts, clock,
//! search state, the per-body sums), so a new field of those parts is
//! checkpointed without a change here; a new *part* that the cycle changes
//! must be added to [`Checkpoint::save`] and [`Checkpoint::restore`].

use super::bodies::Bodies;
use super::clock::Clock;
use super::contact::Contacts;
use super::detect::Search;
use super::{Sums, World};

/// Cycles between checkpoints when failed cycles can be replayed: the cost
/// of a checkpoint is spread over this many cycles, and a failure replays
/// at most this many less one.
pub const REPLAY_WINDOW: u64 = 64;

/// The cycle-mutable state of a [`World`]: whole parts, copied with
/// `clone_from` so their buffers are reused.
#[derive(Clone, Debug, Default)]
pub struct Checkpoint {
    /// Taken in the `model cycle` now running (a stale one is never restored).
    armed: bool,
    /// Cycles the checkpoint is kept for (1: taken before every cycle).
    pub(super) window: u64,
    /// A ball deletion in a checkpoint kept over several cycles: it can no
    /// longer be restored exactly.
    pub(super) broken: bool,
    /// The ball ids just before the domain condition deleted balls in the
    /// checkpoint's cycle (the bodies restored must be the ones the cycle
    /// started with, whatever a callback did).
    pub(super) ids_at_delete: Option<Vec<u64>>,
    bodies: Bodies,
    contacts: Contacts,
    clock: Clock,
    search: Search,
    sums: Sums,
    /// Lengths of each history's steps, times and values.
    histories: Vec<(usize, usize, usize)>,
}

impl Checkpoint {
    /// Taken in the running cycle command and not yet dropped.
    pub fn is_armed(&self) -> bool {
        self.armed
    }

    /// Copies the cycle-mutable state of `w`, to be kept for `window` cycles.
    pub fn save(&mut self, w: &World, window: u64) {
        self.armed = true;
        self.broken = false;
        self.window = window.max(1);
        self.ids_at_delete = None;
        self.bodies.clone_from(&w.bodies);
        self.contacts.clone_from(&w.contacts);
        self.clock = w.clock;
        self.search.clone_from(&w.search);
        self.sums.clone_from(&w.scratch.sums);
        self.histories.clear();
        self.histories.extend(
            w.records
                .histories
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
        let ids = self.ids_at_delete.as_ref().unwrap_or(&w.bodies.balls.id);
        let vertices = |b: &Bodies| b.walls.iter().map(|wl| wl.vertices.len()).sum::<usize>();
        if !self.armed
            || self.broken
            || *ids != self.bodies.balls.id
            || !w
                .bodies
                .walls
                .iter()
                .map(|wl| wl.id)
                .eq(self.bodies.walls.iter().map(|wl| wl.id))
            || vertices(&w.bodies) != vertices(&self.bodies)
            || w.records.histories.list.len() != self.histories.len()
        {
            return false;
        }
        self.ids_at_delete = None;
        w.bodies.clone_from(&self.bodies);
        w.contacts.clone_from(&self.contacts);
        w.clock = self.clock;
        w.search.clone_from(&self.search);
        w.scratch.sums.clone_from(&self.sums);
        for (h, &(s, t, v)) in w.records.histories.list.iter_mut().zip(&self.histories) {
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
    pub fn uses_models_that_may_fail(&self) -> bool {
        let reg = &self.models.registry;
        if !reg.any_may_fail() {
            return false;
        }
        let may_fail = |m: usize| reg.get(m).may_fail();
        let cmat = &self.setup.cmat;
        self.contacts
            .list
            .iter()
            .any(|c| may_fail(c.model as usize))
            || cmat
                .defaults
                .iter()
                .flatten()
                .chain(cmat.entries.iter().map(|(s, _)| s))
                .any(|s| may_fail(s.model))
    }

    /// Takes a checkpoint before the next cycle, kept for `window` cycles.
    pub fn take_checkpoint(&mut self, window: u64) {
        let mut cp = self.run.checkpoint.take().unwrap_or_default();
        cp.save(self, window);
        self.run.checkpoint = Some(cp);
    }

    /// Whether this run has a checkpoint to go back to.
    pub fn has_checkpoint(&self) -> bool {
        self.run.checkpoint.as_ref().is_some_and(|c| c.armed)
    }

    /// The run ended (or stopped taking checkpoints): its checkpoint can no
    /// longer be restored.
    pub fn drop_checkpoint(&mut self) {
        if let Some(cp) = self.run.checkpoint.as_mut() {
            cp.armed = false;
            cp.ids_at_delete = None;
        }
    }

    /// Returns the model to the checkpoint of [`World::take_checkpoint`];
    /// false when there is none for this run or it cannot be restored.
    pub fn restore_checkpoint(&mut self) -> bool {
        match self.run.checkpoint.take() {
            Some(mut cp) => {
                let ok = cp.restore(self);
                self.run.checkpoint = Some(cp);
                ok
            }
            None => false,
        }
    }
}
