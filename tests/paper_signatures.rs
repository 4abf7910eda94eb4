//! `scenes/quick.toml` (the README's first command) and the conventional spacing scenes run end to
//! end through the master, and show the seed paper's signatures that hold for the conventional
//! support: 32 displacement peaks (one per axle), power-car peaks above coach peaks, upward tie
//! acceleration above downward, and peak displacement and reaction growing with crosstie spacing.

use master::run::{Master, RunOptions};
use master::scene::Scene;
use master::system::System;
use std::path::{Path, PathBuf};

fn run_scene(name: &str, out: &Path) -> PathBuf {
    system_tests::fmu_path("track");
    std::env::set_var("TRACK_COSIM_FMU_DIR", system_tests::fmu_dir());
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(name);
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let system = System::build(scene).unwrap_or_else(|e| panic!("{e}"));
    let dir = out.join(name.trim_end_matches(".toml"));
    let options = RunOptions {
        out_dir: Some(dir.clone()),
        progress: false,
        ..Default::default()
    };
    let mut m = Master::new(system, options).unwrap_or_else(|e| panic!("{e}"));
    let summary = m.run().unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(summary.mean_iterations() >= 1.0);
    dir.join("results.csv")
}

fn measures(label: &str, csv: &Path, spacing: f64) -> report::RunMeasures {
    let run = report::Run {
        label: label.into(),
        results: csv.to_path_buf(),
        model: "lumped".into(),
        spacing,
        displacement: "support.u_tie".into(),
        acceleration: "support.a_tie".into(),
        reaction: "pad.F_tie".into(),
        particles: vec![],
        fabric: None,
        wall_time_s: None,
        mean_iterations: None,
        until: None,
    };
    let series = report::series::Series::read(csv).expect("results");
    report::measure(&run, &series).expect("measure")
}

#[test]
fn quick_scene_and_spacing_study_show_the_paper_signatures() {
    let tmp = tempfile::tempdir().unwrap();
    let quick = measures("quick", &run_scene("quick.toml", tmp.path()), 0.61);
    assert_eq!(quick.peaks, 32, "one displacement peak per axle");
    assert!(quick.peak_displacement_locomotive > 1.2 * quick.peak_displacement_coach);
    assert!(
        quick.max_up_acceleration > quick.max_down_acceleration,
        "upward > downward (paper)"
    );
    // Axle-passing lines of the paper within 1 Hz.
    for (line, hit) in &quick.spectrum_matches {
        let (f, relative) = hit.unwrap_or_else(|| panic!("no spectral peak near {line} Hz"));
        assert!(
            (f - line).abs() <= 1.0 && relative > 0.1,
            "{line} Hz: {f} Hz at {relative}"
        );
    }
    let narrow = measures(
        "0.51",
        &run_scene("conventional-0.51.toml", tmp.path()),
        0.51,
    );
    let wide = measures(
        "0.71",
        &run_scene("conventional-0.71.toml", tmp.path()),
        0.71,
    );
    for m in [&narrow, &wide] {
        assert_eq!(m.peaks, 32, "{}", m.label);
    }
    assert!(narrow.peak_displacement_locomotive < quick.peak_displacement_locomotive);
    assert!(quick.peak_displacement_locomotive < wide.peak_displacement_locomotive);
    assert!(narrow.peak_reaction_locomotive < wide.peak_reaction_locomotive);
    let growth = wide.peak_displacement_locomotive / narrow.peak_displacement_locomotive - 1.0;
    // The paper reports +28 % for its DEM model; the mass-block support must grow in the same sense
    // and by a comparable amount (beam on elastic supports: w ~ a^(3/4) gives +28 %).
    assert!(
        (0.15..0.45).contains(&growth),
        "locomotive displacement growth {growth}"
    );
}
