//! Mesh files: STL (binary and ASCII), Wavefront OBJ and COLLADA, read with `mesh-loader`,
//! scaled, cached by resolved path. COLLADA scenes are placed by [`super::collada`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Point3;

use crate::geometry::TriMesh;
use crate::{CheckerError, Result};

/// A mesh file format the loader reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// Wavefront OBJ (all objects merged, polygons triangulated).
    Obj,
    /// COLLADA: every geometry instance of the visual scene, in metres, Z up.
    Collada,
}

impl MeshFormat {
    /// The format of a file name or URI by its extension (case-insensitive), if supported.
    pub(super) fn of(name: &str) -> Option<MeshFormat> {
        let ext = Path::new(name).extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("stl") {
            Some(MeshFormat::Stl)
        } else if ext.eq_ignore_ascii_case("obj") {
            Some(MeshFormat::Obj)
        } else if ext.eq_ignore_ascii_case("dae") {
            Some(MeshFormat::Collada)
        } else {
            None
        }
    }
}

/// Meshes loaded so far: unscaled by path, and scaled by path and scale.
#[derive(Debug, Default)]
pub(crate) struct MeshCache {
    raw: HashMap<PathBuf, Arc<TriMesh>>,
    scaled: HashMap<(PathBuf, [u64; 3]), Arc<TriMesh>>,
}

impl MeshCache {
    /// The mesh at `path` with `scale` applied to its vertices; each file is read once.
    /// `link` and `element` name the referencing element in errors.
    pub(super) fn load(
        &mut self,
        path: &Path,
        format: MeshFormat,
        scale: [f64; 3],
        link: &str,
        element: &str,
    ) -> Result<Arc<TriMesh>> {
        let raw = match self.raw.get(path) {
            Some(m) => Arc::clone(m),
            None => {
                let mesh = read_mesh(path, format).map_err(|reason| CheckerError::Mesh {
                    link: link.to_string(),
                    element: element.to_string(),
                    path: path.to_path_buf(),
                    reason,
                })?;
                let mesh = Arc::new(mesh);
                self.raw.insert(path.to_path_buf(), Arc::clone(&mesh));
                mesh
            }
        };
        if raw.vertices.is_empty() || raw.triangles.is_empty() {
            return Err(CheckerError::UnsupportedGeometry {
                link: link.to_string(),
                element: element.to_string(),
                reason: format!("mesh {} has no triangles", path.display()),
            });
        }
        if scale == [1.0; 3] {
            return Ok(raw);
        }
        let key = (path.to_path_buf(), scale.map(f64::to_bits));
        if let Some(m) = self.scaled.get(&key) {
            return Ok(Arc::clone(m));
        }
        let scaled = Arc::new(TriMesh {
            vertices: raw
                .vertices
                .iter()
                .map(|p| Point3::new(p.x * scale[0], p.y * scale[1], p.z * scale[2]))
                .collect(),
            triangles: raw.triangles.clone(),
        });
        self.scaled.insert(key, Arc::clone(&scaled));
        Ok(scaled)
    }
}

/// Reads a mesh file; the error is a human-readable reason.
fn read_mesh(path: &Path, format: MeshFormat) -> std::result::Result<TriMesh, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    match format {
        MeshFormat::Stl => {
            merged(mesh_loader::stl::from_slice(&bytes).map_err(|e| format!("invalid STL: {e}"))?)
        }
        MeshFormat::Obj => {
            // Materials are not needed: no .mtl file is opened.
            let no_materials = |_: &Path| -> std::io::Result<Vec<u8>> {
                Err(std::io::Error::other("materials are not read"))
            };
            merged(
                mesh_loader::obj::from_slice(&bytes, Some(path), no_materials)
                    .map_err(|e| format!("invalid OBJ: {e}"))?,
            )
        }
        MeshFormat::Collada => super::collada::read(&bytes),
    }
}

/// All meshes of `scene` as one, corners shared where their coordinates are equal.
fn merged(scene: mesh_loader::Scene) -> std::result::Result<TriMesh, String> {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    for mesh in &scene.meshes {
        for f in &mesh.faces {
            let mut t = [0u32; 3];
            for (slot, &k) in t.iter_mut().zip(f) {
                let v = *mesh
                    .vertices
                    .get(k as usize)
                    .ok_or("a triangle index is out of range")?;
                let key = v.map(f32::to_bits);
                *slot = match index.get(&key) {
                    Some(&i) => i,
                    None => {
                        let i = u32::try_from(vertices.len()).map_err(|_| "too many vertices")?;
                        vertices.push(Point3::new(
                            f64::from(v[0]),
                            f64::from(v[1]),
                            f64::from(v[2]),
                        ));
                        index.insert(key, i);
                        i
                    }
                };
            }
            triangles.push(t);
        }
    }
    Ok(TriMesh {
        vertices,
        triangles,
    })
}

#[cfg(test)]
pub(crate) mod test_files {
    //! Writers for the unit-cube mesh fixtures.
    use std::path::Path;

    use nalgebra::Point3;

    use crate::geometry::{BOX_FACES, box_corners, box_triangles};

