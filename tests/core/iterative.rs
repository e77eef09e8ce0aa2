//! The iterative solve (docs/MODEL.md §Iterative solve): GMRES on systems with known solutions,
//! and the mobility form of thesis eq 52 against the direct congruence path, including beds at
//! contact (gaps down to ξ_min), fixed spheres, gas and the own-image term.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;
use stokesbed::cell::Cell;
use stokesbed::hydro::block_csr::BlockCsr;
use stokesbed::hydro::iterative::gmres::{self, Settings};
use stokesbed::hydro::iterative::near_field::{NearField, PRUNE_BELOW};
use stokesbed::hydro::resistance::{Hydro, HydroConfig, SolveInfo, SolverState};
use stokesbed::hydro::{FarField, Gas, Solver};
use stokesbed::Error;

fn settings(tolerance: f64, restart: usize, max_iterations: usize) -> Settings {
    Settings { tolerance, restart, max_iterations }
}

fn identity(v: &[f64], out: &mut [f64]) {
    out.copy_from_slice(v);
}

fn dense(a: &[f64]) -> impl FnMut(&[f64], &mut [f64]) + '_ {
    move |x, y| {
        let n = x.len();
        for (r, y) in y.iter_mut().enumerate() {
            *y = a[r * n..(r + 1) * n].iter().zip(x).map(|(a, b)| a * b).sum();
        }
    }
}

#[test]
fn gmres_solves_a_nonsymmetric_system_to_its_tolerance() {
    // A = 4I + a random nonsymmetric perturbation; x* known, b = A x*.
    let n = 40;
    let mut rng = Rng(3);
    let mut a: Vec<f64> = (0..n * n).map(|_| (rng.next() - 0.5) * 0.3).collect();
    (0..n).for_each(|i| a[i * n + i] += 4.0);
    let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut b = vec![0.0; n];
    dense(&a)(&x_true, &mut b);
    for restart in [5, 50] {
        let mut x = vec![0.0; n];
        let r = gmres::solve(&mut dense(&a), &mut identity, &b, &mut x, settings(1e-12, restart, 500));
        assert!(r.converged && r.residual <= 1e-12, "{r:?}");
        let err = x.iter().zip(&x_true).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10, "restart {restart}: {err}");
    }
}

#[test]
fn gmres_takes_one_step_per_distinct_eigenvalue() {
    // Diagonal with 3 distinct values: the Krylov space holds the solution after 3 steps (plus
    // the initial residual and the final check).
    let d: Vec<f64> = (0..30).map(|i| [1.0, 2.0, 5.0][i % 3]).collect();
    let b: Vec<f64> = (0..30).map(|i| 1.0 + i as f64).collect();
    let mut apply = |x: &[f64], y: &mut [f64]| y.iter_mut().zip(x).zip(&d).for_each(|((y, x), d)| *y = d * x);
    let mut x = vec![0.0; 30];
    let r = gmres::solve(&mut apply, &mut identity, &b, &mut x, settings(1e-12, 30, 100));
    assert!(r.converged && r.iterations <= 5, "{r:?}");
    assert!(x.iter().zip(&b).zip(&d).all(|((x, b), d)| (x - b / d).abs() < 1e-10));
}

#[test]
fn gmres_preconditioned_by_the_inverse_converges_at_once() {
    let d: Vec<f64> = (0..20).map(|i| 1.0 + i as f64 * i as f64).collect();
    let b = vec![1.0; 20];
    let mut apply = |x: &[f64], y: &mut [f64]| y.iter_mut().zip(x).zip(&d).for_each(|((y, x), d)| *y = d * x);
    let mut inverse = |x: &[f64], y: &mut [f64]| y.iter_mut().zip(x).zip(&d).for_each(|((y, x), d)| *y = x / d);
    let mut x = vec![0.0; 20];
    let r = gmres::solve(&mut apply, &mut inverse, &b, &mut x, settings(1e-12, 10, 100));
    assert!(r.converged && r.iterations <= 3, "{r:?}");
}

