//! The rhai engine: runs `.rhai` scripts, command files and shell input, and
//! gives commands what they need from the script side ([`crate::command::Host`]).
//!
//! Every piece of input goes through [`preprocess`] and is then evaluated by
//! one [`rhai::Engine`]. Command lines become calls of the native `__cmd`,
//! which parses and executes them against the shared [`World`]. rhai
//! functions defined anywhere (a script, a called file, the shell) are kept
//! in one library AST so callbacks, `@f` and `fish history` find them.
//! Top-level variables are host-held globals (see [`preprocess`]), which is
//! how functions see them, as FISH functions see FISH globals.
//!
//! The scripting API (DESIGN §4) is registered in [`api`]; add an object by
//! registering its type there and naming it in [`api::BUILTIN_OBJECTS`].

pub mod api;
pub mod clump_api;
pub mod cmdfile;
pub mod preprocess;
pub mod record;
pub mod rheo_api;

use crate::command::{self, CmdError, Host};
use crate::model::World;
use rhai::{CallFnOptions, Dynamic, Engine, EvalAltResult, Position, Scope, AST};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, RwLock};

/// Set by Ctrl-C; polled by the cycle loop and by rhai's progress hook.
pub static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Default rhai operation limit for one evaluation (runaway scripts).
pub const MAX_OPERATIONS: u64 = 20_000_000_000;

/// State shared by the engine's native functions.
pub struct Shared {
    /// The model.
    pub world: Mutex<World>,
    /// All rhai functions defined so far.
    pub lib: RwLock<AST>,
    /// Host-held globals (top-level variables).
    pub globals: RwLock<BTreeMap<String, Dynamic>>,
    /// Values given with `--set name=value`.
    pub params: BTreeMap<String, String>,
    /// Output folder (created on first use).
    pub out_dir: PathBuf,
    /// Echo command lines.
    pub echo: AtomicBool,
    /// Print command output.
    pub quiet: AtomicBool,
    /// Show a progress bar.
    pub progress: AtomicBool,
    /// Results recorded with `report(name, value)`.
    pub reports: Mutex<Vec<(String, String)>>,
    /// Every parameter `param(name, default)` returned, by name (for
    /// `run.json`).
    pub params_read: Mutex<BTreeMap<String, serde_json::Value>>,
    /// Defaults set with `param_default(name, value)` for the scripts a
    /// script calls (a `--set` value still wins).
    pub param_defaults: Mutex<BTreeMap<String, Dynamic>>,
    /// What translated FISH leaves behind (see [`FishState`]).
    pub fish: Mutex<FishState>,
    /// FISH tables.
    pub tables: Mutex<crate::fish::intrinsics::Tables>,
    bar: Mutex<Option<indicatif::ProgressBar>>,
}

impl FishState {
    /// Keeps a source that defines functions; one of the same key is
    /// replaced.
    pub fn remember(&mut self, key: String, source: &str, text: String) {
        self.sources.retain(|(k, _, _)| *k != key);
        self.sources.push((key, source.to_string(), text));
    }
}

/// Key of the script part of a save's globals (functions and FISH tables).
pub const SCRIPT_KEY: &str = "__rpfc_script__";

/// Keeps the preprocessed text of a script that defines functions.
fn remember_sources(sh: &Shared, ast: &AST, text: &str, name: &str) {
    if ast.iter_functions().next().is_none() {
        return;
    }
    if let Ok(mut st) = sh.fish.lock() {
        st.remember(format!("rhai:{name}"), name, text.to_string());
    }
}

