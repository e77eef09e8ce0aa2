//! Replay: the last few thousand frames of a run, bounded in memory, by step number. The page
//! keeps the drawn frames (to scrub back) and the worker the exact states (to resume from the
//! frame shown); both size themselves by [`capacity`].
use std::collections::VecDeque;

/// Most frames kept.
pub const REPLAY_FRAMES: usize = 3000;
/// Most bytes the kept frames may take (each side: the page's and the worker's).
pub const REPLAY_BUDGET: usize = 32 << 20;

/// Frames kept at `bytes_per_frame`: the budget's worth, at least 1, at most [`REPLAY_FRAMES`].
pub fn capacity(bytes_per_frame: usize) -> usize {
    (REPLAY_BUDGET / bytes_per_frame.max(1)).clamp(1, REPLAY_FRAMES)
}

/// Frames by step, oldest first, the oldest dropped beyond the capacity of the newest's size.
#[derive(Clone, Debug)]
pub struct Replay<T> {
    frames: VecDeque<(u64, T)>,
}

impl<T> Default for Replay<T> {
    fn default() -> Self {
        Replay { frames: VecDeque::new() }
    }
}

impl<T> Replay<T> {
    /// Keeps `frame` of `step` (`bytes`: its size); a step at or before the newest replaces
    /// what followed it (a run resumed from there).
    pub fn push(&mut self, step: u64, frame: T, bytes: usize) {
        while self.frames.back().is_some_and(|(s, _)| *s >= step) {
            self.frames.pop_back();
        }
        self.frames.push_back((step, frame));
        let cap = capacity(bytes);
        while self.frames.len() > cap {
            self.frames.pop_front();
        }
    }

    /// Drops every frame after `step`.
    pub fn truncate_after(&mut self, step: u64) {
        while self.frames.back().is_some_and(|(s, _)| *s > step) {
            self.frames.pop_back();
        }
    }

    pub fn clear(&mut self) {
        self.frames.clear();
    }
    pub fn len(&self) -> usize {
        self.frames.len()
    }
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The frame of `step`.
    pub fn find(&self, step: u64) -> Option<&T> {
        let i = self.frames.binary_search_by_key(&step, |(s, _)| *s).ok()?;
        self.frames.get(i).map(|(_, f)| f)
    }

    /// The `i`-th kept frame (0 the oldest) and its step.
    pub fn get(&self, i: usize) -> Option<(u64, &T)> {
        self.frames.get(i).map(|(s, f)| (*s, f))
    }

    /// Index of the frame of `step`.
    pub fn index_of(&self, step: u64) -> Option<usize> {
        self.frames.binary_search_by_key(&step, |(s, _)| *s).ok()
    }
}
