//! Stage 10: the law of motion of the balls (centred differences with
//! local damping, fixed components skipped; freely moving balls in
//! vectorised passes; in parallel chunks unless
//! energies are tracked), wall motion, energy bookkeeping, the domain
//! conditions, the search's "moved far" test, and the clock. A new
//! boundary condition acting on one ball is a case in `condition_ball`;
//! one that deletes balls goes in `apply_domain_conditions`.

use crate::math::Vec2;
use crate::model::ball::{fix, optional_pair};
use crate::model::domain::Condition;
use crate::model::World;

/// The sign of `v` (0 for 0), as local damping uses it.
#[inline]
pub(crate) fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Balls per parallel work item of the law of motion.
const MOTION_CHUNK: usize = 2048;

/// Balls below this count move serially (same results).
const MOTION_PAR_THRESHOLD: usize = 8192;

/// Balls per block of [`MotionIn::run_free`]'s passes.
const FREE_BLOCK: usize = 512;

impl World {
    /// Stage 10 and 20: law of motion for balls, wall motion, domain
    /// conditions, time advance. The balls move in parallel chunks unless
    /// energies are tracked (their sums keep the serial order); each ball's
    /// arithmetic is the same either way.
    pub fn stage_motion(&mut self) {
        let dt = self.clock.dt;
        let g = self.setup.gravity;
        let track = self.tracks_energy();
        let n = self.bodies.balls.len();
        // Periodic, stop and reflect act on each ball alone, so they are
        // applied as it moves; destroy deletes balls: a pass of its own.
        let dom = self.setup.domain;
        let fused = dom.filter(|d| !d.cond.contains(&Condition::Destroy));
        let b = &mut self.bodies.balls;
        // The search's test of how far each ball moved, done as it moves.
        let search = &self.search;
        let half = 0.5 * search.margin;
        let refs = (search.refs.len() == n).then_some(&search.refs[..]);
        let refs_known = refs.is_some();
        let ro = MotionIn {
            refs,
            lim: half * half,
            domain: dom,
            density: &b.density,
            radius: &b.radius,
            // `Balls::scales` and `Balls::applied`, borrowing only their columns.
            scales: optional_pair(&b.mass_scale, &b.moi_scale),
            applied: optional_pair(&b.force_app, &b.moment_app),
            force_contact: &b.force_contact,
            moment_contact: &b.moment_contact,
            fixed: &b.fixed,
            damp: &b.damp,
            g,
            dt,
            track,
            dom: fused,
        };
        let (body_work, damp_work, far) =
            if !track && n >= MOTION_PAR_THRESHOLD && rayon::current_num_threads() > 1 {
                use rayon::prelude::*;
                let far = b
                    .vel
                    .par_chunks_mut(MOTION_CHUNK)
                    .zip(b.spin.par_chunks_mut(MOTION_CHUNK))
                    .zip(b.pos.par_chunks_mut(MOTION_CHUNK))
                    .zip(b.disp.par_chunks_mut(MOTION_CHUNK))
                    .zip(b.rotation.par_chunks_mut(MOTION_CHUNK))
                    .enumerate()
                    .map(|(k, ((((vel, spin), pos), disp), rot))| {
                        let mut out = MotionOut {
                            vel,
                            spin,
                            pos,
                            disp,
                            rotation: rot,
                        };
                        ro.run(k * MOTION_CHUNK, &mut out).2
                    })
                    .reduce(|| false, |a, b| a || b);
                (0.0, 0.0, far)
            } else {
                let mut out = MotionOut {
                    vel: &mut b.vel,
                    spin: &mut b.spin,
                    pos: &mut b.pos,
                    disp: &mut b.disp,
                    rotation: &mut b.rotation,
                };
                ro.run(0, &mut out)
            };
        // Clumps move after the balls and set their pebbles.
        let far = self.move_clumps(dt, g) | far;
        self.search.moved_far = refs_known.then_some(far);
        if track {
            self.clock.energy.body_work += body_work;
            self.clock.energy.local_damping += damp_work;
        }
        // The servos set their walls' velocities from the last forces.
        let t = self.run.profile.start();
        self.apply_servos();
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
        let nw = self.bodies.walls.len() as u64;
        self.run
            .profile
            .stop(crate::model::profile::Part::Walls, t, nw);
        if fused.is_none() {
            self.apply_domain_conditions();
        }
        self.clock.time += dt;
        self.clock.step += 1;
    }