impl Shared {
    /// The FISH tables, locked.
    pub fn fish_tables(&self) -> MutexGuard<'_, crate::fish::intrinsics::Tables> {
        self.tables.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// What translated FISH leaves behind in a session.
#[derive(Default)]
pub struct FishState {
    /// Column maps of translated lines, by (function, line), for errors.
    pub maps: HashMap<(String, usize), crate::fish::translate::ColMap>,
    /// The file each FISH function was defined in.
    pub fn_source: HashMap<String, String>,
    /// Sources that define functions, for `model save`: (key, source name,
    /// rhai text), in the order they were defined; the key is `fish:NAME`
    /// for a FISH function and `rhai:SOURCE` for a script.
    pub sources: Vec<(String, String, String)>,
    /// Globals created with 0 on first use (a later function of the same
    /// name replaces them).
    pub auto: BTreeSet<String>,
    /// Globals that FISH code declares or uses (rhai names): `model
    /// restore` drops those the save does not hold, as PFC restores the
    /// FISH state saved; rhai's own top-level variables stay.
    pub fish_globals: BTreeSet<String>,
}

/// A script error with its place.
#[derive(Debug, Clone)]
pub struct ScriptError {
    /// Source name (file or `-e`).
    pub source: String,
    /// Line (1-based, 0 = unknown).
    pub line: usize,
    /// Column (1-based, 0 = unknown).
    pub col: usize,
    /// Message.
    pub msg: String,
    /// The offending source line.
    pub text: String,
}

impl std::fmt::Display for ScriptError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            return write!(f, "{}: error: {}", self.source, self.msg);
        }
        write!(
            f,
            "{}:{}:{}: error: {}",
            self.source, self.line, self.col, self.msg
        )?;
        if !self.text.is_empty() {
            write!(
                f,
                "\n  {}\n  {}^",
                self.text,
                " ".repeat(self.col.saturating_sub(1))
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for ScriptError {}

/// A scripting session: the engine and the shared model. Command lines and
/// rhai code run in it as in a `.rhai` script; the scripting API (DESIGN §4)
/// reads the model.
///
/// ```
/// use rpfc::script::{Options, Session};
///
/// let s = Session::new(Options { quiet: true, ..Default::default() });
/// s.run_source(
///     "model domain extent -1 1\n\
///      ball create radius 0.1 position 0 0.5\n\
///      ball attribute density 2650\n\
///      let n = 0;\n\
///      for b in ball.list() { n += 1; }",
///     "example",
///     false,
/// )
/// .unwrap();
/// assert_eq!(s.eval("n").unwrap().as_int().unwrap(), 1);
/// assert_eq!(s.eval("ball.find(1).pos_y").unwrap().as_float().unwrap(), 0.5);
/// // A refused command says which word and why, and changes nothing.
/// let e = s.command("ball create radius -1").unwrap_err();
/// assert_eq!((e.command.as_str(), e.word.as_str()), ("ball create", "-1"));
/// assert_eq!(s.world().balls().len(), 1);
/// ```
pub struct Session {
    /// The engine.
    pub engine: Engine,
    /// Shared state.
    pub shared: Arc<Shared>,
}

/// Options of a session.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `--set name=value` pairs.
    pub params: BTreeMap<String, String>,
    /// Output folder.
    pub out_dir: Option<PathBuf>,
    /// Show progress bars.
    pub progress: bool,
    /// Suppress command output.
    pub quiet: bool,
}

impl Session {
    /// A new session with an empty model.
    pub fn new(opts: Options) -> Session {
        let shared = Arc::new(Shared {
            world: Mutex::new(World::new()),
            lib: RwLock::new(AST::empty()),
            globals: RwLock::new(BTreeMap::new()),
            params: opts.params,
            out_dir: opts.out_dir.unwrap_or_else(|| PathBuf::from("out")),
            echo: AtomicBool::new(false),
            quiet: AtomicBool::new(opts.quiet),
            progress: AtomicBool::new(opts.progress),
            reports: Mutex::new(Vec::new()),
            params_read: Mutex::new(BTreeMap::new()),
            param_defaults: Mutex::new(BTreeMap::new()),
            fish: Mutex::new(FishState::default()),
            tables: Mutex::new(Default::default()),
            bar: Mutex::new(None),
        });
        let engine = api::build_engine(shared.clone());
        Session { engine, shared }
    }

    /// The model, locked.
    pub fn world(&self) -> MutexGuard<'_, World> {
        lock_world(&self.shared)
    }

    /// Runs rhai/command source. `name` is used in error messages.
    pub fn run_source(&self, src: &str, name: &str, all_commands: bool) -> Result<(), ScriptError> {
        run_source(&self.engine, &self.shared, src, name, all_commands)
    }

    /// Runs a file: `.rhai` as a script, anything else as a command file.
    pub fn run_file(&self, path: &str) -> Result<(), ScriptError> {
        run_file(&self.engine, &self.shared, path)
    }

    /// Runs one command line directly (no rhai substitution).
    pub fn command(&self, line: &str) -> Result<String, CmdError> {
        let mut h = CmdHost {
            engine: &self.engine,
            shared: &self.shared,
        };
        command::execute(&mut h, line)
    }

    /// Whether `src` is an unfinished rhai input (for the shell's multi-line mode).
    pub fn is_incomplete(&self, src: &str) -> bool {
        let t = src.trim_end();
        if t.ends_with("...") || t.ends_with('&') {
            return true;
        }
        // A FISH function typed at the prompt runs once its `end` is in.
        let mut open_fish = false;
        for l in src.lines() {
            let body = crate::fish::lex::strip_comment(l);
            if crate::fish::translate::define_header(body).is_some() {
                open_fish = true;
            } else if crate::fish::translate::is_end(body) {
                open_fish = false;
            }
        }
        if open_fish {
            return true;
        }
        let Ok(pre) = preprocess::preprocess(src, false) else {
            return false;
        };
        match self.engine.compile(&pre) {
            Ok(_) => false,
            Err(e) => {
                let lines = pre.lines().count();
                matches!(e.err_type(), rhai::ParseErrorType::UnexpectedEOF)
                    || e.position().line().is_none_or(|l| l > lines)
                    || matches!(e.err_type(), rhai::ParseErrorType::MissingToken(..))
                        && e.position().line() == Some(lines)
                        && {
                            let open = pre.matches('{').count()
                                + pre.matches('(').count()
                                + pre.matches('[').count();
                            let close = pre.matches('}').count()
                                + pre.matches(')').count()
                                + pre.matches(']').count();
                            open > close
                        }
            }
        }
    }

    /// Value of a global, for tests and tools.
    pub fn global(&self, name: &str) -> Option<Dynamic> {
        self.shared
            .globals
            .read()
            .ok()?
            .get(name)
            .map(|d| d.flatten_clone())
    }

    /// Evaluates an expression (e.g. `ball.num()`).
    pub fn eval(&self, expr: &str) -> Result<Dynamic, ScriptError> {
        let ast = lib_clone(&self.shared);
        let compiled = self
            .engine
            .compile_expression(expr)
            .map_err(|e| ScriptError {
                source: "expression".into(),
                line: 0,
                col: 0,
                msg: e.to_string(),
                text: String::new(),
            })?;
        let full = ast.merge(&compiled);
        self.engine
            .eval_ast::<Dynamic>(&full)
            .map_err(|e| ScriptError {
                source: "expression".into(),
                line: 0,
                col: 0,
                msg: clean_msg(&e),
                text: String::new(),
            })
    }

    /// Writes `run.json` into the output folder (see [`record`]) for a
    /// run of `script` that took `wall_s` seconds and ended with `error`
    /// (None: success). Returns the file written.
    pub fn write_run_record(
        &self,
        script: Option<&str>,
        wall_s: f64,
        error: Option<&str>,
    ) -> std::io::Result<PathBuf> {
        record::write(&self.shared, script, wall_s, error)
    }

    /// Results recorded with `report(name, value)`.
    pub fn reports(&self) -> Vec<(String, String)> {
        self.shared
            .reports
            .lock()
            .map(|r| r.clone())
            .unwrap_or_default()
    }
}

