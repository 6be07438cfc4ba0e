//! `clump ...` commands: templates, creating clumps from pebbles or from a
//! template, and the per-clump edits (attributes, fixity, groups,
//! deletion, listing). The bodies are [`crate::model::clump`].
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::range::{self, Target};
use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::ball::fix;
use crate::model::clump::shape::Template;
use crate::model::clump::NewClump;
use crate::model::range::Range;
use crate::model::World;

/// `pebbles n r (x,y) …` (or `r x y`): n pebbles.
fn pebbles(cur: &mut Cursor) -> Result<Vec<(f64, Vec2)>, CmdError> {
    let n = cur.uint("pebble count")? as usize;
    if n == 0 {
        return Err(cur.err_word("0", "at least one pebble"));
    }
    let mut v = Vec::with_capacity(n);
    for k in 0..n {
        let r = cur.nonneg(&format!("radius of pebble {}", k + 1), true)?;
        let p = cur.vector(&format!("position of pebble {}", k + 1))?;
        v.push((r, p));
    }
    Ok(v)
}

/// Storage indices of the clumps a range selects.
pub fn selected(w: &World, r: &Range) -> Vec<usize> {
    (0..w.clumps().len())
        .filter(|&k| r.matches_clump(w, k))
        .collect()
}

/// `clump template create name 'n' pebbles n r (x,y) …`, `clump template
/// delete name 'n'`, `clump template list`.
pub fn template(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    match cur.expect_keyword(&["create", "list"])? {
        "list" => {
            cur.finish()?;
            let w = host.world();
            let mut s = format!(
                "{:<20} {:>7} {:>12} {:>12} {:>12}\n",
                "template", "pebbles", "area", "polar", "axis [deg]"
            );
            for t in &w.clumps().templates {
                s.push_str(&format!(
                    "{:<20} {:>7} {:>12.5e} {:>12.5e} {:>12.3}\n",
                    t.name,
                    t.pebbles.len(),
                    t.props.area,
                    t.props.polar,
                    t.principal_angle().to_degrees()
                ));
            }
            Ok(s.trim_end().to_string())
        }
        _ => {
            let (mut name, mut peb, mut outline) = (None, None, None);
            let (mut phi, mut ratio) = (150.0, 0.25);
            let mut outlines = 0;
            while let Some(k) = cur.keyword(&[
                "name",
                "pebbles",
                "polygon",
                "polygon-file",
                "geometry",
                "random",
                "bubblepack",
                "distance",
                "ratio",
            ])? {
                match k {
                    "name" => name = Some(cur.name("template name")?),
                    "pebbles" => peb = Some(pebbles(cur)?),
                    "polygon" => {
                        let mut v = Vec::new();
                        while cur.next_is_value() {
                            v.push(cur.vector("polygon vertex")?);
                        }
                        outline = Some(Outline::One(v, "polygon".to_string()));
                    }
                    "polygon-file" => {
                        let f = cur.file_name("vertex file")?;
                        let v = read_vertices(&f).map_err(|e| cur.err_word(f.clone(), e))?;
                        outline = Some(Outline::One(v, f));
                    }
                    "geometry" => outline = Some(Outline::Set(cur.name("geometry set name")?)),
                    "random" => {
                        outline = Some(Outline::One(random_outline(cur)?, "random".to_string()))
                    }
                    "distance" => phi = cur.number("distance (degrees)")?,
                    "ratio" => ratio = cur.number("ratio")?,
                    _ => {}
                }
                if matches!(
                    k,
                    "pebbles" | "polygon" | "polygon-file" | "geometry" | "random"
                ) {
                    outlines += 1;
                }
            }
            cur.finish()?;
            let name = name.ok_or_else(|| cur.err("name 'n'"))?;
            if outlines > 1 {
                return Err(cur.err_word(
                    name,
                    "give one of pebbles or an outline (polygon, polygon-file, geometry, random)",
                ));
            }
            let made: Vec<(String, Vec<(f64, Vec2)>)> = match (peb, outline) {
                (Some(p), None) => vec![(name.clone(), p)],
                (None, Some(Outline::One(v, what))) => {
                    vec![(name.clone(), packed(cur, &name, v, &what, phi, ratio)?)]
                }
                (None, Some(Outline::Set(set))) => {
                    let outlines: Vec<Vec<Vec2>> = {
                        let w = host.world();
                        let Some(g) = w.geometry().get(&set) else {
                            return Err(cur.err_word(
                                set,
                                super::geometry::unknown_set(&w.geometry().names()),
                            ));
                        };
                        g.closed().map(|p| p.points.clone()).collect()
                    };
                    if outlines.is_empty() {
                        return Err(cur.err_word(
                            set,
                            "the geometry set has no closed polyline to bubble-pack",
                        ));
                    }
                    let n = outlines.len();
                    let mut v = Vec::with_capacity(n);
                    for (k, o) in outlines.into_iter().enumerate() {
                        let tname = if n == 1 {
                            name.clone()
                        } else {
                            format!("{name}_{}", k + 1)
                        };
                        let what = format!("{set} (outline {})", k + 1);
                        v.push((tname, packed(cur, &name, o, &what, phi, ratio)?));
                    }
                    v
                }
                _ => {
                    return Err(cur.err(
                        "pebbles n r (x,y) …, polygon x y …, polygon-file 'f', geometry 's' or random …",
                    ))
                }
            };
            let mut templates = Vec::with_capacity(made.len());
            for (tname, peb) in made {
                let t = Template::new(&tname, peb).map_err(|e| cur.err_word(tname.clone(), e))?;
                templates.push(t);
            }
            let mut w = host.world();
            if let Some(t) = templates
                .iter()
                .find(|t| w.clumps().template(&t.name).is_some())
            {
                return Err(cur.err_word(
                    t.name.clone(),
                    format!("a clump template named '{}' exists", t.name),
                ));
            }
            let msg: Vec<String> = templates
                .iter()
                .map(|t| {
                    format!(
                        "template '{}': {} pebbles, area {:.6e}",
                        t.name,
                        t.pebbles.len(),
                        t.props.area
                    )
                })
                .collect();
            for t in templates {
                let tname = t.name.clone();
                w.add_clump_template(t)
                    .map_err(|e| cur.err_word(tname, e))?;
            }
            Ok(msg.join("\n"))
        }
    }
}

