//! Unit tests of [`SmoothTask::deviation`] (the guard of the Smoothed RBA).

use super::*;
use crate::geometry::{Contour, Curve};
use crate::smoothed::task::{goal, Neighbourhood};
use std::f64::consts::PI;

/// A task on `curve` in the xy plane, a 2 mm disk, a ±5° window about (90°, 0°, 0°).
fn task_on(curve: Curve) -> SmoothTask {
    let w = 5f64.to_radians();
    let half = 0.5 * PI;
    let t = SmoothTask {
        name: "t".into(),
        path: NominalPath::Contour {
            contour: Contour::planar(curve),
            k0: 0.1,
            dir: 1.0,
        },
        hood: Neighbourhood {
            radius: 0.002,
            plane: PLANE_TOLERANCE,
            window: [[half - w, half + w], [-w, w], [-w, w]],
            nominal: [half, 0.0, 0.0],
            cone: None,
            length: [0.2, 0.2],
            nominal_length: 0.2,
        },
        entry: None,
        case_study: false,
        lead: 0.0,
        designed_lead: None,
    };
    t.validate().unwrap();
    t
}

/// A 100 mm × 60 mm rectangle with sharp corners.
fn rectangle() -> SmoothTask {
    task_on(Curve::Polyline {
        vertices: vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.06], [0.0, 0.06]],
    })
}

fn pose(t: &SmoothTask, k: f64, off: [f64; 3], angles: [f64; 3]) -> Isometry3<f64> {
    let (p, m) = t.frame(k);
    goal(
        &(p + m * Vector3::from(off)),
        &m,
        angles,
        t.hood.nominal_length,
    )
}

#[test]
fn c_outside_its_window_is_a_deviation_and_inside_is_not() {
    let t = rectangle();
    let half = 0.5 * PI;
    let inside = pose(&t, 0.3, [0.0, 0.001, 0.0], [half, 0.0, 4f64.to_radians()]);
    assert_eq!(t.deviation(&inside), (0.0, 0.0));
    // 0.7° beyond c's bound on a straight side: the overshoot the verifier found between via points.
    let out = pose(&t, 0.3, [0.0, 0.0, 0.0], [half, 0.0, 5.7f64.to_radians()]);
    let (dp, da) = t.deviation(&out);
    assert_eq!(dp, 0.0);
    assert!(
        (da - 0.7f64.to_radians()).abs() < 1e-9,
        "{}",
        da.to_degrees()
    );
    // a and b too.
    let out = pose(&t, 0.3, [0.0; 3], [half + 6f64.to_radians(), 0.0, 0.0]);
    assert!((t.deviation(&out).1 - 1f64.to_radians()).abs() < 1e-9);
    let out = pose(&t, 0.3, [0.0; 3], [half, -7f64.to_radians(), 0.0]);
    assert!((t.deviation(&out).1 - 2f64.to_radians()).abs() < 1e-9);
}

#[test]
fn the_tip_off_the_disk_plane_is_a_deviation_beyond_the_plane_tolerance() {
    let t = rectangle();
    let a = [0.5 * PI, 0.0, 0.0];
    // 1 mm in plane and 0.14 mm off it: inside; 0.2 mm off it: 50 µm outside (a ball of the disk's
    // radius, the guard before, held both).
    assert_eq!(t.deviation(&pose(&t, 0.3, [1.4e-4, 0.001, 0.0], a)).0, 0.0);
    let (dp, _) = t.deviation(&pose(&t, 0.3, [2e-4, 0.001, 0.0], a));
    assert!((dp - 5e-5).abs() < 1e-9, "{dp}");
    // In plane beyond the radius.
    let (dp, _) = t.deviation(&pose(&t, 0.3, [0.0, 0.0025, 0.0], a));
    assert!((dp - 5e-4).abs() < 1e-9, "{dp}");
}

