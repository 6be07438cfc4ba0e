//! FISH to rhai, line for line: each line of FISH becomes one line of rhai
//! (a continued line becomes its first line, the rest blank), so rhai's line
//! numbers are the user's, and each output line keeps a column map back to
//! the user's columns.
//!
//! The translation is direct: FISH functions become rhai functions, FISH
//! globals the session's host-held globals (read and written by name from
//! any function, as FISH globals are), FISH intrinsics calls of the native
//! functions of [`super::intrinsics`]. So FISH runs at rhai's speed, and
//! FISH and rhai call each other's functions.
//!
//! Names: arguments, `local` names, loop variables and the function's own
//! name (its return value) are rhai locals, hoisted to the function's first
//! line (FISH locals live for the whole function and start at 0). Any other
//! name is a global, created with 0 when the function is defined, unless it
//! names a function, which is then called (`wlx` means `wlx()`). `name(i)`
//! indexes a variable (1-based, as FISH arrays and matrices are) and calls
//! anything else.
//!
//! Adding a construct: a case in `Translator::statement` (statements) or
//! `Parser` (expressions); an intrinsic goes in [`super::intrinsics`].

use super::lex::{self, Spanned, Tok};
use super::FishError;
use std::collections::BTreeSet;

/// One logical line of the user's file.
#[derive(Clone, Debug)]
pub struct SrcLine {
    /// Line number (1-based) of its first physical line.
    pub no: usize,
    /// The text, continuations joined, comment removed.
    pub text: String,
    /// Column (1-based) of `text`'s first character in the physical line.
    pub col0: usize,
    /// Physical lines joined onto this one.
    pub extra: usize,
    /// Where the joined pieces come from: (character offset in `text`,
    /// physical line, its column); empty for a line on its own.
    pub segs: Vec<(usize, usize, usize)>,
}

impl SrcLine {
    /// The physical line and column of column `col` of the joined text.
    pub fn place(&self, col: usize) -> (usize, usize) {
        let off = col.saturating_sub(self.col0);
        match self.segs.iter().rev().find(|(o, _, _)| *o <= off) {
            Some((o, line, c)) => (*line, c + (off - o)),
            None => (self.no, col),
        }
    }
}

/// A map from columns of a rhai line to the user's columns: pairs (rhai
/// column, user column), both 1-based, increasing in the rhai column.
pub type ColMap = Vec<(usize, usize)>;

/// The user's column for rhai column `col` (0 when unknown).
pub fn user_col(map: &ColMap, col: usize) -> usize {
    map.iter()
        .take_while(|(r, _)| *r <= col)
        .last()
        .or(map.first())
        .map(|(_, u)| *u)
        .unwrap_or(0)
}

/// What the translator needs to know about the session.
pub trait Names {
    /// Whether a function (FISH or rhai) of this name is defined.
    fn is_function(&self, name: &str) -> bool;
    /// Whether a global variable of this name exists.
    fn is_global(&self, name: &str) -> bool;
    /// Whether an intrinsic exists, as a getter (`set` false) or a setter.
    fn is_intrinsic(&self, name: &str, set: bool) -> bool;
}

/// A translated function.
#[derive(Clone, Debug)]
pub struct Function {
    /// Its name (lower case).
    pub name: String,
    /// rhai source, one line per physical line of the definition.
    pub lines: Vec<String>,
    /// Column maps of `lines`.
    pub maps: Vec<ColMap>,
    /// Globals it uses (created with 0 if absent when it is defined).
    pub globals: BTreeSet<String>,
    /// It contains `whilestepping` (PFC 5: call it every cycle).
    pub whilestepping: bool,
}

/// Words that start FISH statements rather than name variables.
const STATEMENT_WORDS: &[&str] = &[
    "if",
    "else",
    "elseif",
    "endif",
    "end_if",
    "loop",
    "endloop",
    "end_loop",
    "local",
    "global",
    "caseof",
    "case_of",
    "case",
    "endcase",
    "end_case",
    "section",
    "endsection",
    "end_section",
    "exit",
    "continue",
    "command",
    "endcommand",
    "end_command",
    "return",
    "whilestepping",
];

/// rhai words a FISH name may not be; such names get a trailing `_`.
const RHAI_WORDS: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "call",
    "case",
    "catch",
    "const",
    "continue",
    "curry",
    "debug",
    "default",
    "do",
    "else",
    "eval",
    "exit",
    "export",
    "false",
    "fn",
    "for",
    "global",
    "go",
    "goto",
    "if",
    "import",
    "in",
    "is",
    "let",
    "loop",
    "match",
    "module",
    "new",
    "nil",
    "null",
    "package",
    "print",
    "private",
    "protected",
    "public",
    "return",
    "shared",
    "spawn",
    "static",
    "super",
    "switch",
    "sync",
    "this",
    "thread",
    "throw",
    "true",
    "try",
    "type_of",
    "until",
    "use",
    "var",
    "void",
    "while",
    "with",
    "yield",
    "fn_ptr",
    "is_def_fn",
    "is_def_var",
    "is_shared",
    "type",
    "Fn",
    "range",
];

/// The rhai spelling of a FISH name.
pub fn rhai_name(name: &str) -> String {
    if RHAI_WORDS.contains(&name) {
        return format!("{name}_");
    }
    if name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return name.to_string();
    }
    // `$` and letters rhai does not take in names (`$a`, `ä`).
    let mut out = String::from("__n");
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            out.push(c);
        } else {
            out.push_str(&format!("_u{:x}_", c as u32));
        }
    }
    out
}

/// The rhai function of intrinsic `name` (`ball.pos.x` → `__fx_ball_pos_x`;
/// PFC 5's `meas.` is `measure.`).
pub fn intrinsic_fn(name: &str, set: bool) -> String {
    let name = canonical_intrinsic(name);
    let mut s = format!("__fx_{}", name.replace('.', "_"));
    if set {
        s.push_str("_set");
    }
    s
}

/// The spelling intrinsics are registered under (PFC 5's `meas.stress`
/// is `measure.stress`).
pub fn canonical_intrinsic(name: &str) -> std::borrow::Cow<'_, str> {
    match name.strip_prefix("meas.") {
        Some(rest) => format!("measure.{rest}").into(),
        None => name.into(),
    }
}

/// Output line under construction, with its column map.
#[derive(Default)]
struct Out {
    s: String,
    len: usize,
    map: ColMap,
}

impl Out {
    fn push(&mut self, text: &str, col: Option<usize>) {
        if let Some(c) = col {
            self.map.push((self.len + 1, c));
        }
        self.s.push_str(text);
        self.len += text.chars().count();
    }
}

