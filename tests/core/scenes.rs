//! Scene parsing, validation and placement.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::{Scene, PRESETS};
use stokesbed::{Error, Simulation};

#[test]
fn every_thesis_case_is_a_preset() {
    let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
    for name in [
        "sedimentation",
        "cohesive-sedimentation",
        "channeling",
        "bubbling",
        "slugging",
        "spouted-bed",
        "mixed-cohesive",
        "fcc-riser",
        "fcc-distributor-031",
        "fcc-distributor-021",
    ] {
        assert!(names.contains(&name), "missing preset {name}");
        assert_eq!(Scene::preset(name).unwrap().name, name);
    }
    let bubbling = Scene::preset("bubbling").unwrap();
    assert_eq!((bubbling.st, bubbling.fixed.len()), (10.0, 8));
    assert_eq!(bubbling.gas, stokesbed::scene::Gas::Uniform { u: 0.2 });
    let spout = Scene::preset("spouted-bed").unwrap();
    assert_eq!((spout.st, spout.dt, spout.gas), (30.0, 0.025, stokesbed::scene::Gas::Spout { u: 1.3, width: 3.5 }));
    assert!(Scene::preset("slugging").unwrap().fixed.is_empty());
    let c = Scene::preset("mixed-cohesive").unwrap().cohesion.unwrap();
    assert_eq!((c.m, c.n, c.s_f0, c.f_max), (1.0, 0.5, 0.05, 20.0));
}

#[test]
fn set_changes_one_field_and_validates() {
    let s = Scene::preset("bubbling").unwrap();
    assert_eq!(s.with_set("gas.u", "0.3").unwrap().gas, stokesbed::scene::Gas::Uniform { u: 0.3 });
    assert_eq!(s.with_set("st", "2.5").unwrap().st, 2.5);
    assert_eq!(
        s.with_set("fidelity.stepper", "backward-euler").unwrap().fidelity.stepper,
        stokesbed::scene::Stepper::BackwardEuler
    );
    assert!(s.with_set("cohesion", "null").unwrap().cohesion.is_none());
    assert!(s.with_set("st", "-3").unwrap_err().to_string().starts_with("st:"));
    assert!(s.with_set("gas.nope.x", "1").is_err());
    assert!(s.with_set("fidelity.stepper", "leapfrog").is_err());
    // u* on a scene without gas turns on a uniform gas (it used to vanish into the `none` tag).
    let still = Scene::preset("sedimentation").unwrap();
    assert_eq!(still.with_set("gas.u", "0.2").unwrap().gas, stokesbed::scene::Gas::Uniform { u: 0.2 });
}

#[test]
fn presets_parse_and_place_without_overlap() {
    for (name, _) in PRESETS {
        let scene = Scene::preset(name).unwrap();
        let sim = Simulation::new(&scene).unwrap();
        let p = sim.positions();
        for a in 0..p.len() {
            for b in a + 1..p.len() {
                let d = sim.cell().separation(p[a], p[b]);
                assert!(d[0].hypot(d[1]) >= 2.0, "{name}: {a},{b}");
            }
        }
        assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene, "{name} round trip");
    }
}

fn field_of(json: &str) -> String {
    match Scene::from_json(json) {
        Err(Error::Invalid { field, message }) => format!("{field}: {message}"),
        other => panic!("expected an invalid-scene error, got {other:?}"),
    }
}

#[test]
fn bad_scenes_name_the_field() {
    let good = Scene::preset("sedimentation").unwrap().to_json();
    let v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let with = |k: &str, x: serde_json::Value| {
        let mut v = v.clone();
        v[k] = x;
        v.to_string()
    };
    assert!(field_of(&with("st", serde_json::json!(-1.0))).starts_with("st:"));
    assert!(field_of(&with("dt", serde_json::json!(5.0))).starts_with("dt:"));
    assert!(field_of(&with("cell", serde_json::json!([0.0, 2.0, 50.0]))).starts_with("cell[0]:"));
    assert!(field_of(&with("fixed", serde_json::json!([[100.0, 1.0]]))).starts_with("fixed[0]:"));
    assert!(field_of(&with("bogus", serde_json::json!(1))).contains("bogus"));
    assert!(field_of("{ not json").starts_with("scene:"));
    let crowded = with("mobile", serde_json::json!({"random": {"count": 1500}}));
    assert!(field_of(&crowded).starts_with("mobile.random.count:"));
}

