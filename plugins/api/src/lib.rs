//! `rpfc-plugin`: contact-model plugins for rpfc.
//!
//! A plugin is a dynamic library exporting one C function,
//! [`ENTRY_SYMBOL`] (`rpfc_contact_plugin_v1`), that returns a
//! [`PluginDesc`]: ABI version, dimension, struct sizes (later versions
//! append fields, so a host reads only what both sides know) and an array
//! of [`ModelDesc`], one per contact model. Everything crossing the
//! boundary is plain `#[repr(C)]` data; the C header
//! `include/rpfc_plugin.h` mirrors these types field for field (a test
//! compares sizes and offsets).
//!
//! # Who owns what
//! Per-contact properties *and* state live in the host: each contact has a
//! row of `n_slots` f64 values (properties at the offsets the property
//! table gives, then the model's state). The host stores property values
//! (kind and range checks, lists, inheritance), saves and restores rows,
//! copies them into new contacts from the CMAT and hands rows of disjoint
//! contacts to several threads at once. A model instance (from `create`)
//! holds only what all its contacts share and must not change while
//! cycling.
//!
//! # Threading contract
//! `force_displacement` is called concurrently from several threads, each
//! with different contacts, on the same instance. It may write only the
//! rows it is given and its outputs. All other entry points are called from
//! one thread at a time.
//!
//! # Errors
//! Entry points return [`OK`] or an error code and write a message into the
//! buffer they are given. A failing force–displacement call stops the cycle:
//! the host reports plugin, model and contact and restores the model to the
//! end of the last completed cycle. A C++ author must catch every exception
//! inside each entry point; the Rust shims made by [`export_models!`] catch
//! panics (never build a plugin with `panic = "abort"`).
//!
//! # Writing a model in Rust
//! Implement [`Model`] for a type and list it in [`export_models!`] in a
//! crate built as `crate-type = ["cdylib"]`; see `plugins/README.md` and
//! `plugins/examples/rust-linear`.
//!
//! The crate has no dependencies. The viscoelastic kernels that rpfc's
//! built-in Burgers models share with the `burgerfcap` plugin live in their
//! own crate, `rpfc-burgers` (`crates/burgers`).

#![warn(missing_docs)]

use std::ffi::{c_char, c_void, CStr};

/// ABI version of this crate (the `1` of the entry symbol).
pub const ABI_VERSION: u32 = 1;
/// Spatial dimension of rpfc.
pub const DIM: u32 = 2;
/// Name of the exported entry function, NUL-terminated.
pub const ENTRY_SYMBOL: &[u8] = b"rpfc_contact_plugin_v1\0";

/// Success.
pub const OK: i32 = 0;
/// A property, argument or state value is invalid (the message says which).
pub const ERR_VALUE: i32 = 1;
/// A panic (Rust) or exception (C++) was caught inside the plugin.
pub const ERR_PANIC: i32 = 2;
/// Any other failure.
pub const ERR_FAILED: i32 = 3;

/// Property kinds ([`PropDesc::kind`]).
pub mod kind {
    /// A real number (one slot).
    pub const REAL: u32 = 0;
    /// An integer (one slot).
    pub const INTEGER: u32 = 1;
    /// A boolean stored as 0/1 (one slot).
    pub const BOOLEAN: u32 = 2;
    /// A 2D vector (two slots).
    pub const VECTOR: u32 = 3;
    /// A list of reals: a count slot, then `list_max` value slots.
    pub const LIST: u32 = 4;
}

/// Inheritance rules ([`PropDesc::inherit`]; reference §5.5).
pub mod inherit {
    /// Not inheritable.
    pub const NONE: u32 = 0;
    /// Series k₁k₂/(k₁+k₂) of the two ends' surface values.
    pub const SERIES: u32 = 1;
    /// The smaller value, negatives clipped to 0 (friction).
    pub const MIN: u32 = 2;
}

/// Event bits of [`FdOut::events`].
pub mod event {
    /// Sliding started: PFC's `slip_change` with value 0.
    pub const SLIP_START: u32 = 1;
    /// Sliding stopped: `slip_change` with value 1.
    pub const SLIP_END: u32 = 2;
    /// The model has advice for the user at this step (e.g. a scheme that
    /// rings at this timestep); the host then calls `warning` once per model.
    pub const WARN: u32 = 0x40;
    /// Set by the host when a contact became active this step (for
    /// `contact_activated` callbacks); a plugin's value of this bit is ignored.
    pub const ACTIVATED: u32 = 0x80;
    /// Bit `CUSTOM0 << k` raises the model's event `events[k]` (k < 24).
    pub const CUSTOM0: u32 = 1 << 8;
}

/// A NUL-terminated string pointer in a static descriptor.
#[repr(transparent)]
#[derive(Clone, Copy, Debug)]
pub struct Str(pub *const c_char);
// SAFETY: points to immutable static data.
unsafe impl Sync for Str {}
unsafe impl Send for Str {}

impl Str {
    /// From a C string literal (`c"kn"`).
    pub const fn new(s: &'static CStr) -> Str {
        Str(s.as_ptr())
    }
    /// No string.
    pub const NULL: Str = Str(std::ptr::null());
}

/// Property `has_min` flag bit.
pub const PROP_HAS_MIN: u32 = 1;
/// Property `has_max` flag bit.
pub const PROP_HAS_MAX: u32 = 2;

