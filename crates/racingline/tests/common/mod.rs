//! Strategies shared by the property tests.

use proptest::prelude::*;
use racingline::geometry::{Disk, Ellipse, Shape};

/// A disk or a rotated ellipse inside [0, 100]², radii 0.5–12.
pub fn disk_or_ellipse() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.0..100.0f64, 0.0..100.0f64, 0.5..12.0f64)
            .prop_map(|(x, y, r)| Shape::Disk(Disk::new(x, y, r))),
        (
            0.0..100.0f64,
            0.0..100.0f64,
            0.5..12.0f64,
            0.5..12.0f64,
            -3.2..3.2f64
        )
            .prop_map(|(x, y, a, b, t)| Shape::Ellipse(Ellipse::rotated(x, y, a, b, t))),
    ]
}
