//! Regression tests for bugs found in review (each failed before its fix).

mod common;
use common::{eval_f64, run, session, temp_dir};

/// Events are handed over by contact id before later callbacks run: a
/// callback at point 50 that deletes a ball on the activation step must not
/// make the event loop read a stale index (it panicked before).
#[test]
fn event_callbacks_survive_contact_deletion() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e5\n\
         ball create id 1 radius 0.1 position (-0.3,0)\n\
         ball create id 2 radius 0.1 position (0.3,0)\n\
         ball attribute density 1000\n\
         ball attribute velocity-x 1 range id 1\n\
         ball attribute velocity-x -1 range id 2\n\
         model mechanical timestep fix 1e-4\n\
         let n = 0;\n\
         fn on_act(c) { n += 1; }\n\
         fn cleanup() { if n > 0 && ball.num() == 2 { command(\"ball delete range id 2\"); } }\n\
         fish callback add @on_act event contact_activated\n\
         fish callback add @cleanup 50.0\n\
         model cycle 3000",
    );
    assert_eq!(eval_f64(&s, "n"), 1.0);
    assert_eq!(eval_f64(&s, "ball.num()"), 1.0);
}

/// `model solve` right after creating overlapping balls (no gravity) must
/// cycle until the contacts relax, not stop at once because no force stage
/// had run yet (ratios were 0 before the first force stage).
#[test]
fn solve_right_after_creation_relaxes() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e5 dp_nratio 0.5\n\
         ball create id 1 radius 0.1 position (0,0)\n\
         ball create id 2 radius 0.1 position (0.15,0)\n\
         ball attribute density 1000 damp 0.7\n\
         model solve ratio-average 1e-3",
    );
    let w = s.world();
    assert!(w.step() > 10, "stopped after {} cycles", w.step());
    let d = (w.balls().pos[1] - w.balls().pos[0]).length();
    assert!(d > 0.19, "overlap not relaxed: distance {d}");
}

/// Ball surface properties (NaN where unset) and vec globals survive
/// save/restore (NaN used to be written as null and refused on restore).
#[test]
fn surface_properties_and_vec_globals_round_trip() {
    let dir = temp_dir("regress");
    let file = dir.join("m.p2sav");
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             ball create id 1 radius 0.1 position (0,0)\n\
             ball create id 2 radius 0.1 position (0.5,0)\n\
             ball property 'kn' 1e6 range id 1\n\
             let p = vec(1.5, -2.0);\n\
             model save '{}'",
            file.display()
        ),
    );
    let t = session();
    run(&t, &format!("model restore '{}'", file.display()));
    let w = t.world();
    assert_eq!(w.balls().prop("kn", 0), Some(1e6));
    assert_eq!(w.balls().prop("kn", 1), None);
    drop(w);
    assert_eq!(eval_f64(&t, "p.x"), 1.5);
    assert_eq!(eval_f64(&t, "p.y"), -2.0);
}

/// `history export` pairs values by step: a history created later has
/// blanks before its first sample, and the earlier one keeps its own values.
#[test]
fn history_export_joins_on_steps() {
    let dir = temp_dir("regress");
    let file = dir.join("h.csv");
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             ball create id 1 radius 0.1 position (0,0)\n\
             ball attribute density 1000 velocity-x 1\n\
             model mechanical timestep fix 0.01\n\
             history interval 1\n\
             model history name 'a' mechanical cycles-total\n\
             model cycle 3\n\
             model history name 'b' mechanical cycles-total\n\
             model cycle 2\n\
             history export 'a' 'b' file '{}'",
            file.display()
        ),
    );
    let text = std::fs::read_to_string(&file).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[0][3], "", "b has no sample at step 1");
    for r in &rows {
        let step: f64 = r[0].parse().unwrap();
        assert_eq!(r[2].parse::<f64>().unwrap(), step, "a at step {step}");
        if step >= 4.0 {
            assert_eq!(r[3].parse::<f64>().unwrap(), step, "b at step {step}");
        }
    }
}

/// `ball generate`/`ball distribute` refuse a box outside the domain
/// (balls were created outside it before).
#[test]
fn generation_box_must_be_inside_the_domain() {
    let s = session();
    run(&s, "model domain extent -5 5");
    for cmd in [
        "ball generate number 3 radius 0.1 box 90 110 -1 1",
        "ball distribute porosity 0.5 radius 0.1 0.2 box -6 0 -1 1",
    ] {
        let e = s.command(cmd).unwrap_err();
        assert!(e.expected.contains("inside the model domain"), "{e}");
    }
    assert_eq!(s.world().balls().len(), 0);
}

/// Range elements that cannot apply are refused, not silently matched.
#[test]
fn inapplicable_range_elements_are_refused() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\nball create id 1 radius 0.1 position (0,0)\nwall create vertices -1 -1 1 -1",
    );
    let h = s.world().state_hash();
    for (cmd, word) in [
        ("ball delete range contact type 'ball-ball'", "contact type"),
        ("wall delete range radius 0 1", "radius"),
        ("contact cmat add model linear range id 1 5", "id"),
        ("contact list range radius 0 1", "radius"),
    ] {
        let e = s.command(cmd).unwrap_err();
        assert_eq!(e.word, word, "{cmd}: {e}");
    }
    assert_eq!(s.world().state_hash(), h);
    assert_eq!(s.world().balls().len(), 1);
    assert!(s.world().cmat().entries.is_empty());
}

/// The kinematic timestep limit solves v·t + a·t²/2 = 0.1·r without
/// cancellation: a fast ball with a tiny acceleration gets t ≈ 0.1·r/v, not 0
/// (the naive root (−v + √(v² + 2as))/a gave 0 and stalled the model).
#[test]
fn kinematic_limit_without_cancellation() {
    let s = session();
    run(
        &s,
        "model domain extent -10 10\n\
         model gravity 0 -1e-20\n\
         ball create id 1 radius 0.1 position (0,0)\n\
         ball attribute density 1000 velocity-x 1\n\
         model cycle 1",
    );
    let dt = s.world().dt();
    assert!(((dt - 0.01) / 0.01).abs() < 1e-12, "dt = {dt}");
}

/// A callback that calls `model cycle` (or `model solve`) would cycle
/// within a cycle (and drop the running command's rollback checkpoint);
/// `model new` and `model restore` would replace the model being cycled.
/// Each is refused with a message naming the command, and the outer
/// command stops with that error after the cycles it completed.
#[test]
fn cycling_from_a_callback_is_refused() {
    for inner in [
        "model cycle 1",
        "model solve ratio 1e-3",
        "model new",
        "model restore 'nothing.p2sav'",
    ] {
        let s = session();
        run(
            &s,
            &format!(
                "model domain extent -1 1
ball create id 1 radius 0.1 position (0,0)
ball attribute density 1000
model gravity 0 -9.81
model mechanical timestep fix 1e-4
fn again() {{ if mech.step == 5 {{ command(\"{inner}\"); }} }}
fish callback add @again 45.0"
            ),
        );
        let e = s.command("model cycle 10").unwrap_err().to_string();
        assert!(
            e.contains("@again")
                && e.contains(
                    "refused inside a callback or fish function while the model is cycling"
                ),
            "{inner}: {e}"
        );
        assert_eq!(eval_f64(&s, "mech.step"), 5.0, "{inner}");
        // The session cycles normally afterwards.
        run(&s, "fish callback remove @again\nmodel cycle 3");
        assert_eq!(eval_f64(&s, "mech.step"), 8.0, "{inner}");
    }
}
