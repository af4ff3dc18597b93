//! racingline's own instance file, JSON (`.json`) or YAML (`.yaml`, `.yml`); described field by field in
//! `docs/instance-format.md`, with `benchmarks/instances/examples/mixed.yaml` as an example:
//!
//! ```yaml
//! name: mixed          # required, non-empty
//! dim: 2               # required: 2 (all regions in z = 0) or 3
//! depot: 2             # optional: index of the region the tour passes through exactly
//! reference: 12.5      # optional: known optimal or best-known tour length
//! regions:             # required, at least one; any geometry::Shape, tagged by `kind`
//!   - {kind: ellipse, center: [0, 0], a: 2, b: 1, angle: 0.5}
//!   - {kind: disk, center: [5, 0], radius: 1}
//!   - {kind: point, at: [2, 4, 0]}
//! ```
//!
//! Errors name the file and the line: serde's own line for syntax and type errors, and for a region that
//! does not deserialise or validate, the line where that region starts (found by [`super::probe`]).

use super::probe::{json_line, yaml_line, Target};
use super::{Format, Instance};
use crate::geometry::Shape;
use crate::{Error, Result};
use serde::Deserialize;
use std::io::Write;
use std::path::Path;

/// The document as it is read, before the regions are converted one by one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw<V> {
    name: String,
    dim: usize,
    #[serde(default)]
    depot: Option<usize>,
    #[serde(default)]
    reference: Option<f64>,
    regions: Vec<V>,
}

/// What differs between JSON and YAML: the parser, its untyped value and how positions are reported.
trait Syntax {
    const FORMAT: Format;
    type Value;
    /// The document, or the 1-based line and serde's message (without its position suffix).
    fn raw(text: &str) -> std::result::Result<Raw<Self::Value>, (usize, String)>;
    /// One region from its untyped value; the error is serde's message.
    fn shape(v: Self::Value) -> std::result::Result<Shape, String>;
    /// The `kind` of a region value, when it has a string one.
    fn kind(v: &Self::Value) -> Option<String>;
    /// The line of a part of the (valid) document.
    fn line(text: &str, target: Target<'_>) -> Option<usize>;
}

struct Json;
struct Yaml;

/// serde's message without the ` at line L column C` it appends, with the column kept at the end.
fn strip_position(message: String, line: usize, column: usize) -> String {
    let suffix = format!(" at line {line} column {column}");
    match message.find(&suffix) {
        Some(k) => format!(
            "{}{} (column {column})",
            &message[..k],
            &message[k + suffix.len()..]
        ),
        None => message,
    }
}

impl Syntax for Json {
    const FORMAT: Format = Format::Json;
    type Value = serde_json::Value;
    fn raw(text: &str) -> std::result::Result<Raw<Self::Value>, (usize, String)> {
        serde_json::from_str(text).map_err(|e| {
            (
                e.line(),
                strip_position(e.to_string(), e.line(), e.column()),
            )
        })
    }
    fn shape(v: Self::Value) -> std::result::Result<Shape, String> {
        serde_json::from_value(v).map_err(|e| e.to_string())
    }
    fn kind(v: &Self::Value) -> Option<String> {
        v.get("kind")?.as_str().map(str::to_string)
    }
    fn line(text: &str, target: Target<'_>) -> Option<usize> {
        json_line(text, target)
    }
}

impl Syntax for Yaml {
    const FORMAT: Format = Format::Yaml;
    type Value = serde_norway::Value;
    fn raw(text: &str) -> std::result::Result<Raw<Self::Value>, (usize, String)> {
        serde_norway::from_str(text).map_err(|e| match e.location() {
            Some(l) => (
                l.line(),
                strip_position(e.to_string(), l.line(), l.column()),
            ),
            None => (0, e.to_string()),
        })
    }
    fn shape(v: Self::Value) -> std::result::Result<Shape, String> {
        serde_norway::from_value(v).map_err(|e| e.to_string())
    }
    fn kind(v: &Self::Value) -> Option<String> {
        v.get("kind")?.as_str().map(str::to_string)
    }
    fn line(text: &str, target: Target<'_>) -> Option<usize> {
        yaml_line(text, target)
    }
}

/// The text of line `line` for a message: trimmed, shortened, in backticks.
fn excerpt(text: &str, line: usize) -> String {
    if text.trim().is_empty() {
        return "(empty file)".into();
    }
    let mut rest = text.split('\n').skip(line.wrapping_sub(1)).map(str::trim);
    match rest.next() {
        Some(t) if t.chars().count() > 40 => {
            format!("`{}...`", t.chars().take(40).collect::<String>())
        }
        Some("") if rest.any(|t| !t.is_empty()) => "(blank line)".into(),
        Some("") | None => "(end of file)".into(),
        Some(t) => format!("`{t}`"),
    }
}

fn parse_with<S: Syntax>(text: &str, path: &str) -> Result<Instance> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // libyaml can place an error at the end of input one line past the last one: report the last line.
    let last = text.split('\n').count();
    let raw = S::raw(text).map_err(|(line, msg)| {
        Error::parse(path, line.min(last), "line", excerpt(text, line), msg)
    })?;
    let line = |t: Target<'_>| S::line(text, t).unwrap_or(0).min(last);
    let mut regions = Vec::with_capacity(raw.regions.len());
    for (i, v) in raw.regions.into_iter().enumerate() {
        let kind = S::kind(&v).unwrap_or_else(|| "(no kind)".into());
        let shape = S::shape(v).map_err(|msg| {
            Error::parse(
                path,
                line(Target::Region(i)),
                format!("regions[{i}]"),
                kind,
                msg,
            )
        })?;
        regions.push(shape);
    }
    let inst = Instance {
        name: raw.name,
        regions,
        depot: raw.depot,
        dim: raw.dim,
        format: S::FORMAT,
        reference: raw.reference,
    };
    inst.validate().map_err(|e| match e {
        Error::InvalidInput {
            field,
            index: Some(i),
            value,
            reason,
        } => Error::Parse {
            path: path.to_string(),
            line: line(Target::Region(i)),
            field: format!("regions[{i}].{field}"),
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
            line: line(Target::Key(&field)),
            field,
            value,
            reason,
        },
        other => other,
    })?;
    Ok(inst)
}

