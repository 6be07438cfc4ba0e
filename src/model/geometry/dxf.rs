//! DXF import through the `dxf` crate: LWPOLYLINE and POLYLINE entities of
//! the drawing's ENTITIES section become [`Polyline`]s in the xy-plane
//! (z dropped); arc segments (a vertex's bulge) are split into chords of
//! at most 5°. Other entities are counted and skipped, so a drawing of a
//! micrograph with text and hatching still gives its outlines.
//!
//! A new entity type is a case of the match in [`read`].

use super::{bulge_arc, polyline, Polyline};
use crate::math::Vec2;
use dxf::entities::EntityType;

/// Largest angle an arc chord spans.
const ARC_STEP: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// What a DXF file gave.
#[derive(Debug, Default)]
pub struct Import {
    /// Its polylines, in file order.
    pub polylines: Vec<Polyline>,
    /// Entities of other types, by type name, with their number.
    pub skipped: Vec<(String, usize)>,
}

/// Vertices of a polyline with bulges: each vertex's bulge shapes the edge
/// to the next (the closing edge too when `closed`).
fn with_arcs(v: &[(Vec2, f64)], closed: bool) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(v.len());
    let Some(first) = v.first() else {
        return out;
    };
    out.push(first.0);
    let n = v.len();
    let m = if closed { n } else { n - 1 };
    for k in 0..m {
        let (a, bulge) = v[k];
        let b = v[(k + 1) % n].0;
        let mut arc = bulge_arc(a, b, bulge, ARC_STEP);
        if closed && k == n - 1 {
            arc.pop(); // the first vertex again
        }
        out.extend(arc);
    }
    out
}

/// Reads the polylines of the DXF text in `bytes` (`what` names it in
/// errors). A file that is not DXF is an error; one without polylines is
/// an error naming what it holds.
pub fn read(bytes: &[u8], what: &str) -> Result<Import, String> {
    let drawing = dxf::Drawing::load(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("'{what}' is not a readable DXF file ({e})"))?;
    let mut imp = Import::default();
    let mut skip = |name: &str| match imp.skipped.iter_mut().find(|(n, _)| n == name) {
        Some((_, c)) => *c += 1,
        None => imp.skipped.push((name.to_string(), 1)),
    };
    let mut lines = Vec::new();
    for e in drawing.entities() {
        match &e.specific {
            EntityType::LwPolyline(l) => {
                let v: Vec<(Vec2, f64)> = l
                    .vertices
                    .iter()
                    .map(|p| (Vec2::new(p.x, p.y), p.bulge))
                    .collect();
                lines.push((with_arcs(&v, l.is_closed()), l.is_closed()));
            }
            EntityType::Polyline(p) if !p.is_polyface_mesh() && !p.is_3d_polygon_mesh() => {
                let v: Vec<(Vec2, f64)> = p
                    .vertices()
                    .map(|q| (Vec2::new(q.location.x, q.location.y), q.bulge))
                    .collect();
                lines.push((with_arcs(&v, p.is_closed()), p.is_closed()));
            }
            other => skip(entity_name(other)),
        }
    }
    for (k, (pts, closed)) in lines.into_iter().enumerate() {
        let p = polyline(pts, closed).map_err(|e| format!("'{what}': polyline {}: {e}", k + 1))?;
        imp.polylines.push(p);
    }
    if imp.polylines.is_empty() {
        let held = if imp.skipped.is_empty() {
            "no entities".to_string()
        } else {
            imp.skipped
                .iter()
                .map(|(n, c)| format!("{c} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        return Err(format!(
            "'{what}' has no LWPOLYLINE or POLYLINE entity (it holds {held})"
        ));
    }
    Ok(imp)
}

/// The DXF type name of an entity, for the skipped list.
fn entity_name(e: &EntityType) -> &'static str {
    match e {
        EntityType::Line(_) => "LINE",
        EntityType::Circle(_) => "CIRCLE",
        EntityType::Arc(_) => "ARC",
        EntityType::Text(_) | EntityType::MText(_) => "TEXT",
        EntityType::Spline(_) => "SPLINE",
        EntityType::Insert(_) => "INSERT",
        EntityType::Polyline(_) => "POLYLINE (mesh)",
        _ => "other",
    }
}

#[cfg(test)]
mod tests {
    use super::read;

    #[test]
    fn closed_lwpolyline_with_a_bulge_and_an_open_polyline() {
        let s = "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n4\n70\n1\n10\n0\n20\n0\n10\n2\n20\n0\n42\n1\n10\n2\n20\n2\n10\n0\n20\n2\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n0\nPOLYLINE\n8\n0\n66\n1\n70\n0\n0\nVERTEX\n8\n0\n10\n5\n20\n5\n0\nVERTEX\n8\n0\n10\n6\n20\n5\n0\nSEQEND\n0\nENDSEC\n0\nEOF\n";
        let imp = read(s.as_bytes(), "t.dxf").unwrap();
        assert_eq!(imp.polylines.len(), 2);
        let sq = &imp.polylines[0];
        assert!(sq.closed);
        // A counter-clockwise half circle bulges the right edge out to x = 3.
        let xmax = sq.points.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        assert!((xmax - 3.0).abs() < 1e-3, "{xmax}");
        assert!(!imp.polylines[1].closed);
        assert_eq!(imp.skipped, vec![("LINE".to_string(), 1)]);
        assert!(read(b"hello\nworld\n", "x.dxf")
            .unwrap_err()
            .contains("not a readable DXF"));
        let only_line = "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n0\nENDSEC\n0\nEOF\n";
        let e = read(only_line.as_bytes(), "l.dxf").unwrap_err();
        assert!(e.contains("no LWPOLYLINE") && e.contains("1 LINE"), "{e}");
    }
}
