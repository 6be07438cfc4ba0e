//! Physics checks of the DEM core against closed-form answers.
//!
//! Every scene is built from PFC command lines run through the scripting
//! [`Session`], as a user would write them; the tests then read the model
//! (`Session::world`) or evaluate rhai (`Session::eval`). Each assertion
//! states its tolerance and where the formula comes from: "verification §x"
//! is `shared/reference/verification.md`, "DESIGN §5" is `shared/DESIGN.md`.
//!
//! Common material: quartz discs, ρ = 2650 kg/m², R = 0.5 mm, unit thickness,
//! so m = ρπR² = 2.0813e-3 kg (verification §2.1, "Example for tests").

use rpfc::model::contact::ContactKind;
use rpfc::script::Session;
use std::collections::BTreeMap;
use std::f64::consts::PI;
mod common;
use common::{eval_f64, rel, run, session};

const RHO: f64 = 2650.0;
const R: f64 = 0.5e-3;
const KN: f64 = 1e6;
const G: f64 = 9.81;

/// Mass of a disc of unit thickness (DESIGN §5: ρπr²).
fn disc_mass(r: f64) -> f64 {
    RHO * PI * r * r
}

/// (times, values) of a history.
fn history(s: &Session, name: &str) -> (Vec<f64>, Vec<f64>) {
    let w = s.world();
    let i = w
        .histories()
        .find(name)
        .unwrap_or_else(|| panic!("no history '{name}'"));
    let h = &w.histories().list[i];
    (h.times.clone(), h.values.clone())
}

// ---------------------------------------------------------------------------
// 1, 2: head-on collision of two discs (linear spring–dashpot)
// ---------------------------------------------------------------------------

/// Settings of one two-disc collision.
#[derive(Clone, Copy)]
struct Collide {
    /// Critical damping ratio `dp_nratio`.
    beta: f64,
    /// `dp_mode` (0: the dashpot may pull; 1: no net tension).
    dp_mode: u8,
    /// `lin_mode` (0 absolute, 1 incremental normal force).
    lin_mode: u8,
    /// Shear stiffness (only affects the automatic timestep here).
    ks: f64,
    /// Fixed timestep, or `None` for the automatic one.
    dt: Option<f64>,
    /// Initial surface gap (sets the phase of contact onset within a step).
    gap0: f64,
}

/// What a collision gave.
struct Collision {
    /// Rebound relative speed / approach relative speed (approach 1 m/s).
    e: f64,
    /// Contact duration, from the interpolated zero crossings of the gap.
    tc: f64,
    /// Largest overlap seen (at whole steps).
    dmax: f64,
    /// Smallest timestep of the run (the one in contact).
    dt: f64,
    /// Kinetic energy after / before.
    ke_ratio: f64,
    /// Positions and velocities all finite.
    finite: bool,
}

/// Two equal discs approaching at ±0.5 m/s along x (relative speed 1 m/s),
/// kn = 1e6 N/m, m* = m/2; runs until 3e-4 s after they would meet (about
/// three contact durations).
fn collide(c: Collide) -> Collision {
    let s = session();
    let ts = match c.dt {
        Some(dt) => format!("model mechanical timestep fix {dt:e}"),
        None => "model mechanical timestep automatic".to_string(),
    };
    let x = R + 0.5 * c.gap0;
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
{ts}
contact cmat default model linear property kn {KN:e} ks {ks:e} dp_nratio {beta} dp_mode {dpm} lin_mode {lm}
ball create id 1 radius {R:e} position ({x1:e},0)
ball create id 2 radius {R:e} position ({x:e},0)
ball attribute density {RHO}
ball attribute velocity-x 0.5 range id 1
ball attribute velocity-x -0.5 range id 2
history interval 1
ball history name 'x1' position-x id 1
ball history name 'x2' position-x id 2
model history name 'dt' timestep
model solve time {t:e}",
            ks = c.ks,
            beta = c.beta,
            dpm = c.dp_mode,
            lm = c.lin_mode,
            x1 = -x,
            t = c.gap0 + 3e-4,
        ),
    );
    let (t, x1) = history(&s, "x1");
    let (_, x2) = history(&s, "x2");
    let gap: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| b - a - 2.0 * R).collect();
    let cross = |k: usize| t[k - 1] + (t[k] - t[k - 1]) * gap[k - 1] / (gap[k - 1] - gap[k]);
    let (mut t0, mut t1) = (None, None);
    for k in 1..gap.len() {
        if t0.is_none() && gap[k - 1] > 0.0 && gap[k] <= 0.0 {
            t0 = Some(cross(k));
        } else if t0.is_some() && gap[k - 1] <= 0.0 && gap[k] > 0.0 {
            t1 = Some(cross(k));
            break;
        }
    }
    let (_, dts) = history(&s, "dt");
    let dt = dts.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    let dmax = gap.iter().fold(0.0f64, |a, &g| a.max(-g));
    let w = s.world();
    let b = &w.balls();
    let m = b.mass(0);
    let ke = 0.5 * m * (b.vel[0].length_sq() + b.vel[1].length_sq());
    let ke0 = 0.5 * m * (0.25 + 0.25);
    let finite = (0..2).all(|i| b.pos[i].is_finite() && b.vel[i].is_finite());
    Collision {
        e: b.vel[1].x - b.vel[0].x,
        tc: t1.unwrap_or(f64::NAN) - t0.unwrap_or(f64::NAN),
        dmax,
        dt,
        ke_ratio: ke / ke0,
        finite,
    }
}

