//! Files the program writes and reads: model save/restore ([`save`]) and
//! CSV tables ([`csv`]). Pictures and VTK are later additions here.

pub mod csv;
pub mod save;
