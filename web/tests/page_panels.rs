//! The page model's panels (`stokesbed_web::page`), natively and in the browser page: exports
//! and imports, redraws, display options, the probe, the fidelity selects, rotation, the regime
//! badge and the solver line, with a real engine where a worker would be (page_model.rs: the
//! run itself, sliders, restarts, errors and links).
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::cell::RefCell;
use stokesbed::scene::Mobile;
use stokesbed::stats::regime::Regime;
use stokesbed::Scene;
use stokesbed_web::page::ids::{Chart, Choice, Export};
use stokesbed_web::page::mailbox::{Mailbox, Outbox};
use stokesbed_web::page::regime::{RegimeLog, FIRST_WINDOW_FALLS};
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{key_event, DisplayChange, Download, Effect, Event, Page};
use stokesbed_web::shared::protocol::{BenchScope, FromWorker, RegimeWindow, ToWorker};

mod common;
use common::*;

#[test]
fn exports_save_the_scene_the_series_the_cell_and_the_shown_plots() {
    let mut l = Loop::open("");
    l.frame();
    let effects = l.send(Event::Export(Export::Csv));
    assert!(
        matches!(&effects[0], Effect::Shell(ShellEffect::Download(Download::Text { name, mime: "text/csv", text }))
        if name == "sedimentation-series.csv" && text.starts_with("t,"))
    );
    let before = l.effects.len();
    l.send(Event::Export(Export::Scene));
    let scene = l.effects[before..].iter().find_map(|e| match e {
        Effect::Shell(ShellEffect::Download(Download::Text { name, text, .. })) if name.ends_with(".json") => {
            Some(text.clone())
        }
        _ => None,
    });
    let scene = Scene::from_json(&scene.expect("a scene download")).unwrap();
    assert!(scene.time > 0.0 && matches!(scene.mobile, Mobile::Positions { .. }), "resumable");
    l.send(Event::Display(DisplayChange::Chart(Chart::Hist, true)));
    l.send(Event::Display(DisplayChange::Chart(Chart::Ke, false)));
    let effects = l.send(Event::Export(Export::Plots));
    let Effect::Shell(ShellEffect::Download(Download::Plots { charts, .. })) = &effects[0] else {
        panic!("{effects:?}")
    };
    assert_eq!(charts, &[Chart::Com, Chart::Spread, Chart::Profile, Chart::Hist]);
    let effects = l.send(Event::EffectFailed("export failed: no canvas".into()));
    assert!(effects.contains(&Effect::View(ViewEffect::ShowStatus)) && l.page.status_text().contains("no canvas"));
}

#[test]
fn import_restarts_from_a_scene_file_or_says_what_is_wrong() {
    let mut l = Loop::open("");
    let mut s = Scene::preset("bubbling").unwrap();
    s.name = "mine".into();
    l.send(Event::Import(Ok(s.to_json())));
    assert_eq!(l.engine.simulation().unwrap().scene().name, "mine");
    let effects = l.send(Event::Import(Ok("{\"st\": 1".into())));
    assert!(effects.iter().any(
        |e| matches!(e, Effect::View(ViewEffect::Message { slot: "import", text }) if text.contains("import failed"))
    ));
    assert_eq!(l.page.scene.name, "mine");
}

#[test]
fn redraws_are_asked_once_and_charts_are_throttled() {
    let mut l = Loop::open("");
    l.frame();
    l.frame();
    let asked = l.effects.iter().filter(|e| **e == Effect::Shell(ShellEffect::RequestDraw)).count();
    assert_eq!(asked, 1, "one animation frame pending at a time");
    let effects = l.send(Event::AnimationFrame);
    assert!(
        effects.contains(&Effect::View(ViewEffect::DrawCell))
            && effects.contains(&Effect::View(ViewEffect::DrawCharts))
    );
    assert!(effects.contains(&Effect::Shell(ShellEffect::FirstFrameDrawn)));
    l.frame();
    let effects = l.send(Event::AnimationFrame);
    assert!(
        effects.contains(&Effect::View(ViewEffect::DrawCell))
            && !effects.contains(&Effect::View(ViewEffect::DrawCharts)),
        "charts wait 100 ms"
    );
    assert!(
        effects.contains(&Effect::Shell(ShellEffect::RequestDraw))
            && !effects.contains(&Effect::Shell(ShellEffect::FirstFrameDrawn))
    );
    advance_clock(stokesbed_web::page::CHART_INTERVAL_MS);
    assert!(l.send(Event::AnimationFrame).contains(&Effect::View(ViewEffect::DrawCharts)));
}

#[test]
fn display_options_change_the_drawing_only() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Display(DisplayChange::Trails(true)));
    assert!(l.page.display.trails && posts(&effects).is_empty());
    let effects = l.send(Event::Display(DisplayChange::ToggleLarge));
    assert!(effects.contains(&Effect::View(ViewEffect::ResizeCharts(true))) && l.page.display.large);
    let effects = l.send(Event::Display(DisplayChange::Chart(Chart::Probe, true)));
    assert!(effects.contains(&Effect::View(ViewEffect::ShowChart(Chart::Probe, true))));
}

