//! `stokesbed bench --large`: whole steps of wide beds by size and solver
//! (`stokesbed::bench::large`), with the process's peak resident memory after each size.
use stokesbed::bench::large::{large_row, Bed, LargeRow, Method};
use stokesbed::scene::{FarField, Hydrodynamics, Solver, Stepper};

/// What `--large` was asked for.
pub struct LargeOptions {
    pub sizes: Vec<usize>,
    pub solvers: Vec<String>,
    pub bed: String,
    pub tier: String,
    pub far_field: String,
    pub steps: usize,
    /// Deflation vectors the iterative solve recycles (`fidelity.recycled_vectors`).
    pub recycled_vectors: usize,
    /// The stepper (`fidelity.stepper`), the default's when `None`.
    pub stepper: Option<String>,
    /// Rotating spheres (`fidelity.rotation`).
    pub rotation: bool,
    pub json: bool,
}

/// Peak resident set size of this process in MB (Linux `VmHWM`; `None` elsewhere).
pub fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

pub fn large(o: LargeOptions) -> Result<(), String> {
    let bed = match o.bed.as_str() {
        "random" => Bed::Random,
        "packed" => Bed::Packed,
        other => return Err(format!("--bed must be random or packed; got {other:?}")),
    };
    let far_field = FarField::parse(&o.far_field).map_err(|e| e.to_string())?;
    let tier = Hydrodynamics::parse(&o.tier).map_err(|e| e.to_string())?;
    let solvers: Vec<Solver> =
        o.solvers.iter().map(|s| Solver::parse(s)).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    let stepper = o.stepper.as_deref().map(Stepper::parse).transpose().map_err(|e| e.to_string())?.unwrap_or_default();
    let t0 = std::time::Instant::now();
    let now_ms = move || t0.elapsed().as_secs_f64() * 1e3;
    if !o.json {
        println!("{}   peak_MB", LargeRow::HEADER);
    }
    for &n in &o.sizes {
        for &solver in &solvers {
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
pub fn curve_plan() -> Result<(), String> {
    for p in stokesbed::bench::large::curve_plan() {
        println!("{}", serde_json::to_string(&p).map_err(|e| e.to_string())?);
    }
    Ok(())
}
