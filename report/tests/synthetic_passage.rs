//! The report measures a synthetic ACELA-like passage built from the Winkler influence line:
//! 32 axle peaks, power-car peaks larger than coach peaks in the ratio of the axle loads, and the
//! spacing-study percentages computed from known amplitudes.

use report::{build, ReportSet, Run};
use std::io::Write;

/// Winkler deflection shape e^{-β|x|}(cos β|x| + sin β|x|).
fn winkler(x: f64, beta: f64) -> f64 {
    let b = beta * x.abs();
    (-b).exp() * (b.cos() + b.sin())
}

/// Axle positions (m from the front) of 2 power cars + 6 coaches.
fn axles() -> (Vec<f64>, Vec<bool>) {
    let mut pos = Vec::new();
    let mut loco = Vec::new();
    let mut front = 0.0;
    for car in 0..8 {
        let is_loco = car == 0 || car == 7;
        let (len, trucks, wheelbase) = if is_loco {
            (21.2, 11.0, 2.73)
        } else {
            (26.6, 18.14, 3.05)
        };
        let c = front + len / 2.0;
        for truck in [-trucks / 2.0, trucks / 2.0] {
            for w in [-wheelbase / 2.0, wheelbase / 2.0] {
                pos.push(c + truck + w);
                loco.push(is_loco);
            }
        }
        front += len;
    }
    (pos, loco)
}

fn write_passage(path: &std::path::Path, amplitude: f64) {
    let (pos, loco) = axles();
    let (v, beta, dt) = (49.17, 1.15, 1e-3);
    let mut f = std::fs::File::create(path).unwrap();
    writeln!(f, "time,tie.u,tie.a,pad.F_tie").unwrap();
    let n = ((210.0 + 10.0) / v / dt) as usize;
    let mut u_prev = [0.0; 2];
    for i in 0..n {
        let t = i as f64 * dt;
        let front = v * t - 5.0;
        let mut u = 0.0;
        for (x, &l) in pos.iter().zip(&loco) {
            let load = if l { 1.0 } else { 0.7 };
            u -= amplitude * load * winkler(front - x, beta);
        }
        let a = (u - 2.0 * u_prev[0] + u_prev[1]) / (dt * dt);
        u_prev = [u, u_prev[0]];
        writeln!(f, "{t},{u},{a},{}", u * 5e7).unwrap();
    }
}

#[test]
fn synthetic_passage_gives_32_peaks_and_the_known_spacing_ratios() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let mut runs = Vec::new();
    for (spacing, amplitude) in [(0.51, 1.0e-3), (0.61, 1.1e-3), (0.71, 1.28e-3)] {
        let file = dir.join(format!("s{spacing}.csv"));
        write_passage(&file, amplitude);
        runs.push(Run {
            label: format!("synthetic {spacing} m"),
            results: file,
            model: "lumped".into(),
            spacing,
            displacement: "tie.u".into(),
            acceleration: "tie.a".into(),
            reaction: "pad.F_tie".into(),
            particles: vec![],
            fabric: None,
            wall_time_s: None,
            mean_iterations: None,
        });
    }
    let set = ReportSet {
        title: "synthetic".into(),
        speed: 49.17,
        runs,
        base: dir.clone(),
    };
    let out = dir.join("out");
    let measures = build(&set, &out).expect("report");
    for m in &measures {
        assert_eq!(m.peaks, 32, "{}", m.label);
        let ratio = m.peak_displacement_coach / m.peak_displacement_locomotive;
        // Overlap of neighbouring axles' influence lines makes the ratio differ slightly from 0.7.
        assert!((ratio - 0.7).abs() < 0.05, "coach/loco ratio {ratio}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("| locomotive peak displacement | +28.0 % | +28 % |"),
        "{report}"
    );
    assert!(
        report.contains("| locomotive peak reaction | +28.0 % |"),
        "{report}"
    );
    for f in [
        "run1-displacement.svg",
        "run1-spectrum.svg",
        "spacing-lumped-displacement.svg",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
}
