//! Contact-model plugins (DESIGN §6): finding a library, checking its
//! descriptor, and [`PluginModel`], which makes each model of a plugin a
//! [`ContactModel`] the host uses exactly like a built-in one (CMAT,
//! `contact property`, `c.prop()`, save/restore, parallel cycling).
//!
//! The ABI is the `rpfc-plugin` crate (`plugins/api`). Properties and state
//! live in the host's slot rows; the host stores property values itself
//! (kind and range checks, lists, inheritance) and lets the plugin update
//! derived slots through `prop_changed`. Libraries are never unloaded
//! while the program runs (a model keeps its library alive), as unloading
//! is unsound on several platforms.
//!
//! To support a later ABI version, read its descriptor in [`load`] (the
//! `struct_size` fields say which fields a plugin has) and keep version 1.

use crate::contact_models::{
    self, ContactModel, EndGeometry, FdInput, FdOutput, InheritRule, MethodDef, PropDef, PropKind,
    PropValue, Registry, Stiffness,
};
use libloading::Library;
use rpfc_plugin as abi;
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A plugin as recorded in the model and in save files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PluginInfo {
    /// The plugin's own name.
    pub name: String,
    /// The file it was loaded from (absolute).
    pub path: String,
    /// Its models with their slot counts.
    pub models: Vec<(String, usize)>,
}

/// Message buffer size for plugin errors.
const MSG: usize = 512;

/// Size of the first version-1 model descriptor (before `warning` was
/// appended); shorter descriptors are malformed, longer ones are read up to
/// the fields this host knows.
const MODEL_SIZE_V1_0: usize = 192;

/// The instance pointer; plugins promise the threading contract of the ABI.
#[derive(Clone, Copy)]
struct Inst(*mut c_void);
// SAFETY: the ABI's threading contract: the instance is read-only while
// cycling and force_displacement may run concurrently on different contacts.
unsafe impl Send for Inst {}
unsafe impl Sync for Inst {}

/// Frees the instance when the last model handle goes.
struct Owned {
    inst: Inst,
    destroy: Option<abi::DestroyFn>,
    _lib: Arc<Library>,
}
impl Drop for Owned {
    fn drop(&mut self) {
        if let Some(d) = self.destroy {
            // SAFETY: the instance came from this library's create.
            unsafe { d(self.inst.0) };
        }
    }
}

/// One model of a loaded plugin.
pub struct PluginModel {
    owned: Arc<Owned>,
    d: abi::ModelDesc,
    /// Plugin name.
    pub plugin: &'static str,
    /// Library path.
    pub path: &'static str,
    name: &'static str,
    help: &'static str,
    props: &'static [PropDef],
    methods: &'static [MethodDef],
    energies: &'static [&'static str],
    events: &'static [&'static str],
    force_parts: &'static [&'static str],
    slots: usize,
}

