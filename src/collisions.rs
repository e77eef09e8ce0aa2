//! End-of-step elastic collisions (thesis eqs 55–56) and overlap removal.
use crate::cell::Cell;
use crate::neighbors;

/// Contact distance of two unit spheres.
const CONTACT: f64 = 2.0;
/// Sweeps of the overlap removal; each sweep separates every overlapping pair it finds.
const MAX_SWEEPS: usize = 100;
/// Pairs are pushed to this distance, a hair beyond contact, so round-off leaves none overlapping.
const SEPARATED: f64 = CONTACT * (1.0 + 1e-9);
/// Small overlaps are pushed past contact by this factor (successive over-relaxation): chains of
/// touching spheres (a bed resting on the distributor) then clear in a few sweeps instead of
/// hundreds. The overshoot gap, 0.9 × the overlap, is kept below `OVERSHOOT_BELOW`.
const OVER_RELAXATION: f64 = 1.9;
/// Overlaps below this depth are over-relaxed; the gaps this opens (< 1e-4) are below the
/// default lubrication clamp ξ_min = 1e-4, so the hydrodynamics does not see them.
const OVERSHOOT_BELOW: f64 = 1e-4;
/// Candidate pairs: centre distance below contact plus this margin when the list was built. The
/// list serves every sweep until some sphere has moved `MARGIN / 2` since then (no pair outside it
/// can have come into contact before that), so a sweep costs a pass over the list, not a search.
const MARGIN: f64 = 0.5;
/// Overlap tolerated by the final check (round-off of packings built at exact contact).
const ROUND_OFF: f64 = 1e-12;

/// Exchanges the normal velocity components of approaching touching or overlapping pairs (eq 55),
/// reflects mobile spheres off fixed ones (eq 56), then pushes overlapping pairs apart along the
/// line of centres (mobile–mobile: half each, momentum-neutral; mobile–fixed: the mobile one) until
/// no pair overlaps. Candidate pairs come from the cell lists of neighbors.rs, so a sweep is O(N).
///
/// Jammed packings (spheres wedged between fixed ones, periodic rows at contact) can defeat the
/// pushes; should an overlap remain after `MAX_SWEEPS` sweeps while the positions `before` the
/// step had none, the spheres in it go back to where they were, at rest (they did not move:
/// X' = X means U' = 0), and so do any they then overlap, until none does. So no step ends with
/// an overlap (beyond round-off). Returns the number of collisions.
///
/// Candidate mobile–mobile and mobile–fixed pairs come from the cell lists of neighbors.rs and
/// are kept across sweeps (see `MARGIN`), so all sweeps together cost O(N) searches only when
/// the spheres move far.
pub fn resolve(
    cell: &Cell,
    pos: &mut [[f64; 2]],
    vel: &mut [[f64; 2]],
    fixed: &[[f64; 2]],
    before: &[[f64; 2]],
) -> usize {
    let mut collisions = 0;
    let mut candidates: Option<Candidates> = None;
    for sweep in 0..MAX_SWEEPS {
        if candidates.as_ref().is_none_or(|c| c.moved_past_margin(cell, pos)) {
            let Some(fresh) = Candidates::new(cell, pos, fixed, CONTACT + MARGIN) else { return collisions };
            candidates = Some(fresh);
        }
        let Some(c) = &candidates else { return collisions };
        let mut overlaps = 0;
        let mut next = c.mobile.iter().peekable();
        let mut next_fixed = c.fixed.iter().peekable();
        for a in 0..pos.len() {
            while let Some(&(_, b)) = next.next_if(|(i, _)| *i == a) {
                overlaps += separate_pair(cell, pos, vel, a, b, sweep == 0, &mut collisions);
            }
            while let Some(&(_, f)) = next_fixed.next_if(|(i, _)| *i == a) {
                overlaps += separate_fixed(cell, &mut pos[a], &mut vel[a], fixed[f], sweep == 0, &mut collisions);
            }
        }
        for p in pos.iter_mut() {
            *p = cell.wrap(*p);
        }
        if overlaps == 0 {
            return collisions;
        }
    }
    if before.len() == pos.len() && !overlaps_any(cell, before, fixed) {
        hold_jammed(cell, pos, vel, fixed, before);
    }
    collisions
}

/// Push for an overlap of depth `depth`: over-relaxed when small (see `OVER_RELAXATION`).
fn relaxed(depth: f64) -> f64 {
    if depth < OVERSHOOT_BELOW {
        OVER_RELAXATION * depth
    } else {
        depth
    }
}

/// Pairs closer than a range in the plane (any x/z image; a y-image is never closer than its
/// in-plane image), and the positions they were found at.
struct Candidates {
    /// Mobile pairs (i < j), sorted.
    mobile: Vec<(usize, usize)>,
    /// Mobile sphere and fixed sphere (index into `fixed`), sorted.
    fixed: Vec<(usize, usize)>,
    at: Vec<[f64; 2]>,
}

