//! Replay in the page: the last few thousand frames kept (`crate::shared::replay`), a time slider that
//! scrubs back through them (the run pauses), and "Resume from here", which forks the run from
//! the frame shown with the current settings (the worker keeps the exact states).
use super::{Effect, Frame, Page};
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::shared::protocol::ToWorker;

/// Positions of the replay slider (0 the oldest kept frame, this the newest).
pub const SCRUB_TRAVEL: f64 = 1000.0;

impl Page {
    /// Keeps a frame for replay.
    pub(super) fn keep_frame(&mut self, frame: &Frame) {
        if frame.header.fresh {
            self.replay.clear();
            self.scrub = None;
        }
        let bytes = 4 * (frame.positions.len() + frame.velocities.len()) + 256;
        self.replay.push(frame.header.step, frame.clone(), bytes);
    }

    /// The replay slider moved to `position` (0 … [`SCRUB_TRAVEL`]): shows that kept frame and
    /// pauses the run; the newest frame while not scrubbing leaves the run alone.
    pub(super) fn on_scrub(&mut self, position: f64, out: &mut Vec<Effect>) {
        let n = self.replay.len();
        if n == 0 || !position.is_finite() {
            return;
        }
        let i = ((position / SCRUB_TRAVEL).clamp(0.0, 1.0) * (n - 1) as f64).round() as usize;
        let Some((step, _)) = self.replay.get(i) else { return };
        if i + 1 == n && self.scrub.is_none() {
            return;
        }
        if self.running {
            self.post_both(ToWorker::Pause, out);
        }
        self.scrub = Some(step);
        out.push(Effect::View(ViewEffect::ShowReplay));
        out.push(Effect::View(ViewEffect::ShowStatus));
        self.request_draw(out);
    }

    /// Forks the run from the frame shown: the worker goes back to its exact state, the page's
    /// series and frames after it go, the run plays.
    pub(super) fn on_resume_here(&mut self, out: &mut Vec<Effect>) {
        if self.compare.is_some() {
            return self.notify("stop the comparison to resume from an earlier frame", out);
        }
        let Some(step) = self.scrub.take() else {
            return self.notify("scrub back with the replay slider first", out);
        };
        let t = self.replay.find(step).map_or(0.0, |f| f.header.t);
        out.push(Effect::Shell(ShellEffect::Post(ToWorker::Rewind { step })));
        out.push(Effect::Shell(ShellEffect::Post(ToWorker::Run)));
        self.replay.truncate_after(step);
        self.history.truncate_after(t);
        self.regimes.clear();
        out.extend([Effect::View(ViewEffect::ShowReplay), Effect::View(ViewEffect::ShowRegime)]);
        self.charts_dirty = true;
        self.notify(
            format!("resumed from t = {}: the run forks here with the current settings", crate::page::controls::fmt(t)),
            out,
        );
    }

    /// Back to the live end of the run (Play while scrubbing).
    pub(super) fn stop_scrubbing(&mut self, out: &mut Vec<Effect>) {
        if self.scrub.take().is_some() {
            out.push(Effect::View(ViewEffect::ShowReplay));
            self.request_draw(out);
        }
    }

    /// The frame the cell shows: the one scrubbed to, or the newest.
    pub fn shown_frame(&self) -> Option<&Frame> {
        self.scrub.and_then(|s| self.replay.find(s)).or(self.frame.as_ref())
    }

    /// How much of frame `f`'s cell the view draws (radii from the floor): fitted to the bed
    /// (`cell_fit::BedView`), or the whole cell with the ghost images (they show the cells around
    /// it), while comparing (both cells alike) or when asked for.
    pub fn shown_height(&self, f: &Frame) -> f64 {
        let l3 = f.header.cell[2];
        let d = &self.display;
        if d.whole_cell || d.ghosts || self.compare.is_some() {
            l3
        } else {
            self.bed_view.height(l3, crate::page::cell_fit::z_top(&f.positions))
        }
    }

    /// Whether the cell shows a kept frame rather than the newest.
    pub fn scrubbing(&self) -> bool {
        self.scrub.is_some()
    }

    /// The replay slider's position and its caption.
    pub fn replay_text(&self) -> (f64, String) {
        let n = self.replay.len();
        match self.scrub.and_then(|s| self.replay.index_of(s).map(|i| (i, s))) {
            Some((i, step)) => {
                let t = self.replay.find(step).map_or(0.0, |f| f.header.t);
                let position = if n > 1 { SCRUB_TRAVEL * i as f64 / (n - 1) as f64 } else { SCRUB_TRAVEL };
                (position, format!("replay: t = {t:.2}, frame {} of {n} kept", i + 1))
            }
            None => (SCRUB_TRAVEL, format!("live · {n} frames kept")),
        }
    }
}
