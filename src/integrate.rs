//! Time steppers for St dU/dt = −R (U − U0) (MODEL.md "Time integration", thesis eqs 57–60).

/// Thesis exponential update with R replaced by I in the relaxation (thesis eq 60) and its exact
/// position integral (MODEL.md):
/// U ← U0 + e^(−h/St)(U − U0),  X ← X + h U0 + St (1 − e^(−h/St)) (U − U0).
pub fn thesis_exponential(pos: &mut [[f64; 2]], vel: &mut [[f64; 2]], u0: &[[f64; 2]], h: f64, st: f64) {
    let decay = (-h / st).exp();
    let drift = st * (1.0 - decay);
    for ((x, u), u0) in pos.iter_mut().zip(vel.iter_mut()).zip(u0) {
        for c in 0..2 {
            let u1 = u[c] - u0[c];
            x[c] += h * u0[c] + drift * u1;
            u[c] = u0[c] + decay * u1;
        }
    }
}
