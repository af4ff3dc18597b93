//! Component3 scenario files (YAML): a robot, a relaxed task, the processing time, a motion law and the
//! via-point density. Built-in: `plastic-cover/rectangle`, `plastic-cover/circle`, `c-arm`
//! (`crates/racingline/data/smooth/*.yaml`, each documenting its geometry).
//!
//! ```yaml
//! name: plastic-cover/circle
//! robot: kr30l16             # preset name, or a robot model inline (as in relaxed-task scenarios)
//! duration: 12.0             # T, s
//! vias: 24                   # m via intervals (m + 1 via points)
//! frequency: 500             # Hz of the output trajectory
//! law: {type: trapezoidal, accel: 0.1, decel: 0.1, blend: 0.5}   # | {type: min_jerk}
//! task:
//!   kind: scenario           # a task of a relaxed-task scenario: scenario, task, direction (ccw | cw), k0
//!   ...                      # contour: origin, rpy_deg, curve, direction, tool_length, tolerance, window_deg, nominal_deg
//!   ...                      # arc: isocentre, axis, start, sweep_deg, distance, radial_tolerance, cone_deg
//! ```
//! Angles are degrees in files, radians inside.

use nalgebra::Vector3;
use serde::Deserialize;

use super::task::{Neighbourhood, NominalPath, SmoothTask};
use crate::geometry::{Contour, Curve, Frame, Rotation};
use crate::kinematics::Robot;
use crate::motion::MotionLaw;
use crate::{Error, Result};

/// Built-in Component3 scenarios, by name.
pub const SMOOTH_SCENARIOS: [(&str, &str); 3] = [
    (
        "plastic-cover/rectangle",
        include_str!("../../data/smooth/rectangle.yaml"),
    ),
    (
        "plastic-cover/circle",
        include_str!("../../data/smooth/circle.yaml"),
    ),
    ("c-arm", include_str!("../../data/smooth/c-arm.yaml")),
];

/// A loaded Component3 scenario.
#[derive(Debug, Clone)]
pub struct SmoothScenario {
    /// Name.
    pub name: String,
    /// The robot with its TCP at `tool0`.
    pub robot: Robot,
    /// The relaxed task.
    pub task: SmoothTask,
    /// The scenario's motion law.
    pub law: MotionLaw,
    /// Via intervals.
    pub vias: usize,
    /// Output frequency, Hz.
    pub frequency: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    robot: serde_norway::Value,
    duration: f64,
    vias: usize,
    frequency: f64,
    law: RawLaw,
    task: RawTask,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum RawLaw {
    Trapezoidal { accel: f64, decel: f64, blend: f64 },
    MinJerk,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Win {
    a: [f64; 2],
    b: [f64; 2],
    c: [f64; 2],
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum RawTask {
    /// A task of a relaxed-task scenario ([`crate::task::Scenario`]): its contour, relaxation, window and
    /// tool length.
    Scenario {
        scenario: String,
        task: String,
        direction: String,
        #[serde(default)]
        k0: f64,
    },
    Contour {
        origin: [f64; 3],
        #[serde(default)]
        rpy_deg: [f64; 3],
        curve: Curve,
        #[serde(default)]
        k0: f64,
        direction: String,
        tool_length: f64,
        tolerance: f64,
        window_deg: Win,
        nominal_deg: [f64; 3],
    },
    Arc {
        isocentre: [f64; 3],
        axis: [f64; 3],
        start: [f64; 3],
        sweep_deg: f64,
        distance: f64,
        radial_tolerance: f64,
        cone_deg: f64,
    },
}

impl SmoothScenario {
    /// A built-in scenario by name, or a file.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if let Some((_, text)) = SMOOTH_SCENARIOS.iter().find(|(n, _)| *n == name_or_path) {
            return Self::parse(text, name_or_path);
        }
        let path = std::path::Path::new(name_or_path);
        if !path.exists() {
            let names: Vec<_> = SMOOTH_SCENARIOS.iter().map(|(n, _)| *n).collect();
            return Err(Error::invalid(
                "scenario",
                None,
                name_or_path,
                format!(
                    "no such built-in scenario or file; built-in: {}",
                    names.join(", ")
                ),
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: name_or_path.into(),
            source: e,
        })?;
        Self::parse(&text, name_or_path)
    }

    /// Parses a scenario; `origin` names it in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let raw: Raw = serde_norway::from_str(text).map_err(|e| {
            let (line, msg) = crate::io::text::yaml_message(&e);
            Error::parse(origin, line, "scenario", "", msg)
        })?;
        let base = crate::task::scenario_robot(&raw.robot, origin)?;
        let robot = base.with_tool(base.spec().flange.in_tool0().inverse())?;
        let law = match raw.law {
            RawLaw::Trapezoidal {
                accel,
                decel,
                blend,
            } => MotionLaw::trapezoidal(raw.duration, accel, decel, blend)?,
            RawLaw::MinJerk => MotionLaw::min_jerk(raw.duration)?,
        };
        let mut task = raw.task.build(&raw.name, origin)?;
        // The dissertation's discretised model between the via points (`SmoothTask::case_study`).
        task.case_study = true;
        task.validate()
            .map_err(|e| Error::parse(origin, 0, "task", "", e.to_string()))?;
        Ok(SmoothScenario {
            name: raw.name,
            robot,
            task,
            law,
            vias: raw.vias,
            frequency: raw.frequency,
        })
    }
}

