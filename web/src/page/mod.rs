//! The page's model: everything the page knows (the run as the worker last reported it, the
//! history, the controls' values, a restart waiting for confirmation, the share state, the
//! messages for the user), changed only by [`Page::update`], which turns one [`Event`] into the
//! [`Effect`]s the page must carry out. No DOM here: `view` reads a `&Page` and writes the DOM,
//! `wiring` turns DOM events into events, `link` posts to the worker. Tested natively.
pub mod cell_colours;
pub mod cell_fit;
pub mod compare;
pub mod controls;
mod events;
pub mod explore;
pub mod fidelity;
pub mod history;
pub mod ids;
pub mod lesson;
pub mod mailbox;
mod playback;
pub mod profile;
mod recovery;
pub mod regime;
pub mod regime_map;
pub mod share;
mod takehome;
mod text;
pub mod units;

use crate::page::controls::{Control, Values};
use crate::page::ids::Chart;
use crate::page::lesson::ViewMode;
use crate::page::share::ShareState;
use crate::shared::protocol::{BenchScope, ErrorCode, FrameHeader, FromWorker, ToWorker, PROTOCOL_VERSION};
use crate::worker::engine::jobs::MAX_BENCH_REPEATS;
pub use events::{key_event, DisplayChange, Download, Effect, Event, ShellEffect, ViewEffect};
use explore::MapPanel;
use history::History;
pub use lesson::{Layout, LessonEvent, LessonState, LessonText};
pub use recovery::MAX_RECOVERIES;
use regime::RegimeLog;
use share::SnapshotFor;
use std::collections::{BTreeSet, VecDeque};
use stokesbed::study::Cost;
use stokesbed::Scene;
pub use takehome::LINK_SLOT;

/// Steps per frame of a page without a share link.
pub const DEFAULT_STEPS_PER_FRAME: u32 = 10;
/// Charts redraw at most this often; the cell redraws every animation frame.
pub const CHART_INTERVAL_MS: f64 = 100.0;
/// While running, the address bar's resumable state is refreshed this often.
pub const SHARE_REFRESH_MS: f64 = 5_000.0;

/// The latest frame from the worker.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub header: FrameHeader,
    /// x, z of the mobile spheres, then of the fixed ones.
    pub positions: Vec<f32>,
    /// u_x, u_z of the mobile spheres.
    pub velocities: Vec<f32>,
}

/// How the cell and the plots are drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Display {
    pub by_speed: bool,
    pub ghosts: bool,
    pub arrows: bool,
    /// Draw the whole cell, not the view fitted to the bed (`cell_fit::BedView`).
    pub whole_cell: bool,
    pub trails: bool,
    /// Large mode (projectors): bigger text and plot canvases.
    pub large: bool,
    /// The projector profile (`profile.rs`): white ground, dark outlines, strong colours, thick
    /// plot lines; in the address as `projector=1`.
    pub projector: bool,
    pub charts: BTreeSet<Chart>,
}

impl Default for Display {
    fn default() -> Self {
        Display {
            by_speed: false,
            ghosts: false,
            arrows: false,
            whole_cell: false,
            trails: false,
            large: false,
            projector: false,
            charts: Chart::SHOWN_AT_START.into_iter().collect(),
        }
    }
}

/// A restart waiting for the user's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Pending {
    pub scene: Scene,
    /// The control that asked, and its new value.
    pub control: Option<(Control, f64)>,
}

