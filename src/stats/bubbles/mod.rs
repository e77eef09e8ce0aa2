//! Bubble (void) detection with size and rise velocity (article §§5, 7: bubble sizes of about 18
//! and 12 radii near the distributor, rise velocities against models).
//!
//! Per record: (1) a fine grid of spacing about [`FINE_SPACING`] covers the x–z plane (periodic);
//! a point is a void core if no disk of radius 1 (mobile or fixed) comes within `clearance` of it,
//! i.e. no centre lies within 1 + `clearance`. (2) Cores are joined into 4-connected components,
//! periodic in x: one void each. (3) Its extent is the opening of its cores (every point within
//! `clearance` of one: the free area between the spheres), which gives its centroid, whether it
//! spans the width (its points cover every column of the cell, [`Bubble::spans_width`]: a slug)
//! and `cells`. (4) Its area is two-phase (two_phase.rs): the room the spheres missing around it
//! would take in the dense phase; D = 2√(area/π). With a bed floor (`base`, by default the top of
//! the fixed spheres) points below it are never void, z does not wrap, the bed surface is the top
//! of the highest coarse row (cells of about `grid` radii, area fraction rasterised with
//! `subsamples`² points per cell) whose mean area fraction reaches `surface_fraction`, and a
//! component whose cores reach above it (or the top of the cell) is open to the freeboard (a burst
//! bubble) and dropped. Without a floor (no fixed spheres, no `base`) z wraps and every component
//! is a void. Voids under `min_diameter` are dropped. Calibration: tests/core/voids.rs, hexagonal
//! and random packings at area fractions 0.5–0.75 with a hole of known diameter, tabulated in
//! docs/REPRODUCTION.md §Void detector and porosity definitions.
//! Tracking: bubbles of consecutive records are paired greedily by nearest centroid (minimum
//! image, ≤ `match_radius`); rise velocity = Δz/Δt per record and, over a track, since its birth.
//! Distributions: diameters of all voids, and the largest void of each record
//! ([`BubbleTracker::size_distribution`], [`BubbleTracker::largest_distribution`]).
mod two_phase;

use super::{csv, running::Welford, Histogram, HistogramConfig};
use crate::cell::min_image;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use two_phase::Candidate;

/// One void of one configuration, before it is matched to a tracked bubble.
#[derive(Clone, Copy, Debug)]
struct Void {
    /// Eligible grid points of its opening.
    cells: usize,
    /// Two-phase area (`two_phase`).
    area: f64,
    /// Centroid.
    x: f64,
    z: f64,
    /// Its opening covers every column: a slug.
    spans_width: bool,
}

pub use two_phase::{MARGIN, SHELL};

/// Target spacing of the void grid in radii (adjusted to tile the cell). An area on the grid is
/// quantised to about ±πD·h/4 (half a point along its rim), a relative diameter error ≤ h/(2D):
/// 2 % at D = 6 with h = 0.25, while a record of the presets' 17.5 × 50 cell costs 14 000 points.
pub const FINE_SPACING: f64 = 0.25;

/// Default `clearance` (radii of free gap around a void core). A core must lie ≥ 1 + clearance
/// from every centre. The deepest interstice of a hexagonal packing of area fraction φ lies
/// s/√3 − 1 from the surfaces (s = (2π/(√3 φ))^½): 0.10 at φ 0.75, 0.26 at 0.6, 0.47 at 0.5, and
/// random packings at 0.5 leave gaps to about 1 (measured, tests/core/voids.rs), so 1.5 finds no
/// void in a bed of area fraction ≥ 0.5 while a hole of D = 4 still holds a core (radius 0.5).
/// Larger clearances lose the small voids; smaller ones let interstices merge into voids.
pub const CLEARANCE: f64 = 1.5;

/// Default `min_diameter`: voids below 4 radii (room for fewer than 4 spheres) are interstices,
/// not bubbles.
pub const MIN_DIAMETER: f64 = 4.0;

