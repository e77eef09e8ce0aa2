//! The control panel's model: every slider's range and scale, and how a new value becomes a
//! change of the run (mid-run `Set`, a restart that needs confirming, or the speed). Pure Rust,
//! so the range checks are tested natively; `ui.rs` builds the DOM from [`SLIDERS`].
use crate::page::fidelity;
use crate::page::ids::Choice;
use crate::shared::protocol::MAX_STEPS_PER_FRAME;
use serde_json::json;
use std::collections::BTreeMap;
use stokesbed::parameters::{self, Parameter};
use stokesbed::scene::{CohesionSpec, Cohesive, Gas, Hydrodynamics, Mobile, Solver, Stepper};
use stokesbed::Scene;

/// How a control acts on the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Apply {
    /// Applies mid-run through `Set`.
    Live,
    /// Needs a new configuration: asks for confirmation, then restarts.
    Restart,
    /// Steps per frame.
    Budget,
}

stokesbed::closed_names! {
    /// A slider's identity; its name is the id stem of its elements (`range-st`, `in-st`).
    pub enum Control("control") {
        St = "st",
        U = "u",
        Width = "width",
        M = "m",
        N = "n",
        Sf0 = "sf0",
        Fmax = "fmax",
        Fraction = "fraction",
        Dt = "dt",
        Count = "count",
        L1 = "l1",
        L3 = "l3",
        Seed = "seed",
        Speed = "speed",
    }
}

/// A slider with typed numeric entry, over one of the core's parameters: the range a typed value
/// must be in, its unit, help and check are the core's (`stokesbed::parameters`), so the page
/// refuses a value with the same message as the CLI and the scene file.
#[derive(Clone, Copy, Debug)]
pub struct Slider {
    pub id: Control,
    pub label: &'static str,
    pub parameter: Parameter,
    /// The slider's travel, where it is narrower than the parameter's range (typed values may
    /// go beyond it, up to the range).
    pub travel: [f64; 2],
    pub apply: Apply,
}

const fn s(id: Control, label: &'static str, parameter: Parameter, apply: Apply) -> Slider {
    Slider { id, label, parameter, travel: parameter.range(), apply }
}

const fn travel(slider: Slider, travel: [f64; 2]) -> Slider {
    Slider { travel, ..slider }
}

/// Steps computed per frame: the page's own knob, checked like a scene parameter.
pub const STEPS_PER_FRAME: Parameter = Parameter {
    key: "steps per frame",
    min: 1.0,
    max: MAX_STEPS_PER_FRAME as f64,
    default: 10.0,
    unit: "",
    apply: parameters::Apply::Live,
    integer: true,
    log: true,
    help: "steps computed per frame",
};

/// Every slider, in panel order.
pub const SLIDERS: &[Slider] = &[
    travel(s(Control::St, "St", parameters::ST, Apply::Live), [0.01, 1000.0]),
    travel(s(Control::U, "u*", parameters::GAS_U, Apply::Live), [0.0, 3.0]),
    travel(s(Control::Width, "spout width", parameters::GAS_WIDTH, Apply::Live), [0.0, 100.0]),
    s(Control::M, "cohesion m", parameters::COHESION_M, Apply::Live),
    s(Control::N, "cohesion n", parameters::COHESION_N, Apply::Live),
    s(Control::Sf0, "S_F0", parameters::COHESION_S_F0, Apply::Live),
    s(Control::Fmax, "F_max", parameters::COHESION_F_MAX, Apply::Live),
    s(Control::Fraction, "cohesive fraction", parameters::COHESIVE_FRACTION, Apply::Live),
    s(Control::Dt, "dt", parameters::DT, Apply::Live),
    travel(s(Control::Count, "spheres", parameters::COUNT, Apply::Restart), [1.0, 2000.0]),
    travel(s(Control::L1, "cell L1", parameters::CELL[0], Apply::Restart), [4.0, 100.0]),
    travel(s(Control::L3, "cell L3", parameters::CELL[2], Apply::Restart), [4.0, 200.0]),
    travel(s(Control::Seed, "seed", parameters::SEED, Apply::Restart), [0.0, 999_999.0]),
    s(Control::Speed, "steps/frame", STEPS_PER_FRAME, Apply::Budget),
];

/// The slider with this id.
pub fn slider(id: Control) -> Option<&'static Slider> {
    SLIDERS.iter().find(|s| s.id == id)
}

/// The options a select offers.
pub fn options(choice: Choice) -> &'static [&'static str] {
    match choice {
        Choice::Tier => &TIERS,
        Choice::Stepper => &STEPPERS,
        Choice::Solver => &SOLVERS,
        Choice::FarField => fidelity::FAR_FIELDS,
        Choice::Cutoff => fidelity::CUTOFFS,
    }
}

/// Hydrodynamics tiers and steppers as the scene JSON spells them (the core's names).
pub const TIERS: [&str; 3] = {
    let [a, b, c] = Hydrodynamics::ALL;
    [a.name(), b.name(), c.name()]
};
pub const STEPPERS: [&str; 4] = {
    let [a, b, c, d] = Stepper::ALL;
    [a.name(), b.name(), c.name(), d.name()]
};
pub const SOLVERS: [&str; 3] = {
    let [a, b, c] = Solver::ALL;
    [a.name(), b.name(), c.name()]
};

