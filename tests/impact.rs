//! Particle impact and rolling checks of the `hertz`, `linear` and `rrlinear`
//! contact models against closed-form answers (issue 6, item 4).
//!
//! Every scene is a two-body scene built from PFC command lines run through
//! the scripting [`Session`], as in `tests/physics.rs`: two discs, or a disc
//! and a wall facet. The tests read histories (positions, contact forces,
//! velocities) or the model after the run. Each test names the formula it
//! checks and its source, its parameters and its tolerance, and prints its
//! measured errors (`cargo test --release --test impact -- --nocapture`).
//! "verification §x" is `shared/reference/verification.md`, "reference §x"
//! is `shared/reference/pfc-reference.md`.
//!
//! Common material: quartz discs, ρ = 2650 kg/m², R = 0.5 mm, unit
//! thickness, so m = ρπR² = 2.0813e-3 kg and I = mR²/2 (verification §2.1,
//! "Example for tests"). Sign convention: spin ω is counter-clockwise
//! positive; a disc moving in +x on a wall below it rolls with ω = −v/R, so
//! the friction of a +x slide gives Rω' < 0 (verification §1, §2.4).

use rpfc::model::contact::ContactKind;
use rpfc::script::Session;
use std::f64::consts::PI;
mod common;
use common::{eval_f64, rel, run, session};

const RHO: f64 = 2650.0;
const R: f64 = 0.5e-3;
const GRAV: f64 = 9.81;

/// Mass of a disc of unit thickness, ρπr².
fn disc_mass(r: f64) -> f64 {
    RHO * PI * r * r
}

/// The Hertz impact constant: tc = C·δmax/v with
/// C = 2∫₀¹ dx/√(1 − x^{5/2}) = (4/5)·B(2/5, 1/2) = (4/5)Γ(2/5)Γ(1/2)/Γ(9/10)
/// (energy conservation ½m*δ̇² + (2/5)Kδ^{5/2} = ½m*v², integrated over the
/// approach and the symmetric rebound). verification §1 quotes 2.9432, the
/// first five digits of this value.
const HERTZ_TC: f64 = 2.943_275_184_324_705;

/// (times, values) of a history.
fn history(s: &Session, name: &str) -> (Vec<f64>, Vec<f64>) {
    let w = s.world();
    let i = w
        .histories()
        .find(name)
        .unwrap_or_else(|| panic!("no history '{name}'"));
    let h = &w.histories().list[i];
    (h.times.clone(), h.values.clone())
}

// ---------------------------------------------------------------------------
// The two-body impact scene
// ---------------------------------------------------------------------------

/// What the moving disc hits.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Target {
    /// A second, equal disc: the two approach head-on along x at ±vn/2
    /// (m* = m/2, R* = R/2).
    Disc,
    /// A second disc of the given radius (same density), as [`Target::Disc`]:
    /// m* = m₁m₂/(m₁+m₂), R* = R₁R₂/(R₁+R₂).
    Unequal(f64),
    /// A horizontal wall facet at y = 0, the disc coming down at vn with
    /// tangential velocity vt along +x (m* = m, the facet has no curvature).
    Wall,
}

/// One impact.
struct Shot<'a> {
    target: Target,
    /// The CMAT slot: what follows `contact cmat default ` (e.g.
    /// `model hertz property hz_shear 3e10 hz_poiss 0.25`).
    cmat: &'a str,
    /// Normal approach speed (relative speed for two discs).
    vn: f64,
    /// Tangential velocity of the disc (wall only).
    vt: f64,
    /// Fixed timestep.
    dt: f64,
    /// Initial surface gap (sets where in a step the contact starts).
    gap0: f64,
    /// Expected contact duration; the run lasts the flight plus 1.5 times it.
    t_contact: f64,
    /// Command lines run after the first cycle (the contact exists then, not
    /// yet active), e.g. `contact method ...`; empty for none.
    after_first: &'a str,
}

/// What an impact gave.
struct Hit {
    /// Largest overlap seen (at whole steps).
    dmax: f64,
    /// Largest total normal contact force seen.
    fmax: f64,
    /// Contact duration, from the interpolated zero crossings of the gap.
    tc: f64,
    /// Rebound normal speed (relative, positive when separating).
    vn: f64,
    /// Tangential velocity after the impact (wall).
    vt: f64,
    /// Spin after the impact (the moving disc; ball 1 for two discs).
    spin: f64,
    /// The session, for further reads.
    s: Session,
}

impl Target {
    /// Radius of the second disc (none for the wall).
    fn r2(self) -> Option<f64> {
        match self {
            Target::Disc => Some(R),
            Target::Unequal(r) => Some(r),
            Target::Wall => None,
        }
    }
}

impl Shot<'_> {
    fn run(&self) -> Hit {
        let s = session();
        let n = ((self.gap0 / self.vn + 1.5 * self.t_contact) / self.dt).ceil() as u64 + 5;
        let bodies = match self.target.r2() {
            Some(r2) => {
                format!(
                    "ball create id 1 radius {R:e} position ({x1:e},0)
ball create id 2 radius {r2:e} position ({x2:e},0)
ball attribute density {RHO}
ball attribute velocity-x {v:e} range id 1
ball attribute velocity-x {mv:e} range id 2
history interval 1
ball history name 'x1' position-x id 1
ball history name 'x2' position-x id 2
ball history name 'f' force-contact-x id 2",
                    x1 = -(R + 0.5 * self.gap0),
                    x2 = r2 + 0.5 * self.gap0,
                    v = 0.5 * self.vn,
                    mv = -0.5 * self.vn,
                )
            }
            None => format!(
                "wall create id 1 vertices -0.015 0 0.015 0
ball create id 1 radius {R:e} position (0,{y:e})
ball attribute density {RHO}
ball attribute velocity-x {vt:e} velocity-y {mv:e}
history interval 1
ball history name 'y' position-y id 1
ball history name 'f' force-contact-y id 1",
                y = R + self.gap0,
                vt = self.vt,
                mv = -self.vn,
            ),
        };
        run(
            &s,
            &format!(
                "model new
model domain extent -0.02 0.02
model mechanical timestep fix {dt:e}
contact cmat default {cmat}
{bodies}
model cycle 1
{after}
model cycle {n}",
                dt = self.dt,
                cmat = self.cmat,
                after = self.after_first,
            ),
        );
        let (t, gap) = match self.target.r2() {
            Some(r2) => {
                let (t, x1) = history(&s, "x1");
                let (_, x2) = history(&s, "x2");
                let g = x1.iter().zip(&x2).map(|(a, b)| b - a - R - r2).collect();
                (t, g)
            }
            None => {
                let (t, y) = history(&s, "y");
                (t, y.iter().map(|y| y - R).collect::<Vec<f64>>())
            }
        };
        let (_, f) = history(&s, "f");
        let cross = |k: usize| t[k - 1] + (t[k] - t[k - 1]) * gap[k - 1] / (gap[k - 1] - gap[k]);
        let (mut t0, mut t1) = (None, None);
        for k in 1..gap.len() {
            if t0.is_none() && gap[k - 1] > 0.0 && gap[k] <= 0.0 {
                t0 = Some(cross(k));
            } else if t0.is_some() && gap[k - 1] <= 0.0 && gap[k] > 0.0 {
                t1 = Some(cross(k));
                break;
            }
        }
        assert!(
            t0.is_some() && t1.is_some(),
            "{}: no complete contact (crossings {t0:?} {t1:?})",
            self.cmat
        );
        let dmax = gap.iter().fold(0.0f64, |a, &g| a.max(-g));
        let fmax = f.iter().fold(0.0f64, |a, &g| a.max(g));
        let (vn, vt, spin) = {
            let w = s.world();
            let b = &w.balls();
            match self.target {
                Target::Wall => (b.vel[0].y, b.vel[0].x, b.spin[0]),
                _ => (b.vel[1].x - b.vel[0].x, 0.0, b.spin[0]),
            }
        };
        Hit {
            dmax,
            fmax,
            tc: t1.unwrap() - t0.unwrap(),
            vn,
            vt,
            spin,
            s,
        }
    }
}

