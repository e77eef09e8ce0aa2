//! Neighbour search by cell lists in the periodic cell (docs/MODEL.md §Near field).
//!
//! All centres lie in one plane y = 0, so the images of sphere j seen from sphere i are
//! r_j − r_i + (n1 L1, n2 L2, n3 L3). The lubrication cutoff (4) exceeds L2/2 in the thesis cell
//! (L2 = 2), so the y-images are looped explicitly (every |n2| L2 < cutoff, i.e. n2 ∈ {−1, 0, 1}
//! there) and each image keeps its own 3-D separation. In x and z the images within the cutoff are
//! found from the minimum image; cells with L1 or L3 < 2·cutoff simply yield several images.
use crate::cell::{min_image, Cell};
use crate::error::{Error, Result};

/// One sphere pair (one periodic image): `i < j`, `d` = 3-D separation of the image of j from i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    pub i: usize,
    pub j: usize,
    pub d: [f64; 3],
}

impl Pair {
    /// Centre distance |d|.
    pub fn distance(&self) -> f64 {
        (self.d[0] * self.d[0] + self.d[1] * self.d[1] + self.d[2] * self.d[2]).sqrt()
    }
}

/// Largest number of periodic images within the cutoff of one pair (bounds the work).
const MAX_IMAGES: f64 = 1e5;
/// Largest number of bins per direction (bounds memory for huge cells).
const MAX_BINS: usize = 1024;

/// Integer offsets n with |d + n l| < c (d already reduced to the minimum image).
fn image_range(d: f64, l: f64, c: f64) -> std::ops::RangeInclusive<i64> {
    ((-c - d) / l).ceil() as i64..=((c - d) / l).floor() as i64
}

/// Bin count along a side of length `l` for bins at least `c` wide.
fn bins(l: f64, c: f64) -> usize {
    ((l / c).floor() as usize).clamp(1, MAX_BINS)
}

/// Neighbour bins of bin `b` among `n` (periodic, each once): b−1, b, b+1, or all when n < 3.
fn neighbour_bins(b: usize, n: usize) -> impl Iterator<Item = usize> {
    let three = [(b + n - 1) % n, b, (b + 1) % n];
    (0..n.min(3)).map(move |k| if n >= 3 { three[k] } else { k })
}

/// All pairs i < j (every periodic image, y-images included) with centre distance < `cutoff`,
/// found with cell lists (O(N) for bounded density). Positions may lie anywhere (wrapped here).
pub fn pairs_within(cell: &Cell, pos: &[[f64; 2]], cutoff: f64) -> Result<Vec<Pair>> {
    pairs(cell, pos, cutoff, true)
}

/// [`pairs_within`] without the y-images (n_y = 0 only, `d[1] == 0`): the same pairs and order
/// as filtering its result, without generating the images first.
pub fn pairs_in_plane(cell: &Cell, pos: &[[f64; 2]], cutoff: f64) -> Result<Vec<Pair>> {
    pairs(cell, pos, cutoff, false)
}

/// [`pairs_in_plane`] handed to `visit` one at a time instead of collected, in the same order:
/// by increasing i (so a caller can build rows as they come).
pub fn visit_pairs_in_plane(cell: &Cell, pos: &[[f64; 2]], cutoff: f64, visit: impl FnMut(Pair)) -> Result<()> {
    search(cell, pos, cutoff, false, visit)
}

fn pairs(cell: &Cell, pos: &[[f64; 2]], cutoff: f64, y_images: bool) -> Result<Vec<Pair>> {
    let mut out = Vec::new();
    search(cell, pos, cutoff, y_images, |p| out.push(p))?;
    Ok(out)
}

/// The pairs within `cutoff`, to `visit` by increasing i (the outer loop runs over the spheres).
fn search(cell: &Cell, pos: &[[f64; 2]], cutoff: f64, y_images: bool, mut visit: impl FnMut(Pair)) -> Result<()> {
    if !(cutoff.is_finite() && cutoff > 0.0) {
        return Err(Error::invalid("cutoff", format!("must be a positive finite distance, got {cutoff}")));
    }
    let images: f64 = cell.l.iter().map(|l| 2.0 * cutoff / l + 1.0).product();
    if images > MAX_IMAGES {
        return Err(Error::invalid("cutoff", format!("{cutoff} spans {images:.0} cell images (at most {MAX_IMAGES})")));
    }
    if let Some(i) = pos.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err(Error::invalid(format!("positions[{i}]"), "must be finite"));
    }
    let [l1, l2, l3] = cell.l;
    let (nb1, nb3) = (bins(l1, cutoff), bins(l3, cutoff));
    let bin_of = |p: [f64; 2]| {
        let w = cell.wrap(p);
        let b1 = ((w[0] / l1 * nb1 as f64) as usize).min(nb1 - 1);
        let b3 = ((w[1] / l3 * nb3 as f64) as usize).min(nb3 - 1);
        (b1, b3)
    };
    // Counting sort of the spheres by bin.
    let mut start = vec![0usize; nb1 * nb3 + 1];
    let which: Vec<(usize, usize)> = pos.iter().map(|&p| bin_of(p)).collect();
    for &(b1, b3) in &which {
        start[b1 * nb3 + b3 + 1] += 1;
    }
    for k in 0..nb1 * nb3 {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; pos.len()];
    for (i, &(b1, b3)) in which.iter().enumerate() {
        order[fill[b1 * nb3 + b3]] = i;
        fill[b1 * nb3 + b3] += 1;
    }
    let ny = if y_images { (cutoff / l2).floor() as i64 } else { 0 };
    let c2 = cutoff * cutoff;
    // Wide cells (the usual case): only the minimum image can be within the cutoff in x and z.
    let wide = l1 > 2.0 * cutoff && l3 > 2.0 * cutoff;
    let mut push = |i: usize, j: usize, dx: f64, dz: f64| {
        let rho2 = dx * dx + dz * dz;
        if rho2 < c2 {
            for m2 in -ny..=ny {
                let dy = m2 as f64 * l2;
                if rho2 + dy * dy < c2 {
                    visit(Pair { i, j, d: [dx, dy, dz] });
                }
            }
        }
    };
    for (i, &(b1, b3)) in which.iter().enumerate() {
        for n1 in neighbour_bins(b1, nb1) {
            for n3 in neighbour_bins(b3, nb3) {
                let k = n1 * nb3 + n3;
                for &j in &order[start[k]..start[k + 1]] {
                    if j <= i {
                        continue;
                    }
                    let dx = min_image(pos[j][0] - pos[i][0], l1);
                    let dz = min_image(pos[j][1] - pos[i][1], l3);
                    if wide {
                        push(i, j, dx, dz);
                        continue;
                    }
                    for m1 in image_range(dx, l1, cutoff) {
                        for m3 in image_range(dz, l3, cutoff) {
                            push(i, j, dx + m1 as f64 * l1, dz + m3 as f64 * l3);
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// The closest pair (i < j) by minimum-image in-plane distance, brute force O(N²); `None` for
/// fewer than two spheres. Distinct y-images are always farther than the in-plane image.
pub fn closest_pair(cell: &Cell, pos: &[[f64; 2]]) -> Option<(usize, usize, f64)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let d = cell.separation(pos[i], pos[j]);
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if best.is_none_or(|b| r < b.2 || r.is_nan()) {
                best = Some((i, j, r));
            }
        }
    }
    best
}
