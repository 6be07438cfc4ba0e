//! The one error type of the command language.
//!
//! Its fields have a stable meaning that tests and a catalogue of bad inputs
//! can assert on: the command (`ball generate`), the offending word or value,
//! what was expected, and a suggestion when a close keyword exists.

use std::fmt;

/// A command error: nothing was changed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CmdError {
    /// The command, e.g. `ball generate`.
    pub command: String,
    /// The offending word or value ("" when the line ended too early).
    pub word: String,
    /// What was expected or why the value was refused.
    pub expected: String,
    /// A close keyword, if any ("did you mean").
    pub suggestion: Option<String>,
}

impl CmdError {
    /// Builds an error.
    pub fn new(
        command: impl Into<String>,
        word: impl Into<String>,
        expected: impl Into<String>,
    ) -> CmdError {
        CmdError {
            command: command.into(),
            word: word.into(),
            expected: expected.into(),
            suggestion: None,
        }
    }
    /// Adds a suggestion.
    pub fn suggest(mut self, s: Option<String>) -> CmdError {
        self.suggestion = s;
        self
    }
}

impl fmt::Display for CmdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.word.is_empty() {
            write!(f, "{}: {}", self.command, self.expected)?;
        } else {
            write!(f, "{}: '{}': {}", self.command, self.word, self.expected)?;
        }
        if let Some(s) = &self.suggestion {
            write!(f, " (did you mean '{s}'?)")?;
        }
        Ok(())
    }
}

impl std::error::Error for CmdError {}

/// Levenshtein distance (for "did you mean").
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The closest candidate to `word`, if close enough to be a likely typo.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let w = word.to_ascii_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(&w, c);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    let (d, c) = best?;
    let limit = (w.len().max(c.len()) / 3).max(1) + usize::from(w.len() > 5);
    (d <= limit).then(|| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn suggestions() {
        assert_eq!(
            closest("nuber", ["number", "radius", "box"]),
            Some("number".into())
        );
        assert_eq!(closest("zzzzzz", ["number", "radius", "box"]), None);
        let e = CmdError::new("ball generate", "nuber", "unknown keyword")
            .suggest(Some("number".into()));
        assert_eq!(
            e.to_string(),
            "ball generate: 'nuber': unknown keyword (did you mean 'number'?)"
        );
    }
}
