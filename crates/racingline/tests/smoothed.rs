//! Component3: GetTrajectory's derivatives against finite differences, frequency independence of the
//! cost, the arc-length re-parameterisation, the Smoothed RBA's guarantees and bad input.
//!
//! Tolerances: finite-difference checks 1e-3 relative to the largest value of the derivative (plus the
//! jump of the next derivative inside the difference window); tool speed within 1 % of the law's speed
//! times the path length; cost change < 5 % when the frequency doubles.

use racingline::kinematics::Joints;
use racingline::smoothed::{
    nominal_start, smooth, tip_offset, Evaluator, SmoothScenario, SmoothSettings, GUARD_MARGIN,
};

fn nominal(
    name: &str,
    frequency: f64,
) -> (
    SmoothScenario,
    racingline::motion::CspaceTrajectory,
    Vec<Joints>,
) {
    let sc = SmoothScenario::load(name).unwrap();
    let mut ev = Evaluator::new(&sc.robot, tip_offset(&sc.task), &sc.law, frequency).unwrap();
    ev.set_guard(&sc.task, GUARD_MARGIN);
    let (q, _) = nominal_start(&sc.robot, &sc.task, &mut ev, sc.vias, None, None).unwrap();
    let tr = ev.trajectory(&q).unwrap();
    (sc, tr, q)
}

/// Central differences of `x` lie within the range of `dx` over the window, up to `tol`.
fn check_fd(x: &[Joints], dx: &[Joints], dt: f64, what: &str) {
    let scale = dx
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-9);
    for i in 1..x.len() - 1 {
        for k in 0..6 {
            let fd = (x[i + 1][k] - x[i - 1][k]) / (2.0 * dt);
            let lo = dx[i - 1][k].min(dx[i][k]).min(dx[i + 1][k]);
            let hi = dx[i - 1][k].max(dx[i][k]).max(dx[i + 1][k]);
            let tol = 1e-3 * scale;
            assert!(
                fd >= lo - tol && fd <= hi + tol,
                "{what}: sample {i} joint {k}: difference {fd}, analytic {lo}..{hi}"
            );
        }
    }
}

#[test]
fn derivatives_agree_with_finite_differences() {
    for name in ["c-arm", "plastic-cover/circle"] {
        let (_, tr, _) = nominal(name, 1000.0);
        check_fd(&tr.q, &tr.qd, tr.dt, "velocity");
        check_fd(&tr.qd, &tr.qdd, tr.dt, "acceleration");
        check_fd(&tr.qdd, &tr.qddd, tr.dt, "jerk");
        assert!(tr
            .check_limits(&SmoothScenario::load(name).unwrap().robot)
            .is_none());
    }
}

#[test]
fn max_jerk_does_not_grow_with_the_frequency() {
    for name in ["c-arm", "plastic-cover/circle", "plastic-cover/rectangle"] {
        let a = nominal(name, 500.0).1.max_jerk();
        let b = nominal(name, 1000.0).1.max_jerk();
        assert!(
            (b - a).abs() < 0.05 * a,
            "{name}: {a} at 500 Hz, {b} at 1000 Hz"
        );
    }
}

#[test]
fn tool_speed_follows_the_motion_law() {
    let (sc, tr, _) = nominal("plastic-cover/circle", 200.0);
    let tip = tip_offset(&sc.task);
    let pts: Vec<_> =
        tr.q.iter()
            .map(|q| (sc.robot.fk(q) * nalgebra::Point3::from(tip)).coords)
            .collect();
    let length: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let cruise = sc.law.eval(0.5 * sc.law.duration()).v * length;
    for i in 1..pts.len() - 1 {
        let speed = (pts[i + 1] - pts[i - 1]).norm() / (2.0 * tr.dt);
        let want = sc.law.eval(i as f64 * tr.dt).v * length;
        assert!(
            (speed - want).abs() < 0.01 * cruise,
            "sample {i}: tool speed {speed} m/s, law {want} m/s"
        );
    }
}

