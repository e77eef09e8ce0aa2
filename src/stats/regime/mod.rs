//! Regime classification: each window of a run gets exactly one [`Regime`] with the
//! numbers that decided it ([`Evidence`]). Thresholds are named constants; docs/REGIMES.md says
//! where each comes from (literature or measured runs). Needs no spectrum (no `analysis`): slug
//! periodicity is the autocorrelation of h(t) within a window.
//!
//! Fed once per record with the [`Observer`] that has just recorded (its void grid and voids are
//! reused, nothing is rasterised twice) and the mobile spheres' state; it samples every
//! [`SAMPLE_INTERVAL`] time units. Decision order (first match wins): transport, settling,
//! packed, agglomerated, spouting, slugging, channeling, bubbling, homogeneous.
mod measures;
mod window;

use super::Observer;
pub use measures::{clusters, period};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use window::{column_contrast, held_open, median, sample_into, spouting, Acc};

/// Window length in time units a/u_t: 500 steps at the presets' dt = 0.1, long enough for
/// two or more slug periods and several bubble rises through a 50-radius cell.
pub const WINDOW: f64 = 50.0;
/// Time between the classifier's samples (a/u_t): 50 samples per window.
pub const SAMPLE_INTERVAL: f64 = 1.0;
/// Area fraction of a randomly packed bed of equal disks (random close packing in 2-D, ≈ 0.82;
/// Berryman 1983): packed height H_p = N·π/(L1·φ_p), in the x–z plane of the monolayer.
pub const PACKED_AREA_FRACTION: f64 = 0.82;
/// A row of the void grid whose mean area fraction reaches this is inside the bed (half the
/// packed fraction): without any such row there is no bed surface.
pub const DENSE_FRACTION: f64 = 0.5 * PACKED_AREA_FRACTION;
/// A grid cell below this area fraction is void (the same value as the void detector's default).
pub const VOID_FRACTION: f64 = 0.15;
/// Transport: fewer than this fraction of the window's samples have a bed surface.
pub const TRANSPORT_SURFACE: f64 = 0.5;
/// Transport: mean vertical velocity of the mobile spheres above this (u_t): a net upward solids
/// flux, which a bed with a surface cannot carry on average (gas above the terminal velocity).
pub const TRANSPORT_VELOCITY: f64 = 0.1;
/// Settling: mean vertical velocity of the mobile spheres below −this (u_t) over the window
/// (with a floor), in a fall that has gone on since the first window: the bed is still falling
/// onto the distributor.
pub const SETTLING_VELOCITY: f64 = 0.02;
/// Packed: mean kinetic energy per sphere E = ⟨|U|²⟩ below this (u_t²), an rms speed of 0.03 u_t:
/// at rest on the distributor (the ΔP–u* curve below its plateau: the gas is not carrying the bed).
pub const PACKED_KINETIC_ENERGY: f64 = 1e-3;
/// Two spheres belong to one cluster when their gap is below this (radii).
pub const CLUSTER_GAP: f64 = 0.2;
/// Agglomerated (cohesive scenes only): number-weighted mean cluster size Σs²/Σs at least this.
pub const AGGLOMERATE_CLUSTER_SIZE: f64 = 8.0;
/// A still cohesive bed of such clusters whose expansion (h − floor)/(H_p/2) is at least this is
/// an open network that cohesion holds up (voids a bed without cohesion would close, whether or
/// not the gas carries it), not a bed packed on the distributor: beds at rest there stand at
/// 0.9–1.35, the settled cohesive-sedimentation bed at 1.1–1.26, the mixed-cohesive bed frozen on
/// the full R at 1.7–3.0 (docs/REGIMES.md, row 3).
pub const AGGLOMERATE_EXPANSION: f64 = 1.5;
/// Spouting (spout gas only): jet minus annulus mean vertical velocity of spheres at least this (u_t).
pub const SPOUT_VELOCITY_CONTRAST: f64 = 0.2;
/// Spouting with no sphere in the jet: jet minus annulus void fraction (1 − area fraction, inside
/// the bed) at least this.
pub const SPOUT_POROSITY_CONTRAST: f64 = 0.15;
/// Slug onset: a void of equivalent diameter at least this fraction of the cell width L1
/// (bubbles of d_b ≳ 0.6 D are wall-bounded slugs; docs/REGIMES.md).
pub const SLUG_DIAMETER_FRACTION: f64 = 0.6;
/// Slugging: at least this fraction of samples have a void row spanning the whole width inside
/// the bed or a void of at least `SLUG_DIAMETER_FRACTION`·L1.
pub const SLUG_PERSISTENCE: f64 = 0.3;
/// Channeling: over a window, the least dense band `CHANNEL_BAND` wide of the time-averaged
/// column profile (floor to surface) is at least this much less dense than the bed's mean
/// (1 − band/mean): a preferential gas path that persists, not one bubble passing.
pub const CHANNEL_CONTRAST: f64 = 0.15;
/// Width of that band, radii: one sphere diameter.
pub const CHANNEL_BAND: f64 = 2.0;
/// Channeling: the bed keeps at least this area fraction (median column, floor to surface)
/// while it moves: the gas passes through it instead of expanding it.
pub const CHANNEL_BED_FRACTION: f64 = 0.62;
/// Bubbling: at least this many voids per sample on average.
pub const BUBBLE_VOIDS: f64 = 0.3;
/// Autocorrelation peak that counts as a period of h(t).
pub const PERIOD_CORRELATION: f64 = 0.3;

