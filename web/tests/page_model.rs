//! The page model (`stokesbed_web::page`), natively and in the browser page: events in, effects
//! out, with a real engine on the other end of the loop where a worker would be.
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed::scene::{Gas, Mobile};
use stokesbed::Scene;
use stokesbed_web::page::controls::Control;
use stokesbed_web::page::history::{Ring, TRAIL_FRAMES};
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{Effect, Event, Page};
use stokesbed_web::shared::protocol::{ErrorCode, FromWorker, ToWorker, PROTOCOL_VERSION};
use stokesbed_web::worker::engine::Engine;

mod common;
use common::*;

#[test]
fn opens_the_default_preset_running() {
    let (page, effects) = Page::open("", now).unwrap();
    assert_eq!(page.scene.name, "sedimentation");
    assert!(page.running);
    let p = posts(&effects);
    assert!(matches!(p[0], ToWorker::Init { version: PROTOCOL_VERSION, scene: Some(_), .. }));
    assert_eq!(p[1], &ToWorker::SetBudget { steps_per_frame: 10 });
    assert_eq!(p[2], &ToWorker::Run);
    assert!(
        effects.contains(&Effect::View(ViewEffect::ShowScene))
            && effects.contains(&Effect::View(ViewEffect::ShowStatus))
    );
    assert_eq!(page.status_text(), "loading the worker…");
}

#[test]
fn a_bad_share_link_opens_the_defaults_and_says_why() {
    for bad in ["#nonsense", "#z=!!!", "#z=AAAA", "#s=e30"] {
        let (page, _) = Page::open(bad, now).unwrap();
        assert_eq!(page.scene.name, "sedimentation", "{bad}");
        assert!(page.status_text().contains("opened the defaults"), "{bad}: {}", page.status_text());
    }
}

#[test]
fn every_frame_is_acknowledged_before_anything_else() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Step);
    assert!(effects.iter().any(|e| matches!(e, Effect::Shell(ShellEffect::Post(ToWorker::Step { n: 10 })))));
    let first_frame = l.effects.iter().position(|e| *e == Effect::Shell(ShellEffect::Post(ToWorker::FrameAck)));
    assert!(first_frame.is_some(), "no frame acknowledged");
    assert!(l.page.frame.is_some());
}

#[test]
fn frames_fill_the_series_and_probe_and_a_fresh_frame_clears_them() {
    let mut l = Loop::open("");
    for _ in 0..5 {
        l.frame();
    }
    let n = l.page.history.series.len();
    assert!(n >= 40, "10 samples per frame: {n}");
    assert!(l.page.history.probe.len() >= 4);
    let last = l.page.history.series.last().unwrap().t;
    assert!((last - l.t()).abs() < 1e-9, "the last sample is the frame's time");
    l.send(Event::Reset);
    let first = l.page.history.series.iter().next().unwrap().t;
    assert!(first <= 0.1 && l.page.history.series.len() < n, "reset starts a new history at t = {first}");
}

#[test]
fn rings_drop_the_oldest_beyond_their_cap() {
    let mut r = Ring::new(3);
    for i in 0..5 {
        r.push(i);
    }
    assert_eq!(r.iter().copied().collect::<Vec<_>>(), vec![2, 3, 4]);
    assert_eq!(r.len(), 3);
}

#[test]
fn trails_keep_earlier_positions_up_to_their_cap() {
    let mut l = Loop::open("");
    for _ in 0..(TRAIL_FRAMES + 5) {
        l.frame();
    }
    assert_eq!(l.page.history.trails.len(), TRAIL_FRAMES);
    let n = l.page.frame.as_ref().unwrap().positions.len();
    assert!(l.page.history.trails.iter().all(|t| t.len() == n));
}

#[test]
fn the_cohesive_spheres_are_the_cores() {
    let mut l = Loop::open("");
    l.send(Event::Preset("mixed-cohesive".into()));
    l.send(Event::Confirm(true));
    let expected = l.engine.simulation().unwrap().cohesive().to_vec();
    assert!(expected.iter().any(|&c| c) && expected.iter().any(|&c| !c));
    assert_eq!(l.page.history.cohesive, expected);
}

