//! Hydrodynamic interactions: the Ewald-summed far field (`ewald`, `table`) and the
//! Jeffrey–Onishi near field (`lubrication`), docs/MODEL.md §Far field, §Near field.
pub mod block_csr;
pub mod case;
pub mod config;
pub mod dense;
pub mod ewald;
pub mod iterative;
pub mod lubrication;
pub mod resistance;
pub mod rotation;
pub mod table;

pub use config::{FarField, Gas, HydroConfig, Hydrodynamics, Solver};
