//! `sensor_msgs/Image` and `CompressedImage` to and from the RGB frames the checker takes.
//!
//! Raw encodings read: `rgb8`, `bgr8`, `rgba8`, `bgra8` (alpha dropped), `mono8` / `8UC1`
//! (grey copied to the three channels) and `mono16` / `16UC1`. A 16-bit value `v` becomes the
//! 8-bit grey `round(v / 257)`, so 0 stays 0 and 65535 becomes 255 with every step of the
//! 8-bit scale equally wide; byte order from `is_bigendian`. Compressed images are PNG or
//! JPEG, told by the `format` field (`png`, `jpeg`, or image_transport's
//! `"rgb8; jpeg compressed bgr8"`), decoded to RGB whatever their channel layout. Anything
//! else is an error naming what was wrong, never a guess.

use image::{ImageFormat, RgbImage};

use crate::error::MessageError;
use crate::msgs::{CompressedImage, Header, Image};

/// The RGB frame of a raw image message.
///
/// # Errors
///
/// An unknown encoding, a zero size, a row step shorter than a row, or data that is not
/// `step · height` bytes.
pub fn rgb_from_image(msg: &Image) -> Result<RgbImage, MessageError> {
    let (w, h) = (msg.width, msg.height);
    if w == 0 || h == 0 {
        return Err(MessageError::ImageSize {
            width: w,
            height: h,
        });
    }
    let layout = match msg.encoding.as_str() {
        "rgb8" => Layout::Rgb { bpp: 3 },
        "rgba8" => Layout::Rgb { bpp: 4 },
        "bgr8" => Layout::Bgr { bpp: 3 },
        "bgra8" => Layout::Bgr { bpp: 4 },
        "mono8" | "8UC1" => Layout::Mono8,
        "mono16" | "16UC1" => Layout::Mono16 {
            big: msg.is_bigendian != 0,
        },
        other => {
            return Err(MessageError::Encoding {
                encoding: other.to_owned(),
            });
        }
    };
    let bpp = layout.bytes_per_pixel();
    let row = w as usize * bpp;
    let need = u64::from(msg.step) * u64::from(h);
    if (msg.step as usize) < row || msg.data.len() as u64 != need {
        return Err(MessageError::ImageData {
            encoding: msg.encoding.clone(),
            width: w,
            height: h,
            step: msg.step,
            bytes: msg.data.len(),
        });
    }
    let mut out = Vec::with_capacity(w as usize * h as usize * 3);
    for line in msg.data.chunks_exact(msg.step as usize) {
        let line = &line[..row];
        match layout {
            Layout::Rgb { bpp } => {
                for p in line.chunks_exact(bpp) {
                    out.extend_from_slice(&[p[0], p[1], p[2]]);
                }
            }
            Layout::Bgr { bpp } => {
                for p in line.chunks_exact(bpp) {
                    out.extend_from_slice(&[p[2], p[1], p[0]]);
                }
            }
            Layout::Mono8 => {
                for &g in line {
                    out.extend_from_slice(&[g; 3]);
                }
            }
            Layout::Mono16 { big } => {
                for p in line.chunks_exact(2) {
                    let v = if big {
                        u16::from_be_bytes([p[0], p[1]])
                    } else {
                        u16::from_le_bytes([p[0], p[1]])
                    };
                    out.extend_from_slice(&[grey_of_16(v); 3]);
                }
            }
        }
    }
    RgbImage::from_raw(w, h, out).ok_or(MessageError::ImageSize {
        width: w,
        height: h,
    })
}

/// How the bytes of one pixel are laid out.
#[derive(Clone, Copy)]
enum Layout {
    /// Red, green, blue first, `bpp` bytes a pixel.
    Rgb { bpp: usize },
    /// Blue, green, red first, `bpp` bytes a pixel.
    Bgr { bpp: usize },
    /// One grey byte.
    Mono8,
    /// One 16-bit grey value.
    Mono16 { big: bool },
}

impl Layout {
    fn bytes_per_pixel(self) -> usize {
        match self {
            Layout::Rgb { bpp } | Layout::Bgr { bpp } => bpp,
            Layout::Mono8 => 1,
            Layout::Mono16 { .. } => 2,
        }
    }
}

/// `round(v / 257)`: the 8-bit grey of a 16-bit value.
pub fn grey_of_16(v: u16) -> u8 {
    ((u32::from(v) + 128) / 257) as u8
}

/// The RGB frame of a compressed image message (PNG or JPEG).
///
/// # Errors
///
/// A format that is neither, or data that does not decode.
pub fn rgb_from_compressed(msg: &CompressedImage) -> Result<RgbImage, MessageError> {
    let f = msg.format.to_ascii_lowercase();
    // image_transport writes "ORIG_PIXFMT; CODEC compressed ..."; the codec follows the ';'.
    let codec = f.split(';').nth(1).unwrap_or(&f);
    let format = if codec.contains("png") {
        ImageFormat::Png
    } else if codec.contains("jpeg") || codec.contains("jpg") {
        ImageFormat::Jpeg
    } else {
        return Err(MessageError::Compression {
            format: msg.format.clone(),
        });
    };
    let decoded = image::load_from_memory_with_format(&msg.data, format).map_err(|e| {
        MessageError::Decode {
            format: msg.format.clone(),
            reason: e.to_string(),
        }
    })?;
    Ok(decoded.into_rgb8())
}

/// An `rgb8` image message of `frame` (for overlays and test publishers).
pub fn image_from_rgb(frame: &RgbImage, header: Header) -> Image {
    Image {
        header,
        height: frame.height(),
        width: frame.width(),
        encoding: "rgb8".to_owned(),
        is_bigendian: 0,
        step: frame.width() * 3,
        data: frame.as_raw().clone(),
    }
}

/// A PNG-compressed image message of `frame`.
///
/// # Errors
///
/// The encoder failed (it does not for a valid image).
pub fn compressed_png(frame: &RgbImage, header: Header) -> Result<CompressedImage, MessageError> {
    let mut data = Vec::new();
    frame
        .write_to(&mut std::io::Cursor::new(&mut data), ImageFormat::Png)
        .map_err(|e| MessageError::Encode {
            format: "png".to_owned(),
            reason: e.to_string(),
        })?;
    Ok(CompressedImage {
        header,
        format: "rgb8; png compressed rgb8".to_owned(),
        data,
    })
}

#[cfg(test)]
#[path = "image_msg_tests.rs"]
mod tests;
