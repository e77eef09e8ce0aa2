//! One source for each limit and name: the parameter table, its one message, the names of the
//! steppers, tiers and far fields, the bench table, `--set` order and the resumed clock.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::bench::Row;
use stokesbed::cell::Cell;
use stokesbed::hydro::case::Case;
use stokesbed::hydro::resistance::{Hydro, HydroConfig};
use stokesbed::parameters::{self as par, fmt, parameter, Apply, PARAMETERS};
use stokesbed::scene::{FarField, Hydrodynamics, Stepper};
use stokesbed::{Error, Scene, Simulation};

fn invalid<T: std::fmt::Debug>(r: stokesbed::Result<T>) -> (String, String) {
    match r {
        Err(Error::Invalid { field, message }) => (field, message),
        other => panic!("expected an invalid-field error, got {other:?}"),
    }
}

const CASE: &str = r#"{"cell": [17.5, 2, 50], "particles": [[8, 25]], "hydrodynamics": "full""#;

#[test]
fn the_same_value_is_refused_with_the_same_message_everywhere() {
    let scene = Scene::preset("sedimentation").unwrap();
    let mut sim = Simulation::new(&Scene::preset("spouted-bed").unwrap()).unwrap();
    // The lubrication cutoff: scene, Simulation::set, the solve case and the hydrodynamics.
    let expected = "must be between 2 and 16 a; got 30";
    let key = "fidelity.lubrication_cutoff";
    assert_eq!(invalid(scene.with_set(key, "30")), (key.into(), expected.into()));
    assert_eq!(invalid(sim.set(key, "30")), (key.into(), expected.into()));
    assert_eq!(invalid(Case::from_json(&format!("{CASE}, \"cutoff\": 30}}"))), ("cutoff".into(), expected.into()));
    let config = HydroConfig { cutoff: 30.0, ..HydroConfig::default() };
    assert_eq!(invalid(Hydro::new(Cell::new([17.5, 2.0, 50.0]).unwrap(), config)), ("cutoff".into(), expected.into()));
    // The gas velocity, which the solve case once took up to 1e6.
    let expected = "must be between 0 and 10 u_t; got 20";
    let gas = r#"{"kind": "uniform", "u": 20}"#;
    assert_eq!(invalid(scene.with_set("gas", gas)), ("gas.u".into(), expected.into()));
    assert_eq!(invalid(sim.set("gas.u", "20")), ("gas.u".into(), expected.into()));
    assert_eq!(invalid(Case::from_json(&format!("{CASE}, \"gas\": {gas}}}"))), ("gas.u".into(), expected.into()));
    // St, huge: a short number, not 300 digits.
    let expected = "st: must be between 0.001 and 10000; got 1e300";
    assert_eq!(scene.with_set("st", "1e300").unwrap_err().to_string(), expected);
    assert_eq!(sim.set("st", "1e300").unwrap_err().to_string(), expected);
    assert_eq!(sim.set_st(1e300).unwrap_err().to_string(), expected);
    assert_eq!(sim.scene().st, 30.0, "nothing changed");
}

