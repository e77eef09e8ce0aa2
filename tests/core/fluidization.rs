//! The gas drag over weight (docs/MODEL.md §Fluidization curve) against its exact limits: no gas
//! carries nothing whatever the spheres do, the drag is linear in u* (Stokes flow), and a
//! free-draining sphere carries exactly u*.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::{Gas, Hydrodynamics, Mobile, Scene};
use stokesbed::Simulation;

/// The bubbling preset's bed (distributor, full tier) with `n` spheres where the preset's seed
/// puts them, at rest, under `gas`.
fn bed_at_rest(n: usize, gas: Gas, tier: Hydrodynamics) -> Scene {
    let mut scene = Scene::preset("bubbling").unwrap().with_set("mobile.random.count", &n.to_string()).unwrap();
    scene.gas = gas;
    scene.fidelity.hydrodynamics = tier;
    let positions = Simulation::new(&scene).unwrap().positions().to_vec();
    scene.mobile = Mobile::Positions { velocities: Some(vec![[0.0, 0.0]; positions.len()]), positions, omega: None };
    scene
}

fn drag(scene: &Scene) -> f64 {
    Simulation::new(scene).unwrap().gas_drag().unwrap()
}

#[test]
fn no_gas_carries_no_drag_whatever_the_spheres_do() {
    for tier in [Hydrodynamics::Full, Hydrodynamics::FarField, Hydrodynamics::FreeDraining] {
        let mut scene = bed_at_rest(40, Gas::None, tier);
        let Mobile::Positions { positions, .. } = scene.mobile.clone() else { unreachable!() };
        let moving = (0..positions.len()).map(|i| [0.1 * (i % 3) as f64, -0.3 + 0.05 * (i % 7) as f64]).collect();
        scene.mobile = Mobile::Positions { positions, velocities: Some(moving), omega: None };
        let d = drag(&scene);
        assert!(d.abs() < 1e-9, "{tier:?}: drag {d}");
    }
}

#[test]
fn the_drag_is_linear_in_the_gas_velocity() {
    let d1 = drag(&bed_at_rest(40, Gas::Uniform { u: 0.05 }, Hydrodynamics::Full));
    let d2 = drag(&bed_at_rest(40, Gas::Uniform { u: 0.1 }, Hydrodynamics::Full));
    assert!(d1 > 0.0, "upward gas pushes up: {d1}");
    assert!((d2 - 2.0 * d1).abs() < 1e-9 * d2.abs().max(1.0), "{d2} vs 2 × {d1}");
}

#[test]
fn a_free_draining_sphere_carries_exactly_the_gas_velocity() {
    let scene = bed_at_rest(1, Gas::Uniform { u: 0.37 }, Hydrodynamics::FreeDraining);
    let Mobile::Positions { positions, .. } = scene.mobile.clone() else { unreachable!() };
    let scene =
        Scene { mobile: Mobile::Positions { positions, velocities: Some(vec![[0.2, -0.4]]), omega: None }, ..scene };
    assert!((drag(&scene) - 0.37).abs() < 1e-12);
}
