//! The design of a sweep: the options read into a list of runs, each with
//! its folder name and the `--set` values it gets. Nothing here starts a
//! process or writes a file but `design.json`.

use super::{SweepCli, SweepError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The file in the sweep's folder that holds its [`Design`].
pub const DESIGN_FILE: &str = "design.json";

/// The longest run folder name kept whole; longer ones are cut and end in
/// a hash of the whole name, below every file system's 255-byte limit on
/// a name and leaving room for the rest of a path (Windows counts 260).
pub const MAX_FOLDER_NAME: usize = 120;

/// A sweep's design: what runs, with which values, into which folders.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Design {
    /// The script, as given on the command line (relative to the folder
    /// the sweep runs in).
    pub script: String,
    /// The sweep's folder, as given (or the default).
    pub out: String,
    /// The swept parameters with their values, in the order given.
    pub grid: Vec<(String, Vec<String>)>,
    /// Fixed `--set` values given to every run, in the order given.
    pub fixed: Vec<(String, String)>,
    /// `--seeds K`, if given.
    pub seeds: Option<u64>,
    /// Every run, in design order: the first grid parameter varies
    /// slowest, the seed fastest.
    pub runs: Vec<Run>,
}

/// One run of a design.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Run {
    /// Its folder's name under the sweep's folder (see [`folder_name`]).
    pub name: String,
    /// Its values of the grid parameters, in grid order (a parameter named
    /// `seed` is in [`Run::seed`] instead).
    pub grid: Vec<(String, String)>,
    /// The seed it gets (`--seeds`, or a parameter `seed` in the grid or
    /// the fixed values), if any.
    pub seed: Option<String>,
    /// Every `--set NAME=VALUE` it gets: fixed values, grid values, seed.
    pub set: Vec<(String, String)>,
}

impl Run {
    /// Its folder: `out/<name>`.
    pub fn dir(&self, out: &str) -> PathBuf {
        Path::new(out).join(&self.name)
    }

    /// The arguments after the rpfc executable:
    /// `FILE --set N=V … --out DIR/<run> --quiet --threads T`, with `threads`
    /// as given (a number, or a shell variable in array scripts).
    pub fn args(&self, design: &Design, threads: &str) -> Vec<String> {
        let mut a = vec![design.script.clone()];
        for (k, v) in &self.set {
            a.push("--set".into());
            a.push(format!("{k}={v}"));
        }
        a.push("--out".into());
        a.push(self.dir(&design.out).to_string_lossy().into_owned());
        a.push("--quiet".into());
        a.push("--threads".into());
        a.push(threads.into());
        a
    }
}

