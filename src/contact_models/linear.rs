//! PFC's `linear` contact model (reference §6.1; Itasca's linear model page).
//!
//! Law, per step, with overlap δ = g_r − g_c (g_r = `rgap`):
//! 1. Activation correction: on the step the contact becomes active,
//!    c = −δ/Δδₙ, the fraction of the step spent in contact; 1 when Δδₙ = 0
//!    or when c < 0 (the contact opens while overlapping, so it was in
//!    contact the whole step: Itasca's `if (correction < 0) correction = 1`,
//!    reference §6.1); at most 1 (a contact made active while already
//!    overlapping, e.g. created so, was also in contact the whole step).
//!    Else c = 1.
//! 2. Normal: `lin_mode 0` Fₙ = kₙδ; `lin_mode 1` Fₙ ← Fₙ − c kₙΔδₙ; then
//!    Fₙ ← max(Fₙ, 0) (no tension).
//! 3. Shear: Fₛ* = Fₛ − c kₛΔδₛ; if strength may fail and |Fₛ*| > μFₙ then
//!    Fₛ = μFₙ·Fₛ*/|Fₛ*| (sliding, `slip_change` on each transition).
//! 4. Dashpots: cₙ = 2βₙ√(m_c kₙ), cₛ = 2βₛ√(m_c kₛ),
//!    F^d = (−cₙΔδₙ/Δt, −cₛΔδₛ/Δt); `dp_mode` 1/3: no net tension
//!    (Fₙ + F^dₙ ≥ 0); 2/3: no shear dashpot while sliding.
//! 5. Force = linear part + dashpot part; no moment.
//!
//! Effective stiffness for the timestep: kₙ/(√(1+βₙ²)−βₙ)² (and kₛ likewise)
//! when the dashpot ratio is non-zero (reference §6.1 step 8).
//! Energies: estrain = Fₙ²/2kₙ + Fₛ²/2kₛ; eslip and edashpot accumulate the
//! dissipated work.
//!
//! Methods: `deformability emod E kratio κ` (reference §5.4) and
//! `restitution e`, which sets βₙ = −ln e/√(π² + ln² e) (verification.md
//! §2.1: the damped linear oscillator, e.g. Schwager & Pöschel 2007). That
//! closed form assumes the contact ends when the overlap returns to zero, so
//! the dashpot may pull near the end: the method clears the no-tension part
//! of `dp_mode` (1 → 0, 3 → 2; the default 0 stays 0). With `dp_mode` 1 or 3
//! the contact ends earlier and e comes out higher.
//!
//! Shared pieces: [`activation_correction`], [`coulomb_limit`],
//! [`slip_work`], [`Dashpots`] and [`dashpot_stiffness_factor`] are used by
//! `rrlinear` (which runs this law on the prefix of its row) and `hertz`;
//! a model built on PFC's framework should call them rather than copy them.
//! To extend `linear` itself, add slots before [`slot::COUNT`] and rows to
//! [`PROP_TABLE`] (after the existing ones: `rrlinear` copies the table as
//! its prefix and relies on the indices of `kn`, `ks` and `dp_nratio`).

use super::{
    event, ContactModel, EndGeometry, FdInput, FdOutput, InheritRule, MethodDef, PropDef, PropKind,
    Stiffness,
};

/// Slot indices of the linear row: one constant per slot, named after the
/// property or state it holds.
#[allow(missing_docs)]
pub mod slot {
    pub const KN: usize = 0;
    pub const KS: usize = 1;
    pub const FRIC: usize = 2;
    pub const MODE: usize = 3;
    pub const RGAP: usize = 4;
    pub const DP_N: usize = 5;
    pub const DP_S: usize = 6;
    pub const DP_MODE: usize = 7;
    pub const USER_AREA: usize = 8;
    pub const EMOD: usize = 9;
    pub const KRATIO: usize = 10;
    pub const FN: usize = 11;
    pub const FS: usize = 12;
    pub const SLIP: usize = 13;
    pub const DFN: usize = 14;
    pub const DFS: usize = 15;
    pub const ESLIP: usize = 16;
    pub const EDASH: usize = 17;
    pub const COUNT: usize = 18;
}

