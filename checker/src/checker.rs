//! The checker: robot, cameras and workspace set up once; scenes built per frame set;
//! configurations and motions checked against a scene.

use std::cell::Cell;
use std::sync::{Arc, OnceLock};

use image::RgbImage;
use nalgebra::Isometry3;
use rayon::prelude::*;

use crate::camera::{Camera, Rectifier, WorkspaceView};
use crate::config::{CheckerConfig, Method};
use crate::frames::{ReferenceBand, suppress_noise};
use crate::geometry::WorkspaceBox;
use crate::hull::{RobotCover, ThetaHull};
use crate::mask::{Mask, PixelRect};
use crate::occlusion::{HiddenDepth, StaticGeometry};
use crate::predicate::{CameraHit, Reason, Verdict, classify};
use crate::reconstruct::{DepthMap, Reconstructor};
use crate::robot::{GeometrySource, RobotModel};
use crate::scene::{Scene, SceneCamera};
use crate::silhouette::{RobotGeometry, Roi, SilhouetteScratch};
use crate::{CheckerError, Result};

/// Something worth telling the user that does not stop the checker.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// A camera sees only part of the workspace box; the out-of-view rule keeps it safe, but
    /// the unseen part uses up θ.
    PartialView {
        /// The camera.
        camera: String,
        /// Fraction of the grown box it sees.
        fraction: f64,
    },
    /// Foreground in a thin ring just outside the current robot image: calibration drift or a
    /// joint-state offset (or something touching the robot).
    CalibrationRing {
        /// The camera.
        camera: String,
        /// Foreground pixels in the ring.
        pixels: usize,
        /// Pixels in the ring.
        ring: usize,
    },
    /// Known static objects hide most of what a camera would see of the workspace box: it
    /// can vouch for little (obstacles behind the objects are masked there).
    HiddenByStatics {
        /// The camera.
        camera: String,
        /// Fraction of the grown box it sees past the static objects.
        fraction: f64,
    },
    /// On a link, the geometry of the other kind reaches outside the selected geometry by more
    /// than [`GEOMETRY_DEVIATION_WARNING`]: the robot may occupy space the check never tests.
    GeometryDeviation {
        /// The link.
        link: String,
        /// The geometry argus checks with.
        selected: GeometrySource,
        /// How far (m) the other kind reaches outside it (at least).
        deviation: f64,
    },
}

/// One-sided deviation (m) between a link's two kinds of geometry above which
/// [`Warning::GeometryDeviation`] is raised.
pub const GEOMETRY_DEVIATION_WARNING: f64 = 0.01;

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::PartialView { camera, fraction } => write!(
                f,
                "camera '{camera}' sees only {:.1} % of the workspace box",
                fraction * 100.0
            ),
            Warning::HiddenByStatics { camera, fraction } => write!(
                f,
                "camera '{camera}' sees only {:.1} % of the workspace box past the static objects",
                fraction * 100.0
            ),
            Warning::CalibrationRing {
                camera,
                pixels,
                ring,
            } => write!(
                f,
                "camera '{camera}': {pixels} foreground pixels in the {ring}-pixel ring just outside the robot image (calibration drift or joint-state offset?)"
            ),
            Warning::GeometryDeviation {
                link,
                selected,
                deviation,
            } => write!(
                f,
                "link '{link}': its {} geometry reaches {:.1} cm outside the {} geometry argus checks with (select geometry = \"{}\", or pad the link)",
                selected.other().as_str(),
                deviation * 100.0,
                selected.as_str(),
                selected.other().as_str()
            ),
        }
    }
}

/// Reusable buffers for queries: one per thread, no allocation per query.
#[derive(Clone, Debug)]
pub struct QueryScratch {
    pub(crate) poses: Vec<Isometry3<f64>>,
    pub(crate) silhouette: SilhouetteScratch,
    pub(crate) q: Vec<f64>,
    pub(crate) forced: Vec<bool>,
    pub(crate) intervals: Vec<(f64, f64)>,
    pub(crate) next_intervals: Vec<(f64, f64)>,
    pub(crate) order: Vec<usize>,
    pub(crate) far: Vec<f32>,
    pub(crate) optical: crate::occlusion::OpticalPiece,
    pub(crate) clean: Vec<usize>,
    /// Per link: θ-hull motion growth and speed bound.
    pub(crate) grow: Vec<f64>,
    pub(crate) speed: Vec<f64>,
    /// Buffers and piece order of θ-hull queries.
    pub(crate) hull: crate::hull::query::HullScratch,
    pub(crate) piece_order: Vec<usize>,
    /// When motion checks must stop (not certified: reported not free).
    pub(crate) deadline: Option<std::time::Instant>,
    /// Whether the last motion check stopped at the deadline.
    pub(crate) cut_short: bool,
}

