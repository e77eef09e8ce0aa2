//! How the page's controls change the run: a live value becomes a `Set`, a new configuration
//! waits for the user's confirmation, the fidelity panel's selects and automatic choice.
use crate::page::controls::{self, Apply, Change, Control};
use crate::page::fidelity;
use crate::page::ids::Choice;
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::page::{Effect, Page, Pending};
use crate::shared::protocol::{Params, ToWorker};
use stokesbed::Scene;

impl Page {
    pub(in crate::page) fn on_slide(&mut self, control: Control, position: f64, released: bool, out: &mut Vec<Effect>) {
        let Some(slider) = controls::slider(control) else { return };
        let value = slider.from_position(position);
        out.push(Effect::View(ViewEffect::ShowNumber { control, value }));
        // A restart asks once, when the slider is let go; a live value follows the slider.
        if released || slider.apply != Apply::Restart {
            self.on_value(control, value, out);
        }
    }

    /// A new value for a control, checked against its range and the whole scene.
    pub(in crate::page) fn on_value(&mut self, control: Control, value: f64, out: &mut Vec<Effect>) {
        match controls::apply(control, value, &self.scene, &self.values) {
            Ok(change) => {
                out.push(Effect::View(ViewEffect::Message { slot: control.name(), text: String::new() }));
                self.apply_change(change, Some((control, value)), out);
            }
            Err(msg) => {
                out.push(Effect::View(ViewEffect::Message { slot: control.name(), text: msg.clone() }));
                out.push(Effect::View(ViewEffect::ShowValues { except: Some(control) }));
                self.notify(msg, out);
            }
        }
    }

    fn apply_change(&mut self, change: Change, control: Option<(Control, f64)>, out: &mut Vec<Effect>) {
        match change {
            Change::Live { key, value, scene } => {
                self.scene = scene;
                if let Some((c, v)) = control {
                    self.values.insert(c, v);
                    self.mirror_control(c, v, out);
                }
                out.push(Effect::Shell(ShellEffect::Post(ToWorker::Set { key, value })));
                self.error = None;
                self.notice = None;
                out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
                out.push(Effect::View(ViewEffect::ShowFidelity));
                // A stepper change may open the family's map made with that stepper.
                self.follow_family(out);
            }
            Change::Budget(n) => {
                self.steps_per_frame = n;
                self.values.insert(Control::Speed, n as f64);
                self.post_both(ToWorker::SetBudget { steps_per_frame: n }, out);
                out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
            }
            Change::Restart { scene, what } => {
                out.push(Effect::View(ViewEffect::AskRestart(format!(
                    "Changing {what} needs a new configuration. Restart the run?"
                ))));
                self.pending = Some(Pending { scene, control });
                self.notify(format!("changing {what} restarts the run: confirm or cancel"), out);
                return;
            }
        }
        out.push(Effect::View(ViewEffect::ShowStatus));
    }

    pub(in crate::page) fn on_confirm(&mut self, yes: bool, out: &mut Vec<Effect>) {
        out.push(Effect::View(ViewEffect::CloseConfirm));
        let Some(Pending { scene, control }) = self.pending.take() else { return };
        if yes {
            if let Some((c, v)) = control {
                self.values.insert(c, v);
            }
            let name = scene.name.clone();
            // A lesson's text is about its step's scene: another preset leaves it.
            let leaves = self.lesson.is_some() && name != self.scene.name;
            self.restart(scene, out);
            if leaves {
                self.leave_lesson(&format!("restarted: {name}, outside the lesson"), out);
            } else {
                self.notify(format!("restarted: {name}"), out);
            }
        } else {
            self.values = controls::values_of(&self.scene, &self.values, self.steps_per_frame);
            out.push(Effect::View(ViewEffect::ShowScene));
            self.notify("change cancelled", out);
        }
    }

    pub(in crate::page) fn on_preset(&mut self, name: &str, out: &mut Vec<Effect>) {
        match Scene::preset(name) {
            Ok(scene) => self.apply_change(Change::Restart { scene, what: format!("the scene to {name}") }, None, out),
            Err(e) => self.notify(e.to_string(), out),
        }
    }

