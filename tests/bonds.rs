//! Bonded materials (`linearpbond`, `linearcbond`; reference §5.3, §6.2,
//! §6.3): a parallel-bonded cantilever against Euler–Bernoulli theory and
//! its failure at the strength set, breakage in tension and in shear with
//! the `bond_break` event (rhai and FISH callbacks), bonds that hold their
//! contact beyond the search distance, save/restore, and bad input.

mod common;
use common::{assert_close, cmd, cmd_err, eval_f64, run, session, temp_dir};

/// Radius of the beam's balls and their number: n = 20 links of length
/// 2R, L = 0.4 m, section height 2R̄ = 0.02 m (L/h = 20).
const R: f64 = 0.01;
const N: usize = 21;
const EMOD: f64 = 1e9;

/// A cantilever of `N` touching balls along x, ball 1 fixed, bonded by
/// `linearpbond` with pb_deformability Ē = `EMOD` (κ̄ = 1), linear part
/// without friction, local damping 0.7 so the beam settles.
fn cantilever(ten: f64, coh: f64) -> rpfc::script::Session {
    let s = session();
    let mut src = String::from(
        "model domain extent -0.1 0.5 -0.2 0.2\n\
         contact cmat default model linearpbond method deformability emod 1e9 kratio 1 \
         pb_deformability emod 1e9 kratio 1 property fric 0\n",
    );
    for i in 0..N {
        src += &format!(
            "ball create id {} radius {R} position ({},0)\n",
            i + 1,
            2.0 * R * i as f64
        );
    }
    src += &format!(
        "ball attribute density 2600 damp 0.7\n\
         ball fix velocity spin range id 1\n\
         model clean\n\
         contact method bond gap 1e-9\n\
         contact property pb_ten {ten} pb_coh {coh}\n"
    );
    run(&s, &src);
    s
}

/// The second moment of the beam's section, (2R̄)³·1/12, which equals the
/// bond's I = 2R̄³/3: the bonded chain is a beam of modulus Ē.
fn section_i() -> f64 {
    (2.0 * R).powi(3) / 12.0
}

#[test]
fn parallel_bonded_cantilever_bends_as_euler_bernoulli_predicts() {
    let s = cantilever(1e12, 1e12);
    assert_eq!(
        eval_f64(
            &s,
            "contact.list().filter(|c| c.prop(\"pb_state\") == 3).len()"
        ),
        (N - 1) as f64,
        "every neighbour pair bonded"
    );
    let f = 1.0;
    cmd(
        &s,
        &format!("ball attribute force-applied (0,{}) range id {N}", -f),
    );
    let l = 2.0 * R * (N - 1) as f64;
    let want = f * l.powi(3) / (3.0 * EMOD * section_i());
    let tip = |s: &rpfc::script::Session| -eval_f64(s, &format!("ball.find({N}).pos.y"));
    cmd(&s, "model cycle 60000");
    let d1 = tip(&s);
    cmd(&s, "model cycle 20000");
    let d2 = tip(&s);
    // Settled (the last 20 000 cycles moved the tip by < 0.1 %), and within
    // 5 % of FL³/(3EI) (rpfc's chain gives it to the discretisation: the
    // links' bending shortfall 1/(4n²) and their shear compliance cancel).
    assert!((d2 - d1).abs() < 1e-3 * d2, "not settled: {d1} then {d2}");
    assert_close("tip deflection", d2, want, 0.05);
    eprintln!(
        "cantilever: tip {d2:.6e} m, Euler-Bernoulli {want:.6e} m ({:+.3} %)",
        100.0 * (d2 / want - 1.0)
    );
    // The root bond carries the whole moment F(L − R) (moment on end 2
    // negative: it holds the beam up) and the shear force F.
    let m_root = eval_f64(
        &s,
        "contact.list().filter(|c| c.id1 == 1 || c.id2 == 1)[0].prop(\"pb_moment\")",
    );
    assert_close("root moment", m_root.abs(), f * (l - R), 0.01);
}