#[test]
fn the_probe_height_is_checked_and_restarts_the_statistics() {
    let mut l = Loop::open("");
    l.frame();
    l.frame();
    let effects = l.send(Event::Probe("-3".into()));
    assert!(effects
        .iter()
        .any(|e| matches!(e, Effect::View(ViewEffect::Message { slot: "probe", text }) if text.contains("between 0"))));
    let t = l.t();
    l.send(Event::Probe("12".into()));
    assert_eq!(l.page.history.probe_height, 12.0);
    assert!(l.page.history.probe.iter().all(|p| p.0 > t), "the probe's series starts again");
}

#[test]
fn fidelity_selects_and_the_automatic_choice_apply_mid_run() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Choose { choice: Choice::Stepper, value: "backward-euler".into() });
    assert!(posts(&effects).iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "fidelity.stepper")));
    l.frame();
    assert_eq!(l.page.frame.as_ref().unwrap().header.params.stepper, stokesbed::scene::Stepper::BackwardEuler);
    let effects = l.send(Event::Choose { choice: Choice::Tier, value: "magic".into() });
    assert!(posts(&effects).is_empty() && l.page.status_text().contains("must be one of"));
    let effects = l.send(Event::Auto { measure: "trajectory".into(), target: "0.5".into() });
    assert!(posts(&effects).iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "fidelity")));
    assert!(l.page.status_text().contains("chose"));
    let effects = l.send(Event::Auto { measure: "trajectory".into(), target: "x".into() });
    assert!(posts(&effects).is_empty());
    assert!(l.page.fidelity_text().0.len() > 20);
}

#[test]
fn rotating_spheres_turn_on_mid_run_and_say_what_they_change() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Rotation(true));
    assert!(posts(&effects)
        .iter()
        .any(|m| matches!(m, ToWorker::Set { key, value } if key == "fidelity.rotation" && value == "true")));
    l.frame();
    assert!(l.page.scene.fidelity.rotation);
    assert!(l.page.fidelity_text().0.starts_with("Rotating spheres"), "{}", l.page.fidelity_text().0);
    // every stepper integrates the spin: under RK4 too it is sent and runs
    l.send(Event::Rotation(false));
    l.send(Event::Choose { choice: Choice::Stepper, value: "rk4".into() });
    let effects = l.send(Event::Rotation(true));
    assert!(posts(&effects).iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "fidelity.rotation")));
    l.frame();
    assert!(l.page.scene.fidelity.rotation && l.page.error.is_none(), "{}", l.page.status_text());
}

#[test]
fn y_images_need_cohesion() {
    let mut l = Loop::open("");
    let effects = l.send(Event::YImages(true));
    assert!(posts(&effects).is_empty() && l.page.status_text().contains("cohesion is off"));
}

#[test]
fn bench_and_cost_run_in_the_worker_and_fill_their_boxes() {
    let mut l = Loop::open("");
    let effects = l.page.update(Event::Bench { repeats: "500".into(), scope: "large".into() });
    assert!(posts(&effects).contains(&&ToWorker::Bench { repeats: 50, scope: BenchScope::Large }), "repeats clamped");
    for (value, scope) in [("stages", BenchScope::Stages), ("curves", BenchScope::Curves), ("<b>", BenchScope::Large)] {
        let effects = l.page.update(Event::Bench { repeats: "5".into(), scope: value.into() });
        assert!(posts(&effects).contains(&&ToWorker::Bench { repeats: 5, scope }), "{value}");
    }
    l.page.update(Event::Worker(FromWorker::Bench { text: "N table".into() }));
    assert_eq!(l.page.bench_text(), "N table");
    l.page.update(Event::MeasureCost);
    assert!(l.page.costs_text().contains("measuring"));
    l.page.update(Event::Worker(FromWorker::Cost { rows: Vec::new(), done: true }));
    assert!(l.page.costs_text().contains("wasm in this browser"));
}

#[test]
fn keys_play_step_and_reset_except_while_typing() {
    assert_eq!(key_event(" ", "BODY", false), Some(Event::Play));
    assert_eq!(key_event("s", "CANVAS", false), Some(Event::Step));
    assert_eq!(key_event("R", "DIV", false), Some(Event::Reset));
    assert_eq!(key_event(" ", "BUTTON", false), None);
    assert_eq!(key_event("s", "INPUT", false), None);
    assert_eq!(key_event("r", "BODY", true), None);
}

#[test]
fn events_raised_while_one_is_handled_are_queued_never_dropped() {
    let mailbox = Mailbox::default();
    let seen = RefCell::new(Vec::new());
    mailbox.dispatch(1, |e| {
        seen.borrow_mut().push(e);
        if e == 1 {
            // An effect fires two DOM events synchronously.
            mailbox.dispatch(2, |_| panic!("handled re-entrantly"));
            mailbox.dispatch(3, |_| panic!("handled re-entrantly"));
        }
    });
    assert_eq!(*seen.borrow(), vec![1, 2, 3]);
    assert_eq!(mailbox.waiting(), 0);
}

