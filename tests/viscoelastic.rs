//! Viscoelastic contact models `burger` and `gburgers` against closed forms
//! (issue 4 item 6).
//!
//! Every scene is built from command lines a user would type (run through
//! the scripting [`Session`]); the tests read the contact forces from the
//! world after each `model cycle 1`. The closed forms of the 4-parameter
//! Burgers model are written out here (verification.md §3, "§x" below is
//! `shared/reference/verification.md`), independent of `src/`; the
//! generalized chains of thesis Table 4.1 use the poles of `rpfc::rheology`.
//!
//! Two kinds of reference recur:
//! * `Pfc`: PFC's central-difference recurrence (thesis eqs. 57–67), the
//!   law of scheme 0;
//! * `Exact`: the exact response of a chain with relaxation spectrum
//!   G = Σ r e^{−pt} to a displacement whose rate is constant within each
//!   step, the law of scheme 1 and the closed form of ramps and ramped steps.
//!
//! Scenes: two discs of radius R = 1/1024 m on the x axis, ball 1 at −R,
//! ball 2 at R − overlap, both fixed (`ball fix velocity spin`); ball 2's
//! x velocity (by command or by a `fish callback`) sets the normal
//! displacement, its spin the shear displacement (no change of geometry).

use rpfc::script::Session;
mod common;
use common::{eval_f64, rel, run, session};

/// Disc radius (a binary fraction, so that touching positions are exact).
const R: f64 = 1.0 / 1024.0;

/// Two fixed discs of radius R on the x axis, ball 1 at (−R, 0), ball 2 at
/// (R − overlap0, 0), with the default contact model `model` and properties
/// `props`, fixed timestep `dt`.
fn pair(model: &str, props: &str, dt: f64, overlap0: f64) -> Session {
    pair_with("", model, props, dt, overlap0)
}

/// `pair` after running the rhai source `prelude` in the session (for
/// variables the property line uses through `[expr]`).
fn pair_with(prelude: &str, model: &str, props: &str, dt: f64, overlap0: f64) -> Session {
    let s = session();
    if !prelude.is_empty() {
        run(&s, prelude);
    }
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model mechanical timestep fix {dt:e}
contact cmat default model {model} property {props}
ball create id 1 radius {R:e} position ({x1:e},0)
ball create id 2 radius {R:e} position ({x2:e},0)
ball attribute density 1000
ball fix velocity spin",
            x1 = -R,
            x2 = R - overlap0
        ),
    );
    s
}

/// One cycle.
fn cycle1(s: &Session) {
    if let Err(e) = s.command("model cycle 1") {
        panic!("model cycle 1: {e}");
    }
}

/// What one step left in the only contact.
#[derive(Clone, Copy, Debug)]
struct Snap {
    fn_: f64,
    fs: f64,
    gap: f64,
    /// Shear displacement increment of the chain this step (−relative
    /// shear displacement), from the world's velocities as the cycle forms it.
    dus: f64,
}

fn snap(s: &Session) -> Snap {
    let w = s.world();
    assert_eq!(w.contacts().list.len(), 1, "one contact expected");
    let c = &w.contacts().list[0];
    let b = &w.balls();
    let (e1, e2) = (c.e1 as usize, c.e2 as usize);
    let vc = |i: usize| {
        let r = w.contact_point(c) - b.pos[i];
        (b.vel[i].x - b.spin[i] * r.y, b.vel[i].y + b.spin[i] * r.x)
    };
    let (v1, v2) = (vc(e1), vc(e2));
    let sdir = (-c.normal.y, c.normal.x);
    let ds = ((v2.0 - v1.0) * w.dt()) * sdir.0 + ((v2.1 - v1.1) * w.dt()) * sdir.1;
    Snap {
        fn_: c.fn_,
        fs: c.fs,
        gap: c.gap,
        dus: -ds,
    }
}

/// One direction's Burgers parameters (Km, Cm, Kk, Ck).
#[derive(Clone, Copy, Debug)]
struct Bur {
    km: f64,
    cm: f64,
    kk: f64,
    ck: f64,
}

/// The normal and shear chains of most scenes: Maxwell time Cm/Km = 10 ms,
/// Kelvin time Ck/Kk = 4 ms (normal), 5 ms and 3.3 ms (shear).
const BN: Bur = Bur {
    km: 1e6,
    cm: 1e4,
    kk: 5e5,
    ck: 2e3,
};
const BS: Bur = Bur {
    km: 6e5,
    cm: 3e3,
    kk: 3e5,
    ck: 1e3,
};

/// `burger` property text for normal and shear chains.
fn burger_props(n: Bur, sh: Bur) -> String {
    format!(
        "bur_knm {:e} bur_cnm {:e} bur_knk {:e} bur_cnk {:e} bur_ksm {:e} bur_csm {:e} bur_ksk {:e} bur_csk {:e}",
        n.km, n.cm, n.kk, n.ck, sh.km, sh.cm, sh.kk, sh.ck
    )
}

/// The same chains as `gburgers` properties (one Kelvin element).
fn gburgers_props(n: Bur, sh: Bur) -> String {
    format!(
        "gb_knm {:e} gb_cnm {:e} gb_knk {:e} gb_cnk {:e} gb_ksm {:e} gb_csm {:e} gb_ksk {:e} gb_csk {:e}",
        n.km, n.cm, n.kk, n.ck, sh.km, sh.cm, sh.kk, sh.ck
    )
}

/// PFC's central-difference Burgers update, written out from thesis
/// eqs. 57–67 (verification.md §3.6): A = 1 + KkΔt/(2Ck), B = 1 − KkΔt/(2Ck),
/// C = 1/Km + Δt/(2ACk) + Δt/(2Cm), D = Δt/(2ACk) − 1/Km + Δt/(2Cm),
/// f' = (Δu + (1 − B/A)u_k − D f)/C, u_k' = (B u_k + Δt/(2Ck)(f' + f))/A.
struct Pfc {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    h: f64,
    ck: f64,
    f: f64,
    uk: f64,
}

impl Pfc {
    fn new(p: Bur, h: f64) -> Pfc {
        let a = 1.0 + p.kk * h / (2.0 * p.ck);
        let b = 1.0 - p.kk * h / (2.0 * p.ck);
        let c = 1.0 / p.km + h / (2.0 * a * p.ck) + h / (2.0 * p.cm);
        let d = h / (2.0 * a * p.ck) - 1.0 / p.km + h / (2.0 * p.cm);
        Pfc {
            a,
            b,
            c,
            d,
            h,
            ck: p.ck,
            f: 0.0,
            uk: 0.0,
        }
    }
    fn step(&mut self, du: f64) -> f64 {
        let f = (du + (1.0 - self.b / self.a) * self.uk - self.d * self.f) / self.c;
        self.uk = (self.b * self.uk + self.h / (2.0 * self.ck) * (f + self.f)) / self.a;
        self.f = f;
        f
    }
}

/// Velocity segments (steps, vx of ball 2, spin of ball 2) of test 1: the
/// overlap grows, shrinks and holds; the shear displacement reverses.
const SEGMENTS: [(usize, f64, f64); 5] = [
    (30, -1e-3, 0.0),
    (20, -3e-3, 1.0),
    (25, 1e-3, -1.5),
    (25, 0.0, 0.5),
    (20, 5e-4, 0.0),
];

/// Runs the segments of test 1 and returns each step's snapshot.
fn drive_segments(s: &Session) -> Vec<Snap> {
    let mut out = Vec::new();
    for &(n, vx, w) in &SEGMENTS {
        run(
            s,
            &format!("ball attribute velocity-x {vx:e} spin {w:e} range id 2"),
        );
        for _ in 0..n {
            cycle1(s);
            out.push(snap(s));
        }
    }
    out
}

