//! The DOM shell (wasm32 only): what touches the browser. It draws what the page model says and
//! carries out its effects; no logic of its own that a native test could not reach.
pub mod chart;
pub mod dom;
pub mod effects;
pub mod export;
pub mod lifeline;
pub mod link;
pub mod map_view;
pub mod plots;
pub mod render;
pub mod ui;
pub mod view;
pub mod wiring;
