//! Every element of index.html the page reads or writes, named once; and the page's enumerated
//! boundaries (charts, exports, selects) as serde enums whose spelling is the one used in ids.

pub const CELL: &str = "cell";
pub const STATUS: &str = "status";
pub const REGIME: &str = "regime";
/// The map panel: the map's canvas, the hovered point's line, the sweep's controls and
/// progress, the fluidization curve's canvas.
pub const REGIME_MAP: &str = "regime-map";
pub const MAP_INFO: &str = "map-info";
pub const EXPLORE: &str = "explore";
pub const FLUIDIZE: &str = "fluidize";
pub const EXPLORE_CANCEL: &str = "explore-cancel";
pub const EXPLORE_SIZE: &str = "explore-size";
pub const EXPLORE_UNTIL: &str = "explore-until";
pub const EXPLORE_TIER: &str = "explore-tier";
pub const EXPLORE_WORKERS: &str = "explore-workers";
pub const MAP_SHIPPED: &str = "map-shipped";
pub const MAP_IMPORT: &str = "map-import";
pub const SWEEP_PROGRESS: &str = "sweep-progress";
pub const SWEEP_STATUS: &str = "sweep-status";
pub const FLUIDIZATION: &str = "fluidization";
pub const PARAMS: &str = "params";
pub const PERF: &str = "perf";
pub const PLAY: &str = "play";
pub const STEP: &str = "step";
pub const RESET: &str = "reset";
pub const CONFIRM: &str = "confirm";
pub const CONFIRM_TEXT: &str = "confirm-text";
pub const CONFIRM_YES: &str = "confirm-yes";
pub const CONFIRM_NO: &str = "confirm-no";
pub const PRESET: &str = "preset";
pub const SLIDERS: &str = "sliders";
pub const Y_IMAGES: &str = "y-images";
pub const ROTATION: &str = "rotation";
pub const FIDELITY_WARNING: &str = "fidelity-warning";
pub const FIDELITY_MEASURED: &str = "fidelity-measured";
pub const AUTO_MEASURE: &str = "auto-measure";
pub const AUTO_TARGET: &str = "auto-target";
pub const AUTO_CHOOSE: &str = "auto-choose";
pub const COST_RUN: &str = "cost-run";
pub const COST_OUT: &str = "cost-out";
pub const SHARE: &str = "share";
pub const SHARE_URL: &str = "share-url";
pub const IMPORT: &str = "import";
pub const BENCH_RUN: &str = "bench-run";
pub const BENCH_REPEATS: &str = "bench-repeats";
pub const BENCH_SCOPE: &str = "bench-scope";
pub const BENCH_OUT: &str = "bench-out";
pub const LARGE: &str = "large";
/// The projector profile's toggle, and the full-screen button.
pub const PROJECTOR: &str = "projector";
pub const FULLSCREEN: &str = "fullscreen";
pub const COLOUR: &str = "colour";
pub const GHOSTS: &str = "ghosts";
pub const WHOLE_CELL: &str = "whole-cell";
pub const ARROWS: &str = "arrows";
pub const TRAILS: &str = "trails";
pub const PROBE: &str = "probe";
pub const APPLY_ST: &str = "apply-st";
pub const UNITS_FLAG: &str = "units-flag";
/// Inputs of the units panel: radius (µm), ρ_p, ρ_f, μ, g, T.
pub const UNIT_INPUTS: [&str; 6] = ["unit-a", "unit-rhop", "unit-rhof", "unit-mu", "unit-g", "unit-temp"];
/// Outputs of the units panel: u_t, Re_p, St, Pe, t_p.
pub const UNIT_OUTPUTS: [&str; 5] = ["unit-ut", "unit-rep", "unit-st", "unit-pe", "unit-tp"];

