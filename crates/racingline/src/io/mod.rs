//! Instance readers and writers: one module per format, one [`Instance`] type for all of them.
//!
//! - [`gentilini`]: the TSPN instances of Gentilini, Margot, Shimada (2013), `.dat` (Table 7.1 of the
//!   dissertation), and their `optima.csv`;
//! - [`mennell`]: the Close-Enough TSP instances of Mennell (2009), `.cetsp` (Table 7.3), and their
//!   `best_known.csv`;
//! - [`instance`]: racingline's own instance file, JSON or YAML, any [`Shape`] kind
//!   (`docs/instance-format.md`);
//! - [`stl`]: triangle meshes, binary or ASCII STL (collision solids, link meshes).
//!
//! [`read_instance`] picks the reader by the file extension. Every malformed input gives an
//! [`Error::Parse`] naming the file, the 1-based line (0 when the problem concerns the whole file), the
//! field and the offending text — never a panic.

pub mod gentilini;
pub mod instance;
mod json;
pub mod mennell;
pub mod plan_file;
mod probe;
pub mod sequence_file;
pub mod stl;
pub(crate) mod text;

pub use gentilini::{
    parse_gentilini, parse_gentilini_optima, read_gentilini, read_gentilini_optima,
    GentiliniOptimum,
};
pub use instance::{
    instance_to_json, parse_instance_json, parse_instance_yaml, write_instance_json,
};
pub use mennell::{
    parse_mennell, parse_mennell_best_known, read_mennell, read_mennell_best_known,
    MennellBestKnown,
};

use crate::geometry::{validate_all, Region, Shape};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// The file formats racingline reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// Gentilini et al.'s TSPN instances, `.dat`: header `ellipse`, then `x y a b` per line.
    Gentilini,
    /// Mennell's Close-Enough TSP instances, `.cetsp`: `x y z radius demand`, depot in a comment.
    Mennell,
    /// racingline's own format in JSON, `.json`.
    Json,
    /// racingline's own format in YAML, `.yaml` or `.yml`.
    Yaml,
}

/// The accepted extensions with their formats, as listed in the unknown-extension message.
const EXTENSIONS: &str =
    ".dat (Gentilini), .cetsp (Mennell), .json, .yaml, .yml (racingline instance)";

impl Format {
    /// The format of a file, by its extension (any case); `None` for an unknown one.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "dat" => Some(Format::Gentilini),
            "cetsp" => Some(Format::Mennell),
            "json" => Some(Format::Json),
            "yaml" | "yml" => Some(Format::Yaml),
            _ => None,
        }
    }
}

/// A TSPN instance: the regions a closed tour must visit.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Instance name: the `name` field of an instance file, the file stem otherwise.
    pub name: String,
    /// The regions, in file order.
    pub regions: Vec<Shape>,
    /// Index into `regions` of the depot, a region the tour must pass through exactly (Mennell's files:
    /// the last region, a point). `None` when the instance has none.
    pub depot: Option<usize>,
    /// 2 (every region in the plane z = 0) or 3.
    pub dim: usize,
    /// The format the instance was read from.
    pub format: Format,
    /// A known optimal or best-known tour length (instance length unit), where the file gives one.
    pub reference: Option<f64>,
}

impl Instance {
    /// An instance without depot or reference value; `dim` is the largest dimension of the regions (2
    /// when there are none) and `format` is [`Format::Json`], the format [`write_instance_json`] writes.
    pub fn new(name: impl Into<String>, regions: Vec<Shape>) -> Self {
        let dim = regions.iter().map(|r| r.dim()).max().unwrap_or(2).max(2);
        Instance {
            name: name.into(),
            regions,
            depot: None,
            dim,
            format: Format::Json,
            reference: None,
        }
    }

