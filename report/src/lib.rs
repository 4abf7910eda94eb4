//! The seed paper's figures and comparison table from co-simulation results.
//!
//! A report set (TOML, see [`ReportSet`]) names result CSVs of the master and which columns hold
//! the crosstie displacement, acceleration and rail-seat reaction; [`build`] writes SVG figures and
//! `report.md` into a folder. Signal measures live in [`signal`], drawing in [`figures`].

pub mod figures;
pub mod series;
pub mod signal;

use figures::Curve;
use serde::Deserialize;
use series::Series;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// Frequencies the seed paper marks in its crosstie-acceleration spectrum (Figure 9b), Hz.
pub const PAPER_LINES_HZ: [f64; 5] = [6.0, 11.0, 13.0, 16.0, 18.0];

/// Why a report could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("report set {path}: {message}")]
    Config { path: String, message: String },
    #[error(transparent)]
    Series(#[from] series::SeriesError),
    #[error(transparent)]
    Figure(#[from] figures::FigureError),
    #[error("writing {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

/// A set of runs to report on.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSet {
    pub title: String,
    /// Train speed, m/s (for the text).
    #[serde(default = "default_speed")]
    pub speed: f64,
    #[serde(rename = "run")]
    pub runs: Vec<Run>,
    /// Folder the paths are relative to (not in the file).
    #[serde(skip)]
    pub base: PathBuf,
}

fn default_speed() -> f64 {
    49.17
}

/// One run: its result table and the roles of its columns.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    pub label: String,
    /// Result CSV of the master.
    pub results: PathBuf,
    /// `dem` or `lumped`: which ballast model sat under the coupled crosstie.
    pub model: String,
    /// Crosstie spacing, m.
    pub spacing: f64,
    /// Column of the crosstie displacement, m (up positive).
    pub displacement: String,
    /// Column of the crosstie acceleration, m/s² (up positive).
    pub acceleration: String,
    /// Column of the rail-seat reaction (force of the pad on the tie, N, up positive).
    pub reaction: String,
    /// Columns of traced particle accelerations, m/s².
    #[serde(default)]
    pub particles: Vec<String>,
    /// Optional CSV `angle_deg,value` of a local average normal contact force histogram (N).
    #[serde(default)]
    pub fabric: Option<PathBuf>,
    /// Optional wall time of the run, s, and mean coupling iterations per step.
    #[serde(default)]
    pub wall_time_s: Option<f64>,
    #[serde(default)]
    pub mean_iterations: Option<f64>,
}

impl ReportSet {
    /// Reads a report set; relative paths are taken from the file's folder.
    pub fn read(path: &Path) -> Result<ReportSet, ReportError> {
        let cfg = |message: String| ReportError::Config {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| cfg(e.to_string()))?;
        let mut set: ReportSet = toml::from_str(&text).map_err(|e| cfg(e.to_string()))?;
        set.base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        for run in &set.runs {
            if run.model != "dem" && run.model != "lumped" {
                return Err(cfg(format!(
                    "run '{}': model must be 'dem' or 'lumped', not '{}'",
                    run.label, run.model
                )));
            }
        }
        Ok(set)
    }
}

/// Measures of one run, as reported.
#[derive(Debug, Clone)]
pub struct RunMeasures {
    pub label: String,
    pub model: String,
    pub spacing: f64,
    /// Number of distinct displacement peaks (axle passages).
    pub peaks: usize,
    /// Peak downward displacement under locomotive and coach axles, m (positive numbers).
    pub peak_displacement_locomotive: f64,
    pub peak_displacement_coach: f64,
    /// Peak compressive rail-seat reaction under locomotive and coach axles, N (positive).
    pub peak_reaction_locomotive: f64,
    pub peak_reaction_coach: f64,
    /// Largest upward and downward crosstie acceleration, m/s² (both positive).
    pub max_up_acceleration: f64,
    pub max_down_acceleration: f64,
    /// For each paper line: the strongest spectral peak within ±1 Hz (Hz, relative amplitude).
    pub spectrum_matches: Vec<(f64, Option<(f64, f64)>)>,
    pub wall_time_s: Option<f64>,
    pub mean_iterations: Option<f64>,
}

/// Splits peaks (time order) into the 4 first and 4 last axles (power cars) and the rest (coaches).
fn locomotive_coach_max(peaks: &[signal::Peak]) -> (f64, f64) {
    let n = peaks.len();
    let mut loco: f64 = 0.0;
    let mut coach: f64 = 0.0;
    for (i, p) in peaks.iter().enumerate() {
        let magnitude = -p.value;
        if i < 4 || i + 4 >= n {
            loco = loco.max(magnitude);
        } else {
            coach = coach.max(magnitude);
        }
    }
    (loco, coach)
}

