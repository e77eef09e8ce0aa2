//! The worker's side: the engine (a plain state machine over the core's `Simulation`, and its
//! timed jobs) and the steps-per-second meter. `bin/worker.rs` only converts messages.
pub mod engine;
pub mod rate;
