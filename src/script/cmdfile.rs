//! PFC command files (`.p2dat`, `.dat`, `.p2fis`, `.fis`, anything but
//! `.rhai`) run as PFC runs them: one logical line at a time, so the lines
//! before an error have run and the error names the first line that fails.
//!
//! A logical line is one of: a FISH function (`fish define f … end`, PFC 5
//! `define`/`def`), translated and added to the session's functions; a
//! FISH statement line (`[x = 1]`, a bare `@f` or `@f(2)`, `fish set @v = 1`,
//! `list @v`); `return`/`program return`, which ends the file; or a command,
//! whose `[expr]` and `@name` are FISH, evaluated just before it runs.
//!
//! Adding a line form: a case in [`run`] before the command case.

use super::{ScriptError, Shared};
use crate::fish::translate::{self, Names, SrcLine, Translator};
use crate::fish::{intrinsics, lex, FishError};
use rhai::{Dynamic, Engine, EvalAltResult, Scope};

/// What the translator asks of the session.
pub struct SessionNames<'a>(pub &'a Shared);

impl Names for SessionNames<'_> {
    fn is_function(&self, name: &str) -> bool {
        super::fn_exists(self.0, &translate::rhai_name(name))
    }
    fn is_global(&self, name: &str) -> bool {
        self.0
            .globals
            .read()
            .map(|g| g.contains_key(&translate::rhai_name(name)))
            .unwrap_or(false)
    }
    fn is_intrinsic(&self, name: &str, set: bool) -> bool {
        intrinsics::known(name, set)
    }
}

/// The logical lines of a file: `...` (or PFC 4's `&`) continues a line on
/// the next; the `;` comment is removed.
pub fn logical_lines(src: &str) -> Vec<SrcLine> {
    let phys: Vec<&str> = src.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < phys.len() {
        let raw = phys[i];
        let body = lex::strip_comment(raw);
        let lead = body.len() - body.trim_start().len();
        let col0 = body[..lead].chars().count() + 1;
        let mut text = body.trim().to_string();
        let mut extra = 0;
        let mut segs = Vec::new();
        // `...` (PFC) or `&` (PFC 4) continues the line.
        let cont = |t: &str| {
            if t.ends_with("...") {
                3
            } else if t.ends_with('&') {
                1
            } else {
                0
            }
        };
        while cont(&text) > 0 && i + extra + 1 < phys.len() {
            text.truncate(text.len() - cont(&text));
            extra += 1;
            text.push(' ');
            if segs.is_empty() {
                segs.push((0, i + 1, col0));
            }
            let next = lex::strip_comment(phys[i + extra]);
            let lead = next.len() - next.trim_start().len();
            segs.push((
                text.chars().count(),
                i + extra + 1,
                next[..lead].chars().count() + 1,
            ));
            text.push_str(next.trim());
        }
        let c = cont(&text);
        text.truncate(text.len() - c);
        out.push(SrcLine {
            no: i + 1,
            text,
            col0,
            extra,
            segs,
        });
        i += 1 + extra;
    }
    out
}

