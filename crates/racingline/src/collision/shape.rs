//! The solids of a cell: [`Shape`] (sizes in metres, each centred on its frame), [`Solid`] (a named shape
//! at a pose) and [`ToolBody`] (the tool from its mount to its tip, as the two solids `tool` and `tool-tip`).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use crate::error::{Error, Result};

/// A solid's geometry in its own frame (m).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box of edge lengths `size`, centred on the frame.
    Box {
        /// Edge lengths along x, y, z, m.
        size: [f64; 3],
    },
    /// A cylinder of `radius` and `length` along the local z axis, centred.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A capsule: the points within `radius` of a segment of `length` along the local z axis, centred
    /// (its caps reach `radius` past the segment's ends: total length `length + 2 radius`).
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the segment along z, m (0: a sphere).
        length: f64,
    },
    /// A ball of `radius` about the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// The convex hull of `points`.
    Convex {
        /// At least four points not in one plane.
        points: Vec<Point3<f64>>,
    },
    /// A closed triangle mesh (every edge shared by exactly two triangles; the model orients it and tests
    /// containment, so a solid wholly inside counts as colliding).
    Mesh {
        /// Vertex positions.
        vertices: Vec<Point3<f64>>,
        /// Vertex indices per triangle.
        triangles: Vec<[u32; 3]>,
    },
}

fn positive(field: &str, what: &str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("{field}.{what}"),
            None,
            x,
            "must be a positive finite length (m)",
        ))
    }
}

impl Shape {
    /// The shape's kind as spelled in job files: `box`, `cylinder`, `capsule`, `sphere`, `convex`, `mesh`.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Capsule { .. } => "capsule",
            Shape::Sphere { .. } => "sphere",
            Shape::Convex { .. } => "convex",
            Shape::Mesh { .. } => "mesh",
        }
    }

    /// Checks sizes (positive, finite) and meshes (closed, indices in range); `field` names the solid in
    /// the message. A mesh comes back oriented outwards (positive volume, consistent winding).
    pub fn validated(self, field: &str) -> Result<Shape> {
        let f = format!("{field}.{}", self.kind());
        match &self {
            Shape::Box { size } => {
                for (k, x) in size.iter().enumerate() {
                    positive(&f, &format!("size[{k}]"), *x)?;
                }
            }
            Shape::Cylinder { radius, length } => {
                positive(&f, "radius", *radius)?;
                positive(&f, "length", *length)?;
            }
            Shape::Capsule { radius, length } => {
                positive(&f, "radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    return Err(Error::invalid(
                        format!("{f}.length"),
                        None,
                        length,
                        "must be >= 0 (m)",
                    ));
                }
            }
            Shape::Sphere { radius } => positive(&f, "radius", *radius)?,
            Shape::Convex { points } => {
                if points.len() < 4
                    || points
                        .iter()
                        .any(|p| !p.coords.iter().all(|x| x.is_finite()))
                {
                    return Err(Error::invalid(
                        format!("{f}.points"),
                        None,
                        points.len(),
                        "needs at least 4 finite points not in one plane",
                    ));
                }
            }
            Shape::Mesh {
                vertices,
                triangles,
            } => {
                let t = crate::io::stl::closed_oriented(vertices, triangles)
                    .map_err(|reason| Error::invalid(f.clone(), None, triangles.len(), reason))?;
                return Ok(Shape::Mesh {
                    vertices: vertices.clone(),
                    triangles: t,
                });
            }
        }
        Ok(self)
    }
}

/// A named shape at a pose (in the frame it belongs to: the cell, a link, the workpiece).
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// The name checks and messages use (`clamp-bar`, `link3`, `tool-tip`).
    pub name: String,
    /// The geometry.
    pub shape: Shape,
    /// The shape's frame in the owner's frame.
    pub pose: Isometry3<f64>,
}

impl Solid {
    /// A solid named `name`.
    pub fn new(name: impl Into<String>, shape: Shape, pose: Isometry3<f64>) -> Solid {
        Solid {
            name: name.into(),
            shape,
            pose,
        }
    }

    /// A capsule of `radius` around the segment from `a` to `b` (in the owner's frame).
    pub fn capsule_between(
        name: impl Into<String>,
        a: Point3<f64>,
        b: Point3<f64>,
        radius: f64,
    ) -> Solid {
        let d = b - a;
        let length = d.norm();
        let rot =
            UnitQuaternion::rotation_between(&nalgebra::Vector3::z(), &d).unwrap_or_else(|| {
                if d.z < 0.0 {
                    UnitQuaternion::from_axis_angle(
                        &nalgebra::Vector3::x_axis(),
                        std::f64::consts::PI,
                    )
                } else {
                    UnitQuaternion::identity()
                }
            });
        let mid = nalgebra::center(&a, &b);
        Solid::new(
            name,
            Shape::Capsule { radius, length },
            Isometry3::from_parts(Translation3::from(mid.coords), rot),
        )
    }
}

/// The tool's body: a round shaft of `radius` from the mount (the tool frame's origin in the flange) along
/// the mount's z axis to the tip at `length`; the last `tip_length` is the solid `tool-tip`, the rest the
/// solid `tool`. Both are capsules whose caps end inside the tool's extent: `tool` from `radius` past the
/// mount to `length − tip_length`, `tool-tip` from there to the tip point (its cap's apex is the tip).
#[derive(Debug, Clone, PartialEq)]
pub struct ToolBody {
    /// From the mount to the tip, m.
    pub length: f64,
    /// Shaft radius, m.
    pub radius: f64,
    /// Length of the tip region, m (default 0.05).
    pub tip_length: f64,
    /// The tool's mount (the frame the shaft leaves along z) in the flange frame.
    pub mount: Isometry3<f64>,
}

impl ToolBody {
    /// A tool of `length` and `radius` on the flange, tip region 0.05 m (or the whole tool if shorter).
    pub fn new(length: f64, radius: f64) -> ToolBody {
        ToolBody {
            length,
            radius,
            tip_length: 0.05f64.min(length),
            mount: Isometry3::identity(),
        }
    }

    fn validate(&self) -> Result<()> {
        positive("tool", "length", self.length)?;
        positive("tool", "radius", self.radius)?;
        positive("tool", "tip_length", self.tip_length)?;
        if self.tip_length > self.length {
            return Err(Error::invalid(
                "tool.tip_length",
                None,
                self.tip_length,
                format!("must not exceed the tool length {}", self.length),
            ));
        }
        Ok(())
    }

    /// The solids `(tool, tool-tip for processing, tool-tip for supporting)` in the flange frame; the shaft
    /// is absent when the tip is the whole tool, the supporting tip when the tip region is shorter than
    /// the stop `radius + margin + 1 mm` (see the module docs).
    pub(crate) fn solids(&self, margin: f64) -> Result<(Option<Solid>, Solid, Option<Solid>)> {
        self.validate()?;
        let (l, r) = (self.length, self.radius);
        let z = |s: f64| self.mount * Point3::new(0.0, 0.0, s);
        let split = l - self.tip_length;
        let shaft = (split > r).then(|| Solid::capsule_between("tool", z(r), z(split), r));
        let tip_end = (l - r).max(split);
        let tip = Solid::capsule_between("tool-tip", z(split.min(tip_end)), z(tip_end), r);
        let stop = l - r - (r + margin + 0.001);
        let support =
            (stop > split).then(|| Solid::capsule_between("tool-tip", z(split), z(stop), r));
        Ok((shaft, tip, support))
    }
}
