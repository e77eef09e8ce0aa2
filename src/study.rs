//! Speed against accuracy (issue 6): every fidelity knob of MODEL.md varied one at a time from the
//! default, measured against a reference (full SD, direct Ewald at 1e-12, the widest lubrication
//! cutoff, the exact exponential stepper of MODEL.md "Time integration", a small dt). The clock is a
//! callback (`now_ms`), so the library never touches `std::time` (it panics on wasm32), and the
//! page's worker runs [`cost`] with its own clock to measure the wasm cost of every setting.
use crate::error::Result;
use crate::hydro::resistance::{Hydro, HydroConfig};
use crate::scene::{FarField, Fidelity, Hydrodynamics, Scene, Stepper};
use crate::stats::profile::{profile, ProfileMode};
use crate::stats::Welford;
use crate::Simulation;
use serde::{Deserialize, Serialize};

/// Lubrication cutoff of the reference. U0 converges slowly in the cutoff c (the pair corrections
/// R2B − R2B∞ of the many spheres and y-images within c add up; measured ≈ 8/c² relative), so the
/// reference takes the widest cutoff the study can afford and ACCURACY.md states what is left.
pub const REFERENCE_CUTOFF: f64 = 12.0;
/// Cutoffs studied.
pub const CUTOFFS: [f64; 5] = [3.0, 4.0, 6.0, 8.0, 12.0];
/// Height of the bins of the volume-fraction profile in the long-run statistics (radii).
pub const PROFILE_BIN: f64 = 5.0;

/// f64 fields that may be NaN (a failed run, a single seed's CI) travel as JSON null (what
/// serde_json writes for NaN) and come back as NaN, so study.json and worker messages round-trip.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// One point of the study: a fidelity and a time step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// The knob varied from the default (`default`, `tier`, `far-field`, `cutoff`, `stepper`, `dt`).
    pub knob: String,
    pub label: String,
    pub fidelity: Fidelity,
    pub dt: f64,
}

impl Setting {
    /// The shipped default (scene presets): full SD, table 0.25, cutoff 4, thesis stepper, dt 0.1.
    pub fn default_setting() -> Setting {
        Setting { knob: "default".into(), label: "default".into(), fidelity: Fidelity::default(), dt: 0.1 }
    }

    /// The reference: full SD, direct Ewald at 1e-12, cutoff [`REFERENCE_CUTOFF`], exponential
    /// stepper, dt 0.01.
    pub fn reference() -> Setting {
        let fidelity = Fidelity {
            hydrodynamics: Hydrodynamics::Full,
            far_field: FarField::Direct { tolerance: 1e-12 },
            lubrication_cutoff: REFERENCE_CUTOFF,
            stepper: Stepper::Exponential,
            ..Fidelity::default()
        };
        Setting { knob: "reference".into(), label: "reference".into(), fidelity, dt: 0.01 }
    }

    fn hydro_config(&self) -> HydroConfig {
        HydroConfig::from(&self.fidelity)
    }
}

fn stepper_name(s: Stepper) -> &'static str {
    match s {
        Stepper::ThesisExponential => "thesis-exponential",
        Stepper::BackwardEuler => "backward-euler",
        Stepper::Exponential => "exponential",
        Stepper::Rk4 => "rk4",
    }
}

