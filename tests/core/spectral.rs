//! Spectral Ewald M∞ (docs/MODEL.md §Far field, spectral summation) against the dense Ewald sum.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use stokesbed::cell::Cell;
use stokesbed::hydro::ewald::*;

const THESIS: Cell = Cell { l: [17.5, 2.0, 35.0] };
const SQUARE: Cell = Cell { l: [20.0, 2.0, 20.0] };
const WIDE: Cell = Cell { l: [70.0, 2.0, 100.0] };

/// `n` centres at least `min_dist` apart (minimum image), uniform in the cell.
fn random_pos(rng: &mut Rng, cell: Cell, n: usize, min_dist: f64) -> Vec<[f64; 2]> {
    let [l1, _, l3] = cell.l;
    let mut pos: Vec<[f64; 2]> = Vec::new();
    while pos.len() < n {
        let p = [rng.next() * l1, rng.next() * l3];
        let ok = pos.iter().all(|q| {
            let d = cell.separation(*q, p);
            d[0] * d[0] + d[1] * d[1] >= min_dist * min_dist
        });
        if ok {
            pos.push(p);
        }
    }
    pos
}

fn random_forces(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..2 * n).map(|_| 2.0 * rng.next() - 1.0).collect()
}

fn dense_apply(m: &[f64], x: &[f64]) -> Vec<f64> {
    let w = x.len();
    (0..w).map(|i| (0..w).map(|j| m[i * w + j] * x[j]).sum()).collect()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    let d: Vec<f64> = got.iter().zip(want).map(|(a, b)| a - b).collect();
    norm(&d) / norm(want)
}

fn spectral_apply(s: &Spectral, pos: &[[f64; 2]], x: &[f64]) -> Vec<f64> {
    let mut op = s.prepare(pos).unwrap();
    let mut y = vec![0.0; x.len()];
    op.apply(x, &mut y);
    y
}

/// Relative error of the spectral M∞F against the dense Ewald sum at tol·1e-3, for one F.
fn error_vs_dense(cell: Cell, tol: f64, pos: &[[f64; 2]], seed: u64) -> f64 {
    let dense = Ewald::new_fast(cell, tol * 1e-3).unwrap().mobility(pos);
    let f = random_forces(&mut Rng(seed), pos.len());
    let s = Spectral::new(cell, tol).unwrap();
    rel_err(&spectral_apply(&s, pos, &f), &dense_apply(&dense, &f))
}

#[test]
fn matches_dense_ewald_at_each_tolerance_and_cell() {
    for (tol, cells) in [(1e-3, [THESIS, SQUARE, WIDE]), (1e-6, [THESIS, SQUARE, WIDE]), (1e-9, [THESIS, SQUARE, WIDE])]
    {
        for cell in cells {
            for n in [1, 2, 40] {
                let pos = random_pos(&mut Rng(n as u64 + 7), cell, n, 2.0);
                let e = error_vs_dense(cell, tol, &pos, 3);
                assert!(e <= tol, "tol {tol:e} cell {:?} N {n}: relative error {e:e}", cell.l);
            }
        }
    }
}

/// A jittered square lattice of `n` centres filling the cell (spacing ≥ 2.4 assumed).
#[cfg(not(target_arch = "wasm32"))]
fn lattice_pos(rng: &mut Rng, cell: Cell, n: usize) -> Vec<[f64; 2]> {
    let [l1, _, l3] = cell.l;
    let s = (l1 * l3 / n as f64).sqrt();
    let cols = (l1 / s).floor() as usize;
    (0..n).map(|k| [((k % cols) as f64 + 0.5) * s + 0.15 * (rng.next() - 0.5), ((k / cols) as f64 + 0.5) * s + 0.15 * (rng.next() - 0.5)]).collect()
}

/// Timings for the report (not a test of anything): run with --ignored --nocapture.
#[cfg(not(target_arch = "wasm32"))]
#[test]
#[ignore]
fn timings() {
    use std::time::Instant;
    for (cell, n) in [(Cell { l: [60.0, 2.0, 100.0] }, 1000), (Cell { l: [200.0, 2.0, 300.0] }, 10_000)] {
        let pos = lattice_pos(&mut Rng(1), cell, n);
        for tol in [1e-3, 1e-6, 1e-9] {
            for xi in [0.0, 0.3, 0.5, 0.7, 1.0] {
                let t = Instant::now();
                let s = if xi == 0.0 { Spectral::new(cell, tol) } else { Spectral::with_xi(cell, tol, xi) }.unwrap();
                let t_new = t.elapsed().as_secs_f64();
                let t = Instant::now();
                let mut op = s.prepare(&pos).unwrap();
                let t_prep = t.elapsed().as_secs_f64();
                let x = random_forces(&mut Rng(2), n);
                let mut y = vec![0.0; 2 * n];
                op.apply(&x, &mut y);
                let reps = 10;
                let t = Instant::now();
                for _ in 0..reps {
                    op.apply(&x, &mut y);
                }
                let t_apply = t.elapsed().as_secs_f64() / reps as f64;
                println!(
                    "N {n} tol {tol:e}: xi {} grid {:?} support {:?} rc {:.2} | new {:.1} ms prepare {:.2} ms apply {:.2} ms",
                    s.xi(), s.grid(), s.support().0, s.real_cutoff(), t_new * 1e3, t_prep * 1e3, t_apply * 1e3
                );
            }
        }
    }
}