#[test]
fn cantilever_breaks_at_its_root_when_the_bond_strength_is_reached() {
    // The root bond's peak stress is σ̄ = M R̄/I with M = F(L − R): a
    // tensile strength of σ̄ at F = 10 N.
    let l = 2.0 * R * (N - 1) as f64;
    let f_break = 10.0;
    let ten = f_break * (l - R) * R / (2.0 * R.powi(3) / 3.0);
    let s = cantilever(ten, 1e12);
    run(
        &s,
        "let breaks = [];\n\
         fn on_break(c, mode, strength, energy, fn_, fs) {\n\
             breaks.push(#{ e1: c.id1, e2: c.id2, mode: mode, strength: strength, energy: energy });\n\
         }\n\
         fish callback add @on_break event bond_break\n\
         let f_at = 0.0;\n\
         for k in 1..=200 {\n\
             let f = 0.1 * k;\n\
             command(`ball attribute force-applied (0,${-f}) range id 21`);\n\
             command(\"model cycle 2000\");\n\
             if breaks.len() > 0 { f_at = f; break; }\n\
         }\n",
    );
    let f_at = eval_f64(&s, "f_at");
    eprintln!("cantilever broke at F = {f_at} N (strength set for {f_break} N)");
    // The ramp steps by 1 % of F: the first step past the strength breaks it.
    assert_close("force at the first break", f_at, f_break, 0.015);
    assert_eq!(eval_f64(&s, "breaks[0].mode"), 1.0, "a tensile break");
    assert_eq!(
        eval_f64(&s, "breaks[0].e1 + breaks[0].e2"),
        3.0,
        "the root bond (balls 1 and 2) breaks first"
    );
    assert_close(
        "strength passed",
        eval_f64(&s, "breaks[0].strength"),
        ten,
        1e-12,
    );
    assert!(eval_f64(&s, "breaks[0].energy") > 0.0);
    assert_eq!(
        eval_f64(
            &s,
            "contact.list().filter(|c| c.id1 == 1 || c.id2 == 1)[0].prop(\"pb_state\")"
        ),
        1.0
    );
}

/// Two balls bonded across a gap of 1e-4 (beyond the search's reach once
/// they are pulled apart), one fixed, the other moved at a set velocity.
fn pair(model: &str, props: &str, vel: (f64, f64)) -> rpfc::script::Session {
    let s = session();
    run(
        &s,
        &format!(
            "model domain extent -1 1\n\
             contact cmat default model {model} property kn 1e6 ks 1e6 fric 0.5 {props} proximity 2e-4\n\
             ball create id 1 radius 0.01 position (0,0)\n\
             ball create id 2 radius 0.01 position (0.0201,0)\n\
             ball attribute density 1000\n\
             ball fix velocity spin\n\
             ball attribute velocity ({},{}) range id 2\n\
             model mechanical timestep fix 1e-5\n\
             model clean\n\
             contact property lin_mode 1\n\
             contact method bond gap 2e-4\n",
            vel.0, vel.1
        ),
    );
    s
}

