//! Parameter sweeps and regime maps: grid expansion, point ids, sweep.json, "finished" read from a
//! summary, and the aggregation of finished points into a map. No files and no scheduler here:
//! the CLI (`stokesbed sweep`, `stokesbed map`) reads and writes the directories and prints the
//! run commands for GNU parallel or a Slurm array; the page runs each point in a worker of its own
//! through [`point::PointRun`].
pub mod point;
pub mod regime_run;
use crate::parameters::{fmt, MAX_GRID_VALUES, MAX_SWEEP_RUNS};
use crate::stats::regime::Regime;
use crate::Scene;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// One swept key and its values, as `--set` takes them (strings, applied by `Scene::apply_set`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub key: String,
    pub values: Vec<String>,
}

impl Axis {
    /// `--grid KEY=V1,V2,…`.
    pub fn parse_grid(arg: &str) -> Result<Axis, String> {
        let (key, values) = arg.split_once('=').ok_or_else(|| format!("--grid {arg:?}: expected KEY=V1,V2,…"))?;
        let n = values.split(',').count();
        if n > MAX_GRID_VALUES {
            return Err(format!("--grid {arg:?}: {n} values; at most {MAX_GRID_VALUES} per axis"));
        }
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(String::is_empty) {
            return Err(format!("--grid {arg:?}: an empty value"));
        }
        Axis::new(key.trim(), values).map_err(|e| format!("--grid {arg:?}: {e}"))
    }

    /// `--log-grid KEY=LO:HI:N`: N values spaced evenly in log from LO to HI (both included),
    /// each written to 4 significant digits (`parameters::fmt`), the string the runs get.
    pub fn parse_log_grid(arg: &str) -> Result<Axis, String> {
        let bad = || format!("--log-grid {arg:?}: expected KEY=LO:HI:N with 0 < LO < HI and N ≥ 2");
        let (key, spec) = arg.split_once('=').ok_or_else(bad)?;
        let parts: Vec<&str> = spec.split(':').collect();
        let [lo, hi, n] = parts[..] else { return Err(bad()) };
        let (lo, hi): (f64, f64) = (lo.trim().parse().map_err(|_| bad())?, hi.trim().parse().map_err(|_| bad())?);
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if !(lo > 0.0 && hi > lo && hi.is_finite() && n >= 2) {
            return Err(bad());
        }
        if n > MAX_GRID_VALUES {
            return Err(format!("--log-grid {arg:?}: {n} values; at most {MAX_GRID_VALUES} per axis"));
        }
        let values = (0..n).map(|i| fmt(lo * (hi / lo).powf(i as f64 / (n - 1) as f64))).collect();
        Axis::new(key.trim(), values).map_err(|e| format!("--log-grid {arg:?}: {e}"))
    }

    fn new(key: &str, values: Vec<String>) -> Result<Axis, String> {
        if key.is_empty() {
            return Err("an empty key".into());
        }
        if key == "seed" {
            return Err("seeds are swept with --seeds".into());
        }
        for (i, v) in values.iter().enumerate() {
            if values[..i].contains(v) {
                return Err(format!("{v} appears twice"));
            }
        }
        Ok(Axis { key: key.to_string(), values })
    }
}

/// One run of a sweep: a grid point and a seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The directory name under DIR/points/: `st=10,gas.u=0.3,seed=2`, sanitised.
    pub id: String,
    /// The grid point's `(key, value)`s, in axis order.
    pub params: Vec<(String, String)>,
    pub seed: u64,
}

impl Point {
    /// The grid point without the seed (`st=10,gas.u=0.3`): the seeds of one point share it.
    pub fn key(&self) -> String {
        self.params.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(",")
    }
}

/// A directory name from a grid point: `key=value` joined by commas, then `seed=S`; every
/// character but ASCII letters, digits and `._=,+-` becomes `_`.
pub fn point_id(params: &[(String, String)], seed: u64) -> String {
    let mut text: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
    text.push(format!("seed={seed}"));
    text.join(",").chars().map(|c| if c.is_ascii_alphanumeric() || "._=,+-".contains(c) { c } else { '_' }).collect()
}

