//! Reader of the TSPN instances of Gentilini, Margot and Shimada (2013), "The travelling salesman problem
//! with neighbourhoods: MINLP solution", Optimization Methods & Software 28(2) — the instances of Table 7.1
//! of the dissertation (`benchmarks/instances/gentilini/`).
//!
//! Format (`tspn2DE<n>_<k>.dat`): line 1 is the word `ellipse`; then one line `x y a b` per region: centre
//! and the semi-axes along x and along y of an axis-aligned ellipse. Blank lines are ignored, LF or CRLF
//! line ends. There is no depot: the tour is closed through one point of every ellipse. The optima are in
//! `optima.csv` (`instance,n_ellipses,optimal_length`), read by [`read_gentilini_optima`].

use super::text::{content_lines, Columns, Csv};
use super::{read_with, Format, Instance};
use crate::geometry::{Ellipse, Shape};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// The header word of a Gentilini file.
const HEADER: &str = "ellipse";
const NAMES: [&str; 4] = ["x", "y", "a", "b"];
const LAYOUT: &str = "`x y a b`";

/// Parses the text of a Gentilini `.dat` file; `path` names the file in messages and gives the instance
/// name (its stem).
pub fn parse_gentilini(text: &str, path: &str) -> Result<Instance> {
    let mut lines = content_lines(text);
    let header = lines.next().ok_or_else(|| {
        Error::parse(
            path,
            0,
            "header",
            "(empty file)",
            format!("expected the word `{HEADER}` on the first line"),
        )
    })?;
    if header.text != HEADER {
        let first = header.text.split_whitespace().next().unwrap_or_default();
        let reason = if first.parse::<f64>().is_ok() {
            format!("missing header: the first line must be the word `{HEADER}`")
        } else {
            format!("unknown header; a Gentilini file starts with the single word `{HEADER}`")
        };
        return Err(Error::parse(path, header.no, "header", header.text, reason));
    }
    let mut regions = Vec::new();
    let mut line_of = Vec::new();
    for line in lines {
        let c = Columns::read(path, line, &NAMES, LAYOUT)?;
        let (a, b) = (c.non_negative(path, 2)?, c.non_negative(path, 3)?);
        regions.push(Shape::Ellipse(Ellipse::axis_aligned(
            c.values[0],
            c.values[1],
            a,
            b,
        )));
        line_of.push(line.no);
    }
    if regions.is_empty() {
        return Err(Error::parse(
            path,
            0,
            "ellipses",
            0,
            format!("no {LAYOUT} lines after the header"),
        ));
    }
    Instance::from_parsed(path, regions, &line_of, None, Format::Gentilini)
}

/// Reads a Gentilini `.dat` file.
pub fn read_gentilini(path: &Path) -> Result<Instance> {
    read_with(path, parse_gentilini)
}

/// The optimum of one Gentilini instance, a row of `optima.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct GentiliniOptimum {
    /// Instance name (the file stem, e.g. `tspn2DE5_1`).
    pub instance: String,
    /// Number of ellipses.
    pub n_ellipses: usize,
    /// Length of the optimal closed tour (instance length unit; three decimals as published).
    pub optimal_length: f64,
}

/// Parses the text of `optima.csv` (`instance,n_ellipses,optimal_length`), keyed by instance name.
pub fn parse_gentilini_optima(
    text: &str,
    path: &str,
) -> Result<BTreeMap<String, GentiliniOptimum>> {
    let csv = Csv::parse(text, path, &["instance", "n_ellipses", "optimal_length"])?;
    let mut out = BTreeMap::new();
    for row in csv.rows() {
        let rec = GentiliniOptimum {
            instance: row.string("instance")?,
            n_ellipses: row.usize("n_ellipses")?,
            optimal_length: row.f64("optimal_length")?,
        };
        if rec.optimal_length < 0.0 {
            return Err(Error::parse(
                path,
                row.line,
                "optimal_length",
                row.text("optimal_length"),
                "must not be negative",
            ));
        }
        super::insert_unique(&mut out, rec.instance.clone(), rec, path, row.line)?;
    }
    Ok(out)
}