#[test]
fn messages_wait_for_the_worker_to_be_ready() {
    let mut o = Outbox::default();
    assert_eq!(o.send("a".into()), None);
    assert_eq!(o.send("b".into()), None);
    assert_eq!(o.ready(), vec!["a".to_string(), "b".to_string()]);
    assert_eq!(o.send("c".into()), Some("c".to_string()));
    assert!(o.is_ready());
}

#[test]
fn old_format_links_still_open() {
    let scene = Scene::preset("bubbling").unwrap();
    let json = serde_json::json!({"version": 2, "scene": scene, "paused": true, "steps_per_frame": 5});
    let plain = format!("#s={}", stokesbed_web::page::share::base64url_encode(json.to_string().as_bytes()));
    let (page, _) = Page::open(&plain, now).unwrap();
    assert_eq!(page.scene.name, "bubbling");
    assert!(!page.running && page.steps_per_frame == 5);
    let (page, _) = Page::open(&paused_link(scene), now).unwrap();
    assert_eq!(page.scene.name, "bubbling");
}

/// Fragment lengths of resumable links (recorded in docs/BENCHMARKS.md): N = 100 and 2000.
/// Native only: placing 2000 spheres takes seconds in a debug wasm build, and a browser test
/// that holds the page's thread that long trips the runner's 20 s WebDriver timeout.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn resumable_links_stay_short_enough_to_paste() {
    for (n, limit) in [(100usize, 8_000usize), (2000, 150_000)] {
        let mut scene = Scene::preset("sedimentation").unwrap();
        scene = scene
            .with_set("cell", "[120, 2, 150]")
            .and_then(|s| s.with_set("mobile.random.z_range", "[3, 150]"))
            .unwrap();
        // N spheres in all: the distributor's fixed ones and the mobile ones.
        let mobile = n - scene.fixed.len();
        scene = scene.with_set("mobile.random.count", &mobile.to_string()).unwrap();
        let sim = stokesbed::Simulation::new(&scene).unwrap();
        let state = sim.state_scene();
        let fragment = ShareState::new(state.clone(), true, 10).to_fragment();
        println!("resumable link, N = {n}: {} characters", fragment.len());
        assert!(fragment.len() < limit, "N = {n}: {} characters", fragment.len());
        let back = ShareState::from_fragment(&fragment).unwrap().unwrap();
        assert_eq!(back.scene, state, "exact round trip");
    }
}

#[test]
fn the_regime_badge_shows_the_last_window_in_words_and_a_reset_clears_it() {
    let mut l = Loop::open("");
    assert!(l.page.regimes.badge().starts_with("regime: the first label after 50 time units"));
    while l.t() < 51.0 {
        l.frame();
    }
    let w = l.page.regimes.latest().expect("a window by t = 51").clone();
    assert!(l.effects.contains(&Effect::View(ViewEffect::ShowRegime)));
    let badge = l.page.regimes.badge();
    let when = match w.label {
        Regime::Settling => format!("(t 0–49: {FIRST_WINDOW_FALLS})"),
        _ => "(t 0–49)".to_string(),
    };
    assert!(badge.starts_with(&format!("{}: ", w.label.name())) && badge.ends_with(&when), "{badge}");
    // A later window that settles is the regime itself: no note.
    let later = RegimeWindow { t_start: 50.0, t_end: 99.0, label: Regime::Settling, words: "settling: …".into() };
    let mut log = RegimeLog::default();
    log.extend(&[RegimeWindow { t_start: 0.0, t_end: 49.0, ..later.clone() }]);
    assert_eq!(log.badge(), format!("settling: … (t 0–49: {FIRST_WINDOW_FALLS})"));
    log.extend(&[later]);
    assert_eq!(log.badge(), "settling: … (t 50–99)");
    // The strip under h(t): one band per window in the label's colour.
    assert_eq!(l.page.regimes.bands(), vec![(w.t_start, w.t_end, w.label.rgb())]);
    l.send(Event::Reset);
    assert!(l.page.regimes.latest().is_none(), "a fresh run has no window yet");
}

#[test]
fn the_solver_select_applies_mid_run_and_the_perf_line_reports_it() {
    let full = ShareState::new(Scene::preset("sedimentation").unwrap(), false, 1).to_fragment();
    let mut l = Loop::open(&full);
    l.frame();
    assert!(l.page.perf_text().contains(", direct solve"), "{}", l.page.perf_text());
    let effects = l.send(Event::Choose { choice: Choice::Solver, value: "iterative".into() });
    assert!(posts(&effects).iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "fidelity.solver")));
    l.frame();
    l.frame();
    let text = l.page.perf_text();
    assert!(text.contains(", iterative solve (") && text.contains(" iterations, residual "), "{text}");
}
