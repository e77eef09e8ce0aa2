//! Lessons and the view mode in the page: opening a lesson (menu or `#lesson=NAME&step=K`),
//! Next and Back, the answer behind a click, Basics or Full, and which sliders, plots and panels
//! show (`Page::layout`). The run and the shown sliders stay live throughout.
use crate::page::controls::{self, Change, Control, SLIDERS};
use crate::page::ids::{self, Chart};
use crate::page::lesson::{self, Lesson, ViewMode, BASICS_CHARTS, BASICS_CONTROLS};
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::page::{Effect, Page};
use crate::shared::protocol::ToWorker;
use std::collections::BTreeSet;
use stokesbed::Scene;

/// What the lesson panel's buttons and menu do.
#[derive(Clone, Debug, PartialEq)]
pub enum LessonEvent {
    /// The lesson menu: a lesson's name (empty: none).
    Open(String),
    Next,
    Back,
    ShowAnswer,
    Exit,
}

/// The lesson being followed.
#[derive(Clone, Debug, PartialEq)]
pub struct LessonState {
    pub lesson: Lesson,
    /// 0-based.
    pub step: usize,
    pub answer_shown: bool,
}

/// What shows: each slider's row and each Full-only panel, shown or not.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub sliders: Vec<(Control, bool)>,
    pub panels: Vec<(&'static str, bool)>,
}

impl Page {
    pub(in crate::page) fn on_lesson(&mut self, event: LessonEvent, out: &mut Vec<Effect>) {
        match event {
            LessonEvent::Open(name) if name.is_empty() => self.exit_lesson(out),
            LessonEvent::Open(name) => self.open_lesson(&name, 0, out),
            LessonEvent::Next => match &self.lesson {
                Some(l) if l.step + 1 < l.lesson.steps.len() => {
                    let k = l.step + 1;
                    self.enter_step(k, true, out)
                }
                Some(_) => self.notify("this is the lesson's last step", out),
                None => {}
            },
            LessonEvent::Back => match &self.lesson {
                Some(l) if l.step > 0 => {
                    let k = l.step - 1;
                    self.enter_step(k, false, out)
                }
                Some(_) => self.notify("this is the lesson's first step", out),
                None => {}
            },
            LessonEvent::ShowAnswer => {
                if let Some(l) = &mut self.lesson {
                    l.answer_shown = true;
                    out.push(Effect::View(ViewEffect::ShowLesson));
                }
            }
            LessonEvent::Exit => self.exit_lesson(out),
        }
    }

    /// Opens lesson `name` at step `k` (0-based; past the end: its last step).
    pub(in crate::page) fn open_lesson(&mut self, name: &str, k: usize, out: &mut Vec<Effect>) {
        match Lesson::find(name) {
            Ok(lesson) => {
                let k = k.min(lesson.steps.len() - 1);
                self.lesson = Some(LessonState { lesson, step: k, answer_shown: false });
                self.enter_step(k, false, out);
            }
            Err(e) => {
                out.push(Effect::View(ViewEffect::ShowLesson));
                self.notify(e, out)
            }
        }
    }

    /// Goes to step `k`. Moving on by one applies only that step's changes (live, the run goes
    /// on, unless it loads a preset or a prepared start or changes the configuration); any other
    /// move starts the step's scene afresh. The run plays.
    fn enter_step(&mut self, k: usize, onward: bool, out: &mut Vec<Effect>) {
        let Some(state) = &mut self.lesson else { return };
        state.step = k;
        state.answer_shown = false;
        let (lesson, step) = (state.lesson.clone(), state.lesson.steps[k].clone());
        let live = onward && step.preset.is_none() && step.start.is_none();
        let applied = match live {
            true => lesson::apply_sets(self.scene.clone(), &step.set).map(|(scene, restart)| (scene, !restart)),
            false => lesson.scene_at(k).map(|scene| (scene, false)),
        };
        match applied {
            Ok((_, true)) => self.set_live(&step.set, out),
            Ok((scene, false)) => {
                self.running = true;
                self.restart(scene, out);
            }
            Err(e) => return self.notify(format!("lesson {}: {e}", lesson.name), out),
        }
        self.show_step(out);
    }

    /// The step's view, plots, panel and link (its scene already runs).
    pub(in crate::page) fn show_step(&mut self, out: &mut Vec<Effect>) {
        let Some(state) = &self.lesson else { return };
        let (k, n, title) = (state.step, state.lesson.steps.len(), state.lesson.title.clone());
        let step = state.lesson.steps[k].clone();
        self.mode = step.view;
        self.show_charts(step.plots.iter().copied().collect(), out);
        out.extend([
            Effect::View(ViewEffect::ShowLesson),
            Effect::View(ViewEffect::ShowLayout),
            Effect::Shell(ShellEffect::SetUrl(self.address())),
        ]);
        self.notify(format!("lesson: {title}, step {} of {n}", k + 1), out);
    }

    /// A lesson link's lesson, step and scene, to open the page on (the worker then starts
    /// with the step's scene, not the default one first); `None` for anything else.
    pub(in crate::page) fn lesson_opening(
        link: &Result<Option<(String, usize)>, String>,
    ) -> Option<(LessonState, Scene)> {
        let Ok(Some((name, k))) = link else { return None };
        let lesson = Lesson::find(name).ok()?;
        let k = (*k).min(lesson.steps.len() - 1);
        let scene = lesson.scene_at(k).ok()?;
        Some((LessonState { lesson, step: k, answer_shown: false }, scene))
    }

