//! The Smoothed RBA of one task of a plan in stages ([`Staged::run`]): which start path it searches from
//! (the tangent-following one or a led one, `smoothed::lead`, through how many via points), and the
//! repair of a start path that none of them makes feasible.

use std::sync::atomic::{AtomicBool, Ordering};

use super::effective::{named, MAX_VIAS};
use crate::budget::MAX_TIME_LIMIT;
use crate::motion::MotionLaw;
use crate::smoothed::{smooth_entry, SmoothResult, SmoothSettings};
use crate::task::{Cell, EntryPoint, Task};
use crate::{Error, Result};

/// Trajectory evaluations a probe (the start path only, `iterations: Some(0)`) may spend repairing a start
/// path that no via count or lead makes feasible: a work bound, so a probe decides the same on any machine
/// (the repair sweeps do not count against the iteration cap). About one pattern-search sweep over 44 vias
/// (up to 10 polls per free variable and via); the probe repairs that succeeded on the rounded cover
/// (hole-d100, 44 vias) took 290 to 313 evaluations.
pub const PROBE_REPAIR_EVALUATIONS: usize = 1000;

/// The smoothing lengths of the led start paths tried, in turn, when the tangent-following start path is
/// outside the guard or the limits at every via count (m; `smoothed::lead`): [`LEADS`]`[i]` or the
/// distance the task covers in [`LEAD_TIMES`]`[i]` at its mean speed, the longer. Measured on the example
/// jobs (2 Smoothed RBA iterations): 16 mm gives a feasible start path at 48 vias to the plastic cover's
/// rectangle (10 mm fillets at 30 mm/s; 10 and 12 mm: A6 at 109 % and 104 % of its acceleration bound) and
/// to the dashboard's instrument cluster (9° corners every 21 mm), cutout-2 and rect-vent-1; 24 mm is the
/// second try (longer smoothing: lower acceleration, more lead).
pub const LEADS: [f64; 2] = [0.016, 0.024];

/// The lead's time scale, s: 16 mm and 24 mm at the rectangle's 30 mm/s. The knife's heading accelerates
/// by up to `κ v² / h` at a curvature jump `κ` (`smoothed::lead`): at a faster task the same length turns
/// A6 faster. Measured on the plastic cover's border (60 mm fillets at 0.1 m/s, entries tilted and offset
/// at 94 % of their relaxation): 16 mm leaves A6 at 125 % of its acceleration bound at 176 vias (A6's
/// acceleration grows with the vias: the heading's turn sharpens), 53 mm (0.53 s) is feasible at 88, 176
/// and 352 vias.
pub const LEAD_TIMES: [f64; 2] = [0.53, 0.8];

/// The led start paths' lengths for a task of `length` m processed in `duration` s ([`LEADS`],
/// [`LEAD_TIMES`]).
fn leads(length: f64, duration: f64) -> [f64; 2] {
    let speed = length / duration.max(1e-9);
    std::array::from_fn(|i| LEADS[i].max(speed * LEAD_TIMES[i]))
}

/// The most via intervals of a start path, tangent-following or led: four times the settings' count, at
/// least [`MIN_DOUBLED`], at most [`MAX_VIAS`]. Every start path of the example jobs and the plan tests that
/// is feasible at all is so at two or four times 24 or 44 (the rounded cover's probes, tests/plan.rs: 62
/// tangent-following start paths through 352 vias, none feasible); beyond, the probes only cost time.
fn max_vias(vias: usize) -> usize {
    (4 * vias).clamp(MIN_DOUBLED, MAX_VIAS)
}

/// The fewest via intervals the doubling may reach (for settings with few vias).
const MIN_DOUBLED: usize = 96;

/// One task's Smoothed RBA from one entry, with the plan's settings for it.
pub(super) struct Staged<'a> {
    pub cell: &'a Cell,
    pub task: &'a Task,
    pub ep: &'a EntryPoint,
    pub law: &'a MotionLaw,
    /// The task's Smoothed RBA settings (its time share; `iterations: Some(0)` for a probe).
    pub s: &'a SmoothSettings,
    /// The plan's sample frequency, Hz.
    pub frequency: f64,
    pub stop: Option<&'a AtomicBool>,
}

