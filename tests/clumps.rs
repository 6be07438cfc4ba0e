//! Clumps (reference §4): mass and inertia of the union of the pebbles
//! against closed forms, free flight keeping momentum and angular momentum,
//! no contacts inside a clump, a clump on a slope sliding or rolling as its
//! shape says, ball commands passing over pebbles, save/restore, and bad
//! input.

mod common;
use common::{assert_close, cmd, cmd_err, eval_f64, run, session, temp_dir};
use std::f64::consts::PI;

fn f(s: &rpfc::script::Session, e: &str) -> f64 {
    eval_f64(s, e)
}

#[test]
fn mass_and_inertia_of_overlapping_pebbles_and_a_ring() {
    let s = session();
    // Two unit pebbles 1 apart: area 2π − lens, lens = 2acos(d/2) − (d/2)√(4 − d²).
    run(
        &s,
        "model domain extent -10 10\n\
         clump create id 1 pebbles 2 1 (0,0) 1 (1,0) density 2\n",
    );
    let d: f64 = 1.0;
    let lens = 2.0 * (d / 2.0).acos() - 0.5 * d * (4.0 - d * d).sqrt();
    let area = 2.0 * PI - lens;
    assert_close("mass", f(&s, "clump.find(1).mass"), 2.0 * area, 1e-12);
    assert_close("centroid x", f(&s, "clump.find(1).pos_x"), 0.5, 1e-12);
    // The polar moment about the centroid against a fine midpoint grid of
    // the union (h = 1e-3: error of order h² over the boundary, < 1e-5).
    let h = 1e-3;
    let mut j = 0.0;
    let n = (2.0 / h) as i64;
    for ix in -n..=(n + (1.0 / h) as i64) {
        for iy in -n..=n {
            let (x, y) = (ix as f64 * h + 0.5 * h, iy as f64 * h + 0.5 * h);
            if x * x + y * y <= 1.0 || (x - 1.0) * (x - 1.0) + y * y <= 1.0 {
                j += ((x - 0.5) * (x - 0.5) + y * y) * h * h;
            }
        }
    }
    assert_close("moi", f(&s, "clump.find(1).moi"), 2.0 * j, 1e-4);
    // Eight pebbles of radius 0.5 on a circle of radius 3 (apart): the sum
    // of discs, each with its parallel-axis term.
    let mut src = String::from("clump create id 2 density 1 pebbles 8");
    for k in 0..8 {
        let t = k as f64 * PI / 4.0;
        src += &format!(" 0.5 ({},{})", 3.0 * t.cos(), 3.0 * t.sin());
    }
    run(&s, &src);
    let a1 = PI * 0.25;
    assert_close("ring mass", f(&s, "clump.find(2).mass"), 8.0 * a1, 1e-12);
    assert_close(
        "ring moi",
        f(&s, "clump.find(2).moi"),
        8.0 * (a1 * 0.25 / 2.0 + a1 * 9.0),
        1e-12,
    );
}

#[test]
fn a_clump_in_free_flight_keeps_momentum_and_angular_momentum() {
    let s = session();
    run(
        &s,
        "model domain extent -100 100\n\
         clump create id 1 pebbles 3 0.1 (0,0) 0.08 (0.12,0.02) 0.05 (0.05,0.1) density 2500\n\
         clump attribute velocity (1.5,-0.5) spin 3.0\n\
         model mechanical timestep fix 1e-3\n",
    );
    let l = |s: &rpfc::script::Session| {
        run(
            s,
            "let c = clump.find(1);\nlet lz = c.mass * (c.pos_x * c.vel_y - c.pos_y * c.vel_x) + c.moi * c.spin;\n",
        );
        f(s, "lz")
    };
    let (l0, x0) = (l(&s), f(&s, "clump.find(1).pos_x"));
    cmd(&s, "model cycle 2000");
    assert_eq!(f(&s, "clump.find(1).vel_x"), 1.5);
    assert_eq!(f(&s, "clump.find(1).spin"), 3.0);
    // Exact but for the rounding of 2000 position increments.
    assert_close("angular momentum", l(&s), l0, 1e-10);
    assert_close("x after 2 s", f(&s, "clump.find(1).pos_x") - x0, 3.0, 1e-12);
    // The pebbles keep their places in the clump: distance from the
    // centroid unchanged, turned by 6 rad.
    assert_close(
        "orientation",
        f(&s, "clump.find(1).orientation"),
        6f64.to_degrees(),
        1e-12,
    );
    let r = |s: &rpfc::script::Session| {
        run(
            s,
            "let c = clump.find(1);\nlet p = c.pebbles[0];\nlet rp = ((p.pos_x - c.pos_x) ** 2 + (p.pos_y - c.pos_y) ** 2).sqrt();\n",
        );
        f(s, "rp")
    };
    let r1 = r(&s);
    cmd(&s, "model cycle 123");
    assert_close("pebble distance from the centroid", r(&s), r1, 1e-12);
}

/// `clump attribute displacement` resets what the clump and its pebbles
/// have moved (pictures and contours read the pebbles'), and the
/// displacement then accumulates again from zero.
#[test]
fn clump_displacement_can_be_reset() {
    let s = session();
    run(
        &s,
        "model domain extent -100 100\n\
         clump create id 1 pebbles 2 0.1 (0,0) 0.08 (0.12,0.02) density 2500\n\
         clump attribute velocity (1.5,-0.5)\n\
         model mechanical timestep fix 1e-3\n\
         model cycle 1000\n",
    );
    assert_close("x moved", f(&s, "clump.find(1).disp.x"), 1.5, 1e-12);
    assert_close(
        "pebble x moved",
        f(&s, "clump.find(1).pebbles[1].disp.x"),
        1.5,
        1e-12,
    );
    cmd(&s, "clump attribute displacement (0,0) range id 1");
    assert_eq!(f(&s, "clump.find(1).disp.x"), 0.0);
    assert_eq!(f(&s, "clump.find(1).pebbles[0].disp.y"), 0.0);
    cmd(&s, "model cycle 500");
    assert_close("y moved since", f(&s, "clump.find(1).disp.y"), -0.25, 1e-12);
    assert_close(
        "pebble y moved since",
        f(&s, "clump.find(1).pebbles[1].disp.y"),
        -0.25,
        1e-12,
    );
}