#[test]
fn smoothed_rba_never_worsens_and_stays_inside() {
    let sc = SmoothScenario::load("c-arm").unwrap();
    let st = SmoothSettings {
        vias: sc.vias,
        frequency: 100.0,
        iterations: Some(1),
        ..Default::default()
    };
    let r = smooth(&sc.robot, &sc.task, &sc.law, None, None, &st, |_, _| {}).unwrap();
    // One iteration lowers the peak jerk by 6.6 % (1.320 -> 1.233 rad/s³); the best-so-far result makes
    // `<=` true even for a search that never moves, so the test asks for the improvement.
    assert!(
        r.final_max_jerk < 0.98 * r.initial_max_jerk,
        "{} -> {}",
        r.initial_max_jerk,
        r.final_max_jerk
    );
    assert!(r.history.windows(2).all(|w| w[1] <= w[0]));
    assert!(r.trajectory.check_limits(&sc.robot).is_none());
    for q in &r.trajectory.q {
        let (dp, da) = sc.task.deviation(&sc.robot.fk(q));
        assert!(
            dp == 0.0 && da == 0.0,
            "outside the relaxation by {dp} m, {da} rad"
        );
    }
    assert_eq!(r.max_deviation, (0.0, 0.0));
}

#[test]
fn the_global_stage_goes_beyond_the_pattern_search() {
    // The C-arm's pattern search alone converges in a few seconds; the CMA-ES stage started from its
    // point (and run after the first sweep here) must lower the cost further, within every limit and
    // inside the relaxation at every output sample.
    let sc = SmoothScenario::load("c-arm").unwrap();
    let base = SmoothSettings {
        vias: sc.vias,
        frequency: 100.0,
        iterations: Some(200),
        time_limit: 600.0,
        ..Default::default()
    };
    let alone = SmoothSettings {
        global_sigma: 0.0,
        ..base
    };
    let a = smooth(&sc.robot, &sc.task, &sc.law, None, None, &alone, |_, _| {}).unwrap();
    assert_eq!(a.status, racingline::budget::Termination::Converged);
    // The iteration cap (200 sweeps' worth of evaluations) bounds the work, not the clock: the result
    // does not depend on the machine's load.
    let g = SmoothSettings {
        global_after: 0.0,
        time_limit: 600.0,
        ..base
    };
    let r = smooth(&sc.robot, &sc.task, &sc.law, None, None, &g, |_, _| {}).unwrap();
    assert!(
        r.final_max_jerk < 0.95 * a.final_max_jerk,
        "{} with the global stage, {} without",
        r.final_max_jerk,
        a.final_max_jerk
    );
    assert!(r.history.windows(2).all(|w| w[1] <= w[0]));
    assert!(r.trajectory.check_limits(&sc.robot).is_none());
    for q in &r.trajectory.q {
        let (dp, da) = sc.task.deviation(&sc.robot.fk(q));
        assert!(
            dp == 0.0 && da == 0.0,
            "outside the relaxation by {dp} m, {da} rad"
        );
    }
    assert!((r.final_max_jerk_double_frequency - r.final_max_jerk).abs() < 0.05 * r.final_max_jerk);
}

