//! `stokesbed prepare`: a preset run ahead to a time and saved as a prepared start
//! (`scene::prepared`, assets/states/NAME.json), with the command that remakes it.
use super::sweep::shell_quote;
use std::path::PathBuf;
use stokesbed::scene::prepared::PreparedState;
use stokesbed::{Scene, Simulation};

/// `stokesbed prepare`'s arguments.
#[derive(clap::Args)]
pub struct PrepareArgs {
    /// The preset to run (see `scenes`); the state fits it and is refused when it changes.
    pub preset: String,
    /// Simulated time to run to (a/u_t).
    #[arg(long)]
    pub until: f64,
    /// Change one scene field first, as `run --set` (the gas of a settled bed: gas.u=0).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = stokesbed::sweep::parse_set)]
    pub sets: Vec<(String, String)>,
    /// Seed of the initial placement (overrides the preset's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// The state's name, what scenes and lessons choose it by [default: the preset's].
    #[arg(long)]
    pub name: Option<String>,
    /// Directory to write NAME.json to.
    #[arg(long, default_value = "assets/states")]
    pub out: PathBuf,
}

/// The command line that remakes the state, each word quoted for a POSIX shell.
fn command(opts: &PrepareArgs, name: &str) -> String {
    let mut words = vec!["stokesbed".to_string(), "prepare".into(), opts.preset.clone()];
    words.extend(["--until".into(), stokesbed::parameters::fmt(opts.until)]);
    for (k, v) in &opts.sets {
        words.extend(["--set".into(), format!("{k}={v}")]);
    }
    if let Some(seed) = opts.seed {
        words.extend(["--seed".into(), seed.to_string()]);
    }
    words.extend(["--name".into(), name.to_string()]);
    words.iter().map(|w| shell_quote(w)).collect::<Vec<_>>().join(" ")
}

/// Runs the preset to `--until` and writes the state; returns the file written.
pub fn prepare(opts: PrepareArgs) -> Result<PathBuf, String> {
    let name = opts.name.clone().unwrap_or_else(|| opts.preset.clone());
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-') {
        return Err(format!("--name {name:?}: use lower-case letters, digits and '-'"));
    }
    let mut scene = Scene::preset(&opts.preset).map_err(|e| e.to_string())?;
    scene = scene.with_sets(&opts.sets).map_err(|e| format!("after --set: {e}"))?;
    if let Some(seed) = opts.seed {
        scene.seed = seed;
    }
    if !(opts.until.is_finite() && opts.until > scene.time) {
        return Err(format!("--until must be a number above the preset's start time {}", scene.time));
    }
    let mut sim = Simulation::new(&scene).map_err(|e| e.to_string())?;
    let total = ((opts.until - scene.time) / scene.dt).round() as u64;
    for k in 0..total {
        sim.step().map_err(|e| format!("{} at t = {:.1}: {e}", opts.preset, sim.time()))?;
        if k % 1000 == 999 {
            eprintln!("t = {:.0} of {}", sim.time(), opts.until);
        }
    }
    let state = PreparedState::of(&sim, &opts.preset, &name, &command(&opts, &name));
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let path = opts.out.join(format!("{name}.json"));
    std::fs::write(&path, state.to_json() + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}
