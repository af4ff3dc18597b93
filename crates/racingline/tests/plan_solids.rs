//! Plans of a cell with solids (issue 13 items 4 and 5): the plastic cover with its board as a body and
//! the floor plans and verifies with the certified clearance re-check, finds the entries it finds without
//! solids, writes each segment's clearance, and the verifier catches a supporting motion edited to pass
//! through a solid.

#[path = "common/cover.rs"]
mod cover;

use cover::quick;
use racingline::io::plan_file::PlanFile;
use racingline::kinematics::chain::SerialChain;
use racingline::kinematics::{Joints, Metric};
use racingline::motion::ptp_trajectory;
use racingline::plan::{plan, Plan, SegmentKind};
use racingline::strategy::Strategy;
use racingline::task::Scenario;
use racingline::verify::{check_plan, verify, ViolationKind};

/// The rounded plastic cover of the plan tests, with `extra` appended (YAML top-level keys).
fn cover_with(extra: &str) -> Scenario {
    let text = include_str!("../data/scenarios/plastic-cover.yaml").replace(
        "width: 0.14, height: 0.08, corner_radius: 0.0}",
        "width: 0.14, height: 0.08, corner_radius: 0.01}",
    );
    let text = text.replace(
        "  rpy_deg: [0, 0, 0]\n",
        "  rpy_deg: [0, 0, 0]\n  body: {box: {size: [0.9, 0.5, 0.02]}, pose: {xyz: [0, 0, -0.01]}}\n",
    );
    assert!(text.contains("body: {box"));
    Scenario::from_yaml(&format!("{text}floor: 0.0\n{extra}"), "cover-solids.yaml").unwrap()
}

fn verified(sc: &Scenario, p: &Plan) {
    if let Err(v) = check_plan(sc, p) {
        panic!("{v}");
    }
}

fn entries(p: &Plan) -> Vec<(usize, Joints)> {
    p.tasks
        .iter()
        .map(|t| (t.task, t.entry.q.unwrap()))
        .collect()
}

#[test]
fn the_cover_with_its_board_and_the_floor_plans_verifies_and_keeps_its_entries() {
    let with = cover_with("");
    assert!(with.collision.is_some());
    let without = cover::cover();
    let settings = quick(Strategy::C1C2, Metric::PtpTime);
    let p = plan(&with, &settings, None, |_| {}).unwrap();
    let q = plan(&without, &settings, None, |_| {}).unwrap();
    verified(&with, &p);
    for n in &p.notes {
        println!("note: {n}");
    }
    assert_eq!(entries(&p), entries(&q), "the solids changed the entries");
    let file = PlanFile::from_plan(&with, &p).unwrap();
    let margin = with.collision.as_ref().unwrap().settings().margin;
    for g in &file.segments {
        let c = g
            .clearance
            .as_ref()
            .expect("a cell with solids records clearances");
        assert!(c.min >= margin, "{g:?}");
        assert!(c.certified.unwrap() >= margin && c.certified.unwrap() <= c.min + 1e-9);
        assert!(!c.pair[0].is_empty() && !c.pair[1].is_empty());
        assert!(g.kind == "supporting" || g.vias.is_empty());
    }
    let m = file.min_clearance.as_ref().unwrap();
    assert_eq!(
        file.segments[m.segment].clearance.as_ref().unwrap().min,
        m.min
    );
    assert!(file
        .segments
        .iter()
        .all(|g| g.clearance.as_ref().unwrap().min >= m.min));
    println!(
        "min clearance {:.4} m: {} / {} in segment {}",
        m.min, m.pair[0], m.pair[1], m.segment
    );
    // The file round-trips; a plan without solids writes null.
    let back = PlanFile::from_json(&file.to_json().unwrap(), "p.json").unwrap();
    assert_eq!(back, file);
    let plain = PlanFile::from_plan(&without, &q).unwrap();
    assert!(plain.min_clearance.is_none() && plain.segments.iter().all(|g| g.clearance.is_none()));
    let text = plain.to_json().unwrap();
    assert!(text.contains("\"min_clearance\":null") && text.contains("\"clearance\":null"));
}

