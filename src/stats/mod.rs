//! Observables of thesis ch. 3 (items 1–11) and appendix 2 (G(r), bubbles, slugs, porosity).
//!
//! Everything here streams with bounded memory: fixed bins, running sums and Welch spectra with a
//! fixed segment length, so a run of any length costs the same memory. Inputs are the mobile
//! spheres' centres `[x, z]` and velocities `[ux, uz]` and the cell `[L1, L2, L3]` (radius 1).
//!
//! Volume fractions are true 3-D fractions: sphere volume 4π/3 over the slab volume L1·L2·Δh. The
//! thesis's VF = 4π n_p / (6 Δh W) is the same number with W = L1 and L2 = 2 (6 = 3·L2).
//!
//! The velocity spectrum (`Spectrum`, and so `Observer::spectrum`) needs the `analysis` feature
//! (rustfft); everything else here is always built.
use serde::{Deserialize, Serialize};

pub mod bubbles;
pub mod csv;
pub mod histogram;
pub mod observer;
pub mod pair;
pub mod porosity;
pub mod pressure_drop;
pub mod profile;
pub mod regime;
mod regime_text;
pub mod running;
pub mod slug;
pub mod spectrum;

pub use bubbles::{
    Bubble, BubbleConfig, BubbleTracker, CLEARANCE, FINE_SPACING, MARGIN, MIN_DIAMETER, SHELL, SIZE_BIN,
};
pub use histogram::{Histogram, HistogramConfig, VelocityDistributions};
pub use observer::{Observer, ObserverConfig, Row};
pub use pair::{PairConfig, PairDistribution};
pub use porosity::{Porosity, PorosityConfig};
pub use pressure_drop::{PressureDrop, PressureDropSummary};
pub use profile::{ProfileMode, VolumeFractionProfile};
pub use regime::{Regime, RegimeClassifier, RegimeSummary, WindowLabel};
pub use running::Welford;
pub use slug::{SlugConfig, SlugTracker};
#[cfg(feature = "analysis")]
pub use spectrum::Spectrum;
pub use spectrum::{SpectrumConfig, Window};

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

/// Root mean square √(Σv²/N); 0 for no values.
pub fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len().max(1) as f64).sqrt()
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

/// Number of bins of width close to `width` that tile `length` exactly (at least 1).
pub(crate) fn bin_count(length: f64, width: f64) -> usize {
    if width > 0.0 && width.is_finite() && length.is_finite() {
        ((length / width).round() as usize).max(1)
    } else {
        1
    }
}
