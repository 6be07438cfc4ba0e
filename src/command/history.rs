//! `history ...` commands (interval, export, list, delete, purge).
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};
use crate::model::records::history::History;
use crate::model::World;

/// Reads an optional `name 's'` before a history quantity.
pub fn opt_name(cur: &mut Cursor) -> Result<Option<String>, CmdError> {
    if cur.try_keyword(&["name", "id"]).is_some() {
        Ok(Some(cur.name("history name")?))
    } else {
        Ok(None)
    }
}

/// `history interval`.
pub fn interval(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let i = cur.uint("interval")?;
    cur.finish()?;
    if i == 0 {
        return Err(cur.err_word(t, "the interval must be at least 1"));
    }
    host.world().set_history_interval(i);
    Ok(String::new())
}

/// `history export`.
pub fn export(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut names = Vec::new();
    let mut vs = None;
    let mut file = None;
    let mut table = None;
    let mut append = false;
    while !cur.at_end() {
        match cur.try_keyword(&["vs", "file", "table", "truncate", "append"]) {
            Some("vs") => vs = Some(cur.name("history name")?),
            Some("file") => file = Some(cur.file_name("file name")?),
            Some("table") => table = Some(cur.name("table name")?),
            Some("append") => append = true,
            Some(_) => append = false,
            None => names.push(cur.name("history name")?),
        }
    }
    if let Some(t) = table {
        // FISH's `history export 1 vs 2 table 1`: one history into a table,
        // against another history or against time.
        let pts = {
            let w = host.world();
            let n = names.first().cloned().unwrap_or_default();
            if names.len() != 1 {
                return Err(cur.err_word(n, "export to a table takes one history (and vs another)"));
            }
            let h = find_history(&w, cur, &n)?;
            let xs: Vec<f64> = match &vs {
                Some(v) => find_history(&w, cur, v)?.values.clone(),
                None => h.times.clone(),
            };
            xs.into_iter()
                .zip(h.values.iter().copied())
                .collect::<Vec<_>>()
        };
        let n = pts.len();
        host.set_table(&t, pts)
            .map_err(|e| cur.err_word(t.clone(), e))?;
        return Ok(format!("table '{t}': {n} points"));
    }
    let Some(file) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.csv' or table NAME"));
    };
    let w = host.world();
    if names.is_empty() {
        names = w.histories().list.iter().map(|h| h.name.clone()).collect();
    }
    let find = |n: &String| find_history(&w, cur, n);
    let hs: Vec<&History> = names.iter().map(find).collect::<Result<_, _>>()?;
    let vsh = vs.as_ref().map(find).transpose()?;
    let path =
        crate::platform::output_file(&if std::path::Path::new(&file).extension().is_none() {
            format!("{file}.csv")
        } else {
            file.clone()
        });
    crate::output::csv::write_histories(&path, &hs, vsh, append)
        .map_err(|e| cur.err_word(path.clone(), e))?;
    Ok(format!("wrote {path}"))
}

/// The history named `n`, or an error listing the histories there are.
pub fn find_history<'w>(w: &'w World, cur: &Cursor, n: &str) -> Result<&'w History, CmdError> {
    let h = w.histories();
    h.find(n).map(|i| &h.list[i]).ok_or_else(|| {
        let all: Vec<&str> = h.list.iter().map(|h| h.name.as_str()).collect();
        cur.err_word(
            n.to_string(),
            format!("no history of this name (histories: {})", all.join(", ")),
        )
    })
}

/// `history list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let mut s = format!("interval {}\n", w.histories().interval);
    for h in &w.histories().list {
        s.push_str(&format!(
            "'{}': {:?}, {} samples\n",
            h.name,
            h.source,
            h.values.len()
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `history delete`.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut names = Vec::new();
    while !cur.at_end() {
        names.push(cur.name("history name")?);
    }
    host.world()
        .delete_histories(&names)
        .map_err(|n| cur.err_word(n, "no history of this name"))?;
    Ok(String::new())
}

/// `history purge`.
pub fn purge(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    host.world().purge_histories();
    Ok(String::new())
}