/// Bin width (radii) of the void-size distributions.
pub const SIZE_BIN: f64 = 1.0;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BubbleConfig {
    /// Target coarse cell size in radii (adjusted to tile the cell), for the area fraction and the
    /// bed surface.
    pub grid: f64,
    /// Fine raster points per coarse cell side.
    pub subsamples: usize,
    /// Target void-grid spacing in radii ([`FINE_SPACING`]).
    pub spacing: f64,
    /// Free gap around a void core, in radii ([`CLEARANCE`]).
    pub clearance: f64,
    /// A row with at least this mean area fraction is inside the bed.
    pub surface_fraction: f64,
    /// Bed floor; `None`: top of the fixed spheres, or no floor (periodic z) without fixed spheres.
    pub base: Option<f64>,
    /// Largest centroid displacement between records that continues a track.
    pub match_radius: f64,
    /// Smallest void kept, equivalent diameter in radii ([`MIN_DIAMETER`]).
    pub min_diameter: f64,
    /// Two-phase size: margin around the void's free area, and the rows either side of it where
    /// the dense phase is measured ([`MARGIN`], [`SHELL`]).
    pub margin: f64,
    pub shell: f64,
}

impl Default for BubbleConfig {
    fn default() -> Self {
        BubbleConfig {
            grid: 2.5,
            subsamples: 8,
            spacing: FINE_SPACING,
            clearance: CLEARANCE,
            surface_fraction: 0.3,
            base: None,
            match_radius: 5.0,
            min_diameter: MIN_DIAMETER,
            margin: MARGIN,
            shell: SHELL,
        }
    }
}

/// One detected void.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bubble {
    /// Track identity, kept while the bubble is matched from record to record.
    pub id: u64,
    /// Two-phase area in radii² (two_phase.rs).
    pub area: f64,
    /// Equivalent diameter 2√(area/π) in radii.
    pub diameter: f64,
    /// Centroid, wrapped into the cell.
    pub x: f64,
    pub z: f64,
    /// Void-grid points of the free area (the opened cores).
    pub cells: usize,
    /// The void covers every column of the cell (connected across the width: a slug).
    pub spans_width: bool,
    /// Records since the track began (0: new).
    pub age: u64,
    /// Δz/Δt since the previous record (NaN for a new track).
    pub rise_velocity: f64,
    /// (z − z_birth)/(t − t_birth) along the track, z unwrapped (NaN for a new track).
    pub track_velocity: f64,
}

#[derive(Clone, Copy, Debug)]
struct Track {
    t_birth: f64,
    z_birth: f64,
    z: f64,
}

#[derive(Clone, Debug)]
pub struct BubbleTracker {
    config: BubbleConfig,
    cell: [f64; 3],
    fixed: Vec<[f64; 2]>,
    base: Option<f64>,
    n: [usize; 2],
    fine: Vec<bool>,
    frac: Vec<f64>,
    /// Void grid [columns, rows], its cores, component labels, unwrapped coordinates and owners.
    nv: [usize; 2],
    core: Vec<bool>,
    /// Void-grid points inside a sphere, and the stamps of the two-phase regions.
    solid: Vec<bool>,
    stamp: Vec<u64>,
    generation: u64,
    label: Vec<usize>,
    unwrapped: Vec<[i64; 2]>,
    owner: Vec<usize>,
    bubbles: Vec<Bubble>,
    tracks: Vec<Track>,
    t_last: Option<f64>,
    next_id: u64,
    diameter: Welford,
    rise: Welford,
    track_velocity: Welford,
    /// Per coarse row of the centroid: diameter and rise velocity.
    by_row: Vec<[Welford; 2]>,
    sizes: Histogram,
    largest: Histogram,
    largest_stats: Welford,
    records: u64,
}

