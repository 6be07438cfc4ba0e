//! FISH in PFC command files (issue 12): command files run line by line,
//! FISH functions, parameter lines, inline values, callbacks, histories,
//! tables, save/restore with functions, FISH and rhai as one world, and
//! errors at the user's line and column. Every command file here is written
//! for these tests, in the style of published PFC scripts.

mod common;
use common::{session, temp_dir};
use rpfc::script::Session;
use std::path::Path;

/// Writes `text` as `dir/name` and returns the path as a string.
fn file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn run_file(s: &Session, path: &str) {
    if let Err(e) = s.run_file(path) {
        panic!("{path}: {e}");
    }
}

fn f64_of(s: &Session, name: &str) -> f64 {
    let v = s.global(name).unwrap_or_else(|| panic!("no global {name}"));
    v.as_float()
        .or_else(|_| v.as_int().map(|i| i as f64))
        .unwrap_or_else(|t| panic!("{name} is a {t}"))
}

/// A box of discs settling under gravity with the parameters on `[x = …]`
/// lines, shared by several tests.
const SETTLE: &str = "\
; settle discs in a box (parameters first, PFC 6 style)
model new
[rlo = 0.04]
[rhi = rlo*1.5]
[dens = 2500.0]
model domain extent -1 1
model random 12345
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.4 dp_nratio 0.5
wall generate box -0.5 0.5 -0.5 0.5
ball generate number 40 radius @rlo @rhi box -0.45 0.45 -0.45 0.45
ball attribute density @dens damp 0.7
model gravity 0 -9.81
";

/// The floor carries the weight of the discs once they rest (closed form:
/// ΣF = Σ m g), computed by FISH functions over ball.list and the wall.
#[test]
fn weight_on_the_floor_from_fish_functions() {
    let dir = temp_dir("weight");
    let src = format!(
        "{SETTLE}\
fish define total_weight
  local w = 0.0
  loop foreach local bp ball.list
    w = w + ball.mass(bp) * 9.81
  endloop
  total_weight = w
end
fish define wall_force
  ; side walls carry part of the weight through friction
  local f = 0.0
  loop foreach local wp wall.list
    f = f + wall.force.contact.y(wp)
  endloop
  wall_force = f
end
fish define floor_force
  floor_force = wall.force.contact.y(wall.find('boxWallBottom'))
end
model solve ratio-average 1e-6
[weight = total_weight]
[floor = floor_force]
[walls = wall_force]
[n = ball.num]
"
    );
    let s = session();
    run_file(&s, &file(&dir, "weight.p2dat", &src));
    let (weight, walls) = (f64_of(&s, "weight"), f64_of(&s, "walls"));
    assert_eq!(f64_of(&s, "n"), 40.0);
    assert!(
        (walls + weight).abs() < 1e-3 * weight,
        "walls {walls} vs weight {weight}"
    );
    // The box walls are found by PFC's names without the id suffix; the
    // floor carries most of the weight.
    let floor = f64_of(&s, "floor");
    assert!(floor < -0.5 * weight && floor >= -weight * 1.001, "{floor}");
    // The parameter lines made the radii.
    let w = s.world();
    assert!(w.balls().radius.iter().all(|r| (0.04..=0.06).contains(r)));
}

