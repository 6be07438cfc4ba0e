//! Pebbles from a grain outline: polygon checks, the bubble pack that fills
//! an outline with overlapping discs (PFC's `bubblepack distance φ ratio
//! ρ`, after Taghavi 2011), and seeded random outlines for users without
//! micrographs.
//!
//! rpfc's bubble pack: the candidate centres are the points of a grid over
//! the outline (spacing 1/200 of the larger side) inside it; a pebble at p
//! has the radius r(p) = distance from p to the outline. The first pebble
//! is the largest; each next is the largest admissible one, where p is
//! admissible when, for every pebble (c, R) placed, the two circles meet at
//! an angle of at least 180° − φ (|p − c|² ≥ R² + r² + 2Rr cos φ): φ near
//! 180° lets pebbles overlap much (a smooth outline, many pebbles), φ near
//! 0° keeps them apart. Packing stops at the first pebble smaller than ρ
//! times the largest.

use crate::math::Vec2;
use rand::{Rng, SeedableRng};

/// Twice the signed area of a closed polygon (positive counter-clockwise).
fn twice_area(v: &[Vec2]) -> f64 {
    (0..v.len()).map(|i| v[i].cross(v[(i + 1) % v.len()])).sum()
}

/// Whether segments ab and cd cross (proper intersection or touching).
fn segments_cross(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o = |p: Vec2, q: Vec2, r: Vec2| (q - p).cross(r - p);
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: Vec2, q: Vec2, r: Vec2, s: f64| {
        s == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// Checks a closed outline: at least three finite vertices (a repeated
/// last vertex is dropped), a positive area and no crossing edges; returns
/// it counter-clockwise.
pub fn check_outline(mut v: Vec<Vec2>) -> Result<Vec<Vec2>, String> {
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    if v.len() < 3 {
        return Err(format!(
            "an outline needs at least 3 vertices, got {}",
            v.len()
        ));
    }
    if v.iter().any(|p| !p.is_finite()) {
        return Err("outline vertices must be finite".into());
    }
    let n = v.len();
    for i in 0..n {
        for j in i + 1..n {
            // Neighbouring edges share a vertex; they may not fold back.
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (a, b, c, d) = (v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]);
            if adjacent {
                // Edges in and out of the shared vertex: a fold is a turn
                // back along the same line.
                let (e_in, e_out) = if j == i + 1 {
                    (b - a, d - c)
                } else {
                    (b - a, a - c)
                };
                let (e_in, e_out) = if j == i + 1 {
                    (e_in, e_out)
                } else {
                    (e_out, e_in)
                };
                if e_in.cross(e_out) == 0.0 && e_in.dot(e_out) < 0.0 {
                    return Err(format!(
                        "the outline folds back on itself at vertex {}",
                        if j == i + 1 { j + 1 } else { 1 }
                    ));
                }
                continue;
            }
            if segments_cross(a, b, c, d) {
                return Err(format!(
                    "the outline intersects itself (edges {} and {})",
                    i + 1,
                    j + 1
                ));
            }
        }
    }
    let a2 = twice_area(&v);
    if a2 == 0.0 {
        return Err("the outline has no area".into());
    }
    if a2 < 0.0 {
        v.reverse();
    }
    Ok(v)
}

/// Whether p is inside the polygon (crossing number).
fn inside(v: &[Vec2], p: Vec2) -> bool {
    let mut c = false;
    let n = v.len();
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            c = !c;
        }
    }
    c
}

/// Distance from p to the outline.
fn to_outline(v: &[Vec2], p: Vec2) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| (crate::math::closest_on_segment(p, v[i], v[(i + 1) % n]) - p).length())
        .fold(f64::INFINITY, f64::min)
}

