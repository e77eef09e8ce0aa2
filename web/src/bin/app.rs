//! The page: starts the worker, draws frames, sends controls.
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::{Float32Array, Reflect};
    use std::cell::RefCell;
    use std::collections::VecDeque;
    use stokesbed::Sample;
    use stokesbed_web::protocol::{FrameHeader, FromWorker, ToWorker, PROTOCOL_VERSION};
    use stokesbed_web::{chart, render};
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, MessageEvent, Worker, WorkerOptions, WorkerType};

    /// Samples kept for the live chart.
    const SERIES_CAP: usize = 4000;
    /// Charts redraw at most this often; the cell redraws every animation frame.
    const CHART_INTERVAL_MS: f64 = 100.0;

    struct App {
        worker: Worker,
        ready: bool,
        queue: Vec<String>,
        frame: Option<(FrameHeader, Vec<f32>)>,
        series: VecDeque<Sample>,
        running: bool,
        error: Option<String>,
        draw_pending: bool,
        chart_drawn_at: f64,
    }

    thread_local! {
        static APP: RefCell<Option<App>> = const { RefCell::new(None) };
    }

    fn with_app<R>(f: impl FnOnce(&mut App) -> R) -> Option<R> {
        APP.with(|a| a.borrow_mut().as_mut().map(f))
    }

    fn document() -> web_sys::Document {
        web_sys::window().and_then(|w| w.document()).expect("a page has a document")
    }

    fn send(app: &mut App, msg: &ToWorker) {
        send_raw(app, msg.to_json());
    }

    /// Queues until the worker has said Ready: earlier messages would be lost.
    fn send_raw(app: &mut App, text: String) {
        if app.ready {
            let _ = app.worker.post_message(&text.into());
        } else {
            app.queue.push(text);
        }
    }

    fn set_status(app: &App) {
        let Some(el) = document().get_element_by_id("status") else { return };
        let mut text = match &app.frame {
            Some((h, _)) => format!(
                "t = {:.1} · {:.0} steps/s · {}",
                h.t,
                h.steps_per_second,
                if app.running { "running" } else { "paused" }
            ),
            None => "loading the worker…".to_string(),
        };
        if let Some(e) = &app.error {
            text.push_str(&format!(" · error: {e}"));
        }
        el.set_text_content(Some(&text));
    }

    fn draw(app: &mut App) {
        app.draw_pending = false;
        if let Some((header, positions)) = &app.frame {
            if let Some(canvas) =
                document().get_element_by_id("cell").and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
            {
                if let Ok(Some(ctx)) = canvas.get_context("2d") {
                    let ctx: CanvasRenderingContext2d = ctx.unchecked_into();
                    render::draw_cell(
                        &ctx,
                        canvas.width() as f64,
                        canvas.height() as f64,
                        header.cell,
                        positions,
                        header.n_mobile,
                    );
                }
            }
            let now = js_sys::Date::now();
            if now - app.chart_drawn_at >= CHART_INTERVAL_MS {
                app.chart_drawn_at = now;
                let points: Vec<(f64, f64)> = app.series.iter().map(|s| (s.t, s.com_height)).collect();
                if let Err(e) = chart::draw_series("chart-com", "centre-of-mass height", "h (a)", &points) {
                    web_sys::console::warn_1(&e.into());
                }
            }
        }
        set_status(app);
    }

    fn request_draw(app: &mut App) {
        if app.draw_pending {
            return;
        }
        app.draw_pending = true;
        let cb = Closure::once_into_js(|| {
            with_app(draw);
        });
        if let Some(w) = web_sys::window() {
            let _ = w.request_animation_frame(cb.unchecked_ref());
        }
    }

    fn on_message(event: MessageEvent) {
        let data = event.data();
        let header = Reflect::get(&data, &"header".into()).ok().and_then(|h| h.as_string()).unwrap_or_default();
        let msg = FromWorker::parse(&header);
        with_app(|app| match msg {
            Ok(FromWorker::Ready { version }) => {
                if version != PROTOCOL_VERSION {
                    app.error = Some(format!("worker protocol {version} ≠ page {PROTOCOL_VERSION}; reload"));
                }
                app.ready = true;
                for text in std::mem::take(&mut app.queue) {
                    let _ = app.worker.post_message(&text.into());
                }
            }
            Ok(FromWorker::Frame(h)) => {
                let positions = Reflect::get(&data, &"positions".into())
                    .ok()
                    .and_then(|p| p.dyn_into::<Float32Array>().ok())
                    .map(|a| a.to_vec())
                    .unwrap_or_default();
                send(app, &ToWorker::FrameAck);
                for s in &h.samples {
                    if app.series.len() == SERIES_CAP {
                        app.series.pop_front();
                    }
                    app.series.push_back(*s);
                }
                app.running = h.running;
                set_play_label(app.running);
                app.frame = Some((h, positions));
                request_draw(app);
            }
            Ok(FromWorker::Error { code, message }) => {
                app.error = Some(format!("{message} [{code}]"));
                set_status(app);
            }
            Err(e) => {
                app.error = Some(e);
                set_status(app);
            }
        });
    }

    /// Asks the worker to toggle; the label and status follow the worker's next frame.
    fn on_play() {
        with_app(|app| {
            app.error = None;
            let msg = if app.running { ToWorker::Pause } else { ToWorker::Run };
            send(app, &msg);
            set_status(app);
        });
    }

    fn set_play_label(running: bool) {
        if let Some(b) = document().get_element_by_id("play") {
            b.set_text_content(Some(if running { "Pause" } else { "Play" }));
        }
    }

    fn listen(id: &str, event: &str, f: impl FnMut() + 'static) {
        if let Some(el) = document().get_element_by_id(id) {
            let cb = Closure::<dyn FnMut()>::new(f);
            let _ = el.add_event_listener_with_callback(event, cb.as_ref().unchecked_ref());
            cb.forget();
        }
    }

    pub fn start() -> Result<(), JsValue> {
        std::panic::set_hook(Box::new(|info| {
            let text = format!("page panic: {info}");
            web_sys::console::error_1(&text.clone().into());
            if let Some(el) = document().get_element_by_id("status") {
                el.set_text_content(Some(&text));
            }
        }));
        let options = WorkerOptions::new();
        options.set_type(WorkerType::Module);
        let worker = Worker::new_with_options("./worker_loader.js", &options)?;
        let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(on_message);
        worker.set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        onmessage.forget();
        let onerror = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(|e: web_sys::ErrorEvent| {
            e.prevent_default();
            with_app(|app| {
                // A trap follows the worker's own panic report; keep the report, it says more.
                if app.error.is_none() {
                    app.error = Some(format!("worker error: {}", e.message()));
                }
                set_status(app);
            });
        });
        worker.set_onerror(Some(onerror.as_ref().unchecked_ref()));
        onerror.forget();
        let mut app = App {
            worker,
            ready: false,
            queue: Vec::new(),
            frame: None,
            series: VecDeque::new(),
            running: false,
            error: None,
            draw_pending: false,
            chart_drawn_at: 0.0,
        };
        send(
            &mut app,
            &ToWorker::Init {
                version: PROTOCOL_VERSION,
                preset: Some("sedimentation".into()),
                scene: None,
                seed: None,
            },
        );
        send(&mut app, &ToWorker::Run);
        app.running = true;
        APP.with(|a| *a.borrow_mut() = Some(app));
        set_play_label(true);
        listen("play", "click", on_play);
        // Test and console hook: send a raw message to the worker.
        let raw = Closure::<dyn FnMut(String)>::new(|text: String| {
            with_app(|app| send_raw(app, text));
        });
        if let Some(w) = web_sys::window() {
            Reflect::set(&w, &"stokesbedSend".into(), raw.as_ref())?;
        }
        raw.forget();
        Ok(())
    }
}

fn main() {
    #[cfg(target_arch = "wasm32")]
    if let Err(e) = imp::start() {
        web_sys::console::error_1(&e);
    }
}
