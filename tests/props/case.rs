//! `Case::from_json` (`stokesbed solve`): the repo's cases (tests/core), mutated and generated.
use super::bounded::bounded;
use super::scene::{normal, unknown_parent, value, PEAK_BASE, PEAK_PER_BYTE};
use super::{config, mutate};
use proptest::prelude::*;
use serde_json::json;
use stokesbed::hydro::case::Case;
use stokesbed::parameters as par;
use stokesbed::Error;

/// The cases of tests/core/resistance.rs and tests/core/parameters.rs.
const CASES: &[&str] = &[
    r#"{"cell": [17.5, 2, 50], "particles": [[8, 25]], "hydrodynamics": "free-draining"}"#,
    r#"{"cell": [17.5, 2, 50], "particles": [[3, 20], [5.5, 20]], "fixed": [[8.75, 1]],
        "hydrodynamics": "full", "gas": {"kind": "uniform", "u": 0.5}}"#,
    r#"{"cell": [17.5, 2, 50], "particles": [[8, 25]], "hydrodynamics": "full", "table": false,
        "tolerance": 1e-8, "cutoff": 6, "xi_min": 1e-5, "self_image_lubrication": true,
        "gas": {"kind": "spout", "u": 1, "width": 3.5}}"#,
];

/// The fields a case error may name (`[i]` dropped), and "case" for the whole text.
const FIELDS: &[&str] = &[
    "case",
    "cell",
    "particles",
    "fixed",
    "hydrodynamics",
    "gas",
    "gas.kind",
    "gas.u",
    "gas.width",
    "self_image_lubrication",
    "table",
    "spacing",
    "tolerance",
    "cutoff",
    "xi_min",
];

fn parse_checked(text: String) {
    let len = text.len();
    let (r, peak) = bounded("Case::from_json", move || Case::from_json(&text));
    assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "peak heap {peak} B for {len} B of text");
    match r {
        Ok(c) => {
            assert_eq!(c.validate(), Ok(()));
            let again = Case::from_json(&serde_json::to_string(&c).unwrap());
            assert_eq!(again.as_ref(), Ok(&c), "an accepted case round-trips");
        }
        // An unknown field is named as written (its parent is a real field).
        Err(Error::Invalid { field, message }) => {
            let f = match unknown_parent(&field, &message) {
                "scene" => "case".to_string(),
                f => normal(f),
            };
            assert!(FIELDS.contains(&f.as_str()), "{field:?} is not a field ({message})");
        }
        Err(e) => panic!("not an Invalid error: {e:?}"),
    }
}

fn structured() -> impl Strategy<Value = serde_json::Value> {
    let cell = (value(&par::CELL[0]), value(&par::CELL[1]), value(&par::CELL[2]));
    let point = (-1.0..60.0f64, -1.0..60.0f64).prop_map(|(x, z)| json!([x, z]));
    (
        cell,
        prop::collection::vec(point.clone(), 0..20),
        prop::collection::vec(point, 0..4),
        prop::sample::select(vec!["free-draining", "far-field", "full", "none"]),
        (any::<bool>(), prop::option::of(value(&par::SPACING)), prop::option::of(value(&par::TOLERANCE))),
        (value(&par::LUBRICATION_CUTOFF), value(&par::XI_MIN), value(&par::GAS_U)),
    )
        .prop_map(|(cell, particles, fixed, tier, (table, spacing, tolerance), (cutoff, xi_min, u))| {
            let mut c = json!({"cell": [cell.0, cell.1, cell.2], "particles": particles, "fixed": fixed,
                "hydrodynamics": tier, "table": table, "cutoff": cutoff, "xi_min": xi_min,
                "gas": {"kind": "uniform", "u": u}});
            if let Some(s) = spacing {
                c["spacing"] = s;
            }
            if let Some(t) = tolerance {
                c["tolerance"] = t;
            }
            c
        })
}

proptest! {
    #![proptest_config(config(1024))]

    #[test]
    fn mutated_cases(case in prop::sample::select(CASES), ops in mutate::ops(4)) {
        parse_checked(mutate::apply(case, &ops));
    }

    #[test]
    fn structured_cases(case in structured(), ops in prop::collection::vec(mutate::op(), 0..2)) {
        parse_checked(mutate::apply(&case.to_string(), &ops));
    }
}

/// Text over the input limit is refused before parsing, naming "case".
#[test]
fn long_case_refused_up_front() {
    let text = " ".repeat(par::MAX_INPUT_BYTES + 1);
    let (r, peak) = bounded("long", move || Case::from_json(&text));
    let Err(Error::Invalid { field, message }) = r else { panic!("accepted") };
    assert_eq!(field, "case");
    assert!(message.contains(&par::MAX_INPUT_BYTES.to_string()), "{message}");
    assert!(peak < 4096, "allocated {peak} B before refusing");
}
