//! Mesh file names of URDF files: `package://PKG/rest` is looked up as `DIR/PKG/rest` for each folder of
//! the package path (the user's list first, then `ROS_PACKAGE_PATH`, `:`-separated, as ROS 1 does; a folder
//! that is itself the package `PKG` also matches), `file:///abs` and `file://rel` as files, and anything
//! else relative to the URDF file's folder. A file must exist to count as resolved.

use std::path::{Path, PathBuf};

/// The folders `package://` names are resolved against.
#[derive(Debug, Clone)]
pub(crate) struct PackagePath {
    dirs: Vec<PathBuf>,
}

impl PackagePath {
    /// The user's folders, then those of `ROS_PACKAGE_PATH` when it is set.
    pub(crate) fn new(user: &[PathBuf]) -> PackagePath {
        let mut dirs = user.to_vec();
        if let Some(env) = std::env::var_os("ROS_PACKAGE_PATH") {
            dirs.extend(std::env::split_paths(&env).filter(|p| !p.as_os_str().is_empty()));
        }
        PackagePath { dirs }
    }

    fn find(&self, package: &str, rest: &str) -> Option<PathBuf> {
        self.dirs.iter().find_map(|d| {
            let inside = d.join(package).join(rest);
            let is_pkg = d.file_name().is_some_and(|n| n == package);
            let own = d.join(rest);
            if inside.is_file() {
                Some(inside)
            } else if is_pkg && own.is_file() {
                Some(own)
            } else {
                None
            }
        })
    }
}

/// The existing file `uri` names, or why there is none (one clause, for the caller's message).
pub(crate) fn resolve_mesh(
    uri: &str,
    urdf_dir: &Path,
    packages: &PackagePath,
) -> Result<PathBuf, String> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let Some((package, file)) = rest.split_once('/') else {
            return Err("a package:// name needs package://PKG/path".into());
        };
        return packages.find(package, file).ok_or_else(|| {
            if packages.dirs.is_empty() {
                format!("package {package} not found: no package_path given and ROS_PACKAGE_PATH not set")
            } else {
                format!(
                    "{file} of package {package} not found in the package path ({})",
                    packages.dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
                )
            }
        });
    }
    let path = match uri.strip_prefix("file://") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(uri),
    };
    let path = if path.is_absolute() {
        path
    } else {
        urdf_dir.join(path)
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!("mesh file {} not found", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_relative_and_file_names() {
        let dir = std::env::temp_dir().join(format!("racingline-paths-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
        std::fs::write(dir.join("pkg/meshes/a.stl"), b"x").unwrap();
        let pp = PackagePath {
            dirs: vec![dir.clone()],
        };
        assert_eq!(
            resolve_mesh("package://pkg/meshes/a.stl", &dir, &pp).unwrap(),
            dir.join("pkg/meshes/a.stl")
        );
        let own = PackagePath {
            dirs: vec![dir.join("pkg")],
        };
        assert!(resolve_mesh("package://pkg/meshes/a.stl", &dir, &own).is_ok());
        assert!(resolve_mesh("pkg/meshes/a.stl", &dir, &pp).is_ok());
        let abs = format!("file://{}", dir.join("pkg/meshes/a.stl").display());
        assert!(resolve_mesh(&abs, Path::new("/"), &pp).is_ok());
        let e = resolve_mesh("package://other/a.stl", &dir, &pp).unwrap_err();
        assert!(
            e.contains("package other") || e.contains("of package other"),
            "{e}"
        );
        let e =
            resolve_mesh("package://pkg/b.stl", &dir, &PackagePath { dirs: vec![] }).unwrap_err();
        assert!(e.contains("no package_path given"), "{e}");
        let e = resolve_mesh("missing.stl", &dir, &pp).unwrap_err();
        assert!(
            e.starts_with("mesh file ") && e.ends_with("not found"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