#[test]
fn pebbles_of_one_clump_never_touch_but_clumps_do() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
         clump create id 1 pebbles 3 0.05 (0,0) 0.05 (0.06,0) 0.05 (0.03,0.05) density 1000\n\
         model cycle 10\n",
    );
    assert_eq!(f(&s, "contact.num()"), 0.0);
    // A second clump overlapping the first: contacts between them only.
    run(
        &s,
        "clump create id 2 pebbles 2 0.05 (0.15,0) 0.05 (0.2,0) density 1000\n\
         model cycle 1\n",
    );
    let n = f(&s, "contact.num()");
    assert!(n >= 1.0, "{n}");
    assert_eq!(
        f(
            &s,
            "contact.list().filter(|c| c.id1 > 1000000000 && c.id2 > 1000000000).len()"
        ),
        n,
        "the contacts are pebble–pebble"
    );
    // The two clumps push apart with equal and opposite forces.
    assert_close(
        "action and reaction",
        f(&s, "clump.find(1).force_contact.x"),
        -f(&s, "clump.find(2).force_contact.x"),
        1e-12,
    );
    // Ball commands pass over pebbles.
    assert_eq!(f(&s, "ball.num()"), 0.0);
    assert_eq!(f(&s, "ball.list().len()"), 0.0);
    let out = cmd(&s, "ball delete");
    assert!(out.starts_with("0 balls"), "{out}");
    assert_eq!(f(&s, "clump.num()"), 2.0);
    cmd(&s, "clump delete range id 2");
    assert_eq!(f(&s, "clump.num()"), 1.0);
    cmd(&s, "model cycle 1");
    assert_eq!(f(&s, "contact.num()"), 0.0);
}

/// Gravity at 30° to a flat wall (the wall is the slope). A one-pebble
/// clump rolls without slipping (μ = 0.3 ≥ tanθ/3) at a = (2/3)g sinθ; a
/// dimer lying on the slope slides at a = g(sinθ − μ cosθ).
#[test]
fn a_clump_on_a_slope_rolls_or_slides_as_its_shape_says() {
    let th = 30f64.to_radians();
    let (g, mu) = (9.81, 0.3);
    let run_on_slope = |pebbles: &str| {
        let s = session();
        run(
            &s,
            &format!(
                "model domain extent -5 50 -1 1\n\
                 contact cmat default model linear property kn 1e7 ks 1e7 fric {mu} dp_nratio 0.7\n\
                 wall create vertices -5 0 50 0\n\
                 clump create id 1 density 1000 pebbles {pebbles}\n\
                 model gravity {} {}\n\
                 model mechanical timestep fix 2e-5\n\
                 model cycle 10000\n",
                g * th.sin(),
                -g * th.cos()
            ),
        );
        let (x0, v0) = (f(&s, "clump.find(1).pos_x"), f(&s, "clump.find(1).vel_x"));
        cmd(&s, "model cycle 25000");
        let t = 0.5;
        let (x1, v1) = (f(&s, "clump.find(1).pos_x"), f(&s, "clump.find(1).vel_x"));
        let a = (v1 - v0) / t;
        eprintln!("{pebbles}: a = {a} m/s² (x {x0} → {x1})");
        (a, f(&s, "clump.find(1).spin"))
    };
    // Placed near the static overlap, damped: no hop at the start.
    let (a_roll, w) = run_on_slope("1 0.1 (0,0.09997)");
    assert_close("rolling", a_roll, 2.0 / 3.0 * g * th.sin(), 0.01);
    assert!(w < 0.0, "rolls clockwise down the slope: spin {w}");
    let (a_slide, _) = run_on_slope("2 0.1 (0,0.09997) 0.1 (0.15,0.09997)");
    assert_close("sliding", a_slide, g * (th.sin() - mu * th.cos()), 1e-6);
}

/// Density scaling (`timestep scale`, as sample preparation uses) settles
/// a pile of clumps; back at real masses the clumps keep their momentum. A
/// destroy condition takes whole clumps.
#[test]
fn clumps_settle_under_density_scaling_and_leave_whole() {
    let s = session();
    let mut src = String::from(
        "model domain extent -1 1 -1 2 condition stop destroy\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.5\n\
         wall create vertices -0.5 0 -0.5 -0.5 0.5 -0.5 0.5 0\n\
         clump template create name 'd' pebbles 2 0.04 (-0.03,0) 0.04 (0.03,0)\n",
    );
    for k in 0..12 {
        src += &format!(
            "clump replicate name 'd' position ({},{}) angle {} density 2000\n",
            -0.3 + 0.2 * (k % 4) as f64,
            -0.4 + 0.12 * (k / 4) as f64,
            17 * k
        );
    }
    src += "clump attribute damp 0.7\nmodel gravity 0 -9.81\n\
            model mechanical timestep scale\nmodel cycle 3000\n\
            model mechanical timestep auto\nmodel solve ratio-average 1e-4\n";
    run(&s, &src);
    assert_eq!(f(&s, "clump.num()"), 12.0);
    // At rest on the floor: the wall carries the clumps' weight.
    let weight = f(&s, "clump.list().reduce(|a, c| a + c.mass * 9.81, 0.0)");
    let fy = f(&s, "wall.list().reduce(|a, w| a + w.force_contact_y, 0.0)");
    assert_close("wall force vs weight", -fy, weight, 0.01);
    assert!(f(&s, "clump.list().reduce(|a, c| a.max(c.pos_y), -1.0)") < 0.0);
    // A clump thrown out of the top of the domain goes, pebbles and all.
    cmd(&s, "model mechanical timestep fix 1e-3");
    cmd(&s, "clump attribute velocity (0,2000) range id 1");
    cmd(&s, "model cycle 3");
    assert_eq!(f(&s, "clump.num()"), 11.0);
    assert_eq!(f(&s, "clump.find(1) == ()"), 1.0);
    assert_eq!(
        s.world().balls().len(),
        22,
        "the deleted clump's two pebbles went with it"
    );
}

