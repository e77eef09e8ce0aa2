//! Lessons and the Basics view: the shipped lessons read and check, a lesson opens from a
//! link and walks Next and Back with the right sliders, plots and panels, the view survives in
//! share links. The page model alone (no engine): what it posts and shows.
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed::scene::Gas;
use stokesbed_web::page::controls::{Control, SLIDERS};
use stokesbed_web::page::ids::{Chart, FULL_ONLY};
use stokesbed_web::page::lesson::{self, Lesson, ViewMode, BASICS_CHARTS, BASICS_CONTROLS, LESSON_FILES};
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{DisplayChange, Effect, Event, LessonEvent, Page};
use stokesbed_web::shared::protocol::ToWorker;

mod common;
use common::now;

fn posts(effects: &[Effect]) -> Vec<&ToWorker> {
    effects.iter().filter_map(|e| if let Effect::Shell(ShellEffect::Post(m)) = e { Some(m) } else { None }).collect()
}

fn restarted(effects: &[Effect]) -> bool {
    posts(effects).iter().any(|m| matches!(m, ToWorker::Init { .. }))
}

fn shown_sliders(page: &Page) -> Vec<Control> {
    page.layout().sliders.into_iter().filter(|(_, shown)| *shown).map(|(c, _)| c).collect()
}

fn panels_shown(page: &Page) -> bool {
    let panels = page.layout().panels;
    assert_eq!(panels.len(), FULL_ONLY.len());
    let shown = panels.iter().filter(|(_, s)| *s).count();
    assert!(shown == 0 || shown == panels.len(), "the Full-only panels show together: {panels:?}");
    shown > 0
}

#[test]
fn the_shipped_lessons_read_and_every_step_builds_its_scene() {
    let all = Lesson::all().unwrap();
    assert!(all.len() >= 5, "{} lessons", all.len());
    assert_eq!(all.len(), LESSON_FILES.len());
    for l in &all {
        assert!(!l.title.is_empty() && !l.intro.is_empty(), "{}", l.name);
        for k in 0..l.steps.len() {
            let scene = l.scene_at(k).unwrap();
            scene.validate().unwrap();
            let step = &l.steps[k];
            assert!(!step.controls.is_empty() && !step.plots.is_empty(), "{} step {}", l.name, k + 1);
        }
    }
    let mut orders: Vec<u32> = all.iter().map(|l| l.order).collect();
    orders.dedup();
    assert_eq!(orders.len(), all.len(), "menu positions are distinct");
    // The sedimentation lesson's St steps are what it says.
    let sed = Lesson::find("sedimentation").unwrap();
    assert_eq!([1, 2].map(|k| sed.scene_at(k).unwrap().st), [1.0, 100.0]);
}

