//! Recorded sequences: per-camera folders of PNG frames named by capture time in milliseconds
//! (`cam0/001033.png` was captured at 1.033 s), and `joints.csv` with header
//! `t,<joint names>` and one row per frame set. The joint names may come in any order and
//! include joints that are not the robot's (ignored, listed in [`Recording::ignored_joints`])
//! and mimic joints (checked against their mimic relation); every configuration joint must be
//! named. Each row's frame set holds, per camera, the
//! newest frame captured no later than the row's time (none: missing; too old: stale, by the
//! health check). The recorded robot did what it did: argus reports per frame set what it would
//! command from the recorded joint state, and the executed trajectory is the recorded one.

use std::path::{Path, PathBuf};

use argus_checker::LiveFrame;
use argus_planner::timing::Trajectory;
use image::RgbImage;

use super::keep::Keeper;
use super::{RunEvent, RunLog, RunOptions};
use crate::error::{Result, ScenarioError};
use crate::load::LoadedScenario;

/// One row of `joints.csv` with the frame chosen per camera.
#[derive(Debug, Clone)]
pub struct RecordedFrameSet {
    /// Frame-set time, seconds.
    pub t: f64,
    /// Recorded joint state.
    pub q: Vec<f64>,
    /// Per camera: capture time and file of the newest frame not after `t`.
    pub frames: Vec<Option<(f64, PathBuf)>>,
}

/// A recorded sequence, indexed.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The recording folder.
    pub dir: PathBuf,
    /// The frame sets in time order.
    pub sets: Vec<RecordedFrameSet>,
    /// Names in the `joints.csv` header that are no joint of the robot (ignored).
    pub ignored_joints: Vec<String>,
}

fn bad(loaded: &LoadedScenario, file: &Path, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Recording {
        path: loaded.path.clone(),
        file: file.to_path_buf(),
        reason: reason.into(),
    }
}

