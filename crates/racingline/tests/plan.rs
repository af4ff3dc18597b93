//! The whole job (issue 6): the plan of a built-in scenario passes its independent check, is never worse
//! than its c1 baseline, and its pieces fit together.

#[path = "common/cover.rs"]
mod cover;
#[path = "common/second_check.rs"]
mod second_check;

use cover::{cover, motion, quick};
use racingline::kinematics::Metric;
use racingline::plan::{plan, tool_robot, LawSpec, SegmentKind, TaskMotion};
use racingline::strategy::Strategy;
use racingline::verify::{check_plan, ViolationKind};

/// The second check (tests/common/second_check.rs: own FK, own differences, own contour distance) of a
/// plan `plan()` returned — which has passed the verifier already, so calling that again could not fail.
fn recheck(sc: &racingline::task::Scenario, p: &racingline::plan::Plan) {
    let vmax = second_check::kr30l16_vmax();
    if let Err(e) = second_check::recheck(sc, p, &vmax) {
        panic!("second check: {e}");
    }
}

/// The verifier's verdict, the violation's message on failure (no exception: the planner refuses every
/// plan that fails, docs/verify.md).
fn verify_plan(sc: &racingline::task::Scenario, p: &racingline::plan::Plan) -> Result<(), String> {
    assert!(
        !p.notes.iter().any(|n| n.contains("independent check")),
        "{:?}",
        p.notes
    );
    check_plan(sc, p).map(|_| ()).map_err(|v| v.to_string())
}

#[test]
fn plastic_cover_plan_is_feasible_and_not_worse_than_c1() {
    let sc = cover();
    for (strategy, metric) in [
        (Strategy::C1C2, Metric::PtpTime),
        (Strategy::C1, Metric::CSpaceDistance),
    ] {
        let settings = quick(strategy, metric.clone());
        let t0 = std::time::Instant::now();
        let p = plan(&sc, &settings, None, |_| {}).unwrap();
        println!(
            "{}: {:.1} s, cycle {:.2} s, tour {:.4} vs c1 {:.4}, cycle cost {:.4} vs {:.4}, jerk {:.1} vs {:.1}",
            strategy.name(),
            t0.elapsed().as_secs_f64(),
            p.cost.cycle_time,
            p.cost.plan.tour,
            p.cost.c1.tour,
            p.cost.plan.cycle,
            p.cost.c1.cycle,
            p.cost.max_jerk,
            p.cost.nominal_max_jerk
        );
        for note in &p.notes {
            println!("  note: {note}");
        }
        recheck(&sc, &p);
        assert!(p.cost.plan.cycle <= p.cost.c1.cycle + 1e-12);
        if strategy == Strategy::C1C2 {
            // With Component2's entry filter its entries have effective motions: the plan beats c1.
            assert!(
                p.cost.plan.cycle < 0.95 * p.cost.c1.cycle,
                "{} vs {}",
                p.cost.plan.cycle,
                p.cost.c1.cycle
            );
        }
        assert!(p.cost.max_jerk <= p.cost.nominal_max_jerk + 1e-9);
        assert_eq!(p.tasks.len(), sc.tasks.len());
        // Two segments per task and the way home.
        assert_eq!(p.segments.len(), 2 * sc.tasks.len() + 1);
        assert_eq!(
            p.segments
                .iter()
                .filter(|s| s.kind == SegmentKind::Effective)
                .count(),
            sc.tasks.len()
        );
        // Each effective segment lasts the task's length at 0.2 m/s rounded up to whole samples.
        for seg in p
            .segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Effective)
        {
            let t = &p.tasks[seg.task.unwrap()];
            let want = (sc.tasks[t.task].length() / motion(&sc.tasks[t.task].name).speed.unwrap())
                .max(4.0 * p.trajectory.dt);
            let got = (seg.end + 1 - seg.start) as f64 * p.trajectory.dt;
            assert!(
                got >= want - 1e-9 && got < want + 2.0 * p.trajectory.dt,
                "{got} vs {want}"
            );
        }
    }
}

