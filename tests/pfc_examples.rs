//! Itasca's public PFC 6.0 2D tutorials and verifications, run unchanged,
//! with their documented results. The files may not be part of rpfc (their
//! licence), so this test reads them from the folder `RPFC_PFC_EXAMPLES`
//! names (the `datafiles2d` folder of a copy, e.g. the GitHub repository
//! jiangnan030-del/pfc-code) and is skipped when it is unset.
//!
//! ```text
//! RPFC_PFC_EXAMPLES=/path/to/datafiles2d cargo test --release --test pfc_examples -- --nocapture
//! ```
//!
//! Each file runs in a fresh folder (the scripts save and restore by
//! relative names), in a session of its own.

mod common;
use common::temp_dir;
use rpfc::script::{Options, Session};
use std::path::{Path, PathBuf};

fn examples() -> Option<PathBuf> {
    let Some(d) = std::env::var_os("RPFC_PFC_EXAMPLES") else {
        eprintln!("skipped: set RPFC_PFC_EXAMPLES to the datafiles2d folder of Itasca's examples");
        return None;
    };
    let d = PathBuf::from(d);
    assert!(
        d.is_dir(),
        "RPFC_PFC_EXAMPLES={} is not a folder",
        d.display()
    );
    Some(d)
}

/// Serialises the tests that change the working folder.
static CWD: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs `files` (relative to the examples folder) one after another in one
/// session, in a fresh working folder; returns the session.
fn run_in(tag: &str, files: &[&Path]) -> Session {
    run_in_dir(tag, files).0
}

/// [`run_in`], also returning the working folder.
fn run_in_dir(tag: &str, files: &[&Path]) -> (Session, PathBuf) {
    let dir = temp_dir(tag);
    (run_files_in(&dir, files), dir)
}

/// A copy of example folder `src` in a new test folder: its files call
/// each other by relative names, so they run from there.
fn copy_of(src: &Path, tag: &str) -> PathBuf {
    let dir = temp_dir(tag);
    for e in std::fs::read_dir(src).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
        }
    }
    dir
}

/// Runs `files` one after another in one session with `dir` as the
/// working folder.
fn run_files_in(dir: &Path, files: &[&Path]) -> Session {
    let _g = CWD.lock().unwrap_or_else(|p| p.into_inner());
    let back = std::env::current_dir().unwrap();
    std::env::set_current_dir(dir).unwrap();
    let s = Session::new(Options {
        quiet: true,
        ..Default::default()
    });
    for f in files {
        let t = std::time::Instant::now();
        let r = s.run_file(&f.display().to_string());
        eprintln!(
            "{}: {:?} in {:.1?}",
            f.display(),
            r.as_ref().map(|_| "ran to the end"),
            t.elapsed()
        );
        if let Err(e) = r {
            std::env::set_current_dir(&back).unwrap();
            panic!("{e}");
        }
    }
    std::env::set_current_dir(&back).unwrap();
    s
}

/// The walls' total vertical force against the balls' weight (|g| given).
fn walls_vs_weight(s: &Session, g: f64) -> (f64, f64) {
    let w = s.world();
    let weight: f64 = (0..w.balls().len()).map(|i| w.balls().mass(i) * g).sum();
    let fy: f64 = w.walls().iter().map(|x| x.force_contact.y).sum();
    (fy, weight)
}

#[test]
fn balls_in_a_box() {
    let Some(d) = examples() else { return };
    let f = d.join("tutorials/balls_in_a_box/cmlinear_simple.p2dat");
    let s = run_in("box", &[&f]);
    // Fewer than 30 balls fit, as the tutorial shows: PFC places what fits.
    let n = s.world().balls().len();
    assert!(n > 0 && n < 30, "{n} balls");
    eprintln!("balls in a box: {n} balls placed of 30");
}

#[test]
fn using_the_cmat_without_bonds() {
    let Some(d) = examples() else { return };
    for k in 1..=4 {
        let f = d.join(format!("tutorials/using_cmat/cmat{k}.p2dat"));
        let s = run_in(&format!("cmat{k}"), &[&f]);
        // The settled specimen rests on its one-wall box with its weight.
        let (fy, weight) = walls_vs_weight(&s, 9.81);
        eprintln!(
            "cmat{k}: {} balls, wall force {fy:.6e} N vs weight {weight:.6e} N",
            s.world().balls().len()
        );
        assert_eq!(s.world().balls().len(), 200, "cmat{k}");
        assert!(
            (fy + weight).abs() < 1e-3 * weight,
            "cmat{k}: {fy} vs {weight}"
        );
    }
}

