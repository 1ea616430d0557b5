//! The `[[camera]]` section: intrinsics (inline or a ROS `camera_info` file), pose
//! (`orientation` quaternion or `look_at` + `up`), and frames (files or rendered).
//!
//! Each entry is read into a private raw struct with `deny_unknown_fields`; keys that exclude
//! each other (`camera_info` with `fx`, `orientation` with `look_at`, `reference` without
//! `current`) are parse errors naming the camera and the keys. Ranges (fx > 0, width > 0,
//! non-zero quaternion, ...) are checked in validation, naming e.g. `camera[1].fx`.
//!
//! Not checked here, because they need the camera model or the files: the contents of a
//! `camera_info` file, that the frames exist and match `width` × `height`, and that every
//! camera sees the whole workspace box (the loader checks those).

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use super::rules::Rules;
use crate::error::Result;

/// One `[[camera]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawCamera", into = "RawCamera")]
pub struct CameraSection {
    /// Unique camera name (`name`).
    pub name: String,
    /// Where the intrinsics come from.
    pub intrinsics: Intrinsics,
    /// Where the camera is and which way it looks; `None` when the section gives no pose
    /// keys, for a camera whose pose comes from `/tf_static` (its `[[ros2.camera]]`
    /// `tf_frame`).
    pub pose: Option<CameraPose>,
    /// Where the reference and current frames come from.
    pub frames: CameraFrames,
}

/// A camera's intrinsics: inline keys, or a ROS `camera_info` YAML file.
#[derive(Debug, Clone, PartialEq)]
pub enum Intrinsics {
    /// `width`, `height`, `fx`, `fy`, `cx`, `cy` and optional `distortion` in the section.
    Inline(PinholeIntrinsics),
    /// `camera_info = "file.yaml"`: a ROS camera_info file, relative to the scenario file,
    /// and `stream` (`"raw"`, the default, or `"rect"`): whether the frames are the camera's
    /// raw images or the ROS pipeline's rectified ones.
    CameraInfo {
        /// The file.
        file: String,
        /// What the frames are.
        stream: Stream,
    },
}

/// Which images a `camera_info` camera's frames are (`stream`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stream {
    /// `"raw"`: the camera's raw (distorted) images (`image_raw`); the file's `K` and `D`.
    #[default]
    Raw,
    /// `"rect"`: rectified images (`image_rect`); the file's `P` and `R`.
    Rect,
}

/// Pinhole intrinsics with optional plumb_bob distortion (OpenCV pixel convention).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    /// Image width in pixels, > 0.
    pub width: u32,
    /// Image height in pixels, > 0.
    pub height: u32,
    /// Focal length along u in pixels, > 0.
    pub fx: f64,
    /// Focal length along v in pixels, > 0.
    pub fy: f64,
    /// Principal point u in pixels (pixel centres at integers).
    pub cx: f64,
    /// Principal point v in pixels.
    pub cy: f64,
    /// Plumb_bob `[k1, k2, p1, p2, k3]`; `None` means no distortion.
    pub distortion: Option<[f64; 5]>,
}

/// A camera's pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Optical centre in the world frame, metres (`position`).
    pub position: [f64; 3],
    /// Which way the camera looks.
    pub orientation: CameraOrientation,
}

/// A camera's orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraOrientation {
    /// `orientation = [qx, qy, qz, qw]` (ROS order), rotating optical-frame vectors (z
    /// forward, x right, y down) into the world. Need not be normalised; must be non-zero.
    Quaternion([f64; 4]),
    /// `look_at` (a world point on the optical axis) and `up` (default `[0, 0, 1]`, a world
    /// direction that appears upwards in the image; must not be parallel to the view axis).
    LookAt {
        /// The point the optical axis passes through.
        target: [f64; 3],
        /// The world "up" direction.
        up: [f64; 3],
    },
}

/// Where a camera's frames come from.
#[derive(Debug, Clone, PartialEq)]
pub enum CameraFrames {
    /// Both `reference` and `current` omitted: rendered from the scenario's scene.
    Rendered,
    /// PNG files, relative to the scenario file; gray, RGB or RGBA.
    Files {
        /// One or more reference frames (static environment only; no robot, no people).
        reference: Vec<String>,
        /// The current frame.
        current: String,
    },
}

