//! The quick plan fixture shared by the plan and the verifier tests: the plastic cover with rounded
//! corners and small search budgets.

use racingline::kinematics::Metric;
use racingline::plan::{PlanSettings, TaskMotion};
use racingline::strategy::Strategy;
use racingline::task::Scenario;

/// The plastic cover with 10 mm corner radii on the 140 x 80 rectangle: at a sharp corner the knife must
/// turn about the normal on the spot, which the nominal path from a Component2 entry (offset from the
/// corner, tilted) cannot do within A6's acceleration bound at any via density.
pub fn cover() -> Scenario {
    let text = include_str!("../../data/scenarios/plastic-cover.yaml");
    let text = text.replace(
        "width: 0.14, height: 0.08, corner_radius: 0.0}",
        "width: 0.14, height: 0.08, corner_radius: 0.01}",
    );
    assert!(text.contains("corner_radius: 0.01}"));
    Scenario::from_yaml(&text, "plastic-cover-rounded.yaml").unwrap()
}

/// Small budgets: 2 smoothing iterations, 44 vias, 50 Hz, 5 Nested iterations.
pub fn quick(strategy: Strategy, metric: Metric) -> PlanSettings {
    let mut s = PlanSettings::new(strategy, metric);
    s.smooth.iterations = Some(2);
    s.smooth.vias = 44;
    s.smooth.frequency = 50.0;
    s.sequence.nested.iterations = Some(5);
    s.tasks = cover().tasks.iter().map(|t| motion(&t.name)).collect();
    s
}

/// Speeds: 0.05 m/s on the holes, 0.1 m/s on the border, 0.02 m/s on the slot and the sharp-cornered rectangle (the knife turns 90° about the normal at each
/// corner: faster, the nominal path exceeds A6's acceleration bound).
pub fn motion(name: &str) -> TaskMotion {
    TaskMotion {
        speed: Some(
            if name.starts_with("rectangle") || name.starts_with("slot") {
                0.02
            } else if name == "border" {
                0.1
            } else {
                0.05
            },
        ),
        ..Default::default()
    }
}
