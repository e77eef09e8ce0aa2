//! Share links (`ShareState::from_fragment`), lesson links (`lesson::parse_fragment`) and
//! `Page::open` as a whole: valid links of every preset and of a running page's snapshot, then
//! mutated, re-packed, over-long, of other versions, and deflate bombs.
use super::bounded::bounded;
use super::json_edit::{field_edit, json_edit, json_edited, JsonEdit};
use super::mutate::{self, Op};
use super::{config, now};
use proptest::prelude::*;
use std::sync::OnceLock;
use stokesbed::scene::PRESETS;
use stokesbed::Scene;
use stokesbed_web::page::compare::{CompareKey, CompareSpec};
use stokesbed_web::page::lesson::{self, ViewMode};
use stokesbed_web::page::share::{base64url_encode, ShareState, MAX_FRAGMENT, MAX_JSON, SHARE_VERSION};
use stokesbed_web::page::Page;
use stokesbed_web::shared::protocol::{FromWorker, ToWorker, MAX_STEPS_PER_FRAME, PROTOCOL_VERSION};
use stokesbed_web::worker::engine::Engine;

/// The heap one parse of a link may take: the fragment a few times over (its base64 digits, 4 bytes a character,
/// its text), the inflated JSON (at most `MAX_JSON`, ×1.5 while its buffer doubles) and what it
/// parses into (a run's vectors hold up to 8 bytes per 2 characters of JSON, ×3 at the peak of
/// their doubling).
fn link_budget(len: usize) -> usize {
    6 * len + 14 * MAX_JSON + (1 << 20)
}

/// A link of `json`: deflated `#z=`, or format 2's plain `#s=`.
pub fn pack(json: &str, plain: bool) -> String {
    if plain {
        format!("#s={}", base64url_encode(json.as_bytes()))
    } else {
        format!("#z={}", base64url_encode(&miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 6)))
    }
}

/// The JSON of valid links: every preset (paused or not, Basics or Full, a comparison), and the
/// snapshot of a run with positions and velocities, as the page shares it.
pub fn seeds() -> &'static [String] {
    static SEEDS: OnceLock<Vec<String>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let mut out = Vec::new();
        for (k, (name, _)) in PRESETS.iter().enumerate() {
            let scene = Scene::preset(name).unwrap();
            let mut s = ShareState::new(scene, k % 2 == 0, 1 + k as u32 * 7);
            if k % 3 == 0 {
                s.view = ViewMode::Basics;
                s.compare = Some(CompareSpec { key: CompareKey::ALL[k % 6], value: "0.5".into() });
            }
            out.push(serde_json::to_string(&s).unwrap());
        }
        out.push(serde_json::to_string(&ShareState::new(snapshot(), false, MAX_STEPS_PER_FRAME)).unwrap());
        out
    })
}

/// A running page's snapshot: the sedimentation preset (free-draining, cheap) after 20 steps.
fn snapshot() -> Scene {
    let scene = Scene::preset("sedimentation").unwrap().with_set("fidelity.hydrodynamics", "free-draining").unwrap();
    let mut e = Engine::default();
    let init = ToWorker::Init { version: PROTOCOL_VERSION, preset: None, scene: Some(Box::new(scene)), seed: None };
    e.collect(init, &now);
    e.collect(ToWorker::Step { n: 20 }, &now);
    match e.collect(ToWorker::Snapshot, &now).pop() {
        Some(stokesbed_web::worker::engine::Outgoing::Message(FromWorker::Snapshot { scene, .. })) => *scene,
        other => panic!("no snapshot: {other:?}"),
    }
}

/// Parses one fragment within the bounds; checks what came out.
fn check_link(fragment: String) -> Result<(), TestCaseError> {
    let len = fragment.len();
    let (result, peak) = bounded("ShareState::from_fragment", move || ShareState::from_fragment(&fragment));
    prop_assert!(peak <= link_budget(len), "peak heap {peak} for a {len}-character link");
    match result {
        Ok(None) => {}
        Ok(Some(state)) => {
            prop_assert!(state.scene.validate().is_ok());
            prop_assert!((1..=MAX_STEPS_PER_FRAME).contains(&state.steps_per_frame));
            prop_assert_eq!(state.version, SHARE_VERSION);
            let again = ShareState::from_fragment(&state.to_fragment());
            prop_assert_eq!(again, Ok(Some(state)));
        }
        Err(e) => prop_assert!(e.contains("opened the defaults") && e.len() > 30, "{e}"),
    }
    Ok(())
}

