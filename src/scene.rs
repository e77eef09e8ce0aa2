//! Scenes: what a run needs (cell, spheres, St, dt, gas, fidelity) as serde JSON, the presets in
//! `assets/scenes/`, validation and seeded initial placement.
use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::parameters as par;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How the mobile spheres start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Mobile {
    /// `count` spheres placed at random without overlap (seeded), at rest, with centres in
    /// `z_range` (default: the whole cell height).
    Random {
        count: usize,
        #[serde(default)]
        z_range: Option<[f64; 2]>,
    },
    /// Explicit centres `[x, z]` and optional velocities and angular velocities (a resumed state).
    Positions {
        positions: Vec<[f64; 2]>,
        #[serde(default)]
        velocities: Option<Vec<[f64; 2]>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega: Option<Vec<f64>>,
    },
}

/// The hydrodynamics' own configuration types, part of the scene schema (src/hydro/config.rs).
pub use crate::hydro::config::{FarField, Gas, Hydrodynamics, Solver};

impl Hydrodynamics {
    pub const ALL: [Hydrodynamics; 3] = [Hydrodynamics::FreeDraining, Hydrodynamics::FarField, Hydrodynamics::Full];

    /// The scene JSON's spelling (`free-draining`, `far-field`, `full`).
    pub const fn name(self) -> &'static str {
        match self {
            Hydrodynamics::FreeDraining => "free-draining",
            Hydrodynamics::FarField => "far-field",
            Hydrodynamics::Full => "full",
        }
    }

    /// The tier named `name`; the error lists the names.
    pub fn parse(name: &str) -> Result<Hydrodynamics> {
        parse_name("fidelity.hydrodynamics", name, &Self::ALL, |x| x.name())
    }
}

impl Solver {
    pub const ALL: [Solver; 3] = [Solver::Auto, Solver::Direct, Solver::Iterative];

    /// The scene JSON's spelling (`auto`, `direct`, `iterative`).
    pub const fn name(self) -> &'static str {
        match self {
            Solver::Auto => "auto",
            Solver::Direct => "direct",
            Solver::Iterative => "iterative",
        }
    }

    /// The solver named `name`; the error lists the names.
    pub fn parse(name: &str) -> Result<Solver> {
        parse_name("fidelity.solver", name, &Self::ALL, |x| x.name())
    }
}

impl FarField {
    /// The methods as the labels spell them.
    pub const METHODS: [&'static str; 3] = ["table", "direct", "spectral"];

    /// Short name, as the study and the page spell it: `table 0.25`, `direct 1e-12`.
    pub fn label(&self) -> String {
        match self {
            FarField::Table { spacing } => format!("table {spacing}"),
            FarField::Direct { tolerance } => format!("direct {tolerance:e}"),
            FarField::Spectral { tolerance } => format!("spectral {tolerance:e}"),
        }
    }

    /// Reads a [`FarField::label`] back, its number range-checked (`fidelity.far_field.spacing`,
    /// `fidelity.far_field.tolerance`).
    pub fn parse(label: &str) -> Result<FarField> {
        let bad = || {
            Error::invalid(
                "fidelity.far_field",
                format!(
                    "expected \"table <spacing>\", \"direct <tolerance>\" or \"spectral <tolerance>\"; got {label:?}"
                ),
            )
        };
        let (method, v) = label.trim().split_once(' ').ok_or_else(bad)?;
        let v: f64 = v.trim().parse().map_err(|_| bad())?;
        match method {
            "table" => Ok(FarField::Table { spacing: par::SPACING.check(v)? }),
            "direct" => Ok(FarField::Direct { tolerance: par::TOLERANCE.check(v)? }),
            "spectral" => Ok(FarField::Spectral { tolerance: par::SPECTRAL_TOLERANCE.check(v)? }),
            _ => Err(bad()),
        }
    }
}

/// Time stepper (docs/MODEL.md §Time integration).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stepper {
    /// Thesis eq 60: R replaced by I in the relaxation, as published (the thesis's scheme, for
    /// reproducing it; not the small-dt limit of eq 57).
    ThesisExponential,
    /// (St I + hR) U' = St U + hR U0 on the full R, as one solve of eq 52 (the default:
    /// docs/MODEL.md §Time integration says why).
    #[default]
    BackwardEuler,
    /// Exact step for frozen R via R = QΛQᵀ.
    Exponential,
    /// Explicit RK4 on the full R (the article); unstable when h λ_max(R)/St exceeds
    /// `integrate::RK4_STABILITY_LIMIT` (`integrate::rk4_max_dt`).
    Rk4,
}