    /// Checks the instance: at least one region, `dim` 2 or 3 and no region of higher dimension, the
    /// depot an index into `regions`, the reference value finite and non-negative, every region valid
    /// ([`Region::validate`]). Errors are [`Error::InvalidInput`]; those about a region carry its index.
    pub fn validate(&self) -> Result<()> {
        if self.name.is_empty() {
            return Err(Error::invalid("name", None, "\"\"", "must not be empty"));
        }
        if self.dim != 2 && self.dim != 3 {
            return Err(Error::invalid("dim", None, self.dim, "must be 2 or 3"));
        }
        if self.regions.is_empty() {
            return Err(Error::invalid(
                "regions",
                None,
                "[]",
                "an instance needs at least one region",
            ));
        }
        validate_all(&self.regions)?;
        if let Some(i) = self.regions.iter().position(|r| r.dim() > self.dim) {
            let reason = format!(
                "a {}-D region in a {}-D instance (set dim to 3)",
                self.regions[i].dim(),
                self.dim
            );
            return Err(Error::invalid(
                "kind",
                Some(i),
                self.regions[i].kind(),
                reason,
            ));
        }
        if let Some(d) = self.depot.filter(|&d| d >= self.regions.len()) {
            let reason = format!(
                "must be the index of a region (0 to {})",
                self.regions.len() - 1
            );
            return Err(Error::invalid("depot", None, d, reason));
        }
        match self.reference {
            Some(r) if !(r.is_finite() && r >= 0.0) => Err(Error::invalid(
                "reference",
                None,
                r,
                "must be a finite, non-negative tour length",
            )),
            _ => Ok(()),
        }
    }

    /// The instance of a line-based reader: named after the file stem, validated, with validation errors
    /// of region `i` reported at line `line_of[i]`.
    fn from_parsed(
        path: &str,
        regions: Vec<Shape>,
        line_of: &[usize],
        depot: Option<usize>,
        format: Format,
    ) -> Result<Self> {
        let name = Path::new(path)
            .file_stem()
            .map_or_else(|| path.to_string(), |s| s.to_string_lossy().into_owned());
        let inst = Instance {
            name,
            regions,
            depot,
            dim: 2,
            format,
            reference: None,
        };
        inst.validate().map_err(|e| match e {
            Error::InvalidInput {
                field,
                index: Some(i),
                value,
                reason,
            } => Error::Parse {
                path: path.to_string(),
                line: line_of[i],
                field,
                value,
                reason,
            },
            Error::InvalidInput {
                field,
                index: None,
                value,
                reason,
            } => Error::Parse {
                path: path.to_string(),
                line: 0,
                field,
                value,
                reason,
            },
            other => other,
        })?;
        Ok(inst)
    }
}

/// Reads an instance, choosing the reader by the extension: `.dat` (Gentilini), `.cetsp` (Mennell),
/// `.json`, `.yaml`, `.yml` (racingline's own format). Any other extension is an [`Error::Parse`] listing
/// these.
pub fn read_instance(path: &Path) -> Result<Instance> {
    let format = Format::from_path(path).ok_or_else(|| {
        let ext = path.extension().map_or_else(
            || "(none)".to_string(),
            |e| format!(".{}", e.to_string_lossy()),
        );
        let reason = format!("unknown instance format; accepted extensions: {EXTENSIONS}");
        Error::parse(path.display().to_string(), 0, "extension", ext, reason)
    })?;
    read_with(path, |text, p| parse_instance(text, p, format))
}

/// Parses instance text of a given format; `path` names the file in messages.
pub fn parse_instance(text: &str, path: &str, format: Format) -> Result<Instance> {
    match format {
        Format::Gentilini => parse_gentilini(text, path),
        Format::Mennell => parse_mennell(text, path),
        Format::Json => parse_instance_json(text, path),
        Format::Yaml => parse_instance_yaml(text, path),
    }
}

/// Reads a file and parses its text with `parse(text, path_for_messages)`.
pub(crate) fn read_with<T>(path: &Path, parse: impl FnOnce(&str, &str) -> Result<T>) -> Result<T> {
    let (text, shown) = read_text(path)?;
    parse(&text, &shown)
}

/// The text of a file and its path as shown in messages; a file that is not UTF-8 is an
/// [`Error::Parse`] at the line of the first bad byte.
fn read_text(path: &Path) -> Result<(String, String)> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: shown.clone(),
        source,
    })?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok((text, shown)),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
            Err(Error::parse(
                shown,
                line,
                "encoding",
                format!("byte 0x{:02x}", bytes[at]),
                "not valid UTF-8",
            ))
        }
    }
}

/// Inserts a reference-table record, rejecting a second row for the same instance.
pub(crate) fn insert_unique<T>(
    map: &mut BTreeMap<String, T>,
    key: String,
    rec: T,
    path: &str,
    line: usize,
) -> Result<()> {
    if map.contains_key(&key) {
        return Err(Error::parse(path, line, "instance", &key, "listed twice"));
    }
    map.insert(key, rec);
    Ok(())
}

