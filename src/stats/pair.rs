//! Pair distribution G(r) horizontally and vertically (article, appendix 2, Fig. 8: "the
//! probability density of finding a particle at a distance r from a given particle").
//!
//! Horizontal: over the pairs in a thin horizontal band, |Δz| < `band` (minimum image), the
//! distribution of |Δx| ∈ [0, L1/2], divided by the uniform (ideal-gas) expectation for that many
//! pairs, so G_x(r) = n(r) / (n_band Δr / (L1/2)). Vertical likewise with |Δx| < `band` and |Δz|
//! over [0, L3/2]. An uncorrelated state gives 1; normalising by the pairs actually in the band
//! (not by N(N−1)/2 · 2 band/L) keeps G → 1 at large r in a bed that fills only part of the cell.
//! Time averaged as Σ_t n(r) / Σ_t n_band.
use super::bin_count;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PairConfig {
    /// Bin width Δr (adjusted to tile L/2 exactly).
    pub dr: f64,
    /// Half-thickness of the band across the measured direction.
    pub band: f64,
}

impl Default for PairConfig {
    fn default() -> Self {
        PairConfig { dr: 0.25, band: 1.0 }
    }
}

#[derive(Clone, Debug)]
pub struct PairDistribution {
    cell: [f64; 3],
    band: f64,
    /// Index 0: horizontal (|Δx| in the band |Δz| < band); 1: vertical.
    counts: [Vec<u64>; 2],
    pairs: [u64; 2],
}

impl PairDistribution {
    pub fn new(cell: [f64; 3], config: PairConfig) -> Self {
        let nx = bin_count(cell[0] / 2.0, config.dr);
        let nz = bin_count(cell[2] / 2.0, config.dr);
        PairDistribution { cell, band: config.band, counts: [vec![0; nx], vec![0; nz]], pairs: [0, 0] }
    }

    pub fn record(&mut self, pos: &[[f64; 2]]) {
        let l = [self.cell[0], self.cell[2]];
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let mut d = [pos[j][0] - pos[i][0], pos[j][1] - pos[i][1]];
                for c in 0..2 {
                    d[c] = (d[c] - l[c] * (d[c] / l[c]).round()).abs();
                }
                for c in 0..2 {
                    if d[1 - c] < self.band {
                        let n = self.counts[c].len();
                        let k = ((d[c] / (l[c] / 2.0) * n as f64) as usize).min(n - 1);
                        self.counts[c][k] += 1;
                        self.pairs[c] += 1;
                    }
                }
            }
        }
    }

    fn radii(&self, c: usize) -> Vec<f64> {
        let l = [self.cell[0], self.cell[2]][c];
        let n = self.counts[c].len();
        (0..n).map(|k| (k as f64 + 0.5) * l / 2.0 / n as f64).collect()
    }

    fn g(&self, c: usize) -> Vec<f64> {
        let n = self.counts[c].len() as f64;
        let p = self.pairs[c].max(1) as f64;
        self.counts[c].iter().map(|&k| k as f64 * n / p).collect()
    }

    /// Bin centres of the horizontal G.
    pub fn radii_x(&self) -> Vec<f64> {
        self.radii(0)
    }

    pub fn radii_z(&self) -> Vec<f64> {
        self.radii(1)
    }

    /// G_x(r), time averaged.
    pub fn horizontal(&self) -> Vec<f64> {
        self.g(0)
    }

    /// G_z(r), time averaged.
    pub fn vertical(&self) -> Vec<f64> {
        self.g(1)
    }

    /// Pairs counted in the horizontal and vertical bands (summed over records).
    pub fn pairs(&self) -> [u64; 2] {
        self.pairs
    }

    /// Long format `direction,r,g` with direction `x` or `z`.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("direction,r,g\n");
        for (c, name) in ["x", "z"].into_iter().enumerate() {
            for (r, g) in self.radii(c).into_iter().zip(self.g(c)) {
                out.push_str(&format!("{name},{r},{g}\n"));
            }
        }
        out
    }
}
