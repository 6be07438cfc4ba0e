//! `burgerfcap`, the liquid bridge–Burgers model (`plugins/burgerfcap`),
//! against the thesis's formulas (§4.2.2, eqs. 68–73, appendix A): the
//! two-ball check of Fig. 4.28 with the published law (`cap_compat 0`) and
//! appendix A's code (`cap_compat 1`), bridges forming at `cap_dcreate`
//! without a CMAT proximity, and, without surface tension, bit-identical
//! forces and motion to the built-in `burger`.

use crate::common::{cmd, eval_f64, rel, run, session};
use crate::support::{ball_bits, bb_contact, libs, load_line, prop, BUR};
use rpfc::model::contact::ContactKind;
use rpfc::model::World;
use rpfc::script::Session;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------
// The thesis's two-ball check (Fig. 4.28)
// ---------------------------------------------------------------------------

/// Named force part of a plugin contact (normal component).
fn part(w: &World, i: usize, name: &str) -> f64 {
    let p = w.registry().get(w.contacts().list[i].model as usize).get();
    assert!(
        !p.force_parts().is_empty(),
        "contact {i} has no named force parts"
    );
    let k = p
        .force_parts()
        .iter()
        .position(|f| *f == name)
        .unwrap_or_else(|| panic!("no force part {name}"));
    let c = rpfc::model::budget::part_input(&w.contacts().list[i]);
    p.force_part(w.contacts().row(i), &c, k)
        .expect("force_part")[0]
}

/// Surface tension of the bridge scenes (water, N/m) and layer factor φ.
const GAMMA: f64 = 0.072;
const PHI: f64 = 0.05;

/// The data of a liquid bridge.
#[derive(Clone, Copy, Debug)]
struct Bridge {
    v: f64,
    dcreate: f64,
    dbreak: f64,
    f0: f64,
    lambda: f64,
}

impl Bridge {
    /// Eq. 72 below rupture: f0 at gap ≤ 0, f0·exp(−gap/λ) apart (0 for λ = 0).
    fn force(&self, gap: f64) -> f64 {
        if gap <= 0.0 {
            self.f0
        } else if self.lambda > 0.0 {
            self.f0 * (-gap / self.lambda).exp()
        } else {
            0.0
        }
    }
}

/// `cap_compat 0`, the published law (thesis eqs. 68–73; `help burgerfcap`):
/// V = Σ (4/3)πR³((1+φ)³ − 1) over the balls, dcreate = φ(R1+R2),
/// f0 = −2πγ cosθ √(R1R2), dbreak = (1 + θ/2)V^(1/3),
/// λ = (0.9/√2)√V·max(R1/R2, R2/R1)^(−1/2)·(1/R1 + 1/R2)^(1/2). Against a
/// facet (`r2 == 0`) the mirror image: R2 = R1 in f0 and λ, V from the
/// ball's own layer, dcreate = φR1 (the plugin's documented rule).
fn bridge_published(r1: f64, r2: f64, theta_deg: f64) -> Bridge {
    let th = theta_deg * PI / 180.0;
    let layer = |r: f64| 4.0 / 3.0 * PI * r.powi(3) * ((1.0 + PHI).powi(3) - 1.0);
    let (a, b, v, dcreate) = if r2 > 0.0 {
        (r1, r2, layer(r1) + layer(r2), PHI * (r1 + r2))
    } else {
        (r1, r1, layer(r1), PHI * r1)
    };
    Bridge {
        v,
        dcreate,
        dbreak: (1.0 + th / 2.0) * v.powf(1.0 / 3.0),
        f0: -2.0 * PI * GAMMA * th.cos() * (a * b).sqrt(),
        lambda: 0.9 / 2f64.sqrt()
            * v.sqrt()
            * (a / b).max(b / a).powf(-0.5)
            * (1.0 / a + 1.0 / b).sqrt(),
    }
}

