//! Regime maps in the page (no DOM): the shipped map of each preset family (assets/maps/, the
//! CLI's map.json), maps imported or made by a local sweep, where a scene sits on a map, the cell
//! under a pointer, the grid of "Explore around here", and the fluidization curve read from a
//! map (docs/MODEL.md §Fluidization curve).
use std::sync::OnceLock;
use stokesbed::parameters::{self, fmt, Parameter};
use stokesbed::sweep::{json_value, Axis, MapPoint};
use stokesbed::Scene;

/// A shipped map: its family, the presets that open it, and map.json (which records the preset
/// its sweep ran and the `--set`s every point shared, `stokesbed map`).
pub struct Family {
    pub name: &'static str,
    pub presets: &'static [&'static str],
    json: &'static str,
}

/// The shipped map NAME of `presets`: assets/maps/NAME/map.json, built in.
macro_rules! family {
    ($name:literal, $presets:expr) => {
        Family {
            name: $name,
            presets: $presets,
            json: include_str!(concat!("../../../assets/maps/", $name, "/map.json")),
        }
    };
}

/// Every shipped map (assets/maps/README.md gives their commands): each family's map made with
/// backward Euler (the presets' stepper) first, the one made with the thesis stepper beside it.
/// The bubbling map is the fallback of presets no family names: St and u* are in every scene.
pub const FAMILIES: [Family; 8] = [
    family!("bubbling", BUBBLING_PRESETS),
    family!("bubbling-thesis", BUBBLING_PRESETS),
    family!("slugging", &["slugging"]),
    family!("slugging-thesis", &["slugging"]),
    family!("spout", &["spouted-bed"]),
    family!("spout-thesis", &["spouted-bed"]),
    family!("cohesion", COHESION_PRESETS),
    family!("cohesion-thesis", COHESION_PRESETS),
];
const BUBBLING_PRESETS: &[&str] = &["bubbling", "channeling", "sedimentation"];
const COHESION_PRESETS: &[&str] = &["mixed-cohesive", "cohesive-sedimentation"];

impl Family {
    /// The scene the map's points are set on: the preset its sweep ran with the shared `--set`s,
    /// both read from map.json (once per family: `family_of` asks on every live change).
    pub fn base(&self) -> Result<Scene, String> {
        static BASES: OnceLock<Vec<Result<Scene, String>>> = OnceLock::new();
        let bases = BASES.get_or_init(|| FAMILIES.iter().map(Family::read_base).collect());
        match FAMILIES.iter().position(|f| f.name == self.name) {
            Some(i) => bases[i].clone(),
            None => self.read_base(),
        }
    }

    fn read_base(&self) -> Result<Scene, String> {
        let file: MapFile = serde_json::from_str(self.json).map_err(|e| format!("the {} map: {e}", self.name))?;
        let scene = file.scene.ok_or_else(|| format!("the {} map does not name its scene", self.name))?;
        let base = Scene::preset(&scene).map_err(|e| e.to_string())?;
        base.with_sets(&file.sets).map_err(|e| e.to_string())
    }
}

/// The map of a scene's family: of the families its preset opens, the one made with the scene's
/// stepper, else the first; the bubbling map when no family names the preset.
pub fn family_of(scene: &Scene) -> &'static Family {
    let mut opened = FAMILIES.iter().filter(|f| f.presets.contains(&scene.name.as_str())).peekable();
    let first = opened.peek().copied();
    opened
        .find(|f| f.base().is_ok_and(|b| b.fidelity.stepper == scene.fidelity.stepper))
        .or(first)
        .unwrap_or(&FAMILIES[0])
}

/// Most values per axis and points a map may have (an imported file is refused beyond them).
pub const MAX_AXIS_VALUES: usize = 64;
pub const MAX_POINTS: usize = MAX_AXIS_VALUES * MAX_AXIS_VALUES;

/// Where a map came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    Shipped(&'static str),
    /// A local sweep around a scene.
    Sweep,
    /// A file (its name).
    Imported(String),
}

/// A map of one or two axes: the CLI's map.json, and the scene its points are set on.
#[derive(Clone, Debug, PartialEq)]
pub struct RegimeMap {
    pub axes: Vec<Axis>,
    pub points: Vec<MapPoint>,
    pub source: Source,
    /// The scene a point is loaded onto (its `params` set on it).
    pub base: Scene,
}

