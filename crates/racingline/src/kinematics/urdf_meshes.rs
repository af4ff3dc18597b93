//! The collision geometry of a URDF robot as the collision model's [`LinkModel`]: per chain frame (0 the
//! base, `i` the frame after joint `i`, the frames of [`super::Robot::chain`]) the solids of every link
//! moving with it — STL meshes read with [`crate::io::stl`] (scaled per axis as the URDF says; a closed
//! mesh stays a mesh, oriented outwards; a mesh that is not closed becomes its convex hull, which contains
//! it), boxes, cylinders, spheres and capsules as they are — posed by the link's offset in
//! its chain frame and the `<collision><origin>`. Mesh formats other than STL are refused naming the file.

use nalgebra::Point3;

use super::urdf::{Geometry, UrdfModel};
use crate::collision::{LinkModel, Shape, Solid};
use crate::io::stl::{closed_oriented, parse_stl, weld};
use crate::{Error, Result};

impl UrdfModel {
    /// Loads every collision mesh and returns the link solids per chain frame.
    pub fn link_model(&self) -> Result<LinkModel> {
        let mut model = LinkModel::default();
        for link in &self.links {
            for (k, c) in link.collision.iter().enumerate() {
                let shape = match &c.geometry {
                    Geometry::Mesh { path, scale } => mesh(path, scale)?,
                    Geometry::Box(s) => Shape::Box {
                        size: [s.x, s.y, s.z],
                    },
                    Geometry::Cylinder { radius, length } => Shape::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    Geometry::Capsule { radius, length } => Shape::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    Geometry::Sphere(radius) => Shape::Sphere { radius: *radius },
                    Geometry::MissingMesh { uri } => {
                        return Err(Error::parse(
                            self.path.display().to_string(),
                            0,
                            format!("link {}", link.name),
                            uri,
                            "collision mesh not found",
                        ))
                    }
                };
                let name = if k == 0 {
                    link.name.clone()
                } else {
                    format!("{}#{k}", link.name)
                };
                model.links[link.frame].push(Solid::new(name, shape, link.offset * c.origin));
            }
        }
        Ok(model)
    }
}

fn mesh(path: &std::path::Path, scale: &nalgebra::Vector3<f64>) -> Result<Shape> {
    let is_stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if !is_stl {
        return Err(Error::parse(
            path.display().to_string(),
            0,
            "mesh",
            path.extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default(),
            "only STL collision meshes are read; convert it to STL",
        ));
    }
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: name.clone(),
        source,
    })?;
    let soup = parse_stl(&bytes).map_err(|reason| Error::parse(&name, 0, "mesh", &name, reason))?;
    let (vertices, triangles) = weld(&soup, 1.0);
    let vertices: Vec<Point3<f64>> = vertices
        .iter()
        .map(|v| Point3::new(v.x * scale.x, v.y * scale.y, v.z * scale.z))
        .collect();
    // ROS collision meshes are not always closed (kr150r3100_2's link_3 has a non-manifold edge): such a
    // mesh becomes its convex hull, which contains it (conservative; docs/robots.md).
    match closed_oriented(&vertices, &triangles) {
        Ok(triangles) => Ok(Shape::Mesh {
            vertices,
            triangles,
        }),
        Err(_) => Ok(Shape::Convex { points: vertices }),
    }
}
