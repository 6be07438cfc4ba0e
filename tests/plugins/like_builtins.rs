//! Plugin models work like built-in ones: the Rust (`rlinear`) and C
//! (`clinear`) examples are step for step bit-identical to the built-in
//! `linear`; plugin contacts have `program list plugins`, `help`, contact
//! properties, inheritance, histories and energies as built-in ones do;
//! `help program load` describes the command; plugin events reach rhai
//! callbacks.

use crate::common::{assert_has, cmd, cmd_err, eval_f64, rel, run, session};
use crate::support::{ball_bits, bb_contact, canon, faulty_scene, libs, load_line, model_of, prop};
use rpfc::math::Vec2;
use rpfc::script::Session;

// ---------------------------------------------------------------------------
// Both authoring routes against the built-in linear model
// ---------------------------------------------------------------------------

/// Two discs (radius 0.1, density 1000) colliding obliquely: ball 1 at
/// (−0.105, 0) moving +x at 1 m/s, ball 2 at (0.105, 0.03) moving −x at
/// 1 m/s, kn 1e6, ks 5e5, fric 0.1 (so the contact slides), with `ts` the
/// timestep setting.
fn collision(load: &str, model: &str, ts: &str) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "{load}
model new
model domain extent -1 1
model mechanical timestep {ts}
contact cmat default model {model} property kn 1e6 ks 5e5 fric 0.1
ball create id 1 radius 0.1 position (-0.105,0)
ball create id 2 radius 0.1 position (0.105,0.03)
ball attribute density 1000
ball attribute velocity-x 1 range id 1
ball attribute velocity-x -1 range id 2"
        ),
    );
    s
}

/// The Rust (`rlinear`) and the C (`clinear`) example are PFC's `linear`
/// without dashpots (reference §6.1: Fn = kn·overlap, Fs −= c·ks·Δδs with
/// the first-step fraction c, |Fs| ≤ fric·Fn). A two-disc collision with
/// each gives, step by step, bit-identical ball positions, velocities,
/// spins, timesteps and contact forces to the built-in `linear` with the
/// same kn, ks, fric, with a fixed (1e-4 s, the whole collision resolved)
/// and with the automatic timestep (the models report the same stiffness).
/// The collision must rebound (elastic normal law) and slide (fric 0.1).
#[test]
fn rust_and_c_examples_match_builtin_linear() {
    let l = libs();
    let (lr, lc) = (load_line(&l.rlinear), load_line(&l.clinear));
    for (ts, steps) in [("fix 1e-4", 250), ("automatic", 60)] {
        let sims = [
            collision("", "linear", ts),
            collision(&lr, "rlinear", ts),
            collision(&lc, "clinear", ts),
        ];
        let (mut active_steps, mut slip_steps, mut fn_max) = (0, 0, 0.0f64);
        for k in 0..steps {
            for s in &sims {
                cmd(s, "model cycle 1");
            }
            let w0 = sims[0].world();
            for (s, name) in sims[1..].iter().zip(["rlinear", "clinear"]) {
                let w = s.world();
                let tag = format!("{name}, timestep {ts}, step {k}");
                assert_eq!(w.dt().to_bits(), w0.dt().to_bits(), "{tag}: dt");
                assert_eq!(ball_bits(&w), ball_bits(&w0), "{tag}: balls");
                assert_eq!(w.contacts().len(), w0.contacts().len(), "{tag}");
                for (c, c0) in w.contacts().list.iter().zip(&w0.contacts().list) {
                    assert_eq!(model_of(&w, 0), name);
                    assert_eq!(c.active, c0.active, "{tag}: active");
                    assert_eq!(c.fn_.to_bits(), c0.fn_.to_bits(), "{tag}: Fn");
                    assert_eq!(c.fs.to_bits(), c0.fs.to_bits(), "{tag}: Fs");
                    assert_eq!(c.force().x.to_bits(), c0.force().x.to_bits(), "{tag}");
                    assert_eq!(c.force().y.to_bits(), c0.force().y.to_bits(), "{tag}");
                }
            }
            if let Some(c) = w0.contacts().list.first() {
                if c.active {
                    active_steps += 1;
                    fn_max = fn_max.max(c.fn_);
                    if c.fn_ > 0.0 && rel(c.fs.abs(), 0.1 * c.fn_) < 1e-12 {
                        slip_steps += 1;
                    }
                }
            }
        }
        let w = sims[0].world();
        let (v1, v2) = (w.balls().vel[0], w.balls().vel[1]);
        eprintln!(
            "linear/rlinear/clinear, timestep {ts}: {steps} steps identical; {active_steps} in contact, \
             {slip_steps} sliding, max Fn {fn_max:.4e} N; final vx {:.6} / {:.6} m/s",
            v1.x, v2.x
        );
        // The fixed step resolves the collision (sliding included); the
        // automatic one takes a few steps of it.
        if ts.starts_with("fix") {
            assert!(
                active_steps > 100 && slip_steps >= 1,
                "collision not resolved"
            );
        } else {
            assert!(active_steps >= 2, "no contact");
        }
        assert!(v1.x < 0.0 && v2.x > 0.0, "the discs must rebound");
        assert!(
            w.contacts().list.first().is_none_or(|c| !c.active),
            "separated at the end"
        );
    }
}

