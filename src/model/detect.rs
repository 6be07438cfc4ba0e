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
//! A new kind of piece (clump pebbles) adds its pairs to `Detector::pairs`
//! in [`World::search`] with its own [`ContactKind`] and its geometry to
//! [`World::pair_geometry`]; the merge and the CMAT lookup stay as they are.

use super::contact::{Contact, ContactKind};
use super::World;
use crate::math::Vec2;

/// Reused buffers of the spatial search.
#[derive(Clone, Debug, Default)]
pub struct Detector {
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    ball_cell: Vec<u32>,
    fill: Vec<u32>,
    pairs: Vec<(ContactKind, u32, u32)>,
    new_list: Vec<Contact>,
    new_data: Vec<f64>,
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
    /// Closest facet (ball–facet).
    pub facet: u32,
    /// Vector from end 1's centre to end 2's centre (image-corrected) or to the closest point.
    pub branch: Vec2,
}

impl World {
    /// Geometry of a pair at the current positions.
    // Always inlined: the force stage calls it per contact, and when LLVM
    // chose not to inline it the peer bench bed lost about 12 %.
    #[inline(always)]
    pub fn pair_geometry(&self, kind: ContactKind, e1: usize, e2: usize) -> Geometry {
        let b = &self.balls;
        let p1 = b.pos[e1];
        let r1 = b.radius[e1];
        match kind {
            ContactKind::BallBall => {
                let d = match &self.domain {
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
                let w = &self.walls[e2];
                let (facet, cp) = w.closest(p1);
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
    /// `rmax`, plus its proximity) or activity distance of an existing contact.
    fn activity_reach(&self, rmax: f64) -> f64 {
        let mut a: f64 = 0.0;
        for s in self
            .cmat
            .defaults
            .iter()
            .flatten()
            .chain(self.cmat.entries.iter().map(|(s, _)| s))
        {
            let d = self
                .registry
                .get(s.model)
                .get()
                .creation_distance(&s.row, rmax, rmax);
            if d.is_finite() {
                a = a.max(d + s.proximity);
            }
            a = a.max(s.proximity);
        }
        for (i, c) in self.contacts.list.iter().enumerate() {
            let d = self
                .registry
                .get(c.model as usize)
                .get()
                .activity_distance(self.contacts.row(i));
            if d.is_finite() {
                a = a.max(d);
            }
        }
        a
    }

    /// Whether a body moved far enough since the last search to need a new one.
    pub fn needs_search(&self) -> bool {
        let nv: usize = self.walls.iter().map(|w| w.vertices.len()).sum();
        if self.dirty
            || self.search_ref.len() != self.balls.len()
            || self.search_ref_walls.len() != nv
        {
            return true;
        }
        let half = 0.5 * self.search_margin;
        let lim = half * half;
        let dom = self.domain;
        for (p, r) in self.balls.pos.iter().zip(&self.search_ref) {
            let d = match &dom {
                Some(d) => d.delta(*r, *p),
                None => *p - *r,
            };
            if d.length_sq() > lim {
                return true;
            }
        }
        let mut refs = self.search_ref_walls.iter();
        for w in &self.walls {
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
    pub fn search(&mut self) -> Result<(), String> {
        let n = self.balls.len();
        let Some(dom) = self.domain else {
            self.dirty = false;
            return Ok(());
        };
        let (mut rmin, mut rmax) = (f64::INFINITY, 0.0f64);
        for &r in &self.balls.radius {
            rmin = rmin.min(r);
            rmax = rmax.max(r);
        }
        if n == 0 {
            rmin = 0.0;
        }
        let margin = 0.2 * rmin;
        let prox = self.activity_reach(rmax) + margin;
        let mut det = std::mem::take(&mut self.detector);
        det.pairs.clear();
        // Grid.
        let size = dom.size();
        let mut cell = (2.0 * rmax + prox).max(f64::MIN_POSITIVE);
        // Never more cells than a few per ball: a few small balls in a large
        // domain get larger cells instead of a huge, empty grid.
        let max_cells = (4 * n).max(1024) as f64;
        if (size.x / cell) * (size.y / cell) > max_cells {
            cell = (size.x * size.y / max_cells).sqrt();
        }
        let nx = ((size.x / cell).floor() as usize).clamp(1, 1 << 15);
        let ny = ((size.y / cell).floor() as usize).clamp(1, 1 << 15);
        let (cx, cy) = (size.x / nx as f64, size.y / ny as f64);
        let cell_of = |p: Vec2| -> (usize, usize) {
            let i = ((p.x - dom.lo.x) / cx).floor();
            let j = ((p.y - dom.lo.y) / cy).floor();
            let i = if i.is_finite() {
                (i.max(0.0) as usize).min(nx - 1)
            } else {
                0
            };
            let j = if j.is_finite() {
                (j.max(0.0) as usize).min(ny - 1)
            } else {
                0
            };
            (i, j)
        };
        let ncell = nx * ny;
        det.cell_start.clear();
        det.cell_start.resize(ncell + 1, 0);
        det.ball_cell.clear();
        for p in &self.balls.pos {
            let (i, j) = cell_of(*p);
            let c = j * nx + i;
            det.ball_cell.push(c as u32);
            det.cell_start[c + 1] += 1;
        }
        for c in 0..ncell {
            det.cell_start[c + 1] += det.cell_start[c];
        }
        det.cell_items.clear();
        det.cell_items.resize(n, 0);
        det.fill.clear();
        det.fill.extend_from_slice(&det.cell_start[..ncell]);
        for (b, &c) in det.ball_cell.iter().enumerate() {
            det.cell_items[det.fill[c as usize] as usize] = b as u32;
            det.fill[c as usize] += 1;
        }
        let per = [dom.periodic(0), dom.periodic(1)];
        let pos = &self.balls.pos;
        let rad = &self.balls.radius;
        for a in 0..n {
            let c = det.ball_cell[a] as usize;
            let (i, j) = ((c % nx) as i64, (c / nx) as i64);
            let mut seen = [usize::MAX; 9];
            let mut k = 0;
            for dj in -1..=1i64 {
                for di in -1..=1i64 {
                    let (mut ii, mut jj) = (i + di, j + dj);
                    if per[0] {
                        ii = ii.rem_euclid(nx as i64);
                    }
                    if per[1] {
                        jj = jj.rem_euclid(ny as i64);
                    }
                    if ii < 0 || jj < 0 || ii >= nx as i64 || jj >= ny as i64 {
                        continue;
                    }
                    let cc = jj as usize * nx + ii as usize;
                    if seen[..k].contains(&cc) {
                        continue;
                    }
                    seen[k] = cc;
                    k += 1;
                    for &bb in &det.cell_items
                        [det.cell_start[cc] as usize..det.cell_start[cc + 1] as usize]
                    {
                        let bb = bb as usize;
                        if bb <= a {
                            continue;
                        }
                        let d = dom.delta(pos[a], pos[bb]);
                        let reach = rad[a] + rad[bb] + prox;
                        if d.length_sq() <= reach * reach {
                            det.pairs.push((ContactKind::BallBall, a as u32, bb as u32));
                        }
                    }
                }
            }
        }
        for (k, w) in self.walls.iter().enumerate() {
            if w.facets() == 0 {
                continue;
            }
            let (lo, hi) = w.bbox();
            let e = rmax + prox;
            let (i0, j0) = cell_of(lo - Vec2::new(e, e));
            let (i1, j1) = cell_of(hi + Vec2::new(e, e));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let cc = j * nx + i;
                    for &bb in &det.cell_items
                        [det.cell_start[cc] as usize..det.cell_start[cc + 1] as usize]
                    {
                        let bb = bb as usize;
                        let (_, cp) = w.closest(pos[bb]);
                        if (cp - pos[bb]).length() - rad[bb] <= prox {
                            det.pairs
                                .push((ContactKind::BallFacet, bb as u32, k as u32));
                        }
                    }
                }
            }
        }
        det.pairs.sort_unstable();
        det.pairs.dedup();
        let res = self.merge(&mut det);
        self.detector = det;
        self.search_margin = margin;
        self.search_ref.clear();
        self.search_ref.extend_from_slice(&self.balls.pos);
        self.search_ref_walls.clear();
        for w in &self.walls {
            self.search_ref_walls.extend_from_slice(&w.vertices);
        }
        self.dirty = false;
        res
    }

    fn merge(&mut self, det: &mut Detector) -> Result<(), String> {
        let stride = self
            .contacts
            .stride
            .max(self.cmat.max_slots(&self.registry))
            .max(1);
        self.contacts.ensure_stride(stride);
        det.new_list.clear();
        det.new_data.clear();
        let old = std::mem::take(&mut self.contacts.list);
        let old_data = std::mem::take(&mut self.contacts.data);
        let mut oi = 0;
        let mut result = Ok(());
        let mut row = std::mem::take(&mut det.row);
        row.clear();
        row.resize(stride, 0.0);
        for &(kind, e1, e2) in &det.pairs {
            while oi < old.len() && old[oi].key() < (kind, e1, e2) {
                oi += 1; // no longer near: deleted
            }
            if oi < old.len() && old[oi].key() == (kind, e1, e2) {
                det.new_list.push(old[oi].clone());
                det.new_data
                    .extend_from_slice(&old_data[oi * stride..(oi + 1) * stride]);
                oi += 1;
                continue;
            }
            let mut c = self.new_contact(kind, e1 as usize, e2 as usize);
            let g = self.pair_geometry(kind, e1 as usize, e2 as usize);
            c.gap = g.gap;
            c.normal = g.normal;
            c.point = g.point;
            c.facet = g.facet;
            row.iter_mut().for_each(|v| *v = 0.0);
            if let Some(slot) = self.cmat_slot_for(kind, e1 as usize, e2 as usize, g.point) {
                match self.install(slot, kind, e1 as usize, e2 as usize, &mut row) {
                    Ok(inh) => {
                        c.model = slot.model as u16;
                        c.inherit = inh;
                    }
                    Err(e) => {
                        if result.is_ok() {
                            result = Err(e);
                        }
                    }
                }
            }
            det.new_list.push(c);
            det.new_data.extend_from_slice(&row);
        }
        std::mem::swap(&mut self.contacts.list, &mut det.new_list);
        std::mem::swap(&mut self.contacts.data, &mut det.new_data);
        // Keep the old buffers' capacity for the next search.
        det.new_list = old;
        det.new_list.clear();
        det.new_data = old_data;
        det.new_data.clear();
        det.row = row;
        result
    }
}
