//! `ballast response`: one box's response to the ACELA pulse at a contact stiffness given or
//! taken from a calibration (support stiffness, tie acceleration, contact-force distribution),
//! as JSON.

use anyhow::{bail, Context, Result};
use dem::assembly::Assembly;
use dem::calibration::{self, LoadPulse, RunSpec};
use std::path::PathBuf;
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    /// Assembly file.
    assembly: PathBuf,
    /// Normal contact stiffness (N/m; k_s = k_n/2).
    #[arg(long, conflicts_with = "calibration")]
    kn: Option<f64>,
    /// Calibration CSV of this assembly (`calibrate`'s): the k_n it picks for --target.
    #[arg(long)]
    calibration: Option<PathBuf>,
    /// An earlier `response --out` of this assembly at k_n0 with stiffness K0: k_n = k_n0 ·
    /// (target / K0)^(1 / --exponent), the power law of a calibration.
    #[arg(long, conflicts_with_all = ["kn", "calibration"])]
    from_response: Option<PathBuf>,
    /// Exponent of K ∝ k_n^e for --from-response (the shipped box's calibration: 0.822).
    #[arg(long, default_value_t = 0.822)]
    exponent: f64,
    /// Target ballast support stiffness per crosstie seat for --calibration and
    /// --from-response (N/m).
    #[arg(long, default_value_t = 1.2e8)]
    target: f64,
    /// Pulses after the re-equilibration; the response is the last pulse's.
    #[arg(long, default_value_t = 3)]
    pulses: usize,
    /// JSON file to write (the same document is printed).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the pulses and prints (and writes) the assembly's checks with the response.
pub fn run(args: Args) -> Result<()> {
    let a = Arc::new(Assembly::read(&args.assembly)?);
    let k_n = match (args.kn, &args.calibration) {
        (Some(k), _) => k,
        (None, None) if args.from_response.is_some() => {
            let p = args.from_response.as_ref().expect("checked");
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("reading the response {}", p.display()))?;
            let doc: serde_json::Value =
                serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
            let (k0, s0) = (
                doc["response"]["k_n"].as_f64(),
                doc["response"]["stiffness"].as_f64(),
            );
            let (Some(k0), Some(s0)) = (k0, s0) else {
                bail!("{}: no response.k_n and response.stiffness", p.display());
            };
            if !(args.exponent > 0.0 && args.exponent.is_finite() && s0 > 0.0) {
                bail!(
                    "--exponent {} and the stiffness {s0} N/m of {} must be > 0",
                    args.exponent,
                    p.display()
                );
            }
            let k = k0 * (args.target / s0).powf(1.0 / args.exponent);
            eprintln!(
                "k_n {k:.4e} N/m from {}: {s0:.4e} N/m at {k0:.4e} N/m, exponent {}",
                p.display(),
                args.exponent
            );
            k
        }
        (None, Some(csv)) => {
            let text = std::fs::read_to_string(csv)
                .with_context(|| format!("reading the calibration {}", csv.display()))?;
            let points = calibration::points_from_csv(&text)
                .map_err(|e| anyhow::anyhow!("{}: {e}", csv.display()))?;
            if points.len() < 2 {
                bail!(
                    "{}: a calibration needs two points to pick k_n, it has {}",
                    csv.display(),
                    points.len()
                );
            }
            calibration::fit(points, vec![], args.target).k_for_target
        }
        (None, None) => bail!(
            "give the contact stiffness: --kn <N/m>, --calibration <csv> or --from-response <json>"
        ),
    };
    let pulse = LoadPulse::acela(&a.spec.geometry);
    eprintln!("k_n {k_n:.4e} N/m, load: {pulse}");
    let spec = RunSpec {
        pulses: args.pulses,
        ..RunSpec::default()
    };
    let r = dem::response::respond(&a, k_n, &pulse, &spec)?;
    let doc = serde_json::json!({
        "assembly": args.assembly.display().to_string(),
        "size_scale": a.spec.size_scale,
        "particles": a.particles.len(),
        "load_share": a.spec.geometry.load_share(),
        "checks": a.checks()?,
        "preparation_wall_s": a.report.wall_time,
        "response": r,
    });
    let text = serde_json::to_string_pretty(&doc)?;
    if let Some(out) = &args.out {
        std::fs::write(out, &text).with_context(|| format!("writing {}", out.display()))?;
    }
    println!("{text}");
    Ok(())
}