impl BubbleTracker {
    pub fn new(config: BubbleConfig, cell: [f64; 3], fixed: &[[f64; 2]]) -> Self {
        let n = [super::bin_count(cell[0], config.grid), super::bin_count(cell[2], config.grid)];
        let s = config.subsamples.max(1);
        let config = BubbleConfig { subsamples: s, ..config };
        let top = fixed.iter().map(|p| p[1] + 1.0).fold(f64::NEG_INFINITY, f64::max);
        let base = config.base.or(if fixed.is_empty() { None } else { Some(top) });
        let nv = [super::bin_count(cell[0], config.spacing), super::bin_count(cell[2], config.spacing)];
        // Bins of SIZE_BIN up to the diameter of a void as large as the cell.
        let bins = ((2.0 * (cell[0] * cell[2] / PI).sqrt() / SIZE_BIN).ceil() as usize).max(1);
        let sizes = HistogramConfig { lo: 0.0, hi: SIZE_BIN * bins as f64, bins };
        BubbleTracker {
            config,
            cell,
            fixed: fixed.to_vec(),
            base,
            n,
            fine: vec![false; n[0] * n[1] * s * s],
            frac: vec![0.0; n[0] * n[1]],
            nv,
            core: vec![false; nv[0] * nv[1]],
            solid: vec![false; nv[0] * nv[1]],
            stamp: vec![0; nv[0] * nv[1]],
            generation: 0,
            label: vec![usize::MAX; nv[0] * nv[1]],
            unwrapped: vec![[0; 2]; nv[0] * nv[1]],
            owner: vec![usize::MAX; nv[0] * nv[1]],
            bubbles: Vec::new(),
            tracks: Vec::new(),
            t_last: None,
            next_id: 0,
            diameter: Welford::new(),
            rise: Welford::new(),
            track_velocity: Welford::new(),
            by_row: vec![[Welford::new(); 2]; n[1]],
            sizes: Histogram::new(sizes),
            largest: Histogram::new(sizes),
            largest_stats: Welford::new(),
            records: 0,
        }
    }

    /// Coarse grid size [columns, rows] and cell size [hx, hz].
    pub fn grid(&self) -> ([usize; 2], [f64; 2]) {
        (self.n, [self.cell[0] / self.n[0] as f64, self.cell[2] / self.n[1] as f64])
    }

    /// Area fraction of each coarse cell of the last record, row-major from the bottom row.
    pub fn area_fraction(&self) -> &[f64] {
        &self.frac
    }

    fn rasterise(&mut self, pos: &[[f64; 2]]) {
        let s = self.config.subsamples;
        let f = [self.n[0] * s, self.n[1] * s];
        let l = [self.cell[0], self.cell[2]];
        let h = [l[0] / f[0] as f64, l[1] / f[1] as f64];
        self.fine.iter_mut().for_each(|b| *b = false);
        for p in pos.iter().chain(&self.fixed) {
            let c = [p[0].rem_euclid(l[0]), p[1].rem_euclid(l[1])];
            let lo = |d: usize| ((c[d] - 1.0) / h[d] - 0.5).ceil() as i64;
            let hi = |d: usize| ((c[d] + 1.0) / h[d] - 0.5).floor() as i64;
            for k in lo(1)..=hi(1) {
                let dz = (k as f64 + 0.5) * h[1] - c[1];
                for i in lo(0)..=hi(0) {
                    let dx = (i as f64 + 0.5) * h[0] - c[0];
                    if dx * dx + dz * dz <= 1.0 {
                        let (ii, kk) = (i.rem_euclid(f[0] as i64) as usize, k.rem_euclid(f[1] as i64) as usize);
                        self.fine[kk * f[0] + ii] = true;
                    }
                }
            }
        }
        for r in 0..self.n[1] {
            for c in 0..self.n[0] {
                let mut covered = 0usize;
                for k in r * s..(r + 1) * s {
                    covered += self.fine[k * f[0] + c * s..k * f[0] + (c + 1) * s].iter().filter(|&&b| b).count();
                }
                self.frac[r * self.n[0] + c] = covered as f64 / (s * s) as f64;
            }
        }
    }

    /// Area fraction of each fine raster column (`subsamples` per coarse cell) between heights
    /// `z0` and `z1` in the last record: the bed's column profile.
    pub fn column_fractions(&self, z0: f64, z1: f64) -> Vec<f64> {
        let s = self.config.subsamples;
        let f = [self.n[0] * s, self.n[1] * s];
        let hz = self.cell[2] / f[1] as f64;
        let rows: Vec<usize> = (0..f[1]).filter(|&k| (z0..z1).contains(&((k as f64 + 0.5) * hz))).collect();
        let covered = |i: usize| rows.iter().filter(|&&k| self.fine[k * f[0] + i]).count();
        (0..f[0]).map(|i| covered(i) as f64 / rows.len().max(1) as f64).collect()
    }

    /// Void-grid spacing [hx, hz].
    fn void_spacing(&self) -> [f64; 2] {
        [self.cell[0] / self.nv[0] as f64, self.cell[2] / self.nv[1] as f64]
    }

