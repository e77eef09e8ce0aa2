//! What a lesson step claims the page shows from the moment it opens, as data (a step's
//! `"expect"`): the label of the first regime window after the step opens and the direction of
//! h(t) and E(t) over that window. web/tests/lesson_claims.rs runs every step both ways, opened
//! by its link and reached by Next, and fails when a claim and the run disagree.
use serde::Deserialize;
use stokesbed::stats::regime::Regime;
use stokesbed::stats::Sample;

stokesbed::closed_names! {
    /// How h(t) or E(t) goes over the first window: the mean of its last fifth against the mean
    /// of its first fifth (`trend`), unless it is still.
    pub enum Trend("expect") {
        /// The last fifth's mean above the first's by more than the tolerance.
        Rises = "rises",
        /// Below it by more than the tolerance.
        Falls = "falls",
        /// Within the tolerance of it (it may swing in between).
        Steady = "steady",
        /// Up to a maximum inside the window and back: the largest value above both fifths'
        /// means by more than the tolerance, the fifths within it of each other.
        Peaks = "peaks",
        /// Nothing moves: h(t) within `H_STILL` over the window, E(t) below `E_STILL`.
        Still = "still",
    }
}

/// The tolerance on h(t) (radii): a bed that lifts or falls by a sphere's radius is above it.
pub const H_TOLERANCE: f64 = 1.0;
/// h(t) is still when its whole range over the window is within this (radii): spheres that
/// only jiggle in place.
pub const H_STILL: f64 = 0.25;
/// E(t) is still when it stays below this (u_t²): every sphere creeps below about 3 % of u_t.
pub const E_STILL: f64 = 1e-3;
/// E(t) rises or falls when the fifths' means differ by more than this fraction of the larger.
pub const E_RELATIVE: f64 = 0.3;

/// A step's claims.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expect {
    /// The first window's label is one of these.
    pub regime: Vec<Regime>,
    /// The centre-of-mass height h(t).
    #[serde(default)]
    pub h: Option<Trend>,
    /// The kinetic energy per sphere E(t).
    #[serde(default)]
    pub e: Option<Trend>,
}

/// How `values` (evenly sampled) go: still when `still(lo, hi)` holds of their range, else by
/// the last fifth's mean against the first's, with tolerance `tol(first, last)`.
pub fn trend(values: &[f64], still: impl Fn(f64, f64) -> bool, tol: impl Fn(f64, f64) -> f64) -> Trend {
    let n = values.len();
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if n == 0 || still(lo, hi) {
        return Trend::Still;
    }
    let fifth = (n / 5).max(1);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (first, last) = (mean(&values[..fifth]), mean(&values[n - fifth..]));
    let tol = tol(first, last);
    if last - first > tol {
        Trend::Rises
    } else if first - last > tol {
        Trend::Falls
    } else if hi - first.max(last) > tol {
        Trend::Peaks
    } else {
        Trend::Steady
    }
}

fn series(samples: &[Sample]) -> (Vec<f64>, Vec<f64>) {
    (samples.iter().map(|s| s.com_height).collect(), samples.iter().map(|s| s.kinetic_energy).collect())
}

/// How h(t) and E(t) go over `samples`.
pub fn measure(samples: &[Sample]) -> (Trend, Trend) {
    let (h, e) = series(samples);
    let h = trend(&h, |lo, hi| hi - lo <= H_STILL, |_, _| H_TOLERANCE);
    let e = trend(&e, |_, hi| hi <= E_STILL, |a, b| (E_RELATIVE * a.max(b)).max(E_STILL));
    (h, e)
}

/// Whether a claimed trend holds of the measured one: a still series is also steady, and a
/// steady one may swing up and back within the window.
fn holds(claimed: Trend, measured: Trend) -> bool {
    claimed == measured || (claimed == Trend::Steady && matches!(measured, Trend::Still | Trend::Peaks))
}

impl Expect {
    /// Checks the claims against the first window's label and its samples (t, h, E); the error
    /// says each claim that failed and what the run showed.
    pub fn check(&self, label: Regime, samples: &[Sample]) -> Result<(), String> {
        let mut failed = Vec::new();
        if !self.regime.contains(&label) {
            let named: Vec<&str> = self.regime.iter().map(|r| r.name()).collect();
            failed.push(format!("the first window reads {label}, the text names {}", named.join(" or ")));
        }
        let (h, e) = series(samples);
        let (measured_h, measured_e) = measure(samples);
        for (what, claim, measured, v) in [("h(t)", self.h, measured_h, &h), ("E(t)", self.e, measured_e, &e)] {
            if let Some(c) = claim.filter(|c| !holds(*c, measured)) {
                let (a, b) = (v.first().copied().unwrap_or(f64::NAN), v.last().copied().unwrap_or(f64::NAN));
                failed.push(format!("{what} {measured} ({a:.3} to {b:.3}), the text says it {c}"));
            }
        }
        match failed.is_empty() {
            true => Ok(()),
            false => Err(failed.join("; ")),
        }
    }
}
