//! `stokesbed run`: a scene from a preset or a JSON file, streamed to DIR as CSV, a resumable
//! final scene, a summary and PNG plots. Ctrl-C stops cleanly and keeps everything written; so
//! does a write that fails (a full disk, a directory gone): the run stops at once, every other
//! file is still tried, and the error names the file, the time and what was kept.
use super::plots;
use indicatif::{ProgressBar, ProgressStyle};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use stokesbed::stats::regime::{self, RegimeClassifier, WindowLabel};
use stokesbed::stats::{Observer, ObserverConfig, PressureDrop, Row};
use stokesbed::sweep::point::LateDrag;
use stokesbed::{Scene, Simulation};

/// `stokesbed run`'s arguments.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Preset name (see `scenes`), a scene JSON file, or - for stdin.
    pub scene: String,
    /// Change one scene field, a dotted path: --set st=1 --set gas.u=0.3 --set cell[2]=100
    /// --set fidelity.stepper=exponential. All are applied, then the scene is validated once.
    /// `stokesbed params` lists the keys with their ranges, defaults and units.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = stokesbed::sweep::parse_set)]
    pub sets: Vec<(String, String)>,
    /// Simulated time to run to (in a/u_t); a resumed state (final.json) starts at its time.
    #[arg(long, default_value_t = 100.0)]
    pub until: f64,
    /// Seed of the initial placement (overrides the scene's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output directory [default: runs/<scene name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A preset name, a scene file, or `-` for stdin.
pub fn load_scene(arg: &str) -> Result<Scene, String> {
    if let Ok(scene) = Scene::preset(arg) {
        return Ok(scene);
    }
    let text = if arg == "-" {
        std::io::read_to_string(std::io::stdin()).map_err(|e| format!("stdin: {e}"))?
    } else if Path::new(arg).exists() {
        std::fs::read_to_string(arg).map_err(|e| format!("{arg}: {e}"))?
    } else {
        return Err(Scene::preset(arg).unwrap_err().to_string());
    };
    Scene::from_json(&text).map_err(|e| format!("{arg}: {e}"))
}

/// The scene with every `--set key=value` (in order) and `--seed` applied, then validated once,
/// so the order of the `--set`s does not matter.
pub fn configured_scene(opts: &RunArgs) -> Result<Scene, String> {
    let mut scene = load_scene(&opts.scene)?;
    for (key, value) in &opts.sets {
        scene = scene.apply_set(key, value).map_err(|e| format!("--set {:?}: {e}", format!("{key}={value}")))?;
    }
    if let Some(seed) = opts.seed {
        scene.seed = seed;
    }
    scene.validate().map_err(|e| if opts.sets.is_empty() { e.to_string() } else { format!("after --set: {e}") })?;
    Ok(scene)
}

fn create(dir: &Path, name: &str) -> Result<BufWriter<File>, String> {
    File::create(dir.join(name)).map(BufWriter::new).map_err(|e| format!("{}: {e}", dir.join(name).display()))
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    std::fs::write(dir.join(name), text).map_err(|e| format!("{}: {e}", dir.join(name).display()))
}

