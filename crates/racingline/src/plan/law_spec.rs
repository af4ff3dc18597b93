//! A task's motion law as a job gives it, before its duration is known: the kind, its parameters as
//! fractions of the duration, and their check in the job's own field names (`law.accel`, `law.t[2]`), so
//! the job loader and the planner refuse the same laws with the same words.

use serde::{Deserialize, Serialize};

use crate::motion::MotionLaw;
use crate::{Error, Result};

/// A motion law before its duration is known.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LawSpec {
    /// Trapezoidal velocity with blended corners; `accel`, `decel` are fractions of the duration (default
    /// 0.2 each), `blend` the fraction of each ramp that is rounded (default 0.5).
    Trapezoidal {
        /// Acceleration phase, fraction of the duration.
        #[serde(default = "fifth")]
        accel: f64,
        /// Deceleration phase, fraction of the duration.
        #[serde(default = "fifth")]
        decel: f64,
        /// Rounded fraction of each ramp.
        #[serde(default = "half")]
        blend: f64,
    },
    /// The minimum-jerk quintic.
    MinJerk,
    /// A sampled law: `t` in fractions of the duration (0 … 1), `s` the path fraction (0 … 1).
    Sampled {
        /// Times, fractions of the duration.
        t: Vec<f64>,
        /// Path fractions.
        s: Vec<f64>,
    },
}

fn fifth() -> f64 {
    0.2
}

fn half() -> f64 {
    0.5
}

impl Default for LawSpec {
    /// Trapezoidal, 20 % acceleration, 20 % deceleration, half of each ramp rounded.
    fn default() -> Self {
        LawSpec::Trapezoidal {
            accel: fifth(),
            decel: fifth(),
            blend: half(),
        }
    }
}

/// Numbers as a message lists them: `[0, 0.3, 0.6, 2]`.
fn show(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(", "))
}

/// A law's fractions (`t` or `s`): start at 0, end at 1, strictly increasing.
fn check_fractions(field: &str, xs: &[f64]) -> Result<()> {
    if xs.first() != Some(&0.0) || xs.last() != Some(&1.0) {
        return Err(Error::invalid(
            field,
            None,
            show(xs),
            "must start at 0 and end at 1 (fractions)",
        ));
    }
    for i in 1..xs.len() {
        if !(xs[i] > xs[i - 1]) {
            return Err(Error::invalid(
                field,
                Some(i),
                format!("{} after {}", xs[i], xs[i - 1]),
                "must increase strictly",
            ));
        }
    }
    Ok(())
}

impl LawSpec {
    /// The law over `duration` s (validated).
    pub fn law(&self, duration: f64) -> Result<MotionLaw> {
        match self {
            LawSpec::Trapezoidal {
                accel,
                decel,
                blend,
            } => MotionLaw::trapezoidal(duration, *accel, *decel, *blend),
            LawSpec::MinJerk => MotionLaw::min_jerk(duration),
            LawSpec::Sampled { t, s } => {
                let t: Vec<f64> = t.iter().map(|x| x * duration).collect();
                MotionLaw::sampled(&t, s, true)
            }
        }
    }

    /// Checks the parameters; errors name the field as a job writes it (`law`, `law.accel`, `law.t` with
    /// the item's index).
    pub fn validate(&self) -> Result<()> {
        match self {
            LawSpec::Trapezoidal { accel, decel, .. } if accel + decel > 1.0 + 1e-12 => {
                return Err(Error::invalid(
                    "law",
                    None,
                    format!("accel {accel} + decel {decel} > 1"),
                    "the phases must fit in the duration",
                ));
            }
            LawSpec::Sampled { t, s } => {
                if t.len() != s.len() {
                    return Err(Error::invalid(
                        "law.s",
                        None,
                        format!("{} values for {} times", s.len(), t.len()),
                        "need one per time",
                    ));
                }
                check_fractions("law.t", t)?;
                check_fractions("law.s", s)?;
            }
            _ => {}
        }
        // The law over a nominal 1 s checks the rest (ranges, sample count, a monotone interpolant).
        self.law(1.0).map(|_| ()).map_err(|e| match e {
            Error::InvalidInput {
                field,
                index,
                value,
                reason,
            } if !field.starts_with("law") => Error::InvalidInput {
                field: format!("law.{field}"),
                index,
                value,
                reason,
            },
            other => other,
        })
    }

    /// The law of a job's JSON (`null`: the default), checked; the same law back with its defaults filled
    /// in, as JSON.
    pub fn normalise_json(json: Option<&str>) -> Result<String> {
        let spec: LawSpec = match json {
            None => LawSpec::default(),
            Some(text) => serde_json::from_str(text)
                .map_err(|e| Error::invalid("law", None, text, e.to_string()))?,
        };
        spec.validate()?;
        serde_json::to_string(&spec).map_err(|e| Error::invalid("law", None, "", e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(json: &str) -> String {
        LawSpec::normalise_json(Some(json)).unwrap_err().to_string()
    }

    #[test]
    fn defaults_are_filled_in() {
        let t = LawSpec::normalise_json(Some(r#"{"type": "trapezoidal", "accel": 0.3}"#)).unwrap();
        assert_eq!(
            t,
            r#"{"type":"trapezoidal","accel":0.3,"decel":0.2,"blend":0.5}"#
        );
        assert_eq!(
            LawSpec::normalise_json(None).unwrap(),
            r#"{"type":"trapezoidal","accel":0.2,"decel":0.2,"blend":0.5}"#
        );
    }

    #[test]
    fn bad_laws_name_their_field_in_the_jobs_terms() {
        assert_eq!(
            message(r#"{"type": "trapezoidal", "accel": 0.6, "decel": 0.6}"#),
            "law: accel 0.6 + decel 0.6 > 1: the phases must fit in the duration"
        );
        assert_eq!(
            message(r#"{"type": "sampled", "t": [0, 0.3, 0.2, 1], "s": [0, 0.2, 0.8, 1]}"#),
            "law.t of item 2: 0.2 after 0.3: must increase strictly"
        );
        assert_eq!(
            message(r#"{"type": "sampled", "t": [0, 0.3, 0.6, 2], "s": [0, 0.2, 0.8, 1]}"#),
            "law.t: [0, 0.3, 0.6, 2]: must start at 0 and end at 1 (fractions)"
        );
        assert_eq!(
            message(r#"{"type": "sampled", "t": [0, 0.3, 1], "s": [0, 0.2, 0.8, 1]}"#),
            "law.s: 4 values for 3 times: need one per time"
        );
        assert!(message(r#"{"type": "trapezoidal", "accel": 0}"#).starts_with("law.accel: 0: "));
        let e = message(r#"{"type": "cubic"}"#);
        assert!(
            e.starts_with(r#"law: {"type": "cubic"}: unknown variant `cubic`"#),
            "{e}"
        );
    }
}
