//! The fidelity panel's model: the measured error and cost of the selected fidelity,
//! read from the study embedded at build time (docs/accuracy/study.json, written by
//! `stokesbed study`), the automatic choice (the cheapest studied setting within an error target)
//! and the warning for an explicit stepper that will be refused. Pure Rust, tested natively.
use std::sync::OnceLock;
use stokesbed::integrate::{contact_lambda_max, rk4_stiffness, RK4_STABILITY_LIMIT as RK4_LIMIT};
use stokesbed::scene::{FarField, Fidelity, Stepper};
use stokesbed::study::{Cost, Measure, Row, StudyFile};

const STUDY_JSON: &str = include_str!("../../../docs/accuracy/study.json");

/// Far-field evaluations offered, as the study labels them.
pub const FAR_FIELDS: &[&str] =
    &["table 0.1", "table 0.25", "table 0.5", "direct 1e-4", "direct 1e-8", "direct 1e-12", "spectral 1e-6"];
/// Lubrication cutoffs offered (the study's).
pub const CUTOFFS: &[&str] = &["3", "4", "6", "8", "12"];

/// The embedded study, parsed once.
pub fn study() -> Result<&'static StudyFile, String> {
    static STUDY: OnceLock<Result<StudyFile, String>> = OnceLock::new();
    STUDY
        .get_or_init(|| serde_json::from_str(STUDY_JSON).map_err(|e| format!("embedded study.json: {e}")))
        .as_ref()
        .map_err(Clone::clone)
}

/// Parses a far-field label back (the core's `FarField::parse`).
pub fn parse_far_field(label: &str) -> Result<FarField, String> {
    FarField::parse(label).map_err(|e| e.to_string())
}

fn percent(x: f64) -> String {
    if x >= 0.01 {
        format!("{:.0} %", 100.0 * x)
    } else {
        format!("{x:.1e}")
    }
}

/// What rotating spheres change and cost, as measured (docs/ACCURACY.md §Rotation; the study's rows
/// are of translating spheres).
pub const ROTATION_MEASURED: &str = "Rotating spheres (the FT level, docs/ACCURACY.md §Rotation): U0 moves \
     15 % (sedimentation) and 20 % (bubbling) median; fluidized beds are livelier (kinetic energy \
     1.25–1.95×); the regime labels hold within seed scatter; a step costs 22× at 100 spheres \
     (dense). The rest is the translating setting's:\n";

/// What the panel says about `fidelity` at `dt`: the study's measured errors and native cost,
/// and this browser's cost when it has been measured (`wasm`, from "Measure cost here"); with
/// rotation, its measured change first, then the translating setting's figures.
pub fn summary(study: &StudyFile, fidelity: &Fidelity, dt: f64, wasm: &[Cost]) -> String {
    if fidelity.rotation {
        let translating = Fidelity { rotation: false, ..*fidelity };
        return format!("{ROTATION_MEASURED}{}", summary(study, &translating, dt, wasm));
    }
    let report = &study.report;
    let Some(row) = report.row_for(fidelity, dt) else {
        return "Not measured: the study varies one knob at a time from the default (docs/ACCURACY.md). \
                Pick a studied setting, or let \"Choose\" pick one for an error target."
            .into();
    };
    let mut out = format!("Measured setting “{}” ({}):\n", row.setting.label, row.setting.knob);
    if row.setting.knob == "reference" {
        out += "the reference itself: every error below is measured against it.\n";
    } else {
        out += &format!(
            "U0 error {} median, {} worst ({} with gas)\n",
            percent(row.terminal_velocity.median),
            percent(row.terminal_velocity.worst),
            percent(row.terminal_velocity_gas.median)
        );
        out += &match (row.trajectory, &row.trajectory_failure) {
            (Some(e), _) => format!("trajectory error {e:.3} radii RMS (t ≤ {})\n", report.config.trajectory_time),
            (None, Some(f)) => format!("trajectory run refused: {f}\n"),
            _ => String::new(),
        };
    }
    for (s, r) in row.stats.iter().zip(&report.reference.stats) {
        out += &match &s.failure {
            Some(f) => format!("{}: long run failed: {f}\n", s.scene),
            None => {
                let (dev, ci) = stokesbed::study::profile_deviation(s, r);
                let phi = if dev.is_finite() { format!(", φ(z) within {dev:.3} (±{ci:.3})") } else { String::new() };
                format!(
                    "{}: KE {} (ref. {}), h_cm {} (ref. {}){phi}\n",
                    s.scene, s.kinetic_energy, r.kinetic_energy, s.com_height, r.com_height
                )
            }
        };
    }
    out += &format!(
        "native cost {:.2} ms/step ({:.0} steps/s, {:.1} ms per t_p) on {}",
        row.ms_per_step,
        1e3 / row.ms_per_step,
        row.ms_per_time,
        study.machine
    );
    if let Some(c) = wasm.iter().find(|c| c.label == row.setting.label) {
        out += &match &c.failure {
            Some(f) => format!("\nthis browser: refused ({f})"),
            None => format!("\nthis browser (wasm): {:.2} ms/step, {:.0} steps/s", c.ms_per_step, c.steps_per_second),
        };
    }
    out
}

/// The cheapest studied setting whose error by `measure` is at most `target`.
pub fn choose(study: &StudyFile, measure: Measure, target: f64) -> Result<&Row, String> {
    if !(target.is_finite() && target > 0.0) {
        return Err(format!("the error target must be a positive number, got {target}"));
    }
    study.report.cheapest_within(measure, target).ok_or_else(|| {
        let best = study.report.rows.iter().filter_map(|r| r.error(measure)).fold(f64::INFINITY, f64::min);
        format!("no studied setting is within {target}; the most accurate reaches {best:.3}")
    })
}