/// ω₀ = √(kn/m*) for the disc pair.
fn omega0() -> f64 {
    (KN / (0.5 * disc_mass(R))).sqrt()
}

/// Test 1. Restitution, contact duration and peak overlap of a linear
/// spring–dashpot collision against the damped-oscillator closed form
/// (verification §2.1, e.g. Schwager & Pöschel 2007):
/// e = exp(−πβ/√(1−β²)), tc = π/(ω₀√(1−β²)),
/// δmax = (v₀/ω₀)·exp(−(β/√(1−β²))·atan(√(1−β²)/β)).
/// The closed form assumes the contact lasts until the overlap is back to 0,
/// the dashpot pulling near the end: that is `dp_mode 0`.
///
/// Timestep h = 0.005·√(m*/kn) (≤ 0.01·√(m*/kn), verification §2.3), four
/// onset phases per case. Tolerances (verification §2.3 tolerance rule):
/// |e/e_exact − 1| < 0.5 %, |tc/tc_exact − 1| < 1 % and |tc − tc_exact| ≤ h,
/// |δmax/δmax_exact − 1| < 0.5 %. For β = 0 the O(h) dashpot error is absent;
/// verification §2.3 measured |e − 1| ≤ 7e-6 at h = 0.01√(m/k), asserted here
/// as |e − 1| < 1e-4. Measured: β = 0.3 worst |Δe/e| = 3.2e-3,
/// |Δtc/tc| = 6.8e-4 (0.45 h), |Δδmax/δmax| = 2.2e-3; β = 0: |e − 1| ≤ 2.5e-6,
/// |Δtc/tc| = 1e-6. lin_mode 1 gives the same numbers as lin_mode 0.
#[test]
fn linear_collision_matches_closed_form() {
    let w0 = omega0();
    let h = 0.005 / w0;
    let cases = [
        (0.0, 0u8),
        (0.1, 0),
        (0.2, 0),
        (0.3, 0),
        // Incremental normal force with the activation correction gives the
        // same law for a contact that starts at zero overlap.
        (0.3, 1),
    ];
    for (beta, lin_mode) in cases {
        let sq = (1.0f64 - beta * beta).sqrt();
        let e_x = (-PI * beta / sq).exp();
        let tc_x = PI / (w0 * sq);
        let dmax_x = if beta == 0.0 {
            1.0 / w0
        } else {
            (1.0 / w0) * (-(beta / sq) * (sq / beta).atan()).exp()
        };
        for phase in 0..4 {
            let c = collide(Collide {
                beta,
                dp_mode: 0,
                lin_mode,
                ks: 0.0,
                dt: Some(h),
                gap0: 4e-6 + h * (0.25 * phase as f64 + 0.1),
            });
            let what = format!("beta {beta} lin_mode {lin_mode} phase {phase}");
            assert!(
                rel(c.e, e_x) < 5e-3,
                "{what}: e = {} vs exact {e_x} (rel {:.3e})",
                c.e,
                rel(c.e, e_x)
            );
            if beta == 0.0 {
                assert!((c.e - 1.0).abs() < 1e-4, "{what}: e = {}", c.e);
            }
            assert!(
                rel(c.tc, tc_x) < 1e-2 && (c.tc - tc_x).abs() <= h,
                "{what}: tc = {:e} vs exact {tc_x:e}, h = {h:e}",
                c.tc
            );
            assert!(
                rel(c.dmax, dmax_x) < 5e-3,
                "{what}: dmax = {:e} vs exact {dmax_x:e}",
                c.dmax
            );
        }
    }
}

