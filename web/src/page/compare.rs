//! Compare: a second run (B) beside the main one (A), from the same configuration and seed with
//! one parameter different, in its own worker. The two advance in step (a frame of the run
//! ahead is acknowledged only once the other has caught up), the cells are drawn side by side
//! and the time series overlaid. Play, Step, Reset and every other change reach both; the
//! compared parameter only A. A share link holds the comparison.
use super::history::History;
use super::{Effect, Frame, Page};
use crate::page::controls::{self, Change, Control, Values};
use crate::page::ids::Choice;
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::shared::protocol::{FromWorker, ToWorker, PROTOCOL_VERSION};
use serde::{Deserialize, Serialize};
use stokesbed::Scene;

stokesbed::closed_names! {
    /// What differs between the two runs (the compare select's values).
    pub enum CompareKey("compare") {
        St = "st",
        U = "u",
        Width = "width",
        Fmax = "fmax",
        Tier = "tier",
        Stepper = "stepper",
    }
}

impl CompareKey {
    /// From the compare select's value; the error lists what can be compared, as labelled.
    pub fn from_select(value: &str) -> Result<CompareKey, String> {
        CompareKey::parse(value).map_err(|_| {
            let labels: Vec<&str> = CompareKey::ALL.map(CompareKey::label).to_vec();
            format!("cannot compare {value:?}: choose {}", labels.join(", "))
        })
    }

    pub fn label(self) -> &'static str {
        match self {
            CompareKey::St => "St",
            CompareKey::U => "u*",
            CompareKey::Width => "spout width",
            CompareKey::Fmax => "F_max",
            CompareKey::Tier => "hydrodynamics",
            CompareKey::Stepper => "stepper",
        }
    }

    fn control(self) -> Option<Control> {
        match self {
            CompareKey::St => Some(Control::St),
            CompareKey::U => Some(Control::U),
            CompareKey::Width => Some(Control::Width),
            CompareKey::Fmax => Some(Control::Fmax),
            CompareKey::Tier | CompareKey::Stepper => None,
        }
    }

    fn choice(self) -> Option<Choice> {
        match self {
            CompareKey::Tier => Some(Choice::Tier),
            CompareKey::Stepper => Some(Choice::Stepper),
            _ => None,
        }
    }

    /// `scene` with this parameter set to `value` (a number for the sliders, a name for the
    /// selects), checked as the control would check it.
    pub fn derive(self, scene: &Scene, value: &str) -> Result<Scene, String> {
        let change = match (self.control(), self.choice()) {
            (Some(c), _) => {
                let v: f64 =
                    value.trim().parse().map_err(|_| format!("{} must be a number, got {value:?}", self.label()))?;
                controls::apply(c, v, scene, &controls::values_of(scene, &Values::new(), 1))?
            }
            (None, Some(choice)) => controls::apply_choice(choice, value.trim(), scene)?,
            (None, None) => return Err(format!("cannot compare {}", self.label())),
        };
        match change {
            Change::Live { scene, .. } => Ok(scene),
            _ => Err(format!("{} cannot be compared", self.label())),
        }
    }
}

/// A comparison as a share link holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    pub key: CompareKey,
    pub value: String,
}

/// Run B and how far each run is.
#[derive(Clone, Debug)]
pub struct CompareRun {
    pub spec: CompareSpec,
    /// B's scene: A's with the compared parameter changed.
    pub scene: Scene,
    values: Values,
    pub frame: Option<Frame>,
    pub history: History,
    step_a: u64,
    step_b: u64,
    running_a: bool,
    running_b: bool,
    /// A frame left unacknowledged until the other run catches up.
    held_a: bool,
    held_b: bool,
    /// Whether each run's first frame since the (re)start came: frames in flight before it are
    /// of the old run and are acknowledged without counting.
    started_a: bool,
    started_b: bool,
    pub error: Option<String>,
}

