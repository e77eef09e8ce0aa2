//! `stokesbed sweep`: a grid of `--set` values × seeds as DIR/points/<id>/, DIR/sweep.json and
//! DIR/jobs.txt (one self-contained `stokesbed run …` per unfinished point); then `--jobs`
//! prints those lines (GNU parallel), `--slurm` writes DIR/sweep.slurm (a job array), `--run -j
//! N` runs them as N local child processes. Finished points (stokesbed::sweep::is_finished) are
//! skipped, so a stopped sweep restarts where it was.
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use stokesbed::sweep::{self, Axis, SweepFile};
use stokesbed::Scene;

/// Options of `stokesbed sweep`.
pub struct SweepOptions {
    pub scene: String,
    pub sets: Vec<String>,
    pub grids: Vec<String>,
    pub log_grids: Vec<String>,
    pub seeds: u64,
    pub until: f64,
    pub out: PathBuf,
    pub jobs: bool,
    pub slurm: bool,
    pub run: bool,
    pub parallel: usize,
    /// The binary the command lines call; default the absolute path of this one.
    pub bin: Option<String>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// Writes `text` to a temporary file beside `path`, then renames it: readers see the old file or
/// the whole new one.
fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// The scene argument the runs get: a preset name as is; anything else (a file, stdin) is
/// written to DIR/input-scene.json and named by its absolute path.
fn scene_arg(arg: &str, scene: &Scene, dir: &Path) -> Result<String, String> {
    if Scene::preset(arg).is_ok() {
        return Ok(arg.to_string());
    }
    let path = dir.join("input-scene.json");
    write_atomic(&path, &scene.to_json())?;
    Ok(path.display().to_string())
}

pub fn sweep(opts: SweepOptions) -> Result<(), String> {
    let scene = super::run::load_scene(&opts.scene)?;
    let sets = sweep::parse_sets(&opts.sets)?;
    let mut axes: Vec<Axis> = opts.grids.iter().map(|g| Axis::parse_grid(g)).collect::<Result<_, _>>()?;
    for g in &opts.log_grids {
        axes.push(Axis::parse_log_grid(g)?);
    }
    if axes.is_empty() {
        return Err("give at least one --grid or --log-grid".into());
    }
    let points = sweep::expand(&axes, opts.seeds)?;
    sweep::validate(&scene, &sets, &points)?;
    if !(opts.until.is_finite() && opts.until >= scene.time) {
        return Err(format!("--until must be a number at least the scene's start time {}", scene.time));
    }
    std::fs::create_dir_all(opts.out.join("points")).map_err(io(&opts.out))?;
    let dir = std::fs::canonicalize(&opts.out).map_err(io(&opts.out))?;
    let scene_arg = scene_arg(&opts.scene, &scene, &dir)?;
    let bin = match &opts.bin {
        Some(b) => b.clone(),
        None => std::env::current_exe().map_err(|e| format!("this binary's path: {e}"))?.display().to_string(),
    };
    let file =
        SweepFile { scene: scene_arg.clone(), sets: sets.clone(), axes, seeds: opts.seeds, until: opts.until, points };
    let mut todo: Vec<Vec<String>> = Vec::new();
    let mut lines = String::new();
    for p in &file.points {
        let pdir = dir.join("points").join(&p.id);
        std::fs::create_dir_all(&pdir).map_err(io(&pdir))?;
        let params = serde_json::json!({
            "params": p.params.iter().map(|(k, v)| (k.clone(), sweep::json_value(v))).collect::<serde_json::Map<_, _>>(),
            "seed": p.seed,
        });
        write_atomic(&pdir.join("params.json"), &serde_json::to_string_pretty(&params).expect("json"))?;
        if sweep::is_finished(&pdir, opts.until) {
            continue;
        }
        let args = sweep::run_args(&scene_arg, &sets, p, opts.until, &dir);
        lines += &(sweep::command_line(&bin, &args) + "\n");
        todo.push(args);
    }
    write_atomic(&dir.join("sweep.json"), &serde_json::to_string_pretty(&file).expect("json"))?;
    write_atomic(&dir.join("jobs.txt"), &lines)?;
    let n = file.points.len();
    eprintln!("sweep: {n} runs in {}, {} finished, {} to run (jobs.txt)", dir.display(), n - todo.len(), todo.len());
    if opts.slurm {
        if todo.is_empty() {
            eprintln!("sweep: nothing left to run; no sweep.slurm written");
        } else {
            std::fs::create_dir_all(dir.join("slurm")).map_err(io(&dir))?;
            write_atomic(&dir.join("sweep.slurm"), &sweep::slurm_script(&dir, todo.len()))?;
            eprintln!("sweep: wrote {}/sweep.slurm; submit with: sbatch {0}/sweep.slurm", dir.display());
        }
    }
    if opts.jobs {
        out!("{lines}");
    }
    if opts.run {
        run_local(&dir, &todo, opts.parallel.max(1))?;
    }
    Ok(())
}

/// Runs every command as a child process of this binary, `jobs` at a time, each with its
/// output in DIR/points/<id>/log.txt; a progress bar counts finished runs.
fn run_local(dir: &Path, todo: &[Vec<String>], jobs: usize) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("this binary's path: {e}"))?;
    let bar = ProgressBar::new(todo.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::<String>::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.min(todo.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(args) = todo.get(i) else { break };
                let out = PathBuf::from(args.last().expect("--out DIR"));
                let status = std::fs::File::create(out.join("log.txt")).and_then(|log| {
                    let err = log.try_clone()?;
                    std::process::Command::new(&exe).args(args).stdout(log).stderr(err).status()
                });
                let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                match status {
                    Ok(s) if s.success() => {}
                    Ok(s) => failures.lock().expect("lock").push(format!("{name} ({s}, see its log.txt)")),
                    Err(e) => failures.lock().expect("lock").push(format!("{name}: {e}")),
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    let failures = failures.into_inner().expect("lock");
    eprintln!("sweep: {} of {} runs finished in {}", todo.len() - failures.len(), todo.len(), dir.display());
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!("{} runs failed: {}", failures.len(), failures.join(", ")))
    }
}
