//! The shipped box (`resources/default.bin`, docs/dem-unit.md "Shipped box"): crushed stones at
//! true AREMA No. 24 sizes, compacted, on the base plate on the neighbouring supports' subgrade,
//! carrying its load share of the seat force, conditioned at its own contact stiffness until it
//! shook down, and calibrated so that ballast and subgrade match a neighbouring support. Every
//! number is computed here from the file's state or by a short run, and the neighbours' values
//! are read from the track unit's model description.

use dem::assembly::{Assembly, StoneLibrary};
use dem::calibration::LoadPulse;
use dem::conditioning::{load_cycle, CycleSpec};
use dem::shapes::sieve::sieve_size;
use dem::sim::{Sim, SimOptions};
use std::path::Path;
use std::sync::{Arc, OnceLock};

fn shipped() -> Arc<Assembly> {
    static A: OnceLock<Arc<Assembly>> = OnceLock::new();
    A.get_or_init(|| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/default.bin");
        Arc::new(Assembly::read(&p).unwrap_or_else(|e| panic!("{e}")))
    })
    .clone()
}

/// Start value of a track-unit parameter, from its committed model description.
fn track_parameter(name: &str) -> f64 {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../model-descriptions/track/modelDescription.xml");
    let xml = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let at = xml
        .find(&format!("name=\"{name}\""))
        .unwrap_or_else(|| panic!("no {name} in {}", p.display()));
    let rest = &xml[at..];
    let s = rest.find("start=\"").unwrap() + 7;
    let e = s + rest[s..].find('"').unwrap();
    rest[s..e].parse().unwrap()
}

/// Per rail seat, a neighbouring crosstie rests on k_b in series with k_f (N/m).
fn neighbours_series_stiffness() -> f64 {
    1.0 / (1.0 / track_parameter("k_b") + 1.0 / track_parameter("k_f"))
}

#[test]
fn shipped_box_is_crushed_stones_at_true_size_on_the_neighbours_subgrade() {
    let a = shipped();
    assert_eq!(a.spec.stones, StoneLibrary::Crushed);
    assert_eq!(a.spec.size_scale, 1.0);
    assert!(a.report.settled);
    assert!(
        a.report.log.iter().any(|l| l.starts_with("conditioned:")),
        "not conditioned: {:#?}",
        a.report.log
    );
    // the plate carries both rail seats of the box's load share: twice a neighbour's per-seat
    // subgrade × the share
    let share = a.spec.geometry.load_share();
    assert!((share - 0.0725 / 0.754).abs() < 1e-15, "{share}");
    let sg = a
        .subgrade
        .as_ref()
        .expect("the shipped box stands on the subgrade");
    let close = |x: f64, y: f64| (x / y - 1.0).abs() < 1e-12;
    assert!(
        close(sg.stiffness, 2.0 * track_parameter("k_f") * share),
        "{sg:?}"
    );
    assert!(
        close(sg.damping, 2.0 * track_parameter("c_f") * share),
        "{sg:?}"
    );
}

#[test]
fn shipped_box_passes_its_checks_and_is_compacted() {
    let a = shipped();
    let c = a.checks().unwrap();
    println!("{c:#?}");
    let outside = a.check_bounds().outside(&c, &a.report);
    assert!(outside.is_empty(), "outside the bounds: {outside:#?}");
    // compacted, tamped ballast: porosity 0.35–0.42 under the tie; the target band
    // 0.38–0.42 (measured 0.3895)
    assert!(
        (0.38..=0.42).contains(&c.porosity),
        "porosity under the tie {}",
        c.porosity
    );
    // true AREMA No. 24 sizes: D50 42 mm (measured 40.71 mm)
    assert!((c.gradation.d50 - 0.042).abs() < 0.1 * 0.042, "{c:?}");
    // stone volume against the sieve passing size, each shape's size found again here
    let ratios: Vec<f64> = a
        .shapes
        .iter()
        .map(|s| s.polyhedron.volume / sieve_size(&s.polyhedron).size.powi(3))
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    println!("V/d³ per shape {ratios:.3?}, mean {mean:.4}");
    // measured 0.612 (shapes 0.46–0.73); crushed-ballast data in docs/stones.md
    assert!((0.55..=0.70).contains(&mean), "V/d³ {mean}");
}