#[test]
fn clumps_restore_and_run_on_bit_for_bit() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5 dp_nratio 0.2\n\
         wall create vertices -1 -0.5 1 -0.5\n\
         clump template create name 'dimer' pebbles 2 0.05 (-0.04,0) 0.05 (0.04,0)\n\
         clump replicate name 'dimer' position (0,0) angle 30 density 2000\n\
         clump replicate name 'dimer' position (0.2,0.1) angle 80 density 2000\n\
         ball create id 1 radius 0.04 position (-0.3,0)\n\
         ball attribute density 2000\n\
         model gravity 0 -9.81\n\
         model cycle 300\n",
    );
    let dir = temp_dir("clump-save");
    let p = dir.join("c.p2sav");
    cmd(&s, &format!("model save '{}'", p.display()));
    cmd(&s, "model cycle 300");
    let a = s.world().state_hash();
    let x = f(&s, "clump.find(2).pos_x");
    cmd(&s, &format!("model restore '{}'", p.display()));
    assert_eq!(f(&s, "clump.num()"), 2.0);
    assert_eq!(f(&s, "ball.num()"), 1.0);
    cmd(&s, "model cycle 300");
    assert_eq!(s.world().state_hash(), a);
    assert_eq!(f(&s, "clump.find(2).pos_x"), x);
    // A ball created after the clumps gets the next ball id, not a pebble's.
    cmd(&s, "ball create radius 0.02 position (0.5,0.5)");
    assert_eq!(
        f(
            &s,
            "ball.list().map(|b| b.id).reduce(|a, b| if a > b { a } else { b })"
        ),
        2.0
    );
}

#[test]
fn bad_clump_input_is_refused_and_changes_nothing() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         clump template create name 't' pebbles 1 0.1 (0,0)\n\
         clump replicate name 't' density 1000\n",
    );
    for (line, word) in [
        ("clump template create name 'e' pebbles 0", "0"),
        (
            "clump template create name 'n' pebbles 1 -0.1 (0,0)",
            "radius",
        ),
        (
            "clump template create name 't' pebbles 1 0.1 (0,0)",
            "exists",
        ),
        ("clump template create pebbles 1 0.1 (0,0)", "name"),
        ("clump replicate name 'nope'", "nope"),
        ("clump create pebbles 1 0.1 (0.5,0.5) id 1", "in use"),
        ("clump attribute density -1", "density"),
        ("clump fix", "velocity"),
        ("clump list range radius 0 1", "radius"),
    ] {
        let e = cmd_err(&s, line);
        assert!(e.contains(word), "{line}: {e}");
        assert_eq!(f(&s, "clump.num()"), 1.0, "{line}");
    }
    // Density 0 is refused when cycling, naming the clump.
    cmd(&s, "clump replicate name 't' id 7 position (0.5,0)");
    let e = cmd_err(&s, "model cycle 1");
    assert!(e.contains("clump id 7"), "{e}");
}

/// The FISH intrinsics read and set what the rhai handles do.
#[test]
fn fish_reads_and_sets_clumps() {
    let s = session();
    let dir = temp_dir("clump-fish");
    let p = dir.join("c.p2dat");
    std::fs::write(
        &p,
        r#"model new
model domain extent -1 1
clump template create name 'grain' pebbles 2 0.1 (0,0) 0.1 (0.1,0)
clump replicate name 'grain' id 3 position (0.2,0.3) angle 45 density 1500
fish define probe
  local cp = clump.find(3)
  global m = clump.mass(cp)
  global x = clump.pos.x(cp)
  global th = clump.orientation(cp)
  global n = clump.num
  global np = clump.pebble.num(cp)
  clump.vel.x(cp) = 2.0
  loop foreach local c clump.list
    global last = clump.id(c)
  endloop
end
@probe
"#,
    )
    .unwrap();
    s.run_file(&p.display().to_string()).unwrap();
    assert_close("mass", f(&s, "m"), f(&s, "clump.find(3).mass"), 0.0);
    assert_close("x", f(&s, "x"), 0.2, 1e-15);
    assert_close("orientation", f(&s, "th"), 45.0, 1e-12);
    assert_eq!((f(&s, "n"), f(&s, "np"), f(&s, "last")), (1.0, 2.0, 3.0));
    // The pebbles took the clump's velocity.
    assert_eq!(f(&s, "clump.find(3).pebbles[1].vel_x"), 2.0);
}

