//! `argus ros2 CELL.toml`: the long-running ROS 2 node of a cell (its `[ros2]` table), over
//! DDS without a ROS installation. Ctrl-C (or `--duration`) ends it after publishing a stop.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, anyhow, bail};
use argus_checker::camera::ImageStream;
use argus_ros2::node::{
    CameraTopics, CellParts, DdsConfig, NodeCore, NodeSettings, Recorder, TfWait,
    wait_for_static_transforms,
};
use argus_ros2::tf::{PLACEMENT_TOLERANCE, Placement, StaticTransforms, frame_name};
use argus_scenarios::Scenario;
use argus_scenarios::run::{RunOptions, joint_limits, replan_parameters};
use argus_scenarios::schema::{CameraOrientation, CameraPose, Reliability, Ros2Section, Stream};
use nalgebra::Isometry3;

/// Frame sets a reference capture (`~/capture_reference`) takes: a second at 30 Hz.
const REFERENCE_SETS: usize = 30;

/// Arguments of `argus ros2`.
#[derive(clap::Args, Debug)]
pub struct Ros2Args {
    /// The cell file: a scenario with a `[ros2]` table (no frames needed).
    pub cell: PathBuf,
    /// DDS domain (default: `[ros2] domain`, else `ROS_DOMAIN_ID`, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Stop after this many seconds (default: run until Ctrl-C).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Write every frame set decided on, the joint states and the goals into DIR, in the
    /// recording format `argus run` plays back (`[run] recording = "DIR"`).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// No log lines on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the node until interrupted (exit 0 after publishing a stop).
pub fn run(args: Ros2Args) -> Result<ExitCode> {
    if let Some(d) = args.duration
        && !(d.is_finite() && d > 0.0)
    {
        bail!("--duration {d:?}: must be a positive number of seconds");
    }
    if let Some(d) = args.duration
        && std::time::Duration::try_from_secs_f64(d).is_err()
    {
        bail!("--duration {d}: is too long");
    }
    if let Some(d) = args.domain
        && d > 232
    {
        bail!("--domain {d}: is over 232");
    }
    let (mut scenario, dir) = argus_scenarios::schema::load_scenario_file(&args.cell)?;
    let section = scenario.ros2.clone().ok_or_else(|| {
        anyhow!(
            "{}: no [ros2] table (argus ros2 needs the node's topics)",
            args.cell.display()
        )
    })?;
    let domain = match (args.domain, section.domain) {
        (Some(d), _) | (None, Some(d)) => d,
        (None, None) => match std::env::var("ROS_DOMAIN_ID") {
            Ok(v) => v
                .trim()
                .parse::<u16>()
                .ok()
                .filter(|d| *d <= 232)
                .with_context(|| format!("ROS_DOMAIN_ID '{v}' is not a domain (0-232)"))?,
            Err(_) => 0,
        },
    };
    let quiet = args.quiet;
    let mut log = |line: &str| {
        if !quiet {
            eprintln!("{line}");
        }
    };
    let shutdown = super::interrupt::graceful();
    let tf = poses_from_tf(&mut scenario, &section, domain, &shutdown, &mut log)?;
    let loaded = argus_scenarios::load_parsed(scenario, dir, &args.cell)?;
    if let Some(tf) = &tf {
        check_base_on_tf(loaded.checker.robot(), tf, &section.world_frame, &mut log)?;
    }
    if !quiet {
        super::warn_loaded(&loaded);
    }
    let (config, safety) = replan_parameters(&loaded, &RunOptions::default());
    let parts = CellParts {
        checker: Arc::new(loaded.checker.clone()),
        known: Arc::new(loaded.known_geometry()?),
        limits: joint_limits(&loaded)?,
        config,
        safety,
    };
    let mut cameras = Vec::new();
    for cam in &loaded.scenario.camera {
        // Validation gave every camera exactly one [[ros2.camera]].
        let Some(topics) = section.camera.iter().find(|c| c.name == cam.name) else {
            bail!("camera '{}' has no [[ros2.camera]]", cam.name);
        };
        cameras.push(CameraTopics {
            image: topics.image.clone(),
            compressed: topics.compressed,
            camera_info: topics.camera_info.clone(),
            stream: match topics.stream_of(cam) {
                Stream::Raw => ImageStream::Raw,
                Stream::Rect => ImageStream::Rectified,
            },
        });
    }
    let dds = DdsConfig {
        domain,
        node: section.node.clone(),
        namespace: section.namespace.clone(),
        joint_states: section.joint_states.clone(),
        trajectory: section.trajectory.clone(),
        cameras,
        use_sim_time: section.use_sim_time,
        overlays: section.overlays,
        sensor_reliable: section.sensor_reliability == Reliability::Reliable,
        history_depth: section.history_depth,
        camera_names: loaded
            .scenario
            .camera_names()
            .iter()
            .map(|s| s.to_string())
            .collect(),
    };
    let settings = NodeSettings {
        name: section.node.clone(),
        window: section.window,
        joint_gap: section.max_joint_gap,
        frame_jitter: section.frame_jitter,
        trajectory_period: section.trajectory_period,
        frame_id: String::new(),
        overlays: section.overlays,
        reference_sets: REFERENCE_SETS,
        tracking_tolerance: section.tracking_tolerance,
    };
    let mut core = NodeCore::new(parts, settings)?;
    if let Some(srdf) = &loaded.srdf {
        core.named_states(srdf.clone());
    }
    if let Some(dir) = &args.record {
        let names = loaded.scenario.camera_names();
        let cameras: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        core.record(Recorder::new(dir, &cameras, core.joint_names())?);
    }
    if let Some(d) = args.duration {
        let flag = shutdown.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs_f64(d));
            flag.store(true, Ordering::Release);
        });
    }
    if !args.quiet {
        eprintln!(
            "argus ros2: node '{}' on domain {domain}, {} cameras, trajectories to {}",
            section.node,
            dds.cameras.len(),
            section.trajectory
        );
    }
    let counts = argus_ros2::node::run(core, &dds, &shutdown, &mut log)?;
    if !quiet {
        eprintln!(
            "argus ros2: stopped; {} frames, {} joint states, {} trajectories, {} messages refused",
            counts.frames, counts.joint_states, counts.trajectories, counts.bad_messages
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The robot's root link and every link fixed to it (through fixed joints only), with their
/// poses in the cell's world: where the cell puts the robot, whatever its configuration.
fn fixed_links(robot: &argus_checker::RobotModel) -> Vec<(&str, Isometry3<f64>)> {
    // Any configuration places them alike.
    let mut poses = Vec::new();
    robot.link_poses(&robot.zero_within_limits(), &mut poses);
    robot
        .links()
        .iter()
        .zip(poses)
        .enumerate()
        .filter(|(i, _)| robot.link_is_fixed(*i))
        .map(|(_, (l, p))| (l.name.as_str(), p))
        .collect()
}

/// With camera poses from `/tf_static`, the robot's links fixed to its root that are there too
/// must be where the cell puts them: else the cameras and the robot are placed in different
/// worlds, and the checker would judge a robot that is not where the real one is. A link named
/// like the world frame (a URDF rooted at `world`) is the world itself and is not compared.
fn check_base_on_tf(
    robot: &argus_checker::RobotModel,
    tf: &StaticTransforms,
    world: &str,
    log: &mut dyn FnMut(&str),
) -> Result<()> {
    let mut agreed = Vec::new();
    let mut considered = Vec::new();
    for (name, cell) in fixed_links(robot) {
        if frame_name(name) == frame_name(world) {
            continue;
        }
        considered.push(name);
        match tf.compare(world, name, &cell) {
            Placement::Absent => {}
            Placement::Agrees { mm, deg } => {
                agreed.push(format!("'{name}' ({mm:.1} mm, {deg:.2}°)"))
            }
            Placement::Disagrees { mm, deg } => bail!(
                "/tf_static puts the robot's link '{name}' {mm:.1} mm and {deg:.2}° from where \
                 [robot] base_position and base_rpy put it (at most {} mm and {}°): the cameras \
                 from /tf_static and the robot would be in different worlds; correct the cell's \
                 base or [ros2] world_frame",
                PLACEMENT_TOLERANCE.0 * 1e3,
                PLACEMENT_TOLERANCE.1
            ),
            Placement::Unplaced(e) => bail!(
                "/tf_static has the robot's link '{name}' but cannot place it in '{world}': {e}"
            ),
        }
    }
    if agreed.is_empty() {
        log(&format!(
            "argus ros2: none of the robot's links fixed to its base ({}) is joined to '{world}' \
             on /tf_static: the base's pose is not checked against [robot] base_position and \
             base_rpy",
            considered.join(", ")
        ));
    } else {
        log(&format!(
            "argus ros2: the robot's base on /tf_static agrees with the cell's: {}",
            agreed.join(", ")
        ));
    }
    Ok(())
}

/// Replaces the pose of every camera with a `tf_frame` by its pose on `/tf_static`, waiting
/// up to `[ros2] tf_timeout`; logs each pose and how far it is from the cell's. The
/// transforms received, when any camera asked for them.
fn poses_from_tf(
    scenario: &mut Scenario,
    section: &Ros2Section,
    domain: u16,
    shutdown: &AtomicBool,
    log: &mut dyn FnMut(&str),
) -> Result<Option<StaticTransforms>> {
    let wanted: Vec<(usize, String)> = scenario
        .camera
        .iter()
        .enumerate()
        .filter_map(|(k, c)| {
            let rc = section.camera.iter().find(|rc| rc.name == c.name)?;
            rc.tf_frame.clone().map(|f| (k, f))
        })
        .collect();
    if wanted.is_empty() {
        return Ok(None);
    }
    let wait = TfWait {
        domain,
        world: section.world_frame.clone(),
        frames: wanted.iter().map(|(_, f)| f.clone()).collect(),
        // Validation keeps tf_timeout within an hour.
        timeout: std::time::Duration::from_secs_f64(section.tf_timeout.min(3600.0)),
    };
    log(&format!(
        "argus ros2: waiting up to {} s for /tf_static ({} in '{}')",
        section.tf_timeout,
        wait.frames.join(", "),
        wait.world
    ));
    let found_all = wait_for_static_transforms(&wait, shutdown, log)?;
    for ((k, _), found) in wanted.iter().zip(found_all.poses) {
        let camera = &mut scenario.camera[*k];
        let t = found.pose.translation.vector;
        let q = found.pose.rotation.coords;
        let from_cell = match &camera.pose {
            None => String::new(),
            Some(p) => match argus_scenarios::load::world_from_optical(p) {
                Ok(cell) => {
                    let d = cell.inverse() * found.pose;
                    format!(
                        "; {:.1} mm and {:.2}° from the cell file's",
                        d.translation.vector.norm() * 1e3,
                        d.rotation.angle().to_degrees()
                    )
                }
                Err(e) => format!("; the cell file's pose is not usable: {e}"),
            },
        };
        log(&format!(
            "camera '{}': pose from /tf_static ({}): position [{:.4}, {:.4}, {:.4}] m{from_cell}",
            camera.name,
            found.chain.join(" → "),
            t.x,
            t.y,
            t.z
        ));
        camera.pose = Some(CameraPose {
            position: [t.x, t.y, t.z],
            orientation: CameraOrientation::Quaternion([q[0], q[1], q[2], q[3]]),
        });
    }
    Ok(Some(found_all.transforms))
}

#[cfg(test)]
mod tests {
    use super::*;
    use argus_checker::robot::LoadOptions;
    use argus_ros2::msgs::TfMessage;
    use std::path::Path;

    /// A URDF rooted at `world`, with `base_link` fixed 0.1 m above it and one revolute joint.
    const URDF: &str = r#"<robot name="r">
      <link name="world"/>
      <link name="base_link"/>
      <link name="arm"/>
      <joint name="base_joint" type="fixed"><parent link="world"/><child link="base_link"/>
        <origin xyz="0 0 0.1" rpy="0 0 0.5"/></joint>
      <joint name="j1" type="revolute"><parent link="base_link"/><child link="arm"/>
        <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
    </robot>"#;

    fn robot() -> argus_checker::RobotModel {
        let opts = LoadOptions {
            base: Isometry3::translation(-0.2, 0.0, 0.6),
            ..LoadOptions::default()
        };
        argus_checker::RobotModel::from_urdf_str(URDF, Path::new("."), &opts).unwrap()
    }

    fn on_tf(child: &str, pose: Isometry3<f64>) -> StaticTransforms {
        let mut tf = StaticTransforms::new();
        tf.add(&TfMessage {
            transforms: vec![argus_ros2::tf::transform_stamped("world", child, &pose)],
        });
        tf
    }

    #[test]
    fn the_base_is_checked_through_the_links_fixed_to_the_root_but_not_the_world_itself() {
        let robot = robot();
        let fixed = fixed_links(&robot);
        let names: Vec<&str> = fixed.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["world", "base_link"]);
        let base_link = fixed[1].1;
        let want = Isometry3::translation(-0.2, 0.0, 0.7)
            * nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), 0.5);
        assert!((base_link.inverse() * want).translation.vector.norm() < 1e-12);
        // The root is named like the world frame: not compared, so no refusal although the
        // cell puts it 0.63 m from the origin; base_link on tf where the cell has it agrees.
        let mut lines = Vec::new();
        check_base_on_tf(&robot, &on_tf("base_link", base_link), "/world", &mut |l| {
            lines.push(l.to_string())
        })
        .unwrap();
        assert!(
            lines[0].contains("agrees") && lines[0].contains("'base_link'"),
            "{lines:?}"
        );
        // base_link 2 cm elsewhere: refused.
        let moved = Isometry3::translation(0.02, 0.0, 0.0) * base_link;
        let e = check_base_on_tf(&robot, &on_tf("base_link", moved), "world", &mut |_| {})
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("'base_link' 20.0 mm") && e.contains("different worlds"),
            "{e}"
        );
        // Nothing of the robot on tf: said, not refused.
        let mut lines = Vec::new();
        check_base_on_tf(&robot, &on_tf("cam0", moved), "world", &mut |l| {
            lines.push(l.to_string())
        })
        .unwrap();
        assert!(
            lines[0].contains("none of the robot's links fixed to its base (base_link)"),
            "{lines:?}"
        );
    }
}
