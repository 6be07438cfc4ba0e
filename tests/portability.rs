//! Scripts and paths as PFC users on Windows write them (`src/platform.rs`):
//! CRLF line endings run exactly like LF ones (scripts, command files,
//! `-e`, error places), `\` separators name the same files on Linux
//! (`program call`, `run_file`, the command line, `program load` paths),
//! and plugin base names are tried with the platform's library file name.

use rpfc::script::Session;
use std::path::{Path, PathBuf};
mod common;
use common::{rpfc, run, session, temp_dir};

/// A rhai script touching every preprocessor path: `//` and block
/// comments, top-level `let`, a function with a command inside, `[expr]`,
/// `@name`, a `...` continuation, a PFC `;` comment, a multi-line
/// back-tick string and a multi-line block.
const RHAI: &str = "\
// settle a few discs
let r_min = 0.04;
let n = 30;
/* a block comment
   over two lines */
fn settle(cycles) {
    model cycle [cycles]
}
model new
model domain extent -1 1
model random 7
contact cmat default model linear property kn 1e5 ...
    ks 1e5 fric 0.5
wall generate box -0.5 0.5
ball generate number @n radius [r_min] 0.06 box -0.5 0.5 ; PFC comment
ball attribute density 2500 damp 0.7
model gravity 0 -9.81
let note = `two
lines`;
if ball.num() > 0 {
    settle(100);
}
settle(100);
let balls = ball.num();
";

/// The same model as a plain command file, with `&` continuation, a
/// comment line, a blank line and a trailing comment.
const P2DAT: &str = "\
; a PFC command file
model new
model domain extent -1 1
model random 7
contact cmat default model linear property kn 1e5 ks 1e5 &
    fric 0.5
wall generate box -0.5 0.5
ball generate number 30 radius 0.04 0.06 box -0.5 0.5   ; comment

ball attribute density 2500 damp 0.7
model gravity 0 -9.81
model cycle 200
";

fn crlf(s: &str) -> String {
    s.replace('\n', "\r\n")
}

/// Runs `file` in a fresh session; panics with the error.
fn run_file(file: &Path) -> Session {
    let s = session();
    let f = file.display().to_string();
    s.run_file(&f).unwrap_or_else(|e| panic!("{f}: {e}"));
    s
}

fn hash_and_balls(s: &Session) -> (u64, usize) {
    let w = s.world();
    (w.state_hash(), w.balls().len())
}

/// `path` written with `\` separators only (as on Windows).
fn backslashed(path: &Path) -> String {
    path.display().to_string().replace('/', "\\")
}

#[test]
fn crlf_scripts_give_the_same_model_as_lf_ones() {
    let dir = temp_dir("crlf");
    for (name, src) in [("settle.rhai", RHAI), ("settle.p2dat", P2DAT)] {
        let lf = dir.join(format!("lf-{name}"));
        let cr = dir.join(format!("crlf-{name}"));
        std::fs::write(&lf, src).unwrap();
        std::fs::write(&cr, crlf(src)).unwrap();
        assert!(std::fs::read(&cr).unwrap().contains(&b'\r'));
        let (a, b) = (run_file(&lf), run_file(&cr));
        let (ha, na) = hash_and_balls(&a);
        assert_eq!(na, 30, "{name}: the scene has its balls");
        assert!(a.world().contacts().list.iter().any(|c| c.active), "{name}");
        assert_eq!(hash_and_balls(&b), (ha, na), "{name}: CRLF differs from LF");
        if name.ends_with(".rhai") {
            for g in ["balls", "n", "note"] {
                let (x, y) = (a.global(g).unwrap(), b.global(g).unwrap());
                assert_eq!(x.to_string(), y.to_string(), "global {g}");
            }
            // The string's line break is the script's, not '\r\n'.
            assert_eq!(b.global("note").unwrap().to_string(), "two\nlines");
        }
        // A CRLF command file called from a script, too.
        let c = session();
        run(&c, &format!("program call '{}'", cr.display()));
        assert_eq!(hash_and_balls(&c), (ha, na), "{name} via program call");
    }
    // The rhai script and the command file build the same model.
    assert_eq!(
        hash_and_balls(&run_file(&dir.join("crlf-settle.rhai"))),
        hash_and_balls(&run_file(&dir.join("crlf-settle.p2dat")))
    );
}

