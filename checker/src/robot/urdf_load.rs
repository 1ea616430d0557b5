//! URDF → [`RobotModel`]: structure checks, joints, the configuration, and geometry.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::mesh_load::{MeshCache, MeshFormat};
use super::model::{
    GeometrySource, Joint, JointKind, JointLimits, Link, LoadOptions, Mimic, RobotModel, ValueRule,
};
use super::package_path;
use crate::geometry::{PlacedShape, Shape};
use crate::{CheckerError, Result};

impl RobotModel {
    /// Loads a URDF file; relative mesh paths are relative to the file's folder.
    pub fn from_urdf_file(path: &Path, opts: &LoadOptions) -> Result<Self> {
        let xml = std::fs::read_to_string(path).map_err(|source| CheckerError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        build(&xml, path, dir, opts)
    }

    /// Loads a URDF document held in memory; relative mesh paths are relative to `base_dir`
    /// (which also starts the upward `package://` search). Errors name the file `<string>`.
    pub fn from_urdf_str(xml: &str, base_dir: &Path, opts: &LoadOptions) -> Result<Self> {
        build(xml, Path::new("<string>"), base_dir, opts)
    }
}

fn build(xml: &str, path: &Path, dir: &Path, opts: &LoadOptions) -> Result<RobotModel> {
    let urdf = urdf_rs::read_from_string(xml).map_err(|e| CheckerError::UrdfParse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let structure = |what: String| CheckerError::UrdfStructure {
        path: path.to_path_buf(),
        what,
    };

    let order = topological_order(&urdf, &structure)?;
    // URDF link index → model link index.
    let mut new_index = vec![0; urdf.links.len()];
    for (i, &u) in order.iter().enumerate() {
        new_index[u] = i;
    }
    let link_by_name: HashMap<&str, usize> = urdf
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), new_index[i]))
        .collect();
    let mut joints = Vec::with_capacity(urdf.joints.len());
    for j in &urdf.joints {
        joints.push(convert_joint(j, path, &link_by_name, &structure)?);
    }
    resolve_mimics(&urdf, &mut joints, &structure)?;
    let (active, rules) = configuration(&joints, opts, &structure)?;

    let mut links: Vec<Link> = order
        .iter()
        .map(|&u| Link {
            name: urdf.links[u].name.clone(),
            parent_joint: None,
            visual: Vec::new(),
            collision: Vec::new(),
        })
        .collect();
    for (ji, j) in joints.iter().enumerate() {
        links[j.child_link].parent_joint = Some(ji);
    }
    let mut cache = MeshCache::default();
    let loaded = match opts.geometry {
        None => [true, true],
        Some(GeometrySource::Visual) => [true, false],
        Some(GeometrySource::Collision) => [false, true],
    };
    let mut declared = Vec::with_capacity(links.len());
    for (link, &u) in links.iter_mut().zip(&order) {
        let l = &urdf.links[u];
        declared.push([l.visual.len(), l.collision.len()]);
        for (i, v) in l.visual.iter().enumerate().filter(|_| loaded[0]) {
            let element = format!("visual[{i}]");
            let placed = convert_geometry(
                &link.name,
                &element,
                &v.geometry,
                &v.origin,
                dir,
                opts,
                &mut cache,
            )?;
            link.visual.push(placed);
        }
        for (i, c) in l.collision.iter().enumerate().filter(|_| loaded[1]) {
            let element = format!("collision[{i}]");
            let placed = convert_geometry(
                &link.name,
                &element,
                &c.geometry,
                &c.origin,
                dir,
                opts,
                &mut cache,
            )?;
            link.collision.push(placed);
        }
    }
    Ok(RobotModel {
        name: urdf.name.clone(),
        links,
        joints,
        active,
        rules,
        base: opts.base,
        loaded,
        declared,
    })
}