/// One ACELA power-car pulse (its load share on the box, as the unit applies it in the coupled
/// scenes), from the shipped state at the file's contact stiffness: ballast and subgrade together,
/// per seat of the crosstie the box stands for, are as stiff as a neighbouring support, and the
/// box does not settle further.
#[test]
fn shipped_box_matches_its_neighbours_under_the_acela_pulse() {
    let a = shipped();
    let share = a.spec.geometry.load_share();
    let pulse = LoadPulse::acela(&a.spec.geometry);
    let mut s = Sim::new(a, SimOptions::default()).unwrap();
    let c = load_cycle(&mut s, &pulse, &CycleSpec::default()).unwrap();
    let target = neighbours_series_stiffness();
    println!(
        "{pulse}: seats {:.4} mm, ballast {:.4} mm, permanent {:+.4} mm; K total {:.4e} N/m (neighbours {target:.4e}), ballast {:.4e} N/m",
        c.peak_displacement * 1e3,
        c.peak_ballast_displacement * 1e3,
        c.permanent * 1e3,
        c.stiffness() / share,
        c.ballast_stiffness() / share
    );
    assert!(c.at_rest);
    // within 10 % of the neighbours: no soft or hard spot in the default scenes
    assert!(
        (c.stiffness() / share / target - 1.0).abs() < 0.10,
        "K total {:.4e} N/m vs neighbours {target:.4e}",
        c.stiffness() / share
    );
    // measured: total +2.1 % (48.08 against 47.09 MN/m), ballast 115.5 MN/m; one pulse sinks
    // 0.036 mm, 4.6 % of its elastic 0.78 mm (the 10-cycle mean of the conditioning: 1.8 %)
    assert!(
        -c.permanent < 0.10 * c.elastic(),
        "permanent {:.4e} m vs elastic {:.4e} m",
        c.permanent,
        c.elastic()
    );
}

/// The FMU at its defaults on the shipped box is the simulation loaded with the box's share of
/// the seat force, its force outputs per full seat: F_ballast and F_reaction are the box's / share,
/// bit for bit, and the displacement is the box's.
#[test]
fn the_unit_applies_the_load_share_and_reports_per_full_seat() {
    use dem::fmi::vr;
    use dem::DemUnit;
    use fmi::{CoSimModel, InputSlopes, Log};
    let a = shipped();
    let share = a.spec.geometry.load_share();
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/default.bin");
    let options = SimOptions {
        output_dir: "dem-output".into(),
        ..SimOptions::default()
    };
    let mut s = Sim::new(a, options).unwrap();
    let mut u = DemUnit::new(None).unwrap();
    u.set_string(vr::ASSEMBLY, p.to_str().unwrap()).unwrap();
    u.exit_initialization(0.0, &mut Log::default()).unwrap();
    let (f, h) = (-3.0e4, 1e-3);
    u.set_real(vr::F_SEAT, f).unwrap();
    for k in 0..10 {
        u.do_step(
            k as f64 * h,
            h,
            &InputSlopes::default(),
            &mut Log::default(),
        )
        .unwrap();
        s.advance(h, share * f, 0.0).unwrap();
        assert_eq!(
            u.get_real(vr::U_TIE).unwrap().to_bits(),
            s.tie_displacement().to_bits()
        );
        assert_eq!(
            u.get_real(vr::F_BALLAST).unwrap().to_bits(),
            (s.ballast_force_per_seat() / share).to_bits()
        );
        assert_eq!(
            u.get_real(vr::F_REACTION).unwrap().to_bits(),
            (s.reaction() / share).to_bits()
        );
    }
    assert!(s.tie_displacement() < 0.0);
}