/// map.json: the preset and shared `--set`s of its sweep (absent in a map made before they were
/// recorded), its axes and points.
#[derive(serde::Deserialize, serde::Serialize)]
struct MapFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    scene: Option<String>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    sets: Vec<(String, String)>,
    axes: Vec<Axis>,
    points: Vec<MapPoint>,
}

impl RegimeMap {
    /// The shipped map of a family (built into the page, so it always parses: a test reads all).
    pub fn shipped(family: &'static Family) -> Result<RegimeMap, String> {
        RegimeMap::parse(family.json, Source::Shipped(family.name), family.base()?)
    }

    /// A map.json (the CLI's `stokesbed map`, or an export of this page), checked: one or two
    /// axes of numbers, at most [`MAX_AXIS_VALUES`] values each, every key a scene key that
    /// `base` accepts with every value, and points only on the grid.
    pub fn parse(text: &str, source: Source, base: Scene) -> Result<RegimeMap, String> {
        let file: MapFile = serde_json::from_str(text).map_err(|e| format!("not a map.json: {e}"))?;
        if !(1..=2).contains(&file.axes.len()) {
            return Err(format!("a map has one or two axes; this one has {}", file.axes.len()));
        }
        if file.points.len() > MAX_POINTS {
            return Err(format!("{} points: at most {MAX_POINTS}", file.points.len()));
        }
        for axis in &file.axes {
            if axis.values.is_empty() || axis.values.len() > MAX_AXIS_VALUES {
                return Err(format!("axis {}: 1 to {MAX_AXIS_VALUES} values", axis.key));
            }
            for v in &axis.values {
                if v.parse::<f64>().is_err() {
                    return Err(format!("axis {}: {v:?} is not a number", axis.key));
                }
                base.with_set(&axis.key, v).map_err(|e| format!("axis {}: {e}", axis.key))?;
            }
        }
        let map = RegimeMap { axes: file.axes, points: file.points, source, base };
        if let Some(p) = map.points.iter().find(|p| map.cell_of(p).is_none()) {
            return Err(format!("a point off the axes: {:?}", p.params));
        }
        Ok(map)
    }

    /// map.json in the CLI's format.
    pub fn to_json(&self) -> String {
        let file = MapFile { scene: None, sets: Vec::new(), axes: self.axes.clone(), points: self.points.clone() };
        serde_json::to_string_pretty(&file).unwrap_or_default()
    }

    /// Cells along x (first axis) and y (second axis, 1 for a strip).
    pub fn size(&self) -> (usize, usize) {
        (self.axes[0].values.len(), self.axes.get(1).map_or(1, |a| a.values.len()))
    }

    /// The cell (i, j) of a point.
    pub fn cell_of(&self, p: &MapPoint) -> Option<(usize, usize)> {
        let index = |axis: &Axis| {
            let v = p.params.get(&axis.key)?;
            axis.values.iter().position(|s| json_value(s) == *v)
        };
        let i = index(&self.axes[0])?;
        let j = match self.axes.get(1) {
            Some(a) => index(a)?,
            None => 0,
        };
        Some((i, j))
    }

    /// The point in cell (i, j), if the map has one there.
    pub fn point(&self, i: usize, j: usize) -> Option<&MapPoint> {
        self.points.iter().find(|p| self.cell_of(p) == Some((i, j)))
    }

    /// The cell under a pointer at fractions (fx, fy) of the plot area, fy from the top.
    pub fn cell_at(&self, fx: f64, fy: f64) -> Option<(usize, usize)> {
        let (nx, ny) = self.size();
        if !((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)) {
            return None;
        }
        Some(((fx * nx as f64) as usize, ((1.0 - fy) * ny as f64) as usize))
    }

    /// Where `scene` sits, in cell units (a cell's centre is i + 0.5), interpolated between the
    /// axis values (in log where the axis spans decades), and whether it lies inside the axes.
    pub fn operating_point(&self, scene: &Scene) -> Option<([f64; 2], bool)> {
        let mut at = [0.5, 0.5];
        let mut inside = true;
        for (k, axis) in self.axes.iter().enumerate() {
            let (x, within) = position(axis, scene_value(scene, &axis.key)?);
            at[k] = x;
            inside &= within;
        }
        Some((at, inside))
    }

