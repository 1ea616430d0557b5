//! `argus check`: verdicts for configurations against a scenario's current frames.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use argus_checker::hull::PixelSet;
use argus_checker::{Case, Verdict};
use argus_scenarios::schema::CheckCase;
use serde_json::json;

use super::configs::{parse_config, read_configs};

/// Arguments of `argus check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The scenario file (default: the embedded default cell).
    pub scenario: Option<PathBuf>,
    /// A configuration to check, `q1,q2,...` in the order of `[robot] joints` (repeatable).
    #[arg(long = "config", value_name = "Q", allow_hyphen_values = true)]
    pub configs: Vec<String>,
    /// A file with one configuration per line (comma-separated, `#` comments; a first line of
    /// joint names makes the columns those joints, in any order).
    #[arg(long = "configs", value_name = "FILE")]
    pub configs_file: Option<PathBuf>,
    /// One JSON object per configuration and line.
    #[arg(long)]
    pub json: bool,
    /// Also write pictures into DIR: per camera CAMERA.png (Figure 3 style) and montage.png.
    #[arg(long, value_name = "DIR")]
    pub viz: Option<PathBuf>,
}

struct Entry {
    q: Vec<f64>,
    expected: Option<(bool, Option<CheckCase>)>,
}

fn case_of(c: CheckCase) -> Case {
    match c {
        CheckCase::A => Case::A,
        CheckCase::B => Case::B,
        CheckCase::C => Case::C,
        CheckCase::D => Case::D,
    }
}

/// Runs the command.
pub fn run(args: CheckArgs) -> Result<ExitCode> {
    let (path, _default_cell) = super::scenario_or_default(args.scenario.as_deref())?;
    let loaded = argus_scenarios::load(&path)?;
    let viz = args
        .viz
        .as_deref()
        .map(super::interrupt::staged)
        .transpose()?;
    super::warn_loaded(&loaded);
    let mut entries: Vec<Entry> = Vec::new();
    for c in &args.configs {
        entries.push(Entry {
            q: parse_config(c, "--config", loaded.checker.robot(), loaded.srdf.as_ref())?,
            expected: None,
        });
    }
    if let Some(f) = &args.configs_file {
        entries.extend(
            read_configs(f, Some(loaded.checker.robot()))?
                .into_iter()
                .map(|q| Entry { q, expected: None }),
        );
    }
    if args.configs.is_empty() && args.configs_file.is_none() {
        entries.extend(loaded.scenario.check.iter().map(|c| Entry {
            q: c.q.to_vec(),
            expected: Some((c.collision, c.case)),
        }));
        if entries.is_empty() {
            anyhow::bail!(
                "{}: nothing to check: give --config q1,q2,... or --configs FILE, or add [[check]] entries",
                path.display()
            );
        }
    }
    let checker = &loaded.checker;
    let names = checker.robot().joint_names().join(", ");
    for e in &entries {
        checker
            .robot()
            .validate_config(&e.q)
            .with_context(|| format!("configuration [{}] (joints: {names})", fmt_q(&e.q)))?;
    }
    let scene = loaded.scene()?;
    for w in checker.calibration_check(&scene) {
        eprintln!("warning: {w}");
    }
    let mut scratch = checker.scratch();
    let mut disagree = 0;
    let mut checked = Vec::new();
    let width = entries
        .iter()
        .map(|e| fmt_q(&e.q).len() + 2)
        .max()
        .unwrap_or(0)
        .max("configuration".len());
    if !args.json {
        print_header(checker, width);
    }
    for e in &entries {
        let v = checker.check(&scene, &e.q, &mut scratch)?;
        // Cases belong to the paper's predicate; under the θ-hull only the verdict is checked.
        let ok = e.expected.is_none_or(|(col, case)| {
            col == v.collision
                && (v.case.is_none() || case.is_none_or(|c| Some(case_of(c)) == v.case))
        });
        disagree += usize::from(!ok);
        let sets = match (&v.hull, &scene.hull()) {
            (Some(w), Some(h)) => {
                let (lo, hi) = h.grid().leaf_box(w.voxel);
                checker.footprint_sets(&scene, &lo, &hi)
            }
            _ => Vec::new(),
        };
        if args.json {
            println!("{}", json_line(checker, e, &v, &sets, ok));
        } else {
            print_row(e, &v, &sets, ok, width);
        }
        checked.push((e.q.clone(), v));
    }
    if let Some(out) = viz {
        super::viz::write_check(out, &loaded, &scene, &checked)?;
    }
    if disagree > 0 {
        eprintln!(
            "{disagree} of {} [[check]] expectations disagree",
            entries.len()
        );
        return Ok(ExitCode::from(2));
    }
    Ok(ExitCode::SUCCESS)
}

