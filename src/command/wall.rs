//! `wall ...` commands.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::range::{parse_optional_for, Target};
use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::quantity::{self, Part};
use crate::model::range::Range;
use crate::model::records::history::HistSource;
use crate::model::wall::Wall;
use crate::model::World;

/// `wall property`.
pub fn property(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let pairs = super::ball::surface_props(cur)?;
    let mut r = parse_optional_for(cur, Target::Wall)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Wall)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &r, "walls"));
    }
    w.set_wall_props(&sel, &pairs);
    Ok(super::ball::unread_surface_props(&w, &pairs, "wall"))
}

/// `wall delete`.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.try_keyword(&["walls"]);
    let mut r = parse_optional_for(cur, Target::Wall)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Wall)?;
    cur.finish()?;
    let mut w = host.world();
    let kill: Vec<bool> = (0..w.walls().len())
        .map(|k| r.matches_wall(&w, k))
        .collect();
    let n = kill.iter().filter(|&&k| k).count();
    w.delete_walls(&kill);
    Ok(format!("{n} wall{} deleted", if n == 1 { "" } else { "s" }))
}

/// `wall list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut r = parse_optional_for(cur, Target::Wall)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Wall)?;
    cur.finish()?;
    let w = host.world();
    let mut s = format!(
        "{:>5} {:<18} {:>7} {:>13} {:>13} {:>13} {:>13}\n",
        "id", "name", "facets", "x", "y", "fx", "fy"
    );
    for k in selected(&w, &r) {
        let wl = &w.walls()[k];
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

/// `wall history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let k = cur.expect_keyword(&quantity::WALL.number_keywords_and_aliases())?;
    let q = quantity::WALL.number_name(k).unwrap_or(k);
    let id = match cur.expect_keyword(&["id", "name"])? {
        "id" => cur.uint("wall id")?,
        _ => {
            let n = cur.name("wall name")?;
            let w = host.world();
            match w.walls().iter().find(|wl| wl.name == n) {
                Some(wl) => wl.id,
                None => return Err(cur.err_word(n, "no wall with this name")),
            }
        }
    };
    cur.finish()?;
    let mut w = host.world();
    if !w.walls().iter().any(|wl| wl.id == id) {
        return Err(cur.err_word(id.to_string(), "no wall with this id"));
    }
    let n = w
        .add_history(name, HistSource::Wall(id, q.to_string()))
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}

fn selected(w: &World, r: &Range) -> Vec<usize> {
    (0..w.walls().len())
        .filter(|&k| r.matches_wall(w, k))
        .collect()
}

fn next_id(w: &World) -> u64 {
    w.walls().iter().map(|wl| wl.id).max().unwrap_or(0) + 1
}

/// What `wall generate` makes.
enum Shape {
    /// Four walls, or one closed wall with `one-wall`.
    Box { lo: Vec2, hi: Vec2, one: bool },
    /// A straight wall through a point, across the domain.
    Plane { at: Vec2, dip: f64 },
}

