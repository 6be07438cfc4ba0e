//! `ball ...` commands.
//!
//! A new `ball` sub-command: add its word to `SUBS`, a match arm that
//! parses the whole line before touching the model, and a row in
//! `help::HELP`.

use super::range::{parse_optional_for, Target};
use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::ball::{fix, NewBall};
use crate::model::domain::Domain;
use crate::model::quantity::{self, Part};
use crate::model::range::Range;
use crate::model::records::history::HistSource;
use crate::model::World;
use rand::Rng;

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
    let r = parse_optional_for(cur, Target::Ball)?;
    cur.finish()?;
    let mut w = host.world();
    let kill: Vec<bool> = (0..w.balls().len())
        .map(|i| r.matches_ball(&w, i))
        .collect();
    let n = kill.iter().filter(|&&k| k).count();
    w.delete_balls(&kill);
    Ok(format!("{n} balls deleted"))
}

/// `ball group`.
pub fn group(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let (slot, g) = group_slot(cur)?;
    let r = parse_optional_for(cur, Target::Ball)?;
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
    let r = parse_optional_for(cur, Target::Ball)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    w.set_ball_props(&sel, &pairs);
    Ok(String::new())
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
    import_file(host, cur, &f, group)
}

/// `ball export`.
pub fn export(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["file"])?;
    let f = cur.file_name("file name")?;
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
    let r = parse_optional_for(cur, Target::Ball)?;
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
    let q = cur.expect_keyword(&quantity::BALL.number_keywords())?;
    cur.expect_keyword(&["id"])?;
    let id = cur.uint("ball id")?;
    cur.finish()?;
    let mut w = host.world();
    if w.balls().index_of(id).is_none() {
        return Err(cur.err_word(id.to_string(), "no ball with this id"));
    }
    let n = w
        .add_history(name, HistSource::Ball(id, q.to_string()))
        .map_err(|e| cur.err_word("name", e))?;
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

/// Radius sampler: uniform in [lo, hi], or Gaussian (mean (lo+hi)/2, std (hi−lo)/2, at least f·lo).
#[derive(Clone, Copy)]
struct Radii {
    lo: f64,
    hi: f64,
    gauss: Option<f64>,
}

impl Default for Radii {
    /// PFC's default radius range: 1.0.
    fn default() -> Self {
        Radii {
            lo: 1.0,
            hi: 1.0,
            gauss: None,
        }
    }
}

