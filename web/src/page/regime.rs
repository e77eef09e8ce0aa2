//! The run's regime as the worker classifies it (the core's labels, docs/REGIMES.md): the
//! windows so far, for the strip under h(t), and the badge's words.
use crate::shared::protocol::RegimeWindow;
use std::collections::VecDeque;
use stokesbed::stats::regime::{Regime, WINDOW};

/// Said after a run's first window when it settles, so a student does not read the fall from
/// the start as the regime of a bubbling or spouted bed.
pub const FIRST_WINDOW_FALLS: &str = "a run starts from rest at random places, so its bed falls first";

/// Windows kept for the strip: at 50 time units each, 400 cover 20 000 time units.
pub const REGIME_WINDOWS: usize = 400;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct RegimeLog {
    windows: VecDeque<RegimeWindow>,
}

impl RegimeLog {
    pub fn clear(&mut self) {
        self.windows.clear();
    }

    /// Appends the windows a frame closed; true if there were any.
    pub fn extend(&mut self, closed: &[RegimeWindow]) -> bool {
        for w in closed {
            if self.windows.len() == REGIME_WINDOWS {
                self.windows.pop_front();
            }
            self.windows.push_back(w.clone());
        }
        !closed.is_empty()
    }

    pub fn windows(&self) -> impl Iterator<Item = &RegimeWindow> {
        self.windows.iter()
    }

    pub fn latest(&self) -> Option<&RegimeWindow> {
        self.windows.back()
    }

    /// The badge: the latest window's label and evidence, and when it was (for a first window
    /// that settles, why); before the first window closes, when it will.
    pub fn badge(&self) -> String {
        match self.latest() {
            Some(w) => {
                // Windows are WINDOW long, so only the run's first starts before WINDOW / 2.
                let first_falls = w.t_start < 0.5 * WINDOW && w.label == Regime::Settling;
                let why = if first_falls { format!(": {FIRST_WINDOW_FALLS}") } else { String::new() };
                format!("{} (t {:.0}–{:.0}{why})", w.words, w.t_start, w.t_end)
            }
            None => format!("regime: the first label after {WINDOW:.0} time units"),
        }
    }

    /// The strip: (t_start, t_end, colour) per window.
    pub fn bands(&self) -> Vec<(f64, f64, [u8; 3])> {
        self.windows.iter().map(|w| (w.t_start, w.t_end, w.label.rgb())).collect()
    }
}
