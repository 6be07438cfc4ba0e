//! The shell as a new user meets it (issue 12, item 5): inputs go through
//! `rpfc::repl::respond`, the function the prompt calls, so every check
//! here is what the prompt would print. Completion is checked through
//! `rpfc::repl::candidates`, what Tab offers.

mod common;
use common::{run, session};
use rpfc::repl::{candidates, respond, Reply};

fn value(r: Reply) -> String {
    match r {
        Reply::Value(v) => v,
        other => panic!("expected a value, got {other:?}"),
    }
}

fn error(r: Reply) -> String {
    match r {
        Reply::Error(e) => e,
        other => panic!("expected an error, got {other:?}"),
    }
}

/// Every `let` of one input line stays defined for the next lines, not
/// only the first; a `let` in a string or a block does not.
#[test]
fn every_let_of_a_line_persists() {
    let s = session();
    assert_eq!(
        respond(&s, "let a = 2; let b = a * 10; let c = \"x; let d = 1\";"),
        Reply::Nothing
    );
    assert_eq!(value(respond(&s, "b + a")), "22");
    assert_eq!(value(respond(&s, "c")), "x; let d = 1");
    assert!(
        s.global("d").is_none(),
        "a let inside a string became a variable"
    );
    // Also visible inside functions defined later (a FISH-style global).
    respond(&s, "fn twice_b() { b * 2 }");
    assert_eq!(value(respond(&s, "twice_b()")), "40");
    // A block's own variables stay local to it.
    assert_eq!(
        respond(&s, "for i in 0..2 { let t = i; let u = t; }"),
        Reply::Nothing
    );
    assert!(s.global("u").is_none());
}

/// A bare expression prints its value; a statement ending in `;`, an
/// assignment and a command line print nothing.
#[test]
fn a_bare_expression_prints_its_value() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         ball create radius 0.1 position (0,0)\n\
         ball create radius 0.1 position (0.5,0)\n\
         ball create radius 0.1 position (-0.5,0)",
    );
    assert_eq!(value(respond(&s, "ball.num()")), "3");
    assert_eq!(value(respond(&s, "  ball.num() * 2  ")), "6");
    assert_eq!(respond(&s, "ball.num();"), Reply::Nothing);
    assert_eq!(respond(&s, "let n = ball.num()"), Reply::Nothing);
    assert_eq!(value(respond(&s, "n")), "3");
    assert_eq!(respond(&s, "n = 7"), Reply::Nothing);
    assert_eq!(value(respond(&s, "n")), "7");
    assert!(value(respond(&s, "ball delete range id 1")).contains('1'));
    assert_eq!(value(respond(&s, "ball.num()")), "2");
    // An expression that fails says why.
    let e = error(respond(&s, "no_such_var + 1"));
    assert!(e.contains("no_such_var"), "{e}");
}

/// A mistyped command word is named with the closest command word, and
/// nothing runs; other unknown words used like commands list the families.
#[test]
fn a_mistyped_command_says_did_you_mean() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\nball create radius 0.1 position (0,0)",
    );
    let e = error(respond(&s, "modle cycle 10"));
    assert_eq!(e, "unknown command 'modle'; did you mean 'model'?");
    assert_eq!(s.world().step(), 0, "a cycle ran");
    let e = error(respond(&s, "bal create radius 1"));
    assert!(
        e.contains("'bal'") && e.contains("did you mean 'ball'"),
        "{e}"
    );
    let e = error(respond(&s, "zzyzx foo 1"));
    assert!(
        e.contains("unknown command 'zzyzx'") && e.contains("model, "),
        "{e}"
    );
    // rhai is left alone.
    assert_eq!(respond(&s, "let modle = 1"), Reply::Nothing);
    assert_eq!(value(respond(&s, "modle + 1")), "2");
}

/// A FISH function typed at the prompt (the shell collects its lines up to
/// `end`) is defined, and FISH lines run: `[x = …]`, `@f`.
#[test]
fn fish_at_the_prompt() {
    let s = session();
    assert!(s.is_incomplete("fish define sq(x)\n  sq = x*x"));
    assert!(!s.is_incomplete("fish define sq(x)\n  sq = x*x\nend"));
    assert_eq!(
        respond(&s, "fish define sq(x)\n  sq = x*x\nend"),
        Reply::Nothing
    );
    assert_eq!(respond(&s, "sq(3)"), Reply::Value("9".into()));
    assert_eq!(respond(&s, "[y = sq(4) + 1]"), Reply::Nothing);
    assert_eq!(respond(&s, "y"), Reply::Value("17".into()));
    // A FISH error points at the FISH.
    let e = error(respond(&s, "fish define bad\n  x = math.nosuch(1)\nend"));
    assert!(e.contains("math.nosuch"), "{e}");
}

