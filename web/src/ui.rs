//! Builds the control panel's DOM from `controls::SLIDERS` (one source for ranges and labels):
//! for each a label, a range slider, a typed number entry and a message slot.
use crate::controls::{self, Slider, Values, SLIDERS, STEPPERS, TIERS};
use crate::dom::{append, by_id, element, input, select};

/// Ids of a slider's elements.
pub fn range_id(id: &str) -> String {
    format!("range-{id}")
}
pub fn number_id(id: &str) -> String {
    format!("in-{id}")
}
pub fn message_id(id: &str) -> String {
    format!("msg-{id}")
}

/// Fills `#sliders` and the selects; safe to call once at start.
pub fn build(presets: &[&str]) {
    if let Some(parent) = by_id("sliders") {
        for s in SLIDERS {
            if let Some(row) = slider_row(s) {
                append(&parent, &row);
            }
        }
    }
    fill_select("preset", presets);
    fill_select("tier", TIERS);
    fill_select("stepper", STEPPERS);
    fill_select("far-field", crate::fidelity::FAR_FIELDS);
    fill_select("cutoff", crate::fidelity::CUTOFFS);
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
    let row = element("div", &[("class", "ctl")], None)?;
    let (rid, nid, mid) = (range_id(s.id), number_id(s.id), message_id(s.id));
    let label = element("label", &[("for", &nid), ("title", s.help)], Some(s.label))?;
    let scale = if s.log { " (log)" } else { "" };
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
    let step = if s.integer { "1" } else { "any" };
    let number = element(
        "input",
        &[
            ("type", "number"),
            ("id", &nid),
            ("step", step),
            ("min", &controls::fmt(s.min)),
            ("max", &controls::fmt(s.max)),
            ("aria-describedby", &mid),
            ("title", s.help),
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
pub fn show_values(values: &Values, except: Option<&str>) {
    for s in SLIDERS {
        let Some(&v) = values.get(s.id) else { continue };
        if let Some(r) = input(&range_id(s.id)) {
            r.set_value(&s.to_position(v).to_string());
        }
        if except != Some(s.id) {
            if let Some(n) = input(&number_id(s.id)) {
                n.set_value(&controls::fmt(v));
            }
        }
    }
}

/// Shows a message beside a control ("" clears it).
pub fn show_message(id: &str, text: &str) {
    crate::dom::set_text(&message_id(id), text);
    if let Some(n) = input(&number_id(id)) {
        let _ =
            if text.is_empty() { n.remove_attribute("aria-invalid") } else { n.set_attribute("aria-invalid", "true") };
    }
}

pub fn set_select(id: &str, value: &str) {
    if let Some(s) = select(id) {
        s.set_value(value);
    }
}
