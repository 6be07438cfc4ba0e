//! What the user sets up before and between cycles: title, domain,
//! gravity, the contact model assignment table, timestep settings, large
//! strain, energy tracking, the random generator, callback registrations.
//!
//! Each setting is changed through a `World` method that keeps what
//! depends on it true (a new domain or CMAT marks the contacts for a new
//! search; leaving density scaling restores real masses). A new setting is
//! a field of [`Setup`] (saved with the model; give it `#[serde(default)]`
//! so older saves restore) and its setter here.

use super::cmat::CmatSlot;
use super::contact::ContactKind;
use super::domain::Domain;
use super::range::Range;
use super::World;
use crate::math::Vec2;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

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

/// A callback registration (runs a script function at a cycle point or event).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Callback {
    /// Function name.
    pub func: String,
    /// Cycle point, or `None` for an event callback.
    pub point: Option<f64>,
    /// Event name for event callbacks.
    pub event: Option<String>,
    /// Run every `interval` cycles.
    pub interval: u64,
}

/// The seed `model new` starts the random generator from (PFC's default).
pub const DEFAULT_SEED: u64 = 10001;

/// What the user set up.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Setup {
    /// Title.
    pub title: String,
    /// Domain (must be set before bodies are created).
    pub domain: Option<Domain>,
    /// Gravity.
    pub gravity: Vec2,
    /// Contact model assignment table.
    pub cmat: super::cmat::Cmat,
    /// Timestep settings.
    pub timestep: TimestepSettings,
    /// Large-strain mode (contacts created and deleted while cycling).
    pub large_strain: bool,
    /// Energy tracking on.
    pub energy_on: bool,
    /// Random generator (`model random`, `ball generate`).
    pub rng: Xoshiro256PlusPlus,
    /// The seed of the last `model random` (None: the default seed).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Callback registrations.
    pub callbacks: Vec<Callback>,
    /// Geometry sets (`geometry import`).
    #[serde(default)]
    pub geometry: super::geometry::Geometries,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            title: String::new(),
            domain: None,
            gravity: Vec2::ZERO,
            cmat: Default::default(),
            timestep: TimestepSettings::default(),
            large_strain: true,
            energy_on: false,
            rng: Xoshiro256PlusPlus::seed_from_u64(DEFAULT_SEED),
            seed: None,
            callbacks: Vec::new(),
            geometry: Default::default(),
        }
    }
}

impl World {
    /// Sets the title.
    pub fn set_title(&mut self, t: String) {
        self.setup.title = t;
    }
    /// Sets the domain; contacts are searched again.
    pub fn set_domain(&mut self, d: Domain) {
        self.setup.domain = Some(d);
        self.search.invalidate();
    }
    /// Sets gravity.
    pub fn set_gravity(&mut self, g: Vec2) {
        self.setup.gravity = g;
    }
    /// Seeds the random generator.
    pub fn seed_random(&mut self, seed: u64) {
        self.setup.rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        self.setup.seed = Some(seed);
    }
    /// Replaces the random generator (a generator drew from a copy).
    pub fn set_rng(&mut self, rng: Xoshiro256PlusPlus) {
        self.setup.rng = rng;
    }
    /// Large-strain mode on or off.
    pub fn set_large_strain(&mut self, on: bool) {
        self.setup.large_strain = on;
    }
    /// Energy tracking on or off.
    pub fn set_energy_tracking(&mut self, on: bool) {
        self.setup.energy_on = on;
    }
    /// Sets the timestep settings. Leaving density scaling returns the
    /// balls to their real masses with their momentum kept.
    pub fn set_timestep_settings(&mut self, ts: TimestepSettings) {
        let leaving_scale = !matches!(ts.mode, TimestepMode::Scale(_))
            && matches!(self.setup.timestep.mode, TimestepMode::Scale(_));
        if leaving_scale {
            let b = &mut self.bodies.balls;
            for i in 0..b.len() {
                b.vel[i] = b.vel[i] * b.mass_scale(i);
                b.spin[i] *= b.moi_scale(i);
            }
            b.clear_scales();
            self.unscale_clumps();
        }
        self.setup.timestep = ts;
    }
    /// Sets the mechanical time (`model mechanical time-total`).
    pub fn set_time(&mut self, t: f64) {
        self.clock.time = t;
    }

    /// Sets the CMAT default slot of contact type `t` (`None`: a pebble type
    /// takes its kind's again); contacts are searched again.
    pub fn set_cmat_default_type(&mut self, t: super::contact::EndsType, slot: Option<CmatSlot>) {
        if let Some(s) = &slot {
            let width = self.models.registry.get(s.model).get().slots();
            self.contacts.ensure_stride(width);
        }
        self.setup.cmat.set_default(t, slot);
        self.search.invalidate();
    }
    /// Sets the CMAT default slot of each of `kinds`; contacts are searched
    /// again (existing ones keep their models until `contact cmat apply`).
    pub fn set_cmat_default(&mut self, kinds: &[ContactKind], slot: CmatSlot) {
        let width = self.models.registry.get(slot.model).get().slots();
        for k in kinds {
            self.setup.cmat.defaults[k.index()] = Some(slot.clone());
        }
        self.contacts.ensure_stride(width);
        self.search.invalidate();
    }
    /// Inserts a CMAT entry at position `at` (0-based, clamped to the end).
    pub fn insert_cmat_entry(&mut self, at: usize, slot: CmatSlot, range: Range) {
        let at = at.min(self.setup.cmat.entries.len());
        self.setup.cmat.entries.insert(at, (slot, range));
        self.search.invalidate();
    }
    /// Replaces the slot of CMAT entry `i` (0-based, existing) and, when
    /// given, its range.
    pub fn modify_cmat_entry(&mut self, i: usize, slot: CmatSlot, range: Option<Range>) {
        if let Some(e) = self.setup.cmat.entries.get_mut(i) {
            e.0 = slot;
            if let Some(r) = range {
                e.1 = r;
            }
            self.search.invalidate();
        }
    }
    /// Removes CMAT entry `i` (0-based); false when there is none.
    pub fn remove_cmat_entry(&mut self, i: usize) -> bool {
        if i >= self.setup.cmat.entries.len() {
            return false;
        }
        self.setup.cmat.entries.remove(i);
        true
    }
    /// Removes every CMAT entry (the defaults stay).
    pub fn clear_cmat_entries(&mut self) {
        self.setup.cmat.entries.clear();
    }
    /// Sets the extra proximity of every CMAT slot; contacts are searched again.
    pub fn set_cmat_proximity(&mut self, d: f64) {
        let cmat = &mut self.setup.cmat;
        for s in cmat.defaults_mut() {
            s.proximity = d;
        }
        for (s, _) in &mut cmat.entries {
            s.proximity = d;
        }
        self.search.invalidate();
    }

    /// Registers a callback.
    pub fn add_callback(&mut self, c: Callback) {
        self.setup.callbacks.push(c);
    }
    /// Removes callback `i`; false when there is none.
    pub fn remove_callback(&mut self, i: usize) -> bool {
        if i >= self.setup.callbacks.len() {
            return false;
        }
        self.setup.callbacks.remove(i);
        true
    }
}
