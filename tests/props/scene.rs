//! `Scene::from_json`: the presets, a resumed final.json and structured scenes, mutated.
use super::bounded::bounded;
use super::{config, mutate};
use proptest::prelude::*;
use serde_json::{json, Value};
use std::sync::OnceLock;
use stokesbed::parameters::{self as par, Parameter, PARAMETERS};
use stokesbed::scene::PRESETS;
use stokesbed::{Error, Scene, Simulation};

/// Heap a parse may hold at its peak, per byte of input, plus a constant. Measured
/// (`peak_per_byte` prints it): 1.1 B/B on the presets and a 12 000-sphere final.json; 25 B/B
/// at worst, the shortest values (`0,`) inside an internally tagged enum (`gas`, `far_field`),
/// which serde buffers as its `Content` tree (32 B a value) before reading the tag. 64 B/B
/// leaves a margin and, times `MAX_INPUT_BYTES` (16 MiB), is `MEMORY_BUDGET` (1 GiB); the
/// constant covers serde's and the message's small buffers.
pub const PEAK_PER_BYTE: usize = 64;
pub const PEAK_BASE: usize = 1 << 20;

/// Every field path a scene error may name, `[i]` indices dropped: the parameters, the
/// structured fields and their parents (schema errors name the innermost field they reach).
pub fn scene_fields() -> &'static [String] {
    static F: OnceLock<Vec<String>> = OnceLock::new();
    F.get_or_init(|| {
        let more = [
            "scene",
            "name",
            "description",
            "cell",
            "mobile",
            "mobile.random",
            "mobile.random.z_range",
            "mobile.positions",
            "mobile.positions.positions",
            "mobile.positions.velocities",
            "mobile.velocities",
            "fixed",
            "gas",
            "gas.kind",
            "cohesion",
            "cohesion.cohesive",
            "cohesion.cohesive.indices",
            "cohesion.y_images",
            "fidelity",
            "fidelity.hydrodynamics",
            "fidelity.far_field",
            "fidelity.far_field.method",
            "fidelity.self_image_lubrication",
            "fidelity.stepper",
            "fidelity.solver",
        ];
        let mut all: Vec<String> = PARAMETERS.iter().map(|p| normal(p.key)).collect();
        all.extend(more.map(String::from));
        all
    })
}

/// The field with its `[i]` indices dropped: `mobile.positions[3]` → `mobile.positions`.
pub fn normal(field: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in field.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// For an unknown field (named as written, `fidelity.colour`), its parent (`fidelity`, or
/// `scene` at the top); for a number too large for an f64, the top-level field it is in (inside
/// a tagged enum, `gas`, serde reads the literal before it checks the keys on its way); any
/// other field as is.
pub fn unknown_parent<'a>(field: &'a str, message: &str) -> &'a str {
    if message.starts_with("number out of range") {
        return field.split(['.', '[']).next().unwrap_or(field);
    }
    let unknown = message.strip_prefix("unknown field `").and_then(|m| m.rsplit_once("`, expected")).map(|(k, _)| k);
    match unknown.and_then(|k| field.strip_suffix(k)) {
        Some("") => "scene",
        Some(parent) => parent.strip_suffix('.').unwrap_or(parent),
        None => field,
    }
}

/// Checks an accepted scene against the table of ranges itself (not through `validate`, so a
/// range check dropped from validation is caught): every parameter the scene holds is in range.
pub fn in_ranges(s: &Scene) {
    let doc = serde_json::to_value(s).unwrap();
    for p in PARAMETERS {
        let pointer = format!("/{}", p.key.replace(['.', '['], "/").replace(']', ""));
        if let Some(v) = doc.pointer(&pointer).and_then(Value::as_f64) {
            assert!(v >= p.min && v <= p.max, "{} = {v} is outside {} … {}", p.key, p.min, p.max);
        }
    }
}

/// Panics unless `r` is a scene that validates and survives to_json/from_json, or an
/// `Invalid` error naming a field of `fields`.
pub fn check_outcome(r: &Result<Scene, Error>, fields: &[String]) {
    match r {
        Ok(s) => {
            in_ranges(s);
            assert_eq!(s.validate(), Ok(()), "an accepted scene validates again");
            assert_eq!(Scene::from_json(&s.to_json()).as_ref(), Ok(s), "an accepted scene round-trips");
        }
        Err(Error::Invalid { field, message }) => {
            assert!(!field.is_empty() && !message.is_empty(), "empty field or message: {field:?} {message:?}");
            assert!(fields.contains(&normal(unknown_parent(field, message))), "{field:?} is not a field ({message})");
        }
        Err(e) => panic!("not an Invalid error: {e:?}"),
    }
}

