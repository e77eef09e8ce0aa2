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

/// Hydrodynamics tier (MODEL.md; the foundation implements free-draining, R = I).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Hydrodynamics {
    #[default]
    FreeDraining,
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
    pub hydrodynamics: Hydrodynamics,
    /// Seed of the initial placement.
    #[serde(default)]
    pub seed: u64,
}

fn default_dt() -> f64 {
    0.1
}

/// Preset scenes shipped in `assets/scenes/`, shared by the CLI and the page.
pub const PRESETS: &[(&str, &str)] = &[("sedimentation", include_str!("../assets/scenes/sedimentation.json"))];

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
        Ok(())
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
