//! Steppers and collisions against analytic solutions and conservation laws.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::cell::Cell;
use stokesbed::collisions;
use stokesbed::integrate::thesis_exponential;
use stokesbed::scene::{Hydrodynamics, Mobile, Scene};
use stokesbed::Simulation;

/// 30 spheres over the bubbling preset's distributor, turning or not.
fn small_bed(rotation: bool) -> Scene {
    let mut scene = Scene::preset("bubbling").unwrap();
    scene.mobile = Mobile::Random { count: 30, z_range: Some([3.0, 30.0]) };
    scene.fidelity.rotation = rotation;
    scene
}

fn lone_sphere(st: f64, dt: f64) -> Scene {
    let mut s = Scene::preset("sedimentation").unwrap();
    s.st = st;
    s.dt = dt;
    s.fixed.clear();
    s.mobile = Mobile::Positions { positions: vec![[5.0, 25.0]], velocities: None, omega: None };
    s.fidelity.hydrodynamics = Hydrodynamics::FreeDraining;
    // The thesis stepper relaxes toward U0 (terminal_velocities), exactly when R = I.
    s.fidelity.stepper = stokesbed::scene::Stepper::ThesisExponential;
    s
}

#[test]
fn free_draining_sphere_relaxes_exponentially_to_terminal_velocity() {
    // St dU/dt = −(U − U0), U0 = (0, −1), U(0) = 0: U_z(t) = −(1 − e^(−t/St)),
    // z(t) = z0 − t + St (1 − e^(−t/St)). The thesis update is exact for R = I at any dt.
    for (st, dt) in [(1.0, 0.1), (10.0, 0.5), (0.05, 0.1)] {
        let mut sim = Simulation::new(&lone_sphere(st, dt)).unwrap();
        let n = 40;
        for _ in 0..n {
            sim.step().unwrap();
        }
        let t = n as f64 * dt;
        let uz = -(1.0 - (-t / st).exp());
        let z = (25.0 - t + st * (1.0 - (-t / st).exp())).rem_euclid(50.0);
        assert!((sim.velocities()[0][1] - uz).abs() < 1e-12, "St {st}: u_z {} vs {uz}", sim.velocities()[0][1]);
        assert!((sim.positions()[0][1] - z).abs() < 1e-10, "St {st}: z {} vs {z}", sim.positions()[0][1]);
        assert_eq!(sim.velocities()[0][0], 0.0);
        assert!((sim.time() - t).abs() < 1e-12);
    }
}

#[test]
fn exponential_update_conserves_relaxation_integral() {
    // Position increment equals ∫U dt of the exact relaxation for one step.
    let (h, st) = (0.3, 2.0);
    let mut pos = vec![[0.0, 0.0]];
    let mut vel = vec![[0.5, 2.0]];
    let u0 = vec![[0.1, -1.0]];
    thesis_exponential(&mut pos, &mut vel, &u0, h, st);
    let e = (-h / st).exp();
    for c in 0..2 {
        let u1 = [0.4, 3.0][c];
        assert!((vel[0][c] - (u0[0][c] + u1 * e)).abs() < 1e-15);
        assert!((pos[0][c] - (u0[0][c] * h + st * u1 * (1.0 - e))).abs() < 1e-15);
    }
}

fn momentum_energy(vel: &[[f64; 2]]) -> ([f64; 2], f64) {
    let p = vel.iter().fold([0.0, 0.0], |a, v| [a[0] + v[0], a[1] + v[1]]);
    (p, vel.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum())
}

#[test]
fn elastic_exchange_conserves_momentum_and_energy() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    // Oblique overlapping pair, approaching, and a pair across the periodic x boundary.
    let mut pos = vec![[5.0, 10.0], [6.2, 11.5], [0.3, 30.0], [17.0, 30.4]];
    let mut vel = vec![[0.7, 0.2], [-0.3, -0.9], [-1.0, 0.1], [0.4, 0.0]];
    let (p0, e0) = momentum_energy(&vel);
    let hits = collisions::resolve(&cell, &mut pos, &mut vel, &[], &[]);
    let (p1, e1) = momentum_energy(&vel);
    assert_eq!(hits, 2);
    assert!((p0[0] - p1[0]).abs() < 1e-14 && (p0[1] - p1[1]).abs() < 1e-14);
    assert!((e0 - e1).abs() < 1e-14 * e0);
    // The normal components were swapped (eq 54 along the line of centres).
    let d = cell.separation(pos[0], pos[1]);
    let r = d[0].hypot(d[1]);
    assert!(r >= 2.0, "pair left overlapping at r = {r}");
    let d = cell.separation(pos[2], pos[3]);
    assert!(d[0].hypot(d[1]) >= 2.0);
}

#[test]
fn head_on_collision_swaps_velocities() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let mut pos = vec![[5.0, 10.0], [6.9, 10.0]];
    let mut vel = vec![[1.0, 0.0], [-0.5, 0.0]];
    collisions::resolve(&cell, &mut pos, &mut vel, &[], &[]);
    assert_eq!(vel, vec![[-0.5, 0.0], [1.0, 0.0]]);
}

