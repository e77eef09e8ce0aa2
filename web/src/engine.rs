//! The worker's state machine: owns one `Simulation`, answers `ToWorker` messages with
//! `Outgoing` frames and errors. Keeps at most one frame in flight.
use crate::protocol::{FrameHeader, FromWorker, ToWorker, MAX_STEPS_PER_FRAME, PROTOCOL_VERSION};
use stokesbed::{Sample, Scene, Simulation};

/// A message for the page; frames carry their positions beside the header.
#[derive(Clone, Debug, PartialEq)]
pub enum Outgoing {
    Message(FromWorker),
    Frame(FrameHeader, Vec<f32>),
}

/// Worker state between messages.
#[derive(Clone, Debug)]
pub struct Engine {
    sim: Option<Simulation>,
    initial: Option<Scene>,
    running: bool,
    in_flight: bool,
    frame_due: bool,
    steps_per_frame: u32,
    seq: u64,
    samples: Vec<Sample>,
    panic_next: bool,
    /// Steps per second of wall time, measured by the caller's clock.
    pub steps_per_second: f64,
}

impl Default for Engine {
    fn default() -> Self {
        Engine {
            sim: None,
            initial: None,
            running: false,
            in_flight: false,
            frame_due: false,
            steps_per_frame: 10,
            seq: 0,
            samples: Vec::new(),
            panic_next: false,
            steps_per_second: 0.0,
        }
    }
}

fn error(code: &str, message: impl Into<String>) -> Outgoing {
    Outgoing::Message(FromWorker::Error { code: code.into(), message: message.into() })
}

fn step_error(e: &stokesbed::Error) -> Outgoing {
    error(e.code(), format!("{e}; paused at the last good state"))
}

impl Engine {
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    pub fn running(&self) -> bool {
        self.running
    }

    /// Rebuilds an engine from a last good simulation after a crash, paused.
    pub fn recovered(sim: Simulation) -> Engine {
        Engine { initial: Some(sim.scene().clone()), sim: Some(sim), frame_due: true, ..Engine::default() }
    }

    /// Handles one raw message from the page.
    pub fn handle_text(&mut self, text: &str) -> Vec<Outgoing> {
        match ToWorker::parse(text) {
            Ok(msg) => self.handle(msg),
            Err(e) => vec![error("bad-message", e)],
        }
    }

    /// Handles one message; returns what to post, in order.
    pub fn handle(&mut self, msg: ToWorker) -> Vec<Outgoing> {
        let mut out = Vec::new();
        match msg {
            ToWorker::Init { version, preset, scene, seed } => {
                if version != PROTOCOL_VERSION {
                    out.push(error(
                        "version",
                        format!("page speaks protocol {version}, worker {PROTOCOL_VERSION}; reload the page"),
                    ));
                    return out;
                }
                let scene = match (scene, preset) {
                    (Some(s), _) => Ok(*s),
                    (None, Some(name)) => Scene::preset(&name),
                    (None, None) => Scene::preset("sedimentation"),
                };
                let result = scene.and_then(|mut s| {
                    if let Some(seed) = seed {
                        s.seed = seed;
                    }
                    Simulation::new(&s).map(|sim| (s, sim))
                });
                match result {
                    Ok((s, sim)) => {
                        self.initial = Some(s);
                        self.sim = Some(sim);
                        self.samples.clear();
                        self.running = false;
                        self.frame_due = true;
                    }
                    Err(e) => out.push(error(e.code(), e.to_string())),
                }
            }
            ToWorker::Run | ToWorker::Pause => {
                self.running = matches!(msg, ToWorker::Run);
                self.frame_due = true;
            }
            ToWorker::Step { n } => {
                self.running = false;
                if let Err(e) = self.advance(n.min(MAX_STEPS_PER_FRAME)) {
                    out.push(step_error(&e));
                }
                self.frame_due = true;
            }
            ToWorker::Reset { seed } => match self.initial.clone() {
                Some(mut s) => {
                    if let Some(seed) = seed {
                        s.seed = seed;
                    }
                    match Simulation::new(&s) {
                        Ok(sim) => {
                            self.initial = Some(s);
                            self.sim = Some(sim);
                            self.samples.clear();
                            self.frame_due = true;
                        }
                        Err(e) => out.push(error(e.code(), e.to_string())),
                    }
                }
                None => out.push(error("not-initialised", "reset before init")),
            },
            ToWorker::Set { st } => {
                if let (Some(st), Some(sim)) = (st, self.sim.as_mut()) {
                    if let Err(e) = sim.set_st(st) {
                        out.push(error(e.code(), e.to_string()));
                    }
                }
                self.frame_due = true;
            }
            ToWorker::SetBudget { steps_per_frame } => {
                if steps_per_frame == 0 || steps_per_frame > MAX_STEPS_PER_FRAME {
                    out.push(error("invalid", format!("steps_per_frame must be in 1..={MAX_STEPS_PER_FRAME}")));
                } else {
                    self.steps_per_frame = steps_per_frame;
                }
            }
            ToWorker::FrameAck => self.in_flight = false,
            ToWorker::InjectPanic => self.panic_next = true,
        }
        if self.sim.is_none() && !matches!(out.last(), Some(Outgoing::Message(FromWorker::Error { .. }))) {
            out.push(error("not-initialised", "send Init first"));
            return out;
        }
        out.extend(self.pump());
        out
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
            out.push(self.frame());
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
        }
        Ok(())
    }

    fn frame(&mut self) -> Outgoing {
        let sim = self.sim.as_ref().expect("frame needs a simulation");
        let mut positions = Vec::with_capacity(2 * (sim.positions().len() + sim.fixed().len()));
        for p in sim.positions().iter().chain(sim.fixed()) {
            positions.push(p[0] as f32);
            positions.push(p[1] as f32);
        }
        if self.samples.is_empty() {
            self.samples.push(sim.sample());
        }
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
            steps_per_second: self.steps_per_second,
            samples: std::mem::take(&mut self.samples),
        };
        Outgoing::Frame(header, positions)
    }
}
