//! A lower bound of the knife's heading jerk on a rounded rectangle: the least max `|d³θ/dt³|` of a
//! heading `θ(t)` that stays within `±w` of the contour's tangent heading `φ(s(t))` under the task's
//! motion law (`smoothed::heading::least_jerk_heading` on a time grid). A6 turns the knife about the tool
//! axis: an effective motion whose knife stays in its window has a max jerk of at least this bound on the
//! heading, less what other joints contribute to the knife's turn.
//!
//! `cargo run --release -p racingline --example heading_bound [-- WIDTH HEIGHT RADIUS SPEED]`
//! (m, m, m, m/s; default: the plastic cover's rectangle-140x80, 10 mm corners at 30 mm/s, the
//! trapezoidal law of the demo job: ramps of 0.2 of the duration, blend 0.5). It prints the bound for the
//! window ±5° and inside the guard (95 %), from four entry points (the middle of a long side, of a short
//! side, the start of a fillet, the middle of a fillet).
use racingline::geometry::{Contour, Curve};
use racingline::motion::MotionLaw;
use racingline::kinematics::presets::preset;
use racingline::smoothed::heading::{least_jerk_heading, Rates};

/// The time grid, s.
const DT: f64 = 0.005;

fn main() -> racingline::Result<()> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|x| x.parse().expect("numbers: WIDTH HEIGHT RADIUS SPEED"))
        .collect();
    let [w, h, r, v] = match a.as_slice() {
        [w, h, r, v] => [*w, *h, *r, *v],
        _ => [0.14, 0.08, 0.01, 0.03],
    };
    let contour = Contour::planar(Curve::RoundedRectangle {
        center: [0.0, 0.0],
        width: w,
        height: h,
        corner_radius: r,
        angle: 0.0,
    });
    let len = contour.length();
    let law = MotionLaw::trapezoidal(len / v, 0.2, 0.2, 0.5)?;
    println!(
        "rounded rectangle {w} x {h} m, corners {r} m, {v} m/s mean ({len:.4} m in {:.3} s), grid {DT} s",
        law.duration()
    );
    // Entries: the rectangle's pieces start at the middle of the right side (k = 0) going
    // anticlockwise; the others by arc length.
    let side = h - 2.0 * r;
    let quarter = 0.5 * std::f64::consts::PI * r;
    let entries = [
        ("middle of a short side", 0.0),
        ("start of a fillet", 0.5 * side),
        ("middle of a fillet", 0.5 * side + 0.5 * quarter),
        ("middle of a long side", 0.5 * side + quarter + 0.5 * (w - 2.0 * r)),
    ];
    let spec = preset("kr30l16")?.spec().clone();
    let (v6, a6) = (spec.max_velocity[5], spec.max_acceleration[5]);
    let a6_rates = Rates {
        first: v6 * DT,
        second: a6 * DT * DT,
    };
    println!("KR 30 L16 A6: {v6:.3} rad/s, {a6:.3} rad/s²");
    for (name, s0) in entries {
        let phi = heading_in_time(&contour, &law, s0 / len);
        let p = contour.point_at(s0 / len);
        println!("  entry at ({:.1}, {:.1}) mm:", 1e3 * p.x, 1e3 * p.y);
        let cases = [
            ("window ±5°", 5.0, None),
            ("guard 95 %", 4.75, None),
            ("window ±5° and A6's bounds", 5.0, Some(a6_rates)),
        ];
        for (label, deg, rates) in cases {
            let e = f64::to_radians(deg);
            let window = vec![(-e, e); phi.len()];
            let Some((_, worst)) = least_jerk_heading(&phi, &window, (0.0, 0.0), rates) else {
                println!("  {name}: {label}: no solution");
                continue;
            };
            println!(
                "  entry at the {name} (s0 = {:.1} mm), {label}: least max heading jerk {:.2} rad/s³",
                1e3 * s0,
                worst / DT.powi(3)
            );
        }
    }
    Ok(())
}

/// The tangent's heading (unwrapped, rad) at every grid time from the entry at `k0`.
fn heading_in_time(contour: &Contour, law: &MotionLaw, k0: f64) -> Vec<f64> {
    let n = (law.duration() / DT).round() as usize;
    let mut out: Vec<f64> = Vec::with_capacity(n + 1);
    let mut prev = 0.0;
    for i in 0..=n {
        let s = law.eval((i as f64 * DT).min(law.duration())).s;
        let t = contour.tangent_at((k0 + s).rem_euclid(1.0));
        let raw = t.y.atan2(t.x);
        let base = out.last().copied().unwrap_or(raw);
        let mut d = raw - prev;
        d -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        out.push(if out.is_empty() { raw } else { base + d });
        prev = raw;
    }
    out
}
