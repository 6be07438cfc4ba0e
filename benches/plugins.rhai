// Cost of plugin contact models against the built-ins (issue 5 item 6), on
// the peer benchmark bed (docs/peer-benchmark.md: 10 000 settled discs, periodic in
// x, walls at the bottom and top, gravity, fixed timestep 5e-6 s):
//   linear (no dashpots)      against the C example  `clinear` and the Rust example `rlinear`
//   burger                    against the plugin     `burgerfcap` with cap_phi 0 (no bridges)
//   burger and burgerfcap with a rhai callback run at every cycle (a cycle
//   that ran rhai code cannot be replayed after a failure, so rpfc then
//   takes its rollback checkpoint before every cycle instead of every 64)
// Each case runs `cycles` cycles after 10 warm-up cycles, best of `repeat`
// rounds (each round runs every case once, so slow spells of the machine
// hit all cases alike), and prints the whole-cycle cost per contact-step
// (time / (cycles × contacts)) and its ratio to the built-in. Build the
// libraries first:
//   cargo build --release -p rpfc-example-linear -p burgerfcap
//   cc -O2 -shared -fPIC -I plugins/api/include -o target/release/libclinear.so plugins/examples/c-linear/clinear.c
//   cargo run --release -- benches/plugins.rhai --threads 1
let file = param("file", "benches/data/settled-base-n10000.xyr");
let cycles = param("cycles", 1000);
let repeat = param("repeat", 3);
let dir = param("dir", "target/release");

for lib in ["libclinear.so", "librlinear.so", "libburgerfcap.so"] {
    command(`program load contactmodelmechanical '${dir}/${lib}'`);
}

let bur = "bur_knm 1e6 bur_cnm 1e4 bur_knk 5e5 bur_cnk 1e3 bur_ksm 4e5 bur_csm 1e4 bur_ksk 2e5 bur_csk 1e3 fric 0.5";
// [label, model, properties, extra command, baseline]
let lin = "kn 1e6 ks 2.857e5 fric 0.5";
let fcap = bur + " cap_phi 0 cap_sten 0.072";
let every = "fish callback add @tick 45.0";
let cases = [
    ["linear", "linear", lin, "", "linear"],
    ["clinear (C plugin)", "clinear", lin, "", "linear"],
    ["rlinear (Rust plugin)", "rlinear", lin, "", "linear"],
    ["burger", "burger", bur, "", "burger"],
    ["burgerfcap cap_phi 0", "burgerfcap", fcap, "", "burger"],
    ["burger, a callback every cycle", "burger", bur, every, "burger_callback"],
    ["burgerfcap cap_phi 0, a callback every cycle", "burgerfcap", fcap, every, "burger_callback"],
];
let ticks = 0;
fn tick() { ticks += 1; }

let best = [];
let counts = [];
for c in cases { best.push(1e30); counts.push(0); }
for r in 0..repeat {
    for k in 0..cases.len() {
        let c = cases[k];
        model new
        model domain extent 0 0.21 -0.01 0.26 condition periodic stop
        command(`contact cmat default model ${c[1]} property ${c[2]}`);
        wall create vertices -0.01 0 0.22 0
        wall create vertices 0.22 0.25 -0.01 0.25
        ball import file @file
        ball attribute density 2650
        model gravity 0 -9.81
        model mechanical timestep fix 5e-6
        if c[3] != "" { command(c[3]); }
        model cycle 10
        counts[k] = contact.num();
        let t0 = timestamp();
        model cycle @cycles
        let el = t0.elapsed;
        if el < best[k] { best[k] = el; }
    }
}

let rows = [];
let base = #{};
for k in 0..cases.len() {
    let c = cases[k];
    let nc = counts[k];
    let ns = best[k] / (cycles * nc) * 1e9;
    let family = c[4];
    if !base.contains(family) { base[family] = ns; }
    let ratio = ns / base[family];
    print(`${c[0]}: ${nc} contacts, ${best[k]} s for ${cycles} cycles, ${ns} ns per contact-step, ${ratio} x ${family}`);
    rows.push([c[0], nc, cycles, best[k], ns, ratio]);
    let key = if c[3] == "" { c[1] } else { c[1] + "_callback" };
    report(key + "_ns_per_contact_step", ns);
}
table.write("plugin_cost.csv", ["case", "contacts", "cycles", "seconds", "ns_per_contact_step", "ratio_to_builtin"], rows);
