//! The `stokesbed` command line: scripted runs, reference checks and benchmarks.
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use stokesbed::Scene;

/// `println!` that ends the process quietly when stdout is closed (`stokesbed scenes | head`)
/// instead of panicking on the broken pipe.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if writeln!(std::io::stdout(), $($t)*).is_err() {
            std::process::exit(0);
        }
    }};
}

/// `print!` with the same broken-pipe handling as [`outln!`].
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if write!(std::io::stdout(), $($t)*).is_err() {
            std::process::exit(0);
        }
    }};
}

#[path = "cli/mod.rs"]
mod cli;

#[derive(Parser)]
#[command(name = "stokesbed", version, about = "Stokesian dynamics of fine-powder suspensions")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the preset scenes (from assets/scenes/).
    Scenes,
    /// List the scene parameters --set takes: key, range, default, unit, live or restart.
    Params {
        /// Print the table as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print a scene as JSON: a preset name or a scene file.
    Show {
        /// Preset name or path to a scene JSON file.
        scene: String,
    },
    /// Run a scene; stream DIR/series.csv (t, kinetic_energy, com_height, std_ux, std_uz, std_speed,
    /// running means, probe volume fraction, slug height, porosity, bubbles) and write the profile,
    /// histograms, spectrum, G(r), bubbles, summary.json, final.json (resumable) and PNG plots.
    /// Ctrl-C stops and keeps everything written so far.
    Run {
        /// Preset name (see `scenes`), a scene JSON file, or - for stdin.
        scene: String,
        /// Change one scene field, a dotted path: --set st=1 --set gas.u=0.3 --set cell[2]=100
        /// --set fidelity.stepper=exponential. All are applied, then the scene is validated once.
        /// `stokesbed params` lists the keys with their ranges, defaults and units.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Simulated time to run to (in a/u_t); a resumed state (final.json) starts at its time.
        #[arg(long, default_value_t = 100.0)]
        until: f64,
        /// Seed of the initial placement (overrides the scene's).
        #[arg(long)]
        seed: Option<u64>,
        /// Output directory [default: runs/<scene name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// A parameter sweep: DIR/points/<id>/ per grid point × seed, DIR/sweep.json and DIR/jobs.txt
    /// (one `stokesbed run …` per unfinished point; finished points are skipped). --jobs prints
    /// the lines for GNU parallel, --slurm writes DIR/sweep.slurm, --run -j N runs them here.
    Sweep {
        /// Preset name, a scene JSON file, or - for stdin.
        scene: String,
        /// A swept key and its values (a --set key): --grid st=1,10,100. Repeat for more axes.
        #[arg(long = "grid", value_name = "KEY=V1,V2,…")]
        grids: Vec<String>,
        /// A key swept over N values spaced evenly in log: --log-grid st=0.1:1000:9.
        #[arg(long = "log-grid", value_name = "KEY=LO:HI:N")]
        log_grids: Vec<String>,
        /// A --set every point shares: --set mobile.random.count=20.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Seeds per point: 1 … K.
        #[arg(long, default_value_t = 1)]
        seeds: u64,
        /// Simulated time of every run.
        #[arg(long, default_value_t = 100.0)]
        until: f64,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Print one `stokesbed run …` command per unfinished point (for GNU parallel).
        #[arg(long)]
        jobs: bool,
        /// Write DIR/sweep.slurm, a Slurm job array over DIR/jobs.txt.
        #[arg(long)]
        slurm: bool,
        /// Run the unfinished points here, -j at a time, as child processes.
        #[arg(long, conflicts_with = "jobs")]
        run: bool,
        /// Local processes with --run.
        #[arg(short = 'j', long = "parallel", default_value_t = 1, requires = "run")]
        parallel: usize,
        /// The binary the command lines call [default: this binary's absolute path]; e.g.
        /// `stokesbed` when it is on PATH on other hosts.
        #[arg(long)]
        bin: Option<String>,
    },
    /// Aggregate a sweep's finished points into DIR/map.json, map.csv and map.png.
    Map {
        /// The sweep's output directory (holding sweep.json).
        dir: PathBuf,
    },
    /// The regime of a finished run from DIR/regime.json (docs/REGIMES.md): prints {"label",
    /// "agreement", "evidence"} as in DIR/summary.json.
    Classify {
        /// A run's output directory (`stokesbed run … --out DIR`).
        dir: PathBuf,
        /// Also print one line per window: index, t_start, t_end, label.
        #[arg(long)]
        windows: bool,
    },
    /// Terminal velocities of a case (JSON file or - for stdin): prints {"velocities": [[ux, uz], …]},
    /// with "rotation": true also {"omega": [ω, …]} of the torque-free rotating spheres.
    Solve {
        /// Case JSON: cell, particles, fixed, hydrodynamics, gas, self_image_lubrication, rotation, ….
        case: String,
        /// Also print the far-field mobility of all spheres (mobile first, then fixed).
        #[arg(long)]
        mobility: bool,
        /// Also print the resistance of all spheres (mobile first, then fixed).
        #[arg(long)]
        resistance: bool,
    },
    /// Time the stages of one terminal-velocity evaluation for N = 25 … 400 (+5 fixed).
    Bench {
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Evaluations per size.
        #[arg(long, default_value_t = 30)]
        repeats: usize,
        /// Seed of the random placements.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Whole steps of wide bubbling beds instead: these mobile counts
        /// (comma-separated, e.g. 1000,4000,10000), each with its distributor. Peak memory is the
        /// process's: run one size per process to read it per size.
        #[arg(long, value_delimiter = ',')]
        large: Vec<usize>,
        /// With --large: solvers to time (auto, direct, iterative; comma-separated).
        #[arg(long, value_delimiter = ',', default_value = "direct,iterative")]
        solver: Vec<String>,
        /// With --large: how the bed starts, random (the preset's start) or packed (at contact).
        #[arg(long, default_value = "random")]
        bed: String,
        /// With --large: hydrodynamics tier (full, far-field, free-draining).
        #[arg(long, default_value = "full")]
        tier: String,
        /// With --large: far field, as the study labels it ("table 0.25", "direct 1e-8",
        /// "spectral 1e-6").
        #[arg(long, default_value = "table 0.25")]
        far_field: String,
        /// With --large: timed steps per size (after one warm-up step).
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// With --large: deflation vectors the iterative solve recycles between steps
        /// (`fidelity.recycled_vectors`; 0 turns the recycling off).
        #[arg(long, default_value_t = stokesbed::parameters::RECYCLED_VECTORS.default as usize)]
        recycled_vectors: usize,
        /// With --large: the stepper (thesis-exponential, backward-euler; the default's when absent).
        #[arg(long)]
        stepper: Option<String>,
        /// With --large: torque-free rotating spheres (`fidelity.rotation`, the dense FT solve).
        #[arg(long)]
        rotation: bool,
        /// Print the points of the cost-against-N curves (size, bed, solver, far field; one JSON
        /// object per line) and exit: scripts/cost_plot.py times each with --large.
        #[arg(long)]
        curve_plan: bool,
    },
    /// Measure error against cost for every fidelity knob (docs/ACCURACY.md): DIR/study.md, .json,
    /// .csv and pareto.png.
    Study {
        /// A fast pass: fewer configurations, seeds and shorter runs.
        #[arg(long)]
        quick: bool,
        /// Only the cost of every setting: STEPS timed steps of the bubbling preset each, as the
        /// page's "Measure cost here" does in wasm; prints a table, writes nothing.
        #[arg(long)]
        cost: bool,
        /// Presets of the long-run statistics (comma-separated; default sedimentation,bubbling).
        #[arg(long, value_delimiter = ',')]
        scenes: Vec<String>,
        /// Timed steps per setting with --cost.
        #[arg(long, default_value_t = stokesbed::study::COST_STEPS)]
        steps: usize,
        /// Output directory.
        #[arg(long, default_value = "runs/study")]
        out: PathBuf,
    },
}

fn solve(case: &str, mobility: bool, resistance: bool) -> Result<(), String> {
    let text = if case == "-" {
        std::io::read_to_string(std::io::stdin()).map_err(|e| format!("stdin: {e}"))?
    } else {
        std::fs::read_to_string(case).map_err(|e| format!("{case}: {e}"))?
    };
    let case = stokesbed::hydro::case::Case::from_json(&text).map_err(|e| e.to_string())?;
    let solution = case.solve(mobility, resistance).map_err(|e| e.to_string())?;
    outln!("{}", serde_json::to_string(&solution).map_err(|e| e.to_string())?);
    Ok(())
}

fn bench(json: bool, repeats: usize, seed: u64) -> Result<(), String> {
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    if !json {
        outln!("{}", stokesbed::bench::Row::HEADER);
    }
    // Rows print as they complete; the same table as `Report::table`.
    let mut print = |r: &stokesbed::bench::Row| {
        if !json {
            outln!("{}", r.line());
        }
    };
    let report = stokesbed::bench::run(repeats, seed, &now_ms, &mut print).map_err(|e| e.to_string())?;
    if json {
        outln!("{}", serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?);
    } else {
        outln!("{}", report.peak_line());
    }
    Ok(())
}

/// `stokesbed params`: the table of `stokesbed::parameters`.
fn params(json: bool) -> Result<(), String> {
    use stokesbed::parameters::{fmt, PARAMETERS};
    if json {
        outln!("{}", serde_json::to_string_pretty(PARAMETERS).map_err(|e| e.to_string())?);
        return Ok(());
    }
    outln!("{:<28} {:<22} {:>9} {:<6} {:<7} help", "key", "range", "default", "unit", "applies");
    for p in PARAMETERS {
        let whole = if p.integer { ", whole" } else { "" };
        outln!(
            "{:<28} {:<22} {:>9} {:<6} {:<7} {}{whole}",
            p.key,
            p.range_text(),
            fmt(p.default),
            p.unit,
            p.apply.name(),
            p.help
        );
    }
    outln!("\nlive: applies mid-run (the page's sliders); restart: a new initial configuration.");
    let names = |n: Vec<&str>| n.join(" | ");
    use stokesbed::scene::{FarField, Hydrodynamics, Stepper};
    outln!("\nOther keys (JSON values): gas, cohesion, mobile, fixed, fidelity.self_image_lubrication,");
    outln!("  fidelity.hydrodynamics = {}", names(Hydrodynamics::ALL.iter().map(|h| h.name()).collect()));
    outln!("  fidelity.stepper = {}", names(Stepper::ALL.iter().map(|s| s.name()).collect()));
    let far = FarField::METHODS.iter().map(|m| format!("{{\"method\": \"{m}\", …}}")).collect::<Vec<_>>();
    outln!("  fidelity.far_field = {}", names(far.iter().map(String::as_str).collect()));
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Scenes => {
            for (name, _) in stokesbed::scene::PRESETS {
                let scene = Scene::preset(name).expect("presets are valid");
                outln!("{name:16} {}", scene.description);
            }
            Ok(())
        }
        Command::Params { json } => params(json),
        Command::Show { scene } => cli::run::load_scene(&scene).map(|s| outln!("{}", s.to_json())),
        Command::Run { scene, sets, until, seed, out } => {
            cli::run::run(cli::run::RunOptions { scene, sets, until, seed, out })
                .map(|dir| eprintln!("wrote {}", dir.display()))
        }
        Command::Sweep { scene, grids, log_grids, sets, seeds, until, out, jobs, slurm, run, parallel, bin } => {
            cli::sweep::sweep(cli::sweep::SweepOptions {
                scene,
                sets,
                grids,
                log_grids,
                seeds,
                until,
                out,
                jobs,
                slurm,
                run,
                parallel,
                bin,
            })
        }
        Command::Map { dir } => cli::map::map(&dir).map(|d| eprintln!("wrote {}", d.join("map.json").display())),
        Command::Classify { dir, windows } => cli::classify::classify(&dir, windows),
        Command::Solve { case, mobility, resistance } => solve(&case, mobility, resistance),
        Command::Bench { curve_plan: true, .. } => cli::bench::curve_plan(),
        Command::Bench {
            json,
            large,
            solver,
            bed,
            tier,
            far_field,
            steps,
            recycled_vectors,
            stepper,
            rotation,
            ..
        } if !large.is_empty() => {
            let options = cli::bench::LargeOptions {
                sizes: large,
                solvers: solver,
                bed,
                tier,
                far_field,
                steps,
                recycled_vectors,
                stepper,
                rotation,
                json,
            };
            cli::bench::large(options)
        }
        Command::Bench { json, repeats, seed, .. } => bench(json, repeats, seed),
        Command::Study { cost: true, steps, .. } => cli::study::cost(steps),
        Command::Study { quick, out, scenes, .. } => cli::study::study(cli::study::StudyOptions { quick, out, scenes })
            .map(|dir| eprintln!("wrote {}", dir.display())),
    };
    match result {
        Ok(()) => {
            let _ = std::io::stdout().flush();
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
