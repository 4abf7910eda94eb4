//! Calibration of the contact stiffness against the ballast support stiffness (seed paper
//! Figure 3): half-sine rail-seat loads for several k_n (k_s = k_n/2), support stiffness =
//! peak force / peak displacement, a linear fit, and the k_n that gives the target.
//!
//! ## The load pulse (ACELA at 177 km/h)
//! Power-car axle ≈ 22.7 t (parameters.md §2) → wheel load P = 22.7e3 · 9.81 / 2 = 111.3 kN.
//! Rail-seat share of a wheel load on a beam on elastic supports ≈ β a / 2 (parameters.md §4)
//! with β = 1.153 m⁻¹ and a = 0.61 m: 0.352 → amplitude F ≈ 39.2 kN per rail seat.
//! Influence length: the deflection line `e^{−βx}(cos βx + sin βx)` first vanishes at
//! βx = 3π/4, L = 3π/(4β) = 2.04 m each side; the load at one seat lasts T = 2L/v =
//! 4.09 m / 49.17 m/s = 0.083 s. Pulse: F_seat(t) = −F sin(π t / T), 0 ≤ t ≤ T.
//!
//! Support stiffness is per rail seat (half tie), like the lumped unit's `k_b` and the 120 MN/m
//! of the seed's train–track model: K = max|F_seat| / max|u_tie − u_plate| of the last pulse,
//! the ballast's own compression (u_plate = 0 on a rigid base); ballast and subgrade together
//! are [`Cycle::stiffness`].
//!
//! The reported and fitted number is measured on the assembly actually run, with no similarity
//! or size factor. A box carries its load share of a full crosstie's seat force
//! ([`Geometry::load_share`]: the stub's footprint share, so that it sees a full tie's bearing
//! pressure), exactly as the DEM unit loads it in the coupled scenes; forces and stiffnesses are
//! reported per rail seat of the crosstie the box stands for (the box's force / share).

use crate::assembly::{Assembly, AssemblyError, Geometry};
use crate::conditioning::{load_cycle, Cycle, CycleSpec};
use crate::sim::{Sim, SimOptions};
use dem_engine::NormalForce;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::sync::Arc;

/// A half-sine rail-seat load.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadPulse {
    /// Peak force per rail seat (N, magnitude; applied downwards).
    pub amplitude: f64,
    /// Duration T (s).
    pub duration: f64,
}

/// Wheel load of an ACELA power car (N): 22.7 t per axle / 2 (parameters.md §2).
pub const ACELA_WHEEL_LOAD: f64 = 22.7e3 * 9.81 / 2.0;
/// β of the beam on elastic supports (1/m), parameters.md §4.
pub const BETA: f64 = 1.153;
/// Crosstie spacing (m), seed paper.
pub const TIE_SPACING: f64 = 0.61;
/// Train speed (m/s), 177 km/h.
pub const SPEED: f64 = 49.17;

impl std::fmt::Display for LoadPulse {
    /// `rail-seat half-sine of 4706.2 N per seat over 0.0831 s`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "rail-seat half-sine of {:.1} N per seat over {:.4} s",
            self.amplitude, self.duration
        )
    }
}

impl LoadPulse {
    /// The ACELA pulse (module documentation) on a box of geometry `g`: the box's load share
    /// ([`Geometry::load_share`], 1 for the seed geometry) of the full seat force.
    pub fn acela(g: &Geometry) -> Self {
        let area_ratio = g.load_share();
        let influence = 3.0 * std::f64::consts::PI / (4.0 * BETA);
        LoadPulse {
            amplitude: ACELA_WHEEL_LOAD * BETA * TIE_SPACING / 2.0 * area_ratio,
            duration: 2.0 * influence / SPEED,
        }
    }

    /// Rail-seat force at time t (N, up positive).
    pub fn force(&self, t: f64) -> f64 {
        if (0.0..=self.duration).contains(&t) {
            -self.amplitude * (std::f64::consts::PI * t / self.duration).sin()
        } else {
            0.0
        }
    }
}

