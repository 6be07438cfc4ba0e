//! Contact-model checks: property inheritance, the CMAT, the linear law and
//! its energies, and the elastic stage of `model solve elastic`.
//!
//! Scenes are built from PFC command lines through the scripting
//! [`Session`]; values are read through the rhai API (`c.prop("kn")`,
//! `mech.energy(...)`) or the model (`Session::world`). "ref §x" is
//! `shared/reference/pfc-reference.md`, "DESIGN §x" is `shared/DESIGN.md`.
//! Each assertion states where its expected value comes from and its
//! tolerance; "to rounding" means a relative tolerance of 1e-12 or less,
//! where the expected value follows from the formula with no discretisation
//! error.

use rpfc::model::contact::ContactKind;
use rpfc::model::World;
use rpfc::script::Session;
use std::f64::consts::PI;
mod common;
use common::{assert_close, eval_f64, rel, run, session};

/// Storage index of the contact between ball `id1` and ball or wall `id2`.
fn contact_index(w: &World, kind: ContactKind, id1: u64, id2: u64) -> usize {
    w.contacts()
        .list
        .iter()
        .position(|c| {
            let a = w.balls().id[c.e1 as usize];
            c.kind == kind
                && match kind {
                    ContactKind::BallBall => {
                        let b = w.balls().id[c.e2 as usize];
                        (a, b) == (id1, id2) || (a, b) == (id2, id1)
                    }
                    ContactKind::BallFacet => a == id1 && w.walls()[c.e2 as usize].id == id2,
                }
        })
        .unwrap_or_else(|| panic!("no {} contact {id1}-{id2}", kind.name()))
}

/// A contact property read through the rhai API, `c.prop(name)`.
fn prop(s: &Session, kind: ContactKind, id1: u64, id2: u64, name: &str) -> f64 {
    let k = contact_index(&s.world(), kind, id1, id2);
    eval_f64(s, &format!("contact.list()[{k}].prop(\"{name}\")"))
}

fn bb(s: &Session, id1: u64, id2: u64, name: &str) -> f64 {
    prop(s, ContactKind::BallBall, id1, id2, name)
}

fn bf(s: &Session, ball: u64, wall: u64, name: &str) -> f64 {
    prop(s, ContactKind::BallFacet, ball, wall, name)
}

/// `contact.list()[k].<field>` for the contact between `id1` and `id2`.
fn field(s: &Session, kind: ContactKind, id1: u64, id2: u64, f: &str) -> rhai::Dynamic {
    let k = contact_index(&s.world(), kind, id1, id2);
    s.eval(&format!("contact.list()[{k}].{f}"))
        .unwrap_or_else(|e| panic!("{f}: {e}"))
}

// ---------------------------------------------------------------------------
// 1. Property inheritance (ref §5.5)
// ---------------------------------------------------------------------------

/// Overlap of every contact of the inheritance scenes.
const OV: f64 = 1e-3;

/// Balls 1 (radius r1) and 2 (radius r2) overlapping by [`OV`] along x at
/// y = 0.5; ball 3 (radius r1) on the horizontal wall 1 (y = −0.5),
/// overlapping it by [`OV`]. `cmat` is a CMAT command line; `b1`, `b2`, `b3`
/// and `wall` are the surface properties of the ends (`ball property ...`,
/// `wall property ...`), empty for none. Contacts are created by `model
/// clean`; the balls have density 1000 and fixed velocity and spin (zero),
/// so they stay put while cycling.
fn scene(r1: f64, r2: f64, cmat: &str, b1: &str, b2: &str, b3: &str, wall: &str) -> Session {
    let s = session();
    let props = |what: &str, p: &str, range: &str| {
        if p.is_empty() {
            String::new()
        } else {
            format!("{what} property {p} {range}\n")
        }
    };
    let src = format!(
        "model new
model domain extent -1 1
{cmat}
ball create id 1 radius {r1} position (-0.5,0.5)
ball create id 2 radius {r2} position ({x2},0.5)
ball create id 3 radius {r1} position (0.5,{y3})
wall create id 1 vertices 0 -0.5 1 -0.5
ball attribute density 1000
ball fix velocity spin
{p1}{p2}{p3}{pw}model clean",
        x2 = -0.5 + r1 + r2 - OV,
        y3 = -0.5 + r1 - OV,
        p1 = props("ball", b1, "range id 1"),
        p2 = props("ball", b2, "range id 2"),
        p3 = props("ball", b3, "range id 3"),
        pw = props("wall", wall, "range id 1"),
    );
    run(&s, &src);
    s
}

const B1: &str = "'kn' 1e6 'ks' 2e6 'fric' 0.5";
const B2: &str = "'kn' 3e6 'ks' 2e6 'fric' 0.3";
const B3: &str = "'kn' 1e6 'ks' 4e6 'fric' 0.4";
const WALL: &str = "'kn' 2e6 'ks' 4e6 'fric' 0.6";

/// Inheritance with no property given in the CMAT (ref §5.5; Itasca's
/// linear model `updateKn/Ks/Fric`): kn = k1k2/(k1+k2), ks likewise,
/// fric = min(f1, f2); the same rule for ball–facet contacts with the wall's
/// surface properties. Values are formulas of exact inputs: to rounding.
#[test]
fn inheritance_series_stiffness_and_min_friction() {
    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear",
        B1,
        B2,
        B3,
        WALL,
    );
    // Ball–ball: 1e6·3e6/4e6, 2e6·2e6/4e6, min(0.5, 0.3).
    assert_close("kn 1-2", bb(&s, 1, 2, "kn"), 7.5e5, 1e-14);
    assert_close("ks 1-2", bb(&s, 1, 2, "ks"), 1e6, 1e-14);
    assert_close("fric 1-2", bb(&s, 1, 2, "fric"), 0.3, 1e-14);
    // Ball–facet: 1e6·2e6/3e6, 4e6·4e6/8e6, min(0.4, 0.6).
    assert_close("kn 3-wall", bf(&s, 3, 1, "kn"), 2e6 / 3.0, 1e-14);
    assert_close("ks 3-wall", bf(&s, 3, 1, "ks"), 2e6, 1e-14);
    assert_close("fric 3-wall", bf(&s, 3, 1, "fric"), 0.4, 1e-14);
    // The inherited stiffness is the one the law uses: after one cycle of
    // the (fixed, overlapping) balls Fn = kn·overlap. The overlap comes from
    // positions, so 1e-9.
    run(&s, "model cycle 1");
    let fnn = field(&s, ContactKind::BallBall, 1, 2, "force_normal")
        .as_float()
        .unwrap();
    assert_close("Fn 1-2 = kn·overlap", fnn, 7.5e5 * OV, 1e-9);
}

