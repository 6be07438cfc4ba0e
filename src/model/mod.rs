//! The DEM world: bodies, contacts, the setup they live in, what is
//! recorded about them, and the cycle that moves them.
//!
//! A [`World`] is split by lifecycle, each part a struct with its own
//! invariants:
//!
//! | part | what | saved | changed by |
//! |---|---|---|---|
//! | [`Setup`] | title, domain, gravity, CMAT, timestep settings, large strain, energy tracking, random generator, callback registrations | yes | commands |
//! | [`Bodies`] | balls and walls | yes | commands, the cycle |
//! | [`Contacts`] | contacts and their slot rows | yes | the search, the force stage |
//! | [`Clock`] | time, step, timestep, ratios, energies | yes | the cycle |
//! | [`Models`] | the contact models (built-in, loaded plugins) | by name | `program load` |
//! | [`Records`] | measurement circles, histories | yes | commands, the run loop |
//! | [`detect::Search`] | reference positions of the last search | yes | the search |
//! | [`RunState`] | the running cycle command: checkpoint, warnings, the cost profile | no | the run loop |
//! | [`Scratch`] | buffers each cycle rebuilds | no | the cycle |
//!
//! The parts are private: other layers read them through accessors
//! ([`World::balls`], [`World::setup`], …) and change them through `World`
//! methods, which keep the invariants (a change of geometry marks the
//! contacts for a new search; a change of surface properties re-runs
//! inheritance). A rollback checkpoint copies whole parts
//! ([`checkpoint`]); a save writes them ([`crate::output::save`]).
//!
//! Module tree, in pipeline order: [`setup`], [`ball`], [`wall`],
//! [`bodies`] (adding, editing and deleting bodies), [`domain`] (extent and
//! boundary conditions), [`detect`] (stage 30: spatial search, contact
//! creation/deletion), [`cycle`] (stages 0, 10, 40, 42: timestep, law of
//! motion, force–displacement, sums), [`run`] (the loop over cycles:
//! callbacks, events, histories, limits, rollback), [`profile`] (the cost
//! profile of the cycle's parts), [`checkpoint`],
//! [`contact`], [`cmat`] and [`assign`] (contacts, the assignment table,
//! models and properties of contacts), [`clock`], [`records`]
//! (measurements and histories), [`quantity`] (the named quantities
//! commands and scripts read and set), [`generate`] (sample generation),
//! [`range`] (range phrases), [`advise`] (`model advise`: what the scene
//! need not model, with numbers), [`error`], and [`scene`] (a builder of
//! scenes for tests and embedding programs).
//! The cycle never allocates once buffers have grown.

pub mod advise;
pub mod assign;
pub mod ball;
pub mod bodies;
pub mod budget;
pub mod checkpoint;
pub mod clock;
pub mod clump;
pub mod cmat;
pub mod contact;
pub mod cycle;
pub mod detect;
pub mod domain;
pub mod error;
pub mod generate;
pub mod geometry;
pub mod profile;
pub mod quantity;
pub mod range;
pub mod records;
pub mod run;
pub mod scene;
pub mod servo;
pub mod setup;
pub mod wall;

pub use bodies::Bodies;
pub use clock::{Clock, Energies, Ratios};
pub use error::{Error, HistoryError};
pub use records::Records;
pub use setup::{Callback, Setup, TimestepMode, TimestepSettings};

use crate::contact_models::plugin::PluginInfo;
use crate::contact_models::{EndGeometry, Registry};
use ball::Balls;
use cmat::Cmat;
use contact::{Contact, ContactKind, Contacts};
use domain::Domain;
use records::{history::Histories, measure::Measure};
use wall::Wall;

/// The contact models a world knows: the registry (built-ins first, then
/// the models loaded at run time, in load order) and the plugins loaded.
#[derive(Clone, Debug, Default)]
pub struct Models {
    /// Models by id.
    pub registry: Registry,
    /// Plugins loaded in this session (recorded in saves).
    pub plugins: Vec<PluginInfo>,
}

/// What the running `model cycle`/`model solve` keeps (never saved).
#[derive(Debug)]
pub struct RunState {
    /// State before the current cycle, while models that may fail are in use.
    pub(crate) checkpoint: Option<checkpoint::Checkpoint>,
    /// A cycle command is running (a callback may not start another).
    pub(crate) cycling: bool,
    /// Strength may fail (false during the elastic stage of `solve elastic`).
    pub(crate) can_fail: bool,
    /// Event callbacks want the contacts' events.
    pub(crate) want_events: bool,
    /// A solve limit reads the mechanical ratios every cycle, so the force
    /// stage computes them (else they are computed when asked).
    pub(crate) want_ratios: bool,
    /// Warnings raised while cycling (e.g. a viscous chain that rings at
    /// this timestep), oldest first.
    pub(crate) warnings: Vec<String>,
    /// Registry ids of the models that have already warned in this model.
    pub(crate) warned_models: Vec<u16>,
    /// How many of `warnings` have been shown.
    pub(crate) warnings_shown: usize,
    /// Local damping has been warned about (once per model).
    pub(crate) damping_warned: bool,
    /// The cost profile (`model profile`), not saved.
    pub(crate) profile: profile::Profile,
    /// The force and energy budget (`model budget`), not saved.
    pub(crate) budget: budget::Budget,
}