/// One property of a model.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct PropDesc {
    /// Name as typed (`kn`), matched case-insensitively.
    pub name: Str,
    /// Another accepted spelling, or NULL.
    pub alias: Str,
    /// One line for `help`.
    pub help: Str,
    /// [`kind`].
    pub kind: u32,
    /// Largest number of values of a list.
    pub list_max: u32,
    /// First slot of the value in the row.
    pub offset: u32,
    /// Non-zero: reported, never set by users.
    pub read_only: u32,
    /// [`inherit`] rule.
    pub inherit: u32,
    /// [`PROP_HAS_MIN`] | [`PROP_HAS_MAX`].
    pub flags: u32,
    /// Default value (every slot of a vector; lists start empty).
    pub default_value: f64,
    /// Smallest accepted value when `flags & PROP_HAS_MIN`.
    pub min: f64,
    /// Largest accepted value when `flags & PROP_HAS_MAX`.
    pub max: f64,
}

impl PropDesc {
    const fn base(name: &'static CStr, kind: u32, offset: u32) -> PropDesc {
        PropDesc {
            name: Str::new(name),
            alias: Str::NULL,
            help: Str::NULL,
            kind,
            list_max: 0,
            offset,
            read_only: 0,
            inherit: inherit::NONE,
            flags: 0,
            default_value: 0.0,
            min: 0.0,
            max: 0.0,
        }
    }
    /// A real property at `offset`.
    pub const fn real(name: &'static CStr, offset: u32) -> PropDesc {
        PropDesc::base(name, kind::REAL, offset)
    }
    /// An integer property.
    pub const fn integer(name: &'static CStr, offset: u32) -> PropDesc {
        PropDesc::base(name, kind::INTEGER, offset)
    }
    /// A boolean property.
    pub const fn boolean(name: &'static CStr, offset: u32) -> PropDesc {
        PropDesc::base(name, kind::BOOLEAN, offset)
    }
    /// A vector property (two slots).
    pub const fn vector(name: &'static CStr, offset: u32) -> PropDesc {
        PropDesc::base(name, kind::VECTOR, offset)
    }
    /// A list of up to `max` reals (`1 + max` slots).
    pub const fn list(name: &'static CStr, offset: u32, max: u32) -> PropDesc {
        let mut p = PropDesc::base(name, kind::LIST, offset);
        p.list_max = max;
        p
    }
    /// With a help line.
    pub const fn help(mut self, h: &'static CStr) -> PropDesc {
        self.help = Str::new(h);
        self
    }
    /// With another accepted spelling.
    pub const fn alias(mut self, a: &'static CStr) -> PropDesc {
        self.alias = Str::new(a);
        self
    }
    /// With a default.
    pub const fn default(mut self, v: f64) -> PropDesc {
        self.default_value = v;
        self
    }
    /// Values below `v` are refused.
    pub const fn min(mut self, v: f64) -> PropDesc {
        self.min = v;
        self.flags |= PROP_HAS_MIN;
        self
    }
    /// Values above `v` are refused.
    pub const fn max(mut self, v: f64) -> PropDesc {
        self.max = v;
        self.flags |= PROP_HAS_MAX;
        self
    }
    /// Read-only (state reported as a property).
    pub const fn read_only(mut self) -> PropDesc {
        self.read_only = 1;
        self
    }
    /// Inheritable by `rule` ([`inherit`]).
    pub const fn inherit(mut self, rule: u32) -> PropDesc {
        self.inherit = rule;
        self
    }
}

/// A method (`contact method NAME arg v ...`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct MethodDesc {
    /// Method name.
    pub name: Str,
    /// One line for `help`.
    pub help: Str,
    /// Number of argument keywords.
    pub n_args: u32,
    /// Unused, zero.
    pub reserved: u32,
    /// Argument keywords.
    pub args: *const Str,
}
// SAFETY: points to immutable static data.
unsafe impl Sync for MethodDesc {}
unsafe impl Send for MethodDesc {}

/// What the host passes per contact to `force_displacement` (what a PFC
/// model sees, reference §10.4).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct FdIn {
    /// The contact's row: properties then state (`n_slots` values).
    pub slots: *mut f64,
    /// Contact id (for messages).
    pub contact_id: u64,
    /// Current gap (positive when the surfaces are apart).
    pub gap: f64,
    /// Relative normal displacement increment of the step (opening positive).
    pub dn: f64,
    /// Relative shear displacement increment: end 2 relative to end 1 along
    /// s, the normal turned +90°.
    pub ds: f64,
    /// Relative rotation increment (end 2 minus end 1).
    pub dtheta: f64,
    /// Timestep.
    pub dt: f64,
    /// Curvature radius of end 1.
    pub r1: f64,
    /// Curvature radius of end 2 (0: a facet, which is flat).
    pub r2: f64,
    /// Effective inertial mass m₁m₂/(m₁+m₂) (m₁ against a facet).
    pub m_eff: f64,
    /// Unit normal from end 1 to end 2.
    pub normal: [f64; 2],
    /// Contact point.
    pub point: [f64; 2],
    /// 0 ball–ball, 1 ball–facet.
    pub kind: u32,
    /// Non-zero when the contact was active after the last step.
    pub was_active: u32,
    /// Non-zero when strength may fail (zero in `solve elastic`'s first stage).
    pub can_fail: u32,
    /// Non-zero when energies are tracked.
    pub track_energy: u32,
}