/// Locks the world, recovering from a poisoned lock (a panic elsewhere must
/// not take the shell down).
pub fn lock_world(sh: &Shared) -> MutexGuard<'_, World> {
    sh.world.lock().unwrap_or_else(|p| p.into_inner())
}

fn lib_clone(sh: &Shared) -> AST {
    sh.lib
        .read()
        .map(|a| a.clone())
        .unwrap_or_else(|p| p.into_inner().clone())
}

/// The message of a rhai error without its position suffix.
pub fn clean_msg(e: &EvalAltResult) -> String {
    match e {
        EvalAltResult::ErrorRuntime(d, _) => d.to_string(),
        EvalAltResult::ErrorInFunctionCall(f, _, inner, _) if f == "__cmd" => clean_msg(inner),
        // rhai names the caller's source here, not the function's file, so
        // only the function and its line are said.
        EvalAltResult::ErrorInFunctionCall(f, _, inner, _) if !f.starts_with("__") => {
            let p = inner.position();
            let at = if p.is_none() {
                String::new()
            } else {
                format!(" at line {}", p.line().unwrap_or(0))
            };
            format!("in function '{f}'{at}: {}", clean_msg(inner))
        }
        EvalAltResult::ErrorTerminated(..) => "interrupted (Ctrl-C)".into(),
        other => {
            let s = other.to_string();
            match s.rfind(" (line ") {
                Some(i) if s.ends_with(')') => s[..i].to_string(),
                _ => s,
            }
        }
    }
}

fn position_of(e: &EvalAltResult) -> Position {
    match e {
        EvalAltResult::ErrorInFunctionCall(f, _, _, pos) if f == "__cmd" => *pos,
        other => other.position(),
    }
}

