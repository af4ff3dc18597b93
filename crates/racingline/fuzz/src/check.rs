//! The properties every instance reader keeps on arbitrary input, shared by the cargo-fuzz targets
//! (`fuzz_targets/`) and the seeded mutation test `crates/racingline/tests/io_fuzz.rs` (which includes
//! this file with `#[path]`), so both check exactly the same thing.
//!
//! - no panic;
//! - an error is `Error::Parse` whose line is 0 (whole file) or a line of the input, and whose message
//!   starts with the file name;
//! - an accepted instance validates, has the dimension and depot its format promises, and reads back
//!   unchanged from the JSON that `io::instance::instance_to_json` writes for it.

use racingline::io::{self, Format, Instance};
use racingline::Error;

/// The reader under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reader {
    Gentilini,
    Mennell,
    Json,
    Yaml,
}

impl Reader {
    /// The file name the input is parsed as.
    pub fn path(self) -> &'static str {
        match self {
            Reader::Gentilini => "fuzz.dat",
            Reader::Mennell => "fuzz.cetsp",
            Reader::Json => "fuzz.json",
            Reader::Yaml => "fuzz.yaml",
        }
    }
    /// The format the reader reads.
    pub fn format(self) -> Format {
        match self {
            Reader::Gentilini => Format::Gentilini,
            Reader::Mennell => Format::Mennell,
            Reader::Json => Format::Json,
            Reader::Yaml => Format::Yaml,
        }
    }
}

/// Feeds `data` (decoded as UTF-8, invalid sequences replaced) to `reader` and checks the properties;
/// panics, with the reason, when one fails.
pub fn check_text_reader(reader: Reader, data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let path = reader.path();
    match io::parse_instance(&text, path, reader.format()) {
        Ok(inst) => check_instance(reader, &inst),
        Err(Error::Parse { line, .. }) if line > text.split('\n').count() => {
            panic!(
                "{reader:?}: error line {line} past the end of a {}-line input",
                text.split('\n').count()
            )
        }
        Err(e @ Error::Parse { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with(&format!("{path}:")),
                "{reader:?}: message does not name the file: {msg}"
            );
        }
        Err(e) => panic!("{reader:?}: not a parse error: {e:?}"),
    }
}

fn check_instance(reader: Reader, inst: &Instance) {
    if let Err(e) = inst.validate() {
        panic!("{reader:?}: accepted an invalid instance: {e}");
    }
    assert_eq!(inst.format, reader.format());
    match reader {
        Reader::Gentilini => assert_eq!((inst.dim, inst.depot), (2, None)),
        // No depot comment: no depot (the scale instances, issue 16); otherwise the depot is placed last.
        Reader::Mennell => {
            assert_eq!(inst.dim, 2);
            assert!(matches!(inst.depot, None) || inst.depot == Some(inst.regions.len() - 1));
        }
        Reader::Json | Reader::Yaml => {}
    }
    let json = match io::instance::instance_to_json(inst) {
        Ok(json) => json,
        Err(e) => panic!("{reader:?}: a valid instance does not write: {e}"),
    };
    match io::parse_instance_json(&json, "fuzz-roundtrip.json") {
        Ok(back) => assert_eq!(
            back,
            Instance {
                format: Format::Json,
                ..inst.clone()
            },
            "round trip of {json}"
        ),
        Err(e) => panic!("{reader:?}: written JSON does not read back: {e}\n{json}"),
    }
}
