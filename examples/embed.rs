//! A minimal embedding of argus: load a scenario, feed frame sets from PNG files in a loop,
//! and ask for a plan after each one.
//!
//! ```sh
//! cargo run --release --example embed                      # the default cell, frames it renders
//! cargo run --release --example embed -- CELL.toml FRAMES  # FRAMES/NNN/CAMERA.png per frame set
//! ```
//!
//! A frame set is a folder with one `CAMERA.png` per camera (the camera names of the
//! scenario), all taken at the scenario's `robot.current` joint state; frame sets are read in
//! the order of their folder names. Without a FRAMES folder the example writes three frame
//! sets of the scenario's own (rendered or file) current frames into a temporary folder and
//! reads those, so it runs anywhere.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use argus_cell::ImageValidity;
use argus_planner::{PlanSettings, PlanSetup, Termination};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // The embedded default cell is written to a temporary folder, removed when dropped.
    let default_cell = match args.first() {
        Some(_) => None,
        None => Some(argus_scenarios::embedded::DefaultCell::write()?),
    };
    let scenario = match (&default_cell, args.first()) {
        (Some(cell), _) => cell.path().to_path_buf(),
        (None, p) => PathBuf::from(p.context("no scenario")?),
    };
    // Robot, cameras, workspace, parameters and reference frames, all from one file.
    let loaded = argus_scenarios::load(&scenario)?;
    let checker = &loaded.checker;
    let known = loaded.known_geometry()?; // joint limits, self-collision, static objects
    let plan = loaded
        .scenario
        .plan
        .clone()
        .context("the scenario has no [plan] start and goal")?;
    // Demo frames go to a temporary folder removed at the end.
    let demo = tempfile::tempdir()?;
    let frames_dir = match args.get(1) {
        Some(d) => PathBuf::from(d),
        None => write_demo_frames(&loaded, demo.path())?,
    };
    let mut sets: Vec<PathBuf> = std::fs::read_dir(&frames_dir)
        .with_context(|| format!("cannot read {}", frames_dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    sets.sort();
    if sets.is_empty() {
        bail!("{}: no frame-set folders", frames_dir.display());
    }
    let space = argus_cell::joint_space(checker.robot())?;
    for (n, set) in sets.iter().enumerate() {
        // One frame per camera, in camera order.
        let frames = checker
            .cameras()
            .iter()
            .map(|c| read_png(&set.join(format!("{}.png", c.name()))))
            .collect::<Result<Vec<_>>>()?;
        let scene = checker.scene(&frames, &loaded.scenario.robot.current)?;
        // The image predicate first, then the known geometry (the order `argus plan` uses).
        let validity = argus_planner::And(ImageValidity::new(checker, &scene), &known);
        let settings = PlanSettings {
            seed: n as u64 + 1,
            ..PlanSettings::default()
        };
        let setup = PlanSetup::new(space.clone(), validity, settings);
        let report = setup.solve(&plan.start, &plan.goal, &Termination::iterations(20_000))?;
        println!(
            "frame set {}: {} ({} waypoints, {} checks)",
            set.display(),
            report.status.as_str(),
            report.path.len(),
            report.state_checks + report.motion_checks
        );
    }
    Ok(())
}

fn read_png(path: &Path) -> Result<image::RgbImage> {
    Ok(image::open(path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .to_rgb8())
}

/// Three frame sets of the scenario's current frames in `root`.
fn write_demo_frames(loaded: &argus_scenarios::LoadedScenario, root: &Path) -> Result<PathBuf> {
    for n in 0..3 {
        let set = root.join(format!("{n:03}"));
        std::fs::create_dir_all(&set)?;
        for (cam, frame) in loaded.checker.cameras().iter().zip(&loaded.current_frames) {
            frame.save(set.join(format!("{}.png", cam.name())))?;
        }
    }
    Ok(root.to_path_buf())
}