#[test]
fn gmres_edge_cases_are_reported() {
    let b = vec![0.0; 4];
    let mut x = vec![7.0; 4];
    let r = gmres::solve(&mut identity, &mut identity, &b, &mut x, settings(1e-10, 4, 10));
    assert!(r.converged && x == [0.0; 4], "zero right-hand side: {r:?}");
    // A rotation by 90° in pairs stalls GMRES(1): its iteration limit is reported, not hidden.
    let mut rotate = |x: &[f64], y: &mut [f64]| {
        for k in 0..x.len() / 2 {
            (y[2 * k], y[2 * k + 1]) = (-x[2 * k + 1], x[2 * k]);
        }
    };
    let b = vec![1.0, 0.0, 0.0, 1.0];
    let mut x = vec![0.0; 4];
    let r = gmres::solve(&mut rotate, &mut identity, &b, &mut x, settings(1e-10, 1, 20));
    assert!(!r.converged && r.iterations >= 20 && r.residual > 0.5, "{r:?}");
    let mut nan = |_: &[f64], y: &mut [f64]| y.iter_mut().for_each(|v| *v = f64::NAN);
    let r = gmres::solve(&mut nan, &mut identity, &[1.0; 4], &mut [0.0; 4], settings(1e-10, 4, 20));
    assert!(!r.converged && r.residual.is_nan(), "{r:?}");
}

const L1_PER_ROW: usize = 8;

/// A triangular lattice of `rows` rows of 8 spheres at gap `gap`, resting on a distributor.
fn packed(rows: usize, gap: f64) -> (Cell, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    lattice(L1_PER_ROW, rows, gap)
}

/// A triangular lattice of `rows` rows of `cols` spheres at gap `gap`, resting on a
/// distributor of `cols / 2`.
pub(crate) fn lattice(cols: usize, rows: usize, gap: f64) -> (Cell, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let d = 2.0 + gap;
    let l1 = cols as f64 * d;
    let h = d * 3f64.sqrt() / 2.0;
    let mobile: Vec<[f64; 2]> = (0..rows * cols)
        .map(|k| {
            let (r, c) = (k / cols, k % cols);
            [(c as f64 + 0.5 * (r % 2) as f64) * d, 3.0 + gap + r as f64 * h]
        })
        .collect();
    let fixed: Vec<[f64; 2]> = (0..cols / 2).map(|i| [(2 * i) as f64 * d, 1.0]).collect();
    (Cell::new([l1, 2.0, 3.0 + rows as f64 * h + 30.0]).unwrap(), mobile, fixed)
}

fn hydro(cell: Cell, solver: Solver, tolerance: f64, self_image: bool) -> Hydro {
    hydro_with(cell, FarField::Direct { tolerance: 1e-10 }, solver, tolerance, self_image)
}

fn hydro_with(cell: Cell, far_field: FarField, solver: Solver, tolerance: f64, self_image: bool) -> Hydro {
    let config = HydroConfig {
        far_field,
        solver,
        solver_tolerance: tolerance,
        self_image_lubrication: self_image,
        ..HydroConfig::default()
    };
    Hydro::new(cell, config).unwrap()
}

pub(crate) fn rel_2norm(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(a, b)| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sum();
    let n: f64 = b.iter().map(|b| b[0] * b[0] + b[1] * b[1]).sum();
    (d / n).sqrt()
}

