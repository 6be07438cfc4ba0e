//! `rlinear`: a linear spring with Coulomb friction as an rpfc contact-model
//! plugin written in Rust — the smallest complete model, meant to be copied.
//!
//! The law is PFC's `linear` model (reference §6.1) without dashpots,
//! reference gap or `lin_mode`:
//! * active while gap ≤ 0, with overlap δ = −gap;
//! * Fₙ = kₙ·δ (never tension);
//! * Fₛ ← Fₛ − c·kₛ·Δδₛ, where c is the fraction of the step spent in
//!   contact on the step the contact becomes active (c = −δ/Δδₙ, 1 when
//!   negative, at most 1; c = 1 on every later step);
//! * |Fₛ| ≤ fric·Fₙ (sliding; `slip_change` events on each transition).
//!
//! Build and load:
//! ```text
//! cargo build --release -p rpfc-example-linear
//! rpfc> program load contactmodelmechanical 'target/release/librlinear.so'
//! rpfc> contact cmat default model rlinear property kn 1e6 ks 1e6 fric 0.5
//! ```
//! (`librlinear.dylib` on macOS, `rlinear.dll` on Windows.) See
//! `plugins/README.md` for the whole authoring guide.

use rpfc_plugin::{event, export_models, inherit, FdIn, FdOut, Model, PropDesc, Str};
use std::ffi::CStr;

/// The slot row of one contact: the properties at the offsets of
/// [`RLinear::PROPS`], then the model's state. The read-only property
/// `rl_force` is the state itself (Fₙ, Fₛ), as `lin_force` is in PFC.
mod slot {
    pub const KN: usize = 0;
    pub const KS: usize = 1;
    pub const FRIC: usize = 2;
    /// `rl_force`: two slots, Fₙ then Fₛ (the shear force is the state).
    pub const FN: usize = 3;
    pub const FS: usize = 4;
    /// State: 1 while sliding.
    pub const SLIP: usize = 5;
    /// State: slip energy accumulated so far.
    pub const ESLIP: usize = 6;
    pub const COUNT: u32 = 7;
}

/// The model. It has no shared parameters, so the instance is empty.
pub struct RLinear;

impl Model for RLinear {
    const NAME: &'static CStr = c"rlinear";
    const HELP: &'static CStr = c"rlinear: linear spring with Coulomb friction (PFC linear, no dashpots): \
        active while gap <= 0; Fn = kn*overlap >= 0; Fs -= ks*ds; |Fs| <= fric*Fn. \
        kn, ks inherit (series), fric inherits (minimum). Example plugin (plugins/examples/rust-linear).";
    const SLOTS: u32 = slot::COUNT;
    const PROPS: &'static [PropDesc] = &[
        PropDesc::real(c"kn", slot::KN as u32)
            .min(0.0)
            .inherit(inherit::SERIES)
            .help(c"normal stiffness [force/length]"),
        PropDesc::real(c"ks", slot::KS as u32)
            .min(0.0)
            .inherit(inherit::SERIES)
            .help(c"shear stiffness [force/length]"),
        PropDesc::real(c"fric", slot::FRIC as u32)
            .min(0.0)
            .inherit(inherit::MIN)
            .help(c"friction coefficient"),
        PropDesc::vector(c"rl_force", slot::FN as u32)
            .read_only()
            .help(c"contact force (Fn compression positive, Fs)"),
    ];
    // Index 0 and 1 are what `energy(idx)` receives.
    const ENERGIES: &'static [Str] = &[Str::new(c"estrain"), Str::new(c"eslip")];

    fn new() -> Self {
        RLinear
    }

    fn activity_distance(&self, _s: &[f64]) -> f64 {
        0.0 // the host keeps contacts with gap <= 0 (plus its own margin)
    }

    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        // The model decides activity on every call.
        if inp.gap > 0.0 {
            self.deactivate(s);
            return Ok(FdOut::default()); // no force, active = 0
        }
        let (kn, ks) = (s[slot::KN], s[slot::KS]);
        let overlap = -inp.gap;

        // Fraction of this step spent in contact, on the first active step.
        let mut c = 1.0;
        if inp.was_active == 0 && inp.dn != 0.0 {
            c = -overlap / inp.dn;
            if c < 0.0 {
                c = 1.0;
            }
            c = c.min(1.0);
        }

        let fnl = (kn * overlap).max(0.0);
        let trial = s[slot::FS] - c * ks * inp.ds;
        let mut fs = trial;
        let was_slip = s[slot::SLIP] != 0.0;
        let mut slip = false;
        if inp.can_fail != 0 {
            let fmax = s[slot::FRIC] * fnl;
            if trial.abs() > fmax {
                fs = fmax * trial.signum();
                slip = true;
            }
        }
        let mut out = FdOut {
            fn_: fnl,
            fs,
            active: 1,
            ..FdOut::default()
        };
        if slip != was_slip {
            out.events |= if slip {
                event::SLIP_START
            } else {
                event::SLIP_END
            };
        }
        // Slip energy: the shear force times the slip part of the increment.
        if inp.track_energy != 0 && slip && ks > 0.0 {
            s[slot::ESLIP] += fs.abs() * (trial - fs).abs() / ks;
        }
        s[slot::FN] = fnl;
        s[slot::FS] = fs;
        s[slot::SLIP] = if slip { 1.0 } else { 0.0 };
        Ok(out)
    }

    fn deactivate(&self, s: &mut [f64]) {
        // Forces and sliding reset; the accumulated slip energy stays.
        s[slot::FN] = 0.0;
        s[slot::FS] = 0.0;
        s[slot::SLIP] = 0.0;
    }

    fn stiffness(&self, s: &[f64], _dt: f64) -> [f64; 3] {
        [s[slot::KN], s[slot::KS], 0.0]
    }

    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        let half = |f: f64, k: f64| if k > 0.0 { f * f / (2.0 * k) } else { 0.0 };
        match idx {
            0 => half(s[slot::FN], s[slot::KN]) + half(s[slot::FS], s[slot::KS]),
            1 => s[slot::ESLIP],
            _ => 0.0,
        }
    }
}

