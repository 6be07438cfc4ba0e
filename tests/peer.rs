//! The peer benchmark's law (`hooke`, LAMMPS's gran/hooke/history) against
//! the closed form and against LAMMPS itself (issue 13, item 1).
//!
//! - Normal impacts: the damped oscillator m ẍ = −kₙx − mγₙẋ ends when the
//!   overlap returns to zero (the dashpot may pull), so
//!   e = exp(−πζ/√(1−ζ²)), ζ = γₙ/(2√(kₙ/m)), m the effective mass; with the
//!   scene's kₙ = 1e6, γₙ = 1e4 that is RESULTS.md's 0.60 (r_min pair),
//!   0.34 (r_max pair), 0.48 (wall, r_min) and 0.20 (wall, r_max). Checked
//!   to 1 % at the scene's timestep 5e-6 s.
//! - An oblique impact of two discs with spin, against the same input run
//!   in LAMMPS (`benches/peer/lammps/oblique.in`, LAMMPS 29 Sep 2021 from
//!   Debian's package): rebound velocities and spins within 0.5 %.
//!
//! The scene-level check (coordination, mean normal force, bed height,
//! kinetic energy after the timed steps, within 1 % of LAMMPS) needs the
//! 10 000-disc bed and 3000 cycles: it is `bed_scene_matches_lammps`,
//! run in release (`cargo test --release --test peer`).

use std::f64::consts::PI;
mod common;
use common::{assert_close, eval_f64, pool, run, session};

const RHO: f64 = 2650.0;

/// The peer scene's 10 000-disc base bed.
const BASE_BED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/benches/data/settled-base-n10000.xyr"
);
const KN: f64 = 1e6;
const GN: f64 = 1e4;

