//! `contact ...` commands: the CMAT, models, properties and methods of
//! existing contacts, listing.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::range::{parse_optional_for, Target};
use super::token::Tok;
use super::{CmdError, Cursor, Host};
use crate::contact_models::{find_prop, PropKind, PropValue, Registry};
use crate::model::assign::PropEditError;
use crate::model::cmat::CmatSlot;
use crate::model::contact::{ContactKind, EndsType};
use crate::model::range::Range;
use crate::model::World;

const STRUCTURAL: &[&str] = &[
    "method",
    "inheritance",
    "proximity",
    "range",
    "type",
    "model",
    "property",
];

/// `contact model`.
pub fn model(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut w = host.world();
    let id = model_name(w.registry(), cur)?;
    let mut r = parse_optional_for(cur, Target::Contact)?;
    if r.has_fish() {
        drop(w);
        super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
        w = host.world();
    }
    cur.finish()?;
    let slot = CmatSlot::new(w.registry(), id);
    let sel = selected(&w, &r);
    w.install_on_contacts(&sel, &slot)
        .map_err(|e| cur.err_word("", e))?;
    Ok(format!("{} contacts assigned", sel.len()))
}

/// `contact property`.
pub fn property(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut w = host.world();
    let vals = prop_values_any(&w, cur)?;
    let mut r = parse_optional_for(cur, Target::Contact)?;
    if r.has_fish() {
        drop(w);
        super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
        w = host.world();
    }
    cur.finish()?;
    let sel = selected(&w, &r);
    w.set_contact_props(&sel, &vals).map_err(|e| match e {
        PropEditError::NoProperty { ref name, .. } => cur.err_word(name.clone(), e.to_string()),
        PropEditError::Refused { name, message } => cur.err_word(name, message),
    })?;
    Ok(format!("{} contacts changed", sel.len()))
}

/// `contact method m1 args… [m2 args…] [range …]`: the methods run in
/// order on each contact whose model has them (PFC's files run
/// `deformability` over ball–ball and ball–facet contacts alike, and `bond`
/// where only some contacts can bond); a method that no contact in the range
/// has is an error, and nothing changes.
pub fn method(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut w = host.world();
    // The names are checked against every model's methods even when the
    // range holds no contact, so a misspelt method never passes silently.
    let mut known: Vec<&'static str> = Vec::new();
    for n in w.registry().names() {
        if let Some(id) = w.registry().find(n) {
            for me in w.registry().get(id).get().methods() {
                if !known.contains(&me.name) {
                    known.push(me.name);
                }
            }
        }
    }
    let mut calls: Vec<(String, MethodArgs)> = Vec::new();
    loop {
        let mname = match cur.peek() {
            Some(Tok::Word(m)) if calls.is_empty() || is_method_name(m, &known) => m.clone(),
            _ if calls.is_empty() => return Err(cur.err("a method name (e.g. deformability)")),
            _ => break,
        };
        if super::cursor::match_keyword(&cur.cmd, &mname, &known).is_err() {
            return Err(cur
                .err_word(
                    mname.clone(),
                    format!(
                        "no contact model has a method of this name; methods: {}",
                        known.join(", ")
                    ),
                )
                .suggest(super::error::closest(&mname, known.iter().copied())));
        }
        cur.pos += 1;
        calls.push((mname, method_args(cur, &known)?));
    }
    let mut r = parse_optional_for(cur, Target::Contact)?;
    if r.has_fish() {
        drop(w);
        super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
        w = host.world();
    }
    cur.finish()?;
    let sel = selected(&w, &r);
    // Each method: the index in a model's table, None when it has none.
    let index_in = |m: &dyn crate::contact_models::ContactModel, mname: &str| {
        let names: Vec<&'static str> = m.methods().iter().map(|x| x.name).collect();
        super::cursor::match_keyword("", mname, &names)
            .ok()
            .and_then(|full| names.iter().position(|n| *n == full))
    };
    for (mname, _) in &calls {
        let models: Vec<usize> = sel
            .iter()
            .map(|&c| w.contacts().list[c].model as usize)
            .collect();
        if !models.is_empty()
            && !models
                .iter()
                .any(|&id| index_in(w.registry().get(id).get(), mname).is_some())
        {
            let mut names: Vec<&str> = models
                .iter()
                .map(|&id| w.registry().get(id).get().name())
                .collect();
            names.sort_unstable();
            names.dedup();
            return Err(cur.err_word(
                mname.clone(),
                format!(
                    "no contact in the range has a model with this method (their models: {})",
                    names.join(", ")
                ),
            ));
        }
    }
    let resolve = |k: usize, m: &dyn crate::contact_models::ContactModel| {
        let (mname, args) = &calls[k];
        match index_in(m, mname) {
            None => Ok(None),
            Some(mi) => Ok(Some((mi, resolve_args(cur, m.methods()[mi].args, args)?))),
        }
    };
    let changed = w.run_contact_methods(&sel, calls.len(), resolve, |k, e| {
        cur.err_word(calls[k].0.clone(), e)
    })?;
    Ok(format!("{changed} contacts changed"))
}