impl QueryScratch {
    /// Motion checks made with this scratch stop at `deadline`: a motion not certified by then
    /// is reported not free ([`QueryScratch::cut_short`] says so). `None`: no deadline.
    pub fn set_deadline(&mut self, deadline: Option<std::time::Instant>) {
        self.deadline = deadline;
    }

    /// Whether the last motion check stopped at the deadline before deciding (its verdict is
    /// then "not free": not certified).
    pub fn cut_short(&self) -> bool {
        self.cut_short
    }
}

/// The multi-camera image-space collision checker.
#[derive(Clone, Debug)]
pub struct Checker {
    pub(crate) robot: RobotModel,
    pub(crate) geometry: RobotGeometry,
    /// The same geometry with every mesh's exact hull: the robot images of scenes.
    pub(crate) image_geometry: RobotGeometry,
    pub(crate) cameras: Vec<Camera>,
    pub(crate) rectifiers: Vec<Rectifier>,
    pub(crate) unseen: Vec<Mask>,
    pub(crate) views: Vec<WorkspaceView>,
    /// Per-pixel box depths and the pairwise reconstruction of the paper's predicate, built on
    /// first use (the θ-hull needs neither).
    depth: OnceLock<Vec<DepthMap>>,
    reconstructor: OnceLock<Reconstructor>,
    pub(crate) references: Vec<Option<ReferenceBand>>,
    pub(crate) workspace: WorkspaceBox,
    pub(crate) config: CheckerConfig,
    pub(crate) motion_bounds: Vec<f64>,
    pub(crate) statics: StaticGeometry,
    pub(crate) hidden: Vec<Option<Arc<HiddenDepth>>>,
    /// Per camera: whether the robot's fixed links (never moved by a joint) have a point static
    /// geometry may hide from it (then every query is hit there).
    pub(crate) fixed_hidden: Vec<bool>,
    /// Per piece: whether its link moves with the configuration.
    pub(crate) piece_moves: Vec<bool>,
    /// Sphere trees covering the pieces (θ-hull queries).
    pub(crate) cover: RobotCover,
    /// Per link, per configuration index: lever arms ([`RobotModel::link_levers`]).
    pub(crate) levers: Vec<Vec<(f64, f64)>>,
}

impl Checker {
    /// A camera seeing at least this fraction of the box's sample points counts as seeing it
    /// all (the sample grid includes the box's own corners and faces, where rounding decides).
    pub const FULL_VIEW: f64 = 0.999;

    /// Sets up the checker. Fails on fewer than 2 cameras, θ ≥ C, duplicate camera names, a
    /// camera that sees none of the workspace box, or cameras whose images would need more
    /// memory than [`crate::memory::memory_limit`] (estimated before anything is allocated);
    /// warns about partial views. A cell with
    /// static objects adds them with [`Checker::with_static_geometry`].
    pub fn new(
        robot: RobotModel,
        cameras: Vec<Camera>,
        workspace: WorkspaceBox,
        config: CheckerConfig,
    ) -> Result<(Self, Vec<Warning>)> {
        config.validate(cameras.len())?;
        let (needed, limit) = (
            crate::memory::estimated_bytes(&cameras, config.method),
            crate::memory::memory_limit(),
        );
        if needed > limit {
            return Err(CheckerError::TooMuchMemory {
                cameras: cameras.len(),
                megapixels: cameras
                    .iter()
                    .map(|c| f64::from(c.width()) * f64::from(c.height()))
                    .sum::<f64>()
                    / 1e6,
                method: config.method,
                needed_gib: needed as f64 / f64::from(1u32 << 30),
                limit_gib: limit as f64 / f64::from(1u32 << 30),
            });
        }
        for (k, c) in cameras.iter().enumerate() {
            if cameras[..k].iter().any(|o| o.name() == c.name()) {
                return Err(CheckerError::InvalidParameter {
                    what: "camera name".into(),
                    value: c.name().into(),
                    reason: "camera names must be unique".into(),
                });
            }
        }
        let mut warnings = Vec::new();
        let rectifiers: Vec<Rectifier> = cameras.iter().map(Rectifier::new).collect();
        // What a camera sees counts only where its rectified image has a raw source.
        let views: Vec<WorkspaceView> = cameras
            .iter()
            .zip(&rectifiers)
            .map(|(c, r)| c.workspace_view_within(&workspace, Some(r.valid())))
            .collect();
        for (c, v) in cameras.iter().zip(&views) {
            if v.fraction_seen <= 0.0 {
                return Err(CheckerError::CameraSeesNoWorkspace {
                    camera: c.name().into(),
                });
            }
            if v.fraction_seen < Self::FULL_VIEW {
                warnings.push(Warning::PartialView {
                    camera: c.name().into(),
                    fraction: v.fraction_seen,
                });
            }
        }
        let geometry = RobotGeometry::new(&robot, config.geometry)?;
        let image_geometry = RobotGeometry::exact(&robot, config.geometry)?;
        let motion_bounds = robot.motion_bounds(config.geometry);
        let unseen = rectifiers.iter().map(|r| r.valid().complement()).collect();
        let references = vec![None; cameras.len()];
        let hidden = vec![None; cameras.len()];
        let fixed_hidden = vec![false; cameras.len()];
        let piece_moves = geometry
            .pieces()
            .iter()
            .map(|p| !robot.link_is_fixed(p.link))
            .collect();
        let cover = RobotCover::new(&geometry, robot.links().len(), config.hull_voxel_m);
        let levers = (0..robot.links().len())
            .map(|l| robot.link_levers(l))
            .collect();
        let checker = Checker {
            robot,
            geometry,
            image_geometry,
            cameras,
            rectifiers,
            unseen,
            views,
            depth: OnceLock::new(),
            reconstructor: OnceLock::new(),
            references,
            workspace,
            config,
            motion_bounds,
            statics: StaticGeometry::default(),
            hidden,
            fixed_hidden,
            piece_moves,
            cover,
            levers,
        };
        // The θ-hull's voxels over the box must fit.
        checker.hull_grid_box(0.0)?;
        Ok((checker, warnings))
    }

