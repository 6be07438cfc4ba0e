//! Model domain conditions, the timestep, local damping and gravity.
//!
//! Scenes are PFC command lines run through the scripting [`Session`]; the
//! tests read the model (`Session::world`) or evaluate rhai. "ref §x" is
//! `shared/reference/pfc-reference.md`, "DESIGN §x" is `shared/DESIGN.md`.
//! Each assertion states the source of its expected value and its
//! tolerance; "to rounding" means a relative tolerance of 1e-12 or less
//! where the expected value has no discretisation error.

use rpfc::model::contact::ContactKind;
use rpfc::script::Session;
use std::f64::consts::PI;
mod common;
use common::{assert_close, eval_f64, run, session};

/// (x, y, vx, vy, spin) of the ball with this id.
fn ball(s: &Session, id: u64) -> (f64, f64, f64, f64, f64) {
    let w = s.world();
    let i = w
        .balls()
        .index_of(id)
        .unwrap_or_else(|| panic!("no ball {id}"));
    let b = &w.balls();
    (b.pos[i].x, b.pos[i].y, b.vel[i].x, b.vel[i].y, b.spin[i])
}

// ---------------------------------------------------------------------------
// 5. Domain conditions (ref §1 model domain)
// ---------------------------------------------------------------------------

/// A disc (radius 0.05) moving at 1 m/s in +x from x = 0.905, Δt = 0.01
/// fixed, no gravity; domain [−1, 1]², condition as given.
fn mover(cond: &str, extra: &str) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1 {cond}
model mechanical timestep fix 0.01
ball create id 1 radius 0.05 position (0.905,0.0)
ball attribute density 1000 velocity (1.0,0.5) spin 3.0
{extra}"
        ),
    );
    s
}

/// `stop` (the default): a body whose centroid leaves the domain has its
/// velocity and spin zeroed (ref §1). The centre passes x = 1 on step 10
/// (x = 1.005); before that the disc keeps (1, 0.5) m/s and 3 rad/s; from
/// then on it is at rest where it left.
#[test]
fn stop_zeroes_velocity_and_spin_when_the_centre_leaves() {
    let s = mover("", "");
    for step in 1..=9 {
        run(&s, "model cycle 1");
        let (x, _, vx, vy, w) = ball(&s, 1);
        assert!(x <= 1.0, "step {step}: x = {x}");
        assert_eq!((vx, vy, w), (1.0, 0.5, 3.0), "step {step}");
    }
    run(&s, "model cycle 1");
    let (x, y, vx, vy, w) = ball(&s, 1);
    assert_close("left at", x, 1.005, 1e-12);
    assert_eq!((vx, vy, w), (0.0, 0.0, 0.0), "stopped");
    run(&s, "model cycle 5");
    let (x2, y2, ..) = ball(&s, 1);
    assert_eq!((x2, y2), (x, y), "stays where it left");
    let d = *s.world().domain().unwrap();
    assert_eq!(d.cond[0].name(), "stop", "stop is the default");
}

