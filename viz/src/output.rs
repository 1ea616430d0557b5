//! Output folders written all at once: files go to a staging folder first and are moved into
//! place only when every one of them was written, so a failure leaves nothing half-written.
//!
//! A folder that does not exist yet is staged as a hidden sibling (`.NAME.partial-PID`) and
//! renamed to NAME at the end; into an existing folder the files are staged in a hidden
//! subfolder and renamed one by one (same file system, so each rename is atomic). An unfinished
//! stage is removed when the [`StagedDir`] is dropped.

use std::path::{Path, PathBuf};

use image::RgbImage;

use crate::error::{Result, VizError};

/// An output folder being written.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    fresh: bool,
    files: Vec<String>,
    done: bool,
}

impl StagedDir {
    /// Prepares writing into `target` (created if missing, parents included). Fails, naming
    /// `target`, when it cannot be created or written, or exists and is not a folder.
    pub fn new(target: &Path) -> Result<StagedDir> {
        let err = |source| VizError::Output {
            path: target.to_path_buf(),
            source,
        };
        let pid = std::process::id();
        if target.exists() {
            if !target.is_dir() {
                return Err(VizError::NotAFolder {
                    path: target.to_path_buf(),
                });
            }
            let staging = target.join(format!(".argus-partial-{pid}"));
            std::fs::create_dir(&staging).map_err(err)?;
            return Ok(StagedDir {
                target: target.to_path_buf(),
                staging,
                fresh: false,
                files: Vec::new(),
                done: false,
            });
        }
        let name = target
            .file_name()
            .ok_or_else(|| err(std::io::Error::other("not a folder name")))?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(err)?;
        let staging = parent.join(format!(".{}.partial-{pid}", name.to_string_lossy()));
        std::fs::create_dir(&staging).map_err(err)?;
        Ok(StagedDir {
            target: target.to_path_buf(),
            staging,
            fresh: true,
            files: Vec::new(),
            done: false,
        })
    }

    /// The folder the files will end up in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The hidden staging folder (removed when the stage is dropped unfinished; a caller that
    /// may be interrupted removes it too).
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    fn stage(&mut self, name: &str) -> Result<PathBuf> {
        let plain = Path::new(name).file_name().is_some_and(|f| f == name);
        if !plain || name.starts_with('.') {
            return Err(VizError::FileName { name: name.into() });
        }
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.into());
        }
        Ok(self.staging.join(name))
    }

    /// Writes `img` as PNG file `name` (a plain file name).
    pub fn write_png(&mut self, name: &str, img: &RgbImage) -> Result<()> {
        let path = self.stage(name)?;
        img.save(&path).map_err(|e| match e {
            image::ImageError::IoError(source) => VizError::Output {
                path: self.target.clone(),
                source,
            },
            other => VizError::Encode {
                path: self.target.join(name),
                message: other.to_string(),
            },
        })
    }

    /// Writes `text` as file `name` (a plain file name).
    pub fn write_text(&mut self, name: &str, text: &str) -> Result<()> {
        let path = self.stage(name)?;
        std::fs::write(&path, text).map_err(|source| VizError::Output {
            path: self.target.clone(),
            source,
        })
    }

    /// Moves every written file into the target folder; returns their final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let err = |source| VizError::Output {
            path: self.target.clone(),
            source,
        };
        if self.fresh {
            std::fs::rename(&self.staging, &self.target).map_err(err)?;
        } else {
            for f in &self.files {
                std::fs::rename(self.staging.join(f), self.target.join(f)).map_err(err)?;
            }
            std::fs::remove_dir(&self.staging).map_err(err)?;
        }
        self.done = true;
        Ok(self.files.iter().map(|f| self.target.join(f)).collect())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_folder_appears_only_on_commit() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("a/b/out");
        let mut s = StagedDir::new(&target).unwrap();
        s.write_text("x.txt", "hello").unwrap();
        s.write_png("y.png", &RgbImage::new(3, 2)).unwrap();
        assert!(!target.exists());
        let files = s.commit().unwrap();
        assert_eq!(files.len(), 2);
        assert_eq!(entries(&target), ["x.txt", "y.png"]);
        assert_eq!(entries(&tmp.path().join("a/b")), ["out"]);
    }

    #[test]
    fn an_existing_folder_keeps_its_files_and_gets_the_new_ones() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("keep.txt"), "k").unwrap();
        let mut s = StagedDir::new(tmp.path()).unwrap();
        s.write_text("x.txt", "1").unwrap();
        assert_eq!(entries(tmp.path()).len(), 2, "staging folder only");
        s.commit().unwrap();
        assert_eq!(entries(tmp.path()), ["keep.txt", "x.txt"]);
    }

    #[test]
    fn failures_name_the_folder_and_leave_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let file = tmp.path().join("file");
        std::fs::write(&file, "").unwrap();
        let e = StagedDir::new(&file.join("out")).unwrap_err().to_string();
        assert!(e.contains("file/out"), "{e}");
        let e = StagedDir::new(&file).unwrap_err().to_string();
        assert!(e.contains("not a folder"), "{e}");
        // Dropped before commit: nothing left.
        let target = tmp.path().join("out");
        let mut s = StagedDir::new(&target).unwrap();
        s.write_text("x.txt", "1").unwrap();
        assert!(s.write_text("../escape.txt", "1").is_err());
        drop(s);
        assert_eq!(entries(tmp.path()), ["file"]);
    }
}
