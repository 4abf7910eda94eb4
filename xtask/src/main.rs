//! Workspace tasks (the cargo `xtask` convention; alias in `.cargo/config.toml`).
//!
//! - `cargo xtask fmu`: builds the release `cdylib` of every unit (packages with
//!   `[package.metadata.fmu] model-identifier`) and writes `target/fmu/<modelIdentifier>.fmu`.
//! - `cargo xtask demo`: the end-to-end demo on built-in defaults: packages the FMUs, runs
//!   `scenes/quick.toml` (mass blocks) and `scenes/quick-dem.toml` (the DEM box) through the
//!   master and writes their report to `out/quick-report/`.
//! - `cargo xtask test`: the lint gate (`cargo fmt --check`, clippy with `-D warnings`), makes
//!   sure `python3` has fmpy and libcosimpy (else a virtual environment under target/py-venv),
//!   packages every FMU, then runs the whole test suite in release.
//! - `cargo xtask default-assembly`: builds the shipped ballast box from nothing (about an hour;
//!   resumable), see [`default_box`]; `--install` copies it to `units/dem/resources/default.bin`.
//! - `cargo xtask medium-assembly`: builds and conditions the ≥ 10,000-particle seed-geometry
//!   ballast assembly (hours; resumable), see [`medium`].
//! - `cargo xtask size-study`: the particle-size study on slices of the seed box at size factors
//!   1.0, 1.3 and 1.6 (hours; resumable), see [`size_study`].
//! - `cargo xtask descriptions`: regenerates `model-descriptions/<id>/modelDescription.xml` from each
//!   unit's variable table (through the unit's own `model_description` test with `FMI_BLESS=1`).

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

mod chain;
mod default_box;
mod medium;
mod size_study;

#[derive(Parser)]
#[command(about = "Build tasks of the track co-simulation workspace")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build every unit in release and package it as `target/fmu/<modelIdentifier>.fmu`.
    Fmu {
        /// Only these model identifiers (default: all units).
        #[arg(long = "only")]
        only: Vec<String>,
    },
    /// Regenerate model-descriptions/ from the units' variable tables.
    Descriptions,
    /// The end-to-end demo on built-in defaults (builds what it needs).
    Demo,
    /// Everything CI runs: fmt and clippy checks, the Python importers, all FMUs packaged, then
    /// `cargo test --release --workspace` against them.
    Test {
        /// Extra arguments for `cargo test` (after `--`, e.g. a test name filter).
        #[arg(last = true)]
        cargo_test_args: Vec<String>,
    },
    /// Build the shipped ballast box (units/dem/resources/default.bin) from nothing: preparation,
    /// subgrade, conditioning to shakedown at the calibrated k_n (about an hour on 2 cores;
    /// rerun the same command to continue after an interruption).
    DefaultAssembly {
        /// Folder for the files of every step (the last one is `default.bin`).
        #[arg(long, default_value = "target/ballast/default")]
        out_dir: PathBuf,
        /// Copy the result to units/dem/resources/default.bin and its cycle record to
        /// units/dem/results/conditioning.csv.
        #[arg(long)]
        install: bool,
    },
    /// Build and condition the 12,399-particle seed-geometry ballast assembly (about 7-8 h on
    /// one thread; rerun the same command to continue after an interruption).
    MediumAssembly {
        /// Folder for the files of every step (the last one is `medium-shaken.bin`).
        #[arg(long, default_value = "target/ballast/medium")]
        out_dir: PathBuf,
    },
    /// The paper's spacing study over whole passages on the 12,399-particle assembly at the
    /// calibrated k_n: the medium chain, the file at 20.3 MN/m shaken down at it, the three
    /// passages (checkpointed; a rerun continues) and the report in
    /// docs/paper/medium-kn20-passage. About 30 h on one DEM thread.
    PaperMedium,
    /// The particle-size study: a slice of the seed box at each size factor, on the subgrade,
    /// conditioned, calibrated to 120 MN/m per seat and measured under the ACELA pulse (hours;
    /// rerun to continue). Writes <out-dir>/size-study.csv.
    SizeStudy {
        /// Size factors, each a chain in <out-dir>/f<factor>; run several commands with disjoint
        /// factors side by side, one thread each (RAYON_NUM_THREADS=1), to use more cores.
        #[arg(long, value_delimiter = ',', default_value = "1.6,1.3,1.0")]
        factors: Vec<String>,
        /// Folder of the chains and the summary.
        #[arg(long, default_value = "target/ballast/size-study")]
        out_dir: PathBuf,
        /// Copy the summary to units/dem/results/size-study.csv.
        #[arg(long)]
        install: bool,
        /// Only the preparation, the subgrade and the response as prepared (the cheap part).
        #[arg(long)]
        prepared_only: bool,
    },
}

