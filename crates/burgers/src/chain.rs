//! Viscoelastic chains: one Maxwell element (spring K_m – dashpot C_m) in
//! series with n Kelvin–Voigt elements (K_k,i ∥ C_k,i), the force element of
//! `burger` and `gburgers` in each direction (thesis §3.1, §4.2.1).
//!
//! The state of a chain is its force f and the Kelvin displacements u_i; the
//! input of a step is the displacement increment Δu of the whole chain in
//! the direction of positive force. Two updates are offered:
//!
//! * [`cd_force`] / [`cd_kelvin`]: PFC's central-difference (trapezoidal)
//!   scheme, thesis eqs. 57–67 and appendix A's `forceDisplacementLaw`,
//!   generalised to n Kelvin elements by summing their terms:
//!   `f' = (Δu + Σ(1 − B_i/A_i)u_i − D f)/C`,
//!   `u_i' = (B_i/A_i) u_i + Δt/(2C_i A_i)(f' + f)`, with
//!   `A_i = 1 + K_iΔt/(2C_i)`, `B_i = 1 − K_iΔt/(2C_i)`,
//!   `C = ΣΔt/(2C_iA_i) + 1/K_m + Δt/(2C_m)`, `D = ΣΔt/(2C_iA_i) − 1/K_m + Δt/(2C_m)`.
//!   It rings (the amplification of a mode of rate p is (1 − pΔt/2)/(1 + pΔt/2) < 0)
//!   when p·Δt/2 > 1 (verification.md §6.2).
//! * [`Spectral::step`]: the exact solution of the chain's linear equations
//!   over the step with the displacement rate v = Δu/Δt constant within it.
//!   In scaled variables y = (f√J, √K_i u_i) (J the spring compliance) the
//!   equations are ẏ = M y + b v with M symmetric negative semi-definite (an
//!   arrowhead matrix), so M = QΛQᵀ (cyclic Jacobi, once per parameter set)
//!   and y' = Q(e^{ΛΔt} Qᵀy + Λ⁻¹(e^{ΛΔt} − 1) Qᵀb v): L-stable, exact for
//!   piecewise-constant rates, no ringing for any Δt.
//!
//! Zero values mean "absent" (issue 4, verification.md §6.3): K_m = 0 or
//! C_m = 0 makes that Maxwell member rigid; a Kelvin element with C = 0 is a
//! plain spring K, with K = 0 a plain dashpot C, with both zero it is removed.
//! Plain springs add to the spring compliance J, plain dashpots to the
//! fluidity Φ; only elements with K > 0 and C > 0 keep a state. A chain with
//! neither compliance nor fluidity nor Kelvin element is rigid: an error
//! before cycling.
//!
//! To add a scheme, add a function of the same shape and a value of the
//! models' `*_scheme` property.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

/// Largest number of Kelvin elements in one chain.
pub const MAX_KELVIN: usize = 16;
/// Largest state dimension of the exact scheme (spring state + Kelvins).
const MAX_DIM: usize = MAX_KELVIN + 1;

/// Kelvin elements relaxing faster than this (K/C in 1/s) act as their
/// spring in the exact scheme: no timestep resolves them, and keeping them
/// would spread the chain's rates beyond what a double-precision
/// eigen-decomposition can separate from the slow ones.
pub const FAST_KELVIN_RATE: f64 = 1e15;

/// One direction's parameters, borrowed from a slot row.
#[derive(Clone, Copy, Debug)]
pub struct ChainParams<'a> {
    /// Maxwell spring K_m (0 = rigid).
    pub km: f64,
    /// Maxwell dashpot C_m (0 = rigid).
    pub cm: f64,
    /// Kelvin spring stiffnesses.
    pub kk: &'a [f64],
    /// Kelvin dashpot viscosities (same length as `kk`).
    pub ck: &'a [f64],
}

impl ChainParams<'_> {
    /// Compliance of all members that act as plain springs.
    pub fn spring_compliance(&self) -> f64 {
        let mut j = if self.km > 0.0 { 1.0 / self.km } else { 0.0 };
        for (&k, &c) in self.kk.iter().zip(self.ck) {
            if c == 0.0 && k > 0.0 {
                j += 1.0 / k;
            }
        }
        j
    }
    /// Fluidity (1/viscosity) of all members that act as plain dashpots.
    pub fn fluidity(&self) -> f64 {
        let mut f = if self.cm > 0.0 { 1.0 / self.cm } else { 0.0 };
        for (&k, &c) in self.kk.iter().zip(self.ck) {
            if k == 0.0 && c > 0.0 {
                f += 1.0 / c;
            }
        }
        f
    }
    /// Whether Kelvin element `i` keeps a state (K > 0 and C > 0).
    #[inline]
    pub fn is_kelvin(&self, i: usize) -> bool {
        self.kk[i] > 0.0 && self.ck[i] > 0.0
    }
    /// True when the chain has no compliance at all (every value zero).
    pub fn is_rigid(&self) -> bool {
        self.spring_compliance() == 0.0
            && self.fluidity() == 0.0
            && !(0..self.kk.len()).any(|i| self.is_kelvin(i))
    }
    /// Stored (strain) energy: springs f²J/2 plus Kelvin springs K u²/2.
    pub fn strain_energy(&self, f: f64, uk: &[f64]) -> f64 {
        let mut e = 0.5 * f * f * self.spring_compliance();
        for ((&k, &c), &u) in self.kk.iter().zip(self.ck).zip(uk) {
            if k > 0.0 && c > 0.0 {
                e += 0.5 * k * u * u;
            }
        }
        e
    }
    /// Bit pattern identifying the parameter set (cache key).
    fn key_hash(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |x: f64| {
            h ^= x.to_bits();
            h = h.wrapping_mul(0x0000_0100_0000_01b3).rotate_left(29);
        };
        eat(self.km);
        eat(self.cm);
        eat(self.kk.len() as f64);
        self.kk.iter().for_each(|&x| eat(x));
        self.ck.iter().for_each(|&x| eat(x));
        h
    }
    /// Human-readable parameter set for messages.
    pub fn describe(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!(
            "km {:e}, cm {:e}, kk [{}], ck [{}]",
            self.km,
            self.cm,
            list(self.kk),
            list(self.ck)
        )
    }
}

