//! Speed against accuracy: every fidelity knob of docs/MODEL.md varied one at a time from the
//! default, measured against a reference (full SD, direct Ewald at 1e-12, the widest lubrication
//! cutoff, the exact exponential stepper of docs/MODEL.md §Time integration, a small dt). The clock is a
//! callback (`now_ms`), so the library never touches `std::time` (it panics on wasm32), and the
//! page's worker runs [`cost`] with its own clock to measure the wasm cost of every setting.
//!
//! What the page runs is here and always built: the settings, the report's data types (the page
//! deserialises docs/accuracy/study.json) and their queries, and [`cost`] (cost.rs). The analysis
//! is behind the `analysis` feature (on by default and with `cli`, off in the page's wasm): the
//! study's runs ([`run`], runs.rs), the Student-t estimates (student.rs) and the markdown and CSV
//! tables (report.rs).
use crate::scene::{FarField, Fidelity, Hydrodynamics, Scene, Stepper};
use serde::{Deserialize, Serialize};

mod cost;
#[cfg(feature = "analysis")]
mod report;
#[cfg(feature = "analysis")]
mod runs;
#[cfg(feature = "analysis")]
mod student;

pub use self::cost::{cost, Cost, COST_SCENE, COST_STEPS, COST_WARMUP};
#[cfg(feature = "analysis")]
pub use runs::run;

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
    /// The shipped default (scene presets): full SD, table 0.25, cutoff 4, backward Euler, dt 0.1.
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
    for tier in [Hydrodynamics::FreeDraining, Hydrodynamics::FarField] {
        push("tier", tier.name().into(), &|s| s.fidelity.hydrodynamics = tier);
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
    for stepper in Stepper::ALL {
        push("stepper", stepper.name().into(), &|s| s.fidelity.stepper = stepper);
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

/// Mean over seeds with a 95 % confidence half-width (Student t).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    #[serde(with = "nan_as_null")]
    pub mean: f64,
    #[serde(with = "nan_as_null")]
    pub ci95: f64,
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

fn apply(scene: &Scene, setting: &Setting) -> Scene {
    Scene { fidelity: setting.fidelity, dt: setting.dt, ..scene.clone() }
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

impl Report {
    fn all_rows(&self) -> impl Iterator<Item = &Row> {
        std::iter::once(&self.reference).chain(&self.rows)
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
        // The solver is not a studied knob: both solve the same equations (to its tolerance).
        let same =
            |f: &Fidelity| Fidelity { solver: fidelity.solver, solver_tolerance: fidelity.solver_tolerance, ..*f };
        self.all_rows().find(|r| same(&r.setting.fidelity) == *fidelity && (r.setting.dt - dt).abs() <= 1e-9 * dt)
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
}
