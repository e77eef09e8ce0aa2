//! Reproducible runs: the same scene and seed give the same series bit for bit. Natively and in
//! the browser worker; native against wasm is tests/e2e/test_drift.py.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::Mobile;
use stokesbed::{Scene, Simulation};

/// Steps of each run.
const STEPS: usize = 12;

/// Small beds (30 spheres packed into the lower 20 a, so that they touch and lubricate within a
/// few steps) on the paths a run can take: gas through a distributor of fixed spheres (pair table,
/// direct solve); cohesion of a seeded fraction; the iterative solver; the spectral far field
/// (with the iterative solver, the large beds' path).
fn scenes() -> Vec<(&'static str, Scene)> {
    let small = |name: &str, sets: &[(&str, &str)]| {
        let mut scene = Scene::preset(name).unwrap().with_sets(sets).unwrap();
        scene.mobile = Mobile::Random { count: 30, z_range: Some([3.0, 20.0]) };
        scene.validate().unwrap();
        scene
    };
    let spectral = r#"{"method": "spectral", "tolerance": 1e-6}"#;
    vec![
        ("bubbling", small("bubbling", &[])),
        ("mixed-cohesive", small("mixed-cohesive", &[])),
        ("bubbling, iterative", small("bubbling", &[("fidelity.solver", "\"iterative\"")])),
        (
            "bubbling, spectral",
            small("bubbling", &[("fidelity.far_field", spectral), ("fidelity.solver", "\"iterative\"")]),
        ),
    ]
}

/// Every bit of the state after each step: the series' sample (t, E, h, the velocity spreads),
/// then every position and velocity.
fn run(scene: &Scene, steps: usize) -> Vec<Vec<u64>> {
    let mut sim = Simulation::new(scene).unwrap();
    (0..steps)
        .map(|_| {
            sim.step().unwrap();
            let s = sim.sample();
            let sample = [s.t, s.kinetic_energy, s.com_height, s.std_ux, s.std_uz, s.std_speed];
            let state = sim.positions().iter().chain(sim.velocities()).flatten();
            sample.iter().chain(state).map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn the_same_scene_and_seed_give_the_same_series_bit_for_bit() {
    for (name, scene) in scenes() {
        let (a, b) = (run(&scene, STEPS), run(&scene, STEPS));
        for (k, (a, b)) in a.iter().zip(&b).enumerate() {
            assert!(a == b, "{name}: step {} differs", k + 1);
        }
        // The check has teeth: another seed is another series.
        let other = Scene { seed: scene.seed + 1, ..scene.clone() };
        assert_ne!(run(&other, 1), a[..1], "{name}: the seed is used");
    }
}
