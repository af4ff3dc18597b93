//! A second computation of a configuration's clearance (issue 13, Table 7.4 with collision checking on):
//! every checked pair's distance bounded from both sides by sampling, with distances written here from
//! the shapes' definitions — not the collision model's closed forms (`collision/closest.rs`), its grown
//! solids or the library's GJK, which decide the cell's IK filter.
//!
//! What it takes from the model: the solids posed at `q` ([`CollisionModel::solids`], shapes in their
//! documented frames: box, cylinder and capsule centred, the cylinder and capsule along local z), the pairs
//! checked ([`CollisionModel::checked_pairs`]), the floor ([`CollisionModel::floor_height`]) and the
//! margin. How: the first solid of a pair is reduced to points — a capsule to its axis segment and a ball
//! to its centre (both then grown by their radius), a cylinder or a box to a grid on its surface — with at
//! most `spacing` between neighbours, so every point of it lies within `cover` of a sample (the segment:
//! half a step; a surface grid: `spacing`). The distance from a sample to the second solid is exact by
//! formula; the pair's distance `d` then satisfies `min_s dist(s) − r − cover ≤ d ≤ min_s dist(s) − r`
//! (the lower bound as the distance is 1-Lipschitz, the upper as the sampled point grown by `r` towards the
//! other solid is part of the first). A configuration is free when every pair's lower bound keeps the
//! margin, in collision when some upper bound does not, undecided in between (within `cover` of the
//! margin). A second solid wholly inside a surface-sampled first one has its centre inside it: that pair
//! is at distance 0. Convex hulls and meshes are not sampled (an error names the solid).
//!
//! [`tip_of`] gives the tool tip the model's posed solids put the knife at, for a comparison with the OPW
//! solver's FK (`Cell::tip`): the model poses the links by [`crate::kinematics::chain::SerialChain`].

use crate::collision::{CollisionModel, Mode, Shape, Solid};
use crate::kinematics::Joints;
use nalgebra::{Point3, Vector3};

/// What the sampled re-check decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampledVerdict {
    /// Every pair's lower bound keeps the margin.
    Free,
    /// Some pair's upper bound is below the margin.
    Collides,
    /// Neither: some pair lies within the sampling's `cover` of the margin.
    Undecided,
}

/// The sampled clearance of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledClearance {
    /// The verdict against the model's margin.
    pub verdict: SampledVerdict,
    /// The smallest upper bound over the pairs, m (the clearance is at most this; negative where the
    /// sampled solids overlap, the model's clearance is 0 then).
    pub upper: f64,
    /// The smallest lower bound over the pairs, m (the clearance is at least this).
    pub lower: f64,
    /// The pair of `upper`: the moving solid and the other one (`floor` for the floor).
    pub pair: [String; 2],
    /// Pairs bounded.
    pub pairs: usize,
}

/// Points of `shape` (its own frame), the radius they are grown by, and how close every point of the
/// solid (its surface for a cylinder or box) lies to one of them.
fn samples(s: &Solid, spacing: f64) -> Result<(Vec<Point3<f64>>, f64, f64), String> {
    let steps = |len: f64| (len / spacing).ceil().max(1.0) as usize;
    Ok(match s.shape {
        Shape::Sphere { radius } => (vec![Point3::origin()], radius, 0.0),
        Shape::Capsule { radius, length } => {
            let n = steps(length);
            let z = |i: usize| -length / 2.0 + length * i as f64 / n as f64;
            let pts = (0..=n).map(|i| Point3::new(0.0, 0.0, z(i))).collect();
            (pts, radius, length / (2.0 * n as f64))
        }
        Shape::Cylinder { radius, length } => {
            let mut pts = Vec::new();
            let ring = |pts: &mut Vec<Point3<f64>>, rho: f64, z: f64| {
                let m = steps(std::f64::consts::TAU * rho).max(3);
                for j in 0..m {
                    let t = std::f64::consts::TAU * j as f64 / m as f64;
                    pts.push(Point3::new(rho * t.cos(), rho * t.sin(), z));
                }
            };
            let nz = steps(length);
            for i in 0..=nz {
                ring(&mut pts, radius, -length / 2.0 + length * i as f64 / nz as f64);
            }
            let nr = steps(radius);
            for i in 0..nr {
                for z in [-length / 2.0, length / 2.0] {
                    ring(&mut pts, radius * i as f64 / nr as f64, z);
                }
            }
            (pts, 0.0, spacing)
        }
        Shape::Box { size } => {
            let n = size.map(steps);
            let at = |k: usize, i: usize| -size[k] / 2.0 + size[k] * i as f64 / n[k] as f64;
            let mut pts = Vec::new();
            for x in 0..=n[0] {
                for y in 0..=n[1] {
                    for z in 0..=n[2] {
                        let ends = [x == 0 || x == n[0], y == 0 || y == n[1], z == 0 || z == n[2]];
                        if ends.iter().any(|&e| e) {
                            pts.push(Point3::new(at(0, x), at(1, y), at(2, z)));
                        }
                    }
                }
            }
            (pts, 0.0, spacing)
        }
        _ => {
            return Err(format!(
                "{}: {} solids are not re-checked by sampling",
                s.name,
                s.shape.kind()
            ))
        }
    })
}