impl Stepper {
    pub const ALL: [Stepper; 4] =
        [Stepper::ThesisExponential, Stepper::BackwardEuler, Stepper::Exponential, Stepper::Rk4];

    /// The scene JSON's spelling (`thesis-exponential`, `backward-euler`, `exponential`, `rk4`).
    pub const fn name(self) -> &'static str {
        match self {
            Stepper::ThesisExponential => "thesis-exponential",
            Stepper::BackwardEuler => "backward-euler",
            Stepper::Exponential => "exponential",
            Stepper::Rk4 => "rk4",
        }
    }

    /// The stepper named `name`; the error lists the names.
    pub fn parse(name: &str) -> Result<Stepper> {
        parse_name("fidelity.stepper", name, &Self::ALL, |x| x.name())
    }
}

fn parse_name<T: Copy>(field: &str, name: &str, all: &[T], name_of: fn(T) -> &'static str) -> Result<T> {
    all.iter().copied().find(|&x| name_of(x) == name).ok_or_else(|| {
        let names: Vec<_> = all.iter().map(|&x| name_of(x)).collect();
        Error::invalid(field, format!("must be one of {}; got {name:?}", names.join(", ")))
    })
}

macro_rules! named {
    ($($t:ty),*) => {$(
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
        impl FromStr for $t {
            type Err = Error;
            fn from_str(s: &str) -> Result<Self> {
                Self::parse(s)
            }
        }
    )*};
}
named!(Stepper, Hydrodynamics, Solver);

impl fmt::Display for FarField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

impl FromStr for FarField {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        FarField::parse(s)
    }
}

/// Every accuracy/speed knob of a run (docs/ACCURACY.md measures each).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Fidelity {
    pub hydrodynamics: Hydrodynamics,
    pub far_field: FarField,
    /// Lubrication acts on pairs with centre distance below this (radii).
    pub lubrication_cutoff: f64,
    /// Gaps below this are clamped in the lubrication functions.
    pub xi_min: f64,
    /// Lubrication of a sphere with its own y-images (docs/MODEL.md §Near field: +0.058018 on the diagonal at L2 = 2).
    pub self_image_lubrication: bool,
    /// Torque-free rotating spheres, the FT level (docs/MODEL.md §Rotation); off: the F level.
    pub rotation: bool,
    pub stepper: Stepper,
    /// Direct or iterative solve of the resistance problem (`auto`: by the sphere count).
    pub solver: Solver,
    /// Relative residual at which the iterative solve stops.
    pub solver_tolerance: f64,
    /// Deflation vectors the iterative solve recycles between steps (0: none).
    pub recycled_vectors: usize,
}

impl Default for Fidelity {
    fn default() -> Self {
        Fidelity {
            hydrodynamics: Hydrodynamics::Full,
            far_field: FarField::default(),
            lubrication_cutoff: par::LUBRICATION_CUTOFF.default,
            xi_min: par::XI_MIN.default,
            self_image_lubrication: false,
            rotation: false,
            stepper: Stepper::default(),
            solver: Solver::Auto,
            solver_tolerance: par::SOLVER_TOLERANCE.default,
            recycled_vectors: par::RECYCLED_VECTORS.default as usize,
        }
    }
}

/// Which mobile spheres are cohesive.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Cohesive {
    #[default]
    All,
    /// A seeded random choice of this fraction of the mobile spheres.
    Fraction(f64),
    /// These mobile sphere indices.
    Indices(Vec<usize>),
}

/// Lennard-Jones-like cohesion V = a/S^m − b/S^n (thesis eqs 9–15) between cohesive spheres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CohesionSpec {
    pub m: f64,
    pub n: f64,
    pub s_f0: f64,
    pub f_max: f64,
    #[serde(default)]
    pub cohesive: Cohesive,
    /// Whether a sphere also attracts the y-images of the others (their copies every L2 along y).
    /// Off by default, the thesis's monolayer picture: with them, each pair's force sums a column
    /// of images, which turns the in-plane decay r^−(n+1) into ≈ r^−n, and for the long-ranged
    /// (1, 0.5) law of §3.5 the bed expands instead of agglomerating (docs/REPRODUCTION.md).
    #[serde(default)]
    pub y_images: bool,
}

/// Mobile sphere positions and velocities.
pub type State = (Vec<[f64; 2]>, Vec<[f64; 2]>);

