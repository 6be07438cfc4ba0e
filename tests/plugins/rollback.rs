//! Faulty plugins (`plugins/tests/faulty`) and the rollback of a failing
//! cycle: a failing plugin call (a panic, a NaN, an error, a NaN timestep
//! stiffness) stops `model cycle` with a report naming the contact, the
//! model, the plugin and its file, and leaves the model at the end of the
//! last completed cycle, bit-identical to a run cycle by cycle: restored
//! from the cycle's checkpoint or replayed from the last one
//! (`REPLAY_WINDOW`), with spatial searches, callbacks, `destroy`
//! conditions, rotating walls, the timestep stage and the parallel force
//! stage (1 and 2 threads). A plugin failing again during the replay, and
//! a rollback that cannot be exact, are reported, saying why; a refused
//! property leaves the row as it was.

use crate::common::{assert_has, cmd, cmd_err, eval_f64, pool, run, session, temp_dir};
use crate::support::{
    assert_same_state, bb_contact, canon, faulty_scene, faulty_scene_at, libs, load_line,
    packing_box,
};
use rpfc::model::World;
use rpfc::script::Session;

/// A failing plugin call (issue: plugins, item 5; `run_cycles`): with
/// `faulty_panic` (panic caught by the shim), `faulty_nan` (Fn = NaN, no
/// error code) and `faulty_error` (the plugin's error), `model cycle 1000`
/// returns an error naming the contact id, the model, the plugin and its
/// file, and what happened; the model is at the end of the last completed
/// cycle: bit-identical (step, time, dt, balls, contact rows and forces,
/// state hash) to a copy of the world taken before the failing cycle when
/// running cycle by cycle. The session stays usable: other commands work,
/// `model cycle` again gives the same error and the same state, and after
/// `contact property trigger 1` the cycle goes on. `prop_changed`'s
/// refusal: `contact property kn 1e13` is an error with the plugin's
/// message and leaves the row as it was (so does the CMAT).
#[test]
fn faulty_plugins_stop_the_cycle_and_roll_back() {
    let lib = canon(&libs().faulty);
    for (model, what) in [
        (
            "faulty_panic",
            "panicked (error 2): panic: deliberate panic at contact",
        ),
        ("faulty_nan", "returned a non-finite force (fn NaN"),
        (
            "faulty_error",
            "refused a value (error 1): deliberate error at contact",
        ),
    ] {
        // Cycle by cycle: the last good state.
        let a = faulty_scene(model);
        let mut last_good = a.world().clone();
        let mut failed_at = None;
        for k in 1..=100u64 {
            if let Err(e) = a.command("model cycle 1") {
                failed_at = Some((k, e.to_string()));
                break;
            }
            last_good = a.world().clone();
        }
        let (k, e1) = failed_at.unwrap_or_else(|| panic!("{model}: never failed"));
        assert!(
            k > 5,
            "{model}: failed at cycle {k}, expected after some cycles"
        );
        assert_eq!(last_good.step(), k - 1);
        assert_same_state(&a.world(), &last_good, &format!("{model}, cycle by cycle"));
        let cid = bb_contact(&last_good, 1, 2)
            .map(|i| last_good.contacts().list[i].id)
            .unwrap();

        // In one command.
        let b = faulty_scene(model);
        let e = cmd_err(&b, "model cycle 1000");
        let head = format!("contact {cid} (model {model} of plugin faulty ({lib})): {what}");
        assert_has(
            &e,
            &[
                &head,
                &format!(
                    "the cycle was stopped and the model is at the end of the last completed cycle (step {})",
                    k - 1
                ),
            ],
        );
        if model != "faulty_nan" {
            assert_has(
                &e,
                &[&format!("at contact {cid}: overlap"), "> trigger 5e-5"],
            );
        }
        assert_eq!(e, e1, "{model}: the same report cycle by cycle");
        eprintln!("{model}: {e}");
        assert_same_state(
            &b.world(),
            &last_good,
            &format!("{model}, model cycle 1000"),
        );

        // The session stays usable.
        assert_has(&cmd(&b, "model list"), &[&format!("step: {}", k - 1)]);
        assert_eq!(eval_f64(&b, "ball.num()"), 3.0);
        assert_eq!(cmd_err(&b, "model cycle 1000"), e, "{model}: again");
        assert_same_state(&b.world(), &last_good, &format!("{model}, again"));

        // prop_changed refuses kn > 1e12; the row stays as it was.
        let i = bb_contact(&b.world(), 1, 2).unwrap();
        let row0 = b.world().contacts().row(i).to_vec();
        let e = cmd_err(&b, "contact property kn 1e13");
        assert_has(
            &e,
            &["kn refused: kn = 1e13 is refused by the faulty plugin: kn must be at most 1e12"],
        );
        assert_eq!(
            b.world().contacts().row(i),
            &row0[..],
            "{model}: row unchanged"
        );
        let e = cmd_err(
            &b,
            &format!("contact cmat default model {model} property kn 2e12"),
        );
        assert_has(&e, &["kn must be at most 1e12"]);
        assert_same_state(&b.world(), &last_good, &format!("{model}, after refusals"));

        // Recovery: a higher trigger and the cycle goes on.
        cmd(&b, "contact property trigger 1");
        cmd(&b, "model cycle 10");
        assert_eq!(b.world().step(), k + 9);
        let i = bb_contact(&b.world(), 1, 2).unwrap();
        assert!(b.world().contacts().list[i].fn_ > 0.0);
    }
}

