//! Contact fabric of a measurement circle (`fabric-xx`, `fabric-yy`,
//! `fabric-xy`, `anisotropy`, `anisotropy-direction`;
//! `src/model/records/measure.rs`) against closed forms: a chain of discs
//! at an angle (every normal parallel: a = 2, θₐ the chain's angle), a
//! square and a hexagonal lattice (a = 0, φ = I/2).

mod common;
use common::{assert_close, eval_f64, run, session};

/// Discs of radius 0.1 at `centres`, overlapping their neighbours by 1e-4,
/// fixed, one cycle so the contacts are active; a circle of radius 10 at
/// the origin.
fn scene(centres: &[(f64, f64)]) -> rpfc::script::Session {
    let s = session();
    let mut src = String::from(
        "model domain extent -20 20\n\
         contact cmat default model linear property kn 1e6\n",
    );
    for (k, (x, y)) in centres.iter().enumerate() {
        src.push_str(&format!(
            "ball create radius 0.1 position ({x:?},{y:?}) id {}\n",
            k + 1
        ));
    }
    src.push_str(
        "ball attribute density 1000\n\
         ball fix velocity spin\n\
         model mechanical timestep fix 1e-5\n\
         model cycle 1\n\
         measure create id 1 position (0,0) radius 10\n\
         let m = measure.find(1);\n",
    );
    run(&s, &src);
    s
}

const STEP: f64 = 0.2 - 1e-4;

#[test]
fn a_chain_is_fully_anisotropic_along_itself() {
    for deg in [0.0f64, 30.0, 90.0, 135.0] {
        let (c, si) = (deg.to_radians().cos(), deg.to_radians().sin());
        let centres: Vec<(f64, f64)> = (0..8)
            .map(|k| (k as f64 * STEP * c, k as f64 * STEP * si))
            .collect();
        let s = scene(&centres);
        assert_eq!(eval_f64(&s, "contact.list().len()"), 7.0);
        assert_close("anisotropy", eval_f64(&s, "m.anisotropy"), 2.0, 1e-12);
        let dir = eval_f64(&s, "m.anisotropy_direction");
        assert!(
            (dir - deg).abs() < 1e-9,
            "direction {dir} for a chain at {deg} degrees"
        );
        assert_close("fabric xx", eval_f64(&s, "m.fabric_xx"), c * c, 1e-12);
        let xy = eval_f64(&s, "m.fabric_xy");
        assert!((xy - c * si).abs() < 1e-12, "fabric xy {xy} at {deg}");
    }
}

#[test]
fn square_and_hexagonal_lattices_are_isotropic() {
    // 6 x 6 square lattice: as many horizontal as vertical contacts.
    let sq: Vec<(f64, f64)> = (0..36)
        .map(|k| ((k % 6) as f64 * STEP, (k / 6) as f64 * STEP))
        .collect();
    // A disc and its six hexagonal neighbours: 12 contacts, four along
    // each of 0, 60 and 120 degrees.
    let mut hex = vec![(0.0, 0.0)];
    for k in 0..6 {
        let a = (60.0 * k as f64).to_radians();
        hex.push((STEP * a.cos(), STEP * a.sin()));
    }
    for (name, c, n) in [("square", sq, 60.0), ("hexagonal", hex, 12.0)] {
        let s = scene(&c);
        assert_eq!(eval_f64(&s, "contact.list().len()"), n, "{name}");
        let a = eval_f64(&s, "m.anisotropy");
        assert!(a.abs() < 1e-9, "{name}: anisotropy {a}");
        assert_close(
            &format!("{name} fabric xx"),
            eval_f64(&s, "m.fabric_xx"),
            0.5,
            1e-9,
        );
        assert_close(
            &format!("{name} fabric yy"),
            eval_f64(&s, "m.fabric_yy"),
            0.5,
            1e-9,
        );
    }
}

#[test]
fn fabric_histories_and_an_empty_circle() {
    let s = scene(&[(0.0, 0.0), (STEP, 0.0)]);
    run(
        &s,
        "measure history name 'a' anisotropy id 1\n\
         measure history name 'fxx' fabric-xx id 1\n\
         measure create id 2 position (5,5) radius 1\n\
         let e = measure.find(2);\n\
         history interval 1\n\
         model cycle 3\n",
    );
    assert_eq!(eval_f64(&s, "e.anisotropy"), 0.0);
    assert_eq!(eval_f64(&s, "e.fabric_xx"), 0.0);
    assert_close(
        "history of the anisotropy",
        eval_f64(&s, "history.values(\"a\")[-1]"),
        2.0,
        1e-12,
    );
}
