//! Sample messages the DDS tests send and expect back unchanged.

use argus_ros2::msgs::*;

/// A header with a stamp that uses every field.
pub fn header() -> Header {
    Header::new(Time::from_nanos(1_734_000_000_123_456_789), "cam0_optical")
}

/// A calibration with distortion, binning off and a ROI.
pub fn camera_info(header: Header) -> CameraInfo {
    CameraInfo {
        header,
        height: 480,
        width: 640,
        distortion_model: "plumb_bob".into(),
        d: vec![-0.1, 0.01, 0.0, 0.0, 0.0],
        k: [400.0, 0.0, 319.5, 0.0, 400.0, 239.5, 0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [
            400.0, 0.0, 319.5, 0.0, 0.0, 400.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest {
            x_offset: 1,
            y_offset: 2,
            height: 3,
            width: 4,
            do_rectify: true,
        },
    }
}

/// Two joints with positions and velocities, no efforts.
pub fn joint_state(header: Header) -> JointState {
    JointState {
        header,
        name: vec!["shoulder_pan_joint".into(), "elbow_joint".into()],
        position: vec![0.5, -1.25],
        velocity: vec![0.1, 0.0],
        effort: Vec::new(),
    }
}

/// Two points, the last at rest.
pub fn trajectory(header: Header) -> JointTrajectory {
    JointTrajectory {
        header,
        joint_names: vec!["a".into(), "b".into()],
        points: vec![
            JointTrajectoryPoint {
                positions: vec![1.0, 2.0],
                velocities: vec![0.0, 0.5],
                accelerations: vec![0.25, 0.0],
                effort: Vec::new(),
                time_from_start: Duration::from_nanos(1_500_000_001),
            },
            JointTrajectoryPoint {
                positions: vec![1.5, 2.5],
                velocities: vec![0.0, 0.0],
                accelerations: vec![0.0, 0.0],
                effort: Vec::new(),
                time_from_start: Duration::from_nanos(2_000_000_000),
            },
        ],
    }
}

/// One transform: `child` at `parent_from_child` in `parent`.
pub fn transform(
    parent: &str,
    child: &str,
    parent_from_child: nalgebra::Isometry3<f64>,
) -> TransformStamped {
    argus_ros2::tf::transform_stamped(parent, child, &parent_from_child)
}

/// `/tf_static` transforms putting `frame` at `world_from_frame` in `world`, through a rig
/// frame between them (a turned, shifted mount), so that composing a chain is exercised.
pub fn static_transforms(
    world: &str,
    frame: &str,
    world_from_frame: nalgebra::Isometry3<f64>,
) -> Vec<TransformStamped> {
    let world_from_rig = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.3, -0.2, 1.1),
        nalgebra::Vector3::new(0.2, -0.4, 1.3),
    );
    let rig = format!("{frame}_mount");
    vec![
        transform(world, &rig, world_from_rig),
        transform(&rig, frame, world_from_rig.inverse() * world_from_frame),
    ]
}

/// Diagnostics with two statuses, one with figures.
pub fn diagnostics(header: Header) -> DiagnosticArray {
    DiagnosticArray {
        header,
        status: vec![
            DiagnosticStatus {
                level: DiagnosticStatus::WARN,
                name: "argus: camera cam0".into(),
                message: "stale".into(),
                hardware_id: "cam0".into(),
                values: vec![KeyValue {
                    key: "age".into(),
                    value: "0.12".into(),
                }],
            },
            DiagnosticStatus {
                level: DiagnosticStatus::OK,
                name: "argus: decision".into(),
                message: "moving".into(),
                hardware_id: String::new(),
                values: Vec::new(),
            },
        ],
    }
}
