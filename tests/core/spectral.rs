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
    // N = 1 (self block only), 2, 40 and a larger random bed per cell.
    let sizes = [(THESIS, 80), (SQUARE, 50), (WIDE, 500)];
    for tol in [1e-3, 1e-6, 1e-9] {
        for (cell, big) in sizes {
            for n in [1, 2, 40, big] {
                let pos = random_pos(&mut Rng(n as u64 + 7), cell, n, 2.0);
                let e = error_vs_dense(cell, tol, &pos, 3);
                println!("tol {tol:e} cell {:?} N {n}: relative error {e:.2e}", cell.l);
                assert!(e <= tol, "tol {tol:e} cell {:?} N {n}: relative error {e:e}", cell.l);
            }
        }
    }
}

#[test]
fn overlapping_and_touching_pairs_match_dense_ewald() {
    // Pairs at r = 0.6, 1.3, 1.9 (RPY overlap form), exactly 2 (contact) and 2 + 1e-12, among
    // separated spheres; in the thesis cell the y-images of every sphere touch it (L2 = 2).
    for cell in [THESIS, WIDE] {
        let mut pos = random_pos(&mut Rng(11), cell, 12, 6.0);
        for (k, r) in [0.6, 1.3, 1.9, 2.0, 2.0 + 1e-12].into_iter().enumerate() {
            let (c, s) = (0.7 * k as f64).sin_cos();
            let p = pos[k];
            pos.push([p[0] + r * c, p[1] + r * s]);
        }
        for tol in [1e-6, 1e-9] {
            let e = error_vs_dense(cell, tol, &pos, 5);
            println!("overlaps: tol {tol:e} cell {:?}: relative error {e:.2e}", cell.l);
            assert!(e <= tol, "tol {tol:e} cell {:?}: relative error {e:e}", cell.l);
        }
    }
}

#[test]
fn self_block_matches_dense_ewald() {
    for cell in [THESIS, SQUARE, WIDE] {
        let want = Ewald::new_fast(cell, 1e-12).unwrap().self_block();
        let tol = 1e-8;
        let s = Spectral::new(cell, tol).unwrap();
        for (a, f) in [[1.0, 0.0], [0.0, 1.0]].into_iter().enumerate() {
            let u = spectral_apply(&s, &[[3.3, 7.1]], &f);
            for b in 0..2 {
                let d = (u[b] - want[b][a]).abs();
                assert!(d <= tol * want[a][a], "cell {:?} self[{b}][{a}] = {}, dense {}", cell.l, u[b], want[b][a]);
            }
        }
    }
}

#[test]
fn hasimoto_simple_cubic() {
    // One sphere in a cubic cell of side L (L2 = L: a thick cell): 1 − 2.8372974794806/L +
    // (4π/3)/L³ (docs/MODEL.md §Reference numbers), the eq 26a self mobility.
    let tol = 1e-9;
    for (l, want) in [(5.0, 0.4660508257421675), (10.0, 0.7204590422567242), (20.0, 0.8586587248015672)] {
        let s = Spectral::new(Cell { l: [l, l, l] }, tol).unwrap();
        for (a, f) in [[1.0, 0.0], [0.0, 1.0]].into_iter().enumerate() {
            let u = spectral_apply(&s, &[[0.3 * l, 0.8 * l]], &f);
            assert!((u[a] - want).abs() <= tol * want, "L={l}: self {} want {want}", u[a]);
            assert!(u[1 - a].abs() <= tol * want, "L={l}: off-diagonal {}", u[1 - a]);
        }
    }
}

#[test]
fn symmetric_to_round_off() {
    for cell in [THESIS, WIDE] {
        let mut rng = Rng(21);
        let mut pos = random_pos(&mut rng, cell, 60, 2.0);
        pos.push([pos[0][0] + 1.1, pos[0][1]]);
        let (x, y) = (random_forces(&mut rng, pos.len()), random_forces(&mut rng, pos.len()));
        let s = Spectral::new(cell, 1e-6).unwrap();
        let (mx, my) = (spectral_apply(&s, &pos, &x), spectral_apply(&s, &pos, &y));
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
        let (a, b) = (dot(&x, &my), dot(&y, &mx));
        assert!((a - b).abs() <= 1e-13 * norm(&x) * norm(&my), "xᵀMy = {a}, yᵀMx = {b}");
    }
}

#[test]
fn invariant_under_a_common_shift_and_whole_periods() {
    let cell = THESIS;
    let tol = 1e-6;
    let pos = random_pos(&mut Rng(31), cell, 50, 2.0);
    let f = random_forces(&mut Rng(32), pos.len());
    let s = Spectral::new(cell, tol).unwrap();
    let base = spectral_apply(&s, &pos, &f);
    let shifted: Vec<[f64; 2]> = pos.iter().map(|p| [p[0] + 0.3719, p[1] - 5.0831]).collect();
    let e = rel_err(&spectral_apply(&s, &shifted, &f), &base);
    assert!(e <= tol, "shift changes M F by {e:e}");
    // Whole periods (positions far outside the cell are wrapped): the same operator.
    let far: Vec<[f64; 2]> = pos.iter().map(|p| [p[0] + 3.0 * 17.5, p[1] - 7.0 * 35.0]).collect();
    let e = rel_err(&spectral_apply(&s, &far, &f), &base);
    assert!(e <= 1e-12, "whole periods change M F by {e:e}");
}