/// Where a template's outline comes from.
enum Outline {
    /// One outline and what it came from (for errors).
    One(Vec<Vec2>, String),
    /// The closed polylines of a geometry set.
    Set(String),
}

/// The pebbles of a bubble-packed outline (`what` names it in errors); a
/// random grain's long axis is put along x.
fn packed(
    cur: &Cursor,
    name: &str,
    v: Vec<Vec2>,
    what: &str,
    phi: f64,
    ratio: f64,
) -> Result<Vec<(f64, Vec2)>, CmdError> {
    let v = crate::model::clump::pack::check_outline(v).map_err(|e| cur.err_word(what, e))?;
    let mut peb = crate::model::clump::pack::bubble_pack(&v, phi, ratio)
        .map_err(|e| cur.err_word(what, e))?;
    if what == "random" {
        // A random grain's frame is arbitrary: its long axis is put along
        // x, so a rotation θ from the template is a grain at θ.
        let t = Template::new(name, peb.clone()).map_err(|e| cur.err_word(name, e))?;
        let (a, c) = (t.principal_angle(), t.props.centroid);
        for (_, p) in peb.iter_mut() {
            *p = (*p - c).rotated(-a);
        }
    }
    Ok(peb)
}

/// Outline vertices from a file: `x y` (or `x,y`) per line; blank lines
/// and lines starting with `#` or `;` are skipped.
fn read_vertices(path: &str) -> Result<Vec<Vec2>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let mut v = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with(';') {
            continue;
        }
        let nums: Vec<f64> = l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|w| !w.is_empty())
            .map(|w| w.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("line {}: expected two numbers x y, got '{l}'", n + 1))?;
        if nums.len() != 2 {
            return Err(format!(
                "line {}: expected two numbers x y, got '{l}'",
                n + 1
            ));
        }
        v.push(Vec2::new(nums[0], nums[1]));
    }
    Ok(v)
}

