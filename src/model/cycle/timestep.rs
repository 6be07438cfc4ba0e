//! Stage 0: the timestep — fixed, density-scaled, or automatic from the
//! contacts' stiffnesses, the models' own limits and the kinematic limit
//! (see [`super`] for the rule). A new limit is a function here folded into
//! the automatic step. Whatever the mode, the step is multiplied by the
//! process's [`timestep_factor`] (`--set timestep-scale=s`, for
//! `rpfc sweep --refine` ladders), 1 unless set.

use super::KINEMATIC_FRACTION;
use crate::math::Vec2;
use crate::model::ball::fix;
use crate::model::{Error, TimestepMode, World};

/// The factor on every timestep, as bits (1.0 unless set).
static FACTOR: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(0x3FF0_0000_0000_0000);

/// Sets the factor every timestep of this process is multiplied by (fixed,
/// density-scaled and automatic alike): `rpfc FILE --set timestep-scale=s`
/// runs a script unchanged at s times its steps, so a ladder of runs shows
/// what a coarser or finer step gives. Refused unless positive and finite.
pub fn set_timestep_factor(f: f64) -> Result<(), String> {
    if !(f.is_finite() && f > 0.0) {
        return Err(format!(
            "timestep-scale must be positive and finite, got {f}"
        ));
    }
    FACTOR.store(f.to_bits(), std::sync::atomic::Ordering::Relaxed);
    Ok(())
}

/// The factor on every timestep of this process ([`set_timestep_factor`]).
pub fn timestep_factor() -> f64 {
    f64::from_bits(FACTOR.load(std::sync::atomic::Ordering::Relaxed))
}