#[test]
fn the_near_field_factor_keeps_strong_pairs_and_folds_weak_ones_into_the_diagonal() {
    // Spheres 0–1 a close pair (μ L̃ entries ≫ 1), 1–2 a weak one (below PRUNE_BELOW): P must be
    // I + μ L̃ with the weak off-diagonal blocks dropped and ‖μ B‖_F added to both spheres' diagonals.
    let mu = 2.5;
    let strong = [[8.0 / mu, 1.0 / mu], [1.0 / mu, 3.0 / mu]];
    let weak = [[0.3 * PRUNE_BELOW / mu, 0.4 * PRUNE_BELOW / mu], [0.4 * PRUNE_BELOW / mu, 0.1 * PRUNE_BELOW / mu]];
    let neg = |b: [[f64; 2]; 2]| b.map(|r| r.map(|v| -v));
    let l = BlockCsr::new(
        3,
        vec![
            (0, 0, strong),
            (1, 1, strong),
            (0, 1, neg(strong)),
            (1, 0, neg(strong)),
            (1, 1, weak),
            (2, 2, weak),
            (1, 2, neg(weak)),
            (2, 1, neg(weak)),
        ],
    );
    let mut p = [[0.0; 6]; 6];
    (0..6).for_each(|k| p[k][k] = 1.0);
    let mut add = |i: usize, j: usize, b: [[f64; 2]; 2], s: f64| {
        (0..2).for_each(|a| (0..2).for_each(|c| p[2 * i + a][2 * j + c] += s * mu * b[a][c]))
    };
    for (i, j, s) in [(0, 0, 1.0), (1, 1, 1.0), (0, 1, -1.0), (1, 0, -1.0)] {
        add(i, j, strong, s);
    }
    add(1, 1, weak, 1.0);
    add(2, 2, weak, 1.0);
    let norm = mu * weak.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    (2..6).for_each(|k| p[k][k] += norm);
    let x = [0.3, -1.0, 0.7, 0.2, -0.5, 1.1];
    let b: Vec<f64> = p.iter().map(|row| row.iter().zip(&x).map(|(a, b)| a * b).sum()).collect();
    let mut solved = b.clone();
    NearField::new(&l, mu).unwrap().solve_in_place(&mut solved);
    let err = solved.iter().zip(&x).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err < 1e-5, "P⁻¹ P x = {solved:?} against x = {x:?}: {err:e}");
}

#[test]
fn iterative_matches_direct_on_packed_beds_at_contact() {
    // Gaps 0.1 to ξ_min: the near-field preconditioner keeps the iterations bounded as the gap
    // closes, and U0 meets the 1e-4 (relative 2-norm) at the default tolerance.
    let tol = stokesbed::parameters::SOLVER_TOLERANCE.default;
    let mut counts = Vec::new();
    for gap in [1e-1, 1e-2, 1e-4] {
        let (cell, mobile, fixed) = packed(4, gap);
        let forces = vec![[0.0, -1.0]; mobile.len()];
        for gas in [Gas::None, Gas::Uniform { u: 0.3 }, Gas::Spout { u: 1.0, width: 5.0 }] {
            let direct = hydro(cell, Solver::Direct, tol, false).solve(&mobile, &fixed, &forces, &gas).unwrap();
            let mut state = SolverState::default();
            let h = hydro(cell, Solver::Iterative, tol, false);
            let it = h.solve_with_state(&mobile, &fixed, &forces, &gas, &mut state).unwrap();
            let err = rel_2norm(&it, &direct);
            assert!(err <= 1e-4, "gap {gap}, {gas:?}: {err:e}");
            let Some(SolveInfo::Iterative { iterations, residual }) = state.last else { panic!("{:?}", state.last) };
            assert!(residual <= tol, "{residual}");
            counts.push(iterations);
        }
    }
    // counts[3 * gap + gas]: for each gas, the closest gap needs at most 1.5× the widest's.
    for g in 0..3 {
        assert!(2 * counts[6 + g] <= 3 * counts[g], "iterations by gap and gas: {counts:?}");
    }
}

#[test]
fn iterative_is_exact_to_its_tolerance_with_images_and_random_beds() {
    // A tight tolerance leaves only round-off: the two paths solve the same equations.
    let mut rng = Rng(11);
    let cell = Cell::new([17.5, 2.0, 40.0]).unwrap();
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [1.75 + 3.5 * i as f64, 1.0]).collect();
    let mut mobile: Vec<[f64; 2]> = Vec::new();
    while mobile.len() < 60 {
        let p = [rng.next() * 17.5, 3.2 + rng.next() * 30.0];
        if mobile.iter().all(|q| {
            let d = cell.separation(p, *q);
            d[0].hypot(d[1]) > 2.0005
        }) {
            mobile.push(p);
        }
    }
    let forces: Vec<[f64; 2]> = (0..60).map(|_| [rng.next() - 0.5, -1.0]).collect();
    let gas = Gas::Uniform { u: 0.5 };
    for self_image in [false, true] {
        let direct = hydro(cell, Solver::Direct, 1e-12, self_image).solve(&mobile, &fixed, &forces, &gas).unwrap();
        let it = hydro(cell, Solver::Iterative, 1e-12, self_image).solve(&mobile, &fixed, &forces, &gas).unwrap();
        assert!(rel_2norm(&it, &direct) < 1e-10, "self image {self_image}: {:e}", rel_2norm(&it, &direct));
    }
    // Without fixed spheres the form is (I + M∞ L) V = M∞ F.
    let direct = hydro(cell, Solver::Direct, 1e-12, false).solve(&mobile, &[], &forces, &gas).unwrap();
    let it = hydro(cell, Solver::Iterative, 1e-12, false).solve(&mobile, &[], &forces, &gas).unwrap();
    assert!(rel_2norm(&it, &direct) < 1e-10);
}