/// Contacts of model `linearpbond` in the session's model, and how many
/// of them are bonded (`pb_state` 3).
fn pbond_counts(s: &Session) -> (usize, usize) {
    let w = s.world();
    let reg = w.registry();
    let mut n = (0, 0);
    for (i, c) in w.contacts().list.iter().enumerate() {
        let m = reg.get(c.model as usize).get();
        if m.name() == "linearpbond" {
            n.0 += 1;
            let k = rpfc::contact_models::find_prop(m.props(), "pb_state").unwrap();
            if m.get_prop(w.contacts().row(i), k).as_f64() == Some(3.0) {
                n.1 += 1;
            }
        }
    }
    n
}

/// A fresh session holding the model that a tutorial saved as
/// `dir/name.p2sav`.
fn restored(dir: &std::path::Path, name: &str) -> Session {
    let s = Session::new(Options {
        quiet: true,
        ..Default::default()
    });
    let p = dir.join(format!("{name}.p2sav"));
    s.command(&format!("model restore '{}'", p.display()))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    s
}

/// The bonded files of the CMAT tutorial: cmat5 bonds the glass balls of
/// cmat3's specimen three ways (the CMAT entry modified and applied to all
/// contacts or to the glass ones, or the model installed directly on the
/// touching glass–glass contacts), cmat6 bonds a settled specimen with a
/// growing bonding gap and, with a CMAT proximity, across gaps.
#[test]
fn using_the_cmat_with_bonds() {
    let Some(d) = examples() else { return };
    let f = |k: u32| d.join(format!("tutorials/using_cmat/cmat{k}.p2dat"));
    let (s, dir) = run_in_dir("cmat5", &[&f(1), &f(2), &f(3), &f(5)]);
    drop(s);
    let mut counts = Vec::new();
    for name in ["cmat5a", "cmat5b", "cmat5c", "cmat5d", "cmat5e"] {
        let c = pbond_counts(&restored(&dir, name));
        eprintln!("{name}: {} linearpbond contacts, {} bonded", c.0, c.1);
        counts.push(c);
    }
    // Bonds form where the glass balls touch, and the strong bonds
    // (1e8 Pa) all survive the solve under gravity.
    assert!(counts[0].1 > 20, "{counts:?}");
    assert_eq!(counts[1].1, counts[0].1, "a bond broke in cmat5b");
    assert_eq!(counts[3].1, counts[2].1, "a bond broke in cmat5d");
    // cmat5e installs the model only on touching contacts: all bond.
    assert_eq!(counts[4].0, counts[4].1, "{counts:?}");
    let (_, dir6) = run_in_dir("cmat6", &[&f(6)]);
    let mut bonded = Vec::new();
    for name in ["cmat6a", "cmat6b", "cmat6c", "cmat6d"] {
        let c = pbond_counts(&restored(&dir6, name));
        eprintln!("{name}: {} linearpbond contacts, {} bonded", c.0, c.1);
        bonded.push(c);
    }
    // A larger bonding gap bonds more of the same contacts; the CMAT
    // proximity of cmat6d makes contacts across larger gaps to bond.
    assert!(
        bonded[0].1 < bonded[1].1 && bonded[1].1 <= bonded[2].1,
        "{bonded:?}"
    );
    assert!(bonded[2].1 <= bonded[2].0);
    assert!(
        bonded[3].0 > bonded[2].0 && bonded[3].1 > bonded[2].1,
        "{bonded:?}"
    );
}

/// The rock-test example: an unbonded sample (make_sample), parallel bonds
/// (parallel_bonded) and the UCS test with crack tracking from `bond_break`
/// events (ucs with ss_wall.fis and fracture.p2fis), run unchanged.
#[test]
fn rock_testing_ucs_with_crack_tracking() {
    let Some(d) = examples() else { return };
    let dir = copy_of(&d.join("examples/rocktest"), "rocktest");
    let s = run_files_in(
        &dir,
        &[
            Path::new("make_sample.p2dat"),
            Path::new("parallel_bonded.p2dat"),
            Path::new("ucs.p2dat"),
        ],
    );
    let g = |n: &str| {
        let v = s.global(n).unwrap_or_else(|| panic!("global {n}"));
        v.as_float()
            .ok()
            .or_else(|| v.as_int().ok().map(|i| i as f64))
            .unwrap_or_else(|| panic!("{n}: {}", v.type_name()))
    };
    let (peak, cracks) = (g("peak_stress"), g("crack_num"));
    let w = s.world();
    let dfns = w.dfns();
    eprintln!(
        "ucs: peak {peak:.4e} Pa, {cracks} cracks, {} fractures in {:?}, {} fragments",
        dfns.fractures.len(),
        dfns.sets.iter().map(|d| &d.name).collect::<Vec<_>>(),
        dfns.fragment_count
    );
    // The bonds (pb_coh 50 MPa, pb_ten 10 MPa) carry a peak of the order
    // of their strengths; the test stops past the peak, at 70 % of it.
    assert!(peak > 5e6 && peak < 2e8, "{peak}");
    // Every break made one fracture, split into the two sets by mode.
    assert!(cracks > 10.0, "{cracks}");
    assert_eq!(dfns.fractures.len() as f64, cracks);
    let names: Vec<&str> = dfns.sets.iter().map(|d| d.name.as_str()).collect();
    assert!(names.iter().all(|n| n.starts_with("crack_")), "{names:?}");
    // Every 50 cracks the fragments were recomputed: the failed specimen
    // is in pieces.
    assert!(dfns.fragment_count > 1, "{}", dfns.fragment_count);
    let frags: std::collections::BTreeSet<u64> = dfns.fragment_of.values().copied().collect();
    assert_eq!(frags.len() as u64, dfns.fragment_count);
}