#[allow(clippy::too_many_arguments)]
const fn p(
    name: &'static str,
    kind: PropKind,
    offset: usize,
    read_only: bool,
    inherit: Option<InheritRule>,
    min: Option<f64>,
    max: Option<f64>,
    help: &'static str,
) -> PropDef {
    PropDef {
        read_only,
        inherit,
        min,
        max,
        ..PropDef::new(name, kind, offset, help)
    }
}

use PropKind::*;
/// Number of properties of the linear model (the length of [`PROP_TABLE`]).
pub const N_PROPS: usize = 14;

/// The linear model's property table as an array, so that models built on
/// `linear` (e.g. [`super::rrlinear`]) can copy it at compile time as the
/// prefix of their own table (same indices, so method masks carry over).
pub const PROP_TABLE: [PropDef; N_PROPS] = [
    p(
        "kn",
        Real,
        slot::KN,
        false,
        Some(InheritRule::Series),
        Some(0.0),
        None,
        "normal stiffness [force/length]",
    ),
    p(
        "ks",
        Real,
        slot::KS,
        false,
        Some(InheritRule::Series),
        Some(0.0),
        None,
        "shear stiffness [force/length]",
    ),
    p(
        "fric",
        Real,
        slot::FRIC,
        false,
        Some(InheritRule::Min),
        Some(0.0),
        None,
        "friction coefficient",
    ),
    p(
        "lin_mode",
        Integer,
        slot::MODE,
        false,
        None,
        Some(0.0),
        Some(1.0),
        "0 absolute normal force, 1 incremental",
    ),
    p(
        "rgap",
        Real,
        slot::RGAP,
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
        false,
        None,
        Some(0.0),
        Some(3.0),
        "dashpot mode 0-3",
    ),
    p(
        "user_area",
        Real,
        slot::USER_AREA,
        false,
        None,
        Some(0.0),
        None,
        "area used by deformability (0: from radii)",
    ),
    p(
        "emod",
        Real,
        slot::EMOD,
        true,
        None,
        None,
        None,
        "effective modulus (read-only, from deformability)",
    ),
    p(
        "kratio",
        Real,
        slot::KRATIO,
        true,
        None,
        None,
        None,
        "kn/ks (read-only, from deformability)",
    ),
    p(
        "lin_force",
        Vector,
        slot::FN,
        false,
        None,
        None,
        None,
        "linear force (Fn compression positive, Fs)",
    ),
    p(
        "lin_slip",
        Boolean,
        slot::SLIP,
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
        true,
        None,
        None,
        None,
        "dashpot force (Fn, Fs)",
    ),
];
static PROPS: &[PropDef] = &PROP_TABLE;

/// The property table of a model whose row starts with linear's
/// (`rrlinear`, the bonded models): [`PROP_TABLE`] (same indices, so
/// linear's methods and masks carry over) followed by `extra`; `N` must be
/// [`N_PROPS`] + `M` (checked at compile time).
pub const fn with_linear_prefix<const M: usize, const N: usize>(
    extra: &[PropDef; M],
) -> [PropDef; N] {
    assert!(N == N_PROPS + M, "table length must be N_PROPS + extra");
    let mut t = [PROP_TABLE[0]; N];
    let mut i = 0;
    while i < N {
        t[i] = if i < N_PROPS {
            PROP_TABLE[i]
        } else {
            extra[i - N_PROPS]
        };
        i += 1;
    }
    t
}

/// The methods of `linear` (shared by [`super::rrlinear`]): index 0
/// `deformability`, index 1 `restitution`.
pub static METHODS: &[MethodDef] = &[
    MethodDef {
        name: "deformability",
        args: &["emod", "kratio"],
        help: "kn = A·E/L, ks = kn/kratio (2D: A = 2·min(R1,R2), L = R1+R2; facet: L = R_ball)",
    },
    MethodDef {
        name: "restitution",
        args: &["e"],
        help: "dp_nratio = -ln(e)/sqrt(pi^2 + ln^2(e)) for a normal restitution coefficient \
               0 < e <= 1 (the closed form of a damped linear oscillator). The closed form \
               assumes the dashpot may pull at the end of the contact, so the method also \
               clears dp_mode's no-tension part (1 -> 0, 3 -> 2); dp_mode 1/3 gives a higher e.",
    },
];

/// Property indices (into [`PROP_TABLE`]) that methods report as set.
const IDX_KN: u32 = 0;
const IDX_KS: u32 = 1;
const IDX_DP_N: u32 = 5;
const IDX_DP_MODE: u32 = 7;

