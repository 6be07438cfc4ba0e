//! Sample generation: `ball generate` (non-overlapping balls placed at
//! random in a box) and `ball distribute` (overlapping balls to a target
//! porosity, in size bins), as requests the command layer parses and the
//! world applies. Nothing changes unless the request succeeds: the balls
//! are placed with a copy of the random generator first. A `ball generate`
//! whose balls do not all fit keeps those placed, as PFC does, unless it is
//! strict.
//!
//! A new generator (clumps, a grain-size curve) is a request type and a
//! `World` method here with its own [`GenerateError`] cases.

use super::ball::NewBall;
use super::domain::Domain;
use super::range::Range;
use super::World;
use crate::math::Vec2;
use rand::Rng;

/// The most balls one `ball distribute` places (per bin).
const DISTRIBUTE_LIMIT: f64 = 5.0e7;

/// Radius sampler: uniform in [lo, hi], or Gaussian (mean (lo+hi)/2, std (hi−lo)/2, at least f·lo).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radii {
    /// Smallest radius (uniform), or mean − spread (Gaussian).
    pub lo: f64,
    /// Largest radius (uniform), or mean + spread (Gaussian).
    pub hi: f64,
    /// Gaussian radii, redrawn below this fraction of `lo`; None: uniform.
    pub gauss: Option<f64>,
}

impl Default for Radii {
    /// PFC's default radius range: 1.0.
    fn default() -> Self {
        Radii {
            lo: 1.0,
            hi: 1.0,
            gauss: None,
        }
    }
}

impl Radii {
    /// A radius drawn from `rng`.
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        match self.gauss {
            None if self.hi > self.lo => rng.random_range(self.lo..=self.hi),
            None => self.lo,
            Some(f) => {
                let (m, s) = (0.5 * (self.lo + self.hi), 0.5 * (self.hi - self.lo));
                loop {
                    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
                    let u2: f64 = rng.random();
                    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                    let r = m + s * z;
                    if r >= f * self.lo && r > 0.0 {
                        return r;
                    }
                }
            }
        }
    }
}

/// A grid of placed discs for overlap tests while generating. Its cells
/// tile the domain exactly (a whole number of cells per side, each at
/// least 2·rmax), so a periodic direction wraps cell indices onto the
/// right neighbours.
pub(crate) struct PlaceGrid {
    lo: Vec2,
    cell: Vec2,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<(Vec2, f64)>>,
}

