//! What a scene costs and what it need not model (issue 16):
//! - the cost profile (`model profile`, src/model/profile.rs): its parts
//!   add up to the cycle it measured, it counts what each part handled, it
//!   leaves the results bit for bit as they are, and its commands refuse
//!   bad input;
//! - speed against error (`rpfc sweep … --refine`, src/sweep/refine.rs):
//!   on problems whose convergence order is known it reports that order,
//!   Richardson's extrapolation lands on the limit, and bad ladders are
//!   refused before anything runs;
//! - advice (`model advise`, src/model/advise.rs): on constructed scenes
//!   it names what limits the run with the factor the model's own numbers
//!   give, and it changes nothing.

mod common;
use common::*;
use std::path::Path;

// ---- the cost profile
/// A box of 1 500 discs under gravity with a servo on the lid, a rhai
/// callback every cycle, a history and a second contact model (the walls'),
/// so every timed part has work.
fn scene(profile: bool) -> rpfc::script::Session {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         model random 7\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.2\n\
         contact cmat add 1 model hooke property kn 1e6 ks 3e5 gamma_n 10 gamma_s 5 fric 0.3 range contact type 'ball-facet'\n\
         wall generate box -0.5 0.5 -0.5 0.5\n\
         ball generate number 1500 radius 0.005 0.01 box -0.5 0.5 -0.5 0.5\n\
         ball attribute density 2500 damp 0.3\n\
         model gravity 0 -9.81\n\
         wall servo activate on force-y -20 velocity-max 0.05 range id 3\n\
         model history mechanical ratio-average\n\
         let calls = 0;\n\
         fn count() { calls += 1; }\n\
         fish callback add @count 9.0\n",
    );
    if profile {
        cmd(&s, "model profile on");
    }
    // Long enough (about 70 ms) that a pause of the machine between two
    // timers cannot pass for the loop's own time.
    cmd(&s, "model cycle 1000");
    s
}

/// The cycle's parts (stages, callbacks, histories, checkpoints) leave
/// under 5 % of the cycle time the loop measured around them; the force
/// stage's contact models together ran every contact of every cycle, each
/// model its own; the search and the sums count what they handled.
#[test]
fn profile_parts_add_up_to_the_cycle_they_measured() {
    let s = scene(true);
    assert_eq!(eval_f64(&s, "calls"), 1000.0);
    let w = s.world();
    let rows = w.profile_rows();
    let get = |name: &str| {
        rows.iter()
            .find(|r| r.name == name)
            .unwrap_or_else(|| panic!("no row '{name}' in {rows:#?}"))
            .clone()
    };
    let cycle = get("cycle");
    assert_eq!(cycle.calls, 1000);
    assert!(cycle.secs > 0.0);
    let other = rows.last().unwrap();
    assert!(other.name.starts_with("other"), "{}", other.name);
    assert!(
        other.share < 0.05,
        "the parts leave {:.1} % of the cycle: {rows:#?}",
        100.0 * other.share
    );
    let top: f64 = rows.iter().filter(|r| r.depth == 1).map(|r| r.secs).sum();
    assert_close("parts and rest against the cycle", top, cycle.secs, 1e-9);
    for name in ["timestep", "motion", "search", "forces"] {
        assert_eq!(get(name).calls, 1000, "{name}");
    }
    // A sample every 10 cycles (the default history interval).
    assert_eq!(get("histories").calls, 100);
    assert_eq!(get("callback @count").calls, 1000);
    // Every contact of every cycle went through one model's law.
    let forces = get("forces");
    let laws: Vec<_> = rows
        .iter()
        .filter(|r| r.name.ends_with("(thread-seconds)"))
        .collect();
    assert_eq!(laws.len(), 2, "{laws:#?}");
    let ran: u64 = laws.iter().map(|r| r.items).sum();
    assert_eq!(ran, forces.items);
    assert_eq!(get("contact laws").items, forces.items);
    let facet = get("hooke (thread-seconds)").items;
    assert!(
        facet > 0 && facet < forces.items / 4,
        "wall contacts {facet}"
    );
    assert_eq!(get("sums per body, ratios").items, 1000 * 1500);
    assert_eq!(get("walls and servos").items, 1000 * 4);
    assert!(get("search").items >= 1, "searches run");
    // The force stage's parts make it up; the models make up the laws.
    let parts: f64 = [
        "contact laws",
        "sums per body, ratios",
        "set-up (inertial masses, sums zeroed)",
    ]
    .iter()
    .map(|n| get(n).secs)
    .sum();
    assert_close("the force stage's parts", parts, forces.secs, 1e-9);
    let models: f64 = laws.iter().map(|r| r.share).sum();
    assert_close(
        "the models' shares",
        models,
        get("contact laws").share,
        1e-9,
    );
}