/// Reads `optima.csv`.
pub fn read_gentilini_optima(path: &Path) -> Result<BTreeMap<String, GentiliniOptimum>> {
    read_with(path, parse_gentilini_optima)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Region;

    #[test]
    fn crlf_and_zero_semi_axes() {
        let lf = "ellipse\n1 2 3 0\n4 5 0 0\n7 8 1 2\n";
        let a = parse_gentilini(lf, "t.dat").unwrap();
        let b = parse_gentilini(&lf.replace('\n', "\r\n"), "t.dat").unwrap();
        assert_eq!(a.regions, b.regions);
        assert_eq!(
            a.regions[1],
            Shape::Ellipse(Ellipse::axis_aligned(4.0, 5.0, 0.0, 0.0))
        );
    }

    #[test]
    fn parses_header_and_axis_aligned_ellipses() {
        let inst = parse_gentilini("ellipse\r\n1 2 3 4\r\n\r\n5.5 6 0.5 1e1", "dir/t.dat").unwrap();
        assert_eq!(inst.name, "t");
        assert_eq!(
            (inst.dim, inst.depot, inst.format, inst.reference),
            (2, None, Format::Gentilini, None)
        );
        assert_eq!(
            inst.regions,
            vec![
                Shape::Ellipse(Ellipse::axis_aligned(1.0, 2.0, 3.0, 4.0)),
                Shape::Ellipse(Ellipse::axis_aligned(5.5, 6.0, 0.5, 10.0))
            ]
        );
    }

    #[test]
    fn every_malformed_input_names_file_line_field_and_value() {
        let cases = [
            ("", "t.dat:0: header = (empty file): expected the word `ellipse` on the first line"),
            (" \r\n\n", "t.dat:0: header = (empty file): expected the word `ellipse` on the first line"),
            ("1 2 3 4\n", "t.dat:1: header = 1 2 3 4: missing header: the first line must be the word `ellipse`"),
            (
                "polygon\n",
                "t.dat:1: header = polygon: unknown header; a Gentilini file starts with the single word `ellipse`",
            ),
            (
                "ellipse 5\n",
                "t.dat:1: header = ellipse 5: unknown header; a Gentilini file starts with the single word `ellipse`",
            ),
            ("ellipse\n", "t.dat:0: ellipses = 0: no `x y a b` lines after the header"),
            ("ellipse\n1 2 3\n", "t.dat:2: columns = 3: expected 4 columns `x y a b`"),
            ("ellipse\n1 2 3 4 5\n", "t.dat:2: columns = 5: expected 4 columns `x y a b`"),
            ("ellipse\n1 2 3 4\n\n1,2 3 4\n", "t.dat:4: columns = 3: expected 4 columns `x y a b`"),
            ("ellipse\n1 y 3 4\n", "t.dat:2: y = y: not a number"),
            ("ellipse\nNaN 2 3 4\n", "t.dat:2: x = NaN: must be a finite number"),
            ("ellipse\n1 2 inf 4\n", "t.dat:2: a = inf: must be a finite number"),
            ("ellipse\n1 2 3 -1\n", "t.dat:2: b = -1: must not be negative"),
        ];
        super::super::assert_errors(|t| parse_gentilini(t, "t.dat"), &cases);
    }

    #[test]
    fn optima_table_is_keyed_by_instance() {
        let t = parse_gentilini_optima(
            "instance,n_ellipses,optimal_length\nA,5,191.255\nB,6,1\n",
            "o.csv",
        )
        .unwrap();
        assert_eq!(
            t["A"],
            GentiliniOptimum {
                instance: "A".into(),
                n_ellipses: 5,
                optimal_length: 191.255
            }
        );
        let h = "instance,n_ellipses,optimal_length";
        let cases = [
            (
                "instance,n\n".to_string(),
                "o.csv:1: header = instance,n: missing column `n_ellipses`",
            ),
            (
                format!("{h}\nA,5,x\n"),
                "o.csv:2: optimal_length = x: not a number",
            ),
            (
                format!("{h}\nA,-5,1\n"),
                "o.csv:2: n_ellipses = -5: not a non-negative integer",
            ),
            (
                format!("{h}\nA,5,-1\n"),
                "o.csv:2: optimal_length = -1: must not be negative",
            ),
            (
                format!("{h}\n,5,1\n"),
                "o.csv:2: instance = (empty): must not be empty",
            ),
            (
                format!("{h}\nA,5,1\nA,5,2\n"),
                "o.csv:3: instance = A: listed twice",
            ),
        ];
        super::super::assert_errors(|t| parse_gentilini_optima(t, "o.csv"), &cases);
    }

    /// Every bundled instance parses, with as many ellipses as its name and `optima.csv` say.
    #[test]
    fn all_24_bundled_instances_parse() {
        let dir =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/instances/gentilini");
        let optima = read_gentilini_optima(&dir.join("optima.csv")).unwrap();
        assert_eq!(optima.len(), 24);
        for n in 5..=16 {
            for k in 1..=2 {
                let name = format!("tspn2DE{n}_{k}");
                let inst = read_gentilini(&dir.join(format!("{name}.dat"))).unwrap();
                assert_eq!(
                    (inst.name.as_str(), inst.regions.len(), inst.depot),
                    (name.as_str(), n, None)
                );
                assert_eq!(optima[&name].n_ellipses, n);
                assert!(inst
                    .regions
                    .iter()
                    .all(|r| r.kind() == "ellipse" && r.dim() == 2));
            }
        }
        let first = read_gentilini(&dir.join("tspn2DE5_1.dat")).unwrap();
        assert_eq!(
            first.regions[0],
            Shape::Ellipse(Ellipse::axis_aligned(69.5, 76.0, 1.5, 11.0))
        );
        assert_eq!(
            first.regions[4],
            Shape::Ellipse(Ellipse::axis_aligned(84.5, 80.5, 2.5, 4.5))
        );
        assert_eq!(optima["tspn2DE5_1"].optimal_length, 191.255);
    }
}
