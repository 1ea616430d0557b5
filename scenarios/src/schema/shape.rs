//! Solid shapes written with flat keys (`shape`, `size`, `radius`, `length`) and the sections
//! that use them: `[[static]]`, `[[obstacle]]` and `[[attached]]`.
//!
//! Each section is read into a private raw struct with `deny_unknown_fields` and turned into a
//! validated [`ShapeSpec`]; a key that does not belong to the shape (`size` on a sphere) or a
//! missing one is a parse error naming the key. Range checks (finite, > 0) happen in
//! validation, which names the field, e.g. `obstacle[0].radius`.
//!
//! Conventions: a box is centred on its frame with full edge lengths `size`; cylinders and
//! capsules have their axis along the local z axis and are centred on the frame; a cylinder's
//! `length` is its full height; a capsule's `length` is the distance between the centres of
//! its two end spheres (its full extent along z is `length + 2 * radius`).

use serde::{Deserialize, Serialize};

use super::rules::Rules;
use crate::error::Result;

/// A validated solid shape, centred on its own frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawShape", into = "RawShape")]
pub enum ShapeSpec {
    /// `shape = "box"`: full edge lengths along local x, y, z, in metres.
    Box {
        /// Edge lengths `[x, y, z]`, each > 0.
        size: [f64; 3],
    },
    /// `shape = "sphere"`.
    Sphere {
        /// Radius in metres, > 0.
        radius: f64,
    },
    /// `shape = "cylinder"`: axis along local z.
    Cylinder {
        /// Radius in metres, > 0.
        radius: f64,
        /// Full height along z in metres, > 0.
        length: f64,
    },
    /// `shape = "capsule"`: axis along local z.
    Capsule {
        /// Radius of the end spheres and of the shaft, > 0.
        radius: f64,
        /// Distance between the two end-sphere centres, >= 0 (0 is a sphere).
        length: f64,
    },
}

impl ShapeSpec {
    /// The `shape` key's value for this shape: `"box"`, `"sphere"`, `"cylinder"`, `"capsule"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Box { .. } => "box",
            Self::Sphere { .. } => "sphere",
            Self::Cylinder { .. } => "cylinder",
            Self::Capsule { .. } => "capsule",
        }
    }

    /// Checks sizes, radii and lengths; `prefix` is the section's field path, e.g. `obstacle[0]`.
    pub(crate) fn validate(&self, prefix: &str, r: &Rules<'_>) -> Result<()> {
        match *self {
            Self::Box { size } => r.all_positive(&format!("{prefix}.size"), &size),
            Self::Sphere { radius } => r.positive(&format!("{prefix}.radius"), radius),
            Self::Cylinder { radius, length } => {
                r.positive(&format!("{prefix}.radius"), radius)?;
                r.positive(&format!("{prefix}.length"), length)
            }
            Self::Capsule { radius, length } => {
                r.positive(&format!("{prefix}.radius"), radius)?;
                r.non_negative(&format!("{prefix}.length"), length)
            }
        }
    }
}

/// The flat shape keys as written in the file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShape {
    shape: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
}

impl TryFrom<RawShape> for ShapeSpec {
    type Error = String;

    fn try_from(raw: RawShape) -> std::result::Result<Self, String> {
        let RawShape {
            shape,
            size,
            radius,
            length,
        } = raw;
        let (wanted, takes): (&[&str], &str) = match shape.as_str() {
            "box" => (&["size"], "`size`"),
            "sphere" => (&["radius"], "`radius`"),
            "cylinder" | "capsule" => (&["radius", "length"], "`radius` and `length`"),
            other => {
                return Err(format!(
                    "unknown shape \"{other}\"; expected \"box\", \"sphere\", \"cylinder\" or \"capsule\""
                ));
            }
        };
        let given = [
            ("size", size.is_some()),
            ("radius", radius.is_some()),
            ("length", length.is_some()),
        ];
        if let Some((key, _)) = given.iter().find(|(k, p)| *p && !wanted.contains(k)) {
            return Err(format!(
                "key `{key}` does not belong to shape \"{shape}\" (it takes {takes})"
            ));
        }
        if let Some((key, _)) = given.iter().find(|(k, p)| !*p && wanted.contains(k)) {
            return Err(format!(
                "shape \"{shape}\" needs key `{key}` (it takes {takes})"
            ));
        }
        Ok(match (shape.as_str(), size, radius, length) {
            ("box", Some(size), _, _) => Self::Box { size },
            ("sphere", _, Some(radius), _) => Self::Sphere { radius },
            ("cylinder", _, Some(radius), Some(length)) => Self::Cylinder { radius, length },
            (_, _, Some(radius), Some(length)) => Self::Capsule { radius, length },
            _ => {
                return Err(format!(
                    "shape \"{shape}\" is missing a key (it takes {takes})"
                ));
            }
        })
    }
}

