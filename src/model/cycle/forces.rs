//! Stages 40 and 42: the force–displacement law of every contact (in
//! parallel chunks; built-in models statically dispatched over runs of
//! contacts of one model, plugins in batches), then the force and moment
//! sums per body in contact order, so results do not depend on the thread
//! count (docs/ARCHITECTURE.md, "How the hot stages are built"); events,
//! stiffness sums and mechanical ratios only when something reads them.
//! A new per-contact input of the laws goes in `ForceCtx::apply_law` (and
//! in `BallView` for the ball–ball fast path, with the same arithmetic as
//! `ForceCtx::relative_motion`, so both give the same bits).

use crate::contact_models::{
    event, BatchIn, BatchLaw, BatchOut, ContactModel, FdInput, FdOutput, Registry,
};
use crate::math::Vec2;
use crate::model::ball::fix;
use crate::model::contact::ContactKind;
use crate::model::{Error, Owners, TimestepMode, World};
use rayon::prelude::*;

/// Contacts below this count are processed serially (same results, less overhead).
const PAR_THRESHOLD: usize = 4096;

/// Contacts per parallel work item.
pub const CHUNK: usize = 512;

/// Contacts per group of the built-in loop's two passes (geometry, then
/// the law): a whole chunk, which measured best (peer bed, one thread:
/// 10 000 discs the same from 32 up, 40 000 discs +11 % from 32 to 512).
const GROUP: usize = CHUNK;

/// How many contacts ahead the geometry pass prefetches records, and the
/// law pass rows: software prefetches, since the hardware's prefetcher
/// stops at every 4 KiB page of these streams (peer bed at 1.6·10⁵ discs, out of the
/// last-level cache, one thread: +24 % for the records and rows, +18 %
/// more with the ball columns; at 10⁴ discs, in cache, neutral within
/// noise for 9 % more instructions; docs/peer-benchmark.md).
const AHEAD_GEOMETRY: usize = 64;
/// Contacts ahead the law pass prefetches rows.
const AHEAD_LAW: usize = 32;
/// How many balls past end 1 the passes prefetch the ball columns.
const AHEAD_BALLS: usize = 480;

/// Plugin contacts per batched call.
const BATCH: usize = 64;

impl World {
    /// Σ|contact force| per ball, into `f_abs` (for the ratios when the
    /// force stage did not sum them).
    pub(crate) fn contact_force_magnitudes(&self, f_abs: &mut Vec<f64>) {
        f_abs.clear();
        f_abs.resize(self.bodies.balls.len(), 0.0);
        for c in self.contacts.list.iter().filter(|c| c.active) {
            let fl = c.force().length();
            f_abs[c.e1 as usize] += fl;
            if c.kind == ContactKind::BallBall {
                f_abs[c.e2 as usize] += fl;
            }
        }
    }