    /// The scene of a point: `base` with the point's values set.
    pub fn scene_of(&self, p: &MapPoint) -> Result<Scene, String> {
        let sets: Vec<(String, String)> = p.params.iter().map(|(k, v)| (k.clone(), value_text(v))).collect();
        self.base.with_sets(&sets).map_err(|e| e.to_string())
    }

    /// One line about a point: its values, label, agreement and late means.
    pub fn describe(&self, p: &MapPoint) -> String {
        let at: Vec<String> = self
            .axes
            .iter()
            .filter_map(|a| p.params.get(&a.key).map(|v| format!("{} {}", short_key(&a.key), value_text(v))))
            .collect();
        let Some(label) = &p.label else { return format!("{}: not run yet", at.join(", ")) };
        let mut words = format!("{}: {label}", at.join(", "));
        if let Some(a) = p.agreement {
            words += &format!(", agreement {a:.2}");
        }
        words += &format!(" over {} seed{}", p.seeds, if p.seeds == 1 { "" } else { "s" });
        if let Some(h) = p.com_height {
            words += &format!("; h {h:.1}");
        }
        if let Some(e) = p.kinetic_energy {
            words += &format!(", E {e:.2e}");
        }
        if let Some(d) = p.pressure_drop {
            words += &format!(", pressure drop/weight {d:.2}");
        }
        if let Some(d) = p.gas_drag {
            words += &format!(", frozen-bed drag/weight {d:.2}");
        }
        if p.contact.is_some_and(|c| c < HELD_FROM_ABOVE) {
            words += " (held from above by the distributor's periodic image)";
        }
        words
    }
}

/// The axis label a user reads (`u*` for gas.u, `St`, the key otherwise).
pub fn short_key(key: &str) -> &str {
    match key {
        "gas.u" => "u*",
        "st" => "St",
        "gas.width" => "spout width",
        "cohesion.f_max" => "F_max",
        k => k,
    }
}

/// A JSON parameter value as `--set` takes it.
fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => n.as_f64().map(fmt).unwrap_or_default(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The value of a numeric scene key in `scene` (`gas.u`, `st`, `cohesion.f_max`, …); a gas
/// or cohesion key of a scene without that block is 0 (no gas, no cohesion).
pub fn scene_value(scene: &Scene, key: &str) -> Option<f64> {
    let json = serde_json::to_value(scene).ok()?;
    let mut at = &json;
    for part in key.split('.') {
        match at.get(part) {
            Some(next) => at = next,
            None if matches!(key.split('.').next(), Some("gas" | "cohesion")) => return Some(0.0),
            None => return None,
        }
    }
    at.as_f64()
}

/// Whether an axis is drawn and interpolated in log: all values positive and spanning more
/// than a factor of 20.
fn is_log(values: &[f64]) -> bool {
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    lo > 0.0 && hi / lo > 20.0
}

/// The position of `v` on an axis in cell units, and whether it lies within the axis's values.
fn position(axis: &Axis, v: f64) -> (f64, bool) {
    let values: Vec<f64> = axis.values.iter().filter_map(|s| s.parse().ok()).collect();
    let log = is_log(&values);
    let t = |x: f64| if log { x.max(1e-300).ln() } else { x };
    let (x, n) = (t(v), values.len());
    if n == 1 {
        return (0.5, (v - values[0]).abs() < 1e-9);
    }
    let c: Vec<f64> = values.iter().map(|&w| t(w)).collect();
    let k = (0..n - 1).find(|&k| x <= c[k + 1]).unwrap_or(n - 2);
    let f = ((x - c[k]) / (c[k + 1] - c[k])).clamp(-0.5, 1.5);
    let inside = x >= c[0].min(c[n - 1]) - 1e-9 && x <= c[0].max(c[n - 1]) + 1e-9;
    ((k as f64 + 0.5 + f).clamp(0.0, n as f64), inside)
}

/// The parameter of a scene key in the core's table, when it is one.
fn parameter(key: &str) -> Option<&'static Parameter> {
    parameters::PARAMETERS.iter().find(|p| p.key == key)
}

