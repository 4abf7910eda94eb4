//! A box's response to the ACELA rail-seat pulse at one contact stiffness: support stiffness per
//! crosstie seat, crosstie acceleration, and the distribution of the normal contact forces in the
//! layer under the tie at the peak load. These are what the size study compares between particle
//! size factors (docs/dem-unit.md, "Size study"); they also describe any box.
//!
//! The run is the calibration's ([`crate::calibration::run_pulses`]): re-equilibration at the new
//! k_n, then `pulses` load cycles; everything is measured on the last one.

use crate::assembly::{Assembly, AssemblyError};
use crate::calibration::{reequilibrate, LoadPulse, RunSpec};
use crate::conditioning::{load_cycle, load_cycle_observed};
use crate::sim::{Sim, SimOptions};
use dem_engine::Counterpart;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Instant;

/// Corner frequency of the low-passed tie acceleration (Hz): above the wheel–rail P2 range
/// (≈ 30–100 Hz) that the track model resolves, below the kHz rattling of single stone contacts.
pub const LOW_PASS_HZ: f64 = 200.0;

/// A causal second-order Butterworth low-pass (bilinear transform), started at rest; as an
/// accelerometer's anti-alias filter it lags but does not look ahead.
#[derive(Clone, Copy, Debug)]
pub struct LowPass {
    b0: f64,
    a1: f64,
    a2: f64,
    x: [f64; 2],
    y: [f64; 2],
}