    /// Mechanical ratios (reference §8.5) from the forces of the force stage
    /// just completed and Σ|contact forces| per ball `f_abs`: per ball not
    /// fully fixed, |F_unbalanced| against Σ|contact forces| + |m g| +
    /// |applied force|.
    pub(crate) fn ratios_from(&self, f_abs: &[f64]) -> crate::model::Ratios {
        let g = self.setup.gravity;
        let b = &self.bodies.balls;
        let (mut sum_u, mut sum_a, mut max_u, mut local) = (0.0, 0.0, 0.0f64, 0.0f64);
        let mut counted = 0usize;
        // One body: its unbalanced force, mass, applied force and Σ|contact forces|.
        let mut body = |f: Vec2, m: f64, app: Vec2, fc: f64| {
            let fu = (f + g * m + app).length();
            let fa = fc + (g * m).length() + app.length();
            sum_u += fu;
            sum_a += fa;
            max_u = max_u.max(fu);
            if fa > 0.0 {
                local = local.max(fu / fa);
            }
            counted += 1;
        };
        for (i, &fc) in f_abs.iter().enumerate().take(b.len()) {
            // Fully fixed balls do not count; pebbles count as their clump.
            if b.fixed[i] & (fix::VX | fix::VY | fix::SPIN) == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            body(b.force_contact[i], b.mass(i), b.force_app(i), fc);
        }
        let cl = &self.bodies.clumps;
        for k in 0..cl.len() {
            if cl.fixed[k] == fix::VX | fix::VY | fix::SPIN {
                continue;
            }
            let (mut f, mut fc) = (Vec2::ZERO, 0.0);
            for p in cl.pebbles(k) {
                let i = cl.pebble[p] as usize;
                f += b.force_contact[i];
                fc += f_abs.get(i).copied().unwrap_or(0.0);
            }
            body(f, cl.mass(k), cl.force_app[k], fc);
        }
        if counted > 0 && sum_a > 0.0 {
            let ma = sum_a / counted as f64;
            crate::model::Ratios {
                average: sum_u / counted as f64 / ma,
                maximum: max_u / ma,
                local,
                unbal_average: sum_u / counted as f64,
                unbal_maximum: max_u,
            }
        } else {
            crate::model::Ratios::default()
        }
    }
    /// Stages 40 and 42: the force–displacement law of every contact, then
    /// force, moment and stiffness sums per body in contact order.
    pub fn stage_forces(&mut self) -> Result<(), Error> {
        let stride = self.contacts.stride.max(1);
        let n = self.contacts.list.len();
        let threads = rayon::current_num_threads();
        let parallel = n >= PAR_THRESHOLD && threads > 1;
        let seg_len = segment_len(n, threads);
        // Owned sums (each task sums the balls only its contacts touch)
        // where few balls are shared, else the by-ball gather.
        let owned = parallel && self.ensure_sum_index(seg_len);
        // Borrow split: contacts are mutated, everything else is read.
        let mut list = std::mem::take(&mut self.contacts.list);
        let mut data = std::mem::take(&mut self.contacts.data);
        // The one-thread and the owned paths sum into the balls' columns,
        // taken out while the loop reads the world (no law reads them).
        let summing = !parallel || owned;
        let (mut sums_f, mut sums_m) = if summing {
            let b = &mut self.bodies.balls;
            (
                std::mem::take(&mut b.force_contact),
                std::mem::take(&mut b.moment_contact),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        let mut contrib = std::mem::take(&mut self.scratch.contrib);
        // Each ball's inertial mass, once per stage rather than at each of
        // its contacts (the same product, so the same bits).
        let mut mass = std::mem::take(&mut self.scratch.inertial_mass);
        {
            let b = &self.bodies.balls;
            let nb = b.len();
            mass.resize(nb, 0.0);
            // The summing paths add into zeroed columns.
            if summing {
                sums_f.resize(nb, Vec2::ZERO);
                sums_m.resize(nb, 0.0);
            }
            // The masses of the balls from `first` on: ρπr², times the
            // factor only where timestep scaling keeps one (the product's
            // order as in `Balls::mass(i) * Balls::mass_scale(i)`).
            let scale = b.scales().map(|s| s.0);
            let fill = |first: usize, ms: &mut [f64]| {
                let span = first..first + ms.len();
                let (d, r) = (&b.density[span.clone()], &b.radius[span.clone()]);
                for ((m, &d), &r) in ms.iter_mut().zip(d).zip(r) {
                    *m = d * std::f64::consts::PI * r * r;
                }
                if let Some(sc) = scale {
                    for (m, &f) in ms.iter_mut().zip(&sc[span]) {
                        *m *= f;
                    }
                }
            };
            const FILL_CHUNK: usize = 4096;
            if parallel && summing {
                // One pass over the balls on all threads: the masses, and
                // the sums zeroed.
                mass.par_chunks_mut(FILL_CHUNK)
                    .zip(sums_f.par_chunks_mut(FILL_CHUNK))
                    .zip(sums_m.par_chunks_mut(FILL_CHUNK))
                    .enumerate()
                    .for_each(|(k, ((ms, fs), mm))| {
                        fill(k * FILL_CHUNK, ms);
                        fs.fill(Vec2::ZERO);
                        mm.fill(0.0);
                    });
            } else if parallel {
                mass.par_chunks_mut(FILL_CHUNK)
                    .enumerate()
                    .for_each(|(k, ms)| fill(k * FILL_CHUNK, ms));
            } else {
                // Serial: a few operations per ball cost less than a fork-join.
                fill(0, &mut mass);
                sums_f.fill(Vec2::ZERO);
                sums_m.fill(0.0);
            }
            // A pebble moves with its clump: its contacts see the clump's
            // inertial mass (critical damping, the hooke law's m_eff).
            let cl = &self.bodies.clumps;
            for k in 0..cl.len() {
                let m = cl.mass(k) * cl.scales(k).0;
                for p in cl.pebbles(k) {
                    mass[cl.pebble[p] as usize] = m;
                }
            }
        }
        if data.len() < n * stride {
            data.resize(n * stride, 0.0);
        }
        self.run.profile.prepare_models(self.models.registry.len());
        let ctx = ForceCtx {
            w: &*self,
            mass: &mass,
            dt: self.clock.dt,
            can_fail: self.run.can_fail,
            track: self.tracks_energy(),
            timers: self.run.profile.model_timers(),
        };
        type Outcome = (Option<(usize, String)>, u32);
        let outcome = |r: Result<u32, (usize, String)>| -> Outcome {
            match r {
                Ok(ev) => (None, ev),
                Err(e) => (Some(e), 0),
            }
        };
        // A failure (plugin error) is reported for the lowest contact index,
        // whatever the thread count: the serial path uses the same chunks.
        let lowest = |a: Outcome, b: Outcome| {
            let err = match (a.0, b.0) {
                (Some(a), Some(b)) => Some(if a.0 <= b.0 { a } else { b }),
                (a, b) => a.or(b),
            };
            (err, a.1 | b.1)
        };
        let rows = &mut data[..n * stride];

        let laws_t0 = ctx.timers.map(|_| std::time::Instant::now());
        let (failed, events) = if owned {
            // One task per segment of the contacts: the law chunk by chunk,
            // each contact's force added to the balls the segment owns as
            // the law gives it; the shared balls afterwards.
            let radius = &ctx.w.bodies.balls.radius;
            let owner = &ctx.w.scratch.owners.owner;
            let sums = OwnedSums::new(&mut sums_f, &mut sums_m);
            let out = list
                .par_chunks_mut(seg_len)
                .zip(rows.par_chunks_mut(seg_len * stride))
                .enumerate()
                .map(|(seg, (l, d))| {
                    let first = seg * seg_len / CHUNK;
                    let sink = SegmentSums {
                        all: AllSums {
                            sums: &sums,
                            radius,
                        },
                        owner,
                        seg: seg as u32,
                    };
                    let mut acc: Outcome = (None, 0);
                    for (j, (lc, dc)) in l
                        .chunks_mut(CHUNK)
                        .zip(d.chunks_mut(CHUNK * stride))
                        .enumerate()
                    {
                        let r =
                            chunk_segment_twins(&ctx, (first + j) * CHUNK, lc, dc, stride, sink);
                        acc = lowest(acc, outcome(r));
                        if acc.0.is_some() {
                            break;
                        }
                    }
                    acc
                })
                .reduce(|| (None, 0), lowest);
            add_shared_sums(
                &list,
                &ctx.w.scratch.owners,
                radius,
                &mut sums_f,
                &mut sums_m,
            );
            out
        } else if parallel {
            // Each chunk also writes its contacts' contributions to the
            // ends' sums while they are in cache; the per-ball sums then
            // read these compact records.
            let b = &ctx.w.bodies.balls;
            // Every entry is written below: only the length is set.
            contrib.resize(n, Contrib::default());
            list.par_chunks_mut(CHUNK)
                .zip(rows.par_chunks_mut(CHUNK * stride))
                .zip(contrib.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(k, ((l, d), out))| {
                    let r = outcome(chunk_twins(&ctx, k * CHUNK, l, d, stride, NoSums));
                    contributions(l, &b.radius, out);
                    r
                })
                .reduce(|| (None, 0), lowest)
        } else {
            // One thread: each contact's force is added to its balls' sums
            // as the law gives it, in contact order (the order of the
            // parallel path's by-ball sums: the same bits).
            let sums = OwnedSums::new(&mut sums_f, &mut sums_m);
            let sink = AllSums {
                sums: &sums,
                radius: &ctx.w.bodies.balls.radius,
            };
            let mut acc: Outcome = (None, 0);
            for (k, (l, d)) in list
                .chunks_mut(CHUNK)
                .zip(rows.chunks_mut(CHUNK * stride))
                .enumerate()
            {
                let r = chunk_all_twins(&ctx, k * CHUNK, l, d, stride, sink);
                acc = lowest(acc, outcome(r));
                if acc.0.is_some() {
                    break;
                }
            }
            acc
        };
        self.run
            .profile
            .stop(crate::model::profile::Part::Laws, laws_t0, n as u64);
        if summing {
            self.bodies.balls.force_contact = sums_f;
            self.bodies.balls.moment_contact = sums_m;
        }
        self.scratch.contrib = contrib;
        self.scratch.inertial_mass = mass;
        self.contacts.list = list;
        self.contacts.data = data;
        if let Some((i, msg)) = failed {
            let c = &self.contacts.list[i];
            let who = self.models.registry.get(c.model as usize).get().origin();
            return Err(Error::Contact {
                id: c.id,
                who,
                message: msg,
            });
        }
        // Blow-up guard: a non-finite force stops the cycle (found by the
        // sums, which read every force anyway).
        let t = self.run.profile.start();
        let bad = self.sum_forces(parallel && !owned, parallel, events);
        self.clock.ratios_current = self.run.want_ratios;
        if self.run.want_ratios {
            self.clock.ratios = self.ratios_from(&self.scratch.sums.f_abs);
        }
        let nb = self.bodies.balls.len() as u64;
        self.run
            .profile
            .stop(crate::model::profile::Part::Sums, t, nb);
        if let Some(i) = bad {
            let c = &self.contacts.list[i];
            let m = self.models.registry.get(c.model as usize).get();
            // A row made invalid mid-cycle (e.g. a callback installed a
            // model without properties) says why.
            if let Err(e) = m.check(self.contacts.row(i)) {
                return Err(Error::Contact {
                    id: c.id,
                    who: m.name().to_string(),
                    message: e,
                });
            }
            return Err(Error::NonFiniteForce {
                id: c.id,
                model: m.name(),
            });
        }
        Ok(())
    }

    /// How the last parallel force stage summed forces per ball:
    /// `Some(true)` each task its own balls ([`crate::model::Owners`]),
    /// `Some(false)` through the by-ball index (balls stored far from
    /// space order), `None` when no parallel stage ran on this contact list.
    pub fn sums_owned(&self) -> Option<bool> {
        let o = &self.scratch.owners;
        (self.contacts.indexed && o.seg_len > 0).then_some(o.usable)
    }

    /// Stiffness sums only (before the first cycle).
    pub fn sum_stiffness(&mut self) {
        self.sum_stiffness_at(self.stiffness_h());
    }

    /// Stiffness sums with the contact stiffnesses evaluated for timestep `h`.
    pub fn sum_stiffness_at(&mut self, h: f64) {
        let n = self.bodies.balls.len();
        self.scratch.sums.k_tran.clear();
        self.scratch.sums.k_tran.resize(n, 0.0);
        self.scratch.sums.k_rot.clear();
        self.scratch.sums.k_rot.resize(n, 0.0);
        for i in 0..self.contacts.list.len() {
            let c = &self.contacts.list[i];
            let k = self
                .models
                .registry
                .get(c.model as usize)
                .stiffness(self.contacts.row(i), h);
            self.add_stiffness(i, k);
        }
    }

    #[inline]
    fn add_stiffness(&mut self, i: usize, k: crate::contact_models::Stiffness) {
        let c = &self.contacts.list[i];
        if k.kn == 0.0 && k.ks == 0.0 && k.kr == 0.0 {
            return;
        }
        let e1 = c.e1 as usize;
        let r1 = self.bodies.balls.radius[e1];
        self.scratch.sums.k_tran[e1] += k.kn + k.ks;
        self.scratch.sums.k_rot[e1] += k.ks * r1 * r1 + k.kr;
        if c.kind == ContactKind::BallBall {
            let e2 = c.e2 as usize;
            let r2 = self.bodies.balls.radius[e2];
            self.scratch.sums.k_tran[e2] += k.kn + k.ks;
            self.scratch.sums.k_rot[e2] += k.ks * r2 * r2 + k.kr;
        }
    }

    /// Builds the index of the parallel per-ball sums for segments of
    /// `seg_len` contacts, if the list or the segments changed: the owners
    /// ([`crate::model::Owners`]), and the by-ball index where too many
    /// balls are shared. Returns whether the owned sums apply.
    fn ensure_sum_index(&mut self, seg_len: usize) -> bool {
        let nb = self.bodies.balls.len();
        let o = &self.scratch.owners;
        if self.contacts.indexed && o.seg_len == seg_len && o.owner.len() == nb {
            return o.usable;
        }
        let list = &self.contacts.list;
        let o = &mut self.scratch.owners;
        o.owner.clear();
        o.owner.resize(nb, Owners::NONE);
        for (i, c) in list.iter().enumerate() {
            let seg = (i / seg_len) as u32;
            let ends = [
                Some(c.e1),
                (c.kind == ContactKind::BallBall).then_some(c.e2),
            ];
            for b in ends.into_iter().flatten() {
                let w = &mut o.owner[b as usize];
                if *w == Owners::NONE {
                    *w = seg;
                } else if *w != seg {
                    *w = Owners::SHARED;
                }
            }
        }
        o.shared.clear();
        for (i, c) in list.iter().enumerate() {
            let bb = c.kind == ContactKind::BallBall;
            if o.owner[c.e1 as usize] == Owners::SHARED
                || (bb && o.owner[c.e2 as usize] == Owners::SHARED)
            {
                o.shared.push(i as u32);
            }
        }
        o.seg_len = seg_len;
        // The shared balls are summed serially (a few operations per
        // contact, against the law's hundreds): worth it while their
        // contacts are not too many (the balls are stored roughly in space
        // order; a cut of the bench bed shares about 600 contacts).
        o.usable = o.shared.len() <= list.len() / 4;
        let usable = o.usable;
        if !usable {
            self.index_by_body();
        }
        self.contacts.indexed = true;
        usable
    }

    /// Builds [`crate::model::ByBody`] for the current contact list.
    fn index_by_body(&mut self) {
        let n = self.bodies.balls.len();
        let list = &self.contacts.list;
        let bb = &mut self.scratch.by_body;
        let first_facet = list.partition_point(|c| c.kind == ContactKind::BallBall);
        for v in [&mut bb.start, &mut bb.own, &mut bb.own_facet] {
            v.clear();
            v.resize(n + 1, 0);
        }
        for c in &list[..first_facet] {
            bb.own[c.e1 as usize + 1] += 1;
            bb.start[c.e2 as usize + 1] += 1;
        }
        for c in &list[first_facet..] {
            bb.own_facet[c.e1 as usize + 1] += 1;
        }
        bb.own_facet[0] = first_facet as u32;
        for b in 0..n {
            bb.start[b + 1] += bb.start[b];
            bb.own[b + 1] += bb.own[b];
            bb.own_facet[b + 1] += bb.own_facet[b];
        }
        bb.idx.clear();
        bb.idx.resize(bb.start[n] as usize, 0);
        // Filled in contact order, so each ball's entries are ascending.
        let next = &mut bb.next;
        next.clear();
        next.extend_from_slice(&bb.start[..n]);
        for (i, c) in list[..first_facet].iter().enumerate() {
            let e2 = c.e2 as usize;
            bb.idx[next[e2] as usize] = i as u32;
            next[e2] += 1;
        }
        self.contacts.indexed = true;
    }

    /// The sums per body by the by-ball index when `gather` (in parallel
    /// over balls, the same bits as a serial pass:
    /// [`crate::model::ByBody`]; otherwise the force loop summed them and
    /// only their finiteness is checked, in parallel when `parallel`), then,
    /// when something reads them, events, stiffness sums and model advice
    /// in contact order; `events` is the union of the contacts' event bits.
    /// Returns the first contact whose force or moment is not finite.
    fn sum_forces(&mut self, gather: bool, parallel: bool, events: u32) -> Option<usize> {
        let list = &self.contacts.list;
        let bb = &self.scratch.by_body;
        let first_facet = list.partition_point(|c| c.kind == ContactKind::BallBall);
        let b = &mut self.bodies.balls;
        let contrib = &self.scratch.contrib;
        let one = |i: usize| -> (Vec2, f64) {
            let (mut f, mut m) = (Vec2::ZERO, 0.0);
            // Ascending contact index: where the ball is end 2 (contacts of
            // lower balls), its own ball-ball contacts, its facet contacts.
            for &k in &bb.idx[bb.start[i] as usize..bb.start[i + 1] as usize] {
                let c = &contrib[k as usize];
                f += c.force;
                m += c.m2;
            }
            let own = &contrib[bb.own[i] as usize..bb.own[i + 1] as usize];
            let facets = &contrib[bb.own_facet[i] as usize..bb.own_facet[i + 1] as usize];
            for c in own.iter().chain(facets) {
                f -= c.force;
                m += c.m1;
            }
            (f, m)
        };
        const BODY_CHUNK: usize = 1024;
        let finite = if gather {
            b.force_contact
                .par_chunks_mut(BODY_CHUNK)
                .zip(b.moment_contact.par_chunks_mut(BODY_CHUNK))
                .enumerate()
                .map(|(k, (fs, ms))| {
                    let mut ok = true;
                    for (j, (f, m)) in fs.iter_mut().zip(ms.iter_mut()).enumerate() {
                        (*f, *m) = one(k * BODY_CHUNK + j);
                        ok &= f.is_finite() && m.is_finite();
                    }
                    ok
                })
                .reduce(|| true, |a, b| a && b)
        } else if parallel {
            // Summed during the force loop (`Sink`).
            b.force_contact
                .par_chunks(4 * BODY_CHUNK)
                .zip(b.moment_contact.par_chunks(4 * BODY_CHUNK))
                .all(|(fs, ms)| all_finite(fs, ms))
        } else {
            // One thread: summed during the force loop (`Sink`).
            all_finite(&b.force_contact, &b.moment_contact)
        };
        for w in &mut self.bodies.walls {
            w.force_contact = Vec2::ZERO;
            w.moment_contact = 0.0;
        }
        let mut walls_ok = true;
        let (pos, radius) = (&b.pos, &b.radius);
        for c in &list[first_facet..] {
            if c.active {
                let w = &mut self.bodies.walls[c.e2 as usize];
                let ctr = w.rotation_center();
                let (f, e1) = (c.force(), c.e1 as usize);
                let point = c.point_from(pos[e1], radius[e1]);
                w.force_contact += f;
                w.moment_contact += (point - ctr).cross(f) + c.moment;
                walls_ok &= f.is_finite() && c.moment.is_finite();
            }
        }
        if self.run.want_ratios {
            let mut f_abs = std::mem::take(&mut self.scratch.sums.f_abs);
            self.contact_force_magnitudes(&mut f_abs);
            self.scratch.sums.f_abs = f_abs;
        }
        let auto = !matches!(self.setup.timestep.mode, TimestepMode::Fix(_));
        self.scratch.events.clear();
        if auto || events & event::WARN != 0 || (self.run.want_events && events != 0) {
            self.contact_events_and_stiffness(auto);
        }
        if finite && walls_ok {
            return None;
        }
        self.contacts
            .list
            .iter()
            .position(|c| c.active && !(c.force().is_finite() && c.moment.is_finite()))
    }

    /// Events for callbacks, stiffness sums for the automatic timestep and
    /// a model's advice, in contact order.
    fn contact_events_and_stiffness(&mut self, auto: bool) {
        let n = self.bodies.balls.len();
        if auto {
            self.scratch.sums.k_tran.clear();
            self.scratch.sums.k_tran.resize(n, 0.0);
            self.scratch.sums.k_rot.clear();
            self.scratch.sums.k_rot.resize(n, 0.0);
        }
        let dt = self.clock.dt;
        let mut advice: Option<usize> = None;
        for i in 0..self.contacts.list.len() {
            let c = &self.contacts.list[i];
            if c.events != 0 {
                let ev = c.events & !event::WARN;
                if ev != 0 && self.run.want_events {
                    self.scratch.events.push((c.id, ev, c.model));
                }
                if c.events & event::WARN != 0
                    && advice.is_none()
                    && !self.run.warned_models.contains(&c.model)
                {
                    advice = Some(i);
                }
            }
            if auto && c.model as usize != Registry::NULL {
                let k = self
                    .models
                    .registry
                    .get(c.model as usize)
                    .stiffness(self.contacts.row(i), dt);
                self.add_stiffness(i, k);
            }
        }
        if let Some(i) = advice {
            let c = &self.contacts.list[i];
            let m = self.models.registry.get(c.model as usize).get();
            self.run.warned_models.push(c.model);
            if let Some(msg) = m.warning(self.contacts.row(i), dt) {
                self.run.warnings.push(format!("contact {}: {msg}", c.id));
            }
        }
    }
}

/// Contacts of one built-in model, run with its law statically dispatched,
/// in two passes per group of [`GROUP`] contacts: the ball–ball
/// geometry, then the law.
struct StaticRun<'a, 'b, S: SumSink> {
    ctx: &'a ForceCtx<'b>,
    list: &'a mut [crate::model::contact::Contact],
    data: &'a mut [f64],
    stride: usize,
    /// Where each contact's force goes once its law has run, if anywhere.
    sink: S,
    _ctx: std::marker::PhantomData<&'b ()>,
}

impl<S: SumSink> crate::contact_models::ModelVisitor for StaticRun<'_, '_, S> {
    /// (union of the event bits, contacts done): the run ends at the first
    /// contact of another model.
    type Out = (u32, usize);
    #[inline(always)]
    fn visit<M: ContactModel>(self, m: &M) -> (u32, usize) {
        let Some(id) = self.list.first().map(|c| c.model) else {
            return (0, 0);
        };
        let ctx = self.ctx;
        let v = BallView::new(ctx.w, ctx.mass);
        let (list, data, stride, sink) = (self.list, self.data, self.stride, self.sink);
        let count = list.len().min(data.len() / stride.max(1));
        let mut ev = 0;
        let mut done = 0;
        // Two passes per group of contacts: first the geometry of the
        // ball–ball ones (independent contacts, so their square roots and
        // divisions overlap), then the law. One pass would chain each
        // contact's law onto its own geometry.
        while done < count {
            let end = (done + GROUP).min(count);
            let mut stop = end;
            let (lp, dp) = (list.as_ptr(), data.as_ptr());
            for (k, c) in list[done..end].iter_mut().enumerate() {
                // Both lines of a record some contacts ahead (the
                // hardware's prefetcher stops at each 4 KiB page; these
                // streams cross one every 46 records).
                crate::platform::prefetch_span(lp.wrapping_add(done + k + AHEAD_GEOMETRY), 1);
                if c.model != id {
                    stop = done + k;
                    break;
                }
                if let Some((e1, e2)) = v.ends(c) {
                    v.prefetch(e1, true);
                    // SAFETY: `ends` gives ends below `v.n`.
                    let g = unsafe { v.geometry(e1, e2) };
                    c.gap = g.gap;
                    c.normal = g.normal;
                }
            }
            for (k, (c, row)) in list[done..stop]
                .iter_mut()
                .zip(data[done * stride..stop * stride].chunks_exact_mut(stride))
                .enumerate()
            {
                crate::platform::prefetch_span(
                    dp.wrapping_add((done + k + AHEAD_LAW) * stride),
                    stride,
                );
                if let Some((e1, e2)) = v.ends(c) {
                    // The geometry of the first pass (its other fields
                    // are not read by the law).
                    let g = crate::model::detect::Geometry {
                        gap: c.gap,
                        normal: c.normal,
                        point: Vec2::ZERO,
                        facet: 0,
                        branch: Vec2::ZERO,
                    };
                    v.prefetch(e1, false);
                    // SAFETY: `ends` gives ends below `v.n`.
                    let (r1, r2) =
                        unsafe { (*v.radius.get_unchecked(e1), *v.radius.get_unchecked(e2)) };
                    ctx.apply_law(m, c, row, &g, r1, |_, g| {
                        // SAFETY: as above.
                        unsafe { v.relative_motion(e1, e2, g, ctx.dt) }
                    });
                    sink.prefetch(e1);
                    if c.active {
                        sink.add_pair(c, (e1, e2), (r1, r2));
                    }
                } else {
                    ctx.contact_with(m, c, row);
                    sink.add(c);
                }
                ev |= c.events;
            }
            done = stop;
            if stop < end {
                break;
            }
        }
        (ev, done)
    }
}

/// The balls' columns and the periodic lengths the ball–ball law reads,
/// taken out of the world once per run of contacts (so the loop holds them
/// in registers). Its arithmetic is that of `World::pair_geometry` and
/// `ForceCtx::relative_motion`, operation for operation: the same bits.
/// Every column has `n` elements, so one test of a contact's two ends
/// replaces a bounds check at each of their dozen reads.
struct BallView<'a> {
    /// Length of every column.
    n: usize,
    pos: &'a [Vec2],
    vel: &'a [Vec2],
    spin: &'a [f64],
    radius: &'a [f64],
    /// Inertial masses.
    mass: &'a [f64],
    /// Period along x and y (0: not periodic).
    period: [f64; 2],
}

impl<'a> BallView<'a> {
    fn new(w: &'a World, mass: &'a [f64]) -> Self {
        let b = &w.bodies.balls;
        // `Domain::periods().0`, written out: calling it here made the
        // compiler lay out the contact loop worse (+9 % instructions on the
        // peer bed, callgrind), for the same values.
        let mut period = [0.0; 2];
        if let Some(d) = &w.setup.domain {
            for (k, p) in period.iter_mut().enumerate() {
                if d.cond[k] == crate::model::domain::Condition::Periodic {
                    *p = if k == 0 {
                        d.hi.x - d.lo.x
                    } else {
                        d.hi.y - d.lo.y
                    };
                }
            }
        }
        let n = b
            .pos
            .len()
            .min(b.vel.len())
            .min(b.spin.len())
            .min(b.radius.len())
            .min(mass.len());
        BallView {
            n,
            pos: &b.pos[..n],
            vel: &b.vel[..n],
            spin: &b.spin[..n],
            radius: &b.radius[..n],
            mass: &mass[..n],
            period,
        }
    }