/// Templates from outlines: a random grain bubble-packed with the default
/// distance and ratio has at least 10 pebbles and fills most of its
/// outline; a polygon from a file; outlines that cross themselves refused.
#[test]
fn templates_from_outlines() {
    let s = session();
    run(&s, "model domain extent -1 1\n");
    for (k, (el, rough)) in [(1.2, 0.05), (1.5, 0.1), (2.0, 0.2), (3.0, 0.15)]
        .into_iter()
        .enumerate()
    {
        let out = cmd(
            &s,
            &format!(
                "clump template create name 'g{k}' random seed {k} elongation {el} roughness {rough} size 1"
            ),
        );
        let n: f64 = out
            .split_whitespace()
            .nth(2)
            .and_then(|w| w.parse().ok())
            .unwrap_or_else(|| panic!("{out}"));
        assert!(n >= 10.0, "g{k} (elongation {el}): {out}");
        cmd(
            &s,
            &format!("clump replicate name 'g{k}' id {} density 1", k + 1),
        );
        // Equivalent-area diameter 1: the outline's area is π/4.
        let a = f(&s, &format!("clump.find({}).area", k + 1));
        assert!(
            a > 0.9 * PI / 4.0 && a <= PI / 4.0 * 1.0001,
            "g{k}: area {a}"
        );
    }
    // A smooth circle is one pebble.
    let out = cmd(
        &s,
        "clump template create name 'disc' random elongation 1 roughness 0",
    );
    assert!(out.contains(": 1 pebbles"), "{out}");
    let dir = temp_dir("outline");
    let file = dir.join("rect.txt");
    std::fs::write(&file, "# a 2 x 1 rectangle\n0 0\n2 0\n2,1\n0 1\n").unwrap();
    cmd(
        &s,
        &format!(
            "clump template create name 'rect' polygon-file '{}' distance 120 ratio 0.5",
            file.display()
        ),
    );
    cmd(&s, "clump replicate name 'rect' id 9 density 1");
    // The largest pebble is the inscribed circle of radius 0.5.
    assert!(
        f(
            &s,
            "clump.find(9).pebbles.reduce(|a, p| a.max(p.radius), 0.0)"
        ) > 0.49
    );
    let before = f(&s, "clump.num()");
    for (line, word) in [
        (
            "clump template create name 'bow' polygon 0 0 1 1 1 0 0 1",
            "intersects",
        ),
        (
            "clump template create name 'two' polygon 0 0 1 1",
            "3 vertices",
        ),
        (
            "clump template create name 'r' random elongation 0.5",
            "elongation",
        ),
        (
            "clump template create name 'd' polygon 0 0 1 0 0 1 distance 200",
            "distance",
        ),
        (
            "clump template create name 'f' polygon-file '/nonexistent/x.txt'",
            "cannot read",
        ),
    ] {
        let e = cmd_err(&s, line);
        assert!(e.contains(word), "{line}: {e}");
    }
    assert_eq!(f(&s, "clump.num()"), before);
}

/// `clump generate` places non-overlapping clumps inside the box at the
/// orientation asked, as many as fit (with a warning); `clump distribute`
/// reaches its porosity by the clumps' areas.
#[test]
fn clump_samples_fit_their_box() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         model random 10001\n\
         clump template create name 'a' random seed 1 elongation 2 roughness 0.1 size 1\n\
         clump template create name 'b' random seed 2 elongation 1.3 roughness 0.1 size 1\n\
         clump generate number 40 diameter 0.08 0.12 templates 2 'a' 3 'b' 1 box -0.5 0.5 -0.5 0.5 angle 30 density 2650\n",
    );
    assert_eq!(f(&s, "clump.num()"), 40.0);
    assert!(
        f(
            &s,
            "clump.list().all(|c| (c.orientation - 30.0).abs() < 1e-9)"
        ) == 1.0
    );
    assert!(f(&s, "clump.list().filter(|c| c.template == \"a\").len()") > 20.0);
    // No pebble of one clump overlaps a pebble of another; all in the box.
    run(
        &s,
        "let worst = 1.0;\n\
         let cl = clump.list();\n\
         let inside = true;\n\
         for i in 0..cl.len() {\n\
           for p in cl[i].pebbles {\n\
             if p.pos_x - p.radius < -0.5 - 1e-12 || p.pos_x + p.radius > 0.5 + 1e-12 { inside = false; }\n\
             if p.pos_y - p.radius < -0.5 - 1e-12 || p.pos_y + p.radius > 0.5 + 1e-12 { inside = false; }\n\
             for j in (i + 1)..cl.len() {\n\
               for q in cl[j].pebbles {\n\
                 let d = ((p.pos_x - q.pos_x) ** 2 + (p.pos_y - q.pos_y) ** 2).sqrt() - p.radius - q.radius;\n\
                 if d < worst { worst = d; }\n\
               }\n\
             }\n\
           }\n\
         }\n",
    );
    assert!(f(&s, "worst") >= 0.0, "overlap {}", f(&s, "worst"));
    assert_eq!(f(&s, "inside"), 1.0);
    // Far more than fit: what fits stays.
    let out = cmd(
        &s,
        "clump generate number 5000 diameter 0.08 template 'b' box -1 1 0.55 0.95 density 2650 tries 3000",
    );
    assert!(out.contains("of 5000 clumps"), "{out}");
    let n = f(&s, "clump.num()");
    assert!(n > 45.0 && n < 5040.0, "{n}");
    // Distribute: the areas reach 1 − porosity of the box.
    let t = session();
    run(
        &t,
        "model domain extent -1 1\n\
         clump template create name 'b' random seed 2 elongation 1.3 roughness 0.1 size 1\n\
         clump distribute porosity 0.25 diameter 0.05 0.07 template 'b' box -0.5 0.5 -0.5 0.5 density 2650\n",
    );
    let area = f(&t, "clump.list().reduce(|a, c| a + c.area, 0.0)");
    assert!((0.75..0.75 + 0.004).contains(&area), "{area}");
}

/// The fabric of the grains' long axes: histogram, doubled-angle mean (0°
/// and 180° the same direction) and the rose of orientations.
#[test]
fn orientation_fabric_of_clumps() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         clump template create name 'a' random seed 1 elongation 2 roughness 0.1 size 0.1\n\
         clump replicate name 'a' position (-0.5,0) angle 175 density 1\n\
         clump replicate name 'a' position (0,0) angle 5 density 1\n\
         clump replicate name 'a' position (0.5,0) angle 0 density 1\n",
    );
    // 175°, 5° and 0° average to 0° (a plain mean would give 60°).
    run(&s, "let fab = clump.axis_mean();\n");
    let m = f(&s, "fab.mean");
    assert!(m.min(180.0 - m) < 1e-9, "{m}");
    // R = (1 + 2 cos 10°)/3.
    assert_close(
        "strength",
        f(&s, "fab.strength"),
        (1.0 + 2.0 * 10f64.to_radians().cos()) / 3.0,
        1e-12,
    );
    assert_eq!(f(&s, "clump.axis_histogram(18)[0]"), 2.0);
    assert_eq!(f(&s, "clump.axis_histogram(18)[17]"), 1.0);
    assert_close(
        "axis of the first",
        f(&s, "clump.find(1).axis"),
        175.0,
        1e-9,
    );
    let dir = temp_dir("rose");
    let p = dir.join("axes.png");
    let out = cmd(
        &s,
        &format!(
            "plot rose file '{}' quantity orientation bins 4",
            p.display()
        ),
    );
    // Bins centred on 0°, 90°, 180°, 270°: each axis counts at θ and θ + 180°.
    assert!(out.ends_with("bins: 3 0 3 0"), "{out}");
    assert!(std::fs::metadata(&p).unwrap().len() > 1000);
}