/// Runs a command file's text; `name` names it in errors.
pub fn run(engine: &Engine, sh: &Shared, src: &str, name: &str) -> Result<(), ScriptError> {
    let phys: Vec<&str> = src.lines().collect();
    let mk = |line: usize, col: usize, msg: String| ScriptError {
        source: name.to_string(),
        line,
        col,
        msg,
        text: phys
            .get(line.wrapping_sub(1))
            .map(|s| s.to_string())
            .unwrap_or_default(),
    };
    let lines = logical_lines(src);
    // A column of a joined (continued) line is put back on its own line.
    let place = |line: usize, col: usize| {
        lines
            .iter()
            .find(|l| l.no == line)
            .map(|l| l.place(col))
            .unwrap_or((line, col))
    };
    let fe = |e: FishError| {
        let (l, c) = place(e.line, e.col);
        mk(l, c, e.msg)
    };
    let mut k = 0;
    while k < lines.len() {
        let l = &lines[k];
        k += 1;
        if l.text.is_empty() {
            continue;
        }
        let words: Vec<String> = l
            .text
            .split_whitespace()
            .take(3)
            .map(|w| w.to_ascii_lowercase())
            .collect();
        let w0 = words.first().map(|s| s.as_str()).unwrap_or("");
        let w1 = words.get(1).map(|s| s.as_str()).unwrap_or("");
        if translate::define_header(&l.text).is_some() {
            let start = k - 1;
            let Some(end) = (start + 1..lines.len()).find(|&j| translate::is_end(&lines[j].text))
            else {
                return Err(mk(
                    l.no,
                    l.col0,
                    "fish define: no 'end' closes this function before the end of the file".into(),
                ));
            };
            let f = translate::function(&lines[start..=end], &SessionNames(sh)).map_err(fe)?;
            install(engine, sh, &f, name, l.no).map_err(|e| mk(l.no, l.col0, e))?;
            k = end + 1;
            continue;
        }
        if let Some(c) = l.text.chars().position(|c| c == '\u{fffd}') {
            return Err(mk(
                l.no,
                l.col0 + c,
                "bytes that are not UTF-8 text here (a GBK or Latin-1 character?); save the file as UTF-8 or use plain ASCII in commands".into(),
            ));
        }
        if w0 == "return" || (w0 == "program" && w1 == "return") {
            break;
        }
        let stmt: Option<String> = if l.text.starts_with('[') {
            Some(bracket_statements(&l.text).map_err(|c| {
                mk(
                    l.no,
                    l.col0 + c,
                    "expected [FISH statement] groups only on this line".into(),
                )
            })?)
        } else if let Some(rest) = l.text.strip_prefix('@') {
            // A bare `@f` calls a function; an unknown name is an error, not
            // a new variable.
            let fname: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect::<String>()
                .to_lowercase();
            let names = SessionNames(sh);
            if !names.is_function(&fname) && !names.is_global(&fname) {
                return Err(mk(
                    l.no,
                    l.col0,
                    format!("@{fname}: no FISH or rhai function of this name is defined (yet)"),
                ));
            }
            Some(rest.to_string())
        } else if (w0 == "fish" && w1 == "set") || (w0 == "set" && w1.starts_with('@')) {
            let skip = if w0 == "fish" { 2 } else { 1 };
            Some(strip_at_names(&after_words(&l.text, skip)))
        } else {
            None
        };
        if let Some(s) = stmt {
            let offset = l.text.len() - s.len();
            run_statements(engine, sh, &s, l.no, l.col0 + offset, name).map_err(
                |(line, col, m)| {
                    let (line, col) = place(line, col);
                    mk(line, col, m)
                },
            )?;
            continue;
        }
        if (w0 == "list" || (w0 == "fish" && w1 == "list")) && l.text.contains('@') {
            let skip = if w0 == "list" { 1 } else { 2 };
            let mut out = Vec::new();
            for v in after_words(&l.text, skip).split_whitespace() {
                let n = v.trim_start_matches('@').to_lowercase();
                let val =
                    eval_expression(engine, sh, &n, l.no, l.col0).map_err(|(line, col, m)| {
                        let (line, col) = place(line, col);
                        mk(line, col, m)
                    })?;
                out.push(format!("{n} = {}", intrinsics::fish_string(&val)));
            }
            println!("{}", out.join("\n"));
            continue;
        }
        // A command, FISH values put in first.
        let cmd = if l.text.contains(['[', '@', '$']) {
            let names = SessionNames(sh);
            let mut tr = Translator::top(&names);
            let (tpl, map) = tr.command_template(&l.text, l.no, l.col0).map_err(fe)?;
            super::create_globals(sh, &tr.globals, false);
            let v = super::eval_rhai(engine, sh, &tpl, name)
                .map_err(|e| fish_runtime_error(sh, &e, l.no, &map, name))
                .map_err(|(line, col, m)| {
                    let (line, col) = place(line, col);
                    mk(line, col, m)
                })?;
            v.into_string().unwrap_or_default()
        } else {
            l.text.clone()
        };
        if let Err(e) = super::exec_command(engine, sh, &cmd) {
            // The word on its own physical line (a continued line has several).
            let (line, col) = (l.no..=l.no + l.extra)
                .find_map(|n| {
                    word_col(phys.get(n - 1).copied().unwrap_or(""), &e.word).map(|c| (n, c))
                })
                .unwrap_or((l.no, l.col0));
            return Err(mk(line, col, e.to_string()));
        }
    }
    Ok(())
}