/// One calibration run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationPoint {
    /// Normal contact stiffness (N/m).
    pub k_n: f64,
    /// Peak rail-seat force of the last pulse, per seat of the crosstie the box stands for (N).
    pub peak_force: f64,
    /// Peak downward rail-seat displacement of the last pulse from the rest level before it,
    /// relative to the base plate (m, magnitude; on a rigid base the displacement itself).
    pub peak_displacement: f64,
    /// Support stiffness of the ballast of this assembly per rail seat, last pulse: peak force /
    /// peak displacement relative to the base plate (N/m, [`Cycle::ballast_stiffness`]).
    pub stiffness: f64,
    /// Ballast and subgrade together per rail seat, last pulse: peak force / peak seat
    /// displacement (N/m, [`Cycle::stiffness`]); equal to `stiffness` on a rigid base. This is
    /// what a neighbouring support's k_b in series with k_f stands for.
    pub stiffness_total: f64,
    /// Rise of the rail seats while re-equilibrating at this k_n (m, up positive).
    pub reequilibration: f64,
    /// Secant ballast stiffness of each pulse, per seat of the crosstie (N/m), first to last.
    pub pulse_stiffness: Vec<f64>,
    /// Permanent displacement of each pulse (m, up positive), first to last.
    pub pulse_permanent: Vec<f64>,
    /// Engine time step of the run (s).
    pub time_step: f64,
    /// Wall time of the run (s).
    pub wall_time: f64,
}

/// Calibration result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Runs.
    pub points: Vec<CalibrationPoint>,
    /// Stiffnesses whose run the engine could not complete (N/m).
    pub failed: Vec<f64>,
    /// Fit K = intercept + slope · k_n of the ballast stiffness (N/m, −).
    pub intercept: f64,
    /// Slope of the fit (−).
    pub slope: f64,
    /// Coefficient of determination of the linear fit (−).
    pub r_squared: f64,
    /// Power-law fit K = coefficient · (k_n / 1 MN/m)^exponent (N/m).
    pub power_coefficient: f64,
    /// Exponent of the power-law fit (−); 1 = proportional.
    pub power_exponent: f64,
    /// Coefficient of determination of the power-law fit in log–log (−).
    pub power_r_squared: f64,
    /// Target support stiffness per rail seat (N/m).
    pub target: f64,
    /// Chosen k_n for the target (N/m): `k_for_target_interpolated` where the target lies between
    /// two measured points, else `k_for_target_power`.
    pub k_for_target: f64,
    /// k_n for the target by linear interpolation between the bracketing points (N/m).
    pub k_for_target_interpolated: Option<f64>,
    /// k_n for the target by the power-law fit (N/m).
    pub k_for_target_power: f64,
    /// k_n for the target by the linear fit (N/m).
    pub k_for_target_linear: f64,
}

/// Settings of a calibration run at one k_n.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Shortest re-equilibration at the new k_n, with local damping, before the pulses (s).
    pub min_reequilibration: f64,
    /// Longest re-equilibration (s).
    pub max_reequilibration: f64,
    /// Pulses; the stiffness is taken from the last (conditioned at this k_n).
    pub pulses: usize,
    /// How each pulse cycle runs.
    pub cycle: CycleSpec,
    /// Normal-force law of polyhedron contacts ([`SimOptions::normal_force`]).
    #[serde(skip)]
    pub normal_force: NormalForce,
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec {
            min_reequilibration: 0.05,
            max_reequilibration: 0.5,
            pulses: 3,
            cycle: CycleSpec::default(),
            normal_force: NormalForce::Deepest,
        }
    }
}

/// Re-equilibrates a simulation at its (new) stiffness under the tie's weight with the local
/// damping of `spec` and takes the rest state as the reference; returns the rise of the seats (m).
pub fn reequilibrate(sim: &mut Sim, spec: &RunSpec) -> Result<f64, AssemblyError> {
    let z0 = sim.seat_level();
    sim.settle_to_rest(
        spec.min_reequilibration,
        spec.max_reequilibration,
        spec.cycle.local_damping,
    )?;
    sim.rebase();
    Ok(sim.seat_level() - z0)
}

/// Re-equilibrates a simulation at its (new) stiffness under the tie's weight, then applies
/// `spec.pulses` load cycles; returns (rise of the seats while re-equilibrating (m), cycles).
pub fn run_pulses(
    sim: &mut Sim,
    pulse: &LoadPulse,
    spec: &RunSpec,
) -> Result<(f64, Vec<Cycle>), AssemblyError> {
    let rise = reequilibrate(sim, spec)?;
    let mut cycles = Vec::with_capacity(spec.pulses);
    for _ in 0..spec.pulses.max(1) {
        cycles.push(load_cycle(sim, pulse, &spec.cycle)?);
    }
    Ok((rise, cycles))
}

