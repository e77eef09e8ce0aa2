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
    /// List the preset scenes (from assets/scenes/) and the prepared starts (assets/states/).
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
    /// running means, probe volume fraction, slug height, porosity, bubbles, rms ω) and write the profile,
    /// histograms, spectrum, G(r), bubbles, summary.json, final.json (resumable) and PNG plots.
    /// Ctrl-C stops and keeps everything written so far.
    Run(cli::run::RunArgs),
    /// A parameter sweep: DIR/points/<id>/ per grid point × seed, DIR/sweep.json and DIR/jobs.txt
    /// (one `stokesbed run …` per unfinished point; finished points are skipped). --jobs prints
    /// the lines for GNU parallel, --slurm writes DIR/sweep.slurm, --run -j N runs them here.
    Sweep(cli::sweep::SweepArgs),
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
    /// Run a preset ahead to a time and save its spheres as a prepared start,
    /// OUT/NAME.json (default assets/states/), which a scene or a lesson step starts from by
    /// name (`"mobile": {"prepared": NAME}`, a step's `"start"`); the file records this command.
    Prepare(cli::prepare::PrepareArgs),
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
    Bench(cli::bench::BenchArgs),
    /// Measure error against cost for every fidelity knob (docs/ACCURACY.md): DIR/study.md, .json,
    /// .csv and pareto.png.
    Study(cli::study::StudyArgs),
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

/// `stokesbed scenes`: the presets, then the prepared starts a scene can begin from.
fn scenes() -> Result<(), String> {
    for (name, _) in stokesbed::scene::PRESETS {
        let scene = Scene::preset(name).map_err(|e| e.to_string())?;
        outln!("{name:16} {}", scene.description);
    }
    outln!("\nPrepared starts (assets/states/; a scene begins from one with \"mobile\": {{\"prepared\": NAME}}):");
    for (name, _) in stokesbed::scene::prepared::PREPARED {
        let state = stokesbed::scene::prepared::PreparedState::find(name).map_err(|e| e.to_string())?;
        outln!("{name:26} {} at t = {}, {} spheres: {}", state.preset, state.time, state.mobile, state.command);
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
        Command::Scenes => scenes(),
        Command::Params { json } => params(json),
        Command::Show { scene } => cli::run::load_scene(&scene).map(|s| outln!("{}", s.to_json())),
        Command::Run(args) => cli::run::run(args).map(|dir| eprintln!("wrote {}", dir.display())),
        Command::Sweep(args) => cli::sweep::sweep(args),
        Command::Map { dir } => cli::map::map(&dir).map(|d| eprintln!("wrote {}", d.join("map.json").display())),
        Command::Classify { dir, windows } => cli::classify::classify(&dir, windows),
        Command::Prepare(args) => cli::prepare::prepare(args).map(|p| eprintln!("wrote {}", p.display())),
        Command::Solve { case, mobility, resistance } => solve(&case, mobility, resistance),
        Command::Bench(args) => cli::bench::bench(args),
        Command::Study(args) => cli::study::study(args),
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