/// URDF link indices, root first, each link after its parent (breadth-first, document order).
fn topological_order(
    urdf: &urdf_rs::Robot,
    structure: &impl Fn(String) -> CheckerError,
) -> Result<Vec<usize>> {
    if urdf.links.is_empty() {
        return Err(structure("the robot has no links".into()));
    }
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (i, l) in urdf.links.iter().enumerate() {
        if by_name.insert(l.name.as_str(), i).is_some() {
            return Err(structure(format!("link '{}' is defined twice", l.name)));
        }
    }
    let mut joint_names = std::collections::HashSet::new();
    let mut parent: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    for (ji, j) in urdf.joints.iter().enumerate() {
        if !joint_names.insert(j.name.as_str()) {
            return Err(structure(format!("joint '{}' is defined twice", j.name)));
        }
        let find = |role: &str, name: &str| {
            by_name.get(name).copied().ok_or_else(|| {
                structure(format!(
                    "joint '{}': {role} link '{name}' does not exist",
                    j.name
                ))
            })
        };
        let p = find("parent", &j.parent.link)?;
        let c = find("child", &j.child.link)?;
        if let Some(other) = parent[c] {
            return Err(structure(format!(
                "link '{}' has two parent joints, '{}' and '{}'",
                j.child.link, urdf.joints[other].name, j.name
            )));
        }
        parent[c] = Some(ji);
        children[p].push(c);
    }
    let roots: Vec<usize> = (0..urdf.links.len())
        .filter(|&i| parent[i].is_none())
        .collect();
    let names = |ids: &[usize]| {
        ids.iter()
            .map(|&i| format!("'{}'", urdf.links[i].name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let root = match roots.as_slice() {
        [root] => *root,
        [] => return Err(structure("no root link: the joints form a cycle".into())),
        many => {
            return Err(structure(format!(
                "{} root links ({}); a robot needs exactly one",
                many.len(),
                names(many)
            )));
        }
    };
    let mut order = vec![root];
    let mut next = 0;
    while next < order.len() {
        order.extend(children[order[next]].iter().copied());
        next += 1;
    }
    if order.len() < urdf.links.len() {
        let mut reached = vec![false; urdf.links.len()];
        order.iter().for_each(|&i| reached[i] = true);
        let cut: Vec<usize> = (0..urdf.links.len()).filter(|&i| !reached[i]).collect();
        return Err(structure(format!(
            "the joints form a cycle through links {}",
            names(&cut)
        )));
    }
    Ok(order)
}

/// A URDF pose as an isometry; `what` names the element in the error.
fn pose_iso(p: &urdf_rs::Pose, what: &str) -> Result<Isometry3<f64>> {
    if !p.xyz.iter().chain(p.rpy.iter()).all(|v| v.is_finite()) {
        return Err(CheckerError::InvalidParameter {
            what: format!("{what} origin"),
            value: format!("xyz {:?} rpy {:?}", p.xyz.0, p.rpy.0),
            reason: "must be finite".into(),
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    ))
}

fn convert_joint(
    j: &urdf_rs::Joint,
    path: &Path,
    link_by_name: &HashMap<&str, usize>,
    structure: &impl Fn(String) -> CheckerError,
) -> Result<Joint> {
    use urdf_rs::JointType as T;
    let kind = match j.joint_type {
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Fixed => JointKind::Fixed,
        T::Floating | T::Planar | T::Spherical => {
            return Err(CheckerError::UnsupportedJoint {
                path: path.to_path_buf(),
                joint: j.name.clone(),
                kind: format!("{:?}", j.joint_type).to_lowercase(),
            });
        }
    };
    let origin = pose_iso(&j.origin, &format!("joint '{}'", j.name))?;
    let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
    let axis = match Unit::try_new(a, 1e-12) {
        Some(axis) if a.iter().all(|c| c.is_finite()) => axis,
        _ if !kind.is_movable() => Vector3::x_axis(),
        _ => {
            return Err(structure(format!(
                "joint '{}': axis {:?} is zero or not finite",
                j.name, j.axis.xyz.0
            )));
        }
    };
    let l = &j.limit;
    let limits = match kind {
        JointKind::Continuous => JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: l.velocity,
            effort: l.effort,
        },
        JointKind::Fixed => JointLimits {
            lower: 0.0,
            upper: 0.0,
            velocity: 0.0,
            effort: 0.0,
        },
        JointKind::Revolute | JointKind::Prismatic => {
            // urdf-rs fills a missing <limit> with zeros; URDF requires the element (with
            // effort and velocity) for these joints, and limits [0, 0] would freeze the joint.
            if l.lower == 0.0 && l.upper == 0.0 && l.effort == 0.0 && l.velocity == 0.0 {
                return Err(structure(format!(
                    "joint '{}' ({}) has no <limit> (or one whose lower, upper, effort and velocity are all 0); URDF requires one",
                    j.name,
                    if kind == JointKind::Revolute {
                        "revolute"
                    } else {
                        "prismatic"
                    }
                )));
            }
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(structure(format!(
                    "joint '{}': lower limit {} is above upper limit {}",
                    j.name, l.lower, l.upper
                )));
            }
            if kind == JointKind::Prismatic && !(l.lower.is_finite() && l.upper.is_finite()) {
                return Err(structure(format!(
                    "joint '{}': a prismatic joint needs finite limits, got [{}, {}]",
                    j.name, l.lower, l.upper
                )));
            }
            JointLimits {
                lower: l.lower,
                upper: l.upper,
                velocity: l.velocity,
                effort: l.effort,
            }
        }
    };
    // Both links exist: `topological_order` checked them.
    let link = |name: &str| link_by_name.get(name).copied().unwrap_or(0);
    Ok(Joint {
        name: j.name.clone(),
        kind,
        parent_link: link(&j.parent.link),
        child_link: link(&j.child.link),
        origin,
        axis,
        limits,
        mimic: None,
    })
}

/// Fills in `Joint::mimic` (movable joints only) and rejects unknown, fixed or cyclic drivers.
fn resolve_mimics(
    urdf: &urdf_rs::Robot,
    joints: &mut [Joint],
    structure: &impl Fn(String) -> CheckerError,
) -> Result<()> {
    for (ji, uj) in urdf.joints.iter().enumerate() {
        let Some(m) = &uj.mimic else { continue };
        if !joints[ji].kind.is_movable() {
            continue;
        }
        let driver = joints
            .iter()
            .position(|j| j.name == m.joint)
            .ok_or_else(|| {
                structure(format!(
                    "joint '{}' mimics unknown joint '{}'",
                    uj.name, m.joint
                ))
            })?;
        if !joints[driver].kind.is_movable() {
            return Err(structure(format!(
                "joint '{}' mimics fixed joint '{}'",
                uj.name, m.joint
            )));
        }
        let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
        if !(multiplier.is_finite() && offset.is_finite()) {
            return Err(structure(format!(
                "joint '{}': mimic multiplier {multiplier} / offset {offset} must be finite",
                uj.name
            )));
        }
        joints[ji].mimic = Some(Mimic {
            joint: driver,
            multiplier,
            offset,
        });
    }
    for (ji, j) in joints.iter().enumerate() {
        mimic_root(joints, ji).ok_or_else(|| {
            structure(format!(
                "joint '{}': its mimic drivers form a cycle",
                j.name
            ))
        })?;
    }
    Ok(())
}

/// The ultimate (non-mimic) driver of joint `j` and the composed `(multiplier, offset)`;
/// `None` on a mimic cycle.
fn mimic_root(joints: &[Joint], j: usize) -> Option<(usize, f64, f64)> {
    let (mut cur, mut coeff, mut offset) = (j, 1.0, 0.0);
    for _ in 0..=joints.len() {
        match joints[cur].mimic {
            None => return Some((cur, coeff, offset)),
            Some(m) => {
                offset += coeff * m.offset;
                coeff *= m.multiplier;
                cur = m.joint;
            }
        }
    }
    None
}

/// The configuration's joint indices and every joint's value rule.
fn configuration(
    joints: &[Joint],
    opts: &LoadOptions,
    structure: &impl Fn(String) -> CheckerError,
) -> Result<(Vec<usize>, Vec<ValueRule>)> {
    let candidates: Vec<usize> = (0..joints.len())
        .filter(|&j| joints[j].kind.is_movable() && joints[j].mimic.is_none())
        .collect();
    let active = match &opts.joints {
        None => candidates.clone(),
        Some(names) => {
            let mut active = Vec::with_capacity(names.len());
            for name in names {
                let Some(j) = candidates
                    .iter()
                    .copied()
                    .find(|&j| joints[j].name == *name)
                else {
                    let known: Vec<&str> = candidates
                        .iter()
                        .map(|&j| joints[j].name.as_str())
                        .collect();
                    return Err(CheckerError::UnknownJoint {
                        name: name.clone(),
                        known: known.join(", "),
                    });
                };
                if active.contains(&j) {
                    return Err(CheckerError::InvalidParameter {
                        what: "load options joints".into(),
                        value: name.clone(),
                        reason: "a joint may be listed only once".into(),
                    });
                }
                active.push(j);
            }
            active
        }
    };
    let mut rules: Vec<ValueRule> = joints
        .iter()
        .map(|j| ValueRule {
            config: None,
            // Held joints: 0 clamped into the limits (written so it cannot panic).
            held: 0.0f64.max(j.limits.lower).min(j.limits.upper),
            coeff: 1.0,
            offset: 0.0,
        })
        .collect();
    for (k, &j) in active.iter().enumerate() {
        rules[j].config = Some(k);
    }
    for j in 0..joints.len() {
        if joints[j].mimic.is_some() {
            let (root, coeff, offset) = mimic_root(joints, j)
                .ok_or_else(|| structure(format!("joint '{}': mimic cycle", joints[j].name)))?;
            rules[j] = ValueRule {
                coeff,
                offset,
                ..rules[root]
            };
        }
    }
    Ok((active, rules))
}

fn convert_geometry(
    link: &str,
    element: &str,
    geometry: &urdf_rs::Geometry,
    origin: &urdf_rs::Pose,
    dir: &Path,
    opts: &LoadOptions,
    cache: &mut MeshCache,
) -> Result<PlacedShape> {
    use urdf_rs::Geometry as G;
    let what = format!("link '{link}' {element}");
    let shape = match geometry {
        G::Box { size } => Shape::Box {
            size: Vector3::new(size[0], size[1], size[2]),
        },
        G::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        G::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        G::Sphere { radius } => Shape::Sphere { radius: *radius },
        G::Mesh { filename, scale } => {
            let unsupported = |reason: String| CheckerError::UnsupportedGeometry {
                link: link.to_string(),
                element: element.to_string(),
                reason,
            };
            let format = MeshFormat::of(filename).ok_or_else(|| {
                unsupported(format!(
                    "mesh '{filename}': only .stl, .obj and .dae files are supported"
                ))
            })?;
            let scale = scale.map_or([1.0; 3], |s| s.0);
            if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(unsupported(format!(
                    "mesh '{filename}': scale {scale:?} must be finite and non-zero"
                )));
            }
            let file = package_path::resolve(filename, dir, &opts.package_dirs).map_err(|u| {
                CheckerError::Mesh {
                    link: link.to_string(),
                    element: element.to_string(),
                    path: u.path,
                    reason: u.reason,
                }
            })?;
            Shape::Mesh(cache.load(&file, format, scale, link, element)?)
        }
    };
    shape.validate(&what)?;
    Ok(PlacedShape {
        shape,
        origin: pose_iso(origin, &what)?,
    })
}

#[cfg(test)]
#[path = "urdf_load_tests.rs"]
mod tests;
