// Burgers contact model (`burger`), normal direction: a creep curve and a
// relaxation curve, numerical (bur_scheme 0 and 1) against the closed forms,
// in the manner of the thesis's Fig. 4.27.
//
// Run:   rpfc scripts/verify/burgers_creep_relaxation.rhai [--set dt=5e-5] [--out DIR]
// Writes into out.dir() (default out/burgers_creep_relaxation):
//   burgers_creep.csv        t_s, u_scheme0_m, u_scheme1_m, u_closed_m
//   burgers_relaxation.csv   t_s, f_scheme0_N, f_scheme1_N, f_closed_N, f_closed_ramp_N
//   burgers_creep.png, burgers_relaxation.png   (numerical and closed form per plot;
//   the relaxation plot has a log10 time axis)
//
// Contact (SI units): Km = 5e6 N/m, Cm = 5e3 N·s/m, Kk = 5e5 N/m, Ck = 5e2 N·s/m
// (the "moderate" set of burgers_speed_vs_error.rhai: Maxwell and Kelvin
// times 1e-3 s, relaxation rates 83.9 and 1.19e4 1/s, so scheme 0 rings for
// dt > 2/p_max = 1.68e-4 s). The shear direction gets the same values and sees
// no shear motion. Discs of radius 0.01 m along x, tension allowed.
// dt: fixed timestep (default 5e-5 s, p_max dt/2 = 0.30).
//
// Creep: ball 1 fixed; ball 2 free in x only, from rest at touching, pushed
// against ball 1 by force-applied F = 50 N, local damping 0.7, mass
// m = k (dt/0.8)^2 with k = 1/C (thesis eq. 66), i.e. the lightest disc the
// explicit law of motion allows at this dt (inertial time 1.25 dt).
// Closed form (verification.md §3.2): u(t) = F/Km + F t/Cm + (F/Kk)(1 - e^{-Kk t/Ck}).
// The disc needs a few steps to take up the instantaneous overlap F/Km, which
// leaves a small offset of the dashpots (of order F dt/Cm) for both schemes.
//
// Relaxation: two fixed discs created with overlap u0 = 1e-5 m. Closed form
// (§3.3): f(t) = u0 G(t) (rheo.relax, two exponentials). The model feels a new
// overlap over its first step (the increment is the overlap change since the
// last step), so the exact response of what it is given is the ramp form
// f(t) = (u0/dt)[R(t) - R(t - dt)], R = rheo.ramp(P, 1, t) (column
// f_closed_ramp_N); the two closed forms differ only in the first steps.

let dt = param("dt", 5.0e-5) * 1.0;
let P = #{ km: 5.0e6, cm: 5.0e3, kk: [5.0e5], ck: [5.0e2] };
let R = 0.01;
let F = 50.0;
let U0 = 1.0e-5;
let T_CREEP = 0.02;
let T_RELAX = 0.03;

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

// Creep: overlap history [[t, u]] of one scheme.
fn creep(P, scheme, dt) {
    let a = 1.0 + P.kk[0] * dt / (2.0 * P.ck[0]);
    let c = dt / (2.0 * a * P.ck[0]) + 1.0 / P.km + dt / (2.0 * P.cm);
    let m = (1.0 / c) * (dt / 0.8) * (dt / 0.8);
    two_discs(P, scheme, dt, 2.0 * R);
ball attribute density [m / (PI() * R * R)] damp 0.7 range id 2
ball fix velocity spin range id 1
ball fix velocity-y spin range id 2
ball attribute force-applied [-F] 0 range id 2
ball history name 'x' displacement-x id 2
model cycle [(T_CREEP / dt).round().to_int()]
    history.get("x").map(|p| [p[0] * dt, -p[1]])
}

// Relaxation: normal force history [[t, f]] of one scheme.
fn relax(P, scheme, dt) {
    two_discs(P, scheme, dt, 2.0 * R - U0);
ball fix velocity spin
ball history name 'f' force-contact-x id 2
model cycle [(T_RELAX / dt).round().to_int()]
    history.get("f").map(|p| [p[0] * dt, p[1]])
}

let t0 = timestamp();

