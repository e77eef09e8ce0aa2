//! stokesbed-web: the page (main thread) and the module worker around the core, grouped by side.
//! - `worker`: the engine the worker runs, and its rate meter;
//! - `shared`: the protocol between the two sides, the ring of kept frames, the memory figure;
//! - `page`: the page model (`Page::update`, a plain state machine) and its concerns: controls,
//!   fidelity, lessons, regime maps, share links, units, element ids, the mailbox;
//! - `shell` (wasm32 only): the DOM, the canvases and charts, downloads, the worker link.
//!
//! All but `shell` is plain Rust, tested natively.
pub mod page;
pub mod shared;
pub mod worker;

#[cfg(target_arch = "wasm32")]
pub mod shell;