/// Every grid point × seed (the last axis varies fastest, the seed fastest of all), seeds
/// 1 … `seeds`. Refuses two points with the same id (values that differ only in sanitised
/// characters) and, before listing any, more than [`MAX_SWEEP_RUNS`] runs.
pub fn expand(axes: &[Axis], seeds: u64) -> Result<Vec<Point>, String> {
    if seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.key == a.key) {
            return Err(format!("{} is swept twice", a.key));
        }
    }
    let runs = axes.iter().try_fold(seeds, |n, a| n.checked_mul(a.values.len() as u64));
    if runs.is_none_or(|n| n > MAX_SWEEP_RUNS as u64) {
        let grid: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
        return Err(format!(
            "{} grid points × {seeds} seeds: at most {MAX_SWEEP_RUNS} runs per sweep",
            if grid.is_empty() { "1".to_string() } else { grid.join(" × ") }
        ));
    }
    let mut grid: Vec<Vec<(String, String)>> = vec![vec![]];
    for axis in axes {
        grid = grid
            .into_iter()
            .flat_map(|p| {
                axis.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push((axis.key.clone(), v.clone()));
                    q
                })
            })
            .collect();
    }
    let mut points: Vec<Point> = Vec::new();
    let mut ids = BTreeSet::new();
    for params in grid {
        for seed in 1..=seeds {
            let id = point_id(&params, seed);
            if !ids.insert(id.clone()) {
                return Err(format!("two points share the directory name {id}"));
            }
            points.push(Point { id, params: params.clone(), seed });
        }
    }
    Ok(points)
}

/// One `--set key=value` as a pair (the CLI's value parser).
pub fn parse_set(set: &str) -> Result<(String, String), String> {
    let (k, v) = set.split_once('=').ok_or_else(|| format!("--set {set:?}: expected key=value"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}

/// `--set key=value` strings as pairs.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>, String> {
    sets.iter().map(|s| parse_set(s)).collect()
}

/// Every point's scene (the base `--set`s, then the point's, its seed), validated as
/// `stokesbed run` would; the first failure names the point.
pub fn validate(scene: &Scene, sets: &[(String, String)], points: &[Point]) -> Result<(), String> {
    for p in points {
        let mut all = sets.to_vec();
        all.extend(p.params.iter().cloned());
        let mut s = scene.clone();
        s.seed = p.seed;
        s.with_sets(&all).map_err(|e| format!("point {}: {e}", p.id))?;
    }
    Ok(())
}

/// Whether a run's summary.json (written after the series and the final state) is complete and
/// its time reached `until` (an interrupted run writes one with an earlier t): the point is done.
pub fn reached(summary: &str, until: f64) -> bool {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(summary) else { return false };
    let t = v.get("t").and_then(serde_json::Value::as_f64).unwrap_or(f64::NEG_INFINITY);
    t >= until - 1e-6 * until.abs().max(1.0)
}

/// DIR/sweep.json.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepFile {
    /// The scene argument of the runs: a preset name or an absolute path.
    pub scene: String,
    /// The `--set`s every point shares.
    pub sets: Vec<(String, String)>,
    pub axes: Vec<Axis>,
    pub seeds: u64,
    pub until: f64,
    pub points: Vec<Point>,
}

/// What one finished run contributes to the map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// `summary.json`'s `regime.label`; `None` when the run closed no window (unclassified).
    pub label: Option<Regime>,
    pub agreement: Option<f64>,
    pub kinetic_energy: f64,
    pub com_height: f64,
    /// Late-time mean of the gas drag over the bed's weight (`Simulation::gas_drag`); `None` in
    /// summaries written before it was measured.
    #[serde(default)]
    pub gas_drag: Option<f64>,
    /// Late-time pressure drop of the moving bed over its weight (summary.json
    /// `pressure_drop.late_mean`, docs/MODEL.md §Fluidization curve); `None` in older summaries.
    #[serde(default)]
    pub pressure_drop: Option<f64>,
    /// Late-time mean of the contact force over weight (`pressure_drop.contact`): negative where
    /// the distributor's periodic image holds the bed from above.
    #[serde(default)]
    pub contact: Option<f64>,
}

