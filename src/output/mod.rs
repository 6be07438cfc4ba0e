//! Files the program writes and reads: model save/restore ([`save`]), CSV
//! tables ([`csv`]), pictures ([`plot`]) and VTK files for ParaView
//! ([`vtk`]). Output reads the model through its accessors and never
//! changes it; file names come through `crate::platform` at the command
//! layer. A new format is a module here.

pub mod csv;
pub mod plot;
pub mod results;
pub mod save;
pub mod vtk;
