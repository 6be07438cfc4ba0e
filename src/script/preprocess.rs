//! Turns a `.rhai` file (or a shell input) into plain rhai, line for line, so
//! rhai's line numbers stay the user's.
//!
//! - A line whose first word is a command word ([`crate::command::command_words`])
//!   followed by whitespace or the end of the line, and not by `=`, `+=`,
//!   `-=`, `.`, `(` or `[`, is a command line (DESIGN §3). It becomes
//!   ``__cmd(`...`);`` with the PFC comment removed, `[expr]` turned into
//!   rhai interpolation `${expr}` and `@name` into the value of the variable
//!   or zero-argument function `name` — except where the command takes a
//!   function (`fish callback`, `fish history`, `fish-halt`, `plot ... color`), where `@f`
//!   stays as the function's name.
//! - A line ending in `...` continues on the next (the joined line is emitted
//!   in place of the first, blank lines for the rest).
//! - A line starting with `;` is a PFC comment; `//` after a command line
//!   is a comment too.
//! - `fish define f … end` is FISH, translated to a rhai function line for
//!   line ([`crate::fish`]).
//! - A top-level `let x = ...` (outside any braces) becomes
//!   `__gdef("x"); x = ...`: the variable is then a host-held global, visible
//!   and writable inside rhai functions, like a FISH global.

use crate::command::command_words;
use crate::fish::translate::{define_header, is_end, Function, Names};

/// A preprocessing error: line (1-based), column, message.
#[derive(Debug, Clone, PartialEq)]
pub struct PreError {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based).
    pub col: usize,
    /// Message.
    pub msg: String,
}

/// Where a rewritten top-level `let` moved the columns of its line, so
/// error columns can be mapped back: on `line` (1-based), rewritten
/// columns from `new_col` on (up to the next shift of the line) are user
/// columns from `old_col` on; rewritten columns from `gen_col` to before
/// `new_col` (the generated `__gdef(...)` part) map to `let_col`, where the
/// user's `let` starts.
#[derive(Debug, Clone, PartialEq)]
pub struct ColShift {
    /// Line (1-based).
    pub line: usize,
    /// First column (1-based, in characters) of the unchanged tail, rewritten.
    pub new_col: usize,
    /// The same place in the user's line.
    pub old_col: usize,
    /// Column of the user's `let`.
    pub let_col: usize,
    /// Rewritten column where the generated part starts.
    pub gen_col: usize,
}

/// Maps a column of the preprocessed source back to the user's column.
pub fn map_col(shifts: &[ColShift], line: usize, col: usize) -> usize {
    if col == 0 {
        return 0;
    }
    let mut out = col;
    for s in shifts.iter().filter(|s| s.line == line) {
        if col >= s.new_col {
            out = col - s.new_col + s.old_col;
        } else if col >= s.gen_col {
            return s.let_col;
        } else {
            break;
        }
    }
    out
}

