//! Fixtures of the quickstart scene and the peer benchmark bed, each after
//! 200 cycles (`tests/fixtures/scenes`), recorded at the commits of [`CURRENT`].
//! The same runs must give byte-identical `ball export`, `history export`
//! and `contact list`, and the saves written then must restore, to the
//! same exports and to the same continuation as a run that never stopped.
//! The saves of earlier fixture sets ([`EARLIER`]) must still restore to
//! the exports recorded with them.
//!
//! `RPFC_WRITE_FIXTURES=1 cargo test --release --test fixtures` writes the
//! files of the folders of [`CURRENT`] (only ever from the commit they are
//! named after; see `tests/fixtures/README.md`). Files over 100 kB are
//! stored gzipped (`NAME.gz`).

mod common;

use common::{session, temp_dir};
use rpfc::script::{Options, Session};
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Fixture files larger than this are stored gzipped.
const GZIP_OVER: usize = 100_000;

const BED_FILE: &str = "benches/data/settled-base-n10000.xyr";

/// Per scene, the commit whose results its fixtures are (the folder of
/// `tests/fixtures` they are in): the lever-arm moments and the 88-byte
/// contact record of a344f4d changed the last bits of the bed's results
/// and left the quickstart's as they were (tests/fixtures/README.md).
const CURRENT: &[(&str, &str)] = &[("quickstart", "f4e07bd"), ("bed", "a344f4d")];

/// Earlier fixture sets (scene, commit), kept as restore tests of their saves.
const EARLIER: &[(&str, &str)] = &[("bed", "f4e07bd")];

fn current(scene: &str) -> &'static str {
    CURRENT
        .iter()
        .find(|(s, _)| *s == scene)
        .map(|(_, c)| *c)
        .unwrap_or_else(|| panic!("no fixture set for {scene}"))
}

fn fixture_dir(commit: &str, scene: &str) -> PathBuf {
    Path::new("tests/fixtures").join(commit).join(scene)
}

/// A quiet session running a fixture scene, with its output folder in `out`.
fn run_scene(scene: &str, out: &Path) -> Session {
    let mut params = BTreeMap::new();
    params.insert("file".to_string(), BED_FILE.to_string());
    let s = Session::new(Options {
        params,
        out_dir: Some(out.to_path_buf()),
        quiet: true,
        ..Default::default()
    });
    let path = format!("tests/fixtures/scenes/{scene}.rhai");
    if let Err(e) = s.run_file(&path) {
        panic!("{path}: {e}");
    }
    s
}

fn command(s: &Session, line: &str) -> String {
    s.command(line).unwrap_or_else(|e| panic!("{line}: {e}"))
}

/// The three exports of a model, as files in `dir`; returns their paths.
fn export(s: &Session, dir: &Path) -> [PathBuf; 3] {
    let balls = dir.join("balls.txt");
    let hist = dir.join("history.csv");
    let contacts = dir.join("contacts.txt");
    command(s, &format!("ball export file '{}'", balls.display()));
    command(s, &format!("history export file '{}'", hist.display()));
    let list = command(s, "contact list");
    std::fs::write(&contacts, list + "\n").unwrap();
    [balls, hist, contacts]
}

