//! CSV output of histories (with a header) and tables. New tables should
//! use [`write_table`] so quoting stays in one place.

use crate::model::records::history::History;

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes histories as columns: step, time, the `vs` history if given, then each history.
/// Rows are the steps sampled (by the `vs` history when given, else by any
/// history); a history with no sample at a step leaves a blank. With
/// `append`, rows are added to an existing file without a new header.
pub fn write_histories(
    path: &str,
    hs: &[&History],
    vs: Option<&History>,
    append: bool,
) -> Result<(), String> {
    let mut s = String::new();
    let existing = append && std::path::Path::new(path).exists();
    if !existing {
        s.push_str("step,time");
        if let Some(v) = vs {
            s.push(',');
            s.push_str(&quote(&v.name));
        }
        for h in hs {
            s.push(',');
            s.push_str(&quote(&h.name));
        }
        s.push('\n');
    }
    // The rows: (step, time) of the vs history, or the union over all.
    let mut rows: Vec<(u64, f64)> = match vs {
        Some(v) => v
            .steps
            .iter()
            .copied()
            .zip(v.times.iter().copied())
            .collect(),
        None => hs
            .iter()
            .flat_map(|h| h.steps.iter().copied().zip(h.times.iter().copied()))
            .collect(),
    };
    rows.sort_by_key(|r| r.0);
    rows.dedup_by_key(|r| r.0);
    // Each history's samples are in step order: walk them with a cursor.
    let mut cursors = vec![0usize; hs.len()];
    let mut vcur = 0usize;
    let value_at = |h: &History, c: &mut usize, step: u64| -> Option<f64> {
        while *c < h.steps.len() && h.steps[*c] < step {
            *c += 1;
        }
        (*c < h.steps.len() && h.steps[*c] == step).then(|| h.values[*c])
    };
    for (step, time) in rows {
        s.push_str(&format!("{step},{time:e}"));
        if let Some(v) = vs {
            match value_at(v, &mut vcur, step) {
                Some(x) => s.push_str(&format!(",{x:e}")),
                None => s.push(','),
            }
        }
        for (h, c) in hs.iter().zip(cursors.iter_mut()) {
            match value_at(h, c, step) {
                Some(x) => s.push_str(&format!(",{x:e}")),
                None => s.push(','),
            }
        }
        s.push('\n');
    }
    let res = if existing {
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .and_then(|mut f| f.write_all(s.as_bytes()))
    } else {
        std::fs::write(path, s)
    };
    res.map_err(|e| format!("cannot write the file: {e}"))
}

/// Writes a table with a header row.
pub fn write_table(
    path: &std::path::Path,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<(), String> {
    let mut s = header
        .iter()
        .map(|h| quote(h))
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.iter().map(|c| quote(c)).collect::<Vec<_>>().join(","));
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
