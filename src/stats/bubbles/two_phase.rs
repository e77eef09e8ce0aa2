//! A void's size in the two-phase picture of a fluidized bed (Davidson & Harrison 1963; Kunii &
//! Levenspiel 1991, ch. 5): the bubble phase is the room the dense phase lacks. With R the void's
//! cores and every point within `clearance` + [`MARGIN`] of a rim core, S_R the sphere area inside
//! R and φ_d the dense phase's area fraction (the rows of R and [`SHELL`] radii either side, all
//! columns, outside R and every void), the void's area is A = |R| − S_R / φ_d: the spheres
//! missing from R over the dense phase's density. The free area between the spheres (the opened
//! cores) misses the cusps between the rim spheres, the more the denser the bed (a D = 6 void 19 %
//! small at area fraction 0.75); counting the spheres does not (tests/core/voids.rs).
use super::BubbleTracker;

/// Margin around the void's free area, radii: one sphere radius. The rim spheres' centres lie
/// 1 + clearance from the rim cores, so R's edge passes through them, and the half of each rim
/// sphere inside R is its share of the dense phase (half its row's strip). Measured: margin 2
/// reads D = 6 voids up to 33 % small at area fraction 0.5, margin 1 within 16 %.
pub const MARGIN: f64 = 1.0;
/// Rows beyond R's top and bottom where the dense phase's area fraction is measured, radii.
pub const SHELL: f64 = 2.0;
/// Below this dense-phase area fraction (or with no shell left) the free area is the void's area.
const MIN_DENSE_FRACTION: f64 = 0.1;

/// A connected set of void cores before its size is known: free-area points, centroid, spans the
/// width, and its cores and rim cores in unwrapped grid coordinates.
pub(super) struct Candidate {
    pub seed: usize,
    pub count: usize,
    pub x: f64,
    pub z: f64,
    pub spans_width: bool,
    pub cores: Vec<[i64; 2]>,
    pub rim: Vec<[i64; 2]>,
}

impl BubbleTracker {
    /// The two-phase area of each candidate (radii²), the bed's surface at `top`.
    pub(super) fn two_phase_areas(&mut self, found: &[Candidate], top: f64) -> Vec<f64> {
        let [nx, nz] = self.nv;
        let [hx, hz] = self.void_spacing();
        let wrap_z = self.base.is_none();
        // R: the cores and every point within clearance + margin of a rim core.
        let r_max = self.config.clearance + self.config.margin;
        let disk = self.disk(r_max);
        let base = self.base;
        let index = |u: [i64; 2]| -> Option<usize> {
            let k = if wrap_z { u[1].rem_euclid(nz as i64) } else { u[1] };
            let z = (k as f64 + 0.5) * hz;
            let inside = (0..nz as i64).contains(&k) && z <= top && base.is_none_or(|b| z >= b);
            inside.then(|| k as usize * nx + u[0].rem_euclid(nx as i64) as usize)
        };
        let mut areas = Vec::with_capacity(found.len());
        let mut region = Vec::new();
        for c in found {
            self.generation += 1;
            let g = self.generation;
            region.clear();
            let mut mark = |tracker: &mut Self, u: [i64; 2]| {
                let Some(j) = index(u) else { return };
                if tracker.owner[j] != usize::MAX && tracker.owner[j] != c.seed {
                    return;
                }
                if tracker.stamp[j] != g {
                    tracker.stamp[j] = g;
                    region.push(j);
                }
            };
            for &u in &c.cores {
                mark(self, u);
            }
            for &u in &c.rim {
                for o in &disk {
                    mark(self, [u[0] + o[0], u[1] + o[1]]);
                }
            }
            let r_points = region.len() as f64;
            let r_solid = region.iter().filter(|&&j| self.solid[j]).count() as f64;
            // The dense phase: the rows of R and `shell` radii either side, all columns, outside R
            // and every void.
            let (lo, hi) =
                c.rim.iter().chain(&c.cores).fold((i64::MAX, i64::MIN), |(a, b), u| (a.min(u[1]), b.max(u[1])));
            let reach = ((r_max + self.config.shell) / hz).ceil() as i64;
            let (lo, hi) = (lo - reach, (hi + reach).min(lo - reach + nz as i64 - 1));
            let (mut s_points, mut s_solid) = (0usize, 0usize);
            for k in lo..=hi {
                for i in 0..nx as i64 {
                    if let Some(j) = index([i, k]).filter(|&j| self.stamp[j] != g && self.owner[j] == usize::MAX) {
                        s_points += 1;
                        s_solid += self.solid[j] as usize;
                    }
                }
            }
            let dense = s_solid as f64 / s_points.max(1) as f64;
            let area = if s_points > 0 && dense >= MIN_DENSE_FRACTION {
                (r_points - r_solid / dense) * hx * hz
            } else {
                c.count as f64 * hx * hz
            };
            areas.push(area);
        }
        areas
    }
}
