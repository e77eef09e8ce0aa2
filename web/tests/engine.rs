//! The worker's side, natively and in the browser page (wasm): the protocol's messages and error
//! codes, the engine's state machine and its timed jobs (Bench, Cost) with a fake clock, the rate
//! meter.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::cell::Cell;
use stokesbed::hydro::resistance::SolveInfo;
use stokesbed::scene::Solver;
use stokesbed::Scene;
use stokesbed_web::shared::protocol::{BenchScope, ErrorCode, FromWorker, ToWorker, PROTOCOL_VERSION};
use stokesbed_web::worker::engine::{Engine, Outgoing};
use stokesbed_web::worker::rate::RateMeter;

thread_local! {
    static NOW: Cell<f64> = const { Cell::new(0.0) };
}

/// A fake clock: every reading is 1 ms after the previous one.
fn fake_now() -> f64 {
    NOW.with(|t| {
        t.set(t.get() + 1.0);
        t.get()
    })
}

/// The page's side of a conversation with an engine: the fake clock, what the engine posts collected.
trait Talk {
    fn send(&mut self, msg: ToWorker) -> Vec<Outgoing>;
    fn send_text(&mut self, text: &str) -> Vec<Outgoing>;
}

impl Talk for Engine {
    fn send(&mut self, msg: ToWorker) -> Vec<Outgoing> {
        self.collect(msg, &fake_now)
    }

    fn send_text(&mut self, text: &str) -> Vec<Outgoing> {
        let mut out = Vec::new();
        self.handle_text(text, &fake_now, &mut |o| out.push(o));
        out
    }
}

fn init() -> ToWorker {
    ToWorker::Init { version: PROTOCOL_VERSION, preset: Some("sedimentation".into()), scene: None, seed: Some(3) }
}

fn frames(out: &[Outgoing]) -> Vec<&stokesbed_web::shared::protocol::FrameHeader> {
    out.iter().filter_map(|o| if let Outgoing::Frame(h, _, _) = o { Some(h.as_ref()) } else { None }).collect()
}

fn errors(out: &[Outgoing]) -> Vec<ErrorCode> {
    out.iter()
        .filter_map(|o| match o {
            Outgoing::Message(FromWorker::Error { code, .. }) => Some(*code),
            _ => None,
        })
        .collect()
}

#[test]
fn messages_round_trip_through_json() {
    let set = ToWorker::Set { key: "gas".into(), value: r#"{"kind":"uniform","u":0.5}"#.into() };
    let scene = ToWorker::Init {
        version: PROTOCOL_VERSION,
        preset: None,
        scene: Some(Box::new(Scene::preset("sedimentation").unwrap())),
        seed: None,
    };
    for msg in [init(), scene, ToWorker::Run, ToWorker::Step { n: 3 }, set, ToWorker::FrameAck, ToWorker::Snapshot] {
        assert_eq!(ToWorker::parse(&msg.to_json()).unwrap(), msg);
    }
    let ready = FromWorker::Ready { version: PROTOCOL_VERSION };
    assert_eq!(FromWorker::parse(&ready.to_json()).unwrap(), ready);
    // A failed setting's cost (NaN) survives the JSON hop as null.
    let failed = stokesbed::study::Cost {
        label: "rk4".into(),
        ms_per_step: f64::NAN,
        steps_per_second: f64::NAN,
        ms_per_time: f64::NAN,
        failure: Some("refused".into()),
    };
    let cost = FromWorker::Cost { rows: vec![failed], done: true };
    match FromWorker::parse(&cost.to_json()).unwrap() {
        FromWorker::Cost { rows, done } => assert!(done && rows[0].ms_per_step.is_nan() && rows[0].failure.is_some()),
        other => panic!("{other:?}"),
    }
    assert_eq!(ToWorker::parse(&ToWorker::Cost { steps: 3 }.to_json()).unwrap(), ToWorker::Cost { steps: 3 });
}

#[test]
fn frames_colour_the_spheres_the_core_made_cohesive() {
    let mut scene = Scene::preset("sedimentation").unwrap();
    scene.cohesion = Some(stokesbed::scene::CohesionSpec {
        m: 4.0,
        n: 2.0,
        s_f0: 0.05,
        f_max: 5.0,
        cohesive: stokesbed::scene::Cohesive::Fraction(0.3),
        y_images: false,
    });
    let mut e = Engine::default();
    let out =
        e.send(ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: None });
    let sim = e.simulation().unwrap();
    let want: Vec<u32> = sim.cohesive().iter().enumerate().filter(|(_, &c)| c).map(|(i, _)| i as u32).collect();
    assert_eq!(want.len(), 30);
    assert_eq!(frames(&out)[0].cohesive.as_ref(), Some(&want));
}

