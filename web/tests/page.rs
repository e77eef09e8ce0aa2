//! Page-side tests: the protocol, the worker's state machine, the controls' range checks, share
//! links, physical units and the plotters chart, run in the browser page (wasm) and natively
//! where no DOM is needed.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed::Scene;
use stokesbed_web::controls::{self, Change};
use stokesbed_web::engine::{Engine, Outgoing};
use stokesbed_web::protocol::{FromWorker, ToWorker, PROTOCOL_VERSION};
use stokesbed_web::share::{base64url_decode, base64url_encode, ShareState};
use stokesbed_web::units::Physical;

fn init() -> ToWorker {
    ToWorker::Init { version: PROTOCOL_VERSION, preset: Some("sedimentation".into()), scene: None, seed: Some(3) }
}

fn frames(out: &[Outgoing]) -> Vec<&stokesbed_web::protocol::FrameHeader> {
    out.iter().filter_map(|o| if let Outgoing::Frame(h, _, _) = o { Some(h.as_ref()) } else { None }).collect()
}

fn errors(out: &[Outgoing]) -> Vec<String> {
    out.iter()
        .filter_map(|o| match o {
            Outgoing::Message(FromWorker::Error { code, .. }) => Some(code.clone()),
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
        e.handle(ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: None });
    let sim = e.simulation().unwrap();
    let want: Vec<u32> = sim.cohesive().iter().enumerate().filter(|(_, &c)| c).map(|(i, _)| i as u32).collect();
    assert_eq!(want.len(), 30);
    assert_eq!(frames(&out)[0].cohesive.as_ref(), Some(&want));
}

#[test]
fn malformed_messages_are_errors_not_crashes() {
    let mut e = Engine::default();
    for bad in ["", "{", r#"{"type":"Warp"}"#, r#"{"type":"Step","n":-1}"#, r#"{"type":"Set","st":2}"#] {
        let out = e.handle_text(bad);
        assert_eq!(errors(&out), vec!["bad-message".to_string()], "{bad:?}");
    }
    let out = e.handle(ToWorker::Run);
    assert_eq!(errors(&out), vec!["not-initialised".to_string()]);
}

#[test]
fn at_most_one_frame_in_flight() {
    let mut e = Engine::default();
    let out = e.handle(init());
    assert_eq!(frames(&out).len(), 1);
    assert_eq!(frames(&out)[0].t, 0.0);
    // Running without an ack sends nothing more.
    assert!(frames(&e.handle(ToWorker::Run)).is_empty());
    let out = e.handle(ToWorker::FrameAck);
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
    e.handle(init());
    e.handle(ToWorker::FrameAck);
    let set = |k: &str, v: &str| ToWorker::Set { key: k.into(), value: v.into() };
    let out = e.handle(set("st", "3"));
    assert!(errors(&out).is_empty());
    assert_eq!(e.simulation().unwrap().scene().st, 3.0);
    assert_eq!(frames(&out)[0].params.st, 3.0, "the frame echoes the applied value");
    e.handle(ToWorker::FrameAck);
    assert_eq!(errors(&e.handle(set("st", "1e9"))), vec!["invalid".to_string()]);
    assert_eq!(errors(&e.handle(set("st", "\"x\""))), vec!["invalid".to_string()]);
    assert_eq!(e.simulation().unwrap().scene().st, 3.0, "the last good value stays");
    assert_eq!(errors(&e.handle(set("seed", "4"))), vec!["restart-needed".to_string()]);
    assert_eq!(errors(&e.handle(set("cell", "[10,2,10]"))), vec!["restart-needed".to_string()]);
    assert!(errors(&e.handle(set("gas", r#"{"kind":"spout","u":1.0,"width":3.5}"#))).is_empty());
    assert!(errors(&e.handle(set("fidelity.stepper", "\"rk4\""))).is_empty());
    // A reset keeps the mid-run changes.
    e.handle(ToWorker::FrameAck);
    e.handle(ToWorker::Reset { seed: None });
    let sim = e.simulation().unwrap();
    assert_eq!((sim.scene().st, sim.time()), (3.0, 0.0));
    assert_eq!(errors(&e.handle(ToWorker::SetBudget { steps_per_frame: 0 })), vec!["invalid".to_string()]);
    let old = ToWorker::Init { version: PROTOCOL_VERSION + 1, preset: None, scene: None, seed: None };
    assert_eq!(errors(&e.handle(old)), vec!["version".to_string()]);
}

#[test]
fn snapshot_resumes_where_the_run_is() {
    let mut e = Engine::default();
    e.handle(init());
    e.handle(ToWorker::FrameAck);
    e.handle(ToWorker::Step { n: 20 });
    let out = e.handle(ToWorker::Snapshot);
    let Some(Outgoing::Message(FromWorker::Snapshot { t, scene })) = out.first() else {
        panic!("no snapshot: {out:?}")
    };
    assert!(*t > 0.0);
    let resumed = stokesbed::Simulation::new(&Scene::from_json(&scene.to_json()).unwrap()).unwrap();
    assert_eq!(resumed.positions(), e.simulation().unwrap().positions());
    assert_eq!(resumed.velocities(), e.simulation().unwrap().velocities());
}

#[test]
fn same_seed_same_trajectory() {
    let run = || {
        let mut e = Engine::default();
        e.handle(init());
        e.handle(ToWorker::FrameAck);
        e.handle(ToWorker::Step { n: 50 });
        e.simulation().unwrap().positions().to_vec()
    };
    assert_eq!(run(), run());
}

#[test]
fn share_links_round_trip() {
    for data in [&b""[..], b"a", b"ab", b"abc", b"abcd", "χ ≥ 1".as_bytes()] {
        assert_eq!(base64url_decode(&base64url_encode(data)).unwrap(), data);
    }
    for (name, _) in stokesbed::scene::PRESETS {
        let mut scene = Scene::preset(name).unwrap();
        scene.st = 0.123456789012345;
        scene.seed = 987654321;
        let state = ShareState::new(scene, true, 37);
        let fragment = state.to_fragment();
        assert!(fragment.starts_with("#s="));
        assert_eq!(ShareState::from_fragment(&fragment).unwrap(), Some(state), "{name}");
    }
    assert_eq!(ShareState::from_fragment("").unwrap(), None);
    assert_eq!(ShareState::from_fragment("#").unwrap(), None);
}

#[test]
fn bad_or_old_share_links_are_errors_with_a_message() {
    let good = ShareState::new(Scene::preset("sedimentation").unwrap(), false, 10);
    let mut old = serde_json::to_value(&good).unwrap();
    old["version"] = 1.into();
    let old = format!("#s={}", base64url_encode(old.to_string().as_bytes()));
    let mut bad_scene = serde_json::to_value(&good).unwrap();
    bad_scene["scene"]["st"] = (-1.0).into();
    let bad_scene = format!("#s={}", base64url_encode(bad_scene.to_string().as_bytes()));
    for (fragment, words) in [
        ("#s=%%%", "damaged"),
        ("#s=bm90IGpzb24", "damaged"),
        ("#x=1", "not one of ours"),
        (old.as_str(), "older version"),
        (bad_scene.as_str(), "invalid"),
    ] {
        let e = ShareState::from_fragment(fragment).unwrap_err();
        assert!(e.contains(words) && e.contains("defaults"), "{fragment}: {e}");
    }
}

#[test]
fn controls_check_ranges_and_classify_changes() {
    let scene = Scene::preset("sedimentation").unwrap();
    let values = controls::values_of(&scene, &Default::default(), 10);
    assert_eq!(values["st"], 10.0);
    let e = controls::apply("st", 5000.0, &scene, &values).unwrap_err();
    assert!(e.contains("St") && e.contains("1000"), "{e}");
    assert!(controls::apply("count", 2.5, &scene, &values).unwrap_err().contains("whole"));
    assert!(controls::apply("u", f64::NAN, &scene, &values).is_err());
    match controls::apply("st", 2.5, &scene, &values).unwrap() {
        Change::Live { key, value, scene } => assert_eq!((key.as_str(), value.as_str(), scene.st), ("st", "2.5", 2.5)),
        other => panic!("{other:?}"),
    }
    match controls::apply("u", 0.4, &scene, &values).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "gas");
            assert_eq!(scene.gas, stokesbed::scene::Gas::Uniform { u: 0.4 });
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(controls::apply("seed", 7.0, &scene, &values).unwrap(), Change::Restart { .. }));
    assert!(matches!(controls::apply("count", 50.0, &scene, &values).unwrap(), Change::Restart { .. }));
    assert!(controls::apply("count", 1000.0, &scene, &values).is_err(), "too dense to place");
    match controls::apply("fmax", 20.0, &scene, &values).unwrap() {
        Change::Live { key, scene, .. } => assert!(key == "cohesion" && scene.cohesion.is_some()),
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice("tier", "magic", &scene).is_err());
    assert!(matches!(controls::apply_choice("stepper", "rk4", &scene).unwrap(), Change::Live { .. }));
    match controls::apply_choice("far-field", "direct 1e-8", &scene).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "fidelity.far_field");
            assert_eq!(scene.fidelity.far_field, stokesbed::scene::FarField::Direct { tolerance: 1e-8 });
        }
        other => panic!("{other:?}"),
    }
    match controls::apply_choice("cutoff", "8", &scene).unwrap() {
        Change::Live { scene, .. } => assert_eq!(scene.fidelity.lubrication_cutoff, 8.0),
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice("cutoff", "100", &scene).is_err());
    assert!(controls::apply_y_images(true, &scene).unwrap_err().contains("cohesion is off"));
    let cohesive = Scene::preset("mixed-cohesive").unwrap();
    match controls::apply_y_images(true, &cohesive).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "cohesion.y_images");
            assert!(scene.cohesion.unwrap().y_images);
        }
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice("far-field", "table -1", &scene).is_err());
    // The log slider maps its ends and round-trips a value.
    let st = controls::slider("st").unwrap();
    assert_eq!((st.from_position(0.0), st.from_position(1000.0)), (0.01, 1000.0));
    assert_eq!(st.from_position(st.to_position(10.0)), 10.0);
}

