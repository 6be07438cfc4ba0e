// rheology.rhai: from rheometer data to a generalized Burgers model, as
// the thesis characterises its bitumen (§3.2, Figs. 3.6–3.19, Table 4.1),
// inside rpfc:
//  1. Table 4.1's six temperature columns: |G*| and δ against frequency
//     and where the columns give implausible values;
//  2. synthetic rheometer isotherms from one column under a known WLF law
//     with 1 % noise (Table 4.1's columns are separate fits, not one
//     thermorheologically simple material, so one column stands for the
//     material), written as a CSV and read back;
//  3. the master curve rebuilt by time–temperature superposition, C₁ and
//     C₂ recovered (eq. 45);
//  4. generalized (five Kelvin elements) and four-parameter (one Kelvin)
//     Burgers models fitted to the master curve by eq. 46, their
//     objectives compared (the thesis found the four-parameter model
//     markedly worse, Fig. 3.13; its SSM values depend on its data and are
//     not a target here).
// The conversion of the fitted parameters to contact properties is not
// in rpfc yet (issue 17), so the script stops at the fitted model.
//
//   rpfc scripts/rheology.rhai [--set column=2] [--set noise=0.01] [--out out/rheology]
//
// Where the thesis is silent this script chose: the 10 °C column (2) as
// the material's master curve at T_r = 10 °C; C₁ = 19, C₂ = 92 K (of the
// order the thesis's Fig. 3.12 shows for bitumen); isotherms at −10 … 40 °C
// every 10 °C, 15 frequencies each over 0.1–100 rad/s (a DSR's usual
// range); noise: each G′, G″ times (1 + noise·z) with z a deterministic
// pseudo-random normal deviate (a fixed seed, so runs repeat).
//
// Outputs in out.dir(): table_4_1_modulus.png and table_4_1_delta.png
// (|G*| and δ of the six columns), isotherms.csv (the synthetic data),
// master_curve.png (the shifted data and both fits), shift_factors.png
// (the shifts and the WLF line), fits.csv, summary.txt; reports c1, c2,
// their errors, the two objectives and their ratio.

let column = param("column", 2);
let noise = param("noise", 0.01);
let c1_true = param("c1", 19.0);
let c2_true = param("c2", 92.0);
let t_ref = param("t_ref", 10.0);
if column < 0 || column > 5 { throw `column must be 0 to 5 (Table 4.1: -30, 0, 10, 30, 60, 90 °C), got ${column}`; }
if noise < 0.0 || noise > 0.2 { throw `noise must be in [0, 0.2], got ${noise}`; }
let temps_4_1 = [-30, 0, 10, 30, 60, 90];