/// Parses the measure select's value.
pub fn parse_measure(value: &str) -> Result<Measure, String> {
    serde_json::from_value(serde_json::Value::String(value.into()))
        .map_err(|_| format!("error measure must be trajectory or terminal-velocity, got {value:?}"))
}

/// A warning when the explicit RK4 stepper will be refused: it is stable only while
/// h·λ_max(R)/St < 2.785, and lubrication makes λ_max ≈ 1/(2ξ) per contact (ξ ≥ ξ_min).
pub fn stepper_warning(fidelity: &Fidelity, dt: f64, st: f64) -> Option<String> {
    if fidelity.stepper != Stepper::Rk4 {
        return None;
    }
    // A lone sphere's relaxation rate: 1 for its translation, (4/3)/(2/5) = 10/3 for its spin.
    let lone = if fidelity.rotation { 10.0 / 3.0 } else { 1.0 };
    let ratio = rk4_stiffness(dt, lone, st);
    let contact = contact_lambda_max(fidelity.xi_min);
    let at_contact = rk4_stiffness(dt, contact, st);
    if ratio >= RK4_LIMIT {
        Some(format!(
            "RK4 is explicit and unstable here even without contacts: dt·λ/St = {ratio:.3} ≥ {RK4_LIMIT} \
             (λ = 1 for a lone sphere's translation, 10/3 for its spin). \
             Each step will be refused; use backward Euler or the exponential stepper, or a smaller dt."
        ))
    } else if at_contact >= RK4_LIMIT {
        Some(format!(
            "RK4 is explicit: stable only while dt·λ_max(R)/St < {RK4_LIMIT}. Near contact λ_max reaches \
             1/(2ξ_min) = {contact:.0} per contact, i.e. dt·λ_max/St ≈ {at_contact:.0} here, so steps are refused \
             once spheres touch (the run pauses with the reason). Backward Euler and the exponential step are \
             unconditionally stable."
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokesbed::scene::Hydrodynamics;

    #[test]
    fn rotation_says_its_measured_change_then_the_translating_settings() {
        let s = study().unwrap();
        let text = summary(s, &Fidelity { rotation: true, ..Fidelity::default() }, 0.1, &[]);
        assert!(text.starts_with(ROTATION_MEASURED) && text.contains("“default”"), "{text}");
    }

    #[test]
    fn embedded_study_parses_and_covers_the_default() {
        let s = study().unwrap();
        let text = summary(s, &Fidelity::default(), 0.1, &[]);
        assert!(text.contains("“default”") && text.contains("U0 error") && text.contains("ms/step"), "{text}");
        // Every offered far field and cutoff is a studied setting (one knob from the default), but
        // the spectral sum: the study predates it (tests/core/iterative.rs measures its U0 error).
        for label in FAR_FIELDS {
            let f = Fidelity { far_field: parse_far_field(label).unwrap(), ..Fidelity::default() };
            let spectral = label.starts_with("spectral");
            assert_eq!(summary(s, &f, 0.1, &[]).starts_with("Measured"), !spectral, "{label}");
            assert_eq!(&f.far_field.label(), label);
        }
        for c in CUTOFFS {
            let f = Fidelity { lubrication_cutoff: c.parse().unwrap(), ..Fidelity::default() };
            assert!(summary(s, &f, 0.1, &[]).starts_with("Measured"), "cutoff {c}");
        }
        let off = Fidelity { hydrodynamics: Hydrodynamics::FarField, lubrication_cutoff: 6.0, ..Fidelity::default() };
        assert!(summary(s, &off, 0.1, &[]).starts_with("Not measured"));
    }

    #[test]
    fn choice_meets_the_target_at_least_cost() {
        let s = study().unwrap();
        for target in [0.01, 0.1, 0.5, 1.0] {
            let Ok(row) = choose(s, Measure::Trajectory, target) else { continue };
            assert!(row.trajectory.unwrap() <= target);
            for other in &s.report.rows {
                if other.trajectory.is_some_and(|e| e <= target) && other.ms_per_time.is_finite() {
                    assert!(
                        row.ms_per_time <= other.ms_per_time,
                        "{} beats {}",
                        other.setting.label,
                        row.setting.label
                    );
                }
            }
        }
        assert!(choose(s, Measure::Trajectory, 1e-9).unwrap_err().contains("no studied setting"));
        assert!(choose(s, Measure::TerminalVelocity, -1.0).is_err());
        assert_eq!(parse_measure("terminal-velocity"), Ok(Measure::TerminalVelocity));
        assert!(parse_measure("speed").is_err());
    }

    #[test]
    fn rk4_warning_follows_the_stability_limit() {
        let rk4 = Fidelity { stepper: Stepper::Rk4, ..Fidelity::default() };
        assert!(stepper_warning(&Fidelity::default(), 0.1, 0.01).is_none());
        assert!(stepper_warning(&rk4, 0.1, 0.01).unwrap().contains("even without contacts"));
        assert!(stepper_warning(&rk4, 0.1, 10.0).unwrap().contains("once spheres touch"));
        // dt/St = 1e-4: 0.5 at a contact at ξ_min = 1e-4, below 2.785.
        assert!(stepper_warning(&rk4, 0.1, 1000.0).is_none());
        // A spin relaxes 10/3 as fast as a translation: stiffer with rotation on.
        let spinning = Fidelity { rotation: true, ..rk4 };
        assert!(!stepper_warning(&rk4, 0.1, 0.1).unwrap().contains("even without contacts"));
        assert!(stepper_warning(&spinning, 0.1, 0.1).unwrap().contains("even without contacts"));
        assert!(parse_far_field("table").is_err() && parse_far_field("direct -1").is_err());
    }
}
