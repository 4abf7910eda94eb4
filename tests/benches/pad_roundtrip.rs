//! One FFI round trip on the pad unit (set 4 inputs, doStep, get 1 output), in ns, through the
//! raw C API of the packaged FMU, and the same loop through fmpy's `FMU2Slave` in the same run.
//!
//! Run: `cargo xtask fmu && cargo bench -p system-tests --bench pad_roundtrip`.

use std::process::Command;
use std::time::Instant;
use system_tests::{Instance, Unpacked};

const FMPY_LOOP: &str = r#"
import sys, time
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
fmu, n = sys.argv[1], int(sys.argv[2])
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
s.instantiate(); s.setupExperiment(startTime=0.0); s.enterInitializationMode(); s.exitInitializationMode()
inputs = [vr["u_rail"], vr["v_rail"], vr["u_tie"], vr["v_tie"]]
out = [vr["F_tie"]]
h = 1e-4
t0 = time.perf_counter()
t = 0.0
acc = 0.0
for i in range(n):
    s.setReal(inputs, [1e-3 * i, 0.0, 0.0, 0.0])
    s.doStep(t, h)
    acc += s.getReal(out)[0]
    t += h
dt = time.perf_counter() - t0
print(dt / n * 1e9, acc)
"#;

fn main() {
    let fmu = Unpacked::open("pad");
    let inst = Instance::new(&fmu);
    inst.initialize(None);
    let inputs = [
        fmu.vr("u_rail"),
        fmu.vr("v_rail"),
        fmu.vr("u_tie"),
        fmu.vr("v_tie"),
    ];
    let out = [fmu.vr("F_tie")];
    let h = 1e-4;
    let f = inst.f();
    let n = 2_000_000usize;
    let mut value = [0.0f64];
    let mut acc = 0.0;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        let mut t = 0.0;
        for i in 0..n {
            let values = [1e-3 * i as f64, 0.0, 0.0, 0.0];
            unsafe {
                (f.fmi2SetReal)(inst.c, inputs.as_ptr(), 4, values.as_ptr());
                (f.fmi2DoStep)(inst.c, t, h, 1);
                (f.fmi2GetReal)(inst.c, out.as_ptr(), 1, value.as_mut_ptr());
            }
            acc += value[0];
            t += h;
        }
        best = best.min(start.elapsed().as_secs_f64() / n as f64 * 1e9);
    }
    std::hint::black_box(acc);
    let path = system_tests::fmu_path("pad");
    let py = Command::new("python3")
        .args(["-c", FMPY_LOOP])
        .arg(&path)
        .arg("200000")
        .output();
    let fmpy_ns = match py {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout)
            .split_whitespace()
            .next()
            .and_then(|s| s.parse::<f64>().ok()),
        _ => None,
    };
    println!("{:<44} {:>12} {:>6}", "case", "figure", "unit");
    println!(
        "{:<44} {:>12.1} {:>6}",
        "pad round trip, raw C API from Rust (best of 5)", best, "ns"
    );
    match fmpy_ns {
        Some(p) => {
            println!(
                "{:<44} {:>12.1} {:>6}",
                "pad round trip, fmpy FMU2Slave", p, "ns"
            );
            println!("{:<44} {:>12.1} {:>6}", "ratio fmpy / Rust", p / best, "x");
        }
        None => println!("fmpy not available: python3 -c 'import fmpy' failed"),
    }
}