fn fmt_q(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v:.4}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn json_line(
    checker: &argus_checker::Checker,
    e: &Entry,
    v: &Verdict,
    sets: &[PixelSet],
    ok: bool,
) -> serde_json::Value {
    let cameras: Vec<_> = checker
        .cameras()
        .iter()
        .zip(&v.cameras)
        .map(|(c, h)| json!({"name": c.name(), "obstacle": h.obstacle, "pseudo": h.pseudo}))
        .collect();
    let mut out = json!({
        "q": e.q,
        "collision": v.collision,
        "case": v.case_str(),
        "reason": v.reason.as_str(),
        "cameras": cameras,
    });
    if let Some(w) = &v.hull {
        let per_camera: Vec<_> = checker
            .cameras()
            .iter()
            .zip(sets)
            .map(|(c, s)| json!({"name": c.name(), "set": s.as_str()}))
            .collect();
        out["hull"] = json!({
            "link": checker.robot().links()[w.link].name,
            "witness": [w.point.x, w.point.y, w.point.z],
            "cameras": per_camera,
        });
    }
    if let Some((col, case)) = e.expected {
        out["expected"] = json!({"collision": col, "case": case.map(|c| case_of(c).as_str())});
        out["ok"] = json!(ok);
    }
    out
}

/// The columns are as wide as their longest entry: `collision`, `outside`,
/// `outside_workspace` (17).
fn print_header(checker: &argus_checker::Checker, width: usize) {
    let cams: Vec<String> = checker
        .cameras()
        .iter()
        .map(|c| format!("{:>6}", c.name()))
        .collect();
    println!(
        "{:<width$} {:<9} {:<7} {:<17} {}",
        "configuration",
        "verdict",
        "case",
        "reason",
        cams.join(" ")
    );
}

/// One row: the verdict, the case, and per camera what the robot image meets (paper: `O`
/// obstacle, `P` pseudo-obstacle) or where the hull witness point lies (hull: `O`, `R`, `U`).
fn print_row(e: &Entry, v: &Verdict, sets: &[PixelSet], ok: bool, width: usize) {
    let mut cams: Vec<String> = v
        .cameras
        .iter()
        .map(|h| {
            let s = format!(
                "{}{}",
                if h.obstacle { "O" } else { "." },
                if h.pseudo { "P" } else { "." }
            );
            format!("{s:>6}")
        })
        .collect();
    cams.extend(sets.iter().map(|s| format!("{:>6}", s.as_str())));
    let verdict = if v.collision { "collision" } else { "free" };
    let mark = match e.expected {
        None => String::new(),
        Some(_) if ok => "  (as expected)".into(),
        Some((col, case)) => format!(
            "  EXPECTED {}{}",
            if col { "collision" } else { "free" },
            case.map(|c| format!(" case {}", case_of(c)))
                .unwrap_or_default()
        ),
    };
    println!(
        "{:<width$} {:<9} {:<7} {:<17} {}{}",
        format!("[{}]", fmt_q(&e.q)),
        verdict,
        v.case_str(),
        v.reason.as_str(),
        cams.join(" "),
        mark
    );
}
