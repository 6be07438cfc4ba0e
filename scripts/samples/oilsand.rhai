// oilsand.rhai: a three-phase oil-sand sample as the thesis builds it
// (§4.1.1, §4.3.2, §4.5.1, Fig. 4.19): quartz grains as clumps with grain
// outlines, bitumen as balls filling part of the voids, a contact model per
// pair of phases through CMAT slots (quartz–quartz linear, bitumen–bitumen
// and bitumen–quartz Burgers with Table 4.3's parameters at the chosen
// temperature), distributed in a vessel at a porosity, then brought to
// isotropic equilibrium by four servo-controlled walls.
//
//   rpfc scripts/samples/oilsand.rhai [--set bitumen=0.135] [--set temperature=-30]
//        [--set porosity=0.18] [--set grains=outlines.dxf] [--set size=smoke]
//        [--set scale=50] [--set aspect=3] [--set params=contacts.json] [--out out/oilsand]
//
// Where the thesis is silent this script chose:
// - bitumen content w is by weight of the solids, m_b / (m_q + m_b), and
//   porosity is the void fraction of the vessel, 1 − (A_q + A_b)/A (the
//   bitumen is not void); both phases are distributed overlapping, as PFC's
//   `distribute` does, at the areas these give, then relaxed with the
//   vessel fixed (the thesis: "distributed ... with a specified porosity,
//   the assembly is allowed to rearrange");
// - bitumen density 1010 kg/m³, quartz 2567 kg/m³ (Table 4.2), bitumen
//   balls of one radius (rb, 0.15 mm), quartz equivalent diameters
//   0.6–2.36 mm (Table 4.2);
// - quartz: linear contacts, E = 5 GPa (Table 4.2: 3–6e9), kratio 1.5,
//   friction tan 30° and dashpots βn = βs = 0.3; walls frictionless
//   (Table 4.2); bitumen: `burger` with Table 4.3's Kelvin and Maxwell
//   parameters (GPa and GPa·s taken as N/m and N·s/m per unit thickness),
//   friction 0.5; or, with `--set params=FILE`, the models and properties
//   of a parameter file (the format is at `slot_from_file` below);
// - grains: closed polylines of a DXF file when `grains` names one (one
//   template per outline), else three seeded random outlines (elongation
//   1.5–2, roughness 0.1–0.15), bubble-packed with ≥ 10 pebbles;
// - `bitumen_model=layer` models the bitumen as a thin layer at each grain
//   contact, as the thesis's DST and crawler samples did (§5): no balls,
//   Burgers quartz–quartz contacts with the bitumen–quartz parameters (or
//   the file's), porosity 0.22 as for grains alone; `fric_quartz` sets the
//   quartz–quartz friction (tan 30°);
// - `scale` multiplies every size (grains and bitumen balls; 1 by default,
//   50 for the thesis's upscaled crawler bed, §4.3.3), `aspect` is the
//   vessel's width over its height (1: square);
// - preparation in density-scaled time (`timestep scale`, Δt = 1e-4 s):
//   the servo stage then spans tens of seconds, well beyond the Kelvin
//   retardation times C_k/K_k of Table 4.3 (0.5–0.8 s), so the bitumen's
//   delayed elasticity has settled, while its Maxwell creep F·t/C_m stays
//   below a tenth of a micrometre.
//
// Reports the porosity, the bitumen content by weight, the stresses, the
// coordination number and the contacts of each model, and writes a picture
// of the phases and run.json.

