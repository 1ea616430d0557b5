//! ROS `camera_info` YAML: the file `camera_calibration` writes, or a dumped
//! `sensor_msgs/CameraInfo` message.
//!
//! Only the image size, the camera matrix `K` and the distortion are used. The rectification
//! and projection matrices are accepted and ignored: the checker's rectified image is the
//! pinhole camera with the same `K` and no distortion (see [`super::Rectifier`]).

use std::path::Path;

use nalgebra::Isometry3;
use serde::Deserialize;
use serde_yaml::Value;

use super::distortion::Distortion;
use super::pinhole::{Camera, Intrinsics};
use crate::{CheckerError, Result};

/// The parts of a ROS `camera_info` file the checker uses.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraInfo {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Row-major camera matrix `[fx, 0, cx, 0, fy, cy, 0, 0, 1]`.
    pub k: [f64; 9],
    /// Distortion coefficients in the order of `distortion_model`.
    pub d: Vec<f64>,
    /// The distortion model name, e.g. `plumb_bob`.
    pub distortion_model: String,
}

/// Field names of the two accepted layouts.
struct Names {
    width: &'static str,
    height: &'static str,
    k: &'static str,
    d: &'static str,
}

const CALIBRATION: Names = Names {
    width: "image_width",
    height: "image_height",
    k: "camera_matrix",
    d: "distortion_coefficients",
};

