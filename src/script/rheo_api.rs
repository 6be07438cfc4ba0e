//! The rhai `rheo` object (DESIGN §4): closed-form viscoelastic functions of a
//! generalized Burgers chain, over [`crate::rheology`].
//!
//! `params` is a map `#{km, cm, kk: [..], ck: [..], ginf}` (Maxwell spring
//! and dashpot, Kelvin springs and dashpots, parallel spring). Every key is
//! optional, 0 means the element is absent (see [`crate::rheology`]), numbers
//! may be integers or floats, `kk`/`ck` may be a single number, and when only
//! one of `kk`, `ck` is given the other is taken as zeros of the same length.
//! The chain must not be rigid (all absent). The same functions give the
//! tensile D* and E* of a chain with tensile parameters.
//!
//! Methods (`xs` is an array of numbers; a single number instead gives a
//! single result instead of an array):
//!
//! ```text
//! rheo.modulus(params, omegas)    -> [#{omega, g1, g2, gabs, delta}]  (delta in degrees)
//! rheo.compliance(params, omegas) -> [#{omega, j1, j2, jabs, delta}]  (J* = j1 − i j2, chain alone)
//! rheo.creep(params, times)       -> [J(t)]
//! rheo.relax(params, times)       -> [G(t)]   (regular part; see relax_impulse)
//! rheo.ramp(params, v, times)     -> [F(t)]   (constant displacement rate v from rest)
//! rheo.sine(params, u0, omega, times) -> [F(t)] (steady force for u0 sin ωt)
//! rheo.p_max(params)              -> fastest relaxation rate (inf without instantaneous spring)
//! rheo.relax_impulse(params)      -> weight c of the Dirac term c δ(t) of G
//! rheo.poles(params)              -> [#{rate, residue}]  (G = ginf + Σ residue e^{−rate t})
//! rheo.table_4_1(col)             -> params of thesis Table 4.1, col 0..5 = −30, 0, 10, 30, 60, 90 °C
//! ```
//!
//! Estimators on a user's own records ([`crate::rheology::estimate`]; the
//! data are arrays of numbers, INT or FLOAT, never a single number):
//!
//! ```text
//! rheo.sine_fit(t, x, f_hz [, #{drift: true}])
//!     -> #{amplitude, phase, offset, drift, amplitude_err, phase_err,
//!          offset_err, drift_err, rms, n}   x = offset + drift·t + A sin(ωt + φ), φ in degrees
//! rheo.dynamic_modulus(t, stress, strain, f_hz [, #{drift: true, stress_drift: false}])
//!     -> #{e_star, e_star_err, delta, delta_err, storage, loss, delta_energy,
//!          e_star_peak, delta_peak_lag, e_star_peak_cycles: [..],
//!          delta_peak_lag_cycles: [..], cycles, stress: #{sine fit}, strain: #{sine fit}}
//! rheo.shear_band(y, u)
//!     -> #{thickness, thickness_10_90, centre, du, u0, w, thickness_err, centre_err,
//!          du_err, rms, iterations}   u = u0 + (du/2)(1 + tanh((y − centre)/w))
//! ```
//!
//! Time–temperature superposition of rheometer data
//! ([`crate::rheology::tts`]; temperatures in the data's own unit):
//!
//! ```text
//! rheo.read_csv(file)             -> [#{temperature, omega, g1, g2}]  (columns T, ω, G', G'')
//! rheo.superpose(points, t_ref)   -> #{shifts: [#{temperature, log_at, spread}],
//!                                      wlf: #{c1, c2, t_ref, rms} (() with two isotherms),
//!                                      master: [#{temperature, omega, g1, g2, gabs, delta}]}
//!                                    (master omega is the reduced a_T·ω)
//! rheo.wlf_shift(wlf, temps)      -> [log10 a_T] of a #{c1, c2, t_ref}
//! rheo.fit(data, n [, #{ginf: false, starts: 4, iterations: 4000}])
//!     -> #{params: #{km, cm, kk: [..], ck: [..], ginf}, objective, evaluations,
//!          fitted: [#{omega, g1, g2, g1_fit, g2_fit}]}
//!        data: [#{omega, g1, g2}] (a master curve will do); objective: thesis eq. 46
//! ```
//!
//! Every error is a rhai runtime error whose message starts `rheo.<fn>:` and
//! names the bad key or value; no input panics.

