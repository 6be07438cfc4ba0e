//! FISH tokens: one logical line at a time, each token with the column
//! (1-based, in characters) where the user wrote it.
//!
//! FISH is case-insensitive, so names come out in lower case; dotted names
//! (`ball.pos.x`, `math.pi`) are one token, as FISH reads them.

use super::FishError;

/// A FISH token.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// A name, lower case, dots included.
    Name(String),
    /// An integer literal.
    Int(i64),
    /// A real literal.
    Real(f64),
    /// A string literal (its contents).
    Str(String),
    /// An operator or punctuation: `( ) , + - * / % ^ = == # != < > <= >= & | ! -> @ [ ]`.
    Op(&'static str),
}

/// A token and its column.
#[derive(Clone, Debug, PartialEq)]
pub struct Spanned {
    /// The token.
    pub tok: Tok,
    /// Column (1-based, characters) in the user's line.
    pub col: usize,
}

const OPS: &[&str] = &[
    "->", "==", "!=", "<=", ">=", "<>", "(", ")", ",", "+", "-", "*", "/", "^", "=", "#", "<", ">",
    "&", "|", "!", "@", "[", "]", "%",
];

/// Tokens of `text` (a logical line without its comment); `line` and
/// `col0` (the column of `text`'s first character) place errors.
pub fn tokens(text: &str, line: usize, col0: usize) -> Result<Vec<Spanned>, FishError> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let err = |i: usize, msg: String| FishError {
        line,
        col: col0 + i,
        msg,
    };
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
            continue;
        }
        let col = col0 + i;
        if ch == ';' {
            break;
        }
        if ch == '\'' || ch == '"' {
            let mut j = i + 1;
            let mut s = String::new();
            while j < c.len() && c[j] != ch {
                s.push(c[j]);
                j += 1;
            }
            if j >= c.len() {
                return Err(err(i, format!("unclosed string: missing {ch}")));
            }
            out.push(Spanned {
                tok: Tok::Str(s),
                col,
            });
            i = j + 1;
            continue;
        }
        if ch.is_ascii_digit() || (ch == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let mut j = i;
            let mut real = false;
            while j < c.len() && c[j].is_ascii_digit() {
                j += 1;
            }
            let exp_after_dot = c.get(j + 1).is_some_and(|d| *d == 'e' || *d == 'E')
                && c.get(j + 2)
                    .is_some_and(|d| d.is_ascii_digit() || *d == '-' || *d == '+');
            if j < c.len()
                && c[j] == '.'
                && (exp_after_dot || !c.get(j + 1).is_some_and(|d| d.is_ascii_alphabetic()))
            {
                real = true;
                j += 1;
                while j < c.len() && c[j].is_ascii_digit() {
                    j += 1;
                }
            }
            if j < c.len() && (c[j] == 'e' || c[j] == 'E') {
                let mut k = j + 1;
                if k < c.len() && (c[k] == '+' || c[k] == '-') {
                    k += 1;
                }
                if k < c.len() && c[k].is_ascii_digit() {
                    real = true;
                    j = k;
                    while j < c.len() && c[j].is_ascii_digit() {
                        j += 1;
                    }
                }
            }
            let s: String = c[i..j].iter().collect();
            let tok = if real {
                Tok::Real(
                    s.parse()
                        .map_err(|_| err(i, format!("'{s}' is not a number")))?,
                )
            } else {
                match s.parse::<i64>() {
                    Ok(n) => Tok::Int(n),
                    Err(_) => Tok::Real(
                        s.parse()
                            .map_err(|_| err(i, format!("'{s}' is not a number")))?,
                    ),
                }
            };
            out.push(Spanned { tok, col });
            i = j;
            continue;
        }
        if ch.is_alphabetic() || ch == '_' || ch == '$' {
            let mut j = i;
            while j < c.len()
                && (c[j].is_alphanumeric()
                    || c[j] == '_'
                    || c[j] == '$'
                    || (c[j] == '.' && c.get(j + 1).is_some_and(|d| d.is_alphabetic())))
            {
                j += 1;
            }
            let s: String = c[i..j].iter().collect::<String>().to_lowercase();
            out.push(Spanned {
                tok: Tok::Name(s),
                col,
            });
            i = j;
            continue;
        }
        let rest: String = c[i..(i + 2).min(c.len())].iter().collect();
        match OPS.iter().find(|op| rest.starts_with(**op)) {
            Some(op) => {
                let op: &'static str = if *op == "<>" { "!=" } else { op };
                out.push(Spanned {
                    tok: Tok::Op(op),
                    col,
                });
                i += if op.len() == 2 || rest == "<>" { 2 } else { 1 };
            }
            None => return Err(err(i, format!("unexpected character '{ch}' in FISH code"))),
        }
    }
    Ok(out)
}

/// The index just past the `close` that matches the `open` at `chars[at]`
/// (nesting counted); None when it is not closed.
pub fn matching(chars: &[char], at: usize, open: char, close: char) -> Option<usize> {
    let mut depth = 0usize;
    for (j, &c) in chars.iter().enumerate().skip(at) {
        if c == open {
            depth += 1;
        } else if c == close {
            depth = depth.saturating_sub(1);
            if depth == 0 {
                return Some(j + 1);
            }
        }
    }
    None
}

/// `text` without its `;` comment (quotes respected).
pub fn strip_comment(text: &str) -> &str {
    let mut q: Option<char> = None;
    for (i, ch) in text.char_indices() {
        match q {
            Some(c) if ch == c => q = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => q = Some(ch),
            None if ch == ';' => return &text[..i],
            None => {}
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn names_numbers_strings_ops() {
        let t = tokens("Ball.Pos.X(bp) = 1.5e3 # 'a b' ^ 2 -> .5 <> 3", 1, 1).unwrap();
        let toks: Vec<Tok> = t.into_iter().map(|s| s.tok).collect();
        assert_eq!(
            toks,
            vec![
                Tok::Name("ball.pos.x".into()),
                Tok::Op("("),
                Tok::Name("bp".into()),
                Tok::Op(")"),
                Tok::Op("="),
                Tok::Real(1500.0),
                Tok::Op("#"),
                Tok::Str("a b".into()),
                Tok::Op("^"),
                Tok::Int(2),
                Tok::Op("->"),
                Tok::Real(0.5),
                Tok::Op("!="),
                Tok::Int(3),
            ]
        );
    }
    #[test]
    fn columns_and_errors() {
        let t = tokens("a = b", 3, 5).unwrap();
        assert_eq!(t[2].col, 9);
        let e = tokens("x = 'open", 2, 1).unwrap_err();
        assert_eq!((e.line, e.col), (2, 5));
        let e = tokens("x = 3 ~ 4", 2, 1).unwrap_err();
        assert_eq!(e.col, 7);
        assert_eq!(strip_comment("a = 'x;y' ; note"), "a = 'x;y' ");
    }
}
