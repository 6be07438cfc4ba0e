// anisotropy.rhai: the thesis's anisotropy study of bitumen-free oil sand
// (§5.1.1, Figs. 5.7–5.13): samples of clumps with preferred grain
// orientations θ = 0°, 30°, 60°, 90° (scripts/samples/anisotropic.rhai),
// loaded axially to a strain of 0.5 % and unloaded at a constant strain
// rate under a confining stress of 150 kPa held by servo side walls.
// Outputs the deviator stress, volumetric strain, porosity and
// coordination number against the axial strain, and roses of contact
// normals and grain orientations at the start of loading, the end of
// loading and the end of unloading.
//
//   rpfc scripts/experiments/anisotropy.rhai [--set size=smoke] [--set theta=30]
//        [--set confine=1.5e5] [--out out/anisotropy]
//
// Run it from the repository's folder: scripts/samples/anisotropic.rhai is
// found relative to it (`--set sample=path/to/anisotropic.rhai` from
// elsewhere).
//
// Where the thesis is silent this script chose:
// - the samples are anisotropic.rhai's (linear contacts, emod 1e8, friction
//   0.5, dashpots 0.3), consolidated at the confining stress;
// - one load–unload cycle: the platens close at the axial strain rate until
//   ε_a = 0.5 %, then open at the same rate until the deviator stress is
//   back to zero (or ε_a to zero); the side walls follow the confining
//   stress by the built-in servo;
// - time compression, allowed for these rate-independent linear contacts:
//   the strain rate is the one whose inertial number I = ε̇ d √(ρ/σ) is
//   `inertial` (5e-4, quasi-static), about 90 times the thesis's 0.001 s⁻¹
//   at this grain size, and I is reported; local damping 0 while loading
//   (the dashpots damp);
// - deviator q = σ_yy − σ_xx from the wall forces, compression positive;
//   volumetric strain −ΔA/A₀; porosity 1 − Σ clump areas / A; the loop's
//   hysteresis as its area ∮ q dε_a (the energy dissipated per unit
//   volume) and the axial strain left when q is back to zero.
//
// Outputs in out.dir(): anisotropy_<θ>.csv, anisotropy_q.png,
// anisotropy_volumetric.png, roses anisotropy_<θ>_<stage>_normals.png and
// _axes.png (stage start, loaded, unloaded), summary.txt, run.json.

let size = param("size", "default");
let smoke = size == "smoke";
let theta_set = param("theta", -1.0);
let confine = param("confine", 1.5e5);
let amplitude = param("amplitude", 0.005);
let inertial = param("inertial", 5.0e-4);
let records = param("records", if smoke { 40 } else { 100 });
let sample = param("sample", "scripts/samples/anisotropic.rhai");
let thetas = if theta_set >= 0.0 { [theta_set] } else if smoke { [0.0, 90.0] } else { [0.0, 30.0, 60.0, 90.0] };
if amplitude <= 0.0 || amplitude > 0.05 { throw `amplitude must be in (0, 0.05], got ${amplitude}`; }
let PI = 3.141592653589793;

fn box_w() { wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x }
fn box_h() { wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y }
fn sides() {
    let h = box_h();
    let r = wall.find("vesselRight"); r.servo_force = vec(-confine * h, 0.0);
    let l = wall.find("vesselLeft"); l.servo_force = vec(confine * h, 0.0);
}
fn stresses() {
    [wall.find("vesselRight").force_contact_x / box_h(), wall.find("vesselTop").force_contact_y / box_w()]
}

