//! PFC scripts run as they are (issue 12): the PFC 5/6/7 spellings and
//! habits of real scripts — abbreviations, `(x,y)` pairs, ranges, CMAT
//! defaults without a model, PFC 5 command words — and PFC's behaviour
//! where rpfc used to differ (partial `ball generate`), each checked
//! against a number or a behaviour that could fail.

use rpfc::command::CmdError;
use rpfc::script::Session;
mod common;
use common::{cmd, run, session};

fn cmd_err(s: &Session, line: &str) -> CmdError {
    match s.command(line) {
        Ok(out) => panic!("'{line}' should fail, but gave Ok({out:?})"),
        Err(e) => e,
    }
}

/// A CMAT default's property, as text (`None` when the type has no default).
fn cmat_prop(s: &Session, kind: usize, name: &str) -> Option<String> {
    let w = s.world();
    let slot = w.cmat().defaults[kind].as_ref()?;
    let m = w.registry().get(slot.model).get();
    let i = rpfc::contact_models::find_prop(m.props(), name)?;
    Some(m.get_prop(&slot.row, i).to_string())
}

/// The model name of a CMAT default.
fn cmat_model(s: &Session, kind: usize) -> Option<String> {
    let w = s.world();
    let slot = w.cmat().defaults[kind].as_ref()?;
    Some(w.registry().get(slot.model).get().name().to_string())
}

// ---------------------------------------------------------------- item 3

/// A prefix of a keyword and of keywords that extend it means that keyword
/// (`vel` → `velocity`, `force-app` → `force-applied`), hyphen parts
/// abbreviate, exact words win, and other ambiguities stay errors.
#[test]
fn abbreviations_mean_the_stem() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\nball create id 1 radius 0.1 pos 0.2 0.3\nball create id 2 radius 0.1 position-x 0.5",
    );
    cmd(&s, "ball attribute vel (1,2) range id 1");
    cmd(&s, "ball attribute force-app (3,4) range id 1");
    cmd(&s, "ball attribute force-app-y 7 range id 2");
    cmd(&s, "ball attribute vel-x -5 range id 2");
    cmd(&s, "ball attribute disp 0.01 0.02 range id 2");
    let w = s.world();
    let (i, j) = (
        w.balls().index_of(1).unwrap(),
        w.balls().index_of(2).unwrap(),
    );
    let b = w.balls();
    assert_eq!((b.pos[i].x, b.pos[i].y), (0.2, 0.3), "pos = position");
    assert_eq!((b.pos[j].x, b.pos[j].y), (0.5, 0.0), "position-x exact");
    assert_eq!((b.vel[i].x, b.vel[i].y), (1.0, 2.0), "vel = velocity");
    assert_eq!((b.force_app(i).x, b.force_app(i).y), (3.0, 4.0));
    assert_eq!(b.force_app(j).y, 7.0, "force-app-y = force-applied-y");
    assert_eq!(b.vel[j].x, -5.0, "vel-x = velocity-x");
    assert_eq!(
        (b.disp[j].x, b.disp[j].y),
        (0.01, 0.02),
        "disp = displacement"
    );
    drop(w);
    // `force` is a prefix of force-applied and force-contact: no stem.
    let e = cmd_err(&s, "ball attribute force 1 1");
    assert!(e.expected.contains("ambiguous"), "{e}");
    assert!(e.expected.contains("force-applied") && e.expected.contains("force-contact"));
}

// ---------------------------------------------------------------- item 2