/// PFC's linear model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct Linear;

/// Activation correction c (reference §6.1 step 1), shared by the models
/// built on PFC's framework (`linear`, `rrlinear`, `hertz`): on the step the
/// contact becomes active, c = −δ/Δδₙ, the fraction of the step spent in
/// contact, replaced by 1 when negative and capped at 1; otherwise 1.
#[inline]
pub fn activation_correction(inp: &FdInput, overlap: f64) -> f64 {
    if inp.activated && inp.dn != 0.0 {
        let c = -overlap / inp.dn;
        if c < 0.0 {
            1.0
        } else {
            c.min(1.0)
        }
    } else {
        1.0
    }
}

/// Coulomb limit of a trial shear force (reference §6.1 step 4): when
/// strength may fail and |Fₛ*| > `fmax`, the force is scaled to `fmax`
/// (sliding). Raises `slip_change` events on each transition from
/// `was_slip`. Returns the limited force and the sliding state.
#[inline]
pub fn coulomb_limit(
    trial: f64,
    fmax: f64,
    can_fail: bool,
    was_slip: bool,
    events: &mut u32,
) -> (f64, bool) {
    let mut f = trial;
    let mut slip = false;
    if can_fail && trial.abs() > fmax {
        f = fmax * trial.signum();
        slip = true;
    }
    if slip != was_slip {
        *events |= if slip {
            event::SLIP_START
        } else {
            event::SLIP_END
        };
    }
    (f, slip)
}

/// Work dissipated by a capped increment: |F|·|F* − F|/k while sliding (the
/// force times the slip part of the displacement), 0 otherwise or for k = 0.
#[inline]
pub fn slip_work(slip: bool, f: f64, trial: f64, k: f64) -> f64 {
    if slip && k > 0.0 {
        f.abs() * (trial - f).abs() / k
    } else {
        0.0
    }
}

/// PFC's normal and shear dashpots (reference §6.1 step 5), shared by
/// `linear`, `rrlinear` and `hertz`.
#[derive(Clone, Copy, Debug)]
pub struct Dashpots {
    /// Normal critical damping ratio βₙ (`dp_nratio`).
    pub bn: f64,
    /// Shear critical damping ratio βₛ (`dp_sratio`).
    pub bs: f64,
    /// `dp_mode` 0–3.
    pub mode: f64,
}

impl Dashpots {
    /// The coefficients (cₙ, cₛ) = fac·2β√(m kₙ), fac·2β√(m kₛ) of
    /// [`Dashpots::forces`] for an effective mass `m`.
    #[inline]
    pub fn coefficients(&self, kn: f64, ks: f64, fac: f64, m: f64) -> (f64, f64) {
        let c = |b: f64, k: f64| {
            if b != 0.0 && k > 0.0 && m > 0.0 {
                2.0 * b * (m * k).sqrt() * fac
            } else {
                0.0
            }
        };
        (c(self.bn, kn), c(self.bs, ks))
    }
    /// Dashpot forces (normal, compression positive; shear on end 2):
    /// F^d = fac·(−cₙΔδₙ/Δt, −cₛΔδₛ/Δt) with cₙ = 2βₙ√(m_c kₙ),
    /// cₛ = 2βₛ√(m_c kₛ) (kₙ, kₛ: the stiffnesses the model damps with, e.g.
    /// the tangent ones of `hertz`; `fac` = 1 for `linear`, δ^dp_alpha for
    /// `hertz`). `dp_mode` 1/3: no net tension (Fₙ + F^dₙ ≥ 0 with
    /// Fₙ = `f_el_n`); 2/3: no shear dashpot while sliding. Zero when both
    /// ratios are zero or Δt = 0.
    #[inline]
    pub fn forces(
        &self,
        kn: f64,
        ks: f64,
        fac: f64,
        f_el_n: f64,
        slip: bool,
        inp: &FdInput,
    ) -> (f64, f64) {
        let (bn, bs) = (self.bn, self.bs);
        if !((bn != 0.0 || bs != 0.0) && inp.dt > 0.0) {
            return (0.0, 0.0);
        }
        let mode = self.mode as i64;
        let mut dfn = -2.0 * bn * (inp.m_eff * kn).sqrt() * fac * inp.dn / inp.dt;
        let mut dfs = -2.0 * bs * (inp.m_eff * ks).sqrt() * fac * inp.ds / inp.dt;
        if (mode == 1 || mode == 3) && f_el_n + dfn < 0.0 {
            dfn = -f_el_n;
        }
        if (mode == 2 || mode == 3) && slip {
            dfs = 0.0;
        }
        (dfn, dfs)
    }
}