impl Default for FdIn {
    fn default() -> Self {
        FdIn {
            slots: std::ptr::null_mut(),
            contact_id: 0,
            gap: 0.0,
            dn: 0.0,
            ds: 0.0,
            dtheta: 0.0,
            dt: 0.0,
            r1: 0.0,
            r2: 0.0,
            m_eff: 0.0,
            normal: [1.0, 0.0],
            point: [0.0, 0.0],
            kind: 0,
            was_active: 0,
            can_fail: 1,
            track_energy: 0,
        }
    }
}

/// What `force_displacement` returns per contact. A failing call sets
/// `error` of the contact that failed (that is how the host names it) and
/// returns the error code.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FdOut {
    /// Normal force, compression positive.
    pub fn_: f64,
    /// Shear force on end 2 along s.
    pub fs: f64,
    /// Extra moment on end 2 (end 1 receives the opposite).
    pub moment: f64,
    /// Non-zero when the contact is active after this step (an inactive
    /// contact carries no force; the model resets its state itself).
    pub active: u32,
    /// [`event`] bits.
    pub events: u32,
    /// [`OK`] or an error code (stops the cycle).
    pub error: i32,
    /// Unused, zero.
    pub reserved: u32,
}

impl FdOut {
    /// An active contact carrying (fn, fs) and no moment.
    pub const fn active(fn_: f64, fs: f64) -> FdOut {
        FdOut {
            fn_,
            fs,
            moment: 0.0,
            active: 1,
            events: 0,
            error: OK,
            reserved: 0,
        }
    }
    /// An inactive contact (no force).
    pub const fn inactive() -> FdOut {
        FdOut {
            fn_: 0.0,
            fs: 0.0,
            moment: 0.0,
            active: 0,
            events: 0,
            error: OK,
            reserved: 0,
        }
    }
}

/// `create`: makes the model instance. It must not return NULL (a host
/// refuses the model then); a model without shared data leaves `create`
/// NULL instead, and the instance passed to the other entry points is NULL.
pub type CreateFn = unsafe extern "C" fn() -> *mut c_void;
/// `destroy`: frees the instance.
pub type DestroyFn = unsafe extern "C" fn(inst: *mut c_void);
/// `prop_changed(inst, slots, prop, msg, len)`: the host stored property
/// `prop`; update derived slots or refuse (non-zero; the host then keeps the row as it was).
pub type PropChangedFn = unsafe extern "C" fn(*mut c_void, *mut f64, u32, *mut c_char, u32) -> i32;
/// `validate` / `check`: a row after a command set properties / before cycling.
pub type CheckFn = unsafe extern "C" fn(*mut c_void, *const f64, *mut c_char, u32) -> i32;
/// `method(inst, slots, idx, args, given, r1, r2, props_set, msg, len)`;
/// `props_set` receives a bit per property the method set.
pub type MethodFn = unsafe extern "C" fn(
    *mut c_void,
    *mut f64,
    u32,
    *const f64,
    *const u8,
    f64,
    f64,
    *mut u64,
    *mut c_char,
    u32,
) -> i32;
/// `method_gap(inst, slots, idx, args, given, r1, r2, gap, props_set, msg,
/// len)`: [`MethodFn`] with the contact's gap (positive when apart; 0 on a
/// CMAT row), so a method can act by gap as `bond gap g` does.
pub type MethodGapFn = unsafe extern "C" fn(
    *mut c_void,
    *mut f64,
    u32,
    *const f64,
    *const u8,
    f64,
    f64,
    f64,
    *mut u64,
    *mut c_char,
    u32,
) -> i32;
/// `activity_distance(inst, slots)`: the contact may be active while gap ≤ this
/// (the host keeps contacts within it).
pub type ActivityFn = unsafe extern "C" fn(*mut c_void, *const f64) -> f64;
/// `creation_distance(inst, slots, r1, r2)`: the gap below which a new
/// contact between ends of radii `r1` and `r2` (0: a facet) with this row
/// may become active; must not decrease as `r1` or `r2` grow.
pub type CreationDistanceFn = unsafe extern "C" fn(*mut c_void, *const f64, f64, f64) -> f64;
/// `force_displacement(inst, n, in, out, msg, len)`: the batched law.
pub type FdFn =
    unsafe extern "C" fn(*mut c_void, u32, *const FdIn, *mut FdOut, *mut c_char, u32) -> i32;
