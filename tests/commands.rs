//! Integration tests of the command language (DESIGN §3): bad input gives a
//! clear, specific error and leaves the model as it was; no input panics;
//! keyword rules, PFC 5 spellings, help; save/restore; history export;
//! measurement circles (DESIGN §7).

use rpfc::command::{canonical, CmdError};
use rpfc::script::Session;
use std::panic::{catch_unwind, AssertUnwindSafe};
mod common;
use common::{run, session, temp_dir};

fn cmd_err(s: &Session, line: &str) -> CmdError {
    match s.command(line) {
        Ok(out) => panic!("'{line}' should fail, but gave Ok({out:?})"),
        Err(e) => e,
    }
}

/// A small settled-ish scene with balls, walls, contacts, CMAT, a measure
/// circle, a history and a callback-free cycle history.
const SCENE: &str = "\
model new
model domain extent -1 1
model random 7
contact cmat default model linear property kn 1e5 ks 1e5 fric 0.5
wall generate box -0.5 0.5
ball generate number 30 radius 0.04 0.06 box -0.5 0.5
ball attribute density 2500 damp 0.7
model gravity 0 -9.81
measure create id 1 position (0,-0.2) radius 0.25
history interval 5
model history mechanical time-total
ball history velocity-y id 1
model cycle 200
";

fn scene() -> Session {
    let s = session();
    run(&s, SCENE);
    let w = s.world();
    assert_eq!(w.balls().len(), 30);
    assert!(
        w.contacts().list.iter().any(|c| c.active),
        "the scene should have active contacts"
    );
    drop(w);
    s
}

/// Everything a command could change: the hash over the dynamic state and
/// the full serialised model (bodies, contacts, CMAT, generator, histories,
/// circles, callbacks), plus the rhai globals.
fn snapshot(s: &Session) -> (u64, String, usize, usize) {
    let w = s.world();
    (
        w.state_hash(),
        rpfc::output::save::encode(&w, serde_json::Value::Null).unwrap(),
        w.balls().len(),
        w.contacts().len(),
    )
}

fn assert_unchanged(s: &Session, before: &(u64, String, usize, usize), what: &str) {
    let after = snapshot(s);
    assert_eq!(before.0, after.0, "{what}: state hash changed");
    assert_eq!(before.2, after.2, "{what}: ball count changed");
    assert_eq!(before.3, after.3, "{what}: contact count changed");
    assert!(before.1 == after.1, "{what}: the saved model changed");
}

// ---------------------------------------------------------------- A. errors

#[test]
fn unknown_keyword_names_command_word_and_suggests() {
    let s = scene();
    let before = snapshot(&s);

    let e = cmd_err(&s, "ball generate nuber 10");
    assert_eq!(e.command, "ball generate");
    assert_eq!(e.word, "nuber");
    assert!(e.expected.contains("unknown keyword"), "{e}");
    assert!(e.expected.contains("number"), "{e}");
    assert_eq!(e.suggestion.as_deref(), Some("number"));
    assert!(e.to_string().contains("did you mean 'number'?"), "{e}");

    let e = cmd_err(&s, "balll list");
    assert_eq!(e.word, "balll");
    assert_eq!(e.suggestion.as_deref(), Some("ball"));

    let e = cmd_err(&s, "ball craete radius 0.1");
    assert_eq!(e.command, "ball");
    assert_eq!(e.word, "craete");
    assert_eq!(e.suggestion.as_deref(), Some("create"));

    let e = cmd_err(&s, "model cyclr 10");
    assert_eq!(e.suggestion.as_deref(), Some("cycle"));

    // A word far from every keyword gets no suggestion, but still an error.
    let e = cmd_err(&s, "ball generate zzzzzzzz 3");
    assert_eq!(e.suggestion, None);
    assert_eq!(e.word, "zzzzzzzz");

    // Extra input is refused, not ignored.
    let e = cmd_err(&s, "model cycle 10 20");
    assert_eq!(e.word, "20");
    assert!(e.expected.contains("unexpected extra input"), "{e}");
    assert_unchanged(&s, &before, "unknown keywords");
}

#[test]
fn missing_and_non_numeric_values() {
    let s = scene();
    let before = snapshot(&s);
    for (line, command) in [
        ("ball create radius", "ball create"),
        ("ball generate number", "ball generate"),
        ("model cycle", "model cycle"),
        ("measure create radius", "measure create"),
        ("ball attribute damp", "ball attribute"),
        ("contact cmat default model", "contact cmat default"),
    ] {
        let e = cmd_err(&s, line);
        assert_eq!(e.command, command, "{line}: {e}");
        assert_eq!(e.word, "", "{line}: {e}");
        assert!(e.expected.starts_with("missing value"), "{line}: {e}");
    }
    for (line, word) in [
        ("ball create radius abc position 0 0", "abc"),
        ("ball create position (a,b)", "(a,b)"),
        ("model cycle ten", "ten"),
        ("model cycle 2.5", "2.5"),
        ("model cycle -3", "-3"),
        ("model gravity 0 down", "down"),
        ("ball attribute density 'heavy'", "'heavy'"),
        ("history interval 0", "0"),
    ] {
        let e = cmd_err(&s, line);
        assert_eq!(e.word, word, "{line}: {e}");
        assert!(!e.expected.is_empty(), "{line}");
    }
    // 'ball generate' without 'number' says what is missing.
    let e = cmd_err(&s, "ball generate radius 0.01");
    assert!(e.expected.contains("number"), "{e}");
    assert_unchanged(&s, &before, "missing/non-numeric values");
}

#[test]
fn negative_and_out_of_range_values() {
    let s = scene();
    let before = snapshot(&s);
    let cases = [
        ("ball create radius -0.1 position 0 0", "-0.1", "positive"),
        ("ball create radius 0 position 0 0", "0", "positive"),
        ("ball attribute density -5", "-5", "positive"),
        ("ball attribute density 0", "0", "positive"),
        ("ball attribute radius -1 range id 1", "-1", "positive"),
        ("ball attribute damp -0.1", "-0.1", "zero or positive"),
        ("ball attribute radius multiply -1", "-1", "would become"),
        ("ball property 'kn' -1", "-1", "zero or positive"),
        ("wall property 'fric' -0.2", "-0.2", "zero or positive"),
        (
            "contact cmat default model linear property kn -1",
            "kn",
            "-1",
        ),
        ("contact property kn -1", "kn", "-1"),
        ("contact property fric -0.5", "fric", "-0.5"),
        ("ball generate number 5 radius -0.1", "-0.1", "positive"),
        (
            "ball generate number 5 radius 0.2 0.1",
            "0.2",
            "rmin > rmax",
        ),
        ("ball distribute porosity 1.5 radius 0.01", "1.5", "[0, 1)"),
        (
            "ball generate number 5 radius 0.01 box 1 -1",
            "1",
            "max > min",
        ),
        ("model domain extent 1 -1", "1", "upper bounds"),
        ("model mechanical timestep fix -1e-3", "-1e-3", "positive"),
        ("measure create radius -1", "-1", "positive"),
    ];
    for (line, word, needle) in cases {
        let e = cmd_err(&s, line);
        assert_eq!(e.word, word, "{line}: {e}");
        assert!(e.to_string().contains(needle), "{line}: {e}");
    }
    assert_unchanged(&s, &before, "negative values");
}

#[test]
fn generate_that_cannot_fit_creates_nothing() {
    let s = scene();
    let before = snapshot(&s);
    // 100 discs of radius 0.3 cannot fit in a 2 x 2 box; with `strict` this
    // is an error and nothing (not even the random generator) changes.
    let e = cmd_err(
        &s,
        "ball generate number 100 radius 0.3 box -1 1 tries 2000 strict",
    );
    assert_eq!(e.command, "ball generate");
    assert_eq!(e.word, "100");
    assert!(e.expected.contains("cannot hold 100 balls"), "{e}");
    assert!(e.expected.contains("nothing was created"), "{e}");
    assert_unchanged(&s, &before, "impossible generate");

    // The same generator then gives the same balls as a session where the
    // failed command never ran.
    let t = scene();
    s.command("ball generate number 3 radius 0.01 box 0.6 0.9 -0.9 0.9")
        .unwrap();
    t.command("ball generate number 3 radius 0.01 box 0.6 0.9 -0.9 0.9")
        .unwrap();
    assert_eq!(s.world().state_hash(), t.world().state_hash());
}

