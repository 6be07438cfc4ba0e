//! PFC's Burgers contact law over a slot row, shared by rpfc's built-in
//! `burger`/`gburgers` models and by plugins that build on it
//! (`burgerfcap`), so that they give the same forces bit for bit.
//!
//! Law, per step (thesis §4.2.1 eqs. 54–67, appendix A's
//! `forceDisplacementLaw`; chain algebra in [`crate::chain`]):
//! 1. Overlap δ = g_r − g (g_r = `rgap`).
//! 2. Normal increment Δuₙ = δ − δ_prev (δ_prev = 0 for a new or reset
//!    contact, so a contact created overlapped feels its overlap at once).
//! 3. Shear increment Δuₛ = −c·Δδₛ with the activation correction c of the
//!    first active step (c = −δ/Δδₙ, 1 when negative, at most 1).
//! 4. Each direction's chain steps by the scheme in the row (0: PFC central
//!    differences, 1: exact for a constant rate within the step).
//! 5. Mode 1: a tensile normal force becomes 0 (scheme 0 updates the Kelvin
//!    part with the clipped force, as appendix A).
//! 6. |Fₛ| ≤ μ·max(Fₙ, 0) when strength may fail; the Kelvin part keeps the
//!    trial update (appendix A updates it before the limit).
//! 7. Energies (when tracked): W = ½(F_old + F_new)·Δu per direction;
//!    `eslip` += sliding and tension cut-off losses; `edashpot` += W − ΔE − those.
//!
//! A new layout (a model that appends slots to the Burgers row) is a
//! [`Layout`] value; the law needs nothing else.

use crate::chain::{self, ChainParams, Spectral, SpectralCache, MAX_KELVIN};
use rpfc_plugin::{event, inherit, PropDesc};

/// Where one direction's chain lives in the slot row.
#[derive(Clone, Copy, Debug)]
pub struct DirLayout {
    /// Maxwell stiffness slot.
    pub km: usize,
    /// Maxwell viscosity slot.
    pub cm: usize,
    /// First Kelvin stiffness value.
    pub kk: usize,
    /// First Kelvin viscosity value.
    pub ck: usize,
    /// Count slots of the two lists (list layouts), or none (one element).
    pub counts: Option<(usize, usize)>,
    /// First Kelvin displacement (state).
    pub uk: usize,
}

impl DirLayout {
    /// Kelvin counts of the K and C lists.
    #[inline]
    pub fn counts(&self, s: &[f64]) -> (usize, usize) {
        match self.counts {
            Some((a, b)) => (
                (s[a].max(0.0) as usize).min(MAX_KELVIN),
                (s[b].max(0.0) as usize).min(MAX_KELVIN),
            ),
            None => (1, 1),
        }
    }
    /// The chain parameters (the shorter list length when they differ).
    #[inline]
    pub fn params<'a>(&self, s: &'a [f64]) -> ChainParams<'a> {
        let (a, b) = self.counts(s);
        let n = a.min(b);
        ChainParams {
            km: s[self.km],
            cm: s[self.cm],
            kk: &s[self.kk..self.kk + n],
            ck: &s[self.ck..self.ck + n],
        }
    }
}

/// The slots of a Burgers row.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    /// Normal and shear chains.
    pub dir: [DirLayout; 2],
    /// Friction coefficient.
    pub fric: usize,
    /// Tension mode (0 allowed, 1 clipped).
    pub mode: usize,
    /// Scheme (0 central differences, 1 exact).
    pub scheme: usize,
    /// Reference gap.
    pub rgap: usize,
    /// Force (normal, then shear).
    pub force: usize,
    /// Sliding flag.
    pub slip: usize,
    /// Overlap at the last step.
    pub un0: usize,
    /// Fastest relaxation rate per direction (derived, two slots).
    pub pmax: usize,
    /// Slip energy.
    pub eslip: usize,
    /// Dashpot energy.
    pub edash: usize,
    /// Step coefficients of one-Kelvin chains ([`COEF_SLOTS`] slots,
    /// derived): the timestep they were computed for (0: none; −h: h met
    /// once, not computed yet), then six per direction (see [`step`]).
    pub coef: usize,
}

/// Slots of [`Layout::coef`].
pub const COEF_SLOTS: usize = 13;

