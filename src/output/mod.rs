//! Files the program writes and reads: model save/restore ([`save`]) and
//! CSV tables ([`csv`]), pictures ([`plot`]). VTK is a later addition here.

pub mod csv;
pub mod plot;
pub mod save;
pub mod vtk;