#[test]
fn csv_has_one_row_per_sample_and_the_probe_where_frames_end() {
    let mut l = Loop::open("");
    for _ in 0..3 {
        l.frame();
    }
    let csv = l.page.history.csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,kinetic_energy,com_height,std_ux,std_uz,std_speed,vf_probe");
    assert_eq!(lines.len() - 1, l.page.history.series.len());
    let with_probe = lines[1..].iter().filter(|l| !l.ends_with(',')).count();
    assert_eq!(with_probe, l.page.history.probe.len(), "one probe value per frame");
    let last: Vec<f64> = lines.last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    let s = l.page.history.series.last().unwrap();
    assert_eq!(last[..3], [s.t, s.kinetic_energy, s.com_height]);
}

#[test]
fn the_series_holds_each_time_once_through_pauses_and_settings() {
    // A frame without new steps (a pause, a value set while paused) re-sends the last sample.
    let mut l = Loop::open("");
    l.frame();
    l.send(Event::Play);
    l.frame();
    l.frame();
    l.send(Event::Typed { control: Control::St, text: "2.5".into() });
    l.frame();
    l.send(Event::Play);
    l.frame();
    let t: Vec<f64> = l.page.history.series.iter().map(|s| s.t).collect();
    assert!(t.len() > 10 && t.windows(2).all(|w| w[1] > w[0]), "sample times {t:?}");
}

#[test]
fn a_live_slider_sets_the_value_mid_run_and_updates_the_link() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Typed { control: Control::St, text: "2.5".into() });
    assert!(posts(&effects).contains(&&ToWorker::Set { key: "st".into(), value: "2.5".into() }));
    assert_eq!(l.page.scene.st, 2.5);
    assert_eq!(l.page.values[&Control::St], 2.5);
    let link = ShareState::from_fragment(url(&effects).unwrap()).unwrap().unwrap();
    assert_eq!(link.scene.st, 2.5);
    l.frame();
    assert_eq!(l.page.frame.as_ref().unwrap().header.params.st, 2.5, "the worker applied it");
}

#[test]
fn sliding_shows_the_number_and_applies_live_values_at_once() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Slide { control: Control::U, position: 500.0, released: false });
    assert!(effects.iter().any(|e| matches!(e, Effect::View(ViewEffect::ShowNumber { control: Control::U, .. }))));
    assert!(matches!(l.page.scene.gas, Gas::Uniform { u } if u > 0.0));
    // A restart control asks only when released.
    let effects = l.send(Event::Slide { control: Control::Count, position: 100.0, released: false });
    assert!(l.page.pending.is_none() && !effects.iter().any(|e| matches!(e, Effect::View(ViewEffect::AskRestart(_)))));
    l.send(Event::Slide { control: Control::Count, position: 100.0, released: true });
    assert!(l.page.pending.is_some());
}

#[test]
fn an_out_of_range_value_is_refused_beside_the_control_and_posts_nothing() {
    let mut l = Loop::open("");
    let st = l.page.scene.st;
    let effects = l.send(Event::Typed { control: Control::St, text: "1e300".into() });
    assert!(posts(&effects).is_empty());
    let msg = effects.iter().find_map(|e| match e {
        Effect::View(ViewEffect::Message { slot: "st", text }) if !text.is_empty() => Some(text.clone()),
        _ => None,
    });
    let msg = msg.expect("a message beside St");
    assert!(msg.len() < 80 && msg.contains("1e300"), "readable numbers: {msg}");
    assert_eq!(l.page.scene.st, st);
    assert!(l.page.status_text().contains(&msg));
    let effects = l.send(Event::Typed { control: Control::St, text: "abc".into() });
    assert!(posts(&effects).is_empty());
}

#[test]
fn a_restart_waits_for_confirmation_and_cancel_keeps_the_run() {
    let mut l = Loop::open("");
    let effects = l.send(Event::Typed { control: Control::Seed, text: "7".into() });
    assert!(effects.iter().any(|e| matches!(e, Effect::View(ViewEffect::AskRestart(t)) if t.contains("seed 7"))));
    assert!(posts(&effects).is_empty(), "nothing restarts before the answer");
    let effects = l.send(Event::Confirm(false));
    assert!(effects.contains(&Effect::View(ViewEffect::CloseConfirm)) && posts(&effects).is_empty());
    assert_ne!(l.page.scene.seed, 7);
    assert!(l.page.status_text().contains("change cancelled"));
    l.send(Event::Typed { control: Control::Seed, text: "7".into() });
    let effects = l.send(Event::Confirm(true));
    assert!(matches!(posts(&effects)[0], ToWorker::Init { scene: Some(s), .. } if s.seed == 7));
    assert_eq!(l.engine.simulation().unwrap().scene().seed, 7);
    assert!(l.page.status_text().contains("restarted"));
}