    /// Grid offsets within `r` radii of the origin.
    fn disk(&self, r: f64) -> Vec<[i64; 2]> {
        let [hx, hz] = self.void_spacing();
        let (rx, rz) = ((r / hx) as i64, (r / hz) as i64);
        (-rz..=rz)
            .flat_map(|k| (-rx..=rx).map(move |i| [i, k]))
            .filter(|&[i, k]| (i as f64 * hx).powi(2) + (k as f64 * hz).powi(2) <= r * r + 1e-9)
            .collect()
    }

    /// Marks the void cores: eligible points ≥ 1 + clearance from every centre (periodic).
    fn erode(&mut self, pos: &[[f64; 2]]) {
        let [nx, nz] = self.nv;
        let h = self.void_spacing();
        let l = [self.cell[0], self.cell[2]];
        let r = 1.0 + self.config.clearance;
        let base = self.base;
        for (i, c) in self.core.iter_mut().enumerate() {
            *c = base.is_none_or(|b| ((i / nx) as f64 + 0.5) * h[1] >= b);
        }
        self.solid.iter_mut().for_each(|s| *s = false);
        for p in pos.iter().chain(&self.fixed) {
            let c = [p[0].rem_euclid(l[0]), p[1].rem_euclid(l[1])];
            let lo = |d: usize| ((c[d] - r) / h[d] - 0.5).ceil() as i64;
            let hi = |d: usize| ((c[d] + r) / h[d] - 0.5).floor() as i64;
            for k in lo(1)..=hi(1) {
                let dz = (k as f64 + 0.5) * h[1] - c[1];
                let kk = k.rem_euclid(nz as i64) as usize;
                for i in lo(0)..=hi(0) {
                    let dx = (i as f64 + 0.5) * h[0] - c[0];
                    let (d2, j) = (dx * dx + dz * dz, kk * nx + i.rem_euclid(nx as i64) as usize);
                    if d2 < r * r {
                        self.core[j] = false;
                    }
                    if d2 < 1.0 {
                        self.solid[j] = true;
                    }
                }
            }
        }
    }

    /// Voids of one configuration, unmatched.
    fn detect(&mut self, pos: &[[f64; 2]]) -> Vec<Void> {
        self.rasterise(pos);
        let [cx, cz] = self.n;
        let ([_, _], [_, hcz]) = self.grid();
        // Bed surface: the top of the highest eligible coarse row dense enough (bed mode only).
        let top = if let Some(b) = self.base {
            match (0..cz).rev().find(|&r| {
                (r as f64 + 0.5) * hcz >= b
                    && self.frac[r * cx..(r + 1) * cx].iter().sum::<f64>() / cx as f64 >= self.config.surface_fraction
            }) {
                Some(r) => (r + 1) as f64 * hcz,
                None => return Vec::new(),
            }
        } else {
            f64::INFINITY
        };
        self.erode(pos);
        let [nx, nz] = self.nv;
        let [hx, hz] = self.void_spacing();
        let wrap_z = self.base.is_none();
        let stencil = self.disk(self.config.clearance);
        self.label.iter_mut().for_each(|l| *l = usize::MAX);
        self.owner.iter_mut().for_each(|l| *l = usize::MAX);
        let mut found = Vec::new();
        let (mut stack, mut members) = (Vec::new(), Vec::new());
        let mut columns = vec![usize::MAX; nx];
        for seed in 0..nx * nz {
            if !self.core[seed] || self.label[seed] != usize::MAX {
                continue;
            }
            self.label[seed] = seed;
            self.unwrapped[seed] = [(seed % nx) as i64, (seed / nx) as i64];
            stack.push(seed);
            members.clear();
            let mut open = false;
            while let Some(i) = stack.pop() {
                let (c, r) = (i % nx, i / nx);
                let u = self.unwrapped[i];
                members.push(i);
                open |= !wrap_z && ((r as f64 + 0.5) * hz > top || r + 1 == nz);
                let mut next = [None; 4];
                next[0] = Some(([(c + nx - 1) % nx, r], [-1, 0]));
                next[1] = Some(([(c + 1) % nx, r], [1, 0]));
                if r > 0 || wrap_z {
                    next[2] = Some(([c, (r + nz - 1) % nz], [0, -1]));
                }
                if r + 1 < nz || wrap_z {
                    next[3] = Some(([c, (r + 1) % nz], [0, 1]));
                }
                for ([cj, rj], d) in next.into_iter().flatten() {
                    let j = rj * nx + cj;
                    if self.core[j] && self.label[j] == usize::MAX {
                        self.label[j] = seed;
                        self.unwrapped[j] = [u[0] + d[0], u[1] + d[1]];
                        stack.push(j);
                    }
                }
            }
            if open {
                continue;
            }
            // Opening: every eligible point within `clearance` of a core, counted once.
            let (mut count, mut sx, mut sz, mut covered) = (0usize, 0.0, 0.0, 0usize);
            for &i in &members {
                let u = self.unwrapped[i];
                for o in &stencil {
                    let (ui, uk) = (u[0] + o[0], u[1] + o[1]);
                    if !wrap_z && (uk < 0 || uk >= nz as i64) {
                        continue;
                    }
                    let (ci, rk) = (ui.rem_euclid(nx as i64) as usize, uk.rem_euclid(nz as i64) as usize);
                    let j = rk * nx + ci;
                    let z = (rk as f64 + 0.5) * hz;
                    if self.owner[j] == seed || self.base.is_some_and(|b| z < b) {
                        continue;
                    }
                    self.owner[j] = seed;
                    count += 1;
                    sx += (ui as f64 + 0.5) * hx;
                    sz += (uk as f64 + 0.5) * hz;
                    if columns[ci] != seed {
                        columns[ci] = seed;
                        covered += 1;
                    }
                }
            }
            if count > 0 {
                let (x, z) =
                    ((sx / count as f64).rem_euclid(self.cell[0]), (sz / count as f64).rem_euclid(self.cell[2]));
                let unwrapped = |&i: &usize| self.unwrapped[i];
                let rim = members.iter().filter(|&&i| self.is_rim(i, wrap_z)).map(unwrapped).collect();
                let cores = members.iter().map(unwrapped).collect();
                found.push(Candidate { seed, count, x, z, spans_width: covered == nx, cores, rim });
            }
        }
        let areas = self.two_phase_areas(&found, top);
        let min_area = PI * self.config.min_diameter * self.config.min_diameter / 4.0;
        found
            .into_iter()
            .zip(areas)
            .filter(|(_, a)| *a >= min_area)
            .map(|(c, area)| Void { cells: c.count, area, x: c.x, z: c.z, spans_width: c.spans_width })
            .collect()
    }

