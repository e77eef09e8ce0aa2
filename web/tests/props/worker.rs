//! The worker's input (`ToWorker::parse`, `Engine::handle_text`) and the page's side of the
//! protocol (`FromWorker::parse`, then `Page::update`): every message serialised, then mutated.
use super::bounded::bounded;
use super::json_edit::{field_edit, json_edit, json_edited, JsonEdit};
use super::mutate::{self, Op};
use super::{config, now};
use proptest::prelude::*;
use std::sync::OnceLock;
use stokesbed::Scene;
use stokesbed_web::page::{Event, Page};
use stokesbed_web::shared::protocol::{BenchScope, ErrorCode, FromWorker, ToWorker, PROTOCOL_VERSION};
use stokesbed_web::worker::engine::{Engine, Outgoing};

/// The heap one message may take while it parses: serde buffers an internally tagged enum
/// (`"type": …`) as `Content` before it picks the variant, up to 32 bytes for a number of two
/// characters, ×3 at the peak of a vector's doubling; then the message itself.
fn message_budget(len: usize) -> usize {
    64 * len + (1 << 20)
}

/// The scene the engine runs here: the sedimentation preset, free-draining (steps are cheap).
fn cheap() -> Scene {
    Scene::preset("sedimentation").unwrap().with_set("fidelity.hydrodynamics", "free-draining").unwrap()
}

fn init(scene: Scene) -> ToWorker {
    ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: Some(3) }
}

/// Every `ToWorker` variant, serialised.
fn to_worker_seeds() -> &'static [String] {
    static SEEDS: OnceLock<Vec<String>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let messages = [
            init(cheap()),
            ToWorker::Init { version: PROTOCOL_VERSION, preset: Some("sedimentation".into()), scene: None, seed: None },
            ToWorker::Run,
            ToWorker::Pause,
            ToWorker::Step { n: 3 },
            ToWorker::Reset { seed: Some(1) },
            ToWorker::Set { key: "st".into(), value: "5".into() },
            ToWorker::Set { key: "gas".into(), value: r#"{"kind":"uniform","u":0.5}"#.into() },
            ToWorker::Set { key: "fidelity.stepper".into(), value: "\"rk4\"".into() },
            ToWorker::SetBudget { steps_per_frame: 10 },
            ToWorker::FrameAck,
            ToWorker::Snapshot,
            ToWorker::Rewind { step: 1 },
            ToWorker::InjectPanic,
            ToWorker::Bench { repeats: 5, scope: BenchScope::Stages },
            ToWorker::Cost { steps: 3 },
            ToWorker::Sweep { id: 1, scene: Box::new(cheap()), until: 20.0 },
        ];
        messages.iter().map(ToWorker::to_json).collect()
    })
}

/// The fields of messages that carry counts, sizes and versions (of either direction).
const MESSAGE_FIELDS: &[&str] = &[
    "/type",
    "/version",
    "/n",
    "/steps_per_frame",
    "/repeats",
    "/steps",
    "/until",
    "/step",
    "/seed",
    "/key",
    "/value",
    "/scene",
    "/scene/mobile/random/count",
    "/scene/cell/0",
    "/preset",
    "/n_mobile",
    "/cohesive",
    "/samples",
    "/positions",
    "/cell",
    "/rows",
    "/fraction",
    "/result",
    "/code",
    "/message",
    "/t",
];

/// A message: a seed edited as text, its JSON edited, or random bytes.
#[derive(Clone, Debug)]
enum Message {
    Text(usize, Vec<Op>),
    Json(usize, Vec<JsonEdit>),
    Bytes(Vec<u8>),
}

