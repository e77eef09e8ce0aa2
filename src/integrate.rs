//! Time steppers for St dU/dt = −R (U − U0) (docs/MODEL.md §Time integration, thesis eqs 57–60).
use crate::error::{Error, Result};
use crate::hydro::dense;

/// Thesis exponential update with R replaced by I in the relaxation (thesis eq 60) and its exact
/// position integral (docs/MODEL.md §Time integration):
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

/// The thesis stepper's rotation (docs/MODEL.md §Rotation): (2/5) St dω/dt = −(4/3)(ω − ω0) with
/// R replaced by its lone-sphere value, so ω ← ω0 + e^(−10h/(3St)) (ω − ω0).
pub fn thesis_rotation(omega: &mut [f64], omega0: &[f64], h: f64, st: f64) {
    let decay = (-10.0 * h / (3.0 * st)).exp();
    for (w, w0) in omega.iter_mut().zip(omega0) {
        *w = w0 + decay * (*w - w0);
    }
}

/// Explicit RK4 of a linear mode with eigenvalue −μ is stable for hμ below this
/// (docs/MODEL.md §Time integration: unstable when h λ_max(R)/St > 2.785).
pub const RK4_STABILITY_LIMIT: f64 = 2.785;

/// RK4's stiffness number h λ_max / St of St dU/dt = −R (U − U0) (thesis eqs 57–60): the step is
/// stable while it stays at or below [`RK4_STABILITY_LIMIT`], the real-axis end of RK4's
/// stability region |1 − z + z²/2 − z³/6 + z⁴/24| ≤ 1.
pub fn rk4_stiffness(h: f64, lambda_max: f64, st: f64) -> f64 {
    h * lambda_max / st
}

/// Largest stable RK4 step for St and the largest eigenvalue of R: 2.785 St / λ_max. Without
/// contacts λ_max ≈ 1 (R = I when free-draining); near contact see [`contact_lambda_max`].
pub fn rk4_max_dt(st: f64, lambda_max: f64) -> f64 {
    RK4_STABILITY_LIMIT * st / lambda_max
}

/// λ_max of R that one lubricated contact brings, the gap clamped at ξ_min: the relative mode
/// X11A − X12A ≈ 2 g1/ξ = 1/(2ξ) (Jeffrey–Onishi; thesis eq 37, g1 = 1/4 at λ = 1).
pub fn contact_lambda_max(xi_min: f64) -> f64 {
    1.0 / (2.0 * xi_min)
}

fn matvec(a: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n).map(|i| a[i * n..(i + 1) * n].iter().zip(x).map(|(a, x)| a * x).sum()).collect()
}

fn flat(v: &[[f64; 2]]) -> Vec<f64> {
    v.iter().flat_map(|p| *p).collect()
}

fn unflat(src: &[f64], dst: &mut [[f64; 2]]) {
    for (d, s) in dst.iter_mut().zip(src.chunks_exact(2)) {
        *d = [s[0], s[1]];
    }
}

/// Largest eigenvalue of the SPD matrix `r` (n × n, row-major) by power iteration; an upper
/// estimate (×1.02) good enough for a stability test.
pub fn largest_eigenvalue(r: &[f64], n: usize) -> f64 {
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * ((i * 7919) % 13) as f64).collect();
    let mut lambda = 0.0;
    for _ in 0..60 {
        let y = matvec(r, &x);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            return norm;
        }
        let next = y.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>() / x.iter().map(|v| v * v).sum::<f64>();
        x = y.into_iter().map(|v| v / norm).collect();
        if (next - lambda).abs() <= 1e-6 * next.abs() {
            lambda = next;
            break;
        }
        lambda = next;
    }
    1.02 * lambda
}

/// Backward Euler on the full R (docs/MODEL.md §Time integration): (St I + hR) U' = St U + hR U0, X' = X + h U'.
/// `r` is R_mm (2N × 2N, row-major, mobile spheres); one Cholesky per step.
pub fn backward_euler(
    pos: &mut [[f64; 2]],
    vel: &mut [[f64; 2]],
    u0: &[[f64; 2]],
    r: &[f64],
    h: f64,
    st: f64,
) -> Result<()> {
    let n = 2 * vel.len();
    let (u, u0f) = (flat(vel), flat(u0));
    let ru0 = matvec(r, &u0f);
    let mut rhs: Vec<f64> = u.iter().zip(&ru0).map(|(u, ru)| st * u + h * ru).collect();
    let mut a: Vec<f64> = r.iter().map(|x| h * x).collect();
    for i in 0..n {
        a[i * n + i] += st;
    }
    if !dense::cholesky(&mut a, n) {
        return Err(Error::BlowUp { step: 0, message: "St I + hR is not positive definite".into() });
    }
    dense::cholesky_solve(&a, n, &mut rhs);
    unflat(&rhs, vel);
    for (x, u) in pos.iter_mut().zip(vel.iter()) {
        x[0] += h * u[0];
        x[1] += h * u[1];
    }
    Ok(())
}

/// Exact step for frozen R (docs/MODEL.md §Time integration): R = QΛQᵀ, U' = U0 + Q e^(−hΛ/St) Qᵀ (U − U0),
/// X' = X + h U0 + Q [St (1 − e^(−hλ/St))/λ] Qᵀ (U − U0). One eigendecomposition per step.
pub fn exponential(
    pos: &mut [[f64; 2]],
    vel: &mut [[f64; 2]],
    u0: &[[f64; 2]],
    r: &[f64],
    h: f64,
    st: f64,
) -> Result<()> {
    translate(pos, vel, u0, st, |v, v0, mass| exponential_relaxation(v, v0, r, mass, h))
}