/// The settings studied: the default, then each knob varied alone over its values.
pub fn settings() -> Vec<Setting> {
    let base = Setting::default_setting();
    let mut out = vec![base.clone()];
    let mut push = |knob: &str, label: String, f: &dyn Fn(&mut Setting)| {
        let mut s = base.clone();
        f(&mut s);
        if s.fidelity != base.fidelity || s.dt != base.dt {
            out.push(Setting { knob: knob.into(), label, ..s });
        }
    };
    for (tier, name) in [(Hydrodynamics::FreeDraining, "free-draining"), (Hydrodynamics::FarField, "far-field")] {
        push("tier", name.into(), &|s| s.fidelity.hydrodynamics = tier);
    }
    for tolerance in [1e-12, 1e-8, 1e-4] {
        let far_field = FarField::Direct { tolerance };
        push("far-field", far_field.label(), &|s| s.fidelity.far_field = far_field);
    }
    for spacing in [0.1, 0.25, 0.5] {
        let far_field = FarField::Table { spacing };
        push("far-field", far_field.label(), &|s| s.fidelity.far_field = far_field);
    }
    for cutoff in CUTOFFS {
        push("cutoff", format!("cutoff {cutoff}"), &|s| s.fidelity.lubrication_cutoff = cutoff);
    }
    for stepper in [Stepper::BackwardEuler, Stepper::Exponential, Stepper::Rk4] {
        push("stepper", stepper_name(stepper).into(), &|s| s.fidelity.stepper = stepper);
    }
    for dt in [0.01, 0.05, 0.2] {
        push("dt", format!("dt {dt}"), &|s| s.dt = dt);
    }
    out
}

/// Sizes of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyConfig {
    /// Random configurations (sedimentation and bubbling presets) for the terminal-velocity errors.
    pub configurations: usize,
    /// Seeds of the short-time trajectory comparison (sedimentation preset).
    pub trajectory_seeds: usize,
    /// Trajectories are compared at t = 1, 2, …, `trajectory_time`.
    pub trajectory_time: f64,
    /// Scenes of the long-run statistics.
    pub scenes: Vec<String>,
    pub stats_seeds: usize,
    /// Length of each long run and the initial part left out of the means.
    pub stats_time: f64,
    pub stats_warmup: f64,
    /// Time step of the long-run reference (which also uses the pair table: see [`run`]).
    pub stats_reference_dt: f64,
}

impl StudyConfig {
    pub fn full() -> StudyConfig {
        StudyConfig {
            configurations: 40,
            trajectory_seeds: 3,
            trajectory_time: 5.0,
            scenes: vec!["sedimentation".into(), "bubbling".into()],
            stats_seeds: 3,
            stats_time: 200.0,
            stats_warmup: 50.0,
            stats_reference_dt: 0.05,
        }
    }

    /// A fast pass: fewer configurations and seeds, shorter runs.
    pub fn quick() -> StudyConfig {
        StudyConfig {
            configurations: 8,
            trajectory_seeds: 1,
            trajectory_time: 3.0,
            stats_seeds: 2,
            stats_time: 20.0,
            stats_warmup: 5.0,
            ..StudyConfig::full()
        }
    }
}

/// Median and worst of a set of relative errors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    #[serde(with = "nan_as_null")]
    pub median: f64,
    #[serde(with = "nan_as_null")]
    pub worst: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Spread {
        if v.is_empty() {
            return Spread { median: f64::NAN, worst: f64::NAN };
        }
        v.sort_by(f64::total_cmp);
        let m = v.len() / 2;
        let median = if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) };
        Spread { median, worst: v[v.len() - 1] }
    }
}

/// Mean over seeds with a 95 % confidence half-width (Student t).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    #[serde(with = "nan_as_null")]
    pub mean: f64,
    #[serde(with = "nan_as_null")]
    pub ci95: f64,
}

impl Estimate {
    fn of(values: &[f64]) -> Estimate {
        let mut w = Welford::new();
        values.iter().for_each(|&v| w.push(v));
        let n = values.len();
        if n < 2 {
            return Estimate { mean: w.mean(), ci95: f64::NAN };
        }
        // Two-sided 95 % Student t for n − 1 degrees of freedom.
        const T95: [f64; 10] = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228];
        let t = T95.get(n - 2).copied().unwrap_or(1.96);
        let sample_std = (w.variance() * n as f64 / (n - 1) as f64).sqrt();
        Estimate { mean: w.mean(), ci95: t * sample_std / (n as f64).sqrt() }
    }
}

