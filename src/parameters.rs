//! Every numeric scene parameter in one table: its range, default, unit, whether a change applies
//! mid-run or restarts the run, and a line of help. Scene validation, the solve case, the
//! hydrodynamics set-up, `Simulation::set`, `stokesbed params` and the page's controls all read
//! it, so each limit has one definition and every refusal one message:
//! `st: must be between 0.001 and 10000; got 1e300`.
use crate::error::{Error, Result};
use serde::Serialize;

crate::closed_names! {
    /// How a change of the parameter reaches a running simulation.
    pub enum Apply("apply") {
        /// Applies mid-run (`Simulation::set`).
        Live = "live",
        /// Changes the initial configuration: the run restarts from the new scene.
        Restart = "restart",
    }
}

/// One scene parameter. `key` is the dotted scene path `Scene::with_set` takes (`gas.u`,
/// `fidelity.xi_min`, `cell[2]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Parameter {
    pub key: &'static str,
    pub min: f64,
    pub max: f64,
    /// The value a scene gets when it omits the field; for fields a scene must give (St, the
    /// cell, the sphere count, the cohesion law) the thesis's value.
    pub default: f64,
    /// Unit of the value: `a` (sphere radius), `a/u_t` (time), `u_t` (velocity), `weight`
    /// (the sphere's weight), empty when dimensionless.
    pub unit: &'static str,
    pub apply: Apply,
    /// Whole numbers only.
    pub integer: bool,
    /// Spans decades (a logarithmic slider suits it).
    pub log: bool,
    pub help: &'static str,
}

#[allow(clippy::too_many_arguments)] // a table row: positional reads best in PARAMETERS
const fn p(
    key: &'static str,
    [min, max]: [f64; 2],
    default: f64,
    unit: &'static str,
    apply: Apply,
    integer: bool,
    log: bool,
    help: &'static str,
) -> Parameter {
    Parameter { key, min, max, default, unit, apply, integer, log, help }
}

use Apply::{Live, Restart};

/// Stokes number. From 1e-3: the finest powders of the thesis (St ≪ 1) are still resolved by the
/// implicit steppers at the smallest dt, and the thesis exponential step (eq 60) is exact in the
/// relaxation for any St; the page's former lower end 0.01 was only its slider's.
pub const ST: Parameter = p("st", [1e-3, 1e4], 10.0, "", Live, false, true, "Stokes number 2ρ_p a u_t/(9μ)");
/// Time step.
pub const DT: Parameter = p("dt", [1e-4, 1.0], 0.1, "a/u_t", Live, false, true, "time step");
/// Start time of the run (a resumed state carries its time).
pub const TIME: Parameter =
    p("time", [0.0, f64::INFINITY], 0.0, "a/u_t", Restart, false, false, "start time of the run (resumed states)");
/// Seed of the initial placement, up to 2^53 − 1 (exact in a JavaScript number).
pub const SEED: Parameter =
    p("seed", [0.0, 9_007_199_254_740_991.0], 0.0, "", Restart, true, false, "seed of the initial placement");
/// Cell sides L1 (width), L2 (the thin side, one diameter at least) and L3 (height); at most
/// 1000 radii, where the Ewald set-up cost grows without bound.
pub const CELL: [Parameter; 3] = [
    p("cell[0]", [4.0, 1e3], 17.5, "a", Restart, false, false, "cell width L1"),
    p("cell[1]", [2.0, 1e3], 2.0, "a", Restart, false, false, "cell thickness L2 (periodic images along y)"),
    p("cell[2]", [4.0, 1e3], 50.0, "a", Restart, false, false, "cell height L3"),
];
/// Largest number of spheres a scene may hold (mobile + fixed): the 10 000-sphere beds of
/// docs/BENCHMARKS.md with their distributor.
pub const MAX_SPHERES: usize = 12_000;
/// Largest number of spheres (mobile + fixed) for the dense paths: the direct solve, a far field
/// held as a matrix (the pair table, the direct Ewald sum) and the full-R steppers keep 2N × 2N
/// matrices, 128 MB at this size. Larger beds need the spectral far field and the iterative
/// solve (docs/MODEL.md §Iterative solve).
pub const MAX_DENSE_SPHERES: usize = 2000;
/// Number of mobile spheres placed at random.
pub const COUNT: Parameter = p(
    "mobile.random.count",
    [1.0, MAX_SPHERES as f64],
    100.0,
    "",
    Restart,
    true,
    false,
    "number of mobile spheres placed at random",
);
/// Superficial gas velocity u*, upward (thesis eq 52); fluidization sets in near u* ≈ 0.2–0.3.
pub const GAS_U: Parameter = p("gas.u", [0.0, 10.0], 0.0, "u_t", Live, false, false, "gas velocity u* (0: no gas)");
/// Width of the central gas band of a spout; a scene also bounds it by its L1.
pub const GAS_WIDTH: Parameter =
    p("gas.width", [0.0, 1e3], 3.5, "a", Live, false, false, "width of the central gas band (spout)");
