//! The model domain: its extent and what happens at its boundary.
//!
//! PFC requires the domain before any body is created (reference §1). Each
//! direction has a condition: `stop` (velocity and spin zeroed when a centre
//! leaves), `destroy` (a ball whose bounding box leaves is deleted),
//! `reflect` (velocity component reversed) or `periodic` (wrap-around; pairs
//! interact through the nearest image).
//!
//! A new condition is a [`Condition`] variant plus its case in
//! `World::apply_domain_conditions` (src/model/cycle/motion.rs); anything that
//! compares positions should go through [`Domain::delta`].

use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// Boundary condition in one direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Condition {
    /// Zero velocity and spin when the centre leaves.
    Stop,
    /// Delete bodies whose bounding box leaves.
    Destroy,
    /// Reverse the velocity component.
    Reflect,
    /// Wrap around.
    Periodic,
}

impl Condition {
    /// Keyword spelling.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Stop => "stop",
            Condition::Destroy => "destroy",
            Condition::Reflect => "reflect",
            Condition::Periodic => "periodic",
        }
    }
}

/// Domain extent and conditions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Lower corner.
    pub lo: Vec2,
    /// Upper corner.
    pub hi: Vec2,
    /// Condition in x and in y.
    pub cond: [Condition; 2],
}

impl Domain {
    /// Size of the domain.
    pub fn size(&self) -> Vec2 {
        self.hi - self.lo
    }
    /// Whether direction `k` (0 = x, 1 = y) is periodic.
    #[inline]
    pub fn periodic(&self, k: usize) -> bool {
        self.cond[k] == Condition::Periodic
    }
    /// True when any direction is periodic.
    pub fn any_periodic(&self) -> bool {
        self.periodic(0) || self.periodic(1)
    }
    /// The periods along x and y (0 where a direction is not periodic) and
    /// the half periods [`Domain::delta`] compares |d| with (NaN where it
    /// is not periodic, so that no |d| reaches them): for loops that take
    /// the nearest image of many pairs with the tests hoisted.
    #[inline]
    pub fn periods(&self) -> ([f64; 2], [f64; 2]) {
        let (mut l, mut h) = ([0.0; 2], [f64::NAN; 2]);
        for k in 0..2 {
            if self.cond[k] == Condition::Periodic {
                l[k] = if k == 0 {
                    self.hi.x - self.lo.x
                } else {
                    self.hi.y - self.lo.y
                };
                h[k] = 0.5 * l[k];
            }
        }
        (l, h)
    }
    /// Shortest vector from `a` to `b` (nearest periodic image).
    #[inline]
    pub fn delta(&self, a: Vec2, b: Vec2) -> Vec2 {
        let mut d = b - a;
        // Bodies are wrapped into the domain, so |d| < l and rounding (a
        // library call) is rarely needed; the result is the same.
        if self.cond[0] == Condition::Periodic {
            let l = self.hi.x - self.lo.x;
            if d.x.abs() >= 0.5 * l {
                d.x -= l * (d.x / l).round();
            }
        }
        if self.cond[1] == Condition::Periodic {
            let l = self.hi.y - self.lo.y;
            if d.y.abs() >= 0.5 * l {
                d.y -= l * (d.y / l).round();
            }
        }
        d
    }
    /// Wraps a position into the domain in periodic directions.
    #[inline]
    pub fn wrap(&self, p: &mut Vec2) {
        if self.cond[0] == Condition::Periodic {
            let l = self.hi.x - self.lo.x;
            if p.x < self.lo.x || p.x >= self.hi.x {
                p.x -= l * ((p.x - self.lo.x) / l).floor();
                if p.x >= self.hi.x {
                    p.x = self.lo.x;
                }
            }
        }
        if self.cond[1] == Condition::Periodic {
            let l = self.hi.y - self.lo.y;
            if p.y < self.lo.y || p.y >= self.hi.y {
                p.y -= l * ((p.y - self.lo.y) / l).floor();
                if p.y >= self.hi.y {
                    p.y = self.lo.y;
                }
            }
        }
    }
    /// Whether point `p` lies inside (bounds included).
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.lo.x && p.x <= self.hi.x && p.y >= self.lo.y && p.y <= self.hi.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn periodic_delta_and_wrap() {
        let d = Domain {
            lo: Vec2::new(0.0, 0.0),
            hi: Vec2::new(10.0, 10.0),
            cond: [Condition::Periodic, Condition::Stop],
        };
        let v = d.delta(Vec2::new(9.5, 1.0), Vec2::new(0.5, 1.0));
        assert!((v.x - 1.0).abs() < 1e-12 && v.y == 0.0);
        let mut p = Vec2::new(10.25, 3.0);
        d.wrap(&mut p);
        assert!((p.x - 0.25).abs() < 1e-12);
        let mut p = Vec2::new(-0.25, 3.0);
        d.wrap(&mut p);
        assert!((p.x - 9.75).abs() < 1e-12);
    }

    #[test]
    fn hoisted_periods_give_delta_exactly() {
        let d = Domain {
            lo: Vec2::new(-1.0, 2.0),
            hi: Vec2::new(9.0, 5.0),
            cond: [Condition::Periodic, Condition::Stop],
        };
        let ([lx, ly], [hx, hy]) = d.periods();
        assert_eq!((lx, ly, hx), (10.0, 0.0, 5.0));
        assert!(hy.is_nan());
        for (a, b) in [
            ((8.5, 2.5), (-0.5, 4.5)),
            ((0.0, 3.0), (5.0, 3.0)),
            ((-0.9, 2.1), (4.2, 4.9)),
            ((3.0, 2.0), (3.0, 5.0)),
        ] {
            let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            let mut v = b - a;
            if v.x.abs() >= hx {
                v.x -= lx * (v.x / lx).round();
            }
            if v.y.abs() >= hy {
                v.y -= ly * (v.y / ly).round();
            }
            let w = d.delta(a, b);
            assert_eq!(
                (v.x.to_bits(), v.y.to_bits()),
                (w.x.to_bits(), w.y.to_bits())
            );
        }
    }
}