/// Long-run statistics of one scene.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneStats {
    pub scene: String,
    /// Mean kinetic energy per sphere and mean centre-of-mass height over [warm-up, end].
    pub kinetic_energy: Estimate,
    pub com_height: Estimate,
    /// Mean volume-fraction profile over [warm-up, end], bins of [`PROFILE_BIN`] from z = 0
    /// (exact sphere–slab volumes, stats/profile.rs), one estimate per bin over the seeds.
    #[serde(default)]
    pub volume_fraction: Vec<Estimate>,
    /// Why a run stopped early (an RK4 refusal, a blow-up), if one did.
    pub failure: Option<String>,
}

/// Everything measured for one setting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub setting: Setting,
    /// Relative 2-norm error of the terminal velocities U0 over all mobile spheres: random
    /// placements of the sedimentation preset (no gas), and of the bubbling preset (u* = 0.2, where
    /// the bed is near fluidisation and |U0| is small, so relative errors are larger).
    pub terminal_velocity: Spread,
    pub terminal_velocity_gas: Spread,
    /// Largest RMS centre deviation (radii) over t = 1 … trajectory_time, worst seed.
    pub trajectory: Option<f64>,
    pub trajectory_failure: Option<String>,
    pub stats: Vec<SceneStats>,
    /// Native cost: mean wall time per step, and per unit of simulated time (ms / t_p).
    #[serde(with = "nan_as_null")]
    pub ms_per_step: f64,
    #[serde(with = "nan_as_null")]
    pub ms_per_time: f64,
    /// On the Pareto front of (ms per time unit, trajectory error).
    pub pareto: bool,
}

/// The whole study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub config: StudyConfig,
    pub reference: Row,
    pub rows: Vec<Row>,
}

/// Runs `scene` under `setting` to `t_end`, calling `each` after every step; returns the step count
/// and total step time, or the error that stopped it.
fn timed_run(
    sim: &mut Simulation,
    t_end: f64,
    now_ms: &dyn Fn() -> f64,
    each: &mut dyn FnMut(&Simulation),
) -> std::result::Result<(u64, f64), String> {
    let (mut steps, mut ms) = (0u64, 0.0);
    while sim.time() < t_end - 1e-9 {
        let t0 = now_ms();
        sim.step().map_err(|e| format!("t = {:.2}: {e}", sim.time()))?;
        ms += now_ms() - t0;
        steps += 1;
        each(sim);
    }
    Ok((steps, ms))
}

fn apply(scene: &Scene, setting: &Setting) -> Scene {
    Scene { fidelity: setting.fidelity, dt: setting.dt, ..scene.clone() }
}

/// RMS minimum-image distance between two sets of centres.
fn rms_deviation(scene: &Scene, a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let cell = crate::Cell { l: scene.cell };
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(p, q)| {
            let d = cell.separation(*p, *q);
            d[0] * d[0] + d[1] * d[1]
        })
        .sum();
    (sum / a.len().max(1) as f64).sqrt()
}

/// Positions at t = 1, 2, …, `t_end` (integer times are multiples of every dt studied).
fn trajectory(scene: &Scene, t_end: f64, now_ms: &dyn Fn() -> f64) -> std::result::Result<Vec<Vec<[f64; 2]>>, String> {
    let mut sim = Simulation::new(scene).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for k in 1..=(t_end.round() as usize) {
        timed_run(&mut sim, k as f64, now_ms, &mut |_| {})?;
        out.push(sim.positions().to_vec());
    }
    Ok(out)
}

/// Terminal velocities of every configuration under `config`.
fn terminal_velocities(config: HydroConfig, scenes: &[Scene]) -> Result<Vec<Vec<[f64; 2]>>> {
    let hydro = Hydro::new(crate::Cell::new(scenes[0].cell)?, config)?;
    scenes
        .iter()
        .map(|s| {
            let (pos, _) = s.initial_state()?;
            hydro.solve(&pos, &s.fixed, &vec![[0.0, -1.0]; pos.len()], &s.gas)
        })
        .collect()
}

fn relative_error(u: &[[f64; 2]], reference: &[[f64; 2]]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, b) in u.iter().zip(reference) {
        num += (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        den += b[0] * b[0] + b[1] * b[1];
    }
    (num / den).sqrt()
}

