//! The study knobs of `racingline` ([`IlsTuning`], the field [`super::SolveSettings::tuning`]): explicit
//! overrides of the iterated local search's defaults ([`IlsSettings::for_size`]) for studies at equal work
//! (issue 16). Nothing here is read from the environment: a solve changes only when its caller says so.

use super::{IlsSettings, Overlap};
use crate::{Error, Result};
use std::str::FromStr;

/// Neighbour-list length of `racingline`'s local search (the default of [`IlsTuning::neighbours`]).
pub const ILS_NEIGHBOURS: usize = 10;

/// Overrides of `racingline`'s search settings; `None` (the [`Default`]) keeps the default that
/// [`IlsSettings::for_size`] gives for the instance. Checked by [`IlsTuning::validate`] (which `solve`
/// calls): every error names the field `tuning.KEY` and the value. Other algorithms ignore it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IlsTuning {
    /// Neighbour-list length (≥ 1; default [`ILS_NEIGHBOURS`]).
    pub neighbours: Option<usize>,
    /// Exact SOCP placement at the end: `Some(true)` at any size, `Some(false)` never; default from 100
    /// regions on, when every region is convex.
    pub exact: Option<bool>,
    /// [`IlsSettings::kick_segment`] (≥ 1 unless `ruin` is on).
    pub kick_segment: Option<usize>,
    /// [`IlsSettings::ruin`] (0 = off).
    pub ruin: Option<usize>,
    /// [`IlsSettings::max_segment`] (≥ 1).
    pub max_segment: Option<usize>,
    /// [`IlsSettings::window`] (≥ 1).
    pub window: Option<usize>,
    /// [`IlsSettings::sweeps`] (≥ 1).
    pub sweeps: Option<usize>,
    /// [`IlsSettings::settle_base`].
    pub settle_base: Option<usize>,
    /// [`IlsSettings::settle_per`].
    pub settle_per: Option<usize>,
    /// [`IlsSettings::threads`] (≥ 1): independent starts, one thread each.
    pub threads: Option<usize>,
    /// [`IlsSettings::stagnation`] (≥ 1), the rule in force (also with a time limit or a work budget).
    pub stagnation: Option<usize>,
    /// [`IlsSettings::overlap_rounds`] (≥ 1).
    pub overlap_rounds: Option<usize>,
    /// [`IlsSettings::overlap`].
    pub overlap: Option<Overlap>,
    /// [`IlsSettings::cover_tol`] relative to the instance's bounding-box diagonal (finite, ≥ 0).
    pub cover_tol: Option<f64>,
    /// [`IlsSettings::min_gain`] relative to the instance's bounding-box diagonal (finite, ≥ 0).
    pub min_gain: Option<f64>,
    /// [`IlsSettings::mu`], the placement accuracy of the search's point constrictions, relative to the
    /// instance's bounding-box diagonal (finite, > 0; the final polish is at 1e-10 either way).
    pub mu: Option<f64>,
    /// Bound the new edges of a move by the neighbour lists' region distances too, not only by
    /// bounding spheres (at most 64 regions; see `BoundingSpheres::tighten`); default up to 30 regions.
    pub tight_bounds: Option<bool>,
    /// [`IlsSettings::kick_log`].
    pub kick_log: Option<bool>,
}

fn bad(key: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::invalid(format!("tuning.{key}"), None, value, reason)
}

/// A 0|1 knob.
fn flag(key: &str, v: &str) -> Result<bool> {
    match v {
        "0" | "false" | "off" => Ok(false),
        "1" | "true" | "on" => Ok(true),
        _ => Err(bad(key, v, "must be 0 or 1")),
    }
}

