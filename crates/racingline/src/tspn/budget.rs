//! The stopping rule shared by the sequencing solvers: a wall-clock time limit and a stop flag (Ctrl-C).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A time budget; solvers poll [`Budget::expired`] at their loop boundaries and return their best tour.
#[derive(Debug, Clone, Copy)]
pub struct Budget<'a> {
    start: Instant,
    limit: Option<Duration>,
    stop: Option<&'a AtomicBool>,
}

impl<'a> Budget<'a> {
    /// A budget of `limit` seconds from now (`None`: unlimited), interruptible by `stop`.
    pub fn new(limit: Option<f64>, stop: Option<&'a AtomicBool>) -> Self {
        Budget {
            start: Instant::now(),
            limit: limit.map(Duration::from_secs_f64),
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
    /// Seconds since the budget started.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
    /// Whether the time is up or a stop was requested.
    #[inline]
    pub fn expired(&self) -> bool {
        if let Some(s) = self.stop {
            if s.load(Ordering::Relaxed) {
                return true;
            }
        }
        match self.limit {
            Some(l) => self.start.elapsed() >= l,
            None => false,
        }
    }
}
