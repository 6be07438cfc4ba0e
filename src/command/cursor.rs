//! A cursor over the tokens of one command, with PFC's keyword rules:
//! case-insensitive, a unique prefix is enough, an exact match wins over a
//! prefix, hyphen parts abbreviate part by part (DESIGN §3). Every value read is also written, in full spelling,
//! to the canonical form of the command ([`Cursor::canonical`]).
//!
//! A new kind of value gets a reader here that consumes its tokens, pushes
//! its canonical text and returns a [`CmdError`] naming the word otherwise.

use super::error::{closest, CmdError};
use super::token::Tok;
use crate::math::Vec2;

/// Whether each `-`-separated part of `word` starts the same part of `kw`
/// (`vel-x` for `velocity-x`).
fn parts_abbreviate(word: &str, kw: &str) -> bool {
    let (w, k): (Vec<&str>, Vec<&str>) = (word.split('-').collect(), kw.split('-').collect());
    w.len() == k.len() && w.iter().zip(&k).all(|(a, b)| b.starts_with(a))
}

/// Resolves `word` against `kws` by PFC's rules (DESIGN §3): an exact match,
/// else a unique prefix, else a unique keyword abbreviated part by part at
/// its hyphens (`vel-x`, `force-app-x`). Where the hits are one keyword
/// and keywords that all extend it (`vel` hits `velocity`, `velocity-x`,
/// `velocity-y`), the word means that stem, as PFC users type it; other
/// ambiguities are errors listing the choices.
pub fn match_keyword(
    cmd: &str,
    word: &str,
    kws: &[&'static str],
) -> Result<&'static str, CmdError> {
    let w = word.to_ascii_lowercase();
    if let Some(k) = kws.iter().find(|k| **k == w) {
        return Ok(k);
    }
    let mut hits: Vec<&'static str> = kws.iter().copied().filter(|k| k.starts_with(&w)).collect();
    if hits.is_empty() && w.contains('-') {
        hits = kws
            .iter()
            .copied()
            .filter(|k| parts_abbreviate(&w, k))
            .collect();
    }
    hits.dedup();
    if hits.len() > 1 {
        // The stem: the shortest hit, when every other hit extends it.
        if let Some(stem) = hits.iter().copied().min_by_key(|k| k.len()) {
            if hits.iter().all(|k| k.starts_with(stem)) {
                return Ok(stem);
            }
        }
    }
    match hits.len() {
        1 => Ok(hits[0]),
        0 => Err(CmdError::new(
            cmd,
            word,
            format!("unknown keyword; expected one of: {}", kws.join(", ")),
        )
        .suggest(closest(&w, kws.iter().copied()))),
        _ => Err(CmdError::new(
            cmd,
            word,
            format!("ambiguous abbreviation; could be: {}", hits.join(", ")),
        )),
    }
}

/// Cursor over a command's tokens.
pub struct Cursor<'a> {
    /// The command name used in errors (`ball generate`).
    pub cmd: String,
    toks: &'a [Tok],
    /// Position of the next token.
    pub pos: usize,
    canon: Vec<String>,
    /// Names of the model's geometry sets, for `range geometry` to check
    /// (`None`: not known here, not checked).
    pub geometry_sets: Option<Vec<String>>,
}