export_models!("rlinear-example", RLinear);

#[cfg(test)]
mod tests {
    //! The trait methods called directly on a hand-made row, as a model
    //! author would test them before loading the library into rpfc.
    use super::*;

    fn row(kn: f64, ks: f64, fric: f64) -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT as usize];
        s[slot::KN] = kn;
        s[slot::KS] = ks;
        s[slot::FRIC] = fric;
        s
    }

    fn step(s: &mut [f64], gap: f64, dn: f64, ds: f64, was_active: bool) -> FdOut {
        let inp = FdIn {
            gap,
            dn,
            ds,
            dt: 1e-3,
            was_active: was_active as u32,
            track_energy: 1,
            ..FdIn::default()
        };
        RLinear.force_displacement(s, &inp).unwrap()
    }

    #[test]
    fn normal_force_is_kn_times_overlap_and_never_tension() {
        let mut s = row(1e6, 5e5, 0.5);
        let o = step(&mut s, -1e-3, -1e-3, 0.0, true);
        assert_eq!(o.active, 1);
        assert!((o.fn_ - 1e3).abs() < 1e-9);
        assert!((RLinear.energy(&s, 0) - 1e3 * 1e3 / 2e6).abs() < 1e-12);
        let o = step(&mut s, 1e-4, 1.1e-3, 0.0, true);
        assert_eq!(o, FdOut::default());
        assert_eq!(s[slot::FN], 0.0);
    }

    #[test]
    fn first_step_shear_uses_the_fraction_in_contact() {
        // Closed by 4e-4 in a step that ends 1e-4 into contact: c = 1/4.
        let mut s = row(1e6, 1e6, 10.0);
        let o = step(&mut s, -1e-4, -4e-4, 1e-4, false);
        assert!((o.fs + 0.25 * 1e6 * 1e-4).abs() < 1e-9);
        // Later steps take the whole increment.
        let o = step(&mut s, -1e-4, 0.0, 1e-4, true);
        assert!((o.fs + 1.25 * 1e6 * 1e-4).abs() < 1e-9);
    }

    #[test]
    fn shear_is_capped_by_friction_with_events() {
        let mut s = row(1e6, 1e6, 0.1);
        let o = step(&mut s, -1e-3, 0.0, -1e-3, true); // trial 1000 > 0.1·1000
        assert!((o.fs - 100.0).abs() < 1e-9);
        assert_eq!(o.events, event::SLIP_START);
        assert!(RLinear.energy(&s, 1) > 0.0);
        let o = step(&mut s, -1e-3, 0.0, 1e-5, true); // unloads: sticks again
        assert!((o.fs - 90.0).abs() < 1e-9);
        assert_eq!(o.events, event::SLIP_END);
        assert_eq!(s[slot::SLIP], 0.0);
    }

    #[test]
    fn the_entry_symbol_describes_the_model() {
        let p = unsafe { &*rpfc_contact_plugin_v1() };
        assert_eq!((p.abi_version, p.dim, p.n_models), (1, 2, 1));
        let m = unsafe { &*p.models };
        assert_eq!(unsafe { CStr::from_ptr(m.name.0) }, c"rlinear");
        assert_eq!((m.n_slots, m.n_props, m.n_energies), (7, 4, 2));
    }
}
