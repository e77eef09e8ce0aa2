//! Rotating spheres: the FT level of the hydrodynamics (docs/MODEL.md §Rotation). In the monolayer
//! each sphere carries (U_x, U_z, ω_y); mobile spheres are torque-free, fixed ones held at
//! U = 0, ω = 0. `ewald` gives the periodic far-field couplings of rotation (rotlet and
//! rotation–rotation), `pair` the Jeffrey–Onishi two-sphere scalars Y^B, X^C, Y^C and the
//! far-field two-body part the lubrication correction subtracts. The solve is in
//! `resistance/rotating.rs`.
mod ewald;
mod pair;

pub use ewald::RotationEwald;
pub use pair::{
    axial_rotation, exact, far_field_two_body, pair_blocks, Block3, FtScalars, RotationLubrication, RotationScalars,
    YB_G, YC_G,
};

use crate::cell::Cell;
/// Per-cell precomputation of the rotational couplings, built on the first FT solve.
#[derive(Clone, Debug)]
pub struct Rotation {
    pub ewald: RotationEwald,
    pub lubrication: RotationLubrication,
}

impl Rotation {
    /// The sums for `cell` at absolute tolerance `tol` and the series coefficients.
    pub fn new(cell: Cell, tol: f64) -> Rotation {
        Rotation { ewald: RotationEwald::new(cell, tol), lubrication: RotationLubrication::new() }
    }
}
