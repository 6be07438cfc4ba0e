//! `ball ...` commands.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::range::{parse_optional_for, Target};
use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::ball::{fix, NewBall};
use crate::model::domain::Domain;
use crate::model::generate::{Distribute, Generate, Radii};
use crate::model::quantity::{self, Part};
use crate::model::range::Range;
use crate::model::records::history::HistSource;
use crate::model::World;

/// `ball fix`.
pub fn fix(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    fix_free(host, cur, true)
}

/// `ball free`.
pub fn free(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    fix_free(host, cur, false)
}

/// `ball delete`.
pub fn delete(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut r = parse_optional_for(cur, Target::Ball)?;
    super::range::ask_fish(host, cur, &mut r)?;
    cur.finish()?;
    let mut w = host.world();
    let kill: Vec<bool> = (0..w.balls().len())
        .map(|i| r.matches_ball(&w, i))
        .collect();
    let n = kill.iter().filter(|&&k| k).count();
    w.delete_balls(&kill);
    Ok(format!("{n} ball{} deleted", if n == 1 { "" } else { "s" }))
}

/// `ball group`.
pub fn group(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (slot, g) = group_slot(cur)?;
    let mut r = parse_optional_for(cur, Target::Ball)?;
    super::range::ask_fish(host, cur, &mut r)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    for &i in &sel {
        w.set_ball_group(i, &g, &slot);
    }
    Ok(format!("{} balls in group '{g}'", sel.len()))
}

/// `ball property`.
pub fn property(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let pairs = surface_props(cur)?;
    let mut r = parse_optional_for(cur, Target::Ball)?;
    super::range::ask_fish(host, cur, &mut r)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &r, "balls"));
    }
    w.set_ball_props(&sel, &pairs);
    Ok(unread_surface_props(&w, &pairs, "ball"))
}

/// A warning for surface properties no contact model in use inherits
/// (the CMAT's models and those of the contacts there are): such a value
/// changes nothing, and is often meant as a ball attribute (`damp`,
/// `density`). Empty when every name is read.
pub fn unread_surface_props(w: &World, pairs: &[(String, f64)], what: &str) -> String {
    let reg = w.registry();
    let mut models: Vec<usize> = w
        .cmat()
        .defaults
        .iter()
        .flatten()
        .chain(w.cmat().entries.iter().map(|(s, _)| s))
        .map(|s| s.model)
        .collect();
    models.extend(w.contacts().list.iter().map(|c| c.model as usize));
    models.sort_unstable();
    models.dedup();
    let read = |name: &str| {
        models.iter().any(|&m| {
            reg.get(m)
                .get()
                .props()
                .iter()
                .any(|p| p.inherit.is_some() && p.name.eq_ignore_ascii_case(name))
        })
    };
    let mut out = Vec::new();
    for (name, _) in pairs {
        if read(name) {
            continue;
        }
        let in_use: Vec<&str> = models.iter().map(|&m| reg.get(m).get().name()).collect();
        let hint = if quantity::BALL.find(name).is_some() || name.eq_ignore_ascii_case("damp") {
            format!("; did you mean `{what} attribute {name}`?")
        } else {
            String::new()
        };
        out.push(format!(
            "warning: {what} property '{name}': no contact model in use inherits it (models in use: {}){hint}",
            if in_use.is_empty() { "none yet".to_string() } else { in_use.join(", ") }
        ));
    }
    out.join("\n")
}

/// `ball import`.
pub fn import(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["file"])?;
    let f = cur.file_name("file name")?;
    let group = if cur.try_keyword(&["group"]).is_some() {
        Some(cur.name("group")?)
    } else {
        None
    };
    cur.finish()?;
    import_file(host, cur, &crate::platform::input_file(&f), group)
}