/// Whether `word` names a method of some model (it starts the next call of
/// a `contact method` line).
fn is_method_name(word: &str, known: &[&'static str]) -> bool {
    super::cursor::match_keyword("", word, known).is_ok()
}

/// `contact history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let q = cur.expect_keyword(&crate::model::quantity::CONTACT.number_keywords())?;
    cur.expect_keyword(&["id"])?;
    let id = cur.uint("contact id")?;
    cur.finish()?;
    let mut w = host.world();
    if w.contacts().index_of_id(id).is_none() {
        return Err(cur.err_word(id.to_string(), "no contact with this id (see contact list)"));
    }
    let n = w
        .add_history(
            name,
            crate::model::records::history::HistSource::Contact(id, q.to_string()),
        )
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}

/// `contact list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut r = parse_optional_for(cur, Target::Contact)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
    cur.finish()?;
    let w = host.world();
    let mut s = format!(
        "{:>7} {:<10} {:>6} {:>6} {:<8} {:>6} {:>12} {:>12} {:>12}\n",
        "id", "type", "end1", "end2", "model", "active", "gap", "Fn", "Fs"
    );
    for c in selected(&w, &r) {
        let ct = &w.contacts().list[c];
        let e2 = match ct.kind {
            ContactKind::BallBall => w.balls().id[ct.e2 as usize],
            ContactKind::BallFacet => w.walls()[ct.e2 as usize].id,
        };
        s.push_str(&format!(
            "{:>7} {:<10} {:>6} {:>6} {:<8} {:>6} {:>12.4e} {:>12.4e} {:>12.4e}\n",
            ct.id,
            ct.kind.name(),
            w.balls().id[ct.e1 as usize],
            e2,
            w.registry().get(ct.model as usize).get().name(),
            ct.active,
            ct.gap,
            ct.fn_,
            ct.fs
        ));
    }
    Ok(s.trim_end().to_string())
}

fn selected(w: &World, r: &Range) -> Vec<usize> {
    (0..w.contacts().len())
        .filter(|&c| r.matches_contact(w, c))
        .collect()
}

/// Reads an optional `inheritance on|off` right after a property value.
fn inheritance_flag(cur: &mut Cursor) -> Result<Option<bool>, CmdError> {
    let at_flag = cur
        .peek_word()
        .is_some_and(|w| w.eq_ignore_ascii_case("inheritance"));
    if !at_flag {
        return Ok(None);
    }
    let save = cur.pos;
    cur.pos += 1;
    if next_is_bool(cur) {
        cur.canon_push("inheritance");
        return Ok(Some(cur.boolean("inheritance")?));
    }
    cur.pos = save;
    Ok(None)
}

/// True when the next word is on/off/true/false.
fn next_is_bool(cur: &Cursor) -> bool {
    cur.peek_word()
        .is_some_and(|w| ["on", "off", "true", "false"].contains(&w.to_ascii_lowercase().as_str()))
}

/// Reads a model name (exact, or an alias; never a prefix).
fn model_name(reg: &Registry, cur: &mut Cursor) -> Result<usize, CmdError> {
    let n = cur.name("model name")?;
    reg.find(&n).ok_or_else(|| {
        let names = reg.names();
        cur.err_word(
            n.clone(),
            format!(
                "no contact model of this name; known models: {}",
                names.join(", ")
            ),
        )
        .suggest(super::error::closest(&n, names.iter().copied()))
    })
}

