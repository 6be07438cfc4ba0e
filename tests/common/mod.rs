//! Helpers shared by the integration tests.
#![allow(dead_code)]

use rpfc::script::{Options, Session};
use std::path::PathBuf;

/// A quiet session with an empty model.
pub fn session() -> Session {
    Session::new(Options {
        quiet: true,
        ..Default::default()
    })
}

/// Runs script source; panics with the error and the source.
pub fn run(s: &Session, src: &str) {
    if let Err(e) = s.run_source(src, "test", false) {
        panic!("script failed: {e}\n--- source ---\n{src}");
    }
}

/// Evaluates a rhai expression to a number (floats, integers, booleans as 0/1).
pub fn eval_f64(s: &Session, expr: &str) -> f64 {
    let v = s.eval(expr).unwrap_or_else(|e| panic!("{expr}: {e}"));
    if let Ok(b) = v.as_bool() {
        return if b { 1.0 } else { 0.0 };
    }
    if let Ok(i) = v.as_int() {
        return i as f64;
    }
    v.as_float()
        .unwrap_or_else(|t| panic!("{expr} gave {t}, not a number"))
}

/// Relative difference (absolute when `b` is 0).
pub fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        (a - b).abs() / b.abs()
    }
}

/// Asserts a relative tolerance, with a message naming the quantity.
pub fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel(got, want) <= tol,
        "{what}: got {got:e}, expected {want:e} (rel {:.2e} > {tol:e})",
        rel(got, want)
    );
}

/// A fresh, empty folder for one test, under cargo's `target/tmp` (never
/// the system temp dir): `rpfc-<test binary>/<tag>-<n>`. The first call of
/// a test binary's run removes what its previous runs left.
pub fn temp_dir(tag: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Once;
    static N: AtomicUsize = AtomicUsize::new(0);
    static WIPE: Once = Once::new();
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!(
        "rpfc-{}",
        std::env::current_exe()
            .ok()
            .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
            .unwrap_or_default()
    ));
    WIPE.call_once(|| {
        let _ = std::fs::remove_dir_all(&root);
    });
    let d = root.join(format!("{tag}-{}", N.fetch_add(1, Ordering::Relaxed)));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs one command line; panics with the error.
pub fn cmd(s: &Session, line: &str) -> String {
    s.command(line).unwrap_or_else(|e| panic!("{line}: {e}"))
}

/// Runs one command line that must fail; returns the error text.
pub fn cmd_err(s: &Session, line: &str) -> String {
    match s.command(line) {
        Ok(out) => panic!("{line}: expected an error, got Ok({out:?})"),
        Err(e) => e.to_string(),
    }
}

/// Asserts that `text` contains every one of `parts`.
pub fn assert_has(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "'{p}' missing from:\n{text}");
    }
}

/// A rayon pool of `n` threads.
pub fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

/// Runs the `rpfc` binary with `args` in `dir`: (exit code, stdout, stderr).
pub fn rpfc(args: &[&str], dir: &std::path::Path) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rpfc"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run rpfc");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A quiet session with `--set` values `params` and an output folder of
/// its own (`tag`), as `rpfc FILE --set …` starts one.
pub fn script_session(tag: &str, params: &[(&str, &str)]) -> Session {
    let params = params
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Session::new(Options {
        quiet: true,
        params,
        out_dir: Some(temp_dir(tag)),
        ..Default::default()
    })
}

/// Runs the script `rel` (relative to the package root) as a user runs it,
/// with `--set` values `params` and an output folder of its own (`tag`);
/// returns its numeric reports.
pub fn run_script(
    rel: &str,
    tag: &str,
    params: &[(&str, &str)],
) -> std::collections::BTreeMap<String, f64> {
    let root = env!("CARGO_MANIFEST_DIR");
    let s = script_session(tag, params);
    s.run_file(&format!("{root}/{rel}"))
        .unwrap_or_else(|e| panic!("{rel}: {e}"));
    s.reports()
        .into_iter()
        .filter_map(|(k, v)| v.parse().ok().map(|x| (k, x)))
        .collect()
}
