//! Bed porosity near the distributor (article §7, "average bed porosity" 0.55 and 0.49), both ways:
//! - volume: ε = 1 − VF over the slab z ∈ [base, base + H] of the whole cell (L1 × L2 × H), VF the
//!   exact sphere–slab volume fraction of the mobile and fixed spheres (profile.rs), so a known
//!   packing gives its porosity exactly;
//! - area (in the x–z plane, the spheres' centre plane as a picture shows it): ε_A = 1 − A/(L1 H),
//!   A the exact area of the unit disks inside the slab. For whole spheres in the slab
//!   ε_A = 1 − (3/2)(2/L2)·VF, i.e. 1 − 1.5 VF in the presets' L2 = 2.
//!
//! H = 10 and base = top of the fixed spheres (max z_fixed + 1: z ∈ [2, 12] in the presets), or 0
//! without fixed spheres; time averages are over every record.
use super::profile::{periodic_slab_sum, slab_fraction};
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
    area: Welford,
}

/// Area of the unit disk centred at z0 between heights lo and hi.
fn disk_slab_area(z0: f64, lo: f64, hi: f64) -> f64 {
    let f = |u: f64| {
        let u = u.clamp(-1.0, 1.0);
        u * (1.0 - u * u).sqrt() + u.asin()
    };
    (f(hi - z0) - f(lo - z0)).max(0.0)
}

/// In-plane area fraction of unit disks in the band [lo, hi] of a periodic L1 × L3 plane.
pub fn band_area_fraction(pos: &[[f64; 2]], cell: [f64; 3], lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    periodic_slab_sum(pos, cell[2], lo, hi, disk_slab_area) / (cell[0] * (hi - lo))
}

impl Porosity {
    pub fn new(config: PorosityConfig, cell: [f64; 3], fixed: &[[f64; 2]]) -> Self {
        let top = fixed.iter().map(|p| p[1] + 1.0).fold(f64::NEG_INFINITY, f64::max);
        let lo = config.base.unwrap_or(if fixed.is_empty() { 0.0 } else { top });
        let hi = lo + config.height;
        Porosity { cell, fixed: fixed.to_vec(), lo, hi, last: f64::NAN, stats: Welford::new(), area: Welford::new() }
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
        let af = band_area_fraction(pos, self.cell, self.lo, self.hi)
            + band_area_fraction(&self.fixed, self.cell, self.lo, self.hi);
        self.area.push(1.0 - af);
        self.last
    }

    pub fn last(&self) -> f64 {
        self.last
    }

    /// Time average and standard deviation of ε (volume).
    pub fn stats(&self) -> Welford {
        self.stats
    }

    /// Time average and standard deviation of ε_A (area in the x–z plane).
    pub fn area_stats(&self) -> Welford {
        self.area
    }
}