#[test]
fn malformed_messages_are_errors_not_crashes() {
    let mut e = Engine::default();
    for bad in ["", "{", r#"{"type":"Warp"}"#, r#"{"type":"Step","n":-1}"#, r#"{"type":"Set","st":2}"#] {
        let out = e.send_text(bad);
        assert_eq!(errors(&out), vec![ErrorCode::BadMessage], "{bad:?}");
    }
    let out = e.send(ToWorker::Run);
    assert_eq!(errors(&out), vec![ErrorCode::NotInitialised]);
}

#[test]
fn at_most_one_frame_in_flight() {
    let mut e = Engine::default();
    let out = e.send(init());
    assert_eq!(frames(&out).len(), 1);
    assert_eq!(frames(&out)[0].t, 0.0);
    // Running without an ack sends nothing more.
    assert!(frames(&e.send(ToWorker::Run)).is_empty());
    let out = e.send(ToWorker::FrameAck);
    let f = frames(&out);
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].step, 10, "one batch of the default 10 steps per frame");
    assert_eq!(f[0].samples.len(), 10);
    assert!(f[0].t > 0.0);
    match out.last() {
        Some(Outgoing::Frame(h, pos, vel)) => {
            assert_eq!(pos.len(), 2 * (h.n_mobile + h.n_fixed));
            assert_eq!(vel.len(), 2 * h.n_mobile);
            assert!(!h.fresh, "only the first frame of a configuration is fresh");
        }
        other => panic!("expected a frame, got {other:?}"),
    }
    assert!(f[0].params.st > 0.0);
}