/// `ball export`.
pub fn export(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["file"])?;
    let f = crate::platform::output_file(&cur.file_name("file name")?);
    cur.finish()?;
    let w = host.world();
    let mut s = String::from("# x y r (rpfc ball export)\n");
    for i in 0..w.balls().len() {
        s.push_str(&format!(
            "{:e} {:e} {:e}\n",
            w.balls().pos[i].x,
            w.balls().pos[i].y,
            w.balls().radius[i]
        ));
    }
    std::fs::write(&f, s)
        .map_err(|e| cur.err_word(f.clone(), format!("cannot write the file: {e}")))?;
    Ok(format!("{} balls written to {f}", w.balls().len()))
}

/// `ball list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut r = parse_optional_for(cur, Target::Ball)?;
    super::range::ask_fish(host, cur, &mut r)?;
    cur.finish()?;
    let w = host.world();
    let mut s = format!(
        "{:>8} {:>13} {:>13} {:>11} {:>13} {:>13} {:>10}\n",
        "id", "x", "y", "radius", "vx", "vy", "group"
    );
    for i in selected(&w, &r) {
        let b = &w.balls();
        s.push_str(&format!(
            "{:>8} {:>13.6e} {:>13.6e} {:>11.4e} {:>13.5e} {:>13.5e} {:>10}\n",
            b.id[i],
            b.pos[i].x,
            b.pos[i].y,
            b.radius[i],
            b.vel[i].x,
            b.vel[i].y,
            b.group_name(i)
        ));
    }
    Ok(s.trim_end().to_string())
}

/// `ball history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let k = cur.expect_keyword(&quantity::BALL.number_keywords_and_aliases())?;
    let q = quantity::BALL.number_name(k).unwrap_or(k);
    cur.expect_keyword(&["id"])?;
    let id = cur.uint("ball id")?;
    cur.finish()?;
    let mut w = host.world();
    if w.balls().index_of(id).is_none() {
        return Err(cur.err_word(id.to_string(), "no ball with this id"));
    }
    let n = w
        .add_history(name, HistSource::Ball(id, q.to_string()))
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}

/// Reads `'group' [slot 's']` (slot `Default` unless given): (slot, group).
pub fn group_slot(cur: &mut Cursor) -> Result<(String, String), CmdError> {
    let g = cur.name("group")?;
    let slot = if cur.try_keyword(&["slot"]).is_some() {
        cur.name("slot")?
    } else {
        "Default".to_string()
    };
    Ok((slot, g))
}

/// Storage indices of the balls a range selects.
pub fn selected(w: &World, r: &Range) -> Vec<usize> {
    (0..w.balls().len())
        .filter(|&i| r.matches_ball(w, i))
        .collect()
}

/// Reads `'name' value ...` pairs of surface properties.
pub fn surface_props(cur: &mut Cursor) -> Result<Vec<(String, f64)>, CmdError> {
    let mut pairs = Vec::new();
    while let Some(t) = cur.peek() {
        if let super::token::Tok::Word(w) = t {
            if w.eq_ignore_ascii_case("range") {
                break;
            }
        }
        let n = cur.name("property name")?;
        let tv = cur.peek().map(|t| t.text()).unwrap_or_default();
        let v = cur.number(&format!("property {n}"))?;
        let nl = n.to_ascii_lowercase();
        if ["kn", "ks", "fric", "rr_fric", "hz_shear", "kr", "density"].contains(&nl.as_str())
            && v < 0.0
        {
            return Err(cur.err_word(tv, format!("property {n} must be zero or positive")));
        }
        pairs.push((n, v));
    }
    if pairs.is_empty() {
        return Err(cur.err("property name and value pairs"));
    }
    Ok(pairs)
}

fn need_domain(w: &World, cur: &Cursor) -> Result<Domain, CmdError> {
    w.domain().copied().ok_or_else(|| cur.err_word("", "the model domain is not set: use 'model domain extent xmin xmax [ymin ymax]' before creating bodies"))
}