#[test]
fn crlf_errors_have_the_same_place_and_text() {
    let dir = temp_dir("crlf-error");
    let src = "model new\nmodel domain extent -1 1\n  ball create radius -3\n";
    let mut shown = Vec::new();
    for (name, text) in [("lf.p2dat", src.to_string()), ("crlf.p2dat", crlf(src))] {
        std::fs::write(dir.join(name), text).unwrap();
        let e = session()
            .run_file(&dir.join(name).display().to_string())
            .unwrap_err();
        assert_eq!((e.line, e.col), (3, 22), "{e}");
        assert_eq!(
            e.text, "  ball create radius -3",
            "no '\\r' in the quoted line"
        );
        shown.push(e.to_string().replace(name, "FILE"));
    }
    assert_eq!(shown[0], shown[1]);
    // Source given directly (as the shell and `-e` do).
    let e = session()
        .run_source(&crlf("x = 1;\nball create radius [1"), "src", false)
        .unwrap_err();
    assert_eq!((e.line, e.col), (2, 20), "{e}");
}

#[test]
fn crlf_in_execute_commands_runs_like_lf() {
    let dir = temp_dir("crlf-e");
    let cmds = "model domain extent -1 1\nball create id 4 radius 0.1 position (0.2,0)\nball list";
    let (c1, o1, e1) = rpfc(&["-e", cmds], &dir);
    let (c2, o2, e2) = rpfc(&["-e", &crlf(cmds)], &dir);
    assert_eq!(c1, 0, "{e1}");
    assert_eq!((c2, &o2, &e2), (c1, &o1, &e1));
    assert!(o1.contains("1.0000e-1"), "{o1}");
}

#[test]
fn program_call_takes_backslash_paths() {
    let dir = temp_dir("backslash");
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(
        sub.join("setup.p2dat"),
        "model domain extent -1 1\nball create radius 0.1 position (0,0)\n",
    )
    .unwrap();
    std::fs::write(
        sub.join("more.rhai"),
        "ball create radius 0.1 position (0.5,0)\nlet more = 1;\n",
    )
    .unwrap();
    let cwd = std::env::current_dir().unwrap();
    let mut spellings = vec![
        // The folder as found, then Windows separators.
        (
            format!("{}\\sub\\setup.p2dat", dir.display()),
            format!("{}\\sub\\more.rhai", dir.display()),
        ),
        (
            backslashed(&sub.join("setup.p2dat")),
            backslashed(&sub.join("more.rhai")),
        ),
    ];
    // Relative to the current directory, all `\`.
    if let Ok(rel) = sub.strip_prefix(&cwd) {
        spellings.push((
            backslashed(&rel.join("setup.p2dat")),
            backslashed(&rel.join("more.rhai")),
        ));
    }
    for (p2dat, rhai) in &spellings {
        // From a script (the path goes through a rhai back-tick string) ...
        let s = session();
        run(
            &s,
            &format!("program call '{p2dat}'\nprogram call \"{rhai}\"\n"),
        );
        assert_eq!(s.world().balls().len(), 2, "{p2dat} {rhai}");
        assert_eq!(s.global("more").unwrap().as_int().unwrap(), 1);
        // ... from a command line, and through Session::run_file.
        let t = session();
        t.command(&format!("program call '{p2dat}'"))
            .unwrap_or_else(|e| panic!("{p2dat}: {e}"));
        t.run_file(rhai).unwrap_or_else(|e| panic!("{rhai}: {e}"));
        assert_eq!(t.world().balls().len(), 2, "{p2dat} {rhai}");
    }
    // A missing file is named as written.
    let missing = format!("{}\\sub\\none.p2dat", dir.display());
    let e = session()
        .command(&format!("program call '{missing}'"))
        .unwrap_err();
    assert_eq!(e.word, missing);
    assert!(e.expected.contains("no such file"), "{e}");
    let e = session().run_file(&missing).unwrap_err();
    assert_eq!(e.source, missing);
}

#[test]
fn command_line_file_and_out_folder_take_backslash_paths() {
    let dir = temp_dir("backslash-cli");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::create_dir_all(dir.join("res")).unwrap();
    std::fs::write(
        dir.join("sub").join("run.rhai"),
        "model domain extent -1 1\nprint(`dir ${out.dir()}`);\n",
    )
    .unwrap();
    // The output folder is named after the script, not after `sub\run`.
    let (c, o, e) = rpfc(&["sub\\run.rhai"], &dir);
    assert_eq!(c, 0, "{e}");
    assert_eq!(
        o.trim(),
        format!("dir {}", Path::new("out").join("run").display())
    );
    // `--out res\a` is folder `a` inside `res`.
    let (c, o, e) = rpfc(&["--out", "res\\a", "run", "sub\\run.rhai"], &dir);
    assert_eq!(c, 0, "{e}");
    assert_eq!(
        o.trim(),
        format!("dir {}", Path::new("res").join("a").display())
    );
    assert!(dir.join("res").join("a").is_dir());
}

