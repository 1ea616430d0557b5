//! `sensor_msgs/CameraInfo` to the checker's calibration, used in full (K, D, R, P, binning,
//! ROI), and the check that a published calibration agrees with the cell's camera.
//!
//! A camera whose driver publishes a calibration the cell file does not have is not used as
//! is: the node reports the first field that differs, in one line, and treats the camera as
//! one that cannot vouch for anything until they agree.

use std::path::Path;

use argus_checker::Camera;
use argus_checker::camera::{CameraInfo as Calibration, ImageStream, Intrinsics};
use nalgebra::Isometry3;

use crate::error::MessageError;
use crate::msgs::CameraInfo;

/// Largest difference, in pixels, between a published intrinsic (`fx`, `fy`, `cx`, `cy`) and
/// the cell's that still counts as the same calibration.
pub const INTRINSICS_TOLERANCE_PX: f64 = 0.05;

/// Largest difference between a published distortion coefficient and the cell's.
pub const DISTORTION_TOLERANCE: f64 = 1e-6;

/// The calibration of `msg`, checked as a `camera_info` file is; `topic` names errors.
///
/// # Errors
///
/// An uncalibrated or malformed calibration (zero size, `fx ≤ 0`, values not finite, a ROI
/// outside the image, binning that leaves no pixel).
pub fn calibration(msg: &CameraInfo, topic: &str) -> Result<Calibration, MessageError> {
    Calibration {
        width: msg.width,
        height: msg.height,
        k: msg.k,
        d: msg.d.clone(),
        distortion_model: msg.distortion_model.clone(),
        r: msg.r,
        p: msg.p,
        binning_x: msg.binning_x,
        binning_y: msg.binning_y,
        roi: argus_checker::camera::Roi {
            x_offset: msg.roi.x_offset,
            y_offset: msg.roi.y_offset,
            width: msg.roi.width,
            height: msg.roi.height,
        },
    }
    .checked(Path::new(topic))
    .map_err(MessageError::Calibration)
}

/// The camera of `stream`'s images (raw: K and D; rectified: P and R) that `msg` describes, at
/// `world_from_optical`.
///
/// # Errors
///
/// What [`calibration`] refuses, an unknown distortion model, or a rectified stream whose
/// `P` is not a monocular projection.
pub fn camera(
    msg: &CameraInfo,
    topic: &str,
    stream: ImageStream,
    name: &str,
    world_from_optical: Isometry3<f64>,
) -> Result<Camera, MessageError> {
    calibration(msg, topic)?
        .camera_for(stream, name, world_from_optical, Path::new(topic))
        .map_err(MessageError::Calibration)
}

/// The first way the published camera differs from the cell's, as one line, or `None` when
/// they agree: the image size exactly, `fx`, `fy`, `cx`, `cy` within
/// [`INTRINSICS_TOLERANCE_PX`], the distortion model and coefficients within
/// [`DISTORTION_TOLERANCE`].
pub fn disagreement(cell: &Camera, published: &Camera) -> Option<String> {
    let (a, b): (&Intrinsics, &Intrinsics) = (cell.intrinsics(), published.intrinsics());
    if (a.width, a.height) != (b.width, b.height) {
        return Some(format!(
            "image size {}x{} published, {}x{} in the cell",
            b.width, b.height, a.width, a.height
        ));
    }
    for (what, x, y) in [
        ("fx", a.fx, b.fx),
        ("fy", a.fy, b.fy),
        ("cx", a.cx, b.cx),
        ("cy", a.cy, b.cy),
    ] {
        if !within(x, y, INTRINSICS_TOLERANCE_PX) {
            return Some(format!("{what} {y} published, {x} in the cell"));
        }
    }
    let coefficients = |c: &Camera| {
        c.distortion()
            .filter(|d| !d.is_zero())
            .map(|d| (d.model(), d.coefficients()))
    };
    match (coefficients(cell), coefficients(published)) {
        (None, None) => None,
        (Some((m, _)), None) => Some(format!("no distortion published, {m} in the cell")),
        (None, Some((m, _))) => Some(format!("{m} distortion published, none in the cell")),
        (Some((ma, ca)), Some((mb, cb))) => {
            if ma != mb {
                return Some(format!("{mb} distortion published, {ma} in the cell"));
            }
            ca.iter()
                .zip(&cb)
                .find(|((_, x), (_, y))| !within(*x, *y, DISTORTION_TOLERANCE))
                .map(|((name, x), (_, y))| format!("{name} {y} published, {x} in the cell"))
        }
    }
}

/// `|x − y| ≤ tolerance`; false when either is NaN (a NaN never agrees).
fn within(x: f64, y: f64, tolerance: f64) -> bool {
    (x - y).abs() <= tolerance
}
