//! The PFC command language: tokens, the keyword cursor, range phrases, the
//! one table of commands ([`spec`]), one module per command family, help.
//!
//! Every command parses and validates its whole line first and only then
//! changes the model through `World` methods, so a failing command leaves
//! the model as it was (`model cycle`/`model solve` stop at the end of the
//! last completed cycle). Errors of the model's own come back typed and are
//! turned into a [`CmdError`] naming the command, the word and what was
//! expected here. Commands that need the script engine (callbacks, fish
//! histories, `program call`, progress, Ctrl-C) reach it through [`Host`].
//!
//! Adding a command: a function in its family module and a row in
//! [`spec::COMMANDS`] (see [`spec`]).

pub mod ball;
pub mod clump;
pub mod contact;
pub mod cursor;
pub mod error;
pub mod fish;
pub mod fracture;
pub mod geometry;
pub mod help;
pub mod history;
pub mod measure;
pub mod model;
pub mod plot;
pub mod program;
pub mod range;
pub mod spec;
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
    /// Runs an event callback with the contact id and the event's values.
    fn call_event(&mut self, func: &str, contact_id: u64, values: &[f64]) -> Result<(), String>;
    /// Calls a function and returns its value as a number (fish history).
    fn fish_number(&mut self, func: &str) -> Result<f64, String>;
    /// Calls a function and returns whether it asks to stop (fish-halt).
    fn fish_truthy(&mut self, func: &str) -> Result<bool, String>;
    /// Whether a rhai function of that name exists (any arity).
    fn fish_exists(&self, func: &str) -> bool;
    /// Whether a global variable of that name exists (`fish history @v`).
    fn fish_global_exists(&self, _name: &str) -> bool {
        false
    }
    /// The points of FISH table `name`, if it exists.
    fn table(&self, _name: &str) -> Option<Vec<(f64, f64)>> {
        None
    }
    /// Replaces FISH table `name` with these (x, y) points.
    fn set_table(&mut self, _name: &str, _points: Vec<(f64, f64)>) -> Result<(), String> {
        Err("FISH tables need the script engine".into())
    }
    /// Sets a script global (FISH or rhai) to a JSON value (`model results map @v`).
    fn set_global(&mut self, _name: &str, _value: serde_json::Value) -> Result<(), String> {
        Err("script variables need the script engine".into())
    }
    /// The script's functions (`f(a, b)`) and globals (`x = 1`), for `fish list`.
    fn script_symbols(&self) -> Vec<String> {
        Vec::new()
    }
    /// Prints a line of output (`program echo-line`, FISH `io.out`).
    fn print(&mut self, text: &str) {
        println!("{text}");
    }
    /// Runs a script or command file.
    fn run_file(&mut self, path: &str) -> Result<(), String>;
    /// Echo of command lines on or off.
    fn set_echo(&mut self, on: bool);
    /// Ctrl-C was pressed (and clears the flag when `clear`).
    fn interrupted(&mut self, clear: bool) -> bool;
    /// Progress of a long run: `total` cycles (None: unknown), `done` so far.
    fn progress(&mut self, done: u64, total: Option<u64>, ratio: f64, finished: bool);
    /// Whether [`Host::progress`] shows anything (when it does not, the
    /// run skips the pass over every contact that its ratio costs).
    fn shows_progress(&self) -> bool {
        true
    }
    /// rhai globals holding plain values, for `model save`.
    fn globals_to_json(&self) -> serde_json::Value;
    /// Restores rhai globals from a save.
    fn globals_from_json(&mut self, v: &serde_json::Value) -> Result<(), String>;
    /// Shows a warning raised while cycling (default: standard error).
    fn warn(&mut self, msg: &str) {
        eprintln!("warning: {msg}");
    }
    /// Calls a function with the handle of a ball, wall or contact (`kind`)
    /// and returns a number (true is 1): `range fish @f`.
    fn fish_object_number(&mut self, func: &str, kind: &str, id: u64) -> Result<f64, String> {
        if kind == "ball" {
            self.fish_ball_number(func, id)
        } else {
            Err(format!(
                "@{func}: functions of a {kind} need the script engine"
            ))
        }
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
    fn call_event(&mut self, func: &str, id: u64, values: &[f64]) -> Result<(), String> {
        self.0.call_event(func, id, values)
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
    fn shows_progress(&self) -> bool {
        self.0.shows_progress()
    }
    fn warn(&mut self, msg: &str) {
        self.0.warn(msg)
    }
    fn write_results(&mut self) -> Result<(), String> {
        crate::output::results::record(&mut self.0.world()).map(|_| ())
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

/// Top-level command words (DESIGN §3): the families of the command table
/// and the first words of the other spellings ([`spec::SPELLINGS`]).
pub fn command_words() -> &'static [&'static str] {
    static WORDS: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    WORDS.get_or_init(|| {
        let mut v = spec::families().to_vec();
        for (from, _) in spec::SPELLINGS {
            let w = from.split(' ').next().unwrap_or(from);
            if !v.contains(&w) {
                v.push(w);
            }
        }
        v
    })
}

/// Rewrites other spellings (PFC 5's: `cycle`, `set gravity`, `cmat`, ...)
/// to the table's, by the rows of [`spec::SPELLINGS`].
fn respell(toks: &mut Vec<Tok>) {
    let words: Vec<String> = toks
        .iter()
        .take(3)
        .map(|t| match t {
            Tok::Word(w) => w.to_ascii_lowercase(),
            _ => String::new(),
        })
        .collect();
    for (from, to) in spec::SPELLINGS {
        let f: Vec<&str> = from.split(' ').collect();
        if f.len() <= words.len() && f.iter().zip(&words).all(|(a, b)| a == b) {
            // `set X` respells only when a word follows.
            if *from == "set" && words.get(1).is_none_or(|w| w.is_empty()) {
                return;
            }
            toks.splice(0..f.len(), to.split(' ').map(|w| Tok::Word(w.to_string())));
            return;
        }
    }
}

/// Executes one command line; returns the text it prints.
pub fn execute(host: &mut dyn Host, line: &str) -> Result<String, CmdError> {
    let mut toks = token::tokenize("command", line)?;
    if toks.is_empty() {
        return Ok(String::new());
    }
    respell(&mut toks);
    let mut cur = Cursor::new("", &toks);
    // A range may name a geometry set: the parser checks the name.
    if toks
        .iter()
        .any(|t| matches!(t, Tok::Word(w) if w.to_ascii_lowercase().starts_with("geom")))
    {
        cur.geometry_sets = Some(host.world().geometry().names());
    }
    let fam = match cur.peek() {
        Some(Tok::Word(w)) => cursor::match_keyword("command", w, spec::families())?,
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
        _ => {
            let s = sub(&mut cur, spec::subcommands(fam))?;
            match spec::find(fam, s) {
                Some(row) => (row.run)(host, &mut cur),
                None => Err(CmdError::new("command", fam, "unknown command")),
            }
        }
    }
}

/// Canonical form of a command line (PFC 7 spelling, command path in full),
/// for tests and logs. Parses the line without running it: the PFC 5
/// spelling is rewritten and the family and sub-command are expanded (from
/// the same tables the executor uses); the other tokens are kept as written
/// (comments removed).
pub fn canonical(line: &str) -> Result<String, CmdError> {
    let mut toks = token::tokenize("command", line)?;
    respell(&mut toks);
    let mut out = Vec::new();
    let mut it = toks.iter();
    if let Some(Tok::Word(w)) = it.next() {
        let fam = cursor::match_keyword("command", w, spec::families())?;
        out.push(fam.to_string());
        let subs = spec::subcommands(fam);
        if !subs.is_empty() {
            if let Some(Tok::Word(s)) = it.next() {
                out.push(cursor::match_keyword(fam, s, subs)?.to_string());
            }
        }
    }
    out.extend(it.map(|t| t.text()));
    Ok(out.join(" "))
}

/// Reads the sub-command of a family.
pub fn sub(cur: &mut Cursor, subs: &[&'static str]) -> Result<&'static str, CmdError> {
    let s = cur.expect_keyword(subs)?;
    cur.sub(s);
    Ok(s)
}