/// Asserts that `parse` fails on every input of `cases` with exactly the message given; lists every
/// mismatch at once.
#[cfg(test)]
pub(crate) fn assert_errors<T: std::fmt::Debug, S: AsRef<str>, W: AsRef<str>>(
    parse: impl Fn(&str) -> Result<T>,
    cases: &[(S, W)],
) {
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|(input, want)| {
            let (input, want) = (input.as_ref(), want.as_ref());
            let got = parse(input).map_err(|e| e.to_string());
            (got.as_ref().err().map(String::as_str) != Some(want))
                .then(|| format!("input {input:?}\n  want {want}\n  got  {got:?}"))
        })
        .collect();
    assert!(
        wrong.is_empty(),
        "{} of {} cases wrong:\n{}",
        wrong.len(),
        cases.len(),
        wrong.join("\n")
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disk, Ellipse, PointRegion};

    #[test]
    fn format_follows_the_extension() {
        assert_eq!(
            Format::from_path(Path::new("a/b.DAT")),
            Some(Format::Gentilini)
        );
        assert_eq!(
            Format::from_path(Path::new("b.cetsp")),
            Some(Format::Mennell)
        );
        assert_eq!(Format::from_path(Path::new("b.json")), Some(Format::Json));
        assert_eq!(Format::from_path(Path::new("b.yml")), Some(Format::Yaml));
        assert_eq!(Format::from_path(Path::new("b.yaml")), Some(Format::Yaml));
        assert_eq!(Format::from_path(Path::new("b")), None);
    }

    #[test]
    fn unknown_extension_lists_the_accepted_ones() {
        let e = read_instance(Path::new("x/inst.txt"))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "x/inst.txt:0: extension = .txt: unknown instance format; accepted extensions: .dat (Gentilini), .cetsp (Mennell), .json, .yaml, .yml (racingline instance)");
        let e = read_instance(Path::new("inst")).unwrap_err().to_string();
        assert!(
            e.starts_with("inst:0: extension = (none): unknown instance format"),
            "{e}"
        );
    }

    #[test]
    fn missing_file_and_bad_encoding() {
        let e = read_instance(Path::new("/nonexistent/q.dat")).unwrap_err();
        assert!(
            matches!(&e, Error::Io { path, .. } if path == "/nonexistent/q.dat"),
            "{e}"
        );
        let dir = std::env::temp_dir().join(format!("racingline-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("bad.dat");
        std::fs::write(&p, b"ellipse\n1 2 3 4\n1 \xff 3 4\n").unwrap();
        let e = read_instance(&p).unwrap_err().to_string();
        assert_eq!(
            e,
            format!("{}:3: encoding = byte 0xff: not valid UTF-8", p.display())
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn validate_names_the_problem() {
        let e = |inst: &Instance| inst.validate().unwrap_err().to_string();
        let mut inst = Instance::new("t", vec![Shape::Disk(Disk::new(0.0, 0.0, 1.0))]);
        assert_eq!((inst.dim, inst.validate().is_ok()), (2, true));
        inst.depot = Some(1);
        assert_eq!(e(&inst), "depot: 1: must be the index of a region (0 to 0)");
        inst.depot = None;
        inst.reference = Some(f64::NAN);
        assert_eq!(
            e(&inst),
            "reference: NaN: must be a finite, non-negative tour length"
        );
        inst.reference = None;
        inst.dim = 4;
        assert_eq!(e(&inst), "dim: 4: must be 2 or 3");
        inst.dim = 2;
        inst.regions
            .push(Shape::Point(PointRegion::new_3d(0.0, 0.0, 1.0)));
        assert_eq!(
            e(&inst),
            "kind of item 1: point: a 3-D region in a 2-D instance (set dim to 3)"
        );
        assert_eq!(Instance::new("t", inst.regions.clone()).dim, 3);
        inst.regions = vec![Shape::Ellipse(Ellipse::axis_aligned(0.0, 0.0, 1.0, -1.0))];
        assert_eq!(e(&inst), "b of item 0: -1: must not be negative");
        inst.regions.clear();
        assert_eq!(
            e(&inst),
            "regions: []: an instance needs at least one region"
        );
        assert_eq!(
            e(&Instance::new("", vec![])),
            "name: \"\": must not be empty"
        );
    }
}