/// `program list plugins` names both examples with their files and models;
/// `help rlinear`/`help clinear` print the law and the property table;
/// `contact property kn 2e6` and `c.prop("kn")` work on a plugin contact
/// (Fn = kn·overlap afterwards), read-only `rl_force` is (Fn, Fs) and is
/// refused to `contact property`; kn is inherited in series from `ball
/// property 'kn'` (k1k2/(k1+k2) = 1e6·3e6/4e6 = 7.5e5) and fric as the
/// minimum; a `contact history force-normal` of a plugin contact records
/// the contact's Fn of every step.
#[test]
fn plugin_contacts_work_like_builtin_ones() {
    let l = libs();
    let s = session();
    let out1 = cmd(&s, &load_line(&l.rlinear));
    assert_has(
        &out1,
        &["loaded plugin rlinear-example", "(models: rlinear)"],
    );
    // `contactmodel` is accepted for `contactmodelmechanical`.
    let out2 = cmd(
        &s,
        &format!("program load contactmodel '{}'", l.clinear.display()),
    );
    assert_has(
        &out2,
        &["loaded plugin clinear-example", "(models: clinear)"],
    );
    let list = cmd(&s, "program list plugins");
    assert_eq!(
        list,
        format!(
            "rlinear-example: {} (models: rlinear)\nclinear-example: {} (models: clinear)",
            canon(&l.rlinear),
            canon(&l.clinear)
        )
    );
    for (m, force) in [("rlinear", "rl_force"), ("clinear", "cl_force")] {
        let h = cmd(&s, &format!("help {m}"));
        assert_has(
            &h,
            &[
                &format!("{m}: linear spring with Coulomb friction"),
                "properties:",
                "  kn           real (inheritable): normal stiffness [force/length]",
                "  ks           real (inheritable): shear stiffness [force/length]",
                "  fric         real (inheritable): friction coefficient",
                &format!("  {force:<12} vector (read-only): contact force"),
            ],
        );
    }

    for (m, force) in [("rlinear", "rl_force"), ("clinear", "cl_force")] {
        // Two fixed discs overlapping by 1e-3, sheared by ball 2's spin.
        run(
            &s,
            &format!(
                "model new
model domain extent -1 1
model mechanical timestep fix 1e-3
history interval 1
contact cmat default model {m} property fric 0.3
ball create id 1 radius 0.1 position (-0.1,0)
ball create id 2 radius 0.1 position (0.099,0)
ball attribute density 1000
ball property 'kn' 1e6 'ks' 2e6 'fric' 0.5 range id 1
ball property 'kn' 3e6 'ks' 2e6 'fric' 0.4 range id 2
ball fix velocity spin
ball attribute spin 0.01 range id 2
model clean"
            ),
        );
        // Inheritance: series kn, ks; fric given in the CMAT wins.
        let c_kn = eval_f64(&s, "contact.list()[0].prop(\"kn\")");
        assert!(rel(c_kn, 7.5e5) <= 1e-15, "{m}: inherited kn {c_kn}");
        assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"ks\")"), 1e6) <= 1e-15);
        assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"fric\")"), 0.3);
        assert_eq!(model_of(&s.world(), 0), m);
        let cid = s.world().contacts().list[0].id;
        cmd(
            &s,
            &format!("contact history name 'fn' force-normal id {cid}"),
        );
        let mut fns = Vec::new();
        for k in 0..6 {
            if k == 3 {
                // contact property on the plugin contact, read back by c.prop.
                let out = cmd(&s, "contact property kn 2e6");
                assert_eq!(out, "1 contacts changed");
                assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"kn\")"), 2e6);
            }
            cmd(&s, "model cycle 1");
            let w = s.world();
            let c = &w.contacts().list[0];
            let kn = if k >= 3 { 2e6 } else { 7.5e5 };
            // Fn = kn·overlap (overlap 1e-3 from positions: 1e-9).
            assert!(rel(c.fn_, kn * 1e-3) <= 1e-9, "{m} step {k}: Fn {}", c.fn_);
            fns.push(c.fn_);
            drop(w);
            let f: Vec2 = s
                .eval(&format!("contact.list()[0].prop(\"{force}\")"))
                .unwrap()
                .cast();
            let w = s.world();
            let c = &w.contacts().list[0];
            assert_eq!((f.x, f.y), (c.fn_, c.fs), "{m}: {force} is (Fn, Fs)");
        }
        {
            let w = s.world();
            assert_ne!(w.contacts().list[0].fs, 0.0, "{m}: sheared");
        }
        let e = cmd_err(&s, &format!("contact property {force} (1,1)"));
        assert_has(&e, &[force, "read-only"]);
        let hist: Vec<f64> = {
            let w = s.world();
            let h = &w.histories().list[w.histories().find("fn").unwrap()];
            assert_eq!(h.steps, (1..=6).collect::<Vec<u64>>());
            h.values.clone()
        };
        assert_eq!(hist, fns, "{m}: history of the contact's Fn");
        // Energies through the plugin: estrain = Fn²/(2kn) + Fs²/(2ks).
        let (fnn, fss) = {
            let w = s.world();
            (w.contacts().list[0].fn_, w.contacts().list[0].fs)
        };
        let es = eval_f64(&s, "contact.list()[0].energy(\"estrain\")");
        let want = fnn * fnn / (2.0 * 2e6) + fss * fss / (2.0 * 1e6);
        assert!(rel(es, want) <= 1e-12, "{m}: estrain {es:e} vs {want:e}");
        assert_eq!(eval_f64(&s, "contact.list()[0].energy(\"eslip\")"), 0.0);
        eprintln!("{m}: inherited kn 7.5e5, Fn history {fns:?}, estrain {es:e} J");
    }
}

