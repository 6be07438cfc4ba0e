//! Walls: kinematic motion (velocity, spin about the centroid or a given
//! rotation centre) and the contact force they report (DESIGN §5).

mod common;
use common::{cmd, eval_f64, run, session, temp_dir};

/// A wall translates by v·t and spins about its centroid (or `rotation-center`)
/// by ω·t: the exact rigid motion, since each step applies a rotation by ω·Δt
/// about the centre and then the translation v·Δt (tolerance: rounding).
#[test]
fn wall_moves_rigidly() {
    let s = session();
    s.run_source(
        "model domain extent -10 10\n\
         wall create vertices -1 0 1 0 id 1\n\
         wall create vertices 2 0 4 0 id 2\n\
         wall attribute spin 0.5 range id 1\n\
         wall attribute spin 0.5 rotation-center (2,0) range id 2\n\
         wall create vertices -1 -3 1 -3 id 3\n\
         wall attribute velocity (0.2,-0.1) range id 3\n\
         model mechanical timestep fix 1e-3\n\
         model cycle 1000",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    let t = 1.0;
    let a: f64 = 0.5 * t;
    // Wall 1 about its centroid (0,0): end (1,0) goes to (cos a, sin a).
    let v = w.walls()[0].vertices[1];
    assert!(
        (v.x - a.cos()).abs() < 1e-9 && (v.y - a.sin()).abs() < 1e-9,
        "{v:?}"
    );
    // Wall 2 about (2,0): end (4,0) goes to (2 + 2cos a, 2 sin a).
    let v = w.walls()[1].vertices[1];
    assert!(
        (v.x - (2.0 + 2.0 * a.cos())).abs() < 1e-9 && (v.y - 2.0 * a.sin()).abs() < 1e-9,
        "{v:?}"
    );
    // Wall 3 translated by (0.2, -0.1)·t.
    let v = w.walls()[2].vertices[0];
    assert!(
        (v.x + 0.8).abs() < 1e-9 && (v.y + 3.1).abs() < 1e-9,
        "{v:?}"
    );
    assert!((w.walls()[2].disp.x - 0.2).abs() < 1e-9);
    assert!((w.walls()[0].rotation - a).abs() < 1e-12);
}

/// The force a wall reports is the force the balls exert on it: for a disc
/// held pressed into a wall by δ, kn·δ along the wall normal, equal and
/// opposite to the contact force on the disc (Newton's third law).
#[test]
fn wall_reports_contact_force() {
    let s = session();
    s.run_source(
        "model domain extent -1 1\n\
         contact cmat default model linear property kn 2e5\n\
         wall create vertices -0.5 0 0.5 0 id 1\n\
         ball create id 1 radius 0.1 position (0.2, 0.099)\n\
         ball attribute density 1000\n\
         ball fix velocity spin\n\
         model cycle 3",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    let f = w.walls()[0].force_contact;
    let expect = 2e5 * 0.001;
    assert!(f.x.abs() < 1e-9 && (f.y + expect).abs() < 1e-6, "{f:?}");
    let fb = w.balls().force_contact[0];
    assert!((fb.x + f.x).abs() < 1e-12 && (fb.y + f.y).abs() < 1e-12);
    // The moment about the wall centroid (0,0): r × F with r = (0.2, ~0).
    assert!((w.walls()[0].moment_contact - 0.2 * f.y).abs() < 1e-6);
}

/// A contact per facet a disc is near, at the facet's closest point (ends
/// included): a disc over one facet of an L-shaped wall touches that facet;
/// a disc beyond the wall's open end touches the end point.
#[test]
fn one_contact_per_facet_at_closest_point() {
    let s = session();
    s.run_source(
        "model domain extent -2 2\n\
         contact cmat default model linear property kn 1e5\n\
         wall create vertices -1 1 -1 0 1 0 id 1\n\
         ball create id 1 radius 0.1 position (-0.5, 0.095)\n\
         ball create id 2 radius 0.1 position (1.06, 0.06)\n\
         ball attribute density 1000\n\
         ball fix velocity spin\n\
         model cycle 1",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    let facet: Vec<_> = w
        .contacts()
        .list
        .iter()
        .filter(|c| c.kind == rpfc::model::contact::ContactKind::BallFacet)
        .collect();
    assert_eq!(facet.len(), 2, "one contact per ball with the one wall");
    let c1 = facet.iter().find(|c| c.e1 == 0).unwrap();
    assert!((c1.gap + 0.005).abs() < 1e-12 && c1.facet == 1);
    assert!((c1.normal.y + 1.0).abs() < 1e-12);
    let c2 = facet.iter().find(|c| c.e1 == 1).unwrap();
    // Distance to the end point (1,0): sqrt(0.06² + 0.06²).
    let d = (0.06f64 * 0.06 * 2.0).sqrt();
    assert!((c2.gap - (d - 0.1)).abs() < 1e-12, "gap {}", c2.gap);
    assert!(c2.active);
}

/// A disc pressed into the inside corner of one L-shaped wall touches both
/// facets (PFC's ball–facet contacts), and the wall carries the sum. At a
/// convex vertex shared by two facets it has one contact, not two: the
/// vertex belongs to the facet that starts there.
#[test]
fn inside_corners_touch_both_facets_and_vertices_count_once() {
    let s = session();
    s.run_source(
        "model domain extent -2 2\n\
         contact cmat default model linear property kn 1e5\n\
         wall create vertices 0 1 0 0 1 0 id 1\n\
         ball create id 1 radius 0.1 position (0.09, 0.09)\n\
         wall create vertices -1.5 -1 -1 -1.5 -0.5 -1 id 2\n\
         ball create id 2 radius 0.1 position (-1, -1.59)\n\
         ball attribute density 1000\n\
         ball fix velocity spin\n\
         model cycle 1",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    let active = |ball: u32, wall: u32| -> Vec<rpfc::model::contact::Contact> {
        w.contacts()
            .list
            .iter()
            .filter(|c| c.e1 == ball && c.e2 == wall && c.active)
            .copied()
            .collect()
    };
    let corner = active(0, 0);
    assert_eq!(corner.len(), 2, "both facets of the corner touch the disc");
    // Overlap 0.01 against each facet: kn * 0.01 each, along -x and -y.
    let f = w.walls()[0].force_contact;
    assert!(
        (f.x + 1e3).abs() < 1e-6 && (f.y + 1e3).abs() < 1e-6,
        "{f:?}"
    );
    // The disc under the convex vertex (-1,-1.5) of wall 2: overlap 0.01.
    let vertex = active(1, 1);
    assert_eq!(vertex.len(), 1, "one contact at a shared vertex");
    let f = w.walls()[1].force_contact;
    assert!((f.length() - 1e3).abs() < 1e-6, "{f:?}");
}

/// Discs settled under gravity in a `one-wall` box (one closed wall of four
/// facets) rest on it with their whole weight and stay inside.
#[test]
fn a_one_wall_box_holds_its_pile() {
    let s = session();
    s.run_source(
        "model domain extent -1.5e-2 1.5e-2 condition destroy\n\
         model random 10001\n\
         wall generate box -1.0e-2 1.0e-2 one-wall\n\
         ball generate number 120 radius 0.4e-3 0.6e-3 box -1.0e-2 1.0e-2\n\
         ball attribute density 2500.0\n\
         contact cmat default model linear property kn 1e6 dp_nratio 0.2\n\
         model gravity 9.81\n\
         model solve ratio-average 1e-5",
        "t",
        false,
    )
    .unwrap();
    let w = s.world();
    assert_eq!(w.balls().len(), 120, "no disc left the box");
    let weight: f64 = (0..w.balls().len()).map(|i| w.balls().mass(i) * 9.81).sum();
    let fy = w.walls()[0].force_contact.y;
    assert!(
        (fy + weight).abs() < 1e-3 * weight,
        "floor {fy} vs weight {weight}"
    );
    for p in &w.balls().pos {
        assert!(
            p.x.abs() < 1.0e-2 && p.y.abs() < 1.0e-2,
            "{p:?} outside the box"
        );
    }
}

/// Walls have groups in slots (`wall group 'rough' slot 2`) that ranges and
/// CMAT entries test: the contacts of the wall in the group get the
/// entry's model properties, the other wall's the default's; the slot
/// must match where one is named; saved with the model.
#[test]
fn wall_groups_in_slots_select_cmat_entries() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2\n\
         contact cmat default model linear property kn 1e6 ks 1e6 fric 0.1\n\
         wall create vertices -1 0 0 0 id 1\n\
         wall create vertices 0 0 1 0 id 2\n\
         wall group 'rough' slot 2 range id 1\n\
         wall group 'plain' range id 2\n\
         contact cmat add model linear property kn 1e6 ks 1e6 fric 0.9 range group 'rough' slot 2\n\
         ball create radius 0.1 position (-0.5,0.099)\n\
         ball create radius 0.1 position (0.5,0.099)\n\
         ball attribute density 1000\n\
         model cycle 1\n",
    );
    let fric = |wall: u64| {
        eval_f64(
            &s,
            &format!("contact.list().filter(|c| c.id2 == {wall})[0].prop(\"fric\")"),
        )
    };
    assert_eq!((fric(1), fric(2)), (0.9, 0.1));
    // Walls a range selects: the rows of `wall list` after its header.
    let n = |r: &str| {
        cmd(&s, &format!("wall list range {r}"))
            .lines()
            .skip(1)
            .count()
    };
    assert_eq!(n("group 'rough'"), 1);
    assert_eq!(n("group 'rough' slot 2"), 1);
    assert_eq!(n("group 'rough' slot Default"), 0);
    assert_eq!(n("group 'plain' slot Default"), 1);
    let dir = temp_dir("wall-slots");
    let p = dir.join("w.p2sav");
    cmd(&s, &format!("model save '{}'", p.display()));
    cmd(&s, "model new");
    cmd(&s, &format!("model restore '{}'", p.display()));
    assert_eq!(n("group 'rough' slot 2"), 1);
}

/// With energies tracked, a cycle command warns once when local damping
/// dissipates more than a tenth of the work moving walls do (issue:
/// experiments, pitfalls): a wall pushing into damped balls (damp 0.7)
/// warns, with the share; the same scene with damp 0 does not.
#[test]
fn local_damping_taking_the_wall_work_warns_once() {
    let warned = |damp: f64| {
        let s = session();
        run(
            &s,
            &format!(
                "model domain extent -1 1\n\
                 wall generate box -0.5 0.5 -0.5 0.5\n\
                 ball generate number 150 radius 0.02 0.03 box -0.45 0.45 -0.45 0.45\n\
                 ball attribute density 2000 damp {damp}\n\
                 contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
                 model cycle 2000\n\
                 model energy mechanical on\n\
                 wall attribute velocity-y -0.05 range id 3\n\
                 model cycle 1000\n\
                 model cycle 1000\n"
            ),
        );
        let share = eval_f64(
            &s,
            "mech.energy(\"local-damping\") / mech.energy(\"boundary\")",
        );
        let w = s.world();
        let found: Vec<String> = w
            .warnings()
            .iter()
            .filter(|m| m.contains("local damping dissipated"))
            .cloned()
            .collect();
        (found, share)
    };
    let (found, share) = warned(0.7);
    assert!(share > 0.1, "damping share {share}");
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].contains("damp 0") && found[0].contains('%'),
        "{}",
        found[0]
    );
    let (found, share) = warned(0.0);
    assert_eq!(share, 0.0);
    assert!(found.is_empty(), "{found:?}");
}