/// Parses a racingline instance in JSON; `path` names the file in messages.
pub fn parse_instance_json(text: &str, path: &str) -> Result<Instance> {
    parse_with::<Json>(text, path)
}

/// Parses a racingline instance in YAML; `path` names the file in messages.
pub fn parse_instance_yaml(text: &str, path: &str) -> Result<Instance> {
    parse_with::<Yaml>(text, path)
}

/// The JSON text of an instance: the top-level fields one per line, then one region per line (so that
/// line numbers in messages point at regions). The instance is validated first.
pub fn instance_to_json(inst: &Instance) -> Result<String> {
    inst.validate()?;
    let mut s = format!(
        "{{\n  \"name\": {},\n  \"dim\": {},\n",
        one_line(&inst.name),
        inst.dim
    );
    if let Some(d) = inst.depot {
        s += &format!("  \"depot\": {d},\n");
    }
    if let Some(r) = inst.reference {
        s += &format!("  \"reference\": {},\n", one_line(&r));
    }
    s += "  \"regions\": [\n";
    for (i, r) in inst.regions.iter().enumerate() {
        let sep = if i + 1 < inst.regions.len() { "," } else { "" };
        s += &format!("    {}{sep}\n", one_line(r));
    }
    s += "  ]\n}\n";
    Ok(s)
}

/// One value as compact JSON. Validated values always serialise (strings, finite numbers, regions of
/// finite numbers); `null` stands in for the impossible failure rather than a panic.
fn one_line<T: serde::Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "null".into())
}