/// Switching the profile on changes no bit of the run.
#[test]
fn profile_leaves_the_results_bit_identical() {
    let bits = |s: &rpfc::script::Session| {
        let w = s.world();
        let b = w.balls();
        b.pos
            .iter()
            .chain(&b.vel)
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .chain(b.spin.iter().map(|x| (x.to_bits(), 0)))
            .collect::<Vec<_>>()
    };
    let (on, off) = (scene(true), scene(false));
    assert!(on.world().profile().on() && !off.world().profile().on());
    // The rows in rhai: the cycle first, with its 1000 calls.
    assert_eq!(eval_f64(&on, "mech.profile()[0].calls"), 1000.0);
    assert_eq!(
        eval_f64(
            &on,
            "if mech.profile()[0].name == \"cycle\" { 1.0 } else { 0.0 }"
        ),
        1.0
    );
    assert!(bits(&on) == bits(&off), "profiled run differs");
}

/// `list` prints the table, `export` writes it as CSV, `off` keeps it;
/// before any profiled cycle, and for a wrong word, the command says what
/// it expected.
#[test]
fn profile_commands_list_export_and_refuse() {
    let s = session();
    let e = cmd_err(&s, "model profile list");
    assert_has(
        &e,
        &[
            "model profile",
            "no cycles profiled yet",
            "model profile on",
        ],
    );
    let e = cmd_err(&s, "model profile sometimes");
    assert_has(&e, &["sometimes", "on", "off", "list", "export"]);
    let e = cmd_err(&s, "model profile export");
    assert_has(&e, &["file name"]);
    // Not from a callback while cycling: the cycle's timers are set when
    // the command starts.
    run(
        &s,
        "model domain extent -1 1\n\
         ball create radius 0.1 position (0,0)\n\
         ball attribute density 1000\n\
         let said = \"\";\n\
         fn toggle() { try { command(\"model profile on\"); } catch (e) { said = `${e}`; } }\n\
         fish callback add @toggle 9.0\n\
         model cycle 1\n",
    );
    let said = s.eval("said").unwrap().into_string().unwrap();
    assert_has(&said, &["model profile", "refused inside a callback"]);
    assert!(!s.world().profile().on());
    drop(s);

    let s = scene(true);
    cmd(&s, "model profile off");
    cmd(&s, "model cycle 10");
    let t = cmd(&s, "model profile list");
    eprintln!("{t}");
    assert_has(
        &t,
        &[
            "cycle",
            "1000",
            "linear (thread-seconds)",
            "hooke (thread-seconds)",
            "callback @count",
            "share",
        ],
    );
    let dir = temp_dir("profile");
    let path = dir.join("p.csv");
    let out = cmd(&s, &format!("model profile export '{}'", path.display()));
    assert_has(&out, &["wrote"]);
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("part,depth,calls,seconds,items,item,share")
    );
    let n_rows = s.world().profile_rows().len();
    assert_eq!(lines.count(), n_rows);
    assert!(csv.contains("\"linear (thread-seconds)\",3,"), "{csv}");
}

// ---- speed against error
/// A ball falling from rest for 1 s under g = 10 (`dt0`: the step
/// `mech.timestep` announces before the first cycle): the centred differences
/// start at v(−Δt/2) = 0, so y(1) = −g/2 − gΔt/2, an error exactly first
/// order in Δt with the limit −5.
const FALL: &str = "model domain extent -100 100\n\
ball create id 1 radius 0.1 position 0 0\n\
ball attribute density 1000\n\
model gravity 0 -10\n\
model mechanical timestep fix 1e-3\n\
report(\"dt0\", mech.timestep);\n\
model cycle 1\n\
let n = (1.0 / mech.timestep).round().to_int();\n\
command(`model cycle ${n - 1}`);\n\
report(\"y\", ball.find(1).pos_y);\n\
report(\"t\", mech.time);\n";

/// Two discs closing at a constant speed through a `burger` contact with
/// PFC's central differences (`bur_scheme 0`, thesis eq. 66): the force at
/// t = 10 ms, whose error is second order in Δt on this smooth input.
const BURGER_RAMP: &str = "model domain extent -1 1\n\
ball create id 1 radius 0.01 position -0.01 0\n\
ball create id 2 radius 0.01 position 0.01 0\n\
ball attribute density 1000\n\
contact cmat default model burger property bur_knm 5e6 bur_cnm 5e3 bur_knk 5e5 bur_cnk 5e2 bur_ksm 5e6 bur_csm 5e3 bur_ksk 5e5 bur_csk 5e2 fric 0.5 bur_scheme 0\n\
ball fix velocity spin\n\
ball attribute velocity-x -1e-4 range id 2\n\
model mechanical timestep fix 2e-5\n\
model cycle 1\n\
let n = (0.01 / mech.timestep).round().to_int();\n\
command(`model cycle ${n - 1}`);\n\
report(\"force\", ball.find(2).contacts()[0].force_normal);\n";