crate::closed_names! {
    /// The regimes the classifier tells apart, kebab-case on the wire.
    pub enum Regime("regime") {
        Packed = "packed",
        Settling = "settling",
        Homogeneous = "homogeneous",
        Bubbling = "bubbling",
        Slugging = "slugging",
        Channeling = "channeling",
        Spouting = "spouting",
        Transport = "transport",
        Agglomerated = "agglomerated",
    }
}

impl Regime {
    /// The label's colour on every map and strip (sRGB): one per label, the same in every plot.
    pub const fn rgb(self) -> [u8; 3] {
        match self {
            Regime::Packed => [90, 90, 90],
            Regime::Settling => [204, 121, 167],
            Regime::Homogeneous => [0, 158, 115],
            Regime::Bubbling => [0, 114, 178],
            Regime::Slugging => [240, 228, 66],
            Regime::Channeling => [170, 30, 30],
            Regime::Spouting => [230, 159, 0],
            Regime::Transport => [140, 86, 75],
            Regime::Agglomerated => [148, 103, 189],
        }
    }
}

/// A map cell's colour: `rgb` faded towards white by the agreement (0.25 + 0.75 · agreement of
/// full strength; full without one). map.png and the page's map panel both draw with it.
pub fn faded(rgb: [u8; 3], agreement: Option<f64>) -> [u8; 3] {
    let a = 0.25 + 0.75 * agreement.unwrap_or(1.0).clamp(0.0, 1.0);
    rgb.map(|x| (255.0 - a * (255.0 - x as f64)).round() as u8)
}

/// The numbers of one window (means over its samples unless said otherwise).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Evidence {
    pub samples: usize,
    /// E = ⟨|U|²⟩ (u_t²).
    pub kinetic_energy: f64,
    pub com_height: f64,
    /// Mean vertical velocity of the mobile spheres (u_t).
    pub mean_uz: f64,
    /// Packed height H_p = N·π/(L1·φ_p) (radii).
    pub packed_height: f64,
    /// (h − floor)/(H_p/2): 1 for a packed bed, larger when expanded; None without a floor.
    pub expansion: Option<f64>,
    /// Fraction of samples with a bed surface (a grid row at least `DENSE_FRACTION`).
    pub surface: f64,
    /// Voids per sample (the void detector's count).
    pub voids: f64,
    /// Largest void diameter over the window, and over the cell width L1.
    pub void_diameter_max: f64,
    pub void_diameter_over_width: f64,
    /// Mean rise velocity of tracked voids (None: none tracked).
    pub void_rise_velocity: Option<f64>,
    /// Fraction of samples with a void row spanning the width inside the bed (slug).
    pub spanning: f64,
    /// Fraction of samples with a void at least `SLUG_DIAMETER_FRACTION`·L1 across.
    pub wide_void: f64,
    /// Column contrast of the window's time-averaged bed (floor to surface): 1 − (least dense
    /// `CHANNEL_BAND`-wide band)/(mean). 0 without a distributor.
    pub channel: f64,
    /// Median over columns of the bed's area fraction from floor to surface over the window, so
    /// a channel does not lower it (None: no floor).
    pub bed_fraction: Option<f64>,
    /// Period of h(t) by autocorrelation (None: no peak above `PERIOD_CORRELATION`).
    pub period: Option<f64>,
    /// Spout gas only: mean u_z of spheres in the jet band and in the annulus, and void
    /// fractions of the bed there.
    pub jet_uz: Option<f64>,
    pub annulus_uz: Option<f64>,
    pub jet_porosity: Option<f64>,
    pub annulus_porosity: Option<f64>,
    /// Cohesive scenes only: Σs²/Σs of contact clusters and the largest cluster over N.
    pub cluster_size: Option<f64>,
    pub largest_cluster: Option<f64>,
}