#[test]
fn bad_input_is_reported() {
    let text =
        include_str!("../data/smooth/circle.yaml").replace("duration: 12.0", "duration: 1.0");
    let sc = SmoothScenario::parse(&text, "short.yaml").unwrap();
    let st = SmoothSettings {
        vias: sc.vias,
        frequency: 100.0,
        iterations: Some(1),
        ..Default::default()
    };
    let e = smooth(&sc.robot, &sc.task, &sc.law, None, None, &st, |_, _| {})
        .unwrap_err()
        .to_string();
    // The search first tries to repair the path inside the relaxation, then says it could not.
    assert!(
        e.starts_with("duration: 1 s: too short for the joint limits along the nominal path"),
        "{e}"
    );
    assert!(e.contains("did not repair it (joint"), "{e}");
    assert!(e.contains("try a duration of at least"), "{e}");
    let st = SmoothSettings { vias: 0, ..st };
    let e = smooth(&sc.robot, &sc.task, &sc.law, None, None, &st, |_, _| {})
        .unwrap_err()
        .to_string();
    assert_eq!(e, "vias: 0: at least 3 via intervals are needed");
    let e = SmoothScenario::load("plastic-cover/hexagon")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "scenario: plastic-cover/hexagon: no such built-in scenario or file; built-in: plastic-cover/rectangle"
        ),
        "{e}"
    );
    let text = [
        "name: empty",
        "robot: kr30l16",
        "duration: 10",
        "vias: 20",
        "frequency: 500",
        "law: {type: min_jerk}",
        "task:",
        "  kind: contour",
        "  origin: [1.9, 0, 0.5]",
        "  curve: {type: circle, center: [0, 0], radius: 0.0}",
        "  direction: ccw",
        "  tool_length: 0.25",
        "  tolerance: 0.002",
        "  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}",
        "  nominal_deg: [90, 0, 0]",
    ]
    .join("\n");
    let e = SmoothScenario::parse(&text, "empty.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("empty.yaml:0: task = : "), "{e}");
}

#[test]
fn closed_contours_exit_one_turn_further() {
    for name in ["plastic-cover/circle", "plastic-cover/rectangle"] {
        let (_, _, q) = nominal(name, 100.0);
        let w = racingline::smoothed::winding(&q[0], &q[q.len() - 1]).expect("whole turns");
        assert_eq!(
            w.iter().map(|x| x.abs()).sum::<i32>(),
            1,
            "{name}: winding {w:?}"
        );
        assert_eq!(w[5].abs(), 1, "{name}: A6 turns once: {w:?}");
    }
}

#[test]
fn component2_entry_points_feed_the_smoothed_rba() {
    let sc = racingline::task::Scenario::load("plastic-cover").unwrap();
    let i = sc.tasks.iter().position(|t| t.name == "hole-d120").unwrap();
    let ep = sc.reachable_entry(i).expect("a reachable entry");
    let law = racingline::motion::MotionLaw::trapezoidal(12.0, 0.1, 0.1, 0.5).unwrap();
    let st = SmoothSettings {
        vias: 24,
        frequency: 100.0,
        iterations: Some(1),
        ..Default::default()
    };
    let r =
        racingline::smoothed::smooth_entry(&sc.cell, &sc.tasks[i], &ep, &law, &st, None, |_, _| {})
            .unwrap();
    let q0 = ep.q.unwrap();
    assert!(
        (0..6).all(|k| (r.trajectory.q[0][k] - q0[k]).abs() < 1e-9),
        "starts at the entry configuration"
    );
    let qe = ep.q_exit.unwrap();
    let last = r.trajectory.q[r.trajectory.len() - 1];
    assert!(
        (0..6).all(|k| (last[k] - qe[k]).abs() < 1e-6),
        "ends at the exit configuration"
    );
    // The reported figures are those of the returned trajectories (recomputed here), and one iteration
    // from the Component2 entry already lowers the max jerk (the smoother returns its best so far, so
    // "not worse" would hold for any search; a strict gain can fail).
    assert_eq!(r.final_max_jerk, r.trajectory.max_jerk());
    assert_eq!(r.initial_max_jerk, r.initial_trajectory.max_jerk());
    eprintln!(
        "hole-d120, one iteration: max jerk {} -> {}",
        r.initial_max_jerk, r.final_max_jerk
    );
    assert!(r.trajectory.max_jerk() < r.initial_trajectory.max_jerk());
    assert_eq!(
        r.max_deviation,
        (0.0, 0.0),
        "inside the relaxation at every sample"
    );
}

