//! `fracture ...` and `fragment ...` commands: the crack-tracking records
//! ([`crate::model::records::dfn`]) that FISH fills from bond-break events.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};
use crate::model::contact::ContactKind;

/// `fracture delete`: every fracture (the sets stay, empty).
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let n = host.world().dfns_mut().delete_fractures();
    Ok(if n == 0 {
        String::new()
    } else {
        format!("{n} fractures deleted")
    })
}

/// `fracture list`: sets and their fracture counts.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let d = w.dfns();
    let mut s = format!("{:>4} {:<24} {:>9}\n", "id", "set", "fractures");
    for set in &d.sets {
        s.push_str(&format!(
            "{:>4} {:<24} {:>9}\n",
            set.id,
            set.name,
            d.fractures_of(set.id).len()
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `fragment clear`: forgets the fragments and the registered contact types.
pub fn clear(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    host.world().dfns_mut().clear_fragments();
    Ok(String::new())
}

/// `fragment register type …`: contact types whose bonds join fragments.
pub fn register(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut kinds = Vec::new();
    while !cur.at_end() {
        let w = cur.name("a contact type")?;
        match ContactKind::parse(&w) {
            Some(k) => {
                if !kinds.contains(&k) {
                    kinds.push(k)
                }
            }
            None => {
                return Err(cur.err_word(w, "a contact type: ball-ball or ball-facet"));
            }
        }
    }
    if kinds.is_empty() {
        return Err(cur.err("a contact type: ball-ball or ball-facet"));
    }
    let mut w = host.world();
    let d = w.dfns_mut();
    for k in kinds {
        if !d.fragment_kinds.contains(&k) {
            d.fragment_kinds.push(k);
        }
    }
    Ok(String::new())
}

/// `fragment compute`: groups the balls by their bonds.
pub fn compute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let mut w = host.world();
    if w.dfns().fragment_kinds.is_empty() {
        return Err(cur.err_word(
            "compute",
            "a registered contact type first (fragment register ball-ball)",
        ));
    }
    let n = w.compute_fragments();
    Ok(format!("{n} fragments"))
}
