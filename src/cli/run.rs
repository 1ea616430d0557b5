//! `argus run`: re-planning over time — a synthetic timed scenario rendered frame by frame, or
//! a recorded sequence — with an event log per frame set and the executed trajectory.

use std::path::PathBuf;
use std::process::ExitCode;

use super::out_file::OutFile;
use anyhow::{Result, bail};
use argus_planner::PlannerKind;
use argus_scenarios::run::{KeepFrames, RunLog, RunOptions};
use serde_json::json;

/// Arguments of `argus run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The scenario file (with `[plan]`, and `[run]`, `[[keyframe]]`, `[[fault]]` for a
    /// synthetic run or `[run] recording` for a recorded one; default: the embedded default
    /// cell).
    pub scenario: Option<PathBuf>,
    /// Simulated seconds (default: the scenario's `[run] duration`).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// `rrt-connect`, `prm` or `lazy-prm` (default: the scenario's, else lazy-prm).
    #[arg(long)]
    pub planner: Option<String>,
    /// Random seed (default: the scenario's `[plan] seed`, else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print the whole log as JSON instead of one line per event.
    #[arg(long)]
    pub json: bool,
    /// Also write the result: JSON, or CSV of the executed t,q,qd when the name ends in `.csv`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write an HTML report into DIR: index.html with the timeline, events, snapshots of
    /// selected frame sets, latency histogram and ground-truth distance, pictures beside it.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Skip the baseline of a synthetic run: the same replanner fed the obstacles' true
    /// geometry instead of the frames, whose time to goal prices seeing only through cameras.
    #[arg(long)]
    pub no_baseline: bool,
    /// Round every new path's corners within RAD (joint-space distance) where the frames
    /// certify the curve, and pass them without stopping (default: the scenario's `[run]
    /// blend_tolerance`; 0 rests at every waypoint).
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    pub blend: Option<f64>,
    /// No progress bars (they are drawn on stderr only when that is a terminal).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command: exit 0 when the robot reached the goal (and, with ground truth, never