/// A failing plugin in the parallel force stage (> 4096 contacts, rayon
/// pools of 1 and 2 threads): `faulty_error` with a trigger below the
/// overlaps `ball distribute` leaves fails at many contacts of the first
/// cycle; the report names the same contact (the lowest index, `stage_forces`)
/// whatever the thread count, and the model is back at its state before
/// the cycle (state hash, step 0).
#[test]
fn a_failure_in_the_parallel_force_stage_is_reported_and_rolled_back() {
    let lib = load_line(&libs().faulty);
    let go = |n: usize| {
        pool(n).install(|| {
            let s = session();
            run(
                &s,
                &(packing_box(
                    &lib,
                    "contact cmat default model faulty_error property kn 1e6 trigger 1e-6",
                ) + "\nmodel clean"),
            );
            let (h0, n_contacts, n_over) = {
                let w = s.world();
                let over = w.contacts().list.iter().filter(|c| c.gap < -1e-6).count();
                (w.state_hash(), w.contacts().len(), over)
            };
            let e = cmd_err(&s, "model cycle 10");
            let w = s.world();
            assert_eq!(
                (w.step(), w.state_hash()),
                (0, h0),
                "{n} threads: not rolled back"
            );
            (e, n_contacts, n_over)
        })
    };
    let (e1, n, over) = go(1);
    assert!(
        n > 4096 && over > 1,
        "{n} contacts, {over} beyond the trigger"
    );
    assert_has(
        &e1,
        &[
            "model faulty_error of plugin faulty",
            "deliberate error at contact",
            "(step 0)",
        ],
    );
    let (e2, _, _) = go(2);
    assert_eq!(e2, e1, "the report depends on the thread count");
    eprintln!("parallel failure ({n} contacts, {over} beyond the trigger): {e1}");
}

// ---------------------------------------------------------------------------
// Regressions from review
// ---------------------------------------------------------------------------

/// A checkpoint belongs to one cycle: after a plugin failure and later
/// plugin-free cycles, a blow-up of a built-in contact must not rewind the
/// model to the old checkpoint (it used to go back to step 12).
#[test]
fn a_stale_checkpoint_is_never_restored() {
    let s = faulty_scene("faulty_error");
    cmd_err(&s, "model cycle 100");
    let failed_at = s.world().step();
    cmd(&s, "contact cmat default model linear property kn 1e6");
    cmd(&s, "contact model linear");
    cmd(&s, "model cycle 5");
    let step = s.world().step();
    assert_eq!(step, failed_at + 5);
    // Whatever fails next, the old checkpoint is not the current cycle's:
    // it must not be restored.
    let mut w = s.world();
    assert!(!w.has_checkpoint());
    assert!(!w.restore_checkpoint());
    assert_eq!(w.step(), step);
}

