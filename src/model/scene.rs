//! A small builder of scenes in Rust: a world with a domain, balls, walls,
//! a contact model and timestep settings, made through the world's own
//! methods without the command language. For unit tests of the core (the
//! cycle, the search, the loop) and for programs that embed rpfc.
//!
//! ```
//! use rpfc::model::run::{run, Bare, RunSpec};
//! use rpfc::model::scene::Scene;
//!
//! // Two discs pressed together by 1 mm, linear contact, no damping.
//! let mut w = Scene::new((-1.0, -1.0), (1.0, 1.0))
//!     .ball(-0.1, 0.0, 0.1005)
//!     .ball(0.1, 0.0, 0.1005)
//!     .density(2650.0)
//!     .model("linear", &[("kn", 1e6), ("ks", 1e6)])
//!     .unwrap()
//!     .fixed_timestep(1e-6)
//!     .build();
//! run(&mut Bare(&mut w), &RunSpec::cycles(1)).unwrap();
//! let c = &w.contacts().list[0];
//! assert!((c.fn_ - 1e6 * 1e-3).abs() < 1e-6 * 1e3, "kn × overlap: {}", c.fn_);
//! ```
//!
//! A new kind of body or setting is a method here that calls the world's
//! method for it.

use super::ball::NewBall;
use super::cmat::CmatSlot;
use super::contact::ContactKind;
use super::domain::{Condition, Domain};
use super::quantity::{Value, BALL};
use super::wall::Wall;
use super::{TimestepMode, World};
use crate::contact_models::{find_prop, PropValue};
use crate::math::Vec2;

/// A scene under construction.
pub struct Scene {
    w: World,
}

impl Scene {
    /// An empty world whose domain is the box `lo`–`hi` (stop conditions).
    pub fn new(lo: (f64, f64), hi: (f64, f64)) -> Scene {
        let mut w = World::new();
        w.set_domain(Domain {
            lo: Vec2::new(lo.0, lo.1),
            hi: Vec2::new(hi.0, hi.1),
            cond: [Condition::Stop; 2],
        });
        Scene { w }
    }

    /// Makes the domain periodic in x.
    pub fn periodic_x(mut self) -> Scene {
        if let Some(mut d) = self.w.domain().copied() {
            d.cond[0] = Condition::Periodic;
            self.w.set_domain(d);
        }
        self
    }

    /// Adds a ball at (x, y) with radius `r` (the next free id).
    pub fn ball(mut self, x: f64, y: f64, r: f64) -> Scene {
        let id = self.w.balls().next_id();
        self.w.add_balls([NewBall {
            id,
            pos: Vec2::new(x, y),
            radius: r,
            group: None,
        }]);
        self
    }

    /// Sets the density of every ball made so far.
    pub fn density(mut self, rho: f64) -> Scene {
        let (q, _) = BALL.find("density").expect("the ball table has density");
        if let Some(set) = q.set {
            for i in 0..self.w.balls().len() {
                set(&mut self.w, i, Value::Scalar(rho));
            }
        }
        self
    }

    /// Adds a wall through `vertices` (the next free id).
    pub fn wall(mut self, vertices: &[(f64, f64)]) -> Scene {
        let id = self.w.next_wall_id();
        let v = vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        self.w.add_wall(Wall::new(id, format!("wall{id}"), v));
        self
    }

    /// Sets gravity.
    pub fn gravity(mut self, gx: f64, gy: f64) -> Scene {
        self.w.set_gravity(Vec2::new(gx, gy));
        self
    }

    /// Makes `model` with these property values the CMAT default of every
    /// contact type; an unknown model or property, or a refused value, is
    /// an error naming it.
    pub fn model(mut self, model: &str, props: &[(&str, f64)]) -> Result<Scene, String> {
        let reg = self.w.registry();
        let id = reg
            .find(model)
            .ok_or_else(|| format!("no contact model '{model}'"))?;
        let mut slot = CmatSlot::new(reg, id);
        let m = reg.get(id).get();
        for &(name, v) in props {
            let pi = find_prop(m.props(), name)
                .ok_or_else(|| format!("model {model} has no property {name}"))?;
            m.set_prop(&mut slot.row, pi, &PropValue::Real(v))?;
            if pi < 64 {
                slot.inherit &= !(1 << pi);
            }
        }
        self.w.set_cmat_default(&ContactKind::ALL, slot);
        Ok(self)
    }

    /// A fixed timestep.
    pub fn fixed_timestep(mut self, dt: f64) -> Scene {
        let mut ts = *self.w.timestep_settings();
        ts.mode = TimestepMode::Fix(dt);
        self.w.set_timestep_settings(ts);
        self
    }

    /// The world.
    pub fn build(self) -> World {
        self.w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search finds exactly the pairs within reach, through the periodic
    /// boundary too, and a ball–wall pair through one contact.
    #[test]
    fn the_search_finds_pairs_across_a_periodic_boundary() {
        let mut w = Scene::new((0.0, 0.0), (1.0, 1.0))
            .periodic_x()
            .ball(0.05, 0.5, 0.05) // touches ball 2 through x = 0
            .ball(0.96, 0.5, 0.05)
            .ball(0.5, 0.5, 0.05) // alone
            .ball(0.5, 0.04, 0.05) // on the floor
            .wall(&[(0.0, 0.0), (1.0, 0.0)])
            .model("linear", &[("kn", 1e6)])
            .unwrap()
            .build();
        w.run_search().unwrap();
        let pairs: Vec<(ContactKind, u64, u64)> = w
            .contacts()
            .list
            .iter()
            .map(|c| {
                let e2 = match c.kind {
                    ContactKind::BallBall => w.balls().id[c.e2 as usize],
                    ContactKind::BallFacet => w.walls()[c.e2 as usize].id,
                };
                (c.kind, w.balls().id[c.e1 as usize], e2)
            })
            .collect();
        assert_eq!(
            pairs,
            [
                (ContactKind::BallBall, 1, 2),
                (ContactKind::BallFacet, 4, 1)
            ]
        );
        let g = w.pair_geometry(ContactKind::BallBall, 0, 1, 0);
        assert!(
            (g.gap - (0.09 - 0.1)).abs() < 1e-12,
            "gap through the image: {}",
            g.gap
        );
    }
}