/// `task.direction`: `ccw` or `cw`.
fn direction(origin: &str, text: &str) -> Result<crate::task::Dir> {
    match text {
        "ccw" => Ok(crate::task::Dir::Ccw),
        "cw" => Ok(crate::task::Dir::Cw),
        other => Err(Error::parse(
            origin,
            0,
            "task.direction",
            other,
            "must be ccw or cw",
        )),
    }
}

impl RawTask {
    /// The task section as a [`SmoothTask`] named `name`; `origin` names the file in messages.
    fn build(self, name: &str, origin: &str) -> Result<SmoothTask> {
        match self {
            RawTask::Scenario {
                scenario,
                task,
                direction: dir,
                k0,
            } => {
                let s = crate::task::Scenario::load(&scenario)?;
                let Some(t) = s.tasks.iter().find(|t| t.name == task) else {
                    let names: Vec<_> = s.tasks.iter().map(|t| t.name.as_str()).collect();
                    return Err(Error::parse(
                        origin,
                        0,
                        "task.task",
                        &task,
                        format!("not a task of {scenario}; its tasks: {}", names.join(", ")),
                    ));
                };
                let mut st =
                    SmoothTask::from_task(t, s.cell.tool_length, k0, direction(origin, &dir)?)?;
                st.name = name.to_string();
                Ok(st)
            }
            RawTask::Contour {
                origin: o,
                rpy_deg,
                curve,
                k0,
                direction: dir,
                tool_length,
                tolerance,
                window_deg,
                nominal_deg,
            } => {
                let d = f64::to_radians;
                let frame = Frame::new(
                    o,
                    Rotation::rpy(d(rpy_deg[0]), d(rpy_deg[1]), d(rpy_deg[2])),
                );
                let dir = match direction(origin, &dir)? {
                    crate::task::Dir::Ccw => 1.0,
                    crate::task::Dir::Cw => -1.0,
                };
                Ok(SmoothTask {
                    name: name.to_string(),
                    path: NominalPath::Contour {
                        contour: Contour::placed(curve, frame),
                        k0,
                        dir,
                    },
                    hood: Neighbourhood {
                        radius: tolerance,
                        plane: super::deviation::PLANE_TOLERANCE,
                        window: window_deg.radians(),
                        nominal: nominal_deg.map(d),
                        cone: None,
                        length: [tool_length, tool_length],
                        nominal_length: tool_length,
                    },
                    entry: None,
                    case_study: true,
                    lead: 0.0,
                    designed_lead: None,
                })
            }
            RawTask::Arc {
                isocentre,
                axis,
                start,
                sweep_deg,
                distance,
                radial_tolerance,
                cone_deg,
            } => Ok(arc_task(
                name,
                isocentre,
                [axis, start],
                sweep_deg,
                [distance, radial_tolerance],
                cone_deg,
            )),
        }
    }
}

impl Win {
    /// The window's three angle ranges in radians.
    fn radians(&self) -> [[f64; 2]; 3] {
        let d = f64::to_radians;
        [self.a, self.b, self.c].map(|r| [d(r[0]), d(r[1])])
    }
}

