//! Thesis Table 4.1: generalized Burgers parameters of bitumen at six
//! temperatures.
//!
//! Kept apart from the formulas because it is data, used also by the `rheo`
//! script object and the viscoelastic integration tests. Its stiff sets
//! (relaxation rates over some twenty decades) are the hardest case for the
//! root finder, hence the test against an independent eigen-solution. Another
//! published parameter set belongs here as its own constant and constructor.

use super::chain::Chain;

/// Thesis Table 4.1 ("Generalized Burgers Model Parameters for Bitumen",
/// Gbadam, PhD dissertation, Missouri S&T): one entry per reference
/// temperature, `(T in °C, [Km, Cm, Kk1..Kk5, Ck1..Ck5])`, in Pa and Pa·s.
pub const TABLE_4_1: [(f64, [f64; 12]); 6] = [
    (
        -30.0,
        [
            1.05e8, 4.3e7, 4.7e7, 4.6e6, 1.4e6, 5.5e5, 0.29, 1.3e4, 9.6e3, 1.28e5, 1.5e7, 1.1e6,
        ],
    ),
    (
        0.0,
        [
            7.2e7, 1.03e4, 1.6e5, 8.5e5, 0.05, 1.2e3, 2.4e4, 5.8e1, 8.7, 1.8e4, 3.5e2, 3.03,
        ],
    ),
    (
        10.0,
        [
            7.4e6, 9.57e2, 1.53e5, 6.9e5, 1.57e2, 1.3e3, 2.6e4, 3.95e1, 0.40, 1.11e4, 7.28, 0.78,
        ],
    ),
    (
        30.0,
        [
            7.8e6, 1.8e1, 1.91e5, 1.25e6, 1.25e3, 0.00341, 1.4e4, 0.40, 0.003671, 1.5e1, 0.0068,
            0.06,
        ],
    ),
    (
        60.0,
        [
            8.0e6, 0.307, 1.1e6, 1.5e5, 1.0e3, 0.008, 1.02e4, 0.000289, 0.000114, 0.399, 0.0132,
            0.00192,
        ],
    ),
    (
        90.0,
        [
            7.3e6, 0.034, 1.09e6, 1.18e5, 1.3e3, 0.0053, 1.28e4, 2.69e-5, 0.000197, 0.0444,
            1.55e-5, 0.0011,
        ],
    ),
];