/// One classified window [t_start, t_end].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WindowLabel {
    pub index: usize,
    pub t_start: f64,
    pub t_end: f64,
    pub label: Regime,
    pub evidence: Evidence,
}

/// A run's label: majority of its second half's windows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegimeSummary {
    pub label: Regime,
    /// Fraction of the second half's windows with `label`.
    pub agreement: f64,
    pub evidence: RunEvidence,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunEvidence {
    pub window: f64,
    /// Windows counted (second half), from this time on.
    pub windows: usize,
    pub t_from: f64,
    pub counts: BTreeMap<Regime, usize>,
    /// The evidence of the last counted window with the label.
    #[serde(flatten)]
    pub last: Evidence,
}

/// The run's label from its windows: those in the second half (index ≥ n/2 of the windows at
/// least half a window long), majority label, ties to the label seen last.
pub fn summarize(windows: &[WindowLabel], window: f64) -> Option<RegimeSummary> {
    let full: Vec<&WindowLabel> = windows.iter().filter(|w| w.t_end - w.t_start >= 0.5 * window - 1e-9).collect();
    let pool: Vec<&WindowLabel> = if full.is_empty() { windows.iter().collect() } else { full };
    let half = &pool[pool.len() / 2..];
    let last = half.last()?;
    let mut counts = BTreeMap::new();
    for w in half {
        *counts.entry(w.label).or_insert(0usize) += 1;
    }
    let best = *counts.values().max()?;
    let label = half.iter().rev().find(|w| counts[&w.label] == best)?.label;
    let evidence = half.iter().rev().find(|w| w.label == label).unwrap_or(last).evidence.clone();
    Some(RegimeSummary {
        label,
        agreement: best as f64 / half.len() as f64,
        evidence: RunEvidence { window, windows: half.len(), t_from: half[0].t_start, counts, last: evidence },
    })
}

/// What the classifier needs to know of a bed (built from a scene by `Scene::bed`): the cell,
/// the top of the fixed spheres (none without them: the cell has no floor), the spout's width
/// when the gas is a spout, and whether a cohesive force acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bed {
    pub cell: [f64; 3],
    pub floor: Option<f64>,
    pub spout_width: Option<f64>,
    pub cohesive: bool,
}

/// Streams records into labelled windows (see the module doc).
#[derive(Clone, Debug)]
pub struct RegimeClassifier {
    bed: Bed,
    window: f64,
    t0: f64,
    current: Option<(usize, Acc)>,
    next_sample: f64,
    windows: Vec<WindowLabel>,
}

impl RegimeClassifier {
    /// For a run of `bed` from time `t0`, windows of [`WINDOW`].
    pub fn new(bed: Bed, t0: f64) -> Self {
        Self::with_window(bed, t0, WINDOW)
    }

    pub fn with_window(bed: Bed, t0: f64, window: f64) -> Self {
        RegimeClassifier { bed, window, t0, current: None, next_sample: f64::NEG_INFINITY, windows: Vec::new() }
    }

    pub fn window(&self) -> f64 {
        self.window
    }

    /// Index of the window time t falls in.
    pub fn window_of(&self, t: f64) -> usize {
        ((t - self.t0) / self.window + 1e-9).floor().max(0.0) as usize
    }

    /// The windows closed so far.
    pub fn windows(&self) -> &[WindowLabel] {
        &self.windows
    }

    pub fn summary(&self) -> Option<RegimeSummary> {
        summarize(&self.windows, self.window)
    }

