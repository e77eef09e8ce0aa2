//! Bubble (void) detection with size and rise velocity (article §§5, 7: bubble sizes of about 18
//! and 12 radii near the distributor, rise velocities against models).
//!
//! Per record: (1) rasterise the disks of radius 1 (mobile and fixed, x–z plane, periodic) on a fine
//! grid, `subsamples`² points per coarse cell of about `grid` radii, giving each coarse cell its
//! covered area fraction; (2) cells below `threshold` are void; (3) void cells are joined into
//! 4-connected components, periodic in x. With a bed floor (`base`, by default the top of the fixed
//! spheres) rows below it are ignored, z does not wrap, the bed surface is the highest row whose
//! mean area fraction reaches `surface_fraction`, and a component reaching above it is open to the
//! freeboard (a burst bubble) and dropped. Without a floor (no fixed spheres, no `base`) z wraps and
//! every component is a void (a slug spans the width). Components under `min_cells` are dropped. Area = cells × cell area, diameter
//! D = 2√(area/π), centroid weighted by the void area (1 − fraction) of each cell.
//! Tracking: bubbles of consecutive records are paired greedily by nearest centroid (minimum
//! image, ≤ `match_radius`); rise velocity = Δz/Δt per record and, over a track, since its birth.
use super::{csv, running::Welford};
use crate::cell::min_image;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BubbleConfig {
    /// Target coarse cell size in radii (adjusted to tile the cell).
    pub grid: f64,
    /// Fine raster points per coarse cell side.
    pub subsamples: usize,
    /// Void if the cell's area fraction is below this.
    pub threshold: f64,
    /// A row with at least this mean area fraction is inside the bed.
    pub surface_fraction: f64,
    /// Bed floor; `None`: top of the fixed spheres, or no floor (periodic z) without fixed spheres.
    pub base: Option<f64>,
    /// Largest centroid displacement between records that continues a track.
    pub match_radius: f64,
    /// Smallest void kept, in coarse cells (single empty cells are common interstices).
    pub min_cells: usize,
}

impl Default for BubbleConfig {
    fn default() -> Self {
        BubbleConfig {
            grid: 2.5,
            subsamples: 8,
            threshold: 0.15,
            surface_fraction: 0.3,
            base: None,
            match_radius: 5.0,
            min_cells: 2,
        }
    }
}

/// One detected void.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bubble {
    /// Track identity, kept while the bubble is matched from record to record.
    pub id: u64,
    /// Area in radii².
    pub area: f64,
    /// Equivalent diameter 2√(area/π) in radii.
    pub diameter: f64,
    /// Centroid, wrapped into the cell.
    pub x: f64,
    pub z: f64,
    pub cells: usize,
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
    label: Vec<usize>,
    unwrapped: Vec<[i64; 2]>,
    bubbles: Vec<Bubble>,
    tracks: Vec<Track>,
    t_last: Option<f64>,
    next_id: u64,
    diameter: Welford,
    rise: Welford,
    track_velocity: Welford,
    /// Per coarse row of the centroid: diameter and rise velocity.
    by_row: Vec<[Welford; 2]>,
}

