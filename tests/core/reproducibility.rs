//! Reproducible runs: the same scene and seed give the same series bit for bit, and a run resumed
//! from its saved state (`Simulation::state_scene` through JSON, as final.json and share links
//! hold it) continues the uninterrupted one bit for bit, clock included. Natively and in the
//! browser worker; native against wasm is tests/e2e/test_drift.py.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::{Mobile, Solver};
use stokesbed::{Scene, Simulation};

/// Steps of each run; the resumed runs start from the state after `RESUME_AT`.
const STEPS: usize = 12;
const RESUME_AT: usize = 5;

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

/// The state after `steps` steps, as a scene that resumes it (through its JSON).
fn saved(scene: &Scene, steps: usize) -> Scene {
    let mut sim = Simulation::new(scene).unwrap();
    (0..steps).for_each(|_| sim.step().unwrap());
    Scene::from_json(&sim.state_scene().to_json()).unwrap()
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

/// The direct solve continues bit for bit, clock included (`Simulation`'s clock counts t = k·dt
/// from t = 0 on a resumed run too). The iterative solve starts cold on a resumed run where the
/// uninterrupted one starts from its last answer, so the two agree to the solver's tolerance (a
/// few 1e-9 here, against the default 1e-6), not bit for bit: the warm start is not part of the
/// saved state.
#[test]
fn a_run_resumed_from_its_saved_state_continues_it_bit_for_bit() {
    for (name, scene) in scenes() {
        let whole = run(&scene, STEPS);
        let resumed = run(&saved(&scene, RESUME_AT), STEPS - RESUME_AT);
        let iterative = scene.fidelity.solver == Solver::Iterative;
        for (k, (a, b)) in whole[RESUME_AT..].iter().zip(&resumed).enumerate() {
            let step = RESUME_AT + k + 1;
            assert_eq!(a[0], b[0], "{name}: the clock at step {step}");
            if !iterative {
                assert!(a == b, "{name}: step {step} differs");
                continue;
            }
            let gap = a[6..].iter().zip(&b[6..]).map(|(x, y)| (f64::from_bits(*x) - f64::from_bits(*y)).abs());
            let gap = gap.fold(0.0, f64::max);
            let tolerance = scene.fidelity.solver_tolerance;
            assert!(gap < tolerance, "{name}: step {step}: the states differ by {gap:e} (tolerance {tolerance:e})");
        }
    }
}

/// `stokesbed run` resumed from its final.json against one uninterrupted run.
#[cfg(all(not(target_arch = "wasm32"), feature = "cli"))]
mod cli {
    use std::path::Path;
    use std::process::Command;

    fn run(scene: &str, until: &str, out: &Path) {
        run_with(scene, until, out, &[]);
    }

    /// The same with more `--set`s on the preset.
    fn run_with(scene: &str, until: &str, out: &Path, extra: &[&str]) {
        let sets = [&["mobile.random.count=30", "mobile.random.z_range=[3,20]"][..], extra].concat();
        let mut args = vec!["run", scene, "--until", until, "--out", out.to_str().unwrap()];
        if !scene.ends_with(".json") {
            sets.iter().for_each(|s| args.extend(["--set", s]));
        }
        let done = Command::new(env!("CARGO_BIN_EXE_stokesbed")).args(&args).output().unwrap();
        assert!(done.status.success(), "{args:?}: {}", String::from_utf8_lossy(&done.stderr));
    }

    /// series.csv: the header's names and every row's fields as text.
    fn series(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
        let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
        let mut lines = csv.lines().map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
        (lines.next().unwrap(), lines.collect())
    }

    /// The resumed series starts at the saved time with the saved state and then repeats the
    /// uninterrupted run's rows: every column of the state (t, E, h, the velocity spreads, the
    /// probe, the slug peak, the porosity, the voids) the same text, so the same bits (Rust prints
    /// the shortest string that reads back to the same f64). The running means and spreads of E and
    /// h (`ke_mean` … `com_std`) and the regime windows start again at the resumed start: they
    /// are over the rows of this run.
    #[test]
    fn a_run_resumed_from_final_json_continues_its_series_bit_for_bit() {
        let root = std::env::temp_dir().join(format!("stokesbed-resume-{}", std::process::id()));
        let (whole, first, second) = (root.join("whole"), root.join("first"), root.join("second"));
        run("bubbling", "3", &whole);
        run("bubbling", "1.3", &first);
        run(first.join("final.json").to_str().unwrap(), "3", &second);
        let (header, whole) = series(&whole);
        let (_, resumed) = series(&second);
        assert_eq!((whole.len(), resumed.len()), (31, 18), "rows at t = 0, 0.1, … 3 and 1.3, … 3");
        let restarting = ["ke_mean", "ke_std", "com_mean", "com_std", "regime"];
        let column = |name: &str| header.iter().position(|h| h == name).unwrap();
        for (row, (a, b)) in whole[13..].iter().zip(&resumed).enumerate() {
            for (c, name) in header.iter().enumerate().filter(|(_, h)| !restarting.contains(&h.as_str())) {
                assert_eq!(a[c], b[c], "row {row} of the resumed run, column {name}");
            }
        }
        // The running statistics do start again: h's spread is 0 over the one row at the start.
        assert_eq!(resumed[0][column("com_std")].parse::<f64>().unwrap(), 0.0);
        assert_ne!(whole[13][column("com_std")], resumed[0][column("com_std")]);
        assert!(whole.iter().all(|r| r[column("omega_rms")] == "0"), "no spin without rotation");
        let _ = std::fs::remove_dir_all(&root);
    }

    /// With rotating spheres final.json holds ω too: the resumed run's rms ω (series.csv
    /// `omega_rms`) and every other state column repeat the uninterrupted run's.
    #[test]
    fn a_rotating_run_resumed_from_final_json_continues_its_spin() {
        let root = std::env::temp_dir().join(format!("stokesbed-resume-spin-{}", std::process::id()));
        let (whole, first, second) = (root.join("whole"), root.join("first"), root.join("second"));
        let spin = ["fidelity.rotation=true"];
        run_with("bubbling", "1.5", &whole, &spin);
        run_with("bubbling", "0.7", &first, &spin);
        run(first.join("final.json").to_str().unwrap(), "1.5", &second);
        let (header, whole) = series(&whole);
        let (_, resumed) = series(&second);
        let column = |name: &str| header.iter().position(|h| h == name).unwrap();
        let omega = column("omega_rms");
        assert!(whole[7..].iter().all(|r| r[omega].parse::<f64>().unwrap() > 0.0), "spinning");
        for (row, (a, b)) in whole[7..].iter().zip(&resumed).enumerate() {
            for name in ["t", "kinetic_energy", "com_height", "std_speed", "omega_rms"] {
                assert_eq!(a[column(name)], b[column(name)], "row {row} of the resumed run, column {name}");
            }
        }
        let _ = std::fs::remove_dir_all(&root);
    }
}
