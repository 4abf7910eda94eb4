//! Convergence measures on the tear variables (preCICE's absolute and relative measures), as
//! small types that a [`Criterion`] combines per variable.

use crate::scene::Combine;

/// One measure on one scalar tear variable, with residual r = x̃ − x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConvergenceMeasure {
    /// |r| ≤ limit (in the variable's unit; the seed paper: 100 N on F_a).
    Absolute(f64),
    /// |r| ≤ limit · |x̃|.
    Relative(f64),
}

impl ConvergenceMeasure {
    /// Whether the measure holds for the new value `x_tilde` and residual `r`.
    pub fn holds(&self, x_tilde: f64, r: f64) -> bool {
        match *self {
            ConvergenceMeasure::Absolute(limit) => r.abs() <= limit,
            ConvergenceMeasure::Relative(limit) => r.abs() <= limit * x_tilde.abs(),
        }
    }
}

/// The measures of one tear variable and how they combine.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// The measures (at least one).
    pub measures: Vec<ConvergenceMeasure>,
    /// All must hold, or any suffices.
    pub combine: Combine,
}

impl Criterion {
    /// Whether the variable has converged.
    pub fn holds(&self, x_tilde: f64, r: f64) -> bool {
        match self.combine {
            Combine::All => self.measures.iter().all(|m| m.holds(x_tilde, r)),
            Combine::Any => self.measures.iter().any(|m| m.holds(x_tilde, r)),
        }
    }

    /// How far from holding: the largest |r| / limit over the measures (≤ 1 means it holds
    /// for `All`); used to name the worst variable in a failure.
    pub fn ratio(&self, x_tilde: f64, r: f64) -> f64 {
        let ratios = self.measures.iter().map(|m| match *m {
            ConvergenceMeasure::Absolute(l) => r.abs() / l,
            ConvergenceMeasure::Relative(l) => r.abs() / (l * x_tilde.abs()).max(f64::MIN_POSITIVE),
        });
        match self.combine {
            Combine::All => ratios.fold(0.0, f64::max),
            Combine::Any => ratios.fold(f64::INFINITY, f64::min),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_and_relative_combine_as_all_or_any() {
        let all = Criterion {
            measures: vec![
                ConvergenceMeasure::Absolute(100.0),
                ConvergenceMeasure::Relative(1e-3),
            ],
            combine: Combine::All,
        };
        let any = Criterion {
            combine: Combine::Any,
            ..all.clone()
        };
        // |r| = 50 N on 1e4 N: absolute holds, relative (10 N) does not.
        assert!(!all.holds(1e4, 50.0));
        assert!(any.holds(1e4, 50.0));
        assert!(all.holds(1e6, 50.0));
        assert!((all.ratio(1e4, 50.0) - 5.0).abs() < 1e-12);
    }
}