/// Slot numbers of PFC's `burger` row (a plugin extending the model appends
/// its slots after [`burger_slot::COUNT`]).
#[allow(missing_docs)]
pub mod burger_slot {
    pub const KNK: usize = 0;
    pub const CNK: usize = 1;
    pub const KNM: usize = 2;
    pub const CNM: usize = 3;
    pub const KSK: usize = 4;
    pub const CSK: usize = 5;
    pub const KSM: usize = 6;
    pub const CSM: usize = 7;
    pub const FRIC: usize = 8;
    pub const MODE: usize = 9;
    pub const SCHEME: usize = 10;
    pub const RGAP: usize = 11;
    pub const FORCE: usize = 12;
    pub const SLIP: usize = 14;
    pub const UN0: usize = 15;
    pub const UKN: usize = 16;
    pub const UKS: usize = 17;
    pub const PMAX: usize = 18;
    pub const ESLIP: usize = 20;
    pub const EDASH: usize = 21;
    pub const COEF: usize = 22;
    pub const COUNT: usize = COEF + crate::burger::COEF_SLOTS;
}

/// Slot numbers of the `gburgers` row (lists of up to 16 Kelvin elements).
#[allow(missing_docs)]
pub mod gburgers_slot {
    use crate::chain::MAX_KELVIN as N;
    pub const KNM: usize = 0;
    pub const CNM: usize = 1;
    pub const KSM: usize = 2;
    pub const CSM: usize = 3;
    pub const KNK: usize = 4;
    pub const CNK: usize = KNK + 1 + N;
    pub const KSK: usize = CNK + 1 + N;
    pub const CSK: usize = KSK + 1 + N;
    pub const FRIC: usize = CSK + 1 + N;
    pub const MODE: usize = FRIC + 1;
    pub const SCHEME: usize = MODE + 1;
    pub const RGAP: usize = SCHEME + 1;
    pub const FORCE: usize = RGAP + 1;
    pub const SLIP: usize = FORCE + 2;
    pub const UN0: usize = SLIP + 1;
    pub const UKN: usize = UN0 + 1;
    pub const UKS: usize = UKN + N;
    pub const PMAX: usize = UKS + N;
    pub const ESLIP: usize = PMAX + 2;
    pub const EDASH: usize = ESLIP + 1;
    pub const COEF: usize = EDASH + 1;
    pub const COUNT: usize = COEF + crate::burger::COEF_SLOTS;
}

/// Number of properties of PFC's `burger` model.
pub const BURGER_N_PROPS: usize = 14;

/// The property table of PFC's `burger` model (reference §6.6), on the
/// [`BURGER`] layout: the built-in model and plugins extending it (append
/// with [`concat_props`]) use this one table.
pub const BURGER_PROPS: [PropDesc; BURGER_N_PROPS] = {
    use burger_slot as b;
    const fn r(name: &'static std::ffi::CStr, off: usize) -> PropDesc {
        PropDesc::real(name, off as u32).min(0.0)
    }
    [
        r(c"bur_knk", b::KNK).help(c"normal Kelvin stiffness K_kn [force/length] (0: no Kelvin spring)"),
        r(c"bur_cnk", b::CNK).help(c"normal Kelvin viscosity C_kn [force*time/length] (0: the Kelvin element is a plain spring)"),
        r(c"bur_knm", b::KNM).help(c"normal Maxwell stiffness K_mn (0: rigid)"),
        r(c"bur_cnm", b::CNM).help(c"normal Maxwell viscosity C_mn (0: rigid, no flow)"),
        r(c"bur_ksk", b::KSK).help(c"shear Kelvin stiffness K_ks"),
        r(c"bur_csk", b::CSK).help(c"shear Kelvin viscosity C_ks"),
        r(c"bur_ksm", b::KSM).help(c"shear Maxwell stiffness K_ms (0: rigid)"),
        r(c"bur_csm", b::CSM).help(c"shear Maxwell viscosity C_ms (0: rigid)"),
        r(c"fric", b::FRIC)
            .alias(c"bur_fric")
            .inherit(inherit::MIN)
            .help(c"friction coefficient"),
        PropDesc::integer(c"bur_mode", b::MODE as u32)
            .min(0.0)
            .max(1.0)
            .help(c"0 tension allowed, 1 no tension"),
        PropDesc::integer(c"bur_scheme", b::SCHEME as u32)
            .min(0.0)
            .max(1.0)
            .help(c"0 PFC central differences, 1 exact for a constant rate within the step (stiff-safe)"),
        PropDesc::real(c"rgap", b::RGAP as u32)
            .help(c"reference gap: the Burgers chains act while gap <= rgap"),
        PropDesc::vector(c"bur_force", b::FORCE as u32)
            .read_only()
            .help(c"Burgers force (Fn compression positive, Fs)"),
        PropDesc::boolean(c"bur_slip", b::SLIP as u32)
            .read_only()
            .help(c"sliding state"),
    ]
};

