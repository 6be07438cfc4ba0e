//! The interactive shell (rustyline): prompt `rpfc>`, completion of command
//! words, sub-commands, keywords and property names, hints from history, a
//! persistent history file (`~/.rpfc_history`), multi-line input for
//! unfinished rhai blocks and `...` continuations, Ctrl-C (stops a running
//! cycle at the end of the current cycle; clears the line at the prompt) and
//! Ctrl-D (exit).
//!
//! [`respond`] decides what an input is (a command, a rhai expression whose
//! value is printed, rhai statements whose top-level `let`s all persist, a
//! mistyped command) and runs it; [`candidates`] gives the completions.
//! Completion words come from the table of commands
//! ([`crate::command::spec`]) and the contact-model registry, so a new
//! command or model completes without changes here.

mod complete;
mod input;

pub use complete::candidates;
pub use input::{respond, swap_distance, Reply};

use crate::script::Session;
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::{Hinter, HistoryHinter};
use rustyline::history::DefaultHistory;
use rustyline::validate::{ValidationContext, ValidationResult, Validator};
use rustyline::{Context, Editor, Helper};
use std::process::ExitCode;

struct ShellHelper<'a> {
    session: &'a Session,
    hinter: HistoryHinter,
}

impl Completer for ShellHelper<'_> {
    type Candidate = Pair;
    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let head = &line[..pos];
        let start = head.rfind(char::is_whitespace).map(|i| i + 1).unwrap_or(0);
        let partial = head[start..].to_ascii_lowercase();
        let words: Vec<&str> = head[..start].split_whitespace().collect();
        let out = candidates(self.session, &words)
            .into_iter()
            .filter(|c| c.to_ascii_lowercase().starts_with(&partial))
            .map(|c| Pair {
                display: c.clone(),
                replacement: format!("{c} "),
            })
            .collect();
        Ok((start, out))
    }
}

impl Hinter for ShellHelper<'_> {
    type Hint = String;
    fn hint(&self, line: &str, pos: usize, ctx: &Context<'_>) -> Option<String> {
        self.hinter.hint(line, pos, ctx)
    }
}

impl Highlighter for ShellHelper<'_> {
    fn highlight_hint<'h>(&self, hint: &'h str) -> std::borrow::Cow<'h, str> {
        std::borrow::Cow::Owned(format!("\x1b[2m{hint}\x1b[0m"))
    }
}

impl Validator for ShellHelper<'_> {
    fn validate(&self, ctx: &mut ValidationContext) -> rustyline::Result<ValidationResult> {
        if self.session.is_incomplete(ctx.input()) {
            Ok(ValidationResult::Incomplete)
        } else {
            Ok(ValidationResult::Valid(None))
        }
    }
}

impl Helper for ShellHelper<'_> {}

fn history_path() -> Option<std::path::PathBuf> {
    crate::platform::home_dir().map(|h| h.join(".rpfc_history"))
}

/// Runs the shell until Ctrl-D or `exit`.
pub fn run(session: &Session) -> ExitCode {
    let config = rustyline::Config::builder()
        .auto_add_history(true)
        .max_history_size(10_000)
        .map(|b| b.build());
    let config = match config {
        Ok(c) => c,
        Err(e) => {
            eprintln!("rpfc: cannot configure the shell: {e}");
            return ExitCode::from(1);
        }
    };
    let mut ed: Editor<ShellHelper, DefaultHistory> = match Editor::with_config(config) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("rpfc: cannot start the shell: {e}");
            return ExitCode::from(1);
        }
    };
    ed.set_helper(Some(ShellHelper {
        session,
        hinter: HistoryHinter::new(),
    }));
    let hist = history_path();
    if let Some(h) = &hist {
        let _ = ed.load_history(h);
    }
    println!(
        "rpfc {} — PFC2D-style DEM shell. 'help' lists commands; Ctrl-D exits.",
        env!("CARGO_PKG_VERSION")
    );
    loop {
        match ed.readline("rpfc> ") {
            Ok(line) => {
                let t = line.trim();
                if t.is_empty() {
                    continue;
                }
                if t == "exit" || t == "quit" {
                    break;
                }
                crate::script::INTERRUPT.store(false, std::sync::atomic::Ordering::Relaxed);
                match respond(session, &line) {
                    Reply::Nothing => {}
                    Reply::Value(v) => println!("{v}"),
                    // In the shell, the source line is on screen already.
                    Reply::Error(e) => eprintln!("error: {e}"),
                }
                if let Some(h) = &hist {
                    let _ = ed.append_history(h);
                }
            }
            Err(ReadlineError::Interrupted) => {
                println!("^C");
                continue;
            }
            Err(ReadlineError::Eof) => break,
            Err(e) => {
                eprintln!("rpfc: {e}");
                break;
            }
        }
    }
    ExitCode::SUCCESS
}
