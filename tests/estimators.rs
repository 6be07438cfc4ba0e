//! The estimators of `rpfc::rheology::estimate` and their rhai faces
//! (`rheo.sine_fit`, `rheo.dynamic_modulus`, `rheo.shear_band`) on synthetic
//! records with known answers: exact on noise-free data, honest coverage of
//! the reported standard errors on noisy data, the thesis's peak estimators
//! (eqs. 77–78) and the shear-band thickness (for eq. 75), and the errors.

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rpfc::rheology::estimate::{
    dynamic_modulus, shear_band, sine_fit, DynamicOptions, EstimateError,
};
use std::f64::consts::PI;
mod common;
use common::{eval_f64, run, session};

/// A standard normal deviate (Box–Muller; `rand` alone has no normal).
fn normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]: ln never sees 0
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// Angle difference in degrees, wrapped into (−180, 180].
fn dang(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

// ------------------------------------------------------------- a. sine fit

/// Sample times: 120 over ~4.8 cycles of 1.3 Hz, unevenly spaced (jitter of
/// ±0.3 of the mean spacing), as an exported history with variable steps.
fn times(rng: &mut StdRng) -> Vec<f64> {
    let (n, span) = (120, 3.7);
    let h = span / n as f64;
    (0..n)
        .map(|i| (i as f64 + 0.3 * (2.0 * rng.random::<f64>() - 1.0)) * h)
        .collect()
}

#[test]
fn sine_fit_is_exact_on_noise_free_data() {
    let mut rng = StdRng::seed_from_u64(1);
    let (f, amp, ph, off, dr): (f64, f64, f64, f64, f64) = (1.3, 2.0, -123.4, 0.4, 0.15);
    let w = 2.0 * PI * f;
    let t = times(&mut rng);
    for drift in [false, true] {
        let d = if drift { dr } else { 0.0 };
        let x: Vec<f64> = t
            .iter()
            .map(|&t| off + d * t + amp * (w * t + ph.to_radians()).sin())
            .collect();
        let r = sine_fit(&t, &x, f, drift).unwrap();
        assert!((r.amplitude - amp).abs() <= 1e-12 * amp, "{r:?}");
        assert!(dang(r.phase, ph).abs() <= 1e-12 * 180.0, "{r:?}");
        assert!((r.offset - off).abs() <= 1e-12, "{r:?}");
        assert!((r.drift - d).abs() <= 1e-12, "{r:?}");
        assert!(r.rms <= 1e-12 && r.amplitude_err <= 1e-12, "{r:?}");
        assert_eq!(r.n, t.len());
        if !drift {
            assert_eq!((r.drift, r.drift_err), (0.0, 0.0));
        }
    }
    // A record far from t = 0 (t in [1000, 1003.7]): the drift column is
    // centred, so the offset extrapolated to t = 0 is still close (the phase
    // of ωt ≈ 8200 rad carries ~1e-13 rad of rounding per sample).
    let t2: Vec<f64> = t.iter().map(|t| t + 1000.0).collect();
    let x: Vec<f64> = t2
        .iter()
        .map(|&t| off + dr * t + amp * (w * t + ph.to_radians()).sin())
        .collect();
    let r = sine_fit(&t2, &x, f, true).unwrap();
    assert!((r.amplitude - amp).abs() <= 1e-9, "{r:?}");
    assert!(dang(r.phase, ph).abs() <= 1e-8, "{r:?}");
    assert!((r.drift - dr).abs() <= 1e-9, "{r:?}");
    assert!((r.offset - off).abs() <= 1e-6, "{r:?}");
}

/// Over 200 seeds the true value lies within one reported standard error
/// in a fraction near 0.683 (accepted: 0.55 … 0.80, about ±4 binomial
/// standard deviations of 0.033) and within three in a fraction near 0.997
/// (accepted: > 0.98), for amplitude, phase, offset and drift, with and
/// without the drift term.
#[test]
fn sine_fit_errors_cover_the_truth() {
    let (f, amp, ph, off, dr, noise): (f64, f64, f64, f64, f64, f64) =
        (1.3, 2.0, 35.0, 0.4, 0.15, 0.25);
    let w = 2.0 * PI * f;
    let seeds = 200;
    for drift in [false, true] {
        let d = if drift { dr } else { 0.0 };
        let mut in1 = [0usize; 4];
        let mut in3 = [0usize; 4];
        for seed in 0..seeds {
            let mut rng = StdRng::seed_from_u64(1000 + seed);
            let t = times(&mut rng);
            let x: Vec<f64> = t
                .iter()
                .map(|&t| {
                    off + d * t + amp * (w * t + ph.to_radians()).sin() + noise * normal(&mut rng)
                })
                .collect();
            let r = sine_fit(&t, &x, f, drift).unwrap();
            let z = [
                (r.amplitude - amp) / r.amplitude_err,
                dang(r.phase, ph) / r.phase_err,
                (r.offset - off) / r.offset_err,
                if drift {
                    (r.drift - dr) / r.drift_err
                } else {
                    0.0
                },
            ];
            for k in 0..4 {
                in1[k] += (z[k].abs() <= 1.0) as usize;
                in3[k] += (z[k].abs() <= 3.0) as usize;
            }
            // rms estimates the noise: √(RSS/n) ≈ σ √((n − p)/n).
            assert!((r.rms / noise - 1.0).abs() < 0.25, "rms {}", r.rms);
        }
        let names = ["amplitude", "phase", "offset", "drift"];
        for k in 0..if drift { 4 } else { 3 } {
            let (c1, c3) = (in1[k] as f64 / seeds as f64, in3[k] as f64 / seeds as f64);
            eprintln!(
                "drift {drift}: {}: within 1 err {c1:.3}, within 3 {c3:.3}",
                names[k]
            );
            assert!(
                (0.55..=0.80).contains(&c1),
                "{}: 1-err coverage {c1}",
                names[k]
            );
            assert!(c3 > 0.98, "{}: 3-err coverage {c3}", names[k]);
        }
    }
}

// ------------------------------------------------------ b. dynamic modulus

struct Cyclic {
    t: Vec<f64>,
    stress: Vec<f64>,
    strain: Vec<f64>,
}

/// stress = σ0 sin ωt (+ noise), strain = ε0 sin(ωt − δ) + ratchet·t
/// (+ noise), 8 cycles of 2 Hz at 100 samples per cycle.
fn cyclic(delta_deg: f64, ratchet: f64, rel_noise: f64, seed: u64) -> Cyclic {
    let (f, s0, e0) = (2.0, 1.0e5, 2.0e-3);
    let w = 2.0 * PI * f;
    let mut rng = StdRng::seed_from_u64(seed);
    let n = 801;
    let t: Vec<f64> = (0..n)
        .map(|i| i as f64 * 8.0 / (f * (n - 1) as f64))
        .collect();
    let stress = t
        .iter()
        .map(|&t| s0 * (w * t).sin() + rel_noise * s0 * normal(&mut rng))
        .collect();
    let strain = t
        .iter()
        .map(|&t| {
            e0 * (w * t - delta_deg.to_radians()).sin()
                + ratchet * t
                + rel_noise * e0 * normal(&mut rng)
        })
        .collect();
    Cyclic { t, stress, strain }
}

#[test]
fn dynamic_modulus_of_a_noisy_ratcheting_record() {
    let (e_true, d_true) = (1.0e5 / 2.0e-3, 20.0);
    // The ratchet, 1e-3 per s, is half the strain amplitude over the record.
    let mut worst_energy: f64 = 0.0;
    for seed in 0..10 {
        let c = cyclic(d_true, 1e-3, 0.01, 7 + seed);
        let r =
            dynamic_modulus(&c.t, &c.stress, &c.strain, 2.0, DynamicOptions::default()).unwrap();
        assert_eq!(r.cycles, 8);
        assert!(
            (r.e_star - e_true).abs() <= 3.0 * r.e_star_err,
            "E* {} ± {} vs {e_true}",
            r.e_star,
            r.e_star_err
        );
        assert!(
            (r.delta - d_true).abs() <= 3.0 * r.delta_err,
            "δ {} ± {} vs {d_true}",
            r.delta,
            r.delta_err
        );
        // 1 % noise on 801 samples: errors of a few tenths of a percent / degree.
        assert!(
            r.e_star_err / r.e_star < 0.005 && r.delta_err < 0.5,
            "{r:?}"
        );
        let dr = r.delta.to_radians();
        assert!((r.storage - r.e_star * dr.cos()).abs() <= 1e-9 * r.e_star);
        assert!((r.loss - r.e_star * dr.sin()).abs() <= 1e-9 * r.e_star);
        assert!((r.strain.drift - 1e-3).abs() <= 3.0 * r.strain.drift_err);
        worst_energy = worst_energy.max((r.delta_energy - d_true).abs());
        assert_eq!(r.e_star_peak_cycles.len(), 8);
        assert_eq!(r.delta_peak_lag_cycles.len(), 8);
    }
    // The loop area: the noise enters mostly against the other signal's
    // increments, so 1 % noise moves δ by under a tenth of a degree
    // (accepted: 0.5°).
    eprintln!("worst |δ_energy − δ| = {worst_energy:.3}°");
    assert!(worst_energy < 0.5, "δ_energy off by {worst_energy}°");
}

#[test]
fn peak_lag_estimator_of_eqs_77_78_on_clean_data() {
    let e_true = 1.0e5 / 2.0e-3;
    for d_true in [5.0, 20.0, 60.0] {
        let c = cyclic(d_true, 1e-3, 0.0, 0);
        let r =
            dynamic_modulus(&c.t, &c.stress, &c.strain, 2.0, DynamicOptions::default()).unwrap();
        // The samples are 3.6° apart; the parabola through the peak sample
        // and its neighbours places each peak to well under a hundredth.
        for (k, d) in r.delta_peak_lag_cycles.iter().enumerate() {
            assert!((d - d_true).abs() < 0.01, "cycle {k}: δ {d} vs {d_true}");
        }
        assert!((r.delta_peak_lag - d_true).abs() < 0.01);
        // Sample extremes miss the true ones by at most 1 − cos(1.8°) ≈ 5e-4.
        for e in &r.e_star_peak_cycles {
            assert!((e / e_true - 1.0).abs() < 1e-3, "E*_peak {e} vs {e_true}");
        }
        // The fits and the energy are exact to rounding / trapezoid error.
        assert!((r.e_star / e_true - 1.0).abs() < 1e-10, "{}", r.e_star);
        assert!((r.delta - d_true).abs() < 1e-9, "{}", r.delta);
        // Trapezoids over whole cycles of an evenly sampled sine give
        // W = π σ0 ε0 sin δ · sin h/h exactly, h = 2π/100 here: check that,
        // and the resulting bias against the truth (tan δ·h²/6 rad, 0.065°
        // at 60°).
        let h = 2.0 * PI / 100.0;
        let want = d_true.to_radians().sin() * h.sin() / h;
        let got = r.delta_energy.to_radians().sin();
        assert!((got - want).abs() < 1e-9, "sin δ_energy {got} vs {want}");
        assert!((r.delta_energy - d_true).abs() < 0.1, "{}", r.delta_energy);
    }
    // Without the drift term the ratchet leaks into the strain amplitude and
    // phase: the default (drift on for strain) is what makes the fit exact.
    let c = cyclic(20.0, 1e-3, 0.0, 0);
    let off = DynamicOptions {
        strain_drift: false,
        stress_drift: false,
    };
    let r = dynamic_modulus(&c.t, &c.stress, &c.strain, 2.0, off).unwrap();
    assert!((r.delta - 20.0).abs() > 0.1, "no-drift δ {}", r.delta);
}

/// The thesis's peak estimator on noisy data, small δ: with 2 % noise each
/// cycle's peak lag scatters by degrees (the peaks are flat, so noise moves
/// them far) and goes negative, where the fits' δ is good to a tenth.
#[test]
fn peak_lag_is_fragile_on_noisy_data() {
    let mut negative = 0;
    for seed in 0..5 {
        let c = cyclic(2.0, 1e-3, 0.02, 40 + seed);
        let r =
            dynamic_modulus(&c.t, &c.stress, &c.strain, 2.0, DynamicOptions::default()).unwrap();
        assert!(
            (r.delta - 2.0).abs() <= 3.0 * r.delta_err,
            "{} ± {}",
            r.delta,
            r.delta_err
        );
        let d = &r.delta_peak_lag_cycles;
        let m = d.iter().sum::<f64>() / d.len() as f64;
        let sd = (d.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (d.len() - 1) as f64).sqrt();
        eprintln!(
            "seed {seed}: fit δ {:.3} ± {:.3}, peak-lag δ {m:.2}, per-cycle sd {sd:.2}",
            r.delta, r.delta_err
        );
        assert!(
            sd > 20.0 * r.delta_err,
            "per-cycle sd {sd} vs fit error {}",
            r.delta_err
        );
        negative += d.iter().filter(|&&x| x < 0.0).count();
    }
    assert!(negative > 0, "no negative per-cycle peak lag");
}

// ---------------------------------------------------------- c. shear band

/// The tanh profile u0 + (Δu/2)(1 + tanh((y − yc)/w)) at 40 layers across
/// a 0.1 m box, in shuffled order, with Gaussian noise.
fn profile(w: f64, noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let (u0, du, yc) = (1e-4, 2e-3, 0.047);
    let mut rng = StdRng::seed_from_u64(seed);
    let mut y: Vec<f64> = (0..40).map(|i| (i as f64 + 0.5) * 0.1 / 40.0).collect();
    for i in (1..y.len()).rev() {
        let j = rng.random_range(0..=i);
        y.swap(i, j);
    }
    let u = y
        .iter()
        .map(|&y| u0 + 0.5 * du * (1.0 + ((y - yc) / w).tanh()) + noise * du * normal(&mut rng))
        .collect();
    (y, u)
}

/// With noise of 0.5 % of Δu on 40 layers the 10–90 % width scatters by
/// about 1 %: every one of 20 seeds within 5 %. With 2 % noise (scatter
/// about 4 %) the reported error covers the truth in 0.55 … 0.80 of 200
/// seeds (0.683 expected).
#[test]
fn shear_band_thickness_of_a_noisy_tanh_profile() {
    let w = 0.006;
    let want = 2.0 * w * 0.8f64.atanh(); // the true 10–90 % width
    let mut in1 = 0;
    for seed in 0..200 {
        let (y, u) = profile(w, 0.02, 500 + seed);
        let b = shear_band(&y, &u).unwrap();
        let z = (b.thickness_10_90 - want) / (b.thickness_err * 0.8);
        in1 += (z.abs() <= 1.0) as usize;
    }
    let c1 = in1 as f64 / 200.0;
    eprintln!("shear band: 10–90 width within 1 reported error in {c1:.3}");
    assert!((0.55..=0.80).contains(&c1), "coverage {c1}");
    for seed in 0..20 {
        let (y, u) = profile(w, 0.005, seed);
        let b = shear_band(&y, &u).unwrap();
        let err = b.thickness_10_90 / want - 1.0;
        assert!(
            err.abs() < 0.05,
            "seed {seed}: 10–90 width {} vs {want} ({err:+.3})",
            b.thickness_10_90
        );
        assert!((b.thickness - b.thickness_10_90 / 0.8).abs() <= 1e-12 * b.thickness);
        assert!((b.centre - 0.047).abs() < 0.05 * want, "{b:?}");
        assert!((b.du / 2e-3 - 1.0).abs() < 0.05, "{b:?}");
        assert!(b.rms < 0.01 * 2e-3, "{b:?}");
    }
    // Noise-free: the fit is the profile (a falling one too: Δu < 0).
    let (y, u) = profile(w, 0.0, 3);
    let neg: Vec<f64> = u.iter().map(|u| -u).collect();
    for (u, sign) in [(u, 1.0), (neg, -1.0)] {
        let b = shear_band(&y, &u).unwrap();
        assert!((b.w / w - 1.0).abs() < 1e-8, "{b:?}");
        assert!((b.du - sign * 2e-3).abs() < 1e-12, "{b:?}");
        assert!((b.centre - 0.047).abs() < 1e-10, "{b:?}");
    }
}

/// A uniform shear over L (a linear ramp between plateaus of 1 to 4.5 L)
/// reports a thickness within 10 % of L: the tanh fitted to a ramp is a
/// little wider at 10–90 % than the ramp itself (5–9 % here, the more the
/// shorter the plateaus).
#[test]
fn shear_band_of_a_uniform_shear_is_its_width() {
    for (l, plateau) in [(0.02, 0.02), (0.03, 0.05), (0.01, 0.045)] {
        let a = 0.05 - l / 2.0;
        let lo = a - plateau;
        let n = 60;
        let y: Vec<f64> = (0..n)
            .map(|i| lo + (i as f64 + 0.5) * (l + 2.0 * plateau) / n as f64)
            .collect();
        let u: Vec<f64> = y
            .iter()
            .map(|&y| 3e-3 * ((y - a) / l).clamp(0.0, 1.0))
            .collect();
        let r = shear_band(&y, &u).unwrap();
        eprintln!(
            "ramp L {l} plateau {plateau}: thickness {:.4} L, 10-90 {:.4} L",
            r.thickness / l,
            r.thickness_10_90 / l
        );
        assert!((r.thickness / l - 1.0).abs() < 0.10, "{r:?}");
        assert!(r.thickness > l, "{r:?}");
        assert!((r.centre - 0.05).abs() < 1e-3 * l, "{r:?}");
    }
}

// ------------------------------------------------------------- d. errors

fn err<T: std::fmt::Debug>(r: Result<T, EstimateError>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn bad_input_is_refused_with_the_function_and_the_value() {
    let t: Vec<f64> = (0..10).map(|i| i as f64 * 0.1).collect();
    let x: Vec<f64> = t.iter().map(|t| (2.0 * PI * t).sin()).collect();
    assert_eq!(
        err(sine_fit(&t, &x[..9], 1.0, false)),
        "sine_fit: t and x have different lengths (10 and 9)"
    );
    let e = err(sine_fit(&t[..4], &x[..4], 1.0, true));
    assert!(
        e.starts_with("sine_fit: x has 4 samples, expected more than 4"),
        "{e}"
    );
    let e = err(sine_fit(&t[..3], &x[..3], 1.0, false));
    assert!(e.contains("expected more than 3"), "{e}");
    let mut bad = x.clone();
    bad[3] = f64::NAN;
    let e = err(sine_fit(&t, &bad, 1.0, false));
    assert!(
        e.starts_with("sine_fit: x[3] is NaN, expected a finite number"),
        "{e}"
    );
    for f in [0.0, -2.0, f64::INFINITY] {
        let e = err(sine_fit(&t, &x, f, false));
        assert!(
            e.starts_with("sine_fit: f_hz is") && e.contains("> 0"),
            "{e}"
        );
    }
    // All times equal, and times only at the zeros of sin 2πt: undetermined.
    let e = err(sine_fit(&[0.5; 10], &x, 1.0, false));
    assert!(e.contains("do not determine"), "{e}");
    let half: Vec<f64> = (0..10).map(|i| i as f64 * 0.5).collect();
    let e = err(sine_fit(&half, &x, 1.0, false));
    assert!(e.contains("do not determine"), "{e}");

    let c = cyclic(20.0, 0.0, 0.0, 0);
    let o = DynamicOptions::default();
    let e = err(dynamic_modulus(&c.t, &c.stress, &c.strain[..10], 2.0, o));
    assert_eq!(
        e,
        "dynamic_modulus: t and strain have different lengths (801 and 10)"
    );
    let zero = vec![0.0; c.t.len()];
    let e = err(dynamic_modulus(&c.t, &c.stress, &zero, 2.0, o));
    assert!(
        e.starts_with("dynamic_modulus: the strain amplitude is 0"),
        "{e}"
    );
    let e = err(dynamic_modulus(
        &c.t[..40],
        &c.stress[..40],
        &c.strain[..40],
        2.0,
        o,
    ));
    assert!(
        e.contains("spans 0.390 cycles") && e.contains("at least one whole cycle"),
        "{e}"
    );
    let mut back = c.t.clone();
    back.swap(5, 6);
    let e = err(dynamic_modulus(&back, &c.stress, &c.strain, 2.0, o));
    assert!(
        e.contains("strictly increasing") && e.contains("t[6]"),
        "{e}"
    );
    let mut inf = c.stress.clone();
    inf[17] = f64::INFINITY;
    let e = err(dynamic_modulus(&c.t, &inf, &c.strain, 2.0, o));
    assert!(e.starts_with("dynamic_modulus: stress[17] is inf"), "{e}");
    let e = err(dynamic_modulus(&c.t, &c.stress, &c.strain, -1.0, o));
    assert!(e.starts_with("dynamic_modulus: f_hz is -1.0"), "{e}");
    // Three samples per cycle: the fits would go, the peaks cannot.
    let t3: Vec<f64> = (0..12).map(|i| i as f64 / 3.0 + 0.05).collect();
    let s3: Vec<f64> = t3.iter().map(|t| (2.0 * PI * t).sin()).collect();
    let e3: Vec<f64> = t3.iter().map(|t| (2.0 * PI * t - 0.3).sin()).collect();
    let e = err(dynamic_modulus(&t3, &s3, &e3, 1.0, o));
    assert!(e.contains("expected at least 4 per cycle"), "{e}");

    let e = err(shear_band(&[0.0, 1.0, 2.0, 3.0], &[0.0, 0.0, 1.0, 1.0]));
    assert!(
        e.starts_with("shear_band: the profile has 4 points, expected at least 5"),
        "{e}"
    );
    let e = err(shear_band(&[0.0, 1.0, 2.0, 3.0, 4.0], &[2.0; 5]));
    assert!(
        e.starts_with("shear_band: all displacements u are 2.0"),
        "{e}"
    );
    let e = err(shear_band(&[1.0; 5], &[0.0, 0.0, 1.0, 1.0, 1.0]));
    assert!(e.starts_with("shear_band: all positions y are 1.0"), "{e}");
    let e = err(shear_band(
        &[0.0, 1.0, 2.0, 3.0, f64::NAN],
        &[0.0, 0.0, 1.0, 1.0, 1.0],
    ));
    assert!(e.starts_with("shear_band: y[4] is NaN"), "{e}");
}

/// Random short, degenerate and extreme inputs: every call returns (an
/// answer or an error), none panics.
#[test]
fn no_input_panics() {
    let mut rng = StdRng::seed_from_u64(99);
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-300,
        1e300,
        -1e300,
        f64::NAN,
        f64::INFINITY,
    ];
    let pick = |rng: &mut StdRng| -> f64 {
        if rng.random::<f64>() < 0.3 {
            specials[rng.random_range(0..specials.len())]
        } else {
            rng.random_range(-3.0..3.0)
        }
    };
    for _ in 0..2000 {
        let n = rng.random_range(0..12);
        let a: Vec<f64> = (0..n).map(|_| pick(&mut rng)).collect();
        let b: Vec<f64> = (0..n).map(|_| pick(&mut rng)).collect();
        let c: Vec<f64> = (0..n + rng.random_range(0..2))
            .map(|_| pick(&mut rng))
            .collect();
        let mut sorted = a.clone();
        sorted.sort_by(f64::total_cmp);
        let f = pick(&mut rng).abs();
        let _ = sine_fit(&a, &b, f, rng.random());
        let _ = dynamic_modulus(&sorted, &b, &c, f, DynamicOptions::default());
        let _ = shear_band(&a, &b);
        let _ = shear_band(&sorted, &c);
    }
}

// ------------------------------------------------------------- e. rhai

#[test]
fn estimators_from_rhai() {
    let s = session();
    // Integer times and amplitudes are accepted as numbers.
    run(
        &s,
        r#"
        let t = []; let x = [];
        for i in 0..40 { t.push(i); x.push(3 + 2.0 * sin(2.0 * PI() * 0.1 * i + 0.5)); }
        let fit = rheo.sine_fit(t, x, 0.1);
        let fitd = rheo.sine_fit(t, x, 0.1, #{drift: true});
        let tt = []; let st = []; let ep = [];
        for i in 0..401 {
            let ti = i * 0.01;
            tt.push(ti);
            st.push(50.0 * sin(2.0 * PI() * ti));
            ep.push(0.01 * sin(2.0 * PI() * ti - 0.4) + 0.002 * ti);
        }
        let dm = rheo.dynamic_modulus(tt, st, ep, 1);
        let dm_nodrift = rheo.dynamic_modulus(tt, st, ep, 1.0, #{drift: false});
        let y = []; let u = [];
        for i in 0..30 { y.push(i); u.push(if i < 12 { 0 } else if i > 17 { 6 } else { i - 12 }); }
        let band = rheo.shear_band(y, u);
        "#,
    );
    let g = |e: &str| eval_f64(&s, e);
    assert!((g("fit.amplitude") - 2.0).abs() < 1e-12);
    assert!((g("fit.phase") - 0.5f64.to_degrees()).abs() < 1e-10);
    assert!((g("fit.offset") - 3.0).abs() < 1e-12);
    assert_eq!(g("fit.drift"), 0.0);
    assert_eq!(g("fit.n"), 40.0);
    assert!(g("fitd.drift").abs() < 1e-12 && g("fitd.drift_err") < 1e-12);
    for k in [
        "amplitude_err",
        "phase_err",
        "offset_err",
        "drift_err",
        "rms",
    ] {
        assert!(g(&format!("fit.{k}")).abs() < 1e-12, "{k}");
    }
    assert!((g("dm.e_star") - 5000.0).abs() < 1e-7);
    assert!((g("dm.delta") - 0.4f64.to_degrees()).abs() < 1e-9);
    assert_eq!(g("dm.cycles"), 4.0);
    assert_eq!(g("dm.e_star_peak_cycles.len()"), 4.0);
    assert!((g("dm.delta_peak_lag") - 0.4f64.to_degrees()).abs() < 0.05);
    assert!((g("dm.strain.drift") - 0.002).abs() < 1e-12);
    assert!((g("dm.stress.amplitude") - 50.0).abs() < 1e-10);
    assert!((g("dm_nodrift.delta") - 0.4f64.to_degrees()).abs() > 0.1);
    // A ramp of width 6 between plateaus.
    assert!(
        (g("band.thickness") / 6.0 - 1.0).abs() < 0.08,
        "{}",
        g("band.thickness")
    );
    // (the low plateau has one point more than the high one)
    assert!(
        (g("band.centre") - 15.0).abs() < 0.01,
        "{}",
        g("band.centre")
    );
    assert!((g("band.du") - 6.0).abs() < 0.5);

    // Errors name rheo.<fn> and the argument.
    let e = |src: &str| match s.run_source(src, "test", false) {
        Ok(_) => panic!("{src}: expected an error"),
        Err(e) => e.to_string(),
    };
    let m = e("rheo.sine_fit([0, 1, 2, 3, 4], [0, 1, 2, 3], 1.0)");
    assert!(
        m.contains("rheo.sine_fit: t and x have different lengths (5 and 4)"),
        "{m}"
    );
    let m = e("rheo.sine_fit(5, [0, 1, 2, 3], 1.0)");
    assert!(
        m.contains("rheo.sine_fit: t must be an array of numbers"),
        "{m}"
    );
    let m = e(r#"rheo.sine_fit([0, 1, 2, 3, 4], [0, 1, "a", 3, 4], 1.0)"#);
    assert!(m.contains("rheo.sine_fit: x[2] must be a number"), "{m}");
    let m = e("rheo.sine_fit([0, 1, 2, 3, 4], [0, 1, 2, 3, 4], 0)");
    assert!(m.contains("rheo.sine_fit: f_hz is 0.0"), "{m}");
    let m = e("rheo.sine_fit([0, 1, 2, 3, 4], [0, 1, 2, 3, 4], 0.3, #{drift: 1})");
    assert!(
        m.contains("rheo.sine_fit: option drift must be true or false"),
        "{m}"
    );
    let m = e("rheo.sine_fit([0, 1, 2, 3, 4], [0, 1, 2, 3, 4], 0.3, #{drfit: true})");
    assert!(
        m.contains("rheo.sine_fit: unknown option 'drfit' (allowed: drift)"),
        "{m}"
    );
    let m = e("rheo.dynamic_modulus([0, 1, 2, 3, 4], [0, 1, 2, 3, 4], [0, 0, 0, 0, 0], 0.25)");
    assert!(m.contains("rheo.dynamic_modulus:"), "{m}");
    let m = e("rheo.shear_band([0, 1, 2], [0, 1, 2])");
    assert!(
        m.contains("rheo.shear_band: the profile has 3 points"),
        "{m}"
    );
}

// ------------------------------------------ d. time–temperature superposition

/// A rheologist's route in rhai: isotherms written to a CSV by the script
/// itself from Table 4.1's 0 °C bitumen as the master curve at 10 under a
/// WLF law (C₁ 19, C₂ 92; 15 frequencies over 0.1–100 rad/s at −10…40),
/// read back with `rheo.read_csv`, superposed at 10 and at 25 with
/// `rheo.superpose`: the shifts within 0.01 decade of the law, C₁ and C₂
/// within 2 %, the master curve's reduced frequencies rising, and
/// `rheo.wlf_shift` giving the law's shifts; `rheo.compliance`'s |J*|
/// and δ agree with `rheo.modulus`'s; `rheo.fit` fits the master curve
/// with five Kelvin elements.
/// Bad input names the function and what is wrong.
#[test]
fn superposition_in_rhai_recovers_a_wlf_law() {
    let s = common::script_session("tts", &[]);
    run(
        &s,
        r#"let truth = #{ c1: 19.0, c2: 92.0, t_ref: 10.0 };
let chain = rheo.table_4_1(1);
let rows = [];
for t in [-10.0, 0.0, 10.0, 20.0, 30.0, 40.0] {
    let at = 10.0 ** rheo.wlf_shift(truth, t);
    for k in 0..15 {
        let w = 10.0 ** (-1.0 + 3.0 * k / 14.0);
        let g = rheo.modulus(chain, w * at);
        rows.push([t, w, g.g1, g.g2]);
    }
}
table.write("isotherms.csv", ["temperature", "omega", "G1", "G2"], rows);
let data = rheo.read_csv(out.dir() + "/isotherms.csv");
let s = rheo.superpose(data, 10.0);
let worst = 0.0;
for x in s.shifts {
    let e = (x.log_at - rheo.wlf_shift(truth, x.temperature)).abs();
    if e > worst { worst = e; }
}
let c1 = s.wlf.c1; let c2 = s.wlf.c2; let rms = s.wlf.rms;
let n_master = s.master.len();
let rising = 1.0;
for k in 1..n_master { if s.master[k].omega < s.master[k - 1].omega { rising = 0.0; } }
let s25 = rheo.superpose(data, 25.0);
let c1_25 = s25.wlf.c1;
let dj = rheo.compliance(chain, 3.0);
let dg = rheo.modulus(chain, 3.0);
let same_delta = (dj.delta - dg.delta).abs();
let inverse = (dj.jabs * dg.gabs - 1.0).abs();
let f = rheo.fit(s.master, 5);
let ssm = f.objective;
let worst_fit = 0.0;
for p in f.fitted {
    let e = (p.g1_fit / p.g1 - 1.0).abs().max((p.g2_fit / p.g2 - 1.0).abs());
    if e > worst_fit { worst_fit = e; }
}
let n_kelvin = f.params.kk.len();"#,
    );
    assert!(
        eval_f64(&s, "worst") < 1e-2,
        "worst shift error {}",
        eval_f64(&s, "worst")
    );
    assert!((eval_f64(&s, "c1") / 19.0 - 1.0).abs() < 2e-2);
    assert!((eval_f64(&s, "c2") / 92.0 - 1.0).abs() < 2e-2);
    assert!(eval_f64(&s, "rms") < 1e-2);
    assert_eq!(eval_f64(&s, "n_master"), 90.0);
    assert_eq!(eval_f64(&s, "rising"), 1.0);
    // WLF carried to 25: C₁' = C₁C₂/(C₂ + 15).
    let want = 19.0 * 92.0 / (92.0 + 15.0);
    assert!((eval_f64(&s, "c1_25") / want - 1.0).abs() < 2e-2);
    // The master curve fitted with five Kelvin elements (eq. 46): the
    // thesis's criterion (SSM ≤ 4) met by far; the residual is the shifts'
    // interpolation error, which scatters the master curve by up to 0.01
    // decade.
    assert_eq!(eval_f64(&s, "n_kelvin"), 5.0);
    assert!(eval_f64(&s, "ssm") < 0.05, "SSM {}", eval_f64(&s, "ssm"));
    assert!(
        eval_f64(&s, "worst_fit") < 0.05,
        "worst {}",
        eval_f64(&s, "worst_fit")
    );
    // δ from J* and from G* agree, and |J*||G*| = 1 (no ginf).
    assert!(eval_f64(&s, "same_delta") < 1e-12);
    assert!(eval_f64(&s, "inverse") < 1e-14);
    for (expr, words) in [
        ("rheo.superpose(42, 10.0)", &["rheo.superpose", "array"][..]),
        (
            "rheo.superpose([#{temperature: 1.0}], 10.0)",
            &["rheo.superpose", "points[0]", "omega"][..],
        ),
        (
            "rheo.read_csv(\"/no/such/file.csv\")",
            &["rheo.read_csv", "cannot read"][..],
        ),
        (
            "rheo.wlf_shift(#{c1: 19.0, c2: 92.0}, 10.0)",
            &["rheo.wlf_shift", "t_ref"][..],
        ),
        (
            "rheo.wlf_shift(#{c1: 19.0, c2: 92.0, t_ref: 10.0}, -90.0)",
            &["rheo.wlf_shift", "pole"][..],
        ),
        ("rheo.fit(s.master, 0)", &["rheo.fit", "1 to 16"][..]),
        (
            "rheo.fit(s.master, 2, #{tries: 3})",
            &["rheo.fit", "tries", "starts"][..],
        ),
        (
            "rheo.fit([#{omega: 1.0, g1: 1.0}], 1)",
            &["rheo.fit", "data[0]", "g2"][..],
        ),
    ] {
        let e = s.eval(expr).unwrap_err().to_string();
        for w in words {
            assert!(e.contains(w), "{expr}: {e}");
        }
    }
}

/// scripts/rheology.rhai as a user runs it: noisy isotherms (1 %) from
/// Table 4.1 under a known WLF law give C₁ and C₂ back within 3 %, the
/// five-Kelvin fit of the master curve reaches the noise's own level of
/// the objective (within 5×) and the one-Kelvin fit is at least 100×
/// worse, and the script names Table 4.1's implausible columns.
#[test]
fn rheology_script_goes_from_isotherms_to_a_fitted_model() {
    let r = common::run_script("scripts/rheology.rhai", "rheology", &[]);
    assert!(
        r["c1_error"].abs() < 3e-2 && r["c2_error"].abs() < 3e-2,
        "{r:?}"
    );
    assert!(r["objective_n5"] < 5.0 * r["noise_floor"], "{r:?}");
    assert!(r["objective_ratio"] > 100.0, "{r:?}");
    assert!(r["implausible_columns"] >= 3.0, "{r:?}");
}
