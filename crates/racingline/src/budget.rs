//! How long a solver may run and how it ended: [`Budget`] (a wall-clock limit, an iteration cap and a stop
//! flag, telling a stop request from a timeout) and [`Termination`], the one vocabulary every component
//! reports (Component1's TSPN solvers, Component2's Nested RBA, Component3's Smoothed RBA and the plan),
//! with the work done in [`Work`] — the pattern of argmin's `TerminationReason` and problem counts.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The longest time limit accepted, s (a year): larger values mean "unlimited" to a user, and would
/// overflow `Duration` arithmetic.
pub const MAX_TIME_LIMIT: f64 = 365.0 * 24.0 * 3600.0;

/// Why a solver stopped. One spelling in every JSON file: [`Termination::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Termination {
    /// The solver's own convergence rule held (no improving move, steps below the accuracy).
    Converged,
    /// The iteration cap was reached.
    IterationLimit,
    /// The wall-clock time limit ran out; the result is the best found so far.
    TimeLimit,
    /// A stop was requested (Ctrl-C); the result is the best found so far.
    Interrupted,
}

impl Termination {
    /// Every variant, in declaration order.
    pub const ALL: [Termination; 4] = [
        Termination::Converged,
        Termination::IterationLimit,
        Termination::TimeLimit,
        Termination::Interrupted,
    ];

    /// `converged`, `iteration_limit`, `time_limit`, `interrupted`.
    pub fn name(self) -> &'static str {
        match self {
            Termination::Converged => "converged",
            Termination::IterationLimit => "iteration_limit",
            Termination::TimeLimit => "time_limit",
            Termination::Interrupted => "interrupted",
        }
    }

    /// The variant spelled `name` (see [`Termination::name`]).
    pub fn from_name(name: &str) -> Option<Termination> {
        Termination::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Whether the run was cut short (time limit or stop request) rather than finishing by its own rule.
    pub fn cut_short(self) -> bool {
        matches!(self, Termination::TimeLimit | Termination::Interrupted)
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Work counts reported with a [`Termination`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Work {
    /// Outer iterations of the solver.
    pub iterations: usize,
    /// Objective (cost) evaluations.
    pub evaluations: usize,
}

/// A time budget and stop flag; solvers poll [`Budget::expired`] (or [`Budget::reason`]) at their loop
/// boundaries and return their best result.
#[derive(Debug, Clone, Copy)]
pub struct Budget<'a> {
    start: Instant,
    limit: Option<Duration>,
    stop: Option<&'a AtomicBool>,
}

impl<'a> Budget<'a> {
    /// A budget of `limit` seconds from now (`None`, or anything above [`MAX_TIME_LIMIT`]: unlimited; a
    /// negative or NaN limit is expired at once), interruptible by `stop`.
    pub fn new(limit: Option<f64>, stop: Option<&'a AtomicBool>) -> Self {
        let limit = limit.and_then(|l| {
            if l.is_nan() || l <= 0.0 {
                Some(Duration::ZERO)
            } else if l > MAX_TIME_LIMIT {
                None
            } else {
                Some(Duration::from_secs_f64(l))
            }
        });
        Budget {
            start: Instant::now(),
            limit,
            stop,
        }
    }

    /// An unlimited budget.
    pub fn unlimited() -> Self {
        Budget {
            start: Instant::now(),
            limit: None,
            stop: None,
        }
    }

    /// The same stop flag with a limit of `limit` seconds from now, never beyond this budget's end.
    pub fn sub(&self, limit: f64) -> Budget<'a> {
        let mut b = Budget::new(Some(limit), self.stop);
        if let Some(left) = self.remaining() {
            let mine = b.limit.unwrap_or(left);
            b.limit = Some(mine.min(left));
        }
        b
    }

    /// Seconds since the budget started.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Time left (`None`: unlimited).
    pub fn remaining(&self) -> Option<Duration> {
        self.limit.map(|l| l.saturating_sub(self.start.elapsed()))
    }

    /// The limit in seconds (`None`: unlimited).
    pub fn limit(&self) -> Option<f64> {
        self.limit.map(|l| l.as_secs_f64())
    }

    /// Whether a stop was requested.
    #[inline]
    pub fn interrupted(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// Whether the time is up or a stop was requested.
    #[inline]
    pub fn expired(&self) -> bool {
        self.reason().is_some()
    }

    /// `Interrupted` if a stop was requested, else `TimeLimit` if the time is up, else `None`.
    #[inline]
    pub fn reason(&self) -> Option<Termination> {
        if self.interrupted() {
            return Some(Termination::Interrupted);
        }
        match self.limit {
            Some(l) if self.start.elapsed() >= l => Some(Termination::TimeLimit),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct() {
        for t in Termination::ALL {
            assert_eq!(Termination::from_name(t.name()), Some(t));
        }
        assert_eq!(Termination::from_name("time-limit"), None);
    }

    #[test]
    fn a_stop_request_is_told_from_a_timeout() {
        let stop = AtomicBool::new(false);
        let b = Budget::new(Some(3600.0), Some(&stop));
        assert_eq!(b.reason(), None);
        stop.store(true, Ordering::Relaxed);
        assert_eq!(b.reason(), Some(Termination::Interrupted));
        let t = Budget::new(Some(0.0), None);
        assert_eq!(t.reason(), Some(Termination::TimeLimit));
    }

    #[test]
    fn absurd_limits_neither_panic_nor_overflow() {
        for l in [1e20, 1e308, f64::INFINITY] {
            let b = Budget::new(Some(l), None);
            assert_eq!(b.limit(), None, "{l}");
            assert!(!b.expired());
        }
        for l in [f64::NAN, -1.0] {
            assert!(Budget::new(Some(l), None).expired(), "{l}");
        }
    }

    #[test]
    fn a_sub_budget_never_outlasts_its_parent() {
        let parent = Budget::new(Some(1.0), None);
        let child = parent.sub(100.0);
        assert!(child.limit().unwrap() <= 1.0);
        assert!(Budget::unlimited().sub(2.0).limit().unwrap() <= 2.0);
    }
}