/// `cap_compat 1`, appendix A's `TWOD` code as documented by the plugin:
/// V = Σ πR²(φ² + 2φ) (an area), dcreate = φ(R1+R2), dbreak = V^(1/3) (no
/// contact angle), f0 = −2πγ√(R1R2), λ = 0.9·√(V(1/R1 + 1/R2)·max(R1/R2,
/// R2/R1)/2) (the ratio to the power +1/2); facet: V from the ball,
/// dcreate = φR1, f0 = −2πγ√R1, λ = 0.
fn bridge_appendix_a(r1: f64, r2: f64) -> Bridge {
    let area = |r: f64| PI * r * r * (PHI * PHI + 2.0 * PHI);
    if r2 > 0.0 {
        let v = area(r1) + area(r2);
        Bridge {
            v,
            dcreate: PHI * (r1 + r2),
            dbreak: v.powf(1.0 / 3.0),
            f0: -2.0 * PI * GAMMA * (r1 * r2).sqrt(),
            lambda: 0.9 * (v * (1.0 / r1 + 1.0 / r2) * (r1 / r2).max(r2 / r1) / 2.0).sqrt(),
        }
    } else {
        let v = area(r1);
        Bridge {
            v,
            dcreate: PHI * r1,
            dbreak: v.powf(1.0 / 3.0),
            f0: -2.0 * PI * GAMMA * r1.sqrt(),
            lambda: 0.0,
        }
    }
}

/// One case of the two-ball check.
#[derive(Clone, Copy, Debug)]
struct CapCase {
    name: &'static str,
    /// Radius of the fixed ball (the moving ball against a facet).
    r1: f64,
    /// Radius of the moving ball; 0: the moving ball r1 against a facet.
    r2: f64,
    theta: f64,
    compat: bool,
    /// `cap_compat 1`: store a property again at the first step below
    /// dcreate, so the contact is validated there (as PFC validates at the
    /// start of a cycle command; `help burgerfcap` item 5).
    revalidate: bool,
}

/// What one step left in the contact.
#[derive(Clone, Copy, Debug, Default)]
struct Rec {
    phase: u8,
    exists: bool,
    /// The contact's gap (the gap from the positions when it does not exist).
    gap: f64,
    fn_: f64,
    active: bool,
    state: bool,
    cap: f64,
    bur: f64,
    /// Fn of the built-in `burger` at the same step (compat 0 only).
    reference: f64,
}

/// The scene: fixed ball 1 at the origin, moving ball 2 above it (or ball
/// 2 above a horizontal facet at y = 0), initial gap `g0`, fixed timestep
/// 1e-6 s, all velocities prescribed (`ball fix velocity spin`).
fn cap_scene(c: &CapCase, cmat: &str, g0: f64) -> Session {
    let s = session();
    let bodies = if c.r2 > 0.0 {
        format!(
            "ball create id 1 radius {:e} position (0,0)\nball create id 2 radius {:e} position (0,{:e})",
            c.r1,
            c.r2,
            c.r1 + c.r2 + g0
        )
    } else {
        format!(
            "wall create id 1 vertices -0.04 0 0.04 0\nball create id 2 radius {:e} position (0,{:e})",
            c.r1,
            c.r1 + g0
        )
    };
    run(
        &s,
        &format!(
            "{}
model new
model domain extent -0.05 0.05
model mechanical timestep fix 1e-6
{cmat}
{bodies}
ball attribute density 1000
ball fix velocity spin",
            load_line(&libs().burgerfcap)
        ),
    );
    s
}

/// The contact of the scene, if it exists.
fn the_contact(w: &World) -> Option<usize> {
    bb_contact(w, 1, 2).or_else(|| {
        w.contacts()
            .list
            .iter()
            .position(|c| c.kind == ContactKind::BallFacet)
    })
}

/// The gap from the positions (for driving the phases).
fn geometric_gap(w: &World, c: &CapCase) -> f64 {
    let i2 = w.balls().id.iter().position(|&id| id == 2).unwrap();
    let p2 = w.balls().pos[i2];
    if c.r2 > 0.0 {
        p2.length() - c.r1 - c.r2
    } else {
        p2.y - c.r1
    }
}

