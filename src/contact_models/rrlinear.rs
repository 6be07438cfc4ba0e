//! PFC's `rrlinear` contact model: `linear` plus rolling resistance
//! (reference §6.5; Itasca's rrlinear property page \[D-rr\]; the rolling part
//! as coded in the Itasca-derived `rrHertz` plugin \[C6\]).
//!
//! Law, per step:
//! 1. The linear part is [`super::linear::Linear`]'s law run on the prefix
//!    of the row (the row is linear's row followed by the slots below), so
//!    forces, dashpots, slip events and linear's energies are `linear`'s,
//!    bit for bit.
//! 2. Rolling radius R̄ = R₁R₂/(R₁+R₂); a disc on a facet: R̄ = R_ball.
//! 3. Rolling stiffness k_r = kₛR̄² (read-only `rr_kr`) and limiting moment
//!    M* = μ_r R̄ Fₙ with Fₙ the linear normal force (`lin_force`, without
//!    the dashpot) and μ_r = `rr_fric`.
//! 4. M ← M − k_r Δθ with Δθ the relative rotation increment (end 2 minus
//!    end 1); when strength may fail and |M| > M*, M = M*·sign(M) and
//!    `rr_slip` is true, else false. The moment on end 2 is M (end 1 gets
//!    −M). As in \[C6\] no activation correction is applied to Δθ.
//! 5. With μ_r = 0 (the default) there is no rolling resistance at all:
//!    k_r = 0, M = 0, and the model is `linear` exactly (\[C6\] computes k_r
//!    only when μ_r > 0).
//!
//! Timestep stiffness: `linear`'s (kₙ, kₛ with the dashpot factors) and the
//! rotational k_r of the last step (reference §6.5). Energies: `linear`'s
//! estrain, eslip, edashpot, plus errstrain = M²/(2k_r) and errslip, the
//! accumulated |M|·|M* − M|/k_r of the capped steps (as `linear`'s eslip).
//! Inheritance: `linear`'s (kn, ks series; fric minimum) and `rr_fric`
//! (minimum, negatives clipped to 0; reference §5.5). Methods: `linear`'s
//! `deformability` and `restitution`, the same implementation.
//!
//! Extending: properties go after [`PROP_TABLE`]'s last row, slots after
//! [`slot::COUNT`]; the linear part must stay a call to `linear`'s law on
//! the prefix (the shared helpers live in [`super::linear`]).

use super::linear::{self, slip_work, Linear};
use super::{
    ContactModel, EndGeometry, FdInput, FdOutput, InheritRule, MethodDef, PropDef, PropKind,
    Stiffness,
};

/// Slot indices of the rrlinear row: `linear`'s row
/// ([`linear::slot`], indices below [`linear::slot::COUNT`]), then these.
#[allow(missing_docs)]
pub mod slot {
    use super::linear::slot as l;
    pub const RR_FRIC: usize = l::COUNT;
    pub const RR_KR: usize = l::COUNT + 1;
    pub const RR_MOMENT: usize = l::COUNT + 2;
    pub const RR_SLIP: usize = l::COUNT + 3;
    pub const ERRSLIP: usize = l::COUNT + 4;
    pub const COUNT: usize = l::COUNT + 5;
}

const fn p(
    name: &'static str,
    kind: PropKind,
    offset: usize,
    read_only: bool,
    inherit: Option<InheritRule>,
    min: Option<f64>,
    help: &'static str,
) -> PropDef {
    PropDef {
        read_only,
        inherit,
        min,
        ..PropDef::new(name, kind, offset, help)
    }
}

/// The rolling-resistance properties appended to `linear`'s table.
const RR_PROPS: [PropDef; 4] = [
    p(
        "rr_fric",
        PropKind::Real,
        slot::RR_FRIC,
        false,
        Some(InheritRule::Min),
        Some(0.0),
        "rolling friction coefficient mu_r (limit moment mu_r*Rbar*Fn)",
    ),
    p(
        "rr_kr",
        PropKind::Real,
        slot::RR_KR,
        true,
        None,
        None,
        "rolling stiffness ks*Rbar^2 (read-only)",
    ),
    p(
        "rr_moment",
        PropKind::Real,
        slot::RR_MOMENT,
        true,
        None,
        None,
        "rolling resistance moment on end 2 (read-only)",
    ),
    p(
        "rr_slip",
        PropKind::Boolean,
        slot::RR_SLIP,
        true,
        None,
        None,
        "rolling slip state (read-only)",
    ),
];

