//! What a plan run is told: the sequencing strategy and its budget, the Smoothed RBA's settings, and per
//! task the processing speed (or time), the motion law and, for point tasks, the dwell time. Read from the
//! JSON that the Python job loader writes (`racingline.job`, docs/job-format.md: its `settings`).

use serde::Deserialize;

pub use super::law_spec::LawSpec;
use super::limits::num;
use crate::smoothed::limits::MAX_VIAS;
use crate::smoothed::SmoothSettings;
use crate::strategy::{parse_metric, SequenceSettings, Strategy};
use crate::{Error, Result};

/// How one task is processed.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TaskMotion {
    /// Task name (checked against the scenario's, in file order).
    #[serde(default)]
    pub name: Option<String>,
    /// Tool speed along the nominal path, m/s.
    #[serde(default)]
    pub speed: Option<f64>,
    /// Processing time instead of a speed, s.
    #[serde(default)]
    pub duration: Option<f64>,
    /// Standing time at a point task, s.
    #[serde(default)]
    pub dwell: f64,
    /// The motion law.
    #[serde(default)]
    pub law: LawSpec,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSequence {
    #[serde(default)]
    iterations: Option<usize>,
    #[serde(default)]
    time_limit: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSmooth {
    #[serde(default = "yes")]
    enabled: bool,
    #[serde(default)]
    vias: Option<usize>,
    #[serde(default)]
    iterations: Option<usize>,
    #[serde(default)]
    time_limit: Option<f64>,
}

fn yes() -> bool {
    true
}

impl Default for RawSmooth {
    fn default() -> Self {
        RawSmooth {
            enabled: true,
            vias: None,
            iterations: None,
            time_limit: None,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSettings {
    #[serde(default = "default_strategy")]
    strategy: String,
    #[serde(default = "default_metric")]
    metric: String,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    time_limit: Option<f64>,
    #[serde(default = "default_frequency")]
    frequency: f64,
    #[serde(default)]
    sequence: RawSequence,
    #[serde(default)]
    smooth: RawSmooth,
    #[serde(default)]
    tasks: Vec<TaskMotion>,
    #[serde(default = "one")]
    slow_down: f64,
    #[serde(default)]
    effective_weight: Option<f64>,
}

fn one() -> f64 {
    1.0
}

fn default_strategy() -> String {
    "c1-c2".into()
}
fn default_metric() -> String {
    "time".into()
}
fn default_frequency() -> f64 {
    100.0
}

/// The lowest sample rate of a plan, Hz: below it, tasks of ordinary length are stretched to whole
/// samples (`frequency: 0.01` made a 1.4 s task last 100 s) and controller headers get absurd cycles.
pub const MIN_FREQUENCY: f64 = 10.0;

/// Default speed along a contour or segment when none is given, m/s.
pub const DEFAULT_SPEED: f64 = 0.1;

/// The settings of [`super::plan`].
#[derive(Debug, Clone)]
pub struct PlanSettings {
    /// Component1 / Component2: strategy, metric, seed, Nested RBA budget.
    pub sequence: SequenceSettings,
    /// Component3: the Smoothed RBA (its `frequency` is the plan's sample rate; its `time_limit` the
    /// budget per task unless the whole run's budget leaves less).
    pub smooth: SmoothSettings,
    /// Whether effective motions are optimised (Smoothed RBA) or follow the nominal path.
    pub smooth_enabled: bool,
    /// Budget of the whole run, s (`None`: only the stages' own limits).
    pub time_limit: Option<f64>,
    /// Per task, in the scenario's file order; missing entries take the defaults.
    pub tasks: Vec<TaskMotion>,
    /// The largest factor by which a task's processing time may be lengthened (its speed lowered) when
    /// its effective motion cannot stay within the joint limits otherwise; 1 = never (the default).
    pub slow_down: f64,
    /// Component2 sees Component3: an entry costs its supporting motions plus this weight times the max
    /// jerk of the task's effective motion from it (the Smoothed RBA's start path), in the metric's unit
    /// per rad/s³ (s or rad per rad/s³); 0 = supporting motions only. Default [`DEFAULT_EFFECTIVE_WEIGHT`].
    pub effective_weight: f64,
}

/// The default of [`PlanSettings::effective_weight`]: 10⁻³ (s or rad per rad/s³). Measured on the demo job
/// (plastic cover, `c1-c2` on time, 10 Smoothed RBA iterations per task; benchmarks/strategies/README.md,
/// "Component2 sees Component3"): supporting time 4.346 → 4.295 s and max effective jerk 116.8 → 28.9
/// rad/s³ against 0 (off); the best of 0, 10⁻⁴, 3·10⁻⁴, 10⁻³, 3·10⁻³, 10⁻² in both.
pub const DEFAULT_EFFECTIVE_WEIGHT: f64 = 1e-3;

impl PlanSettings {
    /// Defaults: `c1-c2` on PTP time, 100 Hz, the Smoothed RBA with 24 via intervals and a time budget (its
    /// default per task, or the task's share of `time_limit`), no iteration cap.
    pub fn new(strategy: Strategy, metric: crate::kinematics::Metric) -> Self {
        PlanSettings {
            sequence: SequenceSettings::new(strategy, metric),
            smooth: SmoothSettings {
                vias: 24,
                frequency: 100.0,
                ..Default::default()
            },
            smooth_enabled: true,
            time_limit: None,
            tasks: Vec::new(),
            slow_down: 1.0,
            effective_weight: DEFAULT_EFFECTIVE_WEIGHT,
        }
    }

    /// Reads the JSON settings of the job loader; messages name the field (`settings.smooth.vias`).
    pub fn from_json(text: &str) -> Result<Self> {
        let raw: RawSettings = serde_json::from_str(text).map_err(|e| {
            Error::invalid(
                "settings",
                None,
                format!("line {} column {}", e.line(), e.column()),
                e.to_string(),
            )
        })?;
        let strategy: Strategy = raw.strategy.parse()?;
        let metric = parse_metric(&raw.metric)?;
        let mut s = PlanSettings::new(strategy, metric);
        s.sequence.seed = raw.seed;
        s.sequence.nested.iterations = raw.sequence.iterations.or(s.sequence.nested.iterations);
        s.sequence.nested.time_limit = raw.sequence.time_limit;
        let positive = |field: &str, v: Option<f64>| -> Result<()> {
            match v {
                Some(x) if !(x.is_finite() && x > 0.0) => Err(Error::invalid(
                    field,
                    None,
                    num(x),
                    "must be a positive number of seconds",
                )),
                _ => Ok(()),
            }
        };
        positive("settings.time_limit", raw.time_limit)?;
        positive("settings.sequence.time_limit", raw.sequence.time_limit)?;
        positive("settings.smooth.time_limit", raw.smooth.time_limit)?;
        if !(raw.frequency.is_finite() && (MIN_FREQUENCY..=10_000.0).contains(&raw.frequency)) {
            return Err(Error::invalid(
                "settings.frequency",
                None,
                num(raw.frequency),
                format!("must be in [{MIN_FREQUENCY}, 10000] Hz"),
            ));
        }
        s.time_limit = raw.time_limit;
        s.smooth.frequency = raw.frequency;
        s.smooth_enabled = raw.smooth.enabled;
        if let Some(v) = raw.smooth.vias {
            if !(3..=MAX_VIAS).contains(&v) {
                return Err(Error::invalid(
                    "settings.smooth.vias",
                    None,
                    v,
                    format!("must be 3 to {MAX_VIAS} via intervals"),
                ));
            }
            s.smooth.vias = v;
        }
        if let Some(it) = raw.smooth.iterations {
            s.smooth.iterations = Some(it);
        }
        if let Some(t) = raw.smooth.time_limit {
            s.smooth.time_limit = t;
        }
        if !(raw.slow_down.is_finite() && (1.0..=10.0).contains(&raw.slow_down)) {
            return Err(Error::invalid(
                "settings.slow_down",
                None,
                num(raw.slow_down),
                "must be a factor in [1, 10]",
            ));
        }
        s.slow_down = raw.slow_down;
        if let Some(w) = raw.effective_weight {
            if !(w.is_finite() && w >= 0.0) {
                return Err(Error::invalid(
                    "settings.effective_weight",
                    None,
                    num(w),
                    "must be a number >= 0 (metric unit per rad/s^3; 0: off)",
                ));
            }
            s.effective_weight = w;
        }
        for (i, t) in raw.tasks.iter().enumerate() {
            t.validate(i)?;
        }
        s.tasks = raw.tasks;
        Ok(s)
    }

    /// The motion of task `i` (file order).
    pub fn task(&self, i: usize) -> TaskMotion {
        self.tasks.get(i).cloned().unwrap_or_default()
    }
}

impl TaskMotion {
    fn validate(&self, i: usize) -> Result<()> {
        let f = |name: &str| format!("settings.tasks[{i}].{name}");
        for (name, v) in [("speed", self.speed), ("duration", self.duration)] {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    return Err(Error::invalid(
                        f(name),
                        None,
                        num(x),
                        "must be a positive number",
                    ));
                }
            }
        }
        if self.speed.is_some() && self.duration.is_some() {
            return Err(Error::invalid(
                f("speed"),
                None,
                "speed and duration",
                "give one of the two",
            ));
        }
        if !(self.dwell.is_finite() && self.dwell >= 0.0) {
            return Err(Error::invalid(
                f("dwell"),
                None,
                num(self.dwell),
                "must be a number of seconds >= 0",
            ));
        }
        self.law.validate().map_err(|e| match e {
            Error::InvalidInput {
                field,
                index,
                value,
                reason,
            } => Error::InvalidInput {
                field: f(&field),
                index,
                value,
                reason,
            },
            other => other,
        })?;
        Ok(())
    }

    /// The processing time of a path of `length` m at this task's speed (or its duration), s.
    pub fn duration_for(&self, length: f64) -> f64 {
        match (self.duration, self.speed) {
            (Some(d), _) => d,
            (None, Some(v)) => length / v,
            (None, None) => length / DEFAULT_SPEED,
        }
    }
}
