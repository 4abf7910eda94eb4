//! fmpy (the reference Python FMI importer) validates and runs every packaged unit:
//! `tools/fmpy_check.py` holds the analytic checks; this test runs it and requires all to pass.

use std::path::Path;
use std::process::Command;

#[test]
fn fmpy_validates_and_reproduces_analytic_answers() {
    let dir = system_tests::fmu_dir();
    system_tests::fmu_path("pad");
    system_tests::fmu_path("lumped");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tools/fmpy_check.py");
    system_tests::require_fmpy();
    let out = Command::new("python3")
        .arg(&script)
        .arg(&dir)
        .output()
        .expect("python3 must be installed (see .ci/run: pip install fmpy==0.3.32)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "fmpy checks failed:\n{stdout}\n{stderr}"
    );
    assert!(stdout.contains(" 0 failed"), "{stdout}");
    assert!(!stdout.contains("FAIL "), "{stdout}");
}