impl Candidates {
    /// One cell-list search over the mobile and fixed spheres together; None if a position is
    /// not finite (the step's blow-up check reports that).
    fn new(cell: &Cell, pos: &[[f64; 2]], fixed: &[[f64; 2]], range: f64) -> Option<Candidates> {
        let n = pos.len();
        let all: Vec<[f64; 2]> = pos.iter().chain(fixed).copied().collect();
        let (mut mobile, mut with_fixed) = (Vec::new(), Vec::new());
        for p in neighbors::pairs_in_plane(cell, &all, range).ok()? {
            match (p.i < n, p.j < n) {
                (true, true) => mobile.push((p.i, p.j)),
                (true, false) => with_fixed.push((p.i, p.j - n)),
                _ => {}
            }
        }
        for list in [&mut mobile, &mut with_fixed] {
            list.sort_unstable();
            list.dedup();
        }
        Some(Candidates { mobile, fixed: with_fixed, at: pos.to_vec() })
    }

    /// Whether some sphere has moved `MARGIN / 2` or more since the list was built.
    fn moved_past_margin(&self, cell: &Cell, pos: &[[f64; 2]]) -> bool {
        let limit = 0.25 * MARGIN * MARGIN;
        pos.iter().zip(&self.at).any(|(p, q)| {
            let d = cell.separation(*p, *q);
            d[0] * d[0] + d[1] * d[1] >= limit
        })
    }
}

/// Eq 55 for one mobile pair, then the push apart; returns 1 if the pair overlapped.
fn separate_pair(
    cell: &Cell,
    pos: &mut [[f64; 2]],
    vel: &mut [[f64; 2]],
    a: usize,
    b: usize,
    first_sweep: bool,
    collisions: &mut usize,
) -> usize {
    let d = cell.separation(pos[a], pos[b]);
    let r2 = d[0] * d[0] + d[1] * d[1];
    if r2 >= CONTACT * CONTACT {
        return 0;
    }
    let r = r2.sqrt().max(1e-12);
    let n = [d[0] / r, d[1] / r];
    // Eq 55: B = (vA − vB)·r̂ > 0 when approaching; swap the normal components.
    let b_n = (vel[a][0] - vel[b][0]) * n[0] + (vel[a][1] - vel[b][1]) * n[1];
    if first_sweep && b_n > 0.0 {
        *collisions += 1;
        for c in 0..2 {
            vel[a][c] -= b_n * n[c];
            vel[b][c] += b_n * n[c];
        }
    }
    let push = 0.5 * relaxed(SEPARATED - r);
    for c in 0..2 {
        pos[a][c] -= push * n[c];
        pos[b][c] += push * n[c];
    }
    1
}

/// Eq 56 for a mobile sphere against a fixed one, then the push out; returns 1 if they overlapped.
fn separate_fixed(
    cell: &Cell,
    p: &mut [f64; 2],
    v: &mut [f64; 2],
    f: [f64; 2],
    first_sweep: bool,
    collisions: &mut usize,
) -> usize {
    let d = cell.separation(*p, f);
    let r2 = d[0] * d[0] + d[1] * d[1];
    if r2 >= CONTACT * CONTACT {
        return 0;
    }
    let r = r2.sqrt().max(1e-12);
    let n = [d[0] / r, d[1] / r];
    // Eq 56: reflect the normal component of a sphere moving into a fixed one.
    let b_n = v[0] * n[0] + v[1] * n[1];
    if first_sweep && b_n > 0.0 {
        *collisions += 1;
        for c in 0..2 {
            v[c] -= 2.0 * b_n * n[c];
        }
    }
    let push = relaxed(SEPARATED - r);
    for c in 0..2 {
        p[c] -= push * n[c];
    }
    1
}

/// Whether any mobile–mobile or mobile–fixed pair is closer than contact (less round-off); true
/// for non-finite positions.
pub fn overlaps_any(cell: &Cell, pos: &[[f64; 2]], fixed: &[[f64; 2]]) -> bool {
    pos.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) || !overlapping(cell, pos, fixed).is_empty()
}

/// Mobile spheres in an overlap (mobile–mobile or mobile–fixed, beyond round-off).
fn overlapping(cell: &Cell, pos: &[[f64; 2]], fixed: &[[f64; 2]]) -> Vec<usize> {
    let Some(c) = Candidates::new(cell, pos, fixed, CONTACT - ROUND_OFF) else { return Vec::new() };
    let mut out: Vec<usize> =
        c.mobile.iter().flat_map(|&(i, j)| [i, j]).chain(c.fixed.iter().map(|&(i, _)| i)).collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Returns overlapping spheres to `before` (which has no overlap) at rest, growing the set until
/// no overlap is left; at worst every sphere holds its place.
fn hold_jammed(cell: &Cell, pos: &mut [[f64; 2]], vel: &mut [[f64; 2]], fixed: &[[f64; 2]], before: &[[f64; 2]]) {
    let mut held = vec![false; pos.len()];
    loop {
        let fresh: Vec<usize> = overlapping(cell, pos, fixed).into_iter().filter(|&i| !held[i]).collect();
        if fresh.is_empty() {
            return;
        }
        for i in fresh {
            (pos[i], vel[i], held[i]) = (before[i], [0.0, 0.0], true);
        }
    }
}
