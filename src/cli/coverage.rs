//! `argus coverage`: how many cameras see each voxel centre of the workspace box, where the
//! predicate's guarantee holds (at least C − θ cameras see it), what each camera sees, and
//! the smallest object the cell is sure to detect; top and side views with `--viz`.
//!
//! It needs only the cameras, the workspace box and the static geometry: no robot and no
//! frames, so it also works for a camera that sees nothing (which `argus check` refuses).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use argus_checker::Coverage;
use argus_checker::geometry::WorkspaceBox;
use argus_scenarios::load::{checker_config, load_camera, placed};
use argus_viz::coverage_view::{View, coverage_view};
use serde_json::json;

/// Arguments of `argus coverage`.
#[derive(clap::Args, Debug)]
pub struct CoverageArgs {
    /// The scenario file (default: the embedded default cell).
    pub scenario: Option<PathBuf>,
    /// Voxel edge length, metres (each axis of the box is tiled by ⌈extent / voxel⌉ cells).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub voxel: f64,
    /// Also write coverage_top.png and coverage_side.png into DIR.
    #[arg(long, value_name = "DIR")]
    pub viz: Option<PathBuf>,
    /// One JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bar (it is drawn on stderr only when that is a terminal).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: CoverageArgs) -> Result<ExitCode> {
    let (path, _default_cell) = super::scenario_or_default(args.scenario.as_deref())?;
    let path = &path;
    let (scenario, dir) = argus_scenarios::load_scenario_file(path)?;
    if !(args.voxel.is_finite() && args.voxel > 0.0) {
        bail!(
            "--voxel {}: must be a positive number of metres",
            args.voxel
        );
    }
    let viz = args
        .viz
        .as_deref()
        .map(super::interrupt::staged)
        .transpose()?;
    let cameras = scenario
        .camera
        .iter()
        .enumerate()
        .map(|(k, c)| load_camera(&scenario, k, c, path, &dir))
        .collect::<Result<Vec<_>, _>>()?;
    if cameras.is_empty() {
        bail!(
            "{}: no [[camera]] to cover the workspace with",
            path.display()
        );
    }
    let w = &scenario.workspace;
    let ws = WorkspaceBox::new(w.min.into(), w.max.into(), w.tolerance)
        .with_context(|| format!("{}: workspace", path.display()))?;
    argus_scenarios::load::check_cameras_outside_statics(&scenario, &cameras, path)?;
    let statics: Vec<_> = scenario.static_objects.iter().map(placed).collect();
    let count = Coverage::voxel_count(&ws, args.voxel);
    if count > Coverage::MAX_VOXELS as f64 {
        bail!(
            "--voxel {:e}: {count:.3e} voxels over the workspace box, at most {}; choose a larger voxel",
            args.voxel,
            Coverage::MAX_VOXELS
        );
    }
    let config = checker_config(&scenario);
    let cov = {
        let bar = super::progress::bar(args.quiet, "coverage", "voxel tests");
        Coverage::compute_with_progress(
            &cameras,
            &ws,
            config.theta,
            args.voxel,
            &statics,
            &mut |d, n| bar.update(d, n),
        )
        .with_context(|| format!("{}: coverage", path.display()))?
    };
    let smallest = cov.smallest_object(config.opening_px, config.min_blob_px);
    if args.json {
        println!("{}", to_json(&scenario.name, &cov, smallest.as_ref()));
    } else {
        print_summary(&scenario.name, &cov, smallest.as_ref());
    }
    if let Some(mut out) = viz {
        out.write_png("coverage_top.png", &coverage_view(&cov, View::Top).0)?;
        out.write_png("coverage_side.png", &coverage_view(&cov, View::Side).0)?;
        out.commit()?;
    }
    Ok(ExitCode::SUCCESS)
}

fn xyz(p: &nalgebra::Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn to_json(
    name: &str,
    cov: &Coverage,
    smallest: Option<&argus_checker::coverage::SmallestObject>,
) -> serde_json::Value {
    let solid = (0..cov.len()).filter(|&i| cov.is_solid(i)).count();
    json!({
        "scenario": name,
        "voxel": [cov.cell.x, cov.cell.y, cov.cell.z],
        "dims": cov.dims,
        "theta": cov.theta,
        "needed": cov.needed(),
        "solid_voxels": solid,
        "cameras": cov.cameras.iter().map(|c| json!({
            "name": c.name, "fraction": c.fraction, "far_depth_m": c.far_depth,
            "far_metres_per_pixel": c.far_metres_per_pixel,
        })).collect::<Vec<_>>(),
        "histogram": cov.histogram(),
        "guaranteed_fraction": cov.guaranteed_fraction(),
        "all_cameras_fraction": cov.full_fraction(),
        "failing_voxels": cov.failing(),
        "failing_bounds": cov.failing_bounds().map(|(a, b)| json!({"min": xyz(&a), "max": xyz(&b)})),
        "smallest_object": smallest.map(|s| json!({
            "camera": s.camera, "size_m": s.size, "pixels": s.pixels,
            "far_depth_m": s.far_depth, "metres_per_pixel": s.metres_per_pixel,
        })),
    })
}

fn print_summary(
    name: &str,
    cov: &Coverage,
    smallest: Option<&argus_checker::coverage::SmallestObject>,
) {
    let c = cov.cameras.len();
    println!(
        "{name}: {} x {} x {} voxels of {:.3} x {:.3} x {:.3} m; C = {c}, theta = {}: the guarantee needs {} cameras",
        cov.dims[0],
        cov.dims[1],
        cov.dims[2],
        cov.cell.x,
        cov.cell.y,
        cov.cell.z,
        cov.theta,
        cov.needed()
    );
    let solid = (0..cov.len()).filter(|&i| cov.is_solid(i)).count();
    if solid > 0 {
        println!("{solid} voxels inside static geometry left out");
    }
    println!("camera      sees   far side   one pixel there");
    for cam in &cov.cameras {
        println!(
            "{:<8} {:>6.1} %   {:>6.2} m   {:>6.1} mm",
            cam.name,
            cam.fraction * 100.0,
            cam.far_depth,
            cam.far_metres_per_pixel * 1e3
        );
    }
    let open: usize = cov.histogram().iter().sum();
    let hist: Vec<String> = cov
        .histogram()
        .iter()
        .enumerate()
        .map(|(k, n)| format!("{k}: {:.1} %", *n as f64 * 100.0 / open.max(1) as f64))
        .collect();
    println!("voxels by cameras seeing them: {}", hist.join(", "));
    if open == 0 {
        println!("no voxel is outside static geometry: nothing in the workspace can be watched");
        return;
    }
    println!(
        "guarantee holds in {:.1} % of the workspace ({:.1} % seen by all {c} cameras, the whole theta left for the robot)",
        cov.guaranteed_fraction() * 100.0,
        cov.full_fraction() * 100.0
    );
    match cov.failing_bounds() {
        None => println!("guarantee fails nowhere"),
        Some((a, b)) => println!(
            "guarantee fails in {} voxels, within x {:.2}..{:.2}, y {:.2}..{:.2}, z {:.2}..{:.2} m",
            cov.failing(),
            a.x,
            b.x,
            a.y,
            b.y,
            a.z,
            b.z
        ),
    }
    if let Some(s) = smallest {
        println!(
            "smallest object sure to be seen: {:.1} mm ({} px of {:.1} mm at {:.2} m, the far side of the weakest camera {})",
            s.size * 1e3,
            s.pixels,
            s.metres_per_pixel * 1e3,
            s.far_depth,
            s.camera
        );
    }
}
