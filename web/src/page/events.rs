//! What reaches the page model and what it asks for: [`Event`]s from the worker and the user,
//! [`Effect`]s for the view and the shell to carry out.
use super::explore::SweepRequest;
use super::lesson::LessonEvent;
use super::Frame;
use crate::page::controls::Control;
use crate::page::ids::{Chart, Choice, Export};
use crate::shared::protocol::{FromWorker, ToWorker};

/// A change of the display options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DisplayChange {
    BySpeed(bool),
    Ghosts(bool),
    /// The whole cell drawn, not the view fitted to the bed.
    WholeCell(bool),
    Arrows(bool),
    Trails(bool),
    Chart(Chart, bool),
    ToggleLarge,
    /// The projector profile on or off (the `projector` toggle).
    ToggleProjector,
    /// The window was resized (or entered or left full screen).
    Resized,
}

/// Something that happened: from the worker or from the user.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A frame and its arrays.
    Frame(Box<Frame>),
    /// Any other message from the worker.
    Worker(FromWorker),
    /// A worker message that did not parse.
    WorkerGarbled(String),
    /// The worker's `error` event (a trap, a failed load).
    WorkerFailed(String),
    /// The worker is gone without being asked to stop (its lifeline, `crate::shell::lifeline`).
    WorkerLost,
    Play,
    Step,
    Reset,
    /// A slider moved to `position` (0–1000); `released` when the user let go.
    Slide {
        control: Control,
        position: f64,
        released: bool,
    },
    /// A value typed into a control's number entry.
    Typed {
        control: Control,
        text: String,
    },
    /// A value from elsewhere (the units panel's St).
    Value {
        control: Control,
        value: f64,
    },
    Choose {
        choice: Choice,
        value: String,
    },
    Preset(String),
    /// The answer to "restart the run?".
    Confirm(bool),
    YImages(bool),
    /// The "rotating spheres" checkbox (`fidelity.rotation`).
    Rotation(bool),
    /// "Choose": the cheapest studied setting within `target` by `measure`.
    Auto {
        measure: String,
        target: String,
    },
    MeasureCost,
    /// The benchmark box's button: its repeats box and scope select, as typed.
    Bench {
        repeats: String,
        scope: String,
    },
    Display(DisplayChange),
    /// A new probe height, as typed.
    Probe(String),
    Export(Export),
    Share,
    /// A scene file's text, or why it could not be read.
    Import(Result<String, String>),
    /// The browser is about to paint.
    AnimationFrame,
    /// Test hook: a raw message for the worker.
    Raw(String),
    /// "Explore around here" or "Fluidization curve": a sweep in background workers.
    Explore(SweepRequest),
    CancelSweep,
    /// A message from sweep worker `worker`.
    SweepWorker {
        worker: usize,
        message: FromWorker,
    },
    /// Sweep worker `worker` failed (its `error` event, or a message that did not parse).
    SweepWorkerFailed {
        worker: usize,
        message: String,
    },
    /// The pointer over the map at fractions of its plot area (x right, y down); None: it left.
    MapHover(Option<(f64, f64)>),
    MapClick {
        x: f64,
        y: f64,
    },
    /// Back to the preset family's shipped map.
    ShippedMap,
    /// A map.json file (its name and text, or why it could not be read).
    ImportMap {
        name: String,
        text: Result<String, String>,
    },
    /// An effect could not be carried out (a download, say): why.
    EffectFailed(String),
    Lesson(LessonEvent),
    /// The view select: "basics" or "full".
    Mode(String),
    /// The replay slider's position (0 the oldest kept frame, `SCRUB_TRAVEL` the newest).
    Scrub(f64),
    /// "Resume from here": fork the run from the frame the replay shows.
    ResumeHere,
    /// "Compare": the parameter (a `CompareKey` name) and run B's value, as typed.
    Compare {
        key: String,
        value: String,
    },
    StopCompare,
    /// A frame of run B, and its other messages.
    CompareFrame(Box<Frame>),
    CompareWorker(FromWorker),
    /// Run B's worker failed.
    CompareFailed(String),
    /// The clip recorder could not start or save: why.
    ClipFailed(String),
}

