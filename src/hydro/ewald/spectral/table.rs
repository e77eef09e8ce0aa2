//! The y-folded real-space kernel as a function of the in-plane distance ρ: the sum over the
//! y-images n2 L2 of eq 29 (with the RPY overlap form below r = 2), R(ρ) = a(ρ) I + b(ρ) ρ̂ρ̂,
//! interpolated by Chebyshev polynomials on short pieces of [0, rc] that break where an image
//! crosses r = 2 (ρ² = 4 − (n2 L2)²), so each piece is smooth (docs/MODEL.md §Far field).

use super::super::real_space::y_column;

/// Polynomial degree + 1 and the longest piece: interpolation error ≲ 1e-14 (smooth pieces of
/// functions that vary on scales ≳ 1/ξ ≥ 1/2).
const NODES: usize = 12;
const PIECE: f64 = 0.25;

/// Width of the bins of ρ that index the pieces: each bin's entry is the piece holding its
/// left edge, so finding a piece is a load and a step or two, not a binary search (whose
/// unpredictable branches were most of an evaluation's cost).
const BIN: f64 = PIECE / 2.0;

/// Chebyshev pieces of (a(ρ), b(ρ)) on [0, rc].
pub(super) struct RadialTable {
    starts: Vec<f64>,
    ends: Vec<f64>,
    coef: Vec<[[f64; 2]; NODES]>,
    /// Per bin [k BIN, (k + 1) BIN): the last piece starting at or before k BIN.
    first: Vec<u32>,
}

impl RadialTable {
    pub(super) fn new(xi: f64, l2: f64, rc: f64) -> RadialTable {
        let mut breaks = vec![0.0, rc];
        let mut n2 = 0.0;
        while n2 * l2 < 2.0 {
            let rho = (4.0 - (n2 * l2) * (n2 * l2)).sqrt();
            if rho > 0.0 && rho < rc {
                breaks.push(rho);
            }
            n2 += 1.0;
        }
        breaks.sort_by(f64::total_cmp);
        let mut table = RadialTable { starts: Vec::new(), ends: Vec::new(), coef: Vec::new(), first: Vec::new() };
        for w in breaks.windows(2) {
            let pieces = ((w[1] - w[0]) / PIECE).ceil().max(1.0) as usize;
            let len = (w[1] - w[0]) / pieces as f64;
            for p in 0..pieces {
                let a = w[0] + p as f64 * len;
                table.push(a, if p + 1 == pieces { w[1] } else { a + len }, |rho| {
                    let (sa, sb) = y_column(xi, l2, rc, rho * rho, false);
                    [sa, sb * rho * rho]
                });
            }
        }
        let bins = (rc / BIN).ceil() as usize + 1;
        table.first = (0..bins).map(|k| table.piece_from(0, k as f64 * BIN) as u32).collect();
        table
    }

    /// The last piece from `i` on that starts at or before ρ (`i` if none does).
    #[inline]
    fn piece_from(&self, mut i: usize, rho: f64) -> usize {
        while i + 1 < self.starts.len() && self.starts[i + 1] <= rho {
            i += 1;
        }
        i
    }

    /// Chebyshev coefficients of f on [a, b] from its values at the first-kind nodes.
    fn push(&mut self, a: f64, b: f64, f: impl Fn(f64) -> [f64; 2]) {
        let n = NODES as f64;
        let theta = |k: usize| std::f64::consts::PI * (k as f64 + 0.5) / n;
        let vals: Vec<[f64; 2]> = (0..NODES).map(|k| f(0.5 * (a + b) + 0.5 * (b - a) * theta(k).cos())).collect();
        let mut c = [[0.0; 2]; NODES];
        for (j, cj) in c.iter_mut().enumerate() {
            for (k, v) in vals.iter().enumerate() {
                let t = (j as f64 * theta(k)).cos();
                cj[0] += v[0] * t;
                cj[1] += v[1] * t;
            }
            let s = if j == 0 { 1.0 / n } else { 2.0 / n };
            cj[0] *= s;
            cj[1] *= s;
        }
        self.starts.push(a);
        self.ends.push(b);
        self.coef.push(c);
    }

    /// (a(ρ), b(ρ)) for 0 ≤ ρ ≤ rc (clamped to the table outside).
    #[inline]
    pub(super) fn eval(&self, rho: f64) -> (f64, f64) {
        let bin = ((rho / BIN) as usize).min(self.first.len() - 1);
        let i = self.piece_from(self.first[bin] as usize, rho);
        let (a, b) = (self.starts[i], self.ends[i]);
        let t = ((2.0 * rho - a - b) / (b - a)).clamp(-1.0, 1.0);
        // Clenshaw recurrence for both series.
        let c = &self.coef[i];
        let (mut b1, mut b2) = ([0.0; 2], [0.0; 2]);
        for cj in c[1..].iter().rev() {
            let next = [2.0 * t * b1[0] - b2[0] + cj[0], 2.0 * t * b1[1] - b2[1] + cj[1]];
            b2 = b1;
            b1 = next;
        }
        (t * b1[0] - b2[0] + c[0][0], t * b1[1] - b2[1] + c[0][1])
    }
}