/// `ballast same` (how a rebuild by `cargo xtask default-assembly` is compared with the shipped
/// file): the shipped file against itself is the same assembly; against the hull-stub fixture it
/// names the first part that differs and fails.
#[test]
fn ballast_same_tells_the_same_assembly_from_another() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (shipped, fixture) = (
        dir.join("resources/default.bin"),
        dir.join("tests/data/hull-stub.bin"),
    );
    let run = |b: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ballast"))
            .arg("same")
            .arg(&shipped)
            .arg(b)
            .output()
            .unwrap()
    };
    let same = run(&shipped);
    assert!(same.status.success());
    assert!(String::from_utf8_lossy(&same.stdout).contains("the same assembly, bit for bit"));
    let other = run(&fixture);
    assert!(!other.status.success());
    let e = String::from_utf8_lossy(&other.stderr);
    assert!(e.contains("differ in their spec"), "{e}");
}

/// A load share of 0 or NaN is refused when the unit initialises, naming the parameter and
/// what to give instead.
#[test]
fn a_load_share_of_zero_or_nan_is_refused() {
    use dem::fmi::vr;
    use dem::DemUnit;
    use fmi::{CoSimModel, Log};
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/default.bin");
    for bad in [0.0, f64::NAN] {
        let mut u = DemUnit::new(None).unwrap();
        u.set_string(vr::ASSEMBLY, p.to_str().unwrap()).unwrap();
        u.set_real(vr::LOAD_SHARE, bad).unwrap();
        let e = u
            .exit_initialization(0.0, &mut Log::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("load_share") && e.contains("> 0"), "{e}");
    }
}

/// `response` measures the pulse the calibration measures (same bits), and at the peak load the
/// stones under the crosstie carry both seat forces and its weight.
#[test]
fn the_pulse_response_is_the_calibration_pulse_and_the_tie_is_in_equilibrium_at_its_peak() {
    use dem::calibration::{run_pulses, RunSpec};
    let a = shipped();
    let share = a.spec.geometry.load_share();
    let pulse = LoadPulse::acela(&a.spec.geometry);
    let spec = RunSpec {
        pulses: 1,
        ..RunSpec::default()
    };
    let k = a.spec.contact.normal_stiffness;
    let r = dem::response::respond(&a, k, &pulse, &spec).unwrap();
    let mut s = Sim::new(
        a.clone(),
        SimOptions {
            normal_stiffness: Some(k),
            ..SimOptions::default()
        },
    )
    .unwrap();
    let (_, cycles) = run_pulses(&mut s, &pulse, &spec).unwrap();
    assert_eq!(r.stiffness, cycles[0].ballast_stiffness() / share);
    assert_eq!(r.permanent, cycles[0].permanent);
    // the peak falls on a step: Σ F_n on the tie = 2 F_peak + m g, up to the tie's inertia and
    // the tilt of its contact normals; measured 7,682 N against 7,671 N (+0.15 %)
    let m = a.spec.geometry.tie_mass;
    let carried = r.on_tie.mean * r.on_tie.contacts as f64;
    let expected = 2.0 * pulse.amplitude + m * 9.81;
    println!(
        "on the tie: {} contacts, Σ F_n {carried:.1} N vs 2 F + m g {expected:.1} N; under it: {} contacts, mean {:.2} N, CoV {:.3}; tie acceleration up {:.2} / down {:.2} m/s² ({:.2} / {:.2} low-passed)",
        r.on_tie.contacts,
        r.under_tie.contacts,
        r.under_tie.mean,
        r.under_tie.cov,
        r.acceleration_up,
        r.acceleration_down,
        r.acceleration_up_low_pass,
        r.acceleration_down_low_pass
    );
    assert!(
        (carried / expected - 1.0).abs() < 0.005,
        "Σ F_n {carried} N vs {expected} N"
    );
    // the low-pass takes out the rattling, not the load: its peaks are below the raw ones
    assert!(r.acceleration_up_low_pass < r.acceleration_up);
    assert!(r.acceleration_down_low_pass < r.acceleration_down);
    assert!(r.under_tie.contacts > 100, "{}", r.under_tie.contacts);
}