#[test]
fn fixed_sphere_reflects_normal_component() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let fixed = [[5.0, 1.0]];
    let mut pos = vec![[5.0 + 1.9 * 0.6, 1.0 + 1.9 * 0.8]];
    let mut vel = vec![[-0.3, -1.0]];
    collisions::resolve(&cell, &mut pos, &mut vel, &fixed, &[]);
    // Eq 56: v' = v − 2 (v·n) n with n = (0.6, 0.8): v·n = −0.98.
    let expect = [-0.3 + 2.0 * 0.98 * 0.6, -1.0 + 2.0 * 0.98 * 0.8];
    assert!((vel[0][0] - expect[0]).abs() < 1e-14 && (vel[0][1] - expect[1]).abs() < 1e-14);
    let d = cell.separation(pos[0], fixed[0]);
    assert!(d[0].hypot(d[1]) >= 2.0);
}

#[test]
fn sedimentation_leaves_no_overlap_and_settles() {
    let mut scene = Scene::preset("sedimentation").unwrap();
    scene.fidelity.hydrodynamics = Hydrodynamics::FreeDraining;
    let mut sim = Simulation::new(&scene).unwrap();
    let h0 = sim.sample().com_height;
    for _ in 0..300 {
        sim.step().unwrap();
        let pos = sim.positions();
        for a in 0..pos.len() {
            for b in a + 1..pos.len() {
                let d = sim.cell().separation(pos[a], pos[b]);
                assert!(
                    d[0].hypot(d[1]) >= 2.0 - 1e-9,
                    "step {}: {a},{b} overlap r = {}",
                    sim.steps(),
                    d[0].hypot(d[1])
                );
            }
            for f in sim.fixed() {
                let d = sim.cell().separation(pos[a], *f);
                assert!(d[0].hypot(d[1]) >= 2.0 - 1e-9);
            }
        }
    }
    assert!(sim.sample().com_height < h0 - 5.0, "the bed did not settle");
}

#[test]
fn same_seed_same_trajectory() {
    let scene = Scene::preset("sedimentation").unwrap();
    let (mut a, mut b) = (Simulation::new(&scene).unwrap(), Simulation::new(&scene).unwrap());
    for _ in 0..50 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(a.positions(), b.positions());
    let mut other = scene.clone();
    other.seed += 1;
    assert_ne!(Simulation::new(&other).unwrap().positions(), Simulation::new(&scene).unwrap().positions());
}

#[test]
fn jammed_sphere_holds_its_place_instead_of_overlapping() {
    // A sphere touching two fixed spheres 4 apart cannot move sideways: each push out of one fixed
    // sphere pushes it into the other. It keeps its place from before the step, at rest.
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let fixed = [[1.0, 5.0], [5.0, 5.0]];
    let before = vec![[3.0, 5.0]];
    let mut pos = vec![[3.3, 5.0]];
    let mut vel = vec![[0.5, 0.1]];
    collisions::resolve(&cell, &mut pos, &mut vel, &fixed, &before);
    for f in fixed {
        let d = cell.separation(pos[0], f);
        assert!(d[0].hypot(d[1]) >= 2.0 - 1e-12, "overlap left: {pos:?}");
    }
    assert_eq!((pos[0], vel[0]), ([3.0, 5.0], [0.0, 0.0]), "held where it was, at rest");
    assert!(!collisions::overlaps_any(&cell, &pos, &fixed));
}

#[test]
fn cohesion_reaches_the_y_images_only_when_asked() {
    // Two cohesive spheres 2.5 apart in x, free-draining, so U0 = F: gravity plus the pair force.
    // In-plane (default): the force is the law's F(S = 0.5); with y-images, the column of the
    // partner's images (every 2 radii in y) adds its in-plane components (cohesion.rs).
    use stokesbed::cohesion::{Cohesion, CohesionParams};
    use stokesbed::scene::{CohesionSpec, Cohesive};
    let law = Cohesion::new(CohesionParams { m: 2.0, n: 1.0, s_f0: 0.05, f_max: 5.0 }).unwrap();
    for y_images in [false, true] {
        let mut s = lone_sphere(10.0, 0.1);
        s.mobile = Mobile::Positions { positions: vec![[5.0, 20.0], [7.5, 20.0]], velocities: None, omega: None };
        s.cohesion = Some(CohesionSpec { m: 2.0, n: 1.0, s_f0: 0.05, f_max: 5.0, cohesive: Cohesive::All, y_images });
        let mut sim = Simulation::new(&s).unwrap();
        sim.step().unwrap();
        let u0 = sim.terminal_velocities()[0];
        let want = if y_images { law.pair_force_y_images([2.5, 0.0], 2.0)[0] } else { law.force(0.5) };
        assert!((u0[0] - want).abs() < 1e-12 * want, "y_images {y_images}: {u0:?} against {want}");
        assert!((u0[1] + 1.0).abs() < 1e-12, "gravity only in z: {u0:?}");
        if y_images {
            assert!(want > 1.2 * law.force(0.5), "the images add: {want} vs {}", law.force(0.5));
        }
    }
}