/// Expression tree.
#[derive(Clone, Debug)]
enum Ex {
    Int(i64, usize),
    Real(f64, usize),
    Str(String, usize),
    Bool(bool, usize),
    Null(usize),
    Name(String, usize),
    Call(String, Vec<Ex>, usize),
    /// `a[i]`, `m[i, j]` (FISH 7's brackets): always an index.
    Index(String, Vec<Ex>, usize),
    Un(&'static str, Box<Ex>, usize),
    Bin(&'static str, Box<Ex>, Box<Ex>, usize),
    Comp(Box<Ex>, &'static str, usize),
}

impl Ex {
    fn col(&self) -> usize {
        match self {
            Ex::Int(_, c)
            | Ex::Real(_, c)
            | Ex::Str(_, c)
            | Ex::Bool(_, c)
            | Ex::Null(c)
            | Ex::Name(_, c)
            | Ex::Call(_, _, c)
            | Ex::Index(_, _, c)
            | Ex::Un(_, _, c)
            | Ex::Bin(_, _, _, c)
            | Ex::Comp(_, _, c) => *c,
        }
    }
    /// Whether its value is a boolean for sure (rhai's `if` needs one).
    fn is_bool(&self) -> bool {
        match self {
            Ex::Bool(..) => true,
            Ex::Un("!", ..) => true,
            Ex::Bin(op, ..) => matches!(*op, "==" | "!=" | "<" | ">" | "<=" | ">=" | "&&" | "||"),
            _ => false,
        }
    }
}

/// Parses expressions from tokens.
struct Parser<'t> {
    t: &'t [Spanned],
    i: usize,
    line: usize,
    end_col: usize,
    depth: usize,
}

/// How deeply expressions may nest (brackets, signs, powers): deeper input
/// is an error, not a stack overflow.
const MAX_DEPTH: usize = 200;

impl<'t> Parser<'t> {
    fn new(t: &'t [Spanned], line: usize, end_col: usize) -> Self {
        Parser {
            t,
            i: 0,
            line,
            end_col,
            depth: 0,
        }
    }
    fn peek(&self) -> Option<&'t Tok> {
        self.t.get(self.i).map(|s| &s.tok)
    }
    fn col(&self) -> usize {
        self.t.get(self.i).map(|s| s.col).unwrap_or(self.end_col)
    }
    fn err(&self, msg: impl Into<String>) -> FishError {
        FishError {
            line: self.line,
            col: self.col(),
            msg: msg.into(),
        }
    }
    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }
    fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Tok::Name(n)) if n == w)
    }
    fn expect_op(&mut self, op: &str) -> Result<(), FishError> {
        if self.is_op(op) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.err(format!("expected '{op}'")))
        }
    }
    fn at_end(&self) -> bool {
        self.i >= self.t.len()
    }
    fn expr(&mut self) -> Result<Ex, FishError> {
        self.or()
    }
    /// Counts one level of nesting (undone by [`Self::leave`]).
    fn enter(&mut self) -> Result<(), FishError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.err(format!(
                "expression nested more than {MAX_DEPTH} levels deep"
            )));
        }
        Ok(())
    }
    fn leave(&mut self) {
        self.depth -= 1;
    }
    /// One left-associative level: operands from `next`, operators `ops`
    /// (FISH's spelling, an operator or a word, and rhai's).
    fn level(
        &mut self,
        ops: &[(&str, &'static str)],
        next: fn(&mut Self) -> Result<Ex, FishError>,
    ) -> Result<Ex, FishError> {
        let mut l = next(self)?;
        loop {
            let Some(op) = ops
                .iter()
                .find(|(t, _)| self.is_op(t) || self.is_word(t))
                .map(|(_, r)| *r)
            else {
                return Ok(l);
            };
            let c = self.col();
            self.i += 1;
            let r = next(self)?;
            l = Ex::Bin(op, Box::new(l), Box::new(r), c);
        }
    }
    fn or(&mut self) -> Result<Ex, FishError> {
        self.level(&[("|", "||"), ("or", "||")], Self::and)
    }
    fn and(&mut self) -> Result<Ex, FishError> {
        self.level(&[("&", "&&"), ("and", "&&")], Self::not)
    }
    /// `not a = b` is `not (a = b)`: negation binds below comparisons.
    fn not(&mut self) -> Result<Ex, FishError> {
        let c = self.col();
        if self.is_op("!") || self.is_word("not") {
            self.i += 1;
            self.enter()?;
            let e = self.not();
            self.leave();
            return Ok(Ex::Un("!", Box::new(e?), c));
        }
        self.cmp()
    }
    fn cmp(&mut self) -> Result<Ex, FishError> {
        let l = self.add()?;
        let op = match self.peek() {
            Some(Tok::Op("=")) | Some(Tok::Op("==")) => "==",
            Some(Tok::Op("#")) | Some(Tok::Op("!=")) => "!=",
            Some(Tok::Op("<")) => "<",
            Some(Tok::Op(">")) => ">",
            Some(Tok::Op("<=")) => "<=",
            Some(Tok::Op(">=")) => ">=",
            _ => return Ok(l),
        };
        let c = self.col();
        self.i += 1;
        let r = self.add()?;
        Ok(Ex::Bin(op, Box::new(l), Box::new(r), c))
    }
    fn add(&mut self) -> Result<Ex, FishError> {
        self.level(&[("+", "+"), ("-", "-")], Self::mul)
    }
    fn mul(&mut self) -> Result<Ex, FishError> {
        self.level(&[("*", "*"), ("/", "/"), ("%", "%")], Self::unary)
    }
    fn unary(&mut self) -> Result<Ex, FishError> {
        let c = self.col();
        if self.is_op("-") || self.is_op("+") {
            let neg = self.is_op("-");
            self.i += 1;
            self.enter()?;
            let e = self.unary();
            self.leave();
            return Ok(if neg {
                Ex::Un("-", Box::new(e?), c)
            } else {
                e?
            });
        }
        self.power()
    }
    fn power(&mut self) -> Result<Ex, FishError> {
        let base = self.postfix()?;
        if self.is_op("^") {
            let c = self.col();
            self.i += 1;
            // Right-associative, and the exponent may carry a sign (a^-2).
            self.enter()?;
            let exp = self.unary();
            self.leave();
            let exp = exp?;
            return Ok(Ex::Bin("**", Box::new(base), Box::new(exp), c));
        }
        Ok(base)
    }
    fn postfix(&mut self) -> Result<Ex, FishError> {
        let mut e = self.primary()?;
        while self.is_op("->") {
            let c = self.col();
            self.i += 1;
            match self.peek() {
                Some(Tok::Name(n)) if n == "x" || n == "y" => {
                    let part = if n == "x" { "x" } else { "y" };
                    self.i += 1;
                    e = Ex::Comp(Box::new(e), part, c);
                }
                _ => return Err(self.err("expected x or y after '->' (a vector component)")),
            }
        }
        Ok(e)
    }
    fn args(&mut self) -> Result<Vec<Ex>, FishError> {
        self.enter()?;
        let r = self.args_inner();
        self.leave();
        r
    }
    fn args_inner(&mut self) -> Result<Vec<Ex>, FishError> {
        self.expect_op("(")?;
        let mut v = Vec::new();
        if self.is_op(")") {
            self.i += 1;
            return Ok(v);
        }
        loop {
            v.push(self.expr()?);
            if self.is_op(",") {
                self.i += 1;
                continue;
            }
            self.expect_op(")")?;
            return Ok(v);
        }
    }
    fn primary(&mut self) -> Result<Ex, FishError> {
        let c = self.col();
        let Some(t) = self.peek() else {
            return Err(self.err("expected a value, found the end of the line"));
        };
        self.i += 1;
        Ok(match t {
            Tok::Int(n) => Ex::Int(*n, c),
            Tok::Real(x) => Ex::Real(*x, c),
            Tok::Str(s) => Ex::Str(s.clone(), c),
            Tok::Op("(") | Tok::Op("[") => {
                // `[expr]` (inline FISH) inside FISH is the value itself.
                let close = if matches!(t, Tok::Op("(")) { ")" } else { "]" };
                self.enter()?;
                let e = self.expr();
                self.leave();
                let e = e?;
                self.expect_op(close)?;
                e
            }
            Tok::Op("@") => return self.primary(),
            Tok::Name(n) => match n.as_str() {
                "true" => Ex::Bool(true, c),
                "false" => Ex::Bool(false, c),
                "null" => Ex::Null(c),
                _ => {
                    if self.is_op("(") {
                        let a = self.args()?;
                        Ex::Call(n.clone(), a, c)
                    } else if self.is_op("[") && !n.contains('.') {
                        self.i += 1;
                        let mut a = vec![self.expr()?];
                        while self.is_op(",") {
                            self.i += 1;
                            a.push(self.expr()?);
                        }
                        self.expect_op("]")?;
                        Ex::Index(n.clone(), a, c)
                    } else {
                        Ex::Name(n.clone(), c)
                    }
                }
            },
            Tok::Op(o) => {
                self.i -= 1;
                return Err(self.err(format!("unexpected '{o}'; expected a value")));
            }
        })
    }
}

/// Kinds of open blocks.
#[derive(Clone, Debug, PartialEq)]
enum Block {
    /// `if`; true once its `else` is seen.
    If(bool),
    /// A loop (rhai `for`/`while`), with its jump id.
    Loop(usize),
    /// `loop for (…)`: closed by two braces.
    LoopFor(usize),
    /// `section`: a rhai `loop` run once.
    Section(usize),
    Case(usize),
    Command,
}

/// Translates FISH in one scope: a function's, or the top level's (where
/// every name is a global).
pub struct Translator<'n> {
    names: &'n dyn Names,
    /// The function's name (top level: none).
    func: Option<String>,
    locals: BTreeSet<String>,
    /// Names assigned or declared as variables in this scope.
    vars: BTreeSet<String>,
    /// Globals used.
    pub globals: BTreeSet<String>,
    blocks: Vec<Block>,
    cases: usize,
    /// Jumps (`exit loop`, `continue`, `exit section`) that leave the
    /// loops between them and their target: by the id of a loop or
    /// section, the targets whose flag is checked after it closes.
    jump_marks: std::collections::HashMap<usize, BTreeSet<usize>>,
    /// How many `case` lines of each open `caseof` have been seen.
    case_index: std::collections::HashMap<usize, usize>,
    /// The values of the `case` lines of each `caseof` line (by line):
    /// (text, line, column).
    case_values: std::collections::HashMap<usize, Vec<(String, usize, usize)>>,
    whilestepping: bool,
}

