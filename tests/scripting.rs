//! Integration tests of the rhai scripting layer (DESIGN §3, §4): error
//! places, `[expr]` and `@name`, globals, commands inside rhai code,
//! callbacks and events, fish histories, `program call`, `param`,
//! `table.write`, and the command-line binary.

use rpfc::script::{Options, Session};
use std::collections::BTreeMap;
mod common;
use common::{rpfc, run, session, temp_dir};

fn int(s: &Session, name: &str) -> i64 {
    s.global(name)
        .unwrap_or_else(|| panic!("no global {name}"))
        .as_int()
        .unwrap_or_else(|t| panic!("{name} is {t}"))
}

fn float(s: &Session, expr: &str) -> f64 {
    let v = s.eval(expr).unwrap_or_else(|e| panic!("{expr}: {e}"));
    v.as_float()
        .unwrap_or_else(|t| panic!("{expr} is {t}, not a float"))
}

// ------------------------------------------------------- B. error places

#[test]
fn command_error_inside_rhai_blocks_has_its_line_and_column() {
    let s = session();
    let src = "\
let a = 1;
fn f() {
  let b = 2;
}
model domain extent -1 1
for i in 0..2 {
    if i == 1 {
        ball generate nuber 10
    }
}
";
    let e = s.run_source(src, "t.rhai", false).unwrap_err();
    assert_eq!((e.line, e.col), (8, 9), "{e}");
    assert!(e.msg.contains("ball generate: 'nuber'"), "{e}");
    assert!(e.msg.contains("did you mean 'number'?"), "{e}");
    let text = e.to_string();
    assert!(
        text.starts_with("t.rhai:8:9: error: ball generate"),
        "{text}"
    );
    // The message shows the line and a caret under the command.
    assert!(
        text.contains("\n          ball generate nuber 10\n          ^"),
        "{text}"
    );
    assert_eq!(e.text, "        ball generate nuber 10");

    // Line continuation: the error is reported at the first line.
    let e = s
        .run_source(
            "\n\nball generate ...\n   number 3 radius -1",
            "c.rhai",
            false,
        )
        .unwrap_err();
    assert_eq!((e.line, e.col), (3, 1), "{e}");
}

#[test]
fn command_error_inside_a_function_points_into_the_function() {
    let s = session();
    let src = "\
model domain extent -1 1
fn make(r) {
  let q = 1;
  ball create radius [r]
}
fn outer() {
  make(-1.0);
}
let z = 1;
outer();
";
    let e = s.run_source(src, "f.rhai", false).unwrap_err();
    assert_eq!((e.line, e.col), (4, 3), "{e}");
    assert!(e.msg.contains("radius must be positive"), "{e}");
    assert!(e.msg.contains("called from line 10"), "{e}");
    assert_eq!(s.world().balls().len(), 0);
    // A function defined by an earlier input (another source) is reported
    // at the call in this source.
    let e = s.run_source("\n\nouter();", "g.rhai", false).unwrap_err();
    assert_eq!((e.line, e.col), (3, 1), "{e}");
    assert!(e.msg.contains("in function 'outer'"), "{e}");
}

#[test]
fn rhai_errors_have_the_users_line_and_column() {
    let s = session();
    // A runtime error on a top-level `let` line (which the preprocessor
    // rewrites): the column is the user's.
    let e = s
        .run_source("let x = 1;\nlet y = x + undefined_thing;", "r.rhai", false)
        .unwrap_err();
    assert_eq!((e.line, e.col), (2, 13), "{e}");
    assert!(e.msg.contains("undefined_thing"), "{e}");
    // With odd spacing.
    let e = s
        .run_source("let   w   =   nope2;", "r.rhai", false)
        .unwrap_err();
    assert_eq!((e.line, e.col), (1, 15), "{e}");
    // A syntax error on a `let` line.
    let e = s
        .run_source("let ok = 1;\nlet x = (1 +;", "r.rhai", false)
        .unwrap_err();
    assert_eq!((e.line, e.col), (2, 13), "{e}");
    // A runtime error in a function body (not rewritten).
    let e = s
        .run_source(
            "fn f() {\n    let z = 2 + nope;\n}\n\nf();",
            "r.rhai",
            false,
        )
        .unwrap_err();
    assert_eq!((e.line, e.col), (2, 17), "{e}");
    // A plain rhai error in top-level code.
    let e = s
        .run_source("let a = 1;\n\n  a.no_such_method();", "r.rhai", false)
        .unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.col >= 3, "{e}");
    // A preprocessor error: unclosed [ in a command.
    let e = s
        .run_source("x = 1;\nball create radius [1", "p.rhai", false)
        .unwrap_err();
    assert_eq!((e.line, e.col), (2, 20), "{e}");
}