/// Cohesion V = a/S^m − b/S^n (thesis eqs 9–15); defaults: the gray spheres of thesis §3.5.
pub const COHESION_M: Parameter =
    p("cohesion.m", [0.1, 24.0], 1.0, "", Live, false, false, "repulsive exponent m (m > n)");
pub const COHESION_N: Parameter = p("cohesion.n", [0.05, 24.0], 0.5, "", Live, false, false, "attractive exponent n");
pub const COHESION_S_F0: Parameter =
    p("cohesion.s_f0", [1e-4, 1.0], 0.05, "a", Live, false, true, "surface separation of zero force S_F0");
pub const COHESION_F_MAX: Parameter =
    p("cohesion.f_max", [0.0, 1e3], 20.0, "weight", Live, false, false, "peak cohesive force F_max (0: off)");
pub const COHESIVE_FRACTION: Parameter = p(
    "cohesion.cohesive.fraction",
    [0.0, 1.0],
    1.0,
    "",
    Live,
    false,
    false,
    "share of the mobile spheres that are cohesive",
);
/// Lubrication cutoff (centre distance). Up to 16, not 20: U0 converges as c⁻² in the cutoff
/// (docs/ACCURACY.md, "Why cutoff 12"), so 16 is within 3 % of the limit while the pair count,
/// ∝ c², stays bounded; from 2 (contact).
pub const LUBRICATION_CUTOFF: Parameter = p(
    "fidelity.lubrication_cutoff",
    [2.0, 16.0],
    4.0,
    "a",
    Live,
    false,
    false,
    "lubrication acts on pairs closer than this (centre distance)",
);
/// Gap clamp ξ_min: gaps below it are clamped in the lubrication functions (a roughness scale).
pub const XI_MIN: Parameter =
    p("fidelity.xi_min", [1e-8, 0.1], 1e-4, "a", Live, false, true, "smallest gap seen by lubrication ξ_min");
/// Grid spacing of the tabulated far-field pair tensor.
pub const SPACING: Parameter =
    p("fidelity.far_field.spacing", [0.02, 1.0], 0.25, "a", Live, false, true, "pair-table grid spacing");
/// Absolute tolerance per entry of the direct Ewald sum.
pub const TOLERANCE: Parameter =
    p("fidelity.far_field.tolerance", [1e-15, 1e-2], 1e-10, "", Live, false, true, "direct Ewald sum tolerance");
/// The spectral far field's tolerance: the absolute one's range from 1e-10, where its grid
/// would grow past what the tolerance buys (the helper's measurements, docs/BENCHMARKS.md).
pub const SPECTRAL_TOLERANCE: Parameter = TOLERANCE.with_min(1e-10);
/// Relative residual ‖b − A x‖/‖b‖ at which the iterative solve stops (see
/// docs/MODEL.md §Iterative solve; docs/BENCHMARKS.md measures the U0 error it leaves).
pub const SOLVER_TOLERANCE: Parameter = p(
    "fidelity.solver_tolerance",
    [1e-14, 1e-2],
    1e-6,
    "",
    Live,
    false,
    true,
    "relative residual at which the iterative solve stops",
);
/// Deflation vectors the iterative solve recycles from one step to the next (docs/MODEL.md
/// §Iterative solve, recycling): each is a vector of the system's length (4 bytes a sphere,
/// 16-bit integers), and each costs about 4N flops per iteration; 0 turns the recycling off.
pub const RECYCLED_VECTORS: Parameter = p(
    "fidelity.recycled_vectors",
    [0.0, 400.0],
    320.0,
    "",
    Live,
    true,
    false,
    "deflation vectors the iterative solve recycles between steps (0: none)",
);
/// From this many spheres (mobile + fixed) the `auto` solver is iterative with the spectral far
/// field: the measured crossover against the direct solve with the pair table, for beds at
/// contact (random beds cross over sooner; docs/BENCHMARKS.md).
pub const ITERATIVE_FROM: usize = 400;

