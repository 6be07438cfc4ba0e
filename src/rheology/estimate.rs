//! Estimators a researcher runs on their own records: a sinusoid's
//! amplitude and phase with standard errors ([`sine_fit`]), the dynamic
//! modulus and phase angle of a cyclic test ([`dynamic_modulus`]), and the
//! thickness of a shear band from a displacement profile ([`shear_band`]).
//!
//! They take plain slices (a history exported from a run, a laboratory
//! file) and are what the rhai `rheo.sine_fit`, `rheo.dynamic_modulus` and
//! `rheo.shear_band` call (`src/script/rheo_api.rs`). The thesis's own
//! estimators (E. K. Gbadam, PhD dissertation, Missouri S&T, section 4.3:
//! eqs. 75–76 for the direct shear test, eqs. 77–78 for the cyclic test) are
//! reproduced beside the least-squares ones so both can be compared.
//!
//! # Numerics
//!
//! Linear fits solve the least-squares problem on the Householder QR of the
//! design matrix (as [`crate::lsq`] does), never on the normal equations,
//! whose condition number is the square of the design's. Columns are scaled
//! to unit norm first, so the rank test on the singular values of R is
//! unit-free (a time in seconds or in microseconds gives the same answer).
//! The one nonlinear fit (the tanh profile of [`shear_band`]) is a small
//! Levenberg–Marquardt iteration whose every step is again a QR solve; the
//! `levenberg-marquardt` crate was not used because its current release is
//! built on nalgebra 0.34, not the 0.35 this crate uses.
//!
//! # Errors
//!
//! No input panics. Every error is an [`EstimateError`] whose message starts
//! with the function's name and says which argument or value is wrong and
//! what was expected; the script layer prefixes `rheo.`.
//!
//! # Adding an estimator
//!
//! Write a function taking slices (and `f64` scalars) that validates its
//! input with the `check_*` helpers below (so its errors read like the
//! others), returns a result struct with a doc comment on every field
//! (value, then its standard error where one exists), and has a test on
//! synthetic data with known answers, noise-free to rounding and noisy with
//! an honest coverage or tolerance check (`tests/estimators.rs`). Then
//! register it in `src/script/rheo_api.rs`, turning the struct into a map.

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// An estimator's refusal of its input: the function's name and what was
/// wrong (`sine_fit: t and x have different lengths (10 and 9)`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{func}: {msg}")]
pub struct EstimateError {
    /// The estimator that refused (`sine_fit`, `dynamic_modulus`, `shear_band`).
    pub func: &'static str,
    /// What was wrong, naming the argument and the value.
    pub msg: String,
}

type Res<T> = Result<T, EstimateError>;

fn fail<T>(func: &'static str, msg: impl Into<String>) -> Res<T> {
    Err(EstimateError {
        func,
        msg: msg.into(),
    })
}

/// Every value finite; the error names the first that is not.
fn check_finite(func: &'static str, what: &str, xs: &[f64]) -> Res<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => fail(
            func,
            format!("{what}[{i}] is {:?}, expected a finite number", xs[i]),
        ),
        None => Ok(()),
    }
}

fn check_same_len(func: &'static str, a: (&str, &[f64]), b: (&str, &[f64])) -> Res<()> {
    if a.1.len() != b.1.len() {
        return fail(
            func,
            format!(
                "{} and {} have different lengths ({} and {})",
                a.0,
                b.0,
                a.1.len(),
                b.1.len()
            ),
        );
    }
    Ok(())
}

fn check_freq(func: &'static str, f_hz: f64) -> Res<()> {
    if !(f_hz.is_finite() && f_hz > 0.0) {
        return fail(
            func,
            format!("f_hz is {f_hz:?}, expected a finite frequency > 0 (in Hz)"),
        );
    }
    Ok(())
}

