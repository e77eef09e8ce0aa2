//! Compare: run B beside run A from the same configuration and seed with one parameter
//! different, the two kept in step, changes reaching both but the compared one, the comparison
//! in share links. The page model against two real engines standing in for the two workers.
use stokesbed_web::page::ShellEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;
use common::{cheap_default, now};
use std::collections::VecDeque;
use stokesbed::scene::Gas;
use stokesbed_web::page::compare::{CompareKey, CompareSpec};
use stokesbed_web::page::controls::Control;
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{Effect, Event, Frame, Page};
use stokesbed_web::shared::protocol::ToWorker;
use stokesbed_web::worker::engine::{Engine, Outgoing};

/// A page with its two workers' engines.
struct Pair {
    page: Page,
    a: Engine,
    b: Option<Engine>,
    to_page: VecDeque<(bool, Outgoing)>,
    posted_b: Vec<ToWorker>,
}

impl Pair {
    fn open(fragment: &str) -> Pair {
        let (page, effects) = Page::open(fragment, now).unwrap();
        let mut p = Pair { page, a: Engine::default(), b: None, to_page: VecDeque::new(), posted_b: Vec::new() };
        p.carry(effects);
        p
    }

    fn carry(&mut self, effects: Vec<Effect>) {
        for e in effects {
            match e {
                Effect::Shell(ShellEffect::Post(m)) => {
                    self.to_page.extend(self.a.collect(m, &now).into_iter().map(|o| (false, o)))
                }
                Effect::Shell(ShellEffect::StartCompareWorker) => self.b = Some(Engine::default()),
                Effect::Shell(ShellEffect::StopCompareWorker) => self.b = None,
                Effect::Shell(ShellEffect::PostCompare(m)) => {
                    self.posted_b.push(m.clone());
                    let b = self.b.as_mut().expect("B's worker started before it is posted to");
                    self.to_page.extend(b.collect(m, &now).into_iter().map(|o| (true, o)));
                }
                _ => {}
            }
        }
    }

    fn send(&mut self, event: Event) -> Vec<Effect> {
        let effects = self.page.update(event);
        self.carry(effects.clone());
        effects
    }

    /// Delivers up to `n` messages of either worker, in the order they were posted.
    fn deliver(&mut self, n: usize) {
        for _ in 0..n {
            let Some((from_b, out)) = self.to_page.pop_front() else { return };
            let event = match (from_b, out) {
                (false, Outgoing::Frame(h, positions, velocities)) => {
                    Event::Frame(Box::new(Frame { header: *h, positions, velocities }))
                }
                (true, Outgoing::Frame(h, positions, velocities)) => {
                    Event::CompareFrame(Box::new(Frame { header: *h, positions, velocities }))
                }
                (false, Outgoing::Message(m)) => Event::Worker(m),
                (true, Outgoing::Message(m)) => Event::CompareWorker(m),
            };
            self.send(event);
        }
    }

    fn steps(&self) -> (u64, u64) {
        let b = self.b.as_ref().and_then(|b| b.simulation()).map_or(0, |s| s.steps());
        (self.a.simulation().map_or(0, |s| s.steps()), b)
    }
}

fn compare(p: &mut Pair, key: &str, value: &str) -> Vec<Effect> {
    p.send(Event::Compare { key: key.into(), value: value.into() })
}

#[test]
fn run_b_starts_beside_a_from_the_same_start_and_they_advance_in_step() {
    let mut p = Pair::open(&cheap_default());
    p.deliver(20);
    let effects = compare(&mut p, "st", "30");
    assert!(effects.contains(&Effect::Shell(ShellEffect::StartCompareWorker)));
    assert!(
        effects.iter().any(|e| matches!(e, Effect::Shell(ShellEffect::Post(ToWorker::Init { .. })))),
        "A starts again"
    );
    let (a, b) = (p.a.simulation().unwrap(), p.b.as_ref().unwrap().simulation().unwrap());
    assert_eq!((a.scene().st, b.scene().st), (10.0, 30.0));
    assert_eq!(a.positions(), b.positions(), "same configuration and seed");
    let batch = p.page.steps_per_frame as u64;
    for _ in 0..60 {
        p.deliver(1);
        let (sa, sb) = p.steps();
        assert!(sa.abs_diff(sb) <= batch, "in step: A at {sa}, B at {sb}");
    }
    let (sa, sb) = p.steps();
    assert!(sa >= 10 * batch && sb >= 10 * batch, "both advance: {sa}, {sb}");
    assert_ne!(p.a.simulation().unwrap().positions(), p.b.as_ref().unwrap().simulation().unwrap().positions());
    let caption = p.page.compare_text().unwrap();
    assert!(caption.contains("A: St = 10") && caption.contains("B: St = 30"), "{caption}");
    assert!(!p.page.compare.as_ref().unwrap().history.series.is_empty(), "B's curves for the charts");
}

