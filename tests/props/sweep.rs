//! The sweep's command-line grammar (`--grid`, `--log-grid`, `--set`, `--seeds`) and the files
//! `stokesbed map` reads back (summary.json, series.csv).
use super::bounded::bounded;
use super::config;
use super::mutate;
use proptest::prelude::*;
use stokesbed::parameters as par;
use stokesbed::sweep::{self, Axis};

/// Heap per byte of argument for the grids' strings (each value a `String` of 24 B plus its
/// bytes, in a doubling Vec), plus a constant.
const PEAK_PER_BYTE: usize = 64;
const PEAK_BASE: usize = 1 << 16;

fn key() -> impl Strategy<Value = String> {
    prop_oneof![Just("st".to_string()), Just("gas.u".to_string()), Just("seed".to_string()), "[a-z.\\[\\]0-9 ]{0,8}"]
}

/// `--grid` arguments: lists of values (numbers, repeats, empties), long lists, random text.
fn grid_arg() -> impl Strategy<Value = String> {
    let v = prop_oneof!["[0-9.e-]{0,5}", Just("1".to_string()), Just(" ".to_string())];
    prop_oneof![
        4 => (key(), prop::collection::vec(v, 0..10)).prop_map(|(k, v)| format!("{k}={}", v.join(","))),
        1 => (key(), 0..5000usize).prop_map(|(k, n)| format!("{k}={}", (0..n).map(|i| i.to_string()).collect::<Vec<_>>().join(","))),
        1 => ".{0,40}",
    ]
}

/// `--log-grid` arguments, with counts up to absurd.
fn log_grid_arg() -> impl Strategy<Value = String> {
    let num = prop_oneof![
        prop::sample::select(vec!["0", "-1", "1e-3", "1", "10", "1e308", "inf", "NaN", "x", ""]).prop_map(String::from),
        (1e-6..1e6f64).prop_map(|v| v.to_string()),
    ];
    let n = prop_oneof![
        (0..3000u64).prop_map(|n| n.to_string()),
        prop::sample::select(vec!["1e9", "4294967296", "18446744073709551615", "99999999999999999999", "-2", "2.5"])
            .prop_map(String::from),
    ];
    prop_oneof![
        4 => (key(), num.clone(), num, n).prop_map(|(k, lo, hi, n)| format!("{k}={lo}:{hi}:{n}")),
        1 => ".{0,40}",
    ]
}

fn check_axis(arg: &str, r: &Result<Axis, String>, flag: &str) {
    match r {
        Ok(a) => {
            assert!(!a.key.is_empty() && !a.values.is_empty() && a.values.len() <= par::MAX_GRID_VALUES, "{a:?}");
            assert!(a.values.iter().enumerate().all(|(i, v)| !v.is_empty() && !a.values[..i].contains(v)), "{a:?}");
        }
        Err(e) => assert!(e.starts_with(&format!("{flag} ")), "{arg:?}: {e}"),
    }
}

proptest! {
    #![proptest_config(config(1024))]

    #[test]
    fn grids(arg in grid_arg()) {
        let (len, a) = (arg.len(), arg.clone());
        let (r, peak) = bounded("parse_grid", move || Axis::parse_grid(&a));
        assert!(peak <= PEAK_PER_BYTE * len + PEAK_BASE, "peak heap {peak} B for {len} B");
        check_axis(&arg, &r, "--grid");
    }

    /// A `--log-grid` count is checked before its values are made.
    #[test]
    fn log_grids(arg in log_grid_arg()) {
        let a = arg.clone();
        let (r, peak) = bounded("parse_log_grid", move || Axis::parse_log_grid(&a));
        assert!(peak <= 64 * par::MAX_GRID_VALUES + PEAK_BASE, "peak heap {peak} B");
        check_axis(&arg, &r, "--log-grid");
        if let Ok(a) = &r {
            let n: usize = arg.rsplit(':').next().unwrap().trim().parse().unwrap();
            assert_eq!(a.values.len(), n);
        }
    }

    /// The runs are counted before they are listed: any `--seeds` and any grids.
    #[test]
    fn expansions(args in prop::collection::vec(grid_arg(), 0..4), seeds in prop_oneof![0..20u64, any::<u64>()]) {
        let axes: Vec<Axis> = args.iter().filter_map(|a| Axis::parse_grid(a).ok()).collect();
        let (r, _) = bounded("expand", move || sweep::expand(&axes, seeds));
        if let Ok(points) = r {
            assert!(points.len() as u64 <= par::MAX_SWEEP_RUNS as u64 && !points.is_empty());
        }
    }

    #[test]
    fn sets(args in prop::collection::vec(".{0,20}", 0..6)) {
        match sweep::parse_sets(&args) {
            Ok(pairs) => {
                for (s, (k, v)) in args.iter().zip(&pairs) {
                    let (a, b) = s.split_once('=').unwrap();
                    assert_eq!((k.as_str(), v.as_str()), (a.trim(), b.trim()));
                }
            }
            Err(e) => assert!(e.starts_with("--set ") && args.iter().any(|s| !s.contains('=')), "{e}"),
        }
    }

    /// A finished point's summary.json and series.csv, mutated: a result or an error, no panic.
    #[test]
    fn run_results(ops in mutate::ops(3), csv_ops in prop::collection::vec(mutate::op(), 0..3)) {
        let summary = mutate::apply(SUMMARY, &ops);
        let series = mutate::apply(SERIES, &csv_ops);
        let (r, _) = bounded("run_result", move || sweep::run_result(&summary, Some(&series)).map(|_| ()));
        if let Err(e) = r {
            assert!(e.starts_with("summary.json: "), "{e}");
        }
    }

    /// DIR/sweep.json as `stokesbed map` reads it, mutated.
    #[test]
    fn sweep_files(ops in mutate::ops(3)) {
        let text = mutate::apply(SWEEP, &ops);
        let _ = bounded("sweep.json", move || serde_json::from_str::<sweep::SweepFile>(&text).map(|_| ()));
    }
}

const SUMMARY: &str = r#"{"t": 200.0, "steps": 2000, "regime": {"label": "bubbling", "agreement": 0.75},
  "kinetic_energy": {"mean": 0.012, "std": 0.003}, "com_height": {"mean": 14.2, "std": 0.4},
  "gas_drag": {"late_mean": 0.97}}"#;
const SERIES: &str = "t,kinetic_energy,com_height,regime\n0,0,10,\n50,0.01,12,bubbling\n100,0.02,14,bubbling\n\
  150,0.015,14.5,bubbling\n200,0.012,14.2,bubbling\n";
const SWEEP: &str = r#"{"scene": "bubbling", "sets": [["dt", "0.05"]],
  "axes": [{"key": "gas.u", "values": ["0.1", "0.3"]}], "seeds": 1, "until": 100.0,
  "points": [{"id": "gas.u=0.1,seed=1", "params": [["gas.u", "0.1"]], "seed": 1},
             {"id": "gas.u=0.3,seed=1", "params": [["gas.u", "0.3"]], "seed": 1}]}"#;

/// The biggest sweep accepted and the first refused, by `--seeds`.
#[test]
fn sweep_size_limit() {
    let axis = Axis::parse_grid("st=1,2").unwrap();
    let half = par::MAX_SWEEP_RUNS as u64 / 2;
    assert_eq!(sweep::expand(std::slice::from_ref(&axis), half).map(|p| p.len()), Ok(par::MAX_SWEEP_RUNS));
    let err = sweep::expand(&[axis], half + 1).unwrap_err();
    assert!(err.contains(&par::MAX_SWEEP_RUNS.to_string()), "{err}");
}
