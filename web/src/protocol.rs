//! Worker protocol (DESIGN.md): small JSON headers; positions travel as a transferred
//! Float32Array beside the header.
use serde::{Deserialize, Serialize};
use stokesbed::{Sample, Scene};

/// Bumped whenever a message changes shape; share links carry it too.
pub const PROTOCOL_VERSION: u32 = 1;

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
    /// Parameters that apply mid-run.
    Set {
        #[serde(default)]
        st: Option<f64>,
    },
    /// Steps per frame while running.
    SetBudget {
        steps_per_frame: u32,
    },
    /// The page has taken the last frame; the worker may send the next.
    FrameAck,
    /// Test hook: the next step panics, to show that a panic reaches the page and is survived.
    InjectPanic,
}

/// Worker → page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type")]
pub enum FromWorker {
    Ready { version: u32 },
    Frame(FrameHeader),
    Error { code: String, message: String },
}

/// Header of a frame; `positions` (x, z of the mobile spheres, then the fixed ones) follow as a
/// Float32Array.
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
    /// One sample per step since the previous frame.
    pub samples: Vec<Sample>,
}

/// Max steps per frame a page may ask for.
pub const MAX_STEPS_PER_FRAME: u32 = 1000;

impl ToWorker {
    /// Parses a message from the page; the error says what was wrong.
    pub fn parse(text: &str) -> Result<ToWorker, String> {
        serde_json::from_str(text).map_err(|e| format!("malformed message: {e}"))
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("messages serialise")
    }
}

impl FromWorker {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("messages serialise")
    }

    pub fn parse(text: &str) -> Result<FromWorker, String> {
        serde_json::from_str(text).map_err(|e| format!("malformed worker message: {e}"))
    }
}
