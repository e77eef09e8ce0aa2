//! Maps DOM events to page events (wasm only): every listener reads what the user did and
//! dispatches one [`Event`]; nothing here decides anything.
use crate::page::controls::{Apply, SLIDERS};
use crate::page::explore::{SweepKind, SweepRequest, MAX_WORKERS};
use crate::page::ids::{self, Chart, Choice, Export};
use crate::page::{key_event, DisplayChange, Event, LessonEvent};
use crate::shell::dom::{self, input, listen, listen_id};
use crate::shell::export;
use crate::shell::view;
use stokesbed::sweep::point::{GRID_SIZE, RUN_LENGTH};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

fn value(id: &str) -> String {
    input(id).map(|i| i.value()).or_else(|| dom::select(id).map(|s| s.value())).unwrap_or_default()
}

/// Attaches every listener of the page.
pub fn wire(dispatch: fn(Event)) {
    listen_id(ids::PLAY, "click", move |_| dispatch(Event::Play));
    listen_id(ids::STEP, "click", move |_| dispatch(Event::Step));
    listen_id(ids::RESET, "click", move |_| dispatch(Event::Reset));
    listen_id(ids::CONFIRM_YES, "click", move |_| dispatch(Event::Confirm(true)));
    listen_id(ids::CONFIRM_NO, "click", move |_| dispatch(Event::Confirm(false)));
    for s in SLIDERS {
        let (control, range, number) = (s.id, ids::range(s.id.name()), ids::number(s.id.name()));
        let restart = s.apply == Apply::Restart;
        let position = move |id: &str| value(id).parse::<f64>().ok();
        let r = range.clone();
        listen_id(&range, "input", move |_| {
            if let Some(position) = position(&r) {
                dispatch(Event::Slide { control, position, released: false });
            }
        });
        // A live control already applied its value while sliding; a restart asks on release.
        let r = range.clone();
        listen_id(&range, "change", move |_| {
            if let (true, Some(position)) = (restart, position(&r)) {
                dispatch(Event::Slide { control, position, released: true });
            }
        });
        let n = number.clone();
        listen_id(&number, "change", move |_| dispatch(Event::Typed { control, text: value(&n) }));
    }
    listen_id(ids::PRESET, "change", move |_| dispatch(Event::Preset(value(ids::PRESET))));
    listen_id(ids::REPLAY, "input", move |_| {
        if let Ok(position) = value(ids::REPLAY).parse::<f64>() {
            dispatch(Event::Scrub(position));
        }
    });
    listen_id(ids::RESUME_HERE, "click", move |_| dispatch(Event::ResumeHere));
    listen_id(ids::COMPARE_START, "click", move |_| {
        dispatch(Event::Compare { key: value(ids::COMPARE_KEY), value: value(ids::COMPARE_VALUE) })
    });
    listen_id(ids::COMPARE_STOP, "click", move |_| dispatch(Event::StopCompare));
    listen_id(ids::VIEW_MODE, "change", move |_| dispatch(Event::Mode(value(ids::VIEW_MODE))));
    listen_id(ids::LESSON_MENU, "change", move |_| dispatch(Event::Lesson(LessonEvent::Open(value(ids::LESSON_MENU)))));
    for (id, event) in [
        (ids::LESSON_NEXT, LessonEvent::Next),
        (ids::LESSON_BACK, LessonEvent::Back),
        (ids::LESSON_SHOW_ANSWER, LessonEvent::ShowAnswer),
        (ids::LESSON_EXIT, LessonEvent::Exit),
    ] {
        listen_id(id, "click", move |_| dispatch(Event::Lesson(event.clone())));
    }
    for choice in Choice::ALL {
        listen_id(choice.name(), "change", move |_| dispatch(Event::Choose { choice, value: value(choice.name()) }));
    }
    listen_id(ids::AUTO_CHOOSE, "click", move |_| {
        dispatch(Event::Auto { measure: value(ids::AUTO_MEASURE), target: value(ids::AUTO_TARGET) })
    });
    listen_id(ids::Y_IMAGES, "change", move |_| dispatch(Event::YImages(dom::checked(ids::Y_IMAGES))));
    listen_id(ids::ROTATION, "change", move |_| dispatch(Event::Rotation(dom::checked(ids::ROTATION))));
    listen_id(ids::COST_RUN, "click", move |_| dispatch(Event::MeasureCost));
    listen_id(ids::BENCH_RUN, "click", move |_| {
        dispatch(Event::Bench { repeats: value(ids::BENCH_REPEATS), scope: value(ids::BENCH_SCOPE) })
    });
    wire_display(dispatch);
    listen_id(ids::PROBE, "change", move |_| dispatch(Event::Probe(value(ids::PROBE))));
    for kind in Export::ALL {
        listen_id(&kind.button(), "click", move |_| dispatch(Event::Export(kind)));
    }
    listen_id(ids::SHARE, "click", move |_| dispatch(Event::Share));
    wire_map(dispatch);
    listen_id(ids::IMPORT, "change", move |_| read_import(dispatch));
    for id in ids::UNIT_INPUTS {
        listen_id(id, "input", |_| {
            view::show_units();
        });
    }
    listen_id(ids::APPLY_ST, "click", move |_| {
        if let Some(value) = view::show_units() {
            dispatch(Event::Value { control: crate::page::controls::Control::St, value });
        }
    });
    if let Some(doc) = dom::document() {
        listen(&doc, "keydown", move |e| {
            let Some(k) = e.dyn_ref::<web_sys::KeyboardEvent>() else { return };
            let tag = e
                .target()
                .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
                .map(|el| el.tag_name())
                .unwrap_or_default();
            let modified = k.ctrl_key() || k.meta_key() || k.alt_key();
            if let Some(event) = key_event(&k.key(), &tag, modified) {
                e.prevent_default();
                dispatch(event);
            }
        });
    }
    if let Some(w) = web_sys::window() {
        // A pasted share link changes only the fragment: reload to open it.
        listen(&w, "hashchange", |_| {
            if let Some(w) = web_sys::window() {
                let _ = w.location().reload();
            }
        });
    }
}