/// A fragment: a seed's link edited as text (base64 characters flipped, cut, repeated), or its
/// JSON edited and re-packed (so the damage gets past the base64 and the deflate).
#[derive(Clone, Debug)]
enum Link {
    Text { seed: usize, plain: bool, edits: Vec<Op> },
    Json { seed: usize, plain: bool, edits: Vec<JsonEdit> },
    Version { seed: usize, version: i64 },
    Bytes(Vec<u8>),
}

/// The fields of a link that carry its sizes and ranges.
const LINK_FIELDS: &[&str] = &[
    "/version",
    "/steps_per_frame",
    "/paused",
    "/view",
    "/compare",
    "/scene/st",
    "/scene/dt",
    "/scene/time",
    "/scene/seed",
    "/scene/cell/0",
    "/scene/cell/2",
    "/scene/mobile",
    "/scene/mobile/random/count",
    "/scene/mobile/positions/positions",
    "/scene/mobile/positions/velocities",
    "/scene/fixed",
    "/scene/gas",
    "/scene/cohesion",
    "/scene/fidelity/far_field",
    "/scene/fidelity/lubrication_cutoff",
];

fn link() -> impl Strategy<Value = Link> {
    let n = seeds().len();
    prop_oneof![
        1 => (0..n, any::<bool>(), prop::collection::vec(mutate::op(), 0..3)).prop_map(|(seed, plain, edits)| Link::Text {
            seed,
            plain,
            edits
        }),
        3 => (0..n, any::<bool>(), prop::collection::vec(field_edit(LINK_FIELDS), 1..3))
            .prop_map(|(seed, plain, edits)| Link::Json { seed, plain, edits }),
        1 => (0..n, any::<bool>(), prop::collection::vec(json_edit(), 1..4)).prop_map(|(seed, plain, edits)| Link::Json {
            seed,
            plain,
            edits
        }),
        1 => (0..n, prop_oneof![0..8i64, any::<i64>()]).prop_map(|(seed, version)| Link::Version { seed, version }),
        1 => prop::collection::vec(any::<u8>(), 0..512).prop_map(Link::Bytes),
    ]
}

fn fragment_of(l: &Link) -> String {
    match l {
        Link::Text { seed, plain, edits } => mutate::apply(&pack(&seeds()[*seed], *plain), edits),
        Link::Json { seed, plain, edits } => pack(&json_edited(&seeds()[*seed], edits), *plain),
        Link::Version { seed, version } => {
            let mut v: serde_json::Value = serde_json::from_str(&seeds()[*seed]).unwrap();
            v["version"] = (*version).into();
            pack(&v.to_string(), false)
        }
        Link::Bytes(b) => String::from_utf8_lossy(b).into_owned(),
    }
}

