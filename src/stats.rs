//! Observables of thesis ch. 3 computed per sample.
use serde::{Deserialize, Serialize};

/// One time-series sample of the thesis's scalar observables.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    /// Kinetic energy per particle E(t) = (1/N) Σ |U|² (thesis ch. 3, item 6).
    pub kinetic_energy: f64,
    /// Centre-of-mass height h(t) = (1/N) Σ z (item 8).
    pub com_height: f64,
    /// Standard deviations of u_x, u_z and |u| (item 3).
    pub std_ux: f64,
    pub std_uz: f64,
    pub std_speed: f64,
}

impl Sample {
    pub fn of(t: f64, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Sample {
        let n = pos.len().max(1) as f64;
        let com_height = pos.iter().map(|p| p[1]).sum::<f64>() / n;
        let kinetic_energy = vel.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum::<f64>() / n;
        let speeds: Vec<f64> = vel.iter().map(|v| v[0].hypot(v[1])).collect();
        Sample {
            t,
            kinetic_energy,
            com_height,
            std_ux: std_dev(vel.iter().map(|v| v[0])),
            std_uz: std_dev(vel.iter().map(|v| v[1])),
            std_speed: std_dev(speeds.into_iter()),
        }
    }
}

/// Population standard deviation.
pub fn std_dev(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = values.clone().count();
    if n == 0 {
        return 0.0;
    }
    let mean = values.clone().sum::<f64>() / n as f64;
    (values.map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64).sqrt()
}