/// A callback that deletes a ball in the failing cycle: the rollback cannot
/// be exact, so it is not attempted and the message says why; the model
/// stays consistent (listing contacts, saving and restoring work).
#[test]
fn a_rollback_after_a_callback_deleted_bodies_is_refused_cleanly() {
    let s = faulty_scene("faulty_error");
    run(
        &s,
        "fn drop_three() { if mech.step == 5 { command(\"ball delete range id 3\"); } }
fish callback add @drop_three 35.0",
    );
    // Trigger after the deletion.
    cmd(&s, "contact property trigger 1e-9");
    let e = cmd_err(&s, "model cycle 100");
    assert!(
        e.contains("could not be undone") || e.contains("last completed cycle"),
        "{e}"
    );
    cmd(&s, "contact list");
    let dir = temp_dir("stale-rollback");
    let f = dir.join("m.p2sav");
    cmd(&s, &format!("model save '{}'", f.display()));
    let t = session();
    cmd(&t, &load_line(&libs().faulty));
    cmd(&t, &format!("model restore '{}'", f.display()));
    assert_eq!(t.world().balls().len(), s.world().balls().len());
}

/// A wall rotating about a set centre: the centre is part of the checkpoint,
/// so a failed cycle followed by a successful rerun matches an uninterrupted
/// run bit for bit.
#[test]
fn rollback_restores_a_walls_rotation_centre() {
    let scene = |trigger: &str| {
        let s = faulty_scene("faulty_error");
        cmd(&s, "wall create id 7 vertices (0.5,0.5) (0.9,0.5)");
        cmd(
            &s,
            "wall attribute velocity (1,0) spin 0.5 rotation-center (0.7,0.5) range id 7",
        );
        cmd(&s, &format!("contact property trigger {trigger}"));
        s
    };
    let a = scene("5e-5");
    cmd_err(&a, "model cycle 100");
    cmd(&a, "contact property trigger 1");
    cmd(&a, "model cycle 20");
    let b = scene("5e-5");
    let n = a.world().step() - 20;
    cmd(&b, &format!("model cycle {n}"));
    cmd(&b, "contact property trigger 1");
    cmd(&b, "model cycle 20");
    let (wa, wb) = (a.world(), b.world());
    let w7 = |w: &World| {
        w.walls()
            .iter()
            .find(|x| x.id == 7)
            .map(|x| (x.rot_center, x.vertices.clone()))
    };
    assert_eq!(format!("{:?}", w7(&wa)), format!("{:?}", w7(&wb)));
    assert_eq!(wa.state_hash(), wb.state_hash());
}

/// The rollback when the failing cycle also ran a spatial search (a fast
/// ball crosses the Verlet skin every step, so contacts are merged in the
/// failing cycle): the contacts and rows copied before the merge come back.
#[test]
fn rollback_after_a_search_in_the_failing_cycle() {
    let a = faulty_scene("faulty_error");
    cmd(&a, "ball attribute velocity (100,0) range id 3");
    let mut last_good = a.world().clone();
    let mut failed = false;
    for _ in 0..100 {
        if a.command("model cycle 1").is_err() {
            failed = true;
            break;
        }
        last_good = a.world().clone();
    }
    assert!(failed, "the trigger should be reached");
    assert_same_state(&a.world(), &last_good, "search in the failing cycle");
    assert_eq!(a.world().state_hash(), last_good.state_hash());
}

/// A history's name, steps, and times and values as bits.
type HistoryBits = (String, Vec<u64>, Vec<u64>, Vec<u64>);

/// Histories as bits, for exact comparisons.
fn history_bits(w: &World) -> Vec<HistoryBits> {
    w.histories()
        .list
        .iter()
        .map(|h| {
            (
                h.name.clone(),
                h.steps.clone(),
                h.times.iter().map(|t| t.to_bits()).collect(),
                h.values.iter().map(|v| v.to_bits()).collect(),
            )
        })
        .collect()
}

/// Runs `model cycle 1` (with `calm 1` every `calm`-th time, as `model
/// cycle N calm C` calms) until it fails: the error, the cycle that failed
/// and a copy of the world before it.
fn cycle_by_cycle(s: &Session, calm: u64) -> (String, u64, World) {
    let mut last_good = s.world().clone();
    for k in 1..=5000u64 {
        let line = if k % calm == 0 {
            "model cycle 1 calm 1"
        } else {
            "model cycle 1"
        };
        match s.command(line) {
            Err(e) => return (e.to_string(), k, last_good),
            Ok(_) => last_good = s.world().clone(),
        }
    }
    panic!("the scene never failed");
}