/// A FISH servo that reads the stiffness of the wall's contacts and sets
/// the wall's velocity reaches its target force; the same servo in rhai
/// gives the bit-identical model (FISH runs as the same rhai).
#[test]
fn fish_servo_reaches_its_target_and_matches_rhai_bit_for_bit() {
    let dir = temp_dir("servo");
    let scene = "\
model new
model domain extent -1 1
model random 7
contact cmat default model linear property kn 1e7 ks 1e7 fric 0.3
wall create id 1 vertices -0.5 0.0 0.5 0.0
wall create id 2 vertices 0.5 0.3 -0.5 0.3
ball generate number 12 radius 0.04 0.05 box -0.45 0.45 0.02 0.28
ball attribute density 2600 damp 0.7
";
    let fish = format!(
        "{scene}\
[target = 1.0e4]
fish define servo
  local wp = wall.find(2)
  local f = wall.force.contact.y(wp)
  local k = 0.0
  loop foreach local cp wall.contactmap(wp)
    k = k + contact.prop(cp, 'kn')
  endloop
  if k = 0 then
    k = 1e7
  endif
  global gain = 0.5 / (k * mech.timestep)
  wall.vel.y(wp) = gain * (f - target)
end
fish callback add @servo 9.0
model cycle 3000
[fy = wall.force.contact.y(wall.find(2))]
"
    );
    let rhai = format!(
        "{}\
let target = 1.0e4;
let gain = 0.0;
fn servo() {{
  let wp = wall.find(2);
  let f = wp.force_contact_y;
  let k = 0.0;
  for cp in wp.contacts() {{ k = k + cp.prop(\"kn\"); }}
  if k == 0 {{ k = 1e7; }}
  gain = 0.5 / (k * mech.timestep);
  wp.vel = vec(wp.vel_x, gain * (f - target));
}}
fish callback add @servo 9.0
model cycle 3000
let fy = wall.find(2).force_contact_y;
",
        scene
    );
    let a = session();
    run_file(&a, &file(&dir, "servo.p2dat", &fish));
    let b = session();
    run_file(&b, &file(&dir, "servo.rhai", &rhai));
    let fy = f64_of(&a, "fy");
    assert!((fy - 1e4).abs() < 1.0, "servo force {fy}");
    assert_eq!(a.world().state_hash(), b.world().state_hash());
    assert_eq!(f64_of(&a, "gain").to_bits(), f64_of(&b, "gain").to_bits());
}

/// The FISH statements and values a PFC user writes, each checked.
#[test]
fn fish_constructs_compute_what_fish_computes() {
    let dir = temp_dir("constructs");
    let src = "\
model new
fish define fact(n)
  ; a function returns the value of its own name
  fact = 1
  loop k (2, n)
    fact = fact * k
  endloop
end
fish define classify(x)
  if x < 0 then
    classify = 'negative'
  else if x = 0 then
    classify = 'zero'
  else
    classify = 'positive'
  endif
end
fish define pick(i)
  caseof i
    pick = -1
  case 1
    pick = 10
  case 2
    pick = 20
  endcase
end
fish define first_over(limit)
  local i = 0
  loop while i < 100
    i = i + 1
    if i * i > limit
      exit loop
    endif
  endloop
  first_over = i
end
fish define early(x)
  early = 1
  if x > 5
    exit
  endif
  early = 2
end
fish define odd_sum(n)
  odd_sum = 0
  loop for (local i = 1, i <= n, i = i + 1)
    if math.mod(i, 2) = 0 then
      continue
    endif
    odd_sum = odd_sum + i
  endloop
end
fish define sections
  local s = 0
  section
    s = 1
    if s = 1
      exitsection
    endif
    s = 2
  endsection
  sections = s
end
fish define arrays
  local a = array.create(3)
  a(1) = 5
  a(2) = a(1) * 2
  a(3) = a(1) + a(2)
  local m = matrix(2, 2)
  m(1, 2) = 4.5
  local mp = map('a', 1, 'b', 2)
  map.add(mp, 'c', 3)
  local total = 0
  loop foreach local v mp
    total = total + v
  endloop
  arrays = a(3) * 100 + m(1,2) * 10 + total
end
[f5 = fact(5)]
[c1 = classify(-2)]
[c2 = classify(0)]
[c3 = classify(0.5)]
[p0 = pick(7)]
[p2 = pick(2)]
[fo = first_over(30)]
[e1 = early(9)]
[e2 = early(1)]
[sec = sections]
[odd = odd_sum(9)]
[arr = arrays]
[pw = 2^3^2]
[neg = -2^2]
[idiv = 7/2]
[mixed = 7/2.0]
[ne = 3 # 4]
[logic = (1 < 2) & (3 > 4) | true]
[v = vector(3.0, 4.0)]
[vx = comp.x(v) + v->y]
[len = math.mag(v)]
[s = string.build('%1-%2', 'run', 7)]
[deg = math.atan2(1.0, 1.0) / math.degrad]
[lst = list.append(list.sequence(3), 10)]
[lsum = list.sum(lst)]
[lfind = list.find(lst, 10)]
[lmax = list.max(list.reverse(lst))]
";
    let s = session();
    run_file(&s, &file(&dir, "constructs.p2dat", src));
    let g = |n: &str| s.global(n).unwrap().to_string();
    assert_eq!(f64_of(&s, "f5"), 120.0);
    assert_eq!(
        (g("c1"), g("c2"), g("c3")),
        ("negative".into(), "zero".into(), "positive".into())
    );
    assert_eq!((f64_of(&s, "p0"), f64_of(&s, "p2")), (-1.0, 20.0));
    assert_eq!(f64_of(&s, "fo"), 6.0);
    assert_eq!((f64_of(&s, "e1"), f64_of(&s, "e2")), (1.0, 2.0));
    assert_eq!(f64_of(&s, "sec"), 1.0);
    assert_eq!(f64_of(&s, "odd"), 25.0, "loop for with continue: 1+3+5+7+9");
    assert_eq!(f64_of(&s, "arr"), 1500.0 + 45.0 + 6.0);
    assert_eq!(f64_of(&s, "pw"), 512.0, "^ is right-associative");
    assert_eq!(f64_of(&s, "neg"), -4.0, "-2^2 is -(2^2)");
    assert_eq!(f64_of(&s, "idiv"), 3.0, "integer division");
    assert_eq!(f64_of(&s, "mixed"), 3.5);
    assert_eq!(g("ne"), "true");
    assert_eq!(g("logic"), "true");
    assert_eq!((f64_of(&s, "vx"), f64_of(&s, "len")), (7.0, 5.0));
    assert_eq!(g("s"), "run-7");
    assert!((f64_of(&s, "deg") - 45.0).abs() < 1e-12);
    assert_eq!(
        (f64_of(&s, "lsum"), f64_of(&s, "lfind"), f64_of(&s, "lmax")),
        (16.0, 4.0, 10.0)
    );
}

/// `fish history` of a function and of a variable, `history export … table`
/// and the table intrinsics, `fish-halt`: the Burger-relaxation style of
/// verification file. Checks a two-ball linear contact's force history
/// against kn·overlap and that fish-halt stops the solve where it says.
#[test]
fn histories_tables_and_fish_halt() {
    let dir = temp_dir("hist");
    let src = "\
model new
[kn = 2.0e6]
[un = 0.002]
model domain extent -1 1
contact cmat default model linear property kn @kn
ball create id 1 radius 0.05 position-y 0.0
ball create id 2 radius 0.05 position-y [0.1 - un]
ball attribute density 1000
ball fix velocity-x velocity-y spin
fish define fn_now
  fn_now = 0.0
  loop foreach local cp contact.list('ball-ball')
    fn_now = fn_now + contact.force.normal(cp)
  endloop
  t_now = mech.time.total
end
fish define enough
  enough = mech.step >= 250
end
fish history name 'f' @fn_now
fish history name 't' @t_now
history interval 10
model mechanical timestep fix 1e-4
model solve time 1.0 fish-halt @enough
history export 'f' vs 't' table 'force'
[npts = table.size('force')]
[f_last = table.y('force', npts)]
[t_last = table.x('force', npts)]
[steps = mech.step]
";
    let s = session();
    let png = dir.join("force.png");
    let src = format!(
        "{src}plot table 'force' file '{}' xlabel 'time [s]' ylabel 'Fn [N]'\n",
        png.display()
    );
    run_file(&s, &file(&dir, "hist.p2dat", &src));
    assert!(
        std::fs::metadata(&png).unwrap().len() > 1000,
        "a picture of the table"
    );
    assert_eq!(f64_of(&s, "steps"), 250.0, "fish-halt stopped the solve");
    assert_eq!(f64_of(&s, "npts"), 25.0, "one sample every 10 cycles");
    let f = f64_of(&s, "f_last");
    assert!((f - 2.0e6 * 0.002).abs() < 1e-6 * 4000.0, "kn·overlap: {f}");
    assert!((f64_of(&s, "t_last") - 250.0 * 1e-4).abs() < 1e-12);
}

/// Errors name the file, the line and the column as the user wrote them,
/// and the lines before the failing one have run (the model is as the last
/// line that ran left it).
#[test]
fn errors_are_at_the_users_line_and_column() {
    let dir = temp_dir("errors");
    let head = "model new\nmodel domain extent -1 1\nball create radius 0.1 position 0 0\n";
    let cases: &[(&str, &str, usize, usize, &str)] = &[
        (
            "intrinsic.p2dat",
            "fish define f\n  x = 1 + ball.frobnicate(2)\nend\n",
            5,
            11,
            "ball.frobnicate",
        ),
        ("syntax.p2dat", "[a = (1 + ]\n", 4, 10, "expected a value"),
        ("undefined.p2dat", "@nosuchfn\n", 4, 1, "nosuchfn"),
        (
            "block.p2dat",
            "fish define g\n  command\n    ball frobnicate\n  endcommand\nend\n@g\n",
            6,
            5,
            "frobnicate",
        ),
        (
            "unsupported.p2dat",
            "fish define h\n  local d = rblock.find(1)\nend\n",
            5,
            13,
            "rblock.find",
        ),
        (
            "unclosed.p2dat",
            "fish define u\n  if 1 = 1 then\nend\n",
            6,
            1,
            "'if'",
        ),
        (
            "command.p2dat",
            "ball create radius -1 position 0.5 0\n",
            4,
            20,
            "positive",
        ),
    ];
    for (name, tail, line, col, needle) in cases {
        let s = session();
        let path = file(
            &dir,
            name,
            &format!("{head}{tail}ball create radius 0.1 position 0.5 0.5\n"),
        );
        let e = s.run_file(&path).unwrap_err();
        assert_eq!((e.line, e.col), (*line, *col), "{name}: {e}");
        assert!(e.msg.contains(needle), "{name}: {e}");
        assert!(e.source.ends_with(name), "{name}: {e}");
        // The lines before ran; the line after did not.
        assert_eq!(s.world().balls().len(), 1, "{name}");
    }
}

/// A byte that is not UTF-8 in a comment (a GBK comment) is read with a
/// warning and the file runs; in a command word it is an error at its
/// column.
#[test]
fn files_that_are_not_utf8_run_or_fail_at_the_byte() {
    let dir = temp_dir("gbk");
    let mut bytes = b"model new\nmodel domain extent -1 1 ; \xb2\xe2\xca\xd4 GBK\n".to_vec();
    bytes.extend_from_slice(b"ball create radius 0.1 position 0 0\n");
    let p = dir.join("gbk.p2dat");
    std::fs::write(&p, &bytes).unwrap();
    let s = session();
    run_file(&s, &p.display().to_string());
    assert_eq!(s.world().balls().len(), 1);
    bytes.extend_from_slice(b"ball group \xb2\xe2 range id 1\n");
    std::fs::write(&p, &bytes).unwrap();
    let s = session();
    let e = s.run_file(&p.display().to_string()).unwrap_err();
    assert_eq!((e.line, e.col), (4, 12), "{e}");
    assert_eq!(s.world().balls().len(), 1);
}

/// `return` ends a file; `program call 'name'` finds `name.p2dat`; the
/// functions a called file defines stay callable by the caller; PFC 5
/// spellings (`def … end`, `call`, `set fish callback`, `history id`,
/// `cy`) run.
#[test]
fn called_files_return_and_pfc5_spellings() {
    let dir = temp_dir("call");
    let lib = "\
; a PFC 5 library
def wlen(a, b)
  wlen = math.sqrt(a*a + b*b)
end
def counter
  ncalls = ncalls + 1
  counter = ncalls
end
return
this line is never read
";
    file(&dir, "lib.p2dat", lib);
    let main = format!(
        "\
new
domain extent -1 1
call '{}'
[len = wlen(3, 4)]
ball create radius 0.1 position 0 0
ball attribute density 1000
set fish callback 9.0 @counter
history id 1 @counter
cy 20
",
        dir.join("lib").display()
    );
    let s = session();
    run_file(&s, &file(&dir, "main.p2dat", &main));
    assert_eq!(f64_of(&s, "len"), 5.0);
    assert_eq!(
        f64_of(&s, "ncalls"),
        20.0 + 2.0,
        "20 callbacks and 2 history samples"
    );
    assert_eq!(s.world().step(), 20);
    assert_eq!(s.world().histories().list.len(), 1);
}

/// FISH and rhai are one world: a `.rhai` script defines FISH functions
/// (`fish define` … `end`) and rhai functions, each calls the other, the
/// globals are shared; `;` lines are comments and `//` ends a command line.
#[test]
fn fish_and_rhai_call_each_other_and_share_globals() {
    let dir = temp_dir("world");
    let src = "\
; a PFC comment line in a .rhai file
model domain extent -1 1   // a rhai comment after a command
let scale = 2.0;
fn twice(x) { x * scale }
fish define area(r)
  area = math.pi * r^2 * twice(1)
  global fish_made = 42
end
let a = area(0.5);
let b = fish_made + 1;
ball create radius [twice(0.05)] position 0 0
";
    let s = session();
    run_file(&s, &file(&dir, "world.rhai", src));
    let a = f64_of(&s, "a");
    assert!((a - std::f64::consts::PI * 0.25 * 2.0).abs() < 1e-12, "{a}");
    assert_eq!(f64_of(&s, "b"), 43.0);
    assert_eq!(s.world().balls().radius[0], 0.1);
    // A command file then calls the rhai function and reads the rhai global.
    let p = file(&dir, "more.p2dat", "[c = twice(scale) + fish_made]\n");
    run_file(&s, &p);
    assert_eq!(f64_of(&s, "c"), 46.0);
}

/// A two-stage project: stage 1 builds the model with a FISH servo callback
/// and saves; stage 2, in a fresh session, restores and goes on with the
/// callback still on and its functions and globals back, exactly as one
/// uninterrupted run.
#[test]
fn a_two_stage_project_restores_functions_and_callbacks() {
    let dir = temp_dir("stages");
    let save = dir.join("stage1.p2sav").display().to_string();
    let build = "\
model new
model domain extent -1 1
model random 3
contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5
wall create id 1 vertices -0.5 0 0.5 0
ball generate number 8 radius 0.04 0.05 box -0.4 0.4 0.05 0.4
ball attribute density 2000 damp 0.3
model gravity 0 -9.81
[vtop = -0.01]
fish define push
  loop foreach local bp ball.list
    if ball.pos.y(bp) > 0.3 then
      ball.vel.y(bp) = vtop
    endif
  endloop
  pushes = pushes + 1
end
fish callback add @push -1.0
model cycle 200
";
    let stage1 = format!("{build}model save '{save}'\n");
    let stage2 = format!("model restore '{save}'\nmodel cycle 300\n");
    let one = session();
    run_file(&one, &file(&dir, "stage1.p2dat", &stage1));
    let two = session();
    run_file(&two, &file(&dir, "stage2.p2dat", &stage2));
    let whole = session();
    run_file(
        &whole,
        &file(&dir, "whole.p2dat", &format!("{build}model cycle 300\n")),
    );
    assert_eq!(two.world().state_hash(), whole.world().state_hash());
    assert_eq!(f64_of(&two, "pushes"), 500.0);
    assert_eq!(f64_of(&two, "vtop"), -0.01);
}

/// `range fish @f` selects the balls for which the function returns true;
/// `fish list` shows the functions and the globals with their values.
#[test]
fn range_fish_and_fish_list() {
    let dir = temp_dir("rangefish");
    let src = "\
model new
model domain extent -1 1
ball create id 1 radius 0.05 position -0.5 0
ball create id 2 radius 0.05 position 0.5 0
ball create id 3 radius 0.08 position 0 0.5
fish define right_or_big(bp)
  right_or_big = ball.pos.x(bp) > 0 | ball.radius(bp) > 0.07
end
ball group 'picked' range fish @right_or_big
[limit = 3]
";
    let s = session();
    run_file(&s, &file(&dir, "rf.p2dat", src));
    {
        let w = s.world();
        let picked: Vec<u64> = (0..w.balls().len())
            .filter(|&i| w.balls().group_name(i) == "picked")
            .map(|i| w.balls().id[i])
            .collect();
        assert_eq!(picked, vec![2, 3]);
    }
    let out = s.command("fish list").unwrap();
    assert!(out.contains("function right_or_big(bp)"), "{out}");
    assert!(out.contains("global limit = 3"), "{out}");
    // An unknown function is refused and nothing changes.
    let e = s.command("ball group 'x' range fish @nosuch").unwrap_err();
    assert_eq!(e.word, "@nosuch");
    // Walls too: the function gets each wall.
    s.run_source(
        "wall create id 1 vertices -0.9 -0.9 0.9 -0.9\nwall create id 2 vertices -0.9 0.9 0.9 0.9\nfn high(w) { w.pos_y > 0.0 }",
        "t",
        false,
    )
    .unwrap();
    s.command("wall delete range fish @high").unwrap();
    let ids: Vec<u64> = s.world().walls().iter().map(|w| w.id).collect();
    assert_eq!(ids, vec![1]);
}

/// An event callback with the wrong number of arguments says what the event
/// passes, naming the function and the cycle.
#[test]
fn event_callbacks_with_the_wrong_arguments_say_so() {
    let dir = temp_dir("eventargs");
    let src = "\
model new
model domain extent -1 1
contact cmat default model linear property kn 1e6
ball create id 1 radius 0.1 position 0 0
ball create id 2 radius 0.1 position 0.25 0
ball attribute density 1000
ball attribute velocity-x -1 range id 2
fish define touched(c, extra)
  hits = hits + 1
end
fish callback add @touched event contact_activated
model cycle 20000
";
    let s = session();
    let e = s.run_file(&file(&dir, "ev.p2dat", src)).unwrap_err();
    assert_eq!(e.line, 12, "{e}");
    assert!(e.msg.contains("@touched takes 2 argument(s)"), "{e}");
    assert!(e.msg.contains("passes 1: the contact"), "{e}");
    assert!(e.msg.contains("in cycle"), "{e}");
}

/// docs/FISH.md lists every intrinsic rpfc's FISH has (and the translator
/// refuses the others, naming them).
#[test]
fn every_intrinsic_is_documented() {
    let _s = session();
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/FISH.md")).unwrap();
    let missing: Vec<String> = rpfc::fish::intrinsics::catalog()
        .into_iter()
        .map(|n| n.trim_end_matches('=').to_string())
        .filter(|n| !doc.contains(&format!("`{n}`")) && !doc.contains(&format!("`{n}(")))
        .collect();
    assert!(missing.is_empty(), "not in docs/FISH.md: {missing:?}");
}

/// PFC 5's `whilestepping` makes a function a callback of every cycle;
/// `set @v = x` and `fish set @v = x` set globals.
#[test]
fn whilestepping_and_set() {
    let dir = temp_dir("stepping");
    let src = "\
new
domain extent -1 1
ball create radius 0.1 position 0 0
ball attribute density 1000
set @count = 0
fish set @step_size = 2
def tick
  whilestepping
  count = count + step_size
end
cycle 15
";
    let s = session();
    run_file(&s, &file(&dir, "ws.p2dat", src));
    assert_eq!(f64_of(&s, "count"), 30.0);
    assert_eq!(s.world().callbacks().len(), 1);
}

/// Measurement circles from FISH: PFC 5's `meas.stress(mp, i, j)` is the
/// component of `measure.stress`, and `measure create … tolerance` runs.
#[test]
fn measure_intrinsics() {
    let dir = temp_dir("meas");
    let src = "\
model new
model domain extent -1 1
contact cmat default model linear property kn 1e6
ball create id 1 radius 0.1 position 0 0
ball create id 2 radius 0.1 position 0.19 0
ball attribute density 1000
ball fix velocity spin
measure create id 1 position 0 0 radius 0.5 tolerance 1e-3
model cycle 1
[mp = measure.find(1)]
[syy = meas.stress(mp, 2, 2)]
[sxx = meas.stress(mp, 1, 1)]
[sxx2 = measure.stress.xx(mp)]
[por = measure.porosity(mp)]
";
    let s = session();
    run_file(&s, &file(&dir, "meas.p2dat", src));
    let (sxx, sxx2) = (f64_of(&s, "sxx"), f64_of(&s, "sxx2"));
    assert_eq!(sxx.to_bits(), sxx2.to_bits());
    assert!(sxx < 0.0, "the pressed pair in x gives compression: {sxx}");
    assert!(f64_of(&s, "syy").abs() < 1e-9 * sxx.abs());
    let por = f64_of(&s, "por");
    assert!(por > 0.0 && por < 1.0, "{por}");
}

/// Review findings, each a FISH rule: jumps out of sections and loops go
/// where FISH sends them, functions call themselves, a loop variable keeps
/// its value after the loop, the intrinsics without a dot are callable,
/// integer powers may be negative, `not` binds below comparisons, FISH 7's
/// `%` and `+=`, strings keep their `@`, and nesting or endless recursion is
/// an error rather than a crash.
#[test]
fn fish_rules_from_review() {
    let dir = temp_dir("review");
    let src = "\
fish define exit_loop_in_section
  local n = 0
  loop i (1, 10)
    section
      if i = 3 then
        exit loop
      endif
    endsection
    n = n + 1
  endloop
  exit_loop_in_section = n
end
fish define exit_section_in_loop
  local n = 0
  section
    loop i (1, 100)
      if i = 3 then
        exit section
      endif
    endloop
    n = 100
  endsection
  exit_section_in_loop = n + 2
end
fish define continue_in_section
  local n = 0
  loop i (1, 5)
    section
      if i = 3 then
        continue
      endif
      n = n + 1
    endsection
  endloop
  continue_in_section = n
end
fish define fact(n)
  if n <= 1 then
    fact = 1
  else
    fact = n * fact(n - 1)
  endif
end
fish define find6
  local l = list.sequence(10)
  loop n (1, 10)
    if l(n) = 6 then
      exit loop
    endif
  endloop
  find6 = n
end
fish define inc
  inc = 1
  inc += 2
end
fish define two
  calls = calls + 1
  return 2
end
fish define pick2(i)
  caseof i
    pick2 = 0
  case 1
    pick2 = 10
  case two
    pick2 = 20
  endcase
end
[calls = 0]
[pk = pick2(2)]
[x1 = exit_loop_in_section]
[x2 = exit_section_in_loop]
[x3 = continue_in_section]
[x4 = fact(5)]
[x5 = find6]
[c = comp(vector(1, 2), 2)]
[t = type(1.5)]
[n3 = array.size(array(3))]
[p = 2^-1]
[nb = not 0 = 1]
[m7 = 7 % 2]
[e5 = 1.e5]
[ic = inc]
fish set @s = 'a@b.com'
";
    let s = session();
    run_file(&s, &file(&dir, "review.p2dat", src));
    for (name, want) in [
        ("x1", 2.0),
        ("x2", 2.0),
        ("x3", 4.0),
        ("x4", 120.0),
        ("x5", 6.0),
        ("c", 2.0),
        ("t", 2.0),
        ("n3", 3.0),
        ("p", 0.5),
        ("m7", 1.0),
        ("e5", 1e5),
        ("ic", 3.0),
        ("pk", 20.0),
        ("calls", 1.0),
    ] {
        assert_eq!(f64_of(&s, name), want, "{name}");
    }
    assert_eq!(s.global("nb").unwrap().to_string(), "true");
    assert_eq!(s.global("s").unwrap().to_string(), "a@b.com");
    // Deep nesting and endless recursion are errors, not crashes.
    let deep = format!("[a = {}1{}]\n", "(".repeat(5000), ")".repeat(5000));
    let e = s.run_file(&file(&dir, "deep.p2dat", &deep)).unwrap_err();
    assert!(e.msg.contains("nested more than"), "{e}");
    let rec =
        "fish define ping\n  ping = pong\nend\nfish define pong\n  pong = ping\nend\n[z = ping]\n";
    let e = s.run_file(&file(&dir, "rec.p2dat", rec)).unwrap_err();
    assert!(e.msg.contains("more than 64 deep"), "{e}");
    assert!(
        e.msg.len() < 400,
        "one line, not one per level: {}",
        e.msg.len()
    );
    // A second else is an error at its line.
    let two = "fish define f\n  if 1 then\n  else\n  else\n  endif\nend\n";
    let e = s.run_file(&file(&dir, "else.p2dat", two)).unwrap_err();
    assert_eq!(e.line, 4, "{e}");
}

/// An error inside a function defined in a called file names that file
/// and the function's line and column; a failing command word is pointed
/// at as a whole word.
#[test]
fn errors_in_called_files_name_them() {
    let dir = temp_dir("calledfile");
    file(
        &dir,
        "sub.p2dat",
        "fish define f\n  local a = 1\n  f = a + 'x' * 2\nend\n",
    );
    let main = format!("program call '{}'\n[q = f]\n", dir.join("sub").display());
    let s = session();
    let e = s.run_file(&file(&dir, "main.p2dat", &main)).unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    assert!(
        e.msg.contains("sub:3:11)") || e.msg.contains("sub:3:"),
        "{e}"
    );
    let e = s
        .run_file(&file(
            &dir,
            "word.p2dat",
            "model domain extent -1 1\nball create radius 0.1\nball attribute damp 0.7 d 1\n",
        ))
        .unwrap_err();
    assert_eq!((e.line, e.col), (3, 25), "{e}");
}

/// On a line continued with `...`, errors are at the physical line and
/// column where the user wrote the offending word.
#[test]
fn errors_on_continued_lines_are_at_their_own_line() {
    let dir = temp_dir("continued");
    let s = session();
    let e = s
        .run_file(&file(
            &dir,
            "a.p2dat",
            "fish define f\n  local a = 1\n  local b = a + ...\n            math.foo(2)\nend\n",
        ))
        .unwrap_err();
    assert_eq!((e.line, e.col), (4, 13), "{e}");
    assert!(e.text.contains("math.foo"), "{e}");
    let e = s
        .run_file(&file(
            &dir,
            "b.p2dat",
            "model domain extent -1 1\nball create radius 0.1 ...\n   position 0 0 ...\n   colour 3\n",
        ))
        .unwrap_err();
    assert_eq!((e.line, e.col), (4, 4), "{e}");
}

/// A FISH function's value stays from one call to the next, an assignment
/// to its name outside it (`[stop_me = 0]`, as PFC scripts reset a halt
/// function before a solve) sets where the next call starts, and a
/// function defined again starts at 0.
#[test]
fn function_values_persist_between_calls() {
    let dir = temp_dir("fvalue");
    let s = session();
    run_file(
        &s,
        &file(
            &dir,
            "f.p2dat",
            "fish define cnt\n  cnt = cnt + 1\nend\n[a = cnt]\n[b = cnt]\n[cnt = 10]\n[c = cnt]\n\
             fish define halt\n  if 1 > 2 then\n    halt = 1\n  endif\nend\n[halt = 7]\n[h = halt]\n\
             fish define cnt\n  cnt = cnt + 1\nend\n[d = cnt]\n",
        ),
    );
    for (n, want) in [("a", 1.0), ("b", 2.0), ("c", 11.0), ("h", 7.0), ("d", 1.0)] {
        assert_eq!(f64_of(&s, n), want, "{n}");
    }
}
