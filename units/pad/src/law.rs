//! The rail pad law (seed paper, Figure 5): F = k_p Δu + c_p Δv, Δ = rail − tie, up positive.

use serde::{Deserialize, Serialize};

/// Pad stiffness per rail seat, N/m: Zhai et al. (2004, JSV 270), `../shared/reference/parameters.md` §3.
pub const DEFAULT_K_P: f64 = 6.5e7;
/// Pad damping per rail seat, N·s/m: Zhai et al. (2004).
pub const DEFAULT_C_P: f64 = 7.5e4;

/// A linear spring–dashpot pad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PadLaw {
    /// Stiffness, N/m.
    pub k_p: f64,
    /// Viscous damping, N·s/m.
    pub c_p: f64,
}

impl Default for PadLaw {
    fn default() -> Self {
        PadLaw {
            k_p: DEFAULT_K_P,
            c_p: DEFAULT_C_P,
        }
    }
}

impl PadLaw {
    /// Force on the tie, N, up positive, for relative displacement `du` = u_r − u_t (m) and
    /// relative velocity `dv` = v_r − v_t (m/s).
    pub fn force_on_tie(&self, du: f64, dv: f64) -> f64 {
        self.k_p * du + self.c_p * dv
    }

    /// Refuses negative or non-finite coefficients.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("k_p", self.k_p), ("c_p", self.c_p)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "pad parameter {name} = {v} must be finite and >= 0"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compressed_pad_pushes_tie_down() {
        let pad = PadLaw::default();
        // Rail 1 mm below the tie's rest distance: compression, tie pushed down by k_p * 1e-3.
        let f = pad.force_on_tie(-1e-3, 0.0);
        assert_eq!(f, -65_000.0);
    }

    #[test]
    fn damping_acts_on_relative_velocity() {
        let pad = PadLaw { k_p: 0.0, c_p: 2.0 };
        assert_eq!(pad.force_on_tie(0.0, 0.25), 0.5);
    }
}