    /// The robot model.
    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// The compiled robot geometry the silhouettes are made of.
    pub fn geometry(&self) -> &RobotGeometry {
        &self.geometry
    }

    /// The cameras, in order.
    pub fn cameras(&self) -> &[Camera] {
        &self.cameras
    }

    /// The workspace box.
    pub fn workspace(&self) -> &WorkspaceBox {
        &self.workspace
    }

    /// The parameters.
    pub fn config(&self) -> &CheckerConfig {
        &self.config
    }

    /// What each camera sees of the workspace box.
    pub fn views(&self) -> &[WorkspaceView] {
        &self.views
    }

    /// Per-pixel depth ranges of the grown workspace box, per camera.
    pub fn depth_maps(&self) -> &[DepthMap] {
        self.depth.get_or_init(|| {
            self.cameras
                .par_iter()
                .map(|c| DepthMap::new(c, &self.workspace))
                .collect()
        })
    }

    /// The paper's pairwise reconstruction (built on first use).
    fn reconstructor(&self) -> &Reconstructor {
        self.reconstructor
            .get_or_init(|| Reconstructor::new(&self.cameras, self.config.epipolar_tolerance_px))
    }

    /// Pixels of camera `cam` without a valid source after rectification.
    pub fn unseen(&self, cam: usize) -> &Mask {
        &self.unseen[cam]
    }

    /// Fresh query buffers.
    pub fn scratch(&self) -> QueryScratch {
        QueryScratch {
            poses: Vec::with_capacity(self.robot.links().len()),
            silhouette: self.geometry.scratch(),
            q: vec![0.0; self.robot.dof()],
            forced: vec![false; self.cameras.len()],
            intervals: Vec::with_capacity(64),
            next_intervals: Vec::with_capacity(64),
            order: (0..self.cameras.len()).collect(),
            far: vec![0.0; self.geometry.pieces().len()],
            optical: self.geometry.optical_scratch(),
            clean: Vec::with_capacity(self.cameras.len()),
            grow: vec![0.0; self.robot.links().len()],
            speed: vec![0.0; self.robot.links().len()],
            hull: crate::hull::query::HullScratch {
                stack: Vec::with_capacity(256),
                states: vec![0; crate::ThetaHull::scratch_len(self.cameras.len())],
            },
            piece_order: (0..self.geometry.pieces().len()).collect(),
            deadline: None,
            cut_short: false,
        }
    }

    pub(crate) fn check_image(&self, cam: usize, what: &str, img: &RgbImage) -> Result<()> {
        let c = &self.cameras[cam];
        if img.dimensions() != (c.width(), c.height()) {
            return Err(CheckerError::ImageSize {
                what: what.into(),
                camera: c.name().into(),
                width: img.width(),
                height: img.height(),
                expected_width: c.width(),
                expected_height: c.height(),
            });
        }
        Ok(())
    }