/// "If either end lacks the property, nothing is inherited" (ref §5.5): the
/// contact keeps the model default (kn = ks = 0, linear model defaults,
/// ref §6.1), while a property both ends have (fric) is inherited. A zero on
/// one end is not "lacking": the non-zero one is taken (ref §5.5: "else the
/// non-zero one").
#[test]
fn inheritance_needs_both_ends() {
    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear",
        B1,
        "'fric' 0.3",
        B3,
        "'fric' 0.6",
    );
    assert_eq!(bb(&s, 1, 2, "kn"), 0.0, "ball 2 has no kn");
    assert_eq!(bb(&s, 1, 2, "ks"), 0.0, "ball 2 has no ks");
    assert_close("fric 1-2", bb(&s, 1, 2, "fric"), 0.3, 1e-14);
    assert_eq!(bf(&s, 3, 1, "kn"), 0.0, "the wall has no kn");
    assert_close("fric 3-wall", bf(&s, 3, 1, "fric"), 0.4, 1e-14);

    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear",
        B1,
        "'kn' 0 'ks' 0 'fric' 0",
        B3,
        "'kn' 0 'ks' 0 'fric' 0.6",
    );
    assert_eq!(bb(&s, 1, 2, "kn"), 1e6, "kn 0 on one end: the other one");
    assert_eq!(bb(&s, 1, 2, "ks"), 2e6, "ks 0 on one end: the other one");
    assert_eq!(bb(&s, 1, 2, "fric"), 0.0, "fric = min(0.5, 0)");
    assert_eq!(bf(&s, 3, 1, "kn"), 1e6);
    assert_eq!(bf(&s, 3, 1, "ks"), 4e6);
}

/// fric = min(f1, f2) with negative values clipped to 0 (ref §5.5; Itasca
/// `updateFric`: std::max(0.0, v)). The `ball property` command refuses a
/// negative fric, so the surface value is written into the model directly
/// and inheritance runs at the start of cycling.
#[test]
fn inheritance_clips_negative_friction() {
    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear",
        B1,
        B2,
        B3,
        WALL,
    );
    {
        // Values the commands refuse, set through the model directly.
        let mut w = s.world();
        let i2 = w.balls().index_of(2).unwrap();
        w.set_ball_props(&[i2], &[("fric".into(), -0.2)]);
        w.set_wall_props(&[0], &[("fric".into(), -1.0)]);
    }
    run(&s, "model cycle 1");
    assert_eq!(bb(&s, 1, 2, "fric"), 0.0, "min(0.5, max(-0.2, 0))");
    assert_eq!(bf(&s, 3, 1, "fric"), 0.0, "min(0.4, max(-1, 0))");
    // Series stiffness unaffected.
    assert_close("kn 1-2", bb(&s, 1, 2, "kn"), 7.5e5, 1e-14);
}

/// A property given in the CMAT switches its own inheritance off (as
/// `contact property` does; the reference leaves this open, ref §5.5; rpfc
/// documents it in `contact cmat list`): kn = 2e6 whatever the balls say,
/// also after a ball property change and a cycle, while ks and fric still
/// inherit. `inheritance fric off` stops friction inheritance; `inheritance
/// kn on` turns it back on after an explicit value.
#[test]
fn cmat_property_and_inheritance_flags() {
    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear property kn 2e6",
        B1,
        B2,
        B3,
        WALL,
    );
    assert_eq!(bb(&s, 1, 2, "kn"), 2e6);
    assert_eq!(bf(&s, 3, 1, "kn"), 2e6);
    assert_close("ks 1-2 inherited", bb(&s, 1, 2, "ks"), 1e6, 1e-14);
    assert_close("fric 1-2 inherited", bb(&s, 1, 2, "fric"), 0.3, 1e-14);
    run(
        &s,
        "ball property 'kn' 5e6 'fric' 0.1 range id 1\nmodel cycle 1",
    );
    assert_eq!(bb(&s, 1, 2, "kn"), 2e6, "explicit kn is not re-inherited");
    assert_close("fric 1-2 re-inherited", bb(&s, 1, 2, "fric"), 0.1, 1e-14);

    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear inheritance fric off",
        B1,
        B2,
        B3,
        WALL,
    );
    assert_eq!(bb(&s, 1, 2, "fric"), 0.0, "fric inheritance off: default 0");
    assert_eq!(bf(&s, 3, 1, "fric"), 0.0);
    assert_close("kn 1-2 still inherited", bb(&s, 1, 2, "kn"), 7.5e5, 1e-14);

    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear property kn 2e6 fric 0.9 inheritance kn on",
        B1,
        B2,
        B3,
        WALL,
    );
    assert_close("kn inheritance back on", bb(&s, 1, 2, "kn"), 7.5e5, 1e-14);
    assert_eq!(bb(&s, 1, 2, "fric"), 0.9, "explicit fric kept");
}