/// The denominator C of the central-difference update (thesis eq. 66);
/// 1/C is the incremental stiffness ∂f'/∂Δu, the stiffness a chain reports
/// for the timestep. Zero only for a rigid chain.
#[inline]
pub fn cd_compliance(p: &ChainParams, h: f64) -> f64 {
    let (kel, jm, dm) = cd_terms(p, h);
    kel + jm + dm
}

/// (Σ Δt/(2C_iA_i), spring compliance, Δt/(2C_m)-like dashpot term).
#[inline]
fn cd_terms(p: &ChainParams, h: f64) -> (f64, f64, f64) {
    let mut kel = 0.0;
    let mut jm = if p.km > 0.0 { 1.0 / p.km } else { 0.0 };
    for (&k, &c) in p.kk.iter().zip(p.ck) {
        if c > 0.0 {
            let a = 1.0 + k * h / (2.0 * c);
            kel += h / (2.0 * c * a);
        } else if k > 0.0 {
            jm += 1.0 / k;
        }
    }
    let dm = if p.cm > 0.0 { h / (2.0 * p.cm) } else { 0.0 };
    (kel, jm, dm)
}

/// Central-difference force after a step (thesis eq. 66): returns the new
/// force and C. `uk` is not changed (see [`cd_kelvin`]).
#[inline]
pub fn cd_force(p: &ChainParams, uk: &[f64], f_old: f64, du: f64, h: f64) -> (f64, f64) {
    let (kel, jm, dm) = cd_terms(p, h);
    let c = kel + jm + dm;
    let d = kel - jm + dm;
    let mut rhs = du;
    for ((&k, &ck), &u) in p.kk.iter().zip(p.ck).zip(uk) {
        if ck > 0.0 {
            let a = 1.0 + k * h / (2.0 * ck);
            let b = 1.0 - k * h / (2.0 * ck);
            rhs += (1.0 - b / a) * u;
        }
    }
    (1.0 / c * (rhs - d * f_old), c)
}

/// Central-difference Kelvin update (thesis eq. 57) with the force of the
/// step's end `f_new` (appendix A updates with the force after the tension
/// cut-off, before the friction limit).
#[inline]
pub fn cd_kelvin(p: &ChainParams, uk: &mut [f64], f_old: f64, f_new: f64, h: f64) {
    for ((&k, &ck), u) in p.kk.iter().zip(p.ck).zip(uk.iter_mut()) {
        if ck > 0.0 {
            let a = 1.0 + k * h / (2.0 * ck);
            let b = 1.0 - k * h / (2.0 * ck);
            *u = b / a * *u + h / (2.0 * ck * a) * (f_new + f_old);
        } else {
            *u = 0.0;
        }
    }
}

/// The central-difference step of a chain of one Maxwell and one Kelvin
/// element (PFC's Burgers model) for timestep `h`, as six coefficients:
/// trial force f' = c₀f + c₁u + c₂Δu and Kelvin displacement
/// u' = c₃f + c₄u + c₅f'_c, where f'_c is the force after the tension
/// cut-off (thesis eqs. 57–67: c₀ = −D/C, c₁ = (1 − B/A)/C, c₂ = 1/C,
/// c₃ = c₅ = Δt/(2C_kA), c₄ = B/A; with Δt/(2C_kA) = Δt/P, B/A = (2C_k −
/// K_kΔt)/P, P = 2C_k + K_kΔt). They depend on the parameters and h only,
/// so a contact computes them once per timestep (test
/// `cd_coefficients_match_the_thesis_update`).
pub fn cd_coefficients1(km: f64, cm: f64, k: f64, c: f64, h: f64) -> [f64; 6] {
    let (jmm, dm) = maxwell_terms(km, cm, h);
    let (kel, jm, a, g) = if c > 0.0 {
        let g = 1.0 / (2.0 * c + k * h);
        (h * g, jmm, 2.0 * k * h * g, g)
    } else if k > 0.0 {
        (0.0, 1.0 / k + jmm, 0.0, 0.0)
    } else {
        (0.0, jmm, 0.0, 0.0)
    };
    let ic = 1.0 / (kel + jm + dm);
    let d = kel - jm + dm;
    if c > 0.0 {
        [-d * ic, a * ic, ic, h * g, (2.0 * c - k * h) * g, h * g]
    } else {
        // A plain spring (or nothing) in place of the Kelvin element: no state.
        [-d * ic, 0.0, ic, 0.0, 0.0, 0.0]
    }
}

/// The Maxwell member's 1/K_m and Δt/(2C_m) (0 for a rigid member), from
/// one division when both act.
#[inline(always)]
fn maxwell_terms(km: f64, cm: f64, h: f64) -> (f64, f64) {
    match (km > 0.0, cm > 0.0) {
        (true, true) => {
            let t = 1.0 / (2.0 * km * cm);
            (2.0 * cm * t, h * km * t)
        }
        (true, false) => (1.0 / km, 0.0),
        (false, true) => (0.0, 0.5 * h / cm),
        (false, false) => (0.0, 0.0),
    }
}

