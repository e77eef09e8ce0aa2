//! A `stokesbed run` whose output cannot be written (a full disk, simulated by pointing a file
//! at /dev/full) stops at once with an error naming the file, the time and what was kept, and
//! keeps every file it could write; final.json resumes the stopped run.
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::Command;
use stokesbed::Scene;

fn run(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stokesbed")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stokesbed-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A file of `dir` that fails every write as a full disk does.
fn full(dir: &Path, file: &str) {
    symlink("/dev/full", dir.join(file)).unwrap();
}

#[test]
fn a_series_that_cannot_be_written_stops_the_run_and_keeps_a_resumable_state() {
    let dir = fresh_dir("series");
    full(&dir, "series.csv");
    let (ok, err) = run(&["run", "sedimentation", "--until", "20", "--out", dir.to_str().unwrap()]);
    assert!(!ok, "the run must fail");
    assert!(err.contains("series.csv: No space left on device"), "names the file and why: {err}");
    assert!(err.contains("stopped at t = ") && err.contains("final.json resumes it"), "{err}");
    // It stopped at the first flush of the series (after one step), not at t = 20.
    let state = Scene::from_json(&std::fs::read_to_string(dir.join("final.json")).unwrap()).unwrap();
    assert!(state.time > 0.0 && state.time < 1.0, "stopped early, at t = {}", state.time);
    assert!(Scene::from_json(&std::fs::read_to_string(dir.join("scene.json")).unwrap()).is_ok());
    assert!(dir.join("summary.json").exists(), "the other files are still written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_final_state_that_cannot_be_written_is_an_error_and_the_series_is_kept() {
    let dir = fresh_dir("final");
    full(&dir, "final.json");
    let (ok, err) = run(&["run", "sedimentation", "--until", "0.5", "--out", dir.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("final.json: No space left on device") && !err.contains("resumes it"), "{err}");
    let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "header and t = 0 … 0.5: the whole series is kept");
    assert!(dir.join("summary.json").exists() && dir.join("profile.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_output_directory_that_cannot_be_made_is_refused_before_the_run() {
    let (ok, err) = run(&["run", "sedimentation", "--until", "0.5", "--out", "/dev/null/run"]);
    assert!(!ok && err.contains("/dev/null/run"), "{err}");
}