/// Long runs of one scene over seeds: per-seed means after the warm-up, and the step cost.
fn long_runs(
    base: &Scene,
    setting: &Setting,
    config: &StudyConfig,
    now_ms: &dyn Fn() -> f64,
    cost: &mut (u64, f64),
) -> SceneStats {
    let (mut ke, mut com, mut failure) = (Vec::new(), Vec::new(), None);
    let bins = ((base.cell[2] / PROFILE_BIN).round() as usize).max(1);
    let mut profiles: Vec<Vec<f64>> = Vec::new();
    for seed in 0..config.stats_seeds as u64 {
        let scene = Scene { seed: base.seed + seed, ..apply(base, setting) };
        let (mut k, mut h) = (Welford::new(), Welford::new());
        let (mut phi, mut samples) = (vec![0.0; bins], 0usize);
        let outcome = Simulation::new(&scene).map_err(|e| e.to_string()).and_then(|mut sim| {
            timed_run(&mut sim, config.stats_time, now_ms, &mut |sim| {
                if sim.time() >= config.stats_warmup - 1e-9 {
                    let s = sim.sample();
                    k.push(s.kinetic_energy);
                    h.push(s.com_height);
                    let p = profile(sim.positions(), sim.scene().cell, bins, ProfileMode::Slab);
                    phi.iter_mut().zip(p).for_each(|(a, b)| *a += b);
                    samples += 1;
                }
            })
        });
        match outcome {
            Ok((steps, ms)) => {
                (cost.0, cost.1) = (cost.0 + steps, cost.1 + ms);
                ke.push(k.mean());
                com.push(h.mean());
                profiles.push(phi.iter().map(|v| v / samples.max(1) as f64).collect());
            }
            Err(e) => {
                failure = Some(format!("seed {}: {e}", scene.seed));
                break;
            }
        }
    }
    let volume_fraction = (0..bins).map(|b| Estimate::of(&profiles.iter().map(|p| p[b]).collect::<Vec<_>>())).collect();
    SceneStats {
        scene: base.name.clone(),
        kinetic_energy: Estimate::of(&ke),
        com_height: Estimate::of(&com),
        volume_fraction,
        failure,
    }
}