impl<'n> Translator<'n> {
    /// A translator for top-level FISH (`[x = 1]`, `@f(2)`, inline `[expr]`).
    pub fn top(names: &'n dyn Names) -> Self {
        Translator {
            names,
            func: None,
            locals: BTreeSet::new(),
            vars: BTreeSet::new(),
            globals: BTreeSet::new(),
            blocks: Vec::new(),
            cases: 0,
            case_values: Default::default(),
            jump_marks: Default::default(),
            case_index: Default::default(),
            whilestepping: false,
        }
    }

    fn is_local(&self, n: &str) -> bool {
        self.locals.contains(n)
    }

    fn is_var(&self, n: &str) -> bool {
        self.locals.contains(n) || self.vars.contains(n) || self.names.is_global(n)
    }

    /// An expression, as rhai.
    fn emit(&mut self, e: &Ex, o: &mut Out, line: usize) -> Result<(), FishError> {
        match e {
            Ex::Int(n, c) => o.push(&n.to_string(), Some(*c)),
            Ex::Real(x, c) => o.push(&format!("{x:?}"), Some(*c)),
            Ex::Str(s, c) => {
                let esc = s.replace('\\', "\\\\").replace('"', "\\\"");
                o.push(&format!("\"{esc}\""), Some(*c));
            }
            Ex::Bool(b, c) => o.push(if *b { "true" } else { "false" }, Some(*c)),
            Ex::Null(c) => o.push("()", Some(*c)),
            Ex::Name(n, c) => self.emit_name(n, *c, o, line)?,
            Ex::Call(n, args, c) => {
                if n.contains('.') {
                    if !self.names.is_intrinsic(n, false) {
                        return Err(unsupported(line, *c, n));
                    }
                    o.push(&intrinsic_fn(n, false), Some(*c));
                    self.emit_args(args, o, line)?;
                } else if self.is_var(n) && self.func.as_deref() != Some(n.as_str()) {
                    self.note_global(n);
                    o.push("__fidx(", Some(*c));
                    o.push(&rhai_name(n), None);
                    for a in args {
                        o.push(", ", None);
                        self.emit(a, o, line)?;
                    }
                    o.push(")", None);
                } else if !self.names.is_function(n) && self.names.is_intrinsic(n, false) {
                    // array(n), comp(v, i), type(x), vector(x, y), …
                    o.push(&intrinsic_fn(n, false), Some(*c));
                    self.emit_args(args, o, line)?;
                } else {
                    o.push(&rhai_name(n), Some(*c));
                    self.emit_args(args, o, line)?;
                }
            }
            Ex::Index(n, args, c) => {
                self.note_global(n);
                o.push("__fidx(", Some(*c));
                o.push(&rhai_name(n), None);
                for a in args {
                    o.push(", ", None);
                    self.emit(a, o, line)?;
                }
                o.push(")", None);
            }
            Ex::Un(op, x, c) => {
                o.push("(", Some(*c));
                o.push(op, None);
                if *op == "!" && !x.is_bool() {
                    o.push("__fb(", None);
                    self.emit(x, o, line)?;
                    o.push(")", None);
                } else {
                    self.emit(x, o, line)?;
                }
                o.push(")", None);
            }
            Ex::Bin("**", l, r, c) => {
                // FISH: an integer to a negative power is a real (2^-1 = 0.5).
                o.push("__fpow(", Some(l.col()));
                self.emit(l, o, line)?;
                o.push(", ", Some(*c));
                self.emit(r, o, line)?;
                o.push(")", None);
            }
            Ex::Bin(op, l, r, c) => {
                o.push("(", Some(l.col()));
                let logic = matches!(*op, "&&" | "||");
                self.emit_operand(l, logic, o, line)?;
                o.push(&format!(" {op} "), Some(*c));
                self.emit_operand(r, logic, o, line)?;
                o.push(")", None);
            }
            Ex::Comp(x, part, c) => {
                o.push(&format!("__fx_comp_{part}("), Some(*c));
                self.emit(x, o, line)?;
                o.push(")", None);
            }
        }
        Ok(())
    }

    fn emit_operand(
        &mut self,
        e: &Ex,
        logic: bool,
        o: &mut Out,
        line: usize,
    ) -> Result<(), FishError> {
        if logic && !e.is_bool() {
            o.push("__fb(", None);
            self.emit(e, o, line)?;
            o.push(")", None);
            Ok(())
        } else {
            self.emit(e, o, line)
        }
    }

    fn emit_args(&mut self, args: &[Ex], o: &mut Out, line: usize) -> Result<(), FishError> {
        o.push("(", None);
        for (k, a) in args.iter().enumerate() {
            if k > 0 {
                o.push(", ", None);
            }
            self.emit(a, o, line)?;
        }
        o.push(")", None);
        Ok(())
    }

    fn note_global(&mut self, n: &str) {
        if !self.is_local(n) {
            self.globals.insert(n.to_string());
        }
    }

    fn emit_name(&mut self, n: &str, c: usize, o: &mut Out, line: usize) -> Result<(), FishError> {
        if self.is_local(n) {
            o.push(&rhai_name(n), Some(c));
        } else if n.contains('.') {
            if !self.names.is_intrinsic(n, false) {
                return Err(unsupported(line, c, n));
            }
            o.push(&format!("{}()", intrinsic_fn(n, false)), Some(c));
        } else if self.names.is_function(n) && !self.vars.contains(n) {
            o.push(&format!("{}()", rhai_name(n)), Some(c));
        } else {
            self.globals.insert(n.to_string());
            o.push(&rhai_name(n), Some(c));
        }
        Ok(())
    }

    /// A condition: rhai's `if` and `while` need a boolean.
    fn emit_cond(&mut self, e: &Ex, o: &mut Out, line: usize) -> Result<(), FishError> {
        if e.is_bool() {
            self.emit(e, o, line)
        } else {
            o.push("__fb(", None);
            self.emit(e, o, line)?;
            o.push(")", None);
            Ok(())
        }
    }

    /// An expression from tokens; all tokens must be used.
    fn full_expr(&mut self, t: &[Spanned], line: usize, end_col: usize) -> Result<Ex, FishError> {
        let mut p = Parser::new(t, line, end_col);
        let e = p.expr()?;
        if !p.at_end() {
            return Err(p.err(format!(
                "unexpected {} after the expression",
                describe(&t[p.i].tok)
            )));
        }
        Ok(e)
    }

    /// Translates a FISH expression (inline `[expr]`) to rhai.
    pub fn expression(
        &mut self,
        text: &str,
        line: usize,
        col0: usize,
    ) -> Result<(String, ColMap), FishError> {
        let t = lex::tokens(text, line, col0)?;
        if t.is_empty() {
            return Err(FishError {
                line,
                col: col0,
                msg: "empty FISH expression".into(),
            });
        }
        let end = col0 + text.chars().count();
        let e = self.full_expr(&t, line, end)?;
        let mut o = Out::default();
        self.emit(&e, &mut o, line)?;
        Ok((o.s, o.map))
    }

