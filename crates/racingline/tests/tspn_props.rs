//! Property tests of the sequencing algorithms: every tour is a permutation with every point in its region
//! and a correctly reported length; RBA and C3-Opt never lengthen their input.

mod common;

use common::disk_or_ellipse;
use proptest::prelude::*;
use racingline::geometry::{Disk, Point, Region, Shape};
use racingline::tpp::{mrba, Euclidean, RbaSettings, Tour};
use racingline::tspn::{
    c3opt, solve, verify_tour, Budget, C3OptSettings, Counts, SolveSettings, ALGORITHM_NAMES,
};

fn region() -> impl Strategy<Value = Shape> {
    disk_or_ellipse()
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 48,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_algorithm_returns_a_feasible_permutation(regions in prop::collection::vec(region(), 1..14)) {
        for name in ALGORITHM_NAMES {
            let s = SolveSettings { algorithm: name.parse().unwrap(), ..Default::default() };
            let r = solve(&regions, &s).unwrap();
            if let Err(e) = verify_tour(&regions, &r.order, &r.points, r.length) {
                return Err(TestCaseError::fail(format!("{name}: {e}")));
            }
        }
    }

    #[test]
    fn mrba_never_lengthens(regions in prop::collection::vec(region(), 3..20), fracs in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 20)) {
        // Start from arbitrary feasible points (blends of centre and boundary points).
        let step = Euclidean::new(&regions);
        let places: Vec<Point> = regions.iter().zip(&fracs).map(|(r, (t, s))| {
            let b = r.boundary_point(*t).unwrap();
            r.center() * (1.0 - s) + b * *s
        }).collect();
        let mut tour = Tour { order: (0..regions.len()).collect(), places };
        let before = tour.cost(&step);
        let res = mrba(&step, &mut tour, &RbaSettings::new(1e-9, 1e-9));
        prop_assert!(res.cost <= before + 1e-9 * before.max(1.0), "{} > {}", res.cost, before);
        for (r, p) in tour.order.iter().zip(&tour.places) {
            prop_assert!(regions[*r].distance(p) <= 1e-9 * p.amax().max(1.0));
        }
    }

    #[test]
    fn c3opt_never_lengthens(regions in prop::collection::vec(region(), 4..12)) {
        let step = Euclidean::new(&regions);
        let mut tour = Tour::from_order(&step, (0..regions.len()).collect());
        mrba(&step, &mut tour, &RbaSettings::new(1e-6, 1e-6));
        let before = tour.cost(&step);
        let mut counts = Counts::default();
        let s = C3OptSettings { rba: RbaSettings::new(1e-6, 1e-6), mu: 1e-6 };
        let after = c3opt(&step, tour, &s, &Budget::unlimited(), &mut counts);
        let mut order = after.order.clone();
        order.sort_unstable();
        prop_assert_eq!(order, (0..regions.len()).collect::<Vec<_>>());
        prop_assert!(after.cost(&step) <= before + 1e-9 * before.max(1.0));
    }
}

#[test]
fn cih_matches_the_optimum_on_a_small_gentilini_instance() {
    // tspn2DE5_1 (Gentilini et al. 2013): optimum 191.255 (Table 7.1); CIH finds it.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benchmarks/instances/gentilini");
    let inst = racingline::io::read_instance(&root.join("tspn2DE5_1.dat")).unwrap();
    let s = SolveSettings {
        algorithm: "cih".parse().unwrap(),
        ..Default::default()
    };
    let r = solve(&inst.regions, &s).unwrap();
    verify_tour(&inst.regions, &r.order, &r.points, r.length).unwrap();
    assert!((r.length - 191.255).abs() < 1e-3, "{}", r.length);
}

#[test]
fn bad_settings_are_named() {
    let regions = vec![Shape::Disk(Disk::new(0.0, 0.0, 1.0))];
    let s = SolveSettings {
        eps: Some(-1.0),
        ..Default::default()
    };
    assert_eq!(
        solve(&regions, &s).unwrap_err().to_string(),
        "eps: -1: must be a positive number"
    );
    let e = "foo+bar"
        .parse::<racingline::tspn::Algorithm>()
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("algorithm: foo+bar: unknown algorithm"),
        "{e}"
    );
    assert_eq!(
        solve(&[], &SolveSettings::default())
            .unwrap_err()
            .to_string(),
        "regions: 0: the instance has no regions"
    );
}
