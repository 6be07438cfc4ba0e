//! `geometry ...` commands: named sets of polylines from DXF files or typed
//! vertices, listed and deleted; walls (`wall import`), clump templates
//! (`clump template create … geometry`) and ranges (`range geometry`) are
//! made from them. The sets are [`crate::model::geometry`].
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};
use crate::model::geometry::{self, GeometrySet, Polyline};

/// The polylines of DXF file `path`, with a note of what was skipped.
pub fn read_dxf(path: &str) -> Result<(Vec<Polyline>, String), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let imp = geometry::dxf::read(&bytes, path)?;
    let note = if imp.skipped.is_empty() {
        String::new()
    } else {
        let s: Vec<String> = imp
            .skipped
            .iter()
            .map(|(n, c)| format!("{c} {n}"))
            .collect();
        format!("; skipped {}", s.join(", "))
    };
    Ok((imp.polylines, note))
}

/// The stem of a file name (`grains` for `data/grains.dxf`).
pub fn stem(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string())
}

/// What adding a set says.
fn added(set: &GeometrySet, replaced: bool) -> String {
    let closed = set.closed().count();
    format!(
        "geometry set '{}': {} polylines ({closed} closed), {} vertices{}",
        set.name,
        set.polylines.len(),
        set.polylines.iter().map(|p| p.points.len()).sum::<usize>(),
        if replaced {
            " (replaced the set of that name)"
        } else {
            ""
        }
    )
}

/// `geometry import 'f.dxf' [set 's']`.
pub fn import(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let file = cur.file_name("DXF file")?;
    let mut name = stem(&file);
    while let Some(k) = cur.keyword(&["set", "format"])? {
        match k {
            "set" => name = cur.name("geometry set name")?,
            _ => {
                let f = cur.name("format")?;
                if !f.eq_ignore_ascii_case("dxf") {
                    return Err(cur.err_word(f, "dxf (the one format geometry import reads)"));
                }
            }
        }
    }
    cur.finish()?;
    let (polylines, note) = read_dxf(&file).map_err(|e| cur.err_word(file.clone(), e))?;
    let set = GeometrySet {
        name,
        source: file,
        polylines,
    };
    let mut w = host.world();
    let replaced = w.geometry().get(&set.name).is_some();
    let msg = added(&set, replaced);
    w.add_geometry(set);
    Ok(format!("{msg}{note}"))
}

/// `geometry polygon create by-positions v1 v2 v3 … [set 's']` (closed) and
/// `geometry edge create by-positions v1 v2 … [set 's']` (open): adds a
/// polyline to set `s` (default 'default'), creating it.
fn create(host: &mut dyn Host, cur: &mut Cursor, closed: bool) -> Result<String, CmdError> {
    cur.expect_keyword(&["create"])?;
    let mut name = "default".to_string();
    let mut pts = Vec::new();
    while let Some(k) = cur.keyword(&["by-positions", "set"])? {
        match k {
            "set" => name = cur.name("geometry set name")?,
            _ => {
                while cur.next_is_value() {
                    pts.push(cur.vector("vertex")?);
                }
            }
        }
    }
    cur.finish()?;
    let p = geometry::polyline(pts, closed).map_err(|e| cur.err_word("by-positions", e))?;
    let mut w = host.world();
    let mut set = w.geometry().get(&name).cloned().unwrap_or(GeometrySet {
        name: name.clone(),
        source: "command".into(),
        polylines: Vec::new(),
    });
    set.polylines.push(p);
    let msg = added(&set, false);
    w.add_geometry(set);
    Ok(msg)
}

/// `geometry polygon create by-positions …`.
pub fn polygon(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    create(host, cur, true)
}

/// `geometry edge create by-positions …`.
pub fn edge(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    create(host, cur, false)
}

/// `geometry list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let sets = &w.geometry().sets;
    if sets.is_empty() {
        return Ok("geometry list: there are no geometry sets".into());
    }
    let mut s = format!(
        "{:<16} {:>9} {:>7} {:>9} {:>12}  {}\n",
        "set", "polylines", "closed", "vertices", "length", "source"
    );
    for g in sets {
        s.push_str(&format!(
            "{:<16} {:>9} {:>7} {:>9} {:>12.5e}  {}\n",
            g.name,
            g.polylines.len(),
            g.closed().count(),
            g.polylines.iter().map(|p| p.points.len()).sum::<usize>(),
            g.polylines.iter().map(|p| p.length()).sum::<f64>(),
            g.source
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `geometry delete [set 's']`: one set, or all.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = match cur.keyword(&["set"])? {
        Some(_) => Some(cur.name("geometry set name")?),
        None => None,
    };
    cur.finish()?;
    let mut w = host.world();
    match name {
        Some(n) => {
            if !w.remove_geometry(&n) {
                return Err(cur.err_word(n, unknown_set(&w.geometry().names())));
            }
            Ok(format!("geometry set '{n}' deleted"))
        }
        None => {
            let names = w.geometry().names();
            for n in &names {
                w.remove_geometry(n);
            }
            Ok(format!("{} geometry sets deleted", names.len()))
        }
    }
}

/// The message for a set name that names none.
pub fn unknown_set(names: &[String]) -> String {
    if names.is_empty() {
        "no geometry set of that name (there are none: use 'geometry import' first)".into()
    } else {
        format!(
            "no geometry set of that name; there are: {}",
            names.join(", ")
        )
    }
}