impl From<ShapeSpec> for RawShape {
    fn from(s: ShapeSpec) -> Self {
        let shape = s.kind().to_string();
        let (size, radius, length) = match s {
            ShapeSpec::Box { size } => (Some(size), None, None),
            ShapeSpec::Sphere { radius } => (None, Some(radius), None),
            ShapeSpec::Cylinder { radius, length } | ShapeSpec::Capsule { radius, length } => {
                (None, Some(radius), Some(length))
            }
        };
        Self {
            shape,
            size,
            radius,
            length,
        }
    }
}

/// A `[[static]]` or `[[obstacle]]` entry: a shape at a pose in the world.
///
/// Static objects are known fixed geometry (present in the reference frames, checked with
/// parry3d); obstacles are rendered into synthetic current frames and are the ground truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawObject", into = "RawObject")]
pub struct ObjectSection {
    /// Optional label (`name`), used in reports; unique among obstacles when given.
    pub name: Option<String>,
    /// The shape, from `shape` and `size` / `radius` / `length`.
    pub shape: ShapeSpec,
    /// Centre of the shape in the world frame, metres (`position`, required).
    pub position: [f64; 3],
    /// Orientation as fixed-axis roll-pitch-yaw in radians (`rpy`, default `[0, 0, 0]`).
    pub rpy: [f64; 3],
}