impl std::fmt::Debug for PluginModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "plugin model {} ({})", self.name, self.path)
    }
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
/// directory part, or absolute) as given; a base name only in the
/// directories of `RPFC_PLUGIN_PATH` and the executable's directory, as
/// `NAME`, `libNAME.so`, `NAME.so`, `libNAME.dylib`, `NAME.dll` — never
/// the current directory implicitly.
pub fn resolve(spec: &str) -> Result<PathBuf, String> {
    let p = Path::new(spec);
    if p.is_absolute() || p.components().count() > 1 {
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        if p.is_dir() {
            return Err(format!("'{spec}' is a directory, not a plugin library"));
        }
        return Err(format!("file '{spec}' does not exist"));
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
    let names = [
        spec.to_string(),
        format!("lib{spec}.so"),
        format!("{spec}.so"),
        format!("lib{spec}.dylib"),
        format!("{spec}.dll"),
    ];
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
    Err(format!(
        "no plugin '{spec}' in the RPFC_PLUGIN_PATH directories or the executable's directory ({where_}); give a path (e.g. './{spec}') to load a file from elsewhere"
    ))
}

/// Loads a plugin library and checks its descriptor; the models are not yet
/// registered. `reg` is the registry the names must not clash with.
pub fn load(path: &Path, reg: &Registry) -> Result<(PluginInfo, Vec<PluginModel>), String> {
    let shown = path.display().to_string();
    if !path.is_file() {
        return Err(format!("file '{shown}' does not exist"));
    }
    let abs = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    // SAFETY: loading runs the library's initialisers; that is what loading
    // a plugin means (the user asked for this file).
    let lib = unsafe { Library::new(&abs) }
        .map_err(|e| format!("'{shown}' is not a loadable library ({e})"))?;
    // SAFETY: the symbol is the ABI's entry function.
    let entry: abi::EntryFn = unsafe {
        *lib.get::<abi::EntryFn>(abi::ENTRY_SYMBOL).map_err(|_| {
            format!(
                "'{shown}' has no entry symbol rpfc_contact_plugin_v1: it is not an rpfc contact-model plugin of ABI version {}",
                abi::ABI_VERSION
            )
        })?
    };
    // SAFETY: calling the entry function of the plugin.
    let dp = unsafe { entry() };
    if dp.is_null() {
        return Err(format!(
            "'{shown}': malformed descriptor (the entry function returned NULL)"
        ));
    }
    // Read the version and size first: a plugin of another version may
    // have a shorter descriptor.
    // SAFETY: every version starts with these two u32 fields.
    let (version, size) = unsafe { (*(dp as *const u32), *(dp as *const u32).add(1)) };
    if version != abi::ABI_VERSION {
        return Err(format!(
            "'{shown}' was built for plugin ABI version {version}; this rpfc supports version {}",
            abi::ABI_VERSION
        ));
    }
    if (size as usize) < std::mem::size_of::<abi::PluginDesc>() {
        return Err(format!(
            "'{shown}': malformed descriptor (struct_size {size}, expected at least {})",
            std::mem::size_of::<abi::PluginDesc>()
        ));
    }
    // SAFETY: the descriptor is at least as large as ours.
    let d: abi::PluginDesc = unsafe { *dp };
    if d.dim != abi::DIM {
        return Err(format!(
            "'{shown}' was built for dimension {}; rpfc is 2D (a plugin must be built for dimension {})",
            d.dim,
            abi::DIM
        ));
    }
    let pname = unsafe { text(d.name, "plugin name") }
        .map_err(|e| format!("'{shown}': malformed descriptor ({e})"))?
        .unwrap_or_else(|| {
            abs.file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default()
        });
    let bad = |e: String| format!("'{shown}' (plugin {pname}): malformed descriptor ({e})");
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
    let lib = Arc::new(lib);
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
        let parsed =
            unsafe { parse_model(&m) }.map_err(|e| bad(format!("model #{}: {e}", i + 1)))?;
        if let Some(id) = reg.find(&parsed.name) {
            let by = match reg.get(id) {
                contact_models::Model::Plugin(p) => format!("by plugin {} ({})", p.plugin, p.path),
                _ => "as a built-in model".to_string(),
            };
            return Err(format!(
                "'{shown}' (plugin {pname}): model name '{}' is already defined {by}",
                parsed.name
            ));
        }
        if out
            .iter()
            .any(|(_, p)| p.name.eq_ignore_ascii_case(&parsed.name))
        {
            return Err(format!(
                "'{shown}' (plugin {pname}): model name '{}' appears twice in the plugin",
                parsed.name
            ));
        }
        out.push((m, parsed));
    }
    let mut insts = Vec::new();
    for (m, p) in &out {
        let inst = match m.create {
            // SAFETY: create is the plugin's constructor.
            Some(c) => {
                let i = unsafe { c() };
                if i.is_null() {
                    // Free what the others made before refusing.
                    for (k, (mm, _)) in out.iter().enumerate().take(insts.len()) {
                        if let (Some(d), Some(&ik)) = (mm.destroy, insts.get(k)) {
                            let ik: *mut c_void = ik;
                            if !ik.is_null() {
                                unsafe { d(ik) };
                            }
                        }
                    }
                    return Err(format!(
                        "'{shown}' (plugin {pname}): creating model {} failed (create returned NULL)",
                        p.name
                    ));
                }
                i
            }
            None => std::ptr::null_mut(),
        };
        insts.push(inst);
    }
    let plugin: &'static str = leak(pname.clone());
    let path_s: &'static str = leak(abs.display().to_string());
    let mut models = Vec::new();
    for ((m, p), inst) in out.into_iter().zip(insts) {
        models.push(PluginModel {
            owned: Arc::new(Owned {
                inst: Inst(inst),
                destroy: m.destroy,
                _lib: lib.clone(),
            }),
            d: m,
            plugin,
            path: path_s,
            name: leak(p.name),
            help: leak(p.help),
            props: Box::leak(p.props.into_boxed_slice()),
            methods: Box::leak(p.methods.into_boxed_slice()),
            energies: Box::leak(
                p.energies
                    .into_iter()
                    .map(leak)
                    .collect::<Vec<_>>()
                    .into_boxed_slice(),
            ),
            events: Box::leak(
                p.events
                    .into_iter()
                    .map(leak)
                    .collect::<Vec<_>>()
                    .into_boxed_slice(),
            ),
            force_parts: Box::leak(
                p.force_parts
                    .into_iter()
                    .map(leak)
                    .collect::<Vec<_>>()
                    .into_boxed_slice(),
            ),
            slots: m.n_slots as usize,
        });
    }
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
    if m.n_methods > 0 && (m.methods.is_null() || m.method.is_none()) {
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

fn msg_text(buf: &mut [c_char]) -> String {
    // A plugin may fill the buffer without a terminator.
    if let Some(last) = buf.last_mut() {
        *last = 0;
    }
    // SAFETY: the buffer is NUL-terminated now.
    let s = unsafe { CStr::from_ptr(buf.as_ptr()) };
    let s = s.to_string_lossy().to_string();
    if s.is_empty() {
        "no message".to_string()
    } else {
        s
    }
}

/// A failed plugin force–displacement call.
#[derive(Clone, Debug)]
pub struct FdError {
    /// Index of the failing contact in the batch.
    pub index: usize,
    /// What happened.
    pub message: String,
}

impl PluginModel {
    /// The model name.
    pub fn model_name(&self) -> &'static str {
        self.name
    }
    /// Custom event names (bit `CUSTOM0 << k`).
    pub fn custom_events(&self) -> &'static [&'static str] {
        &self.events[2..]
    }
    /// Named force parts.
    pub fn force_parts(&self) -> &'static [&'static str] {
        self.force_parts
    }
    /// Force part `idx` of a row: (fn, fs).
    pub fn force_part(&self, s: &[f64], idx: usize) -> Option<(f64, f64)> {
        let f = self.d.force_part?;
        let mut v = [0.0; 2];
        // SAFETY: ABI call with a row of n_slots values.
        let r = unsafe { f(self.owned.inst.0, s.as_ptr(), idx as u32, v.as_mut_ptr()) };
        (r == abi::OK).then_some((v[0], v[1]))
    }
    /// The batched law; a failure names the contact by its batch index.
    pub fn batch(&self, ins: &[abi::FdIn], outs: &mut [abi::FdOut]) -> Result<(), FdError> {
        let f = self.d.force_displacement.expect("checked at load");
        let mut msg = [0 as c_char; MSG];
        outs.iter_mut().for_each(|o| *o = abi::FdOut::default());
        // SAFETY: ABI call; rows of the inputs are valid and disjoint.
        let r = unsafe {
            f(
                self.owned.inst.0,
                ins.len() as u32,
                ins.as_ptr(),
                outs.as_mut_ptr(),
                msg.as_mut_ptr(),
                MSG as u32,
            )
        };
        let first_bad = outs.iter().position(|o| o.error != abi::OK);
        if r != abi::OK || first_bad.is_some() {
            let code = if r != abi::OK {
                r
            } else {
                outs[first_bad.unwrap_or(0)].error
            };
            let what = match code {
                abi::ERR_PANIC => "panicked",
                abi::ERR_VALUE => "refused a value",
                _ => "failed",
            };
            return Err(FdError {
                index: first_bad.unwrap_or(0),
                message: format!("{what} (error {code}): {}", msg_text(&mut msg)),
            });
        }
        for (i, o) in outs.iter().enumerate() {
            if !(o.fn_.is_finite() && o.fs.is_finite() && o.moment.is_finite()) {
                return Err(FdError {
                    index: i,
                    message: format!(
                        "returned a non-finite force (fn {}, fs {}, moment {})",
                        o.fn_, o.fs, o.moment
                    ),
                });
            }
        }
        Ok(())
    }

    fn call_check(&self, f: Option<abi::CheckFn>, s: &[f64]) -> Result<(), String> {
        let Some(f) = f else { return Ok(()) };
        let mut msg = [0 as c_char; MSG];
        // SAFETY: ABI call with a row of n_slots values.
        let r = unsafe { f(self.owned.inst.0, s.as_ptr(), msg.as_mut_ptr(), MSG as u32) };
        if r == abi::OK {
            Ok(())
        } else {
            Err(msg_text(&mut msg))
        }
    }
}