/// Test 1. Every step's normal and shear force of `burger` with scheme 0
/// equals PFC's central-difference recurrence (thesis eqs. 57–67, the A, B,
/// C, D of verification.md §3.6) computed here from the step's displacement
/// increments: normal Δu = change of overlap (the first step carries the
/// initial overlap 2e-6), shear Δu = −relative shear displacement.
/// Parameters BN, BS, Δt = 1e-4 s (p_max·Δt/2 ≤ 0.05, no ringing), fric 1e3
/// so nothing slides. Tolerance 1e-12 of the largest force of the history
/// (the same arithmetic in another order: rounding only; measured 1.2e-15
/// normal, 3.4e-16 shear).
/// Then `gburgers` with one Kelvin element gives the same forces bit for bit
/// as `burger`, for both schemes.
#[test]
fn burger_force_sequence_equals_pfc_recurrence() {
    let dt = 1e-4;
    let props = format!("{} fric 1e3", burger_props(BN, BS));
    let s = pair("burger", &props, dt, 2e-6);
    let snaps = drive_segments(&s);
    let (mut pn, mut ps) = (Pfc::new(BN, dt), Pfc::new(BS, dt));
    let mut overlap_prev = 0.0;
    let (mut en, mut es, mut fnmax, mut fsmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut rn, mut rs) = (Vec::new(), Vec::new());
    for sn in &snaps {
        let overlap = -sn.gap;
        let fnr = pn.step(overlap - overlap_prev);
        overlap_prev = overlap;
        let fsr = ps.step(sn.dus);
        rn.push(fnr);
        rs.push(fsr);
        fnmax = fnmax.max(fnr.abs());
        fsmax = fsmax.max(fsr.abs());
        assert!(sn.fn_ > 0.0 && sn.fs.abs() < 1e3 * sn.fn_, "no sliding");
    }
    for (k, sn) in snaps.iter().enumerate() {
        en = en.max((sn.fn_ - rn[k]).abs() / fnmax);
        es = es.max((sn.fs - rs[k]).abs() / fsmax);
    }
    eprintln!(
        "test 1: {} steps, max |Fn| {fnmax:.4e} N, max |Fs| {fsmax:.4e} N, error/max: normal {en:.2e}, shear {es:.2e}",
        snaps.len()
    );
    assert!(fsmax > 0.1 * fnmax, "the shear history is not trivial");
    assert!(en <= 1e-12 && es <= 1e-12, "normal {en:e}, shear {es:e}");

    for scheme in [0, 1] {
        let b = pair("burger", &format!("{props} bur_scheme {scheme}"), dt, 2e-6);
        let g = pair(
            "gburgers",
            &format!("{} fric 1e3 gb_scheme {scheme}", gburgers_props(BN, BS)),
            dt,
            2e-6,
        );
        let (sb, sg) = (drive_segments(&b), drive_segments(&g));
        for (k, (x, y)) in sb.iter().zip(&sg).enumerate() {
            assert_eq!(
                x.fn_.to_bits(),
                y.fn_.to_bits(),
                "scheme {scheme} step {k}: Fn"
            );
            assert_eq!(
                x.fs.to_bits(),
                y.fs.to_bits(),
                "scheme {scheme} step {k}: Fs"
            );
        }
        if scheme == 1 {
            // Scheme 1 is a different integrator: close to scheme 0 here, not equal.
            let d = sb
                .iter()
                .zip(&snaps)
                .map(|(x, y)| (x.fn_ - y.fn_).abs() / fnmax)
                .fold(0.0, f64::max);
            eprintln!("test 1: scheme 1 vs scheme 0, max normal difference/max {d:.2e}");
            assert!(d > 0.0 && d < 1e-2, "{d:e}");
        }
    }
}

/// Relaxation spectrum of the 4-parameter Burgers chain (verification.md
/// §3.3): G(t) = Σ r_j e^{−p_j t} with S = Km/Cm + Km/Ck + Kk/Ck,
/// P = Km Kk/(Cm Ck), p1,2 = (S ± √(S² − 4P))/2 (p2 = P/p1, no
/// cancellation), r1 = Km (p1 − Kk/Ck)/(p1 − p2), r2 = −Km (p2 − Kk/Ck)/(p1 − p2).
fn burgers_poles(b: Bur) -> Vec<(f64, f64)> {
    let s = b.km / b.cm + b.km / b.ck + b.kk / b.ck;
    let p = b.km * b.kk / (b.cm * b.ck);
    let p1 = 0.5 * (s + (s * s - 4.0 * p).sqrt());
    let p2 = p / p1;
    let q = b.kk / b.ck;
    vec![
        (p1, b.km * (p1 - q) / (p1 - p2)),
        (p2, -b.km * (p2 - q) / (p1 - p2)),
    ]
}

/// Fastest relaxation rate p1 of a Burgers chain.
fn burgers_pmax(b: Bur) -> f64 {
    burgers_poles(b)[0].0
}

/// (1 − e^{−p h})/p without cancellation (h when p = 0).
fn phi(p: f64, h: f64) -> f64 {
    if p == 0.0 {
        h
    } else {
        -(-p * h).exp_m1() / p
    }
}

/// The exact response of a chain with relaxation spectrum `poles`
/// (G(t) = Σ r e^{−p t}) to a displacement whose rate is constant within
/// each step: mode j carries s_j, s_j' = s_j e^{−p_j Δt} + r_j v φ(p_j, Δt),
/// f = Σ s_j. This is f(t_n) = Σ_k v_k [R(t_n − t_{k−1}) − R(t_n − t_k)],
/// R(t) = ∫0^t G, summed recursively (every term positive, no cancellation).
struct Exact {
    poles: Vec<(f64, f64)>,
    s: Vec<f64>,
}

impl Exact {
    fn new(poles: Vec<(f64, f64)>) -> Exact {
        let n = poles.len();
        Exact {
            poles,
            s: vec![0.0; n],
        }
    }
    /// Advances by a step h with displacement increment du; returns the force.
    fn step(&mut self, du: f64, h: f64) -> f64 {
        let v = du / h;
        let mut f = 0.0;
        for (s, &(p, r)) in self.s.iter_mut().zip(&self.poles) {
            *s = *s * (-p * h).exp() + r * v * phi(p, h);
            f += *s;
        }
        f
    }
}

/// Creep compliance of the Burgers chain (verification.md §3.2):
/// J(t) = 1/Km + t/Cm + (1/Kk)(1 − e^{−Kk t/Ck}).
fn burgers_creep(b: Bur, t: f64) -> f64 {
    1.0 / b.km + t / b.cm + (1.0 / b.kk) * (-(-b.kk * t / b.ck).exp_m1())
}

/// A light free disc (id 2, spin fixed, local damping 0.7) pushed by an
/// applied force against a fixed disc (id 1), automatic timestep: returns
/// (t, displacement along the push, J(t)·F) at the times `ts`, and the ratio
/// of the inertial time √(m/Km) to the shortest relaxation time 1/p1.
fn creep_run(shear: bool, scheme: u8, ts: &[f64]) -> (Vec<(f64, f64, f64)>, f64) {
    let rho = 0.005;
    let f = 1e-2;
    let (b, props, fapp) = if shear {
        // Normal chain: a plain spring (every other normal value 0, absent);
        // the normal preload 1e-2 N with fric 10 allows 0.1 N of shear.
        let props = format!(
            "bur_knm 1e6 bur_ksm {:e} bur_csm {:e} bur_ksk {:e} bur_csk {:e} fric 10 bur_scheme {scheme}",
            BS.km, BS.cm, BS.kk, BS.ck
        );
        (BS, props, format!("(-1e-2,{:e})", -f))
    } else {
        (
            BN,
            format!("{} bur_scheme {scheme}", burger_props(BN, BS)),
            format!("({:e},0)", -f),
        )
    };
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model mechanical timestep automatic
contact cmat default model burger property {props}
ball create id 1 radius {R:e} position ({x1:e},0)
ball create id 2 radius {R:e} position ({R:e},0)
ball attribute density {rho}
ball fix velocity spin range id 1
ball fix spin range id 2
ball attribute damp 0.7 force-applied {fapp} range id 2",
            x1 = -R
        ),
    );
    let m = rho * std::f64::consts::PI * R * R;
    let ratio = (m / b.km).sqrt() * burgers_pmax(b);
    let mut out = Vec::new();
    for &t in ts {
        run(&s, &format!("model solve time-total {t:e}"));
        let w = s.world();
        let u = if shear {
            -w.balls().pos[1].y
        } else {
            -w.contacts().list[0].gap
        };
        out.push((w.time(), u, f * burgers_creep(b, w.time())));
    }
    (out, ratio)
}

