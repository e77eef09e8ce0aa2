//! The worker's state machine: owns one `Simulation` and every job the worker does (stepping,
//! settings, snapshots, and the timed `Bench` and `Cost` jobs of [`jobs`]); answers `ToWorker`
//! messages with `Outgoing` frames and errors through the caller's sink, timed by the caller's
//! clock. Keeps at most one frame in flight.
pub mod jobs;

use crate::shared::protocol::{
    ErrorCode, FrameHeader, FromWorker, Params, RegimeWindow, ToWorker, DEFAULT_PRESET, MAX_STEPS_PER_FRAME,
    PROTOCOL_VERSION,
};
use crate::shared::replay::Replay;
use crate::worker::rate::RateMeter;
use stokesbed::sweep::regime_run::SampledRegime;
use stokesbed::{Sample, Scene, Simulation};

/// A message for the page; frames carry positions and velocities beside the header.
#[derive(Clone, Debug, PartialEq)]
pub enum Outgoing {
    Message(FromWorker),
    Frame(Box<FrameHeader>, Vec<f32>, Vec<f32>),
}

/// Worker state between messages.
#[derive(Clone, Debug)]
pub struct Engine {
    sim: Option<Simulation>,
    /// The scene a reset returns to: the initial configuration with every mid-run change applied.
    initial: Option<Scene>,
    running: bool,
    in_flight: bool,
    frame_due: bool,
    fresh: bool,
    cohesion_changed: bool,
    steps_per_frame: u32,
    seq: u64,
    samples: Vec<Sample>,
    /// The regime classifier of the current run and settings, and the windows it closed since
    /// the last frame.
    regime: Option<SampledRegime>,
    closed: Vec<RegimeWindow>,
    panic_next: bool,
    /// Steps per second and ms per step of wall time, measured by the caller's clock.
    rate: RateMeter,
    /// The exact state of every frame sent, the last few thousand (`replay`), for `Rewind`.
    kept: Replay<Kept>,
}

/// A frame's exact state: time, positions, velocities, angular velocities.
#[derive(Clone, Debug)]
struct Kept {
    t: f64,
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    omega: Vec<f64>,
}

impl Default for Engine {
    fn default() -> Self {
        Engine {
            sim: None,
            initial: None,
            running: false,
            in_flight: false,
            frame_due: false,
            fresh: false,
            cohesion_changed: false,
            steps_per_frame: 10,
            seq: 0,
            samples: Vec::new(),
            regime: None,
            closed: Vec::new(),
            panic_next: false,
            rate: RateMeter::default(),
            kept: Replay::default(),
        }
    }
}

fn error(code: ErrorCode, message: impl Into<String>) -> Outgoing {
    Outgoing::Message(FromWorker::error(code, message))
}

/// A core error with what happened to the run.
fn core_error(e: &stokesbed::Error, then: &str) -> Outgoing {
    error(ErrorCode::from(e), format!("{e}{then}"))
}

fn step_error(e: &stokesbed::Error) -> Outgoing {
    core_error(e, "; paused at the last good state")
}

/// Indices of the cohesive mobile spheres, as the core chose them (`Simulation::cohesive`).
pub fn cohesive_indices(sim: &Simulation) -> Vec<u32> {
    sim.cohesive().iter().enumerate().filter(|(_, &c)| c).map(|(i, _)| i as u32).collect()
}

impl Engine {
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    pub fn running(&self) -> bool {
        self.running
    }

    /// Steps per second and ms per step as the frames report them.
    pub fn rate(&self) -> &RateMeter {
        &self.rate
    }

    /// Rebuilds an engine from a last good simulation after a crash, paused.
    pub fn recovered(sim: Simulation) -> Engine {
        let regime = Some(SampledRegime::new(&sim));
        Engine {
            initial: Some(sim.scene().clone()),
            sim: Some(sim),
            regime,
            frame_due: true,
            fresh: true,
            ..Engine::default()
        }
    }

    /// Handles one raw message from the page; a malformed one is answered by `bad-message`.
    pub fn handle_text(&mut self, text: &str, now: &dyn Fn() -> f64, post: &mut dyn FnMut(Outgoing)) {
        match ToWorker::parse(text) {
            Ok(msg) => self.handle(msg, now, post),
            Err(e) => post(error(ErrorCode::BadMessage, e)),
        }
    }

