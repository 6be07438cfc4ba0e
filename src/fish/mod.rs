//! FISH, PFC's scripting language, run by translating it to rhai.
//!
//! PFC command files define FISH functions (`fish define f(a) … end`, PFC 5
//! `define f … end`), set parameters on `[x = 1]` lines, call functions
//! (`@f`, `@f(2)`) and put FISH values in commands (`[2*r]`, `@x`). rpfc
//! translates each piece of FISH into rhai, line for line
//! ([`translate`]), and runs it in the session's rhai engine, where FISH
//! intrinsics (`ball.pos.x(bp)`, `math.sqrt`, `table.x(1, n)`) are native
//! functions ([`intrinsics`]). FISH and rhai are therefore one world: the
//! same functions, the same globals, the same callbacks, the same speed.
//!
//! What differs from rhai, and how it is kept: FISH names are
//! case-insensitive (translated in lower case); a variable is created with
//! 0 on first use; a function returns the value of its own name; arrays and
//! matrices index from 1; `=` compares in conditions. See docs/FISH.md for
//! the constructs and intrinsics rpfc runs; anything else is an error that
//! names it.
//!
//! Adding an intrinsic: a row in [`intrinsics`] (its FISH name and its
//! native function). Adding a statement: [`translate::Translator`].

pub mod intrinsics;
pub mod lex;
pub mod translate;

/// A FISH error at the user's line and column.
#[derive(Clone, Debug, PartialEq)]
pub struct FishError {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based).
    pub col: usize,
    /// What is wrong and what was expected.
    pub msg: String,
}

impl std::fmt::Display for FishError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.col, self.msg)
    }
}

impl std::error::Error for FishError {}