#[test]
fn huge_generate_count_fails_quickly() {
    // A count far beyond what fits must not loop over every requested id.
    let s = session();
    s.command("model domain extent -1 1").unwrap();
    let t = std::time::Instant::now();
    let e = cmd_err(
        &s,
        "ball generate number 1000000000000 radius 0.001 tries 10 strict",
    );
    assert!(e.expected.contains("cannot hold"), "{e}");
    assert_eq!(s.world().balls().len(), 0);
    // Without strict, the balls placed within the tries stay (as PFC).
    let out = s
        .command("ball generate number 1000000000000 radius 0.001 tries 10")
        .unwrap();
    assert!(out.starts_with("10 of 1000000000000"), "{out}");
    assert!(t.elapsed().as_secs_f64() < 5.0, "took {:?}", t.elapsed());
    assert_eq!(s.world().balls().len(), 10);
}

#[test]
fn bodies_need_a_domain() {
    let s = session();
    for line in [
        "ball create radius 0.1 position (0,0)",
        "ball generate number 3 radius 0.1 box -1 1",
        "ball distribute porosity 0.5 radius 0.1 box -1 1",
        "wall generate box -1 1",
    ] {
        let e = cmd_err(&s, line);
        assert!(e.expected.contains("domain"), "{line}: {e}");
        assert!(e.expected.contains("model domain extent"), "{line}: {e}");
    }
    assert_eq!(s.world().balls().len(), 0);
    assert_eq!(s.world().walls().len(), 0);
    // The rng is untouched, so a later generate is the same as a fresh one.
    s.command("model domain extent -1 1").unwrap();
    s.command("ball generate number 3 radius 0.1").unwrap();
    let t = session();
    t.command("model domain extent -1 1").unwrap();
    t.command("ball generate number 3 radius 0.1").unwrap();
    assert_eq!(s.world().state_hash(), t.world().state_hash());
    // A position outside the domain is refused too.
    let e = cmd_err(&s, "ball create radius 0.1 position (5,0)");
    assert!(e.expected.contains("outside the model domain"), "{e}");
}

