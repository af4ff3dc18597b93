//! Property tests of every region kind (house style §4): point constriction returns a point of the region,
//! never worse than the current point, and not worse than the best of a dense sample of region points
//! (to a relative 1e-6); the closest point lies in the region and is no farther than any sample.
//!
//! Feasibility uses the project's tolerance, `1e-9 * max(1, |p|_inf)` (`geometry::FEASIBILITY_RTOL`).
//! Seeds are fixed; failures are recorded under `proptest-regressions/`.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use racingline::geometry::{
    detour, feasibility_tolerance, BoxRegion, Contour, Curve, Disk, Ellipse, Ellipsoid, Frame,
    Planar, PlaneRegion, Point, Polygon, Region, Rotation, Shape, Sphere,
};
use std::f64::consts::{PI, TAU};

/// Cases per region kind.
const CASES: u32 = 256;

fn config(seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 200,
        ..ProptestConfig::default()
    }
}

// ----- region strategies -----

fn c2() -> impl Strategy<Value = [f64; 2]> {
    prop::array::uniform2(-10.0..10.0f64)
}
fn c3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-10.0..10.0f64)
}
fn rotation() -> impl Strategy<Value = Rotation> {
    prop::array::uniform3(-PI..PI).prop_map(|r| Rotation::rpy(r[0], r[1], r[2]))
}
fn frame() -> impl Strategy<Value = Frame> {
    (prop::array::uniform3(-5.0..5.0f64), rotation()).prop_map(|(o, r)| Frame::new(o, r))
}

/// Vertices on an ellipse at jittered, increasing angles: strictly convex, either orientation.
fn convex_polygon() -> impl Strategy<Value = Polygon> {
    (
        c2(),
        0.3..5.0f64,
        0.3..5.0f64,
        -PI..PI,
        prop::collection::vec(0.0..0.8f64, 3..10),
        any::<bool>(),
    )
        .prop_map(|(c, ax, ay, rot, jitter, clockwise)| {
            let n = jitter.len() as f64;
            let (s, co) = rot.sin_cos();
            let mut v: Vec<[f64; 2]> = jitter
                .iter()
                .enumerate()
                .map(|(i, j)| {
                    let t = TAU * (i as f64 + j) / n;
                    let (x, y) = (ax * t.cos(), ay * t.sin());
                    [c[0] + co * x - s * y, c[1] + s * x + co * y]
                })
                .collect();
            if clockwise {
                v.reverse();
            }
            Polygon::new(v)
        })
}

/// A star-shaped (generally non-convex) closed polyline.
fn star_polyline() -> impl Strategy<Value = Curve> {
    (
        c2(),
        prop::collection::vec((0.0..0.8f64, 0.3..3.0f64), 3..12),
    )
        .prop_map(|(c, pts)| {
            let n = pts.len() as f64;
            let vertices = pts
                .iter()
                .enumerate()
                .map(|(i, (j, r))| {
                    let t = TAU * (i as f64 + j) / n;
                    [c[0] + r * t.cos(), c[1] + r * t.sin()]
                })
                .collect();
            Curve::Polyline { vertices }
        })
}

fn curve() -> impl Strategy<Value = Curve> {
    prop_oneof![
        star_polyline(),
        (c2(), 0.2..5.0f64).prop_map(|(center, radius)| Curve::Circle { center, radius }),
        (c2(), 0.2..5.0f64, 0.2..5.0f64, 0.0..1.0f64, -PI..PI).prop_map(
            |(center, width, height, k, angle)| {
                Curve::RoundedRectangle {
                    center,
                    width,
                    height,
                    corner_radius: 0.5 * k * width.min(height),
                    angle,
                }
            }
        ),
        (c2(), 0.2..5.0f64, 0.2..5.0f64, -PI..PI).prop_map(|(center, length, width, angle)| {
            Curve::Stadium {
                center,
                length,
                width,
                angle,
            }
        }),
    ]
}

fn contour() -> impl Strategy<Value = Shape> {
    (curve(), prop::option::of(frame()))
        .prop_map(|(curve, frame)| Shape::Contour(Contour::new(curve, frame)))
}

