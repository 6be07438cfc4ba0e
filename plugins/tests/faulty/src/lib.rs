//! `faulty`: deliberately misbehaving contact models for rpfc's plugin tests.
//! Not an example to copy.
//!
//! Three faulty models, one that raises a custom event
//! (`faulty_event`, see its doc) and one that bonds by gap (`faulty_glue`).
//! The faulty ones are each a normal linear spring (Fₙ = kn·overlap, no
//! shear, active while gap ≤ 0) until a contact's overlap exceeds the property
//! `trigger` (default 0, so any overlap triggers); then
//! * `faulty_panic` panics inside `force_displacement` (the shim must catch
//!   it and return `ERR_PANIC` with the panic message);
//! * `faulty_nan` returns Fₙ = NaN with no error code (the host must notice);
//! * `faulty_error` returns `Err("deliberate error at contact ID ...")`
//!   (`ERR_VALUE` with that message).
//!
//! `faulty_sticky` is not reproducible on purpose: once it has returned an
//! error (overlap > trigger), every later call of that model instance fails
//! too, so replaying the cycles before the failure fails earlier.
//!
//! `faulty_stiffness` reports a NaN timestep stiffness once a contact's
//! overlap has exceeded `trigger` (its force stays finite), so the failure
//! comes in the next cycle's timestep stage.
//!
//! All five refuse `kn` > 1e12 in `prop_changed`, to test refusals coming
//! from the plugin side.
//!
//! Build: `cargo build --release -p rpfc-test-faulty` gives
//! `target/release/libfaulty.so`; load it with
//! `program load contactmodelmechanical 'target/release/libfaulty.so'`.

use rpfc_plugin::{export_models, FdIn, FdOut, Model, PropDesc};
use std::ffi::CStr;

const KN: usize = 0;
const TRIGGER: usize = 1;
const SLOTS: u32 = 2;

/// Largest `kn` that `prop_changed` accepts.
pub const KN_LIMIT: f64 = 1e12;

const PROPS: &[PropDesc] = &[
    PropDesc::real(c"kn", KN as u32)
        .min(0.0)
        .help(c"normal stiffness (refused above 1e12 by the plugin)"),
    PropDesc::real(c"trigger", TRIGGER as u32)
        .help(c"the fault happens once the overlap exceeds this"),
];

/// What goes wrong once the overlap exceeds `trigger`.
#[derive(Clone, Copy)]
enum Fault {
    Panic,
    Nan,
    Error,
}

/// The shared law: a normal spring, then the fault.
fn law(fault: Fault, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
    if inp.gap > 0.0 {
        return Ok(FdOut::default());
    }
    let overlap = -inp.gap;
    let mut out = FdOut {
        fn_: s[KN] * overlap,
        active: 1,
        ..FdOut::default()
    };
    if overlap > s[TRIGGER] {
        let what = format!(
            "at contact {}: overlap {overlap:e} > trigger {:e}",
            inp.contact_id, s[TRIGGER]
        );
        match fault {
            Fault::Panic => panic!("deliberate panic {what}"),
            Fault::Nan => out.fn_ = f64::NAN,
            Fault::Error => return Err(format!("deliberate error {what}")),
        }
    }
    Ok(out)
}

fn refuse_big_kn(s: &[f64], prop: usize) -> Result<(), String> {
    if prop == KN && s[KN] > KN_LIMIT {
        return Err(format!(
            "kn = {:e} is refused by the faulty plugin: kn must be at most 1e12",
            s[KN]
        ));
    }
    Ok(())
}

macro_rules! faulty_model {
    ($ty:ident, $name:literal, $fault:expr, $help:literal) => {
        /// See the crate documentation.
        pub struct $ty;
        impl Model for $ty {
            const NAME: &'static CStr = $name;
            const HELP: &'static CStr = $help;
            const SLOTS: u32 = SLOTS;
            const PROPS: &'static [PropDesc] = PROPS;
            fn new() -> Self {
                $ty
            }
            fn activity_distance(&self, _s: &[f64]) -> f64 {
                0.0
            }
            fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
                law($fault, s, inp)
            }
            fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
                [s[KN], 0.0, 0.0]
            }
            fn prop_changed(&self, s: &mut [f64], prop: usize) -> Result<(), String> {
                refuse_big_kn(s, prop)
            }
        }
    };
}

faulty_model!(
    FaultyPanic,
    c"faulty_panic",
    Fault::Panic,
    c"test model: linear normal spring that panics once overlap > trigger"
);
faulty_model!(
    FaultyNan,
    c"faulty_nan",
    Fault::Nan,
    c"test model: linear normal spring whose force is NaN once overlap > trigger"
);
faulty_model!(
    FaultyError,
    c"faulty_error",
    Fault::Error,
    c"test model: linear normal spring that returns an error once overlap > trigger"
);