#[test]
fn parallel_bond_breaks_in_tension_and_fish_gets_the_entries() {
    // pb_kn = 1e8 Pa/m over A = 0.02 m: 2e6 N/m; pb_ten 1e4 Pa with
    // σ̄ = F/A: breaks at F = 200 N, an opening of 1e-4 m beyond the bond gap.
    let s = pair(
        "linearpbond",
        "pb_kn 1e8 pb_ks 1e8 pb_ten 1e4 pb_coh 1e9",
        (0.1, 0.0),
    );
    let dir = temp_dir("bond-fish");
    let f = dir.join("crack.fis");
    std::fs::write(
        &f,
        "fish define add_crack(entries)\n\
         \x20 local contact = entries(1)\n\
         \x20 global crack_mode = entries(2)\n\
         \x20 global crack_strength = entries(3)\n\
         \x20 global crack_fn = entries(5)\n\
         \x20 global crack_ends = contact.end1(contact)\n\
         \x20 crack_num = crack_num + 1\n\
         end\n\
         fish define track_init\n\
         \x20 global crack_num = 0\n\
         \x20 command\n\
         \x20   fish callback add @add_crack event bond_break\n\
         \x20 endcommand\n\
         end\n\
         @track_init\n",
    )
    .unwrap();
    cmd(&s, &format!("program call '{}'", f.display()));
    // 50 cycles: opened by 5e-5 m (100 N), the contact (gap 1.5e-4 by then)
    // is held by its bond and pulls.
    cmd(&s, "model cycle 50");
    let fn_ = eval_f64(&s, "contact.list()[0].prop(\"pb_force\").x");
    assert_close("bond force after 5e-5 m", fn_, -100.0, 1e-6);
    assert_eq!(eval_f64(&s, "crack_num"), 0.0);
    cmd(&s, "model cycle 60");
    assert_eq!(eval_f64(&s, "crack_num"), 1.0, "one bond_break event");
    assert_eq!(eval_f64(&s, "crack_mode"), 1.0);
    assert_eq!(eval_f64(&s, "crack_strength"), 1e4);
    assert!(eval_f64(&s, "crack_fn") < -200.0 && eval_f64(&s, "crack_fn") > -203.0);
    assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"pb_state\")"), 1.0);
    // Broken and apart (5 mm, beyond proximity and search margin): the
    // search deletes the contact.
    cmd(&s, "model cycle 5000");
    assert_eq!(eval_f64(&s, "contact.list().len()"), 0.0);
    assert_eq!(eval_f64(&s, "crack_num"), 1.0);
}

#[test]
fn bonds_break_in_shear_with_mode_2() {
    // Sliding ball 2 along the contact under no normal load: τ̄ = |F̄s|/A
    // reaches pb_coh = 1e4 Pa at 200 N of bond shear force; σ̄ stays below
    // pb_ten. linearcbond breaks at cb_shearf = 50 N.
    for (model, props, f_limit) in [
        (
            "linearpbond",
            "pb_kn 1e8 pb_ks 1e8 pb_ten 1e9 pb_coh 1e4",
            200.0,
        ),
        ("linearcbond", "cb_tenf 1e9 cb_shearf 50", 50.0),
    ] {
        let s = pair(model, props, (0.0, 0.1));
        run(
            &s,
            "let modes = [];\n\
             let fs_at = [];\n\
             fn on_break(c, mode, strength, energy, fn_, fs) { modes.push(mode); fs_at.push(fs); }\n\
             fish callback add @on_break event bond_break\n\
             command(\"model cycle 1000\");\n",
        );
        assert_eq!(eval_f64(&s, "modes.len()"), 1.0, "{model}: one break");
        assert_eq!(eval_f64(&s, "modes[0]"), 2.0, "{model}: a shear break");
        let fs = eval_f64(&s, "fs_at[0]").abs();
        assert!(
            fs > f_limit && fs < 1.05 * f_limit,
            "{model}: shear force at failure {fs} (strength {f_limit})"
        );
    }
}

#[test]
fn contact_bond_pulls_until_its_tensile_strength() {
    let s = pair("linearcbond", "cb_tenf 30 cb_shearf 1e9", (0.1, 0.0));
    run(
        &s,
        "let n = 0;\n\
         fn on_break(c) { n += 1; }\n\
         fish callback add @on_break event bond_break\n",
    );
    // kn 1e6 N/m under lin_mode 1: 1e-6 m per cycle, -1 N per cycle.
    cmd(&s, "model cycle 20");
    assert_close(
        "bonded normal force",
        eval_f64(&s, "contact.list()[0].prop(\"lin_force\").x"),
        -20.0,
        1e-6,
    );
    cmd(&s, "model cycle 20");
    assert_eq!(eval_f64(&s, "n"), 1.0);
    assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"cb_state\")"), 1.0);
    assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"lin_force\").x"), 0.0);
}