fn wire_display(dispatch: fn(Event)) {
    listen_id(ids::COLOUR, "change", move |_| {
        dispatch(Event::Display(DisplayChange::BySpeed(value(ids::COLOUR) == "speed")))
    });
    let checkbox = |id: &'static str, change: fn(bool) -> DisplayChange| {
        listen_id(id, "change", move |_| dispatch(Event::Display(change(dom::checked(id)))));
    };
    checkbox(ids::GHOSTS, DisplayChange::Ghosts);
    checkbox(ids::WHOLE_CELL, DisplayChange::WholeCell);
    checkbox(ids::ARROWS, DisplayChange::Arrows);
    checkbox(ids::TRAILS, DisplayChange::Trails);
    for chart in Chart::ALL {
        let id = chart.checkbox();
        let box_id = id.clone();
        listen_id(&id, "change", move |_| dispatch(Event::Display(DisplayChange::Chart(chart, dom::checked(&box_id)))));
    }
    listen_id(ids::LARGE, "click", move |_| dispatch(Event::Display(DisplayChange::ToggleLarge)));
    listen_id(ids::PROJECTOR, "click", move |_| dispatch(Event::Display(DisplayChange::ToggleProjector)));
    // Full screen is the browser's (the Fullscreen API); the page only refits the cell after it.
    listen_id(ids::FULLSCREEN, "click", |_| {
        let Some(doc) = dom::document() else { return };
        if doc.fullscreen_element().is_some() {
            doc.exit_fullscreen();
        } else if let Some(root) = doc.document_element() {
            let _ = root.request_fullscreen();
        }
    });
    if let Some(w) = web_sys::window() {
        listen(&w, "resize", move |_| dispatch(Event::Display(DisplayChange::Resized)));
    }
}

/// Reads the chosen scene file and dispatches its text (or why it could not be read).
fn read_import(dispatch: fn(Event)) {
    let Some(file) = input(ids::IMPORT).and_then(|i| i.files()).and_then(|f| f.get(0)) else { return };
    let ok = Closure::<dyn FnMut(JsValue)>::new(move |text: JsValue| {
        dispatch(Event::Import(Ok(text.as_string().unwrap_or_default())))
    });
    let fail = Closure::<dyn FnMut(JsValue)>::new(move |e: JsValue| dispatch(Event::Import(Err(export::js_error(e)))));
    let _ = file.text().then2(&ok, &fail);
    // One import per file choice: the closures live as long as the page (a few bytes each).
    ok.forget();
    fail.forget();
}

