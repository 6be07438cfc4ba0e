//! `model advise`: concrete suggestions for modelling only what a scene
//! needs, each with its numbers, computed from this model and the cycles
//! it ran: never canned figures, and the model is never changed.
//!
//! What it reads: the stiffness of every contact and the inertial mass of
//! every body (the timestep they allow, body by body), the contacts'
//! collision times against the step (with the restitution a two-disc
//! collision gets at that step, from a replay of the centred-difference
//! scheme itself), each contact model's own check of its parameters at
//! the step (`ContactModel::warning`: a viscous chain that rings), the
//! energy partition while energies are tracked (local damping against the
//! work of moving walls), the cost profile while it has cycles (callbacks
//! that take a large share of the cycle) and the force budget while it has
//! cycles (force parts that carry next to none of their model's force).
//!
//! To add a suggestion: a function `fn x(&self) -> Option<Advice>` on
//! [`World`] below, called from [`World::advice`]; its text names what to
//! change and what it would save, with the numbers it computed.

use super::ball::fix;
use super::contact::ContactKind;
use super::{TimestepMode, World};

/// One suggestion.
#[derive(Clone, Debug, PartialEq)]
pub struct Advice {
    /// A short key (`timestep`, `collisions`, `contact-model`,
    /// `local-damping`, `callback`).
    pub topic: &'static str,
    /// What to change and what it saves, with the numbers.
    pub text: String,
    /// The factor it would save in run time, where it is one (≥ 1).
    pub speedup: Option<f64>,
}

/// A body's stiffness limit: √(m/Σk), the smaller of translation and
/// rotation, with what it is.
#[derive(Clone, Copy, Debug)]
struct Limit {
    crit: f64,
    radius: f64,
    mass: f64,
    clump: bool,
}

/// Collisions shorter than this many steps get the restitution check.
pub const FEW_STEPS: f64 = 10.0;

/// A force part below this share of its model's contact force is worth a
/// suggestion (the thesis's capillary force was 1.5e-6 of the normal
/// force).
const NEGLIGIBLE_PART: f64 = 1e-3;

/// Local damping's share of the moving walls' work worth a suggestion.
const DAMPING_SHARE: f64 = 0.1;

/// A callback's share of the cycle worth a suggestion.
const CALLBACK_SHARE: f64 = 0.1;

/// The restitution of a head-on two-disc collision under PFC's centred
/// differences at step `dt`, for a linear spring `k` and dashpot `c` on
/// the effective mass `m`, the contact starting at the fraction `phase` of
/// a step (the replay of the scheme: v at half steps, x at whole ones, a
/// force only while the discs overlap).
pub fn replayed_restitution(m: f64, k: f64, c: f64, dt: f64, phase: f64) -> f64 {
    let v0 = 1.0;
    // The gap at the first step on which the discs overlap.
    let mut x = -phase * v0 * dt;
    let mut v = -v0;
    for _ in 0..1_000_000 {
        let f = if x < 0.0 { -k * x - c * v } else { 0.0 };
        v += f / m * dt;
        x += v * dt;
        if x >= 0.0 && v > 0.0 {
            return v / v0;
        }
    }
    f64::NAN
}

