//! Exports and share links: what a snapshot of the worker's state is for (a scene file, the
//! share box, the address bar), and the link of the run.
use crate::page::ids::Export;
use crate::page::share::ShareState;
use crate::page::ShellEffect;
use crate::page::ViewEffect;
use crate::page::{Download, Effect, Page};
use crate::shared::protocol::ToWorker;
use stokesbed::Scene;

/// Why a snapshot was asked for; answers come back in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(in crate::page) enum SnapshotFor {
    Export,
    Share,
    Url,
}

impl Page {
    pub(in crate::page) fn on_export(&mut self, kind: Export, out: &mut Vec<Effect>) {
        let name = &self.scene.name;
        let download = match kind {
            Export::Scene => return self.ask_snapshot(SnapshotFor::Export, out),
            Export::Map => return self.export_map(out),
            Export::Csv => {
                Download::Text { name: format!("{name}-series.csv"), mime: "text/csv", text: self.history.csv() }
            }
            Export::Cell => Download::Cell { name: format!("{name}-cell.png") },
            Export::Clip => return self.on_clip(out),
            Export::Summary => self.summary(),
            Export::Plots => Download::Plots {
                name: format!("{name}-plots.png"),
                charts: self.display.charts.iter().copied().collect(),
            },
        };
        out.push(Effect::Shell(ShellEffect::Download(download)));
        self.notify(format!("exported the {}", kind.name()), out);
    }

    pub(in crate::page) fn ask_snapshot(&mut self, purpose: SnapshotFor, out: &mut Vec<Effect>) {
        self.snapshots.push_back((purpose, self.generation));
        self.snapshot_asked_at = (self.clock)();
        out.push(Effect::Shell(ShellEffect::Post(ToWorker::Snapshot)));
    }

    pub(in crate::page) fn on_snapshot(&mut self, t: f64, scene: Scene, out: &mut Vec<Effect>) {
        let Some((purpose, generation)) = self.snapshots.pop_front() else { return };
        if purpose == SnapshotFor::Export {
            let name = format!("{}-t{}.json", scene.name, crate::page::controls::fmt(t));
            out.push(Effect::Shell(ShellEffect::Download(Download::Text {
                name: name.clone(),
                mime: "application/json",
                text: scene.to_json(),
            })));
            return self.notify(format!("exported {name}"), out);
        }
        if generation != self.generation {
            return; // asked for before a restart: the state of a run that is gone
        }
        self.resume = Some(scene);
        let fragment = crate::page::profile::join(&self.fragment(), self.display.projector);
        out.push(Effect::Shell(ShellEffect::SetUrl(self.address())));
        if purpose == SnapshotFor::Share {
            out.push(Effect::View(ViewEffect::ShowShareLink(fragment)));
            self.notify(format!("share link below: it resumes the run at t = {}", crate::page::controls::fmt(t)), out);
        }
    }

    /// The run as the page last knew it exactly: its scene (every applied parameter) with the
    /// mobile spheres and the clock of the last snapshot of this run, or its start.
    pub fn last_good_state(&self) -> Scene {
        let mut scene = self.scene.clone();
        if let Some(state) = &self.resume {
            scene.mobile = state.mobile.clone();
            scene.time = state.time;
        }
        scene
    }

    /// The share link of the run: the page's scene (every applied parameter), with the mobile
    /// spheres and the clock of the last snapshot of this run when there is one.
    pub fn fragment(&self) -> String {
        let compare = self.compare.as_ref().map(|c| c.spec.clone());
        // A comparison's link holds the configuration both runs start from.
        let scene = if compare.is_some() { self.scene.clone() } else { self.last_good_state() };
        let state = ShareState::new(scene, !self.running, self.steps_per_frame);
        ShareState { view: self.mode, compare, ..state }.to_fragment()
    }
}
