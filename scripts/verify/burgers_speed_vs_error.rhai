// Burgers contact model (`burger`): speed against error of the two update
// schemes, bur_scheme 0 (PFC central differences, thesis eq. 66) and
// bur_scheme 1 (exact for a displacement rate constant within the step).
//
// Run:   rpfc scripts/verify/burgers_speed_vs_error.rhai [--set scale=1] [--out DIR]
// Writes into out.dir() (default out/burgers_speed_vs_error):
//   burgers_speed_vs_error.csv                one row per run (columns below)
//   burgers_err_vs_dt_moderate.png            log10(error) against log10(dt),
//   burgers_err_vs_dt_stiff.png               one curve per case and scheme
//   burgers_err_vs_wall_moderate.png          log10(error) against log10(wall time)
//   burgers_err_vs_wall_stiff.png
//   burgers_cost.csv                          cost per contact and step (last section)
// (plot.xy has linear axes only, so the plots show log10 values.)
//
// Options (--set name=value):
//   scale     multiplies every run length (default 1; 0.2 for a quick look,
//             5 for longer runs; the error measures hardly depend on it;
//             the sine case runs round(4 scale) periods, at least 2)
//   dts       "all" (default) or "coarse": 1e-5, 1e-4, 1e-3 only
//   cost_pairs, cost_steps   size of the cost measurement (default 2000, 400)
//
// Two parameter sets (SI units, one contact, normal direction; the shear
// direction gets the same values but sees no shear motion):
//   moderate: Km = 5e6 N/m, Cm = 5e3 N·s/m, Kk = 5e5 N/m, Ck = 5e2 N·s/m
//             (Maxwell time Cm/Km = 1e-3 s, Kelvin time Ck/Kk = 1e-3 s;
//             relaxation rates p = 8.39e1 and 1.19e4 1/s, so scheme 0 rings
//             for dt > 2/p_max = 1.68e-4 s)
//   stiff:    Km = 1e7 N/m, Cm = 1e2 N·s/m, Kk = 5e5 N/m, Ck = 1e3 N·s/m
//             (Cm/Km = 1e-5 s << dt for most steps; p = 4.52e2 and 1.10e5 1/s,
//             scheme 0 rings for dt > 1.82e-5 s)
// Timesteps: 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3 s (fixed), both schemes.
// Discs: radius R = 0.01 m, the contact along x (ball 1 at the origin, ball 2
// to its right), tension allowed (bur_mode 0).
//
// The three cases and their error measures:
//   relax  two fixed discs created with overlap u0 = 1e-5 m. The overlap
//          enters over the first step (the model's increment is the overlap
//          change since the last step, 0 before the first), so the reference
//          is the exact response to a ramp over [0, dt] then constant:
//          f(t) = (u0/dt) [R(t) - R(t - dt)], R = rheo.ramp(P, 1, t).
//          err = max_n |f_n - f(t_n)| / max_n |f(t_n)| over the whole run
//          (the peak-normalised error: f decays to 0, so a pointwise relative
//          error is meaningless at late times). Length 6/p_min.
//   sine   two fixed discs, ball 2 moved by a velocity set in a
//          `fish callback ... 1.0` (before the motion stage) so that the
//          overlap samples delta(t_n) = s(t_n) (d + u0 sin w t_n) exactly:
//          d = 1.5 u0 keeps the contact active (it goes inactive, and is
//          reset, at zero overlap), s rises smoothly from 0 to 1 over the
//          first period, (1 - cos(pi t/tp))/2, so no jump enters; f = 20 Hz,
//          4 periods (round(4 scale), at least 2). Reference: the exact
//          response of the sampled (piecewise-linear) input, per relaxation
//          pole from rheo.poles (F_i <- F_i e^{-p dt} + r_i v_n (1 - e^{-p dt})/p).
//          err = max_n |f_n - f_ref,n| / max_n |f_ref,n|. Also amp_err and
//          phase_err_deg: a least-squares fit a0 + a1 e^{-p_min t} +
//          a sin wt + b cos wt of the force over the last period against
//          rheo.modulus (u0 |G*| and the loss angle delta). These compare with
//          the smooth sine, so they contain the error of sampling the input
//          (the law sees only the overlap at the steps; over a step the DEM
//          kinematics is linear): scheme 1, exact for that input, lags by
//          about w dt/2 times the viscous share of the force.
//   creep  ball 1 fixed, ball 2 free in x only (spin and y fixed), pushed by
//          force-applied F from rest at touching, local damping 0.7; its mass
//          is m = k (dt/0.8)^2 with k = 1/C (thesis eq. 66, the contact's
//          timestep stiffness), the lightest mass that keeps the explicit
//          law of motion stable, so the inertial time sqrt(m/k) = 1.25 dt.
//          F is chosen so that the creep overlap at the end is 0.05 R.
//          Reference u(t) = F J(t) = F/Km + F t/Cm + (F/Kk)(1 - e^{-Kk t/Ck})
//          (rheo.creep). err = max |u_n - u(t_n)| / u(t_n) over t_n >= T/10
//          (pointwise relative error after the start). Length 10 Ck/Kk.
//          NOTE: inertia is not negligible in an explicit DEM: the disc needs
//          m >= k dt^2/4, so its start from rest (a few steps to take up the
//          instantaneous overlap F/Km) leaves an offset in the dashpots of
//          order F dt/Cm, and the decelerating creep needs an unbalanced
//          force m u''. Both errors scale with dt and are the same for both
//          schemes; this case measures the DEM coupling, not the contact law.
//          The clean scheme comparisons are relax and sine.
// "rings": the number of extra sign changes of the force increment
// f_n - f_{n-1} compared with the reference sequence (creep: sign changes of
// the overlap increment after T/10; the exact overlap only grows); increments
// below 1e-9 of the peak are ignored. "nan": a non-finite value or a run that
// stopped with an error.
// wall_s: timestamp() around the `model cycle N` command of the run (the
// histories it records included; for sine also the rhai callback that sets
// the velocity each step, which dominates its cost). With two discs the
// per-step overhead of the cycle dominates, so the last section measures the
// cost of the contact law itself with many contacts (burgers_cost.csv).

