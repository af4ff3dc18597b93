//! STL meshes (binary or ASCII) for collision solids: [`read_stl`] reads a file, scales it, welds the
//! triangle soup into an indexed mesh and checks that it is closed (every edge shared by exactly two
//! triangles, one consistent orientation), orienting it outwards. Errors name the file and what is wrong:
//! missing, empty, not STL, open or non-manifold.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Point3;

use crate::collision::Shape;
use crate::error::{Error, Result};

/// The closed, outward-oriented mesh in `path`, coordinates times `scale` (e.g. 0.001 for millimetres).
pub fn read_stl(path: &Path, scale: f64) -> Result<Shape> {
    let name = path.display().to_string();
    let fail = |reason: String| Error::parse(&name, 0, "mesh", path.display(), reason);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(fail(format!("scale {scale} must be a positive number")));
    }
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: name.clone(),
        source,
    })?;
    let soup = parse_stl(&bytes).map_err(fail)?;
    let (vertices, triangles) = weld(&soup, scale);
    let triangles = closed_oriented(&vertices, &triangles).map_err(fail)?;
    Ok(Shape::Mesh {
        vertices,
        triangles,
    })
}

/// The triangles of an STL file (binary or ASCII), unscaled.
pub fn parse_stl(bytes: &[u8]) -> std::result::Result<Vec<[[f32; 3]; 3]>, String> {
    if bytes.is_empty() {
        return Err("the file is empty".into());
    }
    // A binary STL is exactly 84 + 50 n bytes; an ASCII one starts with "solid" (binary headers may too).
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            if n == 0 {
                return Err("binary STL with no triangles".into());
            }
            return Ok(binary(&bytes[84..], n));
        }
    }
    let text =
        std::str::from_utf8(bytes).map_err(|_| "not an STL file (neither binary nor ASCII)")?;
    if !text.trim_start().starts_with("solid") {
        return Err("not an STL file (no binary size match, no ASCII 'solid' header)".into());
    }
    ascii(text)
}

fn binary(body: &[u8], n: usize) -> Vec<[[f32; 3]; 3]> {
    let f = |o: usize| f32::from_le_bytes([body[o], body[o + 1], body[o + 2], body[o + 3]]);
    (0..n)
        .map(|t| {
            let o = 50 * t + 12; // skip the normal
            std::array::from_fn(|v| std::array::from_fn(|k| f(o + 12 * v + 4 * k)))
        })
        .collect()
}

fn ascii(text: &str) -> std::result::Result<Vec<[[f32; 3]; 3]>, String> {
    let mut out = Vec::new();
    let mut cur: Vec<[f32; 3]> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("vertex") => {
                let xs: Vec<f32> = w
                    .map(|s| s.parse::<f32>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|_| format!("line {}: vertex needs three numbers: {line:?}", i + 1))?;
                if xs.len() != 3 || xs.iter().any(|x| !x.is_finite()) {
                    return Err(format!(
                        "line {}: vertex needs three finite numbers: {line:?}",
                        i + 1
                    ));
                }
                cur.push([xs[0], xs[1], xs[2]]);
            }
            Some("endfacet") => {
                if cur.len() != 3 {
                    return Err(format!(
                        "line {}: a facet with {} vertices (3 expected)",
                        i + 1,
                        cur.len()
                    ));
                }
                out.push([cur[0], cur[1], cur[2]]);
                cur.clear();
            }
            _ => {}
        }
    }
    if out.is_empty() {
        return Err("ASCII STL with no facets".into());
    }
    Ok(out)
}

/// An indexed mesh of a triangle soup: vertices with identical coordinates merged, then scaled.
pub fn weld(soup: &[[[f32; 3]; 3]], scale: f64) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let triangles = soup
        .iter()
        .map(|t| {
            std::array::from_fn(|v| {
                let key = t[v].map(|x| (x + 0.0).to_bits());
                *index.entry(key).or_insert_with(|| {
                    let p = t[v].map(|x| f64::from(x) * scale);
                    vertices.push(Point3::new(p[0], p[1], p[2]));
                    (vertices.len() - 1) as u32
                })
            })
        })
        .collect();
    (vertices, triangles)
}

/// The triangles of a closed mesh, wound consistently with outward normals (positive volume); an error
/// says why the mesh is not closed (an open edge, an edge of three or more triangles, a degenerate
/// triangle, an index out of range, or a non-orientable surface).
pub fn closed_oriented(
    vertices: &[Point3<f64>],
    triangles: &[[u32; 3]],
) -> std::result::Result<Vec<[u32; 3]>, String> {
    if triangles.is_empty() {
        return Err("a mesh needs triangles".into());
    }
    let n = vertices.len() as u32;
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        if tri.iter().any(|&i| i >= n) {
            return Err(format!("triangle {t} has a vertex index >= {n}"));
        }
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(format!("triangle {t} is degenerate (repeated vertex)"));
        }
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    for (e, ts) in &edges {
        if ts.len() != 2 {
            let what = if ts.len() == 1 {
                "open"
            } else {
                "non-manifold"
            };
            return Err(format!(
                "not closed: {what} edge between vertices {} and {} ({} triangles)",
                e.0,
                e.1,
                ts.len()
            ));
        }
    }
    let mut out = triangles.to_vec();
    orient(&mut out, &edges)?;
    let volume: f64 = out
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize].coords);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum();
    if volume.abs() < 1e-18 {
        return Err("the mesh encloses no volume".into());
    }
    if volume < 0.0 {
        out.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Ok(out)
}

