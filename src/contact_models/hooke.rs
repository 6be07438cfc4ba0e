//! `hooke`: the linear spring–dashpot law with shear history of LAMMPS's
//! `gran/hooke/history` (dampflag 1) in 2D, so that rpfc and LAMMPS can run
//! the same physics side by side (the peer benchmark, docs/peer-benchmark.md).
//! Written from the formulas of the benchmark's RESULTS.md ("Contact law in
//! detail"; LAMMPS granular pair styles, Brilliantov et al. 1996, Silbert et
//! al. 2001), not from LAMMPS's code.
//!
//! With overlap δ = −gap, the unit normal n from end 1 to end 2, s = n
//! turned +90°, the relative displacement increments of end 2 against end 1
//! over the step Δδₙ (opening positive) and Δδₛ, vₙ = Δδₙ/Δt, vₛ = Δδₛ/Δt and
//! the effective mass m = m₁m₂/(m₁+m₂) (m₁ against a facet):
//! 1. Shear history: ξ ← ξ + Δδₛ s, then ξ ← ξ − (ξ·n) n (ξ, a 2-vector in
//!    global axes, turns with the contact).
//! 2. Fₙ = kₙδ − m γₙ vₙ (the dashpot may pull at separation, as in LAMMPS).
//! 3. Fₛ = −(kₛ ξ·s + m γₛ vₛ).
//! 4. Coulomb: if |Fₛ| > μ|Fₙ|, ξ ← (μ|Fₙ|/|Fₛ|)(ξ + m γₛ vₛ s/kₛ) − m γₛ vₛ s/kₛ
//!    and Fₛ ← Fₛ μ|Fₙ|/|Fₛ| (Fₛ = 0 when |ξ| was zero before step 1's
//!    projection).
//! 5. Active while δ > 0; ξ returns to zero when the contact opens.
//!
//! Normal force positive in compression, both on end 2, no extra moment.
//! The one difference from LAMMPS: rpfc applies the shear force at the
//! contact point (the middle of the overlap, as PFC does), so the lever
//! arms of the moments and of the relative sliding velocity are
//! rᵢ − δ/2 where LAMMPS takes rᵢ: a relative difference of order δ/2r
//! (10⁻³ in the peer bed). Stiffness for the automatic timestep: kₙ and kₛ.
//! Energies: `estrain` ½kₙδ² + ½kₛ|ξ|²; `edashpot` the work of the dashpots
//! while sticking; `eslip` the shear work less the change of stored shear
//! energy while sliding (the shear dashpot's work then included).

use super::{ContactModel, FdInput, FdOutput, PropDef, PropKind, Stiffness};

/// Slot indices of a `hooke` row.
#[allow(missing_docs)]
pub mod slot {
    pub const KN: usize = 0;
    pub const KS: usize = 1;
    pub const GN: usize = 2;
    pub const GS: usize = 3;
    pub const FRIC: usize = 4;
    pub const XI_X: usize = 5;
    pub const XI_Y: usize = 6;
    pub const OVERLAP: usize = 7;
    pub const EDASH: usize = 8;
    pub const ESLIP: usize = 9;
    pub const COUNT: usize = 10;
}

const fn p(name: &'static str, offset: usize, help: &'static str) -> PropDef {
    PropDef {
        min: Some(0.0),
        ..PropDef::new(name, PropKind::Real, offset, help)
    }
}

const PROPS: &[PropDef] = &[
    p("kn", slot::KN, "normal stiffness [force/length]"),
    p("ks", slot::KS, "shear stiffness [force/length] (LAMMPS kt)"),
    p(
        "gamma_n",
        slot::GN,
        "normal damping [1/time]: force -m_eff gamma_n v_n",
    ),
    p(
        "gamma_s",
        slot::GS,
        "shear damping [1/time]: force -m_eff gamma_s v_s (LAMMPS gammat)",
    ),
    p("fric", slot::FRIC, "friction coefficient (LAMMPS xmu)"),
    PropDef {
        read_only: true,
        ..PropDef::new(
            "shear_history",
            PropKind::Vector,
            slot::XI_X,
            "accumulated shear displacement xi, global axes (read-only)",
        )
    },
];

