//! What the page keeps of a run between frames: bounded ring buffers of the samples, the
//! probe's volume fraction and the trails, the page's own statistics, and the CSV export.
use crate::shared::protocol::FrameHeader;
use std::collections::VecDeque;
use stokesbed::stats::{profile, ObserverConfig, VelocityDistributions, VolumeFractionProfile};
use stokesbed::Sample;

/// Samples kept for the time-series plots and the CSV export.
pub const SERIES_CAP: usize = 20_000;
/// Frames of history drawn as trails.
pub const TRAIL_FRAMES: usize = 14;

/// A FIFO that drops its oldest element beyond `cap`.
#[derive(Clone, Debug)]
pub struct Ring<T> {
    items: VecDeque<T>,
    cap: usize,
}

impl<T> Ring<T> {
    /// Takes its whole capacity at once: a full ring never grows again, and the memory of a long
    /// run stays flat (docs/RELIABILITY.md §Long sessions).
    pub fn new(cap: usize) -> Ring<T> {
        Ring { items: VecDeque::with_capacity(cap), cap }
    }
    pub fn push(&mut self, item: T) {
        if self.items.len() == self.cap {
            self.items.pop_front();
        }
        self.items.push_back(item);
    }
    pub fn clear(&mut self) {
        self.items.clear();
    }
    pub fn len(&self) -> usize {
        self.items.len()
    }
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    pub fn last(&self) -> Option<&T> {
        self.items.back()
    }
    pub fn iter(&self) -> impl Iterator<Item = &T> {
        self.items.iter()
    }
    /// Drops items from the newest end while `newer` says so.
    pub fn drop_newest_while(&mut self, newer: impl Fn(&T) -> bool) {
        while self.items.back().is_some_and(&newer) {
            self.items.pop_back();
        }
    }
}

/// The core's volume-fraction profile and velocity distributions (src/stats), recorded once per
/// frame. The page uses these pieces rather than the whole `Observer`, whose spectra, pair
/// distribution and bubble tracking it does not plot.
#[derive(Clone, Debug)]
pub struct Stats {
    pub profile: VolumeFractionProfile,
    pub velocities: VelocityDistributions,
    config: ObserverConfig,
    cell: [f64; 3],
}

impl Stats {
    pub fn new(probe_height: f64, cell: [f64; 3]) -> Stats {
        let config = ObserverConfig { probe_height, ..ObserverConfig::default() };
        Stats {
            profile: VolumeFractionProfile::new(cell, config.dh, config.profile_mode),
            velocities: VelocityDistributions::new(config.ux, config.uz, config.speed),
            config,
            cell,
        }
    }

    /// Records one frame; returns the volume fraction in the probe slab [h, h + Δh].
    pub fn record(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> f64 {
        self.profile.record(pos);
        self.velocities.record(vel);
        let h = self.config.probe_height;
        profile::band_fraction(pos, self.cell, h, h + self.config.dh, self.config.profile_mode)
    }
}

/// The run's history as the page keeps it.
#[derive(Clone, Debug)]
pub struct History {
    pub series: Ring<Sample>,
    /// (t, volume fraction at the probe height), one per frame.
    pub probe: Ring<(f64, f64)>,
    /// Positions of earlier frames, oldest first.
    pub trails: Ring<Vec<f32>>,
    pub stats: Option<Stats>,
    pub probe_height: f64,
    /// Which mobile spheres the core made cohesive (from the frames that say).
    pub cohesive: Vec<bool>,
}

impl Default for History {
    fn default() -> Self {
        History {
            series: Ring::new(SERIES_CAP),
            probe: Ring::new(SERIES_CAP),
            trails: Ring::new(TRAIL_FRAMES),
            stats: None,
            probe_height: ObserverConfig::default().probe_height,
            cohesive: Vec::new(),
        }
    }
}

fn pairs(v: &[f32]) -> Vec<[f64; 2]> {
    v.chunks_exact(2).map(|p| [p[0] as f64, p[1] as f64]).collect()
}

impl History {
    /// Restarts the statistics (a new configuration or probe height).
    pub fn restart_stats(&mut self, cell: [f64; 3]) {
        self.stats = Some(Stats::new(self.probe_height, cell));
        self.probe.clear();
    }

    /// Takes one frame's samples and state; `previous` is the frame it replaces (for trails).
    pub fn record(&mut self, h: &FrameHeader, positions: &[f32], velocities: &[f32], previous: Option<Vec<f32>>) {
        if h.fresh {
            self.series.clear();
            self.trails.clear();
            self.restart_stats(h.cell);
        }
        if let Some(ix) = &h.cohesive {
            self.cohesive = vec![false; h.n_mobile];
            for &i in ix {
                if let Some(c) = self.cohesive.get_mut(i as usize) {
                    *c = true;
                }
            }
        }
        // A frame without new steps (paused, a value set) re-sends the last state's sample.
        for s in &h.samples {
            if self.series.last().is_none_or(|l| l.t < s.t) {
                self.series.push(*s);
            }
        }
        if let Some(stats) = self.stats.as_mut() {
            let pos = pairs(positions.get(..2 * h.n_mobile).unwrap_or(&[]));
            let vf = stats.record(&pos, &pairs(velocities));
            if self.probe.last().is_none_or(|p| p.0 < h.t) {
                self.probe.push((h.t, vf));
            }
        }
        if let Some(prev) = previous {
            if !h.fresh {
                self.trails.push(prev);
            }
        }
    }

    /// Forgets what came after time `t` (a run resumed from there); the trails start again.
    pub fn truncate_after(&mut self, t: f64) {
        self.series.drop_newest_while(|s| s.t > t);
        self.probe.drop_newest_while(|p| p.0 > t);
        self.trails.clear();
    }

    /// The series as CSV: one row per sample, the probe's volume fraction where a frame ended.
    pub fn csv(&self) -> String {
        let mut out = String::from("t,kinetic_energy,com_height,std_ux,std_uz,std_speed,vf_probe\n");
        let mut probe = self.probe.iter().peekable();
        for s in self.series.iter() {
            while probe.peek().is_some_and(|p| p.0 < s.t - 1e-9) {
                probe.next();
            }
            let vf = match probe.peek() {
                Some(p) if (p.0 - s.t).abs() <= 1e-9 => p.1.to_string(),
                _ => String::new(),
            };
            out.push_str(&format!(
                "{},{},{},{},{},{},{vf}\n",
                s.t, s.kinetic_energy, s.com_height, s.std_ux, s.std_uz, s.std_speed
            ));
        }
        out
    }
}