/// Cohesion used when a scene has none and F_max is turned up (thesis §3.5's gray spheres).
const DEFAULT_COHESION: [f64; 4] = [1.0, 0.5, 0.05, 20.0];

/// Current slider values by id.
pub type Values = BTreeMap<Control, f64>;

/// What a new control value does.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// Send `Set{key, value}`; `scene` is the page's copy with it applied.
    Live {
        key: String,
        value: String,
        scene: Scene,
    },
    /// A new configuration, applied after confirmation.
    Restart {
        scene: Scene,
        what: String,
    },
    Budget(u32),
}

impl Slider {
    /// The core's range check: the same message as the CLI's and the scene file's.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        self.parameter.check(v).map_err(|e| e.to_string())
    }

    /// Slider position (0–1000) for a value.
    pub fn to_position(&self, v: f64) -> f64 {
        let [min, max] = self.travel;
        let (lo, hi, x) =
            if self.parameter.log { (min.log10(), max.log10(), v.max(min).log10()) } else { (min, max, v) };
        (1000.0 * (x - lo) / (hi - lo)).clamp(0.0, 1000.0).round()
    }

    /// Value for a slider position (0–1000), rounded to 3 significant digits.
    pub fn from_position(&self, p: f64) -> f64 {
        let f = (p / 1000.0).clamp(0.0, 1.0);
        let [min, max] = self.travel;
        let v = if self.parameter.log {
            10f64.powf(min.log10() + f * (max.log10() - min.log10()))
        } else {
            min + f * (max - min)
        };
        if self.parameter.integer {
            v.round()
        } else {
            round_sig(v, 3)
        }
    }
}

