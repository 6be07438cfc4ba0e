// Cost of plugin contact models against the built-ins (issue 5 item 6), on
// the peer benchmark bed (../shared/bench: 10 000 settled discs, periodic in
// x, walls at the bottom and top, gravity, fixed timestep 5e-6 s):
//   linear (no dashpots)      against the C example  `clinear` and the Rust example `rlinear`
//   burger                    against the plugin     `burgerfcap` with cap_phi 0 (no bridges)
// Each case runs `cycles` cycles after 10 warm-up cycles, best of `repeat`
// runs, and prints the whole-cycle cost per contact-step (time / (cycles ×
// contacts)) and its ratio to the built-in. Build the libraries first:
//   cargo build --release -p rpfc-example-linear -p burgerfcap
//   cc -O2 -shared -fPIC -I plugins/api/include -o target/release/libclinear.so plugins/examples/c-linear/clinear.c
//   cargo run --release -- benches/plugins.rhai --threads 1
let file = param("file", "../shared/bench/settled-base-n10000.xyr");
let cycles = param("cycles", 1000);
let repeat = param("repeat", 3);
let dir = param("dir", "target/release");

for lib in ["libclinear.so", "librlinear.so", "libburgerfcap.so"] {
    command(`program load contactmodelmechanical '${dir}/${lib}'`);
}

let bur = "bur_knm 1e6 bur_cnm 1e4 bur_knk 5e5 bur_cnk 1e3 bur_ksm 4e5 bur_csm 1e4 bur_ksk 2e5 bur_csk 1e3 fric 0.5";
let cases = [
    ["linear", "linear", "kn 1e6 ks 2.857e5 fric 0.5"],
    ["clinear (C plugin)", "clinear", "kn 1e6 ks 2.857e5 fric 0.5"],
    ["rlinear (Rust plugin)", "rlinear", "kn 1e6 ks 2.857e5 fric 0.5"],
    ["burger", "burger", bur],
    ["burgerfcap cap_phi 0", "burgerfcap", bur + " cap_phi 0 cap_sten 0.072"],
];

let rows = [];
let base = #{};
for c in cases {
    let best = 1e30;
    let nc = 0;
    for r in 0..repeat {
        model new
        model domain extent 0 0.21 -0.01 0.26 condition periodic stop
        command(`contact cmat default model ${c[1]} property ${c[2]}`);
        wall create vertices -0.01 0 0.22 0
        wall create vertices 0.22 0.25 -0.01 0.25
        ball import file @file
        ball attribute density 2650
        model gravity 0 -9.81
        model mechanical timestep fix 5e-6
        model cycle 10
        nc = contact.num();
        let t0 = timestamp();
        model cycle @cycles
        let el = t0.elapsed;
        if el < best { best = el; }
    }
    let ns = best / (cycles * nc) * 1e9;
    let family = if c[1].contains("linear") { "linear" } else { "burger" };
    if !base.contains(family) { base[family] = ns; }
    let ratio = ns / base[family];
    print(`${c[0]}: ${nc} contacts, ${best} s for ${cycles} cycles, ${ns} ns per contact-step, ${ratio} x ${family}`);
    rows.push([c[0], nc, cycles, best, ns, ratio]);
    report(c[1] + "_ns_per_contact_step", ns);
}
table.write("plugin_cost.csv", ["case", "contacts", "cycles", "seconds", "ns_per_contact_step", "ratio_to_builtin"], rows);