/// `contact cmat default property ...` without `model` keeps the default's
/// model and changes its properties; `type` may come anywhere; quoted
/// property names are read.
#[test]
fn cmat_default_without_model_and_type_anywhere() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\ncontact cmat default model linear property kn 1e5 ks 2e5",
    );
    cmd(&s, "contact cmat default property kn 3e6");
    for k in 0..2 {
        assert_eq!(cmat_model(&s, k).as_deref(), Some("linear"));
        assert_eq!(cmat_prop(&s, k, "kn").as_deref(), Some("3000000"));
        assert_eq!(cmat_prop(&s, k, "ks").as_deref(), Some("200000"), "kept");
    }
    // `type` after the properties: only ball-facet changes.
    cmd(
        &s,
        "contact cmat default model linear property kn 7e4 type ball-facet",
    );
    assert_eq!(cmat_prop(&s, 0, "kn").as_deref(), Some("3000000"));
    assert_eq!(cmat_prop(&s, 1, "kn").as_deref(), Some("70000"));
    assert_eq!(
        cmat_prop(&s, 1, "ks").as_deref(),
        Some("0"),
        "a new model starts fresh"
    );
    // `type` between model and properties, quoted names.
    cmd(
        &s,
        "contact cmat default model burger type 'ball-ball' property 'bur_knk' 1e8 'bur_cnk' 2e8",
    );
    assert_eq!(cmat_model(&s, 0).as_deref(), Some("burger"));
    assert_eq!(cmat_prop(&s, 0, "bur_knk").as_deref(), Some("100000000"));
    assert_eq!(cmat_prop(&s, 0, "bur_cnk").as_deref(), Some("200000000"));
    assert_eq!(cmat_model(&s, 1).as_deref(), Some("linear"));
    // Without a model to keep, the error says which type lacks it.
    let t = session();
    run(&t, "model domain extent -1 1");
    let e = cmd_err(&t, "contact cmat default property kn 1e6");
    assert!(e.expected.contains("model NAME"), "{e}");
    assert!(e.expected.contains("ball-ball"), "{e}");
    assert!(t.world().cmat().defaults[0].is_none(), "nothing changed");
}

/// Quoted property names in `ball property`, `wall property` and
/// `contact property`.
#[test]
fn quoted_property_names() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1
contact cmat default model linear property kn 1e5
wall generate box -0.5 0.5
ball create id 1 radius 0.1 position 0 -0.41
ball property 'hz_shear' 30e9 'fric' 0.25
wall property 'kn' 5e5 'fric' 0.4
model clean",
    );
    {
        let w = s.world();
        assert_eq!(w.balls().prop("hz_shear", 0), Some(30e9));
        assert_eq!(w.balls().prop("fric", 0), Some(0.25));
        assert!(w
            .walls()
            .iter()
            .all(|wl| wl.props.get("fric") == Some(&0.4)));
        assert_eq!(w.contacts().len(), 1, "the ball touches the bottom wall");
    }
    cmd(&s, "contact property 'fric' 0.3 'kn' 2e6");
    let fric = common::eval_f64(&s, "contact.list()[0].prop(\"fric\")");
    let kn = common::eval_f64(&s, "contact.list()[0].prop(\"kn\")");
    assert_eq!((fric, kn), (0.3, 2e6));
}

/// `wall generate box ... one-wall` makes one closed wall that holds balls
/// like the four walls do; `id N` numbers the four walls from N.
#[test]
fn wall_generate_one_wall_and_ids() {
    let s = session();
    run(&s, "model domain extent -2 2\nwall generate id 10 box -1 1");
    {
        let w = s.world();
        let names: Vec<(u64, &str)> = w.walls().iter().map(|k| (k.id, k.name.as_str())).collect();
        assert_eq!(
            names,
            [
                (10, "boxWallBottom10"),
                (11, "boxWallRight11"),
                (12, "boxWallTop12"),
                (13, "boxWallLeft13")
            ]
        );
    }
    let one = session();
    let scene = |walls: &str| {
        format!(
            "model domain extent -2 2
contact cmat default model linear property kn 1e6 ks 1e6
{walls}
ball create id 1 radius 0.1 position 0.3 0
ball attribute density 1000 damp 0.7 velocity (0,-1)
model gravity 0 -10
model cycle 3000"
        )
    };
    run(&one, &scene("wall generate box (-1,1) (-1,1) one-wall"));
    let four = session();
    run(&four, &scene("wall generate box -1 1"));
    let w = one.world();
    assert_eq!(w.walls().len(), 1);
    let wl = &w.walls()[0];
    assert_eq!((wl.id, wl.name.as_str(), wl.facets()), (1, "vessel1", 4));
    assert_eq!(wl.vertices.first(), wl.vertices.last(), "closed polyline");
    let y1 = w.balls().pos[0].y;
    let y4 = four.world().balls().pos[0].y;
    // The ball rests on the bottom side, as on the bottom wall of four.
    assert!((y1 - (-0.9)).abs() < 0.01, "ball at y = {y1}");
    assert!((y1 - y4).abs() < 1e-9, "one wall {y1} vs four walls {y4}");
    let e = cmd_err(&one, "wall generate plane one-wall");
    assert!(e.expected.contains("one-wall"), "{e}");
}

