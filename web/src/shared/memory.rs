//! The size of this wasm instance's linear memory (the page's or a worker's), for the
//! performance line and the soak test (docs/RELIABILITY.md). Linear memory only grows: a size
//! that keeps rising over a long run is a leak. `None` natively.

/// Bytes of linear memory of this instance.
pub fn wasm_bytes() -> Option<u64> {
    #[cfg(target_arch = "wasm32")]
    {
        Some(core::arch::wasm32::memory_size(0) as u64 * 65_536)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        None
    }
}

/// Bytes as megabytes for the page's sentences.
pub fn megabytes(bytes: u64) -> String {
    format!("{:.1} MB", bytes as f64 / 1e6)
}
