//! `cargo xtask size-study`: the particle-size study (docs/dem-unit.md, "Size study"). For each
//! size factor, a slice of the seed box (`ballast prepare --preset slice`: seed depths and
//! width along the track, 0.8 m tie stub, crushed stones poured without friction) is put on the
//! neighbours' subgrade, conditioned by [`CYCLES`] cycles at [`CONDITIONING_KN`] and measured
//! under the ACELA pulse at that k_n, at the k_n the power law K ∝ k_n^[`EXPONENT`] gives for
//! 120 MN/m per crosstie seat, and, unless that one is within 5 %, at the k_n of the power law
//! through the two (the last response says how close it came). Each factor is a resumable chain in its own folder; the summary is one CSV row
//! per factor with its difference from factor 1.0.

use crate::chain::{self, path, Step};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Conditioning cycles of every factor (the same for all: equal treatment).
pub const CYCLES: &str = "10";
/// Contact stiffness of the conditioning (N/m), the shipped box's.
pub const CONDITIONING_KN: &str = "1e7";
/// Exponent of K ∝ k_n^e that takes each box from its stiffness at [`CONDITIONING_KN`] to the
/// k_n for 120 MN/m per seat: the shipped box's calibration (docs/dem-unit.md, "Calibration").
pub const EXPONENT: &str = "0.822";

fn chain(dir: &Path, factor: &str) -> Vec<Step> {
    let file = |name: &str| dir.join(name);
    let (prepared, plate, conditioned, at_common, power, response) = (
        file("prepared.bin"),
        file("subgrade.bin"),
        file("conditioned.bin"),
        file("response-1e7.json"),
        file("response-power.json"),
        file("response.json"),
    );
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    vec![
        Step {
            what: "preparation of the slice at this size factor",
            output: prepared.clone(),
            record: None,
            args: args(&[
                "prepare",
                "--preset",
                "slice",
                "--seed",
                "1",
                "--size-scale",
                factor,
                "--out",
                &path(&prepared),
            ]),
        },
        Step {
            what: "base plate on the neighbours' subgrade (k_f, c_f × 2 seats × load share)",
            output: plate.clone(),
            record: None,
            args: args(&["subgrade", &path(&prepared), "--out", &path(&plate)]),
        },
        Step {
            what: "conditioning, a fixed number of cycles",
            output: conditioned.clone(),
            record: None,
            args: args(&[
                "condition",
                &path(&plate),
                "--kn",
                CONDITIONING_KN,
                "--cycles",
                CYCLES,
                "--out",
                &path(&conditioned),
                "--csv",
                &path(&file("conditioning.csv")),
            ]),
        },
        Step {
            what: "response to the ACELA pulse at the conditioning k_n",
            output: at_common.clone(),
            record: None,
            args: args(&[
                "response",
                &path(&conditioned),
                "--kn",
                CONDITIONING_KN,
                "--out",
                &path(&at_common),
            ]),
        },
        Step {
            what: "response at the k_n for 120 MN/m per seat (power law from the step before)",
            output: power.clone(),
            record: None,
            args: args(&[
                "response",
                &path(&conditioned),
                "--from-response",
                &path(&at_common),
                "--exponent",
                EXPONENT,
                "--out",
                &path(&power),
            ]),
        },
        Step {
            what: "response at the k_n of the power law through both responses (unless within 5 %)",
            output: response.clone(),
            record: None,
            args: args(&[
                "response",
                &path(&conditioned),
                "--from-response",
                &path(&at_common),
                &path(&power),
                "--accept-within",
                "0.05",
                "--out",
                &path(&response),
            ]),
        },
    ]
}

/// The folder of one factor's chain.
fn factor_dir(dir: &Path, factor: &str) -> PathBuf {
    dir.join(format!("f{factor}"))
}

/// Runs the chain of each factor in `factors` (in order) into its folder under `dir` with a copy
/// of the `ballast` binary `built`, then writes the summary of every factor whose chain is done
/// to `dir/size-study.csv` and returns its path.
pub fn run(built: &Path, dir: &Path, factors: &[String], prepared_only: bool) -> Result<PathBuf> {
    for f in factors {
        let d = factor_dir(dir, f);
        println!("size factor {f}: {}", d.display());
        let steps = chain(&d, f);
        // preparation and subgrade, the response as prepared, then the rest
        chain::run(built, &d, &steps[..2])?;
        chain::run(built, &d, &[as_prepared(&d)])?;
        if !prepared_only {
            chain::run(built, &d, &steps[2..])?;
        }
    }
    let csv = dir.join("size-study.csv");
    std::fs::write(&csv, summary(dir)?).with_context(|| format!("writing {}", csv.display()))?;
    Ok(csv)
}