/// The error of `faulty_error`, then an error at every later call.
pub struct FaultySticky(std::sync::atomic::AtomicBool);

impl Model for FaultySticky {
    const NAME: &'static CStr = c"faulty_sticky";
    const HELP: &'static CStr =
        c"test model: like faulty_error, then fails at every call (not reproducible)";
    const SLOTS: u32 = SLOTS;
    const PROPS: &'static [PropDesc] = PROPS;
    fn new() -> Self {
        FaultySticky(std::sync::atomic::AtomicBool::new(false))
    }
    fn activity_distance(&self, _s: &[f64]) -> f64 {
        0.0
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        use std::sync::atomic::Ordering::Relaxed;
        if self.0.load(Relaxed) {
            return Err(format!("sticky error at contact {}", inp.contact_id));
        }
        let r = law(Fault::Error, s, inp);
        if r.is_err() {
            self.0.store(true, Relaxed);
        }
        r
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
        [s[KN], 0.0, 0.0]
    }
    fn prop_changed(&self, s: &mut [f64], prop: usize) -> Result<(), String> {
        refuse_big_kn(s, prop)
    }
}

/// A normal spring whose timestep stiffness is NaN once the overlap has
/// exceeded `trigger` (slot 2 remembers it).
pub struct FaultyStiffness;

impl Model for FaultyStiffness {
    const NAME: &'static CStr = c"faulty_stiffness";
    const HELP: &'static CStr =
        c"test model: linear normal spring whose timestep stiffness is NaN once overlap > trigger";
    const SLOTS: u32 = 3;
    const PROPS: &'static [PropDesc] = PROPS;
    fn new() -> Self {
        FaultyStiffness
    }
    fn activity_distance(&self, _s: &[f64]) -> f64 {
        0.0
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        if inp.gap > 0.0 {
            return Ok(FdOut::inactive());
        }
        if -inp.gap > s[TRIGGER] {
            s[2] = 1.0;
        }
        Ok(FdOut::active(s[KN] * -inp.gap, 0.0))
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
        let k = if s[2] != 0.0 { f64::NAN } else { s[KN] };
        [k, 0.0, 0.0]
    }
    fn prop_changed(&self, s: &mut [f64], prop: usize) -> Result<(), String> {
        refuse_big_kn(s, prop)
    }
}

/// Not faulty: a normal spring raising its custom event `overlap_exceeded`
/// (bit `CUSTOM0 << 0`) on the step its overlap first exceeds `trigger`, to
/// test that plugin events reach `fish callback add @f event NAME`.
pub struct FaultyEvent;

/// Slot of `faulty_event`'s "already raised" flag.
const RAISED: usize = 2;

impl Model for FaultyEvent {
    const NAME: &'static CStr = c"faulty_event";
    const HELP: &'static CStr =
        c"test model: linear normal spring raising overlap_exceeded once per contact when overlap > trigger";
    const SLOTS: u32 = 3;
    const PROPS: &'static [PropDesc] = PROPS;
    const EVENTS: &'static [rpfc_plugin::Str] = &[rpfc_plugin::Str::new(c"overlap_exceeded")];
    fn new() -> Self {
        FaultyEvent
    }
    fn activity_distance(&self, _s: &[f64]) -> f64 {
        0.0
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        if inp.gap > 0.0 {
            return Ok(FdOut::inactive());
        }
        let overlap = -inp.gap;
        let mut out = FdOut::active(s[KN] * overlap, 0.0);
        if overlap > s[TRIGGER] && s[RAISED] == 0.0 {
            s[RAISED] = 1.0;
            out.events |= rpfc_plugin::event::CUSTOM0;
        }
        Ok(out)
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
        [s[KN], 0.0, 0.0]
    }
}

/// Not faulty: a normal spring with a `bond gap g` method that bonds the
/// contact when its gap is ≤ g (default 0), recording the gap it was given
/// (`fg_gap`), to test that methods receive the contact's gap
/// ([`Model::method_with_gap`]). A bonded contact also carries tension.
pub struct FaultyGlue;

/// Slots of `faulty_glue`: its bond state (1 bonded) and the gap at bonding.
const GLUED: usize = 2;
const GLUE_GAP: usize = 3;
const GLUE_ARGS: &[rpfc_plugin::Str] = &[rpfc_plugin::Str::new(c"gap")];