/// 40 quartz clumps (group 'quartz') and 150 bitumen balls (group
/// 'bitumen') settled for 3000 cycles in a box, under the CMAT lines `cmat`.
fn phase_sample(cmat: &str) -> rpfc::script::Session {
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             model random 10001\n\
             {cmat}\
             wall generate box -0.3 0.3\n\
             clump template create name 'q' random seed 5 elongation 1.8 roughness 0.1 size 1\n\
             clump generate number 40 diameter 0.05 0.07 template 'q' box -0.3 0.3 density 2650 group 'quartz'\n\
             ball generate number 150 radius 0.008 0.012 box -0.3 0.3 group 'bitumen'\n\
             ball attribute density 1000 damp 0.7\n\
             clump attribute damp 0.7\n\
             model gravity 0 -9.81\n\
             model cycle 3000\n"
        ),
    );
    s
}

/// The thesis's three-phase assignment (Fig. 4.19) on a sample of quartz
/// clumps and bitumen balls, by CMAT entries that test both ends of each
/// contact: quartz–quartz linear (the default), bitumen–bitumen burger,
/// bitumen–quartz burger with other properties; contact types name pebble
/// ends apart from balls.
#[test]
fn cmat_assigns_models_by_phase_on_a_clump_and_ball_sample() {
    let s = phase_sample(
        "contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
         contact cmat add model burger property bur_knm 1e5 bur_cnm 1e3 bur_knk 5e4 bur_cnk 1e2 bur_ksm 1e5 bur_csm 1e3 bur_ksk 5e4 bur_csk 1e2 fric 0.3 range group 'bitumen' matches 1\n\
         contact cmat add 1 model burger property bur_knm 2e5 bur_cnm 2e3 bur_knk 6e4 bur_cnk 2e2 bur_ksm 2e5 bur_csm 2e3 bur_ksk 6e4 bur_csk 2e2 fric 0.1 range group 'bitumen' matches 2\n",
    );
    let count = |t: &str| f(&s, &format!("contact.list(\"{t}\").len()"));
    let (pp, bb, bp) = (
        count("pebble-pebble"),
        count("ball-ball"),
        count("ball-pebble"),
    );
    eprintln!("contacts: pebble-pebble {pp}, ball-ball {bb}, ball-pebble {bp}");
    assert!(pp > 0.0 && bb > 0.0 && bp > 0.0, "{pp} {bb} {bp}");
    let all = |t: &str, test: &str| f(&s, &format!("contact.list(\"{t}\").all(|c| {test})"));
    assert_eq!(
        all(
            "pebble-pebble",
            "c.model == \"linear\" && c.prop(\"kn\") == 1e6"
        ),
        1.0
    );
    assert_eq!(
        all(
            "ball-ball",
            "c.model == \"burger\" && c.prop(\"bur_knm\") == 2e5 && c.prop(\"fric\") == 0.1"
        ),
        1.0
    );
    assert_eq!(
        all(
            "ball-pebble",
            "c.model == \"burger\" && c.prop(\"bur_knm\") == 1e5 && c.prop(\"fric\") == 0.3"
        ),
        1.0
    );
    // Pebble–wall contacts are pebble-facet, under the default.
    assert_eq!(all("pebble-facet", "c.model == \"linear\""), 1.0);
    // A range by contact type reaches pebble contacts alone.
    cmd(
        &s,
        "contact property fric 0.7 range contact type 'pebble-pebble'",
    );
    assert_eq!(all("pebble-pebble", "c.prop(\"fric\") == 0.7"), 1.0);
    assert_eq!(all("ball-pebble", "c.prop(\"fric\") == 0.3"), 1.0);
    let e = cmd_err(
        &s,
        "contact property fric 0.7 range contact type 'pebble-rock'",
    );
    assert!(e.contains("pebble-pebble"), "{e}");
}

/// A measurement circle counts a clump's area once: its pebbles' overlaps
/// do not add material.
#[test]
fn measured_porosity_counts_clump_areas_once() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2\n\
         clump create id 1 pebbles 3 0.1 (0,0) 0.1 (0.1,0) 0.1 (0.05,0.08) density 1000\n\
         measure create id 1 position (0,0) radius 1\n",
    );
    let a = f(&s, "clump.find(1).area");
    let por = f(&s, "measure.find(1).porosity");
    assert_close("porosity", por, 1.0 - a / PI, 1e-12);
    // Three separate discs: the plain sum.
    run(&s, "clump create id 2 pebbles 2 0.05 (1.5,1.5) 0.05 (1.7,1.5) density 1000\nmeasure create id 2 position (1.6,1.5) radius 0.4\n");
    assert_close(
        "porosity of apart pebbles",
        f(&s, "measure.find(2).porosity"),
        1.0 - 2.0 * PI * 0.0025 / (PI * 0.16),
        1e-12,
    );
}

