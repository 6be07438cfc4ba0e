//! Parsing of range phrases (`range id 1 10 group 'sand' not ...`).
//! Evaluation lives in [`crate::model::range`].

use super::cursor::Cursor;
use super::error::CmdError;
use crate::model::contact::ContactKind;
use crate::model::range::{Range, RangeElem};

/// Range element keywords.
pub const ELEMENTS: &[&str] = &[
    "id",
    "group",
    "position-x",
    "position-y",
    "position",
    "annulus",
    "radius",
    "contact",
    "union",
    "not",
    "x",
    "y",
];

/// Parses an optional trailing `range ...` phrase.
pub fn parse_optional(cur: &mut Cursor) -> Result<Range, CmdError> {
    if cur.try_keyword(&["range"]).is_some() {
        parse(cur)
    } else {
        Ok(Range::default())
    }
}

/// Parses range elements up to the end of the line.
pub fn parse(cur: &mut Cursor) -> Result<Range, CmdError> {
    let mut r = Range::default();
    if cur.at_end() {
        return Err(cur.err("range elements (id, group, position-x, position-y, position, annulus, radius, contact)"));
    }
    while !cur.at_end() {
        let k = cur.expect_keyword(ELEMENTS)?;
        let e = match k {
            "union" => {
                r.union = true;
                continue;
            }
            "not" => {
                match r.elems.last_mut() {
                    Some(last) => last.1 = !last.1,
                    None => return Err(cur.err_word("not", "'not' follows a range element")),
                }
                continue;
            }
            "id" => {
                let lo = cur.uint("id")?;
                let hi = if cur.next_is_number() {
                    cur.uint("id")?
                } else {
                    lo
                };
                RangeElem::Id(lo.min(hi), lo.max(hi))
            }
            "group" => {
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
                RangeElem::Group { name, slot, both }
            }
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
            "annulus" => {
                cur.expect_keyword(&["center", "centre"])?;
                let c = cur.vector("annulus center")?;
                cur.expect_keyword(&["radius"])?;
                let r1 = cur.nonneg("inner radius", false)?;
                let r2 = cur.nonneg("outer radius", false)?;
                RangeElem::Annulus(c, r1.min(r2), r1.max(r2))
            }
            "radius" => {
                let a = cur.nonneg("lower radius", false)?;
                let b = if cur.next_is_number() {
                    cur.nonneg("upper radius", false)?
                } else {
                    a
                };
                RangeElem::Radius(a.min(b), a.max(b))
            }
            _ => {
                // contact type 't' [model m] [active|inactive]
                let sub =
                    cur.expect_keyword(&["type", "model", "activity", "active", "inactive"])?;
                match sub {
                    "type" => {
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
                            match ContactKind::parse(&n) {
                                Some(k) => kinds.push(k),
                                None if kinds.is_empty() => {
                                    return Err(cur.err_word(
                                        n,
                                        "a contact type: 'ball-ball' or 'ball-facet'",
                                    ))
                                }
                                None => {
                                    cur.pos = before;
                                    break;
                                }
                            }
                        }
                        RangeElem::ContactType(kinds)
                    }
                    "model" => RangeElem::ContactModel(cur.name("contact model")?),
                    "inactive" => RangeElem::Active(false),
                    _ => RangeElem::Active(true),
                }
            }
        };
        r.elems.push((e, false));
    }
    Ok(r)
}

/// What a range is applied to (so elements that cannot apply are refused
/// instead of silently matching).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Balls.
    Ball,
    /// Walls.
    Wall,
    /// Existing contacts.
    Contact,
    /// Contacts about to be created (CMAT entries).
    NewContact,
}

/// Refuses range elements that do not apply to `target`.
pub fn check(cur: &Cursor, r: &Range, target: Target) -> Result<(), CmdError> {
    for (e, _) in &r.elems {
        let bad = match (target, e) {
            (
                Target::Ball | Target::Wall,
                RangeElem::ContactType(_) | RangeElem::ContactModel(_) | RangeElem::Active(_),
            ) => Some("contact elements apply to contacts only"),
            (Target::Wall | Target::Contact | Target::NewContact, RangeElem::Radius(..)) => {
                Some("radius applies to balls only")
            }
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
                RangeElem::Active(_) => "contact active",
                _ => "range",
            };
            return Err(cur.err_word(word, why));
        }
    }
    Ok(())
}

/// Parses an optional trailing range and checks it for `target`.
pub fn parse_optional_for(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    let r = parse_optional(cur)?;
    check(cur, &r, target)?;
    Ok(r)
}

/// Parses range elements and checks them for `target`.
pub fn parse_for(cur: &mut Cursor, target: Target) -> Result<Range, CmdError> {
    let r = parse(cur)?;
    check(cur, &r, target)?;
    Ok(r)
}
