//! Instance readers: one module per format.