/// `wall generate box xmin xmax [ymin ymax] [one-wall]` and `wall generate
/// plane [position x y] [dip d]`.
pub fn generate(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut shape = None;
    let mut one = false;
    let (mut at, mut dip) = (Vec2::ZERO, 0.0);
    let mut name = None;
    let mut id = None;
    let mut group = String::new();
    while let Some(k) = cur.keyword(&[
        "box", "plane", "one-wall", "position", "dip", "name", "id", "group", "expand",
    ])? {
        match k {
            "box" => {
                let (lo, hi) = super::ball::read_box(cur)?;
                shape = Some(Shape::Box { lo, hi, one: false });
            }
            "plane" => shape = Some(Shape::Plane { at, dip }),
            "one-wall" => one = true,
            "position" => at = cur.vector("plane position")?,
            "dip" => {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                dip = cur.number("dip (degrees)")?;
                if dip.abs() >= 90.0 {
                    return Err(cur.err_word(
                        t,
                        "dip must lie between -90 and 90 degrees (a vertical plane is a wall create)",
                    ));
                }
            }
            "name" => name = Some(cur.name("name")?),
            "id" => id = Some(cur.uint("id")?),
            "group" => group = cur.name("group")?,
            _ => {
                cur.number("expand")?;
            }
        }
    }
    cur.finish()?;
    let shape = match shape {
        Some(Shape::Box { lo, hi, .. }) => Shape::Box { lo, hi, one },
        Some(Shape::Plane { .. }) => Shape::Plane { at, dip },
        None => return Err(cur.err_word(
            "",
            "missing value: expected 'box xmin xmax [ymin ymax]' or 'plane [position x y] [dip d]'",
        )),
    };
    if one && !matches!(shape, Shape::Box { .. }) {
        return Err(cur.err_word("one-wall", "one-wall applies to box"));
    }
    let mut w = host.world();
    let Some(dom) = w.domain().copied() else {
        return Err(cur.err_word(
            "",
            "the model domain is not set: use 'model domain extent ...' before creating walls",
        ));
    };
    // Vertices run so that the inside of a box, and the upper side of a
    // plane, lie to their left.
    let walls: Vec<(String, Vec<Vec2>)> = match shape {
        Shape::Box { lo, hi, one } => {
            let c = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
            if one {
                vec![("".to_string(), vec![c[0], c[1], c[2], c[3], c[0]])]
            } else {
                ["Bottom", "Right", "Top", "Left"]
                    .iter()
                    .enumerate()
                    .map(|(k, side)| (side.to_string(), vec![c[k], c[(k + 1) % 4]]))
                    .collect()
            }
        }
        Shape::Plane { at, dip } => {
            let Some((a, b)) = across_domain(&dom, at, dip) else {
                return Err(cur.err_word(
                    "plane",
                    "the plane does not cross the model domain (check position and dip)",
                ));
            };
            vec![("".to_string(), vec![a, b])]
        }
    };
    let first = id.unwrap_or_else(|| next_id(&w)).max(1);
    for k in 0..walls.len() as u64 {
        if w.walls().iter().any(|wl| wl.id == first + k) {
            return Err(cur.err_word(
                (first + k).to_string(),
                "a wall with this id already exists",
            ));
        }
    }
    let n = walls.len();
    for (k, (side, verts)) in walls.into_iter().enumerate() {
        let wid = first + k as u64;
        let wname = match (&shape, &name) {
            (Shape::Box { one: false, .. }, n) => {
                format!("{}{side}{wid}", n.as_deref().unwrap_or("boxWall"))
            }
            (_, Some(n)) => n.clone(),
            (Shape::Box { .. }, None) => format!("vessel{wid}"),
            (Shape::Plane { .. }, None) => format!("plane{wid}"),
        };
        let mut wl = Wall::new(wid, wname, verts);
        wl.group = group.clone();
        w.add_wall(wl);
    }
    Ok(match n {
        1 => format!("wall {first} generated"),
        _ => format!("walls {first}-{} generated", first + n as u64 - 1),
    })
}

/// The segment where the line through `at`, descending at `dip` degrees
/// towards +x, crosses the domain (left end first); `None` if it misses.
fn across_domain(dom: &crate::model::domain::Domain, at: Vec2, dip: f64) -> Option<(Vec2, Vec2)> {
    let slope = -dip.to_radians().tan();
    let y = |x: f64| at.y + slope * (x - at.x);
    // Clip x so that y stays inside the domain (Liang-Barsky on one axis).
    let (mut x0, mut x1) = (dom.lo.x, dom.hi.x);
    if slope != 0.0 {
        let xa = at.x + (dom.lo.y - at.y) / slope;
        let xb = at.x + (dom.hi.y - at.y) / slope;
        x0 = x0.max(xa.min(xb));
        x1 = x1.min(xa.max(xb));
    } else if at.y < dom.lo.y || at.y > dom.hi.y {
        return None;
    }
    (x1 > x0).then(|| (Vec2::new(x0, y(x0)), Vec2::new(x1, y(x1))))
}

