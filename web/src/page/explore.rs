//! The map panel's model: the map shown (the preset family's shipped map, a local sweep, an
//! imported map.json), the pointer's cell, a click that loads a point (asking before it
//! restarts), and the local sweep run in background workers ("Explore around here", the
//! fluidization curve's u* sweep): one job per point, handed to whichever worker is free, points
//! filled in as they finish, progress, time left, cancel.
use super::{Download, Effect, Page, Pending};
use crate::page::regime_map::{self, local_axis, scene_value, RegimeMap, Source};
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::shared::protocol::{FromWorker, ToWorker};
use stokesbed::parameters::fmt;
use stokesbed::scene::Hydrodynamics;
use stokesbed::sweep::point::{GRID_SIZE, RUN_LENGTH};
use stokesbed::sweep::{aggregate, expand, Axis, RunResult};
use stokesbed::Scene;

/// What a sweep covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SweepKind {
    /// A grid on the map's axes around the operating point.
    Around,
    /// u* from 0 over the map's u* values at the current other parameters.
    Fluidization,
}

/// A sweep's settings as the user typed them.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRequest {
    pub kind: SweepKind,
    pub size: String,
    pub until: String,
    pub tier: String,
    /// Workers to start, as typed (the page's default is navigator.hardwareConcurrency − 1,
    /// at least 1); 1 to [`MAX_WORKERS`].
    pub workers: String,
}

/// Most sweep workers a page starts.
pub const MAX_WORKERS: usize = 16;

#[derive(Clone, Debug, PartialEq)]
pub enum JobState {
    Queued,
    Running {
        worker: usize,
        fraction: f64,
    },
    Done(RunResult),
    Failed(String),
    /// Not run: the sweep was cancelled first.
    Cancelled,
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub params: Vec<(String, String)>,
    pub scene: Scene,
    pub state: JobState,
}

/// A local sweep and its workers.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub kind: SweepKind,
    pub axes: Vec<Axis>,
    pub jobs: Vec<Job>,
    pub until: f64,
    pub workers: usize,
    pub started_at: f64,
    pub finished: bool,
    pub cancelled: bool,
    /// Counts the page's sweeps: a point's message id is `serial << 16 | index`, so an answer
    /// still queued from a cancelled sweep is not taken for one of the next.
    pub serial: u32,
}

/// Most points a sweep may have (the index part of a message id).
pub const MAX_POINTS: usize = 1 << 16;

impl Sweep {
    fn message_id(&self, index: usize) -> u32 {
        self.serial << 16 | index as u32
    }

    /// The job index of a message id of this sweep.
    fn index_of(&self, id: u32) -> Option<usize> {
        (id >> 16 == self.serial).then_some((id & 0xffff) as usize)
    }

    pub fn count(&self, f: fn(&JobState) -> bool) -> usize {
        self.jobs.iter().filter(|j| f(&j.state)).count()
    }

    pub fn done(&self) -> usize {
        self.count(|s| matches!(s, JobState::Done(_) | JobState::Failed(_) | JobState::Cancelled))
    }

    /// Fraction of the sweep's work done, counting running points by their progress.
    pub fn progress(&self) -> f64 {
        let running: f64 = self
            .jobs
            .iter()
            .map(|j| match j.state {
                JobState::Running { fraction, .. } => fraction,
                _ => 0.0,
            })
            .sum();
        ((self.done() as f64 + running) / self.jobs.len().max(1) as f64).min(1.0)
    }

    /// Seconds left: the work left at the rate so far (elapsed over work done, per worker).
    pub fn seconds_left(&self, now_ms: f64) -> Option<f64> {
        let p = self.progress();
        let elapsed = (now_ms - self.started_at) / 1000.0;
        (p > 0.0 && !self.finished).then(|| elapsed * (1.0 - p) / p)
    }

    /// The map of the points so far (unfinished ones without a label).
    pub fn map(&self, base: &Scene) -> RegimeMap {
        let points = self
            .jobs
            .iter()
            .map(|j| match &j.state {
                JobState::Done(r) => aggregate(&j.params, std::slice::from_ref(r)),
                _ => aggregate(&j.params, &[]),
            })
            .collect();
        RegimeMap { axes: self.axes.clone(), points, source: Source::Sweep, base: base.clone() }
    }
}