/// `deactivate(inst, slots)`: reset state when the host makes a contact inactive.
pub type DeactivateFn = unsafe extern "C" fn(*mut c_void, *mut f64);
/// `stiffness(inst, slots, dt, k)`: k = [kn, ks, kr] for the timestep.
pub type StiffnessFn = unsafe extern "C" fn(*mut c_void, *const f64, f64, *mut f64);
/// `energy(inst, slots, idx)`.
pub type EnergyFn = unsafe extern "C" fn(*mut c_void, *const f64, u32) -> f64;
/// `force_part(inst, slots, idx, f)`: f = [fn, fs] of named part `idx`.
pub type ForcePartFn = unsafe extern "C" fn(*mut c_void, *const f64, u32, *mut f64) -> i32;
/// `timestep_limit(inst, slots)`: the largest step this contact allows (∞ or 0: none).
pub type TimestepLimitFn = unsafe extern "C" fn(*mut c_void, *const f64) -> f64;
/// `validate_contact(inst, n, in, msg, len)`: PFC's `validate(state)`
/// with each contact's geometry (gap, normal, point, radii, the timestep),
/// called for every contact of the model at the start of each `model
/// cycle`/`model solve` command and after a command changed its
/// properties; it may update the rows (`in[k].slots`), e.g. to form a
/// liquid bridge at the gap it finds. `dn`, `ds` and `dtheta` are zero.
pub type ValidateContactFn =
    unsafe extern "C" fn(*mut c_void, u32, *const FdIn, *mut c_char, u32) -> i32;
/// `warning(inst, slots, dt, msg, len)`: after a step raised [`event::WARN`],
/// writes the advice (naming the parameters and what to change) and returns
/// non-zero; the host shows it once per model.
pub type WarningFn = unsafe extern "C" fn(*mut c_void, *const f64, f64, *mut c_char, u32) -> i32;

/// One contact model of a plugin.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct ModelDesc {
    /// `size_of::<ModelDesc>()` as the plugin was built.
    pub struct_size: u32,
    /// Slots per contact (properties, then state).
    pub n_slots: u32,
    /// Model name (`contact cmat default model NAME`).
    pub name: Str,
    /// `help NAME` text: the law and its source.
    pub help: Str,
    /// Number of properties.
    pub n_props: u32,
    /// Number of methods.
    pub n_methods: u32,
    /// Property table.
    pub props: *const PropDesc,
    /// Methods.
    pub methods: *const MethodDesc,
    /// Number of energies.
    pub n_energies: u32,
    /// Number of named force parts.
    pub n_force_parts: u32,
    /// Energy names (`estrain`, ...).
    pub energies: *const Str,
    /// Named force parts (`capillary`, ...).
    pub force_parts: *const Str,
    /// Number of custom events.
    pub n_events: u32,
    /// Unused, zero.
    pub reserved: u32,
    /// Custom event names (raised by [`event::CUSTOM0`] bits).
    pub events: *const Str,
    /// Optional: makes the shared instance (None: the instance is NULL);
    /// returning NULL means failure and the host refuses the model.
    pub create: Option<CreateFn>,
    /// Optional.
    pub destroy: Option<DestroyFn>,
    /// Optional.
    pub prop_changed: Option<PropChangedFn>,
    /// Optional.
    pub validate: Option<CheckFn>,
    /// Optional.
    pub check: Option<CheckFn>,
    /// Optional (required when `n_methods > 0`).
    pub method: Option<MethodFn>,
    /// Required.
    pub activity_distance: Option<ActivityFn>,
    /// Required.
    pub force_displacement: Option<FdFn>,
    /// Optional.
    pub deactivate: Option<DeactivateFn>,
    /// Required.
    pub stiffness: Option<StiffnessFn>,
    /// Optional (required when `n_energies > 0`).
    pub energy: Option<EnergyFn>,
    /// Optional (required when `n_force_parts > 0`).
    pub force_part: Option<ForcePartFn>,
    /// Optional.
    pub timestep_limit: Option<TimestepLimitFn>,
    /// Optional (needed to explain [`event::WARN`] bits).
    pub warning: Option<WarningFn>,
    /// Optional (absent: `activity_distance`). Appended after `warning`:
    /// descriptors without it (`struct_size` 200 or 192) still load.
    pub creation_distance: Option<CreationDistanceFn>,
    /// Optional (absent: nothing is validated with the geometry). Appended
    /// after `creation_distance`: descriptors without it (`struct_size`
    /// 208 and less) still load.
    pub validate_contact: Option<ValidateContactFn>,
    /// Optional (absent: `method`, which has no gap): the methods with the
    /// contact's gap; the host calls it instead of `method` when present.
    /// Appended after `validate_contact`: descriptors without it
    /// (`struct_size` 216 and less) still load.
    pub method_gap: Option<MethodGapFn>,
}
// SAFETY: points to immutable static data; entry points follow the threading contract.
unsafe impl Sync for ModelDesc {}
unsafe impl Send for ModelDesc {}

/// What the entry symbol returns.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct PluginDesc {
    /// [`ABI_VERSION`] the plugin was built for.
    pub abi_version: u32,
    /// `size_of::<PluginDesc>()` as the plugin was built.
    pub struct_size: u32,
    /// [`DIM`] the plugin was built for.
    pub dim: u32,
    /// Number of models.
    pub n_models: u32,
    /// `size_of::<ModelDesc>()` as the plugin was built: the stride of `models`.
    pub model_size: u32,
    /// Unused, zero.
    pub reserved: u32,
    /// Plugin name (for messages and `program list plugins`).
    pub name: Str,
    /// The models.
    pub models: *const ModelDesc,
}
// SAFETY: points to immutable static data.
unsafe impl Sync for PluginDesc {}
unsafe impl Send for PluginDesc {}

/// Type of the entry function.
pub type EntryFn = unsafe extern "C" fn() -> *const PluginDesc;

