//! Sweeps (stokesbed::sweep): grid expansion, ids, validation naming the point, finished
//! summaries and the map's aggregation. The jobs lines, the Slurm script and the files are the
//! CLI's (its unit tests in src/cli/sweep.rs; scripts/sweep_check.sh runs a sweep end to end).
use stokesbed::stats::regime::Regime;
use stokesbed::sweep::{self, Axis, Point, RunResult, SweepFile};
use stokesbed::Scene;

fn grid(args: &[&str]) -> Vec<Axis> {
    args.iter().map(|a| Axis::parse_grid(a).unwrap()).collect()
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

fn summary(t: f64, regime: Option<(&str, f64)>) -> String {
    let mut v = serde_json::json!({"t": t, "kinetic_energy": {"mean": 2.0}, "com_height": {"mean": 7.0}});
    if let Some((label, agreement)) = regime {
        v["regime"] = serde_json::json!({"label": label, "agreement": agreement, "evidence": {}});
    }
    v.to_string()
}

#[test]
fn a_point_is_finished_only_with_a_complete_summary_at_until() {
    assert!(!sweep::reached("{\"t\": 2.0, \"kinet", 2.0), "a partial summary");
    assert!(!sweep::reached(&summary(1.2, None), 2.0), "an interrupted run");
    assert!(sweep::reached(&summary(2.0000000001, None), 2.0));
    assert!(!sweep::reached(&summary(2.0, None), 4.0), "a longer sweep runs it again");
    assert!(!sweep::reached("{}", 2.0), "a summary without t");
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
            label: Some(Regime::Packed),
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
    assert_eq!((r.label, r.agreement, r.kinetic_energy), (None, None, 2.0));
    let unknown = summary(3.0, Some(("fizzing", 0.5)));
    assert!(sweep::run_result(&unknown, None).unwrap_err().contains("\"fizzing\""), "an unknown label is refused");
}

fn result(label: Option<Regime>, agreement: Option<f64>, ke: f64) -> RunResult {
    RunResult {
        label,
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
    let runs = [
        result(Some(Regime::Bubbling), Some(0.8), 1.0),
        result(Some(Regime::Bubbling), Some(1.0), 2.0),
        result(Some(Regime::Slugging), Some(0.9), 3.0),
    ];
    let m = sweep::aggregate(&params, &runs);
    assert_eq!(m.label, Some(Regime::Bubbling));
    assert!((m.agreement.unwrap() - 0.6).abs() < 1e-12, "(0.8 + 1.0 + 0) / 3");
    assert!((m.seed_agreement.unwrap() - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!((m.seeds, m.kinetic_energy), (3, Some(2.0)));
    assert_eq!(m.params["st"], serde_json::json!(10.0));
    assert_eq!(m.params["fidelity.stepper"], serde_json::json!("exponential"));
    // A tie goes to the larger summed agreement.
    let tie = sweep::aggregate(
        &params,
        &[result(Some(Regime::Packed), Some(0.7), 0.0), result(Some(Regime::Settling), Some(0.9), 0.0)],
    );
    assert_eq!(tie.label, Some(Regime::Settling));
    // An equal tie breaks by name: "packed" before "settling", "bubbling" before "unclassified".
    let even = [result(Some(Regime::Settling), Some(0.5), 0.0), result(Some(Regime::Packed), Some(0.5), 0.0)];
    assert_eq!(sweep::aggregate(&params, &even).label, Some(Regime::Packed));
    let even = [result(None, None, 0.0), result(Some(Regime::Bubbling), None, 0.0)];
    assert_eq!(sweep::aggregate(&params, &even).label, Some(Regime::Bubbling));
    // Without regimes: unclassified (no label from a finished seed), no agreement; without runs:
    // no label and no seeds.
    let none = sweep::aggregate(&params, &[result(None, None, 0.0)]);
    assert_eq!((none.label, none.agreement, none.seeds), (None, None, 1));
    let empty = sweep::aggregate(&params, &[]);
    assert_eq!((empty.label, empty.seeds, empty.kinetic_energy), (None, 0, None));
}

#[test]
fn map_aggregates_finished_points_only_and_writes_one_csv_row_per_grid_point() {
    let axes = grid(&["st=1,10"]);
    let points: Vec<Point> = sweep::expand(&axes, 2).unwrap();
    let file =
        SweepFile { scene: "sedimentation".into(), sets: vec![], axes: axes.clone(), seeds: 2, until: 2.0, points };
    // st=10, seed 2 has not finished.
    let finished = |p: &Point| -> Result<Option<RunResult>, String> {
        let done = !(p.params[0].1 == "10" && p.seed == 2);
        Ok(done.then(|| sweep::run_result(&summary(2.0, Some(("packed", 1.0))), None).unwrap()))
    };
    let map = sweep::map_points(&file, finished).unwrap();
    assert_eq!(map.iter().map(|m| m.seeds).collect::<Vec<_>>(), [2, 1]);
    assert!(map.iter().all(|m| m.label == Some(Regime::Packed)));
    let csv = sweep::map_csv(&axes, &map);
    assert_eq!(
        csv,
        "st,label,agreement,seeds,seed_agreement,kinetic_energy,com_height\n1,packed,1,2,1,2,7\n10,packed,1,1,1,2,7\n"
    );
    // An edited sweep.json whose id leaves DIR/points is refused, naming the id, before it is read.
    let mut edited = file.clone();
    edited.points[0].id = "../../outside".into();
    let err = sweep::map_points(&edited, |p| panic!("read {}", p.id)).unwrap_err();
    assert!(err.contains("\"../../outside\""), "{err}");
    // A point that cannot be read is named.
    let err = sweep::map_points(&file, |_| Err("summary.json: bad".to_string())).unwrap_err();
    assert!(err.starts_with("st=1,seed=1: "), "{err}");
}
