//! Independent cross-check: tools/py_master.py (fmpy's FMU2Slave with getFMUstate/setFMUstate)
//! runs the same schemes (Jacobi and Gauss–Seidel, explicit or iterative with rollback) and
//! accelerations (constant ω 0.35, Aitken and IQN-ILS from ω 0.35; 100 N) on the same FMUs; both
//! masters do the same arithmetic in the same order, so every CSV value must agree bit for bit
//! and the mean iterations must be equal.

mod common;

use master::run::RunOptions;
use std::process::Command;

/// Panics with what to do when python3 cannot import fmpy (a missing checker is a failure,
/// not a skip: `cargo xtask test` installs it).
fn require_fmpy() {
    let ok = Command::new("python3")
        .args(["-c", "import fmpy, numpy"])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        ok,
        "python3 cannot import fmpy: run the tests with `cargo xtask test`, which installs fmpy \
         and libcosimpy into target/py-venv when python3 lacks them"
    );
}

/// The `[coupling]` table of an iterative case at the paper's 100 N.
fn iterative(scheme: &str, hold: &str, acceleration: &str) -> String {
    format!(
        "scheme = \"{scheme}\"\niterative = true\nhold = \"{hold}\"\nmax_iterations = 100\nacceleration = {acceleration}\n[[coupling.tolerance]]\nvariable = \"*\"\nabsolute = 100.0\n"
    )
}

/// Runs the scene through both masters, asserts bit-identical CSVs and equal mean iterations,
/// and returns the mean iterations, the CSV rows and py_master's summary line.
fn crosscheck(name: &str, text: &str) -> (f64, Vec<Vec<f64>>, String) {
    let (headers, rows, summary, dir) =
        common::run_text(text, name, RunOptions::default()).unwrap();
    let py_csv = dir.join("py.csv");
    let out = Command::new("python3")
        .arg(common::workspace().join("tools/py_master.py"))
        .arg(dir.join("scene.toml"))
        .arg("--out")
        .arg(&py_csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{name}: py_master failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let py_stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let (py_headers, py_rows) = master::output::read_csv(&py_csv).unwrap();
    assert_eq!(headers, py_headers, "{name}");
    assert_eq!(rows.len(), py_rows.len(), "{name}");
    // NaN for a column the scene does not record
    let max_diff = |n: &str| {
        let Some(c) = headers.iter().position(|h| h == n) else {
            return f64::NAN;
        };
        rows.iter()
            .zip(&py_rows)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .fold(0.0, f64::max)
    };
    let (df, du, dx) = (
        max_diff("pad.F_tie"),
        max_diff("support.u_tie"),
        max_diff("rail.x"),
    );
    let mean = summary.mean_iterations();
    eprintln!(
        "{name}: Rust mean iterations {mean:.3}, {}; max |rust - fmpy|: F_tie {df:.3e} N, u_tie {du:.3e} m, rail x {dx:.3e} m",
        py_stdout.trim()
    );
    assert!(
        py_stdout.contains(&format!("{mean:.3} iterations per step")),
        "{name}: iteration counts differ: {py_stdout}"
    );
    // the same arithmetic in the same order: every value bit for bit
    for (k, (a, b)) in rows.iter().zip(&py_rows).enumerate() {
        let bits = |r: &[f64]| r.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b), "{name}: row {k} differs");
    }
    (mean, rows, py_stdout)
}

