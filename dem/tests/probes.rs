//! Probes: acceleration traces, contact list, and that turning probes or split profiling on
//! does not change the run.

mod common;

use dem::{Counterpart, ParticleKind, Vec3, World};

fn scene() -> World {
    let kind = ParticleKind::Polyhedron {
        vertices: 12,
        library: 4,
    };
    common::poured(120, kind, Vec3::new(0.4, 0.4, 1.0), 5, 0.0)
}

#[test]
fn probes_and_profiling_do_not_change_the_run() {
    let mut a = scene();
    a.run(6000).unwrap();
    let mut b = scene();
    b.set_profiling(true);
    b.trace_accelerations(&[0, 7]);
    for _ in 0..60 {
        b.run(100).unwrap();
        let _ = b.contacts();
    }
    assert_eq!(a.state(), b.state());
    // the trace holds one sample per step per traced body, a = F/m
    let tr = b.acceleration_trace();
    assert_eq!(tr.len(), 2 * 6000);
    let last = tr.last().unwrap();
    assert_eq!(last.body, 7);
    let f = b.state().force[7];
    assert!((last.acceleration - f * (1.0 / b.body(7).mass)).norm() < 1e-12);
    assert!(b.profile().contact_law > 0.0);
}

#[test]
fn contact_list_reports_unit_normals_and_balances_each_body() {
    // 1.6 s: the pour has come to rest (at 0.4 s the stones were still falling, with 0 or 1
    // contact at a time, so the checks below saw next to nothing; 287 contacts from 1.6 s on)
    let mut w = scene();
    w.run(80_000).unwrap();
    let list = w.contacts();
    assert!(list.len() > 200, "{} contacts", list.len());
    for c in &list {
        assert!((c.normal.norm() - 1.0).abs() < 1e-12);
        assert!(c.normal_force >= 0.0 && c.overlap > 0.0);
    }
    // Σ of listed contact forces on each body equals its per-body contact force sum
    for k in 0..w.body_count() {
        let mut f = Vec3::ZERO;
        for c in &list {
            let on_other = c.normal * c.normal_force + c.tangential_force;
            if c.body == k {
                f -= on_other;
            }
            if c.other == Counterpart::Body(k) {
                f += on_other;
            }
        }
        assert!(
            (f - w.contact_force(k)).norm() < 1e-9 * (1.0 + f.norm()),
            "body {k}"
        );
    }
}