#[test]
fn cli_exit_status_and_messages() {
    let dir = temp_dir("cli");
    let (code, out, err) = rpfc(&["--version"], &dir);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(&format!("rpfc {}", env!("CARGO_PKG_VERSION"))),
        "{out}"
    );

    let (code, _, err2) = rpfc(
        &[
            "-e",
            "model new; model domain extent -1 1; ball generate nuber 10",
        ],
        &dir,
    );
    assert_eq!(code, 1, "{err2}");
    assert!(
        err2.starts_with("-e:3:15: error: ball generate: 'nuber'"),
        "{err2}"
    );
    assert!(err2.contains("did you mean 'number'?"), "{err2}");

    let (code, out, err) = rpfc(
        &[
            "-e",
            "model new; model domain extent -1 1; ball create radius 0.1; ball list",
        ],
        &dir,
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1.0000e-1"), "{out}");

    // A script file: the error names the file, line and column.
    std::fs::write(
        dir.join("bad.rhai"),
        "let n = 3;\nmodel domain extent -1 1\nif n > 2 {\n  ball create radius -1\n}\n",
    )
    .unwrap();
    for args in [vec!["bad.rhai"], vec!["run", "bad.rhai"]] {
        let (code, _, err) = rpfc(&args, &dir);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            err.starts_with("bad.rhai:4:3: error: ball create: '-1'"),
            "{err}"
        );
    }
    // A rhai error in a file.
    std::fs::write(dir.join("bad2.rhai"), "let a = 1;\nlet b = a + missing;\n").unwrap();
    let (code, _, err) = rpfc(&["bad2.rhai"], &dir);
    assert_eq!(code, 1);
    assert!(err.starts_with("bad2.rhai:2:13: error:"), "{err}");
    // A missing file.
    let (code, _, err) = rpfc(&["nosuch.rhai"], &dir);
    assert_eq!(code, 1);
    assert!(
        err.contains("nosuch.rhai") && err.contains("cannot read"),
        "{err}"
    );

    // --set gives param() its value; absent names take the default.
    std::fs::write(
        dir.join("param.rhai"),
        "let n = param(\"n\", 1);\nlet f = param(\"f\", 0.5);\nlet s = param(\"size\", \"big\");\n\
         print(`n=${n} f=${f} s=${s} sum=${n + 1}`);\n",
    )
    .unwrap();
    let (code, out, err) = rpfc(&["param.rhai", "--set", "n=5", "--set", "size=smoke"], &dir);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("n=5 f=0.5 s=smoke sum=6"), "{out}");
    let (code, _, err) = rpfc(&["param.rhai", "--set", "n=five"], &dir);
    assert_eq!(code, 1);
    assert!(err.contains("param n: 'five' is not an integer"), "{err}");
    let (code, _, _) = rpfc(&["param.rhai", "--set", "novalue"], &dir);
    assert_eq!(code, 2);
    let (code, _, err) = rpfc(&["--threads", "0", "param.rhai"], &dir);
    assert_eq!(code, 2, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_threads_give_identical_results() {
    let dir = temp_dir("threads");
    // Overlapping discs (ball distribute) give more contacts than the
    // threshold (4096) above which the force loop runs in parallel.
    std::fs::write(
        dir.join("settle.rhai"),
        "model domain extent -1 1\nmodel random 3\n\
         contact cmat default model linear property kn 1e5 ks 1e5 fric 0.5\n\
         wall generate box -0.5 0.5\n\
         ball distribute porosity 0.16 radius 0.008 0.012 box -0.5 0.5\n\
         ball attribute density 2500 damp 0.7\nmodel gravity 9.81\nmodel cycle 200\n\
         print(`hash ${mech.state_hash} contacts ${contact.num()}`);\n",
    )
    .unwrap();
    let (c1, o1, e1) = rpfc(&["--threads", "1", "settle.rhai"], &dir);
    let (c2, o2, e2) = rpfc(&["--threads", "2", "settle.rhai"], &dir);
    let (c3, o3, e3) = rpfc(&["--threads", "3", "settle.rhai"], &dir);
    assert_eq!((c1, c2, c3), (0, 0, 0), "{e1}{e2}{e3}");
    assert!(o1.starts_with("hash "), "{o1}");
    let contacts: usize = o1.trim().rsplit(' ').next().unwrap().parse().unwrap();
    assert!(contacts > 4096, "{o1}");
    assert_eq!(o1, o2, "1 and 2 threads differ");
    assert_eq!(o1, o3, "1 and 3 threads differ");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------- D. substitution

#[test]
fn inline_expressions_and_at_names() {
    let s = session();
    run(
        &s,
        "\
model domain extent -1 1
let r = 0.05;
let px = 0.3;
let g = \"sand\";
let p = vec(-0.2, 0.4);
fn rad() { r * 2.0 }
fn ypos() { -0.5 }
ball create id 1 radius [r * 2] position [px] [px - 0.1]
ball create id 2 radius @r position @px @ypos group [g]
ball create id 3 radius @rad position [p]
ball create id [1 + 3] radius [if px > 0.2 { 0.01 } else { 0.02 }] position ([px / 3], 0)
",
    );
    let w = s.world();
    let get = |id: u64| {
        let i = w.balls().index_of(id).unwrap();
        (w.balls().radius[i], w.balls().pos[i].x, w.balls().pos[i].y)
    };
    assert_eq!(get(1), (0.1, 0.3, 0.3 - 0.1));
    assert_eq!(get(2), (0.05, 0.3, -0.5));
    assert_eq!(w.balls().group_name(w.balls().index_of(2).unwrap()), "sand");
    assert_eq!(get(3), (0.1, -0.2, 0.4));
    assert_eq!(get(4), (0.01, 0.3 / 3.0, 0.0));
    drop(w);
    // An @name that is neither a variable nor a function is an error.
    let e = s
        .run_source("ball create radius @nothing_here", "t", false)
        .unwrap_err();
    assert!(e.msg.contains("@nothing_here"), "{e}");
    // Numbers survive the round trip through text exactly.
    run(
        &s,
        "let tiny = 1.0 / 3.0 * 1e-7;\nball attribute velocity-x [tiny] range id 1",
    );
    assert_eq!(float(&s, "ball.find(1).vel_x"), 1.0 / 3.0 * 1e-7);
}

#[test]
fn globals_are_visible_and_writable_in_functions() {
    let s = session();
    run(
        &s,
        "\
let count = 0;
let names = [];
let cfg = #{ k: 2 };
fn bump(by) { count += by; names.push(`n${count}`); }
fn read_cfg() { cfg.k * 10 }
bump(1);
bump(2);
let from_fn = read_cfg();
if true { let inner = 5; count += inner; }
",
    );
    assert_eq!(int(&s, "count"), 8);
    assert_eq!(int(&s, "from_fn"), 20);
    assert_eq!(
        format!("{:?}", s.global("names").unwrap()),
        "[\"n1\", \"n3\"]"
    );
    assert!(
        s.global("inner").is_none(),
        "a block-local let is not a global"
    );
    // Globals persist across inputs (as in the shell) and functions from
    // earlier inputs see later changes.
    run(
        &s,
        "count = 100;\nlet twice = 0;\nfn dbl() { twice = count * 2; }",
    );
    run(&s, "dbl();");
    assert_eq!(int(&s, "twice"), 200);
    assert_eq!(s.eval("count + 1").unwrap().as_int().unwrap(), 101);
    // A function writing a global read by a command's [expr].
    run(
        &s,
        "model domain extent -1 1\nlet rr = 0.0;\nfn set_r() { rr = 0.07; }\nset_r();\n\
         ball create radius [rr] position 0 0",
    );
    assert_eq!(float(&s, "ball.find(1).radius"), 0.07);
}

#[test]
fn commands_inside_rhai_code() {
    let s = session();
    run(
        &s,
        "\
model domain extent -2 2
fn row(y, n) {
  for i in 0..n {
    ball create radius 0.05 position [-1.0 + 0.2 * i] [y]
  }
}
let made = 0;
for j in 0..3 {
  if j != 1 {
    row(0.3 * j, 4);
  } else {
    ball create radius 0.1 position (1.5, 1.5)
  }
}
let k = 0;
while k < 2 {
  command(`ball create radius 0.02 position (${-1.5 + k}, -1.5)`);
  k += 1;
}
command(\"ball attribute density 1234\");
made = ball.num();
",
    );
    assert_eq!(int(&s, "made"), 4 + 1 + 4 + 2);
    let w = s.world();
    assert!(w.balls().density.iter().all(|&d| d == 1234.0));
    let ys: Vec<f64> = w.balls().pos.iter().map(|p| p.y).collect();
    assert_eq!(ys.iter().filter(|&&y| y == 0.6).count(), 4);
    assert_eq!(ys.iter().filter(|&&y| y == 0.0).count(), 4);
    assert_eq!(ys.iter().filter(|&&y| y == -1.5).count(), 2);
    drop(w);
    // command() returns an error to rhai that a script can see.
    let e = s
        .run_source("command(\"ball craete\");", "t", false)
        .unwrap_err();
    assert!(e.msg.contains("did you mean 'create'?"), "{e}");
    // A command word followed by '.', '=', '(' or '[' is rhai, not a command.
    run(
        &s,
        "let model = 1;\nmodel += 1;\nlet history = [1];\nhistory[0] = 5;\nlet n = ball.num();",
    );
    assert_eq!(int(&s, "model"), 2);
    assert_eq!(int(&s, "n"), 11);
}

// ------------------------------------------------------- D. callbacks

const TWO_BALLS: &str = "\
model domain extent -1 1
contact cmat default model linear property kn 1e5 ks 1e5 fric 0.3
ball create id 1 radius 0.1 position (0,0)
ball attribute density 1000
";

#[test]
fn point_callbacks_run_every_cycle_or_every_interval() {
    let s = session();
    run(
        &s,
        &format!(
            "{TWO_BALLS}\
let calls = 0;
let steps = [];
let late = 0;
fn f() {{ calls += 1; }}
fn g() {{ steps.push(mech.step); }}
fn h() {{ late += 1; }}
fish callback add @f 9.0
fish callback add @g 9.0 interval 3
fish callback add @h 50.0 interval 4
model cycle 10
"
        ),
    );
    assert_eq!(int(&s, "calls"), 10);
    let steps: Vec<i64> = s
        .global("steps")
        .unwrap()
        .into_array()
        .unwrap()
        .iter()
        .map(|v| v.as_int().unwrap())
        .collect();
    assert_eq!(steps.len(), 3);
    // It runs during cycles 3, 6 and 9; before the law of motion (9.0)
    // mech.step still counts the cycles completed.
    assert_eq!(steps, [2, 5, 8]);
    assert_eq!(int(&s, "late"), 2, "steps 4 and 8");
    let list = s.command("fish callback list").unwrap();
    assert!(list.contains("@f at 9 every 1"), "{list}");
    assert!(list.contains("@g at 9 every 3"), "{list}");
    // Removal stops the calls.
    s.command("fish callback remove @f").unwrap();
    s.command("model cycle 5").unwrap();
    assert_eq!(int(&s, "calls"), 10);
    // Removing it again removes nothing and says so (PFC accepts it).
    let again = s.command("fish callback remove @f").unwrap();
    assert!(again.contains("not registered"), "{again}");
    s.command("model cycle 1").unwrap();
    assert_eq!(int(&s, "calls"), 10);
    // A callback can act on the model as a servo does: it runs before the
    // law of motion, so the ball moves with the velocity it sets.
    run(
        &s,
        "fn servo() { let b = ball.find(1); b.vel = vec(0.0, 0.5); }\nfish callback add @servo 9.0",
    );
    let y0 = float(&s, "ball.find(1).pos_y");
    s.command("model cycle 4").unwrap();
    let y1 = float(&s, "ball.find(1).pos_y");
    assert!(y1 > y0, "the servo moved the ball");
    assert_eq!(float(&s, "ball.find(1).vel_y"), 0.5);
    // A failing callback stops the cycle with an error naming it.
    run(
        &s,
        "fn bad() { throw \"servo broke\"; }\nfish callback add @bad 9.0",
    );
    let step = s.world().step();
    let e = s.command("model cycle 5").unwrap_err();
    assert_eq!(e.word, "@bad");
    assert!(e.expected.contains("servo broke"), "{e}");
    assert_eq!(s.world().step(), step, "no cycle completed");
}

#[test]
fn contact_activated_event_gets_the_contact() {
    let s = session();
    run(
        &s,
        &format!(
            "{TWO_BALLS}\
ball create id 2 radius 0.1 position (0.25,0)
ball attribute density 1000 range id 2
ball attribute velocity-x -1.0 range id 2
ball fix velocity spin range id 1
let acts = [];
fn on_act(c) {{ acts.push([c.id1, c.id2, c.kind, c.gap, c.active, mech.step]); }}
fish callback add @on_act event contact_activated
model cycle 30
"
        ),
    );
    let acts = s.global("acts").unwrap().into_array().unwrap();
    assert_eq!(acts.len(), 1, "fires once: {acts:?}");
    let a = acts[0].clone().into_array().unwrap();
    assert_eq!(a[0].as_int().unwrap(), 1);
    assert_eq!(a[1].as_int().unwrap(), 2);
    assert_eq!(a[2].clone().into_string().unwrap(), "ball-ball");
    let gap = a[3].as_float().unwrap();
    assert!(gap <= 0.0 && gap > -0.01, "just touching: gap {gap}");
    assert!(a[4].as_bool().unwrap());
    assert!(a[5].as_int().unwrap() > 1);
    // Ball 2 bounced back off ball 1 and has left it.
    assert!(float(&s, "ball.find(2).vel_x") > 0.0);
    assert_eq!(s.eval("contact.num_active()").unwrap().as_int().unwrap(), 0);
}

#[test]
fn slip_change_event_reports_start_and_end() {
    let s = session();
    run(
        &s,
        &format!(
            "{TWO_BALLS}\
ball create id 2 radius 0.1 position (0.199,0)
ball attribute density 1000 range id 2
ball attribute velocity-y 0.05 range id 2
ball fix velocity spin
model mechanical timestep fix 1e-4
let slips = [];
fn on_slip(c, v) {{
  slips.push([mech.step, c.id1, c.id2, v, c.force_shear, c.force_normal, c.prop(\"fric\")]);
}}
fish callback add @on_slip event slip_change
model cycle 100
ball attribute velocity-y -0.05 range id 2
model cycle 100
"
        ),
    );
    let slips = s.global("slips").unwrap().into_array().unwrap();
    assert_eq!(slips.len(), 2, "{slips:?}");
    let row = |k: usize| slips[k].clone().into_array().unwrap();
    let (start, end) = (row(0), row(1));
    // Start of sliding: flag 0; |Fs| = fric Fn then.
    assert_eq!(start[3].as_int().unwrap(), 0);
    assert_eq!(
        (start[1].as_int().unwrap(), start[2].as_int().unwrap()),
        (1, 2)
    );
    let (fs, fnn, fric) = (
        start[4].as_float().unwrap(),
        start[5].as_float().unwrap(),
        start[6].as_float().unwrap(),
    );
    assert_eq!(fric, 0.3);
    assert!(fnn > 99.0 && fnn < 101.0, "Fn = kn·overlap ≈ 100: {fnn}");
    assert!(
        (fs.abs() - fric * fnn).abs() < 1e-9 * fnn,
        "{fs} vs {}",
        fric * fnn
    );
    // ks·v·dt per step = 0.5 N: sliding starts when 0.5·n > 0.3·Fn, n = 60..61.
    let n0 = start[0].as_int().unwrap();
    assert!((60..=62).contains(&n0), "slip started at step {n0}");
    // Reversing the motion unloads the spring: sliding ends (flag 1) at once.
    assert_eq!(end[3].as_int().unwrap(), 1);
    assert_eq!(end[0].as_int().unwrap(), 101);
    assert!(end[4].as_float().unwrap().abs() < fric * end[5].as_float().unwrap());
}

#[test]
fn fish_history_and_fish_halt() {
    let s = session();
    run(
        &s,
        &format!(
            "{TWO_BALLS}\
fn twice_step() {{ mech.step * 2 }}
fn stop_at_37() {{ mech.step >= 37 }}
fn not_a_number() {{ \"x\" }}
history interval 5
fish history @twice_step
fish history name 'ts' @twice_step
model cycle 20
"
        ),
    );
    let h = s.eval("history.get(\"1\")").unwrap().into_array().unwrap();
    let pairs: Vec<(i64, f64)> = h
        .iter()
        .map(|p| {
            let p = p.clone().into_array().unwrap();
            (p[0].as_int().unwrap(), p[1].as_float().unwrap())
        })
        .collect();
    assert_eq!(pairs, [(5, 10.0), (10, 20.0), (15, 30.0), (20, 40.0)]);
    assert_eq!(
        s.eval("history.values(\"ts\")")
            .unwrap()
            .into_array()
            .unwrap()
            .len(),
        4
    );
    // fish-halt stops the solve at the first cycle where it is true.
    s.command("model solve fish-halt @stop_at_37").unwrap();
    assert_eq!(s.world().step(), 37);
    // Combined with another limit: whichever comes first (or both with 'and').
    s.command("model solve fish-halt @stop_at_37 cycles 5")
        .unwrap();
    assert_eq!(
        s.world().step(),
        38,
        "fish-halt is already true after one cycle"
    );
    s.command("model solve cycles 3").unwrap();
    assert_eq!(s.world().step(), 41);
    // Errors: unknown function, and a history function that is not numeric.
    assert!(s.command("model solve fish-halt @nope").is_err());
    assert!(s.command("fish history @nope").is_err());
    run(&s, "fish history name 'bad' @not_a_number");
    let e = s.command("model cycle 10").unwrap_err();
    assert!(e.expected.contains("not a number"), "{e}");
}

// ------------------------------------------------------- D. files

#[test]
fn program_call_of_command_and_rhai_files() {
    let dir = temp_dir("call");
    let p2dat = dir.join("setup.p2dat");
    std::fs::write(
        &p2dat,
        "; a plain PFC command file\n\
         new\n\
         model domain extent -1 1   ; comment after a command\n\
         \n\
         ball create radius 0.1 ...\n\
            position (0.2, 0.2)\n\
         BALL CREATE RAD 0.05 POSITION (-0.2,-0.2)\n\
         ball attribute density 1000\n",
    )
    .unwrap();
    let rhai = dir.join("more.rhai");
    std::fs::write(
        &rhai,
        "let added = 0;\n\
         fn place(x) {\n  ball create radius 0.02 position [x] 0.5\n  added += 1;\n}\n\
         for i in 0..3 { place(-0.5 + 0.1 * i); }\n",
    )
    .unwrap();
    let s = session();
    run(
        &s,
        &format!(
            "program call '{}'\nprogram call '{}'\nlet total = ball.num();",
            p2dat.display(),
            rhai.display()
        ),
    );
    assert_eq!(int(&s, "total"), 5);
    assert_eq!(int(&s, "added"), 3, "the called file's globals are globals");
    // Its functions stay defined.
    run(&s, "place(0.7);");
    assert_eq!(s.world().balls().len(), 6);
    assert!((float(&s, "ball.find(2).radius") - 0.05).abs() == 0.0);

    // An error in a called file names that file and line.
    let bad = dir.join("bad.p2dat");
    std::fs::write(&bad, "model domain extent -1 1\nball create radius -3\n").unwrap();
    let e = s
        .run_source(
            &format!("\nprogram call '{}'", bad.display()),
            "main.rhai",
            false,
        )
        .unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    assert!(e.msg.contains("bad.p2dat:2:20"), "{e}");
    assert!(e.msg.contains("radius must be positive"), "{e}");
    // A missing file.
    let e = s.command("program call 'no/such/file.p2dat'").unwrap_err();
    assert!(e.expected.contains("no such file"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn param_values_and_defaults() {
    let mut params = BTreeMap::new();
    params.insert("n".to_string(), "7".to_string());
    params.insert("x".to_string(), "2.5".to_string());
    params.insert("flag".to_string(), "on".to_string());
    params.insert("name".to_string(), "smoke".to_string());
    let s = Session::new(Options {
        quiet: true,
        params,
        ..Default::default()
    });
    run(
        &s,
        "let n = param(\"n\", 3);\nlet x = param(\"x\", 1.0);\nlet flag = param(\"flag\", false);\n\
         let name = param(\"name\", \"full\");\nlet d = param(\"absent\", 42);\nlet m = n * 2;",
    );
    assert_eq!(int(&s, "n"), 7);
    assert_eq!(int(&s, "m"), 14, "an integer default gives an integer");
    assert_eq!(s.global("x").unwrap().as_float().unwrap(), 2.5);
    assert!(s.global("flag").unwrap().as_bool().unwrap());
    assert_eq!(s.global("name").unwrap().into_string().unwrap(), "smoke");
    assert_eq!(int(&s, "d"), 42);
    let e = s
        .run_source("let bad = param(\"name\", 1);", "p", false)
        .unwrap_err();
    assert!(e.msg.contains("not an integer"), "{e}");
}

#[test]
fn table_write_is_relative_to_out_dir() {
    let dir = temp_dir("table");
    let out = dir.join("run-out");
    let s = Session::new(Options {
        quiet: true,
        out_dir: Some(out.clone()),
        ..Default::default()
    });
    assert!(!out.exists(), "created on first use only");
    run(
        &s,
        "let d = out.dir();\n\
         let p = table.write(\"t.csv\", [\"step\", \"value\", \"label\"], [[1, 2.5, \"a\"], [2, -1e-3, \"b,c\"]]);",
    );
    assert_eq!(
        s.global("d").unwrap().into_string().unwrap(),
        out.display().to_string()
    );
    assert!(out.is_dir());
    let text = std::fs::read_to_string(out.join("t.csv")).unwrap();
    assert_eq!(text, "step,value,label\n1,2.5,a\n2,-0.001,\"b,c\"\n");
    assert_eq!(
        s.global("p").unwrap().into_string().unwrap(),
        out.join("t.csv").display().to_string()
    );
    // Paths that leave out.dir() are refused.
    for bad in ["../x.csv", "/tmp/x.csv"] {
        let e = s
            .run_source(&format!("table.write(\"{bad}\", [\"a\"], []);"), "t", false)
            .unwrap_err();
        assert!(
            e.msg.contains("relative path inside out.dir()"),
            "{bad}: {e}"
        );
    }
    // A row that is not an array.
    let e = s
        .run_source("table.write(\"u.csv\", [\"a\"], [1]);", "t", false)
        .unwrap_err();
    assert!(e.msg.contains("must be an array"), "{e}");
    // Commands that write files take paths built by rhai.
    run(
        &s,
        "model domain extent -1 1\nball create radius 0.1 position 0 0\nhistory interval 1\n\
         ball history position-x id 1\nball attribute density 1 velocity-x 1\nmodel cycle 3\n\
         history export '1' file [out.dir() + \"/h.csv\"]\nmodel save [out.dir() + \"/s.p2sav\"]",
    );
    assert_eq!(
        std::fs::read_to_string(out.join("h.csv"))
            .unwrap()
            .lines()
            .count(),
        4
    );
    assert!(out.join("s.p2sav").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn restored_globals_include_values_and_handles() {
    let dir = temp_dir("globals");
    let file = dir.join("g.p2sav");
    let s = session();
    run(
        &s,
        &format!(
            "let i = 3;\nlet f = 0.1;\nlet t = \"text\";\nlet a = [1, 2.5, \"x\", [true]];\n\
             let m = #{{ k: 1, s: \"v\", n: #{{ c: 2 }} }};\nlet u;\nlet v = vec(1.0, 2.0);\n\
             model domain extent -1 1\n\
             wall create vertices -0.5 0 0.5 0 id 4\n\
             ball create radius 0.1 position (0.2,0.3) id 9\n\
             let wp = wall.find(4);\nlet bp = ball.find(9);\nlet hs = [wp, bp];\n\
             model save '{}'",
            file.display()
        ),
    );
    let t = session();
    t.command(&format!("model restore '{}'", file.display()))
        .unwrap();
    assert_eq!(int(&t, "i"), 3);
    assert_eq!(t.global("f").unwrap().as_float().unwrap(), 0.1);
    assert_eq!(t.global("t").unwrap().into_string().unwrap(), "text");
    assert_eq!(
        format!("{:?}", t.global("a").unwrap()),
        format!("{:?}", s.global("a").unwrap())
    );
    assert_eq!(t.eval("m.k").unwrap().as_int().unwrap(), 1);
    assert!(t.global("u").unwrap().is_unit());
    assert_eq!(t.eval("m.n.c").unwrap().as_int().unwrap(), 2);
    // Wall and ball handles (FISH pointers) come back by id.
    assert_eq!(t.eval("wp.id").unwrap().as_int().unwrap(), 4);
    assert_eq!(t.eval("bp.pos.y").unwrap().as_float().unwrap(), 0.3);
    assert_eq!(t.eval("hs[1].id").unwrap().as_int().unwrap(), 9);
    // Globals are visible to functions after a restore, too.
    run(&t, "fn fi() { i * 2 }\nlet j = fi();");
    assert_eq!(int(&t, "j"), 6);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `run.json` (issue: experiments, item 1): a script run with `--out`
/// records the version and commit, every parameter it read (given or
/// default, typed), the seed of `model random`, its reports, the wall time
/// and the machine; a failing run records its error and exits 1.
#[test]
fn a_run_writes_its_record() {
    use std::process::Command;
    let dir = common::temp_dir("run-record");
    let script = dir.join("r.rhai");
    std::fs::write(
        &script,
        "let n = param(\"n\", 3);\nlet mu = param(\"mu\", 0.5);\nlet tag = param(\"tag\", \"a\");\n\
         command(\"model new\");\ncommand(`model random ${param(\"seed\", 7)}`);\n\
         report(\"twice\", 2 * n);\nif tag == \"fail\" { throw \"asked to fail\"; }\n",
    )
    .unwrap();
    let run = |out: &str, sets: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_rpfc"));
        c.arg(&script)
            .arg("--quiet")
            .arg("--out")
            .arg(dir.join(out));
        for s in sets {
            c.arg("--set").arg(s);
        }
        let st = c.status().unwrap();
        let text = std::fs::read_to_string(dir.join(out).join("run.json")).unwrap();
        (
            st.code(),
            serde_json::from_str::<serde_json::Value>(&text).unwrap(),
        )
    };
    let (code, r) = run("ok", &["n=5", "seed=11", "unused=x"]);
    assert_eq!(code, Some(0));
    assert_eq!(r["status"], "ok");
    assert_eq!(r["params"]["n"], 5);
    assert_eq!(r["params"]["mu"], 0.5);
    assert_eq!(r["params"]["tag"], "a");
    assert_eq!(r["params_unread"]["unused"], "x");
    assert_eq!(r["seed"], 11);
    assert_eq!(r["reports"]["twice"], 10);
    assert_eq!(r["rpfc_version"], env!("CARGO_PKG_VERSION"));
    assert!(r["commit"].as_str().is_some_and(|c| !c.is_empty()));
    assert!(r["wall_time_s"]
        .as_f64()
        .is_some_and(|t| (0.0..60.0).contains(&t)));
    assert!(r["machine"]["cores"].as_u64().is_some_and(|n| n >= 1));
    let (code, r) = run("fail", &["tag=fail"]);
    assert_eq!(code, Some(1));
    assert_eq!(r["status"], "error");
    assert!(
        r["error"]
            .as_str()
            .is_some_and(|e| e.contains("asked to fail")),
        "{r}"
    );
    assert_eq!(r["seed"], 7);
}

/// `out.write(file, text)` writes a text file inside the output folder
/// (sub-folders made) and refuses paths that leave it.
#[test]
fn out_write_stays_inside_the_output_folder() {
    let dir = temp_dir("out-write");
    let s = Session::new(Options {
        quiet: true,
        out_dir: Some(dir.clone()),
        ..Default::default()
    });
    run(&s, "out.write(\"sub/summary.txt\", \"peak 0.5\\n\");");
    assert_eq!(
        std::fs::read_to_string(dir.join("sub/summary.txt")).unwrap(),
        "peak 0.5\n"
    );
    for bad in ["../x.txt", "/tmp/x.txt", ""] {
        let e = s
            .run_source(&format!("out.write({bad:?}, \"x\");"), "t", false)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("out.write") && e.contains("inside out.dir()"),
            "{e}"
        );
    }
}

/// `param_default(name, value)` gives a script called with `program call`
/// another default; a `--set` value still wins.
#[test]
fn param_default_reaches_a_called_script() {
    let dir = temp_dir("param-default");
    let inner = dir.join("inner.rhai");
    std::fs::write(
        &inner,
        "let seen_t = param(\"t\", 10);\nlet seen_k = param(\"k\", 1);\n",
    )
    .unwrap();
    let mut params = BTreeMap::new();
    params.insert("k".to_string(), "7".to_string());
    let s = Session::new(Options {
        quiet: true,
        params,
        ..Default::default()
    });
    run(
        &s,
        &format!(
            "param_default(\"t\", -30);\nparam_default(\"k\", 2);\ncommand(\"program call '{}'\");",
            inner.display()
        ),
    );
    assert_eq!(common::eval_f64(&s, "seen_t"), -30.0);
    assert_eq!(common::eval_f64(&s, "seen_k"), 7.0);
}
