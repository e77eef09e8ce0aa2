//! What the page-model tests share: a hand-moved clock and a page wired back to back with a
//! real engine, as the worker link would wire them.
#![allow(dead_code)]

use std::cell::Cell;
use std::collections::VecDeque;
use stokesbed::Scene;
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::{Effect, Event, Frame, Page};
use stokesbed_web::shared::protocol::ToWorker;
use stokesbed_web::worker::engine::{Engine, Outgoing};

thread_local! {
    static NOW: Cell<f64> = const { Cell::new(0.0) };
}

/// The test's clock: moved on by hand.
pub fn now() -> f64 {
    NOW.with(|t| t.get())
}
pub fn advance_clock(ms: f64) {
    NOW.with(|t| t.set(t.get() + ms));
}

pub fn posts(effects: &[Effect]) -> Vec<&ToWorker> {
    effects.iter().filter_map(|e| if let Effect::Shell(ShellEffect::Post(m)) = e { Some(m) } else { None }).collect()
}

pub fn url(effects: &[Effect]) -> Option<&String> {
    effects.iter().rev().find_map(|e| if let Effect::Shell(ShellEffect::SetUrl(f)) = e { Some(f) } else { None })
}

/// A page and an engine wired back to back, as the worker link would wire them. What the engine
/// posts waits in `inbox` until the loop delivers it: a running engine answers every
/// acknowledgement with a new frame, so a delivery stops after a few frames.
pub struct Loop {
    pub page: Page,
    pub engine: Engine,
    pub inbox: VecDeque<Outgoing>,
    /// Every effect the page asked for, in order.
    pub effects: Vec<Effect>,
}

/// Frames delivered per event: enough for the engine to answer what the event asked.
pub const FRAMES_PER_EVENT: usize = 3;

impl Loop {
    /// Opens `fragment`; "" opens the default preset, free-draining so that the browser runs
    /// these tests quickly (the hydrodynamics are the core's tests; here only the page matters).
    pub fn open(fragment: &str) -> Loop {
        let cheap = cheap_default();
        let fragment = if fragment.is_empty() { cheap.as_str() } else { fragment };
        let (page, effects) = Page::open(fragment, now).unwrap();
        let mut l = Loop { page, engine: Engine::default(), inbox: VecDeque::new(), effects: Vec::new() };
        l.carry(effects);
        l.deliver(FRAMES_PER_EVENT);
        l
    }

    /// Sends an event to the page, its posts to the engine and the engine's answers back.
    pub fn send(&mut self, event: Event) -> Vec<Effect> {
        let effects = self.page.update(event);
        self.carry(effects.clone());
        self.deliver(FRAMES_PER_EVENT);
        effects
    }

    /// Posts the page's messages to the engine.
    pub fn carry(&mut self, effects: Vec<Effect>) {
        for e in &effects {
            if let Effect::Shell(ShellEffect::Post(msg)) = e {
                self.inbox.extend(self.engine.collect(msg.clone(), &now));
            }
        }
        self.effects.extend(effects);
    }

    /// Delivers what the engine posted, up to `frames` frames.
    pub fn deliver(&mut self, frames: usize) {
        let mut delivered = 0;
        while let Some(out) = self.inbox.pop_front() {
            let event = match out {
                Outgoing::Frame(header, positions, velocities) => {
                    if delivered == frames {
                        self.inbox.push_front(Outgoing::Frame(header, positions, velocities));
                        return;
                    }
                    delivered += 1;
                    Event::Frame(Box::new(Frame { header: *header, positions, velocities }))
                }
                Outgoing::Message(m) => Event::Worker(m),
            };
            let effects = self.page.update(event);
            self.carry(effects);
        }
    }

    /// Delivers the next frame.
    pub fn frame(&mut self) {
        self.deliver(1);
    }

    pub fn t(&self) -> f64 {
        self.page.frame.as_ref().map_or(-1.0, |f| f.header.t)
    }
}

/// The default preset, running, with free-draining hydrodynamics.
pub fn cheap_default() -> String {
    let scene =
        Scene::preset("sedimentation").unwrap().with_set("fidelity.hydrodynamics", "\"free-draining\"").unwrap();
    ShareState::new(scene, false, 10).to_fragment()
}

pub fn paused_link(scene: Scene) -> String {
    ShareState::new(scene, true, 5).to_fragment()
}