/// `wall create vertices`.
pub fn create(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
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
    // PFC 2D lists facets as pairs of end points; pairs that join end to
    // start (v2 = v3, v4 = v5, …) are the polyline through them.
    if verts.len() >= 4
        && verts.len() % 2 == 0
        && (1..verts.len() / 2).all(|k| verts[2 * k - 1] == verts[2 * k])
    {
        let mut joined = vec![verts[0]];
        joined.extend(verts.iter().skip(1).step_by(2).copied());
        verts = joined;
    }
    if verts.windows(2).any(|p| p[0] == p[1]) {
        return Err(cur.err_word(
            "vertices",
            "two consecutive vertices coincide (zero-length facet); PFC's facet pairs must join end to start",
        ));
    }
    let mut w = host.world();
    if w.domain().is_none() {
        return Err(cur.err_word(
            "",
            "the model domain is not set: use 'model domain extent ...' before creating walls",
        ));
    }
    let wid = id.unwrap_or_else(|| next_id(&w)).max(1);
    if w.walls().iter().any(|wl| wl.id == wid) {
        return Err(cur.err_word(wid.to_string(), "a wall with this id already exists"));
    }
    let mut wl = Wall::new(wid, name.unwrap_or_else(|| format!("wall{wid}")), verts);
    wl.group = group;
    w.add_wall(wl);
    Ok(String::new())
}

/// `wall attribute NAME value ... [range ...]`, the names those of the
/// settable wall quantities ([`quantity::WALL`]).
pub fn attribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut kws = quantity::WALL.keywords(true);
    kws.push("range");
    let mut ops: Vec<(&'static quantity::Quantity<usize>, Part, quantity::Value)> = Vec::new();
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&kws)? {
        if k == "range" {
            range = super::range::parse_for(cur, Target::Wall)?;
            super::range::ask_fish_for(host, cur, &mut range, Target::Wall)?;
            break;
        }
        let Some((q, part)) = quantity::WALL.find(k) else {
            return Err(cur.err_word(k, "not a wall attribute"));
        };
        let name = q.part_name(part);
        let v = if q.is_vector() && part == Part::Whole {
            quantity::Value::Vector(cur.vector(name)?)
        } else {
            quantity::Value::Scalar(cur.number(name)?)
        };
        ops.push((q, part, v));
    }
    cur.finish()?;
    if ops.is_empty() {
        return Err(cur.err("an attribute (velocity, velocity-x, velocity-y, spin, rotation-center, position, displacement)"));
    }
    let mut w = host.world();
    let sel = selected(&w, &range);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &range, "walls"));
    }
    for &(q, part, v) in &ops {
        let Some(set) = q.set else { continue };
        for &k in &sel {
            match v {
                quantity::Value::Vector(_) => set(&mut w, k, v),
                quantity::Value::Scalar(x) => q.set_part(&mut w, k, part, x),
            }
        }
    }
    // As PFC does after a wall change, the next cycle searches again.
    w.invalidate_search();
    Ok(String::new())
}

/// `wall servo activate on|off | force (fx,fy) | force-x f | force-y f |
/// gain-factor α | gain-update i | velocity-max v | integral r ... [range ...]`
/// (reference §3; `gain` is `gain-factor`).
pub fn servo(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    /// One setting, checked before any wall changes.
    enum Set {
        Active(bool),
        Force(Vec2),
        Component(usize, f64),
        GainFactor(f64),
        GainUpdate(u32),
        Vmax(f64),
        Integral(f64),
    }
    let kws = [
        "activate",
        "force",
        "force-x",
        "force-y",
        "gain-factor",
        "gain",
        "gain-update",
        "velocity-max",
        "integral",
        "range",
    ];
    let mut sets = Vec::new();
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&kws)? {
        let s = match k {
            "activate" => Set::Active(cur.boolean("activate")?),
            "force" => {
                let f = cur.vector("force")?;
                if !(f.x.is_finite() && f.y.is_finite()) {
                    return Err(cur.err("a finite target force"));
                }
                Set::Force(f)
            }
            "force-x" | "force-y" => Set::Component((k == "force-y") as usize, cur.number(k)?),
            "gain-factor" | "gain" => {
                let a = cur.nonneg("gain-factor", true)?;
                Set::GainFactor(a)
            }
            "gain-update" => {
                let i = cur.uint("gain-update")?;
                if i == 0 || i > u32::MAX as u64 {
                    return Err(cur.err_word(
                        i.to_string(),
                        "expected a number of cycles of at least 1 for gain-update",
                    ));
                }
                Set::GainUpdate(i as u32)
            }
            "velocity-max" => Set::Vmax(cur.nonneg("velocity-max", true)?),
            "integral" => {
                let r = cur.nonneg("integral", false)?;
                if r >= 1.0 {
                    return Err(cur.err_word(
                        r.to_string(),
                        "expected an integral rate in [0, 1) (the fraction of the error gathered per cycle)",
                    ));
                }
                Set::Integral(r)
            }
            _ => {
                range = super::range::parse_for(cur, Target::Wall)?;
                super::range::ask_fish_for(host, cur, &mut range, Target::Wall)?;
                break;
            }
        };
        sets.push(s);
    }
    cur.finish()?;
    if sets.is_empty() {
        return Err(cur.err(
            "a servo setting (activate, force, force-x, force-y, gain-factor, gain-update, velocity-max, integral)",
        ));
    }
    let mut w = host.world();
    let sel = selected(&w, &range);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &range, "walls"));
    }
    for &k in &sel {
        let s = w.wall_servo_mut(k);
        for set in &sets {
            match *set {
                Set::Active(a) => s.activate(a),
                Set::Force(f) => s.set_force(f),
                Set::Component(c, x) => s.set_component(c, x),
                Set::GainFactor(a) => s.gain_factor = a,
                Set::GainUpdate(i) => s.gain_update = i,
                Set::Vmax(v) => s.vmax = Some(v),
                Set::Integral(r) => s.integral = r,
            }
        }
    }
    Ok(String::new())
}

