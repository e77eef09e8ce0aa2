//! Scenes: what a run needs (cell, spheres, St, dt, gas, fidelity) as serde JSON, the presets in
//! `assets/scenes/`, validation and seeded initial placement.
use crate::cell::Cell;
use crate::error::{Error, Result};
pub mod prepared;
mod set;
mod validate;

use crate::parameters as par;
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
    /// Explicit centres `[x, z]` and optional velocities and angular velocities (a resumed state).
    Positions {
        positions: Vec<[f64; 2]>,
        #[serde(default)]
        velocities: Option<Vec<[f64; 2]>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega: Option<Vec<f64>>,
    },
    /// A prepared start by name (assets/states/NAME.json, [`prepared::PreparedState`]): the
    /// spheres of a run of a preset made ahead, at rest or moving.
    Prepared(String),
}

/// The hydrodynamics' own configuration types, part of the scene schema (src/hydro/config.rs).
pub use crate::hydro::config::{FarField, Gas, Hydrodynamics, Solver};

crate::closed_names! {
    /// Time stepper (docs/MODEL.md §Time integration).
    #[derive(Default)]
    pub enum Stepper("fidelity.stepper") {
        /// Thesis eq 60: R replaced by I in the relaxation, as published (the thesis's scheme, for
        /// reproducing it; not the small-dt limit of eq 57).
        ThesisExponential = "thesis-exponential",
        /// (St I + hR) U' = St U + hR U0 on the full R, as one solve of eq 52 (the default:
        /// docs/MODEL.md §Time integration says why).
        #[default]
        BackwardEuler = "backward-euler",
        /// Exact step for frozen R via R = QΛQᵀ.
        Exponential = "exponential",
        /// Explicit RK4 on the full R (the article); unstable when h λ_max(R)/St exceeds
        /// `integrate::RK4_STABILITY_LIMIT` (`integrate::rk4_max_dt`).
        Rk4 = "rk4",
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
    ("sedimentation", include_str!("../../assets/scenes/sedimentation.json")),
    ("cohesive-sedimentation", include_str!("../../assets/scenes/cohesive-sedimentation.json")),
    ("channeling", include_str!("../../assets/scenes/channeling.json")),
    ("bubbling", include_str!("../../assets/scenes/bubbling.json")),
    ("slugging", include_str!("../../assets/scenes/slugging.json")),
    ("spouted-bed", include_str!("../../assets/scenes/spouted-bed.json")),
    ("bubbling-wide", include_str!("../../assets/scenes/bubbling-wide.json")),
    ("spouted-wide", include_str!("../../assets/scenes/spouted-wide.json")),
    ("mixed-cohesive", include_str!("../../assets/scenes/mixed-cohesive.json")),
    ("fcc-riser", include_str!("../../assets/scenes/fcc-riser.json")),
    ("fcc-distributor-031", include_str!("../../assets/scenes/fcc-distributor-031.json")),
    ("fcc-distributor-021", include_str!("../../assets/scenes/fcc-distributor-021.json")),
];

/// A preset's JSON text by name.
fn preset_json(name: &str) -> Result<&'static str> {
    let (_, json) = PRESETS.iter().find(|(n, _)| *n == name).ok_or_else(|| {
        let names: Vec<_> = PRESETS.iter().map(|(n, _)| *n).collect();
        Error::invalid("scene", format!("unknown preset {name:?}; presets: {}", names.join(", ")))
    })?;
    Ok(json)
}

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
        Scene::from_json(preset_json(name)?)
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

    /// Initial angular velocities of the mobile spheres (a resumed or prepared state's, else at
    /// rest).
    pub fn initial_omega(&self) -> Result<Vec<f64>> {
        Ok(match &self.mobile {
            Mobile::Positions { omega: Some(w), .. } => w.clone(),
            Mobile::Positions { positions, .. } => vec![0.0; positions.len()],
            Mobile::Random { count, .. } => vec![0.0; *count],
            Mobile::Prepared(name) => {
                let state = prepared::PreparedState::shipped(name)?;
                state.omega.clone().unwrap_or_else(|| vec![0.0; state.mobile])
            }
        })
    }

    /// The number of mobile spheres (0 when a prepared start named is not shipped).
    pub fn mobile_count(&self) -> usize {
        match &self.mobile {
            Mobile::Random { count, .. } => *count,
            Mobile::Positions { positions, .. } => positions.len(),
            Mobile::Prepared(name) => prepared::PreparedState::shipped(name).map_or(0, |s| s.mobile),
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
            Mobile::Prepared(name) => {
                let state = prepared::PreparedState::shipped(name)?;
                state.check_scene(self)?;
                Ok((state.positions.clone(), state.velocities.clone()))
            }
            Mobile::Random { count, z_range } => {
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                let p = crate::packing::random_placement(&cell, *count, [lo, hi], &self.fixed, self.seed)?;
                Ok((p, vec![[0.0; 2]; *count]))
            }
        }
    }
}
