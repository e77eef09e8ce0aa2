//! A terminal-velocity case for `stokesbed solve`: cell, mobile and fixed spheres,
//! tier and gas in; the mobile spheres' U0 (and optionally the explicit matrices) out.
//! Gravity (0, −1) acts on every mobile sphere. Errors name the offending field.
use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::hydro::config::{FarField, Gas, Hydrodynamics};
use crate::hydro::resistance::{Hydro, HydroConfig};
use crate::parameters as par;
use serde::{Deserialize, Serialize};

/// Default absolute tolerance of the direct Ewald sum (`"table": false`).
pub const DEFAULT_TOLERANCE: f64 = par::TOLERANCE.default;

fn yes() -> bool {
    true
}
fn default_cutoff() -> f64 {
    par::LUBRICATION_CUTOFF.default
}
fn default_xi_min() -> f64 {
    par::XI_MIN.default
}

/// The input of `stokesbed solve`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Cell sides [L1, L2, L3] (radii).
    pub cell: [f64; 3],
    /// Mobile sphere centres [x, z], inside [0, L1] × [0, L3].
    pub particles: Vec<[f64; 2]>,
    /// Fixed sphere centres (held at rest).
    #[serde(default)]
    pub fixed: Vec<[f64; 2]>,
    pub hydrodynamics: Hydrodynamics,
    #[serde(default)]
    pub gas: Gas,
    #[serde(default)]
    pub self_image_lubrication: bool,
    /// Far field from the pair table (default) or the direct Ewald sum.
    #[serde(default = "yes")]
    pub table: bool,
    /// Pair-table spacing (only with `"table": true`; default 0.25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Direct-sum tolerance (only with `"table": false`; default 1e-10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Lubrication cutoff (centre distance, default 4).
    #[serde(default = "default_cutoff")]
    pub cutoff: f64,
    /// Gap clamp ξ_min (default 1e-4).
    #[serde(default = "default_xi_min")]
    pub xi_min: f64,
    /// Torque-free rotating spheres (the FT level, docs/MODEL.md §Rotation): the output adds
    /// `omega` and the matrices are 3N × 3N in (U_x, U_z, ω) per sphere.
    #[serde(default)]
    pub rotation: bool,
}

/// The output of `stokesbed solve`; matrices row by row, mobile first, then fixed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    pub velocities: Vec<[f64; 2]>,
    /// Angular velocity ω_y per mobile sphere (with `"rotation": true`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mobility: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resistance: Option<Vec<Vec<f64>>>,
}

fn rows(m: Vec<f64>, n: usize) -> Vec<Vec<f64>> {
    m.chunks_exact(n.max(1)).map(<[f64]>::to_vec).collect()
}

impl Case {
    /// Parses and validates; the error names the field (`particles[3]`, `gas.u`, …; `case` for
    /// the text as a whole: too long, not JSON).
    pub fn from_json(json: &str) -> Result<Case> {
        par::check_input("case", json)?;
        let de = &mut serde_json::Deserializer::from_str(json);
        let case: Case = serde_path_to_error::deserialize(de).map_err(|e| crate::error::json_error("case", e))?;
        case.validate()?;
        Ok(case)
    }

    /// Ranges (the scene's, `crate::parameters`, with the same messages) and geometry (every
    /// sphere inside the cell).
    pub fn validate(&self) -> Result<()> {
        let cell = Cell::new(self.cell)?;
        for (name, pts) in [("particles", &self.particles), ("fixed", &self.fixed)] {
            for (i, p) in pts.iter().enumerate() {
                if !(p[0].is_finite() && p[1].is_finite() && cell.contains(*p)) {
                    return Err(Error::invalid(
                        format!("{name}[{i}]"),
                        format!("[{}, {}] is not a finite point inside the cell [0, L1] × [0, L3]", p[0], p[1]),
                    ));
                }
            }
        }
        for (side, p) in self.cell.iter().zip(&par::CELL) {
            p.check(*side)?;
        }
        par::LUBRICATION_CUTOFF.check_as("cutoff", self.cutoff)?;
        par::XI_MIN.check_as("xi_min", self.xi_min)?;
        if let Some(s) = self.spacing {
            par::SPACING.check_as("spacing", s)?;
        }
        if let Some(t) = self.tolerance {
            par::TOLERANCE.check_as("tolerance", t)?;
        }
        self.gas.check(self.cell[0])?;
        match (self.table, self.spacing, self.tolerance) {
            (true, _, Some(_)) => return Err(Error::invalid("tolerance", "applies only with \"table\": false")),
            (false, Some(_), _) => return Err(Error::invalid("spacing", "applies only with \"table\": true")),
            _ => {}
        }
        Ok(())
    }

    pub fn config(&self) -> HydroConfig {
        let far_field = if self.table {
            FarField::Table { spacing: self.spacing.unwrap_or(par::SPACING.default) }
        } else {
            FarField::Direct { tolerance: self.tolerance.unwrap_or(DEFAULT_TOLERANCE) }
        };
        HydroConfig {
            tier: self.hydrodynamics,
            far_field,
            cutoff: self.cutoff,
            xi_min: self.xi_min,
            self_image_lubrication: self.self_image_lubrication,
            // The reference path: exact to round-off at any size.
            solver: crate::hydro::Solver::Direct,
            ..HydroConfig::default()
        }
    }

    /// Builds the per-cell precomputation and solves; adds the explicit matrices on request.
    pub fn solve(&self, mobility: bool, resistance: bool) -> Result<Solution> {
        self.validate()?;
        let hydro = Hydro::new(Cell::new(self.cell)?, self.config())?;
        let gravity = vec![[0.0, -1.0]; self.particles.len()];
        let (p, f) = (&self.particles, &self.fixed);
        let (velocities, omega, k) = if self.rotation {
            let r = hydro.solve_rotating(p, f, &gravity, &self.gas)?;
            (r.velocities, Some(r.omega), 3)
        } else {
            (hydro.solve(p, f, &gravity, &self.gas)?, None, 2)
        };
        let n = k * (p.len() + f.len());
        let mobility = match (mobility, self.rotation) {
            (false, _) => None,
            (true, false) => Some(rows(hydro.mobility_matrix(p, f)?, n)),
            (true, true) => Some(rows(hydro.ft_mobility_matrix(p, f)?, n)),
        };
        let resistance = match (resistance, self.rotation) {
            (false, _) => None,
            (true, false) => Some(rows(hydro.resistance_matrix(p, f)?, n)),
            (true, true) => Some(rows(hydro.ft_resistance_matrix(p, f)?, n)),
        };
        Ok(Solution { velocities, omega, mobility, resistance })
    }
}
