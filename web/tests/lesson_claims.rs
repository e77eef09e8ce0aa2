//! Every lesson step's claims (its `expect`: the first regime window's label, the direction of
//! h(t) and E(t) over it) against the run the page shows, both ways a class meets the step:
//! opened by its link, and reached by Next after the step before has shown its first window.
//! The page and a real engine run back to back (common::Loop), natively only: the wide bed's
//! step alone is a minute of simulation. When a claim fails, the text (and its `expect`) or
//! the step's scene is wrong; when the physics changes, this is what catches the lessons.
#![cfg(not(target_arch = "wasm32"))]

use stokesbed::Sample;
use stokesbed::Scene;
use stokesbed_web::page::lesson::{self, Lesson, LessonEvent};
use stokesbed_web::page::Event;
use stokesbed_web::shared::protocol::{RegimeWindow, ToWorker};

mod common;
use common::{posts, Loop};

/// Frames to wait for the first window: a window is 50 time units, 500 steps at dt = 0.1 and
/// 2500 at the spouted bed's 0.02, 10 steps a frame; twice that for a margin.
const MAX_FRAMES: usize = 600;

/// Runs until the first regime window that starts at or after `since` closes: that window and
/// the samples it spans.
fn first_window(l: &mut Loop, since: f64) -> Result<(RegimeWindow, Vec<Sample>), String> {
    let mut samples: Vec<Sample> = Vec::new();
    let mut seen = None;
    for _ in 0..MAX_FRAMES {
        l.deliver(1);
        let Some(frame) = &l.page.frame else { continue };
        if seen == Some(frame.header.seq) {
            continue;
        }
        seen = Some(frame.header.seq);
        if let Some(e) = &l.page.error {
            return Err(format!("the run stopped: {e:?}"));
        }
        samples.extend(frame.header.samples.iter().filter(|s| s.t >= since - 1e-9).cloned());
        if let Some(w) = frame.header.regime.iter().find(|w| w.t_start >= since - 1e-9) {
            let span = samples.iter().filter(|s| s.t >= w.t_start - 1e-9 && s.t <= w.t_end + 1e-9).cloned();
            return Ok((w.clone(), span.collect()));
        }
    }
    Err(format!("no regime window closed within {MAX_FRAMES} frames of t = {since}"))
}

/// The scene a page's effects start the worker on, if they restart it.
fn init_scene(effects: &[stokesbed_web::page::Effect]) -> Option<Scene> {
    posts(effects).into_iter().rev().find_map(|m| match m {
        ToWorker::Init { scene: Some(s), .. } => Some((**s).clone()),
        _ => None,
    })
}

/// Checks step `k` of `lesson` on the first window from `since`; the result names the step.
fn check(l: &mut Loop, lesson: &Lesson, k: usize, since: f64, how: &str) -> Result<(), String> {
    let at = |why: String| format!("{} step {} ({how}): {why}", lesson.name, k + 1);
    let (w, samples) = first_window(l, since).map_err(at)?;
    let verdict = lesson.steps[k].expect.check(w.label, &samples);
    let (h, e) = lesson::measure(&samples);
    eprintln!(
        "{} step {} {how}: [{:.0}, {:.0}] {}, h {h}, E {e}: {}",
        lesson.name,
        k + 1,
        w.t_start,
        w.t_end,
        w.label,
        verdict.as_ref().err().map_or("ok", |e| e.as_str())
    );
    verdict.map_err(|e| at(format!("{e} [{}]", w.words)))
}

/// Walks `name` both ways and fails listing every claim that did not hold.
fn walk(name: &str) {
    let lesson = Lesson::find(name).unwrap();
    let mut failed = Vec::new();
    // By Next: step 1 by its link, then each step after the one before has shown its window.
    let mut chain = Loop::open(&lesson::fragment(name, 0));
    failed.extend(check(&mut chain, &lesson, 0, 0.0, "by its link").err());
    for k in 1..lesson.steps.len() {
        let since = chain.t();
        let effects = chain.send(Event::Lesson(LessonEvent::Next));
        match init_scene(&effects) {
            // A step that restarts starts on its own scene whichever way it opens: checked once,
            // by its link, below, after this checks that the scenes are the same.
            Some(scene) => {
                assert_eq!(Some(scene), lesson.scene_at(k).ok(), "{name} step {}: Next and its link differ", k + 1);
                chain = Loop::open(&lesson::fragment(name, k));
                failed.extend(check(&mut chain, &lesson, k, 0.0, "by its link and by Next").err());
            }
            None => {
                failed.extend(check(&mut chain, &lesson, k, since, "by Next").err());
                let mut link = Loop::open(&lesson::fragment(name, k));
                failed.extend(check(&mut link, &lesson, k, 0.0, "by its link").err());
            }
        }
    }
    assert!(failed.is_empty(), "lesson claims that do not hold:\n{}", failed.join("\n"));
}

#[test]
fn the_sedimentation_lesson_shows_what_it_says() {
    walk("sedimentation");
}

#[test]
fn the_onset_lesson_shows_what_it_says() {
    walk("fluidization-onset");
}

#[test]
fn the_bubbling_and_slugging_lesson_shows_what_it_says() {
    walk("bubbling-slugging");
}

#[test]
fn the_spouted_bed_lesson_shows_what_it_says() {
    walk("spouted-bed");
}

#[test]
fn the_cohesion_lesson_shows_what_it_says() {
    walk("cohesion");
}