/// Reads one property value of the given kind.
fn read_value(cur: &mut Cursor, name: &str, kind: PropKind) -> Result<PropValue, CmdError> {
    Ok(match kind {
        PropKind::Vector => PropValue::Vec(cur.vector(name)?),
        PropKind::Boolean => {
            if cur.next_is_number() {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                let v = cur.number(name)?;
                if v != 0.0 && v != 1.0 {
                    return Err(cur.err_word(t, format!("{name} expects on/off (0/1)")));
                }
                PropValue::Bool(v == 1.0)
            } else {
                PropValue::Bool(cur.boolean(name)?)
            }
        }
        PropKind::Integer => {
            let t = cur.peek().map(|t| t.text()).unwrap_or_default();
            let v = cur.number(name)?;
            if v.fract() != 0.0 {
                return Err(cur.err_word(t, format!("{name} expects an integer")));
            }
            PropValue::Int(v as i64)
        }
        PropKind::Real => PropValue::Real(cur.number(name)?),
        PropKind::List(max) => {
            let mut v = Vec::new();
            while cur.next_is_number() {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                if v.len() == max {
                    return Err(cur.err_word(
                        t,
                        format!("{name} takes at most {max} values (one per Kelvin element)"),
                    ));
                }
                v.push(cur.number(name)?);
            }
            if v.is_empty() {
                return Err(cur.err(format!("one or more numbers for {name}")));
            }
            PropValue::List(v)
        }
    })
}

/// Whether the next token ends a list of property values: the end of the
/// line, a number, or a word of the slot's structure (a quoted string is a
/// property name, `'bur_knk'`).
fn is_structural(cur: &Cursor) -> bool {
    match cur.peek() {
        Some(Tok::Word(w)) => STRUCTURAL
            .iter()
            .any(|s| s.starts_with(&w.to_ascii_lowercase()) && w.len() >= 3),
        Some(Tok::Str(_)) => false,
        _ => true,
    }
}

/// `p v p v ...` for a known model.
fn prop_values(
    reg: &Registry,
    model: usize,
    cur: &mut Cursor,
) -> Result<Vec<(usize, PropValue, Option<bool>)>, CmdError> {
    let m = reg.get(model).get();
    let mut out = Vec::new();
    while !cur.at_end() && !is_structural(cur) {
        let n = cur.name("property name")?;
        let Some(pi) = find_prop(m.props(), &n) else {
            let names: Vec<&str> = m.props().iter().map(|p| p.name).collect();
            return Err(cur
                .err_word(
                    n.clone(),
                    format!(
                        "model {} has no property of this name; properties: {}",
                        m.name(),
                        names.join(", ")
                    ),
                )
                .suggest(super::error::closest(&n, names)));
        };
        let v = read_value(cur, &n, m.props()[pi].kind)?;
        let flag = inheritance_flag(cur)?;
        if flag.is_some() && m.props()[pi].inherit.is_none() {
            return Err(cur.err_word(
                "inheritance",
                format!("{n} is not an inheritable property of model {}", m.name()),
            ));
        }
        out.push((pi, v, flag));
    }
    if out.is_empty() {
        return Err(cur.err("property name and value pairs"));
    }
    Ok(out)
}

/// `p v ...` for contacts of possibly several models: kinds from the first model that has the name.
fn prop_values_any(
    w: &World,
    cur: &mut Cursor,
) -> Result<Vec<(String, PropValue, Option<bool>)>, CmdError> {
    let mut out = Vec::new();
    while !cur.at_end() && !is_structural(cur) {
        let n = cur.name("property name")?;
        let kind = w
            .registry()
            .names()
            .iter()
            .filter_map(|mn| w.registry().find(mn))
            .find_map(|id| {
                let m = w.registry().get(id).get();
                find_prop(m.props(), &n).map(|pi| m.props()[pi].kind)
            });
        let Some(kind) = kind else {
            let all: Vec<&str> = w
                .registry()
                .names()
                .iter()
                .filter_map(|mn| w.registry().find(mn))
                .flat_map(|id| w.registry().get(id).get().props().iter().map(|p| p.name))
                .collect();
            return Err(cur
                .err_word(n.clone(), "no contact model has a property of this name")
                .suggest(super::error::closest(&n, all)));
        };
        let v = read_value(cur, &n, kind)?;
        out.push((n, v, inheritance_flag(cur)?));
    }
    if out.is_empty() {
        return Err(cur.err("property name and value pairs"));
    }
    Ok(out)
}

