//! Random placement of the mobile spheres (seeded, without overlaps), how densely it may pack
//! them, and a scene resized to stay below that when the sphere count grows (the page's count
//! control, the large-bed benchmark).
use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::hydro::config::LARGE_BED_FAR_FIELD;
use crate::hydro::FarField;
use crate::parameters as par;
use crate::scene::{Mobile, Scene};
use rand::Rng;
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// The two area fractions of random placement, in-plane N π / (L1 h) over the band h the spheres
/// start in. They are different facts: the densest start a scene may ask for
/// ([`MAX_RANDOM_AREA_FRACTION`], what placement still does quickly), and the density a bed
/// resized for more spheres keeps ([`RESIZE_AREA_FRACTION`], a little looser than the presets'
/// 0.37–0.38, so that a grown bed starts no denser than they do).
/// Random sequential adsorption of disks jams near 0.547.
pub const RESIZE_AREA_FRACTION: f64 = 0.36;

impl Scene {
    /// This scene with `n` mobile spheres placed at random in its band. Where they would pack
    /// denser than [`RESIZE_AREA_FRACTION`], both cell sides and the band grow by the same factor
    /// (the aspect kept) and a distributor row is re-tiled at its pitch; beyond the dense limit
    /// the far field becomes [`LARGE_BED_FAR_FIELD`]. Validated.
    pub fn with_count(&self, n: usize) -> Result<Scene> {
        par::COUNT.check(n as f64)?;
        let mut next = self.clone();
        let [l1, _, l3] = self.cell;
        let [lo, hi] = match &self.mobile {
            Mobile::Random { z_range: Some(r), .. } => *r,
            _ => [0.0, l3],
        };
        let fraction = n as f64 * std::f64::consts::PI / (l1 * (hi - lo));
        let grow = (fraction / RESIZE_AREA_FRACTION).sqrt().max(1.0);
        let z_range = match &self.mobile {
            Mobile::Random { z_range: None, .. } if grow == 1.0 => None,
            _ => Some([lo, lo + (hi - lo) * grow]),
        };
        if grow > 1.0 {
            next.cell[0] = (l1 * grow).ceil();
            next.cell[2] = (l3 * grow).ceil();
            for (side, p) in [0, 2].into_iter().zip([par::CELL[0], par::CELL[2]]) {
                if next.cell[side] > p.max {
                    return Err(Error::invalid(
                        "mobile.random.count",
                        format!(
                            "{n} spheres would need a cell side of {:.0} radii (at most {})",
                            next.cell[side], p.max
                        ),
                    ));
                }
            }
            next.fixed = retile(&self.fixed, l1, next.cell[0]);
        }
        next.mobile = Mobile::Random { count: n, z_range };
        if n + next.fixed.len() > par::MAX_DENSE_SPHERES
            && !matches!(next.fidelity.far_field, FarField::Spectral { .. })
        {
            next.fidelity.far_field = LARGE_BED_FAR_FIELD;
        }
        next.validate()?;
        Ok(next)
    }
}

/// Fixed spheres for a cell widened from `from` to `to`: a distributor row (every centre at one
/// height) keeps its pitch across the new width; anything else is stretched along x.
fn retile(fixed: &[[f64; 2]], from: f64, to: f64) -> Vec<[f64; 2]> {
    match fixed.first() {
        Some(first) if fixed.iter().all(|p| p[1] == first[1]) => {
            let count = ((fixed.len() as f64) * to / from).round().max(1.0);
            (0..count as usize).map(|i| [(i as f64 + 0.5) * to / count, first[1]]).collect()
        }
        _ => fixed.iter().map(|p| [p[0] * to / from, p[1]]).collect(),
    }
}

/// Densest area fraction a scene's random placement may ask for (below jamming at 0.547, with a
/// margin that keeps placement fast); see [`RESIZE_AREA_FRACTION`].
pub const MAX_RANDOM_AREA_FRACTION: f64 = 0.45;

/// Smallest centre distance left between spheres placed at random.
const PLACEMENT_GAP: f64 = 2.05;

/// Random sequential placement without overlaps (minimum-image distance ≥ 2.05).
pub(crate) fn random_placement(
    cell: &Cell,
    count: usize,
    [lo, hi]: [f64; 2],
    fixed: &[[f64; 2]],
    seed: u64,
) -> Result<Vec<[f64; 2]>> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(count);
    let attempts = 2000 * count.max(1);
    for _ in 0..attempts {
        if placed.len() == count {
            break;
        }
        let p = [rng.random::<f64>() * cell.width(), lo + rng.random::<f64>() * (hi - lo)];
        let clear = |q: &[f64; 2]| {
            let d = cell.separation(p, *q);
            d[0] * d[0] + d[1] * d[1] >= PLACEMENT_GAP * PLACEMENT_GAP
        };
        if placed.iter().all(clear) && fixed.iter().all(clear) {
            placed.push(p);
        }
    }
    if placed.len() < count {
        return Err(Error::invalid(
            "mobile.random.count",
            format!("could place only {} of {count} spheres without overlap in the region", placed.len()),
        ));
    }
    Ok(placed)
}
