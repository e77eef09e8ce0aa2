//! `stokesbed sweep`: a grid of `--set` values × seeds as DIR/points/<id>/, DIR/sweep.json and
//! DIR/jobs.txt (one self-contained `stokesbed run …` per unfinished point); then `--jobs`
//! prints those lines (GNU parallel), `--slurm` writes DIR/sweep.slurm (a job array), `--run -j
//! N` runs them as N local child processes. Finished points ([`is_finished`]) are skipped, so a
//! stopped sweep restarts where it was.
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use stokesbed::sweep::{self, Axis, Point, SweepFile};
use stokesbed::Scene;

/// `stokesbed sweep`'s arguments.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Preset name, a scene JSON file, or - for stdin.
    pub scene: String,
    /// A swept key and its values (a --set key): --grid st=1,10,100. Repeat for more axes.
    #[arg(long = "grid", value_name = "KEY=V1,V2,…", value_parser = Axis::parse_grid)]
    pub grids: Vec<Axis>,
    /// A key swept over N values spaced evenly in log: --log-grid st=0.1:1000:9.
    #[arg(long = "log-grid", value_name = "KEY=LO:HI:N", value_parser = Axis::parse_log_grid)]
    pub log_grids: Vec<Axis>,
    /// A --set every point shares: --set mobile.random.count=20.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = sweep::parse_set)]
    pub sets: Vec<(String, String)>,
    /// Seeds per point: 1 … K.
    #[arg(long, default_value_t = 1)]
    pub seeds: u64,
    /// Simulated time of every run.
    #[arg(long, default_value_t = 100.0)]
    pub until: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Print one `stokesbed run …` command per unfinished point (for GNU parallel).
    #[arg(long)]
    pub jobs: bool,
    /// Write DIR/sweep.slurm, a Slurm job array over DIR/jobs.txt.
    #[arg(long)]
    pub slurm: bool,
    /// Run the unfinished points here, -j at a time, as child processes.
    #[arg(long, conflicts_with = "jobs")]
    pub run: bool,
    /// Local processes with --run.
    #[arg(short = 'j', long = "parallel", default_value_t = 1, requires = "run")]
    pub parallel: usize,
    /// The binary the command lines call [default: this binary's absolute path]; e.g.
    /// `stokesbed` when it is on PATH on other hosts.
    #[arg(long)]
    pub bin: Option<String>,
}

/// A shell word: left as is when it holds only safe characters, else single-quoted.
pub fn shell_quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_./=,:+-@%".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// The arguments after the binary of a point's run: `run SCENE --set … --seed S --until T
/// --out DIR/points/ID`.
pub fn run_args(scene: &str, sets: &[(String, String)], p: &Point, until: f64, dir: &Path) -> Vec<String> {
    let mut args = vec!["run".to_string(), scene.to_string()];
    for (k, v) in sets.iter().chain(&p.params) {
        args.push("--set".into());
        args.push(format!("{k}={v}"));
    }
    args.extend(["--seed".into(), p.seed.to_string(), "--until".into(), format!("{until}")]);
    args.extend(["--out".into(), dir.join("points").join(&p.id).display().to_string()]);
    args
}

/// One line of jobs.txt: the binary and [`run_args`], shell-quoted.
pub fn command_line(bin: &str, args: &[String]) -> String {
    std::iter::once(bin).chain(args.iter().map(String::as_str)).map(shell_quote).collect::<Vec<_>>().join(" ")
}

/// DIR/sweep.slurm: a job array of `n` tasks; task i runs line i + 1 of DIR/jobs.txt.
pub fn slurm_script(dir: &Path, n: usize) -> String {
    let d = dir.display().to_string();
    format!(
        "#!/bin/bash\n\
         # stokesbed sweep: one array task per line of jobs.txt (submit with: sbatch {slurm}).\n\
         #SBATCH --job-name=stokesbed-sweep\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={logs}/%A_%a.out\n\
         set -euo pipefail\n\
         line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {jobs})\n\
         eval \"$line\"\n",
        slurm = shell_quote(&format!("{d}/sweep.slurm")),
        last = n.saturating_sub(1),
        logs = shell_quote(&format!("{d}/slurm")),
        jobs = shell_quote(&format!("{d}/jobs.txt")),
    )
}

/// Whether a point's run is done: its summary.json reached `until` ([`sweep::reached`]).
pub fn is_finished(point_dir: &Path, until: f64) -> bool {
    std::fs::read_to_string(point_dir.join("summary.json")).is_ok_and(|text| sweep::reached(&text, until))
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

pub fn sweep(opts: SweepArgs) -> Result<(), String> {
    let scene = super::run::load_scene(&opts.scene)?;
    let sets = opts.sets.clone();
    let axes: Vec<Axis> = opts.grids.iter().chain(&opts.log_grids).cloned().collect();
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
        if is_finished(&pdir, opts.until) {
            continue;
        }
        let args = run_args(&scene_arg, &sets, p, opts.until, &dir);
        lines += &(command_line(&bin, &args) + "\n");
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
            write_atomic(&dir.join("sweep.slurm"), &slurm_script(&dir, todo.len()))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jobs_lines_are_self_contained_quoted_run_commands() {
        let axes = vec![Axis::parse_grid("st=10").unwrap(), Axis::parse_grid("gas.u=0.3").unwrap()];
        let p = &sweep::expand(&axes, 2).unwrap()[1];
        let sets = sweep::parse_sets(&["mobile.random.count=20".to_string()]).unwrap();
        let args = run_args("sedimentation", &sets, p, 2.0, Path::new("/abs/sw"));
        assert_eq!(
            command_line("/opt/bin/stokesbed", &args),
            "/opt/bin/stokesbed run sedimentation --set mobile.random.count=20 --set st=10 --set gas.u=0.3 \
             --seed 2 --until 2 --out /abs/sw/points/st=10,gas.u=0.3,seed=2"
        );
        assert_eq!(shell_quote(r#"{"kind": "none"}"#), r#"'{"kind": "none"}'"#);
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn slurm_script_is_an_array_over_the_lines_of_jobs_txt() {
        let s = slurm_script(Path::new("/abs/sw"), 4);
        assert!(s.starts_with("#!/bin/bash\n"), "{s}");
        assert!(s.contains("\n#SBATCH --array=0-3\n"), "{s}");
        assert!(s.contains("#SBATCH --output=/abs/sw/slurm/%A_%a.out"), "{s}");
        assert!(s.contains(r#"line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" /abs/sw/jobs.txt)"#), "{s}");
        assert!(s.trim_end().ends_with(r#"eval "$line""#), "{s}");
        // #SBATCH lines come before the first command, or Slurm ignores them.
        let first_command = s.lines().position(|l| !l.starts_with('#')).unwrap();
        assert!(s.lines().skip(first_command).all(|l| !l.starts_with("#SBATCH")));
    }

    #[test]
    fn a_point_directory_is_finished_once_its_summary_reaches_until() {
        let dir = std::env::temp_dir().join(format!("stokesbed-finished-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(!is_finished(&dir, 2.0), "no summary");
        std::fs::write(dir.join("summary.json"), r#"{"t": 1.2}"#).unwrap();
        assert!(!is_finished(&dir, 2.0), "an interrupted run");
        std::fs::write(dir.join("summary.json"), r#"{"t": 2.0}"#).unwrap();
        assert!(is_finished(&dir, 2.0));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