/// An arc task (the C-arm): the tool's axis keeps within `cone_deg` of the radial direction, its tip at
/// `distance ± radial_tolerance` from the isocentre; `axis_start` are the rotation axis and the start
/// direction, `distance` is `[distance, radial_tolerance]`.
fn arc_task(
    name: &str,
    isocentre: [f64; 3],
    axis_start: [[f64; 3]; 2],
    sweep_deg: f64,
    distance: [f64; 2],
    cone_deg: f64,
) -> SmoothTask {
    let d = f64::to_radians;
    let half = std::f64::consts::FRAC_PI_2;
    let [distance, radial_tolerance] = distance;
    SmoothTask {
        name: name.to_string(),
        path: NominalPath::Arc {
            isocentre: isocentre.into(),
            axis: Vector3::from(axis_start[0]).normalize(),
            start: Vector3::from(axis_start[1]).normalize(),
            sweep: d(sweep_deg),
        },
        hood: Neighbourhood {
            radius: 0.0,
            plane: 0.0,
            window: [
                [half - d(cone_deg), half + d(cone_deg)],
                [-d(cone_deg), d(cone_deg)],
                [0.0, 0.0],
            ],
            nominal: [half, 0.0, 0.0],
            cone: Some(d(cone_deg)),
            length: [distance - radial_tolerance, distance + radial_tolerance],
            nominal_length: distance,
        },
        entry: None,
        case_study: true,
        lead: 0.0,
        designed_lead: None,
    }
}

/// The motion law a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawChoice {
    /// The scenario's trapezoidal law (case "A"; the unoptimised law).
    Trapezoidal,
    /// The minimum-jerk quintic over the same duration.
    MinJerk,
    /// The scenario's law optimised for the initial path (case "B").
    Optimised,
}

impl LawChoice {
    /// `trapezoidal`, `min-jerk` or `optimised`.
    pub fn parse(text: &str) -> Result<Self> {
        match text {
            "trapezoidal" => Ok(LawChoice::Trapezoidal),
            "min-jerk" | "min_jerk" => Ok(LawChoice::MinJerk),
            "optimised" | "optimized" => Ok(LawChoice::Optimised),
            _ => Err(Error::invalid(
                "law",
                None,
                text,
                "must be trapezoidal, min-jerk or optimised",
            )),
        }
    }
}

/// A scenario run: the law used, its optimisation if any, and the Smoothed RBA result.
#[derive(Debug, Clone)]
pub struct ScenarioRun {
    /// The law the Smoothed RBA used.
    pub law: MotionLaw,
    /// The max jerk of the initial path under the scenario's (unoptimised) law, rad/s³.
    pub unoptimised_initial_max_jerk: f64,
    /// The law optimisation (case "B"), if asked for.
    pub law_opt: Option<super::LawOptResult>,
    /// The Smoothed RBA's result.
    pub result: super::SmoothResult,
}

/// Runs the Smoothed RBA on a scenario with the chosen law; for [`LawChoice::Optimised`] the law is first
/// optimised for the initial path (at most a fifth of the time budget).
pub fn run_scenario(
    sc: &SmoothScenario,
    choice: LawChoice,
    settings: &super::SmoothSettings,
    stop: Option<&std::sync::atomic::AtomicBool>,
    progress: impl FnMut(usize, f64),
) -> Result<ScenarioRun> {
    use super::{nominal_start, optimise_law, smooth_until, tip_offset, Evaluator, GUARD_MARGIN};
    let base = sc.law.clone();
    super::limits::check(settings, base.duration())?;
    let mut ev = Evaluator::new(&sc.robot, tip_offset(&sc.task), &base, settings.frequency)?;
    ev.set_guard(&sc.task, GUARD_MARGIN);
    let (q_via, e0) = nominal_start(&sc.robot, &sc.task, &mut ev, settings.vias, None, None)?;
    let (law, law_opt) = match choice {
        LawChoice::Trapezoidal => (base, None),
        LawChoice::MinJerk => (MotionLaw::min_jerk(base.duration())?, None),
        LawChoice::Optimised => {
            let r = optimise_law(&mut ev, &q_via, 12, 60, 0.2 * settings.time_limit)?;
            (r.law.clone(), Some(r))
        }
    };
    let spent = law_opt.as_ref().map_or(0.0, |r| r.seconds);
    let s = super::SmoothSettings {
        time_limit: (settings.time_limit - spent).max(0.0),
        ..*settings
    };
    let result = smooth_until(&sc.robot, &sc.task, &law, None, None, &s, stop, progress)?;
    Ok(ScenarioRun {
        law,
        unoptimised_initial_max_jerk: e0.max_jerk,
        law_opt,
        result,
    })
}
