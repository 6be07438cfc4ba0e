//! The DEM world: bodies, contacts, the CMAT and the cycle.
//!
//! Module tree, in pipeline order: [`ball`] and [`wall`] (bodies),
//! [`domain`] (extent and boundary conditions), [`detect`] (stage 30:
//! spatial search, contact creation/deletion), [`cycle`] (stages 0, 10, 40,
//! 42: timestep, law of motion, force–displacement, sums), [`contact`] and
//! [`cmat`] (contacts and the assignment table), [`range`] (range phrases).
//! Commands (`crate::command`) edit a [`World`] only through validated calls;
//! the cycle never allocates once buffers have grown.

pub mod ball;
pub mod checkpoint;
pub mod cmat;
pub mod contact;
pub mod cycle;
pub mod detect;
pub mod domain;
pub mod range;
pub mod wall;

use crate::contact_models::{EndGeometry, EndProps, Registry};
use crate::math::Vec2;
use crate::measure::{history::Histories, Measure};
use ball::Balls;
use cmat::{Cmat, CmatSlot};
use contact::{Contact, ContactKind, Contacts};
use domain::Domain;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use wall::Wall;

/// How the timestep is chosen (reference §1 `model mechanical timestep`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TimestepMode {
    /// From stiffness and kinematic limits each cycle.
    Automatic,
    /// Fixed value.
    Fix(f64),
    /// Density scaling: inertial masses scaled so the step equals this value.
    Scale(f64),
}

/// Timestep settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimestepSettings {
    /// Mode.
    pub mode: TimestepMode,
    /// Safety factor on the stiffness limit (PFC default 0.8).
    pub safety: f64,
    /// Largest growth per cycle (PFC default 1.05).
    pub increment: f64,
    /// Upper bound, if any.
    pub maximum: Option<f64>,
}

impl Default for TimestepSettings {
    fn default() -> Self {
        TimestepSettings {
            mode: TimestepMode::Automatic,
            safety: 0.8,
            increment: 1.05,
            maximum: None,
        }
    }
}

/// Energy partitions (only updated while `model energy` is on).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    /// Work done on the balls by gravity and applied forces.
    pub body_work: f64,
    /// Work done on the balls by moving walls.
    pub boundary_work: f64,
    /// Energy dissipated by local damping (positive).
    pub local_damping: f64,
}

/// Mechanical ratios of the last cycle (reference §8.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ratios {
    /// mean |F_unbalanced| / mean |F_applied|.
    pub average: f64,
    /// max |F_unbalanced| / mean |F_applied|.
    pub maximum: f64,
    /// max over bodies of |F_unbalanced| / |F_applied|.
    pub local: f64,
    /// mean |F_unbalanced|.
    pub unbal_average: f64,
    /// max |F_unbalanced|.
    pub unbal_maximum: f64,
}

/// A callback registration (runs a rhai function at a cycle point or event).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Callback {
    /// rhai function name.
    pub func: String,
    /// Cycle point, or `None` for an event callback.
    pub point: Option<f64>,
    /// Event name for event callbacks.
    pub event: Option<String>,
    /// Run every `interval` cycles.
    pub interval: u64,
}

/// Buffers reused by the cycle, rebuilt by each force stage before use
/// (so they need not be saved).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// Σ translational stiffness per ball.
    pub k_tran: Vec<f64>,
    /// Σ rotational stiffness per ball.
    pub k_rot: Vec<f64>,
    /// Σ |contact force| per ball.
    pub f_abs: Vec<f64>,
    /// Balls to destroy (domain condition).
    pub doomed: Vec<usize>,
    /// Events of the last step: (contact id, event bits).
    /// (contact id, event bits, model id).
    pub events: Vec<(u64, u32, u16)>,
}

