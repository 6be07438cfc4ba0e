//! `wall ...` commands.
//!
//! A new `wall` sub-command: add its word to `SUBS`, a match arm that
//! parses the whole line before touching the model, and a row in
//! `help::HELP`.

use super::range::{parse_optional_for, Target};
use super::{sub, CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::measure::history::{HistSource, WALL_QUANTITIES};
use crate::model::range::Range;
use crate::model::wall::Wall;
use crate::model::World;

/// Sub-commands (the executor and [`super::canonical`] match against these).
pub const SUBS: &[&str] = &[
    "generate",
    "create",
    "attribute",
    "initialize",
    "property",
    "delete",
    "list",
    "history",
];

/// Runs a `wall` command.
pub fn run(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let s = sub(cur, SUBS)?;
    match s {
        "generate" => generate(host, cur),
        "create" => create(host, cur),
        "attribute" | "initialize" => attribute(host, cur),
        "property" => {
            let pairs = super::ball::surface_props(cur)?;
            let r = parse_optional_for(cur, Target::Wall)?;
            cur.finish()?;
            let mut w = host.world();
            let sel = selected(&w, &r);
            for k in sel {
                for (n, v) in &pairs {
                    w.walls[k].props.insert(n.clone(), *v);
                }
            }
            // A refused inherited value is reported when cycling starts.
            let _ = w.update_inheritance();
            Ok(String::new())
        }
        "delete" => {
            cur.try_keyword(&["walls"]);
            let r = parse_optional_for(cur, Target::Wall)?;
            cur.finish()?;
            let mut w = host.world();
            let kill: Vec<bool> = (0..w.walls.len()).map(|k| r.matches_wall(&w, k)).collect();
            let n = kill.iter().filter(|&&k| k).count();
            w.delete_walls(&kill);
            Ok(format!("{n} walls deleted"))
        }
        "list" => {
            let r = parse_optional_for(cur, Target::Wall)?;
            cur.finish()?;
            let w = host.world();
            let mut s = format!(
                "{:>5} {:<18} {:>7} {:>13} {:>13} {:>13} {:>13}\n",
                "id", "name", "facets", "x", "y", "fx", "fy"
            );
            for k in selected(&w, &r) {
                let wl = &w.walls[k];
                let c = wl.centroid();
                s.push_str(&format!(
                    "{:>5} {:<18} {:>7} {:>13.6e} {:>13.6e} {:>13.5e} {:>13.5e}\n",
                    wl.id,
                    wl.name,
                    wl.facets(),
                    c.x,
                    c.y,
                    wl.force_contact.x,
                    wl.force_contact.y
                ));
            }
            Ok(s.trim_end().to_string())
        }
        "history" => {
            let name = super::history::opt_name(cur)?;
            let q = cur.expect_keyword(WALL_QUANTITIES)?;
            let id = match cur.expect_keyword(&["id", "name"])? {
                "id" => cur.uint("wall id")?,
                _ => {
                    let n = cur.name("wall name")?;
                    let w = host.world();
                    match w.walls.iter().find(|wl| wl.name == n) {
                        Some(wl) => wl.id,
                        None => return Err(cur.err_word(n, "no wall with this name")),
                    }
                }
            };
            cur.finish()?;
            let mut w = host.world();
            if !w.walls.iter().any(|wl| wl.id == id) {
                return Err(cur.err_word(id.to_string(), "no wall with this id"));
            }
            let n = w
                .histories
                .add(name, HistSource::Wall(id, q.to_string()))
                .map_err(|e| cur.err_word("name", e))?;
            Ok(format!("history '{n}'"))
        }
        _ => Err(cur.err_word(s, "unknown wall command")),
    }
}

fn selected(w: &World, r: &Range) -> Vec<usize> {
    (0..w.walls.len())
        .filter(|&k| r.matches_wall(w, k))
        .collect()
}

fn next_id(w: &World) -> u64 {
    w.walls.iter().map(|wl| wl.id).max().unwrap_or(0) + 1
}

fn generate(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut bx = None;
    let mut name = "boxWall".to_string();
    let mut id = None;
    let mut group = String::new();
    while let Some(k) = cur.keyword(&["box", "name", "id", "group", "expand"])? {
        match k {
            "box" => {
                let (lo, hi) = super::ball::read_box(cur)?;
                bx = Some((lo.x, hi.x, lo.y, hi.y));
            }
            "name" => name = cur.name("name")?,
            "id" => id = Some(cur.uint("id")?),
            "group" => group = cur.name("group")?,
            _ => {
                cur.number("expand")?;
            }
        }
    }
    cur.finish()?;
    let Some((x1, x2, y1, y2)) = bx else {
        return Err(cur.err_word("", "missing value: expected 'box xmin xmax [ymin ymax]'"));
    };
    let mut w = host.world();
    if w.domain.is_none() {
        return Err(cur.err_word(
            "",
            "the model domain is not set: use 'model domain extent ...' before creating walls",
        ));
    }
    let first = id.unwrap_or_else(|| next_id(&w)).max(1);
    for k in 0..4 {
        if w.walls.iter().any(|wl| wl.id == first + k) {
            return Err(cur.err_word(
                (first + k).to_string(),
                "a wall with this id already exists",
            ));
        }
    }
    let sides = [
        ("Bottom", vec![Vec2::new(x1, y1), Vec2::new(x2, y1)]),
        ("Right", vec![Vec2::new(x2, y1), Vec2::new(x2, y2)]),
        ("Top", vec![Vec2::new(x2, y2), Vec2::new(x1, y2)]),
        ("Left", vec![Vec2::new(x1, y2), Vec2::new(x1, y1)]),
    ];
    for (k, (side, verts)) in sides.into_iter().enumerate() {
        let wid = first + k as u64;
        let mut wl = Wall::new(wid, format!("{name}{side}{wid}"), verts);
        wl.group = group.clone();
        w.walls.push(wl);
    }
    w.dirty = true;
    Ok(String::new())
}

fn create(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut verts = Vec::new();
    let mut id = None;
    let mut name = None;
    let mut group = String::new();
    while let Some(k) = cur.keyword(&["vertices", "id", "name", "group"])? {
        match k {
            "vertices" => {
                while cur.next_is_number() || matches!(cur.peek(), Some(super::token::Tok::Vec(..)))
                {
                    verts.push(cur.vector("vertex")?);
                }
            }
            "id" => id = Some(cur.uint("id")?),
            "name" => name = Some(cur.name("name")?),
            _ => group = cur.name("group")?,
        }
    }
    cur.finish()?;
    if verts.len() < 2 {
        return Err(cur.err_word(
            "vertices",
            "a wall needs at least two vertices: x1 y1 x2 y2 ...",
        ));
    }
    if verts.windows(2).any(|p| p[0] == p[1]) {
        return Err(cur.err_word(
            "vertices",
            "two consecutive vertices coincide (zero-length facet)",
        ));
    }
    let mut w = host.world();
    if w.domain.is_none() {
        return Err(cur.err_word(
            "",
            "the model domain is not set: use 'model domain extent ...' before creating walls",
        ));
    }
    let wid = id.unwrap_or_else(|| next_id(&w)).max(1);
    if w.walls.iter().any(|wl| wl.id == wid) {
        return Err(cur.err_word(wid.to_string(), "a wall with this id already exists"));
    }
    let mut wl = Wall::new(wid, name.unwrap_or_else(|| format!("wall{wid}")), verts);
    wl.group = group;
    w.walls.push(wl);
    w.dirty = true;
    Ok(String::new())
}

fn attribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    enum Op {
        Vel(Vec2),
        Vx(f64),
        Vy(f64),
        Spin(f64),
        Center(Vec2),
        Pos(Vec2),
        Disp(Vec2),
    }
    let mut ops = Vec::new();
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&[
        "velocity",
        "velocity-x",
        "velocity-y",
        "spin",
        "rotation-center",
        "center-rotation",
        "position",
        "displacement",
        "xvelocity",
        "yvelocity",
        "range",
    ])? {
        ops.push(match k {
            "velocity" => Op::Vel(cur.vector("velocity")?),
            "velocity-x" | "xvelocity" => Op::Vx(cur.number("velocity-x")?),
            "velocity-y" | "yvelocity" => Op::Vy(cur.number("velocity-y")?),
            "spin" => Op::Spin(cur.number("spin")?),
            "rotation-center" | "center-rotation" => Op::Center(cur.vector("rotation-center")?),
            "position" => Op::Pos(cur.vector("position")?),
            "displacement" => Op::Disp(cur.vector("displacement")?),
            _ => {
                range = super::range::parse_for(cur, Target::Wall)?;
                break;
            }
        });
    }
    cur.finish()?;
    if ops.is_empty() {
        return Err(cur.err("an attribute (velocity, velocity-x, velocity-y, spin, rotation-center, position, displacement)"));
    }
    let mut w = host.world();
    let sel = selected(&w, &range);
    for op in &ops {
        for &k in &sel {
            let wl = &mut w.walls[k];
            match op {
                Op::Vel(v) => wl.vel = *v,
                Op::Vx(v) => wl.vel.x = *v,
                Op::Vy(v) => wl.vel.y = *v,
                Op::Spin(v) => wl.spin = *v,
                Op::Center(c) => wl.rot_center = Some(*c),
                Op::Pos(p) => {
                    let d = *p - wl.centroid();
                    for v in &mut wl.vertices {
                        *v += d;
                    }
                    if let Some(c) = &mut wl.rot_center {
                        *c += d;
                    }
                }
                Op::Disp(d) => wl.disp = *d,
            }
        }
    }
    w.dirty = true;
    Ok(String::new())
}