/// `a` followed by `b` (`N = A + B`), for property tables that extend
/// another in a constant.
pub const fn concat_props<const A: usize, const B: usize, const N: usize>(
    a: &[PropDesc; A],
    b: &[PropDesc; B],
) -> [PropDesc; N] {
    assert!(A + B == N, "concat_props: N must be A + B");
    let mut out = [PropDesc::real(c"", 0); N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < N {
        out[i] = b[i - A];
        i += 1;
    }
    out
}

/// The `burger` layout.
pub const BURGER: Layout = {
    use burger_slot as b;
    Layout {
        dir: [
            DirLayout {
                km: b::KNM,
                cm: b::CNM,
                kk: b::KNK,
                ck: b::CNK,
                counts: None,
                uk: b::UKN,
            },
            DirLayout {
                km: b::KSM,
                cm: b::CSM,
                kk: b::KSK,
                ck: b::CSK,
                counts: None,
                uk: b::UKS,
            },
        ],
        fric: b::FRIC,
        mode: b::MODE,
        scheme: b::SCHEME,
        rgap: b::RGAP,
        force: b::FORCE,
        slip: b::SLIP,
        un0: b::UN0,
        pmax: b::PMAX,
        eslip: b::ESLIP,
        edash: b::EDASH,
        coef: b::COEF,
    }
};

/// The `gburgers` layout.
pub const GBURGERS: Layout = {
    use gburgers_slot as g;
    Layout {
        dir: [
            DirLayout {
                km: g::KNM,
                cm: g::CNM,
                kk: g::KNK + 1,
                ck: g::CNK + 1,
                counts: Some((g::KNK, g::CNK)),
                uk: g::UKN,
            },
            DirLayout {
                km: g::KSM,
                cm: g::CSM,
                kk: g::KSK + 1,
                ck: g::CSK + 1,
                counts: Some((g::KSK, g::CSK)),
                uk: g::UKS,
            },
        ],
        fric: g::FRIC,
        mode: g::MODE,
        scheme: g::SCHEME,
        rgap: g::RGAP,
        force: g::FORCE,
        slip: g::SLIP,
        un0: g::UN0,
        pmax: g::PMAX,
        eslip: g::ESLIP,
        edash: g::EDASH,
        coef: g::COEF,
    }
};

/// One step's input.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepIn {
    /// Current gap.
    pub gap: f64,
    /// Relative normal displacement increment (opening positive).
    pub dn: f64,
    /// Relative shear displacement increment.
    pub ds: f64,
    /// Timestep.
    pub dt: f64,
    /// The contact became active this step.
    pub activated: bool,
    /// Strength may fail.
    pub can_fail: bool,
    /// Energies are tracked.
    pub track_energy: bool,
}

/// One step's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepOut {
    /// Normal force, compression positive.
    pub fn_: f64,
    /// Shear force.
    pub fs: f64,
    /// [`event::SLIP_START`] / [`event::SLIP_END`] bits.
    pub events: u32,
    /// Scheme 0 rings at this timestep (p_max·Δt/2 > 1 in a direction).
    pub rings: bool,
}

/// Fastest relaxation rate of direction `d` (0 while the row is not a
/// complete, non-rigid chain).
pub fn p_max(lay: &Layout, s: &[f64], d: usize) -> f64 {
    let dl = &lay.dir[d];
    let (a, b) = dl.counts(s);
    let p = dl.params(s);
    if a != b || p.is_rigid() {
        return 0.0;
    }
    // Built directly, not cached: the intermediate parameter sets met while
    // a user types properties one by one should not fill the cache.
    Spectral::new(&p).p_max()
}

/// Recomputes the derived slots (call after any property change).
pub fn refresh(lay: &Layout, s: &mut [f64]) {
    for d in 0..2 {
        s[lay.pmax + d] = p_max(lay, s, d);
    }
    // The step coefficients are recomputed at the next step.
    s[lay.coef] = 0.0;
}

/// The first direction (0 normal, 1 shear) whose chain is rigid.
pub fn rigid_direction(lay: &Layout, s: &[f64]) -> Option<usize> {
    (0..2).find(|&d| lay.dir[d].params(s).is_rigid())
}

/// Stored energy of both chains.
pub fn strain(lay: &Layout, s: &[f64]) -> f64 {
    (0..2)
        .map(|d| {
            let dl = &lay.dir[d];
            let p = dl.params(s);
            p.strain_energy(s[lay.force + d], &s[dl.uk..dl.uk + p.kk.len()])
        })
        .sum()
}

