//! The known geometry of a loaded scenario for the planners: joint limits, self-collision and
//! the known static objects (parry3d). The planners' full validity is
//! [`ScenarioValidity`]: the image predicate, then this.

use std::sync::Arc;

use argus_cell::ImageValidity;
use argus_cell::known_geometry::{ContactSampling, KnownGeometry};
use argus_planner::And;

use crate::error::{Result, ScenarioError};
use crate::load::{LoadedScenario, placed};

/// The image predicate, then the known geometry: the order `argus plan`, the suite and the
/// runs use (see [`And`] for why the image predicate goes first).
pub type ScenarioValidity<'a> = And<ImageValidity<'a>, &'a KnownGeometry>;

impl LoadedScenario {
    /// Self-collision (adjacent, rigidly joined and always-touching link pairs excluded) and
    /// the `[[static]]` objects (contacts present in every sampled configuration, such as the
    /// base on its pedestal, excluded), with the robot's collision geometry.
    pub fn known_geometry(&self) -> Result<KnownGeometry> {
        let planner_err = |e: argus_cell::CellError| ScenarioError::Planner {
            path: self.path.clone(),
            field: "robot (collision geometry, disabled_collisions)".into(),
            message: e.to_string(),
        };
        let objects = self
            .scenario
            .static_objects
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let p = placed(o);
                (
                    o.name.clone().unwrap_or_else(|| format!("static[{k}]")),
                    p.shape,
                    p.origin,
                )
            })
            .collect();
        let sampling = ContactSampling::default();
        let disabled: Vec<(String, String)> = self
            .scenario
            .robot
            .disabled_collisions
            .iter()
            .map(|[a, b]| (a.clone(), b.clone()))
            .collect();
        KnownGeometry::new(Arc::new(self.checker.robot().clone()))
            .and_then(|g| g.with_self_collision(&disabled, &sampling))
            .and_then(|g| g.with_statics(objects, &[], &sampling))
            .map_err(planner_err)
    }
}
