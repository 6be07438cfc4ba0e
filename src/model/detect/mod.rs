//! Stage 30: spatial search and contact creation/deletion.
//!
//! Balls are binned by counting sort into a uniform cell grid whose cells are
//! at least one proximity diameter wide; ball pairs come from the 3×3 cell
//! neighbourhood (with wrap-around in periodic directions), ball–wall pairs
//! from the cells under each wall's enlarged bounding box. A pair becomes a
//! contact when its gap is within the proximity distance (largest activity
//! distance + search margin). The search is repeated only when a body has
//! moved more than half the margin since the last one (Verlet-skin rule), so
//! no pair can come within its activity distance unseen. New and old contact
//! lists are merged in key order: kept contacts keep their state.
//!
//! The search is three steps: bin the balls ([`grid`]), find candidate
//! pairs ([`pairs`]), merge them with the contacts that exist
//! ([`World::run_search`]). A new kind of piece (clump pebbles) adds a pair
//! finder in [`pairs`] with its own [`ContactKind`] and its geometry to
//! [`World::pair_geometry`]; the merge and the CMAT lookup stay as they are.

pub mod grid;
pub mod pairs;

/// Balls above which a first search counts its pairs before listing them.
const BIG_SEARCH: usize = 4096;

use super::contact::{Contact, ContactKind};
use super::World;
use crate::contact_models::Registry;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// Where the bodies were at the last search, and whether the contacts must
/// be searched again before the next force stage. Saved: whether the next
/// cycle searches depends on it.
#[derive(Debug, Serialize, Deserialize)]
pub struct Search {
    /// Ball positions at the last search.
    pub refs: Vec<Vec2>,
    /// Wall vertices at the last search (all walls, concatenated).
    pub wall_refs: Vec<Vec2>,
    /// Proximity margin used by the last search.
    pub margin: f64,
    /// The contacts must be searched again (bodies or the CMAT changed).
    pub stale: bool,
    /// Whether a ball moved more than half the margin from its reference
    /// position, as the law of motion of this cycle found while moving the
    /// balls (None: not known; any other move of a ball sets `stale`).
    #[serde(skip)]
    pub(crate) moved_far: Option<bool>,
}

impl Default for Search {
    fn default() -> Self {
        Search {
            refs: Vec::new(),
            wall_refs: Vec::new(),
            margin: 0.0,
            stale: true,
            moved_far: None,
        }
    }
}

impl Clone for Search {
    fn clone(&self) -> Self {
        let mut s = Search::default();
        s.clone_from(self);
        s
    }
    fn clone_from(&mut self, o: &Self) {
        let Search {
            refs,
            wall_refs,
            margin,
            stale,
            moved_far,
        } = self;
        refs.clone_from(&o.refs);
        wall_refs.clone_from(&o.wall_refs);
        *margin = o.margin;
        *stale = o.stale;
        *moved_far = None;
    }
}

impl Search {
    /// The contacts must be searched again before the next force stage.
    pub fn invalidate(&mut self) {
        self.stale = true;
    }
    /// Keeps the reference positions of the balls that stay.
    pub(crate) fn retain_balls(&mut self, keep: &[bool]) {
        if self.refs.len() == keep.len() {
            let mut it = keep.iter();
            self.refs.retain(|_| *it.next().unwrap_or(&false));
        }
    }
    /// Forgets the walls' reference vertices (walls were deleted).
    pub(crate) fn forget_walls(&mut self) {
        self.wall_refs.clear();
    }
}

/// Reused buffers of the spatial search.
#[derive(Clone, Debug, Default)]
pub struct Detector {
    grid: grid::Grid,
    pairs: Vec<pairs::Pair>,
    /// Contacts created by a search (and their rows), merged into the list.
    new_list: Vec<Contact>,
    new_data: Vec<f64>,
    /// Which contacts of the list a search keeps.
    keep: Vec<bool>,
    row: Vec<f64>,
}

/// Geometry of a contact at the current positions.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Gap (positive when apart).
    pub gap: f64,
    /// Unit normal from end 1 to end 2.
    pub normal: Vec2,
    /// Contact point (middle of the gap or overlap).
    pub point: Vec2,
    /// The facet (ball–facet).
    pub facet: u32,
    /// Vector from end 1's centre to end 2's centre (image-corrected) or to the closest point.
    pub branch: Vec2,
}

impl World {
    /// The contacts are searched again before the next force stage (a
    /// command whose effect on the contacts is not known in advance).
    pub fn invalidate_search(&mut self) {
        self.search.invalidate();
    }

