//! Scenario-file tests: the built-ins load, every bad field names file, line, task and field, inline
//! robots and tool mounts.

use super::*;
use crate::kinematics::preset;
use crate::task::model::Relaxation;
use crate::task::window::Window;
use nalgebra::Vector3;

const HEAD: &str =
    "name: t\nrobot: kr30l16\ntool_length: 0.25\nworkpiece: {origin: [1.9, 0, 0.5]}\n\
                    defaults:\n  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}\ntasks:\n";

fn err(tasks: &str) -> String {
    Scenario::from_yaml(&format!("{HEAD}{tasks}"), "s.yaml")
        .unwrap_err()
        .to_string()
}

#[test]
fn builtins_load_with_the_issue_layout() {
    let p = Scenario::builtin("plastic-cover").unwrap();
    assert_eq!(p.tasks.len(), 6);
    assert!((p.cell.tool_length - 0.25).abs() < 1e-15);
    assert_eq!(p.tasks[0].tolerance, Relaxation::Disk { radius: 0.003 });
    assert_eq!(p.tasks[1].tolerance, Relaxation::Disk { radius: 0.002 });
    assert_eq!(p.tasks[0].window, Window::knife());
    let d = Scenario::builtin("dashboard-casing").unwrap();
    assert_eq!(d.tasks.len(), 15);
    // The panel normal leans 20 deg towards the robot.
    let (_, m) = d.tasks[3].frame(0.0, super::super::Dir::Ccw);
    assert!(
        (m[(0, 0)] + 20f64.to_radians().sin()).abs() < 1e-12
            && (m[(2, 0)] - 20f64.to_radians().cos()).abs() < 1e-12
    );
    assert_eq!(
        Scenario::builtin("nope").unwrap_err().to_string(),
        "scenario: nope: unknown built-in scenario; known: plastic-cover, dashboard-casing (each also as \
         NAME-solids: with the workpiece's body and the floor), or give a scenario file (.yaml)"
    );
}

#[test]
fn every_bad_field_names_file_line_task_and_field() {
    assert_eq!(
        err("  - name: h\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n    window_deg: {a: [150, 30], b: [-15, 15], c: [-5, 5]}\n"),
        "s.yaml:8: tasks[0] (h).window_deg.a = [150, 30]: lower bound must not exceed upper bound"
    );
    assert_eq!(
        err("  - name: ok\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n  - name: far\n    kind: contour\n    curve: {type: circle, center: [5, 0], radius: 0.05}\n"),
        "s.yaml:11: tasks[1] (far) = contour: the robot cannot reach this task anywhere inside its window and joint limits"
    );
    assert_eq!(
        err("  - name: z\n    kind: contour\n    curve: {type: polyline, vertices: [[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]]}\n"),
        "s.yaml:8: tasks[0] (z).curve.vertices[2] = [0.1, 0]: the edge from here crosses the edge from curve.vertices[0] (self-intersecting)"
    );
    assert_eq!(
        err("  - name: b\n    kind: blob\n"),
        "s.yaml:8: tasks[0] (b).kind = blob: unknown kind; use contour, segment or point"
    );
    assert_eq!(
        err("  - name: m\n    kind: contour\n"),
        "s.yaml:8: tasks[0] (m).curve = missing: a contour task needs `curve`"
    );
    assert_eq!(
        err("  - name: s\n    kind: segment\n    from: [0, 0, 0]\n"),
        "s.yaml:8: tasks[0] (s).to = missing: a segment task needs `to`"
    );
    assert_eq!(
        err("  - name: c\n    kind: contour\n    at: [0, 0, 0]\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n"),
        "s.yaml:8: tasks[0] (c).at = given: a contour task has no `at`"
    );
    assert_eq!(
        err("  - name: r\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: -0.05}\n"),
        "s.yaml:8: tasks[0] (r).curve.radius = -0.05: must be positive"
    );
    assert_eq!(
        err("  - name: t\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n    tolerance: {type: disk, radius: -1}\n"),
        "s.yaml:8: tasks[0] (t).tolerance.radius = -1: must be a finite length >= 0 in m"
    );
    let e = err("  - name: u\n    kind: contour\n    radus: 3\n");
    assert!(
        e.starts_with("s.yaml:8: tasks[0] (u) = : unknown field `radus`"),
        "{e}"
    );
    let e = err("  - name: d\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n    direction: up\n");
    assert!(
        e.starts_with("s.yaml:8: tasks[0] (d) = : unknown variant `up`"),
        "{e}"
    );
    let e = Scenario::from_yaml(
        "name: t\nrobot: kr99\ntool_length: 0.25\ntasks: []\n",
        "s.yaml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("s.yaml:0: robot = kr99: unknown preset"),
        "{e}"
    );
    let e = Scenario::from_yaml(
        "name: t\nrobot: kr30l16\ntool_length: 0.25\ntasks: []\n",
        "s.yaml",
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "s.yaml:0: tasks = []: a scenario needs at least one task"
    );
    let e = Scenario::from_yaml(
        "name: t\nrobot: kr30l16\ntool_lenght: 0.25\ntasks: []\n",
        "s.yaml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("s.yaml:3: scenario = : unknown field `tool_lenght`"),
        "{e}"
    );
}