use crate::rheology::estimate::{self, DynamicOptions, SineFit};
use crate::rheology::{table_4_1, tts, Chain, TABLE_4_1};
use rhai::{Array, Dynamic, Engine, EvalAltResult, Map, FLOAT, INT};
use std::fmt::Display;

type R<T> = Result<T, Box<EvalAltResult>>;

/// `rheo`: closed-form viscoelastic functions.
#[derive(Clone, Copy)]
pub struct RheoApi;

/// The keys a `params` map may have.
const KEYS: &[&str] = &["km", "cm", "kk", "ck", "ginf"];

fn fail<T>(func: &str, msg: impl Display) -> R<T> {
    Err(format!("rheo.{func}: {msg}").into())
}

/// A number (INT or FLOAT) from a Dynamic.
fn num(func: &str, what: &str, v: &Dynamic) -> R<f64> {
    if let Ok(x) = v.as_float() {
        Ok(x)
    } else if let Ok(i) = v.as_int() {
        Ok(i as f64)
    } else {
        fail(
            func,
            format!("{what} must be a number, got {} ({v})", v.type_name()),
        )
    }
}

/// A list of numbers: an array, or a single number.
fn num_list(func: &str, what: &str, v: &Dynamic) -> R<Vec<f64>> {
    if v.is_array() {
        let a = v.clone().cast::<Array>();
        a.iter()
            .enumerate()
            .map(|(i, x)| num(func, &format!("{what}[{i}]"), x))
            .collect()
    } else {
        Ok(vec![num(func, what, v)?])
    }
}

/// The chain of a `params` map.
fn chain(func: &str, params: &Dynamic) -> R<Chain> {
    if !params.is_map() {
        return fail(
            func,
            format!(
                "params must be a map #{{km, cm, kk: [..], ck: [..], ginf}}, got {}",
                params.type_name()
            ),
        );
    }
    let map = params.clone().cast::<Map>();
    let (mut km, mut cm, mut ginf) = (0.0, 0.0, 0.0);
    let (mut kk, mut ck): (Option<Vec<f64>>, Option<Vec<f64>>) = (None, None);
    for (k, v) in &map {
        let what = format!("params.{k}");
        match k.as_str() {
            "km" => km = num(func, &what, v)?,
            "cm" => cm = num(func, &what, v)?,
            "ginf" => ginf = num(func, &what, v)?,
            "kk" => kk = Some(num_list(func, &what, v)?),
            "ck" => ck = Some(num_list(func, &what, v)?),
            _ => {
                return fail(
                    func,
                    format!("unknown key '{k}' in params (allowed: {})", KEYS.join(", ")),
                )
            }
        }
    }
    let (kk, ck) = match (kk, ck) {
        (Some(a), Some(b)) => (a, b),
        (Some(a), None) => {
            let n = a.len();
            (a, vec![0.0; n])
        }
        (None, Some(b)) => (vec![0.0; b.len()], b),
        (None, None) => (Vec::new(), Vec::new()),
    };
    Chain::new(km, cm, kk, ck, ginf).or_else(|e| fail(func, format!("params: {e}")))
}

/// Argument values (times or omegas): an array or a single number, each
/// finite (and `>= 0` when `nonneg`). The flag says whether it was a single number.
fn args(func: &str, what: &str, v: &Dynamic, nonneg: bool) -> R<(Vec<f64>, bool)> {
    let single = !v.is_array();
    if single && v.as_float().is_err() && v.as_int().is_err() {
        return fail(
            func,
            format!(
                "{what} must be an array of numbers or a number, got {}",
                v.type_name()
            ),
        );
    }
    let xs = num_list(func, what, v)?;
    for (i, &x) in xs.iter().enumerate() {
        let name = if single {
            what.to_string()
        } else {
            format!("{what}[{i}]")
        };
        if !x.is_finite() || (nonneg && x < 0.0) {
            let need = if nonneg {
                "a finite number >= 0"
            } else {
                "a finite number"
            };
            return fail(func, format!("{name} must be {need}, got {x:?}"));
        }
    }
    Ok((xs, single))
}