#[test]
fn only_the_listed_spheres_cohere() {
    // Spheres 0 and 1 listed, 2.5 apart; sphere 2 unlisted, 2.5 beyond sphere 1: free-draining,
    // so sphere 2 feels gravity only and spheres 0 and 1 pull on each other (the law at S = 0.5).
    use stokesbed::cohesion::{Cohesion, CohesionParams};
    use stokesbed::scene::{CohesionSpec, Cohesive};
    let law = Cohesion::new(CohesionParams { m: 2.0, n: 1.0, s_f0: 0.05, f_max: 5.0 }).unwrap();
    let mut s = lone_sphere(10.0, 0.1);
    s.mobile =
        Mobile::Positions { positions: vec![[5.0, 20.0], [7.5, 20.0], [10.0, 20.0]], velocities: None, omega: None };
    let cohesive = Cohesive::Indices(vec![1, 0]);
    s.cohesion = Some(CohesionSpec { m: 2.0, n: 1.0, s_f0: 0.05, f_max: 5.0, cohesive, y_images: false });
    let mut sim = Simulation::new(&s).unwrap();
    assert_eq!(sim.cohesive(), [true, true, false]);
    sim.step().unwrap();
    let u0 = sim.terminal_velocities();
    assert!((u0[0][0] - law.force(0.5)).abs() < 1e-12 * law.force(0.5), "{u0:?}");
    assert!((u0[1][0] + law.force(0.5)).abs() < 1e-12 * law.force(0.5), "{u0:?}");
    assert_eq!(u0[2][0], 0.0, "{u0:?}");
}

/// Resuming from an earlier state of the run (the page's replay): with the direct solve, the
/// continuation repeats the original run bit for bit, and the clock continues from there.
#[test]
fn a_run_rewound_to_an_earlier_state_repeats_itself_and_its_clock() {
    // With rotating spheres too: their angular velocities are part of the state.
    for rotation in [false, true] {
        let scene = small_bed(rotation);
        let mut sim = Simulation::new(&scene).unwrap();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let (t, step) = (sim.time(), sim.steps());
        let (pos, vel, omega) = (sim.positions().to_vec(), sim.velocities().to_vec(), sim.omega().to_vec());
        assert_eq!(omega.iter().any(|w| *w != 0.0), rotation, "spinning only with rotation");
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let (t10, pos10, omega10) = (sim.time(), sim.positions().to_vec(), sim.omega().to_vec());
        for _ in 0..7 {
            sim.step().unwrap();
        }
        sim.rewind(t, step, &pos, &vel, &omega).unwrap();
        assert_eq!((sim.time(), sim.steps(), sim.omega()), (t, step, omega.as_slice()));
        for _ in 0..5 {
            sim.step().unwrap();
        }
        assert_eq!(sim.positions(), pos10.as_slice(), "the same five steps again (rotation {rotation})");
        assert_eq!(sim.omega(), omega10.as_slice(), "and the same spins");
        assert_eq!((sim.time(), sim.steps()), (t10, step + 5));
        assert!(sim.rewind(t, step, &pos[1..], &vel, &omega).is_err(), "another sphere count");
        assert!(sim.rewind(t, step, &pos, &vel, &omega[1..]).is_err(), "another spin count");
        let mut nan = pos.clone();
        nan[0][0] = f64::NAN;
        assert!(sim.rewind(t, step, &nan, &vel, &omega).is_err());
        let mut spin = omega.clone();
        spin[0] = f64::INFINITY;
        assert!(sim.rewind(t, step, &pos, &vel, &spin).is_err());
        assert_eq!(sim.positions(), pos10.as_slice(), "a refused rewind changes nothing");
    }
}

/// The orientation the cell view marks is ∫ω dt: each step turns a sphere by h ω with the step's
/// ω (ω > 0 turns +z toward +x), kept in [0, 2π); without rotation it stays 0.
#[test]
fn orientation_is_the_integral_of_the_angular_velocity() {
    for rotation in [false, true] {
        let scene = small_bed(rotation);
        let mut sim = Simulation::new(&scene).unwrap();
        assert!(sim.orientation().iter().all(|a| *a == 0.0));
        let mut turned = vec![0.0; 30];
        for _ in 0..8 {
            sim.step().unwrap();
            for (a, w) in turned.iter_mut().zip(sim.omega()) {
                *a += scene.dt * w;
            }
        }
        for (a, want) in sim.orientation().iter().zip(&turned) {
            assert!((0.0..std::f64::consts::TAU).contains(a), "{a}");
            let d = (a - want).rem_euclid(std::f64::consts::TAU);
            assert!(d.min(std::f64::consts::TAU - d) < 1e-12, "θ {a} against ∫ω dt {want}");
        }
        assert_eq!(sim.orientation().iter().any(|a| *a != 0.0), rotation);
    }
}