    /// Takes the record `obs` has just made of `pos`, `vel` (mobile spheres). Returns the window
    /// this record closed (the record itself belongs to the next one).
    pub fn record(&mut self, obs: &Observer, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Option<WindowLabel> {
        let t = obs.last().sample.t;
        let k = self.window_of(t);
        let closed = match &self.current {
            Some((i, _)) if *i != k => self.finish(),
            _ => None,
        };
        let acc = &mut self.current.get_or_insert_with(|| (k, Acc { t_start: t, ..Acc::default() })).1;
        acc.t_end = t;
        if t + 1e-9 >= self.next_sample {
            self.next_sample = t + SAMPLE_INTERVAL;
            let sample = obs.last().sample;
            let bed = self.bed;
            let acc = &mut self.current.as_mut().expect("window").1;
            sample_into(acc, &sample, obs, pos, vel, &bed);
        }
        closed
    }

    /// Closes the current window (end of run); returns it.
    pub fn finish(&mut self) -> Option<WindowLabel> {
        let (index, acc) = self.current.take()?;
        let (label, evidence) = self.decide(&acc);
        let w = WindowLabel { index, t_start: acc.t_start, t_end: acc.t_end, label, evidence };
        self.windows.push(w.clone());
        Some(w)
    }

    fn decide(&self, a: &Acc) -> (Regime, Evidence) {
        let s = a.n.max(1) as f64;
        let packed_height = self.packed_height(a.mobile as f64);
        let com = a.h.iter().sum::<f64>() / s;
        let mean = |p: (f64, usize)| (p.1 > 0).then(|| p.0 / p.1 as f64);
        let e = Evidence {
            samples: a.n,
            kinetic_energy: a.ke / s,
            com_height: com,
            mean_uz: a.uz / s,
            packed_height,
            expansion: self.bed.floor.map(|f| (com - f) / (0.5 * packed_height)),
            surface: a.surface as f64 / s,
            voids: a.voids as f64 / s,
            void_diameter_max: a.d_max,
            void_diameter_over_width: a.d_max / self.bed.cell[0],
            void_rise_velocity: mean(a.rise),
            spanning: a.spanning as f64 / s,
            wide_void: a.wide as f64 / s,
            channel: column_contrast(&a.columns.0, self.bed.cell[0]),
            bed_fraction: (a.columns.1 > 0).then(|| median(&a.columns.0) / a.columns.1 as f64),
            period: period(&a.h, SAMPLE_INTERVAL),
            jet_uz: mean(a.jet[0]),
            annulus_uz: mean(a.jet[1]),
            jet_porosity: mean(a.por[0]),
            annulus_porosity: mean(a.por[1]),
            cluster_size: self.bed.cohesive.then(|| a.clusters.0 / s),
            largest_cluster: self.bed.cohesive.then(|| a.clusters.1 / s),
        };
        let slug = a.slug as f64 / s;
        let label = if e.surface < TRANSPORT_SURFACE || e.mean_uz > TRANSPORT_VELOCITY {
            Regime::Transport
        } else if self.bed.floor.is_some() && e.mean_uz < -SETTLING_VELOCITY && self.still_settling() {
            Regime::Settling
        } else if e.kinetic_energy < PACKED_KINETIC_ENERGY && !held_open(&e) {
            Regime::Packed
        } else if e.cluster_size.is_some_and(|c| c >= AGGLOMERATE_CLUSTER_SIZE) {
            Regime::Agglomerated
        } else if spouting(&e) {
            Regime::Spouting
        } else if slug >= SLUG_PERSISTENCE {
            Regime::Slugging
        } else if e.channel >= CHANNEL_CONTRAST && e.bed_fraction.is_some_and(|f| f >= CHANNEL_BED_FRACTION) {
            Regime::Channeling
        } else if e.voids >= BUBBLE_VOIDS {
            Regime::Bubbling
        } else {
            Regime::Homogeneous
        };
        (label, e)
    }

    /// Settling is the transient of a start (or a change of settings, which starts the windows
    /// again): a fall that goes on from the first window. A falling window after any other label
    /// is one phase of a steady bed's cycle (a bubble's wake, a slug's collapse), not settling.
    fn still_settling(&self) -> bool {
        self.windows.last().is_none_or(|w| w.label == Regime::Settling)
    }

    fn packed_height(&self, n: f64) -> f64 {
        n * std::f64::consts::PI / (self.bed.cell[0] * PACKED_AREA_FRACTION)
    }
}