    /// Prefetches the columns the geometry (`geometry`) or the relative
    /// motion reads [`AHEAD_BALLS`] balls past `e1`: ahead of end 2's
    /// stream, which leads end 1's by up to three rows of a bed stored
    /// row by row.
    #[inline(always)]
    fn prefetch(&self, e1: usize, geometry: bool) {
        let b = e1 + AHEAD_BALLS;
        if geometry {
            crate::platform::prefetch(self.pos.as_ptr().wrapping_add(b));
            crate::platform::prefetch(self.radius.as_ptr().wrapping_add(b));
        } else {
            crate::platform::prefetch(self.vel.as_ptr().wrapping_add(b));
            crate::platform::prefetch(self.spin.as_ptr().wrapping_add(b));
            crate::platform::prefetch(self.mass.as_ptr().wrapping_add(b));
        }
    }

    /// The two balls of a ball–ball contact whose ends both lie in the
    /// view, for [`BallView::geometry`] and [`BallView::relative_motion`].
    #[inline(always)]
    fn ends(&self, c: &crate::model::contact::Contact) -> Option<(usize, usize)> {
        let (e1, e2) = (c.e1 as usize, c.e2 as usize);
        (c.kind == ContactKind::BallBall && e1 < self.n && e2 < self.n).then_some((e1, e2))
    }