/// The automatic timestep sees a clump as one body: √(m/Σk) with the
/// clump's mass against the stiffness of all its pebbles' contacts (and
/// √(I/Σk_rot) about its centroid), not each pebble's own mass. A clump of
/// two pebbles (r 0.3, centres 1 apart) with one pebble on a wall of kₙ =
/// 1e6: Δt = 0.8·√(m/kₙ); a pebble's own mass would give √2 less (and its
/// dashpots, which damp with the clump's mass, a c/Δt √2 larger).
#[test]
fn a_clump_limits_the_timestep_by_its_own_mass() {
    let s = session();
    run(
        &s,
        "model domain extent -5 5\n\
         contact cmat default model linear property kn 1e6 ks 0\n\
         wall create vertices -3 -0.299999 3 -0.299999 id 1\n\
         clump create id 1 pebbles 2 0.3 (-0.5,0) 0.3 (0.5,0.3) density 1000\n\
         model cycle 1\n",
    );
    assert_eq!(f(&s, "contact.num()"), 1.0, "one pebble touches the wall");
    let m = f(&s, "clump.find(1).mass");
    assert_close("clump mass", m, 2.0 * 1000.0 * PI * 0.09, 1e-12);
    // Rotation: k d² with d² = 0.5² + 0.15² from the centroid (0, 0.15)
    // to the touching pebble, against I = m(r²/2 + 0.5² + 0.15²): a
    // larger limit than the translational one.
    let dt = f(&s, "mech.timestep");
    assert_close("timestep", dt, 0.8 * (m / 1e6).sqrt(), 1e-9);
}

/// The pebble contact types have CMAT defaults of their own (`contact cmat
/// default type 'pebble-pebble' …`); a type without one takes its kind's
/// (ball-ball for ball-pebble, ball-facet for pebble-facet); a default for
/// every type gives them their kind's again; the table is saved.
#[test]
fn pebble_contact_types_have_cmat_defaults_of_their_own() {
    let s = phase_sample(
        "contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
         contact cmat default type 'ball-facet' model linear property kn 4e6 ks 4e6\n\
         contact cmat default type 'pebble-pebble' model linear property kn 2e6 ks 2e6 fric 0.2\n\
         contact cmat default type 'pebble-facet' model hertz property hz_shear 1e8 hz_poiss 0.3 fric 0.1\n",
    );
    let all = |t: &str, test: &str| f(&s, &format!("contact.list(\"{t}\").all(|c| {test})"));
    let count = |t: &str| f(&s, &format!("contact.list(\"{t}\").len()"));
    for t in [
        "pebble-pebble",
        "ball-pebble",
        "pebble-facet",
        "ball-facet",
        "ball-ball",
    ] {
        assert!(count(t) > 0.0, "no {t} contacts");
    }
    assert_eq!(
        all(
            "pebble-pebble",
            "c.model == \"linear\" && c.prop(\"kn\") == 2e6"
        ),
        1.0
    );
    assert_eq!(
        all(
            "ball-pebble",
            "c.model == \"linear\" && c.prop(\"kn\") == 1e6"
        ),
        1.0
    );
    assert_eq!(all("pebble-facet", "c.model == \"hertz\""), 1.0);
    assert_eq!(
        all(
            "ball-facet",
            "c.model == \"linear\" && c.prop(\"kn\") == 4e6"
        ),
        1.0
    );
    let list = cmd(&s, "contact cmat list");
    assert!(list.contains("default ball-pebble: as ball-ball"), "{list}");
    assert!(
        list.contains("default pebble-facet") && list.contains("hertz"),
        "{list}"
    );
    // Saved and restored with the model.
    let dir = temp_dir("pebble-cmat");
    let p = dir.join("c.p2sav");
    cmd(&s, &format!("model save '{}'", p.display()));
    cmd(&s, "model new");
    cmd(&s, &format!("model restore '{}'", p.display()));
    assert_eq!(cmd(&s, "contact cmat list"), list);
    // A default for every type: the pebble types take their kind's again.
    cmd(
        &s,
        "contact cmat default model linear property kn 5e5 ks 5e5",
    );
    let list = cmd(&s, "contact cmat list");
    assert!(
        list.contains("default pebble-pebble: as ball-ball"),
        "{list}"
    );
    assert!(
        list.contains("default pebble-facet: as ball-facet"),
        "{list}"
    );
    cmd(&s, "contact cmat apply");
    assert_eq!(all("pebble-pebble", "c.prop(\"kn\") == 5e5"), 1.0);
    // A type that is none of PFC's.
    let e = cmd_err(
        &s,
        "contact cmat default type 'pebble-ball-ball' model linear",
    );
    assert!(e.contains("'pebble-facet'"), "{e}");
}

/// The orientation fabric tensor of the grains' long axes, (1/N) Σ a⊗a,
/// against its closed form for axes at 175°, 5° and 0° (xx = (2 + cos 10°)/3,
/// xy = 0, yy = 2 sin² 5°/3; anisotropy 2R), the same values from rhai,
/// FISH and a model history, and the mean coordination number (a clump is
/// one body; wall contacts are left out).
#[test]
fn orientation_fabric_tensor_and_coordination_everywhere() {
    let s = session();
    let dir = temp_dir("fabric");
    let p = dir.join("f.p2dat");
    std::fs::write(
        &p,
        r#"model new
model domain extent -1 1
contact cmat default model linear property kn 1e5
clump template create name 'a' random seed 1 elongation 2 roughness 0.1 size 0.1
clump replicate name 'a' position (-0.5,0) angle 175 density 1
clump replicate name 'a' position (0,0) angle 5 density 1
clump replicate name 'a' position (0.5,0) angle 0 density 1
model history name 'ax' mechanical clump-axis-mean
model history name 'an' mechanical clump-anisotropy
model history name 'co' mechanical coordination
model cycle 1
fish define probe
  global fxx = clump.fabric.xx
  global fxy = clump.fabric.xy
  global fyy = clump.fabric.yy
  global an = clump.anisotropy
  global am = clump.axis.mean
  global co = mech.coordination
end
@probe
"#,
    )
    .unwrap();
    s.run_file(&p.display().to_string()).unwrap();
    let c10 = 10f64.to_radians().cos();
    let r = (1.0 + 2.0 * c10) / 3.0;
    run(&s, "let fab = clump.fabric();\n");
    assert_close("xx", f(&s, "fab.xx"), (2.0 + c10) / 3.0, 1e-12);
    assert!(f(&s, "fab.xy").abs() < 1e-15);
    assert_close(
        "yy",
        f(&s, "fab.yy"),
        2.0 * 5f64.to_radians().sin().powi(2) / 3.0,
        1e-12,
    );
    assert_close("anisotropy", f(&s, "fab.anisotropy"), 2.0 * r, 1e-12);
    assert_close("fish xx", f(&s, "fxx"), (2.0 + c10) / 3.0, 1e-12);
    assert_close("fish anisotropy", f(&s, "an"), 2.0 * r, 1e-12);
    let am = f(&s, "am");
    assert!(am.min(180.0 - am) < 1e-9, "{am}");
    let hist = cmd(&s, "history list");
    assert!(hist.contains("clump-axis-mean"), "{hist}");
    // Apart, nothing touches: coordination 0. Two clumps pushed together
    // (and a free ball on one): N bodies 4, each contact counted twice.
    assert_eq!(f(&s, "co"), 0.0);
    run(
        &s,
        "clump create id 10 pebbles 2 0.05 (0,0.5) 0.05 (0.09,0.5) density 1\n\
         clump create id 11 pebbles 1 0.05 (0.18,0.5) density 1\n\
         ball create radius 0.05 position (-0.09,0.5)\n\
         ball attribute density 1\n\
         model cycle 1\n",
    );
    let n_bodies = f(&s, "clump.num()") + f(&s, "ball.num()");
    assert_eq!(n_bodies, 6.0);
    let contacts = f(&s, "contact.list().filter(|c| c.active).len()");
    assert_eq!(contacts, 2.0);
    assert_close(
        "coordination",
        f(&s, "mech.coordination"),
        2.0 * 2.0 / 6.0,
        1e-15,
    );
}

