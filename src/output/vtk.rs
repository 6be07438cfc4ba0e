//! VTK export for ParaView: `model export vtk 'dir'` writes, per call, three
//! XML PolyData files (`balls_<step>.vtp`: points with radius, velocity,
//! displacement, spin, rotation, group index; `contacts_<step>.vtp`: segments
//! between the centres of active contacts with force and normal force;
//! `walls_<step>.vtp`: wall facets) and keeps `rpfc.pvd`, a collection of
//! all exports by model time, so a run can be animated. In ParaView show
//! balls with a Glyph filter (2D disc or sphere, scale by `radius`).
//! ASCII data keeps the files readable and dependency-free; add a field by
//! writing another `DataArray` in [`write_balls`].

use crate::math::Vec2;
use crate::model::contact::ContactKind;
use crate::model::World;
use std::fmt::Write as _;
use std::path::Path;

fn data_array(out: &mut String, name: &str, comps: usize, vals: impl Iterator<Item = f64>) {
    let _ = write!(out, "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"ascii\">\n          ");
    for v in vals {
        let _ = write!(out, "{v:e} ");
    }
    out.push_str("\n        </DataArray>\n");
}

fn points(out: &mut String, pts: &[Vec2]) {
    out.push_str("      <Points>\n");
    data_array(out, "Points", 3, pts.iter().flat_map(|p| [p.x, p.y, 0.0]));
    out.push_str("      </Points>\n");
}

fn header(n_points: usize, n_verts: usize, n_lines: usize) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n_points}\" NumberOfVerts=\"{n_verts}\" NumberOfLines=\"{n_lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    )
}

const FOOTER: &str = "    </Piece>\n  </PolyData>\n</VTKFile>\n";

fn cells(out: &mut String, tag: &str, conn: &[usize], offsets: &[usize]) {
    let _ = writeln!(out, "      <{tag}>");
    let _ = write!(
        out,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n          "
    );
    for c in conn {
        let _ = write!(out, "{c} ");
    }
    out.push_str("\n        </DataArray>\n");
    let _ = write!(
        out,
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n          "
    );
    for o in offsets {
        let _ = write!(out, "{o} ");
    }
    out.push_str("\n        </DataArray>\n");
    let _ = writeln!(out, "      </{tag}>");
}

/// The balls (and the clumps' pebbles) as a point set with their fields.
pub fn write_balls(w: &World) -> String {
    let b = &w.balls();
    let n = b.len();
    let mut s = header(n, n, 0);
    points(&mut s, &b.pos);
    let mut groups: Vec<&str> = (0..n).map(|i| b.group_name(i)).collect();
    groups.sort();
    groups.dedup();
    s.push_str("      <PointData Scalars=\"radius\">\n");
    data_array(&mut s, "radius", 1, b.radius.iter().copied());
    data_array(&mut s, "id", 1, b.id.iter().map(|&i| i as f64));
    data_array(
        &mut s,
        "velocity",
        3,
        b.vel.iter().flat_map(|v| [v.x, v.y, 0.0]),
    );
    data_array(
        &mut s,
        "displacement",
        3,
        b.disp.iter().flat_map(|v| [v.x, v.y, 0.0]),
    );
    // The clump a point is a pebble of (its id; 0 for a free ball), to
    // colour or threshold the clumps by in ParaView.
    let cl = w.clumps();
    data_array(
        &mut s,
        "clump",
        1,
        (0..n).map(|i| cl.owner_of(i).map_or(0.0, |k| cl.id[k] as f64)),
    );
    data_array(&mut s, "spin", 1, b.spin.iter().copied());
    data_array(&mut s, "rotation", 1, b.rotation.iter().copied());
    data_array(
        &mut s,
        "group",
        1,
        (0..n).map(|i| {
            groups
                .iter()
                .position(|g| *g == b.group_name(i))
                .unwrap_or(0) as f64
        }),
    );
    s.push_str("      </PointData>\n");
    let conn: Vec<usize> = (0..n).collect();
    let offs: Vec<usize> = (1..=n).collect();
    cells(&mut s, "Verts", &conn, &offs);
    s.push_str(FOOTER);
    s
}