/// `wall generate plane [position x y] [dip d]`: a straight wall across
/// the domain; a ball above it comes to rest on it.
#[test]
fn wall_generate_plane() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2
contact cmat default model linear property kn 1e6 ks 1e6
wall generate plane position 0 -0.5
ball create id 1 radius 0.1 position 1.5 0
ball attribute density 1000 damp 0.7
model gravity 0 -10
model cycle 3000",
    );
    {
        let w = s.world();
        let wl = &w.walls()[0];
        assert_eq!(wl.name, "plane1");
        let (a, b) = (wl.vertices[0], wl.vertices[1]);
        assert_eq!((a.x, a.y, b.x, b.y), (-2.0, -0.5, 2.0, -0.5));
        let y = w.balls().pos[0].y;
        assert!(
            (y - (-0.4)).abs() < 0.01,
            "ball rests on the plane: y = {y}"
        );
    }
    // A dipping plane through the origin ends on the domain's boundary.
    let t = session();
    run(&t, "model domain extent -2 2\nwall generate plane dip 60");
    let w = t.world();
    let v = &w.walls()[0].vertices;
    let slope = (v[1].y - v[0].y) / (v[1].x - v[0].x);
    assert!(
        (slope + 60f64.to_radians().tan()).abs() < 1e-12,
        "slope {slope}"
    );
    assert!(
        (v[0].y - 2.0).abs() < 1e-12 && (v[1].y + 2.0).abs() < 1e-12,
        "{v:?}"
    );
    drop(w);
    let e = cmd_err(&t, "wall generate plane position 0 5");
    assert!(e.expected.contains("does not cross"), "{e}");
}

/// `(x,y)` pairs where two numbers are read, with or without a space
/// between the vectors.
#[test]
fn vectors_as_pairs() {
    let s = session();
    run(
        &s,
        "model domain extent (-30,30)(-60,75)
ball generate number 20 radius 1 box (-10,10) (0,20)
wall create vertices (-5,-5) (5,-5)(5,5)",
    );
    let w = s.world();
    let d = w.domain().unwrap();
    assert_eq!((d.lo.x, d.hi.x, d.lo.y, d.hi.y), (-30.0, 30.0, -60.0, 75.0));
    assert_eq!(w.balls().len(), 20);
    for i in 0..20 {
        let p = w.balls().pos[i];
        assert!(
            p.x >= -9.0 && p.x <= 9.0 && p.y >= 1.0 && p.y <= 19.0,
            "{p:?}"
        );
    }
    assert_eq!(w.walls()[0].vertices.len(), 3);
    assert_eq!(w.walls()[0].vertices[2].y, 5.0);
}

/// `range set id N`, `range set name 'n'` for walls; `range circle`,
/// `range polygon` select by position.
#[test]
fn ranges_set_circle_polygon() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2\nwall generate box -1 1\nmodel random 3\nball generate number 60 radius 0.05 box -1 1",
    );
    cmd(&s, "wall delete range set id 2");
    cmd(&s, "wall delete range set name 'boxWallTop3'");
    let ids: Vec<u64> = s.world().walls().iter().map(|w| w.id).collect();
    assert_eq!(ids, [1, 4]);
    let e = cmd_err(&s, "ball delete range set name 'x'");
    assert!(e.expected.contains("walls"), "{e}");

    let pos: Vec<(f64, f64)> = s.world().balls().pos.iter().map(|p| (p.x, p.y)).collect();
    // Circle about (0.2, -0.1), radius 0.5; and about the origin by default.
    let inside = |c: (f64, f64), r: f64| {
        pos.iter()
            .filter(|p| ((p.0 - c.0).powi(2) + (p.1 - c.1).powi(2)).sqrt() <= r)
            .count()
    };
    let n = |line: &str| -> usize {
        let out = cmd(&s, line);
        out.split_whitespace().next().unwrap().parse().unwrap()
    };
    let want = inside((0.2, -0.1), 0.5);
    assert!(want > 3 && want < 60, "a test that can fail: {want}");
    assert_eq!(
        n("ball group 'c' range circle center 0.2 -0.1 radius 0.5"),
        want
    );
    assert_eq!(
        n("ball group 'o' range circle radius 0.6"),
        inside((0.0, 0.0), 0.6)
    );
    assert_eq!(
        n("ball group 'p' range circle position (0.2,-0.1) radius 0.5"),
        want
    );
    // The triangle (−1,−1) (1,−1) (−1,1): x + y ≤ 0 inside the box.
    let tri = pos.iter().filter(|p| p.0 + p.1 < 0.0).count();
    assert!(tri > 5 && tri < 55);
    assert_eq!(n("ball group 't' range polygon -1 -1 1 -1 -1 1"), tri);
    let e = cmd_err(&s, "ball group 't' range polygon 0 0 1 1");
    assert!(e.expected.contains("three vertices"), "{e}");
}

