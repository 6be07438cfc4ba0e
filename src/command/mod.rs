//! The PFC command language: tokens, the keyword cursor, range phrases, one
//! module per command family, help text.
//!
//! Every command parses and validates its whole line first and only then
//! changes the model, so a failing command leaves the model as it was
//! (`model cycle`/`model solve` stop at the end of the last completed cycle).
//! Commands that need the script engine (callbacks, fish histories, `program
//! call`, progress, Ctrl-C) reach it through the [`Host`] trait.
//!
//! Adding a command: write `fn name(host, cur) -> Result<String, CmdError>`
//! in its family module, add it to the family's sub-command table, and add a
//! row to [`help::HELP`].

pub mod ball;
pub mod contact;
pub mod cursor;
pub mod error;
pub mod fish;
pub mod help;
pub mod history;
pub mod measure;
pub mod model;
pub mod plot;
pub mod program;
pub mod range;
pub mod token;
pub mod wall;

use crate::model::World;
pub use cursor::Cursor;
pub use error::CmdError;
use std::sync::MutexGuard;
use token::Tok;

/// What commands need from their surroundings (the script session).
pub trait Host {
    /// The model, locked.
    fn world(&self) -> MutexGuard<'_, World>;
    /// Runs a point callback.
    fn call_point(&mut self, func: &str) -> Result<(), String>;
    /// Runs an event callback with the contact id and the event value.
    fn call_event(&mut self, func: &str, contact_id: u64, value: Option<f64>)
        -> Result<(), String>;
    /// Calls a function and returns its value as a number (fish history).
    fn fish_number(&mut self, func: &str) -> Result<f64, String>;
    /// Calls a function and returns whether it asks to stop (fish-halt).
    fn fish_truthy(&mut self, func: &str) -> Result<bool, String>;
    /// Whether a rhai function of that name exists (any arity).
    fn fish_exists(&self, func: &str) -> bool;
    /// Runs a script or command file.
    fn run_file(&mut self, path: &str) -> Result<(), String>;
    /// Echo of command lines on or off.
    fn set_echo(&mut self, on: bool);
    /// Ctrl-C was pressed (and clears the flag when `clear`).
    fn interrupted(&mut self, clear: bool) -> bool;
    /// Progress of a long run: `total` cycles (None: unknown), `done` so far.
    fn progress(&mut self, done: u64, total: Option<u64>, ratio: f64, finished: bool);
    /// rhai globals holding plain values, for `model save`.
    fn globals_to_json(&self) -> serde_json::Value;
    /// Restores rhai globals from a save.
    fn globals_from_json(&mut self, v: &serde_json::Value) -> Result<(), String>;
    /// Shows a warning raised while cycling (default: standard error).
    fn warn(&mut self, msg: &str) {
        eprintln!("warning: {msg}");
    }
    /// Calls a function with a ball handle and returns a number (`plot ... color @f`).
    fn fish_ball_number(&mut self, func: &str, _ball_id: u64) -> Result<f64, String> {
        Err(format!(
            "@{func}: functions of a ball need the script engine"
        ))
    }
}

/// The loop's hooks for a command's host: the world behind the host's
/// lock, script code through the host.
struct HostHooks<'h>(&'h mut dyn Host);

impl crate::model::run::RunHooks for HostHooks<'_> {
    type World<'a>
        = MutexGuard<'a, World>
    where
        Self: 'a;
    fn world(&mut self) -> MutexGuard<'_, World> {
        self.0.world()
    }
    fn call_point(&mut self, func: &str) -> Result<(), String> {
        self.0.call_point(func)
    }
    fn call_event(&mut self, func: &str, id: u64, value: Option<f64>) -> Result<(), String> {
        self.0.call_event(func, id, value)
    }
    fn fish_number(&mut self, func: &str) -> Result<f64, String> {
        self.0.fish_number(func)
    }
    fn fish_truthy(&mut self, func: &str) -> Result<bool, String> {
        self.0.fish_truthy(func)
    }
    fn interrupted(&mut self) -> bool {
        self.0.interrupted(true)
    }
    fn progress(&mut self, p: &crate::model::run::Progress) {
        self.0.progress(p.done, p.total, p.ratio, p.finished)
    }
    fn warn(&mut self, msg: &str) {
        self.0.warn(msg)
    }
}

/// Runs cycles for command `cmd` (`model cycle`, `model solve`) through the
/// loop of [`crate::model::run`]; returns the cycles taken.
pub fn run_cycles(
    host: &mut dyn Host,
    cmd: &str,
    spec: &crate::model::run::RunSpec,
) -> Result<u64, CmdError> {
    crate::model::run::run(&mut HostHooks(host), spec)
        .map_err(|e| CmdError::new(cmd, e.word(), e.to_string()))
}

/// Top-level command words (DESIGN §3), including PFC 5 spellings.
pub const COMMAND_WORDS: &[&str] = &[
    "model", "ball", "wall", "clump", "contact", "measure", "history", "program", "plot", "fish",
    "help", "new", "cycle", "step", "solve", "set", "cmat", "domain", "save", "restore", "calm",
    "title",
];