/// Clumps in a periodic domain: a spinning clump flies across the periodic
/// boundary with its velocity and spin unchanged, its centroid and pebbles
/// wrapped into the domain and its shape intact (pebble-to-pebble vectors
/// the short way round); it hits a ball waiting on the far side of the
/// boundary; `clump generate` fills a periodic box across its bounds
/// without overlaps through the boundary.
#[test]
fn clumps_cross_periodic_boundaries_whole() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1 condition periodic stop\n\
         contact cmat default model linear property kn 1e4 ks 1e4\n\
         clump create id 1 pebbles 2 0.1 (0.7,0) 0.1 (0.85,0) density 1000\n\
         clump attribute velocity (1,0) spin 0.5\n\
         model mechanical timestep fix 1e-4\n",
    );
    let shape = |s: &rpfc::script::Session| {
        run(
            s,
            "let p = clump.find(1).pebbles;\n\
             let dx = p[1].pos_x - p[0].pos_x; if dx > 1.0 { dx -= 2.0; } if dx < -1.0 { dx += 2.0; }\n\
             let dy = p[1].pos_y - p[0].pos_y;\n\
             let d = (dx * dx + dy * dy).sqrt();\n\
             let inside = p.all(|b| b.pos_x >= -1.0 && b.pos_x < 1.0);\n",
        );
        (f(s, "d"), f(s, "inside"))
    };
    let x0 = f(&s, "clump.find(1).pos_x");
    cmd(&s, "model cycle 5000"); // 0.5 s: the centroid moves 0.5, across x = 1
    let x = f(&s, "clump.find(1).pos_x");
    assert_close("wrapped centroid", x, x0 + 0.5 - 2.0, 1e-9);
    assert_eq!(f(&s, "clump.find(1).vel_x"), 1.0);
    assert_eq!(f(&s, "clump.find(1).spin"), 0.5);
    let (d, inside) = shape(&s);
    assert_close("pebble distance", d, 0.15, 1e-9);
    assert_eq!(inside, 1.0, "pebbles wrapped into the domain");
    // A ball ahead of it on the far side: the clump reaches it through the
    // boundary and pushes it.
    run(
        &s,
        "model new\n\
         model domain extent -1 1 condition periodic stop\n\
         contact cmat default model linear property kn 1e4 ks 1e4\n\
         clump create id 1 pebbles 2 0.1 (0.7,0) 0.1 (0.85,0) density 1000\n\
         clump attribute velocity (1,0)\n\
         ball create radius 0.1 position (-0.85,0)\n\
         ball attribute density 1000\n\
         model mechanical timestep fix 1e-4\n\
         model cycle 3000\n",
    );
    assert!(
        f(&s, "ball.list()[0].vel_x") > 0.1,
        "the ball was hit through the boundary"
    );
    assert!(f(&s, "clump.find(1).vel_x") < 0.9);
    // Generation across the bounds of a periodic box.
    run(
        &s,
        "model new\n\
         model domain extent 0 1 condition periodic periodic\n\
         model random 3\n\
         clump template create name 'q' random seed 5 elongation 1.8 roughness 0.1 size 1\n\
         clump generate number 60 diameter 0.08 0.12 template 'q' box 0 1 density 1000\n\
         let peb = [];\n\
         for c in clump.list() { for b in c.pebbles { peb.push([c.id, b.pos_x, b.pos_y, b.radius]); } }\n\
         let worst = 1.0;\n\
         let across = 0;\n\
         for i in 0..peb.len() { for j in (i + 1)..peb.len() {\n\
           if peb[i][0] != peb[j][0] {\n\
             let dx = (peb[i][1] - peb[j][1]).abs(); if dx > 0.5 { dx = 1.0 - dx; }\n\
             let dy = (peb[i][2] - peb[j][2]).abs(); if dy > 0.5 { dy = 1.0 - dy; }\n\
             let g = (dx * dx + dy * dy).sqrt() - peb[i][3] - peb[j][3];\n\
             if g < worst { worst = g; }\n\
           }\n\
         } }\n\
         for c in clump.list() { let cx = c.pos_x; let cy = c.pos_y; if c.pebbles.some(|b| (b.pos_x - cx).abs() > 0.5 || (b.pos_y - cy).abs() > 0.5) { across += 1; } }\n",
    );
    assert_eq!(f(&s, "clump.num()"), 60.0);
    assert!(
        f(&s, "worst") >= -1e-12,
        "overlap through the boundary: {}",
        f(&s, "worst")
    );
    assert!(f(&s, "across") > 0.0, "some clumps straddle a boundary");
    // Balls too: the placement grid tiles a periodic domain exactly, so
    // the cells across a boundary are neighbours (a grid one cell too
    // long let discs overlap through it).
    run(
        &s,
        "model new\n\
         model domain extent 0 1 condition periodic periodic\n\
         model random 3\n\
         ball generate number 400 radius 0.02 0.0447 box 0 1\n\
         let bl = ball.list();\n\
         let worst = 1.0;\n\
         for i in 0..bl.len() { for j in (i + 1)..bl.len() {\n\
           let dx = (bl[i].pos_x - bl[j].pos_x).abs(); if dx > 0.5 { dx = 1.0 - dx; }\n\
           let dy = (bl[i].pos_y - bl[j].pos_y).abs(); if dy > 0.5 { dy = 1.0 - dy; }\n\
           let g = (dx * dx + dy * dy).sqrt() - bl[i].radius - bl[j].radius;\n\
           if g < worst { worst = g; }\n\
         } }\n",
    );
    assert!(
        f(&s, "worst") >= -1e-12,
        "balls overlap through the boundary: {}",
        f(&s, "worst")
    );
}