impl Page {
    /// "Compare": restarts A from its configuration and starts B beside it.
    pub(super) fn on_compare(&mut self, key: &str, value: &str, out: &mut Vec<Effect>) {
        let spec = match CompareKey::from_select(key) {
            Ok(key) => CompareSpec { key, value: value.trim().to_string() },
            Err(e) => return self.notify(e, out),
        };
        if let Err(e) = spec.key.derive(&self.scene, &spec.value) {
            return self.notify(format!("compare: {e}"), out);
        }
        self.start_compare(spec, out);
        let scene = self.scene.clone();
        self.restart(scene, out);
        self.notify("comparing: both runs start again from the same configuration and seed", out);
    }

    /// Sets up run B for `spec` (started by the next `restart`).
    pub(super) fn start_compare(&mut self, spec: CompareSpec, out: &mut Vec<Effect>) {
        if self.compare.is_none() {
            out.push(Effect::Shell(ShellEffect::StartCompareWorker));
        }
        self.compare = Some(CompareRun {
            scene: self.scene.clone(),
            values: self.values.clone(),
            spec,
            frame: None,
            history: History::default(),
            step_a: 0,
            step_b: 0,
            running_a: self.running,
            running_b: self.running,
            held_a: false,
            held_b: false,
            started_a: false,
            started_b: false,
            error: None,
        });
        out.push(Effect::View(ViewEffect::ShowCompare));
    }