#[test]
fn hopper() {
    let Some(d) = examples() else { return };
    let f = d.join("tutorials/hopper/Hopper.p2dat");
    let s = run_in("hopper", &[&f]);
    let w = s.world();
    // It records results every 0.2 s over 25 s and replays them all.
    let files = w.results().files.len();
    assert!((124..=126).contains(&files), "{files} results");
    eprintln!(
        "hopper: {} balls, {files} results replayed",
        w.balls().len()
    );
    assert!(w.balls().len() > 100);
}

#[test]
fn burger_stress_relaxation() {
    let Some(d) = examples() else { return };
    let f = d.join("verifications/burger/stress_relaxation/burger.p2dat");
    let s = run_in("burger", &[&f]);
    // The file itself compares the force history with the closed form of
    // the Burger's model's relaxation and keeps the largest relative error.
    let e = s.global("errmax").expect("errmax").as_float().unwrap();
    eprintln!("burger relaxation: max relative error {:.3e} %", e * 100.0);
    assert!(e < 1e-3, "relaxation against the closed form: {e}");
}

/// Where a disc (I = m R²/2) set rolling at v0 = 1 m/s on a slope θ
/// (positive v0 uphill) is after time t, with friction μ and rolling
/// friction μr (moment μr R Fn): it slides until v = ωR, then rolls,
/// decelerated by gravity and the rolling moment, stops, and rolls back
/// down if μr < tan θ (the rolling moment then opposes the way back).
fn rolling_position(mu: f64, mur: f64, theta: f64, t: f64) -> f64 {
    let g = 9.81;
    let (gs, gc) = (g * theta.sin(), g * theta.cos());
    // Sliding: a = -(μ g cosθ + g sinθ); spin-up α R = 2 (μ - μr) g cosθ.
    let a_slide = -(mu * gc + gs);
    let spin = 2.0 * (mu - mur) * gc;
    let t1 = 1.0 / (-a_slide + spin);
    let (x1, v1) = (t1 + 0.5 * a_slide * t1 * t1, 1.0 + a_slide * t1);
    if t <= t1 {
        return t + 0.5 * a_slide * t * t;
    }
    // Rolling up: a = -(g sinθ + μr g cosθ) / (1 + 1/2).
    let a_up = -(gs + mur * gc) / 1.5;
    let t2 = v1 / -a_up;
    if t <= t1 + t2 {
        let s = t - t1;
        return x1 + v1 * s + 0.5 * a_up * s * s;
    }
    let x2 = x1 + v1 * t2 + 0.5 * a_up * t2 * t2;
    let a_down = -(gs - mur * gc) / 1.5;
    if a_down >= 0.0 {
        return x2;
    }
    let s = t - t1 - t2;
    x2 + 0.5 * a_down * s * s
}

