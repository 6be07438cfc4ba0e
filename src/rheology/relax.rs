//! Time domain under an imposed displacement: the relaxation function, its
//! Dirac term, and the force under a constant displacement rate (ramp).
//!
//! All of these are read off one spectrum, the poles and residues of
//! `1/(s Jc(s))`, which is why [`RelaxSpectrum`] exists: build it once for
//! many evaluations. A new response to a displacement history belongs on
//! `RelaxSpectrum` as a sum over its poles, not as a new root search.

use super::chain::{Chain, Norm};
use super::roots::{find_root, Root};

/// The relaxation function of a chain as a spectrum of decaying exponentials:
/// `G(t) = ginf + Σ residue·e^{−rate·t}` for `t > 0`, plus `impulse·δ(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct RelaxSpectrum {
    /// The parallel spring.
    pub ginf: f64,
    /// Weight `c` of the Dirac term `c δ(t)` (0 when there is an instantaneous spring).
    pub impulse: f64,
    /// `(rate ≥ 0, residue > 0)` pairs, sorted by rate.
    pub poles: Vec<(f64, f64)>,
}

impl RelaxSpectrum {
    /// Regular part of the relaxation function at `t` (the value at `0+` for
    /// `t = 0`, 0 for `t < 0`), including `ginf`; the Dirac term is left out.
    pub fn relax(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let mut s = self.ginf;
        for &(p, r) in &self.poles {
            s += if p == 0.0 { r } else { r * (-p * t).exp() };
        }
        s
    }

    /// Force at `t` under a constant displacement rate `v` from rest at
    /// `t = 0`: `v (impulse + ginf t + Σ residue (1 − e^{−rate t})/rate)`
    /// (the value at `0+` for `t = 0`, 0 for `t < 0`).
    pub fn ramp_force(&self, v: f64, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let mut s = self.impulse + if self.ginf > 0.0 { self.ginf * t } else { 0.0 };
        for &(p, r) in &self.poles {
            s += if p == 0.0 {
                r * t
            } else {
                r * (-(-p * t).exp_m1()) / p
            };
        }
        v * s
    }

    /// The fastest rate; `+∞` when there is a Dirac term (no instantaneous spring).
    pub fn p_max(&self) -> f64 {
        if self.impulse > 0.0 {
            return f64::INFINITY;
        }
        self.poles.last().map_or(0.0, |&(p, _)| p)
    }
}

impl Chain {
    /// The relaxation function as a spectrum (poles, residues, Dirac weight, `ginf`).
    pub fn relax_spectrum(&self) -> RelaxSpectrum {
        let n = self.normalize();
        RelaxSpectrum {
            ginf: self.ginf,
            impulse: impulse(&n),
            poles: relax_poles(&n),
        }
    }

    /// Relaxation function `G(t)`: force per unit displacement step at
    /// `t = 0` (the value at `0+` for `t = 0`, 0 for `t < 0`), including
    /// `ginf`. When the chain has no instantaneous spring (`jm = 0`) the true
    /// relaxation function also has a Dirac term `c δ(t)`; this returns the
    /// regular part only, `c` is [`Chain::relax_impulse`].
    pub fn relax(&self, t: f64) -> f64 {
        self.relax_spectrum().relax(t)
    }

    /// Weight `c` of the Dirac term `c δ(t)` of the relaxation function:
    /// `1/(fm + Σ 1/Ck_i)` when the chain has no instantaneous spring, else 0.
    pub fn relax_impulse(&self) -> f64 {
        impulse(&self.normalize())
    }

    /// The `(rate p = −r ≥ 0, residue)` pairs of the chain's relaxation
    /// poles, sorted by rate: `relax(t) = ginf + Σ residue e^{−p t}`
    /// (`ginf` is not among them).
    pub fn poles(&self) -> Vec<(f64, f64)> {
        relax_poles(&self.normalize())
    }

    /// The fastest relaxation rate (largest pole rate); `+∞` when there is no
    /// instantaneous spring. For the 4-parameter Burgers model this is
    /// `p1 = (S + sqrt(S² − 4P))/2` of verification.md §3.3, the rate whose
    /// step-size limit matters for explicit integration.
    pub fn p_max(&self) -> f64 {
        self.relax_spectrum().p_max()
    }

    /// Force under a constant displacement rate `v` from rest at `t = 0`:
    /// `v ∫0^t G(s) ds`, including the Dirac term (`v·relax_impulse()`) and
    /// `ginf`.
    pub fn ramp_force(&self, v: f64, t: f64) -> f64 {
        self.relax_spectrum().ramp_force(v, t)
    }
}

/// Dirac weight of the relaxation function of a normalized chain.
fn impulse(n: &Norm) -> f64 {
    if n.jm > 0.0 {
        return 0.0;
    }
    let s = n.fm + n.kel.iter().map(|e| e.a * e.p).sum::<f64>();
    1.0 / s
}