    fn apply_domain_conditions(&mut self) {
        let Some(dom) = self.setup.domain else { return };
        let b = &mut self.bodies.balls;
        self.scratch.doomed.clear();
        for i in 0..b.len() {
            // Pebbles go with their clumps (below), never one by one.
            if b.fixed[i] & crate::model::ball::fix::PEBBLE != 0 {
                continue;
            }
            let (p, r) = (b.pos[i], b.radius[i]);
            for k in 0..2 {
                let (x, lo, hi) = if k == 0 {
                    (p.x, dom.lo.x, dom.hi.x)
                } else {
                    (p.y, dom.lo.y, dom.hi.y)
                };
                if dom.cond[k] == Condition::Destroy && (x - r < lo || x + r > hi) {
                    self.scratch.doomed.push(i);
                }
            }
            condition_ball(&dom, &mut b.pos[i], &mut b.vel[i], &mut b.spin[i]);
        }
        self.doom_clumps();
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
}

/// What the law of motion reads.
struct MotionIn<'a> {
    density: &'a [f64],
    radius: &'a [f64],
    /// Inertial mass and inertia factors (`None`: all 1).
    scales: Option<(&'a [f64], &'a [f64])>,
    /// Applied forces and moments (`None`: all zero).
    applied: Option<(&'a [Vec2], &'a [f64])>,
    force_contact: &'a [Vec2],
    moment_contact: &'a [f64],
    fixed: &'a [u8],
    damp: &'a [f64],
    g: Vec2,
    dt: f64,
    track: bool,
    /// Domain conditions applied per ball (none of them destroys).
    dom: Option<crate::model::domain::Domain>,
    /// Ball positions at the last search (when they are the balls'), to
    /// tell whether one moved farther than √`lim` (measured as the search
    /// does, in `domain`).
    refs: Option<&'a [Vec2]>,
    lim: f64,
    domain: Option<crate::model::domain::Domain>,
}

/// What the law of motion writes, for the balls from some first index.
struct MotionOut<'a> {
    vel: &'a mut [Vec2],
    spin: &'a mut [f64],
    pos: &'a mut [Vec2],
    disp: &'a mut [Vec2],
    rotation: &'a mut [f64],
}