/// The label and late-time means of one run from its summary.json and series.csv (the second
/// half of the series; the summary's means when there is no series).
pub fn run_result(summary: &str, series: Option<&str>) -> Result<RunResult, String> {
    let v: serde_json::Value = serde_json::from_str(summary).map_err(|e| format!("summary.json: {e}"))?;
    let regime = v.get("regime");
    let label = match regime.and_then(|r| r.get("label")).and_then(|l| l.as_str()) {
        Some(name) => Some(Regime::parse(name).map_err(|e| format!("summary.json: {e}"))?),
        None => None,
    };
    let agreement = regime.and_then(|r| r.get("agreement")).and_then(serde_json::Value::as_f64);
    let field = |k: &str, m: &str| v.get(k).and_then(|x| x.get(m)).and_then(serde_json::Value::as_f64);
    let (mut ke, mut com) =
        (field("kinetic_energy", "mean").unwrap_or(f64::NAN), field("com_height", "mean").unwrap_or(f64::NAN));
    if let Some(late) = series.and_then(late_means) {
        (ke, com) = late;
    }
    let gas_drag = field("gas_drag", "late_mean");
    let (pressure_drop, contact) = (field("pressure_drop", "late_mean"), field("pressure_drop", "contact"));
    Ok(RunResult { label, agreement, kinetic_energy: ke, com_height: com, gas_drag, pressure_drop, contact })
}

/// Means of `kinetic_energy` and `com_height` over the rows of series.csv in the second half
/// of its time span; `None` without those columns or rows.
pub fn late_means(csv: &str) -> Option<(f64, f64)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next()?.split(',').map(str::trim).collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (it, ike, icom) = (col("t")?, col("kinetic_energy")?, col("com_height")?);
    let rows: Vec<(f64, f64, f64)> = lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |i: usize| f.get(i).and_then(|x| x.trim().parse::<f64>().ok());
            Some((num(it)?, num(ike)?, num(icom)?))
        })
        .collect();
    let (t0, t1) = (rows.first()?.0, rows.last()?.0);
    let late: Vec<_> = rows.iter().filter(|r| r.0 >= 0.5 * (t0 + t1)).collect();
    let n = late.len() as f64;
    Some((late.iter().map(|r| r.1).sum::<f64>() / n, late.iter().map(|r| r.2).sum::<f64>() / n))
}

/// One grid point of map.json, over its finished seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapPoint {
    /// KEY: value (a number when the value is one).
    pub params: BTreeMap<String, serde_json::Value>,
    /// The majority label over the seeds (ties: the larger summed agreement, then by name);
    /// `None` when no seed has finished or the majority closed no window (unclassified).
    pub label: Option<Regime>,
    /// Mean over the seeds of each seed's agreement when its label is the majority's, 0
    /// otherwise; `None` when no seed carries an agreement.
    pub agreement: Option<f64>,
    /// Finished seeds.
    pub seeds: usize,
    /// Fraction of the finished seeds with the majority label.
    pub seed_agreement: Option<f64>,
    /// Late-time means (second half of each run), averaged over the seeds.
    pub kinetic_energy: Option<f64>,
    pub com_height: Option<f64>,
    /// Late-time gas drag over weight, averaged over the seeds that measured it (absent from
    /// maps made before it was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gas_drag: Option<f64>,
    /// Late-time pressure drop of the moving bed over its weight, averaged over the seeds that
    /// measured it (absent from maps made before it was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_drop: Option<f64>,
    /// Late-time contact force over weight, averaged likewise (negative: held from above).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<f64>,
}

/// A value as JSON: a number when it parses as one, else the string.
pub fn json_value(v: &str) -> serde_json::Value {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() => serde_json::json!(x),
        _ => serde_json::Value::String(v.to_string()),
    }
}

