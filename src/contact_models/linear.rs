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
        name,
        alias: "",
        kind,
        default: 0.0,
        read_only,
        inherit,
        offset,
        min,
        max,
        help,
    }
}

use PropKind::*;
static PROPS: &[PropDef] = &[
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

static METHODS: &[MethodDef] = &[MethodDef {
    name: "deformability",
    args: &["emod", "kratio"],
    help: "kn = A·E/L, ks = kn/kratio (2D: A = 2·min(R1,R2), L = R1+R2; facet: L = R_ball)",
}];

/// PFC's linear model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct Linear;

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
         Source: PFC linear model (reference 6.1)."
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        if idx != 0 {
            return Err(format!("linear has no method #{idx}"));
        }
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
        s[slot::KN] = kn;
        s[slot::KS] = if kratio == 0.0 { 0.0 } else { kn / kratio };
        s[slot::EMOD] = emod;
        s[slot::KRATIO] = kratio;
        // kn and ks are properties 0 and 1 of PROPS.
        Ok(0b11)
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        s[slot::RGAP]
    }
    #[inline]
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        gap <= s[slot::RGAP]
    }
    #[inline]
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        let kn = s[slot::KN];
        let ks = s[slot::KS];
        let overlap = s[slot::RGAP] - inp.gap;
        let c = if inp.activated && inp.dn != 0.0 {
            let c = -overlap / inp.dn;
            if c < 0.0 {
                1.0
            } else {
                c.min(1.0)
            }
        } else {
            1.0
        };
        let mut fnl = if s[slot::MODE] == 0.0 {
            kn * overlap
        } else {
            s[slot::FN] - c * kn * inp.dn
        };
        fnl = fnl.max(0.0);
        let fs_old = s[slot::FS];
        let trial = fs_old - c * ks * inp.ds;
        let mut fs = trial;
        let was_slip = s[slot::SLIP] != 0.0;
        let mut slip = false;
        if inp.can_fail {
            let fmax = s[slot::FRIC] * fnl;
            if trial.abs() > fmax {
                fs = fmax * trial.signum();
                slip = true;
            }
        }
        if slip != was_slip {
            out.events |= if slip {
                event::SLIP_START
            } else {
                event::SLIP_END
            };
        }
        // Dashpots.
        let (mut dfn, mut dfs) = (0.0, 0.0);
        let (bn, bs) = (s[slot::DP_N], s[slot::DP_S]);
        if (bn != 0.0 || bs != 0.0) && inp.dt > 0.0 {
            let mode = s[slot::DP_MODE] as i64;
            dfn = -2.0 * bn * (inp.m_eff * kn).sqrt() * inp.dn / inp.dt;
            dfs = -2.0 * bs * (inp.m_eff * ks).sqrt() * inp.ds / inp.dt;
            if (mode == 1 || mode == 3) && fnl + dfn < 0.0 {
                dfn = -fnl;
            }
            if (mode == 2 || mode == 3) && slip {
                dfs = 0.0;
            }
        }
        if inp.track_energy {
            if slip && ks > 0.0 {
                s[slot::ESLIP] += fs.abs() * (trial - fs).abs() / ks;
            }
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
    fn deformability_2d() {
        let m = Linear;
        let mut s = vec![0.0; slot::COUNT];
        let g = EndGeometry { r1: 1.0, r2: 2.0 };
        m.method(&mut s, 0, &[Some(3e9), Some(2.0)], &g).unwrap();
        // A = 2·1, L = 3: kn = 2e9.
        assert!((s[slot::KN] - 2e9).abs() < 1.0);
        assert!((s[slot::KS] - 1e9).abs() < 1.0);
    }
}
