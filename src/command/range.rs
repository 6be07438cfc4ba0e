//! Parsing of range phrases (`range id 1 10 group 'sand' not ...`).
//! Evaluation lives in [`crate::model::range`].
//!
//! PFC's elements ([`ELEMENTS`]) are read with its abbreviation rules; a
//! word that is none of them is looked up, spelled out, in the quantity table
//! of what the range selects (`range velocity-y -1 0` for balls), so a new
//! quantity is a new range element without code here.

use super::cursor::Cursor;
use super::error::CmdError;
use crate::model::quantity;
use crate::model::range::{Range, RangeElem};

/// Range element keywords.
pub const ELEMENTS: &[&str] = &[
    "id",
    "group",
    "position-x",
    "position-y",
    "position",
    "annulus",
    "circle",
    "polygon",
    "geometry",
    "geometry-space",
    "radius",
    "set",
    "fish",
    "contact",
    "union",
    "not",
    "x",
    "y",
];

/// Parses an optional trailing `range ...` phrase selecting `target`.
fn parse_optional(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    if cur.try_keyword(&["range"]).is_some() {
        parse(cur, target)
    } else {
        Ok(Range::default())
    }
}

/// Parses range elements selecting `target` up to the end of the line.
fn parse(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    let mut r = Range::default();
    if cur.at_end() {
        return Err(cur.err("range elements (id, group, position-x, position-y, position, annulus, circle, polygon, geometry, radius, set, contact, or a quantity)"));
    }
    while !cur.at_end() {
        let k = match cur.keyword(ELEMENTS) {
            Ok(k) => k,
            Err(mut e) => match quantity_element(cur, target)? {
                Some(q) => {
                    r.elems.push((q, false));
                    continue;
                }
                None => {
                    if let Some((kind, t)) = table(target) {
                        if e.expected.starts_with("unknown") {
                            let words = t.keywords(false).join(", ");
                            e.expected += &format!("; or a {kind} quantity: {words}");
                        }
                    }
                    return Err(e);
                }
            },
        };
        let e = match k {
            Some("union") => {
                r.union = true;
                continue;
            }
            Some("not") => {
                negate_last(cur, &mut r)?;
                continue;
            }
            Some(k) => element(cur, k)?,
            None => break,
        };
        r.elems.push((e, false));
    }
    Ok(r)
}

/// The quantity table of what a range selects, with its name for messages
/// (none for objects not yet created).
fn table(target: Target) -> Option<(&'static str, &'static quantity::Table<usize>)> {
    match target {
        Target::Ball => Some(("ball", &quantity::BALL)),
        Target::Wall => Some(("wall", &quantity::WALL)),
        Target::Contact => Some(("contact", &quantity::CONTACT)),
        Target::Clump => Some(("clump", &quantity::CLUMP)),
        Target::NewBall | Target::NewContact => None,
    }
}

/// `<quantity> lo hi` when the next word names a number of `target`'s
/// quantity table (exactly or by an alias); `None` leaves the word alone.
fn quantity_element(cur: &mut Cursor, target: Target) -> Result<Option<RangeElem>, CmdError> {
    let Some(word) = cur.peek_word() else {
        return Ok(None);
    };
    let Some((_, table)) = table(target) else {
        let known = quantity::BALL.find(word).or(quantity::CONTACT.find(word));
        return match known {
            Some(_) => Err(cur.err_word(
                word,
                "a quantity selects existing objects; a range of new balls or contacts selects by position, radius, group or contact type",
            )),
            None => Ok(None),
        };
    };
    let Some((q, part)) = table.find(word) else {
        return Ok(None);
    };
    let name = q.part_name(part);
    cur.pos += 1;
    cur.canon_push(name);
    let a = cur.number(&format!("lower {name}"))?;
    if name == "gap" && !cur.next_is_number() {
        // PFC's `gap g`: gaps up to g, as `contact method bond gap g`.
        return Ok(Some(gap_upto(a)));
    }
    let b = cur.number(&format!("upper {name}"))?;
    Ok(Some(RangeElem::Quantity {
        name: name.to_string(),
        lo: a.min(b),
        hi: a.max(b),
    }))
}

/// `not` flips the element before it, so it cannot come first.
fn negate_last(cur: &Cursor, r: &mut Range) -> Result<(), CmdError> {
    match r.elems.last_mut() {
        Some(last) => last.1 = !last.1,
        None => return Err(cur.err_word("not", "'not' follows a range element")),
    }
    Ok(())
}

