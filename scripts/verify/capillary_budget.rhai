// capillary_budget.rhai: the thesis's decision to leave the liquid bridge
// out (§4.4.1, Fig. 4.28: the capillary force is negligible next to the
// contact forces), made on a packed oil-sand sample with the force budget
// instead of a two-ball check. The same sample is sheared six times, its
// bitumen–quartz contacts with the built-in `burger` and with the
// `burgerfcap` plugin (Burgers plus a liquid bridge) at four surface
// tensions; for each run it reports the budget's capillary share, what the
// contact laws cost (the cost profile) and the peak stress ratio of the
// short shear, then the differences, and what `model advise` makes of the
// last run.
//
//   cargo build --release -p burgerfcap
//   rpfc scripts/verify/capillary_budget.rhai [--set size=smoke] [--set scale=10]
//        [--set plugin=path/to/libburgerfcap.so] [--out out/capillary_budget]
//
// Where the thesis is silent this script chose:
// - the sample of scripts/samples/oilsand.rhai (its parameters pass
//   through: `size`, `temperature`, `stress` (1e5 Pa), `scale`), built
//   once and saved; each run restores it, puts its model on the
//   bitumen–quartz CMAT entry and re-assigns those contacts (both runs
//   alike: the re-assigned contacts start from zero force), holds the
//   walls at the sample's stress for `hold` cycles, then shears;
// - the bridge: water (γ = `sten` 0.072 N/m), contact angle 0, fluid
//   layer φ = `phi` 0.05, the published law (`cap_compat 0`), on the
//   Burgers parameters the sample gave these contacts;
// - the short shear: a biaxial compression, the top and bottom walls
//   moving together at a speed that strains the sample by `strain` (2 %,
//   smoke 1 %) in `cycles` cycles, the side walls held at the stress by
//   the built-in servo, no local damping; the stress ratio σyy/σxx from
//   the walls' forces, its peak over the shear;
// - the budget and the profile on during the shear only.
//
// Why upscaling does not change the share in 2D: a bridge between discs
// of radius R pulls with f₀ = 2πγR (eq. 68, the sphere's law the plugin
// uses), and a contact in a 2D packing of unit thickness under a stress σ
// carries a force of order σ·2R. Their ratio, πγ/σ, has no R in it
// (γ/σ is a length, compared here with the unit thickness), so scaling
// the grains up 50×, as the thesis did (§4.3.3), leaves the share as it
// is; the script prints πγ/σ next to the measured share, and `--set
// scale=10` runs the check.
//
// Reports the peak stress ratio of each run; for burger and for the run
// with γ the capillary share of the bitumen–quartz contacts' force and of
// the scene's, the laws' time per contact, the shear's wall time and the
// energy balance; then the mean peak's change by the capillary force
// against the scatter, its change by the bridge's bookkeeping, and πγ/σ. Outputs in out.dir(): budget_burger.csv,
// budget_burgerfcap.csv (the budgets), profile_*.csv, summary.txt,
// run.json and the sample's own outputs.

let size = param("size", "default");
let smoke = size == "smoke";
let plugin = param("plugin", "burgerfcap");
let sample = param("sample", "scripts/samples/oilsand.rhai");
let sigma = param("stress", 1.0e5);
let sten = param("sten", 0.072);
let phi = param("phi", 0.05);
let strain = param("strain", if smoke { 0.01 } else { 0.02 });
let cycles = param("cycles", if smoke { 4000 } else { 20000 });
let hold = param("hold", if smoke { 2000 } else { 5000 });
let PI = 3.141592653589793;
if sigma <= 0.0 || sten < 0.0 || phi <= 0.0 { throw `stress and phi must be positive and sten not negative (got ${sigma}, ${phi}, ${sten})`; }
if strain <= 0.0 || strain >= 0.2 { throw `strain must be in (0, 0.2), got ${strain}`; }
if cycles < 100 || hold < 0 { throw `cycles must be at least 100 and hold not negative (got ${cycles}, ${hold})`; }

try {
    command(`program load contactmodelmechanical '${plugin}'`);
} catch (e) {
    if !`${e}`.contains("already loaded") {
        throw `capillary_budget: cannot load the burgerfcap plugin ('${plugin}'): build it with cargo build --release -p burgerfcap, or give its path with --set plugin=...; ${e}`;
    }
}

command(`program call '${sample}'`);
let saved = `${out.dir()}/oilsand.p2sav`;
let grain_d = 0.0;
for c in clump.list() { grain_d += 2.0 * (c.area / PI).sqrt(); }
grain_d /= clump.num();