/// Everything that defines a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Cell sides L1 × L2 × L3 in radii.
    pub cell: [f64; 3],
    /// Stokes number St = 2ρ_p a u_t / (9μ).
    pub st: f64,
    /// Time step in t_p = a/u_t.
    #[serde(default = "default_dt")]
    pub dt: f64,
    pub mobile: Mobile,
    /// Fixed spheres (a distributor), centres `[x, z]`.
    #[serde(default)]
    pub fixed: Vec<[f64; 2]>,
    #[serde(default)]
    pub gas: Gas,
    #[serde(default)]
    pub cohesion: Option<CohesionSpec>,
    #[serde(default)]
    pub fidelity: Fidelity,
    /// Seed of the initial placement.
    #[serde(default)]
    pub seed: u64,
    /// Start time of the run (a/u_t): 0 for a new run, the time of the state for a resumed one
    /// (`Simulation::state_scene`). Omitted from the JSON when 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub time: f64,
}

fn default_dt() -> f64 {
    par::DT.default
}

fn is_zero(t: &f64) -> bool {
    *t == 0.0
}

/// Preset scenes shipped in `assets/scenes/`, shared by the CLI and the page.
pub const PRESETS: &[(&str, &str)] = &[
    ("sedimentation", include_str!("../assets/scenes/sedimentation.json")),
    ("cohesive-sedimentation", include_str!("../assets/scenes/cohesive-sedimentation.json")),
    ("channeling", include_str!("../assets/scenes/channeling.json")),
    ("bubbling", include_str!("../assets/scenes/bubbling.json")),
    ("slugging", include_str!("../assets/scenes/slugging.json")),
    ("spouted-bed", include_str!("../assets/scenes/spouted-bed.json")),
    ("bubbling-wide", include_str!("../assets/scenes/bubbling-wide.json")),
    ("spouted-wide", include_str!("../assets/scenes/spouted-wide.json")),
    ("mixed-cohesive", include_str!("../assets/scenes/mixed-cohesive.json")),
    ("fcc-riser", include_str!("../assets/scenes/fcc-riser.json")),
    ("fcc-distributor-031", include_str!("../assets/scenes/fcc-distributor-031.json")),
    ("fcc-distributor-021", include_str!("../assets/scenes/fcc-distributor-021.json")),
];

pub use crate::parameters::MAX_SPHERES;
/// Range of the Stokes number accepted ([`par::ST`]).
pub const ST_RANGE: [f64; 2] = par::ST.range();
/// Range of the time step accepted ([`par::DT`]).
pub const DT_RANGE: [f64; 2] = par::DT.range();

impl Scene {
    /// The bed as the regime classifier sees it: the cell, the top of the fixed spheres, the
    /// spout's width, and whether a cohesive force acts (a block with F_max = 0 has none).
    pub fn bed(&self) -> crate::stats::regime::Bed {
        let top = self.fixed.iter().map(|p| p[1] + 1.0).fold(f64::NEG_INFINITY, f64::max);
        crate::stats::regime::Bed {
            cell: self.cell,
            floor: (!self.fixed.is_empty()).then_some(top),
            spout_width: match self.gas {
                Gas::Spout { width, .. } => Some(width),
                _ => None,
            },
            cohesive: self.cohesion.as_ref().is_some_and(|c| c.f_max > 0.0),
        }
    }

