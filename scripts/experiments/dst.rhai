// dst.rhai: the thesis's direct shear test (§4.3.1, Figs. 4.15–4.16,
// §5.2, Figs. 5.21–5.25) on the oil-sand sample of
// scripts/samples/oilsand.rhai: a box split at mid-height, the upper half
// moved horizontally at a constant speed, the top platen held at the
// normal stress by the built-in servo. Outputs τ/σ and v/H against h/l,
// the shear band's thickness from the displacement profile (eqs. 75–76),
// pictures of displacement and rotation, and the boundary-work balance.
//
//   rpfc scripts/experiments/dst.rhai [--set size=smoke] [--set normal_stress=2e5]
//        [--set temperature=30] [--set bitumen=0] [--set fric=0.5] [--out out/dst]
//
// Run it from the repository's folder: the sample script is found relative
// to it (`--set sample=path/to/oilsand.rhai` from elsewhere).
//
// Where the thesis is silent this script chose:
// - the sample is oilsand.rhai's (8.5 % bitumen by weight; `--set
//   bitumen=0` gives the bitumen-free sample of §4.5.3.3 at porosity 0.22),
//   consolidated isotropically at the normal stress, then the vessel is
//   replaced by the shear box at the same place: lower box (bottom wall and
//   lower side walls), upper box (upper side walls), top platen; each half
//   has a flange at mid-height, longer than the largest shear
//   displacement, so no grain escapes through the opening gap;
// - Table 4.2's quartz parameters as in oilsand.rhai, interparticle friction
//   `fric` (tan 30° = 0.577 by default, Table 4.2: 30–60°), frictionless
//   walls; Table 4.3's Burgers parameters at `temperature` (−30 by default,
//   Table 4.7: −30 and 30 °C);
// - the normal stress σ = force on the top platen / box length, the shear
//   stress τ = horizontal force on the upper box's walls / box length (the
//   thesis's measurement circle, eq. 74, is reported beside it);
// - quasi-static shearing in density-scaled time (the sample's `timestep
//   scale`, Δt = 1e-4 s, so the Burgers contacts see real time): the
//   shear speed gives an inertial number I = γ̇ d √(ρ_inertial/σ) of
//   `inertial` (5e-4, smoke 1e-3: below 1e-3 is quasi-static; reported),
//   γ̇ = v/H, d the mean grain diameter;
// - local damping 0 while shearing: it takes work the walls do before the
//   contacts see it (with 0.7 it took half of it and the upper box needed
//   a third more stress than the lower received); the contacts' dashpots
//   and the Burgers dashpots damp instead;
// - the shear band: bodies binned in layers one mean grain diameter thick
//   by height, each layer's mean horizontal displacement since shearing
//   began, then `rheo.shear_band(y, u)` fits a tanh profile; its
//   thickness L is the width of the uniform shear with the fitted profile's
//   10–90 % width (that width / 0.8), so γ = h/L (eq. 75) and ε_y = v/L
//   (eq. 76).
//
// Outputs in out.dir(): dst.csv (h/l, v/H, τ/σ by walls and by the
// measurement circle, energies), dst_profile.csv (the displacement profile),
// dst_stress_ratio.png, dst_dilation.png, dst_displacement.png,
// dst_rotation.png, summary.txt, run.json, and the sample's own outputs.

let size = param("size", "default");
let smoke = size == "smoke";
let sigma = param("normal_stress", 1.0e5);
let temperature = param("temperature", -30);
let fric = param("fric", 0.577);
let shear = param("shear", if smoke { 0.05 } else { 0.15 });   // final h/l
let inertial = param("inertial", if smoke { 1.0e-3 } else { 5.0e-4 });
let records = param("records", if smoke { 80 } else { 200 });
let sample = param("sample", "scripts/samples/oilsand.rhai");
if sigma <= 0.0 { throw `normal_stress must be positive, got ${sigma}`; }
if fric < 0.0 { throw `fric must not be negative, got ${fric}`; }
if shear <= 0.0 || shear > 0.5 { throw `shear (the final h/l) must be in (0, 0.5], got ${shear}`; }

// The sample, consolidated at the normal stress and at the test's temperature.
param_default("stress", sigma);
param_default("temperature", temperature);
print(`dst: building the sample (${sample})`);
command(`program call '${sample}'`);
command("fish callback remove @servo_walls");
command("wall servo activate off");