/// Rewrites every top-level `let NAME = …` / `let NAME;` statement of a
/// line that starts outside any braces (several on one line, after `;` or
/// `}`) to `__gdef("NAME"); NAME = …`, and says where columns moved.
fn rewrite_lets(raw: &str, line_no: usize) -> (String, Vec<ColShift>) {
    let c: Vec<char> = raw.chars().collect();
    // Statement starts at depth 0 that begin with `let `.
    let mut starts = Vec::new();
    let (mut depth, mut stmt, mut k) = (0i64, true, 0usize);
    let mut q: Option<char> = None;
    while k < c.len() {
        let ch = c[k];
        if let Some(qc) = q {
            if ch == '\\' {
                k += 2;
                continue;
            }
            if ch == qc {
                q = None;
            }
            k += 1;
            continue;
        }
        match ch {
            '/' if c.get(k + 1) == Some(&'/') => break,
            '/' if c.get(k + 1) == Some(&'*') => break,
            '"' | '\'' | '`' => {
                q = Some(ch);
                stmt = false;
            }
            '{' => {
                depth += 1;
                stmt = depth == 0;
            }
            '}' => {
                depth -= 1;
                stmt = depth == 0;
            }
            ';' => stmt = depth == 0,
            w if w.is_whitespace() => {}
            _ => {
                if stmt
                    && depth == 0
                    && c[k..].starts_with(&['l', 'e', 't'])
                    && c.get(k + 3).is_some_and(|x| x.is_whitespace())
                {
                    starts.push(k);
                }
                stmt = false;
            }
        }
        k += 1;
    }
    let mut out = String::with_capacity(raw.len() + 16 * starts.len());
    let mut shifts = Vec::new();
    let mut from = 0usize; // chars of `raw` copied so far
    let out_len = |o: &String| o.chars().count();
    for &p in &starts {
        // `let`, spaces, the name, spaces, then `=` (not `==`), `;` or the end.
        let mut e = p + 3;
        while e < c.len() && c[e].is_whitespace() {
            e += 1;
        }
        let n0 = e;
        while e < c.len() && (c[e].is_ascii_alphanumeric() || c[e] == '_') {
            e += 1;
        }
        let name: String = c[n0..e].iter().collect();
        if name.is_empty() || name.starts_with(|x: char| x.is_ascii_digit()) {
            continue;
        }
        let mut a = e;
        while a < c.len() && c[a].is_whitespace() {
            a += 1;
        }
        let (generated, tail) = if c.get(a) == Some(&'=') && c.get(a + 1) != Some(&'=') {
            (format!("__gdef(\"{name}\"); {name} ="), a + 1)
        } else if c.get(a) == Some(&';') {
            (format!("__gdef(\"{name}\");"), a + 1)
        } else if a >= c.len() {
            (format!("__gdef(\"{name}\");"), a)
        } else {
            continue;
        };
        out.extend(&c[from..p]);
        let gen_col = out_len(&out) + 1;
        out.push_str(&generated);
        shifts.push(ColShift {
            line: line_no,
            new_col: out_len(&out) + 1,
            old_col: tail + 1,
            let_col: p + 1,
            gen_col,
        });
        from = tail;
    }
    out.extend(&c[from..]);
    (out, shifts)
}

/// Whether `line` is a command line; returns the byte offset of its first word.
pub fn command_start(line: &str) -> Option<usize> {
    let start = line.len() - line.trim_start().len();
    let rest = &line[start..];
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
        .unwrap_or(rest.len());
    let word = &rest[..end];
    if word.is_empty() || !command_words().iter().any(|w| w.eq_ignore_ascii_case(word)) {
        return None;
    }
    let after = &rest[end..];
    if !(after.is_empty() || after.starts_with(char::is_whitespace)) {
        return None;
    }
    let next = after.trim_start();
    for bad in ["=", "+=", "-=", ".", "(", "["] {
        if next.starts_with(bad) && !next.starts_with("==") {
            return None;
        }
    }
    Some(start)
}

/// Where a command takes a function, `@f` stays a name.
fn keeps_function_names(words: &[String], i: usize) -> bool {
    let w = |k: usize| words.get(k).map(|s| s.as_str()).unwrap_or("");
    (w(0) == "fish" && (w(1).starts_with("cal") || w(1).starts_with("his")))
        || (i > 0 && matches!(w(i - 1), "fish-halt" | "fishhalt" | "fish"))
        || (w(0) == "plot" && i > 0 && matches!(w(i - 1), "color" | "colour"))
}

