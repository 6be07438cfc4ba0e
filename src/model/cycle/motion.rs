//! Stage 10: the law of motion of the balls (centred differences with
//! local damping, fixed components skipped), wall motion, energy
//! bookkeeping, the domain conditions, and the clock. A new boundary
//! condition is a case in `apply_domain_conditions`.

use crate::math::Vec2;
use crate::model::ball::fix;
use crate::model::domain::Condition;
use crate::model::World;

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
}