/// Pair table grid nodes allowed (bounds build time and memory for large cells: ~500 bytes a
/// node, 126 MB at the limit, and one Ewald sum each, seconds).
pub const MAX_TABLE_NODES: f64 = 250_000.0;

/// The pair table's grid nodes for cell sides `l` and grid `spacing` (with its padding).
pub fn table_nodes(l: [f64; 3], spacing: f64) -> f64 {
    (0.5 * l[0] / spacing + 4.0) * (0.5 * l[2] / spacing + 4.0)
}

/// The most heap `Simulation::new` may take for any valid scene (bytes): 1 GiB, a quarter of
/// wasm32's 4 GiB address space, what a browser tab can be expected to grant. Each size a
/// scene declares is capped on its own so that their sum stays below it: the spheres by
/// [`MAX_SPHERES`] (kilobytes), the pair table by [`MAX_TABLE_NODES`] (≤ 126 MB, refused in
/// `Scene::validate`), the spectral Ewald grid by its 2^24 nodes (24 bytes a node, ≤ 403 MB;
/// 78 MB measured at 1000 × 2 × 1000 and tolerance 1e-10) and the dense 2N × 2N
/// matrices, made per step, by [`MAX_DENSE_SPHERES`] (128 MB each). tests/props/budget.rs
/// measures the largest accepted scenes against it.
pub const MEMORY_BUDGET: usize = 1 << 30;

/// Longest text `Scene::from_json` and `Case::from_json` read (bytes), refused before parsing:
/// 16 MiB, five times the largest resumed state (a pretty-printed final.json of
/// [`MAX_SPHERES`] spheres with positions and velocities at full precision, ~3 MB), so a parse
/// stays within [`MEMORY_BUDGET`] (tests/props/scene.rs: at most 25 heap bytes per byte of
/// text measured, 64 the bound).
pub const MAX_INPUT_BYTES: usize = 16 << 20;
/// Most values one sweep axis (`--grid`, `--log-grid`) may hold.
pub const MAX_GRID_VALUES: usize = 1000;
/// Most runs (grid points × seeds) one sweep may list: each is a directory and a line of
/// jobs.txt; counted before any is made.
pub const MAX_SWEEP_RUNS: usize = 100_000;

/// `text` if it is at most [`MAX_INPUT_BYTES`] long, else the error naming `field`.
pub fn check_input(field: &str, text: &str) -> Result<()> {
    if text.len() <= MAX_INPUT_BYTES {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("the text is {} bytes; at most {MAX_INPUT_BYTES} bytes are read", text.len()),
        ))
    }
}

/// Every parameter, in the order `stokesbed params` lists them.
pub const PARAMETERS: &[Parameter] = &[
    ST,
    DT,
    GAS_U,
    GAS_WIDTH,
    COHESION_M,
    COHESION_N,
    COHESION_S_F0,
    COHESION_F_MAX,
    COHESIVE_FRACTION,
    LUBRICATION_CUTOFF,
    XI_MIN,
    SPACING,
    TOLERANCE,
    SOLVER_TOLERANCE,
    RECYCLED_VECTORS,
    COUNT,
    CELL[0],
    CELL[1],
    CELL[2],
    SEED,
    TIME,
];

/// The parameter with this dotted key.
pub fn parameter(key: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.key == key)
}

impl Parameter {
    pub const fn range(&self) -> [f64; 2] {
        [self.min, self.max]
    }

    /// The same parameter with a tighter upper end (a spout no wider than the cell).
    pub const fn with_max(self, max: f64) -> Parameter {
        Parameter { max, ..self }
    }