    /// Rectifies a raw frame of camera `cam` (a copy when the camera has no distortion).
    pub fn rectify(&self, cam: usize, raw: &RgbImage) -> Result<RgbImage> {
        self.check_image(cam, "frame", raw)?;
        Ok(self.rectifiers[cam].rectify(raw))
    }

    /// Sets the reference frames (raw, static environment only) of camera `cam`.
    pub fn set_reference(&mut self, cam: usize, raw: &[RgbImage]) -> Result<()> {
        let band = self.reference_band(cam, raw)?;
        self.set_reference_band(cam, band)
    }

    /// The reference band of camera `cam` from its raw reference frames (static environment
    /// only), without installing it: bands of several cameras can be built in parallel.
    pub fn reference_band(&self, cam: usize, raw: &[RgbImage]) -> Result<ReferenceBand> {
        for (k, r) in raw.iter().enumerate() {
            self.check_image(cam, &format!("reference frame {k}"), r)?;
        }
        let name = self.cameras[cam].name();
        if self.rectifiers[cam].is_identity() {
            return ReferenceBand::new(name, raw);
        }
        let rect: Vec<RgbImage> = raw
            .iter()
            .map(|r| self.rectifiers[cam].rectify(r))
            .collect();
        ReferenceBand::new(name, &rect)
    }

    /// Installs `band` ([`Checker::reference_band`]) as camera `cam`'s reference; a band of
    /// another size is refused.
    pub fn set_reference_band(&mut self, cam: usize, band: ReferenceBand) -> Result<()> {
        let c = &self.cameras[cam];
        let (width, height) = band.dimensions();
        if (width, height) != (c.width(), c.height()) {
            return Err(CheckerError::ImageSize {
                what: "reference band".into(),
                camera: c.name().into(),
                width,
                height,
                expected_width: c.width(),
                expected_height: c.height(),
            });
        }
        self.references[cam] = Some(band);
        Ok(())
    }

    /// The foreground of a raw current frame of camera `cam` against its reference, with
    /// noise suppression.
    pub fn foreground(&self, cam: usize, raw: &RgbImage) -> Result<Mask> {
        Ok(self.foreground_and_removed(cam, raw)?.0)
    }

    /// The suppressed foreground and the foreground pixels noise suppression removed. Removed
    /// pixels are "masked" (an obstacle there is not seen as object): the scene counts them
    /// with the pixels this camera cannot vouch for.
    pub(crate) fn foreground_and_removed(
        &self,
        cam: usize,
        raw: &RgbImage,
    ) -> Result<(Mask, Mask)> {
        let reference =
            self.references[cam]
                .as_ref()
                .ok_or_else(|| CheckerError::MissingReference {
                    camera: self.cameras[cam].name().into(),
                })?;
        self.check_image(cam, "frame", raw)?;
        let rectifier = &self.rectifiers[cam];
        let mut fg = if rectifier.is_identity() {
            reference.foreground(raw, self.config.threshold)
        } else {
            reference.foreground(&rectifier.rectify(raw), self.config.threshold)
        };
        if self.unseen[cam].bbox().is_some() {
            fg.and_not_assign(&self.unseen[cam]);
        }
        if self.config.opening_px == 0 && self.config.min_blob_px <= 1 {
            let none = Mask::new(fg.width(), fg.height());
            return Ok((fg, none));
        }
        let kept = suppress_noise(fg.clone(), self.config.opening_px, self.config.min_blob_px);
        let mut removed = fg;
        removed.and_not_assign(&kept);
        Ok((kept, removed))
    }

