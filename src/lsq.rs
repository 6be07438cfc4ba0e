//! Least-squares fits on nalgebra, shared by the measurements and the plots:
//! today the 2×2 gradient of a vector field sampled at points ([`gradient`]),
//! behind the strain rate of a measurement circle and the strain of a contour
//! cell.
//!
//! The fit works on the centred n×2 data matrix X (rows dxᵀ) by Householder
//! QR rather than on the normal equations A = XᵀX = Σ dx⊗dx: A squares the
//! condition number, and its usual singularity tests (det A = 0, a det
//! threshold) depend on the units of the positions or miss points close to a
//! line parallel to an axis. The ratio of X's singular values (those of the
//! 2×2 R) is unit-free and catches both. Not nalgebra's SVD solve: on a
//! well-conditioned 13×2 X (0.35) it reconstructs X only to 3e-12 relative,
//! and the fit was off by as much where QR agrees with exact arithmetic.
//!
//! To add a fit, add a function that builds its data matrix and solves it the
//! same way, with a unit test against an exact field.

use crate::math::Vec2;
use nalgebra::{Matrix2, MatrixXx2};

/// Samples whose centred positions have σ_min ≤ `RCOND`·σ_max (singular
/// values of X) lie on a line for the fit: no gradient. 1e-6 on X is 1e-12
/// on the eigenvalues of A = XᵀX, the contour strain's threshold on det A.
pub const RCOND: f64 = 1e-6;

/// The gradient G (`G[(i, j)]` = ∂v_i/∂x_j) of the affine field that best
/// fits the samples `(x, v)`: G minimises Σ|dv − G dx|² over the deviations
/// dx = x − x̄, dv = v − v̄ from the means. `None` when it is undetermined:
/// fewer than 3 samples, or positions on a line ([`RCOND`]). Non-finite
/// samples give NaN components.
pub fn gradient(samples: &[(Vec2, Vec2)]) -> Option<Matrix2<f64>> {
    let n = samples.len();
    if n < 3 {
        return None;
    }
    let (mut xm, mut vm) = (Vec2::ZERO, Vec2::ZERO);
    for &(x, v) in samples {
        xm += x;
        vm += v;
    }
    xm = xm / n as f64;
    vm = vm / n as f64;
    let xs = MatrixXx2::from_fn(n, |r, c| {
        let d = samples[r].0 - xm;
        [d.x, d.y][c]
    });
    let vs = MatrixXx2::from_fn(n, |r, c| {
        let d = samples[r].1 - vm;
        [d.x, d.y][c]
    });
    // X = QR (Householder); X Gᵀ = dV in least squares is R Gᵀ = (Qᵀ dV)₂ₓ₂.
    let qr = xs.qr();
    let r: Matrix2<f64> = qr.r().fixed_view::<2, 2>(0, 0).into_owned();
    let mut qtv = vs;
    qr.q_tr_mul(&mut qtv);
    // R has X's singular values. Non-finite samples skip the test: a NaN
    // gradient shows the fault where "no gradient" would hide it.
    if r.iter().all(|x| x.is_finite()) {
        let sv = r.singular_values();
        if sv.min() <= RCOND * sv.max() {
            return None;
        }
    }
    let top: Matrix2<f64> = qtv.fixed_view::<2, 2>(0, 0).into_owned();
    r.solve_upper_triangular(&top).map(|gt| gt.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scattered points of a unit cell, scaled and shifted.
    fn points(scale: f64, origin: Vec2) -> Vec<Vec2> {
        (0..20)
            .map(|k| {
                let t = k as f64;
                origin + Vec2::new((0.37 * t).sin(), (0.91 * t + 0.3).cos()) * scale
            })
            .collect()
    }

    #[test]
    fn recovers_the_gradient_of_a_linear_field() {
        let l = Matrix2::new(0.3, -0.7, 0.2, -0.45);
        // Metres near the origin, micrometres far from it: G is unit-free
        // (v0 scales too, or its rounding would swamp the micrometre field).
        for (scale, origin) in [(1.0, Vec2::ZERO), (1e-6, Vec2::new(3.0, -2.0))] {
            let s: Vec<(Vec2, Vec2)> = points(scale, origin)
                .into_iter()
                .map(|x| {
                    let (d, v0) = (x - origin, Vec2::new(0.11, -0.05) * scale);
                    (
                        x,
                        v0 + Vec2::new(
                            l[(0, 0)] * d.x + l[(0, 1)] * d.y,
                            l[(1, 0)] * d.x + l[(1, 1)] * d.y,
                        ),
                    )
                })
                .collect();
            let g = gradient(&s).expect("determined");
            let err = (g - l).abs().max() / l.abs().max();
            assert!(err <= 1e-12, "scale {scale:e}: {g} vs {l}, rel {err:e}");
            eprintln!("scale {scale:e}: gradient rel error {err:.1e}");
        }
    }

    #[test]
    fn undetermined_fits_are_none() {
        let field = |x: Vec2| Vec2::new(2.0 * x.x, x.y - x.x);
        // On a line (not exactly, after rounding), along an axis and at one point.
        let diagonal: Vec<_> = (0..10)
            .map(|k| Vec2::new(0.1 * k as f64, 0.3 * (0.1 * k as f64) + 1.0))
            .collect();
        let axis: Vec<_> = (0..10).map(|k| Vec2::new(k as f64, 5.0)).collect();
        let point = vec![Vec2::new(1.0, 2.0); 4];
        for xs in [diagonal, axis, point] {
            let s: Vec<_> = xs.iter().map(|&x| (x, field(x))).collect();
            assert_eq!(gradient(&s), None, "{xs:?}");
        }
        // Two points never determine four components.
        let s = [(Vec2::ZERO, Vec2::ZERO), (Vec2::new(1.0, 1.0), Vec2::ZERO)];
        assert_eq!(gradient(&s), None);
        assert_eq!(gradient(&[]), None);
        // A NaN position shows in the result rather than as "no gradient".
        let s: Vec<_> = (0..4)
            .map(|k| (Vec2::new(k as f64, (k * k) as f64 * f64::NAN), Vec2::ZERO))
            .collect();
        assert!(gradient(&s).unwrap().iter().all(|g| g.is_nan()));
    }
}