    /// The unit cube `[-0.5, 0.5]^3`'s corners.
    fn cube() -> (Point3<f64>, Point3<f64>) {
        (Point3::new(-0.5, -0.5, -0.5), Point3::new(0.5, 0.5, 0.5))
    }

    /// The 12 triangles of the unit cube.
    pub(crate) fn cube_triangles() -> Vec<[[f32; 3]; 3]> {
        let (lo, hi) = cube();
        box_triangles(lo, hi)
            .iter()
            .map(|t| t.map(|p| [p.x as f32, p.y as f32, p.z as f32]))
            .collect()
    }

    /// Writes the cube as binary STL (80-byte header, count, 50 bytes per triangle).
    pub(crate) fn write_binary_stl(path: &Path) {
        let tris = cube_triangles();
        let mut bytes = vec![0u8; 80];
        bytes.extend((tris.len() as u32).to_le_bytes());
        for t in tris {
            bytes.extend([0u8; 12]);
            for v in t {
                for c in v {
                    bytes.extend(c.to_le_bytes());
                }
            }
            bytes.extend([0u8; 2]);
        }
        std::fs::write(path, bytes).unwrap();
    }

    /// Writes the cube as ASCII STL.
    pub(crate) fn write_ascii_stl(path: &Path) {
        let mut s = String::from("solid cube\n");
        for t in cube_triangles() {
            s.push_str("  facet normal 0 0 0\n    outer loop\n");
            for v in t {
                s.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
            }
            s.push_str("    endloop\n  endfacet\n");
        }
        s.push_str("endsolid cube\n");
        std::fs::write(path, s).unwrap();
    }

    /// Writes the cube as OBJ with quad faces, split into two objects.
    pub(crate) fn write_obj(path: &Path) {
        let mut s = String::new();
        let (lo, hi) = cube();
        for v in box_corners(lo, hi) {
            s.push_str(&format!("v {} {} {}\n", v.x, v.y, v.z));
        }
        for (i, q) in BOX_FACES.iter().enumerate() {
            if i % 3 == 0 {
                s.push_str(&format!("o part{i}\n"));
            }
            s.push_str(&format!(
                "f {} {} {} {}\n",
                q[0] + 1,
                q[1] + 1,
                q[2] + 1,
                q[3] + 1
            ));
        }
        std::fs::write(path, s).unwrap();
    }
}

#[cfg(test)]
mod tests {
    use super::test_files::*;
    use super::*;

    fn extent(m: &TriMesh) -> [f64; 3] {
        std::array::from_fn(|k| {
            let hi = m.vertices.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
            let lo = m.vertices.iter().map(|p| p[k]).fold(f64::MAX, f64::min);
            hi - lo
        })
    }

    #[test]
    fn reads_binary_ascii_stl_and_obj_and_scales() {
        let tmp = tempfile::tempdir().unwrap();
        let (b, a, o) = (
            tmp.path().join("b.stl"),
            tmp.path().join("a.STL"),
            tmp.path().join("c.obj"),
        );
        write_binary_stl(&b);
        write_ascii_stl(&a);
        write_obj(&o);
        let mut cache = MeshCache::default();
        for (p, f) in [
            (&b, MeshFormat::Stl),
            (&a, MeshFormat::Stl),
            (&o, MeshFormat::Obj),
        ] {
            let m = cache.load(p, f, [1.0; 3], "l", "visual[0]").unwrap();
            assert_eq!(m.triangles.len(), 12, "{}", p.display());
            assert_eq!(m.vertices.len(), 8, "shared corners once");
            assert_eq!(extent(&m), [1.0; 3]);
            let s = cache.load(p, f, [2.0, 1.0, 0.5], "l", "visual[0]").unwrap();
            assert_eq!(extent(&s), [2.0, 1.0, 0.5]);
            let again = cache.load(p, f, [2.0, 1.0, 0.5], "l", "visual[1]").unwrap();
            assert!(Arc::ptr_eq(&s, &again));
        }
        assert_eq!(MeshFormat::of("x.OBJ"), Some(MeshFormat::Obj));
        assert_eq!(
            MeshFormat::of("package://p/x.DAE"),
            Some(MeshFormat::Collada)
        );
        assert_eq!(MeshFormat::of("package://p/x.ply"), None);
    }

    #[test]
    fn unreadable_and_empty_meshes_are_errors() {
        let tmp = tempfile::tempdir().unwrap();
        let mut cache = MeshCache::default();
        let missing = tmp.path().join("missing.stl");
        match cache.load(&missing, MeshFormat::Stl, [1.0; 3], "l", "visual[0]") {
            Err(CheckerError::Mesh {
                link,
                element,
                path,
                ..
            }) => {
                assert_eq!(
                    (link.as_str(), element.as_str(), path),
                    ("l", "visual[0]", missing)
                );
            }
            other => panic!("{other:?}"),
        }
        let empty = tmp.path().join("empty.obj");
        std::fs::write(&empty, "# nothing\n").unwrap();
        match cache.load(&empty, MeshFormat::Obj, [1.0; 3], "l", "collision[2]") {
            Err(CheckerError::UnsupportedGeometry { link, element, .. }) => {
                assert_eq!((link.as_str(), element.as_str()), ("l", "collision[2]"));
            }
            other => panic!("{other:?}"),
        }
    }
}