/// Parses `text` on a bounded thread; checks the outcome and the peak heap.
pub fn parse_checked(text: String) {
    let len = text.len();
    let (r, peak) = bounded("Scene::from_json", move || {
        let r = Scene::from_json(&text);
        drop(text);
        r
    });
    assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "peak heap {peak} B for {len} B of text");
    check_outcome(&r, scene_fields());
}

/// The inputs mutated: every preset, and a resumed state (`final.json`) of a short run.
pub fn seeds() -> &'static [String] {
    static S: OnceLock<Vec<String>> = OnceLock::new();
    S.get_or_init(|| {
        let mut all: Vec<String> = PRESETS.iter().map(|(_, j)| j.to_string()).collect();
        let mut sim = Simulation::new(&Scene::preset("cohesive-sedimentation").unwrap()).unwrap();
        for _ in 0..3 {
            sim.step().unwrap();
        }
        all.push(sim.state_scene().to_json());
        all
    })
}

/// A value for `p`: inside its range (ends included), just outside, an extreme or the wrong type.
pub fn value(p: &Parameter) -> BoxedStrategy<Value> {
    let (lo, hi) = (p.min, p.max.min(1e12));
    let inside = if p.integer {
        (lo as u64..=hi as u64).prop_map(|v| json!(v)).boxed()
    } else {
        (0.0..=1.0f64).prop_map(move |t| json!(lo + t * (hi - lo))).boxed()
    };
    prop_oneof![
        60 => inside,
        1 => Just(json!(p.min)),
        1 => Just(json!(hi)),
        1 => Just(json!(p.min - 1e-3 * (1.0 + p.min.abs()))),
        1 => Just(json!(hi * 1.001 + 1e-9)),
        1 => prop::sample::select(vec![json!(1e308), json!(-1.0), json!(0), json!(-0.0), json!(1e-320), json!(0.5),
            json!(u64::MAX), json!("1"), json!(null), json!([1]), json!({})]),
    ]
    .boxed()
}

fn point(l: [f64; 3]) -> impl Strategy<Value = Value> {
    prop_oneof![
        8 => (0.0..=l[0], 0.0..=l[2]).prop_map(|(x, z)| json!([x, z])),
        1 => Just(json!([-1.0, 1.0])),
        1 => Just(json!([l[0] + 1.0, 1.0])),
        1 => Just(json!([1.0])),
        1 => Just(json!([1.0, 2.0, 3.0])),
    ]
}

/// Scenes as JSON trees with each field in or out of its range (src/parameters.rs).
pub fn structured() -> impl Strategy<Value = Value> {
    let cell = (value(&par::CELL[0]), value(&par::CELL[1]), value(&par::CELL[2]));
    let common = (cell, value(&par::ST), value(&par::DT), value(&par::SEED), value(&par::TIME));
    let mobile = prop_oneof![
        (value(&par::COUNT), prop::option::of((0.0..60.0f64, 0.0..60.0f64)))
            .prop_map(|(count, z)| json!({"random": {"count": count, "z_range": z.map(|(a, b)| [a, b])}})),
        (prop::collection::vec(point([17.5, 2.0, 50.0]), 0..40), any::<bool>()).prop_map(|(p, v)| {
            let n = p.len();
            json!({"positions": {"positions": p, "velocities": v.then(|| vec![[0.1, -0.2]; n])}})
        }),
    ];
    let gas = prop_oneof![
        Just(json!({"kind": "none"})),
        value(&par::GAS_U).prop_map(|u| json!({"kind": "uniform", "u": u})),
        (value(&par::GAS_U), value(&par::GAS_WIDTH)).prop_map(|(u, w)| json!({"kind": "spout", "u": u, "width": w})),
        Just(json!({"kind": "jet"})),
    ];
    let cohesive = prop_oneof![
        Just(json!("all")),
        value(&par::COHESIVE_FRACTION).prop_map(|f| json!({"fraction": f})),
        prop::collection::vec(0..60usize, 0..10).prop_map(|ix| json!({"indices": ix})),
    ];
    let cohesion = prop::option::of(
        (
            value(&par::COHESION_M),
            value(&par::COHESION_N),
            value(&par::COHESION_S_F0),
            value(&par::COHESION_F_MAX),
            cohesive,
        )
            .prop_map(|(m, n, s, f, c)| json!({"m": m, "n": n, "s_f0": s, "f_max": f, "cohesive": c})),
    );
    let far = prop_oneof![
        value(&par::SPACING).prop_map(|s| json!({"method": "table", "spacing": s})),
        value(&par::TOLERANCE).prop_map(|t| json!({"method": "direct", "tolerance": t})),
        value(&par::TOLERANCE).prop_map(|t| json!({"method": "spectral", "tolerance": t})),
    ];
    let names = |v: &[&str]| prop::sample::select(v.iter().map(|s| json!(s)).collect::<Vec<_>>());
    let fidelity = (
        names(&["free-draining", "far-field", "full", "Full"]),
        far,
        value(&par::LUBRICATION_CUTOFF),
        value(&par::XI_MIN),
        names(&["thesis-exponential", "backward-euler", "exponential", "rk4", "euler"]),
        names(&["auto", "direct", "iterative"]),
        value(&par::SOLVER_TOLERANCE),
    )
        .prop_map(|(h, f, c, x, st, so, tol)| {
            json!({"hydrodynamics": h, "far_field": f, "lubrication_cutoff": c, "xi_min": x,
                   "stepper": st, "solver": so, "solver_tolerance": tol})
        });
    (common, mobile, prop::collection::vec(point([17.5, 2.0, 50.0]), 0..5), gas, cohesion, fidelity).prop_map(
        |((cell, st, dt, seed, time), mobile, fixed, gas, cohesion, fidelity)| {
            json!({"name": "p", "cell": [cell.0, cell.1, cell.2], "st": st, "dt": dt, "seed": seed, "time": time,
                   "mobile": mobile, "fixed": fixed, "gas": gas, "cohesion": cohesion, "fidelity": fidelity})
        },
    )
}

