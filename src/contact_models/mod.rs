//! Contact models: the [`ContactModel`] trait, the table of built-in models and
//! the per-contact slot layout.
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
//! # Adding a model
//! 1. Write a type implementing [`ContactModel`] in its own file: a `PROPS`
//!    table ([`PropDef`]) whose offsets index the slot row, the law in
//!    [`ContactModel::force_displacement`] with the formula and its source
//!    in the doc comment.
//! 2. Add a variant to [`Model`] and one row to [`BUILTINS`] (name, aliases,
//!    constructor). Nothing else in the host needs to change.
//!
//! Plugin models enter through [`Model::Plugin`] (see [`crate::plugin`]).

pub mod burgers;
pub use rpfc_burgers::chain;
pub mod hertz;
pub mod linear;
pub mod null;
pub mod rrlinear;

use crate::math::Vec2;
use std::sync::Arc;

/// What kind of value a property holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PropKind {
    /// A real number (one slot).
    Real,
    /// An integer stored in one slot.
    Integer,
    /// A boolean stored as 0/1 in one slot.
    Boolean,
    /// A 2D vector (two slots).
    Vector,
    /// A list of up to `n` reals: a count slot, then `n` value slots
    /// (`gb_knk 4.7e7 4.6e6 ...`).
    List(usize),
}

/// How an inheritable property combines the surface properties of the two ends
/// (reference §5.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InheritRule {
    /// Series stiffness k₁k₂/(k₁+k₂); the non-zero one when the other is zero.
    Series,
    /// The smaller value, negatives clipped to zero (friction).
    Min,
    /// Hertz's G and ν, combined as a pair from both ends' `hz_shear` and
    /// `hz_poiss` ([`hertz_pair`]); either flag on sets both.
    HertzPair,
}

/// The Hertz pair rule (reference §5.5, PFC's hertz model \[C6\]): from the
/// ends' shear moduli G₁, G₂ and Poisson's ratios ν₁, ν₂,
/// E* = 1/[(1−ν₁)/(2G₁) + (1−ν₂)/(2G₂)], G* = 1/[(2−ν₁)/G₁ + (2−ν₂)/G₂],
/// ν = (4G*−E*)/(2G*−E*), G = 2G*(2−ν). Returns (G, ν); one material
/// gives (G, ν) back, one ν with two moduli gives 2G₁G₂/(G₁+G₂) and ν.
/// None when a modulus is 0 (nothing is inherited, as in PFC).
pub fn hertz_pair(g1: f64, g2: f64, nu1: f64, nu2: f64) -> Option<(f64, f64)> {
    if g1 * g2 == 0.0 {
        return None;
    }
    let es = 1.0 / ((1.0 - nu1) / (2.0 * g1) + (1.0 - nu2) / (2.0 * g2));
    let gs = 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
    let nu = (4.0 * gs - es) / (2.0 * gs - es);
    Some((2.0 * gs * (2.0 - nu), nu))
}

/// Where a property lives in the slot row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PropDef {
    /// Property name as typed by the user (matched exactly, case-insensitive).
    pub name: &'static str,
    /// Another accepted spelling ("" = none), e.g. `bur_fric` for `fric`.
    pub alias: &'static str,
    /// Value kind.
    pub kind: PropKind,
    /// Default value (both components for vectors).
    pub default: f64,
    /// Read-only properties report state and cannot be set.
    pub read_only: bool,
    /// Inheritance rule if the property is inheritable.
    pub inherit: Option<InheritRule>,
    /// First slot of the value.
    pub offset: usize,
    /// Smallest value accepted when set (None: any finite value).
    pub min: Option<f64>,
    /// Largest value accepted when set.
    pub max: Option<f64>,
    /// Short description for `help`.
    pub help: &'static str,
}

impl PropDef {
    /// A settable, non-inheritable property with default 0 and no range;
    /// the model tables adjust the rest with struct update syntax.
    pub const fn new(
        name: &'static str,
        kind: PropKind,
        offset: usize,
        help: &'static str,
    ) -> PropDef {
        PropDef {
            name,
            alias: "",
            kind,
            default: 0.0,
            read_only: false,
            inherit: None,
            offset,
            min: None,
            max: None,
            help,
        }
    }
    /// Number of slots the value occupies.
    pub fn width(&self) -> usize {
        match self.kind {
            PropKind::Vector => 2,
            PropKind::List(n) => 1 + n,
            _ => 1,
        }
    }
}

/// A property value as commands and scripts see it.
#[derive(Clone, Debug, PartialEq)]
pub enum PropValue {
    /// Real number.
    Real(f64),
    /// Integer.
    Int(i64),
    /// Boolean.
    Bool(bool),
    /// Vector.
    Vec(Vec2),
    /// List of reals.
    List(Vec<f64>),
}

