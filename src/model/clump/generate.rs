//! Samples of clumps: `clump generate` (non-overlapping clumps placed at
//! random in a box, as many as fit) and `clump distribute` (overlapping
//! clumps to a target porosity, measured with the clumps' areas, to be
//! resolved by cycling), both with templates drawn by weight, sizes
//! (equivalent-area diameters) uniform in a range, and orientations fixed
//! or uniform in an azimuth range. The model's random generator draws
//! everything, so `model random` repeats a sample.

use super::{NewClump, World};
use crate::math::Vec2;
use crate::model::generate::PlaceGrid;
use rand::Rng;

/// Orientation of generated clumps: rotation from the template, radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orientation {
    /// Every clump turned by this angle.
    Fixed(f64),
    /// Uniform in [a1, a2].
    Azimuth(f64, f64),
}

/// A `clump generate` / `clump distribute` request.
#[derive(Clone, Debug)]
pub struct ClumpSample {
    /// How many clumps (`generate`).
    pub number: Option<u64>,
    /// Target porosity of the box (`distribute`).
    pub porosity: Option<f64>,
    /// Equivalent-area diameter range (None: the templates' own size).
    pub diameter: Option<(f64, f64)>,
    /// Templates and their weights.
    pub templates: Vec<(String, f64)>,
    /// Box (None: the domain).
    pub bounds: Option<(Vec2, Vec2)>,
    /// Orientation.
    pub orientation: Orientation,
    /// Density.
    pub density: f64,
    /// Group in the default slot.
    pub group: Option<String>,
    /// Placement attempts (`generate`).
    pub tries: u64,
}

/// A clump drawn: template name, pebbles about its centroid (turned), the
/// centroid's place, the rotation.
type Drawn = (String, Vec<(f64, Vec2)>, Vec2, f64);

/// The most clumps one request places.
const LIMIT: usize = 2_000_000;