/// The response at [`CONDITIONING_KN`] of the box on the subgrade before conditioning.
fn as_prepared(dir: &Path) -> Step {
    let (plate, out) = (
        dir.join("subgrade.bin"),
        dir.join("response-prepared-1e7.json"),
    );
    Step {
        what: "response to the ACELA pulse as prepared, at the conditioning k_n",
        output: out.clone(),
        record: None,
        args: [
            "response",
            &path(&plate),
            "--kn",
            CONDITIONING_KN,
            "--out",
            &path(&out),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    }
}

/// Columns of the summary.
const HEADER: &str = "size_factor,particles,porosity_under_tie,conditioning_last10_ratio,\
at,k_n_N_per_m,stiffness_N_per_m,stiffness_total_N_per_m,\
tie_acc_up_m_s2,tie_acc_down_m_s2,tie_acc_rms_m_s2,tie_acc_up_200hz_m_s2,tie_acc_down_200hz_m_s2,under_tie_contacts,under_tie_mean_N,\
under_tie_cov,under_tie_p95_over_mean,under_tie_max_over_mean,under_tie_strong_share,\
tie_contacts,tie_contact_mean_N,time_step_s,wall_s";

/// Mean permanent over mean elastic displacement of the last 10 cycles of a `condition` CSV.
fn last10_ratio(text: &str) -> Result<f64> {
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let last = &rows[rows.len().saturating_sub(10)..];
    anyhow::ensure!(!last.is_empty(), "no cycles in the conditioning record");
    let mean = |c: usize| last.iter().map(|r| r[c]).sum::<f64>() / last.len() as f64;
    // columns: cycle, peak force, peak displacement, permanent, elastic, …
    Ok(mean(3).abs() / mean(4))
}

/// One CSV row per finished factor (in size order) under `dir`.
fn summary(dir: &Path) -> Result<String> {
    let mut rows = Vec::new();
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let d = entry?.path();
        let read = |p: PathBuf| {
            std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))
        };
        for (order, (at, name)) in [
            ("prepared-1e7", "response-prepared-1e7.json"),
            ("1e7", "response-1e7.json"),
            ("calibrated", "response.json"),
        ]
        .into_iter()
        .enumerate()
        {
            let json = d.join(name);
            if !json.exists() {
                continue;
            }
            let doc: serde_json::Value = serde_json::from_str(&read(json)?)?;
            let ratio = match at {
                "prepared-1e7" => String::new(),
                _ => format!("{:.4}", last10_ratio(&read(d.join("conditioning.csv"))?)?),
            };
            let r = &doc["response"];
            let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
            let (u, t) = (&r["under_tie"], &r["on_tie"]);
            let f = num(&doc["size_scale"]);
            rows.push((
                (f, order),
                format!(
                    "{f},{},{:.4},{ratio},{at},{:.4e},{:.4e},{:.4e},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.2},{:.4},{:.4},{:.4},{:.4},{},{:.2},{:.4e},{:.1}",
                    doc["particles"],
                    num(&doc["checks"]["porosity"]),
                    num(&r["k_n"]),
                    num(&r["stiffness"]),
                    num(&r["stiffness_total"]),
                    num(&r["acceleration_up"]),
                    num(&r["acceleration_down"]),
                    num(&r["acceleration_rms"]),
                    num(&r["acceleration_up_low_pass"]),
                    num(&r["acceleration_down_low_pass"]),
                    u["contacts"],
                    num(&u["mean"]),
                    num(&u["cov"]),
                    num(&u["p95"]),
                    num(&u["max"]),
                    num(&u["strong"]),
                    t["contacts"],
                    num(&t["mean"]),
                    num(&r["time_step"]),
                    num(&r["wall_time"]),
                ),
            ));
        }
    }
    rows.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.0 .1.cmp(&b.0 .1)));
    let mut out = String::from(HEADER);
    out.push('\n');
    for (_, r) in rows {
        out.push_str(&r);
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_step_reads_the_file_the_step_before_wrote() {
        let steps = chain(Path::new("d"), "1.3");
        assert_eq!(chain::broken_link(&steps), None);
        assert!(steps[0]
            .args
            .windows(2)
            .any(|w| w == ["--size-scale", "1.3"]));
    }

    #[test]
    fn the_settlement_ratio_is_over_the_last_ten_cycles() {
        let mut text = String::from("cycle,f,u,permanent,elastic\n");
        for k in 1..=12 {
            // the first two cycles settle 1 mm, the last ten 0.01 mm on an elastic 0.5 mm
            let p = if k <= 2 { -1e-3 } else { -1e-5 };
            text.push_str(&format!("{k},1,1,{p},5e-4\n"));
        }
        assert!((last10_ratio(&text).unwrap() - 0.02).abs() < 1e-12);
    }
}
