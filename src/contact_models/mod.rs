//! Contact models: the [`ContactModel`] trait, what the host and a law
//! exchange each step, property tables ([`props`]), the table of built-in
//! models and the registry ([`registry`]), and plugin models loaded at run
//! time ([`plugin`]).
//!
//! # Storage decision (DESIGN §6)
//! Every contact owns a row of f64 *slots* in a host-owned array
//! ([`crate::model::contact::Contacts`]): first the model's properties, then its
//! state. A model instance (the object implementing [`ContactModel`]) holds no
//! per-contact data at all — it is the "species" of MercuryDPM: the property
//! table, the law and the defaults. So a property can differ per contact
//! (`contact property kn 1e7 range ...`, inheritance from the two ends) with no
//! per-contact allocation, save/restore is a copy of the row, and the force
//! phase can run in parallel over rows.
//!
//! # One contract
//! Everything the host asks of a model is a method of [`ContactModel`]:
//! the law, stiffness for the timestep, activity, properties and methods,
//! inheritance, energies, named force parts, events, warnings, and the
//! capabilities plugins brought (a timestep limit, calls that may fail, a
//! batched law). Built-ins and plugins answer the same calls, so the rest
//! of the program never asks which kind a model is.
//!
//! # Adding a model
//! 1. Write a type implementing [`ContactModel`] in its own file: a `PROPS`
//!    table ([`PropDef`]) whose offsets index the slot row, the law in
//!    [`ContactModel::force_displacement`] with the formula and its source
//!    in the doc comment, and, if its properties combine in a way of their
//!    own, [`ContactModel::inherit`].
//! 2. Add one row to the table in [`registry`] (variant, type, names,
//!    constructor). Nothing else in the host changes; a unit test checks
//!    that its property table fits its row.
//!
//! Plugin models enter through [`plugin`]; the kernels the `burger` models
//! share with the `burgerfcap` plugin are the crate `rpfc-burgers`.

pub mod bond;
pub mod burgers;
pub mod cbond;
pub mod hertz;
pub mod hooke;
pub mod linear;
pub mod null;
pub mod pbond;
pub mod plugin;
pub mod props;
pub mod registry;
pub mod rrlinear;

pub use props::{
    check_table, find_prop, get_prop_generic, inherit_combine, set_prop_generic, EndProps,
    InheritRule, PropDef, PropKind, PropValue,
};
pub use registry::{Builtin, Model, ModelVisitor, Registry, BUILTINS};

/// A method a model offers (`contact method deformability emod 1e9 kratio 1`).
#[derive(Clone, Copy, Debug)]
pub struct MethodDef {
    /// Method name.
    pub name: &'static str,
    /// Argument keywords, in order.
    pub args: &'static [&'static str],
    /// Short description for `help`.
    pub help: &'static str,
}

/// The geometry a method or the law may need about the two ends.
#[derive(Clone, Copy, Debug, Default)]
pub struct EndGeometry {
    /// Radius of curvature of end 1 (0 = flat, e.g. a facet).
    pub r1: f64,
    /// Radius of curvature of end 2 (0 = flat).
    pub r2: f64,
    /// The contact's gap (positive when apart) where a contact is at hand:
    /// `bond gap g` selects by it; 0 in a CMAT listing.
    pub gap: f64,
}

/// What the host hands to the force–displacement law each step
/// (reference §6.0, §10.4).
#[derive(Clone, Copy, Debug, Default)]
pub struct FdInput {
    /// Current gap (positive when the surfaces are apart).
    pub gap: f64,
    /// Relative normal displacement increment of the step (positive = opening).
    pub dn: f64,
    /// Relative shear displacement increment (end 2 relative to end 1, along s).
    pub ds: f64,
    /// Relative rotation increment (end 2 minus end 1).
    pub dtheta: f64,
    /// Timestep.
    pub dt: f64,
    /// Unit normal from end 1 to end 2, global axes (for laws whose state
    /// turns with the contact, such as `hooke`'s shear history).
    pub normal: crate::math::Vec2,
    /// Curvature radii of the ends.
    pub geom: EndGeometry,
    /// Effective inertial mass m₁m₂/(m₁+m₂) (m₁ for a ball–facet contact).
    pub m_eff: f64,
    /// The contact became active this step.
    pub activated: bool,
    /// Strength may fail (false during the elastic stage of `solve elastic`).
    pub can_fail: bool,
    /// Energies are tracked (`model energy on`).
    pub track_energy: bool,
}

