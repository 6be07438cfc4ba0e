//! PFC's `hertz` contact model: the simplified Hertz–Mindlin law (reference
//! §6.4; Itasca's hertz model pages \[D-hz\]; the law as coded in the
//! Itasca-derived `rrHertz` plugin \[C6\]).
//!
//! Law, per step, with overlap δ = g_r − g_c (g_r = `rgap`; the contact is
//! active while g_c ≤ g_r), G = `hz_shear`, ν = `hz_poiss`, α = `hz_alpha`:
//! 1. Effective radius from the two curvatures κᵢ = 1/Rᵢ (a facet has
//!    κ = 0): R_h = 2/(κ₁ + κ₂), i.e. 2R₁R₂/(R₁ + R₂) for two discs and
//!    2R for a disc on a facet (\[C6\] `updateStiffCoef`).
//! 2. Coefficients (\[C6\]; reference §6.4):
//!    hₙ = (2/3)·(G/(1−ν))·√(2R_h),
//!    hₛ = (2(1−ν)/(2−ν))·α·hₙ^(1/α).
//!    Between two equal discs of radius R this is the classical Hertz law
//!    F = (4/3)E*√R* δ^1.5 with E* = G/(1−ν) and R* = R/2 (verification.md
//!    §1); on a facet hₙ = (4/3)(G/(1−ν))√R, the half-space of the same
//!    material (PFC ≥ 5 changed the ball–facet treatment, \[D-hz\]).
//! 3. Normal force Fₙ = hₙδ^α ≥ 0 (no tension); tangent normal stiffness
//!    kₙ = dFₙ/dδ = αhₙδ^(α−1).
//! 4. Shear stiffness from the normal force kₛ = hₛFₙ^((α−1)/α); with
//!    α = 1.5 this is kₛ = (2(1−ν)/(2−ν))·kₙ, Mindlin's no-slip ratio.
//! 5. Shear: `hz_mode 1` and Fₙ < Fₙ,old: the old shear force is first
//!    scaled by kₛ/kₛ,old (\[C6\]); then Fₛ* = Fₛ − c·kₛ·Δδₛ with the
//!    activation correction c of `linear` (reference §6.1 step 1; \[C6\] does
//!    not apply it to the shear increment, this crate does, as for `linear`,
//!    so that the part of the first step spent apart adds no shear force);
//!    Coulomb limit |Fₛ| ≤ μFₙ when strength may fail, `slip_change` events.
//! 6. Dashpots as `linear` with the tangent stiffnesses kₙ, kₛ of this step:
//!    F^d = f·(−2βₙ√(m_c kₙ)Δδₙ/Δt, −2βₛ√(m_c kₛ)Δδₛ/Δt), f = δ^dp_alpha
//!    when `dp_alpha` > 0, else 1; `dp_mode` 1/3 no net tension, 2/3 no shear
//!    dashpot while sliding. No moment.
//!
//! Timestep stiffness: the tangent stiffnesses kₙ, kₛ at
//! δ_t = max(δ + max(−Δδₙ, 0), [`STIFFNESS_FLOOR`]·R_h), δ and Δδₙ the
//! overlap and normal increment of the last step (0 for an inactive
//! contact), times the dashpot factor 1/(√(1+β²)−β)² of `linear`. The floor
//! keeps a contact at first touch (δ = 0, kₙ = 0) from reporting no
//! stiffness (PFC reports (hₙ, hₛ) there, a value with the wrong units);
//! adding the last closing increment looks one step ahead, so that a
//! contact loading fast does not take a step sized for the overlap it had
//! (without it, an automatic-timestep impact starting at δ = 0 rebounded
//! 70 % too fast in a test with G = 30 GPa; with it, 0.5 %). R_h is learnt
//! at the contact's first active step, so a contact that was never active
//! reports zero stiffness: the host's kinematic limit alone sizes the step
//! that brings it into contact, and a stiff, fast impact then needs a fixed
//! or a maximum timestep.
//!
//! Inheritance (reference §5.5): `fric` takes the smaller of the ends'
//! values; `hz_shear` and `hz_poiss` are combined as a pair, as PFC does
//! ([`hertz_pair`], [`Hertz::inherit`]: E* = 1/[(1−ν₁)/(2G₁) + (1−ν₂)/(2G₂)],
//! G* = 1/[(2−ν₁)/G₁ + (2−ν₂)/G₂], ν = (4G*−E*)/(2G*−E*), G = 2G*(2−ν)).
//! When the ends carry only one of the two, the contact's own value stands
//! in for the other; with either flag on both are set, as in PFC's code.
//! One material gives its G and ν back; one ν with two moduli gives the
//! harmonic mean 2G₁G₂/(G₁+G₂).
//!
//! Method `restitution e` (0 < e ≤ 1): βₙ from the fit of Thornton, Cummins
//! & Cleary (2013, Powder Technol. 233, 30–46) for a Hertz contact with a
//! tangent-stiffness dashpot and the force clipped at zero
//! (verification.md §1): a = e(h₁ + e(h₂ + … + e·h₁₀)),
//! β = √(1/(1 − (1+e)²·exp(a)) − 1), β = 0 for e = 1 (the fit leaves 0.0045
//! there). The fit assumes that clipping and a plain dashpot, so the method
//! also sets `dp_mode` 1 (3 when it was 2 or 3) and `dp_alpha` 0.
//!
//! Energies: estrain = ∫Fₙdδ + Fₛ²/(2kₛ) = Fₙδ/(α+1) + Fₛ²/(2kₛ); eslip and
//! edashpot accumulate the dissipated work as in `linear`.
//!
//! Extending: the shared pieces (activation correction, Coulomb limit,
//! dashpots, slip work) live in [`super::linear`]; a variant (e.g. rolling
//! resistance on Hertz, as \[C6\]) would append its own slots after
//! [`slot::COUNT`] and its properties after [`PROP_TABLE`], and call
//! [`Hertz::force_displacement`] on the prefix of its row, as
//! [`super::rrlinear`] does with `linear`.

