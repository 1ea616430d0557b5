//! `argus run --report DIR`: a self-contained HTML report of a run — `index.html` with the
//! timeline, events, snapshots of selected frame sets, latency histogram and (synthetic runs)
//! the ground-truth distance, every picture a file beside it — written into an output folder
//! that appears whole or not at all.

use anyhow::Result;
use argus_planner::replan::Action;
use argus_scenarios::LoadedScenario;
use argus_scenarios::run::{KeptFrame, RunLog};
use argus_viz::draw::INK;
use argus_viz::legend::{Queried, legend};
use argus_viz::montage::{line, montage};
use argus_viz::report::{Figure, FrameRow, RunReport, html};
use argus_viz::run_plot::{self, FrameSample, action_color};
use argus_viz::{StagedDir, overlay};
use image::RgbImage;

use super::run::percentile;

/// How many frame sets whose action or camera health changed get a snapshot (besides the
/// first and the last).
pub const SNAPSHOT_CHANGES: usize = 10;

/// The unhealthy cameras of frame set `frame` as `name: detail`.
fn failures(log: &RunLog, frame: usize, cameras: &[String]) -> Vec<String> {
    log.events
        .iter()
        .find(|e| e.frame == frame)
        .map(|e| {
            e.report
                .health
                .iter()
                .enumerate()
                .filter(|(_, h)| !h.is_ok())
                .map(|(k, h)| format!("{}: {h}", cameras[k]))
                .collect()
        })
        .unwrap_or_default()
}

/// The montage of every camera of a kept frame set: the scene overlays with the path ahead.
fn snapshot(loaded: &LoadedScenario, log: &RunLog, kf: &KeptFrame) -> Result<RgbImage> {
    let checker = &loaded.checker;
    let samples = overlay::samples_along(&kf.ahead, overlay::PATH_SAMPLES);
    let event = log.events.iter().find(|e| e.frame == kf.frame);
    let mut tiles = Vec::new();
    for (k, cam) in checker.cameras().iter().enumerate() {
        let blank;
        let raw = match kf.images.get(k).and_then(Option::as_ref) {
            Some(img) => img,
            None => {
                blank = RgbImage::new(cam.width(), cam.height());
                &blank
            }
        };
        let img = overlay::path_overlay(checker, &kf.scene, k, raw, &samples)?;
        let health = event.and_then(|e| e.report.health.get(k));
        let caption = match health {
            Some(h) if !h.is_ok() => format!("{} {}", cam.name(), h.as_str()),
            _ => cam.name().to_string(),
        };
        tiles.push((caption, img));
    }
    let mut header = vec![line(
        format!(
            "{}  frame {}  t {:.3} s  {}",
            loaded.scenario.name,
            kf.frame,
            kf.t,
            kf.action.as_str()
        ),
        action_color(kf.action.as_str()),
    )];
    header.extend(legend(
        &kf.scene,
        event.map(|e| e.report.reach_m),
        Queried::PathAhead,
    ));
    if let Some(e) = event {
        let mut info = format!("latency {:.1} ms", e.report.latency_s() * 1e3);
        if let Some(d) = e.truth_distance {
            info.push_str(&format!("  truth distance {d:.3} m"));
        }
        if e.report.decision.unavoidable {
            info.push_str("  stopping path not free");
        }
        header.push(line(info, INK));
    }
    Ok(montage(&header, &tiles))
}

fn fmt_s(v: Option<f64>, unit: &str, scale: f64) -> String {
    v.map_or("-".into(), |x| format!("{:.1} {unit}", x * scale))
}

