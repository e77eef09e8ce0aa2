//! Bed porosity near the distributor (article §7, "average bed porosity" 0.55 and 0.49):
//! ε = 1 − VF over the slab z ∈ [base, base + H], time averaged. VF is the exact sphere–slab
//! volume fraction of the mobile and fixed spheres (profile.rs), so a known packing gives its
//! porosity exactly.
use super::profile::slab_fraction;
use super::running::Welford;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PorosityConfig {
    /// Slab thickness H.
    pub height: f64,
    /// Bottom of the slab; `None`: the top of the fixed spheres (max z_fixed + 1), or 0 without.
    pub base: Option<f64>,
}

impl Default for PorosityConfig {
    fn default() -> Self {
        PorosityConfig { height: 10.0, base: None }
    }
}

#[derive(Clone, Debug)]
pub struct Porosity {
    cell: [f64; 3],
    fixed: Vec<[f64; 2]>,
    lo: f64,
    hi: f64,
    last: f64,
    stats: Welford,
}

impl Porosity {
    pub fn new(config: PorosityConfig, cell: [f64; 3], fixed: &[[f64; 2]]) -> Self {
        let top = fixed.iter().map(|p| p[1] + 1.0).fold(f64::NEG_INFINITY, f64::max);
        let lo = config.base.unwrap_or(if fixed.is_empty() { 0.0 } else { top });
        let hi = lo + config.height;
        Porosity { cell, fixed: fixed.to_vec(), lo, hi, last: f64::NAN, stats: Welford::new() }
    }

    /// The slab [lo, hi].
    pub fn slab(&self) -> [f64; 2] {
        [self.lo, self.hi]
    }

    /// Records and returns the instantaneous porosity.
    pub fn record(&mut self, pos: &[[f64; 2]]) -> f64 {
        let vf =
            slab_fraction(pos, self.cell, self.lo, self.hi) + slab_fraction(&self.fixed, self.cell, self.lo, self.hi);
        self.last = 1.0 - vf;
        self.stats.push(self.last);
        self.last
    }

    pub fn last(&self) -> f64 {
        self.last
    }

    /// Time average and standard deviation of ε.
    pub fn stats(&self) -> Welford {
        self.stats
    }
}
