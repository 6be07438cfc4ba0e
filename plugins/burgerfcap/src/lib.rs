//! `burgerfcap`: the liquid bridge–Burgers contact model of the seed thesis
//! (§4.2.2, eqs. 68–73, and its appendix A, `ContactModelburgerfcap`) as an
//! rpfc contact-model plugin.
//!
//! # The model
//! The normal force is the sum of two parts (compression positive, so the
//! capillary attraction is negative):
//!
//! * the **Burgers part**: rpfc's built-in `burger` model, i.e.
//!   [`rpfc_burgers::burger::step`] on the [`rpfc_burgers::burger::BURGER`]
//!   layout (same properties, same PFC central-difference scheme and the
//!   exact `bur_scheme 1`), which also gives the whole shear force and its
//!   friction limit;
//! * the **capillary part**: a liquid bridge on the normal direction only
//!   (Richefeu et al. 2006/2008, Lian et al. 1993, as the thesis quotes them).
//!
//! `cap_compat` selects the capillary law:
//!
//! * `0` (default): the published law of eqs. 68–73, with the bridge volume
//!   of appendix A's 3D branch (the fluid layers of the grains as spheres).
//!   A facet has no curvature and no fluid layer: it is treated as the
//!   mirror image of the ball (R₂ = R₁ in eqs. 70 and 73), the volume comes
//!   from the ball's own layer and the creation distance is the ball's layer
//!   thickness R₁·φ.
//! * `1`: appendix A's code as printed for PFC2D (its `TWOD` branch), with
//!   its dimensional inconsistencies, kept to reproduce the thesis.
//!
//! Every formula, every difference between the two modes and every place
//! where both modes depart from the printed code is listed in
//! the model's `HELP` text (`help burgerfcap`) and in the documentation of
//! [`bridge_published`], [`bridge_appendix_a`] and [`BurgerFcap`]'s
//! `force_displacement`.
//!
//! # The slot row
//! The row is the `burger` row ([`rpfc_burgers::burger::burger_slot`], slots
//! `0..burger_slot::COUNT`) followed by the capillary slots of [`slot`]. The
//! host stores the property values at the offsets of the property table and
//! checks their kinds and ranges; the model keeps its state in the other
//! slots.
//!
//! # Extending it
//! * A new property or state value: append a slot to [`slot`] (before
//!   [`slot::COUNT`]), add a [`PropDesc`] entry for a property, and clear
//!   [`slot::CAP_GEOM_OK`] in `prop_changed` if it changes the bridge data
//!   (it does for any property now).
//! * Another bridge law: write a function returning a [`Bridge`] (as
//!   [`bridge_published`]) and select it by a new value of `cap_compat`
//!   (raise the property's maximum) in `BurgerFcap::bridge`; the force of a
//!   bridge is [`Bridge::force`].
//! * Another viscoelastic part: use another [`rpfc_burgers::burger::Layout`]
//!   (e.g. `GBURGERS`) and move the capillary slots after its `COUNT`.
//!
//! Build and load:
//! ```text
//! cargo build --release -p burgerfcap
//! rpfc> program load contactmodelmechanical 'target/release/libburgerfcap.so'
//! rpfc> contact cmat default model burgerfcap property bur_knm 1e6 bur_ksm 1e6 ...
//! ```

#![warn(missing_docs)]

use rpfc_burgers::burger::{self as law, burger_slot as bs};
use rpfc_burgers::chain::SpectralCache;
use rpfc_plugin::{export_models, FdIn, FdOut, Model, PropDesc, Str};
use std::f64::consts::{PI, SQRT_2};
use std::ffi::CStr;

/// Slots of the capillary part, appended after the Burgers row
/// (`0..burger_slot::COUNT` is exactly the built-in `burger` row).
pub mod slot {
    use rpfc_burgers::burger::burger_slot as bs;
    /// `cap_phi`: fluid layer thickness factor φ (layer radius (1+φ)R).
    pub const CAP_PHI: usize = bs::COUNT;
    /// `cap_sten`: surface tension γ.
    pub const CAP_STEN: usize = bs::COUNT + 1;
    /// `cap_theta`: contact angle θ in degrees.
    pub const CAP_THETA: usize = bs::COUNT + 2;
    /// `cap_compat`: 0 the published law, 1 appendix A as printed.
    pub const CAP_COMPAT: usize = bs::COUNT + 3;
    /// `cap_dcreate` (read-only): bridge creation distance.
    pub const CAP_DCREATE: usize = bs::COUNT + 4;
    /// `cap_dbreak` (read-only): bridge rupture distance.
    pub const CAP_DBREAK: usize = bs::COUNT + 5;
    /// `cap_force` (read-only): capillary normal force of the last step
    /// (negative: attraction).
    pub const CAP_FORCE: usize = bs::COUNT + 6;
    /// `cap_state` (read-only): 1 while the bridge exists.
    pub const CAP_STATE: usize = bs::COUNT + 7;
    /// Bridge volume V (an area in `cap_compat 1`).
    pub const CAP_VOLUME: usize = bs::COUNT + 8;
    /// Zero-gap force f₀ (≤ 0).
    pub const CAP_F0: usize = bs::COUNT + 9;
    /// Decay length λ.
    pub const CAP_DECAY: usize = bs::COUNT + 10;
    /// 1 when the bridge data (dcreate, dbreak, V, f₀, λ) are valid for the
    /// radii in [`CAP_GEOM_R1`]/[`CAP_GEOM_R2`] and the current properties;
    /// cleared by every property change and by the host's `deactivate`.
    pub const CAP_GEOM_OK: usize = bs::COUNT + 11;
    /// Radius of end 1 the bridge data were computed for.
    pub const CAP_GEOM_R1: usize = bs::COUNT + 12;
    /// Radius of end 2 the bridge data were computed for (0: a facet).
    pub const CAP_GEOM_R2: usize = bs::COUNT + 13;
    /// 1 when the Burgers part acted at the last step (default mode: the
    /// surfaces touched; `cap_compat 1`: the contact was active). Its rising
    /// edge is the Burgers part's "activated" step.
    pub const BUR_ON: usize = bs::COUNT + 14;
    /// Slots per contact.
    pub const COUNT: usize = bs::COUNT + 15;
}

/// The constant c of eq. 73 (Richefeu et al.).
pub const DECAY_C: f64 = 0.9;

/// The geometric data of a liquid bridge (appendix A's
/// `updateEffectiveBridgeData`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bridge {
    /// Bridge volume V (`cap_compat 1`: the area of its `TWOD` branch).
    pub volume: f64,
    /// Creation distance: the bridge forms below this gap.
    pub dcreate: f64,
    /// Rupture distance δₙᵐᵃˣ.
    pub dbreak: f64,
    /// Force at zero gap (negative: attraction).
    pub f0: f64,
    /// Decay length λ.
    pub decay: f64,
}

impl Bridge {
    /// The bridge force at `gap` (eq. 72 without the rupture branch): f₀ for
    /// gap ≤ 0, f₀·exp(−gap/λ) for gap > 0 (0 when λ = 0, which is the limit
    /// of the exponential and what appendix A's `f0*exp(-gap/0)` gives).
    pub fn force(&self, gap: f64) -> f64 {
        if gap <= 0.0 {
            self.f0
        } else if self.decay > 0.0 {
            self.f0 * (-gap / self.decay).exp()
        } else {
            0.0
        }
    }
}

/// Volume of a fluid layer of thickness factor `phi` on a sphere of radius
/// `r`: (4/3)πr³((1+φ)³ − 1), written as φ(3 + 3φ + φ²) to avoid the
/// cancellation of (1+φ)³ − 1 for small φ.
fn layer_volume(r: f64, phi: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r * (phi * (3.0 + phi * (3.0 + phi)))
}

/// The published bridge (`cap_compat 0`): thesis eqs. 68–73 with the bridge
/// volume of appendix A's 3D branch.
///
/// * `r2 == 0` (a facet): mirror image, R₂ = R₁ in eqs. 70 and 73; the volume
///   is the ball's own layer and `dcreate` is the ball's layer thickness.
/// * V = Σ (4/3)πRᵢ³((1+φ)³ − 1) over the balls;
/// * dcreate = φ(R₁ + R₂) (facet: φR₁);
/// * f₀ = −2πγ cosθ √(R₁R₂) (eqs. 68–70);
/// * dbreak = (1 + θ/2) V^(1/3) (eq. 71, θ in radians);
/// * λ = (c/√2) V^(1/2) r^(−1/2) (1/R₁ + 1/R₂)^(1/2), r = max(R₁/R₂, R₂/R₁),
///   c = [`DECAY_C`] (eq. 73).
pub fn bridge_published(r1: f64, r2: f64, phi: f64, sten: f64, theta_deg: f64) -> Bridge {
    let theta = theta_deg.to_radians();
    let (ra, rb, volume, dcreate) = if r2 > 0.0 {
        (
            r1,
            r2,
            layer_volume(r1, phi) + layer_volume(r2, phi),
            (r1 + r2) * phi,
        )
    } else {
        (r1, r1, layer_volume(r1, phi), r1 * phi)
    };
    let ratio = (ra / rb).max(rb / ra);
    Bridge {
        volume,
        dcreate,
        dbreak: (1.0 + 0.5 * theta) * volume.cbrt(),
        f0: -2.0 * PI * sten * theta.cos() * (ra * rb).sqrt(),
        decay: DECAY_C / SQRT_2 * volume.sqrt() / ratio.sqrt() * (1.0 / ra + 1.0 / rb).sqrt(),
    }
}