let size = param("size", "default");
let smoke = size == "smoke";
// The bitumen: balls between the grains (`balls`), or a thin layer at each
// grain contact (`layer`, the thesis's idealised sample of the DST and the
// crawler test, §5): no balls, the grains' contacts Burgers with the
// bitumen–quartz parameters.
let bitumen_model = param("bitumen_model", "balls");
if bitumen_model != "balls" && bitumen_model != "layer" { throw `bitumen_model must be balls or layer, got '${bitumen_model}'`; }
let layer = bitumen_model == "layer";
let w_b = if layer { 0.0 } else { param("bitumen", 0.085) };   // bitumen content by weight
// Void fraction of the vessel: Table 4.2's 0.18 with bitumen; grains alone
// jam looser (0.23 for the random grains), so 0.22 without.
let phi = param("porosity", if w_b > 0.0 { 0.18 } else { 0.22 });
let temp = param("temperature", 10);        // °C: -30, 0, 10 or 30 (Table 4.3)
let n_q = param("n", if smoke { 40 } else { 150 });   // quartz grains
let stress = param("stress", 1.0e5);        // isotropic target, Pa
let scale = param("scale", 1.0);            // particle upscaling (§4.3.3: 50)
let aspect = param("aspect", 1.0);          // vessel width / height
let rb = param("rb", 1.5e-4) * scale;       // bitumen ball radius, m
let dmin = param("dmin", 6.0e-4) * scale;
let dmax = param("dmax", 2.36e-3) * scale;
let grains = param("grains", "");
let seed = param("seed", 10001);
let max_rounds = param("rounds", if smoke { 60 } else { 100 });
let PI = 3.141592653589793;
let rho_q = 2567.0;
let rho_b = 1010.0;
if w_b < 0.0 || w_b >= 1.0 { throw `bitumen must be in [0, 1), got ${w_b}`; }
if phi <= 0.0 || phi >= 1.0 { throw `porosity must be in (0, 1), got ${phi}`; }
if scale <= 0.0 || aspect <= 0.0 { throw `scale and aspect must be positive, got ${scale} and ${aspect}`; }

// Table 4.3, columns -30, 0, 10, 30 °C (GPa, GPa·s); any temperature
// with a parameter file.
let params_file = param("params", "");
let col = if params_file != "" { 0 } else { switch temp { -30 => 0, 0 => 1, 10 => 2, 30 => 3,
    _ => throw `temperature must be -30, 0, 10 or 30 (Table 4.3), got ${temp}` } };
let bb = #{ knk: [25.06, 21.06, 20.01, 18.01], cnk: [15.8, 13.8, 12.2, 10.2],
            ksk: [11.02, 10.02, 9.32, 7.32], csk: [7.9, 5.9, 5.2, 4.4],
            knm: [13.79, 11.79, 10.29, 9.32], cnm: [22.6, 18.6, 16.2, 14.32],
            ksm: [10.8, 9.8, 8.6, 7.3], csm: [16.1, 14.1, 13.05, 11.01] };
let bq = #{ knk: [14.53, 12.59, 11.13, 10.10], cnk: [8.9, 7.5, 6.7, 4.4],
            ksk: [6.51, 6.02, 5.61, 5.01], csk: [4.95, 3.25, 3.05, 3.05],
            knm: [7.3, 6.1, 6.1, 5.1], cnm: [12.8, 10.4, 9.6, 8.6],
            ksm: [5.65, 4.13, 3.45, 3.02], csm: [8.5, 7.3, 6.5, 5.5] };
