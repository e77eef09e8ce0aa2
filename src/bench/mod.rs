//! Stage timings of one terminal-velocity evaluation, shared by
//! `stokesbed bench` and the page: the clock is a callback (`now_ms`), since
//! `std::time::Instant` panics on wasm32-unknown-unknown.
pub mod large;

use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::hydro::dense;
use crate::hydro::resistance::{Hydro, HydroConfig, Stage};
use crate::scene::{FarField, Gas, Hydrodynamics};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;

/// Thesis cell 17.5 × 2 × 50; taller cells keep larger N at the same area fraction.
pub const THESIS_CELL: [f64; 3] = [17.5, 2.0, 50.0];
/// Mobile counts of the benchmark (each with [`FIXED`] fixed spheres).
pub const SIZES: [usize; 5] = [25, 50, 100, 200, 400];
/// The distributor of the sedimentation preset: 5 fixed spheres at z = 1.
pub const FIXED: [[f64; 2]; 5] = [[1.75, 1.0], [5.25, 1.0], [8.75, 1.0], [12.25, 1.0], [15.75, 1.0]];
/// Largest in-plane area fraction N π / (L1 L3) before the cell is made taller.
pub use crate::packing::RESIZE_AREA_FRACTION;
/// Direct-sum tolerance timed against the table.
pub const DIRECT_TOLERANCE: f64 = 1e-10;

/// Timings of one size, milliseconds (medians over the repeats unless marked).
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub mobile: usize,
    pub fixed: usize,
    pub cell: [f64; 3],
    pub repeats: usize,
    /// M∞ by the direct Ewald sum (tolerance [`DIRECT_TOLERANCE`]).
    pub far_field_direct_ms: f64,
    /// M∞ from the pair table.
    pub far_field_table_ms: f64,
    /// Neighbour search and lubrication assembly.
    pub lubrication_ms: f64,
    /// Cholesky of M∞, K = I + C_Sᵀ L C_S, Cholesky of K.
    pub factorisation_ms: f64,
    /// Right-hand side and triangular solves.
    pub solve_ms: f64,
    /// One full evaluation (table far field): median and best.
    pub total_ms: f64,
    pub total_best_ms: f64,
    /// The naive path (explicit M∞⁻¹, then Cholesky of R_mm), median.
    pub naive_total_ms: f64,
    /// Dense flops of the fast path, n³/3 + 2m³/3 (n = 2(N_m + N_f), m = 2N_m), and of the
    /// naive one, 4n³/3, in Mflop.
    pub dense_mflop: f64,
    pub naive_dense_mflop: f64,
    /// dense_mflop / factorisation time.
    pub dense_gflops: f64,
    /// One-off per-cell set-up: pair table (including its Ewald sums) and direct Ewald.
    pub table_setup_ms: f64,
    pub direct_setup_ms: f64,
}

impl Row {
    /// Column names of [`Row::line`], aligned with it: the sizes, the stage medians, the total's
    /// median and best, the naive total, the fast path's dense Mflop and GFLOP/s, the cell's L3.
    pub const HEADER: &'static str =
        "   N+Nf direct_ms  table_ms  lub_ms  fact_ms  solve_ms  total_ms  best_ms  naive_ms  Mflop  GF/s     L3";

    /// This size as one line of the table (`stokesbed bench` and the page's benchmark box).
    pub fn line(&self) -> String {
        format!(
            "{:>7} {:>9.2} {:>9.3} {:>7.3} {:>8.3} {:>9.3} {:>9.3} {:>8.3} {:>9.2} {:>6.1} {:>5.1} {:>6}",
            format!("{}+{}", self.mobile, self.fixed),
            self.far_field_direct_ms,
            self.far_field_table_ms,
            self.lubrication_ms,
            self.factorisation_ms,
            self.solve_ms,
            self.total_ms,
            self.total_best_ms,
            self.naive_total_ms,
            self.dense_mflop,
            self.dense_gflops,
            self.cell[2]
        )
    }
}

/// The whole benchmark.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub rows: Vec<Row>,
    /// Single-thread dense matmul (faer, n = [`PEAK_N`]) in GFLOP/s: the practical limit.
    pub peak_gflops: f64,
}

impl Report {
    /// The line under the table: `peak (single-thread faer matmul, n = 512): 22.1 GFLOP/s`.
    pub fn peak_line(&self) -> String {
        format!("peak (single-thread faer matmul, n = {PEAK_N}): {:.1} GFLOP/s", self.peak_gflops)
    }

    /// The whole table: [`Row::HEADER`], one [`Row::line`] per size, [`Report::peak_line`];
    /// each line ends with a newline.
    pub fn table(&self) -> String {
        let mut text = format!("{}\n", Row::HEADER);
        for row in &self.rows {
            text += &row.line();
            text.push('\n');
        }
        text + &self.peak_line() + "\n"
    }
}

