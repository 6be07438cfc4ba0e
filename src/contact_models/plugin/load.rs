//! Loading a plugin library: where `program load` looks for it
//! ([`resolve`]), and reading and checking its descriptor into the host's
//! [`PluginModel`]s ([`load`]).
//!
//! To support a later ABI version, read its descriptor here (the
//! `struct_size` fields say which fields a plugin has) and keep version 1.

use super::{Inst, Owned, PluginInfo, PluginModel, MODEL_SIZE_V1_0};
use crate::contact_models::{InheritRule, MethodDef, PropDef, PropKind, Registry};
use libloading::Library;
use rpfc_plugin as abi;
use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a plugin could not be found or loaded (the registry is unchanged).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// No such file.
    #[error("file '{0}' does not exist")]
    NoFile(String),
    /// A folder, not a library.
    #[error("'{0}' is a directory, not a plugin library")]
    Directory(String),
    /// A base name found in no search directory.
    #[error("no plugin '{spec}' in the RPFC_PLUGIN_PATH directories or the executable's directory ({dirs}); give a path (e.g. './{spec}') to load a file from elsewhere")]
    NotFound {
        /// The name given.
        spec: String,
        /// The directories searched.
        dirs: String,
    },
    /// The system could not load the file.
    #[error("'{file}' is not a loadable library ({reason})")]
    NotLibrary {
        /// The file.
        file: String,
        /// The loader's reason.
        reason: String,
    },
    /// A library without the entry symbol.
    #[error("'{0}' has no entry symbol rpfc_contact_plugin_v1: it is not an rpfc contact-model plugin of ABI version {ver}", ver = abi::ABI_VERSION)]
    NoEntry(String),
    /// Another ABI version.
    #[error("'{file}' was built for plugin ABI version {version}; this rpfc supports version {ver}", ver = abi::ABI_VERSION)]
    Version {
        /// The file.
        file: String,
        /// Its ABI version.
        version: u32,
    },
    /// Another dimension.
    #[error("'{file}' was built for dimension {dim}; rpfc is 2D (a plugin must be built for dimension {d})", d = abi::DIM)]
    Dimension {
        /// The file.
        file: String,
        /// Its dimension.
        dim: u32,
    },
    /// The descriptor breaks a rule of the ABI; `who` names the file (and
    /// plugin), `reason` the rule.
    #[error("{who}: malformed descriptor ({reason})")]
    Malformed {
        /// `'FILE'` or `'FILE' (plugin NAME)`.
        who: String,
        /// What is wrong.
        reason: String,
    },
    /// A model name in use.
    #[error("{who}: model name '{name}' is already defined {by}")]
    NameTaken {
        /// `'FILE' (plugin NAME)`.
        who: String,
        /// The model name.
        name: String,
        /// `as a built-in model` or `by plugin ...`.
        by: String,
    },
    /// A model name twice in one plugin.
    #[error("{who}: model name '{name}' appears twice in the plugin")]
    Twice {
        /// `'FILE' (plugin NAME)`.
        who: String,
        /// The model name.
        name: String,
    },
    /// A model's `create` returned NULL.
    #[error("{who}: creating model {name} failed (create returned NULL)")]
    CreateFailed {
        /// `'FILE' (plugin NAME)`.
        who: String,
        /// The model name.
        name: String,
    },
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// A string of the descriptor: NULL → None.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn text(p: abi::Str, what: &str) -> Result<Option<String>, String> {
    if p.0.is_null() {
        return Ok(None);
    }
    CStr::from_ptr(p.0)
        .to_str()
        .map(|s| Some(s.to_string()))
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

/// A list of strings of the descriptor.
///
/// # Safety
/// `p` points to `n` string pointers (or `n` is 0).
unsafe fn texts(p: *const abi::Str, n: u32, what: &str) -> Result<Vec<String>, String> {
    if n == 0 {
        return Ok(Vec::new());
    }
    if p.is_null() {
        return Err(format!("{what}: {n} names announced but the list is NULL"));
    }
    (0..n as usize)
        .map(|i| text(*p.add(i), what)?.ok_or_else(|| format!("{what} #{} is NULL", i + 1)))
        .collect()
}

fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        && !s.starts_with(|c: char| c.is_ascii_digit() || c == '-')
}

/// Where `program load` looks for `spec`: a path (anything with a
/// directory part, or absolute; `\` counts as a separator on every
/// platform) as given, through [`crate::platform::input_path`]; a base
/// name only in the directories of `RPFC_PLUGIN_PATH` and the
/// executable's directory, as the names of
/// [`crate::platform::plugin_file_names`] (`NAME`, the platform's
/// `libNAME.so`/`libNAME.dylib`/`NAME.dll`, then the other spellings) —
/// never the current directory implicitly.
pub fn resolve(spec: &str) -> Result<PathBuf, LoadError> {
    if crate::platform::has_dir_part(spec) {
        let p = crate::platform::input_path(spec);
        if p.is_file() {
            return Ok(p);
        }
        if p.is_dir() {
            return Err(LoadError::Directory(spec.to_string()));
        }
        return Err(LoadError::NoFile(spec.to_string()));
    }
    let mut dirs: Vec<PathBuf> = std::env::var_os("RPFC_PLUGIN_PATH")
        .map(|v| {
            std::env::split_paths(&v)
                .filter(|d| !d.as_os_str().is_empty())
                .collect()
        })
        .unwrap_or_default();
    if let Some(d) = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        dirs.push(d);
    }
    let names = crate::platform::plugin_file_names(spec);
    for d in &dirs {
        for n in &names {
            let c = d.join(n);
            if c.is_file() {
                return Ok(c);
            }
        }
    }
    let where_ = dirs
        .iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    Err(LoadError::NotFound {
        spec: spec.to_string(),
        dirs: where_,
    })
}

/// Loads a plugin library and checks its descriptor; the models are not yet
/// registered. `reg` is the registry the names must not clash with.
pub fn load(path: &Path, reg: &Registry) -> Result<(PluginInfo, Vec<PluginModel>), LoadError> {
    let shown = path.display().to_string();
    if !path.is_file() {
        return Err(LoadError::NoFile(shown));
    }
    let abs = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    // SAFETY: loading runs the library's initialisers; that is what loading
    // a plugin means (the user asked for this file).
    let lib = unsafe { Library::new(&abs) }.map_err(|e| LoadError::NotLibrary {
        file: shown.clone(),
        reason: e.to_string(),
    })?;
    let d = descriptor(&lib, &shown)?;
    // SAFETY: the name is NULL or a NUL-terminated string of the descriptor.
    let pname = unsafe { text(d.name, "plugin name") }
        .map_err(|reason| LoadError::Malformed {
            who: format!("'{shown}'"),
            reason,
        })?
        .unwrap_or_else(|| {
            abs.file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default()
        });
    let who = format!("'{shown}' (plugin {pname})");
    let parsed = read_models(&d, reg, &who)?;
    let insts = create_instances(&parsed, &who)?;
    let path_s: &'static str = leak(abs.display().to_string());
    let models = assemble(Arc::new(lib), leak(pname.clone()), path_s, parsed, insts);
    let info = PluginInfo {
        name: pname,
        path: path_s.to_string(),
        models: models
            .iter()
            .map(|m| (m.name.to_string(), m.slots))
            .collect(),
    };
    Ok((info, models))
}

