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
        let t = crate::stats::running::t95(n - 1);
        let sample_std = (w.variance() * n as f64 / (n - 1) as f64).sqrt();
        Estimate { mean: w.mean(), ci95: t * sample_std / (n as f64).sqrt() }
    }
}