/// Writes `text` into a host message buffer (truncated, NUL-terminated).
///
/// # Safety
/// `buf` is NULL or points to `len` writable bytes.
pub unsafe fn write_msg(buf: *mut c_char, len: u32, text: &str) {
    if buf.is_null() || len == 0 {
        return;
    }
    let bytes = text.as_bytes();
    let mut n = bytes.len().min(len as usize - 1);
    while n > 0 && !text.is_char_boundary(n) {
        n -= 1;
    }
    std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, n);
    *buf.add(n) = 0;
}

/// A contact model written in Rust. The constants describe it (they become
/// the [`ModelDesc`]); the methods are its entry points. All per-contact
/// data is in the `slots` row the host passes; `&self` is shared by every
/// contact and thread.
///
/// A normal spring `Fn = kn·overlap`, exported as a plugin (build the crate
/// as a `cdylib`; `plugins/examples/rust-linear` is a complete model):
///
/// ```
/// use rpfc_plugin::{export_models, FdIn, FdOut, Model, PropDesc};
/// use std::ffi::CStr;
///
/// struct Spring;
///
/// impl Model for Spring {
///     const NAME: &'static CStr = c"spring";
///     const HELP: &'static CStr = c"spring: Fn = kn*overlap while the gap is negative";
///     const SLOTS: u32 = 1;
///     const PROPS: &'static [PropDesc] =
///         &[PropDesc::real(c"kn", 0).min(0.0).help(c"normal stiffness")];
///     fn new() -> Self {
///         Spring
///     }
///     fn activity_distance(&self, _s: &[f64]) -> f64 {
///         0.0
///     }
///     fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
///         Ok(if inp.gap <= 0.0 {
///             FdOut::active(-s[0] * inp.gap, 0.0)
///         } else {
///             FdOut::inactive()
///         })
///     }
///     fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
///         [s[0], 0.0, 0.0]
///     }
/// }
///
/// export_models!("springs", Spring);
///
/// // What rpfc reads when it loads the library.
/// let d = unsafe { &*rpfc_contact_plugin_v1() };
/// assert_eq!((d.abi_version, d.dim, d.n_models), (rpfc_plugin::ABI_VERSION, 2, 1));
/// let m = unsafe { &*d.models };
/// assert_eq!(unsafe { CStr::from_ptr(m.name.0) }, c"spring");
/// assert_eq!((m.n_slots, m.n_props), (1, 1));
/// ```
pub trait Model: Send + Sync + Sized + 'static {
    /// Model name.
    const NAME: &'static CStr;
    /// `help` text: the law with its formula and source.
    const HELP: &'static CStr;
    /// Slots per contact: properties (at their offsets), then state.
    const SLOTS: u32;
    /// Property table.
    const PROPS: &'static [PropDesc];
    /// Methods.
    const METHODS: &'static [MethodDesc] = &[];
    /// Energy names.
    const ENERGIES: &'static [Str] = &[];
    /// Named force parts.
    const FORCE_PARTS: &'static [Str] = &[];
    /// Custom event names.
    const EVENTS: &'static [Str] = &[];
    /// Set to true when [`Model::timestep_limit`] is implemented (the host
    /// then asks every contact each automatic step).
    const HAS_TIMESTEP_LIMIT: bool = false;
    /// Set to true when [`Model::validate_contact`] is implemented (the
    /// host then calls it for every contact at the start of each cycle
    /// command and after property changes).
    const HAS_VALIDATE_CONTACT: bool = false;

    /// The shared instance.
    fn new() -> Self;
    /// Activity distance: the contact may be active while gap ≤ this.
    fn activity_distance(&self, slots: &[f64]) -> f64;
    /// How far apart two ends of radii `r1` and `r2` (0: a facet) may be
    /// for a new contact with the CMAT row `slots` to become active: the
    /// spatial search creates contacts out to this gap (with the largest
    /// radius), so a model acting at a distance (a liquid bridge) starts on
    /// time whatever the CMAT `proximity`. Must not decrease as `r1` or
    /// `r2` grow. The default is [`Model::activity_distance`].
    fn creation_distance(&self, slots: &[f64], _r1: f64, _r2: f64) -> f64 {
        self.activity_distance(slots)
    }
    /// The law for one contact: decide activity, update the row, return
    /// forces (all zero and `active = 0` when inactive, with state reset).
    fn force_displacement(&self, slots: &mut [f64], inp: &FdIn) -> Result<FdOut, String>;
    /// [kn, ks, kr] for the timestep `dt`.
    fn stiffness(&self, slots: &[f64], dt: f64) -> [f64; 3];
    /// PFC's `validate(state)` with the contact's geometry (see
    /// [`ValidateContactFn`]); only called when
    /// [`Model::HAS_VALIDATE_CONTACT`] is true.
    fn validate_contact(&self, _slots: &mut [f64], _inp: &FdIn) -> Result<(), String> {
        Ok(())
    }
    /// The host stored property `prop`: update derived slots or refuse.
    fn prop_changed(&self, _slots: &mut [f64], _prop: usize) -> Result<(), String> {
        Ok(())
    }
    /// A row after one command set properties.
    fn validate(&self, _slots: &[f64]) -> Result<(), String> {
        Ok(())
    }
    /// A row before cycling.
    fn check(&self, _slots: &[f64]) -> Result<(), String> {
        Ok(())
    }
    /// Method `idx` with its arguments (None: not given); returns a bit per
    /// property it set.
    fn method(
        &self,
        _slots: &mut [f64],
        idx: usize,
        _args: &[Option<f64>],
        _r1: f64,
        _r2: f64,
    ) -> Result<u64, String> {
        Err(format!("no method #{idx}"))
    }
    /// Method `idx` with the contact's gap too (positive when apart; 0 on
    /// a CMAT row), for methods that act by gap such as `bond gap g`. The
    /// default ignores the gap and calls [`Model::method`].
    fn method_with_gap(
        &self,
        slots: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        r1: f64,
        r2: f64,
        _gap: f64,
    ) -> Result<u64, String> {
        self.method(slots, idx, args, r1, r2)
    }
    /// Reset state when the host makes the contact inactive.
    fn deactivate(&self, _slots: &mut [f64]) {}
    /// Energy `idx` of [`Model::ENERGIES`].
    fn energy(&self, _slots: &[f64], _idx: usize) -> f64 {
        0.0
    }
    /// Force part `idx` of [`Model::FORCE_PARTS`]: [fn, fs].
    fn force_part(&self, _slots: &[f64], _idx: usize) -> [f64; 2] {
        [0.0, 0.0]
    }
    /// The largest step this contact allows (∞: none).
    fn timestep_limit(&self, _slots: &[f64]) -> f64 {
        f64::INFINITY
    }
    /// The advice behind an [`event::WARN`] bit at timestep `dt`.
    fn warning(&self, _slots: &[f64], _dt: f64) -> Option<String> {
        None
    }
}