/// `destroy`: a ball whose bounding box leaves is deleted (ref §1), with its
/// contacts. Ball 1 (storage index 0) slides along a wall at 1 m/s (fixed
/// velocity) from x = 0.805, radius 0.05: its box passes x = 1 on step 15
/// (x + r = 1.005). Ball 2 rests on the same wall; after the deletion its
/// wall contact is still there, refers to ball 2 and carries kn·overlap.
#[test]
fn destroy_deletes_the_ball_and_its_contacts() {
    let s = session();
    let (r, ov, kn) = (0.05, 1e-4, 1e5);
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1 condition destroy
model mechanical timestep fix 0.01
contact cmat default model linear property kn {kn:e}
wall create id 1 vertices -0.99 -0.5 0.99 -0.5
ball create id 1 radius {r} position (0.805,{y})
ball create id 2 radius {r} position (0.0,{y})
ball attribute density 1000
ball attribute velocity-x 1.0 range id 1
ball fix velocity spin",
            y = -0.5 + r - ov
        ),
    );
    for step in 1..=14 {
        run(&s, "model cycle 1");
        let (x, ..) = ball(&s, 1);
        assert!(x + r <= 1.0, "step {step}: box inside");
        assert_eq!(s.world().contacts().len(), 2, "step {step}");
    }
    run(&s, "model cycle 1");
    assert_eq!(eval_f64(&s, "ball.num()"), 1.0, "ball 1 destroyed");
    assert!(s.world().balls().index_of(1).is_none());
    assert_eq!(eval_f64(&s, "contact.num()"), 1.0, "its contact is gone");
    run(&s, "model cycle 1");
    let w = s.world();
    let c = &w.contacts().list[0];
    assert_eq!(c.kind, ContactKind::BallFacet);
    assert_eq!(w.balls().id[c.e1 as usize], 2, "the contact is ball 2's");
    assert!(c.active);
    assert_close("ball 2 still carries kn·overlap", c.fn_, kn * ov, 1e-9);
}

/// `reflect`: the velocity component is reversed (ref §1) and the centre is
/// mirrored back inside: on step 10 x would be 1.005; it becomes
/// 2·1 − 1.005 = 0.995 with vx = −1, vy and spin unchanged. Ball 2 moving
/// in −y from y = −0.905 is mirrored at the lower bound the same way
/// (y = −0.995, vy = +1 on step 10). The centres never leave.
#[test]
fn reflect_reverses_the_velocity_component() {
    let s = mover(
        "condition reflect",
        "ball create id 2 radius 0.05 position (0.0,-0.905)
ball attribute density 1000 velocity (0.0,-1.0) range id 2",
    );
    for step in 1..=30 {
        run(&s, "model cycle 1");
        let (_, y2, _, vy2, _) = ball(&s, 2);
        assert!(y2 >= -1.0, "step {step}: y = {y2}");
        assert_eq!(vy2, if step < 10 { -1.0 } else { 1.0 }, "step {step}");
        if step == 10 {
            assert_close("mirrored at the lower bound", y2, -0.995, 1e-12);
        }
        let (x, _, vx, vy, w) = ball(&s, 1);
        assert!(x <= 1.0, "step {step}: x = {x}");
        assert_eq!((vy, w), (0.5, 3.0), "step {step}");
        if step < 10 {
            assert_eq!(vx, 1.0);
        } else {
            assert_eq!(vx, -1.0, "step {step}");
        }
        if step == 10 {
            assert_close("mirrored", x, 0.995, 1e-12);
        }
    }
}

/// `condition periodic stop`: periodic in x, stop in y (ref §1: two
/// keywords set x then y). Ball 1 crosses x = 1 and reappears at
/// x = 1.005 − 2 = −0.995 with its velocity; ball 2 moving in +y is stopped
/// when its centre passes y = 1. Positions in x always lie in [−1, 1).
#[test]
fn periodic_in_x_only() {
    let s = mover(
        "condition periodic stop",
        "ball create id 2 radius 0.05 position (0.0,0.905)
ball attribute density 1000 velocity (0.0,1.0) range id 2",
    );
    {
        let d = *s.world().domain().unwrap();
        assert_eq!([d.cond[0].name(), d.cond[1].name()], ["periodic", "stop"]);
    }
    for step in 1..=20 {
        run(&s, "model cycle 1");
        let (x, ..) = ball(&s, 1);
        assert!((-1.0..1.0).contains(&x), "step {step}: x = {x}");
        if step == 10 {
            assert_close("wrapped", x, -0.995, 1e-12);
            let (.., vx, vy, w) = ball(&s, 1);
            assert_eq!((vx, vy, w), (1.0, 0.5, 3.0), "wrapping keeps the velocity");
            let (_, y2, _, vy2, _) = ball(&s, 2);
            assert_close("ball 2 left in y", y2, 1.005, 1e-12);
            assert_eq!(vy2, 0.0, "stopped in y");
        }
    }
}

