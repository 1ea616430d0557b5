//! An output file (`--out`) opened before the work and put in place after it: a path that
//! cannot be written fails at once, the file appears complete or not at all, and its
//! temporary name is unique in the target folder (never another file's, never another run's).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A file being written: a uniquely named temporary file beside its final path.
#[derive(Debug)]
pub struct OutFile {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
}

impl OutFile {
    /// Creates the temporary file in `path`'s folder (the current one for a bare name).
    pub fn create(path: &Path) -> Result<Self> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.is_empty() {
            anyhow::bail!("cannot write {}: not a file name", path.display());
        }
        if path.is_dir() {
            anyhow::bail!("cannot write {}: it is a folder", path.display());
        }
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".partial");
        // An ordinary file's mode (the umask applies), not a temporary file's private one.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let tmp = builder
            .tempfile_in(dir)
            .with_context(|| format!("cannot write {}", path.display()))?;
        super::interrupt::register(tmp.path());
        Ok(OutFile {
            path: path.to_path_buf(),
            tmp,
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `bytes` and renames the file into place.
    pub fn commit(mut self, bytes: &[u8]) -> Result<()> {
        let what = || format!("cannot write {}", self.path.display());
        self.tmp.write_all(bytes).with_context(what)?;
        self.tmp.flush().with_context(what)?;
        let path = self.path.clone();
        self.tmp
            .persist(&path)
            .map_err(|e| e.error)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_appears_complete_and_a_neighbour_named_like_a_temporary_survives() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("p.json");
        for old in ["p.partial", ".p.json.partial"] {
            std::fs::write(dir.path().join(old), "keep").unwrap();
        }
        let a = OutFile::create(&file).unwrap();
        let b = OutFile::create(&dir.path().join("p.csv")).unwrap();
        assert!(!file.exists(), "nothing in place before the commit");
        a.commit(b"{}").unwrap();
        b.commit(b"t,q\n").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "{}");
        assert_eq!(
            std::fs::read_to_string(dir.path().join("p.csv")).unwrap(),
            "t,q\n"
        );
        for old in ["p.partial", ".p.json.partial"] {
            assert_eq!(
                std::fs::read_to_string(dir.path().join(old)).unwrap(),
                "keep"
            );
        }
        // Nothing else is left behind; a dropped file leaves nothing either.
        drop(OutFile::create(&dir.path().join("q.json")).unwrap());
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 4, "{names:?}");
        assert!(OutFile::create(&dir.path().join("missing/p.json")).is_err());
    }
}