/// The panic message, for error reports.
fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = p.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic".to_string()
    }
}

/// Entry-point shims for a [`Model`]; each catches panics.
#[doc(hidden)]
pub mod shim {
    use super::*;
    use std::panic::{catch_unwind, AssertUnwindSafe};

    unsafe fn inst<'a, T>(p: *mut c_void) -> &'a T {
        &*(p as *const T)
    }
    unsafe fn row<'a, T: Model>(s: *const f64) -> &'a [f64] {
        std::slice::from_raw_parts(s, T::SLOTS as usize)
    }
    unsafe fn row_mut<'a, T: Model>(s: *mut f64) -> &'a mut [f64] {
        std::slice::from_raw_parts_mut(s, T::SLOTS as usize)
    }
    unsafe fn result(
        r: std::thread::Result<Result<(), String>>,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        match r {
            Ok(Ok(())) => OK,
            Ok(Err(e)) => {
                write_msg(msg, len, &e);
                ERR_VALUE
            }
            Err(p) => {
                write_msg(msg, len, &panic_text(p));
                ERR_PANIC
            }
        }
    }

    /// `create`.
    pub unsafe extern "C" fn create<T: Model>() -> *mut c_void {
        match catch_unwind(T::new) {
            Ok(m) => Box::into_raw(Box::new(m)) as *mut c_void,
            Err(_) => std::ptr::null_mut(),
        }
    }
    /// `destroy`.
    pub unsafe extern "C" fn destroy<T: Model>(p: *mut c_void) {
        if !p.is_null() {
            let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(p as *mut T))));
        }
    }
    /// `prop_changed`.
    pub unsafe extern "C" fn prop_changed<T: Model>(
        p: *mut c_void,
        s: *mut f64,
        prop: u32,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let r = catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).prop_changed(row_mut::<T>(s), prop as usize)
        }));
        result(r, msg, len)
    }
    /// `validate`.
    pub unsafe extern "C" fn validate<T: Model>(
        p: *mut c_void,
        s: *const f64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let r = catch_unwind(AssertUnwindSafe(|| inst::<T>(p).validate(row::<T>(s))));
        result(r, msg, len)
    }
    /// `check`.
    pub unsafe extern "C" fn check<T: Model>(
        p: *mut c_void,
        s: *const f64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let r = catch_unwind(AssertUnwindSafe(|| inst::<T>(p).check(row::<T>(s))));
        result(r, msg, len)
    }
    /// `method`.
    #[allow(clippy::too_many_arguments)]
    pub unsafe extern "C" fn method<T: Model>(
        p: *mut c_void,
        s: *mut f64,
        idx: u32,
        args: *const f64,
        given: *const u8,
        r1: f64,
        r2: f64,
        set: *mut u64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let a = method_args::<T>(idx, args, given);
        let r = catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).method(row_mut::<T>(s), idx as usize, &a, r1, r2)
        }));
        method_result(r, set, msg, len)
    }
    /// `method_gap`.
    #[allow(clippy::too_many_arguments)]
    pub unsafe extern "C" fn method_gap<T: Model>(
        p: *mut c_void,
        s: *mut f64,
        idx: u32,
        args: *const f64,
        given: *const u8,
        r1: f64,
        r2: f64,
        gap: f64,
        set: *mut u64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let a = method_args::<T>(idx, args, given);
        let r = catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).method_with_gap(row_mut::<T>(s), idx as usize, &a, r1, r2, gap)
        }));
        method_result(r, set, msg, len)
    }
    /// A method's arguments (None: not given).
    unsafe fn method_args<T: Model>(
        idx: u32,
        args: *const f64,
        given: *const u8,
    ) -> Vec<Option<f64>> {
        let n = T::METHODS.get(idx as usize).map(|m| m.n_args).unwrap_or(0) as usize;
        (0..n)
            .map(|i| (*given.add(i) != 0).then(|| *args.add(i)))
            .collect()
    }
    /// A method's outcome as the ABI's return code, mask and message.
    unsafe fn method_result(
        r: std::thread::Result<Result<u64, String>>,
        set: *mut u64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        match r {
            Ok(Ok(mask)) => {
                *set = mask;
                OK
            }
            Ok(Err(e)) => {
                write_msg(msg, len, &e);
                ERR_VALUE
            }
            Err(p) => {
                write_msg(msg, len, &panic_text(p));
                ERR_PANIC
            }
        }
    }
    /// `activity_distance` (a panic gives −∞: never active).
    pub unsafe extern "C" fn activity_distance<T: Model>(p: *mut c_void, s: *const f64) -> f64 {
        catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).activity_distance(row::<T>(s))
        }))
        .unwrap_or(f64::NEG_INFINITY)
    }
    /// `creation_distance`.
    pub unsafe extern "C" fn creation_distance<T: Model>(
        p: *mut c_void,
        s: *const f64,
        r1: f64,
        r2: f64,
    ) -> f64 {
        catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).creation_distance(row::<T>(s), r1, r2)
        }))
        .unwrap_or(f64::NEG_INFINITY)
    }
    /// `force_displacement`, batched.
    pub unsafe extern "C" fn force_displacement<T: Model>(
        p: *mut c_void,
        n: u32,
        inp: *const FdIn,
        out: *mut FdOut,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let m = inst::<T>(p);
        let ins = std::slice::from_raw_parts(inp, n as usize);
        let outs = std::slice::from_raw_parts_mut(out, n as usize);
        for (i, o) in ins.iter().zip(outs.iter_mut()) {
            let r = catch_unwind(AssertUnwindSafe(|| {
                m.force_displacement(row_mut::<T>(i.slots), i)
            }));
            match r {
                Ok(Ok(v)) => *o = v,
                Ok(Err(e)) => {
                    o.error = ERR_VALUE;
                    write_msg(msg, len, &e);
                    return ERR_VALUE;
                }
                Err(p) => {
                    o.error = ERR_PANIC;
                    write_msg(msg, len, &panic_text(p));
                    return ERR_PANIC;
                }
            }
        }
        OK
    }
    /// `validate_contact`, batched.
    pub unsafe extern "C" fn validate_contact<T: Model>(
        p: *mut c_void,
        n: u32,
        inp: *const FdIn,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        let m = inst::<T>(p);
        let ins = std::slice::from_raw_parts(inp, n as usize);
        for i in ins {
            let r = catch_unwind(AssertUnwindSafe(|| {
                m.validate_contact(row_mut::<T>(i.slots), i)
            }));
            match r {
                Ok(Ok(())) => {}
                Ok(Err(e)) => {
                    write_msg(msg, len, &e);
                    return ERR_VALUE;
                }
                Err(p) => {
                    write_msg(msg, len, &panic_text(p));
                    return ERR_PANIC;
                }
            }
        }
        OK
    }
    /// `deactivate`.
    pub unsafe extern "C" fn deactivate<T: Model>(p: *mut c_void, s: *mut f64) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).deactivate(row_mut::<T>(s))
        }));
    }
    /// `stiffness` (a panic gives NaN, which the host refuses).
    pub unsafe extern "C" fn stiffness<T: Model>(
        p: *mut c_void,
        s: *const f64,
        dt: f64,
        k: *mut f64,
    ) {
        let v = catch_unwind(AssertUnwindSafe(|| inst::<T>(p).stiffness(row::<T>(s), dt)))
            .unwrap_or([f64::NAN; 3]);
        std::ptr::copy_nonoverlapping(v.as_ptr(), k, 3);
    }
    /// `energy`.
    pub unsafe extern "C" fn energy<T: Model>(p: *mut c_void, s: *const f64, idx: u32) -> f64 {
        catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).energy(row::<T>(s), idx as usize)
        }))
        .unwrap_or(f64::NAN)
    }
    /// `force_part`.
    pub unsafe extern "C" fn force_part<T: Model>(
        p: *mut c_void,
        s: *const f64,
        idx: u32,
        f: *mut f64,
    ) -> i32 {
        match catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).force_part(row::<T>(s), idx as usize)
        })) {
            Ok(v) => {
                std::ptr::copy_nonoverlapping(v.as_ptr(), f, 2);
                OK
            }
            Err(_) => ERR_PANIC,
        }
    }
    /// `warning`.
    pub unsafe extern "C" fn warning<T: Model>(
        p: *mut c_void,
        s: *const f64,
        dt: f64,
        msg: *mut c_char,
        len: u32,
    ) -> i32 {
        match catch_unwind(AssertUnwindSafe(|| inst::<T>(p).warning(row::<T>(s), dt))) {
            Ok(Some(m)) => {
                write_msg(msg, len, &m);
                1
            }
            _ => 0,
        }
    }
    /// `timestep_limit`.
    pub unsafe extern "C" fn timestep_limit<T: Model>(p: *mut c_void, s: *const f64) -> f64 {
        catch_unwind(AssertUnwindSafe(|| {
            inst::<T>(p).timestep_limit(row::<T>(s))
        }))
        .unwrap_or(f64::INFINITY)
    }
}