/// Wraps degrees into (−180, 180].
fn wrap_deg(d: f64) -> f64 {
    let w = d - 360.0 * (d / 360.0).round();
    if w <= -180.0 {
        w + 360.0
    } else if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

// ---------------------------------------------------------------- linear LSQ

/// Singular values of the column-scaled R below `RCOND`·σ_max mean the
/// samples do not determine the fit (a column is a combination of others,
/// or only rounding noise).
const RCOND: f64 = 1e-10;

/// A linear least-squares solution with its covariance.
struct Linear {
    beta: Vec<f64>,
    /// s²(XᵀX)⁻¹, s² = RSS/(n − p).
    cov: DMatrix<f64>,
    rss: f64,
}

/// Least squares of `x ≈ X β` on the QR of `X` with column j divided by
/// `scale[j]`, the size its entries would have if it carried information
/// (e.g. 1 for cos ωt, max |t| for t − t̄). Scaling by that rather than by
/// the column's own norm makes the rank test unit-free and still catches a
/// column that is only rounding (sin ωt sampled at its zeros, t − t̄ for
/// equal times). `None` when X is rank-deficient to [`RCOND`] or a scale is
/// not positive. Needs `n > p` rows (checked by the callers, whose errors
/// say which data).
fn linear_lsq(design: &DMatrix<f64>, scale: &[f64], x: &[f64]) -> Option<Linear> {
    let (n, p) = design.shape();
    debug_assert!(n > p && scale.len() == p);
    if scale.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
        return None;
    }
    let xs = DMatrix::from_fn(n, p, |i, j| design[(i, j)] / scale[j]);
    // nalgebra's SVD need not terminate on NaN: refuse before it.
    if xs.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let qr = xs.clone().qr();
    let r = qr.r();
    let sv = r.singular_values();
    if sv.min() <= RCOND * sv.max() {
        return None;
    }
    let mut qtx = DVector::from_column_slice(x);
    qr.q_tr_mul(&mut qtx);
    let top = qtx.rows(0, p).into_owned();
    let bs = r.solve_upper_triangular(&top)?;
    // The residual from the data (not from Qᵀx's tail): exact zero fits stay zero.
    let fitted = &xs * &bs;
    let rss: f64 = x
        .iter()
        .zip(fitted.iter())
        .map(|(a, b)| (a - b) * (a - b))
        .sum();
    let rinv = r.solve_upper_triangular(&DMatrix::identity(p, p))?;
    let s2 = rss / (n - p) as f64;
    // (XᵀX)⁻¹ = R⁻¹R⁻ᵀ for the scaled X; unscale both sides: Cov(β) = S Cov(βs) S.
    let cov_s = &rinv * rinv.transpose() * s2;
    let cov = DMatrix::from_fn(p, p, |i, j| cov_s[(i, j)] / (scale[i] * scale[j]));
    let beta = (0..p).map(|j| bs[j] / scale[j]).collect();
    Some(Linear { beta, cov, rss })
}

// ------------------------------------------------------------------ sine fit

/// The fit `x(t) = offset + drift·t + A·sin(ωt + φ)` of [`sine_fit`],
/// each value with one standard error.
#[derive(Clone, Debug, PartialEq)]
pub struct SineFit {
    /// A ≥ 0.
    pub amplitude: f64,
    /// φ in degrees, in (−180, 180]: x = offset + A·sin(ωt + φ), so a
    /// signal that lags `sin ωt` has φ < 0.
    pub phase: f64,
    /// The mean level at t = 0.
    pub offset: f64,
    /// The linear drift (units of x per unit of t); 0 when not fitted.
    pub drift: f64,
    /// Standard error of `amplitude`.
    pub amplitude_err: f64,
    /// Standard error of `phase`, in degrees (infinite when A = 0 exactly:
    /// the phase is then undetermined).
    pub phase_err: f64,
    /// Standard error of `offset`.
    pub offset_err: f64,
    /// Standard error of `drift`; 0 when not fitted.
    pub drift_err: f64,
    /// Root mean square of the residuals, √(RSS/n).
    pub rms: f64,
    /// Number of samples.
    pub n: usize,
}

/// Fits `x(t) = offset [+ drift·t] + a·cos ωt + b·sin ωt`, ω = 2π `f_hz`,
/// by linear least squares, and reports it as `offset [+ drift·t] +
/// A·sin(ωt + φ)` with `A = √(a² + b²)` and `φ = atan2(a, b)` in degrees,
/// in (−180, 180].
///
/// `drift` adds the linear term: in a cyclic test the strain ratchets
/// (permanent strain accumulates) and a fit without it biases the amplitude
/// and phase. The samples need not be evenly spaced nor sorted, and need not
/// span whole cycles.
///
/// Uncertainties are one standard error from the covariance
/// `s²(XᵀX)⁻¹`, `s² = RSS/(n − p)` (p = 3, or 4 with drift), which assumes
/// independent errors of equal variance. A and φ get theirs to first order:
/// `var A = (a² Vaa + 2ab Vab + b² Vbb)/A²`,
/// `var φ = (b² Vaa − 2ab Vab + a² Vbb)/A⁴` (reliable when A is several
/// times its error). Internally the drift column is `t − t̄` (so a record
/// far from t = 0 stays well conditioned) and the offset at t = 0 and its
/// error are recovered from it exactly.
///
/// Errors: `t` and `x` of different lengths, no more samples than
/// parameters (the errors need n > p), a non-finite value, `f_hz` not a
/// finite number > 0, or times that do not determine the fit (all equal, or
/// sampled only where sin ωt = 0).
pub fn sine_fit(t: &[f64], x: &[f64], f_hz: f64, drift: bool) -> Result<SineFit, EstimateError> {
    sine_fit_named("sine_fit", ("t", t), ("x", x), f_hz, drift)
}