/// The refine table's rows for `quantity`: (level, order, extrapolated).
fn refine_rows(dir: &Path, quantity: &str) -> Vec<(f64, Option<f64>, Option<f64>)> {
    let csv = std::fs::read_to_string(dir.join("refine.csv")).expect("refine.csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (q, lv, o, x) = (
        col("quantity"),
        col("level"),
        col("order"),
        col("extrapolated"),
    );
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[q] == quantity)
        .map(|f| (f[lv].parse().unwrap(), f[o].parse().ok(), f[x].parse().ok()))
        .collect()
}

fn refine(script: &str, tag: &str, ladder: &str, quantity: &str) -> (std::path::PathBuf, String) {
    let dir = temp_dir(tag);
    std::fs::write(dir.join("s.rhai"), script).unwrap();
    let (code, out, err) = rpfc(
        &[
            "sweep", "s.rhai", "--grid", ladder, "--refine", quantity, "--out", "r", "--jobs", "2",
        ],
        &dir,
    );
    assert_eq!(code, 0, "stdout:\n{out}\nstderr:\n{err}");
    (dir.join("r"), out)
}

#[test]
fn refine_reports_first_order_for_a_fall_from_rest() {
    let (dir, out) = refine(
        FALL,
        "refine-fall",
        "timestep-scale=1,0.5,0.25,0.125",
        "y,t,dt0",
    );
    eprintln!("{out}");
    let rows = refine_rows(&dir, "y");
    assert_eq!(rows.len(), 4, "{rows:?}");
    let (_, order, limit) = rows[0];
    let p = order.expect("an order");
    assert!((p - 1.0).abs() < 0.2, "order {p}");
    assert_close("extrapolated y", limit.unwrap(), -5.0, 1e-6);
    // The timestep scale reached the runs, and mech.timestep said so before
    // the first cycle: each ran to t = 1 s.
    let csv = std::fs::read_to_string(dir.join("refine.csv")).unwrap();
    for (level, dt0) in [
        ("1", 1e-3),
        ("0.5", 5e-4),
        ("0.25", 2.5e-4),
        ("0.125", 1.25e-4),
    ] {
        let row = csv
            .lines()
            .find(|l| l.starts_with(&format!("dt0,{level},")))
            .unwrap_or_else(|| panic!("no dt0 at {level}:\n{csv}"));
        let v: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        assert_close("mech.timestep before cycling", v, dt0, 1e-12);
    }
    for (_, _, t) in refine_rows(&dir, "t") {
        assert!(t.is_none(), "t does not change: no order");
    }
    assert_has(
        &out,
        &[
            "refine: y along timestep-scale",
            "observed order 1.00",
            "refine: t",
            "no order",
        ],
    );
}

/// The same fall with its step given as a resolution, steps per second:
/// a rising ladder, read through its inverse, first order again.
#[test]
fn refine_reads_a_rising_ladder_as_a_resolution() {
    let script = FALL.replace(
        "model mechanical timestep fix 1e-3",
        "let steps = param(\"steps\", 1000);\nmodel mechanical timestep fix [1.0 / steps]",
    );
    assert!(script.contains("param(\"steps\""));
    let (dir, out) = refine(&script, "refine-rising", "steps=1000,2000,4000", "y");
    eprintln!("{out}");
    let rows = refine_rows(&dir, "y");
    let p = rows[0].1.expect("an order");
    assert!((p - 1.0).abs() < 0.2, "order {p}");
    assert_close("extrapolated y", rows[0].2.unwrap(), -5.0, 1e-6);
}

#[test]
fn refine_reports_second_order_for_burgers_scheme_0() {
    let (dir, out) = refine(
        BURGER_RAMP,
        "refine-burger",
        "timestep-scale=1,0.5,0.25",
        "force",
    );
    eprintln!("{out}");
    let rows = refine_rows(&dir, "force");
    assert_eq!(rows.len(), 3);
    let p = rows[0].1.expect("an order");
    assert!((p - 2.0).abs() < 0.2, "order {p}");
}