pub const VIEW_MODE: &str = "view-mode";
pub const REPLAY: &str = "replay";
pub const CELL_B: &str = "cell-b";
pub const COMPARE_CAPTION: &str = "compare-caption";
pub const COMPARE_KEY: &str = "compare-key";
pub const COMPARE_VALUE: &str = "compare-value";
pub const COMPARE_START: &str = "compare-start";
pub const COMPARE_STOP: &str = "compare-stop";
pub const REPLAY_AT: &str = "replay-at";
pub const RESUME_HERE: &str = "resume-here";
pub const LESSON_MENU: &str = "lesson-menu";
pub const LESSON_PANEL: &str = "lesson-panel";
pub const LESSON_TITLE: &str = "lesson-title";
pub const LESSON_INTRO: &str = "lesson-intro";
pub const LESSON_STEP: &str = "lesson-step";
/// The step's text: what to look for.
pub const LESSON: &str = "lesson";
pub const LESSON_QUESTION: &str = "lesson-question";
pub const LESSON_SHOW_ANSWER: &str = "lesson-show-answer";
pub const LESSON_ANSWER: &str = "lesson-answer";
pub const LESSON_BACK: &str = "lesson-back";
pub const LESSON_NEXT: &str = "lesson-next";
pub const LESSON_EXIT: &str = "lesson-exit";
/// The panels the Basics view hides.
pub const FULL_ONLY: [&str; 9] = [
    "compare-panel",
    "cell-options",
    "plots-pick",
    "params",
    "perf",
    "map-panel",
    "fidelity",
    "bench-panel",
    "units-panel",
];

/// The message slot beside a control or a panel.
pub fn message(slot: &str) -> String {
    format!("msg-{slot}")
}
/// A slider's range input.
pub fn range(control: &str) -> String {
    format!("range-{control}")
}
/// A slider's row: label, range, number entry and message.
pub fn row(control: &str) -> String {
    format!("ctl-{control}")
}
/// A slider's typed number entry.
pub fn number(control: &str) -> String {
    format!("in-{control}")
}

stokesbed::closed_names! {
    /// A live plot: its checkbox `show-…`, its figure `fig-chart-…` and canvas `chart-…`.
    pub enum Chart("chart") {
        Com = "com",
        Ke = "ke",
        Spread = "spread",
        Profile = "profile",
        Hist = "hist",
        Probe = "probe",
    }
}

impl Chart {
    /// Shown when the page opens (index.html ticks these).
    pub const SHOWN_AT_START: [Chart; 4] = [Chart::Com, Chart::Ke, Chart::Spread, Chart::Profile];

    pub fn canvas(self) -> String {
        format!("chart-{}", self.name())
    }
    pub fn checkbox(self) -> String {
        format!("show-{}", self.name())
    }
    pub fn figure(self) -> String {
        format!("fig-chart-{}", self.name())
    }
}

stokesbed::closed_names! {
    /// What an export button saves: `export-…`.
    pub enum Export("export") {
        Scene = "scene",
        Csv = "csv",
        Cell = "cell",
        Plots = "plots",
        /// The map shown in the map panel, as map.json.
        Map = "map",
        /// A video clip of the cell (start, then stop and save).
        Clip = "clip",
        /// The printable one-page summary of the run.
        Summary = "summary",
    }
}

impl Export {
    pub fn button(self) -> String {
        format!("export-{}", self.name())
    }
}

stokesbed::closed_names! {
    /// The fidelity panel's selects; the id is the name.
    pub enum Choice("choice") {
        Tier = "tier",
        FarField = "far-field",
        Cutoff = "cutoff",
        Stepper = "stepper",
        Solver = "solver",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every id named here is in index.html (the page cannot drift from its markup): each
    /// `pub const …: &str` of this file, read from its source so that none is left out, and the
    /// ids the enumerations and unit lists make.
    #[test]
    fn every_id_is_in_index_html() {
        let html = include_str!("../../../index.html");
        let mut ids: Vec<String> = include_str!("ids.rs")
            .lines()
            .filter_map(|l| l.strip_prefix("pub const ")?.split_once(": &str = \"")?.1.strip_suffix("\";"))
            .map(String::from)
            .collect();
        assert!(ids.len() >= 70, "the constants were read ({})", ids.len());
        ids.extend(UNIT_INPUTS.iter().chain(&UNIT_OUTPUTS).map(|s| s.to_string()));
        ids.extend(Chart::ALL.iter().flat_map(|c| [c.canvas(), c.checkbox(), c.figure()]));
        ids.extend(Export::ALL.iter().map(|e| e.button()));
        ids.extend(Choice::ALL.iter().map(|c| c.name().to_string()));
        ids.extend(["probe", "auto", "import"].map(message));
        for id in ids {
            assert!(html.contains(&format!("id=\"{id}\"")), "index.html has no element with id {id}");
        }
    }
}
