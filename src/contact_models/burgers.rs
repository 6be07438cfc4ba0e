//! PFC's `burger` model (reference §6.6; alias `burgers`) and the
//! generalized `gburgers` model (one Maxwell element in series with up to 16
//! Kelvin elements), in the normal and the shear direction.
//!
//! Law, per step (thesis §4.2.1 eqs. 54–67 and appendix A's
//! `forceDisplacementLaw`; the chain algebra is in [`rpfc_burgers::chain`]):
//! 1. Overlap δ = g_r − g (g_r = `rgap`); the contact is active while
//!    g ≤ g_r and its whole state is reset when it becomes inactive.
//! 2. Normal increment Δuₙ = δ − δ_prev (δ_prev = 0 when the contact is new
//!    or was reset, so a contact created overlapped feels its overlap at
//!    once, as in appendix A).
//! 3. Shear increment Δuₛ = −c·Δδₛ with the activation correction c of the
//!    first active step (as `linear`: c = −δ/Δδₙ, 1 when that is negative,
//!    at most 1).
//! 4. Each direction's chain gives the new force from (f, u_k, Δu, Δt) by
//!    the scheme of `*_scheme`: 0 = PFC central differences (default), 1 =
//!    the exact solution for a rate constant within the step.
//! 5. `*_mode 1`: a tensile normal force is set to 0 (scheme 0 updates the
//!    Kelvin part with the clipped force, as appendix A does).
//! 6. Shear: |Fₛ| ≤ μ·max(Fₙ, 0) when strength may fail (sliding, with
//!    `slip_change` events); the Kelvin part keeps the update of the trial
//!    force (appendix A updates it before the limit).
//!
//! Zero values mean the element is absent (see [`rpfc_burgers::chain`]); negative
//! values are refused when set; a direction whose values are all zero is an
//! error when cycling starts. Timestep stiffness: 1/C of thesis eq. 66 for
//! the current Δt, in each direction (≤ K_m when there is a Maxwell spring;
//! finite for pure Kelvin and dashpot chains). With scheme 0 the law raises
//! a warning when a chain's fastest relaxation rate p_max has p_max·Δt/2 > 1
//! (central differences ring there; a chain without a spring rings at any Δt).
//!
//! Energies (`model energy on`): `estrain` the energy stored in the springs
//! (f²/2 over the spring compliance plus K u²/2 per Kelvin element),
//! `eslip` the work of frictional sliding and of the tension cut-off,
//! `edashpot` the rest of the work done on the contact (its dashpots):
//! per step W = ½(F_old + F_new)·Δu in each direction, edashpot += W − ΔE −
//! slip work.
//!
//! The two models share all code; `gburgers` with one Kelvin element gives
//! bit-identical results to `burger` for both schemes.
//!
//! Speed: for chains of one Kelvin element the step is linear in (force,
//! Kelvin displacement, increment), so its six coefficients per direction
//! are derived slots of the row ([`rpfc_burgers::burger::Layout::coef`]),
//! computed at the first step with a new timestep or after any property
//! change (`set_prop` clears them); each step is then six multiply-adds
//! per direction (`burger` costs about 1.25× `linear` per contact-step on
//! the peer bed). Longer lists take the general path each step.

use super::{
    event, ContactModel, FdInput, FdOutput, InheritRule, PropDef, PropKind, PropValue, Stiffness,
};
use rpfc_burgers::burger::{self as law, burger_slot as bs, gburgers_slot as gs};
use rpfc_burgers::chain::{SpectralCache, MAX_KELVIN};
use std::sync::Arc;

/// One of the two models: its names, property table and the law's layout.
#[derive(Debug)]
struct Layout {
    name: &'static str,
    prefix: &'static str,
    props: fn() -> &'static [PropDef],
    slots: usize,
    law: law::Layout,
    help: &'static str,
}

