//! From a scenario file to a ready checker: robot, cameras, workspace, parameters, and the
//! frames (read from PNG files, or rendered from the scene when the scenario names none).

use std::path::{Path, PathBuf};

use image::RgbImage;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use argus_checker::camera::{
    Camera, CameraInfo, Distortion, ImageStream, Intrinsics as CamIntrinsics,
};
use argus_checker::geometry::{PlacedShape, Shape, WorkspaceBox};
use argus_checker::robot::{LoadOptions, Srdf};
use argus_checker::{
    Checker, CheckerConfig, CheckerError, GEOMETRY_DEVIATION_WARNING, GeometrySource, RobotModel,
    Warning,
};

use crate::error::{Result, ScenarioError};
use crate::render::{Canvas, Lens, RenderObject, add_noise};
use crate::schema::{
    CameraFrames, CameraOrientation, CameraPose, CameraSection, Config, ConfigError, GeometryKind,
    Intrinsics, ObjectSection, Scenario, ShapeSpec, Stream,
};
use crate::truth;

/// A loaded scenario: the parsed file, a checker with its reference frames set, and the raw
/// current frame of every camera.
#[derive(Debug)]
pub struct LoadedScenario {
    /// The parsed, validated file.
    pub scenario: Scenario,
    /// The scenario file.
    pub path: PathBuf,
    /// Its folder (relative paths start here).
    pub dir: PathBuf,
    /// The checker, references set. Its robot has the selected geometry only.
    pub checker: Checker,
    /// The robot as the synthetic world renders it and truth measures it: its visual
    /// geometry (its selected geometry, if it has no visual one).
    pub world: RobotModel,
    /// `world`'s geometry converted for truth queries, on first use.
    world_body: std::sync::OnceLock<truth::RobotBody>,
    /// The robot's SRDF (`[robot] srdf`), if any.
    pub srdf: Option<Srdf>,
    /// Per configuration field given by name (`plan.goal`), the names that are no joint of
    /// the robot and were ignored.
    pub ignored_joints: Vec<(String, Vec<String>)>,
    /// Warnings from setting the checker up (partial camera views).
    pub warnings: Vec<Warning>,
    /// Raw current frame per camera, in camera order.
    pub current_frames: Vec<RgbImage>,
}

/// Colour of the empty scene (no object on the ray).
pub const BACKGROUND: [u8; 3] = [40, 40, 40];
/// Colour of the robot in rendered frames: a cool light grey, no hue of the overlays (blue
/// obstacles, orange pseudo-obstacles, teal hull, purple unseen) even when dimmed.
pub const ROBOT_COLOR: [u8; 3] = [175, 182, 196];

/// Colour of the k-th static object.
pub fn static_color(k: usize) -> [u8; 3] {
    let g = 90 + (k as u32 * 37 % 100) as u8;
    [g, g, g]
}

/// Colour of the k-th obstacle: tans and browns (no overlay hue), always more than 25 grey
/// levels from every static object's grey in some channel (blue 70 against greys from 95 up;
/// red at least 170 against the darker ones).
pub fn obstacle_color(k: usize) -> [u8; 3] {
    [
        170 + (k as u32 * 37 % 60) as u8,
        120 + (k as u32 * 23 % 50) as u8,
        70,
    ]
}