/// The page's state.
#[derive(Clone, Debug)]
pub struct Page {
    /// The page's copy of the run's scene: the configuration with every applied change.
    pub scene: Scene,
    pub values: Values,
    pub steps_per_frame: u32,
    pub running: bool,
    pub frame: Option<Frame>,
    pub history: History,
    /// The regime windows the worker closed in this run.
    pub regimes: RegimeLog,
    /// The map panel and its sweep.
    pub panel: MapPanel,
    pub display: Display,
    /// The last worker error (cleared by the next user action).
    pub error: Option<String>,
    /// The last message for the user (range checks, share links, imports).
    pub notice: Option<String>,
    pub pending: Option<Pending>,
    /// This browser's cost of every studied setting ("Measure cost here"), and whether all came.
    pub costs: Vec<Cost>,
    pub costs_done: Option<bool>,
    pub bench: Option<String>,
    /// A benchmark asked of the worker and not answered yet.
    pub bench_running: bool,
    /// What the benchmark box last asked the worker to time.
    pub bench_scope: BenchScope,
    /// Mean time the page spends on its statistics per frame (ms).
    pub observe_ms: f64,
    /// The lesson being followed.
    pub lesson: Option<LessonState>,
    /// Basics or Full.
    pub mode: ViewMode,
    /// Whether the clip recorder runs.
    pub recording: bool,
    /// Run B of a comparison.
    pub compare: Option<compare::CompareRun>,
    /// How much of run A's cell the view shows: fitted to its bed.
    pub bed_view: crate::page::cell_fit::BedView,
    /// The last frames, for the replay slider, and the step of the one shown while scrubbing.
    replay: crate::shared::replay::Replay<Frame>,
    scrub: Option<u64>,
    /// The plots the Full view shows outside a lesson (kept while Basics or a lesson decides).
    full_charts: BTreeSet<crate::page::ids::Chart>,
    /// The exact state (mobile spheres and time) of the last snapshot of this run, for links.
    resume: Option<Scene>,
    snapshots: VecDeque<(SnapshotFor, u64)>,
    /// Counts restarts: a snapshot asked for before one belongs to an older run.
    generation: u64,
    /// Re-read the scene from the worker's echo (after the worker refused a change).
    resync: bool,
    /// A lost worker's replacements and what they resumed (`recovery`).
    recovery: recovery::Recovery,
    draw_pending: bool,
    charts_dirty: bool,
    chart_drawn_at: f64,
    first_frame_drawn: bool,
    snapshot_asked_at: f64,
    clock: fn() -> f64,
}