impl MotionIn<'_> {
    /// Moves the balls of `out` (ball `first` is its element 0); returns
    /// the work of gravity and applied loads, the work of local damping, and
    /// whether a ball moved far from its reference position.
    #[inline]
    fn run(&self, first: usize, out: &mut MotionOut) -> (f64, f64, bool) {
        let span = first..first + out.vel.len();
        // Most scenes move every ball freely, undamped and untracked: a loop
        // without those branches and their live values (the same
        // arithmetic for each ball, so the same bits).
        // Folds without early exits, which the compiler vectorises.
        let plain = !self.track
            && self.fixed[span.clone()].iter().fold(0, |a, &f| a | f) == 0
            && !self.damp[span].iter().fold(false, |a, &d| a | (d != 0.0));
        if plain && self.scales.is_none() && self.applied.is_none() {
            let mut far = false;
            // Blocks that stay in L1 between the passes.
            for b in (0..out.vel.len()).step_by(FREE_BLOCK) {
                let e = (b + FREE_BLOCK).min(out.vel.len());
                let mut o = MotionOut {
                    vel: &mut out.vel[b..e],
                    spin: &mut out.spin[b..e],
                    pos: &mut out.pos[b..e],
                    disp: &mut out.disp[b..e],
                    rotation: &mut out.rotation[b..e],
                };
                far |= self.run_free(first + b, &mut o);
            }
            (0.0, 0.0, far)
        } else if plain {
            self.run_span::<true>(first, out)
        } else {
            self.run_span::<false>(first, out)
        }
    }

    /// [`MotionIn::run`] for balls that move freely (none fixed, damped,
    /// scaled or loaded, energies untracked), the common case, in passes
    /// without branches that the compiler vectorises: the arithmetic of
    /// [`MotionIn::run_span`] operation for operation (absent loads still
    /// added as zeros, factors of 1 left out as they leave the bits), then
    /// the domain test, the conditions for the rare balls outside, and the
    /// search's moved-far test. Returns whether a ball moved far.
    /// Built twice, as is and with AVX2, chosen at run time
    /// (`crate::platform::avx2_twin`; the same bits).
    #[inline(always)]
    fn run_free(&self, first: usize, out: &mut MotionOut) -> bool {
        run_free_twins(self, first, out)
    }

    /// [`MotionIn::run_free`]'s work.
    #[inline(always)]
    fn run_free_body(&self, first: usize, out: &mut MotionOut) -> bool {
        let (dt, g) = (self.dt, self.g);
        let n = out.vel.len();
        let span = first..first + n;
        let (radius, density) = (&self.radius[span.clone()], &self.density[span.clone()]);
        let (fc, mc) = (
            &self.force_contact[span.clone()],
            &self.moment_contact[span],
        );
        let vel = &mut out.vel[..n];
        let spin = &mut out.spin[..n];
        let pos = &mut out.pos[..n];
        let disp = &mut out.disp[..n];
        let rotation = &mut out.rotation[..n];
        for j in 0..n {
            let r = radius[j];
            let m = density[j] * std::f64::consts::PI * r * r;
            let ii = 0.5 * m * r * r;
            let f = fc[j] + (g * m + Vec2::ZERO);
            let mom = mc[j] + 0.0;
            vel[j].x += f.x / m * dt;
            vel[j].y += f.y / m * dt;
            spin[j] += mom / ii * dt;
            let dx = vel[j] * dt;
            pos[j] += dx;
            disp[j] += dx;
            rotation[j] += spin[j] * dt;
        }
        if let Some(dom) = &self.dom {
            let (lo, hi) = (dom.lo, dom.hi);
            let mut outside = false;
            for p in pos.iter() {
                outside |= !((p.x >= lo.x) & (p.x < hi.x) & (p.y >= lo.y) & (p.y < hi.y));
            }
            if outside {
                for j in 0..n {
                    let p = pos[j];
                    if !(p.x >= lo.x && p.x < hi.x && p.y >= lo.y && p.y < hi.y) {
                        condition_ball(dom, &mut pos[j], &mut vel[j], &mut spin[j]);
                    }
                }
            }
        }
        let mut far = false;
        if let Some(refs) = self.refs.map(|r| &r[first..first + n]) {
            let ([lx, ly], [hx, hy]) = self
                .domain
                .map_or(([0.0; 2], [f64::NAN; 2]), |d| d.periods());
            // First without the nearest image, which only a ball that
            // crossed a periodic boundary since the search needs (then
            // the block again with it).
            let mut crossed = false;
            for (p, r) in pos.iter().zip(refs.iter()) {
                let d = *p - *r;
                crossed |= (d.x.abs() >= hx) | (d.y.abs() >= hy);
                far |= d.length_sq() > self.lim;
            }
            if !crossed {
                return far;
            }
            far = false;
            for (p, r) in pos.iter().zip(refs) {
                let mut d = *p - *r;
                if d.x.abs() >= hx {
                    d.x -= lx * (d.x / lx).round();
                }
                if d.y.abs() >= hy {
                    d.y -= ly * (d.y / ly).round();
                }
                far |= d.length_sq() > self.lim;
            }
        }
        far
    }

    /// [`MotionIn::run`]; `PLAIN`: no ball of the span is fixed or damped
    /// and energies are not tracked.
    #[inline(always)]
    fn run_span<const PLAIN: bool>(&self, first: usize, out: &mut MotionOut) -> (f64, f64, bool) {
        let (dt, g) = (self.dt, self.g);
        let (mut body_work, mut damp_work) = (0.0, 0.0);
        let n = out.vel.len();
        // The same length for every column: no bounds checks in the loop.
        let span = first..first + n;
        let (radius, density) = (&self.radius[span.clone()], &self.density[span.clone()]);
        let scales = self
            .scales
            .map(|(m, i)| (&m[span.clone()], &i[span.clone()]));
        let applied = self
            .applied
            .map(|(f, m)| (&f[span.clone()], &m[span.clone()]));
        let (force_contact, moment_contact) = (
            &self.force_contact[span.clone()],
            &self.moment_contact[span.clone()],
        );
        let (fixed, damp) = (&self.fixed[span.clone()], &self.damp[span]);
        let vel = &mut out.vel[..n];
        let spin = &mut out.spin[..n];
        let pos = &mut out.pos[..n];
        let disp = &mut out.disp[..n];
        let rotation = &mut out.rotation[..n];
        let refs = self.refs.map(|r| &r[first..first + n]);
        let ([lx, ly], [hx, hy]) = self
            .domain
            .map_or(([0.0; 2], [f64::NAN; 2]), |d| d.periods());
        let mut far = false;
        for j in 0..n {
            let r = radius[j];
            let m = density[j] * std::f64::consts::PI * r * r;
            // A factor of 1 leaves the product's bits as they are.
            let (ms, is) = scales.map_or((1.0, 1.0), |(a, b)| (a[j], b[j]));
            let mi = m * ms;
            let ii = 0.5 * m * r * r * is;
            // Absent loads are added as zeros, as stored ones were (the
            // same bits, signed zeros included).
            let (fa, ma) = applied.map_or((Vec2::ZERO, 0.0), |(f, m)| (f[j], m[j]));
            let fbody = g * m + fa;
            let f = force_contact[j] + fbody;
            let mom = moment_contact[j] + ma;
            let (fx, alpha) = if PLAIN { (0, 0.0) } else { (fixed[j], damp[j]) };
            // Without local damping its terms are signed zeros that leave
            // every sum as it is: skipped (the same bits).
            let (fd, md) = if alpha == 0.0 {
                (Vec2::ZERO, 0.0)
            } else {
                let v = vel[j];
                (
                    Vec2::new(-alpha * f.x.abs() * sgn(v.x), -alpha * f.y.abs() * sgn(v.y)),
                    -alpha * mom.abs() * sgn(spin[j]),
                )
            };
            if fx == 0 && alpha == 0.0 {
                vel[j].x += f.x / mi * dt;
                vel[j].y += f.y / mi * dt;
                spin[j] += mom / ii * dt;
            } else {
                if fx & fix::VX == 0 {
                    vel[j].x += (f.x + fd.x) / mi * dt;
                }
                if fx & fix::VY == 0 {
                    vel[j].y += (f.y + fd.y) / mi * dt;
                }
                if fx & fix::SPIN == 0 {
                    spin[j] += (mom + md) / ii * dt;
                }
            }
            let dx = vel[j] * dt;
            let dth = spin[j] * dt;
            pos[j] += dx;
            disp[j] += dx;
            rotation[j] += dth;
            if !PLAIN && self.track {
                body_work += fbody.dot(dx) + ma * dth;
                damp_work -= fd.dot(dx) + md * dth;
            }
            if let Some(dom) = &self.dom {
                // Inside the domain (periodic bounds half open) no condition
                // acts: one test instead of the call for nearly every ball.
                let p = pos[j];
                let inside = p.x >= dom.lo.x && p.x < dom.hi.x && p.y >= dom.lo.y && p.y < dom.hi.y;
                if !inside {
                    condition_ball(dom, &mut pos[j], &mut vel[j], &mut spin[j]);
                }
            }
            if let Some(refs) = refs {
                // `Domain::delta` with its tests hoisted: NaN halves where
                // a direction is not periodic (no |d| reaches them).
                let mut d = pos[j] - refs[j];
                if d.x.abs() >= hx {
                    d.x -= lx * (d.x / lx).round();
                }
                if d.y.abs() >= hy {
                    d.y -= ly * (d.y / ly).round();
                }
                far |= d.length_sq() > self.lim;
            }
        }
        (body_work, damp_work, far)
    }
}