/// Runs one case: approach from 3·dcreate to an overlap of three approach
/// steps (dcreate/25 each), hold 20 steps, separate (dbreak/80 per step)
/// to 1.25·dbreak; returns the records and the bridge data of the row.
fn run_cap_case(c: &CapCase) -> (Vec<Rec>, f64, f64) {
    let e = if c.compat {
        bridge_appendix_a(c.r1, c.r2)
    } else {
        bridge_published(c.r1, c.r2, c.theta)
    };
    let g0 = 3.0 * e.dcreate;
    let cap = format!(
        "cap_phi {PHI} cap_sten {GAMMA} cap_theta {} cap_compat {} bur_mode {}",
        c.theta, c.compat as u8, c.compat as u8
    );
    let prox = format!("proximity {:e}", 4.0 * e.dcreate);
    let s = cap_scene(
        c,
        &format!("contact cmat default model burgerfcap property {BUR} {cap} {prox}"),
        g0,
    );
    let reference = (!c.compat).then(|| {
        cap_scene(
            c,
            &format!("contact cmat default model burger property {BUR} {prox}"),
            g0,
        )
    });
    let dt = 1e-6;
    let set_vy = |v: f64| {
        let line = format!("ball attribute velocity-y {v:e} range id 2");
        cmd(&s, &line);
        if let Some(r) = &reference {
            cmd(r, &line);
        }
    };
    let mut recs = Vec::new();
    let mut revalidated = false;
    let mut step = |phase: u8, recs: &mut Vec<Rec>| -> f64 {
        cmd(&s, "model cycle 1");
        let ref_fn = reference.as_ref().map(|r| {
            cmd(r, "model cycle 1");
            let w = r.world();
            the_contact(&w)
                .map(|i| w.contacts().list[i].fn_)
                .unwrap_or(0.0)
        });
        let w = s.world();
        let mut rec = Rec {
            phase,
            reference: ref_fn.unwrap_or(f64::NAN),
            ..Rec::default()
        };
        if let Some(i) = the_contact(&w) {
            let ct = &w.contacts().list[i];
            rec = Rec {
                exists: true,
                gap: ct.gap,
                fn_: ct.fn_,
                active: ct.active,
                state: prop(&w, i, "cap_state") != 0.0,
                cap: part(&w, i, "capillary"),
                bur: part(&w, i, "burger"),
                ..rec
            };
        }
        let g = geometric_gap(&w, c);
        if !rec.exists {
            rec.gap = g;
        }
        drop(w);
        if c.revalidate && !revalidated && rec.exists && rec.gap < e.dcreate {
            cmd(&s, "contact property cap_compat 1");
            revalidated = true;
        }
        recs.push(rec);
        g
    };
    let h_a = e.dcreate / 25.0;
    set_vy(-h_a / dt);
    while step(0, &mut recs) > -3.0 * h_a {
        assert!(recs.len() < 1000, "{}: approach never ends", c.name);
    }
    set_vy(0.0);
    for _ in 0..20 {
        step(1, &mut recs);
    }
    // c.force_part("capillary") from a script is the part read here.
    let fp = eval_f64(&s, "contact.list()[0].force_part(\"capillary\").x");
    assert_eq!(fp, recs.last().unwrap().cap, "{}: c.force_part", c.name);
    let (dc, db) = {
        let w = s.world();
        let i = the_contact(&w).unwrap();
        (prop(&w, i, "cap_dcreate"), prop(&w, i, "cap_dbreak"))
    };
    set_vy(e.dbreak / 80.0 / dt);
    while step(2, &mut recs) < 1.25 * e.dbreak {
        assert!(recs.len() < 2000, "{}: separation never ends", c.name);
    }
    (recs, dc, db)
}

