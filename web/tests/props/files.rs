//! Imported and shipped files: map.json (`RegimeMap::parse`), lesson files (`Lesson::parse`) and
//! a scene file through the page (`Event::Import`, `Scene::from_json` underneath): the shipped
//! files, then mutated.
use super::bounded::bounded;
use super::json_edit::{field_edit, json_edit, json_edited, JsonEdit};
use super::mutate::{self, Op};
use super::{config, now};
use proptest::prelude::*;
use std::sync::OnceLock;
use stokesbed::scene::PRESETS;
use stokesbed::Scene;
use stokesbed_web::page::lesson::{Lesson, MAX_STEPS};
use stokesbed_web::page::regime_map::{self, RegimeMap, Source, FAMILIES, MAX_AXIS_VALUES, MAX_POINTS};
use stokesbed_web::page::{Event, Page};

/// The heap one file may take while it parses: a map point's `params` is a B-tree node (about
/// 600 bytes) for some 25 characters of JSON, a lesson or scene a few times less; ×3 at the peak
/// of a vector's doubling. The base scenes the checks copy are the constant.
fn file_budget(len: usize) -> usize {
    96 * len + (8 << 20)
}

fn asset(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../assets/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The shipped maps, each with the base scene its family sets its points on.
fn maps() -> &'static [(String, Scene)] {
    static MAPS: OnceLock<Vec<(String, Scene)>> = OnceLock::new();
    MAPS.get_or_init(|| {
        FAMILIES.iter().map(|f| (asset(&format!("maps/{}/map.json", f.name)), f.base().unwrap())).collect()
    })
}

/// The shipped lessons: name and text.
fn lessons() -> &'static [(String, String)] {
    static LESSONS: OnceLock<Vec<(String, String)>> = OnceLock::new();
    LESSONS.get_or_init(|| {
        let dir = format!("{}/../assets/lessons", env!("CARGO_MANIFEST_DIR"));
        let mut all: Vec<(String, String)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
            .collect();
        all.sort();
        assert!(all.len() >= 5);
        all
    })
}

/// The presets' scene files and a resumed state (positions and velocities), as exports write them.
fn scenes() -> &'static [String] {
    static SCENES: OnceLock<Vec<String>> = OnceLock::new();
    SCENES.get_or_init(|| {
        let mut all: Vec<String> = PRESETS.iter().map(|(_, json)| json.to_string()).collect();
        let state =
            serde_json::from_str::<stokesbed_web::page::share::ShareState>(super::share::seeds().last().unwrap());
        all.push(state.unwrap().scene.to_json());
        all
    })
}

/// A file: a seed edited as text or as JSON (both at once sometimes), or random bytes.
#[derive(Clone, Debug)]
struct File {
    seed: usize,
    json: Vec<JsonEdit>,
    text: Vec<Op>,
}

/// The fields of scenes, maps and lessons that carry their sizes and ranges.
const FILE_FIELDS: &[&str] = &[
    "/mobile/random/count",
    "/mobile",
    "/cell/0",
    "/cell/2",
    "/st",
    "/dt",
    "/time",
    "/fixed",
    "/cohesion",
    "/cohesion/cohesive",
    "/gas",
    "/fidelity/far_field",
    "/axes",
    "/axes/0/values",
    "/axes/0/key",
    "/axes/1",
    "/points",
    "/points/0/params",
    "/points/0/seeds",
    "/steps",
    "/steps/0/preset",
    "/steps/0/set",
    "/steps/1/set",
    "/steps/0/text",
    "/steps/0/controls",
    "/steps/0/plots",
    "/order",
    "/title",
];

fn file(n: usize) -> impl Strategy<Value = File> {
    let json = prop_oneof![json_edit(), field_edit(FILE_FIELDS)];
    (0..n, prop::collection::vec(json, 0..3), prop::collection::vec(mutate::op(), 0..2))
        .prop_map(|(seed, json, text)| File { seed, json, text })
}

fn text_of(seed: &str, f: &File) -> String {
    mutate::apply(&json_edited(seed, &f.json), &f.text)
}