/// Flips triangles so that each shared edge is traversed in opposite directions (breadth-first over each
/// connected part).
fn orient(
    tris: &mut [[u32; 3]],
    edges: &HashMap<(u32, u32), Vec<usize>>,
) -> std::result::Result<(), String> {
    let has = |t: &[u32; 3], a: u32, b: u32| (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b);
    let mut seen = vec![false; tris.len()];
    for start in 0..tris.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut queue = vec![start];
        while let Some(t) = queue.pop() {
            for k in 0..3 {
                let (a, b) = (tris[t][k], tris[t][(k + 1) % 3]);
                for &u in &edges[&(a.min(b), a.max(b))] {
                    if u == t {
                        continue;
                    }
                    let same = has(&tris[u], a, b);
                    if !seen[u] {
                        if same {
                            tris[u].swap(1, 2);
                        }
                        seen[u] = true;
                        queue.push(u);
                    } else if same {
                        return Err(format!("non-orientable surface at triangles {t} and {u}"));
                    }
                }
            }
        }
    }
    Ok(())
}

/// The twelve triangles of the cube whose vertex `i` has the coordinates `(i & 1, i >> 1 & 1, i >> 2 & 1)`
/// (any scale and centre), wound outwards — a test fixture.
#[cfg(test)]
pub(crate) const CUBE_TRIANGLES: [[u32; 3]; 12] = [
    [0, 2, 1],
    [1, 2, 3],
    [4, 5, 6],
    [5, 7, 6],
    [0, 1, 4],
    [1, 5, 4],
    [2, 6, 3],
    [3, 6, 7],
    [0, 4, 2],
    [2, 4, 6],
    [1, 3, 5],
    [3, 7, 5],
];

#[cfg(test)]
mod tests {
    use super::*;

    fn cube_ascii() -> String {
        let v = |i: u32| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
        let faces = CUBE_TRIANGLES;
        let mut s = String::from("solid cube\n");
        for f in faces {
            s += "facet normal 0 0 0\nouter loop\n";
            for i in f {
                let p = v(i);
                s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
            }
            s += "endloop\nendfacet\n";
        }
        s + "endsolid cube\n"
    }

    fn to_binary(soup: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b.extend((soup.len() as u32).to_le_bytes());
        for t in soup {
            b.extend([0u8; 12]);
            for p in t {
                for x in p {
                    b.extend(x.to_le_bytes());
                }
            }
            b.extend([0u8; 2]);
        }
        b
    }

    #[test]
    fn ascii_and_binary_cubes_read_closed_with_positive_volume() {
        let dir = std::env::temp_dir().join(format!("rl-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = cube_ascii();
        let soup = parse_stl(text.as_bytes()).unwrap();
        std::fs::write(dir.join("a.stl"), &text).unwrap();
        std::fs::write(dir.join("b.stl"), to_binary(&soup)).unwrap();
        for f in ["a.stl", "b.stl"] {
            let Shape::Mesh {
                vertices,
                triangles,
            } = read_stl(&dir.join(f), 0.5).unwrap()
            else {
                panic!("not a mesh")
            };
            assert_eq!((vertices.len(), triangles.len()), (8, 12), "{f}");
            let vol: f64 = triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| vertices[i as usize].coords);
                    a.dot(&b.cross(&c)) / 6.0
                })
                .sum();
            assert!((vol - 0.125).abs() < 1e-12, "{f}: volume {vol}");
        }
        // Bad files: named, with the reason.
        std::fs::write(dir.join("empty.stl"), "").unwrap();
        std::fs::write(dir.join("junk.stl"), "hello world").unwrap();
        let cut = text.find("endfacet").unwrap() + "endfacet\n".len();
        let open = format!("solid open\n{}", &text[cut..]);
        std::fs::write(dir.join("open.stl"), open).unwrap();
        for (f, want) in [
            ("missing.stl", "missing.stl"),
            ("empty.stl", "empty"),
            ("junk.stl", "not an STL"),
            ("open.stl", "open edge"),
        ] {
            let e = read_stl(&dir.join(f), 1.0).unwrap_err().to_string();
            assert!(e.contains(f) && e.contains(want), "{f}: {e}");
        }
        // A flipped triangle is re-oriented, three triangles on an edge are refused.
        let mut tris = match read_stl(&dir.join("a.stl"), 1.0).unwrap() {
            Shape::Mesh { triangles, .. } => triangles,
            _ => unreachable!(),
        };
        let verts = match read_stl(&dir.join("a.stl"), 1.0).unwrap() {
            Shape::Mesh { vertices, .. } => vertices,
            _ => unreachable!(),
        };
        tris[3].swap(0, 1);
        let fixed = closed_oriented(&verts, &tris).unwrap();
        assert_ne!(fixed[3], tris[3]);
        let mut extra = tris.clone();
        extra.push(tris[0]);
        assert!(closed_oriented(&verts, &extra)
            .unwrap_err()
            .contains("non-manifold"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