    /// Builds the scene images from raw current frames (one per camera, in camera order) taken
    /// at joint state `current`.
    pub fn scene(&self, frames: &[RgbImage], current: &[f64]) -> Result<Scene> {
        if frames.len() != self.cameras.len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "current frames".into(),
                given: frames.len(),
                cameras: self.cameras.len(),
            });
        }
        let (fg, removed): (Vec<Mask>, Vec<Mask>) = (0..frames.len())
            .into_par_iter()
            .map(|k| self.foreground_and_removed(k, &frames[k]))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        let mut scene = self.scene_from_parts(fg, Some(removed), current, &[])?;
        self.rebuild_hull(&mut scene)?;
        Ok(scene)
    }

    /// Builds the scene images from foreground masks (one per camera) at joint state `current`.
    pub fn scene_from_foreground(&self, foreground: Vec<Mask>, current: &[f64]) -> Result<Scene> {
        let mut scene = self.scene_from_parts(foreground, None, current, &[])?;
        self.rebuild_hull(&mut scene)?;
        Ok(scene)
    }

    /// The scene from foreground masks and, optionally, the pixels noise suppression removed,
    /// without its θ-hull (callers edit the images, then [`Checker::rebuild_hull`]).
    /// Cameras flagged in `untrusted` (missing entries: trusted) vouch for nothing: their
    /// objects count as everywhere in the reconstruction and every pixel as obstacle and
    /// pseudo-obstacle in the scene.
    pub(crate) fn scene_from_parts(
        &self,
        foreground: Vec<Mask>,
        removed: Option<Vec<Mask>>,
        current: &[f64],
        untrusted: &[bool],
    ) -> Result<Scene> {
        let untrusted_at = |k: usize| untrusted.get(k).copied().unwrap_or(false);
        if foreground.len() != self.cameras.len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "foreground masks".into(),
                given: foreground.len(),
                cameras: self.cameras.len(),
            });
        }
        for (k, f) in foreground.iter().enumerate() {
            let c = &self.cameras[k];
            if (f.width(), f.height()) != (c.width(), c.height()) {
                return Err(CheckerError::ImageSize {
                    what: "foreground mask".into(),
                    camera: c.name().into(),
                    width: f.width(),
                    height: f.height(),
                    expected_width: c.width(),
                    expected_height: c.height(),
                });
            }
        }
        self.robot.validate_config(current)?;
        let robot: Vec<Mask> = (0..self.cameras.len())
            .into_par_iter()
            .map(|k| self.robot_image_unchecked(k, current))
            .collect();
        // The θ-hull needs no reconstruction: every robot pixel counts as possibly hiding an
        // obstacle (the trivially conservative pseudo-obstacle set, which is also what growth
        // between frames spreads).
        let pseudo = if self.config.method == Method::Hull {
            robot.clone()
        } else {
            let objects: Vec<Mask> = foreground
                .iter()
                .zip(&robot)
                .enumerate()
                .map(|(k, (f, r))| {
                    if untrusted_at(k) {
                        return Mask::full(f.width(), f.height());
                    }
                    let mut o = f.clone();
                    o.and_not_assign(r);
                    o
                })
                .collect();
            self.reconstructor().pseudo_obstacles(
                &self.cameras,
                self.depth_maps(),
                &robot,
                &objects,
                self.config.needed(self.cameras.len()),
            )
        };
        let cameras = foreground
            .into_iter()
            .zip(robot)
            .zip(pseudo)
            .enumerate()
            .map(|(k, ((f, r), p))| {
                if untrusted_at(k) {
                    return SceneCamera::untrusted(r);
                }
                match removed
                    .as_ref()
                    .map(|m| &m[k])
                    .filter(|m| m.bbox().is_some())
                {
                    None => SceneCamera::new(f, r, p, &self.unseen[k]),
                    Some(gone) => {
                        let mut unseen = self.unseen[k].clone();
                        unseen.or_assign(gone);
                        SceneCamera::new(f, r, p, &unseen)
                    }
                }
            })
            .collect();
        Ok(Scene::new(cameras, current.to_vec()))
    }

    /// The robot image of camera `cam` at `q`, dilated by the robot margin.
    pub fn robot_image(&self, cam: usize, q: &[f64]) -> Result<Mask> {
        self.robot.validate_config(q)?;
        Ok(self.robot_image_unchecked(cam, q))
    }

    fn robot_image_unchecked(&self, cam: usize, q: &[f64]) -> Mask {
        let mut poses = Vec::new();
        self.robot.link_poses(q, &mut poses);
        let mut s = self.image_geometry.scratch();
        let half = 0.5 + self.config.robot_margin_px as f64;
        // Exact hulls: a larger image would turn obstacle pixels next to the robot into robot
        // pixels (masked) and weaken the θ assumption.
        self.image_geometry
            .mask(&self.cameras[cam], &poses, half, &mut s)
            .0
    }

    /// Calibration self-check: foreground left in a thin ring (3 px) just outside each current
    /// robot image, where the next ring out (4–8 px) is background. A sliver hugging the
    /// silhouette is what calibration drift or a joint-state offset leaves; an object that
    /// merely touches the robot in the image extends into the outer ring too and is not
    /// counted. Warns when the sliver covers at least 2 % of the ring (and 20 pixels).
    pub fn calibration_check(&self, scene: &Scene) -> Vec<Warning> {
        scene
            .cameras()
            .iter()
            .zip(&self.cameras)
            .filter_map(|(sc, cam)| {
                let inner = sc.robot().dilate_square(3);
                let mut ring = inner.clone();
                ring.and_not_assign(sc.robot());
                let mut outer = sc.robot().dilate_square(8);
                outer.and_not_assign(&inner);
                outer.and_assign(sc.foreground());
                let touching = outer.dilate_square(5);
                let mut sliver = ring.clone();
                sliver.and_assign(sc.foreground());
                sliver.and_not_assign(&touching);
                let (pixels, ring_px) = (sliver.count(), ring.count());
                (pixels >= 20 && pixels * 50 >= ring_px).then(|| Warning::CalibrationRing {
                    camera: cam.name().into(),
                    pixels,
                    ring: ring_px,
                })
            })
            .collect()
    }

    /// Full verdict for configuration `q` under the configured method: every camera evaluated
    /// with the Table 1 case (paper), or where the robot meets the θ-hull (hull).
    pub fn check(&self, scene: &Scene, q: &[f64], scratch: &mut QueryScratch) -> Result<Verdict> {
        self.prepare(scene, scratch)?;
        self.robot.validate_config(q)?;
        self.robot.link_poses(q, &mut scratch.poses);
        let inside = self
            .geometry
            .inside_box(&scratch.poses, &self.workspace, 0.0);
        if let Some(hull) = self.scene_hull(scene)? {
            let witness = crate::hull::query::cover_hit(
                &self.cover,
                hull,
                &scratch.poses,
                None,
                &mut scratch.piece_order,
                &mut scratch.hull,
            );
            let (collision, reason) = if inside {
                (witness.is_some(), Reason::Images)
            } else {
                (true, Reason::OutsideWorkspace)
            };
            return Ok(Verdict {
                collision,
                case: None,
                reason,
                cameras: Vec::new(),
                hull: witness,
            });
        }
        let half = 0.5 + self.config.robot_margin_px as f64;
        let cameras: Vec<CameraHit> = (0..self.cameras.len())
            .map(|k| self.camera_hit(scene, k, half, 0.0, false, scratch))
            .collect();
        let case = classify(&cameras, self.config.theta);
        let (collision, reason) = if inside {
            (case.is_collision(), Reason::Images)
        } else {
            (true, Reason::OutsideWorkspace)
        };
        Ok(Verdict {
            collision,
            case: Some(case),
            reason,
            cameras,
            hull: None,
        })
    }

    /// The scene's θ-hull when the method is the hull (an error if the scene has none), `None`
    /// under the paper's method.
    pub(crate) fn scene_hull<'s>(&self, scene: &'s Scene) -> Result<Option<&'s ThetaHull>> {
        match self.config.method {
            Method::Paper if scene.hull().is_some() => Err(CheckerError::SceneForHull),
            Method::Paper => Ok(None),
            Method::Hull => scene.hull().map(Some).ok_or(CheckerError::SceneWithoutHull),
        }
    }

    /// Whether configuration `q` is free; stops at the first camera (paper) or the first
    /// piece (hull) that decides.
    pub fn is_free(&self, scene: &Scene, q: &[f64], scratch: &mut QueryScratch) -> Result<bool> {
        self.prepare(scene, scratch)?;
        self.robot.validate_config(q)?;
        self.robot.link_poses(q, &mut scratch.poses);
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.hull_free_at_poses(hull, false, 0.0, scratch));
        }
        scratch.forced.iter_mut().for_each(|f| *f = false);
        let half = 0.5 + self.config.robot_margin_px as f64;
        Ok(self.free_at_poses(scene, half, 0.0, scratch))
    }

    /// The hot path on poses already in `scratch.poses`: box rule, then cameras in order with
    /// early exit. Cameras flagged in `scratch.forced` count as hit by obstacles. A negative
    /// `box_extra` (a motion interval's 3-D travel half) is also how much farther from each
    /// camera the robot may reach than at these poses.
    pub(crate) fn free_at_poses(
        &self,
        scene: &Scene,
        half: f64,
        box_extra: f64,
        scratch: &mut QueryScratch,
    ) -> bool {
        if !self
            .geometry
            .inside_box(&scratch.poses, &self.workspace, box_extra)
        {
            return false;
        }
        // Cameras in the order of `scratch.order`; a camera that showed no obstacle moves to
        // the front, since neighbouring queries (motion samples) tend to be free by the same
        // cameras. The verdict is decided as soon as it cannot change: free once a camera
        // shows nothing (case a) or once too few cameras are left to reach C − θ with
        // obstacles (case b). Static occlusion only adds unseen hits, never obstacle hits, so
        // it cannot change a case-b verdict: a camera whose images show nothing but whose view
        // static geometry may cut is set aside, and asked whether static geometry hides part of
        // the robot only if the obstacle cameras reach C − θ. The order changes only the
        // work, not the verdict.
        let c = self.cameras.len();
        let needed = self.config.needed(c);
        let mut with_obstacle = 0;
        scratch.clean.clear();
        for n in 0..c {
            let k = scratch.order[n];
            if scratch.forced[k] {
                with_obstacle += 1;
                continue;
            }
            let h = self.image_hit(scene, k, half, true, scratch);
            if !h.any() {
                scratch.order[..=n].rotate_right(1);
                if self.hidden[k].is_none() {
                    return true;
                }
                scratch.clean.push(k);
            } else if h.obstacle {
                with_obstacle += 1;
            } else {
                scratch.order[..=n].rotate_right(1);
            }
            if with_obstacle + (c - n - 1) < needed {
                return true;
            }
        }
        if with_obstacle < needed {
            return true;
        }
        let slack = (-box_extra).max(0.0);
        for i in 0..scratch.clean.len() {
            let k = scratch.clean[i];
            if !self.static_hit(k, half, slack, scratch) {
                return true;
            }
        }
        false
    }

    /// What the robot image at `scratch.poses` (pixel half-size `half`) meets in camera `k`;
    /// `slack`: metres the robot may reach beyond these poses (static occlusion).
    /// `fast`: stop at the first obstacle pixel (then `pseudo` may be incomplete).
    pub(crate) fn camera_hit(
        &self,
        scene: &Scene,
        k: usize,
        half: f64,
        slack: f64,
        fast: bool,
        scratch: &mut QueryScratch,
    ) -> CameraHit {
        let mut hit = self.image_hit(scene, k, half, fast, scratch);
        // Static occlusion matters only while nothing else made the camera's answer.
        if !(hit.pseudo || fast && hit.obstacle) && self.static_hit(k, half, slack, scratch) {
            hit.pseudo = true;
            hit.unseen = true;
        }
        hit
    }

    /// [`Checker::camera_hit`] from the scene images alone (no static occlusion).
    fn image_hit(
        &self,
        scene: &Scene,
        k: usize,
        half: f64,
        fast: bool,
        scratch: &mut QueryScratch,
    ) -> CameraHit {
        let sc = &scene.cameras()[k];
        let nothing = PixelRect {
            x0: 0,
            y0: 0,
            x1: 0,
            y1: 0,
        };
        // With nothing to hit, only the out-of-view flags matter: a one-pixel region of
        // interest lets pieces wholly inside the image be skipped.
        let roi = Roi {
            rect: sc.occupied().bbox().unwrap_or(nothing),
            blocks: Some(sc.occupied_blocks()),
        };
        // Once pseudo-obstacle pixels are known to be hit, only obstacle pixels can change the
        // answer: the remaining pieces are looked at only where obstacle pixels are.
        let obstacle_roi = Roi {
            rect: sc.obstacle().bbox().unwrap_or(nothing),
            blocks: Some(sc.obstacle_blocks()),
        };
        let pseudo_known = Cell::new(false);
        // Block level first, piece by piece: a piece is rasterized in pixels only in the rows
        // of the block rows where it met an occupied block (its other pixels cannot meet an
        // occupied pixel); if no piece met one, the robot image meets nothing.
        let mut obstacle = false;
        let (any_block, rep) = self.geometry.two_level_spans(
            &self.cameras[k],
            &scratch.poses,
            half,
            Some(roi),
            Some((&pseudo_known, obstacle_roi)),
            &mut scratch.silhouette,
            |y, a, b| {
                if pseudo_known.get() {
                    sc.obstacle_blocks().any_in_span(y, a, b)
                } else {
                    sc.occupied_blocks().any_in_span(y, a, b)
                }
            },
            |y, a, b| {
                if pseudo_known.get() {
                    // Only obstacle pixels are left to find (the stream stops at the first).
                    obstacle = obstacle || sc.obstacle().any_in_span(y, a, b);
                    return obstacle;
                }
                if !sc.occupied().any_in_span(y, a, b) {
                    return false;
                }
                obstacle = obstacle || sc.obstacle().any_in_span(y, a, b);
                if sc.pseudo_or_unseen().any_in_span(y, a, b) {
                    pseudo_known.set(true);
                }
                obstacle && (fast || pseudo_known.get())
            },
        );
        let unseen = rep.unseen();
        if !any_block {
            return CameraHit {
                obstacle: false,
                pseudo: unseen,
                unseen,
            };
        }
        CameraHit {
            obstacle,
            pseudo: pseudo_known.get() || unseen,
            unseen,
        }
    }
}

