// What clumps and bonds cost (issue 14): three beds of the same discs —
// free discs, the discs as clumps of four, and the discs bonded by
// `linearpbond` in the same groups of four (and wherever else they touch)
// — cycled at one fixed timestep; prints the cost per disc-step of each,
// and its ratio to the free discs.
//
//   cargo run --release -- benches/clumps_bonds.rhai [--threads 1] [--set clumps=1500] [--set cycles=2000]
//
// The clump template is four pebbles of radius r at (±r, ±r): they touch
// their two neighbours and not the diagonal one, so the same circles as
// free or bonded discs start without overlaps. The clump bed is settled
// first; the other beds start from its pebbles' positions. Gravity is
// 2000 m/s², so that a bed settles in a few thousand cycles (at 9.81 the
// tall bed takes a hundred thousand).

let n_c = param("clumps", 1500);
let cycles = param("cycles", 2000);
let r = 0.001;
let width = (n_c * 16.0 * r * r / 0.5).sqrt();   // a bed about twice as tall as wide
let height = 2.0 * width;
let dt = 0.2 * (2650.0 * 3.14159 * r * r / 1e7).sqrt();

fn vessel(width, height, dt) {
    command("model new");
    command(`model domain extent ${-0.1 * width} ${1.1 * width} ${-0.1 * width} ${1.1 * height}`);
    command(`wall generate box 0 ${width} 0 ${height}`);
    command("model gravity 0 -2000");
    command(`model mechanical timestep fix ${dt}`);
}

// The cost of `cycles` cycles per disc-step, after 200 untimed ones.
fn cost(discs, cycles) {
    command("model cycle 200");
    let t0 = timestamp();
    command(`model cycle ${cycles}`);
    let el = t0.elapsed;
    el / (discs * cycles) * 1e9
}

// 1. Clumps of four, settled.
vessel(width, height, dt);
command("contact cmat default model linear property kn 1e7 ks 5e6 fric 0.5 dp_nratio 0.3");
command(`clump template create name 'quad' pebbles 4 ${r} (${-r},${-r}) ${r} (${r},${-r}) ${r} (${r},${r}) ${r} (${-r},${r})`);
command(`clump generate number ${n_c} template 'quad' diameter ${4.0 * r} ${4.0 * r} box 0 ${width} 0 ${height} azimuth 0 90 density 2650 tries 10000000`);
command("clump attribute damp 0.7");
command("model cycle 8000");
let pebbles = [];
for c in clump.list() {
    for p in c.pebbles { pebbles.push([p.pos_x, p.pos_y]); }
}
let n = pebbles.len();
let clump_ns = cost(n, cycles);
let clump_contacts = contact.num_active();

// 2. The same circles as free discs.
vessel(width, height, dt);
command("contact cmat default model linear property kn 1e7 ks 5e6 fric 0.5 dp_nratio 0.3");
for p in pebbles { command(`ball create radius ${r} position (${p[0]},${p[1]})`); }
command("ball attribute density 2650 damp 0.7");
let disc_ns = cost(n, cycles);
let disc_contacts = contact.num_active();

// 3. The same discs, bonded where they touch.
vessel(width, height, dt);
command("contact cmat default model linearpbond property kn 1e7 ks 5e6 fric 0.5 dp_nratio 0.3 pb_kn 1e10 pb_ks 5e9 pb_ten 1e12 pb_coh 1e12");
for p in pebbles { command(`ball create radius ${r} position (${p[0]},${p[1]})`); }
command("ball attribute density 2650 damp 0.7");
command("model cycle 1");
command(`contact method bond gap ${1e-3 * r}`);
let bond_ns = cost(n, cycles);
let bond_contacts = contact.num_active();

print(`${n} discs (${n_c} clumps of 4), ${cycles} cycles, Δt ${dt} s`);
fn per_contact(ns, n, contacts) { ns * n / contacts }
print(`  free discs  ${disc_ns} ns per disc-step (${disc_contacts} active contacts, ${per_contact(disc_ns, n, disc_contacts)} ns per contact-step)`);
print(`  clumps      ${clump_ns} ns per disc-step (${clump_contacts} active contacts, ${per_contact(clump_ns, n, clump_contacts)} ns per contact-step), ${clump_ns / disc_ns}× the discs`);
print(`  bonded      ${bond_ns} ns per disc-step (${bond_contacts} active contacts, ${per_contact(bond_ns, n, bond_contacts)} ns per contact-step), ${bond_ns / disc_ns}× the discs`);
report("disc_ns", disc_ns);
report("clump_ns", clump_ns);
report("bond_ns", bond_ns);
report("clump_ratio", clump_ns / disc_ns);
report("bond_ratio", bond_ns / disc_ns);
