//! stokesbed-web: the page (main thread) and the module worker around the core.
//! `protocol` is the message format, `engine` the worker's state machine (pure Rust, testable),
//! `render` and `chart` draw on the page's canvases.
pub mod engine;
pub mod protocol;

#[cfg(target_arch = "wasm32")]
pub mod chart;
#[cfg(target_arch = "wasm32")]
pub mod render;
