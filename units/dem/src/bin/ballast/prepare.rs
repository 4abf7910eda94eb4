//! `ballast prepare`: prepares an assembly from a preset, resumable from a checkpoint.

use crate::check::{self, Output};
use crate::non_negative;
use anyhow::{bail, Context, Result};
use clap::ValueEnum;
use dem::assembly::{Assembly, PrepSpec, StoneLibrary, MAX_PARTICLES};
use std::path::PathBuf;
use std::time::Instant;

/// Box presets.
#[derive(Clone, Copy, ValueEnum)]
pub enum Preset {
    /// The seed paper's box (5.4 m × 0.6 m, tie 2.6 m), AREMA No. 24 sizes.
    Seed,
    /// A 1.2 m × 0.3 m box with a 0.5 m tie stub and sizes × 1.6 (a few hundred particles).
    Small,
    /// A 1.0 m × 0.6 m slice of the seed box (seed depths, 0.8 m tie stub), crushed stones at
    /// true sizes poured without friction: the size study's box.
    Slice,
}

/// Stone libraries (`PrepSpec::stones`).
#[derive(Clone, Copy, ValueEnum)]
pub enum Stones {
    /// Hulls of 4–8 points or 5–8 plane cuts of an ellipsoid, unit intermediate extent (the
    /// presets').
    Hull,
    /// Crushed stones: 10–30 fracture faces, unit sieve passing size (docs/stones.md).
    Crushed,
}

#[derive(clap::Args)]
pub struct Args {
    /// Box preset.
    #[arg(long, value_enum, default_value = "seed")]
    preset: Preset,
    /// Random seed (shapes, sizes, placement).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Factor on the particle sizes (overrides the preset's).
    #[arg(long, allow_negative_numbers = true)]
    size_scale: Option<f64>,
    /// Stone library (overrides the preset's, hull).
    #[arg(long, value_enum)]
    stones: Option<Stones>,
    /// Approximate particle count; sets the size scale (overrides --size-scale).
    #[arg(long, allow_negative_numbers = true)]
    particles: Option<usize>,
    /// Height of the loose column placed per deposition lift (m; overrides the preset's).
    /// Taller lifts mean fewer lifts: each lift simulates every particle already placed.
    #[arg(long, allow_negative_numbers = true)]
    lift_height: Option<f64>,
    /// Friction coefficient while the stones are poured and compacted (overrides the preset's
    /// 0.1; lower packs denser, 0 is the densest).
    #[arg(long, allow_negative_numbers = true)]
    deposition_friction: Option<f64>,
    /// Assembly file to write.
    #[arg(long)]
    out: PathBuf,
    /// Stop cleanly after the first lift (or the compaction) that ends past this many seconds
    /// of wall time; the same command continues from `<out>.checkpoint`.
    #[arg(long, allow_negative_numbers = true)]
    max_wall: Option<f64>,
    /// Print the result (report and checks, or where a stopped preparation stands) as JSON.
    #[arg(long)]
    json: bool,
}

/// The spec of the preset with the overrides of `args`.
fn spec(args: &Args) -> Result<PrepSpec> {
    let mut spec = match args.preset {
        Preset::Seed => PrepSpec::seed_model(args.seed),
        Preset::Small => PrepSpec::small(args.seed),
        Preset::Slice => PrepSpec::slice(args.seed),
    };
    if let Some(s) = args.size_scale {
        if !(s > 0.0 && s.is_finite()) {
            bail!("--size-scale must be a positive factor on the particle sizes, got {s}");
        }
        spec.size_scale = s;
    }
    if let Some(s) = args.stones {
        spec.stones = match s {
            Stones::Hull => StoneLibrary::Hull,
            Stones::Crushed => StoneLibrary::Crushed,
        };
    }
    if let Some(n) = args.particles {
        if n == 0 || n > MAX_PARTICLES {
            bail!("--particles must be 1 to {MAX_PARTICLES}, got {n}");
        }
        let full = dem::assembly::estimated_count(&spec);
        spec.size_scale *= (full as f64 / n as f64).cbrt();
    }
    if let Some(h) = args.lift_height {
        if !(h > 0.0 && h.is_finite()) {
            bail!("--lift-height must be a positive length in metres, got {h}");
        }
        spec.lift_height = h;
    }
    if let Some(mu) = args.deposition_friction {
        if !(mu >= 0.0 && mu.is_finite()) {
            bail!("--deposition-friction must be a friction coefficient ≥ 0, got {mu}");
        }
        spec.deposition_friction = mu;
    }
    let n = dem::assembly::estimated_count(&spec);
    if n > MAX_PARTICLES {
        let flag = match args.particles {
            Some(p) => format!("--particles {p}"),
            None => format!("--size-scale {}", spec.size_scale),
        };
        bail!(
            "{flag} gives about {n} particles, more than the {MAX_PARTICLES} a preparation takes"
        );
    }
    Ok(spec)
}

/// Prepares the assembly (or continues a stopped preparation), writes it and prints its checks.
pub fn run(args: Args) -> Result<()> {
    non_negative("--max-wall", args.max_wall, "s")?;
    let spec = spec(&args)?;
    let out = &args.out;
    // every lift and the compaction leave a checkpoint: an interrupted or stopped
    // preparation continues from it when the same command runs again
    let checkpoint = out.with_extension("checkpoint");
    let t = Instant::now();
    let limit = args.max_wall.unwrap_or(f64::INFINITY);
    // a checkpoint there before that the preparation did not resume from was refused (another
    // layout or another spec): the error says why, and the command cannot continue from it
    let existed = checkpoint.exists();
    let mut resumed = false;
    let a = Assembly::prepare_resumable(
        &spec,
        Some(&checkpoint),
        |_| t.elapsed().as_secs_f64() >= limit,
        |s| {
            resumed |= s.starts_with("resumed from");
            eprintln!("[{:8.1} s] {s}", t.elapsed().as_secs_f64())
        },
    )
    .with_context(|| {
        if existed && !resumed {
            format!(
                "preparing {}: refused to continue from {} (left as it was, nothing written)",
                out.display(),
                checkpoint.display()
            )
        } else if checkpoint.exists() {
            format!(
                "preparing the assembly: the work up to the last completed phase is kept in {}; the same command continues from it",
                checkpoint.display()
            )
        } else {
            "preparing the assembly (no phase was completed, nothing was kept)".to_string()
        }
    })?;
    let Some(a) = a else {
        let wall = t.elapsed().as_secs_f64();
        if args.json {
            let doc = serde_json::json!({
                "stopped": true,
                "wall_time": wall,
                "checkpoint": checkpoint.display().to_string(),
            });
            println!("{}", serde_json::to_string_pretty(&doc)?);
        } else {
            println!(
                "stopped after {wall:.1} s wall (--max-wall); {} holds the preparation so far: run the same command to continue",
                checkpoint.display()
            );
        }
        return Ok(());
    };
    a.write(out)?;
    if checkpoint.exists() {
        std::fs::remove_file(&checkpoint)
            .with_context(|| format!("removing {}", checkpoint.display()))?;
    }
    let c = a.checks()?;
    let wrote = format!(
        "wrote {} ({} bytes): {} particles, prepared in {:.1} s wall, {:.3} s simulated",
        out.display(),
        std::fs::metadata(out).map(|m| m.len()).unwrap_or(0),
        a.particles.len(),
        a.report.wall_time,
        a.report.simulated_time
    );
    let output = if args.json {
        // stdout carries the JSON document alone
        eprintln!("{wrote}");
        Output::Json
    } else {
        println!("{wrote}\n");
        Output::Table
    };
    check::print(out, &a, &c, output)
}