/// The map panel's state.
#[derive(Clone, Debug, PartialEq)]
pub struct MapPanel {
    /// The shipped map of the current preset's family, or the sweep or import shown instead.
    pub map: Option<RegimeMap>,
    /// The cell under the pointer.
    pub hover: Option<(usize, usize)>,
    pub sweep: Option<Sweep>,
    /// The preset family the panel last followed.
    pub family: Option<&'static str>,
}

impl Page {
    /// The shipped map of the scene's family, unless a sweep or an import is shown.
    pub(super) fn follow_family(&mut self, out: &mut Vec<Effect>) {
        let family = regime_map::family_of(&self.scene);
        // A sweep or an import stays until the preset's family changes.
        let shown_other = self.panel.map.as_ref().is_some_and(|m| !matches!(m.source, Source::Shipped(_)))
            && self.panel.family == Some(family.name);
        self.panel.family = Some(family.name);
        let same = matches!(self.panel.map.as_ref().map(|m| &m.source), Some(Source::Shipped(f)) if *f == family.name);
        if !shown_other && !same {
            match RegimeMap::shipped(family) {
                Ok(map) => self.panel.map = Some(map),
                Err(e) => self.notify(format!("the {} map: {e}", family.name), out),
            }
            self.panel.hover = None;
        }
        out.push(Effect::View(ViewEffect::ShowMap));
    }

    pub(super) fn on_shipped_map(&mut self, out: &mut Vec<Effect>) {
        self.panel.map = None;
        self.follow_family(out);
    }

    /// The pointer at fractions of the map's plot area (None: it left).
    pub(super) fn on_map_hover(&mut self, at: Option<(f64, f64)>, out: &mut Vec<Effect>) {
        let cell = at.and_then(|(x, y)| self.panel.map.as_ref()?.cell_at(x, y));
        if cell != self.panel.hover {
            self.panel.hover = cell;
            out.push(Effect::View(ViewEffect::ShowMap));
        }
    }

    /// A click on the map: asks to restart the run at that point.
    pub(super) fn on_map_click(&mut self, x: f64, y: f64, out: &mut Vec<Effect>) {
        let Some(map) = &self.panel.map else { return };
        let Some(p) = map.cell_at(x, y).and_then(|(i, j)| map.point(i, j)) else { return };
        match map.scene_of(p) {
            Ok(scene) => {
                let what = map.describe(p);
                out.push(Effect::View(ViewEffect::AskRestart(format!(
                    "Load the map point {what}? This restarts the run."
                ))));
                self.pending = Some(Pending { scene, control: None });
                self.notify(format!("load {what}: confirm or cancel"), out);
            }
            Err(e) => self.notify(format!("cannot load that point: {e}"), out),
        }
    }

    /// The description of the hovered cell, for the panel's line.
    pub fn map_info(&self) -> String {
        let Some(map) = &self.panel.map else { return String::new() };
        let caption = match &map.source {
            Source::Shipped(name) => {
                let (made, run) = (map.base.fidelity.stepper, self.scene.fidelity.stepper);
                let other = if made == run { String::new() } else { format!("; this run: {}", run.name()) };
                format!("shipped {name} map ({} stepper{other})", made.name())
            }
            Source::Sweep => "local sweep".to_string(),
            Source::Imported(name) => format!("imported {name}"),
        };
        match self.panel.hover.and_then(|(i, j)| map.point(i, j)) {
            Some(p) => format!("{}: {} (click to load)", caption, map.describe(p)),
            None => format!("{caption}: hover a cell for its label, click to load it"),
        }
    }

    pub(super) fn on_explore(&mut self, req: SweepRequest, out: &mut Vec<Effect>) {
        match self.plan_sweep(&req) {
            Ok(mut sweep) => {
                sweep.started_at = (self.clock)();
                let n = sweep.workers;
                let points = sweep.jobs.len();
                self.panel.map = Some(sweep.map(&self.scene));
                self.panel.sweep = Some(sweep);
                out.push(Effect::Shell(ShellEffect::StopSweepWorkers));
                out.push(Effect::Shell(ShellEffect::StartSweepWorkers(n)));
                for w in 0..n {
                    self.next_job(w, out);
                }
                self.notify(format!("sweep of {points} points started on {n} worker{}", plural(n)), out);
                out.push(Effect::View(ViewEffect::ShowMap));
            }
            Err(e) => {
                out.push(Effect::View(ViewEffect::Message { slot: "explore", text: e.clone() }));
                self.notify(e, out);
            }
        }
    }