/// `random [seed s (1)] [elongation e (1.5)] [roughness r (0.1)] [size d
/// (1)] [vertices n (64)]`: a seeded grain outline.
fn random_outline(cur: &mut Cursor) -> Result<Vec<Vec2>, CmdError> {
    let (mut seed, mut el, mut rough, mut size, mut n) = (1u64, 1.5, 0.1, 1.0, 64usize);
    while let Some(k) = cur.try_keyword(&["seed", "elongation", "roughness", "size", "vertices"]) {
        match k {
            "seed" => seed = cur.uint("seed")?,
            "elongation" => el = cur.number("elongation")?,
            "roughness" => rough = cur.number("roughness")?,
            "size" => size = cur.number("size")?,
            _ => n = cur.uint("vertices")? as usize,
        }
    }
    crate::model::clump::pack::random_outline(seed, el, rough, size, n)
        .map_err(|e| cur.err_word("random", e))
}

/// The options of `clump create` and `clump replicate`.
struct Placement {
    id: Option<u64>,
    pos: Option<Vec2>,
    angle: f64,
    density: f64,
    group: Option<String>,
    diameter: Option<f64>,
}

fn placement(cur: &mut Cursor, kw: &str) -> Result<Placement, CmdError> {
    let mut p = Placement {
        id: None,
        pos: None,
        angle: 0.0,
        density: 0.0,
        group: None,
        diameter: None,
    };
    match kw {
        "id" => p.id = Some(cur.uint("id")?),
        "position" => p.pos = Some(cur.vector("position")?),
        "position-x" => p.pos = Some(Vec2::new(cur.number("x")?, p.pos.unwrap_or_default().y)),
        "position-y" => p.pos = Some(Vec2::new(p.pos.unwrap_or_default().x, cur.number("y")?)),
        "angle" => p.angle = cur.number("angle in degrees")?.to_radians(),
        "density" => p.density = cur.nonneg("density", false)?,
        "group" => p.group = Some(cur.name("group")?),
        "diameter" => p.diameter = Some(cur.nonneg("diameter", true)?),
        _ => {}
    }
    Ok(p)
}

fn merge(a: &mut Placement, b: Placement) {
    a.id = b.id.or(a.id);
    a.pos = b.pos.or(a.pos);
    if b.angle != 0.0 {
        a.angle = b.angle;
    }
    if b.density != 0.0 {
        a.density = b.density;
    }
    a.group = b.group.or(a.group.take());
    a.diameter = b.diameter.or(a.diameter);
}

/// `clump create [id i] pebbles n r (x,y) … [position (x,y)] [angle a]
/// [density d] [group 'g']`: the pebbles where given (or their centroid
/// moved to `position`, turned by `angle` degrees).
pub fn create(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut opts = placement(cur, "")?;
    let mut peb = None;
    while let Some(k) = cur.keyword(&[
        "id",
        "pebbles",
        "position",
        "position-x",
        "position-y",
        "angle",
        "density",
        "group",
    ])? {
        if k == "pebbles" {
            peb = Some(pebbles(cur)?);
        } else {
            let o = placement(cur, k)?;
            merge(&mut opts, o);
        }
    }
    cur.finish()?;
    let peb = peb.ok_or_else(|| cur.err("pebbles n r (x,y) …"))?;
    make(host, cur, opts, peb, String::new())
}