#[test]
fn settings_apply_and_bad_values_are_reported() {
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::FrameAck);
    let set = |k: &str, v: &str| ToWorker::Set { key: k.into(), value: v.into() };
    let out = e.send(set("st", "3"));
    assert!(errors(&out).is_empty());
    assert_eq!(e.simulation().unwrap().scene().st, 3.0);
    assert_eq!(frames(&out)[0].params.st, 3.0, "the frame echoes the applied value");
    e.send(ToWorker::FrameAck);
    assert_eq!(errors(&e.send(set("st", "1e9"))), vec![ErrorCode::Invalid]);
    assert_eq!(errors(&e.send(set("st", "\"x\""))), vec![ErrorCode::Invalid]);
    assert_eq!(e.simulation().unwrap().scene().st, 3.0, "the last good value stays");
    assert_eq!(errors(&e.send(set("seed", "4"))), vec![ErrorCode::RestartNeeded]);
    assert_eq!(errors(&e.send(set("cell", "[10,2,10]"))), vec![ErrorCode::RestartNeeded]);
    assert!(errors(&e.send(set("gas", r#"{"kind":"spout","u":1.0,"width":3.5}"#))).is_empty());
    assert!(errors(&e.send(set("fidelity.stepper", "\"rk4\""))).is_empty());
    // A reset keeps the mid-run changes.
    e.send(ToWorker::FrameAck);
    e.send(ToWorker::Reset { seed: None });
    let sim = e.simulation().unwrap();
    assert_eq!((sim.scene().st, sim.time()), (3.0, 0.0));
    assert_eq!(errors(&e.send(ToWorker::SetBudget { steps_per_frame: 0 })), vec![ErrorCode::Invalid]);
    let old = ToWorker::Init { version: PROTOCOL_VERSION + 1, preset: None, scene: None, seed: None };
    assert_eq!(errors(&e.send(old)), vec![ErrorCode::Version]);
}

#[test]
fn snapshot_resumes_where_the_run_is() {
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::FrameAck);
    e.send(ToWorker::Step { n: 20 });
    let out = e.send(ToWorker::Snapshot);
    let Some(Outgoing::Message(FromWorker::Snapshot { t, scene })) = out.first() else {
        panic!("no snapshot: {out:?}")
    };
    assert!(*t > 0.0);
    let resumed = stokesbed::Simulation::new(&Scene::from_json(&scene.to_json()).unwrap()).unwrap();
    assert_eq!(resumed.positions(), e.simulation().unwrap().positions());
    assert_eq!(resumed.velocities(), e.simulation().unwrap().velocities());
    assert_eq!(resumed.time(), *t, "a resumed scene continues its clock");
}

#[test]
fn same_seed_same_trajectory() {
    let run = || {
        let mut e = Engine::default();
        e.send(init());
        e.send(ToWorker::FrameAck);
        e.send(ToWorker::Step { n: 50 });
        e.simulation().unwrap().positions().to_vec()
    };
    assert_eq!(run(), run());
}

#[test]
fn error_codes_keep_their_wire_strings() {
    let wire = [
        (ErrorCode::BadMessage, "bad-message"),
        (ErrorCode::Invalid, "invalid"),
        (ErrorCode::BlowUp, "blow-up"),
        (ErrorCode::NotPositiveDefinite, "not-positive-definite"),
        (ErrorCode::NotConverged, "not-converged"),
        (ErrorCode::RestartNeeded, "restart-needed"),
        (ErrorCode::NotInitialised, "not-initialised"),
        (ErrorCode::Version, "version"),
        (ErrorCode::Panic, "panic"),
        (ErrorCode::Recovered, "recovered"),
    ];
    assert_eq!(wire.len(), ErrorCode::ALL.len());
    for (code, text) in wire {
        assert_eq!(serde_json::to_string(&code).unwrap(), format!("\"{text}\""));
        assert_eq!(serde_json::from_str::<ErrorCode>(&format!("\"{text}\"")).unwrap(), code);
        assert_eq!((code.name(), code.to_string()), (text, text.to_string()));
        assert_eq!(ErrorCode::parse(text).ok(), Some(code));
    }
    assert!(ErrorCode::parse("no-such-code").is_err());
    assert!(serde_json::from_str::<ErrorCode>("\"no-such-code\"").is_err());
    let msg = FromWorker::error(ErrorCode::RestartNeeded, "seed changes the configuration");
    assert!(msg.to_json().contains(r#""code":"restart-needed""#), "{}", msg.to_json());
    assert_eq!(FromWorker::parse(&msg.to_json()).unwrap(), msg);
}

#[test]
fn every_core_error_code_maps_onto_the_enum() {
    // One of each variant of stokesbed::Error (ErrorCode::from matches them exhaustively).
    let core = [
        (stokesbed::Error::invalid("st", "out of range"), ErrorCode::Invalid),
        (stokesbed::Error::BlowUp { step: 7, message: "non-finite velocity".into() }, ErrorCode::BlowUp),
        (stokesbed::Error::NotPositiveDefinite { closest: (0, 1), distance: 2.0 }, ErrorCode::NotPositiveDefinite),
        (stokesbed::Error::NotConverged { iterations: 9, residual: 1e-3, tolerance: 1e-8 }, ErrorCode::NotConverged),
    ];
    for (e, code) in &core {
        assert_eq!(ErrorCode::from(e), *code, "{e}");
    }
}

#[test]
fn rate_meter_counts_over_a_window_and_stops_when_paused() {
    let mut m = RateMeter::default();
    m.record(0.0, 0, 0.0, false);
    assert_eq!((m.steps_per_second(), m.ms_per_step()), (0.0, 0.0));
    // 10 steps of 20 ms each, every 50 ms: the rate appears once 500 ms have passed.
    for k in 1..=9 {
        m.record(50.0 * k as f64, 10, 20.0, true);
        assert_eq!(m.steps_per_second(), 0.0, "window not full at {k}");
    }
    m.record(500.0, 10, 20.0, true);
    assert_eq!((m.steps_per_second(), m.ms_per_step()), (200.0, 2.0));
    // Calls without steps (acks) lengthen the window but add no busy time.
    m.record(600.0, 0, 5.0, true);
    m.record(1000.0, 50, 50.0, true);
    assert_eq!((m.steps_per_second(), m.ms_per_step()), (100.0, 1.0));
    // Paused: no rate; the last ms per step stays.
    m.record(1100.0, 0, 0.0, false);
    assert_eq!((m.steps_per_second(), m.ms_per_step()), (0.0, 1.0));
    // A step while paused (Step) updates ms per step at once.
    m.record(1200.0, 1, 4.0, false);
    assert_eq!((m.steps_per_second(), m.ms_per_step()), (0.0, 4.0));
}

#[test]
fn frames_report_the_rate_of_the_engines_clock() {
    // The clock advances 10 ms per reading: each message reads it twice (start, end).
    let t = Cell::new(0.0);
    let now = || {
        t.set(t.get() + 10.0);
        t.get()
    };
    let mut e = Engine::default();
    e.collect(init(), &now);
    e.collect(ToWorker::SetBudget { steps_per_frame: 1 }, &now);
    e.collect(ToWorker::FrameAck, &now);
    e.collect(ToWorker::Run, &now);
    let mut last = None;
    // The first window after Run holds 24 steps (Run itself steps nothing: a frame is in flight);
    // every later one 25 steps in 500 ms.
    for _ in 0..60 {
        last = frames(&e.collect(ToWorker::FrameAck, &now)).last().map(|f| (f.steps_per_second, f.ms_per_step));
    }
    // One step per message, 10 ms inside the message, 20 ms from one message to the next.
    assert_eq!(last, Some((50.0, 10.0)));
    assert_eq!((e.rate().steps_per_second(), e.rate().ms_per_step()), (50.0, 10.0));
    e.collect(ToWorker::Pause, &now);
    assert_eq!((e.rate().steps_per_second(), e.rate().ms_per_step()), (0.0, 10.0));
}

#[test]
fn bench_job_answers_with_the_table_and_pauses_the_run() {
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::Run);
    assert!(e.running());
    let out = e.send(ToWorker::Bench { repeats: 1, scope: BenchScope::Stages });
    assert!(!e.running(), "the run pauses while the worker benchmarks");
    let texts: Vec<&str> = out
        .iter()
        .filter_map(|o| match o {
            Outgoing::Message(FromWorker::Bench { text }) => Some(text.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(texts.len(), 1, "{out:?}");
    assert!(errors(&out).is_empty());
    let lines: Vec<&str> = texts[0].lines().collect();
    assert!(lines[0].contains("total_ms"), "{}", texts[0]);
    assert_eq!(lines[0], stokesbed::bench::Row::HEADER, "the table of `stokesbed bench`");
    let sizes: Vec<&str> =
        lines[1..].iter().filter(|l| l.contains('+')).filter_map(|l| l.split_whitespace().next()).collect();
    assert_eq!(sizes, ["25+5", "50+5", "100+5", "200+5", "400+5"], "{}", texts[0]);
    assert!(lines.last().unwrap().contains("GFLOP/s"));
    // No run is needed to benchmark.
    let out = Engine::default().send(ToWorker::Bench { repeats: 1, scope: BenchScope::Stages });
    assert!(matches!(out.as_slice(), [Outgoing::Message(FromWorker::Bench { .. })]), "{out:?}");
}

#[test]
fn cost_job_posts_one_message_per_finished_setting() {
    let settings = stokesbed::study::settings();
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::Run);
    // What the sink sees as it is called, not after the job: the page's progressive display.
    let mut seen = Vec::new();
    e.handle(ToWorker::Cost { steps: 1 }, &fake_now, &mut |o| match o {
        Outgoing::Message(FromWorker::Cost { rows, done }) => seen.push((rows, done)),
        other => panic!("unexpected {other:?}"),
    });
    assert!(!e.running(), "the run pauses while the worker measures");
    assert_eq!(seen.len(), settings.len());
    for (k, (rows, done)) in seen.iter().enumerate() {
        assert_eq!(rows.len(), k + 1);
        assert_eq!(*done, k + 1 == settings.len());
        let labels: Vec<&str> = rows.iter().map(|r| r.label.as_str()).collect();
        let want: Vec<&str> = settings[..=k].iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, want);
    }
    let (rows, _) = seen.last().unwrap();
    for r in rows {
        // The fake clock reads 1 ms later each time: one timed step costs 1 ms unless refused.
        assert!(r.failure.is_some() || r.ms_per_step == 1.0, "{r:?}");
    }
    assert!(rows.iter().any(|r| r.failure.is_none()));
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_recovered_engine_resumes_paused_from_the_last_good_state() {
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::FrameAck);
    e.send(ToWorker::Step { n: 5 });
    let last_good = e.simulation().unwrap().clone();
    e.send(ToWorker::FrameAck);
    e.send(ToWorker::InjectPanic);
    let crash = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| e.send(ToWorker::Step { n: 1 })));
    assert!(crash.is_err(), "the injected panic fires inside the step");
    let mut e = Engine::recovered(last_good.clone());
    let out = e.send(ToWorker::FrameAck);
    let f = frames(&out);
    assert_eq!(f.len(), 1);
    assert!(f[0].fresh && !f[0].running);
    assert_eq!((f[0].step, f[0].t), (last_good.steps(), last_good.time()));
    assert_eq!(e.simulation().unwrap().positions(), last_good.positions());
}

/// The regime of the run, window by window, in the frames: the core's classifier on the
/// worker's side, restarted by a change of settings.
#[test]
fn frames_carry_the_regime_windows_as_they_close() {
    let mut e = Engine::default();
    // Free-draining, so that the browser runs it quickly (the labels are the core's tests).
    let scene = Scene::preset("bubbling").unwrap().with_set("fidelity.hydrodynamics", "\"free-draining\"").unwrap();
    let bubbling =
        ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: Some(1) };
    // Sends `msgs` (each frame acknowledged); the windows the frames carried.
    let windows_of = |e: &mut Engine, msgs: Vec<ToWorker>| {
        let mut windows = Vec::new();
        for msg in msgs {
            for out in [e.send(msg), e.send(ToWorker::FrameAck)] {
                windows.extend(frames(&out).iter().flat_map(|h| h.regime.clone()));
            }
        }
        windows
    };
    let step = |n| ToWorker::Step { n };
    let windows = windows_of(&mut e, vec![bubbling, step(560), step(560)]);
    // t = 112: the windows [0, 50) and [50, 100) have closed (sampled once per time unit from
    // the first step on), each with its label in words.
    assert_eq!(windows.len(), 2, "{windows:?}");
    for (k, w) in windows.iter().enumerate() {
        assert!((w.t_start - 50.0 * k as f64 - 0.1).abs() < 1e-6 && (w.t_end - w.t_start - 49.0).abs() < 1e-6, "{w:?}");
        assert!(w.words.starts_with(&format!("{}: ", w.label.name())), "{w:?}");
    }
    // A change of settings starts the windows again from the run's time.
    let set = ToWorker::Set { key: "gas.u".into(), value: "0.3".into() };
    let after = windows_of(&mut e, vec![set, step(600)]);
    assert_eq!(after.len(), 1, "{after:?}");
    assert!((after[0].t_start - 112.1).abs() < 1e-6, "{:?}", after[0]);
    // A reset clears them: the next window starts at the run's start.
    let reset = windows_of(&mut e, vec![ToWorker::Reset { seed: None }, step(520)]);
    assert_eq!(reset.len(), 1, "{reset:?}");
    assert!((reset[0].t_start - 0.1).abs() < 1e-6, "{:?}", reset[0]);
}

#[test]
fn frames_report_the_solver_and_its_iterations() {
    let mut e = Engine::default();
    e.send(init());
    e.send(ToWorker::FrameAck);
    let out = e.send(ToWorker::Step { n: 1 });
    e.send(ToWorker::FrameAck);
    assert_eq!(frames(&out).last().unwrap().solver, Some(SolveInfo::Direct), "100 spheres: direct under auto");
    let out = e.send(ToWorker::Set { key: "fidelity.solver".into(), value: "\"iterative\"".into() });
    assert!(errors(&out).is_empty());
    e.send(ToWorker::FrameAck);
    let out = e.send(ToWorker::Step { n: 2 });
    let h = frames(&out).last().copied().unwrap();
    assert_eq!(h.params.solver, Solver::Iterative);
    match h.solver {
        Some(SolveInfo::Iterative { iterations, residual }) => {
            assert!(iterations > 1 && residual <= stokesbed::parameters::SOLVER_TOLERANCE.default, "{:?}", h.solver)
        }
        other => panic!("{other:?}"),
    }
}

/// Native only: the large beds take seconds in a debug wasm build.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_bench_box_adds_the_large_beds() {
    let out = Engine::default().send(ToWorker::Bench { repeats: 1, scope: BenchScope::Large });
    let Some(Outgoing::Message(FromWorker::Bench { text })) = out.first() else { panic!("{out:?}") };
    let large = text.split_once(stokesbed::bench::large::LargeRow::HEADER).map(|(_, rows)| rows).unwrap_or("");
    // Each bed's row, then its settled steps.
    let (rows, settled): (Vec<&str>, Vec<&str>) =
        large.lines().filter(|l| !l.trim().is_empty()).partition(|l| !l.contains("settled"));
    assert_eq!(rows.len(), stokesbed::bench::large::PAGE_BEDS.len(), "{text}");
    assert_eq!(settled.len(), rows.len(), "{text}");
    assert!(rows.iter().all(|l| l.contains("iterative") && l.contains("spectral")), "{text}");
    assert!(settled.iter().all(|l| l.contains("ms/step") && l.contains("iterations")), "{text}");
}

