//! PFC's `linearpbond` contact model: `linear` plus a parallel bond, an
//! elastic beam of cement between the two pieces that carries force and
//! moment until it breaks (reference §6.3; Itasca's linearpbond property
//! and method pages \[D-pb\]; the geometry and strength helpers of the
//! Itasca-derived plugins \[C7\], \[C8\]; Potyondy & Cundall 2004).
//!
//! Law, per step (2D, thickness t = 1):
//! 1. The linear part is [`Linear`]'s law on the prefix of the row while
//!    the surfaces touch (g ≤ `rgap`), with its own activation: forces,
//!    friction, dashpots, slip events and energies are `linear`'s. Apart
//!    (a bond across a gap) it carries nothing.
//! 2. While bonded (`pb_state` 3): bond radius R̄ = λ̄·min(R₁,R₂) (a ball on
//!    a facet: λ̄R_ball; R̄ = A/2 when `user_area` A is set), area A = 2R̄t,
//!    moment of inertia I = (2/3)R̄³t. Increments F̄ₙ ← F̄ₙ − k̄ₙAΔδₙ
//!    (compression positive, Δδₙ positive opening), F̄ₛ ← F̄ₛ − k̄ₛAΔδₛ,
//!    M̄ ← M̄ − k̄ₙIΔθ (Δθ: rotation of end 2 minus end 1).
//! 3. Peak stresses, tension positive: σ̄ = −F̄ₙ/A + β̄|M̄|R̄/I, τ̄ = |F̄ₛ|/A.
//!    When strength may fail: σ̄ > σ̄_c (`pb_ten`) breaks the bond in
//!    tension (`pb_state` 1); else the shear strength
//!    τ̄_c = c̄ − σ tan φ̄ with σ = −F̄ₙ/A, at most σ̄_c (`pb_coh`, `pb_fa`),
//!    and τ̄ > τ̄_c breaks it in shear (`pb_state` 2). A broken bond carries
//!    nothing from that step on and raises `bond_break` with the mode, the
//!    strength exceeded, the bond strain energy and the bond forces at
//!    failure. The manual leaves ≥ or > open; rpfc breaks on >, so a fresh
//!    bond with zero strengths and no load holds.
//! 4. Force = linear part + bond force; moment on end 2 = M̄ (end 1: −M̄).
//!
//! Timestep stiffness: `linear`'s plus (k̄ₙA, k̄ₛA) and the rotational
//! k̄ₙI while bonded (reference §6.3 step 7). Energies: `linear`'s and
//! epbstrain = F̄ₙ²/(2k̄ₙA) + F̄ₛ²/(2k̄ₛA) + M̄²/(2k̄ₙI). Methods: `linear`'s
//! `deformability` and `restitution`; `bond`/`unbond` ([`super::bond`]);
//! `pb_deformability emod Ē kratio κ̄`: k̄ₙ = Ē/L, k̄ₛ = k̄ₙ/κ̄ with L = R₁+R₂
//! (a ball on a facet: R_ball) (reference §5.4).
//!
//! A bonded beam of touching balls of radius R (λ̄ = 1) bends as an
//! Euler–Bernoulli beam of modulus Ē and section 2R̄×1: each bond is a
//! rotational spring k̄ₙI over a link of length 2R, so EI_beam = k̄ₙI·2R =
//! Ē·(2R̄)³/12 (tests/bonds.rs checks δ = FL³/(3EI)).
//!
//! Extending: properties after [`PB_PROPS`]' last row, slots before
//! [`slot::COUNT`]; the linear part stays a call to `linear`'s law.

use super::bond::{self, state};
use super::linear::{self, Linear};
use super::{
    event, ContactModel, EndGeometry, FdInput, FdOutput, MethodDef, PropDef, PropKind, Stiffness,
};