#[test]
fn rolling_resistance_on_a_flat_surface() {
    let Some(d) = examples() else { return };
    let dir = d.join("verifications/rolling_resistance/flat_surface");
    let (_, work) = run_in_dir(
        "rolling",
        &[
            &dir.join("make_system.p2dat"),
            &dir.join("test_system.p2dat"),
        ],
    );
    let theta = 10f64.to_radians();
    for (case, mur, th, gone) in [
        ("horizontal-0", 0.0, 0.0, true),
        ("horizontal-1", 0.1, 0.0, false),
        ("horizontal-2", 0.1, 0.0, false),
        ("inclined-1", 0.1, theta, false),
        ("inclined-2", theta.tan(), theta, false),
    ] {
        let s = Session::new(Options {
            quiet: true,
            ..Default::default()
        });
        let save = work.join(format!("final-{case}.p2sav"));
        s.command(&format!("model restore '{}'", save.display()))
            .unwrap_or_else(|e| panic!("{case}: {e}"));
        let w = s.world();
        let want = rolling_position(0.8, mur, th, 1.5);
        if gone {
            // Without rolling friction the disc rolls past the domain's
            // edge at x = 1 before 1.5 s (closed form: x = {want}) and is
            // destroyed.
            assert!(want > 1.0);
            assert_eq!(w.balls().len(), 0, "{case}");
            eprintln!(
                "{case}: the disc left the domain (closed form x(1.5 s) = {want:.4} m > 1 m)"
            );
            continue;
        }
        let x = w.balls().pos[0].x;
        eprintln!("{case}: x(1.5 s) = {x:.5} m, closed form {want:.5} m");
        assert!((x - want).abs() < 0.01, "{case}: x {x} vs {want}");
    }
}

#[test]
fn granular_example_fish_translates() {
    let Some(d) = examples() else { return };
    let dir = d.join("examples/granular");
    let s = Session::new(Options {
        quiet: true,
        ..Default::default()
    });
    let mut n = 0;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "p2dat" || e == "p2fis"))
        .collect();
    files.sort();
    for f in &files {
        let src = std::fs::read_to_string(f).unwrap();
        match s.check_fish(&src) {
            Ok(names) => n += names.len(),
            Err(e) => panic!("{}: {e}", f.display()),
        }
    }
    eprintln!("granular example: {n} FISH functions translate");
    assert!(n >= 10);
}

/// The side walls' confining stress σ_xx and the top and bottom's σ_yy
/// (PFC's sign: compression negative), from the wall forces and the
/// box's size, as the example's `wsxx` and `wsyy` compute them.
fn box_stress(s: &Session) -> (f64, f64) {
    let w = s.world();
    let find = |n: &str| {
        w.walls()
            .iter()
            .find(|x| x.answers_to(n))
            .unwrap_or_else(|| panic!("no wall {n}"))
    };
    let (l, r, b, t) = (
        find("vesselLeft"),
        find("vesselRight"),
        find("vesselBottom"),
        find("vesselTop"),
    );
    let (wlx, wly) = (
        r.centroid().x - l.centroid().x,
        t.centroid().y - b.centroid().y,
    );
    (
        0.5 * (l.force_contact.x - r.force_contact.x) / wly,
        0.5 * (b.force_contact.y - t.force_contact.y) / wlx,
    )
}

/// Itasca's 2D granular example, `Doall.p2dat` unchanged: a loose and a
/// dense specimen made, compacted by the built-in wall servo to an
/// isotropic 0.5 MPa (`CompactSpecimen`: four servos whose targets a FISH
/// callback at 9.0 updates every cycle), a biaxial test on each with the
/// side servos holding the confinement, a load–unload test, a simple and
/// a pure shear test. The files call each other by relative names, so
/// they run from a copy of the folder in the test's own folder.
#[test]
fn granular_biaxial_example_runs_unchanged() {
    let Some(d) = examples() else { return };
    let dir = copy_of(&d.join("examples/granular"), "granular");
    run_files_in(&dir, &[Path::new("Doall.p2dat")]);
    for f in ["loose", "dense"] {
        let s = Session::new(Options {
            quiet: true,
            ..Default::default()
        });
        let iso = dir.join(format!("biaxial-iso{f}.p2sav"));
        s.command(&format!("model restore '{}'", iso.display()))
            .unwrap();
        let (sxx, syy) = box_stress(&s);
        eprintln!("{f}: isotropic sxx {sxx:.6e} syy {syy:.6e}");
        // The file's own stop test: both within 0.5 % of -5e5.
        for v in [sxx, syy] {
            assert!((v / -5e5 - 1.0).abs() <= 5e-3, "{f}: {sxx} {syy}");
        }
        let fin = dir.join(format!("biaxial-final{f}.p2sav"));
        s.command(&format!("model restore '{}'", fin.display()))
            .unwrap();
        let (sxx, syy) = box_stress(&s);
        eprintln!("{f}: after the biaxial test sxx {sxx:.6e} syy {syy:.6e}");
        // The side servos still hold the confinement at 7.5 % axial
        // strain; the axial stress is above it (a deviator).
        assert!((sxx / -5e5 - 1.0).abs() <= 0.01, "{f}: sxx {sxx}");
        assert!(syy < sxx, "{f}: syy {syy} against sxx {sxx}");
    }
    for f in ["biaxial-unload", "simpleshear-final", "pureshear-final"] {
        assert!(dir.join(format!("{f}.p2sav")).is_file(), "{f}");
    }
}
