//! Regime classification: each window of a run gets exactly one [`Regime`] with the
//! numbers that decided it ([`Evidence`]). Thresholds are named constants; docs/REGIMES.md says
//! where each comes from (literature or measured runs). Needs no spectrum (no `analysis`): slug
//! periodicity is the autocorrelation of h(t) within a window.
//!
//! Fed once per record with the [`Observer`] that has just recorded (its void grid and voids are
//! reused, nothing is rasterised twice) and the mobile spheres' state; it samples every
//! [`SAMPLE_INTERVAL`] time units. Decision order (first match wins): transport, settling,
//! packed, agglomerated, spouting, slugging, channeling, bubbling, homogeneous.
use super::{Observer, Sample};
use crate::cell::min_image;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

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

/// The regimes the classifier tells apart, kebab-case on the wire.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    Packed,
    Settling,
    Homogeneous,
    Bubbling,
    Slugging,
    Channeling,
    Spouting,
    Transport,
    Agglomerated,
}

impl Regime {
    pub const ALL: [Regime; 9] = [
        Regime::Packed,
        Regime::Settling,
        Regime::Homogeneous,
        Regime::Bubbling,
        Regime::Slugging,
        Regime::Channeling,
        Regime::Spouting,
        Regime::Transport,
        Regime::Agglomerated,
    ];

    /// The kebab-case name (as in JSON and series.csv).
    pub fn name(self) -> &'static str {
        match self {
            Regime::Packed => "packed",
            Regime::Settling => "settling",
            Regime::Homogeneous => "homogeneous",
            Regime::Bubbling => "bubbling",
            Regime::Slugging => "slugging",
            Regime::Channeling => "channeling",
            Regime::Spouting => "spouting",
            Regime::Transport => "transport",
            Regime::Agglomerated => "agglomerated",
        }
    }

    /// The label with this name.
    pub fn parse(name: &str) -> Option<Regime> {
        Regime::ALL.into_iter().find(|r| r.name() == name)
    }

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

/// Running sums of one window.
#[derive(Clone, Debug, Default)]
struct Acc {
    t_start: f64,
    t_end: f64,
    n: usize,
    ke: f64,
    uz: f64,
    h: Vec<f64>,
    surface: usize,
    voids: usize,
    d_max: f64,
    rise: (f64, usize),
    spanning: usize,
    wide: usize,
    slug: usize,
    /// Sums of the column profile (fine columns) and the samples in them.
    columns: (Vec<f64>, usize),
    jet: [(f64, usize); 2],
    por: [(f64, usize); 2],
    mobile: usize,
    /// Sums of Σs²/Σs and of the largest cluster's fraction.
    clusters: (f64, f64),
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
        } else if e.kinetic_energy < PACKED_KINETIC_ENERGY {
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

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// 1 − (least dense `CHANNEL_BAND`-wide band)/(mean) of a column profile (periodic in x).
fn column_contrast(sums: &[f64], width: f64) -> f64 {
    let n = sums.len();
    let mean = sums.iter().sum::<f64>() / n.max(1) as f64;
    if n == 0 || mean <= 0.0 {
        return 0.0;
    }
    let k = ((CHANNEL_BAND / width * n as f64).round() as usize).clamp(1, n);
    let least = (0..n).map(|i| (0..k).map(|j| sums[(i + j) % n]).sum::<f64>() / k as f64).fold(f64::INFINITY, f64::min);
    1.0 - least / mean
}

/// The spouted bed's circulation (spheres up the jet, down the annulus, by at least
/// `SPOUT_VELOCITY_CONTRAST`); with no sphere in the jet, an open jet: its void-fraction contrast.
fn spouting(e: &Evidence) -> bool {
    match (e.jet_uz, e.annulus_uz, e.jet_porosity, e.annulus_porosity) {
        (Some(j), Some(a), _, _) => j > 0.0 && a <= 0.0 && j - a >= SPOUT_VELOCITY_CONTRAST,
        (None, _, Some(jp), Some(ap)) => jp - ap >= SPOUT_POROSITY_CONTRAST,
        _ => false,
    }
}

fn sample_into(acc: &mut Acc, sample: &Sample, obs: &Observer, pos: &[[f64; 2]], vel: &[[f64; 2]], bed: &Bed) {
    let Bed { cell, floor, spout_width, cohesive } = *bed;
    acc.n += 1;
    acc.ke += sample.kinetic_energy;
    acc.uz += vel.iter().map(|v| v[1]).sum::<f64>() / vel.len().max(1) as f64;
    acc.h.push(if floor.is_some() { sample.com_height } else { obs.last().slug_height });
    acc.mobile = pos.len();
    let voids = obs.bubbles().bubbles();
    acc.voids += voids.len();
    let wide = voids.iter().any(|b| b.diameter >= SLUG_DIAMETER_FRACTION * cell[0]);
    acc.wide += usize::from(wide);
    for b in voids {
        acc.d_max = acc.d_max.max(b.diameter);
        if b.rise_velocity.is_finite() {
            acc.rise.0 += b.rise_velocity;
            acc.rise.1 += 1;
        }
    }
    let (n, h) = obs.bubbles().grid();
    let grid = Grid { frac: obs.bubbles().area_fraction(), nx: n[0], nz: n[1] };
    let r0 = floor.map_or(0, |f| ((f / h[1]).ceil() as usize).min(grid.nz));
    let surface = grid.surface(r0);
    if let Some(top) = surface {
        acc.surface += 1;
        let spanning = grid.spanning(r0, top, floor.is_none());
        acc.spanning += usize::from(spanning);
        acc.slug += usize::from(spanning || wide);
        if let Some(f) = floor {
            let profile = obs.bubbles().column_fractions(f, (top + 1) as f64 * h[1]);
            let sums = &mut acc.columns.0;
            sums.resize(profile.len(), 0.0);
            sums.iter_mut().zip(&profile).for_each(|(s, p)| *s += p);
            acc.columns.1 += 1;
        }
        if let Some(width) = spout_width {
            let jet = |x: f64| (x - 0.5 * cell[0]).abs() < 0.5 * width;
            for (p, v) in pos.iter().zip(vel) {
                if floor.is_none_or(|f| p[1] >= f) && p[1] <= (top + 1) as f64 * h[1] {
                    let k = usize::from(!jet(p[0]));
                    acc.jet[k].0 += v[1];
                    acc.jet[k].1 += 1;
                }
            }
            for k in 0..2 {
                let cols: Vec<usize> = (0..grid.nx).filter(|&i| jet((i as f64 + 0.5) * h[0]) == (k == 0)).collect();
                if !cols.is_empty() && top >= r0 {
                    let cells = cols.len() * (top + 1 - r0);
                    let filled: f64 =
                        (r0..=top).flat_map(|r| cols.iter().map(move |&i| (r, i))).map(|(r, i)| grid.at(r, i)).sum();
                    acc.por[k].0 += 1.0 - filled / cells as f64;
                    acc.por[k].1 += 1;
                }
            }
        }
    }
    if cohesive {
        let (mean, largest) = clusters(pos, cell, floor.is_none());
        acc.clusters.0 += mean;
        acc.clusters.1 += largest;
    }
}

/// The void detector's coarse grid of area fractions, rows from the bottom.
struct Grid<'a> {
    frac: &'a [f64],
    nx: usize,
    nz: usize,
}