#[test]
fn restore_of_missing_or_corrupt_files_keeps_the_model() {
    let dir = temp_dir("restore");
    let s = scene();
    run(&s, "let keep = 42;");
    let good = dir.join("good.p2sav");
    s.command(&format!("model save '{}'", good.display()))
        .unwrap();
    let before = snapshot(&s);

    let missing = dir.join("missing.p2sav");
    let e = cmd_err(&s, &format!("model restore '{}'", missing.display()));
    assert_eq!(e.command, "model restore");
    assert!(e.expected.contains("cannot read"), "{e}");

    let text = std::fs::read_to_string(&good).unwrap();
    let bad: Vec<(&str, String)> = vec![
        ("garbage", "this is not json \u{0}\u{1}\u{2}".to_string()),
        ("empty", String::new()),
        ("truncated", text[..text.len() / 2].to_string()),
        ("truncated-end", text[..text.len() - 1].to_string()),
        ("other-json", "{\"a\": [1, 2, 3]}".to_string()),
        (
            "wrong-format",
            text.replacen("\"rpfc-save\"", "\"other-save\"", 1),
        ),
        (
            "wrong-version",
            text.replacen(
                &format!("\"version\":{}", rpfc::output::save::VERSION),
                "\"version\":99",
                1,
            ),
        ),
    ];
    for (name, body) in bad {
        let p = dir.join(format!("{name}.p2sav"));
        std::fs::write(&p, body).unwrap();
        let e = cmd_err(&s, &format!("model restore '{}'", p.display()));
        assert_eq!(e.command, "model restore", "{name}");
        assert!(e.word.contains(name), "{name}: {e}");
        assert!(
            e.expected.contains("save") || e.expected.contains("version"),
            "{name}: {e}"
        );
        assert_unchanged(&s, &before, name);
    }
    // Binary garbage that is not UTF-8 either.
    let p = dir.join("binary.p2sav");
    std::fs::write(&p, [0xffu8, 0xfe, 0x00, 0x80, 0x81]).unwrap();
    cmd_err(&s, &format!("model restore '{}'", p.display()));
    assert_unchanged(&s, &before, "binary");
    assert_eq!(s.global("keep").unwrap().as_int().unwrap(), 42);
    // The good file still restores.
    s.command(&format!("model restore '{}'", good.display()))
        .unwrap();
    assert_unchanged(&s, &before, "good restore");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn history_export_to_unwritable_path() {
    let s = scene();
    let before = snapshot(&s);
    let e = cmd_err(&s, "history export '1' file '/nonexistent/dir/x.csv'");
    assert_eq!(e.command, "history export");
    assert_eq!(e.word, "/nonexistent/dir/x.csv");
    assert!(e.expected.contains("cannot write"), "{e}");
    // An unknown history name is named, with the list of known ones.
    let e = cmd_err(&s, "history export 'nope' file 'x.csv'");
    assert_eq!(e.word, "nope");
    assert!(e.expected.contains("histories: 1, 2"), "{e}");
    // No file name at all.
    let e = cmd_err(&s, "history export '1'");
    assert!(e.expected.contains("file"), "{e}");
    assert_unchanged(&s, &before, "history export");
}

#[test]
fn inline_expression_that_fails_in_rhai() {
    let s = scene();
    let before = snapshot(&s);
    let src = "let r = 0.05;\nball create radius [1/undefined_var] position 0 0";
    let e = s.run_source(src, "t.rhai", false).unwrap_err();
    assert_eq!((e.line, e.col), (2, 1), "{e}");
    assert!(e.msg.contains("undefined_var"), "{e}");
    // Type errors inside [] fail too, and so does a value that is not a number.
    let e = s
        .run_source("ball create radius [\"x\" - 1]", "t.rhai", false)
        .unwrap_err();
    assert_eq!(e.line, 1, "{e}");
    let e = s
        .run_source("ball create radius ['a'] position 0 0", "t.rhai", false)
        .unwrap_err();
    assert!(e.msg.contains("ball create"), "{e}");
    // A top-level let in the failing script is created, but the model is not.
    assert_unchanged(&s, &before, "[expr] failure");
}

#[test]
fn model_names_are_exact_with_suggestions() {
    let s = scene();
    let before = snapshot(&s);
    let e = cmd_err(&s, "contact cmat default model linearr");
    assert_eq!(e.command, "contact cmat default");
    assert_eq!(e.word, "linearr");
    assert!(e.expected.contains("known models"), "{e}");
    assert_eq!(e.suggestion.as_deref(), Some("linear"));
    // Names are never prefix-matched.
    let e = cmd_err(&s, "contact cmat default model lin");
    assert_eq!(e.word, "lin");
    let e = cmd_err(&s, "contact model linaer");
    assert_eq!(e.suggestion.as_deref(), Some("linear"));
    // Unknown property of a known model, with a suggestion.
    let e = cmd_err(&s, "contact cmat default model linear property kk 1e5");
    assert_eq!(e.word, "kk");
    assert!(e.expected.contains("properties"), "{e}");
    let e = cmd_err(&s, "contact cmat default model linear property fricc 0.3");
    assert_eq!(e.suggestion.as_deref(), Some("fric"));
    // Unknown event name for a callback.
    run(&s, "fn f(c) { }");
    let e = cmd_err(&s, "fish callback add @f event slip_chang");
    assert_eq!(e.suggestion.as_deref(), Some("slip_change"));
    // A callback function that does not exist.
    let e = cmd_err(&s, "fish callback add @nosuchfn 9.0");
    assert!(e.expected.contains("no function of that name"), "{e}");
    assert_unchanged(&s, &before, "model names");
    // Case of model names does not matter (names are exact, not case-exact).
    s.command("contact cmat default model LINEAR property kn 1")
        .unwrap();
}

/// Odd lines: each is Ok or Err, never a panic, and a failing one changes
/// nothing.
#[test]
fn odd_input_never_panics() {
    let long = format!("ball create radius {}", "9".repeat(5000));
    let many = "ball list ".repeat(500);
    let lines: Vec<String> = [
        "",
        " ",
        "\t",
        ";",
        ";comment only",
        "   ; indented comment",
        "ball",
        "model",
        "help ;",
        "ball create radius 'abc",
        "ball create radius \"abc",
        "ball group 'a\"b",
        "ball create position (1,2",
        "ball create position 1,2)",
        "ball create position ((1,2))",
        "ball create position (1 2 3)",
        "ball create position ()",
        "ball create position (,)",
        "ball create radius 1e400",
        "ball create radius -1e400",
        "ball create radius nan",
        "ball create radius NaN position 0 0",
        "ball create radius inf",
        "ball create radius 0.1 position nan nan",
        "ball create radius 0.1 position (inf, 0)",
        "ball create radius 1e-400 position 0 0",
        "ball attribute velocity (1e400, 0)",
        "ball attribute density nan",
        "model gravity nan",
        "model cycle 1e400",
        "model cycle nan",
        "model cycle 18446744073709551616",
        "model domain extent nan 1",
        "model domain extent -inf inf",
        "model domain extent -1e308 1e308",
        "model mechanical timestep fix nan",
        "measure create radius nan",
        "history interval 1e400",
        "ball generate number 1e400 radius 0.01",
        "ball generate number 5 radius 0.01 box -1e308 1e308",
        "ball distribute porosity nan radius 0.01",
        "ball distribute porosity 0.5 radius 0.01 box -1e308 1e308",
        "ball list range id 5 1",
        "ball list range id -1",
        "ball list range annulus center 0 0 radius 2 1",
        "ball list range not",
        "ball list range",
        "ball list range group",
        "ball list range union",
        "ball list range position-x 1 nan",
        "contact list range contact type",
        "contact cmat default type 'facet-ball' model linear",
        "contact cmat add 0 model linear range id 1",
        "contact cmat add 999999999 model linear range id 1",
        "contact cmat remove 0",
        "contact cmat remove 18446744073709551615",
        "contact method deformability emod -1",
        "contact method deformability emod 1e9 kratio nan",
        "contact cmat default model linear method deformability emod nan",
        "contact cmat default model linear property lin_mode 7",
        "contact cmat default model linear property lin_mode 0.5",
        "contact property kn nan",
        "model save ''",
        "model restore ''",
        "program call ''",
        "program call '/nonexistent/file.p2dat'",
        "program echo maybe",
        "fish callback add",
        "fish callback add @",
        "fish history",
        "history export file ''",
        "history delete 'nope'",
        "measure delete id 99",
        "measure modify id 99 radius 1",
        "ball import file '/nonexistent'",
        "ball export file '/nonexistent/dir/x'",
        "model ball ball ball",
        "ball ball",
        "ball create create",
        "ball 1 2 3",
        "1 2 3",
        "(1,2)",
        "'quoted'",
        "@f",
        "= = =",
        ",,,,",
        "...",
        "ball ...",
        "模型 new",
        "ball créate radius 0.1",
        "ball create radius 0.1 position 0.3 0.3 group 'sänd ✓'",
        "ball list range group '日本'",
        "ball generate number 2 radius 0.01 group 'ü' slot 'ß'",
        "ball ∑ 1",
        "ball create radius ٣",
        "help ball generate extra words",
        "help ∞",
        "help",
        "model list",
        "contact cmat list",
        "history list",
        "fish callback list",
        "ball list",
        "wall list",
        "measure list",
        "contact list",
        "program list plugins",
        "model cycle 1",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([long, many])
    .collect();

    let s = scene();
    for line in &lines {
        let before = snapshot(&s);
        let r = catch_unwind(AssertUnwindSafe(|| s.command(line)));
        match r {
            Err(_) => panic!("command panicked on {line:?}"),
            Ok(Err(e)) => {
                assert!(!e.to_string().is_empty());
                assert_unchanged(&s, &before, line);
            }
            Ok(Ok(_)) => {}
        }
        // The same line as script source, and in a plain command file.
        for all_commands in [false, true] {
            let r = catch_unwind(AssertUnwindSafe(|| {
                s.run_source(line, "odd.rhai", all_commands)
            }));
            if r.is_err() {
                panic!("run_source panicked on {line:?} (all_commands {all_commands})");
            }
        }
        // The model still cycles after each line.
        let r = catch_unwind(AssertUnwindSafe(|| s.command("model cycle 1")));
        assert!(r.is_ok(), "cycling panicked after {line:?}");
    }
    // Odd script text (rhai side and preprocessor).
    for src in [
        "ball create radius [",
        "ball create radius []",
        "ball create radius [[1]",
        "ball create radius [1]]",
        "ball create radius @",
        "ball create radius @1x",
        "ball create radius @nosuchname",
        "ball create group '`'",
        "ball create group 'a\\b' radius 0.01 position 0.2 0.2",
        "ball create group '${x}' radius 0.01 position 0.25 0.25",
        "model cycle 1 ...",
        "fn f( {",
        "}",
        "let",
        "let = 3",
        "let x = ;",
        "\"unterminated",
        "`unterminated",
        "/* unterminated",
        "for i in 0..2 {\nball list\n",
        "if true { model cycle 1 }}",
        "ball.find(1).radius = -1;",
        "ball.find(1).density = 0.0;",
        "ball.find(999).radius",
        "command(\"ball craete\")",
        "command(\"\")",
        "measure.find(1).porosity / 0",
        "ball.near(1e400, 0)",
        "vec(1, 2) + 3",
        "history.get(\"nope\")",
        "table.write(\"../escape.csv\", [\"a\"], [])",
        "\u{feff}model list",
        "model list\r",
        "model cycle 1\r\nmodel cycle 1\r\n",
    ] {
        let r = catch_unwind(AssertUnwindSafe(|| s.run_source(src, "odd.rhai", false)));
        assert!(r.is_ok(), "run_source panicked on {src:?}");
        let r = catch_unwind(AssertUnwindSafe(|| s.command("model cycle 1")));
        assert!(r.is_ok(), "cycling panicked after {src:?}");
    }
}

#[test]
fn rejected_non_finite_extents() {
    // A domain whose size overflows to infinity cannot be used for placing
    // balls; it is refused up front.
    let s = session();
    let e = cmd_err(&s, "model domain extent -1e308 1e308");
    assert!(e.expected.contains("finite"), "{e}");
    assert!(s.world().domain().is_none());
    s.command("model domain extent -1 1").unwrap();
    let e = cmd_err(&s, "ball generate number 5 radius 0.01 box -1e308 1e308");
    assert!(e.expected.contains("finite"), "{e}");
    let e = cmd_err(&s, "ball create radius 1e400");
    assert!(e.expected.contains("finite"), "{e}");
}

// ------------------------------------------------------- C. keyword rules

#[test]
fn abbreviations_case_and_exact_match() {
    let s = session();
    run(
        &s,
        "MODEL DOMAIN EXTENT -1 1\nball gen num 5 rad 0.1 box -1 1\nBall Attr Dens 2000",
    );
    {
        let w = s.world();
        assert_eq!(w.balls().len(), 5);
        assert!(w.balls().radius.iter().all(|&r| r == 0.1));
        assert!(w.balls().density.iter().all(|&d| d == 2000.0));
    }
    // The same command spelled out gives the same balls.
    let t = session();
    run(
        &t,
        "model domain extent -1 1\nball generate number 5 radius 0.1 box -1 1\nball attribute density 2000",
    );
    assert_eq!(s.world().state_hash(), t.world().state_hash());

    // Exact match wins over a prefix: 'position' is a prefix of 'position-x'.
    s.command("ball create radius 0.05 position 0.9 -0.9")
        .unwrap();
    let (x, y) = {
        let w = s.world();
        let i = w.balls().index_of(6).unwrap();
        (w.balls().pos[i].x, w.balls().pos[i].y)
    };
    assert_eq!((x, y), (0.9, -0.9));
    // 'velocity' is a prefix of 'velocity-x' and 'velocity-y'.
    s.command("ball attribute velocity (1,2) range id 6")
        .unwrap();
    {
        let w = s.world();
        let i = w.balls().index_of(6).unwrap();
        assert_eq!((w.balls().vel[i].x, w.balls().vel[i].y), (1.0, 2.0));
    }
    s.command("ball attr velocity-x 3 range id 6").unwrap();
    assert_eq!(
        s.eval("ball.find(6).vel_x").unwrap().as_float().unwrap(),
        3.0
    );

    // An ambiguous prefix is an error listing the candidates.
    let e = cmd_err(&s, "model s");
    assert!(e.expected.contains("ambiguous"), "{e}");
    for k in ["solve", "step", "save"] {
        assert!(e.expected.contains(k), "{e}");
    }
    // A prefix of a keyword and of keywords extending it means the stem
    // (DESIGN §3): `vel` is `velocity`, `pos` is `position`.
    s.command("ball attribute vel (4,5) range id 6").unwrap();
    {
        let w = s.world();
        let i = w.balls().index_of(6).unwrap();
        assert_eq!((w.balls().vel[i].x, w.balls().vel[i].y), (4.0, 5.0));
    }
    s.command("ball create id 7 rad 0.05 pos 0.5 -0.5").unwrap();
    let w = s.world();
    let i = w.balls().index_of(7).unwrap();
    assert_eq!((w.balls().pos[i].x, w.balls().pos[i].y), (0.5, -0.5));
}

#[test]
fn pfc5_spellings() {
    let a = session();
    run(
        &a,
        "new\ndomain extent -1 1\nset gravity 0 -9.81\ncmat default model linear property kn 1e5\n\
         ball create radius 0.1 position 0 0\nball attribute density 1000\ncycle 10",
    );
    let b = session();
    run(
        &b,
        "model new\nmodel domain extent -1 1\nmodel gravity 0 -9.81\n\
         contact cmat default model linear property kn 1e5\n\
         ball create radius 0.1 position 0 0\nball attribute density 1000\nmodel cycle 10",
    );
    {
        let (wa, wb) = (a.world(), b.world());
        assert_eq!(wa.step(), 10);
        assert_eq!((wa.gravity().x, wa.gravity().y), (0.0, -9.81));
        assert!(wa.cmat().defaults.iter().all(|d| d.is_some()));
        assert_eq!(wa.state_hash(), wb.state_hash());
    }
    // 'set timestep fix', 'solve aratio', 'restore'/'save'.
    run(&a, "set timestep fix 1e-4\nsolve aratio 1e-3 cycles 50");
    {
        let w = a.world();
        // One free ball under gravity: the ratio stays 1, so the cycle limit stops it.
        assert_eq!(w.step(), 60);
        assert_eq!(w.dt(), 1e-4);
    }
    let dir = temp_dir("pfc5");
    let f = dir.join("p5.sav");
    a.command(&format!("save '{}'", f.display())).unwrap();
    let h = a.world().state_hash();
    let c = session();
    c.command(&format!("restore '{}'", f.display())).unwrap();
    assert_eq!(c.world().state_hash(), h);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn help_for_every_command() {
    let s = session();
    let top = s.command("help").unwrap();
    for h in rpfc::command::spec::COMMANDS {
        let out = s
            .command(&format!("help {}", h.path))
            .unwrap_or_else(|e| panic!("help {}: {e}", h.path));
        assert!(out.contains(h.usage), "help {}: {out}", h.path);
        assert!(out.contains(h.text), "help {}: {out}", h.path);
        let fam = h.path.split(' ').next().unwrap();
        assert!(top.contains(fam), "'help' does not list {fam}");
        // Every listed command is dispatched: running it bare never fails
        // with 'unknown keyword' for its own words.
        let r = catch_unwind(AssertUnwindSafe(|| s.command(h.path)));
        match r {
            Err(_) => panic!("'{}' panicked", h.path),
            Ok(Err(e)) => {
                let words: Vec<&str> = h.path.split(' ').collect();
                assert!(
                    !(words.contains(&e.word.as_str()) && e.expected.contains("unknown keyword")),
                    "'{}' is in help but not dispatched: {e}",
                    h.path
                );
            }
            Ok(Ok(_)) => {}
        }
        // The canonical form of a listed path is the path itself.
        assert_eq!(canonical(h.path).unwrap(), h.path);
    }
    // A family lists its sub-commands.
    let out = s.command("help ball").unwrap();
    assert!(out.contains("ball generate") && out.contains("ball create"));
    // Abbreviations resolve as in commands; typos get a suggestion.
    let out = s.command("help bal generat").unwrap();
    assert!(out.starts_with("ball generate"), "{out}");
    let e = cmd_err(&s, "help ball genrate");
    assert!(e.expected.contains("did you mean 'ball generate'"), "{e}");
    let e = cmd_err(&s, "help zzz");
    assert!(e.expected.contains("no such command"), "{e}");
}

#[test]
fn canonical_expands_abbreviations() {
    assert_eq!(
        canonical("ball gen num 5 rad 0.1").unwrap(),
        "ball generate num 5 rad 0.1"
    );
    assert_eq!(
        canonical("BALL GEN number 5").unwrap(),
        "ball generate number 5"
    );
    assert_eq!(canonical("mod cyc 10").unwrap(), "model cycle 10");
    assert_eq!(canonical("cycle 10").unwrap(), "model cycle 10");
    assert_eq!(canonical("new").unwrap(), "model new");
    assert_eq!(
        canonical("set gravity 0 -9.81").unwrap(),
        "model gravity 0 -9.81"
    );
    assert_eq!(
        canonical("cmat default model linear").unwrap(),
        "contact cmat default model linear"
    );
    assert_eq!(
        canonical("solve aratio 1e-3").unwrap(),
        "model solve aratio 1e-3"
    );
    assert_eq!(
        canonical("hist exp '1' file 'a.csv'").unwrap(),
        "history export '1' file 'a.csv'"
    );
    assert_eq!(
        canonical("ball create position (1,2) ; comment").unwrap(),
        "ball create position (1,2)"
    );
    // Sub-commands the executor accepts are accepted here too, and
    // ambiguity is judged against the same list.
    assert_eq!(
        canonical("ball init density 1").unwrap(),
        "ball initialize density 1"
    );
    assert!(canonical("ball i").is_err(), "initialize or import");
    assert!(canonical("model s").is_err());
    assert!(canonical("modle new").is_err());
    assert!(canonical("ball create 'abc").is_err());
}

// ------------------------------------------------------ E. save / restore

const SAVE_SCENE: &str = "\
model new
model domain extent -1 1
model random 11
contact cmat default model linear property kn 2e5 ks 1e5 fric 0.4 dp_nratio 0.1
contact cmat add model linear property kn 4e5 ks 2e5 fric 0.2 range position-y -1 -0.2
wall generate box -0.5 0.5
ball generate number 40 radius 0.035 0.05 box -0.5 0.5
ball attribute density 2600 damp 0.3
ball property 'fric' 0.3
model gravity 0 -9.81
measure create id 1 position (0,-0.25) radius 0.2
measure create id 2 position (0,0.1) radius 0.15
history interval 7
model history mechanical time-total
ball history name 'vy1' velocity-y id 1
measure history name 'por' porosity id 1
measure history name 'syy' stress-yy id 1
fish history @probe
fish callback add @count 9.0
fish callback add @every3 40.5 interval 3
";

/// Generating after the restore checks the random generator was saved.
const GEN2: &str = "ball generate number 2 radius 0.02 box -0.45 0.45 0.3 0.45\n\
                    ball attribute density 2600 range id 41 42";

const SAVE_FUNCS: &str = "\
fn probe() { ball.find(2).pos_y * 10.0 }
fn count() { calls += 1; }
fn every3() { seen.push(mech.step); }
";

/// Runs the save/restore scene and returns the session.
fn save_scene() -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "let calls = 0;\nlet seen = [];\nlet label = \"run\";\nlet ratio = 0.25;\n{SAVE_FUNCS}{SAVE_SCENE}"
        ),
    );
    s
}

