//! The cell view's colours, as plain data tested natively: role colours (Okabe–Ito), the speed
//! ramp in steps, and the disks grouped by colour so the canvas (render.rs) fills one path per
//! colour instead of one per sphere.
use stokesbed::scene::Gas;

/// Colour-blind-safe role colours (Okabe–Ito).
pub const MOBILE: &str = "#0072B2";
pub const COHESIVE: &str = "#D55E00";
pub const FIXED: &str = "#6b6b6b";

/// What to draw and how.
pub struct View<'a> {
    pub cell: [f64; 3],
    /// The height of the cell drawn, from its floor (radii; the cell's own height or less,
    /// `cell_fit::BedView`).
    pub shown_height: f64,
    /// x, z of the mobile spheres, then the fixed ones.
    pub positions: &'a [f32],
    /// ux, uz of the mobile spheres.
    pub velocities: &'a [f32],
    pub n_mobile: usize,
    /// Per mobile sphere: cohesive or not.
    pub cohesive: &'a [bool],
    pub gas: Gas,
    pub by_speed: bool,
    pub ghosts: bool,
    pub arrows: bool,
    /// The projector profile: dark outlines, a stronger gas tint, heavier axes.
    pub projector: bool,
    /// Earlier positions of the mobile spheres, oldest first (empty: no trails).
    pub trails: &'a [Vec<f32>],
    /// Orientation θ of each mobile sphere when the spheres rotate: a spin mark on each.
    pub spin: Option<&'a [f32]>,
}

/// Length of the spin mark, from the centre, in radii.
pub const SPIN_MARK: f64 = 0.8;

/// The spin mark of a sphere at (x, z) turned by θ about +y: a radius from the centre that points
/// up (+z) at θ = 0 and turns with the sphere (ω > 0 turns +z toward +x, clockwise on screen).
/// Its two ends, in the cell's coordinates.
pub fn spin_mark([x, z]: [f64; 2], theta: f64) -> [[f64; 2]; 2] {
    [[x, z], [x + SPIN_MARK * theta.sin(), z + SPIN_MARK * theta.cos()]]
}

/// Viridis-like ramp (perceptually uniform, colour-blind safe), `f` in [0, 1].
pub fn speed_colour(f: f64) -> String {
    const STOPS: [[f64; 3]; 5] =
        [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];
    let x = f.clamp(0.0, 1.0) * 4.0;
    let i = (x.floor() as usize).min(3);
    let t = x - i as f64;
    let c: Vec<u8> = (0..3).map(|k| (STOPS[i][k] + t * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8).collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Speed mapped to the full ramp.
pub const SPEED_SCALE: f64 = 1.2;
/// Steps of the speed ramp: spheres are filled one path per colour, so a colour per sphere would
/// cost a canvas state change per sphere (10 000 a frame in a large bed).
pub const SPEED_LEVELS: usize = 32;

/// Sphere i's colour as a palette index: 0 fixed, 1 cohesive, 2 mobile, 3… the speed ramp's steps.
fn colour_index(view: &View, i: usize) -> usize {
    if i >= view.n_mobile {
        0
    } else if view.by_speed {
        let v = view.velocities.get(2 * i..2 * i + 2).map_or(0.0, |v| (v[0] as f64).hypot(v[1] as f64));
        3 + ((v / SPEED_SCALE).clamp(0.0, 1.0) * (SPEED_LEVELS - 1) as f64).round() as usize
    } else if view.cohesive.get(i).copied().unwrap_or(false) {
        1
    } else {
        2
    }
}

fn palette(index: usize) -> String {
    match index {
        0 => FIXED.to_string(),
        1 => COHESIVE.to_string(),
        2 => MOBILE.to_string(),
        k => speed_colour((k - 3) as f64 / (SPEED_LEVELS - 1) as f64),
    }
}

/// Disk centres `(sphere, x, z)` grouped by colour, in palette order: each batch is one path and
/// one fill (or stroke) on the canvas.
pub fn colour_batches(view: &View, disks: impl Iterator<Item = (usize, f64, f64)>) -> Vec<(String, Vec<[f64; 2]>)> {
    let mut by_colour: Vec<Vec<[f64; 2]>> = vec![Vec::new(); 3 + SPEED_LEVELS];
    for (i, x, z) in disks {
        by_colour[colour_index(view, i)].push([x, z]);
    }
    by_colour.into_iter().enumerate().filter(|(_, c)| !c.is_empty()).map(|(k, c)| (palette(k), c)).collect()
}
