//! The model's errors: why it cannot cycle, why a cycle stopped, why an
//! edit or a record was refused. The command layer turns them into the
//! user's message, naming the command and the word ([`crate::command`]).
//!
//! A new failure is a variant here with the message it shows; keep the
//! message saying what to change.

/// Why the model refused or stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// Bodies exist but the domain is not set.
    #[error("the model domain is not set (model domain extent ...)")]
    NoDomain,
    /// A ball cannot move without a positive density.
    #[error("ball id {id} has density {density}; set a positive density (ball attribute density ...) before cycling")]
    Density {
        /// Ball id.
        id: u64,
        /// Its density.
        density: f64,
    },
    /// A clump cannot move without a positive density.
    #[error("clump id {id} has density {density}; set a positive density (clump attribute density ...) before cycling")]
    ClumpDensity {
        /// Clump id.
        id: u64,
        /// Its density.
        density: f64,
    },
    /// A contact's model refused its row or failed on it (a check,
    /// inheritance, a plugin's law); `who` names the model (and plugin).
    #[error("contact {id} ({who}): {message}")]
    Contact {
        /// Contact id.
        id: u64,
        /// The model, as [`crate::contact_models::ContactModel::origin`] or its name.
        who: String,
        /// The model's reason.
        message: String,
    },
    /// A CMAT slot's row is refused by its model before cycling.
    #[error("{slot} (model {model}): {message}")]
    CmatSlot {
        /// `contact cmat default type ...` or `contact cmat entry N`.
        slot: String,
        /// The model.
        model: &'static str,
        /// Its reason.
        message: String,
    },
    /// A model refused a new contact (inheritance or a method at creation).
    #[error("{0}")]
    Install(String),
    /// A stiffness for the automatic timestep is NaN or infinite.
    #[error("a contact model reported a non-finite stiffness for the timestep (check the contact properties, or the plugin)")]
    NonFiniteStiffness,
    /// The automatic timestep is zero or not finite.
    #[error("the automatic timestep collapsed to {0:e} (a ball moves with a non-finite or enormous velocity); the model is numerically unstable")]
    TimestepCollapsed(f64),
    /// A contact force is NaN or infinite.
    #[error("contact {id} ({model}) produced a non-finite force; the model is numerically unstable (check the timestep and stiffnesses)")]
    NonFiniteForce {
        /// Contact id.
        id: u64,
        /// Its model.
        model: &'static str,
    },
    /// A history could not be added or sampled.
    #[error(transparent)]
    History(#[from] HistoryError),
    /// A measurement circle id is taken.
    #[error("a measurement circle with this id exists")]
    MeasureExists,
    /// A file could not be written or read (results files).
    #[error("{0}")]
    Io(String),
}

/// Why a history was refused or could not be sampled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HistoryError {
    /// No energy of that name.
    #[error("unknown energy '{0}'")]
    UnknownEnergy(String),
    /// No quantity of that name for that kind of object.
    #[error("unknown {kind} quantity '{name}'")]
    UnknownQuantity {
        /// `model`, `ball`, `wall`, `measure` or `contact`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// The object sampled does not exist.
    #[error("{kind} id {id} does not exist")]
    NoObject {
        /// `ball`, `wall` or `measure`.
        kind: &'static str,
        /// Its id.
        id: u64,
    },
    /// A fish history sampled without the script engine.
    #[error("fish history @{0} needs the script engine")]
    NeedsScript(String),
    /// The name is taken.
    #[error("a history named '{0}' already exists")]
    NameTaken(String),
    /// A fish history's function failed.
    #[error("{0}")]
    Script(String),
}