// ---- creep
let c0 = creep(P, 0, dt);
let c1 = creep(P, 1, dt);
let tc = c0.map(|p| p[0]);
let uc = rheo.creep(P, tc).map(|j| F * j);
let rows = [];
let e0 = 0.0; let e1 = 0.0;
for k in 0..tc.len() {
    rows.push([tc[k], c0[k][1], c1[k][1], uc[k]]);
    if tc[k] >= T_CREEP / 10.0 {
        let a = (c0[k][1] - uc[k]).abs() / uc[k]; if a > e0 { e0 = a; }
        let b = (c1[k][1] - uc[k]).abs() / uc[k]; if b > e1 { e1 = b; }
    }
}
table.write("burgers_creep.csv", ["t_s", "u_scheme0_m", "u_scheme1_m", "u_closed_m"], rows);
let ms = tc.map(|t| t * 1000.0);
let mm = |xs| xs.map(|x| x * 1000.0);
plot.xy([[0.0] + ms, [0.0] + ms, [0.0] + ms],
        [[0.0] + mm.call(c0.map(|p| p[1])), [0.0] + mm.call(c1.map(|p| p[1])), [0.0] + mm.call(uc)],
        #{ file: out.dir() + "/burgers_creep.png", size: [900, 600],
           title: `burger creep, F = ${F} N, dt = ${dt} s`,
           xlabel: "time [ms]", ylabel: "normal overlap u [mm]",
           label: ["numerical, bur_scheme 0", "numerical, bur_scheme 1",
                   "closed form F/Km + Ft/Cm + (F/Kk)(1 - exp(-Kk t/Ck))"] });

// ---- relaxation
let r0 = relax(P, 0, dt);
let r1 = relax(P, 1, dt);
let tr = r0.map(|p| p[0]);
let g = rheo.relax(P, tr).map(|x| U0 * x);
let ra = rheo.ramp(P, 1.0, tr);
let rb = rheo.ramp(P, 1.0, tr.map(|t| t - dt));
let rows = [];
let peak = U0 * P.km;
let s0 = 0.0; let s1 = 0.0; let q0 = 0.0; let q1 = 0.0;
for k in 0..tr.len() {
    let fr = U0 / dt * (ra[k] - rb[k]);
    rows.push([tr[k], r0[k][1], r1[k][1], g[k], fr]);
    let a = (r0[k][1] - g[k]).abs() / peak; if a > s0 { s0 = a; }
    let b = (r1[k][1] - g[k]).abs() / peak; if b > s1 { s1 = b; }
    let a = (r0[k][1] - fr).abs() / peak; if a > q0 { q0 = a; }
    let b = (r1[k][1] - fr).abs() / peak; if b > q1 { q1 = b; }
}
table.write("burgers_relaxation.csv",
            ["t_s", "f_scheme0_N", "f_scheme1_N", "f_closed_N", "f_closed_ramp_N"], rows);
// log time axis, so both relaxation times show; the closed form on a fine
// log grid from dt/20, the numbers at the steps
let tg = [];
for k in 0..=200 { tg.push(dt / 20.0 * (20.0 * T_RELAX / dt) ** (k / 200.0)); }
let gg = rheo.relax(P, tg).map(|x| U0 * x);
let ga = rheo.ramp(P, 1.0, tg);
let gb = rheo.ramp(P, 1.0, tg.map(|t| t - dt));
let gr = [];
for k in 0..tg.len() { gr.push(U0 / dt * (ga[k] - gb[k])); }
let lg = |xs| xs.map(|t| t.log());
plot.xy([lg.call(tr), lg.call(tr), lg.call(tg), lg.call(tg)],
        [r0.map(|p| p[1]), r1.map(|p| p[1]), gg, gr],
        #{ file: out.dir() + "/burgers_relaxation.png", size: [900, 600],
           title: `burger relaxation, u0 = ${U0} m, dt = ${dt} s`,
           xlabel: "log10(time / s)", ylabel: "normal force f [N]",
           label: ["numerical, bur_scheme 0", "numerical, bur_scheme 1",
                   "closed form u0 G(t) (two exponentials)",
                   "closed form, overlap applied over the first step"] });

print(`dt = ${dt} s, p_max dt/2 = ${rheo.p_max(P) * dt / 2.0}`);
print(`creep (${tc.len()} steps): max |u - F J(t)| / F J(t) for t >= ${T_CREEP / 10.0} s: scheme 0 ${e0}, scheme 1 ${e1}`);
print(`relaxation (${tr.len()} steps), max |f - fref| / (Km u0):`);
print(`  against u0 G(t) (step):            scheme 0 ${s0}, scheme 1 ${s1}`);
print(`  against the first-step ramp form:  scheme 0 ${q0}, scheme 1 ${q1}`);
print(`wall time ${t0.elapsed} s; output in ${out.dir()}`);