fn burger_props(t, col) {
    let s = "";
    for k in ["knk", "cnk", "ksk", "csk", "knm", "cnm", "ksm", "csm"] {
        s += ` bur_${k} ${t[k][col] * 1e9}`;
    }
    s
}
// The two bitumen slots (bitumen–bitumen, bitumen–quartz): model, its
// properties as command words, and the stiffness the check at the end
// compares. A parameter file (`--set params=FILE`, JSON, as the rheology
// toolkit writes it) gives, for "bitumen-bitumen" and "bitumen-quartz",
// #{ "model": "burger" | "gburgers", "properties": #{ name: number or
// [numbers] } } (SI units per unit thickness; friction is this script's).
fn slot_from_file(p, pair, file) {
    if !(pair in p) { throw `params: ${file} has no "${pair}" entry (it needs "bitumen-bitumen" and "bitumen-quartz")`; }
    let e = p[pair];
    if type_of(e) != "map" || !("model" in e) || !("properties" in e) { throw `params: ${file}: "${pair}" needs "model" and "properties"`; }
    let model = e.model;
    if model != "burger" && model != "gburgers" { throw `params: ${file}: "${pair}" model must be burger or gburgers, got '${model}'`; }
    let key = if model == "burger" { "bur_knm" } else { "gb_knm" };
    if !(key in e.properties) { throw `params: ${file}: "${pair}" properties need ${key}`; }
    let words = "";
    for k in e.properties.keys() {
        let v = e.properties[k];
        words += ` ${k}`;
        if type_of(v) == "array" { for x in v { words += ` ${x}`; } } else { words += ` ${v}`; }
    }
    #{ model: model, words: words, key: key, knm: e.properties[key] }
}
let slots = if params_file == "" {
    #{ bb: #{ model: "burger", words: burger_props(bb, col), key: "bur_knm", knm: bb.knm[col] * 1e9 },
       bq: #{ model: "burger", words: burger_props(bq, col), key: "bur_knm", knm: bq.knm[col] * 1e9 } }
} else {
    let p = parse_json(read_file(params_file));
    #{ bb: slot_from_file(p, "bitumen-bitumen", params_file), bq: slot_from_file(p, "bitumen-quartz", params_file) }
};

// Areas: the grains' mean equivalent area sets the quartz area, the
// weight fraction the bitumen's; the vessel starts loose (45 % solids) and
// the servo walls close it.
let d2 = (dmin * dmin + dmin * dmax + dmax * dmax) / 3.0;   // <d²>, d uniform
let a_q = n_q * PI / 4.0 * d2;
let a_b = a_q * (w_b / (1.0 - w_b)) * rho_q / rho_b;
let half_y = ((a_q + a_b) / 0.45 / aspect).sqrt() / 2.0;
let half_x = aspect * half_y;
let fric_q = param("fric_quartz", (PI / 6.0).tan());   // quartz–quartz, tan 30°
let fric_prep = param("fric_prep", 0.2);   // friction while the vessel closes

command("model new");
command(`model domain extent ${-2.0 * half_x} ${2.0 * half_x} ${-2.0 * half_x} ${2.0 * half_x}`);
command(`model random ${seed}`);
let dt_prep = param("dt", 1e-4);
command(`model mechanical timestep scale ${dt_prep}`);

// CMAT (Fig. 4.19): slot 1 bitumen–bitumen, slot 2 bitumen with anything
// else, slot 3 quartz–wall (frictionless walls, Table 4.2), the default
// quartz–quartz. At the friction fric_prep while the sample is closed to
// its porosity, 0.18: in equilibrium the default sample settles to 0.161
// with none, 0.170 with 0.2, 0.173 with the full tan 30°, but with full
// friction the smoke sample jams while closing and springs back to 0.19;
// 0.2 keeps both within 0.01.
// The quartz–quartz slot at friction f.
fn quartz_slot(f) {
    if layer { `model ${slots.bq.model} property${slots.bq.words} fric ${f}` }
    else { `model linear method deformability emod 5e9 kratio 1.5 property fric ${f} dp_nratio 0.3 dp_sratio 0.3` }
}
let q_model = if layer { slots.bq.model } else { "linear" };
command(`contact cmat default ${quartz_slot(fric_prep)}`);
command(`contact cmat add 1 model ${slots.bb.model} property${slots.bb.words} fric ${fric_prep} range group 'bitumen' matches 2`);
command(`contact cmat add 2 model ${slots.bq.model} property${slots.bq.words} fric ${fric_prep} range group 'bitumen'`);
command("contact cmat add 3 model linear method deformability emod 5e9 kratio 1.5 property fric 0 dp_nratio 0.3 dp_sratio 0.3 range contact type 'pebble-facet'");
command(`wall generate name 'vessel' box ${-half_x} ${half_x} ${-half_y} ${half_y}`);