/// `method deformability emod E kratio k` (ref §5.4; Itasca `setMethod`):
/// 2D kn = A·E/L with A = 2·min(R1, R2), L = R1 + R2 (ball–ball) or
/// L = R_ball (ball–facet); ks = kn/kratio, 0 when kratio = 0. It switches
/// kn and ks inheritance off (also after a ball property change and a
/// cycle); fric still inherits. emod and kratio read back the given values.
#[test]
fn deformability_sets_stiffness_from_modulus() {
    let (r1, r2, e, kr) = (0.1, 0.2, 1e8, 2.5);
    let s = scene(
        r1,
        r2,
        &format!("contact cmat default model linear method deformability emod {e:e} kratio {kr}"),
        B1,
        B2,
        B3,
        WALL,
    );
    let kn_bb = 2.0 * r1 * e / (r1 + r2); // 6.667e7
    let kn_bf = 2.0 * r1 * e / r1; // 2e8
    assert_close("kn 1-2", bb(&s, 1, 2, "kn"), kn_bb, 1e-14);
    assert_close("ks 1-2", bb(&s, 1, 2, "ks"), kn_bb / kr, 1e-14);
    assert_close("kn 3-wall", bf(&s, 3, 1, "kn"), kn_bf, 1e-14);
    assert_close("ks 3-wall", bf(&s, 3, 1, "ks"), kn_bf / kr, 1e-14);
    assert_eq!(bb(&s, 1, 2, "emod"), e);
    assert_eq!(bb(&s, 1, 2, "kratio"), kr);
    assert_close("fric 1-2 inherited", bb(&s, 1, 2, "fric"), 0.3, 1e-14);
    assert_close("fric 3-wall inherited", bf(&s, 3, 1, "fric"), 0.4, 1e-14);
    run(
        &s,
        "ball property 'kn' 5e6 'ks' 5e6 'fric' 0.2\nwall property 'kn' 5e6\nmodel cycle 1",
    );
    assert_close("kn 1-2 after cycle", bb(&s, 1, 2, "kn"), kn_bb, 1e-14);
    assert_close(
        "ks 3-wall after cycle",
        bf(&s, 3, 1, "ks"),
        kn_bf / kr,
        1e-14,
    );
    assert_close("fric 1-2 after cycle", bb(&s, 1, 2, "fric"), 0.2, 1e-14);

    let s = scene(
        r1,
        r2,
        "contact cmat default model linear method deformability emod 1e8 kratio 0",
        B1,
        B2,
        B3,
        WALL,
    );
    assert_close("kn 1-2 (kratio 0)", bb(&s, 1, 2, "kn"), kn_bb, 1e-14);
    assert_eq!(bb(&s, 1, 2, "ks"), 0.0, "kratio 0 gives ks 0");
    assert_eq!(bf(&s, 3, 1, "ks"), 0.0, "kratio 0 gives ks 0");
}

/// Changing a surface property after the contacts exist is picked up when
/// cycling starts (ref §5.5: inheritance runs in `validate`, which is called
/// at the start of cycling, and on `endPropertyUpdated`). kn: 1e6·1e6/2e6.
#[test]
fn inheritance_reruns_when_cycling_starts() {
    let s = scene(
        0.1,
        0.1,
        "contact cmat default model linear",
        B1,
        B2,
        B3,
        WALL,
    );
    assert_close("kn 1-2 before", bb(&s, 1, 2, "kn"), 7.5e5, 1e-14);
    run(
        &s,
        "ball property 'kn' 1e6 range id 2
ball property 'fric' 0.1 range id 1
wall property 'kn' 1e6 'fric' 0.2
model cycle 1",
    );
    assert_close("kn 1-2 after", bb(&s, 1, 2, "kn"), 5e5, 1e-14);
    assert_close("fric 1-2 after", bb(&s, 1, 2, "fric"), 0.1, 1e-14);
    assert_close("kn 3-wall after", bf(&s, 3, 1, "kn"), 5e5, 1e-14);
    assert_close("fric 3-wall after", bf(&s, 3, 1, "fric"), 0.2, 1e-14);
    // And the law uses it: Fn = kn·overlap (overlap from positions: 1e-9).
    let fnn = field(&s, ContactKind::BallBall, 1, 2, "force_normal")
        .as_float()
        .unwrap();
    assert_close("Fn 1-2", fnn, 5e5 * OV, 1e-9);
}

// ---------------------------------------------------------------------------
// 2. The CMAT (ref §5.1, §5.2)
// ---------------------------------------------------------------------------

/// Four pairs of discs (radius 0.1) overlapping by 1e-3:
/// A = (1, 2) at y = 0 left, B = (3, 4) at y = 0 right, C = (5, 6) at y = 0.5
/// left, D = (7, 8) at y = 0.5 right; balls 1 and 5 are in group 'a'.
/// Contact points: A (−0.5005, 0), B (0.2995, 0), C (−0.5005, 0.5),
/// D (0.2995, 0.5).
fn four_pairs(cmat: &str) -> Session {
    let s = session();
    let mut src = format!("model new\nmodel domain extent -1 1\n{cmat}\n");
    let pairs = [(1, -0.6, 0.0), (3, 0.2, 0.0), (5, -0.6, 0.5), (7, 0.2, 0.5)];
    for (id, x, y) in pairs {
        let g = if id == 1 || id == 5 { " group 'a'" } else { "" };
        src.push_str(&format!(
            "ball create id {id} radius 0.1 position ({x},{y}){g}\n\
             ball create id {} radius 0.1 position ({},{y})\n",
            id + 1,
            x + 0.2 - 1e-3
        ));
    }
    src.push_str("ball attribute density 1000\nball fix velocity spin\nmodel clean");
    run(&s, &src);
    s
}

fn pair_kn(s: &Session) -> [f64; 4] {
    [
        bb(s, 1, 2, "kn"),
        bb(s, 3, 4, "kn"),
        bb(s, 5, 6, "kn"),
        bb(s, 7, 8, "kn"),
    ]
}

