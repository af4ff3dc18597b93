//! Radius-0 targets (issue 16): an instance of points is a TSP, mixed point and disk targets are solved by
//! every algorithm, and the independent check holds every point target to its centre.

use proptest::prelude::*;
use racingline::geometry::{closed_length, Disk, Ellipse, Point, Shape, Sphere};
use racingline::tspn::{solve, verify_tour, SolveSettings, Termination, ALGORITHM_NAMES};

/// The optimal closed-tour length through `pts` by enumeration of the orders starting at 0 (n ≤ 9).
fn brute_force_tsp(pts: &[Point]) -> f64 {
    fn go(pts: &[Point], path: &mut Vec<usize>, left: &mut Vec<usize>, len: f64, best: &mut f64) {
        let last = pts[*path.last().unwrap()];
        if left.is_empty() {
            *best = best.min(len + (last - pts[path[0]]).norm());
            return;
        }
        for k in 0..left.len() {
            let j = left.swap_remove(k);
            let l = len + (pts[j] - last).norm();
            if l < *best {
                path.push(j);
                go(pts, path, left, l, best);
                path.pop();
            }
            left.push(j);
            let m = left.len() - 1;
            left.swap(k, m);
        }
    }
    let mut best = f64::INFINITY;
    go(
        pts,
        &mut vec![0],
        &mut (1..pts.len()).collect(),
        0.0,
        &mut best,
    );
    best
}

fn settings(name: &str) -> SolveSettings {
    SolveSettings {
        algorithm: name.parse().unwrap(),
        ..Default::default()
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 24,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Radius 0 everywhere: `racingline` finds the optimal TSP tour of up to 9 points (checked by
    /// enumeration), every algorithm returns the centres themselves.
    #[test]
    fn points_only_is_a_tsp(xy in prop::collection::vec((0.0..100.0f64, 0.0..100.0f64), 3..9)) {
        let regions: Vec<Shape> = xy.iter().map(|&(x, y)| Shape::Disk(Disk::new(x, y, 0.0))).collect();
        let centres: Vec<Point> = xy.iter().map(|&(x, y)| Point::new(x, y, 0.0)).collect();
        let opt = brute_force_tsp(&centres);
        for name in ALGORITHM_NAMES {
            let r = solve(&regions, &settings(name)).unwrap();
            verify_tour(&regions, &r.order, &r.points, r.length).map_err(TestCaseError::fail)?;
            for (i, p) in r.order.iter().zip(&r.points) {
                prop_assert_eq!(*p, centres[*i], "{}: point target moved", name);
            }
            prop_assert!(r.length >= opt - 1e-9 * opt, "{name}: {} below the optimum {opt}", r.length);
            if *name == "racingline" {
                prop_assert!(r.length <= opt * (1.0 + 1e-9), "racingline {} vs optimum {opt}", r.length);
            }
        }
    }

    /// Point targets (disks and ellipses of size 0, segments) mixed with proper disks.
    #[test]
    fn mixed_points_segments_and_disks(
        items in prop::collection::vec((0.0..100.0f64, 0.0..100.0f64, 0.0..8.0f64, 0usize..4), 2..14)
    ) {
        let regions: Vec<Shape> = items.iter().map(|&(x, y, r, kind)| match kind {
            0 => Shape::Disk(Disk::new(x, y, 0.0)),
            1 => Shape::Ellipse(Ellipse::rotated(x, y, r, 0.0, x - y)),
            2 => Shape::Ellipse(Ellipse::axis_aligned(x, y, 0.0, 0.0)),
            _ => Shape::Disk(Disk::new(x, y, r)),
        }).collect();
        for name in ALGORITHM_NAMES {
            let r = solve(&regions, &settings(name)).unwrap();
            verify_tour(&regions, &r.order, &r.points, r.length).map_err(TestCaseError::fail)?;
            prop_assert_eq!(r.status, Termination::Converged);
        }
    }
}

#[test]
fn zero_radius_spheres_in_3d() {
    let regions: Vec<Shape> = (0..12)
        .map(|i| {
            let t = i as f64;
            Shape::Sphere(Sphere::new(
                10.0 * t.cos(),
                10.0 * t.sin(),
                t,
                (i % 3) as f64,
            ))
        })
        .collect();
    for name in ["cih", "cih+c3opt", "racingline"] {
        let r = solve(&regions, &settings(name)).unwrap();
        verify_tour(&regions, &r.order, &r.points, r.length).unwrap();
        assert!((closed_length(&r.points) - r.length).abs() < 1e-9 * r.length);
    }
}

#[test]
fn the_check_fails_a_point_target_missed() {
    let regions = vec![
        Shape::Disk(Disk::new(0.0, 0.0, 0.0)),
        Shape::Disk(Disk::new(10.0, 0.0, 1.0)),
        Shape::Disk(Disk::new(5.0, 5.0, 0.0)),
    ];
    let r = solve(&regions, &settings("racingline")).unwrap();
    verify_tour(&regions, &r.order, &r.points, r.length).unwrap();
    let mut pts = r.points.clone();
    let k = r.order.iter().position(|&i| i == 0).unwrap();
    pts[k].x += 1e-6;
    let len = closed_length(&pts);
    assert!(verify_tour(&regions, &r.order, &pts, len).is_err());
}

#[test]
fn negative_nan_and_infinite_radii_stay_errors() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let regions = vec![
            Shape::Disk(Disk::new(0.0, 0.0, 1.0)),
            Shape::Disk(Disk::new(5.0, 0.0, bad)),
        ];
        let e = solve(&regions, &SolveSettings::default()).unwrap_err();
        assert!(e.to_string().starts_with("radius of item 1: "), "{e}");
    }
}

/// Out of time at once on a large instance: every algorithm still returns a complete feasible tour through
/// its budget-expired paths (Hilbert start, cut neighbour lists, bounded polish), with status time_limit.
#[test]
fn expired_budget_on_a_large_instance_gives_a_feasible_tour() {
    let regions: Vec<Shape> = (0..8000u64)
        .map(|i| {
            let h = i.wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let (x, y) = (
                (h >> 44) as f64 / 16.0,
                ((h >> 20) & 0xF_FFFF) as f64 / 1024.0,
            );
            Shape::Disk(Disk::new(x, y, (i % 4) as f64 * 0.5))
        })
        .collect();
    for name in ["racingline", "cih", "nn+c3opt", "tsp-tpp+3impr"] {
        let s = SolveSettings {
            time_limit: Some(1e-3),
            ..settings(name)
        };
        let r = solve(&regions, &s).unwrap();
        verify_tour(&regions, &r.order, &r.points, r.length).unwrap();
        assert_eq!(r.status, Termination::TimeLimit, "{name}");
    }
}
