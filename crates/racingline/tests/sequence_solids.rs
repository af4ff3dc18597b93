//! Table 7.4 with collision checking on (issue 13): the plastic cover's `-solids` variant (its board as a
//! body and the floor, besides the robot's links and the tool) sequenced by `c1-c2`. The collision filter
//! is on and removes IK solutions, every one it removed collides by the independent sampled re-check
//! (`verify::sampled`: distances of its own, not the filter's closed forms), and every chosen entry and exit
//! configuration is free by that re-check, with the model's posed tool tip where the OPW FK puts it.

use racingline::collision::Mode;
use racingline::kinematics::{Joints, Metric};
use racingline::strategy::{sequence, verify_sequence, SequenceSettings, Strategy};
use racingline::task::{collision_model, ConfigFilter, Scenario};
use racingline::verify::sampled::{sampled_clearance, tip_of, SampledVerdict};
use std::sync::{Arc, Mutex};

#[test]
fn the_cover_with_solids_gets_free_entries_and_its_filter_removes_colliding_ones() {
    let mut sc = Scenario::builtin("plastic-cover-solids").unwrap();
    // Keep what the filter refuses (the first 50) and count what it is asked.
    let inner = sc
        .cell
        .accept
        .clone()
        .expect("a cell with solids has a filter");
    let seen = Arc::new(Mutex::new((0usize, Vec::<Joints>::new())));
    let s = seen.clone();
    sc.cell.accept = Some(ConfigFilter(Arc::new(move |q: &Joints| {
        let ok = (inner.0)(q);
        let mut g = s.lock().unwrap();
        g.0 += 1;
        if !ok && g.1.len() < 50 {
            g.1.push(*q);
        }
        ok
    })));
    let mut settings = SequenceSettings::new(Strategy::C1C2, Metric::CSpaceDistance);
    settings.nested.iterations = Some(3);
    let r = sequence(&sc, &settings, None).unwrap();
    verify_sequence(&sc, &r).unwrap();
    let (asked, removed) = std::mem::take(&mut *seen.lock().unwrap());
    assert!(
        !removed.is_empty(),
        "the filter removed nothing ({asked} asked)"
    );
    // The re-check's own model, built afresh from the scenario's solids.
    let model = collision_model(&sc.cell, &sc.solids).unwrap();
    for q in &removed {
        let c = sampled_clearance(&model, q, Mode::Processing, 0.001).unwrap();
        assert_ne!(
            c.verdict,
            SampledVerdict::Free,
            "removed but free: {q:?} {c:?}"
        );
    }
    for e in &r.entries {
        for q in [e.q, e.q_exit] {
            let c = sampled_clearance(&model, &q, Mode::Processing, 0.001).unwrap();
            assert_eq!(
                c.verdict,
                SampledVerdict::Free,
                "{}: {c:?}",
                sc.tasks[e.task].name
            );
            let tip = tip_of(&model, &q).unwrap();
            assert!((tip.coords - sc.cell.tip(&q)).norm() < 1e-9);
        }
    }
    println!(
        "{asked} IK solutions asked, at least {} removed",
        removed.len()
    );
}