/// Test 2. Creep under a constant force F = 0.01 N applied at t = 0 to a
/// light disc (ρ = 0.005 kg/m², m = 1.5e-8 kg, local damping 0.7, automatic
/// timestep) against a fixed disc: u(t) = F/Km + Ft/Cm + (F/Kk)(1 − e^{−Kk t/Ck})
/// (verification.md §3.2), in the normal direction (BN) and in shear (BS,
/// with a plain-spring normal chain, a normal preload of 0.01 N and fric 10,
/// so the slip limit 0.1 N is 10 F), both schemes. The inertial time
/// √(m/Km) is 1.0e-4 (normal) and 1.65e-4 (shear) of the shortest
/// relaxation time 1/p1. That ratio sets the error: once the oscillation's
/// velocity falls below the creep rate, local damping (−α|F|sign v) no
/// longer damps it, and a residual oscillation of relative size ~ ratio
/// stays (with ρ = 0.5, ratio 1e-3, the error was 9e-4).
/// Tolerance: relative error ≤ 2e-4 at t = 0.5, 2, 5, 10, 20 ms (measured
/// ≤ 3.2e-5 normal, ≤ 5.4e-5 shear, where the normal turning by u/2R ≈ 6e-5
/// rad under the normal preload adds its share).
#[test]
fn burger_creep_matches_closed_form() {
    let ts = [5e-4, 2e-3, 5e-3, 1e-2, 2e-2];
    for shear in [false, true] {
        for scheme in [0, 1] {
            let (pts, ratio) = creep_run(shear, scheme, &ts);
            assert!(ratio < 2e-4, "inertia ratio {ratio:e}");
            let mut worst = 0.0f64;
            for &(t, u, want) in &pts {
                worst = worst.max(rel(u, want));
                assert!(
                    rel(u, want) <= 2e-4,
                    "shear {shear} scheme {scheme}: u({t:e}) = {u:e}, closed form {want:e}"
                );
            }
            eprintln!(
                "test 2: {} scheme {scheme}: inertia ratio {ratio:.2e}, worst rel error {worst:.2e} over t = {ts:?}",
                if shear { "shear" } else { "normal" }
            );
        }
    }
}

/// Ramp-corrected relaxation closed form: the force at t ≥ Δt after the
/// displacement u0 was applied at a constant rate over the first step
/// [0, Δt]: f(t) = (u0/Δt)[R(t) − R(t − Δt)], R(t) = ∫0^t G, which for
/// G = Σ r e^{−p t} is (u0/Δt) Σ r e^{−p (t−Δt)} φ(p, Δt).
fn relax_ramped(poles: &[(f64, f64)], u0: f64, dt: f64, t: f64) -> f64 {
    poles
        .iter()
        .map(|&(p, r)| r * (-p * (t - dt)).exp() * phi(p, dt))
        .sum::<f64>()
        * (u0 / dt)
}

/// Two fixed discs created with an overlap, the shear step given by a spin
/// of ball 2 during the first step only; returns per step (t, Fn, Fs) and the
/// step's normal and shear displacements (u0n, u0s).
fn relax_run(
    props: &str,
    dt: f64,
    overlap: f64,
    spin: f64,
    steps: usize,
) -> (Vec<(f64, f64, f64)>, f64, f64) {
    let s = pair("burger", props, dt, overlap);
    run(&s, &format!("ball attribute spin {spin:e} range id 2"));
    cycle1(&s);
    let first = snap(&s);
    run(&s, "ball attribute spin 0 range id 2");
    let mut out = vec![(s.world().time(), first.fn_, first.fs)];
    for _ in 1..steps {
        cycle1(&s);
        let sn = snap(&s);
        assert_eq!(sn.dus, 0.0);
        assert_eq!(sn.gap, first.gap, "the overlap is held");
        out.push((s.world().time(), sn.fn_, sn.fs));
    }
    (out, -first.gap, first.dus)
}

/// Test 3. Relaxation under a step displacement, normal and shear at once:
/// two fixed discs created overlapped by u0n = 1e-5 m (BN chain) while ball
/// 2 spins for the first step only, a shear step u0s ≈ 2e-6 m (BS chain),
/// fric 1e3 (no sliding). Closed form: the two-exponential relaxation of
/// verification.md §3.3, ramp-corrected for the displacement arriving over
/// the first step: f(t) = (u0/Δt)[R(t) − R(t−Δt)] (see `relax_ramped`).
/// Compared while |f| > 1e-6 f0 (0.45 s normal, 0.25 s shear).
/// Scheme 1 (exact for a constant rate within a step) at Δt = 1e-4 s:
/// relative error ≤ 1e-10 (rounding; measured 1.7e-13 normal, 5.1e-13 shear).
/// Scheme 0 (second order) at Δt = 2.5e-6 s (p1Δt = 2e-3 normal, 2.6e-3 shear):
/// relative error ≤ 1e-6 (measured 2.5e-7 normal, 4.3e-7 shear; at
/// Δt = 5e-6 it was 1.0e-6 and 1.7e-6, the factor 4 of a second-order scheme).
#[test]
fn burger_relaxation_matches_two_exponentials() {
    let (pn, ps) = (burgers_poles(BN), burgers_poles(BS));
    for (scheme, dt, tol) in [(1u8, 1e-4, 1e-10), (0, 2.5e-6, 1e-6)] {
        let props = format!("{} fric 1e3 bur_scheme {scheme}", burger_props(BN, BS));
        let steps = (0.46 / dt) as usize;
        let (hist, u0n, u0s) = relax_run(&props, dt, 1e-5, 2e-6 / ((R - 0.5e-5) * dt), steps);
        assert!(
            rel(u0n, 1e-5) < 1e-9 && rel(u0s, 2e-6) < 1e-6,
            "{u0n:e} {u0s:e}"
        );
        let f0n = BN.km * u0n;
        let f0s = BS.km * u0s;
        let (mut en, mut es, mut nn, mut ns) = (0.0f64, 0.0f64, 0, 0);
        let mut t_prev = 0.0;
        for (k, &(t, fnv, fsv)) in hist.iter().enumerate() {
            let tk = (k + 1) as f64 * dt;
            assert!(
                (t - tk).abs() < 1e-9 * tk && t > t_prev,
                "time {t:e} at step {}",
                k + 1
            );
            t_prev = t;
            let (wn, ws) = (
                relax_ramped(&pn, u0n, dt, tk),
                relax_ramped(&ps, u0s, dt, tk),
            );
            if wn > 1e-6 * f0n {
                en = en.max(rel(fnv, wn));
                nn += 1;
            }
            if ws > 1e-6 * f0s {
                es = es.max(rel(fsv, ws));
                ns += 1;
            }
        }
        eprintln!(
            "test 3: scheme {scheme}, dt {dt:e}: max rel error normal {en:.2e} ({nn} steps), shear {es:.2e} ({ns} steps)"
        );
        assert!(nn > 1000 && ns > 1000);
        assert!(
            en <= tol && es <= tol,
            "scheme {scheme}: normal {en:e}, shear {es:e}"
        );
    }
}

