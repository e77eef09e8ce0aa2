//! The pressure drop of the moving bed (docs/MODEL.md §Fluidization curve): the gas's force on the
//! spheres as they move, in the dynamics integrated, against the momentum balance and against the
//! resistance matrix itself; and (natively) the fluidization curve's plateau at the bed's weight.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::cell::Cell;
use stokesbed::hydro::resistance::{Hydro, HydroConfig};
use stokesbed::scene::{Gas, Mobile, Scene, Stepper};
use stokesbed::stats::PressureDrop;
use stokesbed::Simulation;

fn bubbling(u: f64, stepper: Stepper) -> Scene {
    let mut s = Scene::preset("bubbling").unwrap();
    s.gas = Gas::Uniform { u };
    s.fidelity.stepper = stepper;
    s
}

fn mean_uz(v: &[[f64; 2]]) -> f64 {
    v.iter().map(|u| u[1]).sum::<f64>() / v.len() as f64
}

#[test]
fn every_step_balances_the_bed_momentum() {
    // Gas force + weight + contact = St ΔU/h of the bed's mean velocity, step by step, through the
    // fall onto the distributor (collisions with it and among the spheres from t ≈ 15 on).
    for stepper in [Stepper::BackwardEuler, Stepper::ThesisExponential] {
        let scene = bubbling(0.3, stepper);
        let mut sim = Simulation::new(&scene).unwrap();
        let mut contact_steps = 0;
        for _ in 0..300 {
            let before = mean_uz(sim.velocities());
            sim.step().unwrap();
            let f = sim.bed_forces();
            let change = scene.st * (mean_uz(sim.velocities()) - before) / scene.dt;
            assert!((f.applied + 1.0).abs() < 1e-12, "{stepper:?}: gravity alone: {f:?}");
            let sum = f.hydrodynamic + f.applied + f.contact;
            assert!((sum - change).abs() < 1e-9 * change.abs().max(1.0), "{stepper:?}: {f:?} against {change}");
            contact_steps += usize::from(f.contact != 0.0);
        }
        assert!(contact_steps > 10, "{stepper:?}: the fall should reach the distributor ({contact_steps} steps)");
    }
}

#[test]
fn the_gas_force_of_backward_euler_is_the_resistance_times_the_slip() {
    // One backward-Euler step of spheres that do not touch: the mean vertical force
    // [R_mm (U0 − U') − F]_z with R_mm and U0 (eq 52) formed as matrices.
    let mut scene = bubbling(0.4, Stepper::BackwardEuler);
    let positions: Vec<[f64; 2]> = (0..12).map(|k| [1.2 + 2.8 * (k % 6) as f64, 4.0 + 2.6 * (k / 6) as f64]).collect();
    let velocities: Vec<[f64; 2]> = (0..12).map(|k| [0.05 * k as f64, -0.4 + 0.07 * k as f64]).collect();
    scene.mobile = Mobile::Positions { positions: positions.clone(), velocities: Some(velocities) };
    let mut sim = Simulation::new(&scene).unwrap();
    sim.step().unwrap();
    let hydro = Hydro::new(Cell::new(scene.cell).unwrap(), HydroConfig::from(&scene.fidelity)).unwrap();
    let forces = vec![[0.0, -1.0]; positions.len()];
    let u0 = hydro.solve_explicit(&positions, &scene.fixed, &forces, &scene.gas).unwrap();
    let r = hydro.resistance_matrix(&positions, &scene.fixed).unwrap();
    let n = 2 * (positions.len() + scene.fixed.len());
    let slip: Vec<f64> = u0.iter().zip(sim.velocities()).flat_map(|(a, b)| [a[0] - b[0], a[1] - b[1]]).collect();
    let force_z: f64 = (0..positions.len())
        .map(|i| {
            r[(2 * i + 1) * n..(2 * i + 1) * n + slip.len()].iter().zip(&slip).map(|(a, b)| a * b).sum::<f64>() + 1.0
        })
        .sum::<f64>()
        / positions.len() as f64;
    let f = sim.bed_forces();
    assert_eq!(f.contact, 0.0, "no sphere touches");
    assert!((f.hydrodynamic - force_z).abs() < 1e-9, "{} against R (U0 − U') − F = {force_z}", f.hydrodynamic);
}

#[test]
fn batch_means_give_the_mean_and_its_interval() {
    // Steps of 0.5 ending at t = 0.5 … 100, counted from t = 10.5 on: nine batches of 20 steps,
    // 0.9 and 1.1 in turn (five 0.9), contact 0 and 0.25 in turn.
    let mut p = PressureDrop::from(10.5);
    let mut pushed = 0;
    for k in 1..=200 {
        let t = 0.5 * k as f64;
        let value = if (pushed / 20) % 2 == 0 { 0.9 } else { 1.1 };
        p.push(t, 0.5, value, 0.25 * (k % 2) as f64);
        pushed += usize::from(t >= 10.5);
    }
    let s = p.summary().unwrap();
    assert_eq!((s.batches, pushed), (9, 180), "{s:?}");
    assert!((s.late_mean - (5.0 * 0.9 + 4.0 * 1.1) / 9.0).abs() < 1e-12, "{s:?}");
    assert!((s.contact - 0.125).abs() < 1e-12, "{s:?}");
    // Sample std of the batch means 0.10541, Student t(8) = 2.306, √9 = 3.
    assert!((s.ci95 - 2.306 * 0.105409 / 3.0).abs() < 1e-5, "{s:?}");
    assert!(PressureDrop::from(1.0).summary().is_none());
}

/// The late pressure drop of the bubbling preset at `u` under backward Euler, t ≤ 300.
#[cfg(not(target_arch = "wasm32"))]
fn late_pressure_drop(u: f64) -> stokesbed::stats::PressureDropSummary {
    let scene = bubbling(u, Stepper::BackwardEuler);
    let mut sim = Simulation::new(&scene).unwrap();
    let mut p = PressureDrop::from(150.0);
    while sim.time() < 300.0 - 1e-9 {
        sim.step().unwrap();
        let f = sim.bed_forces();
        p.push(sim.time(), scene.dt, f.hydrodynamic, f.contact);
    }
    p.summary().unwrap()
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_fluidized_bed_carries_its_weight_and_a_packed_one_less() {
    // Above u_mf ≈ 0.1 the gas carries the bed (1 within 0.05); at u* 0.05 the distributor takes
    // the rest (the momentum balance's contact term).
    for u in [0.2, 0.3] {
        let s = late_pressure_drop(u);
        assert!((s.late_mean - 1.0).abs() <= 0.05, "u* {u}: {s:?}");
    }
    let s = late_pressure_drop(0.05);
    assert!(s.late_mean < 0.9 && s.contact > 0.1, "u* 0.05: {s:?}");
}