    /// Translates one FISH statement line (an assignment or a call, at the
    /// top level or in a function) to rhai.
    pub fn statement_line(
        &mut self,
        text: &str,
        line: usize,
        col0: usize,
    ) -> Result<(String, ColMap), FishError> {
        let mut o = Out::default();
        self.statement(
            &SrcLine {
                no: line,
                text: text.to_string(),
                col0,
                extra: 0,
                segs: Vec::new(),
            },
            &mut o,
        )?;
        Ok((o.s, o.map))
    }

    /// The rhai of one statement (not a block keyword).
    fn simple(&mut self, t: &[Spanned], l: &SrcLine, o: &mut Out) -> Result<(), FishError> {
        let line = l.no;
        let end = l.col0 + l.text.chars().count();
        // Assignment: the first `=` at bracket depth 0.
        let mut depth = 0i32;
        let mut eq = None;
        for (k, s) in t.iter().enumerate() {
            match s.tok {
                Tok::Op("(") | Tok::Op("[") => depth += 1,
                Tok::Op(")") | Tok::Op("]") => depth -= 1,
                Tok::Op("=") if depth == 0 => {
                    eq = Some(k);
                    break;
                }
                _ => {}
            }
        }
        // `x += e` (FISH 7): `x = x + e`.
        let compound = t.windows(2).position(|w| {
            matches!(
                w[0].tok,
                Tok::Op("+") | Tok::Op("-") | Tok::Op("*") | Tok::Op("/")
            ) && w[1].tok == Tok::Op("=")
                && w[1].col == w[0].col + 1
        });
        if let (Some(k), Some(ceq)) = (compound, eq) {
            if ceq == k + 1 {
                let op = t[k].clone();
                let mut rhs: Vec<Spanned> = t[..k].to_vec();
                rhs.push(op);
                rhs.push(Spanned {
                    tok: Tok::Op("("),
                    col: t[k + 1].col,
                });
                rhs.extend(t[k + 2..].iter().cloned());
                rhs.push(Spanned {
                    tok: Tok::Op(")"),
                    col: end,
                });
                let mut whole: Vec<Spanned> = t[..k].to_vec();
                whole.push(t[k + 1].clone());
                whole.extend(rhs);
                return self.simple(&whole, l, o);
            }
        }
        let Some(k) = eq else {
            let e = self.full_expr(t, line, end)?;
            self.emit(&e, o, line)?;
            o.push(";", None);
            return Ok(());
        };
        let rhs = self.full_expr(&t[k + 1..], line, end)?;
        let lhs = self.full_expr(&t[..k], line, t[k].col)?;
        match lhs {
            // Another function's value (`[stop_me = 0]` before a solve):
            // where that function's next call starts.
            Ex::Name(n, c)
                if !n.contains('.') && !self.is_local(&n) && self.names.is_function(&n) =>
            {
                o.push(&format!("__fv_set(\"{}\", ", rhai_name(&n)), Some(c));
                self.emit(&rhs, o, line)?;
                o.push(");", None);
            }
            Ex::Name(n, c) if !n.contains('.') => {
                if !self.is_local(&n) {
                    self.globals.insert(n.clone());
                }
                o.push(&rhai_name(&n), Some(c));
                o.push(" = ", Some(t[k].col));
                self.emit(&rhs, o, line)?;
                o.push(";", None);
            }
            Ex::Name(n, c) => self.setter(&n, &[], &rhs, c, o, line)?,
            Ex::Call(n, args, c) if n.contains('.') => self.setter(&n, &args, &rhs, c, o, line)?,
            Ex::Call(n, args, c) | Ex::Index(n, args, c) => {
                self.note_global(&n);
                o.push(&rhai_name(&n), Some(c));
                o.push(".__fset(", None);
                o.push("[", None);
                for (k, a) in args.iter().enumerate() {
                    if k > 0 {
                        o.push(", ", None);
                    }
                    self.emit(a, o, line)?;
                }
                o.push("], ", None);
                self.emit(&rhs, o, line)?;
                o.push(");", None);
            }
            other => {
                return Err(FishError {
                    line,
                    col: other.col(),
                    msg: "cannot assign to this: expected a name, an array element or an intrinsic such as ball.vel.x(bp)".into(),
                })
            }
        }
        Ok(())
    }

    fn setter(
        &mut self,
        n: &str,
        args: &[Ex],
        rhs: &Ex,
        c: usize,
        o: &mut Out,
        line: usize,
    ) -> Result<(), FishError> {
        if !self.names.is_intrinsic(n, true) {
            let msg = if self.names.is_intrinsic(n, false) {
                format!("FISH intrinsic '{n}' cannot be set (it is read-only here)")
            } else {
                format!("FISH intrinsic '{n}' is not supported by rpfc")
            };
            return Err(FishError { line, col: c, msg });
        }
        o.push(&intrinsic_fn(n, true), Some(c));
        o.push("(", None);
        for a in args {
            self.emit(a, o, line)?;
            o.push(", ", None);
        }
        self.emit(rhs, o, line)?;
        o.push(");", None);
        Ok(())
    }