    /// `World::pair_geometry` of two balls.
    ///
    /// # Safety
    /// `e1` and `e2` are below `self.n`.
    #[inline(always)]
    unsafe fn geometry(&self, e1: usize, e2: usize) -> crate::model::detect::Geometry {
        debug_assert!(e1 < self.n && e2 < self.n);
        // SAFETY: the caller's bound, and every column has `n` elements.
        let (p1, p2, r1, r2) = unsafe {
            (
                *self.pos.get_unchecked(e1),
                *self.pos.get_unchecked(e2),
                *self.radius.get_unchecked(e1),
                *self.radius.get_unchecked(e2),
            )
        };
        let mut d = p2 - p1;
        let [lx, ly] = self.period;
        if lx > 0.0 && d.x.abs() >= 0.5 * lx {
            d.x -= lx * (d.x / lx).round();
        }
        if ly > 0.0 && d.y.abs() >= 0.5 * ly {
            d.y -= ly * (d.y / ly).round();
        }
        let dist = d.length();
        let normal = if dist > 0.0 {
            d / dist
        } else {
            Vec2::new(1.0, 0.0)
        };
        let gap = dist - r1 - r2;
        crate::model::detect::Geometry {
            gap,
            normal,
            point: p1 + normal * (r1 + 0.5 * gap),
            facet: 0,
            branch: d,
        }
    }