    /// Slider values applied mid-run, as the sliders would (each checked: all are live here).
    fn set_live(&mut self, set: &[(Control, f64)], out: &mut Vec<Effect>) {
        for &(control, value) in set {
            if let Ok(Change::Live { key, value: json, scene }) =
                controls::apply(control, value, &self.scene, &self.values)
            {
                self.scene = scene;
                self.values.insert(control, value);
                out.push(Effect::Shell(ShellEffect::Post(ToWorker::Set { key, value: json })));
            }
        }
        self.values = controls::values_of(&self.scene, &self.values, self.steps_per_frame);
        out.push(Effect::View(ViewEffect::ShowScene));
    }

    fn exit_lesson(&mut self, out: &mut Vec<Effect>) {
        self.leave_lesson("left the lesson: the run goes on", out);
    }

    /// Ends the lesson, if one is open, saying `why`; back to the view's own plots and link.
    pub(in crate::page) fn leave_lesson(&mut self, why: &str, out: &mut Vec<Effect>) {
        if self.lesson.take().is_some() {
            self.notify(why, out);
        }
        self.show_mode_charts(out);
        out.extend([
            Effect::View(ViewEffect::ShowLesson),
            Effect::View(ViewEffect::ShowLayout),
            Effect::Shell(ShellEffect::SetUrl(self.address())),
        ]);
    }

    /// The plots of the view outside a lesson: Basics its two, Full the ones chosen before.
    fn show_mode_charts(&mut self, out: &mut Vec<Effect>) {
        let charts = match self.mode {
            ViewMode::Basics => BASICS_CHARTS.into_iter().collect(),
            ViewMode::Full => self.full_charts.clone(),
        };
        self.show_charts(charts, out);
    }

    /// The view select: Basics or Full. Outside a lesson, Basics shows its two plots and Full
    /// brings back the plots chosen before.
    pub(in crate::page) fn on_mode(&mut self, value: &str, out: &mut Vec<Effect>) {
        let mode = match ViewMode::parse(value) {
            Ok(m) => m,
            Err(e) => return self.notify(e.to_string(), out),
        };
        if mode != self.mode {
            self.set_mode(mode, out);
        }
    }

    /// Switches the view (and, outside a lesson, its plots).
    pub(in crate::page) fn set_mode(&mut self, mode: ViewMode, out: &mut Vec<Effect>) {
        self.mode = mode;
        if self.lesson.is_none() {
            self.show_mode_charts(out);
        }
        out.extend([Effect::View(ViewEffect::ShowLayout), Effect::Shell(ShellEffect::SetUrl(self.address()))]);
    }

    /// Shows exactly `charts`; the Full view's own choice is kept while Basics or a lesson
    /// decides.
    fn show_charts(&mut self, charts: BTreeSet<Chart>, out: &mut Vec<Effect>) {
        if self.lesson.is_none() && self.mode == ViewMode::Full {
            self.full_charts = charts.clone();
        }
        for chart in Chart::ALL {
            out.push(Effect::View(ViewEffect::ShowChart(chart, charts.contains(&chart))));
        }
        self.display.charts = charts;
        self.charts_dirty = true;
        self.request_draw(out);
    }

    /// The user ticked a plot: in Full outside a lesson it is the Full view's choice.
    pub(in crate::page) fn remember_charts(&mut self) {
        if self.lesson.is_none() && self.mode == ViewMode::Full {
            self.full_charts = self.display.charts.clone();
        }
    }

    /// Which sliders and panels show: a lesson's step names its sliders; Basics outside a
    /// lesson shows St and u*; Full all. Basics hides every panel of `ids::FULL_ONLY`.
    pub fn layout(&self) -> Layout {
        let shown: BTreeSet<Control> = match (&self.lesson, self.mode) {
            (Some(l), _) => l.lesson.steps[l.step].controls.iter().copied().collect(),
            (None, ViewMode::Basics) => BASICS_CONTROLS.into_iter().collect(),
            (None, ViewMode::Full) => SLIDERS.iter().map(|s| s.id).collect(),
        };
        Layout {
            sliders: SLIDERS.iter().map(|s| (s.id, shown.contains(&s.id))).collect(),
            panels: ids::FULL_ONLY.iter().map(|&id| (id, self.mode == ViewMode::Full)).collect(),
        }
    }

    /// The address bar's fragment: the lesson link while following one (a reload reopens the
    /// step), the run's share link otherwise.
    pub fn address(&self) -> String {
        let base = match &self.lesson {
            Some(l) => lesson::fragment(&l.lesson.name, l.step),
            None => self.fragment(),
        };
        crate::page::profile::join(&base, self.display.projector)
    }

    /// The lesson panel's texts: title, "step k of n: title", the step's text, the question and,
    /// once asked for, the answer.
    pub fn lesson_text(&self) -> Option<LessonText> {
        let l = self.lesson.as_ref()?;
        let step = &l.lesson.steps[l.step];
        Some(LessonText {
            title: l.lesson.title.clone(),
            intro: if l.step == 0 { l.lesson.intro.clone() } else { String::new() },
            position: format!("step {} of {}: {}", l.step + 1, l.lesson.steps.len(), step.title),
            text: step.text.clone(),
            question: step.question.as_ref().map(|(q, _)| q.clone()),
            answer: step.question.as_ref().filter(|_| l.answer_shown).map(|(_, a)| a.clone()),
            first: l.step == 0,
            last: l.step + 1 == l.lesson.steps.len(),
        })
    }
}

/// What the lesson panel shows.
#[derive(Clone, Debug, PartialEq)]
pub struct LessonText {
    pub title: String,
    /// The lesson's introduction, on its first step.
    pub intro: String,
    pub position: String,
    pub text: String,
    pub question: Option<String>,
    pub answer: Option<String>,
    pub first: bool,
    pub last: bool,
}