// The Burgers properties the sample gave its bitumen–quartz contacts.
let bq = contact.list("ball-pebble").filter(|c| c.model == "burger");
if bq.len() == 0 { throw "capillary_budget: the sample has no bitumen–quartz burger contacts"; }
let words = "";
for k in ["knk", "cnk", "ksk", "csk", "knm", "cnm", "ksm", "csm"] {
    words += ` bur_${k} ${bq[0].prop("bur_" + k)}`;
}
words += ` bur_fric ${bq[0].prop("bur_fric")}`;

fn width() { wall.find("vesselRight").pos_x - wall.find("vesselLeft").pos_x }
fn height() { wall.find("vesselTop").pos_y - wall.find("vesselBottom").pos_y }
fn sxx() { (wall.find("vesselRight").force_contact_x - wall.find("vesselLeft").force_contact_x) / (2.0 * height()) }
fn syy() { (wall.find("vesselTop").force_contact_y - wall.find("vesselBottom").force_contact_y) / (2.0 * width()) }

// One run: restore, the model on the bitumen–quartz entry, hold, shear.
fn shear_with(model, props, saved, sigma, strain, cycles, hold) {
    command(`model restore '${saved}'`);
    command("fish callback remove @servo_walls");
    command("wall servo activate off");
    command("ball attribute damp 0");
    command("clump attribute damp 0");
    command(`contact cmat modify 2 model ${model} property ${props}`);
    command("contact cmat apply range contact type 'ball-pebble' 'ball-facet'");
    let w0 = width();
    let h0 = height();
    let v_lim = 0.05 * h0 / (cycles * mech.timestep);
    command(`wall servo activate on force-x ${-sigma * h0} velocity-max ${v_lim} range set name 'vesselRight'`);
    command(`wall servo activate on force-x ${sigma * h0} velocity-max ${v_lim} range set name 'vesselLeft'`);
    command(`wall servo activate on force-y ${-sigma * w0} velocity-max ${v_lim} range set name 'vesselTop'`);
    command(`wall servo activate on force-y ${sigma * w0} velocity-max ${v_lim} range set name 'vesselBottom'`);
    if hold > 0 { command(`model cycle ${hold}`); }
    // The platens move together at a constant speed; the sides keep σ.
    command("wall servo activate off range set name 'vesselTop'");
    command("wall servo activate off range set name 'vesselBottom'");
    let h1 = height();
    let v = 0.5 * strain * h1 / (cycles * mech.timestep);
    command(`wall attribute velocity-y ${-v} range set name 'vesselTop'`);
    command(`wall attribute velocity-y ${v} range set name 'vesselBottom'`);
    command("model budget on");
    command("model profile on");
    let t0 = timestamp();
    let peak = 0.0;
    let blocks = 40;
    for k in 0..blocks {
        command(`model cycle ${cycles / blocks}`);
        let r = syy() / sxx();
        if r > peak { peak = r; }
    }
    let wall_s = t0.elapsed;
    command("model profile off");
    command("model budget off");
    command(`wall attribute velocity-y 0 range set name 'vesselTop'`);
    command(`wall attribute velocity-y 0 range set name 'vesselBottom'`);
    let law_us = 0.0;
    for row in mech.profile() {
        if row.name == `${model} (thread-seconds)` { law_us = 1e6 * row.seconds / row.items; }
    }
    let b = budget.get();
    let m = b.models[model];
    let cap = if "capillary" in m.parts { m.parts.capillary } else { #{ share_model: 0.0, share: 0.0, max_force: 0.0 } };
    command(`model budget export '${out.dir()}/budget_${model}.csv'`);
    command(`model profile export '${out.dir()}/profile_${model}.csv'`);
    #{ peak: peak, final_ratio: syy() / sxx(), cap_share_model: cap.share_model,
       cap_share: cap.share, cap_max: cap.max_force, law_us: law_us, wall_s: wall_s,
       contacts: m.contact_steps / b.cycles, balance: b.scene.balance_error }
}