    /// `ForceCtx::relative_motion` of two balls.
    ///
    /// # Safety
    /// `e1` and `e2` are below `self.n`.
    #[inline(always)]
    unsafe fn relative_motion(
        &self,
        e1: usize,
        e2: usize,
        g: &crate::model::detect::Geometry,
        dt: f64,
    ) -> Motion {
        debug_assert!(e1 < self.n && e2 < self.n);
        // SAFETY: the caller's bound, and every column has `n` elements.
        let (m1, m2, r1, r2, v1, v2, w1, w2) = unsafe {
            (
                *self.mass.get_unchecked(e1),
                *self.mass.get_unchecked(e2),
                *self.radius.get_unchecked(e1),
                *self.radius.get_unchecked(e2),
                *self.vel.get_unchecked(e1),
                *self.vel.get_unchecked(e2),
                *self.spin.get_unchecked(e1),
                *self.spin.get_unchecked(e2),
            )
        };
        Motion::of_pair(
            g.normal,
            v2 - v1,
            (w1, w2),
            (r1 + 0.5 * g.gap, r2 + 0.5 * g.gap),
            m1 * m2 / (m1 + m2),
            r2,
            dt,
        )
    }
}

/// The relative motion of a contact over a step: what the law needs
/// besides the geometry.
#[derive(Clone, Copy, Debug)]
struct Motion {
    /// Normal displacement of end 2's contact point relative to end 1's
    /// (positive = opening).
    dn: f64,
    /// Shear displacement (along the normal turned +90°).
    ds: f64,
    /// Relative rotation (end 2 minus end 1).
    dtheta: f64,
    /// Effective inertial mass.
    m_eff: f64,
    /// Radius of end 2 (0 for a facet).
    r2: f64,
}

impl Motion {
    /// From the velocity of end 2 relative to end 1 at their centres `dv`
    /// (a wall's velocity at the contact point for a facet), the spins
    /// (ω₁, ω₂) and the arms (a₁, a₂) from the centres to the contact point
    /// along the normal n: the contact points move at v + ω × (±a n), so
    /// Δuₙ = (dv·n)Δt and Δuₛ = (dv·t − ω₁a₁ − ω₂a₂)Δt with t = n turned
    /// +90° (a facet's spin acts through its velocity, a₂ = 0).
    #[inline(always)]
    fn of_pair(
        n: Vec2,
        dv: Vec2,
        (w1, w2): (f64, f64),
        (a1, a2): (f64, f64),
        m_eff: f64,
        r2: f64,
        dt: f64,
    ) -> Motion {
        let t = n.perp();
        Motion {
            dn: dv.dot(n) * dt,
            ds: (dv.dot(t) - (w1 * a1 + w2 * a2)) * dt,
            dtheta: (w2 - w1) * dt,
            m_eff,
            r2,
        }
    }
}

/// The relative motion over a step of contact `c` with geometry `g`
/// (see [`Motion`]).
#[inline(always)]
fn motion_of(
    w: &World,
    c: &crate::model::contact::Contact,
    g: &crate::model::detect::Geometry,
    dt: f64,
) -> Motion {
    let (e1, e2) = (c.e1 as usize, c.e2 as usize);
    let b = &w.bodies.balls;
    let m1 = b.mass(e1) * b.mass_scale(e1);
    let a1 = b.radius[e1] + 0.5 * g.gap;
    match c.kind {
        ContactKind::BallBall => {
            let m2 = b.mass(e2) * b.mass_scale(e2);
            let r2 = b.radius[e2];
            Motion::of_pair(
                g.normal,
                b.vel[e2] - b.vel[e1],
                (b.spin[e1], b.spin[e2]),
                (a1, r2 + 0.5 * g.gap),
                m1 * m2 / (m1 + m2),
                r2,
                dt,
            )
        }
        ContactKind::BallFacet => {
            let wall = &w.bodies.walls[e2];
            Motion::of_pair(
                g.normal,
                wall.velocity_at(g.point) - b.vel[e1],
                (b.spin[e1], wall.spin),
                (a1, 0.0),
                m1,
                0.0,
                dt,
            )
        }
    }
}

impl World {
    /// The relative normal and shear displacement and rotation of active
    /// contact `c` over the last step, as its law received them (the
    /// force budget's work).
    pub(crate) fn contact_increments(&self, c: &crate::model::contact::Contact) -> (f64, f64, f64) {
        let g = self.pair_geometry(c.kind, c.e1 as usize, c.e2 as usize, c.facet as usize);
        let m = motion_of(self, c, &g, self.clock.dt);
        (m.dn, m.ds, m.dtheta)
    }
}

/// A contact's part of its ends' sums (the parallel force stage's per-ball
/// sums read these instead of the contact records). An inactive contact's
/// is zero: adding +0.0 to a sum that started at +0.0 leaves its bits as
/// they are (such a sum is never −0.0), so the sums need not test activity
/// and still equal the one-thread sums, which skip inactive contacts.
#[derive(Clone, Copy, Debug, Default)]
pub struct Contrib {
    /// Force on end 2 (end 1 receives the opposite).
    force: Vec2,
    /// Moment on end 1.
    m1: f64,
    /// Moment on end 2 (ball–ball).
    m2: f64,
}

/// The contributions of the contacts `list` to their balls' sums, into
/// `out` (the arithmetic of [`Sink::add`]).
#[inline]
fn contributions(list: &[crate::model::contact::Contact], radius: &[f64], out: &mut [Contrib]) {
    for (c, o) in list.iter().zip(out.iter_mut()) {
        if !c.active {
            *o = Contrib::default();
            continue;
        }
        o.force = c.force();
        let (m1, m2) = end_moments(c, radius);
        o.m1 = m1;
        o.m2 = m2;
    }
}

/// The moments of an active contact on end 1 and end 2 (end 2: ball–ball
/// only). The contact point lies on the normal at the arms a₁ = r₁ + g/2
/// and a₂ = r₂ + g/2 from the centres, so (x_c − x₁) × (−F) = −a₁Fₛ and
/// (x_c − x₂) × F = −a₂Fₛ: only the shear force turns the balls (the
/// normal force points through both centres), plus the model's moment.
#[inline(always)]
fn end_moments(c: &crate::model::contact::Contact, radius: &[f64]) -> (f64, f64) {
    let r1 = radius[c.e1 as usize];
    if c.kind == ContactKind::BallBall {
        let (a1, a2) = c.arms(r1, radius[c.e2 as usize]);
        (-a1 * c.fs - c.moment, -a2 * c.fs + c.moment)
    } else {
        (-(r1 + 0.5 * c.gap) * c.fs - c.moment, 0.0)
    }
}

crate::platform::avx2_twin!(
    /// [`ForceCtx::chunk_body`], built twice, as is and with AVX2, chosen
    /// at run time; the same operations either way (no fused
    /// multiply–add), so the same bits. The forces are summed later.
    fn chunk_twins => chunk_of(
        ctx: &ForceCtx,
        base: usize,
        list: &mut [crate::model::contact::Contact],
        data: &mut [f64],
        stride: usize,
        sink: NoSums,
    ) -> Result<u32, (usize, String)>
);

crate::platform::avx2_twin!(
    /// [`chunk_twins`] adding every contact's force to its balls' sums.
    fn chunk_all_twins => chunk_of(
        ctx: &ForceCtx,
        base: usize,
        list: &mut [crate::model::contact::Contact],
        data: &mut [f64],
        stride: usize,
        sink: AllSums,
    ) -> Result<u32, (usize, String)>
);

crate::platform::avx2_twin!(
    /// [`chunk_twins`] adding the forces to the sums of one segment's balls.
    fn chunk_segment_twins => chunk_of(
        ctx: &ForceCtx,
        base: usize,
        list: &mut [crate::model::contact::Contact],
        data: &mut [f64],
        stride: usize,
        sink: SegmentSums,
    ) -> Result<u32, (usize, String)>
);

/// The twins' body.
#[inline(always)]
fn chunk_of<S: SumSink>(
    ctx: &ForceCtx,
    base: usize,
    list: &mut [crate::model::contact::Contact],
    data: &mut [f64],
    stride: usize,
    sink: S,
) -> Result<u32, (usize, String)> {
    ctx.chunk_body(base, list, data, stride, sink)
}

/// Whether every force and moment is finite. Branch-free so that it
/// vectorises: 0·x is ±0 for a finite x and NaN otherwise, and NaN stays
/// in a sum; four sums keep the additions independent.
fn all_finite(fs: &[Vec2], ms: &[f64]) -> bool {
    let mut acc = [0.0f64; 4];
    let (fc, fr) = (fs.chunks_exact(2), fs.chunks_exact(2).remainder());
    for f in fc {
        acc[0] += f[0].x * 0.0;
        acc[1] += f[0].y * 0.0;
        acc[2] += f[1].x * 0.0;
        acc[3] += f[1].y * 0.0;
    }
    let (mc, mr) = (ms.chunks_exact(4), ms.chunks_exact(4).remainder());
    for m in mc {
        for k in 0..4 {
            acc[k] += m[k] * 0.0;
        }
    }
    let tail = fr.iter().all(|f| f.is_finite()) && mr.iter().all(|m| m.is_finite());
    tail && acc.iter().all(|a| *a == 0.0)
}

/// Length of the segments of the owned parallel sums: one per thread
/// (each cut shares the balls around it), whole chunks.
fn segment_len(n: usize, threads: usize) -> usize {
    let per = n.div_ceil(threads.max(1));
    per.div_ceil(CHUNK).max(1) * CHUNK
}

/// The per-ball sums, written by the tasks of the owned parallel sums: each
/// ball by the one task that owns it ([`crate::model::Owners`]).
struct OwnedSums {
    force: *mut Vec2,
    moment: *mut f64,
    len: usize,
}

// SAFETY: the tasks write disjoint balls (each ball has one owner, and the
// shared ones are written after the tasks), so no two threads touch one
// element.
unsafe impl Sync for OwnedSums {}

impl OwnedSums {
    fn new(force: &mut [Vec2], moment: &mut [f64]) -> Self {
        assert_eq!(force.len(), moment.len());
        OwnedSums {
            force: force.as_mut_ptr(),
            moment: moment.as_mut_ptr(),
            len: force.len(),
        }
    }
    /// Adds to ball `b`'s sums; only its owner's task may call this.
    #[inline(always)]
    fn add(&self, b: usize, f: Vec2, m: f64) {
        assert!(b < self.len);
        // SAFETY: in bounds (checked), and only the owner of `b` writes it
        // (see the type's documentation).
        unsafe {
            *self.force.add(b) += f;
            *self.moment.add(b) += m;
        }
    }
}

/// Where the force loop adds each contact's force and moments to its
/// balls' sums as the law gives them, in contact order (done in the law's
/// pass, the record, the radii and the force are still in registers):
/// [`NoSums`] (the by-ball gather sums later), [`AllSums`] (one thread)
/// or [`SegmentSums`] (the owned parallel sums). Each is a type of its
/// own, so the loop is compiled for it.
trait SumSink: Copy {
    /// The sums added to (`None`: none).
    fn target(&self) -> Option<AllSums<'_>>;
    /// Whether ball `b`'s sums are this sink's to add to.
    fn takes(&self, b: usize) -> bool;
    /// Prefetches the sums the loop will add to, ahead of end 2's stream
    /// as [`BallView::prefetch`] does.
    fn prefetch(&self, e1: usize);