/// One central-difference step of a chain: [`cd_force`], the tension
/// cut-off when `clip` (a negative trial force becomes 0) and
/// [`cd_kelvin`] with the force after the cut-off, in one pass. Returns
/// (trial force, force after the cut-off, C of eq. 66).
///
/// The algebra is rearranged so that each Kelvin element costs one
/// division: with P = 2C_i + K_iΔt, Δt/(2C_iA_i) = Δt/P, 1 − B_i/A_i =
/// 2K_iΔt/P and u_i' = ((2C_i − K_iΔt)u_i + Δt(f' + f))/P. The result
/// equals [`cd_force`] + [`cd_kelvin`] to rounding (test
/// `cd_step_matches_the_thesis_update`).
#[inline]
pub fn cd_step(
    p: &ChainParams,
    uk: &mut [f64],
    f_old: f64,
    du: f64,
    h: f64,
    clip: bool,
) -> (f64, f64, f64) {
    let n = p.kk.len().min(p.ck.len()).min(uk.len()).min(MAX_KELVIN);
    // 1/P per element with a dashpot (0 for a plain spring).
    let mut inv_p = [0.0; MAX_KELVIN];
    let mut kel = 0.0;
    let mut jm = 0.0;
    let mut rhs = du;
    for i in 0..n {
        let (k, c) = (p.kk[i], p.ck[i]);
        if c > 0.0 {
            let g = 1.0 / (2.0 * c + k * h);
            inv_p[i] = g;
            kel += h * g;
            rhs += 2.0 * k * h * g * uk[i];
        } else if k > 0.0 {
            jm += 1.0 / k;
        }
    }
    let (jmm, dm) = maxwell_terms(p.km, p.cm, h);
    jm += jmm;
    let c = kel + jm + dm;
    let d = kel - jm + dm;
    let trial = (rhs - d * f_old) / c;
    let f = if clip && trial < 0.0 { 0.0 } else { trial };
    let fsum = f + f_old;
    for i in 0..n {
        let (k, ck) = (p.kk[i], p.ck[i]);
        uk[i] = if ck > 0.0 {
            ((2.0 * ck - k * h) * uk[i] + h * fsum) * inv_p[i]
        } else {
            0.0
        };
    }
    (trial, f, c)
}

/// The spectral data of one parameter set for the exact scheme, with a
/// shared cache of the exponentials for the last timestep.
#[derive(Debug)]
pub struct Spectral {
    /// Kelvin elements treated as springs ([`FAST_KELVIN_RATE`]).
    fast: Vec<usize>,
    km: f64,
    cm: f64,
    kk: Vec<f64>,
    ck: Vec<f64>,
    /// State dimension.
    m: usize,
    /// True when the chain has a spring (y₀ = f√J is a state).
    spring: bool,
    /// √J (spring case).
    sqrt_j: f64,
    /// Indices of the Kelvin elements with a state, in state order.
    kel: Vec<usize>,
    /// √K of those elements.
    sqrt_k: Vec<f64>,
    /// Algebraic case: a_i = √K_i/C_i and S = Φ + Σ1/C_i.
    a: Vec<f64>,
    s_alg: f64,
    /// Eigenvalues (≤ 0) and eigenvectors (row-major, column j = vector j).
    lam: Vec<f64>,
    q: Vec<f64>,
    /// Qᵀb.
    qb: Vec<f64>,
    /// Fastest relaxation rate (∞ without a spring).
    p_max: f64,
    /// Exponentials for one timestep: h bits, then e^{λh}, then (e^{λh}−1)/λ.
    cache: Vec<AtomicU64>,
}

impl Spectral {
    /// Builds the data of a non-rigid parameter set.
    pub fn new(p: &ChainParams) -> Spectral {
        Spectral::with_eigen(p, sym_eigen)
    }

    /// [`Spectral::new`] with another eigen-solver of the same shape as
    /// [`sym_eigen`] (the tests compare solvers on the matrices built here).
    fn with_eigen(
        p: &ChainParams,
        eigen: fn(&mut [f64], usize, &mut [f64]) -> Vec<f64>,
    ) -> Spectral {
        let fast: Vec<usize> = (0..p.kk.len())
            .filter(|&i| p.is_kelvin(i) && p.kk[i] / p.ck[i] > FAST_KELVIN_RATE)
            .collect();
        let jm = p.spring_compliance() + fast.iter().map(|&i| 1.0 / p.kk[i]).sum::<f64>();
        let fm = p.fluidity();
        let kel: Vec<usize> = (0..p.kk.len())
            .filter(|&i| p.is_kelvin(i) && !fast.contains(&i))
            .collect();
        let sqrt_k: Vec<f64> = kel.iter().map(|&i| p.kk[i].sqrt()).collect();
        let spring = jm > 0.0;
        let nk = kel.len();
        let m = nk + spring as usize;
        let mut mat = vec![0.0; m * m];
        let mut b = vec![0.0; m];
        let mut a = Vec::new();
        let mut s_alg = 0.0;
        if spring {
            let sj = jm.sqrt();
            let inv_c: f64 = kel.iter().map(|&i| 1.0 / p.ck[i]).sum();
            mat[0] = -(fm + inv_c) / jm;
            for (j, &i) in kel.iter().enumerate() {
                let off = sqrt_k[j] / (sj * p.ck[i]);
                mat[j + 1] = off;
                mat[(j + 1) * m] = off;
                mat[(j + 1) * m + j + 1] = -p.kk[i] / p.ck[i];
            }
            b[0] = 1.0 / sj;
        } else {
            s_alg = fm + kel.iter().map(|&i| 1.0 / p.ck[i]).sum::<f64>();
            a = kel
                .iter()
                .enumerate()
                .map(|(j, &i)| sqrt_k[j] / p.ck[i])
                .collect();
            for r in 0..m {
                for c in 0..m {
                    mat[r * m + c] = a[r] * a[c] / s_alg;
                }
                mat[r * m + r] -= p.kk[kel[r]] / p.ck[kel[r]];
                b[r] = a[r] / s_alg;
            }
        }
        let mut q = vec![0.0; m * m];
        let lam = eigen(&mut mat, m, &mut q);
        let mut qb = vec![0.0; m];
        for j in 0..m {
            qb[j] = (0..m).map(|r| q[r * m + j] * b[r]).sum();
        }
        let p_max = if spring {
            lam.iter().fold(0.0f64, |acc, &l| acc.max(-l))
        } else {
            f64::INFINITY
        };
        let mut cache = Vec::with_capacity(1 + 2 * m);
        cache.push(AtomicU64::new(f64::NAN.to_bits()));
        for _ in 0..2 * m {
            cache.push(AtomicU64::new(0));
        }
        Spectral {
            fast,
            km: p.km,
            cm: p.cm,
            kk: p.kk.to_vec(),
            ck: p.ck.to_vec(),
            m,
            spring,
            sqrt_j: jm.sqrt(),
            kel,
            sqrt_k,
            a,
            s_alg,
            lam,
            q,
            qb,
            p_max,
            cache,
        }
    }