impl Radii {
    fn sample(&self, rng: &mut impl Rng) -> f64 {
        match self.gauss {
            None if self.hi > self.lo => rng.random_range(self.lo..=self.hi),
            None => self.lo,
            Some(f) => {
                let (m, s) = (0.5 * (self.lo + self.hi), 0.5 * (self.hi - self.lo));
                loop {
                    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
                    let u2: f64 = rng.random();
                    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                    let r = m + s * z;
                    if r >= f * self.lo && r > 0.0 {
                        return r;
                    }
                }
            }
        }
    }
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

/// Errors unless the box lies inside the domain.
fn box_in_domain(cur: &Cursor, dom: &Domain, lo: Vec2, hi: Vec2) -> Result<(), CmdError> {
    if dom.contains(lo) && dom.contains(hi) {
        return Ok(());
    }
    Err(cur.err_word(
        format!("box {} {} {} {}", lo.x, hi.x, lo.y, hi.y),
        format!(
            "the box must lie inside the model domain (x {} {}, y {} {})",
            dom.lo.x, dom.hi.x, dom.lo.y, dom.hi.y
        ),
    ))
}

/// Reads the optional cutoff after `gauss` (radii below f·rlo are redrawn; default 0.1).
fn gauss_cutoff(cur: &mut Cursor) -> Result<f64, CmdError> {
    if cur.next_is_number() {
        cur.nonneg("gauss cutoff", false)
    } else {
        Ok(0.1)
    }
}

/// Reads `xmin xmax [ymin ymax]` (y bounds repeat x when omitted).
pub fn read_box(cur: &mut Cursor) -> Result<(Vec2, Vec2), CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let x1 = cur.number("box xmin")?;
    let x2 = cur.number("box xmax")?;
    let (y1, y2) = if cur.next_is_number() {
        (cur.number("box ymin")?, cur.number("box ymax")?)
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

/// A grid of placed discs for overlap tests while generating.
struct PlaceGrid {
    lo: Vec2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<(Vec2, f64)>>,
}

impl PlaceGrid {
    fn new(dom: &Domain, rmax: f64) -> PlaceGrid {
        let cell = (2.0 * rmax).max(dom.size().x.min(dom.size().y) / 4096.0);
        let nx = ((dom.size().x / cell).ceil() as usize).clamp(1, 4096);
        let ny = ((dom.size().y / cell).ceil() as usize).clamp(1, 4096);
        let cell = (dom.size().x / nx as f64)
            .max(dom.size().y / ny as f64)
            .max(cell);
        PlaceGrid {
            lo: dom.lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }
    fn idx(&self, p: Vec2) -> (i64, i64) {
        (
            ((p.x - self.lo.x) / self.cell).floor() as i64,
            ((p.y - self.lo.y) / self.cell).floor() as i64,
        )
    }
    fn insert(&mut self, p: Vec2, r: f64) {
        let (i, j) = self.idx(p);
        let (i, j) = (
            i.clamp(0, self.nx as i64 - 1) as usize,
            j.clamp(0, self.ny as i64 - 1) as usize,
        );
        self.cells[j * self.nx + i].push((p, r));
    }
    fn overlaps(&self, dom: &Domain, p: Vec2, r: f64, rmax: f64) -> bool {
        let reach = ((r + rmax) / self.cell).ceil() as i64;
        let (ci, cj) = self.idx(p);
        let mut seen: Vec<usize> = Vec::new();
        for dj in -reach..=reach {
            for di in -reach..=reach {
                let (mut i, mut j) = (ci + di, cj + dj);
                if dom.periodic(0) {
                    i = i.rem_euclid(self.nx as i64);
                }
                if dom.periodic(1) {
                    j = j.rem_euclid(self.ny as i64);
                }
                if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                    continue;
                }
                let c = j as usize * self.nx + i as usize;
                if seen.contains(&c) {
                    continue;
                }
                seen.push(c);
                for &(q, rq) in &self.cells[c] {
                    if dom.delta(p, q).length() < r + rq {
                        return true;
                    }
                }
            }
        }
        false
    }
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
    while let Some(k) = cur.keyword(&[
        "number", "radius", "box", "group", "tries", "id", "gauss", "range",
    ])? {
        match k {
            "number" => number = Some(cur.uint("number")?),
            "radius" => (radii.lo, radii.hi) = read_radius(cur)?,
            "box" => bx = Some(read_box(cur)?),
            "group" => group = Some(group_slot(cur)?),
            "tries" => tries = cur.uint("tries")?,
            "id" => id0 = Some(cur.uint("id")?),
            "gauss" => {
                radii.gauss = Some(gauss_cutoff(cur)?);
            }
            _ => range = super::range::parse_for(cur, Target::Ball)?,
        }
    }
    cur.finish()?;
    let Some(n) = number else {
        return Err(cur.err_word(
            "",
            "missing value: expected 'number n' (how many balls to generate)",
        ));
    };
    let mut w = host.world();
    let dom = need_domain(&w, cur)?;
    let (lo, hi) = bx.unwrap_or((dom.lo, dom.hi));
    box_in_domain(cur, &dom, lo, hi)?;
    let rmax_new = if radii.gauss.is_some() {
        radii.hi + 4.0 * (radii.hi - radii.lo)
    } else {
        radii.hi
    };
    let rmax = w.balls().radius.iter().cloned().fold(rmax_new, f64::max);
    let mut grid = PlaceGrid::new(&dom, rmax);
    for i in 0..w.balls().len() {
        grid.insert(w.balls().pos[i], w.balls().radius[i]);
    }
    let first = id0.unwrap_or_else(|| w.balls().next_id()).max(1);
    // Existing ids in [first, first + n): look at the balls, not at every
    // requested id (n may be huge).
    let last = first.saturating_add(n);
    if let Some(&taken) = w
        .balls()
        .id
        .iter()
        .filter(|&&i| i >= first && i < last)
        .min()
    {
        return Err(cur.err_word(taken.to_string(), "a ball with this id already exists"));
    }
    // Work on a copy of the generator: nothing changes unless all balls fit.
    let mut rng = w.rng().clone();
    let mut placed: Vec<(Vec2, f64)> = Vec::new();
    let mut attempts = 0u64;
    while (placed.len() as u64) < n {
        if attempts >= tries {
            return Err(cur.err_word(
                n.to_string(),
                format!(
                    "the box cannot hold {n} balls: only {} placed after {tries} tries; nothing was created (increase 'tries', enlarge the box or reduce the radius)",
                    placed.len()
                ),
            ));
        }
        attempts += 1;
        let r = radii.sample(&mut rng);
        if hi.x - lo.x < 2.0 * r || hi.y - lo.y < 2.0 * r {
            continue;
        }
        let p = Vec2::new(
            rng.random_range(lo.x + r..=hi.x - r),
            rng.random_range(lo.y + r..=hi.y - r),
        );
        if grid.overlaps(&dom, p, r, rmax) {
            continue;
        }
        if !range.is_all() && !range.matches_point(p, r, Some(&dom)) {
            continue;
        }
        grid.insert(p, r);
        placed.push((p, r));
    }
    w.add_balls(placed.iter().enumerate().map(|(k, (p, r))| NewBall {
        id: first + k as u64,
        pos: *p,
        radius: *r,
        group: group.clone(),
    }));
    w.set_rng(rng);
    Ok(format!("{n} balls generated"))
}

/// The most balls one `ball distribute` places (per bin).
const DISTRIBUTE_LIMIT: f64 = 5.0e7;

/// `ball distribute`: overlapping balls to a porosity.
pub fn distribute(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut porosity = 0.16;
    let mut radii = Radii::default();
    let mut bx = None;
    let mut group = None;
    let mut bins: Vec<(Radii, f64, Option<String>)> = Vec::new();
    let mut nbins: Option<u64> = None;
    let mut resolution = 1.0;
    while let Some(k) = cur.keyword(&[
        "porosity",
        "radius",
        "box",
        "group",
        "number-bins",
        "bin",
        "resolution",
        "gauss",
    ])? {
        match k {
            "porosity" => {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                porosity = cur.number("porosity")?;
                if !(0.0..1.0).contains(&porosity) {
                    return Err(cur.err_word(t, "porosity must be in [0, 1)"));
                }
            }
            "radius" => (radii.lo, radii.hi) = read_radius(cur)?,
            "gauss" => {
                radii.gauss = Some(gauss_cutoff(cur)?);
            }
            "box" => bx = Some(read_box(cur)?),
            "group" => group = Some(cur.name("group")?),
            "resolution" => resolution = cur.nonneg("resolution", true)?,
            "number-bins" => nbins = Some(cur.uint("number-bins")?),
            _ => {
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
                while let Some(kk) =
                    cur.try_keyword(&["radius", "volume-fraction", "group", "gauss"])
                {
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
                    return Err(
                        cur.err_word(format!("bin {i}"), "each bin needs a volume-fraction")
                    );
                };
                bins.push((r, f, g));
            }
        }
    }
    cur.finish()?;
    if let Some(nb) = nbins {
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
    } else {
        bins.push((radii, 1.0, group.clone()));
    }
    let mut w = host.world();
    let dom = need_domain(&w, cur)?;
    let (lo, hi) = bx.unwrap_or((dom.lo, dom.hi));
    box_in_domain(cur, &dom, lo, hi)?;
    let target = (1.0 - porosity) * (hi.x - lo.x) * (hi.y - lo.y);
    let mut rng = w.rng().clone();
    let mut placed = Vec::new();
    for (r, f, g) in &bins {
        let goal = target * f;
        // Uniform radii: at least goal / (π rmax²) balls are needed; refuse
        // before placing (and allocating) them when that exceeds the limit.
        let rmax = r.hi * resolution;
        if r.gauss.is_none() && goal / (std::f64::consts::PI * rmax * rmax) > DISTRIBUTE_LIMIT {
            return Err(cur.err_word("", "too many balls for this box and radius range"));
        }
        let mut area = 0.0;
        let mut guard = 0u64;
        while area < goal {
            guard += 1;
            if guard as f64 > DISTRIBUTE_LIMIT {
                return Err(cur.err_word("", "too many balls for this box and radius range"));
            }
            let rad = r.sample(&mut rng) * resolution;
            let a = std::f64::consts::PI * rad * rad;
            let (xl, xh) = if hi.x - lo.x > 2.0 * rad {
                (lo.x + rad, hi.x - rad)
            } else {
                (lo.x, hi.x)
            };
            let (yl, yh) = if hi.y - lo.y > 2.0 * rad {
                (lo.y + rad, hi.y - rad)
            } else {
                (lo.y, hi.y)
            };
            let p = Vec2::new(rng.random_range(xl..=xh), rng.random_range(yl..=yh));
            placed.push((p, rad, g.clone().or(group.clone())));
            area += a;
        }
    }
    let first = w.balls().next_id();
    let n = placed.len();
    w.add_balls(
        placed
            .into_iter()
            .enumerate()
            .map(|(k, (p, r, g))| NewBall {
                id: first + k as u64,
                pos: p,
                radius: r,
                group: g.map(|g| ("Default".to_string(), g)),
            }),
    );
    w.set_rng(rng);
    Ok(format!("{n} balls distributed"))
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