/// Measures a run: peaks by prominence (10 % of the largest excursion), spectra, extremes.
pub fn measure(run: &Run, data: &Series) -> Result<RunMeasures, ReportError> {
    let u = data.column(&run.displacement)?;
    let a = data.column(&run.acceleration)?;
    let f = data.column(&run.reaction)?;
    let u_min = u.iter().copied().fold(0.0, f64::min);
    let peaks = signal::downward_peaks(u, 0.1 * u_min.abs());
    let (du_loco, du_coach) = locomotive_coach_max(&peaks);
    // Reaction under each axle: the most compressive value within ±20 ms (≈ 1 m of travel, less
    // than half the shortest wheelbase) of that axle's displacement peak, so that both series
    // are split into power cars and coaches by the same axles.
    let window = if data.dt() > 0.0 {
        (0.02 / data.dt()).round() as usize
    } else {
        0
    };
    let f_peaks: Vec<signal::Peak> = peaks
        .iter()
        .map(|p| {
            let lo = p.index.saturating_sub(window);
            let hi = (p.index + window + 1).min(f.len());
            let (j, v) = (lo..hi)
                .map(|j| (j, f[j]))
                .fold(
                    (p.index, f64::INFINITY),
                    |a, b| if b.1 < a.1 { b } else { a },
                );
            signal::Peak {
                index: j,
                value: v.min(0.0),
                prominence: 0.0,
            }
        })
        .collect();
    let (df_loco, df_coach) = locomotive_coach_max(&f_peaks);
    let (freqs, amps) = signal::amplitude_spectrum(a, data.dt(), 4);
    let max_amp = amps.iter().copied().fold(0.0, f64::max).max(1e-300);
    let local = signal::spectral_peaks(&freqs, &amps, 0.0);
    let spectrum_matches = PAPER_LINES_HZ
        .iter()
        .map(|&line| {
            let best = local
                .iter()
                .filter(|(fr, _)| (fr - line).abs() <= 1.0)
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .map(|&(fr, am)| (fr, am / max_amp));
            (line, best)
        })
        .collect();
    Ok(RunMeasures {
        label: run.label.clone(),
        model: run.model.clone(),
        spacing: run.spacing,
        peaks: peaks.len(),
        peak_displacement_locomotive: du_loco,
        peak_displacement_coach: du_coach,
        peak_reaction_locomotive: df_loco,
        peak_reaction_coach: df_coach,
        max_up_acceleration: a.iter().copied().fold(0.0, f64::max),
        max_down_acceleration: -a.iter().copied().fold(0.0, f64::min),
        spectrum_matches,
        wall_time_s: run.wall_time_s,
        mean_iterations: run.mean_iterations,
    })
}

