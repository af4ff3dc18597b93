//! Reader of the Close-Enough TSP instances of Mennell (2009), "Heuristics for solving three routing
//! problems: close-enough traveling salesman problem, close-enough vehicle routing problem,
//! sequence-dependent team orienteering problem", PhD thesis, University of Maryland — the instances of
//! Table 7.3 of the dissertation (`benchmarks/instances/mennell/`).
//!
//! Format (`<name>.cetsp`): one line `x y z radius demand` per target; lines starting with `//` are
//! comments; blank lines are ignored. The depot is given in a comment, `//Depot is X, Y, Z` or
//! `//Depot: X, Y, Z`; a file without one has no depot (the TSPLIB-based scale instances such as
//! `usa13509.cetsp`). Line ends may be LF or CRLF.
//!
//! Conventions of the literature, followed here: the instance is 2-D (z is dropped), `demand` is ignored
//! (it belongs to the vehicle-routing variant), every target is a [`Disk`] of its radius (radius 0: a
//! point target, issue 16; a negative radius is an error), and the depot
//! is an extra radius-0 region ([`PointRegion`]) placed **last**, so n targets give n + 1 regions and
//! `depot == Some(n)`. Reference values are in `best_known.csv`, read by [`read_mennell_best_known`].

use super::text::{content_lines, number, Columns, Csv, Line};
use super::{read_with, Format, Instance};
use crate::geometry::{Disk, PointRegion, Shape};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

const NAMES: [&str; 5] = ["x", "y", "z", "radius", "demand"];
const LAYOUT: &str = "`x y z radius demand`";
const DEPOT_FORMS: &str = "`//Depot is X, Y, Z` or `//Depot: X, Y, Z`";

/// Parses the text of a Mennell `.cetsp` file; `path` names the file in messages and gives the instance
/// name (its stem).
pub fn parse_mennell(text: &str, path: &str) -> Result<Instance> {
    let mut regions = Vec::new();
    let mut line_of = Vec::new();
    let mut depot: Option<([f64; 2], usize)> = None;
    for line in content_lines(text) {
        if let Some(comment) = line.text.strip_prefix("//") {
            if let Some(at) = depot_comment(path, line, comment)? {
                if let Some((_, first)) = depot {
                    let reason = format!("second depot comment (the first is on line {first})");
                    return Err(Error::parse(path, line.no, "depot", comment.trim(), reason));
                }
                depot = Some((at, line.no));
            }
            continue;
        }
        let c = Columns::read(path, line, &NAMES, LAYOUT)?;
        let radius = c.non_negative(path, 3)?;
        regions.push(Shape::Disk(Disk::new(c.values[0], c.values[1], radius)));
        line_of.push(line.no);
    }
    if regions.is_empty() {
        return Err(Error::parse(
            path,
            0,
            "targets",
            0,
            format!("no target lines {LAYOUT}"),
        ));
    }
    let Some(([x, y], depot_line)) = depot else {
        return Instance::from_parsed(path, regions, &line_of, None, Format::Mennell);
    };
    let n = regions.len();
    regions.push(Shape::Point(PointRegion::new_2d(x, y)));
    line_of.push(depot_line);
    Instance::from_parsed(path, regions, &line_of, Some(n), Format::Mennell)
}

