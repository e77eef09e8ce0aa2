//! Take-home: the clip button starts and stops the recorder, a failure says why; the printable
//! summary holds the run's name, parameters, regime, the lesson step, the cell and the shown
//! plots, and the run's link, with the scene's own text escaped.
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;
use common::*;
use stokesbed_web::page::ids::{Chart, Export};
use stokesbed_web::page::{Download, Effect, Event, Page, LINK_SLOT};

#[test]
fn the_clip_button_records_then_saves_and_a_failure_says_why() {
    let mut l = Loop::open("");
    let start = l.send(Event::Export(Export::Clip));
    assert!(
        start
            .iter()
            .any(|e| matches!(e, Effect::Shell(ShellEffect::Record(Some(n))) if n == "sedimentation-clip.webm")),
        "{start:?}"
    );
    assert!(l.page.recording && start.contains(&Effect::View(ViewEffect::ShowRecording)));
    let stop = l.send(Event::Export(Export::Clip));
    assert!(stop.contains(&Effect::Shell(ShellEffect::Record(None))) && !l.page.recording);
    l.send(Event::Export(Export::Clip));
    l.send(Event::ClipFailed("MediaRecorder is not supported".into()));
    assert!(!l.page.recording);
    assert!(l.page.notice.clone().unwrap_or_default().contains("not supported"));
}

#[test]
fn the_summary_holds_the_run_the_plots_shown_and_its_link() {
    let mut l = Loop::open("");
    l.deliver(6);
    let effects = l.send(Event::Export(Export::Summary));
    let Some(Download::Summary { name, html, canvases }) = effects.iter().find_map(|e| match e {
        Effect::Shell(ShellEffect::Download(d @ Download::Summary { .. })) => Some(d.clone()),
        _ => None,
    }) else {
        panic!("{effects:?}")
    };
    assert_eq!(name, "sedimentation-summary.html");
    assert!(html.contains(&l.page.params_text()) && html.contains("t = "), "the parameters and the time");
    assert!(html.contains("<b>Regime:</b>") && html.contains(LINK_SLOT));
    for chart in &l.page.display.charts {
        assert!(canvases.contains(&chart.canvas()) && html.contains(&format!("data-canvas=\"{}\"", chart.canvas())));
    }
    assert!(canvases.contains(&"cell".to_string()) && html.contains("data-canvas=\"cell\""));
    assert!(!html.contains(&format!("data-canvas=\"{}\"", Chart::Hist.canvas())), "only the plots shown");
    // The scene's own words are text, never markup; a lesson step is in it.
    let mut page = Page::open("#lesson=cohesion&step=2", now).unwrap().0;
    page.scene.description = "<script>alert(1)</script>".into();
    let html = page.summary_html(&[Chart::Com]);
    assert!(!html.contains("<script>") && html.contains("&lt;script&gt;"));
    assert!(html.contains("Cohesion suppresses fluidization") && html.contains("step 2 of"));
}
