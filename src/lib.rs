//! rpfc: a 2D discrete element program for geomechanics that speaks the
//! command language of Itasca PFC2D.
//!
//! The crate reads like the pipeline: [`model`] holds the DEM world and its
//! cycle, [`contact_models`] the contact laws, [`measure`] measurement circles
//! and histories, [`command`] the PFC command language, [`script`] the rhai
//! engine that runs `.rhai` scripts and command lines, [`repl`] the
//! interactive shell and [`output`] files (save/restore, CSV).

pub mod command;
pub mod contact_models;
pub mod lsq;
pub mod math;
pub mod model;
pub mod output;
pub mod repl;
pub mod rheology;
pub mod script;
pub mod serde_util;
