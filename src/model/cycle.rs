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
//! A new stage is a `stage_*` method here and a [`Stage`] variant with its
//! case in [`World::run_stage`]; the loop over cycles
//! ([`super::run`]) and [`World::cycle_once`] then run it in order, with
//! the callbacks registered between stage numbers. Keep each stage free of
//! allocation.

use super::ball::fix;
use super::contact::ContactKind;
use super::domain::Condition;
use super::run::Stage;
use super::{Error, TimestepMode, World};
use crate::contact_models::{event, BatchIn, BatchLaw, BatchOut, FdInput, FdOutput, Registry};
use crate::math::Vec2;
use rayon::prelude::*;

/// Largest fraction of its radius a ball may move in one automatic step.
pub const KINEMATIC_FRACTION: f64 = 0.1;

/// Contacts below this count are processed serially (same results, less overhead).
const PAR_THRESHOLD: usize = 4096;

/// Contacts per parallel work item.
pub const CHUNK: usize = 512;

/// Plugin contacts per batched call.
const BATCH: usize = 64;

#[inline]
fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl World {
    /// Checks the model and brings contacts and sums up to date before
    /// cycling (PFC's cycle initialisation).
    pub fn prepare_cycling(&mut self) -> Result<(), Error> {
        if self.setup.domain.is_none()
            && (!self.bodies.balls.is_empty() || !self.bodies.walls.is_empty())
        {
            return Err(Error::NoDomain);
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
        self.sum_stiffness();
        Ok(())
    }

    /// Zeroes all velocities and spins that are not fixed (`model calm`).
    pub fn calm(&mut self) {
        let b = &mut self.bodies.balls;
        for i in 0..b.len() {
            if b.fixed[i] & fix::VX == 0 {
                b.vel[i].x = 0.0;
            }
            if b.fixed[i] & fix::VY == 0 {
                b.vel[i].y = 0.0;
            }
            if b.fixed[i] & fix::SPIN == 0 {
                b.spin[i] = 0.0;
            }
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
            Stage::Forces => self.stage_forces(),
        }
    }

    /// Stage 0: the timestep.
    pub fn stage_timestep(&mut self) -> Result<(), Error> {
        let n = self.bodies.balls.len();
        if self.scratch.sums.k_tran.len() != n {
            self.sum_stiffness();
        }
        match self.setup.timestep.mode {
            TimestepMode::Fix(dt) => self.clock.dt = dt,
            TimestepMode::Scale(f) => {
                let b = &mut self.bodies.balls;
                let k = (f / self.setup.timestep.safety).powi(2);
                for i in 0..n {
                    let m = b.density[i] * std::f64::consts::PI * b.radius[i] * b.radius[i];
                    let moi = 0.5 * m * b.radius[i] * b.radius[i];
                    let kt = self.scratch.sums.k_tran[i];
                    let kr = self.scratch.sums.k_rot[i];
                    let ms = if kt > 0.0 && m > 0.0 { kt * k / m } else { 1.0 };
                    let is = if kr > 0.0 && moi > 0.0 {
                        kr * k / moi
                    } else {
                        1.0
                    };
                    if ms != b.mass_scale[i] {
                        b.vel[i] = b.vel[i] * (b.mass_scale[i] / ms);
                        b.mass_scale[i] = ms;
                    }
                    if is != b.moi_scale[i] {
                        b.spin[i] *= b.moi_scale[i] / is;
                        b.moi_scale[i] = is;
                    }
                }
                self.clock.dt = f;
            }
            TimestepMode::Automatic => {
                let kin = self.kinematic_limit().min(self.model_timestep_limit());
                let mut dt = self.limited_dt(self.stiffness_limit(), kin);
                if self.clock.dt == 0.0 && !self.contacts.is_empty() {
                    // First step: a viscous chain's stiffness depends on the
                    // step it limits (1/C of thesis eq. 66), so iterate
                    // h = safety·√(m/k(h)) from above to its fixed point.
                    let mut h = self.stiffness_h();
                    for _ in 0..64 {
                        if (dt - h).abs() <= 1e-6 * h {
                            break;
                        }
                        h = dt;
                        self.sum_stiffness_at(h);
                        dt = self.limited_dt(self.stiffness_limit(), kin);
                    }
                }
                if self.clock.dt > 0.0 {
                    dt = dt.min(self.clock.dt * self.setup.timestep.increment);
                }
                if self
                    .scratch
                    .sums
                    .k_tran
                    .iter()
                    .chain(&self.scratch.sums.k_rot)
                    .any(|k| !k.is_finite())
                {
                    return Err(Error::NonFiniteStiffness);
                }
                if !(dt > 0.0 && dt.is_finite()) {
                    return Err(Error::TimestepCollapsed(dt));
                }
                self.clock.dt = dt;
            }
        }
        Ok(())
    }

    /// The smallest √(m/Σk) and √(I/Σk_rot) over bodies not fully fixed
    /// (fixed bodies do not constrain the stiffness limit, reference §8.1).
    fn stiffness_limit(&self) -> f64 {
        let b = &self.bodies.balls;
        let mut crit = f64::INFINITY;
        for i in 0..b.len() {
            if b.fixed[i] == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            let kt = self.scratch.sums.k_tran[i];
            if kt > 0.0 {
                crit = crit.min((b.mass(i) * b.mass_scale[i] / kt).sqrt());
            }
            let kr = self.scratch.sums.k_rot[i];
            if kr > 0.0 {
                crit = crit.min((b.moi(i) * b.moi_scale[i] / kr).sqrt());
            }
        }
        crit
    }

    /// The kinematic limit: no ball (fixed or free) and no moving wall point
    /// moves more than [`KINEMATIC_FRACTION`] of a radius in one step.
    fn kinematic_limit(&self) -> f64 {
        let b = &self.bodies.balls;
        let n = b.len();
        let mut kin = f64::INFINITY;
        for i in 0..n {
            let m = b.mass(i) * b.mass_scale[i];
            let s = KINEMATIC_FRACTION * b.radius[i];
            let v = b.vel[i].length();
            let f = b.force_contact[i] + b.force_app[i] + self.setup.gravity * b.mass(i);
            let a = if b.fixed[i] == fix::VX | fix::VY | fix::SPIN {
                0.0
            } else {
                f.length() / m
            };
            // Root of v·t + a·t²/2 = s, in the form without cancellation
            // ((−v + √(v² + 2as))/a loses everything when 2as ≪ v²).
            let t = if v > 0.0 || a > 0.0 {
                2.0 * s / (v + (v * v + 2.0 * a * s).sqrt())
            } else {
                f64::INFINITY
            };
            kin = kin.min(t);
        }
        if n > 0
            && self
                .bodies
                .walls
                .iter()
                .any(|w| w.vel != Vec2::ZERO || w.spin != 0.0)
        {
            let rmin = b.radius.iter().cloned().fold(f64::INFINITY, f64::min);
            for w in &self.bodies.walls {
                let c = w.rotation_center();
                let reach = w
                    .vertices
                    .iter()
                    .map(|v| (*v - c).length())
                    .fold(0.0, f64::max);
                let speed = w.vel.length() + w.spin.abs() * reach;
                if speed > 0.0 {
                    kin = kin.min(KINEMATIC_FRACTION * rmin / speed);
                }
            }
        }
        kin
    }

    /// The smallest timestep limit the contact models give for their
    /// contacts (models that limit it themselves, beyond their stiffness).
    fn model_timestep_limit(&self) -> f64 {
        if !self.models.registry.any_limits_timestep() {
            return f64::INFINITY;
        }
        let mut t = f64::INFINITY;
        for (i, c) in self.contacts.list.iter().enumerate() {
            let m = self.models.registry.get(c.model as usize);
            if m.limits_timestep() {
                t = t.min(m.get().timestep_limit(self.contacts.row(i)));
            }
        }
        t
    }

    /// Safety factor, kinematic limit and `maximum` applied to a stiffness limit.
    fn limited_dt(&self, crit: f64, kin: f64) -> f64 {
        let mut dt = (crit * self.setup.timestep.safety).min(kin);
        if !dt.is_finite() {
            dt = self.setup.timestep.maximum.unwrap_or(1.0);
        }
        if let Some(mx) = self.setup.timestep.maximum {
            dt = dt.min(mx);
        }
        dt
    }

    /// The timestep at which contact stiffnesses are evaluated: the step
    /// about to be taken when known, else the last one, else an upper
    /// bound the first-step iteration starts from.
    pub fn stiffness_h(&self) -> f64 {
        match self.setup.timestep.mode {
            TimestepMode::Fix(d) | TimestepMode::Scale(d) => d,
            TimestepMode::Automatic if self.clock.dt > 0.0 => self.clock.dt,
            TimestepMode::Automatic => self.setup.timestep.maximum.unwrap_or(1.0),
        }
    }

    /// Mechanical ratios (reference §8.5) from the forces of the force stage
    /// just completed: per ball not fully fixed, |F_unbalanced| against
    /// Σ|contact forces| + |m g| + |applied force|.
    fn compute_ratios(&mut self) {
        let g = self.setup.gravity;
        let b = &self.bodies.balls;
        let (mut sum_u, mut sum_a, mut max_u, mut local) = (0.0, 0.0, 0.0f64, 0.0f64);
        let mut counted = 0usize;
        for i in 0..b.len() {
            if b.fixed[i] == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            let m = b.mass(i);
            let fu = (b.force_contact[i] + g * m + b.force_app[i]).length();
            let fa = self.scratch.sums.f_abs[i] + (g * m).length() + b.force_app[i].length();
            sum_u += fu;
            sum_a += fa;
            max_u = max_u.max(fu);
            if fa > 0.0 {
                local = local.max(fu / fa);
            }
            counted += 1;
        }
        self.clock.ratios = if counted > 0 && sum_a > 0.0 {
            let ma = sum_a / counted as f64;
            super::Ratios {
                average: sum_u / counted as f64 / ma,
                maximum: max_u / ma,
                local,
                unbal_average: sum_u / counted as f64,
                unbal_maximum: max_u,
            }
        } else {
            super::Ratios::default()
        };
    }

    /// Stage 10 and 20: law of motion for balls, wall motion, domain
    /// conditions, time advance.
    pub fn stage_motion(&mut self) {
        let dt = self.clock.dt;
        let g = self.setup.gravity;
        let track = self.setup.energy_on;
        let n = self.bodies.balls.len();
        let mut body_work = 0.0;
        let mut damp_work = 0.0;
        let b = &mut self.bodies.balls;
        for i in 0..n {
            let m = b.mass(i);
            let mi = m * b.mass_scale[i];
            let ii = b.moi(i) * b.moi_scale[i];
            let fbody = g * m + b.force_app[i];
            let f = b.force_contact[i] + fbody;
            let mom = b.moment_contact[i] + b.moment_app[i];
            b.force_unbal[i] = f;
            let fx = b.fixed[i];
            let alpha = b.damp[i];
            let v = b.vel[i];
            let fd = Vec2::new(-alpha * f.x.abs() * sgn(v.x), -alpha * f.y.abs() * sgn(v.y));
            let md = -alpha * mom.abs() * sgn(b.spin[i]);
            if fx & fix::VX == 0 {
                b.vel[i].x += (f.x + fd.x) / mi * dt;
            }
            if fx & fix::VY == 0 {
                b.vel[i].y += (f.y + fd.y) / mi * dt;
            }
            if fx & fix::SPIN == 0 {
                b.spin[i] += (mom + md) / ii * dt;
            }
            let dx = b.vel[i] * dt;
            let dth = b.spin[i] * dt;
            b.pos[i] += dx;
            b.disp[i] += dx;
            b.rotation[i] += dth;
            if track {
                body_work += fbody.dot(dx) + b.moment_app[i] * dth;
                damp_work -= fd.dot(dx) + md * dth;
            }
        }
        if track {
            self.clock.energy.body_work += body_work;
            self.clock.energy.local_damping += damp_work;
        }
        let mut bw = 0.0;
        for w in &mut self.bodies.walls {
            if track {
                bw -= w.force_contact.dot(w.vel * dt) + w.moment_contact * w.spin * dt;
            }
            w.advance(dt);
        }
        if track {
            self.clock.energy.boundary_work += bw;
        }
        self.apply_domain_conditions();
        self.clock.time += dt;
        self.clock.step += 1;
    }

    fn apply_domain_conditions(&mut self) {
        let Some(dom) = self.setup.domain else { return };
        let b = &mut self.bodies.balls;
        self.scratch.doomed.clear();
        for i in 0..b.len() {
            let p = b.pos[i];
            let r = b.radius[i];
            for k in 0..2 {
                let (x, lo, hi) = if k == 0 {
                    (p.x, dom.lo.x, dom.hi.x)
                } else {
                    (p.y, dom.lo.y, dom.hi.y)
                };
                match dom.cond[k] {
                    Condition::Periodic => {}
                    Condition::Stop => {
                        if x < lo || x > hi {
                            b.vel[i] = Vec2::ZERO;
                            b.spin[i] = 0.0;
                        }
                    }
                    Condition::Reflect => {
                        let v = if k == 0 {
                            &mut b.vel[i].x
                        } else {
                            &mut b.vel[i].y
                        };
                        let c = if k == 0 {
                            &mut b.pos[i].x
                        } else {
                            &mut b.pos[i].y
                        };
                        if x < lo {
                            *v = v.abs();
                            *c = 2.0 * lo - x;
                        } else if x > hi {
                            *v = -v.abs();
                            *c = 2.0 * hi - x;
                        }
                    }
                    Condition::Destroy => {
                        if x - r < lo || x + r > hi {
                            self.scratch.doomed.push(i);
                        }
                    }
                }
            }
            if dom.any_periodic() {
                dom.wrap(&mut b.pos[i]);
            }
        }
        if !self.scratch.doomed.is_empty() {
            // A checkpoint taken before this cycle notes which bodies it
            // had (rare: an allocation); one kept over several cycles
            // cannot be restored exactly (runs that may delete take one
            // before every cycle).
            if let Some(cp) = self.run.checkpoint.as_mut().filter(|c| c.is_armed()) {
                if cp.window > 1 {
                    cp.broken = true;
                } else if cp.ids_at_delete.is_none() {
                    cp.ids_at_delete = Some(self.bodies.balls.id.clone());
                }
            }
            let mut kill = vec![false; self.bodies.balls.len()];
            for &i in &self.scratch.doomed {
                kill[i] = true;
            }
            self.delete_balls(&kill);
        }
    }

    /// Stage 30: spatial search when a body moved far enough.
    pub fn stage_search(&mut self) -> Result<(), Error> {
        if (self.setup.large_strain || self.search.stale) && self.needs_search() {
            self.run_search()?;
        }
        Ok(())
    }

    /// Stages 40 and 42: the force–displacement law of every contact, then
    /// force, moment and stiffness sums per body in contact order.
    pub fn stage_forces(&mut self) -> Result<(), Error> {
        let stride = self.contacts.stride.max(1);
        // Borrow split: contacts are mutated, everything else is read.
        let mut list = std::mem::take(&mut self.contacts.list);
        let mut data = std::mem::take(&mut self.contacts.data);
        let n = list.len();
        if data.len() < n * stride {
            data.resize(n * stride, 0.0);
        }
        let ctx = ForceCtx {
            w: &*self,
            dt: self.clock.dt,
            can_fail: self.run.can_fail,
            track: self.setup.energy_on,
        };
        let run = |k: usize, l: &mut [super::contact::Contact], d: &mut [f64]| {
            ctx.chunk(k * CHUNK, l, d, stride).err()
        };
        // A failure (plugin error) is reported for the lowest contact index,
        // whatever the thread count: the serial path uses the same chunks.
        let lowest = |a: Option<(usize, String)>, b: Option<(usize, String)>| match (a, b) {
            (Some(a), Some(b)) => Some(if a.0 <= b.0 { a } else { b }),
            (a, b) => a.or(b),
        };
        let parallel = n >= PAR_THRESHOLD && rayon::current_num_threads() > 1;
        let rows = &mut data[..n * stride];
        let failed = if parallel {
            list.par_chunks_mut(CHUNK)
                .zip(rows.par_chunks_mut(CHUNK * stride))
                .enumerate()
                .map(|(k, (l, d))| run(k, l, d))
                .reduce(|| None, lowest)
        } else {
            list.chunks_mut(CHUNK)
                .zip(rows.chunks_mut(CHUNK * stride))
                .enumerate()
                .find_map(|(k, (l, d))| run(k, l, d))
        };
        self.contacts.list = list;
        self.contacts.data = data;
        if let Some((i, msg)) = failed {
            let c = &self.contacts.list[i];
            let who = self.models.registry.get(c.model as usize).get().origin();
            return Err(Error::Contact {
                id: c.id,
                who,
                message: msg,
            });
        }
        self.sum_forces();
        self.compute_ratios();
        // Blow-up guard: a non-finite force stops the cycle.
        for (i, c) in self.contacts.list.iter().enumerate() {
            if !c.force.is_finite() {
                let m = self.models.registry.get(c.model as usize).get();
                // A row made invalid mid-cycle (e.g. a callback installed a
                // model without properties) says why.
                if let Err(e) = m.check(self.contacts.row(i)) {
                    return Err(Error::Contact {
                        id: c.id,
                        who: m.name().to_string(),
                        message: e,
                    });
                }
                return Err(Error::NonFiniteForce {
                    id: c.id,
                    model: m.name(),
                });
            }
        }
        Ok(())
    }

    /// Stiffness sums only (before the first cycle).
    pub fn sum_stiffness(&mut self) {
        self.sum_stiffness_at(self.stiffness_h());
    }

    /// Stiffness sums with the contact stiffnesses evaluated for timestep `h`.
    pub fn sum_stiffness_at(&mut self, h: f64) {
        let n = self.bodies.balls.len();
        self.scratch.sums.k_tran.clear();
        self.scratch.sums.k_tran.resize(n, 0.0);
        self.scratch.sums.k_rot.clear();
        self.scratch.sums.k_rot.resize(n, 0.0);
        for i in 0..self.contacts.list.len() {
            let c = &self.contacts.list[i];
            let k = self
                .models
                .registry
                .get(c.model as usize)
                .stiffness(self.contacts.row(i), h);
            self.add_stiffness(i, k);
        }
    }

    #[inline]
    fn add_stiffness(&mut self, i: usize, k: crate::contact_models::Stiffness) {
        let c = &self.contacts.list[i];
        if k.kn == 0.0 && k.ks == 0.0 && k.kr == 0.0 {
            return;
        }
        let e1 = c.e1 as usize;
        let r1 = self.bodies.balls.radius[e1];
        self.scratch.sums.k_tran[e1] += k.kn + k.ks;
        self.scratch.sums.k_rot[e1] += k.ks * r1 * r1 + k.kr;
        if c.kind == ContactKind::BallBall {
            let e2 = c.e2 as usize;
            let r2 = self.bodies.balls.radius[e2];
            self.scratch.sums.k_tran[e2] += k.kn + k.ks;
            self.scratch.sums.k_rot[e2] += k.ks * r2 * r2 + k.kr;
        }
    }

    fn sum_forces(&mut self) {
        let n = self.bodies.balls.len();
        let b = &mut self.bodies.balls;
        b.force_contact.iter_mut().for_each(|f| *f = Vec2::ZERO);
        b.moment_contact.iter_mut().for_each(|m| *m = 0.0);
        self.scratch.sums.f_abs.clear();
        self.scratch.sums.f_abs.resize(n, 0.0);
        for w in &mut self.bodies.walls {
            w.force_contact = Vec2::ZERO;
            w.moment_contact = 0.0;
        }
        let auto = !matches!(self.setup.timestep.mode, TimestepMode::Fix(_));
        if auto {
            self.scratch.sums.k_tran.clear();
            self.scratch.sums.k_tran.resize(n, 0.0);
            self.scratch.sums.k_rot.clear();
            self.scratch.sums.k_rot.resize(n, 0.0);
        }
        self.scratch.events.clear();
        let dt = self.clock.dt;
        let mut advice: Option<usize> = None;
        for i in 0..self.contacts.list.len() {
            let c = &self.contacts.list[i];
            if c.events != 0 {
                let ev = c.events & !event::WARN;
                if ev != 0 && self.run.want_events {
                    self.scratch.events.push((c.id, ev, c.model));
                }
                if c.events & event::WARN != 0
                    && advice.is_none()
                    && !self.run.warned_models.contains(&c.model)
                {
                    advice = Some(i);
                }
            }
            if auto && c.model as usize != Registry::NULL {
                let k = self
                    .models
                    .registry
                    .get(c.model as usize)
                    .stiffness(self.contacts.row(i), dt);
                self.add_stiffness(i, k);
            }
            let c = &self.contacts.list[i];
            if !c.active {
                continue;
            }
            let f = c.force;
            let e1 = c.e1 as usize;
            let b = &mut self.bodies.balls;
            let x1 = b.pos[e1];
            b.force_contact[e1] -= f;
            b.moment_contact[e1] += (c.point - x1).cross(-f) - c.moment;
            let fl = f.length();
            self.scratch.sums.f_abs[e1] += fl;
            match c.kind {
                ContactKind::BallBall => {
                    let e2 = c.e2 as usize;
                    // Image-corrected centre of end 2.
                    let x2 = c.point + c.normal * (b.radius[e2] + 0.5 * c.gap);
                    b.force_contact[e2] += f;
                    b.moment_contact[e2] += (c.point - x2).cross(f) + c.moment;
                    self.scratch.sums.f_abs[e2] += fl;
                }
                ContactKind::BallFacet => {
                    let w = &mut self.bodies.walls[c.e2 as usize];
                    let ctr = w.rotation_center();
                    w.force_contact += f;
                    w.moment_contact += (c.point - ctr).cross(f) + c.moment;
                }
            }
        }
        if let Some(i) = advice {
            let c = &self.contacts.list[i];
            let m = self.models.registry.get(c.model as usize).get();
            self.run.warned_models.push(c.model);
            if let Some(msg) = m.warning(self.contacts.row(i), dt) {
                self.run.warnings.push(format!("contact {}: {msg}", c.id));
            }
        }
    }
}

/// Read-only context of the force stage.
#[derive(Clone, Copy)]
struct ForceCtx<'a> {
    w: &'a World,
    dt: f64,
    can_fail: bool,
    track: bool,
}

