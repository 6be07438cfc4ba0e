//! The one table of built-in contact models and the registry of a world.
//!
//! `builtin_models!` below is the only place a built-in model is listed:
//! each row names the [`Model`] variant, the type, and the command names
//! with their aliases and constructors. From it come the [`Model`] enum,
//! whose built-in variants the force loop dispatches statically (no
//! virtual call per contact), and [`BUILTINS`], the name → constructor
//! table the [`Registry`] starts from (index = model id). Plugins and
//! other run-time models are trait objects behind [`Model::Plugin`] and
//! [`Model::Dyn`]; this module is the only place outside
//! [`super::plugin`] that tells them apart.
//!
//! Adding a built-in model: one row in the table (after writing its file,
//! see the module docs of [`super`]).

use super::plugin::PluginModel;
use super::{
    burgers, cbond, hertz, hooke, linear, null, pbond, rrlinear, BatchLaw, ContactModel, FdInput,
    FdOutput, Stiffness,
};
use std::sync::Arc;

/// One row of the built-in table: canonical name, aliases, constructor.
pub struct Builtin {
    /// Canonical name.
    pub name: &'static str,
    /// Other accepted spellings.
    pub aliases: &'static [&'static str],
    /// Constructor.
    pub make: fn() -> Model,
}

/// Work done with a built-in model known by its type ([`Model::visit`]).
pub trait ModelVisitor {
    /// What the work returns.
    type Out;
    /// Does the work with model `m`.
    fn visit<M: ContactModel>(self, m: &M) -> Self::Out;
}