/// Complex compliance of the Burgers chain, J* = J' − iJ'' (verification.md
/// §3.4, thesis eqs. 25–27): J' = 1/Km + Kk/(Kk² + ω²Ck²),
/// J'' = 1/(ωCm) + ωCk/(Kk² + ω²Ck²).
fn burgers_compliance(b: Bur, w: f64) -> (f64, f64) {
    let d = b.kk * b.kk + w * w * b.ck * b.ck;
    (1.0 / b.km + b.kk / d, 1.0 / (w * b.cm) + w * b.ck / d)
}

/// Least-squares fit of f ≈ a + b sin ωt + c cos ωt (normal equations,
/// Cramer's rule): returns (a, b, c).
fn fit_sine(ts: &[f64], fs: &[f64], w: f64) -> (f64, f64, f64) {
    let mut m = [[0.0f64; 3]; 3];
    let mut y = [0.0f64; 3];
    for (&t, &f) in ts.iter().zip(fs) {
        let basis = [1.0, (w * t).sin(), (w * t).cos()];
        for i in 0..3 {
            y[i] += basis[i] * f;
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = y[i];
        }
        *xk = det(&mk) / d;
    }
    (x[0], x[1], x[2])
}

/// Defines the rhai callback `drive` that gives ball 2 the x velocity
/// −(u(t_{n+1}) − u(t_n))/Δt for u(t) = amp·sin(ω t) + ramp·t, t_n = n Δt
/// (n = mech.step at cycle point 1, before the motion), so that the overlap
/// follows overlap0 + u(t_n) at every step; the difference is formed as
/// 2 amp cos(ω(t_n + Δt/2)) sin(ωΔt/2) (no cancellation).
fn add_drive(s: &Session, amp: f64, w: f64, ramp: f64, dt: f64) {
    run(
        s,
        &format!(
            "fn drive() {{
    let t = mech.step.to_float() * {dt:e};
    let du = 2.0 * {amp:e} * ({w:e} * (t + 0.5 * {dt:e})).cos() * (0.5 * {w:e} * {dt:e}).sin() + {ramp:e} * {dt:e};
    let b = ball.find(2);
    b.vel = vec(-du / {dt:e}, 0.0);
}}
fish callback add @drive 1.0"
        ),
    );
}

/// Test 4. Steady sinusoid: overlap U + u0 sin ωt (U = 2e-6 m, u0 = 1e-6 m,
/// ω = 100 rad/s, 1000 steps per cycle, Δt = 6.28e-5 s), `bur_mode 0`
/// (tension allowed: the Maxwell dashpot relaxes the mean force to 0),
/// prescribed through a callback, both schemes, BN chain. After 12 cycles
/// (p2·t = 23: the transients have decayed to e^{-23}) the force over the
/// last 2 cycles is fitted to a + b sin ωt + c cos ωt. Checked against
/// verification.md §3.4 (thesis eqs. 24–30), written out in
/// `burgers_compliance`: amplitude ratio √(b² + c²)/u0 = 1/|J*|, phase lead
/// atan2(c, b) = δ with tan δ = J''/J'; dissipated energy per steady cycle,
/// both as the increase of `mech.energy("edashpot")` and as the loop area
/// ∮ f du (trapezoid over the cycle's steps), = π F0² J'' with F0 = u0/|J*|.
/// Tolerance 1e-4 relative for each, tighter than the 1e-3 the issue
/// suggests (errors are O((ωΔt)²); measured: scheme 0 amplitude 6.9e-7,
/// phase 3.2e-7, loop area and edashpot 6.2e-6; scheme 1 5.7e-6, 1.0e-5,
/// 9.9e-6). The mean force must have relaxed below 1e-6 F0 (measured 4e-11).
#[test]
fn burger_steady_sinusoid_matches_complex_compliance() {
    let (u0, big_u, w, nper) = (1e-6, 2e-6, 100.0, 1000usize);
    let dt = 2.0 * std::f64::consts::PI / (w * nper as f64);
    let (j1, j2) = burgers_compliance(BN, w);
    let jabs = j1.hypot(j2);
    let delta = j2.atan2(j1);
    let f0 = u0 / jabs;
    let w_cycle = std::f64::consts::PI * f0 * f0 * j2;
    for scheme in [0, 1] {
        let props = format!(
            "{} fric 1e3 bur_mode 0 bur_scheme {scheme}",
            burger_props(BN, BS)
        );
        let s = pair("burger", &props, dt, big_u);
        add_drive(&s, u0, w, 0.0, dt);
        run(&s, "model energy on");
        let (mut ts, mut fs, mut us, mut ed) = (vec![], vec![], vec![], vec![]);
        for n in 1..=14 * nper {
            cycle1(&s);
            if n >= 11 * nper {
                let w_ = s.world();
                ts.push(n as f64 * dt);
                fs.push(w_.contacts().list[0].fn_);
                us.push(-w_.contacts().list[0].gap);
                ed.push(w_.energy_by_name("edashpot").unwrap());
            }
        }
        // Samples 0..=nper: cycle 12 (for the energy); the last 2 cycles for the fit.
        let k0 = ts.len() - 2 * nper;
        let (a, b, c) = fit_sine(&ts[k0..], &fs[k0..], w);
        let amp = b.hypot(c);
        let phase = c.atan2(b);
        let e_amp = rel(amp / u0, 1.0 / jabs);
        let e_phase = rel(phase, delta);
        let loop_area: f64 = (1..=nper)
            .map(|k| 0.5 * (fs[k] + fs[k - 1]) * (us[k] - us[k - 1]))
            .sum();
        let e_loop = rel(loop_area, w_cycle);
        let e_dash = rel(ed[nper] - ed[0], w_cycle);
        // Displacement check: the overlap follows U + u0 sin ωt.
        let e_u = (0..ts.len())
            .map(|k| (us[k] - big_u - u0 * (w * ts[k]).sin()).abs() / u0)
            .fold(0.0, f64::max);
        eprintln!(
            "test 4: scheme {scheme}: |F|/u0 {:.6e} vs 1/|J*| {:.6e} (rel {e_amp:.2e}); phase {phase:.6} vs delta {delta:.6} (rel {e_phase:.2e}); W/cycle {w_cycle:.6e}: loop {loop_area:.6e} (rel {e_loop:.2e}), edashpot {:.6e} (rel {e_dash:.2e}); mean {a:.2e} N vs F0 {f0:.3e}; overlap error/u0 {e_u:.1e}",
            amp / u0,
            1.0 / jabs,
            ed[nper] - ed[0]
        );
        assert!(e_u < 1e-8, "overlap history off by {e_u:e}·u0");
        assert!(a.abs() < 1e-6 * f0, "mean force {a:e} not relaxed");
        for (what, e) in [
            ("amplitude", e_amp),
            ("phase", e_phase),
            ("loop area", e_loop),
            ("edashpot", e_dash),
        ] {
            assert!(e <= 1e-4, "scheme {scheme}: {what} rel error {e:e}");
        }
    }
}

/// Runs the test 4 drive (overlap U + u0 sin ωt) for `steps` steps and
/// returns the forces and the exact response to the same sampled input
/// (`Exact` fed with the measured overlap increments).
fn sine_run(scheme: u8, nper: usize, cycles: usize) -> (Vec<f64>, Vec<f64>) {
    let (u0, big_u, w) = (1e-6, 2e-6, 100.0);
    let dt = 2.0 * std::f64::consts::PI / (w * nper as f64);
    let props = format!("{} bur_scheme {scheme}", burger_props(BN, BS));
    let s = pair("burger", &props, dt, big_u);
    add_drive(&s, u0, w, 0.0, dt);
    let mut ex = Exact::new(burgers_poles(BN));
    let (mut f, mut fx) = (vec![], vec![]);
    let mut prev = 0.0;
    for _ in 0..nper * cycles {
        cycle1(&s);
        let sn = snap(&s);
        f.push(sn.fn_);
        fx.push(ex.step(-sn.gap - prev, dt));
        prev = -sn.gap;
    }
    (f, fx)
}

