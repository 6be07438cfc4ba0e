//! rpfc: a 2D discrete element program for geomechanics that speaks the
//! command language of Itasca PFC2D.
//!
//! The crate reads like the pipeline: [`model`] holds the DEM world, its
//! cycle and the loop over cycles, what is measured and recorded about it;
//! [`contact_models`] the contact laws (built-in and plugins); [`command`]
//! the PFC command language; [`script`] the rhai engine that runs `.rhai`
//! scripts and command lines; [`repl`] the interactive shell; [`sweep`]
//! parameter sweeps run as separate processes (`rpfc sweep`); [`output`]
//! files (save/restore, CSV, pictures, VTK); [`rheology`] viscoelastic
//! closed forms; [`lsq`], [`math`] and [`serde_util`] small leaves.
//! `docs/ARCHITECTURE.md` says what each layer may touch and how to add a
//! command, a quantity, a contact model or a stage.

#![warn(missing_docs)]

pub mod command;
pub mod contact_models;
pub mod fish;
pub mod lsq;
pub mod math;
pub mod model;
pub mod output;
pub mod platform;
pub mod repl;
pub mod rheology;
pub mod script;
pub mod serde_util;
pub mod sweep;