/// `ball create`.
pub fn create(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (mut id, mut radius, mut pos, mut group) = (None, None, Vec2::ZERO, None);
    let (mut px, mut py) = (None, None);
    while let Some(k) = cur.keyword(&[
        "id",
        "radius",
        "position",
        "position-x",
        "position-y",
        "group",
        "x",
        "y",
    ])? {
        match k {
            "id" => id = Some(cur.uint("id")?),
            "radius" => radius = Some(cur.nonneg("radius", true)?),
            "position" => pos = cur.vector("position")?,
            "position-x" | "x" => px = Some(cur.number("position-x")?),
            "position-y" | "y" => py = Some(cur.number("position-y")?),
            _ => group = Some(group_slot(cur)?),
        }
    }
    cur.finish()?;
    if let Some(x) = px {
        pos.x = x;
    }
    if let Some(y) = py {
        pos.y = y;
    }
    let mut w = host.world();
    let dom = need_domain(&w, cur)?;
    let size = dom.size();
    let r = radius.unwrap_or(size.x.min(size.y) / 40.0);
    if !dom.contains(pos) {
        return Err(cur.err_word(
            format!("({}, {})", pos.x, pos.y),
            "the position is outside the model domain",
        ));
    }
    let id = match id {
        Some(0) => return Err(cur.err_word("0", "ids start at 1")),
        Some(i) if w.balls().index_of(i).is_some() => {
            return Err(cur.err_word(i.to_string(), "a ball with this id already exists"))
        }
        Some(i) => i,
        None => w.balls().next_id(),
    };
    w.add_balls([NewBall {
        id,
        pos,
        radius: r,
        group,
    }]);
    Ok(String::new())
}

fn read_radius(cur: &mut Cursor) -> Result<(f64, f64), CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let lo = cur.nonneg("radius", true)?;
    let hi = if cur.next_is_number() {
        cur.nonneg("upper radius", true)?
    } else {
        lo
    };
    if lo > hi {
        return Err(cur.err_word(
            t,
            format!("the lower radius {lo} exceeds the upper radius {hi} (rmin > rmax)"),
        ));
    }
    Ok((lo, hi))
}

/// Reads the optional cutoff after `gauss` (radii below f·rlo are redrawn; default 0.1).
fn gauss_cutoff(cur: &mut Cursor) -> Result<f64, CmdError> {
    if cur.next_is_number() {
        cur.nonneg("gauss cutoff", false)
    } else {
        Ok(0.1)
    }
}

/// Reads `xmin xmax [ymin ymax]` (y bounds repeat x when omitted); each
/// pair may be written `(min,max)`.
pub fn read_box(cur: &mut Cursor) -> Result<(Vec2, Vec2), CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let (x1, x2) = cur.pair("box xmin", "box xmax")?;
    let (y1, y2) = if cur.next_is_value() {
        cur.pair("box ymin", "box ymax")?
    } else {
        (x1, x2)
    };
    if !(x2 > x1 && y2 > y1) {
        return Err(cur.err_word(t, "box bounds must be xmin xmax [ymin ymax] with max > min"));
    }
    if !((x2 - x1).is_finite() && (y2 - y1).is_finite()) {
        return Err(cur.err_word(t, "the box size must be finite"));
    }
    Ok((Vec2::new(x1, y1), Vec2::new(x2, y2)))
}

