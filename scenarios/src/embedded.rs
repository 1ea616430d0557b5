//! The embedded default scenario: a 6-axis arm in a 2 m cell, four cameras, a person at the
//! table. Compiled into the binary so `argus plan` with no arguments works anywhere.

use std::path::PathBuf;

use crate::error::{Result, ScenarioError};

const SCENARIO: &str = include_str!("../library/default_cell/scenario.toml");
const URDF: &str = include_str!("../library/robots/ur5.urdf");

/// Writes the default scenario (and the URDF it names) into a fresh folder under the system's
/// temporary directory and returns the scenario file's path.
pub fn default_scenario() -> Result<PathBuf> {
    let root = std::env::temp_dir().join(format!("argus-default-cell-{}", std::process::id()));
    let write = |rel: &str, text: &str| -> Result<()> {
        let p = root.join(rel);
        if let Some(dir) = p.parent() {
            std::fs::create_dir_all(dir).map_err(|source| ScenarioError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        std::fs::write(&p, text).map_err(|source| ScenarioError::Io {
            path: p.clone(),
            source,
        })
    };
    write("default_cell/scenario.toml", SCENARIO)?;
    write("robots/ur5.urdf", URDF)?;
    Ok(root.join("default_cell/scenario.toml"))
}