/// The Hertz impact solution for F = Kδ^{3/2} (verification §1):
/// (δmax, Fmax, tc) = ((5m*v²/(4K))^{2/5}, Kδmax^{3/2}, C·δmax/v).
fn hertz_impact(k: f64, m_eff: f64, v: f64) -> (f64, f64, f64) {
    let dmax = (5.0 * m_eff * v * v / (4.0 * k)).powf(0.4);
    (dmax, k * dmax.powf(1.5), HERTZ_TC * dmax / v)
}

/// hₙ of PFC's hertz model (reference §6.4) for the target: two discs
/// R_h = 2R₁R₂/(R₁+R₂) = 2R*, hₙ = (2/3)(G/(1−ν))√(2R_h) = (4/3)E*√R* with
/// E* = G/(1−ν) (verification §1, identical materials; equal discs
/// R* = R/2); a disc on a facet (curvature 0) R_h = 2R,
/// hₙ = (4/3)(G/(1−ν))√R.
fn hertz_hn(target: Target, g: f64, nu: f64) -> f64 {
    let e_star = g / (1.0 - nu);
    match target.r2() {
        Some(r2) => 4.0 / 3.0 * e_star * (R * r2 / (R + r2)).sqrt(),
        None => 4.0 / 3.0 * e_star * R.sqrt(),
    }
}

/// m* for the target.
fn m_eff(target: Target) -> f64 {
    match target.r2() {
        Some(r2) => {
            let (m1, m2) = (disc_mass(R), disc_mass(r2));
            m1 * m2 / (m1 + m2)
        }
        None => disc_mass(R),
    }
}

// ---------------------------------------------------------------------------
// 1. Elastic normal impact, hertz
// ---------------------------------------------------------------------------

/// Test 1. Elastic normal impact with `hertz` (G = 30 GPa, ν = 0.25,
/// α = 1.5, no damping), two equal discs (R = 0.5 mm), two unequal discs
/// (0.5 and 1 mm: m* = 0.8m₁, R* = 2R/3) and a disc on a wall facet, impact
/// speeds 1 and 0.1 m/s: peak overlap, peak force and contact duration
/// against the Hertz impact solution for the δ^{3/2} law with the discs'
/// masses (verification §1, [derived], the standard Hertz impact solution):
/// δmax = (5m*v²/(4hₙ))^{2/5}, Fmax = hₙδmax^{3/2}, tc = 2.94328·δmax/v
/// (constant: [`HERTZ_TC`]), with hₙ the model's coefficient
/// ([`hertz_hn`]: two discs m* = m₁m₂/(m₁+m₂), hₙ = (4/3)(G/(1−ν))√R*; the wall
/// m* = m, PFC's law with the facet's curvature zero,
/// hₙ = (4/3)(G/(1−ν))√R). The rebound speed equals the impact speed.
///
/// Fixed timestep tc/2000 (tc from the formula); the contact starts 0.37
/// (1 m/s) or 0.81 (0.1 m/s) of a step after a whole step. Tolerances:
/// 1e-3 relative on δmax, Fmax, tc, and |e − 1| < 1e-4. Measured (all
/// cases): δmax, Fmax and tc within 2e-7 relative, |e − 1| < 1e-8 (with the
/// rounded 2.9432 of verification §1, tc would be 9e-6 off).
#[test]
fn hertz_elastic_normal_impact() {
    let (g, nu) = (3e10, 0.25);
    let cmat = format!("model hertz property hz_shear {g:e} hz_poiss {nu}");
    for target in [Target::Disc, Target::Unequal(2.0 * R), Target::Wall] {
        let hn = hertz_hn(target, g, nu);
        for (v, phase) in [(1.0, 3.37), (0.1, 2.81)] {
            let (dmax_x, fmax_x, tc_x) = hertz_impact(hn, m_eff(target), v);
            let dt = tc_x / 2000.0;
            let h = Shot {
                target,
                cmat: &cmat,
                vn: v,
                vt: 0.0,
                dt,
                gap0: v * dt * phase,
                t_contact: tc_x,
                after_first: "",
            }
            .run();
            let e = h.vn / v;
            eprintln!(
                "hertz elastic {target:?} v {v}: δmax {:.4e} (theory {dmax_x:.4e}, rel {:.2e}), \
                 Fmax {:.4e} (theory {fmax_x:.4e}, rel {:.2e}), tc {:.4e} (theory {tc_x:.4e}, \
                 rel {:.2e}), e − 1 = {:.2e}",
                h.dmax,
                rel(h.dmax, dmax_x),
                h.fmax,
                rel(h.fmax, fmax_x),
                h.tc,
                rel(h.tc, tc_x),
                e - 1.0
            );
            let what = format!("{target:?} v {v}");
            assert!(
                rel(h.dmax, dmax_x) < 1e-3,
                "{what}: δmax {} vs {dmax_x}",
                h.dmax
            );
            assert!(
                rel(h.fmax, fmax_x) < 1e-3,
                "{what}: Fmax {} vs {fmax_x}",
                h.fmax
            );
            assert!(rel(h.tc, tc_x) < 1e-3, "{what}: tc {} vs {tc_x}", h.tc);
            assert!((e - 1.0).abs() < 1e-4, "{what}: e = {e}");
        }
    }
}

// ---------------------------------------------------------------------------
// 2. Restitution with damping
// ---------------------------------------------------------------------------

/// A contact property of the only contact, read through the rhai API.
fn contact_prop(s: &Session, name: &str) -> f64 {
    eval_f64(s, &format!("contact.list()[0].prop(\"{name}\")"))
}