impl IlsTuning {
    /// The integer knobs with their lower bounds.
    fn counts(&self) -> [(&'static str, Option<usize>, usize); 11] {
        let kick_min = usize::from(self.ruin.unwrap_or(0) == 0);
        [
            ("neighbours", self.neighbours, 1),
            ("kick_segment", self.kick_segment, kick_min),
            ("ruin", self.ruin, 0),
            ("max_segment", self.max_segment, 1),
            ("window", self.window, 1),
            ("sweeps", self.sweeps, 1),
            ("settle_base", self.settle_base, 0),
            ("settle_per", self.settle_per, 0),
            ("threads", self.threads, 1),
            ("stagnation", self.stagnation, 1),
            ("overlap_rounds", self.overlap_rounds, 1),
        ]
    }

    /// The integer knob named `key`.
    fn count_slot(&mut self, key: &str) -> Option<&mut Option<usize>> {
        Some(match key {
            "neighbours" => &mut self.neighbours,
            "kick_segment" => &mut self.kick_segment,
            "ruin" => &mut self.ruin,
            "max_segment" => &mut self.max_segment,
            "window" => &mut self.window,
            "sweeps" => &mut self.sweeps,
            "settle_base" => &mut self.settle_base,
            "settle_per" => &mut self.settle_per,
            "threads" => &mut self.threads,
            "stagnation" => &mut self.stagnation,
            "overlap_rounds" => &mut self.overlap_rounds,
            _ => return None,
        })
    }

    /// Checks every knob: counts at least their lower bound (threads at most [`MAX_THREADS`]),
    /// tolerances finite and non-negative.
    pub fn validate(&self) -> Result<()> {
        for (key, v, min) in self.counts() {
            if let Some(x) = v.filter(|&x| x < min) {
                return Err(bad(key, x, &format!("must be at least {min}")));
            }
        }
        if let Some(t) = self.threads.filter(|&t| t > MAX_THREADS) {
            return Err(bad("threads", t, &format!("must be at most {MAX_THREADS}")));
        }
        for (key, v) in [("cover_tol", self.cover_tol), ("min_gain", self.min_gain)] {
            if let Some(x) = v.filter(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(bad(
                    key,
                    x,
                    "must be a finite number >= 0 (relative to the instance's size)",
                ));
            }
        }
        if let Some(x) = self.mu.filter(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(bad(
                "mu",
                x,
                "must be a finite number > 0 (relative to the instance's size)",
            ));
        }
        Ok(())
    }

    /// The neighbour-list length.
    pub fn neighbour_count(&self) -> usize {
        self.neighbours.unwrap_or(ILS_NEIGHBOURS)
    }

    /// `s` with the overrides applied (`scale`: the bounding-box diagonal, for the relative tolerances).
    pub fn apply(&self, s: &mut IlsSettings, scale: f64) {
        let put = |field: &mut usize, v: Option<usize>| {
            if let Some(x) = v {
                *field = x;
            }
        };
        put(&mut s.kick_segment, self.kick_segment);
        put(&mut s.ruin, self.ruin);
        put(&mut s.max_segment, self.max_segment);
        put(&mut s.window, self.window);
        put(&mut s.sweeps, self.sweeps);
        put(&mut s.settle_base, self.settle_base);
        put(&mut s.settle_per, self.settle_per);
        put(&mut s.threads, self.threads);
        put(&mut s.stagnation, self.stagnation);
        put(&mut s.overlap_rounds, self.overlap_rounds);
        if let Some(o) = self.overlap {
            s.overlap = o;
        }
        if let Some(b) = self.kick_log {
            s.kick_log = b;
        }
        if let Some(x) = self.cover_tol {
            s.cover_tol = x * scale;
        }
        if let Some(x) = self.min_gain {
            s.min_gain = x * scale;
        }
        if let Some(x) = self.mu {
            s.mu = x * scale;
        }
    }
}

/// Most search threads a tuning may ask for.
pub const MAX_THREADS: usize = 64;

impl FromStr for IlsTuning {
    type Err = Error;
    /// Parses `key=value,...` (keys: the field names; `overlap` = off|on|odd, `exact` = 0|1; empty = the
    /// defaults). An unknown key or a bad value is an error naming `tuning.KEY` and the value; the result
    /// is validated.
    fn from_str(spec: &str) -> Result<Self> {
        let mut t = IlsTuning::default();
        for kv in spec.split(',').map(str::trim).filter(|x| !x.is_empty()) {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| bad(kv, "", "expected key=value"))?;
            let (k, v) = (k.trim(), v.trim());
            let int = || {
                v.parse::<usize>()
                    .map(Some)
                    .map_err(|_| bad(k, v, "must be a non-negative integer"))
            };
            let real = || {
                v.parse::<f64>()
                    .map(Some)
                    .map_err(|_| bad(k, v, "must be a number"))
            };
            match k {
                _ if t.count_slot(k).is_some() => *t.count_slot(k).expect("checked") = int()?,
                "cover_tol" => t.cover_tol = real()?,
                "min_gain" => t.min_gain = real()?,
                "mu" => t.mu = real()?,
                "exact" => t.exact = Some(flag(k, v)?),
                "tight_bounds" => t.tight_bounds = Some(flag(k, v)?),
                "kick_log" => t.kick_log = Some(flag(k, v)?),
                "overlap" => {
                    t.overlap = Some(match v {
                        "off" => Overlap::Off,
                        "on" => Overlap::On,
                        "odd" => Overlap::OddThreads,
                        _ => return Err(bad(k, v, "must be off, on or odd")),
                    })
                }
                _ => return Err(bad(k, v, "unknown knob (see racingline::tspn::IlsTuning)")),
            }
        }
        t.validate()?;
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_knob_and_applies_it() {
        let t: IlsTuning = "neighbours=16,exact=1,kick_segment=40,ruin=5,max_segment=2,window=2,sweeps=3,\
                            settle_base=4,settle_per=2,threads=1,stagnation=7,overlap_rounds=2,overlap=on,\
                            cover_tol=1e-5,min_gain=2e-5"
            .parse()
            .unwrap();
        assert_eq!(t.neighbour_count(), 16);
        assert_eq!(t.exact, Some(true));
        let mut s = IlsSettings::for_size(50, 1e-7, 10.0, 0);
        t.apply(&mut s, 10.0);
        assert_eq!(
            (s.kick_segment, s.ruin, s.max_segment, s.window, s.sweeps),
            (40, 5, 2, 2, 3)
        );
        assert_eq!(
            (s.settle_base, s.settle_per, s.threads, s.stagnation),
            (4, 2, 1, 7)
        );
        assert_eq!((s.overlap_rounds, s.overlap), (2, Overlap::On));
        assert!((s.cover_tol - 1e-4).abs() < 1e-15 && (s.min_gain - 2e-4).abs() < 1e-15);
    }

