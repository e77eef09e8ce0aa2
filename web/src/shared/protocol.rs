//! Worker protocol (docs/ARCHITECTURE.md §Data flow per frame): small JSON headers; positions and velocities travel as
//! transferred Float32Arrays beside the header.
use serde::{Deserialize, Serialize};
use stokesbed::hydro::resistance::SolveInfo;
use stokesbed::scene::{CohesionSpec, FarField, Gas, Hydrodynamics, Solver, Stepper};
use stokesbed::stats::regime::{Regime, WindowLabel};
use stokesbed::{Sample, Scene};

/// Bumped whenever a message changes shape (3: far field and cutoff in `Params`, `Cost`; 4: the
/// regime windows in frames, `Sweep`; 5: the solver in `Params` and its report in frames; 6:
/// `Rewind`, the bench's scope; 7: the worker's memory in frames; 8: the far field run in frames;
/// 9: a sweep point's label a regime or null, no longer the string "unclassified"; 10: the
/// spheres' orientation in frames when they rotate).
pub const PROTOCOL_VERSION: u32 = 10;
/// The preset a page without a share link opens, and an `Init` naming no scene or preset.
pub const DEFAULT_PRESET: &str = "sedimentation";

/// Page → worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum ToWorker {
    /// Start a run from a preset name or a full scene (the scene wins when both are given).
    Init {
        version: u32,
        #[serde(default)]
        preset: Option<String>,
        #[serde(default)]
        scene: Option<Box<Scene>>,
        #[serde(default)]
        seed: Option<u64>,
    },
    Run,
    Pause,
    /// Advance `n` steps and send one frame.
    Step {
        n: u32,
    },
    /// Restart the current scene, optionally with a new seed.
    Reset {
        #[serde(default)]
        seed: Option<u64>,
    },
    /// One scene parameter mid-run: a dotted key (`st`, `gas`, `cohesion`, `fidelity.stepper`, …)
    /// and its value as JSON (`Simulation::set`). Keys that need a new configuration are refused.
    Set {
        key: String,
        value: String,
    },
    /// Steps per frame while running.
    SetBudget {
        steps_per_frame: u32,
    },
    /// The page has taken the last frame; the worker may send the next.
    FrameAck,
    /// Ask for the current state as a resumable scene (answered by `Snapshot`).
    Snapshot,
    /// Resume from the state of an earlier frame (step `step`, one the worker still keeps, see
    /// `replay`) with the current settings; the run forks there.
    Rewind {
        step: u64,
    },
    /// Test hook: the next step panics, to show that a panic reaches the page and is survived.
    InjectPanic,
    /// Time in this worker what `scope` names, `repeats` evaluations per size for the stages;
    /// answered by `Bench`. The run pauses while it works.
    Bench {
        repeats: u32,
        #[serde(default)]
        scope: BenchScope,
    },
    /// Time `steps` steps of every studied fidelity setting in this worker (`stokesbed::study::cost`);
    /// answered by `Cost` messages, one per finished setting. The run pauses while it works.
    Cost {
        steps: u32,
    },
    /// Run one sweep point without frames (`stokesbed::sweep::point`): `scene` from its start time
    /// to `until`; answered by a `SweepProgress` every tenth of the run and one `SweepPoint`. The
    /// page's sweep workers get only these; the main run would pause while one works.
    Sweep {
        id: u32,
        scene: Box<Scene>,
        until: f64,
    },
}

stokesbed::closed_names! {
    /// What the benchmark box times (its select's option values are the names).
    #[derive(Default)]
    pub enum BenchScope("bench scope") {
        /// The hydrodynamic stages of one evaluation, N = 25 … 400 (`stokesbed::bench`).
        Stages = "stages",
        /// The stages, then whole steps of the large beds (`stokesbed::bench::large::page_table`).
        #[default]
        Large = "large",
        /// Only the cost-against-N curves (`stokesbed::bench::large::curve_table`): about a minute.
        Curves = "curves",
    }
}

/// Worker → page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type")]
pub enum FromWorker {
    Ready {
        version: u32,
    },
    Frame(Box<FrameHeader>),
    /// The current state as a scene whose mobile spheres start where they are now.
    Snapshot {
        t: f64,
        scene: Box<Scene>,
    },
    Error {
        code: ErrorCode,
        message: String,
    },
    /// The benchmark table, one line per size (the CLI's `stokesbed bench` columns).
    Bench {
        text: String,
    },
    /// Costs measured so far by `ToWorker::Cost`, in study order; `done` on the last.
    Cost {
        rows: Vec<stokesbed::study::Cost>,
        done: bool,
    },
    /// How far the sweep point `id` has run (0–1).
    SweepProgress {
        id: u32,
        fraction: f64,
    },
    /// The sweep point `id` finished: what it contributes to a map, or why it failed (`error`:
    /// an invalid scene, a blow-up, a matrix that is not positive definite); `seconds` of wall time.
    SweepPoint {
        id: u32,
        #[serde(default)]
        result: Option<stokesbed::sweep::RunResult>,
        #[serde(default)]
        error: Option<String>,
        seconds: f64,
    },
}