#[test]
fn a_broken_plan_fails_the_check() {
    let sc = cover();
    let mut settings = quick(Strategy::C1, Metric::PtpTime);
    settings.smooth_enabled = false;
    let p = plan(&sc, &settings, None, |_| {}).unwrap();
    recheck(&sc, &p);
    let mut bad = p.clone();
    // In the first supporting motion: before any effective sample (and its known window gap).
    let k = 2;
    bad.trajectory.q[k][0] += 0.05;
    let v = check_plan(&sc, &bad).unwrap_err();
    assert!(
        matches!(
            v.kind,
            ViolationKind::Velocity | ViolationKind::Acceleration | ViolationKind::Position
        ),
        "a jump is found: {v}"
    );
    let mut bad = p.clone();
    bad.tasks.pop();
    let e = verify_plan(&sc, &bad).unwrap_err();
    // The effective segment of the removed task now names no task: a structure violation first.
    assert!(
        e.contains("not visited") || e.contains("structure: segments["),
        "{e}"
    );
    // The second check's FK is the planner's tool FK (a test-proven independent path) ...
    let r = tool_robot(&sc).unwrap();
    for t in &p.tasks {
        let q = t.entry.q.unwrap();
        let planner = r.fk(&q).translation.vector;
        assert!((second_check::tip(&q, sc.cell.tool_length) - planner).norm() < 1e-9);
    }
    // ... and it fails on a corrupted plan: a spike in one joint, an effective sample's tip 5 mm off.
    let vmax = second_check::kr30l16_vmax();
    let mut bad = p.clone();
    bad.trajectory.q[2][0] += 0.05;
    let e = second_check::recheck(&sc, &bad, &vmax).unwrap_err();
    assert!(e.starts_with("sample 2: joint 1 at"), "{e}");
    let mut bad = p.clone();
    let seg = bad
        .segments
        .iter()
        .find(|s| s.kind == SegmentKind::Effective)
        .unwrap();
    let k = (seg.start + seg.end) / 2;
    // 5 mm along the flange x axis (the knife's axis) at one sample: nearly 5 mm off the contour.
    bad.trajectory.q[k][2] += 0.005 / 1.6;
    let e = second_check::recheck(&sc, &bad, &vmax).unwrap_err();
    assert!(
        e.starts_with(&format!("sample {k}: tip ")) && e.contains(" mm from "),
        "{e}"
    );
}

#[test]
fn a_stop_request_gives_an_interrupted_but_feasible_plan() {
    let sc = cover();
    let settings = quick(Strategy::C1, Metric::PtpTime);
    let stop = std::sync::atomic::AtomicBool::new(true);
    let p = plan(&sc, &settings, Some(&stop), |_| {}).unwrap();
    assert_eq!(p.status, racingline::budget::Termination::Interrupted);
    recheck(&sc, &p);
}

#[test]
fn a_too_fast_task_is_reported_with_its_name() {
    let sc = cover();
    let mut settings = quick(Strategy::C1, Metric::PtpTime);
    settings.tasks = sc
        .tasks
        .iter()
        .map(|_| TaskMotion {
            duration: Some(0.1),
            law: LawSpec::MinJerk,
            ..Default::default()
        })
        .collect();
    let e = plan(&sc, &settings, None, |_| {}).unwrap_err().to_string();
    assert!(e.contains("too short") && e.contains("task "), "{e}");
}

#[test]
fn slow_down_lengthens_only_the_task_that_needs_it() {
    let sc = cover();
    let mut settings = quick(Strategy::C1, Metric::PtpTime);
    let fast = sc.tasks.iter().position(|t| t.name == "hole-d80").unwrap();
    settings.tasks[fast].speed = Some(0.25);
    let e = plan(&sc, &settings, None, |_| {}).unwrap_err().to_string();
    assert!(e.contains("hole-d80") && e.contains("too short"), "{e}");
    settings.slow_down = 4.0;
    let p = plan(&sc, &settings, None, |_| {}).unwrap();
    recheck(&sc, &p);
    let nominal = sc.tasks[fast].length() / 0.25;
    for (i, t) in p.tasks.iter().enumerate() {
        let seg = p.segments.iter().find(|s| s.task == Some(i)).unwrap();
        let got = (seg.end + 1 - seg.start) as f64 * p.trajectory.dt;
        let want = sc.tasks[t.task].length() / settings.tasks[t.task].speed.unwrap();
        if t.task == fast {
            assert!(
                got > 1.2 * nominal && got <= 4.0 * nominal + 2.0 * p.trajectory.dt,
                "{got} vs {nominal}"
            );
        } else {
            assert!(
                got < want + 2.0 * p.trajectory.dt,
                "{}: {got} vs {want}",
                sc.tasks[t.task].name
            );
        }
    }
    assert!(
        p.notes
            .iter()
            .any(|n| n.contains("hole-d80") && n.contains("lengthened")),
        "{:?}",
        p.notes
    );
}
