//! `program ...` commands: run files, echo, list plugins.
//!
//! A new sub-command is a `pub fn` here and a row in [`super::spec::COMMANDS`].

use super::{CmdError, Cursor, Host};

/// `program call`.
pub fn call(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let f = cur.file_name("file name")?;
    cur.try_keyword(&["suppress"]);
    cur.finish()?;
    // `sub\file.p2dat` as on Windows; run_file opens it the same way.
    if crate::script::resolve_call_path(&f).is_none() {
        return Err(cur.err_word(
            f,
            "no such file (without an extension rpfc tries .p2dat, .dat, .p2fis, .fis)",
        ));
    }
    host.run_file(&f)
        .map_err(|e| CmdError::new(cur.cmd.clone(), f.clone(), e))?;
    Ok(String::new())
}

/// `program echo`.
pub fn echo(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let on = cur.boolean("echo")?;
    cur.finish()?;
    host.set_echo(on);
    Ok(String::new())
}

/// `program list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["plugins"])?;
    cur.finish()?;
    let w = host.world();
    Ok(if w.plugins().is_empty() {
        "no plugins loaded".to_string()
    } else {
        w.plugins()
            .iter()
            .map(|p| {
                let m: Vec<&str> = p.models.iter().map(|(n, _)| n.as_str()).collect();
                format!("{}: {} (models: {})", p.name, p.path, m.join(", "))
            })
            .collect::<Vec<_>>()
            .join("\n")
    })
}

/// `program load`.
pub fn load(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["contactmodelmechanical", "contactmodel"])?;
    let spec = cur.file_name("plugin file")?;
    cur.finish()?;
    let path = crate::contact_models::plugin::resolve(&spec)
        .map_err(|e| cur.err_word(spec.clone(), e.to_string()))?;
    let mut w = host.world();
    let abs = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
    if let Some(p) = w
        .plugins()
        .iter()
        .find(|p| std::path::Path::new(&p.path) == abs)
    {
        return Ok(format!(
            "plugin {} is already loaded from {}",
            p.name, p.path
        ));
    }
    let (info, models) = crate::contact_models::plugin::load(&path, w.registry())
        .map_err(|e| cur.err_word(spec.clone(), e.to_string()))?;
    let names: Vec<&str> = info.models.iter().map(|(n, _)| n.as_str()).collect();
    let out = format!(
        "loaded plugin {} from {} (models: {})",
        info.name,
        info.path,
        names.join(", ")
    );
    w.add_plugin(info, models);
    Ok(out)
}

/// `program thread`: threads are fixed when rpfc starts, and results do not
/// depend on them.
pub fn thread(_: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    if cur.try_keyword(&["automatic"]).is_none() && !cur.at_end() {
        let n = cur.uint("thread count")?;
        if n == 0 {
            return Err(cur.err_word("0", "at least 1 thread (or automatic)"));
        }
    }
    cur.finish()?;
    Ok(format!(
        "note: program thread: rpfc runs on {} threads (set with --threads); results are the same for any count",
        rayon::current_num_threads()
    ))
}

/// `program log` / `program log-file`: no log file in rpfc.
pub fn log(_: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    while !cur.at_end() {
        cur.pos += 1;
    }
    Ok(
        "note: program log: rpfc writes no log file (redirect its output instead); nothing changed"
            .into(),
    )
}

/// `program echo-line 'text'`.
pub fn echo_line(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut words = Vec::new();
    while let Some(t) = cur.peek() {
        words.push(match t {
            super::token::Tok::Word(w) | super::token::Tok::Str(w) => w.clone(),
            t => t.text(),
        });
        cur.pos += 1;
    }
    host.print(&words.join(" "));
    Ok(String::new())
}

/// `program return` outside a command file.
pub fn ret(_: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    Ok("note: program return: ends a command file; here there is nothing to end".into())
}

/// `project save|new|restore`: rpfc has no project files.
pub fn project(_: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    while !cur.at_end() {
        cur.pos += 1;
    }
    Ok("note: project: rpfc has no project files (the command files are the project); nothing changed".into())
}