/// A failure long after the run's first checkpoint (issue 5, item 2).
/// Without callbacks `model cycle` takes a checkpoint every
/// `REPLAY_WINDOW` cycles and, after a failure, restores it and replays the
/// cycles since: ball 2 starts 1.5 mm away, so the faulty contact fails
/// after several windows, with a replay of more than one cycle, calming
/// every 7 cycles and three histories sampled every 3 steps. The model,
/// the histories and the report equal those of a run cycle by cycle, and
/// the run goes on bit-identically afterwards.
#[test]
fn a_late_failure_is_replayed_to_the_last_completed_cycle() {
    let window = rpfc::model::checkpoint::REPLAY_WINDOW;
    let scene = || {
        let s = faulty_scene_at("faulty_error", "model domain extent -1 1", 0.20151);
        run(
            &s,
            "history interval 3
ball history position-x id 1
ball history velocity-y id 3
model history mechanical time-total",
        );
        s
    };
    let a = scene();
    let (e1, k, last_good) = cycle_by_cycle(&a, 7);
    assert!(
        k > 3 * window && (k - 1) % window > 1,
        "failed at cycle {k}: the test needs a failure after several windows, replaying more than one cycle"
    );
    let b = scene();
    let e = cmd_err(&b, "model cycle 5000 calm 7");
    assert_eq!(e, e1);
    assert_has(
        &e,
        &[&format!(
            "the model is at the end of the last completed cycle (step {})",
            k - 1
        )],
    );
    assert_same_state(&b.world(), &last_good, "replayed");
    assert_eq!(history_bits(&b.world()), history_bits(&last_good));
    assert!(
        last_good.histories().list[0].steps.len() as u64 >= (k - 1) / 3,
        "histories were sampled"
    );
    for s in [&a, &b] {
        cmd(s, "contact property trigger 1");
        cmd(s, "model cycle 30");
    }
    assert_same_state(&b.world(), &a.world(), "after the failure");
    assert_eq!(history_bits(&b.world()), history_bits(&a.world()));
}

/// A plugin that fails again while the cycles are being replayed
/// (`faulty_sticky` fails at every call after its first error): the report
/// says so and the model is at the checkpoint, the last multiple of
/// `REPLAY_WINDOW` cycles, equal to a run of that many cycles.
#[test]
fn a_plugin_failing_again_during_the_replay_is_reported() {
    let window = rpfc::model::checkpoint::REPLAY_WINDOW;
    let scene = || faulty_scene_at("faulty_sticky", "model domain extent -1 1", 0.20151);
    let a = scene();
    let e = cmd_err(&a, "model cycle 5000");
    let at = a.world().step();
    assert!(at > 0 && at % window == 0, "left at step {at}");
    assert_has(
        &e,
        &[
            "deliberate error at contact",
            &format!("(by replaying the cycles since step {at}), a cycle failed again"),
            "sticky error at contact",
            &format!("not reproducible, and the model is at step {at}"),
        ],
    );
    let b = scene();
    cmd(&b, &format!("model cycle {at}"));
    assert_same_state(&a.world(), &b.world(), "at the checkpoint");
}

