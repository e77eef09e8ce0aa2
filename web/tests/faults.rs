//! Faults on the page's side: a worker that is lost mid-run is replaced by a new one resuming
//! the last good state (and the page says so, and gives up after `MAX_RECOVERIES` in a row); a
//! step that fails keeps the last good state on the page.
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;
use common::*;
use stokesbed::scene::{Hydrodynamics, Mobile, Stepper};
use stokesbed::Scene;
use stokesbed_web::page::controls::Control;
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{Effect, Event, SHARE_REFRESH_MS};
use stokesbed_web::shared::protocol::ToWorker;
use stokesbed_web::worker::engine::Engine;

/// The dead worker's unanswered messages vanish with it; a new one starts empty.
fn lose_worker(l: &mut Loop) -> Vec<Effect> {
    l.inbox.clear();
    l.engine = Engine::default();
    l.send(Event::WorkerLost)
}

fn init_scene(effects: &[Effect]) -> Option<&Scene> {
    posts(effects).into_iter().find_map(|m| match m {
        ToWorker::Init { scene: Some(s), .. } => Some(&**s),
        _ => None,
    })
}

/// Runs until the page has refreshed its resumable state from a snapshot at least once.
fn run_past_a_snapshot(l: &mut Loop) {
    for _ in 0..4 {
        l.deliver(3);
        advance_clock(SHARE_REFRESH_MS / 2.0);
    }
    l.deliver(3);
    assert!(l.page.last_good_state().time > 0.0, "a snapshot came");
}

#[test]
fn a_benchmark_or_cost_measurement_lost_with_the_worker_says_so() {
    let mut l = Loop::open("");
    l.deliver(2);
    // Asked of the worker, which is lost before it answers.
    l.page.update(Event::Bench { repeats: "1".into(), scope: "stages".into() });
    l.page.update(Event::MeasureCost);
    assert!(l.page.bench_text().starts_with("running the benchmark"), "{}", l.page.bench_text());
    let effects = lose_worker(&mut l);
    assert!(
        effects.contains(&Effect::View(ViewEffect::ShowBench))
            && effects.contains(&Effect::View(ViewEffect::ShowCosts)),
        "{effects:?}"
    );
    assert_eq!(l.page.bench_text(), "the worker stopped during the benchmark; run it again");
    assert!(l.page.costs_text().contains("not measured yet"), "{}", l.page.costs_text());
    let status = l.page.status_text();
    assert!(status.contains("(the benchmark and the cost measurement stopped with it)"), "{status}");
}

#[test]
fn a_lost_worker_is_replaced_by_one_resuming_the_last_good_state() {
    let mut l = Loop::open("");
    run_past_a_snapshot(&mut l);
    // A live change after the snapshot: the recovered run has it too.
    l.send(Event::Value { control: Control::St, value: 42.0 });
    let good = l.page.last_good_state();
    let (t_good, t_before) = (good.time, l.t());
    assert!(t_before >= t_good && t_good > 0.0, "{t_good} {t_before}");
    let upto = |l: &Loop| l.page.history.series.iter().filter(|s| s.t <= t_good + 1e-9).count();
    let kept_before = upto(&l);
    assert!(l.page.history.series.iter().any(|s| s.t > t_good + 1e-9), "samples after the snapshot");

    let effects = lose_worker(&mut l);
    assert!(effects.contains(&Effect::Shell(ShellEffect::RestartWorker)), "{effects:?}");
    let resumed = init_scene(&effects).expect("the new worker is initialised");
    assert_eq!(resumed.time, t_good, "it resumes the snapshot's clock");
    assert_eq!(resumed.mobile, good.mobile, "and its exact spheres");
    assert_eq!(resumed.st, 42.0, "with every applied setting");
    assert!(posts(&effects).contains(&&ToWorker::Run), "a running page keeps running");
    let notice = l.page.status_text();
    assert!(notice.contains("worker stopped unexpectedly") && notice.contains("t = "), "{notice}");
    assert_eq!(l.page.workers_lost(), 1);

    // The new worker's frames continue the series from the recovered time; nothing after it stays.
    l.deliver(3);
    assert_eq!(upto(&l), kept_before, "the series up to the recovered time is kept, the rest went");
    let first_t = l.page.history.series.iter().next().map(|s| s.t);
    assert_eq!(first_t, Some(0.0), "from the run's start");
    assert!(l.t() > t_good, "the new worker runs on: {} after {t_good}", l.t());
    let f = l.page.frame.as_ref().unwrap();
    assert!(!f.header.fresh, "to the page the run goes on");

    // Reset goes back to the run's start, not to the recovered state.
    let reset = l.send(Event::Reset);
    assert_eq!(init_scene(&reset).map(|s| s.time), Some(0.0), "{:?}", posts(&reset));
    l.deliver(3);
    assert!(l.t() < t_good, "reset to the start: t = {}", l.t());
}

#[test]
fn a_worker_lost_again_before_a_step_is_given_up_on() {
    let mut l = Loop::open("");
    l.deliver(3);
    for k in 0..stokesbed_web::page::MAX_RECOVERIES {
        // Each new worker dies before it answers.
        let effects = l.page.update(Event::WorkerLost);
        assert!(effects.contains(&Effect::Shell(ShellEffect::RestartWorker)), "replacement {k}");
    }
    let effects = l.page.update(Event::WorkerLost);
    assert!(!effects.contains(&Effect::Shell(ShellEffect::RestartWorker)));
    let status = l.page.status_text();
    assert!(status.contains("stopped 4 times in a row") && status.contains("reload"), "{status}");
    // One that makes steps resets the count.
    let mut l = Loop::open("");
    for _ in 0..5 {
        lose_worker(&mut l);
        l.deliver(3);
        assert!(l.page.error.is_none(), "{:?}", l.page.error);
    }
    assert_eq!(l.page.workers_lost(), 5);
}

#[test]
fn a_step_that_fails_keeps_the_last_good_state_on_the_page() {
    // RK4 with free-draining spheres: stable at St = 10, refused once St drops to 0.01.
    let mut scene = Scene::preset("sedimentation").unwrap();
    scene.fidelity.hydrodynamics = Hydrodynamics::FreeDraining;
    scene.fidelity.stepper = Stepper::Rk4;
    scene.mobile = Mobile::Positions { positions: vec![[5.0, 25.0], [10.0, 30.0]], velocities: None, omega: None };
    let mut l = Loop::open(&ShareState::new(scene, false, 5).to_fragment());
    l.deliver(3);
    run_past_a_snapshot(&mut l);
    let (t, link) = (l.t(), l.page.fragment());
    l.send(Event::Value { control: Control::St, value: 0.01 });
    l.deliver(3);
    let error = l.page.error.clone().unwrap_or_default();
    assert!(error.contains("RK4 is unstable") && error.contains("[blow-up]"), "{error}");
    assert!(!l.page.running, "the run pauses");
    let kept = l.t();
    assert!(kept >= t, "the last good frame stays on the page");
    let status = l.page.status_text();
    assert!(status.contains("RK4"), "the status says why: {status}");
    // The link still reopens a valid run, at a time no later than the last good frame.
    let state = ShareState::from_fragment(&l.page.fragment()).unwrap().unwrap();
    assert!(
        state.scene.time <= kept && state.scene.time >= ShareState::from_fragment(&link).unwrap().unwrap().scene.time
    );
    // A stable St again, and Play goes on from there.
    l.send(Event::Value { control: Control::St, value: 10.0 });
    l.send(Event::Play);
    l.deliver(3);
    assert!(l.t() > kept && l.page.error.is_none(), "{} {:?}", l.t(), l.page.error);
}