fn message(seeds: fn() -> &'static [String]) -> impl Strategy<Value = String> {
    let n = seeds().len();
    prop_oneof![
        (0..n, mutate::ops(2)).prop_map(|(k, e)| Message::Text(k, e)),
        (0..n, prop::collection::vec(json_edit(), 1..3)).prop_map(|(k, e)| Message::Json(k, e)),
        (0..n, prop::collection::vec(field_edit(MESSAGE_FIELDS), 1..3)).prop_map(|(k, e)| Message::Json(k, e)),
        prop::collection::vec(any::<u8>(), 0..256).prop_map(Message::Bytes),
    ]
    .prop_map(move |m| match m {
        Message::Text(k, e) => mutate::apply(&seeds()[k], &e),
        Message::Json(k, e) => json_edited(&seeds()[k], &e),
        Message::Bytes(b) => String::from_utf8_lossy(&b).into_owned(),
    })
}

/// What the engine posted through `handle_text`.
fn send_text(e: &mut Engine, text: &str) -> Vec<Outgoing> {
    let mut out = Vec::new();
    e.handle_text(text, &now, &mut |o| out.push(o));
    out
}

fn errors(out: &[Outgoing]) -> Vec<(ErrorCode, String)> {
    out.iter()
        .filter_map(|o| match o {
            Outgoing::Message(FromWorker::Error { code, message }) => Some((*code, message.clone())),
            _ => None,
        })
        .collect()
}

/// The step of the last frame posted.
fn last_step(out: &[Outgoing]) -> Option<u64> {
    out.iter().rev().find_map(|o| if let Outgoing::Frame(h, _, _) = o { Some(h.step) } else { None })
}

/// An engine on the cheap scene with its first frame acknowledged and one step taken.
fn running_engine() -> Engine {
    let mut e = Engine::default();
    for msg in [init(cheap()), ToWorker::FrameAck, ToWorker::Step { n: 1 }] {
        e.collect(msg, &now);
    }
    e
}

/// The outcome of one garbage message.
#[derive(Debug)]
enum Outcome {
    /// A timed job or the panic hook parsed: not run (they run to their clamped end by design).
    Job,
    /// Refused with these errors; then what a valid FrameAck and Step posted.
    Refused(Vec<(ErrorCode, String)>, Vec<Outgoing>),
    /// Parsed and handled (these errors); then what a fresh Init and a Step posted.
    Handled(Vec<(ErrorCode, String)>, Vec<Outgoing>),
}

proptest! {
    #![proptest_config(config(150))]

    /// `ToWorker::parse` returns a message or a sentence, within the heap its length allows.
    #[test]
    fn worker_messages_parse_or_say_why(text in message(to_worker_seeds)) {
        let len = text.len();
        let (result, peak) = bounded("ToWorker::parse", move || ToWorker::parse(&text));
        prop_assert!(peak <= message_budget(len), "peak heap {peak} for a {len}-byte message");
        match result {
            Ok(msg) => prop_assert_eq!(ToWorker::parse(&msg.to_json()), Ok(msg)),
            Err(e) => prop_assert!(e.starts_with("malformed message: ") && e.len() > 20, "{e}"),
        }
    }

    /// The engine answers garbage with `bad-message` and keeps its run (the next Step goes on
    /// from step 1); a message that parses is handled, its errors coded and said, and a valid
    /// Init and Step still work after it.
    #[test]
    fn the_engine_survives_any_message(text in message(to_worker_seeds)) {
        let (outcome, _) = bounded("Engine::handle_text", move || {
            let parsed = ToWorker::parse(&text);
            if matches!(parsed, Ok(ToWorker::InjectPanic | ToWorker::Bench { .. } | ToWorker::Cost { .. } | ToWorker::Sweep { .. })) {
                return Outcome::Job;
            }
            let mut e = running_engine();
            let first = errors(&send_text(&mut e, &text));
            if parsed.is_err() {
                let then = [ToWorker::FrameAck, ToWorker::Step { n: 1 }].into_iter().flat_map(|m| e.collect(m, &now)).collect();
                return Outcome::Refused(first, then);
            }
            let then = [init(cheap()), ToWorker::FrameAck, ToWorker::FrameAck, ToWorker::Step { n: 1 }]
                .into_iter()
                .flat_map(|m| e.collect(m, &now))
                .collect();
            Outcome::Handled(first, then)
        });
        match outcome {
            Outcome::Job => {}
            Outcome::Refused(first, then) => {
                prop_assert_eq!(first.len(), 1);
                prop_assert_eq!(first[0].0, ErrorCode::BadMessage);
                prop_assert!(first[0].1.len() > 20, "{:?}", first[0].1);
                prop_assert_eq!(errors(&then), vec![]);
                prop_assert_eq!(last_step(&then), Some(2), "the run was kept");
            }
            Outcome::Handled(first, then) => {
                for (code, message) in first {
                    prop_assert!(!message.trim().is_empty(), "{code}: an empty message");
                }
                prop_assert_eq!(errors(&then), vec![]);
                prop_assert_eq!(last_step(&then), Some(1));
            }
        }
    }
}

