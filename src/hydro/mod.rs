//! Hydrodynamic interactions: the Ewald-summed far field (`ewald`, `table`) and the
//! Jeffrey–Onishi near field (`lubrication`), MODEL.md.
pub mod case;
pub mod dense;
pub mod ewald;
pub mod lubrication;
pub mod resistance;
pub mod table;