use super::linear::{
    activation_correction, coulomb_limit, dashpot_stiffness_factor, restitution_arg, slip_work,
    Dashpots,
};
use super::{
    ContactModel, EndGeometry, EndProps, FdInput, FdOutput, InheritRule, MethodDef, PropDef,
    PropKind, PropValue, Stiffness,
};

/// Slot indices of the hertz row: properties, then state.
#[allow(missing_docs)]
pub mod slot {
    pub const SHEAR: usize = 0;
    pub const POISS: usize = 1;
    pub const FRIC: usize = 2;
    pub const ALPHA: usize = 3;
    pub const MODE: usize = 4;
    pub const RGAP: usize = 5;
    pub const DP_N: usize = 6;
    pub const DP_S: usize = 7;
    pub const DP_MODE: usize = 8;
    pub const DP_ALPHA: usize = 9;
    /// `hz_force` (Fₙ, Fₛ): two slots.
    pub const FN: usize = 10;
    pub const FS: usize = 11;
    pub const SLIP: usize = 12;
    /// `dp_force` (Fₙ, Fₛ): two slots.
    pub const DFN: usize = 13;
    pub const DFS: usize = 14;
    /// Effective radius R_h of the last active step (0: never active).
    pub const RH: usize = 15;
    /// Overlap δ of the last step (0 when inactive).
    pub const DELTA: usize = 16;
    /// Closing of the last step, max(−Δδₙ, 0) (0 when inactive).
    pub const CLOSING: usize = 17;
    pub const ESLIP: usize = 18;
    pub const EDASH: usize = 19;
    pub const COUNT: usize = 20;
}

/// Property indices (into [`PROP_TABLE`]).
const IDX_SHEAR: usize = 0;
const IDX_POISS: usize = 1;
const IDX_ALPHA: usize = 3;
const IDX_DP_N: u32 = 6;
const IDX_DP_MODE: u32 = 8;
const IDX_DP_ALPHA: u32 = 9;

/// The Hertz pair rule (reference §5.5, PFC's hertz model \[C6\]): from the
/// ends' shear moduli G₁, G₂ and Poisson's ratios ν₁, ν₂,
/// E* = 1/[(1−ν₁)/(2G₁) + (1−ν₂)/(2G₂)], G* = 1/[(2−ν₁)/G₁ + (2−ν₂)/G₂],
/// ν = (4G*−E*)/(2G*−E*), G = 2G*(2−ν). Returns (G, ν); one material
/// gives (G, ν) back, one ν with two moduli gives 2G₁G₂/(G₁+G₂) and ν.
/// None when a modulus is 0 (nothing is inherited, as in PFC).
pub fn hertz_pair(g1: f64, g2: f64, nu1: f64, nu2: f64) -> Option<(f64, f64)> {
    if g1 * g2 == 0.0 {
        return None;
    }
    let es = 1.0 / ((1.0 - nu1) / (2.0 * g1) + (1.0 - nu2) / (2.0 * g2));
    let gs = 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
    let nu = (4.0 * gs - es) / (2.0 * gs - es);
    Some((2.0 * gs * (2.0 - nu), nu))
}

/// Relative overlap floor for the timestep stiffness: the tangent
/// stiffnesses are evaluated at δ ≥ `STIFFNESS_FLOOR`·R_h.
pub const STIFFNESS_FLOOR: f64 = 1e-3;

/// The coefficients h₁…h₁₀ of the Thornton, Cummins & Cleary (2013) fit
/// (verification.md §1).
const TCC_H: [f64; 10] = [
    -6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29, -11342.18, 6276.757,
    -1489.915,
];

#[allow(clippy::too_many_arguments)]
const fn p(
    name: &'static str,
    kind: PropKind,
    offset: usize,
    default: f64,
    read_only: bool,
    inherit: Option<InheritRule>,
    min: Option<f64>,
    max: Option<f64>,
    help: &'static str,
) -> PropDef {
    PropDef {
        default,
        read_only,
        inherit,
        min,
        max,
        ..PropDef::new(name, kind, offset, help)
    }
}