/// Measures every setting (and the reference) and marks the Pareto front. `progress` receives a
/// line per finished setting.
pub fn run(
    config: &StudyConfig,
    settings: &[Setting],
    now_ms: &dyn Fn() -> f64,
    progress: &mut dyn FnMut(&str),
) -> Result<Report> {
    let reference = Setting::reference();
    // Terminal velocities: random placements of two presets (seeds 1000 + k).
    let placements = |name: &str| -> Result<Vec<Scene>> {
        let base = Scene::preset(name)?;
        Ok((0..config.configurations as u64).map(|k| Scene { seed: 1000 + k, ..base.clone() }).collect())
    };
    let (configurations, configurations_gas) = (placements("sedimentation")?, placements("bubbling")?);
    let u_ref = terminal_velocities(reference.hydro_config(), &configurations)?;
    let u_ref_gas = terminal_velocities(reference.hydro_config(), &configurations_gas)?;
    progress("reference terminal velocities done");
    let sedimentation = Scene::preset("sedimentation")?;
    let traj_scenes: Vec<Scene> =
        (0..config.trajectory_seeds as u64).map(|k| Scene { seed: 1 + k, ..sedimentation.clone() }).collect();
    let traj_ref = traj_scenes
        .iter()
        .map(|s| trajectory(&apply(s, &reference), config.trajectory_time, now_ms))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| crate::Error::invalid("reference", e))?;
    progress("reference trajectories done");
    let scenes = config.scenes.iter().map(|n| Scene::preset(n)).collect::<Result<Vec<_>>>()?;

    let measure = |setting: &Setting, stats_setting: &Setting| -> Result<Row> {
        let u = terminal_velocities(setting.hydro_config(), &configurations)?;
        let terminal_velocity = Spread::of(u.iter().zip(&u_ref).map(|(a, b)| relative_error(a, b)).collect());
        let u = terminal_velocities(setting.hydro_config(), &configurations_gas)?;
        let terminal_velocity_gas = Spread::of(u.iter().zip(&u_ref_gas).map(|(a, b)| relative_error(a, b)).collect());
        let (mut trajectory_error, mut trajectory_failure) = (Some(0.0f64), None);
        for (scene, reference) in traj_scenes.iter().zip(&traj_ref) {
            match trajectory(&apply(scene, setting), config.trajectory_time, now_ms) {
                Ok(path) => {
                    let worst = path.iter().zip(reference).map(|(a, b)| rms_deviation(scene, a, b)).fold(0.0, f64::max);
                    trajectory_error = trajectory_error.map(|e| e.max(worst));
                }
                Err(e) => {
                    (trajectory_error, trajectory_failure) = (None, Some(format!("seed {}: {e}", scene.seed)));
                    break;
                }
            }
        }
        let mut cost = (0u64, 0.0);
        let stats = scenes.iter().map(|s| long_runs(s, stats_setting, config, now_ms, &mut cost)).collect();
        let ms_per_step = if cost.0 > 0 { cost.1 / cost.0 as f64 } else { f64::NAN };
        Ok(Row {
            setting: setting.clone(),
            terminal_velocity,
            terminal_velocity_gas,
            trajectory: trajectory_error,
            trajectory_failure,
            stats,
            ms_per_step,
            ms_per_time: ms_per_step / stats_setting.dt,
            pareto: false,
        })
    };
    // The long runs of the reference use the pair table (its U0 error, measured above, is ~1e-6,
    // far below the statistical spread), backward Euler (unconditionally stable, within 0.01 radii
    // of the exponential step's trajectories) and dt = `stats_reference_dt`: the exponential step
    // with direct Ewald at dt 0.01 would cost ~40 ms × 20 000 steps per run.
    let mut stats_reference = Setting { dt: config.stats_reference_dt, ..reference.clone() };
    stats_reference.fidelity.far_field = FarField::default();
    stats_reference.fidelity.stepper = Stepper::BackwardEuler;
    let reference_row = measure(&reference, &stats_reference)?;
    progress(&format!("reference: {:.2} ms/step", reference_row.ms_per_step));
    let mut rows = Vec::new();
    for setting in settings {
        let row = measure(setting, setting)?;
        progress(&format!(
            "{}: U0 median {:.2e}, trajectory {:?}, {:.2} ms/step",
            setting.label, row.terminal_velocity.median, row.trajectory, row.ms_per_step
        ));
        rows.push(row);
    }
    mark_pareto(&mut rows);
    Ok(Report { config: config.clone(), reference: reference_row, rows })
}

/// A row is on the front when no other row is at least as cheap and as accurate, and better in one.
fn mark_pareto(rows: &mut [Row]) {
    let points: Vec<Option<(f64, f64)>> =
        rows.iter().map(|r| r.trajectory.filter(|_| r.ms_per_time.is_finite()).map(|e| (r.ms_per_time, e))).collect();
    for (i, row) in rows.iter_mut().enumerate() {
        row.pareto = points[i]
            .is_some_and(|(c, e)| !points.iter().flatten().any(|&(c2, e2)| c2 <= c && e2 <= e && (c2 < c || e2 < e)));
    }
}

/// `mean ± ci95` to three decimals (the mean alone when there is no interval).
impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.ci95.is_finite() {
            write!(f, "{:.3} ± {:.3}", self.mean, self.ci95)
        } else {
            write!(f, "{:.3}", self.mean)
        }
    }
}

/// Largest difference over the bins between two mean volume-fraction profiles, and the largest
/// combined 95 % half-width √(ci² + ci_ref²) (NaN when a run failed or the bins differ).
pub fn profile_deviation(a: &SceneStats, reference: &SceneStats) -> (f64, f64) {
    if a.failure.is_some() || a.volume_fraction.is_empty() || a.volume_fraction.len() != reference.volume_fraction.len()
    {
        return (f64::NAN, f64::NAN);
    }
    a.volume_fraction.iter().zip(&reference.volume_fraction).fold((0.0, 0.0), |(d, c), (x, r)| {
        let ci = (x.ci95.powi(2) + r.ci95.powi(2)).sqrt();
        (f64::max(d, (x.mean - r.mean).abs()), if ci.is_finite() { f64::max(c, ci) } else { c })
    })
}

