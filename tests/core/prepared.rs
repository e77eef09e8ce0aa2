//! Prepared starts (assets/states/, `scene::prepared`): every shipped one fits its preset and a
//! scene starts from it exactly; one that no longer fits (another sphere count, cell or schema)
//! is refused by name with the command that remakes it; that command remakes it.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::prepared::{PreparedState, PREPARED};
use stokesbed::scene::Mobile;
use stokesbed::{Scene, Simulation};

fn started_from(name: &str) -> Scene {
    let state = PreparedState::find(name).unwrap();
    let mut scene = Scene::preset(&state.preset).unwrap();
    scene.mobile = Mobile::Prepared(name.to_string());
    scene
}

#[test]
fn every_prepared_start_fits_its_preset_and_a_scene_starts_from_it_exactly() {
    assert!(PREPARED.len() >= 6, "{} prepared starts", PREPARED.len());
    for (name, _) in PREPARED {
        let state = PreparedState::find(name).unwrap();
        assert!(state.command.starts_with(&format!("stokesbed prepare {} --until ", state.preset)), "{name}");
        assert!(state.command.ends_with(&format!("--name {name}")), "{name}: {}", state.command);
        let scene = started_from(name);
        scene.validate().unwrap();
        assert_eq!(scene.mobile_count(), state.mobile);
        let sim = Simulation::new(&scene).unwrap();
        assert_eq!((sim.positions(), sim.velocities()), (&state.positions[..], &state.velocities[..]), "{name}");
        assert_eq!(sim.time(), 0.0, "a prepared start counts from 0");
        // The scene's JSON names the state; read back, it is the same scene.
        let json = scene.to_json();
        assert!(json.contains(&format!("\"prepared\": \"{name}\"")), "{json}");
        assert_eq!(Scene::from_json(&json).unwrap(), scene);
    }
}

#[test]
fn a_prepared_start_that_no_longer_fits_is_refused_by_name() {
    let (name, text) = PREPARED.iter().find(|(n, _)| *n == "bubbling-settled").unwrap();
    let good = PreparedState::parse(name, text).unwrap();
    let refused = |s: &PreparedState| s.check_fits_preset().unwrap_err().to_string();
    let mut more = good.clone();
    more.mobile += 1;
    more.positions.push([1.0, 30.0]);
    more.velocities.push([0.0; 2]);
    let mut taller = good.clone();
    taller.cell[2] = 60.0;
    let mut fewer_fixed = good.clone();
    fewer_fixed.fixed -= 1;
    for s in [&more, &taller, &fewer_fixed] {
        let e = refused(s);
        assert!(e.contains("\"bubbling-settled\" no longer fits preset bubbling"), "{e}");
        assert!(e.contains(&good.command), "the error says how to remake it: {e}");
    }
    // Another schema is refused before its fields are read.
    let e = PreparedState::parse(name, &text.replacen("\"schema\":1", "\"schema\":2", 1)).unwrap_err().to_string();
    assert!(e.contains("\"bubbling-settled\" has schema 2") && e.contains("remake it"), "{e}");
    let e = PreparedState::parse(name, &text.replacen("\"mobile\":100", "\"mobile\":99", 1)).unwrap_err().to_string();
    assert!(e.contains("inconsistent"), "{e}");
    // A scene on another cell than the state's, and a name that is not shipped.
    let mut scene = started_from(name);
    scene.cell[2] = 60.0;
    let e = scene.validate().unwrap_err().to_string();
    assert!(e.starts_with("mobile.prepared") && e.contains("\"bubbling-settled\" has cell"), "{e}");
    scene.mobile = Mobile::Prepared("nope".into());
    let e = Scene::from_json(&scene.to_json()).unwrap_err().to_string();
    assert!(e.contains("no prepared start \"nope\"") && e.contains("bubbling-settled"), "{e}");
}

/// The settled bed's command, run again, remakes it: the bed at rest after 150 time units, to
/// 1e-6 radii (bit for bit on one machine; the rest is the spread of rounding across CPUs,
/// damped out in a bed at rest).
#[cfg(all(not(target_arch = "wasm32"), feature = "cli"))]
#[test]
fn a_prepared_start_is_remade_by_its_command() {
    let shipped = PreparedState::find("bubbling-settled").unwrap();
    let words: Vec<&str> = shipped.command.split(' ').collect();
    assert!(words.iter().all(|w| !w.contains('\'')), "plain words: {}", shipped.command);
    let dir = std::env::temp_dir().join(format!("stokesbed-prepare-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_stokesbed"))
        .args(&words[1..])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.join("bubbling-settled.json")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let remade = PreparedState::parse("bubbling-settled", &text).unwrap();
    assert_eq!((&remade.command, remade.time, remade.mobile), (&shipped.command, shipped.time, shipped.mobile));
    let worst = remade
        .positions
        .iter()
        .zip(&shipped.positions)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "the remade bed differs by {worst} radii");
    // `stokesbed scenes` lists every prepared start with the command that makes it.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_stokesbed")).arg("scenes").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    for (name, _) in PREPARED {
        let state = PreparedState::find(name).unwrap();
        assert!(text.lines().any(|l| l.starts_with(name) && l.ends_with(&state.command)), "{name}: {text}");
    }
}
