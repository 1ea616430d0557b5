//! The embedded default scenario: a 6-axis arm in a 2 m cell, four cameras, a person at the
//! table. Compiled into the binary so `argus plan` (and `check`, `run`, `coverage`) with no
//! scenario works anywhere, also from an installed binary with no source tree.

use std::path::{Path, PathBuf};

use crate::error::{Result, ScenarioError};

const SCENARIO: &str = include_str!("../library/default_cell/scenario.toml");
const URDF: &str = include_str!("../library/robots/ur5.urdf");

/// The default scenario written out (with the URDF it names) into a fresh temporary folder,
/// which is removed when this value is dropped.
#[derive(Debug)]
pub struct DefaultCell {
    dir: tempfile::TempDir,
    path: PathBuf,
}

impl DefaultCell {
    /// Writes the default cell into a new folder under the system's temporary directory.
    pub fn write() -> Result<DefaultCell> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| ScenarioError::Io { path, source }
        };
        let tmp = std::env::temp_dir();
        let dir = tempfile::Builder::new()
            .prefix("argus-default-cell-")
            .tempdir_in(&tmp)
            .map_err(io(&tmp))?;
        let write = |rel: &str, text: &str| -> Result<PathBuf> {
            let p = dir.path().join(rel);
            if let Some(parent) = p.parent() {
                std::fs::create_dir_all(parent).map_err(io(parent))?;
            }
            std::fs::write(&p, text).map_err(io(&p))?;
            Ok(p)
        };
        let path = write("default_cell/scenario.toml", SCENARIO)?;
        write("robots/ur5.urdf", URDF)?;
        Ok(DefaultCell { dir, path })
    }

    /// The scenario file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary folder holding it (removed on drop).
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_cell_loads_and_leaves_nothing_behind() {
        let cell = DefaultCell::write().unwrap();
        let dir = cell.dir().to_path_buf();
        let loaded = crate::load(cell.path()).unwrap();
        assert_eq!(loaded.checker.cameras().len(), 4);
        assert!(dir.join("robots/ur5.urdf").is_file());
        drop(cell);
        assert!(!dir.exists(), "{} left behind", dir.display());
    }
}