    /// Geometry of a pair at the current positions.
    // Always inlined: the force stage calls it per contact, and when LLVM
    // chose not to inline it the peer bench bed lost about 12 %.
    #[inline(always)]
    pub fn pair_geometry(&self, kind: ContactKind, e1: usize, e2: usize, facet: usize) -> Geometry {
        let b = &self.bodies.balls;
        let p1 = b.pos[e1];
        let r1 = b.radius[e1];
        match kind {
            ContactKind::BallBall => {
                let d = match &self.setup.domain {
                    Some(dom) => dom.delta(p1, b.pos[e2]),
                    None => b.pos[e2] - p1,
                };
                let dist = d.length();
                let normal = if dist > 0.0 {
                    d / dist
                } else {
                    Vec2::new(1.0, 0.0)
                };
                let gap = dist - r1 - b.radius[e2];
                Geometry {
                    gap,
                    normal,
                    point: p1 + normal * (r1 + 0.5 * gap),
                    facet: 0,
                    branch: d,
                }
            }
            ContactKind::BallFacet => {
                let w = &self.bodies.walls[e2];
                let Some(cp) = w.facet_point(facet, p1) else {
                    // The vertex belongs to the next facet, which carries
                    // the contact there (no double force at a convex corner).
                    return Geometry {
                        gap: f64::INFINITY,
                        normal: Vec2::new(1.0, 0.0),
                        point: p1,
                        facet: facet as u32,
                        branch: Vec2::ZERO,
                    };
                };
                let d = cp - p1;
                let dist = d.length();
                let normal = if dist > 0.0 {
                    d / dist
                } else if w.facets() > 0 {
                    let t = w.vertices[facet + 1] - w.vertices[facet];
                    let n = t.perp() / t.length().max(f64::MIN_POSITIVE);
                    -n
                } else {
                    Vec2::new(1.0, 0.0)
                };
                let gap = dist - r1;
                Geometry {
                    gap,
                    normal,
                    point: p1 + normal * (r1 + 0.5 * gap),
                    facet: facet as u32,
                    branch: d,
                }
            }
        }
    }

    /// Largest creation distance of any CMAT slot (for ends of radius
    /// `rmax`, plus its proximity) or activity distance of an existing
    /// contact whose model does not reach farther than it creates: the
    /// reach of the pair search. A contact that may stay active beyond its
    /// creation distance (a liquid bridge stretched towards its rupture
    /// distance) is kept by [`World::kept`] with its own reach instead, so
    /// one bridge does not widen the search for every pair.
    fn activity_reach(&self, rmax: f64) -> f64 {
        let mut a: f64 = 0.0;
        let cmat = &self.setup.cmat;
        for s in cmat
            .defaults
            .iter()
            .flatten()
            .chain(cmat.entries.iter().map(|(s, _)| s))
        {
            let d = self
                .models
                .registry
                .get(s.model)
                .get()
                .creation_distance(&s.row, rmax, rmax);
            if d.is_finite() {
                a = a.max(d + s.proximity);
            }
            a = a.max(s.proximity);
        }
        for i in 0..self.contacts.list.len() {
            let (d, beyond) = self.contact_reach(i);
            if d.is_finite() && !beyond {
                a = a.max(d);
            }
        }
        a
    }

    /// Contact `i`'s activity distance, and whether it exceeds how far
    /// its model creates contacts (for ends of its radii).
    fn contact_reach(&self, i: usize) -> (f64, bool) {
        let c = &self.contacts.list[i];
        let m = self.models.registry.get(c.model as usize).get();
        let row = self.contacts.row(i);
        let d = m.activity_distance(row);
        if !d.is_finite() {
            return (d, false);
        }
        let b = &self.bodies.balls.radius;
        let r1 = b[c.e1 as usize];
        let r2 = match c.kind {
            ContactKind::BallBall => b[c.e2 as usize],
            ContactKind::BallFacet => 0.0,
        };
        (d, d > m.creation_distance(row, r1, r2))
    }

    /// Whether contact `i`, which the pair search did not find, stays: its
    /// model holds it (a bond), or it reaches beyond its creation distance
    /// and its gap is still within its activity distance plus the search
    /// margin (no body moves more than half the margin before the next
    /// search, so it cannot become active unseen once deleted).
    fn kept(&self, i: usize, margin: f64) -> bool {
        if self.held(i) {
            return true;
        }
        let (d, beyond) = self.contact_reach(i);
        if !beyond {
            return false;
        }
        let c = &self.contacts.list[i];
        let g = self.pair_geometry(c.kind, c.e1 as usize, c.e2 as usize, c.facet as usize);
        g.gap <= d + margin
    }

