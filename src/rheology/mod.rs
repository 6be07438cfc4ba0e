//! Closed forms of a generalized Burgers chain: complex compliance and
//! modulus, creep compliance, relaxation function, ramp and steady sine
//! responses.
//!
//! These are the answers the Burgers contact models and the `rheo` script
//! object are checked against, and what a user fits laboratory data with.
//! Units are whatever the caller uses: force per displacement for a contact,
//! stress per strain for a material.
//!
//! # The element
//!
//! A [`Chain`] is a Maxwell element (spring `km` in series with dashpot `cm`)
//! in series with `n` Kelvin–Voigt elements (spring `kk[i]` parallel to dashpot
//! `ck[i]`), optionally with a spring `ginf` in parallel with the whole chain
//! (a rubbery / equilibrium modulus; 0 = none). With `n = 1` and `ginf = 0` it
//! is the 4-parameter Burgers model of Itasca's contact model
//! (docs.itascacg.com/itasca900/common/contactmodel/burger/doc/manual/cmburger.html);
//! with `n = 5` it is the generalized Burgers model of the thesis
//! (E. K. Gbadam, *Characterization and numerical simulation of the
//! microstructural and micromechanical viscoelastic behavior of oil sands
//! using the discrete element method*, PhD dissertation, Missouri S&T;
//! section 3.1.2, eqs. 18–30, parameters in its Table 4.1, see [`TABLE_4_1`]).
//!
//! # Zero-value convention (exact)
//!
//! A zero value means the element is **absent**:
//!
//! * `km = 0`: the Maxwell spring is rigid (compliance 0);
//! * `cm = 0`: the Maxwell dashpot is rigid (no flow);
//! * a Kelvin with `ck = 0` is a plain spring `kk` (in series);
//! * a Kelvin with `kk = 0` is a plain dashpot `ck` (in series);
//! * a Kelvin with both 0 is removed;
//! * `ginf = 0`: no parallel spring.
//!
//! Negative or non-finite values are errors, so is a chain with no compliance
//! at all (everything rigid) and `kk`, `ck` of unequal length
//! ([`Chain::new`], [`Chain::validate`]).
//!
//! Internally the chain is first *normalized*: plain Kelvin springs join the
//! instantaneous compliance `jm = 1/km + Σ 1/kk_i`, plain Kelvin dashpots the
//! flow fluidity `fm = 1/cm + Σ 1/ck_i`, and Kelvin elements with equal
//! relaxation times `τ = C/K` (bitwise, or to [`MERGE_RTOL`] relative) are
//! merged: two such Kelvins in series are exactly one Kelvin with
//! `K = K1 K2/(K1 + K2)` and the same `τ`. Each remaining Kelvin is kept as its
//! compliance `a = 1/K` and rate `p = K/C`.
//!
//! # Formulas
//!
//! Operational (Laplace-domain) compliance of the chain alone:
//! `Jc(s) = jm + fm/s + Σ a_i p_i/(p_i + s)`
//! (i.e. `1/Km + 1/(s Cm) + Σ 1/(Kk_i + s Ck_i)`).
//!
//! * **Complex compliance** (verification.md §3.4; thesis eqs. 25–27; the
//!   thesis eq. 24 *as printed* puts the sum inside the last denominator, its
//!   eqs. 26–27 are right): `J* = Jc(iω) = J' − i J''` with
//!   `J' = jm + Σ a_i/(1 + (ω/p_i)²)`,
//!   `J'' = fm/ω + Σ a_i (ω/p_i)/(1 + (ω/p_i)²)`.
//!   Phase angle `δ = atan(J''/J')` (thesis eq. 29), `|E*| = 1/|J*|` (eq. 30).
//! * **Complex modulus** of the complete element: `G* = 1/J* + ginf = G' + i G''`;
//!   under `u = u0 sin ωt` the steady force is `u0 (G' sin ωt + G'' cos ωt)`.
//! * **Creep** (verification.md §3.2), `ginf = 0`:
//!   `J(t) = jm + fm t + Σ a_i (1 − e^{−p_i t})`.
//!   With `ginf > 0` the creep transform is `1/(s E(s))`,
//!   `E(s) = 1/Jc(s) + ginf`; its poles are `s = 0` and the roots of
//!   `1 + ginf Jc(s) = 0`, all real and negative, one in every interval between
//!   consecutive poles of `Jc` (at `0` when `fm > 0` and at `−p_i`) and one
//!   beyond the fastest. With `s = −q` for a root,
//!   `J(t) = j0 + Σ w (1 − e^{−q t})`, `j0 = jm/(1 + ginf jm)`,
//!   `w = 1/(ginf² q D(q))`, `D(q) = fm/q² + Σ a_i p_i/(p_i − q)²`
//!   (every term positive: no cancellation).
//! * **Relaxation** (verification.md §3.3, generalized): the transform of the
//!   relaxation function is `1/(s Jc(s)) = 1/g(s)` (plus `ginf/s`), with
//!   `g(s) = s jm + fm + Σ a_i p_i s/(p_i + s)`, increasing between its poles
//!   `−p_i`; so it has exactly one real root in each interval between poles,
//!   one in `[−p_min, 0]` (at 0 exactly when `fm = 0`) and, when `jm > 0`, one
//!   below the fastest pole: `n + 1` roots when `jm > 0`, `n` when `jm = 0`.
//!   With `g'(s) = jm + Σ a_i p_i²/(p_i + s)² > 0`,
//!   `G(t) = ginf + Σ_r e^{r t}/g'(r)` (all residues positive, so `G` is
//!   completely monotone). For the 4-parameter Burgers model the two rates
//!   are `p1,2 = (S ± sqrt(S² − 4P))/2` of verification.md §3.3 and the sum is
//!   its two-exponential closed form. When `jm = 0` there is no instantaneous
//!   spring and the true relaxation function has, besides this regular part,
//!   a Dirac term `c δ(t)` with `c = lim_{s→∞} 1/g(s) = 1/(fm + Σ 1/Ck_i)`
//!   ([`Chain::relax_impulse`]).
//! * **Ramp** (constant displacement rate `v` from rest at `t = 0`):
//!   `F(t) = v (c + ginf t + Σ_r (e^{r t} − 1)/(r g'(r)))`, the `r = 0` term
//!   being `t/g'(0)`.
//!
//! # Numerics
//!
//! Every root lies in a bracket known from the analysis above (between two
//! consecutive poles, below the slowest, or beyond the fastest, found by
//! doubling), so root finding is plain bisection of the sign of the secular
//! function on the *rate* `q = −s ≥ 0`, which always terminates and never
//! evaluates at a pole. To keep *relative* accuracy for rates spanning
//! 1e-7 … 1e12 s⁻¹ (Table 4.1) and for roots that sit closer to a pole than
//! one rounding unit (a stiff Kelvin next to a soft one), a root is held as
//! the pole it lies next to plus an offset (`q = o + d`, with `q − o = d`
//! exact): a first test decides whether the root is in `(lo, 2 lo)`,
//! `(hi/2, hi)` or between, and the offset (or `q` itself) is bisected with
//! halving from 0, geometric midpoints while the bracket spans more than a
//! factor 4, and arithmetic midpoints after, down to adjacent doubles
//! (≈ 60–120 evaluations per root). Residues and creep weights are sums of
//! positive terms, and the time functions use `expm1`, so nothing cancels.
//! Checked: the spectra reproduce `1/(s Jc(s))` and `1/(s E(s))` to ≈1e-15
//! relative on thousands of random chains with parameters 1e-40 … 1e40, and
//! the Table 4.1 poles agree with an independent Jacobi eigen-solution to
//! ≈1e-12. Chains whose rates or products leave the double range
//! (parameters beyond roughly 1e±100) are outside what this handles.
//!
//! For many evaluations build the spectra once ([`Chain::relax_spectrum`],
//! [`Chain::creep_spectrum`]); the `Chain` methods rebuild them per call.
//!
//! # Extending
//!
//! A new kind of series element whose compliance is a sum of terms of the
//! forms above (spring, dashpot, Kelvin) only needs a rule in
//! `Chain::normalize`; every closed form works on the normalized chain. A
//! parallel branch other than `ginf` changes `E(s)` and needs its own root
//! analysis like the `ginf` creep above.

