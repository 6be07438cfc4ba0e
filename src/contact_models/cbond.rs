//! PFC's `linearcbond` contact model: `linear` plus a contact bond, a point
//! of glue at the contact with linear's stiffnesses (reference §6.2;
//! Itasca's linearcbond pages \[D-cb\]).
//!
//! Law, per step, with overlap δ = g_r − g_c:
//! 1. Unbonded (`cb_state` ≠ 3): [`Linear`]'s law on the prefix of the row,
//!    exactly.
//! 2. Bonded: Fₙ = kₙδ (`lin_mode 0`) or Fₙ ← Fₙ − c kₙΔδₙ (`lin_mode 1`)
//!    without the no-tension clamp, Fₛ ← Fₛ − c kₛΔδₛ without slip (c: the
//!    activation correction of `linear`); dashpots as `linear`'s, except
//!    that `dp_mode`'s no-tension part does not act (the bond may pull).
//! 3. When strength may fail: a tensile force −Fₙ > `cb_tenf` breaks the
//!    bond in tension (`cb_state` 1) and both forces drop to zero; else
//!    |Fₛ| > `cb_shearf` breaks it in shear (`cb_state` 2) and the forces
//!    stay, within linear's limits (Fₙ ≥ 0, |Fₛ| ≤ μFₙ). Both raise
//!    `bond_break` (mode, the strength exceeded, the strain energy
//!    Fₙ²/2kₙ + Fₛ²/2kₛ, the forces at failure). Breaks on >, as
//!    `linearpbond`.
//! 4. Active while bonded at any gap (the search keeps the contact).
//!
//! `cb_tens`, `cb_shears` (read-only) are the strengths as stresses over
//! the area of `deformability` (2·min(R₁,R₂)·1, or `user_area`). Methods:
//! `linear`'s, `bond`/`unbond` ([`super::bond`]), `cb_strength tensile f
//! shear f`. A contact bonded across a gap under `lin_mode 0` pulls at
//! once with kₙ·gap: bond such contacts under `lin_mode 1`.
//!
//! Extending: properties after [`CB_PROPS`], slots before [`slot::COUNT`].

use super::bond::{self, state};
use super::linear::{self, activation_correction, Dashpots, Linear};
use super::{
    event, ContactModel, EndGeometry, FdInput, FdOutput, MethodDef, PropDef, PropKind, Stiffness,
};

/// Slot indices of the linearcbond row: `linear`'s row, then these.
#[allow(missing_docs)]
pub mod slot {
    use super::linear::slot as l;
    pub const TENF: usize = l::COUNT;
    pub const SHEARF: usize = l::COUNT + 1;
    pub const TENS: usize = l::COUNT + 2;
    pub const SHEARS: usize = l::COUNT + 3;
    pub const STATE: usize = l::COUNT + 4;
    /// The break record ([`super::bond::record_break`]).
    pub const BREAK: usize = l::COUNT + 5;
    pub const COUNT: usize = BREAK + super::bond::BREAK_SLOTS;
}

const fn p(
    name: &'static str,
    kind: PropKind,
    offset: usize,
    read_only: bool,
    help: &'static str,
) -> PropDef {
    PropDef {
        read_only,
        min: if read_only { None } else { Some(0.0) },
        ..PropDef::new(name, kind, offset, help)
    }
}

/// The contact-bond properties appended to `linear`'s table.
pub const CB_PROPS: [PropDef; 5] = [
    p(
        "cb_tenf",
        PropKind::Real,
        slot::TENF,
        false,
        "tensile strength [force]",
    ),
    p(
        "cb_shearf",
        PropKind::Real,
        slot::SHEARF,
        false,
        "shear strength [force]",
    ),
    p(
        "cb_tens",
        PropKind::Real,
        slot::TENS,
        true,
        "tensile strength over the area [stress] (read-only)",
    ),
    p(
        "cb_shears",
        PropKind::Real,
        slot::SHEARS,
        true,
        "shear strength over the area [stress] (read-only)",
    ),
    p(
        "cb_state",
        PropKind::Integer,
        slot::STATE,
        true,
        "0 never bonded, 1 broken in tension, 2 broken in shear, 3 bonded (read-only)",
    ),
];

const N_PROPS: usize = linear::N_PROPS + CB_PROPS.len();

/// The linearcbond property table: `linear`'s rows then [`CB_PROPS`].
pub const PROP_TABLE: [PropDef; N_PROPS] = linear::with_linear_prefix(&CB_PROPS);
static PROPS: &[PropDef] = &PROP_TABLE;

/// `linear`'s methods, then `bond`, `unbond`, `cb_strength`.
pub static METHODS: &[MethodDef] = &[
    linear::METHODS[0],
    linear::METHODS[1],
    bond::BOND,
    bond::UNBOND,
    MethodDef {
        name: "cb_strength",
        args: &["tensile", "shear"],
        help: "cb_tenf and cb_shearf from strengths given as stresses over the area \
               2*min(R1,R2) (or user_area)",
    },
];

