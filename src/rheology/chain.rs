//! The chain itself: its parameters, their validation, and the normalized
//! form that every closed form works on.
//!
//! Normalization is the single place where the zero-value convention and the
//! merging of equal rates are applied, so the formulas of the other
//! submodules only ever see one instantaneous compliance, one fluidity and
//! Kelvins with distinct finite rates. A new kind of series element needs a
//! rule in `Chain::normalize` (and a check in `Chain::validate`).

/// Relative tolerance under which two Kelvin rates `p = K/C` count as equal,
/// so that the two elements are merged into one (exact for equal `τ`).
pub const MERGE_RTOL: f64 = 1e-14;

/// A generalized Burgers chain: Maxwell (`km` in series with `cm`) in series
/// with Kelvin–Voigt elements (`kk[i]` parallel to `ck[i]`), with an optional
/// spring `ginf` parallel to the whole chain. Zero means absent (see the
/// module documentation). Build it with [`Chain::new`] to have it validated;
/// the methods never panic, but on an invalid chain they return meaningless
/// (possibly non-finite) numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Maxwell spring (0 = rigid).
    pub km: f64,
    /// Maxwell dashpot (0 = rigid, no flow).
    pub cm: f64,
    /// Kelvin springs (0 = none: the Kelvin is a plain dashpot).
    pub kk: Vec<f64>,
    /// Kelvin dashpots (0 = none: the Kelvin is a plain spring).
    pub ck: Vec<f64>,
    /// Spring in parallel with the whole chain (0 = none).
    pub ginf: f64,
}

/// A Kelvin element of a normalized chain: compliance `a = 1/K`, rate `p = K/C`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Kel {
    pub(super) a: f64,
    pub(super) p: f64,
}

/// A normalized chain (see the module documentation).
#[derive(Debug, Clone)]
pub(super) struct Norm {
    /// Instantaneous compliance.
    pub(super) jm: f64,
    /// Flow fluidity (1/viscosity).
    pub(super) fm: f64,
    /// Kelvin elements with distinct rates, sorted by rate.
    pub(super) kel: Vec<Kel>,
}

/// Nonzero parameters must lie within this factor of 1 (products of rates
/// and residues overflow a double beyond it).
pub const PARAM_RANGE: f64 = 1e100;

/// Checks one parameter: finite and `>= 0`.
fn check(name: &str, v: f64, zero: &str) -> Result<(), String> {
    if v.is_finite() && v > 0.0 && !(1.0 / PARAM_RANGE..=PARAM_RANGE).contains(&v) {
        return Err(format!(
            "{name} = {v:e} is outside the supported range [1e-100, 1e100] (or 0 = {zero})"
        ));
    }
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!(
            "{name} must be a finite number >= 0 (0 = {zero}), got {v:?}"
        ))
    }
}

impl Chain {
    /// A validated chain (see [`Chain::validate`] for the errors).
    pub fn new(km: f64, cm: f64, kk: Vec<f64>, ck: Vec<f64>, ginf: f64) -> Result<Chain, String> {
        let c = Chain {
            km,
            cm,
            kk,
            ck,
            ginf,
        };
        c.validate()?;
        Ok(c)
    }

    /// The 4-parameter Burgers model (one Kelvin element), validated.
    pub fn burgers(km: f64, cm: f64, kk: f64, ck: f64) -> Result<Chain, String> {
        Chain::new(km, cm, vec![kk], vec![ck], 0.0)
    }