/// `ball distribute ... range ... group g slot s`: every new ball lies in
/// the range and is in the group under that slot; the solid area refers to
/// the part of the box the range covers.
#[test]
fn distribute_with_range_group_slot() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2
ball distribute porosity 0.3 radius 0.04 0.05 box -1 1 group 'sand' slot 'layer' range position-y -1 0",
    );
    let w = s.world();
    let b = w.balls();
    assert!(b.len() > 50);
    let mut area = 0.0;
    for i in 0..b.len() {
        assert!(b.pos[i].y <= 0.0, "centre in range: {:?}", b.pos[i]);
        assert!(b.in_group(i, "sand", Some("layer")));
        area += std::f64::consts::PI * b.radius[i] * b.radius[i];
    }
    // (1 - 0.3) of the half box the range covers, within one ball's area.
    let target = 0.7 * 2.0;
    assert!(area >= target && area < target + 0.01, "area {area}");
    drop(w);
    let t = session();
    run(
        &t,
        "model domain extent -2 2\nball generate number 5 radius 0.1 box -1 1 group 'g' slot 'two'",
    );
    let w = t.world();
    assert!((0..5).all(|i| w.balls().in_group(i, "g", Some("two"))));
    assert!(!w.balls().in_group(0, "g", Some("Default")));
}

/// PFC 7 energy names in `model history ... mechanical energy`, a quoted
/// history name in `ball history`, `history interval = n`, and `model
/// mechanical time-total 0` resetting the time.
#[test]
fn histories_energies_and_time() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2
contact cmat default model linear property kn 1e6 ks 1e6
wall generate box -1 1
ball create id 1 radius 0.1 position 0 0.5
ball attribute density 1000
model gravity 0 -10
model energy on
history interval = 7
model history name \"2\" mechanical energy energy-kinetic
model history name \"3\" mechanical energy energy-strain
model history name \"4\" mechanical energy energy-rrstrain
ball history name \"11\" position-y id 1
model cycle 700",
    );
    let w = s.world();
    assert_eq!(w.histories().interval, 7);
    let h = |n: &str| &w.histories().list[w.histories().find(n).unwrap()];
    let ke = h("2");
    assert!(ke.values.len() >= 100, "{} samples", ke.values.len());
    let last = *ke.values.last().unwrap();
    assert!(last > 0.0);
    assert_eq!(
        last,
        w.kinetic_energy(),
        "energy-kinetic is the kinetic energy"
    );
    assert_eq!(
        *h("3").values.last().unwrap(),
        w.energy_by_name("estrain").unwrap()
    );
    assert!(
        h("4").values.iter().all(|&v| v == 0.0),
        "no rrlinear contacts: 0"
    );
    assert_eq!(*h("11").values.last().unwrap(), w.balls().pos[0].y);
    assert!(h("11").values[0] > h("11").values[99], "the ball fell");
    let t = w.time();
    assert!(t > 0.0);
    drop(w);
    let e = cmd_err(&s, "model history mechanical energy energy-magic");
    assert!(e.word.contains("energy-magic"), "{e}");
    cmd(&s, "model mechanical time-total 0.0");
    assert_eq!(s.world().time(), 0.0);
    cmd(&s, "model cycle 1");
    assert!(s.world().time() < t / 100.0);
}

/// PFC 7 words rpfc accepts without an effect say so in one line.
#[test]
fn accepted_no_ops_say_so() {
    let s = session();
    run(&s, "model domain extent -1 1\nball create radius 0.1");
    let h = s.world().state_hash();
    for line in [
        "model orientation-tracking on",
        "plot bitmap filename 'x.png'",
        "plot movie active on",
    ] {
        let out = cmd(&s, line);
        assert_eq!(out.lines().count(), 1, "{line}: {out}");
        assert!(
            out.contains("rpfc") || out.contains("always"),
            "{line}: {out}"
        );
    }
    assert_eq!(s.world().state_hash(), h);
}