/// Preprocesses, compiles and runs source in the session.
pub fn run_source(
    engine: &Engine,
    sh: &Shared,
    src: &str,
    name: &str,
    all_commands: bool,
) -> Result<(), ScriptError> {
    if all_commands {
        return cmdfile::run(engine, sh, src, name);
    }
    let lines: Vec<&str> = src.lines().collect();
    let mk = |line: usize, col: usize, msg: String| ScriptError {
        source: name.to_string(),
        line,
        col,
        msg,
        text: lines
            .get(line.wrapping_sub(1))
            .map(|s| s.to_string())
            .unwrap_or_default(),
    };
    let names = cmdfile::SessionNames(sh);
    let p = preprocess::preprocess_with(src, all_commands, &names)
        .map_err(|e| mk(e.line, e.col, e.msg))?;
    let (pre, shifts) = (p.text, p.shifts);
    for f in &p.fish {
        create_globals(sh, &f.globals, true);
    }
    let mut ast = engine.compile(&pre).map_err(|e| {
        let p = e.position();
        let line = p.line().unwrap_or(0);
        mk(
            line,
            preprocess::map_col(&shifts, line, p.position().unwrap_or(0)),
            e.err_type().to_string(),
        )
    })?;
    ast.set_source(name);
    add_functions(sh, &ast);
    remember_sources(sh, &ast, &pre, name);
    let full = lib_clone(sh).merge(&ast);
    let mut scope = Scope::new();
    let res = engine.run_ast_with_scope(&mut scope, &full);
    if let Ok(mut bar) = sh.bar.lock() {
        if let Some(b) = bar.take() {
            b.finish_and_clear();
        }
    }
    res.map_err(|e| {
        let (p, called_from) = innermost_position(&e, &ast);
        let line = p.line().unwrap_or(0);
        let col = preprocess::map_col(&shifts, line, p.position().unwrap_or(0));
        // Point at the command, not at the generated call.
        let col = lines
            .get(line.wrapping_sub(1))
            .map(|l| {
                if preprocess::command_start(l).is_some() {
                    l.len() - l.trim_start().len() + 1
                } else {
                    col
                }
            })
            .unwrap_or(col);
        let mut msg = clean_msg(&e);
        if let Some(c) = called_from {
            msg.push_str(&format!(" (called from line {c})"));
        }
        mk(line, col, msg)
    })
}

/// Where an error happened, for `FILE:LINE:COL`: inside the functions that
/// this source defines (their lines are this source's lines), the innermost
/// place; otherwise the place in the top-level code. Also returns the line
/// of the outermost call when the place is inside a function.
fn innermost_position(e: &EvalAltResult, ast: &AST) -> (Position, Option<usize>) {
    let defined_here = |f: &str| ast.iter_functions().any(|d| d.name == f);
    let mut pos = position_of(e);
    let mut called_from = None;
    let mut cur = e;
    while let EvalAltResult::ErrorInFunctionCall(f, _, inner, call) = cur {
        if f.starts_with("__") || !defined_here(f) {
            break;
        }
        let p = position_of(inner);
        if p.is_none() {
            break;
        }
        if called_from.is_none() {
            called_from = call.line();
        }
        pos = p;
        cur = inner;
    }
    (pos, called_from)
}

/// The extensions `program call 'name'` tries, in PFC's order, when the
/// name has none and no such file exists.
pub const CALL_EXTENSIONS: &[&str] = &["p2dat", "dat", "p2fis", "fis"];

/// The file `program call` runs for `path` as written: the file itself, or
/// without an extension the first of [`CALL_EXTENSIONS`] that exists.
pub fn resolve_call_path(path: &str) -> Option<PathBuf> {
    let file = crate::platform::input_path(path);
    if file.is_file() {
        return Some(file);
    }
    if file.extension().is_some() {
        return None;
    }
    CALL_EXTENSIONS
        .iter()
        .map(|e| file.with_extension(e))
        .find(|f| f.is_file())
}

/// A file's text: UTF-8 (a byte-order mark dropped), or else decoded with
/// the bytes that are not UTF-8 replaced, and a warning naming their lines
/// (GBK or Latin-1 comments are common in PFC files; a replaced byte in a
/// command is then an error at its column).
pub fn read_text(file: &std::path::Path, shown: &str) -> Result<String, ScriptError> {
    let bytes = std::fs::read(file).map_err(|e| ScriptError {
        source: shown.to_string(),
        line: 0,
        col: 0,
        msg: format!("cannot read the file: {e}"),
        text: String::new(),
    })?;
    let text = match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => {
            let s = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let bad: Vec<String> = s
                .lines()
                .enumerate()
                .filter(|(_, l)| l.contains('\u{fffd}'))
                .map(|(i, _)| (i + 1).to_string())
                .take(8)
                .collect();
            eprintln!(
                "warning: {shown}: not UTF-8 text (line {}); the other bytes are read as they are and these are replaced",
                bad.join(", ")
            );
            s
        }
    };
    Ok(match text.strip_prefix('\u{feff}') {
        Some(t) => t.to_string(),
        None => text,
    })
}

/// Runs a file by extension: `.rhai` as a script, anything else as a PFC
/// command file, line by line ([`cmdfile`]). `path` as written names the
/// file through [`resolve_call_path`] (`sub\f.p2dat` works on Linux too,
/// `program call 'f'` finds `f.p2dat`); messages show it as written.
pub fn run_file(engine: &Engine, sh: &Shared, path: &str) -> Result<(), ScriptError> {
    let file = resolve_call_path(path).unwrap_or_else(|| crate::platform::input_path(path));
    let src = read_text(&file, path)?;
    let is_rhai = file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("rhai"));
    if is_rhai {
        run_source(engine, sh, &src, path, false)
    } else {
        cmdfile::run(engine, sh, &src, path)
    }
}