/// Checks one case against the formulas; returns a summary line.
fn check_cap_case(c: &CapCase) -> String {
    let (recs, dc, db) = run_cap_case(c);
    let e = if c.compat {
        bridge_appendix_a(c.r1, c.r2)
    } else {
        bridge_published(c.r1, c.r2, c.theta)
    };
    let n = c.name;
    // The row's creation and rupture distances are the formulas'.
    assert!(
        rel(dc, e.dcreate) <= 1e-12,
        "{n}: cap_dcreate {dc:e} vs {:e}",
        e.dcreate
    );
    assert!(
        rel(db, e.dbreak) <= 1e-12,
        "{n}: cap_dbreak {db:e} vs {:e}",
        e.dbreak
    );
    assert!(db > 1.5 * dc, "{n}: no room for hysteresis");
    let mut max_err: f64 = 0.0;
    let mut formed: Option<f64> = None;
    let mut bridged_after_reval = false;
    let (mut broke_at, mut last_bridged) = (None, None);
    let mut hyst_a = Vec::new();
    let mut hyst_s = Vec::new();
    for (k, r) in recs.iter().enumerate() {
        let tag = format!("{n}: step {} (phase {}, gap {:e})", k + 1, r.phase, r.gap);
        // The contact exists from the start (proximity) and may be deleted
        // only when its gap is beyond rupture.
        assert!(
            r.exists || (r.phase == 2 && r.gap > db),
            "{tag}: no contact"
        );
        let g = r.gap;
        // The total is the Burgers part plus the capillary part.
        let sum = if r.cap == 0.0 { r.bur } else { r.bur + r.cap };
        assert_eq!(
            r.fn_.to_bits(),
            if r.active { sum } else { 0.0 }.to_bits(),
            "{tag}: Fn = bur + cap"
        );
        if !c.compat {
            // The Burgers part is the built-in burger's, bit for bit.
            assert_eq!(
                r.bur.to_bits(),
                r.reference.to_bits(),
                "{tag}: Burgers part vs burger"
            );
        }
        let in_hyst = g > dc && g < db;
        if r.phase == 0 && g >= dc {
            // Approaching above dcreate: no force, no bridge.
            assert!(
                !r.active && r.fn_ == 0.0 && !r.state,
                "{tag}: force above dcreate"
            );
            if in_hyst {
                hyst_a.push((g, r.fn_, r.cap, r.active));
            }
            continue;
        }
        if !c.compat && formed.is_none() && g < dc {
            // The bridge forms at the first step with gap < dcreate.
            formed = Some(g);
            assert!(k > 0 && recs[k - 1].gap >= dc, "{tag}");
        }
        let bridged_expected = if c.compat {
            // Rule 5: the state is set only at a validation below dcreate.
            bridged_after_reval && (g <= 0.0 || g < db)
        } else {
            formed.is_some() && g <= db
        };
        if c.compat && g < dc && r.phase == 0 && !bridged_after_reval {
            // Appendix A's force without the state below dcreate.
            assert!(
                !r.state && r.active,
                "{tag}: compat, below dcreate, not validated"
            );
            if c.revalidate {
                bridged_after_reval = true; // from the next step on
            }
        } else if bridged_expected {
            assert!(r.state && r.active, "{tag}: bridged expected");
        } else if c.compat && g <= dc {
            assert!(r.active && !r.state, "{tag}: compat active below dcreate");
        } else {
            // Beyond rupture (or never bridged): nothing, contact inactive.
            assert!(
                !r.active && r.fn_ == 0.0 && !r.state && r.cap == 0.0,
                "{tag}: after rupture"
            );
            if r.phase == 2 && broke_at.is_none() {
                broke_at = Some(g);
            }
            continue;
        }
        // Active: the capillary part follows eq. 72.
        let want = e.force(g);
        if want == 0.0 {
            assert_eq!(r.cap, 0.0, "{tag}");
        } else {
            let err = rel(r.cap, want);
            max_err = max_err.max(err);
            assert!(
                err <= 1e-10,
                "{tag}: capillary {:e} vs {want:e} ({err:e})",
                r.cap
            );
        }
        if g <= 0.0 {
            assert!(r.bur > 0.0, "{tag}: compressive Burgers part in contact");
        } else if !c.compat {
            assert_eq!(r.bur, 0.0, "{tag}: no Burgers part while apart");
        }
        if r.phase == 2 && g > 0.0 {
            last_bridged = Some(g);
            if in_hyst {
                hyst_s.push((g, r.fn_, r.cap, r.active));
            }
        }
    }
    let bridges = !c.compat || c.revalidate;
    if bridges {
        // Ruptured at the first step beyond dbreak; hysteresis: at gaps in
        // (dcreate, dbreak) no force approaching, attraction separating.
        let (lb, ba) = (last_bridged.unwrap(), broke_at.unwrap());
        assert!(
            lb <= db && ba > db,
            "{n}: rupture between {lb:e} and {ba:e}, dbreak {db:e}"
        );
        assert!(
            !hyst_a.is_empty() && !hyst_s.is_empty(),
            "{n}: no hysteresis samples"
        );
        assert!(hyst_a.iter().all(|p| p.1 == 0.0 && p.2 == 0.0 && !p.3));
        // Separating: bridged (active) with an attraction (none for λ = 0).
        assert!(hyst_s
            .iter()
            .all(|p| p.3 && (p.2 < 0.0 || (e.lambda == 0.0 && p.2 == 0.0))));
    } else {
        // No validation below dcreate: no state, no force beyond dcreate.
        assert!(
            recs.iter().all(|r| !r.state),
            "{n}: bridged without validation"
        );
        assert!(recs
            .iter()
            .filter(|r| r.phase == 2 && r.gap > dc)
            .all(|r| r.fn_ == 0.0));
    }
    let nan = (f64::NAN, f64::NAN, f64::NAN, false);
    let (ga, fa, _, _) = hyst_a.first().copied().unwrap_or(nan);
    let (gs, fs, _, _) = hyst_s
        .iter()
        .min_by(|a, b| (a.0 - ga).abs().total_cmp(&(b.0 - ga).abs()))
        .copied()
        .unwrap_or(nan);
    format!(
        "{n}: V {:.5e}, dcreate {:.5e}, dbreak {:.5e}, f0 {:.5e} N, lambda {:.5e}; {} steps; formed at gap {:?}; \
         max rel err {max_err:.1e}; rupture after gap {:?}, first zero at {:?}; hysteresis: approach F({ga:.4e}) = {fa:e}, \
         separation F({gs:.4e}) = {fs:.5e}",
        e.v,
        e.dcreate,
        e.dbreak,
        e.f0,
        e.lambda,
        recs.len(),
        formed,
        last_bridged,
        broke_at
    )
}

