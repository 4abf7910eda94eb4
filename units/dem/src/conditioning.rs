//! Traffic conditioning of an assembly: ballast under a crosstie in service has been compacted by
//! many axle passages, a freshly deposited box has not (its first heavy axle leaves a permanent
//! settlement of millimetres, after which the tie hangs from the rail). Conditioning applies `N`
//! cycles of the rail-seat load pattern of the passage — a half-sine per rail seat
//! ([`LoadPulse`], the ACELA power-car axle, optionally scaled up) followed by unloaded rest — and
//! stores the state after the last cycle as the assembly's settled state.
//!
//! One cycle ([`load_cycle`]): the pulse with first-order hold over steps of
//! [`CycleSpec::step`]; `gap` s free (undamped, no load; the tie rebounds and rings down with the
//! contact damping); then Cundall local damping until the assembly is at rest by the
//! preparation's thresholds. The permanent displacement of the cycle is the change of the rail-seat
//! level between the rest states before and after it (m, up positive; a settlement is negative).

use crate::assembly::{Assembly, AssemblyError};
use crate::calibration::LoadPulse;
use crate::sim::{Sim, SimOptions};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Instant;

/// How a load cycle is run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleSpec {
    /// Step of the first-order hold of the rail-seat force (s): 0.5 ms, ≈ 1/170 of the pulse.
    pub step: f64,
    /// Free, undamped rest after the pulse (s).
    pub gap: f64,
    /// Shortest damped rest after the gap (s).
    pub min_rest: f64,
    /// Longest damped rest (s); the cycle reports whether rest was reached.
    pub max_rest: f64,
    /// Cundall local damping of the rest (−).
    pub local_damping: f64,
    /// Far shoulders held fixed ([`SimOptions::hold_beyond`]); `None`: every particle moves.
    /// Not for [`condition`]: the lists of a held world lack the pairs of two held particles
    /// (and their histories), so its state cannot become an assembly's settled state.
    pub hold_beyond: Option<f64>,
}

impl Default for CycleSpec {
    fn default() -> Self {
        CycleSpec {
            step: 5e-4,
            gap: 0.02,
            min_rest: 0.02,
            max_rest: 0.3,
            local_damping: 0.7,
            hold_beyond: None,
        }
    }
}

/// What one load cycle did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    /// Largest |F_seat| of the pulse (N per rail seat).
    pub peak_force: f64,
    /// Largest downward rail-seat displacement during the pulse and the gap, from the rest level
    /// before the cycle (m, magnitude).
    pub peak_displacement: f64,
    /// Largest downward rail-seat displacement relative to the base plate, the ballast's own
    /// compression (m, magnitude); equal to `peak_displacement` on a rigid base.
    pub peak_ballast_displacement: f64,
    /// Rail-seat level after the cycle's rest minus the level before it (m, up positive).
    pub permanent: f64,
    /// Whether the rest thresholds were met before `max_rest`.
    pub at_rest: bool,
    /// Wall time of the cycle (s).
    pub wall_time: f64,
}

impl Cycle {
    /// Secant support stiffness per rail seat of the cycle, peak force / peak displacement (N/m):
    /// ballast and subgrade together, as the track sees the tie.
    pub fn stiffness(&self) -> f64 {
        self.peak_force / self.peak_displacement
    }

    /// Secant stiffness per rail seat of the ballast alone, peak force / peak displacement
    /// relative to the base plate (N/m): the support stiffness the calibration matches (the
    /// track unit's k_b); equal to [`Cycle::stiffness`] on a rigid base.
    pub fn ballast_stiffness(&self) -> f64 {
        self.peak_force / self.peak_ballast_displacement
    }

    /// Recovered (elastic) part of the peak displacement, peak + permanent (m).
    pub fn elastic(&self) -> f64 {
        self.peak_displacement + self.permanent
    }
}

/// Header of the cycles CSV ([`cycles_csv`]).
const CSV_HEADER: &str = "cycle,peak_force_N,peak_displacement_m,permanent_displacement_m,elastic_displacement_m,secant_stiffness_N_per_m,at_rest,wall_s,peak_ballast_displacement_m";