/// Adds the functions of `ast` to the session's library (a later
/// definition replaces one of the same name and arity).
pub fn add_functions(sh: &Shared, ast: &AST) {
    let mut lib = sh.lib.write().unwrap_or_else(|p| p.into_inner());
    let funcs = ast.clone_functions_only();
    let merged = lib.merge(&funcs);
    *lib = merged;
}

/// Creates globals that do not exist yet with FISH's 0; with `auto` they
/// are remembered as created on first use.
pub fn create_globals(sh: &Shared, names: &BTreeSet<String>, auto: bool) {
    let mut g = sh.globals.write().unwrap_or_else(|p| p.into_inner());
    let mut st = sh.fish.lock().unwrap_or_else(|p| p.into_inner());
    for n in names {
        let n = crate::fish::translate::rhai_name(n);
        st.fish_globals.insert(n.clone());
        if fn_exists_in(&sh.lib, &n) && !g.contains_key(&n) {
            continue;
        }
        if !g.contains_key(&n) {
            g.insert(n.clone(), Dynamic::from(0 as rhai::INT).into_shared());
            if auto {
                st.auto.insert(n);
            }
        }
    }
}

/// A function named like a global created on first use replaces it.
pub fn forget_auto_global(sh: &Shared, name: &str) {
    let mut st = sh.fish.lock().unwrap_or_else(|p| p.into_inner());
    if st.auto.remove(name) {
        let mut g = sh.globals.write().unwrap_or_else(|p| p.into_inner());
        if g.get(name)
            .is_some_and(|v| v.flatten_clone().as_int() == Ok(0))
        {
            g.remove(name);
        }
    }
}

fn fn_exists_in(lib: &RwLock<AST>, name: &str) -> bool {
    lib.read()
        .map(|a| a.iter_functions().any(|f| f.name == name))
        .unwrap_or(false)
}

/// Evaluates a rhai expression with the session's functions.
pub fn eval_rhai(
    engine: &Engine,
    sh: &Shared,
    expr: &str,
    name: &str,
) -> Result<Dynamic, Box<EvalAltResult>> {
    let mut ast = engine.compile_expression(expr)?;
    ast.set_source(name);
    let full = lib_clone(sh).merge(&ast);
    engine.eval_ast_with_scope::<Dynamic>(&mut Scope::new(), &full)
}

/// Runs rhai statements with the session's functions.
pub fn run_rhai(
    engine: &Engine,
    sh: &Shared,
    src: &str,
    name: &str,
) -> Result<(), Box<EvalAltResult>> {
    let mut ast = engine.compile(src)?;
    ast.set_source(name);
    let full = lib_clone(sh).merge(&ast);
    engine.run_ast_with_scope(&mut Scope::new(), &full)
}

/// Runs one command line in the session: echoes it when asked, prints
/// listings and warnings; returns its output.
pub fn exec_command(engine: &Engine, sh: &Shared, line: &str) -> Result<String, CmdError> {
    if sh.echo.load(Ordering::Relaxed) {
        println!("rpfc> {line}");
    }
    let mut host = CmdHost { engine, shared: sh };
    let out = command::execute(&mut host, line)?;
    if !out.is_empty() && !sh.quiet.load(Ordering::Relaxed) {
        if api::is_listing(line) {
            println!("{out}");
        } else {
            // Warnings and notes (a command accepted for PFC's sake that
            // does nothing) show in scripts too.
            for l in out
                .lines()
                .filter(|l| l.starts_with("warning") || l.starts_with("note:"))
            {
                eprintln!("{l}");
            }
        }
    }
    Ok(out)
}

/// Where a runtime error happened inside translated FISH: the innermost
/// FISH function's (source, line, user column).
pub fn innermost_fish(sh: &Shared, e: &EvalAltResult) -> Option<(String, usize, usize)> {
    let st = sh.fish.lock().ok()?;
    let mut found = None;
    let mut cur = e;
    while let EvalAltResult::ErrorInFunctionCall(f, _, inner, _) = cur {
        let p = position_of(inner);
        if let (Some(line), Some(src)) = (p.line(), st.fn_source.get(f)) {
            if let Some(m) = st.maps.get(&(f.clone(), line)) {
                let col = crate::fish::translate::user_col(m, p.position().unwrap_or(0));
                found = Some((src.clone(), line, col));
            }
        }
        cur = inner;
    }
    found
}