#[test]
fn refine_refuses_bad_ladders_before_running() {
    let dir = temp_dir("refine-bad");
    std::fs::write(dir.join("s.rhai"), FALL).unwrap();
    for (args, want) in [
        (
            vec!["--grid", "timestep-scale=1,0.5", "--grid", "a=1,2"],
            "one --grid parameter",
        ),
        (
            vec!["--grid", "timestep-scale=1,x"],
            "positive numbers, got 'x'",
        ),
        (
            vec!["--grid", "timestep-scale=1,0.25,0.5"],
            "in order, coarse to fine",
        ),
    ] {
        let mut a = vec!["sweep", "s.rhai", "--refine", "y", "--out", "r"];
        a.extend(args);
        let (code, out, err) = rpfc(&a, &dir);
        assert_eq!(code, 2, "{a:?}\n{out}\n{err}");
        assert_has(&err, &[want]);
        assert!(!dir.join("r").exists(), "{a:?} ran something");
    }
    let (code, _, err) = rpfc(&["s.rhai", "--set", "timestep-scale=-2"], &dir);
    assert_eq!(code, 2);
    assert_has(&err, &["timestep-scale=-2", "positive"]);
}

// ---- advice
/// A 20 × 20 lattice of touching discs (r = 1 cm) and three discs of
/// r = 1 mm each touching one of them, linear contacts, automatic step.
fn lattice_with_fines() -> rpfc::script::Session {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
         for i in 0..20 { for j in 0..20 {\n\
             command(`ball create radius 0.01 position (${0.0199 * i},${0.0199 * j})`);\n\
         } }\n\
         for k in 0..3 {\n\
             command(`ball create radius 0.001 position (-0.01095,${0.0199 * (5 * k + 2)}) group 'fines'`);\n\
         }\n\
         ball attribute density 2500\n\
         model cycle 1\n",
    );
    s
}

/// The critical step √(m/Σk) of every ball from its contacts (each adds
/// kₙ + kₛ to the translational and kₛr² to the rotational sum, §8.1):
/// (smallest among the fines, smallest among the rest).
fn crit_steps(s: &rpfc::script::Session) -> (f64, f64) {
    run(
        s,
        "let fine = 1e30; let rest = 1e30;\n\
         for b in ball.list() {\n\
             let n = b.contacts().len().to_float();\n\
             if n == 0.0 { continue; }\n\
             let kt = n * 2e6;\n\
             let kr = n * 1e6 * b.radius * b.radius;\n\
             let c = (b.mass / kt).sqrt().min((0.5 * b.mass * b.radius * b.radius / kr).sqrt());\n\
             if b.radius < 0.005 { fine = fine.min(c); } else { rest = rest.min(c); }\n\
         }\n",
    );
    (eval_f64(s, "fine"), eval_f64(s, "rest"))
}

/// The number before `×` after `grow ` in the advice.
fn factor(text: &str) -> f64 {
    let at = text.find("grow ").expect("a 'grow N×' in the advice") + 5;
    text[at..]
        .split('×')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

#[test]
fn advise_names_the_fines_that_hold_the_timestep_down() {
    let s = lattice_with_fines();
    let (fine, rest) = crit_steps(&s);
    let want = rest / fine;
    // r 1 mm against 1 cm, one contact against four: about 5×.
    assert!(want > 3.0 && want < 8.0, "{want}");
    let before = (eval_f64(&s, "mech.timestep"), eval_f64(&s, "ball.num()"));
    let out = cmd(&s, "model advise");
    eprintln!("{out}");
    assert_has(
        &out,
        &["[timestep]", "limited by 3 balls", "timestep scale"],
    );
    let got = factor(&out);
    assert!(
        rel(got, want) < 0.01,
        "advice says {got}×, the balls' own steps {want}×"
    );
    // It changed nothing.
    assert_eq!(
        before,
        (eval_f64(&s, "mech.timestep"), eval_f64(&s, "ball.num()"))
    );
    // Without the fines there is nothing to say about the step.
    cmd(&s, "ball delete range group 'fines'");
    cmd(&s, "model cycle 1");
    let out = cmd(&s, "model advise");
    assert!(!out.contains("[timestep]"), "{out}");
}

/// A fixed step at which collisions last about 3 steps: the advice gives
/// the restitution's spread there and the refinement that fixes it; at a
/// fine step it says nothing of collisions.
#[test]
fn advise_flags_collisions_resolved_in_a_few_steps() {
    let scene = |dt: f64| {
        let s = session();
        run(
            &s,
            &format!(
                "model domain extent -1 1\n\
                 contact cmat default model linear property kn 1e6 ks 0 fric 0 dp_nratio 0.1\n\
                 ball create radius 0.01 position (-0.0101,0)\n\
                 ball create radius 0.01 position (0.0101,0)\n\
                 ball attribute density 2500\n\
                 ball attribute velocity-x 0.1 range id 1\n\
                 ball attribute velocity-x -0.1 range id 2\n\
                 model mechanical timestep fix {dt}\n\
                 model cycle 2\n"
            ),
        );
        s
    };
    // m* = m/2 = 0.3927 kg: the collision lasts π√(m*/k) = 1.969e-3 s.
    let s = scene(6.5e-4);
    let out = cmd(&s, "model advise");
    eprintln!("{out}");
    assert_has(
        &out,
        &[
            "[collisions]",
            "last 3.0",
            "between",
            "smaller brings it within 1 %",
        ],
    );
    let s = scene(1e-5);
    let out = cmd(&s, "model advise");
    assert!(!out.contains("[collisions]"), "{out}");
}

/// A callback that takes most of the cycle is named with its share; bad
/// input is refused.
#[test]
fn advise_names_a_costly_callback_and_refuses_words() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         ball create radius 0.01 position (0,0)\n\
         ball attribute density 2500\n\
         model mechanical timestep fix 1e-4\n\
         fn slow() { let x = 0.0; for i in 0..2000 { x += i.to_float().sqrt(); } }\n\
         fish callback add @slow 9.0\n\
         model profile on\n\
         model cycle 50\n",
    );
    let out = cmd(&s, "model advise");
    eprintln!("{out}");
    assert_has(&out, &["[callback]", "@slow", "% of the cycle", "faster"]);
    let e = cmd_err(&s, "model advise now");
    assert_has(&e, &["now"]);
}

