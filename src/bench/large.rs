//! Large beds: whole time steps of a wide bubbling bed from N = 100 to 10 000 mobile
//! spheres, by either solver (docs/MODEL.md §Iterative solve), shared by `stokesbed bench --large`
//! and the page's benchmark box. The clock is a callback, as in the stage benchmark.
use crate::error::{Error, Result};
use crate::hydro::resistance::SolveInfo;
use crate::scene::{FarField, Gas, Hydrodynamics, Mobile, Scene, Solver, Stepper};
use crate::Simulation;
use serde::Serialize;

/// Mobile counts of the large-bed benchmark.
pub const LARGE_SIZES: [usize; 5] = [100, 400, 1000, 4000, 10_000];
/// The beds the page's benchmark box adds (iterative solve, spectral far field) and the steps
/// each times: random beds briefly, the packed bed long enough for the recycled deflation to
/// fill (about 10 steps; the median is then a settled step's).
pub const PAGE_BEDS: [(usize, Bed, usize); 3] =
    [(1000, Bed::Random, 3), (1000, Bed::Packed, 20), (4000, Bed::Random, 3)];
/// Timed steps per point of the curves in the page.
pub const PAGE_STEPS: usize = 3;
/// Sizes of the cost-against-N curves (docs/cost-vs-n.png: `scripts/cost_plot.py` natively,
/// the page's benchmark box in wasm).
pub const CURVE_SIZES: [usize; 4] = [100, 400, 1000, 4000];
/// Largest N of the curves' methods that hold M∞ as a matrix.
pub const CURVE_DENSE_MAX: usize = 1000;
/// The spectral far field of the large-bed runs (the wide presets').
pub const SPECTRAL: FarField = crate::hydro::config::LARGE_BED_FAR_FIELD;
/// Width over height of the wide cells (the wide bubbling preset's 70 × 100).
pub const WIDE_ASPECT: f64 = 0.7;
/// Distributor pitch along x (the thesis's 3.5 radii).
pub const DISTRIBUTOR_PITCH: f64 = 3.5;
/// Gap between neighbours in the packed bed: just above ξ_min, so lubrication is at its stiffest.
pub const PACKED_GAP: f64 = 2e-4;

crate::closed_names! {
    /// How the mobile spheres start.
    pub enum Bed("--bed") {
        /// Random placement over the whole cell, as the bubbling preset starts.
        Random = "random",
        /// A triangular lattice at gap [`PACKED_GAP`] resting on the distributor: every sphere at
        /// contact, the hardest case for the iterative solve.
        Packed = "packed",
    }
}

/// One size, one solver: steps timed after a warm-up step, milliseconds.
#[derive(Clone, Debug, Serialize)]
pub struct LargeRow {
    pub mobile: usize,
    pub fixed: usize,
    pub cell: [f64; 3],
    pub bed: Bed,
    pub tier: Hydrodynamics,
    pub solver: Solver,
    pub far_field: String,
    pub stepper: Stepper,
    pub rotation: bool,
    /// Building the simulation (far-field table or sums, placement).
    pub setup_ms: f64,
    pub steps: usize,
    /// Median wall time of one whole step (forces, solve, update, collisions).
    pub ms_per_step: f64,
    /// The same over the last third of the timed steps (at least one): a settled step's, once
    /// a packed bed has relaxed and the recycled deflation has filled.
    pub settled_ms_per_step: f64,
    /// Mean iterations over those steps.
    pub settled_iterations: f64,
    /// Iterations of the iterative solve per step: mean and largest (0 for the direct solve).
    pub iterations_mean: f64,
    pub iterations_max: usize,
}

impl LargeRow {
    pub const HEADER: &'static str =
        "      N+Nf  bed     tier       solver     far field        setup_ms   ms/step  steps/s  iters(mean/max)  stepper";

    pub fn line(&self) -> String {
        format!(
            "{:>10} {:<7} {:<10} {:<10} {:<15} {:>9.0} {:>9.2} {:>8.2}  {:>6.1} / {:<4}  {}",
            format!("{}+{}", self.mobile, self.fixed),
            match self.bed {
                Bed::Random => "random",
                Bed::Packed => "packed",
            },
            self.tier.name(),
            if self.rotation { "dense FT" } else { self.solver.name() },
            self.far_field,
            self.setup_ms,
            self.ms_per_step,
            1e3 / self.ms_per_step,
            self.iterations_mean,
            self.iterations_max,
            self.stepper.name(),
        ) + if self.rotation { " + rotation" } else { "" }
    }