/// Fills a checked outline with pebbles (radius, centre); see the module
/// doc. `phi` in degrees in (0, 180), `ratio` in (0, 1].
pub fn bubble_pack(v: &[Vec2], phi: f64, ratio: f64) -> Result<Vec<(f64, Vec2)>, String> {
    if !(phi > 0.0 && phi < 180.0) {
        return Err(format!(
            "distance must be an angle in (0, 180) degrees, got {phi}"
        ));
    }
    if !(ratio > 0.0 && ratio <= 1.0) {
        return Err(format!("ratio must be in (0, 1], got {ratio}"));
    }
    let (mut lo, mut hi) = (v[0], v[0]);
    for p in v {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let side = (hi.x - lo.x).max(hi.y - lo.y);
    let h = side / 200.0;
    let mut cand: Vec<(f64, Vec2)> = Vec::new();
    let (nx, ny) = (
        ((hi.x - lo.x) / h) as usize + 1,
        ((hi.y - lo.y) / h) as usize + 1,
    );
    for j in 0..ny {
        for i in 0..nx {
            let p = Vec2::new(lo.x + (i as f64 + 0.5) * h, lo.y + (j as f64 + 0.5) * h);
            if inside(v, p) {
                let r = to_outline(v, p);
                if r > 0.0 {
                    cand.push((r, p));
                }
            }
        }
    }
    if cand.is_empty() {
        return Err("the outline is too thin to hold a pebble".into());
    }
    // Largest first; ties in grid order (deterministic).
    cand.sort_by(|a, b| b.0.total_cmp(&a.0));
    let cphi = phi.to_radians().cos();
    let mut out: Vec<(f64, Vec2)> = Vec::new();
    let mut ok = vec![true; cand.len()];
    let rmax = cand[0].0;
    const MAX_PEBBLES: usize = 2000;
    for k in 0..cand.len() {
        if !ok[k] {
            continue;
        }
        let (r, p) = cand[k];
        if r < ratio * rmax || out.len() >= MAX_PEBBLES {
            break;
        }
        out.push((r, p));
        for (j, c) in cand.iter().enumerate().skip(k + 1) {
            if ok[j] {
                let d2 = (c.1 - p).length_sq();
                ok[j] = d2 >= r * r + c.0 * c.0 + 2.0 * r * c.0 * cphi;
            }
        }
    }
    Ok(out)
}

/// A random grain outline: an ellipse of aspect ratio `elongation` (≥ 1,
/// long axis along x) and equivalent-area diameter `size`, its radius
/// modulated by Fourier modes 2..=8 of random phases and amplitudes up to
/// `roughness`/k (seeded: the same seed gives the same grain), with `n`
/// vertices.
pub fn random_outline(
    seed: u64,
    elongation: f64,
    roughness: f64,
    size: f64,
    n: usize,
) -> Result<Vec<Vec2>, String> {
    if !(elongation >= 1.0 && elongation.is_finite()) {
        return Err(format!("elongation must be ≥ 1, got {elongation}"));
    }
    if !(0.0..0.5).contains(&roughness) {
        return Err(format!("roughness must be in [0, 0.5), got {roughness}"));
    }
    if !(size > 0.0 && size.is_finite()) {
        return Err(format!("size must be positive, got {size}"));
    }
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let modes: Vec<(f64, f64)> = (2..=8)
        .map(|k| {
            let a = rng.random::<f64>() * roughness / k as f64;
            let ph = rng.random::<f64>() * std::f64::consts::TAU;
            (a, ph)
        })
        .collect();
    let (a, b) = (elongation.sqrt(), 1.0 / elongation.sqrt());
    let mut v: Vec<Vec2> = (0..n.max(8))
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / n.max(8) as f64;
            let m: f64 = 1.0
                + modes
                    .iter()
                    .enumerate()
                    .map(|(k, (amp, ph))| amp * ((k + 2) as f64 * t + ph).cos())
                    .sum::<f64>();
            Vec2::new(a * m * t.cos(), b * m * t.sin())
        })
        .collect();
    // Scaled to the equivalent-area diameter.
    let area = 0.5 * twice_area(&v);
    let s = size / (2.0 * (area / std::f64::consts::PI).sqrt());
    for p in &mut v {
        *p = *p * s;
    }
    check_outline(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outlines_are_checked() {
        let sq = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(check_outline(sq.clone()).is_ok());
        let mut cw = sq.clone();
        cw.reverse();
        assert!(twice_area(&check_outline(cw).unwrap()) > 0.0);
        let bow = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(check_outline(bow).unwrap_err().contains("intersects"));
        assert!(check_outline(sq[..2].to_vec()).is_err());
    }

    #[test]
    fn a_bubble_pack_fills_its_outline() {
        // A 2 × 1 rectangle: the first pebble is the inscribed circle.
        let v = check_outline(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(0.0, 1.0),
        ])
        .unwrap();
        let few = bubble_pack(&v, 60.0, 0.3).unwrap();
        let many = bubble_pack(&v, 150.0, 0.3).unwrap();
        assert!((few[0].0 - 0.5).abs() < 0.01, "{:?}", few[0]);
        assert!(many.len() > few.len(), "{} vs {}", many.len(), few.len());
        // Every pebble inside the outline.
        for (r, c) in &many {
            assert!(c.x - r >= -1e-9 && c.x + r <= 2.0 + 1e-9);
            assert!(c.y - r >= -1e-9 && c.y + r <= 1.0 + 1e-9);
        }
    }

    #[test]
    fn random_outlines_repeat_with_their_seed() {
        let a = random_outline(7, 2.0, 0.2, 1.0, 64).unwrap();
        let b = random_outline(7, 2.0, 0.2, 1.0, 64).unwrap();
        let c = random_outline(8, 2.0, 0.2, 1.0, 64).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        let area = 0.5 * twice_area(&a);
        assert!((area - std::f64::consts::PI / 4.0).abs() < 1e-12);
    }
}
