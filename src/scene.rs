//! Scenes: what a run needs (cell, spheres, St, dt, gas, fidelity) as serde JSON, the presets in
//! `assets/scenes/`, validation and seeded initial placement.
use crate::cell::Cell;
use crate::error::{Error, Result};
use rand::Rng;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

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
    /// Explicit centres `[x, z]` and optional velocities (a resumed state).
    Positions {
        positions: Vec<[f64; 2]>,
        #[serde(default)]
        velocities: Option<Vec<[f64; 2]>>,
    },
}

/// Hydrodynamics tier (MODEL.md "Near field"): R = I, R = M∞⁻¹, or M∞⁻¹ + R2B − R2B∞.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Hydrodynamics {
    FreeDraining,
    FarField,
    #[default]
    Full,
}

/// How the far-field mobility M∞ is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum FarField {
    /// Periodic pair tensor tabulated once per cell at this grid spacing (radii).
    Table { spacing: f64 },
    /// Ewald sum at this absolute tolerance per entry.
    Direct { tolerance: f64 },
}

impl Default for FarField {
    fn default() -> Self {
        FarField::Table { spacing: 0.25 }
    }
}

impl FarField {
    /// Short name, as the study and the page spell it: `table 0.25`, `direct 1e-12`.
    pub fn label(&self) -> String {
        match self {
            FarField::Table { spacing } => format!("table {spacing}"),
            FarField::Direct { tolerance } => format!("direct {tolerance:e}"),
        }
    }
}

/// Time stepper (MODEL.md "Time integration").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stepper {
    /// Thesis eq 60: R replaced by I in the relaxation, as published.
    #[default]
    ThesisExponential,
    /// (St I + hR) U' = St U + hR U0 on the full R.
    BackwardEuler,
    /// Exact step for frozen R via R = QΛQᵀ.
    Exponential,
    /// Explicit RK4 on the full R (the article); unstable when h λ_max(R)/St > 2.785.
    Rk4,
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
    /// Lubrication of a sphere with its own y-images (MODEL.md: +0.058018 on the diagonal at L2 = 2).
    pub self_image_lubrication: bool,
    pub stepper: Stepper,
}

impl Default for Fidelity {
    fn default() -> Self {
        Fidelity {
            hydrodynamics: Hydrodynamics::Full,
            far_field: FarField::default(),
            lubrication_cutoff: 4.0,
            xi_min: 1e-4,
            self_image_lubrication: false,
            stepper: Stepper::ThesisExponential,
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

/// Gas velocity field u∞ (MODEL.md "Fixed particles"; thesis eq 52).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Gas {
    #[default]
    None,
    /// Uniform upward superficial velocity u*.
    Uniform { u: f64 },
    /// u* inside the central band |x − L1/2| < width/2, zero outside.
    Spout { u: f64, width: f64 },
}

impl Gas {
    /// Vertical gas velocity at horizontal position x.
    pub fn velocity(&self, x: f64, cell: &Cell) -> f64 {
        match *self {
            Gas::None => 0.0,
            Gas::Uniform { u } => u,
            Gas::Spout { u, width } => {
                if (x - 0.5 * cell.width()).abs() < 0.5 * width {
                    u
                } else {
                    0.0
                }
            }
        }
    }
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
}

fn default_dt() -> f64 {
    0.1
}

/// Preset scenes shipped in `assets/scenes/`, shared by the CLI and the page.
pub const PRESETS: &[(&str, &str)] = &[
    ("sedimentation", include_str!("../assets/scenes/sedimentation.json")),
    ("cohesive-sedimentation", include_str!("../assets/scenes/cohesive-sedimentation.json")),
    ("channeling", include_str!("../assets/scenes/channeling.json")),
    ("bubbling", include_str!("../assets/scenes/bubbling.json")),
    ("slugging", include_str!("../assets/scenes/slugging.json")),
    ("spouted-bed", include_str!("../assets/scenes/spouted-bed.json")),
    ("mixed-cohesive", include_str!("../assets/scenes/mixed-cohesive.json")),
    ("fcc-riser", include_str!("../assets/scenes/fcc-riser.json")),
    ("fcc-distributor-031", include_str!("../assets/scenes/fcc-distributor-031.json")),
    ("fcc-distributor-021", include_str!("../assets/scenes/fcc-distributor-021.json")),
];

/// Largest number of spheres a scene may hold (mobile + fixed).
pub const MAX_SPHERES: usize = 2000;
/// Range of the Stokes number accepted.
pub const ST_RANGE: [f64; 2] = [1e-3, 1e4];
/// Range of the time step accepted.
pub const DT_RANGE: [f64; 2] = [1e-4, 1.0];

impl Scene {
    /// A preset by name.
    pub fn preset(name: &str) -> Result<Scene> {
        let (_, json) = PRESETS.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let names: Vec<_> = PRESETS.iter().map(|(n, _)| *n).collect();
            Error::invalid("scene", format!("unknown preset {name:?}; presets: {}", names.join(", ")))
        })?;
        Scene::from_json(json)
    }