    /// Whether a body moved far enough since the last search to need a new one.
    pub fn needs_search(&self) -> bool {
        let nv: usize = self.bodies.walls.iter().map(|w| w.vertices.len()).sum();
        let s = &self.search;
        if s.stale || s.refs.len() != self.bodies.balls.len() || s.wall_refs.len() != nv {
            return true;
        }
        let half = 0.5 * s.margin;
        let lim = half * half;
        let dom = self.setup.domain;
        let balls = match s.moved_far {
            Some(true) => return true,
            // The law of motion compared every ball already.
            Some(false) => &[][..],
            None => &self.bodies.balls.pos[..],
        };
        for (p, r) in balls.iter().zip(&s.refs) {
            let d = match &dom {
                Some(d) => d.delta(*r, *p),
                None => *p - *r,
            };
            if d.length_sq() > lim {
                return true;
            }
        }
        let mut refs = s.wall_refs.iter();
        for w in &self.bodies.walls {
            for v in &w.vertices {
                if let Some(r) = refs.next() {
                    if (*v - *r).length_sq() > lim {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Runs the spatial search and creates/deletes contacts.
    pub fn run_search(&mut self) -> Result<(), super::Error> {
        let n = self.bodies.balls.len();
        let Some(dom) = self.setup.domain else {
            self.search.stale = false;
            return Ok(());
        };
        let (mut rmin, mut rmax) = (f64::INFINITY, 0.0f64);
        for &r in &self.bodies.balls.radius {
            rmin = rmin.min(r);
            rmax = rmax.max(r);
        }
        if n == 0 {
            rmin = 0.0;
        }
        let margin = 0.2 * rmin;
        let prox = self.activity_reach(rmax) + margin;
        let mut det = std::mem::take(&mut self.scratch.detector);
        det.pairs.clear();
        let (pos, rad) = (&self.bodies.balls.pos, &self.bodies.balls.radius);
        det.grid.build(&dom, pos, 2.0 * rmax + prox);
        let walls = &self.bodies.walls;
        // The list is reserved once, near its size, rather than grown by
        // doubling (up to twice the 16 bytes per pair, at the run's peak):
        // from the contacts there are, or, at a large first search, by a
        // counting pass.
        let known = self.contacts.list.len();
        let expect = if known > 0 {
            known + known / 16 + 64
        } else if n > BIG_SEARCH {
            let mut count = 0usize;
            pairs::ball_pairs(&det.grid, &dom, pos, rad, prox, |_| count += 1);
            pairs::wall_pairs(&det.grid, walls, pos, rad, rmax, prox, |_| count += 1);
            count
        } else {
            0
        };
        det.pairs.reserve_exact(expect);
        let out = &mut det.pairs;
        let clumps = &self.bodies.clumps;
        if clumps.is_empty() {
            pairs::ball_pairs(&det.grid, &dom, pos, rad, prox, |p| out.push(p));
        } else {
            // No contacts between the pebbles of one clump.
            pairs::ball_pairs(&det.grid, &dom, pos, rad, prox, |p| {
                let (a, b) = (clumps.owner_of(p.1 as usize), clumps.owner_of(p.2 as usize));
                if a.is_none() || a != b {
                    out.push(p)
                }
            });
        }
        pairs::wall_pairs(&det.grid, walls, pos, rad, rmax, prox, |p| out.push(p));
        det.pairs.sort_unstable();
        det.pairs.dedup();
        let res = self.merge(&mut det, margin);
        // The pairs are rebuilt by the next search; a large list is given
        // back rather than kept between searches (16 bytes per pair).
        if det.pairs.capacity() > 4096 {
            det.pairs = Vec::new();
        }
        self.scratch.detector = det;
        let s = &mut self.search;
        s.margin = margin;
        s.refs.clear();
        s.refs.extend_from_slice(&self.bodies.balls.pos);
        s.moved_far = None;
        s.wall_refs.clear();
        for w in &self.bodies.walls {
            s.wall_refs.extend_from_slice(&w.vertices);
        }
        s.stale = false;
        res
    }

    /// Whether contact `i`, no longer near, is kept because its model holds
    /// it (a bond); the search deletes it otherwise.
    pub(crate) fn held(&self, i: usize) -> bool {
        let c = &self.contacts.list[i];
        c.model as usize != Registry::NULL
            && self
                .models
                .registry
                .get(c.model as usize)
                .get()
                .persists(self.contacts.row(i))
    }

    /// Makes the contact list the pairs of `det` (sorted): keeps the
    /// contacts still near, deletes the others and creates the new ones, in
    /// key order. The merge is done in place (the kept contacts move down,
    /// then the new ones are merged in from the back), so a search never
    /// holds two copies of the contacts.
    fn merge(&mut self, det: &mut Detector, margin: f64) -> Result<(), super::Error> {
        let stride = self
            .contacts
            .stride
            .max(self.setup.cmat.max_slots(&self.models.registry))
            .max(1);
        self.contacts.ensure_stride(stride);
        det.new_list.clear();
        det.new_data.clear();
        let n_old = self.contacts.list.len();
        det.keep.clear();
        det.keep.resize(n_old, false);
        let mut oi = 0;
        let mut result = Ok(());
        let mut row = std::mem::take(&mut det.row);
        row.clear();
        row.resize(stride, 0.0);
        if n_old == 0 {
            // Every pair becomes a contact, and these buffers become the
            // list: exactly their size, no spare half from doubling.
            det.new_list.reserve_exact(det.pairs.len());
            det.new_data.reserve_exact(det.pairs.len() * stride);
        }
        for &(kind, e1, e2, facet) in &det.pairs {
            let old = &self.contacts.list;
            while oi < n_old && old[oi].key() < (kind, e1, e2, facet) {
                det.keep[oi] = self.kept(oi, margin);
                oi += 1;
            }
            if oi < n_old && old[oi].key() == (kind, e1, e2, facet) {
                det.keep[oi] = true;
                oi += 1;
                continue;
            }
            let mut c = self.new_contact(kind, e1 as usize, e2 as usize);
            c.facet = facet;
            let g = self.pair_geometry(kind, e1 as usize, e2 as usize, facet as usize);
            c.gap = g.gap;
            c.normal = g.normal;
            c.facet = g.facet;
            row.iter_mut().for_each(|v| *v = 0.0);
            if let Some(slot) = self.cmat_slot_for(kind, e1 as usize, e2 as usize, g.point) {
                match self.install(slot, kind, e1 as usize, e2 as usize, g.gap, &mut row) {
                    Ok(inh) => {
                        c.model = slot.model as u16;
                        c.inherit = inh;
                    }
                    Err(e) => {
                        if result.is_ok() {
                            result = Err(super::Error::Install(e));
                        }
                    }
                }
            }
            det.new_list.push(c);
            det.new_data.extend_from_slice(&row);
        }
        for r in oi..n_old {
            det.keep[r] = self.kept(r, margin);
        }
        if self.tracks_energy() {
            for r in 0..n_old {
                if !det.keep[r] {
                    self.retire_contact_energy(r);
                }
            }
        }
        let list = &mut self.contacts.list;
        let data = &mut self.contacts.data;
        if n_old == 0 {
            std::mem::swap(list, &mut det.new_list);
            std::mem::swap(data, &mut det.new_data);
        } else {
            // The kept contacts, in order, at the front.
            let mut w = 0;
            for r in 0..n_old {
                if det.keep[r] {
                    list[w] = list[r];
                    data.copy_within(r * stride..(r + 1) * stride, w * stride);
                    w += 1;
                }
            }
            // Merge the new ones in from the back (both runs sorted by key).
            let added = det.new_list.len();
            list.truncate(w);
            data.truncate(w * stride);
            // Exactly what is needed: no spare half from doubling.
            list.reserve_exact(added);
            data.reserve_exact(added * stride);
            list.resize(w + added, Contact::new(0, ContactKind::BallBall, 0, 0));
            data.resize((w + added) * stride, 0.0);
            let (mut a, mut b) = (w, added);
            while b > 0 {
                let dst = a + b - 1;
                if a > 0 && list[a - 1].key() > det.new_list[b - 1].key() {
                    list[dst] = list[a - 1];
                    data.copy_within((a - 1) * stride..a * stride, dst * stride);
                    a -= 1;
                } else {
                    list[dst] = det.new_list[b - 1];
                    data[dst * stride..(dst + 1) * stride]
                        .copy_from_slice(&det.new_data[(b - 1) * stride..b * stride]);
                    b -= 1;
                }
            }
        }
        self.contacts.indexed = false;
        // Keep the work buffers' capacity for the next search unless a
        // large creation left them big (memory is per contact otherwise).
        if det.new_list.capacity() > 1024 && det.new_list.capacity() > self.contacts.list.len() / 4
        {
            det.new_list = Vec::new();
            det.new_data = Vec::new();
        }
        det.new_list.clear();
        det.new_data.clear();
        det.row = row;
        result
    }
}