/// Test 5. Convergence order and exactness.
/// (a) Scheme 0 under the sinusoid of test 4 (2 cycles at 200, 400, 800
/// steps per cycle, p1Δt = 0.26, 0.13, 0.064): its error against the exact
/// response to the same sampled input (piecewise-constant rate within each
/// step; `Exact`, the §3.3 poles) at the common times of the coarse grid
/// in the second cycle, max-norm over F0 = |K*|u0. (The first cycle holds
/// the transient of the initial overlap step, whose fast mode at
/// p1Δt = 0.26 is not yet asymptotic: with it the first ratio was 4.66.)
/// The central-difference scheme is second order: successive error ratios
/// must lie in [3.5, 4.5] (measured errors 1.85e-4, 4.62e-5, 1.16e-5,
/// ratios 3.997, 3.999). Scheme 1 in the same runs must equal the exact
/// response to 1e-10 of F0 (exact for piecewise-constant rates, whatever
/// the rate history; measured ≤ 7.8e-15).
/// (b) A constant-velocity approach (v = 1e-5 m/s from touching) at
/// Δt = 0.04 s = 10 Kelvin times (p1Δt = 33): scheme 1 gives f = v R(t),
/// R(t) = ∫0^t G = Σ r (1 − e^{−pt})/p, to 1e-10 relative at every one of 50
/// steps (measured 2.4e-14); scheme 0 (ringing) is off by more than 10 % at
/// some step (measured 17 %).
#[test]
fn burger_convergence_order_and_exactness() {
    let f0 = 1e-6
        / burgers_compliance(BN, 100.0)
            .0
            .hypot(burgers_compliance(BN, 100.0).1);
    let mut errs = Vec::new();
    for (i, nper) in [200usize, 400, 800].into_iter().enumerate() {
        let (f, fx) = sine_run(0, nper, 2);
        let stride = 1 << i;
        let e = (f.len() / stride / 2..f.len() / stride)
            .map(|k| (f[(k + 1) * stride - 1] - fx[(k + 1) * stride - 1]).abs())
            .fold(0.0, f64::max)
            / f0;
        errs.push(e);
        let (g, gx) = sine_run(1, nper, 2);
        let e1 = g
            .iter()
            .zip(&gx)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / f0;
        eprintln!(
            "test 5a: {nper} steps/cycle: scheme 0 error/F0 {e:.3e}, scheme 1 error/F0 {e1:.2e}"
        );
        assert!(e1 <= 1e-10, "scheme 1 at {nper} steps per cycle: {e1:e}");
    }
    let ratios = [errs[0] / errs[1], errs[1] / errs[2]];
    eprintln!("test 5a: scheme 0 error ratios {ratios:?}");
    for r in ratios {
        assert!(
            (3.5..=4.5).contains(&r),
            "error ratio {r} (errors {errs:?})"
        );
    }

    let (dt, v) = (0.04, 1e-5);
    assert!(dt >= 9.99 * BN.ck / BN.kk, "Δt is 10 Kelvin times");
    let poles = burgers_poles(BN);
    let mut worst = [0.0f64; 2];
    for scheme in [0u8, 1] {
        let props = format!("{} bur_scheme {scheme}", burger_props(BN, BS));
        let s = pair("burger", &props, dt, 0.0);
        run(
            &s,
            &format!("ball attribute velocity-x {:e} range id 2", -v),
        );
        for n in 1..=50 {
            cycle1(&s);
            let t = n as f64 * dt;
            let want = v * poles.iter().map(|&(p, r)| r * phi(p, t)).sum::<f64>();
            let got = s.world().contacts().list[0].fn_;
            assert!(got.is_finite());
            worst[scheme as usize] = worst[scheme as usize].max(rel(got, want));
        }
    }
    eprintln!(
        "test 5b: dt = 10 Kelvin times: max rel error scheme 0 {:.3e}, scheme 1 {:.2e}",
        worst[0], worst[1]
    );
    assert!(worst[1] <= 1e-10, "scheme 1: {:e}", worst[1]);
    assert!(worst[0] > 0.1, "scheme 0 should be off: {:e}", worst[0]);
}

/// `gburgers` properties of one thesis Table 4.1 column (the same chain in
/// the normal and the shear direction, the shear lists given as rhai arrays
/// through `[expr]`), fric 10, scheme 1: (rhai prelude, property text).
fn table_props(col: usize) -> (String, String) {
    let v = rpfc::rheology::TABLE_4_1[col].1;
    let list = |x: &[f64], sep: &str| {
        x.iter()
            .map(|a| format!("{a:e}"))
            .collect::<Vec<_>>()
            .join(sep)
    };
    let (kk, ck) = (list(&v[2..7], " "), list(&v[7..12], " "));
    let prelude = format!(
        "let kk = [{}];\nlet ck = [{}];",
        list(&v[2..7], ", "),
        list(&v[7..12], ", ")
    );
    let props = format!(
        "gb_knm {km:e} gb_cnm {cm:e} gb_ksm {km:e} gb_csm {cm:e} gb_knk {kk} gb_cnk {ck} gb_ksk [kk] gb_csk [ck] fric 10 gb_scheme 1",
        km = v[0],
        cm = v[1]
    );
    (prelude, props)
}

/// Test 6 (hard cases, verification.md §6.2). Each of the six temperature
/// columns of thesis Table 4.1 (Km, Cm, Kk1..5, Ck1..5 in Pa, Pa·s used as
/// N/m, N·s/m; relaxation rates from 1e-7 to 1e12 1/s) as `gburgers`,
/// Δt = 1e-6 s, scheme 1, 2000 steps:
/// (a) a constant-velocity approach v = 1e-3 m/s from touching: the normal
/// force equals the closed-form ramp response v ∫0^t G = v Σ r (1 − e^{−pt})/p
/// (poles and residues from `rpfc::rheology`, checked against its
/// `ramp_force`), |f − f_exact| ≤ 1e-9 max|f| + 1e-6 |f_exact|, f > 0,
/// finite (measured: relative error ≤ 1.24e-10, the position rounding of
/// the 1e-9 m increments; error/tolerance ≤ 1.2e-4). In the same run ball 2
/// spins for a shear rate ≈ v/2 (fric 10, no sliding): the shear force
/// equals the exact response to the measured shear increments (`Exact`),
/// same tolerance (measured 9.3e-11: the first step's activation correction
/// c = overlap/|Δδn| is 1 − 9e-11 by position rounding);
/// (b) the approach with a sinusoid superposed, u = v t + a sin ωt,
/// ω = 2π·1 kHz, aω = v/2 (the rate stays positive): equals the exact
/// response to the sampled piecewise-constant rates, Σ_k v_k [R(t − t_{k−1})
/// − R(t − t_k)] (`Exact` fed with the measured increments), same
/// tolerance, f > 0 (measured ≤ 8.5e-13 relative).
#[test]
fn table_4_1_gburgers_ramp_and_wobble() {
    let (dt, v, n) = (1e-6, 1e-3, 2000usize);
    for col in 0..6 {
        let chain = rpfc::rheology::table_4_1(col);
        let poles = chain.poles();
        let (prelude, props) = table_props(col);
        // (a) ramp, with a shear rate of about v/2 from a spin of ball 2.
        let s = pair_with(&prelude, "gburgers", &props, dt, 0.0);
        run(
            &s,
            &format!(
                "ball attribute velocity-x {:e} spin {:e} range id 2",
                -v,
                0.5 * v / R
            ),
        );
        let mut shear = Exact::new(poles.clone());
        let (mut fs, mut want, mut ss, mut swant) = (vec![], vec![], vec![], vec![]);
        for k in 1..=n {
            cycle1(&s);
            let t = k as f64 * dt;
            let fx = v * poles.iter().map(|&(p, r)| r * phi(p, t)).sum::<f64>();
            assert!(
                rel(fx, chain.ramp_force(v, t)) < 1e-12,
                "col {col}: poles vs ramp_force"
            );
            let sn = snap(&s);
            assert!(
                rel(sn.dus, 0.5 * v * dt) < 2e-3,
                "shear increment {:e}",
                sn.dus
            );
            fs.push(sn.fn_);
            want.push(fx);
            ss.push(sn.fs);
            swant.push(shear.step(sn.dus, dt));
        }
        let check = |what: &str, fs: &[f64], want: &[f64]| {
            let fmax = fs.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
            let mut worst = 0.0f64;
            for (k, (&f, &fx)) in fs.iter().zip(want).enumerate() {
                assert!(
                    f.is_finite() && f > 0.0,
                    "col {col} {what} step {}: f = {f:e}",
                    k + 1
                );
                let tol = 1e-9 * fmax + 1e-6 * fx.abs();
                worst = worst.max((f - fx).abs() / tol);
            }
            let erel = fs
                .iter()
                .zip(want)
                .map(|(&f, &fx)| rel(f, fx))
                .fold(0.0, f64::max);
            eprintln!(
                "test 6 col {col} ({} C) {what}: f(end) {:.4e} N, max rel error {erel:.2e}, worst error/tolerance {worst:.2e}",
                rpfc::rheology::TABLE_4_1[col].0,
                fs[fs.len() - 1]
            );
            assert!(worst <= 1.0, "col {col} {what}: error/tolerance {worst:e}");
        };
        check("ramp", &fs, &want);
        check("ramp shear", &ss, &swant);
        // (b) ramp + sinusoid.
        let w = 2.0 * std::f64::consts::PI * 1e3;
        let a = 0.5 * v / w;
        let s = pair_with(&prelude, "gburgers", &props, dt, 0.0);
        add_drive(&s, a, w, v, dt);
        let mut ex = Exact::new(poles.clone());
        let (mut fs, mut want) = (vec![], vec![]);
        let mut prev = 0.0;
        for k in 1..=n {
            cycle1(&s);
            let sn = snap(&s);
            let du = -sn.gap - prev;
            prev = -sn.gap;
            let t = k as f64 * dt;
            let nominal = v * dt + a * ((w * t).sin() - (w * (t - dt)).sin());
            assert!(
                rel(du, nominal) < 1e-6,
                "col {col} step {k}: increment {du:e} vs {nominal:e}"
            );
            fs.push(sn.fn_);
            want.push(ex.step(du, dt));
        }
        check("ramp+sine", &fs, &want);
    }
}

