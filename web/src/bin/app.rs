//! The page: starts the worker, draws frames, wires the controls, plots, share links and exports.
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::{Float32Array, Reflect};
    use std::cell::RefCell;
    use std::collections::VecDeque;
    use stokesbed::scene::{Gas, PRESETS};
    use stokesbed::stats::{profile, ObserverConfig, VelocityDistributions, VolumeFractionProfile};
    use stokesbed::{Sample, Scene};
    use stokesbed_web::chart::{self, Line};
    use stokesbed_web::controls::{self, Change, Values};
    use stokesbed_web::dom::{self, by_id, input, listen, listen_id, set_text};
    use stokesbed_web::export;
    use stokesbed_web::fidelity;
    use stokesbed_web::protocol::{FrameHeader, FromWorker, Params, ToWorker, PROTOCOL_VERSION};
    use stokesbed_web::render::{self, View};
    use stokesbed_web::share::ShareState;
    use stokesbed_web::ui;
    use stokesbed_web::units::Physical;
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{
        CanvasRenderingContext2d, Event, HtmlCanvasElement, KeyboardEvent, MessageEvent, Worker, WorkerOptions,
        WorkerType,
    };

    /// Samples kept for the time-series plots and the CSV export.
    const SERIES_CAP: usize = 20_000;
    /// Points drawn per line (the series is decimated for drawing only).
    const PLOT_POINTS: usize = 600;
    /// Charts redraw at most this often; the cell redraws every animation frame.
    const CHART_INTERVAL_MS: f64 = 100.0;
    /// Frames of history drawn as trails.
    const TRAIL_FRAMES: usize = 14;
    const DEFAULT_PRESET: &str = "sedimentation";
    /// (checkbox id, canvas id) of every plot.
    const CHARTS: &[(&str, &str)] = &[
        ("show-com", "chart-com"),
        ("show-ke", "chart-ke"),
        ("show-spread", "chart-spread"),
        ("show-profile", "chart-profile"),
        ("show-hist", "chart-hist"),
        ("show-probe", "chart-probe"),
    ];

    /// The core's volume-fraction profile and velocity distributions (src/stats), recorded once
    /// per frame. The page uses these pieces rather than the whole `Observer`, whose spectra,
    /// pair distribution and bubble tracking it does not plot (and whose FFT would grow the wasm).
    struct Stats {
        profile: VolumeFractionProfile,
        velocities: VelocityDistributions,
        config: ObserverConfig,
        cell: [f64; 3],
    }

    impl Stats {
        fn new(probe_height: f64, cell: [f64; 3]) -> Stats {
            let config = ObserverConfig { probe_height, ..ObserverConfig::default() };
            Stats {
                profile: VolumeFractionProfile::new(cell, config.dh, config.profile_mode),
                velocities: VelocityDistributions::new(config.ux, config.uz, config.speed),
                config,
                cell,
            }
        }

        /// Records one frame; returns the volume fraction in the probe slab [h, h + Δh].
        fn record(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> f64 {
            self.profile.record(pos);
            self.velocities.record(vel);
            let h = self.config.probe_height;
            profile::band_fraction(pos, self.cell, h, h + self.config.dh, self.config.profile_mode)
        }
    }

    struct Frame {
        header: FrameHeader,
        positions: Vec<f32>,
        velocities: Vec<f32>,
    }

    struct App {
        worker: Worker,
        ready: bool,
        queue: Vec<String>,
        frame: Option<Frame>,
        series: VecDeque<Sample>,
        probe: VecDeque<(f64, f64)>,
        observer: Option<Stats>,
        probe_height: f64,
        trails: VecDeque<Vec<f32>>,
        cohesive: Vec<bool>,
        /// The page's copy of the run's scene: the configuration with every applied change.
        scene: Scene,
        values: Values,
        steps_per_frame: u32,
        running: bool,
        /// The last worker error (cleared by the next user action).
        error: Option<String>,
        /// The last message for the user (range checks, share links, imports).
        notice: Option<String>,
        /// A restart waiting for confirmation: the new scene and the control that asked.
        pending: Option<(Scene, Option<(&'static str, f64)>)>,
        /// Re-read the scene from the worker's echo (after the worker refused a change).
        resync: bool,
        draw_pending: bool,
        charts_dirty: bool,
        chart_drawn_at: f64,
        first_frame_drawn: bool,
        font: f64,
        observe_ms: f64,
        /// This browser's cost of every studied setting ("Measure cost here").
        wasm_costs: Vec<stokesbed::study::Cost>,
    }

    thread_local! {
        static APP: RefCell<Option<App>> = const { RefCell::new(None) };
    }

    fn with_app<R>(f: impl FnOnce(&mut App) -> R) -> Option<R> {
        APP.with(|a| a.try_borrow_mut().ok()?.as_mut().map(f))
    }

    fn now() -> f64 {
        web_sys::window().and_then(|w| w.performance()).map_or_else(js_sys::Date::now, |p| p.now())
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

    fn name_of<T: serde::Serialize>(v: &T) -> String {
        serde_json::to_value(v).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
    }

    // ---- status lines -------------------------------------------------------------------

    fn set_status(app: &App) {
        let mut text = match &app.frame {
            Some(f) => format!(
                "t = {:.2} · {:.0} steps/s · {}",
                f.header.t,
                f.header.steps_per_second,
                if app.running { "running" } else { "paused" }
            ),
            None => "loading the worker…".to_string(),
        };
        if let Some(e) = &app.error {
            text.push_str(&format!(" · error: {e}"));
        } else if let Some(n) = &app.notice {
            text.push_str(&format!(" · {n}"));
        }
        set_text("status", &text);
    }

    /// What the worker runs with (its echo), in an element tests can read.
    fn show_params(p: &Params) {
        let gas = match p.gas {
            Gas::None => "no gas".to_string(),
            Gas::Uniform { u } => format!("u* {}", controls::fmt(u)),
            Gas::Spout { u, width } => format!("u* {} · spout {}", controls::fmt(u), controls::fmt(width)),
        };
        let cohesion = match &p.cohesion {
            None => "cohesion off".to_string(),
            Some(c) => format!(
                "cohesion m {} n {} S_F0 {} F_max {}{}",
                controls::fmt(c.m),
                controls::fmt(c.n),
                controls::fmt(c.s_f0),
                controls::fmt(c.f_max),
                if c.y_images { " with y-images" } else { "" }
            ),
        };
        set_text(
            "params",
            &format!(
                "{} · St {} · dt {} · {gas} · {cohesion} · {} · {} · {} · cutoff {} · seed {} · {} steps/frame",
                p.name,
                controls::fmt(p.st),
                controls::fmt(p.dt),
                name_of(&p.hydrodynamics),
                name_of(&p.stepper),
                p.far_field.label(),
                controls::fmt(p.lubrication_cutoff),
                p.seed,
                p.steps_per_frame
            ),
        );
    }

    fn show_perf(app: &App, h: &FrameHeader) {
        let far = match h.params.far_field {
            stokesbed::scene::FarField::Table { spacing } => format!("tabulated far field (spacing {spacing})"),
            stokesbed::scene::FarField::Direct { tolerance } => format!("direct Ewald (tolerance {tolerance:e})"),
        };
        set_text(
            "perf",
            &format!(
                "{:.0} steps/s · {:.3} ms/step (worker) · page stats {:.1} ms/frame · fidelity: {}, {far}, {}, dt {}",
                h.steps_per_second,
                h.ms_per_step,
                app.observe_ms,
                name_of(&h.params.hydrodynamics),
                name_of(&h.params.stepper),
                controls::fmt(h.params.dt)
            ),
        );
    }

    // ---- drawing ------------------------------------------------------------------------

    fn draw(app: &mut App) {
        app.draw_pending = false;
        if let Some(f) = &app.frame {
            draw_cell(app, f);
            if !app.first_frame_drawn {
                app.first_frame_drawn = true;
                if let Some(w) = web_sys::window() {
                    let _ = Reflect::set(&w, &"stokesbedFirstFrameMs".into(), &now().into());
                }
            }
            let t = now();
            if app.charts_dirty && t - app.chart_drawn_at >= CHART_INTERVAL_MS {
                app.chart_drawn_at = t;
                app.charts_dirty = false;
                draw_charts(app);
            } else if app.charts_dirty {
                request_draw(app);
            }
        }
        set_status(app);
    }

    fn draw_cell(app: &App, f: &Frame) {
        let Some(canvas) = by_id("cell").and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok()) else { return };
        let Ok(Some(ctx)) = canvas.get_context("2d") else { return };
        let Ok(ctx) = ctx.dyn_into::<CanvasRenderingContext2d>() else { return };
        let trails: Vec<Vec<f32>> =
            if dom::checked("trails") { app.trails.iter().cloned().collect() } else { Vec::new() };
        let view = View {
            cell: f.header.cell,
            positions: &f.positions,
            velocities: &f.velocities,
            n_mobile: f.header.n_mobile,
            cohesive: &app.cohesive,
            gas: f.header.params.gas,
            by_speed: dom::select("colour").is_some_and(|s| s.value() == "speed"),
            ghosts: dom::checked("ghosts"),
            arrows: dom::checked("arrows"),
            trails: &trails,
        };
        render::draw_cell(&ctx, canvas.width() as f64, canvas.height() as f64, &view);
    }

    fn series(app: &App, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
        let all: Vec<(f64, f64)> = app.series.iter().map(|s| (s.t, f(s))).collect();
        chart::decimate(&all, PLOT_POINTS)
    }

    fn draw_charts(app: &App) {
        let t = "t (a/u_t)";
        let font = app.font;
        let mut results = Vec::new();
        for (check, id) in CHARTS {
            if !dom::checked(check) {
                continue;
            }
            let r = match *id {
                "chart-com" => {
                    let p = series(app, |s| s.com_height);
                    chart::draw_lines(
                        id,
                        "centre-of-mass height h(t)",
                        t,
                        "h (a)",
                        &[Line { name: "h", points: &p }],
                        font,
                    )
                }
                "chart-ke" => {
                    let p = series(app, |s| s.kinetic_energy);
                    let title = "kinetic energy per sphere E(t)";
                    chart::draw_lines(id, title, t, "E (u_t²)", &[Line { name: "E", points: &p }], font)
                }
                "chart-spread" => {
                    let (a, b, c) =
                        (series(app, |s| s.std_ux), series(app, |s| s.std_uz), series(app, |s| s.std_speed));
                    let lines = [
                        Line { name: "std u_x", points: &a },
                        Line { name: "std u_z", points: &b },
                        Line { name: "std |u|", points: &c },
                    ];
                    chart::draw_lines(id, "velocity spread", t, "std (u_t)", &lines, font)
                }
                "chart-profile" => {
                    let Some(obs) = &app.observer else { continue };
                    let prof = &obs.profile;
                    let h = prof.heights();
                    let mean: Vec<(f64, f64)> = prof.mean().iter().zip(&h).map(|(v, z)| (*v, *z)).collect();
                    let last: Vec<(f64, f64)> = prof.last().iter().zip(&h).map(|(v, z)| (*v, *z)).collect();
                    let lines = [Line { name: "time average", points: &mean }, Line { name: "now", points: &last }];
                    chart::draw_lines(id, "volume fraction against height", "volume fraction", "h (a)", &lines, font)
                }
                "chart-hist" => {
                    let Some(obs) = &app.observer else { continue };
                    let vd = &obs.velocities;
                    let pdf = |k: usize| -> Vec<(f64, f64)> {
                        vd.mean[k].centres().into_iter().zip(vd.mean[k].density()).collect()
                    };
                    let (a, b, c) = (pdf(0), pdf(1), pdf(2));
                    let lines = [
                        Line { name: "u_x", points: &a },
                        Line { name: "u_z", points: &b },
                        Line { name: "|u|", points: &c },
                    ];
                    chart::draw_lines(
                        id,
                        "velocity distributions (time average)",
                        "u (u_t)",
                        "pdf (1/u_t)",
                        &lines,
                        font,
                    )
                }
                "chart-probe" => {
                    let all: Vec<(f64, f64)> = app.probe.iter().copied().collect();
                    let p = chart::decimate(&all, PLOT_POINTS);
                    let title = format!("volume fraction at h = {}", controls::fmt(app.probe_height));
                    chart::draw_lines(id, &title, t, "volume fraction", &[Line { name: "vf", points: &p }], font)
                }
                _ => continue,
            };
            results.push(r);
        }
        for e in results.into_iter().filter_map(Result::err) {
            web_sys::console::warn_1(&e.into());
        }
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

    // ---- worker messages ----------------------------------------------------------------

    fn new_observer(app: &mut App, cell: [f64; 3]) {
        app.observer = Some(Stats::new(app.probe_height, cell));
        app.probe.clear();
    }

    fn on_frame(app: &mut App, h: FrameHeader, positions: Vec<f32>, velocities: Vec<f32>) {
        send(app, &ToWorker::FrameAck);
        let pairs = |v: &[f32]| -> Vec<[f64; 2]> { v.chunks_exact(2).map(|p| [p[0] as f64, p[1] as f64]).collect() };
        if h.fresh {
            app.series.clear();
            app.trails.clear();
            new_observer(app, h.cell);
        }
        if let Some(ix) = &h.cohesive {
            app.cohesive = vec![false; h.n_mobile];
            for &i in ix {
                if let Some(c) = app.cohesive.get_mut(i as usize) {
                    *c = true;
                }
            }
        }
        for s in &h.samples {
            if app.series.len() == SERIES_CAP {
                app.series.pop_front();
            }
            app.series.push_back(*s);
        }
        let started = now();
        if let Some(obs) = app.observer.as_mut() {
            let pos = pairs(positions.get(..2 * h.n_mobile).unwrap_or(&[]));
            let vf = obs.record(&pos, &pairs(&velocities));
            if app.probe.back().is_none_or(|p| p.0 < h.t) {
                if app.probe.len() == SERIES_CAP {
                    app.probe.pop_front();
                }
                app.probe.push_back((h.t, vf));
            }
        }
        app.observe_ms = 0.9 * app.observe_ms + 0.1 * (now() - started);
        if let Some(prev) = app.frame.take() {
            if !h.fresh && prev.header.step != h.step {
                if app.trails.len() == TRAIL_FRAMES {
                    app.trails.pop_front();
                }
                app.trails.push_back(prev.positions);
            }
        }
        if app.resync {
            app.resync = false;
            sync_from_echo(app, &h.params);
        }
        let was_running = app.running;
        app.running = h.running;
        set_play_label(app.running);
        show_params(&h.params);
        show_perf(app, &h);
        app.frame = Some(Frame { header: h, positions, velocities });
        app.charts_dirty = true;
        if was_running != app.running {
            update_url(app);
        }
        request_draw(app);
    }

    /// Takes the worker's applied parameters as the page's (after it refused a change).
    fn sync_from_echo(app: &mut App, p: &Params) {
        let s = &mut app.scene;
        s.st = p.st;
        s.dt = p.dt;
        s.gas = p.gas;
        s.cohesion = p.cohesion.clone();
        s.fidelity.hydrodynamics = p.hydrodynamics;
        s.fidelity.stepper = p.stepper;
        s.fidelity.far_field = p.far_field;
        s.fidelity.lubrication_cutoff = p.lubrication_cutoff;
        show_scene(app);
    }

    fn on_message(event: MessageEvent) {
        let data = event.data();
        let header = Reflect::get(&data, &"header".into()).ok().and_then(|h| h.as_string()).unwrap_or_default();
        let msg = FromWorker::parse(&header);
        let array = |name: &str| {
            Reflect::get(&data, &name.into())
                .ok()
                .and_then(|p| p.dyn_into::<Float32Array>().ok())
                .map(|a| a.to_vec())
                .unwrap_or_default()
        };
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
            Ok(FromWorker::Frame(h)) => on_frame(app, *h, array("positions"), array("velocities")),
            Ok(FromWorker::Snapshot { t, scene }) => {
                let name = format!("{}-t{}.json", scene.name, controls::fmt(t));
                if let Err(e) = export::download_text(&name, "application/json", &scene.to_json()) {
                    app.notice = Some(format!("export failed: {e}"));
                } else {
                    app.notice = Some(format!("exported {name}"));
                }
                set_status(app);
            }
            Ok(FromWorker::Cost { rows, done }) => {
                app.wasm_costs = rows;
                show_costs(app, done);
                if done {
                    show_fidelity(app);
                    app.notice = Some("cost measured in this browser".into());
                    set_status(app);
                }
            }
            Ok(FromWorker::Bench { text }) => {
                if let Some(el) = dom::by_id("bench-out") {
                    el.set_text_content(Some(&text));
                }
                app.notice = Some("benchmark done".into());
                set_status(app);
            }
            Ok(FromWorker::Error { code, message }) => {
                if code == "invalid" || code == "restart-needed" {
                    app.resync = true;
                }
                app.error = Some(format!("{message} [{code}]"));
                set_status(app);
            }
            Err(e) => {
                app.error = Some(e);
                set_status(app);
            }
        });
    }

    // ---- controls -----------------------------------------------------------------------

    /// Shows the page's scene in every control.
    fn show_scene(app: &mut App) {
        app.values = controls::values_of(&app.scene, &app.values, app.steps_per_frame);
        ui::show_values(&app.values, None);
        ui::set_select("tier", &name_of(&app.scene.fidelity.hydrodynamics));
        ui::set_select("stepper", &name_of(&app.scene.fidelity.stepper));
        ui::set_select("far-field", &app.scene.fidelity.far_field.label());
        ui::set_select("cutoff", &controls::fmt(app.scene.fidelity.lubrication_cutoff));
        ui::set_select("preset", &app.scene.name);
        for s in controls::SLIDERS {
            ui::show_message(s.id, "");
        }
        show_fidelity(app);
    }

    /// The fidelity panel: the study's measured error and cost of the selected setting, this
    /// browser's cost if measured, and a warning when the stepper will be refused.
    fn show_fidelity(app: &App) {
        if let Some(b) = input("y-images") {
            b.set_checked(app.scene.cohesion.as_ref().is_some_and(|c| c.y_images));
            b.set_disabled(app.scene.cohesion.is_none());
        }
        let f = &app.scene.fidelity;
        let text = match fidelity::study() {
            Ok(study) => fidelity::summary(study, f, app.scene.dt, &app.wasm_costs),
            Err(e) => e,
        };
        set_text("fidelity-measured", &text);
        let warning = fidelity::stepper_warning(f, app.scene.dt, app.scene.st);
        set_text("fidelity-warning", warning.as_deref().unwrap_or(""));
        dom::set_hidden("fidelity-warning", warning.is_none());
    }

    /// "Choose": the cheapest studied setting within the error target, applied mid-run.
    fn on_auto() {
        with_app(|app| {
            let measure = dom::select("auto-measure").map(|s| s.value()).unwrap_or_default();
            let target = input("auto-target").map(|i| i.value()).unwrap_or_default();
            let chosen = (|| -> Result<(stokesbed::study::Setting, String), String> {
                let study = fidelity::study()?;
                let measure = fidelity::parse_measure(&measure)?;
                let target: f64 =
                    target.trim().parse().map_err(|_| format!("the error target must be a number, got {target:?}"))?;
                let row = fidelity::choose(study, measure, target)?;
                let error = row.error(measure).unwrap_or(f64::NAN);
                let why = format!(
                    "chose “{}”: error {error:.3} ≤ {target}, {:.1} ms per t_p natively (the cheapest studied)",
                    row.setting.label, row.ms_per_time
                );
                Ok((row.setting.clone(), why))
            })();
            let applied = chosen.and_then(|(setting, why)| {
                let json = serde_json::to_string(&setting.fidelity).map_err(|e| e.to_string())?;
                let dt = setting.dt.to_string();
                let scene = app
                    .scene
                    .with_set("fidelity", &json)
                    .and_then(|s| s.with_set("dt", &dt))
                    .map_err(|e| e.to_string())?;
                app.scene = scene;
                send(app, &ToWorker::Set { key: "fidelity".into(), value: json });
                send(app, &ToWorker::Set { key: "dt".into(), value: dt });
                Ok(why)
            });
            match applied {
                Ok(why) => {
                    show_scene(app);
                    ui::show_message("auto", "");
                    update_url(app);
                    notify(app, why);
                }
                Err(e) => {
                    ui::show_message("auto", &e);
                    notify(app, e);
                }
            }
        });
    }

    fn show_costs(app: &App, done: bool) {
        let mut text = format!("{}\n", stokesbed::study::Cost::HEADER);
        for c in &app.wasm_costs {
            text += &format!("{}\n", c.line());
        }
        text += &if done {
            format!(
                "{} preset, {} warm-up + {} timed steps per setting, wasm in this browser",
                stokesbed::study::COST_SCENE,
                stokesbed::study::COST_WARMUP,
                stokesbed::study::COST_STEPS
            )
        } else {
            "measuring…".to_string()
        };
        set_text("cost-out", &text);
    }

    fn notify(app: &mut App, text: impl Into<String>) {
        app.error = None;
        app.notice = Some(text.into());
        set_status(app);
    }

    /// A slider or typed value for control `id`.
    fn on_value(id: &'static str, v: f64) {
        with_app(|app| match controls::apply(id, v, &app.scene, &app.values) {
            Ok(change) => {
                ui::show_message(id, "");
                apply_change(app, change, Some((id, v)));
            }
            Err(msg) => {
                ui::show_message(id, &msg);
                ui::show_values(&app.values, Some(id));
                notify(app, msg);
            }
        });
    }

    fn apply_change(app: &mut App, change: Change, control: Option<(&'static str, f64)>) {
        match change {
            Change::Live { key, value, scene } => {
                app.scene = scene;
                if let Some((id, v)) = control {
                    app.values.insert(id, v);
                }
                send(app, &ToWorker::Set { key: key.clone(), value });
                app.error = None;
                app.notice = None;
                update_url(app);
                show_fidelity(app);
            }
            Change::Budget(n) => {
                app.steps_per_frame = n;
                app.values.insert("speed", n as f64);
                send(app, &ToWorker::SetBudget { steps_per_frame: n });
                update_url(app);
            }
            Change::Restart { scene, what } => {
                set_text("confirm-text", &format!("Changing {what} needs a new configuration. Restart the run?"));
                dom::set_hidden("confirm", false);
                if let Some(b) = by_id("confirm-yes").and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok()) {
                    let _ = b.focus();
                }
                app.pending = Some((scene, control));
                notify(app, format!("changing {what} restarts the run: confirm or cancel"));
            }
        }
        set_status(app);
    }

    /// Starts the worker on `scene`, keeping the play state.
    fn restart(app: &mut App, scene: Scene) {
        app.scene = scene;
        send(
            app,
            &ToWorker::Init {
                version: PROTOCOL_VERSION,
                preset: None,
                scene: Some(Box::new(app.scene.clone())),
                seed: None,
            },
        );
        if app.running {
            send(app, &ToWorker::Run);
        }
        show_scene(app);
        update_url(app);
    }

    fn on_confirm(yes: bool) {
        with_app(|app| {
            dom::set_hidden("confirm", true);
            let Some((scene, control)) = app.pending.take() else { return };
            if yes {
                if let Some((id, v)) = control {
                    app.values.insert(id, v);
                }
                let name = scene.name.clone();
                restart(app, scene);
                notify(app, format!("restarted: {name}"));
            } else {
                show_scene(app);
                notify(app, "change cancelled");
            }
        });
    }

    fn on_preset(name: String) {
        with_app(|app| match Scene::preset(&name) {
            Ok(scene) => apply_change(app, Change::Restart { scene, what: format!("the scene to {name}") }, None),
            Err(e) => notify(app, e.to_string()),
        });
    }

    fn on_choice(id: &'static str, value: String) {
        with_app(|app| match controls::apply_choice(id, &value, &app.scene) {
            Ok(change) => apply_change(app, change, None),
            Err(e) => {
                show_scene(app);
                notify(app, e);
            }
        });
    }

    fn on_play() {
        with_app(|app| {
            app.error = None;
            app.notice = None;
            let msg = if app.running { ToWorker::Pause } else { ToWorker::Run };
            send(app, &msg);
            set_status(app);
        });
    }

    fn on_step() {
        with_app(|app| {
            let n = app.steps_per_frame;
            send(app, &ToWorker::Step { n });
        });
    }

    fn on_reset() {
        with_app(|app| {
            send(app, &ToWorker::Reset { seed: None });
            notify(app, "reset to the start of the run");
        });
    }

    fn set_play_label(running: bool) {
        if let Some(b) = by_id("play") {
            let label = if running { "Pause" } else { "Play" };
            if b.text_content().as_deref() != Some(label) {
                b.set_text_content(Some(label));
            }
        }
    }

    fn update_url(app: &App) {
        let fragment = ShareState::new(app.scene.clone(), !app.running, app.steps_per_frame).to_fragment();
        if let Some(w) = web_sys::window() {
            if w.location().hash().ok().as_deref() != Some(fragment.as_str()) {
                if let Ok(h) = w.history() {
                    let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&fragment));
                }
            }
        }
    }

    fn on_key(e: Event) {
        let Some(k) = e.dyn_ref::<KeyboardEvent>() else { return };
        if k.ctrl_key() || k.meta_key() || k.alt_key() {
            return;
        }
        let tag =
            e.target().and_then(|t| t.dyn_into::<web_sys::Element>().ok()).map(|el| el.tag_name()).unwrap_or_default();
        if matches!(tag.as_str(), "INPUT" | "SELECT" | "TEXTAREA") {
            return;
        }
        match k.key().as_str() {
            " " if tag != "BUTTON" => {
                e.prevent_default();
                on_play();
            }
            "s" | "S" => on_step(),
            "r" | "R" => on_reset(),
            _ => {}
        }
    }

    fn import_text(text: &str) {
        with_app(|app| match Scene::from_json(text) {
            Ok(scene) => {
                ui::show_message("import", "");
                set_text("msg-import", "");
                let name = scene.name.clone();
                restart(app, scene);
                notify(app, format!("imported scene {name}"));
            }
            Err(e) => {
                let msg = format!("import failed: {e}");
                set_text("msg-import", &msg);
                notify(app, msg);
            }
        });
    }

    fn on_import_file() {
        let Some(file) = input("import").and_then(|i| i.files()).and_then(|f| f.get(0)) else { return };
        let ok = Closure::<dyn FnMut(JsValue)>::new(|text: JsValue| import_text(&text.as_string().unwrap_or_default()));
        let fail = Closure::<dyn FnMut(JsValue)>::new(|e: JsValue| {
            with_app(|app| notify(app, format!("import failed: {}", export::js_error(e))));
        });
        let _ = file.text().then2(&ok, &fail);
        // One import per file choice: the closures live as long as the page (a few bytes each).
        ok.forget();
        fail.forget();
    }

    fn csv(app: &App) -> String {
        let mut out = String::from("t,kinetic_energy,com_height,std_ux,std_uz,std_speed,vf_probe\n");
        let mut probe = app.probe.iter().peekable();
        for s in &app.series {
            while probe.peek().is_some_and(|p| p.0 < s.t - 1e-9) {
                probe.next();
            }
            let vf = match probe.peek() {
                Some(p) if (p.0 - s.t).abs() <= 1e-9 => p.1.to_string(),
                _ => String::new(),
            };
            out.push_str(&format!(
                "{},{},{},{},{},{},{vf}\n",
                s.t, s.kinetic_energy, s.com_height, s.std_ux, s.std_uz, s.std_speed
            ));
        }
        out
    }

    fn on_export(kind: &str) {
        with_app(|app| {
            let name = app.scene.name.clone();
            let result = match kind {
                "scene" => {
                    send(app, &ToWorker::Snapshot);
                    Ok(())
                }
                "csv" => export::download_text(&format!("{name}-series.csv"), "text/csv", &csv(app)),
                "cell" => export::download_canvas(&format!("{name}-cell.png"), "cell"),
                _ => {
                    let ids: Vec<&str> = CHARTS.iter().filter(|(c, _)| dom::checked(c)).map(|(_, id)| *id).collect();
                    export::download_stacked(&format!("{name}-plots.png"), &ids)
                }
            };
            match result {
                Ok(()) if kind != "scene" => notify(app, format!("exported the {kind}")),
                Ok(()) => {}
                Err(e) => notify(app, format!("export failed: {e}")),
            }
        });
    }

    fn on_share() {
        with_app(|app| {
            update_url(app);
            let href = web_sys::window().and_then(|w| w.location().href().ok()).unwrap_or_default();
            if let Some(i) = input("share-url") {
                i.set_value(&href);
                i.select();
            }
            notify(app, "share link below (the address bar holds it too)");
        });
    }

    fn read_units() -> Result<Physical, String> {
        let get = |id: &str| -> f64 { input(id).map_or(f64::NAN, |i| i.value().trim().parse().unwrap_or(f64::NAN)) };
        let p = Physical {
            radius: get("unit-a") * 1e-6,
            rho_p: get("unit-rhop"),
            rho_f: get("unit-rhof"),
            mu: get("unit-mu"),
            g: get("unit-g"),
            temperature: get("unit-temp"),
        };
        p.validate()?;
        Ok(p)
    }

    /// Recomputes the units panel; returns St when the inputs are valid.
    fn show_units() -> Option<f64> {
        let result = read_units().and_then(|p| p.derived());
        match result {
            Ok(d) => {
                set_text("unit-ut", &format!("{:.3e} m/s", d.u_t));
                set_text("unit-rep", &format!("{:.3e}", d.re_p));
                set_text("unit-st", &format!("{:.3}", d.st));
                set_text("unit-pe", &format!("{:.3e}", d.pe));
                set_text("unit-tp", &format!("{:.3e} s", d.t_p));
                set_text(
                    "units-flag",
                    if d.outside_stokes {
                        "⚠ Re_p ≳ 1: outside the Stokes regime the model assumes"
                    } else {
                        "Stokes regime (Re_p ≪ 1)"
                    },
                );
                if let Some(el) = by_id("units-flag") {
                    let _ = el.set_attribute("class", if d.outside_stokes { "warn" } else { "ok" });
                }
                Some(d.st)
            }
            Err(e) => {
                set_text("units-flag", &e);
                if let Some(el) = by_id("units-flag") {
                    let _ = el.set_attribute("class", "warn");
                }
                None
            }
        }
    }

    fn wire() {
        listen_id("play", "click", |_| on_play());
        listen_id("step", "click", |_| on_step());
        listen_id("reset", "click", |_| on_reset());
        listen_id("confirm-yes", "click", |_| on_confirm(true));
        listen_id("confirm-no", "click", |_| on_confirm(false));
        for s in controls::SLIDERS {
            let id = s.id;
            let live = s.apply != controls::Apply::Restart;
            listen_id(&ui::range_id(id), "input", move |_| {
                let Some(pos) = input(&ui::range_id(id)).and_then(|r| r.value().parse::<f64>().ok()) else { return };
                let v = s.from_position(pos);
                if let Some(n) = input(&ui::number_id(id)) {
                    n.set_value(&controls::fmt(v));
                }
                if live {
                    on_value(id, v);
                }
            });
            listen_id(&ui::range_id(id), "change", move |_| {
                if let Some(v) = input(&ui::number_id(id)).and_then(|n| n.value().parse::<f64>().ok()) {
                    on_value(id, v);
                }
            });
            listen_id(&ui::number_id(id), "change", move |_| {
                let text = input(&ui::number_id(id)).map(|n| n.value()).unwrap_or_default();
                on_value(id, text.trim().parse::<f64>().unwrap_or(f64::NAN));
            });
        }
        listen_id("preset", "change", |_| {
            if let Some(s) = dom::select("preset") {
                on_preset(s.value());
            }
        });
        listen_id("auto-choose", "click", |_| on_auto());
        listen_id("y-images", "change", |_| {
            let on = dom::checked("y-images");
            with_app(|app| match controls::apply_y_images(on, &app.scene) {
                Ok(change) => apply_change(app, change, None),
                Err(e) => {
                    show_scene(app);
                    notify(app, e);
                }
            });
        });
        listen_id("cost-run", "click", |_| {
            with_app(|app| {
                set_text("cost-out", "measuring every studied setting in the worker…");
                send(app, &ToWorker::Cost { steps: stokesbed::study::COST_STEPS as u32 });
            });
        });
        for id in ["tier", "stepper", "far-field", "cutoff"] {
            listen_id(id, "change", move |_| {
                if let Some(s) = dom::select(id) {
                    on_choice(id, s.value());
                }
            });
        }
        for id in ["colour", "ghosts", "arrows", "trails"] {
            listen_id(id, "change", |_| {
                with_app(request_draw);
            });
        }
        for (check, canvas) in CHARTS {
            listen_id(check, "change", move |_| {
                dom::set_hidden(&format!("fig-{canvas}"), !dom::checked(check));
                with_app(|app| {
                    app.charts_dirty = true;
                    request_draw(app);
                });
            });
        }
        listen_id("probe", "change", |_| {
            let v = input("probe").and_then(|i| i.value().trim().parse::<f64>().ok()).unwrap_or(f64::NAN);
            with_app(|app| {
                let l3 = app.scene.cell[2];
                if !(v.is_finite() && (0.0..l3).contains(&v)) {
                    let msg = format!("probe height must be between 0 and {}", controls::fmt(l3));
                    set_text("msg-probe", &msg);
                    notify(app, msg);
                    return;
                }
                set_text("msg-probe", "");
                app.probe_height = v;
                if let Some(cell) = app.frame.as_ref().map(|f| f.header.cell) {
                    new_observer(app, cell);
                }
            });
        });
        listen_id("large", "click", |_| {
            let Some(body) = dom::document().and_then(|d| d.body()) else { return };
            let on = body.class_list().toggle("large").unwrap_or(false);
            if let Some(b) = by_id("large") {
                let _ = b.set_attribute("aria-pressed", if on { "true" } else { "false" });
            }
            // Re-size the plot canvases themselves: CSS scaling would blur them on a projector.
            let (w, h) = if on { (600, 380) } else { (290, 210) };
            for (_, id) in CHARTS {
                if let Some(c) = by_id(id).and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok()) {
                    c.set_width(w);
                    c.set_height(h);
                }
            }
            with_app(|app| {
                app.font = if on { 1.5 } else { 1.0 };
                app.charts_dirty = true;
                request_draw(app);
            });
        });
        listen_id("share", "click", |_| on_share());
        listen_id("bench-run", "click", |_| {
            with_app(|app| {
                if let Some(el) = dom::by_id("bench-out") {
                    el.set_text_content(Some("running the benchmark in the worker (N = 25 … 400 + 5)…"));
                }
                let repeats = dom::input("bench-repeats")
                    .map(|e| e.value())
                    .and_then(|v| v.trim().parse::<u32>().ok())
                    .unwrap_or(5)
                    .clamp(1, 50);
                send(app, &ToWorker::Bench { repeats });
            });
        });
        for kind in ["scene", "csv", "cell", "plots"] {
            listen_id(&format!("export-{kind}"), "click", move |_| on_export(kind));
        }
        listen_id("import", "change", |_| on_import_file());
        for id in ["unit-a", "unit-rhop", "unit-rhof", "unit-mu", "unit-g", "unit-temp"] {
            listen_id(id, "input", |_| {
                show_units();
            });
        }
        listen_id("apply-st", "click", |_| {
            if let Some(st) = show_units() {
                on_value("st", controls::round_sig(st, 3));
            }
        });
        if let Some(doc) = dom::document() {
            listen(&doc, "keydown", on_key);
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

    /// The run to open: a share link's, or the defaults with the reason when the link is bad.
    fn initial_state() -> Result<(Scene, bool, u32, Option<String>), String> {
        let hash = web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default();
        let defaults =
            |msg: Option<String>| Scene::preset(DEFAULT_PRESET).map(|s| (s, false, 10, msg)).map_err(|e| e.to_string());
        match ShareState::from_fragment(&hash) {
            Ok(Some(s)) => Ok((s.scene, s.paused, s.steps_per_frame, Some("opened a shared run".into()))),
            Ok(None) => defaults(None),
            Err(msg) => defaults(Some(msg)),
        }
    }

    pub fn start() -> Result<(), JsValue> {
        std::panic::set_hook(Box::new(|info| {
            let text = format!("page panic: {info}");
            web_sys::console::error_1(&text.clone().into());
            set_text("status", &text);
        }));
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        ui::build(&names);
        let (scene, paused, steps_per_frame, notice) = initial_state().map_err(|e| {
            set_text("status", &format!("cannot open the default scene: {e}"));
            JsValue::from_str(&e)
        })?;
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
            probe: VecDeque::new(),
            observer: None,
            probe_height: ObserverConfig::default().probe_height,
            trails: VecDeque::new(),
            cohesive: Vec::new(),
            scene,
            values: Values::new(),
            steps_per_frame,
            running: !paused,
            error: None,
            notice,
            pending: None,
            resync: false,
            draw_pending: false,
            charts_dirty: false,
            chart_drawn_at: 0.0,
            first_frame_drawn: false,
            font: 1.0,
            observe_ms: 0.0,
            wasm_costs: Vec::new(),
        };
        let init = ToWorker::Init {
            version: PROTOCOL_VERSION,
            preset: None,
            scene: Some(Box::new(app.scene.clone())),
            seed: None,
        };
        send(&mut app, &init);
        send(&mut app, &ToWorker::SetBudget { steps_per_frame });
        if !paused {
            send(&mut app, &ToWorker::Run);
        }
        show_scene(&mut app);
        set_status(&app);
        if let Some(i) = input("probe") {
            i.set_value(&controls::fmt(app.probe_height));
        }
        APP.with(|a| *a.borrow_mut() = Some(app));
        set_play_label(!paused);
        wire();
        show_units();
        // Test and console hooks: a raw message to the worker, and an import from text.
        if let Some(w) = web_sys::window() {
            let raw = Closure::<dyn FnMut(String)>::new(|text: String| {
                with_app(|app| send_raw(app, text));
            });
            Reflect::set(&w, &"stokesbedSend".into(), raw.as_ref())?;
            raw.forget();
            let import = Closure::<dyn FnMut(String)>::new(|text: String| import_text(&text));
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
