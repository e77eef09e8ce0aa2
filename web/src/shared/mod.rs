//! What the page and the worker both read: the messages between them, the ring of kept frames
//! and the wasm memory figure.
pub mod memory;
pub mod protocol;
pub mod replay;