/// Every `FromWorker` variant, serialised: a real frame and snapshot among them.
fn from_worker_seeds() -> &'static [String] {
    static SEEDS: OnceLock<Vec<String>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let mut e = Engine::default();
        e.collect(init(cheap()), &now);
        e.collect(ToWorker::FrameAck, &now);
        let out = e.collect(ToWorker::Step { n: 5 }, &now);
        let Some(Outgoing::Frame(header, _, _)) = out.last().cloned() else { panic!("no frame: {out:?}") };
        let Some(Outgoing::Message(snapshot)) = e.collect(ToWorker::Snapshot, &now).pop() else {
            panic!("no snapshot")
        };
        let result = stokesbed::sweep::RunResult {
            label: Some(stokesbed::stats::regime::Regime::Bubbling),
            agreement: Some(0.8),
            kinetic_energy: 0.1,
            com_height: 20.0,
            gas_drag: Some(0.9),
            pressure_drop: Some(1.0),
            contact: Some(0.0),
        };
        let cost = stokesbed::study::Cost {
            label: "rk4".into(),
            ms_per_step: f64::NAN,
            steps_per_second: 3.0,
            ms_per_time: 1.0,
            failure: Some("refused".into()),
        };
        let messages = [
            FromWorker::Ready { version: PROTOCOL_VERSION },
            FromWorker::Frame(header),
            snapshot,
            FromWorker::error(ErrorCode::Invalid, "st: must be between 0.001 and 10000; got 0"),
            FromWorker::Bench { text: "N  ms\n25 1.0".into() },
            FromWorker::Cost { rows: vec![cost], done: false },
            FromWorker::SweepProgress { id: 2, fraction: 0.5 },
            FromWorker::SweepPoint { id: 2, result: Some(result), error: None, seconds: 3.0 },
            FromWorker::SweepPoint { id: 3, result: None, error: Some("blow-up".into()), seconds: 3.0 },
        ];
        messages.iter().map(FromWorker::to_json).collect()
    })
}

proptest! {
    #![proptest_config(config(150))]

    /// `FromWorker::parse` returns a message or a sentence; a message that parses, handed to the
    /// page, changes it without a panic (a frame's header may disagree with its arrays).
    #[test]
    fn the_page_reads_any_worker_message(text in message(from_worker_seeds)) {
        let len = text.len();
        let (result, peak) = bounded("FromWorker::parse", move || FromWorker::parse(&text));
        prop_assert!(peak <= message_budget(len), "peak heap {peak} for a {len}-byte message");
        match result {
            Ok(msg) => {
                prop_assert!(FromWorker::parse(&msg.to_json()).is_ok());
                bounded("Page::update", move || {
                    let (mut page, _) = Page::open("", now).unwrap();
                    page.update(Event::Worker(msg));
                    page.update(Event::AnimationFrame);
                });
            }
            Err(e) => prop_assert!(e.starts_with("malformed worker message: ") && e.len() > 30, "{e}"),
        }
    }
}