/// Test 2a. `linear` with βₙ from `method restitution e …` (two equal discs,
/// kn = 1e6 N/m, ks = 0, m* = m/2): the damped linear oscillator
/// (verification §2.1, e.g. Schwager & Pöschel 2007):
/// e = exp(−πβ/√(1−β²)) ⇔ β = −ln e/√(π² + ln² e), tc = π/(ω₀√(1−β²)),
/// ω₀ = √(kn/m*). The closed form lets the dashpot pull at the end of the
/// contact, i.e. `dp_mode 0`: the CMAT sets `dp_mode 1` first and the
/// method must clear it (checked on the contact). The method is given in
/// the CMAT slot (four onset phases) and, on the existing contact after the
/// first cycle, as `contact method restitution e …` (two phases).
///
/// Timestep h = 0.002√(m*/kn). Tolerance (verification
/// §2.3, h ≤ 0.01√(m/k)): |e_num/e − 1| < 0.5 % and |tc_num − tc| ≤ h; βₙ on
/// the contact equals the inverse map to 1e-12.
///
/// Why h = 0.002 and not the rule's 0.01: the O(h) error of §2.3 comes from
/// the dashpot force jumping at contact onset and end. Each jump gives a
/// sawtooth in the onset phase of height 2βω₀h (relative to e); the two
/// sawtooths have opposite slopes, so the error is piecewise constant in the
/// phase with two levels 2βω₀h apart. For e = 0.2 (β = 0.456) rpfc gives
/// −1.02 % / −0.11 % at h = 0.01√(m*/kn) and −0.52 % / −0.06 % at 0.005
/// (20 phases each), so the rule's "< 0.5 % for h ≤ 0.01" (measured in
/// §2.3 with three phases at β ≤ 0.5) does not hold for every phase at this
/// β; at h = 0.002 the levels are −0.21 % / −0.03 %.
/// Measured: worst |e_num/e − 1| = 2.1e-3 (e = 0.2), 8.1e-4 (0.5), 1.7e-4
/// (0.8), 2.2e-6 (0.95), the same by either route; |tc − tc_x| ≤ 0.59 h.
#[test]
fn linear_restitution_method() {
    let kn = 1e6;
    let m = m_eff(Target::Disc);
    let w0 = (kn / m).sqrt();
    let h = 0.002 / w0;
    for e in [0.2, 0.5, 0.8, 0.95] {
        let l: f64 = f64::ln(e);
        let beta = -l / (PI * PI + l * l).sqrt();
        let tc_x = PI / (w0 * (1.0 - beta * beta).sqrt());
        let via_cmat =
            format!("model linear property kn {kn:e} dp_mode 1 method restitution e {e}");
        let plain = format!("model linear property kn {kn:e} dp_mode 1");
        let method = format!("contact method restitution e {e}");
        for (route, phase) in [
            ("cmat", 0.1),
            ("cmat", 0.35),
            ("cmat", 0.6),
            ("cmat", 0.85),
            ("contact method", 0.35),
            ("contact method", 0.85),
        ] {
            let (cmat, after) = if route == "cmat" {
                (via_cmat.as_str(), "")
            } else {
                (plain.as_str(), method.as_str())
            };
            let hit = Shot {
                target: Target::Disc,
                cmat,
                vn: 1.0,
                vt: 0.0,
                dt: h,
                gap0: 4e-6 + h * phase,
                t_contact: tc_x,
                after_first: after,
            }
            .run();
            let (bn, mode) = (
                contact_prop(&hit.s, "dp_nratio"),
                contact_prop(&hit.s, "dp_mode"),
            );
            eprintln!(
                "linear restitution e {e} ({route}) phase {phase}: β {bn:.6} (inverse map {beta:.6}), \
                 dp_mode {mode}, e_num {:.6} (rel {:.2e}), tc − tc_x = {:.3} h",
                hit.vn,
                rel(hit.vn, e),
                (hit.tc - tc_x) / h
            );
            assert!(rel(bn, beta) < 1e-12, "e {e}: dp_nratio {bn} vs {beta}");
            assert_eq!(mode, 0.0, "e {e}: the method must leave dp_mode 0");
            assert!(rel(hit.vn, e) < 5e-3, "e {e}: e_num = {}", hit.vn);
            assert!(
                (hit.tc - tc_x).abs() <= h,
                "e {e}: tc {} vs {tc_x} (h = {h:e})",
                hit.tc
            );
        }
    }
}

/// Test 2b. `hertz` with `method restitution e …` (G = 30 GPa, ν = 0.25):
/// the Thornton, Cummins & Cleary (2013, Powder Technol. 233) fit for a
/// tangent-stiffness dashpot Fd = 2β√(m* k_tan)δ̇ with the force clipped at
/// zero (verification §1), for e = 0.2, 0.5, 0.8, 0.95, two equal discs at
/// impact speeds 1 and 0.1 m/s and a disc on a wall facet at 0.3 m/s. The
/// fit assumes the clip (no-tension, `dp_mode 1`) and a plain dashpot
/// (`dp_alpha 0`): the CMAT sets `dp_mode 0 dp_alpha 0.5` first and the
/// method must set both (checked on the contact); β must be the fit's
/// (verification §1: 0.66681, 0.23303, 0.06790, 0.01566, to 1e-4). The
/// method is given in the CMAT slot for the discs and as `contact method`
/// on the existing contact for the wall. verification §1 measured
/// 0.2003, 0.5000, 0.7999, 0.9481 integrating the ODE with the fitted β.
///
/// Timestep tc_el/2000 (tc_el the elastic duration of test 1 at 1 m/s, the
/// same step for every speed). Tolerance:
/// |e_num/e − 1| < 1 % (the issue's), and e independent of the impact speed:
/// the two disc speeds agree to 1e-3 relative.
/// Measured: e_num = 0.20013–0.20017, 0.49995–0.49997, 0.79992, 0.94808
/// (worst 2.0e-3 relative, at e = 0.95: the fit's own error, §1 measured
/// 0.9481 too); the two speeds agree to 2e-4.
#[test]
fn hertz_restitution_method() {
    let (g, nu) = (3e10, 0.25);
    for (e, beta_x) in [
        (0.2, 0.66681),
        (0.5, 0.23303),
        (0.8, 0.06790),
        (0.95, 0.01566),
    ] {
        let plain =
            format!("model hertz property hz_shear {g:e} hz_poiss {nu} dp_mode 0 dp_alpha 0.5");
        let via_cmat = format!("{plain} method restitution e {e}");
        let method = format!("contact method restitution e {e}");
        let mut by_speed = Vec::new();
        for (target, v) in [
            (Target::Disc, 1.0),
            (Target::Disc, 0.1),
            (Target::Wall, 0.3),
        ] {
            // The wall case gets the method on its existing contact.
            let (cmat, after) = if target == Target::Disc {
                (via_cmat.as_str(), "")
            } else {
                (plain.as_str(), method.as_str())
            };
            let (_, _, tc_x) = hertz_impact(hertz_hn(target, g, nu), m_eff(target), v);
            // One step for all speeds: tc_el/2000 of the fastest impact (so
            // the slower impacts have more steps and the comparison across
            // speeds is not a rescaling of one discrete problem).
            let (_, _, tc_fast) = hertz_impact(hertz_hn(target, g, nu), m_eff(target), 1.0);
            let dt = tc_fast / 2000.0;
            let hit = Shot {
                target,
                cmat,
                vn: v,
                vt: 0.0,
                dt,
                gap0: v * dt * 2.71,
                t_contact: tc_x,
                after_first: after,
            }
            .run();
            let e_num = hit.vn / v;
            let (bn, mode, alpha) = (
                contact_prop(&hit.s, "dp_nratio"),
                contact_prop(&hit.s, "dp_mode"),
                contact_prop(&hit.s, "dp_alpha"),
            );
            eprintln!(
                "hertz restitution e {e} {target:?} v {v}: β {bn:.5}, dp_mode {mode}, \
                 dp_alpha {alpha}, e_num {e_num:.5} (rel {:.2e}), tc/tc_el {:.4}",
                rel(e_num, e),
                hit.tc / tc_x
            );
            assert!(
                (bn - beta_x).abs() < 1e-4,
                "e {e}: dp_nratio {bn} vs {beta_x}"
            );
            assert_eq!(mode, 1.0, "e {e}: restitution must set dp_mode 1");
            assert_eq!(alpha, 0.0, "e {e}: restitution must set dp_alpha 0");
            assert!(
                rel(e_num, e) < 1e-2,
                "e {e} {target:?} v {v}: e_num = {e_num}"
            );
            if target == Target::Disc {
                by_speed.push(e_num);
            }
        }
        assert!(
            rel(by_speed[1], by_speed[0]) < 1e-3,
            "e {e}: e depends on speed: {by_speed:?}"
        );
    }
}

