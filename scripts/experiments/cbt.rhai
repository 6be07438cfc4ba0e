// cbt.rhai: the thesis's cyclic biaxial test (§4.3.2, §5.1.2, Figs.
// 5.16–5.20, Table 5.1) on the three-phase sample of
// scripts/samples/oilsand.rhai: isotropic consolidation, then a haversine
// stress on the top platen by the built-in servo at `freq` Hz; the dynamic
// modulus E* and phase angle δ from the platen stress and the axial
// strain, the resilient and permanent strain after three cycles, the
// hysteresis loop and the boundary work.
//
//   rpfc scripts/experiments/cbt.rhai [--set size=smoke] [--set bitumen=0.135]
//        [--set temperature=30] [--set freq=10] [--set sides=servo]
//        [--set params=contacts.json] [--out out/cbt]
//
// Run it from the repository's folder: the sample script is found relative
// to it (`--set sample=path/to/oilsand.rhai` from elsewhere).
//
// Where the thesis is silent this script chose:
// - the sample is oilsand.rhai's at `bitumen` (0.085; Table 5.1 also has
//   0.135) and `temperature` (−30, 0, 10, 30 °C, Table 4.3), consolidated
//   at the confining stress `confine` (100 kPa); `--set params=FILE` gives
//   the bitumen contacts' models and properties from a parameter file
//   instead (JSON, the format in oilsand.rhai, as the rheology toolkit
//   writes it; the temperature is then only a label);
// - the side walls are fixed during the cyclic load, as the thesis states
//   (§4.3.2: "the boundary walls were adjusted ... to achieve a target
//   confining stress" before loading); `--set sides=servo` keeps them at
//   the confining stress instead;
// - the platen stress σ(t) = confine + amp·(1 − cos 2πft)/2 (a haversine,
//   amp 100 kPa; the thesis gives no amplitude), bottom platen fixed,
//   `cycles` load cycles (5; smoke 3), local damping 0 (it would take work
//   the platen does; the Burgers and linear dashpots damp instead);
// - in density-scaled time (the sample's `timestep scale`, Δt = 1e-4 s), so
//   the Burgers contacts see the load's real frequency (compressing time
//   would change ωC/K and so E* and δ); the inertial mass is larger than
//   the real one, which the inertial number I = ε̇ d √(ρ_inertial/σ)
//   reports;
// - σ is the mean of the reactions on the top and bottom platens over the
//   width (as §5.1.2 computes it), ε = (H₀ − H)/H₀ from the platens;
// - E* and δ by `rheo.dynamic_modulus` (least-squares sinusoids, the
//   strain's drift fitted since it ratchets) over the whole cycles after
//   the first (the first carries the seating strain); eqs. 77–78 (peaks
//   and their lag) and δ from the loop's dissipated energy beside it;
// - resilient strain: the strain's range over the third cycle; permanent
//   strain: the strain at the end of the third cycle (σ back to confine)
//   minus at the start (Table 5.1's layout).
//
// Outputs in out.dir(): cbt.csv (t, σ, ε, boundary work, dissipation),
// cbt_loop.png (σ against ε), cbt_signals.png (σ and ε against t,
// normalised), summary.txt, run.json and the sample's own outputs.

let size = param("size", "default");
let smoke = size == "smoke";
let freq = param("freq", 5.0);
let temperature = param("temperature", 10);
let confine = param("confine", 1.0e5);
let amp = param("amp", 1.0e5);
let n_cycles = param("cycles", if smoke { 3 } else { 5 });
let sides = param("sides", "fixed");
let per_cycle = param("samples", 100);
let sample = param("sample", "scripts/samples/oilsand.rhai");
if freq <= 0.0 { throw `freq must be positive, got ${freq}`; }
if amp <= 0.0 || confine <= 0.0 { throw `amp and confine must be positive (got ${amp}, ${confine})`; }
if n_cycles < 3 { throw `cycles must be at least 3 (Table 5.1 is at the third), got ${n_cycles}`; }
if sides != "fixed" && sides != "servo" { throw `sides must be fixed or servo, got '${sides}'`; }

param_default("stress", confine);
param_default("temperature", temperature);
print(`cbt: building the sample (${sample})`);
command(`program call '${sample}'`);
command("fish callback remove @servo_walls");
command("wall servo activate off");
command("wall attribute velocity 0 0");

let top = wall.find("vesselTop");
let bottom = wall.find("vesselBottom");
fn width() { wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x }
fn height() { wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y }
let w0 = width();
let h0 = height();
let dt = mech.timestep;
let period = 1.0 / freq;
let steps_cycle = (period / dt).round().to_int();
let every = (steps_cycle / per_cycle).max(1);
let v_lim = 1e-3 * param("rb", 1.5e-4) / 1e-4;

// The platen's target each cycle: σ(t) over the current width.
let t0 = mech.time;
let PI = 3.141592653589793;
fn platen() {
    let t = mech.time - t0;
    let s = confine + amp * 0.5 * (1.0 - (2.0 * PI * freq * t).cos());
    let w = width();
    let tp = wall.find("vesselTop"); tp.servo_force = vec(0.0, -s * w);
    if sides == "servo" {
        let h = height();
        let r = wall.find("vesselRight"); r.servo_force = vec(-confine * h, 0.0);
        let l = wall.find("vesselLeft"); l.servo_force = vec(confine * h, 0.0);
    }
}
command(`wall servo activate on force-y ${-confine * w0} velocity-max ${v_lim} range set name 'vesselTop'`);
if sides == "servo" {
    command(`wall servo activate on force-x ${-confine * h0} velocity-max ${v_lim} range set name 'vesselRight'`);
    command(`wall servo activate on force-x ${confine * h0} velocity-max ${v_lim} range set name 'vesselLeft'`);
}
command("ball attribute damp 0");
command("clump attribute damp 0");
command("model energy mechanical on");
command("fish callback add @platen 9.0");