#[test]
fn an_inline_robot_model_replaces_the_preset() {
    use crate::kinematics::AngleUnit;
    let kr30 = preset("kr30l16").unwrap();
    // The KR 30 L16 with a narrower A1 range, written inline (indented under `robot:`).
    let model = kr30
        .to_yaml(AngleUnit::Deg)
        .replace("name: \"KUKA KR 30 L16\"", "name: \"kr30-narrow\"")
        .replace("min: [-185,", "min: [-120,");
    let inline = |m: &str| {
        model_lines(m)
            .iter()
            .map(|l| format!("  {l}\n"))
            .collect::<String>()
    };
    let tasks = "tool_length: 0.25\nworkpiece: {origin: [1.9, 0, 0.5]}\ntasks:\n  - name: c\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n";
    let sc = Scenario::from_yaml(
        &format!("name: t\nrobot:\n{}{tasks}", inline(&model)),
        "s.yaml",
    )
    .unwrap();
    assert_eq!(sc.robot_name, "kr30-narrow");
    assert_eq!(sc.cell.robot().spec().min[0], (-120.0f64).to_radians());
    assert_eq!(sc.cell.robot().spec().opw, kr30.spec().opw);
    // A robot with a base transform, a bad field, and neither a name nor a mapping.
    let error_of = |m: &str| {
        Scenario::from_yaml(&format!("name: t\nrobot:\n{}{tasks}", inline(m)), "s.yaml")
            .unwrap_err()
            .to_string()
    };
    let e = error_of(&model.replace("base: {xyz: [0, 0, 0]", "base: {xyz: [0, 0, 1]"));
    assert!(
        e.starts_with(
            "s.yaml:0: robot = kr30-narrow: an inline robot must have no base or tool transform"
        ),
        "{e}"
    );
    let e = error_of(&model.replace("max_velocity: [", "max_velocity: [-1, "));
    assert!(e.starts_with("s.yaml:0: robot.max_velocity"), "{e}");
    let e = Scenario::from_yaml(&format!("name: t\nrobot: [1, 2]\n{tasks}"), "s.yaml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("robot = ")
            && e.ends_with(
                "must be a preset name or a robot model (a mapping in the robot-file format)"
            ),
        "{e}"
    );
}