// ---------------------------------------------------------------------------
// 3, 4. Oblique impacts with friction (disc on a wall facet)
// ---------------------------------------------------------------------------

/// Test 3. Oblique impact of a disc (no initial spin) on a wall facet with
/// Coulomb friction μ = 0.1 in the gross-sliding regime: with
/// vs0 ≥ (1+k)μ(1+e)vn, k = mR²/I = 2 for a disc, the contact slides
/// throughout, Pt = μPn, and
/// vt' = vt0 − μ(1+e)vn, Rω' = −kμ(1+e)vn, independent of stiffness
/// (verification §1, oblique impacts, classical rigid-body impulse
/// mechanics). Here vn = 1 mm/s, vt0 = 3 mm/s, so vs0/vn = 3 against the
/// threshold 3μ(1+e) ≤ 0.6.
///
/// Cases, each at two stiffnesses:
/// * `linear`, e = 1 (no damping), kn = ks = 1e6 and 1e7 N/m;
/// * `linear`, e = 0.5 from `method restitution` (dp_mode 0: the dashpot
///   may pull, the contact ends at δ = 0, so ∫cδ̇dt = 0 and the spring force
///   that the Coulomb limit uses, reference §6.1 step 4, carries the whole
///   normal impulse: Pt = μPn holds);
/// * `hertz`, e = 1, G = 3 and 30 GPa, ν = 0.25;
/// * `hertz`, dp_nratio 0.2, dp_mode 0, same G: the dashpot coefficient
///   c(δ) = 2β√(m kₙ(δ)) depends on δ only and the contact ends at δ = 0,
///   so ∫c δ̇ dt = ∫c(δ)dδ over approach and return is 0 and again the
///   spring force carries Pn. (The `restitution` setting, dp_mode 1, is not
///   checked: there the dashpot's tension is clipped, so its net impulse is
///   positive and Pn > ∫Fₙ,spring dt, while the Coulomb limit uses the
///   spring force, reference §6.1 step 4 and §6.4: Pt < μPn by the model's
///   definition. Measured with this scene at G = 3 GPa: Pt/(μPn) =
///   0.821, 0.956, 0.995 for e = 0.2, 0.5, 0.8.)
///
/// The theory uses the measured normal rebound e_num = vn'/vn (checked
/// separately: |e_num − e| < 1e-4 elastic, < 0.5 % relative for the damped
/// `linear`, verification §2.3; the damped `hertz` with dp_mode 0 has no
/// closed form for e and is not checked), so the test isolates the
/// tangential law. Overlaps
/// stay below 5e-4 R (the lever arm is R − δ/2 in the model, R in the
/// rigid-body theory). Timestep: linear 0.002√(m/kn), hertz tc/2000.
/// Tolerance: |vt' − theory| and |Rω' − theory| ≤ 1e-3 of the respective
/// impulse term μ(1+e)vn and kμ(1+e)vn, for each stiffness (so the two
/// stiffnesses agree to 2e-3 of it).
/// Measured: vt' within 4.4e-4 and Rω' within 4.9e-4 of the impulse term
/// (damped cases, the O(h) dashpot error); elastic: vt' to 1e-13, Rω' to
/// 1.8e-4 (G = 3 GPa, δmax = 4.3e-4 R: the lever arm).
#[test]
fn oblique_gross_sliding_is_stiffness_independent() {
    let m = disc_mass(R);
    let (mu, vn, vt0) = (0.1, 1e-3, 3e-3);
    let mut cases: Vec<(String, String, f64, f64, f64)> = Vec::new();
    for kn in [1e6, 1e7] {
        let h = 0.002 * (m / kn).sqrt();
        let tc = PI * (m / kn).sqrt();
        cases.push((
            format!("linear e 1 kn {kn:e}"),
            format!("model linear property kn {kn:e} ks {kn:e} fric {mu}"),
            1.0,
            h,
            tc,
        ));
        cases.push((
            format!("linear e 0.5 kn {kn:e}"),
            format!("model linear property kn {kn:e} ks {kn:e} fric {mu} method restitution e 0.5"),
            0.5,
            h,
            1.2 * tc,
        ));
    }
    let nu = 0.25;
    for g in [3e9, 3e10] {
        let (_, _, tc) = hertz_impact(hertz_hn(Target::Wall, g, nu), m, vn);
        cases.push((
            format!("hertz e 1 G {g:e}"),
            format!("model hertz property hz_shear {g:e} hz_poiss {nu} fric {mu}"),
            1.0,
            tc / 2000.0,
            tc,
        ));
        // No closed form for e here (NaN: not checked).
        cases.push((
            format!("hertz dp_nratio 0.2 dp_mode 0 G {g:e}"),
            format!(
                "model hertz property hz_shear {g:e} hz_poiss {nu} fric {mu} dp_nratio 0.2 dp_mode 0"
            ),
            f64::NAN,
            tc / 2000.0,
            tc,
        ));
    }
    for (what, cmat, e, dt, tc) in &cases {
        let hit = Shot {
            target: Target::Wall,
            cmat,
            vn,
            vt: vt0,
            dt: *dt,
            gap0: vn * dt * 1.43,
            t_contact: *tc,
            after_first: "",
        }
        .run();
        let e_num = hit.vn / vn;
        let pt = mu * (1.0 + e_num) * vn;
        let vt_x = vt0 - pt;
        let rw_x = -2.0 * pt;
        let rw = R * hit.spin;
        eprintln!(
            "oblique {what}: e_num {e_num:.6}, vt' {:.6e} (theory {vt_x:.6e}, err {:.2e} of μ(1+e)vn), \
             Rω' {rw:.6e} (theory {rw_x:.6e}, err {:.2e} of kμ(1+e)vn), δmax/R {:.1e}",
            hit.vt,
            (hit.vt - vt_x) / pt,
            (rw - rw_x) / (2.0 * pt),
            hit.dmax / R
        );
        if *e == 1.0 {
            assert!((e_num - 1.0).abs() < 1e-4, "{what}: e_num {e_num}");
        } else if !e.is_nan() {
            assert!(rel(e_num, *e) < 5e-3, "{what}: e_num {e_num}");
        }
        assert!(hit.dmax < 5e-4 * R, "{what}: δmax/R = {}", hit.dmax / R);
        assert!(
            (hit.vt - vt_x).abs() <= 1e-3 * pt,
            "{what}: vt' = {:e} vs {vt_x:e}",
            hit.vt
        );
        assert!(
            (rw - rw_x).abs() <= 1e-3 * 2.0 * pt,
            "{what}: Rω' = {rw:e} vs {rw_x:e}"
        );
    }
}