/// Runs to `until`, writing as it goes; returns the output directory.
pub fn run(opts: RunArgs) -> Result<PathBuf, String> {
    let scene = configured_scene(&opts)?;
    if !(opts.until.is_finite() && opts.until >= scene.time) {
        return Err(format!(
            "--until must be a number at least the scene's start time {}; got {}",
            stokesbed::parameters::fmt(scene.time),
            stokesbed::parameters::fmt(opts.until)
        ));
    }
    let dir = opts.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    write(&dir, "scene.json", &scene.to_json())?;
    let mut sim = Simulation::new(&scene).map_err(|e| e.to_string())?;
    let mut observer = Observer::new(ObserverConfig::default(), scene.cell, &scene.fixed);
    let mut series = create(&dir, "series.csv")?;
    let io = |e: std::io::Error| format!("series.csv: {e}");
    // omega_rms: the spheres' rms angular velocity (0 without `fidelity.rotation`).
    writeln!(series, "{},omega_rms,regime", Row::HEADER).map_err(io)?;
    let line = |row: &Row, sim: &Simulation| format!("{},{}", row.to_csv_line(), stokesbed::stats::rms(sim.omega()));
    // Rows wait for their window's label (at most one window of lines, docs/REGIMES.md).
    let mut classifier = RegimeClassifier::new(scene.bed(), scene.time);
    let mut pending: Vec<String> = Vec::new();

    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    // A second handler cannot be installed in the same process (tests); running without one is fine.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));

    let steps = ((opts.until - scene.time) / scene.dt).round() as u64;
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template("{spinner} t = {msg} [{bar:40}] {pos}/{len} steps, {per_sec}, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut rows: Vec<Row> = Vec::new();
    let keep_every = (steps / 2000).max(1);
    let mut outcome = Ok(());
    // The gas drag over weight, sampled in the second half (as a map point's late means).
    let mut drag = LateDrag::from(0.5 * (scene.time + opts.until));
    // The pressure drop of the moving bed over its weight, averaged over the same half.
    let mut pressure = PressureDrop::from(0.5 * (scene.time + opts.until));
    let row = observer.record(sim.time(), sim.positions(), sim.velocities());
    classifier.record(&observer, sim.positions(), sim.velocities());
    pending.push(line(&row, &sim));
    rows.push(row);
    // A failed write of the series stops the run; the rest is still written after the loop.
    let mut written: Result<(), String> = Ok(());
    for i in 0..steps {
        if stop.load(Ordering::SeqCst) {
            outcome = Err(format!("interrupted at t = {}", sim.time()));
            break;
        }
        if let Err(e) = sim.step() {
            outcome = Err(e.to_string());
            break;
        }
        let row = observer.record(sim.time(), sim.positions(), sim.velocities());
        let forces = sim.bed_forces();
        pressure.push(sim.time(), scene.dt, forces.hydrodynamic, forces.contact);
        if let Err(e) = drag.after_step(&sim) {
            outcome = Err(e.to_string());
            break;
        }
        if let Some(w) = classifier.record(&observer, sim.positions(), sim.velocities()) {
            written = flush_window(&mut series, &mut pending, &w).map_err(io);
        }
        pending.push(line(&row, &sim));
        if (i + 1) % keep_every == 0 {
            rows.push(row);
        }
        if i % 50 == 0 && written.is_ok() {
            bar.set_position(i + 1);
            bar.set_message(format!("{:.1}", sim.time()));
            written = series.flush().map_err(io);
        }
        if written.is_err() {
            break;
        }
    }
    bar.finish_and_clear();
    if written.is_ok() {
        if let Some(w) = classifier.finish() {
            written = flush_window(&mut series, &mut pending, &w).map_err(io);
        }
    }
    written = written.and_then(|_| series.flush().map_err(io));
    // Every file is tried even after one failed: final.json is what a stopped run resumes from.
    let mut failed: Vec<String> = written.err().into_iter().collect();
    failed.extend(write(&dir, "regime.json", &windows_json(&classifier)).err());
    failed.extend(finish(&dir, &sim, &observer, &rows, &classifier, (&drag, &pressure)));
    if let Some(first) = failed.first() {
        // finish() always tries final.json: unless its write failed, it holds the state.
        let resumable = if !failed.iter().any(|e| e.contains("final.json")) {
            format!("; {} resumes it", dir.join("final.json").display())
        } else {
            String::new()
        };
        return Err(format!(
            "{first}{}; stopped at t = {}, what was written before is kept in {}{resumable}",
            if failed.len() > 1 { format!(" (and {} more files)", failed.len() - 1) } else { String::new() },
            stokesbed::parameters::fmt(sim.time()),
            dir.display()
        ));
    }
    outcome.map(|_| dir)
}

/// Writes the window's held rows with its label as the last column.
fn flush_window(series: &mut impl Write, pending: &mut Vec<String>, w: &WindowLabel) -> std::io::Result<()> {
    for line in pending.drain(..) {
        writeln!(series, "{line},{}", w.label.name())?;
    }
    Ok(())
}

/// DIR/regime.json: the window length and every labelled window with its evidence, what
/// `stokesbed classify DIR` reads.
fn windows_json(classifier: &RegimeClassifier) -> String {
    let record = serde_json::json!({"window": classifier.window(), "windows": classifier.windows()});
    serde_json::to_string_pretty(&record).expect("json")
}

/// The final state (first: a stopped run resumes from it), distributions, a summary and the plots.
fn finish(
    dir: &Path,
    sim: &Simulation,
    obs: &Observer,
    rows: &[Row],
    regimes: &RegimeClassifier,
    (drag, pressure): (&LateDrag, &PressureDrop),
) -> Vec<String> {
    // Each file is tried even when one before it failed; the errors come back in order.
    let mut failed = Vec::new();
    let mut keep = |written: Result<(), String>| failed.extend(written.err());
    keep(write(dir, "final.json", &sim.state_scene().to_json()));
    keep(write(dir, "profile.csv", &obs.profile().to_csv()));
    keep(write(dir, "velocity_histograms.csv", &obs.velocity_distributions().to_csv()));
    keep(write(dir, "spectrum.csv", &obs.spectrum().to_csv()));
    keep(write(dir, "pair_distribution.csv", &obs.pair_distribution().to_csv()));
    keep(write(dir, "bubbles.csv", &obs.bubbles().to_csv()));
    keep(write(dir, "voids.csv", &obs.bubbles().distribution_csv()));
    let (ke, com) = (obs.kinetic_energy(), obs.com_height());
    let summary = serde_json::json!({
        "t": sim.time(),
        "steps": sim.steps(),
        "kinetic_energy": {"mean": ke.mean(), "std": ke.std()},
        "com_height": {"mean": com.mean(), "std": com.std()},
        "slug_velocity": obs.slug().velocity(),
        "porosity": {"mean": obs.porosity().stats().mean(), "std": obs.porosity().stats().std(), "area_mean": obs.porosity().area_stats().mean(), "area_std": obs.porosity().area_stats().std(), "slab": obs.porosity().slab()},
        "bubble_diameter": {"mean": obs.bubbles().diameter().mean(), "std": obs.bubbles().diameter().std(), "count": obs.bubbles().diameter().count()},
        "largest_void": {"mean": obs.bubbles().largest().mean(), "std": obs.bubbles().largest().std(), "records": obs.bubbles().largest().count(), "of_records": obs.bubbles().records()},
        "bubble_rise_velocity": {"mean": obs.bubbles().rise_velocity().mean(), "count": obs.bubbles().rise_velocity().count()},
        "regime": regime::summarize(regimes.windows(), regimes.window()),
        "gas_drag": {"late_mean": drag.mean(), "samples": drag.samples()},
        "pressure_drop": pressure.summary(),
        "solver": sim.hydro_choice(),
    });
    keep(write(dir, "summary.json", &serde_json::to_string_pretty(&summary).expect("json")));
    let col = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.sample.t, f(r))).collect::<Vec<_>>();
    keep(plots::lines(
        &dir.join("kinetic_energy.png"),
        "kinetic energy per particle",
        "t",
        "E",
        &[("E(t)", col(|r| r.sample.kinetic_energy))],
    ));
    keep(plots::lines(
        &dir.join("com_height.png"),
        "centre-of-mass height",
        "t",
        "h",
        &[("h(t)", col(|r| r.sample.com_height))],
    ));
    keep(plots::lines(
        &dir.join("velocity_spread.png"),
        "standard deviation of velocities",
        "t",
        "std",
        &[("u_x", col(|r| r.sample.std_ux)), ("u_z", col(|r| r.sample.std_uz)), ("|u|", col(|r| r.sample.std_speed))],
    ));
    let profile: Vec<(f64, f64)> = obs.profile().heights().into_iter().zip(obs.profile().mean()).collect();
    keep(plots::lines(
        &dir.join("profile.png"),
        "time-averaged volume fraction",
        "h",
        "volume fraction",
        &[("VF(h)", profile)],
    ));
    failed
}