/// Changing the extent later (ref §1 `model domain extent`): enlarging it
/// lets the disc pass the old boundary without being stopped, bodies may now
/// be created in the new part and contacts are detected there; shrinking it
/// stops the disc that is now outside at the next cycle. Creating a ball
/// outside the current extent is an error.
#[test]
fn changing_the_extent() {
    let s = mover("", "contact cmat default model linear property kn 1e5");
    assert!(
        s.run_source(
            "ball create id 5 radius 0.05 position (1.5,1.5)",
            "t",
            false
        )
        .is_err(),
        "outside the domain"
    );
    run(&s, "model domain extent -2 2\nmodel cycle 20");
    let (x, _, vx, ..) = ball(&s, 1);
    assert_close("passed the old boundary", x, 1.105, 1e-12);
    assert_eq!(vx, 1.0, "not stopped inside the new extent");
    run(
        &s,
        "ball create id 5 radius 0.05 position (1.5,1.5)
ball create id 6 radius 0.05 position (1.59,1.5)
ball attribute density 1000 range id 5 6
ball fix velocity spin range id 5 6
model cycle 1",
    );
    {
        let w = s.world();
        let c = w
            .contacts()
            .list
            .iter()
            .find(|c| c.kind == ContactKind::BallBall)
            .expect("contact between balls 5 and 6");
        assert!(c.active);
        assert_close("Fn = kn·0.01", c.fn_, 1e5 * 0.01, 1e-9);
    }
    run(&s, "model domain extent -1 1\nmodel cycle 1");
    let (x, _, vx, vy, w) = ball(&s, 1);
    assert!(x > 1.0);
    assert_eq!(
        (vx, vy, w),
        (0.0, 0.0, 0.0),
        "outside the shrunk domain: stopped"
    );
}

// ---------------------------------------------------------------------------
// 6. Timestep (ref §8.1, §8.3, §1 model mechanical timestep)
// ---------------------------------------------------------------------------

const RHO: f64 = 2650.0;
const R: f64 = 0.5e-3;
const KN: f64 = 1e6;
const G: f64 = 9.81;

fn disc_mass(r: f64) -> f64 {
    RHO * PI * r * r
}

/// One disc resting on a wall under gravity (overlap mg/kn, so at rest),
/// kn = 1e6, the given ks; `ts` timestep commands.
fn resting_disc(ks: f64, ts: &str) -> Session {
    let s = session();
    let m = disc_mass(R);
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model gravity 0 -{G}
{ts}
contact cmat default model linear property kn {KN:e} ks {ks:e}
wall create id 1 vertices -0.005 0 0.005 0
ball create id 1 radius {R:e} position (0,{y:e})
ball attribute density {RHO}",
            y = R - m * G / KN
        ),
    );
    s
}

