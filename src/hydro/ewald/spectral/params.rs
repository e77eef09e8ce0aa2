//! Parameters of the spectral Ewald sum (docs/MODEL.md §Far field, spectral summation) from a
//! target accuracy ε and ξ: the real-space cutoff, the wave-space cutoff k_N (grid Nyquist), the
//! grid, and the Gaussian's shape η and support (Lindbo & Tornberg 2011); and the cost model
//! that picks ξ.

use super::super::real_space::real_cutoff;
use super::super::reciprocal::recip_envelope;
use super::real::SINGLE_FROM;
use crate::cell::Cell;
use std::f64::consts::PI;

/// Largest grid (nodes) and 1-D Gaussian support accepted: bounds memory and per-apply work.
const MAX_GRID: usize = 1 << 24;
const MAX_SUPPORT: usize = 64;
/// Most terms (grid nodes × y-modes) the y-folded wave multiplier's set-up may sum: about two
/// seconds. The model's cells are one layer thick in y; a cell hundreds of radii thick would
/// make the set-up run for minutes.
const MAX_WAVE_TERMS: f64 = (1u64 << 27) as f64;
/// Budgets of the three truncations (real-space tail, wave tail, Gaussian truncation and
/// aliasing) per unit of the requested relative tolerance. The bounds they enter are per
/// matrix entry and conservative: measured, each budget ε gives a relative error of M∞F of
/// ≲ 0.01 ε (real), ≪ ε (wave: the aliasing bound on the grid is the stricter) and ≲ 0.3 ε
/// (Gaussian), tests/core/spectral.rs.
const REAL_PER_TOL: f64 = 5.0;
const WAVE_PER_TOL: f64 = 5.0;
const GAUSS_PER_TOL: f64 = 1.0;
/// Upper bound on η: the deconvolved wave kernel decays like e^{−(1−η)k²/4ξ²}.
const MAX_ETA: f64 = 0.6;

/// Everything the sum needs for one cell, ε and ξ.
#[derive(Clone, Debug)]
pub(super) struct Params {
    pub(super) xi: f64,
    /// Real-space cutoff (in-plane pair images with ρ < rc are summed with their y-images).
    pub(super) rc: f64,
    /// Grid nodes in x and z.
    pub(super) mx: usize,
    pub(super) mz: usize,
    /// Gaussian g(x) ∝ exp(−α|x|²), α = 2ξ²/η, truncated at |x_a| ≤ w per direction.
    pub(super) eta: f64,
    pub(super) w: f64,
    /// Stencil lengths in x and z (nodes within w of a centre, at most).
    pub(super) px: usize,
    pub(super) pz: usize,
    /// Largest |m2| kept in the y-fold of the wave coefficients.
    pub(super) m2max: usize,
    /// Whether the real-space blocks are held in single precision (`real::SINGLE_FROM`).
    pub(super) single_real: bool,
}

impl Params {
    /// Parameters for relative accuracy `tol` of M∞F.
    pub(super) fn new(cell: &Cell, tol: f64, xi: f64) -> Result<Params, String> {
        let [l1, l2, l3] = cell.l;
        let vol = l1 * l2 * l3;
        let (eps_real, eps_wave, eps_gauss) = (REAL_PER_TOL * tol, WAVE_PER_TOL * tol, GAUSS_PER_TOL * tol);
        let rc = real_cutoff(cell, xi, eps_real);
        // Gaussian exp(−α x²), α = 2ξ²/η, truncated where it has fallen to e^{−L}.
        // Aliasing: grid mode k picks up ĝ(k − 2π/h)/ĝ(k) · C(k), largest near k* = ηπ/h where
        // it is exp(−η(2 − η)π²/(4ξ²h²)) times the eq 30 polynomial (1 + k²/3)(1 + y + 2y²),
        // y = k²/4ξ²; L = ln(polynomial(k*)/eps) and η(2 − η) = 4u²L with u = ξh/π (fixed point).
        // η ≤ MAX_ETA bounds h.
        let kn_wave = wave_cutoff(cell, xi, eps_wave);
        let mut big_l = (1.0 / eps_gauss).ln();
        let mut grid = (0, 0, 0.0, 0.0);
        for _ in 0..4 {
            let kn = kn_wave.max(xi * (4.0 * big_l / (1.0 - (1.0 - MAX_ETA).powi(2))).sqrt());
            let h = PI / kn;
            let (nx, nz) = ((l1 / h).ceil() + 1.0, (l3 / h).ceil() + 1.0);
            if nx * nz > MAX_GRID as f64 {
                return Err(format!(
                    "spectral Ewald grid {nx} × {nz} exceeds {MAX_GRID} nodes (tolerance too fine for this cell)"
                ));
            }
            let (mx, mz) = (smooth_at_least(nx as usize), smooth_at_least(nz as usize));
            if mx.saturating_mul(mz) > MAX_GRID {
                return Err(format!(
                    "spectral Ewald grid {mx} × {mz} exceeds {MAX_GRID} nodes (tolerance too fine for this cell)"
                ));
            }
            let hmax = (l1 / mx as f64).max(l3 / mz as f64);
            let u = xi * hmax / PI;
            let eta = 1.0 - (1.0 - 4.0 * u * u * big_l).max(0.0).sqrt();
            grid = (mx, mz, eta, big_l);
            let k = eta * PI / hmax;
            let y = k * k / (4.0 * xi * xi);
            big_l = ((1.0 + k * k / 3.0) * (1.0 + y + 2.0 * y * y) / eps_gauss).ln();
        }
        let (mx, mz, eta, big_l) = grid;
        let (hx, hz) = (l1 / mx as f64, l3 / mz as f64);
        let w = (big_l * eta / 2.0).sqrt() / xi;
        let px = (2.0 * w / hx).floor() as usize + 1;
        let pz = (2.0 * w / hz).floor() as usize + 1;
        if px.max(pz) > MAX_SUPPORT {
            return Err(format!("spectral Ewald support {px} × {pz} exceeds {MAX_SUPPORT} (tolerance too fine)"));
        }
        let mut ky = 2.0 * xi;
        while recip_envelope(xi, vol, ky) > eps_wave * 1e-12 {
            ky *= 1.1;
        }
        let m2max = (ky * l2 / (2.0 * PI)).floor() as usize;
        let terms = (mx * mz) as f64 * (2 * m2max + 1) as f64;
        if terms > MAX_WAVE_TERMS {
            return Err(format!(
                "the spectral Ewald set-up would sum {mx} × {mz} nodes × {} y-modes, more than {MAX_WAVE_TERMS} \
                 terms (L2 = {l2} is too thick for tolerance {tol:e}; use a thinner cell or a looser tolerance)",
                2 * m2max + 1
            ));
        }
        Ok(Params { xi, rc, mx, mz, eta, w, px, pz, m2max, single_real: tol >= SINGLE_FROM })
    }

