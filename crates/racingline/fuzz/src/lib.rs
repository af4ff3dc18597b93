//! Shared by the fuzz targets: the properties every reader must keep on any input (`check.rs`, also
//! included by `crates/racingline/tests/io_fuzz.rs`).
mod check;
pub use check::{check_text_reader, Reader};
