//! Ellipse tests: constriction (chord and boundary cases, off-plane neighbours), the closest point, invalid
//! and zero semi-axes.

use super::*;

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y, 0.0)
}

#[test]
fn chord_case_returns_chord_midpoint() {
    let e = Ellipse::axis_aligned(1.0, 0.0, 2.0, 1.0);
    let q = e.constrict(&p(-5.0, 0.0), &p(5.0, 0.0), &p(0.5, 0.5), 1e-12);
    assert!((q - p(1.0, 0.0)).norm() < 1e-12, "{q:?}");
    // A neighbour inside the region: the chord runs from it to the exit point.
    let q = e.constrict(&p(2.0, 0.0), &p(9.0, 0.0), &p(1.0, 0.5), 1e-12);
    assert!((q - p(2.5, 0.0)).norm() < 1e-12, "{q:?}");
}

#[test]
fn boundary_case_matches_dense_sampling() {
    let e = Ellipse::rotated(1.0, 2.0, 3.0, 1.0, 0.7);
    let (a, b) = (p(6.0, 8.0), p(-4.0, 7.0));
    let q = e.constrict(&a, &b, &e.center(), 1e-12);
    assert!(e.contains(&q, 1e-9));
    let best = (0..200_000)
        .map(|k| detour(&a, &e.conic().at(2.0 * PI * k as f64 / 200_000.0), &b))
        .fold(f64::INFINITY, f64::min);
    assert!(
        detour(&a, &q, &b) <= best + 1e-9,
        "{} vs {}",
        detour(&a, &q, &b),
        best
    );
}

#[test]
fn off_plane_neighbours_use_reflection() {
    let e = Ellipse::axis_aligned(0.0, 0.0, 1.0, 1.0);
    let a = Point::new(-1.0, 0.0, 1.0);
    let b = Point::new(1.0, 0.0, 1.0);
    let q = e.constrict(&a, &b, &e.center(), 1e-12);
    assert!(q.norm() < 1e-12);
}

#[test]
fn closest_point_is_on_boundary_and_nearest() {
    let e = Ellipse::rotated(0.0, 0.0, 4.0, 1.5, 0.3);
    let x = p(5.0, 3.0);
    let q = e.closest_point(&x);
    let best = (0..100_000)
        .map(|k| (x - e.conic().at(2.0 * PI * k as f64 / 100_000.0)).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(((x - q).norm() - best).abs() < 1e-6);
    assert!(e.contains(&q, 1e-9));
}

#[test]
fn invalid_semi_axis_is_named() {
    let e = Ellipse::axis_aligned(0.0, 0.0, -1.0, 1.0);
    assert_eq!(
        e.validate().unwrap_err().to_string(),
        "a: -1: must not be negative"
    );
}

#[test]
fn zero_semi_axis_is_a_segment_and_both_zero_a_point() {
    // b = 0: the segment from (1 - 2 cos 0.5, 2 - 2 sin 0.5) to (1 + 2 cos 0.5, 2 + 2 sin 0.5).
    let e = Ellipse::rotated(1.0, 2.0, 2.0, 0.0, 0.5);
    e.validate().unwrap();
    let end = |t: f64| p(1.0 + t * 2.0 * 0.5f64.cos(), 2.0 + t * 2.0 * 0.5f64.sin());
    for (a, b) in [(p(6.0, 0.0), p(5.0, 7.0)), (p(-4.0, 1.0), p(4.0, 5.0))] {
        let q = e.constrict(&a, &b, &e.center(), 1e-12);
        assert!(e.contains(&q, 1e-9), "{q:?}");
        let best = (0..=100_000)
            .map(|k| detour(&a, &end(-1.0 + 2.0 * k as f64 / 100_000.0), &b))
            .fold(f64::INFINITY, f64::min);
        assert!(detour(&a, &q, &b) <= best + 1e-9);
    }
    assert!(!e.contains(&p(1.0, 2.5), 1e-6));
    assert!((e.closest_point(&p(10.0, 2.0)) - end(1.0)).norm() < 1e-12);
    let pt = Ellipse::axis_aligned(1.0, 2.0, 0.0, 0.0);
    pt.validate().unwrap();
    assert_eq!(
        pt.constrict(&p(5.0, 5.0), &p(-5.0, 5.0), &p(0.0, 0.0), 1e-9),
        p(1.0, 2.0)
    );
    assert!((pt.distance(&p(4.0, 6.0)) - 5.0).abs() < 1e-12);
}

#[test]
fn turned_direction_matches_sin_cos() {
    let mut worst = 0.0f64;
    for i in 0..=400 {
        let t = 0.05 * i as f64 - 10.0;
        let u = Dir::of(t.cos(), t.sin()).unwrap();
        for k in 0..=100 {
            let d = -0.5 + 0.01 * k as f64;
            let v = u.turned(d);
            let (s, c) = (t + d).sin_cos();
            worst = worst.max((v.c - c).abs().max((v.s - s).abs()));
        }
    }
    assert!(worst < 1e-15, "largest error {worst}");
}