/// A `burger` chain whose Kelvin element relaxes far faster than the step
/// (C/K = 2e-11 s against Δt = 1e-5 s) under PFC's central differences:
/// the advice passes on the model's own diagnosis and its remedy; the
/// exact scheme has nothing to say.
#[test]
fn advise_passes_on_a_contact_model_that_rings_at_this_step() {
    let scene = |scheme: u8| {
        let s = session();
        run(
            &s,
            &format!(
                "model domain extent -1 1\n\
                 contact cmat default model burger property bur_knm 1e6 bur_cnm 1e4 bur_knk 5e5 bur_cnk 1e-5 \
                 bur_ksm 1e6 bur_csm 1e4 bur_ksk 5e5 bur_csk 1e-5 fric 0.5 bur_scheme {scheme}\n\
                 ball create radius 0.01 position (-0.00999,0)\n\
                 ball create radius 0.01 position (0.00999,0)\n\
                 ball attribute density 2500\n\
                 ball fix velocity spin\n\
                 model mechanical timestep fix 1e-5\n\
                 model cycle 1\n"
            ),
        );
        cmd(&s, "model advise")
    };
    let out = scene(0);
    eprintln!("{out}");
    assert_has(&out, &["[contact-model]", "rings", "bur_scheme 1"]);
    assert!(!scene(1).contains("[contact-model]"));
}

// ---- the force and energy budget

/// A box of walls (±0.3 m) with `n` discs of radii `r` generated in it
/// (seed `seed`, density 2500, local damping `damp`) under gravity, and
/// the default contact model `cmat`: the scenes of the budget's tests.
fn disc_box(seed: u32, n: u32, r: (f64, f64), damp: f64, cmat: &str) -> String {
    format!(
        "model domain extent -1 1\n\
         model random {seed}\n\
         wall generate box -0.3 0.3 -0.3 0.3\n\
         ball generate number {n} radius {} {} box -0.3 0.3 -0.3 0.3\n\
         ball attribute density 2500 damp {damp}\n\
         model gravity 0 -9.81\n\
         contact cmat default model {cmat}\n",
        r.0, r.1
    )
}
/// A settled box of 400 discs with a different contact model in each
/// region: linear, rrlinear, burger, hertz, bonded linearpbond and
/// linearcbond, hooke on the walls; the budget is on for the last
/// `cycles` cycles, with the walls' lid pushed down by a servo so bonds
/// and dashpots work.
fn mixed_sample(budget: bool, cycles: u32) -> rpfc::script::Session {
    let s = session();
    let base = disc_box(
        11,
        400,
        (0.008, 0.012),
        0.0,
        "linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.3 dp_sratio 0.2",
    );
    run(
        &s,
        &(base
            + "contact cmat add 1 model hooke property kn 1e6 ks 3e5 gamma_n 10 gamma_s 5 fric 0.3 range contact type 'ball-facet'\n\
         contact cmat add 2 model rrlinear property kn 1e6 ks 1e6 fric 0.5 rr_fric 0.2 dp_nratio 0.2 range position-x -0.3 -0.18\n\
         contact cmat add 3 model burger property bur_knk 1e6 bur_cnk 1e3 bur_knm 1e6 bur_cnm 1e4 bur_ksk 5e5 bur_csk 1e3 bur_ksm 5e5 bur_csm 1e4 bur_fric 0.4 range position-x -0.18 -0.06\n\
         contact cmat add 4 model hertz property hz_shear 1e7 hz_poiss 0.3 fric 0.4 dp_nratio 0.2 range position-x -0.06 0.06\n\
         contact cmat add 5 model linearpbond property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.1 method pb_deformability emod 1e7 kratio 1 range position-x 0.06 0.18 position-y -0.3 -0.18\n\
         contact cmat add 6 model linearcbond property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.1 range position-x 0.18 0.3\n\
         model cycle 2500\n\
         contact method bond gap 2e-3 range contact model linearpbond\n\
         contact method bond gap 2e-3 range contact model linearcbond\n\
         contact property pb_ten 1e5 pb_coh 1e5 range contact model linearpbond\n\
         contact property cb_tenf 30 cb_shearf 30 range contact model linearcbond\n\
         wall servo activate on force-y -300 velocity-max 0.05 range id 3\n"),
    );
    if budget {
        cmd(&s, "model budget on");
    }
    cmd(&s, &format!("model cycle {cycles}"));
    s
}

