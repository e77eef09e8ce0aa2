//! The page's entry point: builds the controls, opens the page model from the URL, starts the
//! worker link and wires the DOM. Every event goes through one mailbox to `Page::update`, and
//! shell/effects.rs carries out the effects it returns.
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::Reflect;
    use std::cell::RefCell;
    use stokesbed::scene::PRESETS;
    use stokesbed_web::page::ids;
    use stokesbed_web::page::mailbox::Mailbox;
    use stokesbed_web::page::{Event, Page, ViewEffect};
    use stokesbed_web::shell::dom::set_text;
    use stokesbed_web::shell::effects::{carry_out, now, Workers};
    use stokesbed_web::shell::link::Link;
    use stokesbed_web::shell::{ui, view, wiring};
    use wasm_bindgen::prelude::*;

    struct App {
        page: Page,
        workers: Workers,
    }

    thread_local! {
        static APP: RefCell<Option<App>> = const { RefCell::new(None) };
        static MAILBOX: Mailbox<Event> = Mailbox::default();
    }

    /// Every event enters here; one raised while another is handled waits its turn.
    fn dispatch(event: Event) {
        MAILBOX.with(|m| {
            m.dispatch(event, |e| {
                let handled = APP.with(|a| {
                    let mut a = a.borrow_mut();
                    let app = a.as_mut()?;
                    app.workers.on_event(&e);
                    for effect in &app.page.update(e) {
                        carry_out(&app.page, &mut app.workers, effect, dispatch);
                    }
                    Some(())
                });
                if handled.is_none() {
                    web_sys::console::warn_1(&"stokesbed: an event before the page was built".into());
                }
            })
        });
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
        APP.with(|a| *a.borrow_mut() = Some(App { page, workers: Workers::new(link) }));
        APP.with(|a| {
            if let Some(app) = a.borrow_mut().as_mut() {
                effects.iter().for_each(|e| carry_out(&app.page, &mut app.workers, e, dispatch));
                view::show(&app.page, &ViewEffect::ShowRun);
            }
        });
        wiring::wire(dispatch);
        view::show_units();
        // Test and console hooks: a raw message to the worker, an import from text, and the
        // fault of a worker that dies (docs/RELIABILITY.md).
        if let Some(w) = web_sys::window() {
            let kill = Closure::<dyn FnMut()>::new(|| {
                APP.with(|a| a.borrow().as_ref().map(|app| app.workers.main.kill()));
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
