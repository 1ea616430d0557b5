//! `argus scenarios`: the regression suite over a folder of scenarios (one subfolder with a
//! `scenario.toml` each), in parallel across scenarios, with a progress bar on stderr when it
//! is a terminal.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use argus_scenarios::ScenarioReport;
use rayon::prelude::*;

/// Arguments of `argus scenarios`.
#[derive(clap::Args, Debug)]
pub struct ScenariosArgs {
    /// The library folder (default: `scenarios/library` here, else the one shipped with argus).
    pub dir: Option<PathBuf>,
    /// One JSON object per scenario and line.
    #[arg(long)]
    pub json: bool,
    /// Run only scenarios whose folder name contains NAME.
    #[arg(long, value_name = "NAME")]
    pub filter: Option<String>,
    /// Sampled configurations per scenario.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Seed of the samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// No progress bar (it is shown only when stderr is a terminal anyway).
    #[arg(long, short)]
    pub quiet: bool,
}

/// A bar counting finished scenarios on stderr; hidden with `--quiet` or when stderr is not a
/// terminal (pipes, files, tests).
fn progress(args: &ScenariosArgs, total: usize) -> indicatif::ProgressBar {
    if args.quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    let style =
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} scenarios  {elapsed}  {msg}");
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar
}

/// The default library folder: `scenarios/library` here, else the source tree's this binary
/// was built from; when neither exists (a binary installed from a package), an error saying
/// to give the folder.
fn default_dir() -> Result<PathBuf> {
    library_in(
        Path::new("scenarios/library"),
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library"),
    )
}

fn library_in(here: &Path, built_from: &Path) -> Result<PathBuf> {
    for dir in [here, built_from] {
        if dir.is_dir() {
            return Ok(dir.to_path_buf());
        }
    }
    anyhow::bail!(
        "no scenario library in {} or {}: give the library folder (scenarios/library of the argus source repository) as DIR",
        here.display(),
        built_from.display()
    )
}

/// Subfolders of `dir` holding a `scenario.toml` (not `robots/`), sorted by name.
fn scenario_files(dir: &Path, filter: Option<&str>) -> Result<Vec<(String, PathBuf)>> {
    let mut out = Vec::new();
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
    for e in entries {
        let e = e.with_context(|| format!("cannot read {}", dir.display()))?;
        let name = e.file_name().to_string_lossy().into_owned();
        let file = e.path().join("scenario.toml");
        if name == "robots" || !file.is_file() {
            continue;
        }
        if filter.is_some_and(|f| !name.contains(f)) {
            continue;
        }
        out.push((name, file));
    }
    out.sort();
    Ok(out)
}

/// Runs the command: exit 1 on any false negative or failed expectation, else 0.
pub fn run(args: ScenariosArgs) -> Result<ExitCode> {
    let dir = match &args.dir {
        Some(d) => d.clone(),
        None => default_dir()?,
    };
    let files = scenario_files(&dir, args.filter.as_deref())?;
    if files.is_empty() {
        match args.filter.as_deref() {
            Some(f) => {
                let all = scenario_files(&dir, None)?.len();
                anyhow::bail!(
                    "{}: no scenario folder's name contains {f:?} ({all} scenario folders there)",
                    dir.display()
                )
            }
            None => anyhow::bail!("{}: no scenario folders found", dir.display()),
        }
    }
    let bar = progress(&args, files.len());
    let reports: Vec<ScenarioReport> = files
        .par_iter()
        .map(|(name, file)| {
            let loaded = argus_scenarios::load(file)?;
            let r = argus_scenarios::run_scenario(&loaded, args.samples, args.seed)?;
            bar.set_message(name.clone());
            bar.inc(1);
            Ok(r)
        })
        .collect::<Result<Vec<_>>>()?;
    bar.finish_and_clear();
    if args.json {
        for r in &reports {
            println!("{}", serde_json::to_string(r)?);
        }
    } else {
        print_table(&reports);
    }
    let failed = reports.iter().filter(|r| !r.passed()).count();
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_table(reports: &[ScenarioReport]) {
    let w = reports
        .iter()
        .map(|r| r.name.len())
        .max()
        .unwrap_or(8)
        .max(8);
    println!(
        "{:<w$}  {:>6}  {:>9}  {:>6}  {:>6}  {:>6}  {:>7}  {:>7}  {:>8}  {:>8}  {:<26}  result",
        "scenario",
        "method",
        "checks ok",
        "failed",
        "sample",
        "coll",
        "FN h/p",
        "FP hull",
        "FP paper",
        "excluded",
        "plan"
    );
    for r in reports {
        // The scenario's own method and the other one, as (hull, paper).
        let own = (r.false_negatives, r.false_positive_rate);
        let alt = (r.other.false_negatives, r.other.false_positive_rate);
        let (hull, paper) = if r.method == "hull" {
            (own, alt)
        } else {
            (alt, own)
        };
        println!(
            "{:<w$}  {:>6}  {:>9}  {:>6}  {:>6}  {:>6}  {:>7}  {:>6.1}%  {:>7.1}%  {:>8}  {:<26}  {}",
            r.name,
            r.method,
            r.checks_ok(),
            r.checks_failed(),
            r.samples,
            r.true_collisions,
            format!("{}/{}", hull.0, paper.0),
            100.0 * hull.1,
            100.0 * paper.1,
            r.excluded_obstacles.len(),
            plan_cell(r),
            if r.passed() { "ok" } else { "FAIL" }
        );
    }
    let passed = reports.iter().filter(|r| r.passed()).count();
    let hits: usize = reports
        .iter()
        .filter_map(|r| r.plan.as_ref())
        .map(|p| p.collisions)
        .sum();
    let fns: usize = reports
        .iter()
        .map(|r| r.false_negatives + r.other.false_negatives)
        .sum();
    let failed: usize = reports.iter().map(|r| r.checks_failed()).sum();
    println!(
        "{passed} of {} scenarios passed; {fns} false negatives, {failed} failed expectations, {hits} path collisions",
        reports.len()
    );
}

/// The plan column: status, and for a found path its collisions against the truth.
fn plan_cell(r: &ScenarioReport) -> String {
    match &r.plan {
        None => "-".into(),
        Some(p) if p.status == "found" => {
            format!("found, {} hits in {} q", p.collisions, p.validated_samples)
        }
        Some(p) => format!("{} (want {})", p.status, p.expected),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_library_is_found_here_then_where_built_else_named_in_the_error() {
        let dir = tempfile::tempdir().unwrap();
        let (here, built) = (dir.path().join("here"), dir.path().join("built"));
        let e = library_in(&here, &built).unwrap_err().to_string();
        assert!(
            e.contains("no scenario library") && e.contains("as DIR"),
            "{e}"
        );
        std::fs::create_dir(&built).unwrap();
        assert_eq!(library_in(&here, &built).unwrap(), built);
        std::fs::create_dir(&here).unwrap();
        assert_eq!(library_in(&here, &built).unwrap(), here);
    }
}