// ---------------------------------------------------------------------------
// Help and events
// ---------------------------------------------------------------------------

/// `help program load` describes the command as it works now.
#[test]
fn help_describes_program_load_as_available() {
    let s = session();
    let h = cmd(&s, "help program load");
    assert_has(&h, &["program load contactmodelmechanical 'path'"]);
    assert!(
        !h.contains("Not available"),
        "help program load still says plugins are not available:\n{h}"
    );
}

/// Plugin events reach rhai callbacks (issue: plugins, item 1): the custom
/// event `overlap_exceeded` of `faulty_event` (bit CUSTOM0 << 0) calls the
/// registered function once, with the contact; `slip_change` raised by the
/// Rust example during an oblique collision calls its callback with the
/// PFC value 0 (slip starts) as often as the built-in `linear` does.
#[test]
fn plugin_events_reach_callbacks() {
    let s = faulty_scene("faulty_event");
    run(
        &s,
        "let hits = 0;
let who = -1;
fn on_exceeded(c) { hits += 1; who = c.id; }
fish callback add @on_exceeded event overlap_exceeded
model cycle 300",
    );
    assert_eq!(eval_f64(&s, "hits"), 1.0);
    let id = s
        .world()
        .contacts()
        .list
        .iter()
        .map(|c| c.id)
        .max()
        .unwrap_or(0);
    assert_eq!(eval_f64(&s, "who"), id as f64);

    let count = |model: &str, load: &str| {
        let s = collision(load, model, "fix 1e-4");
        run(
            &s,
            "let starts = 0;
fn on_slip(c, v) { if v == 0 { starts += 1; } }
fish callback add @on_slip event slip_change
model cycle 250",
        );
        eval_f64(&s, "starts")
    };
    let builtin = count("linear", "");
    let plugin = count("rlinear", &load_line(&libs().rlinear));
    assert!(builtin >= 1.0, "the collision should slide");
    assert_eq!(plugin, builtin);
}