impl Model for FaultyGlue {
    const NAME: &'static CStr = c"faulty_glue";
    const HELP: &'static CStr =
        c"test model: linear normal spring; bond gap g bonds contacts with gap <= g, which then carry tension";
    const SLOTS: u32 = 4;
    const PROPS: &'static [PropDesc] = &[
        PropDesc::real(c"kn", KN as u32)
            .min(0.0)
            .help(c"normal stiffness"),
        PropDesc::real(c"fg_state", GLUED as u32)
            .read_only()
            .help(c"1 when bonded"),
        PropDesc::real(c"fg_gap", GLUE_GAP as u32)
            .read_only()
            .help(c"the gap the bond method was given"),
    ];
    const METHODS: &'static [rpfc_plugin::MethodDesc] = &[rpfc_plugin::MethodDesc {
        name: rpfc_plugin::Str::new(c"bond"),
        help: rpfc_plugin::Str::new(c"bond the contact if its gap is <= gap (default 0)"),
        n_args: 1,
        reserved: 0,
        args: GLUE_ARGS.as_ptr(),
    }];
    fn new() -> Self {
        FaultyGlue
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        // Bonded: active out to a gap of 1 (the host still drops a contact
        // whose ends leave the search margin; plugins cannot persist).
        if s[GLUED] != 0.0 {
            1.0
        } else {
            0.0
        }
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        if inp.gap > 0.0 && s[GLUED] == 0.0 {
            return Ok(FdOut::inactive());
        }
        Ok(FdOut::active(-s[KN] * inp.gap, 0.0))
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
        [s[KN], 0.0, 0.0]
    }
    fn method_with_gap(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        _r1: f64,
        _r2: f64,
        gap: f64,
    ) -> Result<u64, String> {
        if idx != 0 {
            return Err(format!("no method #{idx}"));
        }
        if gap <= args[0].unwrap_or(0.0) {
            s[GLUED] = 1.0;
            s[GLUE_GAP] = gap;
        }
        Ok(0)
    }
}

export_models!(
    "faulty",
    FaultyPanic,
    FaultyNan,
    FaultyError,
    FaultyEvent,
    FaultySticky,
    FaultyStiffness,
    FaultyGlue
);

#[cfg(test)]
mod tests {
    //! Through the exported descriptor, as the host calls it.
    use super::*;
    use rpfc_plugin::{ERR_PANIC, ERR_VALUE, OK};
    use std::ffi::c_char;

    /// Calls model `m`'s force_displacement on one contact with `gap`.
    fn call(m: usize, gap: f64, trigger: f64) -> (i32, FdOut, String) {
        let p = unsafe { &*rpfc_contact_plugin_v1() };
        let d = unsafe { &*p.models.add(m) };
        let inst = unsafe { d.create.unwrap()() };
        let mut row = [1e6, trigger];
        let inp = FdIn {
            slots: row.as_mut_ptr(),
            contact_id: 42,
            gap,
            ..FdIn::default()
        };
        let mut out = FdOut::default();
        let mut msg = [0 as c_char; 256];
        let rc = unsafe {
            d.force_displacement.unwrap()(inst, 1, &inp, &mut out, msg.as_mut_ptr(), 256)
        };
        unsafe { d.destroy.unwrap()(inst) };
        let text = unsafe { CStr::from_ptr(msg.as_ptr()) };
        (rc, out, text.to_string_lossy().into_owned())
    }

    #[test]
    fn below_the_trigger_all_three_are_springs() {
        for m in 0..3 {
            let (rc, out, _) = call(m, -1e-3, 1e-2);
            assert_eq!(rc, OK);
            assert_eq!((out.fn_, out.active), (1e3, 1));
        }
    }

    #[test]
    fn above_the_trigger_each_fails_its_way() {
        let (rc, out, msg) = call(0, -1e-3, 0.0);
        assert_eq!((rc, out.error), (ERR_PANIC, ERR_PANIC));
        assert!(
            msg.starts_with("panic: deliberate panic at contact 42"),
            "{msg}"
        );
        let (rc, out, _) = call(1, -1e-3, 0.0);
        assert_eq!(rc, OK);
        assert!(out.fn_.is_nan());
        let (rc, out, msg) = call(2, -1e-3, 0.0);
        assert_eq!((rc, out.error), (ERR_VALUE, ERR_VALUE));
        assert!(msg.starts_with("deliberate error at contact 42"), "{msg}");
    }

    #[test]
    fn kn_above_1e12_is_refused() {
        assert!(FaultyNan.prop_changed(&mut [1e12, 0.0], KN).is_ok());
        let e = FaultyNan.prop_changed(&mut [2e12, 0.0], KN).unwrap_err();
        assert!(e.contains("at most 1e12"), "{e}");
        assert!(FaultyNan.prop_changed(&mut [2e12, 0.0], TRIGGER).is_ok());
    }
}
