//! `fish ...` commands: callbacks at cycle points and on events, and
//! histories of rhai functions (rhai plays FISH's part).
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};
use crate::model::records::history::HistSource;
use crate::model::Callback;

/// Events a callback can listen to.
pub const EVENTS: &[&str] = &["contact_activated", "slip_change", "bond_break"];

/// `fish callback`.
pub fn callback(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let a = cur.expect_keyword(&["add", "remove", "list"])?;
    cur.sub(a);
    if a == "list" {
        cur.finish()?;
        let w = host.world();
        let v: Vec<String> = w
            .callbacks()
            .iter()
            .map(|c| match (&c.point, &c.event) {
                (Some(p), _) => format!("@{} at {p} every {}", c.func, c.interval),
                (_, Some(e)) => format!("@{} on event {e}", c.func),
                _ => format!("@{}", c.func),
            })
            .collect();
        return Ok(v.join("\n"));
    }
    let f = cur.func("callback function")?;
    let mut point = None;
    let mut event = None;
    let mut interval = 1;
    loop {
        if cur.next_is_number() {
            point = Some(cur.number("cycle point")?);
            continue;
        }
        match cur.keyword(&["event", "interval"])? {
            Some("event") => {
                let e = cur.name("event name")?;
                let el = e.to_ascii_lowercase();
                // Built-in events and those of the registered models (plugins).
                let mut known: Vec<&str> = EVENTS.to_vec();
                {
                    let w = host.world();
                    for name in w.registry().names() {
                        if let Some(id) = w.registry().find(name) {
                            for ev in w.registry().get(id).get().events() {
                                if !known.contains(ev) {
                                    known.push(ev);
                                }
                            }
                        }
                    }
                }
                if !known.contains(&el.as_str()) {
                    return Err(cur
                        .err_word(
                            e.clone(),
                            format!("unknown event; events: {}", known.join(", ")),
                        )
                        .suggest(super::error::closest(&el, known.iter().copied())));
                }
                event = Some(el);
            }
            Some(_) => interval = cur.uint("interval")?.max(1),
            None => break,
        }
    }
    if a == "add" {
        if point.is_none() && event.is_none() {
            return Err(cur.err_word(
                "",
                "missing value: expected a cycle point (e.g. 9.0) or 'event name'",
            ));
        }
        if !host.fish_exists(&f) {
            return Err(cur.err_word(
                format!("@{f}"),
                "no function of that name is defined (FISH or rhai)",
            ));
        }
        host.world().add_callback(Callback {
            func: f,
            point,
            event,
            interval,
        });
        Ok(String::new())
    } else {
        let mut w = host.world();
        let pos = w.callbacks().iter().position(|c| {
            c.func == f
                && (point.is_none() || c.point == point)
                && (event.is_none() || c.event == event)
        });
        match pos {
            Some(i) => {
                w.remove_callback(i);
                Ok(String::new())
            }
            None => {
                // Registered at other points only: PFC scripts remove a
                // callback at a point other than the one they added it at
                // (its granular example: added at 9.0, removed at 1.0);
                // say so and keep it, rather than stop the file.
                let at: Vec<String> = w
                    .callbacks()
                    .iter()
                    .filter(|c| c.func == f)
                    .map(|c| match (c.point, &c.event) {
                        (Some(p), _) => format!("{p:?}"),
                        (None, Some(e)) => format!("event {e}"),
                        (None, None) => "?".into(),
                    })
                    .collect();
                if at.is_empty() {
                    // PFC accepts it: crack tracking (fracture.p2fis)
                    // removes its callback before adding it, in a new model.
                    Ok(format!(
                        "{}: @{f} is not registered; nothing removed",
                        cur.cmd
                    ))
                } else {
                    Ok(format!(
                        "{}: @{f} is not registered there (it is at {}); nothing removed",
                        cur.cmd,
                        at.join(", ")
                    ))
                }
            }
        }
    }
}

/// `fish history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let f = cur.func("history function")?;
    cur.finish()?;
    if !host.fish_exists(&f) && !host.fish_global_exists(&f) {
        return Err(cur.err_word(
            format!("@{f}"),
            "no function or global variable of that name is defined",
        ));
    }
    let n = host
        .world()
        .add_history(name, HistSource::Fish(f))
        .map_err(|e| cur.err_word("name", e.to_string()))?;
    Ok(format!("history '{n}'"))
}

/// `fish list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let w = host.world();
    let mut lines: Vec<String> = w
        .callbacks()
        .iter()
        .map(|c| match (&c.point, &c.event) {
            (Some(p), _) => format!("callback @{} at {p} every {}", c.func, c.interval),
            (_, Some(e)) => format!("callback @{} on event {e}", c.func),
            _ => format!("callback @{}", c.func),
        })
        .collect();
    for h in &w.histories().list {
        if let HistSource::Fish(f) = &h.source {
            lines.push(format!("history '{}' @{f}", h.name));
        }
    }
    drop(w);
    lines.extend(host.script_symbols());
    Ok(if lines.is_empty() {
        "no functions, globals, callbacks or fish histories".to_string()
    } else {
        lines.join("\n")
    })
}

/// `fish automatic-create on|off`.
pub fn automatic_create(_: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let on = cur.boolean("automatic-create")?;
    cur.finish()?;
    if !on {
        return Err(cur.err_word(
            "off",
            "rpfc's FISH always creates a variable on first use; only 'on' is available",
        ));
    }
    Ok(String::new())
}