/// `contact method bond gap g` on a plugin model passes each contact's own
/// gap (`method_gap`, appended to the ABI's model descriptor): of two
/// contacts 1e-4 and 5e-4 apart, `bond gap 2e-4` bonds only the nearer,
/// which records its gap; without the gap both would see 0 and bond.
#[test]
fn plugin_methods_receive_the_contact_gap() {
    let s = session();
    run(
        &s,
        &format!(
            "{}
model new
model domain extent -1 1
contact cmat default model faulty_glue property kn 1e6 proximity 1e-3
ball create id 1 radius 0.01 position (0,0)
ball create id 2 radius 0.01 position (0.0201,0)
ball create id 3 radius 0.01 position (-0.0205,0)
ball attribute density 1000
ball fix velocity spin
model cycle 1
contact method bond gap 2e-4",
            load_line(&libs().faulty)
        ),
    );
    let w = s.world();
    let near = bb_contact(&w, 1, 2).expect("contact 1-2");
    let far = bb_contact(&w, 1, 3).expect("contact 1-3");
    assert_eq!(prop(&w, near, "fg_state"), 1.0);
    assert!(
        (prop(&w, near, "fg_gap") - 1e-4).abs() < 1e-12,
        "{}",
        prop(&w, near, "fg_gap")
    );
    assert_eq!(prop(&w, far, "fg_state"), 0.0);
    drop(w);
    // Bonded, the near pair pulled apart carries tension: −kn·gap.
    run(
        &s,
        "ball attribute position-x 0.0203 range id 2\nmodel cycle 1",
    );
    let w = s.world();
    let c = bb_contact(&w, 1, 2).expect("bonded contact kept");
    assert!(
        (w.contacts().list[c].fn_ + 1e6 * 3e-4).abs() < 1e-6,
        "fn {}",
        w.contacts().list[c].fn_
    );
}

/// A plugin that declares no force parts (the C example) counts in the
/// force budget as one part, `total`, which is its whole force: the
/// two-disc collision's budget has it, with the largest force the
/// collision reached and no other part.
#[test]
fn a_plugin_without_force_parts_reports_its_total_in_the_budget() {
    let s = collision(&load_line(&libs().clinear), "clinear", "fix 1e-4");
    cmd(&s, "model budget on");
    let mut fn_max = 0.0f64;
    for _ in 0..250 {
        cmd(&s, "model cycle 1");
        let w = s.world();
        for c in w.contacts().list.iter().filter(|c| c.active) {
            fn_max = fn_max.max(c.fn_.hypot(c.fs));
        }
    }
    let w = s.world();
    let r = w.budget_report();
    let m = r
        .models
        .iter()
        .find(|m| m.name == "clinear")
        .expect("clinear in the budget");
    assert_eq!(m.parts.len(), 1);
    assert_eq!(m.parts[0].0, "total");
    assert!(fn_max > 0.0);
    assert_eq!(m.parts[0].1.force_max, fn_max);
    assert_eq!(m.closure, 0.0);
    assert_eq!(r.share("total"), 1.0);
}