/// A finite scalar argument.
fn scalar(func: &str, what: &str, v: &Dynamic) -> R<f64> {
    let x = num(func, what, v)?;
    if !x.is_finite() {
        return fail(func, format!("{what} must be a finite number, got {x:?}"));
    }
    Ok(x)
}

/// Maps `f` over the values, giving one value for a single number.
fn out<F: FnMut(f64) -> Dynamic>((xs, single): (Vec<f64>, bool), mut f: F) -> Dynamic {
    if single {
        f(xs[0])
    } else {
        Dynamic::from_array(xs.into_iter().map(f).collect())
    }
}

/// `rheo.fit`: data as maps with omega, g1, g2; options ginf, starts,
/// iterations.
fn fit_fn(data: Dynamic, n: INT, o: Option<Dynamic>) -> R<Map> {
    const F: &str = "fit";
    let pts: Vec<(f64, f64, f64)> = map_rows(F, "data", &data, &["omega", "g1", "g2"])?
        .into_iter()
        .map(|r| (r[0], r[1], r[2]))
        .collect();
    let mut opt = crate::rheology::fit::FitOptions {
        n: n.clamp(0, 1000) as usize,
        ..Default::default()
    };
    if let Some(o) = o {
        let Some(m) = o.read_lock::<Map>().map(|m| m.clone()) else {
            return fail(
                F,
                format!(
                    "options must be a map #{{ginf, starts, iterations}}, got {}",
                    o.type_name()
                ),
            );
        };
        for (k, v) in &m {
            match k.as_str() {
                "ginf" => {
                    opt.ginf = v
                        .as_bool()
                        .or_else(|_| fail(F, format!("ginf must be true or false, got {v}")))?
                }
                "starts" | "iterations" => {
                    let x = v
                        .as_int()
                        .or_else(|_| fail(F, format!("{k} must be an integer, got {v}")))?;
                    if x < 1 {
                        return fail(F, format!("{k} must be at least 1, got {x}"));
                    }
                    if k == "starts" {
                        opt.starts = x as usize;
                    } else {
                        opt.iterations = x as u64;
                    }
                }
                other => {
                    return fail(
                        F,
                        format!("unknown option '{other}' (options: ginf, starts, iterations)"),
                    )
                }
            }
        }
    }
    let f = crate::rheology::fit::fit(&pts, opt).or_else(|e| fail(F, e))?;
    let c = &f.chain;
    let mut params = Map::new();
    params.insert("km".into(), Dynamic::from_float(c.km));
    params.insert("cm".into(), Dynamic::from_float(c.cm));
    let list = |v: &[f64]| -> Dynamic {
        Dynamic::from_array(v.iter().map(|&x| Dynamic::from_float(x)).collect())
    };
    params.insert("kk".into(), list(&c.kk));
    params.insert("ck".into(), list(&c.ck));
    params.insert("ginf".into(), Dynamic::from_float(c.ginf));
    let fitted: Array = pts
        .iter()
        .map(|&(w, g1, g2)| {
            let (m1, m2) = c.modulus(w);
            map_of(&[
                ("omega", w),
                ("g1", g1),
                ("g2", g2),
                ("g1_fit", m1),
                ("g2_fit", m2),
            ])
        })
        .collect();
    let mut m = Map::new();
    m.insert("params".into(), params.into());
    m.insert("objective".into(), Dynamic::from_float(f.objective));
    m.insert(
        "evaluations".into(),
        Dynamic::from_int(f.evaluations as INT),
    );
    m.insert("fitted".into(), fitted.into());
    Ok(m)
}

/// A point of rheometer data as a map (ω reduced in a master curve).
fn point_map(p: &tts::Point) -> Dynamic {
    map_of(&[
        ("temperature", p.temperature),
        ("omega", p.omega),
        ("g1", p.g1),
        ("g2", p.g2),
        ("gabs", p.gabs()),
        ("delta", p.g2.atan2(p.g1).to_degrees()),
    ])
}