/// `v` to `digits` significant digits.
pub fn round_sig(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(digits - 1 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// A number as a short string (the core's: 4 significant digits, no trailing zeros).
pub use stokesbed::parameters::fmt;

/// The slider values a scene implies (sliders with no counterpart keep `previous`).
pub fn values_of(scene: &Scene, previous: &Values, steps_per_frame: u32) -> Values {
    let mut v = previous.clone();
    let (u, width) = match scene.gas {
        Gas::None => (0.0, previous.get(&Control::Width).copied().unwrap_or(0.0)),
        Gas::Uniform { u } => (u, 0.0),
        Gas::Spout { u, width } => (u, width),
    };
    let c = scene.cohesion.as_ref();
    let [m, n, sf0, fmax] = match c {
        Some(c) => [c.m, c.n, c.s_f0, c.f_max],
        None => [DEFAULT_COHESION[0], DEFAULT_COHESION[1], DEFAULT_COHESION[2], 0.0],
    };
    let fraction = match c.map(|c| &c.cohesive) {
        Some(Cohesive::Fraction(f)) => *f,
        Some(Cohesive::Indices(ix)) => ix.len() as f64 / scene.mobile_count().max(1) as f64,
        _ => 1.0,
    };
    for (k, x) in [
        (Control::St, scene.st),
        (Control::U, u),
        (Control::Width, width.min(scene.cell[0])),
        (Control::M, m),
        (Control::N, n),
        (Control::Sf0, sf0),
        (Control::Fmax, fmax),
        (Control::Fraction, fraction),
        (Control::Dt, scene.dt),
        (Control::Count, scene.mobile_count() as f64),
        (Control::L1, scene.cell[0]),
        (Control::L3, scene.cell[2]),
        (Control::Seed, scene.seed as f64),
        (Control::Speed, steps_per_frame as f64),
    ] {
        v.insert(k, x);
    }
    v
}

fn gas(u: f64, width: f64) -> Gas {
    if u == 0.0 {
        Gas::None
    } else if width == 0.0 {
        Gas::Uniform { u }
    } else {
        Gas::Spout { u, width }
    }
}

/// The change a slider's new value makes, checked against its range and the whole scene.
pub fn apply(id: Control, v: f64, scene: &Scene, values: &Values) -> Result<Change, String> {
    let slider = slider(id).ok_or_else(|| format!("unknown control {}", id.name()))?;
    let v = slider.check(v)?;
    let get = |k: Control| if k == id { v } else { values.get(&k).copied().unwrap_or(0.0) };
    let mut next = scene.clone();
    let (key, value) = match id {
        Control::St => {
            next.st = v;
            ("st".to_string(), json!(v).to_string())
        }
        Control::Dt => {
            next.dt = v;
            ("dt".to_string(), json!(v).to_string())
        }
        Control::U | Control::Width => {
            next.gas = gas(get(Control::U), get(Control::Width));
            ("gas".to_string(), serde_json::to_string(&next.gas).unwrap_or_default())
        }
        Control::M | Control::N | Control::Sf0 | Control::Fmax | Control::Fraction => {
            next.cohesion = if get(Control::Fmax) == 0.0 {
                None
            } else {
                let keep = scene.cohesion.as_ref().map(|c| c.cohesive.clone());
                let y_images = scene.cohesion.as_ref().is_some_and(|c| c.y_images);
                let cohesive = match keep {
                    Some(c) if id != Control::Fraction => c,
                    _ if get(Control::Fraction) >= 1.0 => Cohesive::All,
                    _ => Cohesive::Fraction(get(Control::Fraction)),
                };
                Some(CohesionSpec {
                    m: get(Control::M),
                    n: get(Control::N),
                    s_f0: get(Control::Sf0),
                    f_max: get(Control::Fmax),
                    cohesive,
                    y_images,
                })
            };
            ("cohesion".to_string(), serde_json::to_string(&next.cohesion).unwrap_or_default())
        }
        Control::Speed => return Ok(Change::Budget(v as u32)),
        Control::Count => {
            // The core grows the cell to keep the packing below jamming (stokesbed::packing).
            let next = scene.with_count(v as usize).map_err(|e| e.to_string())?;
            let mut what = format!("{v} spheres");
            if next.cell != scene.cell {
                what += &format!(" (the cell grows to {} × {})", fmt(next.cell[0]), fmt(next.cell[2]));
            }
            if next.fidelity.far_field != scene.fidelity.far_field {
                what += &format!(", {} far field", next.fidelity.far_field.label());
            }
            return restart(next, what);
        }
        Control::L1 => {
            let ratio = v / scene.cell[0];
            next.cell[0] = v;
            next.fixed.iter_mut().for_each(|p| p[0] *= ratio);
            if let Gas::Spout { width, .. } = &mut next.gas {
                *width = width.min(v);
            }
            if !matches!(next.mobile, Mobile::Random { .. }) {
                next.mobile = Mobile::Random { count: scene.mobile_count(), z_range: None };
            }
            return restart(next, format!("cell width L1 = {}", fmt(v)));
        }
        Control::L3 => {
            next.cell[2] = v;
            match &mut next.mobile {
                Mobile::Random { z_range: Some(r), .. } => {
                    r[1] = r[1].min(v);
                    if r[0] >= r[1] {
                        r[0] = 0.0;
                    }
                }
                Mobile::Random { .. } => {}
                Mobile::Positions { .. } | Mobile::Prepared(_) => {
                    next.mobile = Mobile::Random { count: scene.mobile_count(), z_range: None }
                }
            }
            return restart(next, format!("cell height L3 = {}", fmt(v)));
        }
        Control::Seed => {
            next.seed = v as u64;
            return restart(next, format!("seed {}", v));
        }
    };
    next.validate().map_err(|e| e.to_string())?;
    Ok(Change::Live { key, value, scene: next })
}

fn restart(scene: Scene, what: String) -> Result<Change, String> {
    scene.validate().map_err(|e| e.to_string())?;
    Ok(Change::Restart { scene, what })
}

/// The "cohesion with y-images" checkbox (`cohesion.y_images`, mid-run); refused while cohesion
/// is off, since there is nothing to apply it to.
pub fn apply_y_images(on: bool, scene: &Scene) -> Result<Change, String> {
    if scene.cohesion.is_none() {
        return Err("cohesion is off (F_max = 0): turn it on before choosing its y-images".into());
    }
    let (key, value) = ("cohesion.y_images".to_string(), on.to_string());
    let next = scene.with_set(&key, &value).map_err(|e| e.to_string())?;
    Ok(Change::Live { key, value, scene: next })
}

/// The "rotating spheres" checkbox (`fidelity.rotation`, mid-run); the scene's validation refuses
/// it under the exponential and RK4 steppers and beyond the dense solve's size, with the reason.
pub fn apply_rotation(on: bool, scene: &Scene) -> Result<Change, String> {
    let (key, value) = ("fidelity.rotation".to_string(), on.to_string());
    let next = scene.with_set(&key, &value).map_err(|e| e.to_string())?;
    Ok(Change::Live { key, value, scene: next })
}

/// A select's new value: hydrodynamics tier, stepper, solver, far-field evaluation or lubrication cutoff
/// (all mid-run; a new far field or cutoff rebuilds the pair table or neighbour range in the worker).
pub fn apply_choice(choice: Choice, value: &str, scene: &Scene) -> Result<Change, String> {
    let key = match choice {
        Choice::Tier => "fidelity.hydrodynamics",
        Choice::Stepper => "fidelity.stepper",
        Choice::Solver => "fidelity.solver",
        Choice::FarField => "fidelity.far_field",
        Choice::Cutoff => "fidelity.lubrication_cutoff",
    };
    let options = options(choice);
    if !options.contains(&value) {
        return Err(format!("{} must be one of {}; got {value:?}", choice.name(), options.join(", ")));
    }
    let json = match choice {
        Choice::FarField => serde_json::to_string(&fidelity::parse_far_field(value)?).map_err(|e| e.to_string())?,
        Choice::Cutoff => value.to_string(),
        Choice::Tier | Choice::Stepper | Choice::Solver => json!(value).to_string(),
    };
    let next = scene.with_set(key, &json).map_err(|e| e.to_string())?;
    Ok(Change::Live { key: key.to_string(), value: json, scene: next })
}

mod apply;