/// Automatic timestep (ref §8.1): Δt = safety·min(√(m/Σk_tran), √(I/Σk_rot))
/// with Σk_tran = kn + ks (ref §8.1 suggestion, DESIGN §5) and
/// Σk_rot = ks·R² (the contact at distance ≈ R), safety 0.8 by default.
/// With ks = kn/2 the translational limit governs: Δt = 0.8√(m/1.5e6), to
/// rounding. With ks = 2kn the rotational one does: √(½mR²/(ks·R²)) =
/// √(m/(2ks)). The lever in Σk_rot is taken as R (DESIGN §5 does not fix
/// it; ref §8.1 suggests the centre-to-contact distance R − δ/2, which would
/// change Δt by 2e-5 relative here), so 1e-12 pins the code's choice.
/// `safety-factor 0.5`, `maximum 1e-6` and `fix 1e-7` as documented.
#[test]
fn automatic_timestep_of_a_resting_disc() {
    let m = disc_mass(R);
    let s = resting_disc(0.5 * KN, "");
    run(&s, "model cycle 1");
    assert_close(
        "0.8·√(m/(kn+ks))",
        s.world().dt(),
        0.8 * (m / (1.5 * KN)).sqrt(),
        1e-12,
    );
    assert_close(
        "mech.timestep",
        eval_f64(&s, "mech.timestep"),
        s.world().dt(),
        0.0,
    );

    let s = resting_disc(2.0 * KN, "");
    run(&s, "model cycle 1");
    assert_close(
        "rotational limit",
        s.world().dt(),
        0.8 * (m / (4.0 * KN)).sqrt(),
        1e-12,
    );

    let s = resting_disc(0.5 * KN, "model mechanical timestep safety-factor 0.5");
    run(&s, "model cycle 1");
    assert_close(
        "safety 0.5",
        s.world().dt(),
        0.5 * (m / (1.5 * KN)).sqrt(),
        1e-12,
    );

    let s = resting_disc(0.5 * KN, "model mechanical timestep maximum 1e-6");
    run(&s, "model cycle 3");
    assert_eq!(s.world().dt(), 1e-6, "maximum");

    let s = resting_disc(0.5 * KN, "model mechanical timestep fix 1e-7");
    run(&s, "model cycle 3");
    assert_eq!(s.world().dt(), 1e-7, "fix");
    assert_close("time = 3·1e-7", s.world().time(), 3e-7, 1e-12);
}

/// Growth is limited to `increment` per cycle (default 1.05; ref §1, §8.1),
/// decreases are unlimited. From a fixed 1e-9 the automatic step grows by
/// exactly ×1.05 per cycle until it reaches 0.8√(m/(kn+ks)) (≈ 2.98e-5,
/// after 211 cycles); with `increment 1.2` by ×1.2. Raising kn to 1e8 then
/// drops the step to 0.8√(m/(1e8+ks)) in one cycle.
#[test]
fn timestep_growth_is_limited_by_increment() {
    let m = disc_mass(R);
    for inc in [1.05, 1.2] {
        let s = resting_disc(0.5 * KN, "model mechanical timestep fix 1e-9");
        run(
            &s,
            &format!(
                "model cycle 1\nmodel mechanical timestep automatic\nmodel mechanical timestep increment {inc}"
            ),
        );
        let limit = 0.8 * (m / (1.5 * KN)).sqrt();
        let mut want: f64 = 1e-9;
        let mut grown = 0;
        while want * inc < limit {
            run(&s, "model cycle 1");
            want *= inc;
            grown += 1;
            assert_close(
                &format!("increment {inc}, cycle {grown}"),
                s.world().dt(),
                want,
                1e-12,
            );
        }
        run(&s, "model cycle 2");
        assert_close(
            &format!("increment {inc}: limit"),
            s.world().dt(),
            limit,
            1e-12,
        );
        let expected = ((limit / 1e-9).ln() / inc.ln()).floor() as usize;
        assert_eq!(grown, expected);
        run(&s, "contact property kn 1e8\nmodel cycle 1");
        assert_close(
            "decrease in one cycle",
            s.world().dt(),
            0.8 * (m / (1e8 + 0.5 * KN)).sqrt(),
            1e-12,
        );
    }
}