/// LAMMPS's `gran/hooke/history` law (see the module documentation).
#[derive(Clone, Copy, Debug, Default)]
pub struct Hooke;

impl ContactModel for Hooke {
    fn name(&self) -> &'static str {
        "hooke"
    }
    fn props(&self) -> &'static [PropDef] {
        PROPS
    }
    fn slots(&self) -> usize {
        slot::COUNT
    }
    fn energies(&self) -> &'static [&'static str] {
        &["estrain", "eslip", "edashpot"]
    }
    fn events(&self) -> &'static [&'static str] {
        &["contact_activated"]
    }
    fn help(&self) -> &'static str {
        "hooke: LAMMPS gran/hooke/history in 2D (peer benchmark). Fn = kn d - m gamma_n vn, \
         Fs = -(ks xi + m gamma_s vs) with the shear history xi turned with the contact, \
         |Fs| <= fric |Fn| with xi rescaled. Properties kn ks gamma_n gamma_s fric."
    }
    fn activity_distance(&self, _s: &[f64]) -> f64 {
        0.0
    }
    #[inline]
    fn is_active(&self, _s: &[f64], gap: f64) -> bool {
        gap < 0.0
    }
    #[inline(always)]
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        // The host's rows hold at least `slots()` values; one length check
        // here instead of one per slot.
        let Some(s) = s.first_chunk_mut::<{ slot::COUNT }>() else {
            *out = FdOutput::default();
            return;
        };
        let (kn, ks, fric) = (s[slot::KN], s[slot::KS], s[slot::FRIC]);
        let n = inp.normal;
        let t = n.perp();
        let overlap = -inp.gap;
        // One reciprocal (hoisted out of the contact loop once inlined).
        let inv_dt = 1.0 / inp.dt;
        let (vn, vs) = (inp.dn * inv_dt, inp.ds * inv_dt);
        let (dn_n, dn_s) = (s[slot::GN] * inp.m_eff, s[slot::GS] * inp.m_eff);
        let mut xx = s[slot::XI_X] + inp.ds * t.x;
        let mut xy = s[slot::XI_Y] + inp.ds * t.y;
        let shrmag2 = xx * xx + xy * xy;
        let along_n = xx * n.x + xy * n.y;
        xx -= along_n * n.x;
        xy -= along_n * n.y;
        let fnv = kn * overlap - dn_n * vn;
        let xs = xx * t.x + xy * t.y;
        let mut fs = -(ks * xs + dn_s * vs);
        let cap = fric * fnv.abs();
        let mut sliding = false;
        if inp.can_fail && fs.abs() > cap {
            sliding = true;
            if shrmag2 != 0.0 {
                let ratio = cap / fs.abs();
                if ks > 0.0 {
                    let damp = dn_s * vs / ks;
                    xx = ratio * (xx + damp * t.x) - damp * t.x;
                    xy = ratio * (xy + damp * t.y) - damp * t.y;
                }
                fs *= ratio;
            } else {
                fs = 0.0;
            }
        }
        if inp.track_energy {
            s[slot::EDASH] += dn_n * vn * inp.dn;
            if sliding {
                let e_old = 0.5 * ks * (s[slot::XI_X].powi(2) + s[slot::XI_Y].powi(2));
                let e_new = 0.5 * ks * (xx * xx + xy * xy);
                s[slot::ESLIP] += -fs * inp.ds - (e_new - e_old);
            } else {
                s[slot::EDASH] += dn_s * vs * inp.ds;
            }
        }
        s[slot::XI_X] = xx;
        s[slot::XI_Y] = xy;
        s[slot::OVERLAP] = overlap;
        out.fn_ = fnv;
        out.fs = fs;
        out.moment = 0.0;
    }
    fn deactivate(&self, s: &mut [f64]) {
        s[slot::XI_X] = 0.0;
        s[slot::XI_Y] = 0.0;
        s[slot::OVERLAP] = 0.0;
    }
    fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
        (s[slot::GN] * m_eff, s[slot::GS] * m_eff)
    }
    fn stiffness(&self, s: &[f64], _dt: f64) -> Stiffness {
        Stiffness {
            kn: s[slot::KN],
            ks: s[slot::KS],
            kr: 0.0,
        }
    }
    fn force_parts(&self) -> &'static [&'static str] {
        &["spring", "dashpot"]
    }
    /// The spring part is kₙδ and −kₛξ·t with the shear history as the law
    /// left it (rescaled on sliding, so that spring plus dashpot is the
    /// capped force); the dashpot part is the rest of the force.
    fn force_part(&self, s: &[f64], c: &super::PartInput, idx: usize) -> Option<[f64; 3]> {
        let t = c.normal.perp();
        let spring = [
            s[slot::KN] * s[slot::OVERLAP],
            -s[slot::KS] * (s[slot::XI_X] * t.x + s[slot::XI_Y] * t.y),
            0.0,
        ];
        match idx {
            0 => Some(spring),
            1 => Some([c.fn_ - spring[0], c.fs - spring[1], 0.0]),
            _ => None,
        }
    }
    fn energy(&self, s: &[f64], idx: usize) -> f64 {
        match idx {
            0 => {
                0.5 * s[slot::KN] * s[slot::OVERLAP].powi(2)
                    + 0.5 * s[slot::KS] * (s[slot::XI_X].powi(2) + s[slot::XI_Y].powi(2))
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
    use crate::math::Vec2;

    fn row(kn: f64, ks: f64, gn: f64, gs: f64, mu: f64) -> Vec<f64> {
        let mut s = vec![0.0; slot::COUNT];
        s[slot::KN] = kn;
        s[slot::KS] = ks;
        s[slot::GN] = gn;
        s[slot::GS] = gs;
        s[slot::FRIC] = mu;
        s
    }

    fn input(gap: f64, dn: f64, ds: f64, normal: Vec2) -> FdInput {
        FdInput {
            gap,
            dn,
            ds,
            dt: 1e-5,
            m_eff: 2.0,
            normal,
            can_fail: true,
            ..Default::default()
        }
    }

    #[test]
    fn normal_force_is_spring_plus_mass_weighted_dashpot() {
        let s = &mut row(1e6, 0.0, 100.0, 0.0, 0.5);
        let mut out = FdOutput::default();
        // Closing at 0.1 m/s with 1e-4 overlap: 100 + 2*100*0.1 = 120.
        Hooke.force_displacement(s, &input(-1e-4, -1e-6, 0.0, Vec2::new(1.0, 0.0)), &mut out);
        assert!((out.fn_ - 120.0).abs() < 1e-9, "{}", out.fn_);
        // Opening fast: the dashpot pulls (negative normal force allowed).
        Hooke.force_displacement(s, &input(-1e-7, 1e-5, 0.0, Vec2::new(1.0, 0.0)), &mut out);
        assert!((out.fn_ - (0.1 - 200.0)).abs() < 1e-9, "{}", out.fn_);
    }

    #[test]
    fn shear_history_turns_with_the_normal_and_is_capped() {
        let s = &mut row(1e6, 1e5, 0.0, 0.0, 0.5);
        let mut out = FdOutput::default();
        let nx = Vec2::new(1.0, 0.0);
        Hooke.force_displacement(s, &input(-1e-4, 0.0, 1e-5, nx), &mut out);
        assert!((out.fs + 1.0).abs() < 1e-12, "{}", out.fs);
        // The normal turns by 90°: the old history lies along the new normal
        // and is projected away.
        Hooke.force_displacement(s, &input(-1e-4, 0.0, 0.0, Vec2::new(0.0, 1.0)), &mut out);
        assert!(out.fs.abs() < 1e-15, "{}", out.fs);
        // Sliding: |Fs| = mu |Fn| = 50 and xi rescaled to 50/ks.
        Hooke.force_displacement(s, &input(-1e-4, 0.0, 1e-2, nx), &mut out);
        assert!((out.fs + 50.0).abs() < 1e-9, "{}", out.fs);
        let xi = (s[slot::XI_X].powi(2) + s[slot::XI_Y].powi(2)).sqrt();
        assert!((xi - 50.0 / 1e5).abs() < 1e-15, "{xi}");
        Hooke.deactivate(s);
        assert_eq!((s[slot::XI_X], s[slot::XI_Y]), (0.0, 0.0));
    }

    #[test]
    fn active_only_while_overlapping() {
        assert!(Hooke.is_active(&[], -1e-12));
        assert!(!Hooke.is_active(&[], 0.0));
    }
}