/// Appendix A's `updateEffectiveBridgeData` as printed, `TWOD` branch
/// (`cap_compat 1`), with c = 1/R the curvatures (0 for a facet):
///
/// ```text
/// reff = 1; dcreate = V = 0; rf1 = rf2 = 0
/// if c1: reff *= r1; dcreate += r1*phi; if c2: rf1 = r1*c2;  V  = pi r1^2 (phi^2 + 2 phi)
/// if c2: reff *= r2; dcreate += r2*phi; if c1: rf2 = r2*c1;  V += pi r2^2 (phi^2 + 2 phi)
/// dbreak = pow(V, 1/3); f0 = -2 pi sten sqrt(reff)
/// decay = 0.9 sqrt(V (c1 + c2) max(rf1, rf2) / 2)
/// ```
///
/// V is an area; there is no contact angle; the radius ratio enters λ to
/// the power +1/2; against a facet f₀ = −2πγ√R₁ and λ = 0.
pub fn bridge_appendix_a(r1: f64, r2: f64, phi: f64, sten: f64) -> Bridge {
    let c1 = if r1 > 0.0 { 1.0 / r1 } else { 0.0 };
    let c2 = if r2 > 0.0 { 1.0 / r2 } else { 0.0 };
    let mut reff = 1.0;
    let mut dcreate = 0.0;
    let mut volume = 0.0;
    let (mut rf1, mut rf2) = (0.0f64, 0.0f64);
    if c1 != 0.0 {
        reff *= r1;
        dcreate += r1 * phi;
        if c2 != 0.0 {
            rf1 = r1 * c2;
        }
        volume = PI * r1 * r1 * (phi * phi + 2.0 * phi);
    }
    if c2 != 0.0 {
        reff *= r2;
        dcreate += r2 * phi;
        if c1 != 0.0 {
            rf2 = r2 * c1;
        }
        volume += PI * r2 * r2 * (phi * phi + 2.0 * phi);
    }
    let reff = reff.sqrt();
    let ratio = (c1 + c2) * rf1.max(rf2);
    Bridge {
        volume,
        dcreate,
        dbreak: volume.powf(1.0 / 3.0),
        f0: -2.0 * PI * sten * reff,
        decay: DECAY_C * (volume * ratio / 2.0).sqrt(),
    }
}

/// The model. The instance holds only the exact scheme's cache, shared by
/// all contacts (it depends on the Burgers parameters only).
#[derive(Debug, Default)]
pub struct BurgerFcap {
    cache: SpectralCache,
}

const DIR_NAMES: [&str; 2] = ["normal", "shear"];
const DIR_PROPS: [&str; 2] = [
    "bur_knk bur_cnk bur_knm bur_cnm",
    "bur_ksk bur_csk bur_ksm bur_csm",
];

impl BurgerFcap {
    /// The bridge data of the row's mode for radii `r1`, `r2`.
    fn bridge(s: &[f64], r1: f64, r2: f64) -> Bridge {
        let (phi, sten) = (s[slot::CAP_PHI], s[slot::CAP_STEN]);
        if s[slot::CAP_COMPAT] != 0.0 {
            bridge_appendix_a(r1, r2, phi, sten)
        } else {
            bridge_published(r1, r2, phi, sten, s[slot::CAP_THETA])
        }
    }

    /// The stored bridge data of a row.
    /// Computes the bridge data for these radii and keeps it in the row.
    fn store_bridge(s: &mut [f64], r1: f64, r2: f64) -> Bridge {
        let b = Self::bridge(s, r1, r2);
        s[slot::CAP_VOLUME] = b.volume;
        s[slot::CAP_DCREATE] = b.dcreate;
        s[slot::CAP_DBREAK] = b.dbreak;
        s[slot::CAP_F0] = b.f0;
        s[slot::CAP_DECAY] = b.decay;
        s[slot::CAP_GEOM_R1] = r1;
        s[slot::CAP_GEOM_R2] = r2;
        s[slot::CAP_GEOM_OK] = 1.0;
        b
    }

    /// Whether bridges can form (as `creation_distance` decides): without
    /// surface tension or fluid the model is `burger`, contacts and all.
    fn bridges(s: &[f64]) -> bool {
        s[slot::CAP_STEN] > 0.0 && s[slot::CAP_PHI] > 0.0
    }

    fn stored(s: &[f64]) -> Bridge {
        Bridge {
            volume: s[slot::CAP_VOLUME],
            dcreate: s[slot::CAP_DCREATE],
            dbreak: s[slot::CAP_DBREAK],
            f0: s[slot::CAP_F0],
            decay: s[slot::CAP_DECAY],
        }
    }

    /// Checks of single property values (also made by `validate`).
    fn check_values(s: &[f64]) -> Result<(), String> {
        for p in Self::PROPS.iter().filter(|p| p.read_only == 0) {
            let v = s[p.offset as usize];
            if !v.is_finite() {
                // SAFETY: the table's names are static C string literals.
                let name = unsafe { CStr::from_ptr(p.name.0) }.to_string_lossy();
                return Err(format!("burgerfcap: {name} is {v}; give a finite value"));
            }
        }
        let theta = s[slot::CAP_THETA];
        if !(0.0..90.0).contains(&theta) {
            return Err(format!(
                "burgerfcap: cap_theta = {theta} degrees; the contact angle must be in [0, 90) degrees \
                 (at 90 or more the liquid bridge does not attract, eq. 69: kappa = 2 pi cap_sten cos(theta))"
            ));
        }
        Ok(())
    }
}

/// Non-finite or impossible inputs are errors (the host stops the cycle and
/// names the contact) rather than NaN forces.
fn check_input(inp: &FdIn) -> Result<(), String> {
    let bad = |what: &str, v: f64| {
        Err(format!(
            "burgerfcap: contact {}: {what} is {v} (the force-displacement law needs finite inputs)",
            inp.contact_id
        ))
    };
    for (what, v) in [
        ("gap", inp.gap),
        ("normal increment dn", inp.dn),
        ("shear increment ds", inp.ds),
        ("timestep dt", inp.dt),
        ("radius r1", inp.r1),
        ("radius r2", inp.r2),
    ] {
        if !v.is_finite() {
            return bad(what, v);
        }
    }
    if inp.r1 <= 0.0 {
        return bad("radius r1 (must be positive)", inp.r1);
    }
    if inp.r2 < 0.0 {
        return bad("radius r2 (must be positive, or 0 for a facet)", inp.r2);
    }
    Ok(())
}

/// The capillary properties, appended to the built-in `burger` table.
const CAP_PROPS: [PropDesc; 8] = [
    PropDesc::real(c"cap_phi", slot::CAP_PHI as u32)
        .min(0.0)
        .help(c"fluid layer thickness factor phi: each ball's layer has radius (1+phi)R"),
    PropDesc::real(c"cap_sten", slot::CAP_STEN as u32)
        .min(0.0)
        .help(c"fluid surface tension gamma [force/length] (0: no capillary force)"),
    PropDesc::real(c"cap_theta", slot::CAP_THETA as u32)
        .default(0.0)
        .min(0.0)
        .help(c"contact angle theta in degrees, in [0, 90) (eqs. 69, 71; ignored by cap_compat 1)"),
    PropDesc::integer(c"cap_compat", slot::CAP_COMPAT as u32)
        .min(0.0)
        .max(1.0)
        .help(c"0 the published law (eqs. 68-73, 3D bridge volume), 1 appendix A's code as printed for 2D"),
    PropDesc::real(c"cap_dcreate", slot::CAP_DCREATE as u32)
        .read_only()
        .help(c"bridge creation distance (0 until the contact's first step)"),
    PropDesc::real(c"cap_dbreak", slot::CAP_DBREAK as u32)
        .read_only()
        .help(c"bridge rupture distance (0 until the contact's first step)"),
    PropDesc::real(c"cap_force", slot::CAP_FORCE as u32)
        .read_only()
        .help(c"capillary normal force (negative: attraction)"),
    PropDesc::boolean(c"cap_state", slot::CAP_STATE as u32)
        .read_only()
        .help(c"1 while the liquid bridge exists"),
];