#[test]
fn a_mounted_tool_reaches_its_tasks_by_the_mount() {
    // A tool on an adapter 0.05 m out of the flange and 0.02 m aside, tilted 10 deg about tool0's x axis
    // (at 30 deg the knife cannot turn round the circle within its window: the scenario says so).
    let text = "name: t\nrobot: kr30l16\ntool_length: 0.25\ntool_mount: {xyz: [0, 0.02, 0.05], rpy_deg: [10, 0, 0]}\n\
                workpiece: {origin: [1.9, 0, 0.5]}\ntasks:\n  - name: c\n    kind: contour\n\
                \x20   curve: {type: circle, center: [0, 0], radius: 0.05}\n    window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}\n";
    let sc = Scenario::from_yaml(text, "s.yaml").unwrap();
    let ep = sc.reachable_entry(0).expect("reachable");
    let q = ep.q.unwrap();
    // Independently: tool0 of the bare preset, then the adapter, then R along its z axis.
    let bare = preset("kr30l16").unwrap();
    let tool0 = bare.fk_flange(&q) * bare.spec().flange.in_tool0().inverse();
    let mount = Isometry3::from_parts(
        Vector3::new(0.0, 0.02, 0.05).into(),
        nalgebra::UnitQuaternion::from_euler_angles(10f64.to_radians(), 0.0, 0.0),
    );
    let tip = (tool0 * mount * nalgebra::Point3::new(0.0, 0.0, 0.25)).coords;
    assert!(
        (tip - ep.point(&sc.tasks[0])).norm() < 1e-9,
        "{tip:?} vs {:?}",
        ep.point(&sc.tasks[0])
    );
    assert!((tip - sc.cell.tip(&q)).norm() < 1e-12);
    // Without the adapter the same configuration puts the tip elsewhere.
    let plain = (tool0 * nalgebra::Point3::new(0.0, 0.0, 0.25)).coords;
    assert!((plain - tip).norm() > 0.05);
    let e = Scenario::from_yaml(
        &text.replace("rpy_deg: [10, 0, 0]}", "rpy_deg: [10, 0, 0], z: 1}"),
        "s.yaml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("unknown field `z`"), "{e}");
    let e = Scenario::from_yaml(
        &text.replace("xyz: [0, 0.02, 0.05]", "xyz: [.nan, 0.02, 0.05]"),
        "s.yaml",
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "s.yaml:0: tool_mount = {xyz: [NaN, 0.02, 0.05], rpy_deg: [10.0, 0.0, 0.0]}: must be finite numbers (m, degrees)"
    );
}

fn model_lines(yaml: &str) -> Vec<&str> {
    yaml.lines().filter(|l| !l.starts_with('#')).collect()
}

#[test]
fn task_lines_follow_the_block_sequence() {
    let text = "a: 1\ntasks:\n  # c\n  - name: x\n    kind: contour\n  - name: y\n    sub:\n      - 1\nz: 2\n";
    let line = |i: usize| crate::io::text::yaml_line(text, &[&format!("tasks[{i}]")]);
    assert_eq!((line(0), line(1)), (4, 6));
    assert_eq!(line(2), 2, "past the last item: the line of tasks");
}

#[test]
fn point_and_segment_directions_are_normalised_and_checked() {
    // Any non-zero direction is taken, as a unit vector; a point's default reference is the workpiece x
    // axis in the surface plane, or its y axis where the normal is within about 6 deg of x.
    let sc = Scenario::from_yaml(
        &format!(
            "{HEAD}  - name: p\n    kind: point\n    at: [0, 0, 0]\n    normal: [0, 0, 2]\n\
             \x20 - name: q\n    kind: point\n    at: [0.1, 0, 0]\n    normal: [1, 0, 0.05]\n"
        ),
        "s.yaml",
    );
    let sc = sc.unwrap(); // HEAD's workpiece frame has no rotation
    for (i, want) in [(0, Vector3::x()), (1, Vector3::y())] {
        let super::super::model::TaskKind::Point {
            normal, reference, ..
        } = &sc.tasks[i].kind
        else {
            panic!("a point task")
        };
        assert!((normal.norm() - 1.0).abs() < 1e-15);
        assert!((reference - want).norm() < 1e-12, "{i}: {reference}");
    }
    assert_eq!(
        err("  - name: s\n    kind: segment\n    from: [0, 0, 0]\n    to: [0, 0, 0.1]\n"),
        "s.yaml:8: tasks[0] (s).normal = [0, 0, 1]: must not be parallel to the segment"
    );
    assert_eq!(
        err("  - name: s\n    kind: segment\n    from: [0, 0, 0]\n    to: [0, 0, 0]\n"),
        "s.yaml:8: tasks[0] (s).to = [0, 0, 0]: must differ from `from`"
    );
    assert_eq!(
        err("  - name: p\n    kind: point\n    at: [0, 0, 0]\n    normal: [0, 0, 0]\n"),
        "s.yaml:8: tasks[0] (p).normal = [0, 0, 0]: must be a non-zero direction"
    );
    assert_eq!(
        err("  - name: p\n    kind: point\n    at: [0, 0, 0]\n    reference: [0, 0, 2]\n"),
        "s.yaml:8: tasks[0] (p).reference = [0, 0, 2]: must not be parallel to the normal"
    );
}
