//! Bad input to `ballast` (and to the library calls behind it) is refused before any work starts,
//! with a message naming the value and the flag or file, and nothing is written: subgrade flags
//! out of range, a checkpoint of another stone library or layout, an assembly file of an unknown
//! format version, and `prepare` numbers that make no sense.

use dem::assembly::{Assembly, PrepReport, PrepSpec, FORMAT_VERSION};
use dem_engine::{ContactTable, SimConfig, World};
use std::path::{Path, PathBuf};
use std::process::Command;

/// An empty directory of its own for test `name`.
fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bad-input")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An assembly without particles: every refusal here comes before an assembly is used, so none
/// needs a prepared one.
fn empty_assembly() -> Assembly {
    let spec = PrepSpec::small(1);
    let state = World::new(SimConfig::default(), ContactTable::uniform(1, spec.contact))
        .unwrap()
        .clone_state();
    Assembly {
        version: FORMAT_VERSION,
        spec,
        shapes: Vec::new(),
        particles: Vec::new(),
        walls: Vec::new(),
        time_step: 1e-5,
        state,
        report: PrepReport::default(),
        subgrade: None,
    }
}

/// Runs `ballast args`; its status and stderr.
fn ballast(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ballast"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `ballast args`, which must fail; its stderr.
fn refused(args: &[&str]) -> String {
    let (ok, err) = ballast(args);
    assert!(!ok, "ballast {args:?} was not refused:\n{err}");
    err
}

/// Whether the preparation started: its first phase reports the shape library.
fn started(stderr: &str) -> bool {
    stderr.contains("shape library")
}

/// `ballast subgrade` with a stiffness, damping, plate thickness or mass out of range (zero,
/// negative, NaN, infinite) is refused naming the flag, the value, its unit and the assembly
/// file; the output file is not created.
#[test]
fn bad_subgrade_flags_are_refused_naming_flag_value_unit_and_file() {
    let dir = scratch("subgrade");
    let input = dir.join("empty.bin");
    empty_assembly().write(&input).unwrap();
    let out = dir.join("out.bin");
    let input_s = input.display().to_string();
    let out_s = out.display().to_string();
    let cases = [
        ("--kf", "0", "N/m"),
        ("--kf", "-1", "N/m"),
        ("--kf", "NaN", "N/m"),
        ("--kf", "inf", "N/m"),
        ("--cf", "-1", "N·s/m"),
        ("--cf", "NaN", "N·s/m"),
        ("--plate-thickness", "0", "m"),
        ("--plate-thickness", "-0.05", "m"),
        ("--plate-thickness", "NaN", "m"),
        ("--plate-mass", "0", "kg"),
        ("--plate-mass", "-1", "kg"),
        ("--plate-mass", "NaN", "kg"),
    ];
    for (flag, value, unit) in cases {
        let err = refused(&["subgrade", &input_s, flag, value, "--out", &out_s]);
        assert!(err.contains(&format!("{flag} (")), "{flag} {value}: {err}");
        assert!(
            err.contains(&format!("got {value}")),
            "{flag} {value}: {err}"
        );
        assert!(err.contains(&format!(", {unit})")), "{flag} {value}: {err}");
        assert!(err.contains(&input_s), "{flag} {value}: {err}");
        assert!(!out.exists(), "{flag} {value}: {} was written", out_s);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `Assembly::with_subgrade` (the library call behind `ballast subgrade`) returns an error naming
/// the value and its unit for each parameter out of range, before it reports any progress.
#[test]
fn with_subgrade_refuses_bad_values_naming_them() {
    let a = empty_assembly();
    let nan = f64::NAN;
    let cases = [
        ((0.0, 1e4, 100.0, 0.05), "k_f = 0 N/m"),
        ((-1e8, 1e4, 100.0, 0.05), "k_f = -100000000 N/m"),
        ((nan, 1e4, 100.0, 0.05), "k_f = NaN N/m"),
        ((1e8, -1.0, 100.0, 0.05), "c_f = -1 N·s/m"),
        ((1e8, nan, 100.0, 0.05), "c_f = NaN N·s/m"),
        ((1e8, 1e4, 0.0, 0.05), "plate mass = 0 kg"),
        ((1e8, 1e4, nan, 0.05), "plate mass = NaN kg"),
        ((1e8, 1e4, 100.0, 0.0), "plate thickness = 0 m"),
        ((1e8, 1e4, 100.0, -0.05), "plate thickness = -0.05 m"),
        ((1e8, 1e4, 100.0, nan), "plate thickness = NaN m"),
    ];
    for ((k, c, m, t), said) in cases {
        let mut progress = Vec::new();
        let e = a
            .with_subgrade(k, c, m, t, |l| progress.push(l.to_string()))
            .err()
            .unwrap_or_else(|| panic!("{said}: not refused"))
            .to_string();
        assert!(e.contains(said), "{said}: {e}");
        assert!(progress.is_empty(), "{said}: {progress:#?}");
    }
}

/// `ballast prepare --stones X` next to a checkpoint of a `--stones Y` run (either way round) is
/// refused before any work, naming the checkpoint, the library it holds and the one asked, and
/// saying to remove it; the checkpoint is left as it was and no assembly is written.
#[test]
fn a_checkpoint_of_the_other_stone_library_is_refused_before_any_work() {
    let dir = scratch("stones");
    for (made, asked) in [("hull", "crushed"), ("crushed", "hull")] {
        let out = dir.join(format!("{made}.bin"));
        let ck = out.with_extension("checkpoint");
        let out_s = out.display().to_string();
        let run = |stones: &str| {
            let args = [
                "prepare",
                "--preset",
                "small",
                "--size-scale",
                "3",
                "--max-wall",
                "0",
                "--stones",
                stones,
                "--out",
                &out_s,
            ];
            ballast(&args)
        };
        // stopped after its first lift: the checkpoint of a `--stones made` preparation
        let (ok, err) = run(made);
        assert!(ok && ck.exists(), "{made}: no checkpoint:\n{err}");
        let kept = std::fs::read(&ck).unwrap();
        let (ok, err) = run(asked);
        assert!(!ok, "{asked} continued from a {made} checkpoint:\n{err}");
        assert!(err.contains(&ck.display().to_string()), "{err}");
        assert!(
            err.contains(&format!(
                "--stones: {made} in the checkpoint, {asked} asked"
            )),
            "{err}"
        );
        assert!(err.contains("remove the checkpoint"), "{err}");
        assert!(!started(&err), "refused only after work started:\n{err}");
        assert!(!out.exists(), "{out_s} was written");
        assert_eq!(std::fs::read(&ck).unwrap(), kept, "the checkpoint changed");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `ballast prepare` next to a checkpoint of a layout version this build does not read is
/// refused before any work, naming the file and the version and saying to start again; the
/// checkpoint is left as it was and no assembly is written.
#[test]
fn a_checkpoint_of_another_layout_version_is_refused_before_any_work() {
    let dir = scratch("checkpoint-version");
    let out = dir.join("a.bin");
    let ck = out.with_extension("checkpoint");
    let mut bytes = b"FMU-DEM-PREP-CKP".to_vec();
    bytes.extend_from_slice(&99u32.to_le_bytes());
    bytes.extend_from_slice(&[0; 64]);
    std::fs::write(&ck, &bytes).unwrap();
    let out_s = out.display().to_string();
    let err = refused(&["prepare", "--preset", "small", "--out", &out_s]);
    assert!(err.contains(&ck.display().to_string()), "{err}");
    assert!(err.contains("checkpoint format version 99"), "{err}");
    assert!(err.contains("start the preparation again"), "{err}");
    assert!(!started(&err), "refused only after work started:\n{err}");
    assert!(!out.exists(), "{out_s} was written");
    assert_eq!(std::fs::read(&ck).unwrap(), bytes, "the checkpoint changed");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An assembly file of a format version this build does not read is refused by `subgrade` and
/// `check`, naming the file, its version, the versions read and what to do; nothing is written.
#[test]
fn an_assembly_of_an_unknown_format_version_is_refused() {
    let dir = scratch("assembly-version");
    let input = dir.join("v99.bin");
    empty_assembly().write(&input).unwrap();
    let mut bytes = std::fs::read(&input).unwrap();
    bytes[16..20].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&input, &bytes).unwrap();
    let input_s = input.display().to_string();
    let out = dir.join("out.bin");
    let out_s = out.display().to_string();
    for args in [
        vec!["subgrade", &input_s, "--out", &out_s],
        vec!["check", &input_s],
    ] {
        let err = refused(&args);
        assert!(err.contains(&input_s), "{err}");
        assert!(err.contains("assembly format version 99"), "{err}");
        assert!(
            err.contains(&format!("this build reads 1 to {FORMAT_VERSION}")),
            "{err}"
        );
        assert!(err.contains("written by a newer build"), "{err}");
        assert!(!out.exists(), "{out_s} was written");
    }
    assert_eq!(std::fs::read(&input).unwrap(), bytes, "the input changed");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `ballast prepare` with a number flag that makes no sense (NaN, infinite, negative, zero, or a
/// particle count beyond what a preparation takes) is refused before the run starts, naming the
/// flag and the value; neither the assembly nor a checkpoint is written.
#[test]
fn bad_prepare_numbers_are_refused_before_the_run() {
    let dir = scratch("prepare");
    let out = dir.join("a.bin");
    let ck = out.with_extension("checkpoint");
    let out_s = out.display().to_string();
    let cases = [
        ("--size-scale", "0"),
        ("--size-scale", "-1"),
        ("--size-scale", "NaN"),
        ("--size-scale", "inf"),
        ("--size-scale", "0.01"),
        ("--particles", "0"),
        ("--particles", "-5"),
        ("--particles", "1000000000000"),
        ("--lift-height", "0"),
        ("--lift-height", "-0.1"),
        ("--lift-height", "NaN"),
        ("--lift-height", "inf"),
        ("--deposition-friction", "-0.1"),
        ("--deposition-friction", "NaN"),
        ("--deposition-friction", "inf"),
        ("--max-wall", "-1"),
        ("--max-wall", "NaN"),
    ];
    for (flag, value) in cases {
        let err = refused(&["prepare", "--preset", "small", flag, value, "--out", &out_s]);
        assert!(err.contains(flag), "{flag} {value}: {err}");
        assert!(err.contains(value), "{flag} {value}: {err}");
        assert!(
            !started(&err),
            "{flag} {value}: refused after the start:\n{err}"
        );
        assert!(!out.exists() && !ck.exists(), "{flag} {value}: written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The library refuses a size scale giving more particles than a preparation takes, naming it,
/// before any progress.
#[test]
fn a_size_scale_for_too_many_particles_is_refused_by_the_library() {
    let spec = PrepSpec {
        size_scale: 0.01,
        ..PrepSpec::small(1)
    };
    let mut progress = Vec::new();
    let e = Assembly::prepare_resumable(&spec, None, |_| false, |l| progress.push(l.to_string()))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("size_scale = 0.01") && e.contains("particles"),
        "{e}"
    );
    assert!(progress.is_empty(), "{progress:#?}");
}

/// `ballast response` with a contact stiffness, target or exponent that is not a positive finite
/// number, no pulse, or a missing assembly or earlier response is refused naming the flag and
/// the value (or the file), and writes nothing.
#[test]
fn bad_response_flags_are_refused_naming_flag_and_value() {
    let dir = scratch("response");
    let out = dir.join("r.json");
    let out_s = out.display().to_string();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/default.bin");
    let a = shipped.display().to_string();
    for (flag, value) in [
        ("--kn", "0"),
        ("--kn", "-5"),
        ("--kn", "NaN"),
        ("--kn", "inf"),
        ("--target", "0"),
        ("--target", "NaN"),
        ("--exponent", "-0.8"),
        ("--accept-within", "-0.1"),
        ("--pulses", "0"),
    ] {
        let mut args = vec!["response", &a, flag, value, "--out", &out_s];
        if flag != "--kn" {
            args.extend(["--kn", "1e7"]);
        }
        let err = refused(&args);
        assert!(
            err.contains(flag) && err.contains(value),
            "{flag} {value}: {err}"
        );
        assert!(!out.exists(), "{flag} {value}: written");
    }
    let missing = dir.join("none.json").display().to_string();
    let err = refused(&["response", &a, "--from-response", &missing, "--out", &out_s]);
    assert!(err.contains(&missing), "{err}");
    let err = refused(&["response", &missing, "--kn", "1e7", "--out", &out_s]);
    assert!(err.contains(&missing), "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
