//! Lessons: short guided sequences for a class, as data (assets/lessons/*.json, registered by
//! build.rs). A lesson is a title, an introduction and steps; a step loads a preset and/or
//! changes sliders, says what to look for, may ask a question with its answer behind a click,
//! and names the sliders and plots it shows and the view (Basics or Full). Everything is checked
//! when read, each error naming the lesson, the step and the field. The page walks them
//! (state.rs); this file has no DOM.
use crate::page::controls::{self, Change, Control, Values};
use crate::page::ids::Chart;
use serde::Deserialize;
use stokesbed::scene::Mobile;
use stokesbed::Scene;

include!(concat!(env!("OUT_DIR"), "/lessons.rs"));

stokesbed::closed_names! {
    /// How much of the page shows: Basics (the cell, play/step/reset, St, u*, the preset and two
    /// plots) or Full (every control and panel).
    #[derive(Default)]
    pub enum ViewMode("the view") {
        Basics = "basics",
        #[default]
        Full = "full",
    }
}

/// The sliders of the Basics view outside a lesson.
pub const BASICS_CONTROLS: [Control; 2] = [Control::St, Control::U];
/// The plots of the Basics view outside a lesson.
pub const BASICS_CHARTS: [Chart; 2] = [Chart::Com, Chart::Ke];
/// Most steps in a lesson and longest text of a step (characters): bounds what a file may hold.
pub const MAX_STEPS: usize = 20;
pub const MAX_TEXT: usize = 1200;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LessonFile {
    title: String,
    /// Position in the lesson menu.
    order: u32,
    intro: String,
    steps: Vec<StepFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    title: String,
    #[serde(default)]
    preset: Option<String>,
    /// A prepared start by name (assets/states/): the step starts from it.
    #[serde(default)]
    start: Option<String>,
    /// Slider values, in order (serde names of `Control`).
    #[serde(default)]
    set: Vec<(Control, f64)>,
    text: String,
    #[serde(default)]
    question: Option<String>,
    #[serde(default)]
    answer: Option<String>,
    controls: Vec<Control>,
    plots: Vec<Chart>,
    view: ViewMode,
    expect: Expect,
}

/// One step of a lesson.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub title: String,
    /// Loads this preset (a restart) before `set`.
    pub preset: Option<String>,
    /// Starts from this prepared state (a restart, by its link and by Next alike), after
    /// `preset` and before `set`; later steps opened by their link start from it too.
    pub start: Option<String>,
    pub set: Vec<(Control, f64)>,
    /// What to look for.
    pub text: String,
    /// A question and its answer.
    pub question: Option<(String, String)>,
    /// The sliders shown, in the panel's order; the others are hidden.
    pub controls: Vec<Control>,
    /// The plots shown.
    pub plots: Vec<Chart>,
    pub view: ViewMode,
    /// What the page shows once the step opens: checked by web/tests/lesson_claims.rs.
    pub expect: Expect,
}

/// A lesson, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Lesson {
    /// The file's stem: `#lesson=NAME`.
    pub name: String,
    pub title: String,
    pub order: u32,
    pub intro: String,
    pub steps: Vec<Step>,
}

