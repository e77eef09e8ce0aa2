//! The `stokesbed` command line: scripted runs, reference checks and benchmarks.
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use stokesbed::{Scene, Simulation};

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
    /// Print a scene as JSON: a preset name or a scene file.
    Show {
        /// Preset name or path to a scene JSON file.
        scene: String,
    },
    /// Run a scene and write the time series (t, kinetic_energy, com_height, std_ux, std_uz, std_speed) as CSV.
    Run {
        /// Preset name or path to a scene JSON file.
        scene: String,
        /// Simulated time to run to.
        #[arg(long, default_value_t = 100.0)]
        until: f64,
        /// Seed of the initial placement (overrides the scene's).
        #[arg(long)]
        seed: Option<u64>,
        /// Output directory (series.csv, final.json); prints the series to stdout when absent.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn load_scene(arg: &str) -> Result<Scene, String> {
    if let Ok(scene) = Scene::preset(arg) {
        return Ok(scene);
    }
    let text = if arg == "-" {
        std::io::read_to_string(std::io::stdin()).map_err(|e| format!("stdin: {e}"))?
    } else if std::path::Path::new(arg).exists() {
        std::fs::read_to_string(arg).map_err(|e| format!("{arg}: {e}"))?
    } else {
        return Err(Scene::preset(arg).unwrap_err().to_string());
    };
    Scene::from_json(&text).map_err(|e| format!("{arg}: {e}"))
}

fn run(scene: &str, until: f64, seed: Option<u64>, out: Option<PathBuf>) -> Result<(), String> {
    let mut scene = load_scene(scene)?;
    if let Some(seed) = seed {
        scene.seed = seed;
    }
    if !(until.is_finite() && until >= 0.0) {
        return Err(format!("--until must be a non-negative number, got {until}"));
    }
    let mut sim = Simulation::new(&scene).map_err(|e| e.to_string())?;
    let mut csv = String::from("t,kinetic_energy,com_height,std_ux,std_uz,std_speed\n");
    let mut push = |s: stokesbed::Sample| {
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            s.t, s.kinetic_energy, s.com_height, s.std_ux, s.std_uz, s.std_speed
        ))
    };
    push(sim.sample());
    let result = loop {
        if sim.time() >= until - 1e-12 {
            break Ok(());
        }
        if let Err(e) = sim.step() {
            break Err(e.to_string());
        }
        push(sim.sample());
    };
    match out {
        None => print!("{csv}"),
        Some(dir) => {
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            std::fs::write(dir.join("series.csv"), &csv).map_err(|e| e.to_string())?;
            eprintln!("wrote {}", dir.join("series.csv").display());
        }
    }
    result
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Scenes => {
            for (name, _) in stokesbed::scene::PRESETS {
                let scene = Scene::preset(name).expect("presets are valid");
                println!("{name:16} {}", scene.description);
            }
            Ok(())
        }
        Command::Show { scene } => load_scene(&scene).map(|s| println!("{}", s.to_json())),
        Command::Run { scene, until, seed, out } => run(&scene, until, seed, out),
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