/// With a `destroy` domain condition a cycle may delete balls, so each
/// cycle takes its own checkpoint: ball 3 leaves the domain (and is
/// deleted) a few cycles before the faulty contact fails, within the same
/// `REPLAY_WINDOW`, and the rollback is still exact.
#[test]
fn rollback_with_a_destroy_condition_is_exact() {
    let window = rpfc::model::checkpoint::REPLAY_WINDOW;
    let scene = || {
        let s = faulty_scene_at(
            "faulty_error",
            "model domain extent -1 1 condition destroy",
            0.20151,
        );
        cmd(
            &s,
            "ball attribute position (0.9,0.5) velocity (1.55,0) range id 3",
        );
        s
    };
    let a = scene();
    let mut deleted_at = None;
    let mut on = |w: &World, k: u64| {
        if w.balls().len() == 2 && deleted_at.is_none() {
            deleted_at = Some(k);
        }
    };
    let mut last_good = a.world().clone();
    let mut failed = None;
    for k in 1..=5000u64 {
        match a.command("model cycle 1") {
            Err(e) => {
                failed = Some((e.to_string(), k));
                break;
            }
            Ok(_) => {
                last_good = a.world().clone();
                on(&last_good, k);
            }
        }
    }
    let (e1, k) = failed.expect("the scene fails");
    let d = deleted_at.expect("ball 3 is deleted");
    assert!(
        d < k && d / window == (k - 1) / window,
        "deleted at cycle {d}, failed at {k}: the test needs both in one window"
    );
    let b = scene();
    let e = cmd_err(&b, "model cycle 5000");
    assert_eq!(e, e1);
    assert_has(&e, &[&format!("(step {})", k - 1)]);
    assert_same_state(&b.world(), &last_good, "destroy");
}