/// Relative tolerance under which two Kelvin rates `p = K/C` count as equal,
/// so that the two elements are merged into one (exact for equal `τ`).
pub const MERGE_RTOL: f64 = 1e-14;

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
struct Kel {
    a: f64,
    p: f64,
}

/// A normalized chain (see the module documentation).
#[derive(Debug, Clone)]
struct Norm {
    /// Instantaneous compliance.
    jm: f64,
    /// Flow fluidity (1/viscosity).
    fm: f64,
    /// Kelvin elements with distinct rates, sorted by rate.
    kel: Vec<Kel>,
}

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

/// Checks one parameter: finite and `>= 0`.
/// Nonzero parameters must lie within this factor of 1 (products of rates
/// and residues overflow a double beyond it).
pub const PARAM_RANGE: f64 = 1e100;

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
    fn normalize(&self) -> Norm {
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

/// A root `q = o + d` of a secular function, held as the pole (or 0) it lies
/// next to, `o`, and the offset `d`, so that `q − o` is exact even where the
/// root is closer to the pole than one rounding unit of `q`.
#[derive(Debug, Clone, Copy)]
struct Root {
    o: f64,
    d: f64,
}

impl Root {
    /// A root known directly.
    fn at(q: f64) -> Root {
        Root { o: q, d: 0.0 }
    }

    /// The rate `q`.
    fn q(self) -> f64 {
        self.o + self.d
    }

    /// `q − p`, exact when `p` is the origin pole.
    fn minus(self, p: f64) -> f64 {
        (self.o - p) + self.d
    }
}

/// The root of `f` in `(lo, hi)`, `0 ≤ lo < hi ≤ ∞`, for `f` positive left
/// of the root and negative right of it (the ends are poles or 0 and are
/// never evaluated). A first midpoint test decides which end the root lies
/// next to; the offset from that end is then bisected (see [`bisect`]). With
/// `hi = ∞` the offset from `lo` is doubled until `f` turns negative.
fn find_root<F: Fn(Root) -> f64>(f: &F, lo: f64, hi: f64) -> Root {
    let from_lo = |d: f64| f(Root { o: lo, d });
    if hi.is_infinite() {
        let (mut a, mut b) = (0.0, if lo > 0.0 { lo } else { 1.0 });
        for _ in 0..2200 {
            let v = from_lo(b);
            if v <= 0.0 || v.is_nan() {
                break;
            }
            a = b;
            b *= 2.0;
            if !b.is_finite() {
                b = f64::MAX;
                break;
            }
        }
        return Root {
            o: lo,
            d: bisect(&from_lo, a, b),
        };
    }
    let from_hi = |e: f64| -f(Root { o: hi, d: -e });
    let (a, b) = (2.0 * lo, 0.5 * hi);
    if a < b {
        // Next to lo: (lo, 2 lo); next to hi: (hi/2, hi); else plain q in [2 lo, hi/2].
        if lo > 0.0 && from_lo(lo) < 0.0 {
            return Root {
                o: lo,
                d: bisect(&from_lo, 0.0, lo),
            };
        }
        if from_hi(hi - b) < 0.0 {
            let e = bisect(&from_hi, 0.0, hi - b);
            return Root { o: hi, d: -e };
        }
        let plain = |q: f64| f(Root { o: 0.0, d: q });
        return Root {
            o: 0.0,
            d: bisect(&plain, a, b),
        };
    }
    // Narrow bracket (hi ≤ 4 lo): split at the middle.
    let m = lo + 0.5 * (hi - lo);
    let v = from_lo(m - lo);
    if v < 0.0 {
        Root {
            o: lo,
            d: bisect(&from_lo, 0.0, m - lo),
        }
    } else if v > 0.0 {
        Root {
            o: hi,
            d: -bisect(&from_hi, 0.0, hi - m),
        }
    } else {
        Root { o: lo, d: m - lo }
    }
}

/// The sign change of `f` in `(lo, hi)`, `0 ≤ lo < hi`, where `f` is positive
/// left of the root and negative right of it; the ends (possibly poles) are
/// never evaluated. Halving while `lo = 0`, geometric midpoints while
/// `hi > 4 lo`, arithmetic ones after, until no double lies strictly between
/// the ends; returns the evaluated point with the smallest `|f|`.
fn bisect<F: Fn(f64) -> f64>(f: &F, mut lo: f64, mut hi: f64) -> f64 {
    // |f| at the current ends (∞ while an end is an unevaluated pole).
    let (mut flo, mut fhi) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..4000 {
        let m = if lo > 0.0 && hi > 4.0 * lo {
            lo.sqrt() * hi.sqrt()
        } else {
            lo + 0.5 * (hi - lo)
        };
        if !(m > lo && m < hi) {
            break;
        }
        let v = f(m);
        if v > 0.0 {
            (lo, flo) = (m, v);
        } else if v < 0.0 {
            (hi, fhi) = (m, -v);
        } else {
            return m;
        }
    }
    // The root lies between two adjacent doubles (or closer to an end than
    // the smallest double): take the end where |f| is smaller.
    if flo.is_infinite() && fhi.is_infinite() {
        0.5 * lo + 0.5 * hi
    } else if flo <= fhi {
        lo
    } else {
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        if a == b {
            0.0
        } else {
            (a - b).abs() / a.abs().max(b.abs())
        }
    }

    fn assert_rel(a: f64, b: f64, tol: f64, what: &str) {
        assert!(
            rel(a, b) <= tol,
            "{what}: {a:e} vs {b:e} (rel {:e} > {tol:e})",
            rel(a, b)
        );
    }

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

    /// ∫0^t G(t−τ) J(τ) dτ by composite 5-point Gauss–Legendre.
    fn boltzmann(c: &Chain, t: f64, panels: usize) -> f64 {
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

    fn gen3() -> Chain {
        Chain::new(2e3, 50.0, vec![1e3, 5e2, 3e3], vec![2e3, 50.0, 1.5e4], 0.0).unwrap()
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
