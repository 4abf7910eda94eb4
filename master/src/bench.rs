//! `master bench`: the master's overhead per unit per doStep on the pad FMU (set 4 inputs,
//! doStep, get 2 outputs), beside the same loop in fmpy, timed in the same run.

use anyhow::{Context, Result};
use master::fmu::Fmu;
use std::path::PathBuf;
use std::time::Instant;

const PY: &str = r#"
import sys, time
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
path, n = sys.argv[1], int(sys.argv[2])
md = read_model_description(path)
d = extract(path)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName='pad')
s.instantiate(); s.setupExperiment(startTime=0.0); s.enterInitializationMode(); s.exitInitializationMode()
ins = [vr['u_rail'], vr['v_rail'], vr['u_tie'], vr['v_tie']]; outs = [vr['F_tie'], vr['F_rail']]
h = 1e-4; t = 0.0
t0 = time.perf_counter()
for i in range(n):
    s.setReal(ins, [1e-3, 0.0, 0.0, 0.0])
    s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    f = s.getReal(outs)
    t += h
el = time.perf_counter() - t0
print(el / n * 1e9)
"#;

pub fn run(fmu: Option<PathBuf>, steps: u64, python: bool) -> Result<()> {
    let path = fmu.unwrap_or_else(|| {
        std::env::var_os("TRACK_COSIM_FMU_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("target/fmu"))
            .join("pad.fmu")
    });
    let path = path
        .canonicalize()
        .with_context(|| format!("no pad FMU at {}", path.display()))?;
    let f = Fmu::load(&path).with_context(|| format!("loading {}", path.display()))?;
    let mut inst = f.instantiate("pad")?;
    inst.setup_experiment(0.0, None)?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    let var = |n: &str| {
        f.variable(n)
            .map(|v| v.value_reference)
            .context(n.to_string())
    };
    let ins = [var("u_rail")?, var("v_rail")?, var("u_tie")?, var("v_tie")?];
    let outs = [var("F_tie")?, var("F_rail")?];
    let mut out = [0.0; 2];
    let h = 1e-4;
    let mut t = 0.0;
    let start = Instant::now();
    for _ in 0..steps {
        inst.set_real(&ins, &[1e-3, 0.0, 0.0, 0.0])?;
        inst.do_step(t, h)?;
        inst.get_real(&outs, &mut out)?;
        t += h;
    }
    let ours = start.elapsed().as_nanos() as f64 / steps as f64;
    let theirs = if python {
        let py_steps = (steps / 10).max(1000);
        let o = std::process::Command::new("python3")
            .args([
                "-c",
                PY,
                path.to_str().context("path is not UTF-8")?,
                &py_steps.to_string(),
            ])
            .output();
        match o {
            Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout)
                .trim()
                .parse::<f64>()
                .ok(),
            Ok(o) => {
                eprintln!("fmpy loop failed: {}", String::from_utf8_lossy(&o.stderr));
                None
            }
            Err(e) => {
                eprintln!("cannot run python3: {e}");
                None
            }
        }
    } else {
        None
    };
    println!(
        "{:<44} | {:>12} | {:>6} | {:>12} | {:>8}",
        "case", "master", "unit", "fmpy 0.3", "ratio"
    );
    println!("{}", "-".repeat(94));
    let (peer, ratio) = match theirs {
        Some(p) => (format!("{p:.0}"), format!("{:.1}x", p / ours)),
        None => ("-".into(), "-".into()),
    };
    println!(
        "{:<44} | {:>12.0} | {:>6} | {:>12} | {:>8}",
        "pad: setReal(4) + doStep + getReal(2)", ours, "ns", peer, ratio
    );
    for (label, coupling, serial) in [
        (
            "master loop, explicit Jacobi, serial",
            "iterative = false",
            true,
        ),
        (
            "  same, coupling log every 1000 steps",
            "iterative = false\n[output]\nlog_every = 1000",
            true,
        ),
        (
            "master loop, explicit Jacobi, rayon",
            "iterative = false",
            false,
        ),
        (
            "master loop, iterative + rollback, serial",
            "iterative = true\n[[coupling.tolerance]]\nvariable = \"*\"\nabsolute = 1e30",
            true,
        ),
    ] {
        let per_unit_step = master_loop(&path, coupling, serial, steps / 4)?;
        println!(
            "{:<44} | {:>12.0} | {:>6} | {:>12} | {:>8}",
            label, per_unit_step, "ns", "-", "-"
        );
    }
    println!(
        "(raw row: {steps} doSteps of the importer alone, fmpy's same loop timed with \
         time.perf_counter; ratio = fmpy / master. Loop rows: two pad units cross-connected \
         (F_tie -> u_rail, feedthrough = false), no recording, ns per unit per macro step \
         including exchange and bookkeeping. F_tie = {:.1} N)",
        out[0]
    );
    Ok(())
}

/// Wall time per unit per macro step of the full master time loop on two pads.
fn master_loop(pad: &std::path::Path, coupling: &str, serial: bool, steps: u64) -> Result<f64> {
    let dir = tempfile::tempdir()?;
    let h = 1e-4;
    let text = format!(
        "[experiment]\nstop = {stop:?}\nstep = {h:?}\n[coupling]\n{coupling}\n\n\
         [[unit]]\nname = \"a\"\nfmu = \"{pad}\"\nfeedthrough = false\n\
         [[unit]]\nname = \"b\"\nfmu = \"{pad}\"\nfeedthrough = false\n\
         [[connection]]\nfrom = \"a.F_tie\"\nto = \"b.u_rail\"\n\
         [[connection]]\nfrom = \"b.F_tie\"\nto = \"a.u_rail\"\n",
        stop = steps as f64 * h,
        pad = pad.display()
    );
    let scene_path = dir.path().join("bench.toml");
    std::fs::write(&scene_path, text)?;
    let scene = master::scene::Scene::load(&scene_path)?;
    let system = master::system::System::build(scene)?;
    let options = master::run::RunOptions {
        out_dir: Some(dir.path().join("out")),
        serial,
        ..Default::default()
    };
    let mut m = master::run::Master::new(system, options)?;
    let summary = m.run()?;
    Ok(summary.wall.as_nanos() as f64 / (summary.stats.steps as f64 * 2.0))
}