impl Default for RunState {
    fn default() -> Self {
        RunState {
            checkpoint: None,
            cycling: false,
            can_fail: true,
            want_events: false,
            want_ratios: false,
            warnings: Vec::new(),
            warned_models: Vec::new(),
            damping_warned: false,
            warnings_shown: 0,
            profile: profile::Profile::default(),
            budget: budget::Budget::default(),
        }
    }
}

/// Per-body sums of the force stage that the next timestep stage reads.
#[derive(Clone, Debug, Default)]
pub struct Sums {
    /// Σ translational stiffness per ball.
    pub k_tran: Vec<f64>,
    /// Σ rotational stiffness per ball.
    pub k_rot: Vec<f64>,
    /// Σ |contact force| per ball.
    pub f_abs: Vec<f64>,
}

/// Buffers reused by the cycle, rebuilt by each force stage before use
/// (so they need not be saved).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// Stiffness and force sums per ball.
    pub sums: Sums,
    /// Balls to destroy (domain condition).
    pub doomed: Vec<usize>,
    /// Events of the last step: (contact id, event bits, model id).
    pub events: Vec<(u64, u32, u16)>,
    /// Spatial search buffers.
    pub detector: detect::Detector,
    /// Which thread's part of the contacts sums each ball (built when the
    /// list changes).
    pub owners: Owners,
    /// Contacts by ball, for the per-ball sums when [`Owners`] does not
    /// apply (built when the list changes).
    pub by_body: ByBody,
    /// Each contact's part of its ends' sums (parallel force stage).
    pub contrib: Vec<cycle::forces::Contrib>,
    /// Each ball's inertial mass during the force stage.
    pub inertial_mass: Vec<f64>,
}

/// Owners of the per-ball sums for the parallel force stage. The contact
/// list is cut into segments of `seg_len` contacts, each run by one task;
/// a ball all of whose contacts lie in one segment is that segment's, and
/// its task adds their forces and moments while it runs them, in contact
/// order. The other balls (`SHARED`: near a cut, or reached by a contact
/// from far down the list) are summed afterwards, serially, from the
/// contacts in `shared`, in contact order. Either way each sum adds the
/// same terms in the same order as one pass over the list: the same bits
/// for any thread count.
#[derive(Clone, Debug, Default)]
pub struct Owners {
    /// Segment length the index was built for (0: not built).
    pub seg_len: usize,
    /// Per ball: its segment, [`Owners::SHARED`] or [`Owners::NONE`].
    pub owner: Vec<u32>,
    /// Contacts with a shared end, ascending.
    pub shared: Vec<u32>,
    /// Few enough balls are shared for the owned sums to pay (else the
    /// force stage sums through [`ByBody`]).
    pub usable: bool,
}

impl Owners {
    /// A ball touched by contacts of several segments.
    pub const SHARED: u32 = u32::MAX;
    /// A ball without contacts.
    pub const NONE: u32 = u32::MAX - 1;
}

/// The contacts of each ball, in contact order, for the parallel per-ball
/// sums: ball b is end 2 of the contacts `idx[start[b]..start[b + 1]]`
/// (ball–ball contacts of lower balls) and end 1 of the ball–ball contacts
/// `own[b]..own[b + 1]` and of the ball–facet contacts
/// `own_facet[b]..own_facet[b + 1]` (the list is sorted by kind and end 1,
/// so these are ranges). Summing in that order is the order of a serial
/// pass over the contacts, so the sums have the same bits for any thread
/// count.
#[derive(Clone, Debug, Default)]
pub struct ByBody {
    /// Start of each ball's end-2 entries (one more than the balls).
    pub start: Vec<u32>,
    /// End-2 entries: contact indices.
    pub idx: Vec<u32>,
    /// Start of each ball's ball–ball contacts as end 1.
    pub own: Vec<u32>,
    /// Start of each ball's ball–facet contacts.
    pub own_facet: Vec<u32>,
    /// Fill positions while building.
    pub next: Vec<u32>,
}

/// The whole mechanical model.
#[derive(Clone, Debug)]
pub struct World {
    setup: Setup,
    bodies: Bodies,
    contacts: Contacts,
    clock: Clock,
    models: Models,
    records: Records,
    search: detect::Search,
    run: RunState,
    scratch: Scratch,
}