/// The whole mechanical model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct World {
    /// Title.
    pub title: String,
    /// Domain (must be set before bodies are created).
    pub domain: Option<Domain>,
    /// Gravity.
    pub gravity: Vec2,
    /// Balls.
    pub balls: Balls,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Contacts.
    pub contacts: Contacts,
    /// Contact model assignment table.
    pub cmat: Cmat,
    /// Model names by id (checked on restore).
    pub model_names: Vec<String>,
    /// Models.
    #[serde(skip)]
    pub registry: Registry,
    /// Timestep settings.
    pub ts: TimestepSettings,
    /// Current timestep.
    pub dt: f64,
    /// Mechanical time.
    pub time: f64,
    /// Cycles taken.
    pub step: u64,
    /// Random generator (`model random`, `ball generate`).
    pub rng: Xoshiro256PlusPlus,
    /// Energy tracking on.
    pub energy_on: bool,
    /// Energy partitions.
    pub energy: Energies,
    /// Large-strain mode (contacts created and deleted while cycling).
    pub large_strain: bool,
    /// Strength may fail (false during the elastic stage of `solve elastic`).
    pub can_fail: bool,
    /// Ratios of the last cycle.
    pub ratios: Ratios,
    /// Measurement circles.
    pub measures: Vec<Measure>,
    /// Histories.
    pub histories: Histories,
    /// Callback registrations.
    pub callbacks: Vec<Callback>,
    /// Whether event callbacks want contact events.
    pub want_events: bool,
    /// Positions at the last spatial search.
    pub search_ref: Vec<Vec2>,
    /// Wall vertices at the last search (all walls, concatenated).
    pub search_ref_walls: Vec<Vec2>,
    /// Proximity margin used by the last search.
    pub search_margin: f64,
    /// Contacts must be re-detected before the next force stage.
    pub dirty: bool,
    /// Warnings raised while cycling (e.g. a viscous chain that rings at
    /// this timestep), oldest first; the session prints new ones.
    #[serde(skip)]
    pub warnings: Vec<String>,
    /// Registry ids of the models that have already warned in this model.
    #[serde(skip)]
    pub warned_models: Vec<u16>,
    /// How many of `warnings` the session has printed.
    #[serde(skip)]
    pub warnings_shown: usize,
    /// Plugins loaded in this session (recorded in saves).
    #[serde(default)]
    pub plugins: Vec<crate::contact_models::plugin::PluginInfo>,
    /// State before the current cycle, while plugin models are in use.
    #[serde(skip)]
    pub checkpoint: Option<checkpoint::Checkpoint>,
    /// `model cycle`/`model solve` is running (a callback may not start
    /// another).
    #[serde(skip)]
    pub cycling: bool,
    /// Scratch buffers.
    #[serde(skip)]
    pub scratch: Scratch,
    /// Spatial search buffers.
    #[serde(skip)]
    pub detector: detect::Detector,
}

/// The two ends of a contact, for inheritance.
struct Ends<'a> {
    w: &'a World,
    kind: ContactKind,
    e1: usize,
    e2: usize,
}

impl EndProps for Ends<'_> {
    fn pair(&self, name: &str) -> Option<(f64, f64)> {
        let a = self.w.balls.prop(name, self.e1)?;
        let b = match self.kind {
            ContactKind::BallBall => self.w.balls.prop(name, self.e2),
            ContactKind::BallFacet => self.w.walls[self.e2].props.get(name).copied(),
        }?;
        Some((a, b))
    }
}

impl Default for World {
    fn default() -> Self {
        let registry = Registry::default();
        World {
            title: String::new(),
            domain: None,
            gravity: Vec2::ZERO,
            balls: Balls::default(),
            walls: Vec::new(),
            contacts: Contacts::default(),
            cmat: Cmat::default(),
            model_names: registry.names().iter().map(|s| s.to_string()).collect(),
            registry,
            ts: TimestepSettings::default(),
            dt: 0.0,
            time: 0.0,
            step: 0,
            rng: Xoshiro256PlusPlus::seed_from_u64(10001),
            energy_on: false,
            energy: Energies::default(),
            large_strain: true,
            can_fail: true,
            ratios: Ratios::default(),
            measures: Vec::new(),
            histories: Histories::default(),
            callbacks: Vec::new(),
            want_events: false,
            warnings: Vec::new(),
            warned_models: Vec::new(),
            warnings_shown: 0,
            plugins: Vec::new(),
            checkpoint: None,
            cycling: false,
            search_ref: Vec::new(),
            search_ref_walls: Vec::new(),
            search_margin: 0.0,
            dirty: true,
            scratch: Scratch::default(),
            detector: detect::Detector::default(),
        }
    }
}

impl World {
    /// A fresh, empty model (`model new`).
    pub fn new() -> World {
        World::default()
    }

    /// An empty model that keeps the loaded plugins of `old` (`model new`:
    /// plugins stay loaded for the session, as in PFC).
    pub fn new_keeping_plugins(old: &World) -> World {
        let mut w = World::default();
        w.registry = old.registry.keeping_loaded();
        w.model_names = w.registry.names().iter().map(|s| s.to_string()).collect();
        w.plugins = old.plugins.clone();
        w
    }

    /// Geometry of the ends of a contact (curvature radii; 0 for a facet).
    pub fn end_geometry(&self, kind: ContactKind, e1: usize, e2: usize) -> EndGeometry {
        match kind {
            ContactKind::BallBall => EndGeometry {
                r1: self.balls.radius[e1],
                r2: self.balls.radius[e2],
            },
            ContactKind::BallFacet => EndGeometry {
                r1: self.balls.radius[e1],
                r2: 0.0,
            },
        }
    }

