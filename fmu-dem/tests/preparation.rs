//! Preparation of a micro assembly (small box, sizes × 2.4: ≈ 90 particles, ≈ 15 s): it settles,
//! the crosstie sits near its design level, and two runs from the same seed are identical.

use dem_unit::assembly::{Assembly, PrepSpec};

fn micro() -> PrepSpec {
    PrepSpec {
        size_scale: 2.4,
        ..PrepSpec::small(1)
    }
}

#[test]
fn micro_preparation_settles_and_is_deterministic() {
    let (a, b) = std::thread::scope(|s| {
        let ha = s.spawn(|| Assembly::prepare(&micro(), |_| {}).unwrap());
        let hb = s.spawn(|| Assembly::prepare(&micro(), |_| {}).unwrap());
        (ha.join().unwrap(), hb.join().unwrap())
    });
    assert!(a.report.settled, "{:#?}", a.report.log);
    assert!(a.particles.len() >= 50, "{} particles", a.particles.len());
    // deterministic from the seed: everything but the wall-clock report
    assert_eq!(a.particles, b.particles);
    assert_eq!(a.shapes, b.shapes);
    assert!(a.state == b.state, "states differ");
    let w = a.world().unwrap();
    let g = a.spec.geometry;
    let bottom = w.position(a.tie()).z - 0.5 * g.tie_height;
    // seated within 30 % of the layer thickness of the design level (coarse micro box)
    assert!(
        (bottom - g.depth_below_tie).abs() < 0.3 * g.depth_below_tie,
        "tie bottom {bottom} vs {}",
        g.depth_below_tie
    );
    let c = a.checks().unwrap();
    assert!(c.max_overlap_ratio < 0.02, "{}", c.max_overlap_ratio);
}