/// Test 6, pure Maxwell (verification.md §6.2): `burger` with its Kelvin
/// values 0 (absent), Km = 1e8 N/m, Cm = 0.03 N·s/m (Cm/Km = 3e-10 s),
/// Δt = 1e-6 s (Δt/τ = 3333), approach at v = 0.01 m/s from touching, 60 steps.
/// Scheme 1: f = Cm v = 3.0e-4 N from the first step (exact: the factor
/// 1 − e^{−3333} is 1), to 1e-9 relative (increment rounding 2e-11;
/// measured 1.6e-11), one sign, finite. Scheme 0: the trapezoidal
/// amplification −0.9988 makes it alternate (measured 5.996e-4, 7.19e-7,
/// 5.989e-4, 1.44e-6, ... as in §6.2): successive forces differ by more
/// than 50 % over the first 20 steps; and `w.warnings` holds exactly one warning naming "p_max" and
/// "burger" after 60 separate `model cycle 1` commands (once per model).
#[test]
fn tiny_maxwell_time_scheme1_exact_scheme0_rings_and_warns_once() {
    let (dt, v) = (1e-6, 0.01);
    let props = "bur_knm 1e8 bur_cnm 0.03 bur_ksm 1e8 bur_csm 0.03 bur_knk 0 bur_cnk 0";
    let mut hist = [vec![], vec![]];
    for scheme in [0usize, 1] {
        let s = pair("burger", &format!("{props} bur_scheme {scheme}"), dt, 0.0);
        run(
            &s,
            &format!("ball attribute velocity-x {:e} range id 2", -v),
        );
        for _ in 0..60 {
            cycle1(&s);
            hist[scheme].push(s.world().contacts().list[0].fn_);
        }
        let w = s.world();
        let n = w
            .warnings()
            .iter()
            .filter(|m| m.contains("p_max") && m.contains("burger"))
            .count();
        eprintln!(
            "test 6 Maxwell scheme {scheme}: warnings {:?}",
            w.warnings()
        );
        assert_eq!(
            n,
            if scheme == 0 { 1 } else { 0 },
            "scheme {scheme}: {:?}",
            w.warnings()
        );
    }
    let exact = 0.03 * v;
    let e1 = hist[1].iter().map(|&f| rel(f, exact)).fold(0.0, f64::max);
    eprintln!(
        "test 6 Maxwell: scheme 1 max rel error {e1:.2e}; scheme 0 first forces {:.4e} {:.4e} {:.4e} {:.4e}, f[59] = {:.4e}",
        hist[0][0], hist[0][1], hist[0][2], hist[0][3], hist[0][59]
    );
    assert!(hist[1].iter().all(|f| f.is_finite() && *f > 0.0));
    assert!(e1 <= 1e-9, "scheme 1: {e1:e}");
    for k in 0..20 {
        let (a, b) = (hist[0][k], hist[0][k + 1]);
        assert!(a.is_finite() && b.is_finite());
        assert!(
            (a - b).abs() > 0.5 * a.abs().max(b.abs()),
            "scheme 0 steps {k}, {}: {a:e} {b:e}",
            k + 1
        );
    }
}

/// Relaxation of the normal chain of `burger` with properties `props` (the
/// shear chain BS, unused) after an overlap u0 = 1e-5 m made over the first
/// step, Δt = 1e-4 s: returns the worst relative error against
/// `relax_ramped(poles)` while the force exceeds 1e-6 f0, over `steps`.
fn limit_relax(props: &str, poles: &[(f64, f64)], steps: usize) -> (f64, f64) {
    let dt = 1e-4;
    let s = pair("burger", props, dt, 1e-5);
    let mut worst = 0.0f64;
    let mut last = 0.0;
    let mut u0 = 0.0;
    let f0 = relax_ramped(poles, 1e-5, dt, dt);
    for k in 1..=steps {
        cycle1(&s);
        let sn = snap(&s);
        if k == 1 {
            u0 = -sn.gap;
        }
        let want = relax_ramped(poles, u0, dt, k as f64 * dt);
        if want > 1e-6 * f0 {
            worst = worst.max(rel(sn.fn_, want));
        }
        last = sn.fn_;
    }
    (worst, last)
}

