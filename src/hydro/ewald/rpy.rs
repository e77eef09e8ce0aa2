//! The free-space Rotne–Prager–Yamakawa tensor (the far-field two-sphere mobility whose periodic
//! sum is eq 26) in its far form for r ≥ 2 and its overlap form for r < 2 (docs/MODEL.md §Far field).

/// RPY (δ, r̂r̂) coefficients at distance r > 0: far form for r ≥ 2, overlap form for r < 2.
#[inline]
pub(super) fn rpy_ab(r: f64) -> (f64, f64) {
    if r < 2.0 {
        (1.0 - 9.0 * r / 32.0, 3.0 * r / 32.0)
    } else {
        let ir = 1.0 / r;
        let ir3 = ir * ir * ir;
        (0.75 * ir + 0.5 * ir3, 0.75 * ir - 1.5 * ir3)
    }
}

/// Free-space RPY in-plane block [[xx, xz], [zx, zz]] for separation (dx, dy, dz): far form
/// (3/4r + 1/2r³) I + (3/4r − 3/2r³) r̂r̂ for r ≥ 2, overlap form (1 − 9r/32) I + (3r/32) r̂r̂
/// for r < 2 (docs/MODEL.md §Far field), I at r = 0.
pub fn rpy_block(dx: f64, dy: f64, dz: f64) -> [[f64; 2]; 2] {
    let r2 = dx * dx + dy * dy + dz * dz;
    if r2 == 0.0 {
        return [[1.0, 0.0], [0.0, 1.0]];
    }
    let (a, b) = rpy_ab(r2.sqrt());
    let c = b / r2;
    let xz = c * dx * dz;
    [[a + c * dx * dx, xz], [xz, a + c * dz * dz]]
}