/// Runs the calibration for the stiffnesses `ks` (k_s = k_n/2, Δt ∝ 1/√k_n), each from the
/// stored state of `a`: re-equilibration at the new k_n, `spec.pulses` pulses, stiffness of the
/// last pulse. `completed` gets the points so far after every finished k_n (so that a caller
/// can keep them on disk: a stiff k_n of a large assembly runs for an hour).
pub fn calibrate(
    a: &Arc<Assembly>,
    ks: &[f64],
    target: f64,
    pulse: &LoadPulse,
    spec: &RunSpec,
    mut progress: impl FnMut(&str),
    mut completed: impl FnMut(&[CalibrationPoint]),
) -> Result<Calibration, AssemblyError> {
    let share = a.spec.geometry.load_share();
    let mut points = Vec::new();
    let mut failed = Vec::new();
    for &k in ks {
        let t0 = std::time::Instant::now();
        let mut sim = Sim::new(
            a.clone(),
            SimOptions {
                normal_stiffness: Some(k),
                hold_beyond: spec.cycle.hold_beyond,
                normal_force: spec.normal_force,
                ..SimOptions::default()
            },
        )?;
        let (rise, cycles) = match run_pulses(&mut sim, pulse, spec) {
            Ok(x) => x,
            Err(e) => {
                // a run the engine could not complete (see Sim::advance) is reported and left out
                progress(&format!(
                    "k_n {k:.3e} N/m: run failed, left out of the fit: {e}"
                ));
                failed.push(k);
                continue;
            }
        };
        let last = cycles.last().expect("at least one pulse");
        let stiffness = last.ballast_stiffness() / share;
        let p = CalibrationPoint {
            k_n: k,
            peak_force: last.peak_force / share,
            peak_displacement: last.peak_ballast_displacement,
            stiffness,
            stiffness_total: last.stiffness() / share,
            reequilibration: rise,
            pulse_stiffness: cycles
                .iter()
                .map(|c| c.ballast_stiffness() / share)
                .collect(),
            pulse_permanent: cycles.iter().map(|c| c.permanent).collect(),
            time_step: sim.time_step(),
            wall_time: t0.elapsed().as_secs_f64(),
        };
        let ks: Vec<String> = p
            .pulse_stiffness
            .iter()
            .map(|x| format!("{:.4e}", x))
            .collect();
        let us: Vec<String> = p
            .pulse_permanent
            .iter()
            .map(|x| format!("{:+.4}", x * 1e3))
            .collect();
        progress(&format!(
            "k_n {k:.3e} N/m (Δt {:.3e} s): re-equilibration {:+.4} mm; pulses K [{}] N/m, permanent [{}] mm; last: peak {:.1} N, {:.4e} m, ballast K {stiffness:.4e} N/m, with the subgrade {:.4e} N/m ({:.1} s wall)",
            p.time_step,
            rise * 1e3,
            ks.join(", "),
            us.join(", "),
            p.peak_force,
            p.peak_displacement,
            p.stiffness_total,
            p.wall_time
        ));
        points.push(p);
        completed(&points);
    }
    if points.len() < 2 {
        return Err(AssemblyError::Invalid(format!(
            "calibration needs two completed runs; failed: {failed:?}"
        )));
    }
    Ok(fit(points, failed, target))
}