// ---------------------------------------------------------------- item 1

/// PFC 5 command words abbreviate (`cy`, `cyc`, `sol`, `res`), `call`,
/// `set echo`; the same run spelled in PFC 7 gives the same state.
#[test]
fn pfc5_words_abbreviate() {
    let dir = common::temp_dir("pfc5-words");
    let sub = dir.join("sub.p2dat");
    std::fs::write(&sub, "ball create id 2 radius 0.1 position 0.5 0\n").unwrap();
    let a = session();
    run(
        &a,
        &format!(
            "new\ndomain extent -1 1\nset gravity 0 -9.81\nset echo off\n\
             ball create id 1 radius 0.1 position 0 0\ncall '{}'\nball attribute density 1000\n\
             cy 10\ncyc 5\nsol cycles 7\nsav '{}'",
            sub.display(),
            dir.join("a").display()
        ),
    );
    let b = session();
    run(
        &b,
        "model new\nmodel domain extent -1 1\nmodel gravity 0 -9.81\nprogram echo off\n\
         ball create id 1 radius 0.1 position 0 0\nball create id 2 radius 0.1 position 0.5 0\n\
         ball attribute density 1000\nmodel cycle 22",
    );
    assert_eq!(a.world().step(), 22);
    assert_eq!(a.world().balls().len(), 2, "call ran the file");
    assert_eq!(a.world().state_hash(), b.world().state_hash());
    let c = session();
    cmd(&c, &format!("res '{}'", dir.join("a").display()));
    assert_eq!(c.world().step(), 22, "res = restore");
    // An exact PFC 7 family still wins; `ca` (calm or call) is ambiguous.
    let e = cmd_err(&c, "ca");
    assert!(
        e.expected.contains("unknown") || e.expected.contains("ambiguous"),
        "{e}"
    );
    assert_eq!(c.world().step(), 22);
}

/// `set fish callback p @f` registers, `... remove @f` removes; `history
/// id n @f`, `history add id n fish @f`, `history id n mechanical age`,
/// `history id n ball xvelocity id i` name histories 'n'; `hist write 1 2
/// file f` writes the first two histories by position.
#[test]
fn pfc5_callbacks_and_histories() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1
ball create id 1 radius 0.1 position 0 0
ball attribute density 1000 velocity-x 0.5
let calls = 0;
fn tick() { calls += 1; }
fn answer() { 42.0 }
history interval 2",
    );
    cmd(&s, "set fish callback -1.0 @tick");
    assert_eq!(s.world().callbacks().len(), 1);
    assert_eq!(s.world().callbacks()[0].point, Some(-1.0));
    cmd(&s, "history id 5 @answer");
    cmd(&s, "history add id 6 fish @answer");
    cmd(&s, "history id 7 mechanical age");
    cmd(&s, "history id 8 ball xvelocity id 1");
    cmd(&s, "model cycle 10");
    assert_eq!(
        common::eval_f64(&s, "calls"),
        10.0,
        "the callback ran every cycle"
    );
    cmd(&s, "set fish callback -1.0 remove @tick");
    assert!(s.world().callbacks().is_empty());
    {
        let w = s.world();
        let names: Vec<&str> = w.histories().list.iter().map(|h| h.name.as_str()).collect();
        assert_eq!(names, ["5", "6", "7", "8"]);
        let h = &w.histories().list;
        assert!(h[0].values.iter().chain(&h[1].values).all(|&v| v == 42.0));
        assert_eq!(*h[2].values.last().unwrap(), w.time(), "age = time-total");
        assert_eq!(*h[3].values.last().unwrap(), 0.5, "xvelocity = velocity-x");
    }
    let e = cmd_err(&s, "set fish callback @tick");
    assert!(e.expected.contains("cycle point"), "{e}");
    let dir = common::temp_dir("pfc5-hist");
    let f = dir.join("h.csv");
    cmd(&s, &format!("hist write 1 2 file '{}'", f.display()));
    let text = std::fs::read_to_string(&f).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header.split(',').count(),
        4,
        "step, time, two histories: {header}"
    );
    assert!(header.contains('5') && header.contains('6') && !header.contains('7'));
    // A name wins over a position: history '7' exists.
    cmd(&s, &format!("history write 7 file '{}'", f.display()));
    let text = std::fs::read_to_string(&f).unwrap();
    assert!(text.lines().next().unwrap().contains('7'));
}