crate::platform::avx2_twin!(
    /// [`MotionIn::run_free`], in its twin builds.
    fn run_free_twins => run_free_of(m: &MotionIn, first: usize, out: &mut MotionOut) -> bool
);

/// [`run_free_twins`]' body.
#[inline(always)]
fn run_free_of(m: &MotionIn, first: usize, out: &mut MotionOut) -> bool {
    m.run_free_body(first, out)
}

/// Periodic, stop and reflect conditions for one ball.
#[inline]
fn condition_ball(
    dom: &crate::model::domain::Domain,
    pos: &mut Vec2,
    vel: &mut Vec2,
    spin: &mut f64,
) {
    let p = *pos;
    for k in 0..2 {
        let (x, lo, hi) = if k == 0 {
            (p.x, dom.lo.x, dom.hi.x)
        } else {
            (p.y, dom.lo.y, dom.hi.y)
        };
        match dom.cond[k] {
            Condition::Periodic | Condition::Destroy => {}
            Condition::Stop => {
                if x < lo || x > hi {
                    *vel = Vec2::ZERO;
                    *spin = 0.0;
                }
            }
            Condition::Reflect => {
                let (v, c) = if k == 0 {
                    (&mut vel.x, &mut pos.x)
                } else {
                    (&mut vel.y, &mut pos.y)
                };
                if x < lo {
                    *v = v.abs();
                    *c = 2.0 * lo - x;
                } else if x > hi {
                    *v = -v.abs();
                    *c = 2.0 * hi - x;
                }
            }
        }
    }
    if dom.any_periodic() {
        dom.wrap(pos);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::domain::Domain;

    /// Per-ball columns of the test scene.
    #[derive(Default)]
    struct Cols {
        density: Vec<f64>,
        radius: Vec<f64>,
        fc: Vec<Vec2>,
        mc: Vec<f64>,
        pos: Vec<Vec2>,
        refs: Vec<Vec2>,
    }

    /// Balls straddling every case the free path treats apart: inside,
    /// leaving the domain (periodic in x, reflect in y), and moved across
    /// the period since the reference positions were taken.
    fn scene(n: usize) -> Cols {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut c = Cols::default();
        for i in 0..n {
            c.density.push(1000.0 + 2000.0 * u());
            c.radius.push(0.01 + 0.02 * u());
            c.fc.push(Vec2::new(50.0 * (u() - 0.5), 50.0 * (u() - 0.5)));
            c.mc.push(u() - 0.5);
            // Some balls at the edges, so that a step takes them out.
            let x = if i % 7 == 0 { 0.9999 } else { u() };
            let y = if i % 11 == 0 { 1e-5 } else { u() };
            c.pos.push(Vec2::new(x, y));
            // References across the period for a few balls.
            let rx = if i % 13 == 0 {
                x + 0.98
            } else {
                x + 1e-3 * (u() - 0.5)
            };
            c.refs.push(Vec2::new(rx, y));
        }
        c
    }

    #[test]
    fn free_balls_move_as_the_general_loop_moves_them_bit_for_bit() {
        let n = 1500;
        let Cols {
            density,
            radius,
            fc,
            mc,
            pos: pos0,
            refs,
        } = scene(n);
        let dom = Domain {
            lo: Vec2::new(0.0, 0.0),
            hi: Vec2::new(1.0, 1.0),
            cond: [Condition::Periodic, Condition::Reflect],
        };
        let (fixed, damp) = (vec![0u8; n], vec![0.0; n]);
        let run = |free: bool, lim: f64| {
            let ro = MotionIn {
                refs: Some(&refs),
                lim,
                domain: Some(dom),
                density: &density,
                radius: &radius,
                scales: None,
                applied: None,
                force_contact: &fc,
                moment_contact: &mc,
                fixed: &fixed,
                damp: &damp,
                g: Vec2::new(0.0, -9.81),
                dt: 1e-3,
                track: false,
                dom: Some(dom),
            };
            let (mut vel, mut spin, mut pos) =
                (vec![Vec2::new(0.3, -0.2); n], vec![1.0; n], pos0.clone());
            let (mut disp, mut rot) = (vec![Vec2::ZERO; n], vec![0.0; n]);
            let mut out = MotionOut {
                vel: &mut vel,
                spin: &mut spin,
                pos: &mut pos,
                disp: &mut disp,
                rotation: &mut rot,
            };
            let far = if free {
                ro.run(0, &mut out).2
            } else {
                ro.run_span::<true>(0, &mut out).2
            };
            let bits = |v: &[Vec2]| {
                v.iter()
                    .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
                    .collect::<Vec<_>>()
            };
            let sbits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            (
                far,
                bits(&vel),
                sbits(&spin),
                bits(&pos),
                bits(&disp),
                sbits(&rot),
            )
        };
        // A limit no ball reaches (only a wrong nearest image would) and
        // one a few reach.
        for lim in [0.25, 1e-8] {
            let (a, b) = (run(true, lim), run(false, lim));
            assert_eq!(a, b, "limit {lim}");
        }
        assert!(!run(true, 0.25).0 && run(true, 1e-8).0);
    }
}