/// A scene holding every field of the table: a spout, cohesion by fraction, the pair table
/// (or, with `direct`, the direct sum).
fn full_scene(direct: bool) -> Scene {
    let base = Scene::preset("spouted-bed").unwrap();
    let far =
        if direct { r#"{"method": "direct", "tolerance": 1e-10}"# } else { r#"{"method": "table", "spacing": 0.25}"# };
    let cohesion = r#"{"m": 1, "n": 0.5, "s_f0": 0.05, "f_max": 20, "cohesive": {"fraction": 0.5}}"#;
    base.with_sets(&[("cohesion", cohesion), ("fidelity.far_field", far)]).unwrap()
}

fn number(p: &par::Parameter, v: f64) -> String {
    if p.integer {
        format!("{}", v as u64)
    } else {
        format!("{v:?}")
    }
}

#[test]
fn every_parameter_is_a_set_key_checked_by_its_row() {
    let scenes = [full_scene(false), full_scene(true)];
    let mut sims = scenes.clone().map(|s| Simulation::new(&s).unwrap());
    for p in PARAMETERS {
        let which = usize::from(p.key == "fidelity.far_field.tolerance");
        let scene = &scenes[which];
        assert_eq!(parameter(p.key), Some(p));
        let ok = scene.with_set(p.key, &number(p, p.default));
        assert!(ok.is_ok(), "{}: default {} refused: {ok:?}", p.key, p.default);
        assert_eq!(Simulation::needs_restart(p.key), p.apply == Apply::Restart, "{}", p.key);
        let mut outside = vec![];
        if p.max.is_finite() {
            outside.push(p.max * 2.0);
        }
        if p.min > 0.0 {
            outside.push(if p.integer { p.min - 1.0 } else { p.min / 2.0 });
        } else if !p.integer {
            outside.push(p.min - 1.0);
        }
        for v in outside {
            let row = if p.key == "gas.width" { p.with_max(scene.cell[0]) } else { *p };
            let got = invalid(scene.with_set(p.key, &number(p, v)));
            assert_eq!(got, (p.key.to_string(), row.message(v)), "{} = {v}", p.key);
            if p.apply == Apply::Live {
                let sim = &mut sims[which];
                assert_eq!(invalid(sim.set(p.key, &number(p, v))), got, "Simulation::set {} = {v}", p.key);
                assert_eq!(sim.scene(), scene, "a refused set changes nothing");
            }
        }
    }
    assert!(parameter("nope").is_none());
    let max = stokesbed::parameters::MAX_SPHERES;
    assert_eq!(par::COUNT.message(2.5), format!("must be a whole number between 1 and {max}; got 2.5"));
}

#[test]
fn messages_print_numbers_readably() {
    let scene = Scene::preset("sedimentation").unwrap();
    for (key, value, shown) in
        [("st", "1e300", "1e300"), ("dt", "1e-9", "1e-9"), ("fidelity.xi_min", "0.123456789", "0.1235")]
    {
        let message = scene.with_set(key, value).unwrap_err().to_string();
        assert!(message.ends_with(&format!("; got {shown}")) && message.len() < 80, "{message}");
    }
    assert_eq!(fmt(f64::MAX), "1.798e308");
    assert_eq!(fmt(1e-4), "1e-4");
}

#[test]
fn names_are_the_serde_spellings_and_parse_back() {
    let index = |s: Stepper| match s {
        Stepper::ThesisExponential => 0,
        Stepper::BackwardEuler => 1,
        Stepper::Exponential => 2,
        Stepper::Rk4 => 3,
    };
    assert!(Stepper::ALL.iter().enumerate().all(|(i, &s)| index(s) == i), "ALL holds each stepper once");
    for s in Stepper::ALL {
        assert_eq!(serde_json::to_value(s).unwrap(), serde_json::json!(s.name()));
        assert_eq!(Stepper::parse(s.name()), Ok(s));
        assert_eq!(s.to_string().parse::<Stepper>(), Ok(s));
    }
    let index = |h: Hydrodynamics| match h {
        Hydrodynamics::FreeDraining => 0,
        Hydrodynamics::FarField => 1,
        Hydrodynamics::Full => 2,
    };
    assert!(Hydrodynamics::ALL.iter().enumerate().all(|(i, &h)| index(h) == i), "ALL holds each tier once");
    for h in Hydrodynamics::ALL {
        assert_eq!(serde_json::to_value(h).unwrap(), serde_json::json!(h.name()));
        assert_eq!(Hydrodynamics::parse(h.name()), Ok(h));
    }
    let (field, message) = invalid(Stepper::parse("leapfrog").map_err(stokesbed::Error::from));
    assert_eq!(field, "fidelity.stepper");
    assert_eq!(message, "must be one of thesis-exponential, backward-euler, exponential, rk4; got \"leapfrog\"");
    for f in [
        FarField::Table { spacing: 0.1 },
        FarField::Table { spacing: 0.25 },
        FarField::default(),
        FarField::Direct { tolerance: 1e-4 },
        FarField::Direct { tolerance: 1e-12 },
        FarField::Direct { tolerance: 3.3e-9 },
    ] {
        assert_eq!(FarField::parse(&f.label()), Ok(f), "{}", f.label());
        let method = serde_json::to_value(f).unwrap()["method"].clone();
        assert_eq!(method, serde_json::json!(f.label().split(' ').next().unwrap()));
        assert!(FarField::METHODS.contains(&method.as_str().unwrap()));
    }
    assert_eq!(FarField::Direct { tolerance: 1e-12 }.label(), "direct 1e-12");
    let (field, message) = invalid(FarField::parse("table 5"));
    assert_eq!((field.as_str(), message), ("fidelity.far_field.spacing", par::SPACING.message(5.0)));
    assert!(FarField::parse("grid 0.1").is_err() && FarField::parse("table").is_err());
}

#[test]
fn set_order_does_not_matter() {
    let scene = Scene::preset("sedimentation").unwrap();
    let sets = [("mobile.random.count", "1000"), ("mobile.random.z_range", "[3,150]"), ("cell", "[120,2,150]")];
    let forward = scene.with_sets(&sets).unwrap();
    let mut reversed = sets;
    reversed.reverse();
    assert_eq!(scene.with_sets(&reversed).unwrap(), forward);
    // One at a time, the first is refused: 1000 spheres do not fit the preset's cell.
    assert_eq!(invalid(scene.with_set(sets[0].0, sets[0].1)).0, "mobile.random.count");
    // Validated once, at the end: the error names the field still out of range.
    let (field, _) = invalid(scene.with_sets(&[("cell[2]", "40"), ("st", "0")]));
    assert!(field == "st" || field == "mobile.random.z_range", "{field}");
    assert_eq!(forward.with_set("cell[2]", "160").unwrap().cell, [120.0, 2.0, 160.0]);
    assert!(scene.with_set("cell[3]", "1").is_err() && scene.with_set("st[0]", "1").is_err());
}

#[test]
fn a_resumed_state_continues_the_clock() {
    let scene = Scene::preset("sedimentation").unwrap();
    assert_eq!(scene.time, 0.0);
    assert!(!scene.to_json().contains("\"time\""), "presets stay as they are");
    let mut sim = Simulation::new(&scene).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let state = Scene::from_json(&sim.state_scene().to_json()).unwrap();
    assert_eq!(state.time, sim.time());
    let mut resumed = Simulation::new(&state).unwrap();
    assert_eq!(resumed.time(), sim.time());
    sim.step().unwrap();
    resumed.step().unwrap();
    assert_eq!(resumed.positions(), sim.positions());
    assert!((resumed.time() - 0.6).abs() < 1e-12 && (sim.time() - 0.6).abs() < 1e-12);
    assert_eq!(invalid(scene.with_set("time", "-1")), ("time".into(), "must be at least 0 a/u_t; got -1".into()));
    assert!(invalid(resumed.set("time", "3")).1.contains("reset"), "time restarts the run");
    // A new dt moves the clock on from now, not from t = 0.
    resumed.set("dt", "0.05").unwrap();
    resumed.step().unwrap();
    assert!((resumed.time() - 0.65).abs() < 1e-12, "{}", resumed.time());
}

#[test]
fn the_bench_table_lines_up() {
    let row = Row {
        mobile: 100,
        fixed: 5,
        cell: [17.5, 2.0, 50.0],
        repeats: 3,
        far_field_direct_ms: 12.345,
        far_field_table_ms: 0.1,
        lubrication_ms: 0.05,
        factorisation_ms: 0.4,
        solve_ms: 0.02,
        total_ms: 0.72,
        total_best_ms: 0.7,
        naive_total_ms: 1.2,
        dense_mflop: 8.4,
        naive_dense_mflop: 12.3,
        dense_gflops: 21.0,
        table_setup_ms: 50.0,
        direct_setup_ms: 5.0,
    };
    let line = row.line();
    assert_eq!(line.len(), Row::HEADER.len());
    let (head, cols): (Vec<_>, Vec<_>) = (Row::HEADER.split_whitespace().collect(), line.split_whitespace().collect());
    assert_eq!(head.len(), cols.len());
    // The page's end-to-end test reads the sizes and total_ms by position.
    assert_eq!((head[6], cols[0], cols[6]), ("total_ms", "100+5", "0.720"));
    let report = stokesbed::bench::Report { rows: vec![row], peak_gflops: 22.0 };
    assert_eq!(report.table(), format!("{}\n{line}\n{}\n", Row::HEADER, report.peak_line()));
}

#[cfg(all(not(target_arch = "wasm32"), feature = "cli"))]
mod cli {
    use std::path::Path;
    use std::process::Command;

    fn run(args: &[&str]) -> (bool, String) {
        let out = Command::new(env!("CARGO_BIN_EXE_stokesbed")).args(args).output().unwrap();
        (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
    }

    fn first_time(dir: &Path) -> f64 {
        let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
        csv.lines().nth(1).unwrap().split(',').next().unwrap().parse().unwrap()
    }

    #[test]
    fn set_values_are_validated_together_and_runs_resume_at_their_time() {
        let root = std::env::temp_dir().join(format!("stokesbed-params-{}", std::process::id()));
        let dir = |name: &str| root.join(name).to_string_lossy().into_owned();
        let (count, z, cell) = ("mobile.random.count=400", "mobile.random.z_range=[3,100]", "cell=[40,2,100]");
        for (name, order) in [("a", [count, z, cell]), ("b", [cell, z, count])] {
            let mut args = vec!["run", "sedimentation", "--until", "0", "--out"];
            let out = dir(name);
            args.push(&out);
            for set in &order {
                args.extend(["--set", set]);
            }
            let (ok, err) = run(&args);
            assert!(ok, "order {order:?}: {err}");
        }
        let (ok, err) = run(&["run", "sedimentation", "--set", "st=1e300", "--until", "0", "--out", &dir("c")]);
        assert!(!ok && err.contains("st: must be between 0.001 and 10000; got 1e300"), "{err}");

        let (ok, err) = run(&["run", "sedimentation", "--until", "0.3", "--out", &dir("d")]);
        assert!(ok, "{err}");
        let final_json = root.join("d").join("final.json").to_string_lossy().into_owned();
        let (ok, err) = run(&["run", &final_json, "--until", "0.5", "--out", &dir("e")]);
        assert!(ok, "{err}");
        assert_eq!(first_time(&root.join("d")), 0.0);
        assert!((first_time(&root.join("e")) - 0.3).abs() < 1e-12);
        let csv = std::fs::read_to_string(root.join("e").join("series.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 3, "header, t = 0.3 and two steps");
        let _ = std::fs::remove_dir_all(&root);
    }
}