#[allow(clippy::too_many_arguments)]
const fn p(
    name: &'static str,
    alias: &'static str,
    kind: PropKind,
    offset: usize,
    read_only: bool,
    inherit: Option<InheritRule>,
    min: Option<f64>,
    max: Option<f64>,
    help: &'static str,
) -> PropDef {
    PropDef {
        alias,
        read_only,
        inherit,
        min,
        max,
        ..PropDef::new(name, kind, offset, help)
    }
}

use PropKind::*;
const NONNEG: Option<f64> = Some(0.0);

/// `burger`'s property table: the one of `rpfc_burgers::burger`, shared with
/// plugins that extend the model (`burgerfcap`).
fn burger_props() -> &'static [PropDef] {
    static T: std::sync::OnceLock<Vec<PropDef>> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        law::BURGER_PROPS
            .iter()
            // SAFETY: the table's strings are C string literals.
            .map(|p| unsafe { super::plugin::prop_def(p) }.expect("the built-in table is valid"))
            .collect()
    })
}

fn gburgers_props() -> &'static [PropDef] {
    GBURGERS_PROPS
}

const LIST: PropKind = List(MAX_KELVIN);
static GBURGERS_PROPS: &[PropDef] = &[
    p(
        "gb_knm",
        "",
        Real,
        gs::KNM,
        false,
        None,
        NONNEG,
        None,
        "normal Maxwell stiffness (0: rigid)",
    ),
    p(
        "gb_cnm",
        "",
        Real,
        gs::CNM,
        false,
        None,
        NONNEG,
        None,
        "normal Maxwell viscosity (0: rigid)",
    ),
    p(
        "gb_ksm",
        "",
        Real,
        gs::KSM,
        false,
        None,
        NONNEG,
        None,
        "shear Maxwell stiffness (0: rigid)",
    ),
    p(
        "gb_csm",
        "",
        Real,
        gs::CSM,
        false,
        None,
        NONNEG,
        None,
        "shear Maxwell viscosity (0: rigid)",
    ),
    p(
        "gb_knk",
        "",
        LIST,
        gs::KNK,
        false,
        None,
        NONNEG,
        None,
        "normal Kelvin stiffnesses, one per element (up to 16)",
    ),
    p(
        "gb_cnk",
        "",
        LIST,
        gs::CNK,
        false,
        None,
        NONNEG,
        None,
        "normal Kelvin viscosities (as many as gb_knk)",
    ),
    p(
        "gb_ksk",
        "",
        LIST,
        gs::KSK,
        false,
        None,
        NONNEG,
        None,
        "shear Kelvin stiffnesses (up to 16)",
    ),
    p(
        "gb_csk",
        "",
        LIST,
        gs::CSK,
        false,
        None,
        NONNEG,
        None,
        "shear Kelvin viscosities (as many as gb_ksk)",
    ),
    p(
        "fric",
        "gb_fric",
        Real,
        gs::FRIC,
        false,
        Some(InheritRule::Min),
        NONNEG,
        None,
        "friction coefficient",
    ),
    p(
        "gb_mode",
        "",
        Integer,
        gs::MODE,
        false,
        None,
        Some(0.0),
        Some(1.0),
        "0 tension allowed, 1 no tension",
    ),
    p(
        "gb_scheme",
        "",
        Integer,
        gs::SCHEME,
        false,
        None,
        Some(0.0),
        Some(1.0),
        "0 PFC central differences, 1 exact for a constant rate within the step (stiff-safe)",
    ),
    p(
        "rgap",
        "",
        Real,
        gs::RGAP,
        false,
        None,
        None,
        None,
        "reference gap: active while gap <= rgap",
    ),
    p(
        "gb_force",
        "",
        Vector,
        gs::FORCE,
        true,
        None,
        None,
        None,
        "force (Fn compression positive, Fs)",
    ),
    p(
        "gb_slip",
        "",
        Boolean,
        gs::SLIP,
        true,
        None,
        None,
        None,
        "sliding state",
    ),
];

