//! `argus plan`: a transfer motion from a start to a goal configuration that is free under the
//! multi-camera predicate, time-parametrized under the joint limits.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use super::out_file::OutFile;
use anyhow::{Context, Result, bail};
use argus_cell::ImageValidity;
use argus_planner::replan::TimedMotion;
use argus_planner::timing::{TimingOptions, Trajectory};
use argus_planner::{And, PlanSettings, PlanSetup, PlannerKind, PlannerStatus, Termination};
use serde_json::json;

use super::configs::parse_config;

/// Arguments of `argus plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The scenario file (default: the embedded default cell).
    pub scenario: Option<PathBuf>,
    /// Start configuration: `q1,q2,...`, `joint=value,...` or an SRDF state's name (default:
    /// the scenario's `[plan] start`).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Goal configuration, in the same forms (default: the scenario's `[plan] goal`).
    #[arg(long, allow_hyphen_values = true)]
    pub goal: Option<String>,
    /// `rrt-connect`, `prm` or `lazy-prm` (default: the scenario's, else rrt-connect).
    #[arg(long)]
    pub planner: Option<String>,
    /// Random seed (default: the scenario's, else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Planning time limit in seconds (default: the scenario's, else 1).
    #[arg(long, allow_hyphen_values = true)]
    pub time_limit: Option<f64>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Also write the result: JSON, or CSV of t,q,qd when the name ends in `.csv`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write pictures into DIR: per camera CAMERA.png (the path's silhouettes),
    /// montage.png, and trajectory.svg (joint positions and velocities over time).
    #[arg(long, value_name = "DIR")]
    pub viz: Option<PathBuf>,
    /// Round the path's corners within RAD (joint-space distance) where the validity
    /// certifies the curve, and pass them without stopping, when that arrives sooner (default:
    /// the scenario's `[run] blend_tolerance`, else 0: rest at every waypoint).
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    pub blend: Option<f64>,
    /// `closed-form` (default: bang-coast-bang on every piece, every safe stop within the
    /// stop budget, the motion `argus run` commands) or `optimal` (the time-optimal cone
    /// program along the whole, possibly blended, path: tens to hundreds of milliseconds, and
    /// no bound on how long a stop from it takes).
    #[arg(long, value_name = "KIND", default_value = "closed-form")]
    pub timing: String,
    /// No progress on stderr (it is shown only on a terminal anyway).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: PlanArgs) -> Result<ExitCode> {
    if let Some(b) = args.blend
        && !(b.is_finite() && b >= 0.0)
    {
        bail!("--blend {b:?}: must be a joint-space distance >= 0");
    }
    let optimal = match args.timing.as_str() {
        "closed-form" => false,
        "optimal" => true,
        other => bail!("--timing {other:?}: must be closed-form or optimal"),
    };
    let (path, _default_cell) = super::scenario_or_default(args.scenario.as_deref())?;
    // A path that cannot be written fails before any work.
    let mut out_file = args.out.as_deref().map(OutFile::create).transpose()?;
    let t_load = Instant::now();
    let loaded = argus_scenarios::load(&path)?;
    let load_ms = ms(t_load);
    let mut viz = args
        .viz
        .as_deref()
        .map(super::interrupt::staged)
        .transpose()?;
    super::warn_loaded(&loaded);
    let checker = &loaded.checker;
    let robot = checker.robot();
    let plan = loaded.scenario.plan.as_ref();
    let pick = |given: &Option<String>,
                from_plan: Option<&Vec<f64>>,
                what: &str|
     -> Result<Vec<f64>> {
        match (given, from_plan) {
            (Some(s), _) => parse_config(s, &format!("--{what}"), robot, loaded.srdf.as_ref()),
            (None, Some(q)) => Ok(q.clone()),
            (None, None) => bail!(
                "{}: no {what} configuration: add a [plan] section with start = [..] and goal = [..], or give --start and --goal",
                path.display()
            ),
        }
    };
    let start = pick(&args.start, plan.map(|p| &*p.start), "start")?;
    let goal = pick(&args.goal, plan.map(|p| &*p.goal), "goal")?;
    let names = robot.joint_names().join(", ");
    robot
        .validate_config(&start)
        .with_context(|| format!("--start (joints: {names})"))?;
    robot
        .validate_config(&goal)
        .with_context(|| format!("--goal (joints: {names})"))?;
    let defaults = PlanSettings::default();
    let kind = match (&args.planner, plan.and_then(|p| p.planner)) {
        (Some(s), _) => PlannerKind::parse(s)?,
        (None, Some(k)) => k.into(),
        (None, None) => defaults.planner,
    };
    let seed = args
        .seed
        .or(plan.and_then(|p| p.seed))
        .unwrap_or(defaults.seed);
    let time_limit = args
        .time_limit
        .or(plan.and_then(|p| p.time_limit))
        .unwrap_or(1.0);
    if !(time_limit.is_finite() && time_limit > 0.0) {
        bail!("--time-limit {time_limit:?}: must be a positive number of seconds");
    }
    let t_scene = Instant::now();
    let scene = loaded.scene()?;
    let scene_ms = ms(t_scene);
    let t0 = Instant::now();
    // The time limit covers everything from here: set-up, planning, shortcutting, and every
    // single motion check (one still undecided at the deadline is not certified). A finite
    // limit too large for a Duration is as good as none.
    let term = Termination::time(Duration::try_from_secs_f64(time_limit).unwrap_or(Duration::MAX));
    let known = loaded.known_geometry()?;
    let image = ImageValidity::new(checker, &scene);
    let image = match term.deadline_instant() {
        Some(d) => image.with_deadline(d),
        None => image,
    };
    let space = argus_cell::joint_space(robot)?;
    let blend_tolerance = args
        .blend
        .or(loaded.scenario.run.as_ref().and_then(|r| r.blend_tolerance))
        .unwrap_or(defaults.blend_tolerance);
    let settings = PlanSettings {
        planner: kind,
        seed,
        blend_tolerance,
        ..defaults
    };
    let setup = PlanSetup::new(space, And(image, &known), settings);
    let validity = setup.validity();
    // Start and goal first: a collision there is an answer with the camera and link at fault.
    for (q, status) in [
        (&start, PlannerStatus::StartInCollision),
        (&goal, PlannerStatus::GoalInCollision),
    ] {
        if let Some(c) = known.explain(q) {
            let elapsed = t0.elapsed().as_secs_f64();
            let out = json!({
                "status": status.as_str(), "path": [], "time_s": elapsed, "checks": 1,
                "reason": "known_geometry", "message": c.to_string(),
                "camera": null, "link": known_link(&c),
            });
            emit(&args, out, None, &robot.joint_names(), out_file.take())?;
            if let Some(v) = viz.take() {
                let ends = [start.clone(), goal.clone()];
                super::viz::write_plan(v, &loaded, &scene, &ends, None, status.as_str())?;
            }
            return Ok(ExitCode::from(2));
        }
        let r = checker.explain(&scene, q)?;
        if r.verdict.collision {
            let elapsed = t0.elapsed().as_secs_f64();
            let out = json!({
                "status": status.as_str(), "path": [], "time_s": elapsed, "checks": 1,
                "case": r.verdict.case_str(), "reason": r.verdict.reason.as_str(),
                "camera": r.cameras.first(), "link": r.links.first(),
                "cameras": r.cameras, "links": r.links,
            });
            emit(&args, out, None, &robot.joint_names(), out_file.take())?;
            if let Some(v) = viz.take() {
                let ends = [start.clone(), goal.clone()];
                super::viz::write_plan(v, &loaded, &scene, &ends, None, status.as_str())?;
            }
            return Ok(ExitCode::from(2));
        }
    }
    let checks = || {
        let (s, m) = (validity.state_checks(), validity.motion_checks());
        format!("{s} state and {m} motion checks")
    };
    let label = format!("planning ({})", kind.as_str());
    // Known geometry (collision models, always-colliding pairs), start and goal checks.
    let setup_ms = ms(t0);
    let t_plan = Instant::now();
    let solution = super::progress::spinner(args.quiet, &label, checks, || {
        setup.plan(&start, &goal, &term)
    })?;
    let plan_ms = ms(t_plan);
    let t_short = Instant::now();
    let path = if solution.is_found() {
        super::progress::spinner(args.quiet, "shortening the path", checks, || {
            setup.simplify(&solution.path, &term)
        })?
    } else {
        Vec::new()
    };
    let shortcut_ms = ms(t_short);
    let planning_s = t0.elapsed().as_secs_f64();
    let timing = |time_ms: f64| {
        json!({
            "load": load_ms, "scene": scene_ms, "setup": setup_ms, "plan": plan_ms,
            "shortcut": shortcut_ms, "time_parametrize": time_ms,
            "total": load_ms + scene_ms + ms(t0),
        })
    };
    let checks = validity.state_checks() + validity.motion_checks();
    if !solution.is_found() {
        let out = json!({
            "status": solution.status.as_str(), "path": [], "time_s": planning_s, "checks": checks,
            "timing_ms": timing(0.0),
        });
        emit(&args, out, None, &robot.joint_names(), out_file.take())?;
        if let Some(v) = viz {
            let ends = [start.clone(), goal.clone()];
            super::viz::write_plan(v, &loaded, &scene, &ends, None, solution.status.as_str())?;
        }
        return Ok(ExitCode::from(2));
    }
    // `[limits]`, else URDF velocities and twice those per second as accelerations.
    let limits = argus_scenarios::run::joint_limits(&loaded)?;
    let setup = setup.with_limits(limits.clone());
    let t_time = Instant::now();
    // The corners' curves are checked without the planning deadline, which may have passed.
    let untimed = And(ImageValidity::new(checker, &scene), &known);
    let (traj, blended) = if optimal {
        // The corners rounded, the whole path timed by the cone program.
        let path = argus_planner::blend_path(&path, blend_tolerance, &untimed)?;
        let traj = argus_planner::time_optimal_blended(&path, &limits, &TimingOptions::default())?;
        (traj, path.blends())
    } else {
        // The motion `argus run` commands: bang-coast-bang in closed form on every piece, at
        // rest at every waypoint unless corners are rounded (`--blend`).
        let motion: TimedMotion = setup
            .time_with(&path, &untimed)?
            .context("a set-up with limits times every path")?;
        let blended = motion
            .ahead(0.0)
            .iter()
            .filter(|a| matches!(a.stretch, argus_planner::replan::Stretch::Curve { .. }))
            .count();
        let rate = TimingOptions::default().rate_hz;
        (motion.sample(0.0, motion.t_end(), rate), blended)
    };
    let time_ms = ms(t_time);
    let out = json!({
        "status": "found",
        "planner": kind.as_str(),
        "seed": seed,
        "path": path,
        "trajectory": {
            "duration_s": traj.duration_s, "rate_hz": traj.rate_hz,
            "t": traj.t, "q": traj.q, "qd": traj.qd,
        },
        "blend_tolerance": blend_tolerance,
        "corners_blended": blended,
        "timing": args.timing,
        "time_s": planning_s,
        "checks": checks,
        "timing_ms": timing(time_ms),
    });
    emit(
        &args,
        out,
        Some(&traj),
        &robot.joint_names(),
        out_file.take(),
    )?;
    if let Some(v) = viz {
        super::viz::write_plan(v, &loaded, &scene, &path, Some(&traj), "found")?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Milliseconds since `t`.
fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The robot link named in a known-geometry collision.
fn known_link(c: &argus_cell::known_geometry::Collision) -> Option<String> {
    use argus_cell::known_geometry::CollisionKind;
    match &c.kind {
        CollisionKind::SelfCollision { a, .. } => Some(a.clone()),
        CollisionKind::Static { link, .. } => Some(link.clone()),
        _ => None,
    }
}

/// Prints (and writes) `out` with the robot's configuration joints named (`joints`; CSV
/// columns `q_<name>`, `qd_<name>`).
fn emit(
    args: &PlanArgs,
    mut out: serde_json::Value,
    traj: Option<&Trajectory>,
    joints: &[&str],
    out_file: Option<OutFile>,
) -> Result<()> {
    out["joints"] = json!(joints);
    let out = &out;
    if args.json {
        println!("{out}");
    } else {
        print_summary(out);
    }
    if let Some(file) = out_file {
        let text = match (file.path().extension().and_then(|e| e.to_str()), traj) {
            (Some("csv"), Some(t)) => t.to_csv_named(joints)?,
            (Some("csv"), None) => bail!(
                "{}: no trajectory to write (status {})",
                file.path().display(),
                out["status"]
            ),
            _ => serde_json::to_string_pretty(out)?,
        };
        file.commit(text.as_bytes())?;
    }
    Ok(())
}

fn print_summary(out: &serde_json::Value) {
    let status = out["status"].as_str().unwrap_or("?");
    println!("status: {status}");
    if let Some(p) = out["path"].as_array().filter(|p| !p.is_empty()) {
        println!("path: {} waypoints", p.len());
        for q in p {
            let v: Vec<String> = q
                .as_array()
                .into_iter()
                .flatten()
                .map(|x| format!("{:7.3}", x.as_f64().unwrap_or(f64::NAN)))
                .collect();
            println!("  [{}]", v.join(", "));
        }
    }
    if let Some(d) = out["trajectory"]["duration_s"].as_f64() {
        let n = out["trajectory"]["t"].as_array().map_or(0, |t| t.len());
        println!(
            "trajectory: {d:.3} s, {n} samples at {} Hz",
            out["trajectory"]["rate_hz"]
        );
        if let Some(b) = out["corners_blended"].as_u64().filter(|b| *b > 0) {
            println!("corners passed without stopping: {b}");
        }
    }
    if let Some(m) = out["message"].as_str() {
        println!("in collision: {m}");
    } else if out.get("camera").is_some() {
        println!(
            "in collision: camera {}, link {}",
            out["camera"], out["link"]
        );
    }
    println!(
        "planning time: {:.1} ms, {} checks",
        out["time_s"].as_f64().unwrap_or(0.0) * 1e3,
        out["checks"]
    );
    if let Some(t) = out["timing_ms"].as_object() {
        let f = |k: &str| t.get(k).and_then(|v| v.as_f64()).unwrap_or(0.0);
        println!(
            "stages: load {:.1} ms, scene {:.1} ms, setup {:.1} ms, plan {:.1} ms, shortcut {:.1} ms, time-parametrize {:.1} ms; total {:.1} ms",
            f("load"),
            f("scene"),
            f("setup"),
            f("plan"),
            f("shortcut"),
            f("time_parametrize"),
            f("total")
        );
    }
}
