//! Clumps: rigid bodies made of overlapping discs (pebbles), PFC's model of
//! grains with shape (reference §4; thesis §4.1.1, quartz grains from their
//! outlines). A clump has one mass, centroid and moment of inertia, those
//! of the union of its pebbles with overlaps counted once ([`shape`]);
//! its pebbles never touch one another; their contact forces and moments
//! sum into the clump's, which moves by the law of motion of a rigid body.
//!
//! Pebbles are stored as balls (so the search, the contact models and the
//! force stage treat them as any disc) with the [`fix::PEBBLE`] flag: the
//! balls' law of motion leaves them to `World::move_clumps`, which sets
//! each pebble from its clump's pose (x = X + R(θ)·offset, v = V + ω×r,
//! spin ω), so a clump keeps its shape exactly. Ball commands, ranges and
//! lists pass over pebbles; pebble ids start at [`PEBBLE_ID_BASE`].
//!
//! Law of motion (centred differences as for balls, reference §8.2):
//! F = Σ f_p + F_app + M g, M_z = Σ (m_p + (x_p − X) × f_p) + M_app, local
//! damping −α|F_i| sign(v_i) per degree of freedom, V += F/M Δt,
//! ω += M_z/I Δt, X += V Δt, θ += ω Δt.
//!
//! Extending: a new per-clump value is a column of [`Clumps`] (pushed in
//! [`World::create_clump`], kept in `Clumps::retain`); a command is a
//! function in `command/clump.rs`.

pub mod generate;
pub mod pack;
pub mod shape;

use super::ball::{fix, NewBall};
use super::World;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};
use shape::{MassProps, Template};
use std::collections::BTreeMap;

/// Ids of pebbles (as balls) start here, apart from the balls' ids.
pub const PEBBLE_ID_BASE: u64 = 1 << 48;

/// No clump (a free ball).
pub const NONE: u32 = u32::MAX;

/// All clumps, their pebbles and the templates.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Clumps {
    /// Ids.
    pub id: Vec<u64>,
    /// Centroids.
    pub pos: Vec<Vec2>,
    /// Velocities (at the half step).
    pub vel: Vec<Vec2>,
    /// Spins (rad/s).
    pub spin: Vec<f64>,
    /// Rotation from the template (or creation) frame, rad.
    pub angle: Vec<f64>,
    /// Accumulated displacement of the centroid.
    pub disp: Vec<Vec2>,
    /// Densities.
    pub density: Vec<f64>,
    /// Local damping coefficients.
    pub damp: Vec<f64>,
    /// Mass properties per unit density (centroid in the creation frame).
    pub props: Vec<MassProps>,
    /// Fixed components ([`fix::VX`], [`fix::VY`], [`fix::SPIN`]).
    pub fixed: Vec<u8>,
    /// Applied forces.
    pub force_app: Vec<Vec2>,
    /// Applied moments.
    pub moment_app: Vec<f64>,
    /// Contact force sums of the last cycle.
    pub force_contact: Vec<Vec2>,
    /// Contact moment sums about the centroid, of the last cycle.
    pub moment_contact: Vec<f64>,
    /// Principal (long) axis of the clump's shape in its creation frame,
    /// rad in [0, π).
    #[serde(default)]
    pub axis0: Vec<f64>,
    /// Template name ("" for a clump made of given pebbles).
    pub template: Vec<String>,
    /// Groups: slot → name.
    pub groups: Vec<BTreeMap<String, String>>,
    /// Clump k's pebbles are `start[k]..start[k + 1]` of `pebble`/`offset`.
    pub start: Vec<u32>,
    /// Storage index of each pebble (a ball).
    pub pebble: Vec<u32>,
    /// Each pebble's centre from the centroid, in the creation frame.
    pub offset: Vec<Vec2>,
    /// Templates.
    pub templates: Vec<Template>,
    /// Inertial mass factors while timestep scaling is on (empty: all 1).
    #[serde(default)]
    pub mass_scale: Vec<f64>,
    /// Inertia factors, with `mass_scale`.
    #[serde(default)]
    pub moi_scale: Vec<f64>,
    /// Next pebble id (after [`PEBBLE_ID_BASE`]).
    pub next_pebble: u64,
    /// Clump of each ball (NONE for a free ball; balls added since the
    /// last rebuild are free).
    #[serde(skip)]
    pub(crate) owner: Vec<u32>,
    /// Id → storage index.
    #[serde(skip)]
    index: crate::model::ball::IdIndex,
}