const BURGER_HELP: &str = "burger (alias burgers): PFC's Burger model. In each direction a Kelvin element \
(K_k || C_k) in series with a Maxwell element (K_m - C_m): bur_knk bur_cnk bur_knm bur_cnm (normal), \
bur_ksk bur_csk bur_ksm bur_csm (shear); Coulomb sliding |Fs| <= fric*max(Fn,0) (fric, also bur_fric); \
bur_mode 0 allows tension, 1 clips it; rgap (active while gap <= rgap). \
bur_scheme 0 (default): PFC central differences (thesis eqs. 57-67, appendix A); it rings when the chain's \
fastest relaxation rate p_max has p_max*dt/2 > 1 (a warning names the parameters and 2/p_max). \
bur_scheme 1: exact solution for a constant rate within the step, stable for any dt. \
Zero means absent: K_m = 0 or C_m = 0 makes that Maxwell member rigid; a Kelvin element with C_k = 0 \
is a plain spring K_k, with K_k = 0 a plain dashpot C_k, with both 0 it is removed (so Kelvin values 0 \
give a Maxwell model, Maxwell values 0 a Kelvin model; a deliberate discontinuity at zero). Negative \
values are refused; a direction with all values 0 is an error when cycling starts. The normal increment \
is the change of overlap since the last step (0 before the first), state reset when inactive. \
Read-only: bur_force, bur_slip. Energies: estrain, eslip, edashpot. Source: reference 6.6, thesis 4.2.1.";

const GBURGERS_HELP: &str = "gburgers: generalized Burgers model, one Maxwell element (gb_knm gb_cnm; shear \
gb_ksm gb_csm) in series with n Kelvin elements per direction, 0 <= n <= 16: list properties gb_knk gb_cnk \
(normal) and gb_ksk gb_csk (shear) take as many numbers as follow the keyword, e.g. \
'contact property gb_knk 4.7e7 4.6e6 1.4e6 5.5e5 0.29 gb_cnk 1.3e4 9.6e3 1.28e5 1.5e7 1.1e6' \
(or a rhai array through [expr]); each K list needs a C list of the same length. Otherwise as burger: \
fric (gb_fric), gb_mode, gb_scheme 0 (PFC central differences) or 1 (exact, stiff-safe), rgap, read-only \
gb_force gb_slip, the same zero-means-absent rules. With one Kelvin element it reproduces burger exactly.";

static BURGER: Layout = Layout {
    name: "burger",
    prefix: "bur",
    props: burger_props,
    slots: bs::COUNT,
    law: law::BURGER,
    help: BURGER_HELP,
};

static GBURGERS: Layout = Layout {
    name: "gburgers",
    prefix: "gb",
    props: gburgers_props,
    slots: gs::COUNT,
    law: law::GBURGERS,
    help: GBURGERS_HELP,
};

/// The `burger` or `gburgers` model (one type, two slot layouts).
#[derive(Clone, Debug)]
pub struct Burgers {
    lay: &'static Layout,
    cache: Arc<SpectralCache>,
}

const DIR_NAMES: [&str; 2] = ["normal", "shear"];

impl Burgers {
    /// The law with this model's layout read at run time (`gburgers`),
    /// kept out of the force loop.
    #[inline(never)]
    fn step_by_layout(&self, s: &mut [f64], inp: &law::StepIn) -> law::StepOut {
        law::step(&self.lay.law, &self.cache, s, inp)
    }
    /// PFC's `burger` model.
    pub fn burger() -> Burgers {
        Burgers {
            lay: &BURGER,
            cache: Arc::default(),
        }
    }
    /// The generalized `gburgers` model.
    pub fn gburgers() -> Burgers {
        Burgers {
            lay: &GBURGERS,
            cache: Arc::default(),
        }
    }

