//! Replay: kept frames within their memory budget, scrubbing back pauses and shows a kept
//! frame, "Resume from here" forks the run in the worker from that frame's exact state.
use stokesbed_web::page::ShellEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;
use common::*;
use stokesbed_web::page::{Effect, Event};
use stokesbed_web::shared::protocol::{FromWorker, ToWorker};
use stokesbed_web::shared::replay::{capacity, Replay, REPLAY_BUDGET, REPLAY_FRAMES};
use stokesbed_web::worker::engine::Outgoing;

#[test]
fn the_kept_frames_stay_within_their_budget_and_a_resumed_step_replaces_what_followed() {
    assert_eq!(capacity(100), REPLAY_FRAMES);
    assert_eq!(capacity(REPLAY_BUDGET), 1);
    assert_eq!(capacity(REPLAY_BUDGET / 10), 10);
    let mut r = Replay::default();
    for step in 1..=20u64 {
        r.push(step, step * 10, REPLAY_BUDGET / 10);
    }
    assert_eq!(r.len(), 10, "ten frames fit the budget");
    assert_eq!((r.get(0).map(|(s, _)| s), r.find(20)), (Some(11), Some(&200)));
    assert!(r.find(5).is_none(), "the oldest went first");
    r.push(15, 1, REPLAY_BUDGET / 10);
    assert_eq!((r.len(), r.find(15), r.find(16)), (5, Some(&1), None), "a fork drops the frames after it");
    r.truncate_after(12);
    assert_eq!(r.index_of(12), Some(1));
}

#[test]
fn scrubbing_back_pauses_and_shows_a_kept_frame() {
    let mut l = Loop::open("");
    for _ in 0..6 {
        l.deliver(3);
        l.send(Event::AnimationFrame);
    }
    let newest = l.page.frame.as_ref().unwrap().header.step;
    let (position, caption) = l.page.replay_text();
    assert_eq!(position, 1000.0, "live: the slider at its end");
    assert!(caption.starts_with("live"), "{caption}");
    let effects = l.send(Event::Scrub(0.0));
    assert!(posts(&effects).contains(&&ToWorker::Pause), "scrubbing pauses the run");
    assert!(l.page.scrubbing());
    let shown = l.page.shown_frame().unwrap().header.step;
    assert!(shown < newest, "the oldest kept frame ({shown}) is shown, not the newest ({newest})");
    assert!(l.page.replay_text().1.starts_with("replay: t = "), "{}", l.page.replay_text().1);
    // Play goes back to the live end without forking.
    let play = l.send(Event::Play);
    assert!(!l.page.scrubbing() && !posts(&play).iter().any(|m| matches!(m, ToWorker::Rewind { .. })));
    // Resume without scrubbing first says what to do.
    let nothing = l.page.update(Event::ResumeHere);
    assert!(posts(&nothing).is_empty());
}

#[test]
fn resume_from_here_forks_the_run_from_the_frame_shown() {
    let mut l = Loop::open("");
    for _ in 0..8 {
        l.deliver(3);
    }
    l.send(Event::Scrub(400.0));
    let frame = l.page.shown_frame().unwrap().clone();
    let (step, t) = (frame.header.step, frame.header.t);
    let resume = l.page.update(Event::ResumeHere);
    assert!(posts(&resume).contains(&&ToWorker::Rewind { step }), "{resume:?}");
    assert!(l.page.history.series.iter().all(|s| s.t <= t), "the series after the fork point go");
    // The worker is paused (scrubbing paused it): the rewind alone puts it at the frame's state.
    let ahead = l.engine.simulation().unwrap().steps();
    assert!(ahead > step, "the worker ran on past the frame shown");
    l.inbox.extend(l.engine.collect(ToWorker::Rewind { step }, &now));
    let sim = l.engine.simulation().unwrap();
    assert_eq!((sim.steps(), sim.time()), (step, t), "back at the frame shown");
    let positions: Vec<f32> =
        sim.positions().iter().chain(sim.fixed()).flat_map(|p| [p[0] as f32, p[1] as f32]).collect();
    assert_eq!(positions, frame.positions, "the exact state of the frame shown");
    let rest = resume
        .into_iter()
        .filter(|e| !matches!(e, Effect::Shell(ShellEffect::Post(ToWorker::Rewind { .. }))))
        .collect();
    l.carry(rest);
    l.deliver(3);
    assert!(l.t() > t, "running again");
    // A step the worker no longer keeps is refused, naming why.
    let out = l.engine.collect(ToWorker::Rewind { step: 10_000_000 }, &now);
    let refused = out.iter().any(
        |o| matches!(o, Outgoing::Message(FromWorker::Error { message, .. }) if message.contains("no longer kept")),
    );
    assert!(refused, "{out:?}");
}

#[test]
fn a_rewind_restores_the_spins_of_rotating_spheres() {
    let mut scene = stokesbed::Scene::preset("bubbling").unwrap();
    scene.mobile = stokesbed::scene::Mobile::Random { count: 20, z_range: Some([3.0, 30.0]) };
    scene.fidelity.rotation = true;
    let mut l = Loop::open(&stokesbed_web::page::share::ShareState::new(scene.clone(), false, 1).to_fragment());
    l.deliver(3);
    let step = l.page.frame.as_ref().expect("a frame").header.step;
    for _ in 0..4 {
        l.deliver(3);
    }
    assert!(l.engine.simulation().unwrap().steps() > step + 2);
    // The same run, natively, to that step: its spins are the ones the rewind must bring back.
    let mut reference = stokesbed::Simulation::new(&scene).unwrap();
    for _ in 0..step {
        reference.step().unwrap();
    }
    assert!(reference.omega().iter().any(|w| *w != 0.0), "the spheres spin");
    l.inbox.extend(l.engine.collect(ToWorker::Rewind { step }, &now));
    let sim = l.engine.simulation().unwrap();
    assert_eq!(sim.steps(), step);
    assert_eq!(sim.omega(), reference.omega(), "the spins of the frame rewound to");
    assert_eq!(sim.positions(), reference.positions());
}
