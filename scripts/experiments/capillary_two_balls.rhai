// capillary_two_balls.rhai: the thesis's two-ball check of the liquid
// bridge–Burgers model (§4.4.1, Fig. 4.28) with the `burgerfcap` plugin:
// two balls stacked, the lower fixed, the upper moved down into contact
// and back up until the bridge breaks, the capillary force against the
// gap, in both capillary laws of the plugin — the published one
// (`cap_compat 0`, eqs. 68–73) and appendix A's code as printed for 2D
// (`cap_compat 1`) — each against its closed form written out here from
// the equations (not from the plugin's code).
//
//   cargo build --release -p burgerfcap
//   rpfc scripts/experiments/capillary_two_balls.rhai [--set size=smoke]
//        [--set plugin=path/to/libburgerfcap.so] [--out out/capillary]
//
// Where the thesis is silent this script chose:
// - radius 0.5 mm (a grain of 1 mm, inside Table 4.2's 0.6–2.36 mm), water's
//   surface tension γ = 0.072 N/m, contact angle 0, fluid layer φ = 0.05
//   (the thesis gives none of them: its −5.38e-8 N at a gap of 10 nm needs
//   γR about 8.6e-9 N, far below water on a grain of this size, so the
//   force here is larger; the conclusion, capillary force negligible next
//   to the contact forces, is checked by `cap_share` below);
// - the bridge volume of eq. 73 as appendix A's 3D branch computes it, the
//   balls' fluid layers as spheres: V = Σ (4/3)πR³((1+φ)³ − 1); c = 0.9
//   (Richefeu et al. 2006);
// - the Burgers part with Table 4.3's bitumen–quartz parameters at 10 °C
//   (GPa and GPa·s as N/m and N·s/m), friction 0.5;
// - the path: from a gap of 1.2 cap_dcreate down to an overlap of 0.1 mm
//   (the thesis: "displaced vertically down by 0.1 mm") in `steps` cycles,
//   then up to 1.2 cap_dbreak in as many; both balls have fixed velocities
//   (no dynamics, so any timestep is stable; Δt = 1e-4 s).
//
// Outputs in out.dir(): force_gap_compat0.csv and force_gap_compat1.csv
// (gap, capillary force of the model and of the closed form, Burgers part,
// total normal force, bridge state), capillary.png (force against gap for
// both laws and both closed forms), summary.txt, run.json. Reports f0, the
// rupture distance, the force at a gap of 10 nm and the largest deviation
// from the closed form, per law.

let size = param("size", "default");
let smoke = size == "smoke";
let plugin = param("plugin", "burgerfcap");   // a base name is searched next to rpfc
let r = param("radius", 5.0e-4);
let sten = param("sten", 0.072);
let phi = param("phi", 0.05);
let theta = param("theta", 0.0);             // degrees
let overlap = param("overlap", 1.0e-4);      // how far the upper ball is pushed in
let steps = param("steps", if smoke { 300 } else { 3000 });
let dt = 1e-4;
let PI = 3.141592653589793;
if r <= 0.0 || phi <= 0.0 || sten < 0.0 { throw `radius and phi must be positive and sten not negative (got ${r}, ${phi}, ${sten})`; }
if theta < 0.0 || theta >= 90.0 { throw `theta must be in [0, 90) degrees, got ${theta}`; }
if steps < 10 { throw `steps must be at least 10, got ${steps}`; }

// The plugin, once per session (a second load says it is loaded).
try {
    command(`program load contactmodelmechanical '${plugin}'`);
} catch (e) {
    if !`${e}`.contains("already loaded") {
        throw `capillary_two_balls: cannot load the burgerfcap plugin ('${plugin}'): build it with cargo build --release -p burgerfcap, or give its path with --set plugin=...; ${e}`;
    }
}

// Table 4.3, bitumen–quartz, 10 °C.
let burgers = "bur_knk 11.13e9 bur_cnk 6.7e9 bur_ksk 5.61e9 bur_csk 3.05e9 bur_knm 6.1e9 bur_cnm 9.6e9 bur_ksm 3.45e9 bur_csm 6.5e9 fric 0.5";

// The closed forms, from the equations. Published (eqs. 68–73, V of the
// 3D branch): f0 = −2πγ cosθ √(R1R2), dcreate = φ(R1+R2),
// dbreak = (1 + θ/2)V^(1/3), λ = (c/√2) V^(1/2) r^(−1/2) (1/R1 + 1/R2)^(1/2).
// Appendix A, 2D branch as printed: V = Σ πR²(φ² + 2φ), dbreak = V^(1/3),
// f0 = −2πγ√(R1R2), λ = 0.9 √(V (1/R1 + 1/R2) max(R1/R2, R2/R1) / 2).
fn bridge(compat, r1, r2, phi, sten, theta) {
    let PI = 3.141592653589793;
    let th = theta * PI / 180.0;
    if compat == 0 {
        let v = 4.0 / 3.0 * PI * (r1 * r1 * r1 + r2 * r2 * r2) * ((1.0 + phi) * (1.0 + phi) * (1.0 + phi) - 1.0);
        let ratio = if r1 > r2 { r1 / r2 } else { r2 / r1 };
        #{ v: v, dcreate: phi * (r1 + r2), dbreak: (1.0 + th / 2.0) * v ** (1.0 / 3.0),
           f0: -2.0 * PI * sten * th.cos() * (r1 * r2).sqrt(),
           lambda: 0.9 / 2.0.sqrt() * v.sqrt() / ratio.sqrt() * (1.0 / r1 + 1.0 / r2).sqrt() }
    } else {
        let v = PI * (r1 * r1 + r2 * r2) * (phi * phi + 2.0 * phi);
        let ratio = if r1 > r2 { r1 / r2 } else { r2 / r1 };
        #{ v: v, dcreate: phi * (r1 + r2), dbreak: v ** (1.0 / 3.0),
           f0: -2.0 * PI * sten * (r1 * r2).sqrt(),
           lambda: 0.9 * (v * (1.0 / r1 + 1.0 / r2) * ratio / 2.0).sqrt() }
    }
}
// Eq. 72 while a bridge exists.
fn cap_force(b, gap) {
    if gap <= 0.0 { b.f0 } else { b.f0 * (-gap / b.lambda).exp() }
}