/// Converts one command line (without the PFC comment) to a `__cmd` call.
pub fn command_call(text: &str, line_no: usize, col0: usize) -> Result<String, PreError> {
    let err = |col: usize, msg: &str| PreError {
        line: line_no,
        col: col0 + col + 1,
        msg: msg.to_string(),
    };
    if let Some(p) = text.find('`') {
        return Err(err(p, "a back-tick (`) cannot appear in a command line"));
    }
    let words: Vec<String> = text
        .split_whitespace()
        .map(|w| w.to_ascii_lowercase())
        .collect();
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 16);
    let mut i = 0;
    let mut quote: Option<char> = None;
    let mut word_idx = 0usize;
    let mut prev_ws = true;
    // Words are counted as `words` splits them.
    let count = |c: char, prev_ws: &mut bool, word_idx: &mut usize| {
        if c.is_whitespace() {
            if !*prev_ws {
                *word_idx += 1;
            }
            *prev_ws = true;
        } else {
            *prev_ws = false;
        }
    };
    while i < chars.len() {
        let c = chars[i];
        count(c, &mut prev_ws, &mut word_idx);
        if let Some(q) = quote {
            if c == q {
                quote = None;
            }
            if c == '$' {
                out.push_str("${\"$\"}");
            } else {
                out.push(c);
            }
            i += 1;
            continue;
        }
        match c {
            '\'' | '"' => {
                quote = Some(c);
                out.push(c);
                i += 1;
            }
            '[' => {
                let Some(j) = crate::fish::lex::matching(&chars, i, '[', ']') else {
                    return Err(err(i, "unclosed '[' in an inline expression"));
                };
                let inner: String = chars[i + 1..j - 1].iter().collect();
                if inner.trim().is_empty() {
                    return Err(err(i, "empty inline expression []"));
                }
                out.push_str("${");
                out.push_str(&inner);
                out.push('}');
                // Blanks inside the brackets separate words too.
                for &ch in &chars[i + 1..j] {
                    count(ch, &mut prev_ws, &mut word_idx);
                }
                i = j;
            }
            '@' => {
                let mut j = i + 1;
                while j < chars.len() && (chars[j].is_ascii_alphanumeric() || chars[j] == '_') {
                    j += 1;
                }
                let name: String = chars[i + 1..j].iter().collect();
                if name.is_empty() || name.chars().next().is_some_and(|c| c.is_ascii_digit()) {
                    return Err(err(
                        i,
                        "'@' must be followed by a variable or function name",
                    ));
                }
                if keeps_function_names(&words, word_idx) {
                    out.push('@');
                    out.push_str(&name);
                } else {
                    out.push_str(&format!(
                        "${{if is_def_var(\"{name}\") {{ {name} }} else {{ __at(\"{name}\") }}}}"
                    ));
                }
                i = j;
            }
            '$' => {
                out.push_str("${\"$\"}");
                i += 1;
            }
            _ => {
                out.push(c);
                i += 1;
            }
        }
    }
    Ok(format!("__cmd(`{out}`);"))
}

/// Preprocesses a whole source. With `all_commands`, every non-blank line is
/// a command (plain PFC command files such as `.p2dat`).
pub fn preprocess(src: &str, all_commands: bool) -> Result<String, PreError> {
    preprocess_mapped(src, all_commands).map(|(s, _)| s)
}

/// [`preprocess`], also returning where columns moved ([`map_col`]).
pub fn preprocess_mapped(
    src: &str,
    all_commands: bool,
) -> Result<(String, Vec<ColShift>), PreError> {
    preprocess_with(src, all_commands, &NoSession).map(|p| (p.text, p.shifts))
}

/// Names a translation knows without a session: only the intrinsics.
struct NoSession;

impl Names for NoSession {
    fn is_function(&self, _: &str) -> bool {
        false
    }
    fn is_global(&self, _: &str) -> bool {
        false
    }
    fn is_intrinsic(&self, name: &str, set: bool) -> bool {
        crate::fish::intrinsics::known(name, set)
    }
}

/// A preprocessed source.
pub struct Pre {
    /// The rhai text, line for line.
    pub text: String,
    /// Where columns of rewritten `let` lines moved.
    pub shifts: Vec<ColShift>,
    /// FISH functions defined in it, translated in place.
    pub fish: Vec<Function>,
}

/// `// comment` after a command line removed (quotes respected).
fn strip_slashes(text: &str) -> &str {
    let mut q: Option<char> = None;
    let b = text.as_bytes();
    for (i, ch) in text.char_indices() {
        match q {
            Some(c) if ch == c => q = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => q = Some(ch),
            None if ch == '/' && b.get(i + 1) == Some(&b'/') => return &text[..i],
            None => {}
        }
    }
    text
}