#[test]
fn rust_and_fmpy_masters_agree_bit_for_bit() {
    require_fmpy();
    let constant = "{ method = \"constant\", omega = 0.35 }";
    let aitken = "{ method = \"aitken\", initial_omega = 0.35 }";
    let scene = |c: &str| common::oscillator_scene(1e-4, 0.01, c, "");
    let mut means = Vec::new();
    let mut csv = Vec::new();
    for (name, scheme, hold, acc) in [
        ("fmpy-jacobi-constant-foh", "jacobi", "first", constant),
        ("fmpy-jacobi-constant-zoh", "jacobi", "zero", constant),
        ("fmpy-jacobi-aitken-foh", "jacobi", "first", aitken),
        ("fmpy-gs-constant-foh", "gauss-seidel", "first", constant),
        ("fmpy-gs-aitken-foh", "gauss-seidel", "first", aitken),
    ] {
        let (mean, rows, _) = crosscheck(name, &scene(&iterative(scheme, hold, acc)));
        means.push(mean);
        csv.push(rows);
    }
    assert!(means[2] < means[0], "Aitken {means:?}");
    // Iterative Gauss–Seidel (sweep rail, support) on this scene: rail and support meet only in
    // the feedthrough pad, which waits for both, so the support steps with its guess of the pad
    // force as in Jacobi and both tear variables stay; the results are Jacobi's.
    assert!(csv[3] == csv[0] && csv[4] == csv[2]);
    // Explicit Gauss–Seidel: the pad is evaluated with rail(t + h) and support(t), and the
    // support steps with that force instead of the previous one.
    let (mean, rows, _) = crosscheck("fmpy-gs-explicit", &scene("scheme = \"gauss-seidel\""));
    assert_eq!(mean, 1.0);
    let (_, jacobi_explicit, _) = crosscheck("fmpy-jacobi-explicit", &scene("scheme = \"jacobi\""));
    assert!(rows != jacobi_explicit);
    // Iterative Gauss–Seidel with the pad stepped too (`feedthrough = false`; no
    // canInterpolateInputs, so zero-order hold): the sweep is rail, support, pad, and the pad
    // steps with both ends' values at t + h, not with guesses. The pad is memoryless, so this
    // reproduces the feedthrough case bit for bit, which a master that passed the pad the
    // guesses would not (it gives other values and 2.850 iterations).
    let stepped_pad = scene(&iterative("gauss-seidel", "first", aitken))
        .replace("name = \"pad\"\n", "name = \"pad\"\nfeedthrough = false\n");
    let (mean, rows, _) = crosscheck("fmpy-gs-stepped-pad-aitken-foh", &stepped_pad);
    assert!(mean == means[4] && rows == csv[4]);
}

/// The number of secant columns py_master's IQN-ILS dropped by the QR1 filter.
fn filtered(py_stdout: &str) -> usize {
    let (head, _) = py_stdout
        .split_once(" IQN-ILS columns filtered")
        .unwrap_or_else(|| panic!("no filter count in {py_stdout}"));
    head.rsplit(' ').next().unwrap().parse().unwrap()
}

/// IQN-ILS, bit for bit: py_master's least-squares step (Householder QR, Qᵀr, back substitution)
/// sums in nalgebra's order. Solved with numpy's LAPACK (`np.linalg.qr` or `lstsq`) instead, the
/// cases with several secant columns differ by up to 9.5e-10 relative in the pad force
/// (measured), the one-column cases not at all, so the multi-column cases carry the check.
#[test]
fn rust_and_fmpy_iqn_ils_agree_bit_for_bit() {
    require_fmpy();
    let iqn = |reuse: usize, filter: f64| {
        format!(
            "{{ method = \"iqn-ils\", initial_omega = 0.35, reuse = {reuse}, filter = {filter:e} }}"
        )
    };
    let scene = |c: &str| common::oscillator_scene(1e-4, 0.01, c, "");
    let stepped_pad =
        |c: &str| scene(c).replace("name = \"pad\"\n", "name = \"pad\"\nfeedthrough = false\n");
    // The shipped setting (reuse 8) on the feedthrough pad: the tear forces rail.F and
    // support.F_seat are F_rail = −F_tie, so every residual lies on one line, and most steps
    // converge in two iterations: one secant column (from the first step) serves them all.
    let (jacobi_mean, jacobi, out) = crosscheck(
        "fmpy-jacobi-iqn-ils-foh",
        &scene(&iterative("jacobi", "first", &iqn(8, 1e-8))),
    );
    assert_eq!(filtered(&out), 0);
    let (gs_mean, gs, _) = crosscheck(
        "fmpy-gs-iqn-ils-foh",
        &scene(&iterative("gauss-seidel", "first", &iqn(8, 1e-8))),
    );
    // as with constant and Aitken: the pad waits for rail and support, so Gauss–Seidel is Jacobi
    assert!(gs_mean == jacobi_mean && gs == jacobi);
    // Jacobi with the pad stepped: six tear variables (the two forces and the pad's four
    // inputs), up to six columns from the reused steps; the columns that repeat an earlier
    // direction exactly (R_ii = 0) are dropped (measured 84).
    let (reuse8_mean, _, out) = crosscheck(
        "fmpy-jacobi-stepped-pad-iqn-ils-foh",
        &stepped_pad(&iterative("jacobi", "first", &iqn(8, 1e-8))),
    );
    assert!(filtered(&out) > 0, "{out}");
    // Without reuse: up to three columns per step, none dropped at 1e-8 (the smallest
    // |R_ii| / ‖v_i‖ is 1.3e-7); at 1e-6 the filter decides on those rounded ratios (measured 13
    // dropped) and changes the iterates.
    let (reuse0_mean, reuse0, out) = crosscheck(
        "fmpy-jacobi-stepped-pad-iqn-ils-reuse0-foh",
        &stepped_pad(&iterative("jacobi", "first", &iqn(0, 1e-8))),
    );
    assert_eq!(filtered(&out), 0);
    assert!(reuse8_mean < reuse0_mean, "{reuse8_mean} {reuse0_mean}");
    let (_, filter6, out) = crosscheck(
        "fmpy-jacobi-stepped-pad-iqn-ils-reuse0-filter6-foh",
        &stepped_pad(&iterative("jacobi", "first", &iqn(0, 1e-6))),
    );
    assert!(filtered(&out) > 0 && filter6 != reuse0, "{out}");
    // Gauss–Seidel with the sweep pad, rail, support: the tear variables are the pad's four
    // inputs (rail and support see the pad's fresh forces), held to 1e-9 m and m/s.
    let (gs_mean, _, _) = crosscheck(
        "fmpy-gs-pad-first-iqn-ils-foh",
        &stepped_pad(&format!(
            "order = [\"pad\", \"rail\", \"support\"]\n{}",
            iterative("gauss-seidel", "first", &iqn(8, 1e-8))
        ))
        .replace("absolute = 100.0", "absolute = 1e-9"),
    );
    assert!(gs_mean > 1.0, "{gs_mean}");
}