proptest! {
    #![proptest_config(config(400))]

    /// Any fragment opens or is refused with a sentence; an opened link is valid and round-trips.
    #[test]
    fn share_links_open_or_say_why(l in link()) {
        check_link(fragment_of(&l))?;
    }

    /// A lesson link names a lesson and a step from 1, or is refused with a sentence; other
    /// fragments are not lesson links.
    #[test]
    fn lesson_links_parse_or_say_why(
        name in "[a-z&=#-]{0,20}",
        step in prop_oneof![Just(String::new()), "&step=[0-9]{0,25}", "&[a-z=]{0,8}", ".{0,12}"],
        prefix in prop::sample::select(vec!["#lesson=", "#lesson", "#", ""]),
    ) {
        let fragment = format!("{prefix}{name}{step}");
        let f = fragment.clone();
        let (result, _) = bounded("lesson::parse_fragment", move || lesson::parse_fragment(&f));
        match result {
            Ok(None) => prop_assert!(!fragment.starts_with("#lesson=")),
            Ok(Some((name, k))) => prop_assert_eq!(lesson::parse_fragment(&lesson::fragment(&name, k)), Ok(Some((name, k)))),
            Err(e) => prop_assert!(e.contains("step") || e.contains("lesson"), "{e}"),
        }
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// `Page::open`: any fragment opens a page (a share link's run, a lesson, or the defaults
    /// with a notice saying why); it never fails and never panics.
    #[test]
    fn any_fragment_opens_a_page(l in prop_oneof![
        3 => link().prop_map(|l| fragment_of(&l)),
        1 => ("#lesson=[a-z-]{0,20}(&step=[0-9]{1,3})?").prop_map(|s| s),
        1 => prop::sample::select(lesson_names()).prop_map(|n| lesson::fragment(&n, 3)),
    ]) {
        let f = l.clone();
        let ((opened, share, lesson_link), _) = bounded("Page::open", move || {
            (Page::open(&f, now).map(|(p, _)| (p.scene, p.notice, p.lesson.is_some())), ShareState::from_fragment(&f), lesson::parse_fragment(&f))
        });
        let (scene, notice, in_lesson) = opened.map_err(|e| TestCaseError::fail(format!("Page::open failed: {e}")))?;
        prop_assert!(scene.validate().is_ok());
        match (lesson_link, share) {
            (Err(e), _) => prop_assert!(notice.is_some_and(|n| n.contains(&e))),
            (Ok(Some(_)), _) => prop_assert!(in_lesson || notice.is_some()),
            (Ok(None), Err(e)) => prop_assert_eq!(notice, Some(e)),
            (Ok(None), Ok(Some(s))) => prop_assert_eq!(scene, s.scene),
            (Ok(None), Ok(None)) => prop_assert_eq!(notice, None),
        }
    }
}

fn lesson_names() -> Vec<String> {
    lesson::Lesson::all().unwrap().into_iter().map(|l| l.name).collect()
}

/// Deflate bombs: a few hundred kilobytes of link inflating just past `MAX_JSON` (refused while
/// inflating) or just under it (parsed, and refused as JSON or by the scene's limits), in the
/// shapes that cost the most heap per character once parsed.
#[test]
fn deflate_bombs_are_refused_within_the_budget() {
    let state = seeds().last().unwrap();
    let head = &state[..state.find("\"positions\":[").unwrap() + "\"positions\":[".len()];
    let under = MAX_JSON - 64;
    let bombs: Vec<String> = vec![
        format!("[{}0]", "0,".repeat(under / 2 - 1)),
        format!("{{\"version\":4,\"x\":[{}0]}}", "0,".repeat(under / 2 - 20)),
        format!("{head}{}[1,1]]}}}}}}", "[1,1],".repeat((under - head.len()) / 6 - 2)),
        " ".repeat(MAX_JSON + 1),
        "[".repeat(MAX_JSON + 1),
    ];
    for (k, json) in bombs.iter().enumerate() {
        let link = pack(json, false);
        assert!(link.len() < MAX_FRAGMENT / 4, "bomb {k} is {} characters", link.len());
        let l = link.clone();
        let (result, peak) = bounded("bomb", move || ShareState::from_fragment(&l));
        let err = result.expect_err("a bomb never opens");
        assert!(err.contains("opened the defaults"), "{err}");
        println!(
            "bomb {k}: {} characters of link, {} bytes of JSON, peak heap {peak}: {err:.100}",
            link.len(),
            json.len()
        );
        assert!(peak <= link_budget(link.len()), "bomb {k}: peak heap {peak}");
    }
}

/// Over-long fragments are refused by their length before anything is decoded.
#[test]
fn over_long_links_are_refused_by_their_length() {
    for link in [format!("#z={}", "A".repeat(MAX_FRAGMENT)), format!("#s={}", "A".repeat(MAX_FRAGMENT))] {
        let len = link.len();
        let (result, peak) = bounded("over-long", move || ShareState::from_fragment(&link));
        assert!(result.unwrap_err().contains("too long"));
        assert!(peak < 1 << 10, "{len}: peak heap {peak}");
    }
}

/// The largest run a link may hold: `MAX_SPHERES` mobile spheres with positions and velocities
/// of full precision. It opens, and its JSON and link are well inside the limits.
#[test]
fn the_largest_run_fits_the_limits() {
    let mut scene = Scene::preset("bubbling-wide").unwrap();
    scene.cell = [1000.0, 2.0, 1000.0];
    scene.fixed.clear();
    let n = stokesbed::scene::MAX_SPHERES;
    let positions: Vec<[f64; 2]> = (0..n)
        .map(|i| [1.0 + (i % 110) as f64 * 9.012345678901234, 1.0 + (i / 110) as f64 * 9.123456789012345])
        .collect();
    let velocities = (0..n).map(|i| [-0.012_345_678_901_234_567 * i as f64, 0.987_654_321_098_765_4]).collect();
    scene.mobile = stokesbed::scene::Mobile::Positions { positions, velocities: Some(velocities), omega: None };
    scene.time = 123.456789012345;
    scene.validate().unwrap();
    let state = ShareState::new(scene, true, 10);
    let json = serde_json::to_string(&state).unwrap().len();
    let link = state.to_fragment();
    let len = link.len();
    let (opened, peak) = bounded("largest", move || ShareState::from_fragment(&link));
    assert_eq!(opened, Ok(Some(state)));
    println!("{n} spheres: {json} bytes of JSON, a {len}-character link, peak heap {peak}");
    assert!(json < MAX_JSON / 3 && len < MAX_FRAGMENT / 3, "{json} bytes of JSON, {len} characters");
    assert!(peak <= link_budget(len));
}