/// The arguments of element keyword `k` (not `union` or `not`); bounds
/// given in either order are sorted.
fn element(cur: &mut Cursor, k: &str) -> Result<RangeElem, CmdError> {
    Ok(match k {
        "id" => {
            let lo = cur.uint("id")?;
            let hi = if cur.next_is_number() {
                cur.uint("id")?
            } else {
                lo
            };
            RangeElem::Id(lo.min(hi), lo.max(hi))
        }
        "group" => group(cur)?,
        "position-x" | "x" => {
            let (a, b) = (cur.number("lower x")?, cur.number("upper x")?);
            RangeElem::PositionX(a.min(b), a.max(b))
        }
        "position-y" | "y" => {
            let (a, b) = (cur.number("lower y")?, cur.number("upper y")?);
            RangeElem::PositionY(a.min(b), a.max(b))
        }
        "position" => {
            let a = cur.vector("first corner")?;
            let b = cur.vector("second corner")?;
            RangeElem::Position(a, b)
        }
        "annulus" => annulus(cur)?,
        "geometry" | "geometry-space" => geometry(cur)?,
        "circle" => circle(cur)?,
        "polygon" => polygon(cur)?,
        "fish" => RangeElem::Fish {
            func: cur.func("range function")?,
            ids: Default::default(),
        },
        "set" => match cur.expect_keyword(&["id", "name"])? {
            "id" => {
                let id = cur.uint("set id")?;
                RangeElem::Id(id, id)
            }
            _ => RangeElem::Name(cur.name("wall name")?),
        },
        "radius" => {
            let a = cur.nonneg("lower radius", false)?;
            let b = if cur.next_is_number() {
                cur.nonneg("upper radius", false)?
            } else {
                a
            };
            RangeElem::Radius(a.min(b), a.max(b))
        }
        _ => contact(cur)?,
    })
}

/// `geometry 's' [count odd|even|n] [odd|even] [gap g]`: inside the set's
/// closed outlines by default (`count odd`); `gap g` alone: within g of its
/// edges; both: either.
fn geometry(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    let set = cur.name("geometry set name")?;
    if let Some(names) = &cur.geometry_sets {
        if !names.iter().any(|n| n.eq_ignore_ascii_case(&set)) {
            return Err(cur.err_word(set, super::geometry::unknown_set(names)));
        }
    }
    use crate::model::geometry::Count;
    let (mut count, mut gap) = (None, None);
    while let Some(k) = cur.try_keyword(&["count", "odd", "even", "gap"]) {
        match k {
            "odd" => count = Some(Count::Odd),
            "even" => count = Some(Count::Even),
            "gap" => gap = Some(cur.nonneg("gap", false)?),
            _ => {
                count = Some(if cur.next_is_number() {
                    Count::Exactly(cur.uint("crossing count")? as u32)
                } else {
                    match cur.expect_keyword(&["odd", "even"])? {
                        "odd" => Count::Odd,
                        _ => Count::Even,
                    }
                })
            }
        }
    }
    if gap.is_none() && count.is_none() {
        count = Some(Count::Odd);
    }
    Ok(RangeElem::Geometry { set, count, gap })
}

/// `group 'name' [slot s] [matches 1|2]`: `matches 2` asks both ends of a
/// contact to be in the group, where one is enough by default.
fn group(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    let name = cur.name("group")?;
    let mut slot = None;
    let mut both = false;
    loop {
        match cur.try_keyword(&["slot", "matches"]) {
            Some("slot") => slot = Some(cur.name("slot")?),
            Some(_) => {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                match cur.uint("matches")? {
                    1 => both = false,
                    2 => both = true,
                    _ => return Err(cur.err_word(t, "matches takes 1 or 2")),
                }
            }
            None => break,
        }
    }
    Ok(RangeElem::Group { name, slot, both })
}

/// `annulus center (x, y) radius r1 r2`: the ring between the radii.
fn annulus(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    cur.expect_keyword(&["center", "centre"])?;
    let c = cur.vector("annulus center")?;
    cur.expect_keyword(&["radius"])?;
    let r1 = cur.nonneg("inner radius", false)?;
    let r2 = cur.nonneg("outer radius", false)?;
    Ok(RangeElem::Annulus(c, r1.min(r2), r1.max(r2)))
}

/// `circle [center|position (x, y)] radius r`: the disc (centre default the
/// origin), an annulus from 0.
fn circle(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    let mut c = crate::math::Vec2::ZERO;
    let mut r = None;
    while let Some(k) = cur.try_keyword(&["center", "centre", "position", "radius"]) {
        match k {
            "radius" => r = Some(cur.nonneg("circle radius", false)?),
            _ => c = cur.vector("circle center")?,
        }
    }
    match r {
        Some(r) => Ok(RangeElem::Annulus(c, 0.0, r)),
        None => Err(cur.err("radius r (range circle [center x y] radius r)")),
    }
}