/// The iterative solve without recycling (whose re-measurements would count as iterations too).
fn unrecycled(cell: Cell, tolerance: f64) -> Hydro {
    let config = HydroConfig {
        far_field: FarField::Direct { tolerance: 1e-10 },
        solver: Solver::Iterative,
        solver_tolerance: tolerance,
        recycled_vectors: 0,
        ..HydroConfig::default()
    };
    Hydro::new(cell, config).unwrap()
}

#[test]
fn a_warm_start_from_the_answer_needs_no_arnoldi_step() {
    let (cell, mobile, fixed) = packed(3, 1e-3);
    let forces = vec![[0.0, -1.0]; mobile.len()];
    let h = unrecycled(cell, 1e-8);
    let mut state = SolverState::default();
    let first = h.solve_with_state(&mobile, &fixed, &forces, &Gas::None, &mut state).unwrap();
    let again = h.solve_with_state(&mobile, &fixed, &forces, &Gas::None, &mut state).unwrap();
    let Some(SolveInfo::Iterative { iterations, .. }) = state.last else { panic!("{:?}", state.last) };
    assert_eq!(iterations, 1, "only the residual check");
    assert!(rel_2norm(&again, &first) < 1e-12);
}

#[test]
fn the_warm_start_follows_the_trend_of_the_last_two_answers() {
    // A loose lattice sheared at a steady rate: the answers lie on a smooth curve, so the
    // extrapolated start needs fewer iterations than the last answer alone, and a third solve
    // at rest still needs only the residual check.
    let (cell, mobile, fixed) = packed(3, 0.5);
    let forces = vec![[0.0, -1.0]; mobile.len()];
    let h = unrecycled(cell, 1e-10);
    let at = |s: f64| -> Vec<[f64; 2]> { mobile.iter().map(|p| [p[0] + 0.005 * s * (p[1] - 3.0), p[1]]).collect() };
    let iterations = |state: &SolverState| match state.last {
        Some(SolveInfo::Iterative { iterations, .. }) => iterations,
        other => panic!("{other:?}"),
    };
    let mut state = SolverState::default();
    for s in 0..3 {
        h.solve_with_state(&at(s as f64), &fixed, &forces, &Gas::None, &mut state).unwrap();
    }
    let mut plain = state.clone();
    plain.forget_trend();
    let direct = hydro(cell, Solver::Direct, 1e-12, false).solve(&at(3.0), &fixed, &forces, &Gas::None).unwrap();
    let trend = h.solve_with_state(&at(3.0), &fixed, &forces, &Gas::None, &mut state).unwrap();
    let last = h.solve_with_state(&at(3.0), &fixed, &forces, &Gas::None, &mut plain).unwrap();
    assert!(rel_2norm(&trend, &direct) < 1e-8 && rel_2norm(&last, &direct) < 1e-8);
    let (with, without) = (iterations(&state), iterations(&plain));
    assert!(with + 2 <= without, "extrapolated start: {with} iterations, last answer: {without}");
    let mut rest = SolverState::default();
    for _ in 0..3 {
        h.solve_with_state(&at(0.0), &fixed, &forces, &Gas::None, &mut rest).unwrap();
    }
    assert_eq!(iterations(&rest), 1, "the same system again: only the residual check");
}

