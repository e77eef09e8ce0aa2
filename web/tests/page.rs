//! Page-side tests: the protocol, the worker's state machine and the plotters chart, run in the
//! browser page (wasm) and natively where no DOM is needed.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed_web::engine::{Engine, Outgoing};
use stokesbed_web::protocol::{FromWorker, ToWorker, PROTOCOL_VERSION};

fn init() -> ToWorker {
    ToWorker::Init { version: PROTOCOL_VERSION, preset: Some("sedimentation".into()), scene: None, seed: Some(3) }
}

fn frames(out: &[Outgoing]) -> Vec<&stokesbed_web::protocol::FrameHeader> {
    out.iter().filter_map(|o| if let Outgoing::Frame(h, _) = o { Some(h) } else { None }).collect()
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
    for msg in [init(), ToWorker::Run, ToWorker::Step { n: 3 }, ToWorker::Set { st: Some(2.5) }, ToWorker::FrameAck] {
        assert_eq!(ToWorker::parse(&msg.to_json()).unwrap(), msg);
    }
    let ready = FromWorker::Ready { version: PROTOCOL_VERSION };
    assert_eq!(FromWorker::parse(&ready.to_json()).unwrap(), ready);
}

#[test]
fn malformed_messages_are_errors_not_crashes() {
    let mut e = Engine::default();
    for bad in ["", "{", r#"{"type":"Warp"}"#, r#"{"type":"Step","n":-1}"#, r#"{"type":"Set","St":2}"#] {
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
    if let Some(Outgoing::Frame(h, pos)) = out.last() {
        assert_eq!(pos.len(), 2 * (h.n_mobile + h.n_fixed));
    }
}

#[test]
fn settings_apply_and_bad_values_are_reported() {
    let mut e = Engine::default();
    e.handle(init());
    e.handle(ToWorker::FrameAck);
    assert!(errors(&e.handle(ToWorker::Set { st: Some(3.0) })).is_empty());
    assert_eq!(e.simulation().unwrap().scene().st, 3.0);
    assert_eq!(errors(&e.handle(ToWorker::Set { st: Some(f64::NAN) })), vec!["invalid".to_string()]);
    assert_eq!(e.simulation().unwrap().scene().st, 3.0, "the last good value stays");
    assert_eq!(errors(&e.handle(ToWorker::SetBudget { steps_per_frame: 0 })), vec!["invalid".to_string()]);
    let old = ToWorker::Init { version: PROTOCOL_VERSION + 1, preset: None, scene: None, seed: None };
    assert_eq!(errors(&e.handle(old)), vec!["version".to_string()]);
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