/// The message of calls nested too deep.
const RECURSION: &str = "functions call each other more than 64 deep (endless recursion?)";

/// Calls a rhai function by name with arguments.
pub fn call_fn(
    engine: &Engine,
    sh: &Shared,
    name: &str,
    args: Vec<Dynamic>,
) -> Result<Dynamic, String> {
    // Calls from the host (callbacks, `@f`, a FISH name read as a function)
    // nest outside rhai's own call-depth limit: bound them here.
    thread_local! {
        static DEPTH: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    }
    let depth = DEPTH.with(|d| {
        d.set(d.get() + 1);
        d.get()
    });
    struct Leave;
    impl Drop for Leave {
        fn drop(&mut self) {
            DEPTH.with(|d| d.set(d.get().saturating_sub(1)));
        }
    }
    let _leave = Leave;
    if depth > 64 {
        return Err(format!("@{name}: {RECURSION}"));
    }
    let ast = lib_clone(sh);
    let mut scope = Scope::new();
    let opts = CallFnOptions::new().eval_ast(false).rewind_scope(true);
    engine
        .call_fn_with_options::<Dynamic>(opts, &mut scope, &ast, name, args)
        .map_err(|e| call_error(sh, name, &e))
}

/// The message of an error in a called function, with the place in the
/// user's file where it happened (`f` at `file:line:col`).
fn call_error(sh: &Shared, name: &str, e: &EvalAltResult) -> String {
    let msg = clean_msg(e);
    // Endless recursion: one line, not one per level.
    if let Some(i) = msg.find(RECURSION) {
        let start = msg[..i].rfind('@').unwrap_or(i);
        return msg[start..i + RECURSION.len()].to_string();
    }
    if let Some((src, line, col)) = innermost_fish(sh, e) {
        return format!("{msg} (at {src}:{line}:{col})");
    }
    let p = position_of(e);
    let Some(line) = p.line() else {
        return msg;
    };
    let st = sh.fish.lock().unwrap_or_else(|p| p.into_inner());
    let src = st.fn_source.get(name).cloned();
    match src {
        Some(src) => {
            let col = st
                .maps
                .get(&(name.to_string(), line))
                .map(|m| crate::fish::translate::user_col(m, p.position().unwrap_or(0)))
                .unwrap_or(0);
            format!("in @{name} at {src}:{line}:{col}: {msg}")
        }
        None => format!("in @{name} at line {line}: {msg}"),
    }
}

/// Whether a function of this name exists.
pub fn fn_exists(sh: &Shared, name: &str) -> bool {
    sh.lib
        .read()
        .map(|a| a.iter_functions().any(|f| f.name == name))
        .unwrap_or(false)
}

impl CmdHost<'_> {
    /// Brings back the functions and FISH tables of a save.
    fn restore_script(&mut self, v: &serde_json::Value) -> Result<(), String> {
        let funcs: Vec<(String, String, String)> =
            serde_json::from_value(v.get("functions").cloned().unwrap_or_default())
                .unwrap_or_default();
        for (key, source, text) in &funcs {
            let mut ast = self
                .engine
                .compile(text)
                .map_err(|e| format!("the saved functions of {source} do not compile: {e}"))?;
            ast.set_source(source.as_str());
            add_functions(self.shared, &ast.clone_functions_only());
            if let Ok(mut st) = self.shared.fish.lock() {
                st.remember(key.clone(), source, text.clone());
            }
        }
        if let Some(t) = v.get("tables") {
            let tables: crate::fish::intrinsics::Tables =
                serde_json::from_value(t.clone()).map_err(|e| format!("saved FISH tables: {e}"))?;
            *self.shared.fish_tables() = tables;
        }
        Ok(())
    }
}

/// The name a command's `@f` means: as written, or FISH's lower-case
/// spelling when only that exists (FISH names are case-insensitive).
fn fish_name(sh: &Shared, name: &str) -> String {
    let low = crate::fish::translate::rhai_name(&name.to_ascii_lowercase());
    if fn_exists(sh, name) || sh.globals.read().is_ok_and(|g| g.contains_key(name)) {
        return name.to_string();
    }
    if fn_exists(sh, &low) || sh.globals.read().is_ok_and(|g| g.contains_key(&low)) {
        return low;
    }
    name.to_string()
}

/// The [`Host`] commands see while running inside the engine.
pub struct CmdHost<'a> {
    /// The engine.
    pub engine: &'a Engine,
    /// Shared state.
    pub shared: &'a Shared,
}