// Quartz grain templates.
let templates = [];
if grains != "" {
    command(`geometry import '${grains}' set 'grains'`);
    command("clump template create name 'q' geometry 'grains' distance 150 ratio 0.25");
    templates = clump.templates();
} else {
    command("clump template create name 'q1' random seed 11 elongation 2.0 roughness 0.12 size 1");
    command("clump template create name 'q2' random seed 12 elongation 1.6 roughness 0.15 size 1");
    command("clump template create name 'q3' random seed 13 elongation 1.8 roughness 0.1 size 1");
    templates = ["q1", "q2", "q3"];
}
let tw = `templates ${templates.len()}`;
for t in templates { tw += ` '${t}' 1`; }

// The grains, then the bitumen balls in the space left, none overlapping.
command(`clump generate number ${n_q} diameter ${dmin} ${dmax} ${tw} box ${-half_x} ${half_x} ${-half_y} ${half_y} azimuth 0 180 density ${rho_q} group 'quartz' tries 2000000`);
// As many bitumen balls as the weight fraction asks of the grains placed.
let m_grains = 0.0;
for c in clump.list() { m_grains += c.mass; }
let n_b = (m_grains * w_b / (1.0 - w_b) / (rho_b * PI * rb * rb)).round().to_int();
command(`ball generate number ${n_b} radius ${rb} ${rb} box ${-half_x} ${half_x} ${-half_y} ${half_y} group 'bitumen' tries 2000000`);
// Little damping while the vessel closes, so bodies pushed by the walls
// travel on into the voids instead of piling up against them.
command(`ball attribute density ${rho_b} damp 0.1 range group 'bitumen'`);
command("clump attribute damp 0.1");
print(`oilsand: ${clump.num()} quartz grains, ${ball.num()} bitumen balls, vessel ${2.0 * half_x * 1e3} × ${2.0 * half_y * 1e3} mm, w = ${w_b}, target porosity ${phi}, ${temp} °C`);

