//! `stokesbed study`: the speed/accuracy table of docs/ACCURACY.md as markdown, JSON and
//! CSV, and the Pareto plot (error against native cost). The measuring is in `stokesbed::study`.
use super::plots::{self, Point};
use std::path::{Path, PathBuf};
use stokesbed::study::{self, Report, StudyConfig};

/// `stokesbed study`'s arguments.
#[derive(clap::Args)]
pub struct StudyArgs {
    /// A fast pass: fewer configurations, seeds and shorter runs.
    #[arg(long)]
    pub quick: bool,
    /// Only the cost of every setting: STEPS timed steps of the bubbling preset each, as the
    /// page's "Measure cost here" does in wasm; prints a table, writes nothing.
    #[arg(long)]
    pub cost: bool,
    /// Only redraw OUT/pareto.png from OUT/study.json: no runs.
    #[arg(long, conflicts_with_all = ["cost", "quick", "scenes"])]
    pub replot: bool,
    /// Presets of the long-run statistics (comma-separated; default sedimentation,bubbling).
    #[arg(long, value_delimiter = ',')]
    pub scenes: Vec<String>,
    /// Timed steps per setting with --cost.
    #[arg(long, default_value_t = stokesbed::study::COST_STEPS)]
    pub steps: usize,
    /// Output directory.
    #[arg(long, default_value = "runs/study")]
    pub out: PathBuf,
}

/// CPU model and core count (Linux), for the record.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores available, single-threaded, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    std::fs::write(dir.join(name), text).map_err(|e| format!("{}: {e}", dir.join(name).display()))
}

/// `stokesbed study`: `--cost` the cost table, else the whole study.
pub fn study(args: StudyArgs) -> Result<(), String> {
    if args.cost {
        return cost(args.steps);
    }
    if args.replot {
        let path = args.out.join("study.json");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let file: study::StudyFile =
            serde_json::from_str(&text).map_err(|e| format!("{}: not a study: {e}", path.display()))?;
        pareto(&args.out, &file.report)?;
        eprintln!("wrote {}", args.out.join("pareto.png").display());
        return Ok(());
    }
    run_study(args).map(|dir| eprintln!("wrote {}", dir.display()))
}

/// Runs the study and writes study.md, study.json, study.csv and pareto.png to `out`.
fn run_study(opts: StudyArgs) -> Result<PathBuf, String> {
    let mut config = if opts.quick { StudyConfig::quick() } else { StudyConfig::full() };
    if !opts.scenes.is_empty() {
        for name in &opts.scenes {
            stokesbed::Scene::preset(name).map_err(|e| format!("--scenes: {e}"))?;
        }
        config.scenes = opts.scenes.clone();
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    let settings = study::settings();
    let report: Report =
        study::run(&config, &settings, &now_ms, &mut |line| eprintln!("[{:7.1} s] {line}", now_ms() / 1e3))
            .map_err(|e| e.to_string())?;
    let machine = machine();
    let mut md = format!(
        "Measured by `stokesbed study{}` in {:.0} s on {machine}.\n\n",
        if opts.quick { " --quick" } else { "" },
        now_ms() / 1e3
    );
    md += &report.to_markdown();
    write(&opts.out, "study.md", &md)?;
    let file = study::StudyFile { machine: machine.clone(), report: report.clone() };
    write(&opts.out, "study.json", &serde_json::to_string_pretty(&file).map_err(|e| e.to_string())?)?;
    write(&opts.out, "study.csv", &report.to_csv())?;
    pareto(&opts.out, &report)?;
    out!("{md}");
    Ok(opts.out)
}

/// The Pareto plot: trajectory error against native cost per unit of simulated time.
fn pareto(out: &Path, report: &Report) -> Result<(), String> {
    let points: Vec<Point> = report
        .rows
        .iter()
        .filter_map(|r| {
            r.trajectory.map(|e| Point {
                label: r.setting.label.clone(),
                x: r.ms_per_time,
                y: e.max(1e-6),
                front: r.pareto,
            })
        })
        .collect();
    plots::scatter(
        &out.join("pareto.png"),
        &format!("trajectory error (t ≤ {}) against cost", report.config.trajectory_time),
        "native ms per unit of simulated time (a/u_t)",
        "RMS centre deviation from the reference (radii)",
        &points,
    )
}

/// `stokesbed study --cost`: the cost of every setting, natively, as the page measures it in wasm.
pub fn cost(steps: usize) -> Result<(), String> {
    let scene = stokesbed::Scene::preset(study::COST_SCENE).map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    outln!("{}", study::Cost::HEADER);
    study::cost(&scene, &study::settings(), study::COST_WARMUP, steps, &now_ms, &mut |c| outln!("{}", c.line()));
    outln!(
        "{} preset, {} warm-up + {steps} timed steps per setting; {}",
        study::COST_SCENE,
        study::COST_WARMUP,
        machine()
    );
    Ok(())
}