/// `clump history` records a clump's quantities (a clump in free flight:
/// x = x₀ + v t at every sample, the orientation growing at the spin), and
/// clump ranges select by a quantity (`range mass 0 1`) and by a function
/// (`range fish @f`, given each clump), as ball ranges do.
#[test]
fn clump_histories_and_ranges_by_quantity_and_function() {
    let s = session();
    run(
        &s,
        "model domain extent -100 100\n\
         clump create id 1 pebbles 2 0.1 (0,0) 0.1 (0.15,0) density 1000\n\
         clump create id 2 pebbles 2 0.3 (5,0) 0.3 (5.4,0) density 1000\n\
         clump attribute velocity (2,0) spin 1 range id 1\n\
         model mechanical timestep fix 1e-3\n\
         history interval 10\n\
         clump history name 'x' position-x id 1\n\
         clump history name 'th' orientation id 1\n\
         model cycle 100\n",
    );
    let x0 = 0.075;
    let n = f(&s, "history.get(\"x\").len()") as usize;
    assert!(n >= 10, "{n} samples");
    for k in 0..n {
        let t = f(&s, &format!("history.times(\"x\")[{k}]"));
        let x = f(&s, &format!("history.values(\"x\")[{k}]"));
        assert_close(&format!("x at {t}"), x, x0 + 2.0 * t, 1e-9);
        let th = f(&s, &format!("history.values(\"th\")[{k}]"));
        assert_close(&format!("orientation at {t}"), th, t.to_degrees(), 1e-9);
    }
    assert!(cmd(&s, "history list").contains("clump 1 position-x"));
    let e = cmd_err(&s, "clump history velocity-x id 99");
    assert!(e.contains("no clump with this id"), "{e}");
    // The small clump's mass is 1000·(2π·0.01 − lens) < 100; the large one's
    // is about 500.
    cmd(&s, "clump group 'light' range mass 0 100");
    let group = |id: u64| {
        s.eval(&format!("clump.find({id}).group"))
            .unwrap()
            .to_string()
    };
    assert_eq!((group(1), group(2)), ("light".to_string(), String::new()));
    // A function of the clump handle: the clumps to the right of x = 1.
    run(&s, "fn far(c) { c.pos_x > 1.0 }\n");
    cmd(&s, "clump group 'far' range fish @far");
    assert_eq!(
        (group(1), group(2)),
        ("light".to_string(), "far".to_string())
    );
    // Not a clump quantity: the error lists the clump's.
    let e = cmd_err(&s, "clump group 'x' range radius 0 1");
    assert!(e.contains("radius"), "{e}");
}

/// `model export vtk` writes the pebbles with the balls, each with the id
/// of its clump (0 for a free ball).
#[test]
fn vtk_export_names_each_pebbles_clump() {
    let s = session();
    let dir = temp_dir("clump-vtk");
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             clump create id 4 pebbles 2 0.1 (0,0) 0.1 (0.15,0) density 1\n\
             ball create id 1 radius 0.1 position (0.6,0)\n\
             model export vtk '{}'\n",
            dir.display()
        ),
    );
    let text = std::fs::read_to_string(dir.join("balls_00000000.vtp")).unwrap();
    let start = text.find("Name=\"clump\"").expect("a clump array");
    let body = &text[start..];
    let open = body.find('>').unwrap() + 1;
    let close = body.find("</DataArray>").unwrap();
    let mut ids: Vec<f64> = body[open..close]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    ids.sort_by(f64::total_cmp);
    assert_eq!(ids, vec![0.0, 4.0, 4.0]);
}

#[test]
fn clumps_are_found_by_id_in_any_creation_order() {
    // Ids given out of order (7, 3, 5) and one deleted: each id still
    // finds its own clump, before and after a save and restore.
    let s = session();
    run(
        &s,
        "model domain extent -10 10\n\
         clump create id 7 pebbles 1 0.5 (7,0)\n\
         clump create id 3 pebbles 1 0.5 (3,0)\n\
         clump create id 5 pebbles 1 0.5 (5,0)\n\
         clump create id 1 pebbles 1 0.5 (1,0)\n\
         clump delete range id 1\n",
    );
    let check = |s: &rpfc::script::Session| {
        for id in [3, 5, 7] {
            assert_close(
                "x of its id",
                f(s, &format!("clump.find({id}).pos_x")),
                id as f64,
                1e-12,
            );
        }
        assert_eq!(f(s, "if clump.find(1) == () { 1.0 } else { 0.0 }"), 1.0);
        assert_eq!(f(s, "clump.num()"), 3.0);
    };
    check(&s);
    let p = temp_dir("clump-ids").join("ids.p2sav");
    cmd(&s, &format!("model save '{}'", p.display()));
    let s2 = session();
    cmd(&s2, &format!("model restore '{}'", p.display()));
    check(&s2);
}