    /// Parses and validates a scene; the error names the offending field.
    pub fn from_json(json: &str) -> Result<Scene> {
        let scene: Scene = serde_json::from_str(json).map_err(|e| Error::invalid("scene", e.to_string()))?;
        scene.validate()?;
        Ok(scene)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Checks ranges and geometry; never panics.
    pub fn validate(&self) -> Result<()> {
        let cell = Cell::new(self.cell)?;
        check_range("st", self.st, ST_RANGE)?;
        check_range("dt", self.dt, DT_RANGE)?;
        if self.cell[1] < 2.0 {
            return Err(Error::invalid("cell[1]", "the thin side L2 must be at least one diameter (2)"));
        }
        if self.cell[0] < 4.0 || self.cell[2] < 4.0 {
            return Err(Error::invalid("cell", "L1 and L3 must be at least 4 radii"));
        }
        let mobile = match &self.mobile {
            Mobile::Random { count, z_range } => {
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo && hi <= self.cell[2]) {
                    return Err(Error::invalid("mobile.random.z_range", "must satisfy 0 <= lo < hi <= L3"));
                }
                let area_fraction = *count as f64 * std::f64::consts::PI / (self.cell[0] * (hi - lo));
                if area_fraction > MAX_RANDOM_AREA_FRACTION {
                    return Err(Error::invalid(
                        "mobile.random.count",
                        format!(
                            "{count} spheres cover {:.0}% of the region; random placement reaches at most {:.0}%",
                            100.0 * area_fraction,
                            100.0 * MAX_RANDOM_AREA_FRACTION
                        ),
                    ));
                }
                *count
            }
            Mobile::Positions { positions, velocities } => {
                check_points("mobile.positions", positions, &cell)?;
                if let Some(v) = velocities {
                    if v.len() != positions.len() {
                        return Err(Error::invalid("mobile.velocities", "needs one velocity per position"));
                    }
                    if v.iter().flatten().any(|c| !c.is_finite()) {
                        return Err(Error::invalid("mobile.velocities", "must be finite"));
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
        match self.gas {
            Gas::None => {}
            Gas::Uniform { u } => check_range("gas.u", u, [0.0, 10.0])?,
            Gas::Spout { u, width } => {
                check_range("gas.u", u, [0.0, 10.0])?;
                check_range("gas.width", width, [0.0, self.cell[0]])?;
            }
        }
        let f = &self.fidelity;
        check_range("fidelity.lubrication_cutoff", f.lubrication_cutoff, [2.0, 16.0])?;
        check_range("fidelity.xi_min", f.xi_min, [1e-8, 0.1])?;
        match f.far_field {
            FarField::Table { spacing } => check_range("fidelity.far_field.spacing", spacing, [0.02, 1.0])?,
            FarField::Direct { tolerance } => check_range("fidelity.far_field.tolerance", tolerance, [1e-15, 1e-2])?,
        }
        if let Some(c) = &self.cohesion {
            check_range("cohesion.m", c.m, [0.1, 24.0])?;
            check_range("cohesion.n", c.n, [0.05, 24.0])?;
            if c.n >= c.m {
                return Err(Error::invalid("cohesion.n", "must be smaller than m"));
            }
            check_range("cohesion.s_f0", c.s_f0, [1e-4, 1.0])?;
            check_range("cohesion.f_max", c.f_max, [0.0, 1000.0])?;
            match &c.cohesive {
                Cohesive::All => {}
                Cohesive::Fraction(x) => check_range("cohesion.cohesive.fraction", *x, [0.0, 1.0])?,
                Cohesive::Indices(ix) => {
                    if let Some(i) = ix.iter().find(|&&i| i >= mobile) {
                        return Err(Error::invalid("cohesion.cohesive.indices", format!("{i} is not a mobile sphere")));
                    }
                }
            }
        }
        Ok(())
    }

    /// The scene with one field changed: `key` is a dotted path (`st`, `gas.u`,
    /// `fidelity.stepper`, `cohesion.f_max`, …) and `value` JSON or a bare string.
    pub fn with_set(&self, key: &str, value: &str) -> Result<Scene> {
        let mut doc = serde_json::to_value(self).map_err(|e| Error::invalid("scene", e.to_string()))?;
        let parsed: serde_json::Value =
            serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
        let mut node = &mut doc;
        let parts: Vec<&str> = key.split('.').collect();
        for (depth, part) in parts.iter().enumerate() {
            let last = depth + 1 == parts.len();
            let obj = node
                .as_object_mut()
                .ok_or_else(|| Error::invalid(key, format!("{} is not an object", parts[..depth].join("."))))?;
            if !obj.contains_key(*part) && !last {
                return Err(Error::invalid(key, format!("no field {part:?}")));
            }
            if last {
                obj.insert(part.to_string(), parsed.clone());
                break;
            }
            node = obj.get_mut(*part).expect("checked above");
        }
        let scene: Scene = serde_json::from_value(doc).map_err(|e| Error::invalid(key, e.to_string()))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Initial mobile positions and velocities (seeded, no overlaps).
    pub fn initial_state(&self) -> Result<State> {
        let cell = Cell::new(self.cell)?;
        match &self.mobile {
            Mobile::Positions { positions, velocities } => {
                let v = velocities.clone().unwrap_or_else(|| vec![[0.0; 2]; positions.len()]);
                Ok((positions.clone(), v))
            }
            Mobile::Random { count, z_range } => {
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                let p = random_placement(&cell, *count, [lo, hi], &self.fixed, self.seed)?;
                Ok((p, vec![[0.0; 2]; *count]))
            }
        }
    }
}

pub(crate) fn check_range(field: &str, v: f64, [lo, hi]: [f64; 2]) -> Result<()> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Error::invalid(field, format!("must be a number in [{lo}, {hi}], got {v}")))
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

/// Densest in-plane area fraction accepted for random placement (random sequential adsorption
/// of disks jams near 0.547; a margin keeps placement fast).
const MAX_RANDOM_AREA_FRACTION: f64 = 0.45;

/// Smallest centre distance left between spheres placed at random.
const PLACEMENT_GAP: f64 = 2.05;

/// Random sequential placement without overlaps (minimum-image distance ≥ 2.05).
fn random_placement(
    cell: &Cell,
    count: usize,
    [lo, hi]: [f64; 2],
    fixed: &[[f64; 2]],
    seed: u64,
) -> Result<Vec<[f64; 2]>> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(count);
    let attempts = 2000 * count.max(1);
    for _ in 0..attempts {
        if placed.len() == count {
            break;
        }
        let p = [rng.random::<f64>() * cell.width(), lo + rng.random::<f64>() * (hi - lo)];
        let clear = |q: &[f64; 2]| {
            let d = cell.separation(p, *q);
            d[0] * d[0] + d[1] * d[1] >= PLACEMENT_GAP * PLACEMENT_GAP
        };
        if placed.iter().all(clear) && fixed.iter().all(clear) {
            placed.push(p);
        }
    }
    if placed.len() < count {
        return Err(Error::invalid(
            "mobile.random.count",
            format!("could place only {} of {count} spheres without overlap in the region", placed.len()),
        ));
    }
    Ok(placed)
}