/// [`sine_fit`] with the caller's function and argument names in its errors.
fn sine_fit_named(
    func: &'static str,
    (tn, t): (&str, &[f64]),
    (xn, x): (&str, &[f64]),
    f_hz: f64,
    drift: bool,
) -> Res<SineFit> {
    check_same_len(func, (tn, t), (xn, x))?;
    check_freq(func, f_hz)?;
    check_finite(func, tn, t)?;
    check_finite(func, xn, x)?;
    let p = if drift { 4 } else { 3 };
    let n = t.len();
    if n <= p {
        return fail(
            func,
            format!(
                "{xn} has {n} samples, expected more than {p} (the parameters of the fit{})",
                if drift { " with drift" } else { "" }
            ),
        );
    }
    let w = 2.0 * PI * f_hz;
    let tm = t.iter().sum::<f64>() / n as f64;
    if let Some(i) = t
        .iter()
        .position(|&ti| !(w * ti).is_finite() || !tm.is_finite())
    {
        return fail(
            func,
            format!(
                "2π·f_hz·{tn}[{i}] = 2π·{f_hz:?}·{:?} (or the mean of {tn}) overflows, \
                 expected times and frequency whose product is a finite phase",
                t[i]
            ),
        );
    }
    // Columns: 1, [t − t̄], cos ωt, sin ωt.
    let design = DMatrix::from_fn(n, p, |i, j| {
        let k = if drift {
            j
        } else if j == 0 {
            0
        } else {
            j + 1
        };
        match k {
            0 => 1.0,
            1 => t[i] - tm,
            2 => (w * t[i]).cos(),
            _ => (w * t[i]).sin(),
        }
    });
    let tmax = t.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let scale: Vec<f64> = (0..p)
        .map(|j| if drift && j == 1 { tmax } else { 1.0 })
        .collect();
    let Some(fit) = linear_lsq(&design, &scale, x) else {
        return fail(
            func,
            format!(
                "the times {tn} do not determine a sine of {f_hz} Hz (all equal, \
                 or only at zeros of the sine, or too few distinct times)"
            ),
        );
    };
    let (ia, ib) = (p - 2, p - 1);
    let (a, b) = (fit.beta[ia], fit.beta[ib]);
    let (vaa, vbb, vab) = (fit.cov[(ia, ia)], fit.cov[(ib, ib)], fit.cov[(ia, ib)]);
    let amp = a.hypot(b);
    let phase = wrap_deg(a.atan2(b).to_degrees());
    let (amplitude_err, phase_err) = if amp > 0.0 {
        let va = (a * a * vaa + 2.0 * a * b * vab + b * b * vbb) / (amp * amp);
        let vp = (b * b * vaa - 2.0 * a * b * vab + a * a * vbb) / amp.powi(4);
        (va.max(0.0).sqrt(), vp.max(0.0).sqrt().to_degrees())
    } else {
        // A = 0 exactly: first order gives nothing; half the trace is the
        // spread of A, and the phase is undetermined.
        (((vaa + vbb) / 2.0).max(0.0).sqrt(), f64::INFINITY)
    };
    // offset = c − d·t̄ with its variance from the 2×2 block of (c, d).
    let (offset, offset_var, d, d_err) = if drift {
        let (c, d) = (fit.beta[0], fit.beta[1]);
        let v = fit.cov[(0, 0)] + tm * tm * fit.cov[(1, 1)] - 2.0 * tm * fit.cov[(0, 1)];
        (c - d * tm, v, d, fit.cov[(1, 1)].max(0.0).sqrt())
    } else {
        (fit.beta[0], fit.cov[(0, 0)], 0.0, 0.0)
    };
    Ok(SineFit {
        amplitude: amp,
        phase,
        offset,
        drift: d,
        amplitude_err,
        phase_err,
        offset_err: offset_var.max(0.0).sqrt(),
        drift_err: d_err,
        rms: (fit.rss / n as f64).sqrt(),
        n,
    })
}

// ----------------------------------------------------------- dynamic modulus

/// Which fits of [`dynamic_modulus`] include a linear drift.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DynamicOptions {
    /// Drift in the strain fit (default `true`: strain ratchets in a cyclic
    /// test, and an unfitted ratchet biases the strain amplitude and phase).
    pub strain_drift: bool,
    /// Drift in the stress fit (default `false`: the applied stress is
    /// controlled and does not creep).
    pub stress_drift: bool,
}

impl Default for DynamicOptions {
    fn default() -> Self {
        DynamicOptions {
            strain_drift: true,
            stress_drift: false,
        }
    }
}