/// Thesis Fig. 4.28's two-ball check of `burgerfcap` (issue: plugins,
/// item 7): the lower body fixed, the upper ball pushed down then pulled
/// back at prescribed velocities, Fn recorded against the gap every step.
/// `cap_compat 0` (equal radii; unequal radii with θ = 20°; a ball on a
/// facet with θ = 20°): zero force approaching above dcreate = φ(R1+R2)
/// (facet φR1); the bridge forms at the first step below it; apart, Fn =
/// f0·e^(−gap/λ) to 1e-10; touching, Fn = Burgers part (bit-identical to
/// the built-in `burger` in a twin scene) + f0; separating, the
/// attraction follows f0·e^(−gap/λ) up to dbreak and is zero with the
/// contact inactive beyond; hysteresis at equal gaps. `cap_compat 1`
/// (appendix A's TWOD formulas; θ = 30° given and ignored; bur_mode 1):
/// the same with the contact validated at its first step below dcreate
/// (each step here is a cycle command of its own, which validates; see
/// [`appendix_a_bridges_form_when_a_cycle_command_validates`] for one
/// long command).
#[test]
fn burgerfcap_two_ball_check_follows_the_thesis() {
    let r = 1e-3;
    let cases = [
        CapCase {
            name: "equal radii",
            r1: r,
            r2: r,
            theta: 0.0,
            compat: false,
            revalidate: false,
        },
        CapCase {
            name: "unequal radii, theta 20",
            r1: r,
            r2: 2.5 * r,
            theta: 20.0,
            compat: false,
            revalidate: false,
        },
        CapCase {
            name: "ball-facet, theta 20",
            r1: r,
            r2: 0.0,
            theta: 20.0,
            compat: false,
            revalidate: false,
        },
        CapCase {
            name: "compat 1, equal radii",
            r1: r,
            r2: r,
            theta: 30.0,
            compat: true,
            revalidate: true,
        },
        CapCase {
            name: "compat 1, unequal radii",
            r1: r,
            r2: 2.5 * r,
            theta: 30.0,
            compat: true,
            revalidate: true,
        },
        CapCase {
            name: "compat 1, ball-facet",
            r1: r,
            r2: 0.0,
            theta: 30.0,
            compat: true,
            revalidate: true,
        },
    ];
    for c in &cases {
        eprintln!("two-ball {}", check_cap_case(c));
    }
}

/// The spatial search creates contacts out to the model's creation
/// distance (the ABI's `creation_distance`): with no CMAT `proximity` and
/// `cap_dcreate` three times the search margin (φ = 0.3, radius 1 mm:
/// dcreate = 6e-4 against the margin 0.2·r = 2e-4), the bridge between two
/// balls, and between a ball and a facet (dcreate = Rφ, the ball's own
/// layer: 1.5 times the margin), forms on the step the gap first falls
/// below dcreate (ball 2 approaches at 1 m/s, 1e-6 m per step).
#[test]
fn bridges_form_at_cap_dcreate_without_a_cmat_proximity() {
    for r2 in [1e-3, 0.0] {
        let c = CapCase {
            name: "creation distance",
            r1: 1e-3,
            r2,
            theta: 0.0,
            compat: false,
            revalidate: false,
        };
        let s = cap_scene(
            &c,
            &format!(
                "contact cmat default model burgerfcap property {BUR} cap_phi 0.3 cap_sten 0.072"
            ),
            1.5e-3,
        );
        cmd(&s, "ball attribute velocity-y -1 range id 2");
        let dcreate = 0.3 * (c.r1 + c.r2);
        let mut formed = None;
        for _ in 0..2000 {
            cmd(&s, "model cycle 1");
            let w = s.world();
            if let Some(i) = the_contact(&w) {
                if prop(&w, i, "cap_state") != 0.0 {
                    formed = Some((w.contacts().list[i].gap, prop(&w, i, "cap_dcreate")));
                    break;
                }
            }
        }
        let (gap, d) = formed.unwrap_or_else(|| panic!("r2 {r2}: no bridge"));
        assert!((d - dcreate).abs() <= 1e-15, "r2 {r2}: cap_dcreate {d}");
        assert!(
            gap < dcreate && gap > dcreate - 1.0001e-6,
            "r2 {r2}: the bridge formed at gap {gap:e}, dcreate {dcreate:e}"
        );
    }
}

