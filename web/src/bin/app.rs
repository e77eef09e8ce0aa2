//! The page's entry point: builds the controls, opens the page model from the URL, starts the
//! worker link and wires the DOM. Every event goes through one mailbox to `Page::update`; this
//! file carries out the effects that are not the view's (posting, drawing requests, the URL,
//! downloads).
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::Reflect;
    use std::cell::RefCell;
    use stokesbed::scene::PRESETS;
    use stokesbed_web::page::ids;
    use stokesbed_web::page::mailbox::Mailbox;
    use stokesbed_web::page::{Download, Effect, Event, Page};
    use stokesbed_web::shared::protocol::FromWorker;
    use stokesbed_web::shell::dom::set_text;
    use stokesbed_web::shell::export;
    use stokesbed_web::shell::link::Link;
    use stokesbed_web::shell::{ui, view, wiring};
    use wasm_bindgen::prelude::*;

    struct App {
        page: Page,
        link: Link,
        /// The sweep workers, by number.
        sweepers: Vec<Link>,
        /// Run B's worker while comparing.
        compare: Option<Link>,
    }

    thread_local! {
        static APP: RefCell<Option<App>> = const { RefCell::new(None) };
        static MAILBOX: Mailbox<Event> = Mailbox::default();
    }

    fn now() -> f64 {
        web_sys::window().and_then(|w| w.performance()).map_or_else(js_sys::Date::now, |p| p.now())
    }

    /// Every event enters here; one raised while another is handled waits its turn.
    fn dispatch(event: Event) {
        MAILBOX.with(|m| {
            m.dispatch(event, |e| {
                let effects = APP.with(|a| {
                    let mut a = a.borrow_mut();
                    let app = a.as_mut()?;
                    match &e {
                        Event::Worker(FromWorker::Ready { .. }) => app.link.ready(),
                        Event::CompareWorker(FromWorker::Ready { .. }) => {
                            if let Some(l) = app.compare.as_mut() {
                                l.ready();
                            }
                        }
                        Event::SweepWorker { worker, message: FromWorker::Ready { .. } } => {
                            if let Some(l) = app.sweepers.get_mut(*worker) {
                                l.ready();
                            }
                        }
                        _ => {}
                    }
                    let effects = app.page.update(e);
                    for effect in &effects {
                        carry_out(app, effect);
                    }
                    Some(effects)
                });
                if effects.is_none() {
                    web_sys::console::warn_1(&"stokesbed: an event before the page was built".into());
                }
            })
        });
    }

    fn carry_out(app: &mut App, effect: &Effect) {
        match effect {
            Effect::Post(msg) => app.link.post(msg.to_json()),
            Effect::PostRaw(text) => app.link.post(text.clone()),
            Effect::RequestDraw => {
                let cb = Closure::once_into_js(|| dispatch(Event::AnimationFrame));
                if let Some(w) = web_sys::window() {
                    let _ = w.request_animation_frame(cb.unchecked_ref());
                }
            }
            Effect::FirstFrameDrawn => {
                if let Some(w) = web_sys::window() {
                    let _ = Reflect::set(&w, &"stokesbedFirstFrameMs".into(), &now().into());
                }
            }
            Effect::DrawCell => {
                let start = now();
                view::show(&app.page, effect);
                // Benchmark hooks: cells drawn so far and their total time on the main thread
                // (scripts/map_bench.py takes frames per second, scripts/draw_bench.py the time).
                if let Some(w) = web_sys::window() {
                    let add = |key: &str, by: f64| {
                        let n = Reflect::get(&w, &key.into()).ok().and_then(|v| v.as_f64()).unwrap_or(0.0);
                        let _ = Reflect::set(&w, &key.into(), &(n + by).into());
                    };
                    add("stokesbedCellDrawMs", now() - start);
                    add("stokesbedCellDraws", 1.0);
                }
            }
            Effect::SetUrl(fragment) => set_url(fragment),
            Effect::StartSweepWorkers(n) => {
                for w in app.sweepers.len()..*n {
                    match Link::start_sweep(dispatch, w) {
                        Ok(link) => app.sweepers.push(link),
                        Err(e) => web_sys::console::error_2(&"stokesbed: a sweep worker did not start".into(), &e),
                    }
                }
            }
            Effect::StopSweepWorkers => app.sweepers.drain(..).for_each(|l| l.terminate()),
            Effect::Record(Some(name)) => {
                if let Err(e) = export::start_clip(name, |e| dispatch(Event::ClipFailed(e))) {
                    dispatch(Event::ClipFailed(e));
                }
            }
            Effect::Record(None) => {
                if let Err(e) = export::stop_clip() {
                    dispatch(Event::ClipFailed(e));
                }
            }
            Effect::RestartWorker => match Link::start(dispatch) {
                Ok(link) => app.link = link,
                Err(e) => {
                    web_sys::console::error_2(&"stokesbed: a new worker did not start".into(), &e);
                    dispatch(Event::WorkerFailed("a new worker did not start".into()));
                }
            },
            Effect::StartCompareWorker => match Link::start_compare(dispatch) {
                Ok(link) => app.compare = Some(link),
                Err(e) => web_sys::console::error_2(&"stokesbed: the comparison's worker did not start".into(), &e),
            },
            Effect::StopCompareWorker => {
                if let Some(l) = app.compare.take() {
                    l.terminate();
                }
            }
            Effect::PostCompare(msg) => match app.compare.as_mut() {
                Some(l) => l.post(msg.to_json()),
                None => dispatch(Event::CompareFailed("the worker did not start".into())),
            },
            Effect::PostSweep { worker, message } => match app.sweepers.get_mut(*worker) {
                Some(l) => l.post(message.to_json()),
                None => {
                    dispatch(Event::SweepWorkerFailed { worker: *worker, message: "the worker did not start".into() })
                }
            },
            Effect::Download(d) => {
                if let Err(e) = download(d) {
                    dispatch(Event::EffectFailed(format!("export failed: {e}")));
                }
            }
            other => view::show(&app.page, other),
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

    pub fn start() -> Result<(), JsValue> {
        std::panic::set_hook(Box::new(|info| {
            let text = format!("page panic: {info}");
            web_sys::console::error_1(&text.clone().into());
            set_text(ids::STATUS, &text);
        }));
        let lessons = stokesbed_web::page::lesson::Lesson::all().unwrap_or_else(|e| {
            web_sys::console::error_1(&e.clone().into());
            Vec::new()
        });
        let menu: Vec<(&str, &str)> = lessons.iter().map(|l| (l.name.as_str(), l.title.as_str())).collect();
        ui::build(&PRESETS.iter().map(|(n, _)| *n).collect::<Vec<_>>(), &menu);
        let hash = web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default();
        let (page, effects) = Page::open(&hash, now).map_err(|e| {
            set_text(ids::STATUS, &format!("cannot open the default scene: {e}"));
            JsValue::from_str(&e)
        })?;
        let link = Link::start(dispatch)?;
        if let Some(i) = stokesbed_web::shell::dom::input(ids::PROBE) {
            i.set_value(&stokesbed_web::page::controls::fmt(page.history.probe_height));
        }
        APP.with(|a| *a.borrow_mut() = Some(App { page, link, sweepers: Vec::new(), compare: None }));
        APP.with(|a| {
            if let Some(app) = a.borrow_mut().as_mut() {
                effects.iter().for_each(|e| carry_out(app, e));
                view::show(&app.page, &Effect::ShowRun);
            }
        });
        wiring::wire(dispatch);
        view::show_units();
        // Test and console hooks: a raw message to the worker, an import from text, and the
        // fault of a worker that dies (docs/RELIABILITY.md).
        if let Some(w) = web_sys::window() {
            let kill = Closure::<dyn FnMut()>::new(|| {
                APP.with(|a| a.borrow().as_ref().map(|app| app.link.kill()));
            });
            Reflect::set(&w, &"stokesbedKillWorker".into(), kill.as_ref())?;
            kill.forget();
            let raw = Closure::<dyn FnMut(String)>::new(|text: String| dispatch(Event::Raw(text)));
            Reflect::set(&w, &"stokesbedSend".into(), raw.as_ref())?;
            raw.forget();
            let import = Closure::<dyn FnMut(String)>::new(|text: String| dispatch(Event::Import(Ok(text))));
            Reflect::set(&w, &"stokesbedImport".into(), import.as_ref())?;
            import.forget();
        }
        Ok(())
    }
}

fn main() {
    #[cfg(target_arch = "wasm32")]
    if let Err(e) = imp::start() {
        web_sys::console::error_1(&e);
    }
}