fn plane_region() -> impl Strategy<Value = PlaneRegion> {
    prop_oneof![
        (c2(), 0.2..5.0f64, 0.2..5.0f64, -PI..PI)
            .prop_map(|(c, a, b, t)| PlaneRegion::Ellipse(Ellipse::rotated(c[0], c[1], a, b, t))),
        (c2(), 0.2..5.0f64).prop_map(|(c, r)| PlaneRegion::Disk(Disk::new(c[0], c[1], r))),
        convex_polygon().prop_map(PlaneRegion::Polygon),
    ]
}

// ----- dense samples of a region -----

/// Deterministic fractions in [0, 1) (golden-ratio sequence).
fn frac(k: usize) -> f64 {
    (k as f64 * 0.618_033_988_749_895).fract()
}

/// Points of the unit sphere on a latitude-longitude grid.
fn sphere_grid(n: usize) -> impl Iterator<Item = Point> {
    (0..=n).flat_map(move |i| {
        let th = PI * i as f64 / n as f64;
        (0..2 * n).map(move |j| {
            let ph = PI * j as f64 / n as f64;
            Point::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
        })
    })
}

/// Boundary samples plus points inside (convex combinations of boundary samples; the filled kinds are
/// convex), or surface samples plus points inside for volumes.
fn samples(shape: &Shape) -> Vec<Point> {
    let mut out: Vec<Point> = match shape {
        Shape::Sphere(s) => sphere_grid(90)
            .map(|u| Point::from(s.center) + u * s.radius)
            .collect(),
        Shape::Ellipsoid(e) => sphere_grid(90)
            .map(|u| {
                Point::from(e.center)
                    + e.rotation.matrix() * u.component_mul(&Point::from(e.semi_axes))
            })
            .collect(),
        Shape::Box(b) => {
            let n = 50;
            let mut v = Vec::new();
            for axis in 0..3 {
                let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
                for level in [b.min[axis], b.max[axis]] {
                    for u in 0..=n {
                        for w in 0..=n {
                            let mut p = Point::zeros();
                            p[axis] = level;
                            p[j] = b.min[j] + (b.max[j] - b.min[j]) * u as f64 / n as f64;
                            p[k] = b.min[k] + (b.max[k] - b.min[k]) * w as f64 / n as f64;
                            v.push(p);
                        }
                    }
                }
            }
            v
        }
        _ => (0..4000)
            .map(|k| shape.boundary_point(k as f64 / 4000.0).expect("a boundary"))
            .collect(),
    };
    let filled = !matches!(shape, Shape::Contour(_));
    if filled {
        let n = out.len();
        for k in 0..800 {
            let (p, q) = (out[(k * 7919) % n], out[(k * 104_729 + 13) % n]);
            out.push(p + (q - p) * frac(k + 1));
        }
    }
    out
}

// ----- the properties -----

/// Where the neighbours and query points come from: around the region, near its samples, or (for planar
/// kinds) in their plane.
#[derive(Debug, Clone)]
struct Probe {
    a: [f64; 3],
    b: [f64; 3],
    x: [f64; 3],
    mode: u8,
    pick: [usize; 3],
}

fn probe() -> impl Strategy<Value = Probe> {
    (
        prop::array::uniform3(-1.5..1.5f64),
        prop::array::uniform3(-1.5..1.5f64),
        prop::array::uniform3(-1.5..1.5f64),
        0u8..4,
        prop::array::uniform3(any::<usize>()),
    )
        .prop_map(|(a, b, x, mode, pick)| Probe {
            a,
            b,
            x,
            mode,
            pick,
        })
}

