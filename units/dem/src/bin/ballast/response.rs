//! `ballast response`: one box's response to the ACELA pulse at a contact stiffness given, taken
//! from a calibration or extrapolated from earlier responses (support stiffness, tie
//! acceleration, contact-force distribution), as JSON.

use anyhow::{bail, Context, Result};
use dem::assembly::Assembly;
use dem::calibration::{self, LoadPulse, RunSpec};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    /// Assembly file.
    assembly: PathBuf,
    /// Normal contact stiffness (N/m; k_s = k_n/2).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["calibration", "from_response"])]
    kn: Option<f64>,
    /// Calibration CSV of this assembly (`calibrate`'s): the k_n it picks for --target.
    #[arg(long, conflicts_with = "from_response")]
    calibration: Option<PathBuf>,
    /// Earlier `response --out` files of this assembly (one or two, comma separated): from one
    /// at k_n0 with stiffness K0, k_n = k_n0 · (target / K0)^(1 / --exponent); from two, the
    /// exponent of the power law through both, extrapolated from the second.
    #[arg(long, value_delimiter = ',', num_args = 1..=2)]
    from_response: Vec<PathBuf>,
    /// Exponent of K ∝ k_n^e for one --from-response (the shipped box's calibration: 0.822).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.822)]
    exponent: f64,
    /// With --from-response: when the last given response is already within this fraction of
    /// --target, write it unchanged instead of running again.
    #[arg(long, allow_negative_numbers = true)]
    accept_within: Option<f64>,
    /// Target ballast support stiffness per crosstie seat for --calibration and
    /// --from-response (N/m).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.2e8)]
    target: f64,
    /// Pulses after the re-equilibration; the response is the last pulse's.
    #[arg(long, default_value_t = 3)]
    pulses: usize,
    /// JSON file to write (the same document is printed).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// An earlier response document and its (k_n, stiffness).
fn earlier(p: &Path) -> Result<(String, f64, f64)> {
    let text = std::fs::read_to_string(p)
        .with_context(|| format!("reading the response {}", p.display()))?;
    let doc: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
    let r = &doc["response"];
    match (r["k_n"].as_f64(), r["stiffness"].as_f64()) {
        (Some(k), Some(s)) if k > 0.0 && s > 0.0 => Ok((text, k, s)),
        _ => bail!(
            "{}: no positive response.k_n and response.stiffness",
            p.display()
        ),
    }
}

/// Writes (if asked) and prints a response document.
fn emit(out: Option<&Path>, text: &str) -> Result<()> {
    if let Some(out) = out {
        std::fs::write(out, text).with_context(|| format!("writing {}", out.display()))?;
    }
    println!("{text}");
    Ok(())
}

/// The k_n of the power law through the earlier responses `from` for `args.target`, or the
/// last response itself when it is within `args.accept_within` of the target.
fn extrapolate(args: &Args) -> Result<std::result::Result<f64, String>> {
    let points = args
        .from_response
        .iter()
        .map(|p| earlier(p))
        .collect::<Result<Vec<_>>>()?;
    let (text, k1, s1) = points.last().expect("one or two").clone();
    if let Some(tol) = args.accept_within {
        if (s1 / args.target - 1.0).abs() <= tol {
            eprintln!(
                "{}: {s1:.4e} N/m at {k1:.4e} N/m is within {tol} of {:.4e} N/m: accepted",
                args.from_response.last().expect("one or two").display(),
                args.target
            );
            return Ok(Err(text));
        }
    }
    let e = match points.as_slice() {
        [(_, k0, s0), (_, k1, s1)] => (s1 / s0).ln() / (k1 / k0).ln(),
        _ => args.exponent,
    };
    if !(e > 0.0 && e.is_finite()) {
        bail!("the exponent of K ∝ k_n^e is {e}: it must be > 0 (two responses at the same k_n, or a box that softens as k_n grows?)");
    }
    let k = k1 * (args.target / s1).powf(1.0 / e);
    eprintln!("k_n {k:.4e} N/m from {s1:.4e} N/m at {k1:.4e} N/m, exponent {e:.4}");
    Ok(Ok(k))
}

/// Runs the pulses and prints (and writes) the assembly's checks with the response.
pub fn run(args: Args) -> Result<()> {
    let positive = |flag: &str, v: Option<f64>, unit: &str| match v {
        Some(v) if !(v.is_finite() && v > 0.0) => {
            bail!("{flag} must be a finite value > 0 ({unit}), got {v}")
        }
        _ => Ok(()),
    };
    positive("--kn", args.kn, "N/m")?;
    positive("--target", Some(args.target), "N/m")?;
    positive("--exponent", Some(args.exponent), "-")?;
    crate::non_negative(
        "--accept-within",
        args.accept_within,
        "fraction of --target",
    )?;
    if args.pulses == 0 {
        bail!("--pulses must be at least 1 (the response is the last pulse's), got 0");
    }
    let a = Arc::new(Assembly::read(&args.assembly)?);
    let k_n = if let Some(k) = args.kn {
        k
    } else if let Some(csv) = &args.calibration {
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
    } else if !args.from_response.is_empty() {
        match extrapolate(&args)? {
            Ok(k) => k,
            Err(accepted) => return emit(args.out.as_deref(), &accepted),
        }
    } else {
        bail!(
            "give the contact stiffness: --kn <N/m>, --calibration <csv> or --from-response <json>"
        )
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
    emit(args.out.as_deref(), &serde_json::to_string_pretty(&doc)?)
}
