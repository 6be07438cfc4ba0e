//! `help`, and the vocabulary the shell completes from, read from the one
//! table of commands ([`super::spec::COMMANDS`]: path, usage with PFC's
//! defaults, description). A new command's help is its row there.

use super::spec::{Spec, COMMANDS};

/// Command families and their sub-commands (canonical spellings).
pub fn families() -> Vec<(&'static str, Vec<&'static str>)> {
    let mut out: Vec<(&'static str, Vec<&'static str>)> = Vec::new();
    for h in COMMANDS {
        let mut it = h.path.split(' ');
        let fam = it.next().unwrap_or("");
        let sub = it.next();
        match out.iter_mut().find(|(f, _)| *f == fam) {
            Some((_, subs)) => subs.extend(sub),
            None => out.push((fam, sub.into_iter().collect())),
        }
    }
    out
}

/// Keywords appearing in the usage of a command (for completion).
pub fn keywords(path: &str) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for h in COMMANDS.iter().filter(|h| h.path == path) {
        for w in h
            .usage
            .split(|c: char| c.is_whitespace() || c == '|' || c == '[' || c == ']' || c == ';')
        {
            let w = w.trim_matches(|c: char| c == '(' || c == ')' || c == ',');
            if w.len() > 1
                && w.chars()
                    .all(|c| c.is_ascii_lowercase() || c == '-' || c == '_')
                && !v.iter().any(|x| x == w)
            {
                v.push(w.to_string());
            }
        }
    }
    v
}

/// The help text for `words` (a prefix of a command path).
pub fn help_for(words: &[String]) -> Result<String, String> {
    // Abbreviations resolve as in commands (`help ball gen`).
    let mut words: Vec<String> = words.iter().map(|w| w.to_ascii_lowercase()).collect();
    if let Some(f) = words.first().cloned() {
        let fams: Vec<&'static str> = families().into_iter().map(|(f, _)| f).collect();
        if let Ok(full) = super::cursor::match_keyword("help", &f, &fams) {
            words[0] = full.to_string();
            let subs = super::spec::subcommands(full);
            if let Some(s) = words.get(1).cloned() {
                if let Ok(sfull) = super::cursor::match_keyword("help", &s, subs) {
                    let canon = super::spec::find(full, sfull)
                        .map_or(sfull, |r| r.path.split_once(' ').map_or(sfull, |(_, w)| w));
                    words[1] = canon.to_string();
                }
            }
        }
    }
    let key = words.join(" ");
    if key.is_empty() {
        let mut s = String::from("Command families (type 'help FAMILY' or 'help FAMILY SUB'):\n");
        for (f, subs) in families() {
            s.push_str(&format!("  {f:<8} {}\n", subs.join(", ")));
        }
        s.push_str(
            "Lines whose first word is not a command word are rhai code (docs/DESIGN.md §3).",
        );
        return Ok(s);
    }
    let exact: Vec<&Spec> = COMMANDS.iter().filter(|h| h.path == key).collect();
    if !exact.is_empty() {
        return Ok(exact
            .iter()
            .map(|h| format!("{}\n  {}", h.usage, h.text))
            .collect::<Vec<_>>()
            .join("\n"));
    }
    let under: Vec<&Spec> = COMMANDS
        .iter()
        .filter(|h| h.path.starts_with(&format!("{key} ")))
        .collect();
    if !under.is_empty() {
        return Ok(under
            .iter()
            .map(|h| format!("{}\n  {}", h.usage, h.text))
            .collect::<Vec<_>>()
            .join("\n"));
    }
    let paths: Vec<&str> = COMMANDS.iter().map(|h| h.path).collect();
    let sugg = super::error::closest(&key, paths.iter().copied());
    Err(match sugg {
        Some(s) => format!("no such command or model (did you mean '{s}'?)"),
        None => "no such command or model (a plugin's model needs its plugin loaded); type 'help' for the list".to_string(),
    })
}

/// `help MODEL`: the model's law and its property table.
pub fn model_help(m: &dyn crate::contact_models::ContactModel) -> String {
    use crate::contact_models::PropKind;
    let mut s = format!("{}\nproperties:\n", m.help());
    for p in m.props() {
        let kind = match p.kind {
            PropKind::Real => "real".to_string(),
            PropKind::Integer => "integer".to_string(),
            PropKind::Boolean => "boolean".to_string(),
            PropKind::Vector => "vector".to_string(),
            PropKind::List(n) => format!("list of up to {n} reals"),
        };
        let mut flags = Vec::new();
        if p.read_only {
            flags.push("read-only".to_string());
        }
        if p.inherit.is_some() {
            flags.push("inheritable".to_string());
        }
        if !p.alias.is_empty() {
            flags.push(format!("also '{}'", p.alias));
        }
        let flags = if flags.is_empty() {
            String::new()
        } else {
            format!(" ({})", flags.join(", "))
        };
        s.push_str(&format!("  {:<12} {kind}{flags}: {}\n", p.name, p.help));
    }
    if !m.methods().is_empty() {
        s.push_str("methods:\n");
        for me in m.methods() {
            s.push_str(&format!(
                "  {} {}: {}\n",
                me.name,
                me.args.join(" "),
                me.help
            ));
        }
    }
    s.trim_end().to_string()
}