use PropKind::*;
/// The hertz property table.
pub const PROP_TABLE: [PropDef; 13] = [
    p(
        "hz_shear",
        Real,
        slot::SHEAR,
        0.0,
        false,
        Some(InheritRule::ByModel),
        Some(0.0),
        None,
        "shear modulus G [stress]",
    ),
    p(
        "hz_poiss",
        Real,
        slot::POISS,
        0.0,
        false,
        Some(InheritRule::ByModel),
        None,
        Some(0.5),
        "Poisson's ratio, in (-1, 0.5]",
    ),
    p(
        "fric",
        Real,
        slot::FRIC,
        0.0,
        false,
        Some(InheritRule::Min),
        Some(0.0),
        None,
        "friction coefficient",
    ),
    p(
        "hz_alpha",
        Real,
        slot::ALPHA,
        1.5,
        false,
        None,
        None,
        None,
        "exponent of the normal force law, > 1 (1.5: Hertz)",
    ),
    p(
        "hz_mode",
        Integer,
        slot::MODE,
        0.0,
        false,
        None,
        Some(0.0),
        Some(1.0),
        "0 plain shear update, 1 scale the shear force by ks/ks_old when Fn drops",
    ),
    p(
        "rgap",
        Real,
        slot::RGAP,
        0.0,
        false,
        None,
        None,
        None,
        "reference gap",
    ),
    p(
        "dp_nratio",
        Real,
        slot::DP_N,
        0.0,
        false,
        None,
        Some(0.0),
        None,
        "normal critical damping ratio",
    ),
    p(
        "dp_sratio",
        Real,
        slot::DP_S,
        0.0,
        false,
        None,
        Some(0.0),
        None,
        "shear critical damping ratio",
    ),
    p(
        "dp_mode",
        Integer,
        slot::DP_MODE,
        0.0,
        false,
        None,
        Some(0.0),
        Some(3.0),
        "dashpot mode 0-3",
    ),
    p(
        "dp_alpha",
        Real,
        slot::DP_ALPHA,
        0.0,
        false,
        None,
        Some(0.0),
        None,
        "dashpot force exponent: F^d scaled by overlap^dp_alpha when > 0",
    ),
    p(
        "hz_force",
        Vector,
        slot::FN,
        0.0,
        true,
        None,
        None,
        None,
        "Hertz force (Fn compression positive, Fs)",
    ),
    p(
        "hz_slip",
        Boolean,
        slot::SLIP,
        0.0,
        true,
        None,
        None,
        None,
        "sliding state",
    ),
    p(
        "dp_force",
        Vector,
        slot::DFN,
        0.0,
        true,
        None,
        None,
        None,
        "dashpot force (Fn, Fs)",
    ),
];
static PROPS: &[PropDef] = &PROP_TABLE;

static METHODS: &[MethodDef] = &[MethodDef {
    name: "restitution",
    args: &["e"],
    help: "dp_nratio for a normal restitution coefficient 0 < e <= 1 from the fit of \
           Thornton, Cummins & Cleary (2013, Powder Technol. 233) for a tangent-stiffness \
           dashpot with the force clipped at zero; also sets dp_mode 1 (3 if it was 2 or 3) \
           and dp_alpha 0, which the fit assumes",
}];

/// PFC's hertz model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hertz;

/// Effective radius R_h = 2/(κ₁ + κ₂) with κ = 1/R (0 for a flat end):
/// 2R₁R₂/(R₁+R₂) for two discs, 2R for a disc on a facet; 0 when neither
/// end is curved.
#[inline]
pub fn effective_radius(geom: &EndGeometry) -> f64 {
    let k = |r: f64| if r > 0.0 { 1.0 / r } else { 0.0 };
    let sum = k(geom.r1) + k(geom.r2);
    if sum > 0.0 {
        2.0 / sum
    } else {
        0.0
    }
}

/// The coefficients (hₙ, hₛ) for G, ν, α and R_h:
/// hₙ = (2/3)(G/(1−ν))√(2R_h), hₛ = (2(1−ν)/(2−ν))·α·hₙ^(1/α).
#[inline]
pub fn coefficients(g: f64, nu: f64, alpha: f64, rh: f64) -> (f64, f64) {
    let hn = 2.0 / 3.0 * (g / (1.0 - nu)) * (2.0 * rh).sqrt();
    let hs = (2.0 * (1.0 - nu) / (2.0 - nu)) * alpha * hn.powf(1.0 / alpha);
    (hn, hs)
}

/// Tangent stiffnesses (kₙ, kₛ) and the force Fₙ at overlap δ ≥ 0:
/// Fₙ = hₙδ^α, kₙ = αhₙδ^(α−1), kₛ = hₛFₙ^((α−1)/α).
#[inline]
fn tangent(hn: f64, hs: f64, alpha: f64, delta: f64) -> (f64, f64, f64) {
    let fnh = hn * delta.powf(alpha);
    let kn = alpha * hn * delta.powf(alpha - 1.0);
    let ks = hs * fnh.powf((alpha - 1.0) / alpha);
    (fnh, kn, ks)
}

/// Critical damping ratio of a Hertz contact (tangent-stiffness dashpot,
/// force clipped at zero) for the normal restitution coefficient `e`: the
/// fit of Thornton, Cummins & Cleary (2013) (verification.md §1),
/// a = e(h₁ + e(h₂ + … + e·h₁₀)), β = √(1/(1 − (1+e)²eᵃ) − 1); 0 for e = 1.
pub fn hertz_damping_ratio(e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let a = e * TCC_H.iter().rev().fold(0.0, |acc, &h| h + e * acc);
    let x = (1.0 + e) * (1.0 + e) * a.exp();
    (1.0 / (1.0 - x) - 1.0).sqrt()
}