/// Writes the report of `log` into `out` (see the module docs); `progress(done, total)` is
/// called after every snapshot.
pub fn write_report(
    mut out: StagedDir,
    loaded: &LoadedScenario,
    log: &RunLog,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<std::path::PathBuf> {
    let cameras: Vec<String> = loaded
        .checker
        .cameras()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let names: Vec<&str> = cameras.iter().map(String::as_str).collect();
    let mut snapshots = Vec::new();
    for (n, kf) in log.kept.iter().enumerate() {
        let file = format!("frame_{:04}.png", kf.frame);
        out.write_png(&file, &snapshot(loaded, log, kf)?)?;
        let mut caption = format!(
            "frame {} at {:.3} s: {}",
            kf.frame,
            kf.t,
            kf.action.as_str()
        );
        let bad = failures(log, kf.frame, &cameras);
        if !bad.is_empty() {
            caption.push_str(&format!(" ({})", bad.join("; ")));
        }
        snapshots.push(Figure {
            file,
            caption,
            frame: Some(kf.frame),
        });
        progress(n + 1, log.kept.len());
    }
    let samples: Vec<FrameSample> = log
        .events
        .iter()
        .map(|e| FrameSample {
            t: e.report.decision.t,
            action: e.report.decision.action.as_str().into(),
            latency_s: e.report.latency_s(),
            healthy: e.report.health.iter().map(|h| h.is_ok()).collect(),
            truth_distance: e.truth_distance,
        })
        .collect();
    let baseline: Option<Vec<(f64, &str)>> = log
        .baseline
        .as_ref()
        .map(|b| b.actions.iter().map(|(t, a)| (*t, a.as_str())).collect());
    out.write_text(
        "timeline.svg",
        &run_plot::timeline_svg(&samples, &names, baseline.as_deref())?,
    )?;
    let mut latencies: Vec<f64> = samples.iter().map(|s| s.latency_s).collect();
    out.write_text("latency.svg", &run_plot::latency_histogram_svg(&latencies)?)?;
    let mut charts = vec![Figure {
        file: "latency.svg".into(),
        caption: "Latency histogram: frame arrival to decision (scene update + validation and re-planning).".into(),
        frame: None,
    }];
    if log.truth_min_distance.is_some() {
        out.write_text(
            "distance.svg",
            &run_plot::distance_svg(&samples, log.truth_collision_at)?,
        )?;
        charts.push(Figure {
            file: "distance.svg".into(),
            caption: "Ground truth: the smallest distance between the robot's collision geometry and any obstacle from each frame set to the next (red line: first contact).".into(),
            frame: None,
        });
    }
    let recorded = argus_scenarios::run::run_section(loaded)
        .recording
        .is_some();
    let replans = log
        .events
        .iter()
        .filter(|e| e.report.decision.action == Action::Replanned)
        .count();
    let mut summary = vec![
        ("scenario".to_string(), loaded.path.display().to_string()),
        (
            "run".into(),
            if recorded {
                "recorded sequence"
            } else {
                "synthetic"
            }
            .into(),
        ),
        ("frame sets".into(), log.events.len().to_string()),
        (
            "cameras".into(),
            format!(
                "{} (theta = {})",
                cameras.join(", "),
                loaded.checker.config().theta
            ),
        ),
        (
            "arrived".into(),
            log.arrived_at
                .map_or("did not reach the goal".into(), |t| format!("at {t:.3} s")),
        ),
        ("re-plans".into(), replans.to_string()),
        (
            "latency median / p95 / max".into(),
            format!(
                "{} / {} / {}",
                fmt_s(percentile(&mut latencies, 0.5), "ms", 1e3),
                fmt_s(percentile(&mut latencies, 0.95), "ms", 1e3),
                fmt_s(percentile(&mut latencies, 1.0), "ms", 1e3)
            ),
        ),
    ];
    if let Some(rest) = log.rest_s {
        summary.push((
            "at rest (stopped or waiting)".into(),
            format!("{rest:.3} s"),
        ));
    }
    if let Some(b) = &log.baseline {
        summary.push((
            "knowing the obstacles (baseline)".into(),
            super::run::baseline_summary(log, b),
        ));
    }
    if let Some(d) = log.truth_min_distance {
        summary.push((
            "ground truth".into(),
            match log.truth_collision_at {
                Some(t) => format!("COLLISION at {t:.3} s"),
                None => format!("never touched an obstacle (closest {d:.3} m)"),
            },
        ));
    }
    let frames = log
        .events
        .iter()
        .map(|e| FrameRow {
            frame: e.frame,
            t: e.report.decision.t,
            action: e.report.decision.action.as_str().into(),
            latency_s: e.report.latency_s(),
            truth_distance: e.truth_distance,
            cameras: failures(log, e.frame, &cameras),
            note: if e.report.decision.unavoidable {
                "stopping path not free in this frame".into()
            } else {
                String::new()
            },
        })
        .collect();
    let report = RunReport {
        title: loaded.scenario.name.clone(),
        description: loaded.scenario.description.clone().unwrap_or_default(),
        summary,
        timeline: Some(Figure {
            file: "timeline.svg".into(),
            caption: if log.baseline.is_some() {
                "Latency per frame set, coloured by the replanner's action; below, the actions of the same replanner knowing the obstacles' true geometry (the baseline), and one strip per camera, red where its frame failed the health check."
            } else {
                "Latency per frame set, coloured by the replanner's action; below, one strip per camera, red where its frame failed the health check."
            }
            .into(),
            frame: None,
        }),
        snapshots,
        charts,
        frames,
    };
    out.write_text("index.html", &html(&report))?;
    let index = out.target().join("index.html");
    out.commit()?;
    Ok(index)
}
