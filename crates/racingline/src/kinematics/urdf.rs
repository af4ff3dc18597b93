//! URDF robots (placeholder; filled below).
use nalgebra::Isometry3;

use super::chain::SerialChain;

/// A robot read from a URDF file.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    /// The URDF chain from the base link to the tip link: its frames are the URDF link frames.
    pub chain: SerialChain,
    /// The tip link's frame in the detected model's `tool0`.
    pub tip_in_tool0: Isometry3<f64>,
}