impl World {
    /// Stage 0: the timestep.
    pub fn stage_timestep(&mut self) -> Result<(), Error> {
        let n = self.bodies.balls.len();
        // A fixed timestep reads no stiffness (16 bytes per ball not kept).
        let fixed = matches!(self.setup.timestep.mode, TimestepMode::Fix(_));
        if !fixed && self.scratch.sums.k_tran.len() != n {
            self.sum_stiffness();
        }
        let factor = timestep_factor();
        match self.setup.timestep.mode {
            TimestepMode::Fix(dt) => self.clock.dt = dt * factor,
            TimestepMode::Scale(f) => {
                let f = f * factor;
                let track = self.tracks_energy();
                let b = &mut self.bodies.balls;
                let k = (f / self.setup.timestep.safety).powi(2);
                let mass = |b: &crate::model::ball::Balls, i: usize| {
                    b.density[i] * std::f64::consts::PI * b.radius[i] * b.radius[i]
                };
                // A ball without contacts has no stiffness to scale by; it
                // takes the mean scale of the balls that have contacts, so
                // it falls or flies at the pace of the rest (at the real
                // mass and a step of 1 it would leave the model in a few
                // cycles under gravity, as the Hopper tutorial's balls did).
                let mut added = 0.0;
                let (mut sm, mut si, mut cm, mut ci) = (0.0, 0.0, 0usize, 0usize);
                for i in 0..n {
                    let m = mass(b, i);
                    let moi = 0.5 * m * b.radius[i] * b.radius[i];
                    if self.scratch.sums.k_tran[i] > 0.0 && m > 0.0 {
                        sm += self.scratch.sums.k_tran[i] * k / m;
                        cm += 1;
                    }
                    if self.scratch.sums.k_rot[i] > 0.0 && moi > 0.0 {
                        si += self.scratch.sums.k_rot[i] * k / moi;
                        ci += 1;
                    }
                }
                for i in 0..n {
                    let m = mass(b, i);
                    let moi = 0.5 * m * b.radius[i] * b.radius[i];
                    let kt = self.scratch.sums.k_tran[i];
                    let kr = self.scratch.sums.k_rot[i];
                    let ms = if kt > 0.0 && m > 0.0 {
                        kt * k / m
                    } else if cm > 0 {
                        sm / cm as f64
                    } else {
                        b.mass_scale(i)
                    };
                    let is = if kr > 0.0 && moi > 0.0 {
                        kr * k / moi
                    } else if ci > 0 {
                        si / ci as f64
                    } else {
                        b.moi_scale(i)
                    };
                    let (ms0, is0) = (b.mass_scale(i), b.moi_scale(i));
                    if track && (ms != ms0 || is != is0) && b.fixed[i] & fix::PEBBLE == 0 {
                        let ke_t = 0.5 * m * ms0 * b.vel[i].length_sq();
                        let ke_r = 0.5 * moi * is0 * b.spin[i] * b.spin[i];
                        added += ke_t * (ms0 / ms - 1.0) + ke_r * (is0 / is - 1.0);
                    }
                    if ms != ms0 {
                        b.vel[i] = b.vel[i] * (ms0 / ms);
                    }
                    if is != is0 {
                        b.spin[i] *= is0 / is;
                    }
                    if ms != ms0 || is != is0 {
                        b.set_scales(i, ms, is);
                    }
                }
                let (kt, kr) = (
                    std::mem::take(&mut self.scratch.sums.k_tran),
                    std::mem::take(&mut self.scratch.sums.k_rot),
                );
                self.clock.energy.mass_scaling += added;
                self.scale_clumps(&kt, &kr, k);
                self.scratch.sums.k_tran = kt;
                self.scratch.sums.k_rot = kr;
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
                dt *= factor;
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
    /// A clump is one body: its mass and inertia against its pebbles'
    /// stiffness sums ([`World::clump_stiffness`]); a pebble's own mass
    /// would ask for a step several times too small, and the step would
    /// turn contact dashpots (c = 2β√(m kₙ), with the clump's mass) into a
    /// stiffness c/Δt that outruns the wall servo's gain.
    fn stiffness_limit(&self) -> f64 {
        let b = &self.bodies.balls;
        let mut crit = f64::INFINITY;
        let (kt_all, kr_all) = (&self.scratch.sums.k_tran, &self.scratch.sums.k_rot);
        let cl = &self.bodies.clumps;
        for k in 0..cl.len() {
            if cl.fixed[k] == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            let (kt, kr) = self.clump_stiffness(k, kt_all, kr_all);
            let (ms, is) = cl.scales(k);
            if kt > 0.0 {
                crit = crit.min((cl.mass(k) * ms / kt).sqrt());
            }
            if kr > 0.0 {
                crit = crit.min((cl.moi(k) * is / kr).sqrt());
            }
        }
        for i in 0..b.len() {
            if b.fixed[i] == fix::VX | fix::VY | fix::SPIN || b.fixed[i] & fix::PEBBLE != 0 {
                continue;
            }
            let kt = self.scratch.sums.k_tran[i];
            if kt > 0.0 {
                crit = crit.min((b.mass(i) * b.mass_scale(i) / kt).sqrt());
            }
            let kr = self.scratch.sums.k_rot[i];
            if kr > 0.0 {
                crit = crit.min((b.moi(i) * b.moi_scale(i) / kr).sqrt());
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
        let cl = &self.bodies.clumps;
        for k in 0..cl.len() {
            // A clump moves as one body: its pebbles' points move at its
            // speed plus its spin times their reach.
            let (ms, is) = cl.scales(k);
            let (m, moi) = (cl.mass(k) * ms, cl.moi(k) * is);
            let (mut rmin, mut reach) = (f64::INFINITY, 0.0f64);
            for p in cl.pebbles(k) {
                let i = cl.pebble[p] as usize;
                rmin = rmin.min(b.radius[i]);
                reach = reach.max(self.clump_arm(cl.pos[k], b.pos[i]).length() + b.radius[i]);
            }
            let moving = cl.fixed[k] != fix::VX | fix::VY | fix::SPIN;
            let f = cl.force_contact[k] + cl.force_app[k] + self.setup.gravity * cl.mass(k);
            let mo = cl.moment_contact[k] + cl.moment_app[k];
            let a = if moving && m > 0.0 && moi > 0.0 {
                f.length() / m + mo.abs() / moi * reach
            } else {
                0.0
            };
            let v = cl.vel[k].length() + cl.spin[k].abs() * reach;
            let s = KINEMATIC_FRACTION * rmin;
            if (v > 0.0 || a > 0.0) && s.is_finite() {
                kin = kin.min(2.0 * s / (v + (v * v + 2.0 * a * s).sqrt()));
            }
        }
        for i in 0..n {
            if b.fixed[i] & fix::PEBBLE != 0 {
                continue;
            }
            let m = b.mass(i) * b.mass_scale(i);
            let s = KINEMATIC_FRACTION * b.radius[i];
            let v = b.vel[i].length();
            let f = b.force_contact[i] + b.force_app(i) + self.setup.gravity * b.mass(i);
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
            TimestepMode::Fix(d) | TimestepMode::Scale(d) => d * timestep_factor(),
            TimestepMode::Automatic if self.clock.dt > 0.0 => self.clock.dt,
            TimestepMode::Automatic => self.setup.timestep.maximum.unwrap_or(1.0),
        }
    }
}