    /// A preset by name.
    pub fn preset(name: &str) -> Result<Scene> {
        let (_, json) = PRESETS.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let names: Vec<_> = PRESETS.iter().map(|(n, _)| *n).collect();
            Error::invalid("scene", format!("unknown preset {name:?}; presets: {}", names.join(", ")))
        })?;
        Scene::from_json(json)
    }

    /// Parses and validates a scene; the error names the offending field (`fidelity.stepper`,
    /// `mobile.positions[3]`; `scene` for the text as a whole: too long, not JSON).
    pub fn from_json(json: &str) -> Result<Scene> {
        par::check_input("scene", json)?;
        let de = &mut serde_json::Deserializer::from_str(json);
        let scene: Scene = serde_path_to_error::deserialize(de).map_err(|e| crate::error::json_error("scene", e))?;
        scene.validate()?;
        Ok(scene)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Checks ranges and geometry; never panics.
    pub fn validate(&self) -> Result<()> {
        let cell = Cell::new(self.cell)?;
        for (side, p) in self.cell.iter().zip(&par::CELL) {
            p.check(*side)?;
        }
        par::ST.check(self.st)?;
        par::DT.check(self.dt)?;
        par::TIME.check(self.time)?;
        par::SEED.check(self.seed as f64)?;
        let mobile = match &self.mobile {
            Mobile::Random { count, z_range } => {
                par::COUNT.check(*count as f64)?;
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo && hi <= self.cell[2]) {
                    return Err(Error::invalid("mobile.random.z_range", "must satisfy 0 <= lo < hi <= L3"));
                }
                let area_fraction = *count as f64 * std::f64::consts::PI / (self.cell[0] * (hi - lo));
                if area_fraction > crate::packing::MAX_RANDOM_AREA_FRACTION {
                    return Err(Error::invalid(
                        "mobile.random.count",
                        format!(
                            "{count} spheres cover {:.0}% of the region; random placement reaches at most {:.0}%",
                            100.0 * area_fraction,
                            100.0 * crate::packing::MAX_RANDOM_AREA_FRACTION
                        ),
                    ));
                }
                *count
            }
            Mobile::Positions { positions, velocities, omega } => {
                check_points("mobile.positions", positions, &cell)?;
                if let Some(v) = velocities {
                    if v.len() != positions.len() {
                        return Err(Error::invalid("mobile.velocities", "needs one velocity per position"));
                    }
                    if v.iter().flatten().any(|c| !c.is_finite()) {
                        return Err(Error::invalid("mobile.velocities", "must be finite"));
                    }
                }
                if let Some(w) = omega {
                    if w.len() != positions.len() || w.iter().any(|c| !c.is_finite()) {
                        return Err(Error::invalid("mobile.omega", "needs one finite angular velocity per position"));
                    }
                }
                positions.len()
            }
        };
        check_points("fixed", &self.fixed, &cell)?;
        if mobile == 0 {
            return Err(Error::invalid("mobile", "needs at least one mobile sphere"));
        }
        if mobile + self.fixed.len() > MAX_SPHERES {
            return Err(Error::invalid("mobile", format!("at most {MAX_SPHERES} spheres in all")));
        }
        self.gas.check(self.cell[0])?;
        let f = &self.fidelity;
        par::LUBRICATION_CUTOFF.check(f.lubrication_cutoff)?;
        par::XI_MIN.check(f.xi_min)?;
        par::SOLVER_TOLERANCE.check(f.solver_tolerance)?;
        par::RECYCLED_VECTORS.check(f.recycled_vectors as f64)?;
        match f.far_field {
            FarField::Table { spacing } => {
                let nodes = par::table_nodes(self.cell, par::SPACING.check(spacing)?);
                // A table the auto solver replaces by the spectral far field is never built.
                let built =
                    crate::hydro::HydroConfig::from(f).for_size(mobile + self.fixed.len()).far_field == f.far_field;
                if f.hydrodynamics != Hydrodynamics::FreeDraining && built && nodes > par::MAX_TABLE_NODES {
                    return Err(Error::invalid(
                        "fidelity.far_field.spacing",
                        format!(
                            "the pair table would need {nodes:.0} nodes (at most {}) in this cell; use a coarser spacing or the spectral far field",
                            par::MAX_TABLE_NODES
                        ),
                    ));
                }
                spacing
            }
            FarField::Direct { tolerance } => par::TOLERANCE.check(tolerance)?,
            FarField::Spectral { tolerance } => par::SPECTRAL_TOLERANCE.check(tolerance)?,
        };
        if f.rotation && matches!(f.stepper, Stepper::Exponential | Stepper::Rk4) {
            let why =
                format!("rotating spheres run under thesis-exponential and backward-euler, not {}", f.stepper.name());
            return Err(Error::invalid("fidelity.rotation", why));
        }
        if f.rotation && mobile + self.fixed.len() > par::MAX_DENSE_SPHERES {
            return Err(Error::invalid(
                "fidelity.rotation",
                format!("rotating spheres are solved densely: at most {} spheres", par::MAX_DENSE_SPHERES),
            ));
        }
        if let Some(c) = &self.cohesion {
            par::COHESION_M.check(c.m)?;
            par::COHESION_N.check(c.n)?;
            if c.n >= c.m {
                return Err(Error::invalid("cohesion.n", "must be smaller than m"));
            }
            par::COHESION_S_F0.check(c.s_f0)?;
            par::COHESION_F_MAX.check(c.f_max)?;
            match &c.cohesive {
                Cohesive::All => {}
                Cohesive::Fraction(x) => {
                    par::COHESIVE_FRACTION.check(*x)?;
                }
                Cohesive::Indices(ix) => {
                    if let Some(i) = ix.iter().find(|&&i| i >= mobile) {
                        return Err(Error::invalid("cohesion.cohesive.indices", format!("{i} is not a mobile sphere")));
                    }
                }
            }
        }
        Ok(())
    }

    /// The scene with one field changed and validated: `key` is a dotted path (`st`, `gas.u`,
    /// `fidelity.stepper`, `cohesion.f_max`, `cell[2]`, …) and `value` JSON or a bare string.
    pub fn with_set(&self, key: &str, value: &str) -> Result<Scene> {
        let scene = self.apply_set(key, value)?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene with every `(key, value)` applied in order, then validated once: the result
    /// does not depend on the order (`mobile.random.count` before or after the `z_range` that
    /// makes room for it).
    pub fn with_sets<K: AsRef<str>, V: AsRef<str>>(&self, sets: &[(K, V)]) -> Result<Scene> {
        let mut scene = self.clone();
        for (key, value) in sets {
            scene = scene.apply_set(key.as_ref(), value.as_ref())?;
        }
        scene.validate()?;
        Ok(scene)
    }

    /// [`Scene::with_set`] without the validation (the schema is still enforced): for several
    /// changes validated together.
    pub fn apply_set(&self, key: &str, value: &str) -> Result<Scene> {
        let mut doc = serde_json::to_value(self).map_err(|e| Error::invalid("scene", e.to_string()))?;
        let parsed: serde_json::Value =
            serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
        // `gas.u` on a scene without gas turns on a uniform gas (a sweep over u* from a
        // sedimentation scene); the serde tag would otherwise drop the value silently.
        if key == "gas.u" && doc.pointer("/gas/kind").and_then(|k| k.as_str()) == Some("none") {
            doc["gas"] = serde_json::json!({"kind": "uniform"});
        }
        let mut node = &mut doc;
        let parts: Vec<&str> = key.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            let field = if key.is_empty() { "scene" } else { key };
            return Err(Error::invalid(field, format!("{key:?} is not a dotted path of field names")));
        }
        for (depth, part) in parts.iter().enumerate() {
            let last = depth + 1 == parts.len();
            // `cell[2]`: element 2 of the array `cell`.
            let (name, index) = match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
                Some((name, i)) => (name, Some(i.parse::<usize>().map_err(|_| Error::invalid(key, "bad index"))?)),
                None => (*part, None),
            };
            let obj = node
                .as_object_mut()
                .ok_or_else(|| Error::invalid(key, format!("{} is not an object", parts[..depth].join("."))))?;
            let new_field = last && index.is_none();
            if !new_field && !obj.contains_key(name) {
                return Err(Error::invalid(key, format!("no field {name:?}")));
            }
            if let Some(i) = index {
                let slot = obj
                    .get_mut(name)
                    .and_then(|v| v.as_array_mut())
                    .and_then(|a| a.get_mut(i))
                    .ok_or_else(|| Error::invalid(key, format!("{name} has no element {i}")))?;
                if last {
                    *slot = parsed;
                    break;
                }
                node = slot;
                continue;
            }
            if last {
                obj.insert(name.to_string(), parsed);
                break;
            }
            node = obj.get_mut(name).expect("checked above");
        }
        serde_json::from_value(doc).map_err(|e| Error::invalid(key, e.to_string()))
    }

    /// Initial angular velocities of the mobile spheres (a resumed state's, else at rest).
    pub fn initial_omega(&self) -> Vec<f64> {
        match &self.mobile {
            Mobile::Positions { omega: Some(w), .. } => w.clone(),
            Mobile::Positions { positions, .. } => vec![0.0; positions.len()],
            Mobile::Random { count, .. } => vec![0.0; *count],
        }
    }

    /// Initial mobile positions and velocities (seeded, no overlaps).
    pub fn initial_state(&self) -> Result<State> {
        let cell = Cell::new(self.cell)?;
        match &self.mobile {
            Mobile::Positions { positions, velocities, .. } => {
                let v = velocities.clone().unwrap_or_else(|| vec![[0.0; 2]; positions.len()]);
                Ok((positions.clone(), v))
            }
            Mobile::Random { count, z_range } => {
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                let p = crate::packing::random_placement(&cell, *count, [lo, hi], &self.fixed, self.seed)?;
                Ok((p, vec![[0.0; 2]; *count]))
            }
        }
    }
}

fn check_points(field: &str, points: &[[f64; 2]], cell: &Cell) -> Result<()> {
    for (i, p) in points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() || !cell.contains(*p) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("[{}, {}] is not a finite point inside the cell", p[0], p[1]),
            ));
        }
    }
    Ok(())
}