/// A method's arguments as given: (keyword, values).
type MethodArgs = Vec<(String, Vec<f64>)>;

/// `kw v [v …] kw v …` method arguments, up to the next method name of
/// `methods`, a structural word or the end (keywords resolved later against
/// the method; values after the first fill the arguments after it, as in
/// `bond gap g1 g2`).
fn method_args(cur: &mut Cursor, methods: &[&'static str]) -> Result<MethodArgs, CmdError> {
    let mut out = Vec::new();
    while let Some(w) = cur.peek_word() {
        if ["range", "method", "property", "inheritance", "proximity"]
            .iter()
            .any(|s| s.eq_ignore_ascii_case(w))
            || is_method_name(w, methods)
        {
            break;
        }
        let k = w.to_string();
        cur.pos += 1;
        cur.canon_push(k.clone());
        let mut vals = vec![cur.number(&k)?];
        while cur.next_is_number() {
            vals.push(cur.number(&k)?);
        }
        out.push((k, vals));
    }
    Ok(out)
}

fn resolve_args(
    cur: &Cursor,
    names: &[&'static str],
    args: &MethodArgs,
) -> Result<Vec<Option<f64>>, CmdError> {
    let mut vals = vec![None; names.len()];
    for (k, vs) in args {
        let full = super::cursor::match_keyword(&cur.cmd, k, names)?;
        let i = names.iter().position(|n| *n == full).unwrap_or(0);
        if i + vs.len() > names.len() {
            return Err(cur.err_word(
                k.clone(),
                format!(
                    "{full} takes {} value(s) here, got {}",
                    names.len() - i,
                    vs.len()
                ),
            ));
        }
        for (j, v) in vs.iter().enumerate() {
            vals[i + j] = Some(*v);
        }
    }
    Ok(vals)
}

/// Parses `model NAME [property ...] [method ...] [inheritance ...]
/// [proximity d]` into a slot. Without `model`, the settings change `base`
/// (the slot `contact cmat default` already has), which keeps its model;
/// `type t`, read beforehand by [`scan_type`], is skipped wherever it is.
fn parse_slot(
    reg: &Registry,
    cur: &mut Cursor,
    base: Option<CmatSlot>,
    label: &str,
) -> Result<CmatSlot, CmdError> {
    skip_type(cur);
    let (id, mut slot) = if cur.try_keyword(&["model"]).is_some() {
        let id = model_name(reg, cur)?;
        (id, CmatSlot::new(reg, id))
    } else {
        match base {
            Some(b) => (b.model, b),
            None if label.is_empty() => return Err(cur.err("model NAME")),
            None => {
                return Err(cur.err(format!(
                    "model NAME (the {label} default has no model to keep yet)"
                )))
            }
        }
    };
    let m = reg.get(id).get();
    loop {
        skip_type(cur);
        let Some(k) = cur.try_keyword(&["property", "method", "inheritance", "proximity", "model"])
        else {
            break;
        };
        match k {
            "model" => {
                return Err(cur.err_word(
                    "model",
                    "model NAME comes before property, method, inheritance and proximity",
                ))
            }
            "property" => {
                for (pi, v, flag) in prop_values(reg, id, cur)? {
                    m.set_prop(&mut slot.row, pi, &v)
                        .map_err(|e| cur.err_word(m.props()[pi].name, e))?;
                    if pi < 64 {
                        if flag == Some(true) {
                            slot.inherit |= 1 << pi;
                        } else {
                            slot.inherit &= !(1 << pi);
                        }
                    }
                }
            }
            "method" => {
                let names: Vec<&'static str> = m.methods().iter().map(|x| x.name).collect();
                let mut first = true;
                while let Some(mname) = cur.peek_word().map(str::to_string) {
                    if !first && !is_method_name(&mname, &names) {
                        break;
                    }
                    first = false;
                    let full =
                        super::cursor::match_keyword(&cur.cmd, &mname, &names).map_err(|_| {
                            cur.err_word(
                                mname.clone(),
                                format!(
                                    "model {} has no method of this name (methods: {})",
                                    m.name(),
                                    names.join(", ")
                                ),
                            )
                        })?;
                    cur.pos += 1;
                    let mi = names.iter().position(|n| *n == full).unwrap_or(0);
                    let args = method_args(cur, &names)?;
                    let vals = resolve_args(cur, m.methods()[mi].args, &args)?;
                    // Check the arguments on a trial geometry so errors appear now.
                    let mut trial = slot.row.clone();
                    m.method(
                        &mut trial,
                        mi,
                        &vals,
                        &crate::contact_models::EndGeometry {
                            r1: 1.0,
                            r2: 1.0,
                            gap: 0.0,
                        },
                    )
                    .map_err(|e| cur.err_word(mname.clone(), e))?;
                    // Given again (on a kept slot), a method replaces its earlier call.
                    slot.methods.retain(|(i, _)| *i != mi);
                    slot.methods.push((mi, vals));
                }
                if first {
                    return Err(cur.err("a method name"));
                }
            }
            "inheritance" => {
                let n = cur.name("property name")?;
                let Some(pi) = find_prop(m.props(), &n)
                    .filter(|&pi| pi < 64 && m.props()[pi].inherit.is_some())
                else {
                    return Err(cur.err_word(
                        n,
                        format!("not an inheritable property of model {}", m.name()),
                    ));
                };
                if cur.boolean("inheritance")? {
                    slot.inherit |= 1 << pi;
                } else {
                    slot.inherit &= !(1 << pi);
                }
            }
            _ => slot.proximity = cur.nonneg("proximity", false)?,
        }
    }
    m.validate(&slot.row)
        .map_err(|e| cur.err_word("property", e))?;
    Ok(slot)
}

/// `contact cmat default|add|apply|list|remove|proximity`.
pub fn cmat(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let s = cur.expect_keyword(&[
        "default",
        "add",
        "modify",
        "apply",
        "list",
        "remove",
        "proximity",
    ])?;
    cur.sub(s);
    match s {
        "default" => cmat_default(host, cur),
        "add" => cmat_add(host, cur),
        "modify" => cmat_modify(host, cur),
        "apply" => cmat_apply(host, cur),
        "list" => cmat_list(host, cur),
        "remove" => cmat_remove(host, cur),
        _ => cmat_proximity(host, cur),
    }
}

/// Skips `type t` (read beforehand by [`scan_type`]).
fn skip_type(cur: &mut Cursor) {
    while cur
        .peek_word()
        .is_some_and(|w| super::cursor::match_keyword("", w, &["type"]).is_ok() && w.len() >= 2)
    {
        cur.pos += 2;
    }
}

/// Finds `type 'ball-ball'|'ball-facet'|'ball-pebble'|'pebble-pebble'|'pebble-facet'`
/// anywhere after the cursor (PFC accepts it before or after the model and
/// its properties); `None` when there is none. A slot's words after it are
/// never `type`, so the scan cannot mistake a value for it.
fn scan_type(cur: &Cursor) -> Result<Option<EndsType>, CmdError> {
    let mut probe = Cursor::new(cur.cmd.clone(), cur.rest());
    let mut found = None;
    while let Some(t) = probe.peek() {
        probe.pos += 1;
        let Tok::Word(w) = t else { continue };
        if w.len() < 2 || super::cursor::match_keyword("", w, &["type"]).is_err() {
            continue;
        }
        let t = probe.name("contact type")?;
        let k = EndsType::parse(&t).ok_or_else(|| {
            cur.err_word(
                t,
                "a contact type: 'ball-ball', 'ball-facet', 'ball-pebble', 'pebble-pebble' or 'pebble-facet'",
            )
        })?;
        if found.is_some_and(|f| f != k) {
            return Err(cur.err_word("type", "give one contact type (or none for all)"));
        }
        found = Some(k);
    }
    Ok(found)
}

/// `contact cmat default [type t] [model NAME] ...`: the slot used for new
/// contacts no entry matches, for one contact type or all. Without
/// `model`, each type's default keeps its model and the settings change it.
/// A pebble type without a default of its own takes its kind's (ball-ball
/// or ball-facet); a default for all types gives the pebble types their
/// kind's again.
fn cmat_default(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let one = scan_type(cur)?;
    let kinds: Vec<EndsType> = match one {
        Some(t) => vec![t],
        None => vec![EndsType::BallBall, EndsType::BallFacet],
    };
    let (reg, cmat) = {
        let w = host.world();
        (w.registry().clone(), w.cmat().clone())
    };
    let start = cur.pos;
    let mut slots = Vec::new();
    for &t in &kinds {
        cur.pos = start;
        let base = cmat.default_for(t).cloned();
        slots.push((t, parse_slot(&reg, cur, base, t.name())?));
        cur.finish()?;
    }
    let mut w = host.world();
    for (t, slot) in slots {
        w.set_cmat_default_type(t, Some(slot));
    }
    if one.is_none() {
        for t in [
            EndsType::BallPebble,
            EndsType::PebblePebble,
            EndsType::PebbleFacet,
        ] {
            if w.cmat().own_default(t).is_some() {
                w.set_cmat_default_type(t, None);
            }
        }
    }
    Ok(String::new())
}

/// `contact cmat add [i] model ... range ...`: an entry at position `i`
/// (1-based; at the end by default), so earlier entries take precedence.
fn cmat_add(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let pos = if cur.next_is_number() {
        Some(cur.uint("entry index")?)
    } else {
        None
    };
    let reg = host.world().registry().clone();
    let slot = parse_slot(&reg, cur, None, "")?;
    if cur.try_keyword(&["range"]).is_none() {
        return Err(cur.err("'range ...' (a CMAT entry needs a range)"));
    }
    let r = super::range::parse_for(cur, Target::NewContact)?;
    cur.finish()?;
    let at = pos.map_or(usize::MAX, |p| p.max(1) as usize - 1);
    host.world().insert_cmat_entry(at, slot, r);
    Ok(String::new())
}

/// `contact cmat modify i [model m] [property …] [method …] [inheritance …]
/// [proximity d] [range …]`: changes entry `i` (1-based); without `model`
/// it keeps its model and the settings change it, without `range` its
/// range. Like every CMAT change it acts on contacts made from now on.
fn cmat_modify(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let i = cur.uint("entry index")? as usize;
    let (reg, base, n) = {
        let w = host.world();
        let e = &w.cmat().entries;
        (
            w.registry().clone(),
            i.checked_sub(1)
                .and_then(|k| e.get(k))
                .map(|(s, _)| s.clone()),
            e.len(),
        )
    };
    let Some(base) = base else {
        return Err(cur.err_word(
            t,
            format!("no CMAT entry {i}: the CMAT has {n} entries (see contact cmat list)"),
        ));
    };
    let slot = parse_slot(&reg, cur, Some(base), "entry")?;
    let r = match cur.try_keyword(&["range"]) {
        Some(_) => Some(super::range::parse_for(cur, Target::NewContact)?),
        None => None,
    };
    cur.finish()?;
    host.world().modify_cmat_entry(i - 1, slot, r);
    Ok(String::new())
}

/// `contact cmat apply [range ...]`: re-assigns existing contacts, which
/// otherwise keep the model they were created with.
fn cmat_apply(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut r = parse_optional_for(cur, Target::Contact)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    w.apply_cmat(&sel).map_err(|e| cur.err_word("", e))?;
    Ok(format!("{} contacts re-assigned", sel.len()))
}

/// `contact cmat list`: the defaults per contact type (the pebble types'
/// where set or where there are clumps), then the entries in
/// the order they are tried, each with its model, properties, methods,
/// proximity and range.
fn cmat_list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let mut s = String::new();
    // The kinds' defaults first, then the pebble types'.
    for t in [
        EndsType::BallBall,
        EndsType::BallFacet,
        EndsType::BallPebble,
        EndsType::PebblePebble,
        EndsType::PebbleFacet,
    ] {
        match (w.cmat().own_default(t), t.kind()) {
            (Some(slot), k) => s.push_str(&cmat_slot_line(
                &w,
                &format!("default {}", t.name()),
                slot,
                k,
            )),
            // Said only where there are clumps to have pebble contacts.
            (None, k) if t != EndsType::BallBall && t != EndsType::BallFacet => {
                if !w.clumps().is_empty() {
                    s.push_str(&format!("default {}: as {}\n", t.name(), k.name()))
                }
            }
            (None, _) => s.push_str(&format!("default {}: null\n", t.name())),
        }
    }
    for (i, (slot, r)) in w.cmat().entries.iter().enumerate() {
        let label = format!("entry {} (range {})", i + 1, super::range::words(r));
        s.push_str(&cmat_slot_line(&w, &label, slot, ContactKind::BallBall));
    }
    s.push_str("(* = inherited from ball/wall properties when both ends have them; ");
    s.push_str("values a method sets are shown as it gives them for balls of equal radii, or a ball on a wall)");
    Ok(s)
}

/// One line of `contact cmat list`: the slot's model, its settable
/// properties (`*` marks inherited ones), its methods with their arguments,
/// and its proximity. A property a method sets (deformability's kn, ks)
/// is shown with the value the method gives a contact of `kind` between
/// equal radii (ball-ball) or a ball and a wall (ball-facet), marked by
/// the method's name, since the slot itself holds no value for it.
fn cmat_slot_line(w: &World, label: &str, slot: &CmatSlot, kind: ContactKind) -> String {
    let m = w.registry().get(slot.model).get();
    let geom = match kind {
        ContactKind::BallBall => crate::contact_models::EndGeometry {
            r1: 1.0,
            r2: 1.0,
            gap: 0.0,
        },
        ContactKind::BallFacet => crate::contact_models::EndGeometry {
            r1: 1.0,
            r2: 0.0,
            gap: 0.0,
        },
    };
    let mut given = slot.row.clone();
    let mut by: Vec<Option<&str>> = vec![None; m.props().len()];
    for (mi, vals) in &slot.methods {
        let before = given.clone();
        if m.method(&mut given, *mi, vals, &geom).is_ok() {
            for (i, b) in by.iter_mut().enumerate() {
                if m.get_prop(&before, i) != m.get_prop(&given, i) {
                    *b = Some(m.methods()[*mi].name);
                }
            }
        }
    }
    let props: Vec<String> = m
        .props()
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.read_only)
        .map(|(i, p)| match by[i] {
            Some(meth) => format!("{}={} (by {meth})", p.name, m.get_prop(&given, i)),
            None => {
                let inh = if i < 64 && slot.inherit & (1 << i) != 0 {
                    "*"
                } else {
                    ""
                };
                format!("{}{inh}={}", p.name, m.get_prop(&slot.row, i))
            }
        })
        .collect();
    let methods: Vec<String> = slot
        .methods
        .iter()
        .map(|(mi, vals)| {
            let me = &m.methods()[*mi];
            let args: Vec<String> = me
                .args
                .iter()
                .zip(vals)
                .filter_map(|(a, v)| v.map(|v| format!("{a} {v}")))
                .collect();
            format!(" method {} {}", me.name, args.join(" "))
                .trim_end()
                .to_string()
        })
        .collect();
    format!(
        "{label}: model {} {}{} proximity {}\n",
        m.name(),
        props.join(" "),
        methods.concat(),
        slot.proximity
    )
}