/// Reads the restitution coefficient argument of a `restitution` method:
/// 0 < e ≤ 1, else an error naming `e`.
pub fn restitution_arg(args: &[Option<f64>]) -> Result<f64, String> {
    match args.first().copied().flatten() {
        None => {
            Err("restitution needs e (the normal coefficient of restitution, 0 < e <= 1)".into())
        }
        Some(e) if e.is_finite() && e > 0.0 && e <= 1.0 => Ok(e),
        Some(e) => Err(format!(
            "restitution e must be in (0, 1] (0 < e <= 1), got {e}"
        )),
    }
}

/// Critical damping ratio of a linear spring–dashpot contact for the normal
/// restitution coefficient `e` (verification.md §2.1, the damped linear
/// oscillator, e.g. Schwager & Pöschel 2007): β = −ln e/√(π² + ln² e). It
/// assumes the contact ends when the overlap returns to zero, i.e. the
/// dashpot may pull (`dp_mode` 0 or 2).
#[inline]
pub fn linear_damping_ratio(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI * std::f64::consts::PI + l * l).sqrt()
}

/// Effective-stiffness correction for a dashpot ratio β: 1/(√(1+β²)−β)².
#[inline]
pub fn dashpot_stiffness_factor(beta: f64) -> f64 {
    if beta == 0.0 {
        1.0
    } else {
        let d = (1.0 + beta * beta).sqrt() - beta;
        1.0 / (d * d)
    }
}

/// The 2D deformability geometry of PFC (reference §5.4): area A = 2r·1 with
/// r = min radius (or user area), length L = R₁ + R₂ (facets add nothing).
pub fn deformability_geometry(geom: &EndGeometry, user_area: f64) -> (f64, f64) {
    if user_area > 0.0 {
        let r = user_area / 2.0;
        return (user_area, 2.0 * r);
    }
    let radii = [geom.r1, geom.r2];
    let curved = radii.iter().filter(|&&r| r > 0.0);
    let rmin = curved.clone().fold(f64::INFINITY, |a, &r| a.min(r));
    let l: f64 = curved.sum();
    (2.0 * rmin, l)
}

/// Part `idx` of a law whose force is an elastic part (slots `fn`, `fs`)
/// plus a dashpot part (`dfn`, `dfs`): linear's and hertz's.
pub(crate) fn elastic_or_dashpot(
    s: &[f64],
    [fn_, fs, dfn, dfs]: [usize; 4],
    idx: usize,
) -> Option<[f64; 3]> {
    match idx {
        0 => Some([s[fn_], s[fs], 0.0]),
        1 => Some([s[dfn], s[dfs], 0.0]),
        _ => None,
    }
}

