//! The line of one part of a JSON or YAML instance document, found after the document parsed.
//!
//! Neither serde_json nor serde_norway reports where a value stood once it deserialised. Both do report
//! where an error arose: this module deserialises the document a second time with a visitor that skips
//! everything up to the target (a top-level key's value, or region `i`) and fails there; the position of
//! that failure is the target's line. Only used on the error path, so the second pass costs nothing on
//! valid input.

use serde::de::{
    DeserializeSeed, Deserializer, Error as _, IgnoredAny, MapAccess, SeqAccess, Visitor,
};
use std::fmt;

/// The part of the document whose line is wanted.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Target<'a> {
    /// The value of a top-level key.
    Key(&'a str),
    /// Element `i` of the top-level `regions` list.
    Region(usize),
}

/// Runs the probe; the returned error (if the target exists) carries the target's position.
pub(crate) fn probe<'de, D: Deserializer<'de>>(d: D, target: Target<'_>) -> Result<(), D::Error> {
    d.deserialize_map(Top(target))
}

struct Top<'a>(Target<'a>);

impl<'de> Visitor<'de> for Top<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an instance document")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            match self.0 {
                Target::Key(k) if k == key => map.next_value_seed(Stop)?,
                Target::Region(i) if key == "regions" => map.next_value_seed(Regions(i))?,
                _ => map.next_value::<IgnoredAny>().map(drop)?,
            }
        }
        Ok(())
    }
}

/// Skips `regions` up to element `.0` and stops there.
struct Regions(usize);

impl<'de> DeserializeSeed<'de> for Regions {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Regions {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a list of regions")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        for _ in 0..self.0 {
            if seq.next_element::<IgnoredAny>()?.is_none() {
                return Ok(());
            }
        }
        seq.next_element_seed(Stop)?;
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(())
    }
}

/// Fails on whatever value it is given, from inside the deserialiser, which then records the position.
struct Stop;

impl<'de> DeserializeSeed<'de> for Stop {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Stop {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("nothing (line probe)")
    }
    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(A::Error::custom("line probe"))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(A::Error::custom("line probe"))
    }
    // Scalars fall through to the default `visit_*`, which fail with an invalid-type error.
}

/// The 1-based line of `target` in a JSON document, if found.
pub(crate) fn json_line(text: &str, target: Target<'_>) -> Option<usize> {
    let mut d = serde_json::Deserializer::from_str(text);
    probe(&mut d, target)
        .err()
        .map(|e| e.line())
        .filter(|&l| l > 0)
}

/// The 1-based line of `target` in a YAML document, if found.
pub(crate) fn yaml_line(text: &str, target: Target<'_>) -> Option<usize> {
    let d = serde_norway::Deserializer::from_str(text);
    probe(d, target)
        .err()
        .and_then(|e| e.location())
        .map(|l| l.line())
        .filter(|&l| l > 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const JSON: &str = r#"{
  "name": "t",
  "dim": 2,
  "regions": [
    {"kind": "disk", "center": [0, 0], "radius": 1},
    {
      "kind": "point",
      "at": [1, 2, 0]
    },
    {"kind": "disk", "center": [0, 0], "radius": 1}
  ]
}"#;

    const YAML: &str = "name: t\ndim: 2\nregions:\n  - {kind: disk, center: [0, 0], radius: 1}\n  - kind: point\n    at: [1, 2, 0]\n  - kind: disk\n    center: [0, 0]\n    radius: 1\n";

    #[test]
    fn finds_keys_and_regions_in_json() {
        assert_eq!(json_line(JSON, Target::Key("dim")), Some(3));
        assert_eq!(json_line(JSON, Target::Region(0)), Some(5));
        // A multi-line region: its first key (the position after the opening brace and whitespace).
        assert_eq!(json_line(JSON, Target::Region(1)), Some(7));
        assert_eq!(json_line(JSON, Target::Region(2)), Some(10));
    }

    #[test]
    fn finds_keys_and_regions_in_yaml() {
        assert_eq!(yaml_line(YAML, Target::Key("dim")), Some(2));
        assert_eq!(yaml_line(YAML, Target::Region(0)), Some(4));
        assert_eq!(yaml_line(YAML, Target::Region(1)), Some(5));
        assert_eq!(yaml_line(YAML, Target::Region(2)), Some(7));
    }

    #[test]
    fn absent_targets_give_none() {
        assert_eq!(json_line(JSON, Target::Key("depot")), None);
        assert_eq!(json_line(JSON, Target::Region(3)), None);
        assert_eq!(yaml_line(YAML, Target::Region(9)), None);
        assert_eq!(yaml_line("", Target::Region(0)), None);
    }
}
