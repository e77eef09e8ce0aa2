//! The cost of every studied setting, timed with the caller's clock: the CLI's `study --cost`
//! natively and the page's "Measure cost here" in the worker run this same code.
use super::{apply, nan_as_null, Setting};
use crate::{Scene, Simulation};
use serde::{Deserialize, Serialize};

/// Scene, untimed warm-up steps and timed steps of [`cost`] (the CLI's `study --cost` and the page).
pub const COST_SCENE: &str = "bubbling";
pub const COST_WARMUP: usize = 5;
pub const COST_STEPS: usize = 20;

/// Cost of one setting measured by [`cost`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    pub label: String,
    #[serde(with = "nan_as_null")]
    pub ms_per_step: f64,
    #[serde(with = "nan_as_null")]
    pub steps_per_second: f64,
    /// ms per unit of simulated time (ms/step ÷ dt).
    #[serde(with = "nan_as_null")]
    pub ms_per_time: f64,
    /// Why the run stopped (an RK4 refusal), if it did.
    pub failure: Option<String>,
}

impl Cost {
    /// Column names of [`Cost::line`].
    pub const HEADER: &'static str = "setting           ms/step   steps/s  ms per t_p";

    /// One table line; a failed run shows its reason.
    pub fn line(&self) -> String {
        match &self.failure {
            Some(f) => format!("{:<16} refused: {f}", self.label),
            None => format!(
                "{:<16} {:>8.3} {:>9.0} {:>11.1}",
                self.label, self.ms_per_step, self.steps_per_second, self.ms_per_time
            ),
        }
    }
}

/// Times `steps` steps of `scene` under every setting, after `warmup` untimed steps (set-up of the
/// pair table and the first collisions excluded). The same code runs natively and in the page's
/// worker, so its figures compare the two as ratios.
pub fn cost(
    scene: &Scene,
    settings: &[Setting],
    warmup: usize,
    steps: usize,
    now_ms: &dyn Fn() -> f64,
    progress: &mut dyn FnMut(&Cost),
) -> Vec<Cost> {
    settings
        .iter()
        .map(|setting| {
            let outcome = Simulation::new(&apply(scene, setting)).map_err(|e| e.to_string()).and_then(|mut sim| {
                for _ in 0..warmup {
                    sim.step().map_err(|e| e.to_string())?;
                }
                let t0 = now_ms();
                for _ in 0..steps {
                    sim.step().map_err(|e| e.to_string())?;
                }
                Ok((now_ms() - t0) / steps.max(1) as f64)
            });
            let (ms, failure) = match outcome {
                Ok(ms) => (ms, None),
                Err(e) => (f64::NAN, Some(e)),
            };
            let c = Cost {
                label: setting.label.clone(),
                ms_per_step: ms,
                steps_per_second: 1e3 / ms,
                ms_per_time: ms / setting.dt,
                failure,
            };
            progress(&c);
            c
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refused_cost_survives_json() {
        // NaN (a failed run) travels as null and comes back as NaN.
        let failed = Cost {
            label: "rk4".into(),
            ms_per_step: f64::NAN,
            steps_per_second: f64::NAN,
            ms_per_time: f64::NAN,
            failure: Some("refused".into()),
        };
        let back: Cost = serde_json::from_str(&serde_json::to_string(&failed).unwrap()).unwrap();
        assert!(back.ms_per_step.is_nan() && back.failure.is_some());
    }
}
