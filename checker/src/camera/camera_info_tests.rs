//! Tests of the camera_info reader: both layouts, every distortion model, binning and ROI,
//! rectified streams.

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
    let zero = CALIBRATION_YAML.replace("-0.281573, 0.071456, 0.000109, -0.000214", "0, 0, 0, 0");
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
    assert_eq!(rational, crate::camera::test_lenses::rational());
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
    // An unknown (or misspelled) model is refused even with zero coefficients: an ideal
    // fisheye's zeros are not "no distortion".
    for name in ["kannala_brandt", "fisheye", "Equidistant"] {
        assert!(message(with(name, "[0, 0, 0, 0]")).contains(&format!("'{name}'")));
        assert!(message(with(name, "[]")).contains(&format!("'{name}'")));
    }
    assert!(message(with("", "[0.1, 0, 0, 0, 0]")).contains("model ''"));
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

#[test]
fn a_rectified_stream_counts_its_black_fill_as_unseen() {
    // R turned 6° and a wider P (alpha = 1 rectification): corners of the rectified image
    // have no raw source; image_proc fills them black in reference and live frames alike.
    let a = 6f64.to_radians();
    let (c, s_) = (a.cos(), a.sin());
    let yaml = MESSAGE_YAML
        .replace(
            "R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]",
            &format!("R: [{c}, 0.0, {s_}, 0.0, 1.0, 0.0, {}, 0.0, {c}]", -s_),
        )
        .replace(
            "P: [540.2, 0.0, 330.1, 0.0, 0.0, 580.7, 236.4, 0.0,",
            "P: [480.0, 0.0, 320.0, 0.0, 0.0, 480.0, 240.0, 0.0,",
        );
    let info = CameraInfo::parse(&yaml, path()).unwrap();
    let cam = info
        .camera_for(ImageStream::Rectified, "c", Isometry3::identity(), path())
        .unwrap();
    let rect = crate::camera::Rectifier::new(&cam);
    assert!(rect.is_identity(), "the frames are not rectified again");
    let valid = rect.valid();
    let total = 640 * 480;
    assert!(
        valid.count() < total && valid.count() > total / 2,
        "{}",
        valid.count()
    );
    // Brute force, pixel by pixel: the raw source of the ray, found by projecting a point
    // along it with the raw camera (distortion included).
    let raw = info
        .camera_for(ImageStream::Raw, "c", Isometry3::identity(), path())
        .unwrap();
    let mut disagree = 0;
    for v in (0..480).step_by(3) {
        for u in (0..640).step_by(3) {
            let ray = cam.pixel_ray(u as f64, v as f64);
            let p = nalgebra::Point3::from(ray * 2.0);
            let q = raw.optical_from_world() * p;
            let inside = q.z > 0.0 && {
                let ideal = raw.intrinsics().denormalize(q.x / q.z, q.y / q.z);
                let src = raw.distorted_pixel(ideal.x, ideal.y);
                src.x >= 0.0 && src.x <= 639.0 && src.y >= 0.0 && src.y <= 479.0
            };
            if inside != valid.get(u, v) {
                disagree += 1;
            }
        }
    }
    assert_eq!(disagree, 0);
    assert!(!valid.get(0, 0) && valid.get(320, 240));
}

#[test]
fn a_calibration_filled_from_message_fields_is_checked_like_a_file() {
    let parsed = CameraInfo::parse(MESSAGE_YAML, path()).unwrap();
    // The same fields as a message delivers them, R and P all zero (an uncalibrated driver).
    let mut fields = parsed.clone();
    fields.r = [0.0; 9];
    fields.p = [0.0; 12];
    let checked = fields.checked(path()).unwrap();
    assert_eq!(checked.r, IDENTITY);
    let k = &parsed.k;
    assert_eq!(
        checked.p,
        [
            k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0
        ]
    );
    assert_eq!(parsed.clone().checked(path()).unwrap(), parsed);
    let bad = |edit: fn(&mut CameraInfo)| {
        let mut c = parsed.clone();
        edit(&mut c);
        message(c.checked(path()))
    };
    assert!(bad(|c| c.width = 0).contains("size"));
    assert!(bad(|c| c.k[0] = 0.0).contains("fx"));
    assert!(bad(|c| c.k[2] = f64::NAN).contains("not finite"));
    assert!(bad(|c| c.d.push(f64::INFINITY)).contains("d["));
    assert!(
        bad(|c| c.roi = Roi {
            x_offset: 600,
            y_offset: 0,
            width: 100,
            height: 10
        })
        .contains("roi")
    );
    assert!(bad(|c| c.binning_x = 100_000).contains("binning"));
}