// ---------------------------------------------------------------------------
// Without surface tension: the built-in burger
// ---------------------------------------------------------------------------

/// Ball 1 (R = 1 mm) fixed at the origin; the free ball 2 (R = 1 mm,
/// density 2650, damping 0.3) starts 20 µm above it moving (0.05, −0.1)
/// m/s with an applied force of −1 N (approach, then hold under the
/// load: Burgers creep with sliding), then +2 N (separation).
fn equivalence_scene(model: &str, props: &str, ts: &str) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "{}
model new
model domain extent -0.01 0.01
model gravity 0 -9.81
model mechanical timestep {ts}
contact cmat default model {model} property {BUR} {props}
ball create id 1 radius 1e-3 position (0,0)
ball create id 2 radius 1e-3 position (0,2.00002e-3)
ball attribute density 2650 damp 0.3
ball fix velocity spin range id 1
ball attribute velocity (0.05,-0.1) force-applied-y -1 range id 2",
            load_line(&libs().burgerfcap)
        ),
    );
    s
}

/// `help burgerfcap`: "with cap_sten 0 the forces are burger's exactly".
/// Over an approach/hold/separation history of a free ball on a fixed one,
/// burgerfcap (`cap_sten 0`, `cap_phi 0.05`, default mode) and the
/// built-in `burger` with the same properties give, at every step,
/// bit-identical Fn, Fs, ball positions, velocities, spins and automatic
/// timesteps, for `bur_scheme 0` and `1` (the separation is stopped at a
/// gap of 0.1 mm, before the built-in contact leaves the search reach: an
/// existing contact adds its stiffness to the automatic timestep, and the
/// bridge keeps the burgerfcap contact alive longer, to dbreak). Likewise
/// `cap_compat 1` with `cap_sten 0`, `cap_phi 0` and a fixed timestep
/// (2e-5 s; appendix A's timestep stiffness differs), there also with the
/// same contact activity, for both schemes.
#[test]
fn burgerfcap_without_surface_tension_is_builtin_burger() {
    for (scheme, compat) in [(0, false), (1, false), (0, true), (1, true)] {
        let (ts, extra) = if compat {
            ("fix 2e-5", "cap_compat 1 cap_phi 0 cap_sten 0")
        } else {
            ("automatic", "cap_phi 0.05 cap_sten 0")
        };
        let a = equivalence_scene("burger", &format!("bur_scheme {scheme}"), ts);
        let b = equivalence_scene("burgerfcap", &format!("bur_scheme {scheme} {extra}"), ts);
        let (mut touching, mut slipping, mut bridged_only) = (0, 0, 0);
        let (mut phase, mut k) = (0, 0);
        let gap_of = |w: &World| w.balls().pos[1].length() - 2e-3;
        loop {
            k += 1;
            if phase == 0 && k == 400 {
                for s in [&a, &b] {
                    cmd(s, "ball attribute force-applied-y 2 range id 2");
                }
                phase = 1;
            }
            for s in [&a, &b] {
                cmd(s, "model cycle 1");
            }
            let (wa, wb) = (a.world(), b.world());
            let tag = format!("scheme {scheme}, compat {compat}, step {k}");
            assert_eq!(wb.dt().to_bits(), wa.dt().to_bits(), "{tag}: dt");
            assert_eq!(ball_bits(&wb), ball_bits(&wa), "{tag}: balls");
            let ca = bb_contact(&wa, 1, 2).map(|i| &wa.contacts().list[i]);
            let cb = bb_contact(&wb, 1, 2).map(|i| &wb.contacts().list[i]);
            let f = |c: Option<&rpfc::model::contact::Contact>| {
                c.map(|c| (c.fn_.to_bits(), c.fs.to_bits(), c.active))
                    .unwrap_or((0, 0, false))
            };
            let ((fna, fsa, act_a), (fnb, fsb, act_b)) = (f(ca), f(cb));
            assert_eq!((fnb, fsb), (fna, fsa), "{tag}: Fn, Fs");
            if compat {
                assert_eq!(act_b, act_a, "{tag}: activity");
            } else if act_b && !act_a {
                bridged_only += 1;
            }
            if act_a {
                touching += 1;
                let c = ca.unwrap();
                if rel(c.fs.abs(), 0.3 * c.fn_) < 1e-12 {
                    slipping += 1;
                }
            }
            let g = gap_of(&wa);
            if phase == 1 && (g > 1e-4 || k > 3000) {
                break;
            }
        }
        eprintln!(
            "burger = burgerfcap (cap_sten 0), scheme {scheme}, compat {compat}, timestep {ts}: {k} steps bit-identical, \
             {touching} touching, {slipping} sliding, {bridged_only} bridged apart with zero force"
        );
        assert!(touching > 100 && slipping > 0, "history too short");
        assert!(k < 3000, "no separation");
    }
}