/// The numbers `keys` of each map of the array `v` (`what`, for
/// messages): one row per map, in the order of `keys`.
fn map_rows(func: &str, what: &str, v: &Dynamic, keys: &[&str]) -> R<Vec<Vec<f64>>> {
    let list = keys.join(", ");
    let Some(arr) = v.read_lock::<Array>().map(|a| a.clone()) else {
        return fail(
            func,
            format!(
                "{what} must be an array of #{{{list}}} maps, got {}",
                v.type_name()
            ),
        );
    };
    let mut out = Vec::with_capacity(arr.len());
    for (k, p) in arr.iter().enumerate() {
        let Some(m) = p.read_lock::<Map>().map(|m| m.clone()) else {
            return fail(
                func,
                format!("{what}[{k}] must be a map, got {}", p.type_name()),
            );
        };
        let mut row = Vec::with_capacity(keys.len());
        for key in keys {
            row.push(match m.get(*key) {
                Some(x) => scalar(func, &format!("{what}[{k}].{key}"), x)?,
                None => return fail(func, format!("{what}[{k}] has no {key} (keys {list})")),
            });
        }
        out.push(row);
    }
    Ok(out)
}

/// Points from an array of maps with temperature, omega, g1 and g2 (as
/// `rheo.read_csv` gives).
fn points_of(func: &str, v: &Dynamic) -> R<Vec<tts::Point>> {
    Ok(
        map_rows(func, "points", v, &["temperature", "omega", "g1", "g2"])?
            .into_iter()
            .map(|r| tts::Point {
                temperature: r[0],
                omega: r[1],
                g1: r[2],
                g2: r[3],
            })
            .collect(),
    )
}

fn map_of(pairs: &[(&str, f64)]) -> Dynamic {
    let mut m = Map::new();
    for &(k, v) in pairs {
        m.insert(k.into(), Dynamic::from_float(v));
    }
    Dynamic::from_map(m)
}

/// The params map of thesis Table 4.1 column `col`.
fn table_params(col: INT) -> R<Dynamic> {
    if !(0..TABLE_4_1.len() as INT).contains(&col) {
        return fail(
            "table_4_1",
            format!(
                "col must be 0..{} (T = -30, 0, 10, 30, 60, 90 °C), got {col}",
                TABLE_4_1.len() - 1
            ),
        );
    }
    let c = table_4_1(col as usize);
    let arr = |v: &[f64]| -> Dynamic {
        Dynamic::from_array(v.iter().map(|&x| Dynamic::from_float(x)).collect())
    };
    let mut m = Map::new();
    m.insert("km".into(), Dynamic::from_float(c.km));
    m.insert("cm".into(), Dynamic::from_float(c.cm));
    m.insert("kk".into(), arr(&c.kk));
    m.insert("ck".into(), arr(&c.ck));
    m.insert("ginf".into(), Dynamic::from_float(c.ginf));
    Ok(Dynamic::from_map(m))
}

/// A data array (INT or FLOAT elements) for an estimator.
fn data(func: &str, what: &str, v: &Dynamic) -> R<Vec<f64>> {
    if !v.is_array() {
        return fail(
            func,
            format!("{what} must be an array of numbers, got {}", v.type_name()),
        );
    }
    num_list(func, what, v)
}

/// The boolean options of an estimator's map: `(key, default)` pairs in,
/// values out in the same order; unknown keys and non-booleans are errors.
fn flags<const N: usize>(func: &str, opts: &Dynamic, keys: [(&str, bool); N]) -> R<[bool; N]> {
    if !opts.is_map() {
        return fail(
            func,
            format!(
                "options must be a map such as #{{drift: true}}, got {}",
                opts.type_name()
            ),
        );
    }
    let mut out = keys.map(|k| k.1);
    for (k, v) in opts.clone().cast::<Map>() {
        let Some(i) = keys.iter().position(|key| key.0 == k.as_str()) else {
            let allowed: Vec<&str> = keys.iter().map(|k| k.0).collect();
            return fail(
                func,
                format!("unknown option '{k}' (allowed: {})", allowed.join(", ")),
            );
        };
        out[i] = v.as_bool().or_else(|_| {
            fail(
                func,
                format!(
                    "option {k} must be true or false, got {} ({v})",
                    v.type_name()
                ),
            )
        })?;
    }
    Ok(out)
}

fn sine_map(f: &SineFit) -> Map {
    let mut m = map_of(&[
        ("amplitude", f.amplitude),
        ("phase", f.phase),
        ("offset", f.offset),
        ("drift", f.drift),
        ("amplitude_err", f.amplitude_err),
        ("phase_err", f.phase_err),
        ("offset_err", f.offset_err),
        ("drift_err", f.drift_err),
        ("rms", f.rms),
    ])
    .cast::<Map>();
    m.insert("n".into(), Dynamic::from_int(f.n as INT));
    m
}

