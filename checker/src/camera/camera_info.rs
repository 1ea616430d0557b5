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
use serde_norway::Value;

use super::distortion::Distortion;
use super::pinhole::{Camera, Intrinsics, RawSource};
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

    /// A calibration whose fields were filled from a `sensor_msgs/CameraInfo` message, checked
    /// as a parsed file is: a positive size, a calibrated camera matrix, finite distortion,
    /// a ROI inside the image and binning that leaves a pixel. An all-zero `R` becomes the
    /// identity and an all-zero `P` becomes `K` with a zero fourth column (what uncalibrated
    /// drivers publish). `source` (a topic, say) names errors.
    pub fn checked(mut self, source: &Path) -> Result<Self> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: source.to_path_buf(),
            message,
        };
        if self.width == 0 || self.height == 0 {
            return Err(fail(format!(
                "size {}x{} must be positive",
                self.width, self.height
            )));
        }
        check_camera_matrix(&self.k, "k").map_err(fail)?;
        check_finite(&self.d, "d").map_err(fail)?;
        self.normalize_r();
        if self.p.iter().all(|&c| c == 0.0) {
            self.p = projection_of(&self.k);
        }
        self.check_window().map_err(fail)?;
        Ok(self)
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
        check_finite(&d, n.d)?;
        Ok(CameraInfo {
            width,
            height,
            k,
            d,
            distortion_model,
            r: IDENTITY,
            p: projection_of(&k),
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
    /// (or of an empty model name, as uncalibrated drivers publish), give `None`; an ideal
    /// fisheye (all zero) is still a fisheye. Any other model name, whatever its coefficients,
    /// and any other count is a [`CheckerError::CameraInfo`] naming the model.
    pub fn distortion(&self, path: &Path) -> Result<Option<Distortion>> {
        let fail = |message: String| CheckerError::CameraInfo {
            path: path.to_path_buf(),
            message,
        };
        let d = &self.d;
        let model = self.distortion_model.as_str();
        let zero = d.iter().all(|&c| c == 0.0);
        // An unknown name is refused whatever the coefficients: zero coefficients of a model
        // argus does not know need not mean "no distortion" (a fisheye's do not).
        if !matches!(
            model,
            "plumb_bob" | "rational_polynomial" | "equidistant" | ""
        ) {
            return Err(fail(format!(
                "distortion model '{model}' is not supported (plumb_bob, rational_polynomial, \
                 equidistant)"
            )));
        }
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
                let source = RawSource {
                    intrinsics: self.intrinsics(),
                    distortion: self.distortion(path)?,
                    rotation: r,
                };
                Camera::new(name, k, None, world_from_optical * rect)?.rectified_from(source)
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
    for document in serde_norway::Deserializer::from_str(yaml) {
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
    if let Some((r, c)) = shape
        && (rows, cols) != (r, c)
    {
        return Err(format!("{name} is {rows}x{cols}, expected {r}x{c}"));
    }
    if rows.checked_mul(cols) != Some(data.len() as u64) {
        return Err(format!(
            "{name} is {rows}x{cols} but has {} values",
            data.len()
        ));
    }
    Ok(data)
}

/// `P` of a monocular camera without rectification: `K` with a zero fourth column.
fn projection_of(k: &[f64; 9]) -> [f64; 12] {
    [
        k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0,
    ]
}

/// Every value of the list `name` is finite.
fn check_finite(values: &[f64], name: &str) -> std::result::Result<(), String> {
    match values.iter().position(|c| !c.is_finite()) {
        Some(i) => Err(format!("{name}[{i}] = {} is not finite", values[i])),
        None => Ok(()),
    }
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
#[path = "camera_info_tests.rs"]
mod tests;
