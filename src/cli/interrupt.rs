//! Ctrl-C (SIGINT, SIGTERM) ends `argus` without leaving its unfinished outputs behind: the
//! staging folders of `--report`/`--viz`/`render` and the temporary files of `--out` are
//! registered here and removed before the process exits with status 130.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Paths to remove if the process is interrupted (stale entries, already renamed or removed,
/// are harmless: removing them fails quietly).
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the handler (once, at start-up). Where no handler can be installed, an interrupt
/// ends the process as usual.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if let Some(flag) = GRACEFUL.get()
            && !flag.swap(true, Ordering::AcqRel)
        {
            // A long-running command ends itself (a node publishes a stop first); a second
            // interrupt ends the process at once.
            return;
        }
        remove_pending();
        std::process::exit(130);
    });
}

/// A command that must finish what it does before exiting (the ROS 2 node publishes a stop):
/// the first interrupt only sets the returned flag.
static GRACEFUL: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The flag the first interrupt sets instead of exiting (see [`GRACEFUL`]).
pub fn graceful() -> Arc<AtomicBool> {
    GRACEFUL
        .get_or_init(|| Arc::new(AtomicBool::new(false)))
        .clone()
}

/// Registers `path` (a staging folder or temporary file) for removal on interrupt.
pub fn register(path: &Path) {
    let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    pending.push(path.to_path_buf());
}

/// A staged output folder, registered for removal on interrupt.
pub fn staged(target: &Path) -> argus_viz::Result<argus_viz::StagedDir> {
    let dir = argus_viz::StagedDir::new(target)?;
    register(dir.staging());
    Ok(dir)
}

fn remove_pending() {
    let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    for p in pending.iter() {
        if p.is_dir() {
            let _ = std::fs::remove_dir_all(p);
        } else {
            let _ = std::fs::remove_file(p);
        }
    }
}