/// Test 1, no-tension variant (`dp_mode 1`): the total normal force is
/// clipped at 0, so the discs separate freely once kδ + cδ̇ = 0, before the
/// overlap is back to 0. [derived] from the same oscillator solution
/// δ(t) = (v₀/ω_d)e^{−βω₀t}sin(ω_d t): the force vanishes at
/// tan(ω_d t*) = −2β√(1−β²)/(1−2β²) (second quadrant, β < 1/√2), and
/// e = e^{−βω₀t*}·|cos ω_d t* − (β/√(1−β²)) sin ω_d t*|
/// (β = 0.1, 0.2, 0.3 → e = 0.744079, 0.571740, 0.450975; the dp_mode 0
/// values are 0.729248, 0.526621, 0.372326). Tolerance 0.5 % as above;
/// measured worst 1.7e-3 (β = 0.3).
#[test]
fn no_tension_dashpot_collision() {
    let w0 = omega0();
    let h = 0.005 / w0;
    for beta in [0.1, 0.2, 0.3] {
        let sq = (1.0f64 - beta * beta).sqrt();
        let wt = PI - (2.0 * beta * sq).atan2(1.0 - 2.0 * beta * beta);
        let e_x = (-beta * wt / sq).exp() * (wt.cos() - beta / sq * wt.sin()).abs();
        for phase in 0..2 {
            let c = collide(Collide {
                beta,
                dp_mode: 1,
                lin_mode: 0,
                ks: 0.0,
                dt: Some(h),
                gap0: 4e-6 + h * (0.5 * phase as f64 + 0.1),
            });
            assert!(
                rel(c.e, e_x) < 5e-3,
                "beta {beta}: e = {} vs derived {e_x}",
                c.e
            );
        }
    }
}