let scale = param("scale", 1.0) * 1.0;
let dts_opt = param("dts", "all");
let cost_pairs = param("cost_pairs", 2000);
let cost_steps = param("cost_steps", 400);

let R = 0.01;       // disc radius [m]
let U0 = 1.0e-5;    // relaxation overlap and sine amplitude [m]
let SETS = [
    #{ name: "moderate", P: #{ km: 5.0e6, cm: 5.0e3, kk: [5.0e5], ck: [5.0e2] } },
    #{ name: "stiff",    P: #{ km: 1.0e7, cm: 1.0e2, kk: [5.0e5], ck: [1.0e3] } },
];
let DTS = if dts_opt == "coarse" { [1.0e-5, 1.0e-4, 1.0e-3] } else {
    [1.0e-6, 3.0e-6, 1.0e-5, 3.0e-5, 1.0e-4, 3.0e-4, 1.0e-3] };
let SCHEMES = [0, 1];
let FSINE = 20.0;   // sine frequency [Hz]
let DAMP = 0.7;     // local damping of the creeping disc
let SAFETY = 0.8;   // creep: sqrt(m/k) = dt / SAFETY

// ---------------------------------------------------------------- helpers

// x in scientific notation with d significant digits.
fn sci(x, d) {
    if x.is_nan() { return "nan"; }
    if x == 0.0 { return "0"; }
    if x.is_infinite() { return if x > 0.0 { "inf" } else { "-inf" }; }
    let s = if x < 0.0 { "-" } else { "" };
    let a = x.abs();
    let e = a.log().floor().to_int();
    let m = (a / 10.0 ** e * 10.0 ** (d - 1)).round().to_int();
    if m >= 10 ** d { m /= 10; e += 1; }
    if m < 10 ** (d - 1) { m *= 10; e -= 1; }
    let ms = m.to_string();
    let body = if d > 1 { ms.sub_string(0, 1) + "." + ms.sub_string(1) } else { ms };
    s + body + "e" + (if e < 0 { "-" } else { "+" }) + (if e.abs() < 10 { "0" } else { "" }) + e.abs()
}

// s padded with spaces to width w (left-aligned).
fn pad(s, w) {
    let t = s.to_string();
    while t.len() < w { t += " "; }
    t
}

