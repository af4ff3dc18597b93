//! The built-in scenarios with their cells' solids (issue 13, Table 7.4 with collision checking on):
//! `NAME-solids` is the built-in scenario `NAME` with the workpiece's body and the floor written into it,
//! so that the cell's IK keeps only collision-free configurations ([`super::Scenario`]'s filter) and
//! Component2 sees collision-free entries only.
//!
//! What is added, and why (the dissertation gives the workpieces' outlines, not their solids):
//! - `workpiece.body`: a box of the workpiece's outline, 20 mm thick, its top face in the task plane
//!   (`pose: {xyz: [0, 0, -0.01]}` in the workpiece frame). The plastic cover is "a moulded board
//!   0.90 m x 0.50 m" (its border contour has that outline, with 60 mm corner radii that the box does not
//!   round off); the dashboard casing "a panel 1.40 m x 0.60 m" tilted by 20°. A box is the closest
//!   simple solid the data supports; the thickness is not given and is the demo job's
//!   (benchmarks/collision-plan/demo_solids.py). The tool tip may touch the body while it processes.
//! - `floor: 0.0`: the plane z = 0 of the robot base frame (the robot stands on it).
//! - nothing else: the robot's own links (self-collision, the preset's link model), the tool body
//!   ([`super::solids::DEFAULT_TOOL_RADIUS`] on the tool length) and the margin
//!   ([`super::solids::DEFAULT_MARGIN`]) are the defaults every scenario with solids gets.

/// The suffix of a built-in scenario's name that asks for its solids.
pub const SOLIDS_SUFFIX: &str = "-solids";

/// The workpiece body of each built-in scenario, as its `workpiece.body` (workpiece frame).
pub const BUILTIN_BODIES: [(&str, &str); 2] = [
    (
        "plastic-cover",
        "{box: {size: [0.90, 0.50, 0.02]}, pose: {xyz: [0, 0, -0.01]}}",
    ),
    (
        "dashboard-casing",
        "{box: {size: [1.40, 0.60, 0.02]}, pose: {xyz: [0, 0, -0.01]}}",
    ),
];

/// The scenario text `text` of the built-in scenario `name` with its body and the floor (module docs);
/// `None` when `name` has no body here or the text has no `workpiece:` mapping to put it in.
pub fn with_solids(name: &str, text: &str) -> Option<String> {
    let body = BUILTIN_BODIES.iter().find(|(n, _)| *n == name)?.1;
    let key = "\nworkpiece:\n";
    let at = text.find(key)? + key.len();
    let sep = if text.ends_with('\n') { "" } else { "\n" };
    Some(format!(
        "{}  body: {body}\n{}{sep}floor: 0.0\n",
        &text[..at],
        &text[at..]
    ))
}

#[cfg(test)]
mod tests {
    use super::super::Scenario;

    #[test]
    fn every_builtin_has_a_solids_variant_with_its_body_and_the_floor() {
        for (name, _) in super::super::BUILTIN_SCENARIOS {
            let plain = Scenario::builtin(name).unwrap();
            let s = Scenario::builtin(&format!("{name}-solids")).unwrap();
            assert!(plain.collision.is_none() && s.collision.is_some(), "{name}");
            assert_eq!(s.tasks.len(), plain.tasks.len());
            assert_eq!(s.solids.floor, Some(0.0));
            let body = s.solids.workpiece.as_ref().unwrap();
            // The body's top face is the task plane: the first task's entry point lies on it.
            let t = &s.tasks[0];
            let (p, m) = t.frame(0.0, super::super::Dir::Ccw);
            let local = body.pose.inverse_transform_point(&nalgebra::Point3::from(p));
            assert!((local.z - 0.01).abs() < 1e-12, "{name}: {local:?}");
            assert!((m.column(0) - body.pose.rotation * nalgebra::Vector3::z()).norm() < 1e-12);
            assert_eq!(s.solids.margin, super::super::solids::DEFAULT_MARGIN);
        }
        assert_eq!(
            Scenario::builtin("nope-solids").unwrap_err().to_string(),
            "scenario: nope-solids: unknown built-in scenario; known: plastic-cover, dashboard-casing \
             (each also as NAME-solids: with the workpiece's body and the floor), or give a scenario file (.yaml)"
        );
    }
}