/// Test 2. The same collision at the automatic timestep (DESIGN §5: 0.8·
/// min √(m/Σk) per body, kn scaled by 1/(√(1+β²)−β)² for the dashpot, plus
/// the kinematic limit), started close and far apart (far: free flight under
/// the kinematic limit, then contact creation within the search margin).
///
/// Checks: the step is the documented one, ω₀Δt < 2 (central-difference
/// stability, verification §2.2); all values finite; for β = 0.1–0.3 the
/// rebound speed is at most the impact speed and the kinetic energy does not
/// grow. Measured over these starts: e ∈ [0.62, 0.96] (β 0.1), [0.48, 0.81]
/// (β 0.2), [0.17, 0.41] (β 0.3), against 0.729, 0.527, 0.372 exact: the
/// automatic step is stable, not accurate, for a collision this short.
///
/// β = 0 cannot promise "no growth" at this step: with ks = 0 the step is
/// 0.8√(m/kn), ω₀Δt = 0.8√2 = 1.13, the contact lasts under three steps,
/// and velocity Verlet's onset error (verification §2.3, O((ω₀Δt)²)) gives
/// e between 0.84 and 1.19 depending on where contact starts within a step
/// (50 starts; the same scheme in a 10-line script gives 0.83–1.20; with
/// ks = kn the step is smaller and e is 0.95–1.05). So for β = 0 the test
/// asserts boundedness only: 0.75 < e < 1.25 (these starts: 0.92–1.19).
#[test]
fn automatic_timestep_collision_is_stable() {
    let m = disc_mass(R);
    let w0 = omega0();
    for beta in [0.0, 0.1, 0.2, 0.3] {
        let f = if beta == 0.0 {
            1.0
        } else {
            let d = (1.0f64 + beta * beta).sqrt() - beta;
            1.0 / (d * d)
        };
        let dt_x = 0.8 * (m / (KN * f)).sqrt();
        let starts = [4e-6, 1.1e-5, 2.3e-5, 3.7e-5, 1e-3, 3.33e-3];
        for gap0 in starts {
            let c = collide(Collide {
                beta,
                dp_mode: 0,
                lin_mode: 0,
                ks: 0.0,
                dt: None,
                gap0,
            });
            let what = format!("beta {beta} gap0 {gap0:e}");
            assert!(c.finite, "{what}: not finite");
            assert!(rel(c.dt, dt_x) < 1e-12, "{what}: dt {:e} vs {dt_x:e}", c.dt);
            assert!(w0 * c.dt < 2.0, "{what}: w0*dt = {}", w0 * c.dt);
            assert!(
                c.e > 0.0,
                "{what}: the discs did not separate (e = {})",
                c.e
            );
            if beta == 0.0 {
                assert!(c.e > 0.75 && c.e < 1.25, "{what}: e = {}", c.e);
            } else {
                assert!(
                    c.e <= 1.0,
                    "{what}: rebound faster than impact, e = {}",
                    c.e
                );
                assert!(c.ke_ratio <= 1.0, "{what}: energy grew x{}", c.ke_ratio);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 3: energy conservation without damping
// ---------------------------------------------------------------------------

/// Kinetic energy with velocities brought from the half step to the whole
/// step (v(t) = v(t−Δt/2) + F(t)/m·Δt/2, the velocity-Verlet velocity), plus
/// contact strain energy; and whether any contact is active.
fn synced_energy(s: &Session) -> (f64, bool) {
    let w = s.world();
    let b = &w.balls();
    let mut e = 0.0;
    for i in 0..b.len() {
        let m = b.mass(i);
        let f = b.force_contact[i] + w.gravity() * m + b.force_app(i);
        let v = b.vel[i] + f * (0.5 * w.dt() / m);
        let om = b.spin[i] + (b.moment_contact[i] + b.moment_app(i)) * (0.5 * w.dt() / b.moi(i));
        e += 0.5 * m * v.length_sq() + 0.5 * b.moi(i) * om * om;
    }
    e += w.contact_energy("estrain");
    (e, w.contacts().list.iter().any(|c| c.active))
}

/// Test 3. Two discs bouncing between two fixed walls (and off each other),
/// β = 0, no gravity, no damping: the total energy (kinetic + strain) stays
/// within 1e-6 of its start over 10⁵ steps.
///
/// Why this holds for velocity Verlet (verification §2.3): inside a contact
/// the scheme conserves a modified energy exactly, so the true energy
/// oscillates within (ωh)²/4; each contact onset and end (a kink in the
/// force law) adds an O((ωh)²) error of either sign. The step is chosen as
/// ωh = 7e-4 for the stiffest contact (ball–ball, ω = √(2kn/m)), so
/// (ωh)²/4 = 1.2e-7. The energy is computed by the test with whole-step
/// velocities (see [`synced_energy`]): PFC's kinetic energy uses the
/// half-step velocity, which differs by O(ωh) during contact, but in free
/// flight the two agree, which is also checked through `mech.energy`.
/// Measured: max |E/E₀ − 1| = 1.4e-7 over 12 contact activations.
#[test]
fn undamped_bouncing_conserves_energy() {
    let m = disc_mass(R);
    let h = 7e-4 / (2.0 * KN / m).sqrt();
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model mechanical timestep fix {h:e}
model energy on
contact cmat default model linear property kn {KN:e} ks {KN:e} fric 0.5
wall create id 1 vertices -1.1e-3 -0.01 -1.1e-3 0.01
wall create id 2 vertices 1.1e-3 -0.01 1.1e-3 0.01
ball create id 1 radius {R:e} position (-0.55e-3,0)
ball create id 2 radius {R:e} position (0.55e-3,0)
ball attribute density {RHO}
ball attribute velocity-x 1.0 range id 1
ball attribute velocity-x -0.6 range id 2"
        ),
    );
    // Initial energy: both discs in free flight.
    let e0 = 0.5 * m * (1.0 + 0.36);
    let mut worst = 0.0f64;
    let mut free_checked = 0;
    let mut activations = 0;
    let mut active: BTreeMap<u64, bool> = BTreeMap::new();
    for k in 0..10_000 {
        run(&s, "model cycle 10");
        let (e, any) = synced_energy(&s);
        worst = worst.max((e / e0 - 1.0).abs());
        {
            let w = s.world();
            for c in &w.contacts().list {
                let was = active.insert(c.id, c.active).unwrap_or(false);
                if c.active && !was {
                    activations += 1;
                }
            }
        }
        if !any && k % 50 == 0 {
            let ek = eval_f64(&s, "mech.energy(\"kinetic\") + mech.energy(\"estrain\")");
            assert!(
                (ek / e0 - 1.0).abs() < 1e-6,
                "step {}: mech.energy total {ek:e} vs {e0:e}",
                10 * (k + 1)
            );
            free_checked += 1;
        }
    }
    assert_eq!(s.world().step(), 100_000);
    assert!(activations >= 8, "only {activations} contact activations");
    assert!(free_checked >= 10, "only {free_checked} free-flight checks");
    assert!(worst < 1e-6, "energy deviated by {worst:e} (relative)");
}

// ---------------------------------------------------------------------------
// 4: static overlaps under gravity
// ---------------------------------------------------------------------------

/// Test 4. A disc dropped onto a wall, a second disc on top of it, gravity,
/// local damping 0.7: at equilibrium the wall contact carries the weight of
/// both (overlap 2mg/kn) and the disc–disc contact the weight of one (mg/kn)
/// (statics). The two discs start 50 µm and 100 µm apart and fall.
/// Relative error < 1e-6 (measured: 3.9e-10 wall, 1.8e-9 disc–disc).
#[test]
fn resting_discs_overlap_is_weight_over_stiffness() {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model gravity 0 -{G}
contact cmat default model linear property kn {KN:e} ks {KN:e} fric 0.5
wall create id 1 vertices -0.005 0 0.005 0
ball create id 1 radius {R:e} position (0,0.55e-3)
ball create id 2 radius {R:e} position (0,1.65e-3)
ball attribute density {RHO} damp 0.7
model solve ratio-average 1e-10"
        ),
    );
    let mg = disc_mass(R) * G;
    // At rest the contacts carry the weight: no unbalanced force.
    for id in [1, 2] {
        let fy = eval_f64(&s, &format!("ball.find({id}).force_unbal_y"));
        assert!(fy.abs() < 1e-6 * mg, "ball {id}: {fy:e} of mg {mg:e}");
    }
    let w = s.world();
    let active: Vec<_> = w.contacts().list.iter().filter(|c| c.active).collect();
    assert_eq!(active.len(), 2, "expected a wall and a disc contact");
    for c in active {
        let (what, expect) = match c.kind {
            ContactKind::BallFacet => ("wall", 2.0 * mg / KN),
            ContactKind::BallBall => ("disc", mg / KN),
        };
        let overlap = -c.gap;
        assert!(
            rel(overlap, expect) < 1e-6,
            "{what} contact: overlap {overlap:e} vs {expect:e} (rel {:.2e})",
            rel(overlap, expect)
        );
    }
}