/// A workspace package that is an FMU.
struct Unit {
    package: String,
    lib_name: String,
    model_identifier: String,
    manifest_dir: PathBuf,
}

struct Workspace {
    root: PathBuf,
    target: PathBuf,
    units: Vec<Unit>,
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

fn workspace() -> Result<Workspace> {
    let out = cargo()
        .args(["metadata", "--no-deps", "--format-version", "1"])
        .output()
        .context("running `cargo metadata`")?;
    if !out.status.success() {
        bail!(
            "`cargo metadata` failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
    let root = PathBuf::from(meta["workspace_root"].as_str().context("workspace_root")?);
    let target = PathBuf::from(
        meta["target_directory"]
            .as_str()
            .context("target_directory")?,
    );
    let mut units = Vec::new();
    for p in meta["packages"].as_array().context("packages")? {
        let Some(id) = p["metadata"]["fmu"]["model-identifier"].as_str() else {
            continue;
        };
        let lib = p["targets"]
            .as_array()
            .and_then(|ts| {
                ts.iter().find(|t| {
                    t["kind"]
                        .as_array()
                        .is_some_and(|k| k.iter().any(|k| k == "cdylib"))
                })
            })
            .with_context(|| {
                format!(
                    "package {} declares an FMU but has no cdylib target",
                    p["name"]
                )
            })?;
        let manifest = PathBuf::from(p["manifest_path"].as_str().context("manifest_path")?);
        units.push(Unit {
            package: p["name"].as_str().unwrap_or_default().to_string(),
            lib_name: lib["name"].as_str().unwrap_or_default().replace('-', "_"),
            model_identifier: id.to_string(),
            manifest_dir: manifest.parent().unwrap_or(Path::new(".")).to_path_buf(),
        });
    }
    units.sort_by(|a, b| a.model_identifier.cmp(&b.model_identifier));
    Ok(Workspace {
        root,
        target,
        units,
    })
}

fn run(cmd: &mut Command) -> Result<()> {
    let status = cmd.status().with_context(|| format!("running {cmd:?}"))?;
    if !status.success() {
        bail!("{cmd:?} failed with {status}");
    }
    Ok(())
}

/// A small HTML page listing the variables, for the FMU's `documentation/` folder.
fn documentation(xml: &str) -> Result<String> {
    let md = fmi::description::ModelDescription::parse(xml)?;
    let mut html = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{0}</title></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n\
         <p>Sign convention: displacements, velocities, accelerations and forces positive upward. SI units.</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>start</th><th>unit</th><th>description</th></tr>\n",
        md.model_name,
        md.description.as_deref().unwrap_or("")
    );
    for v in &md.model_variables.variables {
        html.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.causality.as_deref().unwrap_or("local"),
            v.start_text().unwrap_or(""),
            v.unit().unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        ));
    }
    html.push_str("</table></body></html>\n");
    Ok(html)
}