/// [`preprocess_mapped`] with FISH functions (`fish define … end`)
/// translated to rhai in place, knowing the session's names.
pub fn preprocess_with(src: &str, all_commands: bool, names: &dyn Names) -> Result<Pre, PreError> {
    let lines: Vec<&str> = src.lines().collect();
    let mut fish = Vec::new();
    let mut out: Vec<String> = Vec::with_capacity(lines.len());
    let mut shifts: Vec<ColShift> = Vec::new();
    let mut depth: i64 = 0;
    let mut in_block_comment = false;
    let mut in_backtick = false;
    let mut i = 0;
    while i < lines.len() {
        let line_no = i + 1;
        let raw = lines[i];
        let plain = !in_block_comment && !in_backtick && depth == 0;
        if plain && raw.trim_start().starts_with(';') {
            // A PFC comment line.
            out.push(String::new());
            i += 1;
            continue;
        }
        if plain
            && raw.trim_start().to_ascii_lowercase().starts_with("fish")
            && define_header(crate::fish::lex::strip_comment(raw)).is_some()
        {
            let Some(end) = (i + 1..lines.len()).find(|&j| is_end(lines[j])) else {
                return Err(PreError {
                    line: line_no,
                    col: raw.len() - raw.trim_start().len() + 1,
                    msg: "fish define: no 'end' closes this function".into(),
                });
            };
            let block = lines[i..=end].join("\n");
            let mut src_lines = crate::script::cmdfile::logical_lines(&block);
            for l in &mut src_lines {
                l.no += i;
            }
            let f = crate::fish::translate::function(&src_lines, names).map_err(|e| PreError {
                line: e.line,
                col: e.col,
                msg: e.msg,
            })?;
            out.extend(f.lines.iter().cloned());
            fish.push(f);
            i = end + 1;
            continue;
        }
        let is_cmd =
            !in_block_comment && !in_backtick && (all_commands || command_start(raw).is_some());
        if is_cmd {
            // Join continuation lines.
            let mut text = strip_slashes(crate::command::token::strip_comment(raw))
                .trim_end()
                .to_string();
            let mut extra = 0;
            while text.ends_with("...") || text.ends_with('&') {
                let cut = if text.ends_with("...") { 3 } else { 1 };
                text.truncate(text.len() - cut);
                if i + 1 + extra >= lines.len() {
                    break;
                }
                extra += 1;
                text.push(' ');
                text.push_str(crate::command::token::strip_comment(lines[i + extra]).trim());
            }
            let start = text.len() - text.trim_start().len();
            if text.trim().is_empty() {
                out.push(String::new());
            } else {
                let call = command_call(text.trim(), line_no, start)?;
                out.push(format!(
                    "{}{}",
                    &raw[..raw.len() - raw.trim_start().len()],
                    call
                ));
            }
            for _ in 0..extra {
                out.push(String::new());
            }
            i += 1 + extra;
            continue;
        }
        // rhai line: top-level lets, brace depth.
        let mut line = raw.to_string();
        if depth == 0 && !in_block_comment && !in_backtick {
            let (l, sh) = rewrite_lets(raw, line_no);
            line = l;
            shifts.extend(sh);
        }
        scan_braces(raw, &mut depth, &mut in_block_comment, &mut in_backtick);
        out.push(line);
        i += 1;
    }
    Ok(Pre {
        text: out.join("\n"),
        shifts,
        fish,
    })
}

