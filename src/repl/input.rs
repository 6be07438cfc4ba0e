//! What the shell does with one input (a line, or several lines of an
//! unfinished block): [`respond`] decides, runs it in the session and says
//! what to print, so the behaviour is testable without a terminal.
//!
//! In order: a FISH function (`fish define f … end`, collected by the
//! shell's multi-line mode) is translated and defined, and a FISH line
//! (`[x = 1]`, `@f(2)`) runs as in a command file; a command line runs as a
//! command and its report is printed; a first word that looks like a mistyped command
//! (`modle cycle 10`) is reported with the closest command word; an input
//! that is a rhai expression (`ball.num()`) is evaluated and its value
//! printed; anything else runs as rhai, with every top-level `let` of the
//! input made a persistent global (the preprocessor's rule). A new kind of
//! input is a case in [`respond`] before the last one.

use crate::script::preprocess::command_start;
use crate::script::Session;

/// What the shell prints for an input.
#[derive(Clone, Debug, PartialEq)]
pub enum Reply {
    /// Nothing (the input ran; commands print their own output).
    Nothing,
    /// The value of an expression, as printed.
    Value(String),
    /// An error message (printed after `error: `).
    Error(String),
}

/// rhai keywords and the built-in statement words a line may start with;
/// such a line is never taken for a mistyped command.
const RHAI_WORDS: &[&str] = &[
    "let", "const", "fn", "private", "if", "else", "switch", "for", "in", "while", "loop", "do",
    "until", "break", "continue", "return", "throw", "try", "catch", "import", "export", "as",
    "global", "print", "debug", "type_of", "eval", "true", "false", "this", "exit", "quit",
];

/// Runs one shell input in the session and says what to print.
pub fn respond(session: &Session, input: &str) -> Reply {
    let first = input.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if first.trim().is_empty() {
        return Reply::Nothing;
    }
    if fish_define(first) {
        return run(session, input);
    }
    let t = first.trim_start();
    if !input.trim().contains('\n') && (t.starts_with('@') || t.starts_with('[')) {
        // FISH statement lines, as a command file runs them.
        return match session.run_source(input, "shell", true) {
            Ok(()) => Reply::Nothing,
            Err(e) => Reply::Error(e.msg),
        };
    }
    if command_start(first).is_some() {
        if let Some(line) = plain_command(input) {
            // Run directly, so its report ("loaded plugin ...", "plugin ...
            // is already loaded", "wrote f.png") is shown: rhai's command
            // call prints only listings, which suits scripts, not a prompt.
            return match session.command(line) {
                Ok(out) if out.trim().is_empty() => Reply::Nothing,
                Ok(out) => Reply::Value(out),
                Err(e) => Reply::Error(e.to_string()),
            };
        }
        return run(session, input);
    }
    if let Some(msg) = mistyped_command(first) {
        return Reply::Error(msg);
    }
    if is_expression(session, input) {
        return match session.eval(input) {
            Ok(v) if v.is_unit() => Reply::Nothing,
            Ok(v) => Reply::Value(v.to_string()),
            Err(e) => Reply::Error(e.msg),
        };
    }
    run(session, input)
}

fn run(session: &Session, src: &str) -> Reply {
    match session.run_source(src, "shell", false) {
        Ok(()) => Reply::Nothing,
        Err(e) => Reply::Error(e.msg),
    }
}

/// The input's one command line if it needs nothing from rhai: a single
/// line, no `...` continuation, no `[expr]` or `@name` to substitute.
fn plain_command(input: &str) -> Option<&str> {
    let t = input.trim();
    let code = crate::command::token::strip_comment(t).trim_end();
    (!t.contains('\n')
        && !code.ends_with("...")
        && !code.ends_with('&')
        && !code.contains(['[', '@', '`']))
    .then_some(t)
}

/// Whether the input is one rhai expression (no command line in it, not a
/// statement ended by `;`), whose value the shell prints.
fn is_expression(session: &Session, input: &str) -> bool {
    let t = input.trim();
    !t.ends_with(';')
        && input.lines().all(|l| command_start(l).is_none())
        && session.engine.compile_expression(t).is_ok()
}

/// Whether the line opens a FISH function (`fish define`, `define`, `def`).
fn fish_define(line: &str) -> bool {
    crate::fish::translate::define_header(crate::fish::lex::strip_comment(line)).is_some()
}

/// A first word that is not a command word but is used like one: an
/// identifier followed by whitespace and another word (not by `=`, `(`,
/// `.`, an operator), and not a rhai keyword. Such a line is not rhai
/// either, so a rhai parse error would only confuse.
fn mistyped_command(line: &str) -> Option<String> {
    let t = line.trim_start();
    let end = t
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
        .unwrap_or(t.len());
    let word = &t[..end];
    if word.is_empty() || !word.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        return None;
    }
    let after = &t[end..];
    if !after.starts_with(char::is_whitespace) {
        return None;
    }
    let next = after.trim_start();
    if !next.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '\'' || c == '"') {
        return None;
    }
    let lower = word.to_ascii_lowercase();
    if RHAI_WORDS.contains(&lower.as_str()) {
        return None;
    }
    let words = crate::command::command_words();
    Some(match closest_word(&lower, words) {
        Some(c) => format!("unknown command '{word}'; did you mean '{c}'?"),
        None => format!(
            "unknown command '{word}': expected a command ({}) or a rhai statement",
            crate::command::help::families()
                .iter()
                .map(|(f, _)| *f)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    })
}

/// The command word closest to `word` by edit distance with swaps of two
/// neighbouring letters counted as one edit (`modle` → `model`), if close
/// enough to be a typo: at most a third of the longer word, at least one.
fn closest_word<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let (d, c) = candidates
        .iter()
        .map(|c| (swap_distance(word, c), *c))
        .min_by_key(|&(d, c)| (d, c.len()))?;
    let limit = (word.len().max(c.len()) / 3).max(1);
    (d <= limit).then_some(c)
}

/// Optimal-string-alignment distance: insertions, deletions, substitutions
/// and transpositions of neighbours each cost one.
pub fn swap_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, v) in d[0].iter_mut().enumerate() {
        *v = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swaps_count_once() {
        assert_eq!(swap_distance("modle", "model"), 1);
        assert_eq!(swap_distance("bal", "ball"), 1);
        assert_eq!(swap_distance("wall", "wall"), 0);
        assert_eq!(
            closest_word("modle", &["model", "ball", "wall"]),
            Some("model")
        );
        assert_eq!(closest_word("zebra", &["model", "ball", "wall"]), None);
    }

    #[test]
    fn what_looks_like_a_command() {
        assert!(mistyped_command("modle cycle 10").is_some());
        assert!(mistyped_command("x = 3").is_none());
        assert!(mistyped_command("a + b").is_none());
        assert!(mistyped_command("foo(1)").is_none());
        assert!(mistyped_command("b.radius = 1").is_none());
        assert!(mistyped_command("return 5").is_none());
        assert!(mistyped_command("print m").is_none());
        assert!(mistyped_command("step").is_none());
    }
}