impl Host for CmdHost<'_> {
    fn world(&self) -> MutexGuard<'_, World> {
        lock_world(self.shared)
    }
    fn call_point(&mut self, func: &str) -> Result<(), String> {
        let func = &fish_name(self.shared, func);
        call_fn(self.engine, self.shared, func, vec![]).map(|_| ())
    }
    fn fish_object_number(&mut self, func: &str, kind: &str, id: u64) -> Result<f64, String> {
        let func = &fish_name(self.shared, func);
        let h = match kind {
            "wall" => Dynamic::from(api::WallRef { id }),
            "contact" => Dynamic::from(api::ContactRef::new(id)),
            "clump" => Dynamic::from(clump_api::ClumpRef { id }),
            _ => Dynamic::from(api::BallRef { id }),
        };
        let v = call_fn(self.engine, self.shared, func, vec![h])?;
        if let Ok(b) = v.as_bool() {
            return Ok(if b { 1.0 } else { 0.0 });
        }
        api::to_f64(&v).ok_or_else(|| {
            format!(
                "@{func} returned {} ({}), not true/false or a number",
                v,
                v.type_name()
            )
        })
    }
    fn fish_ball_number(&mut self, func: &str, ball_id: u64) -> Result<f64, String> {
        let func = &fish_name(self.shared, func);
        let v = call_fn(
            self.engine,
            self.shared,
            func,
            vec![Dynamic::from(api::BallRef { id: ball_id })],
        )?;
        if let Ok(b) = v.as_bool() {
            return Ok(if b { 1.0 } else { 0.0 });
        }
        api::to_f64(&v)
            .ok_or_else(|| format!("@{func} returned {} ({}), not a number", v, v.type_name()))
    }
    fn call_event(&mut self, func: &str, contact_id: u64, values: &[f64]) -> Result<(), String> {
        let func = &fish_name(self.shared, func);
        // The contact, then the event's values: the first (slip_change's
        // flag, bond_break's mode) as an integer, the others as numbers.
        let mut full = vec![Dynamic::from(api::ContactRef::new(contact_id))];
        for (k, &v) in values.iter().enumerate() {
            full.push(if k == 0 {
                Dynamic::from(v as i64)
            } else {
                Dynamic::from(v)
            });
        }
        let arities: Vec<usize> = self
            .shared
            .lib
            .read()
            .map(|l| {
                l.iter_functions()
                    .filter(|f| f.name == func.as_str())
                    .map(|f| f.params.len())
                    .collect()
            })
            .unwrap_or_default();
        let n = full.len();
        let args = if arities.is_empty() || arities.contains(&n) {
            full
        } else if arities.contains(&1) {
            // PFC passes one array, `entries(1)` the contact.
            vec![Dynamic::from_array(full)]
        } else if let Some(&k) = arities.iter().filter(|&&k| k >= 1 && k < n).max() {
            full.truncate(k);
            full
        } else {
            return Err(format!(
                "@{func} takes {} argument(s), but this event passes {n}: {}",
                arities[0],
                if n == 1 {
                    "the contact"
                } else {
                    "the contact and the event's values (slip_change: 0 when slip starts, \
                     1 when it ends; bond_break: mode 1 tension or 2 shear, strength, \
                     energy, normal and shear force at failure)"
                }
            ));
        };
        call_fn(self.engine, self.shared, func, args).map(|_| ())
    }
    fn fish_number(&mut self, func: &str) -> Result<f64, String> {
        let func = &fish_name(self.shared, func);
        let v = if !fn_exists(self.shared, func) && self.fish_global_exists(func) {
            self.shared
                .globals
                .read()
                .ok()
                .and_then(|g| g.get(func).map(|v| v.flatten_clone()))
                .unwrap_or(Dynamic::UNIT)
        } else {
            call_fn(self.engine, self.shared, func, vec![])?
        };
        api::to_f64(&v)
            .ok_or_else(|| format!("@{func} returned {} ({}), not a number", v, v.type_name()))
    }
    fn fish_truthy(&mut self, func: &str) -> Result<bool, String> {
        let func = &fish_name(self.shared, func);
        let v = call_fn(self.engine, self.shared, func, vec![])?;
        if let Ok(b) = v.as_bool() {
            return Ok(b);
        }
        api::to_f64(&v).map(|x| x != 0.0).ok_or_else(|| {
            format!(
                "@{func} returned {}, expected true/false or a number",
                v.type_name()
            )
        })
    }
    fn fish_exists(&self, func: &str) -> bool {
        fn_exists(self.shared, &fish_name(self.shared, func))
    }
    fn fish_global_exists(&self, name: &str) -> bool {
        let name = fish_name(self.shared, name);
        self.shared
            .globals
            .read()
            .map(|g| g.contains_key(&name))
            .unwrap_or(false)
    }
    fn set_global(&mut self, name: &str, value: serde_json::Value) -> Result<(), String> {
        let name = fish_name(self.shared, name);
        let mut g = self
            .shared
            .globals
            .write()
            .unwrap_or_else(|p| p.into_inner());
        g.insert(name, api::json_to_dynamic(&value).into_shared());
        Ok(())
    }
    fn script_symbols(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        if let Ok(lib) = self.shared.lib.read() {
            let mut f: Vec<String> = lib
                .iter_functions()
                .filter(|f| !f.name.starts_with("__"))
                .map(|f| format!("function {}({})", f.name, f.params.join(", ")))
                .collect();
            f.sort();
            f.dedup();
            out.extend(f);
        }
        if let Ok(g) = self.shared.globals.read() {
            for (k, v) in g.iter() {
                let v = v.flatten_clone();
                let shown = crate::fish::intrinsics::fish_string(&v);
                let shown = if shown.chars().count() > 60 {
                    format!("{}…", shown.chars().take(60).collect::<String>())
                } else {
                    shown
                };
                out.push(format!("global {k} = {shown}"));
            }
        }
        out
    }
    fn table(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        self.shared.fish_tables().get(name).cloned()
    }
    fn set_table(&mut self, name: &str, points: Vec<(f64, f64)>) -> Result<(), String> {
        self.shared.fish_tables().insert(name.to_string(), points);
        Ok(())
    }
    fn run_file(&mut self, path: &str) -> Result<(), String> {
        run_file(self.engine, self.shared, path).map_err(|e| e.to_string())
    }
    fn set_echo(&mut self, on: bool) {
        self.shared.echo.store(on, Ordering::Relaxed);
    }
    fn interrupted(&mut self, clear: bool) -> bool {
        if clear {
            INTERRUPT.swap(false, Ordering::Relaxed)
        } else {
            INTERRUPT.load(Ordering::Relaxed)
        }
    }
    fn shows_progress(&self) -> bool {
        self.shared.progress.load(Ordering::Relaxed)
    }
    fn progress(&mut self, done: u64, total: Option<u64>, ratio: f64, finished: bool) {
        if !self.shared.progress.load(Ordering::Relaxed) {
            return;
        }
        let Ok(mut bar) = self.shared.bar.lock() else {
            return;
        };
        if finished {
            if let Some(b) = bar.take() {
                b.finish_and_clear();
            }
            return;
        }
        let b = bar.get_or_insert_with(|| {
            let b = match total {
                Some(t) => indicatif::ProgressBar::new(t),
                None => indicatif::ProgressBar::new_spinner(),
            };
            let tmpl = if total.is_some() {
                "{bar:30} {pos}/{len} cycles  {per_sec}  eta {eta}  {msg}"
            } else {
                "{spinner} {pos} cycles  {per_sec}  {msg}"
            };
            if let Ok(st) = indicatif::ProgressStyle::with_template(tmpl) {
                b.set_style(st);
            }
            b
        });
        b.set_position(done);
        b.set_message(format!("ratio {ratio:.3e}"));
    }
    fn globals_to_json(&self) -> serde_json::Value {
        let g = self
            .shared
            .globals
            .read()
            .unwrap_or_else(|p| p.into_inner());
        let mut m = serde_json::Map::new();
        for (k, v) in g.iter() {
            if let Some(j) = api::dynamic_to_json(&v.flatten_clone()) {
                m.insert(k.clone(), j);
            }
        }
        let st = self.shared.fish.lock().unwrap_or_else(|p| p.into_inner());
        let tables = self.shared.fish_tables();
        if !st.sources.is_empty() || !tables.is_empty() {
            m.insert(
                SCRIPT_KEY.to_string(),
                serde_json::json!({
                    "functions": st.sources,
                    "tables": *tables,
                }),
            );
        }
        serde_json::Value::Object(m)
    }
    fn globals_from_json(&mut self, v: &serde_json::Value) -> Result<(), String> {
        let Some(m) = v.as_object() else {
            return Err("globals are not an object".into());
        };
        if let Some(script) = m.get(SCRIPT_KEY) {
            self.restore_script(script)?;
        }
        let fish = self
            .shared
            .fish
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .fish_globals
            .clone();
        let mut g = self
            .shared
            .globals
            .write()
            .unwrap_or_else(|p| p.into_inner());
        g.retain(|k, _| !fish.contains(k) || m.contains_key(k));
        for (k, j) in m {
            if k != SCRIPT_KEY {
                g.insert(k.clone(), api::json_to_dynamic(j).into_shared());
            }
        }
        Ok(())
    }
}

impl Session {
    /// Translates the FISH functions of a command file's text without
    /// running it ([`cmdfile::translate_functions`]).
    pub fn check_fish(&self, src: &str) -> Result<Vec<String>, crate::fish::FishError> {
        cmdfile::translate_functions(&self.shared, src)
    }
}
