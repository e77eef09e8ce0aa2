//! Prepared starts: a preset's bed run ahead (settled on the distributor, or bubbling, slugging
//! or spouting already) and shipped as data in `assets/states/` (registered by build.rs), so that
//! a scene can begin on its phenomenon: `"mobile": {"prepared": NAME}`. Each file records the
//! command that made it (`stokesbed prepare`), so it is remade when the physics changes, and the
//! preset, cell and sphere counts it fits; one that no longer fits is refused by name.
use super::*;

include!(concat!(env!("OUT_DIR"), "/prepared.rs"));

/// Version of the prepared-state format; a file of another is refused.
pub const STATE_SCHEMA: u32 = 1;

/// One prepared start: the spheres of a run of `preset` at time `time`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreparedState {
    pub schema: u32,
    pub name: String,
    /// The command, run from the repository's root, that remakes this file.
    pub command: String,
    /// The preset it was run from and what it had then: the cell, the mobile and fixed counts.
    pub preset: String,
    pub cell: [f64; 3],
    pub mobile: usize,
    pub fixed: usize,
    /// The time the preparing run reached (a/u_t). A scene started from it counts from 0.
    pub time: f64,
    pub positions: Vec<[f64; 2]>,
    pub velocities: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<Vec<f64>>,
}

impl PreparedState {
    /// The shipped prepared start `name`, read and checked against its preset.
    pub fn find(name: &str) -> Result<PreparedState> {
        PreparedState::shipped(name).cloned()
    }

    /// The shipped prepared start `name`, checked against its preset; each file is read once per
    /// process (scenes naming one are validated and counted on every change of the page's
    /// settings).
    pub fn shipped(name: &str) -> Result<&'static PreparedState> {
        static READ: std::sync::OnceLock<Vec<Result<PreparedState>>> = std::sync::OnceLock::new();
        let read = READ.get_or_init(|| PREPARED.iter().map(|(n, text)| PreparedState::parse(n, text)).collect());
        let Some(k) = PREPARED.iter().position(|(n, _)| *n == name) else {
            let names: Vec<_> = PREPARED.iter().map(|(n, _)| *n).collect();
            let why = format!("no prepared start {name:?}; there are: {}", names.join(", "));
            return Err(Error::invalid("mobile.prepared", why));
        };
        let state = read[k].as_ref().map_err(Clone::clone)?;
        state.check_fits_preset()?;
        Ok(state)
    }

    /// Reads a prepared state's text: its schema first (a file of another schema is refused
    /// before its fields are read), then its fields and their lengths.
    pub fn parse(name: &str, text: &str) -> Result<PreparedState> {
        let field = "mobile.prepared";
        let refuse = |why: String| Error::invalid(field, format!("prepared start {name:?} {why}"));
        let doc: serde_json::Value = serde_json::from_str(text).map_err(|e| refuse(format!("is not JSON: {e}")))?;
        let schema = doc.get("schema").and_then(|s| s.as_u64());
        if schema != Some(STATE_SCHEMA as u64) {
            let found = schema.map_or("none".to_string(), |s| s.to_string());
            return Err(refuse(format!("has schema {found}, this build reads {STATE_SCHEMA}: remake it")));
        }
        let state: PreparedState = serde_json::from_value(doc).map_err(|e| refuse(e.to_string()))?;
        let n = state.positions.len();
        if state.name != name || n != state.mobile || state.velocities.len() != n {
            return Err(refuse(format!(
                "is inconsistent: named {:?}, {} mobile spheres recorded, {n} positions, {} velocities",
                state.name,
                state.mobile,
                state.velocities.len()
            )));
        }
        if state.omega.as_ref().is_some_and(|w| w.len() != n) {
            return Err(refuse("needs one angular velocity per sphere".into()));
        }
        Ok(state)
    }

    /// Refuses the state when its preset now has another cell, sphere count or distributor.
    pub fn check_fits_preset(&self) -> Result<()> {
        // The preset as written, not validated: a preset that starts from a state (this one
        // even) fits whatever that state holds.
        let preset: Scene = serde_json::from_str(super::preset_json(&self.preset)?)
            .map_err(|e| Error::invalid("scene", format!("preset {}: {e}", self.preset)))?;
        let count = match preset.mobile {
            Mobile::Prepared(_) => self.mobile,
            _ => preset.mobile_count(),
        };
        if preset.cell != self.cell || count != self.mobile || preset.fixed.len() != self.fixed {
            return Err(Error::invalid(
                "mobile.prepared",
                format!(
                    "prepared start {:?} no longer fits preset {}: it has cell {:?}, {} mobile and {} fixed \
                     spheres, the preset {:?}, {count} and {}; remake it: {}",
                    self.name,
                    self.preset,
                    self.cell,
                    self.mobile,
                    self.fixed,
                    preset.cell,
                    preset.fixed.len(),
                    self.command
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a scene whose cell or distributor differs from the state's.
    pub fn check_scene(&self, scene: &Scene) -> Result<()> {
        if scene.cell != self.cell || scene.fixed.len() != self.fixed {
            return Err(Error::invalid(
                "mobile.prepared",
                format!(
                    "prepared start {:?} has cell {:?} and {} fixed spheres; this scene has {:?} and {}",
                    self.name,
                    self.cell,
                    self.fixed,
                    scene.cell,
                    scene.fixed.len()
                ),
            ));
        }
        Ok(())
    }

    /// The state of `sim` (a run of `preset`), to be saved as `name`.
    pub fn of(sim: &crate::Simulation, preset: &str, name: &str, command: &str) -> PreparedState {
        let scene = sim.scene();
        PreparedState {
            schema: STATE_SCHEMA,
            name: name.to_string(),
            command: command.to_string(),
            preset: preset.to_string(),
            cell: scene.cell,
            mobile: sim.positions().len(),
            fixed: scene.fixed.len(),
            time: sim.time(),
            positions: sim.positions().to_vec(),
            velocities: sim.velocities().to_vec(),
            omega: scene.fidelity.rotation.then(|| sim.omega().to_vec()),
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a prepared state always serialises")
    }
}