impl World {
    /// Runs a clump sample request; returns how many clumps it made
    /// (`generate` may make fewer than asked: those that fit). Nothing
    /// changes when it is refused.
    pub fn sample_clumps(&mut self, g: &ClumpSample) -> Result<usize, String> {
        let (dom, lo, hi) = self.request_box(g.bounds).map_err(|e| e.to_string())?;
        // A periodic direction the box spans lets clumps cross its bounds
        // (they are wrapped); elsewhere they stay inside the box.
        let wraps = [
            dom.periodic(0) && lo.x <= dom.lo.x && hi.x >= dom.hi.x,
            dom.periodic(1) && lo.y <= dom.lo.y && hi.y >= dom.hi.y,
        ];
        if g.templates.is_empty() {
            return Err("no templates: give templates n 't1' w1 … or template 't'".into());
        }
        let mut temps = Vec::new();
        let mut wsum = 0.0;
        for (name, w) in &g.templates {
            let t = self
                .bodies
                .clumps
                .template(name)
                .ok_or_else(|| format!("no clump template named '{name}'"))?;
            if !(w.is_finite() && *w > 0.0) {
                return Err(format!(
                    "template '{name}': weight must be positive, got {w}"
                ));
            }
            wsum += w;
            temps.push((t.clone(), wsum));
        }
        if let Some((a, b)) = g.diameter {
            if !(a > 0.0 && b >= a && b.is_finite()) {
                return Err(format!("diameter range must be 0 < lo ≤ hi, got {a} {b}"));
            }
        }
        let mut rng = self.setup.rng.clone();
        // One clump drawn: its pebbles (radius, centre) about the origin
        // and its area.
        let draw = |rng: &mut rand_xoshiro::Xoshiro256PlusPlus| {
            let u = rng.random::<f64>() * wsum;
            let t = &temps
                .iter()
                .find(|(_, c)| u < *c)
                .unwrap_or(&temps[temps.len() - 1])
                .0;
            let s = match g.diameter {
                Some((a, b)) => {
                    let d = if b > a { rng.random_range(a..=b) } else { a };
                    d / (2.0 * (t.props.area / std::f64::consts::PI).sqrt())
                }
                None => 1.0,
            };
            let th = match g.orientation {
                Orientation::Fixed(a) => a,
                Orientation::Azimuth(a, b) if b > a => rng.random_range(a..=b),
                Orientation::Azimuth(a, _) => a,
            };
            let c = t.props.centroid;
            let peb: Vec<(f64, Vec2)> = t
                .pebbles
                .iter()
                .map(|(r, p)| (r * s, ((*p - c) * s).rotated(th)))
                .collect();
            (t.name.clone(), peb, t.props.area * s * s, th)
        };
        let mut made: Vec<Drawn> = Vec::new();
        if let Some(por) = g.porosity {
            if !(0.0..1.0).contains(&por) {
                return Err(format!("porosity must be in [0, 1), got {por}"));
            }
            let goal = (1.0 - por) * (hi.x - lo.x) * (hi.y - lo.y);
            let mut area = 0.0;
            while area < goal {
                if made.len() >= LIMIT {
                    return Err("too many clumps for this box and size range".into());
                }
                let (name, peb, a, th) = draw(&mut rng);
                let x = Vec2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
                area += a;
                made.push((name, peb, x, th));
            }
        } else {
            let n = g.number.unwrap_or(0) as usize;
            let b = &self.bodies.balls;
            let rmax_t = temps
                .iter()
                .flat_map(|(t, _)| t.pebbles.iter().map(|p| p.0))
                .fold(0.0, f64::max)
                * g.diameter.map_or(1.0, |(_, hi_d)| {
                    temps
                        .iter()
                        .map(|(t, _)| hi_d / (2.0 * (t.props.area / std::f64::consts::PI).sqrt()))
                        .fold(0.0, f64::max)
                });
            let rmax = b.radius.iter().cloned().fold(rmax_t, f64::max);
            let mut grid = PlaceGrid::new(&dom, rmax);
            for i in 0..b.len() {
                grid.insert(b.pos[i], b.radius[i]);
            }
            let mut tries = 0u64;
            while made.len() < n.min(LIMIT) && tries < g.tries {
                tries += 1;
                let (name, peb, _, th) = draw(&mut rng);
                let x = Vec2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
                let wrapped = |p: Vec2| {
                    let mut q = x + p;
                    dom.wrap(&mut q);
                    q
                };
                let fits = peb.iter().all(|(r, p)| {
                    let q = x + *p;
                    (wraps[0] || (q.x - r >= lo.x && q.x + r <= hi.x))
                        && (wraps[1] || (q.y - r >= lo.y && q.y + r <= hi.y))
                        && !grid.overlaps(&dom, wrapped(*p), *r, rmax)
                });
                if !fits {
                    continue;
                }
                for (r, p) in &peb {
                    grid.insert(wrapped(*p), *r);
                }
                made.push((name, peb, x, th));
            }
        }
        let count = made.len();
        for (name, peb, x, th) in made {
            // Pebbles about the centroid, already turned: placed as given.
            let pebbles = peb.into_iter().map(|(r, p)| (r, x + p)).collect();
            let id = self.create_clump(NewClump {
                id: None,
                pebbles,
                pos: None,
                angle: 0.0,
                density: g.density,
                template: name,
                group: g.group.clone(),
            })?;
            // The rotation from the template is the angle drawn; the long
            // axis is the template's, turned by it.
            let k = self.bodies.clumps.len() - 1;
            debug_assert_eq!(self.bodies.clumps.id[k], id);
            self.bodies.clumps.angle[k] = th;
            self.bodies.clumps.axis0[k] =
                (self.bodies.clumps.axis0[k] - th).rem_euclid(std::f64::consts::PI);
            // Offsets back in the template frame so the pose turns them.
            let cl = &mut self.bodies.clumps;
            for p in cl.pebbles(k) {
                cl.offset[p] = cl.offset[p].rotated(-th);
            }
        }
        self.setup.rng = rng;
        Ok(count)
    }
}