/// Kinematic limit (ref §8.1, DESIGN §5): with no contacts a disc moving at
/// v may move at most 0.1·R per step: Δt = 0.1·R/v. The same holds for a
/// disc with all velocity components fixed, and a wall moving at v_w limits
/// Δt to 0.1·R_min/|v_w| (R_min the smallest ball radius). To rounding.
#[test]
fn kinematic_timestep_limits() {
    let setup = |extra: &str| {
        let s = session();
        run(
            &s,
            &format!(
                "model new
model domain extent -1 1
contact cmat default model linear property kn 1e6
ball create id 1 radius 0.02 position (0,0)
ball create id 2 radius 0.05 position (0.5,0.5)
ball attribute density 1000
{extra}
model cycle 1"
            ),
        );
        s
    };
    let s = setup("ball attribute velocity (2.0,0.0) range id 1");
    assert_close("free disc", s.world().dt(), 0.1 * 0.02 / 2.0, 1e-12);
    run(&s, "model cycle 10");
    assert_close("free disc, later", s.world().dt(), 0.1 * 0.02 / 2.0, 1e-12);

    let s = setup("ball attribute velocity (0.0,3.0) range id 2");
    assert_close("free disc 2", s.world().dt(), 0.1 * 0.05 / 3.0, 1e-12);

    let s =
        setup("ball attribute velocity (3.0,4.0) range id 2\nball fix velocity spin range id 2");
    assert_close("fixed moving disc", s.world().dt(), 0.1 * 0.05 / 5.0, 1e-12);

    let s = setup("wall create id 1 vertices -0.9 -0.9 -0.5 -0.9\nwall attribute velocity-x 4.0");
    assert_close("moving wall", s.world().dt(), 0.1 * 0.02 / 4.0, 1e-12);
}

/// Timestep scaling (ref §8.3): `model mechanical timestep scale` makes
/// Δt = 1 (or the value given), and a stack of five discs on a wall under
/// gravity with damp 0.7 settles to ratio-average 1e-4; the wall then
/// carries the weight of the stack, 5mg (to 1e-3 at this ratio; gravity
/// uses the real mass, ref §8.3).
#[test]
fn timestep_scaling_settles_a_stack() {
    let s = session();
    let mut src = format!(
        "model new
model domain extent -0.01 0.01
model gravity 0 -{G}
contact cmat default model linear property kn {KN:e} ks {KN:e} fric 0.5
wall create id 1 vertices -0.005 0 0.005 0
model mechanical timestep scale
"
    );
    for k in 0..5 {
        src.push_str(&format!(
            "ball create id {} radius {R:e} position (0,{:e})\n",
            k + 1,
            R * (1.0 + 2.0 * k as f64)
        ));
    }
    src.push_str(&format!(
        "ball attribute density {RHO} damp 0.7\nmodel solve ratio-average 1e-4 cycles 20000"
    ));
    run(&s, &src);
    let w = s.world();
    assert_eq!(w.dt(), 1.0, "scaled timestep");
    assert!(w.step() < 20000, "settled in {} cycles", w.step());
    assert!(w.ratios().average <= 1e-4);
    let wall_fn: f64 = w
        .contacts()
        .list
        .iter()
        .filter(|c| c.kind == ContactKind::BallFacet)
        .map(|c| c.fn_)
        .sum();
    assert_close("wall carries 5mg", wall_fn, 5.0 * disc_mass(R) * G, 1e-3);
    drop(w);
    run(&s, "model mechanical timestep scale 0.5\nmodel cycle 2");
    assert_eq!(s.world().dt(), 0.5, "scale 0.5");
}

/// Momentum is kept when the inertial mass changes (ref §8.3: velocities
/// rescaled by old/new inertial mass). A disc moving slowly toward a wall
/// (contact present but still open, so no force acts) switches to scaling:
/// its inertial mass becomes Σk·(1/0.8)² (so that √(m_i/Σk)·0.8 = 1) and
/// m_i·v stays m·v₀; switching back to automatic restores m and v₀. To
/// rounding.
#[test]
fn scaling_keeps_momentum() {
    let s = session();
    let (v0, ks) = (-1e-7, 0.5 * KN);
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
contact cmat default model linear property kn {KN:e} ks {ks:e}
wall create id 1 vertices 0 -0.005 0 0.005
ball create id 1 radius {R:e} position ({x:e},0)
ball attribute density {RHO} velocity-x {v0:e}
model cycle 1",
            x = R + 1e-5
        ),
    );
    let m = disc_mass(R);
    {
        let w = s.world();
        assert_eq!(w.contacts().len(), 1, "the open wall contact exists");
        assert!(!w.contacts().list[0].active);
        assert_eq!(w.balls().vel[0].x, v0);
    }
    run(&s, "model mechanical timestep scale\nmodel cycle 1");
    {
        let w = s.world();
        assert!(!w.contacts().list[0].active, "still open");
        let ms = w.balls().mass_scale(0);
        assert!(w.balls().scales().is_some(), "scaling keeps the factors");
        assert_close("inertial mass", m * ms, (KN + ks) / 0.64, 1e-12);
        assert_close("momentum kept", m * ms * w.balls().vel[0].x, m * v0, 1e-12);
    }
    run(&s, "model mechanical timestep automatic");
    let w = s.world();
    assert_eq!(w.balls().mass_scale(0), 1.0);
    assert!(
        w.balls().scales().is_none(),
        "leaving scaling gives the columns back"
    );
    assert_close("velocity restored", w.balls().vel[0].x, v0, 1e-12);
}

