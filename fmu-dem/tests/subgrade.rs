//! The base plate on a subgrade spring–dashpot (`Assembly::with_subgrade`), on the shipped small
//! assembly: the plate starts in equilibrium, a static rail-seat load is carried by the spring and
//! (through wall friction) the rigid side walls, the plate settles by the spring's share / k_f,
//! and rollback stays exact.

use dem_unit::assembly::Assembly;
use dem_unit::sim::{Sim, SimOptions};

/// Upward force of the rigid walls on the ballast (N): minus the vertical force on the walls.
fn wall_support(s: &mut Sim) -> f64 {
    s.engine()
        .unwrap()
        .contacts()
        .iter()
        .filter(|c| matches!(c.other, dem::Counterpart::Wall(_)))
        .map(|c| -(c.normal_force * c.normal.z + c.tangential_force.z))
        .sum()
}
use std::path::Path;
use std::sync::Arc;

/// k_f, c_f for the test: soft enough that the plate moves measurably (0.2 mm under 4 kN).
const K_F: f64 = 2e7;
const C_F: f64 = 2e4;

#[test]
fn subgrade_spring_carries_the_static_load_and_rollback_is_exact() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/default.bin");
    let a = Assembly::read(&p).unwrap();
    let g = a.spec.geometry;
    let mass = 2650.0 * g.box_length * g.box_width * 0.05;
    let b = Arc::new(
        a.with_subgrade(K_F, C_F, mass, 0.05, |s| println!("{s}"))
            .unwrap(),
    );
    let sg = b.subgrade.unwrap();
    assert_eq!(b.plate(), Some(b.particles.len() + 1));
    assert_eq!(b.walls.len(), a.walls.len() - 1, "base wall removed");
    assert!(b.report.settled, "no rest after the conversion");
    assert!(
        a.with_subgrade(K_F, C_F, mass, 0.0, |_| {}).is_err(),
        "zero plate thickness accepted"
    );
    let mut s = Sim::new(b.clone(), SimOptions::default()).unwrap();
    // at rest the spring carries everything: within the rest threshold (unbalanced ≤ 2 %)
    let f0 = s.subgrade_force().unwrap();
    assert!(
        (f0 / sg.preload - 1.0).abs() < 0.02,
        "spring {f0} N vs preload {} N",
        sg.preload
    );
    let z0 = s.plate_height().unwrap();
    let w0 = wall_support(&mut s);
    let saved = s.clone();
    // static load: 2 kN per seat held with local damping (as the rigid-base static test)
    let f = -2000.0;
    s.settle_under(f, 0.06, 0.7).unwrap();
    let df = s.subgrade_force().unwrap() - f0;
    let dw = wall_support(&mut s) - w0;
    let dz = s.plate_height().unwrap() - z0;
    println!(
        "load 2 × {:.0} N: spring +{df:.1} N, side-wall friction +{dw:.1} N; plate {dz:.4e} m (−spring/k_f = {:.4e} m); seats {:.4e} m",
        -f,
        -df / K_F,
        s.tie_displacement()
    );
    // vertical equilibrium of the box: spring and walls together carry the load (1 %: the rest
    // after 0.06 s with local damping, as the rigid-base static test's reaction)
    assert!(
        ((df + dw) / (-2.0 * f) - 1.0).abs() < 0.01,
        "spring {df} N + walls {dw} N vs load {} N",
        -2.0 * f
    );
    assert!(
        df > 0.8 * (-2.0 * f),
        "the spring carries most of the load: {df} N"
    );
    // the plate is at rest on its spring: displacement = −spring change / k_f
    assert!((-dz * K_F / df - 1.0).abs() < 0.01, "plate {dz} m");
    assert!(
        s.tie_displacement() < dz,
        "the seats go down by the plate's displacement plus the ballast's compression"
    );
    // rollback with the plate: restore and repeat one step bit for bit
    let mut r = saved.clone();
    r.ensure_built().unwrap();
    let mut q = saved;
    q.ensure_built().unwrap();
    r.advance(1e-3, -1500.0, 0.0).unwrap();
    q.advance(1e-3, -1500.0, 0.0).unwrap();
    assert_eq!(
        r.plate_height().unwrap().to_bits(),
        q.plate_height().unwrap().to_bits()
    );
    assert_eq!(
        r.tie_displacement().to_bits(),
        q.tie_displacement().to_bits()
    );
}