/// Fits the ballast stiffness K(k_n) of `points` (linear and power law) and picks the k_n for `target`: linear
/// interpolation between the two measured points that bracket it (in k_n order), else the
/// power-law fit.
pub fn fit(mut points: Vec<CalibrationPoint>, failed: Vec<f64>, target: f64) -> Calibration {
    points.sort_by(|a, b| a.k_n.total_cmp(&b.k_n));
    let x: Vec<f64> = points.iter().map(|p| p.k_n).collect();
    let y: Vec<f64> = points.iter().map(|p| p.stiffness).collect();
    let (intercept, slope, r_squared) = linear_fit(&x, &y);
    let lx: Vec<f64> = x.iter().map(|v| (v / 1e6).ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let (la, power_exponent, power_r_squared) = linear_fit(&lx, &ly);
    let power_coefficient = la.exp();
    let k_for_target_power = 1e6 * (target / power_coefficient).powf(1.0 / power_exponent);
    let k_for_target_interpolated = x.windows(2).zip(y.windows(2)).find_map(|(kx, ky)| {
        ((ky[0] - target) * (ky[1] - target) <= 0.0 && ky[0] != ky[1])
            .then(|| kx[0] + (kx[1] - kx[0]) * (target - ky[0]) / (ky[1] - ky[0]))
    });
    Calibration {
        failed,
        points,
        intercept,
        slope,
        r_squared,
        power_coefficient,
        power_exponent,
        power_r_squared,
        target,
        k_for_target: k_for_target_interpolated.unwrap_or(k_for_target_power),
        k_for_target_interpolated,
        k_for_target_power,
        k_for_target_linear: (target - intercept) / slope,
    }
}

/// Calibration points read back from [`csv`] output (pulse histories are not in the CSV).
/// Files of the older layout, whose sixth column was a full-model estimate, were all made on a
/// rigid base: their total stiffness is the ballast's.
pub fn points_from_csv(text: &str) -> Result<Vec<CalibrationPoint>, String> {
    let older = text
        .lines()
        .next()
        .is_some_and(|h| h.contains("stiffness_full_estimate"));
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", n + 1))?;
        if v.len() < 11 {
            return Err(format!("line {}: {} columns, expected 11", n + 1, v.len()));
        }
        points.push(CalibrationPoint {
            k_n: v[0],
            peak_force: v[2],
            peak_displacement: v[3],
            stiffness: v[4],
            stiffness_total: if older { v[4] } else { v[5] },
            reequilibration: v[6],
            pulse_stiffness: vec![v[7]],
            pulse_permanent: vec![v[8]],
            time_step: v[9],
            wall_time: v[10],
        });
    }
    Ok(points)
}

/// Least-squares line y = a + b x; returns (a, b, r²).
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let a = my - b * mx;
    let r2 = if syy > 0.0 && sxx > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    (a, b, r2)
}

/// CSV of the runs (stiffness columns: last pulse).
pub fn csv(c: &Calibration) -> String {
    points_csv(&c.points)
}

/// CSV of calibration points, in [`csv`]'s layout (what [`points_from_csv`] reads).
pub fn points_csv(points: &[CalibrationPoint]) -> String {
    let mut s = String::from(
        "k_n_N_per_m,k_s_N_per_m,peak_force_N,peak_displacement_m,ballast_stiffness_N_per_m,total_stiffness_N_per_m,reequilibration_m,first_pulse_stiffness_N_per_m,last_pulse_permanent_m,time_step_s,wall_s\n",
    );
    for p in points {
        let _ = writeln!(
            s,
            "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.1}",
            p.k_n,
            0.5 * p.k_n,
            p.peak_force,
            p.peak_displacement,
            p.stiffness,
            p.stiffness_total,
            p.reequilibration,
            p.pulse_stiffness.first().copied().unwrap_or(f64::NAN),
            p.pulse_permanent.last().copied().unwrap_or(f64::NAN),
            p.time_step,
            p.wall_time
        );
    }
    s
}