/// Slot indices of the linearpbond row: `linear`'s row (indices below
/// [`linear::slot::COUNT`]), then these.
#[allow(missing_docs)]
pub mod slot {
    use super::linear::slot as l;
    pub const RMUL: usize = l::COUNT;
    pub const KN: usize = l::COUNT + 1;
    pub const KS: usize = l::COUNT + 2;
    pub const MCF: usize = l::COUNT + 3;
    pub const TEN: usize = l::COUNT + 4;
    pub const COH: usize = l::COUNT + 5;
    pub const FA: usize = l::COUNT + 6;
    pub const STATE: usize = l::COUNT + 7;
    pub const RADIUS: usize = l::COUNT + 8;
    pub const EMOD: usize = l::COUNT + 9;
    pub const KRATIO: usize = l::COUNT + 10;
    pub const FN: usize = l::COUNT + 11;
    pub const FS: usize = l::COUNT + 12;
    pub const MOMENT: usize = l::COUNT + 13;
    pub const SIGMA: usize = l::COUNT + 14;
    pub const TAU: usize = l::COUNT + 15;
    pub const SHEAR: usize = l::COUNT + 16;
    /// 1 while the linear part is in contact (its own activation).
    pub const LIN_ON: usize = l::COUNT + 17;
    /// The break record ([`super::bond::record_break`]).
    pub const BREAK: usize = l::COUNT + 18;
    pub const COUNT: usize = BREAK + super::bond::BREAK_SLOTS;
}

const fn p(
    name: &'static str,
    kind: PropKind,
    offset: usize,
    read_only: bool,
    default: f64,
    range: (Option<f64>, Option<f64>),
    help: &'static str,
) -> PropDef {
    PropDef {
        read_only,
        default,
        min: range.0,
        max: range.1,
        ..PropDef::new(name, kind, offset, help)
    }
}

use PropKind::{Integer, Real, Vector};
const ANY: (Option<f64>, Option<f64>) = (None, None);
const POS: (Option<f64>, Option<f64>) = (Some(0.0), None);

/// The parallel-bond properties appended to `linear`'s table.
pub const PB_PROPS: [PropDef; 16] = [
    p(
        "pb_rmul",
        Real,
        slot::RMUL,
        false,
        1.0,
        POS,
        "bond radius multiplier (R = pb_rmul*min(R1,R2))",
    ),
    p(
        "pb_kn",
        Real,
        slot::KN,
        false,
        0.0,
        POS,
        "bond normal stiffness [stress/length]",
    ),
    p(
        "pb_ks",
        Real,
        slot::KS,
        false,
        0.0,
        POS,
        "bond shear stiffness [stress/length]",
    ),
    p(
        "pb_mcf",
        Real,
        slot::MCF,
        false,
        1.0,
        (Some(0.0), Some(1.0)),
        "moment contribution factor",
    ),
    p(
        "pb_ten",
        Real,
        slot::TEN,
        false,
        0.0,
        POS,
        "tensile strength [stress]",
    ),
    p(
        "pb_coh",
        Real,
        slot::COH,
        false,
        0.0,
        POS,
        "cohesion [stress]",
    ),
    p(
        "pb_fa",
        Real,
        slot::FA,
        false,
        0.0,
        (Some(0.0), Some(89.999)),
        "friction angle [degrees]",
    ),
    p(
        "pb_state",
        Integer,
        slot::STATE,
        true,
        0.0,
        ANY,
        "0 never bonded, 1 broken in tension, 2 broken in shear, 3 bonded (read-only)",
    ),
    p(
        "pb_radius",
        Real,
        slot::RADIUS,
        true,
        0.0,
        ANY,
        "bond radius (read-only)",
    ),
    p(
        "pb_emod",
        Real,
        slot::EMOD,
        true,
        0.0,
        ANY,
        "bond modulus (read-only, from pb_deformability)",
    ),
    p(
        "pb_kratio",
        Real,
        slot::KRATIO,
        true,
        0.0,
        ANY,
        "pb_kn/pb_ks (read-only, from pb_deformability)",
    ),
    p(
        "pb_force",
        Vector,
        slot::FN,
        false,
        0.0,
        ANY,
        "bond force (Fn compression positive, Fs)",
    ),
    p(
        "pb_moment",
        Real,
        slot::MOMENT,
        false,
        0.0,
        ANY,
        "bond moment on end 2",
    ),
    p(
        "pb_sigma",
        Real,
        slot::SIGMA,
        true,
        0.0,
        ANY,
        "peak normal stress, tension positive (read-only)",
    ),
    p(
        "pb_tau",
        Real,
        slot::TAU,
        true,
        0.0,
        ANY,
        "shear stress (read-only)",
    ),
    p(
        "pb_shear",
        Real,
        slot::SHEAR,
        true,
        0.0,
        ANY,
        "shear strength c - sigma*tan(fa) (read-only)",
    ),
];

const N_PROPS: usize = linear::N_PROPS + PB_PROPS.len();

