//! The worker's timed jobs: `stokesbed::bench` and `stokesbed::study::cost` with the engine's clock.
use super::Outgoing;
use crate::protocol::{ErrorCode, FromWorker};
use stokesbed::study;

/// Most repeats per size a page may ask of the benchmark.
pub const MAX_BENCH_REPEATS: u32 = 50;
/// Most timed steps per setting a page may ask of the cost job.
pub const MAX_COST_STEPS: u32 = 1000;

/// Runs `stokesbed::bench` (`repeats` per size, clamped to 1..=[`MAX_BENCH_REPEATS`]) and answers
/// with its table as `stokesbed bench` prints it (`Report::table`), or the core's error.
pub fn bench(repeats: u32, now: &dyn Fn() -> f64) -> Outgoing {
    let repeats = repeats.clamp(1, MAX_BENCH_REPEATS) as usize;
    Outgoing::Message(match stokesbed::bench::run(repeats, 1, now, &mut |_| {}) {
        Ok(report) => FromWorker::Bench { text: report.table() },
        Err(e) => FromWorker::error(ErrorCode::from(&e), e.to_string()),
    })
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
