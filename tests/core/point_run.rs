//! One map point run in-process (stokesbed::sweep::point), as the page's sweep workers run it.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn a_point_run_in_process_labels_the_run_and_measures_the_late_means() {
    use stokesbed::sweep::point::PointRun;
    let settle = stokesbed::Scene::preset("sedimentation")
        .unwrap()
        .with_set("fidelity.hydrodynamics", "\"free-draining\"")
        .unwrap();
    // Free-draining, the gas's drag on each sphere is exactly u*
    // (docs/MODEL.md §Fluidization curve), so its late mean is too, whatever the bed does.
    for u in ["0", "0.3"] {
        let scene = settle.with_set("gas", &format!("{{\"kind\": \"uniform\", \"u\": {u}}}")).unwrap();
        let mut run = PointRun::new(&scene, 150.0).unwrap();
        while !run.done() {
            run.advance(100).unwrap();
        }
        assert!((run.time() - 150.0).abs() < 1e-9 && run.progress() == 1.0);
        let r = run.result();
        assert!(r.label.is_some() && r.agreement.is_some_and(|a| a > 0.0 && a <= 1.0), "{r:?}");
        let drag = r.gas_drag.expect("sampled in the second half");
        assert!((drag - u.parse::<f64>().unwrap()).abs() < 1e-12, "u* {u}: drag {drag}");
        assert!(r.kinetic_energy.is_finite() && r.com_height > 1.0, "{r:?}");
    }
    assert!(PointRun::new(&settle, 0.0).is_err(), "until before the start");
}
