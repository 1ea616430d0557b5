//! ROS `camera_info` YAML: the file `camera_calibration` writes, or a dumped
//! `sensor_msgs/CameraInfo` message.
//!
//! What is used depends on the images the camera delivers ([`ImageStream`]):
//!
//! - **raw** (`image_raw`, `image_color`): `K` and the distortion `D` describe the image; the
//!   checker rectifies it itself into the pinhole camera with the same `K` and no distortion
//!   (see [`super::Rectifier`]). `R` and `P` describe the rectified image the ROS pipeline
//!   would make, which the checker does not use.
//! - **rectified** (`image_rect`, `image_rect_color`, made by `image_proc` with `D`, `K`, `R`
//!   and `P`): the image is the pinhole camera with `P`'s focal lengths and principal point,
//!   rotated by `R` from the optical frame (`X_rect = R X_optical`), and no distortion. The
//!   second camera of a stereo pair (`P`'s `Tx` or `Ty` non-zero) is refused: its `P` is
//!   relative to the first camera, not to its own pose.
//!
//! `binning_x`/`binning_y` and `roi` (message form) crop and scale both, as ROS's
//! `image_geometry` does: the ROI first, then binning, `cx' = (cx − x_offset) / binning_x`,
//! `fx' = fx / binning_x`, image size `roi.width / binning_x` (0 binning is 1; an all-zero ROI
//! is the full image).

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion};
use serde::Deserialize;
use serde_yaml::Value;

use super::distortion::Distortion;
use super::pinhole::{Camera, Intrinsics};
use crate::{CheckerError, Result};

/// The parts of a ROS `camera_info` file the checker uses.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraInfo {
    /// Calibrated (full-resolution) image width, pixels.
    pub width: u32,
    /// Calibrated (full-resolution) image height, pixels.
    pub height: u32,
    /// Row-major camera matrix `[fx, 0, cx, 0, fy, cy, 0, 0, 1]`.
    pub k: [f64; 9],
    /// Distortion coefficients in the order of `distortion_model`.
    pub d: Vec<f64>,
    /// The distortion model name, e.g. `plumb_bob`.
    pub distortion_model: String,
    /// Row-major rectification rotation `R` (identity when absent or all zero).
    pub r: [f64; 9],
    /// Row-major projection matrix `P` of the rectified image (`K` with a zero fourth
    /// column when absent).
    pub p: [f64; 12],
    /// Horizontal binning (0 and 1 both mean none).
    pub binning_x: u32,
    /// Vertical binning (0 and 1 both mean none).
    pub binning_y: u32,
    /// Region of interest in full-resolution pixels (all zero: the full image).
    pub roi: Roi,
}

/// A `sensor_msgs/RegionOfInterest`: the sensor window the image shows, in full-resolution
/// (unbinned) pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Roi {
    /// Left column of the window.
    pub x_offset: u32,
    /// Top row of the window.
    pub y_offset: u32,
    /// Window width (0 together with the rest: the full image).
    pub width: u32,
    /// Window height.
    pub height: u32,
}

/// Which images a camera delivers: raw (distorted) or rectified by the ROS pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ImageStream {
    /// `image_raw` / `image_color`: `K` and `D`.
    #[default]
    Raw,
    /// `image_rect` / `image_rect_color`: `P` and `R`, no distortion.
    Rectified,
}

