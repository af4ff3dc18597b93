//! What every stage of a plan shares: the scenario and settings, the stop flag and the clock, the
//! progress callback, the notes for the user and whether a stop request ended a stage early.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::{PlanProgress, PlanSettings};
use crate::task::Scenario;

/// The state of one run of [`super::plan`], handed from stage to stage.
pub(super) struct Run<'a> {
    pub scenario: &'a Scenario,
    pub settings: &'a PlanSettings,
    pub stop: Option<&'a AtomicBool>,
    pub clock: Instant,
    /// The sample period, s.
    pub dt: f64,
    /// Progress units in all (sequencing is one unit, each task one unit).
    pub total: f64,
    progress: &'a mut dyn FnMut(&PlanProgress),
    /// Decisions the user should know about.
    pub notes: Vec<String>,
    /// A stop request ended a stage early.
    pub interrupted: bool,
}

impl<'a> Run<'a> {
    pub fn new(
        scenario: &'a Scenario,
        settings: &'a PlanSettings,
        stop: Option<&'a AtomicBool>,
        progress: &'a mut dyn FnMut(&PlanProgress),
    ) -> Self {
        Run {
            scenario,
            settings,
            stop,
            clock: Instant::now(),
            dt: 1.0 / settings.smooth.frequency,
            total: 1.0 + scenario.tasks.len() as f64,
            progress,
            notes: Vec::new(),
            interrupted: false,
        }
    }

    /// Reports `done` of [`Run::total`] units in `stage`.
    pub fn report(&mut self, done: f64, stage: String) {
        let total = self.total;
        (self.progress)(&PlanProgress { done, total, stage });
    }

    /// Whether a stop was requested.
    pub fn stopped(&self) -> bool {
        self.stop.is_some_and(|f| f.load(Ordering::Relaxed))
    }
}