/// `contact cmat remove i|all`: drops one entry (1-based) or all of them;
/// the defaults stay.
fn cmat_remove(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut w = host.world();
    if cur.try_keyword(&["all"]).is_some() {
        cur.finish()?;
        w.clear_cmat_entries();
        return Ok(String::new());
    }
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let i = cur.uint("entry index")? as usize;
    cur.finish()?;
    if i == 0 || !w.remove_cmat_entry(i - 1) {
        return Err(cur.err_word(
            t,
            format!("no CMAT entry {i} (there are {})", w.cmat().entries.len()),
        ));
    }
    Ok(String::new())
}

/// `contact cmat proximity d`: the proximity of every slot at once.
fn cmat_proximity(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let d = cur.nonneg("proximity", false)?;
    cur.finish()?;
    host.world().set_cmat_proximity(d);
    Ok(String::new())
}

/// `contact group 'name' [slot s] [remove] [range ...]`: names the selected
/// contacts' group (or, with `remove`, takes them out of group `name`).
pub fn group(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = cur.name("group name")?;
    let mut remove = false;
    loop {
        match cur.try_keyword(&["remove", "slot"]) {
            Some("remove") => remove = true,
            Some(_) => {
                cur.name("slot")?;
            }
            None => break,
        }
    }
    let mut r = parse_optional_for(cur, Target::Contact)?;
    super::range::ask_fish_for(host, cur, &mut r, Target::Contact)?;
    cur.finish()?;
    let mut w = host.world();
    let sel = selected(&w, &r);
    let ids: Vec<u64> = sel
        .iter()
        .map(|&i| w.contacts().list[i].id)
        .filter(|id| !remove || w.contact_group(*id) == name)
        .collect();
    w.set_contact_group(&ids, if remove { None } else { Some(&name) });
    Ok(format!(
        "{} contacts {} group '{name}'",
        ids.len(),
        if remove { "removed from" } else { "in" }
    ))
}