    /// Whether this entry was built from these parameters.
    fn matches(&self, p: &ChainParams) -> bool {
        self.km.to_bits() == p.km.to_bits()
            && self.cm.to_bits() == p.cm.to_bits()
            && self.kk.len() == p.kk.len()
            && self
                .kk
                .iter()
                .zip(p.kk)
                .all(|(a, b)| a.to_bits() == b.to_bits())
            && self
                .ck
                .iter()
                .zip(p.ck)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// Fastest relaxation rate p_max (largest root of the characteristic
    /// equation; p₁ of verification.md §3.3 for Burgers); ∞ without a spring.
    pub fn p_max(&self) -> f64 {
        self.p_max
    }

    /// Relaxation rates (−eigenvalues), ascending.
    pub fn rates(&self) -> Vec<f64> {
        let mut r: Vec<f64> = self.lam.iter().map(|l| -l).collect();
        r.sort_by(f64::total_cmp);
        r
    }

    /// e^{λh} and (e^{λh} − 1)/λ for this step, from the shared cache when
    /// the last step had the same h (the values depend on h alone, so which
    /// thread computes them does not matter).
    #[inline]
    fn propagators(&self, h: f64, ex: &mut [f64; MAX_DIM], ph: &mut [f64; MAX_DIM]) {
        let m = self.m;
        if self.cache[0].load(Ordering::Acquire) == h.to_bits() {
            for j in 0..m {
                ex[j] = f64::from_bits(self.cache[1 + j].load(Ordering::Relaxed));
                ph[j] = f64::from_bits(self.cache[1 + m + j].load(Ordering::Relaxed));
            }
            return;
        }
        for j in 0..m {
            let l = self.lam[j];
            ex[j] = (l * h).exp();
            ph[j] = if l == 0.0 { h } else { (l * h).exp_m1() / l };
            self.cache[1 + j].store(ex[j].to_bits(), Ordering::Relaxed);
            self.cache[1 + m + j].store(ph[j].to_bits(), Ordering::Relaxed);
        }
        self.cache[0].store(h.to_bits(), Ordering::Release);
    }

    /// The exact step of a chain with at most one Kelvin element for
    /// timestep `h` as six coefficients: f' = c₀f + c₁u + c₂Δu and
    /// u' = c₃f + c₄u + c₅Δu (the step is linear in (f, u, Δu), so its
    /// columns are the steps of the unit inputs).
    pub fn coefficients1(&self, h: f64) -> [f64; 6] {
        debug_assert!(self.kk.len() <= 1);
        let n = self.kk.len().min(1);
        let mut out = [0.0; 6];
        for (j, (f, u, du)) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            let mut uk = [u];
            out[j] = self.step(f, &mut uk[..n], du, h);
            out[3 + j] = if n == 1 { uk[0] } else { 0.0 };
        }
        out
    }

    /// Exact step with constant rate Δu/h: updates the Kelvin displacements
    /// `uk` (indexed like the parameters) and returns the new force.
    pub fn step(&self, f_old: f64, uk: &mut [f64], du: f64, h: f64) -> f64 {
        let m = self.m;
        let v = du / h;
        let mut ex = [0.0; MAX_DIM];
        let mut ph = [0.0; MAX_DIM];
        if m > 0 {
            self.propagators(h, &mut ex, &mut ph);
        }
        let mut y = [0.0; MAX_DIM];
        let off = self.spring as usize;
        if self.spring {
            y[0] = f_old * self.sqrt_j;
        }
        for (j, &i) in self.kel.iter().enumerate() {
            y[j + off] = self.sqrt_k[j] * uk[i];
        }
        // z = Qᵀy, propagated mode by mode, back with y = Qz.
        let mut z = [0.0; MAX_DIM];
        for (j, zj) in z.iter_mut().enumerate().take(m) {
            let acc: f64 = (0..m).map(|r| self.q[r * m + j] * y[r]).sum();
            *zj = ex[j] * acc + ph[j] * self.qb[j] * v;
        }
        for (r, yr) in y.iter_mut().enumerate().take(m) {
            let row = &self.q[r * m..(r + 1) * m];
            *yr = row.iter().zip(&z[..m]).map(|(q, z)| q * z).sum();
        }
        for (j, &i) in self.kel.iter().enumerate() {
            uk[i] = y[j + off] / self.sqrt_k[j];
        }
        if self.spring {
            let f = y[0] / self.sqrt_j;
            // A fast Kelvin element is at its spring's extension.
            for &i in &self.fast {
                uk[i] = f / self.kk[i];
            }
            f
        } else {
            let mut s = v;
            for (a, y) in self.a.iter().zip(&y[..m]) {
                s += a * y;
            }
            s / self.s_alg
        }
    }
}