/// `@v = x` as `v = x`: the `@` of names dropped, quotes left alone.
fn strip_at_names(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut q: Option<char> = None;
    for c in text.chars() {
        match q {
            Some(qc) if c == qc => {
                q = None;
                out.push(c);
            }
            Some(_) => out.push(c),
            None if c == '\'' || c == '"' => {
                q = Some(c);
                out.push(c);
            }
            None if c == '@' => out.push(' '),
            None => out.push(c),
        }
    }
    out
}

/// The text after the first `n` words.
fn after_words(text: &str, n: usize) -> String {
    let mut rest = text.trim_start();
    for _ in 0..n {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        rest = rest[end..].trim_start();
    }
    rest.to_string()
}

/// `[a = 1] [b = 2]` as `a = 1; b = 2` statements (columns kept by
/// blanking the brackets); Err(column offset) where something else is.
fn bracket_statements(text: &str) -> Result<String, usize> {
    let mut out = String::with_capacity(text.len());
    let mut depth = 0;
    let mut q: Option<char> = None;
    for (i, c) in text.chars().enumerate() {
        match (q, c) {
            (Some(qc), _) if c == qc => {
                q = None;
                out.push(c);
            }
            (Some(_), _) => out.push(c),
            (None, '\'' | '"') => {
                q = Some(c);
                out.push(c);
            }
            (None, '[') => {
                if depth == 0 {
                    out.push(' ');
                } else {
                    out.push(c);
                }
                depth += 1;
            }
            (None, ']') => {
                depth -= 1;
                if depth == 0 {
                    out.push('\u{1}');
                } else {
                    out.push(c);
                }
            }
            (None, c) if depth == 0 && !c.is_whitespace() => return Err(i),
            (None, c) => out.push(c),
        }
    }
    if depth != 0 {
        return Err(text.chars().count());
    }
    Ok(out)
}

/// Runs FISH statements of one line (separated by `\u{1}` from
/// [`bracket_statements`]) at the top level.
fn run_statements(
    engine: &Engine,
    sh: &Shared,
    text: &str,
    line: usize,
    col0: usize,
    name: &str,
) -> Result<(), (usize, usize, String)> {
    let mut offset = 0;
    for part in text.split('\u{1}') {
        let c = col0 + offset;
        offset += part.chars().count() + 1;
        if part.trim().is_empty() {
            continue;
        }
        let lead = part.len() - part.trim_start().len();
        let names = SessionNames(sh);
        let mut tr = Translator::top(&names);
        let (rx, map) = tr
            .statement_line(part.trim(), line, c + lead)
            .map_err(|e| (e.line, e.col, e.msg))?;
        super::create_globals(sh, &tr.globals, false);
        super::run_rhai(engine, sh, &rx, name)
            .map_err(|e| fish_runtime_error(sh, &e, line, &map, name))?;
    }
    Ok(())
}

/// A runtime error of translated FISH: inside a FISH function, at the
/// function's line; otherwise at the statement's line, columns mapped.
pub fn fish_runtime_error(
    sh: &Shared,
    e: &EvalAltResult,
    line: usize,
    map: &translate::ColMap,
    name: &str,
) -> (usize, usize, String) {
    let msg = super::clean_msg(e);
    if let Some((src, l, c)) = super::innermost_fish(sh, e) {
        if src == name {
            return (l, c, msg);
        }
        // In a function of another file: say where, stay at this line.
        let col = translate::user_col(map, e.position().position().unwrap_or(0));
        return (line, col, format!("{msg} (at {src}:{l}:{c})"));
    }
    let col = translate::user_col(map, e.position().position().unwrap_or(0));
    (line, col, msg)
}

/// Column (1-based) of `word` in `line`, matched without regard to case.
fn word_col(line: &str, word: &str) -> Option<usize> {
    if word.is_empty() {
        return None;
    }
    let l = line.to_ascii_lowercase();
    let w = word.to_ascii_lowercase();
    // A whole word first (`d` in `damp 0.7 d 1` is the third word), then
    // any occurrence.
    let edge = |c: Option<char>| c.is_none_or(|c| c.is_whitespace() || "(),'\"".contains(c));
    let whole = l
        .match_indices(&w)
        .find(|(b, _)| edge(l[..*b].chars().next_back()) && edge(l[b + w.len()..].chars().next()));
    whole
        .or_else(|| l.match_indices(&w).next())
        .map(|(b, _)| l[..b].chars().count() + 1)
}

