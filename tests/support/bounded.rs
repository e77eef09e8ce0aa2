//! The property tests' bounds on one parse: the heap it takes at its peak and the time it runs.
//! A counting global allocator (per thread, so tests running side by side do not mix) and a
//! deadline: `bounded` runs the parse on a thread of its own and fails the test if it hangs; and
//! the properties' configuration (`config`).
//! Shared by tests/props/ (the core) and web/tests/props/main.rs (the page) through `#[path]`.
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

/// Counts every allocation of the calling thread on top of the system allocator.
pub struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

fn grow(bytes: usize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get() + bytes;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

fn shrink(bytes: usize) {
    let _ = LIVE.try_with(|live| live.set(live.get().saturating_sub(bytes)));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        System.alloc_zeroed(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        shrink(layout.size());
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        grow(new_size);
        shrink(layout.size());
        System.realloc(ptr, layout, new_size)
    }
}

/// The longest one parse may take before the test calls it hung.
pub const DEADLINE: Duration = Duration::from_secs(20);

/// Runs `f` on a fresh thread; returns its result and the most heap it held at once (bytes).
/// Panics (failing the test) if `f` panics or runs past [`DEADLINE`].
pub fn bounded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> (T, usize) {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let out = f();
        let peak = PEAK.with(Cell::get);
        let _ = tx.send((out, peak));
    });
    match rx.recv_timeout(DEADLINE) {
        Ok(result) => result,
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => panic!("{what}: still running after {DEADLINE:?}"),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => panic!("{what}: panicked"),
    }
}

/// A property's proptest configuration: `ci` cases from a fixed seed in the test command (the
/// same inputs every run, so CI repeats itself), or `STOKESBED_PROP_CASES` cases from a random
/// seed (to search further); no failure files (the shrunk input is printed).
pub fn config(ci: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, RngSeed};
    let many = std::env::var("STOKESBED_PROP_CASES").ok().and_then(|v| v.parse().ok());
    Config {
        cases: many.unwrap_or(ci),
        rng_seed: if many.is_some() { RngSeed::Random } else { RngSeed::Fixed(15) },
        failure_persistence: None,
        ..Config::default()
    }
}
