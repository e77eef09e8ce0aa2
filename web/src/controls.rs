//! The control panel's model: every slider's range and scale, and how a new value becomes a
//! change of the run (mid-run `Set`, a restart that needs confirming, or the speed). Pure Rust,
//! so the range checks are tested natively; `ui.rs` builds the DOM from [`SLIDERS`].
use crate::fidelity;
use serde_json::json;
use std::collections::BTreeMap;
use stokesbed::scene::{CohesionSpec, Cohesive, Gas, Mobile};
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

/// A slider with typed numeric entry.
#[derive(Clone, Copy, Debug)]
pub struct Slider {
    pub id: &'static str,
    pub label: &'static str,
    pub min: f64,
    pub max: f64,
    /// Logarithmic slider (the typed entry is always linear).
    pub log: bool,
    pub integer: bool,
    pub apply: Apply,
    pub help: &'static str,
}

#[allow(clippy::too_many_arguments)] // a table row: positional reads best in SLIDERS
const fn s(
    id: &'static str,
    label: &'static str,
    min: f64,
    max: f64,
    log: bool,
    integer: bool,
    apply: Apply,
    help: &'static str,
) -> Slider {
    Slider { id, label, min, max, log, integer, apply, help }
}

/// Every slider, in panel order.
pub const SLIDERS: &[Slider] = &[
    s("st", "St", 0.01, 1000.0, true, false, Apply::Live, "Stokes number 2ρ_p a u_t/(9μ)"),
    s("u", "u*", 0.0, 3.0, false, false, Apply::Live, "gas velocity in u_t (0: no gas)"),
    s("width", "spout width", 0.0, 100.0, false, false, Apply::Live, "central band in radii (0: uniform gas)"),
    s("m", "cohesion m", 0.1, 24.0, false, false, Apply::Live, "repulsive exponent (m > n)"),
    s("n", "cohesion n", 0.05, 24.0, false, false, Apply::Live, "attractive exponent"),
    s("sf0", "S_F0", 1e-4, 1.0, true, false, Apply::Live, "separation of zero force (radii)"),
    s("fmax", "F_max", 0.0, 1000.0, false, false, Apply::Live, "peak cohesive force in weights (0: off)"),
    s(
        "fraction",
        "cohesive fraction",
        0.0,
        1.0,
        false,
        false,
        Apply::Live,
        "share of the mobile spheres that are cohesive",
    ),
    s("dt", "dt", 1e-4, 1.0, true, false, Apply::Live, "time step in a/u_t"),
    s("count", "spheres", 1.0, 1000.0, false, true, Apply::Restart, "number of mobile spheres"),
    s("l1", "cell L1", 4.0, 100.0, false, false, Apply::Restart, "cell width in radii"),
    s("l3", "cell L3", 4.0, 200.0, false, false, Apply::Restart, "cell height in radii"),
    s("seed", "seed", 0.0, 999_999.0, false, true, Apply::Restart, "seed of the initial placement"),
    s("speed", "steps/frame", 1.0, 1000.0, true, true, Apply::Budget, "steps computed per frame"),
];

/// The slider with this id.
pub fn slider(id: &str) -> Option<&'static Slider> {
    SLIDERS.iter().find(|s| s.id == id)
}

/// Hydrodynamics tiers and steppers as the scene JSON spells them.
pub const TIERS: &[&str] = &["free-draining", "far-field", "full"];
pub const STEPPERS: &[&str] = &["thesis-exponential", "backward-euler", "exponential", "rk4"];

/// Cohesion used when a scene has none and F_max is turned up (thesis §3.5's gray spheres).
const DEFAULT_COHESION: [f64; 4] = [1.0, 0.5, 0.05, 20.0];

