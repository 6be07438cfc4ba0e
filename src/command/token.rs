//! Tokens of a command line (DESIGN §3): words, numbers, quoted strings and
//! vectors `(x,y)`. `;` outside quotes starts a comment. By the time a line
//! reaches here, `[expr]` and `@name` have been substituted by the script
//! layer, except `@f` where a command takes a function name.
//!
//! A new token kind is a [`Tok`] variant recognised in [`tokenize`] and
//! read by a [`crate::command::Cursor`] method.

use super::error::CmdError;

/// One token.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// A bare word (keyword or name).
    Word(String),
    /// A number, with its text.
    Num(f64, String),
    /// A quoted string.
    Str(String),
    /// A vector `(x,y)`.
    Vec(f64, f64),
    /// `@name` (a function name where a command takes one).
    At(String),
}

impl Tok {
    /// The token as the user wrote it (for messages and the canonical printer).
    pub fn text(&self) -> String {
        match self {
            Tok::Word(w) => w.clone(),
            Tok::Num(_, t) => t.clone(),
            Tok::Str(s) => format!("'{s}'"),
            Tok::Vec(x, y) => format!("({x},{y})"),
            Tok::At(n) => format!("@{n}"),
        }
    }
}

/// Removes a `;` comment (outside quotes).
pub fn strip_comment(line: &str) -> &str {
    let mut q: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match q {
            Some(c) if ch == c => q = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => q = Some(ch),
            None if ch == ';' => return &line[..i],
            None => {}
        }
    }
    line
}

fn parse_num(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() {
        return None;
    }
    let first = t.chars().next()?;
    if !(first.is_ascii_digit() || first == '.' || first == '-' || first == '+') {
        return None;
    }
    let v: f64 = t.parse().ok()?;
    Some(v)
}

/// Splits a command line into tokens.
pub fn tokenize(cmd: &str, line: &str) -> Result<Vec<Tok>, CmdError> {
    let s = strip_comment(line);
    let chars: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        // Brackets separate like commas, so a rhai array interpolated with
        // [expr] (`[1.0, 2.0]`) reads as the numbers of a list property.
        if c.is_whitespace() || c == ',' || c == '=' || c == '[' || c == ']' {
            i += 1;
            continue;
        }
        if c == '\'' || c == '"' {
            let start = i + 1;
            let mut j = start;
            while j < chars.len() && chars[j] != c {
                j += 1;
            }
            if j >= chars.len() {
                let text: String = chars[i..].iter().collect();
                return Err(CmdError::new(
                    cmd,
                    text,
                    "unterminated string (missing closing quote)",
                ));
            }
            out.push(Tok::Str(chars[start..j].iter().collect()));
            i = j + 1;
            continue;
        }
        if c == '(' {
            let mut j = i + 1;
            while j < chars.len() && chars[j] != ')' {
                j += 1;
            }
            let text: String = chars[i..(j + 1).min(chars.len())].iter().collect();
            if j >= chars.len() {
                return Err(CmdError::new(
                    cmd,
                    text,
                    "unterminated vector (missing ')')",
                ));
            }
            let inner: String = chars[i + 1..j].iter().collect();
            let parts: Vec<&str> = inner
                .split(|ch: char| ch == ',' || ch.is_whitespace())
                .filter(|p| !p.is_empty())
                .collect();
            if parts.len() != 2 {
                return Err(CmdError::new(cmd, text, "a vector of two numbers (x,y)"));
            }
            match (parse_num(parts[0]), parse_num(parts[1])) {
                (Some(x), Some(y)) => out.push(Tok::Vec(x, y)),
                _ => return Err(CmdError::new(cmd, text, "a vector of two numbers (x,y)")),
            }
            i = j + 1;
            continue;
        }
        let start = i;
        while i < chars.len()
            && !(chars[i].is_whitespace() || matches!(chars[i], ',' | '(' | '=' | '[' | ']'))
        {
            i += 1;
        }
        let w: String = chars[start..i].iter().collect();
        if let Some(name) = w.strip_prefix('@') {
            out.push(Tok::At(name.to_string()));
        } else if let Some(v) = parse_num(&w) {
            out.push(Tok::Num(v, w));
        } else {
            out.push(Tok::Word(w));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn tokens() {
        let t = tokenize(
            "x",
            "ball create radius 1e-3 position (0.5, -2) group 'sand' ; comment",
        )
        .unwrap();
        assert_eq!(t.len(), 8);
        assert_eq!(t[3], Tok::Num(1e-3, "1e-3".into()));
        assert_eq!(t[5], Tok::Vec(0.5, -2.0));
        assert_eq!(t[7], Tok::Str("sand".into()));
        assert!(tokenize("x", "ball group 'a").is_err());
        assert!(tokenize("x", "ball create position (1 2 3)").is_err());
        let t = tokenize("x", "range position-x -1 1").unwrap();
        assert_eq!(t[1], Tok::Word("position-x".into()));
        assert_eq!(t[2], Tok::Num(-1.0, "-1".into()));
    }
}
