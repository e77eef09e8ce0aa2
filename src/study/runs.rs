//! The study's runs: terminal velocities of random placements, short trajectories and long-run
//! statistics of every setting against the reference, and the Pareto front of error against cost.
use super::{apply, Estimate, Report, Row, SceneStats, Setting, Spread, StudyConfig, PROFILE_BIN};
use crate::error::Result;
use crate::hydro::resistance::{Hydro, HydroConfig};
use crate::scene::{FarField, Scene, Stepper};
use crate::stats::profile::{profile, ProfileMode};
use crate::stats::Welford;
use crate::Simulation;

impl Setting {
    fn hydro_config(&self) -> HydroConfig {
        HydroConfig::from(&self.fidelity)
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Measure;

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
    }
}