/// `file` with supporting segment `j`'s samples replaced by two synchronised PTPs through `via`
/// (the later segments shifted): velocity and acceleration within the bounds, ends unchanged.
fn through(sc: &Scenario, file: &PlanFile, j: usize, via: &Joints) -> PlanFile {
    let robot = sc.cell.robot();
    let seg = &file.segments[j];
    let tr = &file.trajectory;
    // Sample 0 (home) belongs to segment 0 but is no part of its motion.
    let first = seg.start.max(1);
    let (a, b) = (tr.q[first - 1], tr.q[seg.end]);
    let mut part = ptp_trajectory(robot, &a, via, tr.dt).q;
    part.extend(ptp_trajectory(robot, via, &b, tr.dt).q);
    let shift = part.len() as isize - (seg.end + 1 - first) as isize;
    let mut out = file.clone();
    let q = &mut out.trajectory.q;
    q.splice(first..=seg.end, part);
    let n = q.len();
    out.trajectory.t = (0..n).map(|i| i as f64 * tr.dt).collect();
    out.trajectory.qd.clear();
    out.trajectory.qdd.clear();
    out.trajectory.jerk.clear();
    for (i, g) in out.segments.iter_mut().enumerate() {
        if i >= j {
            g.end = (g.end as isize + shift) as usize;
        }
        if i > j {
            g.start = (g.start as isize + shift) as usize;
        }
        g.t_start = g.start as f64 * tr.dt;
        g.t_end = g.end as f64 * tr.dt;
    }
    out.trajectory.segment = out
        .segments
        .iter()
        .enumerate()
        .flat_map(|(i, g)| std::iter::repeat_n(i, g.end + 1 - g.start))
        .collect();
    out.trajectory.segment[0] = 0;
    out
}

/// The cover with solids and its `c1` plan on the nominal paths (quick, no smoothing).
fn nominal_plan() -> (Scenario, Plan) {
    let sc = cover_with("");
    let mut settings = quick(Strategy::C1, Metric::PtpTime);
    settings.smooth_enabled = false;
    let p = plan(&sc, &settings, None, |_| {}).unwrap();
    (sc, p)
}

#[test]
fn a_supporting_motion_edited_through_a_solid_is_caught() {
    let (sc, p) = nominal_plan();
    let file = PlanFile::from_plan(&sc, &p).unwrap();
    // The unedited plan passes (its nominal paths keep the plane and the window).
    verify(&sc, &file).unwrap();
    // The supporting motion from home to the first task, through a configuration that pushes the arm
    // down into the board or the floor (A2 forward, A3 down from the segment's middle).
    let j = 0;
    assert_eq!(file.segments[j].kind, "supporting");
    let seg = &file.segments[j];
    let mid = file.trajectory.q[(seg.start + seg.end) / 2];
    let model = sc.collision.as_ref().unwrap();
    let via: Joints = std::array::from_fn(|i| match i {
        1 => mid[1] + 0.35,
        2 => mid[2] + 0.35,
        _ => mid[i],
    });
    let hit = model
        .check(&via, racingline::collision::Mode::Supporting)
        .expect("the via collides");
    let bad = through(&sc, &file, j, &via);
    // The same file without the clearance check: the edit keeps every other requirement up to the costs.
    let other = racingline::verify::verify_with(&sc, &bad, None).unwrap_err();
    assert_eq!(other.kind, ViolationKind::Cost, "{other}");
    let v = verify(&sc, &bad).unwrap_err();
    assert_eq!(v.kind, ViolationKind::Clearance, "{v}");
    let msg = v.to_string();
    println!("{msg} (the via: {} with {})", hit.a, hit.b);
    let g = &bad.segments[j];
    assert!(
        msg.contains(&format!("segment {j} (supporting {} -> {}", g.from, g.to)),
        "{msg}"
    );
    let t = v.time.unwrap();
    assert!(
        t >= g.t_start - bad.trajectory.dt && t <= g.t_end,
        "{t} outside the segment"
    );
    let solids = [
        "floor",
        "workpiece",
        "base",
        "link1",
        "link2",
        "link3",
        "link4",
        "link5",
        "link6",
    ];
    assert!(msg.contains(" with "), "{msg}");
    assert!(
        solids.iter().filter(|s| msg.contains(*s)).count() >= 1,
        "{msg}"
    );
    // The first point within the margin, or within the grazing tolerance of it (a conservative verdict).
    let margin = sc.collision.as_ref().unwrap().settings().margin;
    assert!(v.value < margin + 2.0 * racingline::collision::MOTION_TOLERANCE);
}

#[test]
fn the_planner_refuses_a_plan_that_touches_a_solid_of_its_cell() {
    // The plan of the cell without the post, checked as the planner checks it for the cell with a post
    // on the way of one supporting motion: refused with the post named.
    let (sc, p) = nominal_plan();
    let seg = p
        .segments
        .iter()
        .find(|s| s.kind == SegmentKind::Supporting && s.end > s.start + 10)
        .unwrap();
    let mid = p.trajectory.q[(seg.start + seg.end) / 2];
    let chain = SerialChain::from_opw(sc.cell.robot().spec());
    let flange = chain.fk(&mid).translation.vector;
    let post = format!(
        "obstacles:\n  - name: post\n    sphere: {{radius: 0.05}}\n    pose: {{xyz: [{}, {}, {}]}}\n",
        flange.x, flange.y, flange.z
    );
    let blocked = cover_with(&post);
    let v = check_plan(&blocked, &p).unwrap_err();
    assert_eq!(v.kind, ViolationKind::Clearance, "{v}");
    assert!(v.to_string().contains("post"), "{v}");
}