/// Matrix size of the peak measurement.
pub const PEAK_N: usize = 512;

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Seeded random sequential placement of `n` mobile spheres with centre distance ≥ 2.05 (also
/// from `fixed`), z ∈ [3, L3).
pub fn placement(cell: &Cell, n: usize, fixed: &[[f64; 2]], seed: u64) -> Result<Vec<[f64; 2]>> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(n);
    for _ in 0..10_000 * n.max(1) {
        if out.len() == n {
            return Ok(out);
        }
        let p = [rng.random::<f64>() * cell.l[0], 3.0 + rng.random::<f64>() * (cell.l[2] - 3.0)];
        let clear = |q: &[f64; 2]| {
            let d = cell.separation(p, *q);
            d[0] * d[0] + d[1] * d[1] >= 2.05 * 2.05
        };
        if out.iter().all(clear) && fixed.iter().all(clear) {
            out.push(p);
        }
    }
    if out.len() == n {
        Ok(out)
    } else {
        Err(Error::invalid("mobile", format!("placed only {} of {n} spheres", out.len())))
    }
}

/// The benchmark cell for `n` mobile spheres: the thesis cell, made taller beyond
/// [`RESIZE_AREA_FRACTION`].
pub fn cell_for(n: usize) -> Cell {
    let [l1, l2, l3] = THESIS_CELL;
    let needed = n as f64 * std::f64::consts::PI / (RESIZE_AREA_FRACTION * l1);
    Cell { l: [l1, l2, l3.max((needed / 10.0).ceil() * 10.0)] }
}

/// Runs `f` `repeats` times (at least once); returns each run's time.
fn repeat(now_ms: &dyn Fn() -> f64, repeats: usize, mut f: impl FnMut() -> Result<()>) -> Result<Vec<f64>> {
    (0..repeats.max(1))
        .map(|_| {
            let t = now_ms();
            f().map(|_| now_ms() - t)
        })
        .collect()
}

/// Times one size: `n` mobile spheres plus the 5 fixed ones, `repeats` evaluations each.
pub fn row(n: usize, repeats: usize, seed: u64, now_ms: &dyn Fn() -> f64) -> Result<Row> {
    let cell = cell_for(n);
    let fixed = FIXED.to_vec();
    let mobile = placement(&cell, n, &fixed, seed)?;
    let forces = vec![[0.0, -1.0]; n];
    let t0 = now_ms();
    let full = Hydro::new(cell, HydroConfig::default())?;
    let table_setup_ms = now_ms() - t0;
    let direct_cfg = HydroConfig {
        tier: Hydrodynamics::FarField,
        far_field: FarField::Direct { tolerance: DIRECT_TOLERANCE },
        ..HydroConfig::default()
    };
    let t0 = now_ms();
    let direct = Hydro::new(cell, direct_cfg)?;
    let direct_setup_ms = now_ms() - t0;

    let mut stages: [Vec<f64>; 4] = Default::default();
    let mut totals = Vec::new();
    for _ in 0..repeats.max(1) {
        let mut last = now_ms();
        let start = last;
        let mut mark = |s: Stage| {
            let t = now_ms();
            stages[s as usize].push(t - last);
            last = t;
        };
        full.solve_timed(&mobile, &fixed, &forces, &Gas::None, &mut Default::default(), &mut mark)?;
        totals.push(now_ms() - start);
    }
    let direct_ms = repeat(now_ms, 1, || direct.mobility_matrix(&mobile, &fixed).map(|_| ()))?;
    let naive =
        repeat(now_ms, repeats.div_ceil(4), || full.solve_explicit(&mobile, &fixed, &forces, &Gas::None).map(|_| ()))?;
    let (nn, m) = (2.0 * (n + fixed.len()) as f64, 2.0 * n as f64);
    let dense_mflop = (nn.powi(3) / 3.0 + 2.0 * m.powi(3) / 3.0) * 1e-6;
    let [ff, lub, fact, solve] = stages.map(median);
    Ok(Row {
        mobile: n,
        fixed: fixed.len(),
        cell: cell.l,
        repeats: totals.len(),
        far_field_direct_ms: median(direct_ms),
        far_field_table_ms: ff,
        lubrication_ms: lub,
        factorisation_ms: fact,
        solve_ms: solve,
        total_ms: median(totals.clone()),
        total_best_ms: totals.iter().copied().fold(f64::INFINITY, f64::min),
        naive_total_ms: median(naive),
        dense_mflop,
        naive_dense_mflop: 4.0 * nn.powi(3) / 3.0 * 1e-6,
        dense_gflops: dense_mflop / fact,
        table_setup_ms,
        direct_setup_ms,
    })
}

/// Single-thread dense matmul throughput (GFLOP/s), best of `repeats`.
pub fn peak_gflops(repeats: usize, now_ms: &dyn Fn() -> f64) -> f64 {
    let n = PEAK_N;
    let a: Vec<f64> = (0..n * n).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let t = now_ms();
        let c = dense::matmul(&a, &a, n);
        let dt = now_ms() - t;
        if c[0].is_finite() {
            best = best.min(dt);
        }
    }
    2.0 * (n as f64).powi(3) / best * 1e-6
}

/// All sizes of [`SIZES`]; `progress` sees each row as it completes.
pub fn run(repeats: usize, seed: u64, now_ms: &dyn Fn() -> f64, progress: &mut dyn FnMut(&Row)) -> Result<Report> {
    let peak = peak_gflops(5, now_ms);
    let mut rows = Vec::new();
    for n in SIZES {
        let r = row(n, repeats, seed, now_ms)?;
        progress(&r);
        rows.push(r);
    }
    Ok(Report { rows, peak_gflops: peak })
}