/// Crack tracking in FISH as rpfc's users write it: each `bond_break`
/// makes a fracture across the bond in a set per mode, with the time and
/// the two balls kept on it; fragments computed after the breaks.
#[test]
fn fish_crack_tracking_records_fractures_and_fragments() {
    let l = 2.0 * R * (N - 1) as f64;
    // Root bond tensile strength reached at F = 10 N (see above); 12 N
    // breaks the root and then the beam, loose, may break further.
    let ten = 10.0 * (l - R) * R / (2.0 * R.powi(3) / 3.0);
    let s = cantilever(ten, 1e12);
    let dir = temp_dir("bond-cracks");
    let f = dir.join("cracks.fis");
    std::fs::write(
        &f,
        r#"fish define on_break(e)
  local c = e(1)
  local set_name = 'shear'
  if e(2) = 1 then
    set_name = 'tension'
  endif
  local d = dfn.find(set_name)
  if d = null then
    d = dfn.create(set_name)
  endif
  local n = contact.normal(c)
  local t = vector(-comp.y(n), comp.x(n)) * 0.01
  local a = array.create(4)
  a(1) = 'vertices'
  a(2) = 2
  a(3) = contact.pos(c) + t
  a(4) = contact.pos(c) - t
  local fr = fracture.create(d, a)
  fracture.prop(fr, 'age') = mech.time.total
  fracture.extra(fr, 1) = contact.end1(c)
  fracture.extra(fr, 2) = contact.end2(c)
  cracks = cracks + 1
end
fish define first_crack
  local fl = fracture.list
  local fr = fl(1)
  first_len = fracture.len(fr)
  first_dip = fracture.dip(fr)
  first_x = comp.x(fracture.pos(fr))
  first_ids = ball.id(fracture.extra(fr, 1)) + ball.id(fracture.extra(fr, 2))
  first_unset = fracture.extra(fr, 3)
  first_age = fracture.prop(fr, 'age')
  fracture.pos(fr) = vector(1.0, 2.0)
  moved_y = comp.y(fracture.vertex1(fr)) + comp.y(fracture.vertex2(fr))
end
fish set cracks = 0
fish callback add @on_break event bond_break
"#,
    )
    .unwrap();
    cmd(&s, &format!("program call '{}'", f.display()));
    cmd(&s, "ball attribute force-applied (0,-12) range id 21");
    cmd(&s, "model cycle 20000");
    let cracks = eval_f64(&s, "cracks");
    assert!(cracks >= 1.0, "no bond broke");
    cmd(&s, "fragment register ball-ball");
    cmd(&s, "fragment compute");
    // The chain is a path of bonds: every break adds one fragment.
    assert_eq!(eval_f64(&s, "__fx_fragment_num()"), cracks + 1.0);
    assert_eq!(
        eval_f64(&s, "__fx_fracture_num()"),
        cracks,
        "one fracture per break"
    );
    run(&s, "first_crack();");
    // The root bond broke first, in tension: a vertical fracture of
    // length 0.02 at the contact point x = R, across balls 1 and 2.
    assert_close("fracture length", eval_f64(&s, "first_len"), 0.02, 1e-9);
    assert!((eval_f64(&s, "first_dip") - 90.0).abs() < 5.0);
    assert_close("fracture x", eval_f64(&s, "first_x"), R, 0.05);
    assert_eq!(eval_f64(&s, "first_ids"), 3.0);
    assert_eq!(eval_f64(&s, "first_unset"), 0.0);
    assert!(eval_f64(&s, "first_age") > 0.0);
    assert_close("moved fracture", eval_f64(&s, "moved_y"), 4.0, 1e-12);
    let list = cmd(&s, "fracture list");
    assert!(list.contains("tension"), "{list}");
    // The records (pointers in extras included) are saved with the model.
    let f = dir.join("cracked.p2sav");
    cmd(&s, &format!("model save '{}'", f.display()));
    cmd(&s, "fracture delete");
    assert_eq!(eval_f64(&s, "__fx_fracture_num()"), 0.0);
    cmd(&s, &format!("model restore '{}'", f.display()));
    assert_eq!(eval_f64(&s, "__fx_fracture_num()"), cracks);
    assert_eq!(
        eval_f64(
            &s,
            "__fx_ball_id(__fx_fracture_extra(__fx_fracture_list()[0], 2))"
        ),
        2.0
    );
    assert_eq!(eval_f64(&s, "__fx_fragment_num()"), cracks + 1.0);
    // Bad input: a fracture that is not a segment, a missing set.
    for bad in [
        "fish define bad1\n  local a = array.create(3)\n  a(1) = 'vertices'\n  a(2) = 2\n  a(3) = vector(0,0)\n  local f = fracture.create(dfn.find('tension'), a)\nend\n@bad1\n",
        "fish define bad2\n  local a = array.create(4)\n  a(1) = 'vertices'\n  a(2) = 2\n  a(3) = vector(0,0)\n  a(4) = vector(1,0)\n  local f = fracture.create('nope', a)\nend\n@bad2\n",
    ] {
        let p = dir.join("bad.fis");
        std::fs::write(&p, bad).unwrap();
        let e = cmd_err(&s, &format!("program call '{}'", p.display()));
        assert!(e.contains("fracture.create"), "{e}");
    }
    assert_eq!(eval_f64(&s, "__fx_fracture_num()"), cracks);
    let e = cmd_err(&s, "fragment register ball-pebble");
    assert!(e.contains("ball-pebble"), "{e}");
}