/// Tolerance of the checks that `R` is a rotation.
const ROTATION_TOLERANCE: f64 = 1e-6;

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
        let mut info = Self::build(doc, n, k, d)?;
        if doc.get("rectification_matrix").is_some() {
            info.r = fixed(
                matrix(doc, "rectification_matrix", Some((3, 3)))?,
                "rectification_matrix",
            )?;
        }
        if doc.get("projection_matrix").is_some() {
            info.p = fixed(
                matrix(doc, "projection_matrix", Some((3, 4)))?,
                "projection_matrix",
            )?;
        }
        info.normalize_r();
        Ok(info)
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
        let mut info = Self::build(doc, &n, k, d)?;
        let (r, p) = (pick("R", "r"), pick("P", "p"));
        if let Some(v) = doc.get(r) {
            info.r = fixed(numbers(v, r)?, r)?;
        }
        if let Some(v) = doc.get(p) {
            info.p = fixed(numbers(v, p)?, p)?;
        }
        info.normalize_r();
        info.binning_x = optional_u32(doc, "binning_x")?;
        info.binning_y = optional_u32(doc, "binning_y")?;
        if let Some(roi) = doc.get("roi") {
            let part = |name: &str| -> std::result::Result<u32, String> {
                optional_u32(roi, name).map_err(|e| format!("roi.{e}"))
            };
            info.roi = Roi {
                x_offset: part("x_offset")?,
                y_offset: part("y_offset")?,
                width: part("width")?,
                height: part("height")?,
            };
        }
        info.check_window()?;
        Ok(info)
    }

    /// An all-zero `R` (what drivers of uncalibrated monocular cameras publish) is the
    /// identity.
    fn normalize_r(&mut self) {
        if self.r.iter().all(|&c| c == 0.0) {
            self.r = IDENTITY;
        }
    }

    /// The ROI lies in the calibrated image and the binned window keeps at least a pixel.
    fn check_window(&self) -> std::result::Result<(), String> {
        let roi = &self.roi;
        if *roi != Roi::default() {
            if roi.width == 0 || roi.height == 0 {
                return Err(format!(
                    "roi {}x{} at ({}, {}): width and height must be > 0 (or the whole roi 0)",
                    roi.width, roi.height, roi.x_offset, roi.y_offset
                ));
            }
            let right = u64::from(roi.x_offset) + u64::from(roi.width);
            let bottom = u64::from(roi.y_offset) + u64::from(roi.height);
            if right > u64::from(self.width) || bottom > u64::from(self.height) {
                return Err(format!(
                    "roi {}x{} at ({}, {}) leaves the calibrated {}x{} image",
                    roi.width, roi.height, roi.x_offset, roi.y_offset, self.width, self.height
                ));
            }
        }
        let (w, h) = self.image_size();
        if w == 0 || h == 0 {
            return Err(format!(
                "binning {}x{} leaves no pixel of the {}x{} window",
                self.binning_x,
                self.binning_y,
                self.window().2,
                self.window().3
            ));
        }
        Ok(())
    }

    /// The window `(x_offset, y_offset, width, height)` in full-resolution pixels.
    fn window(&self) -> (u32, u32, u32, u32) {
        let roi = &self.roi;
        if *roi == Roi::default() {
            (0, 0, self.width, self.height)
        } else {
            (roi.x_offset, roi.y_offset, roi.width, roi.height)
        }
    }

    fn binning(&self) -> (u32, u32) {
        (self.binning_x.max(1), self.binning_y.max(1))
    }

    /// The size of the delivered images: the ROI divided by the binning.
    pub fn image_size(&self) -> (u32, u32) {
        let (_, _, w, h) = self.window();
        let (bx, by) = self.binning();
        (w / bx, h / by)
    }

    /// Pinhole intrinsics `(fx, fy, cx, cy)` of the full-resolution image, cropped to the ROI
    /// and binned.
    fn adjusted(&self, fx: f64, fy: f64, cx: f64, cy: f64) -> Intrinsics {
        let (x0, y0, _, _) = self.window();
        let (bx, by) = self.binning();
        let (bx, by) = (f64::from(bx), f64::from(by));
        let (width, height) = self.image_size();
        Intrinsics {
            fx: fx / bx,
            fy: fy / by,
            cx: (cx - f64::from(x0)) / bx,
            cy: (cy - f64::from(y0)) / by,
            width,
            height,
        }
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
            r: IDENTITY,
            p: [
                k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0,
            ],
            binning_x: 0,
            binning_y: 0,
            roi: Roi::default(),
        })
    }

    /// The intrinsics of the raw images: `fx = k[0]`, `cx = k[2]`, `fy = k[4]`, `cy = k[5]`,
    /// cropped to the ROI and binned, with the delivered image size.
    pub fn intrinsics(&self) -> Intrinsics {
        let k = &self.k;
        self.adjusted(k[0], k[4], k[2], k[5])
    }

    /// The intrinsics of the rectified images: `P`'s `fx' = p[0]`, `cx' = p[2]`,
    /// `fy' = p[5]`, `cy' = p[6]`, cropped to the ROI and binned; `path` names errors.
    ///
    /// `P` must have the form `[fx' 0 cx' 0; 0 fy' cy' 0; 0 0 1 0]` with `fx', fy' > 0`; a
    /// non-zero `Tx` or `Ty` (the second camera of a stereo pair) is refused.
    pub fn rectified_intrinsics(&self, path: &Path) -> Result<Intrinsics> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: path.to_path_buf(),
            message,
        };
        let p = &self.p;
        if let Some(i) = p.iter().position(|c| !c.is_finite()) {
            return Err(fail(format!("P[{i}] = {} is not finite", p[i])));
        }
        if !(p[0] > 0.0 && p[5] > 0.0) {
            return Err(fail(format!(
                "P: fx' = {} and fy' = {} must be > 0 for a rectified stream (is the camera \
                 calibrated?)",
                p[0], p[5]
            )));
        }
        if p[3] != 0.0 || p[7] != 0.0 {
            return Err(fail(format!(
                "P has Tx = {}, Ty = {}: the second camera of a stereo pair, whose P is relative \
                 to the first camera, is not supported as a rectified stream (use its raw stream)",
                p[3], p[7]
            )));
        }
        if p[1].abs() > 1e-9 * p[0]
            || p[4] != 0.0
            || p[8] != 0.0
            || p[9] != 0.0
            || p[10] != 1.0
            || p[11] != 0.0
        {
            return Err(fail(format!(
                "P must have the form [fx' 0 cx' 0; 0 fy' cy' 0; 0 0 1 0], got {p:?}"
            )));
        }
        Ok(self.adjusted(p[0], p[5], p[2], p[6]))
    }

    /// `R` as a rotation; `path` names errors. It must be orthonormal with determinant +1
    /// (within 1e-6).
    pub fn rectification(&self, path: &Path) -> Result<Rotation3<f64>> {
        let m = Matrix3::from_row_slice(&self.r);
        let orthonormal = (m * m.transpose() - Matrix3::identity()).abs().max();
        if !m.iter().all(|c| c.is_finite())
            || orthonormal > ROTATION_TOLERANCE
            || (m.determinant() - 1.0).abs() > ROTATION_TOLERANCE
        {
            return Err(CheckerError::CameraInfo {
                path: path.to_path_buf(),
                message: format!("R is not a rotation matrix: {:?}", self.r),
            });
        }
        Ok(Rotation3::from_matrix_unchecked(m))
    }

    /// The distortion of the raw images; `path` is only used in error messages.
    ///
    /// `plumb_bob` takes 5 coefficients (or 4, then `k3 = 0`), `rational_polynomial` 8 and
    /// `equidistant` 4. No coefficients, or all-zero coefficients of a radial–tangential model
    /// (also with an empty model name), give `None`; an ideal fisheye (all zero) is still a
    /// fisheye. Anything else is a [`CheckerError::CameraInfo`] naming the model.
    pub fn distortion(&self, path: &Path) -> Result<Option<Distortion>> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: path.to_path_buf(),
            message,
        };
        let d = &self.d;
        let model = self.distortion_model.as_str();
        let zero = d.iter().all(|&c| c == 0.0);
        if zero && model != "equidistant" {
            return Ok(None);
        }
        let distortion = match (model, d.len()) {
            ("plumb_bob", 4 | 5) => Distortion::PlumbBob {
                k1: d[0],
                k2: d[1],
                p1: d[2],
                p2: d[3],
                k3: d.get(4).copied().unwrap_or(0.0),
            },
            ("rational_polynomial", 8) => Distortion::RationalPolynomial {
                k1: d[0],
                k2: d[1],
                p1: d[2],
                p2: d[3],
                k3: d[4],
                k4: d[5],
                k5: d[6],
                k6: d[7],
            },
            ("equidistant", 4) => Distortion::Equidistant {
                k1: d[0],
                k2: d[1],
                k3: d[2],
                k4: d[3],
            },
            ("plumb_bob" | "rational_polynomial" | "equidistant", len) => {
                let need = match model {
                    "plumb_bob" => "4 or 5",
                    "rational_polynomial" => "8",
                    _ => "4",
                };
                return Err(fail(format!(
                    "{model} needs {need} coefficients, got {len}"
                )));
            }
            _ => {
                return Err(fail(format!(
                    "distortion model '{model}' is not supported (plumb_bob, \
                     rational_polynomial, equidistant)"
                )));
            }
        };
        Ok(Some(distortion))
    }

    /// The [`Camera`] of the raw images (these intrinsics and distortion) at
    /// `world_from_optical`.
    pub fn camera(
        &self,
        name: impl Into<String>,
        world_from_optical: Isometry3<f64>,
        path: &Path,
    ) -> Result<Camera> {
        self.camera_for(ImageStream::Raw, name, world_from_optical, path)
    }

    /// The [`Camera`] of `stream`'s images for a camera whose (raw) optical frame is at
    /// `world_from_optical`: for rectified images, [`CameraInfo::rectified_intrinsics`], no
    /// distortion, and the optical frame turned by `R` (`world_from_rect =
    /// world_from_optical · Rᵀ`).
    pub fn camera_for(
        &self,
        stream: ImageStream,
        name: impl Into<String>,
        world_from_optical: Isometry3<f64>,
        path: &Path,
    ) -> Result<Camera> {
        match stream {
            ImageStream::Raw => Camera::new(
                name,
                self.intrinsics(),
                self.distortion(path)?,
                world_from_optical,
            ),
            ImageStream::Rectified => {
                let k = self.rectified_intrinsics(path)?;
                let r = self.rectification(path)?;
                let rect = UnitQuaternion::from_rotation_matrix(&r.inverse());
                Camera::new(name, k, None, world_from_optical * rect)
            }
        }
    }
}