    /// Restarts B beside a restarted A (from `restart`); a configuration B cannot take ends it.
    pub(super) fn restart_compare(&mut self, out: &mut Vec<Effect>) {
        let Some(c) = &mut self.compare else { return };
        match c.spec.key.derive(&self.scene, &c.spec.value) {
            Ok(scene) => {
                c.values = controls::values_of(&scene, &self.values, self.steps_per_frame);
                c.scene = scene.clone();
                (c.step_a, c.step_b, c.held_a, c.held_b, c.frame, c.error) = (0, 0, false, false, None, None);
                (c.started_a, c.started_b) = (false, false);
                c.history = History::default();
                let init = ToWorker::Init {
                    version: PROTOCOL_VERSION,
                    preset: None,
                    scene: Some(Box::new(scene)),
                    seed: None,
                };
                out.push(Effect::Shell(ShellEffect::PostCompare(init)));
                out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::SetBudget {
                    steps_per_frame: self.steps_per_frame,
                })));
                if self.running {
                    out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::Run)));
                }
                out.push(Effect::View(ViewEffect::ShowCompare));
            }
            Err(e) => {
                self.stop_compare(out);
                self.notify(format!("compare ended: run B cannot take this configuration ({e})"), out);
            }
        }
    }

    pub(super) fn stop_compare(&mut self, out: &mut Vec<Effect>) {
        let Some(c) = self.compare.take() else { return };
        if c.held_a {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::FrameAck)));
        }
        out.extend([
            Effect::Shell(ShellEffect::StopCompareWorker),
            Effect::View(ViewEffect::ShowCompare),
            Effect::Shell(ShellEffect::SetUrl(self.address())),
        ]);
        self.charts_dirty = true;
        self.request_draw(out);
    }

    /// Whether A's frame at `step` may be acknowledged now (always without a comparison); holds
    /// it while B is behind and running, and releases B's frame once A has caught up.
    pub(super) fn ack_a(&mut self, frame: &Frame, out: &mut Vec<Effect>) -> bool {
        let Some(c) = &mut self.compare else { return true };
        c.started_a |= frame.header.fresh;
        if !c.started_a {
            return true;
        }
        let step = frame.header.step;
        (c.step_a, c.running_a) = (step, frame.header.running);
        if c.held_b && c.step_b <= step {
            c.held_b = false;
            out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::FrameAck)));
        }
        c.held_a = step > c.step_b && c.running_b;
        !c.held_a
    }

    pub(super) fn on_compare_frame(&mut self, frame: Frame, out: &mut Vec<Effect>) {
        let Some(c) = &mut self.compare else { return };
        c.started_b |= frame.header.fresh;
        if !c.started_b {
            return out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::FrameAck)));
        }
        let (step, running) = (frame.header.step, frame.header.running);
        let previous = c.frame.take().filter(|p| p.header.step != step).map(|p| p.positions);
        c.history.record(&frame.header, &frame.positions, &frame.velocities, previous);
        (c.step_b, c.running_b) = (step, running);
        c.frame = Some(frame);
        if c.held_a && c.step_a <= step {
            c.held_a = false;
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::FrameAck)));
        }
        c.held_b = step > c.step_a && c.running_a;
        if !c.held_b {
            out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::FrameAck)));
        }
        self.charts_dirty = true;
        self.request_draw(out);
    }

    pub(super) fn on_compare_worker(&mut self, msg: FromWorker, out: &mut Vec<Effect>) {
        match msg {
            FromWorker::Frame(header) => {
                let frame = Frame { header: *header, positions: Vec::new(), velocities: Vec::new() };
                self.on_compare_frame(frame, out)
            }
            FromWorker::Error { message, .. } => self.compare_failed(message, out),
            _ => {}
        }
    }

    /// B reported an error or died: A goes on unheld, the comparison says why.
    pub(super) fn compare_failed(&mut self, message: String, out: &mut Vec<Effect>) {
        let Some(c) = &mut self.compare else { return };
        c.error = Some(message.clone());
        c.running_b = false;
        if std::mem::take(&mut c.held_a) {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::FrameAck)));
        }
        out.push(Effect::View(ViewEffect::ShowCompare));
        self.notify(format!("run B: {message}"), out);
    }

    /// A message for both runs (play, pause, step, reset, steps per frame).
    pub(super) fn post_both(&mut self, msg: ToWorker, out: &mut Vec<Effect>) {
        if self.compare.is_some() {
            out.push(Effect::Shell(ShellEffect::PostCompare(msg.clone())));
        }
        out.push(Effect::Shell(ShellEffect::Post(msg)));
    }

    /// A live slider change of A made on B too, unless it is the compared parameter.
    pub(super) fn mirror_control(&mut self, control: Control, value: f64, out: &mut Vec<Effect>) {
        let Some(c) = &mut self.compare else { return };
        if c.spec.key.control() == Some(control) {
            return;
        }
        if let Ok(Change::Live { key, value: json, scene }) = controls::apply(control, value, &c.scene, &c.values) {
            c.scene = scene;
            c.values.insert(control, value);
            out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::Set { key, value: json })));
        }
    }

    /// A fidelity select's change of A made on B too, unless it is the compared parameter.
    pub(super) fn mirror_choice(&mut self, choice: Choice, value: &str, out: &mut Vec<Effect>) {
        let Some(c) = &mut self.compare else { return };
        if c.spec.key.choice() == Some(choice) {
            return;
        }
        if let Ok(Change::Live { key, value: json, scene }) = controls::apply_choice(choice, value, &c.scene) {
            c.scene = scene;
            out.push(Effect::Shell(ShellEffect::PostCompare(ToWorker::Set { key, value: json })));
        }
    }

    /// The caption over the two cells.
    pub fn compare_text(&self) -> Option<String> {
        let c = self.compare.as_ref()?;
        let a = describe(c.spec.key, &self.scene);
        let b = describe(c.spec.key, &c.scene);
        let t = |f: Option<&Frame>| f.map_or("–".to_string(), |f| format!("{:.2}", f.header.t));
        let mut text = format!(
            "A: {} = {a} (t = {}) · B: {} = {b} (t = {}) · same seed",
            c.spec.key.label(),
            t(self.frame.as_ref()),
            c.spec.key.label(),
            t(c.frame.as_ref())
        );
        if let Some(e) = &c.error {
            text += &format!(" · B stopped: {e}");
        }
        Some(text)
    }
}

/// The compared parameter's value in `scene`, as the control shows it.
fn describe(key: CompareKey, scene: &Scene) -> String {
    let values = controls::values_of(scene, &Values::new(), 1);
    match key {
        CompareKey::Tier => scene.fidelity.hydrodynamics.name().to_string(),
        CompareKey::Stepper => scene.fidelity.stepper.name().to_string(),
        k => k.control().and_then(|c| values.get(&c)).map_or("–".into(), |v| controls::fmt(*v)),
    }
}