    /// The sweep a request asks for, checked (sizes from the core's `GRID_SIZE` and `RUN_LENGTH`).
    fn plan_sweep(&self, req: &SweepRequest) -> Result<Sweep, String> {
        let number = |text: &str, p: &stokesbed::parameters::Parameter| {
            let v = text.trim().parse::<f64>().unwrap_or(f64::NAN);
            p.check(v).map_err(|e| e.to_string())
        };
        let size = number(&req.size, &GRID_SIZE)? as usize;
        let until = number(&req.until, &RUN_LENGTH)?;
        let tier = Hydrodynamics::parse(req.tier.trim()).map_err(|e| e.to_string())?;
        let workers = req.workers.trim().parse::<usize>().ok().filter(|n| (1..=MAX_WORKERS).contains(n));
        let workers = workers
            .ok_or_else(|| format!("workers: must be a whole number from 1 to {MAX_WORKERS}; got {:?}", req.workers))?;
        let map = self.panel.map.as_ref().ok_or("no map to explore on")?;
        let base = self
            .scene
            .with_set("fidelity.hydrodynamics", &format!("\"{}\"", tier.name()))
            .map_err(|e| e.to_string())?;
        let axes: Vec<Axis> = match req.kind {
            SweepKind::Around => map
                .axes
                .iter()
                .map(|a| {
                    let v = scene_value(&self.scene, &a.key).ok_or(format!("the scene has no {}", a.key))?;
                    Ok(local_axis(a, v, size))
                })
                .collect::<Result<_, String>>()?,
            SweepKind::Fluidization => {
                // The map's u* values, from 0 (the bed without gas, which the expansion divides by).
                let mut u = map.axes.iter().find(|a| a.key == "gas.u").ok_or("this map has no u* axis")?.clone();
                if !u.values.iter().any(|v| v.parse::<f64>() == Ok(0.0)) {
                    u.values.insert(0, "0".into());
                }
                vec![u]
            }
        };
        let points = expand(&axes, 1)?;
        if points.len() > MAX_POINTS {
            return Err(format!("{} points: at most {MAX_POINTS}", points.len()));
        }
        let jobs = points
            .into_iter()
            .map(|p| {
                let scene = base.with_sets(&p.params).map_err(|e| format!("{}: {e}", p.key()))?;
                Ok(Job { params: p.params, scene, state: JobState::Queued })
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Sweep {
            kind: req.kind,
            axes,
            jobs,
            until: self.scene.time + until,
            workers,
            started_at: 0.0,
            finished: false,
            cancelled: false,
            serial: self.panel.sweep.as_ref().map_or(1, |s| (s.serial + 1) & 0xffff),
        })
    }

    /// Gives worker `w` the next queued point, if any; finishes the sweep when none is left.
    fn next_job(&mut self, w: usize, out: &mut Vec<Effect>) {
        let Some(sweep) = self.panel.sweep.as_mut().filter(|s| !s.finished) else { return };
        if let Some(k) = sweep.jobs.iter().position(|j| j.state == JobState::Queued) {
            let id = sweep.message_id(k);
            let job = &mut sweep.jobs[k];
            job.state = JobState::Running { worker: w, fraction: 0.0 };
            let msg = ToWorker::Sweep { id, scene: Box::new(job.scene.clone()), until: sweep.until };
            out.push(Effect::Shell(ShellEffect::PostSweep { worker: w, message: msg }));
        } else if sweep.done() == sweep.jobs.len() {
            sweep.finished = true;
            let failed = sweep.count(|s| matches!(s, JobState::Failed(_)));
            let secs = ((self.clock)() - sweep.started_at) / 1000.0;
            let n = sweep.jobs.len();
            out.push(Effect::Shell(ShellEffect::StopSweepWorkers));
            let failed = if failed > 0 { format!(", {failed} failed") } else { String::new() };
            self.notify(format!("sweep done: {n} points in {}{failed}", duration(secs)), out);
        }
    }

    /// A message from sweep worker `w`.
    pub(super) fn on_sweep_worker(&mut self, w: usize, msg: FromWorker, out: &mut Vec<Effect>) {
        let Some(sweep) = self.panel.sweep.as_mut().filter(|s| !s.finished) else { return };
        match msg {
            FromWorker::SweepProgress { id, fraction } => {
                if let Some(Job { state: JobState::Running { fraction: f, .. }, .. }) = sweep.jobs.get_mut(id as usize)
                {
                    *f = fraction.clamp(0.0, 1.0);
                }
            }
            FromWorker::SweepPoint { id, result, error, .. } => {
                let Some(k) = sweep.index_of(id) else { return };
                if let Some(job) = sweep.jobs.get_mut(k) {
                    job.state = match (result, error) {
                        (Some(r), None) => JobState::Done(r),
                        (_, e) => JobState::Failed(e.unwrap_or_else(|| "no result".into())),
                    };
                }
                self.refresh_sweep_map();
                self.next_job(w, out);
            }
            FromWorker::Error { message, .. } => self.fail_worker_job(w, message, out),
            _ => {}
        }
        out.push(Effect::View(ViewEffect::ShowMap));
    }

    /// Worker `w` failed (a panic, a trap): its point is failed and the sweep goes on.
    pub(super) fn fail_worker_job(&mut self, w: usize, why: String, out: &mut Vec<Effect>) {
        let Some(sweep) = self.panel.sweep.as_mut() else { return };
        for job in &mut sweep.jobs {
            if matches!(job.state, JobState::Running { worker, .. } if worker == w) {
                job.state = JobState::Failed(why.clone());
            }
        }
        self.refresh_sweep_map();
        self.next_job(w, out);
        out.push(Effect::View(ViewEffect::ShowMap));
    }

    fn refresh_sweep_map(&mut self) {
        if let (Some(sweep), Some(map)) = (&self.panel.sweep, &self.panel.map) {
            if map.source == Source::Sweep {
                let base = map.base.clone();
                self.panel.map = Some(sweep.map(&base));
            }
        }
    }

    pub(super) fn on_cancel_sweep(&mut self, out: &mut Vec<Effect>) {
        let Some(sweep) = self.panel.sweep.as_mut().filter(|s| !s.finished) else { return };
        sweep.finished = true;
        sweep.cancelled = true;
        for job in &mut sweep.jobs {
            if matches!(job.state, JobState::Queued | JobState::Running { .. }) {
                job.state = JobState::Cancelled;
            }
        }
        let done = sweep.count(|s| matches!(s, JobState::Done(_)));
        out.push(Effect::Shell(ShellEffect::StopSweepWorkers));
        out.push(Effect::View(ViewEffect::ShowMap));
        self.notify(format!("sweep cancelled: {done} points finished"), out);
    }

    pub(super) fn on_map_import(&mut self, name: &str, text: &str, out: &mut Vec<Effect>) {
        match RegimeMap::parse(text, Source::Imported(name.to_string()), self.scene.clone()) {
            Ok(map) => {
                let n = map.points.len();
                self.panel.map = Some(map);
                self.panel.hover = None;
                out.push(Effect::View(ViewEffect::Message { slot: "map-import", text: String::new() }));
                out.push(Effect::View(ViewEffect::ShowMap));
                self.notify(format!("imported map {name}: {n} points"), out);
            }
            Err(e) => {
                let msg = format!("map import failed: {e}");
                out.push(Effect::View(ViewEffect::Message { slot: "map-import", text: msg.clone() }));
                self.notify(msg, out);
            }
        }
    }

    pub(super) fn export_map(&mut self, out: &mut Vec<Effect>) {
        match &self.panel.map {
            Some(map) => out.push(Effect::Shell(ShellEffect::Download(Download::Text {
                name: "map.json".into(),
                mime: "application/json",
                text: map.to_json(),
            }))),
            None => self.notify("no map to export", out),
        }
    }

    /// The sweep line: points done, progress, time left.
    pub fn sweep_text(&self) -> String {
        let Some(s) = &self.panel.sweep else { return String::new() };
        let failed = s.count(|j| matches!(j, JobState::Failed(_)));
        let failed = if failed > 0 { format!(", {failed} failed") } else { String::new() };
        let head = format!("{} of {} points{failed}", s.count(|j| matches!(j, JobState::Done(_))), s.jobs.len());
        if s.cancelled {
            format!("{head}; cancelled")
        } else if s.finished {
            format!("{head}; done")
        } else {
            let left = s
                .seconds_left((self.clock)())
                .map_or("estimating the time left".into(), |t| format!("about {} left", duration(t)));
            format!("{head} on {} worker{}, t ≤ {}; {left}", s.workers, plural(s.workers), fmt(s.until))
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// Seconds as `42 s` or `3 min 5 s`.
pub fn duration(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    if s < 60 {
        format!("{s} s")
    } else {
        format!("{} min {} s", s / 60, s % 60)
    }
}