fn restitution_closed_form(m_eff: f64) -> f64 {
    let zeta = GN / (2.0 * (KN / m_eff).sqrt());
    (-PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
}

const CMAT: &str = "contact cmat default model hooke property kn 1e6 ks [2.0 / 7.0 * 1e6] \
                    gamma_n 1e4 gamma_s 5e3 fric 0.5";

/// Rebound speed over impact speed of a head-on impact: two equal discs
/// of radius `r` at ±v/2, or one disc falling on a facet (no gravity).
fn restitution(r: f64, wall: bool, dt: f64) -> f64 {
    let s = session();
    let v = 0.05;
    let (setup, vn) = if wall {
        (
            format!(
                "wall create vertices 0 0 0.02 0\n\
                 ball create position 0.01 [{r} + 1e-5] radius {r}\n\
                 ball attribute velocity 0 -{v}"
            ),
            "ball.list()[0].vel.y",
        )
    } else {
        (
            format!(
                "ball create position [0.01 - {r} - 1e-5] 0.01 radius {r}\n\
                 ball create position [0.01 + {r} + 1e-5] 0.01 radius {r}\n\
                 ball attribute velocity-x {h} range id 1\n\
                 ball attribute velocity-x -{h} range id 2",
                h = v / 2.0
            ),
            "ball.list()[1].vel.x - ball.list()[0].vel.x",
        )
    };
    run(
        &s,
        &format!(
            "model new\nmodel domain extent -0.01 0.03\n{CMAT}\n{setup}\n\
             ball attribute density {RHO}\nmodel mechanical timestep fix {dt}\nmodel cycle {n}",
            n = (2e-3 / dt).round()
        ),
    );
    assert_eq!(
        eval_f64(&s, "contact.num_active()"),
        0.0,
        "still in contact"
    );
    eval_f64(&s, vn) / v
}

/// (radius, against the wall, RESULTS.md's e, LAMMPS's e at dt = 5e-6 s
/// from `benches/peer/lammps/impact_pair.in` and `impact_wall.in`).
const IMPACTS: [(f64, bool, f64, f64); 4] = [
    (0.5e-3, false, 0.60, 0.574028),
    (1.0e-3, false, 0.34, 0.326557),
    (0.5e-3, true, 0.48, 0.452586),
    (1.0e-3, true, 0.20, 0.192834),
];

/// At a timestep 100 times finer than the scene's, e converges to the
/// closed form, which RESULTS.md's values round.
#[test]
fn normal_restitution_matches_the_closed_form_and_results_md() {
    let m = |r: f64| RHO * PI * r * r;
    for (r, wall, published, _) in IMPACTS {
        let m_eff = if wall { m(r) } else { m(r) / 2.0 };
        let want = restitution_closed_form(m_eff);
        let got = restitution(r, wall, 5e-8);
        println!(
            "r = {r:e}, wall {wall}: e = {got:.5} (closed form {want:.5}, RESULTS.md {published})"
        );
        assert_close(&format!("e (r = {r}, wall {wall})"), got, want, 0.01);
        assert!(
            (want - published).abs() < 0.005,
            "closed form {want} vs {published}"
        );
    }
}

/// At the scene's timestep (contact time ≈ 20 steps) both codes give the
/// same e, a few per cent below the closed form (the overlap is sampled
/// once per step).
#[test]
fn normal_restitution_at_the_scene_timestep_matches_lammps() {
    for (r, wall, _, lammps) in IMPACTS {
        let got = restitution(r, wall, 5e-6);
        println!("r = {r:e}, wall {wall}: e = {got:.6} (LAMMPS {lammps})");
        assert_close(&format!("e (r = {r}, wall {wall})"), got, lammps, 1e-4);
    }
}

/// LAMMPS's answer to `benches/peer/lammps/oblique.in` (oblique.dump):
/// vx, vy, ωz of disc 1 (r = 0.5 mm, at rest) and disc 2 (r = 0.75 mm,
/// moving at −0.3 m/s with 50 rad/s spin) after 600 steps.
const LAMMPS_OBLIQUE: [[f64; 3]; 2] = [
    [-2.7858706705e-01, -9.3033732738e-02, 1.0888683097e+02],
    [-1.7618352576e-01, 4.1348325661e-02, 8.2262764732e+01],
];

#[test]
fn oblique_impact_matches_lammps() {
    let s = session();
    run(
        &s,
        &format!(
            "model new\nmodel domain extent 0 0.01\n{CMAT}\n\
             ball create position 0.004 0.005 radius 0.0005\n\
             ball create position 0.0055 0.0055 radius 0.00075\n\
             ball attribute density {RHO}\n\
             ball attribute velocity -0.3 0 spin 50 range id 2\n\
             model mechanical timestep fix 5e-6\nmodel cycle 600"
        ),
    );
    assert_eq!(
        eval_f64(&s, "contact.num_active()"),
        0.0,
        "still in contact"
    );
    for (k, want) in LAMMPS_OBLIQUE.iter().enumerate() {
        let got = [
            eval_f64(&s, &format!("ball.list()[{k}].vel.x")),
            eval_f64(&s, &format!("ball.list()[{k}].vel.y")),
            eval_f64(&s, &format!("ball.list()[{k}].spin")),
        ];
        println!("disc {}: {got:?} (LAMMPS {want:?})", k + 1);
        for (q, name) in ["vx", "vy", "spin"].iter().enumerate() {
            assert_close(&format!("disc {} {name}", k + 1), got[q], want[q], 0.005);
        }
    }
}

/// LAMMPS's CHECK lines of `benches/peer/lammps/bed2d.in` on the 10 000-disc
/// base bed (1 rank, 1000 + 2000 steps).
const LAMMPS_BED: [(&str, f64); 6] = [
    ("z_pair", 3.442000),
    ("z_wall", 0.010900),
    ("ke", 3.079859e-05),
    ("mean_normal_force", 1.394602),
    ("bed_top", 1.083363e-01),
    ("mean_y", 5.323665e-02),
];

/// The peer scene after its 3000 steps: coordination, wall contacts, mean
/// normal force, bed top and mean height, and the translational kinetic
/// energy at full-step velocities agree with LAMMPS's within 1 % (how each
/// is computed: the comments of `benches/peer/bed2d.rhai`).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "3000 cycles of 10 000 discs: run in release"
)]
fn bed_scene_matches_lammps() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut params = std::collections::BTreeMap::new();
    params.insert("check".to_string(), "1".to_string());
    params.insert("file".to_string(), BASE_BED.to_string());
    let s = rpfc::script::Session::new(rpfc::script::Options {
        quiet: true,
        params,
        ..Default::default()
    });
    s.run_file(&format!("{root}/benches/peer/bed2d.rhai"))
        .expect("peer scene runs");
    let reports = s.reports();
    for (name, want) in LAMMPS_BED {
        let got: f64 = reports
            .iter()
            .find(|(k, _)| k == name)
            .unwrap_or_else(|| panic!("no report {name}"))
            .1
            .parse()
            .expect("a number");
        println!("{name}: rpfc {got:e}, LAMMPS {want:e}");
        assert_close(name, got, want, 0.01);
    }
}

