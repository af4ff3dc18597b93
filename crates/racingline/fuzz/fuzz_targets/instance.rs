//! Fuzzes racingline's own instance reader: the input goes to both the JSON and the YAML parser.
#![no_main]
use libfuzzer_sys::fuzz_target;
use racingline_fuzz::{check_text_reader, Reader};

fuzz_target!(|data: &[u8]| {
    check_text_reader(Reader::Json, data);
    check_text_reader(Reader::Yaml, data);
});