// Isotropic equilibrium under servo walls: each target is σ times the
// current length of its side (PFC's convention: a target pushes inwards).
// A servo is proportional, so while the sample creeps (the bitumen's
// dashpots let grains rearrange slowly) its stress lags by the creep speed
// over the gain, 1–2 %; the servo's integral term (2e-4 of the error per
// cycle, about 5 000 cycles) removes that lag once the stresses are
// within 5 %.
let sum_ex = 0.0;    // the errors summed over the cycles of a round
let sum_ey = 0.0;
let n_sum = 0;
fn side_x() { wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x }
fn side_y() { wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y }
fn servo_walls() {
    let r = wall.find("vesselRight");
    let l = wall.find("vesselLeft");
    let t = wall.find("vesselTop");
    let b = wall.find("vesselBottom");
    let w = r.pos_x - l.pos_x;
    let h = t.pos_y - b.pos_y;
    let ex = (r.force_contact_x - l.force_contact_x) / (2.0 * h * stress) - 1.0;
    let ey = (t.force_contact_y - b.force_contact_y) / (2.0 * w * stress) - 1.0;
    sum_ex += ex;
    sum_ey += ey;
    n_sum += 1;
    let fx = stress * h;
    let fy = stress * w;
    r.servo_force = vec(-fx, 0.0);
    l.servo_force = vec(fx, 0.0);
    t.servo_force = vec(0.0, -fy);
    b.servo_force = vec(0.0, fy);
}
// The void fraction of the vessel: 1 − (A_q + A_b)/A.
let solid = 0.0;
for c in clump.list() { solid += c.area; }
for b in ball.list() { solid += PI * b.radius * b.radius; }
fn porosity_now(solid) { 1.0 - solid / (side_x() * side_y()) }
fn stress_errors() {
    let sxx = (wall.find("vesselRight").force_contact_x - wall.find("vesselLeft").force_contact_x) / (2.0 * side_y());
    let syy = (wall.find("vesselTop").force_contact_y - wall.find("vesselBottom").force_contact_y) / (2.0 * side_x());
    [sxx / stress - 1.0, syy / stress - 1.0]
}
// Compaction at a low friction (fric_prep, 0.2): the walls close at a speed of
// `close_speed` (1e-3) of the bitumen radius per cycle until the porosity is reached, pausing while
// the stress is above five times the target (a loose sample under a force
// servo would creep shut at the servo's err/k per cycle). In a vessel
// wider than high each pair of walls moves at a speed in proportion to its
// distance, v·2w/(w + h) and v·2h/(w + h), so the strain is the same both
// ways (at equal speeds the sides of a wide vessel packed their ends and
// left its middle loose).
let v = param("close_speed", 1e-3) * rb / dt_prep;
fn close_walls(v) {
    let w = side_x();
    let h = side_y();
    let vx = v * (2.0 * w / (w + h));
    let vy = v * (2.0 * h / (w + h));
    command(`wall attribute velocity-x ${-vx} range set name 'vesselRight'`);
    command(`wall attribute velocity-x ${vx} range set name 'vesselLeft'`);
    command(`wall attribute velocity-y ${-vy} range set name 'vesselTop'`);
    command(`wall attribute velocity-y ${vy} range set name 'vesselBottom'`);
}
// The cycles left to the target area solid/(1 − φ) at these speeds, so the
// last block stops on the porosity rather than up to 500 cycles past it.
fn cycles_to_target(solid, phi, v, dt) {
    let w = side_x();
    let h = side_y();
    let a = solid / (1.0 - phi);
    // w(1 − e)·h(1 − e) = a; each side closes by e at 2·v·2/(w + h) per cycle.
    let e = 1.0 - (a / (w * h)).sqrt();
    (e * (w + h) / (4.0 * v * dt)).ceiling().to_int()
}
let prep = 0;
let closing = 0;
// At most twice the blocks the closing needs at full speed, plus pauses.
let max_blocks = 2 * cycles_to_target(solid, phi, v, dt_prep) / 500 + 10 * max_rounds;
loop {
    let e = stress_errors();
    let paused = e[0] > 4.0 || e[1] > 4.0;
    close_walls(if paused { 0.0 } else { v });
    let n = if paused { 500 } else { cycles_to_target(solid, phi, v, dt_prep).max(1).min(500) };
    command(`model cycle ${n}`);
    closing += n;
    prep += 1;
    if porosity_now(solid) <= phi || prep >= max_blocks { break; }
}
command("wall attribute velocity 0 0");
command("ball attribute damp 0.7");
command("clump attribute damp 0.7");
print(`oilsand: closed at friction ${fric_prep} to porosity ${porosity_now(solid)} in ${closing} cycles`);
let reached = porosity_now(solid);
if reached > phi + 0.01 {
    print(`oilsand: warning: the vessel stopped closing at porosity ${reached} after ${closing} cycles; the target ${phi} needs more cycles (rounds), less friction while closing (fric_prep) or other grains`);
}
// The friction of the phases from now on; existing contacts too.
command(`contact cmat default ${quartz_slot(fric_q)}`);
command("contact cmat modify 1 property fric 0.5");
command("contact cmat modify 2 property fric 0.5");
command(`contact property fric ${fric_q} range contact model ${q_model} contact type 'pebble-pebble'`);
for m in [slots.bb.model, slots.bq.model] {
    command(`contact property fric 0.5 range contact model ${m} contact type 'ball-ball' 'ball-pebble'`);
}
// Isotropic equilibrium at the target stress by the servos, with friction:
// the grains keep the packing they were closed to, give or take the
// elastic strain of σ.
command(`wall servo activate on force-x -1 velocity-max ${v} range set name 'vesselRight'`);
command(`wall servo activate on force-x 1 velocity-max ${v} range set name 'vesselLeft'`);
command(`wall servo activate on force-y -1 velocity-max ${v} range set name 'vesselTop'`);
command(`wall servo activate on force-y 1 velocity-max ${v} range set name 'vesselBottom'`);
command("fish callback add @servo_walls 9.0");
// Rounds of 2 000 cycles until the stresses averaged over the round are
// within 1 % of the target and the mean force ratio is below 1e-3; the
// integral term is on once both are within 5 %.
let rounds = 0;
let integrating = false;
let ex = 1.0; let ey = 1.0;
loop {
    sum_ex = 0.0; sum_ey = 0.0; n_sum = 0;
    command("model cycle 2000");
    rounds += 1;
    ex = sum_ex / n_sum;
    ey = sum_ey / n_sum;
    print(`  round ${rounds}: mean σxx/σ − 1 = ${ex}, σyy/σ − 1 = ${ey}, ratio ${mech.ratio_average}, porosity ${porosity_now(solid)}`);
    if ex.abs() < 0.05 && ey.abs() < 0.05 && !integrating {
        command("wall servo integral 2e-4");
        integrating = true;
    }
    if (ex.abs() < 0.01 && ey.abs() < 0.01 && mech.ratio_average < 1e-3) || rounds >= max_rounds { break; }
}