// Number of sign changes of the increments of xs (increments below tol ignored).
fn sign_changes(xs, tol) {
    let n = 0;
    let last = 0;
    for k in 1..xs.len() {
        let d = xs[k] - xs[k - 1];
        if d.abs() <= tol { continue; }
        let s = if d > 0.0 { 1 } else { -1 };
        if last != 0 && s != last { n += 1; }
        last = s;
    }
    n
}

fn finite_all(xs) {
    for x in xs { if x.is_nan() || x.is_infinite() { return false; } }
    true
}

// Compliance C of thesis eq. 66 (scheme 0's 1/stiffness of the step).
fn step_compliance(P, dt) {
    let a = 1.0 + P.kk[0] * dt / (2.0 * P.ck[0]);
    dt / (2.0 * a * P.ck[0]) + 1.0 / P.km + dt / (2.0 * P.cm)
}

// A new model with two discs, ball 2 at x2, burger contacts with P and scheme.
fn two_discs(P, scheme, dt, x2) {
model new
model domain extent -1 1
contact cmat default model burger property bur_knm [P.km] bur_cnm [P.cm] bur_knk [P.kk[0]] bur_cnk [P.ck[0]] bur_ksm [P.km] bur_csm [P.cm] bur_ksk [P.kk[0]] bur_csk [P.ck[0]] bur_mode 0 bur_scheme [scheme]
ball create id 1 radius [R] position 0 0
ball create id 2 radius [R] position [x2] 0
ball attribute density 1000
model mechanical timestep fix [dt]
history interval 1
}

// Second elements of history pairs.
fn values(h) { h.map(|p| p[1]) }

// --------------------------------------------------------------- the cases

// Relaxation: returns #{steps, wall, err, rings, nan}.
fn run_relax(P, scheme, dt, T) {
    two_discs(P, scheme, dt, 2.0 * R - U0);
ball fix velocity spin
ball history name 'f' force-contact-x id 2
    let n = (T / dt).ceiling().to_int();
    let t0 = timestamp();
    let ok = true;
    try {
model cycle [n]
    } catch (e) { print(`  relax scheme ${scheme} dt ${dt}: stopped: ${e}`); ok = false; }
    let wall = t0.elapsed;
    let h = history.get("f");
    let f = values(h);
    let ts = h.map(|p| p[0] * dt);
    let tm = ts.map(|t| t - dt);
    let ra = rheo.ramp(P, 1.0, ts);
    let rb = rheo.ramp(P, 1.0, tm);
    let fr = [];
    for k in 0..ra.len() { fr.push(U0 / dt * (ra[k] - rb[k])); }
    let emax = 0.0; let fmax = 0.0;
    for k in 0..f.len() {
        let e = (f[k] - fr[k]).abs();
        if e > emax || e.is_nan() { emax = e; }
        if fr[k].abs() > fmax { fmax = fr[k].abs(); }
    }
    let tol = 1.0e-9 * fmax;
    let rings = sign_changes(f, tol) - sign_changes(fr, tol);
    #{ steps: h.len(), wall: wall, err: emax / fmax, rings: rings,
       nan: !ok || !finite_all(f) || emax.is_nan(), amp: (), phase: () }
}

// The sine callback reads these.
let SN = #{ dt: 1.0e-5, d: 1.5 * U0, u0: U0, w: 2.0 * PI() * FSINE, tr: 1.0 / FSINE };
// s(t) (d + u0 sin wt), s rising smoothly from 0 to 1 over the first period
fn sine_target(t) {
    if t <= 0.0 { return 0.0; }
    let s = if t < SN.tr { 0.5 * (1.0 - cos(PI() * t / SN.tr)) } else { 1.0 };
    s * (SN.d + SN.u0 * sin(SN.w * t))
}
fn sine_cb() {
    let b = ball.find(2);
    let target = sine_target((mech.step + 1) * SN.dt);
    let cur = 2.0 * R - b.pos_x;
    b.vel = vec(-(target - cur) / SN.dt, 0.0);
}