    /// Handles one message; `post` gets what to send, in order (a `Cost` job posts each finished
    /// setting as it goes). `now` is the caller's clock in ms: it times the jobs and the rate meter.
    pub fn handle(&mut self, msg: ToWorker, now: &dyn Fn() -> f64, post: &mut dyn FnMut(Outgoing)) {
        let started = now();
        let steps_before = self.steps();
        match msg {
            ToWorker::Bench { repeats, scope } => {
                self.running = false;
                post(jobs::bench(repeats, scope, now));
            }
            ToWorker::Cost { steps } => {
                self.running = false;
                jobs::cost(steps, now, post);
            }
            ToWorker::Sweep { id, scene, until } => {
                self.running = false;
                jobs::sweep_point(id, &scene, until, now, post);
            }
            msg => self.reply(msg).into_iter().for_each(&mut *post),
        }
        let end = now();
        let steps = self.steps().saturating_sub(steps_before);
        self.rate.record(end, steps, end - started, self.running);
    }

    /// [`Engine::handle`] collecting what it posts.
    pub fn collect(&mut self, msg: ToWorker, now: &dyn Fn() -> f64) -> Vec<Outgoing> {
        let mut out = Vec::new();
        self.handle(msg, now, &mut |o| out.push(o));
        out
    }

    fn steps(&self) -> u64 {
        self.sim.as_ref().map_or(0, Simulation::steps)
    }

    fn start(&mut self, scene: Scene) -> Result<(), stokesbed::Error> {
        let sim = Simulation::new(&scene)?;
        self.initial = Some(scene);
        self.regime = Some(SampledRegime::new(&sim));
        self.sim = Some(sim);
        self.samples.clear();
        self.closed.clear();
        self.kept.clear();
        self.frame_due = true;
        self.fresh = true;
        Ok(())
    }

    /// Every message but the timed jobs: returns what to post, in order.
    fn reply(&mut self, msg: ToWorker) -> Vec<Outgoing> {
        let mut out = Vec::new();
        match msg {
            ToWorker::Init { version, preset, scene, seed } => {
                if version != PROTOCOL_VERSION {
                    out.push(error(
                        ErrorCode::Version,
                        format!("page speaks protocol {version}, worker {PROTOCOL_VERSION}; reload the page"),
                    ));
                    return out;
                }
                let scene = match (scene, preset) {
                    (Some(s), _) => s.validate().map(|_| *s),
                    (None, Some(name)) => Scene::preset(&name),
                    (None, None) => Scene::preset(DEFAULT_PRESET),
                };
                let result = scene.and_then(|mut s| {
                    if let Some(seed) = seed {
                        s.seed = seed;
                    }
                    self.start(s)
                });
                match result {
                    Ok(()) => self.running = false,
                    Err(e) => out.push(core_error(&e, "; the previous run is kept")),
                }
            }
            ToWorker::Run | ToWorker::Pause => {
                self.running = matches!(msg, ToWorker::Run);
                self.frame_due = true;
            }
            ToWorker::Step { n } => {
                self.running = false;
                if let Err(e) = self.advance(n.clamp(1, MAX_STEPS_PER_FRAME)) {
                    out.push(step_error(&e));
                }
                self.frame_due = true;
            }
            ToWorker::Reset { seed } => match self.initial.clone() {
                Some(mut s) => {
                    if let Some(seed) = seed {
                        s.seed = seed;
                    }
                    if let Err(e) = self.start(s) {
                        out.push(core_error(&e, ""));
                    }
                }
                None => out.push(error(ErrorCode::NotInitialised, "reset before init")),
            },
            ToWorker::Set { key, value } => {
                if let Some(sim) = self.sim.as_mut() {
                    if Simulation::needs_restart(&key) {
                        out.push(error(
                            ErrorCode::RestartNeeded,
                            format!("{key} changes the configuration: reset to apply it"),
                        ));
                    } else {
                        match sim.set(&key, &value) {
                            Ok(()) => {
                                if let Some(s) = self.initial.as_mut() {
                                    if let Ok(next) = s.with_set(&key, &value) {
                                        *s = next;
                                    }
                                }
                                self.cohesion_changed |= key.starts_with("cohesion");
                                // New settings, new windows: the classifier starts again here.
                                self.regime = Some(SampledRegime::new(sim));
                            }
                            Err(e) => out.push(core_error(&e, "; kept the last good value")),
                        }
                    }
                }
                self.frame_due = true;
            }
            ToWorker::SetBudget { steps_per_frame } => {
                if steps_per_frame == 0 || steps_per_frame > MAX_STEPS_PER_FRAME {
                    out.push(error(
                        ErrorCode::Invalid,
                        format!("steps per frame must be in 1..={MAX_STEPS_PER_FRAME}"),
                    ));
                } else {
                    self.steps_per_frame = steps_per_frame;
                }
                self.frame_due = true;
            }
            ToWorker::FrameAck => self.in_flight = false,
            ToWorker::Snapshot => {
                if let Some(sim) = &self.sim {
                    out.push(Outgoing::Message(FromWorker::Snapshot {
                        t: sim.time(),
                        scene: Box::new(sim.state_scene()),
                    }));
                }
            }
            ToWorker::InjectPanic => self.panic_next = true,
            ToWorker::Rewind { step } => {
                if let Err(e) = self.rewind(step) {
                    out.push(error(ErrorCode::Invalid, e));
                }
                self.frame_due = true;
            }
            // The timed jobs need the clock and the sink: `Engine::handle` runs them.
            ToWorker::Bench { .. } | ToWorker::Cost { .. } | ToWorker::Sweep { .. } => return out,
        }
        if self.sim.is_none() && !matches!(out.last(), Some(Outgoing::Message(FromWorker::Error { .. }))) {
            out.push(error(ErrorCode::NotInitialised, "send Init first"));
            return out;
        }
        out.extend(self.pump());
        out
    }