/// `model restore` brings back the FISH globals of the save: one the save
/// does not hold is gone (PFC), a rhai top-level variable stays.
#[test]
fn restore_drops_fish_globals_the_save_does_not_hold() {
    let s = session();
    let dir = temp_dir("fish-globals");
    let save = dir.join("g.p2sav");
    run(
        &s,
        "model domain extent -1 1
let kept = 7;
",
    );
    let fis = dir.join("g.fis");
    std::fs::write(&fis, "fish set before = 1\n").unwrap();
    cmd(&s, &format!("program call '{}'", fis.display()));
    cmd(&s, &format!("model save '{}'", save.display()));
    std::fs::write(&fis, "fish set before = 2\nfish set after = 3\n").unwrap();
    cmd(&s, &format!("program call '{}'", fis.display()));
    assert_eq!(eval_f64(&s, "after"), 3.0);
    cmd(&s, &format!("model restore '{}'", save.display()));
    assert_eq!(eval_f64(&s, "before"), 1.0);
    assert_eq!(eval_f64(&s, "kept"), 7.0);
    assert!(s.global("after").is_none(), "a FISH global not in the save");
}

#[test]
fn bonded_model_restores_and_runs_on_bit_for_bit() {
    let s = cantilever(1e12, 1e12);
    cmd(&s, "ball attribute force-applied (0,-1) range id 21");
    cmd(&s, "model cycle 300");
    let dir = temp_dir("bond-save");
    let f = dir.join("beam.p2sav");
    cmd(&s, &format!("model save '{}'", f.display()));
    cmd(&s, "model cycle 300");
    let a = s.world().state_hash();
    cmd(&s, &format!("model restore '{}'", f.display()));
    assert_eq!(
        eval_f64(
            &s,
            "contact.list().filter(|c| c.prop(\"pb_state\") == 3).len()"
        ),
        (N - 1) as f64
    );
    cmd(&s, "model cycle 300");
    assert_eq!(s.world().state_hash(), a);
}

#[test]
fn bad_bond_input_is_refused_and_changes_nothing() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 1e6\n\
         ball create id 1 radius 0.01 position (0,0)\n\
         ball create id 2 radius 0.01 position (0.02,0)\n\
         model clean\n",
    );
    // No contact in the range has a model that can bond.
    let e = cmd_err(&s, "contact method bond gap 1e-4");
    assert!(e.contains("bond") && e.contains("linear"), "{e}");
    cmd(&s, "contact model linearpbond");
    let before = s.world().state_hash();
    for (line, part) in [
        ("contact method bond gap 1e-4 0", "lower gap"),
        ("contact property pb_ten -1", "pb_ten"),
        ("contact property pb_state 3", "read-only"),
        ("contact method pb_deformability emod -1", "emod"),
        ("contact method bond gap 1e-4 2e-4 3e-4", "gap"),
    ] {
        let e = cmd_err(&s, line);
        assert!(e.contains(part), "{line}: {e}");
        assert_eq!(s.world().state_hash(), before, "{line} changed the model");
    }
    assert_eq!(eval_f64(&s, "contact.list()[0].prop(\"pb_state\")"), 0.0);
}
