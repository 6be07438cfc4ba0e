//! Helpers shared by the tests of the submodules, and the one test that
//! belongs to no single submodule.
//!
//! The random-chain test compares both spectra with Laplace transforms
//! computed straight from the raw parameters, so it checks normalization,
//! the two root analyses and the root finder together. Add a helper here
//! only when the tests of two submodules need it; a test of one submodule
//! goes next to its code.

use super::Chain;

pub(super) fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

pub(super) fn assert_rel(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        rel(a, b) <= tol,
        "{what}: {a:e} vs {b:e} (rel {:e} > {tol:e})",
        rel(a, b)
    );
}

/// ∫0^t G(t−τ) J(τ) dτ by composite 5-point Gauss–Legendre.
pub(super) fn boltzmann(c: &Chain, t: f64, panels: usize) -> f64 {
    let rs = c.relax_spectrum();
    let cs = c.creep_spectrum();
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let h = t / panels as f64;
    let mut s = 0.0;
    for i in 0..panels {
        let a = i as f64 * h;
        for k in 0..5 {
            let tau = a + 0.5 * h * (X[k] + 1.0);
            s += 0.5 * h * W[k] * rs.relax(t - tau) * cs.creep(tau);
        }
    }
    // Dirac term: c δ(t−τ) J(τ) → c J(t).
    s + rs.impulse * cs.creep(t)
}

pub(super) fn gen3() -> Chain {
    Chain::new(2e3, 50.0, vec![1e3, 5e2, 3e3], vec![2e3, 50.0, 1.5e4], 0.0).unwrap()
}

/// Operational compliance straight from the raw parameters (zero
/// convention by the formula itself: 1/(kk + s ck) is 1/kk for ck = 0 and
/// 1/(s ck) for kk = 0), independent of the normalization.
fn jc_raw(c: &Chain, s: f64) -> f64 {
    let mut j = 0.0;
    if c.km > 0.0 {
        j += 1.0 / c.km;
    }
    if c.cm > 0.0 {
        j += 1.0 / (s * c.cm);
    }
    for (&k, &d) in c.kk.iter().zip(&c.ck) {
        if k > 0.0 || d > 0.0 {
            j += 1.0 / (k + s * d);
        }
    }
    j
}

#[test]
fn random_chains_match_laplace_transforms() {
    // The spectra must be the exact inverse transforms: for real s > 0,
    // ∫ e^{-st} G = c + ginf/s + Σ res/(s + p) = 1/(s Jc(s)) + ginf/s and
    // ∫ e^{-st} J = j0/s + flow/s² + Σ w q/(s (s + q)) = 1/(s (1/Jc + ginf)).
    // Parameters 10^U(-40, 40) (10% zeros), 0..6 Kelvins, ginf in a third.
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut worst_g, mut worst_j, mut tested) = (0.0f64, 0.0f64, 0);
    for it in 0..3000 {
        let mut v = || {
            if rnd() < 0.1 {
                0.0
            } else {
                10f64.powf((rnd() - 0.5) * 80.0)
            }
        };
        let n = it % 7;
        let (km, cm) = (v(), v());
        let ginf = if it % 3 == 0 { v() } else { 0.0 };
        let kk: Vec<f64> = (0..n).map(|_| v()).collect();
        let ck: Vec<f64> = (0..n).map(|_| v()).collect();
        let Ok(c) = Chain::new(km, cm, kk, ck, ginf) else {
            continue;
        };
        tested += 1;
        let rs = c.relax_spectrum();
        let cs = c.creep_spectrum();
        for &s in &[1e-6, 1e-2, 1.0, 1e3, 1e7] {
            let jc = jc_raw(&c, s);
            let g_ref = 1.0 / (s * jc);
            let g = rs.impulse + rs.poles.iter().map(|&(p, r)| r / (s + p)).sum::<f64>();
            worst_g = worst_g.max(rel(g, g_ref));
            let j_ref = 1.0 / (s * (1.0 / jc + ginf));
            let j = cs.j0 / s
                + cs.flow / (s * s)
                + cs.terms
                    .iter()
                    .map(|&(q, w)| w * q / (s * (s + q)))
                    .sum::<f64>();
            worst_j = worst_j.max(rel(j, j_ref));
            assert!(
                rel(g, g_ref) < 1e-12 && rel(j, j_ref) < 1e-12,
                "s={s}: G^ {g:e} vs {g_ref:e}, J^ {j:e} vs {j_ref:e}: {c:?}"
            );
        }
        // Initial values: G(0+) = 1/J(0+) + ginf with an instantaneous spring.
        if rs.impulse == 0.0 {
            assert_rel(c.relax(0.0), 1.0 / jc_raw(&c, 1e300) + ginf, 1e-12, "G(0+)");
        }
    }
    assert!(tested > 2500, "only {tested} valid chains");
    eprintln!("random chains: {tested}, worst G^ rel err {worst_g:.1e}, J^ {worst_j:.1e}");
}