/// The closed-form restitution of a linear spring–dashpot contact.
pub fn exact_restitution(m: f64, k: f64, c: f64) -> f64 {
    let z = c / (2.0 * (m * k).sqrt());
    if z >= 1.0 {
        0.0
    } else {
        (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp()
    }
}

/// (lowest, highest) replayed restitution over 16 contact phases.
pub fn restitution_spread(m: f64, k: f64, c: f64, dt: f64) -> (f64, f64) {
    (0..16)
        .map(|j| replayed_restitution(m, k, c, dt, (j as f64 + 0.5) / 16.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
            (lo.min(e), hi.max(e))
        })
}

impl World {
    /// The suggestions for this model, most saving first.
    pub fn advice(&mut self) -> Vec<Advice> {
        self.sum_stiffness();
        let mut out: Vec<Advice> = [
            self.advise_timestep(),
            self.advise_collisions(),
            self.advise_local_damping(),
        ]
        .into_iter()
        .flatten()
        .collect();
        out.extend(self.advise_models());
        out.extend(self.advise_callbacks());
        out.extend(self.advise_parts());
        out.sort_by(|a, b| {
            b.speedup
                .unwrap_or(1.0)
                .partial_cmp(&a.speedup.unwrap_or(1.0))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        out
    }

    /// Every free body's stiffness limit.
    fn limits(&self) -> Vec<Limit> {
        let b = &self.bodies.balls;
        let cl = &self.bodies.clumps;
        let (kt_all, kr_all) = (&self.scratch.sums.k_tran, &self.scratch.sums.k_rot);
        let mut out = Vec::new();
        let crit = |m: f64, kt: f64, moi: f64, kr: f64| {
            let t = if kt > 0.0 {
                (m / kt).sqrt()
            } else {
                f64::INFINITY
            };
            let r = if kr > 0.0 {
                (moi / kr).sqrt()
            } else {
                f64::INFINITY
            };
            t.min(r)
        };
        for k in 0..cl.len() {
            if cl.fixed[k] == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            let (kt, kr) = self.clump_stiffness(k, kt_all, kr_all);
            let (ms, is) = cl.scales(k);
            let c = crit(cl.mass(k) * ms, kt, cl.moi(k) * is, kr);
            if c.is_finite() {
                let r = (cl.props[k].area / std::f64::consts::PI).sqrt();
                out.push(Limit {
                    crit: c,
                    radius: r,
                    mass: cl.mass(k),
                    clump: true,
                });
            }
        }
        for i in 0..b.len() {
            if b.fixed[i] == fix::VX | fix::VY | fix::SPIN || b.fixed[i] & fix::PEBBLE != 0 {
                continue;
            }
            let (kt, kr) = (
                kt_all.get(i).copied().unwrap_or(0.0),
                kr_all.get(i).copied().unwrap_or(0.0),
            );
            let c = crit(
                b.mass(i) * b.mass_scale(i),
                kt,
                b.moi(i) * b.moi_scale(i),
                kr,
            );
            if c.is_finite() {
                out.push(Limit {
                    crit: c,
                    radius: b.radius[i],
                    mass: b.mass(i),
                    clump: false,
                });
            }
        }
        out.sort_by(|a, b| a.crit.total_cmp(&b.crit));
        out
    }

    /// A few bodies holding the automatic step down, or a fixed step far
    /// from the critical one.
    fn advise_timestep(&self) -> Option<Advice> {
        let lim = self.limits();
        let first = lim.first()?;
        let safety = self.setup.timestep.safety;
        match self.setup.timestep.mode {
            TimestepMode::Automatic => {
                // The fastest n bodies (at most 1 % of them): how much
                // larger the step would be without them.
                let most = (lim.len() / 100).max(1).min(lim.len() - 1);
                let (n, gain) = (1..=most)
                    .map(|n| (n, lim[n].crit / first.crit))
                    .fold((0, 1.0), |best, x| if x.1 > best.1 { x } else { best });
                if n == 0 || gain < 1.5 {
                    return None;
                }
                let total_mass: f64 = lim.iter().map(|l| l.mass).sum();
                let m: f64 = lim[..n].iter().map(|l| l.mass).sum();
                let r_max = lim[..n].iter().map(|l| l.radius).fold(0.0, f64::max);
                let what = if lim[..n].iter().all(|l| l.clump) {
                    "clumps"
                } else if lim[..n].iter().any(|l| l.clump) {
                    "bodies"
                } else {
                    "balls"
                };
                Some(Advice {
                    topic: "timestep",
                    text: format!(
                        "the timestep is limited by {n} {what} of radius ≤ {r_max:.4e} ({:.2e} % of the mass): their critical step {:.4e} s against {:.4e} s for the next; timestep scaling (model mechanical timestep scale) or removing them would let the step grow {gain:.2}×, the run {gain:.2}× faster",
                        100.0 * m / total_mass,
                        first.crit * safety,
                        lim[n].crit * safety
                    ),
                    speedup: Some(gain),
                })
            }
            TimestepMode::Fix(_) => {
                let dt = self.dt();
                let crit = first.crit * safety;
                if dt > first.crit * 2.0 {
                    Some(Advice {
                        topic: "timestep",
                        text: format!(
                            "the fixed timestep {dt:.4e} s is {:.2}× the stable limit 2√(m/k) = {:.4e} s of the stiffest body: the run is unstable; fix it at most {crit:.4e} s (safety {safety}) or use model mechanical timestep automatic",
                            dt / (2.0 * first.crit),
                            2.0 * first.crit
                        ),
                        speedup: None,
                    })
                } else if dt < 0.25 * crit {
                    Some(Advice {
                        topic: "timestep",
                        text: format!(
                            "the fixed timestep {dt:.4e} s is {:.2}× below the automatic one ({crit:.4e} s, safety {safety}): a step {:.2}× larger is still stable and the run that much faster (check what it gives away with rpfc sweep --refine)",
                            crit / dt,
                            crit / dt
                        ),
                        speedup: Some(crit / dt),
                    })
                } else {
                    None
                }
            }
            TimestepMode::Scale(_) => None,
        }
    }

    /// Collisions resolved in few steps: the restitution they get.
    fn advise_collisions(&self) -> Option<Advice> {
        let dt = self.dt();
        if dt.is_nan() || dt <= 0.0 {
            return None;
        }
        let b = &self.bodies.balls;
        let im = &self.scratch.inertial_mass;
        let mass = |i: usize| match im.get(i) {
            Some(&m) if im.len() == b.len() => m,
            _ => b.mass(i) * b.mass_scale(i),
        };
        // The contact with the fewest steps per collision.
        let mut worst: Option<(f64, f64, f64, f64, &'static str)> = None;
        for (i, c) in self.contacts.list.iter().enumerate() {
            if !c.active {
                continue;
            }
            let e1 = c.e1 as usize;
            let m = match c.kind {
                ContactKind::BallBall => {
                    let (m1, m2) = (mass(e1), mass(c.e2 as usize));
                    m1 * m2 / (m1 + m2)
                }
                ContactKind::BallFacet => mass(e1),
            };
            let model = self.models.registry.get(c.model as usize).get();
            let row = self.contacts.row(i);
            // The spring itself where the model has one named kn (the
            // stiffness it reports for the timestep includes its dashpot's
            // effect on stability), else that stiffness.
            let k = model
                .props()
                .iter()
                .find(|p| p.name == "kn")
                .and_then(|p| row.get(p.offset).copied())
                .filter(|k| *k > 0.0)
                .unwrap_or_else(|| model.stiffness(row, dt).kn);
            if !(k > 0.0 && m > 0.0) {
                continue;
            }
            let steps = std::f64::consts::PI * (m / k).sqrt() / dt;
            if worst.is_none_or(|w| steps < w.0) {
                let (cn, _) = model.damping(row, m);
                worst = Some((steps, m, k, cn, model.name()));
            }
        }
        let (steps, m, k, cn, name) = worst?;
        if steps >= FEW_STEPS {
            return None;
        }
        let e = exact_restitution(m, k, cn);
        let (lo, hi) = restitution_spread(m, k, cn, dt);
        // The smallest refinement that brings the spread within 1 % of e.
        let mut fix = None;
        for f in [2.0, 4.0, 8.0, 16.0, 32.0] {
            let (a, b) = restitution_spread(m, k, cn, dt / f);
            if (b - a) <= 0.01 * e.max(1e-3) && (a - e).abs() <= 0.01 * e.max(1e-3) {
                fix = Some(f);
                break;
            }
        }
        let tail = match fix {
            Some(f) => format!("a timestep {f}× smaller brings it within 1 % at {f}× the cost"),
            None => "even a timestep 32× smaller leaves it more than 1 % off".to_string(),
        };
        Some(Advice {
            topic: "collisions",
            text: format!(
                "collisions in {name} contacts last {steps:.2} timesteps (π√(m*/k) = {:.4e} s against Δt = {dt:.4e} s): replayed by the scheme, a two-disc collision's restitution comes out between {lo:.3} and {hi:.3} for the exact {e:.3}, depending on where in a step it starts; {tail}",
                steps * dt
            ),
            speedup: None,
        })
    }

    /// What each contact model in use says of its parameters at this
    /// step (a viscous chain that rings, a plugin's own check): the first
    /// contact of each model that has something to say.
    fn advise_models(&self) -> Vec<Advice> {
        let dt = self.dt();
        if dt.is_nan() || dt <= 0.0 {
            return Vec::new();
        }
        let mut said: Vec<u16> = Vec::new();
        let mut out = Vec::new();
        for (i, c) in self.contacts.list.iter().enumerate() {
            if said.contains(&c.model) {
                continue;
            }
            let model = self.models.registry.get(c.model as usize).get();
            if let Some(w) = model.warning(self.contacts.row(i), dt) {
                said.push(c.model);
                out.push(Advice {
                    topic: "contact-model",
                    text: w,
                    speedup: None,
                });
            }
        }
        out
    }

    /// Local damping taking the work of moving walls.
    fn advise_local_damping(&self) -> Option<Advice> {
        if !self.tracks_energy() {
            return None;
        }
        let e = &self.clock.energy;
        let wb = e.boundary_work.abs();
        if !(wb > 0.0 && e.local_damping > DAMPING_SHARE * wb) {
            return None;
        }
        Some(Advice {
            topic: "local-damping",
            text: format!(
                "local damping dissipates {:.0} % of the work the walls did ({:.4e} of {:.4e} J): the stresses the walls see are not the sample's; set ball attribute damp 0 (and clump attribute damp 0) for shear or cyclic loading and damp with contact dashpots (dp_nratio, dp_sratio) instead",
                100.0 * e.local_damping / wb,
                e.local_damping,
                wb
            ),
            speedup: None,
        })
    }

    /// Callbacks that take a large share of the profiled cycle.
    fn advise_callbacks(&self) -> Vec<Advice> {
        let rows = self.profile_rows();
        if rows.first().is_none_or(|r| r.calls == 0) {
            return Vec::new();
        }
        rows.iter()
            .filter(|r| r.name.starts_with("callback @") && r.share > CALLBACK_SHARE)
            .map(|r| {
                let f = r.name.trim_start_matches("callback ");
                Advice {
                    topic: "callback",
                    text: format!(
                        "the callback {f} takes {:.0} % of the cycle ({:.3} µs a call): if it drives a wall to a force, wall servo does it in the core; else call it less often (fish callback add {f} <point> interval k) — without it the cycle would be {:.2}× faster",
                        100.0 * r.share,
                        1e6 * r.secs / r.calls.max(1) as f64,
                        1.0 / (1.0 - r.share)
                    ),
                    speedup: Some(1.0 / (1.0 - r.share)),
                }
            })
            .collect()
    }
}

impl World {
    /// Force parts that carry almost none of their model's force in the
    /// budget's window, with the model that lacks them where one is
    /// registered, and the law's cost where the profile measured it.
    fn advise_parts(&self) -> Vec<Advice> {
        if self.budget().cycles() == 0 {
            return Vec::new();
        }
        let r = self.budget_report();
        let rows = self.profile_rows();
        let reg = &self.models.registry;
        let mut out = Vec::new();
        for m in &r.models {
            if m.parts.len() < 2 || m.force_sum <= 0.0 {
                continue;
            }
            let mean = m.force_sum / m.contact_steps.max(1) as f64;
            for (name, p) in &m.parts {
                let share = p.force_sum / m.force_sum;
                // A moment part (rolling) carries no force by design.
                if !(p.force_sum > 0.0 && share < NEGLIGIBLE_PART) || p.moment_sum > 0.0 {
                    continue;
                }
                let others: Vec<&str> = m
                    .parts
                    .iter()
                    .map(|q| q.0.as_str())
                    .filter(|q| q != name)
                    .collect();
                let alt = reg.names().into_iter().find(|n| {
                    *n != m.name
                        && reg
                            .find(n)
                            .is_some_and(|id| reg.get(id).get().force_parts() == others.as_slice())
                });
                let instead = match alt {
                    Some(a) => format!("model {a}, which has the other parts only, gives the same forces to that fraction"),
                    None => format!("a model without the {name} part gives the same forces to that fraction"),
                };
                let cost = rows
                    .iter()
                    .find(|row| row.name == format!("{} (thread-seconds)", m.name))
                    .map(|row| {
                        format!(
                            "; {}'s law takes {:.1} % of the cycle ({:.3} µs per contact)",
                            m.name,
                            100.0 * row.share,
                            1e6 * row.secs / row.items.max(1) as f64
                        )
                    })
                    .unwrap_or_default();
                out.push(Advice {
                    topic: "force-part",
                    text: format!(
                        "the {name} part carries {share:.2e} of model {}'s contact force over {} cycles (mean {:.3e} N, largest {:.3e} N, against a mean contact force of {mean:.3e} N): {instead}{cost}",
                        m.name,
                        r.cycles,
                        p.force_sum / m.contact_steps.max(1) as f64,
                        p.force_max
                    ),
                    speedup: None,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Many steps per collision: the replay gives the closed form; few:
    /// it scatters with the phase.
    #[test]
    fn replayed_restitution_converges_to_the_closed_form() {
        let (m, k) = (1.0f64, 1e6f64);
        let c = 2.0 * 0.1 * (m * k).sqrt();
        let e = exact_restitution(m, k, c);
        let tc = std::f64::consts::PI * (m / k).sqrt();
        let (lo, hi) = restitution_spread(m, k, c, tc / 200.0);
        assert!(
            (lo - e).abs() < 5e-3 && (hi - e).abs() < 5e-3,
            "{lo} {hi} {e}"
        );
        let (lo, hi) = restitution_spread(m, k, c, tc / 3.0);
        assert!(hi - lo > 0.05, "{lo} {hi}");
    }
}