/// Runs `extra` lines on the bed of `file` (the peer scene without its top
/// wall; `condition` the domain's in y) on `n` threads and reads the world
/// with `read`.
fn bed_on_threads<T: Send>(
    n: usize,
    file: &str,
    condition: &str,
    extra: &str,
    read: impl Fn(&rpfc::model::World) -> T + Send + Sync,
) -> T {
    pool(n).install(|| {
        let s = session();
        run(
            &s,
            &format!(
                "model new\nmodel domain extent 0 0.21 -0.01 0.26 condition periodic {condition}\n\
                 {CMAT}\nwall create vertices -0.01 0 0.22 0\n\
                 ball import file '{file}'\nball attribute density {RHO}\n\
                 model gravity 0 -9.81\nmodel mechanical timestep fix 5e-6\n{extra}"
            ),
        );
        let w = s.world();
        read(&w)
    })
}

/// The state hash, contact and ball counts, and how the parallel sums went
/// ([`rpfc::model::World::sums_owned`]).
fn state_and_path(w: &rpfc::model::World) -> ((u64, usize, usize), Option<bool>) {
    let hash = (w.state_hash(), w.contacts().list.len(), w.balls().len());
    (hash, w.sums_owned())
}

/// The peer bed (10 000 discs: above the thresholds for the parallel force
/// loop, per-ball sums and law of motion) gives bit-identical results on
/// 1, 2 and 3 threads, with and without local damping and with energies
/// tracked (which keeps the law of motion serial).
#[test]
fn peer_bed_is_bit_identical_for_any_thread_count() {
    for extra in ["", "ball attribute damp 0.7", "model energy on"] {
        let cycle = format!("{extra}\nmodel cycle 60");
        let go = |n: usize| bed_on_threads(n, BASE_BED, "stop", &cycle, state_and_path);
        let (one, path) = go(1);
        assert!(one.1 > 4096 && one.2 > 8192, "{one:?}: not parallel");
        assert_eq!(path, None, "one thread: serial sums");
        for n in [2, 3] {
            let (many, path) = go(n);
            assert_eq!(many, one, "{n} threads differ ({extra:?})");
            // The bed is stored in space order: each task sums its own balls.
            assert_eq!(path, Some(true), "{n} threads");
        }
    }
}

/// The peer bed with its discs stored in a shuffled order: nearly every
/// disc is reached from several parts of the contact list, so the parallel
/// sums go through the by-ball index; the results are still bit-identical
/// on 1, 2 and 3 threads.
#[test]
fn shuffled_bed_is_bit_identical_for_any_thread_count() {
    let text = std::fs::read_to_string(BASE_BED).unwrap();
    let mut lines: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .collect();
    // Fisher-Yates with a fixed linear congruential sequence.
    let mut x: u64 = 12345;
    for i in (1..lines.len()).rev() {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lines.swap(i, (x >> 33) as usize % (i + 1));
    }
    let dir = common::temp_dir("shuffled-bed");
    let bed = dir.join("shuffled.xyr");
    std::fs::write(&bed, lines.join("\n") + "\n").unwrap();
    let bed = bed.display().to_string();
    let go = |n: usize| bed_on_threads(n, &bed, "stop", "model cycle 40", state_and_path);
    let (one, _) = go(1);
    assert!(one.1 > 4096 && one.2 == 10_000, "{one:?}");
    for n in [2, 3] {
        let (many, path) = go(n);
        assert_eq!(many, one, "{n} threads differ");
        assert_eq!(path, Some(false), "{n} threads: by-ball index expected");
    }
}

/// The same for a bed that loses its top discs to a destroy condition in
/// its first cycle (the contact list and the by-ball index change) and is
/// then solved to a ratio limit (the ratios computed in every cycle).
#[test]
fn deletions_and_ratio_limits_are_bit_identical_for_any_thread_count() {
    let go = |n: usize| {
        bed_on_threads(
            n,
            BASE_BED,
            "destroy",
            "ball attribute velocity-y 700 range position-y 0.1 0.2\nmodel cycle 60\n\
             model solve ratio-average 1e-12 cycles 40",
            |w| {
                (
                    w.state_hash(),
                    w.contacts().list.len(),
                    w.balls().len(),
                    w.ratios().average.to_bits(),
                    w.step(),
                )
            },
        )
    };
    let one = go(1);
    assert!(
        one.2 < 10_000 && one.2 > 8192,
        "{one:?}: no discs lost, or too few left"
    );
    assert_eq!(one.4, 100, "{one:?}");
    for n in [2, 3] {
        assert_eq!(go(n), one, "{n} threads differ");
    }
}