impl ForceCtx<'_> {
    /// The contacts `list` (rows in `data`), `base` the index of the first:
    /// models with a batched law (plugins) in batches of consecutive
    /// contacts of one model, the others one by one.
    fn chunk(
        &self,
        base: usize,
        list: &mut [super::contact::Contact],
        data: &mut [f64],
        stride: usize,
    ) -> Result<(), (usize, String)> {
        let mut ins = [BatchIn::default(); BATCH];
        let mut outs = [BatchOut::default(); BATCH];
        let mut idx = [0usize; BATCH];
        let mut nb = 0;
        let mut batch: Option<(u16, &dyn BatchLaw)> = None;
        for k in 0..list.len() {
            let model = list[k].model;
            let Some(law) = self.w.models.registry.get(model as usize).batch_law() else {
                self.contact(&mut list[k], &mut data[k * stride..(k + 1) * stride]);
                continue;
            };
            if let Some((bm, bl)) = batch {
                if nb == BATCH || bm != model {
                    Self::flush(bl, &ins[..nb], &mut outs[..nb], &idx[..nb], list)
                        .map_err(|(j, m)| (base + j, m))?;
                    nb = 0;
                }
            }
            batch = Some((model, law));
            ins[nb] = self.batch_input(&mut list[k], &mut data[k * stride..(k + 1) * stride]);
            idx[nb] = k;
            nb += 1;
        }
        if let (Some((_, bl)), true) = (batch, nb > 0) {
            Self::flush(bl, &ins[..nb], &mut outs[..nb], &idx[..nb], list)
                .map_err(|(j, m)| (base + j, m))?;
        }
        Ok(())
    }

    /// One call of a batched law; applies the outputs to the contacts.
    fn flush(
        law: &dyn BatchLaw,
        ins: &[BatchIn],
        outs: &mut [BatchOut],
        idx: &[usize],
        list: &mut [super::contact::Contact],
    ) -> Result<(), (usize, String)> {
        law.forces(ins, outs)
            .map_err(|e| (idx[e.index], e.message))?;
        for (o, &k) in outs.iter().zip(idx) {
            let c = &mut list[k];
            let active = o.active != 0;
            c.fn_ = if active { o.fn_ } else { 0.0 };
            c.fs = if active { o.fs } else { 0.0 };
            c.moment = if active { o.moment } else { 0.0 };
            c.force = c.normal * c.fn_ + c.normal.perp() * c.fs;
            // Events raised on the step a contact parts (a bridge's rupture,
            // slip ending) still reach callbacks.
            c.events = (o.events & !event::ACTIVATED)
                | if active && !c.active {
                    event::ACTIVATED
                } else {
                    0
                };
            c.active = active;
        }
        Ok(())
    }

    /// Geometry of a contact and its batch input.
    fn batch_input(&self, c: &mut super::contact::Contact, row: &mut [f64]) -> BatchIn {
        let (g, d, dth, m_eff, r2) = self.kinematics(c);
        let s = g.normal.perp();
        c.gap = g.gap;
        c.normal = g.normal;
        c.point = g.point;
        c.facet = g.facet;
        c.events = 0;
        BatchIn {
            slots: row.as_mut_ptr(),
            contact_id: c.id,
            gap: g.gap,
            dn: d.dot(g.normal),
            ds: d.dot(s),
            dtheta: dth,
            dt: self.dt,
            r1: self.w.bodies.balls.radius[c.e1 as usize],
            r2,
            m_eff,
            normal: [g.normal.x, g.normal.y],
            point: [g.point.x, g.point.y],
            kind: (c.kind == ContactKind::BallFacet) as u32,
            was_active: c.active as u32,
            can_fail: self.can_fail as u32,
            track_energy: self.track as u32,
        }
    }

    /// Geometry, relative displacement over the step, relative rotation,
    /// effective mass and radius of end 2 (0 for a facet).
    #[inline]
    fn kinematics(
        &self,
        c: &super::contact::Contact,
    ) -> (super::detect::Geometry, Vec2, f64, f64, f64) {
        let w = self.w;
        let (e1, e2) = (c.e1 as usize, c.e2 as usize);
        let g = w.pair_geometry(c.kind, e1, e2);
        let b = &w.bodies.balls;
        let x1 = b.pos[e1];
        let v1 = b.vel[e1] + Vec2::spin_cross(b.spin[e1], g.point - x1);
        let m1 = b.mass(e1) * b.mass_scale[e1];
        let (v2, w2, m_eff, r2) = match c.kind {
            ContactKind::BallBall => {
                let x2 = x1 + g.branch;
                let m2 = b.mass(e2) * b.mass_scale[e2];
                (
                    b.vel[e2] + Vec2::spin_cross(b.spin[e2], g.point - x2),
                    b.spin[e2],
                    m1 * m2 / (m1 + m2),
                    b.radius[e2],
                )
            }
            ContactKind::BallFacet => {
                let wall = &w.bodies.walls[e2];
                (wall.velocity_at(g.point), wall.spin, m1, 0.0)
            }
        };
        let d = (v2 - v1) * self.dt;
        (g, d, (w2 - b.spin[e1]) * self.dt, m_eff, r2)
    }

    #[inline]
    fn contact(&self, c: &mut super::contact::Contact, row: &mut [f64]) {
        let w = self.w;
        let (g, d, dtheta, m_eff, r2) = self.kinematics(c);
        let s = g.normal.perp();
        let model = w.models.registry.get(c.model as usize);
        c.gap = g.gap;
        c.normal = g.normal;
        c.point = g.point;
        c.facet = g.facet;
        c.events = 0;
        let active = model.is_active(row, g.gap);
        if active {
            let inp = FdInput {
                gap: g.gap,
                dn: d.dot(g.normal),
                ds: d.dot(s),
                dtheta,
                dt: self.dt,
                geom: crate::contact_models::EndGeometry {
                    r1: w.bodies.balls.radius[c.e1 as usize],
                    r2,
                },
                m_eff,
                activated: !c.active,
                can_fail: self.can_fail,
                track_energy: self.track,
            };
            let mut out = FdOutput::default();
            model.force_displacement(row, &inp, &mut out);
            c.fn_ = out.fn_;
            c.fs = out.fs;
            c.moment = out.moment;
            c.force = g.normal * out.fn_ + s * out.fs;
            c.events = out.events | if c.active { 0 } else { event::ACTIVATED };
        } else {
            if c.active {
                model.get().deactivate(row);
            }
            c.fn_ = 0.0;
            c.fs = 0.0;
            c.moment = 0.0;
            c.force = Vec2::ZERO;
        }
        c.active = active;
    }
}