fn run_sine(P, scheme, dt, T) {
    SN.dt = dt;
    two_discs(P, scheme, dt, 2.0 * R);
ball fix velocity spin
ball history name 'f' force-contact-x id 2
ball history name 'x' position-x id 2
fish callback add @sine_cb 1.0
    let n = (T / dt).ceiling().to_int();
    let t0 = timestamp();
    let ok = true;
    try {
model cycle [n]
    } catch (e) { print(`  sine scheme ${scheme} dt ${dt}: stopped: ${e}`); ok = false; }
    let wall = t0.elapsed;
    let hf = history.get("f");
    let f = values(hf);
    let x = values(history.get("x"));
    // exact response of the sampled input, pole by pole
    let poles = rheo.poles(P);
    let E = poles.map(|q| exp(-q.rate * dt));
    let W = [];
    for i in 0..poles.len() { W.push(poles[i].residue * (1.0 - E[i]) / poles[i].rate); }
    let Fi = poles.map(|q| 0.0);
    let fr = [];
    let prev = 0.0;
    for k in 0..x.len() {
        let dl = 2.0 * R - x[k];
        let v = (dl - prev) / dt;
        prev = dl;
        let s = 0.0;
        for i in 0..Fi.len() { Fi[i] = Fi[i] * E[i] + W[i] * v; s += Fi[i]; }
        fr.push(s);
    }
    let emax = 0.0; let fmax = 0.0;
    for k in 0..f.len() {
        let e = (f[k] - fr[k]).abs();
        if e > emax || e.is_nan() { emax = e; }
        if fr[k].abs() > fmax { fmax = fr[k].abs(); }
    }
    // amplitude and phase over the last period: least squares of
    // a0 + a1 e^{-p_min (t - t1)} + a sin wt + b cos wt (the exponential takes
    // what is left of the relaxation of the mean overlap)
    let w = SN.w;
    let tp = 1.0 / FSINE;
    let t_end = hf[hf.len() - 1][0] * dt;
    let t1 = t_end - tp;
    let pmin = poles[0].rate;
    for q in poles { if q.rate < pmin { pmin = q.rate; } }
    let N = 4;
    let S = [];
    for i in 0..N { let row = []; for j in 0..N { row.push(0.0); } S.push(row); }
    let rhs = [0.0, 0.0, 0.0, 0.0];
    for k in 0..hf.len() {
        let t = hf[k][0] * dt;
        if t <= t1 { continue; }
        let b = [1.0, exp(-pmin * (t - t1)), sin(w * t), cos(w * t)];
        for i in 0..N { rhs[i] += b[i] * f[k]; for j in 0..N { S[i][j] += b[i] * b[j]; } }
    }
    // Gaussian elimination (S symmetric positive definite)
    for i in 0..N {
        for r in (i + 1)..N {
            let q = S[r][i] / S[i][i];
            for j in i..N { S[r][j] -= q * S[i][j]; }
            rhs[r] -= q * rhs[i];
        }
    }
    let c = [0.0, 0.0, 0.0, 0.0];
    for ii in 0..N {
        let i = N - 1 - ii;
        let s = rhs[i];
        for j in (i + 1)..N { s -= S[i][j] * c[j]; }
        c[i] = s / S[i][i];
    }
    let m = rheo.modulus(P, w);
    let amp = (c[2] * c[2] + c[3] * c[3]).sqrt();
    let amp_err = amp / (U0 * m.gabs) - 1.0;
    let phase_err = atan(c[3], c[2]) * 180.0 / PI() - m.delta;
    let tol = 1.0e-9 * fmax;
    let rings = sign_changes(f, tol) - sign_changes(fr, tol);
    #{ steps: hf.len(), wall: wall, err: emax / fmax, rings: rings,
       nan: !ok || !finite_all(f) || emax.is_nan(), amp: amp_err, phase: phase_err }
}

fn run_creep(P, scheme, dt, T) {
    let F = 0.05 * R / rheo.creep(P, T);
    let m = (1.0 / step_compliance(P, dt)) * (dt / SAFETY) * (dt / SAFETY);
    two_discs(P, scheme, dt, 2.0 * R);
ball attribute density [m / (PI() * R * R)] damp [DAMP] range id 2
ball fix velocity spin range id 1
ball fix velocity-y spin range id 2
ball attribute force-applied [-F] 0 range id 2
ball history name 'x' displacement-x id 2
    let n = (T / dt).ceiling().to_int();
    let t0 = timestamp();
    let ok = true;
    try {
model cycle [n]
    } catch (e) { print(`  creep scheme ${scheme} dt ${dt}: stopped: ${e}`); ok = false; }
    let wall = t0.elapsed;
    let h = history.get("x");
    let ts = h.map(|p| p[0] * dt);
    let ue = rheo.creep(P, ts).map(|j| F * j);
    let u = h.map(|p| -p[1]);
    let emax = 0.0;
    let uw = []; let uew = [];
    for k in 0..u.len() {
        if ts[k] < T / 10.0 { continue; }
        uw.push(u[k]); uew.push(ue[k]);
        let e = (u[k] - ue[k]).abs() / ue[k];
        if e > emax || e.is_nan() { emax = e; }
    }
    let tol = 1.0e-9 * ue[ue.len() - 1];
    let rings = sign_changes(uw, tol) - sign_changes(uew, tol);
    #{ steps: h.len(), wall: wall, err: emax, rings: rings,
       nan: !ok || !finite_all(u) || emax.is_nan(), amp: (), phase: () }
}

