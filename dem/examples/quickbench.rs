//! Quick single-thread timing of the dem-bench packings, per CPU-second, with a hash of the
//! final state (to check that a refactor is bit-identical). Not part of the test suite.
//! Usage: `quickbench spheres|polyhedra STEPS [THREADS]` (needs the dem-bench cache);
//! `QB_PROFILE=1` turns on the split stage timing.
use dem::*;
use std::hash::{Hash, Hasher};
fn cpu() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    let after = stat.rsplit_once(')').unwrap().1;
    let f: Vec<&str> = after.split_whitespace().collect();
    (f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap()) / 100.0
}
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a
        .get(1)
        .map(|s| s.as_str())
        .unwrap_or("polyhedra")
        .to_string();
    let steps: u64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(50);
    let threads: usize = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let (kind, bx) = if name == "spheres" {
        (ParticleKind::Sphere, Vec3::new(2.6, 1.3, 2.0))
    } else {
        (
            ParticleKind::Polyhedron {
                vertices: 14,
                library: 32,
            },
            Vec3::new(3.6, 1.8, 2.0),
        )
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = World::new(
            SimConfig::default(),
            ContactTable::uniform(1, ContactParams::ballast()),
        )
        .unwrap();
        let spec = PourSpec {
            seed: 2026,
            initial_speed: 0.5,
            ..PourSpec::ballast(10080, kind, Vec3::ZERO, bx)
        };
        pour_into_box(&mut w, &spec).unwrap();
        let dir = std::env::var("CARGO_TARGET_DIR").unwrap_or("target".into());
        let bytes = std::fs::read(format!("{dir}/dem-bench-cache/{name}-10080.poses")).unwrap();
        let poses: Vec<(Vec3, Quat, Vec3, Vec3)> = postcard::from_bytes(&bytes).unwrap();
        for (b, (x, q, v, om)) in poses.into_iter().enumerate() {
            w.set_pose(b, x, q).unwrap();
            w.set_velocity(b, v, om).unwrap();
        }
        w.initialize().unwrap();
        // QB_PROFILE=1: split narrow-phase / contact-law timing (must not change the hash)
        w.set_profiling(std::env::var("QB_PROFILE").is_ok());
        w.run(30).unwrap();
        let c0 = cpu();
        let t0 = std::time::Instant::now();
        w.run(steps).unwrap();
        let c = cpu() - c0;
        let wall = t0.elapsed().as_secs_f64();
        let mut h = std::collections::hash_map::DefaultHasher::new();
        postcard::to_allocvec(w.state()).unwrap().hash(&mut h);
        println!(
            "{name} {threads}t: {:.3} M/CPU-s ({:.2} s CPU, {:.0} % share), hash {:016x}",
            10080.0 * steps as f64 / c / 1e6,
            c,
            100.0 * c / wall / threads as f64,
            h.finish()
        );
    });
}