/// What [`World::create_clump`] makes.
#[derive(Clone, Debug)]
pub struct NewClump {
    /// Id (None: one above the largest).
    pub id: Option<u64>,
    /// Pebbles (radius, centre) in the creation frame.
    pub pebbles: Vec<(f64, Vec2)>,
    /// Where the centroid goes (None: the pebbles stay where given).
    pub pos: Option<Vec2>,
    /// Rotation about the centroid, rad.
    pub angle: f64,
    /// Density.
    pub density: f64,
    /// Template name, if made from one.
    pub template: String,
    /// Group in the default slot.
    pub group: Option<String>,
}

impl Clumps {
    /// Number of clumps.
    pub fn len(&self) -> usize {
        self.id.len()
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
    /// Storage index of the clump with this id.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.index.get(&self.id, id)
    }
    /// Pebble range of clump `k` in `pebble`/`offset`.
    pub fn pebbles(&self, k: usize) -> std::ops::Range<usize> {
        self.start[k] as usize..self.start[k + 1] as usize
    }
    /// Inertial mass and inertia factors of clump `k` (1 unless the
    /// timestep is density-scaled).
    pub fn scales(&self, k: usize) -> (f64, f64) {
        match (self.mass_scale.get(k), self.moi_scale.get(k)) {
            (Some(&m), Some(&i)) => (m, i),
            _ => (1.0, 1.0),
        }
    }
    /// Orientation of clump `k`'s long axis, rad in [0, π) (0° and 180°
    /// are the same direction).
    pub fn axis(&self, k: usize) -> f64 {
        (self.axis0.get(k).copied().unwrap_or(0.0) + self.angle[k]).rem_euclid(std::f64::consts::PI)
    }
    /// Mean orientation of the long axes of `ks` (the doubled-angle
    /// circular mean, rad in [0, π)) and its strength R ∈ [0, 1] (1: all
    /// parallel, 0: no preferred direction); None without clumps.
    pub fn mean_axis(&self, ks: &[usize]) -> Option<(f64, f64)> {
        if ks.is_empty() {
            return None;
        }
        let (mut c, mut s) = (0.0, 0.0);
        for &k in ks {
            let t = 2.0 * self.axis(k);
            c += t.cos();
            s += t.sin();
        }
        let mean = (0.5 * s.atan2(c)).rem_euclid(std::f64::consts::PI);
        Some((mean, (c * c + s * s).sqrt() / ks.len() as f64))
    }
    /// The orientation fabric tensor of the long axes of `ks`, (1/N) Σ a⊗a
    /// with a the unit long axis: `[xx, xy, yy]` (trace 1; zero without
    /// clumps). Its principal values are (1 ± R)/2 with R the strength of
    /// [`Clumps::mean_axis`], so the anisotropy 2(λ₁ − λ₂)/(λ₁ + λ₂) is 2R
    /// and its major direction the mean axis.
    pub fn axis_fabric(&self, ks: &[usize]) -> [f64; 3] {
        if ks.is_empty() {
            return [0.0; 3];
        }
        let mut f = [0.0; 3];
        for &k in ks {
            let (s, c) = self.axis(k).sin_cos();
            f[0] += c * c;
            f[1] += c * s;
            f[2] += s * s;
        }
        f.map(|x| x / ks.len() as f64)
    }
    /// Counts of the long axes of `ks` in `bins` equal bins over [0°, 180°).
    pub fn axis_histogram(&self, ks: &[usize], bins: usize) -> Vec<u64> {
        let mut h = vec![0u64; bins.max(1)];
        for &k in ks {
            let b = (self.axis(k) / std::f64::consts::PI * h.len() as f64) as usize;
            h[b.min(bins.max(1) - 1)] += 1;
        }
        h
    }
    /// Mass.
    pub fn mass(&self, k: usize) -> f64 {
        self.density[k] * self.props[k].area
    }
    /// Moment of inertia about the centroid.
    pub fn moi(&self, k: usize) -> f64 {
        self.density[k] * self.props[k].polar
    }
    /// The template named `name`.
    pub fn template(&self, name: &str) -> Option<&Template> {
        self.templates
            .iter()
            .find(|t| t.name.eq_ignore_ascii_case(name))
    }
    /// The clump of ball `i` (None for a free ball).
    #[inline]
    pub fn owner_of(&self, i: usize) -> Option<usize> {
        match self.owner.get(i) {
            Some(&k) if k != NONE => Some(k as usize),
            _ => None,
        }
    }
    /// Rebuilds the ball → clump map for `n` balls.
    pub fn rebuild_owner(&mut self, n: usize) {
        self.index.rebuild(&self.id);
        self.owner.clear();
        self.owner.resize(n, NONE);
        for k in 0..self.len() {
            for p in self.pebbles(k) {
                if let Some(o) = self.owner.get_mut(self.pebble[p] as usize) {
                    *o = k as u32;
                }
            }
        }
    }
    /// Keeps the clumps for which `keep[k]` is true.
    fn retain(&mut self, keep: &[bool]) {
        fn filt<T>(v: &mut Vec<T>, keep: &[bool]) {
            let mut it = keep.iter();
            v.retain(|_| *it.next().unwrap_or(&false));
        }
        let (mut start, mut pebble, mut offset) = (vec![0u32], Vec::new(), Vec::new());
        for (k, &kp) in keep.iter().enumerate() {
            if kp {
                for p in self.pebbles(k) {
                    pebble.push(self.pebble[p]);
                    offset.push(self.offset[p]);
                }
                start.push(pebble.len() as u32);
            }
        }
        (self.start, self.pebble, self.offset) = (start, pebble, offset);
        let Clumps {
            id,
            pos,
            vel,
            spin,
            angle,
            disp,
            density,
            damp,
            props,
            fixed,
            force_app,
            moment_app,
            force_contact,
            moment_contact,
            template,
            groups,
            ..
        } = self;
        filt(id, keep);
        filt(pos, keep);
        filt(vel, keep);
        filt(spin, keep);
        filt(angle, keep);
        filt(disp, keep);
        filt(density, keep);
        filt(damp, keep);
        filt(props, keep);
        filt(fixed, keep);
        filt(force_app, keep);
        filt(moment_app, keep);
        filt(force_contact, keep);
        filt(moment_contact, keep);
        filt(template, keep);
        filt(groups, keep);
        filt(&mut self.axis0, keep);
        if !self.mass_scale.is_empty() {
            filt(&mut self.mass_scale, keep);
            filt(&mut self.moi_scale, keep);
        }
        self.index.rebuild(&self.id);
    }
    /// Renumbers pebbles after balls were deleted (`map`: old index → new,
    /// `n` balls left); a clump that lost every pebble goes. (A clump that
    /// lost some keeps its mass properties: pebbles go one by one only
    /// through [`World::delete_clumps`], which takes whole clumps.)
    pub(crate) fn remap_balls(&mut self, map: &[Option<usize>], n: usize) {
        if self.is_empty() {
            return;
        }
        let (mut start, mut pebble, mut offset) = (vec![0u32], Vec::new(), Vec::new());
        let mut keep = Vec::with_capacity(self.len());
        for k in 0..self.len() {
            let before = pebble.len();
            for p in self.pebbles(k) {
                if let Some(Some(j)) = map.get(self.pebble[p] as usize) {
                    pebble.push(*j as u32);
                    offset.push(self.offset[p]);
                }
            }
            keep.push(pebble.len() > before);
            start.push(pebble.len() as u32);
        }
        (self.start, self.pebble, self.offset) = (start, pebble, offset);
        self.retain(&keep);
        self.rebuild_owner(n);
    }
}

