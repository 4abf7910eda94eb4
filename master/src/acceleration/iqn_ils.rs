//! Interface quasi-Newton with inverse Jacobian from a least-squares fit (IQN-ILS; Degroote et
//! al. 2009, preCICE's `IQNILSAcceleration`):
//!
//! V = [Δr_i], W = [Δx̃_i] (differences of successive iterates, newest first, with the columns of
//! the last `reuse` macro steps appended); solve min_α ‖V α + r_k‖ by QR (nalgebra); then
//! x_{k+1} = x̃_k + W α. Columns whose QR diagonal is tiny against their norm (|R_ii| <
//! filter · ‖v_i‖, the QR1 filter) are near-dependent and dropped; without columns the update is a
//! constant relaxation with the initial ω.

use super::Acceleration;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// One secant column pair (Δr, Δx̃).
#[derive(Debug, Clone)]
struct Column {
    dr: Vec<f64>,
    dx_tilde: Vec<f64>,
}

/// IQN-ILS acceleration.
#[derive(Debug, Clone)]
pub struct IqnIls {
    initial_omega: f64,
    reuse: usize,
    filter: f64,
    /// Columns of the current macro step, newest first.
    current: Vec<Column>,
    /// Columns of earlier macro steps, newest step first.
    previous: VecDeque<Vec<Column>>,
    last_residual: Option<Vec<f64>>,
    last_x_tilde: Option<Vec<f64>>,
    /// Columns dropped by the filter so far (for the summary).
    pub filtered: usize,
}

impl IqnIls {
    /// Initial ω, number of earlier macro steps whose columns are reused, QR1 filter threshold.
    pub fn new(initial_omega: f64, reuse: usize, filter: f64) -> Self {
        IqnIls {
            initial_omega,
            reuse,
            filter,
            current: Vec::new(),
            previous: VecDeque::new(),
            last_residual: None,
            last_x_tilde: None,
            filtered: 0,
        }
    }

    /// The least-squares quasi-Newton step, or `None` when no usable column is left.
    fn quasi_newton(&mut self, residual: &[f64], x_tilde: &[f64]) -> Option<Vec<f64>> {
        let n = residual.len();
        let mut columns: Vec<&Column> = self
            .current
            .iter()
            .chain(self.previous.iter().flatten())
            .filter(|c| c.dr.len() == n)
            .take(n)
            .collect();
        loop {
            if columns.is_empty() {
                return None;
            }
            let m = columns.len();
            let v = DMatrix::from_fn(n, m, |i, j| columns[j].dr[i]);
            let qr = v.clone().qr();
            let r = qr.r();
            let bad = (0..m).find(|&i| {
                let norm = v.column(i).norm();
                r[(i, i)].abs().partial_cmp(&(self.filter * norm))
                    != Some(std::cmp::Ordering::Greater)
                    || norm == 0.0
            });
            if let Some(i) = bad {
                columns.remove(i);
                self.filtered += 1;
                continue;
            }
            let q = qr.q();
            let rhs = -(q.transpose() * DVector::from_column_slice(residual));
            let alpha = r.solve_upper_triangular(&rhs)?;
            let mut next = x_tilde.to_vec();
            for (j, c) in columns.iter().enumerate() {
                for (xi, w) in next.iter_mut().zip(&c.dx_tilde) {
                    *xi += alpha[j] * w;
                }
            }
            return Some(next);
        }
    }
}

impl Acceleration for IqnIls {
    fn name(&self) -> &'static str {
        "iqn-ils"
    }

    fn begin_step(&mut self) {
        self.current.clear();
        self.last_residual = None;
        self.last_x_tilde = None;
    }

    fn update(&mut self, x: &mut [f64], x_tilde: &[f64]) -> f64 {
        let residual: Vec<f64> = x_tilde.iter().zip(x.iter()).map(|(t, x)| t - x).collect();
        if let (Some(r0), Some(t0)) = (&self.last_residual, &self.last_x_tilde) {
            self.current.insert(
                0,
                Column {
                    dr: residual.iter().zip(r0).map(|(a, b)| a - b).collect(),
                    dx_tilde: x_tilde.iter().zip(t0).map(|(a, b)| a - b).collect(),
                },
            );
        }
        self.last_residual = Some(residual.clone());
        self.last_x_tilde = Some(x_tilde.to_vec());
        match self.quasi_newton(&residual, x_tilde) {
            Some(next) => {
                x.copy_from_slice(&next);
                1.0
            }
            None => {
                for (xi, r) in x.iter_mut().zip(&residual) {
                    *xi += self.initial_omega * r;
                }
                self.initial_omega
            }
        }
    }

    fn end_step(&mut self) {
        if self.reuse > 0 {
            let cols = std::mem::take(&mut self.current);
            if !cols.is_empty() {
                self.previous.push_front(cols);
            }
            self.previous.truncate(self.reuse);
        }
    }

    fn save(&self) -> Vec<f64> {
        let mut out = vec![self.previous.len() as f64];
        for step in &self.previous {
            out.push(step.len() as f64);
            for c in step {
                out.push(c.dr.len() as f64);
                out.extend(&c.dr);
                out.extend(&c.dx_tilde);
            }
        }
        out
    }

    fn restore(&mut self, data: &[f64]) {
        self.previous.clear();
        let mut it = data.iter().copied();
        let steps = it.next().unwrap_or(0.0) as usize;
        for _ in 0..steps {
            let cols = it.next().unwrap_or(0.0) as usize;
            let mut step = Vec::with_capacity(cols);
            for _ in 0..cols {
                let n = it.next().unwrap_or(0.0) as usize;
                let dr: Vec<f64> = it.by_ref().take(n).collect();
                let dx_tilde: Vec<f64> = it.by_ref().take(n).collect();
                step.push(Column { dr, dx_tilde });
            }
            self.previous.push_back(step);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependent_columns_are_filtered() {
        let mut acc = IqnIls::new(0.5, 0, 1e-6);
        // G(x) = 0.5 x in both components, iterates along one direction only: the second
        // difference column is parallel to the first and must be dropped.
        let mut x = vec![1.0, 1.0];
        acc.begin_step();
        for _ in 0..3 {
            let xt: Vec<f64> = x.iter().map(|v| 0.5 * v).collect();
            acc.update(&mut x, &xt);
        }
        assert!(acc.filtered > 0);
        assert!(x.iter().all(|v| v.abs() < 1e-9), "{x:?}");
    }
}