/// `polygon x1 y1 x2 y2 x3 y3 ...` (or `(x,y)` vertices): at least three.
fn polygon(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    let mut v = Vec::new();
    while cur.next_is_value() {
        v.push(cur.vector("polygon vertex")?);
    }
    if v.len() < 3 {
        return Err(cur.err_word(
            "polygon",
            format!(
                "a polygon needs at least three vertices x1 y1 x2 y2 x3 y3 (got {})",
                v.len()
            ),
        ));
    }
    Ok(RangeElem::Polygon(v))
}

/// Contacts whose gap is at most `g` (PFC's one-value `gap g`).
fn gap_upto(g: f64) -> RangeElem {
    RangeElem::Quantity {
        name: "gap".into(),
        lo: f64::MIN,
        hi: g,
    }
}

/// `contact type t.. | model m | gap g1 [g2] | active | inactive | activity`.
fn contact(cur: &mut Cursor) -> Result<RangeElem, CmdError> {
    let sub = cur.expect_keyword(&["type", "model", "gap", "activity", "active", "inactive"])?;
    Ok(match sub {
        "type" => RangeElem::ContactType(contact_types(cur)?),
        "gap" => {
            let a = cur.number("gap")?;
            if cur.next_is_number() {
                let b = cur.number("upper gap")?;
                RangeElem::Quantity {
                    name: "gap".into(),
                    lo: a.min(b),
                    hi: a.max(b),
                }
            } else {
                gap_upto(a)
            }
        }
        "model" => RangeElem::ContactModel(cur.name("contact model")?),
        "inactive" => RangeElem::Active(false),
        _ => RangeElem::Active(true),
    })
}

/// One or more contact types after `contact type`; the list ends at the
/// first word that is not one, which is left for the next element.
fn contact_types(cur: &mut Cursor) -> Result<Vec<crate::model::contact::EndsType>, CmdError> {
    let mut kinds = Vec::new();
    loop {
        let before = cur.pos;
        let n = match cur.name("contact type") {
            Ok(n) => n,
            Err(e) if kinds.is_empty() => return Err(e),
            Err(_) => {
                cur.pos = before;
                break;
            }
        };
        match crate::model::contact::EndsType::parse(&n) {
            Some(k) => kinds.push(k),
            None if kinds.is_empty() => {
                return Err(cur.err_word(
                    n,
                    "a contact type: 'ball-ball', 'ball-pebble', 'pebble-pebble', 'ball-facet' or 'pebble-facet'",
                ))
            }
            None => {
                cur.pos = before;
                break;
            }
        }
    }
    Ok(kinds)
}

/// What a range is applied to (so elements that cannot apply are refused
/// instead of silently matching).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Balls.
    Ball,
    /// Balls about to be generated (position and radius only).
    NewBall,
    /// Walls.
    Wall,
    /// Existing contacts.
    Contact,
    /// Contacts about to be created (CMAT entries).
    NewContact,
    /// Clumps (by id, group and centroid position).
    Clump,
}

/// Refuses range elements that do not apply to `target`.
pub fn check(cur: &Cursor, r: &Range, target: Target) -> Result<(), CmdError> {
    for (e, _) in &r.elems {
        let bad = match (target, e) {
            (
                Target::Ball | Target::NewBall | Target::Wall | Target::Clump,
                RangeElem::ContactType(_) | RangeElem::ContactModel(_) | RangeElem::Active(_),
            ) => Some("contact elements apply to contacts only"),
            (Target::Clump, RangeElem::Radius(..)) => Some("radius applies to balls only"),
            (Target::Wall | Target::Contact | Target::NewContact, RangeElem::Radius(..)) => {
                Some("radius applies to balls only")
            }
            (t, RangeElem::Name(_)) if t != Target::Wall => {
                Some("set name selects walls by name; use group for other objects")
            }
            (Target::NewBall | Target::NewContact, RangeElem::Fish { .. }) => Some(
                "range fish selects existing balls, walls or contacts (the function gets each and returns true or false)",
            ),
            (
                Target::NewContact,
                RangeElem::Id(..) | RangeElem::ContactModel(_) | RangeElem::Active(_),
            ) => Some("a CMAT range selects new contacts by group, position or contact type only"),
            _ => None,
        };
        if let Some(why) = bad {
            let word = match e {
                RangeElem::Id(..) => "id",
                RangeElem::Radius(..) => "radius",
                RangeElem::ContactType(_) => "contact type",
                RangeElem::ContactModel(_) => "contact model",
                RangeElem::Name(_) => "set name",
                RangeElem::Fish { .. } => "fish",
                RangeElem::Active(_) => "contact active",
                _ => "range",
            };
            return Err(cur.err_word(word, why));
        }
    }
    Ok(())
}