    pub(in crate::page) fn on_choice(&mut self, choice: Choice, value: &str, out: &mut Vec<Effect>) {
        match controls::apply_choice(choice, value, &self.scene) {
            Ok(change) => {
                self.apply_change(change, None, out);
                self.mirror_choice(choice, value, out);
            }
            Err(e) => {
                out.push(Effect::View(ViewEffect::ShowScene));
                self.notify(e, out);
            }
        }
    }

    pub(in crate::page) fn on_y_images(&mut self, on: bool, out: &mut Vec<Effect>) {
        let change = controls::apply_y_images(on, &self.scene);
        self.apply_checkbox(change, out);
    }

    pub(in crate::page) fn on_rotation(&mut self, on: bool, out: &mut Vec<Effect>) {
        let change = controls::apply_rotation(on, &self.scene);
        self.apply_checkbox(change, out);
    }

    /// A checkbox's change applied, or refused with the reason and the box shown as it was.
    fn apply_checkbox(&mut self, change: Result<Change, String>, out: &mut Vec<Effect>) {
        match change {
            Ok(change) => self.apply_change(change, None, out),
            Err(e) => {
                out.push(Effect::View(ViewEffect::ShowScene));
                self.notify(e, out);
            }
        }
    }

    /// "Choose": the cheapest studied setting within the error target, applied mid-run.
    pub(in crate::page) fn on_auto(&mut self, measure: &str, target: &str, out: &mut Vec<Effect>) {
        let chosen = (|| -> Result<(stokesbed::study::Setting, String), String> {
            let study = fidelity::study()?;
            let measure = fidelity::parse_measure(measure)?;
            let target: f64 =
                target.trim().parse().map_err(|_| format!("the error target must be a number, got {target:?}"))?;
            let row = fidelity::choose(study, measure, target)?;
            let error = row.error(measure).unwrap_or(f64::NAN);
            let why = format!(
                "chose “{}”: error {error:.3} ≤ {target}, {:.1} ms per t_p natively (the cheapest studied)",
                row.setting.label, row.ms_per_time
            );
            Ok((row.setting.clone(), why))
        })();
        let applied = chosen.and_then(|(setting, why)| {
            let json = serde_json::to_string(&setting.fidelity).map_err(|e| e.to_string())?;
            let dt = setting.dt.to_string();
            let scene = self
                .scene
                .with_set("fidelity", &json)
                .and_then(|s| s.with_set("dt", &dt))
                .map_err(|e| e.to_string())?;
            self.scene = scene;
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::Set { key: "fidelity".into(), value: json })));
            out.push(Effect::Shell(ShellEffect::Post(ToWorker::Set { key: "dt".into(), value: dt })));
            Ok(why)
        });
        match applied {
            Ok(why) => {
                self.values = controls::values_of(&self.scene, &self.values, self.steps_per_frame);
                out.push(Effect::View(ViewEffect::ShowScene));
                out.push(Effect::View(ViewEffect::Message { slot: "auto", text: String::new() }));
                out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
                self.notify(why, out);
            }
            Err(e) => {
                out.push(Effect::View(ViewEffect::Message { slot: "auto", text: e.clone() }));
                self.notify(e, out);
            }
        }
    }

    /// Takes the worker's applied parameters as the page's (after it refused a change).
    pub(in crate::page) fn sync_from_echo(&mut self, p: &Params) {
        let s = &mut self.scene;
        s.st = p.st;
        s.dt = p.dt;
        s.gas = p.gas;
        s.cohesion = p.cohesion.clone();
        s.fidelity.hydrodynamics = p.hydrodynamics;
        s.fidelity.stepper = p.stepper;
        s.fidelity.far_field = p.far_field;
        s.fidelity.lubrication_cutoff = p.lubrication_cutoff;
        self.values = controls::values_of(&self.scene, &self.values, self.steps_per_frame);
    }
}
