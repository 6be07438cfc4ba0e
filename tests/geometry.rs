//! Geometry sets (issue 14, deliverable 2): a DXF file written here —
//! a closed LWPOLYLINE grain with an arc, an open POLYLINE vessel and
//! entities to skip — imported with `geometry import`, made into walls
//! (`wall import`), clump templates (`clump template create … geometry`)
//! and ranges (`range geometry 's' count odd | gap g`), kept by save and
//! restore; and the bad input of the issue: a file that is not DXF, a DXF
//! without a polyline, an unknown set, a set without a closed outline.

mod common;
use common::{assert_close, assert_has, cmd, cmd_err, eval_f64, session, temp_dir};
use std::f64::consts::PI;
use std::fmt::Write;

/// A LWPOLYLINE entity through `pts`, each with its bulge.
fn lwpolyline(pts: &[(f64, f64, f64)], closed: bool) -> String {
    let mut s = format!(
        "0\nLWPOLYLINE\n8\ngrains\n90\n{}\n70\n{}\n",
        pts.len(),
        closed as i32
    );
    for (x, y, b) in pts {
        write!(s, "10\n{x}\n20\n{y}\n").unwrap();
        if *b != 0.0 {
            write!(s, "42\n{b}\n").unwrap();
        }
    }
    s
}

/// A POLYLINE entity with VERTEX entries.
fn polyline(pts: &[(f64, f64)], closed: bool) -> String {
    let mut s = format!("0\nPOLYLINE\n8\nvessel\n66\n1\n70\n{}\n", closed as i32);
    for (x, y) in pts {
        write!(s, "0\nVERTEX\n8\nvessel\n10\n{x}\n20\n{y}\n").unwrap();
    }
    s + "0\nSEQEND\n"
}

/// A DXF file of the given entities.
fn dxf(entities: &str) -> String {
    format!("0\nSECTION\n2\nENTITIES\n{entities}0\nENDSEC\n0\nEOF\n")
}

/// A stadium: the rectangle [-1, 1] × [-0.5, 0.5] with half discs of
/// radius 0.5 on its short sides, given as four vertices and two bulges.
fn stadium(cx: f64, cy: f64) -> String {
    lwpolyline(
        &[
            (cx - 1.0, cy - 0.5, 0.0),
            (cx + 1.0, cy - 0.5, 1.0),
            (cx + 1.0, cy + 0.5, 0.0),
            (cx - 1.0, cy + 0.5, 1.0),
        ],
        true,
    )
}

/// Stadium area: 2 × 1 plus a disc of radius 0.5.
const STADIUM_AREA: f64 = 2.0 + PI * 0.25;