impl Staged<'_> {
    fn stopped(&self) -> bool {
        self.stop.is_some_and(|f| f.load(Ordering::Relaxed))
    }

    fn smooth(
        &self,
        settings: &SmoothSettings,
        stop: Option<&AtomicBool>,
        progress: &mut impl FnMut(usize, f64),
    ) -> Result<SmoothResult> {
        let (cell, task, ep, law) = (self.cell, self.task, self.ep, self.law);
        smooth_entry(cell, task, ep, law, settings, stop, &mut *progress)
    }

    /// The Smoothed RBA in stages (the settings' budget shared). The start paths: the one following the
    /// tangent and the led ones of [`leads`], each through the settings' vias doubled (up to
    /// [`max_vias`]) while it leaves the guard between them (the knife turning at a tight bend: through
    /// fewer vias the spline overshoots the window, through more it turns faster than A6 may accelerate).
    /// A probe (`iterations: Some(0)`) takes the first feasible one; a search starts from the feasible
    /// one of least max jerk (measured on the demo job, plastic cover: the slot's start path 19.7 rad/s³
    /// instead of the first feasible one's 37.0; its search then ended at 18.5 instead of 37.0). Failing
    /// all, the search repairs the tangent-following start path at the settings' count
    /// ([`Staged::repair`]).
    pub fn run(&self, mut progress: impl FnMut(usize, f64)) -> Result<SmoothResult> {
        let s = self.s;
        let started = std::time::Instant::now();
        let left = || (s.time_limit - started.elapsed().as_secs_f64()).max(0.0);
        let probe = s.iterations == Some(0);
        let start_only = SmoothSettings {
            frequency: self.frequency,
            repair_outside: false,
            iterations: Some(0),
            ..*s
        };
        let mut best = None::<(SmoothSettings, f64)>;
        // A stop request does not end the stages: each start path is one bounded evaluation per via
        // count, and an interrupted plan still needs a feasible start path for every task left (the
        // search from it then returns at once).
        let led = leads(self.task.length(), self.law.duration()).map(|lead| SmoothSettings {
            lead,
            ..start_only
        });
        let designed = SmoothSettings {
            designed_lead: true,
            ..start_only
        };
        for base in std::iter::once(start_only).chain(led).chain([designed]) {
            let lead = base.lead;
            match self.feasible(&base, &left, &mut progress) {
                Ok((_, r)) if probe => return Ok(r),
                Ok((found, r)) => {
                    if best.is_none_or(|(_, jerk)| r.initial_max_jerk < jerk) {
                        best = Some((found, r.initial_max_jerk));
                    }
                }
                // Not a guard failure of the settings' start path: the error as it is (e.g. a duration
                // too short for the joint limits).
                Err((e, vias)) if !base.designed_lead && lead == 0.0 && vias == s.vias => {
                    return Err(named(self.task, e))
                }
                Err(_) => {}
            }
        }
        if let Some((found, _)) = best {
            let settings = SmoothSettings {
                iterations: s.iterations,
                time_limit: left(),
                ..found
            };
            return self
                .smooth(&settings, self.stop, &mut progress)
                .map_err(|e| named(self.task, e));
        }
        // A repair that a stop request or the end of the task's time share cut short (or that had no
        // time left to start with) is done again within its work bound.
        let before = self.stopped() || left() <= 0.0;
        match self.repair(left(), before, &mut progress) {
            Err(_) if !before && (self.stopped() || left() <= 0.0) => {
                self.repair(left(), true, &mut progress)
            }
            r => r,
        }
        .map_err(|e| named(self.task, e))
    }

    /// The search's repair of the tangent-following start path at the settings' count, within `left` s
    /// ([`repair_settings`]); `bounded` (a run asked to stop, or out of time) without the stop request.
    fn repair(
        &self,
        left: f64,
        bounded: bool,
        progress: &mut impl FnMut(usize, f64),
    ) -> Result<SmoothResult> {
        let settings = repair_settings(self.s, self.frequency, left, bounded);
        self.smooth(&settings, self.stop.filter(|_| !bounded), progress)
    }

    /// The start path of `base` (its lead, the start only) through the fewest of its vias doubled (up to
    /// [`max_vias`]) that is inside the guard and the limits: the settings that give it and the probe's
    /// result; else the last error and the via count it came at.
    fn feasible(
        &self,
        base: &SmoothSettings,
        left: &dyn Fn() -> f64,
        progress: &mut impl FnMut(usize, f64),
    ) -> std::result::Result<(SmoothSettings, SmoothResult), (Error, usize)> {
        let mut settings = SmoothSettings {
            time_limit: left(),
            ..*base
        };
        loop {
            match self.smooth(&settings, self.stop, progress) {
                Ok(r) => return Ok((settings, r)),
                Err(Error::BetweenVias { .. }) if 2 * settings.vias <= max_vias(base.vias) => {
                    settings.vias *= 2;
                    settings.time_limit = left();
                }
                Err(e) => return Err((e, settings.vias)),
            }
        }
    }
}

/// The settings of [`Staged::repair`]: the repair of the tangent-following start path, within `left` s.
/// A probe repairs within [`PROBE_REPAIR_EVALUATIONS`]; so does a `bounded` repair — a run asked to stop,
/// or whose task share of the time limit has run out: its tasks left still need an effective motion for
/// the best plan so far to be written — with no time limit but that work bound.
fn repair_settings(s: &SmoothSettings, frequency: f64, left: f64, bounded: bool) -> SmoothSettings {
    let capped = Some(s.max_evaluations.map_or(PROBE_REPAIR_EVALUATIONS, |m| {
        m.min(PROBE_REPAIR_EVALUATIONS)
    }));
    SmoothSettings {
        frequency,
        repair_outside: true,
        time_limit: if bounded { MAX_TIME_LIMIT } else { left },
        max_evaluations: if s.iterations == Some(0) || bounded {
            capped
        } else {
            s.max_evaluations
        },
        ..*s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repair_out_of_time_is_bounded_by_work_not_by_the_exhausted_time() {
        let s = SmoothSettings {
            time_limit: 0.0,
            ..SmoothSettings::default()
        };
        let r = repair_settings(&s, 250.0, 0.0, true);
        assert_eq!(r.time_limit, MAX_TIME_LIMIT);
        assert_eq!(r.max_evaluations, Some(PROBE_REPAIR_EVALUATIONS));
        assert!(r.repair_outside);
        assert_eq!(r.frequency, 250.0);
        // With time left and a search (not a probe): the time left, and the settings' own work cap.
        let r = repair_settings(&s, 250.0, 3.0, false);
        assert_eq!(r.time_limit, 3.0);
        assert_eq!(r.max_evaluations, s.max_evaluations);
        // A probe's own smaller cap is kept.
        let p = SmoothSettings {
            iterations: Some(0),
            max_evaluations: Some(10),
            ..s
        };
        assert_eq!(repair_settings(&p, 250.0, 3.0, false).max_evaluations, Some(10));
    }
}