/// After `property`, Tab offers the settable properties of the model named
/// on the line, not another model's and not read-only ones.
#[test]
fn property_completion_follows_the_model_on_the_line() {
    let s = session();
    let props = |model: &str| -> (Vec<String>, Vec<String>) {
        let w = s.world();
        let reg = w.registry();
        let m = reg.get(reg.find(model).unwrap()).get();
        let (ro, rw): (Vec<&rpfc::contact_models::props::PropDef>, Vec<_>) =
            m.props().iter().partition(|p| p.read_only);
        (
            rw.iter().map(|p| p.name.to_string()).collect(),
            ro.iter().map(|p| p.name.to_string()).collect(),
        )
    };
    let (bur_rw, bur_ro) = props("burger");
    let (lin_rw, lin_ro) = props("linear");
    assert!(
        !lin_ro.is_empty(),
        "linear has read-only properties to leave out"
    );
    let words = ["contact", "cmat", "default", "model", "burger", "property"];
    let c = candidates(&s, &words);
    for p in &bur_rw {
        assert!(c.contains(p), "{p} missing from {c:?}");
    }
    for p in bur_ro.iter().chain(&lin_ro) {
        assert!(!c.contains(p), "read-only {p} offered");
    }
    let only_linear: Vec<&String> = lin_rw.iter().filter(|p| !bur_rw.contains(p)).collect();
    assert!(!only_linear.is_empty());
    for p in only_linear {
        assert!(!c.contains(p), "linear's {p} offered for burger");
    }
    // The alias names the same model.
    let c2 = candidates(
        &s,
        &["contact", "cmat", "default", "model", "burgers", "property"],
    );
    assert_eq!(c, c2);
    // Linear's settable ones for a linear line.
    let c = candidates(
        &s,
        &["contact", "cmat", "add", "1", "model", "linear", "property"],
    );
    assert!(lin_rw.iter().all(|p| c.contains(p)) && !c.contains(&"bur_knk".to_string()));
    // After `model`, the model names.
    let c = candidates(&s, &["contact", "cmat", "default", "model"]);
    assert!(c.contains(&"burger".to_string()) && c.contains(&"linear".to_string()));
    assert!(!c.contains(&"kn".to_string()));
}

/// A command typed at the prompt shows its report (scripts stay quiet):
/// generating balls says how many, cycling how far.
#[test]
fn a_command_at_the_prompt_shows_its_report() {
    let s = session();
    run(&s, "model domain extent -1 1");
    let out = value(respond(
        &s,
        "ball generate number 7 radius 0.05 box -0.5 0.5",
    ));
    assert!(out.contains('7'), "{out}");
    assert_eq!(s.world().balls().len(), 7);
    respond(&s, "ball attribute density 2600");
    let out = value(respond(&s, "model cycle 4"));
    assert!(out.contains('4'), "{out}");
    assert_eq!(s.world().step(), 4);
    // With a substitution the line goes through rhai and still runs.
    assert_eq!(respond(&s, "let k = 3"), Reply::Nothing);
    respond(&s, "model cycle [k]");
    assert_eq!(s.world().step(), 7);
    let e = error(respond(&s, "ball generate numbr 3"));
    assert!(
        e.contains("'numbr'") && e.contains("did you mean 'number'"),
        "{e}"
    );
}

/// `burgerfcap` built as the README says (`cargo build --release -p
/// burgerfcap`, here into `target/plugin-build` because the outer cargo
/// holds the lock of `target`).
fn burgerfcap() -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .map(|p| if p.is_relative() { root.join(p) } else { p })
        .unwrap_or_else(|| root.join("target"))
        .join("plugin-build");
    let out = std::process::Command::new(env!("CARGO"))
        .current_dir(root)
        .args(["build", "--release", "-p", "burgerfcap", "--target-dir"])
        .arg(&target)
        .output()
        .expect("cannot start cargo");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    target.join("release").join(format!(
        "{}burgerfcap{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ))
}

/// The README's plugin lines work at the prompt, and loading the library a
/// second time only says it is already loaded (the registry is unchanged).
#[test]
fn a_plugin_loaded_twice_says_already_loaded() {
    let lib = burgerfcap();
    let s = session();
    let load = format!("program load contactmodelmechanical '{}'", lib.display());
    let first = value(respond(&s, &load));
    assert!(first.contains("loaded plugin burgerfcap"), "{first}");
    let models = s.world().registry().len();
    let again = value(respond(&s, &load));
    let canon = std::fs::canonicalize(&lib).unwrap();
    assert!(
        again.contains("already loaded") && again.contains(&canon.display().to_string()),
        "{again}"
    );
    assert_eq!(s.world().registry().len(), models);
    let list = value(respond(&s, "program list plugins"));
    assert_eq!(list.matches("burgerfcap:").count(), 1, "{list}");
    assert_eq!(
        respond(
            &s,
            "contact cmat default model burgerfcap property bur_knm 1e6 bur_cnm 1e4 bur_knk 5e5 \
             bur_cnk 1e3 bur_ksm 4e5 bur_csm 1e4 bur_ksk 2e5 bur_csk 1e3 fric 0.5 cap_phi 0.05 \
             cap_sten 0.072"
        ),
        Reply::Nothing
    );
    // Tab now offers burgerfcap's settable properties on its line.
    let c = candidates(
        &s,
        &[
            "contact",
            "cmat",
            "default",
            "model",
            "burgerfcap",
            "property",
        ],
    );
    assert!(c.contains(&"cap_sten".to_string()) && !c.contains(&"cap_force".to_string()));
}