/// A range as the words that select it (`group 'sand' position-x 0 1`),
/// for listings.
pub fn words(r: &Range) -> String {
    let v = |p: crate::math::Vec2| format!("({},{})", p.x, p.y);
    let mut out: Vec<String> = Vec::new();
    for (e, not) in &r.elems {
        let mut t = match e {
            RangeElem::Id(a, b) if a == b => format!("id {a}"),
            RangeElem::Id(a, b) => format!("id {a} {b}"),
            RangeElem::Group { name, slot, both } => {
                let mut t = format!("group '{name}'");
                if let Some(sl) = slot {
                    t += &format!(" slot '{sl}'");
                }
                if *both {
                    t += " matches 2";
                }
                t
            }
            RangeElem::PositionX(a, b) => format!("position-x {a} {b}"),
            RangeElem::PositionY(a, b) => format!("position-y {a} {b}"),
            RangeElem::Position(a, b) => format!("position {} {}", v(*a), v(*b)),
            RangeElem::Annulus(c, 0.0, r2) => format!("circle center {} radius {r2}", v(*c)),
            RangeElem::Annulus(c, r1, r2) => {
                format!("annulus center {} radius {r1} {r2}", v(*c))
            }
            RangeElem::Radius(a, b) => format!("radius {a} {b}"),
            RangeElem::Polygon(p) => {
                let pts: Vec<String> = p.iter().map(|q| v(*q)).collect();
                format!("polygon {}", pts.join(" "))
            }
            RangeElem::Name(n) => format!("set name '{n}'"),
            RangeElem::Geometry { set, count, gap } => {
                let mut t = format!("geometry '{set}'");
                if let Some(c) = count {
                    t += &format!(" {}", c.words());
                }
                if let Some(g) = gap {
                    t += &format!(" gap {g}");
                }
                t
            }
            RangeElem::Fish { func, .. } => format!("fish @{func}"),
            RangeElem::ContactType(k) => {
                let names: Vec<&str> = k.iter().map(|k| k.name()).collect();
                format!("contact type {}", names.join(" "))
            }
            RangeElem::ContactModel(m) => format!("contact model {m}"),
            RangeElem::Active(true) => "contact active".to_string(),
            RangeElem::Active(false) => "contact inactive".to_string(),
            RangeElem::Quantity { name, lo, hi } => format!("{name} {lo} {hi}"),
        };
        if *not {
            t += " not";
        }
        out.push(t);
    }
    if r.union {
        out.push("union".to_string());
    }
    if out.is_empty() {
        "everything".to_string()
    } else {
        out.join(" ")
    }
}

/// The output of a command that selected no object (`what`: "balls"): says
/// whether its range matched none or there are none at all.
pub fn nothing_selected(cur: &Cursor, r: &Range, what: &str) -> String {
    if r.is_all() {
        format!("{}: there are no {what}", cur.cmd)
    } else {
        format!("{}: the range matched no {what}", cur.cmd)
    }
}

/// Parses an optional trailing range and checks it for `target`.
pub fn parse_optional_for(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    let r = parse_optional(cur, target)?;
    check(cur, &r, target)?;
    Ok(r)
}

/// Parses range elements and checks them for `target`.
pub fn parse_for(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    let r = parse(cur, target)?;
    check(cur, &r, target)?;
    Ok(r)
}

/// Asks the function of each `range fish @f` element about every object
/// of the command's kind (balls, walls or contacts; true or a non-zero
/// number selects it), before the command locks the model to select;
/// without such an element nothing is called.
pub fn ask_fish(host: &mut dyn super::Host, cur: &Cursor, r: &mut Range) -> Result<(), CmdError> {
    ask_fish_for(host, cur, r, Target::Ball)
}

/// [`ask_fish`] for the objects of `target`.
pub fn ask_fish_for(
    host: &mut dyn super::Host,
    cur: &Cursor,
    r: &mut Range,
    target: Target,
) -> Result<(), CmdError> {
    for (e, _) in r.elems.iter_mut() {
        let RangeElem::Fish { func, ids } = e else {
            continue;
        };
        if !host.fish_exists(func) {
            return Err(cur.err_word(
                format!("@{func}"),
                "no function of that name is defined (FISH or rhai)",
            ));
        }
        let (kind, all): (&str, Vec<u64>) = {
            let w = host.world();
            match target {
                Target::Wall => ("wall", w.walls().iter().map(|x| x.id).collect()),
                Target::Contact => ("contact", w.contacts().list.iter().map(|c| c.id).collect()),
                Target::Clump => ("clump", w.clumps().id.clone()),
                _ => ("ball", w.balls().id.clone()),
            }
        };
        ids.clear();
        for id in all {
            let v = host
                .fish_object_number(func, kind, id)
                .map_err(|m| cur.err_word(format!("@{func}"), m))?;
            if v != 0.0 {
                ids.insert(id);
            }
        }
    }
    Ok(())
}
