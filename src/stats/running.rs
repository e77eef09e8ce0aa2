//! Running mean and standard deviation (Welford), for thesis ch. 3 items 7, 9, 10 and 11.
use serde::{Deserialize, Serialize};

/// Welford's streaming mean and population variance: O(1) memory, stable over 10⁵+ records.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Welford {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Welford {
    pub fn new() -> Welford {
        Welford::default()
    }

    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    pub fn count(&self) -> u64 {
        self.n
    }

    /// Mean of the values pushed so far (0 when empty), e.g. Ē = (1/(t+1)) Σ E(t) (item 7).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Population variance (1/n) Σ (x − x̄)².
    pub fn variance(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.m2 / self.n as f64
        }
    }

    /// Population standard deviation (items 10–11).
    pub fn std(&self) -> f64 {
        self.variance().sqrt()
    }
}