/// World-from-object pose of `position` and fixed-axis `rpy`.
pub fn pose(position: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The checker's shape for a scenario shape.
pub fn shape(spec: &ShapeSpec) -> Shape {
    match *spec {
        ShapeSpec::Box { size } => Shape::Box {
            size: Vector3::from(size),
        },
        ShapeSpec::Sphere { radius } => Shape::Sphere { radius },
        ShapeSpec::Cylinder { radius, length } => Shape::Cylinder { radius, length },
        ShapeSpec::Capsule { radius, length } => Shape::Capsule { radius, length },
    }
}

/// An object section as a placed shape in the world.
pub fn placed(o: &ObjectSection) -> PlacedShape {
    PlacedShape {
        shape: shape(&o.shape),
        origin: pose(o.position, o.rpy),
    }
}

fn checker_err(
    path: &Path,
    field: impl Into<String>,
) -> impl FnOnce(CheckerError) -> ScenarioError {
    let (path, field) = (path.to_path_buf(), field.into());
    move |source| ScenarioError::Checker {
        path,
        field,
        source: Box::new(source),
    }
}

/// Loads the robot of `scenario` (URDF, base pose, joint order, attached shapes) with
/// `geometry` only (`None`: both kinds).
pub fn load_robot(
    scenario: &Scenario,
    path: &Path,
    dir: &Path,
    geometry: Option<GeometrySource>,
) -> Result<RobotModel> {
    let r = &scenario.robot;
    let opts = LoadOptions {
        package_dirs: r
            .package_dirs
            .iter()
            .map(|(k, v)| (k.clone(), scenario.resolve(dir, v)))
            .collect(),
        joints: r.joints.clone(),
        base: pose(r.base_position, r.base_rpy),
        geometry,
    };
    let urdf = scenario.resolve(dir, &r.urdf);
    let mut robot =
        RobotModel::from_urdf_file(&urdf, &opts).map_err(checker_err(path, "robot.urdf"))?;
    for (k, a) in scenario.attached.iter().enumerate() {
        let shape = PlacedShape {
            shape: shape(&a.shape),
            origin: pose(a.position, a.rpy),
        };
        robot
            .attach(&a.link, shape)
            .map_err(checker_err(path, format!("attached[{k}]")))?;
    }
    Ok(robot)
}

/// A camera section's pose as the checker's `world_from_optical`.
pub fn world_from_optical(p: &CameraPose) -> argus_checker::Result<Isometry3<f64>> {
    match p.orientation {
        CameraOrientation::Quaternion(q) => Camera::pose_from_position_quaternion(p.position, q),
        CameraOrientation::LookAt { target, up } => Camera::pose_look_at(p.position, target, up),
    }
}

/// Builds camera `k` of the scenario.
pub fn load_camera(
    scenario: &Scenario,
    k: usize,
    c: &CameraSection,
    path: &Path,
    dir: &Path,
) -> Result<Camera> {
    let field = format!("camera[{k}]");
    let Some(p) = c.pose else {
        return Err(ScenarioError::Invalid {
            path: path.to_path_buf(),
            field: format!("{field}.position"),
            reason: "no pose: it comes from /tf_static (its [[ros2.camera]] tf_frame), which only \
                     `argus ros2` reads; give `position` and `orientation` or `look_at` to use \
                     the cell elsewhere"
                .into(),
        });
    };
    let pose = world_from_optical(&p).map_err(checker_err(path, &field))?;
    match &c.intrinsics {
        Intrinsics::Inline(p) => {
            let intrinsics = CamIntrinsics {
                fx: p.fx,
                fy: p.fy,
                cx: p.cx,
                cy: p.cy,
                width: p.width,
                height: p.height,
            };
            let distortion = p.distortion.map(|d| Distortion::PlumbBob {
                k1: d[0],
                k2: d[1],
                p1: d[2],
                p2: d[3],
                k3: d[4],
            });
            Camera::new(c.name.clone(), intrinsics, distortion, pose)
                .map_err(checker_err(path, &field))
        }
        Intrinsics::CameraInfo { file, stream } => {
            let f = scenario.resolve(dir, file);
            let at = format!("{field}.camera_info");
            let info = CameraInfo::load(&f).map_err(checker_err(path, &at))?;
            let stream = match stream {
                Stream::Raw => ImageStream::Raw,
                Stream::Rect => ImageStream::Rectified,
            };
            info.camera_for(stream, c.name.clone(), pose, &f)
                .map_err(checker_err(path, &at))
        }
    }
}

/// The checker parameters of the scenario.
pub fn checker_config(scenario: &Scenario) -> CheckerConfig {
    let c = &scenario.checker;
    CheckerConfig {
        theta: c.theta as usize,
        threshold: c.threshold_level(),
        robot_margin_px: c.robot_margin_px,
        epipolar_tolerance_px: c.epipolar_tolerance_px,
        motion_step_px: c.motion_step_px,
        opening_px: c.opening_px,
        min_blob_px: c.min_blob_px,
        method: c.method.method(),
        hull_voxel_m: c.hull_voxel_m,
        hull_tolerance_px: c.hull_tolerance_px,
        geometry: match scenario.robot.geometry {
            GeometryKind::Visual => GeometrySource::Visual,
            GeometryKind::Collision => GeometrySource::Collision,
        },
    }
}

fn read_image(path: &Path, field: &str, file: &Path) -> Result<RgbImage> {
    image::open(file)
        .map(|i| i.to_rgb8())
        .map_err(|e| ScenarioError::Image {
            path: path.to_path_buf(),
            field: field.into(),
            image: file.to_path_buf(),
            message: e.to_string(),
        })
}

/// Checks a configuration's length against the robot.
pub fn check_len(path: &Path, field: &str, q: &[f64], robot: &RobotModel) -> Result<()> {
    if q.len() != robot.dof() {
        return Err(ScenarioError::JointCount {
            path: path.to_path_buf(),
            field: field.into(),
            given: q.len(),
            required: robot.dof(),
        });
    }
    robot.validate_config(q).map_err(checker_err(path, field))
}

/// Renders camera `cam`'s reference (static objects) and current (static, the `world` robot
/// at the scenario's current configuration, obstacles) frames, with the scenario's noise.
pub fn render_frames(
    scenario: &Scenario,
    world: &RobotModel,
    checker: &Checker,
    cam: usize,
) -> (RgbImage, RgbImage) {
    render_scene_frames(scenario, &SceneObjects::new(scenario, world), checker, cam)
}

/// What the synthetic frames show, tessellated once for every camera.
#[derive(Clone, Debug)]
pub struct SceneObjects {
    /// The static objects (in the reference and the current frames).
    pub statics: Vec<RenderObject>,
    /// The robot at the current configuration and the obstacles (current frames only).
    pub dynamic: Vec<RenderObject>,
}

impl SceneObjects {
    /// The objects of `scenario` with the `world` robot at its current configuration.
    pub fn new(scenario: &Scenario, world: &RobotModel) -> Self {
        let mut dynamic = vec![robot_object(world, &scenario.robot.current)];
        dynamic.extend(obstacle_objects(&scenario.obstacle));
        SceneObjects {
            statics: static_objects(scenario),
            dynamic,
        }
    }
}

/// [`render_frames`] of already tessellated `objects`.
pub fn render_scene_frames(
    scenario: &Scenario,
    objects: &SceneObjects,
    checker: &Checker,
    cam: usize,
) -> (RgbImage, RgbImage) {
    let camera = &checker.cameras()[cam];
    // The static objects once, then the robot and the obstacles over them.
    let mut canvas = Canvas::new(camera, BACKGROUND);
    let lens = Lens::new(camera, &canvas);
    canvas.draw(camera, &objects.statics);
    let mut reference = canvas.image_with(&lens);
    canvas.draw(camera, &objects.dynamic);
    let mut current = canvas.into_image_with(&lens);
    if let Some(r) = &scenario.render {
        add_noise(
            &mut reference,
            r.still_noise(),
            r.seed.wrapping_mul(1000).wrapping_add(2 * cam as u64),
        );
        add_noise(
            &mut current,
            r.still_noise(),
            r.seed.wrapping_mul(1000).wrapping_add(2 * cam as u64 + 1),
        );
    }
    (reference, current)
}

/// The static objects as render objects.
pub fn static_objects(scenario: &Scenario) -> Vec<RenderObject> {
    scenario
        .static_objects
        .iter()
        .enumerate()
        .map(|(k, o)| object(&placed(o), static_color(k)))
        .collect()
}

/// Obstacles as render objects.
pub fn obstacle_objects(obstacles: &[ObjectSection]) -> Vec<RenderObject> {
    obstacles
        .iter()
        .enumerate()
        .map(|(k, o)| object(&placed(o), obstacle_color(k)))
        .collect()
}

/// The geometry the synthetic world shows of `robot`: visual when it has any, else the
/// geometry it was loaded with.
pub fn world_source(robot: &RobotModel) -> GeometrySource {
    if robot.shapes(GeometrySource::Visual).is_empty() {
        robot.body_source()
    } else {
        GeometrySource::Visual
    }
}

/// The robot's world geometry ([`world_source`]) at `q` as one render object.
pub fn robot_object(robot: &RobotModel, q: &[f64]) -> RenderObject {
    let mut poses = Vec::new();
    robot.link_poses(q, &mut poses);
    let mut object = RenderObject::new(ROBOT_COLOR);
    for (link, s) in robot.shapes(world_source(robot)) {
        object.push_shape(&s.shape, &(poses[link] * s.origin));
    }
    object
}

fn object(p: &PlacedShape, color: [u8; 3]) -> RenderObject {
    let mut object = RenderObject::new(color);
    object.push_shape(&p.shape, &p.origin);
    object
}

/// Obstacles may touch static objects (a box on a table) but not reach into them (1 mm of
/// slack for numbers written by hand).
fn check_obstacles_outside_statics(scenario: &Scenario, path: &Path) -> Result<()> {
    let name = |o: &ObjectSection, kind: &str, k: usize| {
        o.name.clone().unwrap_or_else(|| format!("{kind}[{k}]"))
    };
    for (i, o) in scenario.obstacle.iter().enumerate() {
        let po = placed(o);
        let Some(a) = truth::solid(&po.shape, &po.origin) else {
            continue;
        };
        for (j, s) in scenario.static_objects.iter().enumerate() {
            let ps = placed(s);
            let Some(b) = truth::solid(&ps.shape, &ps.origin) else {
                continue;
            };
            let contact = parry3d_f64::query::contact(
                &a.pose,
                a.shape.as_ref(),
                &b.pose,
                b.shape.as_ref(),
                0.0,
            );
            if let Ok(Some(c)) = contact
                && c.dist < -1e-3
            {
                return Err(ScenarioError::ObstacleInsideStatic {
                    path: path.to_path_buf(),
                    name: name(o, "obstacle", i),
                    static_name: name(s, "static", j),
                    depth_mm: -c.dist * 1e3,
                });
            }
        }
    }
    Ok(())
}

/// No camera may sit inside a static object's solid (primitives; a mesh is solid nowhere).
pub fn check_cameras_outside_statics(
    scenario: &Scenario,
    cameras: &[Camera],
    path: &Path,
) -> Result<()> {
    for (j, s) in scenario.static_objects.iter().enumerate() {
        let ps = placed(s);
        let Some(b) = truth::solid(&ps.shape, &ps.origin) else {
            continue;
        };
        for cam in cameras {
            if b.shape.contains_point(&b.pose, &cam.center()) {
                return Err(ScenarioError::CameraInsideStatic {
                    path: path.to_path_buf(),
                    camera: cam.name().to_string(),
                    static_name: s.name.clone().unwrap_or_else(|| format!("static[{j}]")),
                });
            }
        }
    }
    Ok(())
}

/// The robot of the synthetic world: `robot` itself when it was loaded with its visual
/// geometry, else the same description loaded with its visual geometry (`robot` again when
/// that does not describe every link).
fn world_robot(
    scenario: &Scenario,
    path: &Path,
    dir: &Path,
    robot: &RobotModel,
) -> Result<RobotModel> {
    if robot.has_loaded(GeometrySource::Visual) {
        return Ok(robot.clone());
    }
    let visual = load_robot(scenario, path, dir, Some(GeometrySource::Visual))?;
    // The visual geometry must describe every link, else the world is the selected robot.
    if visual.check_geometry(GeometrySource::Visual).is_err() {
        return Ok(robot.clone());
    }
    Ok(visual)
}

/// Where the world robot was loaded with the other kind of geometry (the checker's robot has
/// only the selected kind), the links whose other kind reaches outside the selected one by
/// more than [`GEOMETRY_DEVIATION_WARNING`]. With the visual geometry selected the collision
/// geometry is never opened, so nothing is compared.
fn geometry_warnings(
    robot: &RobotModel,
    selected: GeometrySource,
    world: &RobotModel,
) -> Vec<Warning> {
    let other = selected.other();
    if !world.has_loaded(other) || world_source(world) != other {
        return Vec::new();
    }
    robot
        .geometry_deviation(selected, world, other)
        .into_iter()
        .filter(|d| d.deviation > GEOMETRY_DEVIATION_WARNING)
        .map(|d| Warning::GeometryDeviation {
            link: d.link,
            selected,
            deviation: d.deviation,
        })
        .collect()
}

/// Resolves the configurations given by joint name or SRDF state; the SRDF's disabled pairs
/// join `[robot] disabled_collisions`. Returns the names ignored, per field.
fn resolve_configs(
    scenario: &mut Scenario,
    robot: &RobotModel,
    srdf: Option<&Srdf>,
    path: &Path,
) -> Result<Vec<(String, Vec<String>)>> {
    if let Some(s) = srdf {
        for d in &s.disabled_collisions {
            let pair = [d.link1.clone(), d.link2.clone()];
            if !scenario.robot.disabled_collisions.contains(&pair) {
                scenario.robot.disabled_collisions.push(pair);
            }
        }
    }
    let mut fields: Vec<(String, &mut Config)> =
        vec![("robot.current".into(), &mut scenario.robot.current)];
    if let Some(p) = &mut scenario.plan {
        fields.push(("plan.start".into(), &mut p.start));
        fields.push(("plan.goal".into(), &mut p.goal));
    }
    for (k, c) in scenario.check.iter_mut().enumerate() {
        fields.push((format!("check[{k}].q"), &mut c.q));
    }
    for (k, g) in scenario.goal.iter_mut().enumerate() {
        fields.push((format!("goal[{k}].q"), &mut g.q));
    }
    let mut ignored = Vec::new();
    for (field, config) in fields {
        match config.resolve(robot, srdf) {
            Ok(names) if names.is_empty() => {}
            Ok(names) => ignored.push((field, names)),
            Err(ConfigError::Robot(e)) => return Err(checker_err(path, field)(e)),
            Err(e) => {
                return Err(ScenarioError::Invalid {
                    path: path.to_path_buf(),
                    field,
                    reason: e.to_string(),
                });
            }
        }
    }
    Ok(ignored)
}

/// Loads a scenario file into a checker with frames.
pub fn load(path: &Path) -> Result<LoadedScenario> {
    let (scenario, dir) = crate::schema::load_scenario_file(path)?;
    load_parsed(scenario, dir, path)
}

/// Loads a scenario already read (by [`crate::schema::load_scenario_file`]) and perhaps
/// changed since — camera poses from `/tf_static`, say — from `path`, whose files are
/// relative to `dir`. The scenario is validated again.
pub fn load_parsed(mut scenario: Scenario, dir: PathBuf, path: &Path) -> Result<LoadedScenario> {
    scenario.validate(path)?;
    let selected = checker_config(&scenario).geometry;
    let robot = load_robot(&scenario, path, &dir, Some(selected))?;
    robot.check_geometry(selected).map_err(checker_err(
        path,
        format!(
            "robot.urdf ({})",
            scenario.resolve(&dir, &scenario.robot.urdf).display()
        ),
    ))?;
    let srdf = match &scenario.robot.srdf {
        None => None,
        Some(f) => Some(
            Srdf::from_file(&scenario.resolve(&dir, f)).map_err(checker_err(path, "robot.srdf"))?,
        ),
    };
    let ignored_joints = resolve_configs(&mut scenario, &robot, srdf.as_ref(), path)?;
    check_len(path, "robot.current", &scenario.robot.current, &robot)?;
    if let Some(p) = &scenario.plan {
        check_len(path, "plan.start", &p.start, &robot)?;
        check_len(path, "plan.goal", &p.goal, &robot)?;
    }
    for (k, c) in scenario.check.iter().enumerate() {
        check_len(path, &format!("check[{k}].q"), &c.q, &robot)?;
    }
    for (k, g) in scenario.goal.iter().enumerate() {
        check_len(path, &format!("goal[{k}].q"), &g.q, &robot)?;
    }
    let world = world_robot(&scenario, path, &dir, &robot)?;
    // An obstacle touching the robot where the frames were taken cannot be told apart.
    let robot_now = truth::robot_solids(&world, world_source(&world), &scenario.robot.current);
    for (k, o) in scenario.obstacle.iter().enumerate() {
        let p = placed(o);
        if let Some(s) = truth::solid(&p.shape, &p.origin)
            && truth::intersects(&robot_now, &[s])
        {
            return Err(ScenarioError::ObstacleTouchesRobot {
                path: path.to_path_buf(),
                index: k,
                name: o.name.clone().unwrap_or_else(|| format!("obstacle[{k}]")),
            });
        }
    }
    let cameras = scenario
        .camera
        .iter()
        .enumerate()
        .map(|(k, c)| load_camera(&scenario, k, c, path, &dir))
        .collect::<Result<Vec<_>>>()?;
    let w = &scenario.workspace;
    let ws = WorkspaceBox::new(w.min.into(), w.max.into(), w.tolerance)
        .map_err(checker_err(path, "workspace"))?;
    check_obstacles_outside_statics(&scenario, path)?;
    check_cameras_outside_statics(&scenario, &cameras, path)?;
    let statics: Vec<PlacedShape> = scenario.static_objects.iter().map(placed).collect();
    let deviations = geometry_warnings(&robot, selected, &world);
    // The checker and its static-occlusion bound, and beside them the tessellated scene
    // that rendered frames are drawn from (its set-up is serial work, as is the checker's).
    let renders = (scenario.camera.iter()).any(|c| matches!(c.frames, CameraFrames::Rendered));
    let rendered = std::sync::OnceLock::new();
    let (checker, ()) = rayon::join(
        || -> Result<(Checker, Vec<Warning>)> {
            let (checker, mut warnings) =
                Checker::new(robot, cameras, ws, checker_config(&scenario))
                    .map_err(checker_err(path, "camera"))?;
            warnings.extend(deviations);
            let checker = checker
                .with_static_geometry(&statics)
                .map_err(checker_err(path, "static"))?;
            warnings.extend(checker.static_view_warnings());
            Ok((checker, warnings))
        },
        || {
            if renders {
                rendered.get_or_init(|| SceneObjects::new(&scenario, &world));
            }
        },
    );
    let (mut checker, warnings) = checker?;
    // Every camera's frames at once (read, or rendered).
    let frames: Vec<(Vec<RgbImage>, RgbImage)> = scenario
        .camera
        .par_iter()
        .enumerate()
        .map(|(k, c)| {
            let field = format!("camera[{k}]");
            Ok(match &c.frames {
                CameraFrames::Files { reference, current } => {
                    let refs = reference
                        .iter()
                        .enumerate()
                        .map(|(i, f)| {
                            read_image(
                                path,
                                &format!("{field}.reference[{i}]"),
                                &scenario.resolve(&dir, f),
                            )
                        })
                        .collect::<Result<Vec<_>>>()?;
                    let cur = read_image(
                        path,
                        &format!("{field}.current"),
                        &scenario.resolve(&dir, current),
                    )?;
                    (refs, cur)
                }
                CameraFrames::Rendered => {
                    // Built above, beside the checker, whenever a camera renders.
                    let objects = rendered.get_or_init(|| SceneObjects::new(&scenario, &world));
                    let (r, c) = render_scene_frames(&scenario, objects, &checker, k);
                    (vec![r], c)
                }
            })
        })
        .collect::<Vec<Result<_>>>()
        .into_iter()
        .collect::<Result<_>>()?;
    // Every camera's reference band at once (taking the reference frames), then installed
    // in order.
    let (refs, current_frames): (Vec<_>, Vec<_>) = frames.into_iter().unzip();
    let bands = refs
        .into_par_iter()
        .enumerate()
        .map(|(k, refs)| {
            checker
                .reference_band_from(k, refs)
                .map_err(checker_err(path, format!("camera[{k}].reference")))
        })
        .collect::<Vec<Result<_>>>();
    for (k, band) in bands.into_iter().enumerate() {
        checker
            .set_reference_band(k, band?)
            .map_err(checker_err(path, format!("camera[{k}].reference")))?;
    }
    Ok(LoadedScenario {
        scenario,
        path: path.to_path_buf(),
        dir,
        checker,
        world,
        world_body: std::sync::OnceLock::new(),
        srdf,
        ignored_joints,
        warnings,
        current_frames,
    })
}

impl LoadedScenario {
    /// The world robot ([`LoadedScenario::world`]) at `q` as truth solids.
    pub fn world_solids(&self, q: &[f64]) -> Vec<truth::Solid> {
        self.world_body
            .get_or_init(|| truth::RobotBody::new(&self.world, world_source(&self.world)))
            .at(&self.world, q)
    }

    /// The scene images of the current frames at the scenario's current configuration.
    pub fn scene(&self) -> Result<argus_checker::Scene> {
        self.scene_with(&self.checker)
    }

    /// The scene of the current frames built by `checker` (this scenario's checker with
    /// another method, say).
    pub fn scene_with(&self, checker: &Checker) -> Result<argus_checker::Scene> {
        checker
            .scene(&self.current_frames, &self.scenario.robot.current)
            .map_err(checker_err(&self.path, "camera frames"))
    }
}