    /// One line of a function body (or a top-level statement).
    fn statement(&mut self, l: &SrcLine, o: &mut Out) -> Result<(), FishError> {
        let line = l.no;
        if self.blocks.last() == Some(&Block::Command) {
            let w = first_word(&l.text);
            if matches!(w.as_str(), "endcommand" | "end_command") {
                self.blocks.pop();
                o.push("", None);
                return Ok(());
            }
            if let Some(rest) = l.text.strip_prefix('@') {
                // `@f(args)` alone on a line in a command block calls f.
                let t = lex::tokens(rest, line, l.col0 + 1)?;
                let end = l.col0 + l.text.chars().count();
                let e = self.full_expr(&t, line, end)?;
                self.emit(&e, o, line)?;
                o.push(";", None);
                return Ok(());
            }
            let call = self.command_template(&l.text, line, l.col0)?;
            o.push("__cmd(", Some(l.col0));
            o.push(&call.0, None);
            o.map.extend(
                call.1
                    .iter()
                    .map(|(r, u)| (r + o.len - call.0.chars().count(), *u)),
            );
            o.push(");", None);
            return Ok(());
        }
        let t = lex::tokens(&l.text, line, l.col0)?;
        if t.is_empty() {
            return Ok(());
        }
        let end = l.col0 + l.text.chars().count();
        let word = match &t[0].tok {
            Tok::Name(n) => n.as_str(),
            _ => "",
        };
        let c0 = t[0].col;
        let rest = &t[1..];
        let err = |col: usize, msg: String| FishError { line, col, msg };
        match word {
            "local" | "global" => {
                let Some(Spanned {
                    tok: Tok::Name(n),
                    col,
                }) = rest.first()
                else {
                    return Err(err(c0, format!("{word}: expected a variable name")));
                };
                if word == "local" {
                    self.locals.insert(n.clone());
                } else {
                    self.locals.remove(n);
                    self.vars.insert(n.clone());
                    self.globals.insert(n.clone());
                }
                if rest.len() > 1 {
                    if rest[1].tok != Tok::Op("=") {
                        return Err(err(
                            rest[1].col,
                            format!("{word} {n}: expected '=' or the end of the line"),
                        ));
                    }
                    let e = self.full_expr(&rest[2..], line, end)?;
                    o.push(&rhai_name(n), Some(*col));
                    o.push(" = ", None);
                    self.emit(&e, o, line)?;
                    o.push(";", None);
                }
            }
            "if" => {
                let toks = without_then(rest);
                let e = self.full_expr(toks, line, end)?;
                o.push("if ", Some(c0));
                self.emit_cond(&e, o, line)?;
                o.push(" {", None);
                self.blocks.push(Block::If(false));
            }
            "else" | "elseif" => {
                match self.blocks.last() {
                    Some(Block::If(false)) => {}
                    Some(Block::If(true)) => {
                        return Err(err(c0, format!("'{word}' after this if's 'else'")));
                    }
                    _ => return Err(err(c0, format!("'{word}' without an open 'if'"))),
                }
                let mut toks = rest;
                if word == "else" {
                    if let Some(Spanned {
                        tok: Tok::Name(n), ..
                    }) = toks.first()
                    {
                        if n == "if" {
                            toks = &toks[1..];
                        } else {
                            return Err(err(
                                toks[0].col,
                                "expected 'if' or the end of the line after 'else'".into(),
                            ));
                        }
                    } else {
                        o.push("} else {", Some(c0));
                        if let Some(b) = self.blocks.last_mut() {
                            *b = Block::If(true);
                        }
                        return Ok(());
                    }
                }
                toks = without_then(toks);
                let e = self.full_expr(toks, line, end)?;
                o.push("} else if ", Some(c0));
                self.emit_cond(&e, o, line)?;
                o.push(" {", None);
            }
            "endif" | "end_if" => {
                if matches!(self.blocks.last(), Some(Block::If(_))) {
                    self.blocks.pop();
                    o.push("}", Some(c0));
                } else {
                    self.close_error(word, c0, line)?;
                }
            }
            "loop" => self.loop_head(rest, c0, line, end, o)?,
            "endloop" | "end_loop" => match self.blocks.last() {
                Some(Block::LoopFor(_)) => self.close_loop(c0, o, "} }"),
                Some(Block::Loop(_)) => self.close_loop(c0, o, "}"),
                _ => self.close_error(word, c0, line)?,
            },
            "section" => {
                let id = self.new_id();
                o.push(&format!("loop {{ let __jmp{id} = 0;"), Some(c0));
                self.blocks.push(Block::Section(id));
            }
            "endsection" | "end_section" => match self.blocks.last() {
                Some(Block::Section(_)) => self.close_loop(c0, o, "break; }"),
                _ => self.close_error(word, c0, line)?,
            },
            "exitsection" | "exit_section" => self.jump(true, false, c0, line, o)?,
            "exit" => match rest.first().map(|s| &s.tok) {
                Some(Tok::Name(n)) if n == "loop" => self.jump(false, false, c0, line, o)?,
                Some(Tok::Name(n)) if n == "section" => self.jump(true, false, c0, line, o)?,
                None => {
                    let ret = match &self.func {
                        Some(f) => format!("return {};", rhai_name(f)),
                        None => "return;".into(),
                    };
                    o.push(&ret, Some(c0));
                }
                _ => {
                    return Err(err(
                        rest[0].col,
                        "expected 'loop', 'section' or the end of the line after 'exit'".into(),
                    ))
                }
            },
            "continue" => self.jump(false, true, c0, line, o)?,
            "caseof" | "case_of" => {
                let e = self.full_expr(rest, line, end)?;
                self.cases += 1;
                let v = format!("__case{}", self.cases);
                o.push(&format!("{{ let {v} = "), Some(c0));
                self.emit(&e, o, line)?;
                // The lines before the first `case` run when no case
                // matches (FISH's default), so the case values come first.
                // Each value is evaluated once, into __caseNv.
                o.push(&format!("; let {v}v = ["), None);
                let values = self.case_values.get(&line).cloned().unwrap_or_default();
                for (k, (text, vline, vcol)) in values.iter().enumerate() {
                    if k > 0 {
                        o.push(", ", None);
                    }
                    let t = lex::tokens(text, *vline, *vcol)?;
                    let ve = self.full_expr(&t, *vline, vcol + text.chars().count())?;
                    self.emit(&ve, o, line)?;
                }
                o.push(&format!("]; if !({v} in {v}v) {{"), None);
                self.case_index.insert(self.cases, 0);
                self.blocks.push(Block::Case(self.cases));
            }
            "case" => {
                let Some(Block::Case(k)) = self.blocks.last().cloned() else {
                    return Err(err(c0, "'case' without an open 'caseof'".into()));
                };
                // Checked for its syntax; its value was taken at `caseof`.
                self.full_expr(rest, line, end)?;
                let n = self.case_index.entry(k).or_insert(0);
                let idx = *n;
                *n += 1;
                o.push(
                    &format!("}} else if __case{k} == __case{k}v[{idx}] {{"),
                    Some(c0),
                );
            }
            "endcase" | "end_case" => match self.blocks.last() {
                Some(Block::Case(_)) => {
                    self.blocks.pop();
                    o.push("} }", Some(c0));
                }
                _ => return Err(err(c0, format!("'{word}' without an open 'caseof'"))),
            },
            "command" => {
                if !rest.is_empty() {
                    return Err(err(rest[0].col, "command: expected the end of the line (the commands follow on the next lines)".into()));
                }
                self.blocks.push(Block::Command);
            }
            "whilestepping" => {
                self.whilestepping = true;
            }
            "then" | "endcommand" | "end_command" => {
                return Err(err(c0, format!("'{word}' here is out of place")));
            }
            "fish" | "define" | "def" if self.func.is_some() => {
                return Err(err(
                    c0,
                    "a function definition cannot be nested in another; is an 'end' missing?"
                        .into(),
                ));
            }
            "return" if self.func.is_some() => {
                let f = rhai_name(self.func.as_deref().unwrap_or(""));
                if rest.is_empty() {
                    o.push(&format!("return __fv_set(\"{f}\", {f});"), Some(c0));
                } else {
                    // `return e`: the function's value is e.
                    let e = self.full_expr(rest, line, end)?;
                    o.push(&format!("{f} = "), Some(c0));
                    self.emit(&e, o, line)?;
                    o.push(&format!("; return __fv_set(\"{f}\", {f});"), None);
                }
            }
            "array" | "matrix"
                if rest.first().is_some_and(|s| matches!(s.tok, Tok::Name(_)))
                    && self.func.is_some() =>
            {
                // PFC 5 `array a(10)` declarations.
                for s in rest {
                    if let Tok::Name(n) = &s.tok {
                        self.vars.insert(n.clone());
                    }
                }
                let e = self.full_expr(rest, line, end)?;
                if let Ex::Call(n, args, c) = e {
                    self.note_global(&n);
                    o.push(&rhai_name(&n), Some(c));
                    o.push(" = __fx_array", None);
                    self.emit_args(&args, o, line)?;
                    o.push(";", None);
                } else {
                    return Err(err(
                        c0,
                        "array: expected a name and its size, as in array a(10)".into(),
                    ));
                }
            }
            _ => {
                if matches!(t[0].tok, Tok::Op("[")) {
                    return Err(err(
                        c0,
                        "'[' starts inline FISH in a command line, not a statement in a function"
                            .into(),
                    ));
                }
                self.simple(&t, l, o)?;
            }
        }
        Ok(())
    }

    /// The error for a block word that closes nothing open.
    fn close_error(&self, word: &str, c0: usize, line: usize) -> Result<(), FishError> {
        let open = match self.blocks.last() {
            Some(x) => format!("the open block is {}", block_name(x)),
            None => "no block is open".into(),
        };
        Err(FishError {
            line,
            col: c0,
            msg: format!("'{word}' does not close anything here ({open})"),
        })
    }

    /// A fresh id for a loop or section (its jump flag `__jmpN`).
    fn new_id(&mut self) -> usize {
        self.cases += 1;
        self.cases
    }

    /// The id of a rhai loop block (loop, loop for, section).
    fn loop_id(b: &Block) -> Option<usize> {
        match b {
            Block::Loop(id) | Block::LoopFor(id) | Block::Section(id) => Some(*id),
            _ => None,
        }
    }

    /// Closes the loop or section on top with `text`, then passes on the
    /// jumps that left it for an enclosing target: at the target, break or
    /// continue it as the flag says; below it, leave the next loop too.
    fn close_loop(&mut self, c0: usize, o: &mut Out, text: &str) {
        let Some(id) = self.blocks.pop().as_ref().and_then(Self::loop_id) else {
            return;
        };
        o.push(text, Some(c0));
        let marks = self.jump_marks.remove(&id).unwrap_or_default();
        let outer = self.blocks.iter().rev().find_map(Self::loop_id);
        for t in marks {
            if outer == Some(t) {
                o.push(
                    &format!(" if __jmp{t} == 1 {{ break; }} if __jmp{t} == 2 {{ continue; }}"),
                    None,
                );
            } else if let Some(e) = outer {
                o.push(&format!(" if __jmp{t} != 0 {{ break; }}"), None);
                self.jump_marks.entry(e).or_default().insert(t);
            }
        }
    }