macro_rules! builtin_models {
    ($(
        $(#[$doc:meta])*
        $variant:ident($ty:ty) { $($name:literal $([$($alias:literal),*])? => $make:expr),+ $(,)? }
    )*) => {
        /// A contact model known to the program: built-ins are enum variants
        /// so the force loop dispatches statically; plugins and other
        /// run-time models are trait objects.
        #[derive(Clone)]
        pub enum Model {
            $( $(#[$doc])* $variant($ty), )*
            /// A model of a loaded plugin library (batched through the C ABI).
            Plugin(Arc<PluginModel>),
            /// Any other model implemented in Rust (tests, embedding programs).
            Dyn(Arc<dyn ContactModel>),
        }

        impl Model {
            /// Calls `v` with the built-in model as its own type, so a loop
            /// over many contacts of one model is compiled for that model
            /// (the law inlined, its inputs in registers); None for plugins
            /// and other run-time models.
            #[inline(always)]
            pub fn visit<V: ModelVisitor>(&self, v: V) -> Option<V::Out> {
                match self {
                    $( Model::$variant(m) => Some(v.visit(m)), )*
                    Model::Plugin(_) | Model::Dyn(_) => None,
                }
            }
            /// The model as a trait object (for the cold paths).
            #[inline]
            pub fn get(&self) -> &dyn ContactModel {
                match self {
                    $( Model::$variant(m) => m, )*
                    Model::Plugin(m) => m.as_ref(),
                    Model::Dyn(m) => m.as_ref(),
                }
            }
            /// The law, dispatched statically for built-ins (always inlined:
            /// the force stage calls it per contact, and a call there costs
            /// more than the match).
            #[inline(always)]
            pub fn force_displacement(&self, s: &mut [f64], inp: &FdInput, out: &mut FdOutput) {
                match self {
                    $( Model::$variant(m) => m.force_displacement(s, inp, out), )*
                    Model::Plugin(m) => m.force_displacement(s, inp, out),
                    Model::Dyn(m) => m.force_displacement(s, inp, out),
                }
            }
            /// Activity test, dispatched statically for built-ins.
            #[inline(always)]
            pub fn is_active(&self, s: &[f64], gap: f64) -> bool {
                match self {
                    $( Model::$variant(m) => m.is_active(s, gap), )*
                    Model::Plugin(m) => m.is_active(s, gap),
                    Model::Dyn(m) => m.is_active(s, gap),
                }
            }
            /// Effective stiffness, dispatched statically for built-ins.
            #[inline(always)]
            pub fn stiffness(&self, s: &[f64], dt: f64) -> Stiffness {
                match self {
                    $( Model::$variant(m) => m.stiffness(s, dt), )*
                    Model::Plugin(m) => m.stiffness(s, dt),
                    Model::Dyn(m) => m.stiffness(s, dt),
                }
            }
            /// Dashpot coefficients, dispatched statically for built-ins.
            #[inline]
            pub fn damping(&self, s: &[f64], m_eff: f64) -> (f64, f64) {
                match self {
                    $( Model::$variant(m) => m.damping(s, m_eff), )*
                    Model::Plugin(m) => m.damping(s, m_eff),
                    Model::Dyn(m) => m.damping(s, m_eff),
                }
            }
            /// Whether the model is built in (not loaded at run time).
            #[inline]
            pub fn is_builtin(&self) -> bool {
                !matches!(self, Model::Plugin(_) | Model::Dyn(_))
            }
        }

        /// The built-in contact models, in registry order (index = model id).
        pub const BUILTINS: &[Builtin] = &[
            $( $( Builtin {
                name: $name,
                aliases: &[$($($alias),*)?],
                make: || Model::$variant($make),
            }, )+ )*
        ];
    };
}

builtin_models! {
    /// `null`: no interaction.
    Null(null::Null) { "null" => null::Null }
    /// `linear`: PFC's linear model.
    Linear(linear::Linear) { "linear" => linear::Linear }
    /// `burger` and `gburgers`: viscoelastic chains.
    Burgers(burgers::Burgers) {
        "burger" ["burgers"] => burgers::Burgers::burger(),
        "gburgers" => burgers::Burgers::gburgers(),
    }
    /// `hertz`: PFC's Hertz–Mindlin model.
    Hertz(hertz::Hertz) { "hertz" => hertz::Hertz }
    /// `rrlinear`: the linear model with rolling resistance.
    RrLinear(rrlinear::RrLinear) { "rrlinear" => rrlinear::RrLinear }
    /// `hooke`: LAMMPS's gran/hooke/history (the peer benchmark's law).
    Hooke(hooke::Hooke) { "hooke" => hooke::Hooke }
    /// `linearcbond`: the linear model with a contact bond.
    LinearCBond(cbond::LinearCBond) { "linearcbond" => cbond::LinearCBond }
    /// `linearpbond`: the linear model with a parallel bond.
    LinearPBond(pbond::LinearPBond) { "linearpbond" => pbond::LinearPBond }
}

impl Model {
    /// The model's law on batches of contacts (plugins), if it has one; the
    /// force stage then gathers contacts of this model into batches.
    #[inline]
    pub fn batch_law(&self) -> Option<&dyn BatchLaw> {
        match self {
            Model::Plugin(m) => Some(m.as_ref()),
            Model::Dyn(m) => m.batch_law(),
            _ => None,
        }
    }
    /// Whether the model's calls may fail (a plugin): cycling then keeps a
    /// checkpoint to roll back to.
    #[inline]
    pub fn may_fail(&self) -> bool {
        match self {
            Model::Plugin(_) => true,
            Model::Dyn(m) => m.may_fail(),
            _ => false,
        }
    }
    /// Whether the model reports a timestep limit of its own.
    #[inline]
    pub fn limits_timestep(&self) -> bool {
        match self {
            Model::Plugin(m) => m.limits_timestep(),
            Model::Dyn(m) => m.limits_timestep(),
            _ => false,
        }
    }
    /// Where the model comes from, for "already defined" messages:
    /// `as a built-in model` or `by plugin NAME (PATH)`.
    pub fn defined_by(&self) -> String {
        match self {
            Model::Plugin(p) => format!("by plugin {} ({})", p.plugin, p.path),
            Model::Dyn(_) => "by the embedding program".to_string(),
            _ => "as a built-in model".to_string(),
        }
    }
}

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
    /// The id of the `null` model.
    pub const NULL: usize = 0;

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
    /// All models, in id order.
    pub fn iter(&self) -> impl Iterator<Item = &Model> {
        self.models.iter()
    }
    /// All model names, in id order.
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
    /// Adds a plugin's model; returns its id. The caller has checked that
    /// the name is new.
    pub fn add_plugin(&mut self, m: PluginModel) -> usize {
        self.models.push(Model::Plugin(Arc::new(m)));
        self.models.len() - 1
    }
    /// Adds a model implemented in Rust by an embedding program; returns its
    /// id. The caller has checked that the name is new.
    pub fn add_dyn(&mut self, m: Arc<dyn ContactModel>) -> usize {
        self.models.push(Model::Dyn(m));
        self.models.len() - 1
    }
    /// A registry of the built-ins and the models of `self` loaded at run
    /// time, with the same ids (`model new` keeps loaded plugins, as in PFC).
    pub fn keeping_loaded(&self) -> Registry {
        let mut r = Registry::default();
        r.models
            .extend(self.models.iter().filter(|m| !m.is_builtin()).cloned());
        r
    }
    /// Whether any registered model's calls may fail ([`Model::may_fail`]).
    pub fn any_may_fail(&self) -> bool {
        self.models.iter().any(Model::may_fail)
    }
    /// Whether any registered model reports a timestep limit.
    pub fn any_limits_timestep(&self) -> bool {
        self.models.iter().any(Model::limits_timestep)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_finds_builtins() {
        let r = Registry::default();
        assert_eq!(r.find("LINEAR"), Some(1));
        assert_eq!(r.find("burgers"), r.find("burger"));
        assert_eq!(r.find("lin"), None);
        assert_eq!(r.names()[Registry::NULL], "null");
    }

    /// Every built-in property table fits its row, no two properties share
    /// a slot, and the table's names are unique.
    #[test]
    fn builtin_property_tables_fit_their_rows() {
        for b in BUILTINS {
            let m = (b.make)();
            let m = m.get();
            if let Err(e) = super::super::check_table(m.props(), m.slots()) {
                panic!("model {}: {e}", b.name);
            }
            let mut names: Vec<&str> = m.props().iter().map(|p| p.name).collect();
            names.sort_unstable();
            assert!(
                names.windows(2).all(|w| w[0] != w[1]),
                "model {}: duplicate property names",
                b.name
            );
        }
    }
}