impl CameraInfo {
    /// Parses either layout; `path` is only used in error messages.
    ///
    /// * `camera_calibration` form: `image_width`, `image_height`, `camera_name` (optional),
    ///   `camera_matrix {rows, cols, data}`, `distortion_model`,
    ///   `distortion_coefficients {rows, cols, data}`, and optionally `rectification_matrix`
    ///   and `projection_matrix` (ignored).
    /// * message form (`rostopic echo` / `ros2 topic echo`): `height`, `width`,
    ///   `distortion_model`, `D`, `K` (also lower-case `d`, `k`), other fields ignored. A
    ///   trailing `---` document separator is fine; the first document is used.
    ///
    /// Errors are [`CheckerError::CameraInfo`] naming the missing or malformed field.
    pub fn parse(yaml: &str, path: &Path) -> Result<Self> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: path.to_path_buf(),
            message,
        };
        let doc = first_document(yaml).map_err(fail)?;
        if !doc.is_mapping() {
            return Err(fail("the top level is not a mapping".into()));
        }
        let calibration_form =
            doc.get("image_width").is_some() || doc.get("camera_matrix").is_some();
        let message_form = ["width", "height", "K", "k"]
            .iter()
            .any(|f| doc.get(f).is_some());
        let info = if calibration_form || !message_form {
            Self::from_calibration(&doc)
        } else {
            Self::from_message(&doc)
        };
        info.map_err(fail)
    }

    /// Reads and parses a file; a read failure is [`CheckerError::Io`].
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| CheckerError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    fn from_calibration(doc: &Value) -> std::result::Result<Self, String> {
        let n = &CALIBRATION;
        let k = matrix(doc, n.k, Some((3, 3)))?;
        let d = matrix(doc, n.d, None)?;
        Self::build(doc, n, k, d)
    }

    fn from_message(doc: &Value) -> std::result::Result<Self, String> {
        // ROS 1 dumps use upper-case D/K, ROS 2 lower-case d/k.
        let pick = |upper: &'static str, lower: &'static str| {
            if doc.get(upper).is_some() || doc.get(lower).is_none() {
                upper
            } else {
                lower
            }
        };
        let n = Names {
            width: "width",
            height: "height",
            k: pick("K", "k"),
            d: pick("D", "d"),
        };
        let k = numbers(field(doc, n.k)?, n.k)?;
        let d = numbers(field(doc, n.d)?, n.d)?;
        Self::build(doc, &n, k, d)
    }

    fn build(
        doc: &Value,
        n: &Names,
        k: Vec<f64>,
        d: Vec<f64>,
    ) -> std::result::Result<Self, String> {
        let width = size(doc, n.width)?;
        let height = size(doc, n.height)?;
        let model = field(doc, "distortion_model")?;
        let distortion_model = model
            .as_str()
            .ok_or_else(|| format!("distortion_model is not a string: {model:?}"))?
            .to_string();
        let k: [f64; 9] = k
            .try_into()
            .map_err(|k: Vec<f64>| format!("{} has {} values, expected 9", n.k, k.len()))?;
        check_camera_matrix(&k, n.k)?;
        if let Some(i) = d.iter().position(|c| !c.is_finite()) {
            return Err(format!("{}[{i}] = {} is not finite", n.d, d[i]));
        }
        Ok(CameraInfo {
            width,
            height,
            k,
            d,
            distortion_model,
        })
    }

    /// The pinhole intrinsics: `fx = k[0]`, `cx = k[2]`, `fy = k[4]`, `cy = k[5]`.
    pub fn intrinsics(&self) -> Intrinsics {
        let k = &self.k;
        Intrinsics {
            fx: k[0],
            fy: k[4],
            cx: k[2],
            cy: k[5],
            width: self.width,
            height: self.height,
        }
    }

    /// The distortion; `path` is only used in error messages.
    ///
    /// No coefficients or all-zero coefficients give `None` whatever the model. Otherwise the
    /// model must be `plumb_bob` with 5 coefficients (or 4, then `k3 = 0`); a
    /// `rational_polynomial` whose rational part `k4..k6` is zero is exactly `plumb_bob` and is
    /// accepted too. Anything else is a [`CheckerError::CameraInfo`] naming the model.
    pub fn distortion(&self, path: &Path) -> Result<Option<Distortion>> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: path.to_path_buf(),
            message,
        };
        let d = &self.d;
        if d.iter().all(|&c| c == 0.0) {
            return Ok(None);
        }
        let model = self.distortion_model.as_str();
        let coefficients = match (model, d.len()) {
            ("plumb_bob", 4) => [d[0], d[1], d[2], d[3], 0.0],
            ("plumb_bob", 5) => [d[0], d[1], d[2], d[3], d[4]],
            ("rational_polynomial", 8) if d[5..].iter().all(|&c| c == 0.0) => {
                [d[0], d[1], d[2], d[3], d[4]]
            }
            ("plumb_bob", len) => {
                return Err(fail(format!(
                    "plumb_bob needs 4 or 5 coefficients, got {len}"
                )));
            }
            _ => {
                return Err(fail(format!(
                    "distortion model '{model}' with {} non-zero coefficients is not supported \
                     (only plumb_bob)",
                    d.len()
                )));
            }
        };
        let [k1, k2, p1, p2, k3] = coefficients;
        Ok(Some(Distortion { k1, k2, p1, p2, k3 }))
    }

    /// A [`Camera`] with these intrinsics and distortion at `world_from_optical`.
    pub fn camera(
        &self,
        name: impl Into<String>,
        world_from_optical: Isometry3<f64>,
        path: &Path,
    ) -> Result<Camera> {
        Camera::new(
            name,
            self.intrinsics(),
            self.distortion(path)?,
            world_from_optical,
        )
    }
}

/// The first non-empty YAML document.
fn first_document(yaml: &str) -> std::result::Result<Value, String> {
    for document in serde_yaml::Deserializer::from_str(yaml) {
        let value =
            Value::deserialize(document).map_err(|e| format!("YAML does not parse: {e}"))?;
        if !value.is_null() {
            return Ok(value);
        }
    }
    Err("the file is empty".into())
}

fn field<'a>(doc: &'a Value, name: &str) -> std::result::Result<&'a Value, String> {
    doc.get(name).ok_or_else(|| format!("missing field {name}"))
}

fn size(doc: &Value, name: &str) -> std::result::Result<u32, String> {
    let v = field(doc, name)?;
    match v.as_u64() {
        Some(n) if n > 0 && n <= u32::MAX as u64 => Ok(n as u32),
        _ => Err(format!("{name} must be a positive integer, got {v:?}")),
    }
}

fn numbers(v: &Value, name: &str) -> std::result::Result<Vec<f64>, String> {
    let seq = v
        .as_sequence()
        .ok_or_else(|| format!("{name} is not a list of numbers"))?;
    seq.iter()
        .enumerate()
        .map(|(i, x)| {
            x.as_f64()
                .ok_or_else(|| format!("{name}[{i}] is not a number: {x:?}"))
        })
        .collect()
}

