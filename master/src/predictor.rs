//! The first iterate of the end-of-step inputs: the previous value, or a linear or quadratic
//! extrapolation (Lagrange polynomial through the last step ends).

use crate::scene::Predictor;

/// Extrapolates to time `t` from `history` (oldest first) of (time, values); uses as many points
/// as the predictor's order allows (fewer at the start of a run).
pub fn extrapolate(kind: Predictor, history: &[(f64, Vec<f64>)], t: f64, out: &mut [f64]) {
    let points = match kind {
        Predictor::Previous => 1,
        Predictor::Linear => 2,
        Predictor::Quadratic => 3,
    }
    .min(history.len());
    let used = &history[history.len() - points..];
    out.iter_mut().for_each(|x| *x = 0.0);
    for (j, (tj, xj)) in used.iter().enumerate() {
        // Lagrange basis l_j(t) = Π_{m≠j} (t − t_m) / (t_j − t_m).
        let mut l = 1.0;
        for (m, (tm, _)) in used.iter().enumerate() {
            if m != j {
                l *= (t - tm) / (tj - tm);
            }
        }
        for (o, x) in out.iter_mut().zip(xj) {
            *o += l * x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_extrapolation_is_exact_for_a_parabola() {
        let f = |t: f64| 3.0 * t * t - 2.0 * t + 1.0;
        let h: Vec<(f64, Vec<f64>)> = [0.1, 0.2, 0.4].iter().map(|&t| (t, vec![f(t)])).collect();
        let mut out = [0.0];
        extrapolate(Predictor::Quadratic, &h, 0.5, &mut out);
        assert!((out[0] - f(0.5)).abs() < 1e-12);
        extrapolate(Predictor::Linear, &h, 0.5, &mut out);
        assert!((out[0] - (f(0.4) + (f(0.4) - f(0.2)) / 0.2 * 0.1)).abs() < 1e-12);
        extrapolate(Predictor::Previous, &h, 0.5, &mut out);
        assert_eq!(out[0], f(0.4));
    }
}