impl<'a> Cursor<'a> {
    /// A cursor at the start of `toks`.
    pub fn new(cmd: impl Into<String>, toks: &'a [Tok]) -> Cursor<'a> {
        Cursor {
            cmd: cmd.into(),
            toks,
            pos: 0,
            canon: Vec::new(),
            geometry_sets: None,
        }
    }
    /// The canonical spelling of what was read so far.
    pub fn canonical(&self) -> String {
        self.canon.join(" ")
    }
    /// Adds a word to the command name used in errors (after a sub-command).
    pub fn sub(&mut self, s: &str) {
        self.cmd = format!("{} {s}", self.cmd);
    }
    /// Records a canonical word.
    pub fn canon_push(&mut self, s: impl Into<String>) {
        self.canon.push(s.into());
    }
    /// True when every token was read.
    pub fn at_end(&self) -> bool {
        self.pos >= self.toks.len()
    }
    /// The next token.
    pub fn peek(&self) -> Option<&'a Tok> {
        self.toks.get(self.pos)
    }
    /// The tokens not read yet.
    pub fn rest(&self) -> &'a [Tok] {
        &self.toks[self.pos.min(self.toks.len())..]
    }
    /// The next token if it is a word.
    pub fn peek_word(&self) -> Option<&'a str> {
        match self.peek() {
            Some(Tok::Word(w)) => Some(w.as_str()),
            _ => None,
        }
    }
    /// An error about the next token (or the end of the line).
    pub fn err(&self, expected: impl Into<String>) -> CmdError {
        let word = self.peek().map(|t| t.text()).unwrap_or_default();
        let mut e = expected.into();
        if word.is_empty() {
            e = format!("missing value: expected {e}");
        }
        CmdError::new(self.cmd.clone(), word, e)
    }
    /// An error about an arbitrary word.
    pub fn err_word(&self, word: impl Into<String>, expected: impl Into<String>) -> CmdError {
        CmdError::new(self.cmd.clone(), word, expected)
    }
    /// Reads an optional keyword: `Ok(None)` at the end of the line, an error
    /// for a word that matches none.
    pub fn keyword(&mut self, kws: &[&'static str]) -> Result<Option<&'static str>, CmdError> {
        match self.peek() {
            None => Ok(None),
            Some(Tok::Word(w)) => {
                let k = match_keyword(&self.cmd, w, kws)?;
                self.pos += 1;
                self.canon.push(k.to_string());
                Ok(Some(k))
            }
            Some(t) => Err(self.err_word(
                t.text(),
                format!("expected a keyword: one of {}", kws.join(", ")),
            )),
        }
    }
    /// Reads a required keyword.
    pub fn expect_keyword(&mut self, kws: &[&'static str]) -> Result<&'static str, CmdError> {
        match self.keyword(kws)? {
            Some(k) => Ok(k),
            None => Err(self.err(format!("one of {}", kws.join(", ")))),
        }
    }
    /// Consumes the next word if it matches one of `kws` (no error otherwise).
    pub fn try_keyword(&mut self, kws: &[&'static str]) -> Option<&'static str> {
        let w = self.peek_word()?;
        let k = match_keyword(&self.cmd, w, kws).ok()?;
        self.pos += 1;
        self.canon.push(k.to_string());
        Some(k)
    }
    /// Reads a number.
    pub fn number(&mut self, what: &str) -> Result<f64, CmdError> {
        match self.peek() {
            Some(Tok::Num(v, t)) => {
                if !v.is_finite() {
                    return Err(self.err(format!("a finite number for {what}")));
                }
                self.pos += 1;
                self.canon.push(t.clone());
                Ok(*v)
            }
            _ => Err(self.err(format!("a number for {what}"))),
        }
    }
    /// Reads a number that must be ≥ 0 (or > 0 when `strict`).
    pub fn nonneg(&mut self, what: &str, strict: bool) -> Result<f64, CmdError> {
        let t = self.peek().map(|t| t.text()).unwrap_or_default();
        let v = self.number(what)?;
        if v < 0.0 || (strict && v == 0.0) {
            let need = if strict {
                "positive"
            } else {
                "zero or positive"
            };
            return Err(self.err_word(t, format!("{what} must be {need}")));
        }
        Ok(v)
    }
    /// True if the next token is a number.
    pub fn next_is_number(&self) -> bool {
        matches!(self.peek(), Some(Tok::Num(..)))
    }
    /// Reads a non-negative integer.
    pub fn uint(&mut self, what: &str) -> Result<u64, CmdError> {
        let t = self.peek().map(|t| t.text()).unwrap_or_default();
        let v = self.number(what)?;
        if v < 0.0 || v.fract() != 0.0 || v > 9.007e15 {
            return Err(self.err_word(t, format!("{what} must be a non-negative integer")));
        }
        Ok(v as u64)
    }
    /// True if the next token is a number or a vector `(x,y)`.
    pub fn next_is_value(&self) -> bool {
        matches!(self.peek(), Some(Tok::Num(..) | Tok::Vec(..)))
    }
    /// Reads two numbers written `(a,b)` or `a b` (a pair of bounds such as
    /// `extent (-30,30)`), naming each in errors.
    pub fn pair(&mut self, a: &str, b: &str) -> Result<(f64, f64), CmdError> {
        if let Some(Tok::Vec(..)) = self.peek() {
            let v = self.vector(&format!("{a} and {b}"))?;
            return Ok((v.x, v.y));
        }
        Ok((self.number(a)?, self.number(b)?))
    }
    /// Reads a vector: `(x,y)` or two numbers.
    pub fn vector(&mut self, what: &str) -> Result<Vec2, CmdError> {
        match self.peek() {
            Some(Tok::Vec(x, y)) => {
                if !(x.is_finite() && y.is_finite()) {
                    return Err(self.err(format!("a vector of finite numbers for {what}")));
                }
                self.pos += 1;
                self.canon.push(format!("({x},{y})"));
                Ok(Vec2::new(*x, *y))
            }
            Some(Tok::Num(..)) => {
                let x = self.number(what)?;
                let y = self.number(what)?;
                Ok(Vec2::new(x, y))
            }
            _ => Err(self.err(format!("a vector (x,y) or two numbers for {what}"))),
        }
    }
    /// Reads a name: a quoted string or a bare word.
    pub fn name(&mut self, what: &str) -> Result<String, CmdError> {
        match self.peek() {
            Some(Tok::Str(s)) | Some(Tok::Word(s)) => {
                self.pos += 1;
                self.canon.push(format!("'{s}'"));
                Ok(s.clone())
            }
            Some(Tok::Num(_, t)) => {
                self.pos += 1;
                self.canon.push(format!("'{t}'"));
                Ok(t.clone())
            }
            _ => Err(self.err(format!("a name for {what}"))),
        }
    }
    /// Reads a file name (quoted or bare); an empty name is refused.
    pub fn file_name(&mut self, what: &str) -> Result<String, CmdError> {
        let t = self.peek().map(|t| t.text()).unwrap_or_default();
        let f = self.name(what)?;
        if f.trim().is_empty() {
            return Err(self.err_word(t, format!("{what} must not be empty")));
        }
        Ok(f)
    }
    /// Reads a function name written `@f` (or a bare name).
    pub fn func(&mut self, what: &str) -> Result<String, CmdError> {
        match self.peek() {
            Some(Tok::At(s)) | Some(Tok::Word(s)) | Some(Tok::Str(s)) => {
                self.pos += 1;
                self.canon.push(format!("@{s}"));
                Ok(s.clone())
            }
            _ => Err(self.err(format!("a function name @f for {what}"))),
        }
    }
    /// Reads a boolean: on/off, true/false, yes/no, 1/0.
    pub fn boolean(&mut self, what: &str) -> Result<bool, CmdError> {
        let t = self.peek().map(|t| t.text()).unwrap_or_default();
        let v = match self.peek() {
            Some(Tok::Word(w)) => match w.to_ascii_lowercase().as_str() {
                "on" | "true" | "yes" => Some(true),
                "off" | "false" | "no" => Some(false),
                _ => None,
            },
            Some(Tok::Num(v, _)) if *v == 0.0 || *v == 1.0 => Some(*v == 1.0),
            _ => None,
        };
        match v {
            Some(b) => {
                self.pos += 1;
                self.canon.push(if b { "on" } else { "off" }.to_string());
                Ok(b)
            }
            None if t.is_empty() => Err(self.err(format!("on or off for {what}"))),
            None => Err(self.err_word(t, format!("expected on or off for {what}"))),
        }
    }
    /// Errors if anything is left.
    pub fn finish(&self) -> Result<(), CmdError> {
        match self.peek() {
            None => Ok(()),
            Some(t) => Err(self.err_word(t.text(), "unexpected extra input")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::match_keyword;

    #[test]
    fn keywords_resolve_by_pfcs_rules() {
        let kws = &[
            "force-applied",
            "force-applied-x",
            "force-applied-y",
            "velocity-x",
            "velocity-y",
            "position",
        ];
        let m = |w| match_keyword("t", w, kws);
        assert_eq!(m("FORCE-APPLIED-X"), Ok("force-applied-x"), "exact");
        assert_eq!(m("pos"), Ok("position"), "unique prefix");
        assert_eq!(m("vel-x"), Ok("velocity-x"), "part by part");
        assert_eq!(m("f-a-y"), Ok("force-applied-y"), "part by part");
        assert_eq!(m("force-app"), Ok("force-applied"), "the stem");
        assert_eq!(m("force-app-x"), Ok("force-applied-x"), "part by part");
        assert_eq!(m("f"), Ok("force-applied"), "the stem");
        let e = m("vel").unwrap_err();
        assert!(e.expected.contains("ambiguous"), "no stem: {e}");
        assert!(m("speed").is_err());
        let kws = &["velocity", "velocity-x", "velocity-y", "vertices"];
        let m = |w| match_keyword("t", w, kws);
        assert_eq!(m("vel"), Ok("velocity"), "the stem");
        assert_eq!(m("vel-y"), Ok("velocity-y"));
        assert!(m("ve").unwrap_err().expected.contains("ambiguous"));
    }
}
