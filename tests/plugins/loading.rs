//! Loading: where `program load contactmodelmechanical` looks for a base
//! name (`RPFC_PLUGIN_PATH` and the executable's directory, never the
//! current directory); every refusal at load, with `plugins/tests/broken`'s
//! libraries, naming the file and the reason and leaving the registry
//! alone; descriptor edge cases and one instance per model, with the C
//! plugin of [`CUSTOM_C`](crate::support::CUSTOM_C); and a plugin built
//! against the first v1 header.

use crate::common::{assert_has, cmd, cmd_err, rel, session, temp_dir};
use crate::support::{canon, custom_plugin, dll, libs, load_line, two_disc_force, BROKEN_CASES};
use std::path::PathBuf;
use std::sync::Mutex;

// ---------------------------------------------------------------------------
// Where `program load` looks
// ---------------------------------------------------------------------------

/// Serializes the tests that set environment variables (tests run as
/// threads of one process).
static ENV_LOCK: Mutex<()> = Mutex::new(());

/// Removes a file when dropped.
struct RemoveOnDrop(PathBuf);
impl Drop for RemoveOnDrop {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// `plugin::resolve`'s rule (`plugins/README.md`): a base name is looked up
/// only in the `RPFC_PLUGIN_PATH` directories (as NAME, libNAME.so, ...)
/// and the executable's directory, never in the current directory; a path
/// with a directory part (relative or absolute) is opened as written.
/// * a copy of `librlinear.so` under a unique name in a temp dir is found
///   by its base name and by its file name through `RPFC_PLUGIN_PATH`
///   (also as the second entry of a list), and `program list plugins` shows
///   the file found;
/// * without that entry the base name fails with a message naming
///   `RPFC_PLUGIN_PATH` and suggesting `./NAME`, even when the file lies in
///   the current directory (a copy is put there for the check), while
///   `./FILE` and relative and absolute paths load.
#[test]
fn base_names_use_rpfc_plugin_path_and_never_the_current_directory() {
    let l = libs();
    let _env = ENV_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    let saved = std::env::var_os("RPFC_PLUGIN_PATH");
    let base = format!("rpfc_searchtest_{}", std::process::id());
    let dir = temp_dir("search");
    let file = dir.join(dll(&base));
    std::fs::copy(&l.rlinear, &file).unwrap();

    // Found through RPFC_PLUGIN_PATH, as a base name and as a file name.
    let empty = temp_dir("search-empty");
    std::env::set_var(
        "RPFC_PLUGIN_PATH",
        std::env::join_paths([&empty, &dir]).unwrap(),
    );
    for spec in [base.clone(), dll(&base)] {
        let s = session();
        let out = cmd(&s, &format!("program load contactmodelmechanical '{spec}'"));
        assert_has(&out, &["loaded plugin rlinear-example", &canon(&file)]);
        assert_eq!(
            cmd(&s, "program list plugins"),
            format!("rlinear-example: {} (models: rlinear)", canon(&file))
        );
    }

    // Not found without the entry, and not from the current directory.
    std::env::set_var("RPFC_PLUGIN_PATH", &empty);
    let cwd = std::env::current_dir().unwrap();
    let in_cwd = cwd.join(dll(&base));
    std::fs::copy(&l.rlinear, &in_cwd).unwrap();
    let _cleanup = RemoveOnDrop(in_cwd.clone());
    for unset in [false, true] {
        if unset {
            std::env::remove_var("RPFC_PLUGIN_PATH");
        }
        let s = session();
        let e = cmd_err(&s, &format!("program load contactmodelmechanical '{base}'"));
        assert_has(
            &e,
            &[
                &format!("no plugin '{base}'"),
                "RPFC_PLUGIN_PATH",
                "executable's directory",
                &format!("'./{base}'"),
            ],
        );
        assert_eq!(cmd(&s, "program list plugins"), "no plugins loaded");
    }
    // Paths with a directory part are opened as written.
    let rel_path = l
        .rlinear
        .strip_prefix(&cwd)
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|_| l.rlinear.clone());
    for spec in [
        format!("./{}", dll(&base)),
        rel_path.display().to_string(),
        file.display().to_string(),
    ] {
        let s = session();
        let out = cmd(&s, &format!("program load contactmodelmechanical '{spec}'"));
        assert_has(&out, &["loaded plugin rlinear-example"]);
    }
    let s = session();
    let e = cmd_err(
        &s,
        "program load contactmodelmechanical './no/such/libx.so'",
    );
    assert_has(&e, &["'./no/such/libx.so' does not exist"]);
    match saved {
        Some(v) => std::env::set_var("RPFC_PLUGIN_PATH", v),
        None => std::env::remove_var("RPFC_PLUGIN_PATH"),
    }
}

