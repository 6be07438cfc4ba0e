// Peer benchmark scene (docs/peer-benchmark.md; discs from benches/data): a
// settled bed of discs, periodic in x, walls at y = 0 and y = 0.25, linear contacts, fixed timestep 5e-6 s.
// Prints particle-steps/s for `cycles` cycles (default 2000), as the LAMMPS
// driver does (N × cycles / loop time).
//   cargo run --release -- benches/bed2d.rhai [--threads 1] [--set cycles=2000]
let file = param("file", "benches/data/settled-base-n10000.xyr");
let cycles = param("cycles", 2000);

model new
model domain extent 0 0.21 -0.01 0.26 condition periodic stop
contact cmat default model linear property kn 1e6 ks [2.0 / 7.0 * 1e6] fric 0.5 dp_nratio 0.3
wall create vertices -0.01 0 0.22 0
wall create vertices 0.22 0.25 -0.01 0.25
ball import file @file
ball attribute density 2650
model gravity 0 -9.81
model mechanical timestep fix 5e-6
model cycle 10

let t0 = timestamp();
model cycle @cycles
let el = t0.elapsed;
let n = ball.num();
print(`${n} discs, ${contact.num_active()} active contacts, ${cycles} cycles in ${el} s`);
print(`particle-steps/s: ${n * cycles / el}`);
report("particle_steps_per_s", n * cycles / el);