proptest! {
    #![proptest_config(config(1024))]

    /// Every preset and the resumed state, mutated: parsed or refused by field.
    #[test]
    fn mutated_scenes(seed in any::<prop::sample::Index>(), ops in mutate::ops(4)) {
        parse_checked(mutate::apply(seed.get::<String>(seeds()), &ops));
    }

    /// Structured scenes with values in and out of every range.
    #[test]
    fn structured_scenes(scene in structured(), ops in prop::collection::vec(mutate::op(), 0..2)) {
        parse_checked(mutate::apply(&serde_json::to_string(&scene).unwrap(), &ops));
    }
}

/// Arbitrary text, mostly not JSON at all.
#[test]
fn arbitrary_text() {
    proptest!(config(1024), |(text in ".{0,200}")| parse_checked(text));
}

/// The heap a parse takes per byte of its text on the real inputs (the measurement behind
/// [`PEAK_PER_BYTE`]).
#[test]
fn peak_per_byte() {
    let mut big = Scene::preset("bubbling").unwrap();
    let n = par::MAX_SPHERES;
    big.cell = [1e3, 2.0, 1e3];
    big.fixed.clear();
    big.fidelity.far_field = stokesbed::scene::FarField::Spectral { tolerance: 1e-6 };
    big.mobile = stokesbed::scene::Mobile::Positions {
        positions: (0..n).map(|i| [(i % 300) as f64 * 3.0 + 0.123456789, (i / 300) as f64 * 3.0 + 0.1]).collect(),
        velocities: Some(vec![[0.0123456789, -1.0000000001]; n]),
        omega: None,
    };
    let compact = serde_json::to_string(&big).unwrap();
    let mut worst = 0.0f64;
    for text in seeds().iter().chain([&big.to_json(), &compact]) {
        let len = text.len();
        let t = text.clone();
        let (r, peak) = bounded("peak", move || Scene::from_json(&t).map(|_| ()));
        assert_eq!(r, Ok(()));
        worst = worst.max(peak as f64 / len as f64);
        assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "{peak} B for {len} B");
    }
    eprintln!("Scene::from_json: at most {worst:.1} heap bytes per byte of text");
    // The worst case: the shortest values (`0,`) inside an internally tagged enum, which serde
    // buffers as a tree of its `Content` (32 B a value) before it reads the tag.
    let zeros = vec!["0"; 500_000].join(",");
    for text in [format!("{{\"gas\": {{\"u\": [{zeros}], \"kind\": \"uniform\"}}}}"), format!("[{zeros}]")] {
        let len = text.len();
        let (_, peak) = bounded("peak", move || Scene::from_json(&text).map(|_| ()));
        eprintln!("{len} B of zeros: {:.1} heap bytes per byte", peak as f64 / len as f64);
        assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "{peak} B for {len} B");
    }
    assert!(big.to_json().len() * 4 < par::MAX_INPUT_BYTES, "the largest resumed state fits the input limit");
}

/// Text over the input limit is refused before parsing, naming "scene" and the limit.
#[test]
fn long_text_refused_up_front() {
    let text = format!("{{\"name\": \"{}\"}}", "x".repeat(par::MAX_INPUT_BYTES));
    let len = text.len();
    let (r, peak) = bounded("long", move || Scene::from_json(&text).map(|_| ()));
    let Err(Error::Invalid { field, message }) = r else { panic!("accepted {len} B") };
    assert_eq!(field, "scene");
    assert!(message.contains(&par::MAX_INPUT_BYTES.to_string()), "{message}");
    assert!(peak < 4096, "allocated {peak} B before refusing");
}