const IDENTITY: [f64; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

/// A list of exactly `N` numbers.
fn fixed<const N: usize>(v: Vec<f64>, name: &str) -> std::result::Result<[f64; N], String> {
    let len = v.len();
    v.try_into()
        .map_err(|_| format!("{name} has {len} values, expected {N}"))
}

/// An optional non-negative integer field (0 when absent).
fn optional_u32(doc: &Value, name: &str) -> std::result::Result<u32, String> {
    match doc.get(name) {
        None => Ok(0),
        Some(v) => v
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .ok_or_else(|| format!("{name} must be a non-negative integer, got {v:?}")),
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
            Distortion::PlumbBob {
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
    fn every_ros_distortion_model_loads_and_others_are_rejected_by_name() {
        let with = |model: &str, d: &str| {
            let yaml = MESSAGE_YAML
                .replace("\"plumb_bob\"", &format!("\"{model}\""))
                .replace(
                    "D: [-0.281573, 0.071456, 0.000109, -0.000214]",
                    &format!("D: {d}"),
                );
            CameraInfo::parse(&yaml, path()).unwrap().distortion(path())
        };
        let rational = with(
            "rational_polynomial",
            "[0.52, -2.6, 3e-4, -1e-4, 1.5, 0.4, -2.4, 1.45]",
        )
        .unwrap()
        .unwrap();
        assert_eq!(
            rational,
            Distortion::RationalPolynomial {
                k1: 0.52,
                k2: -2.6,
                p1: 3e-4,
                p2: -1e-4,
                k3: 1.5,
                k4: 0.4,
                k5: -2.4,
                k6: 1.45
            }
        );
        let fisheye = with("equidistant", "[-0.013, 0.021, -0.012, 0.002]")
            .unwrap()
            .unwrap();
        assert_eq!(fisheye.model(), "equidistant");
        // An ideal fisheye is still a fisheye; zero radial-tangential models are none.
        assert!(with("equidistant", "[0, 0, 0, 0]").unwrap().is_some());
        assert_eq!(
            with("rational_polynomial", "[0, 0, 0, 0, 0, 0, 0, 0]").unwrap(),
            None
        );
        assert_eq!(with("", "[]").unwrap(), None);
        assert!(message(with("rational_polynomial", "[0.1, 0, 0, 0, 0]")).contains("needs 8"));
        assert!(message(with("equidistant", "[0.1, 0, 0, 0, 0]")).contains("needs 4"));
        assert!(message(with("equidistant", "[]")).contains("needs 4"));
        assert!(message(with("plumb_bob", "[0.1, 0, 0]")).contains("needs 4 or 5"));
        assert!(message(with("kannala_brandt", "[0.1, 0, 0, 0]")).contains("'kannala_brandt'"));
    }

    #[test]
    fn binning_and_roi_crop_and_scale_k_and_p() {
        let yaml = MESSAGE_YAML
            .replace("binning_x: 0", "binning_x: 2")
            .replace("binning_y: 0", "binning_y: 2")
            .replace(
                "  x_offset: 0\n  y_offset: 0\n  height: 0\n  width: 0",
                "  x_offset: 100\n  y_offset: 40\n  height: 400\n  width: 501",
            );
        let info = CameraInfo::parse(&yaml, path()).unwrap();
        assert_eq!(info.image_size(), (250, 200));
        let k = info.intrinsics();
        assert_eq!((k.width, k.height), (250, 200));
        assert!((k.fx - 635.19618 / 2.0).abs() < 1e-12);
        assert!((k.fy - 636.44763 / 2.0).abs() < 1e-12);
        assert!((k.cx - (333.6853 - 100.0) / 2.0).abs() < 1e-12);
        assert!((k.cy - (236.07493 - 40.0) / 2.0).abs() < 1e-12);
        let p = info.rectified_intrinsics(path()).unwrap();
        assert!((p.fx - 540.2 / 2.0).abs() < 1e-12 && (p.cx - (330.1 - 100.0) / 2.0).abs() < 1e-12);
        assert!((p.fy - 580.7 / 2.0).abs() < 1e-12 && (p.cy - (236.4 - 40.0) / 2.0).abs() < 1e-12);
        assert_eq!((p.width, p.height), (250, 200));
        // A full-resolution pixel and its binned, cropped image see the same ray.
        let full = CameraInfo::parse(MESSAGE_YAML, path())
            .unwrap()
            .intrinsics();
        let (u, v) = (300.0, 250.0);
        let a = full.normalize(u, v);
        let b = k.normalize((u - 100.0) / 2.0, (v - 40.0) / 2.0);
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
        // One binned axis only.
        let yaml1 = MESSAGE_YAML.replace("binning_y: 0", "binning_y: 4");
        let info1 = CameraInfo::parse(&yaml1, path()).unwrap();
        assert_eq!(info1.image_size(), (640, 120));
        // A window that leaves the image, or a half-empty one, is refused by name.
        let out = MESSAGE_YAML
            .replace("  x_offset: 0\n", "  x_offset: 1\n")
            .replace("  height: 0\n  width: 0", "  height: 480\n  width: 640");
        assert!(message(CameraInfo::parse(&out, path())).contains("leaves the calibrated 640x480"));
        let half = MESSAGE_YAML.replace("  width: 0\n", "  width: 10\n");
        assert!(message(CameraInfo::parse(&half, path())).contains("roi 10x0"));
        let huge = MESSAGE_YAML.replace("binning_x: 0", "binning_x: 1000");
        assert!(message(CameraInfo::parse(&huge, path())).contains("binning 1000x0"));
        let bad = MESSAGE_YAML.replace("binning_x: 0", "binning_x: -1");
        assert!(message(CameraInfo::parse(&bad, path())).contains("binning_x"));
    }

    #[test]
    fn a_rectified_stream_is_the_camera_of_p_turned_by_r() {
        // R: 5° about the optical y axis, as stereo rectification makes.
        let a = 5f64.to_radians();
        let (c, s_) = (a.cos(), a.sin());
        let r = format!("R: [{c}, 0.0, {s_}, 0.0, 1.0, 0.0, {}, 0.0, {c}]", -s_);
        let yaml = MESSAGE_YAML.replace("R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]", &r);
        let info = CameraInfo::parse(&yaml, path()).unwrap();
        let pose = Isometry3::new(
            nalgebra::Vector3::new(1.0, 2.0, 3.0),
            nalgebra::Vector3::new(0.3, -0.2, 0.1),
        );
        let raw = info
            .camera_for(ImageStream::Raw, "c", pose, path())
            .unwrap();
        let rect = info
            .camera_for(ImageStream::Rectified, "c", pose, path())
            .unwrap();
        assert!(raw.distortion().is_some() && rect.distortion().is_none());
        // [u v w] = P · (R · X_optical, 1), by hand, against the rectified camera.
        let rm = Matrix3::from_row_slice(&info.r);
        for world in [
            nalgebra::Point3::new(1.2, 2.1, 5.0),
            nalgebra::Point3::new(0.4, 2.6, 4.2),
        ] {
            let x = rm * (pose.inverse() * world).coords;
            let (u, v) = (540.2 * x.x / x.z + 330.1, 580.7 * x.y / x.z + 236.4);
            let got = rect.project(&world).unwrap();
            assert!(
                (got.x - u).abs() < 1e-9 && (got.y - v).abs() < 1e-9,
                "{got} vs ({u}, {v})"
            );
        }
        // The second camera of a stereo pair, a P that is not a camera matrix, and an R that
        // is not a rotation are refused for rectified streams (the raw stream still loads).
        let right = yaml.replace(
            "P: [540.2, 0.0, 330.1, 0.0,",
            "P: [540.2, 0.0, 330.1, -32.4,",
        );
        let info = CameraInfo::parse(&right, path()).unwrap();
        assert!(info.camera_for(ImageStream::Raw, "c", pose, path()).is_ok());
        let e = message(info.camera_for(ImageStream::Rectified, "c", pose, path()));
        assert!(e.contains("Tx = -32.4"), "{e}");
        let skewed = yaml.replace(
            "0.0, 580.7, 236.4, 0.0, 0.0, 0.0, 1.0, 0.0]",
            "0.0, 580.7, 236.4, 0.0, 0.0, 0.0, 2.0, 0.0]",
        );
        let e = message(CameraInfo::parse(&skewed, path()).unwrap().camera_for(
            ImageStream::Rectified,
            "c",
            pose,
            path(),
        ));
        assert!(e.contains("P must have the form"), "{e}");
        let stretched = yaml.replace(
            "R: [",
            "R: [2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]\nX: [",
        );
        let e = message(CameraInfo::parse(&stretched, path()).unwrap().camera_for(
            ImageStream::Rectified,
            "c",
            pose,
            path(),
        ));
        assert!(e.contains("R is not a rotation"), "{e}");
        // All-zero R (uncalibrated monocular drivers) is the identity.
        let zero = MESSAGE_YAML.replace(
            "R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]",
            "R: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        );
        assert_eq!(CameraInfo::parse(&zero, path()).unwrap().r, IDENTITY);
    }

    #[test]
    fn the_calibration_form_reads_r_and_p_too() {
        let info = CameraInfo::parse(CALIBRATION_YAML, path()).unwrap();
        assert_eq!(info.r, IDENTITY);
        assert_eq!(info.p[0], 540.2);
        let k = info.rectified_intrinsics(path()).unwrap();
        assert_eq!((k.fx, k.fy, k.cx, k.cy), (540.2, 580.7, 330.1, 236.4));
        let bad = CALIBRATION_YAML.replace("rows: 3\n  cols: 4", "rows: 3\n  cols: 3");
        assert!(message(CameraInfo::parse(&bad, path())).contains("projection_matrix"));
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