// 1. Table 4.1.
let lw = [];
for k in 0..61 { lw.push(-3.0 + 6.0 * k / 60.0); }
let xs = []; let gs = []; let ds = []; let labels = [];
let remarks = [];
for col in 0..6 {
    let p = rheo.table_4_1(col);
    let g = []; let d = [];
    let gmin = 1e300;
    for x in lw {
        let m = rheo.modulus(p, 10.0 ** x);
        g.push(m.gabs.log());
        d.push(m.delta);
        if m.gabs < gmin { gmin = m.gabs; }
    }
    xs.push(lw); gs.push(g); ds.push(d);
    labels.push(`${temps_4_1[col]} °C`);
    let pmax = rheo.p_max(p);
    let dt0 = 2.0 / pmax;
    if gmin < 1.0 {
        remarks.push(`Table 4.1 at ${temps_4_1[col]} °C: |G*| falls to ${gmin} Pa at 1e-3 rad/s, implausibly soft for bitumen (a DEM model there needs other data); the synthetic isotherms below read column ${column} only at the reduced frequencies they span`);
    }
    if dt0 < 1e-9 {
        remarks.push(`Table 4.1 at ${temps_4_1[col]} °C: the fastest Kelvin element relaxes at ${pmax} 1/s, so bur_scheme 0 needs Δt < 2/p_max = ${dt0} s; use gb_scheme 1 (exact) or drop that element in a DEM model`);
    }
}
plot.xy(xs, gs, #{ file: `${out.dir()}/table_4_1_modulus.png`, title: "Table 4.1: |G*| against frequency", xlabel: "log10 ω [rad/s]", ylabel: "log10 |G*| [Pa]", label: labels });
plot.xy(xs, ds, #{ file: `${out.dir()}/table_4_1_delta.png`, title: "Table 4.1: phase angle against frequency", xlabel: "log10 ω [rad/s]", ylabel: "δ [°]", label: labels });

// 2. Synthetic isotherms: the column's model at reduced frequencies
// a_T·ω, with noise from a fixed-seed generator (Box–Muller on an LCG).
let material = rheo.table_4_1(column);
let truth = #{ c1: c1_true, c2: c2_true, t_ref: t_ref };
let state = 12345;
fn uniform(s) { (s + 0.5) / 2147483648.0 }
let rows = [];
for t in [-10.0, 0.0, 10.0, 20.0, 30.0, 40.0] {
    let at = 10.0 ** rheo.wlf_shift(truth, t);
    for k in 0..15 {
        let w = 10.0 ** (-1.0 + 3.0 * k / 14.0);
        let m = rheo.modulus(material, w * at);
        let z = [];
        for j in 0..2 {
            state = (state * 1103515245 + 12345) % 2147483648;
            let u1 = uniform(state);
            state = (state * 1103515245 + 12345) % 2147483648;
            let u2 = uniform(state);
            z.push((-2.0 * u1.ln()).sqrt() * (2.0 * 3.141592653589793 * u2).cos());
        }
        rows.push([t, w, m.g1 * (1.0 + noise * z[0]), m.g2 * (1.0 + noise * z[1])]);
    }
}
table.write("isotherms.csv", ["temperature", "omega", "G1", "G2"], rows);
let data = rheo.read_csv(`${out.dir()}/isotherms.csv`);

// 3. Superposition.
let s = rheo.superpose(data, t_ref);
let c1_err = s.wlf.c1 / c1_true - 1.0;
let c2_err = s.wlf.c2 / c2_true - 1.0;
let st = []; let sa = []; let wt = []; let wa = [];
for x in s.shifts { st.push(x.temperature); sa.push(x.log_at); }
for k in 0..51 { let t = -10.0 + k; wt.push(t); wa.push(rheo.wlf_shift(s.wlf, t)); }
plot.xy([st, wt], [sa, wa], #{ file: `${out.dir()}/shift_factors.png`, title: "Shift factors and the WLF fit (Fig. 3.12)", xlabel: "T [°C]", ylabel: "log10 a_T", label: ["from the overlap", `WLF C1 ${s.wlf.c1}, C2 ${s.wlf.c2}`] });

// 4. Fits.
let gen = rheo.fit(s.master, 5);
let four = rheo.fit(s.master, 1);
let mx = []; let m1 = []; let m2 = []; let f51 = []; let f52 = []; let f11 = []; let f12 = [];
let fit_rows = [];
for k in 0..s.master.len() {
    let p = s.master[k];
    mx.push(p.omega.log()); m1.push(p.g1.log()); m2.push(p.g2.log());
    let a = gen.fitted[k]; let b = four.fitted[k];
    f51.push(a.g1_fit.log()); f52.push(a.g2_fit.log());
    f11.push(b.g1_fit.log()); f12.push(b.g2_fit.log());
    fit_rows.push([p.omega, p.temperature, p.g1, p.g2, a.g1_fit, a.g2_fit, b.g1_fit, b.g2_fit]);
}
table.write("fits.csv", ["reduced_omega", "temperature", "G1", "G2", "G1_n5", "G2_n5", "G1_n1", "G2_n1"], fit_rows);
plot.xy([mx, mx, mx, mx, mx, mx], [m1, m2, f51, f52, f11, f12], #{ file: `${out.dir()}/master_curve.png`, title: `Master curve at ${t_ref} °C and fitted models (Figs. 3.13–3.19)`, xlabel: "log10 a_T ω [rad/s]", ylabel: "log10 G [Pa]", label: ["G' data", "G'' data", "G' five Kelvin", "G'' five Kelvin", "G' one Kelvin", "G'' one Kelvin"] });

let lines = [
    `rheology: Table 4.1 column ${column} (${temps_4_1[column]} °C) as the material at ${t_ref} °C, WLF C1 ${c1_true}, C2 ${c2_true}, noise ${noise}`,
    `  superposition of ${s.shifts.len()} isotherms: C1 ${s.wlf.c1} (${c1_err}), C2 ${s.wlf.c2} (${c2_err}), WLF residual ${s.wlf.rms} decades`,
    `  eq. 46 objective over ${s.master.len()} points: five Kelvin elements ${gen.objective}, one Kelvin element ${four.objective} (${four.objective / gen.objective}× worse)`,
    `  (with noise ${noise} each point adds about 2·noise² = ${2.0 * noise * noise} to the objective: ${2.0 * noise * noise * s.master.len()} for a perfect model)`,
];
for r in remarks { lines.push(`  ${r}`); }
lines.push("  conversion to contact properties: not in rpfc yet (issue 17)");
for l in lines { print(l); }
out.write("summary.txt", lines.reduce(|a, l| a + l + "\n", ""));
report("c1", s.wlf.c1);
report("c2", s.wlf.c2);
report("c1_error", c1_err);
report("c2_error", c2_err);
report("wlf_rms", s.wlf.rms);
report("objective_n5", gen.objective);
report("objective_n1", four.objective);
report("objective_ratio", four.objective / gen.objective);
report("noise_floor", 2.0 * noise * noise * s.master.len());
report("implausible_columns", remarks.len());