let curves_x = [];
let curves_y = [];
let labels = [];
let summary = "";
let rows_all = [];
for compat in [0, 1] {
    let b = bridge(compat, r, r, phi, sten, theta);
    command("model new");
    let span = 3.0 * r + 1.5 * b.dbreak;
    command(`model domain extent ${-span} ${span} ${-span} ${span}`);
    command(`model mechanical timestep fix ${dt}`);
    command(`contact cmat default model burgerfcap property ${burgers} cap_phi ${phi} cap_sten ${sten} cap_theta ${theta} cap_compat ${compat}`);
    let g0 = 1.2 * b.dcreate;
    command(`ball create id 1 radius ${r} position (0,0)`);
    command(`ball create id 2 radius ${r} position (0,${2.0 * r + g0})`);
    command("ball attribute density 2650");
    command("ball fix velocity spin");
    let legs = [[-(g0 + overlap) / (steps * dt), steps],
                [(overlap + 1.2 * b.dbreak) / (steps * dt), steps]];
    let bridged = false;
    let rows = [];
    let xs = [];
    let ys = [];
    let yc = [];
    let err = 0.0;
    let gap_prev = g0;
    let f_prev = 0.0;
    let f10 = 0.0;
    let cap_share = 0.0;
    for leg in legs {
        command(`ball attribute velocity-y ${leg[0]} range id 2`);
        for k in 0..leg[1] {
            command("model cycle 1");
            let gap = wall_gap(r);
            // The closed form's bridge: forms below dcreate, breaks beyond dbreak.
            if gap < b.dcreate { bridged = true; }
            if gap > b.dbreak { bridged = false; }
            let closed = if bridged { cap_force(b, gap) } else { 0.0 };
            let cs = contact.list();
            let fm = 0.0; let fb = 0.0; let fnt = 0.0; let st = 0;
            if cs.len() > 0 {
                let c = cs[0];
                fm = c.prop("cap_force");
                fb = c.force_part("burger").x;
                fnt = c.force_normal;
                st = if c.prop("cap_state") { 1 } else { 0 };
            }
            err = err.max((fm - closed).abs() / b.f0.abs());
            // The force at a gap of 10 nm on the way out, interpolated
            // between the steps either side.
            if leg[0] > 0.0 && gap_prev < 1e-8 && gap >= 1e-8 {
                f10 = f_prev + (fm - f_prev) * (1e-8 - gap_prev) / (gap - gap_prev);
            }
            gap_prev = gap;
            f_prev = fm;
            // At the deepest point: the capillary force against the Burgers force.
            if leg[0] < 0.0 && k == leg[1] - 1 && fb != 0.0 { cap_share = (fm / fb).abs(); }
            rows.push([compat, gap, fm, closed, fb, fnt, st]);
            xs.push(gap * 1e6);
            ys.push(fm);
            yc.push(closed);
        }
    }
    table.write(`force_gap_compat${compat}.csv`, ["cap_compat", "gap_m", "cap_force_N", "closed_form_N", "burgers_normal_N", "normal_force_N", "bridge"], rows);
    curves_x.push(xs); curves_y.push(ys); labels.push(`cap_compat ${compat}: burgerfcap`);
    curves_x.push(xs); curves_y.push(yc); labels.push(if compat == 0 { "cap_compat 0: eqs. 68-73" } else { "cap_compat 1: appendix A as printed" });
    let line = `cap_compat ${compat}: f0 = ${b.f0} N, dcreate = ${b.dcreate} m, dbreak = ${b.dbreak} (V = ${b.v}), lambda = ${b.lambda}; force at 10 nm on unloading ${f10} N (thesis -5.38e-8 N); largest deviation from the closed form ${err} of f0; |capillary / Burgers force| at the overlap of ${overlap} m: ${cap_share}`;
    print(`capillary: ${line}`);
    summary += line + "\n";
    report(`f0_compat${compat}`, b.f0);
    report(`dbreak_compat${compat}`, b.dbreak);
    report(`force_10nm_compat${compat}`, f10);
    report(`max_deviation_compat${compat}`, err);
    report(`cap_share_compat${compat}`, cap_share);
}
// The upper ball's gap to the lower (both fixed in x).
fn wall_gap(r) { ball.find(2).pos_y - ball.find(1).pos_y - 2.0 * r }

plot.xy(curves_x, curves_y, #{ file: `${out.dir()}/capillary.png`, title: "Capillary force against gap (Fig. 4.28)",
    xlabel: "gap [µm]", ylabel: "capillary force [N]", label: labels });
out.write("summary.txt", "Two-ball check of burgerfcap (thesis Fig. 4.28)\n" + summary);