#[derive(Debug, PartialEq)]
struct Outcome {
    hash: u64,
    pos: Vec<(u64, u64)>,
    vel: Vec<(u64, u64)>,
    contacts: usize,
    hist: String,
    measures: Vec<u64>,
    cmat: String,
    calls: i64,
    seen: String,
    label: String,
    step: u64,
}

fn outcome(s: &Session) -> Outcome {
    let w = s.world();
    let mut measures = Vec::new();
    for m in w.measures() {
        for q in rpfc::model::records::measure::QUANTITIES {
            measures.push(m.quantity(&w, q).unwrap().to_bits());
        }
    }
    let hist = serde_json::to_string(&w.histories()).unwrap();
    let o = Outcome {
        hash: w.state_hash(),
        pos: w
            .balls()
            .pos
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect(),
        vel: w
            .balls()
            .vel
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect(),
        contacts: w.contacts().list.iter().filter(|c| c.active).count(),
        hist,
        measures,
        cmat: serde_json::to_string(&w.cmat()).unwrap(),
        calls: 0,
        seen: String::new(),
        label: String::new(),
        step: w.step(),
    };
    drop(w);
    Outcome {
        cmat: format!("{}\n{}", o.cmat, s.command("contact cmat list").unwrap()),
        calls: s.global("calls").unwrap().as_int().unwrap(),
        seen: format!("{:?}", s.global("seen").unwrap()),
        label: s.global("label").unwrap().into_string().unwrap(),
        ..o
    }
}

