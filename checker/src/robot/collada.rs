//! COLLADA (`.dae`) documents as one triangle mesh in metres, Z up.
//!
//! `mesh-loader` parses the geometry (sources, vertex inputs, triangles and polygons). The
//! scene graph is walked here, because mesh-loader 0.1 places each geometry once (with the
//! transform of one of its instances), skips `<instance_node>`, puts geometry no scene
//! instances at the origin and ignores `<up_axis>`. So the document is handed to mesh-loader
//! without its scenes (every geometry comes back in its own coordinates), and the triangles
//! are placed here:
//!
//! - the visual scene named by `<scene><instance_visual_scene>` is walked from its root nodes;
//!   each node's transform is the product of its `<matrix>`, `<translate>`, `<rotate>` and
//!   `<scale>` elements in document order; `<instance_geometry>` places a geometry (once per
//!   instance), `<instance_node>` walks the node it names (depth at most [`MAX_DEPTH`]);
//! - the result is scaled by `<asset><unit meter>` (default 1) and turned from the document's
//!   `<up_axis>` to Z up, each axis to the one of the same meaning (right, up, in) in the
//!   specification's tables: `Y_UP` (the default) `(x, y, z) → (x, −z, y)`, `X_UP`
//!   `(x, y, z) → (−y, −z, x)`.
//!
//! Refused with a reason: a document without a visual scene (nothing is placed), skinned or
//! morphed geometry (`<instance_controller>`), `<lookat>` and `<skew>` transforms, a
//! projective matrix, an instance of a geometry the parser did not read, and nesting deeper
//! than [`MAX_DEPTH`] (a cycle of `<instance_node>`s).

use std::collections::HashMap;

use nalgebra::{Matrix4, Point3, Rotation3, Unit, Vector3};
use roxmltree::{Document, Node};

use crate::geometry::TriMesh;

/// Deepest node nesting followed (instanced nodes included).
pub(super) const MAX_DEPTH: usize = 64;

/// One geometry placed by the scene: its id and the document-from-geometry transform.
struct Instance<'a> {
    geometry: &'a str,
    transform: Matrix4<f64>,
}

/// Reads a COLLADA document into one mesh in metres, Z up.
pub(crate) fn read(bytes: &[u8]) -> Result<TriMesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))?;
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let doc =
        Document::parse_with_options(text, options).map_err(|e| format!("invalid XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "COLLADA" {
        return Err("the root element is not <COLLADA>".into());
    }
    let (unit, up) = asset(root)?;
    // Ids are unique in a valid document. Should one repeat, the first element keeps it for
    // the scene graph; a repeated geometry id is refused (the geometry parser keeps the last).
    let mut by_id: HashMap<&str, Node> = HashMap::new();
    for n in doc.descendants() {
        if let Some(id) = n.attribute("id") {
            if n.has_tag_name("geometry")
                && by_id.get(id).is_some_and(|g| g.has_tag_name("geometry"))
            {
                return Err(format!("two <geometry> elements have the id '{id}'"));
            }
            by_id.entry(id).or_insert(n);
        }
    }
    let scene = child(root, "scene")
        .and_then(|s| child(s, "instance_visual_scene"))
        .ok_or("no <scene> with an <instance_visual_scene>: the document places no geometry")?;
    let visual = target(&by_id, scene, "visual_scene")?;
    let mut instances = Vec::new();
    for node in visual.children().filter(|n| n.has_tag_name("node")) {
        walk(node, &Matrix4::identity(), 0, &by_id, &mut instances)?;
    }
    // The geometry, each in its own coordinates: the document without scenes and nodes.
    let trimmed = without_scenes(text, root);
    let scene = std::panic::catch_unwind(|| mesh_loader::collada::from_str(&trimmed))
        .map_err(|_| "the COLLADA geometry parser failed on this document".to_string())?
        .map_err(|e| format!("invalid COLLADA geometry: {e}"))?;
    let meshes: HashMap<&str, &mesh_loader::Mesh> =
        scene.meshes.iter().map(|m| (m.name.as_str(), m)).collect();
    let world = up * Matrix4::new_scaling(unit);
    let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
    for inst in &instances {
        let mesh = meshes.get(inst.geometry).ok_or_else(|| {
            format!(
                "<instance_geometry url=\"#{}\">: no triangle mesh of that id was read",
                inst.geometry
            )
        })?;
        let m = world * inst.transform;
        // Shared corners once per instance (mesh-loader repeats them per triangle).
        let mut index: HashMap<[u32; 3], u32> = HashMap::new();
        let mut corner = |v: [f32; 3]| -> Result<u32, String> {
            let key = v.map(f32::to_bits);
            if let Some(&i) = index.get(&key) {
                return Ok(i);
            }
            let p = m.transform_point(&Point3::new(
                f64::from(v[0]),
                f64::from(v[1]),
                f64::from(v[2]),
            ));
            let i = u32::try_from(vertices.len()).map_err(|_| "too many vertices".to_string())?;
            vertices.push(p);
            index.insert(key, i);
            Ok(i)
        };
        for f in &mesh.faces {
            let mut t = [0u32; 3];
            for (slot, &k) in t.iter_mut().zip(f) {
                let v = *mesh.vertices.get(k as usize).ok_or_else(|| {
                    format!(
                        "geometry '{}': a triangle index is out of range",
                        inst.geometry
                    )
                })?;
                *slot = corner(v)?;
            }
            triangles.push(t);
        }
    }
    Ok(TriMesh {
        vertices,
        triangles,
    })
}

