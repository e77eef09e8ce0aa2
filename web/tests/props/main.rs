//! Property tests of the page's and the worker's parsers: share links,
//! lesson links, `Page::open`, worker messages both ways, the engine's input, map.json, lesson
//! files and scene imports. Each generates valid inputs, then mutates them; every input either
//! works or is refused with a sentence, without a panic, within a deadline and a heap bound
//! linear in its length (or the share links' stated limits). `STOKESBED_PROP_CASES` sets the
//! number of cases of every property (the counts in `config` calls run in the test command).
#![cfg(not(target_arch = "wasm32"))]

#[path = "../../../tests/support/bounded.rs"]
mod bounded;
mod files;
mod mutate;
mod share;
mod worker;

#[global_allocator]
static A: bounded::Counting = bounded::Counting;

use bounded::config;

thread_local! {
    static CLOCK: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

/// A fake clock for the page and the engine: every reading 1 ms after the last.
fn now() -> f64 {
    CLOCK.with(|t| {
        t.set(t.get() + 1.0);
        t.get()
    })
}