/// The depot (x, y) of a comment that names one, `None` for any other comment. A comment counts as a
/// depot comment when its first word is `Depot` (any case); it must then have one of the two forms.
fn depot_comment(path: &str, line: Line<'_>, comment: &str) -> Result<Option<[f64; 2]>> {
    let body = comment.trim();
    let word_end = body
        .find(|c: char| !c.is_ascii_alphabetic())
        .unwrap_or(body.len());
    if !body[..word_end].eq_ignore_ascii_case("depot") {
        return Ok(None);
    }
    let rest = body[word_end..].trim_start();
    let coords = if let Some(c) = rest.strip_prefix(':') {
        c
    } else if let Some(c) = rest
        .strip_prefix("is")
        .filter(|c| c.starts_with(char::is_whitespace))
    {
        c
    } else {
        return Err(Error::parse(
            path,
            line.no,
            "depot",
            body,
            format!("expected {DEPOT_FORMS}"),
        ));
    };
    let parts: Vec<&str> = coords.split(',').map(str::trim).collect();
    let [x, y, z] = parts[..] else {
        let reason = format!("expected 3 comma-separated coordinates: {DEPOT_FORMS}");
        return Err(Error::parse(path, line.no, "depot", body, reason));
    };
    let x = number(path, line.no, "depot.x", x)?;
    let y = number(path, line.no, "depot.y", y)?;
    number(path, line.no, "depot.z", z)?;
    Ok(Some([x, y]))
}

/// Reads a Mennell `.cetsp` file.
pub fn read_mennell(path: &Path) -> Result<Instance> {
    read_with(path, parse_mennell)
}

/// Reference values of one Mennell instance, a row of `best_known.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct MennellBestKnown {
    /// Instance name (the file stem, e.g. `bubbles1`).
    pub instance: String,
    /// Number of targets, without the depot.
    pub n_targets: usize,
    /// The common radius of the targets (the column reads `r = 10.0`).
    pub radius: f64,
    /// The value the dissertation compared against (Mennell's best, 2009).
    pub thesis_reference_value: f64,
    /// The shortest published tour re-checked feasible (2-D, with the depot).
    pub best_known_value: f64,
    /// Where `best_known_value` comes from (`Carrabs2020`, `LeiHao2024`, `Duong2026`).
    pub best_known_source: String,
    /// The best published lower bound, if any.
    pub best_lower_bound: Option<f64>,
    /// Proofs of optimality (e.g. `GutowChoset2024 Optimal`), if any.
    pub optimality_note: Option<String>,
}

const BEST_KNOWN_COLUMNS: [&str; 8] = [
    "instance",
    "n_targets",
    "radius",
    "thesis_reference_value",
    "best_known_value",
    "best_known_source",
    "best_lower_bound",
    "optimality_note",
];

/// Parses the text of `best_known.csv`, keyed by instance name.
pub fn parse_mennell_best_known(
    text: &str,
    path: &str,
) -> Result<BTreeMap<String, MennellBestKnown>> {
    let csv = Csv::parse(text, path, &BEST_KNOWN_COLUMNS)?;
    let mut out = BTreeMap::new();
    for row in csv.rows() {
        let r = row.text("radius");
        let radius = number(
            path,
            row.line,
            "radius",
            r.strip_prefix("r =").unwrap_or(r).trim(),
        )?;
        let note = row.text("optimality_note");
        let rec = MennellBestKnown {
            instance: row.string("instance")?,
            n_targets: row.usize("n_targets")?,
            radius,
            thesis_reference_value: row.f64("thesis_reference_value")?,
            best_known_value: row.f64("best_known_value")?,
            best_known_source: row.string("best_known_source")?,
            best_lower_bound: row.opt_f64("best_lower_bound")?,
            optimality_note: (!note.is_empty()).then(|| note.to_string()),
        };
        super::insert_unique(&mut out, rec.instance.clone(), rec, path, row.line)?;
    }
    Ok(out)
}