/// New contacts take the first CMAT entry whose range matches, else the
/// default slot (ref §5.1 matching rule); CMAT changes affect only future
/// contacts until `contact cmat apply` (ref §5.1), which also takes a range.
/// `contact cmat add 1 ...` inserts at the front (ref §5.2). The kn values
/// are the ones given in the commands: exact.
#[test]
fn cmat_entries_first_match_and_apply() {
    let s = four_pairs(
        "contact cmat default model linear property kn 1e5
contact cmat add model linear property kn 9e5 range group 'a'
contact cmat add model linear property kn 7e5 range position-y 0.4 0.6",
    );
    // A: group a; B: default; C: both entries match, the first (group) wins;
    // D: position-y entry.
    assert_eq!(pair_kn(&s), [9e5, 1e5, 9e5, 7e5]);
    run(
        &s,
        "contact cmat add 1 model linear property kn 3e5 range position-y 0.4 0.6",
    );
    assert_eq!(
        pair_kn(&s),
        [9e5, 1e5, 9e5, 7e5],
        "existing contacts keep theirs"
    );
    run(&s, "contact cmat apply");
    assert_eq!(pair_kn(&s), [9e5, 1e5, 3e5, 3e5], "after apply");
    // apply with a range re-assigns only the selected contacts.
    run(
        &s,
        "contact cmat default model linear property kn 2e5
contact cmat remove 1
contact cmat apply range position-x 0 1",
    );
    assert_eq!(pair_kn(&s), [9e5, 2e5, 3e5, 7e5], "after ranged apply");
    // The assigned stiffness is the one the law uses.
    run(&s, "model cycle 1");
    let f = field(&s, ContactKind::BallBall, 3, 4, "force_normal")
        .as_float()
        .unwrap();
    assert_close("Fn B = 2e5·1e-3", f, 2e5 * 1e-3, 1e-9);
}

/// With no CMAT entry a contact gets `null` (ref §5.1): it exists but is
/// never active and carries no force, so two overlapping free discs do not
/// move. A CMAT default for one contact type leaves the other type `null`.
#[test]
fn no_cmat_entry_gives_null() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -1 1
ball create id 1 radius 0.1 position (0,0)
ball create id 2 radius 0.1 position (0.19,0)
ball create id 3 radius 0.1 position (0.5,-0.41)
wall create id 1 vertices 0 -0.5 1 -0.5
ball attribute density 1000
model cycle 20",
    );
    {
        let w = s.world();
        assert_eq!(
            w.contacts().len(),
            2,
            "a ball-ball and a ball-facet contact"
        );
        for i in 0..3 {
            assert_eq!(w.balls().vel[i].length(), 0.0, "ball {i} moved");
            assert_eq!(w.balls().force_contact[i].length(), 0.0);
        }
        assert_eq!(w.balls().pos[1].x, 0.19);
    }
    for (kind, a, b) in [
        (ContactKind::BallBall, 1, 2),
        (ContactKind::BallFacet, 3, 1),
    ] {
        assert_eq!(
            field(&s, kind, a, b, "model").into_string().unwrap(),
            "null"
        );
        assert!(!field(&s, kind, a, b, "active").as_bool().unwrap());
        assert_eq!(
            field(&s, kind, a, b, "force_normal").as_float().unwrap(),
            0.0
        );
    }

    // Only a ball-ball default: the wall contact stays null.
    let s = session();
    run(
        &s,
        "model new
model domain extent -1 1
contact cmat default type ball-ball model linear property kn 1e6
ball create id 1 radius 0.1 position (0,0)
ball create id 2 radius 0.1 position (0.19,0)
ball create id 3 radius 0.1 position (0.5,-0.41)
wall create id 1 vertices 0 -0.5 1 -0.5
ball attribute density 1000
ball fix velocity spin
model cycle 1",
    );
    assert_eq!(
        field(&s, ContactKind::BallBall, 1, 2, "model")
            .into_string()
            .unwrap(),
        "linear"
    );
    assert_eq!(
        field(&s, ContactKind::BallFacet, 3, 1, "model")
            .into_string()
            .unwrap(),
        "null"
    );
    assert_close(
        "Fn 1-2 = 1e6·0.01",
        field(&s, ContactKind::BallBall, 1, 2, "force_normal")
            .as_float()
            .unwrap(),
        1e4,
        1e-9,
    );
}

/// `contact model m range ...` installs a model on existing contacts
/// (ref §5.2), with inheritance from the ends (the model's fresh defaults,
/// ref §5.5); `contact property ...` changes the selected contacts only and
/// switches inheritance of that property off for them (ref §5.5: a value
/// given explicitly is not overwritten by inheritance), other properties
/// still inherit. `contact method deformability ...` on existing contacts
/// (ref §5.4) likewise only for the selection.
#[test]
fn contact_model_property_and_method_on_existing_contacts() {
    // No CMAT: everything null; then linear on the ball-facet contacts only.
    let s = scene(0.1, 0.1, "", B1, B2, B3, WALL);
    run(&s, "contact model linear range contact type 'ball-facet'");
    assert_eq!(
        field(&s, ContactKind::BallFacet, 3, 1, "model")
            .into_string()
            .unwrap(),
        "linear"
    );
    assert_eq!(
        field(&s, ContactKind::BallBall, 1, 2, "model")
            .into_string()
            .unwrap(),
        "null"
    );
    assert_close("inherited at install", bf(&s, 3, 1, "kn"), 2e6 / 3.0, 1e-14);
    run(&s, "model cycle 1");
    assert_close(
        "Fn 3-wall = kn·overlap",
        field(&s, ContactKind::BallFacet, 3, 1, "force_normal")
            .as_float()
            .unwrap(),
        2e6 / 3.0 * OV,
        1e-9,
    );

    // contact property on a selection.
    let s = four_pairs("contact cmat default model linear");
    run(
        &s,
        "ball property 'kn' 2e6 'fric' 0.3
model cycle 1
contact property fric 0.7 range position-x 0 1",
    );
    assert_eq!(bb(&s, 1, 2, "fric"), 0.3);
    assert_eq!(bb(&s, 3, 4, "fric"), 0.7);
    assert_eq!(bb(&s, 7, 8, "fric"), 0.7);
    run(&s, "ball property 'kn' 4e6 'fric' 0.2\nmodel cycle 1");
    assert_eq!(bb(&s, 1, 2, "fric"), 0.2, "unselected: still inherits");
    assert_eq!(bb(&s, 3, 4, "fric"), 0.7, "selected: inheritance off");
    assert_eq!(bb(&s, 3, 4, "kn"), 2e6, "kn of the selected still inherits");

    // contact method deformability on a selection: A = 2·0.1, L = 0.2.
    run(
        &s,
        "contact method deformability emod 1e8 kratio 2 range position-x -1 0",
    );
    let kn = 2.0 * 0.1 * 1e8 / 0.2;
    assert_close("kn A", bb(&s, 1, 2, "kn"), kn, 1e-14);
    assert_close("ks A", bb(&s, 1, 2, "ks"), kn / 2.0, 1e-14);
    assert_close("kn C", bb(&s, 5, 6, "kn"), kn, 1e-14);
    assert_eq!(bb(&s, 3, 4, "kn"), 2e6, "B not selected");
    run(&s, "ball property 'kn' 1e6 'fric' 0.1\nmodel cycle 1");
    assert_close("kn A kept", bb(&s, 1, 2, "kn"), kn, 1e-14);
    assert_eq!(bb(&s, 1, 2, "fric"), 0.1, "fric of A still inherits");
    assert_eq!(bb(&s, 3, 4, "kn"), 5e5, "B follows the balls");
}

