//! The big screen (`page::cell_fit`, `page::profile`): the cell canvas fills the space the window
//! gives it with its aspect kept, and the projector profile opens from its toggle and its link
//! parameter and stays in every address the page writes.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed_web::page::cell_fit::{self, Window, PAD};
use stokesbed_web::page::profile;
use stokesbed_web::page::{DisplayChange, Effect, Event, ShellEffect, ViewEffect};

mod common;
use common::*;

/// The canvas a cell of `l1 × l3` gets in a window `w × h` whose cell starts `top` px down.
fn canvas(l1: f64, l3: f64, w: f64, h: f64, top: f64, comparing: bool) -> [f64; 2] {
    let avail = cell_fit::available(Window { width: w, height: h, top, comparing });
    cell_fit::canvas_size(l1, l3, 0.0, avail)
}

#[test]
fn the_cell_fills_the_window_with_its_aspect_kept() {
    // A projector, 1920 × 1080, the cell 60 px down (below the header).
    let [w, h] = canvas(17.5, 50.0, 1920.0, 1080.0, 60.0, false);
    assert!(h >= 0.8 * 1080.0, "the narrow cell is {h} px high");
    let [ww, wh] = canvas(70.0, 100.0, 1920.0, 1080.0, 60.0, false);
    assert!(ww >= 0.5 * 1920.0 || wh >= 0.8 * 1080.0, "the wide bed is {ww} × {wh}");
    // One scale for both axes: the drawn cell keeps its aspect.
    for ([cw, ch], [l1, l3]) in [([w, h], [17.5, 50.0]), ([ww, wh], [70.0, 100.0])] {
        let (sx, sz) = ((cw - PAD[0] - PAD[1]) / l1, (ch - PAD[2] - PAD[3]) / l3);
        assert!((sx - sz).abs() <= 1.0 / l1.min(l3), "{sx} vs {sz}");
    }
    // Its bottom stays on the screen.
    assert!(60.0 + h <= 1080.0 && 60.0 + wh <= 1080.0);
    // A phone, 412 px wide: the cell fills the width (less the page's padding), taller cells scroll.
    let [pw, ph] = canvas(17.5, 50.0, 412.0, 915.0, 120.0, false);
    assert!((412.0 - 2.0 * cell_fit::PHONE_PADDING - 1.0..=412.0).contains(&pw), "{pw}");
    assert!(ph > 915.0, "width-bound: {ph}");
    // Two cells compared share the width.
    let [a, _] = canvas(70.0, 100.0, 1920.0, 1080.0, 90.0, true);
    assert!(2.0 * a <= 0.5 * 1920.0, "{a}");
    // However small the window, a cell is still drawn.
    let [sw, sh] = canvas(17.5, 50.0, 100.0, 100.0, 90.0, false);
    assert!(sw >= 1.0 && sh >= cell_fit::MIN_BOX[1] - 1.0, "{sw} × {sh}");
}

#[test]
fn the_pixels_follow_the_screens_pixel_ratio() {
    assert_eq!(cell_fit::pixels([374.0, 1008.0], 1.0), [374, 1008]);
    assert_eq!(cell_fit::pixels([374.0, 1008.0], 2.0), [748, 2016]);
    assert_eq!(cell_fit::pixels([100.0, 50.0], f64::NAN), [100, 50], "an unknown ratio draws at 1");
    assert_eq!(cell_fit::pixels([0.0, 0.0], 1.0), [1, 1]);
}

#[test]
fn the_projector_parameter_rides_on_every_link() {
    assert_eq!(profile::split("#projector=1"), (String::new(), true));
    assert_eq!(
        profile::split("#lesson=sedimentation&step=2&projector=1"),
        ("#lesson=sedimentation&step=2".into(), true)
    );
    assert_eq!(profile::split("#z=abc&projector=0"), ("#z=abc".into(), false));
    assert_eq!(profile::split("#z=abc"), ("#z=abc".into(), false));
    assert_eq!(profile::split(""), (String::new(), false));
    assert_eq!(profile::join("#z=abc", true), "#z=abc&projector=1");
    assert_eq!(profile::join("", true), "#projector=1");
    assert_eq!(profile::join("#lesson=a&step=1", false), "#lesson=a&step=1");
    for link in ["#z=abc", "#lesson=a&step=3", ""] {
        assert_eq!(profile::split(&profile::join(link, true)), (link.to_string(), true));
    }
}

#[test]
fn the_projector_profile_opens_from_its_link_and_its_toggle() {
    // From the link: on at once, and a lesson link keeps both its step and the profile.
    let mut l = Loop::open("#lesson=sedimentation&step=2&projector=1");
    assert!(l.page.display.projector && l.page.lesson.is_some(), "{:?}", l.page.notice);
    assert!(l.effects.contains(&Effect::View(ViewEffect::Profile(true))));
    assert_eq!(l.page.address(), "#lesson=sedimentation&step=2&projector=1");
    // From the toggle: off, then on again; the address follows.
    let effects = l.send(Event::Display(DisplayChange::ToggleProjector));
    assert!(!l.page.display.projector && effects.contains(&Effect::View(ViewEffect::Profile(false))));
    assert!(effects.contains(&Effect::Shell(ShellEffect::SetUrl("#lesson=sedimentation&step=2".into()))));
    let effects = l.send(Event::Display(DisplayChange::ToggleProjector));
    assert!(effects.contains(&Effect::View(ViewEffect::Profile(true))) && !l.page.display.large);
    assert!(l.page.address().ends_with("&projector=1"));
    // A share link keeps it too, and opens with it.
    let mut run = Loop::open("");
    run.send(Event::Display(DisplayChange::ToggleProjector));
    let address = run.page.address();
    assert!(address.starts_with("#z=") && address.ends_with("&projector=1"), "{address}");
    let reopened = Loop::open(&address);
    assert!(reopened.page.display.projector && reopened.page.notice.as_deref().is_some_and(|n| n.contains("shared")));
    // A resize only redraws.
    let mut l = Loop::open("");
    l.frame();
    let effects = l.send(Event::Display(DisplayChange::Resized));
    assert!(posts(&effects).is_empty());
}

