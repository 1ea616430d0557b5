//! Joint states and trajectories of the UR5 in the scenario library, converted both ways.

use std::path::Path;

use argus_checker::RobotModel;
use argus_checker::robot::LoadOptions;
use argus_planner::TimingLimits;
use argus_planner::replan::TimedMotion;
use argus_ros2::MessageError;
use argus_ros2::joint_state::{configuration, joint_state, seconds, stamp};
use argus_ros2::msgs::JointState;
use argus_ros2::trajectory::joint_trajectory;

fn ur5() -> RobotModel {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/library/robots/ur5.urdf");
    RobotModel::from_urdf_file(&urdf, &LoadOptions::default()).unwrap()
}

/// What a refused joint state must be.
type Expected = fn(&MessageError) -> bool;

const Q: [f64; 6] = [-0.9, -1.2, 1.4, -1.8, -1.5, 0.0];

#[test]
fn a_joint_state_is_read_by_name_in_any_order_with_extra_joints_ignored() {
    let robot = ur5();
    let mut msg = joint_state(&robot, 12.25, &Q);
    assert_eq!(configuration(&robot, &msg).unwrap(), (12.25, Q.to_vec()));
    // Reversed, with a gripper joint the robot does not have.
    msg.name.reverse();
    msg.position.reverse();
    msg.name.push("gripper_finger".into());
    msg.position.push(0.02);
    assert_eq!(configuration(&robot, &msg).unwrap().1, Q.to_vec());
}

#[test]
fn a_bad_joint_state_is_refused_in_one_line() {
    let robot = ur5();
    let good = joint_state(&robot, 1.0, &Q);
    let mut short = good.clone();
    short.position.pop();
    let mut twice = good.clone();
    twice.name[1] = twice.name[0].clone();
    let mut missing = good.clone();
    missing.name.remove(2);
    missing.position.remove(2);
    let mut nan = good.clone();
    nan.position[3] = f64::NAN;
    let mut beyond = good.clone();
    beyond.position[0] = 100.0;
    let cases: [(JointState, Expected); 5] = [
        (short, |e| matches!(e, MessageError::JointLists { .. })),
        (twice, |e| matches!(e, MessageError::DuplicateJoint { .. })),
        (missing, |e| matches!(e, MessageError::Joints(_))),
        (nan, |e| matches!(e, MessageError::Joints(_))),
        (beyond, |e| matches!(e, MessageError::Joints(_))),
    ];
    for (msg, expected) in cases {
        let e = configuration(&robot, &msg).unwrap_err();
        assert!(expected(&e), "{e}");
        assert!(!e.to_string().contains('\n'), "{e}");
    }
}

#[test]
fn stamps_keep_the_nanosecond() {
    for s in [0.0, 1.5, 1_734_000_000.123_456, -2.25] {
        assert!((seconds(&stamp(s)) - s).abs() < 1e-6, "{s}");
    }
}

#[test]
fn a_trajectory_message_carries_the_motion_exactly_at_every_point_and_ends_at_rest() {
    let robot = ur5();
    let names: Vec<String> = robot.joint_names().iter().map(|s| s.to_string()).collect();
    let limits = TimingLimits::new(vec![1.5; 6], vec![15.0; 6]).unwrap();
    let path = vec![
        Q.to_vec(),
        vec![0.3, -1.5, 1.1, -1.8, -1.5, 0.0],
        vec![1.2, -1.6, 1.0, -1.8, -1.5, 0.0],
    ];
    let t_start = 100.0;
    let motion = TimedMotion::rest_to_rest(&path, &limits, t_start).unwrap();
    let from = t_start + 0.137;
    let c = joint_trajectory(&motion, from, 0.02, &names, "base_link");
    let m = &c.message;
    assert_eq!(m.joint_names, names);
    assert!((seconds(&m.header.stamp) - from).abs() < 1e-6);
    assert_eq!(m.header.frame_id, "base_link");
    assert!(m.points.len() as f64 > (motion.t_end() - from) / 0.02);
    let mut previous = -1.0;
    for p in &m.points {
        let t = from + p.time_from_start.seconds();
        assert!(p.time_from_start.seconds() > previous);
        assert!(p.time_from_start.seconds() - previous.max(0.0) <= 0.02 + 1e-9);
        previous = p.time_from_start.seconds();
        let (q, qd) = motion.state(t);
        for j in 0..6 {
            assert!((p.positions[j] - q[j]).abs() < 1e-6, "t {t}");
            assert!((p.velocities[j] - qd[j]).abs() < 1e-6, "t {t}");
        }
        assert_eq!(p.accelerations.len(), 6);
        assert!(p.effort.is_empty());
    }
    let last = m.points.last().unwrap();
    assert!(
        last.velocities
            .iter()
            .chain(&last.accelerations)
            .all(|&v| v == 0.0)
    );
    assert!((from + last.time_from_start.seconds() - motion.t_end()).abs() < 1e-6);
    assert_eq!(c.rest_at, motion.t_end());
    // Rest to rest runs on straight pieces: the controller's spline reproduces them.
    assert!(c.deviation.iter().all(|&d| d == 0.0));
    // A motion that is over: one point, at rest where it ended.
    let done = joint_trajectory(&motion, motion.t_end() + 1.0, 0.02, &names, "base_link");
    assert_eq!(done.message.points.len(), 1);
    assert_eq!(done.message.points[0].positions, motion.end());
}