#[test]
fn vias_spaced_in_the_laws_time_stay_inside() {
    // `via_spacing`: parameters from 0 to 1, increasing, denser in the ramps; 0 gives j / m. The search
    // with them keeps the guarantees (limits, relaxation at every output sample, never worse).
    let sc = SmoothScenario::load("c-arm").unwrap();
    let m = sc.vias;
    let uniform = racingline::smoothed::via_params_spaced(m, &sc.law, 0.0);
    assert_eq!(uniform, racingline::smoothed::via_params(m));
    let ks = racingline::smoothed::via_params_spaced(m, &sc.law, 0.5);
    assert_eq!((ks[0], ks[m]), (0.0, 1.0));
    assert!(ks.windows(2).all(|w| w[1] > w[0]));
    assert!(
        ks[1] - ks[0] < 1.0 / m as f64,
        "the first interval is shorter than j / m: {}",
        ks[1]
    );
    let st = SmoothSettings {
        vias: m,
        frequency: 100.0,
        iterations: Some(2),
        via_spacing: 0.5,
        ..Default::default()
    };
    let r = smooth(&sc.robot, &sc.task, &sc.law, None, None, &st, |_, _| {}).unwrap();
    assert_eq!(r.via_k, ks);
    assert!(
        r.final_max_jerk < r.initial_max_jerk,
        "two iterations must lower the jerk: {} -> {}",
        r.initial_max_jerk,
        r.final_max_jerk
    );
    assert!(r.trajectory.check_limits(&sc.robot).is_none());
    for q in &r.trajectory.q {
        let (dp, da) = sc.task.deviation(&sc.robot.fk(q));
        assert!(
            dp == 0.0 && da == 0.0,
            "outside the relaxation by {dp} m, {da} rad"
        );
    }
}

#[test]
fn a_scenario_may_carry_its_robot_model_inline() {
    use racingline::kinematics::{preset, AngleUnit};
    // The C-arm on a KR 30 L16 whose A4 is limited to +-100 deg: the nominal path, which needs A4 at
    // about -64 deg at its start, is still feasible; at +-40 deg the scenario's entry is out of reach.
    let model = |lim: &str| {
        let y = preset("kr30l16")
            .unwrap()
            .to_yaml(AngleUnit::Deg)
            .replace("name: \"KUKA KR 30 L16\"", "name: \"kr30 a4\"");
        let (lo, hi) = (
            format!("[-185, -135, -120, -{lim},"),
            format!("[185, 35, 158, {lim},"),
        );
        let y = y
            .replace("[-185, -135, -120, -350,", &lo)
            .replace("[185, 35, 158, 350,", &hi);
        assert!(y.contains(&lo) && y.contains(&hi), "{y}");
        y.lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| format!("  {l}\n"))
            .collect::<String>()
    };
    let carm = include_str!("../data/smooth/c-arm.yaml");
    let text = carm.replace("robot: kr30l16\n", &format!("robot:\n{}", model("100")));
    let sc = SmoothScenario::parse(&text, "carm.yaml").unwrap();
    assert_eq!(sc.robot.name(), "kr30 a4");
    assert_eq!(sc.robot.spec().max[3], 100f64.to_radians());
    let mut ev = Evaluator::new(&sc.robot, tip_offset(&sc.task), &sc.law, 50.0).unwrap();
    let (q, e) = nominal_start(&sc.robot, &sc.task, &mut ev, sc.vias, None, None).unwrap();
    assert!(e.feasible());
    assert!(q.iter().all(|q| q[3].abs() <= 100f64.to_radians()));
    let text = carm.replace("robot: kr30l16\n", &format!("robot:\n{}", model("40")));
    let sc = SmoothScenario::parse(&text, "carm.yaml").unwrap();
    let mut ev = Evaluator::new(&sc.robot, tip_offset(&sc.task), &sc.law, 50.0).unwrap();
    assert!(nominal_start(&sc.robot, &sc.task, &mut ev, sc.vias, None, None).is_err());
}
