//! `--record DIR`: what the node decided on, in the recording format `argus run` plays back —
//! one folder per camera of PNG frames named by capture time in milliseconds, `joints.csv`
//! with one row per frame set (its time and the joint state then), and `goals.toml` with the
//! goals received as `[[goal]]` entries. Times count from the first frame set's whole second,
//! so the names stay short. Files are written by a thread of their own, off the decision path.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

use image::RgbImage;
use thiserror::Error;

/// Why a recording cannot be started.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The folder exists and is not empty, or cannot be created.
    #[error("recording folder {}: {reason}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

enum Job {
    Frame {
        camera: String,
        ms: u64,
        image: RgbImage,
    },
    Row(String),
    Goal(String),
    Finish,
}

/// Jobs queued for the writer at most; past that, frames are dropped (and counted) rather
/// than the decisions slowed or memory filled.
const QUEUE: usize = 256;

/// Writes a recording in the background.
pub struct Recorder {
    tx: SyncSender<Job>,
    dropped: usize,
    dropped_rows: usize,
    /// Goals not queued because the writer was behind.
    dropped_goals: usize,
    thread: Option<JoinHandle<Vec<String>>>,
    origin: Option<f64>,
    cameras: Vec<String>,
    written: Vec<Option<u64>>,
}

/// Milliseconds since the origin, rounded down (a frame is never put after its set).
fn millis(t: f64, origin: f64) -> u64 {
    ((t - origin) * 1000.0 + 1e-6).floor().max(0.0) as u64
}

impl Recorder {
    /// A recorder into `dir` (created; it must be empty if it exists) for the cameras named
    /// `cameras` and a robot with joints `joints`.
    ///
    /// # Errors
    ///
    /// A folder that is not empty or cannot be created.
    pub fn new(dir: &Path, cameras: &[String], joints: &[String]) -> Result<Self, RecordError> {
        let fail = |reason: String| RecordError::Folder {
            path: dir.to_path_buf(),
            reason,
        };
        if dir.exists() {
            let mut entries = std::fs::read_dir(dir).map_err(|e| fail(e.to_string()))?;
            if entries.next().is_some() {
                return Err(fail("exists and is not empty".into()));
            }
        }
        for c in cameras {
            std::fs::create_dir_all(dir.join(c)).map_err(|e| fail(e.to_string()))?;
        }
        let mut header = String::from("t");
        for j in joints {
            header.push(',');
            header.push_str(j);
        }
        header.push('\n');
        std::fs::write(dir.join("joints.csv"), header).map_err(|e| fail(e.to_string()))?;
        let (tx, rx) = sync_channel(QUEUE);
        let root = dir.to_path_buf();
        let thread = std::thread::spawn(move || write_all(&root, rx));
        Ok(Recorder {
            tx,
            dropped: 0,
            dropped_rows: 0,
            dropped_goals: 0,
            thread: Some(thread),
            origin: None,
            cameras: cameras.to_vec(),
            written: vec![None; cameras.len()],
        })
    }

    /// The frame set at `t` with its frames (capture time and image per camera) and the
    /// joint state then (`None`: unknown; the row is not written).
    pub fn frame_set(&mut self, t: f64, frames: &[Option<(f64, &RgbImage)>], q: Option<&[f64]>) {
        let origin = *self.origin.get_or_insert(t.floor());
        for (k, f) in frames.iter().enumerate() {
            let Some((stamp, image)) = f else { continue };
            let ms = millis(*stamp, origin);
            if self.written[k].is_some_and(|w| w >= ms) {
                continue;
            }
            let job = Job::Frame {
                camera: self.cameras[k].clone(),
                ms,
                image: (*image).clone(),
            };
            match self.tx.try_send(job) {
                Ok(()) => self.written[k] = Some(ms),
                Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => self.dropped += 1,
            }
        }
        if let Some(q) = q {
            let mut row = format!("{:.3}", millis(t, origin) as f64 / 1000.0);
            for v in q {
                row.push_str(&format!(",{v}"));
            }
            row.push('\n');
            // Never wait on the writer: a set whose row is dropped is missing from the replay.
            if self.tx.try_send(Job::Row(row)).is_err() {
                self.dropped_rows += 1;
            }
        }
    }

    /// A goal received at `t`.
    pub fn goal(&mut self, t: f64, q: &[f64]) {
        let origin = *self.origin.get_or_insert(t.floor());
        let entry = format!(
            "[[goal]]\nt = {:.3}\nq = {:?}\n\n",
            millis(t, origin) as f64 / 1000.0,
            q
        );
        // Never wait on the writer: a goal dropped is missing from goals.toml.
        if self.tx.try_send(Job::Goal(entry)).is_err() {
            self.dropped_goals += 1;
        }
    }

    /// Writes what is queued and stops the writer; the files it could not write, and the
    /// frames dropped because the writer was behind.
    pub fn finish(mut self) -> Vec<String> {
        let _ = self.tx.send(Job::Finish);
        let mut failed = self
            .thread
            .take()
            .and_then(|t| t.join().ok())
            .unwrap_or_default();
        if self.dropped_rows > 0 {
            failed.push(format!(
                "{} joints.csv rows (the writer fell behind; those frame sets are not in the replay)",
                self.dropped_rows
            ));
        }
        if self.dropped_goals > 0 {
            failed.push(format!(
                "{} goals in goals.toml (the writer fell behind)",
                self.dropped_goals
            ));
        }
        if self.dropped > 0 {
            failed.push(format!(
                "{} frames (the writer fell behind; their sets replay with the camera's previous frame)",
                self.dropped
            ));
        }
        failed
    }
}

fn write_all(root: &Path, rx: Receiver<Job>) -> Vec<String> {
    let mut failed = Vec::new();
    let append = |name: &str, text: &str| -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(root.join(name))?;
        f.write_all(text.as_bytes())
    };
    while let Ok(job) = rx.recv() {
        let result = match job {
            Job::Frame { camera, ms, image } => {
                let path = root.join(&camera).join(format!("{ms:06}.png"));
                image
                    .save(&path)
                    .map_err(|e| format!("{}: {e}", path.display()))
            }
            Job::Row(row) => append("joints.csv", &row).map_err(|e| format!("joints.csv: {e}")),
            Job::Goal(g) => append("goals.toml", &g).map_err(|e| format!("goals.toml: {e}")),
            Job::Finish => break,
        };
        if let Err(e) = result {
            failed.push(e);
        }
    }
    failed
}