/// The chains' state for an energy split by member: (force per direction,
/// energy of the springs in series f²J/2, energy of the Kelvin springs
/// Σ½Kᵢuᵢ², Kelvin displacement Σuᵢ per direction); only Kelvin elements
/// with K > 0 and C > 0 keep a state, as in [`strain`].
pub fn series(lay: &Layout, s: &[f64]) -> ([f64; 2], f64, f64, [f64; 2]) {
    let (mut spring, mut kelvin, mut stretch) = (0.0, 0.0, [0.0; 2]);
    for (d, st) in stretch.iter_mut().enumerate() {
        let dl = &lay.dir[d];
        let p = dl.params(s);
        let f = s[lay.force + d];
        spring += 0.5 * f * f * p.spring_compliance();
        for (i, &u) in s[dl.uk..dl.uk + p.kk.len()].iter().enumerate() {
            if p.is_kelvin(i) {
                kelvin += 0.5 * p.kk[i] * u * u;
                *st += u;
            }
        }
    }
    ([s[lay.force], s[lay.force + 1]], spring, kelvin, stretch)
}

/// Timestep stiffness (1/C of thesis eq. 66 per direction; 0 when rigid).
pub fn stiffness(lay: &Layout, s: &[f64], dt: f64) -> [f64; 2] {
    let k = |d: usize| {
        let c = chain::cd_compliance(&lay.dir[d].params(s), dt);
        if c > 0.0 {
            1.0 / c
        } else {
            0.0
        }
    };
    [k(0), k(1)]
}

/// Resets the state (the contact became inactive).
pub fn reset(lay: &Layout, s: &mut [f64]) {
    s[lay.force] = 0.0;
    s[lay.force + 1] = 0.0;
    s[lay.slip] = 0.0;
    s[lay.un0] = 0.0;
    for dl in &lay.dir {
        let n = dl.params(s).kk.len();
        s[dl.uk..dl.uk + n].iter_mut().for_each(|u| *u = 0.0);
    }
}

/// One direction's step on the direct path (lists of Kelvin elements, or a
/// timestep met for the first time): (trial force, force after the
/// tension cut-off); updates the Kelvin state.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn step_dir(
    lay: &Layout,
    cache: &SpectralCache,
    s: &mut [f64],
    d: usize,
    f_old: f64,
    du: f64,
    h: f64,
    clip: bool,
) -> (f64, f64) {
    let dl = lay.dir[d];
    let mut uk = [0.0; MAX_KELVIN];
    let n;
    let (trial, f) = {
        let p = dl.params(s);
        n = p.kk.len();
        uk[..n].copy_from_slice(&s[dl.uk..dl.uk + n]);
        if s[lay.scheme] == 0.0 {
            let (trial, f, _) = chain::cd_step(&p, &mut uk[..n], f_old, du, h, clip);
            (trial, f)
        } else {
            let trial = match cache.get(&p) {
                Some(sp) => sp.step(f_old, &mut uk[..n], du, h),
                None => Spectral::new(&p).step(f_old, &mut uk[..n], du, h),
            };
            (trial, if clip && trial < 0.0 { 0.0 } else { trial })
        }
    };
    s[dl.uk..dl.uk + n].copy_from_slice(&uk[..n]);
    (trial, f)
}

/// Whether both chains have exactly one Kelvin element (`burger`, or
/// `gburgers` with one): the path of the cached step coefficients.
#[inline(always)]
fn one_kelvin(lay: &Layout, s: &[f64]) -> bool {
    lay.dir[0].counts(s) == (1, 1) && lay.dir[1].counts(s) == (1, 1)
}

/// Whether this step goes by the cached coefficients: yes when they are
/// for `h`; when `h` was also the last step's timestep they are computed
/// now; a timestep met for the first time is stepped directly (an automatic
/// timestep changes every cycle, and computing the coefficients costs more
/// than one direct step, three exact steps for scheme 1). The slot holds h
/// once computed, −h for "met once", 0 after a property change.
#[inline(always)]
fn use_coefficients(lay: &Layout, cache: &SpectralCache, s: &mut [f64], h: f64) -> bool {
    let k = s[lay.coef];
    if k == h {
        return true;
    }
    if k == -h {
        fill_coefficients(lay, cache, s, h);
        return true;
    }
    s[lay.coef] = -h;
    false
}