    /// Adds an active ball–ball contact between balls `e1` and `e2` of
    /// radii `r1` and `r2` (the arithmetic of [`end_moments`]).
    #[inline(always)]
    fn add_pair(
        &self,
        c: &crate::model::contact::Contact,
        (e1, e2): (usize, usize),
        (r1, r2): (f64, f64),
    ) {
        let Some(all) = self.target() else { return };
        let f = c.force();
        let (a1, a2) = c.arms(r1, r2);
        if self.takes(e1) {
            all.sums.add(e1, -f, -a1 * c.fs - c.moment);
        }
        if self.takes(e2) {
            all.sums.add(e2, f, -a2 * c.fs + c.moment);
        }
    }

    /// Adds any contact (nothing if it is inactive).
    #[inline(always)]
    fn add(&self, c: &crate::model::contact::Contact) {
        let Some(all) = self.target() else { return };
        if !c.active {
            return;
        }
        let f = c.force();
        let (m1, m2) = end_moments(c, all.radius);
        let e1 = c.e1 as usize;
        if self.takes(e1) {
            all.sums.add(e1, -f, m1);
        }
        if c.kind == ContactKind::BallBall {
            let e2 = c.e2 as usize;
            if self.takes(e2) {
                all.sums.add(e2, f, m2);
            }
        }
    }
}

/// No sums in the loop.
#[derive(Clone, Copy)]
struct NoSums;

impl SumSink for NoSums {
    #[inline(always)]
    fn target(&self) -> Option<AllSums<'_>> {
        None
    }
    #[inline(always)]
    fn takes(&self, _: usize) -> bool {
        false
    }
    #[inline(always)]
    fn prefetch(&self, _: usize) {}
}

