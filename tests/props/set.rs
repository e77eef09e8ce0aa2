//! `Scene::apply_set`, `with_set` and `with_sets` (the CLI's and the sweep's `--set KEY=VALUE`).
use super::bounded::bounded;
use super::scene::{check_outcome, scene_fields, value, PEAK_BASE, PEAK_PER_BYTE};
use super::{config, mutate};
use proptest::prelude::*;
use stokesbed::parameters::PARAMETERS;
use stokesbed::scene::PRESETS;
use stokesbed::{Error, Scene};

/// Keys: the parameters', the structured fields', and random dotted and bracketed paths.
fn key() -> impl Strategy<Value = String> {
    let mut known: Vec<String> = PARAMETERS.iter().map(|p| p.key.to_string()).collect();
    known.extend(scene_fields().iter().cloned());
    known.extend(
        [
            "cell[3]",
            "cell[99999999999999999999]",
            "cell[-1]",
            "cell[]",
            "mobile.random.z_range[1]",
            "fixed[0]",
            "fixed[0][1]",
            "fidelity.far_field.method",
            "gas.kind",
            "",
            ".",
            "..",
            "st.",
            ".st",
            "st[0]",
            "cohesion.cohesive.fraction",
        ]
        .map(String::from),
    );
    prop_oneof![
        4 => prop::sample::select(known),
        1 => "[a-z_]{1,8}(\\.[a-z_]{1,8}|\\[[0-9]{1,3}\\]){0,3}",
        1 => ".{0,12}",
    ]
}

/// Values: in and out of each parameter's range, names, JSON fragments, random text.
fn set_value() -> impl Strategy<Value = String> {
    let any_param = prop::sample::select(PARAMETERS.to_vec()).prop_flat_map(|p| value(&p));
    let names = [
        "full",
        "far-field",
        "free-draining",
        "rk4",
        "exponential",
        "backward-euler",
        "iterative",
        "direct",
        "auto",
        "table 0.1",
        "spectral 1e-6",
        "{\"kind\": \"spout\", \"u\": 1, \"width\": 2}",
        "{\"method\": \"table\", \"spacing\": 0.02}",
        "{\"random\": {\"count\": 1e9}}",
        "[1e3, 1e3, 1e3]",
        "{\"kind\": \"uniform\"}",
        "{\"m\": 2, \"n\": 1, \"s_f0\": 0.05, \"f_max\": 1}",
    ];
    prop_oneof![
        4 => any_param.prop_map(|v| v.to_string()),
        2 => prop::sample::select(names.map(String::from).to_vec()),
        1 => prop::sample::select(mutate::EXTREMES.to_vec()).prop_map(String::from),
        1 => ".{0,24}",
        1 => (prop::sample::select(names.map(String::from).to_vec()), mutate::ops(2))
            .prop_map(|(v, ops)| mutate::apply(&v, &ops)),
    ]
}

/// Checks an outcome of `--set`s: an error names one of the keys or a scene field.
fn check(r: &Result<Scene, Error>, keys: &[String]) {
    let mut fields: Vec<String> = scene_fields().to_vec();
    fields.extend(keys.iter().map(|k| super::scene::normal(k)));
    check_outcome(r, &fields);
}

fn preset() -> impl Strategy<Value = Scene> {
    prop::sample::select(PRESETS.iter().map(|(n, _)| Scene::preset(n).unwrap()).collect::<Vec<_>>())
}

proptest! {
    #![proptest_config(config(1024))]

    /// One `--set` on a preset: validated, or refused naming the key or the field.
    #[test]
    fn one_set(scene in preset(), key in key(), value in set_value()) {
        let len = scene.to_json().len() + key.len() + value.len();
        let k = key.clone();
        let (r, peak) = bounded("with_set", move || scene.with_set(&k, &value));
        assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "peak heap {peak} B for {len} B");
        check(&r, &[key]);
    }

    /// Several `--set`s applied together: the same, and never a panic between them.
    #[test]
    fn several_sets(scene in preset(), sets in prop::collection::vec((key(), set_value()), 1..5)) {
        let keys: Vec<String> = sets.iter().map(|(k, _)| k.clone()).collect();
        let (r, _) = bounded("with_sets", move || scene.with_sets(&sets));
        check(&r, &keys);
    }
}