impl Design {
    /// Reads and checks the options into a design. Every bad option is a
    /// usage error naming the option and the value at fault.
    pub fn from_cli(cli: &SweepCli) -> Result<Design, SweepError> {
        let Some(script) = cli.file.clone() else {
            // `--grid a=1 FILE`: the values of --grid took the file.
            if let Some(g) = cli.grid.iter().find(|g| !g.contains('=')) {
                return Err(SweepError::usage(format!(
                    "--grid: '{g}' is not NAME=V1,V2,... (the script goes first: rpfc sweep FILE --grid ...)"
                )));
            }
            return Err(SweepError::usage(
                "a script FILE is needed: rpfc sweep FILE --grid NAME=V1,V2,... (or rpfc sweep collect DIR)",
            ));
        };
        no_control("FILE", &script)?;
        if !crate::platform::input_path(&script).is_file() {
            return Err(SweepError::usage(format!(
                "FILE: no script file '{script}'"
            )));
        }
        if cli.seeds == Some(0) {
            return Err(SweepError::usage("--seeds: must be at least 1, got 0"));
        }
        if cli.jobs == Some(0) {
            return Err(SweepError::usage("--jobs: must be at least 1, got 0"));
        }
        if cli.threads == Some(0) {
            return Err(SweepError::usage("--threads: must be at least 1, got 0"));
        }
        let mut names = BTreeSet::new();
        let mut taken = |name: &str, opt: &str| -> Result<(), SweepError> {
            if names.insert(name.to_string()) {
                Ok(())
            } else {
                Err(SweepError::usage(format!(
                    "{opt}: parameter '{name}' is given twice"
                )))
            }
        };
        let mut grid = Vec::new();
        for g in &cli.grid {
            let (name, values) = parse_grid(g)?;
            taken(&name, "--grid")?;
            grid.push((name, values));
        }
        let mut fixed = Vec::new();
        for s in &cli.set {
            let (name, value) = parse_set(s)?;
            taken(&name, "--set")?;
            fixed.push((name, value));
        }
        if cli.seeds.is_some() && names.contains("seed") {
            return Err(SweepError::usage(
                "--seeds: parameter 'seed' is given twice (also in --grid or --set)",
            ));
        }
        let out = match &cli.out {
            Some(d) => d.to_str().map(str::to_string).ok_or_else(|| {
                SweepError::usage(format!("--out: '{}' is not UTF-8", d.display()))
            })?,
            None => {
                let stem = Path::new(&script)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "run".into());
                Path::new("out")
                    .join(format!("{stem}-sweep"))
                    .to_string_lossy()
                    .into_owned()
            }
        };
        no_control("--out", &out)?;
        let mut d = Design {
            script,
            out,
            grid,
            fixed,
            seeds: cli.seeds,
            runs: Vec::new(),
        };
        d.runs = d.expand()?;
        Ok(d)
    }

    /// Every combination of the grid's values (and seeds), in design order,
    /// with its folder name.
    fn expand(&self) -> Result<Vec<Run>, SweepError> {
        // Filesystem-safe labels per parameter name and per value, made
        // unique among their kind first so that folder names are.
        let name_labels = labels(self.grid.iter().map(|(n, _)| n.as_str()));
        let value_labels: Vec<Vec<String>> = self
            .grid
            .iter()
            .map(|(_, vs)| labels(vs.iter().map(String::as_str)))
            .collect();
        let seeds: Vec<Option<String>> = match self.seeds {
            Some(k) => (1..=k).map(|i| Some(i.to_string())).collect(),
            None => vec![None],
        };
        let fixed_seed = self
            .fixed
            .iter()
            .find(|(k, _)| k == "seed")
            .map(|(_, v)| v.clone());
        let points: usize = self.grid.iter().map(|(_, vs)| vs.len()).product();
        let mut runs = Vec::with_capacity(points * seeds.len());
        // Odometer over the grid's indices, the last parameter fastest.
        let mut idx = vec![0usize; self.grid.len()];
        for _ in 0..points {
            for seed in &seeds {
                let mut run = Run {
                    set: self.fixed.clone(),
                    seed: seed.clone().or_else(|| fixed_seed.clone()),
                    ..Run::default()
                };
                let mut parts = Vec::new();
                for (p, &i) in idx.iter().enumerate() {
                    let (name, values) = &self.grid[p];
                    let v = values[i].clone();
                    parts.push(format!("{}={}", name_labels[p], value_labels[p][i]));
                    run.set.push((name.clone(), v.clone()));
                    if name == "seed" {
                        run.seed = Some(v);
                    } else {
                        run.grid.push((name.clone(), v));
                    }
                }
                if let Some(s) = seed {
                    parts.push(format!("seed={s}"));
                    run.set.push(("seed".into(), s.clone()));
                }
                run.name = folder_name(&parts);
                runs.push(run);
            }
            for p in (0..idx.len()).rev() {
                idx[p] += 1;
                if idx[p] < self.grid[p].1.len() {
                    break;
                }
                idx[p] = 0;
            }
        }
        let mut seen = BTreeSet::new();
        for r in &runs {
            if !seen.insert(r.name.as_str()) {
                return Err(SweepError::usage(format!(
                    "--grid: two runs would share the folder '{}'; make the values differ in letters, digits, '.', '+' or '-'",
                    r.name
                )));
            }
        }
        Ok(runs)
    }

    /// The names of the grid's columns in the table: the grid parameters
    /// in order, without `seed` (which has its own column).
    pub fn grid_columns(&self) -> Vec<String> {
        self.grid
            .iter()
            .map(|(n, _)| n.clone())
            .filter(|n| n != "seed")
            .collect()
    }

    /// Writes `design.json` into the sweep's folder (made if need be).
    pub fn write(&self) -> Result<(), SweepError> {
        let dir = Path::new(&self.out);
        std::fs::create_dir_all(dir)
            .map_err(|e| SweepError::io(format!("cannot create {}: {e}", dir.display())))?;
        let text = serde_json::to_string_pretty(self).map_err(|e| SweepError::io(e.to_string()))?;
        write_atomic(&dir.join(DESIGN_FILE), &(text + "\n"))
    }

    /// Reads `design.json` from a sweep's folder; `None` when there is
    /// none, an error when it cannot be read.
    pub fn read(dir: &Path) -> Result<Option<Design>, SweepError> {
        let path = dir.join(DESIGN_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => {
                return Err(SweepError::io(format!(
                    "cannot read {}: {e}",
                    path.display()
                )))
            }
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| SweepError::io(format!("{}: {e}", path.display())))
    }
}

/// Writes `text` to `path` through a temporary file renamed into place, so
/// a reader (or a resume after a crash) never sees half a file.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), SweepError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| SweepError::io(format!("cannot write {}: {e}", path.display())))
}