// ---------------------------------------------------------------------------
// 7. Local damping (ref §8.2)
// ---------------------------------------------------------------------------

/// A free disc (radius 0.01, ρ = 1000, no gravity, Δt = 1e-3 fixed).
fn free_disc(extra: &str) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1
model mechanical timestep fix 1e-3
ball create id 1 radius 0.01 position (0,0)
ball attribute density 1000
{extra}"
        ),
    );
    s
}

/// F_d = −α|F|sign(v) per degree of freedom, with sign(0) = 0 and v the
/// velocity before the update (ref §8.2; velocity Verlet with half-step
/// velocities): from rest the first step is undamped, later ones accelerate
/// at (1−α)F/m, so after n steps v = (F/m)Δt·(1 + (n−1)(1−α)), and the
/// same for the spin under an applied moment with I = ½mR². To rounding.
/// Per component: with v₀ = (0.3, 0) and F = (0, F) the x component (no
/// force) is not damped; with v opposite to F the damping adds to F
/// (acceleration (1+α)F/m while v < 0).
#[test]
fn local_damping_per_component() {
    let (alpha, f, mom, n, dt) = (0.4, 2e-3, 1e-7, 50, 1e-3);
    let m = 1000.0 * PI * 1e-4;
    let inertia = 0.5 * m * 1e-4;
    let nf = n as f64;
    let s = free_disc(&format!(
        "ball attribute damp {alpha} force-applied ({f:e},{fy:e}) moment-applied {mom:e}
model cycle {n}",
        fy = -2.0 * f
    ));
    let fac = dt * (1.0 + (nf - 1.0) * (1.0 - alpha));
    let (_, _, vx, vy, w) = ball(&s, 1);
    assert_close("vx", vx, f / m * fac, 1e-12);
    assert_close("vy", vy, -2.0 * f / m * fac, 1e-12);
    assert_close("spin", w, mom / inertia * fac, 1e-12);

    let s = free_disc(&format!(
        "ball attribute damp {alpha} velocity (0.3,0.0) force-applied (0.0,{f:e})
model cycle {n}"
    ));
    let (x, _, vx, vy, _) = ball(&s, 1);
    assert_eq!(vx, 0.3, "no force in x: not damped");
    assert_close("x", x, 0.3 * nf * dt, 1e-12);
    assert_close("vy", vy, f / m * fac, 1e-12);

    // v = −0.3 against F: v_n = −0.3 + n(1+α)(F/m)Δt, still negative.
    let s = free_disc(&format!(
        "ball attribute damp {alpha} velocity (-0.3,0.0) force-applied ({f:e},0.0)
model cycle {n}"
    ));
    let want = -0.3 + nf * (1.0 + alpha) * f / m * dt;
    assert!(want < 0.0);
    assert_close("vx against the force", ball(&s, 1).2, want, 1e-12);
}

