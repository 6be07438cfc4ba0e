//! Measurement circles (reference §7.2).
//!
//! A circle reports, on demand (nothing is computed while cycling unless a
//! history asks for it):
//! - porosity n = 1 − V_mat/V_reg, V_mat = Σ ball areas inside (partial areas
//!   for balls crossing the circle) − Σ lens areas of active ball–ball
//!   contacts whose point is inside;
//! - coordination number: Σ active contacts of the balls whose centre is
//!   inside / their number;
//! - average stress σ = −(1/A) Σ F ⊗ L over active contacts whose point is
//!   inside (thesis eq. 74; F the force on end 2, L the branch vector from end
//!   1's centre to end 2's). Decision: ball–facet contacts count, with L from
//!   the ball centre to the contact point (a wall has no centre), which is
//!   the per-particle form of the same sum. Negative in compression;
//! - strain rate: symmetric part of the velocity gradient fitted by least
//!   squares to the velocities of the balls whose centre is inside;
//! - contact fabric φ = (1/N) Σ n ⊗ n over the N active ball–ball contacts
//!   whose point is inside (Satake 1982; Rothenburg & Bathurst 1989), its
//!   anisotropy a = 2(φ₁ − φ₂)/(φ₁ + φ₂) from the principal values
//!   φ₁ ≥ φ₂ (0 for an isotropic fabric, 2 when every normal is parallel;
//!   the first term of the normals' Fourier density E(θ) = (1 + a cos
//!   2(θ − θₐ))/2π), and its direction θₐ, the principal direction of φ₁ in
//!   degrees in [0, 180). Facet contacts are left out: a wall's normals
//!   would show the box, not the packing.
//!
//! Add a quantity by adding a case to [`Measure::quantity`] and its name to
//! [`QUANTITIES`].

use crate::math::{lens_area, Vec2};
use crate::model::contact::ContactKind;
use crate::model::World;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Quantity names a circle reports.
pub const QUANTITIES: &[&str] = &[
    "porosity",
    "coordination",
    "stress-xx",
    "stress-yy",
    "stress-xy",
    "stress-yx",
    "strainrate-xx",
    "strainrate-yy",
    "strainrate-xy",
    "strainrate-yx",
    "fabric-xx",
    "fabric-yy",
    "fabric-xy",
    "anisotropy",
    "anisotropy-direction",
    "radius",
    "position-x",
    "position-y",
];

/// A measurement circle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measure {
    /// Id.
    pub id: u64,
    /// Centre.
    pub pos: Vec2,
    /// Radius.
    pub radius: f64,
}

/// Symmetric 2D tensor (xx, yy, xy).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tensor2 {
    /// xx component.
    pub xx: f64,
    /// yy component.
    pub yy: f64,
    /// xy component.
    pub xy: f64,
}