    /// `exit loop` / `continue` (`section` false) or `exit section`: a
    /// plain break or continue when the target is the innermost rhai loop,
    /// else the target's flag and a break, passed on outwards by
    /// [`Self::close_loop`].
    fn jump(
        &mut self,
        section: bool,
        cont: bool,
        c0: usize,
        line: usize,
        o: &mut Out,
    ) -> Result<(), FishError> {
        let is_target = |b: &Block| {
            if section {
                matches!(b, Block::Section(_))
            } else {
                matches!(b, Block::Loop(_) | Block::LoopFor(_))
            }
        };
        let Some(target) = self
            .blocks
            .iter()
            .rev()
            .find(|b| is_target(b))
            .and_then(Self::loop_id)
        else {
            let what = if section {
                "exit section outside a section"
            } else if cont {
                "continue outside a loop"
            } else {
                "exit loop outside a loop"
            };
            return Err(FishError {
                line,
                col: c0,
                msg: what.into(),
            });
        };
        let innermost = self.blocks.iter().rev().find_map(Self::loop_id);
        if innermost == Some(target) {
            o.push(if cont { "continue;" } else { "break;" }, Some(c0));
            return Ok(());
        }
        o.push(
            &format!("__jmp{target} = {}; break;", if cont { 2 } else { 1 }),
            Some(c0),
        );
        if let Some(i) = innermost {
            self.jump_marks.entry(i).or_default().insert(target);
        }
        Ok(())
    }

    fn loop_head(
        &mut self,
        rest: &[Spanned],
        c0: usize,
        line: usize,
        end: usize,
        o: &mut Out,
    ) -> Result<(), FishError> {
        let id = self.new_id();
        let err = |col: usize, msg: &str| FishError {
            line,
            col,
            msg: msg.into(),
        };
        let mut r = rest;
        let word = |r: &[Spanned]| match r.first().map(|s| &s.tok) {
            Some(Tok::Name(n)) => Some(n.clone()),
            _ => None,
        };
        match word(r).as_deref() {
            Some("while") => {
                let e = self.full_expr(&r[1..], line, end)?;
                o.push("while ", Some(c0));
                self.emit_cond(&e, o, line)?;
                o.push(&format!(" {{ let __jmp{id} = 0;"), None);
            }
            Some("foreach") | Some("for_each") => {
                r = &r[1..];
                if word(r).as_deref() == Some("local") {
                    r = &r[1..];
                }
                let Some(v) = word(r) else {
                    return Err(err(c0, "loop foreach: expected a variable name"));
                };
                self.locals.insert(v.clone());
                let e = self.full_expr(&r[1..], line, end)?;
                // The variable is the function's local: it keeps its last
                // value after the loop, as in FISH.
                o.push(&format!("for __lv{id} in __feach("), Some(c0));
                self.emit(&e, o, line)?;
                o.push(
                    &format!(") {{ {} = __lv{id}; let __jmp{id} = 0;", rhai_name(&v)),
                    None,
                );
            }
            Some("for") => {
                // loop for (init, cond, step): init once, then while cond
                // the body and step (continue runs step too).
                let inner = &r[1..];
                if !matches!(inner.first().map(|s| &s.tok), Some(Tok::Op("(")))
                    || !matches!(inner.last().map(|s| &s.tok), Some(Tok::Op(")")))
                {
                    return Err(err(
                        c0,
                        "loop for: expected (start statement, condition, step statement)",
                    ));
                }
                let body = &inner[1..inner.len() - 1];
                let mut parts: Vec<&[Spanned]> = Vec::new();
                let (mut depth, mut from) = (0i32, 0usize);
                for (k, t) in body.iter().enumerate() {
                    match t.tok {
                        Tok::Op("(") | Tok::Op("[") => depth += 1,
                        Tok::Op(")") | Tok::Op("]") => depth -= 1,
                        Tok::Op(",") if depth == 0 => {
                            parts.push(&body[from..k]);
                            from = k + 1;
                        }
                        _ => {}
                    }
                }
                parts.push(&body[from..]);
                if parts.len() != 3 || parts.iter().any(|p| p.is_empty()) {
                    return Err(err(
                        c0,
                        "loop for: expected (start statement, condition, step statement)",
                    ));
                }
                let flag = format!("__lf{id}");
                let sl = SrcLine {
                    no: line,
                    text: String::new(),
                    col0: end,
                    extra: 0,
                    segs: Vec::new(),
                };
                o.push("{ ", Some(c0));
                let init = parts[0];
                if let (Some(Tok::Name(w)), Some(Tok::Name(v))) =
                    (init.first().map(|s| &s.tok), init.get(1).map(|s| &s.tok))
                {
                    if w == "local" {
                        // A local of the loop's block.
                        if init.get(2).map(|s| &s.tok) != Some(&Tok::Op("=")) {
                            return Err(err(init[1].col, "loop for: expected local NAME = value"));
                        }
                        let e = self.full_expr(&init[3..], line, end)?;
                        self.locals.insert(v.clone());
                        o.push(&format!("{} = ", rhai_name(v)), None);
                        self.emit(&e, o, line)?;
                        o.push(";", None);
                    } else {
                        self.simple(init, &sl, o)?;
                    }
                } else {
                    self.simple(init, &sl, o)?;
                }
                o.push(&format!(" let {flag} = true; loop {{ if !{flag} {{ "), None);
                self.simple(parts[2], &sl, o)?;
                o.push(&format!(" }} {flag} = false; if !("), None);
                let cond = self.full_expr(parts[1], line, end)?;
                self.emit_cond(&cond, o, line)?;
                o.push(&format!(") {{ break; }} let __jmp{id} = 0;"), None);
                self.blocks.push(Block::LoopFor(id));
                return Ok(());
            }
            _ => {
                if word(r).as_deref() == Some("local") {
                    r = &r[1..];
                }
                let Some(v) = word(r) else {
                    return Err(err(c0, "loop: expected 'while', 'foreach' or a variable and its range, as in loop n (1, 10)"));
                };
                let mut p = Parser::new(&r[1..], line, end);
                let a = p.args()?;
                if !p.at_end() || a.len() != 2 {
                    return Err(err(
                        r.get(1).map(|s| s.col).unwrap_or(end),
                        "loop: expected (start, end) after the variable",
                    ));
                }
                self.locals.insert(v.clone());
                o.push(&format!("for __lv{id} in __frange("), Some(c0));
                self.emit(&a[0], o, line)?;
                o.push(", ", None);
                self.emit(&a[1], o, line)?;
                o.push(
                    &format!(") {{ {} = __lv{id}; let __jmp{id} = 0;", rhai_name(&v)),
                    None,
                );
            }
        }
        self.blocks.push(Block::Loop(id));
        Ok(())
    }