impl Clone for RunState {
    /// A copy of a world starts without a running cycle command.
    fn clone(&self) -> Self {
        RunState {
            warnings: self.warnings.clone(),
            warned_models: self.warned_models.clone(),
            warnings_shown: self.warnings_shown,
            ..RunState::default()
        }
    }
}

impl Default for World {
    fn default() -> Self {
        World::from_parts(
            Setup::default(),
            Bodies::default(),
            Contacts::default(),
            Clock::default(),
            Models::default(),
            Records::default(),
            detect::Search::default(),
        )
    }
}

impl World {
    /// A fresh, empty model (`model new`).
    pub fn new() -> World {
        World::default()
    }

    /// A world from its saved parts (a restored save); run state and
    /// buffers start empty.
    pub fn from_parts(
        setup: Setup,
        bodies: Bodies,
        contacts: Contacts,
        clock: Clock,
        models: Models,
        records: Records,
        search: detect::Search,
    ) -> World {
        let mut w = World {
            setup,
            bodies,
            contacts,
            clock,
            models,
            records,
            search,
            run: RunState::default(),
            scratch: Scratch::default(),
        };
        w.bodies.balls.rebuild_index();
        let n = w.bodies.balls.len();
        w.bodies.clumps.rebuild_owner(n);
        // Saves before these columns were optional hold factors of 1 and
        // loads of +0 for every ball: none kept, the same values.
        let b = &mut w.bodies.balls;
        if b.scales()
            .is_some_and(|(m, i)| m.iter().chain(i).all(|&f| f == 1.0))
        {
            b.clear_scales();
        }
        if b.applied().is_some_and(|(f, m)| {
            f.iter().all(|v| v.x.to_bits() == 0 && v.y.to_bits() == 0)
                && m.iter().all(|v| v.to_bits() == 0)
        }) {
            b.clear_applied();
        }
        w
    }

    /// An empty model that keeps the loaded plugins of `old` (`model new`:
    /// plugins stay loaded for the session, as in PFC).
    pub fn new_keeping_plugins(old: &World) -> World {
        let mut w = World::default();
        w.models.registry = old.models.registry.keeping_loaded();
        w.models.plugins = old.models.plugins.clone();
        w
    }

    // ----- reading -----