/// The event of a key pressed on the page (space plays or pauses, `s` steps, `r` resets); none
/// while typing in a field, with a modifier held, or for space on a button (which clicks it).
pub fn key_event(key: &str, target_tag: &str, modified: bool) -> Option<Event> {
    if modified || matches!(target_tag, "INPUT" | "SELECT" | "TEXTAREA") {
        return None;
    }
    match key {
        " " if target_tag != "BUTTON" => Some(Event::Play),
        "s" | "S" => Some(Event::Step),
        "r" | "R" => Some(Event::Reset),
        _ => None,
    }
}

/// A file to save.
#[derive(Clone, Debug, PartialEq)]
pub enum Download {
    Text {
        name: String,
        mime: &'static str,
        text: String,
    },
    /// The cell canvas as PNG.
    Cell {
        name: String,
    },
    /// The shown plots stacked into one PNG.
    Plots {
        name: String,
        charts: Vec<Chart>,
    },
    /// The printable summary: `html` with each `data-canvas="ID"` image filled from that canvas.
    Summary {
        name: String,
        html: String,
        canvases: Vec<String>,
    },
}

/// What the page must do after an event: redraw part of the view from the `Page`, or have the
/// shell act on the browser (post, start workers, the address bar, downloads).
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    View(ViewEffect),
    Shell(ShellEffect),
}

/// What the view redraws from the `Page` (shell/view.rs matches every one).
#[derive(Clone, Debug, PartialEq)]
pub enum ViewEffect {
    DrawCell,
    DrawCharts,
    ShowStatus,
    /// The regime badge (`#regime`): the latest window's label and evidence.
    ShowRegime,
    /// The map panel: the map, the operating point, the hovered cell, the sweep's progress, the
    /// fluidization curve.
    ShowMap,
    /// The play button, the applied parameters and the performance line, from the last frame.
    ShowRun,
    /// Every control from the page's scene and values; clears the controls' messages.
    ShowScene,
    /// Slider positions and number entries, except the one being typed in.
    ShowValues {
        except: Option<Control>,
    },
    /// A number entry while its slider moves.
    ShowNumber {
        control: Control,
        value: f64,
    },
    /// A message beside a control or panel (`slot`: a control's name, "auto", "probe", "import").
    Message {
        slot: &'static str,
        text: String,
    },
    AskRestart(String),
    CloseConfirm,
    ShowFidelity,
    ShowCosts,
    ShowBench,
    /// The lesson panel from `Page::lesson_text` (hidden without a lesson).
    ShowLesson,
    /// Which sliders and panels show (`Page::layout`) and the view select.
    ShowLayout,
    /// The replay slider, its caption and the resume button.
    ShowReplay,
    /// The clip button's label.
    ShowRecording,
    /// The compare panel, run B's cell and the caption over the cells.
    ShowCompare,
    ShowChart(Chart, bool),
    ResizeCharts(bool),
    /// The projector profile on or off: `<html data-profile="projector">`, the toggle's state,
    /// and the plot canvases at their large size while it is on.
    Profile(bool),
    /// Show the share link (the fragment; the view adds the page's address).
    ShowShareLink(String),
}

/// What the shell does in the browser (shell/effects.rs matches every one).
#[derive(Clone, Debug, PartialEq)]
pub enum ShellEffect {
    Post(ToWorker),
    PostRaw(String),
    /// Ask for an animation frame (answered by `Event::AnimationFrame`).
    RequestDraw,
    /// The first frame is on screen (the page records the time for benchmarks).
    FirstFrameDrawn,
    /// Start `n` sweep workers (each its own wasm instance), numbered from 0.
    StartSweepWorkers(usize),
    /// Terminate every sweep worker.
    StopSweepWorkers,
    PostSweep {
        worker: usize,
        message: ToWorker,
    },
    /// Start recording the cell into a clip to be saved as this name, or stop and save it.
    Record(Option<String>),
    /// Start a new main worker in place of one that was lost (messages wait until it is Ready).
    RestartWorker,
    /// Start and stop run B's worker, post to it.
    StartCompareWorker,
    StopCompareWorker,
    PostCompare(ToWorker),
    /// Replace the address bar's fragment.
    SetUrl(String),
    Download(Download),
}