fn floats(v: &[f64]) -> Dynamic {
    Dynamic::from_array(v.iter().map(|&x| Dynamic::from_float(x)).collect())
}

fn sine_fit(t: Dynamic, x: Dynamic, f_hz: Dynamic, opts: Option<Dynamic>) -> R<Map> {
    const F: &str = "sine_fit";
    let [drift] = match opts {
        Some(o) => flags(F, &o, [("drift", false)])?,
        None => [false],
    };
    let (t, x, f) = (data(F, "t", &t)?, data(F, "x", &x)?, num(F, "f_hz", &f_hz)?);
    let fit = estimate::sine_fit(&t, &x, f, drift).or_else(|e| fail(F, e.msg))?;
    Ok(sine_map(&fit))
}

fn dynamic_modulus(
    t: Dynamic,
    stress: Dynamic,
    strain: Dynamic,
    f_hz: Dynamic,
    opts: Option<Dynamic>,
) -> R<Map> {
    const F: &str = "dynamic_modulus";
    let d = DynamicOptions::default();
    let [strain_drift, stress_drift] = match opts {
        Some(o) => flags(
            F,
            &o,
            [("drift", d.strain_drift), ("stress_drift", d.stress_drift)],
        )?,
        None => [d.strain_drift, d.stress_drift],
    };
    let t = data(F, "t", &t)?;
    let stress = data(F, "stress", &stress)?;
    let strain = data(F, "strain", &strain)?;
    let f = num(F, "f_hz", &f_hz)?;
    let opts = DynamicOptions {
        strain_drift,
        stress_drift,
    };
    let r = estimate::dynamic_modulus(&t, &stress, &strain, f, opts).or_else(|e| fail(F, e.msg))?;
    let mut m = map_of(&[
        ("e_star", r.e_star),
        ("e_star_err", r.e_star_err),
        ("delta", r.delta),
        ("delta_err", r.delta_err),
        ("storage", r.storage),
        ("loss", r.loss),
        ("delta_energy", r.delta_energy),
        ("e_star_peak", r.e_star_peak),
        ("delta_peak_lag", r.delta_peak_lag),
    ])
    .cast::<Map>();
    m.insert("e_star_peak_cycles".into(), floats(&r.e_star_peak_cycles));
    m.insert(
        "delta_peak_lag_cycles".into(),
        floats(&r.delta_peak_lag_cycles),
    );
    m.insert("cycles".into(), Dynamic::from_int(r.cycles as INT));
    m.insert("stress".into(), Dynamic::from_map(sine_map(&r.stress)));
    m.insert("strain".into(), Dynamic::from_map(sine_map(&r.strain)));
    Ok(m)
}

fn shear_band(y: Dynamic, u: Dynamic) -> R<Map> {
    const F: &str = "shear_band";
    let (y, u) = (data(F, "y", &y)?, data(F, "u", &u)?);
    let b = estimate::shear_band(&y, &u).or_else(|e| fail(F, e.msg))?;
    let mut m = map_of(&[
        ("thickness", b.thickness),
        ("thickness_10_90", b.thickness_10_90),
        ("thickness_err", b.thickness_err),
        ("centre_err", b.centre_err),
        ("du_err", b.du_err),
        ("centre", b.centre),
        ("du", b.du),
        ("u0", b.u0),
        ("w", b.w),
        ("rms", b.rms),
    ])
    .cast::<Map>();
    m.insert("iterations".into(), Dynamic::from_int(b.iterations as INT));
    Ok(m)
}