/// The dynamic modulus and phase angle of a cyclic record
/// ([`dynamic_modulus`]).
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicModulus {
    /// |E*| = σ_amp/ε_amp from the sine fits.
    pub e_star: f64,
    /// Standard error of `e_star` (relative errors of the amplitudes in
    /// quadrature).
    pub e_star_err: f64,
    /// δ = φ_σ − φ_ε in degrees, in (−180, 180]; 0 < δ < 90 when strain lags
    /// stress as in a viscoelastic solid.
    pub delta: f64,
    /// Standard error of `delta`, degrees (phase errors in quadrature).
    pub delta_err: f64,
    /// Storage modulus E′ = E* cos δ.
    pub storage: f64,
    /// Loss modulus E″ = E* sin δ.
    pub loss: f64,
    /// δ in degrees from the energy dissipated per cycle, in [−90, 90]
    /// (see [`dynamic_modulus`]).
    pub delta_energy: f64,
    /// Mean over whole cycles of the thesis's eq. 77,
    /// (σ_max − σ_min)/(ε_max − ε_min).
    pub e_star_peak: f64,
    /// Mean over whole cycles of the thesis's eq. 78, δ = 360° f Δt, degrees.
    pub delta_peak_lag: f64,
    /// Eq. 77 in each whole cycle.
    pub e_star_peak_cycles: Vec<f64>,
    /// Eq. 78 in each whole cycle, degrees, each in (−180, 180].
    pub delta_peak_lag_cycles: Vec<f64>,
    /// The number of whole cycles the energy and peak estimators used.
    pub cycles: usize,
    /// The stress fit.
    pub stress: SineFit,
    /// The strain fit.
    pub strain: SineFit,
}

/// The dynamic (complex) modulus of a cyclic test at frequency `f_hz` from
/// stress and strain sampled at times `t`, by three estimators:
///
/// * **sine fits** (the reference): [`sine_fit`] of stress and of strain,
///   `E* = σ_amp/ε_amp`, `δ = φ_σ − φ_ε`, with standard errors propagated
///   from the fits (taken as independent); `E′ = E* cos δ`, `E″ = E* sin δ`.
///   Drift is fitted in the strain and not in the stress by default
///   ([`DynamicOptions`]).
/// * **energy**: the work per cycle `W = ∮σ dε` over the whole cycles from
///   `t[0]` (trapezoids, the last one cut at the end of the last whole cycle
///   by linear interpolation), with stress and strain less their fitted
///   offset and drift, gives `sin δ = W/(π σ_amp ε_amp)`. Trapezoids
///   make W low by the factor `sin h/h`, h = ω Δt, on evenly sampled
///   sines (0.07 % at 100 samples per cycle, 0.01° of δ at δ = 20°). The ratio is
///   clamped to [−1, 1] so the result is never NaN (noise can push it past
///   1 when δ is near 90°); it cannot tell δ from 180° − δ.
/// * **peaks** (the thesis's eqs. 77–78): in each whole cycle
///   `E* = (σ_max − σ_min)/(ε_max − ε_min)` over the samples, and
///   `δ = 360° f Δt` with Δt the time from the stress peak (maximum) to the
///   strain peak, wrapped into (−180°, 180°]; each peak time is refined by
///   the parabola through the highest sample and its two neighbours. The
///   strain is detrended by the fitted drift first. This is the thesis's
///   estimator: it rests on a few samples per cycle, so noise widens each
///   range by the extreme noise (biasing E*, low when the strain is the
///   noisier) and, the peaks being flat, moves the peak times far: δ
///   scatters by degrees per cycle and can come out negative where the
///   fits are good to a tenth of a degree. Prefer the fits on noisy data.
///
/// `t` must be strictly increasing and span at least one whole cycle with
/// at least 4 samples in each cycle; errors also for the conditions of
/// [`sine_fit`] (with `stress` or `strain` named), for a zero strain
/// amplitude (E* is a ratio), or a cycle with no strain range.
pub fn dynamic_modulus(
    t: &[f64],
    stress: &[f64],
    strain: &[f64],
    f_hz: f64,
    opts: DynamicOptions,
) -> Result<DynamicModulus, EstimateError> {
    const F: &str = "dynamic_modulus";
    check_same_len(F, ("t", t), ("stress", stress))?;
    check_same_len(F, ("t", t), ("strain", strain))?;
    check_freq(F, f_hz)?;
    check_finite(F, "t", t)?;
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return fail(
            F,
            format!(
                "t must be strictly increasing, but t[{}] = {:?} follows t[{i}] = {:?}",
                i + 1,
                t[i + 1],
                t[i]
            ),
        );
    }
    let sf = sine_fit_named(F, ("t", t), ("stress", stress), f_hz, opts.stress_drift)?;
    let ef = sine_fit_named(F, ("t", t), ("strain", strain), f_hz, opts.strain_drift)?;
    if ef.amplitude <= 0.0 {
        return fail(
            F,
            "the strain amplitude is 0, expected a non-zero strain (E* = σ_amp/ε_amp)",
        );
    }
    let e_star = sf.amplitude / ef.amplitude;
    let e_star_err = e_star
        * ((sf.amplitude_err / sf.amplitude).powi(2) + (ef.amplitude_err / ef.amplitude).powi(2))
            .sqrt();
    let delta = wrap_deg(sf.phase - ef.phase);
    let delta_err = sf.phase_err.hypot(ef.phase_err);
    let dr = delta.to_radians();

    // Whole cycles from t[0]; the small slack keeps a record of exactly k
    // periods (up to rounding) at k cycles.
    let period = 1.0 / f_hz;
    let span = t[t.len() - 1] - t[0];
    let cycles = (span * f_hz * (1.0 + 1e-9)).floor();
    if cycles < 1.0 || !cycles.is_finite() {
        return fail(
            F,
            format!(
                "t spans {:.3} cycles of {f_hz} Hz, expected at least one whole cycle",
                span * f_hz
            ),
        );
    }
    // Before allocating per cycle: a frequency far above the sampling rate
    // would otherwise ask for more cycles than there are samples.
    if cycles * 4.0 > t.len() as f64 {
        return fail(
            F,
            format!(
                "t spans {cycles} whole cycles of {f_hz} Hz with {} samples, expected at \
                 least 4 samples per cycle for the peak estimators",
                t.len()
            ),
        );
    }
    let cycles = cycles as usize;
    let t_end = (t[0] + cycles as f64 * period).min(t[t.len() - 1]);
    // Detrended signals: the closed loop's area does not depend on offsets.
    let s: Vec<f64> = stress
        .iter()
        .zip(t)
        .map(|(v, ti)| v - sf.offset - sf.drift * ti)
        .collect();
    let e: Vec<f64> = strain
        .iter()
        .zip(t)
        .map(|(v, ti)| v - ef.offset - ef.drift * ti)
        .collect();

    let work = loop_work(t, &s, &e, t_end) / cycles as f64;
    let sin_d = (work / (PI * sf.amplitude * ef.amplitude)).clamp(-1.0, 1.0);
    let delta_energy = sin_d.asin().to_degrees();

    let mut e_peak = Vec::with_capacity(cycles);
    let mut d_peak = Vec::with_capacity(cycles);
    for k in 0..cycles {
        let (a, b) = (t[0] + k as f64 * period, t[0] + (k + 1) as f64 * period);
        let lo = t.partition_point(|&x| x < a);
        // Half-open windows, the last one closed at the record's end.
        let hi = if k + 1 == cycles {
            t.partition_point(|&x| x <= b + 1e-9 * period)
        } else {
            t.partition_point(|&x| x < b)
        };
        if hi < lo + 4 {
            return fail(
                F,
                format!(
                    "cycle {k} (t from {a:?} to {b:?}) has {} samples, expected at least 4 \
                     per cycle for the peak estimators",
                    hi - lo
                ),
            );
        }
        let (si, smin, smax) = extremes(&s[lo..hi]);
        let (ei, emin, emax) = extremes(&e[lo..hi]);
        if emax <= emin {
            return fail(
                F,
                format!("strain has no range in cycle {k} (t from {a:?}), expected ε_max > ε_min"),
            );
        }
        e_peak.push((smax - smin) / (emax - emin));
        let dt = peak_time(t, &e, lo + ei) - peak_time(t, &s, lo + si);
        d_peak.push(wrap_deg(360.0 * f_hz * dt));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    Ok(DynamicModulus {
        e_star,
        e_star_err,
        delta,
        delta_err,
        storage: e_star * dr.cos(),
        loss: e_star * dr.sin(),
        delta_energy,
        e_star_peak: mean(&e_peak),
        delta_peak_lag: mean(&d_peak),
        e_star_peak_cycles: e_peak,
        delta_peak_lag_cycles: d_peak,
        cycles,
        stress: sf,
        strain: ef,
    })
}