    /// The settled steps in words (the CLI prints it under the row).
    pub fn settled_line(&self) -> String {
        format!(
            "{:>10} settled (median of the last {} steps): {:.2} ms/step, {:.2} steps/s, {:.1} iterations",
            "",
            settled_count(self.steps),
            self.settled_ms_per_step,
            1e3 / self.settled_ms_per_step,
            self.settled_iterations
        )
    }
}

/// Timed steps that count as settled: the last third.
fn settled_count(steps: usize) -> usize {
    steps.div_ceil(3).max(1)
}

/// The wide cell for `n` spheres at the bubbling preset's area fraction (0.36) and aspect 0.7.
pub fn wide_cell(n: usize) -> [f64; 3] {
    let area = n as f64 * std::f64::consts::PI / super::RESIZE_AREA_FRACTION;
    let l3 = (area / WIDE_ASPECT).sqrt();
    let l1 = (l3 * WIDE_ASPECT / DISTRIBUTOR_PITCH).round().max(2.0) * DISTRIBUTOR_PITCH;
    [l1, 2.0, (area / l1).ceil()]
}

/// What a benchmark row runs: the hydrodynamics tier, the solver, the far field and the
/// iterative solve's recycled deflation vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Method {
    pub tier: Hydrodynamics,
    pub solver: Solver,
    pub far_field: FarField,
    pub recycled_vectors: usize,
    pub stepper: Stepper,
    /// Torque-free rotating spheres (`fidelity.rotation`).
    pub rotation: bool,
}

impl Method {
    /// `tier`, `solver` and `far_field` with the default recycling and stepper.
    pub fn new(tier: Hydrodynamics, solver: Solver, far_field: FarField) -> Method {
        Method {
            tier,
            solver,
            far_field,
            recycled_vectors: crate::parameters::RECYCLED_VECTORS.default as usize,
            stepper: Stepper::default(),
            rotation: false,
        }
    }
}

/// The benchmark scene: the bubbling preset (St 10, u* 0.2) in the wide cell for `n`, a
/// distributor every [`DISTRIBUTOR_PITCH`] at z = 1, with `method`.
pub fn wide_scene(n: usize, bed: Bed, method: Method) -> Result<Scene> {
    let mut scene = Scene::preset("bubbling")?;
    let mut cell = wide_cell(n);
    if bed == Bed::Packed {
        // A whole number of lattice pitches across, so the rows close at the gap.
        cell[0] = (cell[0] / (2.0 + PACKED_GAP)).round() * (2.0 + PACKED_GAP);
    }
    scene.name = format!("bench-{n}");
    scene.cell = cell;
    let count = (cell[0] / DISTRIBUTOR_PITCH).round();
    scene.fixed = (0..count as usize).map(|i| [(i as f64 + 0.5) * cell[0] / count, 1.0]).collect();
    scene.mobile = match bed {
        Bed::Random => Mobile::Random { count: n, z_range: Some([3.0, cell[2]]) },
        Bed::Packed => Mobile::Positions { positions: packed(cell, n)?, velocities: None, omega: None },
    };
    scene.gas = Gas::Uniform { u: 0.2 };
    scene.fidelity.hydrodynamics = method.tier;
    scene.fidelity.solver = method.solver;
    scene.fidelity.far_field = method.far_field;
    scene.fidelity.recycled_vectors = method.recycled_vectors;
    scene.fidelity.stepper = method.stepper;
    scene.fidelity.rotation = method.rotation;
    scene.validate()?;
    Ok(scene)
}

/// `n` centres on a triangular lattice at gap [`PACKED_GAP`], rows from z = 3 up (the cell's
/// width is a whole number of pitches).
fn packed(cell: [f64; 3], n: usize) -> Result<Vec<[f64; 2]>> {
    let pitch = 2.0 + PACKED_GAP;
    let per_row = (cell[0] / pitch).round() as usize;
    let rise = pitch * 3f64.sqrt() / 2.0;
    let out: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let (row, col) = (k / per_row, k % per_row);
            [(col as f64 + 0.5 * (row % 2) as f64 + 0.25) * pitch, 3.0 + PACKED_GAP + row as f64 * rise]
        })
        .collect();
    match out.last() {
        Some(p) if p[1] > cell[2] - 1.0 => Err(Error::invalid("mobile", "the packed bed does not fit the cell")),
        _ => Ok(out),
    }
}