impl Page {
    /// The page for a URL fragment (a share link, or none) and the effects that start it. A bad
    /// link opens the defaults and says why.
    pub fn open(fragment: &str, clock: fn() -> f64) -> Result<(Page, Vec<Effect>), String> {
        let defaults = || Scene::preset(crate::shared::protocol::DEFAULT_PRESET).map_err(|e| e.to_string());
        let (fragment, projector) = profile::split(fragment);
        let fragment = fragment.as_str();
        let lesson_link = crate::page::lesson::parse_fragment(fragment);
        let share = match &lesson_link {
            Ok(None) => ShareState::from_fragment(fragment),
            _ => Ok(None),
        };
        let mut compare = None;
        let (scene, paused, steps_per_frame, mut notice, mode) = match share {
            Ok(Some(s)) => {
                compare = s.compare.clone();
                let notice = if s.scene.time > 0.0 {
                    format!("opened a run shared at time {}", crate::page::controls::fmt(s.scene.time))
                } else {
                    "opened a shared run".to_string()
                };
                (s.scene, s.paused, s.steps_per_frame, Some(notice), s.view)
            }
            Ok(None) => (defaults()?, false, DEFAULT_STEPS_PER_FRAME, None, ViewMode::Full),
            Err(msg) => (defaults()?, false, DEFAULT_STEPS_PER_FRAME, Some(msg), ViewMode::Full),
        };
        if let Err(e) = &lesson_link {
            notice = Some(format!("{e}; opened the defaults"));
        }
        let opening = Page::lesson_opening(&lesson_link);
        let (scene, paused) = match &opening {
            Some((_, lesson_scene)) => (lesson_scene.clone(), false),
            None => (scene, paused),
        };
        let mut page = Page {
            values: crate::page::controls::values_of(&scene, &Values::new(), steps_per_frame),
            // A shared state is the scene itself; `resume` holds later snapshots of this run.
            resume: None,
            scene,
            steps_per_frame,
            running: !paused,
            frame: None,
            history: History::default(),
            regimes: RegimeLog::default(),
            panel: MapPanel { map: None, hover: None, sweep: None, family: None },
            display: Display { projector, ..Display::default() },
            error: None,
            notice,
            pending: None,
            costs: Vec::new(),
            costs_done: None,
            bench: None,
            bench_running: false,
            bench_scope: BenchScope::default(),
            observe_ms: 0.0,
            lesson: None,
            recording: false,
            compare: None,
            bed_view: crate::page::cell_fit::BedView::default(),
            replay: crate::shared::replay::Replay::default(),
            scrub: None,
            mode,
            full_charts: crate::page::ids::Chart::SHOWN_AT_START.into_iter().collect(),
            snapshots: VecDeque::new(),
            generation: 0,
            resync: false,
            recovery: recovery::Recovery::default(),
            draw_pending: false,
            charts_dirty: false,
            chart_drawn_at: f64::NEG_INFINITY,
            first_frame_drawn: false,
            snapshot_asked_at: clock(),
            clock,
        };
        let mut out = vec![
            Effect::Shell(ShellEffect::Post(page.init())),
            Effect::Shell(ShellEffect::Post(ToWorker::SetBudget { steps_per_frame })),
        ];
        if page.running {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::Run)));
        }
        out.extend([Effect::View(ViewEffect::ShowScene), Effect::View(ViewEffect::ShowStatus)]);
        if projector {
            out.push(Effect::View(ViewEffect::Profile(true)));
        }
        page.follow_family(&mut out);
        if let Some(spec) = compare {
            page.start_compare(spec, &mut out);
            page.restart_compare(&mut out);
        }
        if let Some((state, _)) = opening {
            page.lesson = Some(state);
            page.show_step(&mut out);
        } else if let Ok(Some((name, step))) = lesson_link {
            page.open_lesson(&name, step, &mut out);
        } else if page.mode == ViewMode::Basics {
            page.set_mode(ViewMode::Basics, &mut out);
        }
        out.push(Effect::View(ViewEffect::ShowLayout));
        Ok((page, out))
    }

    fn init(&self) -> ToWorker {
        Page::init_of(self.scene.clone())
    }

    /// The worker's start on `scene`.
    fn init_of(scene: Scene) -> ToWorker {
        ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: None }
    }

    /// Applies one event; returns what the page must do, in order.
    pub fn update(&mut self, event: Event) -> Vec<Effect> {
        let mut out = Vec::new();
        match event {
            Event::Frame(frame) => self.on_frame(*frame, &mut out),
            Event::Worker(msg) => self.on_worker(msg, &mut out),
            Event::WorkerGarbled(e) => self.fail(e, &mut out),
            Event::WorkerLost => self.on_worker_lost(&mut out),
            Event::WorkerFailed(e) => {
                // A trap follows the worker's own panic report; keep the report, it says more.
                if self.error.is_none() {
                    self.error = Some(format!("worker error: {e}"));
                }
                out.push(Effect::View(ViewEffect::ShowStatus));
            }
            Event::Play => {
                self.stop_scrubbing(&mut out);
                self.error = None;
                self.notice = None;
                let msg = if self.running { ToWorker::Pause } else { ToWorker::Run };
                self.post_both(msg, &mut out);
                out.push(Effect::View(ViewEffect::ShowStatus));
            }
            Event::Step => self.post_both(ToWorker::Step { n: self.steps_per_frame }, &mut out),
            Event::Reset => {
                if self.recovery.take_resumed() {
                    // A new worker's own start is the state it resumed; the run's start is ours.
                    out.push(Effect::Shell(ShellEffect::Post(self.init())));
                    if self.running {
                        out.push(Effect::Shell(ShellEffect::Post(ToWorker::Run)));
                    }
                } else {
                    self.post_both(ToWorker::Reset { seed: None }, &mut out);
                }
                if let Some(c) = &mut self.compare {
                    (c.history, c.frame) = (Default::default(), None);
                }
                self.notify("reset to the start of the run", &mut out);
            }
            Event::Slide { control, position, released } => self.on_slide(control, position, released, &mut out),
            Event::Typed { control, text } => self.on_value(control, text.trim().parse().unwrap_or(f64::NAN), &mut out),
            Event::Value { control, value } => self.on_value(control, value, &mut out),
            Event::Choose { choice, value } => self.on_choice(choice, &value, &mut out),
            Event::Preset(name) => self.on_preset(&name, &mut out),
            Event::Confirm(yes) => self.on_confirm(yes, &mut out),
            Event::YImages(on) => self.on_y_images(on, &mut out),
            Event::Rotation(on) => self.on_rotation(on, &mut out),
            Event::Auto { measure, target } => self.on_auto(&measure, &target, &mut out),
            Event::MeasureCost => {
                self.costs.clear();
                self.costs_done = Some(false);
                out.push(Effect::View(ViewEffect::ShowCosts));
                out.push(Effect::Shell(ShellEffect::Post(ToWorker::Cost {
                    steps: stokesbed::study::COST_STEPS as u32,
                })));
            }
            Event::Bench { repeats, scope } => {
                let repeats = repeats.trim().parse::<u32>().unwrap_or(5).clamp(1, MAX_BENCH_REPEATS);
                self.bench = None;
                self.bench_running = true;
                self.bench_scope = BenchScope::parse(&scope).unwrap_or_default();
                out.push(Effect::View(ViewEffect::ShowBench));
                out.push(Effect::Shell(ShellEffect::Post(ToWorker::Bench { repeats, scope: self.bench_scope })));
            }
            Event::Display(change) => self.on_display(change, &mut out),
            Event::Probe(text) => self.on_probe(&text, &mut out),
            Event::Export(kind) => self.on_export(kind, &mut out),
            Event::Share => self.ask_snapshot(SnapshotFor::Share, &mut out),
            Event::Import(Ok(text)) => self.on_import(&text, &mut out),
            Event::Import(Err(e)) => self.notify(format!("import failed: {e}"), &mut out),
            Event::AnimationFrame => self.on_animation_frame(&mut out),
            Event::Raw(text) => out.push(Effect::Shell(ShellEffect::PostRaw(text))),
            Event::Explore(req) => self.on_explore(req, &mut out),
            Event::CancelSweep => self.on_cancel_sweep(&mut out),
            Event::SweepWorker { worker, message } => self.on_sweep_worker(worker, message, &mut out),
            Event::SweepWorkerFailed { worker, message } => self.fail_worker_job(worker, message, &mut out),
            Event::MapHover(at) => self.on_map_hover(at, &mut out),
            Event::MapClick { x, y } => self.on_map_click(x, y, &mut out),
            Event::ShippedMap => self.on_shipped_map(&mut out),
            Event::ImportMap { name, text: Ok(text) } => self.on_map_import(&name, &text, &mut out),
            Event::ImportMap { text: Err(e), .. } => self.notify(format!("map import failed: {e}"), &mut out),
            Event::EffectFailed(e) => self.notify(e, &mut out),
            Event::Lesson(e) => self.on_lesson(e, &mut out),
            Event::Mode(value) => self.on_mode(&value, &mut out),
            Event::Scrub(position) => self.on_scrub(position, &mut out),
            Event::Compare { key, value } => self.on_compare(&key, &value, &mut out),
            Event::StopCompare => self.stop_compare(&mut out),
            Event::CompareFrame(frame) => self.on_compare_frame(*frame, &mut out),
            Event::CompareWorker(msg) => self.on_compare_worker(msg, &mut out),
            Event::CompareFailed(e) => self.compare_failed(e, &mut out),
            Event::ResumeHere => self.on_resume_here(&mut out),
            Event::ClipFailed(why) => self.clip_failed(why, &mut out),
        }
        out
    }

    fn on_frame(&mut self, mut frame: Frame, out: &mut Vec<Effect>) {
        if self.ack_a(&frame, out) {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::FrameAck)));
        }
        self.continue_after_recovery(&mut frame, out);
        let started = (self.clock)();
        let previous = self.frame.take().filter(|p| p.header.step != frame.header.step).map(|p| p.positions);
        self.history.record(&frame.header, &frame.positions, &frame.velocities, previous);
        self.keep_frame(&frame);
        let now = (self.clock)();
        self.observe_ms = 0.9 * self.observe_ms + 0.1 * (now - started);
        if frame.header.fresh {
            self.bed_view.reset();
            self.resume = None;
            self.regimes.clear();
            out.push(Effect::View(ViewEffect::ShowRegime));
        }
        if self.regimes.extend(&frame.header.regime) {
            out.push(Effect::View(ViewEffect::ShowRegime));
        }
        if std::mem::take(&mut self.resync) {
            self.sync_from_echo(&frame.header.params);
            out.extend([Effect::View(ViewEffect::ShowScene)]);
        }
        let top = crate::page::cell_fit::z_top(&frame.positions);
        self.bed_view.follow(frame.header.cell[2], top, now, !self.recording);
        let was_running = self.running;
        self.running = frame.header.running;
        self.frame = Some(frame);
        self.charts_dirty = true;
        out.push(Effect::View(ViewEffect::ShowRun));
        if was_running && !self.running {
            self.ask_snapshot(SnapshotFor::Url, out);
        } else if was_running != self.running {
            out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
        } else if self.running && now - self.snapshot_asked_at >= SHARE_REFRESH_MS {
            self.ask_snapshot(SnapshotFor::Url, out);
        }
        self.request_draw(out);
    }

    fn on_worker(&mut self, msg: FromWorker, out: &mut Vec<Effect>) {
        match msg {
            FromWorker::Ready { version } => {
                if version != PROTOCOL_VERSION {
                    self.error = Some(format!("worker protocol {version} ≠ page {PROTOCOL_VERSION}; reload"));
                    out.push(Effect::View(ViewEffect::ShowStatus));
                }
            }
            FromWorker::Frame(header) => {
                let frame = Frame { header: *header, positions: Vec::new(), velocities: Vec::new() };
                self.on_frame(frame, out);
            }
            FromWorker::Snapshot { t, scene } => self.on_snapshot(t, *scene, out),
            FromWorker::Cost { rows, done } => {
                self.costs = rows;
                self.costs_done = Some(done);
                out.push(Effect::View(ViewEffect::ShowCosts));
                if done {
                    out.push(Effect::View(ViewEffect::ShowFidelity));
                    self.notice = Some("cost measured in this browser".into());
                    out.push(Effect::View(ViewEffect::ShowStatus));
                }
            }
            FromWorker::Bench { text } => {
                self.bench = Some(text);
                self.bench_running = false;
                out.push(Effect::View(ViewEffect::ShowBench));
                self.notice = Some("benchmark done".into());
                out.push(Effect::View(ViewEffect::ShowStatus));
            }
            // The main worker runs no sweep points; sweep workers' messages come as `SweepWorker`.
            FromWorker::SweepProgress { .. } | FromWorker::SweepPoint { .. } => {}
            FromWorker::Error { code, message } => {
                self.resync |= matches!(code, ErrorCode::Invalid | ErrorCode::RestartNeeded);
                self.error = Some(format!("{message} [{}]", code.name()));
                out.push(Effect::View(ViewEffect::ShowStatus));
            }
        }
    }

    fn fail(&mut self, e: String, out: &mut Vec<Effect>) {
        self.error = Some(e);
        out.push(Effect::View(ViewEffect::ShowStatus));
    }

    /// Shows `text` as the message of the moment (and clears the last error).
    fn notify(&mut self, text: impl Into<String>, out: &mut Vec<Effect>) {
        self.error = None;
        self.notice = Some(text.into());
        out.push(Effect::View(ViewEffect::ShowStatus));
    }

    fn request_draw(&mut self, out: &mut Vec<Effect>) {
        if !self.draw_pending {
            self.draw_pending = true;
            out.push(Effect::Shell(ShellEffect::RequestDraw));
        }
    }

    fn on_animation_frame(&mut self, out: &mut Vec<Effect>) {
        self.draw_pending = false;
        if self.frame.is_some() {
            out.push(Effect::View(ViewEffect::DrawCell));
            if !self.first_frame_drawn {
                self.first_frame_drawn = true;
                out.push(Effect::Shell(ShellEffect::FirstFrameDrawn));
            }
            let now = (self.clock)();
            if self.charts_dirty && now - self.chart_drawn_at >= CHART_INTERVAL_MS {
                self.chart_drawn_at = now;
                self.charts_dirty = false;
                out.push(Effect::View(ViewEffect::DrawCharts));
            } else if self.charts_dirty {
                self.request_draw(out);
            }
        }
        out.push(Effect::View(ViewEffect::ShowStatus));
    }

    fn on_display(&mut self, change: DisplayChange, out: &mut Vec<Effect>) {
        let d = &mut self.display;
        match change {
            DisplayChange::BySpeed(on) => d.by_speed = on,
            DisplayChange::Ghosts(on) => d.ghosts = on,
            DisplayChange::WholeCell(on) => d.whole_cell = on,
            DisplayChange::Arrows(on) => d.arrows = on,
            DisplayChange::Trails(on) => d.trails = on,
            DisplayChange::Chart(chart, on) => {
                if on {
                    d.charts.insert(chart);
                } else {
                    d.charts.remove(&chart);
                }
                out.push(Effect::View(ViewEffect::ShowChart(chart, on)));
                self.remember_charts();
                self.charts_dirty = true;
            }
            DisplayChange::ToggleLarge => {
                d.large = !d.large;
                out.push(Effect::View(ViewEffect::ResizeCharts(d.large)));
                self.charts_dirty = true;
            }
            DisplayChange::ToggleProjector => {
                d.projector = !d.projector;
                out.push(Effect::View(ViewEffect::Profile(d.projector)));
                out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
                self.charts_dirty = true;
            }
            // The window changed size: the cell canvas is refitted when it is drawn.
            DisplayChange::Resized => {}
        }
        self.request_draw(out);
    }

    fn on_probe(&mut self, text: &str, out: &mut Vec<Effect>) {
        let v = text.trim().parse::<f64>().unwrap_or(f64::NAN);
        let l3 = self.scene.cell[2];
        if !(v.is_finite() && (0.0..l3).contains(&v)) {
            let msg = format!("probe height must be between 0 and {}", crate::page::controls::fmt(l3));
            out.push(Effect::View(ViewEffect::Message { slot: "probe", text: msg.clone() }));
            return self.notify(msg, out);
        }
        out.push(Effect::View(ViewEffect::Message { slot: "probe", text: String::new() }));
        self.history.probe_height = v;
        if let Some(cell) = self.frame.as_ref().map(|f| f.header.cell) {
            self.history.restart_stats(cell);
        }
    }

    /// Starts the worker on `scene`, keeping the play state.
    fn restart(&mut self, scene: Scene, out: &mut Vec<Effect>) {
        self.scene = scene;
        self.generation += 1;
        self.resume = None;
        out.push(Effect::Shell(ShellEffect::Post(self.init())));
        if self.running {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::Run)));
        }
        self.values = crate::page::controls::values_of(&self.scene, &self.values, self.steps_per_frame);
        out.push(Effect::View(ViewEffect::ShowScene));
        out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
        self.follow_family(out);
        self.restart_compare(out);
    }

    fn on_import(&mut self, text: &str, out: &mut Vec<Effect>) {
        match Scene::from_json(text) {
            Ok(scene) => {
                out.push(Effect::View(ViewEffect::Message { slot: "import", text: String::new() }));
                let name = scene.name.clone();
                self.restart(scene, out);
                self.notify(format!("imported scene {name}"), out);
            }
            Err(e) => {
                let msg = format!("import failed: {e}");
                out.push(Effect::View(ViewEffect::Message { slot: "import", text: msg.clone() }));
                self.notify(msg, out);
            }
        }
    }

    /// The volume fraction profile and velocity distributions of the page's statistics.
    pub fn stats(&self) -> Option<&history::Stats> {
        self.history.stats.as_ref()
    }
}