    /// Checks the parameters: every value finite and `>= 0` (error names
    /// `km`, `cm`, `kk[i]`, `ck[i]` or `ginf`), `kk` and `ck` of equal length
    /// (error names both lengths), and the chain not rigid (some compliance).
    pub fn validate(&self) -> Result<(), String> {
        check("km", self.km, "rigid spring")?;
        check("cm", self.cm, "rigid dashpot, no flow")?;
        if self.kk.len() != self.ck.len() {
            return Err(format!(
                "kk and ck must have the same length (kk has {}, ck has {})",
                self.kk.len(),
                self.ck.len()
            ));
        }
        for (i, &v) in self.kk.iter().enumerate() {
            check(&format!("kk[{i}]"), v, "no spring: plain dashpot")?;
        }
        for (i, &v) in self.ck.iter().enumerate() {
            check(&format!("ck[{i}]"), v, "no dashpot: plain spring")?;
        }
        check("ginf", self.ginf, "none")?;
        let n = self.normalize();
        if n.jm == 0.0 && n.fm == 0.0 && n.kel.is_empty() {
            return Err(
                "the chain is rigid: km, cm, kk and ck are all 0 (absent), so it has \
                        no compliance at all; give at least one nonzero km, cm, kk or ck"
                    .into(),
            );
        }
        if !(n.jm.is_finite() && n.fm.is_finite()) {
            return Err("km, cm, kk or ck too small: its reciprocal overflows".into());
        }
        Ok(())
    }

