//! Prints the passage signature at crosstie 15: peak count, per-car peaks, spectral peaks.
use fmu_track::analysis::{amplitude_spectrum, count_downward_peaks, spectral_peaks};
use fmu_track::{passage::record_passage, ModelConfig, TrackParams, TrainTrackModel};

fn main() {
    let cfg = ModelConfig {
        track: TrackParams {
            coupled_tie: 0,
            ..TrackParams::default()
        },
        ..ModelConfig::default()
    };
    let mut m = TrainTrackModel::new(cfg).unwrap();
    let rec = record_passage(&mut m, 15, 1e-3, 0.0).unwrap();
    println!(
        "peaks(0.5) {}",
        count_downward_peaks(&rec.tie_displacement, 0.5)
    );
    let min = rec.peak_displacement();
    for (i, v, p) in fmu_track::analysis::downward_peaks(&rec.tie_displacement, 0.02 * min.abs()) {
        println!(
            "  t {:.3} disp {:.4} mm prom {:.4}",
            rec.t[i],
            v * 1e3,
            p * 1e3
        );
    }
    let f: Vec<f64> = (10..=600).map(|i| i as f64 * 0.05).collect();
    for (name, sig) in [
        ("disp", &rec.tie_displacement),
        ("acc", &rec.tie_acceleration),
        ("seat", &rec.rail_seat_force),
    ] {
        let a = amplitude_spectrum(sig, 1e-3, &f);
        let amax = a.iter().copied().fold(0.0, f64::max);
        let mut p = spectral_peaks(&f, &a);
        p.retain(|q| q.1 > 0.1 * amax);
        println!("{name}: max {amax:e}");
        for (fr, am) in p {
            println!("   {fr:.2} Hz {:.3}", am / amax);
        }
    }
}