// ---------------------------------------------------------------- item 4

/// A `ball generate` whose balls do not all fit keeps those placed and
/// says how many, as PFC does; `strict` refuses and creates nothing.
#[test]
fn generate_places_what_fits() {
    let line = "ball generate number 100 radius 0.3 box -1 1 tries 3000";
    let s = session();
    run(&s, "model domain extent -1 1\nmodel random 5");
    let e = cmd_err(&s, &format!("{line} strict"));
    assert!(e.expected.contains("cannot hold 100"), "{e}");
    assert_eq!(s.world().balls().len(), 0);
    let out = cmd(&s, line);
    let n = s.world().balls().len();
    assert!(n > 3 && n < 100, "{n} balls");
    assert!(out.starts_with(&format!("{n} of 100 balls")), "{out}");
    // They do not overlap and lie inside the box.
    let w = s.world();
    let b = w.balls();
    for i in 0..n {
        assert!(b.pos[i].x.abs() <= 0.7 + 1e-12 && b.pos[i].y.abs() <= 0.7 + 1e-12);
        for j in 0..i {
            assert!((b.pos[i] - b.pos[j]).length() >= 0.6, "{i} {j}");
        }
    }
}

/// `contact method NAME` checks the name with no contacts to run it on.
#[test]
fn contact_method_checks_the_name_without_contacts() {
    let s = session();
    run(&s, "model domain extent -1 1");
    let e = cmd_err(&s, "contact method deformibility emod 1e8 kratio 1");
    assert!(e.expected.contains("no contact model has a method"), "{e}");
    assert!(e.expected.contains("deformability"), "{e}");
    assert_eq!(e.suggestion.as_deref(), Some("deformability"));
    let out = cmd(&s, "contact method deform emod 1e8 kratio 1");
    assert!(out.starts_with("0 contacts"), "{out}");
}

// ---------------------------------------------------------------- item 5

/// `model cycle` and `model solve` say how they ended, with numbers the
/// model holds.
#[test]
fn cycle_and_solve_summaries() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1
contact cmat default model linear property kn 1e5 ks 1e5 fric 0.5
wall generate box -0.5 0.5
model random 7
ball generate number 30 radius 0.04 0.06 box -0.5 0.5
ball attribute density 2500 damp 0.7
model gravity 0 -9.81",
    );
    let out = cmd(&s, "model cycle 100");
    let time = s.world().time();
    assert_eq!(
        out,
        format!("cycle: 100 cycles, time {time:.6e} s (step 100)")
    );
    let out = cmd(&s, "model solve ratio-average 1e-3");
    let w = s.world();
    let ratio = w.ratios().average;
    assert!(ratio <= 1e-3);
    let steps = w.step() - 100;
    assert_eq!(
        out,
        format!(
            "solve: ratio-average {ratio:.3e} <= {:.3e} after {steps} cycles, time {:.6e} s",
            1e-3,
            w.time()
        )
    );
    drop(w);
    let out = cmd(&s, "model solve ratio-average 1e-30 cycles 20");
    assert!(
        out.starts_with("solve: cycles 20 >= 20 after 20 cycles"),
        "{out}"
    );
}