/// Explicit RK4 on St dU/dt = −R (U − U0), dX/dt = U with R and U0 frozen over the step (the
/// article's scheme). Refuses the step, with the reason, when h λ_max(R)/St exceeds the RK4
/// stability limit instead of blowing up.
pub fn rk4(pos: &mut [[f64; 2]], vel: &mut [[f64; 2]], u0: &[[f64; 2]], r: &[f64], h: f64, st: f64) -> Result<()> {
    translate(pos, vel, u0, st, |v, v0, mass| rk4_relaxation(v, v0, r, mass, h))
}

/// The translations-only step: every degree of freedom has the mass St.
fn translate(
    pos: &mut [[f64; 2]],
    vel: &mut [[f64; 2]],
    u0: &[[f64; 2]],
    st: f64,
    relax: impl FnOnce(&mut [f64], &[f64], &[f64]) -> Result<Vec<f64>>,
) -> Result<()> {
    let mut v = flat(vel);
    let mass = vec![st; v.len()];
    let moved = relax(&mut v, &flat(u0), &mass)?;
    unflat(&v, vel);
    for (x, d) in pos.iter_mut().zip(moved.chunks_exact(2)) {
        x[0] += d[0];
        x[1] += d[1];
    }
    Ok(())
}

/// The masses of the FT degrees of freedom (U_x, U_z, ω) of `n` spheres in these units: St for
/// a translation, the moment of inertia 2St/5 for the rotation (docs/MODEL.md §Rotation).
pub fn ft_masses(n: usize, st: f64) -> Vec<f64> {
    (0..n).flat_map(|_| [st, st, 0.4 * st]).collect()
}

/// The exact step of M dV/dt = −R (V − V0), dX/dt = V for frozen R and V0, with a mass per
/// degree of freedom (M diagonal): A = M^(−1/2) R M^(−1/2) = QΛQᵀ gives
/// V' = V0 + M^(−1/2) Q e^(−hΛ) Qᵀ M^(1/2) (V − V0) and the displacement
/// h V0 + M^(−1/2) Q [(1 − e^(−hλ))/λ] Qᵀ M^(1/2) (V − V0), which it returns; `v` becomes V'.
/// With M = St I this is [`exponential`]'s step.
pub fn exponential_relaxation(v: &mut [f64], v0: &[f64], r: &[f64], mass: &[f64], h: f64) -> Result<Vec<f64>> {
    let n = v.len();
    let s: Vec<f64> = mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| s[i] * r[i * n + j] * s[j]);
    let eig = a
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| Error::BlowUp { step: 0, message: format!("eigendecomposition of R failed: {e:?}") })?;
    let (q, lambdas) = (eig.U(), eig.S().column_vector());
    let w: Vec<f64> = (0..n).map(|i| (v[i] - v0[i]) / s[i]).collect();
    let c: Vec<f64> = (0..n).map(|k| (0..n).map(|i| q[(i, k)] * w[i]).sum()).collect();
    let (mut dv, mut dx) = (vec![0.0; n], vec![0.0; n]);
    for k in 0..n {
        let lambda = lambdas[k];
        let decay = (-h * lambda).exp();
        let drift = if lambda.abs() * h > 1e-8 { (1.0 - decay) / lambda } else { h };
        for i in 0..n {
            dv[i] += q[(i, k)] * decay * c[k];
            dx[i] += q[(i, k)] * drift * c[k];
        }
    }
    for i in 0..n {
        v[i] = v0[i] + s[i] * dv[i];
    }
    Ok((0..n).map(|i| h * v0[i] + s[i] * dx[i]).collect())
}

/// Explicit RK4 on M dV/dt = −R (V − V0), dX/dt = V with R and V0 frozen over the step, a mass
/// per degree of freedom; returns the displacement, `v` becomes V'. Refuses the step when
/// h λ_max(M^(−1/2) R M^(−1/2)) (h λ_max(R)/St for translations alone) exceeds the RK4 stability
/// limit.
pub fn rk4_relaxation(v: &mut [f64], v0: &[f64], r: &[f64], mass: &[f64], h: f64) -> Result<Vec<f64>> {
    let n = v.len();
    let s: Vec<f64> = mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let scaled: Vec<f64> = (0..n * n).map(|k| s[k / n] * r[k] * s[k % n]).collect();
    let ratio = h * largest_eigenvalue(&scaled, n);
    if ratio > RK4_STABILITY_LIMIT {
        return Err(Error::BlowUp {
            step: 0,
            message: format!(
                "RK4 is unstable here: h·λ_max(R)/St = {ratio:.3} > {RK4_STABILITY_LIMIT} (lubrication stiffens R near \
                 contact); use the backward-euler or exponential stepper, or a smaller dt"
            ),
        });
    }
    let u = v.to_vec();
    let accel = |u: &[f64]| -> Vec<f64> {
        let w: Vec<f64> = u.iter().zip(v0).map(|(a, b)| a - b).collect();
        matvec(r, &w).into_iter().zip(mass).map(|(f, m)| -f / m).collect()
    };
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| a + s * b).collect() };
    let k1 = accel(&u);
    let u2 = add(&u, &k1, 0.5 * h);
    let k2 = accel(&u2);
    let u3 = add(&u, &k2, 0.5 * h);
    let k3 = accel(&u3);
    let u4 = add(&u, &k3, h);
    let k4 = accel(&u4);
    let mut moved = vec![0.0; n];
    for i in 0..n {
        v[i] = u[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        // Displacement h/6 (U1 + 2U2 + 2U3 + U4) with the stage velocities.
        moved[i] = h / 6.0 * (u[i] + 2.0 * u2[i] + 2.0 * u3[i] + u4[i]);
    }
    Ok(moved)
}