/// `ball generate`: non-overlapping balls in a box.
pub fn generate(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut number = None;
    let mut radii = Radii::default();
    let mut bx = None;
    let mut group = None;
    let mut tries: u64 = 20000;
    let mut id0 = None;
    let mut range = Range::default();
    let mut strict = false;
    while let Some(k) = cur.keyword(&[
        "number", "radius", "box", "group", "tries", "id", "gauss", "range", "strict",
    ])? {
        match k {
            "strict" => strict = true,
            "number" => number = Some(cur.uint("number")?),
            "radius" => (radii.lo, radii.hi) = read_radius(cur)?,
            "box" => bx = Some(read_box(cur)?),
            "group" => group = Some(group_slot(cur)?),
            "tries" => tries = cur.uint("tries")?,
            "id" => {
                let a = cur.uint("id")?;
                id0 = Some(a);
                // PFC's `id a b`: the balls get ids a to b, so b - a + 1 of them.
                if cur.next_is_number() {
                    let b = cur.uint("last id")?;
                    if b < a {
                        return Err(
                            cur.err_word(b.to_string(), format!("a last id of at least {a}"))
                        );
                    }
                    number.get_or_insert(b - a + 1);
                }
            }
            "gauss" => {
                radii.gauss = Some(gauss_cutoff(cur)?);
            }
            _ => range = super::range::parse_for(cur, Target::NewBall)?,
        }
    }
    cur.finish()?;
    let Some(n) = number else {
        return Err(cur.err_word(
            "",
            "missing value: expected 'number n' (how many balls to generate)",
        ));
    };
    let request = Generate {
        number: n,
        radii,
        bounds: bx,
        group,
        tries,
        first_id: id0,
        range,
        strict,
    };
    let made = host
        .world()
        .generate_balls(&request)
        .map_err(|e| cur.err_word(e.word(), e.to_string()))?;
    if made < n {
        // As PFC: the balls that fit stay, with a warning (shown in scripts too).
        host.warn(&format!(
            "ball generate: placed {made} of {n} balls (no room after {tries} tries); add 'strict' to refuse instead"
        ));
        return Ok(format!("{made} of {n} balls generated"));
    }
    Ok(format!("{n} balls generated"))
}

/// `ball distribute`: overlapping balls to a porosity.
pub fn distribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let request = distribute_request(cur)?;
    let n = host
        .world()
        .distribute_balls(&request)
        .map_err(|e| cur.err_word(e.word(), e.to_string()))?;
    Ok(format!("{n} balls distributed"))
}

/// One size bin of `ball distribute`: radii, volume fraction, group.
type Bin = (Radii, f64, Option<String>);

/// Parses the whole `ball distribute` line into a request, so every input
/// error is reported before the world is touched.
fn distribute_request(cur: &mut Cursor) -> Result<Distribute, CmdError> {
    let mut porosity = 0.16;
    let mut radii = Radii::default();
    let mut bx = None;
    let mut group = None;
    let mut bins: Vec<Bin> = Vec::new();
    let mut nbins: Option<u64> = None;
    let mut resolution = 1.0;
    let mut slot = "Default".to_string();
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&[
        "porosity",
        "radius",
        "box",
        "group",
        "number-bins",
        "bin",
        "resolution",
        "gauss",
        "range",
    ])? {
        match k {
            "porosity" => porosity = read_porosity(cur)?,
            "radius" => (radii.lo, radii.hi) = read_radius(cur)?,
            "gauss" => {
                radii.gauss = Some(gauss_cutoff(cur)?);
            }
            "box" => bx = Some(read_box(cur)?),
            "group" => {
                let (sl, g) = group_slot(cur)?;
                (slot, group) = (sl, Some(g));
            }
            "range" => range = super::range::parse_for(cur, Target::NewBall)?,
            "resolution" => resolution = cur.nonneg("resolution", true)?,
            "number-bins" => nbins = Some(cur.uint("number-bins")?),
            _ => bins.push(read_bin(cur, nbins)?),
        }
    }
    cur.finish()?;
    if let Some(nb) = nbins {
        check_bins(cur, &bins, nb)?;
    } else {
        bins.push((radii, 1.0, group.clone()));
    }
    Ok(Distribute {
        porosity,
        bins,
        group,
        slot,
        bounds: bx,
        resolution,
        range,
    })
}

/// Reads the porosity, refusing values a packing cannot have.
fn read_porosity(cur: &mut Cursor) -> Result<f64, CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let porosity = cur.number("porosity")?;
    if !(0.0..1.0).contains(&porosity) {
        return Err(cur.err_word(t, "porosity must be in [0, 1)"));
    }
    Ok(porosity)
}