    /// The normalized chain (zero convention applied, equal rates merged).
    pub(super) fn normalize(&self) -> Norm {
        let mut jm = if self.km > 0.0 { 1.0 / self.km } else { 0.0 };
        let mut fm = if self.cm > 0.0 { 1.0 / self.cm } else { 0.0 };
        let mut raw: Vec<Kel> = Vec::new();
        for (&k, &c) in self.kk.iter().zip(&self.ck) {
            let (hk, hc) = (k > 0.0, c > 0.0);
            match (hk, hc) {
                (false, false) => {}
                (true, false) => jm += 1.0 / k,
                (false, true) => fm += 1.0 / c,
                (true, true) => {
                    let p = k / c;
                    if p.is_infinite() {
                        jm += 1.0 / k;
                    } else if p == 0.0 {
                        fm += 1.0 / c;
                    } else {
                        raw.push(Kel { a: 1.0 / k, p });
                    }
                }
            }
        }
        raw.sort_by(|x, y| x.p.total_cmp(&y.p));
        let mut kel: Vec<Kel> = Vec::with_capacity(raw.len());
        for e in raw {
            match kel.last_mut() {
                Some(last) if e.p - last.p <= MERGE_RTOL * e.p => last.a += e.a,
                _ => kel.push(e),
            }
        }
        Norm { jm, fm, kel }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::tests::assert_rel;

    #[test]
    fn zero_value_limits() {
        let (km, cm, kk) = (1e6, 1e4, 5e5);
        // ck = 0: the Kelvin is a spring in series → Maxwell with Ks = Km Kk/(Km+Kk).
        let b = Chain::burgers(km, cm, kk, 0.0).unwrap();
        let ks = km * kk / (km + kk);
        for &t in &[0.0, 1e-3, 1e-2, 0.1] {
            assert_rel(b.relax(t), ks * (-ks * t / cm).exp(), 1e-14, "ck=0 relax");
            assert_rel(b.creep(t), 1.0 / ks + t / cm, 1e-14, "ck=0 creep");
        }
        assert_rel(b.p_max(), ks / cm, 1e-15, "ck=0 p_max");
        // ... and Ck → 0 tends to it (relax at t ≫ Ck/Kk).
        let b2 = Chain::burgers(km, cm, kk, 1e-9).unwrap();
        assert_rel(b2.relax(1e-3), b.relax(1e-3), 1e-9, "ck→0");
        // cm = 0: standard linear solid G = Ge + (Km − Ge) e^{−t (Km+Kk)/Ck}.
        let ck = 2e3;
        let s = Chain::burgers(km, 0.0, kk, ck).unwrap();
        let ge = 1.0 / (1.0 / km + 1.0 / kk);
        for &t in &[0.0, 1e-4, 1e-3, 1e-2] {
            let e = ge + (km - ge) * (-t * (km + kk) / ck).exp();
            assert_rel(s.relax(t), e, 1e-13, "SLS relax");
        }
        assert_rel(s.relax(1e3), ge, 1e-15, "SLS equilibrium");
        assert_eq!(s.poles()[0].0, 0.0);
        // Pure Kelvin (km = cm = 0).
        let (k, c) = (4e3, 2e2);
        let kv = Chain::new(0.0, 0.0, vec![k], vec![c], 0.0).unwrap();
        for &t in &[0.0, 0.01, 0.05, 0.2, 1.0] {
            assert_rel(
                kv.creep(t),
                (1.0 - (-k * t / c).exp()) / k,
                1e-14,
                "Kelvin creep",
            );
            assert_rel(kv.relax(t), k, 1e-15, "Kelvin relax");
            assert_rel(
                kv.ramp_force(2.0, t),
                2.0 * (c + k * t),
                1e-15,
                "Kelvin ramp",
            );
        }
        assert_rel(kv.relax_impulse(), c, 1e-15, "Kelvin impulse");
        assert_eq!(kv.p_max(), f64::INFINITY);
        // kk = 0 Kelvin is a plain dashpot: km + that = Maxwell.
        let md = Chain::new(km, 0.0, vec![0.0, 0.0], vec![cm, 0.0], 0.0).unwrap();
        assert_rel(
            md.relax(1e-3),
            km * (-km * 1e-3 / cm).exp(),
            1e-14,
            "kk=0 dashpot",
        );
        // Equal τ Kelvins merge exactly into one: K = K1K2/(K1+K2).
        let two = Chain::new(km, cm, vec![kk, 2.0 * kk], vec![ck, 2.0 * ck], 0.0).unwrap();
        let k12 = kk * 2.0 * kk / (3.0 * kk);
        let one = Chain::burgers(km, cm, k12, k12 * ck / kk).unwrap();
        assert_eq!(two.poles().len(), 2);
        for &t in &[0.0, 1e-3, 1e-2] {
            assert_rel(two.relax(t), one.relax(t), 1e-14, "merged");
        }
        // Nearly equal τ (1e-9 apart) is not merged and stays close.
        let near = Chain::new(
            km,
            cm,
            vec![kk, 2.0 * kk],
            vec![ck, 2.0 * ck * (1.0 + 1e-9)],
            0.0,
        )
        .unwrap();
        assert_eq!(near.poles().len(), 3);
        for &t in &[0.0, 1e-3, 1e-2] {
            assert_rel(near.relax(t), one.relax(t), 1e-8, "nearly merged");
        }
        // A plain dashpot alone: relaxation is the Dirac term only.
        let d = Chain::new(0.0, 7.0, vec![], vec![], 0.0).unwrap();
        assert_eq!(d.relax(1.0), 0.0);
        assert_rel(d.relax_impulse(), 7.0, 1e-15, "dashpot impulse");
        assert_rel(d.ramp_force(2.0, 5.0), 14.0, 1e-15, "dashpot ramp");
    }

    #[test]
    fn bad_parameters_are_errors() {
        let e = Chain::new(-1.0, 1.0, vec![], vec![], 0.0).unwrap_err();
        assert!(e.contains("km") && e.contains("-1"), "{e}");
        let e = Chain::new(1.0, f64::NAN, vec![], vec![], 0.0).unwrap_err();
        assert!(e.starts_with("cm"), "{e}");
        let e = Chain::new(1.0, 1.0, vec![1.0, -2.0], vec![1.0, 1.0], 0.0).unwrap_err();
        assert!(e.starts_with("kk[1]"), "{e}");
        let e = Chain::new(1.0, 1.0, vec![1.0], vec![f64::INFINITY], 0.0).unwrap_err();
        assert!(e.starts_with("ck[0]"), "{e}");
        let e = Chain::new(1.0, 1.0, vec![], vec![], -3.0).unwrap_err();
        assert!(e.starts_with("ginf"), "{e}");
        let e = Chain::new(1.0, 1.0, vec![1.0, 2.0, 3.0], vec![1.0, 2.0], 0.0).unwrap_err();
        assert!(e.contains("kk has 3") && e.contains("ck has 2"), "{e}");
        let e = Chain::new(0.0, 0.0, vec![0.0], vec![0.0], 5.0).unwrap_err();
        assert!(e.contains("rigid") && e.contains("km"), "{e}");
        assert!(Chain::new(0.0, 0.0, vec![], vec![], 0.0).is_err());
        // The smallest valid chains.
        assert!(Chain::new(0.0, 0.0, vec![0.0], vec![1.0], 0.0).is_ok());
        assert!(Chain::new(1.0, 0.0, vec![], vec![], 0.0).is_ok());
    }
}