/// Active contacts as segments between the centres (ball to contact point
/// for a facet), with the force on end 2 and the normal force.
pub fn write_contacts(w: &World) -> String {
    let mut pts = Vec::new();
    let mut force = Vec::new();
    let mut fnorm = Vec::new();
    for c in w.contacts().list.iter().filter(|c| c.active) {
        let p1 = w.balls().pos[c.e1 as usize];
        let p2 = match c.kind {
            ContactKind::BallBall => {
                p1 + c.normal
                    * (w.balls().radius[c.e1 as usize] + w.balls().radius[c.e2 as usize] + c.gap)
            }
            ContactKind::BallFacet => w.contact_point(c),
        };
        pts.push(p1);
        pts.push(p2);
        force.push(c.force());
        fnorm.push(c.fn_);
    }
    let nl = force.len();
    let mut s = header(pts.len(), 0, nl);
    points(&mut s, &pts);
    s.push_str("      <CellData Scalars=\"force_normal\">\n");
    data_array(&mut s, "force_normal", 1, fnorm.iter().copied());
    data_array(
        &mut s,
        "force",
        3,
        force.iter().flat_map(|f| [f.x, f.y, 0.0]),
    );
    s.push_str("      </CellData>\n");
    let conn: Vec<usize> = (0..2 * nl).collect();
    let offs: Vec<usize> = (1..=nl).map(|k| 2 * k).collect();
    cells(&mut s, "Lines", &conn, &offs);
    s.push_str(FOOTER);
    s
}

/// Walls as polylines.
pub fn write_walls(w: &World) -> String {
    let mut pts = Vec::new();
    let mut conn = Vec::new();
    let mut offs = Vec::new();
    for wl in w.walls() {
        for v in &wl.vertices {
            conn.push(pts.len());
            pts.push(*v);
        }
        offs.push(conn.len());
    }
    let mut s = header(pts.len(), 0, w.walls().len());
    points(&mut s, &pts);
    s.push_str("      <CellData>\n");
    data_array(&mut s, "id", 1, w.walls().iter().map(|wl| wl.id as f64));
    data_array(
        &mut s,
        "force_contact",
        3,
        w.walls()
            .iter()
            .flat_map(|wl| [wl.force_contact.x, wl.force_contact.y, 0.0]),
    );
    s.push_str("      </CellData>\n");
    cells(&mut s, "Lines", &conn, &offs);
    s.push_str(FOOTER);
    s
}

/// Writes one export into `dir` (created if needed) and updates `rpfc.pvd`;
/// files are numbered by `index`, or by the model step when `None`.
/// Returns the names of the files written.
pub fn export(w: &World, dir: &str, index: Option<u64>) -> Result<Vec<String>, String> {
    if w.balls().is_empty() && w.walls().is_empty() {
        return Err("nothing to export: the model has no balls and no walls".into());
    }
    let d = Path::new(dir);
    std::fs::create_dir_all(d).map_err(|e| format!("cannot create the folder {dir}: {e}"))?;
    let step = index.unwrap_or(w.step());
    let parts = [
        ("balls", write_balls(w)),
        ("contacts", write_contacts(w)),
        ("walls", write_walls(w)),
    ];
    let mut names = Vec::new();
    for (name, text) in &parts {
        let f = format!("{name}_{step:08}.vtp");
        std::fs::write(d.join(&f), text)
            .map_err(|e| format!("cannot write {}: {e}", d.join(&f).display()))?;
        names.push(f);
    }
    // The collection: keep earlier entries (our own one-line-per-dataset format).
    let pvd = d.join("rpfc.pvd");
    let mut entries: Vec<String> = std::fs::read_to_string(&pvd)
        .map(|t| {
            t.lines()
                .filter(|l| l.trim_start().starts_with("<DataSet"))
                .map(|l| l.trim().to_string())
                .collect()
        })
        .unwrap_or_default();
    entries.retain(|l| !names.iter().any(|n| l.contains(&format!("file=\"{n}\""))));
    for (k, n) in names.iter().enumerate() {
        entries.push(format!(
            "<DataSet timestep=\"{:e}\" part=\"{k}\" file=\"{n}\"/>",
            w.time()
        ));
    }
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for e in &entries {
        let _ = writeln!(s, "    {e}");
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    std::fs::write(&pvd, s).map_err(|e| format!("cannot write {}: {e}", pvd.display()))?;
    names.push("rpfc.pvd".into());
    Ok(names)
}