/// The plugin descriptor of a loaded library: its entry symbol called,
/// version, size and dimension checked.
fn descriptor(lib: &Library, shown: &str) -> Result<abi::PluginDesc, LoadError> {
    let malformed = |reason: String| LoadError::Malformed {
        who: format!("'{shown}'"),
        reason,
    };
    // SAFETY: the symbol is the ABI's entry function.
    let entry: abi::EntryFn = unsafe {
        *lib.get::<abi::EntryFn>(abi::ENTRY_SYMBOL)
            .map_err(|_| LoadError::NoEntry(shown.to_string()))?
    };
    // SAFETY: calling the entry function of the plugin.
    let dp = unsafe { entry() };
    if dp.is_null() {
        return Err(malformed("the entry function returned NULL".into()));
    }
    // Read the version and size first: a plugin of another version may
    // have a shorter descriptor.
    // SAFETY: every version starts with these two u32 fields.
    let (version, size) = unsafe { (*(dp as *const u32), *(dp as *const u32).add(1)) };
    if version != abi::ABI_VERSION {
        return Err(LoadError::Version {
            file: shown.to_string(),
            version,
        });
    }
    if (size as usize) < std::mem::size_of::<abi::PluginDesc>() {
        return Err(malformed(format!(
            "struct_size {size}, expected at least {}",
            std::mem::size_of::<abi::PluginDesc>()
        )));
    }
    // SAFETY: the descriptor is at least as large as ours.
    let d: abi::PluginDesc = unsafe { *dp };
    if d.dim != abi::DIM {
        return Err(LoadError::Dimension {
            file: shown.to_string(),
            dim: d.dim,
        });
    }
    Ok(d)
}

/// Reads and checks every model descriptor of `d`: counts and sizes, each
/// model's tables, names new to `reg` and unique in the plugin. `who`
/// names the file and plugin in messages.
fn read_models(
    d: &abi::PluginDesc,
    reg: &Registry,
    who: &str,
) -> Result<Vec<(abi::ModelDesc, Parsed)>, LoadError> {
    let bad = |reason: String| LoadError::Malformed {
        who: who.to_string(),
        reason,
    };
    if d.n_models == 0 || d.models.is_null() {
        return Err(bad("no models".into()));
    }
    if d.n_models > 1024 {
        return Err(bad(format!("{} models", d.n_models)));
    }
    if (d.model_size as usize) < MODEL_SIZE_V1_0 {
        return Err(bad(format!(
            "model_size {}, expected at least {MODEL_SIZE_V1_0}",
            d.model_size
        )));
    }
    let mut out: Vec<(abi::ModelDesc, Parsed)> = Vec::new();
    for i in 0..d.n_models as usize {
        // SAFETY: models has n_models entries of model_size bytes; fields
        // beyond the plugin's struct_size stay zero (None).
        let m = unsafe {
            read_model(
                (d.models as *const u8).add(i * d.model_size as usize),
                d.model_size as usize,
            )
        }
        .map_err(|e| bad(format!("model #{}: {e}", i + 1)))?;
        // SAFETY: the descriptor's pointers are valid for its counts.
        let parsed =
            unsafe { parse_model(&m) }.map_err(|e| bad(format!("model #{}: {e}", i + 1)))?;
        if let Some(id) = reg.find(&parsed.name) {
            return Err(LoadError::NameTaken {
                who: who.to_string(),
                name: parsed.name,
                by: reg.get(id).defined_by(),
            });
        }
        if out
            .iter()
            .any(|(_, p)| p.name.eq_ignore_ascii_case(&parsed.name))
        {
            return Err(LoadError::Twice {
                who: who.to_string(),
                name: parsed.name,
            });
        }
        out.push((m, parsed));
    }
    Ok(out)
}

/// One instance per model from its `create` (NULL when it has none); if a
/// `create` fails, the instances made so far are destroyed.
fn create_instances(
    models: &[(abi::ModelDesc, Parsed)],
    who: &str,
) -> Result<Vec<*mut c_void>, LoadError> {
    let mut insts: Vec<*mut c_void> = Vec::new();
    for (m, p) in models {
        let Some(create) = m.create else {
            insts.push(std::ptr::null_mut());
            continue;
        };
        // SAFETY: create is the plugin's constructor.
        let i = unsafe { create() };
        if i.is_null() {
            for ((mm, _), &ik) in models.iter().zip(&insts) {
                if let (Some(destroy), false) = (mm.destroy, ik.is_null()) {
                    // SAFETY: ik came from this model's create.
                    unsafe { destroy(ik) };
                }
            }
            return Err(LoadError::CreateFailed {
                who: who.to_string(),
                name: p.name.clone(),
            });
        }
        insts.push(i);
    }
    Ok(insts)
}

