//! End-of-step elastic collisions (thesis eqs 55–56) and overlap removal.
use crate::cell::Cell;

/// Contact distance of two unit spheres.
const CONTACT: f64 = 2.0;
/// Sweeps of the overlap removal; each sweep separates every overlapping pair it finds.
const MAX_SWEEPS: usize = 500;
/// Pairs are pushed to this distance, a hair beyond contact, so round-off leaves none overlapping.
const SEPARATED: f64 = CONTACT * (1.0 + 1e-9);

/// Exchanges the normal velocity components of approaching touching or overlapping pairs (eq 55),
/// reflects mobile spheres off fixed ones (eq 56), then pushes overlapping pairs apart along the
/// line of centres (mobile–mobile: half each, momentum-neutral; mobile–fixed: the mobile one) until
/// no pair overlaps, sweeping at most `MAX_SWEEPS` times. Returns the number of collisions.
pub fn resolve(cell: &Cell, pos: &mut [[f64; 2]], vel: &mut [[f64; 2]], fixed: &[[f64; 2]]) -> usize {
    let mut collisions = 0;
    for sweep in 0..MAX_SWEEPS {
        let mut overlaps = 0;
        for a in 0..pos.len() {
            for b in a + 1..pos.len() {
                let d = cell.separation(pos[a], pos[b]);
                let r2 = d[0] * d[0] + d[1] * d[1];
                if r2 >= CONTACT * CONTACT {
                    continue;
                }
                overlaps += 1;
                let r = r2.sqrt().max(1e-12);
                let n = [d[0] / r, d[1] / r];
                // Eq 55: B = (vA − vB)·r̂ > 0 when approaching; swap the normal components.
                let b_n = (vel[a][0] - vel[b][0]) * n[0] + (vel[a][1] - vel[b][1]) * n[1];
                if sweep == 0 && b_n > 0.0 {
                    collisions += 1;
                    for c in 0..2 {
                        vel[a][c] -= b_n * n[c];
                        vel[b][c] += b_n * n[c];
                    }
                }
                let push = 0.5 * (SEPARATED - r);
                for c in 0..2 {
                    pos[a][c] -= push * n[c];
                    pos[b][c] += push * n[c];
                }
            }
            for f in fixed {
                let d = cell.separation(pos[a], *f);
                let r2 = d[0] * d[0] + d[1] * d[1];
                if r2 >= CONTACT * CONTACT {
                    continue;
                }
                overlaps += 1;
                let r = r2.sqrt().max(1e-12);
                let n = [d[0] / r, d[1] / r];
                // Eq 56: reflect the normal component of a sphere moving into a fixed one.
                let b_n = vel[a][0] * n[0] + vel[a][1] * n[1];
                if sweep == 0 && b_n > 0.0 {
                    collisions += 1;
                    for c in 0..2 {
                        vel[a][c] -= 2.0 * b_n * n[c];
                    }
                }
                let push = SEPARATED - r;
                for c in 0..2 {
                    pos[a][c] -= push * n[c];
                }
            }
        }
        for p in pos.iter_mut() {
            *p = cell.wrap(*p);
        }
        if overlaps == 0 {
            break;
        }
    }
    collisions
}