// Six runs: without the bridge; with bridges of a surface tension 1e-6,
// 1e-9 and 1e-12 of γ (the same bridges, contacts kept out to the rupture
// distance, no force to speak of: "ghosts"); with γ and with γ(1 + 1e-6).
// A small packing's peak follows a few force chains, which a perturbation
// of 1e-12 can rearrange, so each group's spread is the scatter of the
// peak; the ghosts' mean against burger's is what the bridge's bookkeeping
// changes, and the bridged runs' mean against the ghosts' what its force
// changes, which is none unless it exceeds the scatter.
let plain = shear_with("burger", words, saved, sigma, strain, cycles, hold);
let ghosts = [];
for f in [1e-6, 1e-9, 1e-12] {
    ghosts.push(shear_with("burgerfcap", `${words} cap_sten ${sten * f} cap_phi ${phi}`, saved, sigma, strain, cycles, hold));
}
let wets = [];
for f in [1.0, 1.0 + 1e-6] {
    wets.push(shear_with("burgerfcap", `${words} cap_sten ${sten * f} cap_phi ${phi}`, saved, sigma, strain, cycles, hold));
}
let bridged = wets[0];
fn mean_peak(runs) { let s = 0.0; for r in runs { s += r.peak; } s / runs.len() }
fn spread(runs) {
    let lo = runs[0].peak; let hi = lo;
    for r in runs { if r.peak < lo { lo = r.peak; } if r.peak > hi { hi = r.peak; } }
    hi - lo
}
let ghost_peak = mean_peak(ghosts);
let wet_peak = mean_peak(wets);
let by_force = (wet_peak - ghost_peak) / plain.peak;
let by_reach = (ghost_peak - plain.peak) / plain.peak;
let scatter = [spread(ghosts), spread(wets)].reduce(|a, b| if a > b { a } else { b }, 0.0) / plain.peak;
let verdict = if by_force.abs() <= scatter { "within" } else { "beyond" };
let estimate = PI * sten / sigma;

let lines = [
    `capillary_budget: oil-sand sample (${clump.num()} grains, mean diameter ${grain_d} m), σ = ${sigma} Pa, biaxial shear to ${strain} in ${cycles} cycles`,
    `  burger:             peak σyy/σxx ${plain.peak}, law ${plain.law_us} µs per contact, shear ${plain.wall_s} s, ${plain.contacts} burger contacts, energy balance ${plain.balance}`,
    `  burgerfcap, γ·1e-6, 1e-9, 1e-12: peak σyy/σxx ${ghosts.map(|r| r.peak)}, mean ${ghost_peak}, capillary share at most ${ghosts[0].cap_share_model}`,
    `  burgerfcap, γ, γ(1+1e-6):        peak σyy/σxx ${wets.map(|r| r.peak)}, mean ${wet_peak}, law ${bridged.law_us} µs per contact, shear ${bridged.wall_s} s, capillary share ${bridged.cap_share_model} of its contacts' force (${bridged.cap_share} of the scene's, largest bridge ${bridged.cap_max} N), energy balance ${bridged.balance}`,
    `  the capillary force changes the mean peak by ${by_force} of burger's, ${verdict} the scatter of runs whose forces differ by next to nothing (${scatter}); the bridge's bookkeeping (contacts kept to the rupture distance) by ${by_reach}; the bridge costs ${bridged.wall_s / plain.wall_s}× the shear's time (${bridged.law_us / plain.law_us}× the law's per contact)`,
    `  πγ/σ = ${estimate}: no grain size in it, so in 2D the share does not change with upscaling`,
];
for l in lines { print(l); }
out.write("summary.txt", lines.reduce(|s, l| s + l + "\n", ""));
report("grains", clump.num());
report("grain_diameter", grain_d);
report("peak_ratio_burger", plain.peak);
report("peak_ratio_burgerfcap", wet_peak);
report("peak_ratio_ghost", ghost_peak);
report("peak_change_by_force", by_force);
report("peak_change_by_bookkeeping", by_reach);
report("peak_scatter", scatter);
report("capillary_share", bridged.cap_share_model);
report("capillary_share_scene", bridged.cap_share);
report("capillary_max_force", bridged.cap_max);
report("capillary_estimate", estimate);
report("law_us_burger", plain.law_us);
report("law_us_burgerfcap", bridged.law_us);
report("cost_ratio", bridged.law_us / plain.law_us);
report("wall_s_burger", plain.wall_s);
report("wall_s_burgerfcap", bridged.wall_s);
report("cost_ratio_wall", bridged.wall_s / plain.wall_s);
report("balance_burger", plain.balance);
report("balance_burgerfcap", bridged.balance);
// What `model advise` makes of the last run's budget and profile.
for a in mech.advice() { print(`advise: [${a.topic}] ${a.text}`); }
