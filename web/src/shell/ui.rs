//! Builds the control panel's DOM from `controls::SLIDERS` (one source for ranges and labels):
//! for each a label, a range slider, a typed number entry and a message slot.
use crate::page::controls::{self, Control, Slider, Values, SLIDERS};
use crate::page::ids::{self, Choice};
use crate::shell::dom::{append, by_id, element, input, select};

/// Fills `#sliders`, the selects and the lesson menu (value: the lesson's name); safe to call
/// once at start.
pub fn build(presets: &[&str], lessons: &[(&str, &str)]) {
    if let Some(menu) = by_id(ids::LESSON_MENU) {
        for (name, title) in lessons {
            if let Some(opt) = element("option", &[("value", name)], Some(title)) {
                append(&menu, &opt);
            }
        }
    }
    if let Some(parent) = by_id(ids::SLIDERS) {
        for s in SLIDERS {
            if let Some(row) = slider_row(s) {
                append(&parent, &row);
            }
        }
    }
    fill_select(ids::PRESET, presets);
    for choice in Choice::ALL {
        fill_select(choice.name(), controls::options(choice));
    }
}

fn fill_select(id: &str, options: &[&str]) {
    let Some(sel) = by_id(id) else { return };
    for o in options {
        if let Some(opt) = element("option", &[("value", o)], Some(o)) {
            append(&sel, &opt);
        }
    }
}

fn slider_row(s: &Slider) -> Option<web_sys::Element> {
    let name = s.id.name();
    let row = element("div", &[("class", "ctl"), ("id", &ids::row(name))], None)?;
    let (rid, nid, mid) = (ids::range(name), ids::number(name), ids::message(name));
    let label = element("label", &[("for", &nid), ("title", s.parameter.help)], Some(s.label))?;
    let scale = if s.parameter.log { " (log)" } else { "" };
    let range = element(
        "input",
        &[
            ("type", "range"),
            ("id", &rid),
            ("min", "0"),
            ("max", "1000"),
            ("step", "1"),
            ("aria-label", &format!("{} slider{scale}", s.label)),
            ("aria-describedby", &mid),
        ],
        None,
    )?;
    let step = if s.parameter.integer { "1" } else { "any" };
    let number = element(
        "input",
        &[
            ("type", "number"),
            ("id", &nid),
            ("step", step),
            ("min", &controls::fmt(s.parameter.min)),
            ("max", &controls::fmt(s.parameter.max)),
            ("aria-describedby", &mid),
            ("title", s.parameter.help),
        ],
        None,
    )?;
    let msg = element("span", &[("class", "msg"), ("id", &mid), ("aria-live", "polite")], None)?;
    for child in [&label, &range, &number, &msg] {
        append(&row, child);
    }
    Some(row)
}

/// Shows `values` in the sliders and number entries (not the one the user is typing in).
pub fn show_values(values: &Values, except: Option<Control>) {
    for s in SLIDERS {
        let Some(&v) = values.get(&s.id) else { continue };
        if let Some(r) = input(&ids::range(s.id.name())) {
            r.set_value(&s.to_position(v).to_string());
        }
        if except != Some(s.id) {
            if let Some(n) = input(&ids::number(s.id.name())) {
                n.set_value(&controls::fmt(v));
            }
        }
    }
}

/// Shows a message beside a control or panel ("" clears it).
pub fn show_message(slot: &str, text: &str) {
    crate::shell::dom::set_text(&ids::message(slot), text);
    if let Some(n) = input(&ids::number(slot)) {
        let _ =
            if text.is_empty() { n.remove_attribute("aria-invalid") } else { n.set_attribute("aria-invalid", "true") };
    }
}

pub fn set_select(id: &str, value: &str) {
    if let Some(s) = select(id) {
        s.set_value(value);
    }
}