/// A command whose range selects nothing says so; listings are in words.
#[test]
fn empty_ranges_and_listings_in_words() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1
ball create id 1 radius 0.1 position 0 0
wall generate box -0.5 0.5
contact cmat default model linear method deformability emod 1e8 kratio 2.5 property fric 0.4
contact cmat add 1 model linear property kn 3e5 range group 'sand' position-x -1 0 not
ball history velocity-y id 1
model history name 'e' mechanical energy energy-kinetic",
    );
    let out = cmd(&s, "ball attribute damp 0.1 range id 5");
    assert_eq!(out, "ball attribute: the range matched no balls");
    assert_eq!(
        cmd(&s, "wall attribute velocity-x 1 range set id 9"),
        "wall attribute: the range matched no walls"
    );
    assert_eq!(
        cmd(&s, "ball fix velocity range id 1"),
        "",
        "a ball was fixed"
    );
    let t = session();
    run(&t, "model domain extent -1 1");
    assert_eq!(
        cmd(&t, "ball property kn 1"),
        "ball property: there are no balls"
    );

    let cm = cmd(&s, "contact cmat list");
    let lines: Vec<&str> = cm.lines().collect();
    // Deformability gives kn = E (equal radii) and kn = 2E (ball on a
    // wall), ks = kn / kratio.
    assert!(
        lines[0].starts_with("default ball-ball: model linear")
            && lines[0].contains("kn=100000000 (by deformability)")
            && lines[0].contains("ks=40000000 (by deformability)")
            && lines[0].contains("fric=0.4")
            && lines[0].contains("method deformability emod 100000000 kratio 2.5"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].contains("kn=200000000 (by deformability)"),
        "{}",
        lines[1]
    );
    assert!(!cm.contains("kn*=0"), "{cm}");
    assert!(
        lines[2].starts_with("entry 1 (range group 'sand' position-x -1 0 not)")
            && lines[2].contains("kn=300000"),
        "{}",
        lines[2]
    );

    let hl = cmd(&s, "history list");
    let lines: Vec<&str> = hl.lines().collect();
    assert_eq!(lines[0], "interval 10 cycles, 2 histories");
    assert_eq!(lines[1].trim(), "1 '1': ball 1 velocity-y, 0 samples");
    assert_eq!(
        lines[2].trim(),
        "2 'e': model mechanical energy kinetic, 0 samples"
    );
    assert!(!hl.contains("Ball("), "{hl}");
}

/// A surface property no contact model in use inherits changes nothing:
/// `ball property` says so, and points to `ball attribute` for attribute
/// names; a property a model inherits is set without a word.
#[test]
fn ball_property_nobody_reads_warns() {
    let s = session();
    s.command("model domain extent -1 1").unwrap();
    s.command("contact cmat default model linear property kn 1e5")
        .unwrap();
    s.command("ball create radius 0.1 position 0 0").unwrap();
    let out = s.command("ball property damp 0.7").unwrap();
    assert!(
        out.starts_with("warning: ball property 'damp'") && out.contains("ball attribute damp"),
        "{out}"
    );
    let out = s.command("ball property fric 0.3").unwrap();
    assert!(out.is_empty(), "fric is inherited by linear: {out}");
    s.command("wall create vertices -1 -0.5 1 -0.5").unwrap();
    let out = s.command("wall property 'kn_typo' 1").unwrap();
    assert!(
        out.contains("wall property 'kn_typo': no contact model"),
        "{out}"
    );
}

/// PFC 5 attribute names (`contactmoment`, `xdisplacement`, …) are the
/// PFC 7 quantities.
#[test]
fn pfc5_attribute_names() {
    let s = session();
    s.command("model domain extent -1 1").unwrap();
    s.command("ball create radius 0.1 position 0 0").unwrap();
    s.command("ball attribute xdisplacement 0.25 ydisplacement -0.5 appliedforce (1,2)")
        .unwrap();
    let w = s.world();
    assert_eq!(w.balls().disp[0].x, 0.25);
    assert_eq!(w.balls().disp[0].y, -0.5);
    assert_eq!(
        (w.balls().force_app(0).x, w.balls().force_app(0).y),
        (1.0, 2.0)
    );
    drop(w);
    s.command("ball attribute contactmoment multiply 0")
        .unwrap();
}

/// PFC 2D lists a wall's facets as pairs of end points; pairs that join end
/// to start make one polyline. PFC's plot-window commands are accepted.
#[test]
fn wall_facet_pairs_and_plot_windows() {
    let s = session();
    s.command("model domain extent -1 1").unwrap();
    s.command("wall create id 100 vertices -0.5 0 -0.5 0.5 -0.5 0.5 0.5 0.5 0.5 0.5 0.5 0")
        .unwrap();
    {
        let w = s.world();
        assert_eq!(w.walls()[0].vertices.len(), 4, "three facets");
    }
    let e = s
        .command("wall create vertices 0 0 0.2 0 0.3 0 0.3 0.2 0.3 0.2")
        .unwrap_err();
    assert!(e.expected.contains("coincide"), "{e}");
    for line in [
        "plot create view 'v'",
        "plot add ball shape ball",
        "plot clear",
    ] {
        let out = s.command(line).unwrap();
        assert!(out.starts_with("note: plot"), "{line}: {out}");
    }
}