#[test]
fn a_broken_lesson_is_refused_naming_what_is_wrong() {
    let step = |extra: &str| {
        format!(
            r#"{{"title": "t", "order": 1, "intro": "i", "steps": [{{"title": "s", "preset": "bubbling",
            "text": "look", "controls": ["st"], "plots": ["com"], "view": "basics",
            "expect": {{"regime": ["settling"]}}{extra}}}]}}"#
        )
    };
    assert!(Lesson::parse("ok", &step("")).is_ok());
    for (extra, needle) in [
        (r#", "set": [["u", 99]]"#, "step 1: u"),
        (r#", "set": [["cell", 1]]"#, "unknown variant"),
        (r#", "preset": "nope""#, "duplicate field"),
        (r#", "question": "why?""#, "needs an answer"),
        (r#", "colour": "red""#, "unknown field"),
        (r#", "start": "nope""#, "no prepared start \"nope\""),
        (r#", "start": "slugging-developed""#, "has cell [17.5, 2.0, 50.0] and 0 fixed spheres"),
    ] {
        let e = Lesson::parse("bad", &step(extra)).unwrap_err();
        assert!(e.starts_with("lesson bad") && e.contains(needle), "{extra}: {e}");
    }
    let no_preset = step("").replace(r#""preset": "bubbling","#, "");
    assert!(Lesson::parse("bad", &no_preset).unwrap_err().contains("step 1 must load a preset"));
    let e = Lesson::parse("bad", &step("").replace(r#""plots": ["com"]"#, r#""plots": ["cell"]"#)).unwrap_err();
    assert!(e.contains("unknown variant"), "{e}");
    // Every step states its claims: the regime it opens on, and h and E by name.
    let unclaimed = step("").replace(
        r#"",
            "expect": {"regime": ["settling"]}"#,
        "\"",
    );
    assert!(Lesson::parse("bad", &unclaimed).unwrap_err().contains("missing field `expect`"));
    for (expect, needle) in [
        (r#"{"regime": []}"#, "expect.regime must name at least one regime"),
        (r#"{"regime": ["boiling"]}"#, "unknown variant"),
        (r#"{"regime": ["packed"], "h": "up"}"#, "unknown variant"),
    ] {
        let text = step("").replace(r#"{"regime": ["settling"]}"#, expect);
        let e = Lesson::parse("bad", &text).unwrap_err();
        assert!(e.contains(needle), "{expect}: {e}");
    }
}

#[test]
fn a_step_with_a_prepared_start_opens_on_it_by_its_link_and_by_next() {
    use stokesbed::scene::Mobile;
    let prepared = |page: &Page| match &page.scene.mobile {
        Mobile::Prepared(name) => Some(name.clone()),
        _ => None,
    };
    let (mut page, effects) = Page::open("#lesson=cohesion&step=2", now).unwrap();
    assert!(restarted(&effects));
    assert_eq!(prepared(&page).as_deref(), Some("mixed-cohesive-developed"));
    // Step 3 changes a slider live; step 4 starts again from its own prepared state.
    let live = page.update(Event::Lesson(LessonEvent::Next));
    assert!(!restarted(&live) && prepared(&page).is_some(), "the run goes on");
    let next = page.update(Event::Lesson(LessonEvent::Next));
    assert!(restarted(&next), "a step with a start restarts on Next too");
    let by_link = Lesson::find("cohesion").unwrap().scene_at(3).unwrap();
    assert_eq!(page.scene, by_link, "by Next as by its link");
    assert_eq!(page.scene.time, 0.0);
    assert_eq!(page.scene.cohesion.as_ref().map_or(0.0, |c| c.f_max), 0.0, "F_max = 0: no attraction");
}

#[test]
fn lesson_links_read_their_name_and_step() {
    assert_eq!(lesson::parse_fragment("#lesson=cohesion&step=3"), Ok(Some(("cohesion".into(), 2))));
    assert_eq!(lesson::parse_fragment("#lesson=cohesion"), Ok(Some(("cohesion".into(), 0))));
    assert_eq!(lesson::parse_fragment("#z=abc"), Ok(None));
    assert!(lesson::parse_fragment("#lesson=cohesion&step=0").is_err());
    assert!(lesson::parse_fragment("#lesson=cohesion&step=two").is_err());
    assert!(lesson::parse_fragment("#lesson=cohesion&stop=2").is_err());
    assert_eq!(lesson::fragment("cohesion", 2), "#lesson=cohesion&step=3");
}

#[test]
fn a_lesson_opens_from_a_link_at_its_step_with_only_the_named_controls() {
    let (page, effects) = Page::open("#lesson=sedimentation&step=2", now).unwrap();
    let l = page.lesson.as_ref().expect("the lesson is open");
    assert_eq!((l.lesson.name.as_str(), l.step), ("sedimentation", 1));
    assert_eq!(page.scene.st, 1.0, "step 2 runs St = 1");
    assert!(restarted(&effects) && posts(&effects).contains(&&ToWorker::Run), "the step's scene runs");
    let inits = posts(&effects).iter().filter(|m| matches!(m, ToWorker::Init { .. })).count();
    assert_eq!(inits, 1, "the worker starts on the step's scene, not the default one first");
    assert_eq!(shown_sliders(&page), vec![Control::St]);
    assert_eq!(page.display.charts, [Chart::Com, Chart::Ke].into_iter().collect());
    assert_eq!(page.mode, ViewMode::Basics);
    assert!(!panels_shown(&page), "Basics hides the Full-only panels");
    let text = page.lesson_text().unwrap();
    assert!(text.position.starts_with("step 2 of 4"), "{}", text.position);
    assert!(text.text.contains("St = 1"), "{}", text.text);
    assert_eq!(page.address(), "#lesson=sedimentation&step=2", "a reload reopens the step");
    assert!(
        effects.contains(&Effect::View(ViewEffect::ShowLesson))
            && effects.contains(&Effect::View(ViewEffect::ShowLayout))
    );
}

#[test]
fn next_applies_a_steps_changes_live_and_back_starts_the_step_afresh() {
    let (mut page, _) = Page::open("#lesson=fluidization-onset", now).unwrap();
    assert_eq!(page.scene.gas, Gas::None, "step 1: no gas");
    let next = page.update(Event::Lesson(LessonEvent::Next));
    assert!(!restarted(&next), "u* is live: the bed keeps settling");
    assert!(posts(&next).iter().any(|m| matches!(m, ToWorker::Set { key, .. } if key == "gas")), "{next:?}");
    assert_eq!(page.scene.gas, Gas::Uniform { u: 0.05 });
    assert_eq!(page.values.get(&Control::U), Some(&0.05), "the slider shows the step's value");
    assert!(page.address().ends_with("step=2"));
    let text = page.lesson_text().unwrap();
    let question = text.question.expect("step 2 asks");
    assert!(text.answer.is_none() && !question.is_empty(), "the answer waits for a click");
    page.update(Event::Lesson(LessonEvent::ShowAnswer));
    assert!(page.lesson_text().unwrap().answer.is_some());
    page.update(Event::Lesson(LessonEvent::Next));
    assert!(page.lesson_text().unwrap().answer.is_none(), "a new step hides its answer");
    let back = page.update(Event::Lesson(LessonEvent::Back));
    assert!(restarted(&back), "back starts step 2's scene afresh");
    assert_eq!(page.scene.gas, Gas::Uniform { u: 0.05 });
    // The shown sliders stay live: the page applies them as always.
    let slide = page.update(Event::Value { control: Control::U, value: 0.08 });
    assert!(posts(&slide).iter().any(|m| matches!(m, ToWorker::Set { .. })));
    // Past the ends: a message, nothing posted.
    let (mut first, _) = Page::open("#lesson=fluidization-onset", now).unwrap();
    assert!(posts(&first.update(Event::Lesson(LessonEvent::Back))).is_empty());
    let last = first.lesson.as_ref().unwrap().lesson.steps.len();
    let (mut end, _) = Page::open(&format!("#lesson=fluidization-onset&step={last}"), now).unwrap();
    assert!(end.lesson_text().unwrap().last);
    assert_eq!(end.mode, ViewMode::Full, "the last step opens the Full view for the map panel");
    assert!(panels_shown(&end));
    assert!(posts(&end.update(Event::Lesson(LessonEvent::Next))).is_empty());
}

#[test]
fn a_preset_step_restarts_and_a_bad_link_opens_the_defaults_saying_why() {
    let (mut page, _) = Page::open("#lesson=bubbling-slugging", now).unwrap();
    let next = page.update(Event::Lesson(LessonEvent::Next));
    assert!(restarted(&next) && page.scene.name == "slugging", "step 2 loads the slugging preset");
    let (page, _) = Page::open("#lesson=nope&step=2", now).unwrap();
    assert!(page.lesson.is_none());
    let notice = page.notice.clone().unwrap_or_default();
    assert!(notice.contains("no lesson \"nope\"") && notice.contains("sedimentation"), "{notice}");
    let (page, _) = Page::open("#lesson=cohesion&step=x", now).unwrap();
    assert!(page.lesson.is_none() && page.notice.unwrap().contains("opened the defaults"));
    // A step past the end opens the last one.
    let (page, _) = Page::open("#lesson=cohesion&step=99", now).unwrap();
    assert!(page.lesson_text().unwrap().last);
}

#[test]
fn ending_a_lesson_keeps_the_run_and_gives_back_the_share_link() {
    let (mut page, _) = Page::open("#lesson=spouted-bed", now).unwrap();
    let end = page.update(Event::Lesson(LessonEvent::Exit));
    assert!(page.lesson.is_none() && !restarted(&end));
    assert!(page.address().starts_with("#z="), "{}", page.address());
    assert_eq!(page.scene.name, "spouted-bed", "the run goes on");
    assert_eq!(shown_sliders(&page), BASICS_CONTROLS.to_vec(), "still Basics: its two sliders");
    // The menu's empty choice ends it too; choosing a lesson opens its first step.
    let open = page.update(Event::Lesson(LessonEvent::Open("cohesion".into())));
    assert!(restarted(&open) && page.lesson.as_ref().unwrap().step == 0);
    page.update(Event::Lesson(LessonEvent::Open(String::new())));
    assert!(page.lesson.is_none());
}

#[test]
fn another_preset_leaves_the_lesson_once_confirmed() {
    let (mut page, _) = Page::open("#lesson=spouted-bed", now).unwrap();
    page.update(Event::Preset("bubbling".into()));
    page.update(Event::Confirm(false));
    assert!(page.lesson.is_some(), "cancelled: the lesson and its run go on");
    page.update(Event::Preset("bubbling".into()));
    let confirmed = page.update(Event::Confirm(true));
    assert!(restarted(&confirmed) && page.scene.name == "bubbling");
    assert!(
        page.lesson.is_none() && page.lesson_text().is_none(),
        "the spouted-bed text would describe a bubbling run"
    );
    assert!(
        confirmed.contains(&Effect::View(ViewEffect::ShowLesson)) && page.address().starts_with("#z="),
        "{}",
        page.address()
    );
    // The lesson's own preset restarts it within the lesson (e.g. to start the step afresh).
    let (mut page, _) = Page::open("#lesson=spouted-bed", now).unwrap();
    let own = page.scene.name.clone();
    page.update(Event::Preset(own));
    assert!(restarted(&page.update(Event::Confirm(true))));
    assert!(page.lesson.is_some());
}

#[test]
fn basics_shows_st_u_and_two_plots_and_full_brings_back_the_users_plots() {
    let (mut page, _) = Page::open("", now).unwrap();
    assert_eq!(page.mode, ViewMode::Full);
    assert_eq!(shown_sliders(&page).len(), SLIDERS.len());
    assert!(panels_shown(&page));
    page.update(Event::Display(DisplayChange::Chart(Chart::Hist, true)));
    let basics = page.update(Event::Mode("basics".into()));
    assert_eq!(shown_sliders(&page), BASICS_CONTROLS.to_vec());
    assert!(!panels_shown(&page));
    assert_eq!(page.display.charts, BASICS_CHARTS.into_iter().collect());
    assert!(
        basics.contains(&Effect::View(ViewEffect::ShowChart(Chart::Hist, false)))
            && basics.contains(&Effect::View(ViewEffect::ShowLayout))
    );
    assert!(posts(&basics).is_empty(), "the run is untouched");
    page.update(Event::Mode("full".into()));
    assert!(page.display.charts.contains(&Chart::Hist), "the user's choice comes back");
    assert!(page
        .update(Event::Mode("simple".into()))
        .iter()
        .any(|e| matches!(e, Effect::View(ViewEffect::ShowStatus))));
    assert_eq!(page.mode, ViewMode::Full);
}

#[test]
fn the_view_is_in_share_links_and_survives_a_reload() {
    let (mut page, _) = Page::open("", now).unwrap();
    page.update(Event::Mode("basics".into()));
    let link = page.address();
    assert_eq!(ShareState::from_fragment(&link).unwrap().unwrap().view, ViewMode::Basics);
    let (reloaded, _) = Page::open(&link, now).unwrap();
    assert_eq!(reloaded.mode, ViewMode::Basics);
    assert_eq!(reloaded.display.charts, BASICS_CHARTS.into_iter().collect());
    assert_eq!(shown_sliders(&reloaded), BASICS_CONTROLS.to_vec());
}