/// `size` values of `key` around `v` for a local sweep: log-spaced from v/3 to 3v on an axis the
/// map draws in log, else evenly over v ± max(v/2, the map's spacing near v), kept within the
/// parameter's range and at or above 0 (the window slides rather than shrinks).
pub fn local_axis(map_axis: &Axis, v: f64, size: usize) -> Axis {
    let values: Vec<f64> = map_axis.values.iter().filter_map(|s| s.parse().ok()).collect();
    let [lo, hi] = parameter(&map_axis.key).map_or([0.0, f64::INFINITY], |p| p.range());
    let lo = lo.max(0.0);
    let n = size.max(2);
    let raw: Vec<f64> = if is_log(&values) && v > 0.0 {
        (0..n).map(|i| v / 3.0 * 9f64.powf(i as f64 / (n - 1) as f64)).collect()
    } else {
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let step = sorted.windows(2).map(|w| w[1] - w[0]).find(|_| true).unwrap_or(0.1);
        let near = sorted.windows(2).find(|w| v <= w[1]).map_or(step, |w| w[1] - w[0]);
        let half = (0.5 * v.abs()).max(near);
        let start = (v - half).max(lo).min(hi - 2.0 * half).max(lo);
        (0..n).map(|i| start + 2.0 * half * i as f64 / (n - 1) as f64).collect()
    };
    let mut out: Vec<String> = Vec::new();
    for x in raw {
        let s = fmt(x.clamp(lo, hi));
        if !out.contains(&s) {
            out.push(s);
        }
    }
    Axis { key: map_axis.key.clone(), values: out }
}

/// The fluidization curve read from a map with a `gas.u` axis: at the other axis's value
/// nearest `scene`'s (on the map's scale), per u*: bed expansion (h over h at the smallest u*,
/// when that is 0), the moving bed's pressure drop and the frozen-bed gas drag over weight where
/// the map has them; u_mf by docs/MODEL.md §Fluidization curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub u: Vec<f64>,
    pub expansion: Vec<Option<f64>>,
    /// The pressure drop of the moving bed over its weight (maps from summary.json `pressure_drop`).
    pub pressure: Vec<Option<f64>>,
    /// The frozen-bed gas drag over weight (a diagnostic).
    pub drag: Vec<Option<f64>>,
    /// Whether the distributor's periodic image holds the bed from above at this u*.
    pub held: Vec<bool>,
    /// From the pressure drop where the map has it, else from the frozen-bed drag.
    pub u_mf: Option<f64>,
    /// The other axis and the value of the row read.
    pub row: Option<(String, String)>,
}

/// Drag over weight below which a point counts as packed in the u_mf construction.
pub const PACKED_DRAG: f64 = 0.8;

/// Contact force over weight below which the bed is held from above (by the distributor's
/// periodic image): a push of 2 % of the weight.
pub const HELD_FROM_ABOVE: f64 = -0.02;

pub fn fluidization_curve(map: &RegimeMap, scene: &Scene) -> Option<Curve> {
    let ku = map.axes.iter().position(|a| a.key == "gas.u")?;
    let other = map.axes.iter().enumerate().find(|(k, _)| *k != ku).map(|(_, a)| a);
    let row = match other {
        Some(axis) => {
            let (x, _) = position(axis, scene_value(scene, &axis.key).unwrap_or(0.0));
            let j = ((x - 0.5).round().max(0.0) as usize).min(axis.values.len() - 1);
            Some((axis.key.clone(), axis.values[j].clone()))
        }
        None => None,
    };
    let mut rows: Vec<(f64, &MapPoint)> = map
        .points
        .iter()
        .filter(|p| p.label.is_some())
        .filter(|p| row.as_ref().is_none_or(|(k, v)| p.params.get(k) == Some(&json_value(v))))
        .filter_map(|p| Some((p.params.get("gas.u")?.as_f64()?, p)))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    if rows.is_empty() {
        return None;
    }
    let h0 = (rows[0].0 == 0.0).then_some(rows[0].1.com_height).flatten();
    let u: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let expansion = rows.iter().map(|r| Some(r.1.com_height? / h0?)).collect();
    let drag: Vec<Option<f64>> = rows.iter().map(|r| r.1.gas_drag).collect();
    let pressure: Vec<Option<f64>> = rows.iter().map(|r| r.1.pressure_drop).collect();
    let held = rows.iter().map(|r| r.1.contact.is_some_and(|c| c < HELD_FROM_ABOVE)).collect();
    let u_mf = if pressure.iter().any(Option::is_some) {
        minimum_fluidization_of_pressure(&u, &pressure)
    } else {
        minimum_fluidization(&u, &drag)
    };
    Some(Curve { u, expansion, pressure, drag, held, u_mf, row })
}