fn stats_cells(row: &Row, reference: &Row) -> Vec<String> {
    row.stats
        .iter()
        .zip(&reference.stats)
        .flat_map(|(s, r)| match &s.failure {
            Some(_) => vec!["fails".to_string(); 3],
            None => {
                let (dev, ci) = profile_deviation(s, r);
                vec![s.kinetic_energy.to_string(), s.com_height.to_string(), format!("{dev:.3} (±{ci:.3})")]
            }
        })
        .collect()
}

impl Report {
    fn all_rows(&self) -> impl Iterator<Item = &Row> {
        std::iter::once(&self.reference).chain(&self.rows)
    }

    /// The table as markdown: one line per setting, the reference first.
    pub fn to_markdown(&self) -> String {
        let mut head = vec!["knob", "setting", "U0 err median", "U0 err worst", "U0 err, gas", "traj. err (t ≤ T)"]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
        for s in &self.config.scenes {
            head.push(format!("{s} KE"));
            head.push(format!("{s} h_cm"));
            head.push(format!("{s} φ(z) dev"));
        }
        head.extend(["ms/step".into(), "steps/s".into(), "ms per t_p".into(), "Pareto".into()]);
        let mut out = format!("| {} |\n|{}\n", head.join(" | "), "---|".repeat(head.len()));
        for r in self.all_rows() {
            let traj = match (&r.trajectory, &r.trajectory_failure) {
                (Some(e), _) => format!("{e:.3}"),
                (None, Some(_)) => "refused".into(),
                _ => "–".into(),
            };
            let mut cells = vec![
                r.setting.knob.clone(),
                r.setting.label.clone(),
                format!("{:.1e}", r.terminal_velocity.median),
                format!("{:.1e}", r.terminal_velocity.worst),
                format!("{:.1e} / {:.1e}", r.terminal_velocity_gas.median, r.terminal_velocity_gas.worst),
                traj,
            ];
            cells.extend(stats_cells(r, &self.reference));
            cells.push(format!("{:.2}", r.ms_per_step));
            cells.push(format!("{:.0}", 1e3 / r.ms_per_step));
            cells.push(format!("{:.1}", r.ms_per_time));
            cells.push(if r.pareto { "●".into() } else { String::new() });
            out += &format!("| {} |\n", cells.join(" | "));
        }
        let failures: Vec<String> = self
            .all_rows()
            .flat_map(|r| {
                let traj = r.trajectory_failure.iter().map(move |f| format!("- {} (trajectory): {f}", r.setting.label));
                let stats = r.stats.iter().filter_map(move |s| {
                    s.failure.as_ref().map(|f| format!("- {} ({}): {f}", r.setting.label, s.scene))
                });
                traj.chain(stats)
            })
            .collect();
        if !failures.is_empty() {
            out += &format!("\nRuns that stopped:\n{}\n", failures.join("\n"));
        }
        out
    }