/// Every ball's sums (one thread).
#[derive(Clone, Copy)]
struct AllSums<'a> {
    sums: &'a OwnedSums,
    radius: &'a [f64],
}

impl SumSink for AllSums<'_> {
    #[inline(always)]
    fn target(&self) -> Option<AllSums<'_>> {
        Some(*self)
    }
    #[inline(always)]
    fn takes(&self, _: usize) -> bool {
        true
    }
    #[inline(always)]
    fn prefetch(&self, e1: usize) {
        let b = e1 + AHEAD_BALLS;
        crate::platform::prefetch(self.sums.force.wrapping_add(b));
        crate::platform::prefetch(self.sums.moment.wrapping_add(b));
    }
}

/// The sums of the balls segment `seg` owns ([`crate::model::Owners`]).
#[derive(Clone, Copy)]
struct SegmentSums<'a> {
    all: AllSums<'a>,
    owner: &'a [u32],
    seg: u32,
}

impl SumSink for SegmentSums<'_> {
    #[inline(always)]
    fn target(&self) -> Option<AllSums<'_>> {
        Some(self.all)
    }
    #[inline(always)]
    fn takes(&self, b: usize) -> bool {
        self.owner.get(b) == Some(&self.seg)
    }
    #[inline(always)]
    fn prefetch(&self, e1: usize) {
        self.all.prefetch(e1);
        crate::platform::prefetch(self.owner.as_ptr().wrapping_add(e1 + AHEAD_BALLS));
    }
}

/// The sums of the shared balls, from the contacts that reach
/// them, in contact order.
fn add_shared_sums(
    list: &[crate::model::contact::Contact],
    owners: &Owners,
    radius: &[f64],
    fc: &mut [Vec2],
    mc: &mut [f64],
) {
    let shared = |b: usize| owners.owner[b] == Owners::SHARED;
    for &k in &owners.shared {
        let c = &list[k as usize];
        if !c.active {
            continue;
        }
        let f = c.force();
        let (m1, m2) = end_moments(c, radius);
        let e1 = c.e1 as usize;
        if shared(e1) {
            fc[e1] -= f;
            mc[e1] += m1;
        }
        if c.kind == ContactKind::BallBall {
            let e2 = c.e2 as usize;
            if shared(e2) {
                fc[e2] += f;
                mc[e2] += m2;
            }
        }
    }
}

/// Read-only context of the force stage.
#[derive(Clone, Copy)]
struct ForceCtx<'a> {
    w: &'a World,
    /// Inertial mass of each ball (mass × mass scale).
    mass: &'a [f64],
    dt: f64,
    can_fail: bool,
    track: bool,
    /// Each contact model's timer, while the cost profile is on.
    timers: Option<&'a [crate::model::profile::ModelTimer]>,
}