/// The descriptor of a Rust [`Model`] (used by [`export_models!`]).
pub const fn model_desc<T: Model>() -> ModelDesc {
    ModelDesc {
        struct_size: std::mem::size_of::<ModelDesc>() as u32,
        n_slots: T::SLOTS,
        name: Str::new(T::NAME),
        help: Str::new(T::HELP),
        n_props: T::PROPS.len() as u32,
        n_methods: T::METHODS.len() as u32,
        props: T::PROPS.as_ptr(),
        methods: T::METHODS.as_ptr(),
        n_energies: T::ENERGIES.len() as u32,
        n_force_parts: T::FORCE_PARTS.len() as u32,
        energies: T::ENERGIES.as_ptr(),
        force_parts: T::FORCE_PARTS.as_ptr(),
        n_events: T::EVENTS.len() as u32,
        reserved: 0,
        events: T::EVENTS.as_ptr(),
        create: Some(shim::create::<T>),
        destroy: Some(shim::destroy::<T>),
        prop_changed: Some(shim::prop_changed::<T>),
        validate: Some(shim::validate::<T>),
        check: Some(shim::check::<T>),
        method: Some(shim::method::<T>),
        activity_distance: Some(shim::activity_distance::<T>),
        force_displacement: Some(shim::force_displacement::<T>),
        deactivate: Some(shim::deactivate::<T>),
        stiffness: Some(shim::stiffness::<T>),
        energy: Some(shim::energy::<T>),
        force_part: Some(shim::force_part::<T>),
        timestep_limit: if T::HAS_TIMESTEP_LIMIT {
            Some(shim::timestep_limit::<T>)
        } else {
            None
        },
        warning: Some(shim::warning::<T>),
        creation_distance: Some(shim::creation_distance::<T>),
        validate_contact: if T::HAS_VALIDATE_CONTACT {
            Some(shim::validate_contact::<T>)
        } else {
            None
        },
        method_gap: Some(shim::method_gap::<T>),
    }
}