/// One point of the cost-against-N curves.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurvePoint {
    pub n: usize,
    pub bed: Bed,
    pub solver: Solver,
    /// As the study labels it (`FarField::label`).
    #[serde(serialize_with = "far_field_label")]
    pub far_field: FarField,
}

fn far_field_label<S: serde::Serializer>(f: &FarField, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(&f.label())
}

/// The curves: on random and packed beds, the direct and the iterative solve with the pair
/// table up to [`CURVE_DENSE_MAX`], and the iterative solve with the spectral far field at
/// every [`CURVE_SIZES`] size; full tier.
pub fn curve_plan() -> Vec<CurvePoint> {
    let table = FarField::default();
    let methods =
        [(Solver::Direct, table, true), (Solver::Iterative, table, true), (Solver::Iterative, SPECTRAL, false)];
    let mut plan = Vec::new();
    for bed in [Bed::Random, Bed::Packed] {
        for (solver, far_field, dense) in methods {
            for n in CURVE_SIZES.into_iter().filter(|&n| !dense || n <= CURVE_DENSE_MAX) {
                plan.push(CurvePoint { n, bed, solver, far_field });
            }
        }
    }
    plan
}

/// Every point of [`curve_plan`], [`PAGE_STEPS`] steps each: [`LargeRow::HEADER`] and one line
/// per point; `progress` sees each line as it completes.
pub fn curve_table(now_ms: &dyn Fn() -> f64, progress: &mut dyn FnMut(&str)) -> Result<String> {
    let mut text = format!("{}\n", LargeRow::HEADER);
    for p in curve_plan() {
        let method = Method::new(Hydrodynamics::Full, p.solver, p.far_field);
        let line = large_row(p.n, p.bed, method, PAGE_STEPS, now_ms)?.line();
        progress(&line);
        text += &line;
        text.push('\n');
    }
    Ok(text)
}

/// The page's large-bed table: [`LargeRow::HEADER`] and one line per [`PAGE_BEDS`] bed, each
/// with its settled steps under it (as `stokesbed bench` prints them).
pub fn page_table(now_ms: &dyn Fn() -> f64) -> Result<String> {
    let mut text = format!("{}\n", LargeRow::HEADER);
    for (n, bed, steps) in PAGE_BEDS {
        let method = Method::new(Hydrodynamics::Full, Solver::Iterative, SPECTRAL);
        let row = large_row(n, bed, method, steps, now_ms)?;
        text += &format!("{}\n{}\n", row.line(), row.settled_line());
    }
    Ok(text)
}

/// Times `steps` steps (after one untimed warm-up step) of [`wide_scene`].
pub fn large_row(n: usize, bed: Bed, method: Method, steps: usize, now_ms: &dyn Fn() -> f64) -> Result<LargeRow> {
    let scene = wide_scene(n, bed, method)?;
    let t0 = now_ms();
    let mut sim = Simulation::new(&scene)?;
    let setup_ms = now_ms() - t0;
    sim.step()?;
    let (mut times, mut iterations) = (Vec::new(), Vec::new());
    for _ in 0..steps.max(1) {
        let t = now_ms();
        sim.step()?;
        times.push(now_ms() - t);
        iterations.push(match sim.solve_info() {
            Some(SolveInfo::Iterative { iterations, .. }) => iterations,
            _ => 0,
        });
    }
    let tail = times.len() - settled_count(times.len());
    let settled_iterations = iterations[tail..].iter().sum::<usize>() as f64 / (iterations.len() - tail) as f64;
    let settled_ms_per_step = super::median(times[tail..].to_vec());
    Ok(LargeRow {
        mobile: n,
        fixed: scene.fixed.len(),
        cell: scene.cell,
        bed,
        tier: method.tier,
        solver: method.solver,
        // What ran: the auto solver may replace the table (`HydroConfig::for_size`).
        far_field: sim.hydro_choice().map_or_else(|| method.far_field.label(), |c| c.far_field),
        stepper: method.stepper,
        rotation: method.rotation,
        setup_ms,
        steps: times.len(),
        ms_per_step: super::median(times),
        settled_ms_per_step,
        settled_iterations,
        iterations_mean: iterations.iter().sum::<usize>() as f64 / iterations.len() as f64,
        iterations_max: iterations.iter().copied().max().unwrap_or(0),
    })
}