// ------------------------------------------------------------------ sweep

let MEASURE = #{
    relax: "max|f-fref|/max|fref|, fref = u0/dt [R(t)-R(t-dt)]",
    sine: "max|f-fref|/max|fref|, fref = exact response of the sampled input",
    creep: "max |u-uref|/uref over t >= T/10, uref = F J(t)",
};

let rows = [];
let start = timestamp();
for S in SETS {
    let P = S.P;
    let poles = rheo.poles(P);
    let pmin = poles[0].rate; let pmax = rheo.p_max(P);
    for q in poles { if q.rate < pmin { pmin = q.rate; } }
    let lengths = #{
        relax: 6.0 / pmin * scale,
        sine: max(2.0, (4.0 * scale).round()) / FSINE,   // whole periods, at least 2
        creep: 10.0 * P.ck[0] / P.kk[0] * scale,
    };
    for kase in ["relax", "sine", "creep"] {
        let T = lengths[kase];
        for scheme in SCHEMES {
            let prev = ();
            for dt in DTS {
                let res = switch kase {
                    "relax" => run_relax(P, scheme, dt, T),
                    "sine" => run_sine(P, scheme, dt, T),
                    _ => run_creep(P, scheme, dt, T),
                };
                // observed order of convergence against the previous dt (blank
                // at round-off level)
                let order = if prev == () || prev.err < 1.0e-11 || res.err < 1.0e-11 { () } else {
                    ln(res.err / prev.err) / ln(dt / prev.dt) };
                res.dt = dt;
                prev = res;
                rows.push([kase, S.name, scheme, dt, res.steps, res.wall, res.err,
                           if order == () { "" } else { order },
                           res.rings, res.nan, pmax * dt / 2.0,
                           if res.amp == () { "" } else { res.amp },
                           if res.phase == () { "" } else { res.phase },
                           MEASURE[kase]]);
            }
        }
    }
}
let sweep_wall = start.elapsed;

let header = ["case", "set", "scheme", "dt_s", "steps", "wall_s", "err", "order",
              "rings", "nan", "pmax_dt_half", "amp_err", "phase_err_deg", "err_measure"];
table.write("burgers_speed_vs_error.csv", header, rows);

// ------------------------------------------------------------------ plots

fn lg(x) { if x > 1.0e-17 { x.log() } else { -17.0 } }
for S in SETS {
    let xs_dt = []; let xs_w = []; let ys = []; let labels = [];
    for kase in ["relax", "sine", "creep"] {
        for scheme in SCHEMES {
            let a = []; let b = []; let y = [];
            for r in rows {
                if r[0] == kase && r[1] == S.name && r[2] == scheme {
                    a.push(lg(r[3])); b.push(lg(r[5])); y.push(lg(r[6]));
                }
            }
            xs_dt.push(a); xs_w.push(b); ys.push(y);
            labels.push(`${kase} scheme ${scheme}`);
        }
    }
    plot.xy(xs_dt, ys, #{ file: out.dir() + `/burgers_err_vs_dt_${S.name}.png`,
        title: `burger, ${S.name} set: error against timestep`,
        xlabel: "log10(dt / s)", ylabel: "log10(error)  (0 drawn at -17)", label: labels, size: [900, 650] });
    plot.xy(xs_w, ys, #{ file: out.dir() + `/burgers_err_vs_wall_${S.name}.png`,
        title: `burger, ${S.name} set: error against wall time`,
        xlabel: "log10(wall time / s)", ylabel: "log10(error)  (0 drawn at -17)", label: labels, size: [900, 650] });
}