fn leak_all(v: Vec<String>) -> &'static [&'static str] {
    Box::leak(
        v.into_iter()
            .map(leak)
            .collect::<Vec<_>>()
            .into_boxed_slice(),
    )
}

/// The host's models of a plugin, each keeping the library alive.
fn assemble(
    lib: Arc<Library>,
    plugin: &'static str,
    path: &'static str,
    parsed: Vec<(abi::ModelDesc, Parsed)>,
    insts: Vec<*mut c_void>,
) -> Vec<PluginModel> {
    parsed
        .into_iter()
        .zip(insts)
        .map(|((m, p), inst)| PluginModel {
            owned: Arc::new(Owned {
                inst: Inst(inst),
                destroy: m.destroy,
                _lib: lib.clone(),
            }),
            d: m,
            plugin,
            path,
            name: leak(p.name),
            help: leak(p.help),
            props: Box::leak(p.props.into_boxed_slice()),
            methods: Box::leak(p.methods.into_boxed_slice()),
            energies: leak_all(p.energies),
            events: leak_all(p.events),
            force_parts: leak_all(p.force_parts),
            slots: m.n_slots as usize,
        })
        .collect()
}

/// Copies a model descriptor of `struct_size` bytes (at least the first v1
/// layout) into a zeroed host descriptor.
///
/// # Safety
/// `p` points to a model descriptor of the plugin.
unsafe fn read_model(p: *const u8, stride: usize) -> Result<abi::ModelDesc, String> {
    let size = (*(p as *const u32) as usize).min(stride);
    if size < MODEL_SIZE_V1_0 {
        return Err(format!(
            "struct_size {size}, expected at least {MODEL_SIZE_V1_0}"
        ));
    }
    let mut m = std::mem::MaybeUninit::<abi::ModelDesc>::zeroed();
    let n = size.min(std::mem::size_of::<abi::ModelDesc>());
    std::ptr::copy_nonoverlapping(p, m.as_mut_ptr() as *mut u8, n);
    // SAFETY: every field is plain data or an Option of a function pointer,
    // for which all-zero is None.
    Ok(m.assume_init())
}

/// One property descriptor as a host [`PropDef`] (strings copied and kept
/// for the program's life, as the model that uses them is).
///
/// # Safety
/// The string pointers of `p` are NULL or NUL-terminated.
pub unsafe fn prop_def(p: &abi::PropDesc) -> Result<PropDef, String> {
    let pn = text(p.name, "property name")?.ok_or("a property has no name")?;
    if !is_name(&pn) {
        return Err(format!("property name '{pn}' is not a word"));
    }
    let kind = match p.kind {
        abi::kind::REAL => PropKind::Real,
        abi::kind::INTEGER => PropKind::Integer,
        abi::kind::BOOLEAN => PropKind::Boolean,
        abi::kind::VECTOR => PropKind::Vector,
        abi::kind::LIST if (1..=64).contains(&p.list_max) => PropKind::List(p.list_max as usize),
        k => {
            return Err(format!(
                "property {pn} has kind {k} (list_max {})",
                p.list_max
            ))
        }
    };
    if p.inherit != abi::inherit::NONE && p.kind != abi::kind::REAL {
        return Err(format!("property {pn} is inheritable but not real"));
    }
    let inherit = match p.inherit {
        abi::inherit::NONE => None,
        abi::inherit::SERIES => Some(InheritRule::Series),
        abi::inherit::MIN => Some(InheritRule::Min),
        r => return Err(format!("property {pn} has inheritance rule {r}")),
    };
    Ok(PropDef {
        name: leak(pn),
        alias: text(p.alias, "alias")?.map(leak).unwrap_or(""),
        kind,
        default: p.default_value,
        read_only: p.read_only != 0,
        inherit,
        offset: p.offset as usize,
        min: (p.flags & abi::PROP_HAS_MIN != 0).then_some(p.min),
        max: (p.flags & abi::PROP_HAS_MAX != 0).then_some(p.max),
        help: text(p.help, "help")?.map(leak).unwrap_or(""),
    })
}