/// ∫σ dε by trapezoids from `t[0]` to `t_end` (≤ the last time), the last
/// interval cut at `t_end` by linear interpolation.
fn loop_work(t: &[f64], s: &[f64], e: &[f64], t_end: f64) -> f64 {
    let mut w = 0.0;
    for i in 0..t.len() - 1 {
        if t[i] >= t_end {
            break;
        }
        let (s1, e1) = if t[i + 1] <= t_end {
            (s[i + 1], e[i + 1])
        } else {
            let f = (t_end - t[i]) / (t[i + 1] - t[i]);
            (s[i] + f * (s[i + 1] - s[i]), e[i] + f * (e[i + 1] - e[i]))
        };
        w += 0.5 * (s[i] + s1) * (e1 - e[i]);
    }
    w
}

/// Index of the maximum, minimum and maximum of a non-empty slice.
fn extremes(v: &[f64]) -> (usize, f64, f64) {
    let mut imax = 0;
    let mut min = v[0];
    for (i, &x) in v.iter().enumerate() {
        if x > v[imax] {
            imax = i;
        }
        min = min.min(x);
    }
    (imax, min, v[imax])
}

/// The time of the peak at sample `i`: the vertex of the parabola through
/// samples i−1, i, i+1 when `i` is a local maximum with both neighbours,
/// else `t[i]`. Handles uneven spacing.
fn peak_time(t: &[f64], v: &[f64], i: usize) -> f64 {
    if i == 0 || i + 1 >= t.len() || v[i] < v[i - 1] || v[i] < v[i + 1] {
        return t[i];
    }
    // Newton form p = v0 + d1 (t − t0) + c (t − t0)(t − t1); p' = 0 at the vertex.
    let (t0, t1, t2) = (t[i - 1], t[i], t[i + 1]);
    let d1 = (v[i] - v[i - 1]) / (t1 - t0);
    let d2 = (v[i + 1] - v[i]) / (t2 - t1);
    let c = (d2 - d1) / (t2 - t0);
    if c.is_nan() || c >= 0.0 {
        return t1; // flat top: no curvature to place the peak
    }
    (0.5 * (t0 + t1) - d1 / (2.0 * c)).clamp(t0, t2)
}