    /// Runs property inheritance for one slot row (reference §5.5): the
    /// model combines the surface properties of both ends for each
    /// inheritable property whose flag is on ([`crate::contact_models::ContactModel::inherit`]).
    pub fn inherit_row(
        &self,
        model: usize,
        inherit: u64,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        row: &mut [f64],
    ) -> Result<(), String> {
        if inherit == 0 {
            return Ok(());
        }
        let ends = Ends {
            w: self,
            kind,
            e1,
            e2,
        };
        self.registry.get(model).get().inherit(row, inherit, &ends)
    }

    /// The CMAT slot a new contact receives.
    pub fn cmat_slot_for(
        &self,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        point: Vec2,
    ) -> Option<&CmatSlot> {
        for (slot, range) in &self.cmat.entries {
            if range.matches_new_contact(self, kind, e1, e2, point) {
                return Some(slot);
            }
        }
        self.cmat.defaults[kind.index()].as_ref()
    }

    /// Installs a configured model on an (existing or new) contact row:
    /// prototype values, inheritance, methods. Errors come from methods.
    pub fn install(
        &self,
        slot: &CmatSlot,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        row: &mut [f64],
    ) -> Result<u64, String> {
        let n = slot.row.len();
        row.iter_mut().for_each(|v| *v = 0.0);
        row[..n].copy_from_slice(&slot.row);
        self.inherit_row(slot.model, slot.inherit, kind, e1, e2, row)?;
        let mut inherit = slot.inherit;
        let geom = self.end_geometry(kind, e1, e2);
        let m = self.registry.get(slot.model).get();
        for (mi, args) in &slot.methods {
            inherit &= !m.method(row, *mi, args, &geom)?;
        }
        m.created(row, &geom);
        Ok(inherit)
    }

    /// Re-runs inheritance on every contact (start of cycling; `ball property`).
    /// Every inheritable value is applied that the models accept; the first
    /// refusal is returned (cycling then stops and names it).
    pub fn update_inheritance(&mut self) -> Result<(), String> {
        let stride = self.contacts.stride;
        let mut data = std::mem::take(&mut self.contacts.data);
        let mut first = Ok(());
        for (i, c) in self.contacts.list.iter().enumerate() {
            if c.inherit != 0 {
                let r = self.inherit_row(
                    c.model as usize,
                    c.inherit,
                    c.kind,
                    c.e1 as usize,
                    c.e2 as usize,
                    &mut data[i * stride..(i + 1) * stride],
                );
                if let (Err(e), true) = (r, first.is_ok()) {
                    first = Err(format!(
                        "contact {} ({}): {e}",
                        c.id,
                        self.registry.get(c.model as usize).get().name()
                    ));
                }
            }
        }
        self.contacts.data = data;
        first
    }

    /// Deletes the balls for which `kill[i]` is true, with their contacts.
    pub fn delete_balls(&mut self, kill: &[bool]) {
        if !kill.iter().any(|&k| k) {
            return;
        }
        let keep: Vec<bool> = kill.iter().map(|k| !k).collect();
        let map = self.balls.retain(&keep);
        if self.search_ref.len() == keep.len() {
            let mut it = keep.iter();
            self.search_ref.retain(|_| *it.next().unwrap_or(&false));
        }
        self.remap_contacts(&map, None);
        self.dirty = true;
    }

    /// Deletes walls for which `kill[k]` is true, with their contacts.
    pub fn delete_walls(&mut self, kill: &[bool]) {
        if !kill.iter().any(|&k| k) {
            return;
        }
        let mut map = Vec::with_capacity(kill.len());
        let mut n = 0;
        for &k in kill {
            map.push(if k {
                None
            } else {
                n += 1;
                Some(n - 1)
            });
        }
        let mut it = kill.iter();
        self.walls.retain(|_| !*it.next().unwrap_or(&false));
        let ident: Vec<Option<usize>> = (0..self.balls.len()).map(Some).collect();
        self.remap_contacts(&ident, Some(&map));
        self.search_ref_walls.clear();
        self.dirty = true;
    }