#[test]
fn a_preset_change_restarts_after_confirmation() {
    let mut l = Loop::open("");
    l.send(Event::Preset("bubbling".into()));
    assert_eq!(l.page.scene.name, "sedimentation");
    l.send(Event::Confirm(true));
    assert_eq!(l.page.scene.name, "bubbling");
    assert_eq!(l.page.frame.as_ref().unwrap().header.params.name, "bubbling");
    let effects = l.send(Event::Preset("no-such-preset".into()));
    assert!(posts(&effects).is_empty() && l.page.pending.is_none());
}

#[test]
fn a_refused_change_takes_the_workers_echo() {
    let mut l = Loop::open("");
    let st = l.page.scene.st;
    l.page.scene.st = 99.0; // the page believes a change the worker never applied
    l.send(Event::Worker(FromWorker::Error { code: ErrorCode::Invalid, message: "st refused".into() }));
    assert!(l.page.status_text().contains("st refused [invalid]"));
    let effects = {
        l.frame();
        l.effects.clone()
    };
    assert_eq!(l.page.scene.st, st, "synced from the echo");
    assert!(effects.contains(&Effect::View(ViewEffect::ShowScene)));
}

#[test]
fn errors_show_until_the_next_action_and_a_trap_keeps_the_panic_report() {
    let mut l = Loop::open("");
    l.send(Event::Worker(FromWorker::Error { code: ErrorCode::Panic, message: "panic in the worker: boom".into() }));
    l.send(Event::WorkerFailed("unreachable executed".into()));
    assert!(l.page.status_text().contains("boom") && !l.page.status_text().contains("unreachable"));
    l.send(Event::Play);
    assert!(!l.page.status_text().contains("error"));
    l.send(Event::WorkerGarbled("malformed worker message".into()));
    assert!(l.page.status_text().contains("malformed worker message"));
}

#[test]
fn a_worker_of_another_protocol_is_reported() {
    let mut l = Loop::open("");
    l.send(Event::Worker(FromWorker::Ready { version: PROTOCOL_VERSION + 1 }));
    assert!(l.page.status_text().contains("reload"));
}

#[test]
fn play_and_pause_follow_the_worker_and_pausing_stores_the_state_in_the_link() {
    let mut l = Loop::open("");
    l.frame();
    l.frame();
    assert!(l.page.running && l.page.play_label() == "Pause");
    let before = l.effects.len();
    l.send(Event::Play); // pause
    assert!(!l.page.running && l.page.play_label() == "Play");
    let link = url(&l.effects[before..]).expect("the link is refreshed on pause");
    let state = ShareState::from_fragment(link).unwrap().unwrap();
    assert!(state.paused);
    assert!((state.scene.time - l.t()).abs() < 1e-12 && l.t() > 0.0, "link at t = {}", state.scene.time);
    assert!(matches!(state.scene.mobile, Mobile::Positions { velocities: Some(_), .. }));
}

#[test]
fn a_shared_link_resumes_the_run_where_it_was() {
    let mut l = Loop::open("");
    for _ in 0..4 {
        l.frame();
    }
    l.send(Event::Play); // pause, so the shared state is the engine's state now
    let effects = l.send(Event::Share);
    assert!(posts(&effects).contains(&&ToWorker::Snapshot));
    let link = l
        .effects
        .iter()
        .rev()
        .find_map(|e| if let Effect::View(ViewEffect::ShowShareLink(f)) = e { Some(f.clone()) } else { None })
        .expect("a share link");
    let a = l.engine.simulation().unwrap();
    assert!(a.time() > 0.0);
    // A fresh page opens the link: the worker starts at the shared time and positions.
    let other = Loop::open(&link);
    assert!(other.page.status_text().contains("run shared at time"), "{}", other.page.status_text());
    assert!(!other.page.running, "shared paused, opens paused");
    let b = other.engine.simulation().unwrap();
    assert_eq!(b.time(), a.time());
    assert_eq!(b.positions(), a.positions());
    assert_eq!(b.velocities(), a.velocities());
    assert_eq!(other.page.frame.as_ref().unwrap().header.t, a.time(), "the page shows the shared time");
}

