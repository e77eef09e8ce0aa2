//! What the hydrodynamics is asked to compute: the tier, how the far field is evaluated, the
//! lubrication knobs ([`HydroConfig`]) and the ambient gas flow u∞ ([`Gas`]). The hydrodynamics
//! reads only these; the scene schema re-exports the enums (`scene::FarField`, …, the same
//! serde forms) and `Simulation` converts a scene's `Fidelity` into a [`HydroConfig`].
use crate::cell::Cell;
use crate::parameters as par;
use serde::{Deserialize, Serialize};

crate::closed_names! {
    /// Hydrodynamics tier (docs/MODEL.md §Near field): R = I, R = M∞⁻¹, or M∞⁻¹ + R2B − R2B∞.
    #[derive(Default)]
    pub enum Hydrodynamics("fidelity.hydrodynamics") {
        FreeDraining = "free-draining",
        FarField = "far-field",
        #[default]
        Full = "full",
    }
}

/// How the far-field mobility M∞ is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum FarField {
    /// Periodic pair tensor tabulated once per cell at this grid spacing (radii).
    Table { spacing: f64 },
    /// Ewald sum at this absolute tolerance per entry.
    Direct { tolerance: f64 },
    /// Matrix-free spectral Ewald sum, O(N log N) per application, at this relative tolerance
    /// (docs/MODEL.md §Far field); the direct solve then uses the Ewald sum at the same tolerance.
    Spectral { tolerance: f64 },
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
    pub fn parse(label: &str) -> crate::error::Result<FarField> {
        let bad = || {
            crate::Error::invalid(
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

impl std::fmt::Display for FarField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.label())
    }
}

impl std::str::FromStr for FarField {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::error::Result<Self> {
        FarField::parse(s)
    }
}

impl Default for FarField {
    fn default() -> Self {
        FarField::Table { spacing: par::SPACING.default }
    }
}

crate::closed_names! {
    /// How the resistance problem (thesis eq 52) is solved (docs/MODEL.md §Iterative solve).
    #[derive(Default)]
    pub enum Solver("fidelity.solver") {
        /// Iterative with the spectral far field from [`par::ITERATIVE_FROM`] spheres (the measured
        /// crossover), direct otherwise.
        #[default]
        Auto = "auto",
        /// Dense factorisations of M∞ and the congruent resistance (`resistance/fixed.rs`).
        Direct = "direct",
        /// GMRES on the mobility form with the near-field preconditioner (`hydro/iterative/`).
        Iterative = "iterative",
    }
}

/// Gas velocity field u∞ (docs/MODEL.md §Fixed particles; thesis eq 52).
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
    /// In range: u* within [`par::GAS_U`], a spout's width within [`par::GAS_WIDTH`] and no wider
    /// than `cell_width`, the cell's L1.
    pub fn check(&self, cell_width: f64) -> crate::error::Result<()> {
        match *self {
            Gas::None => {}
            Gas::Uniform { u } => {
                par::GAS_U.check(u)?;
            }
            Gas::Spout { u, width } => {
                par::GAS_U.check(u)?;
                par::GAS_WIDTH.with_max(par::GAS_WIDTH.max.min(cell_width)).check(width)?;
            }
        }
        Ok(())
    }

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

/// Everything that selects the model and its accuracy (docs/MODEL.md §Modelling choices; defaults
/// as the thesis, the same as a scene's default `Fidelity`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroConfig {
    pub tier: Hydrodynamics,
    pub far_field: FarField,
    /// Lubrication pairs: centre distance s < cutoff (default 4).
    pub cutoff: f64,
    /// Gap clamp: s is replaced by max(s, 2 + ξ_min) in the lubrication functions (default 1e-4).
    pub xi_min: f64,
    /// Lubrication of each sphere with its own periodic images (default off).
    pub self_image_lubrication: bool,
    pub solver: Solver,
    /// Relative residual at which the iterative solve stops.
    pub solver_tolerance: f64,
    /// Deflation vectors the iterative solve recycles between steps (0: none).
    pub recycled_vectors: usize,
}

/// The far field `auto` gives a bed of [`par::ITERATIVE_FROM`] spheres or more in place of the pair
/// table: the spectral Ewald sum at relative tolerance 1e-6 (U0 within ~1e-6 of the table's, whose
/// own interpolation error is ~3e-7; docs/ACCURACY.md).
pub const LARGE_BED_FAR_FIELD: FarField = FarField::Spectral { tolerance: 1e-6 };

impl HydroConfig {
    /// What the `auto` solver runs for a bed of `spheres` spheres (mobile + fixed): from
    /// [`par::ITERATIVE_FROM`] on, the measured crossover, a tabulated far field becomes
    /// [`LARGE_BED_FAR_FIELD`], which the iterative solve applies matrix-free; below it, and under
    /// an explicit solver, the configuration as given.
    pub fn for_size(mut self, spheres: usize) -> HydroConfig {
        if self.solver == Solver::Auto
            && spheres >= par::ITERATIVE_FROM
            && matches!(self.far_field, FarField::Table { .. })
            && self.tier != Hydrodynamics::FreeDraining
        {
            self.far_field = LARGE_BED_FAR_FIELD;
        }
        self
    }
}

impl Default for HydroConfig {
    fn default() -> Self {
        HydroConfig {
            tier: Hydrodynamics::default(),
            far_field: FarField::default(),
            cutoff: par::LUBRICATION_CUTOFF.default,
            xi_min: par::XI_MIN.default,
            self_image_lubrication: false,
            solver: Solver::default(),
            solver_tolerance: par::SOLVER_TOLERANCE.default,
            recycled_vectors: par::RECYCLED_VECTORS.default as usize,
        }
    }
}