    fn remap_contacts(&mut self, balls: &[Option<usize>], walls: Option<&[Option<usize>]>) {
        let stride = self.contacts.stride;
        let old_list = std::mem::take(&mut self.contacts.list);
        let old_data = std::mem::take(&mut self.contacts.data);
        let mut list = Vec::with_capacity(old_list.len());
        let mut data = Vec::with_capacity(old_data.len());
        for (i, mut c) in old_list.into_iter().enumerate() {
            let Some(e1) = balls.get(c.e1 as usize).copied().flatten() else {
                continue;
            };
            let e2 = match c.kind {
                ContactKind::BallBall => balls.get(c.e2 as usize).copied().flatten(),
                ContactKind::BallFacet => match walls {
                    Some(w) => w.get(c.e2 as usize).copied().flatten(),
                    None => Some(c.e2 as usize),
                },
            };
            let Some(e2) = e2 else { continue };
            c.e1 = e1 as u32;
            c.e2 = e2 as u32;
            list.push(c);
            data.extend_from_slice(&old_data[i * stride..(i + 1) * stride]);
        }
        self.contacts.list = list;
        self.contacts.data = data;
    }

    /// Creates a contact record (not yet in the list) for a pair.
    pub(crate) fn new_contact(&mut self, kind: ContactKind, e1: usize, e2: usize) -> Contact {
        let id = self.contacts.next_id + 1;
        self.contacts.next_id = id;
        Contact {
            id,
            kind,
            e1: e1 as u32,
            e2: e2 as u32,
            model: Registry::NULL as u16,
            active: false,
            inherit: 0,
            facet: 0,
            gap: f64::INFINITY,
            normal: Vec2::new(1.0, 0.0),
            point: Vec2::ZERO,
            force: Vec2::ZERO,
            fn_: 0.0,
            fs: 0.0,
            moment: 0.0,
            events: 0,
        }
    }

    /// Total kinetic energy (translational and rotational, inertial masses).
    pub fn kinetic_energy(&self) -> f64 {
        let b = &self.balls;
        (0..b.len())
            .map(|i| {
                let m = b.mass(i) * b.mass_scale[i];
                let mi = b.moi(i) * b.moi_scale[i];
                0.5 * m * b.vel[i].length_sq() + 0.5 * mi * b.spin[i] * b.spin[i]
            })
            .sum()
    }

    /// Sum over contacts of model energy `name` (e.g. `estrain`).
    pub fn contact_energy(&self, name: &str) -> f64 {
        let mut e = 0.0;
        for (i, c) in self.contacts.list.iter().enumerate() {
            let m = self.registry.get(c.model as usize).get();
            if let Some(k) = m
                .energies()
                .iter()
                .position(|n| n.eq_ignore_ascii_case(name))
            {
                e += m.energy(self.contacts.row(i), k);
            }
        }
        e
    }

    /// Energy by PFC partition name (`kinetic`, `body`, `boundary`,
    /// `local-damping`, or a contact energy such as `estrain`).
    pub fn energy_by_name(&self, name: &str) -> Option<f64> {
        Some(match name.to_ascii_lowercase().as_str() {
            "kinetic" | "ekinetic" => self.kinetic_energy(),
            "body" | "ebody" => self.energy.body_work,
            "boundary" | "eboundary" => self.energy.boundary_work,
            "local-damping" | "localdamping" | "elocaldamping" | "edamp" => {
                self.energy.local_damping
            }
            other => {
                let known = self
                    .registry
                    .names()
                    .iter()
                    .filter_map(|n| self.registry.find(n))
                    .any(|id| {
                        self.registry
                            .get(id)
                            .get()
                            .energies()
                            .iter()
                            .any(|e| e.eq_ignore_ascii_case(other))
                    });
                if !known {
                    return None;
                }
                self.contact_energy(other)
            }
        })
    }

    /// A hash of the full mechanical state (positions, velocities, spins,
    /// contact forces and rows), for bit-identity tests.
    pub fn state_hash(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let b = &self.balls;
        for i in 0..b.len() {
            b.id[i].hash(&mut h);
            b.pos[i].x.to_bits().hash(&mut h);
            b.pos[i].y.to_bits().hash(&mut h);
            b.vel[i].x.to_bits().hash(&mut h);
            b.vel[i].y.to_bits().hash(&mut h);
            b.spin[i].to_bits().hash(&mut h);
        }
        for w in &self.walls {
            for v in &w.vertices {
                v.x.to_bits().hash(&mut h);
                v.y.to_bits().hash(&mut h);
            }
        }
        for (i, c) in self.contacts.list.iter().enumerate() {
            c.key().hash(&mut h);
            c.force.x.to_bits().hash(&mut h);
            c.force.y.to_bits().hash(&mut h);
            for v in self.contacts.row(i) {
                v.to_bits().hash(&mut h);
            }
        }
        self.time.to_bits().hash(&mut h);
        self.dt.to_bits().hash(&mut h);
        h.finish()
    }
}
