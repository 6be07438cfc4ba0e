//! Tab completion: the words that can follow the words typed so far.
//!
//! Command words, sub-commands and keywords come from the table of
//! commands ([`crate::command::spec`], through [`crate::command::help`]);
//! contact-model names, properties and methods from the model registry, so
//! a new command or model (a loaded plugin too) completes without changes
//! here. On a `contact` (or PFC 5 `cmat`) line, the model named after
//! `model` narrows the properties and methods to that model's, and after
//! `property` read-only properties are left out (they cannot be set).

use crate::command::help;
use crate::script::Session;

/// Words that can follow `words` (the words typed so far on the line).
pub fn candidates(session: &Session, words: &[&str]) -> Vec<String> {
    let fams = help::families();
    match words.len() {
        0 => {
            let mut v: Vec<String> = crate::command::command_words()
                .iter()
                .map(|s| s.to_string())
                .collect();
            v.push("exit".into());
            v
        }
        1 => {
            let w = words[0].to_ascii_lowercase();
            fams.iter()
                .find(|(f, _)| *f == w)
                .map(|(_, s)| s.iter().map(|x| x.to_string()).collect())
                .unwrap_or_default()
        }
        _ => {
            let first = words[0].to_ascii_lowercase();
            let contact_line = first == "contact" || first == "cmat";
            let last = words[words.len() - 1].to_ascii_lowercase();
            if contact_line && last == "model" {
                return model_names(session);
            }
            let path = format!("{} {}", first, words[1].to_ascii_lowercase());
            let mut v = help::keywords(&path);
            v.extend(
                crate::command::range::ELEMENTS
                    .iter()
                    .map(|s| s.to_string()),
            );
            v.push("range".into());
            if contact_line {
                v.extend(model_words(session, words));
            }
            v.sort();
            v.dedup();
            v
        }
    }
}

/// The names of the registered contact models.
fn model_names(session: &Session) -> Vec<String> {
    let w = session.world();
    let mut v: Vec<String> = w.registry().names().iter().map(|n| n.to_string()).collect();
    v.sort();
    v
}

/// Model names, properties, methods and method arguments for a contact
/// line: of the model named after the last `model` on the line if there is
/// one (a name the registry knows), else of every model; without read-only
/// properties once `property` has been typed.
fn model_words(session: &Session, words: &[&str]) -> Vec<String> {
    let w = session.world();
    let reg = w.registry();
    let chosen = words
        .windows(2)
        .rev()
        .filter(|p| p[0].eq_ignore_ascii_case("model"))
        .find_map(|p| reg.find(p[1]));
    let settable_only = words.iter().any(|x| x.eq_ignore_ascii_case("property"));
    let ids: Vec<usize> = match chosen {
        Some(id) => vec![id],
        None => (0..reg.len()).collect(),
    };
    let mut v = Vec::new();
    if chosen.is_none() {
        v.extend(reg.names().iter().map(|n| n.to_string()));
    }
    for id in ids {
        let m = reg.get(id).get();
        v.extend(
            m.props()
                .iter()
                .filter(|p| !(settable_only && p.read_only))
                .map(|p| p.name.to_string()),
        );
        v.extend(m.methods().iter().map(|p| p.name.to_string()));
        for me in m.methods() {
            v.extend(me.args.iter().map(|a| a.to_string()));
        }
    }
    v
}