fn package(ws: &Workspace, only: &[String]) -> Result<()> {
    let units: Vec<&Unit> = ws
        .units
        .iter()
        .filter(|u| only.is_empty() || only.contains(&u.model_identifier))
        .collect();
    if units.is_empty() {
        let known: Vec<_> = ws
            .units
            .iter()
            .map(|u| u.model_identifier.as_str())
            .collect();
        bail!(
            "no unit matches {only:?}; units in this workspace: {}",
            known.join(", ")
        );
    }
    let mut build = cargo();
    build.args(["build", "--release"]);
    for u in &units {
        build.args(["-p", &u.package]);
    }
    run(&mut build)?;
    let out_dir = ws.target.join("fmu");
    std::fs::create_dir_all(&out_dir)?;
    for u in units {
        let id = &u.model_identifier;
        let xml_path = ws
            .root
            .join("model-descriptions")
            .join(id)
            .join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path).with_context(|| {
            format!(
                "reading {} (run `cargo xtask descriptions`)",
                xml_path.display()
            )
        })?;
        let so = ws
            .target
            .join("release")
            .join(format!("lib{}.so", u.lib_name));
        let binary = std::fs::read(&so).with_context(|| format!("reading {}", so.display()))?;
        let fmu_path = out_dir.join(format!("{id}.fmu"));
        let file = std::fs::File::create(&fmu_path)
            .with_context(|| format!("creating {}", fmu_path.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", options)?;
        zip.write_all(xml.as_bytes())?;
        zip.add_directory("binaries/", options)?;
        zip.add_directory("binaries/linux64/", options)?;
        zip.start_file(format!("binaries/linux64/{id}.so"), options)?;
        zip.write_all(&binary)?;
        zip.add_directory("documentation/", options)?;
        zip.start_file("documentation/index.html", options)?;
        zip.write_all(documentation(&xml)?.as_bytes())?;
        let resources = u.manifest_dir.join("resources");
        if resources.is_dir() {
            zip.add_directory("resources/", options)?;
            let mut entries: Vec<_> = std::fs::read_dir(&resources)?.collect::<Result<_, _>>()?;
            entries.sort_by_key(|e| e.file_name());
            for entry in entries {
                if entry.file_type()?.is_file() {
                    zip.start_file(
                        format!("resources/{}", entry.file_name().to_string_lossy()),
                        options,
                    )?;
                    zip.write_all(&std::fs::read(entry.path())?)?;
                }
            }
        }
        zip.finish()?;
        println!("wrote {}", fmu_path.display());
    }
    Ok(())
}

fn descriptions(ws: &Workspace) -> Result<()> {
    for u in &ws.units {
        run(cargo()
            .args([
                "test",
                "--quiet",
                "-p",
                &u.package,
                "--test",
                "model_description",
            ])
            .env("FMI_BLESS", "1"))?;
        println!(
            "wrote {}",
            ws.root
                .join("model-descriptions")
                .join(&u.model_identifier)
                .join("modelDescription.xml")
                .display()
        );
    }
    Ok(())
}

/// Builds the `ballast` binary in release (and the `extra` cargo arguments' packages).
fn build_ballast(ws: &Workspace, extra: &[&str]) -> Result<()> {
    run(cargo()
        .current_dir(&ws.root)
        .args([
            "build",
            "--release",
            "--quiet",
            "-p",
            "dem",
            "--bin",
            "ballast",
        ])
        .args(extra))
}

/// `cargo xtask paper-medium`: every step skips what is done, so rerunning the command after an
/// interruption continues (a passage from its last checkpoint, every 0.2 s simulated).
fn paper_medium(ws: &Workspace) -> Result<()> {
    build_ballast(ws, &["-p", "master"])?;
    let wanted = ws.root.join(medium::CALIBRATED_FILE);
    let dir = wanted.parent().expect("the file's folder");
    let file = medium::build(&ws.target.join("release").join("ballast"), dir, true)?;
    if file != wanted {
        bail!(
            "the chain ended with {}, the scenes read {}",
            file.display(),
            wanted.display()
        );
    }
    println!("assembly at the calibrated k_n: {}", file.display());
    package(ws, &[])?;
    // a copy of the master, so that a rebuild during the hours of a passage leaves it alone
    let master = dir.join("master");
    std::fs::copy(ws.target.join("release").join("master"), &master)
        .with_context(|| format!("copying the master to {}", master.display()))?;
    for spacing in ["0.51", "0.61", "0.71"] {
        let scene = format!("scenes/medium-kn20-passage-{spacing}.toml");
        let out = ws.root.join(format!("out/medium-kn20-passage-{spacing}"));
        let mut cmd = Command::new(&master);
        cmd.current_dir(&ws.root)
            .env("TRACK_COSIM_FMU_DIR", ws.target.join("fmu"));
        if out.join("summary.toml").exists() {
            println!("{scene}: done before ({}), skipped", out.display());
            continue;
        } else if out.join("checkpoint").exists() {
            println!(
                "{scene}: continuing from {}",
                out.join("checkpoint").display()
            );
            cmd.arg("resume").arg(out.join("checkpoint"));
        } else {
            println!("{scene}: running (about 6 h on one DEM thread)");
            cmd.args(["run", &scene]);
        }
        run(cmd.args(["--checkpoint-every", "2000", "--quiet"]))?;
    }
    run(Command::new(&master).current_dir(&ws.root).args([
        "report",
        "scenes/reports/medium-kn20-passage.toml",
        "--out",
        "docs/paper/medium-kn20-passage",
    ]))
}

/// The Python packages the tests drive the FMUs with: fmpy and a second importer (libcosimpy).
const PYTHON_PACKAGES: &[&str] = &["fmpy==0.3.32", "libcosimpy==0.0.6"];

/// Makes sure `python3` can import fmpy and libcosimpy: `None` if the one on PATH can, else the
/// `bin` folder of a virtual environment under target/ with them installed (made once).
fn python_with_importers(ws: &Workspace) -> Result<Option<PathBuf>> {
    let imports = |python: &Path| {
        Command::new(python)
            .args(["-c", "import fmpy, libcosimpy, numpy"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if imports(Path::new("python3")) {
        return Ok(None);
    }
    let venv = ws.target.join("py-venv");
    let bin = venv.join("bin");
    if imports(&bin.join("python3")) {
        return Ok(Some(bin));
    }
    println!(
        "python3 lacks fmpy or libcosimpy: installing {} into {}",
        PYTHON_PACKAGES.join(" "),
        venv.display()
    );
    run(Command::new("python3").arg("-m").arg("venv").arg(&venv))
        .context("creating the virtual environment (on Debian: apt-get install python3-venv)")?;
    run(Command::new(bin.join("python3"))
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(PYTHON_PACKAGES))
    .context("installing the Python packages of the tests")?;
    if !imports(&bin.join("python3")) {
        bail!(
            "{} cannot import fmpy and libcosimpy after installing them",
            bin.join("python3").display()
        );
    }
    Ok(Some(bin))
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    let ws = workspace()?;
    match cli.task {
        Task::Fmu { only } => package(&ws, &only),
        Task::Descriptions => descriptions(&ws),
        Task::Demo => {
            package(&ws, &[])?;
            let fmu_dir = ws.target.join("fmu");
            let master = |args: &[&str]| {
                let mut c = cargo();
                c.current_dir(&ws.root)
                    .args(["run", "--release", "--quiet", "-p", "master", "--"])
                    .args(args)
                    .env("TRACK_COSIM_FMU_DIR", &fmu_dir);
                c
            };
            // the mass-block passage (seconds), then the main job: the DEM box coupled under
            // crosstie 15 while the leading power car passes (about 2 min on 2 cores)
            run(&mut master(&["run", "scenes/quick.toml", "--quiet"]))?;
            run(&mut master(&["run", "scenes/quick-dem.toml", "--quiet"]))?;
            run(&mut master(&[
                "report",
                "scenes/reports/quick.toml",
                "--out",
                "out/quick-report",
            ]))
        }
        Task::Test { cargo_test_args } => {
            // the lint gate first: formatting and clippy with warnings as errors
            run(cargo()
                .current_dir(&ws.root)
                .args(["fmt", "--all", "--check"]))
            .context("`cargo fmt --all` would change files: run it, then commit")?;
            run(cargo().current_dir(&ws.root).args([
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
            .context("clippy found warnings (see above)")?;
            let python_bin = python_with_importers(&ws)?;
            package(&ws, &[])?;
            let mut test = cargo();
            test.args(["test", "--release", "--workspace"])
                .env("TRACK_COSIM_FMU_DIR", ws.target.join("fmu"));
            if let Some(bin) = python_bin {
                let path = std::env::var_os("PATH").unwrap_or_default();
                let mut paths = vec![bin];
                paths.extend(std::env::split_paths(&path));
                test.env("PATH", std::env::join_paths(paths)?);
            }
            if !cargo_test_args.is_empty() {
                test.arg("--").args(&cargo_test_args);
            }
            run(&mut test)
        }
        Task::SizeStudy {
            factors,
            out_dir,
            install,
            prepared_only,
        } => {
            build_ballast(&ws, &[])?;
            let csv = size_study::run(
                &ws.target.join("release").join("ballast"),
                &ws.root.join(out_dir),
                &factors,
                prepared_only,
            )?;
            print!("{}", std::fs::read_to_string(&csv)?);
            if install {
                let to = ws.root.join("units/dem/results/size-study.csv");
                std::fs::copy(&csv, &to)
                    .with_context(|| format!("copying {} to {}", csv.display(), to.display()))?;
                println!("installed {} as {}", csv.display(), to.display());
            }
            Ok(())
        }
        Task::DefaultAssembly { out_dir, install } => {
            build_ballast(&ws, &[])?;
            let last = default_box::build(
                &ws.target.join("release").join("ballast"),
                &ws.root.join(out_dir),
            )?;
            if install {
                let shipped = ws.root.join("units/dem/resources/default.bin");
                std::fs::copy(&last, &shipped).with_context(|| {
                    format!("copying {} to {}", last.display(), shipped.display())
                })?;
                let (record, shipped_record) = (
                    last.with_extension("csv"),
                    ws.root.join("units/dem/results/conditioning.csv"),
                );
                std::fs::copy(&record, &shipped_record).with_context(|| {
                    format!(
                        "copying {} to {}",
                        record.display(),
                        shipped_record.display()
                    )
                })?;
                println!(
                    "installed {} and its cycle record as {} and {}",
                    last.display(),
                    shipped.display(),
                    shipped_record.display()
                );
            } else {
                println!("default assembly: {}", last.display());
            }
            Ok(())
        }
        Task::MediumAssembly { out_dir } => {
            build_ballast(&ws, &[])?;
            let last = medium::build(
                &ws.target.join("release").join("ballast"),
                &ws.root.join(out_dir),
                false,
            )?;
            println!("medium assembly: {}", last.display());
            Ok(())
        }
        Task::PaperMedium => paper_medium(&ws),
    }
}