/// Reads `bin i radius .. volume-fraction f [group g] [gauss c]`; the index
/// is checked against `number-bins`, which must come first.
fn read_bin(cur: &mut Cursor, nbins: Option<u64>) -> Result<Bin, CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let i = cur.uint("bin index")?;
    if nbins.is_none_or(|nb| i == 0 || i > nb) {
        return Err(cur.err_word(
            t,
            "bin index must be between 1 and number-bins (give number-bins first)",
        ));
    }
    let mut r = Radii::default();
    let mut frac = None;
    let mut g = None;
    while let Some(kk) = cur.try_keyword(&["radius", "volume-fraction", "group", "gauss"]) {
        match kk {
            "radius" => (r.lo, r.hi) = read_radius(cur)?,
            "volume-fraction" => frac = Some(cur.nonneg("volume-fraction", false)?),
            "gauss" => {
                r.gauss = Some(gauss_cutoff(cur)?);
            }
            _ => g = Some(cur.name("group")?),
        }
    }
    let Some(f) = frac else {
        return Err(cur.err_word(format!("bin {i}"), "each bin needs a volume-fraction"));
    };
    Ok((r, f, g))
}

/// Checks that all `nb` bins were given and that their volume fractions
/// make up the whole solid volume.
fn check_bins(cur: &Cursor, bins: &[Bin], nb: u64) -> Result<(), CmdError> {
    if bins.len() as u64 != nb {
        return Err(cur.err_word(
            nb.to_string(),
            format!("number-bins is {nb} but {} bins were given", bins.len()),
        ));
    }
    let sum: f64 = bins.iter().map(|b| b.1).sum();
    if (sum - 1.0).abs() > 1e-6 {
        return Err(cur.err_word(
            format!("{sum}"),
            "the volume fractions of the bins must sum to 1",
        ));
    }
    Ok(())
}

/// How `ball attribute` changes a value.
#[derive(Clone, Copy)]
enum Modifier {
    Set,
    Add,
    Multiply,
}

impl Modifier {
    fn scalar(self, old: f64, x: f64) -> f64 {
        match self {
            Modifier::Set => x,
            Modifier::Add => old + x,
            Modifier::Multiply => old * x,
        }
    }
}

/// A value given to `ball attribute`: a vector for a whole vector
/// quantity (set or add), else a number (a factor for a vector).
#[derive(Clone, Copy)]
enum AttrVal {
    S(f64),
    V(Vec2),
}

/// `ball attribute NAME [add|multiply] value ... [range ...]`, the names
/// those of the settable ball quantities ([`quantity::BALL`]).
pub fn attribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut kws = quantity::BALL.keywords(true);
    kws.push("range");
    type Op = (&'static quantity::Quantity<usize>, Part, Modifier, AttrVal);
    let mut ops: Vec<Op> = Vec::new();
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&kws)? {
        if k == "range" {
            range = super::range::parse_for(cur, Target::Ball)?;
            super::range::ask_fish(host, cur, &mut range)?;
            break;
        }
        let Some((q, part)) = quantity::BALL.find(k) else {
            return Err(cur.err_word(k, "not a ball attribute"));
        };
        let name = q.part_name(part);
        let modifier = match cur.try_keyword(&["add", "multiply", "replace"]) {
            Some("add") => Modifier::Add,
            Some("multiply") => Modifier::Multiply,
            _ => Modifier::Set,
        };
        let vector = q.is_vector() && part == Part::Whole;
        let val = if vector && !matches!(modifier, Modifier::Multiply) {
            AttrVal::V(cur.vector(name)?)
        } else {
            let t = cur.peek().map(|t| t.text()).unwrap_or_default();
            let v = cur.number(name)?;
            if matches!(modifier, Modifier::Set) && !q.bound.admits(v) {
                return Err(cur.err_word(t, format!("{name} must be {}", q.bound.wording())));
            }
            AttrVal::S(v)
        };
        ops.push((q, part, modifier, val));
    }
    cur.finish()?;
    if ops.is_empty() {
        return Err(cur.err("an attribute name and value"));
    }
    let mut w = host.world();
    let sel = selected(&w, &range);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &range, "balls"));
    }
    // Validate results first (e.g. multiply radius by -1).
    for &(q, part, m, v) in &ops {
        if let (Modifier::Multiply | Modifier::Add, AttrVal::S(x), false) = (m, v, q.is_vector()) {
            for &i in &sel {
                let nv = m.scalar((q.get)(&w, i).part(part), x);
                if !q.bound.admits(nv) {
                    return Err(cur.err_word(
                        x.to_string(),
                        format!(
                            "{} would become {nv} for ball {}",
                            q.part_name(part),
                            w.balls().id[i]
                        ),
                    ));
                }
            }
        }
    }
    for &(q, part, m, v) in &ops {
        let Some(set) = q.set else { continue };
        for &i in &sel {
            match v {
                AttrVal::V(x) => {
                    let old = match (q.get)(&w, i) {
                        quantity::Value::Vector(o) => o,
                        quantity::Value::Scalar(o) => Vec2::new(o, o),
                    };
                    let new = if matches!(m, Modifier::Add) {
                        old + x
                    } else {
                        x
                    };
                    set(&mut w, i, quantity::Value::Vector(new));
                }
                AttrVal::S(f) if q.is_vector() && part == Part::Whole => {
                    if let quantity::Value::Vector(o) = (q.get)(&w, i) {
                        set(&mut w, i, quantity::Value::Vector(o * f));
                    }
                }
                AttrVal::S(x) => {
                    let nv = m.scalar((q.get)(&w, i).part(part), x);
                    q.set_part(&mut w, i, part, nv);
                }
            }
        }
    }
    Ok(String::new())
}

