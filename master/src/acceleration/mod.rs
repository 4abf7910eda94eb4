//! Relaxation and acceleration of the coupling iterates, one method per file behind one trait
//! (the layout of preCICE's `src/acceleration/`).
//!
//! Notation (per macro step, iteration k): x_k is the tear vector the units were stepped with,
//! x̃_k = G(x_k) the values their outputs give back, r_k = x̃_k − x_k the residual.

mod aitken;
mod constant;
mod iqn_ils;

pub use aitken::Aitken;
pub use constant::ConstantRelaxation;
pub use iqn_ils::IqnIls;

use crate::scene::AccelerationConfig;

/// A method that computes the next iterate x_{k+1} from x_k and x̃_k.
pub trait Acceleration: Send {
    /// Short name for logs.
    fn name(&self) -> &'static str;

    /// Called before the first iteration of every macro step.
    fn begin_step(&mut self) {}

    /// Overwrites `x` (= x_k) with x_{k+1}; returns the effective relaxation factor of this
    /// update for the coupling log (1 for a full quasi-Newton step).
    fn update(&mut self, x: &mut [f64], x_tilde: &[f64]) -> f64;

    /// Called when a macro step has converged (a method may keep information for later steps).
    fn end_step(&mut self) {}

    /// The state to carry across a checkpoint (empty if none).
    fn save(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Restores what [`Acceleration::save`] returned.
    fn restore(&mut self, _data: &[f64]) {}
}

/// Builds the method a scene asks for.
pub fn from_config(config: &AccelerationConfig) -> Box<dyn Acceleration> {
    match *config {
        AccelerationConfig::Constant { omega } => Box::new(ConstantRelaxation::new(omega)),
        AccelerationConfig::Aitken { initial_omega } => Box::new(Aitken::new(initial_omega)),
        AccelerationConfig::IqnIls {
            initial_omega,
            reuse,
            filter,
        } => Box::new(IqnIls::new(initial_omega, reuse, filter)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G(x) = A x + b with a contraction that plain fixed-point iteration handles slowly.
    fn g(x: &[f64]) -> Vec<f64> {
        vec![0.9 * x[0] - 0.3 * x[1] + 1.0, 0.2 * x[0] + 0.8 * x[1] - 2.0]
    }

    fn iterations(acc: &mut dyn Acceleration) -> usize {
        let mut x = vec![0.0, 0.0];
        acc.begin_step();
        for k in 1..=500 {
            let xt = g(&x);
            let r = ((xt[0] - x[0]).powi(2) + (xt[1] - x[1]).powi(2)).sqrt();
            if r < 1e-10 {
                acc.end_step();
                return k;
            }
            acc.update(&mut x, &xt);
        }
        500
    }

    #[test]
    fn aitken_and_iqn_ils_need_fewer_iterations_than_constant_relaxation() {
        let constant = iterations(&mut ConstantRelaxation::new(0.35));
        let aitken = iterations(&mut Aitken::new(0.35));
        let iqn = iterations(&mut IqnIls::new(0.35, 0, 1e-10));
        assert!(aitken < constant, "aitken {aitken} constant {constant}");
        // A linear 2-d problem: IQN-ILS is exact after two secant columns.
        assert!(iqn <= 4, "iqn {iqn}");
    }
}