/// The map panel: the pointer over the map (as fractions of its plot area), the sweep buttons,
/// the map file.
fn wire_map(dispatch: fn(Event)) {
    let at = |e: &web_sys::Event| -> Option<(f64, f64)> {
        let m = e.dyn_ref::<web_sys::MouseEvent>()?;
        let canvas = dom::by_id(ids::REGIME_MAP)?.dyn_into::<web_sys::HtmlCanvasElement>().ok()?;
        // The canvas may be drawn smaller than its pixels (CSS max-width): back to canvas pixels.
        let scale = canvas.width() as f64 / canvas.client_width().max(1) as f64;
        let (x, y) = (m.offset_x() as f64 * scale, m.offset_y() as f64 * scale);
        crate::page::regime_map::MAP_LAYOUT.fraction(x, y, canvas.width() as f64, canvas.height() as f64)
    };
    listen_id(ids::REGIME_MAP, "mousemove", move |e| dispatch(Event::MapHover(at(&e))));
    listen_id(ids::REGIME_MAP, "mouseleave", move |_| dispatch(Event::MapHover(None)));
    listen_id(ids::REGIME_MAP, "click", move |e| {
        if let Some((x, y)) = at(&e) {
            dispatch(Event::MapClick { x, y })
        }
    });
    let request = |kind: SweepKind| SweepRequest {
        kind,
        size: value(ids::EXPLORE_SIZE),
        until: value(ids::EXPLORE_UNTIL),
        tier: value(ids::EXPLORE_TIER),
        workers: value(ids::EXPLORE_WORKERS),
    };
    listen_id(ids::EXPLORE, "click", move |_| dispatch(Event::Explore(request(SweepKind::Around))));
    listen_id(ids::FLUIDIZE, "click", move |_| dispatch(Event::Explore(request(SweepKind::Fluidization))));
    listen_id(ids::EXPLORE_CANCEL, "click", move |_| dispatch(Event::CancelSweep));
    listen_id(ids::MAP_SHIPPED, "click", move |_| dispatch(Event::ShippedMap));
    listen_id(ids::MAP_IMPORT, "change", move |_| {
        let Some(file) = input(ids::MAP_IMPORT).and_then(|i| i.files()).and_then(|f| f.get(0)) else { return };
        let name = file.name();
        let n = name.clone();
        let ok = Closure::<dyn FnMut(JsValue)>::new(move |text: JsValue| {
            dispatch(Event::ImportMap { name: n.clone(), text: Ok(text.as_string().unwrap_or_default()) })
        });
        let fail = Closure::<dyn FnMut(JsValue)>::new(move |e: JsValue| {
            dispatch(Event::ImportMap { name: name.clone(), text: Err(export::js_error(e)) })
        });
        let _ = file.text().then2(&ok, &fail);
        ok.forget();
        fail.forget();
    });
    // The limits are the core's (GRID_SIZE, RUN_LENGTH) and the page's (MAX_WORKERS); the default
    // worker count is the browser's cores less the one the main run uses, at least 1.
    let cores = web_sys::window().map_or(2.0, |w| w.navigator().hardware_concurrency()) as usize;
    let workers = cores.saturating_sub(1).clamp(1, MAX_WORKERS) as f64;
    for (id, [lo, hi], default) in [
        (ids::EXPLORE_SIZE, GRID_SIZE.range(), GRID_SIZE.default),
        (ids::EXPLORE_UNTIL, RUN_LENGTH.range(), RUN_LENGTH.default),
        (ids::EXPLORE_WORKERS, [1.0, MAX_WORKERS as f64], workers),
    ] {
        if let Some(i) = input(id) {
            i.set_min(&crate::page::controls::fmt(lo));
            i.set_max(&crate::page::controls::fmt(hi));
            i.set_value(&crate::page::controls::fmt(default));
        }
    }
}