/// The unbalanced force of a ball (`force_unbal`, derived from the last
/// force stage): gravity plus the applied force for a free ball, exactly
/// m·g + F_app (test 4 checks it is about zero for discs at rest).
#[test]
fn unbalanced_force_of_a_free_ball_is_gravity_and_applied_force() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -1 1 -1 1
ball create id 1 radius 0.1 position 0 0.5
ball attribute density 1000 force-app 3.0 -2.0
model gravity 0 -9.81
model mechanical timestep fix 1e-4
model cycle 3",
    );
    let m = 1000.0 * std::f64::consts::PI * 0.01;
    assert_eq!(eval_f64(&s, "ball.find(1).force_unbal_x"), 3.0);
    let fy = eval_f64(&s, "ball.find(1).force_unbal_y");
    assert!(rel(fy, -9.81 * m - 2.0) < 1e-15, "{fy}");
}

// ---------------------------------------------------------------------------
// 5: disc on an incline
// ---------------------------------------------------------------------------

/// (acceleration along the slope, angular acceleration·R, slip speed at the
/// end) of a disc released at rest on a wall inclined at `theta_deg`.
fn incline(theta_deg: f64, mu: f64) -> (f64, f64, f64) {
    let th = theta_deg.to_radians();
    let (c, sn) = (th.cos(), th.sin());
    let l = 0.015;
    let m = disc_mass(R);
    // Start at the static overlap so the normal direction is quiet.
    let d = R - m * G * c / KN;
    let s = session();
    // Dashpots damp the normal and shear transients; dp_mode 3 switches the
    // shear dashpot off while sliding, and in rolling the slip rate is 0, so
    // neither changes the steady motion.
    run(
        &s,
        &format!(
            "model new
model domain extent -0.02 0.02
model gravity 0 -{G}
contact cmat default model linear property kn {KN:e} ks {KN:e} fric {mu} dp_nratio 0.3 dp_sratio 0.3 dp_mode 3
wall create id 1 vertices {x0:e} {y0:e} {x1:e} {y1:e}
ball create id 1 radius {R:e} position ({px:e},{py:e})
ball attribute density {RHO}
model solve time 0.01",
            x0 = -l * c,
            y0 = l * sn,
            x1 = l * c,
            y1 = -l * sn,
            px = d * sn,
            py = d * c,
        ),
    );
    let along = format!("ball.find(1).vel_x * {c:e} - ball.find(1).vel_y * {sn:e}");
    let probe = |s: &Session| {
        (
            eval_f64(s, "mech.age"),
            eval_f64(s, &along),
            eval_f64(s, "ball.find(1).spin"),
        )
    };
    let (t1, v1, w1) = probe(&s);
    run(&s, "model solve time 0.02");
    let (t2, v2, w2) = probe(&s);
    let a = (v2 - v1) / (t2 - t1);
    let alpha_r = (w2 - w1) / (t2 - t1) * R;
    (a, alpha_r, w2 * R + v2)
}