#[test]
fn at_a_sharp_corner_the_knife_may_turn_while_the_tip_is_in_the_corners_disk() {
    let t = rectangle();
    let half = 0.5 * PI;
    // The corner at (0.1, 0): contour parameter 0.3125, path k = 0.2125 from k0 = 0.1.
    let corner = 0.2125;
    // The tip 0.5 mm before it, the knife turned 40° towards the outgoing tangent: inside (a frame of
    // the corner's fan); 3 mm before it (outside the corner's 2 mm disk): outside; on a straight
    // stretch: outside.
    let g = pose(
        &t,
        corner - 0.0005 / 0.32,
        [0.0; 3],
        [half, 0.0, 40f64.to_radians()],
    );
    assert_eq!(t.deviation(&g), (0.0, 0.0));
    let g = pose(
        &t,
        corner - 0.003 / 0.32,
        [0.0; 3],
        [half, 0.0, 40f64.to_radians()],
    );
    assert!(t.deviation(&g).1 > 0.5, "{:?}", t.deviation(&g));
    let g = pose(&t, 0.1, [0.0; 3], [half, 0.0, 40f64.to_radians()]);
    assert!(t.deviation(&g).1 > 0.5, "{:?}", t.deviation(&g));
    // The case studies' model leaves c to the vias (and measures a ball): the 3 mm case is inside, and
    // so is 0.2 mm off the plane, while a beyond its window is not.
    let mut study = t.clone();
    study.case_study = true;
    let g = pose(
        &study,
        corner - 0.003 / 0.32,
        [0.0; 3],
        [half, 0.0, 40f64.to_radians()],
    );
    assert_eq!(study.deviation(&g), (0.0, 0.0));
    let g = pose(&study, 0.3, [2e-4, 0.001, 0.0], [half, 0.0, 0.0]);
    assert_eq!(study.deviation(&g), (0.0, 0.0));
    let g = pose(&study, 0.3, [0.0; 3], [half + 6f64.to_radians(), 0.0, 0.0]);
    assert!((study.deviation(&g).1 - 1f64.to_radians()).abs() < 1e-9);
}

#[test]
fn on_a_tight_arc_the_frame_of_a_neighbouring_point_within_the_disk_counts() {
    // A circle of 10 mm radius: 2 mm of arc turn the tangent by 11.5°.
    let t = task_on(Curve::Circle {
        center: [0.0, 0.0],
        radius: 0.01,
    });
    let half = 0.5 * PI;
    // c = 12° in the nearest frame: the frame of the point 1.6 mm ahead (9.2° further) sees 2.8°.
    let g = pose(&t, 0.3, [0.0; 3], [half, 0.0, 12f64.to_radians()]);
    assert_eq!(t.deviation(&g), (0.0, 0.0));
    let g = pose(&t, 0.3, [0.0; 3], [half, 0.0, -12f64.to_radians()]);
    assert_eq!(t.deviation(&g), (0.0, 0.0));
    // 18°: beyond every frame within the disk's reach (at most 11.5° + 5°).
    let g = pose(&t, 0.3, [0.0; 3], [half, 0.0, 18f64.to_radians()]);
    let (_, da) = t.deviation(&g);
    assert!(da > 1f64.to_radians(), "{}", da.to_degrees());
    // 14°: inside with the tip on the path; with the tip 1.5 mm off it the disks of the points beyond
    // about 8° of arc no longer hold it: outside.
    let g = pose(&t, 0.3, [0.0; 3], [half, 0.0, 14f64.to_radians()]);
    assert_eq!(t.deviation(&g), (0.0, 0.0));
    for side in [-1.0, 1.0] {
        let g = pose(
            &t,
            0.3,
            [0.0, side * 0.0015, 0.0],
            [half, 0.0, 14f64.to_radians()],
        );
        assert!(t.deviation(&g).1 > 0.0, "{side}");
    }
}

#[test]
fn b_and_c_are_compared_modulo_a_full_turn() {
    assert_eq!(excess(2.0 * PI + 0.01, [-0.1, 0.1], true), 0.0);
    assert!((excess(0.3, [-0.1, 0.1], true) - 0.2).abs() < 1e-12);
    assert_eq!(excess(5.0, [-PI, PI], true), 0.0);
    assert!((excess(2.0 * PI + 0.01, [-0.1, 0.1], false) - (2.0 * PI - 0.09)).abs() < 1e-12);
}