/// Exports the entry symbol for a list of [`Model`] types:
/// `rpfc_plugin::export_models!("my-plugin", Linear, Hertz);`
#[macro_export]
macro_rules! export_models {
    ($plugin:literal, $($model:ty),+ $(,)?) => {
        /// The plugin's entry point (rpfc ABI version 1).
        #[no_mangle]
        pub extern "C" fn rpfc_contact_plugin_v1() -> *const $crate::PluginDesc {
            static MODELS: &[$crate::ModelDesc] = &[$($crate::model_desc::<$model>()),+];
            static PLUGIN: $crate::PluginDesc = $crate::PluginDesc {
                abi_version: $crate::ABI_VERSION,
                struct_size: ::std::mem::size_of::<$crate::PluginDesc>() as u32,
                dim: $crate::DIM,
                n_models: MODELS.len() as u32,
                model_size: ::std::mem::size_of::<$crate::ModelDesc>() as u32,
                reserved: 0,
                name: $crate::Str::new(match ::std::ffi::CStr::from_bytes_with_nul(concat!($plugin, "\0").as_bytes()) {
                    Ok(s) => s,
                    Err(_) => panic!("plugin name must not contain NUL"),
                }),
                models: MODELS.as_ptr(),
            };
            &PLUGIN
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sizes and offsets the C header `include/rpfc_plugin.h` asserts too
    /// (its `_Static_assert`s; `tests/plugins/` in rpfc compiles it).
    #[test]
    fn layout_is_the_documented_one() {
        use std::mem::{offset_of, size_of};
        assert_eq!(size_of::<PropDesc>(), 72);
        assert_eq!(offset_of!(PropDesc, kind), 24);
        assert_eq!(offset_of!(PropDesc, default_value), 48);
        assert_eq!(size_of::<MethodDesc>(), 32);
        assert_eq!(size_of::<FdIn>(), 128);
        assert_eq!(offset_of!(FdIn, normal), 80);
        assert_eq!(offset_of!(FdIn, kind), 112);
        assert_eq!(size_of::<FdOut>(), 40);
        assert_eq!(offset_of!(FdOut, active), 24);
        assert_eq!(offset_of!(FdOut, error), 32);
        assert_eq!(offset_of!(ModelDesc, props), 32);
        assert_eq!(offset_of!(ModelDesc, events), 80);
        assert_eq!(offset_of!(ModelDesc, create), 88);
        assert_eq!(offset_of!(ModelDesc, timestep_limit), 184);
        assert_eq!(offset_of!(ModelDesc, warning), 192);
        assert_eq!(offset_of!(ModelDesc, creation_distance), 200);
        assert_eq!(offset_of!(ModelDesc, validate_contact), 208);
        assert_eq!(offset_of!(ModelDesc, method_gap), 216);
        assert_eq!(size_of::<ModelDesc>(), 224);
        assert_eq!(size_of::<PluginDesc>(), 40);
        assert_eq!(offset_of!(PluginDesc, models), 32);
    }

    #[test]
    fn messages_are_truncated_on_char_boundaries() {
        let mut buf = [1 as c_char; 6];
        unsafe { write_msg(buf.as_mut_ptr(), 6, "abcé€x") };
        let s = unsafe { CStr::from_ptr(buf.as_ptr()) };
        assert_eq!(s.to_str().unwrap(), "abcé");
    }
}