/// Stores `src` as the fixture `dir/NAME` (or `dir/NAME.gz` when large).
fn record(src: &Path, dir: &Path) {
    let name = src.file_name().unwrap().to_string_lossy().to_string();
    let bytes = std::fs::read(src).unwrap();
    let _ = std::fs::remove_file(dir.join(&name));
    let _ = std::fs::remove_file(dir.join(format!("{name}.gz")));
    if bytes.len() > GZIP_OVER {
        let f = std::fs::File::create(dir.join(format!("{name}.gz"))).unwrap();
        let mut gz = flate2::write::GzEncoder::new(f, flate2::Compression::best());
        gz.write_all(&bytes).unwrap();
        gz.finish().unwrap();
    } else {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
}

/// The bytes of fixture `dir/NAME`, from `NAME.gz` when stored gzipped.
fn fixture(dir: &Path, name: &str) -> Vec<u8> {
    let gz = dir.join(format!("{name}.gz"));
    if gz.is_file() {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(std::fs::File::open(&gz).unwrap())
            .read_to_end(&mut out)
            .unwrap_or_else(|e| panic!("{}: {e}", gz.display()));
        return out;
    }
    let p = dir.join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn assert_same_file(got: &Path, fix: &Path) {
    let name = got.file_name().unwrap().to_string_lossy().to_string();
    let want = fix.join(&name);
    let g = std::fs::read(got).unwrap_or_else(|e| panic!("{}: {e}", got.display()));
    let w = fixture(fix, &name);
    if g != w {
        let (gs, ws) = (String::from_utf8_lossy(&g), String::from_utf8_lossy(&w));
        let line = gs
            .lines()
            .zip(ws.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(gs.lines().count().min(ws.lines().count()));
        panic!(
            "{} differs from the fixture {} (first at line {}):\n  got:  {}\n  want: {}",
            got.display(),
            want.display(),
            line + 1,
            gs.lines().nth(line).unwrap_or("<end>"),
            ws.lines().nth(line).unwrap_or("<end>")
        );
    }
}

fn writing() -> bool {
    std::env::var_os("RPFC_WRITE_FIXTURES").is_some_and(|v| v == "1")
}

/// Runs a scene and compares (or, when writing, records) its exports and save.
fn check_scene(scene: &str) {
    let out = temp_dir(scene);
    let s = run_scene(scene, &out);
    let files = export(&s, &out);
    let fix = fixture_dir(current(scene), scene);
    let save = out.join("save.p2sav");
    if writing() {
        std::fs::create_dir_all(&fix).unwrap();
        command(&s, &format!("model save '{}'", save.display()));
        for f in files.iter().chain([&save]) {
            record(f, &fix);
        }
        return;
    }
    for f in &files {
        assert_same_file(f, &fix);
    }

    // The recorded save restores to the same exports...
    let r = restore_fixture(&fix, &out);
    // ...and continues exactly as the run that never stopped.
    command(&s, "model cycle 30");
    command(&r, "model cycle 30");
    let (a, b) = (s.world().state_hash(), r.world().state_hash());
    assert_eq!(
        a, b,
        "{scene}: restored save and uninterrupted run differ after 30 more cycles"
    );
}

/// Restores the save of fixture set `fix` and requires the exports
/// recorded with it.
fn restore_fixture(fix: &Path, out: &Path) -> Session {
    let save = out.join("fixture.p2sav");
    std::fs::write(&save, fixture(fix, "save.p2sav")).unwrap();
    let r = session();
    command(&r, &format!("model restore '{}'", save.display()));
    let rdir = out.join("restored");
    std::fs::create_dir_all(&rdir).unwrap();
    for f in export(&r, &rdir) {
        assert_same_file(&f, fix);
    }
    r
}

#[test]
fn quickstart_scene_matches_the_fixtures() {
    check_scene("quickstart");
}

#[test]
fn bench_bed_matches_the_fixtures() {
    check_scene("bed");
}

#[test]
fn saves_of_earlier_fixture_sets_restore_to_their_exports() {
    for (scene, commit) in EARLIER {
        let out = temp_dir(&format!("{commit}-{scene}"));
        let r = restore_fixture(&fixture_dir(commit, scene), &out);
        // It cycles on from there.
        let before = r.world().state_hash();
        command(&r, "model cycle 5");
        assert_ne!(before, r.world().state_hash(), "{commit} {scene}");
    }
}

/// A version-2 save (written by commit f06ddaa from
/// `scenes/burger.rhai`) with `burger` contacts, from before the burger
/// rows grew by their cached step coefficients: it restores (the rows
/// widened, the coefficients recomputed) and its next 100 cycles give what
/// that rpfc printed (`continue.txt`) to rounding: the coefficients are the
/// thesis's algebra rounded differently, so the forces agree to about
/// 1e-12 of their size, not bit for bit.
#[test]
fn version_2_burger_save_restores_and_continues() {
    let dir = Path::new("tests/fixtures/v2-burger");
    let want = std::fs::read_to_string(dir.join("continue.txt")).unwrap();
    let field = |text: &str, key: &str| -> f64 {
        let mut it = text.split_whitespace();
        while let Some(w) = it.next() {
            if w == key {
                return it.next().unwrap().parse().unwrap();
            }
        }
        panic!("{key} missing in {text}")
    };
    let save = temp_dir("v2-burger").join("save.p2sav");
    std::fs::write(&save, fixture(dir, "save.p2sav")).unwrap();
    let s = session();
    command(&s, &format!("model restore '{}'", save.display()));
    command(&s, "model cycle 100");
    let got = {
        // The sums the scene printed, in its order (contact and ball order).
        let w = s.world();
        let f: f64 = w
            .contacts()
            .list
            .iter()
            .map(|c| c.fn_)
            .fold(0.0, |a, x| a + x);
        let b = w.balls();
        let (mut y, mut sw, mut wa) = (0.0, 0.0, 0.0);
        for i in 0..b.len() {
            y += b.pos[i].y;
            sw += b.spin[i];
            wa += b.spin[i].abs();
        }
        let n = w.contacts().len();
        format!("contacts {n} fn_sum {f} y_sum {y} spin_sum {sw} spin_abs {wa}")
    };
    assert_eq!(field(&got, "contacts"), field(&want, "contacts"), "{got}");
    let rel = |k: &str| (field(&got, k) - field(&want, k)).abs() / field(&want, k).abs();
    assert!(
        field(&want, "fn_sum") > 1.0,
        "the discs press on each other: {want}"
    );
    assert!(rel("fn_sum") < 1e-9, "{got}\nvs {want}");
    assert!(rel("y_sum") < 1e-12, "{got}\nvs {want}");
    assert!(rel("spin_abs") < 1e-8, "{got}\nvs {want}");
    let dw = (field(&got, "spin_sum") - field(&want, "spin_sum")).abs();
    assert!(dw < 1e-8 * field(&want, "spin_abs"), "{got}\nvs {want}");
}
