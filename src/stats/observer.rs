//! One accumulator for all observables, shared by the CLI and the page. `record` returns the
//! time-series row (thesis ch. 3 items 2, 3, 6–11 and the slug, porosity and bubble counts); the
//! distributions (items 1, 4, 5, G(r), bubbles by height) are read from the getters. Memory is
//! bounded: nothing grows with the number of records. The velocity spectrum (item 5) is recorded
//! only with the `analysis` feature (rustfft); without it `config.spectrum` is read and ignored.
#[cfg(feature = "analysis")]
use super::Spectrum;
use super::{
    BubbleConfig, BubbleTracker, HistogramConfig, PairConfig, PairDistribution, Porosity, PorosityConfig, ProfileMode,
    Sample, SlugConfig, SlugTracker, SpectrumConfig, VelocityDistributions, VolumeFractionProfile, Welford,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ObserverConfig {
    /// Height bin Δh of the volume-fraction profile (item 1).
    pub dh: f64,
    pub profile_mode: ProfileMode,
    /// Probe slab [h, h + Δh] of item 2 (the thesis plots h = 19).
    pub probe_height: f64,
    /// Histogram ranges of u_x, u_z, |u| (item 4).
    pub ux: HistogramConfig,
    pub uz: HistogramConfig,
    pub speed: HistogramConfig,
    pub spectrum: SpectrumConfig,
    pub pair: PairConfig,
    pub bubbles: BubbleConfig,
    pub slug: SlugConfig,
    pub porosity: PorosityConfig,
}

impl Default for ObserverConfig {
    fn default() -> Self {
        ObserverConfig {
            dh: 1.0,
            profile_mode: ProfileMode::Slab,
            probe_height: 19.0,
            ux: HistogramConfig { lo: -2.0, hi: 2.0, bins: 80 },
            uz: HistogramConfig { lo: -3.0, hi: 3.0, bins: 120 },
            speed: HistogramConfig { lo: 0.0, hi: 3.0, bins: 60 },
            spectrum: SpectrumConfig::default(),
            pair: PairConfig::default(),
            bubbles: BubbleConfig::default(),
            slug: SlugConfig::default(),
            porosity: PorosityConfig::default(),
        }
    }
}

/// One time-series row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// t, E(t), h(t) and the velocity standard deviations (items 3, 6, 8).
    pub sample: Sample,
    /// Running mean and standard deviation of E(t) (items 7, 10) and h(t) (items 9, 11).
    pub ke_mean: f64,
    pub ke_std: f64,
    pub com_mean: f64,
    pub com_std: f64,
    /// Volume fraction in the probe slab (item 2).
    pub vf_probe: f64,
    /// Height of the smoothed profile's maximum (slug tracking).
    pub slug_height: f64,
    /// Porosity of the slab above the distributor.
    pub porosity: f64,
    /// Voids detected in this record.
    pub bubbles: usize,
}

impl Row {
    pub const HEADER: &'static str = "t,kinetic_energy,com_height,std_ux,std_uz,std_speed,ke_mean,ke_std,com_mean,\
                                      com_std,vf_probe,slug_height,porosity,bubbles";

    /// The row as a CSV line (no newline), columns as in `HEADER`.
    pub fn to_csv_line(&self) -> String {
        let s = &self.sample;
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            s.t,
            s.kinetic_energy,
            s.com_height,
            s.std_ux,
            s.std_uz,
            s.std_speed,
            self.ke_mean,
            self.ke_std,
            self.com_mean,
            self.com_std,
            self.vf_probe,
            self.slug_height,
            self.porosity,
            self.bubbles
        )
    }
}

#[derive(Clone, Debug)]
pub struct Observer {
    config: ObserverConfig,
    cell: [f64; 3],
    profile: VolumeFractionProfile,
    velocities: VelocityDistributions,
    #[cfg(feature = "analysis")]
    spectrum: Spectrum,
    pair: PairDistribution,
    bubbles: BubbleTracker,
    slug: SlugTracker,
    porosity: Porosity,
    ke: Welford,
    com: Welford,
    last: Row,
}

impl Observer {
    /// `fixed`: the fixed spheres' centres (distributor), used by porosity and bubble detection.
    pub fn new(config: ObserverConfig, cell: [f64; 3], fixed: &[[f64; 2]]) -> Observer {
        Observer {
            config,
            cell,
            profile: VolumeFractionProfile::new(cell, config.dh, config.profile_mode),
            velocities: VelocityDistributions::new(config.ux, config.uz, config.speed),
            #[cfg(feature = "analysis")]
            spectrum: Spectrum::new(config.spectrum),
            pair: PairDistribution::new(cell, config.pair),
            bubbles: BubbleTracker::new(config.bubbles, cell, fixed),
            slug: SlugTracker::new(config.slug, cell[2]),
            porosity: Porosity::new(config.porosity, cell, fixed),
            ke: Welford::new(),
            com: Welford::new(),
            last: Row::default(),
        }
    }

    pub fn config(&self) -> &ObserverConfig {
        &self.config
    }

    /// Records the mobile spheres' state at time t (equal spacing in t for the spectrum).
    pub fn record(&mut self, t: f64, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Row {
        let sample = Sample::of(t, pos, vel);
        self.ke.push(sample.kinetic_energy);
        self.com.push(sample.com_height);
        self.profile.record(pos);
        self.velocities.record(vel);
        #[cfg(feature = "analysis")]
        self.spectrum.record(t, vel);
        self.pair.record(pos);
        let n_bubbles = self.bubbles.record(t, pos).len();
        let slug_height = self.slug.record(t, self.profile.last());
        let porosity = self.porosity.record(pos);
        let (h, mode) = (self.config.probe_height, self.config.profile_mode);
        let vf_probe = super::profile::band_fraction(pos, self.cell, h, h + self.config.dh, mode);
        self.last = Row {
            sample,
            ke_mean: self.ke.mean(),
            ke_std: self.ke.std(),
            com_mean: self.com.mean(),
            com_std: self.com.std(),
            vf_probe,
            slug_height,
            porosity,
            bubbles: n_bubbles,
        };
        self.last
    }

    pub fn last(&self) -> Row {
        self.last
    }

    pub fn profile(&self) -> &VolumeFractionProfile {
        &self.profile
    }

    pub fn velocity_distributions(&self) -> &VelocityDistributions {
        &self.velocities
    }

    #[cfg(feature = "analysis")]
    pub fn spectrum(&self) -> &Spectrum {
        &self.spectrum
    }

    pub fn pair_distribution(&self) -> &PairDistribution {
        &self.pair
    }

    pub fn bubbles(&self) -> &BubbleTracker {
        &self.bubbles
    }

    pub fn slug(&self) -> &SlugTracker {
        &self.slug
    }

    pub fn porosity(&self) -> &Porosity {
        &self.porosity
    }

    pub fn kinetic_energy(&self) -> Welford {
        self.ke
    }

    pub fn com_height(&self) -> Welford {
        self.com
    }
}