/// A model descriptor turned into host types.
struct Parsed {
    name: String,
    help: String,
    props: Vec<PropDef>,
    methods: Vec<MethodDef>,
    energies: Vec<String>,
    events: Vec<String>,
    force_parts: Vec<String>,
}

/// Checks and copies one model descriptor.
///
/// # Safety
/// `m` comes from a plugin's descriptor (pointers valid for its counts).
unsafe fn parse_model(m: &abi::ModelDesc) -> Result<Parsed, String> {
    let name = text(m.name, "name")?.ok_or("the model name is NULL")?;
    if !is_name(&name) {
        return Err(format!(
            "model name '{name}' is not a word (letters, digits, _ and -)"
        ));
    }
    let help = text(m.help, "help")?.unwrap_or_else(|| format!("{name}: (no help given)"));
    let need = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            Err(format!(
                "model {name}: the required entry point {what} is NULL"
            ))
        }
    };
    need(m.activity_distance.is_some(), "activity_distance")?;
    need(m.force_displacement.is_some(), "force_displacement")?;
    need(m.stiffness.is_some(), "stiffness")?;
    if m.n_slots > 4096 {
        return Err(format!("model {name}: {} slots (at most 4096)", m.n_slots));
    }
    if m.n_props > 64 {
        return Err(format!(
            "model {name}: {} properties (at most 64)",
            m.n_props
        ));
    }
    if m.n_props > 0 && m.props.is_null() {
        return Err(format!(
            "model {name}: {} properties announced but the table is NULL",
            m.n_props
        ));
    }
    let mut props = Vec::new();
    for i in 0..m.n_props as usize {
        let def = prop_def(&*m.props.add(i)).map_err(|e| format!("model {name}: {e}"))?;
        let pn = def.name;
        if def.offset + def.width() > m.n_slots as usize {
            return Err(format!(
                "model {name}: property {pn} (slots {}..{}) lies outside the {} slots of a row",
                def.offset,
                def.offset + def.width(),
                m.n_slots
            ));
        }
        if props
            .iter()
            .any(|q: &PropDef| q.name.eq_ignore_ascii_case(pn))
        {
            return Err(format!("model {name}: property {pn} appears twice"));
        }
        props.push(def);
    }
    if m.n_methods > 0 && (m.methods.is_null() || (m.method.is_none() && m.method_gap.is_none())) {
        return Err(format!(
            "model {name}: methods announced without a table or a method entry point"
        ));
    }
    let mut methods = Vec::new();
    for i in 0..m.n_methods as usize {
        let md = *m.methods.add(i);
        let mn = text(md.name, "method name")?
            .ok_or_else(|| format!("model {name}: method #{} has no name", i + 1))?;
        let args = texts(md.args, md.n_args, "method arguments")?;
        methods.push(MethodDef {
            name: leak(mn),
            args: Box::leak(
                args.into_iter()
                    .map(leak)
                    .collect::<Vec<_>>()
                    .into_boxed_slice(),
            ),
            help: text(md.help, "help")?.map(leak).unwrap_or(""),
        });
    }
    let energies = texts(m.energies, m.n_energies, "energy names")?;
    if !energies.is_empty() && m.energy.is_none() {
        return Err(format!(
            "model {name}: energies announced without an energy entry point"
        ));
    }
    let force_parts = texts(m.force_parts, m.n_force_parts, "force part names")?;
    if !force_parts.is_empty() && m.force_part.is_none() {
        return Err(format!(
            "model {name}: force parts announced without a force_part entry point"
        ));
    }
    let custom = texts(m.events, m.n_events, "event names")?;
    if custom.len() > 24 {
        return Err(format!(
            "model {name}: {} events (at most 24)",
            custom.len()
        ));
    }
    let mut events = vec!["contact_activated".to_string(), "slip_change".to_string()];
    events.extend(custom);
    Ok(Parsed {
        name,
        help,
        props,
        methods,
        energies,
        events,
        force_parts,
    })
}