// ---------------------------------------------------------------------------
// 3. The linear law (ref §6.1)
// ---------------------------------------------------------------------------

/// Two discs of radius 0.1 on the x axis, fixed velocities `v1`, `v2` along
/// x, initial surface gap `gap0`, timestep 1e-3 (fixed), the given CMAT.
fn moving_pair(cmat: &str, gap0: f64, v1: f64, v2: f64) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1
model mechanical timestep fix 1e-3
{cmat}
ball create id 1 radius 0.1 position (-0.1,0)
ball create id 2 radius 0.1 position ({x2},0)
ball attribute density 1000
ball attribute velocity-x {v1} range id 1
ball attribute velocity-x {v2} range id 2
ball fix velocity spin
model clean",
            x2 = 0.1 + gap0
        ),
    );
    s
}

fn pair_state(s: &Session) -> (f64, bool, f64) {
    let w = s.world();
    let c = &w.contacts().list[0];
    (c.gap, c.active, c.fn_)
}

/// Reference gap: the contact is active while gap ≤ rgap (ref §6.1
/// `checkActivity`), with Fn = kn·(rgap − gap) (lin_mode 0). Force from
/// positions: 1e-9.
#[test]
fn reference_gap_activity() {
    let s = moving_pair(
        "contact cmat default model linear property kn 1e6 rgap 2e-3",
        1e-3,
        0.0,
        0.0,
    );
    run(&s, "model cycle 1");
    let (gap, active, fnn) = pair_state(&s);
    assert!(active, "gap {gap:e} <= rgap 2e-3: active");
    assert_close("Fn = kn·(rgap − gap)", fnn, 1e6 * 1e-3, 1e-9);
    assert_close(
        "ball 1 pushed away",
        -s.world().balls().force_contact[0].x,
        1e3,
        1e-9,
    );
    run(
        &s,
        "ball attribute position-x 0.1025 range id 2\nmodel cycle 1",
    );
    let (gap, active, fnn) = pair_state(&s);
    assert!(!active, "gap {gap:e} > rgap: inactive");
    assert_eq!(fnn, 0.0);
    assert_eq!(s.world().balls().force_contact[0].x, 0.0);
}

/// Activation correction (ref §6.1 step 1; Itasca linear model): on the step
/// a contact becomes active, c = −δ/Δδn (fraction of the step in contact),
/// so in lin_mode 1 the first force is kn·c·|Δδn| = kn·overlap, not
/// kn·|Δδn|. Discs close at 1 m/s, Δt = 1e-3 (|Δδn| = 1e-3), initial gap
/// 1.5e-3: step 2 activates with overlap 5e-4 → Fn = 500, step 3 → 1500.
/// lin_mode 0 gives the same. Positions accumulate rounding: 1e-9.
#[test]
fn activation_correction_in_incremental_mode() {
    for mode in [1, 0] {
        let s = moving_pair(
            &format!("contact cmat default model linear property kn 1e6 lin_mode {mode}"),
            1.5e-3,
            0.5,
            -0.5,
        );
        run(&s, "model cycle 1");
        let (gap, active, _) = pair_state(&s);
        assert!(!active && gap > 0.0, "mode {mode}: step 1 still apart");
        run(&s, "model cycle 1");
        let (gap, active, fnn) = pair_state(&s);
        assert!(active, "mode {mode}: step 2 active");
        assert_close(&format!("mode {mode}: gap"), gap, -5e-4, 1e-9);
        assert_close(&format!("mode {mode}: first Fn"), fnn, 500.0, 1e-9);
        run(&s, "model cycle 1");
        assert_close(
            &format!("mode {mode}: second Fn"),
            pair_state(&s).2,
            1500.0,
            1e-9,
        );
    }
}

/// A contact that becomes active while opening (here: created overlapping,
/// the discs moving apart) was in contact for the whole step: c = −δ/Δδn is
/// negative and is replaced by 1 (ref §6.1 step 1; Itasca linear model:
/// `if (correction < 0) correction = 1.0`), so the first shear increment is
/// the full −ks·Δδs. Disc 2 moves at (0.01, 0.02) m/s, Δt = 1e-3:
/// Δδs = 2e-5 m, ks = 1e6, fric 1 (no slip: Fn ≈ 490 N): Fs = −20 N.
#[test]
fn activation_while_opening_takes_the_full_increment() {
    let s = moving_pair(
        "contact cmat default model linear property kn 1e6 ks 1e6 fric 1.0",
        -5e-4,
        0.0,
        0.01,
    );
    run(
        &s,
        "ball attribute velocity-y 0.02 range id 2\nmodel cycle 1",
    );
    let w = s.world();
    let c = &w.contacts().list[0];
    assert!(c.active);
    // Δδs = (Δv·Δt)·s with s the normal turned +90° (DESIGN §5); the normal
    // has turned by ~1e-4 rad, so Δδs = 2e-5 − 1e-9.
    let sdir = (-c.normal.y, c.normal.x);
    let ds = 1e-5 * sdir.0 + 2e-5 * sdir.1;
    assert_close("Fs on the activation step", c.fs, -1e6 * ds, 1e-9);
    assert_close("Fs ≈ −20 N", c.fs, -20.0, 1e-4);
    assert_close("Fn = kn·overlap", c.fn_, -1e6 * c.gap, 1e-12);
}

