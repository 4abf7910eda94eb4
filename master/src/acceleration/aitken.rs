//! Aitken's dynamic relaxation (Irons & Tuck; Küttler & Wall 2008):
//!
//! ω_k = −ω_{k−1} · r_{k−1}ᵀ (r_k − r_{k−1}) / ‖r_k − r_{k−1}‖²,  x_{k+1} = x_k + ω_k r_k.
//!
//! The first iteration of every macro step uses the initial ω (as preCICE does).

use super::Acceleration;

/// Aitken relaxation.
#[derive(Debug, Clone)]
pub struct Aitken {
    initial_omega: f64,
    omega: f64,
    previous_residual: Vec<f64>,
    first: bool,
}

impl Aitken {
    /// With the ω of each step's first iteration.
    pub fn new(initial_omega: f64) -> Self {
        Aitken {
            initial_omega,
            omega: initial_omega,
            previous_residual: Vec::new(),
            first: true,
        }
    }
}

impl Acceleration for Aitken {
    fn name(&self) -> &'static str {
        "aitken"
    }

    fn begin_step(&mut self) {
        self.first = true;
    }

    fn update(&mut self, x: &mut [f64], x_tilde: &[f64]) -> f64 {
        let residual: Vec<f64> = x_tilde.iter().zip(x.iter()).map(|(t, x)| t - x).collect();
        if self.first || self.previous_residual.len() != residual.len() {
            self.omega = self.initial_omega;
            self.first = false;
        } else {
            let mut num = 0.0;
            let mut den = 0.0;
            for (r, p) in residual.iter().zip(&self.previous_residual) {
                let d = r - p;
                num += p * d;
                den += d * d;
            }
            if den > 0.0 {
                self.omega = -self.omega * num / den;
            }
        }
        for (xi, r) in x.iter_mut().zip(&residual) {
            *xi += self.omega * r;
        }
        self.previous_residual = residual;
        self.omega
    }

    fn save(&self) -> Vec<f64> {
        vec![self.omega]
    }

    fn restore(&mut self, data: &[f64]) {
        if let Some(&w) = data.first() {
            self.omega = w;
        }
    }
}