/// `<asset>`: metres per unit and the up-axis rotation to Z up.
fn asset(root: Node) -> Result<(f64, Matrix4<f64>), String> {
    let asset = child(root, "asset");
    let unit = match asset
        .and_then(|a| child(a, "unit"))
        .and_then(|u| u.attribute("meter"))
    {
        None => 1.0,
        Some(s) => match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => v,
            _ => return Err(format!("<unit meter=\"{s}\">: not a positive number")),
        },
    };
    let axis = asset
        .and_then(|a| child(a, "up_axis"))
        .and_then(|u| u.text())
        .map_or("Y_UP", str::trim);
    #[rustfmt::skip]
    let rotation = match axis {
        "Z_UP" => Matrix4::identity(),
        "Y_UP" => Matrix4::new(
            1.0, 0.0, 0.0, 0.0,
            0.0, 0.0, -1.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
        ),
        "X_UP" => Matrix4::new(
            0.0, -1.0, 0.0, 0.0,
            0.0, 0.0, -1.0, 0.0,
            1.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
        ),
        other => return Err(format!("<up_axis>{other}</up_axis>: not X_UP, Y_UP or Z_UP")),
    };
    Ok((unit, rotation))
}

/// The first child element of `node` named `name`.
fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|n| n.has_tag_name(name))
}

/// The element a `url="#id"` attribute of `at` names, which must be a `<kind>`.
fn target<'a, 'i>(
    by_id: &HashMap<&str, Node<'a, 'i>>,
    at: Node<'a, 'i>,
    kind: &str,
) -> Result<Node<'a, 'i>, String> {
    let tag = at.tag_name().name();
    let url = at
        .attribute("url")
        .ok_or_else(|| format!("<{tag}> without a url"))?;
    let id = url.strip_prefix('#').ok_or_else(|| {
        format!("<{tag} url=\"{url}\">: only references inside the document are supported")
    })?;
    by_id
        .get(id)
        .copied()
        .filter(|n| n.has_tag_name(kind))
        .ok_or_else(|| format!("<{tag} url=\"{url}\">: no <{kind}> with that id"))
}

/// Walks `node` under `parent` (document-from-parent), collecting its geometry instances.
fn walk<'a>(
    node: Node<'a, '_>,
    parent: &Matrix4<f64>,
    depth: usize,
    by_id: &HashMap<&str, Node<'a, '_>>,
    out: &mut Vec<Instance<'a>>,
) -> Result<(), String> {
    if depth >= MAX_DEPTH {
        return Err(format!(
            "nodes nested deeper than {MAX_DEPTH} (a cycle of <instance_node>?)"
        ));
    }
    let mut transform = *parent;
    for c in node.children().filter(Node::is_element) {
        let local = match c.tag_name().name() {
            "matrix" => {
                let v = numbers(c, 16)?;
                let m = Matrix4::from_row_slice(&v);
                if (m.row(3) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).norm() > 1e-9 {
                    return Err("<matrix>: a projective transform is not supported".into());
                }
                m
            }
            "translate" => {
                let v = numbers(c, 3)?;
                Matrix4::new_translation(&Vector3::new(v[0], v[1], v[2]))
            }
            "rotate" => {
                let v = numbers(c, 4)?;
                let axis = Vector3::new(v[0], v[1], v[2]);
                if axis.norm() == 0.0 {
                    return Err("<rotate>: the axis is zero".into());
                }
                Rotation3::from_axis_angle(&Unit::new_normalize(axis), v[3].to_radians())
                    .to_homogeneous()
            }
            "scale" => {
                let v = numbers(c, 3)?;
                Matrix4::new_nonuniform_scaling(&Vector3::new(v[0], v[1], v[2]))
            }
            "lookat" | "skew" => {
                return Err(format!(
                    "<{}> transforms are not supported",
                    c.tag_name().name()
                ));
            }
            _ => continue,
        };
        transform *= local;
    }
    for c in node.children().filter(Node::is_element) {
        match c.tag_name().name() {
            "instance_geometry" => {
                let g = target(by_id, c, "geometry")?;
                let id = g.attribute("id").unwrap_or_default();
                out.push(Instance {
                    geometry: id,
                    transform,
                });
            }
            "instance_node" => {
                walk(target(by_id, c, "node")?, &transform, depth + 1, by_id, out)?;
            }
            "node" => walk(c, &transform, depth + 1, by_id, out)?,
            "instance_controller" => {
                return Err(
                    "skinned or morphed geometry (<instance_controller>) is not supported".into(),
                );
            }
            _ => {}
        }
    }
    Ok(())
}

/// Exactly `n` finite numbers in the text of `node`.
fn numbers(node: Node, n: usize) -> Result<Vec<f64>, String> {
    let tag = node.tag_name().name();
    let v: Vec<f64> = node
        .text()
        .unwrap_or("")
        .split_ascii_whitespace()
        .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("<{tag}>: not a list of numbers"))?;
    if v.len() != n {
        return Err(format!("<{tag}>: {} numbers, expected {n}", v.len()));
    }
    Ok(v)
}

/// `text` without the root's `<scene>`, `<library_visual_scenes>` and `<library_nodes>`.
fn without_scenes(text: &str, root: Node) -> String {
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for c in root.children().filter(|c| {
        c.has_tag_name("scene")
            || c.has_tag_name("library_visual_scenes")
            || c.has_tag_name("library_nodes")
    }) {
        let r = c.range();
        out.push_str(&text[at..r.start]);
        at = r.end;
    }
    out.push_str(&text[at..]);
    out
}

#[cfg(test)]
#[path = "collada_tests.rs"]
mod tests;