/// The led start path (`smoothed::lead`) on a 40-gon (9° corners every 21 mm, the dashboard's instrument
/// cluster): the entry's variables at both ends, every via inside its window, and the knife's heading
/// turning in small steps where the tangent-following start path turns it by half a corner at once.
#[test]
fn the_led_start_path_turns_the_knife_gradually_and_keeps_every_via_inside() {
    let half = 0.5 * PI;
    let r = 0.134;
    let vertices = (0..40)
        .map(|i| {
            let t = i as f64 * 2.0 * PI / 40.0;
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let entry = [0.0, 0.001, half, 0.0, 4f64.to_radians(), 0.2];
    let mut t = task_on(Curve::Polyline { vertices });
    t.entry = Some(entry);
    let ks = crate::smoothed::via_params(1024);
    let steps = |t: &SmoothTask| {
        let vias = t.discretise_at(&ks);
        for v in &vias {
            assert!(
                v.contains(&v.nominal()),
                "via at k = {} outside: {:?}",
                v.k,
                v.nominal()
            );
        }
        // Away from the ends (the entry is at a vertex; there the mean shrinks to the tangent).
        let r: Vec<_> = vias[100..924]
            .iter()
            .map(|v| v.pose(&v.nominal()).rotation)
            .collect();
        let worst = r
            .windows(2)
            .map(|w| w[0].angle_to(&w[1]))
            .fold(0.0, f64::max);
        (vias, worst)
    };
    let (_, plain) = steps(&t);
    t.lead = 0.024;
    let (vias, led) = steps(&t);
    assert_eq!(vias[0].nominal(), entry);
    assert_eq!(vias[1024].nominal(), entry);
    // Away from the ends no via is clamped: the lead (at most half a corner, 4.5°) fits the window about
    // its middle (4.75° after the guard's margin).
    for v in &vias[100..924] {
        assert!(
            v.nominal()[4].abs() < 4.7f64.to_radians(),
            "k = {}: {:?}",
            v.k,
            v.nominal()
        );
    }
    assert!(
        plain > 4f64.to_radians(),
        "tangent-following: {}",
        plain.to_degrees()
    );
    assert!(led < 1.5f64.to_radians(), "led: {}", led.to_degrees());
}

/// The designed start path (`smoothed::heading`) on the plastic cover's rectangle-140x80 (10 mm fillets):
/// every via inside its window, the entry's variables at both ends, and the knife's heading across the
/// vias smoother than the tangent's (its largest third difference a fraction of the tangent's).
#[test]
fn the_designed_start_path_turns_the_knife_as_an_s_curve_inside_the_window() {
    let half = 0.5 * PI;
    let entry = [0.0, 0.001, half, 0.0, 4f64.to_radians(), 0.2];
    let mut t = task_on(Curve::RoundedRectangle {
        center: [0.0, 0.0],
        width: 0.14,
        height: 0.08,
        corner_radius: 0.01,
        angle: 0.0,
    });
    t.entry = Some(entry);
    t.designed_lead = Some(crate::smoothed::heading::HeadingLimits {
        speed: 0.0375,
        velocity: 7.85,
        acceleration: 17.45,
    });
    let ks = crate::smoothed::via_params(192);
    let vias = t.discretise_at(&ks);
    assert_eq!(vias[0].nominal(), entry);
    assert_eq!(vias[192].nominal(), entry);
    // The knife's heading about the normal (+z) at every via, unwrapped.
    let knife: Vec<f64> = vias
        .iter()
        .map(|v| {
            let r = v.pose(&v.nominal()).rotation;
            let x = r * Vector3::x();
            x.y.atan2(x.x)
        })
        .collect();
    let tangent: Vec<f64> = vias
        .iter()
        .map(|v| {
            let z = v.frame.column(2);
            z.y.atan2(z.x)
        })
        .collect();
    let unwrap = |a: &[f64]| {
        let mut out = vec![a[0]];
        for w in a.windows(2) {
            let mut d = w[1] - w[0];
            d -= (d / (2.0 * PI)).round() * 2.0 * PI;
            out.push(out.last().unwrap() + d);
        }
        out
    };
    let third = |a: &[f64]| {
        a.windows(4)
            .map(|w| (w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    let (k, z) = (unwrap(&knife), unwrap(&tangent));
    // The window is used: the knife turns against a fillet before it (c near both edges).
    let c: Vec<f64> = vias.iter().map(|v| v.nominal()[4]).collect();
    let guard = 5f64.to_radians() * crate::smoothed::GUARD_MARGIN;
    assert!(c.iter().cloned().fold(f64::INFINITY, f64::min) < -0.8 * guard);
    assert!(c.iter().cloned().fold(f64::NEG_INFINITY, f64::max) > 0.8 * guard);
    for (i, v) in vias.iter().enumerate() {
        assert!(v.contains(&v.nominal()), "via {i} outside: {:?}", v.nominal());
        // The knife's heading is the tangent's turned by c (the window's convention).
        let d = k[i] - z[i] - PI - v.nominal()[4];
        assert!((d - (d / (2.0 * PI)).round() * 2.0 * PI).abs() < 1e-9, "via {i}: {d}");
    }
    assert!(third(&k) < 0.3 * third(&z), "knife {} tangent {}", third(&k), third(&z));
}
