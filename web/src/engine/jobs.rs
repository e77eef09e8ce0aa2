//! The worker's timed jobs: `stokesbed::bench` and `stokesbed::study::cost` with the engine's clock.
use super::Outgoing;
use crate::protocol::{ErrorCode, FromWorker};
use stokesbed::bench::Report;
use stokesbed::study;

/// Most repeats per size a page may ask of the benchmark.
pub const MAX_BENCH_REPEATS: u32 = 50;
/// Most timed steps per setting a page may ask of the cost job.
pub const MAX_COST_STEPS: u32 = 1000;

/// Runs `stokesbed::bench` (`repeats` per size, clamped to 1..=[`MAX_BENCH_REPEATS`]) and answers
/// with its table, or the core's error.
pub fn bench(repeats: u32, now: &dyn Fn() -> f64) -> Outgoing {
    let repeats = repeats.clamp(1, MAX_BENCH_REPEATS) as usize;
    Outgoing::Message(match stokesbed::bench::run(repeats, 1, now, &mut |_| {}) {
        Ok(report) => FromWorker::Bench { text: bench_table(&report) },
        Err(e) => FromWorker::error(ErrorCode::from(&e), e.to_string()),
    })
}

/// The benchmark table, one line per size, then the peak.
pub fn bench_table(report: &Report) -> String {
    let mut text =
        String::from("  N+Nf  direct_ms  table_ms  lub_ms  fact_ms  solve_ms  total_ms  naive_ms  Mflop  GF/s\n");
    for r in &report.rows {
        text.push_str(&format!(
            "{:>4}+{:<2} {:>9.2} {:>9.3} {:>7.3} {:>8.3} {:>9.3} {:>9.3} {:>9.2} {:>6.1} {:>5.1}\n",
            r.mobile,
            r.fixed,
            r.far_field_direct_ms,
            r.far_field_table_ms,
            r.lubrication_ms,
            r.factorisation_ms,
            r.solve_ms,
            r.total_ms,
            r.naive_total_ms,
            r.dense_mflop,
            r.dense_gflops
        ));
    }
    text.push_str(&format!("peak (single-thread faer matmul, wasm): {:.1} GFLOP/s\n", report.peak_gflops));
    text
}

/// Runs `stokesbed::study::cost` on [`study::COST_SCENE`] (`steps` timed steps per setting, clamped
/// to 1..=[`MAX_COST_STEPS`]): posts one `Cost` per finished setting with the rows so far, `done`
/// on the last.
pub fn cost(steps: u32, now: &dyn Fn() -> f64, post: &mut dyn FnMut(Outgoing)) {
    let scene = match stokesbed::Scene::preset(study::COST_SCENE) {
        Ok(s) => s,
        Err(e) => return post(Outgoing::Message(FromWorker::error(ErrorCode::from(&e), e.to_string()))),
    };
    let settings = study::settings();
    let steps = steps.clamp(1, MAX_COST_STEPS) as usize;
    let mut rows = Vec::new();
    let all = study::cost(&scene, &settings, study::COST_WARMUP, steps, now, &mut |c| {
        rows.push(c.clone());
        if rows.len() < settings.len() {
            post(Outgoing::Message(FromWorker::Cost { rows: rows.clone(), done: false }));
        }
    });
    post(Outgoing::Message(FromWorker::Cost { rows: all, done: true }));
}
