//! `ballast`: prepare, check, calibrate and benchmark the single-crosstie ballast assembly.
//!
//! ```text
//! cargo run --release -p dem --bin ballast -- prepare --preset seed --out target/ballast/default.bin
//! cargo run --release -p dem --bin ballast -- check units/dem/resources/default.bin
//! cargo run --release -p dem --bin ballast -- check units/dem/resources/default.bin --json
//! cargo run --release -p dem --bin ballast -- calibrate --assembly units/dem/resources/default.bin
//! cargo run --release -p dem --bin ballast -- bench --assembly units/dem/resources/default.bin
//! cargo run --release -p dem --bin ballast -- stones --seed 1
//! ```
//!
//! One file per subcommand (or pair of related ones): `prepare.rs`, `edit.rs` (settle, sort,
//! subgrade), `check.rs` (and the table it prints), `condition.rs`, `calibrate.rs` (calibrate,
//! calibration-plot), `bench.rs` (bench, hold), `stones.rs` (the crushed-stone library).

mod bench;
mod calibrate;
mod check;
mod condition;
mod edit;
mod prepare;
mod response;
mod stones;

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(about = "Single-crosstie ballast DEM: prepare, check, calibrate, benchmark")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Prepares an assembly and writes it.
    Prepare(prepare::Args),
    /// Continues the final settling of an assembly (in place or to --out).
    Settle(edit::SettleArgs),
    /// Renumbers the particles of an assembly in space (as every preparation does), in place or
    /// to --out; the state is the same, body by body.
    Sort(edit::SortArgs),
    /// Prints the preparation report and the checks of an assembly against their bounds.
    Check(check::Args),
    /// Traffic conditioning: N rail-seat half-sine load cycles (ACELA, × factor), each followed by
    /// rest; prints the permanent settlement per cycle; writes the conditioned assembly.
    Condition(condition::Args),
    /// Half-sine loading for several k_n; fits support stiffness vs k_n; picks k_n for a target.
    Calibrate(calibrate::Args),
    /// One box's response to the ACELA pulse at a k_n (given or from a calibration): support
    /// stiffness, tie acceleration, contact-force distribution under the tie; JSON.
    Response(response::Args),
    /// Replaces the rigid base by a base plate on a subgrade spring–dashpot and settles.
    Subgrade(edit::SubgradeArgs),
    /// Whether two assembly files hold the same assembly bit for bit (wall-clock times aside),
    /// e.g. a rebuild and the shipped file.
    Same(edit::SameArgs),
    /// Fit and plot of a calibration CSV written by `calibrate` (SVG beside it).
    CalibrationPlot(calibrate::PlotArgs),
    /// Wall time per simulated second under a half-sine load, save/restore cost, projections.
    Bench(bench::Args),
    /// What holding the far shoulders fixed (`hold_beyond`) saves and costs: one ACELA rail-seat
    /// pulse (+ 20 ms) for each distance, against the run with every particle moving.
    Hold(bench::HoldArgs),
    /// Generates the crushed-stone library for a seed and prints its statistics per
    /// angularity class (AI, FER, faces, volume / sieve size³); `prepare --stones crushed`
    /// prepares with it.
    Stones(stones::Args),
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Prepare(a) => prepare::run(a),
        Command::Settle(a) => edit::settle(a),
        Command::Sort(a) => edit::sort(a),
        Command::Check(a) => check::run(a),
        Command::Condition(a) => condition::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Response(a) => response::run(a),
        Command::Subgrade(a) => edit::subgrade(a),
        Command::Same(a) => edit::same(a),
        Command::CalibrationPlot(a) => calibrate::plot(a),
        Command::Bench(a) => bench::run(a),
        Command::Hold(a) => bench::hold(a),
        Command::Stones(a) => stones::run(a),
    }
}

/// Refuses a flag value that is NaN or negative, naming the flag and its unit.
fn non_negative(flag: &str, value: Option<f64>, unit: &str) -> Result<()> {
    match value {
        Some(v) if v.is_nan() || v < 0.0 => bail!("{flag} must be >= 0 ({unit}), got {v}"),
        _ => Ok(()),
    }
}