impl Lesson {
    /// Reads and checks one lesson file: every preset exists, every slider value is in range
    /// and applies to the scene of the steps before it, the first step loads a preset.
    pub fn parse(name: &str, text: &str) -> Result<Lesson, String> {
        let at = |what: &str| format!("lesson {name}: {what}");
        let file: LessonFile = serde_json::from_str(text).map_err(|e| at(&e.to_string()))?;
        if file.steps.is_empty() || file.steps.len() > MAX_STEPS {
            return Err(at(&format!("has {} steps (1 to {MAX_STEPS})", file.steps.len())));
        }
        if file.steps[0].preset.is_none() {
            return Err(at("step 1 must load a preset"));
        }
        let steps = file
            .steps
            .into_iter()
            .enumerate()
            .map(|(k, s)| {
                let at = |what: &str| at(&format!("step {}: {what}", k + 1));
                if s.text.trim().is_empty() || s.text.len() > MAX_TEXT {
                    return Err(at(&format!("text must have 1 to {MAX_TEXT} characters")));
                }
                let question = match (s.question, s.answer) {
                    (Some(q), Some(a)) if !q.trim().is_empty() && !a.trim().is_empty() => Some((q, a)),
                    (None, None) => None,
                    _ => return Err(at("a question needs an answer, and an answer a question")),
                };
                if s.controls.iter().any(|c| controls::slider(*c).is_none()) {
                    return Err(at("controls names a control without a slider"));
                }
                if s.plots.is_empty() {
                    return Err(at("plots must name at least one plot"));
                }
                let mut controls = s.controls;
                controls.sort();
                if s.expect.regime.is_empty() {
                    return Err(at("expect.regime must name at least one regime"));
                }
                let preset = s.preset;
                Ok(Step {
                    title: s.title,
                    preset,
                    start: s.start,
                    expect: s.expect,
                    set: s.set,
                    text: s.text,
                    question,
                    controls,
                    plots: s.plots,
                    view: s.view,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let lesson = Lesson { name: name.to_string(), title: file.title, order: file.order, intro: file.intro, steps };
        for k in 0..lesson.steps.len() {
            lesson.scene_at(k).map_err(|e| at(&format!("step {}: {e}", k + 1)))?;
        }
        Ok(lesson)
    }

    /// The scene of step `k` (0-based): the last preset loaded at or before it, started from the
    /// last prepared start named since, with every slider value set since, in order.
    pub fn scene_at(&self, k: usize) -> Result<Scene, String> {
        let mut scene: Option<Scene> = None;
        for step in self.steps.iter().take(k + 1) {
            if let Some(p) = &step.preset {
                scene = Some(Scene::preset(p).map_err(|e| e.to_string())?);
            }
            if let (Some(name), Some(s)) = (&step.start, &mut scene) {
                s.mobile = Mobile::Prepared(name.clone());
                s.time = 0.0;
                s.validate().map_err(|e| e.to_string())?;
            }
            let current = scene.take().ok_or("no preset loaded")?;
            scene = Some(apply_sets(current, &step.set)?.0);
        }
        scene.ok_or_else(|| format!("there is no step {}", k + 1))
    }

    /// Every shipped lesson, in menu order.
    pub fn all() -> Result<Vec<Lesson>, String> {
        let mut all =
            LESSON_FILES.iter().map(|(name, text)| Lesson::parse(name, text)).collect::<Result<Vec<_>, _>>()?;
        all.sort_by_key(|l| (l.order, l.name.clone()));
        Ok(all)
    }

    /// The shipped lesson `name`, or an error listing the names.
    pub fn find(name: &str) -> Result<Lesson, String> {
        let all = Lesson::all()?;
        let names: Vec<&str> = all.iter().map(|l| l.name.as_str()).collect();
        let list = names.join(", ");
        all.iter()
            .find(|l| l.name == name)
            .cloned()
            .ok_or_else(|| format!("there is no lesson {name:?} (lessons: {list})"))
    }
}

/// Applies slider values to `scene` in order, as the sliders would; returns the scene and
/// whether any of them needs a restart (a new configuration).
pub fn apply_sets(mut scene: Scene, set: &[(Control, f64)]) -> Result<(Scene, bool), String> {
    let mut restart = false;
    let mut values: Values = controls::values_of(&scene, &Values::new(), 1);
    for &(control, value) in set {
        scene =
            match controls::apply(control, value, &scene, &values).map_err(|e| format!("{}: {e}", control.name()))? {
                Change::Live { scene, .. } => scene,
                Change::Restart { scene, .. } => {
                    restart = true;
                    scene
                }
                Change::Budget(_) => scene,
            };
        values = controls::values_of(&scene, &values, 1);
        values.insert(control, value);
    }
    Ok((scene, restart))
}

/// A lesson link's fragment, `#lesson=NAME&step=K` (K from 1).
pub fn fragment(name: &str, step: usize) -> String {
    format!("#lesson={name}&step={}", step + 1)
}

/// Reads `#lesson=NAME&step=K` (K from 1; step 1 when absent): `Ok(None)` for other fragments.
pub fn parse_fragment(fragment: &str) -> Result<Option<(String, usize)>, String> {
    let Some(rest) = fragment.strip_prefix("#lesson=") else { return Ok(None) };
    let (name, step) = match rest.split_once('&') {
        Some((name, tail)) => {
            let k =
                tail.strip_prefix("step=").ok_or_else(|| format!("a lesson link ends with &step=K, got {tail:?}"))?;
            let k: usize = k.parse().map_err(|_| format!("the lesson step must be a number from 1, got {k:?}"))?;
            (name, k)
        }
        None => (rest, 1),
    };
    if step == 0 {
        return Err("lesson steps count from 1".into());
    }
    Ok(Some((name.to_string(), step - 1)))
}

mod claims;
mod state;
pub use claims::{measure, Expect, Trend};
pub use state::{Layout, LessonEvent, LessonState, LessonText};