    /// Back to the kept state of `step`, with the current settings; the frames after it go.
    fn rewind(&mut self, step: u64) -> Result<(), String> {
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        let kept = self.kept.find(step).ok_or_else(|| {
            format!("the state at step {step} is no longer kept (the last {} frames are)", self.kept.len())
        })?;
        sim.rewind(kept.t, step, &kept.pos, &kept.vel, &kept.omega).map_err(|e| e.to_string())?;
        self.kept.truncate_after(step);
        self.samples.clear();
        self.regime = Some(SampledRegime::new(sim));
        Ok(())
    }

    /// Steps a batch and emits a frame when one is due and none is in flight.
    fn pump(&mut self) -> Vec<Outgoing> {
        let mut out = Vec::new();
        if self.in_flight || self.sim.is_none() {
            return out;
        }
        if self.running {
            if let Err(e) = self.advance(self.steps_per_frame) {
                out.push(step_error(&e));
            }
            self.frame_due = true;
        }
        if self.frame_due {
            out.extend(self.frame());
        }
        out
    }

    /// Steps `n` times; a failed step pauses the run and keeps the last good state.
    fn advance(&mut self, n: u32) -> Result<(), stokesbed::Error> {
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        for _ in 0..n {
            if self.panic_next {
                self.panic_next = false;
                panic!("injected panic inside a step (test hook)");
            }
            if let Err(e) = sim.step() {
                self.running = false;
                return Err(e);
            }
            self.samples.push(sim.sample());
            if let Some(w) = self.regime.as_mut().and_then(|r| r.after_step(sim)) {
                self.closed.push(RegimeWindow::from(&w));
            }
        }
        Ok(())
    }

    fn frame(&mut self) -> Option<Outgoing> {
        let sim = self.sim.as_ref()?;
        let mut positions = Vec::with_capacity(2 * (sim.positions().len() + sim.fixed().len()));
        for p in sim.positions().iter().chain(sim.fixed()) {
            positions.push(p[0] as f32);
            positions.push(p[1] as f32);
        }
        let velocities: Vec<f32> = sim.velocities().iter().flat_map(|v| [v[0] as f32, v[1] as f32]).collect();
        if self.samples.is_empty() {
            self.samples.push(sim.sample());
        }
        let cohesive = (self.fresh || self.cohesion_changed).then(|| cohesive_indices(sim));
        self.seq += 1;
        self.in_flight = true;
        self.frame_due = false;
        let header = FrameHeader {
            seq: self.seq,
            t: sim.time(),
            step: sim.steps(),
            cell: sim.cell().l,
            n_mobile: sim.positions().len(),
            n_fixed: sim.fixed().len(),
            running: self.running,
            steps_per_second: self.rate.steps_per_second(),
            ms_per_step: self.rate.ms_per_step(),
            fresh: std::mem::take(&mut self.fresh),
            cohesive,
            params: Params::of(sim.scene(), self.steps_per_frame),
            samples: std::mem::take(&mut self.samples),
            regime: std::mem::take(&mut self.closed),
            solver: sim.solve_info(),
            far_field_used: sim.hydro_choice().map(|c| c.far_field),
            memory: crate::shared::memory::wasm_bytes(),
            spin: sim.scene().fidelity.rotation.then(|| sim.orientation().iter().map(|&a| a as f32).collect()),
        };
        self.cohesion_changed = false;
        let kept = Kept {
            t: sim.time(),
            pos: sim.positions().to_vec(),
            vel: sim.velocities().to_vec(),
            omega: sim.omega().to_vec(),
        };
        self.kept.push(sim.steps(), kept, 40 * sim.positions().len() + 64);
        Some(Outgoing::Frame(Box::new(header), positions, velocities))
    }
}
