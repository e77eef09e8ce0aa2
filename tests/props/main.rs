//! Property tests of the core's parsers: scene JSON, `--set`, the solve case,
//! the sweep's grids and the files the CLI reads back. Each generated input is accepted (and
//! then valid and round-tripping) or refused with `Error::Invalid` naming a real field; no parse
//! panics, hangs (tests/support/bounded.rs: 20 s) or holds more heap than a bound linear in
//! its input. `STOKESBED_PROP_CASES=100000 cargo test --test props` runs many more cases.
#![cfg(not(target_arch = "wasm32"))]

#[path = "../support/bounded.rs"]
mod bounded;
#[path = "../support/mutate.rs"]
mod mutate;

mod budget;
mod case;
mod scene;
mod set;
mod sweep;

#[global_allocator]
static A: bounded::Counting = bounded::Counting;

pub use bounded::config;