/// Relaxation poles `(rate, residue)` of a normalized chain, sorted by rate.
fn relax_poles(n: &Norm) -> Vec<(f64, f64)> {
    let (jm, fm) = (n.jm, n.fm);
    let kel = &n.kel;
    if kel.is_empty() {
        return if jm > 0.0 {
            vec![(fm / jm, 1.0 / jm)]
        } else {
            Vec::new()
        };
    }
    // g(−q): positive left of each root, negative right (decreasing in q).
    let f = |r: Root| {
        let q = r.q();
        let mut s = fm - q * jm;
        for e in kel {
            s += e.a * e.p * (q / r.minus(e.p));
        }
        s
    };
    // g'(−q) > 0.
    let dg = |r: Root| {
        let mut s = jm;
        for e in kel {
            let d = r.minus(e.p);
            let x = e.p / d;
            s += e.a * x * x;
        }
        s
    };
    let mut out = Vec::with_capacity(kel.len() + 1);
    let mut push = |r: Root| out.push((r.q(), 1.0 / dg(r)));
    if fm == 0.0 {
        push(Root::at(0.0));
    } else {
        push(find_root(&f, 0.0, kel[0].p));
    }
    for w in kel.windows(2) {
        push(find_root(&f, w[0].p, w[1].p));
    }
    if jm > 0.0 {
        push(find_root(&f, kel[kel.len() - 1].p, f64::INFINITY));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::tests::{assert_rel, boltzmann, gen3};

    /// verification.md §3.3 two-exponential form (p2 = P/p1, the same value
    /// without the cancellation of S − sqrt(...)).
    fn burgers_relax(km: f64, cm: f64, kk: f64, ck: f64, t: f64) -> (f64, f64, f64) {
        let s = km / cm + km / ck + kk / ck;
        let pp = km * kk / (cm * ck);
        let p1 = 0.5 * (s + (s * s - 4.0 * pp).sqrt());
        let p2 = pp / p1;
        let r = kk / ck;
        let f = km / (p1 - p2) * ((p1 - r) * (-p1 * t).exp() - (p2 - r) * (-p2 * t).exp());
        (f, p1, p2)
    }

    #[test]
    fn burgers_four_parameter_closed_forms() {
        let (km, cm, kk, ck) = (1e6, 1e4, 5e5, 2e3);
        let c = Chain::burgers(km, cm, kk, ck).unwrap();
        // f(0+) = Km
        assert_rel(c.relax(0.0), km, 1e-13, "relax(0)");
        for &t in &[0.0, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3] {
            let (f, _, _) = burgers_relax(km, cm, kk, ck, t);
            assert_rel(c.relax(t), f, 1e-12, &format!("relax({t})"));
            let j = 1.0 / km + t / cm + (1.0 / kk) * (1.0 - (-kk * t / ck).exp());
            assert_rel(c.creep(t), j, 1e-13, &format!("creep({t})"));
        }
        let (_, p1, p2) = burgers_relax(km, cm, kk, ck, 0.0);
        let poles = c.poles();
        assert_eq!(poles.len(), 2);
        assert_rel(poles[0].0, p2, 1e-14, "p2");
        assert_rel(poles[1].0, p1, 1e-14, "p1");
        assert_rel(c.p_max(), p1, 1e-14, "p_max");
        assert_eq!(c.relax_impulse(), 0.0);
        // f(∞) = 0: the Maxwell dashpot relaxes fully.
        assert!(c.relax(10.0) < 1e-100);
    }

    /// RK4 of the chain ODE under a constant displacement rate `v`:
    /// state (f, u_k1..u_kn), ḟ = Km (v − f/Cm − Σ u̇_k), u̇_k = (f − Kk u_k)/Ck.
    fn rk4_ramp(c: &Chain, v: f64, t_end: f64, steps: usize) -> f64 {
        let n = c.kk.len();
        let rhs = |x: &[f64], d: &mut [f64]| {
            let f = x[0];
            let mut sum = f / c.cm;
            for k in 0..n {
                let du = (f - c.kk[k] * x[k + 1]) / c.ck[k];
                d[k + 1] = du;
                sum += du;
            }
            d[0] = c.km * (v - sum);
        };
        let h = t_end / steps as f64;
        let m = n + 1;
        let mut x = vec![0.0; m];
        let (mut k1, mut k2, mut k3, mut k4, mut y) = (
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
        );
        for _ in 0..steps {
            rhs(&x, &mut k1);
            for i in 0..m {
                y[i] = x[i] + 0.5 * h * k1[i];
            }
            rhs(&y, &mut k2);
            for i in 0..m {
                y[i] = x[i] + 0.5 * h * k2[i];
            }
            rhs(&y, &mut k3);
            for i in 0..m {
                y[i] = x[i] + h * k3[i];
            }
            rhs(&y, &mut k4);
            for i in 0..m {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x[0]
    }

    #[test]
    fn generalized_ramp_matches_rk4_and_boltzmann() {
        let c = gen3();
        assert_eq!(c.poles().len(), 4);
        for &t in &[0.01f64, 0.1, 0.5, 1.0, 2.0] {
            let steps = (t / 1e-5).round() as usize;
            let r = rk4_ramp(&c, 0.7, t, steps);
            assert_rel(c.ramp_force(0.7, t), r, 1e-8, &format!("ramp({t})"));
        }
        // Boltzmann: ∫0^t G(t−τ) J(τ) dτ = t (Laplace: Ĝ Ĵ = 1/s²).
        for &t in &[0.05, 0.5, 2.0] {
            assert_rel(boltzmann(&c, t, 4000), t, 1e-9, &format!("boltzmann({t})"));
        }
    }
}