/// `lin_mode 1` with `lin_force` (ref §6.1 steps 2–3, §5.2 example
/// `contact property lin_force 0.0 0.0 lin_mode 1`): contacts created
/// overlapping at rest carry no force (Δδ = 0 each step, Fn starts at the
/// stored 0); a value set with `contact property lin_force` is kept while
/// nothing moves and then changes by −kn·Δδn; no tension: when the discs
/// separate by more than lin_force/kn while still overlapping, Fn = 0
/// (not negative), and lin_mode 0 ignores the stored value.
#[test]
fn lin_force_and_no_tension() {
    let s = moving_pair(
        "contact cmat default model linear property kn 1e6 lin_mode 1",
        -5e-4,
        0.0,
        0.0,
    );
    run(&s, "model cycle 5");
    let (_, active, fnn) = pair_state(&s);
    assert!(active);
    assert_eq!(
        fnn, 0.0,
        "pre-existing overlap gives no force in lin_mode 1"
    );
    run(&s, "contact property lin_force 5.0 0.0\nmodel cycle 3");
    assert_eq!(pair_state(&s).2, 5.0, "lin_force kept while at rest");
    let lf = s.eval("contact.list()[0].prop(\"lin_force\").x").unwrap();
    assert_eq!(lf.as_float().unwrap(), 5.0);
    // Opening by 2e-6 per step: Fn = 5 − 1e6·2e-6·k → 3, 1, then 0 (no tension).
    run(&s, "ball attribute velocity-x 0.002 range id 2");
    let mut seen = Vec::new();
    for _ in 0..4 {
        run(&s, "model cycle 1");
        let (gap, active, fnn) = pair_state(&s);
        assert!(active && gap < 0.0, "still overlapping");
        seen.push(fnn);
    }
    assert_close("Fn after 1", seen[0], 3.0, 1e-6);
    assert_close("Fn after 2", seen[1], 1.0, 1e-6);
    assert_eq!(&seen[2..], &[0.0, 0.0], "no tension: {seen:?}");
    // lin_mode 0: absolute, Fn = kn·overlap regardless of the stored force.
    run(
        &s,
        "contact property lin_mode 0 lin_force 77.0 0.0\nmodel cycle 1",
    );
    let (gap, _, fnn) = pair_state(&s);
    assert_close("lin_mode 0 Fn", fnn, -1e6 * gap, 1e-12);
}

/// Energies of the linear model with `model energy on` (ref §6.1 step 7):
/// a disc (radius 0.1, spin and velocity fixed) slides along a flat wall at
/// v = 0.1 m/s with overlap δ = 1e-3, kn = 1e6, ks = 5e5, fric 0.2, Δt = 1e-4
/// (Δδs = 1e-5 per step). Closed forms:
/// - sticking phase (shear displacement u < μFn/ks = 4e-4): Fs = ks·u,
///   estrain = ½knδ² + ½ks·u², eslip = 0, lin_slip false;
/// - sliding: |Fs| = μFn = 200 N, estrain = ½knδ² + (μFn)²/2ks, eslip grows
///   by μFn·Δδs = 2e-3 J per step (the work of the shear force over the slip
///   increment), lin_slip true.
///
/// estrain also equals Fn²/2kn + Fs²/2ks of the contact forces and
/// `mech.energy("estrain")`. Tolerances: 1e-9 (displacements accumulate
/// rounding over 100 steps).
#[test]
fn strain_and_slip_energy_of_a_sliding_disc() {
    let (kn, ks, mu, d, v, dt) = (1e6, 5e5, 0.2, 1e-3, 0.1, 1e-4);
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1
model energy on
model mechanical timestep fix {dt:e}
contact cmat default model linear property kn {kn:e} ks {ks:e} fric {mu}
wall create id 1 vertices -1 0 1 0
ball create id 1 radius 0.1 position (-0.5,{y})
ball attribute density 1000 velocity-x {v}
ball fix velocity spin
model cycle 20",
            y = 0.1 - d
        ),
    );
    let fnn = kn * d;
    let energy = |s: &Session| -> (f64, f64, f64, f64, bool) {
        let (fn_, fs) = {
            let w = s.world();
            let c = &w.contacts().list[0];
            (c.fn_, c.fs)
        };
        (
            eval_f64(s, "mech.energy(\"estrain\")"),
            eval_f64(s, "mech.energy(\"eslip\")"),
            fn_,
            fs,
            eval_f64(s, "contact.list()[0].prop(\"lin_slip\")") != 0.0,
        )
    };
    // 20 steps: u = 2e-4 < 4e-4, sticking.
    let (es, eslip, fn_, fs, slip) = energy(&s);
    let u = 20.0 * v * dt;
    assert!(!slip, "sticking at u = {u:e}");
    assert_eq!(eslip, 0.0);
    assert_close("Fn", fn_, fnn, 1e-9);
    assert_close("|Fs| = ks·u", fs.abs(), ks * u, 1e-9);
    assert_close(
        "estrain sticking",
        es,
        0.5 * kn * d * d + 0.5 * ks * u * u,
        1e-9,
    );
    assert_close(
        "estrain = Fn²/2kn + Fs²/2ks",
        es,
        fn_ * fn_ / (2.0 * kn) + fs * fs / (2.0 * ks),
        1e-12,
    );
    // Sliding from u = 4e-4 (step 40).
    run(&s, "model cycle 40");
    let (_, e60, ..) = energy(&s);
    run(&s, "model cycle 40");
    let (es, e100, fn_, fs, slip) = energy(&s);
    assert!(slip, "sliding");
    assert_close("|Fs| = μFn", fs.abs(), mu * fnn, 1e-9);
    assert_close(
        "estrain sliding",
        es,
        0.5 * kn * d * d + (mu * fnn).powi(2) / (2.0 * ks),
        1e-9,
    );
    assert_close(
        "estrain = Fn²/2kn + Fs²/2ks (sliding)",
        es,
        fn_ * fn_ / (2.0 * kn) + fs * fs / (2.0 * ks),
        1e-12,
    );
    assert!(e60 > 0.0, "eslip positive while sliding");
    assert_close(
        "eslip per 40 sliding steps",
        e100 - e60,
        40.0 * mu * fnn * v * dt,
        1e-9,
    );
    // Total: slip displacement after 100 steps is 1e-3 − 4e-4 = 6e-4 m,
    // up to the onset step (any split of it lies within μFn·Δδs).
    let total = mu * fnn * (100.0 * v * dt - mu * fnn / ks);
    assert!(
        (e100 - total).abs() <= mu * fnn * v * dt,
        "eslip {e100:e} vs {total:e}"
    );
    // The contact leaves with its ball; what it dissipated stays in the
    // total (the strain energy it stored does not).
    run(&s, "ball delete range id 1");
    assert_eq!(eval_f64(&s, "contact.list().len()"), 0.0);
    assert_eq!(eval_f64(&s, "mech.energy(\"eslip\")"), e100);
    assert_eq!(eval_f64(&s, "mech.energy(\"estrain\")"), 0.0);
}

