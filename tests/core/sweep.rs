//! Sweeps (stokesbed::sweep; natively: files): grid expansion, ids, validation naming the
//! point, the jobs lines, the Slurm script, finished points and the map's aggregation.
use std::path::{Path, PathBuf};
use stokesbed::sweep::{self, Axis, Point, RunResult, SweepFile};
use stokesbed::Scene;

fn grid(args: &[&str]) -> Vec<Axis> {
    args.iter().map(|a| Axis::parse_grid(a).unwrap()).collect()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stokesbed-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn grid_expands_to_every_point_times_seed_in_axis_order() {
    let points = sweep::expand(&grid(&["st=1,10", "gas.u=0,0.3"]), 2).unwrap();
    let ids: Vec<&str> = points.iter().map(|p| p.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "st=1,gas.u=0,seed=1",
            "st=1,gas.u=0,seed=2",
            "st=1,gas.u=0.3,seed=1",
            "st=1,gas.u=0.3,seed=2",
            "st=10,gas.u=0,seed=1",
            "st=10,gas.u=0,seed=2",
            "st=10,gas.u=0.3,seed=1",
            "st=10,gas.u=0.3,seed=2",
        ]
    );
    assert_eq!(points[5].params, [("st".to_string(), "10".to_string()), ("gas.u".to_string(), "0".to_string())]);
    assert_eq!(points[5].seed, 2);
    assert_eq!(points[5].key(), "st=10,gas.u=0");
}

#[test]
fn log_grid_spans_both_ends_at_four_digits() {
    let a = Axis::parse_log_grid("st=0.1:1000:5").unwrap();
    assert_eq!(a.key, "st");
    assert_eq!(a.values, ["0.1", "1", "10", "100", "1000"]);
    assert_eq!(Axis::parse_log_grid("st=1:10:3").unwrap().values, ["1", "3.162", "10"]);
    for bad in ["st=0:10:3", "st=10:1:3", "st=1:10:1", "st=1:10", "st"] {
        assert!(Axis::parse_log_grid(bad).is_err(), "{bad}");
    }
}

#[test]
fn grids_refuse_duplicates_empty_values_seed_and_zero_seeds() {
    assert!(Axis::parse_grid("st=1,1").unwrap_err().contains("twice"));
    assert!(Axis::parse_grid("st=1,,2").is_err());
    assert!(Axis::parse_grid("st").is_err());
    assert!(Axis::parse_grid("seed=1,2").unwrap_err().contains("--seeds"));
    assert!(sweep::expand(&grid(&["st=1", "st=2"]), 1).unwrap_err().contains("twice"));
    assert!(sweep::expand(&grid(&["st=1"]), 0).is_err());
    // Values that sanitise to the same directory name are refused, not merged.
    assert!(sweep::expand(&grid(&["cohesion=a b,a/b"]), 1).unwrap_err().contains("directory"));
}

