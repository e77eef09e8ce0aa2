//! The study's summaries over configurations and seeds: median and worst of a set of errors, and the
//! mean over seeds with a 95 % Student-t confidence half-width.
use super::{Estimate, Spread};
use crate::stats::Welford;

impl Spread {
    pub(super) fn of(mut v: Vec<f64>) -> Spread {
        if v.is_empty() {
            return Spread { median: f64::NAN, worst: f64::NAN };
        }
        v.sort_by(f64::total_cmp);
        let m = v.len() / 2;
        let median = if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) };
        Spread { median, worst: v[v.len() - 1] }
    }
}

impl Estimate {
    pub(super) fn of(values: &[f64]) -> Estimate {
        let mut w = Welford::new();
        values.iter().for_each(|&v| w.push(v));
        let n = values.len();
        if n < 2 {
            return Estimate { mean: w.mean(), ci95: f64::NAN };
        }
        // Two-sided 95 % Student t for n − 1 degrees of freedom.
        const T95: [f64; 10] = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228];
        let t = T95.get(n - 2).copied().unwrap_or(1.96);
        let sample_std = (w.variance() * n as f64 / (n - 1) as f64).sqrt();
        Estimate { mean: w.mean(), ci95: t * sample_std / (n as f64).sqrt() }
    }
}
