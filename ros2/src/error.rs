//! What can be wrong with a message argus receives: each error names the field and what was
//! found, in one line fit for `/diagnostics` and the log.

use thiserror::Error;

/// A message argus cannot use.
#[derive(Debug, Error)]
pub enum MessageError {
    /// An image with no pixels.
    #[error("image of {width}x{height} pixels has none")]
    ImageSize {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
    },
    /// A raw image encoding argus does not read.
    #[error(
        "image encoding '{encoding}' is not read (rgb8, bgr8, rgba8, bgra8, mono8, 8UC1, mono16, 16UC1 are)"
    )]
    Encoding {
        /// The encoding given.
        encoding: String,
    },
    /// Raw image data that does not fit its size and row step.
    #[error(
        "{encoding} image {width}x{height} with row step {step} has {bytes} bytes of data, expected step x height with step >= a row"
    )]
    ImageData {
        /// The encoding.
        encoding: String,
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// Bytes per row given.
        step: u32,
        /// Bytes of data given.
        bytes: usize,
    },
    /// A compressed image that is neither PNG nor JPEG.
    #[error("compressed image format '{format}' is neither png nor jpeg")]
    Compression {
        /// The format field.
        format: String,
    },
    /// Compressed data that does not decode.
    #[error("compressed image ({format}) does not decode: {reason}")]
    Decode {
        /// The format field.
        format: String,
        /// The decoder's message.
        reason: String,
    },
    /// A frame the encoder refused (for images argus publishes).
    #[error("frame does not encode as {format}: {reason}")]
    Encode {
        /// The format.
        format: String,
        /// The encoder's message.
        reason: String,
    },
    /// A joint state whose lists do not match its names.
    #[error("joint state has {names} names but {positions} positions")]
    JointLists {
        /// Names given.
        names: usize,
        /// Positions given.
        positions: usize,
    },
    /// A joint named twice in one joint state.
    #[error("joint state names '{name}' twice")]
    DuplicateJoint {
        /// The name.
        name: String,
    },
    /// A calibration the checker refuses (uncalibrated, malformed, or not for this stream).
    #[error("camera_info: {0}")]
    Calibration(#[source] argus_checker::CheckerError),
    /// A joint state the robot model refuses (a joint missing, a value not finite or out of
    /// limits, a mimic joint that disagrees with its driver).
    #[error("joint state: {0}")]
    Joints(#[source] argus_checker::CheckerError),
}
