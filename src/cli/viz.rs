//! `--viz DIR` for `argus check` and `argus plan`: the pictures of argus-viz written into an
//! output folder that appears whole or not at all.

use anyhow::Result;
use argus_checker::{Checker, Scene, Verdict};
use argus_scenarios::LoadedScenario;
use argus_viz::draw::{FREE, INK};
use argus_viz::legend::{Queried, legend};
use argus_viz::montage::{Line, line, montage};
use argus_viz::{StagedDir, overlay};

/// A camera name as a file name: letters, digits, `-` and `_` kept, anything else `_`.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn fmt_q(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v:.2}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn cameras_where(
    checker: &Checker,
    v: &Verdict,
    f: impl Fn(&argus_checker::CameraHit) -> bool,
) -> String {
    let names: Vec<&str> = checker
        .cameras()
        .iter()
        .zip(&v.cameras)
        .filter(|(_, h)| f(h))
        .map(|(c, _)| c.name())
        .collect();
    if names.is_empty() {
        "-".into()
    } else {
        names.join(" ")
    }
}

/// The header line of one checked configuration: verdict, Table 1 case, cameras.
pub fn verdict_line(checker: &Checker, k: usize, q: &[f64], v: &Verdict) -> Line {
    let mut text = format!(
        "#{} [{}]  {}  case {}",
        k + 1,
        fmt_q(q),
        if v.collision { "collision" } else { "free" },
        v.case_str(),
    );
    if v.reason == argus_checker::Reason::OutsideWorkspace {
        text.push_str("  outside the workspace");
    }
    match &v.hull {
        Some(w) => text.push_str(&format!(
            "  link {} meets the hull at ({:.2}, {:.2}, {:.2}) m",
            checker.robot().links()[w.link].name,
            w.point.x,
            w.point.y,
            w.point.z
        )),
        None if v.case.is_some() => text.push_str(&format!(
            "  O: {}  P: {}",
            cameras_where(checker, v, |h| h.obstacle),
            cameras_where(checker, v, |h| h.pseudo)
        )),
        None => {}
    }
    line(text, overlay::verdict_color(v))
}

fn title(loaded: &LoadedScenario, what: &str) -> Line {
    let c = loaded.checker.cameras().len();
    let theta = loaded.checker.config().theta;
    let rule = match loaded.checker.config().method {
        argus_checker::Method::Hull => format!(
            "theta-hull: O in {}, O/R/unseen in all, per point",
            c - theta
        ),
        argus_checker::Method::Paper => {
            format!("collision needs O in {} and O/P in all", c - theta)
        }
    };
    line(
        format!(
            "argus {what}: {}   C = {c}, theta = {theta}, {rule}",
            loaded.scenario.name
        ),
        INK,
    )
}

/// Writes `CAMERA.png` per camera and `montage.png` for `argus check`.
pub fn write_check(
    mut out: StagedDir,
    loaded: &LoadedScenario,
    scene: &Scene,
    checked: &[(Vec<f64>, Verdict)],
) -> Result<()> {
    let checker = &loaded.checker;
    let mut tiles = Vec::new();
    for (k, cam) in checker.cameras().iter().enumerate() {
        let img = overlay::check_overlay(checker, scene, k, &loaded.current_frames[k], checked)?;
        out.write_png(&format!("{}.png", file_stem(cam.name())), &img)?;
        tiles.push((cam.name().to_string(), img));
    }
    let mut header = vec![title(loaded, "check")];
    header.extend(legend(scene, None, Queried::Verdicts));
    header.extend(
        checked
            .iter()
            .enumerate()
            .map(|(k, (q, v))| verdict_line(checker, k, q, v)),
    );
    out.write_png("montage.png", &montage(&header, &tiles))?;
    out.commit()?;
    Ok(())
}

/// Writes `CAMERA.png` per camera, `montage.png`, and with a trajectory `trajectory.svg`, for
/// `argus plan`. `status` goes into the header.
pub fn write_plan(
    mut out: StagedDir,
    loaded: &LoadedScenario,
    scene: &Scene,
    path: &[Vec<f64>],
    traj: Option<&argus_planner::Trajectory>,
    status: &str,
) -> Result<()> {
    let checker = &loaded.checker;
    let samples = overlay::samples_along(path, overlay::PATH_SAMPLES);
    let mut tiles = Vec::new();
    for (k, cam) in checker.cameras().iter().enumerate() {
        let img = overlay::path_overlay(checker, scene, k, &loaded.current_frames[k], &samples)?;
        out.write_png(&format!("{}.png", file_stem(cam.name())), &img)?;
        tiles.push((cam.name().to_string(), img));
    }
    let mut header = vec![title(loaded, "plan")];
    header.extend(legend(scene, None, Queried::Path));
    let mut info = format!("status {}  {} waypoints", status, path.len());
    if let Some(t) = traj {
        info.push_str(&format!("  duration {:.2} s", t.duration_s));
    }
    header.push(line(info, INK));
    if let (Some(a), Some(b)) = (path.first(), path.last()) {
        header.push(line(format!("start [{}]", fmt_q(a)), FREE));
        header.push(line(
            format!("goal  [{}]", fmt_q(b)),
            overlay::path_color(1, 2),
        ));
    }
    out.write_png("montage.png", &montage(&header, &tiles))?;
    if let Some(t) = traj {
        let names = checker.robot().joint_names();
        out.write_text(
            "trajectory.svg",
            &argus_viz::plot::trajectory_svg(t, &names)?,
        )?;
    }
    out.commit()?;
    Ok(())
}
