//! The checker: robot, cameras and workspace set up once; scenes built per frame set;
//! configurations and motions checked against a scene.

use std::sync::{Arc, OnceLock};

use crate::camera::{Camera, WorkspaceView};
use crate::config::CheckerConfig;
use crate::geometry::WorkspaceBox;
use crate::hull::RobotCover;
use crate::mask::Mask;
use crate::occlusion::{HiddenBlocks, StaticGeometry};
use crate::reconstruct::{DepthMap, Reconstructor};
use crate::robot::RobotModel;
use crate::scene::Scene;
use crate::silhouette::RobotGeometry;
use crate::static_hits::PixelOcclusion;
use crate::{CheckerError, Result};

mod background;
mod diagnostics;
mod evaluate;
mod rig;
mod scene_build;
mod scratch;

pub use background::Background;
pub use diagnostics::{CollisionReport, GEOMETRY_DEVIATION_WARNING, Warning};
pub use rig::CameraRig;
pub use scratch::QueryScratch;

/// The multi-camera image-space collision checker.
#[derive(Clone, Debug)]
pub struct Checker {
    pub(crate) robot: RobotModel,
    pub(crate) geometry: RobotGeometry,
    /// The same geometry with every mesh's exact hull: the robot images of scenes.
    pub(crate) image_geometry: RobotGeometry,
    /// The cameras and what is derived from each.
    pub(crate) rig: Arc<CameraRig>,
    /// The pairwise reconstruction of the paper's predicate, built on first use (the θ-hull
    /// needs none).
    reconstructor: OnceLock<Reconstructor>,
    /// Every camera's reference band.
    background: Background,
    pub(crate) config: CheckerConfig,
    pub(crate) motion_bounds: Vec<f64>,
    pub(crate) statics: StaticGeometry,
    /// Per camera, the static-occlusion bound per block of pixels (the θ-hull's).
    pub(crate) hidden_blocks: Vec<Option<Arc<HiddenBlocks>>>,
    /// Per camera, the bound per pixel and what it says of the fixed links (the paper
    /// predicate's), built on first use and shared by clones.
    pub(crate) pixel_occlusion: Arc<[OnceLock<PixelOcclusion>]>,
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
        // The cameras' views and the robot's cover are independent set-up work.
        let (rig, robot_parts) = rayon::join(
            || CameraRig::new(cameras, &workspace),
            || -> Result<_> {
                let geometry = RobotGeometry::new(&robot, config.geometry)?;
                let image_geometry = RobotGeometry::exact(&robot, config.geometry)?;
                let cover = RobotCover::new(&geometry, robot.links().len(), config.hull_voxel_m);
                Ok((geometry, image_geometry, cover))
            },
        );
        for (c, v) in rig.cameras().iter().zip(rig.views()) {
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
        let (geometry, image_geometry, cover) = robot_parts?;
        let motion_bounds = robot.motion_bounds(config.geometry);
        let background = Background::new(rig.len());
        let hidden_blocks = vec![None; rig.len()];
        let pixel_occlusion = (0..rig.len()).map(|_| OnceLock::new()).collect();
        let piece_moves = geometry
            .pieces()
            .iter()
            .map(|p| !robot.link_is_fixed(p.link))
            .collect();
        let levers = (0..robot.links().len())
            .map(|l| robot.link_levers(l))
            .collect();
        let checker = Checker {
            robot,
            geometry,
            image_geometry,
            rig: Arc::new(rig),
            reconstructor: OnceLock::new(),
            background,
            config,
            motion_bounds,
            statics: StaticGeometry::default(),
            hidden_blocks,
            pixel_occlusion,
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
        self.rig.cameras()
    }

    /// The workspace box.
    pub fn workspace(&self) -> &WorkspaceBox {
        self.rig.workspace()
    }

    /// The parameters.
    pub fn config(&self) -> &CheckerConfig {
        &self.config
    }

    /// What each camera sees of the workspace box.
    pub fn views(&self) -> &[WorkspaceView] {
        self.rig.views()
    }

    /// Per-pixel depth ranges of the grown workspace box, per camera.
    pub fn depth_maps(&self) -> &[DepthMap] {
        self.rig.depth_maps()
    }

    /// The cameras and what is derived from each (shared by clones of this checker).
    pub fn rig(&self) -> &Arc<CameraRig> {
        &self.rig
    }

    /// The paper's pairwise reconstruction (built on first use).
    fn reconstructor(&self) -> &Reconstructor {
        self.reconstructor
            .get_or_init(|| Reconstructor::new(self.cameras(), self.config.epipolar_tolerance_px))
    }

    /// Pixels of camera `cam` without a valid source after rectification.
    pub fn unseen(&self, cam: usize) -> &Mask {
        self.rig.unseen(cam)
    }
}

impl Checker {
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
                cameras: self.cameras().len(),
            });
        }
        for (sc, c) in scene.cameras().iter().zip(self.cameras()) {
            for m in [
                &sc.occupied(),
                &sc.obstacle(),
                &sc.robot(),
                &sc.pseudo_or_unseen(),
            ] {
                c.check_size("scene", (m.width(), m.height()))?;
            }
        }
        Ok(())
    }
}