/// The linearpbond property table: `linear`'s rows (same indices) then
/// [`PB_PROPS`].
pub const PROP_TABLE: [PropDef; N_PROPS] = linear::with_linear_prefix(&PB_PROPS);
static PROPS: &[PropDef] = &PROP_TABLE;

/// `linear`'s methods, then `bond`, `unbond`, `pb_deformability`.
pub static METHODS: &[MethodDef] = &[
    linear::METHODS[0],
    linear::METHODS[1],
    bond::BOND,
    bond::UNBOND,
    MethodDef {
        name: "pb_deformability",
        args: &["emod", "kratio"],
        help: "pb_kn = E/L, pb_ks = pb_kn/kratio (L = R1+R2; a ball on a facet: R_ball)",
    },
];

/// Property indices of `pb_kn`, `pb_ks` (for the method's mask).
const IDX_PB_KN: usize = linear::N_PROPS + 1;

/// PFC's linearpbond model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinearPBond;

/// Bond radius R̄ (step 2 of the law): λ̄·min(R₁,R₂), the curved end's for a
/// ball on a facet, A/2 when `user_area` A is set.
#[inline]
pub fn bond_radius(s: &[f64], geom: &EndGeometry) -> f64 {
    let ua = s[linear::slot::USER_AREA];
    if ua > 0.0 {
        return 0.5 * ua;
    }
    let r = match (geom.r1 > 0.0, geom.r2 > 0.0) {
        (true, true) => geom.r1.min(geom.r2),
        (true, false) => geom.r1,
        (false, true) => geom.r2,
        (false, false) => 0.0,
    };
    s[slot::RMUL] * r
}

/// Area and moment of inertia of a 2D bond of radius R̄ (t = 1).
#[inline]
fn section(rbar: f64) -> (f64, f64) {
    (2.0 * rbar, 2.0 * rbar * rbar * rbar / 3.0)
}

/// Stored strain energy of the bond: F̄ₙ²/2k̄ₙA + F̄ₛ²/2k̄ₛA + M̄²/2k̄ₙI.
fn bond_energy(s: &[f64]) -> f64 {
    let (a, i) = section(s[slot::RADIUS]);
    let half = |f: f64, k: f64| if k > 0.0 { f * f / (2.0 * k) } else { 0.0 };
    half(s[slot::FN], s[slot::KN] * a)
        + half(s[slot::FS], s[slot::KS] * a)
        + half(s[slot::MOMENT], s[slot::KN] * i)
}