/// Dashpot energy (ref §6.1 steps 5, 7): a head-on collision of two equal
/// discs with dp_nratio 0.3 dissipates; after they separate, edashpot > 0
/// and kinetic energy + edashpot = the initial kinetic energy (no strain or
/// slip energy left; the contact is frictionless and head-on). The balance
/// holds to the scheme's O(ωΔt) error: Δt = 0.005/ω₀ (the step of the
/// collision tests in tests/physics.rs), tolerance 5e-3 (measured 1.3e-3).
/// The dissipated fraction also matches 1 − e² with the closed-form
/// restitution e = exp(−πβ/√(1−β²)) (verification §2.1) to 5e-3 (measured
/// 1.6e-3).
#[test]
fn dashpot_energy_balances_kinetic_loss() {
    let (r, rho, kn, beta) = (0.5e-3, 2650.0, 1e6, 0.3);
    let m = rho * PI * r * r;
    let w0 = (kn / (0.5 * m)).sqrt();
    let h = 0.005 / w0;
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
model energy on
model mechanical timestep fix {h:e}
contact cmat default model linear property kn {kn:e} dp_nratio {beta}
ball create id 1 radius {r:e} position ({x1:e},0)
ball create id 2 radius {r:e} position ({x2:e},0)
ball attribute density {rho}
ball attribute velocity-x 0.5 range id 1
ball attribute velocity-x -0.5 range id 2
model solve time 3e-4",
            x1 = -r - 1e-6,
            x2 = r + 1e-6
        ),
    );
    let ke0 = 0.5 * m * (0.25 + 0.25);
    let ke = eval_f64(&s, "mech.energy(\"kinetic\")");
    let ed = eval_f64(&s, "mech.energy(\"edashpot\")");
    {
        let w = s.world();
        assert!(w.contacts().list.iter().all(|c| !c.active), "separated");
    }
    assert!(ed > 0.0, "edashpot {ed:e} must be positive");
    assert_close("KE + edashpot = KE0", ke + ed, ke0, 5e-3);
    let e = (-PI * beta / (1.0f64 - beta * beta).sqrt()).exp();
    assert_close("dissipated fraction 1 − e²", ed / ke0, 1.0 - e * e, 5e-3);
    // Once the discs are far apart the search deletes the contact; what it
    // dissipated stays in the total (a balance of boundary work needs it).
    run(&s, "model solve time 3e-2");
    {
        let w = s.world();
        assert!(w.contacts().list.is_empty(), "contact deleted");
    }
    assert_eq!(eval_f64(&s, "mech.energy(\"edashpot\")"), ed);
}

/// Body work and local damping energy (ref §6.0 energy partitions): a free
/// disc falls from rest under gravity, Δt fixed. Body work accumulates
/// F_body·Δx with F_body = m·g constant, so it equals m·g·(y₀ − y) of the
/// computed position to rounding (1e-12). Against the exact fall
/// ½g t² it differs by the scheme's O(Δt) error: with velocities at half
/// steps from v(−Δt/2) = 0, y₀ − y_n = g·Δt²·n(n+1)/2, i.e. a relative
/// excess of 1/n (checked to rounding), and the kinetic energy of the
/// stored (half-step) velocity v = n·g·Δt is body work·n/(n+1).
/// With damp α = 0.3 the local damping energy is α·m·g times the distance
/// fallen after the first step (sign(v) = 0 at rest, ref §8.2): positive.
#[test]
fn body_work_and_local_damping_energy() {
    let (r, rho, g, dt, n) = (0.01, 1000.0, 9.81, 1e-3, 200u32);
    let m = rho * PI * r * r;
    for alpha in [0.0, 0.3] {
        let s = session();
        run(
            &s,
            &format!(
                "model new
model domain extent -1 1
model gravity 0 -{g}
model energy on
model mechanical timestep fix {dt:e}
ball create id 1 radius {r} position (0,0.5)
ball attribute density {rho} damp {alpha}
model cycle {n}"
            ),
        );
        let y = s.world().balls().pos[0].y;
        let body = eval_f64(&s, "mech.energy(\"body\")");
        let damp = eval_f64(&s, "mech.energy(\"local-damping\")");
        let ke = eval_f64(&s, "mech.energy(\"kinetic\")");
        assert_close("body work = m·g·Δh", body, m * g * (0.5 - y), 1e-12);
        let nf = n as f64;
        if alpha == 0.0 {
            let t = nf * dt;
            assert_close(
                "fall = g·Δt²·n(n+1)/2",
                0.5 - y,
                g * dt * dt * nf * (nf + 1.0) / 2.0,
                1e-12,
            );
            assert_close(
                "fall vs ½gt²: excess 1/n",
                (0.5 - y) / (0.5 * g * t * t),
                1.0 + 1.0 / nf,
                1e-12,
            );
            assert_close("KE = body·n/(n+1)", ke, body * nf / (nf + 1.0), 1e-12);
            assert_eq!(damp, 0.0);
        } else {
            assert!(damp > 0.0, "local damping energy {damp:e}");
            let first = g * dt * dt; // fall in the undamped first step
            assert_close(
                "local damping = α·m·g·(Δh − first step)",
                damp,
                alpha * m * g * (0.5 - y - first),
                1e-12,
            );
        }
    }
}