/// `wall import geometry 's' | from-geometry 's' | filename 'f.dxf' [id i]
/// [name 'n'] [group 'g']`: one wall per polyline, in the set's order.
pub fn import(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (mut set, mut file, mut id, mut name) = (None, None, None, None);
    let mut group = String::new();
    while let Some(k) = cur.keyword(&[
        "geometry",
        "from-geometry",
        "filename",
        "id",
        "name",
        "group",
    ])? {
        match k {
            "geometry" | "from-geometry" => set = Some(cur.name("geometry set name")?),
            "filename" => file = Some(cur.file_name("DXF file")?),
            "id" => id = Some(cur.uint("id")?),
            "name" => name = Some(cur.name("name")?),
            _ => group = cur.name("group")?,
        }
    }
    cur.finish()?;
    let mut w = host.world();
    let (lines, base) = match (set, file) {
        (Some(s), None) => match w.geometry().get(&s) {
            Some(g) => (g.polylines.clone(), g.name.clone()),
            None => {
                return Err(cur.err_word(s, super::geometry::unknown_set(&w.geometry().names())))
            }
        },
        (None, Some(f)) => {
            let (p, _) = super::geometry::read_dxf(&f).map_err(|e| cur.err_word(f.clone(), e))?;
            (p, super::geometry::stem(&f))
        }
        _ => return Err(cur.err("one of geometry 's' or filename 'f.dxf'")),
    };
    if w.domain().is_none() {
        return Err(cur.err_word(
            "",
            "the model domain is not set: use 'model domain extent ...' before creating walls",
        ));
    }
    let first = id.unwrap_or_else(|| next_id(&w)).max(1);
    let n = lines.len() as u64;
    if let Some(taken) = (first..first + n).find(|i| w.walls().iter().any(|wl| wl.id == *i)) {
        return Err(cur.err_word(taken.to_string(), "a wall with this id already exists"));
    }
    let base = name.unwrap_or(base);
    for (k, p) in lines.into_iter().enumerate() {
        let mut verts = p.points.clone();
        if p.closed {
            verts.push(verts[0]);
        }
        let wname = if n == 1 {
            base.clone()
        } else {
            format!("{base}_{}", k + 1)
        };
        let mut wl = Wall::new(first + k as u64, wname, verts);
        wl.group = group.clone();
        w.add_wall(wl);
    }
    Ok(match n {
        1 => format!("wall {first} imported"),
        _ => format!("walls {first}-{} imported", first + n - 1),
    })
}

/// `wall group 'g' [slot s] [range …]`: walls in a group, in the default
/// slot or another, for ranges and CMAT entries (`range group 'g' slot s`).
pub fn group(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (slot, g) = super::ball::group_slot(cur)?;
    let mut r = parse_optional_for(cur, Target::Wall)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Wall)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    for &k in &sel {
        w.set_wall_group(k, &g, &slot);
    }
    Ok(format!("{} walls in group '{g}'", sel.len()))
}