/// Test 5. A disc released on an inclined wall (I = ½mR²): it rolls without
/// slipping iff tanθ ≤ 3μ, with a = (2/3)g sinθ; otherwise it slides with
/// a = g(sinθ − μcosθ) and αR = 2μg cosθ (verification §5.1, classical
/// rigid-body mechanics). Tolerance 1 % on a and αR; rolling also needs the
/// contact point at rest: |ωR + v| < 1e-3·v. Measured: rolling a and αR
/// within 1.3e-5, slip speed 2.9e-5·v; sliding a within 1.2e-13, αR 1.8e-5.
#[test]
fn disc_on_incline_rolls_or_slides() {
    // Rolling: tan 20° = 0.364 ≤ 1.5; tan 30° = 0.577 ≤ 0.6 (μ just above
    // the 0.19245 needed).
    for (theta, mu) in [(20.0f64, 0.5), (30.0, 0.2)] {
        let (a, alpha_r, slip) = incline(theta, mu);
        let th = theta.to_radians();
        let a_x = 2.0 / 3.0 * G * th.sin();
        assert!(rel(a, a_x) < 0.01, "rolling {theta}°: a = {a} vs {a_x}");
        assert!(
            rel(-alpha_r, a_x) < 0.01,
            "rolling {theta}°: αR = {alpha_r}"
        );
        let v = a * 0.02;
        assert!(slip.abs() < 1e-3 * v, "rolling {theta}°: slip speed {slip}");
    }
    // Sliding: tan 30° = 0.577 > 3·0.1; tan 40° = 0.839 > 3·0.25.
    for (theta, mu) in [(30.0f64, 0.1), (40.0, 0.25)] {
        let (a, alpha_r, _) = incline(theta, mu);
        let th = theta.to_radians();
        let a_x = G * (th.sin() - mu * th.cos());
        let ar_x = 2.0 * mu * G * th.cos();
        assert!(rel(a, a_x) < 0.01, "sliding {theta}°: a = {a} vs {a_x}");
        assert!(
            rel(-alpha_r, ar_x) < 0.01,
            "sliding {theta}°: αR = {alpha_r} vs {ar_x}"
        );
    }
}

// ---------------------------------------------------------------------------
// 6: assemblies in a box
// ---------------------------------------------------------------------------

/// Test 6a. About 400 discs compressed by the four walls of a box (no
/// gravity), then the walls are stopped and the sample brought to
/// equilibrium (ratio-average 1e-4). The average stress in a central
/// measurement circle (σ = −(1/A)ΣF⊗L, DESIGN §7, thesis eq. 74; negative in
/// compression) must agree with the wall stresses −F/L (F the force on the
/// wall, L the current distance between the two other walls) within 10 %.
/// The walls are frictionless so that the wall forces are normal; the
/// opposite walls must then balance (within 1 %, equilibrium). Measured
/// (402 discs): σxx 1.0 %, σyy 1.3 % off; walls balance to 0.3 %.
#[test]
fn box_compression_stress_matches_walls() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -0.01 0.01
wall generate box -0.005 0.005
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.3
contact cmat default type 'ball-facet' model linear property kn 1e6 ks 1e6 fric 0
ball distribute porosity 0.2 radius 0.2e-3 0.3e-3 box -0.005 0.005
ball attribute density 2650 damp 0.7
model cycle 2000 calm 10
wall attribute velocity-y 0.01 range id 1
wall attribute velocity-x -0.01 range id 2
wall attribute velocity-y -0.01 range id 3
wall attribute velocity-x 0.01 range id 4
model solve time 0.01
wall attribute velocity-x 0 velocity-y 0
model solve ratio-average 1e-4
measure create id 1 position (0,0) radius 0.004",
    );
    let n = s.world().balls().len();
    assert!((300..600).contains(&n), "{n} balls");
    let f = |e: &str| eval_f64(&s, e);
    let (fb, fr) = (
        f("wall.find(1).force_contact.y"),
        f("wall.find(2).force_contact.x"),
    );
    let (ft, fl) = (
        f("wall.find(3).force_contact.y"),
        f("wall.find(4).force_contact.x"),
    );
    let width = f("wall.find(2).pos.x - wall.find(4).pos.x");
    let height = f("wall.find(3).pos.y - wall.find(1).pos.y");
    assert!(fr > 0.0 && ft > 0.0, "walls not loaded: {fr} {ft}");
    assert!(
        rel(-fl, fr) < 0.01,
        "left {fl} and right {fr} do not balance"
    );
    assert!(
        rel(-fb, ft) < 0.01,
        "bottom {fb} and top {ft} do not balance"
    );
    let sxx_wall = -0.5 * (fr - fl) / height;
    let syy_wall = -0.5 * (ft - fb) / width;
    let sxx = f("measure.find(1).stress_xx");
    let syy = f("measure.find(1).stress_yy");
    assert!(
        rel(sxx, sxx_wall) < 0.1,
        "stress_xx {sxx} vs walls {sxx_wall}"
    );
    assert!(
        rel(syy, syy_wall) < 0.1,
        "stress_yy {syy} vs walls {syy_wall}"
    );
}