/// `cap_compat 1` follows appendix A's `validate()`: the bridge state is
/// set only where PFC validates a contact (its creation, a property change,
/// the start of each cycle command) and the gap is at most dcreate. A
/// contact created beyond dcreate that approaches within it during one
/// `model cycle` command has no bridge (only the `else if` force); the next
/// cycle command's validation (the plugin ABI's `validate_contact`) forms
/// it, so a run split into several commands bridges where PFC's does.
#[test]
fn appendix_a_bridges_form_when_a_cycle_command_validates() {
    let r = 1e-3;
    let c = CapCase {
        name: "validation",
        r1: r,
        r2: r,
        theta: 30.0,
        compat: true,
        revalidate: false,
    };
    let e = bridge_appendix_a(r, r);
    let cap = format!("cap_phi {PHI} cap_sten {GAMMA} cap_theta 30 cap_compat 1 bur_mode 1");
    let prox = format!("proximity {:e}", 4.0 * e.dcreate);
    let s = cap_scene(
        &c,
        &format!("contact cmat default model burgerfcap property {BUR} {cap} {prox}"),
        2.0 * e.dcreate,
    );
    // 1.5·dcreate closer in 150 steps of one command: gap 0.5·dcreate.
    let dt = 1e-6;
    let v = 1.5 * e.dcreate / (150.0 * dt);
    cmd(
        &s,
        &format!("ball attribute velocity-y {:e} range id 2", -v),
    );
    cmd(&s, "model cycle 150");
    cmd(&s, "ball attribute velocity-y 0 range id 2");
    let state = |s: &Session| {
        let w = s.world();
        let i = the_contact(&w).expect("the contact");
        let g = w.contacts().list[i].gap;
        (prop(&w, i, "cap_state"), g, part(&w, i, "capillary"))
    };
    let (st, g, fcap) = state(&s);
    assert!(g < e.dcreate && g > 0.0, "gap {g:e}");
    assert_eq!(st, 0.0, "no bridge within one cycle command");
    assert!(
        fcap < 0.0,
        "appendix A's force below dcreate without the state"
    );
    // The next command validates first: the bridge forms.
    cmd(&s, "model cycle 1");
    let (st, g2, _) = state(&s);
    assert_eq!(st, 1.0, "bridged after the next cycle command's validation");
    assert_eq!(g2, g, "nothing moved");
}

/// `scripts/experiments/capillary_two_balls.rhai` (thesis Fig. 4.28) at
/// `size=smoke`: both capillary laws follow their closed forms, written
/// out in the script from the equations, along the whole load–unload path
/// (to 1e-12 of f₀); f₀ = −2πγR for two equal balls; the published law
/// breaks at (1 + θ/2)V^(1/3) with V the two fluid layers as spheres; and
/// the capillary force is negligible next to the Burgers force at the
/// deepest point (the thesis's conclusion).
#[test]
fn capillary_two_balls_script_follows_the_closed_forms() {
    let plugin = libs().burgerfcap.display().to_string();
    let r = crate::common::run_script(
        "scripts/experiments/capillary_two_balls.rhai",
        "capillary-two-balls",
        &[("size", "smoke"), ("plugin", &plugin)],
    );
    let (radius, gamma, phi): (f64, f64, f64) = (5e-4, 0.072, 0.05);
    let f0 = -2.0 * std::f64::consts::PI * gamma * radius;
    let v = 2.0 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * ((1.0 + phi).powi(3) - 1.0);
    for m in 0..2 {
        assert!(r[&format!("max_deviation_compat{m}")] < 1e-12, "{r:?}");
        crate::common::assert_close("f0", r[&format!("f0_compat{m}")], f0, 1e-12);
        assert!(r[&format!("cap_share_compat{m}")] < 1e-6, "{r:?}");
        // At 10 nm (interpolated between steps of about 2 µm) the force is
        // within 1 % of f0: λ ≫ 10 nm.
        crate::common::assert_close(
            "force at 10 nm",
            r[&format!("force_10nm_compat{m}")],
            f0,
            1e-2,
        );
    }
    crate::common::assert_close("dbreak", r["dbreak_compat0"], v.cbrt(), 1e-12);
}