#[test]
fn ids_are_readable_and_safe_directory_names() {
    let params =
        [("fidelity.stepper".to_string(), "exponential".to_string()), ("cell[2]".to_string(), "100".to_string())];
    assert_eq!(sweep::point_id(&params, 3), "fidelity.stepper=exponential,cell_2_=100,seed=3");
    let odd = [("gas".to_string(), r#"{"kind": "uniform/x"}"#.to_string())];
    let id = sweep::point_id(&odd, 1);
    assert!(!id.contains('/') && !id.contains(' ') && !id.contains('"'), "{id}");
}

#[test]
fn validation_refuses_the_sweep_naming_the_failing_point() {
    let scene = Scene::preset("sedimentation").unwrap();
    let sets = sweep::parse_sets(&["mobile.random.count=20".to_string()]).unwrap();
    let good = sweep::expand(&grid(&["st=1,10"]), 2).unwrap();
    sweep::validate(&scene, &sets, &good).unwrap();
    let bad = sweep::expand(&grid(&["st=1,1e300"]), 1).unwrap();
    let err = sweep::validate(&scene, &sets, &bad).unwrap_err();
    assert!(err.starts_with("point st=1e300,seed=1: "), "{err}");
    assert!(err.contains("st"), "{err}");
}

#[test]
fn jobs_lines_are_self_contained_quoted_run_commands() {
    let p = &sweep::expand(&grid(&["st=10", "gas.u=0.3"]), 2).unwrap()[1];
    let sets = sweep::parse_sets(&["mobile.random.count=20".to_string()]).unwrap();
    let args = sweep::run_args("sedimentation", &sets, p, 2.0, Path::new("/abs/sw"));
    let line = sweep::command_line("/opt/bin/stokesbed", &args);
    assert_eq!(
        line,
        "/opt/bin/stokesbed run sedimentation --set mobile.random.count=20 --set st=10 --set gas.u=0.3 \
         --seed 2 --until 2 --out /abs/sw/points/st=10,gas.u=0.3,seed=2"
    );
    assert_eq!(sweep::shell_quote(r#"{"kind": "none"}"#), r#"'{"kind": "none"}'"#);
    assert_eq!(sweep::shell_quote("it's"), r"'it'\''s'");
    assert_eq!(sweep::shell_quote(""), "''");
}

#[test]
fn slurm_script_is_an_array_over_the_lines_of_jobs_txt() {
    let s = sweep::slurm_script(Path::new("/abs/sw"), 4);
    assert!(s.starts_with("#!/bin/bash\n"), "{s}");
    assert!(s.contains("\n#SBATCH --array=0-3\n"), "{s}");
    assert!(s.contains("#SBATCH --output=/abs/sw/slurm/%A_%a.out"), "{s}");
    assert!(s.contains(r#"line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" /abs/sw/jobs.txt)"#), "{s}");
    assert!(s.trim_end().ends_with(r#"eval "$line""#), "{s}");
    // #SBATCH lines come before the first command, or Slurm ignores them.
    let first_command = s.lines().position(|l| !l.starts_with('#')).unwrap();
    assert!(s.lines().skip(first_command).all(|l| !l.starts_with("#SBATCH")));
}

fn summary(t: f64, regime: Option<(&str, f64)>) -> String {
    let mut v = serde_json::json!({"t": t, "kinetic_energy": {"mean": 2.0}, "com_height": {"mean": 7.0}});
    if let Some((label, agreement)) = regime {
        v["regime"] = serde_json::json!({"label": label, "agreement": agreement, "evidence": {}});
    }
    v.to_string()
}

#[test]
fn a_point_is_finished_only_with_a_complete_summary_at_until() {
    let dir = temp_dir("finished");
    assert!(!sweep::is_finished(&dir, 2.0), "no summary");
    std::fs::write(dir.join("summary.json"), "{\"t\": 2.0, \"kinet").unwrap();
    assert!(!sweep::is_finished(&dir, 2.0), "a partial summary");
    std::fs::write(dir.join("summary.json"), summary(1.2, None)).unwrap();
    assert!(!sweep::is_finished(&dir, 2.0), "an interrupted run");
    std::fs::write(dir.join("summary.json"), summary(2.0000000001, None)).unwrap();
    assert!(sweep::is_finished(&dir, 2.0));
    assert!(!sweep::is_finished(&dir, 4.0), "a longer sweep runs it again");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn late_means_average_the_second_half_of_the_series() {
    let csv = "t,kinetic_energy,com_height,regime\n0,10,1,settling\n1,10,1,settling\n2,1,5,packed\n3,3,7,packed\n";
    assert_eq!(sweep::late_means(csv), Some((2.0, 6.0)));
    assert_eq!(sweep::late_means("t,x\n0,1\n"), None);
    let r = sweep::run_result(&summary(3.0, Some(("packed", 0.75))), Some(csv)).unwrap();
    assert_eq!(
        r,
        RunResult {
            label: "packed".into(),
            agreement: Some(0.75),
            kinetic_energy: 2.0,
            com_height: 6.0,
            gas_drag: None,
            pressure_drop: None,
            contact: None
        }
    );
    let with_drag = summary(3.0, None).replacen('{', "{\"gas_drag\": {\"late_mean\": 0.75, \"samples\": 2}, ", 1);
    assert_eq!(sweep::run_result(&with_drag, None).unwrap().gas_drag, Some(0.75));
    let r = sweep::run_result(&summary(3.0, None), None).unwrap();
    assert_eq!((r.label.as_str(), r.agreement, r.kinetic_energy), ("unclassified", None, 2.0));
}

fn result(label: &str, agreement: Option<f64>, ke: f64) -> RunResult {
    RunResult {
        label: label.into(),
        agreement,
        kinetic_energy: ke,
        com_height: 1.0,
        gas_drag: None,
        pressure_drop: None,
        contact: None,
    }
}

#[test]
fn aggregation_takes_the_majority_label_and_the_mean_agreement() {
    let params = [("st".to_string(), "10".to_string()), ("fidelity.stepper".to_string(), "exponential".to_string())];
    let runs =
        [result("bubbling", Some(0.8), 1.0), result("bubbling", Some(1.0), 2.0), result("slugging", Some(0.9), 3.0)];
    let m = sweep::aggregate(&params, &runs);
    assert_eq!(m.label.as_deref(), Some("bubbling"));
    assert!((m.agreement.unwrap() - 0.6).abs() < 1e-12, "(0.8 + 1.0 + 0) / 3");
    assert!((m.seed_agreement.unwrap() - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!((m.seeds, m.kinetic_energy), (3, Some(2.0)));
    assert_eq!(m.params["st"], serde_json::json!(10.0));
    assert_eq!(m.params["fidelity.stepper"], serde_json::json!("exponential"));
    // A tie goes to the larger summed agreement.
    let tie = sweep::aggregate(&params, &[result("packed", Some(0.7), 0.0), result("settling", Some(0.9), 0.0)]);
    assert_eq!(tie.label.as_deref(), Some("settling"));
    // Without regimes: unclassified, no agreement; without runs: no label.
    let none = sweep::aggregate(&params, &[result("unclassified", None, 0.0)]);
    assert_eq!((none.label.as_deref(), none.agreement), (Some("unclassified"), None));
    let empty = sweep::aggregate(&params, &[]);
    assert_eq!((empty.label, empty.seeds, empty.kinetic_energy), (None, 0, None));
}

#[test]
fn map_reads_finished_points_only_and_writes_one_csv_row_per_grid_point() {
    let dir = temp_dir("map");
    let axes = grid(&["st=1,10"]);
    let points: Vec<Point> = sweep::expand(&axes, 2).unwrap();
    let file =
        SweepFile { scene: "sedimentation".into(), sets: vec![], axes: axes.clone(), seeds: 2, until: 2.0, points };
    for (i, p) in file.points.iter().enumerate() {
        let d = dir.join("points").join(&p.id);
        std::fs::create_dir_all(&d).unwrap();
        // st=10, seed 2 was interrupted.
        let t = if i == 3 { 1.0 } else { 2.0 };
        std::fs::write(d.join("summary.json"), summary(t, Some(("packed", 1.0)))).unwrap();
    }
    let map = sweep::map_points(&dir, &file).unwrap();
    assert_eq!(map.iter().map(|m| m.seeds).collect::<Vec<_>>(), [2, 1]);
    assert!(map.iter().all(|m| m.label.as_deref() == Some("packed")));
    let csv = sweep::map_csv(&axes, &map);
    assert_eq!(
        csv,
        "st,label,agreement,seeds,seed_agreement,kinetic_energy,com_height\n1,packed,1,2,1,2,7\n10,packed,1,1,1,2,7\n"
    );
    // An edited sweep.json whose id leaves DIR/points is refused, naming the id.
    let mut edited = file.clone();
    edited.points[0].id = "../../outside".into();
    let err = sweep::map_points(&dir, &edited).unwrap_err();
    assert!(err.contains("\"../../outside\""), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