/// Every active contact's parts add up, as vectors (normal, shear and
/// moment), to its force to rounding, for every model of the mixed
/// sample; the budget saw each model and reports that closure (its largest
/// relative residual) as rounding too; bonds, rolling and the capillary
/// parts are where their models put them.
#[test]
fn budget_parts_add_up_to_each_contact_force_on_a_mixed_sample() {
    let s = mixed_sample(true, 300);
    let w = s.world();
    let mut seen = std::collections::BTreeMap::<&str, usize>::new();
    for (i, c) in w.contacts().list.iter().enumerate() {
        if !c.active {
            continue;
        }
        let m = w.registry().get(c.model as usize).get();
        let parts = m.force_parts();
        assert!(!parts.is_empty(), "model {} names no parts", m.name());
        let pin = rpfc::model::budget::part_input(c);
        let mut sum = [0.0f64; 3];
        let mut mag = 0.0f64;
        for (k, name) in parts.iter().enumerate() {
            let p = m
                .force_part(w.contacts().row(i), &pin, k)
                .unwrap_or_else(|| panic!("{} part {name}", m.name()));
            for (s, x) in sum.iter_mut().zip(p) {
                *s += x;
            }
            mag += p[0].hypot(p[1]) + p[2].abs();
        }
        let res = (sum[0] - c.fn_).hypot(sum[1] - c.fs) + (sum[2] - c.moment).abs();
        assert!(
            res <= 4.0 * f64::EPSILON * mag.max(c.fn_.hypot(c.fs)),
            "{} contact {}: parts {sum:?} against ({}, {}, {})",
            m.name(),
            c.id,
            c.fn_,
            c.fs,
            c.moment
        );
        *seen.entry(m.name()).or_default() += 1;
    }
    let names: Vec<&str> = seen.keys().copied().collect();
    assert_eq!(
        names,
        [
            "burger",
            "hertz",
            "hooke",
            "linear",
            "linearcbond",
            "linearpbond",
            "rrlinear"
        ],
        "every model carries some contacts"
    );
    let r = w.budget_report();
    assert_eq!(r.cycles, 300);
    for m in &r.models {
        assert!(m.contact_steps > 0, "{}", m.name);
        assert!(m.closure < 1e-13, "{}: closure {:e}", m.name, m.closure);
    }
    let part = |model: &str, part: &str| {
        let m = r.models.iter().find(|m| m.name == model).unwrap();
        m.parts.iter().find(|p| p.0 == part).unwrap().1
    };
    assert!(part("linearpbond", "bond").moment_max > 0.0, "bond moments");
    assert!(part("linearcbond", "bond").force_max > 0.0, "contact bonds");
    assert!(part("rrlinear", "rolling").moment_max > 0.0);
    assert_eq!(part("rrlinear", "rolling").force_max, 0.0, "a moment only");
    assert!(part("hooke", "dashpot").force_max > 0.0);
}