// The box: where the vessel's walls are now.
let xl = wall.find("vesselLeft").pos_x;
let xr = wall.find("vesselRight").pos_x;
let yb = wall.find("vesselBottom").pos_y;
let yt = wall.find("vesselTop").pos_y;
let l = xr - xl;
let h0 = yt - yb;
let ym = 0.5 * (yb + yt);
let flange = 1.5 * shear * l + 0.1 * l;
command("wall delete");
command(`wall create vertices (${xl - 0.05 * l},${yb}) (${xr + 0.05 * l},${yb}) name 'bottom'`);
command(`wall create vertices (${xl},${ym}) (${xl},${yb - 0.05 * l}) name 'lowerLeft'`);
command(`wall create vertices (${xr + flange},${ym}) (${xr},${ym}) (${xr},${yb - 0.05 * l}) name 'lowerRight'`);
command(`wall create vertices (${xl - flange},${ym}) (${xl},${ym}) (${xl},${yt + 0.5 * h0}) name 'upperLeft'`);
command(`wall create vertices (${xr},${ym}) (${xr},${yt + 0.5 * h0}) name 'upperRight'`);
command(`wall create vertices (${xl - 0.05 * l},${yt}) (${xr + flange},${yt}) name 'top'`);
command(`contact property fric ${fric} range contact model linear contact type 'pebble-pebble'`);
command(`contact cmat default model linear method deformability emod 5e9 kratio 1.5 property fric ${fric} dp_nratio 0.3 dp_sratio 0.3`);

// Consolidation at σ under the top platen (sides fixed).
let v_lim = 1e-3 * param("rb", 1.5e-4) / 1e-4;
command(`wall servo activate on force-y ${-sigma * l} velocity-max ${v_lim} range set name 'top'`);
fn top_force() { wall.find("top").force_contact_y }
let settle = 0;
loop {
    command("model cycle 1000");
    settle += 1;
    let e = top_force() / (sigma * l) - 1.0;
    if (e.abs() < 0.02 && mech.ratio_average < 1e-3) || settle >= 40 { break; }
}
print(`dst: consolidated at ${sigma / 1e3} kPa in ${settle * 1000} cycles, σ_top/σ = ${top_force() / (sigma * l)}`);

// The shear speed from the inertial number.
let m_in = 0.0; let area = 0.0; let d_sum = 0.0;
for c in clump.list() { m_in += c.mass_inertial; area += c.area; d_sum += 2.0 * (c.area / 3.141592653589793).sqrt(); }
let n_free = 0;
for b in ball.list() { m_in += b.mass_inertial; area += 3.141592653589793 * b.radius * b.radius; n_free += 1; }
let d = d_sum / clump.num();
let rho_in = m_in / area;
let v = inertial * h0 / (d * (rho_in / sigma).sqrt());
let dt = mech.timestep;
let total = (shear * l / (v * dt)).ceiling().to_int();
let per = (total / records).max(1);
print(`dst: box ${l * 1e3} × ${h0 * 1e3} mm, shear speed ${v} m/s (I = ${inertial}), ${total} cycles`);
report("shear_speed", v);
report("inertial_number", inertial);

// Shearing: damping off, energies on, the upper box moving.
command("ball attribute damp 0");
command("clump attribute damp 0");
command("model energy mechanical on");
let r_meas = 0.2 * if l < h0 { l } else { h0 };
command(`measure create id 1 position (${0.5 * (xl + xr)},${ym}) radius ${r_meas}`);
let start = #{};
for c in clump.list() { start[`c${c.id}`] = [c.pos_x, c.pos_y]; }
for b in ball.list() { start[`b${b.id}`] = [b.pos_x, b.pos_y]; }
command("ball attribute displacement 0 0");
for w in ["upperLeft", "upperRight", "top"] {
    command(`wall attribute velocity-x ${v} range set name '${w}'`);
}
let y_top0 = wall.find("top").pos_y;
let rows = [];
let hs = []; let ratio = []; let ratio_m = []; let dil = [];
let e0 = mech.energy("estrain");
let k0 = mech.energy("kinetic");
let peak = 0.0; let h_peak = 0.0;
let v_min = 0.0; let v_min_h = 0.0;
let done = 0;
while done < total {
    let n = per.min(total - done);
    command(`model cycle ${n}`);
    done += n;
    let h = wall.find("upperLeft").disp_x;
    let dv = wall.find("top").pos_y - y_top0;
    let s_n = top_force() / l;
    let t_s = -(wall.find("upperLeft").force_contact_x + wall.find("upperRight").force_contact_x) / l;
    let m = measure.find(1);
    let rm = if m.stress_yy != 0.0 { (m.stress_xy / m.stress_yy).abs() } else { 0.0 };
    let r = if s_n > 0.0 { t_s / s_n } else { 0.0 };
    if r > peak { peak = r; h_peak = h / l; }
    if dv < v_min { v_min = dv; v_min_h = h / l; }
    let wb = mech.energy("boundary");
    let es = mech.energy("estrain") - e0;
    let esl = mech.energy("eslip");
    let ed = mech.energy("edashpot");
    let eld = mech.energy("local-damping");
    let ek = mech.energy("kinetic") - k0;
    rows.push([h / l, dv / h0, r, rm, s_n, t_s, wb, es, esl, ed, eld, ek]);
    hs.push(h / l); ratio.push(r); ratio_m.push(rm); dil.push(dv / h0);
    print(`  dst ${(100 * done) / total} %: h/l ${h / l}, τ/σ ${r}, v/H ${dv / h0}`);
}
table.write("dst.csv", ["h_over_l", "v_over_H", "tau_over_sigma_walls", "tau_over_sigma_circle", "sigma_Pa", "tau_Pa",
    "boundary_work_J", "strain_energy_change_J", "slip_J", "dashpot_J", "local_damping_J", "kinetic_change_J"], rows);