#[test]
fn the_auto_solver_takes_the_fast_far_field_from_the_crossover() {
    // A preset's pair table stays below `ITERATIVE_FROM` spheres; from it on, under `auto`, the
    // run takes the spectral far field and the iterative solve, and says so; an explicit solver
    // keeps the table.
    use stokesbed::hydro::config::LARGE_BED_FAR_FIELD;
    use stokesbed::parameters::ITERATIVE_FROM;
    let small = stokesbed::Simulation::new(&Scene::preset("bubbling").unwrap()).unwrap();
    let choice = small.hydro_choice().unwrap();
    assert_eq!((choice.far_field.as_str(), choice.solver), ("table 0.25", "direct"));
    let mut big = Scene::preset("sedimentation").unwrap();
    big = big.with_set("cell", "[120, 2, 150]").unwrap();
    big = big.with_set("mobile.random.z_range", "[3, 150]").unwrap();
    big = big.with_set("mobile.random.count", &ITERATIVE_FROM.to_string()).unwrap();
    let mut sim = stokesbed::Simulation::new(&big).unwrap();
    sim.step().unwrap();
    let choice = sim.hydro_choice().unwrap();
    assert_eq!((choice.far_field, choice.solver), (LARGE_BED_FAR_FIELD.label(), "iterative"));
    let direct = big.with_set("fidelity.solver", "\"direct\"").unwrap();
    let choice = stokesbed::Simulation::new(&direct).unwrap().hydro_choice().unwrap();
    assert_eq!((choice.far_field.as_str(), choice.solver), ("table 0.25", "direct"));
}

#[test]
fn a_larger_count_grows_the_cell_below_jamming_and_turns_spectral_past_the_dense_limit() {
    use stokesbed::hydro::config::LARGE_BED_FAR_FIELD;
    use stokesbed::packing::RESIZE_AREA_FRACTION;
    use stokesbed::scene::Mobile;
    let bubbling = Scene::preset("bubbling").unwrap(); // 17.5 × 80, band [3, 50], 8 fixed
    let same = bubbling.with_count(50).unwrap();
    assert_eq!((same.cell, &same.fixed), (bubbling.cell, &bubbling.fixed), "fewer spheres fit as they are");
    let big = bubbling.with_count(3000).unwrap();
    let Mobile::Random { count: 3000, z_range: Some([lo, hi]) } = big.mobile else { panic!("{:?}", big.mobile) };
    let fraction = 3000.0 * std::f64::consts::PI / (big.cell[0] * (hi - lo));
    assert!(fraction <= RESIZE_AREA_FRACTION * 1.0001, "{fraction}");
    assert!((big.cell[0] / big.cell[2] - 17.5 / 80.0).abs() < 0.02, "aspect kept: {:?}", big.cell);
    let pitch = |s: &Scene| s.cell[0] / s.fixed.len() as f64;
    assert!((pitch(&big) - 17.5 / 8.0).abs() < 0.2 && big.fixed.iter().all(|p| p[1] == 1.0), "distributor re-tiled");
    assert_eq!(big.fidelity.far_field, LARGE_BED_FAR_FIELD);
    assert_eq!(bubbling.with_count(1000).unwrap().fidelity.far_field, bubbling.fidelity.far_field);
    let e = bubbling.with_count(12_001).unwrap_err().to_string();
    assert!(e.starts_with("mobile.random.count: must be a whole number between 1 and 12000"), "{e}");
}