/// Aggregates the finished seeds of one grid point.
pub fn aggregate(params: &[(String, String)], runs: &[RunResult]) -> MapPoint {
    // By name, so that ties between labels break alphabetically ("unclassified" for none).
    let mut tally: BTreeMap<&str, (Option<Regime>, usize, f64)> = BTreeMap::new();
    for r in runs {
        let e = tally.entry(r.label.map_or("unclassified", Regime::name)).or_insert((r.label, 0, 0.0));
        e.1 += 1;
        e.2 += r.agreement.unwrap_or(0.0);
    }
    let majority = tally
        .iter()
        .max_by(|a, b| a.1 .1.cmp(&b.1 .1).then(a.1 .2.total_cmp(&b.1 .2)).then(b.0.cmp(a.0)))
        .map(|(_, e)| e.0);
    let label = majority.flatten();
    let n = runs.len() as f64;
    let mean = |f: fn(&RunResult) -> f64| {
        let v: Vec<f64> = runs.iter().map(f).filter(|x| x.is_finite()).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let agreement = (runs.iter().any(|r| r.agreement.is_some())).then(|| {
        runs.iter().filter(|r| Some(r.label) == majority).map(|r| r.agreement.unwrap_or(0.0)).sum::<f64>() / n
    });
    let same = runs.iter().filter(|r| Some(r.label) == majority).count() as f64;
    MapPoint {
        params: params.iter().map(|(k, v)| (k.clone(), json_value(v))).collect(),
        label,
        agreement,
        seeds: runs.len(),
        seed_agreement: (!runs.is_empty()).then(|| same / n),
        kinetic_energy: mean(|r| r.kinetic_energy),
        com_height: mean(|r| r.com_height),
        gas_drag: mean(|r| r.gas_drag.unwrap_or(f64::NAN)),
        pressure_drop: mean(|r| r.pressure_drop.unwrap_or(f64::NAN)),
        contact: mean(|r| r.contact.unwrap_or(f64::NAN)),
    }
}

/// Aggregates the finished runs of a sweep per grid point (in grid order): `finished` gives a
/// point's [`RunResult`], `None` while it has not finished (the CLI reads DIR/points/ID).
/// Refuses a point whose id is not [`point_id`] of its params and seed, before asking for it.
pub fn map_points(
    sweep: &SweepFile,
    mut finished: impl FnMut(&Point) -> Result<Option<RunResult>, String>,
) -> Result<Vec<MapPoint>, String> {
    // (grid point key, its params, its finished runs), in grid order.
    type Group = (String, Vec<(String, String)>, Vec<RunResult>);
    let mut order: Vec<Group> = Vec::new();
    for p in &sweep.points {
        // A hand-edited id ("../x") would read outside DIR/points: it must be the one expand gives.
        if p.id != point_id(&p.params, p.seed) {
            return Err(format!("sweep.json: point {:?} is not the directory name of its params and seed", p.id));
        }
        let key = p.key();
        let i = match order.iter().position(|o| o.0 == key) {
            Some(i) => i,
            None => {
                order.push((key, p.params.clone(), vec![]));
                order.len() - 1
            }
        };
        if let Some(run) = finished(p).map_err(|e| format!("{}: {e}", p.id))? {
            order[i].2.push(run);
        }
    }
    Ok(order.iter().map(|(_, params, runs)| aggregate(params, runs)).collect())
}

/// map.csv: one row per grid point: the axis keys, label, agreement, seeds, seed agreement and
/// the late-time means (empty cells for missing values).
pub fn map_csv(axes: &[Axis], points: &[MapPoint]) -> String {
    let opt = |x: Option<f64>| x.map(|v| format!("{v}")).unwrap_or_default();
    let mut out: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
    out.extend(["label", "agreement", "seeds", "seed_agreement", "kinetic_energy", "com_height"].map(String::from));
    let mut text = out.join(",") + "\n";
    for p in points {
        let mut row: Vec<String> =
            axes.iter().map(|a| p.params.get(&a.key).map(csv_cell).unwrap_or_default()).collect();
        row.push(p.label.map(Regime::name).unwrap_or_default().to_string());
        row.extend([opt(p.agreement), p.seeds.to_string(), opt(p.seed_agreement)]);
        row.extend([opt(p.kinetic_energy), opt(p.com_height)]);
        text += &(row.join(",") + "\n");
    }
    text
}

/// A parameter value in a CSV cell: numbers as Rust prints them (`1`, `0.3`), strings with
/// their commas replaced by `;`.
fn csv_cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => n.as_f64().map(|x| format!("{x}")).unwrap_or_default(),
        serde_json::Value::String(s) => s.replace(',', ";"),
        other => other.to_string().replace(',', ";"),
    }
}