/// The header of CSVs written before the ballast's own displacement had a column (read with
/// `peak_ballast_displacement = peak_displacement`: those runs stood on a rigid base).
const CSV_HEADER_RIGID: &str = "cycle,peak_force_N,peak_displacement_m,permanent_displacement_m,elastic_displacement_m,secant_stiffness_N_per_m,at_rest,wall_s";

/// The cycles as CSV, one row per cycle numbered from 1 (`ballast condition --csv`): the
/// measured values and the derived elastic displacement and secant stiffness per rail seat.
pub fn cycles_csv(done: &[Cycle]) -> String {
    let mut text = format!("{CSV_HEADER}\n");
    for (k, c) in done.iter().enumerate() {
        text.push_str(&format!(
            "{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{:.2},{:.6e}\n",
            k + 1,
            c.peak_force,
            c.peak_displacement,
            c.permanent,
            c.elastic(),
            c.stiffness(),
            c.at_rest,
            c.wall_time,
            c.peak_ballast_displacement
        ));
    }
    text
}

/// The cycles of a CSV written by [`cycles_csv`] (to continue a conditioning's record); an error
/// names the line that does not parse.
pub fn read_cycles_csv(text: &str) -> Result<Vec<Cycle>, String> {
    let mut lines = text.lines();
    let fields = match lines.next() {
        Some(CSV_HEADER) => 9,
        Some(CSV_HEADER_RIGID) => 8,
        _ => return Err("not a conditioning CSV (its first line is not the cycles header)".into()),
    };
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(k, l)| {
            let bad = |what: &str| format!("line {}: {what}: {l}", k + 2);
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != fields || f[0] != (k + 1).to_string() {
                return Err(bad(&format!("expected {fields} fields, numbered in order")));
            }
            let num = |i: usize| f[i].parse::<f64>().map_err(|_| bad("not a number"));
            Ok(Cycle {
                peak_force: num(1)?,
                peak_displacement: num(2)?,
                peak_ballast_displacement: num(if fields == 9 { 8 } else { 2 })?,
                permanent: num(3)?,
                at_rest: f[6].parse().map_err(|_| bad("at_rest is not true/false"))?,
                wall_time: num(7)?,
            })
        })
        .collect()
}

/// Whether the last `window` cycles of `done` are shaken down: the magnitude of their mean
/// permanent settlement is at most `ratio` × their mean elastic displacement. A single cycle's
/// settlement scatters (contacts slip one way or the other), so the test averages over a window.
/// On the hull-stub fixture's record (`results/hull-stub-conditioning.csv`) window 10, ratio 0.02
/// first holds after cycle 44 (test), where the settlement per cycle had visibly levelled off. `false` while fewer
/// than `window` cycles are done.
pub fn shaken_down(done: &[Cycle], window: usize, ratio: f64) -> bool {
    if window == 0 || done.len() < window {
        return false;
    }
    let last = &done[done.len() - window..];
    let n = window as f64;
    let permanent = last.iter().map(|c| c.permanent).sum::<f64>() / n;
    let elastic = last.iter().map(|c| c.elastic()).sum::<f64>() / n;
    permanent.abs() <= ratio * elastic
}

/// Runs one load cycle on `sim` (see the module documentation); the rest state at its end is
/// taken as the simulation's new reference.
pub fn load_cycle(
    sim: &mut Sim,
    pulse: &LoadPulse,
    spec: &CycleSpec,
) -> Result<Cycle, AssemblyError> {
    load_cycle_observed(sim, pulse, spec, |_, _, _| Ok(()))
}