impl Hertz {
    /// The pair rule for a row: `hz_shear` and `hz_poiss` from both ends'
    /// surface properties of those names, an end pair missing one of them
    /// using the row's own value for it; both are set (as PFC's hertz
    /// does), through `set_prop`.
    fn inherit_pair(&self, s: &mut [f64], ends: &dyn EndProps) -> Result<(), String> {
        let (own_g, own_nu) = (s[slot::SHEAR], s[slot::POISS]);
        let (g1, g2) = ends.pair("hz_shear").unwrap_or((own_g, own_g));
        let (n1, n2) = ends.pair("hz_poiss").unwrap_or((own_nu, own_nu));
        let refuse = |what: String| {
            Err(format!(
                "the values of hz_shear and hz_poiss inherited from the ball/wall properties are refused: {what}"
            ))
        };
        if g1 < 0.0 || g2 < 0.0 {
            return refuse(format!("hz_shear {g1:e} and {g2:e} must not be negative"));
        }
        if !(n1 > -1.0 && n1 <= 0.5 && n2 > -1.0 && n2 <= 0.5) {
            return refuse(format!("hz_poiss {n1} and {n2} must be in (-1, 0.5]"));
        }
        let Some((g, nu)) = hertz_pair(g1, g2, n1, n2) else {
            return Ok(());
        };
        for (i, v) in [(IDX_SHEAR, g), (IDX_POISS, nu)] {
            if let Err(e) = self.set_prop(s, i, &PropValue::Real(v)) {
                return refuse(e);
            }
        }
        Ok(())
    }
}