impl PropValue {
    /// The value as a real number, when it is scalar.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            PropValue::Real(v) => Some(v),
            PropValue::Int(i) => Some(i as f64),
            PropValue::Bool(b) => Some(if b { 1.0 } else { 0.0 }),
            PropValue::Vec(_) => None,
            PropValue::List(ref v) if v.len() == 1 => Some(v[0]),
            PropValue::List(_) => None,
        }
    }
}

impl std::fmt::Display for PropValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PropValue::Real(v) => write!(f, "{v}"),
            PropValue::Int(v) => write!(f, "{v}"),
            PropValue::Bool(v) => write!(f, "{v}"),
            PropValue::Vec(v) => write!(f, "({}, {})", v.x, v.y),
            PropValue::List(v) => {
                let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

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

/// Event bits a law may raise in [`FdOutput::events`].
pub mod event {
    /// Sliding started (PFC `slip_change` with flag 0).
    pub const SLIP_START: u8 = 1;
    /// Sliding stopped (PFC `slip_change` with flag 1).
    pub const SLIP_END: u8 = 2;
    /// The law has advice for the user at this timestep (the host then asks
    /// [`super::ContactModel::warning`] once per model).
    pub const WARN: u8 = 0x40;
}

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
    pub events: u8,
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
    /// Event names this model raises.
    fn events(&self) -> &'static [&'static str] {
        &[]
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

/// Property index by name or alias (case-insensitive, exact).
pub fn find_prop(props: &[PropDef], name: &str) -> Option<usize> {
    props.iter().position(|p| {
        p.name.eq_ignore_ascii_case(name)
            || (!p.alias.is_empty() && p.alias.eq_ignore_ascii_case(name))
    })
}

/// Default property setter: kind check, range check, store.
pub fn set_prop_generic(
    props: &[PropDef],
    s: &mut [f64],
    idx: usize,
    v: &PropValue,
) -> Result<(), String> {
    let p = &props[idx];
    if p.read_only {
        return Err(format!("property {} is read-only", p.name));
    }
    match (p.kind, v) {
        (PropKind::Vector, PropValue::Vec(w)) => {
            if !w.is_finite() {
                return Err(format!("property {} must be finite", p.name));
            }
            s[p.offset] = w.x;
            s[p.offset + 1] = w.y;
            Ok(())
        }
        (PropKind::Vector, _) => Err(format!("property {} expects a vector (x,y)", p.name)),
        (PropKind::List(max), v) => {
            let vals: Vec<f64> = match v {
                PropValue::List(l) => l.clone(),
                PropValue::Vec(_) => {
                    return Err(format!("property {} expects a list of numbers", p.name))
                }
                other => vec![other.as_f64().unwrap_or(f64::NAN)],
            };
            if vals.len() > max {
                return Err(format!(
                    "property {} takes at most {max} values, got {}",
                    p.name,
                    vals.len()
                ));
            }
            for (i, &x) in vals.iter().enumerate() {
                if !x.is_finite() {
                    return Err(format!(
                        "property {} value {} must be a finite number",
                        p.name,
                        i + 1
                    ));
                }
                if let Some(m) = p.min {
                    if x < m {
                        return Err(format!(
                            "property {} values must be >= {m}, got {x} (value {})",
                            p.name,
                            i + 1
                        ));
                    }
                }
                if let Some(m) = p.max {
                    if x > m {
                        return Err(format!(
                            "property {} values must be <= {m}, got {x} (value {})",
                            p.name,
                            i + 1
                        ));
                    }
                }
            }
            s[p.offset] = vals.len() as f64;
            for k in 0..max {
                s[p.offset + 1 + k] = vals.get(k).copied().unwrap_or(0.0);
            }
            Ok(())
        }
        (_, PropValue::Vec(_)) => Err(format!("property {} expects a number", p.name)),
        (_, PropValue::List(l)) if l.len() != 1 => Err(format!(
            "property {} expects one number, got a list of {}",
            p.name,
            l.len()
        )),
        (kind, v) => {
            let x = v.as_f64().unwrap_or(f64::NAN);
            if !x.is_finite() {
                return Err(format!("property {} must be a finite number", p.name));
            }
            if kind == PropKind::Integer && x.fract() != 0.0 {
                return Err(format!("property {} expects an integer, got {x}", p.name));
            }
            if kind == PropKind::Boolean && x != 0.0 && x != 1.0 {
                return Err(format!(
                    "property {} expects true/false (0/1), got {x}",
                    p.name
                ));
            }
            if let (PropKind::Integer, Some(lo), Some(hi)) = (kind, p.min, p.max) {
                if x < lo || x > hi {
                    return Err(format!(
                        "property {} must be an integer from {lo} to {hi} ({}), got {x}",
                        p.name, p.help
                    ));
                }
            }
            if let Some(m) = p.min {
                if x < m {
                    return Err(format!("property {} must be >= {m}, got {x}", p.name));
                }
            }
            if let Some(m) = p.max {
                if x > m {
                    return Err(format!("property {} must be <= {m}, got {x}", p.name));
                }
            }
            s[p.offset] = x;
            Ok(())
        }
    }
}

/// Default property getter.
pub fn get_prop_generic(props: &[PropDef], s: &[f64], idx: usize) -> PropValue {
    let p = &props[idx];
    match p.kind {
        PropKind::Real => PropValue::Real(s[p.offset]),
        PropKind::Integer => PropValue::Int(s[p.offset] as i64),
        PropKind::Boolean => PropValue::Bool(s[p.offset] != 0.0),
        PropKind::Vector => PropValue::Vec(Vec2::new(s[p.offset], s[p.offset + 1])),
        PropKind::List(max) => {
            let n = (s[p.offset].max(0.0) as usize).min(max);
            PropValue::List(s[p.offset + 1..p.offset + 1 + n].to_vec())
        }
    }
}

/// A contact model known to the program: built-ins are enum variants so the
/// force loop dispatches statically; plugins are trait objects.
#[derive(Clone)]
pub enum Model {
    /// `null`: no interaction.
    Null(null::Null),
    /// `linear`: PFC's linear model.
    Linear(linear::Linear),
    /// `burger` and `gburgers`: viscoelastic chains.
    Burgers(burgers::Burgers),
    /// `hertz`: PFC's Hertz–Mindlin model.
    Hertz(hertz::Hertz),
    /// `rrlinear`: the linear model with rolling resistance.
    RrLinear(rrlinear::RrLinear),
    /// A model of a loaded plugin library (batched through the C ABI).
    Plugin(Arc<crate::plugin::PluginModel>),
    /// Any other model implemented in Rust (tests, embedding programs).
    Dyn(Arc<dyn ContactModel>),
}

impl Model {
    /// The model as a trait object (for the cold paths).
    #[inline]
    pub fn get(&self) -> &dyn ContactModel {
        match self {
            Model::Null(m) => m,
            Model::Linear(m) => m,
            Model::Burgers(m) => m,
            Model::Hertz(m) => m,
            Model::RrLinear(m) => m,
            Model::Plugin(m) => m.as_ref(),
            Model::Dyn(m) => m.as_ref(),
        }
    }
    /// The law, dispatched statically for built-ins.
    #[inline]
    pub fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
        match self {
            Model::Null(m) => m.force_displacement(s, inp, out),
            Model::Linear(m) => m.force_displacement(s, inp, out),
            Model::Burgers(m) => m.force_displacement(s, inp, out),
            Model::Hertz(m) => m.force_displacement(s, inp, out),
            Model::RrLinear(m) => m.force_displacement(s, inp, out),
            Model::Plugin(m) => m.force_displacement(s, inp, out),
            Model::Dyn(m) => m.force_displacement(s, inp, out),
        }
    }
    /// Activity test, dispatched statically for built-ins.
    #[inline]
    pub fn is_active(&self, s: &[f64], gap: f64) -> bool {
        match self {
            Model::Null(m) => m.is_active(s, gap),
            Model::Linear(m) => m.is_active(s, gap),
            Model::Burgers(m) => m.is_active(s, gap),
            Model::Hertz(m) => m.is_active(s, gap),
            Model::RrLinear(m) => m.is_active(s, gap),
            Model::Plugin(m) => m.is_active(s, gap),
            Model::Dyn(m) => m.is_active(s, gap),
        }
    }
    /// Effective stiffness, dispatched statically for built-ins.
    #[inline]
    pub fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
        match self {
            Model::Null(m) => m.stiffness(s, dt),
            Model::Linear(m) => m.stiffness(s, dt),
            Model::Burgers(m) => m.stiffness(s, dt),
            Model::Hertz(m) => m.stiffness(s, dt),
            Model::RrLinear(m) => m.stiffness(s, dt),
            Model::Plugin(m) => m.stiffness(s, dt),
            Model::Dyn(m) => m.stiffness(s, dt),
        }
    }
}