impl ObjectSection {
    /// Checks the shape and the pose; `prefix` is e.g. `static[2]`.
    pub(crate) fn validate(&self, prefix: &str, r: &Rules<'_>) -> Result<()> {
        if let Some(name) = &self.name {
            r.non_empty(&format!("{prefix}.name"), name)?;
        }
        self.shape.validate(prefix, r)?;
        r.coordinates(&format!("{prefix}.position"), &self.position)?;
        r.all_finite(&format!("{prefix}.rpy"), &self.rpy)
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    shape: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
    position: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl TryFrom<RawObject> for ObjectSection {
    type Error = String;

    fn try_from(raw: RawObject) -> std::result::Result<Self, String> {
        let shape = RawShape {
            shape: raw.shape,
            size: raw.size,
            radius: raw.radius,
            length: raw.length,
        };
        let shape = ShapeSpec::try_from(shape).map_err(|e| match &raw.name {
            Some(name) => format!("object \"{name}\": {e}"),
            None => format!("object at position {:?}: {e}", raw.position),
        })?;
        Ok(Self {
            name: raw.name,
            shape,
            position: raw.position,
            rpy: raw.rpy,
        })
    }
}

impl From<ObjectSection> for RawObject {
    fn from(o: ObjectSection) -> Self {
        let RawShape {
            shape,
            size,
            radius,
            length,
        } = o.shape.into();
        Self {
            name: o.name,
            shape,
            size,
            radius,
            length,
            position: o.position,
            rpy: o.rpy,
        }
    }
}

/// An `[[attached]]` entry: a tool or workpiece rigidly fixed to a robot link.
///
/// Attached shapes are part of the robot: rendered into robot images, checked, and removed
/// from the difference images like the arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawAttached", into = "RawAttached")]
pub struct Attached {
    /// The URDF link the shape is fixed to (`link`).
    pub link: String,
    /// The shape, from `shape` and `size` / `radius` / `length`.
    pub shape: ShapeSpec,
    /// Centre of the shape in the link frame, metres (`position`, default `[0, 0, 0]`).
    pub position: [f64; 3],
    /// Orientation in the link frame, fixed-axis roll-pitch-yaw, radians (`rpy`, default 0).
    pub rpy: [f64; 3],
}

impl Attached {
    /// Checks the link name, shape and pose; `prefix` is e.g. `attached[0]`.
    pub(crate) fn validate(&self, prefix: &str, r: &Rules<'_>) -> Result<()> {
        r.non_empty(&format!("{prefix}.link"), &self.link)?;
        self.shape.validate(prefix, r)?;
        r.coordinates(&format!("{prefix}.position"), &self.position)?;
        r.all_finite(&format!("{prefix}.rpy"), &self.rpy)
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAttached {
    link: String,
    shape: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
    #[serde(default)]
    position: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl TryFrom<RawAttached> for Attached {
    type Error = String;

    fn try_from(raw: RawAttached) -> std::result::Result<Self, String> {
        let shape = RawShape {
            shape: raw.shape,
            size: raw.size,
            radius: raw.radius,
            length: raw.length,
        };
        let shape = ShapeSpec::try_from(shape)
            .map_err(|e| format!("shape attached to link \"{}\": {e}", raw.link))?;
        Ok(Self {
            link: raw.link,
            shape,
            position: raw.position,
            rpy: raw.rpy,
        })
    }
}

impl From<Attached> for RawAttached {
    fn from(a: Attached) -> Self {
        let RawShape {
            shape,
            size,
            radius,
            length,
        } = a.shape.into();
        Self {
            link: a.link,
            shape,
            size,
            radius,
            length,
            position: a.position,
            rpy: a.rpy,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn object(text: &str) -> std::result::Result<ObjectSection, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn each_shape_parses_from_flat_keys() {
        let b = object("shape = \"box\"\nsize = [1, 2, 3]\nposition = [0, 0, 0]").unwrap();
        assert_eq!(
            b.shape,
            ShapeSpec::Box {
                size: [1.0, 2.0, 3.0]
            }
        );
        assert_eq!(b.rpy, [0.0; 3]);
        let s = object("shape = \"sphere\"\nradius = 0.5\nposition = [0, 0, 1]").unwrap();
        assert_eq!(s.shape, ShapeSpec::Sphere { radius: 0.5 });
        let c = object("shape = \"cylinder\"\nradius = 0.1\nlength = 2\nposition = [0, 0, 0]");
        assert_eq!(
            c.unwrap().shape,
            ShapeSpec::Cylinder {
                radius: 0.1,
                length: 2.0
            }
        );
        let c = object(
            "name = \"p\"\nshape = \"capsule\"\nradius = 0.2\nlength = 0\nposition = [0, 0, 0]",
        );
        assert_eq!(
            c.unwrap().shape,
            ShapeSpec::Capsule {
                radius: 0.2,
                length: 0.0
            }
        );
    }

    #[test]
    fn foreign_missing_and_unknown_shape_keys_are_named() {
        let e = object("shape = \"sphere\"\nradius = 1\nsize = [1, 1, 1]\nposition = [0, 0, 0]");
        let e = e.unwrap_err();
        assert!(e.contains("`size`") && e.contains("sphere"), "{e}");
        let e = object("shape = \"capsule\"\nradius = 1\nposition = [0, 0, 0]").unwrap_err();
        assert!(e.contains("`length`"), "{e}");
        let e = object("shape = \"cone\"\nradius = 1\nposition = [0, 0, 0]").unwrap_err();
        assert!(e.contains("cone"), "{e}");
        let e = object("name = \"cart\"\nshape = \"box\"\nradius = 1\nposition = [0, 0, 0]");
        let e = e.unwrap_err();
        assert!(e.contains("cart") && e.contains("`radius`"), "{e}");
    }

    #[test]
    fn validation_names_the_field() {
        let r = Rules::new(Path::new("s.toml"));
        let neg = ShapeSpec::Capsule {
            radius: -0.1,
            length: 1.0,
        };
        let e = neg.validate("obstacle[0]", &r).unwrap_err().to_string();
        assert!(e.contains("obstacle[0].radius"), "{e}");
        let zero_len = ShapeSpec::Cylinder {
            radius: 0.1,
            length: 0.0,
        };
        assert!(
            zero_len
                .validate("static[1]", &r)
                .unwrap_err()
                .to_string()
                .contains("static[1].length")
        );
        assert!(
            ShapeSpec::Capsule {
                radius: 0.1,
                length: 0.0
            }
            .validate("x", &r)
            .is_ok()
        );
        let e = ShapeSpec::Box {
            size: [1.0, 0.0, 1.0],
        }
        .validate("attached[0]", &r)
        .unwrap_err();
        assert!(e.to_string().contains("attached[0].size"), "{e}");
    }

    #[test]
    fn shapes_round_trip_through_toml() {
        let a = Attached {
            link: "tool0".into(),
            shape: ShapeSpec::Capsule {
                radius: 0.05,
                length: 0.2,
            },
            position: [0.0, 0.0, 0.1],
            rpy: [0.0, 0.5, 0.0],
        };
        let text = toml::to_string(&a).unwrap();
        assert_eq!(toml::from_str::<Attached>(&text).unwrap(), a);
    }
}