/// Updates brace depth and multi-line comment/string state over one line of rhai.
fn scan_braces(line: &str, depth: &mut i64, in_block: &mut bool, in_bt: &mut bool) {
    let c: Vec<char> = line.chars().collect();
    let mut i = 0;
    let mut q: Option<char> = None;
    while i < c.len() {
        if *in_block {
            if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                *in_block = false;
                i += 2;
            } else {
                i += 1;
            }
            continue;
        }
        if *in_bt {
            if c[i] == '`' {
                *in_bt = false;
            }
            i += 1;
            continue;
        }
        if let Some(qc) = q {
            if c[i] == '\\' {
                i += 2;
                continue;
            }
            if c[i] == qc {
                q = None;
            }
            i += 1;
            continue;
        }
        match c[i] {
            '/' if c.get(i + 1) == Some(&'/') => return,
            '/' if c.get(i + 1) == Some(&'*') => {
                *in_block = true;
                i += 2;
                continue;
            }
            '"' | '\'' => q = Some(c[i]),
            '`' => *in_bt = true,
            '{' => *depth += 1,
            '}' => *depth -= 1,
            _ => {}
        }
        i += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn command_lines_are_detected() {
        assert!(command_start("ball generate number 10").is_some());
        assert!(command_start("  model cycle 100").is_some());
        assert!(command_start("ball.find(3)").is_none());
        assert!(command_start("model = 3").is_none());
        assert!(command_start("history += 1").is_none());
        assert!(command_start("balls generate").is_none());
        assert!(command_start("let x = 1").is_none());
        assert!(command_start("ball").is_some());
    }
    #[test]
    fn substitution() {
        let s = preprocess("ball create radius [r*2] position @x 0 ; comment", false).unwrap();
        assert!(
            s.starts_with("__cmd(`ball create radius ${r*2} position ${if is_def_var(\"x\")"),
            "{s}"
        );
        let s = preprocess("fish callback add @servo 9.0", false).unwrap();
        assert_eq!(s, "__cmd(`fish callback add @servo 9.0`);");
        let s = preprocess("model solve fish-halt @stop ratio 1e-3", false).unwrap();
        assert!(s.contains("fish-halt @stop"), "{s}");
        // Blanks inside an inline expression do not shift the word count.
        let s = preprocess(
            "plot model file [out.dir() + \"/a.png\"] color @mark",
            false,
        )
        .unwrap();
        assert!(s.ends_with("color @mark`);"), "{s}");
    }
    #[test]
    fn lines_are_preserved() {
        let src = "let a = 1;\nball generate ...\n  number 3\nfn f() {\n  let b = 2;\n  model cycle 1\n}\nlet c;";
        let s = preprocess(src, false).unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines.len(), 8);
        assert_eq!(lines[0], "__gdef(\"a\"); a = 1;");
        assert!(
            lines[1].starts_with("__cmd(`ball generate") && lines[1].ends_with(" number 3`);"),
            "{}",
            lines[1]
        );
        assert_eq!(lines[2], "");
        assert_eq!(lines[4], "  let b = 2;");
        assert_eq!(lines[5], "  __cmd(`model cycle 1`);");
        assert_eq!(lines[7], "__gdef(\"c\");");
    }
    #[test]
    fn every_top_level_let_of_a_line_is_a_global() {
        let (s, sh) =
            preprocess_mapped("let a = 1; let b = a + q; if a { let c = 3; }", false).unwrap();
        assert_eq!(
            s,
            "__gdef(\"a\"); a = 1; __gdef(\"b\"); b = a + q; if a { let c = 3; }"
        );
        // `q` (user column 24) after two rewrites.
        let q = s.find('q').unwrap() + 1;
        assert_eq!(map_col(&sh, 1, q), 24);
        // Inside the generated part of the second: the user's `let`.
        let g = s.rfind("__gdef").unwrap() + 1;
        assert_eq!(map_col(&sh, 1, g + 3), 12);
        // Only statement starts outside strings, comments and blocks.
        for (src, n) in [
            ("print(\"x; let y = 1\");", 0),
            ("let s = \"x; let y = 2\";", 1),
            ("let a = 1; // let b = 2;", 1),
            ("for i in 0..3 { let t = i; let u = t; }", 0),
            ("let a = 1; /* let b = 2; */", 1),
            ("let c = 'x'; letter = 3;", 1),
            ("if true { 1 } let z = 3;", 1),
        ] {
            let s = preprocess(src, false).unwrap();
            assert_eq!(s.matches("__gdef").count(), n, "{src} -> {s}");
        }
    }
    #[test]
    fn errors_have_positions() {
        let e = preprocess("x = 1;\nball create radius [1", false).unwrap_err();
        assert_eq!(e.line, 2);
        assert_eq!(e.col, 20);
    }
}
