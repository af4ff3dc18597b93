//! `c1+c2`'s construction (strategy/insertion.rs): CIH whose trial and kept insertions give the whole tour
//! the layered graph's configurations. On the plastic cover, C-space, the construction before it (the new
//! entry and its two neighbours constricted only) ended at 1.494 rad; round 5's at 1.347 rad (C1→C2: 1.326);
//! with the or-opt search over the order after the Nested RBA (strategy/relocate.rs) at 1.201 rad.
use racingline::kinematics::Metric;
use racingline::strategy::{sequence, verify_sequence, SequenceSettings, Strategy};
use racingline::task::Scenario;

#[test]
fn c1_plus_c2_on_the_plastic_cover_is_checked_and_below_the_old_construction() {
    let sc = Scenario::builtin("plastic-cover").unwrap();
    let s = SequenceSettings::new(Strategy::C1PlusC2, Metric::CSpaceDistance);
    let r = sequence(&sc, &s, None).unwrap();
    verify_sequence(&sc, &r).unwrap();
    let mut order = r.order.clone();
    order.sort_unstable();
    assert_eq!(order, (0..sc.tasks.len()).collect::<Vec<_>>());
    assert!(
        r.costs.cspace_rad < 1.30,
        "c1+c2 {:.4} rad: not below round 5's 1.347 (C1→C2 1.326)",
        r.costs.cspace_rad
    );
    for w in r.history.windows(2) {
        assert!(w[1] <= w[0] + 1e-9, "the polish rose: {:?}", r.history);
    }
}

/// With PTP time the order CIH builds on the plastic cover differs from C1→C2's; the or-opt search over
/// the order (strategy/relocate.rs) moves task 0 and ends below C1→C2 (measured 1.775 s against 1.996 s).
#[test]
fn c1_plus_c2_on_the_plastic_cover_by_time_is_below_c1_c2() {
    let sc = Scenario::builtin("plastic-cover").unwrap();
    let mut s = SequenceSettings::new(Strategy::C1C2, Metric::PtpTime);
    let c1c2 = sequence(&sc, &s, None).unwrap();
    s.strategy = Strategy::C1PlusC2;
    let r = sequence(&sc, &s, None).unwrap();
    verify_sequence(&sc, &r).unwrap();
    assert!(
        r.costs.time_s < c1c2.costs.time_s,
        "c1+c2 {:.4} s, c1-c2 {:.4} s",
        r.costs.time_s,
        c1c2.costs.time_s
    );
    assert_ne!(r.order, c1c2.order, "not C1->C2's answer");
    for w in r.history.windows(2) {
        assert!(w[1] <= w[0] + 1e-9, "the cost rose: {:?}", r.history);
    }
}