#[test]
fn save_restore_continues_bit_identically() {
    let dir = temp_dir("save");
    let file = dir.join("state.p2sav");
    let (k, rest) = (150, 120);

    // Uninterrupted.
    let a = save_scene();
    a.command(&format!("model cycle {}", k + rest)).unwrap();
    a.run_source(GEN2, "t", false).unwrap();
    a.command("model cycle 30").unwrap();

    // Interrupted at step k: save, then a fresh session restores and goes on.
    let b = save_scene();
    b.command(&format!("model cycle {k}")).unwrap();
    assert!(
        b.world().contacts().list.iter().any(|c| c.active),
        "the save must be made with contacts present"
    );
    run(&b, "label = \"saved\";");
    b.command(&format!("model save '{}'", file.display()))
        .unwrap();
    let at_save = outcome(&b);
    run(&b, "label = \"run\";");

    let c = session();
    // Functions are code, not state: a fresh session defines them again.
    run(&c, SAVE_FUNCS);
    c.command(&format!("model restore '{}'", file.display()))
        .unwrap();
    assert_eq!(outcome(&c), at_save, "restore reproduces the saved state");
    assert_eq!(c.global("ratio").unwrap().as_float().unwrap(), 0.25);
    assert_eq!(c.global("label").unwrap().into_string().unwrap(), "saved");
    run(&c, "label = \"run\";");
    c.command(&format!("model cycle {rest}")).unwrap();
    c.run_source(GEN2, "t", false).unwrap();
    c.command("model cycle 30").unwrap();

    let (oa, oc) = (outcome(&a), outcome(&c));
    assert_eq!(oa.step, (k + rest + 30) as u64);
    assert!(oa.calls == oa.step as i64, "count() ran every cycle");
    assert_eq!(oa, oc);

    // Saving does not perturb the session that saved.
    b.command(&format!("model cycle {rest}")).unwrap();
    b.run_source(GEN2, "t", false).unwrap();
    b.command("model cycle 30").unwrap();
    assert_eq!(outcome(&b), oa);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn restore_brings_back_the_callback_functions() {
    // A save keeps the script's functions with its callbacks and globals, so
    // a fresh session that restores it cycles on exactly like the first.
    let dir = temp_dir("cbmissing");
    let file = dir.join("s.p2sav");
    let a = save_scene();
    a.command("model cycle 3").unwrap();
    a.command(&format!("model save '{}'", file.display()))
        .unwrap();
    let c = session();
    c.command(&format!("model restore '{}'", file.display()))
        .unwrap();
    c.command("model cycle 5").unwrap();
    a.command("model cycle 5").unwrap();
    assert_eq!(c.world().step(), 8);
    assert_eq!(c.world().state_hash(), a.world().state_hash());
    assert_eq!(
        c.global("calls").unwrap().as_int().unwrap(),
        a.global("calls").unwrap().as_int().unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

// ------------------------------------------------------ F. history export

#[test]
fn history_export_csv() {
    let dir = temp_dir("hist");
    let s = session();
    run(
        &s,
        "model domain extent -10 10\n\
         ball create radius 0.1 position (0.5,0)\n\
         ball attribute density 1000 velocity-x 2.0\n\
         history interval 4\n\
         model history mechanical time-total\n\
         ball history velocity-x id 1\n\
         ball history name 'px' position-x id 1\n\
         model cycle 20",
    );
    let file = dir.join("h.csv");
    s.command(&format!(
        "history export '1' '2' 'px' vs '1' file '{}'",
        file.display()
    ))
    .unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[0], ["step", "time", "1", "1", "2", "px"]);
    assert_eq!(rows.len(), 1 + 5, "samples at steps 4, 8, 12, 16, 20");
    let time_total = s.world().time();
    for (k, r) in rows[1..].iter().enumerate() {
        let step: u64 = r[0].parse().unwrap();
        assert_eq!(step, 4 * (k as u64 + 1));
        let t: f64 = r[1].parse().unwrap();
        assert_eq!(r[2].parse::<f64>().unwrap(), t, "vs column = time-total");
        assert_eq!(r[3].parse::<f64>().unwrap(), t);
        // A free ball keeps its velocity exactly and moves at 2 m/s.
        assert_eq!(r[4].parse::<f64>().unwrap(), 2.0);
        let px: f64 = r[5].parse().unwrap();
        assert!(
            (px - (0.5 + 2.0 * t)).abs() < 1e-12,
            "{px} vs {}",
            0.5 + 2.0 * t
        );
        assert!(t > 0.0);
    }
    let last_t: f64 = rows[5][1].parse().unwrap();
    assert_eq!(last_t, time_total);
    // The values are written exactly (round-trip).
    let h = s.eval("history.get(\"px\")").unwrap();
    let arr = h.into_array().unwrap();
    assert_eq!(arr.len(), 5);
    let last = arr[4].clone().into_array().unwrap();
    assert_eq!(last[0].as_int().unwrap(), 20);
    assert_eq!(
        last[1].as_float().unwrap(),
        rows[5][5].parse::<f64>().unwrap()
    );

    // Without names: every history; without an extension: '.csv' is added.
    let stem = dir.join("all");
    s.command(&format!("history export file '{}'", stem.display()))
        .unwrap();
    let text = std::fs::read_to_string(dir.join("all.csv")).unwrap();
    assert_eq!(text.lines().next().unwrap(), "step,time,1,2,px");
    // The interval applies to histories added later, sampled on multiples.
    s.command("history interval 3").unwrap();
    s.command("model cycle 6").unwrap();
    let n = s
        .eval("history.get(\"1\").len()")
        .unwrap()
        .as_int()
        .unwrap();
    assert_eq!(n, 5 + 2, "steps 21 and 24");
    // Purge clears samples; delete removes.
    s.command("history purge").unwrap();
    assert_eq!(s.world().histories().list[0].values.len(), 0);
    s.command("history delete 'px'").unwrap();
    assert_eq!(s.world().histories().list.len(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

// ------------------------------------------------ G. measurement circles

/// Hexagonal lattice of discs of radius r with centre spacing d, about the
/// origin, `n` discs per row and `n` rows.
fn hex_lattice(s: &Session, r: f64, d: f64, n: i64) {
    run(
        s,
        &format!(
            "model new\nmodel domain extent -{e} {e}\n\
             let r = {r:?}; let d = {d:?}; let n = {n};\n\
             for j in 0..n {{\n\
               for i in 0..n {{\n\
                 let x = (i - n / 2) * d + (j % 2) * d / 2.0;\n\
                 let y = (j - n / 2) * d * sqrt(3.0) / 2.0;\n\
                 ball create radius @r position [x] [y]\n\
               }}\n\
             }}\n",
            e = (n as f64 + 2.0) * d
        ),
    );
    assert_eq!(s.world().balls().len(), (n * n) as usize);
}

#[test]
fn porosity_of_a_hexagonal_lattice() {
    let s = session();
    let r = 1.0;
    hex_lattice(&s, r, 2.0 * r, 30);
    let exact = 1.0 - std::f64::consts::PI / (2.0 * 3f64.sqrt());
    assert!((exact - 0.0931).abs() < 1e-4);
    // Circles well inside the lattice (it spans about ±30 in x, ±26 in y).
    // Partial areas are exact, so the only error is how the circle cuts the
    // pattern. A sweep of 400 centres over one lattice cell gave worst
    // errors of 0.0059 (R = 5 r), 0.0012 (R = 10 r) and 0.00085 (R = 15 r);
    // the tolerances below are those with some margin.
    for (k, (cx, cy, rad)) in [
        (0.0, 0.0, 10.0),
        (0.37, -0.81, 10.0),
        (1.0, 0.5, 10.0),
        (-2.3, 1.7, 10.0),
        (0.2, 0.3, 15.0),
    ]
    .iter()
    .enumerate()
    {
        s.command(&format!(
            "measure create id {} position ({cx},{cy}) radius {rad}",
            k + 1
        ))
        .unwrap();
        let n = s
            .eval(&format!("measure.find({}).porosity", k + 1))
            .unwrap()
            .as_float()
            .unwrap();
        let tol = if *rad >= 15.0 { 0.0015 } else { 0.002 };
        assert!(
            (n - exact).abs() < tol,
            "circle {k}: porosity {n} vs {exact} (tolerance {tol})"
        );
    }
    // Averaged over centres spread evenly over one lattice cell (2r x √3 r,
    // one disc per cell) the boundary effects cancel: with 8 x 8 midpoints
    // and R = 5 r the mean is within 1.2e-5 of the exact value.
    let src = "let m = 8; let sum = 0.0;\n\
               for a in 0..m { for b in 0..m {\n\
                 let cx = 2.0 * (a + 0.5) / m; let cy = sqrt(3.0) * (b + 0.5) / m;\n\
                 measure create id 99 position ([cx],[cy]) radius 5.0\n\
                 sum += measure.find(99).porosity;\n\
                 measure delete id 99\n\
               } }\n\
               let mean = sum / (m * m);";
    run(&s, src);
    let mean = s.global("mean").unwrap().as_float().unwrap();
    assert!((mean - exact).abs() < 5e-5, "mean {mean} vs {exact}");
    // A circle inside one disc is solid; one in empty space is void.
    s.command("measure create id 10 position (1,0) radius 0.5")
        .unwrap();
    let n = s
        .eval("measure.find(10).porosity")
        .unwrap()
        .as_float()
        .unwrap();
    assert!(n.abs() < 1e-12, "{n}");
    s.command(&format!(
        "measure create id 11 position ({},0) radius 0.5",
        31.0 * 2.0
    ))
    .unwrap();
    let n = s
        .eval("measure.find(11).porosity")
        .unwrap()
        .as_float()
        .unwrap();
    assert_eq!(n, 1.0);
}

#[test]
fn coordination_six_inside_a_hexagonal_lattice() {
    let s = session();
    let r = 1.0;
    // A tiny overlap so contacts are active (gap < 0).
    let d = 2.0 * r * (1.0 - 1e-7);
    hex_lattice(&s, r, d, 16);
    run(
        &s,
        "contact cmat default model linear property kn 1e6\n\
         ball attribute density 1000\n\
         ball attribute density 2500\n\
         ball fix velocity spin\n\
         model clean\n\
         model cycle 1",
    );
    {
        let w = s.world();
        let active = w.contacts().list.iter().filter(|c| c.active).count();
        // 16 x 16 hexagonal patch: 3n² - 4n + 1 neighbour pairs.
        assert_eq!(active, 3 * 16 * 16 - 4 * 16 + 1);
        assert!(w
            .contacts()
            .list
            .iter()
            .all(|c| c.gap < 0.0 && c.gap > -1e-6));
    }
    s.command("measure create id 1 position (0.3,0.2) radius 6")
        .unwrap();
    let c = s
        .eval("measure.find(1).coordination")
        .unwrap()
        .as_float()
        .unwrap();
    assert_eq!(c, 6.0);
    // Porosity with the (tiny) overlaps subtracted stays near the lattice value.
    let n = s
        .eval("measure.find(1).porosity")
        .unwrap()
        .as_float()
        .unwrap();
    let exact = 1.0 - std::f64::consts::PI / (2.0 * 3f64.sqrt());
    assert!((n - exact).abs() < 0.01, "{n}");
    // A circle over the whole patch sees the lower coordination of the edges:
    // mean = 2 * pairs / balls.
    s.command("measure create id 2 position (0,0) radius 100")
        .unwrap();
    let c = s
        .eval("measure.find(2).coordination")
        .unwrap()
        .as_float()
        .unwrap();
    let pairs = (3 * 16 * 16 - 4 * 16 + 1) as f64;
    assert!((c - 2.0 * pairs / 256.0).abs() < 1e-12, "{c}");
}

#[test]
fn stress_of_two_pressed_discs() {
    // Two discs of radius 0.1 along a direction at 30°, overlapping by δ,
    // fixed in place; linear model, absolute mode: Fn = kn δ.
    let (r, delta, kn) = (0.1_f64, 1e-3_f64, 1e6_f64);
    let th = 30f64.to_radians();
    let (cx, cy) = (0.05, -0.02);
    let half = r - delta / 2.0;
    let (nx, ny) = (th.cos(), th.sin());
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             contact cmat default model linear property kn {kn:e} ks 0\n\
             ball create id 1 radius {r} position ({:?},{:?})\n\
             ball create id 2 radius {r} position ({:?},{:?})\n\
             ball attribute density 1000\n\
             ball attribute density 2500\n\
         ball fix velocity spin\n\
             model cycle 1\n\
             measure create id 1 position ({cx},{cy}) radius 0.5",
            cx - half * nx,
            cy - half * ny,
            cx + half * nx,
            cy + half * ny
        ),
    );
    let fnorm = s
        .eval("contact.list()[0].force_normal")
        .unwrap()
        .as_float()
        .unwrap();
    let dist = {
        let w = s.world();
        (w.balls().pos[1] - w.balls().pos[0]).length()
    };
    assert!(
        (fnorm - kn * (2.0 * r - dist)).abs() < 1e-6 * fnorm,
        "{fnorm}"
    );
    assert!((fnorm - kn * delta).abs() < 1e-6 * kn * delta, "{fnorm}");
    let area = std::f64::consts::PI * 0.25;
    // σ = −(1/A) Σ F⊗L with F = Fn n (on end 2), L = d n (end 1 → end 2).
    let k = fnorm * dist / area;
    let get = |q: &str| {
        s.eval(&format!("measure.find(1).{q}"))
            .unwrap()
            .as_float()
            .unwrap()
    };
    let (sxx, syy, sxy) = (get("stress_xx"), get("stress_yy"), get("stress_xy"));
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * k;
    assert!(close(sxx, -k * nx * nx), "sxx {sxx} vs {}", -k * nx * nx);
    assert!(close(syy, -k * ny * ny), "syy {syy} vs {}", -k * ny * ny);
    assert!(close(sxy, -k * nx * ny), "sxy {sxy} vs {}", -k * nx * ny);
    assert!(sxx < 0.0 && syy < 0.0, "compression is negative");
    // A circle that misses the contact point sees no stress.
    s.command("measure create id 2 position (0.8,0.8) radius 0.1")
        .unwrap();
    assert_eq!(
        s.eval("measure.find(2).stress_xx")
            .unwrap()
            .as_float()
            .unwrap(),
        0.0
    );
    // Trace check against the ball-side sum: σxx + σyy = −Fn d / A.
    assert!(close(sxx + syy, -k));
}

#[test]
fn strain_rate_of_a_linear_velocity_field() {
    let s = session();
    // v = L·x + v0 with L = [[a, b], [c, d]].
    let (a, b, c, d) = (0.3, -0.7, 0.2, -0.45);
    run(
        &s,
        &format!(
            "model domain extent -5 5\n\
             let k = 0;\n\
             for j in 0..9 {{ for i in 0..9 {{\n\
               let x = -2.0 + 0.5 * i + 0.01 * j; let y = -2.0 + 0.5 * j + 0.003 * i * i;\n\
               ball create radius 0.1 position [x] [y]\n\
             }} }}\n\
             for bb in ball.list() {{\n\
               let p = bb.pos;\n\
               let vx = {a} * p.x + {b} * p.y + 0.11;\n\
               let vy = {c} * p.x + {d} * p.y - 0.05;\n\
               ball attribute velocity ([vx],[vy]) range id [bb.id]\n\
             }}\n\
             measure create id 1 position (0.1,-0.2) radius 1.6\n\
             measure create id 2 position (0,0) radius 100"
        ),
    );
    // Velocities were set by the command (not by a rhai setter).
    let v = s.eval("ball.find(1).vel").unwrap();
    let v: rpfc::math::Vec2 = v.cast();
    let p: rpfc::math::Vec2 = s.eval("ball.find(1).pos").unwrap().cast();
    assert!((v.x - (a * p.x + b * p.y + 0.11)).abs() < 1e-12);
    for id in [1, 2] {
        let get = |q: &str| {
            s.eval(&format!("measure.find({id}).{q}"))
                .unwrap()
                .as_float()
                .unwrap()
        };
        let (exx, eyy, exy) = (
            get("strainrate_xx"),
            get("strainrate_yy"),
            get("strainrate_xy"),
        );
        assert!((exx - a).abs() < 1e-12, "circle {id}: exx {exx}");
        assert!((eyy - d).abs() < 1e-12, "circle {id}: eyy {eyy}");
        assert!(
            (exy - 0.5 * (b + c)).abs() < 1e-12,
            "circle {id}: exy {exy}"
        );
    }
    // Rigid rotation has zero strain rate.
    run(
        &s,
        "for bb in ball.list() { let p = bb.pos; bb.vel = vec(-0.4 * p.y, 0.4 * p.x); }",
    );
    for q in ["strainrate_xx", "strainrate_yy", "strainrate_xy"] {
        let v = s
            .eval(&format!("measure.find(1).{q}"))
            .unwrap()
            .as_float()
            .unwrap();
        assert!(v.abs() < 1e-12, "{q} {v}");
    }
}

/// `contact history`: the normal force of a pressed pair equals kn·δ
/// (linear model, reference §6.1) at every sample, and a missing id is refused.
#[test]
fn contact_history_records_normal_force() {
    let s = rpfc::script::Session::new(rpfc::script::Options {
        quiet: true,
        ..Default::default()
    });
    s.run_source(
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e5\n\
         ball create id 1 radius 0.1 position (0,0)\n\
         ball create id 2 radius 0.1 position (0.199,0)\n\
         ball attribute density 1000\n\
         ball attribute density 2500\n\
         ball fix velocity spin\n\
         model clean\n\
         history interval 1\n\
         contact history name 'fn' force-normal id 1\n\
         model cycle 5",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    let h = &w.histories().list[w.histories().find("fn").unwrap()];
    assert_eq!(h.values.len(), 5);
    for v in &h.values {
        assert!((v - 1e5 * 0.001).abs() < 1e-9, "Fn = {v}");
    }
    drop(w);
    let e = s.command("contact history force-normal id 99").unwrap_err();
    assert_eq!(e.word, "99");
}

/// `ball generate ... gauss [f]` (reference §2): radii from a Gaussian with
/// mean μ = (rlo+rhi)/2 and standard deviation σ = (rhi−rlo)/2, redrawn
/// below f·rlo, i.e. a normal truncated at α = (f·rlo − μ)/σ = −1.5 here:
/// mean μ + σλ and σ√(1 + αλ − λ²), λ = φ(α)/(1 − Φ(α)) = 0.138812
/// (φ(−1.5) = 0.129518, Φ(−1.5) = 0.066807). Sample of 2000: mean within 4
/// standard errors, standard deviation within 10 %.
#[test]
fn generate_gauss_radii() {
    let s = session();
    run(
        &s,
        "model domain extent -10 10\nball generate number 2000 radius 0.01 0.03 gauss 0.5 box -10 10",
    );
    let w = s.world();
    let r = &w.balls().radius;
    let n = r.len() as f64;
    let mean = r.iter().sum::<f64>() / n;
    let sd = (r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let (alpha, lambda) = (-1.5f64, 0.138812f64);
    let mean_t = 0.02 + 0.01 * lambda;
    let sd_t = 0.01 * (1.0 + alpha * lambda - lambda * lambda).sqrt();
    assert!(
        (mean - mean_t).abs() < 4.0 * sd_t / n.sqrt(),
        "mean {mean} vs {mean_t}"
    );
    assert!((sd - sd_t).abs() < 0.1 * sd_t, "sd {sd} vs {sd_t}");
    assert!(
        r.iter().all(|&x| x >= 0.5 * 0.01),
        "a radius below the cutoff"
    );
}

/// `ball distribute` (reference §2): balls are added until their area
/// (ignoring overlaps) reaches (1 − porosity)·box area, so the total exceeds
/// the target by less than one ball; with bins, each bin's share follows its
/// volume fraction within one ball of that bin, and the radii stay in range.
#[test]
fn distribute_reaches_the_target_area() {
    use std::f64::consts::PI;
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         ball distribute porosity 0.3 radius 0.02 0.03 box -0.5 0.5",
    );
    let w = s.world();
    let area: f64 = w.balls().radius.iter().map(|r| PI * r * r).sum();
    let target = 0.7 * 1.0;
    assert!(
        area >= target && area - target < PI * 0.03 * 0.03,
        "area {area}"
    );
    assert!(w.balls().radius.iter().all(|&r| (0.02..=0.03).contains(&r)));
    assert!(w
        .balls()
        .pos
        .iter()
        .all(|p| p.x.abs() <= 0.5 && p.y.abs() <= 0.5));
    drop(w);
    let t = session();
    run(
        &t,
        "model domain extent -1 1\n\
         ball distribute porosity 0.5 box -1 1 number-bins 2 ...\n\
           bin 1 radius 0.01 0.02 volume-fraction 0.25 group 'fine' ...\n\
           bin 2 radius 0.04 0.05 volume-fraction 0.75 group 'coarse'",
    );
    let w = t.world();
    let (mut fine, mut coarse) = (0.0, 0.0);
    for i in 0..w.balls().len() {
        let a = PI * w.balls().radius[i] * w.balls().radius[i];
        match w.balls().group_name(i) {
            "fine" => {
                assert!((0.01..=0.02).contains(&w.balls().radius[i]));
                fine += a
            }
            "coarse" => {
                assert!((0.04..=0.05).contains(&w.balls().radius[i]));
                coarse += a
            }
            g => panic!("unexpected group '{g}'"),
        }
    }
    let total = 0.5 * 4.0;
    assert!(
        fine >= 0.25 * total && fine - 0.25 * total < PI * 0.02 * 0.02,
        "fine {fine}"
    );
    assert!(
        coarse >= 0.75 * total && coarse - 0.75 * total < PI * 0.05 * 0.05,
        "coarse {coarse}"
    );
}

/// `ball export` then `ball import` reproduces positions and radii exactly
/// (shortest round-trip formatting), `#` comments are skipped.
#[test]
fn export_import_round_trip() {
    let dir = temp_dir("io");
    let f = dir.join("b.xyr");
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             ball generate number 50 radius 0.01 0.03 box -0.9 0.9\n\
             ball export file '{}'",
            f.display()
        ),
    );
    let t = session();
    run(
        &t,
        &format!(
            "model domain extent -1 1\nball import file '{}' group 'imp'",
            f.display()
        ),
    );
    let (a, b) = (s.world(), t.world());
    assert_eq!(a.balls().len(), b.balls().len());
    for i in 0..a.balls().len() {
        assert_eq!(a.balls().pos[i], b.balls().pos[i]);
        assert_eq!(a.balls().radius[i], b.balls().radius[i]);
        assert_eq!(b.balls().group_name(i), "imp");
    }
}

/// Any number of the quantity tables selects in a range (model/range.rs):
/// balls by a velocity component, walls by a position component, contacts
/// by normal force; new balls and CMAT entries refuse quantities (there is
/// nothing to read yet), and PFC's own elements keep their abbreviations.
#[test]
fn ranges_select_by_quantity() {
    let s = session();
    run(
        &s,
        "model new\nmodel domain extent -1 1\n\
         ball create id 1 radius 0.05 position (-0.5,0)\n\
         ball create id 2 radius 0.05 position (0,0)\n\
         ball create id 3 radius 0.05 position (0.5,0)\n\
         ball attribute velocity-x 2 range id 2\n\
         ball attribute velocity-x -3 range id 3\n\
         ball attribute damp 0.25 range velocity-x 1 5\n\
         ball attribute damp 0.5 range xvelocity -1 -5\n\
         ball attribute density 900 range velocity 2.5 10\n",
    );
    let damp_density = |id: u64| {
        let w = s.world();
        let i = w.balls().index_of(id).unwrap();
        (w.balls().damp[i], w.balls().density[i])
    };
    let d1 = damp_density(1);
    assert_ne!(d1.0, 0.25);
    assert_ne!(d1.0, 0.5);
    assert_ne!(d1.1, 900.0);
    assert_eq!(damp_density(2).0, 0.25);
    assert_ne!(damp_density(2).1, 900.0);
    assert_eq!(damp_density(3), (0.5, 900.0));
    // `not` flips a quantity element like any other.
    run(&s, "ball attribute damp 0.125 range velocity-x 1 5 not");
    assert_eq!(damp_density(1).0, 0.125);
    assert_eq!(damp_density(2).0, 0.25);
    assert_eq!(damp_density(3).0, 0.125);

    run(
        &s,
        "wall create vertices (-0.9,-0.9) (0.9,-0.9) name 'floor'\n\
             wall create vertices (-0.9,0.9) (0.9,0.9) name 'roof'\n\
             wall attribute velocity-y -1 range position-y 0.5 1",
    );
    let floor_roof = {
        let w = s.world();
        let v = |n: &str| w.walls().iter().find(|k| k.name == n).unwrap().vel.y;
        (v("floor"), v("roof"))
    };
    assert_eq!(floor_roof, (0.0, -1.0));

    // Contacts by normal force: two overlapping pairs, one pressed harder.
    let c = session();
    run(
        &c,
        "model new\nmodel domain extent -1 1\n\
         contact cmat default model linear property kn 1e5 ks 1e5\n\
         ball create id 1 radius 0.1 position (-0.5,0)\n\
         ball create id 2 radius 0.1 position (-0.31,0)\n\
         ball create id 3 radius 0.1 position (0.5,0)\n\
         ball create id 4 radius 0.1 position (0.65,0)\n\
         ball attribute density 2500\n\
         ball fix velocity spin\n\
         model cycle 1\n\
         contact property fric 0.75 range force-normal 3000 1e9\n",
    );
    let n = c.eval("contact.list().len()").unwrap().as_int().unwrap();
    assert_eq!(n, 2);
    for k in 0..n {
        let end = c.eval(&format!("contact.list()[{k}].id1")).unwrap();
        let f = c
            .eval(&format!("contact.list()[{k}].prop(\"fric\")"))
            .unwrap();
        let (end, f) = (end.as_int().unwrap(), f.as_float().unwrap());
        // Overlap 0.05 m × 1e5 N/m = 5000 N passes; 0.01 m gives 1000 N.
        assert_eq!(f == 0.75, end == 3, "contact from ball {end}: fric {f}");
    }

    for (line, word) in [
        (
            "ball generate number 3 radius 0.01 range velocity-x 0 1",
            "velocity-x",
        ),
        (
            "contact cmat add model linear range force-normal 0 1",
            "force-normal",
        ),
        ("ball list range velocity-x 0", "velocity-x"),
        ("ball list range weight 0 1", "weight"),
        ("wall list range radius 0 1", "radius"),
    ] {
        let e = cmd_err(&s, line);
        assert!(e.to_string().contains(word), "{line}: {e}");
    }
    // An unknown word lists the quantities too.
    let e = cmd_err(&s, "ball list range weight 0 1");
    assert!(e.expected.contains("ball quantity: position"), "{e}");
    // PFC's elements still abbreviate; quantities are spelled out.
    assert!(s.command("ball list range rad 0 1").is_ok());
    assert!(s.command("ball list range posi-x -1 1").is_ok());
}

/// `range group 'a'` selects a contact with one end in the group, `matches
/// 2` only one with both; a wall is in a group by its name.
#[test]
fn contact_group_ranges_count_ends() {
    let s = session();
    run(
        &s,
        "model new\nmodel domain extent -1 1\n\
         contact cmat default model linear property kn 1e5 ks 1e5\n\
         wall create vertices (-0.9,-0.2) (0.9,-0.2) name 'floor'\n\
         ball create id 1 radius 0.1 position (-0.19,-0.11)\n\
         ball create id 2 radius 0.1 position (0,-0.11)\n\
         ball create id 3 radius 0.1 position (0.19,-0.11)\n\
         ball group 'a' range id 1 2\n\
         ball attribute density 2500\n\
         ball fix velocity spin\n\
         model cycle 1\n\
         contact property fric 0.25 range group 'a'\n\
         contact property fric 0.5 range group 'a' matches 2\n\
         contact property fric 0.75 range group 'floor' matches 2\n\
         contact property kn 2e5 range group 'floor'\n",
    );
    let n = s.eval("contact.list().len()").unwrap().as_int().unwrap();
    let mut seen = Vec::new();
    for k in 0..n {
        let get = |f: &str| s.eval(&format!("contact.list()[{k}].{f}")).unwrap();
        let kind = get("kind").into_string().unwrap();
        let ends = (get("id1").as_int().unwrap(), get("id2").as_int().unwrap());
        let fric = get("prop(\"fric\")").as_float().unwrap();
        let kn = get("prop(\"kn\")").as_float().unwrap();
        seen.push((kind, ends, fric, kn));
    }
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let bb: Vec<_> = seen.iter().filter(|c| c.0 == "ball-ball").collect();
    let bf: Vec<_> = seen.iter().filter(|c| c.0 == "ball-facet").collect();
    assert_eq!((bb.len(), bf.len()), (2, 3), "{seen:?}");
    // 1-2: both ends in 'a'; 2-3: one end; no wall end, so kn stays.
    assert_eq!((bb[0].1, bb[0].2, bb[0].3), ((1, 2), 0.5, 1e5));
    assert_eq!((bb[1].1, bb[1].2, bb[1].3), ((2, 3), 0.25, 1e5));
    // Ball-facet: the wall end is in 'floor' by its name (kn), but no ball
    // is, so `matches 2` never applies; balls 1 and 2 are in 'a'.
    let fric: Vec<f64> = bf.iter().map(|c| c.2).collect();
    assert_eq!(&fric[..2], &[0.25, 0.25], "{seen:?}");
    assert!(fric[2] != 0.25 && fric[2] != 0.75, "{seen:?}");
    assert!(bf.iter().all(|c| c.3 == 2e5), "{seen:?}");
}
