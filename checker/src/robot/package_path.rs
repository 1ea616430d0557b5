//! Resolution of mesh URIs (`package://`, `file://`, plain paths) to files.
//!
//! `package://pkg/rest` is looked up in the caller's package folders first; failing that, in
//! the folders above the URDF: for each ancestor `A` of the URDF's folder (itself included),
//! `A/pkg/rest`, and `A/rest` when `A` itself is called `pkg`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a URI could not be resolved: the path to report and the reason.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Unresolved {
    /// The resolved path, or the URI itself when no candidate exists.
    pub path: PathBuf,
    /// What went wrong.
    pub reason: String,
}

/// Resolves `uri` to an existing file; `urdf_dir` is the folder of the URDF.
pub(crate) fn resolve(
    uri: &str,
    urdf_dir: &Path,
    package_dirs: &BTreeMap<String, PathBuf>,
) -> Result<PathBuf, Unresolved> {
    if let Some(rest) = uri.strip_prefix("package://") {
        return resolve_package(uri, rest, urdf_dir, package_dirs);
    }
    let path = if let Some(rest) = uri.strip_prefix("file://") {
        urdf_dir.join(rest)
    } else if uri.contains("://") {
        return Err(Unresolved {
            path: PathBuf::from(uri),
            reason: "unsupported URI scheme (use package://, file:// or a path)".into(),
        });
    } else {
        urdf_dir.join(uri)
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(Unresolved {
            path,
            reason: "file not found".into(),
        })
    }
}

fn resolve_package(
    uri: &str,
    rest: &str,
    urdf_dir: &Path,
    package_dirs: &BTreeMap<String, PathBuf>,
) -> Result<PathBuf, Unresolved> {
    let (pkg, rel) = match rest.split_once('/') {
        Some((pkg, rel)) if !pkg.is_empty() && !rel.is_empty() => (pkg, rel),
        _ => {
            return Err(Unresolved {
                path: PathBuf::from(uri),
                reason: "package URI must look like package://name/path".into(),
            });
        }
    };
    if let Some(dir) = package_dirs.get(pkg) {
        let candidate = dir.join(rel);
        if candidate.is_file() {
            return Ok(candidate);
        }
    }
    let start = std::path::absolute(urdf_dir).unwrap_or_else(|_| urdf_dir.to_path_buf());
    for ancestor in start.ancestors() {
        let candidate = ancestor.join(pkg).join(rel);
        if candidate.is_file() {
            return Ok(candidate);
        }
        if ancestor.file_name().is_some_and(|n| n == pkg) {
            let candidate = ancestor.join(rel);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
    }
    let given = match package_dirs.get(pkg) {
        Some(dir) => format!("not in package folder {}", dir.display()),
        None => format!("package '{pkg}' has no folder in the load options"),
    };
    Err(Unresolved {
        path: PathBuf::from(uri),
        reason: format!("{given}, nor found above {}", start.display()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touch(p: &Path) {
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, b"x").unwrap();
    }

    #[test]
    fn resolves_every_uri_form() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path();
        let urdf_dir = root.join("ws/src/my_robot/urdf");
        std::fs::create_dir_all(&urdf_dir).unwrap();
        touch(&urdf_dir.join("meshes/a.stl"));
        touch(&root.join("ws/src/my_robot/meshes/b.stl"));
        touch(&root.join("ws/src/other_pkg/meshes/c.stl"));
        touch(&root.join("elsewhere/d.stl"));
        let none = BTreeMap::new();

        assert_eq!(
            resolve("meshes/a.stl", &urdf_dir, &none),
            Ok(urdf_dir.join("meshes/a.stl"))
        );
        let abs = root.join("elsewhere/d.stl");
        let file_uri = format!("file://{}", abs.display());
        assert_eq!(resolve(&file_uri, &urdf_dir, &none), Ok(abs.clone()));
        // Upward search: an ancestor named like the package, and a sibling package folder.
        let b = resolve("package://my_robot/meshes/b.stl", &urdf_dir, &none).unwrap();
        assert_eq!(b, root.join("ws/src/my_robot/meshes/b.stl"));
        let c = resolve("package://other_pkg/meshes/c.stl", &urdf_dir, &none).unwrap();
        assert_eq!(c, root.join("ws/src/other_pkg/meshes/c.stl"));
        // Explicit package folder wins.
        let dirs = BTreeMap::from([("tools".to_string(), root.join("elsewhere"))]);
        assert_eq!(resolve("package://tools/d.stl", &urdf_dir, &dirs), Ok(abs));

        let missing = resolve("package://nope/x.stl", &urdf_dir, &none).unwrap_err();
        assert_eq!(missing.path, PathBuf::from("package://nope/x.stl"));
        assert!(missing.reason.contains("nope"));
        let missing = resolve("meshes/zz.stl", &urdf_dir, &none).unwrap_err();
        assert_eq!(missing.path, urdf_dir.join("meshes/zz.stl"));
        assert!(resolve("http://x/y.stl", &urdf_dir, &none).is_err());
        assert!(resolve("package://only", &urdf_dir, &none).is_err());
    }
}