/// SVG plot: ballast support stiffness vs k_n, fit line, target line, chosen k_n.
pub fn svg(c: &Calibration) -> String {
    let (w, h, m) = (640.0, 440.0, 64.0);
    let xmax = c
        .points
        .iter()
        .map(|p| p.k_n)
        .fold(c.k_for_target.max(0.0), f64::max)
        * 1.15;
    let ymax = c
        .points
        .iter()
        .map(|p| p.stiffness)
        .fold(c.target, f64::max)
        * 1.15;
    let px = |x: f64| m + (w - 2.0 * m) * x / xmax;
    let py = |y: f64| h - m - (h - 2.0 * m) * y / ymax;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let _ = writeln!(
        s,
        "<line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>",
        h - m,
        w - m,
        h - m
    );
    let _ = writeln!(
        s,
        "<line x1=\"{m}\" y1=\"{m}\" x2=\"{m}\" y2=\"{}\" stroke=\"black\"/>",
        h - m
    );
    for k in 0..=5 {
        let x = xmax * k as f64 / 5.0;
        let y = ymax * k as f64 / 5.0;
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{:.1}</text>",
            px(x),
            h - m + 18.0,
            x / 1e6
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{:.0}</text>",
            m - 6.0,
            py(y) + 4.0,
            y / 1e6
        );
    }
    let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">normal contact stiffness k_n (MN/m), k_s = k_n/2</text>", w / 2.0, h - 15.0);
    let _ = writeln!(s, "<text x=\"15\" y=\"{}\" transform=\"rotate(-90 15 {})\" text-anchor=\"middle\">ballast support stiffness per rail seat (MN/m)</text>", h / 2.0, h / 2.0);
    let _ = writeln!(s, "<line x1=\"{m}\" y1=\"{:.1}\" x2=\"{}\" y2=\"{:.1}\" stroke=\"gray\" stroke-dasharray=\"6 4\"/>", py(c.target), w - m, py(c.target));
    let _ = writeln!(s, "<line x1=\"{:.1}\" y1=\"{m}\" x2=\"{:.1}\" y2=\"{}\" stroke=\"gray\" stroke-dasharray=\"6 4\"/>", px(c.k_for_target), px(c.k_for_target), h - m);
    let _ = writeln!(
        s,
        "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"steelblue\" stroke-dasharray=\"3 3\"/>",
        px(0.0),
        py(c.intercept.max(0.0)),
        px(xmax),
        py((c.intercept + c.slope * xmax).min(ymax))
    );
    let curve: Vec<String> = (1..=100)
        .map(|i| {
            let x = xmax * i as f64 / 100.0;
            let y = (c.power_coefficient * (x / 1e6).powf(c.power_exponent)).min(ymax);
            format!("{:.1},{:.1}", px(x), py(y))
        })
        .collect();
    let _ = writeln!(
        s,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"darkorange\"/>",
        curve.join(" ")
    );
    for p in &c.points {
        let _ = writeln!(
            s,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"crimson\"/>",
            px(p.k_n),
            py(p.stiffness)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"darkorange\">power: K = {:.3} MN/m · (k_n / 1 MN/m)^{:.3} (r² log = {:.4}); target at k_n = {:.2} MN/m</text>",
        m + 10.0,
        m - 30.0,
        c.power_coefficient / 1e6,
        c.power_exponent,
        c.power_r_squared,
        c.k_for_target_power / 1e6
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\">target {:.0} MN/m (dashed) at k_n = {:.2} MN/m ({})</text>",
        m + 10.0,
        m - 44.0,
        c.target / 1e6,
        c.k_for_target / 1e6,
        if c.k_for_target_interpolated.is_some() {
            "interpolated between the measured points"
        } else {
            "power-law fit"
        }
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"steelblue\">linear: K = {:.3} MN/m + {:.3} k_n (r² = {:.4}); target at k_n = {:.2} MN/m</text>",
        m + 10.0,
        m - 14.0,
        c.intercept / 1e6,
        c.slope,
        c.r_squared,
        c.k_for_target_linear / 1e6
    );
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acela_pulse_of_the_seed_geometry() {
        let p = LoadPulse::acela(&Geometry::seed());
        assert!((p.amplitude - 39_170.0).abs() < 100.0, "{}", p.amplitude);
        assert!((p.duration - 0.0831).abs() < 1e-3, "{}", p.duration);
        assert_eq!(p.force(-1.0), 0.0);
        assert!((p.force(0.5 * p.duration) + p.amplitude).abs() < 1e-9);
    }

    #[test]
    fn target_is_interpolated_between_bracketing_points() {
        let pt = |k: f64, kf: f64| CalibrationPoint {
            k_n: k,
            peak_force: 1.0,
            peak_displacement: 1.0,
            stiffness: kf,
            stiffness_total: kf,
            reequilibration: 0.0,
            pulse_stiffness: vec![kf],
            pulse_permanent: vec![0.0],
            time_step: 1e-5,
            wall_time: 1.0,
        };
        // out of order on purpose; the target 100 lies between (16e6, 80) and (24e6, 120)
        let c = fit(
            vec![pt(24e6, 120e6), pt(1e6, 10e6), pt(16e6, 80e6)],
            vec![],
            100e6,
        );
        assert_eq!(c.k_for_target_interpolated, Some(20e6));
        assert_eq!(c.k_for_target, 20e6);
        // above every point: the power-law fit
        let c = fit(vec![pt(1e6, 10e6), pt(16e6, 80e6)], vec![], 200e6);
        assert!(c.k_for_target_interpolated.is_none());
        assert_eq!(c.k_for_target, c.k_for_target_power);
        let back = points_from_csv(&csv(&c)).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].stiffness, 80e6);
        assert_eq!(back[1].stiffness_total, 80e6);
    }

    #[test]
    fn linear_fit_recovers_a_line() {
        let (a, b, r2) = linear_fit(&[1.0, 2.0, 4.0], &[3.0, 5.0, 9.0]);
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }
}
