//! Constant under-relaxation: x_{k+1} = x_k + ω (x̃_k − x_k) (the seed paper: ω = 0.35).

use super::Acceleration;

/// Constant relaxation with factor ω.
#[derive(Debug, Clone)]
pub struct ConstantRelaxation {
    omega: f64,
}

impl ConstantRelaxation {
    /// ω in (0, 2].
    pub fn new(omega: f64) -> Self {
        ConstantRelaxation { omega }
    }
}

impl Acceleration for ConstantRelaxation {
    fn name(&self) -> &'static str {
        "constant"
    }

    fn update(&mut self, x: &mut [f64], x_tilde: &[f64]) -> f64 {
        for (xi, &ti) in x.iter_mut().zip(x_tilde) {
            *xi += self.omega * (ti - *xi);
        }
        self.omega
    }
}
