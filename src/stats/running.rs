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

/// The two-sided 95 % Student-t quantile for `df` degrees of freedom (1.96 beyond 10; NaN at 0).
pub fn t95(df: usize) -> f64 {
    const T95: [f64; 10] = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228];
    match df {
        0 => f64::NAN,
        d => T95.get(d - 1).copied().unwrap_or(1.96),
    }
}