let ts = []; let ss = []; let es = []; let rows = [];
let total = n_cycles * steps_cycle;
let done = 0;
print(`cbt: ${n_cycles} cycles at ${freq} Hz, ${steps_cycle} steps each, sides ${sides}`);
while done < total {
    command(`model cycle ${every}`);
    done += every;
    let t = mech.time - t0;
    let s = (wall.find("vesselTop").force_contact_y - wall.find("vesselBottom").force_contact_y) / (2.0 * width());
    let e = (h0 - height()) / h0;
    ts.push(t); ss.push(s); es.push(e);
    rows.push([t, s, e, mech.energy("boundary"), mech.energy("edashpot"), mech.energy("eslip")]);
    if done % steps_cycle < every { print(`  cbt cycle ${done / steps_cycle} of ${n_cycles}: σ ${s}, ε ${e}`); }
}
command("fish callback remove @platen");
table.write("cbt.csv", ["t_s", "stress_Pa", "strain", "boundary_work_J", "dashpot_J", "slip_J"], rows);

// E* and δ over the whole cycles after the first.
let k0 = 0;
while k0 < ts.len() && ts[k0] < period { k0 += 1; }
let tt = ts.extract(k0); let st = ss.extract(k0); let et = es.extract(k0);
let dm = rheo.dynamic_modulus(tt, st, et, freq);
// Table 5.1: over the third cycle.
let c3 = []; let i3_end = 0;
for i in 0..ts.len() {
    if ts[i] >= 2.0 * period && ts[i] <= 3.0 * period { c3.push(es[i]); i3_end = i; }
}
let e_hi = c3.reduce(|a, b| if a > b { a } else { b }, -1e30);
let e_lo = c3.reduce(|a, b| if a < b { a } else { b }, 1e30);
let resilient = e_hi - e_lo;
let permanent = es[i3_end];
let rate = 2.0 * PI * freq * dm.strain.amplitude;
let m_in = 0.0; let area = 0.0; let d_sum = 0.0;
for c in clump.list() { m_in += c.mass_inertial; area += c.area; d_sum += 2.0 * (c.area / PI).sqrt(); }
for b in ball.list() { m_in += b.mass_inertial; area += PI * b.radius * b.radius; }
let d = d_sum / clump.num();
let inertial = rate * d * (m_in / area / confine).sqrt();

let dir = out.dir();
plot.xy(es, ss, #{ file: `${dir}/cbt_loop.png`, title: `CBT: σ against ε (${freq} Hz, ${temperature} °C)`, xlabel: "axial strain", ylabel: "platen stress [Pa]", label: "measured on the platens" });
let sn = []; let en = [];
let s_mid = dm.stress.offset;
for i in 0..ts.len() {
    sn.push((ss[i] - s_mid) / dm.stress.amplitude);
    en.push((es[i] - dm.strain.offset - dm.strain.drift * ts[i]) / dm.strain.amplitude);
}
plot.xy([ts, ts], [sn, en], #{ file: `${dir}/cbt_signals.png`, title: "CBT: stress and strain, normalised", xlabel: "t [s]", ylabel: "(x - mean) / amplitude", label: ["stress", "strain (drift removed)"] });

let contacts_from = if param("params", "") == "" { "Table 4.3" } else { param("params", "") };
let summary = `Cyclic biaxial test (thesis §4.3.2, §5.1.2)
contact parameters: ${contacts_from}
sample: ${sample}, ${clump.num()} grains, ${ball.num()} bitumen balls; ${w0 * 1e3} × ${h0 * 1e3} mm; sides ${sides}
${temperature} °C, ${freq} Hz, haversine ${confine / 1e3} + ${amp / 1e3} kPa, ${n_cycles} cycles; inertial number ${inertial}
E* = ${dm.e_star} ± ${dm.e_star_err} Pa, δ = ${dm.delta} ± ${dm.delta_err}° (sinusoid fit over cycles 2–${n_cycles})
  eqs. 77–78: E* ${dm.e_star_peak} Pa, δ ${dm.delta_peak_lag}°; from the dissipated energy: δ ${dm.delta_energy}°
Table 5.1 (third cycle): resilient strain ${100.0 * resilient} %, permanent strain ${100.0 * permanent} %
boundary work ${rows[rows.len() - 1][3]} J, dashpots ${rows[rows.len() - 1][4]} J, slip ${rows[rows.len() - 1][5]} J
`;
print(summary);
out.write("summary.txt", summary);
report("e_star", dm.e_star);
report("e_star_err", dm.e_star_err);
report("delta", dm.delta);
report("delta_err", dm.delta_err);
report("delta_energy", dm.delta_energy);
report("delta_peak_lag", dm.delta_peak_lag);
report("e_star_peak", dm.e_star_peak);
report("resilient_strain", resilient);
report("permanent_strain", permanent);
report("inertial_number", inertial);
report("boundary_work", rows[rows.len() - 1][3]);