mod calibration {
    use argus_checker::Camera;
    use argus_checker::camera::{ImageStream, Intrinsics};
    use argus_ros2::MessageError;
    use argus_ros2::camera_info::{camera, disagreement};
    use argus_ros2::msgs::{CameraInfo, Header, RegionOfInterest, Time};
    use nalgebra::Isometry3;

    fn msg() -> CameraInfo {
        CameraInfo {
            header: Header::new(Time::from_nanos(0), "cam0_optical"),
            height: 240,
            width: 320,
            distortion_model: "plumb_bob".into(),
            d: vec![-0.2, 0.05, 0.001, -0.001, 0.0],
            k: [200.0, 0.0, 159.5, 0.0, 201.0, 119.5, 0.0, 0.0, 1.0],
            r: [0.0; 9],
            p: [0.0; 12],
            binning_x: 0,
            binning_y: 0,
            roi: RegionOfInterest::default(),
        }
    }

    fn cell_camera(m: &CameraInfo) -> Camera {
        camera(
            m,
            "/cam0/camera_info",
            ImageStream::Raw,
            "cam0",
            Isometry3::identity(),
        )
        .unwrap()
    }

    #[test]
    fn a_published_calibration_is_used_in_full_and_compared_with_the_cell() {
        let cell = cell_camera(&msg());
        let i = cell.intrinsics();
        assert_eq!(
            (i.fx, i.fy, i.cx, i.cy, i.width, i.height),
            (200.0, 201.0, 159.5, 119.5, 320, 240)
        );
        assert_eq!(cell.distortion().unwrap().model(), "plumb_bob");
        assert_eq!(disagreement(&cell, &cell_camera(&msg())), None);
        // Binning halves the image and the intrinsics.
        let mut binned = msg();
        binned.binning_x = 2;
        binned.binning_y = 2;
        let b = cell_camera(&binned);
        assert_eq!(
            (b.width(), b.height(), b.intrinsics().fx),
            (160, 120, 100.0)
        );
        let line = disagreement(&cell, &b).unwrap();
        assert!(
            line.contains("160x120") && line.contains("320x240"),
            "{line}"
        );
        let mut fx = msg();
        fx.k[0] = 200.1;
        assert!(
            disagreement(&cell, &cell_camera(&fx))
                .unwrap()
                .starts_with("fx 200.1")
        );
        let mut d = msg();
        d.d[1] = 0.06;
        assert!(
            disagreement(&cell, &cell_camera(&d))
                .unwrap()
                .starts_with("k2 0.06")
        );
        let mut none = msg();
        none.d = vec![0.0; 5];
        assert!(
            disagreement(&cell, &cell_camera(&none))
                .unwrap()
                .contains("no distortion published")
        );
        // A pinhole cell camera and a rectified stream of the same P agree.
        let pinhole = Camera::new(
            "cam0",
            Intrinsics::centred(200.0, 320, 240),
            None,
            Isometry3::identity(),
        )
        .unwrap();
        let mut rect = msg();
        rect.p = [
            200.0, 0.0, 159.5, 0.0, 0.0, 200.0, 119.5, 0.0, 0.0, 0.0, 1.0, 0.0,
        ];
        let rectified = camera(
            &rect,
            "t",
            ImageStream::Rectified,
            "cam0",
            Isometry3::identity(),
        )
        .unwrap();
        assert_eq!(disagreement(&pinhole, &rectified), None);
    }

    #[test]
    fn an_uncalibrated_or_broken_calibration_is_refused() {
        let mut zero = msg();
        zero.k = [0.0; 9];
        let e = camera(
            &zero,
            "/cam0/camera_info",
            ImageStream::Raw,
            "cam0",
            Isometry3::identity(),
        )
        .unwrap_err();
        assert!(matches!(e, MessageError::Calibration(_)), "{e}");
        assert!(
            e.to_string().contains("/cam0/camera_info") && !e.to_string().contains('\n'),
            "{e}"
        );
        let mut model = msg();
        model.distortion_model = "mystery".into();
        assert!(camera(&model, "t", ImageStream::Raw, "cam0", Isometry3::identity()).is_err());
        let mut roi = msg();
        roi.roi = RegionOfInterest {
            x_offset: 300,
            y_offset: 0,
            height: 10,
            width: 100,
            do_rectify: false,
        };
        assert!(camera(&roi, "t", ImageStream::Raw, "cam0", Isometry3::identity()).is_err());
    }
}
