//! `stokesbed bench --large`: whole steps of wide beds by size and solver
//! (`stokesbed::bench::large`), with the process's peak resident memory after each size.
use stokesbed::bench::large::{large_row, Bed, LargeRow, Method};
use stokesbed::scene::{FarField, Hydrodynamics, Solver, Stepper};

/// `stokesbed bench`'s arguments: the stages table, or with `--large` whole steps of wide beds.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Evaluations per size.
    #[arg(long, default_value_t = 30)]
    pub repeats: usize,
    /// Seed of the random placements.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Whole steps of wide bubbling beds instead: these mobile counts
    /// (comma-separated, e.g. 1000,4000,10000), each with its distributor. Peak memory is the
    /// process's: run one size per process to read it per size.
    #[arg(long, value_delimiter = ',')]
    pub large: Vec<usize>,
    /// With --large: solvers to time (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "direct,iterative", value_parser = named::<Solver>(&Solver::NAMES))]
    pub solver: Vec<Solver>,
    /// With --large: how the bed starts, random (the preset's start) or packed (at contact).
    #[arg(long, default_value = "random", value_parser = named::<Bed>(&Bed::NAMES))]
    pub bed: Bed,
    /// With --large: hydrodynamics tier.
    #[arg(long, default_value = "full", value_parser = named::<Hydrodynamics>(&Hydrodynamics::NAMES))]
    pub tier: Hydrodynamics,
    /// With --large: far field, as the study labels it ("table 0.25", "direct 1e-8",
    /// "spectral 1e-6").
    #[arg(long, default_value = "table 0.25")]
    pub far_field: FarField,
    /// With --large: timed steps per size (after one warm-up step).
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// With --large: deflation vectors the iterative solve recycles between steps
    /// (`fidelity.recycled_vectors`; 0 turns the recycling off).
    #[arg(long, default_value_t = stokesbed::parameters::RECYCLED_VECTORS.default as usize)]
    pub recycled_vectors: usize,
    /// With --large: the stepper (the default's when absent).
    #[arg(long, value_parser = named::<Stepper>(&Stepper::NAMES))]
    pub stepper: Option<Stepper>,
    /// With --large: torque-free rotating spheres (`fidelity.rotation`, the dense FT solve).
    #[arg(long)]
    pub rotation: bool,
    /// Print the points of the cost-against-N curves (size, bed, solver, far field; one JSON
    /// object per line) and exit: scripts/cost_plot.py times each with --large.
    #[arg(long)]
    pub curve_plan: bool,
}

/// A parser of one closed set of names (`stokesbed::closed_names!`) whose `--help` lists them.
fn named<T: std::str::FromStr + Clone + Send + Sync + 'static>(
    names: &'static [&'static str],
) -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    // The names are the set's own, so each one parses.
    clap::builder::PossibleValuesParser::new(names).map(|s| match s.parse::<T>() {
        Ok(v) => v,
        Err(_) => unreachable!("{s} is one of the set's names"),
    })
}

/// Peak resident set size of this process in MB (Linux `VmHWM`; `None` elsewhere).
pub fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// `stokesbed bench`: `--curve-plan`, `--large`, or the stages table.
pub fn bench(args: BenchArgs) -> Result<(), String> {
    if args.curve_plan {
        curve_plan()
    } else if !args.large.is_empty() {
        large(&args)
    } else {
        stages(args.json, args.repeats, args.seed)
    }
}

/// The stages of one evaluation per size, a row printed as each completes.
fn stages(json: bool, repeats: usize, seed: u64) -> Result<(), String> {
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    if !json {
        outln!("{}", stokesbed::bench::Row::HEADER);
    }
    // Rows print as they complete; the same table as `Report::table`.
    let mut print = |r: &stokesbed::bench::Row| {
        if !json {
            outln!("{}", r.line());
        }
    };
    let report = stokesbed::bench::run(repeats, seed, &now_ms, &mut print).map_err(|e| e.to_string())?;
    if json {
        outln!("{}", serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?);
    } else {
        outln!("{}", report.peak_line());
    }
    Ok(())
}

/// `--large`: each size with each solver.
fn large(o: &BenchArgs) -> Result<(), String> {
    let (bed, far_field, tier) = (o.bed, o.far_field, o.tier);
    let stepper = o.stepper.unwrap_or_default();
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    if !o.json {
        println!("{}   peak_MB", LargeRow::HEADER);
    }
    for &n in &o.large {
        for &solver in &o.solver {
            let method = Method {
                recycled_vectors: o.recycled_vectors,
                stepper,
                rotation: o.rotation,
                ..Method::new(tier, solver, far_field)
            };
            let row =
                large_row(n, bed, method, o.steps, &now_ms).map_err(|e| format!("N = {n}, {}: {e}", solver.name()))?;
            let rss = peak_rss_mb();
            if o.json {
                let mut v = serde_json::to_value(&row).map_err(|e| e.to_string())?;
                v["peak_rss_mb"] = serde_json::json!(rss);
                println!("{v}");
            } else {
                println!("{}   {}", row.line(), rss.map_or("-".into(), |m| format!("{m:.0}")));
                println!("{}", row.settled_line());
            }
        }
    }
    Ok(())
}

/// `--curve-plan`: the curves' points, one JSON object per line.
fn curve_plan() -> Result<(), String> {
    for p in stokesbed::bench::large::curve_plan() {
        println!("{}", serde_json::to_string(&p).map_err(|e| e.to_string())?);
    }
    Ok(())
}
