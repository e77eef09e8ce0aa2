//! Writes the DOM from a `&Page`, one view effect at a time (wasm only). Reads nothing but the
//! page (and, for the units panel, its own inputs).
use crate::page::controls::{self, fmt, SLIDERS};
use crate::page::ids::{self, Choice};
use crate::page::units::Physical;
use crate::page::{Page, ViewEffect};
use crate::shell::dom::{self, by_id, input, set_text};
use crate::shell::{plots, ui};
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

/// Carries out one view effect (the shell's own are shell/effects.rs's).
pub fn show(page: &Page, effect: &ViewEffect) {
    match effect {
        ViewEffect::DrawCell => plots::draw_cell(page),
        ViewEffect::DrawCharts => plots::draw_charts(page),
        ViewEffect::ShowStatus => set_text(ids::STATUS, &page.status_text()),
        ViewEffect::ShowRegime => show_regime(page),
        ViewEffect::ShowMap => crate::shell::map_view::show(page),
        ViewEffect::ShowRun => show_run(page),
        ViewEffect::ShowScene => show_scene(page),
        ViewEffect::ShowValues { except } => ui::show_values(&page.values, *except),
        ViewEffect::ShowNumber { control, value } => {
            if let Some(n) = input(&ids::number(control.name())) {
                n.set_value(&fmt(*value));
            }
        }
        ViewEffect::Message { slot, text } => ui::show_message(slot, text),
        ViewEffect::AskRestart(text) => {
            set_text(ids::CONFIRM_TEXT, text);
            dom::set_hidden(ids::CONFIRM, false);
            if let Some(b) = by_id(ids::CONFIRM_YES).and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok()) {
                let _ = b.focus();
            }
        }
        ViewEffect::CloseConfirm => dom::set_hidden(ids::CONFIRM, true),
        ViewEffect::ShowFidelity => show_fidelity(page),
        ViewEffect::ShowCosts => set_text(ids::COST_OUT, &page.costs_text()),
        ViewEffect::ShowBench => set_text(ids::BENCH_OUT, &page.bench_text()),
        ViewEffect::ShowLesson => show_lesson(page),
        ViewEffect::ShowReplay => show_replay(page),
        ViewEffect::ShowCompare => show_compare(page),
        ViewEffect::ShowRecording => {
            let label = if page.recording { "Stop and save clip" } else { "Record clip" };
            set_text(&ids::Export::Clip.button(), label);
        }
        ViewEffect::ShowLayout => show_layout(page),
        ViewEffect::ShowChart(chart, shown) => dom::set_hidden(&chart.figure(), !shown),
        ViewEffect::ResizeCharts(large) => resize_charts(*large, page.display.projector),
        ViewEffect::Profile(on) => {
            show_profile(*on);
            resize_charts(page.display.large, *on);
        }
        ViewEffect::ShowShareLink(fragment) => {
            let base = web_sys::window().and_then(|w| w.location().href().ok()).unwrap_or_default();
            let base = base.split('#').next().unwrap_or_default().to_string();
            if let Some(i) = input(ids::SHARE_URL) {
                i.set_value(&format!("{base}{fragment}"));
                i.select();
            }
        }
    }
}

/// The lesson panel, hidden without a lesson; the menu follows.
fn show_lesson(page: &Page) {
    let text = page.lesson_text();
    dom::set_hidden(ids::LESSON_PANEL, text.is_none());
    ui::set_select(ids::LESSON_MENU, page.lesson.as_ref().map_or("", |l| l.lesson.name.as_str()));
    let Some(t) = text else { return };
    set_text(ids::LESSON_TITLE, &t.title);
    set_text(ids::LESSON_INTRO, &t.intro);
    dom::set_hidden(ids::LESSON_INTRO, t.intro.is_empty());
    set_text(ids::LESSON_STEP, &t.position);
    set_text(ids::LESSON, &t.text);
    set_text(ids::LESSON_QUESTION, t.question.as_deref().unwrap_or(""));
    dom::set_hidden(ids::LESSON_QUESTION, t.question.is_none());
    dom::set_hidden(ids::LESSON_SHOW_ANSWER, t.question.is_none() || t.answer.is_some());
    set_text(ids::LESSON_ANSWER, t.answer.as_deref().unwrap_or(""));
    dom::set_hidden(ids::LESSON_ANSWER, t.answer.is_none());
    dom::set_disabled(ids::LESSON_BACK, t.first);
    dom::set_disabled(ids::LESSON_NEXT, t.last);
}

/// Shows and hides the sliders and the Full-only panels (`Page::layout`).
fn show_layout(page: &Page) {
    let layout = page.layout();
    for (control, shown) in layout.sliders {
        dom::set_hidden(&ids::row(control.name()), !shown);
    }
    for (id, shown) in layout.panels {
        dom::set_hidden(id, !shown);
    }
    ui::set_select(ids::VIEW_MODE, if page.mode == crate::page::lesson::ViewMode::Basics { "basics" } else { "full" });
    if let Some(body) = dom::document().and_then(|d| d.body()) {
        let _ = body.class_list().toggle_with_force("basics", page.mode == crate::page::lesson::ViewMode::Basics);
    }
}

/// The badge's words, its edge in the label's colour (the strip's colours under h(t)).
fn show_regime(page: &Page) {
    set_text(ids::REGIME, &page.regimes.badge());
    let colour = page.regimes.latest().map_or("#ccc".to_string(), |w| {
        let [r, g, b] = w.label.rgb();
        format!("rgb({r}, {g}, {b})")
    });
    if let Some(e) = by_id(ids::REGIME) {
        let _ = e.set_attribute("style", &format!("border-left-color: {colour}"));
    }
}