/// Adds a translated function to the session: compiled with its lines at
/// the file's lines, its globals created, its column map kept for errors,
/// its source kept for `model save`.
pub fn install(
    engine: &Engine,
    sh: &Shared,
    f: &translate::Function,
    source: &str,
    first_line: usize,
) -> Result<(), String> {
    let mut text = "\n".repeat(first_line.saturating_sub(1));
    text.push_str(&f.lines.join("\n"));
    let mut ast = engine.compile(&text).map_err(|e| {
        format!(
            "internal: the translation of FISH function '{}' does not compile: {e}",
            f.name
        )
    })?;
    ast.set_source(source);
    super::add_functions(sh, &ast);
    super::create_globals(sh, &f.globals, true);
    super::forget_auto_global(sh, &translate::rhai_name(&f.name));
    // A function (re)defined starts with the value 0, not the last value
    // of an earlier function of that name (a restore puts the saved value
    // back after installing the functions).
    if let Ok(mut g) = sh.globals.write() {
        g.remove(&super::api::fn_value_key(&translate::rhai_name(&f.name)));
    }
    if let Ok(mut st) = sh.fish.lock() {
        let fname = translate::rhai_name(&f.name);
        for (k, m) in f.maps.iter().enumerate() {
            st.maps.insert((fname.clone(), first_line + k), m.clone());
        }
        st.fn_source.insert(fname, source.to_string());
        st.remember(format!("fish:{}", f.name), source, text);
    }
    if f.whilestepping {
        let mut w = super::lock_world(sh);
        let fname = translate::rhai_name(&f.name);
        if !w
            .callbacks()
            .iter()
            .any(|c| c.func == fname && c.point == Some(-1.0))
        {
            w.add_callback(crate::model::Callback {
                func: fname,
                point: Some(-1.0),
                event: None,
                interval: 1,
            });
        }
    }
    Ok(())
}

/// Evaluates a FISH expression at the top level (for `list @v`).
pub fn eval_expression(
    engine: &Engine,
    sh: &Shared,
    text: &str,
    line: usize,
    col0: usize,
) -> Result<Dynamic, (usize, usize, String)> {
    let names = SessionNames(sh);
    let mut tr = Translator::top(&names);
    let (rx, map) = tr
        .expression(text, line, col0)
        .map_err(|e| (e.line, e.col, e.msg))?;
    let ast = engine
        .compile_expression(&rx)
        .map_err(|e| (line, col0, e.to_string()))?;
    let full = super::lib_clone(sh).merge(&ast);
    engine
        .eval_ast_with_scope::<Dynamic>(&mut Scope::new(), &full)
        .map_err(|e| fish_runtime_error(sh, &e, line, &map, ""))
}

/// Translates every FISH function of a command file without running
/// anything (for checking a file, and for files whose commands need what
/// rpfc does not have yet); returns the functions' names.
pub fn translate_functions(sh: &Shared, src: &str) -> Result<Vec<String>, FishError> {
    let lines = logical_lines(src);
    let mut names = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if translate::define_header(&lines[k].text).is_some() {
            let Some(end) = (k + 1..lines.len()).find(|&j| translate::is_end(&lines[j].text))
            else {
                return Err(FishError {
                    line: lines[k].no,
                    col: lines[k].col0,
                    msg: "fish define: no 'end' closes this function before the end of the file"
                        .into(),
                });
            };
            let f = translate::function(&lines[k..=end], &SessionNames(sh))?;
            names.push(f.name);
            k = end + 1;
        } else {
            k += 1;
        }
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn continuations_and_comments() {
        let l = logical_lines("a b ; c\n  x ...\n   y ; z\n\nq");
        assert_eq!(l.len(), 4);
        assert_eq!((l[0].text.as_str(), l[0].no), ("a b", 1));
        assert_eq!(
            (l[1].text.as_str(), l[1].no, l[1].extra, l[1].col0),
            ("x  y", 2, 1, 3)
        );
        assert_eq!(l[3].no, 5);
    }
    #[test]
    fn bracket_lines() {
        assert_eq!(
            bracket_statements("[a = 1] [b = 2]").unwrap(),
            " a = 1\u{1}  b = 2\u{1}"
        );
        assert_eq!(bracket_statements("[a = 1] x").unwrap_err(), 8);
    }
}