impl ContactModel for Linear {
    fn name(&self) -> &'static str {
        "linear"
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
        "linear: Fn = kn*overlap (lin_mode 0) or incremental (lin_mode 1), no tension; \
         Coulomb shear |Fs| <= fric*Fn; optional dashpots dp_nratio/dp_sratio (dp_mode 0-3). \
         Inherits kn, ks (series) and fric (minimum) from ball/wall properties unless set. \
         Methods: deformability emod kratio; restitution e (dp_nratio from the damped-oscillator \
         closed form, which lets the dashpot pull: dp_mode 0/2). \
         Source: PFC linear model (reference 6.1)."
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        match idx {
            0 => {
                let emod = args.first().copied().flatten().unwrap_or(s[slot::EMOD]);
                let kratio = args.get(1).copied().flatten().unwrap_or(s[slot::KRATIO]);
                if !(emod.is_finite() && emod >= 0.0) {
                    return Err(format!("emod must be >= 0, got {emod}"));
                }
                if !(kratio.is_finite() && kratio >= 0.0) {
                    return Err(format!("kratio must be >= 0, got {kratio}"));
                }
                let (a, l) = deformability_geometry(geom, s[slot::USER_AREA]);
                if !(l > 0.0 && a.is_finite()) {
                    return Err("deformability needs at least one end with a radius".into());
                }
                let kn = a * emod / l;
                let ks = if kratio == 0.0 { 0.0 } else { kn / kratio };
                if !(kn.is_finite() && ks.is_finite()) {
                    return Err(format!(
                        "deformability emod {emod:e} kratio {kratio:e} gives kn = {kn:e}, ks = {ks:e}, which are not finite"
                    ));
                }
                s[slot::KN] = kn;
                s[slot::KS] = ks;
                s[slot::EMOD] = emod;
                s[slot::KRATIO] = kratio;
                Ok((1 << IDX_KN) | (1 << IDX_KS))
            }
            1 => {
                let e = restitution_arg(args)?;
                s[slot::DP_N] = linear_damping_ratio(e);
                // The closed form lets the dashpot pull: drop the no-tension
                // part of dp_mode (1 -> 0, 3 -> 2), keep the shear part.
                let mode = s[slot::DP_MODE] as i64;
                s[slot::DP_MODE] = (mode & 2) as f64;
                Ok((1 << IDX_DP_N) | (1 << IDX_DP_MODE))
            }
            _ => Err(format!("{} has no method #{idx}", self.name())),
        }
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
        let kn = s[slot::KN];
        let ks = s[slot::KS];
        let overlap = s[slot::RGAP] - inp.gap;
        let c = activation_correction(inp, overlap);
        let mut fnl = if s[slot::MODE] == 0.0 {
            kn * overlap
        } else {
            s[slot::FN] - c * kn * inp.dn
        };
        fnl = fnl.max(0.0);
        let trial = s[slot::FS] - c * ks * inp.ds;
        let (fs, slip) = coulomb_limit(
            trial,
            s[slot::FRIC] * fnl,
            inp.can_fail,
            s[slot::SLIP] != 0.0,
            &mut out.events,
        );
        let dp = Dashpots {
            bn: s[slot::DP_N],
            bs: s[slot::DP_S],
            mode: s[slot::DP_MODE],
        };
        let (dfn, dfs) = dp.forces(kn, ks, 1.0, fnl, slip, inp);
        if inp.track_energy {
            s[slot::ESLIP] += slip_work(slip, fs, trial, ks);
            s[slot::EDASH] -= dfn * inp.dn + dfs * inp.ds;
        }
        s[slot::FN] = fnl;
        s[slot::FS] = fs;
        s[slot::SLIP] = slip as u8 as f64;
        s[slot::DFN] = dfn;
        s[slot::DFS] = dfs;
        out.fn_ = fnl + dfn;
        out.fs = fs + dfs;
        out.moment = 0.0;
    }
    fn deactivate(&self, s: &mut [f64]) {
        s[slot::FN] = 0.0;
        s[slot::FS] = 0.0;
        s[slot::SLIP] = 0.0;
        s[slot::DFN] = 0.0;
        s[slot::DFS] = 0.0;
    }
    #[inline]
    fn stiffness(&self, s: &[f64], _dt: f64) -> Stiffness {
        Stiffness {
            kn: s[slot::KN] * dashpot_stiffness_factor(s[slot::DP_N]),
            ks: s[slot::KS] * dashpot_stiffness_factor(s[slot::DP_S]),
            kr: 0.0,
        }
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        Dashpots {
            bn: s[slot::DP_N],
            bs: s[slot::DP_S],
            mode: s[slot::DP_MODE],
        }
        .coefficients(s[slot::KN], s[slot::KS], 1.0, m_eff)
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["elastic", "dashpot"]
    }
    fn force_part(&self, s: &[f64], _c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        elastic_or_dashpot(s, [slot::FN, slot::FS, slot::DFN, slot::DFS], idx)
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0 => {
                let mut e = 0.0;
                if s[slot::KN] > 0.0 {
                    e += s[slot::FN] * s[slot::FN] / (2.0 * s[slot::KN]);
                }
                if s[slot::KS] > 0.0 {
                    e += s[slot::FS] * s[slot::FS] / (2.0 * s[slot::KS]);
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
    #[test]
    fn normal_force_absolute_and_no_tension() {
        let m = Linear;
        let mut s = vec![0.0; slot::COUNT];
        m.init(&mut s);
        s[slot::KN] = 1e6;
        let inp = FdInput {
            gap: -1e-4,
            dn: -1e-5,
            dt: 1e-6,
            m_eff: 1.0,
            can_fail: true,
            ..Default::default()
        };
        let mut out = FdOutput::default();
        m.force_displacement(&mut s, &inp, &mut out);
        assert!((out.fn_ - 100.0).abs() < 1e-9);
        let inp = FdInput { gap: 1e-4, ..inp };
        m.force_displacement(&mut s, &inp, &mut out);
        assert_eq!(out.fn_, 0.0);
    }
    #[test]
    fn coulomb_limit_and_events() {
        let m = Linear;
        let mut s = vec![0.0; slot::COUNT];
        s[slot::KN] = 1e6;
        s[slot::KS] = 1e6;
        s[slot::FRIC] = 0.5;
        let inp = FdInput {
            gap: -1e-4,
            ds: 1e-3,
            dt: 1e-6,
            m_eff: 1.0,
            can_fail: true,
            ..Default::default()
        };
        let mut out = FdOutput::default();
        m.force_displacement(&mut s, &inp, &mut out);
        assert!((out.fs + 50.0).abs() < 1e-9, "fs = {}", out.fs);
        assert_eq!(out.events, event::SLIP_START);
    }
    #[test]
    fn restitution_closed_form() {
        // verification.md §2.1: e = 0.1, 0.3, 0.5, 0.7, 0.9, 0.98 → β.
        for (e, beta) in [
            (0.1, 0.591155),
            (0.3, 0.357857),
            (0.5, 0.215454),
            (0.7, 0.112808),
            (0.9, 0.033518),
            (0.98, 0.006431),
        ] {
            let mut s = vec![0.0; slot::COUNT];
            Linear.init(&mut s);
            let set = Linear
                .method(&mut s, 1, &[Some(e)], &EndGeometry::default())
                .unwrap();
            assert!(
                (s[slot::DP_N] - beta).abs() < 1e-6,
                "e {e}: {}",
                s[slot::DP_N]
            );
            assert_eq!(s[slot::DP_MODE], 0.0);
            assert_eq!(set, (1 << 5) | (1 << 7));
            // The forward map e = exp(−πβ/√(1−β²)) returns e.
            let b = s[slot::DP_N];
            let back = (-std::f64::consts::PI * b / (1.0 - b * b).sqrt()).exp();
            assert!((back - e).abs() < 1e-12);
        }
        // e = 1: no damping; dp_mode keeps its shear part only (3 → 2, 1 → 0).
        let mut s = vec![0.0; slot::COUNT];
        for (mode, want) in [(3.0, 2.0), (1.0, 0.0), (2.0, 2.0)] {
            s[slot::DP_MODE] = mode;
            Linear
                .method(&mut s, 1, &[Some(1.0)], &EndGeometry::default())
                .unwrap();
            assert_eq!(s[slot::DP_N], 0.0);
            assert_eq!(s[slot::DP_MODE], want);
        }
        for e in [0.0, -0.2, 1.5, f64::INFINITY] {
            let mut s = vec![0.0; slot::COUNT];
            let err = Linear
                .method(&mut s, 1, &[Some(e)], &EndGeometry::default())
                .unwrap_err();
            assert!(err.contains("restitution e must be in (0, 1]"), "{err}");
            assert!(s.iter().all(|&x| x == 0.0));
        }
        let err = Linear
            .method(&mut s, 1, &[None], &EndGeometry::default())
            .unwrap_err();
        assert!(err.contains("needs e"), "{err}");
    }
    #[test]
    fn deformability_2d() {
        let m = Linear;
        let mut s = vec![0.0; slot::COUNT];
        let g = EndGeometry {
            r1: 1.0,
            r2: 2.0,
            gap: 0.0,
        };
        m.method(&mut s, 0, &[Some(3e9), Some(2.0)], &g).unwrap();
        // A = 2·1, L = 3: kn = 2e9.
        assert!((s[slot::KN] - 2e9).abs() < 1.0);
        assert!((s[slot::KS] - 1e9).abs() < 1.0);
    }

    #[test]
    fn deformability_refuses_non_finite_stiffness() {
        let m = Linear;
        let mut s = vec![0.0; slot::COUNT];
        m.init(&mut s);
        let g = EndGeometry {
            r1: 1.0,
            r2: 1.0,
            gap: 0.0,
        };
        let e = m
            .method(&mut s, 0, &[Some(1e300), Some(1e-300)], &g)
            .unwrap_err();
        assert!(e.contains("not finite"), "{e}");
        assert_eq!(s[slot::KS], 0.0);
    }
}