impl Model for BurgerFcap {
    const NAME: &'static CStr = c"burgerfcap";
    const HELP: &'static CStr = c"burgerfcap: liquid bridge-Burgers model (thesis sec. 4.2.2, eqs. 68-73, \
appendix A ContactModelburgerfcap): the burger model plus a capillary liquid bridge on the normal force. \
Fn = Fn_burger + cap_force (compression positive, so the capillary attraction is negative); the shear \
force and its limit |Fs| <= fric*max(Fn_burger,0) are the Burgers part's alone. \
BURGERS PART: exactly rpfc's burger (bur_knk bur_cnk bur_knm bur_cnm bur_ksk bur_csk bur_ksm bur_csm, \
fric (also bur_fric), bur_mode, bur_scheme 0 PFC central differences / 1 exact, rgap, read-only bur_force \
bur_slip; see help burger); with cap_sten 0 the forces are burger's exactly. \
CAPILLARY PART, cap_compat 0 (default, the published law; Richefeu, El Youssoufi & Radjai 2006, \
Richefeu et al. 2008, rupture distance Lian, Thornton & Adams 1993): R1, R2 the radii; \
V = sum over the balls of (4/3) pi R^3 ((1+cap_phi)^3 - 1) (the fluid layers as spheres, appendix A's 3D \
branch); cap_dcreate = cap_phi*(R1+R2); kappa = 2 pi cap_sten cos(theta) (eq. 69); f0 = -kappa sqrt(R1 R2) \
(eqs. 68, 70); cap_dbreak = (1 + theta/2) V^(1/3) (eq. 71; theta = cap_theta in radians); \
lambda = (0.9/sqrt(2)) V^(1/2) max(R1/R2,R2/R1)^(-1/2) (1/R1 + 1/R2)^(1/2) (eq. 73). \
The bridge forms at the first step with gap < cap_dcreate, persists while gap <= cap_dbreak (also while the \
surfaces are apart) and breaks beyond it; cap_state is 1 while it exists. \
cap_force = f0 for gap <= 0, f0 exp(-gap/lambda) for 0 < gap <= cap_dbreak, 0 without a bridge (eq. 72). \
The contact is active while gap <= rgap or a bridge exists; the Burgers part acts only while gap <= rgap \
(the surfaces touch) and its state is reset when they part, so a bridged, separated contact carries cap_force \
only. Ball-facet: a facet has no curvature and no fluid layer, so it is taken as the mirror image of the ball \
(R2 = R1 in eqs. 70 and 73: f0 = -kappa R1, lambda = 0.9 V^(1/2) R1^(-1/2)), V is the ball's own layer \
and cap_dcreate = cap_phi*R1. Timestep stiffness: burger's (1/C of eq. 66) while the surfaces touch \
(and before a contact's first step), none while they are apart (a bridge's |f|/lambda is negligible, and \
the chain's there would make the step and density-scaled masses see springs that are not there). \
With cap_sten 0 or cap_phi 0 no bridge forms and contacts live as burger's (activity distance rgap). \
cap_compat 1: appendix A's code as printed for PFC2D. Differences from cap_compat 0: \
(1) V = sum of pi R^2 (cap_phi^2 + 2 cap_phi), the TWOD branch: an area, so cap_dbreak = V^(1/3) has \
dimension length^(2/3) and lambda length^(1/2) and both change with the unit system (the 2D branch is \
dimensionally inconsistent, which is why the default uses the 3D volume); \
(2) the printed code has no contact angle: cap_dbreak = V^(1/3) (no factor 1 + theta/2) and \
f0 = -2 pi cap_sten sqrt(R1 R2) (no cos theta); cap_theta is ignored; \
(3) lambda = 0.9 sqrt(V (1/R1 + 1/R2) max(R1/R2,R2/R1) / 2): the radius ratio to the power +1/2 where \
eq. 73 has -1/2; \
(4) against a facet (curvature 0) the code gives V from the ball only, f0 = -2 pi cap_sten sqrt(R1) \
(reff = sqrt(r1), dimensionally wrong), lambda = 0 (no force once gap > 0) and cap_dcreate = cap_phi*R1; \
(5) the bridge state is set only when the contact is validated, and then only if gap <= cap_dcreate; as \
in PFC a contact is validated when it is created (its first force-displacement call), after any property \
change, after the host resets it and at the start of each model cycle/solve command (the ABI's \
validate_contact), so a contact first seen at gap > cap_dcreate forms no bridge by approaching within one \
cycle command, and forms it when the next command starts; without the state, gap < cap_dcreate still gives \
cap_force (f0, or f0 exp(-gap/lambda)) but without hysteresis; a bridge breaks when gap >= cap_dbreak; \
(6) the contact is active while gap <= cap_dcreate, gap <= rgap or bridged, and the Burgers part acts on \
the overlap rgap - gap whenever it is active (so a bridged contact at positive gap carries Burgers tension \
unless bur_mode 1), with the activation correction on the step the contact becomes active; \
(7) timestep stiffness [bur_knk, bur_ksk] (appendix A's getEffectiveTranslationalStiffness). \
Both modes differ from the printed code where it is wrong or incomplete: the code adds cap_force to the \
contact force and then overwrites the contact force with the Burgers force (state->force_ = force_ comes \
last), so as printed the capillary force never acts - both modes apply it (eq. 72; sec. 4.2.2: the contact \
force is the sum of the Burgers and the moisture force); the code keeps its Burgers state while the contact \
is inactive, both modes reset it (as burger); the code limits the shear by fric*Fn even when Fn < 0, both \
use fric*max(Fn,0); the code's activation correction is not capped at 1, the law's is; zero Burgers values \
mean an absent element (the printed constants divide by zero); rgap and bur_scheme are burger's additions \
(rgap 0, bur_scheme 0 is the code). Energies estrain eslip edashpot are the Burgers part's; the work of the \
capillary force is not tracked (no energy receives it). Force parts: burger, capillary. cap_phi, cap_sten \
>= 0; cap_theta in [0, 90) degrees. Read-only: cap_dcreate cap_dbreak (0 until the contact's first step), \
cap_force, cap_state.";
    const SLOTS: u32 = slot::COUNT as u32;
    const PROPS: &'static [PropDesc] = &law::concat_props::<
        { law::BURGER_N_PROPS },
        8,
        { law::BURGER_N_PROPS + 8 },
    >(&law::BURGER_PROPS, &CAP_PROPS);
    const ENERGIES: &'static [Str] = &[
        Str::new(c"estrain"),
        Str::new(c"eslip"),
        Str::new(c"edashpot"),
    ];
    const FORCE_PARTS: &'static [Str] = &[Str::new(c"burger"), Str::new(c"capillary")];
    const HAS_VALIDATE_CONTACT: bool = true;

    fn new() -> Self {
        BurgerFcap::default()
    }

    fn activity_distance(&self, s: &[f64]) -> f64 {
        let rgap = s[bs::RGAP];
        if s[slot::CAP_GEOM_OK] != 0.0 && Self::bridges(s) {
            rgap.max(s[slot::CAP_DCREATE]).max(s[slot::CAP_DBREAK])
        } else {
            rgap
        }
    }

    /// A bridge forms below `cap_dcreate` of the two radii: the search must
    /// create contacts that far out (a facet: `r2` = 0, the mirror image).
    fn creation_distance(&self, s: &[f64], r1: f64, r2: f64) -> f64 {
        let rgap = s[bs::RGAP];
        if Self::bridges(s) {
            rgap.max(Self::bridge(s, r1, r2).dcreate)
        } else {
            rgap
        }
    }

    /// Appendix A's `validate()` → `updateEffectiveBridgeData()`, which
    /// PFC calls for every contact at the start of each cycle command and
    /// after a property change: the bridge data for these radii, and in
    /// `cap_compat 1` `if (gap <= cap_dcreate) cap_state = true`. So a
    /// contact that approached within dcreate during one cycle command
    /// forms its bridge when the next starts, as in PFC. `cap_compat 0`
    /// (eq. 72) needs no validation; its data is only refreshed.
    fn validate_contact(&self, s: &mut [f64], inp: &FdIn) -> Result<(), String> {
        let b = Self::store_bridge(s, inp.r1, inp.r2);
        if s[slot::CAP_COMPAT] != 0.0 && inp.gap <= b.dcreate {
            s[slot::CAP_STATE] = 1.0;
        }
        Ok(())
    }