fn write_file(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Relative change from `a` to `b`, in percent.
fn change(a: f64, b: f64) -> f64 {
    (b - a) / a * 100.0
}

/// Writes the figures and `report.md` of a report set into `out`; returns the measures.
pub fn build(set: &ReportSet, out: &Path) -> Result<Vec<RunMeasures>, ReportError> {
    std::fs::create_dir_all(out).map_err(|source| ReportError::Io {
        path: out.display().to_string(),
        source,
    })?;
    let mut measures = Vec::new();
    let mut data = Vec::new();
    for run in &set.runs {
        let results = set.base.join(&run.results);
        let series = Series::read(&results)?;
        let mut m = measure(run, &series)?;
        // The master writes summary.toml beside its results; the set's values take precedence.
        if let Some(summary) = results.parent().map(|d| d.join("summary.toml")) {
            if let Ok(text) = std::fs::read_to_string(&summary) {
                if let Ok(table) = text.parse::<toml::Table>() {
                    let get = |k: &str| table.get(k).and_then(|v| v.as_float());
                    m.wall_time_s = m.wall_time_s.or(get("wall_time_s"));
                    m.mean_iterations = m.mean_iterations.or(get("mean_iterations"));
                }
            }
        }
        measures.push(m);
        data.push(series);
    }
    let mut md = String::new();
    let _ = writeln!(md, "# {}\n", set.title);
    let _ = writeln!(
        md,
        "Generated by `master report` from {} run(s). Displacements and forces up positive; peak values below are magnitudes.\n",
        set.runs.len()
    );
    // Figures per run: displacement with peaks, acceleration and its spectrum, reaction.
    for (i, (run, series)) in set.runs.iter().zip(&data).enumerate() {
        let stem = format!("run{}", i + 1);
        let u: Vec<f64> = series
            .column(&run.displacement)?
            .iter()
            .map(|v| v * 1e3)
            .collect();
        let a: Vec<f64> = series
            .column(&run.acceleration)?
            .iter()
            .map(|v| v / G)
            .collect();
        let f: Vec<f64> = series
            .column(&run.reaction)?
            .iter()
            .map(|v| v * 1e-3)
            .collect();
        let u_min = u.iter().copied().fold(0.0, f64::min);
        let peaks = signal::downward_peaks(&u, 0.1 * u_min.abs());
        let marks: Vec<(f64, f64)> = peaks
            .iter()
            .map(|p| (series.time[p.index], p.value))
            .collect();
        fn curve<'a>(time: &'a [f64], y: &'a [f64], label: &str) -> Vec<Curve<'a>> {
            vec![Curve {
                label: label.to_string(),
                x: time,
                y,
            }]
        }
        figures::lines(
            &out.join(format!("{stem}-displacement.svg")),
            &format!(
                "Crosstie displacement, {} ({} peaks)",
                run.label,
                peaks.len()
            ),
            "time (s)",
            "displacement (mm)",
            &curve(&series.time, &u, &run.label),
            &marks,
            &[],
        )?;
        figures::lines(
            &out.join(format!("{stem}-acceleration.svg")),
            &format!("Crosstie acceleration, {}", run.label),
            "time (s)",
            "acceleration (g)",
            &curve(&series.time, &a, &run.label),
            &[],
            &[],
        )?;
        let (fr, am) =
            signal::amplitude_spectrum(series.column(&run.acceleration)?, series.dt(), 4);
        let keep: Vec<usize> = (0..fr.len()).filter(|&k| fr[k] <= 40.0).collect();
        let fr: Vec<f64> = keep.iter().map(|&k| fr[k]).collect();
        let am: Vec<f64> = keep.iter().map(|&k| am[k]).collect();
        let lines: Vec<(f64, String)> = PAPER_LINES_HZ
            .iter()
            .map(|&f| (f, format!("{f} Hz")))
            .collect();
        figures::lines(
            &out.join(format!("{stem}-spectrum.svg")),
            &format!(
                "Crosstie acceleration spectrum, {} (paper's lines marked)",
                run.label
            ),
            "frequency (Hz)",
            "amplitude (m/s²)",
            &[Curve {
                label: run.label.clone(),
                x: &fr,
                y: &am,
            }],
            &[],
            &lines,
        )?;
        figures::lines(
            &out.join(format!("{stem}-reaction.svg")),
            &format!("Rail-seat reaction (pad force on tie), {}", run.label),
            "time (s)",
            "force (kN)",
            &curve(&series.time, &f, &run.label),
            &[],
            &[],
        )?;
        if !run.particles.is_empty() {
            let cols: Vec<Vec<f64>> = run
                .particles
                .iter()
                .map(|c| series.column(c).map(|v| v.iter().map(|x| x / G).collect()))
                .collect::<Result<_, _>>()?;
            let curves: Vec<Curve> = run
                .particles
                .iter()
                .zip(&cols)
                .map(|(name, y)| Curve {
                    label: name.clone(),
                    x: &series.time,
                    y,
                })
                .collect();
            figures::lines(
                &out.join(format!("{stem}-particles.svg")),
                &format!("Traced particle accelerations, {}", run.label),
                "time (s)",
                "acceleration (g)",
                &curves,
                &[],
                &[],
            )?;
        }
        if let Some(fabric) = &run.fabric {
            let table = Series::read(&set.base.join(fabric)).ok();
            if let Some(t) = table {
                if let Some(values) = t.columns.values().next() {
                    figures::rose(
                        &out.join(format!("{stem}-fabric.svg")),
                        &format!(
                            "Local average normal contact force, {} (max {:.0} N)",
                            run.label,
                            values.iter().copied().fold(0.0, f64::max)
                        ),
                        values,
                    )?;
                }
            }
        }
        let _ = writeln!(md, "## {}\n", run.label);
        let _ = writeln!(
            md,
            "![displacement]({stem}-displacement.svg)\n![acceleration]({stem}-acceleration.svg)\n![spectrum]({stem}-spectrum.svg)\n![reaction]({stem}-reaction.svg)\n"
        );
        if !run.particles.is_empty() {
            let _ = writeln!(md, "![particles]({stem}-particles.svg)\n");
        }
        if run.fabric.is_some() {
            let _ = writeln!(md, "![fabric]({stem}-fabric.svg)\n");
        }
    }
    // Comparison with the paper's stated figures.
    let _ = writeln!(md, "## Our figures beside the paper's\n");
    let _ = writeln!(md, "| run | peaks (paper: 32) | max up / down accel. (paper ≈ 0.3 g, up > down) | loco / coach peak displacement (mm) | loco / coach peak reaction (kN) | wall time (s) | iterations / step |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for m in &measures {
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} g / {:.3} g | {:.3} / {:.3} | {:.1} / {:.1} | {} | {} |",
            m.label,
            m.peaks,
            m.max_up_acceleration / G,
            m.max_down_acceleration / G,
            m.peak_displacement_locomotive * 1e3,
            m.peak_displacement_coach * 1e3,
            m.peak_reaction_locomotive * 1e-3,
            m.peak_reaction_coach * 1e-3,
            m.wall_time_s.map_or("–".into(), |w| format!("{w:.1}")),
            m.mean_iterations.map_or("–".into(), |w| format!("{w:.2}")),
        );
    }
    let _ = writeln!(md, "\n### Spectral lines (paper: 6, 11, 13, 16, 18 Hz)\n");
    let _ = writeln!(
        md,
        "| run | {} |",
        PAPER_LINES_HZ.map(|f| format!("{f} Hz")).join(" | ")
    );
    let _ = writeln!(md, "|---|{}", "---|".repeat(PAPER_LINES_HZ.len()));
    for m in &measures {
        let cells: Vec<String> = m
            .spectrum_matches
            .iter()
            .map(|(_, hit)| {
                hit.map_or("none within ±1 Hz".into(), |(f, a)| {
                    format!("{f:.2} Hz ({:.0} %)", a * 100.0)
                })
            })
            .collect();
        let _ = writeln!(md, "| {} | {} |", m.label, cells.join(" | "));
    }
    // Spacing study per model: 0.51 → 0.71 m.
    for model in ["dem", "lumped"] {
        let mut by_spacing: Vec<&RunMeasures> =
            measures.iter().filter(|m| m.model == model).collect();
        by_spacing.sort_by(|a, b| a.spacing.total_cmp(&b.spacing));
        by_spacing.dedup_by(|a, b| a.spacing == b.spacing);
        if by_spacing.len() < 2 {
            continue;
        }
        let categories: Vec<String> = by_spacing
            .iter()
            .map(|m| format!("{:.2} m", m.spacing))
            .collect();
        figures::grouped_bars(
            &out.join(format!("spacing-{model}-displacement.svg")),
            &format!("Peak crosstie displacement by spacing ({model})"),
            "displacement (mm)",
            &categories,
            &[
                (
                    "locomotive".into(),
                    by_spacing
                        .iter()
                        .map(|m| m.peak_displacement_locomotive * 1e3)
                        .collect(),
                ),
                (
                    "coach".into(),
                    by_spacing
                        .iter()
                        .map(|m| m.peak_displacement_coach * 1e3)
                        .collect(),
                ),
            ],
        )?;
        figures::grouped_bars(
            &out.join(format!("spacing-{model}-reaction.svg")),
            &format!("Peak rail-seat reaction by spacing ({model})"),
            "force (kN)",
            &categories,
            &[
                (
                    "locomotive".into(),
                    by_spacing
                        .iter()
                        .map(|m| m.peak_reaction_locomotive * 1e-3)
                        .collect(),
                ),
                (
                    "coach".into(),
                    by_spacing
                        .iter()
                        .map(|m| m.peak_reaction_coach * 1e-3)
                        .collect(),
                ),
            ],
        )?;
        let (lo, hi) = (by_spacing[0], by_spacing[by_spacing.len() - 1]);
        let _ = writeln!(md, "\n## Spacing study ({model})\n");
        let _ = writeln!(md, "![displacement](spacing-{model}-displacement.svg)\n![reaction](spacing-{model}-reaction.svg)\n");
        let _ = writeln!(
            md,
            "| quantity, {:.2} → {:.2} m | ours | paper |",
            lo.spacing, hi.spacing
        );
        let _ = writeln!(md, "|---|---|---|");
        let _ = writeln!(
            md,
            "| locomotive peak displacement | {:+.1} % | +28 % |",
            change(
                lo.peak_displacement_locomotive,
                hi.peak_displacement_locomotive
            )
        );
        let _ = writeln!(
            md,
            "| locomotive peak reaction | {:+.1} % | +42 % (conclusions: 48 %) |",
            change(lo.peak_reaction_locomotive, hi.peak_reaction_locomotive)
        );
        let _ = writeln!(
            md,
            "| coach peak displacement | {:+.1} % | (not stated) |",
            change(lo.peak_displacement_coach, hi.peak_displacement_coach)
        );
        let _ = writeln!(
            md,
            "| max crosstie acceleration | {:+.1} % | larger with spacing |",
            change(
                lo.max_up_acceleration.max(lo.max_down_acceleration),
                hi.max_up_acceleration.max(hi.max_down_acceleration)
            )
        );
    }
    write_file(&out.join("report.md"), &md)?;
    Ok(measures)
}