// ---------------------------------------------------------------------------
// 4. model solve elastic (ref §1 model solve, §6.1 step 4)
// ---------------------------------------------------------------------------

/// During the elastic stage strength cannot fail (`canFail` false): a disc
/// on a wall (fric 0.1, spin fixed, damp 0.7) pushed sideways by an applied
/// force of 0.5·mg > μFn = 0.1·mg does not slide: lin_slip stays false and
/// |Fs| exceeds μFn (it balances the push, to 1e-3 at ratio 1e-6). The
/// first normal cycle afterwards slides (|Fs| = μFn to rounding).
#[test]
fn solve_elastic_suppresses_sliding() {
    let (r, rho, g, kn, mu) = (0.01, 1000.0, 9.81, 1e6, 0.1);
    let m = rho * PI * r * r;
    let mg = m * g;
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -1 1
model gravity 0 -{g}
contact cmat default model linear property kn {kn:e} ks {kn:e} fric {mu}
wall create id 1 vertices -1 0 1 0
ball create id 1 radius {r} position (0,{y:e})
ball attribute density {rho} damp 0.7
ball attribute force-applied ({fx:e},0)
ball fix spin
model solve elastic only ratio-average 1e-6",
            y = r - mg / kn,
            fx = 0.5 * mg
        ),
    );
    let slip = || eval_f64(&s, "contact.list()[0].prop(\"lin_slip\")") != 0.0;
    let (fn_, fs) = {
        let w = s.world();
        assert!(w.can_fail(), "strength restored after the elastic stage");
        let c = &w.contacts().list[0];
        (c.fn_, c.fs)
    };
    assert!(!slip(), "no sliding in the elastic stage");
    assert!(fs.abs() > mu * fn_, "|Fs| {fs:e} <= μFn {:e}", mu * fn_);
    assert_close("|Fs| balances the push", fs.abs(), 0.5 * mg, 1e-3);
    assert_close("Fn carries the weight", fn_, mg, 1e-3);
    run(&s, "model cycle 1");
    let (fn_, fs) = {
        let w = s.world();
        (w.contacts().list[0].fn_, w.contacts().list[0].fs)
    };
    assert!(slip(), "slides once strength may fail");
    assert_close("|Fs| = μFn", fs.abs(), mu * fn_, 1e-12);

    // `model solve elastic` without `only` runs the normal stage after it.
    let s2 = session();
    run(
        &s2,
        &format!(
            "model new
model domain extent -1 1
model gravity 0 -{g}
contact cmat default model linear property kn {kn:e} ks {kn:e} fric {mu}
wall create id 1 vertices -1 0 1 0
ball create id 1 radius {r} position (0,{y:e})
ball attribute density {rho} damp 0.7
ball attribute force-applied ({fx:e},0)
ball fix spin
model solve elastic cycles 200",
            y = r - mg / kn,
            fx = 0.5 * mg
        ),
    );
    assert_eq!(s2.world().step(), 400, "200 elastic + 200 normal cycles");
    assert!(eval_f64(&s2, "contact.list()[0].prop(\"lin_slip\")") != 0.0);
}

/// PFC's per-property form `property kn 2e6 inheritance on` (reference §5.2)
/// keeps kn inheriting (series rule, §5.5), in the CMAT and on existing
/// contacts (`contact property kn 1e6 inheritance on`); a `ball property`
/// change reaches existing contacts at once (PFC's endPropertyUpdated).
#[test]
fn per_property_inheritance_flag_and_immediate_update() {
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 2e6 inheritance on ks 1e5\n\
         ball create id 1 radius 0.1 position (0,0)\n\
         ball create id 2 radius 0.1 position (0.195,0)\n\
         ball property 'kn' 1e6 range id 1\n\
         ball property 'kn' 3e6 range id 2\n\
         model clean",
    );
    assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"kn\")"), 7.5e5) < 1e-14);
    assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"ks\")"), 1e5) < 1e-14);
    // Explicit value switches inheritance off; `inheritance on` brings it back.
    run(&s, "contact property kn 1e6");
    assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"kn\")"), 1e6) < 1e-14);
    run(&s, "contact property kn 1e6 inheritance on");
    assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"kn\")"), 7.5e5) < 1e-14);
    // A new surface value is seen immediately: 1e6·1e6/(2e6) = 5e5.
    run(&s, "ball property 'kn' 1e6 range id 2");
    assert!(rel(eval_f64(&s, "contact.list()[0].prop(\"kn\")"), 5e5) < 1e-14);
    // `inheritance on` after a non-inheritable property is refused.
    let e = s
        .command("contact cmat default model linear property rgap 0.1 inheritance on")
        .unwrap_err();
    assert_eq!(e.word, "inheritance");
    // Several timestep settings after one `timestep` word.
    run(
        &s,
        "model mechanical timestep automatic increment 1.2 safety-factor 0.5",
    );
    let w = s.world();
    assert_eq!(
        (
            w.timestep_settings().increment,
            w.timestep_settings().safety
        ),
        (1.2, 0.5)
    );
}