    /// One step of one contact:
    /// 1. bridge data: computed when not valid for this row (fresh row,
    ///    after a property change or the host's reset, or other radii); in
    ///    `cap_compat 1` this is appendix A's `validate`, which also sets the
    ///    bridge state when gap ≤ dcreate;
    /// 2. bridge state at this gap (forming, breaking) — before the activity
    ///    is decided, so a bridge that breaks now does not keep the contact
    ///    active for one more step;
    /// 3. activity; an inactive contact gets zero force and a reset state;
    /// 4. capillary force, Burgers part, their sum.
    fn force_displacement(&self, s: &mut [f64], inp: &FdIn) -> Result<FdOut, String> {
        check_input(inp)?;
        let compat = s[slot::CAP_COMPAT] != 0.0;
        let gap = inp.gap;

        // 1. Bridge data.
        if s[slot::CAP_GEOM_OK] == 0.0
            || s[slot::CAP_GEOM_R1] != inp.r1
            || s[slot::CAP_GEOM_R2] != inp.r2
        {
            let b = Self::store_bridge(s, inp.r1, inp.r2);
            // Appendix A's validate() → updateEffectiveBridgeData():
            // `if (gap <= cap_dcreate) cap_state = true`. PFC validates a
            // contact when it is created, when a property changes and at the
            // start of each cycle command. The last two come through
            // `validate_contact`; creation is this first call for the row
            // (its state slots are fresh), and a reset by the host
            // (deactivate) counts as one. Within one cycle command a contact
            // first seen above dcreate does not form a bridge by approaching
            // (as in PFC); the next cycle command's validation forms it.
            if compat && gap <= b.dcreate {
                s[slot::CAP_STATE] = 1.0;
            }
        }
        let b = Self::stored(s);

        // 2. Bridge state at this gap.
        let mut bridged = s[slot::CAP_STATE] != 0.0;
        if compat {
            // Appendix A: a bridged contact keeps its state while gap <= 0
            // or gap < dbreak, else `cap_state = false`.
            if bridged && gap > 0.0 && gap >= b.dbreak {
                bridged = false;
            }
        } else {
            // Eq. 72: it forms below dcreate and lives up to dbreak.
            if !bridged && gap < b.dcreate {
                bridged = true;
            }
            if bridged && gap > b.dbreak {
                bridged = false;
            }
        }

        // 3. Activity.
        let touching = gap <= s[bs::RGAP];
        let active = touching || bridged || (compat && gap <= b.dcreate);
        if !active {
            law::reset(&law::BURGER, s);
            s[slot::CAP_FORCE] = 0.0;
            s[slot::CAP_STATE] = 0.0;
            s[slot::BUR_ON] = 0.0;
            return Ok(FdOut::default());
        }

        // 4. Capillary force.
        let fcap = if bridged || (compat && gap < b.dcreate) {
            // Appendix A also applies it without the state while
            // gap < dcreate (its `else if` branch).
            b.force(gap)
        } else {
            0.0
        };

        // Burgers part: default mode while the surfaces touch, compat mode
        // whenever the contact is active (appendix A's forceDisplacementLaw
        // runs on the overlap for every active contact).
        let burgers_on = compat || touching;
        let (fb, fs, events) = if burgers_on {
            let r = law::step(
                &law::BURGER,
                &self.cache,
                s,
                &law::StepIn {
                    gap,
                    dn: inp.dn,
                    ds: inp.ds,
                    dt: inp.dt,
                    activated: s[slot::BUR_ON] == 0.0,
                    can_fail: inp.can_fail != 0,
                    track_energy: inp.track_energy != 0,
                },
            );
            let warn = if r.rings { rpfc_plugin::event::WARN } else { 0 };
            (r.fn_, r.fs, r.events | warn)
        } else {
            law::reset(&law::BURGER, s);
            (0.0, 0.0, 0)
        };
        s[slot::BUR_ON] = if burgers_on { 1.0 } else { 0.0 };
        s[slot::CAP_STATE] = if bridged { 1.0 } else { 0.0 };
        s[slot::CAP_FORCE] = fcap;
        // A zero capillary force leaves the Burgers force's bits as they are
        // (x + -0.0 is x, but -0.0 + 0.0 is not -0.0).
        let fn_ = if fcap == 0.0 { fb } else { fb + fcap };
        if !fn_.is_finite() || !fs.is_finite() {
            return Err(format!(
                "burgerfcap: contact {}: the force is not finite (Fn = {fn_}, Fs = {fs}; Burgers part {fb}, \
                 capillary {fcap}); check the properties and the timestep",
                inp.contact_id
            ));
        }
        Ok(FdOut {
            fn_,
            fs,
            moment: 0.0,
            active: 1,
            events,
            ..FdOut::default()
        })
    }

    fn warning(&self, s: &[f64], dt: f64) -> Option<String> {
        if s[bs::SCHEME] != 0.0 {
            return None;
        }
        let pm = s[bs::PMAX].max(s[bs::PMAX + 1]);
        (pm * dt > 2.0).then(|| {
            let limit = if pm.is_finite() {
                format!("it stops ringing below 2/p_max = {:.4e}", 2.0 / pm)
            } else {
                "a chain without a spring rings at any timestep".to_string()
            };
            format!(
                "the Burgers chains (bur_knk {:e} bur_cnk {:e} bur_knm {:e} bur_cnm {:e}; shear bur_ksk {:e} bur_csk {:e} bur_ksm {:e} bur_csm {:e}) have fastest relaxation rate p_max = {pm:.4e} 1/s; at the timestep {dt:e}, p_max*dt/2 > 1, so bur_scheme 0 (PFC central differences) rings and can become unstable; {limit}. Use bur_scheme 1 or a smaller timestep.",
                s[bs::KNK], s[bs::CNK], s[bs::KNM], s[bs::CNM], s[bs::KSK], s[bs::CSK], s[bs::KSM], s[bs::CSM]
            )
        })
    }

    fn stiffness(&self, s: &[f64], dt: f64) -> [f64; 3] {
        if s[slot::CAP_COMPAT] != 0.0 {
            // Appendix A: getEffectiveTranslationalStiffness() = (knk, ksk).
            [s[bs::KNK], s[bs::KSK], 0.0]
        } else if Self::bridges(s) && s[slot::CAP_GEOM_OK] != 0.0 && s[slot::BUR_ON] == 0.0 {
            // Apart after a step of the law: at most a bridge acts. The
            // Burgers chain's stiffness would make the timestep, and
            // density-scaled masses, see springs that are not there in
            // every contact out to the rupture distance (about a grain's
            // size); the bridge's own, |f|/λ, is many orders below any
            // chain's, and counted it would give a ball held by bridges
            // alone a density-scaled mass of nearly nothing. So none: such
            // a ball is scaled as one without contacts. A contact that
            // touches again adds its chain from its first step on.
            [0.0, 0.0, 0.0]
        } else {
            let [kn, ks] = law::stiffness(&law::BURGER, s, dt);
            [kn, ks, 0.0]
        }
    }

    fn prop_changed(&self, s: &mut [f64], _prop: usize) -> Result<(), String> {
        law::refresh(&law::BURGER, s);
        // Every property can change the bridge data (the Burgers ones too in
        // appendix A, whose validation follows their change).
        s[slot::CAP_GEOM_OK] = 0.0;
        Ok(())
    }

    fn validate(&self, s: &[f64]) -> Result<(), String> {
        Self::check_values(s)
    }

    fn check(&self, s: &[f64]) -> Result<(), String> {
        Self::check_values(s)?;
        if let Some(d) = law::rigid_direction(&law::BURGER, s) {
            return Err(format!(
                "burgerfcap: the {} chain is rigid: {} are all 0 (a zero value means that element is absent); set at least one of them",
                DIR_NAMES[d], DIR_PROPS[d]
            ));
        }
        Ok(())
    }

    fn deactivate(&self, s: &mut [f64]) {
        law::reset(&law::BURGER, s);
        s[slot::CAP_FORCE] = 0.0;
        s[slot::CAP_STATE] = 0.0;
        s[slot::BUR_ON] = 0.0;
        // A contact the host resets is validated again (cap_compat 1).
        s[slot::CAP_GEOM_OK] = 0.0;
    }

    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0 => law::strain(&law::BURGER, s),
            1 => s[bs::ESLIP],
            2 => s[bs::EDASH],
            _ => 0.0,
        }
    }

    fn force_part(&self, s: &[f64], idx: usize) -> [f64; 2] {
        match idx {
            0 => [s[bs::FORCE], s[bs::FORCE + 1]],
            1 => [s[slot::CAP_FORCE], 0.0],
            _ => [0.0, 0.0],
        }
    }
}

export_models!("burgerfcap", BurgerFcap);

#[cfg(test)]
mod tests {
    //! The model's methods called directly on a hand-made row with hand-made
    //! [`FdIn`] values. Expected values are computed here from the thesis
    //! equations, independently of the crate's own formulas.
    use super::*;
    use rpfc_plugin::event;

    const DT: f64 = 1e-6;
    const PHI: f64 = 0.05;
    const GAMMA: f64 = 0.072;

    /// Relative difference.
    fn rel(a: f64, b: f64) -> f64 {
        if a == b {
            0.0
        } else {
            (a - b).abs() / a.abs().max(b.abs())
        }
    }