stokesbed::closed_names! {
    /// What went wrong, as the page matches it; serialised as kebab-case strings (since protocol 3)
    /// (`"bad-message"`, `"restart-needed"`, …). The core's [`stokesbed::Error`] variants map onto it.
    pub enum ErrorCode("error code") {
        /// The message was not JSON of a `ToWorker` (or not a string).
        BadMessage = "bad-message",
        /// A value out of range or malformed (the core's `Error::Invalid`, or the steps-per-frame budget).
        Invalid = "invalid",
        /// A state became non-finite or exploded (the core's `Error::BlowUp`); paused at the last good state.
        BlowUp = "blow-up",
        /// A resistance matrix is not positive definite (the core's `Error::NotPositiveDefinite`).
        NotPositiveDefinite = "not-positive-definite",
        /// The iterative solve did not converge (the core's `Error::NotConverged`).
        NotConverged = "not-converged",
        /// The key changes the configuration: the page asks and restarts.
        RestartNeeded = "restart-needed",
        /// A message that needs a run before `Init`.
        NotInitialised = "not-initialised",
        /// The page and the worker speak different protocol versions.
        Version = "version",
        /// The worker panicked (posted by its panic hook).
        Panic = "panic",
        /// The worker rebuilt itself after a panic, paused at the last good state.
        Recovered = "recovered",
    }
}

impl From<&stokesbed::Error> for ErrorCode {
    fn from(e: &stokesbed::Error) -> ErrorCode {
        match e {
            stokesbed::Error::Invalid { .. } => ErrorCode::Invalid,
            stokesbed::Error::BlowUp { .. } => ErrorCode::BlowUp,
            stokesbed::Error::NotPositiveDefinite { .. } => ErrorCode::NotPositiveDefinite,
            stokesbed::Error::NotConverged { .. } => ErrorCode::NotConverged,
        }
    }
}

impl FromWorker {
    /// An error message with its code.
    pub fn error(code: ErrorCode, message: impl Into<String>) -> FromWorker {
        FromWorker::Error { code, message: message.into() }
    }
}

/// The parameters the worker is running with, echoed in every frame so the page shows what was
/// applied, not what was asked for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub name: String,
    pub st: f64,
    pub dt: f64,
    pub gas: Gas,
    pub cohesion: Option<CohesionSpec>,
    pub hydrodynamics: Hydrodynamics,
    pub stepper: Stepper,
    pub far_field: FarField,
    pub lubrication_cutoff: f64,
    pub solver: Solver,
    pub seed: u64,
    pub steps_per_frame: u32,
}

impl Params {
    pub fn of(scene: &Scene, steps_per_frame: u32) -> Params {
        Params {
            name: scene.name.clone(),
            st: scene.st,
            dt: scene.dt,
            gas: scene.gas,
            cohesion: scene.cohesion.clone(),
            hydrodynamics: scene.fidelity.hydrodynamics,
            stepper: scene.fidelity.stepper,
            far_field: scene.fidelity.far_field,
            lubrication_cutoff: scene.fidelity.lubrication_cutoff,
            solver: scene.fidelity.solver,
            seed: scene.seed,
            steps_per_frame,
        }
    }
}

/// Header of a frame; `positions` (x, z of the mobile spheres, then the fixed ones) and
/// `velocities` (ux, uz of the mobile spheres) follow as Float32Arrays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameHeader {
    pub seq: u64,
    pub t: f64,
    pub step: u64,
    pub cell: [f64; 3],
    pub n_mobile: usize,
    pub n_fixed: usize,
    pub running: bool,
    pub steps_per_second: f64,
    /// Wall time per step in the worker (its own clock), averaged over the last window.
    pub ms_per_step: f64,
    /// First frame of a new configuration (init, reset, recovery): the page clears its history.
    pub fresh: bool,
    /// Indices of the cohesive mobile spheres; sent on fresh frames and when cohesion changes.
    #[serde(default)]
    pub cohesive: Option<Vec<u32>>,
    pub params: Params,
    /// One sample per step since the previous frame.
    pub samples: Vec<Sample>,
    /// Regime windows closed since the previous frame (usually none, at most a few).
    #[serde(default)]
    pub regime: Vec<RegimeWindow>,
    /// Which solver gave the last step's terminal velocities, and its iterations.
    #[serde(default)]
    pub solver: Option<SolveInfo>,
    /// The far field the run uses (`FarField::label`), which the `auto` solver may have chosen by
    /// the bed's size in place of the scene's (`HydroConfig::for_size`); none when free-draining.
    #[serde(default)]
    pub far_field_used: Option<String>,
    /// The worker's wasm linear memory in bytes (`crate::shared::memory`; none natively).
    #[serde(default)]
    pub memory: Option<u64>,
    /// With `fidelity.rotation`, each mobile sphere's orientation θ about +y
    /// (`Simulation::orientation`): the cell view's spin marks.
    #[serde(default)]
    pub spin: Option<Vec<f32>>,
}

/// One classified window of the run: the core's `WindowLabel`, its evidence in words.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegimeWindow {
    pub t_start: f64,
    pub t_end: f64,
    pub label: Regime,
    /// `WindowLabel::sentence`: the label and the numbers that decided it.
    pub words: String,
}

impl From<&WindowLabel> for RegimeWindow {
    fn from(w: &WindowLabel) -> Self {
        RegimeWindow { t_start: w.t_start, t_end: w.t_end, label: w.label, words: w.sentence() }
    }
}

/// Max steps per frame a page may ask for.
pub const MAX_STEPS_PER_FRAME: u32 = 1000;

impl ToWorker {
    /// Parses a message from the page; the error says what was wrong.
    pub fn parse(text: &str) -> Result<ToWorker, String> {
        serde_json::from_str(text).map_err(|e| format!("malformed message: {e}"))
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

impl FromWorker {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    pub fn parse(text: &str) -> Result<FromWorker, String> {
        serde_json::from_str(text).map_err(|e| format!("malformed worker message: {e}"))
    }
}
