//! Frequency domain: complex compliance, complex modulus, and the steady
//! response to a sine.
//!
//! These evaluate `Jc(iω)` directly on the normalized chain and need no
//! roots, so they are cheap per call. A new series element reaches them
//! through `Chain::normalize` alone; a new parallel branch adds to the
//! modulus next to `ginf`.

use super::chain::Chain;

impl Chain {
    /// Complex compliance `J*(ω) = J' − i J''` of the chain alone (without
    /// `ginf`): returns `(J', J'')`. `ω` in radians per unit time; at `ω = 0`
    /// `J''` is `+∞` when the chain flows.
    pub fn compliance(&self, omega: f64) -> (f64, f64) {
        let n = self.normalize();
        let mut j1 = n.jm;
        let mut j2 = if n.fm > 0.0 { n.fm / omega } else { 0.0 };
        for e in &n.kel {
            let x = omega / e.p;
            let d = 1.0 + x * x;
            j1 += e.a / d;
            j2 += e.a * x / d;
        }
        (j1, j2)
    }

    /// Complex modulus `G*(ω) = 1/J*(ω) + ginf = G' + i G''` of the complete
    /// element: returns `(G', G'')`.
    pub fn modulus(&self, omega: f64) -> (f64, f64) {
        let (a, b) = self.compliance(omega);
        // 1/(a − ib) = (a + ib)/(a² + b²), scaled against overflow.
        let m = a.abs().max(b.abs());
        let (g1, g2) = if m.is_infinite() {
            (0.0, 0.0)
        } else if m == 0.0 {
            (f64::INFINITY, 0.0)
        } else {
            let (x, y) = (a / m, b / m);
            let d = m * (x * x + y * y);
            (x / d, y / d)
        };
        (g1 + self.ginf, g2)
    }

    /// Steady periodic force for the displacement `u0 sin ωt`:
    /// `u0 (G' sin ωt + G'' cos ωt)`.
    pub fn sine_steady(&self, u0: f64, omega: f64, t: f64) -> f64 {
        let (g1, g2) = self.modulus(omega);
        let (s, c) = (omega * t).sin_cos();
        u0 * (g1 * s + g2 * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::tests::{assert_rel, gen3};

    #[test]
    fn compliance_times_modulus_is_one() {
        let c = gen3();
        for &w in &[1e-3, 0.1, 1.0, 7.0, 100.0, 1e5] {
            let (j1, j2) = c.compliance(w);
            let (g1, g2) = c.modulus(w);
            // (J' − iJ'')(G' + iG'') = 1
            let re = j1 * g1 + j2 * g2;
            let im = j1 * g2 - j2 * g1;
            assert!(
                (re - 1.0).abs() < 1e-14 && im.abs() < 1e-14,
                "w={w}: {re} {im}"
            );
            // thesis eqs. 26–27 term by term
            let mut e1 = 1.0 / c.km;
            let mut e2 = 1.0 / (w * c.cm);
            for i in 0..3 {
                let d = c.kk[i] * c.kk[i] + w * w * c.ck[i] * c.ck[i];
                e1 += c.kk[i] / d;
                e2 += w * c.ck[i] / d;
            }
            assert_rel(j1, e1, 1e-14, "J'");
            assert_rel(j2, e2, 1e-14, "J''");
        }
        // Maxwell alone: tan δ = J''/J' = Km/(ω Cm); modulus closed form.
        let m = Chain::new(3e4, 1.5e2, vec![], vec![], 0.0).unwrap();
        for &w in &[0.01, 1.0, 200.0, 1e4] {
            let (j1, j2) = m.compliance(w);
            assert_rel(j2 / j1, 3e4 / (w * 1.5e2), 1e-15, "tan delta");
            let wt = w * 1.5e2 / 3e4;
            let (g1, g2) = m.modulus(w);
            assert_rel(g1, 3e4 * wt * wt / (1.0 + wt * wt), 1e-14, "G'");
            assert_rel(g2, 3e4 * wt / (1.0 + wt * wt), 1e-14, "G''");
            let t = 0.37;
            let f = m.sine_steady(2.0, w, t);
            let e = 2.0 * (g1 * (w * t).sin() + g2 * (w * t).cos());
            assert_rel(f, e, 1e-15, "sine_steady");
        }
        // ginf adds to G' only.
        let mut g = gen3();
        g.ginf = 123.0;
        let (a1, a2) = g.modulus(3.0);
        let (b1, b2) = gen3().modulus(3.0);
        assert_rel(a1, b1 + 123.0, 1e-15, "G' + ginf");
        assert_eq!(a2, b2);
        // ω = 0 with flow: the static modulus is ginf.
        assert_eq!(g.modulus(0.0), (123.0, 0.0));
    }
}
