//! Backward Euler on the full R as one solve of eq 52 with the drag St/h added
//! (`Hydro::solve_implicit`, docs/MODEL.md §Time integration) against its explicit form
//! (St I + h R_mm) U' = St U + h R_mm U0 with R_mm and U0 formed as matrices
//! (`integrate::backward_euler`), for every tier, with fixed spheres and a spout, by the direct and
//! the iterative path.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::cell::Cell;
use stokesbed::hydro::resistance::{Hydro, HydroConfig, Inertia, SolverState};
use stokesbed::hydro::{FarField, Gas, Solver};
use stokesbed::integrate;
use stokesbed::scene::{Hydrodynamics, Mobile, Scene, Stepper};
use stokesbed::Simulation;

/// 24 mobile spheres on a staggered lattice over the bubbling preset's distributor (gaps 0.05 to
/// 1.5 radii: lubrication is active, no pair touches), moving, under a spout.
fn bed(tier: Hydrodynamics, far_field: FarField, solver: Solver) -> Scene {
    let mut s = Scene::preset("bubbling").unwrap();
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    for row in 0..4 {
        for col in 0..6 {
            let k = (row * 6 + col) as f64;
            pos.push([0.6 + 2.9 * col as f64 + 1.45 * (row % 2) as f64, 3.3 + 2.05 * row as f64 + 0.03 * (k % 5.0)]);
            vel.push([0.1 * (k * 0.7).sin(), -0.3 + 0.2 * (k * 1.3).cos()]);
        }
    }
    s.mobile = Mobile::Positions { positions: pos, velocities: Some(vel), omega: None };
    s.gas = Gas::Spout { u: 1.2, width: 5.0 };
    s.st = 2.0;
    s.fidelity.hydrodynamics = tier;
    s.fidelity.far_field = far_field;
    s.fidelity.solver = solver;
    s.fidelity.stepper = Stepper::BackwardEuler;
    s
}

/// One step of the simulation's backward Euler against the explicit matrices' step: the largest
/// difference in velocity and position.
fn against_explicit(scene: &Scene) -> (f64, f64) {
    let mut sim = Simulation::new(scene).unwrap();
    let (mut pos, mut vel) = (sim.positions().to_vec(), sim.velocities().to_vec());
    sim.step().unwrap();
    let hydro = Hydro::new(Cell::new(scene.cell).unwrap(), HydroConfig::from(&scene.fidelity)).unwrap();
    let forces = vec![[0.0, -1.0]; pos.len()];
    let u0 = hydro.solve_explicit(&pos, &scene.fixed, &forces, &scene.gas).unwrap();
    let r = hydro.resistance_matrix(&pos, &scene.fixed).unwrap();
    let (nm, n) = (2 * pos.len(), 2 * (pos.len() + scene.fixed.len()));
    let r_mm: Vec<f64> = (0..nm).flat_map(|i| r[i * n..i * n + nm].to_vec()).collect();
    integrate::backward_euler(&mut pos, &mut vel, &u0, &r_mm, scene.dt, scene.st).unwrap();
    let diff = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter().zip(b).flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()]).fold(0.0, f64::max)
    };
    let wrapped: Vec<[f64; 2]> = pos.iter().map(|p| sim.cell().wrap(*p)).collect();
    (diff(sim.velocities(), &vel), diff(sim.positions(), &wrapped))
}

#[test]
fn one_solve_backward_euler_is_the_explicit_step_on_every_tier() {
    let table = FarField::Table { spacing: 0.25 };
    for tier in [Hydrodynamics::FreeDraining, Hydrodynamics::FarField, Hydrodynamics::Full] {
        let (du, dx) = against_explicit(&bed(tier, table, Solver::Direct));
        assert!(du < 1e-10 && dx < 1e-11, "{tier:?}: velocities {du:e}, positions {dx:e} from the explicit step");
    }
}

#[test]
fn iterative_backward_euler_is_the_explicit_step_to_the_solver_tolerance() {
    // Spectral far field at 1e-8 and GMRES at the default 1e-6: within ~1e-5 of the dense step,
    // whose velocities here are of order 1.
    let spectral = FarField::Spectral { tolerance: 1e-8 };
    for tier in [Hydrodynamics::FarField, Hydrodynamics::Full] {
        let (du, dx) = against_explicit(&bed(tier, spectral, Solver::Iterative));
        assert!(du < 2e-5 && dx < 2e-6, "{tier:?}: velocities {du:e}, positions {dx:e} from the explicit step");
    }
}

#[test]
fn vanishing_inertia_gives_the_terminal_velocities() {
    // (c I + R) U' = c U + R U0 has U' → U0 (eq 52) as c = St/h → 0, whatever U: at c = 1e-9 the
    // implicit solve is the terminal-velocity solve to ~c |U − U0| / λ_min(R).
    let scene = bed(Hydrodynamics::Full, FarField::Table { spacing: 0.25 }, Solver::Direct);
    let Mobile::Positions { positions, velocities: Some(u), .. } = &scene.mobile else { unreachable!() };
    let hydro = Hydro::new(Cell::new(scene.cell).unwrap(), HydroConfig::from(&scene.fidelity)).unwrap();
    let forces = vec![[0.0, -1.0]; positions.len()];
    let u0 = hydro.solve(positions, &scene.fixed, &forces, &scene.gas).unwrap();
    let inertia = Inertia { coefficient: 1e-9, velocities: u };
    let state = &mut SolverState::default();
    let implicit = hydro.solve_implicit(positions, &scene.fixed, &forces, &scene.gas, inertia, state).unwrap();
    let worst =
        implicit.iter().zip(&u0).flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()]).fold(0.0, f64::max);
    assert!(worst < 1e-7, "the implicit solve at c = 1e-9 is {worst:e} from U0");
    let bad = Inertia { coefficient: f64::NAN, velocities: u };
    assert!(hydro.solve_implicit(positions, &scene.fixed, &forces, &scene.gas, bad, state).is_err());
}