impl World {
    /// The clumps.
    pub fn clumps(&self) -> &Clumps {
        &self.bodies.clumps
    }
    /// The clumps, to change values that do not move pebbles (density,
    /// damping, fixity, applied loads, velocities, groups).
    pub fn clumps_mut(&mut self) -> &mut Clumps {
        &mut self.bodies.clumps
    }
    /// Sets clump `k`'s accumulated displacement and its pebbles' (pictures
    /// and contours read the pebbles').
    pub fn set_clump_displacement(&mut self, k: usize, d: Vec2) {
        let b = &mut self.bodies;
        b.clumps.disp[k] = d;
        for p in b.clumps.pebbles(k) {
            b.balls.disp[b.clumps.pebble[p] as usize] = d;
        }
    }
    /// Number of balls that are not pebbles (what `ball.num` counts).
    pub fn ball_num(&self) -> usize {
        self.bodies.balls.len() - self.bodies.clumps.pebble.len()
    }
    /// The contact type of a contact of `kind` between storage indices
    /// `e1` (a ball or pebble) and `e2`.
    pub fn ends_type(
        &self,
        kind: super::contact::ContactKind,
        e1: usize,
        e2: usize,
    ) -> super::contact::EndsType {
        let p2 = kind == super::contact::ContactKind::BallBall && self.is_pebble(e2);
        super::contact::EndsType::of(kind, self.is_pebble(e1), p2)
    }
    /// The mean coordination number of the bodies (free balls and clumps,
    /// each clump one body): twice the active contacts between bodies over
    /// the bodies (contacts with walls left out; a clump touching another
    /// with two pebbles has two contacts, as PFC counts them).
    pub fn coordination_number(&self) -> f64 {
        let nb = self.bodies.balls.len();
        let pebbles = self.bodies.clumps.pebble.len();
        let bodies = nb - pebbles.min(nb) + self.bodies.clumps.len();
        if bodies == 0 {
            return 0.0;
        }
        let n = self
            .contacts
            .list
            .iter()
            .filter(|c| c.active && c.kind == super::contact::ContactKind::BallBall)
            .count();
        2.0 * n as f64 / bodies as f64
    }
    /// The long-axis statistics of all clumps: (mean axis in degrees,
    /// strength R, fabric `[xx, xy, yy]`).
    pub fn clump_axis_stats(&self) -> (f64, f64, [f64; 3]) {
        let all: Vec<usize> = (0..self.bodies.clumps.len()).collect();
        let (mean, r) = self.bodies.clumps.mean_axis(&all).unwrap_or((0.0, 0.0));
        (mean.to_degrees(), r, self.bodies.clumps.axis_fabric(&all))
    }
    /// Whether ball or pebble `i` is in group `name` (a pebble by its
    /// clump's groups).
    pub fn body_in_group(&self, i: usize, name: &str, slot: Option<&str>) -> bool {
        match self.bodies.clumps.owner_of(i) {
            Some(k) if self.is_pebble(i) => {
                let g = &self.bodies.clumps.groups[k];
                match slot {
                    Some(s) => g.get(s).is_some_and(|x| x == name),
                    None => g.values().any(|x| x == name),
                }
            }
            _ => self.bodies.balls.in_group(i, name, slot),
        }
    }
    /// Whether ball `i` is a clump's pebble.
    #[inline]
    pub fn is_pebble(&self, i: usize) -> bool {
        self.bodies.balls.fixed[i] & fix::PEBBLE != 0
    }
    /// Adds a template; a name in use is refused.
    pub fn add_clump_template(&mut self, t: Template) -> Result<(), String> {
        if self.bodies.clumps.template(&t.name).is_some() {
            return Err(format!("a clump template named '{}' exists", t.name));
        }
        self.bodies.clumps.templates.push(t);
        Ok(())
    }
    /// Creates a clump and its pebbles; returns its id. Refused (nothing
    /// changed) without pebbles, with a bad radius, density or position,
    /// or an id in use. In a periodic domain the centroid and each pebble
    /// are wrapped into it (a clump may straddle the boundary).
    pub fn create_clump(&mut self, c: NewClump) -> Result<u64, String> {
        // Density 0 (not set yet) is refused when cycling, as for balls.
        if !(c.density.is_finite() && c.density >= 0.0) {
            return Err(format!("density must be positive, got {}", c.density));
        }
        if !c.angle.is_finite() || c.pos.is_some_and(|p| !p.is_finite()) {
            return Err("position and angle must be finite".into());
        }
        let t = Template::new(
            if c.template.is_empty() {
                "clump"
            } else {
                &c.template
            },
            c.pebbles,
        )?;
        let cl = &mut self.bodies.clumps;
        let id = match c.id {
            Some(id) if cl.id.contains(&id) => return Err(format!("clump id {id} is in use")),
            Some(0) => return Err("clump ids start at 1".into()),
            Some(id) => id,
            None => cl.id.iter().copied().max().unwrap_or(0) + 1,
        };
        let centroid = t.props.centroid;
        let x = c.pos.unwrap_or(centroid);
        if cl.start.is_empty() {
            cl.start.push(0);
        }
        let first = self.bodies.balls.len();
        let mut news = Vec::with_capacity(t.pebbles.len());
        for &(r, p) in &t.pebbles {
            let off = p - centroid;
            cl.next_pebble += 1;
            news.push((
                NewBall {
                    id: PEBBLE_ID_BASE + cl.next_pebble,
                    pos: x + off.rotated(c.angle),
                    radius: r,
                    group: None,
                },
                off,
            ));
        }
        for (nb, off) in news {
            cl.pebble.push(self.bodies.balls.len() as u32);
            cl.offset.push(off);
            self.bodies.balls.push(nb);
        }
        let b = &mut self.bodies.balls;
        for i in first..b.len() {
            b.density[i] = c.density;
            b.fixed[i] = fix::VX | fix::VY | fix::SPIN | fix::PEBBLE;
        }
        cl.start.push(cl.pebble.len() as u32);
        cl.id.push(id);
        cl.index.appended(&cl.id, cl.id.len() - 1);
        let mut x = x;
        if let Some(dom) = self.setup.domain.filter(|d| d.any_periodic()) {
            dom.wrap(&mut x);
            for i in first..b.len() {
                dom.wrap(&mut b.pos[i]);
            }
        }
        cl.pos.push(x);
        cl.vel.push(Vec2::ZERO);
        cl.spin.push(0.0);
        cl.angle.push(c.angle);
        cl.disp.push(Vec2::ZERO);
        cl.density.push(c.density);
        cl.damp.push(0.0);
        cl.props.push(t.props);
        cl.fixed.push(0);
        cl.force_app.push(Vec2::ZERO);
        cl.moment_app.push(0.0);
        cl.force_contact.push(Vec2::ZERO);
        cl.moment_contact.push(0.0);
        cl.template.push(c.template);
        cl.axis0.push(t.principal_angle());
        if !cl.mass_scale.is_empty() {
            cl.mass_scale.push(1.0);
            cl.moi_scale.push(1.0);
        }
        cl.groups.push(
            c.group
                .map(|g| BTreeMap::from([("Default".to_string(), g)]))
                .unwrap_or_default(),
        );
        // The new pebbles' owner entries (the others stay).
        let n = self.bodies.balls.len();
        let cl = &mut self.bodies.clumps;
        let k = cl.len() as u32 - 1;
        cl.owner.resize(n, NONE);
        for o in &mut cl.owner[first..] {
            *o = k;
        }
        self.search.invalidate();
        Ok(id)
    }
    /// Deletes the clumps for which `kill[k]` is true, with their pebbles.
    pub fn delete_clumps(&mut self, kill: &[bool]) {
        if !kill.iter().any(|&k| k) {
            return;
        }
        let cl = &self.bodies.clumps;
        let mut balls = vec![false; self.bodies.balls.len()];
        for (k, &x) in kill.iter().enumerate() {
            if x {
                for p in cl.pebbles(k) {
                    balls[cl.pebble[p] as usize] = true;
                }
            }
        }
        let keep: Vec<bool> = kill.iter().map(|k| !k).collect();
        self.bodies.clumps.retain(&keep);
        self.delete_balls(&balls);
    }
    /// Brings clump `k`'s pebbles up to date after its values changed
    /// (density, velocity, spin).
    pub fn sync_clump(&mut self, k: usize) {
        let cl = &self.bodies.clumps;
        for p in cl.pebbles(k) {
            self.bodies.balls.density[cl.pebble[p] as usize] = cl.density[k];
        }
        self.place_pebbles(k);
    }
    /// Sets clump `k`'s pebbles from its pose: positions, velocities,
    /// spins.
    pub(crate) fn place_pebbles(&mut self, k: usize) {
        let cl = &self.bodies.clumps;
        let b = &mut self.bodies.balls;
        let (x, v, w, a) = (cl.pos[k], cl.vel[k], cl.spin[k], cl.angle[k]);
        let (s, c) = a.sin_cos();
        let periodic = self.setup.domain.filter(|d| d.any_periodic());
        for p in cl.pebbles(k) {
            let o = cl.offset[p];
            let r = Vec2::new(c * o.x - s * o.y, s * o.x + c * o.y);
            let i = cl.pebble[p] as usize;
            let mut new = x + r;
            match periodic {
                // The step across the boundary is the short one.
                Some(dom) => {
                    b.disp[i] += dom.delta(b.pos[i], new);
                    dom.wrap(&mut new);
                }
                None => b.disp[i] += new - b.pos[i],
            }
            b.pos[i] = new;
            b.vel[i] = v + Vec2::spin_cross(w, r);
            b.spin[i] = w;
            b.rotation[i] = a;
        }
    }
    /// The law of motion of the clumps (after the balls'; see the module
    /// doc), then their pebbles placed. Returns whether a pebble moved far
    /// from its position at the last search.
    pub(crate) fn move_clumps(&mut self, dt: f64, g: Vec2) -> bool {
        let n = self.bodies.clumps.len();
        if n == 0 {
            return false;
        }
        use crate::model::cycle::motion::sgn;
        for k in 0..n {
            let cl = &self.bodies.clumps;
            let b = &self.bodies.balls;
            let (x, m, moi) = (cl.pos[k], cl.mass(k), cl.moi(k));
            let (ms, is) = cl.scales(k);
            let (mut f, mut mz) = (Vec2::ZERO, 0.0);
            for p in cl.pebbles(k) {
                let i = cl.pebble[p] as usize;
                let fc = b.force_contact[i];
                f += fc;
                mz += b.moment_contact[i] + self.clump_arm(x, b.pos[i]).cross(fc);
            }
            let (fsum, msum) = (f, mz);
            let f = f + cl.force_app[k] + g * m;
            let mz = mz + cl.moment_app[k];
            let (alpha, fx) = (cl.damp[k], cl.fixed[k]);
            let cl = &mut self.bodies.clumps;
            cl.force_contact[k] = fsum;
            cl.moment_contact[k] = msum;
            let v = &mut cl.vel[k];
            if fx & fix::VX == 0 {
                let fd = -alpha * f.x.abs() * sgn(v.x);
                v.x += (f.x + fd) / (m * ms) * dt;
            }
            if fx & fix::VY == 0 {
                let fd = -alpha * f.y.abs() * sgn(v.y);
                v.y += (f.y + fd) / (m * ms) * dt;
            }
            if fx & fix::SPIN == 0 {
                let md = -alpha * mz.abs() * sgn(cl.spin[k]);
                cl.spin[k] += (mz + md) / (moi * is) * dt;
            }
            let dx = cl.vel[k] * dt;
            cl.pos[k] += dx;
            cl.disp[k] += dx;
            cl.angle[k] += cl.spin[k] * dt;
            self.apply_clump_conditions(k);
            self.place_pebbles(k);
        }
        // The search's moved-far test for the pebbles, as the balls' does.
        let s = &self.search;
        let half = 0.5 * s.margin;
        let lim = half * half;
        let b = &self.bodies.balls;
        if s.refs.len() != b.len() {
            return false;
        }
        let cl = &self.bodies.clumps;
        cl.pebble.iter().any(|&i| {
            let i = i as usize;
            (b.pos[i] - s.refs[i]).length_sq() > lim
        })
    }
    /// Density scaling of the clumps (`model mechanical timestep scale`):
    /// inertial mass Σk·`k2` and inertia Σ(k_rot + k·r²)·`k2` from their
    /// pebbles' stiffness sums (`k2` = (Δt/safety)², so √(m/k) = Δt/safety),
    /// the momentum kept when a factor changes; a clump without contacts
    /// takes the mean factors of those with them.
    /// Clump `k`'s translational and rotational stiffness from its
    /// pebbles' sums: Σ k_t, and Σ (k_r + k_t d²) with d the pebble centre's
    /// distance from the centroid (a contact force on a pebble turns the
    /// clump about its centroid).
    pub(crate) fn clump_stiffness(&self, k: usize, k_tran: &[f64], k_rot: &[f64]) -> (f64, f64) {
        let (cl, b) = (&self.bodies.clumps, &self.bodies.balls);
        let (mut kt, mut kr) = (0.0, 0.0);
        for p in cl.pebbles(k) {
            let i = cl.pebble[p] as usize;
            let t = k_tran.get(i).copied().unwrap_or(0.0);
            kt += t;
            kr += k_rot.get(i).copied().unwrap_or(0.0)
                + t * self.clump_arm(cl.pos[k], b.pos[i]).length_sq();
        }
        (kt, kr)
    }
    pub(crate) fn scale_clumps(&mut self, k_tran: &[f64], k_rot: &[f64], k2: f64) {
        let n = self.bodies.clumps.len();
        if n == 0 {
            return;
        }
        // The factors clump k's contacts ask for (None: no stiffness).
        let factors = |w: &World, k: usize| {
            let cl = &w.bodies.clumps;
            let (kt, kr) = w.clump_stiffness(k, k_tran, k_rot);
            let (m, moi) = (cl.mass(k), cl.moi(k));
            (
                (kt > 0.0 && m > 0.0).then(|| kt * k2 / m),
                (kr > 0.0 && moi > 0.0).then(|| kr * k2 / moi),
            )
        };
        let track = self.tracks_energy();
        let mut added = 0.0;
        let (mut sm, mut si, mut cm, mut ci) = (0.0, 0.0, 0usize, 0usize);
        for k in 0..n {
            let (ms, is) = factors(self, k);
            if let Some(x) = ms {
                sm += x;
                cm += 1;
            }
            if let Some(x) = is {
                si += x;
                ci += 1;
            }
        }
        if self.bodies.clumps.mass_scale.len() != n {
            self.bodies.clumps.mass_scale = vec![1.0; n];
            self.bodies.clumps.moi_scale = vec![1.0; n];
        }
        for k in 0..n {
            let (ms, is) = factors(self, k);
            let cl = &mut self.bodies.clumps;
            let ms = ms.unwrap_or(if cm > 0 {
                sm / cm as f64
            } else {
                cl.mass_scale[k]
            });
            let is = is.unwrap_or(if ci > 0 {
                si / ci as f64
            } else {
                cl.moi_scale[k]
            });
            if ms != cl.mass_scale[k] || is != cl.moi_scale[k] {
                if track {
                    let (ms0, is0) = (cl.mass_scale[k], cl.moi_scale[k]);
                    let ke_t = 0.5 * cl.mass(k) * ms0 * cl.vel[k].length_sq();
                    let ke_r = 0.5 * cl.moi(k) * is0 * cl.spin[k] * cl.spin[k];
                    added += ke_t * (ms0 / ms - 1.0) + ke_r * (is0 / is - 1.0);
                }
                cl.vel[k] = cl.vel[k] * (cl.mass_scale[k] / ms);
                cl.spin[k] *= cl.moi_scale[k] / is;
                cl.mass_scale[k] = ms;
                cl.moi_scale[k] = is;
                self.place_pebbles_velocities(k);
            }
        }
        self.clock.energy.mass_scaling += added;
    }
    /// Real masses again (leaving density scaling), momentum kept.
    pub(crate) fn unscale_clumps(&mut self) {
        let cl = &mut self.bodies.clumps;
        if cl.mass_scale.is_empty() {
            return;
        }
        for k in 0..cl.len() {
            let (ms, is) = cl.scales(k);
            cl.vel[k] = cl.vel[k] * ms;
            cl.spin[k] *= is;
        }
        cl.mass_scale.clear();
        cl.moi_scale.clear();
        for k in 0..self.bodies.clumps.len() {
            self.place_pebbles_velocities(k);
        }
    }
    /// Sets clump `k`'s pebble velocities and spins from its motion.
    fn place_pebbles_velocities(&mut self, k: usize) {
        let cl = &self.bodies.clumps;
        let b = &mut self.bodies.balls;
        for p in cl.pebbles(k) {
            let i = cl.pebble[p] as usize;
            let arm = match self.setup.domain {
                Some(dom) => dom.delta(cl.pos[k], b.pos[i]),
                None => b.pos[i] - cl.pos[k],
            };
            b.vel[i] = cl.vel[k] + Vec2::spin_cross(cl.spin[k], arm);
            b.spin[i] = cl.spin[k];
        }
    }
    /// Stop and reflect conditions on a clump's centroid, as on a ball's
    /// centre (destroy is applied with the balls', to whole clumps).
    fn apply_clump_conditions(&mut self, k: usize) {
        use super::domain::Condition;
        let Some(dom) = self.setup.domain else { return };
        let cl = &mut self.bodies.clumps;
        for d in 0..2 {
            let (x, lo, hi) = if d == 0 {
                (cl.pos[k].x, dom.lo.x, dom.hi.x)
            } else {
                (cl.pos[k].y, dom.lo.y, dom.hi.y)
            };
            match dom.cond[d] {
                Condition::Stop if x < lo || x > hi => {
                    cl.vel[k] = Vec2::ZERO;
                    cl.spin[k] = 0.0;
                }
                Condition::Periodic => {}
                Condition::Reflect if x < lo || x > hi => {
                    let (v, c) = if d == 0 {
                        (&mut cl.vel[k].x, &mut cl.pos[k].x)
                    } else {
                        (&mut cl.vel[k].y, &mut cl.pos[k].y)
                    };
                    if x < lo {
                        *v = v.abs();
                        *c = 2.0 * lo - x;
                    } else {
                        *v = -v.abs();
                        *c = 2.0 * hi - x;
                    }
                }
                _ => {}
            }
        }
        if dom.any_periodic() {
            dom.wrap(&mut cl.pos[k]);
        }
    }
    /// The vector from a clump's centroid `x` to a pebble's centre `p`:
    /// the short way round a periodic domain.
    #[inline]
    pub(crate) fn clump_arm(&self, x: Vec2, p: Vec2) -> Vec2 {
        match self.setup.domain {
            Some(dom) if dom.any_periodic() => dom.delta(x, p),
            _ => p - x,
        }
    }
    /// Adds to the balls to delete the pebbles of every clump whose
    /// centroid left a destroy direction of the domain.
    pub(crate) fn doom_clumps(&mut self) {
        use super::domain::Condition;
        let Some(dom) = self.setup.domain else { return };
        let cl = &self.bodies.clumps;
        for k in 0..cl.len() {
            let p = cl.pos[k];
            if (dom.cond[0] == Condition::Destroy && (p.x < dom.lo.x || p.x > dom.hi.x))
                || (dom.cond[1] == Condition::Destroy && (p.y < dom.lo.y || p.y > dom.hi.y))
            {
                for q in cl.pebbles(k) {
                    self.scratch.doomed.push(cl.pebble[q] as usize);
                }
            }
        }
    }
}