impl LowPass {
    /// The filter with corner `cutoff` (Hz) for samples `dt` (s) apart.
    pub fn new(cutoff: f64, dt: f64) -> Self {
        let k = (std::f64::consts::PI * cutoff * dt).tan();
        let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
        LowPass {
            b0: k * k * norm,
            a1: 2.0 * (k * k - 1.0) * norm,
            a2: (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm,
            x: [0.0; 2],
            y: [0.0; 2],
        }
    }

    /// Filters the next sample.
    pub fn filter(&mut self, x: f64) -> f64 {
        let y =
            self.b0 * (x + 2.0 * self.x[0] + self.x[1]) - self.a1 * self.y[0] - self.a2 * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

/// Normal contact forces of one population of contacts at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ForceStats {
    /// Number of contacts.
    pub contacts: usize,
    /// Mean normal force (N).
    pub mean: f64,
    /// Standard deviation over the mean (−).
    pub cov: f64,
    /// 95th percentile over the mean (−).
    pub p95: f64,
    /// Largest force over the mean (−).
    pub max: f64,
    /// Share of the contacts carrying more than the mean (−): the strong network.
    pub strong: f64,
}

impl ForceStats {
    /// Statistics of `forces` (N); all zero for none.
    pub fn of(mut forces: Vec<f64>) -> Self {
        let n = forces.len();
        if n == 0 {
            return ForceStats::default();
        }
        forces.sort_by(f64::total_cmp);
        let mean = forces.iter().sum::<f64>() / n as f64;
        let var = forces.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n as f64;
        let p95 = forces[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1];
        ForceStats {
            contacts: n,
            mean,
            cov: var.sqrt() / mean,
            p95: p95 / mean,
            max: forces[n - 1] / mean,
            strong: forces.iter().filter(|&&f| f > mean).count() as f64 / n as f64,
        }
    }
}

/// The response to the last pulse of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// Normal contact stiffness (N/m; k_s = k_n/2).
    pub k_n: f64,
    /// Engine time step (s).
    pub time_step: f64,
    /// Ballast support stiffness per crosstie seat (N/m): peak seat force over peak seat
    /// displacement relative to the base plate, per seat of the full crosstie (/ load share), as
    /// [`crate::calibration::CalibrationPoint::stiffness`].
    pub stiffness: f64,
    /// Ballast and subgrade together per crosstie seat (N/m).
    pub stiffness_total: f64,
    /// Permanent rail-seat displacement of the pulse (m, up positive).
    pub permanent: f64,
    /// Largest upward rail-seat acceleration over the pulse and the free gap (m/s²).
    pub acceleration_up: f64,
    /// Largest downward rail-seat acceleration (m/s², a magnitude).
    pub acceleration_down: f64,
    /// RMS rail-seat acceleration over the pulse and the free gap (m/s²).
    pub acceleration_rms: f64,
    /// Largest upward acceleration low-passed at [`LOW_PASS_HZ`] (m/s²).
    pub acceleration_up_low_pass: f64,
    /// Largest downward acceleration low-passed at [`LOW_PASS_HZ`] (m/s², a magnitude).
    pub acceleration_down_low_pass: f64,
    /// Stone–stone contacts in the layer under the tie (the tie's footprint from the base or
    /// plate up to the tie's underside) at the step nearest the peak load.
    pub under_tie: ForceStats,
    /// Stone–tie contacts at the same instant.
    pub on_tie: ForceStats,
    /// Wall time of the run (s).
    pub wall_time: f64,
}

/// The normal forces (N) of stone–stone contacts under the tie and of stone–tie contacts, from
/// the last force evaluation of `sim`.
fn contact_forces(sim: &mut Sim) -> Result<(Vec<f64>, Vec<f64>), AssemblyError> {
    let g = sim.assembly().spec.geometry;
    let tie = sim.assembly().tie();
    let plate = sim.assembly().plate();
    let base = sim.plate_height().unwrap_or(0.0);
    let w = sim.engine()?;
    let bottom = w.position(tie).z - 0.5 * g.tie_height;
    let (hl, hw) = (0.5 * g.tie_length, 0.5 * g.tie_width);
    let stone = |b: usize| b != tie && Some(b) != plate;
    let (mut under, mut on) = (Vec::new(), Vec::new());
    for c in w.contacts() {
        let Counterpart::Body(other) = c.other else {
            continue;
        };
        let p = c.point;
        if stone(c.body) && stone(other) {
            if p.x.abs() <= hl && p.y.abs() <= hw && p.z >= base && p.z <= bottom {
                under.push(c.normal_force);
            }
        } else if (c.body == tie && stone(other)) || (other == tie && stone(c.body)) {
            on.push(c.normal_force);
        }
    }
    Ok((under, on))
}

/// Runs `spec.pulses` pulses of `pulse` on `a` at contact stiffness `k_n` (after the
/// re-equilibration of [`RunSpec`]) and measures the last.
pub fn respond(
    a: &Arc<Assembly>,
    k_n: f64,
    pulse: &LoadPulse,
    spec: &RunSpec,
) -> Result<Response, AssemblyError> {
    if !(k_n.is_finite() && k_n > 0.0) {
        return Err(AssemblyError::Invalid(format!(
            "response: k_n = {k_n} N/m must be finite and > 0"
        )));
    }
    let t0 = Instant::now();
    let share = a.spec.geometry.load_share();
    let mut sim = Sim::new(
        a.clone(),
        SimOptions {
            normal_stiffness: Some(k_n),
            hold_beyond: spec.cycle.hold_beyond,
            normal_force: spec.normal_force,
            ..SimOptions::default()
        },
    )?;
    reequilibrate(&mut sim, spec)?;
    for _ in 1..spec.pulses.max(1) {
        load_cycle(&mut sim, pulse, &spec.cycle)?;
    }
    let peak_at = 0.5 * pulse.duration;
    let h = spec.cycle.step;
    let (mut up, mut down, mut sum2, mut n) = (0.0f64, 0.0f64, 0.0, 0usize);
    let (mut lp, mut up_lp, mut down_lp) = (LowPass::new(LOW_PASS_HZ, h), 0.0f64, 0.0f64);
    let mut forces = None;
    let cycle = load_cycle_observed(&mut sim, pulse, &spec.cycle, |sim, t, f| {
        let acc = sim.tie_acceleration(f);
        up = up.max(acc);
        down = down.max(-acc);
        sum2 += acc * acc;
        n += 1;
        let smooth = lp.filter(acc);
        up_lp = up_lp.max(smooth);
        down_lp = down_lp.max(-smooth);
        if forces.is_none() && t >= peak_at - 0.5 * h {
            forces = Some(contact_forces(sim)?);
        }
        Ok(())
    })?;
    let (under, on) = forces.unwrap_or_default();
    Ok(Response {
        k_n,
        time_step: sim.time_step(),
        stiffness: cycle.ballast_stiffness() / share,
        stiffness_total: cycle.stiffness() / share,
        permanent: cycle.permanent,
        acceleration_up: up,
        acceleration_down: down,
        acceleration_rms: (sum2 / n.max(1) as f64).sqrt(),
        acceleration_up_low_pass: up_lp,
        acceleration_down_low_pass: down_lp,
        under_tie: ForceStats::of(under),
        on_tie: ForceStats::of(on),
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_low_pass_has_unit_gain_at_rest_and_minus_3_db_at_its_corner() {
        let dt = 1e-5;
        let mut f = LowPass::new(LOW_PASS_HZ, dt);
        let mut y = 0.0;
        for _ in 0..20_000 {
            y = f.filter(1.0);
        }
        assert!((y - 1.0).abs() < 1e-9, "DC gain {y}");
        // a sine at the corner: amplitude 1/√2 after the transient (bilinear warping at
        // f·dt = 2e-3 shifts it by < 1e-5)
        let mut f = LowPass::new(LOW_PASS_HZ, dt);
        let w = std::f64::consts::TAU * LOW_PASS_HZ;
        let peak = (0..100_000)
            .map(|k| f.filter((w * k as f64 * dt).sin()))
            .skip(50_000)
            .fold(0.0f64, |m, y| m.max(y.abs()));
        assert!(
            (peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-4,
            "gain {peak}"
        );
    }

    #[test]
    fn force_statistics_of_a_known_sample() {
        // 1..=20 N: mean 10.5, population sd √((20² − 1)/12) = 5.766, p95 = the 19th value
        let s = ForceStats::of((1..=20).rev().map(f64::from).collect());
        assert_eq!(s.contacts, 20);
        assert!((s.mean - 10.5).abs() < 1e-12);
        assert!((s.cov - (399.0f64 / 12.0).sqrt() / 10.5).abs() < 1e-12);
        assert!((s.p95 - 19.0 / 10.5).abs() < 1e-12);
        assert!((s.max - 20.0 / 10.5).abs() < 1e-12);
        assert!((s.strong - 0.5).abs() < 1e-12);
        assert_eq!(ForceStats::of(Vec::new()), ForceStats::default());
    }
}
