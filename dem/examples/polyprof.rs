use dem::*;
use std::time::Instant;
fn main() {
    let cfg = SimConfig {
        time_step: 2e-5,
        local_damping: 0.7,
        ..SimConfig::default()
    };
    let mut w = World::new(cfg, ContactTable::uniform(1, ContactParams::ballast())).unwrap();
    let spec = PourSpec {
        seed: 9,
        initial_speed: 0.5,
        ..PourSpec::ballast(
            1500,
            ParticleKind::Polyhedron {
                vertices: 14,
                library: 16,
            },
            Vec3::ZERO,
            Vec3::new(1.2, 1.2, 2.0),
        )
    };
    pour_into_box(&mut w, &spec).unwrap();
    let t0 = Instant::now();
    w.run(12000).unwrap();
    println!(
        "settle {:.1} s, counts {:?}",
        t0.elapsed().as_secs_f64(),
        w.contact_counts()
    );
    w.set_time_step(1e-5).unwrap();
    w.set_local_damping(0.0).unwrap();
    w.set_profiling(true);
    w.reset_profile();
    let t0 = Instant::now();
    w.run(1000).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "{:.3} M particle-steps/s (threads {}), {:?}",
        1500.0 * 1000.0 / dt / 1e6,
        rayon::current_num_threads(),
        w.profile()
    );
}