    /// A row with a complete Burgers chain in both directions and the given
    /// extra properties, each stored as the host does (value, then
    /// `prop_changed`).
    fn row(m: &BurgerFcap, extra: &[(usize, f64)]) -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT];
        let base = [
            (bs::KNK, 5e5),
            (bs::CNK, 2e2),
            (bs::KNM, 1e6),
            (bs::CNM, 1e3),
            (bs::KSK, 2.5e5),
            (bs::CSK, 1e2),
            (bs::KSM, 5e5),
            (bs::CSM, 5e2),
            (bs::FRIC, 0.3),
        ];
        for &(i, v) in base.iter().chain(extra) {
            s[i] = v;
            m.prop_changed(&mut s, 0).unwrap();
        }
        m.check(&s).unwrap();
        s
    }

    /// Drives one contact through prescribed gaps, as the host does.
    struct Contact<'a> {
        m: &'a BurgerFcap,
        s: Vec<f64>,
        gap: f64,
        was_active: bool,
        r1: f64,
        r2: f64,
    }

    impl Contact<'_> {
        fn new(m: &BurgerFcap, s: Vec<f64>, gap0: f64, r1: f64, r2: f64) -> Contact<'_> {
            Contact {
                m,
                s,
                gap: gap0,
                was_active: false,
                r1,
                r2,
            }
        }
        /// One step ending at `gap` (dn is the change of gap).
        fn to(&mut self, gap: f64, ds: f64) -> FdOut {
            let inp = FdIn {
                gap,
                dn: gap - self.gap,
                ds,
                dt: DT,
                r1: self.r1,
                r2: self.r2,
                m_eff: 1e-5,
                was_active: self.was_active as u32,
                can_fail: 1,
                track_energy: 1,
                ..FdIn::default()
            };
            let o = self.m.force_displacement(&mut self.s, &inp).unwrap();
            assert!(o.fn_.is_finite() && o.fs.is_finite());
            self.gap = gap;
            self.was_active = o.active != 0;
            o
        }
        fn state(&self) -> bool {
            self.s[slot::CAP_STATE] != 0.0
        }
        fn cap(&self) -> f64 {
            self.m.force_part(&self.s, 1)[0]
        }
        fn bur(&self) -> f64 {
            self.m.force_part(&self.s, 0)[0]
        }
    }

    /// Eqs. 68-73 written out here (3D layer volumes, θ in degrees).
    struct Expected {
        v: f64,
        dcreate: f64,
        dbreak: f64,
        f0: f64,
        lambda: f64,
    }

    fn expected_published(r1: f64, r2: f64, theta_deg: f64) -> Expected {
        let th = theta_deg * PI / 180.0;
        let layer = |r: f64| 4.0 / 3.0 * PI * r.powi(3) * ((1.0 + PHI).powi(3) - 1.0);
        let (ri, rj, v, dcreate) = if r2 > 0.0 {
            (r1, r2, layer(r1) + layer(r2), PHI * (r1 + r2))
        } else {
            (r1, r1, layer(r1), PHI * r1)
        };
        let kappa = 2.0 * PI * GAMMA * th.cos(); // eq. 69
        let r = (ri * rj).sqrt(); // eq. 70
        Expected {
            v,
            dcreate,
            dbreak: (1.0 + th / 2.0) * v.powf(1.0 / 3.0), // eq. 71
            f0: -kappa * r,                               // eq. 68
            lambda: 0.9 / 2f64.sqrt()
                * v.powf(0.5)
                * (ri / rj).max(rj / ri).powf(-0.5)
                * (1.0 / ri + 1.0 / rj).powf(0.5), // eq. 73
        }
    }

    fn assert_bridge(s: &[f64], e: &Expected, tol: f64) {
        for (what, got, want) in [
            ("volume", s[slot::CAP_VOLUME], e.v),
            ("dcreate", s[slot::CAP_DCREATE], e.dcreate),
            ("dbreak", s[slot::CAP_DBREAK], e.dbreak),
            ("f0", s[slot::CAP_F0], e.f0),
            ("lambda", s[slot::CAP_DECAY], e.lambda),
        ] {
            assert!(
                rel(got, want) <= tol,
                "{what}: {got:e} vs {want:e} ({:e})",
                rel(got, want)
            );
        }
    }

    #[test]
    fn t1_equal_radii_bridge_forms_persists_and_breaks_with_hysteresis() {
        let m = BurgerFcap::new();
        let r = 1e-3;
        let e = expected_published(r, r, 0.0);
        let s = row(&m, &[(slot::CAP_PHI, PHI), (slot::CAP_STEN, GAMMA)]);
        let start = 2.0 * e.dcreate;
        let mut c = Contact::new(&m, s, start, r, r);
        let probe = 1.5 * e.dcreate; // in (dcreate, dbreak): the hysteresis gap
        assert!(probe > e.dcreate && probe < e.dbreak);

        // Approach: 2 dcreate down to an overlap of 2 um, then hold.
        let h = e.dcreate / 7.3;
        let mut gaps: Vec<f64> = (0..)
            .map(|k| start - k as f64 * h)
            .take_while(|&g| g > -2e-6)
            .collect();
        gaps.push(probe);
        gaps.sort_by(|a, b| b.partial_cmp(a).unwrap());
        gaps.extend([-2e-6; 5]);
        let mut formed_at = None;
        let mut approach_probe = None;
        for (k, &g) in gaps.iter().enumerate() {
            let o = c.to(g, 1e-8);
            if g == probe {
                approach_probe = Some(o.fn_);
            }
            if g >= e.dcreate {
                assert_eq!((o.fn_, o.active, c.state()), (0.0, 0, false), "gap {g:e}");
                continue;
            }
            if formed_at.is_none() {
                formed_at = Some(k);
                assert!(gaps[k - 1] >= e.dcreate);
            }
            assert!(c.state() && o.active == 1, "gap {g:e}");
            if g > 0.0 {
                // Separated: the capillary force only, and no chain
                // stiffness for the timestep.
                let want = e.f0 * (-g / e.lambda).exp();
                assert!(rel(o.fn_, want) <= 1e-12, "gap {g:e}: {} vs {want}", o.fn_);
                assert_eq!(c.bur(), 0.0);
                assert_eq!(m.stiffness(&c.s, DT), [0.0; 3], "gap {g:e}");
            } else {
                // Touching: Burgers part (compressive) + f0.
                assert!(rel(c.cap(), e.f0) <= 1e-12);
                assert!(c.bur() > 0.0);
                assert_eq!(o.fn_, c.bur() + c.cap());
                let [kn, ks] = law::stiffness(&law::BURGER, &c.s, DT);
                assert_eq!(m.stiffness(&c.s, DT), [kn, ks, 0.0], "gap {g:e}");
            }
        }
        assert_bridge(&c.s, &e, 1e-12);
        assert_eq!(m.activity_distance(&c.s), c.s[slot::CAP_DBREAK]);
        assert_eq!(approach_probe, Some(0.0));
        let touching_fn = c.bur() + c.cap();

        // Separation: up to 1.2 dbreak, through the probe gap.
        let h2 = e.dbreak / 40.0;
        let mut gaps: Vec<f64> = (1..)
            .map(|k| -2e-6 + k as f64 * h2)
            .take_while(|&g| g < 1.2 * e.dbreak)
            .collect();
        gaps.push(probe);
        // The rupture distance itself (the row's value: the test's differs
        // in the last bit).
        gaps.push(c.s[slot::CAP_DBREAK]);
        gaps.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mut sep_probe = None;
        let mut max_err: f64 = 0.0;
        for &g in &gaps {
            let o = c.to(g, 0.0);
            if g <= e.dbreak {
                assert!(c.state() && o.active == 1, "gap {g:e}");
                if g > 0.0 {
                    let want = e.f0 * (-g / e.lambda).exp();
                    max_err = max_err.max(rel(o.fn_, want));
                    assert!(rel(o.fn_, want) <= 1e-12, "gap {g:e}: {} vs {want}", o.fn_);
                    assert_eq!(c.bur(), 0.0, "Burgers state reset once apart");
                }
                if g == probe {
                    sep_probe = Some(o.fn_);
                }
            } else {
                assert_eq!((o.fn_, o.active, c.state()), (0.0, 0, false), "gap {g:e}");
            }
        }
        let sep_probe = sep_probe.unwrap();
        assert!(sep_probe < 0.0 && rel(sep_probe, e.f0 * (-probe / e.lambda).exp()) <= 1e-12);
        eprintln!(
            "t1: V = {:.6e} m3, dcreate = {:.6e} m, dbreak = {:.6e} m, f0 = {:.6e} N, lambda = {:.6e} m; \
             formed at step {} (gap {:.4e}); touching Fn = {:.6e} N; at gap {:.4e}: approach {:e} N, \
             separation {:.6e} N; F(dbreak) = {:.6e} N; max rel err {:.2e}",
            e.v,
            e.dcreate,
            e.dbreak,
            e.f0,
            e.lambda,
            formed_at.unwrap(),
            {
                let mut g: Vec<f64> = (0..).map(|k| start - k as f64 * h).take_while(|&g| g > -2e-6).collect();
                g.push(probe);
                g.sort_by(|a, b| b.partial_cmp(a).unwrap());
                g[formed_at.unwrap()]
            },
            touching_fn,
            probe,
            approach_probe.unwrap(),
            sep_probe,
            e.f0 * (-e.dbreak / e.lambda).exp(),
            max_err
        );
    }

    #[test]
    fn t2_unequal_radii_and_contact_angle() {
        let m = BurgerFcap::new();
        let (r1, r2, theta) = (1e-3, 3e-3, 30.0);
        let e = expected_published(r1, r2, theta);
        let s = row(
            &m,
            &[
                (slot::CAP_PHI, PHI),
                (slot::CAP_STEN, GAMMA),
                (slot::CAP_THETA, theta),
            ],
        );
        let mut c = Contact::new(&m, s, 0.5 * e.dcreate, r1, r2);
        let o = c.to(0.5 * e.dcreate, 0.0);
        assert!(c.state() && o.active == 1);
        assert_bridge(&c.s, &e, 1e-12);
        // The three places θ enters, and the ratio's exponent.
        let th = PI / 6.0;
        assert!(rel(c.s[slot::CAP_DBREAK], (1.0 + th / 2.0) * e.v.cbrt()) <= 1e-12);
        assert!(
            rel(
                c.s[slot::CAP_F0],
                -2.0 * PI * GAMMA * th.cos() * (r1 * r2).sqrt()
            ) <= 1e-12
        );
        let plus_half = 0.9 / 2f64.sqrt() * e.v.sqrt() * 3f64.sqrt() * (1.0 / r1 + 1.0 / r2).sqrt();
        assert!(rel(c.s[slot::CAP_DECAY] * 3.0, plus_half) <= 1e-12);
        for f in [0.1, 0.5, 0.9, 0.999_999] {
            let g = f * e.dbreak;
            let o = c.to(g, 0.0);
            assert!(
                rel(o.fn_, e.f0 * (-g / e.lambda).exp()) <= 1e-12,
                "gap {g:e}"
            );
        }
        let o = c.to(1.001 * e.dbreak, 0.0);
        assert_eq!((o.fn_, o.active), (0.0, 0));
        eprintln!(
            "t2: V = {:.6e}, dcreate = {:.6e}, dbreak = {:.6e}, f0 = {:.6e}, lambda = {:.6e}",
            e.v, e.dcreate, e.dbreak, e.f0, e.lambda
        );
    }

    #[test]
    fn t3_facet_is_the_mirror_image_of_the_ball() {
        let m = BurgerFcap::new();
        let (r, theta) = (1e-3, 20.0);
        let e = expected_published(r, 0.0, theta);
        // The mirror image: R2 = R1 in f0 and lambda, volume from one layer.
        let th = theta * PI / 180.0;
        assert!(rel(e.f0, -2.0 * PI * GAMMA * th.cos() * r) <= 1e-15);
        assert!(rel(e.lambda, 0.9 * e.v.sqrt() / r.sqrt()) <= 1e-14);
        let s = row(
            &m,
            &[
                (slot::CAP_PHI, PHI),
                (slot::CAP_STEN, GAMMA),
                (slot::CAP_THETA, theta),
            ],
        );
        let mut c = Contact::new(&m, s, 2.0 * e.dcreate, r, 0.0);
        assert_eq!(c.to(1.01 * e.dcreate, 0.0).active, 0);
        let o = c.to(0.99 * e.dcreate, 0.0);
        assert!(c.state() && o.active == 1);
        assert_bridge(&c.s, &e, 1e-12);
        assert!(rel(o.fn_, e.f0 * (-0.99 * e.dcreate / e.lambda).exp()) <= 1e-12);
        let o = c.to(-1e-6, 0.0);
        assert!(rel(c.cap(), e.f0) <= 1e-12 && o.fn_ == c.bur() + c.cap());
        let o = c.to(0.7 * e.dbreak, 0.0);
        assert!(rel(o.fn_, e.f0 * (-0.7 * e.dbreak / e.lambda).exp()) <= 1e-12);
        assert_eq!(c.to(1.01 * e.dbreak, 0.0).active, 0);
        eprintln!(
            "t3 (facet): V = {:.6e}, dcreate = {:.6e}, dbreak = {:.6e}, f0 = {:.6e}, lambda = {:.6e}",
            e.v, e.dcreate, e.dbreak, e.f0, e.lambda
        );
    }

    /// Appendix A's TWOD branch written out here.
    fn expected_compat(r1: f64, r2: f64) -> Expected {
        let area = |r: f64| PI * r * r * ((1.0 + PHI).powi(2) - 1.0);
        if r2 > 0.0 {
            let v = area(r1) + area(r2);
            let ratio = (r1 / r2).max(r2 / r1);
            Expected {
                v,
                dcreate: PHI * (r1 + r2),
                dbreak: v.powf(1.0 / 3.0),
                f0: -2.0 * PI * GAMMA * (r1 * r2).sqrt(),
                lambda: 0.9 * (v * (1.0 / r1 + 1.0 / r2) * ratio / 2.0).sqrt(),
            }
        } else {
            let v = area(r1);
            Expected {
                v,
                dcreate: PHI * r1,
                dbreak: v.powf(1.0 / 3.0),
                f0: -2.0 * PI * GAMMA * r1.sqrt(),
                lambda: 0.0,
            }
        }
    }

    fn compat_row(m: &BurgerFcap, mode: f64) -> Vec<f64> {
        row(
            m,
            &[
                (slot::CAP_PHI, PHI),
                (slot::CAP_STEN, GAMMA),
                (slot::CAP_THETA, 30.0), // ignored by the printed code
                (slot::CAP_COMPAT, 1.0),
                (bs::MODE, mode),
            ],
        )
    }

    #[test]
    fn t4_compat_follows_appendix_a() {
        let m = BurgerFcap::new();
        let r = 1e-3;

        // (a) Bridge data: TWOD area, no contact angle, ratio^(+1/2).
        for (r2, name) in [(r, "equal"), (3.0 * r, "3:1"), (0.0, "facet")] {
            let e = expected_compat(r, r2);
            let mut c = Contact::new(&m, compat_row(&m, 0.0), 1.0, r, r2);
            c.to(1.0, 0.0);
            assert_bridge(&c.s, &e, 1e-12);
            eprintln!(
                "t4 compat {name}: V(area) = {:.6e} m2, dcreate = {:.6e}, dbreak = V^(1/3) = {:.6e}, \
                 f0 = {:.6e}, lambda = {:.6e}",
                e.v, e.dcreate, e.dbreak, e.f0, e.lambda
            );
        }
        let e = expected_compat(r, r);
        let ep = expected_published(r, r, 0.0);

        // (b) First seen above dcreate: approaching never sets the state;
        // below dcreate the force still acts (appendix A's `else if`), the
        // Burgers part pulls at positive gap, and there is no hysteresis.
        let mut c = Contact::new(&m, compat_row(&m, 0.0), 2.0 * e.dcreate, r, r);
        let mut approach = vec![];
        for k in 0..=24 {
            let g = 2.0 * e.dcreate - k as f64 * e.dcreate / 10.0 - 1e-7;
            let o = c.to(g, 0.0);
            assert!(!c.state(), "gap {g:e}");
            if g > e.dcreate {
                assert_eq!((o.fn_, o.active), (0.0, 0));
            } else {
                assert_eq!(o.active, 1);
                if g > 0.0 {
                    assert!(rel(c.cap(), e.f0 * (-g / e.lambda).exp()) <= 1e-12);
                    assert!(c.bur() < 0.0, "Burgers tension at gap {g:e}");
                }
                assert_eq!(o.fn_, c.bur() + c.cap());
            }
            approach.push((g, o.fn_));
        }
        // Separate to 1.5 dcreate (< dbreak): no bridge, no force.
        let probe = 1.5 * e.dcreate;
        assert!(probe < e.dbreak && probe < ep.dbreak);
        c.to(0.5 * e.dcreate, 0.0);
        let o = c.to(probe, 0.0);
        assert_eq!((o.fn_, o.active, c.state()), (0.0, 0, false));
        // The default mode at the same history keeps the bridge there.
        let mut d = Contact::new(
            &m,
            row(&m, &[(slot::CAP_PHI, PHI), (slot::CAP_STEN, GAMMA)]),
            2.0 * e.dcreate,
            r,
            r,
        );
        for &(g, _) in &approach {
            d.to(g, 0.0);
        }
        d.to(0.5 * e.dcreate, 0.0);
        let od = d.to(probe, 0.0);
        assert!(od.active == 1 && rel(od.fn_, ep.f0 * (-probe / ep.lambda).exp()) <= 1e-12);

        // (c) First seen at gap <= dcreate: validated bridged; the Burgers
        // part acts on the (negative) overlap: tension, as law::step gives.
        for mode in [0.0, 1.0] {
            let g0 = 0.5 * e.dcreate;
            let mut c = Contact::new(&m, compat_row(&m, mode), g0 + 1e-6, r, r);
            let mut refrow = c.s[..bs::COUNT].to_vec();
            let o = c.to(g0, 1e-8);
            assert!(c.state() && o.active == 1);
            let rb = law::step(
                &law::BURGER,
                &SpectralCache::default(),
                &mut refrow,
                &law::StepIn {
                    gap: g0,
                    dn: -1e-6,
                    ds: 1e-8,
                    dt: DT,
                    activated: true,
                    can_fail: true,
                    track_energy: true,
                },
            );
            assert_eq!(c.bur().to_bits(), rb.fn_.to_bits());
            if mode == 0.0 {
                assert!(
                    c.bur() < 0.0,
                    "Burgers tension while bridged at positive gap"
                );
            } else {
                assert_eq!(c.bur(), 0.0, "bur_mode 1 clips the tension");
            }
            let fc = e.f0 * (-g0 / e.lambda).exp();
            assert!(rel(c.cap(), fc) <= 1e-12);
            assert_eq!(o.fn_, c.bur() + c.cap());
            eprintln!(
                "t4 compat bridged at gap {g0:.3e} (bur_mode {mode}): Burgers {:.6e} N, capillary {:.6e} N",
                c.bur(),
                c.cap()
            );
            // Bridged up to dbreak (>> dcreate), broken at it.
            let o = c.to(probe, 0.0);
            assert!(c.state() && o.active == 1);
            assert!(rel(c.cap(), e.f0 * (-probe / e.lambda).exp()) <= 1e-12);
            let o = c.to(0.999 * e.dbreak, 0.0);
            assert!(c.state() && o.active == 1);
            let o = c.to(e.dbreak, 0.0);
            assert_eq!((o.fn_, o.active, c.state()), (0.0, 0, false));
        }

        // (d) Timestep stiffness: the Kelvin springs.
        let s = compat_row(&m, 0.0);
        assert_eq!(m.stiffness(&s, DT), [5e5, 2.5e5, 0.0]);
        let sd = row(&m, &[]);
        let [kn, ks] = law::stiffness(&law::BURGER, &sd, DT);
        assert_eq!(m.stiffness(&sd, DT), [kn, ks, 0.0]);

        // (e) Facet: lambda = 0, so no force once apart; f0 = -2 pi g sqrt(R).
        let ef = expected_compat(r, 0.0);
        let mut c = Contact::new(&m, compat_row(&m, 0.0), 0.5 * ef.dcreate, r, 0.0);
        let o = c.to(0.5 * ef.dcreate, 0.0);
        assert!(c.state() && o.active == 1 && c.cap() == 0.0);
        c.to(-1e-7, 0.0);
        assert!(rel(c.cap(), -2.0 * PI * GAMMA * r.sqrt()) <= 1e-12);
    }

    /// rpfc's built-in `burger` on a BURGER row: active while gap <= rgap,
    /// reset when it becomes inactive, activated on the first active step.
    struct Reference {
        s: Vec<f64>,
        cache: SpectralCache,
        active: bool,
    }

    impl Reference {
        fn step(&mut self, gap: f64, dn: f64, ds: f64) -> (f64, f64, u32, bool) {
            let active = gap <= self.s[bs::RGAP];
            let r = if active {
                let r = law::step(
                    &law::BURGER,
                    &self.cache,
                    &mut self.s,
                    &law::StepIn {
                        gap,
                        dn,
                        ds,
                        dt: DT,
                        activated: !self.active,
                        can_fail: true,
                        track_energy: true,
                    },
                );
                (r.fn_, r.fs, r.events, true)
            } else {
                if self.active {
                    law::reset(&law::BURGER, &mut self.s);
                }
                (0.0, 0.0, 0, false)
            };
            self.active = active;
            r
        }
    }

    #[test]
    fn t5_zero_surface_tension_is_the_builtin_burger_bit_for_bit() {
        let m = BurgerFcap::new();
        let r = 1e-3;
        let mut compared = 0;
        let mut touching_steps = 0;
        for compat in [0.0, 1.0] {
            for scheme in [0.0, 1.0] {
                for mode in [0.0, 1.0] {
                    for rgap in [0.0, 2e-6] {
                        let phi = if compat == 0.0 { PHI } else { 0.0 };
                        let s = row(
                            &m,
                            &[
                                (slot::CAP_PHI, phi),
                                (slot::CAP_STEN, 0.0),
                                (slot::CAP_COMPAT, compat),
                                (bs::SCHEME, scheme),
                                (bs::MODE, mode),
                                (bs::RGAP, rgap),
                            ],
                        );
                        let mut reference = Reference {
                            s: s[..bs::COUNT].to_vec(),
                            cache: SpectralCache::default(),
                            active: false,
                        };
                        let g0 = 6e-6;
                        let mut c = Contact::new(&m, s, g0, r, r);
                        let mut prev = g0;
                        // Approach, hold, separate, re-contact, ... with shear.
                        for k in 0..600 {
                            let x = k as f64;
                            let gap = if (150..220).contains(&k) {
                                prev // hold
                            } else {
                                1.1e-5 * (x * 0.031).cos() - 5e-6 + 1e-7 * (x * 0.7).sin()
                            };
                            let ds = 2e-7 * (x * 0.05).sin();
                            let want = reference.step(gap, gap - prev, ds);
                            let o = c.to(gap, ds);
                            prev = gap;
                            let tag = format!(
                                "compat {compat} scheme {scheme} mode {mode} rgap {rgap} step {k}"
                            );
                            assert_eq!(o.fn_.to_bits(), want.0.to_bits(), "{tag}");
                            assert_eq!(o.fs.to_bits(), want.1.to_bits(), "{tag}");
                            assert_eq!(o.events, want.2, "{tag}");
                            if compat != 0.0 {
                                assert_eq!(o.active != 0, want.3, "{tag}");
                            }
                            assert_eq!(
                                m.energy(&c.s, 0).to_bits(),
                                law::strain(&law::BURGER, &reference.s).to_bits(),
                                "{tag}"
                            );
                            assert_eq!(c.s[bs::ESLIP].to_bits(), reference.s[bs::ESLIP].to_bits());
                            assert_eq!(c.s[bs::EDASH].to_bits(), reference.s[bs::EDASH].to_bits());
                            // Contacts live and count as burger's do.
                            if compat == 0.0 {
                                assert_eq!(m.activity_distance(&c.s), rgap, "{tag}");
                                let [kn, ks] = law::stiffness(&law::BURGER, &c.s, DT);
                                assert_eq!(m.stiffness(&c.s, DT), [kn, ks, 0.0], "{tag}");
                            }
                            compared += 1;
                            touching_steps += want.3 as usize;
                        }
                    }
                }
            }
        }
        eprintln!("t5: {compared} steps compared bit for bit, {touching_steps} of them in contact");
        assert!(touching_steps > compared / 4 && touching_steps < compared);
    }

    #[test]
    fn t5b_slip_events_come_from_the_law() {
        let m = BurgerFcap::new();
        let s = row(&m, &[(slot::CAP_PHI, PHI), (slot::CAP_STEN, GAMMA)]);
        let mut reference = Reference {
            s: s[..bs::COUNT].to_vec(),
            cache: SpectralCache::default(),
            active: false,
        };
        let mut c = Contact::new(&m, s, 0.0, 1e-3, 1e-3);
        let mut ev = vec![];
        for k in 0..60 {
            let (gap, dn) = if k == 0 { (-1e-5, -1e-5) } else { (-1e-5, 0.0) };
            let ds = if k < 30 { 1e-6 } else { -1e-6 };
            let o = c.to(gap, ds);
            assert_eq!(o.events, reference.step(gap, dn, ds).2, "step {k}");
            ev.push(o.events);
        }
        // Sliding forward, sticking at the reversal, sliding back.
        let n = |b: u32| ev.iter().filter(|&&e| e & b != 0).count();
        assert_eq!((n(event::SLIP_START), n(event::SLIP_END)), (2, 1), "{ev:?}");
    }

    #[test]
    fn t6_non_finite_inputs_are_errors_not_nan_forces() {
        let m = BurgerFcap::new();
        let mut s = row(&m, &[(slot::CAP_PHI, PHI), (slot::CAP_STEN, GAMMA)]);
        let before = s.clone();
        let good = FdIn {
            gap: -1e-6,
            dn: -1e-6,
            dt: DT,
            r1: 1e-3,
            r2: 1e-3,
            contact_id: 42,
            ..FdIn::default()
        };
        for (inp, what) in [
            (
                FdIn {
                    gap: f64::NAN,
                    ..good
                },
                "gap is NaN",
            ),
            (
                FdIn {
                    dn: f64::NAN,
                    ..good
                },
                "dn is NaN",
            ),
            (
                FdIn {
                    ds: f64::INFINITY,
                    ..good
                },
                "ds is inf",
            ),
            (
                FdIn {
                    dt: f64::NAN,
                    ..good
                },
                "dt is NaN",
            ),
            (FdIn { r1: 0.0, ..good }, "r1 (must be positive)"),
            (FdIn { r2: -1.0, ..good }, "r2 (must be positive"),
        ] {
            let e = m.force_displacement(&mut s, &inp).unwrap_err();
            assert!(e.contains(what) && e.contains("contact 42"), "{e}");
            assert_eq!(s, before, "the row is untouched");
        }
        // A NaN property (were the host to store one) is refused by check,
        // and cycled anyway it gives an error or a finite force, never NaN.
        for (i, name) in [
            (bs::KNM, "bur_knm"),
            (bs::FRIC, "fric"),
            (slot::CAP_STEN, "cap_sten"),
        ] {
            let mut bad = before.clone();
            bad[i] = f64::NAN;
            m.prop_changed(&mut bad, 0).unwrap();
            assert!(m
                .check(&bad)
                .unwrap_err()
                .contains(&format!("{name} is NaN")));
            match m.force_displacement(&mut bad, &good) {
                Ok(o) => assert!(o.fn_.is_finite() && o.fs.is_finite(), "{name}"),
                Err(e) => assert!(e.contains("not finite"), "{e}"),
            }
        }
        let mut bad = before.clone();
        bad[slot::CAP_STEN] = f64::NAN;
        let e = m.force_displacement(&mut bad, &good).unwrap_err();
        assert!(
            e.contains("not finite") && e.contains("capillary NaN"),
            "{e}"
        );
        // Through the C entry point: an error code and the message.
        let desc = unsafe { &*rpfc_contact_plugin_v1() };
        let md = unsafe { &*desc.models };
        let inst = unsafe { md.create.unwrap()() };
        let mut s = before.clone();
        let inp = [FdIn {
            gap: f64::NAN,
            slots: s.as_mut_ptr(),
            ..good
        }];
        let mut out = [FdOut::default()];
        let mut msg = [0 as std::ffi::c_char; 256];
        let rc = unsafe {
            md.force_displacement.unwrap()(
                inst,
                1,
                inp.as_ptr(),
                out.as_mut_ptr(),
                msg.as_mut_ptr(),
                256,
            )
        };
        let text = unsafe { CStr::from_ptr(msg.as_ptr()) }
            .to_string_lossy()
            .into_owned();
        assert_eq!(
            (rc, out[0].error),
            (rpfc_plugin::ERR_VALUE, rpfc_plugin::ERR_VALUE)
        );
        assert!(text.contains("gap is NaN"), "{text}");
        unsafe { md.destroy.unwrap()(inst) };
    }

    #[test]
    fn matches_the_verification_table() {
        // verification.md sec. 4.1, row "0.5 mm, 0.25 mm, V = 1e-12 m3,
        // water": F0 = 1.61721e-4 N, lambda = 3.48569e-5 m, dmax = 1e-4 m
        // (theta = 0). lambda scales with V^(1/2) and dmax with V^(1/3), so
        // any phi checks them; there lambda = c r^(-1/2) (V/R')^(1/2) with
        // R' = 2 R1 R2/(R1 + R2), another spelling of eq. 73.
        let (r1, r2) = (0.5e-3, 0.25e-3);
        let b = bridge_published(r1, r2, 0.01, 0.0728, 0.0);
        let rp = 2.0 * r1 * r2 / (r1 + r2);
        assert!(rel(b.decay, 0.9 * 2f64.powf(-0.5) * (b.volume / rp).sqrt()) <= 1e-14);
        let v = 1e-12;
        assert!(rel(b.f0, -1.61721e-4) <= 5e-6, "{}", b.f0);
        assert!(rel(b.decay * (v / b.volume).sqrt(), 3.48569e-5) <= 5e-6);
        assert!(rel(b.dbreak * (v / b.volume).cbrt(), 1e-4) <= 1e-12);
        // Its force-gap curve, first row (0.5 mm, 0.5 mm, 1 nL).
        let b = bridge_published(0.5e-3, 0.5e-3, 0.01, 0.0728, 0.0);
        let s = (1e-12 / b.volume).sqrt();
        let b = Bridge {
            decay: b.decay * s,
            ..b
        };
        for (g, f) in [
            (0.0, 2.287079e-4),
            (10e-6, 1.783939e-4),
            (20e-6, 1.391485e-4),
            (50e-6, 6.603506e-5),
            (100e-6, 1.906637e-5),
        ] {
            assert!(rel(-b.force(g), f) <= 5e-6, "gap {g}: {}", b.force(g));
        }
    }

    #[test]
    fn check_refuses_rigid_chains_and_bad_contact_angles() {
        let m = BurgerFcap::new();
        let zero = vec![0.0; slot::COUNT];
        let e = m.check(&zero).unwrap_err();
        assert!(
            e.contains("normal chain is rigid") && e.contains("bur_knk bur_cnk bur_knm bur_cnm"),
            "{e}"
        );
        let mut s = zero.clone();
        s[bs::KNM] = 1e6;
        let e = m.check(&s).unwrap_err();
        assert!(
            e.contains("shear chain is rigid") && e.contains("bur_ksk bur_csk bur_ksm bur_csm")
        );
        s[bs::CSK] = 1.0;
        assert!(m.check(&s).is_ok());
        for (theta, ok) in [
            (0.0, true),
            (89.9, true),
            (90.0, false),
            (120.0, false),
            (-1.0, false),
        ] {
            s[slot::CAP_THETA] = theta;
            assert_eq!(m.check(&s).is_ok(), ok, "theta {theta}");
            assert_eq!(m.validate(&s).is_ok(), ok, "theta {theta}");
        }
        assert!(m.check(&s).unwrap_err().contains("[0, 90) degrees"));
    }

    #[test]
    fn property_changes_recompute_the_bridge() {
        let m = BurgerFcap::new();
        let r = 1e-3;
        let mut s = row(&m, &[(slot::CAP_PHI, PHI), (slot::CAP_STEN, GAMMA)]);
        assert_eq!(
            m.activity_distance(&s),
            0.0,
            "rgap before the geometry is known"
        );
        let mut c = Contact::new(&m, s.clone(), 1e-3, r, r);
        c.to(1e-3, 0.0);
        let e = expected_published(r, r, 0.0);
        assert!(rel(m.activity_distance(&c.s), e.dbreak.max(e.dcreate)) <= 1e-15);
        s = c.s.clone();
        s[slot::CAP_PHI] = 2.0 * PHI;
        m.prop_changed(&mut s, 14).unwrap();
        assert_eq!(s[slot::CAP_GEOM_OK], 0.0);
        c.s = s;
        c.to(1e-3, 0.0);
        assert!(rel(c.s[slot::CAP_DCREATE], 4.0 * PHI * r) <= 1e-15);
        // Other radii (a ball grew): recomputed too.
        c.r2 = 2.0 * r;
        c.to(1e-3, 0.0);
        assert!(rel(c.s[slot::CAP_DCREATE], 6.0 * PHI * r) <= 1e-15);
    }

    #[test]
    fn descriptor_matches_the_builtin_burger_table() {
        let desc = unsafe { &*rpfc_contact_plugin_v1() };
        assert_eq!(desc.n_models, 1);
        let name = |p: Str| unsafe { CStr::from_ptr(p.0) }.to_str().unwrap().to_string();
        assert_eq!(name(desc.name), "burgerfcap");
        let md = unsafe { &*desc.models };
        assert_eq!(name(md.name), "burgerfcap");
        assert_eq!(md.n_slots as usize, slot::COUNT);
        let props = BurgerFcap::PROPS;
        let names: Vec<String> = props.iter().map(|p| name(p.name)).collect();
        assert_eq!(
            names.join(" "),
            "bur_knk bur_cnk bur_knm bur_cnm bur_ksk bur_csk bur_ksm bur_csm fric bur_mode \
             bur_scheme rgap bur_force bur_slip cap_phi cap_sten cap_theta cap_compat cap_dcreate \
             cap_dbreak cap_force cap_state"
        );
        use rpfc_plugin::kind;
        let builtin = [
            (bs::KNK, kind::REAL),
            (bs::CNK, kind::REAL),
            (bs::KNM, kind::REAL),
            (bs::CNM, kind::REAL),
            (bs::KSK, kind::REAL),
            (bs::CSK, kind::REAL),
            (bs::KSM, kind::REAL),
            (bs::CSM, kind::REAL),
            (bs::FRIC, kind::REAL),
            (bs::MODE, kind::INTEGER),
            (bs::SCHEME, kind::INTEGER),
            (bs::RGAP, kind::REAL),
            (bs::FORCE, kind::VECTOR),
            (bs::SLIP, kind::BOOLEAN),
        ];
        for (p, &(off, k)) in props.iter().zip(&builtin) {
            assert_eq!((p.offset as usize, p.kind), (off, k), "{}", name(p.name));
        }
        for p in &props[..8] {
            assert!(p.flags & rpfc_plugin::PROP_HAS_MIN != 0 && p.min == 0.0);
        }
        assert_eq!(name(props[8].alias), "bur_fric");
        assert_eq!(props[8].inherit, rpfc_plugin::inherit::MIN);
        for p in &props[9..11] {
            assert_eq!((p.min, p.max, p.flags), (0.0, 1.0, 3));
        }
        assert_eq!(props[11].flags, 0, "rgap has no range");
        let ro: Vec<String> = props
            .iter()
            .filter(|p| p.read_only != 0)
            .map(|p| name(p.name))
            .collect();
        assert_eq!(
            ro.join(" "),
            "bur_force bur_slip cap_dcreate cap_dbreak cap_force cap_state"
        );
        // Every property's slots are inside the row and distinct.
        let mut used = [false; slot::COUNT];
        for p in props {
            let w = if p.kind == kind::VECTOR { 2 } else { 1 };
            for k in 0..w {
                let i = p.offset as usize + k;
                assert!(i < slot::COUNT && !used[i], "{}", name(p.name));
                used[i] = true;
            }
        }
        let list = |p: *const Str, n: u32| -> Vec<String> {
            (0..n as usize)
                .map(|i| name(unsafe { *p.add(i) }))
                .collect()
        };
        assert_eq!(
            list(md.energies, md.n_energies),
            ["estrain", "eslip", "edashpot"]
        );
        assert_eq!(
            list(md.force_parts, md.n_force_parts),
            ["burger", "capillary"]
        );
        assert_eq!(md.n_events, 0);
        let help = name(md.help);
        for w in [
            "eq. 73",
            "mirror image",
            "cap_compat 1",
            "TWOD",
            "+1/2",
            "cos theta",
            "overwrites",
        ] {
            assert!(help.contains(w), "help lacks {w}");
        }
    }
}