/// Property index of `cb_tenf` (for the method's mask).
const IDX_TENF: usize = linear::N_PROPS;

/// PFC's linearcbond model. See the module documentation for the law.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinearCBond;

/// The area the strength stresses refer to.
fn area(s: &[f64], geom: &EndGeometry) -> f64 {
    linear::deformability_geometry(geom, s[linear::slot::USER_AREA]).0
}

/// The stress strengths (read-only `cb_tens`, `cb_shears`) for ends `geom`.
fn update_stresses(s: &mut [f64], geom: &EndGeometry) {
    let a = area(s, geom);
    let (t, sh) = if a > 0.0 && a.is_finite() {
        (s[slot::TENF] / a, s[slot::SHEARF] / a)
    } else {
        (0.0, 0.0)
    };
    s[slot::TENS] = t;
    s[slot::SHEARS] = sh;
}

impl ContactModel for LinearCBond {
    fn name(&self) -> &'static str {
        "linearcbond"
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
        Linear.energies()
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
        "linearcbond: the linear model plus a contact bond with linear's stiffnesses: while \
         bonded the normal force may pull and the shear force does not slip; -Fn > cb_tenf \
         breaks it in tension (forces zeroed), |Fs| > cb_shearf in shear (forces kept within \
         the Coulomb limit); bond_break event (mode 1/2). Methods deformability, restitution, \
         bond gap g1 [g2], unbond, cb_strength tensile s shear s. Source: PFC linearcbond \
         model (reference 6.2)."
    }
    fn method(
        &self,
        s: &mut [f64],
        idx: usize,
        args: &[Option<f64>],
        geom: &EndGeometry,
    ) -> Result<u64, String> {
        match idx {
            0 | 1 => bond::linear_method("linearcbond", s, idx, args, geom),
            2 | 3 => {
                bond::bond_or_unbond(s, slot::STATE, idx == 2, args, geom.gap)?;
                update_stresses(s, geom);
                Ok(0)
            }
            4 => {
                let a = area(s, geom);
                if !(a > 0.0 && a.is_finite()) {
                    return Err("cb_strength needs at least one end with a radius".into());
                }
                for (k, v) in args.iter().enumerate() {
                    if let Some(v) = *v {
                        if !(v.is_finite() && v >= 0.0) {
                            let name = METHODS[4].args[k];
                            return Err(format!("cb_strength {name} must be >= 0, got {v}"));
                        }
                        s[slot::TENF + k] = v * a;
                    }
                }
                update_stresses(s, geom);
                Ok((1 << IDX_TENF) | (1 << (IDX_TENF + 1)))
            }
            _ => Err(format!("linearcbond has no method #{idx}")),
        }
    }
    fn created(&self, s: &mut [f64], geom: &EndGeometry) {
        update_stresses(s, geom);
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
        use linear::slot as l;
        if s[slot::STATE] != state::BONDED {
            Linear.force_displacement(&mut s[..l::COUNT], inp, out);
            return;
        }
        let (kn, ks) = (s[l::KN], s[l::KS]);
        let overlap = s[l::RGAP] - inp.gap;
        let c = activation_correction(inp, overlap);
        let mut fnl = if s[l::MODE] == 0.0 {
            kn * overlap
        } else {
            s[l::FN] - c * kn * inp.dn
        };
        let mut fs = s[l::FS] - c * ks * inp.ds;
        let broke = if !inp.can_fail {
            None
        } else if -fnl > s[slot::TENF] {
            Some((state::TENSION, s[slot::TENF]))
        } else if fs.abs() > s[slot::SHEARF] {
            Some((state::SHEAR, s[slot::SHEARF]))
        } else {
            None
        };
        let mut slip = false;
        if let Some((mode, strength)) = broke {
            let half = |f: f64, k: f64| if k > 0.0 { f * f / (2.0 * k) } else { 0.0 };
            let e = half(fnl, kn) + half(fs, ks);
            bond::record_break(s, slot::BREAK, strength, e, fnl, fs);
            s[slot::STATE] = mode;
            out.events |= event::CUSTOM0;
            if mode == state::TENSION {
                fnl = 0.0;
                fs = 0.0;
            } else {
                fnl = fnl.max(0.0);
                (fs, slip) = linear::coulomb_limit(
                    fs,
                    s[l::FRIC] * fnl,
                    true,
                    s[l::SLIP] != 0.0,
                    &mut out.events,
                );
            }
        }
        // The bond may pull: only the shear part of dp_mode acts.
        let dp = Dashpots {
            bn: s[l::DP_N],
            bs: s[l::DP_S],
            mode: ((s[l::DP_MODE] as i64) & 2) as f64,
        };
        let (dfn, dfs) = if broke.is_some_and(|b| b.0 == state::TENSION) {
            (0.0, 0.0)
        } else {
            dp.forces(kn, ks, 1.0, fnl, slip, inp)
        };
        if inp.track_energy {
            s[l::EDASH] -= dfn * inp.dn + dfs * inp.ds;
        }
        s[l::FN] = fnl;
        s[l::FS] = fs;
        s[l::SLIP] = slip as u8 as f64;
        s[l::DFN] = dfn;
        s[l::DFS] = dfs;
        out.fn_ = fnl + dfn;
        out.fs = fs + dfs;
        out.moment = 0.0;
    }
    fn deactivate(&self, s: &mut [f64]) {
        Linear.deactivate(&mut s[..linear::slot::COUNT]);
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        Linear.damping(s, m_eff)
    }
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        Linear.stiffness(s, dt)
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["elastic", "dashpot", "bond"]
    }
    /// The linear spring's force is the bond's while the bond holds (it
    /// may pull), the contact's elastic force after.
    fn force_part(&self, s: &[f64], _c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        let bonded = s[slot::STATE] == state::BONDED;
        let l = |k: usize| s[k];
        let spring = [l(linear::slot::FN), l(linear::slot::FS), 0.0];
        match idx {
            0 => Some(if bonded { [0.0; 3] } else { spring }),
            1 => Some([l(linear::slot::DFN), l(linear::slot::DFS), 0.0]),
            2 => Some(if bonded { spring } else { [0.0; 3] }),
            _ => None,
        }
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        Linear.energy(s, idx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linear::slot as ls;

    fn geom(gap: f64) -> EndGeometry {
        EndGeometry {
            r1: 1e-3,
            r2: 1e-3,
            gap,
        }
    }

    fn bonded() -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT];
        LinearCBond.init(&mut s);
        s[ls::KN] = 1e6;
        s[ls::KS] = 5e5;
        s[ls::FRIC] = 0.5;
        s[ls::MODE] = 1.0;
        // Strengths as stresses over A = 2 mm: 10 N and 20 N.
        LinearCBond
            .method(&mut s, 4, &[Some(5e3), Some(1e4)], &geom(0.0))
            .unwrap();
        LinearCBond.method(&mut s, 2, &[], &geom(0.0)).unwrap();
        s
    }

    fn step(s: &mut [f64], gap: f64, dn: f64, ds: f64) -> FdOutput {
        let inp = FdInput {
            gap,
            dn,
            ds,
            dt: 1e-6,
            geom: geom(gap),
            m_eff: 1e-3,
            can_fail: true,
            ..Default::default()
        };
        let mut out = FdOutput::default();
        LinearCBond.force_displacement(s, &inp, &mut out);
        out
    }

    #[test]
    fn strengths_and_state() {
        let s = bonded();
        assert!((s[slot::TENF] - 10.0).abs() < 1e-12);
        assert!((s[slot::SHEARF] - 20.0).abs() < 1e-12);
        assert_eq!(s[slot::TENS], 5e3);
        assert_eq!(s[slot::STATE], state::BONDED);
        assert!(LinearCBond.persists(&s) && LinearCBond.is_active(&s, 1.0));
    }

    #[test]
    fn pulls_while_bonded_and_breaks_in_tension() {
        let mut s = bonded();
        let out = step(&mut s, 5e-6, 5e-6, 0.0);
        assert!((out.fn_ + 5.0).abs() < 1e-12, "{}", out.fn_);
        assert_eq!(s[slot::STATE], state::BONDED);
        let out = step(&mut s, 1.1e-5, 6e-6, 0.0);
        assert_ne!(out.events & event::CUSTOM0, 0);
        assert_eq!(s[slot::STATE], state::TENSION);
        assert_eq!((out.fn_, out.fs), (0.0, 0.0));
        let v = LinearCBond.event_values(&s, 0);
        assert_eq!(v[..2], [1.0, 10.0]);
        assert!((v[3] + 11.0).abs() < 1e-9);
        // Unbonded from now on: linear (no tension, contact inactive apart).
        assert!(!LinearCBond.is_active(&s, 1e-5));
    }

    #[test]
    fn shear_does_not_slip_until_the_bond_breaks() {
        let mut s = bonded();
        // Compressed by 1 N: the Coulomb limit would be 0.5 N.
        step(&mut s, -1e-6, -1e-6, 0.0);
        let out = step(&mut s, -1e-6, 0.0, 3e-5);
        assert!((out.fs + 15.0).abs() < 1e-9, "{}", out.fs);
        assert_eq!(s[ls::SLIP], 0.0);
        let out = step(&mut s, -1e-6, 0.0, 2e-5);
        assert_ne!(out.events & event::CUSTOM0, 0);
        assert_eq!(s[slot::STATE], state::SHEAR);
        // Forces kept within the Coulomb limit mu*Fn = 0.5 N.
        assert!((out.fn_ - 1.0).abs() < 1e-9);
        assert!((out.fs + 0.5).abs() < 1e-9, "{}", out.fs);
        let v = LinearCBond.event_values(&s, 0);
        assert_eq!(v[..2], [2.0, 20.0]);
        assert!((v[4] + 25.0).abs() < 1e-9);
    }
}