/// Registers the `RheoApi` type and its methods (see the module documentation).
/// The caller provides the `rheo` object itself (a `RheoApi` value).
pub fn register(e: &mut Engine) {
    e.register_type_with_name::<RheoApi>("RheoApi");
    e.register_fn("to_string", |_: &mut RheoApi| "rheo".to_string());
    e.register_fn("to_debug", |_: &mut RheoApi| "rheo".to_string());

    e.register_fn(
        "modulus",
        |_: &mut RheoApi, params: Dynamic, omegas: Dynamic| -> R<Dynamic> {
            const F: &str = "modulus";
            let c = chain(F, &params)?;
            let ws = args(F, "omegas", &omegas, true)?;
            Ok(out(ws, |w| {
                let (g1, g2) = c.modulus(w);
                map_of(&[
                    ("omega", w),
                    ("g1", g1),
                    ("g2", g2),
                    ("gabs", g1.hypot(g2)),
                    ("delta", g2.atan2(g1).to_degrees()),
                ])
            }))
        },
    );
    e.register_fn(
        "compliance",
        |_: &mut RheoApi, params: Dynamic, omegas: Dynamic| -> R<Dynamic> {
            const F: &str = "compliance";
            let c = chain(F, &params)?;
            let ws = args(F, "omegas", &omegas, true)?;
            Ok(out(ws, |w| {
                let (j1, j2) = c.compliance(w);
                map_of(&[
                    ("omega", w),
                    ("j1", j1),
                    ("j2", j2),
                    ("jabs", j1.hypot(j2)),
                    ("delta", j2.atan2(j1).to_degrees()),
                ])
            }))
        },
    );
    e.register_fn(
        "creep",
        |_: &mut RheoApi, params: Dynamic, times: Dynamic| -> R<Dynamic> {
            const F: &str = "creep";
            let s = chain(F, &params)?.creep_spectrum();
            let ts = args(F, "times", &times, false)?;
            Ok(out(ts, |t| Dynamic::from_float(s.creep(t))))
        },
    );
    e.register_fn(
        "relax",
        |_: &mut RheoApi, params: Dynamic, times: Dynamic| -> R<Dynamic> {
            const F: &str = "relax";
            let s = chain(F, &params)?.relax_spectrum();
            let ts = args(F, "times", &times, false)?;
            Ok(out(ts, |t| Dynamic::from_float(s.relax(t))))
        },
    );
    e.register_fn(
        "ramp",
        |_: &mut RheoApi, params: Dynamic, v: Dynamic, times: Dynamic| -> R<Dynamic> {
            const F: &str = "ramp";
            let s = chain(F, &params)?.relax_spectrum();
            let v = scalar(F, "v", &v)?;
            let ts = args(F, "times", &times, false)?;
            Ok(out(ts, |t| Dynamic::from_float(s.ramp_force(v, t))))
        },
    );
    e.register_fn(
        "sine",
        |_: &mut RheoApi,
         params: Dynamic,
         u0: Dynamic,
         omega: Dynamic,
         times: Dynamic|
         -> R<Dynamic> {
            const F: &str = "sine";
            let c = chain(F, &params)?;
            let u0 = scalar(F, "u0", &u0)?;
            let w = scalar(F, "omega", &omega)?;
            if w < 0.0 {
                return fail(F, format!("omega must be >= 0, got {w:?}"));
            }
            let ts = args(F, "times", &times, false)?;
            Ok(out(ts, |t| Dynamic::from_float(c.sine_steady(u0, w, t))))
        },
    );
    e.register_fn("p_max", |_: &mut RheoApi, params: Dynamic| -> R<FLOAT> {
        Ok(chain("p_max", &params)?.p_max())
    });
    e.register_fn(
        "relax_impulse",
        |_: &mut RheoApi, params: Dynamic| -> R<FLOAT> {
            Ok(chain("relax_impulse", &params)?.relax_impulse())
        },
    );
    e.register_fn("poles", |_: &mut RheoApi, params: Dynamic| -> R<Array> {
        let c = chain("poles", &params)?;
        Ok(c.poles()
            .into_iter()
            .map(|(p, r)| map_of(&[("rate", p), ("residue", r)]))
            .collect())
    });
    e.register_fn("table_4_1", |_: &mut RheoApi, col: INT| table_params(col));
    e.register_fn("read_csv", |_: &mut RheoApi, path: &str| -> R<Array> {
        let text = std::fs::read_to_string(path)
            .or_else(|e| fail("read_csv", format!("cannot read '{path}': {e}")))?;
        let pts = tts::read_csv(&text).or_else(|e| fail("read_csv", format!("{path}: {e}")))?;
        Ok(pts.iter().map(point_map).collect())
    });
    e.register_fn(
        "superpose",
        |_: &mut RheoApi, points: Dynamic, t_ref: Dynamic| -> R<Map> {
            const F: &str = "superpose";
            let t_ref = scalar(F, "t_ref", &t_ref)?;
            let pts = points_of(F, &points)?;
            let isos = tts::isotherms(&pts).or_else(|e| fail(F, e))?;
            let s = tts::superpose(&isos, t_ref).or_else(|e| fail(F, e))?;
            let mut m = Map::new();
            let shifts: Array = s
                .shifts
                .iter()
                .map(|&(t, la, sd)| map_of(&[("temperature", t), ("log_at", la), ("spread", sd)]))
                .collect();
            m.insert("shifts".into(), shifts.into());
            m.insert(
                "wlf".into(),
                match s.wlf {
                    Some((w, rms)) => {
                        map_of(&[("c1", w.c1), ("c2", w.c2), ("t_ref", w.t_ref), ("rms", rms)])
                    }
                    None => Dynamic::UNIT,
                },
            );
            let master: Array = s.master.iter().map(point_map).collect();
            m.insert("master".into(), master.into());
            Ok(m)
        },
    );
    e.register_fn("fit", |_: &mut RheoApi, data: Dynamic, n: INT| -> R<Map> {
        fit_fn(data, n, None)
    });
    e.register_fn(
        "fit",
        |_: &mut RheoApi, data: Dynamic, n: INT, o: Dynamic| -> R<Map> { fit_fn(data, n, Some(o)) },
    );
    e.register_fn(
        "wlf_shift",
        |_: &mut RheoApi, wlf: Dynamic, temps: Dynamic| -> R<Dynamic> {
            const F: &str = "wlf_shift";
            let Some(m) = wlf.read_lock::<Map>().map(|m| m.clone()) else {
                return fail(
                    F,
                    format!(
                        "wlf must be a map #{{c1, c2, t_ref}}, got {}",
                        wlf.type_name()
                    ),
                );
            };
            let get = |k: &str| -> R<f64> {
                match m.get(k) {
                    Some(v) => scalar(F, k, v),
                    None => fail(F, format!("wlf needs {k} (keys c1, c2, t_ref)")),
                }
            };
            let w = tts::Wlf {
                c1: get("c1")?,
                c2: get("c2")?,
                t_ref: get("t_ref")?,
            };
            let ts = args(F, "temps", &temps, false)?;
            if let Some(t) = ts.0.iter().find(|&&t| w.c2 + t - w.t_ref <= 0.0) {
                return fail(
                    F,
                    format!(
                        "temperature {t} is at or below t_ref − c2 = {}: WLF has a pole there",
                        w.t_ref - w.c2
                    ),
                );
            }
            Ok(out(ts, |t| Dynamic::from_float(w.log_at(t))))
        },
    );
    e.register_fn(
        "sine_fit",
        |_: &mut RheoApi, t: Dynamic, x: Dynamic, f: Dynamic| sine_fit(t, x, f, None),
    );
    e.register_fn(
        "sine_fit",
        |_: &mut RheoApi, t: Dynamic, x: Dynamic, f: Dynamic, o: Dynamic| {
            sine_fit(t, x, f, Some(o))
        },
    );
    e.register_fn(
        "dynamic_modulus",
        |_: &mut RheoApi, t: Dynamic, s: Dynamic, e: Dynamic, f: Dynamic| {
            dynamic_modulus(t, s, e, f, None)
        },
    );
    e.register_fn(
        "dynamic_modulus",
        |_: &mut RheoApi, t: Dynamic, s: Dynamic, e: Dynamic, f: Dynamic, o: Dynamic| {
            dynamic_modulus(t, s, e, f, Some(o))
        },
    );
    e.register_fn("shear_band", |_: &mut RheoApi, y: Dynamic, u: Dynamic| {
        shear_band(y, u)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use rhai::Scope;

    fn engine() -> Engine {
        let mut e = Engine::new();
        register(&mut e);
        e
    }

    fn run(script: &str) -> Result<Dynamic, String> {
        let e = engine();
        let mut scope = Scope::new();
        scope.push_constant("rheo", RheoApi);
        e.eval_with_scope::<Dynamic>(&mut scope, script)
            .map_err(|err| err.to_string())
    }

    #[test]
    fn maxwell_modulus_from_script() {
        // G' = Km ω²τ²/(1+ω²τ²), G'' = Km ωτ/(1+ω²τ²), τ = Cm/Km; INT km.
        let r = run(r#"
            let km = 2000000; let cm = 5.0e3; let tau = cm / km;
            let ws = [0.1, 1, 40.0, 400.0, 1.0e5];
            let res = rheo.modulus(#{km: km, cm: cm}, ws);
            if res.len() != 5 { throw "len " + res.len(); }
            let worst = 0.0;
            for i in 0..5 {
                let w = ws[i] * 1.0;
                let x = w * tau;
                let g1 = km * x * x / (1.0 + x * x);
                let g2 = km * x / (1.0 + x * x);
                let m = res[i];
                if m.omega != w { throw "omega " + m.omega; }
                let e1 = (m.g1 - g1).abs() / g1;
                let e2 = (m.g2 - g2).abs() / g2;
                let e3 = (m.gabs - (g1 * g1 + g2 * g2).sqrt()).abs() / m.gabs;
                let e4 = (m.delta - atan(g2, g1) * 180.0 / PI()).abs();
                for e in [e1, e2, e3, e4] { if e > worst { worst = e; } }
            }
            // a single omega gives a single map; creep of a Kelvin from a scalar kk
            let one = rheo.modulus(#{km: km, cm: cm}, 40);
            let j = rheo.creep(#{kk: 4, ck: [2]}, [0, 0.5]);
            [worst, one.g2, j[0], j[1], rheo.p_max(#{km: km, cm: cm})]
        "#)
        .unwrap()
        .cast::<Array>();
        let worst = r[0].as_float().unwrap();
        assert!(worst < 1e-13, "worst rel err {worst:e}");
        let x = 40.0 * 5e3 / 2e6;
        assert!((r[1].as_float().unwrap() - 2e6 * x / (1.0 + x * x)).abs() < 1e-6);
        assert_eq!(r[2].as_float().unwrap(), 0.0);
        let j = (1.0 - (-4.0f64 * 0.5 / 2.0).exp()) / 4.0;
        assert!((r[3].as_float().unwrap() - j).abs() < 1e-15);
        assert!((r[4].as_float().unwrap() - 2e6 / 5e3).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_function_and_key() {
        let e = run("rheo.creep(#{km: -1.0, cm: 3}, [1.0])").unwrap_err();
        assert!(e.contains("rheo.creep:") && e.contains("km"), "{e}");
        let e = run("rheo.modulus(#{km: 1, kx: 2}, [1.0])").unwrap_err();
        assert!(
            e.contains("rheo.modulus:") && e.contains("'kx'") && e.contains("km, cm, kk, ck, ginf"),
            "{e}"
        );
        let e = run("rheo.relax(#{km: 1, kk: [1, 2], ck: [1]}, [1.0])").unwrap_err();
        assert!(e.contains("rheo.relax:") && e.contains("kk has 2"), "{e}");
        let e = run("rheo.relax(#{}, [1.0])").unwrap_err();
        assert!(e.contains("rheo.relax:") && e.contains("rigid"), "{e}");
        let e = run(r#"rheo.relax(#{km: 1, kk: [1, "a"]}, [1.0])"#).unwrap_err();
        assert!(
            e.contains("rheo.relax:") && e.contains("params.kk[1]"),
            "{e}"
        );
        let e = run("rheo.modulus(#{km: 1}, [1.0, -2])").unwrap_err();
        assert!(
            e.contains("rheo.modulus:") && e.contains("omegas[1]"),
            "{e}"
        );
        let e = run("rheo.ramp(#{km: 1}, \"x\", [1.0])").unwrap_err();
        assert!(
            e.contains("rheo.ramp:") && e.contains("v must be a number"),
            "{e}"
        );
        let e = run("rheo.creep(42, [1.0])").unwrap_err();
        assert!(
            e.contains("rheo.creep:") && e.contains("params must be a map"),
            "{e}"
        );
        let e = run("rheo.table_4_1(6)").unwrap_err();
        assert!(e.contains("rheo.table_4_1:") && e.contains("got 6"), "{e}");
        // Table 4.1 round trip: relax(0) = Km for every column.
        let ok = run("let ok = true; for c in 0..6 { let p = rheo.table_4_1(c); \
             let g = rheo.relax(p, 0.0); if (g - p.km).abs() > 1e-9 * p.km { ok = false; } } ok")
        .unwrap();
        assert!(ok.as_bool().unwrap());
    }
}