// ---------------------------------------------------------------- shear band

/// Ratio of the 10–90 % width of a linear ramp to its width: a uniform
/// shear of width L has its 10–90 % width 0.8 L.
pub const RAMP_10_90: f64 = 0.8;

/// The tanh profile fitted by [`shear_band`],
/// `u(y) = u0 + (Δu/2)(1 + tanh((y − yc)/w))`.
#[derive(Clone, Debug, PartialEq)]
pub struct ShearBand {
    /// The band's thickness L for eq. 75 (γ = Δu/L): the width of the
    /// uniform shear (linear ramp) with the same 10–90 % width as the
    /// fitted profile, `thickness_10_90 / 0.8 = 2.5 w atanh 0.8 ≈ 2.747 w`.
    pub thickness: f64,
    /// The width over which the fitted profile goes from 10 % to 90 % of
    /// Δu, `2 w atanh 0.8 ≈ 2.197 w`.
    pub thickness_10_90: f64,
    /// yc, where the profile is halfway.
    pub centre: f64,
    /// Δu, the displacement across the band (signed: negative when u falls
    /// with y).
    pub du: f64,
    /// u0, the displacement on the low-y side.
    pub u0: f64,
    /// w > 0, the tanh width.
    pub w: f64,
    /// Standard error of `thickness` (and, relatively, of `thickness_10_90`
    /// and `w`), from the covariance s²(JᵀJ)⁻¹ at the fit, s² = RSS/(n − 4);
    /// infinite when the fit does not determine w.
    pub thickness_err: f64,
    /// Standard error of `centre`.
    pub centre_err: f64,
    /// Standard error of `du`.
    pub du_err: f64,
    /// Root mean square of the residuals, √(RSS/n).
    pub rms: f64,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
}