#[test]
fn auto_picks_the_solver_by_sphere_count_and_failures_name_the_reason() {
    let cell = Cell::new([17.5, 2.0, 40.0]).unwrap();
    let auto = hydro_with(cell, FarField::Spectral { tolerance: 1e-6 }, Solver::Auto, 1e-5, false);
    let from = stokesbed::parameters::ITERATIVE_FROM;
    assert!(!auto.is_iterative(from - 1) && auto.is_iterative(from));
    assert!(!hydro(cell, Solver::Auto, 1e-5, false).is_iterative(2000), "a matrix far field stays direct");
    assert!(!hydro(cell, Solver::Direct, 1e-5, false).is_iterative(100_000));
    assert!(hydro(cell, Solver::Iterative, 1e-5, false).is_iterative(1));
    // Coincident spheres: the iterative path refuses them like the direct one.
    let h = hydro(cell, Solver::Iterative, 1e-5, false);
    let e = h.solve(&[[5.0, 5.0], [5.0, 5.0]], &[], &[[0.0, -1.0]; 2], &Gas::None).unwrap_err();
    assert!(matches!(e, Error::NotPositiveDefinite { .. }), "{e}");
    let e = Error::NotConverged { iterations: 1000, residual: 3e-3, tolerance: 1e-5 };
    assert!(e.to_string().contains("1000 iterations") && e.to_string().contains("3.000e-3"), "{e}");
}

#[test]
fn the_dense_paths_refuse_beds_beyond_their_limit_before_allocating() {
    let limit = stokesbed::parameters::MAX_DENSE_SPHERES;
    let cell = Cell::new([400.0, 2.0, 400.0]).unwrap();
    let mobile: Vec<[f64; 2]> = (0..=limit).map(|k| [(k % 150) as f64 * 2.6, (k / 150) as f64 * 2.6 + 3.0]).collect();
    let forces = vec![[0.0, -1.0]; mobile.len()];
    let h = Hydro::new(cell, HydroConfig { far_field: FarField::Direct { tolerance: 1e-3 }, ..HydroConfig::default() });
    let e = h.unwrap().solve(&mobile, &[], &forces, &Gas::None).unwrap_err();
    assert!(e.to_string().contains("need the spectral far field and the iterative solver"), "{e}");
}

#[test]
fn the_spectral_far_field_meets_the_u0_target_on_a_packed_bed_with_gas() {
    // The whole fast path (spectral M∞ at 1e-6, GMRES at the default tolerance) against the direct
    // solve with the dense Ewald sum at 1e-10: U0 within the 1e-4, relative 2-norm.
    let (cell, mobile, fixed) = packed(5, 1e-4);
    let forces = vec![[0.0, -1.0]; mobile.len()];
    let tol = stokesbed::parameters::SOLVER_TOLERANCE.default;
    let fast = hydro_with(cell, FarField::Spectral { tolerance: 1e-6 }, Solver::Iterative, tol, false);
    let reference = hydro(cell, Solver::Direct, tol, false);
    for gas in [Gas::None, Gas::Spout { u: 1.0, width: 5.0 }] {
        let u = fast.solve(&mobile, &fixed, &forces, &gas).unwrap();
        let r = reference.solve(&mobile, &fixed, &forces, &gas).unwrap();
        assert!(rel_2norm(&u, &r) <= 1e-4, "{gas:?}: {:e}", rel_2norm(&u, &r));
    }
    // The far-field tier's matrix-free path (two applications, the fixed block by Ewald).
    let tier = |far_field, solver| HydroConfig {
        tier: stokesbed::hydro::Hydrodynamics::FarField,
        far_field,
        solver,
        ..HydroConfig::default()
    };
    let applied = Hydro::new(cell, tier(FarField::Spectral { tolerance: 1e-8 }, Solver::Iterative)).unwrap();
    let dense = Hydro::new(cell, tier(FarField::Direct { tolerance: 1e-12 }, Solver::Direct)).unwrap();
    let gas = Gas::Uniform { u: 0.4 };
    let (u, r) =
        (applied.solve(&mobile, &fixed, &forces, &gas).unwrap(), dense.solve(&mobile, &fixed, &forces, &gas).unwrap());
    assert!(rel_2norm(&u, &r) <= 1e-6, "far-field tier: {:e}", rel_2norm(&u, &r));
}