impl Grid<'_> {
    fn at(&self, r: usize, i: usize) -> f64 {
        self.frac[r * self.nx + i]
    }

    fn row_mean(&self, r: usize) -> f64 {
        (0..self.nx).map(|i| self.at(r, i)).sum::<f64>() / self.nx as f64
    }

    /// Highest row from `r0` up whose mean area fraction reaches `DENSE_FRACTION`.
    fn surface(&self, r0: usize) -> Option<usize> {
        (r0..self.nz).rev().find(|&r| self.row_mean(r) >= DENSE_FRACTION)
    }

    /// A row of void cells across the whole width below the surface (any row when z wraps:
    /// then it lies between dense parts of the periodic column).
    fn spanning(&self, r0: usize, top: usize, wraps: bool) -> bool {
        let rows = if wraps { 0..self.nz } else { r0..top };
        rows.into_iter().any(|r| (0..self.nx).all(|i| self.at(r, i) < VOID_FRACTION))
    }
}

/// Contact clusters (gap < `CLUSTER_GAP`, periodic in x, and in z when `wrap_z`) by union–find
/// over all pairs: the number-weighted mean size Σs²/Σs and the largest cluster over N.
pub fn clusters(pos: &[[f64; 2]], cell: [f64; 3], wrap_z: bool) -> (f64, f64) {
    let n = pos.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let reach = (2.0 + CLUSTER_GAP) * (2.0 + CLUSTER_GAP);
    for i in 0..n {
        for j in i + 1..n {
            let dx = min_image(pos[i][0] - pos[j][0], cell[0]);
            let dz = pos[i][1] - pos[j][1];
            let dz = if wrap_z { min_image(dz, cell[2]) } else { dz };
            if dx * dx + dz * dz < reach {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a] = b;
            }
        }
    }
    let mut size = vec![0usize; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        size[r] += 1;
    }
    let largest = size.iter().copied().max().unwrap_or(0);
    (size.iter().map(|&s| (s * s) as f64).sum::<f64>() / n as f64, largest as f64 / n as f64)
}

/// First autocorrelation maximum after the first zero crossing, if above `PERIOD_CORRELATION`:
/// its lag × `dt`. Needs at least two periods in the series.
pub fn period(h: &[f64], dt: f64) -> Option<f64> {
    let n = h.len();
    if n < 8 {
        return None;
    }
    let m = h.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = h.iter().map(|v| v - m).collect();
    let c0: f64 = d.iter().map(|v| v * v).sum();
    if c0 <= 1e-12 * n as f64 {
        return None;
    }
    let ac: Vec<f64> = (0..=n / 2).map(|k| (0..n - k).map(|i| d[i] * d[i + k]).sum::<f64>() / c0).collect();
    let zero = ac.iter().position(|&c| c < 0.0)?;
    let (lag, &best) = ac.iter().enumerate().skip(zero).max_by(|a, b| a.1.total_cmp(b.1))?;
    (best >= PERIOD_CORRELATION && lag < ac.len() - 1).then_some(lag as f64 * dt)
}