impl ContactModel for LinearPBond {
    fn name(&self) -> &'static str {
        "linearpbond"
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
        &["estrain", "eslip", "edashpot", "epbstrain"]
    }
    fn events(&self) -> &'static [&'static str] {
        &["contact_activated", "slip_change", "bond_break"]
    }
    fn custom_events(&self) -> &'static [&'static str] {
        &["bond_break"]
    }
    fn event_values(&self, s: &[f64], _k: usize) -> Vec<f64> {
        bond::break_values(s, slot::STATE, slot::BREAK)
    }
    fn help(&self) -> &'static str {
        "linearpbond: the linear model plus a parallel bond (a beam of cement of radius \
         pb_rmul*min(R1,R2), area A = 2R, I = 2R^3/3): Fn -= pb_kn*A*dn, Fs -= pb_ks*A*ds, \
         M -= pb_kn*I*dtheta; breaks in tension when -Fn/A + pb_mcf*|M|R/I > pb_ten, in shear \
         when |Fs|/A > pb_coh - sigma*tan(pb_fa) (bond_break event: mode 1/2). Methods \
         deformability, restitution, bond gap g1 [g2], unbond, pb_deformability emod kratio. \
         Source: PFC linearpbond model (reference 6.3)."
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        match idx {
            0 | 1 => bond::linear_method("linearpbond", s, idx, args, geom),
            2 | 3 => {
                if bond::bond_or_unbond(s, slot::STATE, idx == 2, args, geom.gap)? {
                    s[slot::FN] = 0.0;
                    s[slot::FS] = 0.0;
                    s[slot::MOMENT] = 0.0;
                    s[slot::RADIUS] = bond_radius(s, geom);
                }
                Ok(0)
            }
            4 => {
                let emod = args.first().copied().flatten().unwrap_or(s[slot::EMOD]);
                let kratio = args.get(1).copied().flatten().unwrap_or(s[slot::KRATIO]);
                if !(emod.is_finite() && emod >= 0.0) {
                    return Err(format!("emod must be >= 0, got {emod}"));
                }
                if !(kratio.is_finite() && kratio >= 0.0) {
                    return Err(format!("kratio must be >= 0, got {kratio}"));
                }
                let l: f64 = [geom.r1, geom.r2].iter().filter(|r| **r > 0.0).sum();
                if l <= 0.0 {
                    return Err("pb_deformability needs at least one end with a radius".into());
                }
                let kn = emod / l;
                s[slot::KN] = kn;
                s[slot::KS] = if kratio == 0.0 { 0.0 } else { kn / kratio };
                s[slot::EMOD] = emod;
                s[slot::KRATIO] = kratio;
                s[slot::RADIUS] = bond_radius(s, geom);
                Ok((1 << IDX_PB_KN) | (1 << (IDX_PB_KN + 1)))
            }
            _ => Err(format!("linearpbond has no method #{idx}")),
        }
    }
    fn created(&self, s: &mut [f64], geom: &EndGeometry) {
        s[slot::RADIUS] = bond_radius(s, geom);
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        s[linear::slot::RGAP]
    }
    fn persists(&self, s: &[f64]) -> bool {
        s[slot::STATE] == state::BONDED
    }
    #[inline]
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        s[slot::STATE] == state::BONDED || gap <= s[linear::slot::RGAP]
    }
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        let touching = inp.gap <= s[linear::slot::RGAP];
        if touching {
            let lin = FdInput {
                activated: s[slot::LIN_ON] == 0.0,
                ..*inp
            };
            Linear.force_displacement(&mut s[..linear::slot::COUNT], &lin, out);
            s[slot::LIN_ON] = 1.0;
        } else {
            if s[slot::LIN_ON] != 0.0 {
                Linear.deactivate(&mut s[..linear::slot::COUNT]);
                s[slot::LIN_ON] = 0.0;
            }
            out.fn_ = 0.0;
            out.fs = 0.0;
            out.moment = 0.0;
        }
        if s[slot::STATE] != state::BONDED {
            return;
        }
        let rbar = bond_radius(s, &inp.geom);
        let (a, i) = section(rbar);
        let (kn, ks) = (s[slot::KN], s[slot::KS]);
        let fnb = s[slot::FN] - kn * a * inp.dn;
        let fsb = s[slot::FS] - ks * a * inp.ds;
        let mb = s[slot::MOMENT] - kn * i * inp.dtheta;
        let (sigma, tau, sn) = if a > 0.0 {
            let sn = -fnb / a;
            (sn + s[slot::MCF] * mb.abs() * rbar / i, fsb.abs() / a, sn)
        } else {
            (0.0, 0.0, 0.0)
        };
        let ten = s[slot::TEN];
        let shear = s[slot::COH] - sn.min(ten) * s[slot::FA].to_radians().tan();
        s[slot::RADIUS] = rbar;
        s[slot::FN] = fnb;
        s[slot::FS] = fsb;
        s[slot::MOMENT] = mb;
        s[slot::SIGMA] = sigma;
        s[slot::TAU] = tau;
        s[slot::SHEAR] = shear;
        let broke = if !inp.can_fail {
            None
        } else if sigma > ten {
            Some((state::TENSION, ten))
        } else if tau > shear {
            Some((state::SHEAR, shear))
        } else {
            None
        };
        if let Some((mode, strength)) = broke {
            let e = bond_energy(s);
            bond::record_break(s, slot::BREAK, strength, e, fnb, fsb);
            s[slot::STATE] = mode;
            s[slot::FN] = 0.0;
            s[slot::FS] = 0.0;
            s[slot::MOMENT] = 0.0;
            out.events |= event::CUSTOM0;
            return;
        }
        out.fn_ += fnb;
        out.fs += fsb;
        out.moment += mb;
    }
    fn deactivate(&self, s: &mut [f64]) {
        Linear.deactivate(&mut s[..linear::slot::COUNT]);
        s[slot::LIN_ON] = 0.0;
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        Linear.damping(s, m_eff)
    }
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        let k = Linear.stiffness(s, dt);
        if s[slot::STATE] != state::BONDED {
            return k;
        }
        let (a, i) = section(s[slot::RADIUS]);
        Stiffness {
            kn: k.kn + s[slot::KN] * a,
            ks: k.ks + s[slot::KS] * a,
            kr: s[slot::KN] * i,
        }
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["elastic", "dashpot", "bond"]
    }
    /// The linear parts while the surfaces touch, the bond's force and
    /// moment while it holds.
    fn force_part(&self, s: &[f64], c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        let touching = s[slot::LIN_ON] != 0.0;
        match idx {
            0 | 1 if touching => Linear.force_part(s, c, idx),
            0 | 1 => Some([0.0; 3]),
            2 if s[slot::STATE] == state::BONDED => {
                Some([s[slot::FN], s[slot::FS], s[slot::MOMENT]])
            }
            2 => Some([0.0; 3]),
            _ => None,
        }
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0..=2 => Linear.energy(s, idx),
            3 => bond_energy(s),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_models::{find_prop, PropValue};
    use linear::slot as ls;

    const R: f64 = 1e-3;

    fn bonded() -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT];
        LinearPBond.init(&mut s);
        s[ls::KN] = 1e6;
        s[ls::KS] = 1e6;
        s[ls::FRIC] = 0.5;
        let g = geom(0.0);
        LinearPBond
            .method(&mut s, 4, &[Some(1e9), Some(2.0)], &g)
            .unwrap();
        s[slot::TEN] = 1e6;
        s[slot::COH] = 2e6;
        s[slot::FA] = 30.0;
        LinearPBond.method(&mut s, 2, &[], &g).unwrap();
        s
    }

    fn geom(gap: f64) -> EndGeometry {
        EndGeometry {
            r1: R,
            r2: 2.0 * R,
            gap,
        }
    }

    fn step(s: &mut [f64], gap: f64, dn: f64, ds: f64, dtheta: f64) -> FdOutput {
        let inp = FdInput {
            gap,
            dn,
            ds,
            dtheta,
            dt: 1e-6,
            geom: geom(gap),
            m_eff: 1e-3,
            can_fail: true,
            ..Default::default()
        };
        let mut out = FdOutput::default();
        LinearPBond.force_displacement(s, &inp, &mut out);
        out
    }

    #[test]
    fn table_and_methods() {
        assert_eq!(&PROP_TABLE[..linear::N_PROPS], &linear::PROP_TABLE[..]);
        let mut used = [false; slot::COUNT];
        for p in PROPS {
            for k in 0..p.width() {
                assert!(!used[p.offset + k], "{}", p.name);
                used[p.offset + k] = true;
            }
        }
        let s = bonded();
        // pb_deformability: kn = E/L with L = R1 + R2 = 3 mm; ks = kn/2.
        assert!((s[slot::KN] - 1e9 / 3e-3).abs() < 1e-3);
        assert_eq!(s[slot::KS], s[slot::KN] / 2.0);
        assert_eq!(s[slot::STATE], state::BONDED);
        assert_eq!(s[slot::RADIUS], R);
        assert!(LinearPBond.persists(&s) && LinearPBond.is_active(&s, 1.0));
        let i = find_prop(PROPS, "pb_state").unwrap();
        assert_eq!(LinearPBond.get_prop(&s, i), PropValue::Int(3));
        assert!(LinearPBond
            .set_prop(&mut s.clone(), i, &PropValue::Int(0))
            .is_err());
    }

    #[test]
    fn bond_interval_selects_by_gap() {
        let mut s = vec![0.0; slot::COUNT];
        LinearPBond.init(&mut s);
        // Default interval (-inf, 0]: a contact 1 µm apart is not bonded.
        LinearPBond.method(&mut s, 2, &[], &geom(1e-6)).unwrap();
        assert_eq!(s[slot::STATE], state::NONE);
        LinearPBond
            .method(&mut s, 2, &[Some(2e-6)], &geom(1e-6))
            .unwrap();
        assert_eq!(s[slot::STATE], state::BONDED);
        // unbond [0, 5e-7] misses it; [0, 2e-6] removes the bond.
        LinearPBond
            .method(&mut s, 3, &[Some(0.0), Some(5e-7)], &geom(1e-6))
            .unwrap();
        assert_eq!(s[slot::STATE], state::BONDED);
        LinearPBond
            .method(&mut s, 3, &[Some(0.0), Some(2e-6)], &geom(1e-6))
            .unwrap();
        assert_eq!(s[slot::STATE], state::NONE);
        assert!(LinearPBond
            .method(&mut s, 2, &[Some(1.0), Some(0.0)], &geom(0.0))
            .is_err());
    }

    #[test]
    fn bond_carries_tension_and_moment_then_breaks_in_tension() {
        let mut s = bonded();
        let (a, i) = section(R);
        let kn = s[slot::KN];
        // Opening by 1e-9 m across a gap: only the bond pulls.
        let out = step(&mut s, 1e-9, 1e-9, 0.0, 0.0);
        assert!((out.fn_ - (-kn * a * 1e-9)).abs() < 1e-12 * kn);
        assert_eq!(s[ls::FN], 0.0);
        assert!((s[slot::SIGMA] - kn * 1e-9).abs() < 1e-6 * kn * 1e-9);
        // A relative rotation adds M = -kn*I*dtheta and its stress.
        let out = step(&mut s, 1e-9, 0.0, 0.0, 1e-6);
        assert!((out.moment + kn * i * 1e-6).abs() < 1e-9 * kn * i);
        let sigma = kn * 1e-9 + kn * i * 1e-6 * R / i;
        assert!(
            (s[slot::SIGMA] - sigma).abs() < 1e-9 * sigma,
            "{}",
            s[slot::SIGMA]
        );
        assert!(sigma < 1e6);
        // Pull until sigma > pb_ten: the bond breaks in tension.
        let e_before = {
            let mut t = s.clone();
            t[slot::FN] -= kn * a * 3e-6;
            bond_energy(&t)
        };
        let out = step(&mut s, 3.001e-6, 3e-6, 0.0, 0.0);
        assert_ne!(out.events & event::CUSTOM0, 0);
        assert_eq!(s[slot::STATE], state::TENSION);
        assert_eq!((out.fn_, out.fs, out.moment), (0.0, 0.0, 0.0));
        let v = LinearPBond.event_values(&s, 0);
        assert_eq!(v[0], 1.0);
        assert_eq!(v[1], 1e6);
        assert!((v[2] - e_before).abs() < 1e-9 * e_before);
        assert!((v[3] + kn * a * 3.001e-6).abs() < 1e-9 * kn * a * 3.001e-6);
        assert!(!LinearPBond.persists(&s) && !LinearPBond.is_active(&s, 3.001e-6));
        // Broken: nothing more, no second event.
        let out = step(&mut s, -1e-9, -5e-9, 0.0, 0.0);
        assert_eq!(out.events & event::CUSTOM0, 0);
        assert_eq!(out.fn_, s[ls::FN]);
    }

    #[test]
    fn shear_strength_rises_with_compression_and_breaks_in_shear() {
        let mut s = bonded();
        let (a, _) = section(R);
        let (kn, ks) = (s[slot::KN], s[slot::KS]);
        // Compress by 2e-9 (sigma = -kn*2e-9 < 0), then shear.
        step(&mut s, 0.0, -2e-9, 0.0, 0.0);
        let sn = -kn * 2e-9;
        let tauc = 2e6 - sn * 30f64.to_radians().tan();
        assert!((s[slot::SHEAR] - tauc).abs() < 1e-9 * tauc);
        let ds = 0.99 * tauc / ks;
        step(&mut s, 0.0, 0.0, ds, 0.0);
        assert_eq!(s[slot::STATE], state::BONDED);
        assert!((s[slot::TAU] - ks * ds).abs() < 1e-9 * tauc);
        let out = step(&mut s, 0.0, 0.0, 0.02 * tauc / ks, 0.0);
        assert_ne!(out.events & event::CUSTOM0, 0);
        assert_eq!(s[slot::STATE], state::SHEAR);
        let v = LinearPBond.event_values(&s, 0);
        assert_eq!(v[0], 2.0);
        assert!((v[1] - tauc).abs() < 1e-9 * tauc);
        assert!((v[4].abs() - 1.01 * tauc * a).abs() < 1e-6 * tauc * a);
    }

    #[test]
    fn timestep_stiffness_adds_the_bond() {
        let s = bonded();
        let (a, i) = section(R);
        let k = LinearPBond.stiffness(&s, 1e-6);
        assert_eq!(k.kn, 1e6 + s[slot::KN] * a);
        assert_eq!(k.ks, 1e6 + s[slot::KS] * a);
        assert_eq!(k.kr, s[slot::KN] * i);
        let mut u = s.clone();
        u[slot::STATE] = state::TENSION;
        assert_eq!(LinearPBond.stiffness(&u, 1e-6), Linear.stiffness(&u, 1e-6));
    }
}