// ------------------------------------------------------------------ table

print("");
print(`burger speed vs error (scale ${scale}); err: relax/sine max|f-fref|/max|fref|, creep max pointwise relative error of the overlap after T/10`);
print(pad("case", 6) + pad("set", 9) + pad("sch", 4) + pad("dt", 9) + pad("steps", 8) + pad("wall_s", 9) +
      pad("err", 9) + pad("order", 6) + pad("rings", 6) + pad("nan", 4) + pad("p*dt/2", 8) + "amp_err  phase_err");
for r in rows {
    let order = if r[7] == "" { "" } else { (r[7] * 10.0).round() / 10.0 };
    print(pad(r[0], 6) + pad(r[1], 9) + pad(r[2], 4) + pad(sci(r[3], 2), 9) + pad(r[4], 8) +
          pad(sci(r[5], 2), 9) + pad(sci(r[6], 2), 9) + pad(order, 6) + pad(r[8], 6) +
          pad(if r[9] { "yes" } else { "no" }, 4) + pad(sci(r[10], 2), 8) +
          (if r[11] == "" { "" } else { pad(sci(r[11], 2), 9) + sci(r[12], 2) }));
}
print(`sweep wall time: ${sci(sweep_wall, 3)} s`);

// ------------------------------------------------- cost of the contact law
// cost_pairs independent pairs of fixed overlapping discs (relaxation), fixed
// dt = 1e-5, cost_steps cycles; the same with the linear model gives the cost
// of everything but the law. gburgers with 4 Kelvin elements for comparison.

fn cost_run(model_props, pairs, steps) {
model new
model domain extent -1 [3.0 * R * pairs + 1.0]
    command("contact cmat default model " + model_props);
    for k in 0..pairs {
        let y = 3.0 * R * k;
ball create id [2 * k + 1] radius [R] position 0 [y]
ball create id [2 * k + 2] radius [R] position [2.0 * R - U0] [y]
    }
ball attribute density 1000
ball fix velocity spin
model mechanical timestep fix 1.0e-5
model cycle 1
    let t0 = timestamp();
model cycle [steps]
    t0.elapsed
}

let Pm = SETS[0].P;
let bur = `burger property bur_knm ${Pm.km} bur_cnm ${Pm.cm} bur_knk ${Pm.kk[0]} bur_cnk ${Pm.ck[0]} bur_ksm ${Pm.km} bur_csm ${Pm.cm} bur_ksk ${Pm.kk[0]} bur_csk ${Pm.ck[0]}`;
let gb4 = "gburgers property gb_knm 5e6 gb_cnm 5e3 gb_knk 5e5 1e6 2e6 4e6 gb_cnk 5e2 1e2 2e1 4e0 gb_ksm 5e6 gb_csm 5e3 gb_ksk 5e5 1e6 2e6 4e6 gb_csk 5e2 1e2 2e1 4e0";
let variants = [
    ["linear", "linear property kn 5e6 ks 5e6"],
    ["burger scheme 0", bur + " bur_scheme 0"],
    ["burger scheme 1", bur + " bur_scheme 1"],
    ["gburgers n=4 scheme 0", gb4 + " gb_scheme 0"],
    ["gburgers n=4 scheme 1", gb4 + " gb_scheme 1"],
];
let cost_rows = [];
print("");
print(`cost: ${cost_pairs} contacts x ${cost_steps} steps (dt 1e-5), best of 3`);
let base = 0.0;
for v in variants {
    let best = 1.0e30;
    for rep in 0..3 { let w = cost_run(v[1], cost_pairs, cost_steps); if w < best { best = w; } }
    let per = best / (cost_pairs * cost_steps) * 1.0e9;
    if v[0] == "linear" { base = per; }
    cost_rows.push([v[0], cost_pairs, cost_steps, best, per, per - base]);
    print(pad(v[0], 24) + pad(sci(best, 3) + " s", 13) + pad(sci(per, 3) + " ns/contact-step", 26) +
          "law minus linear: " + sci(per - base, 3) + " ns");
}
table.write("burgers_cost.csv", ["variant", "contacts", "steps", "wall_s", "ns_per_contact_step", "ns_minus_linear"], cost_rows);
print(`total wall time: ${sci(start.elapsed, 3)} s; output in ${out.dir()}`);
