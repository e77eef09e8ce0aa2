//! Full-R steppers (docs/MODEL.md §Time integration) against analytic solutions and each other.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::integrate::{backward_euler, exponential, largest_eigenvalue, rk4, thesis_exponential};
use stokesbed::scene::{Hydrodynamics, Mobile, Scene, Stepper};
use stokesbed::{Error, Simulation};

/// A fixed SPD 4 × 4 matrix (two spheres) with eigenvalues spread over 0.5 … 6.
fn spd() -> Vec<f64> {
    let b = [[1.0, 0.3, -0.2, 0.1], [0.0, 1.2, 0.4, -0.3], [0.5, 0.0, 0.9, 0.2], [0.1, -0.4, 0.0, 1.5]];
    let mut r = vec![0.0; 16];
    for i in 0..4 {
        for j in 0..4 {
            r[i * 4 + j] = (0..4).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { 0.5 } else { 0.0 };
        }
    }
    r
}

fn identity(n: usize) -> Vec<f64> {
    (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect()
}

#[test]
fn with_r_identity_exponential_equals_thesis_update() {
    let (h, st) = (0.3, 2.0);
    let u0 = [[0.1, -1.0], [0.0, -0.7]];
    let (mut p1, mut v1) = (vec![[1.0, 2.0], [3.0, 4.0]], vec![[0.5, 0.2], [-0.1, 0.3]]);
    let (mut p2, mut v2) = (p1.clone(), v1.clone());
    thesis_exponential(&mut p1, &mut v1, &u0, h, st);
    exponential(&mut p2, &mut v2, &u0, &identity(4), h, st).unwrap();
    for i in 0..2 {
        for c in 0..2 {
            assert!((p1[i][c] - p2[i][c]).abs() < 1e-13 && (v1[i][c] - v2[i][c]).abs() < 1e-13);
        }
    }
}

#[test]
fn backward_euler_matches_its_closed_form() {
    // R = I: U' = (St U + h U0)/(St + h), X' = X + h U'.
    let (h, st) = (0.5, 1.5);
    let (mut p, mut v) = (vec![[0.0, 0.0]], vec![[1.0, -2.0]]);
    let u0 = [[0.2, -1.0]];
    backward_euler(&mut p, &mut v, &u0, &identity(2), h, st).unwrap();
    for c in 0..2 {
        let expect = (st * [1.0, -2.0][c] + h * u0[0][c]) / (st + h);
        assert!((v[0][c] - expect).abs() < 1e-14);
        assert!((p[0][c] - h * expect).abs() < 1e-14);
    }
}

#[test]
fn exponential_and_fine_rk4_agree_on_a_full_matrix() {
    // Two independent integrators of St dU/dt = −R(U − U0): the exact step and RK4 with 200 substeps.
    let (r, st, h) = (spd(), 1.3, 0.4);
    let u0 = [[0.1, -1.0], [-0.2, -0.8]];
    let (mut pe, mut ve) = (vec![[1.0, 2.0], [4.0, 5.0]], vec![[0.7, 0.0], [0.0, 0.9]]);
    let (mut pr, mut vr) = (pe.clone(), ve.clone());
    exponential(&mut pe, &mut ve, &u0, &r, h, st).unwrap();
    for _ in 0..200 {
        rk4(&mut pr, &mut vr, &u0, &r, h / 200.0, st).unwrap();
    }
    for i in 0..2 {
        for c in 0..2 {
            assert!((ve[i][c] - vr[i][c]).abs() < 1e-10, "velocity {i},{c}: {} vs {}", ve[i][c], vr[i][c]);
            assert!((pe[i][c] - pr[i][c]).abs() < 1e-10, "position {i},{c}");
        }
    }
    // Backward Euler is first order: its error against the exact step falls ~linearly with h.
    let err = |n: usize| {
        let (mut p, mut v) = (vec![[1.0, 2.0], [4.0, 5.0]], vec![[0.7, 0.0], [0.0, 0.9]]);
        for _ in 0..n {
            backward_euler(&mut p, &mut v, &u0, &r, h / n as f64, st).unwrap();
        }
        (0..2).flat_map(|i| (0..2).map(move |c| (i, c))).map(|(i, c)| (v[i][c] - ve[i][c]).abs()).fold(0.0, f64::max)
    };
    let (e1, e2) = (err(10), err(20));
    assert!(e2 < 0.6 * e1 && e2 > 0.4 * e1, "backward Euler not first order: {e1} → {e2}");
}

#[test]
fn power_iteration_finds_the_largest_eigenvalue() {
    // Trace and determinant bound it: λ_max ≤ trace; for I it is 1.
    let l = largest_eigenvalue(&identity(6), 6);
    assert!((l - 1.02).abs() < 1e-9, "{l}");
    let r = spd();
    let l = largest_eigenvalue(&r, 4);
    let trace: f64 = (0..4).map(|i| r[i * 5]).sum();
    assert!(l > trace / 4.0 && l < 1.03 * trace);
}

#[test]
fn rk4_refuses_an_unstable_step_and_keeps_the_state() {
    // R = I, h/St = 10 > 2.785: the explicit step would grow; it is refused with the reason.
    let (mut p, mut v) = (vec![[1.0, 1.0]], vec![[0.0, 0.0]]);
    let err = rk4(&mut p, &mut v, &[[0.0, -1.0]], &identity(2), 0.1, 0.01).unwrap_err();
    assert!(err.to_string().contains("RK4 is unstable"), "{err}");
    assert_eq!((p, v), (vec![[1.0, 1.0]], vec![[0.0, 0.0]]));

    let mut scene = Scene::preset("sedimentation").unwrap();
    scene.fidelity.hydrodynamics = Hydrodynamics::FreeDraining;
    scene.fidelity.stepper = Stepper::Rk4;
    scene.st = 0.01;
    scene.mobile = Mobile::Positions { positions: vec![[5.0, 25.0]], velocities: None, omega: None };
    let mut sim = Simulation::new(&scene).unwrap();
    match sim.step() {
        Err(Error::BlowUp { message, .. }) => assert!(message.contains("backward-euler")),
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert_eq!(sim.steps(), 0);
    assert_eq!(sim.positions(), &[[5.0, 25.0]]);
}

#[test]
fn every_stepper_runs_full_sd_sedimentation_without_overlap() {
    for stepper in [Stepper::ThesisExponential, Stepper::BackwardEuler, Stepper::Exponential] {
        let mut scene = Scene::preset("sedimentation").unwrap();
        scene.fidelity.stepper = stepper;
        scene.mobile = Mobile::Random { count: 20, z_range: Some([3.0, 30.0]) };
        let mut sim = Simulation::new(&scene).unwrap();
        for _ in 0..30 {
            sim.step().unwrap();
        }
        let p = sim.positions();
        for a in 0..p.len() {
            assert!(p[a][0].is_finite() && p[a][1].is_finite());
            for b in a + 1..p.len() {
                let d = sim.cell().separation(p[a], p[b]);
                assert!(d[0].hypot(d[1]) >= 2.0 - 1e-9, "{stepper:?}: overlap");
            }
        }
        assert!(sim.sample().kinetic_energy < 10.0, "{stepper:?}: kinetic energy unbounded");
    }
}
