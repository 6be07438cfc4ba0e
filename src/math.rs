//! Small 2D vector type used throughout the core.
//!
//! A hand-rolled `Vec2` keeps debug builds fast (generic linear-algebra crates
//! are slow without optimisation, see shared/reference/rust-ecosystem.md §4) and
//! keeps the hot data plain `#[repr(C)]` pairs of f64 for streaming and for the
//! plugin ABI. Extend it with methods as needed; keep it `Copy`.

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A 2D vector (or point) with f64 components.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };
    /// Builds a vector.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// 2D cross product (z component of the 3D cross product).
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Euclidean length. (`hypot`'s overflow guard costs a third of the
    /// force loop and DEM lengths never come near overflow.)
    #[inline]
    pub fn length(self) -> f64 {
        (self.x * self.x + self.y * self.y).sqrt()
    }
    /// Squared length.
    #[inline]
    pub fn length_sq(self) -> f64 {
        self.x * self.x + self.y * self.y
    }
    /// The vector turned +90° (counter-clockwise): PFC's 2D shear direction.
    #[inline]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }
    /// `w × r` for a spin `w` about the out-of-plane axis.
    #[inline]
    pub fn spin_cross(w: f64, r: Vec2) -> Vec2 {
        Vec2::new(-w * r.y, w * r.x)
    }
    /// Rotates the vector by `angle` radians counter-clockwise.
    #[inline]
    pub fn rotated(self, angle: f64) -> Vec2 {
        let (s, c) = angle.sin_cos();
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
    /// True when both components are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Mul<Vec2> for f64 {
    type Output = Vec2;
    #[inline]
    fn mul(self, v: Vec2) -> Vec2 {
        Vec2::new(self * v.x, self * v.y)
    }
}
impl Div<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn div(self, s: f64) -> Vec2 {
        Vec2::new(self.x / s, self.y / s)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl AddAssign for Vec2 {
    #[inline]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    #[inline]
    fn sub_assign(&mut self, o: Vec2) {
        self.x -= o.x;
        self.y -= o.y;
    }
}

/// Closest point to `p` on the segment `a`–`b` (ends included).
#[inline]
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let l2 = ab.length_sq();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Area of the lens where two discs (radii `r1`, `r2`, centre distance `d`) overlap.
pub fn lens_area(r1: f64, r2: f64, d: f64) -> f64 {
    if d >= r1 + r2 {
        return 0.0;
    }
    let (rs, rl) = if r1 < r2 { (r1, r2) } else { (r2, r1) };
    if d <= rl - rs {
        return std::f64::consts::PI * rs * rs;
    }
    let d1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    let d2 = d - d1;
    let h = (r1 * r1 - d1 * d1).max(0.0).sqrt();
    r1 * r1 * h.atan2(d1) - d1 * h + r2 * r2 * h.atan2(d2) - d2 * h
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn lens_area_limits() {
        let pi = std::f64::consts::PI;
        assert_eq!(lens_area(1.0, 1.0, 2.0), 0.0);
        assert!((lens_area(1.0, 2.0, 0.5) - pi).abs() < 1e-12);
        // Two unit discs at distance 1: 2π/3 − √3/2.
        let exact = 2.0 * pi / 3.0 - 3f64.sqrt() / 2.0;
        assert!((lens_area(1.0, 1.0, 1.0) - exact).abs() < 1e-12);
    }
    #[test]
    fn closest_point_ends() {
        let a = Vec2::new(0.0, 0.0);
        let b = Vec2::new(1.0, 0.0);
        assert_eq!(closest_on_segment(Vec2::new(2.0, 1.0), a, b), b);
        assert_eq!(
            closest_on_segment(Vec2::new(0.5, 1.0), a, b),
            Vec2::new(0.5, 0.0)
        );
    }
}