// ---------------------------------------------------------------------------
// The force budget of a packing with liquid bridges
// ---------------------------------------------------------------------------

/// A packed box of 3000 grains with burgerfcap contacts (bridges of water
/// between quartz grains, Burgers bitumen contacts), as the thesis's
/// oil-sand decision (§4.4.1): the budget splits every contact's force
/// into the plugin's declared parts, which add up to the force; the
/// capillary part carries a small share; `model advise` names it with
/// that share and points to the built-in `burger`, which has the Burgers
/// part only.
#[test]
fn budget_and_advice_find_the_capillary_share_of_a_packing() {
    let s = session();
    run(
        &s,
        &crate::support::packing_box(
            &load_line(&libs().burgerfcap),
            &format!(
                "contact cmat default model burgerfcap property {BUR} cap_phi 0.05 cap_sten 0.072"
            ),
        ),
    );
    cmd(&s, "model cycle 300");
    cmd(&s, "model budget on");
    cmd(&s, "model cycle 200");
    let w = s.world();
    let r = w.budget_report();
    let m = r
        .models
        .iter()
        .find(|m| m.name == "burgerfcap")
        .expect("burgerfcap in the budget");
    let names: Vec<&str> = m.parts.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(names, ["burger", "capillary"]);
    assert!(m.closure < 1e-13, "closure {:e}", m.closure);
    let cap = m.parts[1].1;
    assert!(cap.force_max > 0.0, "bridges pull");
    let share = cap.force_sum / m.force_sum;
    assert!(share > 0.0 && share < 1e-3, "capillary share {share:e}");
    assert_eq!(r.share("capillary"), cap.force_sum / r.force_sum);
    drop(w);
    let a = cmd(&s, "model advise");
    assert!(
        a.contains("the capillary part carries")
            && a.contains(&format!("{share:.2e}"))
            && a.contains("model burgerfcap")
            && a.contains("model burger, which has the other parts only"),
        "{a}"
    );
}

/// scripts/verify/capillary_budget.rhai on the smoke sample (shears of
/// 2000 cycles after holds of 1000, to keep the suite short): the budget's
/// capillary share of the bitumen–quartz contacts is far below a
/// thousandth and of the order of πγ/σ (within a factor of 30: the
/// contact forces of a packing spread about their mean σ·d); the runs
/// whose surface tension is a millionth and a billionth of γ carry
/// nothing to speak of; both energy balances close within 1 %; the
/// bridge costs more than the law without it.
#[test]
fn capillary_budget_script_makes_the_thesis_decision() {
    let plugin = libs().burgerfcap.display().to_string();
    let r = crate::common::run_script(
        "scripts/verify/capillary_budget.rhai",
        "capillary-budget",
        &[
            ("size", "smoke"),
            ("plugin", &plugin),
            ("cycles", "2000"),
            ("hold", "1000"),
        ],
    );
    let share = r["capillary_share"];
    let estimate = r["capillary_estimate"];
    assert!(share > 0.0 && share < 1e-3, "{r:?}");
    assert!(share > estimate / 30.0 && share < estimate * 30.0, "{r:?}");
    assert!(r["capillary_max_force"] > 0.0);
    for k in ["balance_burger", "balance_burgerfcap"] {
        assert!(r[k].abs() < 1e-2, "{k}: {r:?}");
    }
    assert!(r["cost_ratio_wall"] > 1.0, "{r:?}");
    assert!(
        r["peak_ratio_burger"] > 1.0 && r["peak_ratio_burgerfcap"] > 1.0,
        "{r:?}"
    );
    assert!(r["peak_scatter"] >= 0.0);
}