/// Test 4. Oblique impact of a disc (no initial spin) on a wall facet with
/// `linear`, ks/kn = 1/3, no damping, μ = 0.3: the exact sticking/sliding
/// results of verification §2.4 ([derived], checked numerically there; with
/// kt/kn = 1/3 the tangential frequency √(3kt/m) of a disc equals the normal
/// one, so the shear-to-normal force ratio kt·ξ/(kn·δ) = vs0/(3vn0) is
/// constant and the threshold is Ψ1 = vt0/(μvn0) = 3):
/// * Ψ1 ≤ 3 (sticks throughout): vt'/vt0 = 1/3, Rω'/(μvn0) = −(4/3)Ψ1,
///   recoil vs'/(μvn0) = −Ψ1;
/// * Ψ1 ≥ 3 (slides throughout): vt'/vt0 = 1 − 2/Ψ1, Rω'/(μvn0) = −4,
///   recoil Ψ1 − 6;
/// * always vn' = −vn0.
///
/// Ψ1 = 1, 2, 3, 4.5, 6, 10 (the table of §2.4), kn = 1e6 N/m, vn0 = 1 mm/s
/// (δmax = 9e-5 R), dt = 0.002√(m/kn) as in §2.4. Tolerance 1e-3 relative
/// on vt'/vt0, Rω'/(μvn0) and vn'/vn0; 1e-3·(Ψ1 + 4) absolute on the recoil
/// (the sum of the two errors: vs' = vt' + Rω').
/// Measured: vt'/vt0 within 9.6e-5, Rω'/(μvn0) within 3.6e-5, recoil
/// within 1.4e-4, vn'/vn0 = 0.9999997.
#[test]
fn oblique_linear_stick_slip_threshold() {
    let m = disc_mass(R);
    let (kn, mu, vn0) = (1e6, 0.3, 1e-3);
    let dt = 0.002 * (m / kn).sqrt();
    let cmat = format!(
        "model linear property kn {kn:e} ks {:e} fric {mu}",
        kn / 3.0
    );
    for psi in [1.0, 2.0, 3.0, 4.5, 6.0, 10.0f64] {
        let vt0 = psi * mu * vn0;
        let hit = Shot {
            target: Target::Wall,
            cmat: &cmat,
            vn: vn0,
            vt: vt0,
            dt,
            gap0: vn0 * dt * 2.29,
            t_contact: PI * (m / kn).sqrt(),
            after_first: "",
        }
        .run();
        let (vt_x, rw_x) = if psi <= 3.0 {
            (1.0 / 3.0, -4.0 / 3.0 * psi)
        } else {
            (1.0 - 2.0 / psi, -4.0)
        };
        let recoil_x = if psi <= 3.0 { -psi } else { psi - 6.0 };
        let vt = hit.vt / vt0;
        let rw = R * hit.spin / (mu * vn0);
        let recoil = (hit.vt + R * hit.spin) / (mu * vn0);
        let vn = hit.vn / vn0;
        eprintln!(
            "stick/slip Ψ1 {psi}: vt'/vt0 {vt:.6} (theory {vt_x:.6}, rel {:.2e}), \
             Rω'/(μvn0) {rw:.6} (theory {rw_x:.6}, rel {:.2e}), recoil {recoil:.5} \
             (theory {recoil_x:.5}), vn'/vn0 {vn:.7}",
            rel(vt, vt_x),
            rel(rw, rw_x)
        );
        assert!(rel(vt, vt_x) < 1e-3, "Ψ1 {psi}: vt'/vt0 = {vt} vs {vt_x}");
        assert!(
            rel(rw, rw_x) < 1e-3,
            "Ψ1 {psi}: Rω'/(μvn0) = {rw} vs {rw_x}"
        );
        assert!(
            (recoil - recoil_x).abs() < 1e-3 * (psi + 4.0),
            "Ψ1 {psi}: recoil {recoil} vs {recoil_x}"
        );
        assert!(rel(vn, 1.0) < 1e-3, "Ψ1 {psi}: vn'/vn0 = {vn}");
    }
}

// ---------------------------------------------------------------------------
// 5, 6. Rolling resistance (rrlinear), disc on a wall under gravity
// ---------------------------------------------------------------------------

/// Least-squares slope of y(t) over the samples with t in [t1, t2].
fn slope(t: &[f64], y: &[f64], t1: f64, t2: f64) -> f64 {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .filter(|(t, _)| **t >= t1 && **t <= t2)
        .map(|(t, y)| (*t, *y))
        .collect();
    let n = pts.len() as f64;
    assert!(n >= 10.0, "only {n} samples in [{t1}, {t2}]");
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    sxy / sxx
}

