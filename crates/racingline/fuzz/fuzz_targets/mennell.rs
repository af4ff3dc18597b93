//! Fuzzes the Mennell `.cetsp` reader: no panic on any input; every error is `Error::Parse` with a line
//! in the file; every accepted instance is valid, has its depot last and survives a JSON round trip.
#![no_main]
use libfuzzer_sys::fuzz_target;
use racingline_fuzz::{check_text_reader, Reader};

fuzz_target!(|data: &[u8]| check_text_reader(Reader::Mennell, data));