fn inside_stadium(x: f64, y: f64, cx: f64, cy: f64) -> bool {
    let (dx, dy) = (x - cx, y - cy);
    let ex = (dx.abs() - 1.0).max(0.0);
    ex * ex + dy * dy <= 0.25
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The numbers in the `column`-th column of the rows of a listing whose
/// first column is `key`.
fn column(listing: &str, key: &str, column: usize) -> f64 {
    listing
        .lines()
        .find(|l| l.split_whitespace().next() == Some(key))
        .and_then(|l| l.split_whitespace().nth(column))
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no row '{key}' with column {column} in:\n{listing}"))
}

#[test]
fn a_dxf_grain_and_vessel_become_a_geometry_set_walls_a_template_and_a_range() {
    let dir = temp_dir("import");
    let vessel = polyline(&[(0.0, 10.0), (0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], false);
    let text =
        "0\nTEXT\n8\n0\n10\n0\n20\n0\n40\n1\n1\nlabel\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n";
    let f = write(
        &dir,
        "sample.dxf",
        &dxf(&format!("{}{vessel}{text}", stadium(5.0, 5.0))),
    );
    let s = session();
    cmd(&s, "model domain extent -1 11");
    let out = cmd(&s, &format!("geometry import '{f}'"));
    assert_has(
        &out,
        &["'sample'", "2 polylines (1 closed)", "skipped", "1 LINE"],
    );
    let list = cmd(&s, "geometry list");
    // Stadium perimeter 4 + π (its arcs in 5° chords: within 0.1 %).
    let len = column(&list, "sample", 4);
    assert_close("total length", len, 4.0 + PI + 30.0, 1e-3);

    // Walls: the closed stadium joins its ends; the vessel stays open.
    cmd(&s, "wall import geometry 'sample' name 'g'");
    let walls = cmd(&s, "wall list");
    // 2 straight edges + 2 arcs of 36 chords each = 74 facets.
    assert_eq!(column(&walls, "1", 2), 74.0, "{walls}");
    assert_eq!(column(&walls, "2", 2), 3.0, "{walls}");
    assert_has(&walls, &["g_1", "g_2"]);

    // A template from the set's one closed outline: its union fills the
    // outline (the bubble pack leaves only the corners of a smooth shape).
    let out = cmd(
        &s,
        "clump template create name 'grain' geometry 'sample' distance 150 ratio 0.2",
    );
    assert_has(&out, &["template 'grain'"]);
    let t = cmd(&s, "clump template list");
    let pebbles = column(&t, "grain", 1);
    let area = column(&t, "grain", 2);
    assert!(pebbles >= 10.0, "{t}");
    assert!(
        (STADIUM_AREA * 0.95..=STADIUM_AREA * 1.001).contains(&area),
        "template area {area} against the outline's {STADIUM_AREA}\n{t}"
    );

    // Ranges. In 'sample' a ray from inside the stadium crosses it once
    // and the vessel's right side once: `count 2` is inside the stadium.
    let g = write(&dir, "grain.dxf", &dxf(&stadium(5.0, 5.0)));
    cmd(&s, &format!("geometry import '{g}' set 'grain'"));
    cmd(&s, "ball generate number 400 radius 0.03 0.03 box 2 8 3 7");
    cmd(&s, "ball group 'in' range geometry 'grain' count odd");
    cmd(
        &s,
        "ball group 'two' slot 2 range geometry 'sample' count 2",
    );
    cmd(
        &s,
        "ball group 'near' slot 3 range geometry 'grain' gap 0.2",
    );
    let ids = |r: &str| -> std::collections::BTreeSet<u64> {
        cmd(&s, &format!("ball list range {r}"))
            .lines()
            .filter_map(|l| l.split_whitespace().next()?.parse().ok())
            .collect()
    };
    let (inside, two, near) = (
        ids("group 'in'"),
        ids("group 'two' slot 2"),
        ids("group 'near' slot 3"),
    );
    let n = eval_f64(&s, "ball.num()") as i64;
    let (mut n_in, mut n_near) = (0, 0);
    for k in 0..n {
        let id = eval_f64(&s, &format!("ball.list()[{k}].id")) as u64;
        let x = eval_f64(&s, &format!("ball.list()[{k}].pos_x"));
        let y = eval_f64(&s, &format!("ball.list()[{k}].pos_y"));
        let dx = ((x - 5.0).abs() - 1.0).max(0.0);
        let d = (dx * dx + (y - 5.0) * (y - 5.0)).sqrt() - 0.5;
        // The 5° chords sit up to 5e-4 inside the arcs: skip balls that close.
        if d.abs() < 1e-3 || (d.abs() - 0.2).abs() < 1e-3 {
            continue;
        }
        assert_eq!(
            inside.contains(&id),
            inside_stadium(x, y, 5.0, 5.0),
            "ball {id} at ({x}, {y})"
        );
        assert_eq!(
            two.contains(&id),
            d < 0.0,
            "count 2: ball {id} at ({x}, {y})"
        );
        assert_eq!(
            near.contains(&id),
            d.abs() <= 0.2,
            "gap: ball {id} at ({x}, {y})"
        );
        n_in += (d < 0.0) as usize;
        n_near += (d.abs() <= 0.2) as usize;
    }
    assert!(
        n_in > 30 && n_near > 30 && n_in < n as usize,
        "{n_in} inside, {n_near} near of {n}"
    );

    // Saved and restored with the model.
    let save = dir.join("g.p2sav");
    let before = cmd(&s, "geometry list");
    cmd(&s, &format!("model save '{}'", save.display()));
    cmd(&s, "model new");
    assert_has(&cmd(&s, "geometry list"), &["no geometry sets"]);
    cmd(&s, &format!("model restore '{}'", save.display()));
    assert_eq!(cmd(&s, "geometry list"), before);
    assert_eq!(ids("geometry 'grain'"), inside);
}

#[test]
fn several_outlines_give_one_template_each_and_typed_polygons_work_alike() {
    let dir = temp_dir("several");
    let f = write(
        &dir,
        "grains.dxf",
        &dxf(&format!("{}{}", stadium(0.0, 0.0), stadium(3.0, 0.0))),
    );
    let s = session();
    cmd(&s, "model domain extent -10 10");
    cmd(&s, &format!("geometry import '{f}' set 'q'"));
    let out = cmd(&s, "clump template create name 'quartz' geometry 'q'");
    assert_has(&out, &["'quartz_1'", "'quartz_2'"]);
    let t = cmd(&s, "clump template list");
    // The same shape, shifted: the same pebbles and area.
    assert_eq!(column(&t, "quartz_1", 1), column(&t, "quartz_2", 1));
    assert_close(
        "area",
        column(&t, "quartz_1", 2),
        column(&t, "quartz_2", 2),
        1e-9,
    );
    // A template from a polygon typed as a geometry set is the one made
    // from the same polygon given to the template directly.
    cmd(
        &s,
        "geometry polygon create by-positions (0,0) (2,0) (2,1) (0,1) set 'rect'",
    );
    cmd(&s, "clump template create name 'a' geometry 'rect'");
    cmd(
        &s,
        "clump template create name 'b' polygon (0,0) (2,0) (2,1) (0,1)",
    );
    let t = cmd(&s, "clump template list");
    assert_eq!(column(&t, "a", 1), column(&t, "b", 1));
    assert_eq!(column(&t, "a", 2), column(&t, "b", 2));
    // A clump from the geometry template: one rigid body of its area.
    cmd(
        &s,
        "clump replicate name 'quartz_1' position (0,5) density 2",
    );
    assert_close(
        "clump mass",
        eval_f64(&s, "clump.find(1).mass"),
        2.0 * column(&t, "quartz_1", 2),
        1e-5, // the listing's five digits
    );
    // An open edge is a range by its gap only; `count` crossings of it.
    cmd(
        &s,
        "geometry edge create by-positions (-5,-5) (5,-5) set 'line'",
    );
    cmd(&s, "ball create id 100 radius 0.1 position (0,-5.05)");
    cmd(&s, "ball create id 101 radius 0.1 position (0,-4)");
    assert_has(
        &cmd(&s, "ball list range geometry 'line' gap 0.1"),
        &["100"],
    );
    assert!(!cmd(&s, "ball list range geometry 'line' gap 0.1").contains("101"));
}

#[test]
fn bad_geometry_input_is_refused_and_changes_nothing() {
    let dir = temp_dir("bad");
    let s = session();
    cmd(&s, "model domain extent -10 10");
    cmd(
        &s,
        "geometry polygon create by-positions (0,0) (1,0) (1,1) set 'ok'",
    );
    let state = || {
        (
            cmd(&s, "geometry list"),
            cmd(&s, "clump template list"),
            eval_f64(&s, "wall.num()"),
        )
    };
    let before = state();
    // Not DXF.
    let f = write(&dir, "notes.dxf", "these are my notes\nnot a drawing\n");
    let e = cmd_err(&s, &format!("geometry import '{f}'"));
    assert_has(&e, &["geometry import", "not a readable DXF"]);
    // DXF without a polyline: says what it holds.
    let line = "0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n";
    let f = write(&dir, "line.dxf", &dxf(&(line.to_string() + line)));
    let e = cmd_err(&s, &format!("geometry import '{f}'"));
    assert_has(&e, &["no LWPOLYLINE or POLYLINE", "2 LINE"]);
    let e = cmd_err(&s, &format!("wall import filename '{f}'"));
    assert_has(&e, &["wall import", "no LWPOLYLINE"]);
    // A missing file.
    let e = cmd_err(&s, "geometry import 'no-such-file.dxf'");
    assert_has(&e, &["no-such-file.dxf", "cannot read"]);
    // Unknown sets, everywhere a set is named.
    for line in [
        "wall import geometry 'nope'",
        "clump template create name 't' geometry 'nope'",
        "ball generate number 5 radius 0.1 0.1 range geometry 'nope'",
        "geometry delete set 'nope'",
    ] {
        let e = cmd_err(&s, line);
        assert_has(
            &e,
            &["'nope'", "no geometry set of that name; there are: ok"],
        );
    }
    assert_eq!(state(), before);
    // A set without a closed outline cannot be bubble-packed.
    cmd(
        &s,
        "geometry edge create by-positions (0,0) (1,0) set 'open'",
    );
    let e = cmd_err(&s, "clump template create name 't' geometry 'open'");
    assert_has(&e, &["'open'", "no closed polyline"]);
    cmd(&s, "geometry delete set 'open'");
    // Too few vertices, and a self-intersecting outline.
    let e = cmd_err(&s, "geometry polygon create by-positions (0,0) (1,0)");
    assert_has(&e, &["by-positions", "at least 3 distinct vertices"]);
    cmd(
        &s,
        "geometry polygon create by-positions (0,0) (1,1) (1,0) (0,1) set 'bow'",
    );
    let e = cmd_err(&s, "clump template create name 't' geometry 'bow'");
    assert_has(&e, &["bow"]);
    cmd(&s, "geometry delete set 'bow'");
    // A template name in use: none of the set's templates is added.
    cmd(&s, "clump template create name 'dup' pebbles 1 1 (0,0)");
    let mid = state();
    let e = cmd_err(&s, "clump template create name 'dup' geometry 'ok'");
    assert_has(&e, &["'dup'", "exists"]);
    assert_eq!(state(), mid);
}
