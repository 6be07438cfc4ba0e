// anisotropic.rhai: bitumen-free samples of clumps with a preferred grain
// orientation, by the thesis's two steps (§5.1.1, Figs. 5.3-5.13): the
// grains are generated at the preferred orientation θ, then the sample is
// compressed isotropically by four servo-controlled walls. Reports the mean
// orientation of the grains' long axes after compression (doubled-angle
// circular mean, so 0° and 180° are the same) and draws a rose of them.
//
//   rpfc scripts/samples/anisotropic.rhai [--set theta=30] [--set n=300] [--set size=smoke] [--out out/aniso]
//
// theta < 0 (the default) runs θ = 0°, 30°, 60°, 90° one after another.

let theta_set = param("theta", -1.0);
let size = param("size", "default");   // smoke: 80 clumps, a quick look
let smoke = size == "smoke";
let n = param("n", if smoke { 80 } else { 300 });
let stress = param("stress", 1.0e5);      // isotropic target, Pa
let max_rounds = param("rounds", if smoke { 15 } else { 40 });   // of 5000 cycles each
let thetas = if theta_set < 0.0 { [0.0, 30.0, 60.0, 90.0] } else { [theta_set] };
let results = [];

// The servo targets follow the box size: σ times the length of the side.
fn servo_walls() {
    let w = wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x;
    let h = wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y;
    let r = wall.find("vesselRight");
    r.servo_force = vec(-stress * h, 0.0);
    let l = wall.find("vesselLeft");
    l.servo_force = vec(stress * h, 0.0);
    let t = wall.find("vesselTop");
    t.servo_force = vec(0.0, -stress * w);
    let b = wall.find("vesselBottom");
    b.servo_force = vec(0.0, stress * w);
}

for theta in thetas {
    command("model new");
    // A box the grains fill to about 45 % by area as generated.
    let half = (n * 0.7854 * 0.0425 * 0.0425 / 0.45).sqrt() / 2.0;
    command(`model domain extent ${-1.2 * half} ${1.2 * half}`);
    command("model random 10001");
    command("contact cmat default model linear method deformability emod 1e8 kratio 1.5 property fric 0.5 dp_nratio 0.3");
    command(`wall generate name 'vessel' box ${-half} ${half} ${-half} ${half}`);
    // Quartz-like grains: elongated, rough outlines, bubble-packed.
    command("clump template create name 'q1' random seed 11 elongation 2.0 roughness 0.12 size 1");
    command("clump template create name 'q2' random seed 12 elongation 1.7 roughness 0.15 size 1");
    command("clump template create name 'q3' random seed 13 elongation 2.3 roughness 0.1 size 1");
    command(`clump generate number ${n} diameter 0.035 0.05 templates 3 'q1' 1 'q2' 1 'q3' 1 box ${-half} ${half} ${-half} ${half} angle ${theta} density 2650 tries 400000`);
    command("clump attribute damp 0.7");
    let before = clump.axis_mean();

    // Isotropic compression by four servo walls (PFC's convention: each
    // target pushes inwards).
    command("wall servo activate on force-x -1 velocity-max 0.1 range set name 'vesselRight'");
    command("wall servo activate on force-x 1 velocity-max 0.1 range set name 'vesselLeft'");
    command("wall servo activate on force-y -1 velocity-max 0.1 range set name 'vesselTop'");
    command("wall servo activate on force-y 1 velocity-max 0.1 range set name 'vesselBottom'");
    command("fish callback add @servo_walls 9.0");
    // Until both stresses are within 1 % of the target and the sample is
    // at rest (mean force ratio below 1e-3), in rounds of 5000 cycles.
    let rounds = 0;
    loop {
        command("model cycle 5000");
        rounds += 1;
        let w = wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x;
        let h = wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y;
        let ex = wall.find("vesselRight").force_contact_x / h / stress - 1.0;
        let ey = wall.find("vesselTop").force_contact_y / w / stress - 1.0;
        if (ex.abs() < 0.01 && ey.abs() < 0.01 && mech.ratio_average < 1e-3) || rounds >= max_rounds {
            break;
        }
    }
    command("fish callback remove @servo_walls 9.0");

    let after = clump.axis_mean();
    let w = wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x;
    let h = wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y;
    // Compression positive: the grains push the right and top walls out.
    let sxx = wall.find("vesselRight").force_contact_x / h;
    let syy = wall.find("vesselTop").force_contact_y / w;
    // The mean of a direction: the difference to θ taken on the circle of
    // directions ((a − θ) wrapped to [−90°, 90°)).
    let d = after.mean - theta;
    while d >= 90.0 { d -= 180.0; }
    while d < -90.0 { d += 180.0; }
    print(`θ = ${theta}°: ${clump.num()} clumps; mean axis ${before.mean}° (R ${before.strength}) generated, ${after.mean}° (R ${after.strength}) compressed, off by ${d}°; σxx ${sxx} Pa, σyy ${syy} Pa after ${mech.step} cycles`);
    report(`mean_axis_${theta}`, after.mean);
    report(`axis_error_${theta}`, d);
    report(`axis_strength_${theta}`, after.strength);
    report(`sxx_${theta}`, sxx);
    report(`syy_${theta}`, syy);
    command(`plot rose file '${out.dir()}/anisotropic_rose_${theta}.png' quantity orientation bins 36 size 400 400`);
    command(`plot model file '${out.dir()}/anisotropic_sample_${theta}.png' size 500 500 color group`);
    results.push([theta, after.mean, d, after.strength]);
}
table.write("anisotropic.csv", ["theta", "mean_axis", "error", "strength"], results);