impl ContactModel for Hertz {
    fn name(&self) -> &'static str {
        "hertz"
    }
    /// `fric` by the generic rule; `hz_shear` and `hz_poiss` as a pair
    /// ([`hertz_pair`]) when either flag is on. Every value is applied that
    /// the model accepts; the pair's refusal is reported first.
    fn inherit(&self, s: &mut [f64], mask: u64, ends: &dyn EndProps) -> Result<(), String> {
        let pair = if mask & ((1 << IDX_SHEAR) | (1 << IDX_POISS)) != 0 {
            self.inherit_pair(s, ends)
        } else {
            Ok(())
        };
        let rest = super::props::inherit_generic(self, s, mask, ends);
        pair.and(rest)
    }
    fn props(&self) -> &'static [PropDef] {
        PROPS
    }
    fn slots(&self) -> usize {
        slot::COUNT
    }
    fn methods(&self) -> &'static [MethodDef] {
        METHODS
    }
    fn energies(&self) -> &'static [&'static str] {
        &["estrain", "eslip", "edashpot"]
    }
    fn events(&self) -> &'static [&'static str] {
        &["contact_activated", "slip_change"]
    }
    fn help(&self) -> &'static str {
        "hertz: Fn = hn*overlap^hz_alpha, hn = (2/3)(G/(1-nu))sqrt(2 R_h), R_h = 2/(1/R1+1/R2) \
         (a facet: R_h = 2R); shear incremental with ks = hs*Fn^((a-1)/a), \
         hs = (2(1-nu)/(2-nu)) a hn^(1/a) (hz_mode 1: Fs scaled by ks/ks_old when Fn drops); \
         Coulomb |Fs| <= fric*Fn; dashpots on the tangent stiffnesses (dp_mode 0-3, \
         times overlap^dp_alpha). G = hz_shear, nu = hz_poiss in (-1, 0.5], fric inherited \
         (minimum) and G, nu as a pair (PFC's rule: E* = 1/((1-nu1)/(2G1) + (1-nu2)/(2G2)), \
         G* = 1/((2-nu1)/G1 + (2-nu2)/G2), nu = (4G*-E*)/(2G*-E*), G = 2G*(2-nu)) from \
         ball/wall properties unless set. Method restitution e \
         (Thornton et al. 2013; sets dp_mode 1, dp_alpha 0). Source: PFC hertz model \
         (reference 6.4)."
    }
    fn set_prop(&self, s: &mut [f64], idx: usize, v: &PropValue) -> Result<(), String> {
        if let Some(x) = v.as_f64().filter(|x| x.is_finite()) {
            if idx == IDX_POISS && !(x > -1.0 && x <= 0.5) {
                return Err(format!(
                    "property hz_poiss (Poisson's ratio) must be in (-1, 0.5], got {x}"
                ));
            }
            if idx == IDX_ALPHA && x <= 1.0 {
                return Err(format!(
                    "property hz_alpha (force exponent) must be > 1, got {x}"
                ));
            }
        }
        super::set_prop_generic(PROPS, s, idx, v)
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        _geom: &EndGeometry,
    ) -> Result<u64, String> {
        if idx != 0 {
            return Err(format!("hertz has no method #{idx}"));
        }
        let e = restitution_arg(args)?;
        let beta = hertz_damping_ratio(e);
        if e < 0.01 || !beta.is_finite() {
            return Err(format!(
                "restitution e = {e:e} is below the range of the Thornton et al. fit (it needs e >= 0.01)"
            ));
        }
        s[slot::DP_N] = beta;
        // The fit clips the force at zero (no-tension dashpot) and uses a
        // plain dashpot: dp_mode 1 (3 keeps the shear part), dp_alpha 0.
        s[slot::DP_MODE] = ((s[slot::DP_MODE] as i64 & 2) | 1) as f64;
        s[slot::DP_ALPHA] = 0.0;
        Ok((1 << IDX_DP_N) | (1 << IDX_DP_MODE) | (1 << IDX_DP_ALPHA))
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        s[slot::RGAP]
    }
    #[inline]
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        gap <= s[slot::RGAP]
    }
    #[inline(always)]
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        let alpha = s[slot::ALPHA];
        let rh = effective_radius(&inp.geom);
        let (hn, hs) = coefficients(s[slot::SHEAR], s[slot::POISS], alpha, rh);
        let overlap = s[slot::RGAP] - inp.gap;
        let c = activation_correction(inp, overlap);
        let delta = overlap.max(0.0);
        let (fnh, kn, ks) = tangent(hn, hs, alpha, delta);
        let fn_old = s[slot::FN];
        let mut fs_old = s[slot::FS];
        if s[slot::MODE] != 0.0 && fnh < fn_old {
            let ks_old = hs * fn_old.powf((alpha - 1.0) / alpha);
            if ks_old > 0.0 {
                fs_old *= ks / ks_old;
            }
        }
        let trial = fs_old - c * ks * inp.ds;
        let (fs, slip) = coulomb_limit(
            trial,
            s[slot::FRIC] * fnh,
            inp.can_fail,
            s[slot::SLIP] != 0.0,
            &mut out.events,
        );
        let dp_alpha = s[slot::DP_ALPHA];
        let fac = if dp_alpha > 0.0 {
            delta.powf(dp_alpha)
        } else {
            1.0
        };
        let dp = Dashpots {
            bn: s[slot::DP_N],
            bs: s[slot::DP_S],
            mode: s[slot::DP_MODE],
        };
        let (dfn, dfs) = dp.forces(kn, ks, fac, fnh, slip, inp);
        if inp.track_energy {
            s[slot::ESLIP] += slip_work(slip, fs, trial, ks);
            s[slot::EDASH] -= dfn * inp.dn + dfs * inp.ds;
        }
        s[slot::FN] = fnh;
        s[slot::FS] = fs;
        s[slot::SLIP] = slip as u8 as f64;
        s[slot::DFN] = dfn;
        s[slot::DFS] = dfs;
        s[slot::RH] = rh;
        s[slot::DELTA] = delta;
        s[slot::CLOSING] = (-inp.dn).max(0.0);
        out.fn_ = fnh + dfn;
        out.fs = fs + dfs;
        out.moment = 0.0;
    }
    fn deactivate(&self, s: &mut [f64]) {
        s[slot::FN] = 0.0;
        s[slot::FS] = 0.0;
        s[slot::SLIP] = 0.0;
        s[slot::DFN] = 0.0;
        s[slot::DFS] = 0.0;
        s[slot::DELTA] = 0.0;
        s[slot::CLOSING] = 0.0;
    }
    #[inline]
    fn created(&self, s: &mut [f64], geom: &EndGeometry) {
        // The timestep sees this contact's stiffness before its first step.
        s[slot::RH] = effective_radius(geom);
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        let rh = s[slot::RH];
        if rh <= 0.0 {
            return (0.0, 0.0);
        }
        let alpha = s[slot::ALPHA];
        let (hn, hs) = coefficients(s[slot::SHEAR], s[slot::POISS], alpha, rh);
        let delta = (s[slot::DELTA] + s[slot::CLOSING]).max(STIFFNESS_FLOOR * rh);
        let (_, kn, ks) = tangent(hn, hs, alpha, delta);
        let dp_alpha = s[slot::DP_ALPHA];
        let fac = if dp_alpha > 0.0 {
            delta.powf(dp_alpha)
        } else {
            1.0
        };
        Dashpots {
            bn: s[slot::DP_N],
            bs: s[slot::DP_S],
            mode: s[slot::DP_MODE],
        }
        .coefficients(kn, ks, fac, m_eff)
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> Stiffness {
        let rh = s[slot::RH];
        if rh <= 0.0 {
            return Stiffness::default();
        }
        let alpha = s[slot::ALPHA];
        let (hn, hs) = coefficients(s[slot::SHEAR], s[slot::POISS], alpha, rh);
        let delta = (s[slot::DELTA] + s[slot::CLOSING]).max(STIFFNESS_FLOOR * rh);
        let (_, kn, ks) = tangent(hn, hs, alpha, delta);
        Stiffness {
            kn: kn * dashpot_stiffness_factor(s[slot::DP_N]),
            ks: ks * dashpot_stiffness_factor(s[slot::DP_S]),
            kr: 0.0,
        }
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["elastic", "dashpot"]
    }
    fn force_part(&self, s: &[f64], _c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        super::linear::elastic_or_dashpot(s, [slot::FN, slot::FS, slot::DFN, slot::DFS], idx)
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0 => {
                let alpha = s[slot::ALPHA];
                let fnh = s[slot::FN];
                let mut e = fnh * s[slot::DELTA] / (alpha + 1.0);
                let (_, hs) = coefficients(s[slot::SHEAR], s[slot::POISS], alpha, s[slot::RH]);
                let ks = hs * fnh.powf((alpha - 1.0) / alpha);
                if ks > 0.0 {
                    e += s[slot::FS] * s[slot::FS] / (2.0 * ks);
                }
                e
            }
            1 => s[slot::ESLIP],
            2 => s[slot::EDASH],
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_models::event;

    #[test]
    fn the_pair_rule_of_one_material_and_of_one_poisson_ratio() {
        // One material is itself; one ν with two moduli gives the harmonic
        // mean of the moduli and keeps ν.
        let (g, nu) = hertz_pair(3e10, 3e10, 0.25, 0.25).unwrap();
        assert!((g / 3e10 - 1.0).abs() < 1e-15 && (nu - 0.25).abs() < 1e-15);
        let (g, nu) = hertz_pair(1e9, 3e9, 0.3, 0.3).unwrap();
        assert!((g / 1.5e9 - 1.0).abs() < 1e-14 && (nu - 0.3).abs() < 1e-14);
        assert_eq!(hertz_pair(0.0, 3e9, 0.3, 0.3), None);
    }

    const G: f64 = 3e9;
    const NU: f64 = 0.25;

    fn row() -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT];
        Hertz.init(&mut s);
        s[slot::SHEAR] = G;
        s[slot::POISS] = NU;
        s
    }

    fn input(gap: f64, geom: EndGeometry) -> FdInput {
        FdInput {
            gap,
            dt: 1e-7,
            geom,
            m_eff: 1e-3,
            can_fail: true,
            ..Default::default()
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn normal_force_two_discs() {
        // R1 = 1 mm, R2 = 3 mm: R_h = 2·3/4 mm = 1.5 mm.
        let g = EndGeometry {
            r1: 1e-3,
            r2: 3e-3,
            gap: 0.0,
        };
        assert!(rel(effective_radius(&g), 1.5e-3) < 1e-15);
        let hn = 2.0 / 3.0 * (G / (1.0 - NU)) * (2.0 * 1.5e-3f64).sqrt();
        // = (2/3)·4e9·0.0547723 = 1.460593e8
        assert!(rel(hn, 1.460593e8) < 1e-6);
        let mut s = row();
        let mut out = FdOutput::default();
        let d: f64 = 2e-6;
        Hertz.force_displacement(&mut s, &input(-d, g), &mut out);
        let f = hn * d.powf(1.5);
        assert!(rel(out.fn_, f) < 1e-12, "{} vs {f}", out.fn_);
        assert!(rel(f, 0.4131182) < 1e-6, "f = {f}");
        assert_eq!(out.moment, 0.0);
        // Equal discs: the classical law (4/3)E*√R* with E* = G/(1−ν), R* = R/2.
        let r = 1e-3;
        let (hn_eq, _) = coefficients(
            G,
            NU,
            1.5,
            effective_radius(&EndGeometry {
                r1: r,
                r2: r,
                gap: 0.0,
            }),
        );
        let k = 4.0 / 3.0 * (G / (1.0 - NU)) * (r / 2.0f64).sqrt();
        assert!(rel(hn_eq, k) < 1e-14);
    }

    #[test]
    fn normal_force_disc_on_facet() {
        let r = 2e-3;
        let g = EndGeometry {
            r1: r,
            r2: 0.0,
            gap: 0.0,
        };
        assert_eq!(effective_radius(&g), 2.0 * r);
        let (hn, _) = coefficients(G, NU, 1.5, effective_radius(&g));
        // (4/3)(G/(1−ν))√R = (4/3)·4e9·0.0447214 = 2.385139e8.
        let want = 4.0 / 3.0 * (G / (1.0 - NU)) * r.sqrt();
        assert!(rel(hn, want) < 1e-14);
        assert!(rel(want, 2.385139e8) < 1e-6);
        let mut s = row();
        let mut out = FdOutput::default();
        let d: f64 = 1e-6;
        Hertz.force_displacement(&mut s, &input(-d, g), &mut out);
        assert!(rel(out.fn_, want * 1e-9) < 1e-12, "fn = {}", out.fn_);
        assert!(rel(out.fn_, 0.2385139) < 1e-6);
        // No tension: an active contact at zero overlap has no force.
        Hertz.force_displacement(&mut s, &input(0.0, g), &mut out);
        assert_eq!(out.fn_, 0.0);
    }

    #[test]
    fn tangent_stiffness_and_timestep() {
        let g = EndGeometry {
            r1: 1e-3,
            r2: 1e-3,
            gap: 0.0,
        };
        let rh = effective_radius(&g);
        let (hn, hs) = coefficients(G, NU, 1.5, rh);
        let d: f64 = 4e-6;
        let mut s = row();
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &input(-d, g), &mut out);
        let k = Hertz.stiffness(&s, 1e-7);
        let kn = 1.5 * hn * d.sqrt();
        assert!(rel(k.kn, kn) < 1e-12);
        // kn = 1.5·hn·2e-3 with hn = (2/3)·4e9·√2e-3 = 1.192570e8 → 3.577709e5.
        assert!(rel(k.kn, 3.577709e5) < 1e-6, "kn = {}", k.kn);
        // Mindlin's ratio for α = 1.5: ks/kn = 2(1−ν)/(2−ν) = 6/7.
        assert!(rel(k.ks, kn * 6.0 / 7.0) < 1e-12, "ks = {}", k.ks);
        assert!(rel(hs * (hn * d.powf(1.5)).powf(1.0 / 3.0), k.ks) < 1e-12);
        // Secant check of the tangent: (F(δ+h) − F(δ−h))/2h.
        let h = 1e-9;
        let sec = hn * ((d + h).powf(1.5) - (d - h).powf(1.5)) / (2.0 * h);
        assert!(rel(sec, kn) < 1e-6);
        // After deactivation: the floor δ = 1e-3·R_h.
        Hertz.deactivate(&mut s);
        let k0 = Hertz.stiffness(&s, 1e-7);
        assert!(rel(k0.kn, 1.5 * hn * (1e-3 * rh).sqrt()) < 1e-12);
        // Closing fast: evaluated one closing increment ahead.
        let mut sc = row();
        let inp = FdInput {
            dn: -3e-6,
            ..input(-d, g)
        };
        Hertz.force_displacement(&mut sc, &inp, &mut out);
        let kc = Hertz.stiffness(&sc, 1e-7);
        assert!(rel(kc.kn, 1.5 * hn * (d + 3e-6).sqrt()) < 1e-12);
        // Never active: nothing known.
        assert_eq!(Hertz.stiffness(&row(), 1e-7), Stiffness::default());
        // The dashpot factor of linear.
        let mut sd = s.clone();
        sd[slot::DP_N] = 0.3;
        let kd = Hertz.stiffness(&sd, 1e-7);
        assert!(rel(kd.kn, k0.kn * dashpot_stiffness_factor(0.3)) < 1e-14);
    }

    #[test]
    fn shear_limit_and_slip_events() {
        let g = EndGeometry {
            r1: 1e-3,
            r2: 0.0,
            gap: 0.0,
        };
        let mut s = row();
        s[slot::FRIC] = 0.5;
        let d: f64 = 1e-6;
        let (hn, hs) = coefficients(G, NU, 1.5, effective_radius(&g));
        let fnh = hn * d.powf(1.5);
        let ks = hs * fnh.powf(1.0 / 3.0);
        let mut out = FdOutput::default();
        // Small increment: elastic, Fs = −ks·Δδs.
        let inp = FdInput {
            ds: 1e-8,
            ..input(-d, g)
        };
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert!(rel(out.fs, -ks * 1e-8) < 1e-12, "fs = {}", out.fs);
        assert_eq!(out.events, 0);
        // Large increment: capped at μFn, slip starts.
        let inp = FdInput {
            ds: 1e-5,
            ..input(-d, g)
        };
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert!(rel(out.fs, -0.5 * fnh) < 1e-12, "fs = {}", out.fs);
        assert_eq!(out.events, event::SLIP_START);
        assert_eq!(s[slot::SLIP], 1.0);
        // Reverse: back inside the cone, slip ends.
        let inp = FdInput {
            ds: -1e-8,
            ..input(-d, g)
        };
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert!(rel(out.fs, -0.5 * fnh + ks * 1e-8) < 1e-12);
        assert_eq!(out.events, event::SLIP_END);
        // Elastic stage of solve elastic: no cap.
        let inp = FdInput {
            ds: 1e-5,
            can_fail: false,
            ..input(-d, g)
        };
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert!(out.fs.abs() > fnh);
    }

    #[test]
    fn hz_mode_scales_shear_when_unloading() {
        let g = EndGeometry {
            r1: 1e-3,
            r2: 0.0,
            gap: 0.0,
        };
        let (hn, hs) = coefficients(G, NU, 1.5, effective_radius(&g));
        let ks_at = |d: f64| hs * (hn * d.powf(1.5)).powf(1.0 / 3.0);
        for mode in [0.0, 1.0] {
            let mut s = row();
            s[slot::FRIC] = 1.0;
            s[slot::MODE] = mode;
            let mut out = FdOutput::default();
            let inp = FdInput {
                ds: 1e-8,
                ..input(-2e-6, g)
            };
            Hertz.force_displacement(&mut s, &inp, &mut out);
            let fs1 = out.fs;
            // Unload to δ = 1e-6 with no shear increment.
            Hertz.force_displacement(&mut s, &input(-1e-6, g), &mut out);
            let want = if mode == 1.0 {
                fs1 * ks_at(1e-6) / ks_at(2e-6)
            } else {
                fs1
            };
            assert!(
                rel(out.fs, want) < 1e-12,
                "mode {mode}: {} vs {want}",
                out.fs
            );
        }
    }

    #[test]
    fn dashpot_on_tangent_stiffness_and_dp_alpha() {
        let g = EndGeometry {
            r1: 1e-3,
            r2: 0.0,
            gap: 0.0,
        };
        let (hn, _) = coefficients(G, NU, 1.5, effective_radius(&g));
        let d: f64 = 1e-6;
        let kn = 1.5 * hn * d.sqrt();
        let mut s = row();
        s[slot::DP_N] = 0.2;
        let inp = FdInput {
            dn: -1e-9,
            ..input(-d, g)
        };
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &inp, &mut out);
        let dfn = 2.0 * 0.2 * (1e-3 * kn).sqrt() * 1e-9 / 1e-7;
        assert!(rel(s[slot::DFN], dfn) < 1e-12);
        s[slot::DP_ALPHA] = 0.5;
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert!(rel(s[slot::DFN], dfn * d.sqrt()) < 1e-12);
        // dp_mode 1: no net tension while opening fast.
        s[slot::DP_ALPHA] = 0.0;
        s[slot::DP_MODE] = 1.0;
        let inp = FdInput {
            dn: 1e-3,
            ..input(-d, g)
        };
        Hertz.force_displacement(&mut s, &inp, &mut out);
        assert_eq!(out.fn_, 0.0);
    }

    #[test]
    fn energies() {
        let g = EndGeometry {
            r1: 1e-3,
            r2: 0.0,
            gap: 0.0,
        };
        let (hn, hs) = coefficients(G, NU, 1.5, effective_radius(&g));
        let d: f64 = 1e-6;
        let mut s = row();
        s[slot::FRIC] = 1.0;
        let inp = FdInput {
            ds: 1e-8,
            track_energy: true,
            ..input(-d, g)
        };
        let mut out = FdOutput::default();
        Hertz.force_displacement(&mut s, &inp, &mut out);
        let fnh = hn * d.powf(1.5);
        let ks = hs * fnh.powf(1.0 / 3.0);
        let fs = ks * 1e-8;
        let want = hn * d.powf(2.5) / 2.5 + fs * fs / (2.0 * ks);
        assert!(rel(Hertz.energy(&s, 0), want) < 1e-12);
    }

    #[test]
    fn restitution_from_thornton_fit() {
        // verification.md §1: e = 0.2, 0.5, 0.8, 0.95 → β.
        for (e, beta) in [
            (0.2, 0.66681),
            (0.5, 0.23303),
            (0.8, 0.06790),
            (0.95, 0.01566),
        ] {
            let mut s = row();
            s[slot::DP_ALPHA] = 0.7;
            let set = Hertz
                .method(&mut s, 0, &[Some(e)], &EndGeometry::default())
                .unwrap();
            assert!(
                (s[slot::DP_N] - beta).abs() < 1e-4,
                "e {e}: {}",
                s[slot::DP_N]
            );
            assert_eq!(s[slot::DP_MODE], 1.0);
            assert_eq!(s[slot::DP_ALPHA], 0.0);
            assert_eq!(set, (1 << 6) | (1 << 8) | (1 << 9));
        }
        let mut s = row();
        s[slot::DP_MODE] = 2.0;
        Hertz
            .method(&mut s, 0, &[Some(1.0)], &EndGeometry::default())
            .unwrap();
        assert_eq!(s[slot::DP_N], 0.0);
        assert_eq!(s[slot::DP_MODE], 3.0);
    }

    #[test]
    fn bad_input_names_the_property_and_leaves_the_row() {
        let m = Hertz;
        let s0 = row();
        let idx = |n: &str| super::super::find_prop(PROPS, n).unwrap();
        for (name, v) in [
            ("hz_poiss", -1.0),
            ("hz_poiss", 0.51),
            ("hz_poiss", -2.0),
            ("hz_shear", -1.0),
            ("hz_alpha", 1.0),
            ("hz_alpha", 0.5),
        ] {
            let mut s = s0.clone();
            let err = m
                .set_prop(&mut s, idx(name), &PropValue::Real(v))
                .unwrap_err();
            assert!(err.contains(name), "{err}");
            assert_eq!(s, s0);
        }
        let mut s = s0.clone();
        m.set_prop(&mut s, idx("hz_poiss"), &PropValue::Real(0.5))
            .unwrap();
        m.set_prop(&mut s, idx("hz_poiss"), &PropValue::Real(-0.9))
            .unwrap();
        m.set_prop(&mut s, idx("hz_alpha"), &PropValue::Real(1.01))
            .unwrap();
        assert_eq!(s[slot::POISS], -0.9);
        for e in [0.0, -0.5, 1.0001, f64::NAN] {
            let mut s = s0.clone();
            let err = m
                .method(&mut s, 0, &[Some(e)], &EndGeometry::default())
                .unwrap_err();
            assert!(err.contains(" e "), "{err}");
            assert_eq!(
                s.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                s0.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
        assert!(m
            .method(&mut row(), 0, &[None], &EndGeometry::default())
            .is_err());
        // Defaults: α = 1.5.
        assert_eq!(s0[slot::ALPHA], 1.5);
    }

    #[test]
    fn restitution_below_the_fit_is_refused() {
        let m = Hertz;
        let mut s = vec![0.0; slot::COUNT];
        m.init(&mut s);
        let g = EndGeometry {
            r1: 1.0,
            r2: 1.0,
            gap: 0.0,
        };
        let e = m.method(&mut s, 0, &[Some(1e-100)], &g).unwrap_err();
        assert!(e.contains("Thornton"), "{e}");
        assert_eq!(s[slot::DP_N], 0.0);
    }
}
