//! The pressure drop of the moving bed (docs/MODEL.md §Fluidization curve): the gas's force on the
//! spheres as they move, in the dynamics integrated, against the momentum balance and against the
//! resistance matrix itself; and (natively) the fluidization curve's plateau at the bed's weight.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::cell::Cell;
use stokesbed::hydro::resistance::{Hydro, HydroConfig};
use stokesbed::scene::{Gas, Hydrodynamics, Mobile, Scene, Stepper};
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
fn the_gas_force_of_backward_euler_is_the_resistance_times_the_slip_less_the_films() {
    // One backward-Euler step of three spheres 6 apart, 2.5 above the distributor: no collision,
    // no lubrication among them, a film with each fixed sphere within 4. The stepper's force is
    // [R_mm (U0 − U') − F]_z with R_mm and U0 (eq 52) formed as matrices; its films,
    // −L_mm (U' − u∞) + L_mf u∞ with L = R(full) − R(far field), go to `contact`.
    let mut scene = bubbling(0.4, Stepper::BackwardEuler);
    let positions: Vec<[f64; 2]> = vec![[2.0, 3.5], [8.0, 3.6], [14.0, 3.4]];
    let velocities: Vec<[f64; 2]> = vec![[0.1, -0.3], [-0.05, 0.2], [0.0, -0.1]];
    scene.mobile = Mobile::Positions { positions: positions.clone(), velocities: Some(velocities), omega: None };
    let mut sim = Simulation::new(&scene).unwrap();
    sim.step().unwrap();
    let cell = Cell::new(scene.cell).unwrap();
    let hydro = Hydro::new(cell, HydroConfig::from(&scene.fidelity)).unwrap();
    let far =
        Hydro::new(cell, HydroConfig { tier: Hydrodynamics::FarField, ..HydroConfig::from(&scene.fidelity) }).unwrap();
    let forces = vec![[0.0, -1.0]; positions.len()];
    let u0 = hydro.solve_explicit(&positions, &scene.fixed, &forces, &scene.gas).unwrap();
    let r = hydro.resistance_matrix(&positions, &scene.fixed).unwrap();
    let r_far = far.resistance_matrix(&positions, &scene.fixed).unwrap();
    let (nm, n) = (2 * positions.len(), 2 * (positions.len() + scene.fixed.len()));
    let u_new: Vec<f64> = sim.velocities().iter().flat_map(|u| *u).collect();
    let slip: Vec<f64> = u0.iter().flatten().zip(&u_new).map(|(a, b)| a - b).collect();
    // u∞ = (0, 0.4) at every sphere, mobile and fixed.
    let gas: Vec<f64> = (0..n).map(|k| if k % 2 == 1 { 0.4 } else { 0.0 }).collect();
    let (mut total, mut films) = (0.0, 0.0);
    for i in 0..positions.len() {
        let row = (2 * i + 1) * n;
        total += r[row..row + nm].iter().zip(&slip).map(|(a, b)| a * b).sum::<f64>() + 1.0;
        for k in 0..n {
            let l = r[row + k] - r_far[row + k];
            films += if k < nm { -l * (u_new[k] - gas[k]) } else { l * gas[k] };
        }
    }
    let m = positions.len() as f64;
    let f = sim.bed_forces();
    assert!(films.abs() > 1e-3, "the films act: {films}");
    assert!((f.contact - films / m).abs() < 1e-9, "contact {} against the films {}", f.contact, films / m);
    assert!((f.hydrodynamic + f.contact - total / m).abs() < 1e-9, "{f:?} against R (U0 − U') − F = {}", total / m);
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

/// The late pressure drop of the bubbling preset at `u` under backward Euler, t ≤ 300, in a
/// cell `height` tall.
#[cfg(not(target_arch = "wasm32"))]
fn late_pressure_drop(u: f64, height: f64) -> stokesbed::stats::PressureDropSummary {
    let mut scene = bubbling(u, Stepper::BackwardEuler);
    scene.cell[2] = height;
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
    // Above u_mf ≈ 0.11 the gas carries the free bed: at u* 0.2 and 0.3 its weight within 0.05
    // (docs/MODEL.md §Fluidization curve: 0.98 and 0.99 at t ≤ 500), the distributor (a closed
    // row the spheres rest on, not in) a few per cent at most, and the 80-tall cell leaves the
    // bed free of the distributor's periodic image (contact not below −0.02). In the article's
    // 50-tall cell the bed at u* 0.3 rises against that image, which takes the excess (contact
    // < 0). At u* 0.05 the distributor takes half the weight from below.
    for u in [0.2, 0.3] {
        let s = late_pressure_drop(u, 80.0);
        assert!((s.late_mean - 1.0).abs() <= 0.05 && s.contact >= -0.02, "u* {u}: {s:?}");
        assert!((s.late_mean + s.contact - 1.0).abs() <= 0.05, "u* {u}, the balance: {s:?}");
    }
    let s = late_pressure_drop(0.3, 50.0);
    assert!(s.contact < -0.02 && (s.late_mean + s.contact - 1.0).abs() <= 0.05, "u* 0.3, 50 tall: {s:?}");
    let s = late_pressure_drop(0.05, 80.0);
    assert!(s.late_mean < 0.9 && s.contact > 0.1, "u* 0.05: {s:?}");
}
