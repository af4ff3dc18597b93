//! MoveIt `joint_limits.yaml` for URDF robots: per joint name, `has_velocity_limits` / `max_velocity`
//! (rad/s, overrides the URDF's speed) and `has_acceleration_limits` / `max_acceleration` (rad/s²), under
//! the top-level key `joint_limits`. Joints the file leaves out, or gives no acceleration, keep the
//! assumed default ([`super::urdf::ASSUMED_ACCELERATION_RATIO`]).

use std::path::Path;

use serde_norway::Value;

use super::urdf::Limits;
use crate::{Error, Result};

/// Applies the file to `limits`; returns which joints still have an assumed acceleration.
pub(crate) fn apply(path: &Path, names: &[String; 6], limits: &mut Limits) -> Result<[bool; 6]> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: shown.clone(),
        source,
    })?;
    let err =
        |field: String, value: String, reason: &str| Error::parse(&shown, 0, field, value, reason);
    let doc: Value = serde_norway::from_str(&text).map_err(|e| {
        err(
            "joint_limits".into(),
            String::new(),
            &format!("not YAML: {e}"),
        )
    })?;
    let Some(Value::Mapping(map)) = doc.get("joint_limits") else {
        return Err(err(
            "joint_limits".into(),
            String::new(),
            "the file needs a joint_limits mapping",
        ));
    };
    let mut assumed = [true; 6];
    for (i, name) in names.iter().enumerate() {
        let Some(entry) = map.get(name.as_str()) else {
            continue;
        };
        let flag = |k: &str| entry.get(k).and_then(Value::as_bool).unwrap_or(false);
        let number = |k: &str| -> Result<f64> {
            let v = entry.get(k);
            match v.and_then(Value::as_f64) {
                Some(x) if x.is_finite() && x > 0.0 => Ok(x),
                _ => Err(err(
                    format!("joint_limits.{name}.{k}"),
                    v.map(|v| format!("{v:?}"))
                        .unwrap_or_else(|| "missing".into()),
                    "must be a positive number",
                )),
            }
        };
        if flag("has_velocity_limits") && entry.get("max_velocity").is_some() {
            limits.velocity[i] = number("max_velocity")?;
        }
        if flag("has_acceleration_limits") {
            limits.acceleration[i] = number("max_acceleration")?;
            assumed[i] = false;
        } else {
            limits.acceleration[i] = super::urdf::ASSUMED_ACCELERATION_RATIO * limits.velocity[i];
        }
    }
    Ok(assumed)
}