/// Energy balance on a closed scene: 400 discs fall from rest in a fixed
/// box under gravity and settle, with dashpots and friction and without
/// local damping, at two fixed timesteps (1e-4 s, about 12 steps per
/// collision, and a quarter of it). Gravity's work equals the kinetic
/// energy left plus the work the contact parts absorbed within 1 % (the
/// budget's balance) at both. What the laws booked (stored plus dissipated)
/// differs from the parts' work by O(Δt), because they book a dashpot's
/// step with its new force only: the difference shrinks at least twice as
/// the step shrinks four times.
#[test]
fn budget_energy_balances_on_a_closed_scene() {
    let gap = |dt: f64, cycles: u32| {
        let s = session();
        run(
            &s,
            &format!(
                "{}model mechanical timestep fix {dt:e}\n\
                 model budget on\n\
                 model cycle {cycles}\n",
                disc_box(
                    5,
                    400,
                    (0.008, 0.012),
                    0.0,
                    "linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.3 dp_sratio 0.2"
                )
            ),
        );
        let w = s.world();
        let r = w.budget_report();
        let t = |n: &str| r.scene_term(n).unwrap_or_else(|| panic!("{n}"));
        let body = t("body work");
        assert!(body > 100.0, "gravity did work: {body}");
        assert_eq!(t("wall work"), 0.0, "fixed walls");
        assert_eq!(t("local damping"), 0.0);
        let ke = t("kinetic energy change");
        let absorbed = t("contact work");
        assert!(ke.abs() < 0.05 * body, "settled: kinetic {ke} of {body}");
        assert!(
            t("balance error").abs() < 0.01,
            "balance {}",
            t("balance error")
        );
        assert_close("work in = kinetic + absorbed", ke + absorbed, body, 1e-2);
        let laws = t("contact energy stored (laws)") + t("contact energy dissipated (laws)");
        drop(w);
        // The rhai view of the same window.
        assert_eq!(eval_f64(&s, "budget.get().scene.body_work"), body);
        assert!(eval_f64(&s, "budget.get().models.linear.parts.dashpot.work") > 0.0);
        rel(laws, absorbed)
    };
    let coarse = gap(1e-4, 6000);
    let fine = gap(2.5e-5, 24000);
    assert!(
        fine < 0.5 * coarse,
        "laws against parts: {coarse:.3e} at 1e-4 s, {fine:.3e} at 2.5e-5 s"
    );
}

/// A Burgers contact creeping under a constant force F: a disc pressed
/// onto a wall by an applied force, heavily damped so the contact force
/// stays at F after the first milliseconds. The budget's split by member
/// follows the closed forms of a Burgers chain under constant force
/// (thesis §3.1): the Maxwell dashpot dissipates F²t/C_m, the Kelvin
/// element takes F·u_k of which ½K_k u_k² is stored, u_k = (F/K_k)(1 −
/// e^(−K_k t/C_k)), and the Maxwell spring stores F²/(2K_m); within 2 %
/// (the start-up transient).
#[test]
fn budget_splits_a_burgers_creep_by_member() {
    let (f, km, cm, kk, ck, t): (f64, f64, f64, f64, f64, f64) = (10.0, 1e6, 1e5, 1e5, 1e4, 1.0);
    let r = 0.01;
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             model mechanical timestep fix 1e-5\n\
             contact cmat default model burger property bur_knk {kk:e} bur_cnk {ck:e} bur_knm {km:e} bur_cnm {cm:e} bur_ksk {kk:e} bur_csk {ck:e} bur_ksm {km:e} bur_csm {cm:e} bur_fric 1\n\
             wall create id 1 vertices -1 0 1 0\n\
             ball create id 1 radius {r} position (0,{r})\n\
             ball attribute density 2500 damp 0.7\n\
             ball attribute force-applied (0,-{f})\n\
             ball fix spin velocity-x\n\
             model budget on\n\
             model solve time {t}\n"
        ),
    );
    let w = s.world();
    let rep = w.budget_report();
    let m = rep.models.iter().find(|m| m.name == "burger").unwrap();
    let ser = m.series.expect("burger has members in series");
    let edash = m.energies.iter().find(|e| e.0 == "edashpot").unwrap().1;
    let uk = f / kk * (1.0 - (-kk * t / ck).exp());
    assert_close(
        "Maxwell dashpot F²t/C_m",
        edash - ser.kelvin_dashpots,
        f * f * t / cm,
        2e-2,
    );
    assert_close(
        "Kelvin springs ½K u_k²",
        ser.kelvin_change,
        0.5 * kk * uk * uk,
        2e-2,
    );
    assert_close(
        "Kelvin dashpots F u_k − ½K u_k²",
        ser.kelvin_dashpots,
        f * uk - 0.5 * kk * uk * uk,
        2e-2,
    );
    assert_close(
        "Maxwell spring F²/(2K_m)",
        ser.spring_change,
        f * f / (2.0 * km),
        2e-2,
    );
}

/// A scene with only linear contacts: the scene's capillary and bond
/// shares are zero and its parts are linear's two; `budget.share` says 0
/// for a part no model has.
#[test]
fn a_linear_only_scene_has_no_capillary_or_bond_share() {
    let s = session();
    run(
        &s,
        &(disc_box(
            2,
            200,
            (0.01, 0.015),
            0.0,
            "linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.2",
        ) + "model budget on\nmodel cycle 1500\n"),
    );
    assert_eq!(eval_f64(&s, "budget.share(\"capillary\")"), 0.0);
    assert_eq!(eval_f64(&s, "budget.share(\"bond\")"), 0.0);
    let elastic = eval_f64(&s, "budget.share(\"elastic\")");
    assert!(
        elastic > 0.5 && elastic <= 1.0 + 1e-12,
        "elastic share {elastic}"
    );
    assert_eq!(
        eval_f64(&s, "budget.get().shares.keys().len()"),
        2.0,
        "elastic and dashpot only"
    );
}