/// `clump replicate name 't' [id i] [position (x,y)] [angle a]
/// [diameter d] [density d] [group 'g']`: a clump of template `t`, its
/// centroid at `position` (default the origin), turned by `angle` degrees,
/// scaled to an equivalent-area diameter `d`.
pub fn replicate(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut opts = placement(cur, "")?;
    let mut name = None;
    while let Some(k) = cur.keyword(&[
        "name",
        "id",
        "position",
        "position-x",
        "position-y",
        "angle",
        "diameter",
        "density",
        "group",
    ])? {
        if k == "name" {
            name = Some(cur.name("template name")?);
        } else {
            let o = placement(cur, k)?;
            merge(&mut opts, o);
        }
    }
    cur.finish()?;
    let name = name.ok_or_else(|| cur.err("name 't' (a clump template)"))?;
    let t = {
        let w = host.world();
        w.clumps().template(&name).cloned()
    };
    let t = t.ok_or_else(|| cur.err_word(name.clone(), "no clump template of that name"))?;
    let mut peb = t.pebbles.clone();
    if let Some(d) = opts.diameter {
        // Equivalent-area diameter 2√(A/π) scaled to d.
        let s = d / (2.0 * (t.props.area / std::f64::consts::PI).sqrt());
        for (r, p) in peb.iter_mut() {
            *r *= s;
            *p = *p * s;
        }
    }
    opts.pos = Some(opts.pos.unwrap_or_default());
    make(host, cur, opts, peb, t.name)
}

fn make(
    host: &mut dyn Host,
    cur: &Cursor,
    o: Placement,
    pebbles: Vec<(f64, Vec2)>,
    template: String,
) -> Result<String, CmdError> {
    let n = pebbles.len();
    let id = host
        .world()
        .create_clump(NewClump {
            id: o.id,
            pebbles,
            pos: o.pos,
            angle: o.angle,
            density: o.density,
            template,
            group: o.group,
        })
        .map_err(|e| cur.err_word(cur.cmd.clone(), e))?;
    Ok(format!("clump {id} created ({n} pebbles)"))
}

/// Reads an optional range for clumps.
fn clump_range(host: &mut dyn Host, cur: &mut Cursor) -> Result<Range, CmdError> {
    let mut r = range::parse_optional_for(cur, Target::Clump)?;
    range::ask_fish_for(host, cur, &mut r, Target::Clump)?;
    Ok(r)
}

/// `clump delete [range]`.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let r = clump_range(host, cur)?;
    cur.finish()?;
    let mut w = host.world();
    let kill: Vec<bool> = (0..w.clumps().len())
        .map(|k| r.matches_clump(&w, k))
        .collect();
    let n = kill.iter().filter(|&&k| k).count();
    w.delete_clumps(&kill);
    Ok(format!(
        "{n} clump{} deleted",
        if n == 1 { "" } else { "s" }
    ))
}