/// Event bits of [`FdOutput::events`] and of a contact's events: the plugin
/// ABI's one set, for built-in laws and plugins alike.
pub use rpfc_plugin::event;

/// What the law returns: the force on end 2 in the local frame (normal
/// component positive in compression), an extra moment, events.
#[derive(Clone, Copy, Debug, Default)]
pub struct FdOutput {
    /// Normal force, positive in compression.
    pub fn_: f64,
    /// Shear force on end 2 along the shear direction.
    pub fs: f64,
    /// Extra moment on end 2 (end 1 receives the opposite).
    pub moment: f64,
    /// Event bits ([`event`]).
    pub events: u32,
}

/// What [`ContactModel::force_part`] may read besides the row: the
/// contact's force as the law left it and its normal.
#[derive(Clone, Copy, Debug, Default)]
pub struct PartInput {
    /// Normal force, positive in compression.
    pub fn_: f64,
    /// Shear force.
    pub fs: f64,
    /// Extra moment on end 2.
    pub moment: f64,
    /// Unit normal from end 1 to end 2.
    pub normal: crate::math::Vec2,
}

/// The state of a viscoelastic chain in each direction (normal, shear):
/// a Maxwell member (spring and dashpot) in series with Kelvin elements,
/// all carrying the chain force. Dissipation per member follows from two
/// states: the Kelvin dashpots' is ½(f₀+f₁)(U₁−U₀) − (E₁−E₀) over the
/// Kelvin displacements U = Σuᵢ and energies E = Σ½Kᵢuᵢ², and the Maxwell
/// dashpot's is the rest of the model's `edashpot`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Series {
    /// Chain force per direction (positive in compression for the normal).
    pub force: [f64; 2],
    /// Energy stored in the springs that act in series with the force
    /// (Maxwell spring and plain springs), f²J/2, both directions.
    pub spring_energy: f64,
    /// Energy stored in the Kelvin springs, Σ½Kᵢuᵢ², both directions.
    pub kelvin_energy: f64,
    /// Sum of the Kelvin displacements per direction, Σuᵢ.
    pub kelvin_stretch: [f64; 2],
}

/// Effective stiffnesses a model reports for the automatic timestep (§8.1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stiffness {
    /// Translational normal stiffness.
    pub kn: f64,
    /// Translational shear stiffness.
    pub ks: f64,
    /// Rotational stiffness (rolling resistance), if any.
    pub kr: f64,
}

/// One contact's input to a batched law: the plugin ABI's record (its slot
/// row, geometry, increments, flags).
pub use rpfc_plugin::FdIn as BatchIn;
/// One contact's output of a batched law.
pub use rpfc_plugin::FdOut as BatchOut;

/// A failed call of a batched law.
#[derive(Clone, Debug)]
pub struct BatchError {
    /// Index of the failing contact in the batch.
    pub index: usize,
    /// What happened.
    pub message: String,
}

/// A law that runs on batches of contacts of one model ([`ContactModel::batch_law`]).
pub trait BatchLaw: Sync {
    /// Runs the law on `ins`, writing `outs` (same length); a failure names
    /// the first failing contact by its index in the batch.
    fn forces(&self, ins: &[BatchIn], outs: &mut [BatchOut]) -> Result<(), BatchError>;
}