/// The distance from `p` (cell frame) to the solid `s`, 0 inside, by its definition.
fn distance_to(s: &Solid, p: &Point3<f64>) -> Result<f64, String> {
    let l = s.pose.inverse_transform_point(p);
    Ok(match s.shape {
        Shape::Sphere { radius } => (l.coords.norm() - radius).max(0.0),
        Shape::Capsule { radius, length } => {
            let z = l.z.clamp(-length / 2.0, length / 2.0);
            ((l - Point3::new(0.0, 0.0, z)).norm() - radius).max(0.0)
        }
        Shape::Cylinder { radius, length } => {
            let dr = (l.x.hypot(l.y) - radius).max(0.0);
            let dz = (l.z.abs() - length / 2.0).max(0.0);
            dr.hypot(dz)
        }
        Shape::Box { size } => {
            Vector3::from_fn(|k, _| (l[k].abs() - size[k] / 2.0).max(0.0)).norm()
        }
        _ => {
            return Err(format!(
                "{}: {} solids are not re-checked by sampling",
                s.name,
                s.shape.kind()
            ))
        }
    })
}

/// Bounds on every checked pair's distance at `q` in `mode` by sampling at `spacing` m (module docs).
pub fn sampled_clearance(
    model: &CollisionModel,
    q: &Joints,
    mode: Mode,
    spacing: f64,
) -> Result<SampledClearance, String> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(format!("spacing = {spacing}: must be a positive length in m"));
    }
    let solids = model.solids(q, mode);
    let floor = model.floor_height();
    let margin = model.settings().margin;
    let mut out = SampledClearance {
        verdict: SampledVerdict::Free,
        upper: f64::INFINITY,
        lower: f64::INFINITY,
        pair: [String::new(), String::new()],
        pairs: 0,
    };
    let mut sampled: Vec<Option<(Vec<Point3<f64>>, f64, f64)>> = vec![None; solids.len()];
    for (a, b) in model.checked_pairs(mode) {
        if sampled[a].is_none() {
            let (pts, r, cover) = samples(&solids[a], spacing)?;
            let posed = pts.iter().map(|p| solids[a].pose * p).collect();
            sampled[a] = Some((posed, r, cover));
        }
        let (pts, r, cover) = sampled[a].as_ref().expect("sampled above");
        // A surface grid misses a second solid wholly inside the first: its centre is inside then.
        let inside = match b {
            Some(b) if *r == 0.0 => {
                distance_to(&solids[a], &Point3::from(solids[b].pose.translation.vector))? == 0.0
            }
            _ => false,
        };
        let mut d = if inside { 0.0 } else { f64::INFINITY };
        for p in pts {
            let to = match b {
                Some(b) => distance_to(&solids[b], p)?,
                None => {
                    let (base, z) = floor.ok_or("a floor pair without a floor")?;
                    (base.inverse_transform_point(p).z - z).max(0.0)
                }
            };
            d = d.min(to);
        }
        let (upper, lower) = (d - r, d - r - cover);
        out.pairs += 1;
        out.lower = out.lower.min(lower);
        if upper < out.upper {
            out.upper = upper;
            let other = b.map_or("floor".to_string(), |b| solids[b].name.clone());
            out.pair = [solids[a].name.clone(), other];
        }
    }
    out.verdict = if out.upper < margin {
        SampledVerdict::Collides
    } else if out.lower >= margin {
        SampledVerdict::Free
    } else {
        SampledVerdict::Undecided
    };
    Ok(out)
}

/// The tool tip where the model's posed `tool-tip` solid of [`Mode::Processing`] ends (its cap's apex),
/// or `None` without a tool.
pub fn tip_of(model: &CollisionModel, q: &Joints) -> Option<Point3<f64>> {
    let s = model
        .solids(q, Mode::Processing)
        .into_iter()
        .find(|s| s.name == "tool-tip")?;
    match s.shape {
        Shape::Capsule { radius, length } => {
            Some(s.pose * Point3::new(0.0, 0.0, length / 2.0 + radius))
        }
        _ => None,
    }
}

#[cfg(test)]
#[path = "sampled_tests.rs"]
mod tests;