impl CameraSection {
    /// Checks names and ranges; `prefix` is e.g. `camera[1]`.
    pub(crate) fn validate(&self, prefix: &str, r: &Rules<'_>) -> Result<()> {
        let f = |key: &str| format!("{prefix}.{key}");
        r.non_empty(&f("name"), &self.name)?;
        match &self.intrinsics {
            Intrinsics::CameraInfo { file, .. } => r.non_empty(&f("camera_info"), file)?,
            Intrinsics::Inline(k) => {
                r.ensure(k.width > 0, &f("width"), || "must be > 0".into())?;
                r.ensure(k.height > 0, &f("height"), || "must be > 0".into())?;
                r.positive(&f("fx"), k.fx)?;
                r.positive(&f("fy"), k.fy)?;
                r.finite(&f("cx"), k.cx)?;
                r.finite(&f("cy"), k.cy)?;
                if let Some(d) = &k.distortion {
                    r.all_finite(&f("distortion"), d)?;
                }
            }
        }
        if let Some(pose) = &self.pose {
            pose.validate(&f, r)?;
        }
        if let CameraFrames::Files { reference, current } = &self.frames {
            r.ensure(!reference.is_empty(), &f("reference"), || {
                "needs at least one file".into()
            })?;
            for (i, file) in reference.iter().enumerate() {
                r.non_empty(&format!("{prefix}.reference[{i}]"), file)?;
            }
            r.non_empty(&f("current"), current)?;
        }
        Ok(())
    }
}

impl CameraPose {
    /// Checks ranges; `f` names a key of the camera.
    fn validate(&self, f: &dyn Fn(&str) -> String, r: &Rules<'_>) -> Result<()> {
        r.coordinates(&f("position"), &self.position)?;
        match self.orientation {
            CameraOrientation::Quaternion(q) => {
                r.all_finite(&f("orientation"), &q)?;
                // Only the direction matters: scaled to its largest entry, no square overflows.
                r.ensure(q.iter().any(|&x| x != 0.0), &f("orientation"), || {
                    "quaternion must be non-zero".into()
                })?;
            }
            CameraOrientation::LookAt { target, up } => {
                r.coordinates(&f("look_at"), &target)?;
                r.all_finite(&f("up"), &up)?;
                let up = rescaled(up);
                let view = [0, 1, 2].map(|i| target[i] - self.position[i]);
                let vn = norm(view);
                r.ensure(vn > 1e-9, &f("look_at"), || {
                    "must differ from `position`".into()
                })?;
                let un = norm(up);
                r.ensure(un > 1e-12, &f("up"), || "must be non-zero".into())?;
                let c = cross(view, up);
                r.ensure(norm(c) > 1e-6 * vn * un, &f("up"), || {
                    "must not be parallel to the viewing direction (look_at - position)".into()
                })?;
            }
        }
        Ok(())
    }
}

