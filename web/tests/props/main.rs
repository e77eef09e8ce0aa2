//! Property tests of the page's and the worker's parsers: share links,
//! lesson links, `Page::open`, worker messages both ways, the engine's input, map.json, lesson
//! files and scene imports. Each generates valid inputs, then mutates them; every input either
//! works or is refused with a sentence, without a panic, within a deadline and a heap bound
//! linear in its length (or the share links' stated limits). `STOKESBED_PROP_CASES` sets the
//! number of cases of every property (the counts in `config` calls run in the test command).
#![cfg(not(target_arch = "wasm32"))]

#[path = "../../../tests/support/bounded.rs"]
mod bounded;
#[path = "../common/mod.rs"]
mod common;
mod files;
mod json_edit;
#[path = "../../../tests/support/mutate.rs"]
mod mutate;
mod share;
mod worker;

#[global_allocator]
static A: bounded::Counting = bounded::Counting;

use bounded::config;

/// The page-model tests' clock (common/mod.rs), moved on 1 ms before every reading here: the
/// page and the engine see time pass.
fn now() -> f64 {
    common::advance_clock(1.0);
    common::now()
}
