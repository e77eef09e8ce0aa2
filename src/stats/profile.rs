//! Volume fraction against height (thesis ch. 3 item 1) and at a probe height against time
//! (item 2).
//!
//! Default: exact sphere–slab intersection. A sphere of radius 1 centred at z0 puts the volume
//! π(1 − (z − z0)²) dz in [z, z + dz], wrapped periodically in z, so every sphere's 4π/3 is shared
//! exactly among the bins and a lattice whose row spacing divides Δh gives an exactly flat profile.
//! `ProfileMode::Centres` is the thesis's form, VF = 4π n_p / (6 Δh W) with n_p the centres in the
//! bin, written as n_p (4π/3) / (L1 L2 Δh) (equal to the thesis's for W = L1, L2 = 2).
use super::{bin_count, csv};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Volume of one sphere (radius 1).
pub const SPHERE_VOLUME: f64 = 4.0 * PI / 3.0;

/// How a sphere is assigned to height bins.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProfileMode {
    /// Exact sphere–slab intersection volumes (default).
    #[default]
    Slab,
    /// The thesis's centre counting: the whole sphere in the bin of its centre.
    Centres,
}

/// ∫ π(1 − u²) du from u = −1 to u (clamped to [−1, 1]).
fn cap(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    PI * (u - u * u * u / 3.0 + 2.0 / 3.0)
}

/// Volume of the unit sphere centred at height z0 inside the slab lo ≤ z ≤ hi (no wrap).
pub fn sphere_slab_volume(z0: f64, lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    cap(hi - z0) - cap(lo - z0)
}

/// Σ over the spheres and their periodic images in z of `part(z0, lo, hi)`, the share of a unit
/// sphere centred at z0 that lies in the slab lo ≤ z ≤ hi (0 for an empty slab).
pub(super) fn periodic_slab_sum(
    pos: &[[f64; 2]],
    l3: f64,
    lo: f64,
    hi: f64,
    part: impl Fn(f64, f64, f64) -> f64,
) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    let mut sum = 0.0;
    for p in pos {
        let z0 = p[1].rem_euclid(l3);
        let k0 = ((lo - 1.0 - z0) / l3).floor() as i64;
        let k1 = ((hi + 1.0 - z0) / l3).ceil() as i64;
        for k in k0..=k1 {
            sum += part(z0 + k as f64 * l3, lo, hi);
        }
    }
    sum
}

/// Volume fraction of the spheres in the slab lo ≤ z ≤ hi of the periodic cell (all images).
pub fn slab_fraction(pos: &[[f64; 2]], cell: [f64; 3], lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    periodic_slab_sum(pos, cell[2], lo, hi, sphere_slab_volume) / (cell[0] * cell[1] * (hi - lo))
}

/// Volume fraction in [lo, hi] (item 2): exact slab volumes, or the thesis's centre count.
pub fn band_fraction(pos: &[[f64; 2]], cell: [f64; 3], lo: f64, hi: f64, mode: ProfileMode) -> f64 {
    match mode {
        ProfileMode::Slab => slab_fraction(pos, cell, lo, hi),
        ProfileMode::Centres if hi > lo => {
            let n = pos.iter().filter(|p| (p[1] - lo).rem_euclid(cell[2]) < hi - lo).count();
            n as f64 * SPHERE_VOLUME / (cell[0] * cell[1] * (hi - lo))
        }
        ProfileMode::Centres => 0.0,
    }
}

/// Instantaneous volume-fraction profile in `n_bins` equal bins of Δh = L3 / n_bins (item 1).
pub fn profile(pos: &[[f64; 2]], cell: [f64; 3], n_bins: usize, mode: ProfileMode) -> Vec<f64> {
    let mut out = vec![0.0; n_bins];
    add_profile(pos, cell, mode, &mut out);
    out
}

fn add_profile(pos: &[[f64; 2]], cell: [f64; 3], mode: ProfileMode, out: &mut [f64]) {
    let n = out.len();
    out.iter_mut().for_each(|v| *v = 0.0);
    if n == 0 {
        return;
    }
    let l3 = cell[2];
    let dh = l3 / n as f64;
    for p in pos {
        let z0 = p[1].rem_euclid(l3);
        match mode {
            ProfileMode::Centres => out[((z0 / dh) as usize).min(n - 1)] += SPHERE_VOLUME,
            ProfileMode::Slab => {
                let j0 = ((z0 - 1.0) / dh).floor() as i64;
                let j1 = ((z0 + 1.0) / dh).floor() as i64;
                for j in j0..=j1 {
                    let v = sphere_slab_volume(z0, j as f64 * dh, (j + 1) as f64 * dh);
                    out[j.rem_euclid(n as i64) as usize] += v;
                }
            }
        }
    }
    let slab = cell[0] * cell[1] * dh;
    out.iter_mut().for_each(|v| *v /= slab);
}

/// Streaming profile: the last instantaneous profile and its time average (item 1).
#[derive(Clone, Debug)]
pub struct VolumeFractionProfile {
    cell: [f64; 3],
    mode: ProfileMode,
    last: Vec<f64>,
    sum: Vec<f64>,
    records: u64,
}

impl VolumeFractionProfile {
    /// Bins of width close to `dh`, adjusted so that they tile L3 exactly.
    pub fn new(cell: [f64; 3], dh: f64, mode: ProfileMode) -> Self {
        let n = bin_count(cell[2], dh);
        VolumeFractionProfile { cell, mode, last: vec![0.0; n], sum: vec![0.0; n], records: 0 }
    }

    pub fn record(&mut self, pos: &[[f64; 2]]) {
        add_profile(pos, self.cell, self.mode, &mut self.last);
        self.sum.iter_mut().zip(&self.last).for_each(|(s, v)| *s += v);
        self.records += 1;
    }

    pub fn records(&self) -> u64 {
        self.records
    }

    /// Actual bin width L3 / n_bins.
    pub fn dh(&self) -> f64 {
        self.cell[2] / self.last.len() as f64
    }

    /// Bin centres.
    pub fn heights(&self) -> Vec<f64> {
        let dh = self.dh();
        (0..self.last.len()).map(|j| (j as f64 + 0.5) * dh).collect()
    }

    /// The profile of the last record.
    pub fn last(&self) -> &[f64] {
        &self.last
    }

    /// VF(h, h + Δh) = (1/(t+1)) Σ_i VF_i(h, h + Δh) (item 1).
    pub fn mean(&self) -> Vec<f64> {
        let n = self.records.max(1) as f64;
        self.sum.iter().map(|s| s / n).collect()
    }

    /// `z,vf_mean,vf_last` with z the bin centre.
    pub fn to_csv(&self) -> String {
        csv::table(&["z", "vf_mean", "vf_last"], &[&self.heights(), &self.mean(), &self.last])
    }
}