    /// The table as CSV (one line per setting, the reference first).
    pub fn to_csv(&self) -> String {
        let mut head = vec![
            "knob",
            "setting",
            "u0_err_median",
            "u0_err_worst",
            "u0_gas_err_median",
            "u0_gas_err_worst",
            "trajectory_err",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        for s in &self.config.scenes {
            for q in ["ke_mean", "ke_ci95", "com_mean", "com_ci95", "phi_dev", "phi_dev_ci95"] {
                head.push(format!("{s}_{q}"));
            }
        }
        head.extend(["ms_per_step".into(), "steps_per_second".into(), "ms_per_time".into(), "pareto".into()]);
        let mut out = head.join(",") + "\n";
        for r in self.all_rows() {
            let mut cells = vec![
                r.setting.knob.clone(),
                r.setting.label.clone(),
                r.terminal_velocity.median.to_string(),
                r.terminal_velocity.worst.to_string(),
                r.terminal_velocity_gas.median.to_string(),
                r.terminal_velocity_gas.worst.to_string(),
                r.trajectory.map_or("".into(), |e| e.to_string()),
            ];
            for (s, reference) in r.stats.iter().zip(&self.reference.stats) {
                let ok = s.failure.is_none();
                let (dev, ci) = profile_deviation(s, reference);
                for v in [s.kinetic_energy.mean, s.kinetic_energy.ci95, s.com_height.mean, s.com_height.ci95, dev, ci] {
                    cells.push(if ok { v.to_string() } else { String::new() });
                }
            }
            cells.extend([
                r.ms_per_step.to_string(),
                (1e3 / r.ms_per_step).to_string(),
                r.ms_per_time.to_string(),
                r.pareto.to_string(),
            ]);
            out += &(cells.join(",") + "\n");
        }
        out
    }

    /// The cheapest setting (native ms per simulated time) whose error by `measure` is at most
    /// `target`; settings whose runs failed are never chosen.
    pub fn cheapest_within(&self, measure: Measure, target: f64) -> Option<&Row> {
        self.rows
            .iter()
            .filter(|r| r.error(measure).is_some_and(|e| e <= target) && r.ms_per_time.is_finite())
            .min_by(|a, b| a.ms_per_time.total_cmp(&b.ms_per_time))
    }

    /// The studied row with this fidelity and time step (the reference included); dt is compared
    /// to 1e-9 relative, since the page's log slider rounds.
    pub fn row_for(&self, fidelity: &Fidelity, dt: f64) -> Option<&Row> {
        self.all_rows().find(|r| r.setting.fidelity == *fidelity && (r.setting.dt - dt).abs() <= 1e-9 * dt)
    }
}

/// The error axis of an automatic choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    /// Largest RMS centre deviation from the reference for t ≤ 5 (radii).
    Trajectory,
    /// Median relative 2-norm error of the terminal velocities U0.
    TerminalVelocity,
}

impl Row {
    /// This row's error by `measure`; None when its trajectory run was refused.
    pub fn error(&self, measure: Measure) -> Option<f64> {
        match measure {
            Measure::Trajectory => self.trajectory,
            Measure::TerminalVelocity => Some(self.terminal_velocity.median).filter(|e| e.is_finite()),
        }
    }
}

/// What `stokesbed study` writes to study.json (and the page embeds from docs/accuracy/).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyFile {
    pub machine: String,
    pub report: Report,
}

/// Scene, untimed warm-up steps and timed steps of [`cost`] (the CLI's `study --cost` and the page).
pub const COST_SCENE: &str = "bubbling";
pub const COST_WARMUP: usize = 5;
pub const COST_STEPS: usize = 20;

/// Cost of one setting measured by [`cost`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    pub label: String,
    #[serde(with = "nan_as_null")]
    pub ms_per_step: f64,
    #[serde(with = "nan_as_null")]
    pub steps_per_second: f64,
    /// ms per unit of simulated time (ms/step ÷ dt).
    #[serde(with = "nan_as_null")]
    pub ms_per_time: f64,
    /// Why the run stopped (an RK4 refusal), if it did.
    pub failure: Option<String>,
}

impl Cost {
    /// Column names of [`Cost::line`].
    pub const HEADER: &'static str = "setting           ms/step   steps/s  ms per t_p";

    /// One table line; a failed run shows its reason.
    pub fn line(&self) -> String {
        match &self.failure {
            Some(f) => format!("{:<16} refused: {f}", self.label),
            None => format!(
                "{:<16} {:>8.3} {:>9.0} {:>11.1}",
                self.label, self.ms_per_step, self.steps_per_second, self.ms_per_time
            ),
        }
    }
}

