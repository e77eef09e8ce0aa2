//! Velocity distributions of u_x, u_z and |u| (thesis ch. 3 item 4):
//! VD(U, U + ΔU) = Σ_i n_p(U, U + ΔU) / ((t + 1) N ΔU), a probability density whose integral over
//! the range is the in-range fraction (values outside are counted separately, not clamped).
use super::csv;
use serde::{Deserialize, Serialize};

/// A fixed range split into equal bins.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HistogramConfig {
    pub lo: f64,
    pub hi: f64,
    pub bins: usize,
}

/// Fixed-bin counts with out-of-range tallies.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    config: HistogramConfig,
    counts: Vec<u64>,
    below: u64,
    above: u64,
}

impl Histogram {
    pub fn new(config: HistogramConfig) -> Histogram {
        let bins = config.bins.max(1);
        Histogram { config: HistogramConfig { bins, ..config }, counts: vec![0; bins], below: 0, above: 0 }
    }

    pub fn width(&self) -> f64 {
        (self.config.hi - self.config.lo) / self.config.bins as f64
    }

    /// Adds one value; NaN counts as above the range.
    pub fn add(&mut self, v: f64) {
        let HistogramConfig { lo, hi, bins } = self.config;
        if v < lo {
            self.below += 1;
        } else if v < hi {
            let j = (((v - lo) / self.width()) as usize).min(bins - 1);
            self.counts[j] += 1;
        } else {
            self.above += 1;
        }
    }

    pub fn clear(&mut self) {
        self.counts.iter_mut().for_each(|c| *c = 0);
        self.below = 0;
        self.above = 0;
    }

    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// Values below `lo` and at or above `hi` (or NaN).
    pub fn out_of_range(&self) -> (u64, u64) {
        (self.below, self.above)
    }

    /// All values added, in range or not: (t + 1) N in the thesis's VD.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.below + self.above
    }

    pub fn centres(&self) -> Vec<f64> {
        let w = self.width();
        (0..self.counts.len()).map(|j| self.config.lo + (j as f64 + 0.5) * w).collect()
    }

    /// Probability density count / (total ΔU).
    pub fn density(&self) -> Vec<f64> {
        let norm = self.total().max(1) as f64 * self.width();
        self.counts.iter().map(|&c| c as f64 / norm).collect()
    }

    /// `u,pdf`.
    pub fn to_csv(&self) -> String {
        csv::table(&["u", "pdf"], &[&self.centres(), &self.density()])
    }
}

/// Time-averaged and last-record histograms of u_x, u_z and |u| (item 4).
#[derive(Clone, Debug)]
pub struct VelocityDistributions {
    /// Accumulated over all records, index 0 = u_x, 1 = u_z, 2 = |u|.
    pub mean: [Histogram; 3],
    /// The last record only.
    pub last: [Histogram; 3],
}

impl VelocityDistributions {
    pub const NAMES: [&'static str; 3] = ["ux", "uz", "speed"];

    pub fn new(ux: HistogramConfig, uz: HistogramConfig, speed: HistogramConfig) -> Self {
        let h = [Histogram::new(ux), Histogram::new(uz), Histogram::new(speed)];
        VelocityDistributions { mean: h.clone(), last: h }
    }

    pub fn record(&mut self, vel: &[[f64; 2]]) {
        self.last.iter_mut().for_each(Histogram::clear);
        for v in vel {
            for (k, x) in [v[0], v[1], v[0].hypot(v[1])].into_iter().enumerate() {
                self.mean[k].add(x);
                self.last[k].add(x);
            }
        }
    }

    /// Long format `component,u,pdf_mean,pdf_last` (component ux, uz or speed).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("component,u,pdf_mean,pdf_last\n");
        for k in 0..3 {
            let (u, m, l) = (self.mean[k].centres(), self.mean[k].density(), self.last[k].density());
            for j in 0..u.len() {
                out.push_str(&format!("{},{},{},{}\n", Self::NAMES[k], u[j], m[j], l[j]));
            }
        }
        out
    }
}