/// The thickness of a shear band from a displacement profile: positions
/// `y` across the band and displacements `u` along it (e.g. the mean
/// horizontal displacement of the balls in thin layers across a shear
/// box), any order.
///
/// Fits `u = u0 + (Δu/2)(1 + tanh((y − yc)/w))` by nonlinear least squares
/// (Levenberg–Marquardt with Marquardt's scaling, on y and u scaled to unit
/// span, w kept positive as e^s). The start is robust to noise: u0 and
/// u0 + Δu from the means of the lowest and highest tenth of the points in
/// y, yc the median of the points where u crosses halfway, and w from the
/// area between the profile and the step at yc, which is Δu·w·ln 2 for a
/// tanh (a signed sum, so noise averages out, where a steepest slope from
/// noisy neighbours would not).
///
/// The thickness is measured on the fitted profile: `thickness_10_90` is the
/// width over which it rises from 10 % to 90 % of Δu, and `thickness` the
/// width of a uniform shear (a linear ramp) with that same 10–90 % width
/// (`thickness_10_90/0.8`), so that a band sheared uniformly over L reports
/// about L (1.05–1.09 L in the tests, with plateaus 4.5 to 1 L long: a tanh
/// fitted to a ramp is a little wider at 10–90 % than the ramp). The
/// thesis's eq. 75, γ = h/L, and eq. 76, ε_y = v/L, use `thickness` as L.
/// The errors are the fit's first-order standard errors, assuming
/// independent residuals of equal variance.
///
/// A step sharper than the spacing of the points fits with w below that
/// spacing: the thickness is then only known to be smaller.
///
/// Errors: fewer than 5 points, `y` and `u` of different lengths, a
/// non-finite value, all `y` equal, no change in `u`, or a fitted 10–90 %
/// width larger than the span of `y` (a profile with no plateau: the band,
/// if any, is wider than the data).
pub fn shear_band(y: &[f64], u: &[f64]) -> Result<ShearBand, EstimateError> {
    const F: &str = "shear_band";
    check_same_len(F, ("y", y), ("u", u))?;
    let n = y.len();
    if n < 5 {
        return fail(
            F,
            format!("the profile has {n} points, expected at least 5 (the fit has 4 parameters)"),
        );
    }
    check_finite(F, "y", y)?;
    check_finite(F, "u", u)?;
    let (ylo, yhi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (ulo, uhi) = u
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if yhi <= ylo {
        return fail(
            F,
            format!("all positions y are {ylo:?}, expected a spread across the band"),
        );
    }
    if uhi <= ulo {
        return fail(
            F,
            format!("all displacements u are {ulo:?}, expected a change across the band"),
        );
    }
    // Unit scale: tolerances and the damping parameter are then unit-free.
    let (ym, ys) = (0.5 * (ylo + yhi), yhi - ylo);
    let us = uhi - ulo;
    if !(ys.is_finite() && us.is_finite()) {
        return fail(F, "the spread of y or of u overflows");
    }
    let mut pts: Vec<(f64, f64)> = y
        .iter()
        .zip(u)
        .map(|(&a, &b)| ((a - ym) / ys, (b - ulo) / us))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let p0 = tanh_start(&pts);
    let (p, rss, iterations) = levenberg_marquardt(&pts, p0);
    let w = ys * p[3].exp();
    let t1090 = 2.0 * w * 0.8f64.atanh();
    let thickness = t1090 / RAMP_10_90;
    // Errors of [u0, Δu, yc, ln w] (unit-scaled) from the Jacobian at the fit.
    let sd = tanh_errors(&pts, &p, rss).unwrap_or([f64::INFINITY; 4]);
    let band = ShearBand {
        thickness,
        thickness_err: thickness * sd[3],
        centre_err: ys * sd[2],
        du_err: us * sd[1],
        thickness_10_90: t1090,
        centre: ym + ys * p[2],
        du: us * p[1],
        u0: ulo + us * p[0],
        w,
        rms: us * (rss / n as f64).sqrt(),
        iterations,
    };
    if ![band.thickness, band.centre, band.du, band.u0, band.rms]
        .iter()
        .all(|v| v.is_finite())
    {
        return fail(F, "the tanh fit did not converge to finite values");
    }
    // A 10–90 % width beyond the data is an extrapolation, not a measurement
    // (a profile sheared throughout, with no plateau on either side).
    if t1090 > ys {
        return fail(
            F,
            format!(
                "the fitted band is wider (10–90 % width {t1090:e}) than the profile \
                 (y spans {ys:e}): no plateau on either side, expected positions that \
                 reach past the band"
            ),
        );
    }
    Ok(band)
}

/// Standard errors of the parameters `[u0, Δu, yc, ln w]` at `p`, from
/// s²(JᵀJ)⁻¹ = s² R⁻¹R⁻ᵀ with J = QR; `None` when R is singular.
fn tanh_errors(pts: &[(f64, f64)], p: &[f64; 4], rss: f64) -> Option<[f64; 4]> {
    let n = pts.len();
    let jac = DMatrix::from_fn(n, 4, |i, j| tanh_model(pts[i].0, p).1[j]);
    let r = jac.qr().r();
    let rinv = r.solve_upper_triangular(&DMatrix::identity(4, 4))?;
    let cov = &rinv * rinv.transpose() * (rss / (n - 4) as f64);
    let sd = [0, 1, 2, 3].map(|j| cov[(j, j)].max(0.0).sqrt());
    sd.iter().all(|v| v.is_finite()).then_some(sd)
}

/// Bounds on s = ln w (unit-scaled y): a step sharper than 1e-9 of the span
/// or a tanh 1e3 spans wide is the end of what the data can say.
const LN_W_RANGE: (f64, f64) = (-20.7, 6.9);

/// The starting parameters `[u0, Δu, yc, ln w]` from sorted unit-scaled points.
fn tanh_start(pts: &[(f64, f64)]) -> [f64; 4] {
    let n = pts.len();
    let k = (n / 10).max(1);
    let lo = pts[..k].iter().map(|p| p.1).sum::<f64>() / k as f64;
    let hi = pts[n - k..].iter().map(|p| p.1).sum::<f64>() / k as f64;
    let mut du = hi - lo;
    if du == 0.0 {
        du = 1.0; // ends level (a bump): any start, the fit decides
    }
    let mid = lo + 0.5 * du;
    let mut cross: Vec<f64> = pts
        .windows(2)
        .filter(|w| (w[0].1 - mid) * (w[1].1 - mid) <= 0.0 && w[0].1 != w[1].1)
        .map(|w| w[0].0 + (mid - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0))
        .collect();
    cross.sort_by(f64::total_cmp);
    let yc = if cross.is_empty() {
        0.0
    } else {
        cross[cross.len() / 2]
    };
    // ∫ (u − step) dy, signed towards the step, = Δu·w·ln 2 for a tanh.
    let mut area = 0.0;
    for w in pts.windows(2) {
        let dev = |p: &(f64, f64)| {
            if p.0 < yc {
                (p.1 - lo) / du
            } else {
                (hi - p.1) / du
            }
        };
        area += 0.5 * (dev(&w[0]) + dev(&w[1])) * (w[1].0 - w[0].0);
    }
    let w = (area / 2f64.ln()).clamp(1e-3, 1.0);
    [lo, du, yc, w.ln()]
}

/// Model value and gradient in `[u0, Δu, yc, s]`, w = e^s.
fn tanh_model(y: f64, p: &[f64; 4]) -> (f64, [f64; 4]) {
    let w = p[3].exp();
    let z = (y - p[2]) / w;
    let th = z.tanh();
    let sech2 = 1.0 - th * th;
    let half = 0.5 * p[1];
    (
        p[0] + half * (1.0 + th),
        [1.0, 0.5 * (1.0 + th), -half * sech2 / w, -half * sech2 * z],
    )
}

fn tanh_rss(pts: &[(f64, f64)], p: &[f64; 4]) -> f64 {
    pts.iter()
        .map(|&(y, u)| {
            let r = tanh_model(y, p).0 - u;
            r * r
        })
        .sum()
}

/// Levenberg–Marquardt from `p`: each step minimises ‖J δ + r‖² + λ‖D δ‖²
/// through the QR of [J; √λ D] (D: the largest column norms of J seen, as
/// in Moré's MINPACK scaling). Returns the parameters, RSS and iterations.
fn levenberg_marquardt(pts: &[(f64, f64)], mut p: [f64; 4]) -> ([f64; 4], f64, usize) {
    let n = pts.len();
    let mut cost = tanh_rss(pts, &p);
    let mut lambda: f64 = 1e-3;
    let mut dscale = [0.0f64; 4];
    let mut it = 0;
    while it < 200 && cost > 0.0 {
        it += 1;
        let mut jac = DMatrix::zeros(n + 4, 4);
        let mut rhs = DVector::zeros(n + 4);
        for (i, &(y, u)) in pts.iter().enumerate() {
            let (m, g) = tanh_model(y, &p);
            for j in 0..4 {
                jac[(i, j)] = g[j];
            }
            rhs[i] = u - m;
        }
        for (j, d) in dscale.iter_mut().enumerate() {
            *d = d.max(jac.view((0, j), (n, 1)).norm()).max(1e-12);
        }
        // Raise λ until a step lowers the cost (or λ says the start is a minimum).
        let mut improved = false;
        while lambda < 1e16 {
            for j in 0..4 {
                jac[(n + j, j)] = lambda.sqrt() * dscale[j];
            }
            if let Some(step) = qr_solve(&jac, &rhs) {
                let mut q = p;
                for j in 0..4 {
                    q[j] += step[j];
                }
                q[3] = q[3].clamp(LN_W_RANGE.0, LN_W_RANGE.1);
                let c = tanh_rss(pts, &q);
                if c.is_finite() && c < cost {
                    let gain = cost - c;
                    let small = (0..4).all(|j| step[j].abs() * dscale[j] <= 1e-12);
                    p = q;
                    cost = c;
                    lambda = (lambda * 0.3).max(1e-12);
                    improved = gain > 1e-15 * cost && !small;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    (p, cost, it)
}

/// Least squares `A δ ≈ b` by Householder QR; `None` when R is singular.
fn qr_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let p = a.ncols();
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    qr.r().solve_upper_triangular(&qtb.rows(0, p).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_the_half_open_interval() {
        assert_eq!(wrap_deg(180.0), 180.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(540.0), 180.0);
        assert!((wrap_deg(-190.0) - 170.0).abs() < 1e-12);
        assert!((wrap_deg(359.0) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn parabola_vertex_of_uneven_samples() {
        // v = 3 − 2 (t − 0.37)²: the vertex is exact for a parabola.
        let t = [0.0, 0.25, 0.6, 1.0];
        let v: Vec<f64> = t
            .iter()
            .map(|x| 3.0 - 2.0 * (x - 0.37f64).powi(2))
            .collect();
        assert!((peak_time(&t, &v, 1) - 0.37).abs() < 1e-14);
        // An end sample is its own peak.
        assert_eq!(peak_time(&t, &v, 0), 0.0);
    }

    #[test]
    fn loop_work_of_a_circle_is_its_area() {
        // σ = sin, ε = −cos over one turn traces a unit circle counter-clockwise
        // in (ε, σ): ∮σ dε = π (to the trapezoids' O(h²)). A cut past the end
        // of the samples is the whole loop.
        let n = 2001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let s: Vec<f64> = t.iter().map(|x| (2.0 * PI * x).sin()).collect();
        let e: Vec<f64> = t.iter().map(|x| -(2.0 * PI * x).cos()).collect();
        let w = loop_work(&t, &s, &e, 1.0);
        assert!((w - PI).abs() < 1e-5, "{w}");
        let half = loop_work(&t, &s, &e, 0.5);
        assert!((half - PI / 2.0).abs() < 1e-5, "{half}");
    }
}
