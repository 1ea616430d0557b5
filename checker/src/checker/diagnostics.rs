//! Diagnostics: warnings that do not stop the checker, the calibration self-check, and the
//! explanation of a verdict (which cameras and links take part), for messages, never the hot
//! path.

use crate::Result;
use crate::predicate::Verdict;
use crate::robot::GeometrySource;
use crate::scene::Scene;
use crate::silhouette::RobotGeometry;

use super::Checker;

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
    /// Calibration self-check: foreground left in a thin ring (3 px) just outside each current
    /// robot image, where the next ring out (4–8 px) is background. A sliver hugging the
    /// silhouette is what calibration drift or a joint-state offset leaves; an object that
    /// merely touches the robot in the image extends into the outer ring too and is not
    /// counted. Warns when the sliver covers at least 2 % of the ring (and 20 pixels).
    pub fn calibration_check(&self, scene: &Scene) -> Vec<Warning> {
        scene
            .cameras()
            .iter()
            .zip(self.cameras())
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

    /// Explains the verdict for `q`: which cameras see obstacles and which links touch them.
    pub fn explain(&self, scene: &Scene, q: &[f64]) -> Result<CollisionReport> {
        let mut scratch = self.scratch();
        let verdict = self.check(scene, q, &mut scratch)?;
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.explain_hull(scene, hull, verdict, &mut scratch));
        }
        let cameras = self
            .cameras()
            .iter()
            .zip(&verdict.cameras)
            .filter(|(_, h)| h.obstacle)
            .map(|(c, _)| c.name().to_string())
            .collect();
        let half = self.config.robot_half_px();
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
            for (k, cam) in self.cameras().iter().enumerate() {
                let sc = &scene.cameras()[k];
                let mut s = g.scratch();
                g.spans(cam, &scratch.poses, half, None, &mut s, |y, a, b| {
                    obstacle |= sc.obstacle().any_in_span(y, a, b);
                    pseudo |= sc.pseudo_or_unseen().any_in_span(y, a, b);
                    obstacle
                });
                if let Some(hidden) = self.hidden_depth(k).filter(|_| !obstacle && !pseudo) {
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
}
