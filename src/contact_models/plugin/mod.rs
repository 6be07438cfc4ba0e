//! Contact-model plugins (DESIGN §6): [`PluginModel`] makes each model of a
//! loaded library a [`ContactModel`] the host uses exactly like a built-in
//! one (CMAT, `contact property`, `c.prop()`, save/restore, parallel
//! cycling); finding and checking a library is [`load()`].
//!
//! The ABI is the `rpfc-plugin` crate (`plugins/api`). Properties and state
//! live in the host's slot rows; the host stores property values itself
//! (kind and range checks, lists, inheritance) and lets the plugin update
//! derived slots through `prop_changed`. Libraries are never unloaded
//! while the program runs (a model keeps its library alive), as unloading
//! is unsound on several platforms.
//!
//! A capability a later ABI version adds is an optional entry point of the
//! model descriptor (read in [`load()`]) answered through the matching
//! [`ContactModel`] method here.

pub mod load;

pub use load::{load, prop_def, resolve, LoadError};

use crate::contact_models::{
    self, BatchError, BatchIn, BatchLaw, BatchOut, ContactModel, EndGeometry, FdInput, FdOutput,
    MethodDef, PropDef, PropKind, PropValue, Stiffness,
};
use libloading::Library;
use rpfc_plugin as abi;
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_void, CStr};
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

impl PluginModel {
    /// The model name.
    pub fn model_name(&self) -> &'static str {
        self.name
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

impl BatchLaw for PluginModel {
    /// One call of the plugin's batched law; a failure names the contact by
    /// its batch index.
    fn forces(&self, ins: &[BatchIn], outs: &mut [BatchOut]) -> Result<(), BatchError> {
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
            return Err(BatchError {
                index: first_bad.unwrap_or(0),
                message: format!("{what} (error {code}): {}", msg_text(&mut msg)),
            });
        }
        for (i, o) in outs.iter().enumerate() {
            if !(o.fn_.is_finite() && o.fs.is_finite() && o.moment.is_finite()) {
                return Err(BatchError {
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
    fn custom_events(&self) -> &'static [&'static str] {
        &self.events[2..]
    }
    fn force_parts(&self) -> &'static [&'static str] {
        self.force_parts
    }
    fn force_part(
        &self,
        s: &[f64],
        _c: &crate::contact_models::PartInput,
        idx: usize,
    ) -> Option<[f64; 3]> {
        let f = self.d.force_part?;
        let mut v = [0.0; 2];
        // SAFETY: ABI call with a row of n_slots values.
        let r = unsafe { f(self.owned.inst.0, s.as_ptr(), idx as u32, v.as_mut_ptr()) };
        (r == abi::OK).then_some([v[0], v[1], 0.0])
    }
    fn limits_timestep(&self) -> bool {
        self.d.timestep_limit.is_some()
    }
    fn timestep_limit(&self, s: &[f64]) -> f64 {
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
    fn may_fail(&self) -> bool {
        true
    }
    fn batch_law(&self) -> Option<&dyn BatchLaw> {
        Some(self)
    }
    fn origin(&self) -> String {
        format!(
            "model {} of plugin {} ({})",
            self.name, self.plugin, self.path
        )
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
        let vals: Vec<f64> = args.iter().map(|a| a.unwrap_or(0.0)).collect();
        let given: Vec<u8> = args.iter().map(|a| a.is_some() as u8).collect();
        let mut set = 0u64;
        let mut msg = [0 as c_char; MSG];
        let inst = self.owned.inst.0;
        let (a, g, m) = (vals.as_ptr(), given.as_ptr(), msg.as_mut_ptr());
        // SAFETY: ABI calls; argument arrays match the method's argument
        // count. The gap's entry point where the plugin has one.
        let r = unsafe {
            match (self.d.method_gap, self.d.method) {
                (Some(f), _) => f(
                    inst,
                    s.as_mut_ptr(),
                    idx as u32,
                    a,
                    g,
                    geom.r1,
                    geom.r2,
                    geom.gap,
                    &mut set,
                    m,
                    MSG as u32,
                ),
                (None, Some(f)) => f(
                    inst,
                    s.as_mut_ptr(),
                    idx as u32,
                    a,
                    g,
                    geom.r1,
                    geom.r2,
                    &mut set,
                    m,
                    MSG as u32,
                ),
                (None, None) => return Err("this model has no methods".into()),
            }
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
    fn validates_contacts(&self) -> bool {
        self.d.validate_contact.is_some()
    }
    fn validate_contacts(&self, ins: &[abi::FdIn]) -> Result<(), String> {
        let Some(f) = self.d.validate_contact else {
            return Ok(());
        };
        let mut msg = [0 as c_char; MSG];
        // SAFETY: ABI call; the rows of the inputs are valid and disjoint.
        let r = unsafe {
            f(
                self.owned.inst.0,
                ins.len() as u32,
                ins.as_ptr(),
                msg.as_mut_ptr(),
                MSG as u32,
            )
        };
        if r == abi::OK {
            Ok(())
        } else {
            Err(format!("validate_contact failed: {}", msg_text(&mut msg)))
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
        match self.forces(&[i], &mut o) {
            Ok(()) => {
                out.fn_ = o[0].fn_;
                out.fs = o[0].fs;
                out.moment = o[0].moment;
                out.events = o[0].events
                    & (contact_models::event::SLIP_START | contact_models::event::SLIP_END);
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