const N_PROPS: usize = linear::N_PROPS + RR_PROPS.len();

/// The rrlinear property table: `linear`'s rows (same indices) then the
/// rolling-resistance ones.
pub const PROP_TABLE: [PropDef; N_PROPS] = linear::with_linear_prefix(&RR_PROPS);
static PROPS: &[PropDef] = &PROP_TABLE;

/// PFC's rrlinear model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct RrLinear;

/// Rolling radius R̄ = R₁R₂/(R₁+R₂), or the curved end's radius when the
/// other is flat (a facet); 0 when neither end is curved.
#[inline]
pub fn rolling_radius(geom: &EndGeometry) -> f64 {
    match (geom.r1 > 0.0, geom.r2 > 0.0) {
        (true, true) => geom.r1 * geom.r2 / (geom.r1 + geom.r2),
        (true, false) => geom.r1,
        (false, true) => geom.r2,
        (false, false) => 0.0,
    }
}

impl ContactModel for RrLinear {
    fn name(&self) -> &'static str {
        "rrlinear"
    }
    fn props(&self) -> &'static [PropDef] {
        PROPS
    }
    fn slots(&self) -> usize {
        slot::COUNT
    }
    fn methods(&self) -> &'static [MethodDef] {
        linear::METHODS
    }
    fn energies(&self) -> &'static [&'static str] {
        &["estrain", "eslip", "edashpot", "errstrain", "errslip"]
    }
    fn events(&self) -> &'static [&'static str] {
        Linear.events()
    }
    fn help(&self) -> &'static str {
        "rrlinear: the linear model plus a rolling resistance moment: kr = ks*Rbar^2, \
         Rbar = R1R2/(R1+R2) (a facet: Rbar = R_ball), M <- M - kr*dtheta, \
         |M| <= rr_fric*Rbar*Fn (rr_slip); no rolling resistance while rr_fric = 0. \
         rr_fric inherited (minimum) like fric. Energies errstrain = M^2/(2kr) and errslip. \
         Methods deformability, restitution as linear. Source: PFC rrlinear model \
         (reference 6.5)."
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        Linear
            .method(&mut s[..linear::slot::COUNT], idx, args, geom)
            .map_err(|e| e.replace("linear has", "rrlinear has"))
    }
    fn activity_distance(&self, s: &[f64]) -> f64 {
        Linear.activity_distance(s)
    }
    #[inline]
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        Linear.is_active(s, gap)
    }
    #[inline(always)]
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        Linear.force_displacement(&mut s[..linear::slot::COUNT], inp, out);
        let mu_r = s[slot::RR_FRIC];
        let rbar = rolling_radius(&inp.geom);
        let kr = if mu_r > 0.0 {
            s[linear::slot::KS] * rbar * rbar
        } else {
            0.0
        };
        let (mut m, mut slip) = (0.0, false);
        if kr > 0.0 {
            let trial = s[slot::RR_MOMENT] - kr * inp.dtheta;
            m = trial;
            if inp.can_fail {
                let mmax = mu_r * rbar * s[linear::slot::FN];
                if trial.abs() > mmax {
                    m = mmax * trial.signum();
                    slip = true;
                }
            }
            if inp.track_energy {
                s[slot::ERRSLIP] += slip_work(slip, m, trial, kr);
            }
        }
        s[slot::RR_KR] = kr;
        s[slot::RR_MOMENT] = m;
        s[slot::RR_SLIP] = slip as u8 as f64;
        out.moment = m;
    }
    fn deactivate(&self, s: &mut [f64]) {
        Linear.deactivate(&mut s[..linear::slot::COUNT]);
        s[slot::RR_MOMENT] = 0.0;
        s[slot::RR_SLIP] = 0.0;
    }
    #[inline]
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        Stiffness {
            kr: s[slot::RR_KR],
            ..Linear.stiffness(s, dt)
        }
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        Linear.damping(s, m_eff)
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["elastic", "dashpot", "rolling"]
    }
    fn force_part(&self, s: &[f64], c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        match idx {
            0 | 1 => Linear.force_part(s, c, idx),
            2 => Some([0.0, 0.0, s[slot::RR_MOMENT]]),
            _ => None,
        }
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0..=2 => Linear.energy(s, idx),
            3 => {
                let kr = s[slot::RR_KR];
                if kr > 0.0 {
                    s[slot::RR_MOMENT] * s[slot::RR_MOMENT] / (2.0 * kr)
                } else {
                    0.0
                }
            }
            4 => s[slot::ERRSLIP],
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_models::{find_prop, PropValue};
    use linear::slot as ls;

    fn rows() -> (Vec<f64>, Vec<f64>) {
        let mut r = vec![0.0; slot::COUNT];
        RrLinear.init(&mut r);
        let mut l = vec![0.0; ls::COUNT];
        Linear.init(&mut l);
        for s in [&mut r[..ls::COUNT], &mut l[..]] {
            s[ls::KN] = 1e6;
            s[ls::KS] = 5e5;
            s[ls::FRIC] = 0.4;
            s[ls::DP_N] = 0.1;
            s[ls::DP_S] = 0.05;
            s[ls::DP_MODE] = 3.0;
        }
        r[slot::RR_FRIC] = 0.2;
        (r, l)
    }

    fn input(gap: f64, dtheta: f64) -> FdInput {
        FdInput {
            gap,
            dn: -1e-7,
            ds: 3e-7,
            dtheta,
            dt: 1e-6,
            geom: EndGeometry {
                r1: 1e-3,
                r2: 3e-3,
                gap: 0.0,
            },
            m_eff: 2e-3,
            can_fail: true,
            track_energy: true,
            ..Default::default()
        }
    }

    #[test]
    fn table_is_linear_then_rolling() {
        assert_eq!(&PROP_TABLE[..linear::N_PROPS], &linear::PROP_TABLE[..]);
        assert_eq!(PROP_TABLE[linear::N_PROPS].name, "rr_fric");
        assert_eq!(PROP_TABLE[linear::N_PROPS].inherit, Some(InheritRule::Min));
        // Every offset is inside the row and distinct.
        let mut used = [false; slot::COUNT];
        for p in PROPS {
            for k in 0..p.width() {
                assert!(!used[p.offset + k], "{}", p.name);
                used[p.offset + k] = true;
            }
        }
    }

    #[test]
    fn moment_builds_and_is_capped() {
        let (mut s, _) = rows();
        let rbar = 1e-3 * 3e-3 / 4e-3; // 7.5e-4
        let kr = 5e5 * rbar * rbar; // 0.28125 N·m/rad
        let d = 1e-4;
        let fnl = 1e6 * d; // 100 N
        let mmax = 0.2 * rbar * fnl; // 0.015 N·m
        let mut out = FdOutput::default();
        // Elastic: M = −kr·Δθ.
        RrLinear.force_displacement(&mut s, &input(-d, 0.01), &mut out);
        assert!((out.moment - (-kr * 0.01)).abs() < 1e-15, "{}", out.moment);
        assert!((s[slot::RR_KR] - 0.28125).abs() < 1e-15);
        assert_eq!(s[slot::RR_SLIP], 0.0);
        assert_eq!(RrLinear.stiffness(&s, 1e-6).kr, s[slot::RR_KR]);
        let e = RrLinear.energy(&s, 3);
        assert!((e - (kr * 0.01).powi(2) / (2.0 * kr)).abs() < 1e-15);
        // Further rotation: capped at μ_r R̄ Fn = 0.015, rr_slip.
        RrLinear.force_displacement(&mut s, &input(-d, 0.1), &mut out);
        assert!((out.moment + mmax).abs() < 1e-15, "{}", out.moment);
        assert!((mmax - 0.015).abs() < 1e-15);
        assert_eq!(s[slot::RR_SLIP], 1.0);
        let trial = -kr * 0.01 - kr * 0.1;
        let w = mmax * (trial + mmax).abs() / kr;
        assert!((RrLinear.energy(&s, 4) - w).abs() < 1e-15);
        // Back-rotation unloads elastically.
        RrLinear.force_displacement(&mut s, &input(-d, -0.01), &mut out);
        assert!((out.moment - (-mmax + kr * 0.01)).abs() < 1e-15);
        assert_eq!(s[slot::RR_SLIP], 0.0);
        // Ball on a facet: R̄ = R_ball.
        let inp = FdInput {
            geom: EndGeometry {
                r1: 1e-3,
                r2: 0.0,
                gap: 0.0,
            },
            ..input(-d, 0.0)
        };
        RrLinear.force_displacement(&mut s, &inp, &mut out);
        assert_eq!(s[slot::RR_KR], 5e5 * 1e-6);
        // No rolling friction: no moment, no rolling stiffness.
        s[slot::RR_FRIC] = 0.0;
        RrLinear.force_displacement(&mut s, &input(-d, 0.5), &mut out);
        assert_eq!(out.moment, 0.0);
        assert_eq!(RrLinear.stiffness(&s, 1e-6).kr, 0.0);
    }

    #[test]
    fn linear_part_is_linear_bit_for_bit() {
        let (mut r, mut l) = rows();
        let seq = [
            (1e-5, true, 0.001),
            (-1e-5, false, 0.01),
            (-3e-5, false, -0.02),
            (-2e-5, false, 0.3),
            (1e-6, false, 0.0),
        ];
        for (gap, activated, dth) in seq {
            let inp = FdInput {
                activated,
                ds: 4e-5,
                ..input(gap, dth)
            };
            let (mut o1, mut o2) = (FdOutput::default(), FdOutput::default());
            RrLinear.force_displacement(&mut r, &inp, &mut o1);
            Linear.force_displacement(&mut l, &inp, &mut o2);
            assert_eq!(o1.fn_.to_bits(), o2.fn_.to_bits());
            assert_eq!(o1.fs.to_bits(), o2.fs.to_bits());
            assert_eq!(o1.events, o2.events);
            let bits = |s: &[f64]| s.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&r[..ls::COUNT]), bits(&l));
            for i in 0..3 {
                assert_eq!(
                    RrLinear.energy(&r, i).to_bits(),
                    Linear.energy(&l, i).to_bits()
                );
            }
            let (k1, k2) = (RrLinear.stiffness(&r, 1e-6), Linear.stiffness(&l, 1e-6));
            assert_eq!((k1.kn, k1.ks), (k2.kn, k2.ks));
        }
    }

    #[test]
    fn methods_are_linears() {
        let (mut r, mut l) = rows();
        let g = EndGeometry {
            r1: 1.0,
            r2: 2.0,
            gap: 0.0,
        };
        let a = RrLinear
            .method(&mut r, 0, &[Some(3e9), Some(2.0)], &g)
            .unwrap();
        let b = Linear
            .method(&mut l, 0, &[Some(3e9), Some(2.0)], &g)
            .unwrap();
        assert_eq!(a, b);
        assert_eq!(r[ls::KN], 2e9);
        let a = RrLinear.method(&mut r, 1, &[Some(0.5)], &g).unwrap();
        let b = Linear.method(&mut l, 1, &[Some(0.5)], &g).unwrap();
        assert_eq!(a, b);
        assert!((r[ls::DP_N] - 0.215454).abs() < 1e-6);
        assert_eq!(&r[..ls::COUNT], &l[..]);
        assert_eq!(RrLinear.methods()[1].name, "restitution");
    }

    #[test]
    fn negative_rr_fric_is_refused() {
        let (r, _) = rows();
        let i = find_prop(PROPS, "rr_fric").unwrap();
        let mut s = r.clone();
        let err = RrLinear
            .set_prop(&mut s, i, &PropValue::Real(-0.1))
            .unwrap_err();
        assert!(err.contains("rr_fric") && err.contains(">= 0"), "{err}");
        assert_eq!(s, r);
        for ro in ["rr_kr", "rr_moment", "rr_slip"] {
            let i = find_prop(PROPS, ro).unwrap();
            assert!(RrLinear.set_prop(&mut s, i, &PropValue::Real(1.0)).is_err());
        }
        let i = find_prop(PROPS, "rr_fric").unwrap();
        RrLinear.set_prop(&mut s, i, &PropValue::Real(0.3)).unwrap();
        assert_eq!(s[slot::RR_FRIC], 0.3);
    }
}
