//! `program ...` commands: run files, echo, list plugins.
//!
//! A new `program` sub-command: add its word to `SUBS`, a match arm that
//! parses the whole line before touching the model, and a row in
//! `help::HELP`.

use super::{sub, CmdError, Cursor, Host};

/// Sub-commands (the executor and [`super::canonical`] match against these).
pub const SUBS: &[&str] = &["call", "echo", "list", "load"];

/// Runs a `program` command.
pub fn run(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let s = sub(cur, SUBS)?;
    match s {
        "call" => {
            let f = cur.file_name("file name")?;
            cur.try_keyword(&["suppress"]);
            cur.finish()?;
            if !std::path::Path::new(&f).is_file() {
                return Err(cur.err_word(f, "no such file"));
            }
            host.run_file(&f)
                .map_err(|e| CmdError::new(cur.cmd.clone(), f.clone(), e))?;
            Ok(String::new())
        }
        "echo" => {
            let on = cur.boolean("echo")?;
            cur.finish()?;
            host.set_echo(on);
            Ok(String::new())
        }
        "list" => {
            cur.expect_keyword(&["plugins"])?;
            cur.finish()?;
            let p = host.plugins();
            Ok(if p.is_empty() {
                "no plugins loaded".to_string()
            } else {
                p.join("\n")
            })
        }
        _ => Err(cur.err_word(
            "load",
            "loading contact-model plugins is not available yet in this version",
        )),
    }
}