#[test]
fn independent_of_xi() {
    for cell in [THESIS, WIDE] {
        let tol = 1e-6;
        let pos = random_pos(&mut Rng(41), cell, 60, 2.0);
        let f = random_forces(&mut Rng(42), pos.len());
        let want = dense_apply(&Ewald::new_fast(cell, tol * 1e-3).unwrap().mobility(&pos), &f);
        let a = spectral_apply(&Spectral::with_xi(cell, tol, 0.35).unwrap(), &pos, &f);
        let b = spectral_apply(&Spectral::with_xi(cell, tol, 0.8).unwrap(), &pos, &f);
        for (xi, u) in [(0.35, &a), (0.8, &b)] {
            let e = rel_err(u, &want);
            assert!(e <= tol, "cell {:?} xi {xi}: relative error {e:e}", cell.l);
        }
        let e = rel_err(&a, &b);
        assert!(e <= tol, "cell {:?}: xi 0.35 and 0.8 differ by {e:e}", cell.l);
    }
}

#[test]
fn sampled_rows_at_two_thousand_spheres() {
    // Rows of M∞ summed directly from the dense pair and self blocks, O(N) each.
    let cell = Cell { l: [120.0, 2.0, 150.0] };
    let tol = 1e-6;
    let pos = random_pos(&mut Rng(51), cell, 2000, 2.0);
    let f = random_forces(&mut Rng(52), pos.len());
    let u = spectral_apply(&Spectral::new(cell, tol).unwrap(), &pos, &f);
    let ew = Ewald::new_fast(cell, tol * 1e-3).unwrap();
    let s = ew.self_block();
    let (mut d2, mut u2) = (0.0, 0.0);
    for i in [0, 137, 999, 1500, 1999] {
        let mut row = [0.0; 2];
        for (j, p) in pos.iter().enumerate() {
            let b = if i == j { s } else { ew.pair_block(pos[i][0] - p[0], pos[i][1] - p[1]) };
            for a in 0..2 {
                row[a] += b[a][0] * f[2 * j] + b[a][1] * f[2 * j + 1];
            }
        }
        for a in 0..2 {
            d2 += (u[2 * i + a] - row[a]).powi(2);
            u2 += row[a] * row[a];
        }
    }
    let e = (d2 / u2).sqrt();
    println!("sampled rows N 2000: relative error {e:.2e}");
    assert!(e <= tol, "sampled rows: relative error {e:e}");
}

#[test]
fn refuses_bad_input_without_panicking() {
    assert!(Spectral::new(THESIS, 0.0).is_err());
    assert!(Spectral::new(THESIS, f64::NAN).is_err());
    assert!(Spectral::new(Cell { l: [17.5, -2.0, 35.0] }, 1e-6).is_err());
    assert!(Spectral::with_xi(THESIS, 1e-6, 0.0).is_err());
    assert!(Spectral::with_xi(THESIS, 1e-6, f64::NAN).is_err());
    assert!(Spectral::new(WIDE, 1e-300).is_err(), "a grid too fine is refused");
    let s = Spectral::new(THESIS, 1e-6).unwrap();
    assert!(s.prepare(&[[1.0, f64::NAN]]).is_err());
    assert!(s.prepare(&[[f64::INFINITY, 1.0]]).is_err());
    let mut op = s.prepare(&[]).unwrap();
    assert_eq!(op.len(), 0);
    op.apply(&[], &mut []);
    let mut op = s.prepare(&[[1.0, 2.0], [1e300, -1e300]]).unwrap();
    let mut y = vec![0.0; 4];
    op.apply(&[1.0; 3], &mut y);
    assert!(y.iter().all(|v| v.is_nan()), "a wrong length gives NaN, not a panic");
    op.apply(&[1.0; 4], &mut y);
    assert!(y.iter().all(|v| v.is_finite()));
}

/// A jittered square lattice of `n` centres filling the cell (spacing ≥ 2.4 assumed).
#[cfg(not(target_arch = "wasm32"))]
fn lattice_pos(rng: &mut Rng, cell: Cell, n: usize) -> Vec<[f64; 2]> {
    let [l1, _, l3] = cell.l;
    let s = (l1 * l3 / n as f64).sqrt();
    let cols = (l1 / s).floor() as usize;
    (0..n)
        .map(|k| {
            [
                ((k % cols) as f64 + 0.5) * s + 0.15 * (rng.next() - 0.5),
                ((k / cols) as f64 + 0.5) * s + 0.15 * (rng.next() - 0.5),
            ]
        })
        .collect()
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