/// Test 5. A disc rolling on a flat wall facet with `rrlinear` rolling
/// resistance decelerates at a = (2/3)μ_r g (verification §5.3, [derived];
/// the rrlinear law of reference §6.5: M* = μ_r R̄ Fₙ with R̄ = R for a
/// ball on a facet).
///
/// Derivation (ω counter-clockwise positive, the disc rolling in +x, so
/// ω < 0): the contact point is at −Rŷ from the centre; the friction force
/// F x̂ on the disc gives the moment (−Rŷ) × (F x̂) = R·F; the rolling
/// moment, saturated (it opposes the rotation), is +M*. Then
///   m·a = F,  I·α = R·F + M*,  and rolling without slip v = −Rω, a = −Rα,
/// so −(I/R)·a = R·m·a + M*, i.e. a = −M*/(R(m + I/R²)). With
/// M* = μ_r R·mg (Fₙ = mg: the centre stays at its height) and I = mR²/2:
/// a = −μ_r m g/((3/2)m) = −(2/3)μ_r g. The friction needed is
/// |F| = (2/3)μ_r mg ≤ μ mg, so the disc does not slide for μ ≥ (2/3)μ_r.
///
/// Scene: kn = ks = 1e6 N/m, μ = 0.5, μ_r = 0.05 and 0.1 (a = 0.32700 and
/// 0.65400 m/s², verification §5.3), dp_nratio = dp_sratio = 0.2 (they damp
/// the start transient; in steady rolling the slip and normal rates are
/// zero, so they do not act), gravity 9.81, the disc started at its static
/// overlap with v0 = 1 m/s and ω0 = −v0/(R − δ/2) (rolling; R − δ/2 is the
/// model's lever arm, δ/R = 4e-5), fixed step 0.05√(m/kn), 0.5 s.
/// Measured: a and αR from least-squares slopes of the velocity and spin
/// histories over 0.05–0.5 s. Tolerance 1 % on both; the rolling moment is
/// saturated (`rr_slip` true) and the disc rolls: |v + ωR| < 1e-3·v at the
/// end.
/// Measured: a within 6.8e-6 and αR within 2.7e-5 relative, slip speed
/// 1.7e-5·v, |M| = M* to 1e-6.
#[test]
fn rolling_resistance_decelerates_a_rolling_disc() {
    let m = disc_mass(R);
    let kn = 1e6;
    let d = m * GRAV / kn;
    let dt = 0.05 * (m / kn).sqrt();
    let t_end = 0.5;
    for mu_r in [0.05, 0.1] {
        let s = session();
        run(
            &s,
            &format!(
                "model new
model domain extent -0.1 1.0 -0.1 0.1
model gravity 0 -{GRAV}
model mechanical timestep fix {dt:e}
contact cmat default model rrlinear property kn {kn:e} ks {kn:e} fric 0.5 rr_fric {mu_r} dp_nratio 0.2 dp_sratio 0.2
wall create id 1 vertices -0.05 0 0.95 0
ball create id 1 radius {R:e} position (0,{y:e})
ball attribute density {RHO} velocity-x 1.0 spin {w:e}
history interval 100
ball history name 'v' velocity-x id 1
ball history name 'w' spin id 1
model cycle {n}",
                y = R - d,
                w = -1.0 / (R - 0.5 * d),
                n = (t_end / dt).ceil() as u64,
            ),
        );
        let (t, v) = history(&s, "v");
        let (_, w) = history(&s, "w");
        let a = slope(&t, &v, 0.05, t_end);
        let alpha_r = R * slope(&t, &w, 0.05, t_end);
        let a_x = -2.0 / 3.0 * mu_r * GRAV;
        let (v_end, w_end) = (*v.last().unwrap(), *w.last().unwrap());
        let slip = v_end + w_end * R;
        let rr_slip = contact_prop(&s, "rr_slip");
        let mom = contact_prop(&s, "rr_moment");
        eprintln!(
            "rolling μr {mu_r}: a {a:.6} (theory {a_x:.6}, rel {:.2e}), αR {alpha_r:.6} \
             (rel {:.2e}), v_end {v_end:.5}, slip {slip:.2e}, rr_slip {rr_slip}, \
             |M|/(μr R mg) {:.6}",
            rel(a, a_x),
            rel(-alpha_r, a_x),
            mom.abs() / (mu_r * R * m * GRAV)
        );
        assert!(rel(a, a_x) < 0.01, "μr {mu_r}: a = {a} vs {a_x}");
        assert!(rel(-alpha_r, a_x) < 0.01, "μr {mu_r}: αR = {alpha_r}");
        assert_eq!(rr_slip, 1.0, "μr {mu_r}: rolling moment not saturated");
        assert!(slip.abs() < 1e-3 * v_end, "μr {mu_r}: slip speed {slip}");
    }
}

