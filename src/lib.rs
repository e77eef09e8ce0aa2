//! stokesbed: Stokesian dynamics of fine-powder suspensions (Mortazavi 1999; docs/MODEL.md).
//! The physics core: plain Rust, no web dependency, driven by the CLI and the wasm worker.
pub mod bench;
pub mod cell;
pub mod cohesion;
pub mod collisions;
pub mod error;
pub mod hydro;
pub mod integrate;
pub mod names;
pub mod neighbors;
pub mod packing;
pub mod parameters;
pub mod scene;
pub mod simulation;
pub mod stats;
pub mod study;
pub mod sweep;

pub use cell::Cell;
pub use error::{Error, Result};
pub use scene::Scene;
pub use simulation::Simulation;
pub use stats::Sample;