    /// The same parameter with a higher lower end.
    pub const fn with_min(self, min: f64) -> Parameter {
        Parameter { min, ..self }
    }

    /// `v` if it is in range (and whole, for integer parameters); else the error, named by
    /// the key: `st: must be between 0.001 and 10000; got 1e300`.
    pub fn check(&self, v: f64) -> Result<f64> {
        self.check_as(self.key, v)
    }

    /// [`Parameter::check`] naming another field: the solve case and the hydrodynamics call
    /// the cutoff `cutoff`. The message is the same.
    pub fn check_as(&self, field: &str, v: f64) -> Result<f64> {
        let whole = !self.integer || v.fract() == 0.0;
        if v.is_finite() && v >= self.min && v <= self.max && whole {
            Ok(v)
        } else {
            Err(Error::invalid(field, self.message(v)))
        }
    }

    /// Why `v` is refused: `must be between 0.001 and 10000; got 1e300`.
    pub fn message(&self, v: f64) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let bounds = match (self.min.is_finite(), self.max.is_finite()) {
            (true, true) => format!("between {} and {}{unit}", fmt(self.min), fmt(self.max)),
            (true, false) => format!("at least {}{unit}", fmt(self.min)),
            (false, true) => format!("at most {}{unit}", fmt(self.max)),
            (false, false) => "finite".to_string(),
        };
        let whole = if self.integer { "a whole number " } else { "" };
        format!("must be {whole}{bounds}; got {}", fmt(v))
    }

    /// The range as `0.001 … 10000`.
    pub fn range_text(&self) -> String {
        match self.max.is_finite() {
            true => format!("{} … {}", fmt(self.min), fmt(self.max)),
            false => format!("≥ {}", fmt(self.min)),
        }
    }
}

/// A number short and readable: 4 significant digits, no trailing zeros, exponent form for
/// |v| < 1e-3 and |v| ≥ 1e6 (`0.001`, `17.5`, `1e-4`, `1.798e308`, `NaN`, `inf`).
pub fn fmt(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    // Rounding through the decimal exponent form is exact to 4 digits at every magnitude.
    let rounded = format!("{v:.3e}");
    let (mantissa, exponent) = rounded.split_once('e').unwrap_or((&rounded, "0"));
    let r: f64 = rounded.parse().unwrap_or(v);
    if r != 0.0 && (r.abs() < 1e-3 || r.abs() >= 1e6) {
        format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
    } else {
        format!("{r}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_defaults_in_range() {
        for (i, a) in PARAMETERS.iter().enumerate() {
            assert!(PARAMETERS[i + 1..].iter().all(|b| b.key != a.key), "{} twice", a.key);
            assert_eq!(a.check(a.default), Ok(a.default), "{}", a.key);
            assert!(!a.log || a.min > 0.0, "{}: a log scale needs min > 0", a.key);
        }
    }

    #[test]
    fn numbers_print_short() {
        let cases = [
            (1e300, "1e300"),
            (f64::MAX, "1.798e308"),
            (0.001, "0.001"),
            (1e-4, "1e-4"),
            (17.5, "17.5"),
            (10000.0, "10000"),
            (123456.0, "123500"),
            (2e6, "2e6"),
            (0.1 + 0.2, "0.3"),
            (-2.5e-7, "-2.5e-7"),
            (0.0, "0"),
            (5e-324, "4.941e-324"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (v, s) in cases {
            assert_eq!(fmt(v), s);
        }
    }

    #[test]
    fn one_message_format() {
        assert_eq!(ST.check(1e300).unwrap_err().to_string(), "st: must be between 0.001 and 10000; got 1e300");
        assert_eq!(DT.message(5.0), "must be between 1e-4 and 1 a/u_t; got 5");
        assert_eq!(COUNT.message(2.5), "must be a whole number between 1 and 12000; got 2.5");
        assert_eq!(TIME.message(-1.0), "must be at least 0 a/u_t; got -1");
        assert_eq!(GAS_WIDTH.with_max(17.5).message(20.0), "must be between 0 and 17.5 a; got 20");
        assert!(ST.check(f64::NAN).is_err() && ST.check(1e-3).is_ok() && ST.check(1e4).is_ok());
    }
}