let xs = []; let qs = []; let vs = []; let labels = [];
let summary = "Anisotropy study (thesis §5.1.1): one load-unload cycle to 0.5 % axial strain\n";
param_default("stress", confine);
for theta in thetas {
    param_default("theta", theta);
    print(`anisotropy: θ = ${theta}°: building the sample`);
    command(`program call '${sample}'`);
    command("wall servo activate off");
    let w0 = box_w(); let h0 = box_h();
    let a0 = w0 * h0;
    let solid = 0.0; let d_sum = 0.0; let m = 0.0;
    for c in clump.list() { solid += c.area; m += c.mass_inertial; d_sum += 2.0 * (c.area / PI).sqrt(); }
    let d = d_sum / clump.num();
    let rate = inertial / (d * (m / solid / confine).sqrt());
    let v = 0.5 * rate * h0;
    let dt = mech.timestep;
    let n_load = (amplitude / (rate * dt)).ceiling().to_int();
    let per = (n_load / records).max(1);
    command(`wall servo activate on force-x ${-confine * h0} velocity-max ${10.0 * v} range set name 'vesselRight'`);
    command(`wall servo activate on force-x ${confine * h0} velocity-max ${10.0 * v} range set name 'vesselLeft'`);
    command("fish callback add @sides 9.0");
    command("clump attribute damp 0");
    let tag = `${theta}`;
    let dir = out.dir();
    let rose = |stage| {
        command(`plot rose file '${dir}/anisotropy_${tag}_${stage}_normals.png' quantity normal bins 36 size 400 400`);
        command(`plot rose file '${dir}/anisotropy_${tag}_${stage}_axes.png' quantity orientation bins 36 size 400 400`);
    };
    rose.call("start");
    let rows = []; let ex = []; let eq = []; let ev = [];
    let record = || {
        let s = stresses();
        let ea = (h0 - box_h()) / h0;
        let evol = (a0 - box_w() * box_h()) / a0;
        let q = s[1] - s[0];
        rows.push([ea, q, evol, 1.0 - solid / (box_w() * box_h()), mech.coordination, s[0], s[1]]);
        ex.push(ea); eq.push(q); ev.push(evol);
        [ea, q]
    };
    // Loading: the platens close.
    command(`wall attribute velocity-y ${-v} range set name 'vesselTop'`);
    command(`wall attribute velocity-y ${v} range set name 'vesselBottom'`);
    let done = 0;
    while done < n_load {
        let k = per.min(n_load - done);
        command(`model cycle ${k}`);
        done += k;
        record.call();
    }
    let q_peak = eq[eq.len() - 1];
    rose.call("loaded");
    // Unloading: they open until q is back to zero (or ε_a to zero).
    command(`wall attribute velocity-y ${v} range set name 'vesselTop'`);
    command(`wall attribute velocity-y ${-v} range set name 'vesselBottom'`);
    let back = 0;
    loop {
        command(`model cycle ${per}`);
        back += per;
        let r = record.call();
        if r[1] <= 0.0 || r[0] <= 0.0 || back > 2 * n_load { break; }
    }
    command("wall attribute velocity 0 0 range set name 'vesselTop'");
    command("wall attribute velocity 0 0 range set name 'vesselBottom'");
    command("fish callback remove @sides 9.0");
    rose.call("unloaded");
    // The loop's area ∮ q dε_a (trapezoids; loading then unloading).
    let area = 0.0;
    for i in 1..ex.len() { area += 0.5 * (eq[i] + eq[i - 1]) * (ex[i] - ex[i - 1]); }
    let plastic = ex[ex.len() - 1];
    table.write(`anisotropy_${tag}.csv`, ["axial_strain", "deviator_Pa", "volumetric_strain", "porosity", "coordination", "sigma_xx_Pa", "sigma_yy_Pa"], rows);
    xs.push(ex); qs.push(eq); vs.push(ev); labels.push(`θ = ${theta}°`);
    let axis = clump.axis_mean();
    let line = `θ = ${theta}°: ${clump.num()} grains; strain rate ${rate} 1/s (I = ${inertial}); peak q ${q_peak} Pa at ε_a ${amplitude}; axial strain left ${plastic}; loop area ${area} J/m²; porosity ${rows[0][3]} → ${rows[rows.len() - 1][3]}; coordination ${rows[0][4]} → ${rows[rows.len() - 1][4]}; grain axis ${axis.mean}° (R ${axis.strength})`;
    print(`anisotropy: ${line}`);
    summary += line + "\n";
    report(`peak_q_${theta}`, q_peak);
    report(`loop_area_${theta}`, area);
    report(`plastic_strain_${theta}`, plastic);
    report(`strain_rate_${theta}`, rate);
    report(`porosity_end_${theta}`, rows[rows.len() - 1][3]);
}
let dir = out.dir();
plot.xy(xs, qs, #{ file: `${dir}/anisotropy_q.png`, title: "Deviator stress against axial strain (Fig. 5.7)", xlabel: "axial strain", ylabel: "q [Pa]", label: labels });
plot.xy(xs, vs, #{ file: `${dir}/anisotropy_volumetric.png`, title: "Volumetric strain against axial strain (Fig. 5.8)", xlabel: "axial strain", ylabel: "volumetric strain", label: labels });
out.write("summary.txt", summary);