impl ContactModel for PluginModel {
    fn name(&self) -> &'static str {
        self.name
    }
    fn props(&self) -> &'static [PropDef] {
        self.props
    }
    fn slots(&self) -> usize {
        self.slots
    }
    fn methods(&self) -> &'static [MethodDef] {
        self.methods
    }
    fn energies(&self) -> &'static [&'static str] {
        self.energies
    }
    fn events(&self) -> &'static [&'static str] {
        self.events
    }
    fn help(&self) -> &'static str {
        self.help
    }
    fn init(&self, s: &mut [f64]) {
        s.iter_mut().for_each(|v| *v = 0.0);
        for p in self.props {
            match p.kind {
                PropKind::List(_) => s[p.offset] = 0.0,
                _ => {
                    for k in 0..p.width() {
                        s[p.offset + k] = p.default;
                    }
                }
            }
        }
        // Let the plugin derive what depends on the defaults.
        if let Some(f) = self.d.prop_changed {
            let mut msg = [0 as c_char; MSG];
            for i in 0..self.props.len() {
                // SAFETY: ABI call with a row of n_slots values.
                unsafe {
                    f(
                        self.owned.inst.0,
                        s.as_mut_ptr(),
                        i as u32,
                        msg.as_mut_ptr(),
                        MSG as u32,
                    )
                };
            }
        }
    }
    fn set_prop(&self, s: &mut [f64], idx: usize, v: &PropValue) -> Result<(), String> {
        contact_models::set_prop_generic(self.props, s, idx, v)?;
        if let Some(f) = self.d.prop_changed {
            let mut msg = [0 as c_char; MSG];
            // SAFETY: ABI call with a row of n_slots values.
            let r = unsafe {
                f(
                    self.owned.inst.0,
                    s.as_mut_ptr(),
                    idx as u32,
                    msg.as_mut_ptr(),
                    MSG as u32,
                )
            };
            if r != abi::OK {
                return Err(format!(
                    "{} refused: {}",
                    self.props[idx].name,
                    msg_text(&mut msg)
                ));
            }
        }
        Ok(())
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        let f = self.d.method.ok_or("this model has no methods")?;
        let vals: Vec<f64> = args.iter().map(|a| a.unwrap_or(0.0)).collect();
        let given: Vec<u8> = args.iter().map(|a| a.is_some() as u8).collect();
        let mut set = 0u64;
        let mut msg = [0 as c_char; MSG];
        // SAFETY: ABI call; argument arrays match the method's argument count.
        let r = unsafe {
            f(
                self.owned.inst.0,
                s.as_mut_ptr(),
                idx as u32,
                vals.as_ptr(),
                given.as_ptr(),
                geom.r1,
                geom.r2,
                &mut set,
                msg.as_mut_ptr(),
                MSG as u32,
            )
        };
        if r == abi::OK {
            Ok(set)
        } else {
            Err(msg_text(&mut msg))
        }
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        let f = self.d.activity_distance.expect("checked at load");
        // SAFETY: ABI call with a row of n_slots values.
        let d = unsafe { f(self.owned.inst.0, s.as_ptr()) };
        if d.is_nan() {
            f64::NEG_INFINITY
        } else {
            d
        }
    }
    fn creation_distance(&self, s: &[f64], r1: f64, r2: f64) -> f64 {
        let Some(f) = self.d.creation_distance else {
            return self.activity_distance(s);
        };
        // SAFETY: ABI call with a row of n_slots values.
        let d = unsafe { f(self.owned.inst.0, s.as_ptr(), r1, r2) };
        if d.is_nan() {
            f64::NEG_INFINITY
        } else {
            d
        }
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        // Single-contact path (the cycle batches instead); errors become NaN,
        // which the host's blow-up guard reports.
        let i = abi::FdIn {
            slots: s.as_mut_ptr(),
            gap: inp.gap,
            dn: inp.dn,
            ds: inp.ds,
            dtheta: inp.dtheta,
            dt: inp.dt,
            r1: inp.geom.r1,
            r2: inp.geom.r2,
            m_eff: inp.m_eff,
            was_active: (!inp.activated) as u32,
            can_fail: inp.can_fail as u32,
            track_energy: inp.track_energy as u32,
            ..Default::default()
        };
        let mut o = [abi::FdOut::default()];
        match self.batch(&[i], &mut o) {
            Ok(()) => {
                out.fn_ = o[0].fn_;
                out.fs = o[0].fs;
                out.moment = o[0].moment;
                out.events = (o[0].events & 0x3) as u8;
            }
            Err(_) => {
                out.fn_ = f64::NAN;
                out.fs = f64::NAN;
            }
        }
    }
    fn deactivate(&self, s: &mut [f64]) {
        if let Some(f) = self.d.deactivate {
            // SAFETY: ABI call with a row of n_slots values.
            unsafe { f(self.owned.inst.0, s.as_mut_ptr()) };
        }
    }
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        let f = self.d.stiffness.expect("checked at load");
        let mut k = [0.0; 3];
        // SAFETY: ABI call with a row of n_slots values.
        unsafe { f(self.owned.inst.0, s.as_ptr(), dt, k.as_mut_ptr()) };
        // NaN stays NaN (the timestep refuses it); negative means none.
        let ok = |x: f64| if x.is_nan() || x > 0.0 { x } else { 0.0 };
        Stiffness {
            kn: ok(k[0]),
            ks: ok(k[1]),
            kr: ok(k[2]),
        }
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match self.d.energy {
            // SAFETY: ABI call with a row of n_slots values.
            Some(f) => unsafe { f(self.owned.inst.0, s.as_ptr(), idx as u32) },
            None => 0.0,
        }
    }
    fn validate(&self, s: &[f64]) -> Result<(), String> {
        self.call_check(self.d.validate, s)
    }
    fn warning(&self, s: &[f64], dt: f64) -> Option<String> {
        let f = self.d.warning?;
        let mut msg = [0 as c_char; MSG];
        // SAFETY: ABI call with a row of n_slots values.
        let r = unsafe {
            f(
                self.owned.inst.0,
                s.as_ptr(),
                dt,
                msg.as_mut_ptr(),
                MSG as u32,
            )
        };
        (r != 0).then(|| {
            format!(
                "{} (plugin {}): {}",
                self.name,
                self.plugin,
                msg_text(&mut msg)
            )
        })
    }
    fn check(&self, s: &[f64]) -> Result<(), String> {
        self.call_check(self.d.check, s)
    }
}

impl PluginModel {
    /// The largest step a contact allows (∞: none).
    pub fn timestep_limit(&self, s: &[f64]) -> f64 {
        match self.d.timestep_limit {
            Some(f) => {
                // SAFETY: ABI call with a row of n_slots values.
                let t = unsafe { f(self.owned.inst.0, s.as_ptr()) };
                if t > 0.0 {
                    t
                } else {
                    f64::INFINITY
                }
            }
            None => f64::INFINITY,
        }
    }
    /// Whether the plugin gives a timestep limit.
    pub fn has_timestep_limit(&self) -> bool {
        self.d.timestep_limit.is_some()
    }
}
