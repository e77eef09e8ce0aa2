//! Hydrodynamic interactions: the Ewald-summed far field (`ewald`, `table`) and the
//! Jeffrey–Onishi near field (`lubrication`), MODEL.md.
pub mod ewald;
pub mod lubrication;
pub mod table;