fn check(shape: &Shape, probe: &Probe) -> Result<(), TestCaseError> {
    prop_assume!(shape.validate().is_ok());
    let pts = samples(shape);
    let bb = shape.bbox();
    let scale = bb.diagonal().max(1e-3);
    let mid = (bb.min + bb.max) * 0.5;
    let spread = |v: &[f64; 3]| mid + Point::from(*v) * scale;
    let (mut a, mut b) = (spread(&probe.a), spread(&probe.b));
    match probe.mode {
        // Near the region: sample points moved by a little.
        1 => {
            a = pts[probe.pick[0] % pts.len()] + Point::from(probe.a) * (0.05 * scale);
            b = pts[probe.pick[1] % pts.len()] + Point::from(probe.b) * (0.05 * scale);
        }
        // In the plane z = 0 (for 2-D kinds: the on-plane branch).
        2 => {
            a.z = 0.0;
            b.z = 0.0;
        }
        _ => {}
    }
    if shape.dim() == 2 && probe.mode == 3 {
        // Both on one side of the plane (the reflection).
        a.z = a.z.abs() + 0.1;
        b.z = b.z.abs() + 0.1;
    }
    let current = pts[probe.pick[2] % pts.len()];
    let mu = 1e-10 * scale;

    let q = shape.constrict(&a, &b, &current, mu);
    let tol = feasibility_tolerance(&q);
    prop_assert!(
        shape.distance(&q) <= tol,
        "constrict left the region: {q:?} at {}",
        shape.distance(&q)
    );
    prop_assert!(shape.contains(&q, tol));
    let fq = detour(&a, &q, &b);
    let fc = detour(&a, &current, &b);
    prop_assert!(
        fq <= fc * (1.0 + 1e-12) + 1e-12,
        "worse than current: {fq} > {fc}"
    );
    let fbest = pts
        .iter()
        .map(|p| detour(&a, p, &b))
        .fold(f64::INFINITY, f64::min);
    prop_assert!(
        fq <= fbest * (1.0 + 1e-6) + 1e-12,
        "worse than samples: {fq} > {fbest} (a {a:?}, b {b:?}, q {q:?})"
    );

    let x = if probe.mode == 1 {
        pts[probe.pick[0] % pts.len()] + Point::from(probe.x) * (0.05 * scale)
    } else {
        spread(&probe.x)
    };
    let c = shape.closest_point(&x);
    prop_assert!(
        shape.distance(&c) <= feasibility_tolerance(&c),
        "closest point outside: {c:?}"
    );
    let dbest = pts
        .iter()
        .map(|p| (x - p).norm())
        .fold(f64::INFINITY, f64::min);
    let dc = (x - c).norm();
    prop_assert!(
        dc <= dbest + 1e-9 * scale,
        "closest point farther than a sample: {dc} > {dbest}"
    );
    prop_assert!((shape.distance(&x) - dc).abs() <= 1e-9 * scale);
    prop_assert!(shape.contains(&shape.center(), feasibility_tolerance(&shape.center())));
    Ok(())
}

proptest! {
    #![proptest_config(config(0x5eed_0001))]
    #[test]
    fn polygon(p in convex_polygon(), pr in probe()) {
        check(&Shape::Polygon(p), &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0002))]
    #[test]
    fn contour_kinds(s in contour(), pr in probe()) {
        check(&s, &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0003))]
    #[test]
    fn sphere(c in c3(), r in 0.2..5.0f64, pr in probe()) {
        check(&Shape::Sphere(Sphere { center: c, radius: r }), &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0004))]
    #[test]
    fn aabox(lo in c3(), size in prop::array::uniform3(0.2..5.0f64), pr in probe()) {
        let hi = [lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]];
        check(&Shape::Box(BoxRegion::new(lo, hi)), &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0005))]
    #[test]
    fn ellipsoid(c in c3(), e in prop::array::uniform3(0.2..5.0f64), r in rotation(), pr in probe()) {
        check(&Shape::Ellipsoid(Ellipsoid::rotated(c, e, r)), &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0006))]
    #[test]
    fn planar(region in plane_region(), f in frame(), pr in probe()) {
        check(&Shape::Planar(Planar::new(region, f)), &pr)?;
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0007))]
    #[test]
    fn disk_and_ellipse(region in plane_region(), pr in probe()) {
        let shape = match region {
            PlaneRegion::Ellipse(e) => Shape::Ellipse(e),
            PlaneRegion::Disk(d) => Shape::Disk(d),
            PlaneRegion::Polygon(p) => Shape::Polygon(p),
        };
        check(&shape, &pr)?;
    }
}