// What the sample is.
let w = side_x();
let h = side_y();
let m_q = 0.0;
let a_qs = 0.0;
for c in clump.list() { m_q += c.mass; a_qs += c.area; }
let m_b = 0.0;
let a_bs = 0.0;
for b in ball.list() { m_b += b.mass; a_bs += PI * b.radius * b.radius; }
let porosity = 1.0 - (a_qs + a_bs) / (w * h);
let by_model = #{};
for c in contact.list() {
    if c.active {
        let m = c.model;
        by_model[m] = if m in by_model { by_model[m] + 1 } else { 1 };
    }
}
// Every contact with the model and properties of its pair of phases
// (bitumen balls are the only balls; quartz are pebbles).
let b1 = slots.bb; let b2 = slots.bq;
let wrong = contact.list("pebble-pebble").filter(|c| c.model != q_model || (layer && c.prop(b2.key) != b2.knm)).len()
    + contact.list("pebble-facet").filter(|c| c.model != "linear").len()
    + contact.list("ball-ball").filter(|c| c.model != b1.model || c.prop(b1.key) != b1.knm).len()
    + contact.list("ball-pebble").filter(|c| c.model != b2.model || c.prop(b2.key) != b2.knm).len()
    + contact.list("ball-facet").filter(|c| c.model != b2.model || c.prop(b2.key) != b2.knm).len();
let bodies = clump.num() + ball.num();
let n_active = 0;
for v in by_model.values() { n_active += v; }
let coordination = 2.0 * n_active / bodies;
print(`oilsand: porosity ${porosity} (target ${phi}), bitumen ${m_b / (m_b + m_q)} by weight (target ${w_b}), σxx/σ−1 = ${ex}, σyy/σ−1 = ${ey} after ${rounds} rounds; coordination ${coordination}; contacts by model ${by_model}`);
report("porosity", porosity);
report("bitumen_content", m_b / (m_b + m_q));
report("stress_error_x", ex);
report("stress_error_y", ey);
report("coordination", coordination);
report("misassigned_contacts", wrong);
report("contacts_bitumen_quartz", contact.list("ball-pebble").len());
report("contacts_bitumen_bitumen", contact.list("ball-ball").len());
report("contacts_quartz_quartz", contact.list("pebble-pebble").len());
report("grains", clump.num());
report("bitumen_balls", ball.num());
for m in by_model.keys() { report(`contacts_${m}`, by_model[m]); }
command(`plot model file '${out.dir()}/oilsand.png' size 600 600 color group`);
command(`model save '${out.dir()}/oilsand.p2sav'`);
