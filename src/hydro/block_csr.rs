//! Block-sparse matrices of 2×2 in-plane blocks (the lubrication corrections, thesis eqs 32–50)
//! in compressed rows: built from (row, column, block) entries, applied to vectors and to the
//! dense Cholesky factor of the congruence path (`resistance/fixed.rs`).
use crate::hydro::dense;

/// One 2×2 in-plane block of a block-sparse matrix: (row sphere, column sphere, block).
pub type Block = (usize, usize, [[f64; 2]; 2]);

/// Block-sparse symmetric matrix (2×2 blocks) in compressed rows.
pub struct BlockCsr {
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<[[f64; 2]; 2]>,
}

impl BlockCsr {
    /// Number of block rows (spheres).
    pub fn rows(&self) -> usize {
        self.start.len() - 1
    }

    /// The stored blocks as (row, column, block), rows ascending, columns ascending in a row.
    pub fn blocks(&self) -> impl Iterator<Item = (usize, usize, &[[f64; 2]; 2])> {
        (0..self.rows())
            .flat_map(move |i| (self.start[i]..self.start[i + 1]).map(move |k| (i, self.col[k], &self.val[k])))
    }

    /// y += scale · L x (x, y interleaved x1, z1, x2, …).
    pub fn mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        for (i, j, b) in self.blocks() {
            let (x0, x1) = (x[2 * j], x[2 * j + 1]);
            y[2 * i] += scale * (b[0][0] * x0 + b[0][1] * x1);
            y[2 * i + 1] += scale * (b[1][0] * x0 + b[1][1] * x1);
        }
    }

    /// From (row, column, block) entries over `n` spheres: bucketed by row, sorted by column
    /// within each row, duplicates (y-images, diagonal sums) added up.
    pub fn new(n: usize, entries: Vec<Block>) -> BlockCsr {
        let mut count = vec![0usize; n + 1];
        entries.iter().for_each(|e| count[e.0 + 1] += 1);
        (0..n).for_each(|i| count[i + 1] += count[i]);
        let mut fill = count.clone();
        let mut rows: Vec<(usize, [[f64; 2]; 2])> = vec![(0, [[0.0; 2]; 2]); entries.len()];
        for (i, j, b) in entries {
            rows[fill[i]] = (j, b);
            fill[i] += 1;
        }
        let (mut start, mut col, mut val): (Vec<usize>, Vec<usize>, Vec<[[f64; 2]; 2]>) =
            (vec![0; n + 1], Vec::new(), Vec::new());
        for i in 0..n {
            let row = &mut rows[count[i]..count[i + 1]];
            row.sort_unstable_by_key(|e| e.0);
            for &(j, b) in row.iter() {
                match val.last_mut() {
                    Some(v) if col.len() > start[i] && col.last() == Some(&j) => {
                        (0..2).for_each(|a| (0..2).for_each(|c| v[a][c] += b[a][c]))
                    }
                    _ => {
                        col.push(j);
                        val.push(b);
                    }
                }
            }
            start[i + 1] = col.len();
        }
        BlockCsr { start, col, val }
    }

    /// G = L C into `g` (m × m column-major, m = 2n) for C lower triangular (zero above the
    /// diagonal). Block columns j with 2j + 1 < k meet zeros of column k; a per-row cursor over
    /// the column-sorted entries skips them. Four columns at a time share each block load.
    pub fn mul_lower(&self, c: dense::Lower<'_>, mut g: Vec<f64>) -> Vec<f64> {
        let m = c.n;
        let mut first = self.start[..self.start.len() - 1].to_vec();
        let mut k = 0;
        while k < m {
            let w = (m - k).min(4);
            // Columns from row k down (rows above k are zero in all four).
            let x: [&[f64]; 4] = std::array::from_fn(|q| {
                let col = k + q.min(w - 1);
                &c.data[col * c.ld + k..col * c.ld + m]
            });
            for (i, f) in first.iter_mut().enumerate() {
                let end = self.start[i + 1];
                while *f < end && 2 * self.col[*f] + 1 < k {
                    *f += 1;
                }
                let mut y = [[0.0; 2]; 4];
                for (&j, b) in self.col[*f..end].iter().zip(&self.val[*f..end]) {
                    // k is a multiple of 4, so the cursor left 2j ≥ k: rows 2j − k, 2j + 1 − k.
                    let r = 2 * j - k;
                    for (yq, xq) in y.iter_mut().zip(&x) {
                        let (x0, x1) = (xq[r], xq[r + 1]);
                        yq[0] += b[0][0] * x0 + b[0][1] * x1;
                        yq[1] += b[1][0] * x0 + b[1][1] * x1;
                    }
                }
                for (q, yq) in y.iter().enumerate().take(w) {
                    g[(k + q) * m + 2 * i..(k + q) * m + 2 * i + 2].copy_from_slice(yq);
                }
            }
            k += w;
        }
        g
    }
}