fn fix_free(host: &mut dyn Host, cur: &mut Cursor, on: bool) -> Result<String, CmdError> {
    let mut bits = 0u8;
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&[
        "velocity",
        "velocity-x",
        "velocity-y",
        "spin",
        "xvelocity",
        "yvelocity",
        "range",
    ])? {
        bits |= match k {
            "velocity" => fix::VX | fix::VY,
            "velocity-x" | "xvelocity" => fix::VX,
            "velocity-y" | "yvelocity" => fix::VY,
            "spin" => fix::SPIN,
            _ => {
                range = super::range::parse_for(cur, Target::Ball)?;
                super::range::ask_fish(host, cur, &mut range)?;
                super::range::ask_fish(host, cur, &mut range)?;
                break;
            }
        };
    }
    cur.finish()?;
    if bits == 0 {
        return Err(cur.err("velocity, velocity-x, velocity-y or spin"));
    }
    let mut w = host.world();
    let sel = selected(&w, &range);
    if sel.is_empty() {
        return Ok(super::range::nothing_selected(cur, &range, "balls"));
    }
    w.set_balls_fixed(&sel, bits, on);
    Ok(String::new())
}

fn import_file(
    host: &mut dyn Host,
    cur: &Cursor,
    f: &str,
    group: Option<String>,
) -> Result<String, CmdError> {
    let text = std::fs::read_to_string(f)
        .map_err(|e| cur.err_word(f, format!("cannot read the file: {e}")))?;
    let mut new = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<&str> = line.split_whitespace().collect();
        let nums: Result<Vec<f64>, _> = v.iter().take(3).map(|s| s.parse::<f64>()).collect();
        match nums {
            Ok(n)
                if n.len() == 3
                    && v.len() == 3
                    && n.iter().all(|x| x.is_finite())
                    && n[2] > 0.0 =>
            {
                new.push((Vec2::new(n[0], n[1]), n[2]))
            }
            _ => {
                return Err(cur.err_word(
                    format!("{f}:{}", ln + 1),
                    format!("expected 'x y r' with a positive radius, got '{line}'"),
                ))
            }
        }
    }
    let mut w = host.world();
    let dom = need_domain(&w, cur)?;
    if let Some((k, _)) = new.iter().enumerate().find(|(_, (p, _))| !dom.contains(*p)) {
        return Err(cur.err_word(
            format!("{f}: ball {}", k + 1),
            "position outside the model domain",
        ));
    }
    let first = w.balls().next_id();
    w.add_balls(new.iter().enumerate().map(|(k, (p, r))| NewBall {
        id: first + k as u64,
        pos: *p,
        radius: *r,
        group: group.clone().map(|g| ("Default".to_string(), g)),
    }));
    Ok(format!("{} balls imported", new.len()))
}