/// The box's cost-against-N curves (the plot's wasm points): every size by the matrix-free
/// method, the methods holding M∞ as a matrix only within the dense limit, on both beds.
#[test]
fn the_curve_plan_keeps_the_dense_methods_within_their_limit() {
    use stokesbed::bench::large::{curve_plan, Bed, CURVE_DENSE_MAX, CURVE_SIZES};
    use stokesbed::scene::FarField;
    let plan = curve_plan();
    const { assert!(CURVE_DENSE_MAX <= stokesbed::parameters::MAX_DENSE_SPHERES) };
    for bed in [Bed::Random, Bed::Packed] {
        let spectral: Vec<usize> = plan
            .iter()
            .filter(|p| p.bed == bed && matches!(p.far_field, FarField::Spectral { .. }))
            .map(|p| p.n)
            .collect();
        assert_eq!(spectral, CURVE_SIZES, "{bed:?}");
        let dense = plan.iter().filter(|p| p.bed == bed && !matches!(p.far_field, FarField::Spectral { .. }));
        assert!(dense.clone().all(|p| p.n <= CURVE_DENSE_MAX), "{plan:?}");
        assert_eq!(dense.count(), 2 * CURVE_SIZES.iter().filter(|&&n| n <= CURVE_DENSE_MAX).count());
    }
}

/// Frames carry each mobile sphere's orientation while the spheres rotate (the cell view's spin
/// marks), the core's own, and nothing while they do not.
#[test]
fn frames_carry_the_spin_only_when_the_spheres_rotate() {
    for rotation in [false, true] {
        let mut scene = Scene::preset("bubbling").unwrap();
        scene.fidelity.rotation = rotation;
        let mut e = Engine::default();
        e.send(ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: None });
        e.send(ToWorker::Step { n: 5 });
        let out = e.send(ToWorker::FrameAck);
        let f = frames(&out);
        let sim = e.simulation().unwrap();
        let want: Option<Vec<f32>> = rotation.then(|| sim.orientation().iter().map(|&a| a as f32).collect());
        assert_eq!(f.last().expect("a frame").spin, want, "rotation {rotation}");
        assert_eq!(sim.orientation().iter().any(|a| *a != 0.0), rotation);
    }
}
