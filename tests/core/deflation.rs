//! The recycled deflation of the iterative solve (docs/MODEL.md §Iterative solve, recycling):
//! on an operator with known outlying eigenvalues it learns exactly those and moves them to 1,
//! and on a packed bed it cuts the iterations while U0 stays the direct solve's.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::iterative::{lattice, rel_2norm};
use crate::rng::Rng;
use stokesbed::cell::Cell;
use stokesbed::hydro::iterative::deflation::{Deflation, RESIDUAL, SIGMA};
use stokesbed::hydro::iterative::gmres::{self, Settings};
use stokesbed::hydro::resistance::{Hydro, HydroConfig, SolveInfo, SolverState};
use stokesbed::hydro::{FarField, Gas, Solver};

/// Diagonal operator: a bulk in [0.5, 1.5] and `OUTLIERS` eigenvalues 20, 40, …
const N: usize = 300;
const OUTLIERS: usize = 12;

fn eigenvalue(i: usize) -> f64 {
    if i < OUTLIERS {
        20.0 * (i + 1) as f64
    } else {
        0.5 + (i as f64 * 0.618).fract()
    }
}

#[test]
fn deflation_learns_known_outliers_and_moves_them_to_sigma() {
    let d: Vec<f64> = (0..N).map(eigenvalue).collect();
    let mut apply = |x: &[f64], y: &mut [f64]| y.iter_mut().zip(x).zip(&d).for_each(|((y, x), d)| *y = d * x);
    let settings = Settings { tolerance: 1e-10, restart: 60, max_iterations: 600 };
    let mut rng = Rng(5);
    let mut deflation = Deflation::new(40);
    let mut counts = Vec::new();
    for _ in 0..4 {
        let b: Vec<f64> = (0..N).map(|_| rng.next() - 0.5).collect();
        let mut x = vec![0.0; N];
        let mut learnt = None;
        let report = {
            let mut precondition = |v: &[f64], out: &mut [f64]| deflation.apply(v, out);
            gmres::solve_observed(&mut apply, &mut precondition, &b, &mut x, settings, &mut |a| {
                learnt = Some(deflation.ritz(a))
            })
        };
        deflation.absorb(learnt.expect("one Arnoldi cycle"));
        // Exact whatever the deflation holds: x = b / d.
        assert!(report.converged, "{report:?}");
        let err = x.iter().zip(&b).zip(&d).map(|((x, b), d)| (x - b / d).abs()).fold(0.0, f64::max);
        assert!(err < 1e-8, "{err}");
        counts.push(report.iterations);
    }
    // It holds the outliers, each once (converged Ritz values of a diagonal operator are exact).
    assert_eq!(deflation.len(), OUTLIERS, "held {:?}", deflation.values());
    for t in deflation.values() {
        let nearest = (0..OUTLIERS).map(|i| (t - eigenvalue(i)).abs() / eigenvalue(i)).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-8, "held value {t} is no outlier");
    }
    // The operator with Q maps each learnt direction to about σ times itself: check on the
    // outliers' unit vectors, B Q e_i = d_i Q e_i, which is σ e_i once e_i is learnt.
    let learnt = (0..OUTLIERS)
        .filter(|&i| {
            let mut e = vec![0.0; N];
            e[i] = 1.0;
            let mut q = vec![0.0; N];
            deflation.apply(&e, &mut q);
            let bq: Vec<f64> = q.iter().zip(&d).map(|(q, d)| q * d).collect();
            let r = bq.iter().zip(&e).map(|(a, b)| (a - SIGMA * b).powi(2)).sum::<f64>().sqrt();
            r <= RESIDUAL * d[i]
        })
        .count();
    assert_eq!(learnt, OUTLIERS, "outliers moved to σ");
    // Fewer iterations once the outliers are held.
    assert!(4 * counts[3] <= 3 * counts[0], "iterations per solve: {counts:?}");
}

fn hydro(far_field: FarField, solver: Solver, recycled_vectors: usize) -> impl Fn(Cell) -> Hydro {
    move |cell| {
        let config = HydroConfig { far_field, solver, recycled_vectors, ..HydroConfig::default() };
        Hydro::new(cell, config).unwrap()
    }
}

#[test]
fn recycling_cuts_iterations_on_a_packed_bed_and_u0_stays_the_direct_solves() {
    // Eight "steps": the lattice at contact jiggled by 1e-5 each time, as a bed at rest moves.
    let (cell, mut mobile, fixed) = lattice(24, 8, 2e-4);
    let forces = vec![[0.0, -1.0]; mobile.len()];
    let gas = Gas::Uniform { u: 0.2 };
    let spectral = FarField::Spectral { tolerance: 1e-6 };
    let (plain, recycled) =
        (hydro(spectral, Solver::Iterative, 0)(cell), hydro(spectral, Solver::Iterative, 160)(cell));
    let (mut s0, mut s1) = (SolverState::default(), SolverState::default());
    let mut rng = Rng(9);
    let iterations = |s: &SolverState| match s.last {
        Some(SolveInfo::Iterative { iterations, .. }) => iterations,
        other => panic!("{other:?}"),
    };
    let (mut without, mut with) = (0, 0);
    for step in 0..8 {
        mobile.iter_mut().for_each(|p| {
            p[0] += 1e-5 * (rng.next() - 0.5);
            p[1] += 1e-5 * (rng.next() - 0.5);
        });
        let u0 = plain.solve_with_state(&mobile, &fixed, &forces, &gas, &mut s0).unwrap();
        let u1 = recycled.solve_with_state(&mobile, &fixed, &forces, &gas, &mut s1).unwrap();
        assert!(rel_2norm(&u1, &u0) <= 1e-5, "step {step}: {:e}", rel_2norm(&u1, &u0));
        if step >= 5 {
            (without, with) = (without + iterations(&s0), with + iterations(&s1));
        }
    }
    assert!(4 * with <= 3 * without, "iterations in the last three steps: {with} recycled, {without} not");
    // Against the direct solve with the dense Ewald sum: the 1e-4.
    let direct = hydro(FarField::Direct { tolerance: 1e-10 }, Solver::Direct, 0)(cell);
    let reference = direct.solve(&mobile, &fixed, &forces, &gas).unwrap();
    let u1 = recycled.solve_with_state(&mobile, &fixed, &forces, &gas, &mut s1).unwrap();
    assert!(rel_2norm(&u1, &reference) <= 1e-4, "{:e}", rel_2norm(&u1, &reference));
}