/// Test 6b. Discs (R 0.2–0.3 mm, μ = 0.5) settled under gravity in a box with
/// local damping: porosity and coordination number in a measurement circle
/// inside the bed are those of a random disc packing. A range check only
/// (the values depend on the protocol): porosity 0.1–0.3, coordination 3–4.5
/// (verification §5.9: disc packings jam near φ ≈ 0.82–0.85 when
/// frictionless, and the contact number falls from 2d = 4 toward d + 1 = 3
/// as μ grows; rattlers lower it). Measured: porosity 0.20, coordination
/// 3.37.
#[test]
fn settled_packing_is_plausible() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -0.01 0.01
wall generate box -0.005 0.005
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5
ball distribute porosity 0.2 radius 0.2e-3 0.3e-3 box -0.005 0.005 -0.005 0.002
ball attribute density 2650 damp 0.7
model cycle 1000 calm 10
model gravity 0 -9.81
model solve ratio-average 1e-3
measure create id 1 position (0,-0.002) radius 0.002",
    );
    let por = eval_f64(&s, "measure.find(1).porosity");
    let coord = eval_f64(&s, "measure.find(1).coordination");
    assert!((0.1..0.3).contains(&por), "porosity {por}");
    assert!((3.0..4.5).contains(&coord), "coordination {coord}");
}

// ---------------------------------------------------------------------------
// 7: periodic cells
// ---------------------------------------------------------------------------

/// Test 7a. Two pressed discs (overlap 10 µm) moving together with fixed
/// velocity (1, 0.5) m/s across the x and y boundaries of a periodic cell,
/// the second one spinning (fixed spin 2 rad/s): the contact keeps its id,
/// the normal force stays kn·δ (relative 1e-9; positions lose bits when
/// wrapped) and the shear force grows by ks·ω·(R − δ/2)·Δt every step
/// (the contact point is in the middle of the overlap), to 1e-6 of the
/// increment, including the steps in which a disc wraps around. The two
/// discs get equal and opposite forces and equal moments (equal radii), so
/// the image of the wrapped disc is used for the lever arm.
#[test]
fn periodic_contact_survives_wrap() {
    let s = session();
    let dt = 1e-6;
    let (delta, om) = (1e-5, 2.0);
    run(
        &s,
        &format!(
            "model new
model domain extent -0.005 0.005 -0.005 0.005 condition periodic
model mechanical timestep fix {dt:e}
contact cmat default model linear property kn {KN:e} ks {KN:e} fric 0.5
ball create id 1 radius {R:e} position (0.0035,0.0042)
ball create id 2 radius {R:e} position ({x2:e},0.0042)
ball attribute density {RHO} velocity-x 1.0 velocity-y 0.5
ball attribute spin {om} range id 2
ball fix velocity spin
model cycle 1",
            x2 = 0.0035 + 2.0 * R - delta
        ),
    );
    let dfs = KN * om * (R - 0.5 * delta) * dt;
    let (id0, mut fs_prev) = {
        let w = s.world();
        assert_eq!(w.contacts().list.len(), 1);
        (w.contacts().list[0].id, w.contacts().list[0].fs)
    };
    let (mut wrapped_x, mut wrapped_y) = (false, false);
    for step in 2..=4000 {
        run(&s, "model cycle 1");
        let w = s.world();
        assert_eq!(w.contacts().list.len(), 1, "step {step}");
        let c = &w.contacts().list[0];
        assert_eq!(c.id, id0, "step {step}: contact replaced");
        assert!(c.active, "step {step}: contact inactive");
        assert!(
            rel(c.fn_, KN * delta) < 1e-9,
            "step {step}: Fn {} vs {}",
            c.fn_,
            KN * delta
        );
        assert!(
            ((c.fs - fs_prev).abs() - dfs).abs() < 1e-6 * dfs,
            "step {step}: shear increment {} vs {dfs}",
            c.fs - fs_prev
        );
        fs_prev = c.fs;
        let b = &w.balls();
        let (i1, i2) = (c.e1 as usize, c.e2 as usize);
        assert_eq!(b.force_contact[i1], -b.force_contact[i2], "step {step}");
        let m1 = b.moment_contact[i1];
        assert!(
            (m1 - b.moment_contact[i2]).abs() < 1e-9 * m1.abs()
                && rel(m1.abs(), (R - 0.5 * delta) * c.fs.abs()) < 1e-9,
            "step {step}: moments {m1} {} vs lever·Fs {}",
            b.moment_contact[i2],
            (R - 0.5 * delta) * c.fs
        );
        // One disc on each side of a boundary at some point.
        let d = b.pos[i2] - b.pos[i1];
        wrapped_x |= d.x.abs() > 0.005;
        wrapped_y |= b.pos[i1].y < 0.0;
    }
    assert!(
        wrapped_x && wrapped_y,
        "the pair never crossed both boundaries"
    );
    // Below the slip limit μFn = 5 N throughout.
    assert!(fs_prev.abs() < 0.5 * KN * delta);
}