impl BubbleTracker {
    pub fn new(config: BubbleConfig, cell: [f64; 3], fixed: &[[f64; 2]]) -> Self {
        let n = [super::bin_count(cell[0], config.grid), super::bin_count(cell[2], config.grid)];
        let s = config.subsamples.max(1);
        let config = BubbleConfig { subsamples: s, ..config };
        let top = fixed.iter().map(|p| p[1] + 1.0).fold(f64::NEG_INFINITY, f64::max);
        let base = config.base.or(if fixed.is_empty() { None } else { Some(top) });
        BubbleTracker {
            config,
            cell,
            fixed: fixed.to_vec(),
            base,
            n,
            fine: vec![false; n[0] * n[1] * s * s],
            frac: vec![0.0; n[0] * n[1]],
            label: vec![usize::MAX; n[0] * n[1]],
            unwrapped: vec![[0; 2]; n[0] * n[1]],
            bubbles: Vec::new(),
            tracks: Vec::new(),
            t_last: None,
            next_id: 0,
            diameter: Welford::new(),
            rise: Welford::new(),
            track_velocity: Welford::new(),
            by_row: vec![[Welford::new(); 2]; n[1]],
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

    /// Voids of one configuration: (cells, centroid x, centroid z), unmatched.
    fn detect(&mut self, pos: &[[f64; 2]]) -> Vec<(usize, f64, f64)> {
        self.rasterise(pos);
        let [nx, nz] = self.n;
        let ([_, _], [hx, hz]) = self.grid();
        let eligible = |r: usize| self.base.is_none_or(|b| (r as f64 + 0.5) * hz >= b);
        // Bed surface: the highest eligible row dense enough (bed mode only).
        let surface = if self.base.is_some() {
            match (0..nz).rev().find(|&r| {
                eligible(r)
                    && self.frac[r * nx..(r + 1) * nx].iter().sum::<f64>() / nx as f64 >= self.config.surface_fraction
            }) {
                Some(r) => r,
                None => return Vec::new(),
            }
        } else {
            nz
        };
        let void: Vec<bool> = (0..nx * nz).map(|i| eligible(i / nx) && self.frac[i] < self.config.threshold).collect();
        self.label.iter_mut().for_each(|l| *l = usize::MAX);
        let wrap_z = self.base.is_none();
        let mut found = Vec::new();
        let mut stack = Vec::new();
        for seed in 0..nx * nz {
            if !void[seed] || self.label[seed] != usize::MAX {
                continue;
            }
            self.label[seed] = seed;
            self.unwrapped[seed] = [(seed % nx) as i64, (seed / nx) as i64];
            stack.push(seed);
            let (mut cells, mut open, mut w, mut sx, mut sz) = (0usize, false, 0.0, 0.0, 0.0);
            while let Some(i) = stack.pop() {
                let (c, r) = (i % nx, i / nx);
                let u = self.unwrapped[i];
                cells += 1;
                open |= r > surface && !wrap_z;
                let wi = 1.0 - self.frac[i];
                w += wi;
                sx += wi * (u[0] as f64 + 0.5) * hx;
                sz += wi * (u[1] as f64 + 0.5) * hz;
                let mut next = vec![([(c + nx - 1) % nx, r], [-1, 0]), ([(c + 1) % nx, r], [1, 0])];
                if r > 0 || wrap_z {
                    next.push(([c, (r + nz - 1) % nz], [0, -1]));
                }
                if r + 1 < nz || wrap_z {
                    next.push(([c, (r + 1) % nz], [0, 1]));
                }
                for ([cj, rj], d) in next {
                    let j = rj * nx + cj;
                    if void[j] && self.label[j] == usize::MAX {
                        self.label[j] = seed;
                        self.unwrapped[j] = [u[0] + d[0], u[1] + d[1]];
                        stack.push(j);
                    }
                }
            }
            if !open && cells >= self.config.min_cells {
                found.push((cells, (sx / w).rem_euclid(self.cell[0]), (sz / w).rem_euclid(self.cell[2])));
            }
        }
        found
    }

    /// Detects and tracks the voids of one record; returns the current bubbles.
    pub fn record(&mut self, t: f64, pos: &[[f64; 2]]) -> &[Bubble] {
        let found = self.detect(pos);
        let ([_, nz], [hx, hz]) = self.grid();
        let dt = self.t_last.map(|tl| t - tl).filter(|&d| d > 0.0);
        let (l1, l3) = (self.cell[0], self.cell[2]);
        let mut pairs = Vec::new();
        if dt.is_some() {
            for (i, f) in found.iter().enumerate() {
                for (j, b) in self.bubbles.iter().enumerate() {
                    let d = min_image(f.1 - b.x, l1).hypot(min_image(f.2 - b.z, l3));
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
        for (i, &(cells, x, z)) in found.iter().enumerate() {
            let area = cells as f64 * hx * hz;
            let mut b = Bubble {
                id: self.next_id,
                area,
                diameter: 2.0 * (area / std::f64::consts::PI).sqrt(),
                x,
                z,
                cells,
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
