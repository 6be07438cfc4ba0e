//! Time domain under an imposed force: the creep compliance.
//!
//! Without `ginf` the creep spectrum is the normalized chain itself; with
//! `ginf` its rates are the roots of `1 + ginf Jc(s) = 0`, a root analysis of
//! its own (see the `rheology` overview), which is why creep is apart from
//! relaxation. A new response to a force history belongs on
//! [`CreepSpectrum`].

use super::chain::Chain;
use super::roots::{find_root, Root};

/// The creep compliance of a chain as a spectrum:
/// `J(t) = j0 + flow·t + Σ weight·(1 − e^{−rate·t})` for `t ≥ 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct CreepSpectrum {
    /// Instantaneous compliance `J(0+)`.
    pub j0: f64,
    /// Steady flow rate per unit force (0 with `ginf > 0` or without dashpot flow).
    pub flow: f64,
    /// `(rate > 0, weight > 0)` pairs, sorted by rate.
    pub terms: Vec<(f64, f64)>,
}

impl CreepSpectrum {
    /// Creep compliance at `t` (`J(0+)` for `t = 0`, 0 for `t < 0`).
    pub fn creep(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let mut s = self.j0 + if self.flow > 0.0 { self.flow * t } else { 0.0 };
        for &(p, w) in &self.terms {
            s += w * (-(-p * t).exp_m1());
        }
        s
    }

    /// Long-time limit `J(∞)` (`+∞` with flow).
    pub fn creep_limit(&self) -> f64 {
        if self.flow > 0.0 {
            return f64::INFINITY;
        }
        self.j0 + self.terms.iter().map(|&(_, w)| w).sum::<f64>()
    }
}

impl Chain {
    /// The creep compliance as a spectrum (see the module documentation).
    pub fn creep_spectrum(&self) -> CreepSpectrum {
        let n = self.normalize();
        let g = self.ginf;
        if g <= 0.0 {
            return CreepSpectrum {
                j0: n.jm,
                flow: n.fm,
                terms: n.kel.iter().map(|e| (e.p, e.a)).collect(),
            };
        }
        let (jm, fm) = (n.jm, n.fm);
        let kel = &n.kel;
        let j0 = jm / (1.0 + g * jm);
        // −(1 + g Jc(−q)): positive left of each root, negative right.
        let f = |r: Root| {
            let mut s = jm - fm / r.q();
            for e in kel {
                s -= e.a * (e.p / r.minus(e.p));
            }
            -(1.0 + g * s)
        };
        // −dJc/ds at s = −q (> 0).
        let dd = |r: Root| {
            let q = r.q();
            let mut s = fm / q / q;
            for e in kel {
                let d = r.minus(e.p);
                s += (e.a / d) * (e.p / d);
            }
            s
        };
        let mut roots = Vec::new();
        if kel.is_empty() {
            if fm > 0.0 {
                roots.push(Root::at(g * fm / (1.0 + g * jm)));
            }
        } else {
            if fm > 0.0 {
                roots.push(find_root(&f, 0.0, kel[0].p));
            }
            for w in kel.windows(2) {
                roots.push(find_root(&f, w[0].p, w[1].p));
            }
            roots.push(find_root(&f, kel[kel.len() - 1].p, f64::INFINITY));
        }
        let terms = roots
            .into_iter()
            .map(|r| (r.q(), (1.0 / g) / (g * r.q() * dd(r))))
            .collect();
        CreepSpectrum {
            j0,
            flow: 0.0,
            terms,
        }
    }

    /// Creep compliance `J(t)`: displacement per unit force step applied at
    /// `t = 0` (the value at `0+` for `t = 0`, 0 for `t < 0`). Without `ginf`,
    /// `J(t) = 1/Km + t/Cm + Σ (1/Kk_i)(1 − e^{−Kk_i t/Ck_i})` with the zero
    /// convention; with `ginf > 0` from the poles of `1/(s E(s))`.
    pub fn creep(&self, t: f64) -> f64 {
        self.creep_spectrum().creep(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::tests::{assert_rel, boltzmann, gen3};

    #[test]
    fn ginf_creep_and_laplace_identity() {
        // Zener (Maxwell ∥ ginf): J = 1/g − (1/g − 1/(km+g)) e^{−t/τc},
        // τc = cm (km + g)/(km g).
        let (km, cm, g) = (3e3, 60.0, 500.0);
        let z = Chain::new(km, cm, vec![], vec![], g).unwrap();
        let tc = cm * (km + g) / (km * g);
        for &t in &[0.0, 0.01, 0.1, 0.5, 2.0] {
            let e = 1.0 / g - (1.0 / g - 1.0 / (km + g)) * (-t / tc).exp();
            assert_rel(z.creep(t), e, 1e-13, "Zener creep");
        }
        // Generalized chain with ginf, with flow: J(∞) = 1/ginf.
        let mut c = gen3();
        c.ginf = 300.0;
        let cs = c.creep_spectrum();
        assert_eq!(cs.terms.len(), 4);
        assert_rel(cs.creep_limit(), 1.0 / 300.0, 1e-13, "J(inf) with flow");
        assert_rel(c.creep(1e4), 1.0 / 300.0, 1e-13, "creep(1e4)");
        assert_rel(
            c.creep(0.0),
            (1.0 / 2e3) / (1.0 + 300.0 / 2e3),
            1e-15,
            "J(0)",
        );
        for &t in &[0.05, 0.5, 3.0] {
            assert_rel(
                boltzmann(&c, t, 6000),
                t,
                1e-9,
                &format!("ginf boltzmann({t})"),
            );
        }
        // Without flow (cm = 0): J(∞) = 1/(1/J0 + ginf), J0 = jm + Σ 1/Kk.
        let mut s = gen3();
        s.cm = 0.0;
        s.ginf = 300.0;
        let j0 = 1.0 / 2e3 + 1.0 / 1e3 + 1.0 / 5e2 + 1.0 / 3e3;
        assert_eq!(s.creep_spectrum().terms.len(), 3);
        assert_rel(
            s.creep(1e4),
            1.0 / (1.0 / j0 + 300.0),
            1e-13,
            "J(inf) no flow",
        );
        assert_rel(s.relax(1e4), 1.0 / j0 + 300.0, 1e-13, "G(inf) no flow");
        for &t in &[0.05, 0.5, 3.0] {
            assert_rel(
                boltzmann(&s, t, 6000),
                t,
                1e-9,
                &format!("no-flow boltzmann({t})"),
            );
        }
        // No instantaneous spring (Dirac term) with ginf: still consistent.
        let mut d = gen3();
        d.km = 0.0;
        d.ginf = 300.0;
        assert!(d.relax_impulse() > 0.0);
        assert_eq!(d.creep(0.0), 0.0);
        for &t in &[0.05, 0.5, 3.0] {
            assert_rel(
                boltzmann(&d, t, 6000),
                t,
                1e-9,
                &format!("dirac boltzmann({t})"),
            );
        }
    }
}
