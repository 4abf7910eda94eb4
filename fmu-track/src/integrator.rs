//! Zhai's explicit two-step integration method ("new fast explicit method", Zhai, Int. J. Numer.
//! Meth. Eng. 39, 1996), with ψ = φ = ½:
//!
//! X_{n+1} = X_n + V_n Δt + (½ + ψ) A_n Δt² − ψ A_{n−1} Δt²,
//! V_{n+1} = V_n + (1 + φ) A_n Δt − φ A_{n−1} Δt,
//!
//! and ψ = φ = 0 on the very first step (no A_{n−1} yet). It needs one force evaluation per step,
//! no matrix inversion beyond the constant rail mass factor, takes velocity-dependent (damping)
//! and nonlinear (Hertz) forces explicitly at full steps, and for ψ = φ = ½ it is second-order
//! accurate, undamped-neutral (|λ| = 1 exactly for ωΔt ≤ 2) and stable for ωΔt < 2.
//! When Δt changes between steps (a new communication step size), the difference term is scaled
//! by r = Δt/Δt_prev so that ψ(A_n − A_{n−1}) r keeps approximating ψ Ȧ Δt.

/// ψ and φ of Zhai's method.
pub const PSI: f64 = 0.5;
/// See [`PSI`].
pub const PHI: f64 = 0.5;

/// One Zhai step in place: `a` = A_n, `a_prev` = A_{n−1} (overwritten with A_n).
/// `dt_prev` = 0 marks the first step (ψ = φ = 0).
#[inline]
pub fn zhai_step(
    x: &mut [f64],
    v: &mut [f64],
    a: &[f64],
    a_prev: &mut [f64],
    dt: f64,
    dt_prev: f64,
) {
    let dt2 = dt * dt;
    if dt_prev > 0.0 {
        let r = dt / dt_prev;
        let cpsi = PSI * r * dt2;
        let cphi = PHI * r * dt;
        for i in 0..x.len() {
            let ai = a[i];
            let da = ai - a_prev[i];
            x[i] += v[i] * dt + 0.5 * ai * dt2 + cpsi * da;
            v[i] += ai * dt + cphi * da;
            a_prev[i] = ai;
        }
    } else {
        for i in 0..x.len() {
            let ai = a[i];
            x[i] += v[i] * dt + 0.5 * ai * dt2;
            v[i] += ai * dt;
            a_prev[i] = ai;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(omega: f64, dt: f64, steps: usize) -> (f64, f64) {
        let (mut x, mut v, mut ap) = ([1.0], [0.0], [0.0]);
        let mut dt_prev = 0.0;
        for _ in 0..steps {
            let a = [-omega * omega * x[0]];
            zhai_step(&mut x, &mut v, &a, &mut ap, dt, dt_prev);
            dt_prev = dt;
        }
        (x[0], v[0])
    }

    #[test]
    fn second_order_convergence_on_a_harmonic_oscillator() {
        let omega = 2.0 * std::f64::consts::PI;
        // At t = 0.37 (not a whole period, where errors cancel to higher order).
        let err = |n: usize| {
            let (x, _) = oscillator(omega, 0.37 / n as f64, n);
            (x - (omega * 0.37).cos()).abs()
        };
        let (e1, e2) = (err(200), err(400));
        let order = (e1 / e2).log2();
        assert!(order > 1.8 && order < 2.3, "order {order} ({e1}, {e2})");
    }

    #[test]
    fn unstable_just_beyond_omega_dt_two_and_bounded_below() {
        let (x, v) = oscillator(1.0, 1.99, 2000);
        assert!(x.abs() < 10.0 && v.abs() < 10.0);
        let (x, _) = oscillator(1.0, 2.05, 2000);
        assert!(!x.is_finite() || x.abs() > 1e6);
    }
}