#[test]
fn changes_reach_both_runs_but_the_compared_parameter_only_a() {
    let mut p = Pair::open(&cheap_default());
    compare(&mut p, "st", "30");
    p.deliver(10);
    p.posted_b.clear();
    p.send(Event::Value { control: Control::U, value: 0.2 });
    assert!(p.posted_b.iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "gas")), "{:?}", p.posted_b);
    assert_eq!(p.b.as_ref().unwrap().simulation().unwrap().scene().gas, Gas::Uniform { u: 0.2 });
    p.posted_b.clear();
    p.send(Event::Value { control: Control::St, value: 5.0 });
    assert!(p.posted_b.is_empty(), "St is what differs: B keeps 30");
    assert_eq!(p.b.as_ref().unwrap().simulation().unwrap().scene().st, 30.0);
    p.send(Event::Play);
    assert!(p.posted_b.contains(&ToWorker::Pause), "pause reaches both");
    p.send(Event::Step);
    assert!(p.posted_b.iter().any(|m| matches!(m, ToWorker::Step { .. })));
    // A restart (a new preset) restarts B with the comparison applied to it.
    p.page.update(Event::Preset("bubbling".into()));
    p.posted_b.clear();
    p.send(Event::Confirm(true));
    let b = p.b.as_ref().unwrap().simulation().unwrap();
    assert_eq!((b.scene().name.as_str(), b.scene().st), ("bubbling", 30.0), "{:?}", p.posted_b);
}

#[test]
fn the_comparison_is_in_share_links_and_bad_values_are_refused() {
    let mut p = Pair::open(&cheap_default());
    compare(&mut p, "tier", "far-field");
    let link = p.page.address();
    let state = ShareState::from_fragment(&link).unwrap().unwrap();
    assert_eq!(state.compare, Some(CompareSpec { key: CompareKey::Tier, value: "far-field".into() }));
    let reopened = Pair::open(&link);
    assert!(reopened.b.is_some(), "the link starts run B too");
    let b = reopened.b.as_ref().unwrap().simulation().unwrap();
    assert_eq!(b.scene().fidelity.hydrodynamics.name(), "far-field");
    // Refused values start nothing and say why.
    let mut q = Pair::open(&cheap_default());
    for (key, value, needle) in
        [("st", "-3", "between"), ("tier", "warp", "tier"), ("cell", "3", "cannot compare"), ("u", "x", "number")]
    {
        let effects = compare(&mut q, key, value);
        assert!(!effects.contains(&Effect::Shell(ShellEffect::StartCompareWorker)), "{key} = {value}");
        let notice = q.page.notice.clone().unwrap_or_default();
        assert!(notice.contains(needle), "{key} = {value}: {notice}");
    }
}

#[test]
fn stopping_or_losing_run_b_leaves_a_running_unheld() {
    let mut p = Pair::open(&cheap_default());
    compare(&mut p, "u", "0.3");
    p.deliver(6);
    let stop = p.send(Event::StopCompare);
    assert!(stop.contains(&Effect::Shell(ShellEffect::StopCompareWorker)) && p.page.compare.is_none());
    p.to_page.retain(|(from_b, _)| !from_b);
    let before = p.steps().0;
    p.deliver(10);
    assert!(p.steps().0 > before, "A goes on alone");
    compare(&mut p, "u", "0.3");
    p.deliver(4);
    p.send(Event::CompareFailed("the worker died".into()));
    p.to_page.retain(|(from_b, _)| !from_b);
    p.b = None;
    let before = p.steps().0;
    p.deliver(10);
    assert!(p.steps().0 > before, "A is not held by a dead B");
    assert!(p.page.compare_text().unwrap().contains("B stopped: the worker died"));
}