/// Cyclic Jacobi eigen-decomposition of the symmetric m×m matrix `a`
/// (destroyed); eigenvectors go to the columns of `v`. The stopping test
/// |a_pq| ≤ ε√|a_pp a_qq| keeps small eigenvalues accurate relative to
/// themselves for graded definite matrices (Demmel & Veselić 1992), which
/// matters here: rates span 1e-7 … 1e12 s⁻¹ for thesis Table 4.1.
/// nalgebra's `SymmetricEigen` loses the slow rates (test
/// `jacobi_keeps_slow_rates_that_nalgebra_loses`).
pub fn sym_eigen(a: &mut [f64], m: usize, v: &mut [f64]) -> Vec<f64> {
    v.iter_mut().for_each(|x| *x = 0.0);
    for i in 0..m {
        v[i * m + i] = 1.0;
    }
    for _sweep in 0..100 {
        let mut rotated = false;
        for p in 0..m {
            for q in p + 1..m {
                let apq = a[p * m + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (a[p * m + p], a[q * m + q]);
                if apq.abs() <= f64::EPSILON * 0.5 * (app * aqq).abs().sqrt() {
                    a[p * m + q] = 0.0;
                    a[q * m + p] = 0.0;
                    continue;
                }
                rotated = true;
                let theta = (aqq - app) / (2.0 * apq);
                let t = if theta.is_infinite() {
                    0.5 / theta
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                a[p * m + p] = app - t * apq;
                a[q * m + q] = aqq + t * apq;
                a[p * m + q] = 0.0;
                a[q * m + p] = 0.0;
                for r in 0..m {
                    if r != p && r != q {
                        let arp = a[r * m + p];
                        let arq = a[r * m + q];
                        let np = c * arp - s * arq;
                        let nq = s * arp + c * arq;
                        a[r * m + p] = np;
                        a[p * m + r] = np;
                        a[r * m + q] = nq;
                        a[q * m + r] = nq;
                    }
                }
                for r in 0..m {
                    let vrp = v[r * m + p];
                    let vrq = v[r * m + q];
                    v[r * m + p] = c * vrp - s * vrq;
                    v[r * m + q] = s * vrp + c * vrq;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    (0..m).map(|i| a[i * m + i].min(0.0)).collect()
}

/// Spectral data shared by all contacts of a model, one entry per distinct
/// parameter set (lock-free lookups; entries are built once, on first use).
#[derive(Debug)]
pub struct SpectralCache {
    slots: Vec<OnceLock<Spectral>>,
}

/// Distinct parameter sets kept per model; beyond this the data is rebuilt
/// at each use (correct, slower).
const CACHE_SLOTS: usize = 256;

impl Default for SpectralCache {
    fn default() -> Self {
        SpectralCache {
            slots: (0..CACHE_SLOTS).map(|_| OnceLock::new()).collect(),
        }
    }
}

impl SpectralCache {
    /// The entry for these (non-rigid) parameters, built if new; `None`
    /// when the table is full.
    pub fn get(&self, p: &ChainParams) -> Option<&Spectral> {
        let h = p.key_hash() as usize;
        for k in 0..CACHE_SLOTS {
            let slot = &self.slots[(h + k) % CACHE_SLOTS];
            let e = match slot.get() {
                Some(e) => e,
                None => slot.get_or_init(|| Spectral::new(p)),
            };
            if e.matches(p) {
                return Some(e);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burgers(km: f64, cm: f64, kk: f64, ck: f64) -> (f64, f64) {
        // p1, p2 of verification.md §3.3.
        let s = km / cm + km / ck + kk / ck;
        let p = km * kk / (cm * ck);
        let d = (s * s - 4.0 * p).sqrt();
        ((s + d) / 2.0, (s - d) / 2.0)
    }

    #[test]
    fn eigen_rates_are_burgers_poles() {
        let (km, cm, kk, ck) = (1e6, 1e4, 5e5, 2e3);
        let sp = Spectral::new(&ChainParams {
            km,
            cm,
            kk: &[kk],
            ck: &[ck],
        });
        let (p1, p2) = burgers(km, cm, kk, ck);
        let r = sp.rates();
        assert!((r[1] / p1 - 1.0).abs() < 1e-13, "{r:?} vs {p1}");
        assert!((r[0] / p2 - 1.0).abs() < 1e-13, "{r:?} vs {p2}");
        assert_eq!(sp.p_max(), r[1]);
    }

    #[test]
    fn exact_maxwell_matches_exponential_update() {
        // verification.md §6.2: f' = f e^{−h/τ} + C v (1 − e^{−h/τ}).
        let (km, cm) = (1e8, 0.03);
        let sp = Spectral::new(&ChainParams {
            km,
            cm,
            kk: &[],
            ck: &[],
        });
        let (h, v) = (1e-6, 0.01);
        let mut f = 0.0;
        for _ in 0..5 {
            f = sp.step(f, &mut [], v * h, h);
            assert!((f - cm * v).abs() <= 1e-12 * cm * v, "f = {f}");
        }
    }

    #[test]
    fn central_difference_matches_thesis_for_one_kelvin() {
        let (km, cm, kk, ck, h) = (2e6, 3e3, 1e6, 5e2, 1e-4);
        let p = ChainParams {
            km,
            cm,
            kk: &[kk],
            ck: &[ck],
        };
        let a = 1.0 + kk * h / (2.0 * ck);
        let b = 1.0 - kk * h / (2.0 * ck);
        let c = h / (2.0 * ck * a) + 1.0 / km + h / (2.0 * cm);
        let d = h / (2.0 * ck * a) - 1.0 / km + h / (2.0 * cm);
        let (mut f, mut uk) = (0.0, [0.0]);
        let (mut fr, mut ur) = (0.0f64, 0.0f64);
        for n in 0..50 {
            let du = 1e-6 * ((n as f64) * 0.3).sin();
            let (fnew, cc) = cd_force(&p, &uk, f, du, h);
            assert_eq!(cc, c);
            cd_kelvin(&p, &mut uk, f, fnew, h);
            f = fnew;
            let fnr = 1.0 / c * (du + (1.0 - b / a) * ur - d * fr);
            ur = b / a * ur + h / (2.0 * ck * a) * (fnr + fr);
            fr = fnr;
            assert_eq!(f, fr);
            assert_eq!(uk[0], ur);
        }
    }

    #[test]
    fn cd_step_matches_the_thesis_update() {
        // cd_step against cd_force + cd_kelvin (the thesis's eqs. 57-67 as
        // printed) over chains with every kind of member: a Burgers chain,
        // a plain Kelvin spring and dashpot, a rigid Maxwell spring or
        // dashpot, and three Kelvin elements; with and without the cut-off.
        let kk3 = [1e6, 0.0, 3e5];
        let ck3 = [5e2, 7e2, 0.0];
        let cases: [(f64, f64, &[f64], &[f64]); 5] = [
            (2e6, 3e3, &[1e6], &[5e2]),
            (2e6, 0.0, &[1e6], &[5e2]),
            (0.0, 3e3, &[1e6], &[5e2]),
            (2e6, 3e3, &kk3, &ck3),
            (0.0, 0.0, &kk3, &ck3),
        ];
        for (km, cm, kk, ck) in cases {
            let p = ChainParams { km, cm, kk, ck };
            for clip in [false, true] {
                let h = 1e-4;
                let (mut f, mut uk) = (0.0, [0.0; 3]);
                let (mut fr, mut ur) = (0.0, [0.0; 3]);
                let n = kk.len();
                for step in 0..60 {
                    let du = 1e-6 * ((step as f64) * 0.3).sin();
                    let (trial, fc, c) = cd_step(&p, &mut uk[..n], f, du, h, clip);
                    let (tr, cr) = cd_force(&p, &ur[..n], fr, du, h);
                    let fcr = if clip && tr < 0.0 { 0.0 } else { tr };
                    cd_kelvin(&p, &mut ur[..n], fr, fcr, h);
                    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                    assert!(close(c, cr, cr), "C {c} vs {cr}");
                    assert!(close(trial, tr, tr.abs()), "step {step}: {trial} vs {tr}");
                    assert!(close(fc, fcr, fcr.abs()), "step {step}: {fc} vs {fcr}");
                    for i in 0..n {
                        assert!(
                            close(uk[i], ur[i], ur[i].abs()),
                            "u{i}: {} vs {}",
                            uk[i],
                            ur[i]
                        );
                    }
                    (f, fr) = (fc, fcr);
                }
                // The loading reached forces of order 1e-3 (a non-trivial check).
                assert!(fr.abs() > 1e-6 || clip, "{fr}");
            }
        }
    }

    /// Two roundings of one recurrence part by a few ulps of the largest
    /// value per step: force and Kelvin displacement within 1e-13 of their
    /// largest reference value so far, times the steps done.
    #[derive(Default)]
    struct Drift {
        fmax: f64,
        umax: f64,
    }

    impl Drift {
        fn check(&mut self, step: usize, (f, u): (f64, f64), (fr, ur): (f64, f64)) {
            self.fmax = self.fmax.max(fr.abs());
            self.umax = self.umax.max(ur.abs());
            let tol = 1e-13 * (step + 1) as f64;
            assert!(
                (f - fr).abs() <= tol * self.fmax,
                "step {step}: {f} vs {fr}"
            );
            assert!(
                (u - ur).abs() <= tol * self.umax,
                "step {step}: u {u} vs {ur}"
            );
        }
    }

    fn one_kelvin<'a>(km: f64, cm: f64, kk: &'a [f64], ck: &'a [f64]) -> ChainParams<'a> {
        ChainParams { km, cm, kk, ck }
    }

    #[test]
    fn cd_coefficients_match_the_thesis_update() {
        // The coefficient form of a one-Kelvin chain against cd_force +
        // cd_kelvin: a Burgers chain, rigid Maxwell members, a plain Kelvin
        // spring and a plain Kelvin dashpot; with and without the cut-off.
        let cases = [
            (2e6, 3e3, 1e6, 5e2),
            (2e6, 0.0, 1e6, 5e2),
            (0.0, 3e3, 1e6, 5e2),
            (2e6, 3e3, 1e6, 0.0),
            (2e6, 3e3, 0.0, 5e2),
        ];
        for (km, cm, k, c) in cases {
            let (kk, ck) = ([k], [c]);
            let p = one_kelvin(km, cm, &kk, &ck);
            let h = 1e-4;
            let co = cd_coefficients1(km, cm, k, c, h);
            for clip in [false, true] {
                let (mut f, mut u) = (0.0, 0.0);
                let (mut fr, mut ur) = (0.0, [0.0]);
                let mut drift = Drift::default();
                for step in 0..60 {
                    let du = 1e-6 * ((step as f64) * 0.3).sin();
                    let trial = co[0] * f + co[1] * u + co[2] * du;
                    let fc = if clip && trial < 0.0 { 0.0 } else { trial };
                    u = co[3] * f + co[4] * u + co[5] * fc;
                    let (tr, _) = cd_force(&p, &ur, fr, du, h);
                    let fcr = if clip && tr < 0.0 { 0.0 } else { tr };
                    cd_kelvin(&p, &mut ur, fr, fcr, h);
                    drift.check(step, (trial, u), (tr, ur[0]));
                    (f, fr) = (fc, fcr);
                }
                assert!(drift.fmax > 1e-4, "{}", drift.fmax);
            }
        }
    }

    #[test]
    fn spectral_coefficients_match_the_exact_step() {
        // Burgers, Maxwell with a fast Kelvin element, and a Kelvin chain
        // without a spring (the algebraic case).
        let cases = [
            (1e6, 1e4, 5e5, 2e3),
            (1e6, 1e4, 1e30, 1e-30),
            (0.0, 1e4, 5e5, 2e3),
        ];
        for (km, cm, k, c) in cases {
            let (kk, ck) = ([k], [c]);
            let p = one_kelvin(km, cm, &kk, &ck);
            let sp = Spectral::new(&p);
            let h = 1e-4;
            let co = sp.coefficients1(h);
            let (mut f, mut u) = (0.0, 0.0);
            let (mut fr, mut ur) = (0.0, [0.0]);
            let mut drift = Drift::default();
            for step in 0..60 {
                let du = 1e-6 * ((step as f64) * 0.3).sin();
                let fnew = co[0] * f + co[1] * u + co[2] * du;
                u = co[3] * f + co[4] * u + co[5] * du;
                f = fnew;
                fr = sp.step(fr, &mut ur, du, h);
                drift.check(step, (f, u), (fr, ur[0]));
            }
            assert!(drift.fmax > 1e-3, "{km} {k}: {}", drift.fmax);
        }
    }

    #[test]
    fn rigid_and_zero_conventions() {
        let p = ChainParams {
            km: 0.0,
            cm: 0.0,
            kk: &[0.0],
            ck: &[0.0],
        };
        assert!(p.is_rigid());
        // Kelvin with C = 0 is a spring in series with the Maxwell spring.
        let p = ChainParams {
            km: 2.0,
            cm: 0.0,
            kk: &[2.0],
            ck: &[0.0],
        };
        assert_eq!(p.spring_compliance(), 1.0);
        let sp = Spectral::new(&p);
        let f = sp.step(0.0, &mut [0.0], 1e-3, 1.0);
        assert!((f - 1e-3).abs() < 1e-18);
        // Pure Kelvin (Maxwell values 0): f = K u + C v exactly.
        let p = ChainParams {
            km: 0.0,
            cm: 0.0,
            kk: &[3.0],
            ck: &[2.0],
        };
        let sp = Spectral::new(&p);
        let mut uk = [0.0];
        let mut u = 0.0;
        for _ in 0..10 {
            let f = sp.step(0.0, &mut uk, 0.1 * 0.5, 0.5);
            u += 0.05;
            assert!((uk[0] - u).abs() < 1e-14, "{} {u}", uk[0]);
            assert!((f - (3.0 * u + 2.0 * 0.1)).abs() < 1e-13);
        }
    }

    #[test]
    fn cache_returns_the_same_entry() {
        let c = SpectralCache::default();
        let p = ChainParams {
            km: 1.0,
            cm: 2.0,
            kk: &[3.0],
            ck: &[4.0],
        };
        let a = c.get(&p).unwrap() as *const Spectral;
        let b = c.get(&p).unwrap() as *const Spectral;
        assert_eq!(a, b);
        let q = ChainParams { km: 1.5, ..p };
        assert!(!std::ptr::eq(c.get(&q).unwrap(), a));
    }

    #[test]
    fn a_very_fast_kelvin_element_acts_as_its_spring() {
        // K/C = 1e60 1/s: the chain is a Maxwell element with spring
        // compliance 1/Km + 1/Kk (Kk negligible here), so a ramp gives the
        // Maxwell response v·Cm·(1 − e^{−t Km/Cm}).
        let (km, cm, v, h) = (1e6, 1e4, 0.01, 1e-5);
        let p = ChainParams {
            km,
            cm,
            kk: &[1e30],
            ck: &[1e-30],
        };
        let sp = Spectral::new(&p);
        let (mut f, mut uk) = (0.0, [0.0]);
        for n in 1..=200 {
            f = sp.step(f, &mut uk, v * h, h);
            let t = n as f64 * h;
            let want = v * cm * (1.0 - (-t * km / cm).exp());
            assert!((f - want).abs() <= 1e-9 * want, "step {n}: {f} vs {want}");
        }
        assert!((uk[0] - f / 1e30).abs() <= 1e-40);
    }

    /// Thesis Table 4.1 (Km, Cm, Kk1..5, Ck1..5), as `rpfc::rheology::TABLE_4_1`
    /// (this crate cannot depend on rpfc).
    const TABLE_4_1: [[f64; 12]; 6] = [
        [
            1.05e8, 4.3e7, 4.7e7, 4.6e6, 1.4e6, 5.5e5, 0.29, 1.3e4, 9.6e3, 1.28e5, 1.5e7, 1.1e6,
        ],
        [
            7.2e7, 1.03e4, 1.6e5, 8.5e5, 0.05, 1.2e3, 2.4e4, 5.8e1, 8.7, 1.8e4, 3.5e2, 3.03,
        ],
        [
            7.4e6, 9.57e2, 1.53e5, 6.9e5, 1.57e2, 1.3e3, 2.6e4, 3.95e1, 0.40, 1.11e4, 7.28, 0.78,
        ],
        [
            7.8e6, 1.8e1, 1.91e5, 1.25e6, 1.25e3, 0.00341, 1.4e4, 0.40, 0.003671, 1.5e1, 0.0068,
            0.06,
        ],
        [
            8.0e6, 0.307, 1.1e6, 1.5e5, 1.0e3, 0.008, 1.02e4, 0.000289, 0.000114, 0.399, 0.0132,
            0.00192,
        ],
        [
            7.3e6, 0.034, 1.09e6, 1.18e5, 1.3e3, 0.0053, 1.28e4, 2.69e-5, 0.000197, 0.0444,
            1.55e-5, 0.0011,
        ],
    ];

    /// The poles (rate q, residue) of a chain with Km, Cm > 0 from its
    /// parameters alone: the roots of the secular equation
    /// φ(q) = fm/q − J − Σ 1/(C_i (p_i − q)) = 0, p_i = K_i/C_i, one in
    /// (0, p_1), one between consecutive p_i and one above the fastest; φ
    /// decreases on each bracket and every root is bisected to adjacent
    /// doubles (geometric midpoints while the bracket spans a factor 4).
    /// Agrees with 60-digit eigenvalues (mpmath) to ≤ 2.4e-16 relative.
    fn secular_poles(km: f64, cm: f64, kk: &[f64], ck: &[f64]) -> Vec<(f64, f64)> {
        let (jm, fm) = (1.0 / km, 1.0 / cm);
        let mut pc: Vec<(f64, f64)> = kk.iter().zip(ck).map(|(&k, &c)| (k / c, c)).collect();
        pc.sort_by(|a, b| a.0.total_cmp(&b.0));
        let phi = |q: f64| fm / q - jm - pc.iter().map(|&(p, c)| 1.0 / (c * (p - q))).sum::<f64>();
        let mut out = vec![];
        let mut lo = 0.0;
        for k in 0..=pc.len() {
            let mut hi = pc.get(k).map_or(2.0 * lo, |x| x.0);
            while k == pc.len() && phi(hi) > 0.0 {
                hi *= 2.0;
            }
            let (mut a, mut b) = (lo, hi);
            loop {
                let mid = if a == 0.0 {
                    0.5 * b
                } else if b > 4.0 * a {
                    (a * b).sqrt()
                } else {
                    0.5 * (a + b)
                };
                if mid <= a || mid >= b {
                    break;
                }
                if phi(mid) > 0.0 {
                    a = mid
                } else {
                    b = mid
                }
            }
            let q = 0.5 * (a + b);
            let dg = jm
                + pc.iter()
                    .map(|&(p, c)| p / (c * (p - q) * (p - q)))
                    .sum::<f64>();
            out.push((q, 1.0 / dg));
            lo = hi;
        }
        out
    }

    /// nalgebra's symmetric eigen-decomposition in the shape of [`sym_eigen`].
    fn nalgebra_eigen(a: &mut [f64], m: usize, v: &mut [f64]) -> Vec<f64> {
        let e = nalgebra::SymmetricEigen::new(nalgebra::DMatrix::from_row_slice(m, m, a));
        for r in 0..m {
            for c in 0..m {
                v[r * m + c] = e.eigenvectors[(r, c)];
            }
        }
        e.eigenvalues.iter().map(|l| l.min(0.0)).collect()
    }

    /// Why `sym_eigen` is hand-written (keep it until this test fails on
    /// nalgebra's side). On the matrices [`Spectral`] builds, against the
    /// parameters' own poles ([`secular_poles`]), measured with nalgebra
    /// 0.35 `SymmetricEigen` (dynamic and fixed-size give the same):
    ///
    /// * Table 4.1 (rates 6.6e-9 … 8.0e11 1/s): Jacobi every rate ≤ 2.0e-12
    ///   relative, nalgebra slowest rate up to 9.3e-9 (0 °C: 1.77e-6 1/s;
    ///   1.0e-10 at 90 °C, 9.6e-11 at 30 °C). The matrix itself, rounded to
    ///   doubles, fixes the slowest rate only to ≈ 1e-12 (its 60-digit
    ///   eigenvalues), so Jacobi is as good as the scaled variables allow.
    ///   Ramp from rest (one exact step of length t = 1e-12 … 1e9 s): Jacobi
    ///   ≤ 2.0e-12 relative, nalgebra up to 3.3e-9.
    /// * Eight Kelvins with rates 1e-7 … 1e12 1/s (chain rates 1e-7 … 8.4e12):
    ///   Jacobi slowest rate 1.3e-16 relative, nalgebra 5.2e-5 1/s instead of
    ///   1e-7 (error 5.2e2): QR-type solvers err relative to the largest
    ///   eigenvalue.
    #[test]
    fn jacobi_keeps_slow_rates_that_nalgebra_loses() {
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let (mut nal_rate, mut nal_ramp) = (0.0f64, 0.0f64);
        for v in &TABLE_4_1 {
            let p = ChainParams {
                km: v[0],
                cm: v[1],
                kk: &v[2..7],
                ck: &v[7..12],
            };
            let poles = secular_poles(p.km, p.cm, p.kk, p.ck);
            let jac = Spectral::new(&p);
            let nal = Spectral::with_eigen(&p, nalgebra_eigen);
            for (&(q, _), rj) in poles.iter().zip(jac.rates()) {
                assert!(
                    rel(rj, q) <= 1e-11,
                    "{}: Jacobi {rj:e} vs {q:e}",
                    p.describe()
                );
            }
            nal_rate = nal_rate.max(rel(nal.rates()[0], poles[0].0));
            for e in -12..=9 {
                let t = 10f64.powi(e);
                let want: f64 = poles.iter().map(|&(q, r)| -r * (-q * t).exp_m1() / q).sum();
                let fj = jac.step(0.0, &mut [0.0; 5], t, t);
                let fnl = nal.step(0.0, &mut [0.0; 5], t, t);
                assert!(
                    rel(fj, want) <= 1e-11,
                    "{} ramp({t:e}): {fj:e} vs {want:e}",
                    p.describe()
                );
                nal_ramp = nal_ramp.max(rel(fnl, want));
            }
        }
        assert!(nal_rate >= 1e-9, "nalgebra slowest-rate error {nal_rate:e}");
        assert!(nal_ramp >= 1e-10, "nalgebra ramp error {nal_ramp:e}");
        // Eight Kelvins, rates 1e-7 … 1e12 1/s, slow Maxwell flow.
        let kk: Vec<f64> = (0..8).map(|i| 3e5 * (1.0 + 0.5 * i as f64)).collect();
        let ck: Vec<f64> = (0..8)
            .map(|i| kk[i] / 10f64.powf(-7.0 + 19.0 * i as f64 / 7.0))
            .collect();
        let p = ChainParams {
            km: 1e7,
            cm: 1e2,
            kk: &kk,
            ck: &ck,
        };
        let slow = secular_poles(p.km, p.cm, p.kk, p.ck)[0].0;
        let rj = Spectral::new(&p).rates()[0];
        let rn = Spectral::with_eigen(&p, nalgebra_eigen).rates()[0];
        eprintln!(
            "Table 4.1: nalgebra slowest-rate error {nal_rate:.1e}, ramp {nal_ramp:.1e}; \
             8 Kelvins: slowest {slow:e}, Jacobi {rj:e}, nalgebra {rn:e}"
        );
        assert!(
            rel(rj, slow) <= 4.0 * f64::EPSILON,
            "Jacobi {rj:e} vs {slow:e}"
        );
        assert!(rel(rn, slow) >= 10.0, "nalgebra {rn:e} vs {slow:e}");
    }
}