proptest! {
    #![proptest_config(config(100))]

    /// A map.json opens (within the limits, every point on the grid, and it round-trips) or
    /// is refused with a sentence naming what is wrong.
    #[test]
    fn map_files_open_or_say_why(f in file(FAMILIES.len())) {
        let (seed, base) = maps()[f.seed].clone();
        let text = text_of(&seed, &f);
        let len = text.len();
        let (result, peak) = bounded("RegimeMap::parse", move || {
            let map = RegimeMap::parse(&text, Source::Imported("map.json".into()), base.clone())?;
            // What the page then reads off the map: none of it may panic.
            let _ = (map.operating_point(&base), regime_map::fluidization_curve(&map, &base));
            for p in &map.points {
                let _ = (map.describe(p), map.scene_of(p));
            }
            for axis in &map.axes {
                let _ = regime_map::local_axis(axis, 1.0, 4);
            }
            let again = RegimeMap::parse(&map.to_json(), map.source.clone(), base)?;
            Ok::<_, String>((map, again))
        });
        prop_assert!(peak <= file_budget(len), "peak heap {peak} for a {len}-byte map");
        match result {
            Ok((map, again)) => {
                prop_assert!((1..=2).contains(&map.axes.len()) && map.points.len() <= MAX_POINTS);
                prop_assert!(map.axes.iter().all(|a| (1..=MAX_AXIS_VALUES).contains(&a.values.len())));
                prop_assert!(map.points.iter().all(|p| map.cell_of(p).is_some()));
                prop_assert_eq!(again, map);
            }
            Err(e) => prop_assert!(e.len() > 10, "{e}"),
        }
    }

    /// A lesson file opens (1 to MAX_STEPS steps, the scene of every step valid) or is refused
    /// with a sentence naming the lesson (and the step and field where one is wrong).
    #[test]
    fn lesson_files_open_or_say_why(f in file(5)) {
        let (name, seed) = lessons()[f.seed].clone();
        let text = text_of(&seed, &f);
        let len = text.len();
        let (result, peak) = bounded("Lesson::parse", move || {
            let lesson = Lesson::parse(&name, &text)?;
            let scenes = (0..lesson.steps.len()).map(|k| lesson.scene_at(k)).collect::<Result<Vec<_>, _>>()?;
            Ok::<_, String>((lesson, scenes))
        });
        prop_assert!(peak <= file_budget(len), "peak heap {peak} for a {len}-byte lesson");
        let name = &lessons()[f.seed].0;
        match result {
            Ok((lesson, scenes)) => {
                prop_assert!((1..=MAX_STEPS).contains(&lesson.steps.len()));
                prop_assert!(scenes.iter().all(|s| s.validate().is_ok()));
            }
            Err(e) => prop_assert!(e.starts_with(&format!("lesson {name}: ")) && e.len() > name.len() + 12, "{e}"),
        }
    }

    /// A scene file imported into the page restarts the run on it, or leaves the run and says
    /// why, naming the field.
    #[test]
    fn scene_imports_restart_or_say_why(f in file(PRESETS.len() + 1)) {
        let text = text_of(&scenes()[f.seed], &f);
        let len = text.len();
        let (mut page, _) = Page::open("", now).unwrap();
        let before = page.scene.clone();
        let (result, peak) = bounded("Event::Import", move || {
            let parsed = Scene::from_json(&text);
            page.update(Event::Import(Ok(text)));
            (parsed, page.scene, page.notice)
        });
        prop_assert!(peak <= file_budget(len), "peak heap {peak} for a {len}-byte scene");
        let (parsed, scene, notice) = result;
        let notice = notice.unwrap_or_default();
        match parsed {
            Ok(s) => {
                prop_assert_eq!(&scene, &s);
                prop_assert_eq!(notice, format!("imported scene {}", s.name));
                prop_assert_eq!(Scene::from_json(&s.to_json()).ok(), Some(s));
            }
            Err(e) => {
                prop_assert_eq!(scene, before);
                prop_assert_eq!(&notice, &format!("import failed: {e}"));
                prop_assert!(matches!(e, stokesbed::Error::Invalid { .. }), "{e}");
                prop_assert!(e.to_string().len() > 10);
            }
        }
    }
}
