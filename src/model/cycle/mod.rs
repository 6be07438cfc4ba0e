//! The PFC cycle, as named stages (reference §8.4):
//! (0) [`World::stage_timestep`], (10) [`World::stage_motion`] (law of motion,
//! walls, domain conditions, time), (30) [`World::stage_search`], (40+42)
//! [`World::stage_forces`] (force–displacement of every contact, in parallel,
//! then per-body sums in contact order so results do not depend on the
//! thread count). The session runs callbacks between stages.
//!
//! Law of motion: centred differences with velocities at half steps,
//! v(t+Δt/2) = v(t−Δt/2) + (F + F_d)/m·Δt, x(t+Δt) = x(t) + v(t+Δt/2)Δt, with
//! local damping F_d = −α|F|sign(v) per degree of freedom (reference §8.2).
//! Automatic timestep: Δt = safety·min over bodies of √(m/Σk_tran),
//! √(I/Σk_rot) (stiffnesses reported by the contact models of all existing
//! contacts, so a contact about to activate already limits the step), also
//! limited so that no ball moves more than [`KINEMATIC_FRACTION`] of its
//! radius in one step, growing at most by `increment` per cycle.
//!
//! One file per stage: [`timestep`], [`motion`], [`forces`] (the search is
//! [`super::detect`]). A new stage is a file here with its `stage_*`
//! method and a [`Stage`] variant with its case in [`World::run_stage`];
//! the loop over cycles ([`super::run`]) and [`World::cycle_once`] then run
//! it in order, with the callbacks registered between stage numbers. Keep
//! each stage free of allocation.

pub mod forces;
pub mod motion;
pub mod timestep;

use super::ball::fix;
use super::run::Stage;
use super::{Error, World};

/// Largest fraction of its radius a ball may move in one automatic step.
pub const KINEMATIC_FRACTION: f64 = 0.1;

impl World {
    /// Checks the model and brings contacts and sums up to date before
    /// cycling (PFC's cycle initialisation).
    pub fn prepare_cycling(&mut self) -> Result<(), Error> {
        if self.setup.domain.is_none()
            && (!self.bodies.balls.is_empty() || !self.bodies.walls.is_empty())
        {
            return Err(Error::NoDomain);
        }
        let cl = &self.bodies.clumps;
        for k in 0..cl.len() {
            if cl.density[k].is_nan() || cl.density[k] <= 0.0 {
                return Err(Error::ClumpDensity {
                    id: cl.id[k],
                    density: cl.density[k],
                });
            }
        }
        for i in 0..self.bodies.balls.len() {
            if self.bodies.balls.density[i].is_nan() || self.bodies.balls.density[i] <= 0.0 {
                return Err(Error::Density {
                    id: self.bodies.balls.id[i],
                    density: self.bodies.balls.density[i],
                });
            }
        }
        // Inherited values first, so the checks see the rows that will cycle.
        self.update_inheritance()?;
        for (i, c) in self.contacts.list.iter().enumerate() {
            let m = self.models.registry.get(c.model as usize).get();
            m.check(self.contacts.row(i))
                .map_err(|message| Error::Contact {
                    id: c.id,
                    who: m.name().to_string(),
                    message,
                })?;
        }
        // Contacts made while cycling get the table's rows: check them too.
        let kinds = ["ball-ball", "ball-facet"];
        let slots = self
            .setup
            .cmat
            .defaults
            .iter()
            .enumerate()
            .filter_map(|(k, s)| {
                s.as_ref()
                    .map(|s| (format!("contact cmat default type {}", kinds[k]), s))
            });
        let entries = self
            .setup
            .cmat
            .entries
            .iter()
            .enumerate()
            .map(|(k, (s, _))| (format!("contact cmat entry {}", k + 1), s));
        for (what, slot) in slots.chain(entries) {
            let m = self.models.registry.get(slot.model).get();
            m.check(&slot.row).map_err(|message| Error::CmatSlot {
                slot: what,
                model: m.name(),
                message,
            })?;
        }
        if self.needs_search() {
            self.run_search()?;
        }
        if !matches!(self.setup.timestep.mode, crate::model::TimestepMode::Fix(_)) {
            self.sum_stiffness();
        }
        Ok(())
    }

    /// Zeroes all velocities and spins that are not fixed (`model calm`).
    pub fn calm(&mut self) {
        fn calm_body(fixed: u8, vel: &mut crate::math::Vec2, spin: &mut f64) {
            if fixed & fix::VX == 0 {
                vel.x = 0.0;
            }
            if fixed & fix::VY == 0 {
                vel.y = 0.0;
            }
            if fixed & fix::SPIN == 0 {
                *spin = 0.0;
            }
        }
        let b = &mut self.bodies.balls;
        for i in 0..b.len() {
            calm_body(b.fixed[i], &mut b.vel[i], &mut b.spin[i]);
        }
        // Clumps too, their pebbles with them.
        for k in 0..self.bodies.clumps.len() {
            let c = &mut self.bodies.clumps;
            calm_body(c.fixed[k], &mut c.vel[k], &mut c.spin[k]);
            self.sync_clump(k);
        }
    }

    /// One full cycle without callbacks: every stage in order.
    pub fn cycle_once(&mut self) -> Result<(), Error> {
        for s in Stage::ALL {
            self.run_stage(s)?;
        }
        Ok(())
    }

    /// Runs one stage of the cycle.
    pub fn run_stage(&mut self, s: Stage) -> Result<(), Error> {
        match s {
            Stage::Timestep => self.stage_timestep(),
            Stage::Motion => {
                self.stage_motion();
                Ok(())
            }
            Stage::Search => self.stage_search(),
            Stage::Forces => {
                self.stage_forces()?;
                if self.run.budget.on() {
                    let t = self.run.profile.start();
                    self.sample_budget();
                    let n = self.contacts.list.len() as u64;
                    self.run
                        .profile
                        .stop(crate::model::profile::Part::Budget, t, n);
                }
                Ok(())
            }
        }
    }
    /// Stage 30: spatial search when a body moved far enough.
    pub fn stage_search(&mut self) -> Result<(), Error> {
        if (self.setup.large_strain || self.search.stale) && self.needs_search() {
            self.run_search()?;
            self.run.profile.searched();
        }
        Ok(())
    }
}
