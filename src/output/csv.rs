//! CSV output of histories (with a header) and tables.

use crate::measure::history::History;

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes histories as columns: step, time, [vs], then each history.
/// Histories sampled together have the same length; shorter ones leave blanks.
pub fn write_histories(path: &str, hs: &[&History], vs: Option<&History>) -> Result<(), String> {
    let mut s = String::from("step,time");
    if let Some(v) = vs {
        s.push(',');
        s.push_str(&quote(&v.name));
    }
    for h in hs {
        s.push(',');
        s.push_str(&quote(&h.name));
    }
    s.push('\n');
    let base = vs.or(hs.first().copied());
    let n = base.map(|h| h.values.len()).unwrap_or(0);
    for i in 0..n {
        let b = base.unwrap_or(hs[0]);
        s.push_str(&format!("{},{:e}", b.steps[i], b.times[i]));
        if let Some(v) = vs {
            s.push_str(&format!(",{:e}", v.values[i]));
        }
        for h in hs {
            match h.values.get(i) {
                Some(x) => s.push_str(&format!(",{x:e}")),
                None => s.push(','),
            }
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write the file: {e}"))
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