/// Reads and indexes the recording in `dir` for the scenario's cameras and joints.
pub fn read_recording(loaded: &LoadedScenario, dir: &Path) -> Result<Recording> {
    let robot = loaded.checker.robot();
    let csv_path = dir.join("joints.csv");
    let text =
        std::fs::read_to_string(&csv_path).map_err(|e| bad(loaded, &csv_path, e.to_string()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| {
        bad(
            loaded,
            &csv_path,
            "is empty (expected a header t,<joint names>)",
        )
    })?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let names = robot.joint_names();
    let header_error = |why: String| {
        bad(
            loaded,
            &csv_path,
            format!(
                "header: {why} (expected t,<joint names>, e.g. t,{})",
                names.join(",")
            ),
        )
    };
    if cols.first() != Some(&"t") || cols.len() < 2 {
        return Err(header_error(
            "the first column must be t, then joint names".into(),
        ));
    }
    let given = &cols[1..];
    let mut seen = std::collections::BTreeSet::new();
    if let Some(dup) = given.iter().find(|n| !seen.insert(**n)) {
        return Err(header_error(format!("joint '{dup}' named twice")));
    }
    if let Some(missing) = names.iter().find(|n| !seen.contains(**n)) {
        return Err(header_error(format!("joint '{missing}' is missing")));
    }
    // The robot's joints in its own order need no look-up by name.
    let positional = given == names.as_slice();
    // Frames per camera: (capture time, file), sorted.
    let mut frames: Vec<Vec<(f64, PathBuf)>> = Vec::new();
    for cam in &loaded.scenario.camera {
        let folder = dir.join(&cam.name);
        let entries =
            std::fs::read_dir(&folder).map_err(|e| bad(loaded, &folder, e.to_string()))?;
        let mut list = Vec::new();
        for entry in entries {
            let p = entry
                .map_err(|e| bad(loaded, &folder, e.to_string()))?
                .path();
            let stem_ms: Option<u64> = p
                .file_stem()
                .and_then(|s| s.to_str())
                .and_then(|s| s.parse().ok());
            let ms = match (frame_format(&p), stem_ms) {
                (FrameFile::Image, Some(ms)) => ms,
                (FrameFile::Image, None) => {
                    return Err(bad(
                        loaded,
                        &p,
                        "frame file names must be capture times in milliseconds, e.g. 001033.png",
                    ));
                }
                // A file named like a frame in a format argus does not read would
                // otherwise be skipped and its camera reported "missing" every time.
                (FrameFile::Unreadable, Some(_)) => {
                    return Err(bad(
                        loaded,
                        &p,
                        "frames must be PNG or JPEG files (.png, .jpg, .jpeg)",
                    ));
                }
                // Notes, hidden files and the like beside the frames.
                (FrameFile::Unreadable, None) | (FrameFile::Other, _) => continue,
            };
            list.push((ms as f64 / 1000.0, p));
        }
        list.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        // Two frames of one capture time (`1033.png` and `001033.jpg`): which one a frame set
        // took would depend on the file system's order.
        if let Some(w) = list.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(bad(
                loaded,
                &w[1].1,
                format!(
                    "has the same capture time as {} (one frame per camera and millisecond)",
                    w[0].1.display()
                ),
            ));
        }
        frames.push(list);
    }
    let mut sets = Vec::new();
    let mut ignored = Vec::new();
    let mut last_t = f64::NEG_INFINITY;
    for (n, line) in lines {
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad(loaded, &csv_path, format!("line {}: not a number", n + 1)))?;
        if values.len() != cols.len() || values.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                loaded,
                &csv_path,
                format!("line {}: needs {} finite values", n + 1, cols.len()),
            ));
        }
        let t = values[0];
        if t <= last_t {
            return Err(bad(
                loaded,
                &csv_path,
                format!("line {}: times must increase", n + 1),
            ));
        }
        last_t = t;
        let at =
            |e: argus_checker::CheckerError| bad(loaded, &csv_path, format!("line {}: {e}", n + 1));
        let q = if positional {
            let q = values[1..].to_vec();
            robot.validate_config(&q).map_err(at)?;
            q
        } else {
            let named = given
                .iter()
                .map(|n| n.to_string())
                .zip(values[1..].iter().copied())
                .collect();
            let c = robot.config_from_names(&named).map_err(at)?;
            if ignored.is_empty() {
                ignored = c.ignored;
            }
            c.q
        };
        let chosen = frames
            .iter()
            .map(|list| {
                let k = list.partition_point(|(s, _)| *s <= t + 1e-9);
                (k > 0).then(|| list[k - 1].clone())
            })
            .collect();
        sets.push(RecordedFrameSet {
            t,
            q,
            frames: chosen,
        });
    }
    if sets.is_empty() {
        return Err(bad(loaded, &csv_path, "has no frame sets"));
    }
    Ok(Recording {
        dir: dir.to_path_buf(),
        sets,
        ignored_joints: ignored,
    })
}

/// What a file in a camera folder of a recording is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FrameFile {
    /// PNG or JPEG (any case: cameras and tools write `.PNG` and `.JPG` too).
    Image,
    /// Another image format argus does not read.
    Unreadable,
    /// Anything else: no extension, or not an image.
    Other,
}

fn frame_format(p: &Path) -> FrameFile {
    let Some(ext) = p.extension().and_then(|e| e.to_str()) else {
        return FrameFile::Other;
    };
    let ext = ext.to_ascii_lowercase();
    match ext.as_str() {
        "png" | "jpg" | "jpeg" => FrameFile::Image,
        "bmp" | "tif" | "tiff" | "webp" | "gif" | "ppm" | "pgm" | "pnm" | "exr" | "hdr" | "raw"
        | "heic" | "avif" => FrameFile::Unreadable,
        _ => FrameFile::Other,
    }
}