/// A `{rows, cols, data}` matrix; `shape` is checked when given.
fn matrix(
    doc: &Value,
    name: &str,
    shape: Option<(u64, u64)>,
) -> std::result::Result<Vec<f64>, String> {
    let m = field(doc, name)?;
    let dim = |d: &str| {
        field(m, d)
            .map_err(|_| format!("missing field {name}.{d}"))?
            .as_u64()
            .ok_or_else(|| format!("{name}.{d} is not a non-negative integer"))
    };
    let (rows, cols) = (dim("rows")?, dim("cols")?);
    let data = numbers(
        field(m, "data").map_err(|_| format!("missing field {name}.data"))?,
        name,
    )?;
    if let Some((r, c)) = shape {
        if (rows, cols) != (r, c) {
            return Err(format!("{name} is {rows}x{cols}, expected {r}x{c}"));
        }
    }
    if rows.checked_mul(cols) != Some(data.len() as u64) {
        return Err(format!(
            "{name} is {rows}x{cols} but has {} values",
            data.len()
        ));
    }
    Ok(data)
}

fn check_camera_matrix(k: &[f64; 9], name: &str) -> std::result::Result<(), String> {
    if let Some(i) = k.iter().position(|c| !c.is_finite()) {
        return Err(format!("{name}[{i}] = {} is not finite", k[i]));
    }
    if !(k[0] > 0.0 && k[4] > 0.0) {
        return Err(format!(
            "{name}: fx = {} and fy = {} must be > 0 (is the camera calibrated?)",
            k[0], k[4]
        ));
    }
    if k[1].abs() > 1e-9 * k[0] {
        return Err(format!("{name}: skew {} is not supported", k[1]));
    }
    if k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0 {
        return Err(format!(
            "{name}: must have the form [fx 0 cx; 0 fy cy; 0 0 1], got {k:?}"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CALIBRATION_YAML: &str = "\
image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [ 635.19618,    0.     ,  333.6853 ,
            0.     ,  636.44763,  236.07493,
            0.     ,    0.     ,    1.     ]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.281573, 0.071456, 0.000109, -0.000214, 0.000000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1., 0., 0.,
         0., 1., 0.,
         0., 0., 1.]
projection_matrix:
  rows: 3
  cols: 4
  data: [ 540.2, 0., 330.1, 0.,
          0., 580.7, 236.4, 0.,
          0., 0., 1., 0.]
";

    const MESSAGE_YAML: &str = "\
header:
  seq: 12
  stamp:
    secs: 1700000000
    nsecs: 5000
  frame_id: \"camera_optical_frame\"
height: 480
width: 640
distortion_model: \"plumb_bob\"
D: [-0.281573, 0.071456, 0.000109, -0.000214]
K: [635.19618, 0.0, 333.6853, 0.0, 636.44763, 236.07493, 0.0, 0.0, 1.0]
R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
P: [540.2, 0.0, 330.1, 0.0, 0.0, 580.7, 236.4, 0.0, 0.0, 0.0, 1.0, 0.0]
binning_x: 0
binning_y: 0
roi:
  x_offset: 0
  y_offset: 0
  height: 0
  width: 0
  do_rectify: False
---
";

    fn path() -> &'static Path {
        Path::new("cam0.yaml")
    }

    fn message(result: Result<impl std::fmt::Debug>) -> String {
        match result {
            Err(CheckerError::CameraInfo { path: p, message }) => {
                assert_eq!(p, path());
                message
            }
            other => panic!("expected a CameraInfo error, got {other:?}"),
        }
    }

    #[test]
    fn parses_the_camera_calibration_form() {
        let info = CameraInfo::parse(CALIBRATION_YAML, path()).unwrap();
        assert_eq!((info.width, info.height), (640, 480));
        assert_eq!(info.distortion_model, "plumb_bob");
        let k = info.intrinsics();
        assert_eq!(
            (k.fx, k.fy, k.cx, k.cy),
            (635.19618, 636.44763, 333.6853, 236.07493)
        );
        let d = info.distortion(path()).unwrap().unwrap();
        assert_eq!(
            d,
            Distortion {
                k1: -0.281573,
                k2: 0.071456,
                p1: 0.000109,
                p2: -0.000214,
                k3: 0.0
            }
        );
        let cam = info.camera("cam0", Isometry3::identity(), path()).unwrap();
        assert_eq!(cam.width(), 640);
    }

    #[test]
    fn parses_the_message_form() {
        let info = CameraInfo::parse(MESSAGE_YAML, path()).unwrap();
        let reference = CameraInfo::parse(CALIBRATION_YAML, path()).unwrap();
        assert_eq!(info.intrinsics(), reference.intrinsics());
        // Four coefficients: k3 = 0.
        assert_eq!(
            info.distortion(path()).unwrap(),
            reference.distortion(path()).unwrap()
        );
        // ROS 2 spelling.
        let ros2 = MESSAGE_YAML.replace("\nD:", "\nd:").replace("\nK:", "\nk:");
        assert_eq!(CameraInfo::parse(&ros2, path()).unwrap(), info);
    }

    #[test]
    fn zero_or_missing_coefficients_mean_no_distortion() {
        let zero = MESSAGE_YAML.replace("D: [-0.281573, 0.071456, 0.000109, -0.000214]", "D: []");
        let info = CameraInfo::parse(&zero, path()).unwrap();
        assert_eq!(info.distortion(path()).unwrap(), None);
        let zero =
            CALIBRATION_YAML.replace("-0.281573, 0.071456, 0.000109, -0.000214", "0, 0, 0, 0");
        let info = CameraInfo::parse(&zero, path()).unwrap();
        assert_eq!(info.distortion(path()).unwrap(), None);
    }

    #[test]
    fn missing_fields_are_named() {
        let no_k = CALIBRATION_YAML.replace("camera_matrix:", "camera_matrx:");
        assert!(message(CameraInfo::parse(&no_k, path())).contains("camera_matrix"));
        let no_h = CALIBRATION_YAML.replace("image_height: 480\n", "");
        assert!(message(CameraInfo::parse(&no_h, path())).contains("image_height"));
        let no_k = MESSAGE_YAML.replace("\nK:", "\nKK:");
        assert!(message(CameraInfo::parse(&no_k, path())).contains("K"));
        let short = CALIBRATION_YAML.replace("cols: 5", "cols: 4");
        assert!(message(CameraInfo::parse(&short, path())).contains("distortion_coefficients"));
        let bad = MESSAGE_YAML.replace("width: 640", "width: -3");
        assert!(message(CameraInfo::parse(&bad, path())).contains("width"));
        let uncalibrated = MESSAGE_YAML.replace("K: [635.19618", "K: [0.0");
        assert!(message(CameraInfo::parse(&uncalibrated, path())).contains("fx"));
        assert!(message(CameraInfo::parse("", path())).contains("empty"));
        assert!(message(CameraInfo::parse("[1, 2", path())).contains("parse"));
    }

    #[test]
    fn other_distortion_models_are_rejected_by_name() {
        let yaml = CALIBRATION_YAML
            .replace("plumb_bob", "equidistant")
            .replace("cols: 5", "cols: 4")
            .replace(", 0.000000]", "]");
        let info = CameraInfo::parse(&yaml, path()).unwrap();
        assert!(message(info.distortion(path())).contains("'equidistant'"));
        let mut info = CameraInfo::parse(CALIBRATION_YAML, path()).unwrap();
        info.distortion_model = "rational_polynomial".into();
        info.d.extend([0.0, 0.0, 0.0]);
        assert!(info.distortion(path()).unwrap().is_some());
        info.d[6] = 0.01;
        assert!(message(info.distortion(path())).contains("rational_polynomial"));
    }

    #[test]
    fn load_reports_io_errors_and_reads_files() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nope.yaml");
        assert!(matches!(
            CameraInfo::load(&missing),
            Err(CheckerError::Io { .. })
        ));
        let file = dir.path().join("cam.yaml");
        std::fs::write(&file, CALIBRATION_YAML).unwrap();
        assert_eq!(CameraInfo::load(&file).unwrap().width, 640);
    }
}