/// Which links and cameras take part in a collision verdict (for messages, not the hot path).
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionReport {
    /// The verdict.
    pub verdict: Verdict,
    /// Names of the cameras whose robot image meets obstacle pixels.
    pub cameras: Vec<String>,
    /// Names of the links whose own image meets obstacle or pseudo-obstacle pixels in some
    /// camera, those meeting obstacle pixels first.
    pub links: Vec<String>,
}

impl Checker {
    /// Explains the verdict for `q`: which cameras see obstacles and which links touch them.
    pub fn explain(&self, scene: &Scene, q: &[f64]) -> Result<CollisionReport> {
        let mut scratch = self.scratch();
        let verdict = self.check(scene, q, &mut scratch)?;
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.explain_hull(scene, hull, verdict, &mut scratch));
        }
        let cameras = self
            .cameras
            .iter()
            .zip(&verdict.cameras)
            .filter(|(_, h)| h.obstacle)
            .map(|(c, _)| c.name().to_string())
            .collect();
        let half = 0.5 + self.config.robot_margin_px as f64;
        let (mut with_obstacle, mut with_pseudo) = (Vec::new(), Vec::new());
        for (li, link) in self.robot.links().iter().enumerate() {
            let pieces: Vec<_> = self
                .geometry
                .pieces()
                .iter()
                .filter(|p| p.link == li)
                .cloned()
                .collect();
            if pieces.is_empty() {
                continue;
            }
            let g = RobotGeometry::from_pieces(pieces);
            let (mut obstacle, mut pseudo) = (false, false);
            for (k, cam) in self.cameras.iter().enumerate() {
                let sc = &scene.cameras()[k];
                let mut s = g.scratch();
                g.spans(cam, &scratch.poses, half, None, &mut s, |y, a, b| {
                    obstacle |= sc.obstacle().any_in_span(y, a, b);
                    pseudo |= sc.pseudo_or_unseen().any_in_span(y, a, b);
                    obstacle
                });
                if let Some(hidden) = self.hidden[k].as_deref().filter(|_| !obstacle && !pseudo) {
                    pseudo = crate::static_hits::statically_hidden(
                        &g,
                        cam,
                        &scratch.poses,
                        0.5,
                        0.0,
                        hidden,
                        &|_| true,
                        &mut s,
                        &mut vec![0.0; g.pieces().len()],
                        &mut g.optical_scratch(),
                    );
                }
            }
            if obstacle {
                with_obstacle.push(link.name.clone());
            } else if pseudo {
                with_pseudo.push(link.name.clone());
            }
        }
        with_obstacle.extend(with_pseudo);
        Ok(CollisionReport {
            verdict,
            cameras,
            links: with_obstacle,
        })
    }

    /// Checks that `scene` was built for these cameras, and replaces a `scratch` made for a
    /// different checker (cheap: a few comparisons).
    pub(crate) fn prepare(&self, scene: &Scene, scratch: &mut QueryScratch) -> Result<()> {
        self.validate_scene(scene)?;
        if !self.scratch_fits(scratch) {
            *scratch = self.scratch();
        }
        Ok(())
    }

    /// Checks that `scene` has this checker's cameras and every mask a query or the θ-hull
    /// reads has the camera's size (the fields are public).
    pub fn validate_scene(&self, scene: &Scene) -> Result<()> {
        if scene.cameras().len() != self.cameras().len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "scene cameras".into(),
                given: scene.cameras().len(),
                cameras: self.cameras.len(),
            });
        }
        for (sc, c) in scene.cameras().iter().zip(self.cameras()) {
            for m in [
                &sc.occupied(),
                &sc.obstacle(),
                &sc.robot(),
                &sc.pseudo_or_unseen(),
            ] {
                let (w, h) = (m.width(), m.height());
                if (w, h) != (c.width(), c.height()) {
                    return Err(CheckerError::ImageSize {
                        what: "scene".into(),
                        camera: c.name().into(),
                        width: w,
                        height: h,
                        expected_width: c.width(),
                        expected_height: c.height(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether `scratch` was made for a checker of this size (safe to reuse across checkers).
    pub fn scratch_fits(&self, scratch: &QueryScratch) -> bool {
        scratch.silhouette.fits(&self.geometry)
            && scratch.q.len() == self.robot.dof()
            && scratch.forced.len() == self.cameras.len()
            && scratch.order.len() == self.cameras.len()
            && scratch.far.len() == self.geometry.pieces().len()
            && scratch.grow.len() == self.robot.links().len()
            && scratch.speed.len() == self.robot.links().len()
            && scratch.piece_order.len() == self.geometry.pieces().len()
    }
}