    /// A command line with FISH in it, as a rhai interpolated string:
    /// `[expr]` and `@name` become their values (written exactly), except
    /// where the command takes a function's name.
    pub fn command_template(
        &mut self,
        text: &str,
        line: usize,
        col0: usize,
    ) -> Result<(String, ColMap), FishError> {
        let chars: Vec<char> = text.chars().collect();
        let words: Vec<String> = text
            .split_whitespace()
            .map(|w| w.to_ascii_lowercase())
            .collect();
        let mut o = Out::default();
        o.push("`", None);
        let mut i = 0;
        let mut quote: Option<char> = None;
        let mut word_idx = 0usize;
        let mut prev_ws = true;
        let err = |i: usize, msg: &str| FishError {
            line,
            col: col0 + i,
            msg: msg.into(),
        };
        while i < chars.len() {
            let c = chars[i];
            if c.is_whitespace() {
                if !prev_ws {
                    word_idx += 1;
                }
                prev_ws = true;
            } else {
                prev_ws = false;
            }
            if c == '`' {
                return Err(err(i, "a back-tick (`) cannot appear in a command line"));
            }
            if c == '$' {
                o.push("${\"$\"}", Some(col0 + i));
                i += 1;
                continue;
            }
            if let Some(q) = quote {
                if c == q {
                    quote = None;
                }
                o.push(&c.to_string(), Some(col0 + i));
                i += 1;
                continue;
            }
            match c {
                '\'' | '"' => {
                    quote = Some(c);
                    o.push(&c.to_string(), Some(col0 + i));
                    i += 1;
                }
                ';' => break,
                '[' => {
                    let Some(j) = lex::matching(&chars, i, '[', ']') else {
                        return Err(err(i, "unclosed '[' in an inline FISH expression"));
                    };
                    let inner: String = chars[i + 1..j - 1].iter().collect();
                    let (rx, map) = self.expression(&inner, line, col0 + i + 1)?;
                    // `[a][b]` are two values.
                    if i > 0 && chars[i - 1] == ']' {
                        o.push(" ", None);
                    }
                    o.push("${__fs(", Some(col0 + i));
                    let base = o.len;
                    o.s.push_str(&rx);
                    o.len += rx.chars().count();
                    o.map.extend(map.iter().map(|(r, u)| (r + base, *u)));
                    o.push(")}", None);
                    i = j;
                }
                '@' => {
                    let mut j = i + 1;
                    while j < chars.len()
                        && (chars[j].is_alphanumeric() || chars[j] == '_' || chars[j] == '.')
                    {
                        j += 1;
                    }
                    let name: String = chars[i + 1..j].iter().collect::<String>().to_lowercase();
                    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
                        return Err(err(
                            i,
                            "'@' must be followed by a variable or function name",
                        ));
                    }
                    if keeps_function_names(&words, word_idx) {
                        o.push(&format!("@{name}"), Some(col0 + i));
                        i = j;
                        continue;
                    }
                    // `@f(args)` calls with arguments.
                    let mut text = name.clone();
                    if j < chars.len() && chars[j] == '(' {
                        if let Some(k) = lex::matching(&chars, j, '(', ')')
                            .filter(|_| self.names.is_function(&name))
                        {
                            text = chars[i + 1..k].iter().collect();
                            j = k;
                        }
                    }
                    let (rx, map) = self.expression(&text, line, col0 + i + 1)?;
                    o.push("${__fs(", Some(col0 + i));
                    let base = o.len;
                    o.s.push_str(&rx);
                    o.len += rx.chars().count();
                    o.map.extend(map.iter().map(|(r, u)| (r + base, *u)));
                    o.push(")}", None);
                    i = j;
                }
                _ => {
                    o.push(&c.to_string(), Some(col0 + i));
                    i += 1;
                }
            }
        }
        o.push("`", None);
        Ok((o.s, o.map))
    }
}

/// Where a command takes a function (or variable) by name, `@f` stays a name.
pub fn keeps_function_names(words: &[String], i: usize) -> bool {
    let w = |k: usize| words.get(k).map(|s| s.as_str()).unwrap_or("");
    let prev = if i > 0 { w(i - 1) } else { "" };
    (w(0) == "fish" && (w(1).starts_with("cal") || w(1).starts_with("his") || w(1) == "list"))
        || matches!(prev, "fish-halt" | "fishhalt" | "fish")
        || (w(0) == "set" && w(1) == "fish")
        || (w(0).starts_with("hist")
            && (prev.parse::<f64>().is_ok()
                || prev == "add"
                || prev.starts_with('\'')
                || prev.starts_with('"')))
        || (w(0) == "plot" && matches!(prev, "color" | "colour"))
        || (w(0) == "list" && i == 1)
        || (prev == "fish" && w(i.saturating_sub(2)) == "range")
        || (w(0) == "model" && w(1).starts_with("res") && prev == "map")
}

/// A condition's tokens without a trailing `then`.
fn without_then(t: &[Spanned]) -> &[Spanned] {
    match t.last() {
        Some(Spanned {
            tok: Tok::Name(n), ..
        }) if n == "then" => &t[..t.len() - 1],
        _ => t,
    }
}

fn first_word(s: &str) -> String {
    s.split_whitespace()
        .next()
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn block_name(b: &Block) -> &'static str {
    match b {
        Block::If(_) => "an 'if' (close it with endif)",
        Block::Loop(_) | Block::LoopFor(_) => "a 'loop' (close it with endloop)",
        Block::Section(_) => "a 'section' (close it with endsection)",
        Block::Case(_) => "a 'caseof' (close it with endcase)",
        Block::Command => "a 'command' (close it with endcommand)",
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Name(n) => format!("'{n}'"),
        Tok::Int(n) => format!("'{n}'"),
        Tok::Real(x) => format!("'{x}'"),
        Tok::Str(s) => format!("'{s}'"),
        Tok::Op(o) => format!("'{o}'"),
    }
}

fn unsupported(line: usize, col: usize, n: &str) -> FishError {
    FishError {
        line,
        col,
        msg: format!(
            "FISH intrinsic '{n}' is not supported by rpfc (see docs/FISH.md for the list)"
        ),
    }
}

/// Whether a logical line opens a FISH function: `fish define`, `define`
/// or `def` (PFC 5); returns the tokens after the keyword.
pub fn define_header(text: &str) -> Option<usize> {
    let mut w = text.split_whitespace();
    let a = w.next()?.to_ascii_lowercase();
    match a.as_str() {
        "fish" => {
            let b = w.next()?.to_ascii_lowercase();
            ("define".starts_with(&b) && b.len() >= 3).then_some(2)
        }
        "define" | "def" => Some(1),
        _ => None,
    }
}

/// Whether a logical line is `end`, closing a function.
pub fn is_end(text: &str) -> bool {
    let t = lex::strip_comment(text).trim();
    t.eq_ignore_ascii_case("end")
        || t.eq_ignore_ascii_case("end_define")
        || t.eq_ignore_ascii_case("enddefine")
}

