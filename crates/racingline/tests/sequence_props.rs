//! Property tests of Component2: on random small scenarios (holes on the plastic-cover board), the Nested RBA
//! never returns a sequence worse than its input, its cost never increases across iterations, and every
//! output passes the independent feasibility check.

use proptest::prelude::*;
use racingline::kinematics::Metric;
use racingline::strategy::{sequence, verify_sequence, SequenceSettings, Strategy};
use racingline::task::Scenario;

fn scenario(holes: &[(f64, f64, f64, bool)]) -> Scenario {
    let mut text = String::from(
        "name: random\nrobot: kr30l16\ntool_length: 0.25\nworkpiece: {origin: [1.9, 0.0, 0.5]}\n\
         defaults:\n  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}\n  tolerance: {type: disk, radius: 0.002}\n\
         tasks:\n",
    );
    for (i, (x, y, r, square)) in holes.iter().enumerate() {
        let curve = if *square {
            format!(
                "{{type: rounded_rectangle, center: [{x}, {y}], width: {}, height: {r}, corner_radius: 0}}",
                1.5 * r
            )
        } else {
            format!("{{type: circle, center: [{x}, {y}], radius: {r}}}")
        };
        let dir = ["ccw", "cw", "either"][i % 3];
        text.push_str(&format!(
            "  - name: h{i}\n    kind: contour\n    direction: {dir}\n    curve: {curve}\n"
        ));
    }
    Scenario::from_yaml(&text, "random.yaml").unwrap()
}

fn holes() -> impl Strategy_<Value = Vec<(f64, f64, f64, bool)>> {
    prop::collection::vec(
        (-0.4f64..0.4, -0.2f64..0.2, 0.01f64..0.06, any::<bool>()),
        3..5,
    )
}

use proptest::strategy::Strategy as Strategy_;

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    #[test]
    fn nested_rba_never_worse_and_feasible(h in holes(), time in any::<bool>()) {
        let sc = scenario(&h);
        let metric = if time { Metric::PtpTime } else { Metric::CSpaceDistance };
        let mut s = SequenceSettings::new(Strategy::C1, metric.clone());
        let c1 = sequence(&sc, &s, None).unwrap();
        prop_assert_eq!(verify_sequence(&sc, &c1), Ok(()));
        s.strategy = Strategy::C1C2;
        s.nested.iterations = Some(3);
        let c2 = sequence(&sc, &s, None).unwrap();
        prop_assert_eq!(verify_sequence(&sc, &c2), Ok(()));
        let cost = |r: &racingline::strategy::SequenceResult| if time { r.costs.time_s } else { r.costs.cspace_rad };
        prop_assert!(cost(&c2) <= cost(&c1) + 1e-9, "{} > {}", cost(&c2), cost(&c1));
        for w in c2.history.windows(2) {
            prop_assert!(w[1] <= w[0] + 1e-9 * (1.0 + w[0]), "history rises: {:?}", c2.history);
        }
        prop_assert!((c2.history.last().unwrap() - cost(&c2)).abs() <= 1e-9 * (1.0 + cost(&c2)));
    }
}

#[test]
fn plastic_cover_c1_c2_improves_every_iteration_and_checks() {
    let sc = Scenario::builtin("plastic-cover").unwrap();
    let mut s = SequenceSettings::new(Strategy::C1C2, Metric::CSpaceDistance);
    s.nested.iterations = Some(4);
    let r = sequence(&sc, &s, None).unwrap();
    verify_sequence(&sc, &r).unwrap();
    let c1 = r.c1_layered.unwrap();
    assert!(r.costs.cspace_rad < c1.cspace_rad);
    for w in r.history.windows(2) {
        assert!(w[1] <= w[0]);
    }
    // A tampered result fails the check.
    let mut bad = r.clone();
    bad.entries[0].q_exit[5] += 0.1;
    assert!(verify_sequence(&sc, &bad).unwrap_err().contains("q_exit"));
    let mut bad = r.clone();
    bad.costs.cspace_rad *= 0.9;
    assert!(verify_sequence(&sc, &bad)
        .unwrap_err()
        .starts_with("costs:"));
}

#[test]
fn segments_and_point_tasks_sequence_and_check() {
    let text = "name: mixed\nrobot: kr30l16\ntool_length: 0.25\nworkpiece: {origin: [1.9, 0.0, 0.5]}\n\
                defaults:\n  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}\n  direction: either\n\
                tasks:\n\
                \x20 - {name: seam, kind: segment, from: [-0.3, -0.1, 0], to: [-0.1, 0.1, 0]}\n\
                \x20 - {name: shot, kind: point, at: [0.2, 0.0, 0], tolerance: {type: sphere, radius: 0.01}}\n\
                \x20 - {name: hole, kind: contour, curve: {type: circle, center: [0.0, -0.15], radius: 0.03}}\n";
    let sc = Scenario::from_yaml(text, "mixed.yaml").unwrap();
    for st in [Strategy::C1, Strategy::C1C2, Strategy::C1PlusC2] {
        let mut s = SequenceSettings::new(st, Metric::CSpaceDistance);
        s.nested.iterations = Some(3);
        let r = sequence(&sc, &s, None).unwrap();
        verify_sequence(&sc, &r).unwrap_or_else(|e| panic!("{}: {e}", st.name()));
        let shot = r.entries.iter().find(|e| e.task == 1).unwrap();
        assert_eq!(shot.q, shot.q_exit, "a point task exits where it enters");
        let seam = r.entries.iter().find(|e| e.task == 0).unwrap();
        // A directed segment leaves at its other end: the exit configuration differs.
        assert!((0..6).any(|i| (seam.q[i] - seam.q_exit[i]).abs() > 1e-3));
    }
}