/// `clump list [range]`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let r = clump_range(host, cur)?;
    cur.finish()?;
    let w = host.world();
    let c = w.clumps();
    let mut s = format!(
        "{:>5} {:>12} {:>12} {:>8} {:>11} {:>11} {:>9} {:<12}\n",
        "id", "x", "y", "pebbles", "mass", "moi", "angle", "template"
    );
    for k in selected(&w, &r) {
        s.push_str(&format!(
            "{:>5} {:>12.5e} {:>12.5e} {:>8} {:>11.4e} {:>11.4e} {:>9.3} {:<12}\n",
            c.id[k],
            c.pos[k].x,
            c.pos[k].y,
            c.pebbles(k).len(),
            c.mass(k),
            c.moi(k),
            c.angle[k].to_degrees(),
            c.template[k]
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `clump fix` / `clump free` `velocity|velocity-x|velocity-y|spin [range]`.
fn fix_free(host: &mut dyn Host, cur: &mut Cursor, on: bool) -> Result<String, CmdError> {
    let mut bits = 0u8;
    let mut r = Range::default();
    while let Some(k) = cur.keyword(&["velocity", "velocity-x", "velocity-y", "spin", "range"])? {
        bits |= match k {
            "velocity" => fix::VX | fix::VY,
            "velocity-x" => fix::VX,
            "velocity-y" => fix::VY,
            "spin" => fix::SPIN,
            _ => {
                r = range::parse_for(cur, Target::Clump)?;
                break;
            }
        };
    }
    cur.finish()?;
    if bits == 0 {
        return Err(cur.err("velocity, velocity-x, velocity-y or spin"));
    }
    let mut w = host.world();
    let sel = selected(&w, &r);
    if sel.is_empty() {
        return Ok(range::nothing_selected(cur, &r, "clumps"));
    }
    let c = w.clumps_mut();
    for k in sel {
        if on {
            c.fixed[k] |= bits;
        } else {
            c.fixed[k] &= !bits;
        }
    }
    Ok(String::new())
}

/// `clump fix`.
pub fn fix(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    fix_free(host, cur, true)
}

/// `clump free`.
pub fn free(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    fix_free(host, cur, false)
}

/// `clump group 'g' [slot 's'] [range]`.
pub fn group(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (slot, g) = super::ball::group_slot(cur)?;
    let r = clump_range(host, cur)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    let c = w.clumps_mut();
    for &k in &sel {
        c.groups[k].insert(slot.clone(), g.clone());
    }
    Ok(format!("{} clumps in group '{g}'", sel.len()))
}

/// One `clump attribute` setting.
enum Attr {
    Density(f64),
    Damp(f64),
    Vel(Option<f64>, Option<f64>),
    Spin(f64),
    ForceApp(Vec2),
    MomentApp(f64),
    Disp(Vec2),
}

/// `clump attribute density d | damp a | velocity v | velocity-x f |
/// velocity-y f | spin w | force-applied v | moment-applied m |
/// displacement v … [range]`.
pub fn attribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut set = Vec::new();
    let mut r = Range::default();
    while let Some(k) = cur.keyword(&[
        "density",
        "damp",
        "velocity",
        "velocity-x",
        "velocity-y",
        "spin",
        "force-applied",
        "moment-applied",
        "displacement",
        "range",
    ])? {
        set.push(match k {
            "density" => Attr::Density(cur.nonneg("density", true)?),
            "damp" => Attr::Damp(cur.nonneg("damp", false)?),
            "velocity" => {
                let v = cur.vector("velocity")?;
                Attr::Vel(Some(v.x), Some(v.y))
            }
            "velocity-x" => Attr::Vel(Some(cur.number("velocity-x")?), None),
            "velocity-y" => Attr::Vel(None, Some(cur.number("velocity-y")?)),
            "spin" => Attr::Spin(cur.number("spin")?),
            "force-applied" => Attr::ForceApp(cur.vector("force-applied")?),
            "moment-applied" => Attr::MomentApp(cur.number("moment-applied")?),
            "displacement" => Attr::Disp(cur.vector("displacement")?),
            _ => {
                r = range::parse_for(cur, Target::Clump)?;
                break;
            }
        });
    }
    cur.finish()?;
    if set.is_empty() {
        return Err(
            cur.err(
                "an attribute: density, damp, velocity, spin, force-applied, moment-applied, displacement",
            )
        );
    }
    let mut w = host.world();
    let sel = selected(&w, &r);
    if sel.is_empty() {
        return Ok(range::nothing_selected(cur, &r, "clumps"));
    }
    for &k in &sel {
        for a in &set {
            let c = w.clumps_mut();
            match *a {
                Attr::Density(d) => c.density[k] = d,
                Attr::Damp(d) => c.damp[k] = d,
                Attr::Vel(x, y) => {
                    c.vel[k].x = x.unwrap_or(c.vel[k].x);
                    c.vel[k].y = y.unwrap_or(c.vel[k].y);
                }
                Attr::Spin(s) => c.spin[k] = s,
                Attr::ForceApp(f) => c.force_app[k] = f,
                Attr::MomentApp(m) => c.moment_app[k] = m,
                Attr::Disp(_) => {}
            }
        }
        for a in &set {
            if let Attr::Disp(d) = *a {
                w.set_clump_displacement(k, d);
            }
        }
        w.sync_clump(k);
    }
    Ok(String::new())
}

/// `clump generate` (`number n`) and `clump distribute` (`porosity p`):
/// `[diameter [size] lo hi] templates k 't1' w1 … | template 't' [box x1
/// x2 y1 y2] [azimuth a1 a2 | angle a] [density d] [group 'g'] [tries n]`.
fn sample(host: &mut dyn Host, cur: &mut Cursor, generate: bool) -> Result<String, CmdError> {
    use crate::model::clump::generate::{ClumpSample, Orientation};
    let mut g = ClumpSample {
        number: None,
        porosity: None,
        diameter: None,
        templates: Vec::new(),
        bounds: None,
        orientation: Orientation::Azimuth(0.0, std::f64::consts::TAU),
        density: 0.0,
        group: None,
        tries: 20000,
    };
    let first = if generate { "number" } else { "porosity" };
    while let Some(k) = cur.keyword(&[
        first,
        "diameter",
        "templates",
        "template",
        "box",
        "azimuth",
        "angle",
        "density",
        "group",
        "tries",
    ])? {
        match k {
            "number" => g.number = Some(cur.uint("number")?),
            "porosity" => g.porosity = Some(cur.number("porosity")?),
            "diameter" => {
                cur.try_keyword(&["size"]);
                let a = cur.nonneg("smallest diameter", true)?;
                let b = if cur.next_is_number() {
                    cur.nonneg("largest diameter", true)?
                } else {
                    a
                };
                g.diameter = Some((a.min(b), a.max(b)));
            }
            "templates" => {
                let n = cur.uint("template count")?;
                for _ in 0..n {
                    let t = cur.name("template name")?;
                    let w = cur.nonneg("template weight", true)?;
                    g.templates.push((t, w));
                }
            }
            "template" => g.templates.push((cur.name("template name")?, 1.0)),
            "box" => g.bounds = Some(super::ball::read_box(cur)?),
            "azimuth" => {
                let (a, b) = (
                    cur.number("lowest azimuth")?,
                    cur.number("highest azimuth")?,
                );
                g.orientation = Orientation::Azimuth(a.min(b).to_radians(), a.max(b).to_radians());
            }
            "angle" => g.orientation = Orientation::Fixed(cur.number("angle")?.to_radians()),
            "density" => g.density = cur.nonneg("density", false)?,
            "group" => g.group = Some(cur.name("group")?),
            _ => g.tries = cur.uint("tries")?,
        }
    }
    cur.finish()?;
    if generate && g.number.is_none() {
        return Err(cur.err("number n (how many clumps)"));
    }
    if !generate && g.porosity.is_none() {
        return Err(cur.err("porosity p"));
    }
    let made = host.world().sample_clumps(&g).map_err(|e| {
        let word = ["box", "template", "diameter", "porosity", "periodic"]
            .into_iter()
            .find(|w| e.contains(w))
            .unwrap_or(first);
        cur.err_word(word, e)
    })?;
    match g.number {
        Some(n) if (made as u64) < n => {
            // As ball generate: the clumps that fit stay, with a warning.
            host.warn(&format!(
                "{}: placed {made} of {n} clumps (no room after {} tries; increase 'tries', enlarge the box or make the clumps smaller)",
                cur.cmd, g.tries
            ));
            Ok(format!("{made} of {n} clumps generated"))
        }
        _ => Ok(format!("{made} clumps created")),
    }
}

/// `clump generate`.
pub fn generate(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    sample(host, cur, true)
}

/// `clump distribute`.
pub fn distribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    sample(host, cur, false)
}

/// `clump history [name 'n'] QUANTITY id i`: a history of one clump's
/// quantity ([`crate::model::quantity::CLUMP`]).
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    use crate::model::quantity;
    use crate::model::records::history::HistSource;
    let name = super::history::opt_name(cur)?;
    let k = cur.expect_keyword(&quantity::CLUMP.number_keywords_and_aliases())?;
    let q = quantity::CLUMP.number_name(k).unwrap_or(k);
    cur.expect_keyword(&["id"])?;
    let id = cur.uint("clump id")?;
    cur.finish()?;
    let mut w = host.world();
    if !w.clumps().id.contains(&id) {
        return Err(cur.err_word(id.to_string(), "no clump with this id"));
    }
    let n = w
        .add_history(name, HistSource::Clump(id, q.to_string()))
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}