#[test]
fn the_view_fits_the_bed_grows_at_once_and_shrinks_after_a_pause() {
    use cell_fit::{bed_height, BedView, BED_HEADROOM, SHRINK_AFTER_MS};
    // The bubbling preset's cell (80 tall): a resting bed's top sphere at 20 is drawn to 30, the
    // next step of 10 above its top (21) and the headroom.
    assert_eq!(bed_height(80.0, Some(20.0)), 30.0);
    assert!(bed_height(80.0, Some(20.0)) >= 20.0 + 1.0 + BED_HEADROOM);
    assert_eq!(bed_height(80.0, Some(0.5)), 10.0, "at least one step");
    // A bed that reaches 80 % of the cell, a riser's spheres wrapping through the top, no sphere:
    // the whole cell.
    assert_eq!(bed_height(80.0, Some(57.5)), 80.0);
    assert_eq!(bed_height(80.0, Some(79.9)), 80.0);
    assert_eq!(bed_height(80.0, None), 80.0);
    assert_eq!(cell_fit::z_top(&[1.0, 3.0, 5.0, 21.5, 9.0, f32::NAN]), Some(21.5));
    assert_eq!(cell_fit::z_top(&[]), None);

    let mut v = BedView::default();
    assert_eq!(v.height(80.0, Some(20.0)), 80.0, "nothing followed yet: the whole cell");
    assert_eq!(v.follow(80.0, Some(20.0), 0.0, true), 30.0);
    // A bubble lifts the top sphere to 27: at once to 40.
    assert_eq!(v.follow(80.0, Some(27.0), 100.0, true), 40.0);
    // It falls back: the view waits, then shrinks; a rise in between restarts the wait.
    assert_eq!(v.follow(80.0, Some(20.0), 200.0, true), 40.0);
    assert_eq!(v.follow(80.0, Some(20.0), 200.0 + 0.5 * SHRINK_AFTER_MS, true), 40.0);
    assert_eq!(v.follow(80.0, Some(27.0), 200.0 + 0.8 * SHRINK_AFTER_MS, true), 40.0);
    assert_eq!(v.follow(80.0, Some(20.0), 200.0 + 1.5 * SHRINK_AFTER_MS, true), 40.0);
    assert_eq!(v.follow(80.0, Some(20.0), 200.0 + 2.0 * SHRINK_AFTER_MS, true), 40.0);
    assert_eq!(v.follow(80.0, Some(20.0), 200.0 + 2.6 * SHRINK_AFTER_MS, true), 30.0);
    // While a clip is recorded the view only grows: the clip keeps its size.
    assert_eq!(v.follow(80.0, Some(27.0), 10_000.0, false), 40.0);
    assert_eq!(v.follow(80.0, Some(20.0), 10_000.0 + 5.0 * SHRINK_AFTER_MS, false), 40.0);
    assert_eq!(v.follow(80.0, Some(44.0), 10_000.0 + 5.0 * SHRINK_AFTER_MS, false), 60.0);
    assert_eq!(v.follow(80.0, Some(20.0), 20_000.0, true), 60.0);
    assert_eq!(v.follow(80.0, Some(20.0), 20_000.0 + SHRINK_AFTER_MS, true), 30.0);
    // A replayed frame whose bed stood higher is never cut: drawn to its own height.
    assert_eq!(v.height(80.0, Some(44.0)), 60.0);
    assert_eq!(v.height(50.0, Some(20.0)), 30.0);
    v.reset();
    assert_eq!(v.height(80.0, Some(20.0)), 80.0);
}

#[test]
fn the_page_fits_the_view_to_the_bed_unless_asked_for_the_whole_cell() {
    use stokesbed::Scene;
    // The bubbling preset (17.5 × 80), its spheres strewn over z 3–50 at the start.
    let scene = Scene::preset("bubbling").unwrap().with_set("fidelity.hydrodynamics", "\"free-draining\"").unwrap();
    let mut l = Loop::open(&paused_link(scene));
    l.frame();
    let frame = l.page.shown_frame().cloned().expect("a frame");
    let l3 = frame.header.cell[2];
    let top = cell_fit::z_top(&frame.positions).unwrap();
    let shown = l.page.shown_height(&frame);
    assert!(shown < l3 && shown >= top + 1.0 + cell_fit::BED_HEADROOM, "shown {shown} of {l3}, top {top}");
    // The view's canvas keeps the drawn part's aspect: taller than it is wide, less than the cell.
    let [w, h] = canvas(17.5, shown, 1920.0, 1080.0, 120.0, false);
    assert!(h / w < l3 / 17.5 && ((h - PAD[2] - PAD[3]) / (w - PAD[0] - PAD[1]) - shown / 17.5).abs() < 0.05);
    for (change, off) in [
        (DisplayChange::WholeCell(true), DisplayChange::WholeCell(false)),
        (DisplayChange::Ghosts(true), DisplayChange::Ghosts(false)),
    ] {
        l.send(Event::Display(change));
        assert_eq!(l.page.shown_height(&frame), l3, "{change:?}: the whole cell");
        l.send(Event::Display(off));
        assert_eq!(l.page.shown_height(&frame), shown, "{off:?}");
    }
}