// ---------------------------------------------------------------------------
// What `program load` refuses
// ---------------------------------------------------------------------------

/// Every refusal of `plugin::load` (issue: plugins, item 4; the wording of
/// `broken.c`'s header comment): a missing file, a text file named
/// `libx.so`, no entry symbol, ABI version 99, dimension 3, a model named
/// like a built-in (`linear`), a model name already loaded from another
/// copy of a library, a NULL model name, a model struct_size of 8, a NULL
/// force_displacement, two models with the same name. Each `program load`
/// is an error naming the file and the reason; the session goes on, the
/// registry and `program list plugins` are unchanged after each, and a
/// built-in and a plugin scene still work (Fn = kn·overlap = 1e6·1e-3).
/// The defect-free build of `broken.c` loads; loading a file again only
/// says it is already loaded.
#[test]
fn load_refusals_name_the_file_and_leave_the_registry_alone() {
    let l = libs();
    let s = session();
    cmd(&s, &load_line(&l.rlinear));
    let list0 = cmd(&s, "program list plugins");
    let names0: Vec<&str> = s.world().registry().names();

    let dir = temp_dir("refusals");
    let missing = dir.join(dll("missing"));
    let text = dir.join(dll("x"));
    std::fs::write(&text, "this is not a shared library\n").unwrap();
    let copy_dir = temp_dir("refusals-copy");
    let copy = copy_dir.join(dll("rlinear"));
    std::fs::copy(&l.rlinear, &copy).unwrap();
    let b = |case: &str| l.broken[BROKEN_CASES.iter().position(|c| *c == case).unwrap()].clone();
    let rl = canon(&l.rlinear);
    let cases: Vec<(PathBuf, Vec<String>)> = vec![
        (missing.clone(), vec!["does not exist".into()]),
        (text.clone(), vec!["is not a loadable library".into()]),
        (
            b("NO_SYMBOL"),
            vec![
                "has no entry symbol rpfc_contact_plugin_v1".into(),
                "ABI version 1".into(),
            ],
        ),
        (
            b("ABI_VERSION"),
            vec![
                "built for plugin ABI version 99".into(),
                "supports version 1".into(),
            ],
        ),
        (
            b("DIM"),
            vec!["built for dimension 3".into(), "rpfc is 2D".into()],
        ),
        (
            b("DUPLICATE"),
            vec![
                "(plugin broken-duplicate)".into(),
                "model name 'linear' is already defined as a built-in model".into(),
            ],
        ),
        (
            copy.clone(),
            vec![
                "(plugin rlinear-example)".into(),
                format!("model name 'rlinear' is already defined by plugin rlinear-example ({rl})"),
            ],
        ),
        (
            b("MALFORMED_NULL_NAME"),
            vec![
                "(plugin broken-malformed_null_name)".into(),
                "malformed descriptor".into(),
                "model #1: the model name is NULL".into(),
            ],
        ),
        (
            b("MALFORMED_SIZE"),
            vec![
                "malformed descriptor".into(),
                "model #1: struct_size 8, expected at least".into(),
            ],
        ),
        (
            b("NO_FD"),
            vec![
                "malformed descriptor".into(),
                "model broken_no_fd: the required entry point force_displacement is NULL".into(),
            ],
        ),
        (
            b("TWO_SAME"),
            vec![
                "(plugin broken-two_same)".into(),
                "model name 'twin' appears twice in the plugin".into(),
            ],
        ),
    ];
    for (path, reasons) in &cases {
        let e = cmd_err(&s, &load_line(path));
        let shown = path.display().to_string();
        let mut want: Vec<&str> = vec![&shown];
        want.extend(reasons.iter().map(|r| r.as_str()));
        assert_has(&e, &want);
        eprintln!("refused: {e}");
        assert_eq!(cmd(&s, "program list plugins"), list0, "{shown}");
        assert_eq!(s.world().registry().names(), names0, "{shown}");
    }
    // No model of a refused library became known.
    for m in ["twin", "broken_no_fd", "broken_dim", "broken_abi_version"] {
        let e = cmd_err(&s, &format!("contact cmat default model {m}"));
        assert!(e.contains(m), "{e}");
    }
    // The session goes on: a built-in and a plugin scene.
    assert!(rel(two_disc_force(&s, "linear", "kn 1e6"), 1e3) <= 1e-9);
    assert!(rel(two_disc_force(&s, "rlinear", "kn 1e6"), 1e3) <= 1e-9);
    // Loading a file again only says so (also through a symbolic link).
    let again = cmd(&s, &load_line(&l.rlinear));
    assert_has(&again, &["already loaded", &rl]);
    #[cfg(unix)]
    {
        let link = dir.join(dll("link"));
        std::os::unix::fs::symlink(&l.rlinear, &link).unwrap();
        let again = cmd(&s, &load_line(&link));
        assert_has(&again, &["already loaded", &rl]);
    }
    assert_eq!(cmd(&s, "program list plugins"), list0);
    // broken.c without a defect is a valid plugin.
    let ok = cmd(&s, &load_line(&l.broken_ok));
    assert_has(&ok, &["loaded plugin broken-ok", "(models: broken_ok)"]);
    assert_eq!(
        cmd(&s, "program list plugins"),
        format!(
            "{list0}\nbroken-ok: {} (models: broken_ok)",
            canon(&l.broken_ok)
        )
    );
    assert!(rel(two_disc_force(&s, "broken_ok", "kn 2e6"), 2e3) <= 1e-9);
}

