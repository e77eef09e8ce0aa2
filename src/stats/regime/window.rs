//! One window's running sums ([`Acc`]) and how a record adds to them: the void detector's grid,
//! the jet and annulus of a spout, the column profile, the contact clusters.
use super::*;
use crate::stats::{Observer, Sample};

/// Running sums of one window.
#[derive(Clone, Debug, Default)]
pub(super) struct Acc {
    pub(super) t_start: f64,
    pub(super) t_end: f64,
    pub(super) n: usize,
    pub(super) ke: f64,
    pub(super) uz: f64,
    pub(super) h: Vec<f64>,
    pub(super) surface: usize,
    pub(super) voids: usize,
    pub(super) d_max: f64,
    pub(super) rise: (f64, usize),
    pub(super) spanning: usize,
    pub(super) wide: usize,
    pub(super) slug: usize,
    /// Sums of the column profile (fine columns) and the samples in them.
    pub(super) columns: (Vec<f64>, usize),
    pub(super) jet: [(f64, usize); 2],
    pub(super) por: [(f64, usize); 2],
    pub(super) mobile: usize,
    /// Sums of Σs²/Σs and of the largest cluster's fraction.
    pub(super) clusters: (f64, f64),
}

pub(super) fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// 1 − (least dense `CHANNEL_BAND`-wide band)/(mean) of a column profile (periodic in x).
pub(super) fn column_contrast(sums: &[f64], width: f64) -> f64 {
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
pub(super) fn spouting(e: &Evidence) -> bool {
    match (e.jet_uz, e.annulus_uz, e.jet_porosity, e.annulus_porosity) {
        (Some(j), Some(a), _, _) => j > 0.0 && a <= 0.0 && j - a >= SPOUT_VELOCITY_CONTRAST,
        (None, _, Some(jp), Some(ap)) => jp - ap >= SPOUT_POROSITY_CONTRAST,
        _ => false,
    }
}

/// A still cohesive bed held open: clusters of at least `AGGLOMERATE_CLUSTER_SIZE` with the
/// bed's centre of mass at an expansion of at least `AGGLOMERATE_EXPANSION` (row 3's exception).
pub(super) fn held_open(e: &Evidence) -> bool {
    e.cluster_size.is_some_and(|c| c >= AGGLOMERATE_CLUSTER_SIZE)
        && e.expansion.is_some_and(|x| x >= AGGLOMERATE_EXPANSION)
}

pub(super) fn sample_into(
    acc: &mut Acc,
    sample: &Sample,
    obs: &Observer,
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
    bed: &Bed,
) {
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