/// Rewrites PFC 5 spellings to PFC 7 ones.
fn pfc5(toks: &mut Vec<Tok>) {
    let Some(Tok::Word(w)) = toks.first() else {
        return;
    };
    let w = w.to_ascii_lowercase();
    let prefix: Option<&[&str]> = match w.as_str() {
        "new" | "cycle" | "step" | "solve" | "domain" | "save" | "restore" | "calm" | "title" => {
            Some(&["model"])
        }
        "cmat" => Some(&["contact"]),
        _ => None,
    };
    if let Some(p) = prefix {
        for (i, s) in p.iter().enumerate() {
            toks.insert(i, Tok::Word(s.to_string()));
        }
        return;
    }
    if w == "set" && toks.len() >= 2 {
        let sub = match &toks[1] {
            Tok::Word(s) => s.to_ascii_lowercase(),
            _ => return,
        };
        toks[0] = Tok::Word("model".into());
        if sub.starts_with("timestep") {
            toks.insert(1, Tok::Word("mechanical".into()));
            if let Some(Tok::Word(m)) = toks.get(3) {
                if m.eq_ignore_ascii_case("auto") {
                    toks[3] = Tok::Word("automatic".into());
                }
            }
        }
    }
}

/// Executes one command line; returns the text it prints.
pub fn execute(host: &mut dyn Host, line: &str) -> Result<String, CmdError> {
    let mut toks = token::tokenize("command", line)?;
    if toks.is_empty() {
        return Ok(String::new());
    }
    pfc5(&mut toks);
    let mut cur = Cursor::new("", &toks);
    let fam = match cur.peek() {
        Some(Tok::Word(w)) => cursor::match_keyword("command", w, &FAMILIES)?,
        Some(t) => {
            return Err(CmdError::new(
                "command",
                t.text(),
                "a command word (model, ball, wall, contact, ...)",
            ))
        }
        None => return Ok(String::new()),
    };
    cur.pos += 1;
    cur.canon_push(fam);
    cur.cmd = fam.to_string();
    match fam {
        "model" => model::run(host, &mut cur),
        "ball" => ball::run(host, &mut cur),
        "wall" => wall::run(host, &mut cur),
        "contact" => contact::run(host, &mut cur),
        "measure" => measure::run(host, &mut cur),
        "history" => history::run(host, &mut cur),
        "fish" => fish::run(host, &mut cur),
        "program" => program::run(host, &mut cur),
        "plot" => plot::run(host, &mut cur),
        "help" => {
            let mut words = Vec::new();
            while let Some(t) = cur.peek() {
                words.push(match t {
                    Tok::Word(w) | Tok::Str(w) => w.clone(),
                    t => t.text(),
                });
                cur.pos += 1;
            }
            // `help burger`, `help contact model burger`: the model's own text.
            let name = match words.as_slice() {
                [m] => Some(m.clone()),
                [c, m, n] if c.starts_with("cont") && m.starts_with("mod") => Some(n.clone()),
                _ => None,
            };
            if let Some(n) = name {
                let w = host.world();
                if let Some(id) = w.registry().find(&n) {
                    return Ok(help::model_help(w.registry().get(id).get()));
                }
            }
            help::help_for(&words).map_err(|e| CmdError::new("help", words.join(" "), e))
        }
        "clump" => Err(CmdError::new(
            fam,
            fam,
            "not available in this version of rpfc (clumps are a coming issue)",
        )),
        _ => Err(CmdError::new("command", fam, "unknown command")),
    }
}

/// Canonical form of a command line (PFC 7 spelling, command path in full),
/// for tests and logs. Parses the line without running it: the PFC 5
/// spelling is rewritten and the family and sub-command are expanded (from
/// the same tables the executor uses); the other tokens are kept as written
/// (comments removed).
pub fn canonical(line: &str) -> Result<String, CmdError> {
    let mut toks = token::tokenize("command", line)?;
    pfc5(&mut toks);
    let mut out = Vec::new();
    let mut it = toks.iter();
    if let Some(Tok::Word(w)) = it.next() {
        let fam = cursor::match_keyword("command", w, &FAMILIES)?;
        out.push(fam.to_string());
        let subs = subcommands(fam);
        if !subs.is_empty() {
            if let Some(Tok::Word(s)) = it.next() {
                out.push(cursor::match_keyword(fam, s, subs)?.to_string());
            }
        }
    }
    out.extend(it.map(|t| t.text()));
    Ok(out.join(" "))
}

/// The sub-commands a family's executor accepts (empty for `help` and the
/// families not available yet).
pub fn subcommands(fam: &str) -> &'static [&'static str] {
    match fam {
        "model" => model::SUBS,
        "ball" => ball::SUBS,
        "wall" => wall::SUBS,
        "contact" => contact::SUBS,
        "measure" => measure::SUBS,
        "history" => history::SUBS,
        "fish" => fish::SUBS,
        "program" => program::SUBS,
        "plot" => plot::SUBS,
        _ => &[],
    }
}

const FAMILIES: [&str; 11] = [
    "model", "ball", "wall", "clump", "contact", "measure", "history", "program", "plot", "fish",
    "help",
];

/// Reads the sub-command of a family.
pub fn sub(cur: &mut Cursor, subs: &[&'static str]) -> Result<&'static str, CmdError> {
    let s = cur.expect_keyword(subs)?;
    cur.sub(s);
    Ok(s)
}