/// Plays a recording through the replanner.
pub(super) fn play(
    loaded: &LoadedScenario,
    rec: &Recording,
    opts: &RunOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<RunLog> {
    let mut rp = super::replanner(loaded, opts)?;
    let mut events = Vec::with_capacity(rec.sets.len());
    let mut arrived_at = None;
    let mut keeper = Keeper::new(opts.keep_frames);
    let mut goals = super::GoalSchedule::new(loaded);
    // Each camera's robot image at its own capture: the recorded joint states interpolated
    // there (never extrapolated, across at most RECORDED_JOINT_GAP); a frame that cannot be
    // placed is left out, and its camera vouches for nothing.
    let history = recorded_history(loaded, rec);
    for (frame, set) in rec.sets.iter().enumerate() {
        if let Some(goal) = goals.due(set.t) {
            rp.set_goal(goal)
                .map_err(|e| super::planner_err(loaded, "goal", e))?;
        }
        let images: Vec<Option<(f64, RgbImage)>> = set
            .frames
            .iter()
            .zip(loaded.checker.cameras())
            .map(|(f, cam)| {
                f.as_ref()
                    .map(|(stamp, file)| {
                        let img = image::open(file)
                            .map_err(|e| bad(loaded, file, e.to_string()))?
                            .to_rgb8();
                        if img.dimensions() != (cam.width(), cam.height()) {
                            return Err(bad(
                                loaded,
                                file,
                                format!(
                                    "image is {}x{}, camera '{}' is {}x{}",
                                    img.width(),
                                    img.height(),
                                    cam.name(),
                                    cam.width(),
                                    cam.height()
                                ),
                            ));
                        }
                        Ok((*stamp, img))
                    })
                    .transpose()
            })
            .collect::<Result<_>>()?;
        let joints: Vec<Option<Vec<f64>>> = images
            .iter()
            .map(|f| {
                f.as_ref()
                    .and_then(|(stamp, _)| history.as_ref().and_then(|h| h.at(*stamp).ok()))
            })
            .collect();
        let live: Vec<LiveFrame<'_>> = images
            .iter()
            .zip(&joints)
            .map(|(f, q)| match (f, q) {
                (Some((stamp, img)), Some(q)) => LiveFrame::new(img, *stamp).with_joints(q),
                _ => LiveFrame::missing(set.t),
            })
            .collect();
        let report = rp
            .on_frames(set.t, &live, Some(&set.q))
            .map_err(|e| super::planner_err(loaded, "run.recording", e))?;
        if keeper.active() {
            keeper.offer(
                frame,
                &report,
                || {
                    images
                        .iter()
                        .map(|f| f.as_ref().map(|(_, i)| i.clone()))
                        .collect()
                },
                rp.last_validity().map(|v| v.0.scene().clone()),
                || rp.replanner().motion().path_from(set.t),
            );
        }
        if report.decision.action == argus_planner::replan::Action::Arrived
            && arrived_at.is_none()
            && goals.all_given()
        {
            arrived_at = Some(set.t);
        }
        events.push(RunEvent {
            frame,
            report,
            truth_distance: None,
        });
        progress(frame + 1, rec.sets.len());
    }
    let t0 = rec.sets[0].t;
    let executed = Trajectory {
        duration_s: rec.sets.last().map_or(0.0, |s| s.t - t0),
        rate_hz: if rec.sets.len() > 1 {
            (rec.sets.len() - 1) as f64 / (rec.sets[rec.sets.len() - 1].t - t0)
        } else {
            0.0
        },
        t: rec.sets.iter().map(|s| s.t - t0).collect(),
        q: rec.sets.iter().map(|s| s.q.clone()).collect(),
        qd: rec
            .sets
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let (a, b) = if k + 1 < rec.sets.len() {
                    (s, &rec.sets[k + 1])
                } else if k > 0 {
                    (&rec.sets[k - 1], s)
                } else {
                    return vec![0.0; s.q.len()];
                };
                a.q.iter()
                    .zip(&b.q)
                    .map(|(x, y)| (y - x) / (b.t - a.t))
                    .collect()
            })
            .collect(),
    };
    Ok(RunLog {
        events,
        executed,
        arrived_at,
        rest_s: None,
        baseline: None,
        truth_min_distance: None,
        truth_collision_at: None,
        kept: keeper.finish(),
        ignored_joints: (!rec.ignored_joints.is_empty())
            .then(|| (rec.dir.join("joints.csv"), rec.ignored_joints.clone())),
    })
}

/// Widest gap between two `joints.csv` rows a camera's joint state is interpolated across,
/// seconds (at 15 rad/s² the interpolation is then within `a·gap²/8` ≈ 19 mrad).
pub(super) const RECORDED_JOINT_GAP: f64 = 0.1;

/// The recording's joint states as a history (`None` for a robot or rows it refuses).
fn recorded_history(loaded: &LoadedScenario, rec: &Recording) -> Option<argus_cell::JointHistory> {
    let mut h = argus_cell::JointHistory::new(
        loaded.checker.robot().dof(),
        RECORDED_JOINT_GAP,
        f64::MAX / 4.0,
    )
    .ok()?;
    for set in &rec.sets {
        h.push(set.t, &set.q).ok()?;
    }
    Some(h)
}