    /// Estimated cost (ns) of one apply plus 1/20 of a prepare, at an in-plane area fraction of
    /// 1/2 (a packed bed: N = A/(2π) spheres): two complex FFTs with the transposes and the wave
    /// multiply, spreading and gathering, and the real-space blocks (one half pair ≈ 3.7 ns per
    /// apply, ≈ 130 ns to find and tabulate). Constants fitted to release timings on one x86-64
    /// core at N = 10 000.
    pub(super) fn apply_cost(&self, cell: &Cell) -> f64 {
        let area = cell.l[0] * cell.l[2];
        let n = area / (2.0 * PI);
        let g = (self.mx * self.mz) as f64;
        let fft = 0.55 * 2.0 * g * g.log2() + 3.0 * g;
        let grid = 0.77 * 2.0 * n * (self.px * self.pz) as f64;
        let real = 10.0 * n * (0.25 * self.rc * self.rc).min(n / 2.0);
        fft + grid + real
    }
}

/// Smallest integer ≥ n whose only prime factors are 2, 3 and 5 (fast FFT sizes).
fn smooth_at_least(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// In-plane wave coefficient envelope at |k| = s: Σ_{m2} of the eq 30 envelope at
/// K = (s, 2πm2/L2) (K = 0 excluded), bounding every entry of the y-folded 2×2 coefficient.
fn folded_envelope(cell: &Cell, xi: f64, vol: f64, s: f64, m2max: i64) -> f64 {
    let by = 2.0 * PI / cell.l[1];
    (-m2max..=m2max)
        .map(|m2| (s * s + (m2 as f64 * by).powi(2)).sqrt())
        .filter(|&k| k > 0.0)
        .map(|k| recip_envelope(xi, vol, k))
        .sum()
}

/// Wave-space cutoff k_N: the smallest radius such that the y-folded envelope summed over the
/// in-plane lattice points beyond it is below `eps` (lattice points binned by |k|, each bin
/// counted at its lower edge).
fn wave_cutoff(cell: &Cell, xi: f64, eps: f64) -> f64 {
    let [l1, l2, l3] = cell.l;
    let vol = l1 * l2 * l3;
    let mut kmax = 2.0 * xi;
    let m2max = |k: f64| (k * l2 / (2.0 * PI)).floor() as i64;
    while folded_envelope(cell, xi, vol, kmax, m2max(kmax)) > eps * 1e-8 {
        kmax *= 1.1;
    }
    let nb = 2000;
    let bw = kmax / nb as f64;
    let mut count = vec![0u64; nb + 1];
    let (b1, b3) = (2.0 * PI / l1, 2.0 * PI / l3);
    let m1max = (kmax / b1).floor() as i64;
    for m1 in -m1max..=m1max {
        let k1 = m1 as f64 * b1;
        let rem = (kmax * kmax - k1 * k1).max(0.0).sqrt();
        let m3max = (rem / b3).floor() as i64;
        for m3 in -m3max..=m3max {
            let k3 = m3 as f64 * b3;
            let bin = (((k1 * k1 + k3 * k3).sqrt() / bw) as usize).min(nb);
            count[bin] += 1;
        }
    }
    let mut tail = 0.0;
    for b in (1..=nb).rev() {
        let s = b as f64 * bw;
        tail += count[b] as f64 * folded_envelope(cell, xi, vol, s, m2max(kmax));
        if tail >= eps {
            return s + bw;
        }
    }
    bw
}