/// A link refreshed while running resumes the run bit for bit: the opened page's series starts
/// at the shared time (as `stokesbed run` from a final.json does) and repeats the sharing page's
/// samples from there, clock included, and its engine reaches the uninterrupted run's state.
#[test]
fn a_link_taken_mid_run_continues_the_run_bit_for_bit() {
    let mut scene = Scene::preset("bubbling").unwrap();
    scene.mobile = Mobile::Random { count: 20, z_range: Some([3.0, 20.0]) };
    let mut l = Loop::open(&ShareState::new(scene.clone(), false, 10).to_fragment());
    l.frame();
    let before = l.effects.len();
    advance_clock(stokesbed_web::page::SHARE_REFRESH_MS + 1.0);
    l.frame();
    l.frame();
    let link = url(&l.effects[before..]).expect("the running link is refreshed").clone();
    let shared = ShareState::from_fragment(&link).unwrap().unwrap();
    assert!(!shared.paused && shared.scene.time > 0.0, "taken mid-run");
    let other = &mut Loop::open(&link);
    (0..4).for_each(|_| other.frame());
    while l.t() <= other.t() {
        l.frame();
    }
    let bits = |s: &stokesbed::Sample| {
        [s.t, s.kinetic_energy, s.com_height, s.std_ux, s.std_uz, s.std_speed].map(f64::to_bits)
    };
    let theirs: Vec<_> = other.page.history.series.iter().map(bits).collect();
    assert_eq!(theirs[0][0], shared.scene.time.to_bits(), "the series starts at the shared time");
    let ours: Vec<_> = l.page.history.series.iter().map(bits).skip_while(|s| s[0] != theirs[0][0]).collect();
    assert!(theirs.len() > 30 && ours.len() > theirs.len(), "{} samples resumed, {} kept", theirs.len(), ours.len());
    assert!(ours[..theirs.len()] == theirs[..], "the resumed series repeats the run's");
    // The uninterrupted run, stepped to the resumed engine's step by the core alone.
    let resumed = other.engine.simulation().unwrap();
    let mut whole = stokesbed::Simulation::new(&scene).unwrap();
    let steps = (shared.scene.time / scene.dt).round() as u64 + resumed.steps();
    (0..steps).for_each(|_| whole.step().unwrap());
    let state = |s: &stokesbed::Simulation| {
        let all = s.positions().iter().chain(s.velocities()).flatten().map(|x| x.to_bits());
        (s.time().to_bits(), all.collect::<Vec<_>>())
    };
    assert!(state(resumed) == state(&whole), "the resumed engine is at the uninterrupted run's state");
}

#[test]
fn a_snapshot_asked_for_before_a_restart_does_not_reach_the_link() {
    let mut l = Loop::open("");
    l.frame();
    l.page.update(Event::Share); // not carried to the engine: the answer comes late
    l.send(Event::Preset("bubbling".into()));
    l.send(Event::Confirm(true));
    let old = Engine::default().collect(
        ToWorker::Init { version: PROTOCOL_VERSION, preset: Some("sedimentation".into()), scene: None, seed: None },
        &now,
    );
    assert!(!old.is_empty());
    let stale = FromWorker::Snapshot { t: 3.0, scene: Box::new(Scene::preset("sedimentation").unwrap()) };
    let effects = l.send(Event::Worker(stale));
    assert!(url(&effects).is_none(), "a stale state never becomes the link");
}

#[test]
fn the_running_link_is_refreshed_every_few_seconds() {
    let mut l = Loop::open("");
    l.frame();
    let asked =
        |l: &Loop| l.effects.iter().filter(|e| **e == Effect::Shell(ShellEffect::Post(ToWorker::Snapshot))).count();
    let before = asked(&l);
    l.frame();
    assert_eq!(asked(&l), before, "not on every frame");
    advance_clock(stokesbed_web::page::SHARE_REFRESH_MS + 1.0);
    l.frame();
    assert_eq!(asked(&l), before + 1);
}