    /// A core with a 4-neighbour that is not a core (or the floor, or the top): the void's rim.
    fn is_rim(&self, i: usize, wrap_z: bool) -> bool {
        let [nx, nz] = self.nv;
        let (c, r) = (i % nx, i / nx);
        let below = if r > 0 { Some(i - nx) } else { wrap_z.then(|| (nz - 1) * nx + c) };
        let above = if r + 1 < nz { Some(i + nx) } else { wrap_z.then_some(c) };
        let side = [r * nx + (c + nx - 1) % nx, r * nx + (c + 1) % nx];
        side.into_iter().map(Some).chain([below, above]).any(|j| j.is_none_or(|j| !self.core[j]))
    }

    /// Detects and tracks the voids of one record; returns the current bubbles.
    pub fn record(&mut self, t: f64, pos: &[[f64; 2]]) -> &[Bubble] {
        let found = self.detect(pos);
        let ([_, nz], [_, hz]) = self.grid();
        let dt = self.t_last.map(|tl| t - tl).filter(|&d| d > 0.0);
        let (l1, l3) = (self.cell[0], self.cell[2]);
        let mut pairs = Vec::new();
        if dt.is_some() {
            for (i, f) in found.iter().enumerate() {
                for (j, b) in self.bubbles.iter().enumerate() {
                    let d = min_image(f.x - b.x, l1).hypot(min_image(f.z - b.z, l3));
                    if d <= self.config.match_radius {
                        pairs.push((d, i, j));
                    }
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut from = vec![None; found.len()];
        let mut taken = vec![false; self.bubbles.len()];
        for (_, i, j) in pairs {
            if from[i].is_none() && !taken[j] {
                from[i] = Some(j);
                taken[j] = true;
            }
        }
        for (j, b) in self.bubbles.iter().enumerate() {
            if !taken[j] && b.age > 0 {
                self.track_velocity.push(b.track_velocity);
            }
        }
        let mut bubbles = Vec::with_capacity(found.len());
        let mut tracks = Vec::with_capacity(found.len());
        for (i, &Void { cells, area, x, z, spans_width }) in found.iter().enumerate() {
            let mut b = Bubble {
                id: self.next_id,
                area,
                diameter: 2.0 * (area / PI).sqrt(),
                x,
                z,
                cells,
                spans_width,
                age: 0,
                rise_velocity: f64::NAN,
                track_velocity: f64::NAN,
            };
            let track = match (from[i], dt) {
                (Some(j), Some(dt)) => {
                    let (prev, tr) = (self.bubbles[j], self.tracks[j]);
                    let dz = min_image(z - prev.z, l3);
                    let zu = tr.z + dz;
                    b.id = prev.id;
                    b.age = prev.age + 1;
                    b.rise_velocity = dz / dt;
                    b.track_velocity = (zu - tr.z_birth) / (t - tr.t_birth);
                    Track { z: zu, ..tr }
                }
                _ => {
                    self.next_id += 1;
                    Track { t_birth: t, z_birth: z, z }
                }
            };
            let row = ((z / hz) as usize).min(nz - 1);
            self.diameter.push(b.diameter);
            self.sizes.add(b.diameter);
            self.by_row[row][0].push(b.diameter);
            if b.rise_velocity.is_finite() {
                self.rise.push(b.rise_velocity);
                self.by_row[row][1].push(b.rise_velocity);
            }
            bubbles.push(b);
            tracks.push(track);
        }
        self.bubbles = bubbles;
        self.tracks = tracks;
        let largest = self.largest_last();
        if largest.is_finite() {
            self.largest.add(largest);
            self.largest_stats.push(largest);
        }
        self.records += 1;
        self.t_last = Some(t);
        &self.bubbles
    }

    /// Bubbles of the last record.
    pub fn bubbles(&self) -> &[Bubble] {
        &self.bubbles
    }

    /// Diameter over all bubble observations.
    pub fn diameter(&self) -> Welford {
        self.diameter
    }

    /// Per-record rise velocity over all matched observations.
    pub fn rise_velocity(&self) -> Welford {
        self.rise
    }

    /// Track-averaged rise velocity over ended tracks that lived at least two records.
    pub fn track_velocity(&self) -> Welford {
        self.track_velocity
    }

    /// Equivalent diameters of all void observations, bins of [`SIZE_BIN`] from 0.
    pub fn size_distribution(&self) -> &Histogram {
        &self.sizes
    }

    /// The largest void's diameter of each record that has a void, bins as `size_distribution`.
    pub fn largest_distribution(&self) -> &Histogram {
        &self.largest
    }

    /// Mean, spread and count of the largest void per record (records with a void).
    pub fn largest(&self) -> Welford {
        self.largest_stats
    }

    /// Diameter of the largest void of the last record (NaN: none).
    pub fn largest_last(&self) -> f64 {
        self.bubbles.iter().map(|b| b.diameter).fold(f64::NAN, f64::max)
    }

    /// Records seen.
    pub fn records(&self) -> u64 {
        self.records
    }

    /// `diameter,voids,largest_per_record`: bin centres, void observations per bin, and records
    /// whose largest void falls in the bin (the distributions of the void size).
    pub fn distribution_csv(&self) -> String {
        let to_f = |h: &Histogram| h.counts().iter().map(|&c| c as f64).collect::<Vec<f64>>();
        let (d, v, l) = (self.sizes.centres(), to_f(&self.sizes), to_f(&self.largest));
        csv::table(&["diameter", "voids", "largest_per_record"], &[&d, &v, &l])
    }

    /// Tracks started so far.
    pub fn tracks_started(&self) -> u64 {
        self.next_id
    }

    /// `z,observations,diameter_mean,rise_velocity_mean` per coarse row of the centroid (article Fig. 6).
    pub fn to_csv(&self) -> String {
        let ([_, _], [_, hz]) = self.grid();
        let z: Vec<f64> = (0..self.by_row.len()).map(|r| (r as f64 + 0.5) * hz).collect();
        let count: Vec<f64> = self.by_row.iter().map(|w| w[0].count() as f64).collect();
        let d: Vec<f64> = self.by_row.iter().map(|w| w[0].mean()).collect();
        let v: Vec<f64> = self.by_row.iter().map(|w| w[1].mean()).collect();
        csv::table(&["z", "observations", "diameter_mean", "rise_velocity_mean"], &[&z, &count, &d, &v])
    }
}