impl Measure {
    fn rel(&self, w: &World, p: Vec2) -> Vec2 {
        match w.domain() {
            Some(d) => d.delta(self.pos, p),
            None => p - self.pos,
        }
    }
    /// Porosity of the circle: 1 − the area of the bodies' discs inside it
    /// (less the overlaps of touching discs, and of the pebbles within a
    /// clump) over the circle's area.
    pub fn porosity(&self, w: &World) -> f64 {
        let b = w.balls();
        let area = PI * self.radius * self.radius;
        let mut mat = 0.0;
        for i in 0..b.len() {
            let d = self.rel(w, b.pos[i]).length();
            mat += lens_area(self.radius, b.radius[i], d);
        }
        // A clump's pebbles overlap one another: their share inside the
        // circle is scaled by the clump's area over the sum of its pebbles'
        // (exact for a clump wholly inside or outside the circle).
        let cl = w.clumps();
        for k in 0..cl.len() {
            let (mut inside, mut discs) = (0.0, 0.0);
            for p in cl.pebbles(k) {
                let i = cl.pebble[p] as usize;
                let d = self.rel(w, b.pos[i]).length();
                inside += lens_area(self.radius, b.radius[i], d);
                discs += PI * b.radius[i] * b.radius[i];
            }
            if discs > 0.0 {
                mat += inside * (cl.props[k].area / discs - 1.0);
            }
        }
        for c in &w.contacts().list {
            if c.kind != ContactKind::BallBall || !c.active || c.gap >= 0.0 {
                continue;
            }
            if self.rel(w, w.contact_point(c)).length() <= self.radius {
                let (r1, r2) = (b.radius[c.e1 as usize], b.radius[c.e2 as usize]);
                mat -= lens_area(r1, r2, r1 + r2 + c.gap);
            }
        }
        1.0 - mat / area
    }
    /// Contact fabric φ = (1/N) Σ n ⊗ n of the active ball–ball contacts
    /// whose point is inside (zero without such contacts).
    pub fn fabric(&self, w: &World) -> Tensor2 {
        let (mut t, mut n) = (Tensor2::default(), 0usize);
        for c in &w.contacts().list {
            if c.kind != ContactKind::BallBall || !c.active {
                continue;
            }
            if self.rel(w, w.contact_point(c)).length() > self.radius {
                continue;
            }
            let v = c.normal;
            t.xx += v.x * v.x;
            t.yy += v.y * v.y;
            t.xy += v.x * v.y;
            n += 1;
        }
        if n > 0 {
            let k = n as f64;
            t.xx /= k;
            t.yy /= k;
            t.xy /= k;
        }
        t
    }
    /// Anisotropy a = 2(φ₁ − φ₂)/(φ₁ + φ₂) of the fabric and its direction
    /// θₐ in degrees, in [0, 180).
    pub fn anisotropy(&self, w: &World) -> (f64, f64) {
        let f = self.fabric(w);
        let tr = f.xx + f.yy;
        if tr <= 0.0 {
            return (0.0, 0.0);
        }
        let d = (0.25 * (f.xx - f.yy).powi(2) + f.xy * f.xy).sqrt();
        let theta = (0.5 * (2.0 * f.xy).atan2(f.xx - f.yy)).to_degrees();
        (4.0 * d / tr, theta.rem_euclid(180.0))
    }
    /// Coordination number of the balls with centre inside.
    pub fn coordination(&self, w: &World) -> f64 {
        let b = w.balls();
        let inside: Vec<bool> = (0..b.len())
            .map(|i| self.rel(w, b.pos[i]).length() <= self.radius)
            .collect();
        let n = inside.iter().filter(|&&x| x).count();
        if n == 0 {
            return 0.0;
        }
        let mut count = 0usize;
        for c in &w.contacts().list {
            if !c.active {
                continue;
            }
            if inside[c.e1 as usize] {
                count += 1;
            }
            if c.kind == ContactKind::BallBall && inside[c.e2 as usize] {
                count += 1;
            }
        }
        count as f64 / n as f64
    }
    /// Average stress tensor (negative in compression).
    pub fn stress(&self, w: &World) -> Tensor2 {
        let b = w.balls();
        let area = PI * self.radius * self.radius;
        let (mut xx, mut yy, mut xy, mut yx) = (0.0, 0.0, 0.0, 0.0);
        for c in &w.contacts().list {
            if !c.active || self.rel(w, w.contact_point(c)).length() > self.radius {
                continue;
            }
            let l = match c.kind {
                ContactKind::BallBall => {
                    c.normal * (b.radius[c.e1 as usize] + b.radius[c.e2 as usize] + c.gap)
                }
                ContactKind::BallFacet => c.normal * (b.radius[c.e1 as usize] + 0.5 * c.gap),
            };
            let f = c.force();
            xx += f.x * l.x;
            yy += f.y * l.y;
            xy += f.x * l.y;
            yx += f.y * l.x;
        }
        Tensor2 {
            xx: -xx / area,
            yy: -yy / area,
            xy: -0.5 * (xy + yx) / area,
        }
    }
    /// Strain rate: symmetric part of the least-squares velocity gradient.
    pub fn strain_rate(&self, w: &World) -> Tensor2 {
        let b = w.balls();
        let samples: Vec<(Vec2, Vec2)> = (0..b.len())
            .map(|i| (self.rel(w, b.pos[i]), b.vel[i]))
            .filter(|(d, _)| d.length() <= self.radius)
            .collect();
        match crate::lsq::gradient(&samples) {
            Some(g) => Tensor2 {
                xx: g[(0, 0)],
                yy: g[(1, 1)],
                xy: 0.5 * (g[(0, 1)] + g[(1, 0)]),
            },
            None => Tensor2::default(),
        }
    }
    /// A quantity by name ([`QUANTITIES`]).
    pub fn quantity(&self, w: &World, name: &str) -> Option<f64> {
        Some(match name {
            "porosity" => self.porosity(w),
            "coordination" => self.coordination(w),
            "stress-xx" => self.stress(w).xx,
            "stress-yy" => self.stress(w).yy,
            // The tensors are symmetric (their symmetric parts), so -yx
            // is -xy (PFC scripts record both).
            "stress-xy" | "stress-yx" => self.stress(w).xy,
            "strainrate-xx" => self.strain_rate(w).xx,
            "strainrate-yy" => self.strain_rate(w).yy,
            "strainrate-xy" | "strainrate-yx" => self.strain_rate(w).xy,
            "fabric-xx" => self.fabric(w).xx,
            "fabric-yy" => self.fabric(w).yy,
            "fabric-xy" => self.fabric(w).xy,
            "anisotropy" => self.anisotropy(w).0,
            "anisotropy-direction" => self.anisotropy(w).1,
            "radius" => self.radius,
            "position-x" => self.pos.x,
            "position-y" => self.pos.y,
            _ => return None,
        })
    }
}