    #[test]
    fn empty_keeps_the_defaults() {
        let t: IlsTuning = "".parse().unwrap();
        assert_eq!(t, IlsTuning::default());
        let mut s = IlsSettings::for_size(50, 1e-7, 10.0, 0);
        t.apply(&mut s, 10.0);
        assert_eq!(s, IlsSettings::for_size(50, 1e-7, 10.0, 0));
        assert_eq!(t.neighbour_count(), ILS_NEIGHBOURS);
    }

    #[test]
    fn bad_knobs_are_located_errors() {
        for (spec, field, value) in [
            ("kick_segmnt=3", "tuning.kick_segmnt", "3"),
            ("threads=0", "tuning.threads", "0"),
            ("threads=1000", "tuning.threads", "1000"),
            ("neighbours=-2", "tuning.neighbours", "-2"),
            ("overlap=sometimes", "tuning.overlap", "sometimes"),
            ("min_gain=nan", "tuning.min_gain", "NaN"),
            ("cover_tol=-1", "tuning.cover_tol", "-1"),
            ("exact=2", "tuning.exact", "2"),
            ("sweeps", "tuning.sweeps", ""),
        ] {
            let e = spec.parse::<IlsTuning>().unwrap_err();
            match &e {
                Error::InvalidInput {
                    field: f, value: v, ..
                } => {
                    assert_eq!((f.as_str(), v.as_str()), (field, value), "{spec}: {e}")
                }
                _ => panic!("{spec}: {e}"),
            }
        }
    }

    #[test]
    fn solve_refuses_a_bad_tuning_and_reads_no_environment() {
        use crate::geometry::{Disk, Shape};
        let regions: Vec<Shape> = (0..8)
            .map(|i| Shape::Disk(Disk::new(10.0 * i as f64, (i % 3) as f64, 1.0)))
            .collect();
        let bad = crate::tspn::SolveSettings {
            tuning: IlsTuning {
                sweeps: Some(0),
                ..Default::default()
            },
            ..Default::default()
        };
        let e = crate::tspn::solve(&regions, &bad).unwrap_err().to_string();
        assert!(e.starts_with("tuning.sweeps: 0: must be at least 1"), "{e}");
        // The old study variable changes nothing any more.
        let plain = crate::tspn::solve(&regions, &Default::default()).unwrap();
        std::env::set_var(
            "RACINGLINE_ILS_TUNE",
            "threads=1,kick_segment=3,stagnation=1",
        );
        let again = crate::tspn::solve(&regions, &Default::default()).unwrap();
        std::env::remove_var("RACINGLINE_ILS_TUNE");
        assert_eq!((plain.order, plain.length), (again.order, again.length));
    }
}