/// A contact model: property table, law, stiffness, energies.
///
/// All per-contact data lives in the slot row `s` the host passes in; the
/// model object itself is shared by all contacts (and threads).
pub trait ContactModel: Send + Sync {
    /// Command keyword (`linear`).
    fn name(&self) -> &'static str;
    /// Property table; offsets index the slot row.
    fn props(&self) -> &'static [PropDef];
    /// Total slot count of a row (properties then state).
    fn slots(&self) -> usize;
    /// Methods offered.
    fn methods(&self) -> &'static [MethodDef] {
        &[]
    }
    /// Energy names (`estrain`, `eslip`, `edashpot`).
    fn energies(&self) -> &'static [&'static str] {
        &[]
    }
    /// Event names this model raises (`contact_activated`, `slip_change`,
    /// and its own).
    fn events(&self) -> &'static [&'static str] {
        &[]
    }
    /// The model's own events: bit [`event::CUSTOM0`]` << k` of
    /// [`FdOutput::events`] raises `custom_events()[k]`.
    fn custom_events(&self) -> &'static [&'static str] {
        &[]
    }
    /// The values custom event `k` passes after the contact, read from the
    /// row the step that raised it left (`bond_break`: mode, strength,
    /// energy, forces at failure).
    fn event_values(&self, _s: &[f64], _k: usize) -> Vec<f64> {
        Vec::new()
    }
    /// Names of the parallel parts the contact force is the sum of (linear:
    /// elastic and dashpot; burgerfcap: a Burgers force and a capillary
    /// force), for [`ContactModel::force_part`] and the force budget
    /// ([`crate::model::budget`]). Empty: the budget reports the total.
    fn force_parts(&self) -> &'static [&'static str] {
        &[]
    }
    /// Part `idx` of [`ContactModel::force_parts`] of an active contact's
    /// row after its law ran, as [normal, shear, moment] in the contact's
    /// frame; the parts add up, as vectors, to the contact's force `c`.
    /// None when the model has no such part or could not give it.
    fn force_part(&self, _s: &[f64], _c: &PartInput, _idx: usize) -> Option<[f64; 3]> {
        None
    }
    /// The state of the elements in series that each carry the whole
    /// force (Burgers: the Maxwell and Kelvin members), for the energy
    /// budget; None for a model without such elements.
    fn series(&self, _s: &[f64]) -> Option<Series> {
        None
    }
    /// Whether the model limits the timestep by itself
    /// ([`ContactModel::timestep_limit`]), beyond its stiffness.
    fn limits_timestep(&self) -> bool {
        false
    }
    /// The largest timestep a contact with this row allows (∞: none).
    fn timestep_limit(&self, _s: &[f64]) -> f64 {
        f64::INFINITY
    }
    /// Whether the model's calls may fail (a plugin returning an error):
    /// cycling then keeps a checkpoint to roll back to.
    fn may_fail(&self) -> bool {
        false
    }
    /// Whether the model validates each contact with its geometry
    /// ([`ContactModel::validate_contacts`]); only plugins that export
    /// `validate_contact` do.
    fn validates_contacts(&self) -> bool {
        false
    }
    /// PFC's `validate(state)`: called with each contact's geometry (the
    /// plugin ABI's input, rows included) at the start of each cycle
    /// command and after a command changed its properties; may update the
    /// rows.
    fn validate_contacts(&self, _ins: &[rpfc_plugin::FdIn]) -> Result<(), String> {
        Ok(())
    }
    /// The law on batches of contacts, for models that are cheaper to call
    /// that way (a plugin: one library call per batch).
    fn batch_law(&self) -> Option<&dyn BatchLaw> {
        None
    }
    /// How messages name the model (`model linear`; a plugin's adds the
    /// plugin and its file).
    fn origin(&self) -> String {
        format!("model {}", self.name())
    }
    /// Inheritance (reference §5.5): sets the properties whose bit is on in
    /// `mask` from the surface properties of the two ends. The default is
    /// the generic rule of each property ([`props::inherit_generic`]); a
    /// model with a rule of its own ([`InheritRule::ByModel`], e.g. Hertz's
    /// G and ν as a pair) overrides this and keeps the rule next to its law.
    fn inherit(&self, s: &mut [f64], mask: u64, ends: &dyn EndProps) -> Result<(), String> {
        props::inherit_generic(self, s, mask, ends)
    }
    /// Help text: the law and the source.
    fn help(&self) -> &'static str;
    /// Fills a fresh row with defaults.
    fn init(&self, s: &mut [f64]) {
        s.iter_mut().for_each(|v| *v = 0.0);
        for p in self.props() {
            for k in 0..p.width() {
                s[p.offset + k] = p.default;
            }
        }
    }
    /// Checks and stores a property value (the property is not read-only).
    fn set_prop(&self, s: &mut [f64], idx: usize, v: &PropValue) -> Result<(), String> {
        set_prop_generic(self.props(), s, idx, v)
    }
    /// Reads a property value.
    fn get_prop(&self, s: &[f64], idx: usize) -> PropValue {
        get_prop_generic(self.props(), s, idx)
    }
    /// Runs a method; returns a bit mask of the property indices it set
    /// (their inheritance is switched off).
    fn method(
        &self,
        _s: &mut [f64],
        idx: usize,
        _args: &[Option<f64>],
        _geom: &EndGeometry,
    ) -> Result<u64, String> {
        Err(format!("model {} has no method #{idx}", self.name()))
    }
    /// A contact with this row was just made between ends of this geometry
    /// (e.g. to store an effective radius the timestep stiffness needs
    /// before the contact is first active).
    fn created(&self, _s: &mut [f64], _geom: &EndGeometry) {}
    /// Activity distance: the contact can be active when gap ≤ this.
    fn activity_distance(&self, s: &[f64]) -> f64;
    /// The gap below which a new contact with CMAT row `s` between ends of
    /// radii `r1`, `r2` (0: a facet) may become active (a liquid bridge
    /// forms farther out than its row's activity distance says before the
    /// contact exists); not decreasing in the radii. The spatial search
    /// looks this far, with the largest radius.
    fn creation_distance(&self, s: &[f64], _r1: f64, _r2: f64) -> f64 {
        self.activity_distance(s)
    }
    /// Whether the contact must outlive the spatial search even when its
    /// ends are beyond the proximity distance (a bond holds them together);
    /// the search deletes it otherwise.
    fn persists(&self, _s: &[f64]) -> bool {
        false
    }
    /// Whether the contact is active at this gap.
    fn is_active(&self, s: &[f64], gap: f64) -> bool {
        gap <= self.activity_distance(s)
    }
    /// The force–displacement law for one active contact.
    fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput);
    /// Called when the contact becomes inactive: forces and internal state reset.
    fn deactivate(&self, s: &mut [f64]);
    /// Effective stiffness for the timestep `dt` about to be used (rate
    /// dependent for viscous models; `dt` is never zero).
    fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness;
    /// Viscous coefficients (normal, shear; N·s/m) of the contact's
    /// dashpots for an effective mass `m_eff`: the force a unit relative
    /// velocity adds at once, within the step. The wall servo adds them,
    /// over Δt, to the stiffness it divides its gain by: a servo that sets
    /// a wall's speed meets a dashpot's answer to that speed in the same
    /// step, and `c/Δt` can exceed `k` many times at the steps small bodies
    /// ask for. Default: no dashpot.
    fn damping(&self, _s: &[f64], _m_eff: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// The advice behind an [`event::WARN`] bit: a message naming the
    /// parameter set and what to change (called on the cold path, once per
    /// model and run).
    fn warning(&self, _s: &[f64], _dt: f64) -> Option<String> {
        None
    }
    /// Current value of energy `idx` ([`ContactModel::energies`]).
    fn energy(&self, _s: &[f64], _idx: usize) -> f64 {
        0.0
    }
    /// Checks a row after one command set several properties (e.g. that
    /// two lists set together have the same length); the row is not stored
    /// when this fails.
    fn validate(&self, _s: &[f64]) -> Result<(), String> {
        Ok(())
    }
    /// Checks a row before cycling starts.
    fn check(&self, _s: &[f64]) -> Result<(), String> {
        Ok(())
    }
}
