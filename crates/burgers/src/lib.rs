//! `rpfc-burgers`: the viscoelastic kernels of rpfc's Burgers contact models.
//!
//! [`chain`] is the force element of one direction: a Maxwell element in
//! series with n Kelvin elements, stepped by PFC's central differences or
//! exactly ([`chain::Spectral`]). [`burger`] is PFC's Burgers contact law over
//! a slot row (thesis §4.2.1, appendix A), with the property tables in the
//! plugin ABI's form.
//!
//! The built-in `burger` and `gburgers` models of rpfc and the `burgerfcap`
//! plugin both call this crate, so the two give the same forces by
//! construction; the plugin ABI crate (`rpfc-plugin`) stays free of it.
//!
//! A new scheme is a function of [`chain`] and a value of the `*_scheme`
//! property; a model that appends slots to the Burgers row is a new
//! [`burger::Layout`].

#![warn(missing_docs)]

pub mod burger;
pub mod chain;
