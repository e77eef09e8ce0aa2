//! Measures of a window that stand alone: contact clusters and the period of h(t).
use super::{CLUSTER_GAP, PERIOD_CORRELATION};
use crate::cell::min_image;

/// Contact clusters (gap < `CLUSTER_GAP`, periodic in x, and in z when `wrap_z`) by union–find
/// over all pairs: the number-weighted mean size Σs²/Σs and the largest cluster over N.
pub fn clusters(pos: &[[f64; 2]], cell: [f64; 3], wrap_z: bool) -> (f64, f64) {
    let n = pos.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let reach = (2.0 + CLUSTER_GAP) * (2.0 + CLUSTER_GAP);
    for i in 0..n {
        for j in i + 1..n {
            let dx = min_image(pos[i][0] - pos[j][0], cell[0]);
            let dz = pos[i][1] - pos[j][1];
            let dz = if wrap_z { min_image(dz, cell[2]) } else { dz };
            if dx * dx + dz * dz < reach {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a] = b;
            }
        }
    }
    let mut size = vec![0usize; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        size[r] += 1;
    }
    let largest = size.iter().copied().max().unwrap_or(0);
    (size.iter().map(|&s| (s * s) as f64).sum::<f64>() / n as f64, largest as f64 / n as f64)
}

/// First autocorrelation maximum after the first zero crossing, if above `PERIOD_CORRELATION`:
/// its lag × `dt`. Needs at least two periods in the series.
pub fn period(h: &[f64], dt: f64) -> Option<f64> {
    let n = h.len();
    if n < 8 {
        return None;
    }
    let m = h.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = h.iter().map(|v| v - m).collect();
    let c0: f64 = d.iter().map(|v| v * v).sum();
    if c0 <= 1e-12 * n as f64 {
        return None;
    }
    let ac: Vec<f64> = (0..=n / 2).map(|k| (0..n - k).map(|i| d[i] * d[i + k]).sum::<f64>() / c0).collect();
    let zero = ac.iter().position(|&c| c < 0.0)?;
    let (lag, &best) = ac.iter().enumerate().skip(zero).max_by(|a, b| a.1.total_cmp(b.1))?;
    (best >= PERIOD_CORRELATION && lag < ac.len() - 1).then_some(lag as f64 * dt)
}