/// Fixed velocity components keep their value and are not integrated while
/// the others are (ref §8.2 "fixed velocity components are not
/// integrated"): `ball fix velocity-x` with vx = 0.3 and F = (F, F), damp
/// 0.4: vx stays 0.3 (x advances 0.3·Δt per step), vy follows the damped
/// law above. After `ball free velocity-x` x integrates again, damped from
/// the first step since vx ≠ 0: vx = 0.3 + n(1−α)(F/m)Δt.
#[test]
fn fixed_components_keep_their_value() {
    let (alpha, f, n, dt) = (0.4, 2e-3, 40, 1e-3);
    let m = 1000.0 * PI * 1e-4;
    let nf = n as f64;
    let s = free_disc(&format!(
        "ball attribute damp {alpha} velocity-x 0.3 force-applied ({f:e},{f:e})
ball fix velocity-x
model cycle {n}"
    ));
    let (x, _, vx, vy, _) = ball(&s, 1);
    assert_eq!(vx, 0.3);
    assert_close("x", x, 0.3 * nf * dt, 1e-12);
    assert_close(
        "vy",
        vy,
        f / m * dt * (1.0 + (nf - 1.0) * (1.0 - alpha)),
        1e-12,
    );
    run(&s, &format!("ball free velocity-x\nmodel cycle {n}"));
    let (_, _, vx, ..) = ball(&s, 1);
    assert_close(
        "vx after free",
        vx,
        0.3 + nf * (1.0 - alpha) * f / m * dt,
        1e-12,
    );
}

// ---------------------------------------------------------------------------
// 8. Gravity (ref §1 model gravity, §8.2)
// ---------------------------------------------------------------------------

/// `model gravity 9.81` (one value, PFC 7 accepts a magnitude; ref §1 leaves
/// the direction unconfirmed, rpfc takes −y) is (0, −9.81), the same as
/// `model gravity 0 -9.81`. A free disc from rest then falls with the
/// centred-difference scheme (ref §8.2: v(t+Δt/2) = v(t−Δt/2) + gΔt,
/// x(t+Δt) = x(t) + v(t+Δt/2)Δt, the initial velocity taken as v(−Δt/2) = 0):
/// after steps Δt₁…Δt_n at model time t_n = ΣΔt_k the stored velocity is
/// exactly g·t_n and the fall is g·Σ t_k·Δt_k — with a fixed step,
/// ½g·t_n(t_n + Δt), i.e. ½gt² plus the O(Δt) term ½g·t·Δt. Checked with
/// the automatic timestep (kinematic limit, growing steps) to rounding.
#[test]
fn gravity_magnitude_and_free_fall() {
    let s = session();
    let gravity = |s: &Session| {
        let g = s.world().gravity();
        (g.x, g.y)
    };
    run(&s, "model new\nmodel gravity 9.81");
    assert_eq!(gravity(&s), (0.0, -9.81));
    run(&s, "model gravity 0 -9.81");
    assert_eq!(gravity(&s), (0.0, -9.81));

    let s = session();
    let y0 = 5.0;
    run(
        &s,
        &format!(
            "model new
model domain extent -10 10
model gravity 9.81
ball create id 1 radius 0.01 position (0,{y0})
ball attribute density 1000"
        ),
    );
    let (mut t, mut fall) = (0.0, 0.0);
    let mut dts = Vec::new();
    for _ in 0..100 {
        run(&s, "model cycle 1");
        let dt = s.world().dt();
        t += dt;
        fall += 9.81 * t * dt;
        dts.push(dt);
    }
    assert!(
        dts.windows(2).any(|d| d[0] != d[1]),
        "the automatic step should vary here"
    );
    let age = eval_f64(&s, "mech.age");
    assert_close("mech.age = ΣΔt", age, t, 1e-12);
    let (_, y, vx, vy, _) = ball(&s, 1);
    assert_eq!(vx, 0.0);
    assert_close("v = g·t", vy, -9.81 * age, 1e-12);
    assert_close("fall = g·Σ t_k·Δt_k", y0 - y, fall, 1e-12);

    // Fixed step: ½g·t(t + Δt).
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -10 10
model gravity 9.81
model mechanical timestep fix 1e-3
ball create id 1 radius 0.01 position (0,{y0})
ball attribute density 1000
model cycle 500"
        ),
    );
    let (_, y, _, vy, _) = ball(&s, 1);
    let t = 0.5;
    assert_close("v = g·t (fixed)", vy, -9.81 * t, 1e-12);
    assert_close(
        "fall = ½g·t(t+Δt)",
        y0 - y,
        0.5 * 9.81 * t * (t + 1e-3),
        1e-12,
    );
}