/// Translates a function definition: `lines[0]` is its header, the last
/// its `end`. Physical lines joined by continuations come out blank.
pub fn function(lines: &[SrcLine], names: &dyn Names) -> Result<Function, FishError> {
    let head = &lines[0];
    let skip = define_header(&head.text).unwrap_or(1);
    let t = lex::tokens(&head.text, head.no, head.col0)?;
    // Find the name token: skip `fish define` / `define` words.
    let Some(Spanned {
        tok: Tok::Name(name),
        col: ncol,
    }) = t.get(skip).cloned()
    else {
        return Err(FishError {
            line: head.no,
            col: t.last().map(|s| s.col).unwrap_or(head.col0),
            msg: "fish define: expected the function's name".into(),
        });
    };
    if name.contains('.') {
        return Err(FishError {
            line: head.no,
            col: ncol,
            msg: format!(
                "fish define: '{name}' cannot be a function name (dots are for intrinsics)"
            ),
        });
    }
    let mut params = Vec::new();
    let rest = &t[skip + 1..];
    if !rest.is_empty() {
        let mut p = Parser::new(rest, head.no, head.col0 + head.text.chars().count());
        let args = p.args()?;
        if !p.at_end() {
            return Err(p.err("fish define: expected the end of the line after the arguments"));
        }
        for a in args {
            match a {
                Ex::Name(n, _) if !n.contains('.') => params.push(n),
                other => {
                    return Err(FishError {
                        line: head.no,
                        col: other.col(),
                        msg: "fish define: arguments must be names".into(),
                    })
                }
            }
        }
    }
    let mut tr = Translator::top(names);
    tr.func = Some(name.clone());
    tr.locals.insert(name.clone());
    for p in &params {
        tr.locals.insert(p.clone());
    }
    // Hoist locals and learn the variables assigned in the body.
    for l in &lines[1..lines.len() - 1] {
        let Ok(t) = lex::tokens(&l.text, l.no, l.col0) else {
            continue;
        };
        match t.first().map(|s| &s.tok) {
            Some(Tok::Name(w)) if w == "local" => {
                if let Some(Tok::Name(n)) = t.get(1).map(|s| &s.tok) {
                    tr.locals.insert(n.clone());
                }
            }
            Some(Tok::Name(w)) if w == "loop" => {
                // Loop variables are locals (FISH makes them global unless
                // `local`; rpfc keeps them in the function, documented).
                let mut k = 1;
                if matches!(t.get(k).map(|s| &s.tok), Some(Tok::Name(n)) if n == "while") {
                    continue;
                }
                if matches!(t.get(k).map(|s| &s.tok), Some(Tok::Name(n)) if n == "for") {
                    // loop for (local i = …): i is a local of the function.
                    if let (Some(Tok::Name(l)), Some(Tok::Name(v))) =
                        (t.get(3).map(|s| &s.tok), t.get(4).map(|s| &s.tok))
                    {
                        if l == "local" {
                            tr.locals.insert(v.clone());
                        }
                    }
                    continue;
                }
                if matches!(t.get(k).map(|s| &s.tok), Some(Tok::Name(n)) if n == "foreach" || n == "for_each")
                {
                    k += 1;
                }
                if matches!(t.get(k).map(|s| &s.tok), Some(Tok::Name(n)) if n == "local") {
                    k += 1;
                }
                if let Some(Tok::Name(n)) = t.get(k).map(|s| &s.tok) {
                    tr.locals.insert(n.clone());
                }
            }
            // `x = …` and `a(i) = …` make x and a variables of this scope.
            Some(Tok::Name(n))
                if !n.contains('.')
                    && !STATEMENT_WORDS.contains(&n.as_str())
                    && (t.get(1).map(|s| &s.tok) == Some(&Tok::Op("="))
                        || (matches!(
                            t.get(1).map(|s| &s.tok),
                            Some(Tok::Op("(")) | Some(Tok::Op("["))
                        ) && t.iter().any(|s| s.tok == Tok::Op("=")))) =>
            {
                tr.vars.insert(n.clone());
            }
            _ => {}
        }
    }
    // The case values of each caseof, for its default branch.
    let mut open: Vec<usize> = Vec::new();
    for l in &lines[1..lines.len() - 1] {
        let Ok(t) = lex::tokens(&l.text, l.no, l.col0) else {
            continue;
        };
        match t.first().map(|s| &s.tok) {
            Some(Tok::Name(w)) if w == "caseof" || w == "case_of" => open.push(l.no),
            Some(Tok::Name(w)) if w == "endcase" || w == "end_case" => {
                open.pop();
            }
            Some(Tok::Name(w)) if w == "case" && t.len() > 1 => {
                if let Some(&k) = open.last() {
                    let start = l
                        .text
                        .char_indices()
                        .nth(t[1].col - l.col0)
                        .map(|(b, _)| b)
                        .unwrap_or(0);
                    tr.case_values.entry(k).or_default().push((
                        l.text[start..].to_string(),
                        l.no,
                        t[1].col,
                    ));
                }
            }
            _ => {}
        }
    }
    // The function's value starts where its last call (or an assignment
    // from outside, `[f = 0]`) left it, as in FISH; other locals at 0.
    let hoisted: Vec<String> = tr
        .locals
        .iter()
        .filter(|n| !params.contains(n))
        .map(|n| {
            let r = rhai_name(n);
            if *n == name {
                format!("let {r} = __fv_get(\"{r}\");")
            } else {
                format!("let {r} = 0;")
            }
        })
        .collect();
    let mut out_lines = Vec::new();
    let mut maps = Vec::new();
    let mut o = Out::default();
    let plist: Vec<String> = params.iter().map(|p| rhai_name(p)).collect();
    o.push(
        &format!("fn {}({}) {{ ", rhai_name(&name), plist.join(", ")),
        Some(head.col0),
    );
    o.push(&hoisted.join(" "), None);
    out_lines.push(o.s);
    maps.push(o.map);
    for _ in 0..head.extra {
        out_lines.push(String::new());
        maps.push(Vec::new());
    }
    let body = &lines[1..lines.len() - 1];
    for l in body {
        let mut o = Out::default();
        tr.statement(l, &mut o)?;
        out_lines.push(o.s);
        maps.push(o.map);
        for _ in 0..l.extra {
            out_lines.push(String::new());
            maps.push(Vec::new());
        }
    }
    let endl = &lines[lines.len() - 1];
    if let Some(b) = tr.blocks.last() {
        return Err(FishError {
            line: endl.no,
            col: endl.col0,
            msg: format!(
                "'end' closes the function while {} is still open",
                block_name(b)
            ),
        });
    }
    let mut o = Out::default();
    let r = rhai_name(&name);
    o.push(&format!("__fv_set(\"{r}\", {r}) }}"), Some(endl.col0));
    out_lines.push(o.s);
    maps.push(o.map);
    let mut globals = tr.globals;
    globals.remove(&name);
    for p in &params {
        globals.remove(p);
    }
    Ok(Function {
        name,
        lines: out_lines,
        maps,
        globals,
        whilestepping: tr.whilestepping,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    struct N;
    impl Names for N {
        fn is_function(&self, n: &str) -> bool {
            n == "wly"
        }
        fn is_global(&self, _: &str) -> bool {
            false
        }
        fn is_intrinsic(&self, n: &str, set: bool) -> bool {
            matches!(n, "math.sqrt" | "math.pi" | "ball.vel.x") && (!set || n == "ball.vel.x")
        }
    }
    fn lines(src: &str) -> Vec<SrcLine> {
        src.lines()
            .enumerate()
            .map(|(i, t)| SrcLine {
                no: i + 1,
                text: lex::strip_comment(t).to_string(),
                col0: 1,
                extra: 0,
                segs: Vec::new(),
            })
            .collect()
    }
    #[test]
    fn a_function_line_for_line() {
        let f = function(
            &lines("fish define f(a)\n  local s = 0\n  loop n (1, a)\n    s = s + n^2\n  endloop\n  if s > 10 then\n    f = math.sqrt(s) / wly\n  else\n    f = -a\n  endif\n  g = math.pi\nend"),
            &N,
        )
        .unwrap();
        assert_eq!(f.lines.len(), 12);
        assert_eq!(
            f.lines[0],
            "fn f(a) { let f = __fv_get(\"f\"); let n = 0; let s = 0;"
        );
        assert_eq!(
            f.lines[2],
            "for __lv1 in __frange(1, a) { n = __lv1; let __jmp1 = 0;"
        );
        assert_eq!(f.lines[3], "s = (s + __fpow(n, 2));");
        assert_eq!(f.lines[6], "f = (__fx_math_sqrt(s) / wly());");
        assert_eq!(f.lines[11], "__fv_set(\"f\", f) }");
        assert!(f.globals.contains("g") && !f.globals.contains("s"));
    }
    #[test]
    fn columns_map_back() {
        let f = function(&lines("fish define f\n  x = 1 + math.foo(2)\nend"), &N).unwrap_err();
        assert_eq!((f.line, f.col), (2, 11));
        let f = function(
            &lines("fish define f\n  ball.vel.x(bp) = math.sqrt(2)\nend"),
            &N,
        )
        .unwrap();
        assert_eq!(f.lines[1], "__fx_ball_vel_x_set(bp, __fx_math_sqrt(2));");
        assert_eq!(user_col(&f.maps[1], 22), 14);
        assert_eq!(user_col(&f.maps[1], 25), 20);
    }
    #[test]
    fn unclosed_blocks_are_errors() {
        let e = function(&lines("fish define f\n  if 1 = 1\nend"), &N).unwrap_err();
        assert!(e.msg.contains("'if'"), "{}", e.msg);
        let e = function(&lines("fish define f\n  endloop\nend"), &N).unwrap_err();
        assert_eq!(e.line, 2);
    }
    #[test]
    fn command_templates() {
        let mut t = Translator::top(&N);
        let (s, _) = t
            .command_template("ball create rad @r position-y [2.0*r-un]", 1, 1)
            .unwrap();
        assert_eq!(
            s,
            "`ball create rad ${__fs(r)} position-y ${__fs(((2.0 * r) - un))}`"
        );
        let (s, _) = t
            .command_template("ball group 'a' range position-y [h/6][2*h/6]", 1, 1)
            .unwrap();
        assert!(s.contains(")} ${__fs("), "{s}");
        let (s, _) = t
            .command_template("fish history name 1 @cal_cf", 1, 1)
            .unwrap();
        assert_eq!(s, "`fish history name 1 @cal_cf`");
    }
}