/// Writes an instance as JSON ([`instance_to_json`]) atomically: to a temporary file in the same
/// directory, flushed to disk, then renamed over `path`, so a reader never sees a half-written file.
pub fn write_instance_json(path: &Path, inst: &Instance) -> Result<()> {
    let text = instance_to_json(inst)?;
    let shown = path.display().to_string();
    let io = |source| Error::Io {
        path: shown.clone(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| Error::parse(&shown, 0, "path", &shown, "names no file"))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        // Make the rename itself durable; not every platform can open a directory, so best effort.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disk, Ellipse, PointRegion};

    const YAML: &str = "\
name: mixed
dim: 2
depot: 2
reference: 12.5
regions:
  - {kind: ellipse, center: [0, 0], a: 2, b: 1, angle: 0.5}
  - kind: disk
    center: [5, 0]
    radius: 1
  - {kind: point, at: [2, 4, 0]}
";

    fn regions() -> Vec<Shape> {
        vec![
            Shape::Ellipse(Ellipse::rotated(0.0, 0.0, 2.0, 1.0, 0.5)),
            Shape::Disk(Disk::new(5.0, 0.0, 1.0)),
            Shape::Point(PointRegion::new_2d(2.0, 4.0)),
        ]
    }

    #[test]
    fn crlf_line_ends_and_zero_radius() {
        let crlf = YAML.replace("radius: 1", "radius: 0").replace('\n', "\r\n");
        let inst = parse_instance_yaml(&crlf, "m.yaml").unwrap();
        assert_eq!(inst.regions[1], Shape::Disk(Disk::new(5.0, 0.0, 0.0)));
        let json = instance_to_json(&inst).unwrap().replace('\n', "\r\n");
        assert_eq!(
            parse_instance_json(&json, "m.json").unwrap().regions,
            inst.regions
        );
        let bad = crlf.replace("radius: 0", "radius: -1");
        assert_eq!(
            parse_instance_yaml(&bad, "m.yaml").unwrap_err().to_string(),
            "m.yaml:7: regions[1].radius = -1: must not be negative"
        );
    }

    #[test]
    fn yaml_and_json_read_every_field() {
        let inst = parse_instance_yaml(YAML, "m.yaml").unwrap();
        assert_eq!(
            (inst.name.as_str(), inst.dim, inst.depot, inst.reference),
            ("mixed", 2, Some(2), Some(12.5))
        );
        assert_eq!(
            (inst.format, inst.regions.clone()),
            (Format::Yaml, regions())
        );
        let json = instance_to_json(&inst).unwrap();
        let back = parse_instance_json(&json, "m.json").unwrap();
        assert_eq!(
            back,
            Instance {
                format: Format::Json,
                ..inst
            }
        );
        let min = parse_instance_json(
            r#"{"name":"p","dim":3,"regions":[{"kind":"point","at":[1,2,3],"dim":3}]}"#,
            "p",
        )
        .unwrap();
        assert_eq!(
            (min.depot, min.reference, min.regions[0].clone()),
            (None, None, Shape::Point(PointRegion::new_3d(1.0, 2.0, 3.0)))
        );
    }

    #[test]
    fn writer_puts_one_region_per_line() {
        let mut inst = Instance::new("w \"q\"", regions());
        inst.depot = Some(2);
        assert_eq!(
            instance_to_json(&inst).unwrap(),
            "{\n  \"name\": \"w \\\"q\\\"\",\n  \"dim\": 2,\n  \"depot\": 2,\n  \"regions\": [\n    \
             {\"kind\":\"ellipse\",\"center\":[0.0,0.0],\"a\":2.0,\"b\":1.0,\"angle\":0.5},\n    \
             {\"kind\":\"disk\",\"center\":[5.0,0.0],\"radius\":1.0},\n    \
             {\"kind\":\"point\",\"at\":[2.0,4.0,0.0],\"dim\":2}\n  ]\n}\n"
        );
        inst.regions.push(Shape::Disk(Disk::new(0.0, 0.0, -1.0)));
        assert_eq!(
            instance_to_json(&inst).unwrap_err().to_string(),
            "radius of item 3: -1: must not be negative"
        );
    }

    #[test]
    fn write_is_atomic_and_round_trips() {
        let dir = std::env::temp_dir().join(format!("racingline-write-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.json");
        std::fs::write(&p, "old").unwrap();
        let mut inst = Instance::new("w", regions());
        inst.reference = Some(0.1 + 0.2);
        write_instance_json(&p, &inst).unwrap();
        assert_eq!(super::super::read_instance(&p).unwrap(), inst);
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, vec![std::ffi::OsString::from("out.json")]);
        let e = write_instance_json(&dir.join("no/such/dir.json"), &inst).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn yaml(t: &str) -> Result<Instance> {
        parse_instance_yaml(t, "m.yaml")
    }
    fn json(t: &str) -> Result<Instance> {
        parse_instance_json(t, "m.json")
    }
    use super::super::assert_errors;

    /// serde's message for an unknown region kind; it lists every kind `Shape` has, which grows.
    fn unknown_kind(kind: &str) -> String {
        serde_json::from_value::<Shape>(serde_json::json!({ "kind": kind }))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn syntax_and_type_errors_carry_serdes_line_and_message() {
        let cases = [
            ("", "m.json:1: line = (empty file): EOF while parsing a value (column 0)"),
            (
                "{\"name\": \"a\",\n \"dim\": \"two\"}",
                "m.json:2: line = `\"dim\": \"two\"}`: invalid type: string \"two\", expected usize (column 13)",
            ),
            (
                "{\"name\": \"a\", \"dim\": 2}",
                "m.json:1: line = `{\"name\": \"a\", \"dim\": 2}`: missing field `regions` (column 23)",
            ),
            (
                "{\"name\": \"a\", \"dim\": 2, \"regoins\": []}",
                "m.json:1: line = `{\"name\": \"a\", \"dim\": 2, \"regoins\": []}`: unknown field `regoins`, \
                 expected one of `name`, `dim`, `depot`, `reference`, `regions` (column 33)",
            ),
        ];
        assert_errors(json, &cases);
        let cases = [
            ("", "m.yaml:1: line = (empty file): missing field `name`"),
            (
                "name: a\ndim: [2\n",
                "m.yaml:2: line = `dim: [2`: dim: invalid type: sequence, expected usize (column 6)",
            ),
            (
                "name: a\ndim: 2\nregions: [{kind: disk\n",
                "m.yaml:4: line = (end of file): did not find expected ',' or '}', while parsing a flow mapping \
                 at line 3 column 11 (column 1)",
            ),
            (
                "name: a\n\n\tdim: 2\n",
                "m.yaml:3: line = `dim: 2`: found a tab character that violates indentation, while scanning a \
                 plain scalar at line 1 column 7 (column 1)",
            ),
            (
                "name: a\ndim: -2\nregions: []\n",
                "m.yaml:2: line = `dim: -2`: dim: invalid type: integer `-2`, expected usize (column 6)",
            ),
        ];
        assert_errors(yaml, &cases);
    }

    /// Found by `tests/io_fuzz.rs`: libyaml put this error on line 7 of a 6-line input.
    #[test]
    fn an_error_at_the_end_of_input_is_on_the_last_line() {
        let cases = [("{\"name\": \"j\", \"dim\": 3, \"depot\": 1, \"reference\": 2.5, \"regions\": [\n  {\"kind\": \"ellipse\", \"center\": [0, 0],1, \"reference\": 2.5, \"regions\": [\n  {\"kind\": \"ellipse\", \"center\": [0, 0], \"a\": 1, \"b\": 2, \"ane\": 0.5},\n  {\"kind\": \"point\", \"at\": [1, 2, 3], \"dim\": 3},\n  {\"kind\": \"disk\", \"center\": [3, 0], \"radius\": 1}\n]}",
            "m.yaml:6: line = (end of file): did not find expected ',' or ']', while parsing a flow sequence at line 1 \
             column 66 (column 1)",
        )];
        assert_errors(yaml, &cases);
    }

    #[test]
    fn region_errors_point_at_the_region() {
        let cases = [
            (
                YAML.replace("kind: disk", "kind: blob"),
                format!("m.yaml:7: regions[1] = blob: {}", unknown_kind("blob")),
            ),
            (
                YAML.replace("kind: disk\n    ", ""),
                "m.yaml:7: regions[1] = (no kind): missing field `kind`".into(),
            ),
            (
                YAML.replace("radius: 1", "radius: -1"),
                "m.yaml:7: regions[1].radius = -1: must not be negative".into(),
            ),
            (
                YAML.replace("b: 1,", "b: .nan,"),
                "m.yaml:6: regions[0].b = NaN: must be a finite number".into(),
            ),
            (
                YAML.replace("radius: 1", "radius: 1\n    r: 2"),
                "m.yaml:7: regions[1] = disk: unknown field `r`, expected `center` or `radius`"
                    .into(),
            ),
            (
                YAML.replace("[2, 4, 0]}", "[2, 4, 1], dim: 3}"),
                "m.yaml:10: regions[2].kind = point: a 3-D region in a 2-D instance (set dim to 3)"
                    .into(),
            ),
        ];
        assert!(unknown_kind("blob")
            .starts_with("unknown variant `blob`, expected one of `ellipse`, `disk`, `point`"));
        assert_errors(yaml, &cases);
        let doc = "{\"name\": \"a\", \"dim\": 2, \"regions\": [\n  {\"kind\": \"disk\", \"center\": [0, 0], \"radius\": 1},\n  \
                   {\"kind\": \"ellipse\", \"center\": [0, 0], \"a\": 1}\n]}";
        let cases = [
            (
                doc.to_string(),
                "m.json:3: regions[1] = ellipse: missing field `b`",
            ),
            (
                doc.replace("\"a\": 1}", "\"a\": 1, \"b\": -0.5}"),
                "m.json:3: regions[1].b = -0.5: must not be negative",
            ),
        ];
        assert_errors(json, &cases);
    }

    /// The example of `docs/instance-format.md` reads, and its error examples are what the reader says.
    #[test]
    fn the_documented_example_and_its_errors() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../benchmarks/instances/examples/mixed.yaml");
        let inst = super::super::read_instance(&path).unwrap();
        let kinds: Vec<_> = inst
            .regions
            .iter()
            .map(|r| crate::geometry::Region::kind(r))
            .collect();
        assert_eq!(
            (inst.name.as_str(), inst.dim, inst.depot),
            ("mixed", 2, Some(4))
        );
        assert_eq!(kinds, ["ellipse", "ellipse", "disk", "disk", "point"]);
        let text = std::fs::read_to_string(&path).unwrap();
        let cases = [
            (
                text.replacen("- kind: disk", "- kind: blob", 1),
                format!("mixed.yaml:13: regions[3] = blob: {}", unknown_kind("blob")),
            ),
            (
                text.replacen("radius: 1.0", "radius: -1", 1),
                "mixed.yaml:12: regions[2].radius = -1: must not be negative".into(),
            ),
            (
                text.replacen("depot: 4", "depot: 5", 1),
                "mixed.yaml:5: depot = 5: must be the index of a region (0 to 4)".into(),
            ),
        ];
        assert_errors(|t| parse_instance_yaml(t, "mixed.yaml"), &cases);
        let doc = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/instance-format.md"),
        )
        .unwrap();
        assert!(
            doc.contains("mixed.yaml:13: regions[3] = blob")
                && doc.contains("mixed.yaml:5: depot = 5")
        );
    }

    #[test]
    fn top_level_checks_point_at_their_key() {
        let cases = [
            (
                YAML.replace("depot: 2", "depot: 3"),
                "m.yaml:3: depot = 3: must be the index of a region (0 to 2)",
            ),
            (
                YAML.replace("dim: 2", "dim: 4"),
                "m.yaml:2: dim = 4: must be 2 or 3",
            ),
            (
                YAML.replace("12.5", "-1"),
                "m.yaml:4: reference = -1: must be a finite, non-negative tour length",
            ),
            (
                YAML.replace("name: mixed", "name: ''"),
                "m.yaml:1: name = \"\": must not be empty",
            ),
            (
                "name: a\ndim: 2\nregions: []\n".into(),
                "m.yaml:3: regions = []: an instance needs at least one region",
            ),
        ];
        assert_errors(yaml, &cases);
    }
}