/// Σ m v (x, y) and Σ m |v|.
fn momentum(s: &Session) -> (f64, f64, f64) {
    let w = s.world();
    let b = &w.balls();
    let (mut px, mut py, mut sc) = (0.0, 0.0, 0.0);
    for i in 0..b.len() {
        let m = b.mass(i);
        px += m * b.vel[i].x;
        py += m * b.vel[i].y;
        sc += m * b.vel[i].length();
    }
    (px, py, sc)
}

/// Test 7b. Linear momentum of ~400 discs in a fully periodic cell without
/// gravity, walls or local damping (contact friction and dashpots on) is
/// conserved to rounding: every contact force acts equal and opposite on its
/// two ends (Newton's third law). Tolerance |ΔP| ≤ 1e-12·|P₀| over 2000
/// cycles (measured 1.6e-15 at worst). The assembly starts overlapped (ball
/// distribute) with a net drift, so forces are large; the kinetic energy
/// relative to the centre of mass must fall by half at least (the dashpots
/// act), which shows the contacts did work.
#[test]
fn periodic_assembly_conserves_momentum() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -0.005 0.005 -0.005 0.005 condition periodic
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.2 dp_sratio 0.2
ball distribute porosity 0.2 radius 0.2e-3 0.3e-3
ball attribute density 2650
for b in ball.list() {
    let k = b.id.to_float();
    b.vel = vec(0.3 + 0.1 * (1.7 * k).sin(), -0.2 + 0.1 * (2.3 * k).cos());
}
model cycle 1",
    );
    let active0 = s
        .world()
        .contacts()
        .list
        .iter()
        .filter(|c| c.active)
        .count();
    assert!(active0 > 200, "only {active0} active contacts");
    let p0 = momentum(&s);
    let pmag = p0.0.hypot(p0.1);
    // Kinetic energy relative to the centre of mass (the drift part,
    // |P|²/2M, cannot be dissipated).
    let ke_rel = |s: &Session| {
        let w = s.world();
        let mass: f64 = (0..w.balls().len()).map(|i| w.balls().mass(i)).sum();
        w.kinetic_energy() - 0.5 * pmag * pmag / mass
    };
    let ke0 = ke_rel(&s);
    for _ in 0..20 {
        run(&s, "model cycle 100");
        let p = momentum(&s);
        let d = (p.0 - p0.0).hypot(p.1 - p0.1);
        assert!(d <= 1e-12 * pmag, "momentum changed by {d:e} of {pmag:e}");
    }
    let ke = ke_rel(&s);
    assert!(ke < 0.5 * ke0, "kinetic energy {ke:e} from {ke0:e}");
}

// ---------------------------------------------------------------------------
// 8: determinism across thread counts
// ---------------------------------------------------------------------------

/// Test 8. The same script with 1, 2 and 4 rayon threads gives bit-identical
/// results (DESIGN §5: per-body sums in a fixed contact order, no float
/// atomics). The scene (2995 discs in a box under gravity) has 6475
/// contacts, more than the 4096 above which the force loop runs in parallel
/// (PAR_THRESHOLD in src/model/cycle/forces.rs).
#[test]
fn thread_count_does_not_change_results() {
    let go = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| {
            let s = session();
            run(
                &s,
                "model new
model domain extent -0.021 0.021
wall generate box -0.02 0.02
model gravity 0 -9.81
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.2
ball distribute porosity 0.16 radius 0.3e-3 0.45e-3 box -0.02 0.02
ball attribute density 2650 damp 0.7
model cycle 300",
            );
            let w = s.world();
            let bits: Vec<(u64, u64)> = w
                .balls()
                .pos
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect();
            (w.state_hash(), bits, w.contacts().list.len(), w.step())
        })
    };
    let one = go(1);
    assert!(one.2 >= 4096, "only {} contacts: not parallel", one.2);
    assert_eq!(one.3, 300);
    for n in [2, 4] {
        let other = go(n);
        assert_eq!(other.2, one.2, "{n} threads: contact count differs");
        assert!(other.1 == one.1, "{n} threads: positions differ");
        assert_eq!(other.0, one.0, "{n} threads: state hash differs");
    }
}
