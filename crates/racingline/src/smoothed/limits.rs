//! Bounds on the Smoothed RBA's sizes, checked before anything is allocated (issue 15 item 8: a
//! `vias: 1e9` or a law of 1e5 s at 500 Hz asked for gigabytes and aborted the process).
//!
//! Decision: at most [`MAX_VIAS`] via intervals (the dissertation's cases use 24 to 44; a thousand is
//! already far past the point where more vias change the jerk) and [`MAX_SAMPLES`] output samples per
//! trajectory; the time budget becomes a deadline without overflowing, however large.

use std::time::{Duration, Instant};

use super::SmoothSettings;
use crate::{Error, Result};

/// The most via intervals a Smoothed RBA run accepts.
pub const MAX_VIAS: usize = 1000;
/// The most samples one trajectory may hold (a plan as a whole too, see `plan::limits`).
pub const MAX_SAMPLES: f64 = 1.0e6;

/// Refuses via counts and output sizes beyond the bounds (`duration`: the motion law's, s).
pub fn check(settings: &SmoothSettings, duration: f64) -> Result<()> {
    if settings.vias > MAX_VIAS {
        return Err(Error::invalid(
            "vias",
            None,
            settings.vias,
            format!("at most {MAX_VIAS} via intervals"),
        ));
    }
    check_samples(settings.frequency, duration)
}

/// Refuses a trajectory of `duration` s at `frequency` Hz with more than [`MAX_SAMPLES`] samples.
pub fn check_samples(frequency: f64, duration: f64) -> Result<()> {
    let n = frequency * duration;
    if !(n.is_finite() && n <= MAX_SAMPLES) {
        return Err(Error::invalid(
            "frequency",
            None,
            frequency,
            format!(
                "{duration} s at {frequency} Hz is {n:.3e} samples; a trajectory holds at most \
                 {MAX_SAMPLES:.0e}"
            ),
        ));
    }
    Ok(())
}

/// `clock + secs` as an instant: a NaN or negative budget is `clock`, one beyond what an `Instant`
/// holds is a century from `clock`.
pub fn deadline(clock: Instant, secs: f64) -> Instant {
    let far = Duration::from_secs(100 * 365 * 24 * 3600);
    let d = if secs.is_nan() || secs <= 0.0 {
        Duration::ZERO
    } else {
        Duration::try_from_secs_f64(secs).unwrap_or(far).min(far)
    };
    clock
        .checked_add(d)
        .unwrap_or(clock + Duration::from_secs(365 * 24 * 3600))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_sizes_are_refused_and_ordinary_ones_pass() {
        let s = SmoothSettings::default();
        assert!(check(&s, 10.0).is_ok());
        let many = SmoothSettings {
            vias: 1_000_000_000,
            ..s
        };
        assert!(check(&many, 10.0)
            .unwrap_err()
            .to_string()
            .starts_with("vias: 1000000000"));
        for d in [1e5, f64::INFINITY, f64::NAN] {
            assert!(
                check(&s, d)
                    .unwrap_err()
                    .to_string()
                    .starts_with("frequency: 500"),
                "{d}"
            );
        }
    }

    #[test]
    fn deadlines_never_overflow() {
        let now = Instant::now();
        assert_eq!(deadline(now, f64::NAN), now);
        assert_eq!(deadline(now, -1.0), now);
        assert_eq!(deadline(now, 2.0), now + Duration::from_secs(2));
        for s in [1e20, 1e308, f64::INFINITY] {
            assert!(
                deadline(now, s) > now + Duration::from_secs(3600 * 24 * 365),
                "{s}"
            );
        }
    }
}