// ---------------------------------------------------------------------------
// Descriptor edge cases and ABI compatibility, with `support::CUSTOM_C`
// ---------------------------------------------------------------------------

/// The other refusals `plugins/README.md` lists ("an entry function that
/// returns NULL, or a descriptor with no models"; `create` must not return
/// NULL, rpfc_plugin.h): each an error naming the file and the reason, the
/// registry unchanged. A valid plugin's `create` is called once per model
/// at load (the instance every contact shares; `destroy` frees it when the
/// model goes), and the model works (Fn = kn·overlap).
#[test]
fn descriptor_edge_cases_and_one_instance_per_model() {
    let s = session();
    let names0 = s.world().registry().names();
    for (case, reason) in [
        ("DESC_NULL", "malformed descriptor (the entry function returned NULL)"),
        ("NO_MODELS", "(plugin custom-no_models): malformed descriptor (no models)"),
        (
            "CREATE_NULL",
            "(plugin custom-create_null): creating model custom_create_null failed (create returned NULL)",
        ),
    ] {
        let p = custom_plugin(case);
        let e = cmd_err(&s, &load_line(&p));
        assert_has(&e, &[&p.display().to_string(), reason]);
        assert_eq!(s.world().registry().names(), names0, "{case}");
        assert_eq!(cmd(&s, "program list plugins"), "no plugins loaded");
    }

    let p = custom_plugin("COUNT");
    cmd(&s, &load_line(&p));
    // SAFETY: the library rpfc just loaded (the same handle); the counters
    // are plain functions of it.
    let (creates, destroys) = unsafe {
        let lib = libloading::Library::new(&p).unwrap();
        let c = lib
            .get::<unsafe extern "C" fn() -> i32>(b"rpfc_test_creates\0")
            .unwrap();
        let d = lib
            .get::<unsafe extern "C" fn() -> i32>(b"rpfc_test_destroys\0")
            .unwrap();
        (c(), d())
    };
    assert!(rel(two_disc_force(&s, "custom_count", "kn 1e6"), 1e3) <= 1e-9);
    assert_eq!(
        (creates, destroys),
        (1, 0),
        "create must be called once per model at load (instances made: {creates}, freed: {destroys})"
    );
}

/// `plugins/README.md`, "ABI versions": within version 1 later revisions
/// only append fields, "a host reads the fields both sides know, so a
/// plugin built against an older header keeps working", and only sizes
/// "smaller than version 1's (40 and 192 bytes on 64-bit platforms)" are
/// refused. A plugin built before `warning` was appended to `rpfc_model`
/// (struct_size and model_size 192) must load and work, its `warning`
/// taken as absent.
#[test]
fn a_plugin_built_against_the_first_v1_header_still_loads() {
    let p = custom_plugin("V10");
    let s = session();
    let out = s.command(&load_line(&p));
    assert!(
        out.is_ok(),
        "a version-1.0 plugin (rpfc_model of 192 bytes) is refused: {}",
        out.unwrap_err()
    );
    assert!(rel(two_disc_force(&s, "custom_v10", "kn 1e6"), 1e3) <= 1e-9);
}