    /// What the user set up.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }
    /// The title.
    pub fn title(&self) -> &str {
        &self.setup.title
    }
    /// The domain, if set.
    pub fn domain(&self) -> Option<&Domain> {
        self.setup.domain.as_ref()
    }
    /// Gravity.
    pub fn gravity(&self) -> crate::math::Vec2 {
        self.setup.gravity
    }
    /// The contact model assignment table.
    pub fn cmat(&self) -> &Cmat {
        &self.setup.cmat
    }
    /// Timestep settings.
    pub fn timestep_settings(&self) -> &TimestepSettings {
        &self.setup.timestep
    }
    /// Callback registrations.
    pub fn callbacks(&self) -> &[Callback] {
        &self.setup.callbacks
    }
    /// Whether energies are tracked (`model energy on`).
    pub fn energy_on(&self) -> bool {
        self.setup.energy_on
    }
    /// Whether contacts are created and deleted while cycling.
    pub fn large_strain(&self) -> bool {
        self.setup.large_strain
    }
    /// The random generator (`model random`, `ball generate`).
    pub fn rng(&self) -> &rand_xoshiro::Xoshiro256PlusPlus {
        &self.setup.rng
    }
    /// The random generator, to draw from (FISH `math.random.uniform`); it
    /// is part of the saved state, so draws continue across a restore.
    pub fn rng_mut(&mut self) -> &mut rand_xoshiro::Xoshiro256PlusPlus {
        &mut self.setup.rng
    }
    /// Balls and walls.
    pub fn bodies(&self) -> &Bodies {
        &self.bodies
    }
    /// The balls.
    pub fn balls(&self) -> &Balls {
        &self.bodies.balls
    }
    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.bodies.walls
    }
    /// The contacts and their slot rows.
    pub fn contacts(&self) -> &Contacts {
        &self.contacts
    }
    /// Time, step, timestep, ratios and energies.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }
    /// The timestep: in the fixed and density-scaled modes the one the
    /// next cycle takes (the setting times the process's
    /// [`cycle::timestep::timestep_factor`]), so a script counting the
    /// cycles of a duration before it cycles gets them right; in the
    /// automatic mode the last one taken (0 before the first cycle).
    pub fn dt(&self) -> f64 {
        match self.setup.timestep.mode {
            TimestepMode::Fix(d) | TimestepMode::Scale(d) => d * cycle::timestep::timestep_factor(),
            TimestepMode::Automatic => self.clock.dt,
        }
    }
    /// Mechanical time.
    pub fn time(&self) -> f64 {
        self.clock.time
    }
    /// Cycles taken.
    pub fn step(&self) -> u64 {
        self.clock.step
    }
    /// Mechanical ratios of the forces of the last cycle: kept by the
    /// force stage while a solve limit needs them, else computed now from
    /// the contact forces (the cycle does not compute what nothing reads).
    pub fn ratios(&self) -> Ratios {
        if self.clock.ratios_current {
            self.clock.ratios
        } else {
            let mut f_abs = Vec::new();
            self.contact_force_magnitudes(&mut f_abs);
            self.ratios_from(&f_abs)
        }
    }
    /// Energy partitions (updated while `model energy` is on).
    pub fn energy(&self) -> &Energies {
        &self.clock.energy
    }
    /// The contact models.
    pub fn registry(&self) -> &Registry {
        &self.models.registry
    }
    /// The plugins loaded.
    pub fn plugins(&self) -> &[PluginInfo] {
        &self.models.plugins
    }
    /// Measurement circles and histories.
    pub fn records(&self) -> &Records {
        &self.records
    }
    /// Measurement circles.
    pub fn measures(&self) -> &[Measure] {
        &self.records.measures
    }
    /// Histories.
    pub fn histories(&self) -> &Histories {
        &self.records.histories
    }
    /// Spatial-search state.
    pub fn search_state(&self) -> &detect::Search {
        &self.search
    }
    /// Warnings raised while cycling, oldest first.
    pub fn warnings(&self) -> &[String] {
        &self.run.warnings
    }
    /// Warnings not yet taken by [`World::take_new_warnings`].
    pub fn take_new_warnings(&mut self) -> Vec<String> {
        let new = self.run.warnings[self.run.warnings_shown..].to_vec();
        self.run.warnings_shown = self.run.warnings.len();
        new
    }
    /// A `model cycle`/`model solve` is running.
    pub fn is_cycling(&self) -> bool {
        self.run.cycling
    }
    /// Strength may fail (false during the elastic stage of `solve elastic`).
    pub fn can_fail(&self) -> bool {
        self.run.can_fail
    }
    /// Stiffness and force sums of the last force stage.
    pub fn sums(&self) -> &Sums {
        &self.scratch.sums
    }

    /// Registers the models of a loaded plugin and records the plugin.
    pub fn add_plugin(
        &mut self,
        info: PluginInfo,
        models: Vec<crate::contact_models::plugin::PluginModel>,
    ) {
        for m in models {
            self.models.registry.add_plugin(m);
        }
        self.models.plugins.push(info);
    }

    // ----- geometry of contacts -----

    /// Geometry of the ends of a contact (curvature radii; 0 for a facet).
    pub fn end_geometry(&self, kind: ContactKind, e1: usize, e2: usize, gap: f64) -> EndGeometry {
        let r = &self.bodies.balls.radius;
        match kind {
            ContactKind::BallBall => EndGeometry {
                r1: r[e1],
                r2: r[e2],
                gap,
            },
            ContactKind::BallFacet => EndGeometry {
                r1: r[e1],
                r2: 0.0,
                gap,
            },
        }
    }

    /// Creates a contact record (not yet in the list) for a pair.
    pub(crate) fn new_contact(&mut self, kind: ContactKind, e1: usize, e2: usize) -> Contact {
        let id = self.contacts.next_id + 1;
        self.contacts.next_id = id;
        Contact::new(id, kind, e1, e2)
    }

    /// A hash of the full mechanical state (positions, velocities, spins,
    /// contact forces and rows), for bit-identity tests.
    pub fn state_hash(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let b = &self.bodies.balls;
        for i in 0..b.len() {
            b.id[i].hash(&mut h);
            b.pos[i].x.to_bits().hash(&mut h);
            b.pos[i].y.to_bits().hash(&mut h);
            b.vel[i].x.to_bits().hash(&mut h);
            b.vel[i].y.to_bits().hash(&mut h);
            b.spin[i].to_bits().hash(&mut h);
        }
        for w in &self.bodies.walls {
            for v in &w.vertices {
                v.x.to_bits().hash(&mut h);
                v.y.to_bits().hash(&mut h);
            }
        }
        for (i, c) in self.contacts.list.iter().enumerate() {
            // Facet 0 is left out so that states of one-facet walls hash
            // as before contacts were kept per facet.
            let (kind, e1, e2, facet) = c.key();
            (kind, e1, e2).hash(&mut h);
            if facet != 0 {
                facet.hash(&mut h);
            }
            let f = c.force();
            f.x.to_bits().hash(&mut h);
            f.y.to_bits().hash(&mut h);
            for v in self.contacts.row(i) {
                v.to_bits().hash(&mut h);
            }
        }
        self.clock.time.to_bits().hash(&mut h);
        self.clock.dt.to_bits().hash(&mut h);
        h.finish()
    }
}