/// Boundary work (energy partition): a wall moving at speed v pushing a disc
/// through a linear contact does work ∫F·v dt on it; with no other forces
/// that equals the disc's kinetic plus strain energy (to the integrator's
/// O(Δt) error; tolerance 1e-3 at ω·Δt ≈ 0.03).
#[test]
fn boundary_work_balances_energy() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2\n\
         contact cmat default model linear property kn 1e4\n\
         wall create vertices -1 -1 -1 1 id 1\n\
         ball create id 1 radius 0.1 position (-0.8995, 0)\n\
         ball attribute density 1000\n\
         wall attribute velocity-x 0.05 range id 1\n\
         model energy on\n\
         model mechanical timestep fix 1e-3\n\
         model cycle 400",
    );
    let work = eval_f64(&s, "mech.energy(\"boundary\")");
    let e = eval_f64(&s, "mech.energy(\"kinetic\") + mech.energy(\"estrain\")");
    assert!(work > 0.0);
    assert_close("boundary work vs kinetic + strain", e, work, 1e-3);
}

/// `model cycle N calm i` zeroes velocities every i cycles, `model calm`
/// once; `model large-strain off` creates no contacts while cycling.
#[test]
fn calm_and_small_strain() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         model gravity 0 -10\n\
         ball create id 1 radius 0.1 position (0,0.5)\n\
         ball attribute density 1000\n\
         model mechanical timestep fix 1e-3\n\
         model cycle 10 calm 5",
    );
    assert_eq!(
        eval_f64(&s, "ball.find(1).vel_y"),
        0.0,
        "calmed at cycle 10"
    );
    run(&s, "model cycle 3");
    assert!(eval_f64(&s, "ball.find(1).vel_y") < 0.0);
    run(&s, "model calm");
    assert_eq!(eval_f64(&s, "ball.find(1).vel_y"), 0.0);
    // Small strain: a disc moving onto a wall gets no contact while
    // cycling (gap 0.05 at the start, beyond the search margin 0.02).
    run(
        &s,
        "model gravity 0 0\n\
         contact cmat default model linear property kn 1e5\n\
         wall create vertices -1 0.2 1 0.2\n\
         ball attribute position (0, 0.35) velocity (0, -1)\n\
         model large-strain off\n\
         model cycle 70",
    );
    assert!(
        eval_f64(&s, "ball.find(1).pos_y") < 0.3,
        "the disc reached the wall"
    );
    let n_small = s.world().contacts().len();
    run(&s, "model large-strain on\nmodel cycle 1");
    let n_large = s.world().contacts().len();
    assert_eq!(n_small, 0);
    assert_eq!(n_large, 1);
}

/// In a periodic domain an annulus range measures through the nearest image
/// (DESIGN §5: ranges handle periodic domains): a disc just across the
/// boundary from the centre is inside `annulus center (0.95,0) radius 0 0.2`.
#[test]
fn periodic_annulus_range() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1 -1 1 condition periodic\n\
         ball create id 1 radius 0.05 position (-0.95, 0)\n\
         ball create id 2 radius 0.05 position (0.5, 0)\n\
         ball group 'near' range annulus center (0.95,0) radius 0 0.2",
    );
    let w = s.world();
    assert_eq!(w.balls().group_name(0), "near");
    assert_eq!(w.balls().group_name(1), "");
}
