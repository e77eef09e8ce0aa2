//! The pressure drop of the moving bed over its weight (docs/MODEL.md §Fluidization curve): the
//! late-time mean of the gas's vertical force on the mobile spheres as they move, per sphere in
//! units of its weight, with a 95 % interval from batch means, and the mean force the collisions
//! and fixed spheres take. Fed one step at a time with the step's mean forces (the simulation's
//! `BedForces`), from a time on (a run's second half).
use super::running::{t95, Welford};
use serde::{Deserialize, Serialize};

/// Length of one batch (time units a/u_t): the steps of a batch are averaged into one value, and
/// the interval comes from the spread of the batch means. 10 time units hold several bubble
/// passages; 25 batches in a second half of 250.
pub const BATCH: f64 = 10.0;

/// What a run reports (summary.json `pressure_drop`, map points).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PressureDropSummary {
    /// Mean gas force over weight in the late window.
    pub late_mean: f64,
    /// 95 % half-width from the batch means (NaN with fewer than two batches).
    pub ci95: f64,
    /// Mean upward force of the collisions and fixed spheres over weight (the distributor's
    /// support: positive below, negative where a periodic image holds the bed from above).
    pub contact: f64,
    /// Finished batches behind `ci95`.
    pub batches: u64,
}

/// Time-weighted late means of the hydrodynamic and contact forces, and their batch means.
#[derive(Clone, Debug)]
pub struct PressureDrop {
    from: f64,
    batch: [f64; 3],
    batches: Welford,
    total: [f64; 3],
}

impl PressureDrop {
    /// Averages the steps that end at or after time `from`.
    pub fn from(from: f64) -> PressureDrop {
        PressureDrop { from, batch: [0.0; 3], batches: Welford::new(), total: [0.0; 3] }
    }

    /// One step of length `dt` ending at time `t`, with its mean hydrodynamic and contact forces.
    pub fn push(&mut self, t: f64, dt: f64, hydrodynamic: f64, contact: f64) {
        if t + 1e-9 < self.from || !(hydrodynamic.is_finite() && contact.is_finite()) {
            return;
        }
        for acc in [&mut self.batch, &mut self.total] {
            acc[0] += hydrodynamic * dt;
            acc[1] += contact * dt;
            acc[2] += dt;
        }
        if self.batch[2] >= BATCH - 1e-9 {
            self.batches.push(self.batch[0] / self.batch[2]);
            self.batch = [0.0; 3];
        }
    }

    /// The late means and interval; `None` before the first step in the window.
    pub fn summary(&self) -> Option<PressureDropSummary> {
        let [h, c, time] = self.total;
        (time > 0.0).then(|| {
            let b = self.batches.count();
            let ci95 = if b < 2 {
                f64::NAN
            } else {
                t95(b as usize - 1) * (self.batches.variance() * b as f64 / (b - 1) as f64).sqrt() / (b as f64).sqrt()
            };
            PressureDropSummary { late_mean: h / time, ci95, contact: c / time, batches: b }
        })
    }
}
