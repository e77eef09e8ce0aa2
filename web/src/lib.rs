//! stokesbed-web: the page (main thread) and the module worker around the core.
//! Pure Rust (tested natively too): `protocol` (messages), `engine` (the worker's state machine and its
//! timed jobs), `rate` (steps per second), `regime_map` (shipped maps, the operating point, sweeps' grids, the fluidization curve),
//! `controls` (slider ranges and what a change does), `cell_colours` (the cell view's colours, one fill per colour), `fidelity` (measured error and cost of a
//! fidelity, automatic choice), `share` (URL-fragment state), `units` (physical units). Page only (wasm32): `dom`, `ui` (control panel DOM), `render` (the cell),
//! `chart` (plotters), `export` (downloads), `map_view` (the map panel).
pub mod cell_colours;
pub mod controls;
pub mod engine;
pub mod fidelity;
pub mod ids;
pub mod lesson;
pub mod mailbox;
pub mod memory;
pub mod page;
pub mod protocol;
pub mod rate;
pub mod regime_map;
pub mod replay;
pub mod share;
pub mod units;

#[cfg(target_arch = "wasm32")]
pub mod chart;
#[cfg(target_arch = "wasm32")]
pub mod dom;
#[cfg(target_arch = "wasm32")]
pub mod export;
#[cfg(target_arch = "wasm32")]
pub mod lifeline;
#[cfg(target_arch = "wasm32")]
pub mod link;
#[cfg(target_arch = "wasm32")]
pub mod map_view;
#[cfg(target_arch = "wasm32")]
pub mod plots;
#[cfg(target_arch = "wasm32")]
pub mod render;
#[cfg(target_arch = "wasm32")]
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod wiring;