/// u_mf from the moving bed's pressure drop: where the least-squares line a + b u* through the
/// packed points (below [`PACKED_DRAG`], u* = 0 included: a bed at rest keeps part of its weight
/// on its lubrication films, so the line need not pass through the origin) reaches 1; with fewer
/// than two packed points, where the curve first crosses 1.
pub fn minimum_fluidization_of_pressure(u: &[f64], pressure: &[Option<f64>]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = u.iter().zip(pressure).filter_map(|(&u, d)| Some((u, (*d)?))).collect();
    if pts.iter().all(|p| p.1 < 1.0 - 0.05) {
        return None;
    }
    let packed: Vec<&(f64, f64)> = pts.iter().filter(|(_, d)| *d < PACKED_DRAG).collect();
    if packed.len() >= 2 {
        let n = packed.len() as f64;
        let (mu, md) = (packed.iter().map(|p| p.0).sum::<f64>() / n, packed.iter().map(|p| p.1).sum::<f64>() / n);
        let sxx: f64 = packed.iter().map(|p| (p.0 - mu).powi(2)).sum();
        let b = packed.iter().map(|p| (p.0 - mu) * (p.1 - md)).sum::<f64>() / sxx;
        if sxx > 0.0 && b > 0.0 {
            return Some(mu + (1.0 - md) / b);
        }
    }
    crossing(&pts)
}

/// Where piecewise-linear points first cross 1.
fn crossing(pts: &[(f64, f64)]) -> Option<f64> {
    pts.windows(2).find(|w| w[0].1 < 1.0 && w[1].1 >= 1.0).map(|w| {
        let (a, b) = (w[0], w[1]);
        a.0 + (1.0 - a.1) * (b.0 - a.0) / (b.1 - a.1)
    })
}

/// u_mf: where the line through the origin fitted to the packed points (u > 0, drag below
/// [`PACKED_DRAG`]) reaches 1; without such a point, where the drag first crosses 1.
pub fn minimum_fluidization(u: &[f64], drag: &[Option<f64>]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = u.iter().zip(drag).filter_map(|(&u, d)| Some((u, (*d)?))).collect();
    let packed: Vec<&(f64, f64)> = pts.iter().filter(|(u, d)| *u > 0.0 && *d < PACKED_DRAG).collect();
    if pts.iter().all(|p| p.1 < 1.0) {
        return None;
    }
    if !packed.is_empty() {
        let slope = packed.iter().map(|(u, d)| u * d).sum::<f64>() / packed.iter().map(|(u, _)| u * u).sum::<f64>();
        return (slope > 0.0).then(|| 1.0 / slope);
    }
    crossing(&pts)
}

/// The map canvas's plot area: margins in canvas pixels for the axis labels (left, below), the
/// title (above) and the legend (right). The drawing and the pointer's hit test both read it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLayout {
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
}

pub const MAP_LAYOUT: MapLayout = MapLayout { left: 64.0, right: 140.0, top: 24.0, bottom: 42.0 };

impl MapLayout {
    /// The plot area `[x, y, width, height]` of a `w` × `h` canvas.
    pub fn plot(&self, w: f64, h: f64) -> [f64; 4] {
        [self.left, self.top, (w - self.left - self.right).max(1.0), (h - self.top - self.bottom).max(1.0)]
    }

    /// A canvas pixel as fractions of the plot area (x right, y down); None outside it.
    pub fn fraction(&self, x: f64, y: f64, w: f64, h: f64) -> Option<(f64, f64)> {
        let [x0, y0, pw, ph] = self.plot(w, h);
        let (fx, fy) = ((x - x0) / pw, (y - y0) / ph);
        ((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)).then_some((fx, fy))
    }
}