#[test]
fn plugin_names_and_paths_follow_the_platform() {
    let names = rpfc::platform::plugin_file_names("mymodel");
    let native = libloading::library_filename("mymodel")
        .into_string()
        .unwrap();
    assert_eq!(names[0], "mymodel");
    assert_eq!(names[1], native, "the platform's spelling comes next");
    for other in ["libmymodel.so", "libmymodel.dylib", "mymodel.dll"] {
        assert!(names.iter().any(|n| n == other), "{other} in {names:?}");
    }

    // A base name is found as the platform's file name in RPFC_PLUGIN_PATH
    // (only this test of this binary touches the variable).
    let dir = temp_dir("plugin-path");
    let base = format!("rpfc_portability_{}", std::process::id());
    let file: PathBuf = dir.join(libloading::library_filename(&base));
    std::fs::write(&file, "not a library; resolve only finds it").unwrap();
    let saved = std::env::var_os("RPFC_PLUGIN_PATH");
    std::env::set_var("RPFC_PLUGIN_PATH", &dir);
    let found = rpfc::contact_models::plugin::resolve(&base);
    match saved {
        Some(v) => std::env::set_var("RPFC_PLUGIN_PATH", v),
        None => std::env::remove_var("RPFC_PLUGIN_PATH"),
    }
    assert_eq!(found.unwrap(), file);

    // A path with `\` separators is a path: that file, or an error naming
    // it as written.
    let got = rpfc::contact_models::plugin::resolve(&backslashed(&file)).unwrap();
    assert_eq!(
        std::fs::canonicalize(got).unwrap(),
        std::fs::canonicalize(&file).unwrap()
    );
    let e = rpfc::contact_models::plugin::resolve("no\\such\\libx.so").unwrap_err();
    assert_eq!(e.to_string(), "file 'no\\such\\libx.so' does not exist");
    let e = session()
        .command("program load contactmodel 'no\\such\\libx.so'")
        .unwrap_err();
    assert!(
        e.expected.contains("'no\\such\\libx.so' does not exist"),
        "{e}"
    );
}

/// A UTF-8 byte-order mark (Notepad's "UTF-8 with BOM") is not part of the
/// first line.
#[test]
fn a_byte_order_mark_is_skipped() {
    let dir = temp_dir("bom");
    let (lf, bom) = (dir.join("a.p2dat"), dir.join("b.p2dat"));
    std::fs::write(&lf, P2DAT).unwrap();
    std::fs::write(&bom, format!("\u{feff}{}", crlf(P2DAT))).unwrap();
    assert_eq!(
        hash_and_balls(&run_file(&bom)),
        hash_and_balls(&run_file(&lf))
    );
}

/// Files written and read by commands take `\` separators too: `model save`
/// and `model restore`, `ball export` and `ball import`, `history export`.
#[test]
fn commands_that_write_and_read_files_take_backslash_paths() {
    let dir = temp_dir("bs-files");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let bs = |name: &str| backslashed(&dir.join("sub").join(name));
    let s = session();
    run(&s, "model domain extent -1 1\nball create radius 0.1 position 0.2 0.3\nhistory interval 1\nmodel history mechanical time-total");
    for cmd in [
        format!("model save '{}'", bs("m")),
        format!("ball export file '{}'", bs("b.txt")),
        format!("history export file '{}'", bs("h")),
    ] {
        s.command(&cmd).unwrap_or_else(|e| panic!("{cmd}: {e}"));
    }
    for f in ["m.p2sav", "b.txt", "h.csv"] {
        assert!(dir.join("sub").join(f).is_file(), "{f} is in sub/");
    }
    let r = session();
    r.command(&format!("model restore '{}'", bs("m"))).unwrap();
    run(&r, "model domain extent -1 1");
    r.command(&format!("ball import file '{}'", bs("b.txt")))
        .unwrap();
    assert_eq!(r.world().balls().len(), 2, "restored ball and imported one");
}
