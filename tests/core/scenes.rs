//! Scene parsing, validation and placement.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::{Scene, PRESETS};
use stokesbed::{Error, Simulation};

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