impl ForceCtx<'_> {
    /// The contacts `list` (rows in `data`), `base` the index of the first:
    /// models with a batched law (plugins) in batches of consecutive
    /// contacts of one model, the others one by one ([`chunk_twins`]
    /// runs it in its two builds).
    #[inline(always)]
    fn chunk_body<S: SumSink>(
        &self,
        base: usize,
        list: &mut [crate::model::contact::Contact],
        data: &mut [f64],
        stride: usize,
        sink: S,
    ) -> Result<u32, (usize, String)> {
        let mut events = 0;
        // Runs of contacts of one model (a scene's contacts mostly share
        // one): batched laws (plugins) in batches, built-ins with the law
        // compiled for their type, other models through the trait object.
        let mut k = 0;
        while k < list.len() {
            let id = list[k].model;
            let model = self.w.models.registry.get(id as usize);
            // The cost profile times each run of contacts of one model.
            let timed = self
                .timers
                .and_then(|t| t.get(id as usize))
                .map(|t| (t, std::time::Instant::now(), k));
            let run = StaticRun {
                ctx: self,
                list: &mut list[k..],
                data: &mut data[k * stride..],
                stride,
                sink,
                _ctx: std::marker::PhantomData,
            };
            if model.batch_law().is_none() {
                if let Some((ev, done)) = model.visit(run) {
                    events |= ev;
                    k += done;
                    if let Some((t, t0, k0)) = timed {
                        t.add(t0, k - k0);
                    }
                    continue;
                }
            }
            let end = k + list[k..].iter().take_while(|c| c.model == id).count();
            if let Some(law) = model.batch_law() {
                let mut ins = [BatchIn::default(); BATCH];
                let mut outs = [BatchOut::default(); BATCH];
                let mut idx = [0usize; BATCH];
                let v = BallView::new(self.w, self.mass);
                for start in (k..end).step_by(BATCH) {
                    let stop = (start + BATCH).min(end);
                    for j in start..stop {
                        // As in the built-in loop: the record ahead, this
                        // contact's row (the law reads it after the
                        // batch is gathered), the balls ahead.
                        crate::platform::prefetch_span(
                            list.as_ptr().wrapping_add(j + AHEAD_GEOMETRY),
                            1,
                        );
                        let row = &mut data[j * stride..(j + 1) * stride];
                        crate::platform::prefetch_span(row.as_ptr(), stride);
                        if let Some((e1, _)) = v.ends(&list[j]) {
                            v.prefetch(e1, true);
                            v.prefetch(e1, false);
                        }
                        ins[j - start] = self.batch_input(&v, &mut list[j], row);
                        idx[j - start] = j;
                    }
                    let nb = stop - start;
                    Self::flush(law, &ins[..nb], &mut outs[..nb], &idx[..nb], list)
                        .map_err(|(j, m)| (base + j, m))?;
                    events |= list[start..stop].iter().fold(0, |e, c| e | c.events);
                    list[start..stop].iter().for_each(|c| sink.add(c));
                }
            } else {
                let m = model.get();
                for j in k..end {
                    let row = &mut data[j * stride..(j + 1) * stride];
                    self.contact_with(m, &mut list[j], row);
                    events |= list[j].events;
                    sink.add(&list[j]);
                }
            }
            k = end;
            if let Some((t, t0, k0)) = timed {
                t.add(t0, k - k0);
            }
        }
        Ok(events)
    }

    /// One call of a batched law; applies the outputs to the contacts.
    fn flush(
        law: &dyn BatchLaw,
        ins: &[BatchIn],
        outs: &mut [BatchOut],
        idx: &[usize],
        list: &mut [crate::model::contact::Contact],
    ) -> Result<(), (usize, String)> {
        law.forces(ins, outs)
            .map_err(|e| (idx[e.index], e.message))?;
        for (o, &k) in outs.iter().zip(idx) {
            let c = &mut list[k];
            let active = o.active != 0;
            c.fn_ = if active { o.fn_ } else { 0.0 };
            c.fs = if active { o.fs } else { 0.0 };
            c.moment = if active { o.moment } else { 0.0 };
            // Events raised on the step a contact parts (a bridge's rupture,
            // slip ending) still reach callbacks.
            c.events = (o.events & !event::ACTIVATED)
                | if active && !c.active {
                    event::ACTIVATED
                } else {
                    0
                };
            c.active = active;
        }
        Ok(())
    }

    /// Geometry of a contact and its batch input (ball–ball contacts
    /// through `v`, as the built-in models' loop reads them).
    #[inline(always)]
    fn batch_input(
        &self,
        v: &BallView,
        c: &mut crate::model::contact::Contact,
        row: &mut [f64],
    ) -> BatchIn {
        let (g, dn, ds, dth, m_eff, r2) = if let Some((e1, e2)) = v.ends(c) {
            // SAFETY: `ends` gives ends below `v.n`.
            let g = unsafe { v.geometry(e1, e2) };
            // SAFETY: as above.
            let m = unsafe { v.relative_motion(e1, e2, &g, self.dt) };
            (g, m.dn, m.ds, m.dtheta, m.m_eff, m.r2)
        } else {
            self.kinematics(c)
        };
        c.gap = g.gap;
        c.normal = g.normal;
        c.facet = g.facet;
        c.events = 0;
        BatchIn {
            slots: row.as_mut_ptr(),
            contact_id: c.id,
            gap: g.gap,
            dn,
            ds,
            dtheta: dth,
            dt: self.dt,
            r1: self.w.bodies.balls.radius[c.e1 as usize],
            r2,
            m_eff,
            normal: [g.normal.x, g.normal.y],
            point: [g.point.x, g.point.y],
            kind: (c.kind == ContactKind::BallFacet) as u32,
            was_active: c.active as u32,
            can_fail: self.can_fail as u32,
            track_energy: self.track as u32,
        }
    }

    /// Geometry, relative displacement over the step (normal and shear),
    /// relative rotation, effective mass and radius of end 2 (0 for a facet).
    #[inline(always)]
    fn kinematics(
        &self,
        c: &crate::model::contact::Contact,
    ) -> (crate::model::detect::Geometry, f64, f64, f64, f64, f64) {
        let g = self
            .w
            .pair_geometry(c.kind, c.e1 as usize, c.e2 as usize, c.facet as usize);
        let m = self.relative_motion(c, &g);
        (g, m.dn, m.ds, m.dtheta, m.m_eff, m.r2)
    }

    /// Relative motion over the step of a contact of geometry `g` (only
    /// active contacts need it): see [`Motion`].
    #[inline(always)]
    fn relative_motion(
        &self,
        c: &crate::model::contact::Contact,
        g: &crate::model::detect::Geometry,
    ) -> Motion {
        motion_of(self.w, c, g, self.dt)
    }

    /// The law of one contact: geometry, activity, the model's law, the
    /// record's normal and shear force (always inlined: `M` is a built-in model's type in
    /// the loop of [`StaticRun`], `dyn ContactModel` for other models).
    #[inline(always)]
    fn contact_with<M: ContactModel + ?Sized>(
        &self,
        model: &M,
        c: &mut crate::model::contact::Contact,
        row: &mut [f64],
    ) {
        let g = self
            .w
            .pair_geometry(c.kind, c.e1 as usize, c.e2 as usize, c.facet as usize);
        let r1 = self.w.bodies.balls.radius[c.e1 as usize];
        self.apply_law(model, c, row, &g, r1, |c, g| self.relative_motion(c, g));
    }

    /// Stores the geometry `g` in the contact, runs the law when the model
    /// finds it active (`motion` gives the relative displacement and
    /// rotation, the effective mass and the radius of end 2) and stores the
    /// normal and shear force and the moment (the global force is derived,
    /// [`crate::model::contact::Contact::force`]).
    #[inline(always)]
    fn apply_law<M: ContactModel + ?Sized>(
        &self,
        model: &M,
        c: &mut crate::model::contact::Contact,
        row: &mut [f64],
        g: &crate::model::detect::Geometry,
        r1: f64,
        motion: impl FnOnce(&crate::model::contact::Contact, &crate::model::detect::Geometry) -> Motion,
    ) {
        c.gap = g.gap;
        c.normal = g.normal;
        c.facet = g.facet;
        c.events = 0;
        let active = model.is_active(row, g.gap);
        if active {
            let mo = motion(c, g);
            let inp = FdInput {
                gap: g.gap,
                dn: mo.dn,
                ds: mo.ds,
                dtheta: mo.dtheta,
                dt: self.dt,
                normal: g.normal,
                geom: crate::contact_models::EndGeometry {
                    r1,
                    r2: mo.r2,
                    gap: g.gap,
                },
                m_eff: mo.m_eff,
                activated: !c.active,
                can_fail: self.can_fail,
                track_energy: self.track,
            };
            let mut out = FdOutput::default();
            model.force_displacement(row, &inp, &mut out);
            c.fn_ = out.fn_;
            c.fs = out.fs;
            c.moment = out.moment;
            c.events = out.events | if c.active { 0 } else { event::ACTIVATED };
        } else {
            if c.active {
                model.deactivate(row);
            }
            c.fn_ = 0.0;
            c.fs = 0.0;
            c.moment = 0.0;
        }
        c.active = active;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_one_non_finite_value_anywhere() {
        // Lengths that leave remainders after the pairs and the fours.
        for n in [0usize, 1, 2, 3, 5, 8, 9] {
            let fs: Vec<Vec2> = (0..n)
                .map(|i| Vec2::new(i as f64, -0.5 * i as f64))
                .collect();
            let ms: Vec<f64> = (0..n).map(|i| 1e300 * i as f64).collect();
            assert!(all_finite(&fs, &ms), "n = {n}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for k in 0..n {
                    let (mut f, mut m) = (fs.clone(), ms.clone());
                    f[k].y = bad;
                    assert!(!all_finite(&f, &ms), "n = {n}, force {k} = {bad}");
                    m[k] = bad;
                    assert!(!all_finite(&fs, &m), "n = {n}, moment {k} = {bad}");
                    f[k] = Vec2::new(bad, 0.0);
                    assert!(!all_finite(&f, &ms), "n = {n}, force {k}.x = {bad}");
                }
            }
        }
    }
}
