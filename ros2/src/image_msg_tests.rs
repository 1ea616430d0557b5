//! Raw and compressed image messages against frames built by hand.

use image::{Rgb, RgbImage};

use super::*;
use crate::msgs::Time;

fn header() -> Header {
    Header::new(Time::from_nanos(1_500_000_000), "cam0_optical")
}

/// A 5×3 frame with a distinct colour per pixel.
fn frame() -> RgbImage {
    RgbImage::from_fn(5, 3, |x, y| {
        Rgb([(10 * x) as u8, (50 + 20 * y) as u8, (x + y) as u8])
    })
}

fn raw(encoding: &str, width: u32, height: u32, step: u32, data: Vec<u8>) -> Image {
    Image {
        header: header(),
        height,
        width,
        encoding: encoding.into(),
        is_bigendian: 0,
        step,
        data,
    }
}

#[test]
fn colour_encodings_give_the_same_frame() {
    let f = frame();
    assert_eq!(rgb_from_image(&image_from_rgb(&f, header())).unwrap(), f);
    let mut bgr = Vec::new();
    let mut bgra = Vec::new();
    let mut rgba = Vec::new();
    for p in f.pixels() {
        let [r, g, b] = p.0;
        bgr.extend([b, g, r]);
        bgra.extend([b, g, r, 255]);
        rgba.extend([r, g, b, 7]);
    }
    assert_eq!(rgb_from_image(&raw("bgr8", 5, 3, 15, bgr)).unwrap(), f);
    assert_eq!(rgb_from_image(&raw("bgra8", 5, 3, 20, bgra)).unwrap(), f);
    assert_eq!(rgb_from_image(&raw("rgba8", 5, 3, 20, rgba)).unwrap(), f);
}

#[test]
fn rows_padded_past_the_width_are_read_by_their_step() {
    let f = frame();
    let mut data = Vec::new();
    for y in 0..3 {
        for x in 0..5 {
            data.extend(f.get_pixel(x, y).0);
        }
        data.extend([0xAA; 5]); // padding to a 20-byte step
    }
    assert_eq!(rgb_from_image(&raw("rgb8", 5, 3, 20, data)).unwrap(), f);
}

#[test]
fn grey_is_copied_to_every_channel_and_sixteen_bits_are_rounded_to_eight() {
    let g = rgb_from_image(&raw("mono8", 2, 1, 2, vec![3, 200])).unwrap();
    assert_eq!(g.as_raw(), &vec![3, 3, 3, 200, 200, 200]);
    assert_eq!(
        [0, 128, 129, 257, 32896, 65535].map(grey_of_16),
        [0, 0, 1, 1, 128, 255]
    );
    for v in [0u16, 1, 128, 129, 1000, 40000, 65534, 65535] {
        let exact = (f64::from(v) / 257.0).round();
        assert_eq!(f64::from(grey_of_16(v)), exact, "{v}");
    }
    let values = [0u16, 129, 65535];
    let le: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let be: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    let little = rgb_from_image(&raw("mono16", 3, 1, 6, le)).unwrap();
    let mut big = raw("16UC1", 3, 1, 6, be);
    big.is_bigendian = 1;
    let big = rgb_from_image(&big).unwrap();
    assert_eq!(little, big);
    assert_eq!(little.as_raw(), &vec![0, 0, 0, 1, 1, 1, 255, 255, 255]);
}

#[test]
fn a_message_that_does_not_fit_its_size_is_refused_naming_what_is_wrong() {
    let short = rgb_from_image(&raw("rgb8", 5, 3, 15, vec![0; 44])).unwrap_err();
    assert!(
        matches!(short, MessageError::ImageData { bytes: 44, .. }),
        "{short}"
    );
    let step = rgb_from_image(&raw("rgb8", 5, 3, 14, vec![0; 42])).unwrap_err();
    assert!(
        matches!(step, MessageError::ImageData { step: 14, .. }),
        "{step}"
    );
    let empty = rgb_from_image(&raw("rgb8", 0, 3, 0, Vec::new())).unwrap_err();
    assert!(matches!(empty, MessageError::ImageSize { .. }), "{empty}");
    let unknown = rgb_from_image(&raw("bayer_rggb8", 2, 2, 2, vec![0; 4])).unwrap_err();
    assert!(unknown.to_string().contains("bayer_rggb8"), "{unknown}");
    // One line each, fit for the diagnostics.
    for e in [short, step, empty, unknown] {
        assert!(!e.to_string().contains('\n'), "{e}");
    }
}

#[test]
fn compressed_png_and_jpeg_decode_and_other_formats_are_refused() {
    let f = frame();
    let png = compressed_png(&f, header()).unwrap();
    assert_eq!(rgb_from_compressed(&png).unwrap(), f);
    for format in ["png", "PNG", "bgr8; png compressed bgr8"] {
        let m = CompressedImage {
            format: format.into(),
            ..png.clone()
        };
        assert_eq!(rgb_from_compressed(&m).unwrap(), f, "{format}");
    }
    // JPEG is lossy: a flat frame comes back within a few grey levels.
    let flat = RgbImage::from_pixel(16, 16, Rgb([120, 60, 200]));
    let mut jpeg = Vec::new();
    flat.write_to(
        &mut std::io::Cursor::new(&mut jpeg),
        image::ImageFormat::Jpeg,
    )
    .unwrap();
    let m = CompressedImage {
        header: header(),
        format: "rgb8; jpeg compressed bgr8".into(),
        data: jpeg,
    };
    let back = rgb_from_compressed(&m).unwrap();
    assert_eq!(back.dimensions(), (16, 16));
    for (a, b) in back.pixels().zip(flat.pixels()) {
        for c in 0..3 {
            assert!(
                (i32::from(a.0[c]) - i32::from(b.0[c])).abs() <= 4,
                "{a:?} {b:?}"
            );
        }
    }
    let tiff = CompressedImage {
        format: "tiff".into(),
        ..png.clone()
    };
    assert!(matches!(
        rgb_from_compressed(&tiff),
        Err(MessageError::Compression { .. })
    ));
    let garbage = CompressedImage {
        data: vec![1, 2, 3],
        ..png
    };
    assert!(matches!(
        rgb_from_compressed(&garbage),
        Err(MessageError::Decode { .. })
    ));
}