/// The chain of column `col` (0..6: −30, 0, 10, 30, 60, 90 °C) of thesis
/// Table 4.1 ([`TABLE_4_1`]), with `ginf = 0`.
///
/// # Panics
/// If `col >= 6`.
pub fn table_4_1(col: usize) -> Chain {
    assert!(col < TABLE_4_1.len(), "table_4_1: column {col} (0..6)");
    let v = TABLE_4_1[col].1;
    Chain {
        km: v[0],
        cm: v[1],
        kk: v[2..7].to_vec(),
        ck: v[7..12].to_vec(),
        ginf: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::tests::{assert_rel, rel};

    /// Independent reference for Table 4.1: the chain ODE in energy
    /// coordinates w0 = f/√Km, w_k = √Kk u_k is ẇ = −M w + b with M a
    /// symmetric arrowhead matrix, M00 = Km(1/Cm + Σ1/Ck), M0k = √(Km Kk)/Ck,
    /// Mkk = Kk/Ck. Its eigen-decomposition by cyclic Jacobi (relative
    /// accuracy on graded positive definite matrices, Demmel–Veselić) gives
    /// G(t) = Km Σ_j V0j² e^{−λj t} and ramp = v Km Σ_j V0j² (1 − e^{−λj t})/λj.
    #[allow(clippy::needless_range_loop)] // index-symmetric matrix updates
    fn jacobi_reference(c: &Chain) -> Vec<(f64, f64)> {
        let n = c.kk.len() + 1;
        let mut a = vec![vec![0.0; n]; n];
        a[0][0] = c.km * (1.0 / c.cm + c.ck.iter().map(|x| 1.0 / x).sum::<f64>());
        for k in 0..n - 1 {
            let off = (c.km * c.kk[k]).sqrt() / c.ck[k];
            a[0][k + 1] = off;
            a[k + 1][0] = off;
            a[k + 1][k + 1] = c.kk[k] / c.ck[k];
        }
        let mut v = vec![vec![0.0; n]; n];
        for (i, row) in v.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for _sweep in 0..100 {
            let mut rotated = false;
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a[p][q];
                    if apq.abs() <= f64::EPSILON * (a[p][p] * a[q][q]).sqrt() {
                        continue;
                    }
                    rotated = true;
                    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                    let t = if theta.abs() > 1e150 {
                        0.5 / theta
                    } else {
                        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                    };
                    let cs = 1.0 / (t * t + 1.0).sqrt();
                    let sn = t * cs;
                    for r in 0..n {
                        if r == p || r == q {
                            continue;
                        }
                        let (arp, arq) = (a[r][p], a[r][q]);
                        a[r][p] = cs * arp - sn * arq;
                        a[r][q] = sn * arp + cs * arq;
                        a[p][r] = a[r][p];
                        a[q][r] = a[r][q];
                    }
                    // Rutishauser's diagonal updates (keep small entries accurate).
                    a[p][p] -= t * apq;
                    a[q][q] += t * apq;
                    a[p][q] = 0.0;
                    a[q][p] = 0.0;
                    for row in v.iter_mut() {
                        let (vp, vq) = (row[p], row[q]);
                        row[p] = cs * vp - sn * vq;
                        row[q] = sn * vp + cs * vq;
                    }
                }
            }
            if !rotated {
                break;
            }
        }
        let mut out: Vec<(f64, f64)> = (0..n)
            .map(|j| (a[j][j], c.km * v[0][j] * v[0][j]))
            .collect();
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        out
    }

    #[test]
    fn table_4_1_stiff_sets() {
        for (col, &(temp, _)) in TABLE_4_1.iter().enumerate() {
            let c = table_4_1(col);
            c.validate().unwrap();
            let rs = c.relax_spectrum();
            let reference = jacobi_reference(&c);
            assert_eq!(rs.poles.len(), 6, "col {col}");
            let mut worst_pole: f64 = 0.0;
            for (&(p, r), &(l, w)) in rs.poles.iter().zip(&reference) {
                worst_pole = worst_pole.max(rel(p, l));
                // residues of modes carrying < 1e-12 of Km are not compared
                if w > 1e-12 * c.km {
                    assert_rel(r, w, 1e-6, &format!("col {col} residue at rate {p:e}"));
                }
            }
            assert!(worst_pole < 1e-9, "col {col}: pole rel err {worst_pole:e}");
            assert_rel(c.relax(0.0), c.km, 1e-9, &format!("col {col} relax(0)"));
            let mut prev = f64::INFINITY;
            let mut worst_ramp: f64 = 0.0;
            for &t in &[0.0, 1e-6, 1e-3, 1.0] {
                let g = c.relax(t);
                assert!(
                    g.is_finite() && g >= 0.0 && g <= prev,
                    "col {col} G({t}) = {g:e}"
                );
                prev = g;
                let f = c.ramp_force(1.0, t);
                let e: f64 = reference
                    .iter()
                    .map(|&(l, w)| w * (-(-l * t).exp_m1()) / l)
                    .sum();
                let err = (f - e).abs();
                assert!(
                    err <= 1e-6 * e.abs() + 1e-12,
                    "col {col} ramp({t}): {f:e} vs {e:e}"
                );
                worst_ramp = worst_ramp.max(if e != 0.0 { err / e } else { err });
                let ge: f64 = reference.iter().map(|&(l, w)| w * (-l * t).exp()).sum();
                assert!(
                    (g - ge).abs() <= 1e-6 * ge + 1e-12,
                    "col {col} G({t}): {g:e} vs {ge:e}"
                );
            }
            eprintln!(
                "Table 4.1 T={}: rates {:.3e}..{:.3e}, pole rel err {worst_pole:.1e}, ramp rel err {worst_ramp:.1e}",
                temp,
                rs.poles[0].0,
                rs.p_max()
            );
        }
    }
}