/// Test 7. Zero-value limits through commands (verification.md §6.3; a
/// zero value means the element is absent), normal chain, scheme 1,
/// Δt = 1e-4 s, each against its own closed form written out here:
/// * Ck = 0 (Km = 1e6, Cm = 1e4, Kk = 5e5): a Maxwell model with spring
///   ks = Km Kk/(Km + Kk); relaxation u0 ks e^{−ks t/Cm} (ramp-corrected);
/// * Cm = 0 (rigid Maxwell dashpot, Km = 1e6, Kk = 5e5, Ck = 2e3): the
///   standard linear solid. With f = Km(u0 − u_k) and Ck u̇_k = f − Kk u_k,
///   u̇_k = (Km u0 − (Km + Kk) u_k)/Ck, so G(t) = k∞ + (Km − k∞) e^{−pt},
///   k∞ = Km Kk/(Km + Kk) = 1/(1/Km + 1/Kk), p = (Km + Kk)/Ck (= 750 1/s;
///   not Kk/Ck·(Km + Kk)/Km); the force tends to k∞ u0;
/// * Kelvin values 0 (Km = 1e6, Cm = 1e4): pure Maxwell, u0 Km e^{−Km t/Cm};
/// * Maxwell values 0 (Kk = 5e5, Ck = 2e3): pure Kelvin, f = Kk u + Ck u̇
///   under a constant approach rate v = 1e-3 m/s, exact with scheme 1.
///
/// Tolerance 1e-10 relative (scheme 1 is exact for these inputs; measured
/// 2.0e-13, 1.1e-13 (and 3.1e-13 for the limit k∞ u0), 7.8e-14, 1.6e-12).
#[test]
fn zero_values_give_the_limit_models() {
    let shear = format!(
        "bur_ksm {:e} bur_csm {:e} bur_ksk {:e} bur_csk {:e} bur_scheme 1",
        BS.km, BS.cm, BS.kk, BS.ck
    );
    let (km, cm, kk, ck) = (BN.km, BN.cm, BN.kk, BN.ck);
    // Ck = 0: Maxwell with the series spring.
    let ks = km * kk / (km + kk);
    let (e, _) = limit_relax(
        &format!("bur_knm {km:e} bur_cnm {cm:e} bur_knk {kk:e} bur_cnk 0 {shear}"),
        &[(ks / cm, ks)],
        5000,
    );
    eprintln!("test 7: Ck = 0 (Maxwell, ks = {ks:.4e}): max rel error {e:.2e}");
    assert!(e <= 1e-10, "Ck = 0: {e:e}");
    // Cm = 0: standard linear solid.
    let kinf = 1.0 / (1.0 / km + 1.0 / kk);
    let p = (km + kk) / ck;
    let (e, last) = limit_relax(
        &format!("bur_knm {km:e} bur_cnm 0 bur_knk {kk:e} bur_cnk {ck:e} {shear}"),
        &[(p, km * km / (km + kk)), (0.0, kinf)],
        400,
    );
    let e_inf = rel(last, kinf * 1e-5);
    eprintln!("test 7: Cm = 0 (SLS, rate {p:.1} 1/s): max rel error {e:.2e}, f(0.04 s)/(k_inf u0) - 1 = {e_inf:.2e}");
    assert!(e <= 1e-10 && e_inf < 1e-9, "Cm = 0: {e:e}, {e_inf:e}");
    // Kelvin values 0: pure Maxwell.
    let (e, _) = limit_relax(
        &format!("bur_knm {km:e} bur_cnm {cm:e} bur_knk 0 bur_cnk 0 {shear}"),
        &[(km / cm, km)],
        1500,
    );
    eprintln!("test 7: Kelvin 0 (Maxwell): max rel error {e:.2e}");
    assert!(e <= 1e-10, "Kelvin 0: {e:e}");
    // Maxwell values 0: pure Kelvin under a constant rate.
    let (dt, v) = (1e-4, 1e-3);
    let s = pair(
        "burger",
        &format!("bur_knm 0 bur_cnm 0 bur_knk {kk:e} bur_cnk {ck:e} {shear}"),
        dt,
        0.0,
    );
    run(
        &s,
        &format!("ball attribute velocity-x {:e} range id 2", -v),
    );
    let mut worst = 0.0f64;
    for n in 1..=100 {
        cycle1(&s);
        let u = v * n as f64 * dt;
        let f = s.world().contacts().list[0].fn_;
        worst = worst.max(rel(f, kk * u + ck * v));
    }
    eprintln!("test 7: Maxwell 0 (Kelvin): max rel error {worst:.2e}");
    assert!(worst <= 1e-10, "Maxwell 0: {worst:e}");
}

/// Test 7, errors. Each must be an `Err` from `run_source` whose message
/// names the property, and leave the contact table (`contact cmat list`) and
/// the world (`state_hash`, step count) unchanged:
/// an all-zero normal chain fails at `model cycle` ("rigid", "bur_knk"),
/// still at step 0; `bur_mode 2`, `bur_knk -1`, `bur_knk abc`, `gb_knk 1 2
/// gb_cnk 1` (lengths differ), 17 values for `gb_knk`; and `contact
/// property bur_knk -1` on an existing contact. A rhai array through `[k]`
/// sets a list like the numbers do.
#[test]
fn burger_property_errors_leave_the_model_unchanged() {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model mechanical timestep fix 1e-4
contact cmat default model burger property bur_ksm 1e6 bur_csm 1e4
ball create id 1 radius {R:e} position ({x1:e},0)
ball create id 2 radius {R:e} position ({x2:e},0)
ball attribute density 1000",
            x1 = -R,
            x2 = R - 1e-5
        ),
    );
    let state = |s: &Session| {
        let w = s.world();
        let h = (w.state_hash(), w.step());
        drop(w);
        (h, s.command("contact cmat list").unwrap())
    };
    let before = state(&s);
    let e = s
        .run_source("model cycle 10", "t", false)
        .unwrap_err()
        .to_string();
    eprintln!("test 7: rigid: {e}");
    assert!(e.contains("rigid") && e.contains("bur_knk"), "{e}");
    assert_eq!(s.world().step(), 0);
    assert_eq!(state(&s), before, "a failed cycle changed the model");

    let bad = [
        ("contact cmat default model burger property bur_mode 2", "bur_mode"),
        ("contact cmat default model burger property bur_knk -1", "bur_knk"),
        ("contact cmat default model burger property bur_knk abc", "bur_knk"),
        ("contact cmat default model gburgers property gb_knk 1 2 gb_cnk 1", "gb_cnk"),
        (
            "contact cmat default model gburgers property gb_knk 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 gb_cnk 1",
            "gb_knk",
        ),
    ];
    for (line, prop) in bad {
        let e = s.run_source(line, "t", false).unwrap_err().to_string();
        eprintln!("test 7: {line}: {e}");
        assert!(e.contains(prop), "{line}: {e}");
        if prop == "gb_cnk" {
            assert!(e.contains("gb_knk"), "{e}");
        }
        assert_eq!(state(&s), before, "{line} changed the model");
    }

    // On an existing contact.
    run(&s, "contact cmat default model burger property bur_knm 1e6 bur_ksm 1e6 bur_csm 1e4\nmodel cycle 1");
    let before = state(&s);
    let knk = eval_f64(&s, "contact.list()[0].prop(\"bur_knm\")");
    assert_eq!(knk, 1e6);
    let e = s
        .run_source("contact property bur_knk -1", "t", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bur_knk"), "{e}");
    assert_eq!(state(&s), before);

    // A rhai array in a command line sets a list property like the numbers.
    let a = session();
    run(&a, "let k = [5e5, 2e5];\nlet c = [2e3, 1e3];\ncontact cmat default model gburgers property gb_knm 1e6 gb_knk [k] gb_cnk [c]");
    let b = session();
    run(
        &b,
        "contact cmat default model gburgers property gb_knm 1e6 gb_knk 5e5 2e5 gb_cnk 2e3 1e3",
    );
    let (la, lb) = (
        a.command("contact cmat list").unwrap(),
        b.command("contact cmat list").unwrap(),
    );
    assert!(la.contains("gb_knk=[500000, 200000]"), "{la}");
    assert_eq!(la, lb);
}

/// A box of discs under gravity with viscoelastic contacts given by the
/// `cmat` lines (both ends of every contact in the same table).
fn grain_scene(half: f64, porosity: f64, cmat: &str) -> String {
    format!(
        "model new
model domain extent {d:e} {dd:e}
model random 7
wall generate box {a:e} {half:e}
model gravity 0 -9.81
{cmat}
ball distribute porosity {porosity} radius 0.3e-3 0.45e-3 box {a:e} {half:e}
ball attribute density 2650 damp 0.3
model energy on",
        d = -(half + 0.001),
        dd = half + 0.001,
        a = -half
    )
}

