//! Restarted, right-preconditioned flexible GMRES(m) (Saad & Schultz 1986; Saad 1993; Saad,
//! *Iterative Methods for Sparse Linear Systems*, 2nd ed., Algorithm 9.6): modified Gram–Schmidt
//! Arnoldi, Givens rotations for the small least-squares problem, the true residual ‖b − A x‖
//! checked at every restart. Flexible: the preconditioned vectors z_k = P⁻¹ v_k are kept and the
//! update is x += Σ y_k z_k, so P⁻¹ need not be exactly linear (the near field is factored in
//! single precision). The operator and the preconditioner are closures, so the same code serves
//! the dense and the matrix-free far field.

/// When to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Converged when ‖b − A x‖ ≤ tolerance · ‖b‖.
    pub tolerance: f64,
    /// Krylov vectors kept before a restart.
    pub restart: usize,
    /// Operator applications allowed in all.
    pub max_iterations: usize,
}

/// How a solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// Operator applications (one per Arnoldi step, plus one per restart for the true residual).
    pub iterations: usize,
    /// ‖b − A x‖ / ‖b‖ at the end (true residual).
    pub residual: f64,
    pub converged: bool,
}

/// a · b in four partial sums (so that it vectorises).
#[inline(always)]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ac.remainder().iter().zip(bc.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ac.zip(bc) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}

#[inline(always)]
fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Solves A x = b from the initial guess in `x` with right preconditioning: A P⁻¹ y = b,
/// x = P⁻¹ y. `apply(v, out)` sets out = A v; `precondition(v, out)` sets out ≈ P⁻¹ v.
/// Memory: 2 restart + 1 vectors of the system's length. Non-finite values anywhere stop the
/// solve unconverged with a NaN residual.
pub fn solve(
    apply: &mut dyn FnMut(&[f64], &mut [f64]),
    precondition: &mut dyn FnMut(&[f64], &mut [f64]),
    b: &[f64],
    x: &mut [f64],
    settings: Settings,
) -> Report {
    solve_observed(apply, precondition, b, x, settings, &mut |_| {})
}

/// The first restart cycle's Arnoldi relation A P⁻¹ V_k = V_{k+1} H̄_k: the basis V_k (k vectors
/// of the system's length, one after another), the k × k Hessenberg H_k (column-major) and
/// h_{k+1,k}, which bounds how far a Ritz pair is from an eigenpair.
pub struct Arnoldi<'a> {
    pub basis: &'a [f64],
    pub hessenberg: &'a [f64],
    pub k: usize,
    pub next: f64,
}

/// [`solve`], handing the first restart cycle's [`Arnoldi`] relation to `observe` (once, when
/// that cycle ends), for recycling spectral information into the next solve.
pub fn solve_observed(
    apply: &mut dyn FnMut(&[f64], &mut [f64]),
    precondition: &mut dyn FnMut(&[f64], &mut [f64]),
    b: &[f64],
    x: &mut [f64],
    settings: Settings,
    observe: &mut dyn FnMut(Arnoldi<'_>),
) -> Report {
    let n = b.len();
    let m = settings.restart.clamp(1, n.max(1));
    let b_norm = norm(b);
    let mut report = Report::default();
    if b_norm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        report.converged = true;
        return report;
    }
    let mut basis = vec![0.0; (m + 1) * n];
    let mut h = vec![0.0; (m + 1) * m]; // column j at h[j * (m + 1)..]
    let (mut cs, mut sn, mut g) = (vec![0.0; m], vec![0.0; m], vec![0.0; m + 1]);
    let mut zs = vec![0.0; m * n]; // z_k = P⁻¹ v_k of the current cycle
    let mut w = vec![0.0; n];
    let mut raw = vec![0.0; (m + 1) * m]; // the first cycle's unrotated H̄, column-major
    let mut first_cycle = true;
    let arch = pulp::Arch::new();
    loop {
        // True residual r = b − A x into the first basis vector.
        apply(x, &mut w);
        report.iterations += 1;
        let r = &mut basis[..n];
        r.iter_mut().zip(b).zip(&w).for_each(|((r, b), ax)| *r = b - ax);
        let beta = norm(r);
        report.residual = beta / b_norm;
        if !beta.is_finite() {
            report.residual = f64::NAN;
            return report;
        }
        if report.residual <= settings.tolerance {
            report.converged = true;
            return report;
        }
        if report.iterations >= settings.max_iterations {
            return report;
        }
        r.iter_mut().for_each(|v| *v /= beta);
        g.iter_mut().for_each(|v| *v = 0.0);
        g[0] = beta;
        let mut k = 0; // Arnoldi steps taken in this cycle
        while k < m && report.iterations < settings.max_iterations {
            let z = &mut zs[k * n..(k + 1) * n];
            precondition(&basis[k * n..(k + 1) * n], z);
            apply(z, &mut w);
            report.iterations += 1;
            let col = &mut h[k * (m + 1)..(k + 1) * (m + 1)];
            // At the CPU's vector width (pulp: AVX2 where present).
            let h_next = arch.dispatch(
                #[inline(always)]
                || {
                    for (i, hi) in col.iter_mut().enumerate().take(k + 1) {
                        let vi = &basis[i * n..(i + 1) * n];
                        *hi = dot(&w, vi);
                        w.iter_mut().zip(vi).for_each(|(w, v)| *w -= *hi * v);
                    }
                    norm(&w)
                },
            );
            col[k + 1] = h_next;
            if first_cycle {
                raw[k * (m + 1)..k * (m + 1) + k + 2].copy_from_slice(&col[..k + 2]);
            }
            if !h_next.is_finite() {
                report.residual = f64::NAN;
                return report;
            }
            if h_next > 0.0 {
                basis[(k + 1) * n..(k + 2) * n].iter_mut().zip(&w).for_each(|(v, w)| *v = w / h_next);
            }
            for i in 0..k {
                let (a, c) = (col[i], col[i + 1]);
                col[i] = cs[i] * a + sn[i] * c;
                col[i + 1] = -sn[i] * a + cs[i] * c;
            }
            let d = col[k].hypot(col[k + 1]);
            (cs[k], sn[k]) = if d == 0.0 { (1.0, 0.0) } else { (col[k] / d, col[k + 1] / d) };
            col[k] = d;
            col[k + 1] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            k += 1;
            // Estimated residual |g[k]|; a zero h_next is a lucky breakdown (exact solution).
            if g[k].abs() <= settings.tolerance * b_norm || h_next == 0.0 {
                break;
            }
        }
        if first_cycle && k > 0 {
            first_cycle = false;
            let mut hk = vec![0.0; k * k];
            for j in 0..k {
                hk[j * k..(j + 1) * k].copy_from_slice(&raw[j * (m + 1)..j * (m + 1) + k]);
            }
            let next = raw[(k - 1) * (m + 1) + k];
            observe(Arnoldi { basis: &basis[..k * n], hessenberg: &hk, k, next });
        }
        // y = H⁻¹ g (upper triangular k × k), x += P⁻¹ (V y).
        let mut y = g[..k].to_vec();
        for i in (0..k).rev() {
            let s: f64 = (i + 1..k).map(|j| h[j * (m + 1) + i] * y[j]).sum();
            let d = h[i * (m + 1) + i];
            y[i] = if d == 0.0 { 0.0 } else { (y[i] - s) / d };
        }
        for (i, yi) in y.iter().enumerate() {
            x.iter_mut().zip(&zs[i * n..(i + 1) * n]).for_each(|(x, z)| *x += yi * z);
        }
    }
}