/// Test 6. A disc at rest on an incline (a wall facet tilted by θ, gravity
/// 9.81) with `rrlinear` stays put iff tanθ ≤ min(μ, μ_r)
/// (verification §5.3, [derived]).
///
/// Statics: at rest the disc has no acceleration and no angular
/// acceleration. Along the slope the friction force must carry the weight's
/// component, F = mg sinθ; the normal force is Fₙ = mg cosθ. About the
/// centre, F acts at the contact point, lever arm R, so the moment balance
/// needs a rolling moment M = F·R = mgR sinθ. The contact can supply
/// F ≤ μFₙ ⇔ tanθ ≤ μ, and M ≤ M* = μ_r R̄ Fₙ with R̄ = R for a ball on a
/// facet (reference §6.5) ⇔ mgR sinθ ≤ μ_r R mg cosθ ⇔ tanθ ≤ μ_r. Both:
/// tanθ ≤ min(μ, μ_r).
/// Above the limit (rigid-body dynamics, verification §5.1 with a rolling
/// moment): if μ < μ_r friction fails first; the sliding friction μFₙ has
/// moment μFₙR < μ_r R Fₙ, so the rolling spring still holds the spin and
/// the disc slides without rolling, a = g(sinθ − μ cosθ). If μ_r < μ the
/// rolling moment fails first and stays at M*; rolling without slip
/// (a = Rα along the slope, F the friction up the slope):
/// m a = mg sinθ − F and I a/R = F R − M*, so adding m a and I a/R²:
/// a(m + I/R²) = mg sinθ − μ_r mg cosθ, a = (2/3)g(sinθ − μ_r cosθ), with
/// friction F = mg(sinθ/3 + (2/3)μ_r cosθ) ≤ μ mg cosθ here.
///
/// Cases: (μ, μ_r) = (0.3, 0.5) and (0.5, 0.3), so min(μ, μ_r) = 0.3 in
/// both, at tanθ = 0.98·0.3 (stays) and 1.02·0.3 (moves). kn = ks = 1e6,
/// dp_nratio = dp_sratio = 0.5, dp_mode 3 (no shear dashpot while sliding,
/// so the sliding friction is μFₙ exactly), fixed step 0.05√(m/kn). The disc
/// is placed at rest at its static normal overlap; the shear force and the
/// rolling moment load up in a damped transient (which may slip a little
/// at 0.98 of the limit), then the test looks at 0.05–0.15 s.
/// Tolerances: stays: the displacement along the slope over 0.05–0.15 s is
/// below 1e-10 m (2e-7 R; the elastic shear deflection at rest is
/// mg sinθ/ks ≈ 6e-9 m) and the speed at 0.15 s below 1e-8 m/s. Moves: the
/// acceleration along the slope over 0.05–0.15 s (least squares on the
/// velocity history) is within 2 % of the value above, and the rotation
/// matches the mode over the window: the distance rolled, −R∫ω dt, is below
/// 1e-3 of the distance moved when sliding and within 1e-3 of it when
/// rolling.
/// Measured: stays: moved exactly 0 over the window (after 1.7e-7 and
/// 2.1e-7 m of slip in the start transient), speed ~1e-19 m/s; moves:
/// sliding a within 4e-12, rolled 1.2e-5 of the distance moved; rolling
/// a within 9.9e-4 (a is the small difference sinθ − μ_r cosθ, about
/// 1/50 of sinθ, so the lever arm R − δ/2 of the model against R in
/// M* = μ_r R Fₙ, δ/2R = 2e-5, is amplified fifty-fold), rolled = moved
/// to 5 digits.
#[test]
fn incline_with_rolling_resistance_holds_below_the_limit() {
    let m = disc_mass(R);
    let kn = 1e6;
    let dt = 0.05 * (m / kn).sqrt();
    let (t1, t2) = (0.05, 0.15);
    let l = 0.02;
    for (mu, mu_r) in [(0.3, 0.5), (0.5, 0.3)] {
        let limit: f64 = f64::min(mu, mu_r);
        for factor in [0.98, 1.02] {
            let th = (factor * limit).atan();
            let (c, sn) = (th.cos(), th.sin());
            let d = R - m * GRAV * c / kn;
            let s = session();
            run(
                &s,
                &format!(
                    "model new
model domain extent -0.03 0.03
model gravity 0 -{GRAV}
model mechanical timestep fix {dt:e}
contact cmat default model rrlinear property kn {kn:e} ks {kn:e} fric {mu} rr_fric {mu_r} dp_nratio 0.5 dp_sratio 0.5 dp_mode 3
wall create id 1 vertices {x0:e} {y0:e} {x1:e} {y1:e}
ball create id 1 radius {R:e} position ({px:e},{py:e})
ball attribute density {RHO}
history interval 1
ball history name 'x' position-x id 1
ball history name 'y' position-y id 1
ball history name 'vx' velocity-x id 1
ball history name 'vy' velocity-y id 1
ball history name 'w' spin id 1
model cycle {n}",
                    x0 = -l * c,
                    y0 = l * sn,
                    x1 = l * c,
                    y1 = -l * sn,
                    px = d * sn,
                    py = d * c,
                    n = (t2 / dt).ceil() as u64,
                ),
            );
            let (t, x) = history(&s, "x");
            let (_, y) = history(&s, "y");
            let (_, vx) = history(&s, "vx");
            let (_, vy) = history(&s, "vy");
            let (_, w) = history(&s, "w");
            // Along the slope (downhill positive).
            let along: Vec<f64> = x.iter().zip(&y).map(|(x, y)| x * c - y * sn).collect();
            let v: Vec<f64> = vx.iter().zip(&vy).map(|(a, b)| a * c - b * sn).collect();
            let k1 = t.iter().position(|&ti| ti >= t1).unwrap();
            let moved = along.last().unwrap() - along[k1];
            let v_end = *v.last().unwrap();
            let w_end = *w.last().unwrap();
            let what = format!("μ {mu} μr {mu_r} tanθ = {factor}·{limit}");
            if factor < 1.0 {
                eprintln!(
                    "incline {what}: stays: moved {moved:.2e} m over {t1}–{t2} s \
                     ({:.2e} m from the start), v_end {v_end:.2e} m/s, ωR {:.2e} m/s",
                    along.last().unwrap() - along[0],
                    w_end * R
                );
                assert!(moved.abs() < 1e-10, "{what}: moved {moved:e} m");
                assert!(v_end.abs() < 1e-8, "{what}: speed {v_end:e}");
            } else {
                let a = slope(&t, &v, t1, t2);
                let (a_x, mode) = if mu < mu_r {
                    (GRAV * (sn - mu * c), "slides")
                } else {
                    (2.0 / 3.0 * GRAV * (sn - mu_r * c), "rolls")
                };
                // Distance rolled over the window, −R∫ω dt (trapezoid on
                // every step; the spin carries an undamped oscillation of the
                // rolling spring at √(2ks/m), so compare integrals, not ends).
                let rolled: f64 = -R
                    * (k1 + 1..t.len())
                        .map(|k| 0.5 * (w[k] + w[k - 1]) * (t[k] - t[k - 1]))
                        .sum::<f64>();
                let spin_err = if mu < mu_r {
                    rolled.abs()
                } else {
                    (rolled - moved).abs()
                };
                eprintln!(
                    "incline {what}: {mode}: moved {moved:.4e} m, rolled {rolled:.4e} m, \
                     a {a:.5} (theory {a_x:.5}, rel {:.2e}), v_end {v_end:.3e}, ωR_end {:.2e}",
                    rel(a, a_x),
                    w_end * R
                );
                assert!(rel(a, a_x) < 0.02, "{what}: a = {a} vs {a_x} ({mode})");
                assert!(
                    spin_err < 1e-3 * moved,
                    "{what}: {mode}, but moved {moved:e} and rolled {rolled:e}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 7. Bad input
// ---------------------------------------------------------------------------

/// Everything a refused command must leave alone: the state hash (bodies,
/// contact rows and forces, time), each contact's model and inheritance
/// flags, the CMAT (serialised) and its listing.
fn snapshot(s: &Session) -> (u64, Vec<(u64, u16, u64)>, String, String) {
    let (hash, contacts, cmat) = {
        let w = s.world();
        (
            w.state_hash(),
            w.contacts()
                .list
                .iter()
                .map(|c| (c.id, c.model, c.inherit))
                .collect(),
            serde_json::to_string(&w.cmat()).unwrap(),
        )
    };
    (
        hash,
        contacts,
        cmat,
        s.command("contact cmat list").unwrap(),
    )
}

/// Test 7. Bad input (issue 6, "Bad input"; the ranges of reference §6.4,
/// ν ∈ (−1, 0.5], G ≥ 0, rr_fric ≥ 0, hz_alpha > 1, restitution e ∈ (0, 1]):
/// each command is an Err whose message names the property (or the
/// restitution argument `e`), and the model is unchanged — state hash,
/// contacts' models and inheritance flags, CMAT and `contact cmat list` —
/// both for CMAT slots and for existing contacts (a line whose first
/// property is valid and second is not changes nothing). The boundary
/// values (ν = 0.5, ν = −0.99, hz_alpha = 1.01, e = 1, rr_fric = 0) are
/// accepted.
#[test]
fn bad_input_is_refused_and_changes_nothing() {
    let s = session();
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
contact cmat default type 'ball-ball' model hertz property hz_shear 3e10 hz_poiss 0.25 fric 0.3
contact cmat default type 'ball-facet' model rrlinear property kn 1e6 ks 1e6 fric 0.3 rr_fric 0.1
wall create id 1 vertices -0.005 0 0.005 0
ball create id 1 radius {R:e} position (0,{y:e})
ball create id 2 radius {R:e} position ({x2:e},{y:e})
ball attribute density {RHO}
ball fix velocity spin
model cycle 3",
            y = R - 1e-6,
            x2 = 2.0 * R - 1e-6,
        ),
    );
    {
        let w = s.world();
        let active = w.contacts().list.iter().filter(|c| c.active).count();
        assert_eq!(active, 3, "expected a disc–disc and two disc–wall contacts");
    }
    let before = snapshot(&s);
    let bb = "range contact type 'ball-ball'";
    let bf = "range contact type 'ball-facet'";
    let cases: Vec<(String, &str)> = vec![
        // CMAT slots.
        (
            "contact cmat default model hertz property hz_poiss 0.6".into(),
            "hz_poiss",
        ),
        (
            "contact cmat default model hertz property hz_poiss -1".into(),
            "hz_poiss",
        ),
        (
            "contact cmat default model hertz property hz_poiss -1.5".into(),
            "hz_poiss",
        ),
        (
            "contact cmat default model hertz property hz_shear -3e9".into(),
            "hz_shear",
        ),
        (
            "contact cmat default model hertz property hz_alpha 1".into(),
            "hz_alpha",
        ),
        (
            "contact cmat default model hertz property hz_alpha 0.5".into(),
            "hz_alpha",
        ),
        (
            "contact cmat default model hertz property fric 0.2 hz_poiss 0.7".into(),
            "hz_poiss",
        ),
        (
            "contact cmat default model rrlinear property rr_fric -0.1".into(),
            "rr_fric",
        ),
        (
            "contact cmat add model hertz property hz_alpha 0.9 range id 1".into(),
            "hz_alpha",
        ),
        (
            "contact cmat default model hertz method restitution e 0".into(),
            "restitution e",
        ),
        (
            "contact cmat default model hertz method restitution e 1.5".into(),
            "restitution e",
        ),
        (
            "contact cmat default model hertz method restitution e -0.3".into(),
            "restitution e",
        ),
        (
            "contact cmat default model linear method restitution e 0".into(),
            "restitution e",
        ),
        (
            "contact cmat default model linear method restitution e 1.2".into(),
            "restitution e",
        ),
        (
            "contact cmat default model rrlinear method restitution e 2".into(),
            "restitution e",
        ),
        // Existing contacts.
        (format!("contact property hz_poiss 0.7 {bb}"), "hz_poiss"),
        (format!("contact property hz_poiss -1 {bb}"), "hz_poiss"),
        (format!("contact property hz_shear -1 {bb}"), "hz_shear"),
        (format!("contact property hz_alpha 1.0 {bb}"), "hz_alpha"),
        (
            format!("contact property fric 0.9 hz_alpha 0.8 {bb}"),
            "hz_alpha",
        ),
        (format!("contact property rr_fric -0.2 {bf}"), "rr_fric"),
        (
            format!("contact property fric 0.9 rr_fric -0.2 {bf}"),
            "rr_fric",
        ),
        (
            format!("contact method restitution e 0 {bb}"),
            "restitution e",
        ),
        (
            format!("contact method restitution e 1.01 {bb}"),
            "restitution e",
        ),
        (
            format!("contact method restitution e -1 {bf}"),
            "restitution e",
        ),
        (
            format!("contact method restitution e 0 {bf}"),
            "restitution e",
        ),
    ];
    for (cmd, name) in &cases {
        let err = match s.command(cmd) {
            Ok(out) => panic!("`{cmd}` was accepted: {out}"),
            Err(e) => e.to_string(),
        };
        eprintln!("bad input `{cmd}`: {err}");
        assert!(
            err.contains(name),
            "`{cmd}`: the error does not name {name}: {err}"
        );
        assert!(
            snapshot(&s) == before,
            "`{cmd}` changed the model although it was refused"
        );
    }
    // The boundary values are accepted.
    for cmd in [
        "contact cmat default model hertz property hz_poiss 0.5 hz_alpha 1.01 method restitution e 1",
        "contact cmat default model hertz property hz_poiss -0.99 hz_shear 0",
        "contact cmat default model rrlinear property rr_fric 0 method restitution e 1",
        "contact property hz_poiss 0.5 hz_alpha 1.01 range contact type 'ball-ball'",
        "contact method restitution e 1 range contact type 'ball-ball'",
        "contact property rr_fric 0 range contact type 'ball-facet'",
    ] {
        if let Err(e) = s.command(cmd) {
            panic!("`{cmd}` was refused: {e}");
        }
    }
    let k = s
        .world()
        .contacts()
        .list
        .iter()
        .position(|c| c.kind == ContactKind::BallBall)
        .unwrap();
    let prop = |name: &str| eval_f64(&s, &format!("contact.list()[{k}].prop(\"{name}\")"));
    assert_eq!(prop("hz_poiss"), 0.5);
    assert_eq!(prop("hz_alpha"), 1.01);
    assert_eq!(prop("dp_nratio"), 0.0);
}

/// A Poisson's ratio given as a ball property (inherited by `hertz`) that
/// the model refuses is an error naming it when cycling starts, not a
/// silently clamped value.
#[test]
fn refused_inherited_poisson_ratio_is_reported() {
    let s = session();
    run(
        &s,
        "model new
model domain extent -1 1
contact cmat default model hertz property hz_shear 1e8
ball create id 1 radius 0.1 position (-0.1,0)
ball create id 2 radius 0.1 position (0.095,0)
ball attribute density 1000
ball property hz_shear 1e8 hz_poiss 2.0",
    );
    let e = s.command("model cycle 1").unwrap_err().to_string();
    assert!(e.contains("hz_poiss") && e.contains("inherited"), "{e}");
    assert_eq!(s.world().step(), 0);
}

/// Hertz inheritance of G and ν as a pair (reference §5.5): the contact's
/// (G, ν) must be the one material whose effective moduli E* = G/(1−ν)
/// (per end, halved sum) and G* = G/(2(2−ν)) equal those of the two ends,
/// E* = 1/[(1−ν₁)/(2G₁) + (1−ν₂)/(2G₂)], G* = 1/[(2−ν₁)/G₁ + (2−ν₂)/G₂].
/// Cases: two balls of different materials; ends giving only G (the
/// contact's ν = 0.2 stands for both ends: ν kept, G the harmonic mean);
/// one material (unchanged); a ball against a facet with wall properties.
#[test]
fn hertz_inherits_shear_modulus_and_poisson_ratio_as_a_pair() {
    let cases: [(&str, f64, f64, f64, f64); 4] = [
        ("two materials", 3e10, 1e9, 0.25, 0.4),
        ("moduli only", 3e10, 1e9, f64::NAN, f64::NAN),
        ("one material", 2e9, 2e9, 0.3, 0.3),
        ("facet", 3e10, 5e9, 0.1, -0.5),
    ];
    for (what, g1, g2, n1, n2) in cases {
        let s = session();
        let facet = what == "facet";
        let nu_prop = |n: f64| {
            if n.is_nan() {
                String::new()
            } else {
                format!(" hz_poiss {n}")
            }
        };
        let second = if facet {
            format!(
                "wall create id 1 vertices -0.5 -0.1 0.5 -0.1\nwall property hz_shear {g2:e}{}",
                nu_prop(n2)
            )
        } else {
            format!(
                "ball create id 2 radius 0.1 position (0.199,0)\nball property hz_shear {g2:e}{} range id 2",
                nu_prop(n2)
            )
        };
        run(
            &s,
            &format!(
                "model domain extent -1 1
contact cmat default model hertz property hz_poiss 0.2 fric 0.3
ball create id 1 radius 0.1 position (0,0)
ball property hz_shear {g1:e}{} range id 1
{second}
ball attribute density 1000
model mechanical timestep fix 1e-7
model cycle 1",
                nu_prop(n1)
            ),
        );
        let g = eval_f64(&s, "contact.list()[0].prop(\"hz_shear\")");
        let nu = eval_f64(&s, "contact.list()[0].prop(\"hz_poiss\")");
        let (n1, n2) = if n1.is_nan() { (0.2, 0.2) } else { (n1, n2) };
        let es = 1.0 / ((1.0 - n1) / (2.0 * g1) + (1.0 - n2) / (2.0 * g2));
        let gs = 1.0 / ((2.0 - n1) / g1 + (2.0 - n2) / g2);
        assert!(
            rel(g / (1.0 - nu), es) <= 1e-13,
            "{what}: E* of G {g:e}, nu {nu}"
        );
        assert!(
            rel(g / (2.0 * (2.0 - nu)), gs) <= 1e-13,
            "{what}: G* of G {g:e}, nu {nu}"
        );
        match what {
            "moduli only" => {
                assert!((nu - 0.2).abs() <= 1e-14, "{what}: nu {nu}");
                assert!(
                    rel(g, 2.0 * g1 * g2 / (g1 + g2)) <= 1e-13,
                    "{what}: G {g:e}"
                );
            }
            "one material" => {
                assert!(rel(g, g1) <= 1e-14 && (nu - n1).abs() <= 1e-14, "{what}");
            }
            _ => assert!(nu > n1.min(n2) && nu < n1.max(n2), "{what}: nu {nu}"),
        }
    }
}