/// Current slider values by id.
pub type Values = BTreeMap<&'static str, f64>;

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
    /// Range check with a message naming the control.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        if !v.is_finite() {
            return Err(format!("{} needs a number", self.label));
        }
        if v < self.min || v > self.max {
            return Err(format!(
                "{} must be between {} and {}; got {}",
                self.label,
                fmt(self.min),
                fmt(self.max),
                fmt(v)
            ));
        }
        if self.integer && v.fract() != 0.0 {
            return Err(format!("{} must be a whole number; got {}", self.label, fmt(v)));
        }
        Ok(v)
    }

    /// Slider position (0–1000) for a value.
    pub fn to_position(&self, v: f64) -> f64 {
        let (lo, hi, x) = if self.log {
            (self.min.log10(), self.max.log10(), v.max(self.min).log10())
        } else {
            (self.min, self.max, v)
        };
        (1000.0 * (x - lo) / (hi - lo)).clamp(0.0, 1000.0).round()
    }

    /// Value for a slider position (0–1000), rounded to 3 significant digits.
    pub fn from_position(&self, p: f64) -> f64 {
        let f = (p / 1000.0).clamp(0.0, 1.0);
        let v = if self.log {
            10f64.powf(self.min.log10() + f * (self.max.log10() - self.min.log10()))
        } else {
            self.min + f * (self.max - self.min)
        };
        if self.integer {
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

/// A number as a short string (no trailing zeros).
pub fn fmt(v: f64) -> String {
    let r = round_sig(v, 4);
    if r != 0.0 && (r.abs() < 1e-3 || r.abs() >= 1e6) {
        format!("{r:e}")
    } else {
        format!("{r}")
    }
}

/// The slider values a scene implies (sliders with no counterpart keep `previous`).
pub fn values_of(scene: &Scene, previous: &Values, steps_per_frame: u32) -> Values {
    let mut v = previous.clone();
    let (u, width) = match scene.gas {
        Gas::None => (0.0, previous.get("width").copied().unwrap_or(0.0)),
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
        Some(Cohesive::Indices(ix)) => ix.len() as f64 / count(scene).max(1) as f64,
        _ => 1.0,
    };
    for (k, x) in [
        ("st", scene.st),
        ("u", u),
        ("width", width.min(scene.cell[0])),
        ("m", m),
        ("n", n),
        ("sf0", sf0),
        ("fmax", fmax),
        ("fraction", fraction),
        ("dt", scene.dt),
        ("count", count(scene) as f64),
        ("l1", scene.cell[0]),
        ("l3", scene.cell[2]),
        ("seed", scene.seed as f64),
        ("speed", steps_per_frame as f64),
    ] {
        v.insert(k, x);
    }
    v
}

/// Number of mobile spheres of a scene.
pub fn count(scene: &Scene) -> usize {
    match &scene.mobile {
        Mobile::Random { count, .. } => *count,
        Mobile::Positions { positions, .. } => positions.len(),
    }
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
pub fn apply(id: &str, v: f64, scene: &Scene, values: &Values) -> Result<Change, String> {
    let slider = slider(id).ok_or_else(|| format!("unknown control {id}"))?;
    let v = slider.check(v)?;
    let get = |k: &str| if k == id { v } else { values.get(k).copied().unwrap_or(0.0) };
    let mut next = scene.clone();
    let (key, value) = match id {
        "st" => {
            next.st = v;
            ("st".to_string(), json!(v).to_string())
        }
        "dt" => {
            next.dt = v;
            ("dt".to_string(), json!(v).to_string())
        }
        "u" | "width" => {
            next.gas = gas(get("u"), get("width"));
            ("gas".to_string(), serde_json::to_string(&next.gas).unwrap_or_default())
        }
        "m" | "n" | "sf0" | "fmax" | "fraction" => {
            next.cohesion = if get("fmax") == 0.0 {
                None
            } else {
                let keep = scene.cohesion.as_ref().map(|c| c.cohesive.clone());
                let y_images = scene.cohesion.as_ref().is_some_and(|c| c.y_images);
                let cohesive = match keep {
                    Some(c) if id != "fraction" => c,
                    _ if get("fraction") >= 1.0 => Cohesive::All,
                    _ => Cohesive::Fraction(get("fraction")),
                };
                Some(CohesionSpec {
                    m: get("m"),
                    n: get("n"),
                    s_f0: get("sf0"),
                    f_max: get("fmax"),
                    cohesive,
                    y_images,
                })
            };
            ("cohesion".to_string(), serde_json::to_string(&next.cohesion).unwrap_or_default())
        }
        "speed" => return Ok(Change::Budget(v as u32)),
        "count" => {
            let z_range = match &scene.mobile {
                Mobile::Random { z_range, .. } => *z_range,
                Mobile::Positions { .. } => None,
            };
            next.mobile = Mobile::Random { count: v as usize, z_range };
            return restart(next, format!("{} spheres", v));
        }
        "l1" => {
            let ratio = v / scene.cell[0];
            next.cell[0] = v;
            next.fixed.iter_mut().for_each(|p| p[0] *= ratio);
            if let Gas::Spout { width, .. } = &mut next.gas {
                *width = width.min(v);
            }
            if let Mobile::Positions { .. } = next.mobile {
                next.mobile = Mobile::Random { count: count(scene), z_range: None };
            }
            return restart(next, format!("cell width L1 = {}", fmt(v)));
        }
        "l3" => {
            next.cell[2] = v;
            match &mut next.mobile {
                Mobile::Random { z_range: Some(r), .. } => {
                    r[1] = r[1].min(v);
                    if r[0] >= r[1] {
                        r[0] = 0.0;
                    }
                }
                Mobile::Random { .. } => {}
                Mobile::Positions { .. } => next.mobile = Mobile::Random { count: count(scene), z_range: None },
            }
            return restart(next, format!("cell height L3 = {}", fmt(v)));
        }
        "seed" => {
            next.seed = v as u64;
            return restart(next, format!("seed {}", v));
        }
        _ => return Err(format!("unknown control {id}")),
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

/// A select's new value: hydrodynamics tier, stepper, far-field evaluation or lubrication cutoff
/// (all mid-run; a new far field or cutoff rebuilds the pair table or neighbour range in the worker).
pub fn apply_choice(id: &str, value: &str, scene: &Scene) -> Result<Change, String> {
    let (key, options) = match id {
        "tier" => ("fidelity.hydrodynamics", TIERS),
        "stepper" => ("fidelity.stepper", STEPPERS),
        "far-field" => ("fidelity.far_field", fidelity::FAR_FIELDS),
        "cutoff" => ("fidelity.lubrication_cutoff", fidelity::CUTOFFS),
        _ => return Err(format!("unknown control {id}")),
    };
    if !options.contains(&value) {
        return Err(format!("{id} must be one of {}; got {value:?}", options.join(", ")));
    }
    let json = match id {
        "far-field" => serde_json::to_string(&fidelity::parse_far_field(value)?).map_err(|e| e.to_string())?,
        "cutoff" => value.to_string(),
        _ => json!(value).to_string(),
    };
    let next = scene.with_set(key, &json).map_err(|e| e.to_string())?;
    Ok(Change::Live { key: key.to_string(), value: json, scene: next })
}