/// One row of the built-in table: canonical name, aliases, constructor.
pub struct Builtin {
    /// Canonical name.
    pub name: &'static str,
    /// Other accepted spellings.
    pub aliases: &'static [&'static str],
    /// Constructor.
    pub make: fn() -> Model,
}

/// The built-in contact models, in registry order (index = model id).
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "null",
        aliases: &[],
        make: || Model::Null(null::Null),
    },
    Builtin {
        name: "linear",
        aliases: &[],
        make: || Model::Linear(linear::Linear),
    },
    Builtin {
        name: "burger",
        aliases: &["burgers"],
        make: || Model::Burgers(burgers::Burgers::burger()),
    },
    Builtin {
        name: "gburgers",
        aliases: &[],
        make: || Model::Burgers(burgers::Burgers::gburgers()),
    },
    Builtin {
        name: "hertz",
        aliases: &[],
        make: || Model::Hertz(hertz::Hertz),
    },
    Builtin {
        name: "rrlinear",
        aliases: &[],
        make: || Model::RrLinear(rrlinear::RrLinear),
    },
];

/// The models known to a world: built-ins first, then any loaded plugins.
#[derive(Clone)]
pub struct Registry {
    models: Vec<Model>,
    aliases: Vec<(&'static str, usize)>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Default for Registry {
    fn default() -> Self {
        let mut r = Registry {
            models: Vec::new(),
            aliases: Vec::new(),
        };
        for b in BUILTINS {
            let i = r.models.len();
            r.models.push((b.make)());
            for a in b.aliases {
                r.aliases.push((a, i));
            }
        }
        r
    }
}

impl Registry {
    /// Model id by name or alias (case-insensitive; names are never prefix-matched).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.models
            .iter()
            .position(|m| m.get().name().eq_ignore_ascii_case(name))
            .or_else(|| {
                self.aliases
                    .iter()
                    .find(|(a, _)| a.eq_ignore_ascii_case(name))
                    .map(|&(_, i)| i)
            })
    }
    /// The model with this id.
    #[inline]
    pub fn get(&self, id: usize) -> &Model {
        &self.models[id]
    }
    /// All model names.
    pub fn names(&self) -> Vec<&'static str> {
        self.models.iter().map(|m| m.get().name()).collect()
    }
    /// Number of models.
    pub fn len(&self) -> usize {
        self.models.len()
    }
    /// True when no model is registered (never, in practice).
    pub fn is_empty(&self) -> bool {
        self.models.is_empty()
    }
    /// The id of the `null` model.
    pub const NULL: usize = 0;
    /// Adds a model (a plugin's); returns its id. The caller has checked
    /// that the name is new.
    pub fn add(&mut self, m: Model) -> usize {
        self.models.push(m);
        self.models.len() - 1
    }
    /// Whether any plugin model is registered.
    pub fn has_plugins(&self) -> bool {
        self.models.iter().any(|m| matches!(m, Model::Plugin(_)))
    }
}