/// Bit patterns of the state: state hash, every contact's (Fn, Fs), the
/// edashpot and estrain energies, the step.
fn fingerprint(s: &Session) -> (u64, Vec<(u64, u64)>, u64, u64, u64) {
    let w = s.world();
    (
        w.state_hash(),
        w.contacts()
            .list
            .iter()
            .map(|c| (c.fn_.to_bits(), c.fs.to_bits()))
            .collect(),
        w.energy_by_name("edashpot").unwrap().to_bits(),
        w.energy_by_name("estrain").unwrap().to_bits(),
        w.step(),
    )
}

/// Test 8a. Save/restore: a `burger` scheme-1 scene and a `gburgers` scene
/// (three normal and two shear Kelvin elements, scheme 0 below y = 0 and
/// scheme 1 above, through a second table entry), ~540 discs in a box, are saved after 120 cycles
/// (`model save`), restored in a fresh session (`model restore`) and run
/// 120 more: the state hash (positions, velocities, spins, contact forces
/// and rows with the Kelvin states), every contact force and the energies
/// are bit-identical to the uninterrupted 240-cycle run.
#[test]
fn burger_save_restore_is_bit_identical() {
    let dir = common::temp_dir("burgers-save");
    let b = format!("{} fric 0.5", burger_props(BN, BS));
    let scenes = [
        format!("contact cmat default model burger property {b} bur_scheme 1"),
        "contact cmat default model gburgers property gb_knm 1e6 gb_cnm 1e4 gb_knk 5e5 2e6 8e5 gb_cnk 2e3 1e3 5e1 \
         gb_ksm 6e5 gb_csm 3e3 gb_ksk 3e5 1e6 gb_csk 1e3 2e2 fric 0.5 gb_scheme 0\n\
         contact cmat add model gburgers property gb_knm 1e6 gb_cnm 1e4 gb_knk 5e5 2e6 8e5 gb_cnk 2e3 1e3 5e1 \
         gb_ksm 6e5 gb_csm 3e3 gb_ksk 3e5 1e6 gb_csk 1e3 2e2 fric 0.5 gb_scheme 1 range position-y 0 1"
            .to_string(),
    ];
    for (i, cmat) in scenes.iter().enumerate() {
        let src = grain_scene(0.006, 0.2, cmat);
        let file = dir.join(format!("s{i}.p2sav"));
        let a = session();
        run(&a, &src);
        run(&a, "model cycle 240");
        let b = session();
        run(&b, &src);
        run(&b, "model cycle 120");
        let active = b
            .world()
            .contacts()
            .list
            .iter()
            .filter(|c| c.active)
            .count();
        assert!(active > 100, "only {active} active contacts");
        run(&b, &format!("model save '{}'", file.display()));
        if i == 1 {
            // Both table rows are in use: scheme 0 below y = 0, scheme 1 above.
            for sc in [0, 1] {
                let n = eval_f64(
                    &b,
                    &format!("contact.list().filter(|c| c.prop(\"gb_scheme\") == {sc}).len()"),
                );
                assert!(n > 50.0, "only {n} contacts with gb_scheme {sc}");
            }
        }
        let c = session();
        run(&c, &format!("model restore '{}'", file.display()));
        assert_eq!(fingerprint(&c), fingerprint(&b), "scene {i}: restore");
        run(&c, "model cycle 120");
        let (fa, fc) = (fingerprint(&a), fingerprint(&c));
        eprintln!(
            "test 8a: scene {i}: {} contacts ({active} active at the save), hash {:016x}, edashpot {:.4e} J",
            fa.1.len(),
            fa.0,
            f64::from_bits(fa.2)
        );
        assert!(f64::from_bits(fa.2) > 0.0, "the dashpots did work");
        assert_eq!(fa.4, 240);
        assert_eq!(fa, fc, "scene {i}: continued run differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Test 8b. Thread independence: a box of ~3000 discs with more than 4096
/// viscoelastic contacts (the force loop runs in parallel above 4096), with
/// `burger` scheme 1 below y = 0 and `gburgers` (two normal Kelvin elements,
/// one shear, scheme 0) above (5374 contacts): the state hash and every contact force after 100
/// cycles are the same with rayon pools of 1 and 2 threads.
#[test]
fn burger_thread_count_does_not_change_results() {
    let b = format!("{} fric 0.5", burger_props(BN, BS));
    let cmat = format!(
        "contact cmat default model burger property {b} bur_scheme 1\n\
         contact cmat add model gburgers property gb_knm 1e6 gb_cnm 1e4 gb_knk 5e5 2e6 gb_cnk 2e3 1e3 \
         gb_ksm 6e5 gb_csm 3e3 gb_ksk 3e5 gb_csk 1e3 fric 0.5 range position-y 0 1"
    );
    let src = grain_scene(0.02, 0.16, &cmat);
    let go = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| {
            let s = session();
            run(&s, &src);
            run(&s, "model cycle 100");
            let models: std::collections::BTreeSet<String> = {
                let w = s.world();
                w.contacts()
                    .list
                    .iter()
                    .map(|c| w.registry().get(c.model as usize).get().name().to_string())
                    .collect()
            };
            (fingerprint(&s), models)
        })
    };
    let (one, models) = go(1);
    let (two, _) = go(2);
    eprintln!(
        "test 8b: {} contacts, models {models:?}, hash {:016x}",
        one.1.len(),
        one.0
    );
    assert!(
        one.1.len() > 4096,
        "only {} contacts: not parallel",
        one.1.len()
    );
    assert!(
        models.contains("burger") && models.contains("gburgers"),
        "{models:?}"
    );
    assert_eq!(one.4, 100);
    assert_eq!(one, two, "1 and 2 threads differ");
}

/// Law item 1 (burgers.rs): the state is reset when the contact becomes
/// inactive. Two fixed discs overlapped by 1e-5 m relax for 50 steps
/// (scheme 1, BN, Δt = 1e-4 s); ball 2 then moves away by 3e-5 m in one
/// step (gap > rgap = 0: no force, inactive) and back in the next. From
/// the return on, the force is that of a fresh contact with the returned
/// overlap u0: the ramp-corrected relaxation of verification.md §3.3, to
/// 1e-10 relative over 500 steps (measured 2.2e-14; with the state kept,
/// the returning step would see Δu = 0 and stay near the relaxed 2.5 N
/// instead of the fresh 9.7 N).
#[test]
fn burger_state_resets_when_the_contact_opens() {
    let dt = 1e-4;
    let s = pair(
        "burger",
        &format!("{} bur_scheme 1", burger_props(BN, BS)),
        dt,
        1e-5,
    );
    run(&s, "model cycle 50");
    let f50 = s.world().contacts().list[0].fn_;
    run(
        &s,
        &format!("ball attribute velocity-x {:e} range id 2", 3e-5 / dt),
    );
    cycle1(&s);
    {
        let w = s.world();
        assert!(
            w.contacts().list.iter().all(|c| !c.active && c.fn_ == 0.0),
            "open contact carries a force"
        );
    }
    run(
        &s,
        &format!("ball attribute velocity-x {:e} range id 2", -3e-5 / dt),
    );
    cycle1(&s);
    run(&s, "ball attribute velocity-x 0 range id 2");
    let first = snap(&s);
    let u0 = -first.gap;
    assert!(rel(u0, 1e-5) < 1e-6, "returned overlap {u0:e}");
    let poles = burgers_poles(BN);
    let mut worst = rel(first.fn_, relax_ramped(&poles, u0, dt, dt));
    for k in 2..=500 {
        cycle1(&s);
        let f = s.world().contacts().list[0].fn_;
        worst = worst.max(rel(f, relax_ramped(&poles, u0, dt, k as f64 * dt)));
    }
    eprintln!(
        "reset: F before opening {f50:.4e} N, first force after return {:.4e} N (fresh {:.4e}), max rel error {worst:.2e}",
        first.fn_,
        relax_ramped(&poles, u0, dt, dt)
    );
    assert!(worst <= 1e-10, "after reopening: {worst:e}");
}
