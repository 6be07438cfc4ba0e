//! `measure ...` commands.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::records::history::HistSource;
use crate::model::records::measure::{Measure, QUANTITIES};

/// `measure create`.
pub fn create(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    create_or_modify(host, cur, true)
}

/// `measure modify`.
pub fn modify(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    create_or_modify(host, cur, false)
}

/// `measure create` (`create`) or `measure modify`.
fn create_or_modify(
    host: &mut dyn Host,
    cur: &mut Cursor,
    create: bool,
) -> Result<String, CmdError> {
    let (mut id, mut pos, mut radius) = (None, None, None);
    let (mut px, mut py) = (None, None);
    while let Some(k) = cur.keyword(&[
        "id",
        "position",
        "position-x",
        "position-y",
        "radius",
        "x",
        "y",
        "tolerance",
        "bins",
    ])? {
        match k {
            // PFC's numeric tolerance of its porosity estimate: rpfc
            // computes the areas exactly, so it changes nothing.
            "tolerance" => {
                cur.number("tolerance")?;
            }
            // PFC's size-distribution bins: not kept by rpfc's circles.
            "bins" => {
                cur.uint("bins")?;
                while cur.next_is_number() {
                    cur.number("bin bound")?;
                }
            }
            "id" => id = Some(cur.uint("id")?),
            "position" => pos = Some(cur.vector("position")?),
            "position-x" | "x" => px = Some(cur.number("position-x")?),
            "position-y" | "y" => py = Some(cur.number("position-y")?),
            _ => radius = Some(cur.nonneg("radius", true)?),
        }
    }
    cur.finish()?;
    let mut w = host.world();
    if create {
        let id = id.unwrap_or_else(|| w.measures().iter().map(|m| m.id).max().unwrap_or(0) + 1);
        if w.measures().iter().any(|m| m.id == id) {
            return Err(cur.err_word(id.to_string(), "a measurement circle with this id exists"));
        }
        let mut p = pos.unwrap_or(Vec2::ZERO);
        if let Some(x) = px {
            p.x = x;
        }
        if let Some(y) = py {
            p.y = y;
        }
        w.add_measure(Measure {
            id,
            pos: p,
            radius: radius.unwrap_or(1.0),
        })
        .map_err(|e| cur.err_word(id.to_string(), e.to_string()))?;
        Ok(format!("measure {id}"))
    } else {
        let Some(id) = id else {
            return Err(cur.err_word("", "missing value: expected 'id i' of the circle to modify"));
        };
        let Some(m) = w.measure_mut(id) else {
            return Err(cur.err_word(id.to_string(), "no measurement circle with this id"));
        };
        if let Some(p) = pos {
            m.pos = p;
        }
        if let Some(x) = px {
            m.pos.x = x;
        }
        if let Some(y) = py {
            m.pos.y = y;
        }
        if let Some(r) = radius {
            m.radius = r;
        }
        Ok(String::new())
    }
}

/// `measure delete`.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let id = if cur.try_keyword(&["id"]).is_some() {
        Some(cur.uint("id")?)
    } else {
        None
    };
    cur.finish()?;
    let mut w = host.world();
    if !w.delete_measures(id) {
        let id = id.unwrap_or_default();
        return Err(cur.err_word(id.to_string(), "no measurement circle with this id"));
    }
    Ok(String::new())
}

/// `measure list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let mut s = format!(
        "{:>4} {:>11} {:>11} {:>9} {:>9} {:>7} {:>12} {:>12} {:>12}\n",
        "id", "x", "y", "radius", "porosity", "coord", "sxx", "syy", "sxy"
    );
    for m in w.measures() {
        let st = m.stress(&w);
        s.push_str(&format!(
            "{:>4} {:>11.4e} {:>11.4e} {:>9.3e} {:>9.4} {:>7.3} {:>12.4e} {:>12.4e} {:>12.4e}\n",
            m.id,
            m.pos.x,
            m.pos.y,
            m.radius,
            m.porosity(&w),
            m.coordination(&w),
            st.xx,
            st.yy,
            st.xy
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `measure history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let q = cur.expect_keyword(QUANTITIES)?;
    cur.expect_keyword(&["id"])?;
    let id = cur.uint("measure id")?;
    cur.finish()?;
    let mut w = host.world();
    if !w.measures().iter().any(|m| m.id == id) {
        return Err(cur.err_word(id.to_string(), "no measurement circle with this id"));
    }
    let n = w
        .add_history(name, HistSource::Measure(id, q.to_string()))
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}
