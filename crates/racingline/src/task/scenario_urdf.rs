//! A scenario's robot given as a URDF description: `robot: {urdf: FILE, package_path: [DIR, ...],
//! base_link: NAME, tip_link: NAME, joint_limits: FILE}` (only `urdf` required; relative names are relative
//! to the scenario file's folder, or the working folder for scenario text). The tip link is the flange; the
//! scenario gives the tool.

use std::path::{Path, PathBuf};

use serde_norway::{Mapping, Value};

use crate::kinematics::urdf::UrdfOptions;
use crate::kinematics::Robot;
use crate::{Error, Result};

const KEYS: [&str; 5] = [
    "urdf",
    "package_path",
    "base_link",
    "tip_link",
    "joint_limits",
];

/// The robot of a `robot: {urdf: ...}` mapping in the scenario file `path`.
pub(crate) fn urdf_robot(map: &Mapping, path: &str) -> Result<Robot> {
    let dir = Path::new(path)
        .parent()
        .filter(|d| Path::new(path).is_file() && !d.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let err = |field: &str, value: String, reason: &str| {
        Error::parse(path, 0, format!("robot.{field}"), value, reason)
    };
    for k in map.keys() {
        let key = k.as_str().unwrap_or("");
        if !KEYS.contains(&key) {
            return Err(err(key, String::new(), "unknown field; a URDF robot takes urdf, package_path, base_link, tip_link, joint_limits"));
        }
    }
    let text = |key: &str| -> Result<Option<String>> {
        match map.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(err(key, format!("{v:?}"), "must be a string")),
        }
    };
    let file = |s: String| {
        let p = PathBuf::from(s);
        if p.is_absolute() {
            p
        } else {
            dir.join(p)
        }
    };
    let package_path = match map.get("package_path") {
        None => Vec::new(),
        Some(Value::Sequence(items)) => items
            .iter()
            .map(|v| {
                v.as_str().map(|s| file(s.to_string())).ok_or_else(|| {
                    err(
                        "package_path",
                        format!("{v:?}"),
                        "must be a list of folder names",
                    )
                })
            })
            .collect::<Result<_>>()?,
        Some(v) => {
            return Err(err(
                "package_path",
                format!("{v:?}"),
                "must be a list of folder names",
            ))
        }
    };
    let urdf = file(text("urdf")?.expect("the caller checked the key"));
    let options = UrdfOptions {
        package_path,
        base_link: text("base_link")?,
        tip_link: text("tip_link")?,
        joint_limits: text("joint_limits")?.map(file),
    };
    Robot::from_urdf(&urdf, &options)
}
