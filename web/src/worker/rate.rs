//! Steps per second and wall time per step of a run, as the frames report them.

/// Window over which steps per second are counted.
pub const WINDOW_MS: f64 = 500.0;

/// Counts the steps done and the ms spent doing them, and turns them into steps per second (over
/// a [`WINDOW_MS`] window of wall time) and ms per step. Fed by its owner with the time of its
/// clock; it reads no clock itself.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RateMeter {
    /// Start of the current window (ms on the owner's clock).
    window_start: f64,
    /// Steps done in the window.
    steps: u64,
    /// ms spent in the calls that did those steps.
    busy_ms: f64,
    steps_per_second: f64,
    ms_per_step: f64,
}

impl RateMeter {
    /// Records one call that did `steps` steps in `busy_ms`, ending at `now`. While the run is
    /// paused the rate is 0 and the window restarts; while it runs, the rate is updated once the
    /// window is [`WINDOW_MS`] long. ms per step keeps the last measured value.
    pub fn record(&mut self, now: f64, steps: u64, busy_ms: f64, running: bool) {
        self.steps += steps;
        if steps > 0 {
            self.busy_ms += busy_ms;
        }
        if !running {
            self.steps_per_second = 0.0;
            self.close(now);
        } else if now - self.window_start >= WINDOW_MS {
            self.steps_per_second = self.steps as f64 * 1000.0 / (now - self.window_start);
            self.close(now);
        }
    }

    fn close(&mut self, now: f64) {
        if self.steps > 0 {
            self.ms_per_step = self.busy_ms / self.steps as f64;
        }
        self.window_start = now;
        self.steps = 0;
        self.busy_ms = 0.0;
    }

    /// Steps per second of wall time over the last full window; 0 while paused.
    pub fn steps_per_second(&self) -> f64 {
        self.steps_per_second
    }

    /// ms of wall time per step over the last window with steps.
    pub fn ms_per_step(&self) -> f64 {
        self.ms_per_step
    }
}