    /// Names of the properties of direction `d` (for messages).
    fn dir_props(&self, d: usize) -> String {
        let dl = &self.lay.law.dir[d];
        // Scalars sit at their offset, list values one after the count slot.
        let name = |off: usize| {
            let ps = (self.lay.props)();
            ps.iter()
                .find(|p| p.offset == off)
                .or_else(|| {
                    ps.iter()
                        .find(|p| matches!(p.kind, PropKind::List(_)) && p.offset + 1 == off)
                })
                .map(|p| p.name)
                .unwrap_or("?")
        };
        format!(
            "{} {} {} {}",
            name(dl.kk),
            name(dl.ck),
            name(dl.km),
            name(dl.cm)
        )
    }
}

impl ContactModel for Burgers {
    fn name(&self) -> &'static str {
        self.lay.name
    }
    fn props(&self) -> &'static [PropDef] {
        (self.lay.props)()
    }
    fn slots(&self) -> usize {
        self.lay.slots
    }
    fn energies(&self) -> &'static [&'static str] {
        &["estrain", "eslip", "edashpot"]
    }
    fn events(&self) -> &'static [&'static str] {
        &["contact_activated", "slip_change"]
    }
    fn help(&self) -> &'static str {
        self.lay.help
    }
    fn init(&self, s: &mut [f64]) {
        s.iter_mut().for_each(|v| *v = 0.0);
        law::refresh(&self.lay.law, s);
    }
    fn set_prop(&self, s: &mut [f64], idx: usize, v: &PropValue) -> Result<(), String> {
        super::set_prop_generic((self.lay.props)(), s, idx, v)?;
        law::refresh(&self.lay.law, s);
        Ok(())
    }
    fn validate(&self, s: &[f64]) -> Result<(), String> {
        for dl in &self.lay.law.dir {
            if let Some((ka, ca)) = dl.counts {
                let (a, b) = dl.counts(s);
                if a > 0 && b > 0 && a != b {
                    let name = |o: usize| {
                        (self.lay.props)()
                            .iter()
                            .find(|p| p.offset == o)
                            .map(|p| p.name)
                            .unwrap_or("?")
                    };
                    return Err(format!(
                        "{} has {a} values but {} has {b}; give both lists the same length (one value per Kelvin element, set both in one command to change their length)",
                        name(ka),
                        name(ca)
                    ));
                }
            }
        }
        Ok(())
    }
    fn check(&self, s: &[f64]) -> Result<(), String> {
        for (d, dl) in self.lay.law.dir.iter().enumerate() {
            let (a, b) = dl.counts(s);
            if a != b {
                self.validate(s)?;
                let names = self.dir_props(d);
                let mut it = names.split(' ');
                return Err(format!(
                    "{} has {a} values but {} has {b}; each Kelvin element needs a stiffness and a viscosity",
                    it.next().unwrap_or("?"),
                    it.next().unwrap_or("?")
                ));
            }
        }
        if let Some(d) = law::rigid_direction(&self.lay.law, s) {
            return Err(format!(
                "the {} chain is rigid: {} are all 0 (a zero value means that element is absent); set at least one of them",
                DIR_NAMES[d],
                self.dir_props(d)
            ));
        }
        Ok(())
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        s[self.lay.law.rgap]
    }
    #[inline]
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        gap <= s[self.lay.law.rgap]
    }
    #[inline(always)]
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        let step_in = law::StepIn {
            gap: inp.gap,
            dn: inp.dn,
            ds: inp.ds,
            dt: inp.dt,
            activated: inp.activated,
            can_fail: inp.can_fail,
            track_energy: inp.track_energy,
        };
        // `burger`'s layout as a constant: its offsets fold into the law, one
        // length check replaces the per-slot bounds checks, and its step is
        // inlined into the force loop; other layouts step out of line.
        let r = if std::ptr::eq(self.lay, &BURGER) {
            law::step(&law::BURGER, &self.cache, &mut s[..bs::COUNT], &step_in)
        } else {
            self.step_by_layout(s, &step_in)
        };
        // The law's slip bits are the host's (both follow PFC's slip_change).
        out.events |= r.events;
        if r.rings {
            out.events |= event::WARN;
        }
        out.fn_ = r.fn_;
        out.fs = r.fs;
        out.moment = 0.0;
    }
    fn deactivate(&self, s: &mut [f64]) {
        law::reset(&self.lay.law, s);
    }
    #[inline]
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        let [kn, ks] = law::stiffness(&self.lay.law, s, dt);
        Stiffness { kn, ks, kr: 0.0 }
    }
    fn warning(&self, s: &[f64], dt: f64) -> Option<String> {
        if s[self.lay.law.scheme] != 0.0 {
            return None;
        }
        for d in 0..2 {
            let pm = s[self.lay.law.pmax + d];
            if pm * dt > 2.0 {
                let p = self.lay.law.dir[d].params(s);
                let limit = if pm.is_finite() {
                    format!("it stops ringing below 2/p_max = {:.4e}", 2.0 / pm)
                } else {
                    "a chain without a spring (no instantaneous elasticity) rings at any timestep"
                        .to_string()
                };
                return Some(format!(
                    "{}: the {} chain ({}) has fastest relaxation rate p_max = {:.4e} 1/s; at the timestep {:e}, p_max*dt/2 = {:.3e} > 1, so {}_scheme 0 (PFC central differences) rings, and coupled to a body's inertia it can become unstable; {limit}. Use {}_scheme 1 (exact, stable for any timestep) or a smaller timestep.",
                    self.lay.name,
                    DIR_NAMES[d],
                    p.describe(),
                    pm,
                    dt,
                    pm * dt / 2.0,
                    self.lay.prefix,
                    self.lay.prefix
                ));
            }
        }
        None
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["burger"]
    }
    fn force_part(&self, s: &[f64], _c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        let f = self.lay.law.force;
        (idx == 0).then(|| [s[f], s[f + 1], 0.0])
    }
    fn series(&self, s: &[f64]) -> Option<super::Series> {
        let (force, spring_energy, kelvin_energy, kelvin_stretch) = law::series(&self.lay.law, s);
        Some(super::Series {
            force,
            spring_energy,
            kelvin_energy,
            kelvin_stretch,
        })
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0 => law::strain(&self.lay.law, s),
            1 => s[self.lay.law.eslip],
            2 => s[self.lay.law.edash],
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(m: &Burgers) -> Vec<f64> {
        let mut s = vec![0.0; m.slots()];
        m.init(&mut s);
        s
    }
    fn set(m: &Burgers, s: &mut [f64], name: &str, v: PropValue) {
        let i = super::super::find_prop(m.props(), name).unwrap();
        m.set_prop(s, i, &v).unwrap();
    }

    /// Step `k` of a closing, shearing loading (moves `gap` on).
    fn loading(k: usize, gap: &mut f64, dt: f64, track_energy: bool) -> FdInput {
        let dn = -1e-7 * (1.0 + (k as f64 * 0.1).sin());
        *gap += dn;
        FdInput {
            gap: *gap,
            dn,
            ds: 3e-8 * (k as f64 * 0.07).cos(),
            dt,
            m_eff: 1.0,
            activated: k == 0,
            can_fail: true,
            track_energy,
            ..Default::default()
        }
    }

    fn same_force(a: &FdOutput, b: &FdOutput, what: &str) {
        assert_eq!(a.fn_.to_bits(), b.fn_.to_bits(), "{what}");
        assert_eq!(a.fs.to_bits(), b.fs.to_bits(), "{what}");
    }

    #[test]
    fn gburgers_with_one_kelvin_is_burger_bit_for_bit() {
        for scheme in [0, 1] {
            let b = Burgers::burger();
            let g = Burgers::gburgers();
            let mut sb = row(&b);
            let mut sg = row(&g);
            for (n, v) in [
                ("bur_knk", 5e5),
                ("bur_cnk", 2e3),
                ("bur_knm", 1e6),
                ("bur_cnm", 1e4),
            ] {
                set(&b, &mut sb, n, PropValue::Real(v));
                set(
                    &b,
                    &mut sb,
                    &n.replace("bur_kn", "bur_ks").replace("bur_cn", "bur_cs"),
                    PropValue::Real(v / 2.0),
                );
            }
            set(&b, &mut sb, "fric", PropValue::Real(0.3));
            set(&b, &mut sb, "bur_scheme", PropValue::Int(scheme));
            for (n, v) in [
                ("gb_knm", 1e6),
                ("gb_cnm", 1e4),
                ("gb_ksm", 5e5),
                ("gb_csm", 5e3),
            ] {
                set(&g, &mut sg, n, PropValue::Real(v));
            }
            set(&g, &mut sg, "gb_knk", PropValue::List(vec![5e5]));
            set(&g, &mut sg, "gb_cnk", PropValue::List(vec![2e3]));
            set(&g, &mut sg, "gb_ksk", PropValue::List(vec![2.5e5]));
            set(&g, &mut sg, "gb_csk", PropValue::List(vec![1e3]));
            set(&g, &mut sg, "gb_fric", PropValue::Real(0.3));
            set(&g, &mut sg, "gb_scheme", PropValue::Int(scheme));
            assert!(b.check(&sb).is_ok() && g.check(&sg).is_ok());
            let mut gap = 0.0;
            for k in 0..200 {
                let inp = loading(k, &mut gap, 1e-4, true);
                let (mut ob, mut og) = (FdOutput::default(), FdOutput::default());
                b.force_displacement(&mut sb, &inp, &mut ob);
                g.force_displacement(&mut sg, &inp, &mut og);
                same_force(&ob, &og, &format!("scheme {scheme} step {k}"));
                for e in 0..3 {
                    assert_eq!(b.energy(&sb, e).to_bits(), g.energy(&sg, e).to_bits());
                }
            }
        }
    }

    #[test]
    fn cached_step_coefficients_follow_property_and_timestep_changes() {
        // `burger` (one Kelvin element: cached coefficients) against
        // `gburgers` with the same chains plus a removed second element
        // (all zero: the direct path every step), through a property
        // change at step 40 and timestep changes at steps 80 and 81: the
        // forces agree to rounding (stale coefficients would be off by
        // tens of per cent after step 40), in both schemes.
        for scheme in [0, 1] {
            let b = Burgers::burger();
            let g = Burgers::gburgers();
            let (mut sb, mut sg) = (row(&b), row(&g));
            for (n, v) in [
                ("bur_knk", 5e5),
                ("bur_cnk", 2e3),
                ("bur_knm", 1e6),
                ("bur_cnm", 1e4),
                ("bur_ksk", 2e5),
                ("bur_csk", 1e3),
                ("bur_ksm", 4e5),
                ("bur_csm", 1e4),
                ("fric", 0.5),
            ] {
                set(&b, &mut sb, n, PropValue::Real(v));
            }
            set(&b, &mut sb, "bur_scheme", PropValue::Int(scheme));
            for (n, v) in [
                ("gb_knm", 1e6),
                ("gb_cnm", 1e4),
                ("gb_ksm", 4e5),
                ("gb_csm", 1e4),
                ("gb_fric", 0.5),
            ] {
                set(&g, &mut sg, n, PropValue::Real(v));
            }
            for (n, v) in [
                ("gb_knk", [5e5, 0.0]),
                ("gb_cnk", [2e3, 0.0]),
                ("gb_ksk", [2e5, 0.0]),
                ("gb_csk", [1e3, 0.0]),
            ] {
                set(&g, &mut sg, n, PropValue::List(v.to_vec()));
            }
            set(&g, &mut sg, "gb_scheme", PropValue::Int(scheme));
            let (mut gap, mut dt) = (0.0, 1e-4);
            let mut fmax = 0.0f64;
            for k in 0..120 {
                if k == 40 {
                    set(&b, &mut sb, "bur_knm", PropValue::Real(3e6));
                    set(&g, &mut sg, "gb_knm", PropValue::Real(3e6));
                }
                dt = match k {
                    80 => 3e-5,
                    81 => 2e-5,
                    _ => dt,
                };
                let inp = loading(k, &mut gap, dt, false);
                let (mut ob, mut og) = (FdOutput::default(), FdOutput::default());
                b.force_displacement(&mut sb, &inp, &mut ob);
                g.force_displacement(&mut sg, &inp, &mut og);
                fmax = fmax.max(og.fn_.abs()).max(og.fs.abs());
                let tol = 1e-12 * fmax;
                assert!(
                    (ob.fn_ - og.fn_).abs() <= tol && (ob.fs - og.fs).abs() <= tol,
                    "scheme {scheme} step {k}: ({}, {}) vs ({}, {})",
                    ob.fn_,
                    ob.fs,
                    og.fn_,
                    og.fs
                );
                // Cached from the second step at one timestep on.
                let cached = !matches!(k, 0 | 40 | 80 | 81);
                assert_eq!(sb[bs::COEF] == dt, cached, "step {k}");
            }
            assert!(fmax > 0.1, "the contact was loaded: {fmax}");
        }
    }

    #[test]
    fn rigid_chain_and_list_lengths_are_errors() {
        let b = Burgers::burger();
        let s = row(&b);
        let e = b.check(&s).unwrap_err();
        assert!(
            e.contains("normal chain is rigid") && e.contains("bur_knk"),
            "{e}"
        );
        let g = Burgers::gburgers();
        let mut s = row(&g);
        set(&g, &mut s, "gb_knk", PropValue::List(vec![1.0, 2.0]));
        set(&g, &mut s, "gb_cnk", PropValue::List(vec![1.0]));
        let e = g.validate(&s).unwrap_err();
        assert!(e.contains("gb_knk has 2 values but gb_cnk has 1"), "{e}");
        let i = super::super::find_prop(g.props(), "gb_knk").unwrap();
        let e = g
            .set_prop(&mut s, i, &PropValue::List(vec![1.0; 17]))
            .unwrap_err();
        assert!(e.contains("at most 16"), "{e}");
        let e = g
            .set_prop(&mut s, i, &PropValue::List(vec![1.0, -1.0]))
            .unwrap_err();
        assert!(e.contains(">= 0"), "{e}");
    }

    #[test]
    fn sliding_limits_shear_and_raises_slip_events() {
        for scheme in [0, 1] {
            let b = Burgers::burger();
            let mut s = row(&b);
            for (n, v) in [("bur_knm", 1e6), ("bur_ksm", 1e6), ("fric", 0.2)] {
                set(&b, &mut s, n, PropValue::Real(v));
            }
            set(&b, &mut s, "bur_scheme", PropValue::Int(scheme));
            // Overlap 1e-4 (Fn = 100 N), then shear until |Fs| reaches 0.2·Fn.
            let mut inp = FdInput {
                gap: -1e-4,
                dn: -1e-4,
                dt: 1e-5,
                m_eff: 1.0,
                activated: true,
                can_fail: true,
                ..Default::default()
            };
            let mut events = Vec::new();
            for k in 0..30 {
                inp.ds = if k < 20 { 2e-6 } else { -2e-6 };
                let mut o = FdOutput::default();
                b.force_displacement(&mut s, &inp, &mut o);
                inp.activated = false;
                inp.dn = 0.0;
                assert!(o.fs.abs() <= 0.2 * o.fn_ * (1.0 + 1e-15), "step {k}");
                events.push(o.events);
            }
            let starts = events
                .iter()
                .filter(|&&e| e & event::SLIP_START != 0)
                .count();
            let ends = events.iter().filter(|&&e| e & event::SLIP_END != 0).count();
            assert_eq!((starts, ends), (1, 1), "scheme {scheme}: {events:?}");
            assert!(s[bs::ESLIP] == 0.0, "energy tracking was off");
        }
    }
}