/// The demo's coupled train–track–DEM scene (`scenes/quick-dem.toml`: track, pad and the shipped
/// DEM box under crosstie 15, Jacobi with IQN-ILS to 1 N) for its first 30 macro steps: the fmpy
/// master gives the Rust master's values bit for bit, and both give the stored result of the same
/// window (`tests/data/quick-dem-30-steps.csv`, a regression pin: an intended change of the DEM
/// engine's or a unit's bits rewrites it with `FMI_BLESS=1`).
#[test]
fn the_demo_dem_window_agrees_with_fmpy_and_its_stored_result_bit_for_bit() {
    require_fmpy();
    let path = common::workspace().join("scenes/quick-dem.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = text
        .replace("stop = 0.6 ", "stop = 0.003 ")
        .replace(
            "parameters = { fabric_times = \"0, 0.186102\", output_dir = \"{out_dir}/dem\" }",
            "",
        )
        .replace("dir = \"../out/quick-dem\"", "dir = \"out\"")
        .replace("every = 10", "every = 1")
        .replace("{fmu_dir}", &common::fmu_dir().display().to_string());
    assert!(
        cut.contains("stop = 0.003 ") && !cut.contains("fabric_times") && cut.contains("dem.fmu"),
        "scenes/quick-dem.toml no longer has the lines this test cuts"
    );
    common::track();
    common::dem();
    let (mean, rows, _) = crosscheck("fmpy-quick-dem-30-steps", &cut);
    assert_eq!(rows.len(), 31);
    // measured: 1.833 iterations per step (55 DEM steps with rollback in 30 macro steps)
    assert!((mean - 55.0 / 30.0).abs() < 1e-12, "{mean}");
    let stored = common::workspace().join("master/tests/data/quick-dem-30-steps.csv");
    let run_csv = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("runs/fmpy-quick-dem-30-steps/out/results.csv");
    if std::env::var_os("FMI_BLESS").is_some() {
        std::fs::copy(&run_csv, &stored).unwrap();
    }
    let (_, pinned) = master::output::read_csv(&stored).unwrap();
    let bits = |r: &[Vec<f64>]| {
        r.iter()
            .flat_map(|row| row.iter().map(|x| x.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bits(&rows),
        bits(&pinned),
        "the window differs from {}",
        stored.display()
    );
}