#[test]
fn units_match_model_md() {
    // MODEL.md "Dimensional numbers": ρ_p 1670 in air (ρ_f 1.2, μ 1.825e-5, g 9.81).
    for (a_um, u_t, st) in [(5.0, 4.98e-3, 0.507), (10.0, 1.99e-2, 4.05), (30.0, 0.179, 109.0)] {
        let d = Physical { radius: a_um * 1e-6, ..Physical::default() }.derived().unwrap();
        assert!((d.u_t / u_t - 1.0).abs() < 3e-3, "a = {a_um} µm: u_t {}", d.u_t);
        assert!((d.st / st - 1.0).abs() < 5e-3, "a = {a_um} µm: St {}", d.st);
        assert!((d.t_p - a_um * 1e-6 / d.u_t).abs() < 1e-15);
        assert!(!d.outside_stokes);
    }
    let big = Physical { radius: 100e-6, ..Physical::default() }.derived().unwrap();
    assert!(big.re_p > 1.0 && big.outside_stokes);
    assert!(Physical { mu: 0.0, ..Physical::default() }.derived().is_err());
}

#[cfg(target_arch = "wasm32")]
#[test]
fn chart_draws_on_a_page_canvas() {
    use wasm_bindgen::JsCast;
    let doc = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    canvas.set_id("test-chart");
    canvas.set_width(300);
    canvas.set_height(200);
    doc.body().unwrap().append_child(&canvas).unwrap();
    let points: Vec<(f64, f64)> = (0..100).map(|i| (i as f64 * 0.1, 25.0 - 0.1 * i as f64)).collect();
    stokesbed_web::chart::draw_series("test-chart", "h", "h (a)", &points).unwrap();
    let ctx: web_sys::CanvasRenderingContext2d = canvas.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    let pixels = ctx.get_image_data(0.0, 0.0, 300.0, 200.0).unwrap().data();
    let ink = pixels.chunks(4).filter(|p| p[0] < 200 || p[1] < 200 || p[2] < 200).count();
    assert!(ink > 300, "the chart drew almost nothing ({ink} dark pixels)");
    assert!(stokesbed_web::chart::draw_series("no-such-canvas", "h", "h", &points).is_err());
}
