// rock_ucs.rhai: a parallel-bonded rock specimen and its unconfined
// compression test, with crack tracking from bond_break events in rhai.
//
//   rpfc scripts/samples/rock_ucs.rhai [--set ten=1e7 --set coh=5e7 --set width=0.02] [--set size=smoke]
//
// 1. An unbonded sample: discs distributed to porosity 0.1 between four
//    walls, brought to equilibrium, the side walls removed.
// 2. Parallel bonds (linearpbond) on every touching pair: bond modulus and
//    stiffness ratio, tensile strength `ten`, cohesion `coh`, friction
//    angle 0 (PFC's bonded-particle model, reference §6.3).
// 3. The platens close at a strain rate `rate` (1/s); the test stops when
//    the axial stress falls below 70 % of its peak. Each break is recorded
//    (position, mode) by an rhai callback.
// Reports: peak strength, Young's modulus (secant between 20 % and 50 % of
// the peak, rising branch), cracks by mode. Pictures: the stress-strain
// curve and the specimen with the cracked discs, in out.dir().

let ten = param("ten", 1.0e7);
let coh = param("coh", 5.0e7);
let size = param("size", "default");   // smoke: a specimen half as wide
let width = param("width", if size == "smoke" { 0.01 } else { 0.02 });
let rate = param("rate", 2.0);
let height = 2.0 * width;
let hw = width / 2.0;
let hh = height / 2.0;

model new
model domain extent [-width] [width] [-height] [height] condition destroy
model random 10001
contact cmat default model linear method deform emod 1.0e9 kratio 0.0 property dp_nratio 0.5
wall create vertices [-hw - 0.005] @hh [hw + 0.005] @hh id 1
wall create vertices [-hw - 0.005] [-hh] [hw + 0.005] [-hh] id 2
wall create vertices [-hw] [-hh - 0.01] [-hw] [hh + 0.01] id 3
wall create vertices @hw [-hh - 0.01] @hw [hh + 0.01] id 4
ball distribute porosity 0.1 radius 0.4e-3 0.6e-3 box [-hw] @hw [-hh] @hh
ball attribute density 2500 damp 0.7
model cycle 1000 calm 10
model mechanical timestep scale
model solve ratio-average 1e-4
model mechanical timestep auto
model calm
wall delete range id 3
wall delete range id 4

// Bonds on every touching ball-ball pair.
contact model linearpbond range contact type 'ball-ball'
contact method bond gap 0.5e-4
contact method deform emod 1.0e9 krat 1.0
contact method pb_deform emod 1.0e9 krat 1.0
contact property pb_ten @ten pb_coh @coh pb_fa 0.0 dp_nratio 0.5
contact property fric 0.577 range contact type 'ball-ball'
contact property lin_force 0.0 0.0 lin_mode 1
ball attribute displacement multiply 0.0 force-contact multiply 0.0 moment-contact multiply 0.0
model cycle 1
model solve ratio-average 1e-5
let bonds = contact.list().filter(|c| c.model == "linearpbond" && c.prop("pb_state") == 3).len();

// Crack tracking: one record per broken bond.
let cracks = [];
let cracked = #{};
fn on_break(c, mode, strength, energy, fn_, fs) {
    cracks.push(#{ x: c.pos_x, y: c.pos_y, mode: mode, t: mech.age });
    cracked[`${c.id1}`] = 1;
    cracked[`${c.id2}`] = 1;
}
fish callback add @on_break event bond_break
// 1 for a disc with a broken bond (the picture's colour).
fn crack_marker(b) { if cracked.contains(`${b.id}`) { 1.0 } else { 0.0 } }

// Loading: both platens move; stress from their forces over the width.
let v = rate * height / 2.0;
wall attribute velocity-y [-v] range id 1
wall attribute velocity-y @v range id 2
ball attribute damp 0.1
let top = wall.find(1);
let bottom = wall.find(2);
// Compression positive: the balls push the top platen up, the bottom down.
fn axial_stress() {
    0.5 * (top.force_contact.y - bottom.force_contact.y) / width
}
let strains = [];
let stresses = [];
let peak = 0.0;
let chunk = 100;
let limit = 400000;
let done = 0;
while done < limit {
    command(`model cycle ${chunk}`);
    done += chunk;
    let s = axial_stress();
    let e = (bottom.disp_y - top.disp_y) / height;
    strains.push(e);
    stresses.push(s);
    if s > peak { peak = s; }
    if peak > 0.0 && s < 0.7 * peak && done > 2000 { break; }
}

// Young's modulus: secant of the rising branch between 20 % and 50 % of
// the peak.
let i20 = -1;
let i50 = -1;
for i in 0..stresses.len() {
    if i20 < 0 && stresses[i] >= 0.2 * peak { i20 = i; }
    if i50 < 0 && stresses[i] >= 0.5 * peak { i50 = i; }
}
let young = (stresses[i50] - stresses[i20]) / (strains[i50] - strains[i20]);
let tension = cracks.filter(|c| c.mode == 1).len();
let shear = cracks.filter(|c| c.mode == 2).len();

print(`specimen: ${ball.num()} discs, ${bonds} parallel bonds, ${width} m x ${height} m`);
print(`pb_ten ${ten} Pa, pb_coh ${coh} Pa`);
print(`peak strength: ${peak} Pa at strain ${strains[stresses.index_of(peak)]}`);
print(`Young's modulus: ${young} Pa`);
print(`cracks: ${cracks.len()} (${tension} tension, ${shear} shear) of ${bonds} bonds`);
report("peak_strength", peak);
report("young_modulus", young);
report("bonds", bonds);
report("cracks", cracks.len());
report("cracks_tension", tension);
report("cracks_shear", shear);

let pct = stresses.map(|s| s / 1.0e6);
let pst = strains.map(|e| e * 100.0);
plot.xy(pst, pct, #{ file: out.dir() + "/rock_ucs_stress_strain.png", title: "UCS of a parallel-bonded specimen",
                     xlabel: "axial strain [%]", ylabel: "axial stress [MPa]", label: "rpfc" });
plot model file [out.dir() + "/rock_ucs_cracks.png"] size 400 700 color @crack_marker
table.write("rock_ucs_cracks.csv", ["x", "y", "mode", "time"], cracks.map(|c| [c.x, c.y, c.mode, c.t]));