/// [`load_cycle`] that hands the simulation, the time since the cycle's start (s) and the
/// rail-seat force at that time (N per seat, up positive) to `observe` after every step of the
/// pulse and the free gap (not of the rest); observing reads, so the cycle is the same.
pub fn load_cycle_observed(
    sim: &mut Sim,
    pulse: &LoadPulse,
    spec: &CycleSpec,
    mut observe: impl FnMut(&mut Sim, f64, f64) -> Result<(), AssemblyError>,
) -> Result<Cycle, AssemblyError> {
    let t0 = Instant::now();
    let z0 = sim.seat_level();
    // the base plate's level (0 on a rigid base): the ballast's compression is the seat's
    // drop less the plate's
    let plate = |sim: &Sim| sim.plate_height().unwrap_or(0.0);
    let p0 = plate(sim);
    let h = spec.step;
    let n = (pulse.duration / h).ceil() as usize;
    let (mut fmax, mut umax, mut bmax): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut track = |sim: &Sim| {
        let drop = z0 - sim.seat_level();
        umax = umax.max(drop);
        bmax = bmax.max(drop - (p0 - plate(sim)));
    };
    for k in 0..n {
        let t = k as f64 * h;
        let f0 = pulse.force(t);
        let f1 = pulse.force((t + h).min(pulse.duration));
        sim.advance(h, f0, (f1 - f0) / h)?;
        fmax = fmax.max(f0.abs()).max(f1.abs());
        track(sim);
        observe(sim, t + h, f1)?;
    }
    let m = (spec.gap / h).ceil() as usize;
    for k in 0..m {
        sim.advance(h, 0.0, 0.0)?;
        track(sim);
        observe(sim, (n + k + 1) as f64 * h, 0.0)?;
    }
    let (at_rest, _, _) = sim.settle_to_rest(spec.min_rest, spec.max_rest, spec.local_damping)?;
    sim.rebase();
    Ok(Cycle {
        peak_force: fmax,
        peak_displacement: umax,
        peak_ballast_displacement: bmax,
        permanent: sim.seat_level() - z0,
        at_rest,
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

/// Conditions `assembly` with `cycles` load cycles of `pulse` and returns the conditioned
/// assembly, its state the rest state after the last cycle, and the cycles. With
/// `normal_stiffness` (N/m; k_s = k_n/2, Δt ∝ 1/√k_n as in [`Sim::new`]) the assembly is first
/// re-equilibrated at that contact law, which becomes the assembly's. `progress` receives one
/// line per cycle.
pub fn condition(
    assembly: &Assembly,
    pulse: &LoadPulse,
    cycles: usize,
    spec: &CycleSpec,
    normal_stiffness: Option<f64>,
    progress: impl FnMut(&str),
) -> Result<(Assembly, Vec<Cycle>), AssemblyError> {
    condition_with(
        assembly,
        pulse,
        cycles,
        spec,
        normal_stiffness,
        progress,
        |_, _| Ok(false),
    )
}

/// [`condition`] that hands the assembly conditioned so far and the cycles done to `after_cycle`
/// after every cycle (to write them as it goes: a long conditioning then loses at most one
/// cycle); `Ok(true)` from it ends the conditioning after that cycle.
pub fn condition_with(
    assembly: &Assembly,
    pulse: &LoadPulse,
    cycles: usize,
    spec: &CycleSpec,
    normal_stiffness: Option<f64>,
    mut progress: impl FnMut(&str),
    mut after_cycle: impl FnMut(&Assembly, &[Cycle]) -> Result<bool, AssemblyError>,
) -> Result<(Assembly, Vec<Cycle>), AssemblyError> {
    if !(pulse.amplitude.is_finite() && pulse.amplitude > 0.0) {
        return Err(AssemblyError::Invalid(format!(
            "conditioning amplitude {} N must be > 0",
            pulse.amplitude
        )));
    }
    if spec.hold_beyond.is_some() && normal_stiffness.is_some() {
        return Err(AssemblyError::Invalid(
            "conditioning with held far shoulders keeps their contacts as settled, at the assembly's k_n: re-equilibrate at a new k_n first (without hold_beyond)".into(),
        ));
    }
    let t0 = Instant::now();
    let mut out = assembly.clone();
    let a = Arc::new(out.clone());
    let mut sim = Sim::new(
        a,
        SimOptions {
            normal_stiffness,
            hold_beyond: spec.hold_beyond,
            ..SimOptions::default()
        },
    )?;
    if let Some(k) = normal_stiffness {
        let z0 = sim.seat_level();
        let (rest, ke, ub) = sim.settle_to_rest(0.05, 0.5, spec.local_damping)?;
        sim.rebase();
        out.spec.contact.normal_stiffness = k;
        out.spec.contact.shear_stiffness = 0.5 * k;
        out.time_step = sim.time_step();
        let line = format!(
            "re-equilibrated at k_n = {k:.4e} N/m (k_s = k_n/2, Δt {:.4e} s): seats {:+.4} mm, at rest {rest}, KE/particle {ke:.2e} J, unbalanced {ub:.4}",
            out.time_step,
            (sim.seat_level() - z0) * 1e3
        );
        progress(&line);
        out.report.log.push(line);
    }
    let mut done = Vec::with_capacity(cycles);
    let mut total = 0.0;
    for k in 1..=cycles {
        let c = load_cycle(&mut sim, pulse, spec)?;
        total += c.permanent;
        progress(&format!(
            "cycle {k}: peak {:.1} N, peak displacement {:.4} mm, permanent {:+.4} mm (total {:+.4} mm), elastic {:.4} mm, K {:.4e} N/m, at rest {}, {:.1} s wall",
            c.peak_force,
            c.peak_displacement * 1e3,
            c.permanent * 1e3,
            total * 1e3,
            c.elastic() * 1e3,
            c.stiffness(),
            c.at_rest,
            c.wall_time
        ));
        done.push(c);
        let b = conditioned(&out, &mut sim, pulse, &done, t0, spec.hold_beyond)?;
        if after_cycle(&b, &done)? || k == cycles {
            return Ok((b, done));
        }
    }
    let b = conditioned(&out, &mut sim, pulse, &done, t0, spec.hold_beyond)?;
    Ok((b, done))
}

/// `base` with the rest state of `sim` after the cycles `done` and their report line. With
/// held far shoulders (`hold_beyond`) the contacts among held particles and between held
/// particles and the walls, which the held world does not list, are put back from `base`: the
/// held particles never moved, so those contacts are exactly as settled. Their forces then
/// belong to no evaluation of the merged lists, so the state asks for a fresh one.
fn conditioned(
    base: &Assembly,
    sim: &mut Sim,
    pulse: &LoadPulse,
    done: &[Cycle],
    t0: Instant,
    hold_beyond: Option<f64>,
) -> Result<Assembly, AssemblyError> {
    let mut out = base.clone();
    out.state = sim.state_as_settled();
    if let Some(d) = hold_beyond {
        let mut held = crate::sim::held_particles(base, d);
        held.resize(out.state.position.len(), false);
        let st = &mut out.state;
        st.pairs.extend(
            base.state
                .pairs
                .iter()
                .filter(|p| held[p.i as usize] && held[p.j as usize])
                .cloned(),
        );
        st.pairs.sort_by_key(|p| (p.i, p.j));
        st.wall_pairs.extend(
            base.state
                .wall_pairs
                .iter()
                .filter(|p| held[p.i as usize])
                .cloned(),
        );
        st.wall_pairs.sort_by_key(|p| (p.i, p.j));
        st.forces_valid = false;
    }
    let wall = t0.elapsed().as_secs_f64();
    let per_cycle: Vec<String> = done
        .iter()
        .map(|c| format!("{:+.4}", c.permanent * 1e3))
        .collect();
    let total: f64 = done.iter().map(|c| c.permanent).sum();
    out.report.log.push(format!(
        "conditioned: {} cycles of a {:.1} N × {:.4} s rail-seat half-sine, permanent displacement per cycle (mm) [{}], total {:+.4} mm, {wall:.1} s wall",
        done.len(),
        pulse.amplitude,
        pulse.duration,
        per_cycle.join(", "),
        total * 1e3
    ));
    out.report.wall_time += wall;
    out.report.simulated_time += sim.time();
    out.report.steps += sim.engine()?.state().step;
    if let Some(last) = done.last() {
        out.report.settled = last.at_rest;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(peak: f64, permanent: f64) -> Cycle {
        Cycle {
            peak_ballast_displacement: peak,
            peak_force: 1.0,
            peak_displacement: peak,
            permanent,
            at_rest: true,
            wall_time: 0.0,
        }
    }

    #[test]
    fn shaken_down_needs_a_full_window_of_small_mean_settlement() {
        // settling: 0.5 mm per cycle on 4 mm elastic (12.5 %), then ±0.05 mm scatter around zero
        let mut done: Vec<Cycle> = (0..5).map(|_| cycle(4.5e-3, -0.5e-3)).collect();
        assert!(!shaken_down(&done, 3, 0.02));
        for k in 0..4 {
            let p = if k % 2 == 0 { -0.05e-3 } else { 0.04e-3 };
            done.push(cycle(4.0e-3 - p, p));
        }
        // last 3: +0.04, −0.05, +0.04 mm → mean +0.01 mm, 0.25 % of the 4 mm elastic part
        assert!(shaken_down(&done, 3, 0.0026));
        assert!(!shaken_down(&done, 3, 0.0024));
        // a window reaching back into the settling cycles fails
        assert!(!shaken_down(&done, 6, 0.02));
        assert!(!shaken_down(&done, 0, 1.0));
        assert!(!shaken_down(&done, 10, 1.0));
    }

    #[test]
    fn cycles_csv_reads_back_what_it_wrote() {
        let csv = include_str!("../results/hull-stub-conditioning.csv");
        let done = read_cycles_csv(csv).unwrap();
        assert_eq!(done.len(), 84);
        // the measured columns come back as written (the derived ones are recomputed from them)
        assert_eq!(read_cycles_csv(&cycles_csv(&done)).unwrap(), done);
        let measured = |t: &str| -> Vec<String> {
            t.lines()
                .map(|l| {
                    let f: Vec<&str> = l.split(',').collect();
                    [0, 1, 2, 3, 6, 7].map(|i| f[i]).join(",")
                })
                .collect()
        };
        assert_eq!(measured(&cycles_csv(&done)), measured(csv));
        assert!(read_cycles_csv("cycle,x\n")
            .unwrap_err()
            .contains("not a conditioning CSV"));
        let broken = csv.replacen("\n2,", "\n3,", 1);
        assert!(read_cycles_csv(&broken).unwrap_err().starts_with("line 3:"));
    }

    #[test]
    fn the_hull_stub_shakes_down_after_44_cycles() {
        let done = read_cycles_csv(include_str!("../results/hull-stub-conditioning.csv")).unwrap();
        assert_eq!(done.len(), 84);
        let first = (1..=done.len()).find(|&k| shaken_down(&done[..k], 10, 0.02));
        assert_eq!(first, Some(44));
        // and it stays shaken down over the next cycles
        assert!((44..=done.len()).all(|k| shaken_down(&done[..k], 10, 0.05)));
    }

    /// The record behind the load share: the true-size crushed box on the plate, its 0.5 m stub
    /// under the whole seat force × 1.25 (49 kN per seat, 1.08 MPa under the stub), 7 cycles at
    /// 60 MN/m and 34 at 80 MN/m. It never shakes down: no 10-cycle window meets 2 %, and the
    /// last ten still sink 20 % of their elastic displacement per cycle.
    #[test]
    fn the_stub_under_the_whole_seat_force_does_not_shake_down() {
        let done =
            read_cycles_csv(include_str!("../results/stub-full-force-conditioning.csv")).unwrap();
        assert_eq!(done.len(), 41);
        assert!((1..=done.len()).all(|k| !shaken_down(&done[..k], 10, 0.02)));
        let last = &done[done.len() - 10..];
        let settle = -last.iter().map(|c| c.permanent).sum::<f64>() / 10.0;
        let elastic = last.iter().map(Cycle::elastic).sum::<f64>() / 10.0;
        // measured 0.199
        assert!(settle > 0.1 * elastic, "{settle} vs {elastic}");
    }
}
