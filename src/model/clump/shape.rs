//! The shape of a clump: the mass properties of a union of discs, with the
//! overlaps counted once (exactly, by Green's theorem on the boundary arcs
//! of the union), and clump templates.
//!
//! Area, first and second moments are boundary integrals over the arcs of
//! each disc that no other disc covers, traversed counter-clockwise about
//! their own disc (arcs bounding a hole then run clockwise about it, as
//! Green's theorem needs): A = ∮x dy, ∫x dA = ∮x²/2 dy, ∫y dA = −∮y²/2 dx,
//! ∫(x²+y²) dA = ∮x³/3 dy − ∮y³/3 dx. Each arc is integrated by
//! Gauss–Legendre on pieces of at most π/8 (the integrands are trigonometric
//! polynomials of degree 4: the rule is exact to rounding there).

use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// Area, centroid and polar second moment about the centroid of a union of
/// discs, per unit density (mass = ρ·area, moment of inertia = ρ·polar).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassProps {
    /// Area of the union.
    pub area: f64,
    /// Centroid.
    pub centroid: Vec2,
    /// ∫|x − centroid|² dA.
    pub polar: f64,
}

/// 8-point Gauss–Legendre nodes and weights on [−1, 1].
const GL: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// The angular intervals of disc `i`'s circle that other discs cover, in
/// [0, 2π) (an interval may be split at 0); `None` when the whole disc is
/// covered.
fn covered(discs: &[(f64, Vec2)], i: usize) -> Option<Vec<(f64, f64)>> {
    use std::f64::consts::TAU;
    let (ri, ci) = discs[i];
    let mut iv = Vec::new();
    for (j, &(rj, cj)) in discs.iter().enumerate() {
        if j == i {
            continue;
        }
        let d = (cj - ci).length();
        // Disc i inside disc j (an identical disc covers only the later one).
        if d + ri <= rj && !(d == 0.0 && ri == rj && j > i) {
            return None;
        }
        if d >= ri + rj || d + rj <= ri {
            continue;
        }
        let phi = (cj - ci).y.atan2((cj - ci).x).rem_euclid(TAU);
        let cos_a = ((ri * ri + d * d - rj * rj) / (2.0 * ri * d)).clamp(-1.0, 1.0);
        let a = cos_a.acos();
        let (lo, hi) = (phi - a, phi + a);
        if lo < 0.0 {
            iv.push((lo + TAU, TAU));
            iv.push((0.0, hi));
        } else if hi > TAU {
            iv.push((lo, TAU));
            iv.push((0.0, hi - TAU));
        } else {
            iv.push((lo, hi));
        }
    }
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in iv {
        match merged.last_mut() {
            Some(m) if a <= m.1 => m.1 = m.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    Some(merged)
}

/// Calls `f(x, y, dx/dt, dy/dt, weight)` at the quadrature points of the
/// union's boundary (the free arcs of each disc), coordinates about `o`:
/// Σ f·weight approximates ∮ f dt.
fn on_boundary(discs: &[(f64, Vec2)], o: Vec2, mut f: impl FnMut(f64, f64, f64, f64, f64)) {
    use std::f64::consts::TAU;
    for i in 0..discs.len() {
        let Some(cov) = covered(discs, i) else {
            continue;
        };
        let (r, c) = (discs[i].0, discs[i].1 - o);
        // The free arcs: the complement of the covered intervals.
        let mut arcs = Vec::new();
        let mut t = 0.0;
        for (lo, hi) in cov {
            if lo > t {
                arcs.push((t, lo));
            }
            t = t.max(hi);
        }
        if t < TAU {
            arcs.push((t, TAU));
        }
        for (t0, t1) in arcs {
            let pieces = ((t1 - t0) / (std::f64::consts::PI / 8.0)).ceil().max(1.0) as usize;
            let h = (t1 - t0) / pieces as f64;
            for p in 0..pieces {
                let mid = t0 + (p as f64 + 0.5) * h;
                for (x, w) in GL {
                    let th = mid + 0.5 * h * x;
                    let (s, co) = th.sin_cos();
                    f(c.x + r * co, c.y + r * s, -r * s, r * co, 0.5 * h * w);
                }
            }
        }
    }
}

/// Mass properties of the union of `discs` (radius, centre), per unit
/// density. An empty list has zero area and its centroid at the origin.
pub fn union_props(discs: &[(f64, Vec2)]) -> MassProps {
    // Coordinates about the mean centre keep the moments well conditioned.
    let n = discs.len().max(1) as f64;
    let o = discs
        .iter()
        .fold(Vec2::ZERO, |s, (_, c)| s + *c * (1.0 / n));
    let (mut a, mut sx, mut sy, mut j0) = (0.0, 0.0, 0.0, 0.0);
    on_boundary(discs, o, |px, py, dx, dy, wt| {
        a += wt * px * dy;
        sx += wt * 0.5 * px * px * dy;
        sy -= wt * 0.5 * py * py * dx;
        j0 += wt * (px * px * px * dy - py * py * py * dx) / 3.0;
    });
    if a <= 0.0 {
        return MassProps {
            area: 0.0,
            centroid: o,
            polar: 0.0,
        };
    }
    let cl = Vec2::new(sx / a, sy / a);
    MassProps {
        area: a,
        centroid: cl + o,
        polar: j0 - a * cl.length_sq(),
    }
}

/// A clump template: pebbles in the template's frame and their union's
/// mass properties per unit density (`clump template create`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Template {
    /// Name.
    pub name: String,
    /// Pebbles: radius and centre in the template frame.
    pub pebbles: Vec<(f64, Vec2)>,
    /// Mass properties of their union.
    pub props: MassProps,
}

impl Template {
    /// A template of these pebbles; refused without pebbles or with a
    /// radius that is not positive and finite.
    pub fn new(name: &str, pebbles: Vec<(f64, Vec2)>) -> Result<Template, String> {
        if pebbles.is_empty() {
            return Err(format!("template '{name}' has no pebbles"));
        }
        if let Some((r, c)) = pebbles
            .iter()
            .find(|(r, c)| !(r.is_finite() && *r > 0.0 && c.is_finite()))
        {
            return Err(format!(
                "template '{name}': a pebble needs a positive radius and a finite position, got radius {r} at ({}, {})",
                c.x, c.y
            ));
        }
        let props = union_props(&pebbles);
        Ok(Template {
            name: name.to_string(),
            pebbles,
            props,
        })
    }
    /// The angle of the principal axis of least inertia of the union, in
    /// [0, π) (the grain's long axis; 0 for a shape without one).
    pub fn principal_angle(&self) -> f64 {
        let t = second_moments(&self.pebbles, self.props.centroid);
        0.5 * (2.0 * t.2)
            .atan2(t.0 - t.1)
            .rem_euclid(std::f64::consts::TAU)
    }
}

/// Second moments ∫(x−c)² dA, ∫(y−c)² dA, ∫(x−c)(y−c) dA of the union of
/// discs about `c`, by Green's theorem on the free arcs as [`union_props`]:
/// ∫x² dA = ∮x³/3 dy, ∫y² dA = −∮y³/3 dx, ∫xy dA = ∮x²y/2 dy.
pub fn second_moments(discs: &[(f64, Vec2)], c: Vec2) -> (f64, f64, f64) {
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    on_boundary(discs, c, |px, py, dx, dy, wt| {
        xx += wt * px * px * px * dy / 3.0;
        yy -= wt * py * py * py * dx / 3.0;
        xy += wt * 0.5 * px * px * py * dy;
    });
    (xx, yy, xy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn one_disc_and_a_ring_of_separate_discs() {
        let p = union_props(&[(2.0, Vec2::new(1.0, -1.0))]);
        assert!((p.area - 4.0 * PI).abs() < 1e-12 * p.area);
        assert!((p.centroid - Vec2::new(1.0, -1.0)).length() < 1e-13);
        assert!((p.polar - PI * 16.0 / 2.0).abs() < 1e-12 * p.polar);
        // Eight discs of radius 0.5 on a circle of radius 3: no overlap.
        let ring: Vec<(f64, Vec2)> = (0..8)
            .map(|k| {
                let t = k as f64 * PI / 4.0;
                (0.5, Vec2::new(3.0 * t.cos(), 3.0 * t.sin()))
            })
            .collect();
        let p = union_props(&ring);
        let a1 = PI * 0.25;
        assert!((p.area - 8.0 * a1).abs() < 1e-12 * p.area);
        assert!(p.centroid.length() < 1e-12);
        let want = 8.0 * (a1 * 0.25 / 2.0 + a1 * 9.0);
        assert!((p.polar - want).abs() < 1e-12 * want, "{} {want}", p.polar);
    }

    #[test]
    fn overlaps_count_once() {
        // Two unit discs 1 apart: the lens 2acos(d/2) − (d/2)√(4 − d²).
        let d: f64 = 1.0;
        let lens = 2.0 * (d / 2.0).acos() - 0.5 * d * (4.0 - d * d).sqrt();
        let p = union_props(&[(1.0, Vec2::ZERO), (1.0, Vec2::new(d, 0.0))]);
        assert!((p.area - (2.0 * PI - lens)).abs() < 1e-12, "{}", p.area);
        assert!((p.centroid - Vec2::new(0.5, 0.0)).length() < 1e-13);
        // A disc inside another, and a repeated disc, add nothing.
        let q = union_props(&[
            (1.0, Vec2::ZERO),
            (0.3, Vec2::new(0.2, 0.1)),
            (1.0, Vec2::ZERO),
        ]);
        assert!((q.area - PI).abs() < 1e-12);
        assert!((q.polar - PI / 2.0).abs() < 1e-12);
    }
}