fn show_run(page: &Page) {
    if let Some(b) = by_id(ids::PLAY) {
        if b.text_content().as_deref() != Some(page.play_label()) {
            b.set_text_content(Some(page.play_label()));
        }
    }
    set_text(ids::PARAMS, &page.params_text());
    set_text(ids::PERF, &page.perf_text());
    show_replay(page);
    if page.compare.is_some() {
        show_compare(page);
    }
}

/// Run B's cell and the caption over both cells, shown while comparing.
fn show_compare(page: &Page) {
    let text = page.compare_text();
    dom::set_hidden(ids::CELL_B, text.is_none());
    dom::set_hidden(ids::COMPARE_CAPTION, text.is_none());
    set_text(ids::COMPARE_CAPTION, text.as_deref().unwrap_or(""));
    dom::set_disabled(ids::COMPARE_STOP, text.is_none());
    if let Some(body) = dom::document().and_then(|d| d.body()) {
        let _ = body.class_list().toggle_with_force("comparing", text.is_some());
    }
}

fn show_replay(page: &Page) {
    let (position, caption) = page.replay_text();
    if let Some(r) = input(ids::REPLAY) {
        r.set_value(&fmt(position));
    }
    set_text(ids::REPLAY_AT, &caption);
    dom::set_disabled(ids::RESUME_HERE, !page.scrubbing());
}

/// Shows the page's scene in every control.
fn show_scene(page: &Page) {
    let s = &page.scene;
    ui::show_values(&page.values, None);
    ui::set_select(Choice::Tier.name(), s.fidelity.hydrodynamics.name());
    ui::set_select(Choice::Stepper.name(), s.fidelity.stepper.name());
    ui::set_select(Choice::Solver.name(), s.fidelity.solver.name());
    ui::set_select(Choice::FarField.name(), &s.fidelity.far_field.label());
    ui::set_select(Choice::Cutoff.name(), &fmt(s.fidelity.lubrication_cutoff));
    ui::set_select(ids::PRESET, &s.name);
    for slider in SLIDERS {
        ui::show_message(slider.id.name(), "");
    }
    show_fidelity(page);
}

fn show_fidelity(page: &Page) {
    if let Some(b) = input(ids::Y_IMAGES) {
        b.set_checked(page.scene.cohesion.as_ref().is_some_and(|c| c.y_images));
        b.set_disabled(page.scene.cohesion.is_none());
    }
    if let Some(b) = input(ids::ROTATION) {
        b.set_checked(page.scene.fidelity.rotation);
    }
    let (text, warning) = page.fidelity_text();
    set_text(ids::FIDELITY_MEASURED, &text);
    set_text(ids::FIDELITY_WARNING, warning.as_deref().unwrap_or(""));
    dom::set_hidden(ids::FIDELITY_WARNING, warning.is_none());
}

/// The projector profile: `<html data-profile="projector">` (web/style.css reads it) and the
/// toggle's pressed state.
fn show_profile(on: bool) {
    if let Some(root) = dom::document().and_then(|d| d.document_element()) {
        let _ =
            if on { root.set_attribute("data-profile", "projector") } else { root.remove_attribute("data-profile") };
    }
    if let Some(b) = by_id(ids::PROJECTOR) {
        let _ = b.set_attribute("aria-pressed", if on { "true" } else { "false" });
    }
}

/// Large mode's class and button, and the plot canvases' own size (large in Large mode and in
/// the projector profile): CSS scaling would blur them on a projector.
fn resize_charts(large: bool, projector: bool) {
    if let Some(body) = dom::document().and_then(|d| d.body()) {
        let _ = body.class_list().toggle_with_force("large", large);
    }
    if let Some(b) = by_id(ids::LARGE) {
        let _ = b.set_attribute("aria-pressed", if large { "true" } else { "false" });
    }
    let (w, h) = if large || projector { (600, 380) } else { (290, 210) };
    for chart in ids::Chart::ALL {
        if let Some(c) = by_id(&chart.canvas()).and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok()) {
            c.set_width(w);
            c.set_height(h);
        }
    }
}

fn read_units() -> Result<Physical, String> {
    let get = |id: &str| -> f64 { input(id).map_or(f64::NAN, |i| i.value().trim().parse().unwrap_or(f64::NAN)) };
    let [a, rho_p, rho_f, mu, g, temperature] = ids::UNIT_INPUTS.map(get);
    let p = Physical { radius: a * 1e-6, rho_p, rho_f, mu, g, temperature };
    p.validate()?;
    Ok(p)
}

/// Recomputes the units panel (thesis §2.8); returns St, rounded for the slider, when valid.
pub fn show_units() -> Option<f64> {
    let flag = |text: &str, class: &str| {
        set_text(ids::UNITS_FLAG, text);
        if let Some(el) = by_id(ids::UNITS_FLAG) {
            let _ = el.set_attribute("class", class);
        }
    };
    match read_units().and_then(|p| p.derived()) {
        Ok(d) => {
            let [ut, rep, st, pe, tp] = ids::UNIT_OUTPUTS;
            set_text(ut, &format!("{:.3e} m/s", d.u_t));
            set_text(rep, &format!("{:.3e}", d.re_p));
            set_text(st, &format!("{:.3}", d.st));
            set_text(pe, &format!("{:.3e}", d.pe));
            set_text(tp, &format!("{:.3e} s", d.t_p));
            if d.outside_stokes {
                flag("⚠ Re_p ≳ 1: outside the Stokes regime the model assumes", "warn");
            } else {
                flag("Stokes regime (Re_p ≪ 1)", "ok");
            }
            Some(controls::round_sig(d.st, 3))
        }
        Err(e) => {
            flag(&e, "warn");
            None
        }
    }
}
