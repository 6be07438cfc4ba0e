// Quickstart: a box of discs settled under gravity, then measured.
// Run with:  cargo run --release -- scripts/quickstart.rhai
// Command lines (first word model/ball/wall/contact/measure/history/...) are
// PFC commands; every other line is rhai.

let n = param("n", 400);

model new
model title 'quickstart: settled box of discs'
model domain extent -0.6 0.6 -0.6 0.6
model random 10001
contact cmat default model linear method deformability emod 1.0e8 kratio 1.5 property dp_nratio 0.2
wall generate box -0.5 0.5 -0.5 0.5
ball generate number @n radius 0.01 0.015 box -0.5 0.5 -0.5 0.5
ball attribute density 2600 damp 0.7
ball property 'fric' 0.5
wall property 'fric' 0.5
model gravity 0 -9.81

history interval 50
model history name 'ratio' mechanical ratio-average
wall history name 'bottom_fy' force-contact-y id 1

model solve ratio-average 1e-4

// Where the discs sit: the top of the pile.
let top = -1.0e9;
for b in ball.list() { if b.pos_y + b.radius > top { top = b.pos_y + b.radius; } }
let height = top + 0.5;

measure create id 1 position (0, [-0.5 + height / 2]) radius [height / 2 * 0.8]
let m = measure.find(1);

let weight = 0.0;
for b in ball.list() { weight += b.mass * 9.81; }
let bottom = wall.find(1);
let sigma_wall = -bottom.force_contact.y / 1.0;   // force on the 1 m wide bottom wall, per unit thickness: Pa

print(`balls: ${ball.num()}, contacts: ${contact.num_active()} active, cycles: ${mech.step}`);
print(`porosity:           ${m.porosity}`);
print(`coordination:       ${m.coordination}`);
print(`bottom wall stress: ${sigma_wall} Pa (weight / width = ${weight / 1.0} Pa; 2D, per unit thickness)`);
print(`measured stress_yy: ${m.stress_yy} Pa at mid-height (compression negative)`);

report("porosity", m.porosity);
report("coordination", m.coordination);
report("wall_stress", sigma_wall);
history export 'ratio' 'bottom_fy' file [out.dir() + "/quickstart_history.csv"]
plot model file [out.dir() + "/quickstart_forces.png"] size 640 240 contacts force
plot rose file [out.dir() + "/quickstart_rose.png"] size 400 400 bins 24
plot contour file [out.dir() + "/quickstart_contour.png"] quantity displacement-y grid 20 8 size 500 300
plot history 'bottom_fy' file [out.dir() + "/quickstart_history.png"] size 500 350 title 'settling' ylabel 'bottom wall force-y [N]'
model export vtk [out.dir() + "/vtk"]
