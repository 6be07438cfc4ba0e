// Cost of a servo callback run every cycle, written in FISH (translated to
// rhai; benches/fish_servo.p2dat) and in rhai (below), on the peer bed
// (10 000 settled discs between two walls, benches/data): the same law
// line for line, so the models must stay bit-identical. Each case runs
// `cycles` cycles after 10 warm-up cycles, best of `repeat` rounds (each
// round runs every case once), and prints the cost per cycle of the whole
// cycle and of the callback (against the case without one):
//   cargo run --release -- benches/fish_servo.rhai --threads 1
let file = param("file", "benches/data/settled-base-n10000.xyr");
let cycles = param("cycles", 500);
let repeat = param("repeat", 3);
let target = -50.0;

program call 'benches/fish_servo.p2dat'

fn servo_rhai() {
    let wp = wall.find(2);
    let k = 0.0;
    for cp in wp.contacts() { k += cp.prop("kn"); }
    if k == 0 { k = 1e6; }
    let f = wp.force_contact_y;
    wp.vel = vec(wp.vel_x, 0.1 * (f - target) / (k * mech.timestep));
}

let cases = ["none", "fish", "rhai"];
let best = [1e30, 1e30, 1e30];
let hashes = ["", "", ""];
for r in 0..repeat {
    for k in 0..cases.len() {
        model new
        model domain extent 0 0.21 -0.01 0.26 condition periodic stop
        contact cmat default model linear property kn 1e6 ks 2.857e5 fric 0.5
        wall create vertices -0.01 0 0.22 0
        wall create vertices 0.22 0.25 -0.01 0.25
        ball import file @file
        ball attribute density 2650
        model gravity 0 -9.81
        model mechanical timestep fix 5e-6
        if cases[k] == "fish" { command("fish callback add @servo_fish 9.0"); }
        if cases[k] == "rhai" { command("fish callback add @servo_rhai 9.0"); }
        model cycle 10
        let t0 = timestamp();
        model cycle @cycles
        let el = t0.elapsed;
        if el < best[k] { best[k] = el; }
        hashes[k] = mech.state_hash;
    }
}
let us = |t| t / cycles * 1e6;
print(`whole cycle: ${us.call(best[0])} us without a callback, ${us.call(best[1])} us with the FISH servo, ${us.call(best[2])} us with the rhai servo`);
print(`callback: FISH ${us.call(best[1] - best[0])} us per cycle, rhai ${us.call(best[2] - best[0])} us per cycle`);
print(`FISH and rhai servos give the same model: ${hashes[1] == hashes[2]}`);
report("fish_callback_us_per_cycle", us.call(best[1] - best[0]));
report("rhai_callback_us_per_cycle", us.call(best[2] - best[0]));
report("bit_identical", hashes[1] == hashes[2]);