/// `--grid NAME=V1,V2,...` read into the name and its values (verbatim,
/// split at commas; none empty, none twice).
pub fn parse_grid(g: &str) -> Result<(String, Vec<String>), SweepError> {
    let Some((name, list)) = g.split_once('=') else {
        return Err(SweepError::usage(format!(
            "--grid: '{g}' is not NAME=V1,V2,..."
        )));
    };
    let name = name.trim();
    if name.is_empty() {
        return Err(SweepError::usage(format!(
            "--grid: '{g}' has no parameter name before '='"
        )));
    }
    if list.is_empty() {
        return Err(SweepError::usage(format!(
            "--grid: '{g}': the value list of '{name}' is empty"
        )));
    }
    let values: Vec<String> = list.split(',').map(str::to_string).collect();
    let mut seen = BTreeSet::new();
    no_control("--grid", g)?;
    for v in &values {
        if v.is_empty() {
            return Err(SweepError::usage(format!(
                "--grid: '{g}': an empty value in the list of '{name}'"
            )));
        }
        if !seen.insert(v.as_str()) {
            return Err(SweepError::usage(format!(
                "--grid: '{g}': value '{v}' of '{name}' is given twice"
            )));
        }
    }
    Ok((name.to_string(), values))
}

/// `--set NAME=VALUE` read into the name and the value (verbatim).
pub fn parse_set(s: &str) -> Result<(String, String), SweepError> {
    no_control("--set", s)?;
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
        _ => Err(SweepError::usage(format!("--set: '{s}' is not NAME=VALUE"))),
    }
}

/// Refuses control characters (a newline above all) in an option's value:
/// they would break the one-line-per-run command lines of `--dry-run` and
/// `--array`, and no parameter needs them.
fn no_control(opt: &str, s: &str) -> Result<(), SweepError> {
    if s.chars().any(char::is_control) {
        return Err(SweepError::usage(format!(
            "{opt}: {s:?} holds a control character (newline, tab ...)"
        )));
    }
    Ok(())
}

/// The folder name of a run from its `name=value` parts: joined with `_`
/// (`bitumen=0.085_temperature=-30_seed=2`), `run` when there are none,
/// and, past [`MAX_FOLDER_NAME`] bytes, cut and ended with `-` and a hash
/// of the whole name (so still unique and the same on every machine).
pub fn folder_name(parts: &[String]) -> String {
    if parts.is_empty() {
        return "run".into();
    }
    let name = parts.join("_");
    if name.len() <= MAX_FOLDER_NAME {
        return name;
    }
    // Labels are ASCII (see `sanitize`), so any byte is a char boundary.
    format!("{}-{:016x}", &name[..MAX_FOLDER_NAME - 17], fnv1a(&name))
}

/// `s` made safe as part of a file name on every platform and unquoted in
/// a shell word: ASCII letters, digits, `.`, `+`, `-` and `_` kept, every
/// other character (`/`, `=`, spaces, quotes, non-ASCII ...) turned into
/// `_`. Without `=` in a label, `name=value` parts cannot run into each
/// other.
pub fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '+' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Sanitised labels for a list of distinct strings, made unique: where two
/// strings sanitise alike (`a b`, `a/b`), each gets `-` and 8 hex digits
/// of a hash of its own text, so a label does not depend on the order or
/// on the other values.
fn labels<'a>(items: impl Iterator<Item = &'a str> + Clone) -> Vec<String> {
    let plain: Vec<String> = items.clone().map(sanitize).collect();
    items
        .zip(&plain)
        .map(|(raw, s)| {
            if plain.iter().filter(|p| *p == s).count() > 1 {
                format!("{s}-{:08x}", fnv1a(raw) as u32)
            } else {
                s.clone()
            }
        })
        .collect()
}

/// The 64-bit FNV-1a hash of `s` (fixed by its definition, so folder names
/// are the same on every machine and in every build).
fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_values_are_read_verbatim_and_checked() {
        assert_eq!(
            parse_grid("t=-30,0,1e3").unwrap(),
            ("t".into(), vec!["-30".into(), "0".into(), "1e3".into()])
        );
        assert!(parse_grid("t").unwrap_err().message.contains("'t'"));
        assert!(parse_grid("t=").unwrap_err().message.contains("empty"));
        assert!(parse_grid("t=1,,2").unwrap_err().message.contains("empty"));
        assert!(parse_grid("=1,2").unwrap_err().message.contains("name"));
        assert!(parse_grid("t=1,1").unwrap_err().message.contains("twice"));
    }

    #[test]
    fn folder_names_are_safe_unique_and_bounded() {
        assert_eq!(sanitize("a b/c=d\"é"), "a_b_c_d__");
        assert_eq!(sanitize("-30.5e+2_x"), "-30.5e+2_x");
        let l = labels(["a b", "a/b", "c"].into_iter());
        assert_ne!(l[0], l[1]);
        assert!(l[0].starts_with("a_b-") && l[1].starts_with("a_b-"));
        assert_eq!(l[2], "c");
        // A label depends on its own text only.
        assert_eq!(labels(["a/b", "a b"].into_iter())[1], l[0]);
        assert_eq!(folder_name(&[]), "run");
        let long: Vec<String> = (0..40).map(|i| format!("p{i}=v")).collect();
        let n = folder_name(&long);
        assert_eq!(n.len(), MAX_FOLDER_NAME);
        let mut other = long.clone();
        other[39] = "p39=w".into();
        assert_ne!(folder_name(&other), n);
    }
}
