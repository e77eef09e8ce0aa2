//! `stokesbed classify DIR`: the regime of a finished run from its saved outputs. `stokesbed run`
//! writes DIR/regime.json (the window length and every labelled window with its evidence); the
//! run's label is recomputed from it by the same rule as DIR/summary.json's "regime" (majority of
//! the second half's windows, docs/REGIMES.md), so both print the same.
use std::path::Path;
use stokesbed::stats::regime::{self, RegimeSummary, WindowLabel};

/// DIR/regime.json as `stokesbed run` writes it.
#[derive(serde::Deserialize)]
struct Record {
    window: f64,
    windows: Vec<WindowLabel>,
}

/// The run's windows and its summary.
pub fn load(dir: &Path) -> Result<(Vec<WindowLabel>, RegimeSummary), String> {
    let path = dir.join("regime.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{}: {e} (written by `stokesbed run … --out DIR`)", path.display()))?;
    let record: Record = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let summary = regime::summarize(&record.windows, record.window)
        .ok_or_else(|| format!("{}: no window recorded", path.display()))?;
    Ok((record.windows, summary))
}

/// Prints the run's {"label", "agreement", "evidence"} as JSON; with `windows`, first one line
/// per window: index, t_start, t_end, label.
pub fn classify(dir: &Path, windows: bool) -> Result<(), String> {
    let (all, summary) = load(dir)?;
    if windows {
        for w in &all {
            outln!("{} {} {} {}", w.index, w.t_start, w.t_end, w.label.name());
        }
    }
    outln!("{}", serde_json::to_string_pretty(&summary).expect("json"));
    Ok(())
}