/// `v` divided by its largest absolute entry (a direction, scaled so no square overflows);
/// zero stays zero.
fn rescaled(v: [f64; 3]) -> [f64; 3] {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m > 0.0 { v.map(|x| x / m) } else { v }
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `reference`: one path or a list of paths.
#[derive(Debug, Clone, PartialEq)]
struct PathList(Vec<String>);

impl<'de> Deserialize<'de> for PathList {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PathList;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a path string or a list of path strings")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> std::result::Result<PathList, E> {
                Ok(PathList(vec![s.to_string()]))
            }
            fn visit_seq<A: SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<PathList, A::Error> {
                let mut out = Vec::new();
                while let Some(s) = seq.next_element::<String>()? {
                    out.push(s);
                }
                Ok(PathList(out))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for PathList {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self.0.as_slice() {
            [one] => s.serialize_str(one),
            many => many.serialize(s),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    width: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    height: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fx: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fy: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cx: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cy: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    distortion: Option<[f64; 5]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    camera_info: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stream: Option<Stream>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    orientation: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    look_at: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    up: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    reference: Option<PathList>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    current: Option<String>,
}

/// The default `up` for `look_at`: world z.
const DEFAULT_UP: [f64; 3] = [0.0, 0.0, 1.0];

impl RawCamera {
    fn intrinsics(&self) -> std::result::Result<Intrinsics, String> {
        let inline = [
            ("width", self.width.is_some()),
            ("height", self.height.is_some()),
            ("fx", self.fx.is_some()),
            ("fy", self.fy.is_some()),
            ("cx", self.cx.is_some()),
            ("cy", self.cy.is_some()),
            ("distortion", self.distortion.is_some()),
        ];
        let keys = |present: bool| -> Vec<String> {
            inline
                .iter()
                .filter(|(_, p)| *p == present)
                .map(|(k, _)| format!("`{k}`"))
                .collect()
        };
        if let Some(file) = &self.camera_info {
            let given = keys(true);
            if !given.is_empty() {
                return Err(format!(
                    "`camera_info` and {} cannot both be given: the file supplies the intrinsics",
                    given.join(", ")
                ));
            }
            return Ok(Intrinsics::CameraInfo {
                file: file.clone(),
                stream: self.stream.unwrap_or_default(),
            });
        }
        if self.stream.is_some() {
            return Err(
                "`stream` belongs to `camera_info` (inline intrinsics describe the frames as they are)"
                    .into(),
            );
        }
        match (self.width, self.height, self.fx, self.fy, self.cx, self.cy) {
            (Some(width), Some(height), Some(fx), Some(fy), Some(cx), Some(cy)) => {
                Ok(Intrinsics::Inline(PinholeIntrinsics {
                    width,
                    height,
                    fx,
                    fy,
                    cx,
                    cy,
                    distortion: self.distortion,
                }))
            }
            _ => {
                let missing: Vec<String> = keys(false)
                    .into_iter()
                    .filter(|k| k != "`distortion`")
                    .collect();
                Err(format!(
                    "needs `camera_info` or all of `width`, `height`, `fx`, `fy`, `cx`, `cy` (missing {})",
                    missing.join(", ")
                ))
            }
        }
    }

    fn pose(&self) -> std::result::Result<Option<CameraPose>, String> {
        match self.position {
            Some(position) => Ok(Some(CameraPose {
                position,
                orientation: self.orientation()?,
            })),
            None if self.orientation.is_none() && self.look_at.is_none() && self.up.is_none() => {
                Ok(None)
            }
            None => Err("`orientation`, `look_at` or `up` given without `position`".into()),
        }
    }

    fn orientation(&self) -> std::result::Result<CameraOrientation, String> {
        match (self.orientation, self.look_at, self.up) {
            (Some(_), Some(_), _) => Err("`orientation` and `look_at` cannot both be given".into()),
            (Some(_), None, Some(_)) => {
                Err("`up` belongs to `look_at`, not to `orientation`".into())
            }
            (Some(q), None, None) => Ok(CameraOrientation::Quaternion(q)),
            (None, Some(target), up) => Ok(CameraOrientation::LookAt {
                target,
                up: up.unwrap_or(DEFAULT_UP),
            }),
            (None, None, _) => Err("needs `orientation` or `look_at`".into()),
        }
    }

    fn frames(&self) -> std::result::Result<CameraFrames, String> {
        match (&self.reference, &self.current) {
            (None, None) => Ok(CameraFrames::Rendered),
            (Some(r), Some(c)) => Ok(CameraFrames::Files {
                reference: r.0.clone(),
                current: c.clone(),
            }),
            (Some(_), None) => {
                Err("`reference` given without `current` (give both, or neither to render)".into())
            }
            (None, Some(_)) => {
                Err("`current` given without `reference` (give both, or neither to render)".into())
            }
        }
    }
}

impl TryFrom<RawCamera> for CameraSection {
    type Error = String;

    fn try_from(raw: RawCamera) -> std::result::Result<Self, String> {
        let named = |e: String| format!("camera \"{}\": {e}", raw.name);
        let intrinsics = raw.intrinsics().map_err(named)?;
        let pose = raw.pose().map_err(named)?;
        let frames = raw.frames().map_err(named)?;
        Ok(Self {
            name: raw.name,
            intrinsics,
            pose,
            frames,
        })
    }
}

impl From<CameraSection> for RawCamera {
    fn from(c: CameraSection) -> Self {
        let mut raw = RawCamera {
            name: c.name,
            width: None,
            height: None,
            fx: None,
            fy: None,
            cx: None,
            cy: None,
            distortion: None,
            camera_info: None,
            stream: None,
            position: c.pose.map(|p| p.position),
            orientation: None,
            look_at: None,
            up: None,
            reference: None,
            current: None,
        };
        match c.intrinsics {
            Intrinsics::CameraInfo { file, stream } => {
                raw.camera_info = Some(file);
                raw.stream = (stream != Stream::Raw).then_some(stream);
            }
            Intrinsics::Inline(k) => {
                raw.width = Some(k.width);
                raw.height = Some(k.height);
                raw.fx = Some(k.fx);
                raw.fy = Some(k.fy);
                raw.cx = Some(k.cx);
                raw.cy = Some(k.cy);
                raw.distortion = k.distortion;
            }
        }
        match c.pose.map(|p| p.orientation) {
            None => {}
            Some(CameraOrientation::Quaternion(q)) => raw.orientation = Some(q),
            Some(CameraOrientation::LookAt { target, up }) => {
                raw.look_at = Some(target);
                raw.up = Some(up);
            }
        }
        if let CameraFrames::Files { reference, current } = c.frames {
            raw.reference = Some(PathList(reference));
            raw.current = Some(current);
        }
        raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const INLINE: &str = "name = \"cam0\"\nwidth = 640\nheight = 480\nfx = 500.0\nfy = 500.0\n\
                          cx = 319.5\ncy = 239.5\nposition = [2.0, 0.0, 1.5]\n";

    fn camera(text: &str) -> std::result::Result<CameraSection, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn look_at_defaults_up_and_frames_default_to_rendered() {
        let c = camera(&format!("{INLINE}look_at = [0.0, 0.0, 0.5]")).unwrap();
        assert_eq!(
            c.pose.unwrap().orientation,
            CameraOrientation::LookAt {
                target: [0.0, 0.0, 0.5],
                up: DEFAULT_UP
            }
        );
        assert_eq!(c.frames, CameraFrames::Rendered);
        assert!(
            c.validate("camera[0]", &Rules::new(Path::new("s.toml")))
                .is_ok()
        );
    }

    #[test]
    fn reference_single_and_list_forms() {
        let one = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\nreference = \"r.png\"\ncurrent = \"c.png\""
        ));
        let want = CameraFrames::Files {
            reference: vec!["r.png".into()],
            current: "c.png".into(),
        };
        assert_eq!(one.unwrap().frames, want);
        let many = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\nreference = [\"r0.png\", \"r1.png\"]\ncurrent = \"c.png\""
        ));
        let want = CameraFrames::Files {
            reference: vec!["r0.png".into(), "r1.png".into()],
            current: "c.png".into(),
        };
        assert_eq!(many.unwrap().frames, want);
        let e = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\nreference = 3\ncurrent = \"c.png\""
        ));
        assert!(e.unwrap_err().contains("a path string or a list"));
    }

    #[test]
    fn huge_directions_are_directions_and_far_positions_are_named() {
        let rules = Rules::new(Path::new("s.toml"));
        // A quaternion or an up vector scaled by 1e200 is the same direction.
        let q = camera(&format!("{INLINE}orientation = [1e200, 1e200, 0, 0]")).unwrap();
        assert!(q.validate("camera[0]", &rules).is_ok());
        let up = camera(&format!(
            "{INLINE}look_at = [0.0, 0.0, 0.5]\nup = [0, 0, 1e300]"
        ))
        .unwrap();
        assert!(up.validate("camera[0]", &rules).is_ok());
        let zero = camera(&format!("{INLINE}orientation = [0, 0, 0, 0]")).unwrap();
        let e = zero.validate("camera[0]", &rules).unwrap_err().to_string();
        assert!(
            e.contains("camera[0].orientation") && e.contains("non-zero"),
            "{e}"
        );
        // A camera 1e300 m away is refused by its position, not by its up vector.
        let far = camera(
            &(INLINE.replace(
                "position = [2.0, 0.0, 1.5]",
                "position = [-1e300, 0.0, 2.0]",
            ) + "look_at = [0.0, 0.0, 0.5]"),
        )
        .unwrap();
        let e = far.validate("camera[0]", &rules).unwrap_err().to_string();
        assert!(
            e.contains("camera[0].position") && e.contains("-1e300 m is more than 10 km"),
            "{e}"
        );
    }

    #[test]
    fn stream_belongs_to_camera_info() {
        let info = "name = \"c\"\ncamera_info = \"c.yaml\"\nposition = [2.0, 0.0, 1.5]\n\
                    orientation = [0, 0, 0, 1]\n";
        let raw = camera(info).unwrap();
        let rect = camera(&format!("{info}stream = \"rect\"")).unwrap();
        assert_eq!(
            rect.intrinsics,
            Intrinsics::CameraInfo {
                file: "c.yaml".into(),
                stream: Stream::Rect
            }
        );
        assert!(matches!(
            raw.intrinsics,
            Intrinsics::CameraInfo {
                stream: Stream::Raw,
                ..
            }
        ));
        // Round trip through the raw form keeps the stream.
        let text = toml::to_string(&rect).unwrap();
        assert_eq!(camera(&text).unwrap(), rect);
        let e = camera(&format!("{info}stream = \"rectified\"")).unwrap_err();
        assert!(e.contains("rectified") && e.contains("rect"), "{e}");
        let e = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\nstream = \"rect\""
        ))
        .unwrap_err();
        assert!(e.contains("`stream` belongs to `camera_info`"), "{e}");
    }

    #[test]
    fn exclusive_and_missing_keys_name_the_camera() {
        let both = camera(&format!(
            "{INLINE}camera_info = \"cam0.yaml\"\norientation = [0, 0, 0, 1]"
        ))
        .unwrap_err();
        assert!(
            both.contains("cam0") && both.contains("camera_info") && both.contains("`fx`"),
            "{both}"
        );
        let neither = camera("name = \"side\"\nposition = [0, 0, 0]\norientation = [0, 0, 0, 1]")
            .unwrap_err();
        assert!(
            neither.contains("side") && neither.contains("`fx`"),
            "{neither}"
        );
        let info = camera(
            "name = \"c\"\ncamera_info = \"c.yaml\"\nposition = [0, 0, 0]\norientation = [0, 0, 0, 1]",
        );
        assert_eq!(
            info.unwrap().intrinsics,
            Intrinsics::CameraInfo {
                file: "c.yaml".into(),
                stream: Stream::Raw
            }
        );
        let pose = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\nlook_at = [0, 0, 0]"
        ))
        .unwrap_err();
        assert!(
            pose.contains("cam0") && pose.contains("`orientation` and `look_at`"),
            "{pose}"
        );
        let none = camera(INLINE).unwrap_err();
        assert!(none.contains("needs `orientation` or `look_at`"), "{none}");
        let half = camera(&format!(
            "{INLINE}orientation = [0, 0, 0, 1]\ncurrent = \"c.png\""
        ))
        .unwrap_err();
        assert!(half.contains("without `reference`"), "{half}");
    }

    #[test]
    fn validation_names_fields() {
        let r = Rules::new(Path::new("s.toml"));
        let c = camera(&format!("{INLINE}orientation = [0, 0, 0, 0]")).unwrap();
        let e = c.validate("camera[1]", &r).unwrap_err().to_string();
        assert!(
            e.contains("camera[1].orientation") && e.contains("non-zero"),
            "{e}"
        );
        let c = camera(&(INLINE.replace("fx = 500.0", "fx = -1.0") + "orientation = [0, 0, 0, 1]"));
        let e = c
            .unwrap()
            .validate("camera[1]", &r)
            .unwrap_err()
            .to_string();
        assert!(e.contains("camera[1].fx"), "{e}");
        let c = camera(&format!("{INLINE}look_at = [2.0, 0.0, 0.0]")).unwrap();
        let e = c.validate("camera[0]", &r).unwrap_err().to_string();
        assert!(e.contains("camera[0].up") && e.contains("parallel"), "{e}");
    }

    #[test]
    fn round_trips_through_toml() {
        for extra in [
            "orientation = [0, 0, 0, 1]\ndistortion = [0.1, 0, 0, 0, 0]\nreference = [\"a.png\", \"b.png\"]\ncurrent = \"c.png\"",
            "look_at = [0, 0, 0]\nup = [0, 1, 0]\nreference = \"a.png\"\ncurrent = \"c.png\"",
        ] {
            let c = camera(&format!("{INLINE}{extra}")).unwrap();
            let text = toml::to_string(&c).unwrap();
            assert_eq!(camera(&text).unwrap(), c, "{text}");
        }
    }
}
