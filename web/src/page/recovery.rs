//! A lost worker (the browser ended it, it crashed past its own recovery, a fault test killed
//! it): the page starts a new one from the last good state it holds, the run as the address bar's
//! link would reopen it (`Page::last_good_state`: every applied setting, the mobile spheres and
//! clock of the last snapshot), and says so. The series goes on from that time; a worker that is
//! lost again before it makes a step counts towards [`MAX_RECOVERIES`], then the page gives up.
use super::{Effect, Frame, Page};
use crate::page::controls::fmt;
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::shared::protocol::ToWorker;

/// New workers started in a row without one of them making a step; then the page stops trying.
pub const MAX_RECOVERIES: u32 = 3;

/// What the page did about lost workers.
#[derive(Clone, Debug, Default)]
pub(super) struct Recovery {
    /// Replacements started since a worker last made a step.
    in_a_row: u32,
    /// Workers lost in this page's life.
    pub lost: u32,
    /// The time the new worker resumes from, until its first frame arrives.
    resuming: Option<f64>,
    /// The current worker started from a recovered state (so Reset must send the run's start).
    resumed: bool,
}

impl Recovery {
    /// Whether the worker runs a recovered state; Reset clears it.
    pub fn take_resumed(&mut self) -> bool {
        std::mem::take(&mut self.resumed)
    }
}

impl Page {
    /// The main worker is gone: start another from the last good state, or give up.
    pub(super) fn on_worker_lost(&mut self, out: &mut Vec<Effect>) {
        self.recovery.lost += 1;
        if self.recovery.in_a_row >= MAX_RECOVERIES {
            self.error = Some(format!(
                "the worker stopped {} times in a row before it could make a step; reload the page \
                 (the address bar holds the run at t = {})",
                self.recovery.in_a_row + 1,
                fmt(self.last_good_state().time)
            ));
            return out.push(Effect::View(ViewEffect::ShowStatus));
        }
        self.recovery.in_a_row += 1;
        let state = self.last_good_state();
        let t = state.time;
        // Questions the lost worker will never answer.
        self.generation += 1;
        self.snapshots.clear();
        if self.compare.is_some() {
            self.stop_compare(out);
        }
        out.push(Effect::Shell(ShellEffect::RestartWorker));
        out.push(Effect::Shell(ShellEffect::Post(Page::init_of(state))));
        out.push(Effect::Shell(ShellEffect::Post(ToWorker::SetBudget { steps_per_frame: self.steps_per_frame })));
        if self.running {
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::Run)));
        }
        self.recovery.resuming = Some(t);
        self.recovery.resumed = true;
        self.stop_scrubbing(out);
        self.history.truncate_after(t);
        self.charts_dirty = true;
        // Measurements the lost worker was making end with it; the boxes say so.
        let mut lost = Vec::new();
        if std::mem::take(&mut self.bench_running) {
            self.bench = Some("the worker stopped during the benchmark; run it again".into());
            out.push(Effect::View(ViewEffect::ShowBench));
            lost.push("the benchmark");
        }
        if self.costs_done == Some(false) {
            (self.costs_done, self.costs) = (None, Vec::new());
            out.push(Effect::View(ViewEffect::ShowCosts));
            lost.push("the cost measurement");
        }
        let lost = if lost.is_empty() { String::new() } else { format!(" ({} stopped with it)", lost.join(" and ")) };
        self.notify(
            format!(
                "the worker stopped unexpectedly; a new worker resumed the run from its last good state, t = {}{lost}",
                fmt(t)
            ),
            out,
        );
    }

    /// The new worker's first frame continues the series (it is fresh only to the worker); its
    /// first step means the recovery worked.
    pub(super) fn continue_after_recovery(&mut self, frame: &mut Frame, out: &mut Vec<Effect>) {
        if self.recovery.resuming.is_some() && frame.header.fresh {
            self.recovery.resuming = None;
            frame.header.fresh = false;
            // The series skips the repeated sample at t itself (`History::record`); steps count
            // from 0 in the new worker, so the kept frames of the old one cannot be resumed.
            self.replay.clear();
            self.regimes.clear();
            out.push(Effect::View(ViewEffect::ShowReplay));
            out.push(Effect::View(ViewEffect::ShowRegime));
        } else if !frame.header.fresh && self.recovery.resuming.is_none() {
            self.recovery.in_a_row = 0;
        }
    }

    /// Workers lost in this page's life (each one replaced or given up on).
    pub fn workers_lost(&self) -> u32 {
        self.recovery.lost
    }
}