impl PlaceGrid {
    pub(crate) fn new(dom: &Domain, rmax: f64) -> PlaceGrid {
        let size = dom.size();
        let want = (2.0 * rmax).max(size.x.min(size.y) / 4096.0);
        let nx = ((size.x / want).floor() as usize).clamp(1, 4096);
        let ny = ((size.y / want).floor() as usize).clamp(1, 4096);
        PlaceGrid {
            lo: dom.lo,
            cell: Vec2::new(size.x / nx as f64, size.y / ny as f64),
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }
    fn idx(&self, p: Vec2) -> (i64, i64) {
        (
            ((p.x - self.lo.x) / self.cell.x).floor() as i64,
            ((p.y - self.lo.y) / self.cell.y).floor() as i64,
        )
    }
    pub(crate) fn insert(&mut self, p: Vec2, r: f64) {
        let (i, j) = self.idx(p);
        let (i, j) = (
            i.clamp(0, self.nx as i64 - 1) as usize,
            j.clamp(0, self.ny as i64 - 1) as usize,
        );
        self.cells[j * self.nx + i].push((p, r));
    }
    pub(crate) fn overlaps(&self, dom: &Domain, p: Vec2, r: f64, rmax: f64) -> bool {
        let reach_x = ((r + rmax) / self.cell.x).ceil() as i64;
        let reach_y = ((r + rmax) / self.cell.y).ceil() as i64;
        let (ci, cj) = self.idx(p);
        let mut seen: Vec<usize> = Vec::new();
        for dj in -reach_y..=reach_y {
            for di in -reach_x..=reach_x {
                let (mut i, mut j) = (ci + di, cj + dj);
                if dom.periodic(0) {
                    i = i.rem_euclid(self.nx as i64);
                }
                if dom.periodic(1) {
                    j = j.rem_euclid(self.ny as i64);
                }
                if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                    continue;
                }
                let c = j as usize * self.nx + i as usize;
                if seen.contains(&c) {
                    continue;
                }
                seen.push(c);
                for &(q, rq) in &self.cells[c] {
                    if dom.delta(p, q).length() < r + rq {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// `ball generate`: `number` balls placed at random without overlap.
#[derive(Clone, Debug)]
pub struct Generate {
    /// How many.
    pub number: u64,
    /// Their radii.
    pub radii: Radii,
    /// The box (lower, upper corner) they lie wholly in; the domain if None.
    pub bounds: Option<(Vec2, Vec2)>,
    /// Group (slot, name).
    pub group: Option<(String, String)>,
    /// Attempts before giving up.
    pub tries: u64,
    /// All or nothing: refuse (create nothing) when not all balls fit;
    /// otherwise, as PFC, keep the balls placed within `tries`.
    pub strict: bool,
    /// The first id (then consecutive); the next free id if None.
    pub first_id: Option<u64>,
    /// Only positions and radii this range admits.
    pub range: Range,
}

/// `ball distribute`: overlapping balls until the solid fraction of the box
/// is 1 − porosity (overlaps ignored), bin by bin.
#[derive(Clone, Debug)]
pub struct Distribute {
    /// Target porosity.
    pub porosity: f64,
    /// Size bins: radii, the bin's fraction of the solid area, its group.
    pub bins: Vec<(Radii, f64, Option<String>)>,
    /// Group of balls of bins without their own.
    pub group: Option<String>,
    /// The slot of the groups (`Default` unless given).
    pub slot: String,
    /// The box; the domain if None.
    pub bounds: Option<(Vec2, Vec2)>,
    /// Radii scale factor.
    pub resolution: f64,
    /// Only centres this range admits; the porosity then refers to the part
    /// of the box the range covers.
    pub range: Range,
}

/// Points per side of the grid that measures which part of a box a range
/// covers (`ball distribute ... range`).
const COVER_GRID: usize = 256;

/// The fraction of the box [lo, hi] whose points `r` admits, counted on a
/// regular grid of cell centres (deterministic, no random numbers).
fn covered_fraction(
    r: &Range,
    lo: Vec2,
    hi: Vec2,
    dom: &Domain,
    geo: &super::geometry::Geometries,
) -> f64 {
    let n = COVER_GRID;
    let mut inside = 0usize;
    for j in 0..n {
        for i in 0..n {
            let p = Vec2::new(
                lo.x + (i as f64 + 0.5) / n as f64 * (hi.x - lo.x),
                lo.y + (j as f64 + 0.5) / n as f64 * (hi.y - lo.y),
            );
            if r.matches_point(p, 0.0, Some(dom), geo) {
                inside += 1;
            }
        }
    }
    inside as f64 / (n * n) as f64
}

/// Why a generation request was refused (nothing was created).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// No domain yet.
    #[error("the model domain is not set: use 'model domain extent xmin xmax [ymin ymax]' before creating bodies")]
    NoDomain,
    /// The box leaves the domain.
    #[error("the box must lie inside the model domain (x {} {}, y {} {})", .domain.lo.x, .domain.hi.x, .domain.lo.y, .domain.hi.y)]
    OutsideDomain {
        /// The box.
        lo: Vec2,
        /// Its upper corner.
        hi: Vec2,
        /// The domain.
        domain: Domain,
    },
    /// An id the request would give is taken.
    #[error("a ball with this id already exists")]
    IdTaken(u64),
    /// Not all balls fit.
    #[error("the box cannot hold {number} balls: only {placed} placed after {tries} tries; with strict nothing was created (increase 'tries', enlarge the box or reduce the radius)")]
    DoesNotFit {
        /// Balls asked for.
        number: u64,
        /// Balls placed.
        placed: usize,
        /// Attempts made.
        tries: u64,
    },
    /// The request needs more balls than one command places.
    #[error("too many balls for this box and radius range")]
    TooMany,
    /// The range admits no point of the box.
    #[error("the range admits no point of the box: no ball can be placed")]
    EmptyRange,
}

impl GenerateError {
    /// The word of the command a message points at.
    pub fn word(&self) -> String {
        match self {
            GenerateError::OutsideDomain { lo, hi, .. } => {
                format!("box {} {} {} {}", lo.x, hi.x, lo.y, hi.y)
            }
            GenerateError::IdTaken(id) => id.to_string(),
            GenerateError::DoesNotFit { number, .. } => number.to_string(),
            GenerateError::NoDomain | GenerateError::TooMany | GenerateError::EmptyRange => {
                String::new()
            }
        }
    }
}

impl World {
    /// The domain and the box a request works in.
    pub(crate) fn request_box(
        &self,
        bounds: Option<(Vec2, Vec2)>,
    ) -> Result<(Domain, Vec2, Vec2), GenerateError> {
        let dom = self.setup.domain.ok_or(GenerateError::NoDomain)?;
        let (lo, hi) = bounds.unwrap_or((dom.lo, dom.hi));
        if !(dom.contains(lo) && dom.contains(hi)) {
            return Err(GenerateError::OutsideDomain {
                lo,
                hi,
                domain: dom,
            });
        }
        Ok((dom, lo, hi))
    }

    /// Runs `ball generate`; returns the number of balls made (fewer than
    /// asked when they do not fit and the request is not strict).
    pub fn generate_balls(&mut self, g: &Generate) -> Result<u64, GenerateError> {
        let (dom, lo, hi) = self.request_box(g.bounds)?;
        let (n, radii) = (g.number, g.radii);
        let rmax_new = if radii.gauss.is_some() {
            radii.hi + 4.0 * (radii.hi - radii.lo)
        } else {
            radii.hi
        };
        let balls = &self.bodies.balls;
        let rmax = balls.radius.iter().cloned().fold(rmax_new, f64::max);
        let mut grid = PlaceGrid::new(&dom, rmax);
        for i in 0..balls.len() {
            grid.insert(balls.pos[i], balls.radius[i]);
        }
        let first = g.first_id.unwrap_or_else(|| balls.next_id()).max(1);
        // Existing ids in [first, first + n): look at the balls, not at every
        // requested id (n may be huge).
        let last = first.saturating_add(n);
        if let Some(&taken) = balls.id.iter().filter(|&&i| i >= first && i < last).min() {
            return Err(GenerateError::IdTaken(taken));
        }
        let mut rng = self.setup.rng.clone();
        let mut placed: Vec<(Vec2, f64)> = Vec::new();
        let mut attempts = 0u64;
        while (placed.len() as u64) < n {
            if attempts >= g.tries && !g.strict {
                break;
            }
            if attempts >= g.tries {
                return Err(GenerateError::DoesNotFit {
                    number: n,
                    placed: placed.len(),
                    tries: g.tries,
                });
            }
            attempts += 1;
            let r = radii.sample(&mut rng);
            if hi.x - lo.x < 2.0 * r || hi.y - lo.y < 2.0 * r {
                continue;
            }
            let p = Vec2::new(
                rng.random_range(lo.x + r..=hi.x - r),
                rng.random_range(lo.y + r..=hi.y - r),
            );
            if grid.overlaps(&dom, p, r, rmax) {
                continue;
            }
            if !g.range.is_all()
                && !g
                    .range
                    .matches_point(p, r, Some(&dom), &self.setup.geometry)
            {
                continue;
            }
            grid.insert(p, r);
            placed.push((p, r));
        }
        self.add_balls(placed.iter().enumerate().map(|(k, (p, r))| NewBall {
            id: first + k as u64,
            pos: *p,
            radius: *r,
            group: g.group.clone(),
        }));
        self.setup.rng = rng;
        Ok(placed.len() as u64)
    }

    /// Runs `ball distribute`; returns the number of balls made.
    pub fn distribute_balls(&mut self, d: &Distribute) -> Result<usize, GenerateError> {
        let (dom, lo, hi) = self.request_box(d.bounds)?;
        let cover = if d.range.is_all() {
            1.0
        } else {
            covered_fraction(&d.range, lo, hi, &dom, &self.setup.geometry)
        };
        if cover == 0.0 {
            return Err(GenerateError::EmptyRange);
        }
        let target = (1.0 - d.porosity) * (hi.x - lo.x) * (hi.y - lo.y) * cover;
        let mut rng = self.setup.rng.clone();
        let mut placed = Vec::new();
        for (r, f, g) in &d.bins {
            let goal = target * f;
            // Uniform radii: at least goal / (π rmax²) balls are needed; refuse
            // before placing (and allocating) them when that exceeds the limit.
            let rmax = r.hi * d.resolution;
            if r.gauss.is_none() && goal / (std::f64::consts::PI * rmax * rmax) > DISTRIBUTE_LIMIT {
                return Err(GenerateError::TooMany);
            }
            let mut area = 0.0;
            let mut guard = 0u64;
            while area < goal {
                guard += 1;
                if guard as f64 > DISTRIBUTE_LIMIT {
                    return Err(GenerateError::TooMany);
                }
                let rad = r.sample(&mut rng) * d.resolution;
                let a = std::f64::consts::PI * rad * rad;
                let (xl, xh) = if hi.x - lo.x > 2.0 * rad {
                    (lo.x + rad, hi.x - rad)
                } else {
                    (lo.x, hi.x)
                };
                let (yl, yh) = if hi.y - lo.y > 2.0 * rad {
                    (lo.y + rad, hi.y - rad)
                } else {
                    (lo.y, hi.y)
                };
                let p = Vec2::new(rng.random_range(xl..=xh), rng.random_range(yl..=yh));
                if !d.range.is_all()
                    && !d
                        .range
                        .matches_point(p, rad, Some(&dom), &self.setup.geometry)
                {
                    continue;
                }
                placed.push((p, rad, g.clone().or(d.group.clone())));
                area += a;
            }
        }
        let first = self.bodies.balls.next_id();
        let n = placed.len();
        self.add_balls(
            placed
                .into_iter()
                .enumerate()
                .map(|(k, (p, r, g))| NewBall {
                    id: first + k as u64,
                    pos: p,
                    radius: r,
                    group: g.map(|g| (d.slot.clone(), g)),
                }),
        );
        self.setup.rng = rng;
        Ok(n)
    }
}
