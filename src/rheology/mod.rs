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
//!
//! # Layout
//!
//! The submodules are private and everything public of them is re-exported
//! here, except [`estimate`], the estimators for a user's own records (sine
//! fits, dynamic modulus, shear-band thickness), and [`tts`], the
//! time–temperature superposition of rheometer data, which are public as
//! modules.
//!
//! * `chain.rs`: [`Chain`], its validation and normalization;
//! * `frequency.rs`: complex compliance and modulus, steady sine response;
//! * `relax.rs`: [`RelaxSpectrum`], relaxation function, Dirac term, ramp;
//! * `creep.rs`: [`CreepSpectrum`], creep compliance;
//! * `roots.rs`: the bracketed root finder both spectra use;
//! * `table.rs`: [`TABLE_4_1`] and [`table_4_1`];
//! * `estimate.rs`: [`estimate`], estimators for measured or simulated records;
//! * `tts.rs`: [`tts`], time–temperature superposition: isotherms, shifts,
//!   the WLF fit and the master curve;
//! * `fit.rs`: [`fit`], a generalized Burgers model fitted to G′, G″ by the
//!   objective of thesis eq. 46;
//! * `tests.rs`: test helpers and the random-chain Laplace-transform check.

mod chain;
mod creep;
pub mod estimate;
pub mod fit;
mod frequency;
mod relax;
mod roots;
mod table;
#[cfg(test)]
mod tests;
pub mod tts;

pub use chain::{Chain, MERGE_RTOL, PARAM_RANGE};
pub use creep::CreepSpectrum;
pub use relax::RelaxSpectrum;
pub use table::{table_4_1, TABLE_4_1};