/// Computes the step coefficients of both one-Kelvin chains for `h`
/// ([`chain::cd_coefficients1`] or [`Spectral::coefficients1`]).
#[cold]
fn fill_coefficients(lay: &Layout, cache: &SpectralCache, s: &mut [f64], h: f64) {
    for d in 0..2 {
        let p = lay.dir[d].params(s);
        let co = if s[lay.scheme] == 0.0 {
            chain::cd_coefficients1(p.km, p.cm, p.kk[0], p.ck[0], h)
        } else {
            match cache.get(&p) {
                Some(sp) => sp.coefficients1(h),
                None => Spectral::new(&p).coefficients1(h),
            }
        };
        let at = lay.coef + 1 + 6 * d;
        s[at..at + 6].copy_from_slice(&co);
    }
    s[lay.coef] = h;
}

/// One direction's step by its coefficients: (trial force, force after the
/// tension cut-off); updates the Kelvin displacement. Scheme 0's Kelvin
/// update takes the force after the cut-off, scheme 1's the increment.
#[inline(always)]
fn step_one(lay: &Layout, s: &mut [f64], d: usize, f_old: f64, du: f64, clip: bool) -> (f64, f64) {
    let at = lay.coef + 1 + 6 * d;
    let ui = lay.dir[d].uk;
    let co: [f64; 6] = s[at..at + 6].try_into().unwrap_or([0.0; 6]);
    let u = s[ui];
    let trial = co[0] * f_old + co[1] * u + co[2] * du;
    let f = if clip && trial < 0.0 { 0.0 } else { trial };
    let w = if s[lay.scheme] == 0.0 { f } else { du };
    s[ui] = co[3] * f_old + co[4] * u + co[5] * w;
    (trial, f)
}

/// The law for one active contact (see the module documentation).
/// Always inlined, so that a caller passing a constant [`Layout`] gets
/// its offsets folded in.
#[inline(always)]
pub fn step(lay: &Layout, cache: &SpectralCache, s: &mut [f64], inp: &StepIn) -> StepOut {
    let h = inp.dt;
    let (fn_old, fs_old) = (s[lay.force], s[lay.force + 1]);
    if h.is_nan() || h <= 0.0 {
        return StepOut {
            fn_: fn_old,
            fs: fs_old,
            ..Default::default()
        };
    }
    let overlap = s[lay.rgap] - inp.gap;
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
    let du_n = overlap - s[lay.un0];
    s[lay.un0] = overlap;
    let du_s = -c * inp.ds;
    let e0 = if inp.track_energy {
        strain(lay, s)
    } else {
        0.0
    };
    let clip = s[lay.mode] != 0.0;
    // Coefficients kept for this h were computed for one-Kelvin chains (a
    // property change clears them): the chains' shape is read only when
    // they are not.
    let cached = s[lay.coef] == h || (one_kelvin(lay, s) && use_coefficients(lay, cache, s, h));
    let ((tn, fnew), (ts, _)) = if cached {
        (
            step_one(lay, s, 0, fn_old, du_n, clip),
            step_one(lay, s, 1, fs_old, du_s, false),
        )
    } else {
        (
            step_dir(lay, cache, s, 0, fn_old, du_n, h, clip),
            step_dir(lay, cache, s, 1, fs_old, du_s, h, false),
        )
    };
    let mut fs = ts;
    let was_slip = s[lay.slip] != 0.0;
    let mut slip = false;
    if inp.can_fail {
        let fmax = s[lay.fric] * fnew.max(0.0);
        if ts.abs() > fmax {
            fs = fmax * ts.signum();
            slip = true;
        }
    }
    let mut events = 0;
    if slip != was_slip {
        events |= if slip {
            event::SLIP_START
        } else {
            event::SLIP_END
        };
    }
    s[lay.force] = fnew;
    s[lay.force + 1] = fs;
    s[lay.slip] = slip as u8 as f64;
    if inp.track_energy {
        let cn = chain::cd_compliance(&lay.dir[0].params(s), h);
        let cs = chain::cd_compliance(&lay.dir[1].params(s), h);
        let w = 0.5 * (fn_old + fnew) * du_n + 0.5 * (fs_old + fs) * du_s;
        let de = strain(lay, s) - e0;
        let mut lost = 0.0;
        if slip {
            lost += fs.abs() * (ts - fs).abs() * cs;
        }
        if tn != fnew {
            lost += 0.5 * tn * tn * cn;
        }
        s[lay.eslip] += lost;
        s[lay.edash] += w - de - lost;
    }
    StepOut {
        fn_: fnew,
        fs,
        events,
        rings: s[lay.scheme] == 0.0 && (s[lay.pmax] * h > 2.0 || s[lay.pmax + 1] * h > 2.0),
    }
}