/// Reads `best_known.csv`.
pub fn read_mennell_best_known(path: &Path) -> Result<BTreeMap<String, MennellBestKnown>> {
    read_with(path, parse_mennell_best_known)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Region;

    #[test]
    fn depot_is_an_extra_point_placed_last_and_z_is_dropped() {
        let text = "1 2 7 3 12\n\n4.5 5 0 1 1\n//Depot is 100, 100, 0\n//Max demand = 12\n";
        let inst = parse_mennell(text, "sets/m.cetsp").unwrap();
        assert_eq!(
            (inst.name.as_str(), inst.dim, inst.depot, inst.format),
            ("m", 2, Some(2), Format::Mennell)
        );
        assert_eq!(
            inst.regions,
            vec![
                Shape::Disk(Disk::new(1.0, 2.0, 3.0)),
                Shape::Disk(Disk::new(4.5, 5.0, 1.0)),
                Shape::Point(PointRegion::new_2d(100.0, 100.0))
            ]
        );
        let inst = parse_mennell("//Depot: 19.5, -3, 4\n1 2 0 3 1\n", "m.cetsp").unwrap();
        assert_eq!(
            inst.regions[1],
            Shape::Point(PointRegion::new_2d(19.5, -3.0))
        );
        assert_eq!(
            parse_mennell("//depot : 1,2,3\n// Depots are nice\n1 2 0 3 1\n", "m")
                .unwrap()
                .depot,
            Some(1)
        );
    }

    #[test]
    fn crlf_radius_zero_and_no_depot() {
        let lf = "// a comment\n1 2 7 0 1\n4.5 5 0 1 1\n//Depot is 100, 100, 0\n";
        let crlf = lf.replace('\n', "\r\n");
        let (a, b) = (
            parse_mennell(lf, "m.cetsp").unwrap(),
            parse_mennell(&crlf, "m.cetsp").unwrap(),
        );
        assert_eq!(a.regions, b.regions);
        assert_eq!(a.regions[0], Shape::Disk(Disk::new(1.0, 2.0, 0.0)));
        assert_eq!(a.depot, Some(2));
        let e = parse_mennell("1 2 0 1 1\r\n1 2 0 -1 1\r\n", "m.cetsp").unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.cetsp:2: radius = -1: must not be negative"
        );
        // The scale instances carry no depot comment: no depot.
        let inst = parse_mennell("1 2 0 3 1\r\n5 6 0 3 1\r\n", "usa.cetsp").unwrap();
        assert_eq!((inst.regions.len(), inst.depot), (2, None));
    }

    #[test]
    fn every_malformed_input_names_file_line_field_and_value() {
        let cases = [
            ("", "m.cetsp:0: targets = 0: no target lines `x y z radius demand`"),
            ("//Depot is 1, 2, 0\n", "m.cetsp:0: targets = 0: no target lines `x y z radius demand`"),
            ("1 2 0 3\n", "m.cetsp:1: columns = 4: expected 5 columns `x y z radius demand`"),
            ("1 2 0 3 1 1\n", "m.cetsp:1: columns = 6: expected 5 columns `x y z radius demand`"),
            ("\n1 2 0 r 1\n", "m.cetsp:2: radius = r: not a number"),
            ("1 2 0 3 inf\n", "m.cetsp:1: demand = inf: must be a finite number"),
            ("1 nan 0 3 1\n", "m.cetsp:1: y = nan: must be a finite number"),
            ("1 2 0 -2.5 1\n", "m.cetsp:1: radius = -2.5: must not be negative"),
            ("//Depot = 1, 2, 0\n", "m.cetsp:1: depot = Depot = 1, 2, 0: expected `//Depot is X, Y, Z` or `//Depot: X, Y, Z`"),
            ("//Depot is 1, 2\n", "m.cetsp:1: depot = Depot is 1, 2: expected 3 comma-separated coordinates: `//Depot is X, Y, Z` or `//Depot: X, Y, Z`"),
            ("//Depot: 1, y, 0\n", "m.cetsp:1: depot.y = y: not a number"),
            ("//Depot: 1, 2, NaN\n", "m.cetsp:1: depot.z = NaN: must be a finite number"),
            ("//Depot: 1, 2, 0\n1 2 0 3 1\n//Depot is 5, 5, 0\n", "m.cetsp:3: depot = Depot is 5, 5, 0: second depot comment (the first is on line 1)"),
        ];
        super::super::assert_errors(|t| parse_mennell(t, "m.cetsp"), &cases);
    }

    #[test]
    fn best_known_table_is_keyed_by_instance() {
        let head = BEST_KNOWN_COLUMNS.join(",");
        let text = format!("{head}\nb1,36,r = 10.0,349.13,349.1349,Carrabs2020,349.1348,GutowChoset2024 Optimal\nb4,184,r = 10.0,829.8,802.974,LeiHao2024,,\n");
        let t = parse_mennell_best_known(&text, "b.csv").unwrap();
        assert_eq!(t["b1"].radius, 10.0);
        assert_eq!(
            t["b1"].optimality_note.as_deref(),
            Some("GutowChoset2024 Optimal")
        );
        assert_eq!(
            (
                t["b4"].n_targets,
                t["b4"].best_lower_bound,
                t["b4"].optimality_note.as_deref()
            ),
            (184, None, None)
        );
        let cases = [
            (
                format!("{head}\nb1,36,r = ten,1,1,X,,\n"),
                "b.csv:2: radius = ten: not a number",
            ),
            (
                format!("{head}\nb1,36,10,1,1,,,\n"),
                "b.csv:2: best_known_source = (empty): must not be empty",
            ),
            (
                format!("{head}\nb1,36,10,1,1,X,,\nb1,36,10,1,1,X,,\n"),
                "b.csv:3: instance = b1: listed twice",
            ),
        ];
        super::super::assert_errors(|t| parse_mennell_best_known(t, "b.csv"), &cases);
    }

    /// The 27 bundled instances with their target counts, counted in the files themselves.
    const COUNTS: [(&str, usize); 27] = [
        ("bonus1000", 1000),
        ("bubbles1", 36),
        ("bubbles2", 76),
        ("bubbles3", 126),
        ("bubbles4", 184),
        ("bubbles5", 250),
        ("bubbles6", 324),
        ("bubbles7", 406),
        ("bubbles8", 496),
        ("bubbles9", 594),
        ("chaoSingleDep", 200),
        ("concentricCircles1", 16),
        ("concentricCircles2", 36),
        ("concentricCircles3", 60),
        ("concentricCircles4", 104),
        ("concentricCircles5", 148),
        ("rotatingDiamonds1", 20),
        ("rotatingDiamonds2", 60),
        ("rotatingDiamonds3", 180),
        ("rotatingDiamonds4", 320),
        ("rotatingDiamonds5", 680),
        ("team1_100", 100),
        ("team2_200", 200),
        ("team3_300", 300),
        ("team4_400", 400),
        ("team5_499", 499),
        ("team6_500", 500),
    ];

    #[test]
    fn all_27_bundled_instances_parse_with_the_depot_last() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/instances/mennell");
        let best = read_mennell_best_known(&dir.join("best_known.csv")).unwrap();
        assert_eq!(best.len(), 27);
        for (name, n) in COUNTS {
            let inst = read_mennell(&dir.join(format!("{name}.cetsp"))).unwrap();
            assert_eq!(
                (inst.name.as_str(), inst.regions.len(), inst.depot),
                (name, n + 1, Some(n)),
                "{name}"
            );
            assert_eq!(best[name].n_targets, n, "{name}");
            assert_eq!(inst.regions[n].kind(), "point");
            for r in &inst.regions[..n] {
                assert!(
                    matches!(r, Shape::Disk(d) if d.radius == best[name].radius),
                    "{name}: {r:?}"
                );
            }
        }
        let b9 = read_mennell(&dir.join("bubbles9.cetsp")).unwrap();
        assert_eq!(b9.regions.len(), 595);
        assert_eq!(
            b9.regions[594],
            Shape::Point(PointRegion::new_2d(100.0, 100.0))
        );
        let t2 = read_mennell(&dir.join("team2_200.cetsp")).unwrap();
        assert_eq!(
            t2.regions[0],
            Shape::Disk(Disk::new(70.55475, 53.342402, 20.0))
        );
        assert_eq!(
            t2.regions[200],
            Shape::Point(PointRegion::new_2d(19.5535, 32.6157))
        );
    }
}
