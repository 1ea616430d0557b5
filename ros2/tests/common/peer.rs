//! The Eclipse Cyclone DDS test peers (`ros2/tests/peer/`): where their Python is, and a peer
//! process killed when dropped.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// The Python with `cyclonedds` that `ros2/tests/peer/install.sh` installs (or
/// `$ARGUS_CYCLONE_PYTHON`), if there is one.
pub fn python() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("ARGUS_CYCLONE_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        if Path::new(env!("CARGO_MANIFEST_DIR")).ends_with("ros2") {
            "../target/cyclone-venv/bin/python"
        } else {
            "target/cyclone-venv/bin/python"
        },
    );
    p.exists().then_some(p)
}

/// `python()`, or `None` after saying the test is skipped; under `CI=true` a missing peer
/// fails instead.
pub fn python_or_skip() -> Option<PathBuf> {
    let p = python();
    if p.is_none() {
        assert!(
            std::env::var("CI").is_err(),
            "the Cyclone DDS peer is not installed: run ros2/tests/peer/install.sh"
        );
        eprintln!("skipped: no Cyclone DDS peer (ros2/tests/peer/install.sh installs it)");
    }
    p
}

/// A peer process, killed when dropped.
pub struct Peer(Child);

impl Peer {
    /// Runs `script` (a file of `ros2/tests/peer/`) with `args` and waits until it prints
    /// `ready`.
    pub fn start(python: &Path, script: &str, args: &[String]) -> Peer {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = if root.ends_with("ros2") {
            root.join("tests/peer")
        } else {
            root.join("ros2/tests/peer")
        };
        let mut child = Command::new(python)
            .arg(dir.join(script))
            .args(args)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let out = child.stdout.take().unwrap();
        let mut line = String::new();
        BufReader::new(out).read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "ready", "{script} did not start");
        Peer(child)
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