/// Every kind reads and writes with its `kind` tag, and unknown fields are rejected.
#[test]
fn every_kind_round_trips_through_json() {
    let kinds = [
        r#"{"kind":"polygon","vertices":[[0,0],[0,1],[1,0]]}"#,
        r#"{"kind":"contour","curve":{"type":"polyline","vertices":[[0,0],[2,0],[1,1],[2,2],[0,2]]}}"#,
        r#"{"kind":"contour","curve":{"type":"stadium","center":[0,0],"length":3,"width":1},"frame":{"origin":[0,0,1],"rotation":{"matrix":[[1,0,0],[0,0,-1],[0,1,0]]}}}"#,
        r#"{"kind":"sphere","center":[0,0,0],"radius":1}"#,
        r#"{"kind":"box","min":[0,0,0],"max":[1,2,3]}"#,
        r#"{"kind":"ellipsoid","center":[0,0,0],"semi_axes":[1,2,3],"rotation":{"rpy":[0.1,0.2,0.3]}}"#,
        r#"{"kind":"planar","region":{"kind":"polygon","vertices":[[0,0],[1,0],[0,1]]},"frame":{"origin":[1,1,1]}}"#,
    ];
    let names = [
        "polygon",
        "contour",
        "contour",
        "sphere",
        "box",
        "ellipsoid",
        "planar",
    ];
    let dims = [2, 2, 3, 3, 3, 3, 3];
    for ((json, name), dim) in kinds.iter().zip(names).zip(dims) {
        let s: Shape = serde_json::from_str(json).unwrap_or_else(|e| panic!("{json}: {e}"));
        s.validate().unwrap();
        assert_eq!((s.kind(), s.dim()), (name, dim));
        let back: Shape = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        let extra = json.replacen('{', r#"{"bogus":1,"#, 1);
        assert!(serde_json::from_str::<Shape>(&extra).is_err(), "{extra}");
    }
    // The polygon was written clockwise and is stored counter-clockwise.
    let s: Shape = serde_json::from_str(kinds[0]).unwrap();
    assert_eq!(
        serde_json::to_string(&s).unwrap(),
        r#"{"kind":"polygon","vertices":[[0.0,0.0],[1.0,0.0],[0.0,1.0]]}"#
    );
    for s in ["sphere", "box", "ellipsoid"] {
        let shape: Shape =
            serde_json::from_str(kinds[names.iter().position(|n| *n == s).unwrap()]).unwrap();
        assert_eq!(shape.boundary_point(0.5), None);
    }
}

/// Two cases the property tests found in the ellipse/disk constriction (`ellipse.rs`, `Conic`): with a
/// neighbour off the plane the detour can have two local minima on the boundary, and a descent from one
/// start stopped in the wrong one. The second case reaches the same code through a `planar` disk.
/// Regression test for the multi-start (coarse boundary sample) in `Conic::constrict_boundary`.
#[test]
fn conic_boundary_search_local_minimum() {
    let ellipse = Shape::Ellipse(Ellipse::rotated(
        0.0,
        0.0,
        0.2,
        2.4187173560035276,
        1.7575658234012852,
    ));
    let probe = Probe {
        a: [0.41894792715091544, 0.8482598662242178, 0.0],
        b: [0.0, -1.4394594005010772, -1.1680130866883836],
        x: [0.0; 3],
        mode: 3,
        pick: [0, 0, 7417122018150479275],
    };
    let first = check(&ellipse, &probe);
    let frame = Frame::new(
        [0.0; 3],
        Rotation::rpy(-0.15996336189600616, -1.5174781432009679, 3.034843452462887),
    );
    let disk = Shape::Planar(Planar::new(
        PlaneRegion::Disk(Disk::new(0.0, 0.0, 0.2)),
        frame,
    ));
    let probe = Probe {
        a: [0.3059618876094543, 1.3207504452813208, -1.4680998666596579],
        b: [
            -0.32687297392182413,
            -0.7539186521413134,
            0.3201002173064116,
        ],
        x: [0.0; 3],
        mode: 3,
        pick: [0, 0, 5050022892751804638],
    };
    let second = check(&disk, &probe);
    assert!(first.is_ok() && second.is_ok(), "{first:?} {second:?}");
}