/// Combines two surface values by an inheritance rule (reference §5.5).
pub fn inherit_combine(rule: InheritRule, a: f64, b: f64) -> f64 {
    match rule {
        InheritRule::Series => {
            if a != 0.0 && b != 0.0 {
                a * b / (a + b)
            } else if a != 0.0 {
                a
            } else {
                b
            }
        }
        InheritRule::Min => a.max(0.0).min(b.max(0.0)),
        // Combined as a pair by `World::inherit_row`; one value on its own
        // (unused) is the minimum.
        InheritRule::HertzPair => a.min(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn series_and_min() {
        assert_eq!(inherit_combine(InheritRule::Series, 2.0, 2.0), 1.0);
        assert_eq!(inherit_combine(InheritRule::Series, 0.0, 3.0), 3.0);
        assert_eq!(inherit_combine(InheritRule::Min, 0.3, -1.0), 0.0);
        assert_eq!(inherit_combine(InheritRule::Min, 0.3, 0.5), 0.3);
        // The Hertz pair: one material is itself; one ν with two moduli
        // gives the harmonic mean of the moduli and keeps ν.
        let (g, nu) = hertz_pair(3e10, 3e10, 0.25, 0.25).unwrap();
        assert!((g / 3e10 - 1.0).abs() < 1e-15 && (nu - 0.25).abs() < 1e-15);
        let (g, nu) = hertz_pair(1e9, 3e9, 0.3, 0.3).unwrap();
        assert!((g / 1.5e9 - 1.0).abs() < 1e-14 && (nu - 0.3).abs() < 1e-14);
        assert_eq!(hertz_pair(0.0, 3e9, 0.3, 0.3), None);
    }
    #[test]
    fn registry_finds_builtins() {
        let r = Registry::default();
        assert_eq!(r.find("LINEAR"), Some(1));
        assert_eq!(r.find("lin"), None);
    }
}
