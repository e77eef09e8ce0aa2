//! Carries out the page model's effects in the browser: view effects through `view::show`, the
//! shell's own (posting to the workers, starting and stopping them, animation frames, the address
//! bar, clips and downloads) here. Both enums are matched exhaustively.
use crate::page::ids;
use crate::page::{Download, Effect, Event, Page, ShellEffect, ViewEffect};
use crate::shared::protocol::FromWorker;
use crate::shell::{export, link::Link, view};
use js_sys::Reflect;
use wasm_bindgen::prelude::*;

/// The page's workers: the main run, the numbered sweep workers and a comparison's run B.
pub struct Workers {
    pub main: Link,
    pub sweepers: Vec<Link>,
    pub compare: Option<Link>,
}

impl Workers {
    pub fn new(main: Link) -> Workers {
        Workers { main, sweepers: Vec::new(), compare: None }
    }

    /// A worker that says Ready gets the messages held for it.
    pub fn on_event(&mut self, event: &Event) {
        match event {
            Event::Worker(FromWorker::Ready { .. }) => self.main.ready(),
            Event::CompareWorker(FromWorker::Ready { .. }) => self.compare.iter_mut().for_each(Link::ready),
            Event::SweepWorker { worker, message: FromWorker::Ready { .. } } => {
                self.sweepers.get_mut(*worker).into_iter().for_each(Link::ready)
            }
            _ => {}
        }
    }
}

/// The page's clock (ms).
pub fn now() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or_else(js_sys::Date::now, |p| p.now())
}

/// One effect; `dispatch` takes the events an effect raises (a failure, an animation frame).
pub fn carry_out(page: &Page, workers: &mut Workers, effect: &Effect, dispatch: fn(Event)) {
    match effect {
        Effect::View(ViewEffect::DrawCell) => {
            let start = now();
            view::show(page, &ViewEffect::DrawCell);
            // Benchmark hooks: cells drawn so far and their total time on the main thread
            // (scripts/map_bench.py takes frames per second, scripts/draw_bench.py the time).
            add_to_window("stokesbedCellDrawMs", now() - start);
            add_to_window("stokesbedCellDraws", 1.0);
        }
        Effect::View(v) => view::show(page, v),
        Effect::Shell(s) => shell(workers, s, dispatch),
    }
}

fn shell(workers: &mut Workers, effect: &ShellEffect, dispatch: fn(Event)) {
    match effect {
        ShellEffect::Post(msg) => workers.main.post(msg.to_json()),
        ShellEffect::PostRaw(text) => workers.main.post(text.clone()),
        ShellEffect::RequestDraw => {
            let cb = Closure::once_into_js(move || dispatch(Event::AnimationFrame));
            if let Some(w) = web_sys::window() {
                let _ = w.request_animation_frame(cb.unchecked_ref());
            }
        }
        ShellEffect::FirstFrameDrawn => {
            if let Some(w) = web_sys::window() {
                let _ = Reflect::set(&w, &"stokesbedFirstFrameMs".into(), &now().into());
            }
        }
        ShellEffect::SetUrl(fragment) => set_url(fragment),
        ShellEffect::StartSweepWorkers(n) => {
            for w in workers.sweepers.len()..*n {
                match Link::start_sweep(dispatch, w) {
                    Ok(link) => workers.sweepers.push(link),
                    Err(e) => web_sys::console::error_2(&"stokesbed: a sweep worker did not start".into(), &e),
                }
            }
        }
        ShellEffect::StopSweepWorkers => workers.sweepers.drain(..).for_each(|l| l.terminate()),
        ShellEffect::PostSweep { worker, message } => match workers.sweepers.get_mut(*worker) {
            Some(l) => l.post(message.to_json()),
            None => dispatch(Event::SweepWorkerFailed { worker: *worker, message: "the worker did not start".into() }),
        },
        ShellEffect::Record(Some(name)) => {
            if let Err(e) = export::start_clip(name, move |e| dispatch(Event::ClipFailed(e))) {
                dispatch(Event::ClipFailed(e));
            }
        }
        ShellEffect::Record(None) => {
            if let Err(e) = export::stop_clip() {
                dispatch(Event::ClipFailed(e));
            }
        }
        ShellEffect::RestartWorker => match Link::start(dispatch) {
            Ok(link) => workers.main = link,
            Err(e) => {
                web_sys::console::error_2(&"stokesbed: a new worker did not start".into(), &e);
                dispatch(Event::WorkerFailed("a new worker did not start".into()));
            }
        },
        ShellEffect::StartCompareWorker => match Link::start_compare(dispatch) {
            Ok(link) => workers.compare = Some(link),
            Err(e) => web_sys::console::error_2(&"stokesbed: the comparison's worker did not start".into(), &e),
        },
        ShellEffect::StopCompareWorker => {
            if let Some(l) = workers.compare.take() {
                l.terminate();
            }
        }
        ShellEffect::PostCompare(msg) => match workers.compare.as_mut() {
            Some(l) => l.post(msg.to_json()),
            None => dispatch(Event::CompareFailed("the worker did not start".into())),
        },
        ShellEffect::Download(d) => {
            if let Err(e) = download(d) {
                dispatch(Event::EffectFailed(format!("export failed: {e}")));
            }
        }
    }
}

/// Adds `by` to the number `window[key]` (benchmark hooks).
fn add_to_window(key: &str, by: f64) {
    if let Some(w) = web_sys::window() {
        let n = Reflect::get(&w, &key.into()).ok().and_then(|v| v.as_f64()).unwrap_or(0.0);
        let _ = Reflect::set(&w, &key.into(), &(n + by).into());
    }
}

fn download(d: &Download) -> Result<(), String> {
    match d {
        Download::Text { name, mime, text } => export::download_text(name, mime, text),
        Download::Cell { name } => export::download_canvas(name, ids::CELL),
        Download::Summary { name, html, canvases } => export::download_summary(name, html, canvases),
        Download::Plots { name, charts } => {
            let canvases: Vec<String> = charts.iter().map(|c| c.canvas()).collect();
            export::download_stacked(name, &canvases.iter().map(String::as_str).collect::<Vec<_>>())
        }
    }
}

fn set_url(fragment: &str) {
    let Some(w) = web_sys::window() else { return };
    if w.location().hash().ok().as_deref() != Some(fragment) {
        if let Ok(h) = w.history() {
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(fragment));
        }
    }
}