/// Times `steps` steps of `scene` under every setting, after `warmup` untimed steps (set-up of the
/// pair table and the first collisions excluded). The same code runs natively and in the page's
/// worker, so its figures compare the two as ratios.
pub fn cost(
    scene: &Scene,
    settings: &[Setting],
    warmup: usize,
    steps: usize,
    now_ms: &dyn Fn() -> f64,
    progress: &mut dyn FnMut(&Cost),
) -> Vec<Cost> {
    settings
        .iter()
        .map(|setting| {
            let outcome = Simulation::new(&apply(scene, setting)).map_err(|e| e.to_string()).and_then(|mut sim| {
                for _ in 0..warmup {
                    sim.step().map_err(|e| e.to_string())?;
                }
                let t0 = now_ms();
                for _ in 0..steps {
                    sim.step().map_err(|e| e.to_string())?;
                }
                Ok((now_ms() - t0) / steps.max(1) as f64)
            });
            let (ms, failure) = match outcome {
                Ok(ms) => (ms, None),
                Err(e) => (f64::NAN, Some(e)),
            };
            let c = Cost {
                label: setting.label.clone(),
                ms_per_step: ms,
                steps_per_second: 1e3 / ms,
                ms_per_time: ms / setting.dt,
                failure,
            };
            progress(&c);
            c
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_vary_one_knob_each_and_are_distinct() {
        let s = settings();
        assert_eq!(s[0], Setting::default_setting());
        assert_eq!(s.len(), 18);
        for (i, a) in s.iter().enumerate() {
            assert!(s[i + 1..].iter().all(|b| (a.fidelity, a.dt) != (b.fidelity, b.dt)), "{} repeated", a.label);
        }
    }

    #[test]
    fn spread_estimate_and_pareto() {
        let sp = Spread::of(vec![3.0, 1.0, 2.0, 10.0]);
        assert_eq!((sp.median, sp.worst), (2.5, 10.0));
        let e = Estimate::of(&[1.0, 2.0, 3.0]);
        // Sample std 1, t(2 dof) = 4.303: half-width 4.303 / √3.
        assert!((e.mean - 2.0).abs() < 1e-15 && (e.ci95 - 4.303 / 3f64.sqrt()).abs() < 1e-12);
        let row = |c: f64, err: Option<f64>| Row {
            setting: Setting::default_setting(),
            terminal_velocity: Spread::default(),
            terminal_velocity_gas: Spread::default(),
            trajectory: err,
            trajectory_failure: None,
            stats: vec![],
            ms_per_step: c,
            ms_per_time: c,
            pareto: false,
        };
        let mut rows = vec![row(1.0, Some(0.5)), row(2.0, Some(0.1)), row(3.0, Some(0.2)), row(0.5, None)];
        mark_pareto(&mut rows);
        assert_eq!(rows.iter().map(|r| r.pareto).collect::<Vec<_>>(), [true, true, false, false]);
        let report = Report { config: StudyConfig::quick(), reference: row(9.0, Some(0.0)), rows };
        assert_eq!(report.cheapest_within(Measure::Trajectory, 0.3).map(|r| r.ms_per_time), Some(2.0));
        assert!(report.cheapest_within(Measure::Trajectory, 0.01).is_none());
        // U0 errors are all 0 here: the cheapest row with a finite cost wins.
        assert_eq!(report.cheapest_within(Measure::TerminalVelocity, 0.0).map(|r| r.ms_per_time), Some(0.5));
        assert_eq!(report.to_csv().lines().count(), 6); // header, reference, 4 rows
                                                        // NaN (a failed run) survives JSON as null.
        let json = serde_json::to_string(&report).unwrap();
        let back: Report = serde_json::from_str(&json).unwrap();
        assert!(back.rows[3].trajectory.is_none() && back.reference.ms_per_step == 9.0);
        let failed = Cost {
            label: "rk4".into(),
            ms_per_step: f64::NAN,
            steps_per_second: f64::NAN,
            ms_per_time: f64::NAN,
            failure: Some("refused".into()),
        };
        let back: Cost = serde_json::from_str(&serde_json::to_string(&failed).unwrap()).unwrap();
        assert!(back.ms_per_step.is_nan() && back.failure.is_some());
    }
}
