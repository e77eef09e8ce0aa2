//! The worker's jobs that run to the end inside one message: `stokesbed::bench` and
//! `stokesbed::study::cost` timed with the engine's clock, and a sweep point.
use super::Outgoing;
use crate::shared::protocol::{BenchScope, ErrorCode, FromWorker};
use stokesbed::study;
use stokesbed::sweep::point::PointRun;

/// Steps between progress checks of a sweep point.
const SWEEP_SLICE: u64 = 20;

/// Most repeats per size a page may ask of the benchmark.
pub const MAX_BENCH_REPEATS: u32 = 50;
/// Most timed steps per setting a page may ask of the cost job.
pub const MAX_COST_STEPS: u32 = 1000;

/// Runs what `scope` names: `stokesbed::bench` (`repeats` per size, clamped to
/// 1..=[`MAX_BENCH_REPEATS`]), then for `Large` the large beds' whole steps
/// (`bench::large::page_table`), or for `Curves` only the cost-against-N curves
/// (`bench::large::curve_table`). Answers with the tables as `stokesbed bench` and
/// `stokesbed bench --large` print them, or the core's error.
pub fn bench(repeats: u32, scope: BenchScope, now: &dyn Fn() -> f64) -> Outgoing {
    use stokesbed::bench::large;
    let repeats = repeats.clamp(1, MAX_BENCH_REPEATS) as usize;
    let stages = || stokesbed::bench::run(repeats, 1, now, &mut |_| {}).map(|report| report.table());
    let tables = match scope {
        BenchScope::Stages => stages(),
        BenchScope::Large => stages().and_then(|t| Ok(format!("{t}\n{}", large::page_table(now)?))),
        BenchScope::Curves => large::curve_table(now, &mut |_| {}),
    };
    Outgoing::Message(match tables {
        Ok(text) => FromWorker::Bench { text },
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

/// Runs one sweep point ([`PointRun`]): posts `SweepProgress` every tenth of the run and then
/// `SweepPoint` with the result or the error, and the wall time by `now`.
pub fn sweep_point(
    id: u32,
    scene: &stokesbed::Scene,
    until: f64,
    now: &dyn Fn() -> f64,
    post: &mut dyn FnMut(Outgoing),
) {
    let started = now();
    let mut run_to_end = || -> stokesbed::Result<stokesbed::sweep::RunResult> {
        let mut run = PointRun::new(scene, until)?;
        let mut reported = 0.0;
        while !run.done() {
            run.advance(SWEEP_SLICE)?;
            if run.progress() >= reported + 0.1 && !run.done() {
                reported = run.progress();
                post(Outgoing::Message(FromWorker::SweepProgress { id, fraction: reported }));
            }
        }
        Ok(run.result())
    };
    let (result, error) = match run_to_end() {
        Ok(r) => (Some(r), None),
        Err(e) => (None, Some(e.to_string())),
    };
    post(Outgoing::Message(FromWorker::SweepPoint { id, result, error, seconds: (now() - started) / 1000.0 }));
}