/// Callbacks that fire now and then (after the force stage, kicking the
/// free ball 3 and counting their calls) do not force a checkpoint before
/// every cycle, and a replay never runs them again: the cycle after one
/// takes a new checkpoint. The interval puts the last call after the last
/// multiple of `REPLAY_WINDOW` before the failure, so a replay from there
/// would miss or repeat it. The model and the call count equal those of a
/// run cycle by cycle.
#[test]
fn a_replay_never_runs_callbacks_again() {
    let window = rpfc::model::checkpoint::REPLAY_WINDOW;
    let base = || faulty_scene_at("faulty_error", "model domain extent -1 1", 0.20151);
    // Ball 3 does not touch balls 1 and 2: the failing cycle is the same
    // with and without the kicks.
    let (_, k, _) = cycle_by_cycle(&base(), u64::MAX);
    let every = (k - 1) / 2;
    assert!(
        2 * every > (k - 1) / window * window,
        "failed at {k}: the last call must fall after the last multiple of the window"
    );
    let scene = || {
        let s = base();
        run(
            &s,
            &format!(
                "let hits = 0;
fn kick() {{ hits += 1; command(\"ball attribute velocity-y 0.1 range id 3\"); }}
fish callback add @kick 45.0 interval {every}"
            ),
        );
        s
    };
    let a = scene();
    let (e1, k2, last_good) = cycle_by_cycle(&a, u64::MAX);
    assert_eq!(k2, k);
    assert_eq!(eval_f64(&a, "hits"), 2.0);
    let b = scene();
    let e = cmd_err(&b, "model cycle 5000");
    assert_eq!(e, e1);
    assert_eq!(
        eval_f64(&b, "hits"),
        2.0,
        "callbacks ran again or were lost"
    );
    assert_same_state(&b.world(), &last_good, "callbacks");
}

/// A callback due before the force stage of the failing cycle (point −1,
/// every `k` steps, `k` the failing cycle; it sets gravity to −100): the
/// checkpoint is taken before it, so the rollback replays no cycle under
/// the callback's gravity, and the result equals the run cycle by cycle.
/// A callback at point 35 that deletes ball 3 and creates ball 4 in the
/// failing cycle keeps the body count: the rollback sees the other ids
/// and is refused, saying why, instead of putting ball 3's state on ball 4.
#[test]
fn callbacks_before_the_force_stage_of_the_failing_cycle() {
    let base = || faulty_scene_at("faulty_error", "model domain extent -1 1", 0.20151);
    let (_, k, _) = cycle_by_cycle(&base(), u64::MAX);
    let scene = || {
        let s = base();
        run(
            &s,
            &format!(
                "fn grav() {{ command(\"model gravity 0 -100\"); }}
fish callback add @grav -1.0 interval {k}"
            ),
        );
        s
    };
    let a = scene();
    let (e1, k2, last_good) = cycle_by_cycle(&a, u64::MAX);
    let b = scene();
    let e = cmd_err(&b, "model cycle 5000");
    assert_eq!(e, e1);
    assert_has(&e, &[&format!("(step {})", k2 - 1)]);
    assert_same_state(&b.world(), &last_good, "gravity callback");

    let c = base();
    run(
        &c,
        &format!(
            "fn swap() {{ command(\"ball delete range id 3\"); command(\"ball create id 4 radius 0.05 position (-0.5,-0.5)\"); command(\"ball attribute density 1000 range id 4\"); }}
fish callback add @swap 35.0 interval {k}"
        ),
    );
    let e = cmd_err(&c, "model cycle 5000");
    assert_has(&e, &["deliberate error", "could not be undone"]);
    let w = c.world();
    assert!(w.balls().id.contains(&4) && !w.balls().id.contains(&3));
}

/// A failure outside the force stage rolls back too: `faulty_stiffness`
/// reports a NaN timestep stiffness once its overlap exceeded the trigger,
/// so with the automatic timestep the next cycle's timestep stage fails.
/// The report says so, and the model equals the run cycle by cycle.
#[test]
fn a_failing_timestep_stage_rolls_back() {
    let scene = || {
        let s = faulty_scene_at("faulty_stiffness", "model domain extent -1 1", 0.20151);
        cmd(&s, "model mechanical timestep automatic");
        s
    };
    let a = scene();
    let (e1, k, last_good) = cycle_by_cycle(&a, u64::MAX);
    // The failure comes after a few cycles (the automatic step is about
    // 4.5 ms), so the rollback replays those from the run's first checkpoint.
    assert!(k > 3, "failed at {k}: {e1}");
    let b = scene();
    let e = cmd_err(&b, "model cycle 5000");
    assert_eq!(e, e1);
    assert_has(
        &e,
        &[
            "non-finite stiffness",
            &format!(
                "the model is at the end of the last completed cycle (step {})",
                k - 1
            ),
        ],
    );
    assert_same_state(&b.world(), &last_good, "timestep stage");
}

/// A late failure in the parallel force stage: a packing of more than 4096
/// contacts (so the force stage runs in parallel) with `faulty_error`,
/// relaxed for 600 cycles, then every ball thrown down at 2 m/s without
/// damping; the trigger is the largest overlap of the next 200 cycles, so
/// the growing overlaps pass it later. Run in one command on 2 threads, the
/// rollback (checkpoint and replay) leaves the model bit-identical to a
/// 1-thread run cycle by cycle stopped before the failing cycle.
#[test]
fn a_late_parallel_failure_matches_a_serial_run_cycle_by_cycle() {
    let lib = load_line(&libs().faulty);
    let cmat =
        |t: f64| format!("contact cmat default model faulty_error property kn 1e6 trigger {t:e}");
    let scene = || {
        let s = session();
        run(
            &s,
            &(packing_box(&lib, &cmat(1.0))
                + "\nmodel mechanical timestep fix 2e-6\nmodel clean\nmodel cycle 600\nball attribute velocity-y -2 damp 0"),
        );
        s
    };
    let with_trigger = |t: f64| {
        let s = scene();
        cmd(&s, &cmat(t));
        cmd(&s, &format!("contact property trigger {t:e}"));
        s
    };
    let max_overlap = |w: &World| w.contacts().list.iter().map(|c| -c.gap).fold(0.0, f64::max);
    let trigger = pool(1).install(|| {
        let s = scene();
        let mut m: f64 = 0.0;
        for _ in 0..200 {
            cmd(&s, "model cycle 1");
            let w = s.world();
            m = m.max(max_overlap(&w));
        }
        m
    });
    let (e1, k, last_good) = pool(1).install(|| {
        let s = with_trigger(trigger);
        assert!(s.world().contacts().len() > 4096);
        cycle_by_cycle(&s, u64::MAX)
    });
    let window = rpfc::model::checkpoint::REPLAY_WINDOW;
    assert!(
        k > 200 && (k - 1) % window > 1,
        "failed at cycle {k}: the test needs a failure after the first window, replaying several cycles"
    );
    let (e2, h2) = pool(2).install(|| {
        let s = with_trigger(trigger);
        let e = cmd_err(&s, "model cycle 1000");
        let w = s.world();
        assert_same_state(&w, &last_good, "2 threads");
        let h = w.state_hash();
        drop(w);
        (e, h)
    });
    assert_eq!(e2, e1);
    assert_eq!(h2, last_good.state_hash());
    eprintln!("late parallel failure at cycle {k} (trigger {trigger:e}): {e1}");
}