/// touched an obstacle), 2 when it did not reach the goal, 3 on a ground-truth collision.
pub fn run(args: RunArgs) -> Result<ExitCode> {
    if let Some(d) = args.duration
        && !(d.is_finite() && d > 0.0)
    {
        bail!("--duration {d:?}: must be a positive number of seconds");
    }
    if let Some(b) = args.blend
        && !(b.is_finite() && b >= 0.0)
    {
        bail!("--blend {b:?}: must be a joint-space distance >= 0");
    }
    let planner = args
        .planner
        .as_deref()
        .map(PlannerKind::parse)
        .transpose()?;
    let (path, _default_cell) = super::scenario_or_default(args.scenario.as_deref())?;
    let loaded = argus_scenarios::load(&path)?;
    if let Some(d) = args.duration {
        let rate = argus_scenarios::run::run_section(&loaded).frame_rate;
        if argus_scenarios::run::frame_count(d, rate).is_none() {
            bail!(
                "--duration {}: at {rate} Hz that is more than {} frame sets",
                argus_scenarios::run::short_number(d),
                argus_scenarios::run::MAX_RUN_FRAMES
            );
        }
    }
    // The output file and the report folder are checked before the run: a path that cannot
    // be written fails at once, and nothing is left of it.
    let out_file = args.out.as_deref().map(OutFile::create).transpose()?;
    let report = args
        .report
        .as_deref()
        .map(super::interrupt::staged)
        .transpose()?;
    let opts = RunOptions {
        duration: args.duration,
        planner,
        seed: args.seed,
        linger: None,
        keep_frames: if report.is_some() {
            KeepFrames::Changes {
                max: super::report::SNAPSHOT_CHANGES,
            }
        } else {
            KeepFrames::None
        },
        no_baseline: args.no_baseline,
        blend_tolerance: args.blend,
    };
    super::warn_loaded(&loaded);
    let log = {
        let bar = super::progress::bar(args.quiet, "run", "frame sets");
        argus_scenarios::run::run(&loaded, &opts, &mut |d, n| bar.update(d, n))?
    };
    if let Some((file, names)) = &log.ignored_joints {
        eprintln!(
            "warning: {}: not joints of the robot, ignored: {}",
            file.display(),
            names.join(", ")
        );
    }
    let names: Vec<String> = loaded
        .checker
        .cameras()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let joints: Vec<&str> = loaded.checker.robot().joint_names();
    let mut out = to_json(&log, &names);
    out["joints"] = serde_json::json!(joints);
    if args.json {
        println!("{out}");
    } else {
        print_log(&log, &names);
    }
    if let Some(out) = report {
        let bar = super::progress::bar(args.quiet, "report", "snapshots");
        let index = super::report::write_report(out, &loaded, &log, &mut |d, n| bar.update(d, n))?;
        drop(bar);
        if !args.json {
            println!("report: {}", index.display());
        }
    }
    if let Some(file) = out_file {
        let text = match file.path().extension().and_then(|e| e.to_str()) {
            Some("csv") => log.executed.to_csv_named(&joints)?,
            _ => serde_json::to_string_pretty(&out)?,
        };
        file.commit(text.as_bytes())?;
    }
    Ok(if log.truth_collision_at.is_some() {
        ExitCode::from(3)
    } else if log.arrived_at.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

/// Latency percentile (nearest rank) of `values`, seconds.
pub fn percentile(values: &mut [f64], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let k = ((p * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1;
    Some(values[k])
}

fn to_json(log: &RunLog, cameras: &[String]) -> serde_json::Value {
    let events: Vec<serde_json::Value> = log
        .events
        .iter()
        .map(|e| {
            let r = &e.report;
            let unhealthy: Vec<serde_json::Value> = r
                .health
                .iter()
                .enumerate()
                .filter(|(_, h)| !h.is_ok())
                .map(|(k, h)| json!({"camera": cameras[k], "health": h.as_str(), "detail": h.to_string()}))
                .collect();
            json!({
                "frame": e.frame,
                "t": r.decision.t,
                "action": r.decision.action.as_str(),
                "plan_status": r.decision.plan_status.map(|s| s.as_str()),
                "unavoidable": r.decision.unavoidable,
                "latency_s": r.latency_s(),
                "scene_s": r.scene_s,
                "decide_s": r.decide_s,
                "reach_m": r.reach_m,
                "unhealthy": unhealthy,
                "q": r.q_capture,
                "truth_distance_m": e.truth_distance,
            })
        })
        .collect();
    let mut latencies: Vec<f64> = log.events.iter().map(|e| e.report.latency_s()).collect();
    let baseline = log.baseline.as_ref().map(|b| {
        let actions: Vec<serde_json::Value> = b
            .actions
            .iter()
            .map(|(t, a)| json!({"t": t, "action": a.as_str()}))
            .collect();
        json!({
            "arrived_at_s": b.arrived_at,
            "rest_s": b.rest_s,
            "truth_min_distance_m": b.truth_min_distance,
            "truth_collision_at_s": b.truth_collision_at,
            "reach_m": b.reach_m,
            "actions": actions,
        })
    });
    json!({
        "arrived_at_s": log.arrived_at,
        "rest_s": log.rest_s,
        "baseline": baseline,
        "price_of_seeing": log.price_of_seeing(),
        "truth_min_distance_m": log.truth_min_distance,
        "truth_collision_at_s": log.truth_collision_at,
        "latency_median_s": percentile(&mut latencies, 0.5),
        "latency_p95_s": percentile(&mut latencies, 0.95),
        "events": events,
        "executed": {
            "duration_s": log.executed.duration_s, "rate_hz": log.executed.rate_hz,
            "t": log.executed.t, "q": log.executed.q, "qd": log.executed.qd,
        },
    })
}

/// One line per frame set whose action or camera health changed, then a summary.
fn print_log(log: &RunLog, cameras: &[String]) {
    let mut last: Option<(String, Vec<bool>)> = None;
    for e in &log.events {
        let r = &e.report;
        let action = r.decision.action.as_str().to_string();
        let health: Vec<bool> = r.health.iter().map(|h| h.is_ok()).collect();
        let key = (action.clone(), health);
        if last.as_ref() == Some(&key)
            && r.decision.action != argus_planner::replan::Action::Replanned
        {
            continue;
        }
        let bad: Vec<String> = r
            .health
            .iter()
            .enumerate()
            .filter(|(_, h)| !h.is_ok())
            .map(|(k, h)| format!("{} {}", cameras[k], h))
            .collect();
        let mut line = format!(
            "frame {:4}  t {:6.3} s  {:9}  latency {:5.1} ms",
            e.frame,
            r.decision.t,
            action,
            r.latency_s() * 1e3
        );
        if let Some(d) = e.truth_distance {
            line.push_str(&format!("  truth distance {d:.3} m"));
        }
        if !bad.is_empty() {
            line.push_str(&format!("  cameras: {}", bad.join(", ")));
        }
        if r.decision.unavoidable {
            line.push_str("  (stopping path not free in this frame)");
        }
        println!("{line}");
        last = Some(key);
    }
    let mut latencies: Vec<f64> = log.events.iter().map(|e| e.report.latency_s()).collect();
    let median = percentile(&mut latencies, 0.5).unwrap_or(0.0);
    println!(
        "{} frame sets, latency median {:.1} ms; {}",
        log.events.len(),
        median * 1e3,
        match log.arrived_at {
            Some(t) => format!("arrived at {t:.3} s"),
            None => "did not reach the goal".into(),
        }
    );
    if let Some(d) = log.truth_min_distance {
        match log.truth_collision_at {
            Some(t) => println!("ground truth: COLLISION at {t:.3} s"),
            None => println!("ground truth: never touched an obstacle (closest {d:.3} m)"),
        }
    }
    if let Some(rest) = log.rest_s {
        let until = if log.arrived_at.is_some() {
            "before arriving"
        } else {
            "of the run"
        };
        println!("at rest (stopped or waiting) {rest:.3} s {until}");
    }
    if let Some(b) = &log.baseline {
        println!("{}", baseline_line(log, b));
    }
}

/// The summary line of the truth-knowing baseline.
fn baseline_line(log: &RunLog, b: &argus_scenarios::run::Baseline) -> String {
    format!(
        "baseline knowing the obstacles (same planner, limits and {:.3} m reach): {}",
        b.reach_m,
        baseline_summary(log, b)
    )
}

/// What the baseline did, and the price of seeing, in one phrase.
pub fn baseline_summary(log: &RunLog, b: &argus_scenarios::run::Baseline) -> String {
    let mut line = format!(
        "{}, at rest {:.3} s",
        match b.arrived_at {
            Some(t) => format!("arrived at {t:.3} s"),
            None => "did not reach the goal".into(),
        },
        b.rest_s
    );
    match (b.truth_collision_at, b.truth_min_distance) {
        (Some(t), _) => line.push_str(&format!(", COLLISION at {t:.3} s")),
        (None, Some(d)) => line.push_str(&format!(", closest {d:.3} m")),
        (None, None) => {}
    }
    match log.price_of_seeing() {
        Some(r) => line.push_str(&format!("; time to goal {r:.2}x the baseline's")),
        None if b.arrived_at.is_some() => line.push_str("; the image run did not arrive"),
        None => {}
    }
    line
}