// The boundary-work balance: what the walls put in against what the
// contacts stored and dissipated.
let last = rows[rows.len() - 1];
let wb = last[6];
let accounted = last[7] + last[8] + last[9] + last[10] + last[11];
let balance = if wb != 0.0 { (accounted - wb) / wb } else { 0.0 };

// The displacement profile across the box and the shear band.
let layers = (h0 / d).floor().to_int().max(5);
let sum_u = []; let cnt = [];
for k in 0..layers { sum_u.push(0.0); cnt.push(0); }
// (balls here are the free ones: ball.list() leaves out pebbles)
let at = [];
for c in clump.list() { let p = start[`c${c.id}`]; at.push([p[1], c.pos_x - p[0]]); }
for b in ball.list() { let p = start[`b${b.id}`]; at.push([p[1], b.pos_x - p[0]]); }
for yu in at {
    let k = ((yu[0] - yb) / h0 * layers).floor().to_int();
    if k >= 0 && k < layers { sum_u[k] += yu[1]; cnt[k] += 1; }
}
let ys = []; let us = []; let prow = [];
for k in 0..layers {
    if cnt[k] > 0 {
        let y = yb + (k + 0.5) * h0 / layers;
        ys.push(y - yb); us.push(sum_u[k] / cnt[k]);
        prow.push([y - yb, sum_u[k] / cnt[k], cnt[k]]);
    }
}
table.write("dst_profile.csv", ["y_m", "mean_ux_m", "bodies"], prow);
let band = rheo.shear_band(ys, us);
let h_end = last[0] * l;
let gamma = h_end / band.thickness;
let eps_y = last[1] * h0 / band.thickness;

let dir = out.dir();
plot.xy([hs, hs], [ratio, ratio_m], #{ file: `${dir}/dst_stress_ratio.png`, title: `DST: τ/σ against h/l (σ = ${sigma / 1e3} kPa, ${temperature} °C)`,
    xlabel: "h/l", ylabel: "τ/σ", label: ["walls", "measurement circle"] });
plot.xy(hs, dil, #{ file: `${dir}/dst_dilation.png`, title: "DST: v/H against h/l", xlabel: "h/l", ylabel: "v/H" });
command(`plot model file '${dir}/dst_displacement.png' size 700 700 color displacement`);
command(`plot model file '${dir}/dst_rotation.png' size 700 700 color rotation`);

let summary = `Direct shear test (thesis §4.3.1, §5.2)
sample: ${sample}, ${clump.num()} grains, ${n_free} bitumen balls; box ${l * 1e3} × ${h0 * 1e3} mm
normal stress ${sigma / 1e3} kPa, temperature ${temperature} °C, interparticle friction ${fric}
shear speed ${v} m/s (inertial number ${inertial}), final h/l ${last[0]}
peak τ/σ ${peak} at h/l ${h_peak}; final τ/σ ${last[2]} (walls), ${last[3]} (measurement circle)
contraction: v/H down to ${v_min / h0} at h/l ${v_min_h}; final v/H ${last[1]}
shear band thickness L ${band.thickness} m (the uniform shear of the fitted profile's 10-90 % width ${band.thickness_10_90} m) = ${band.thickness / d} mean grain diameters; γ = h/L ${gamma}, ε_y = v/L ${eps_y}
boundary work ${wb} J; strain energy change ${last[7]}, slip ${last[8]}, dashpots ${last[9]}, local damping ${last[10]}, kinetic change ${last[11]} J; balance (accounted − work)/work = ${balance}
`;
print(summary);
out.write("summary.txt", summary);
report("peak_stress_ratio", peak);
report("peak_h_over_l", h_peak);
report("final_stress_ratio", last[2]);
report("final_stress_ratio_circle", last[3]);
report("min_v_over_H", v_min / h0);
report("final_v_over_H", last[1]);
report("band_thickness", band.thickness);
report("box_height", h0);
report("band_thickness_diameters", band.thickness / d);
report("boundary_work", wb);
report("work_balance", balance);
report("local_damping_share", if wb != 0.0 { last[10] / wb } else { 0.0 });