/// Switching the budget on (with the profile) changes no bit of the run:
/// positions, velocities, spins and contact forces (the contacts' energy
/// slots differ: the budget tracks energies).
#[test]
fn budget_leaves_the_results_bit_identical() {
    let hash = |s: &rpfc::script::Session| {
        let w = s.world();
        let b = w.balls();
        let mut v: Vec<u64> = b
            .pos
            .iter()
            .chain(&b.vel)
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .chain(b.spin.iter().map(|x| x.to_bits()))
            .collect();
        v.extend(
            w.contacts()
                .list
                .iter()
                .flat_map(|c| [c.id, c.fn_.to_bits(), c.fs.to_bits(), c.moment.to_bits()]),
        );
        v
    };
    let on = mixed_sample(true, 200);
    cmd(&on, "model profile on");
    cmd(&on, "model cycle 100");
    let off = mixed_sample(false, 300);
    assert!(on.world().budget().on() && !off.world().budget().on());
    assert!(hash(&on) == hash(&off), "a run with the budget on differs");
    assert!(on
        .world()
        .profile_rows()
        .iter()
        .any(|r| r.name == "force and energy budget" && r.calls == 100));
}

/// `list` prints the window, `list range` a snapshot of the selected
/// contacts, `export` the CSV; before any cycle, and for a wrong word, the
/// command and `budget.get()` say what they expected; `on` starts a new
/// window.
#[test]
fn budget_commands_list_export_and_refuse_bad_input() {
    let s = session();
    run(
        &s,
        &disc_box(
            1,
            100,
            (0.01, 0.015),
            0.0,
            "linear property kn 1e6 ks 1e6 fric 0.5",
        ),
    );
    assert_has(
        &cmd_err(&s, "model budget list"),
        &["model budget", "no cycles", "model budget on"],
    );
    assert_has(
        &cmd_err(&s, "model budget maybe"),
        &["model budget", "maybe", "on"],
    );
    let e = s.eval("budget.get()").unwrap_err().to_string();
    assert_has(&e, &["budget.get", "no cycles"]);
    cmd(&s, "model budget on");
    cmd(&s, "model cycle 500");
    let t = cmd(&s, "model budget list");
    assert_has(
        &t,
        &[
            "over 500 cycles",
            "model linear",
            "elastic",
            "dashpot",
            "balance error",
        ],
    );
    let snap = cmd(&s, "model budget list range contact type 'ball-facet'");
    assert_has(&snap, &["snapshot", "model linear"]);
    assert!(!snap.contains("balance"), "{snap}");
    let dir = temp_dir("budget_export");
    let f = dir.join("b.csv");
    cmd(&s, &format!("model budget export '{}'", f.display()));
    let csv = std::fs::read_to_string(&f).unwrap();
    assert!(csv.starts_with("model,part,quantity,value\n"), "{csv}");
    assert!(csv.contains("linear,elastic,share,"), "{csv}");
    cmd(&s, "model budget on");
    cmd(&s, "model cycle 10");
    assert_eq!(eval_f64(&s, "budget.get().cycles"), 10.0, "a new window");
}

/// Advice from the budget: dashpots with dp_nratio 1e-5 carry next to
/// none of linear's force; `model advise` names the part, its share (the
/// budget's, to the printed digits) and that no registered model lacks
/// only it; without the budget it says nothing of parts.
#[test]
fn advice_names_a_force_part_that_carries_next_to_nothing() {
    let s = session();
    run(
        &s,
        &(disc_box(
            4,
            200,
            (0.01, 0.015),
            0.7,
            "linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 1e-5",
        ) + "model cycle 1000\n"),
    );
    assert!(!cmd(&s, "model advise").contains("dashpot part"));
    cmd(&s, "model budget on");
    cmd(&s, "model cycle 500");
    let share = {
        let w = s.world();
        let r = w.budget_report();
        let m = &r.models[0];
        m.parts[1].1.force_sum / m.force_sum
    };
    assert!(share > 0.0 && share < 1e-3, "dashpot share {share:e}");
    let a = cmd(&s, "model advise");
    assert_has(
        &a,
        &[
            "[force-part]",
            "the dashpot part carries",
            &format!("{share:.2e}"),
            "model linear",
            "a model without the dashpot part",
        ],
    );
    // The same suggestions in rhai.
    let n = eval_f64(&s, "mech.advice().len()") as usize;
    assert_eq!(n, a.lines().count());
    assert_eq!(
        eval_f64(&s, "mech.advice().filter(|x| x.topic == \"force-part\" && x.text.contains(\"dashpot\")).len()"),
        1.0
    );
}
