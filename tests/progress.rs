//! Progress on stderr: a spinner with the planner's live check counts, and bars for runs,
//! reports, coverage and rendering, on a terminal only; nothing
//! when stderr is a pipe or with `--quiet`.

mod common;

use common::*;

/// Runs `argus ARGS` under a pseudo-terminal (util-linux `script`) and returns what the
/// terminal showed; `None` when `script` is not installed.
fn on_a_terminal(args: &str) -> Option<String> {
    let cmd = format!("{} {args}", env!("CARGO_BIN_EXE_argus"));
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("tty.log");
    let o = std::process::Command::new("script")
        .args(["-qec", &cmd, log.to_str().unwrap()])
        .current_dir(dir.path())
        .output()
        .ok()?;
    if !log.exists() {
        eprintln!("script did not run: {}", String::from_utf8_lossy(&o.stderr));
        return None;
    }
    Some(String::from_utf8_lossy(&std::fs::read(&log).unwrap()).into_owned())
}

#[test]
fn planning_shows_progress_only_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let o = argus(&["plan", "--seed", "3", "--time-limit", "60"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("motion checks"),
        "piped: {}",
        stderr(&o)
    );
    let Some(tty) = on_a_terminal("plan --seed 3 --time-limit 60") else {
        println!("skipped the terminal half: util-linux `script` is not installed");
        return;
    };
    // Each stage is drawn at least once, however fast (planning the default cell takes a few
    // milliseconds).
    assert!(
        tty.contains("planning (rrt-connect):")
            && tty.contains("shortening the path:")
            && tty.contains("motion checks"),
        "{tty}"
    );
    assert!(tty.contains("status: found"), "{tty}");
    let quiet = on_a_terminal("plan --seed 3 --time-limit 60 --quiet").unwrap();
    assert!(quiet.contains("status: found"), "{quiet}");
    assert!(!quiet.contains("motion checks"), "{quiet}");
}

/// `argus ARGS` on a terminal shows `label [...] done/total unit` and, with `--quiet`,
/// nothing of it; piped, nothing either. `dir` is the working directory of the piped run.
fn bar_only_on_a_terminal(args: &str, quiet_flag: &str, bar: &str) {
    let dir = tempfile::tempdir().unwrap();
    let piped: Vec<&str> = args.split(' ').collect();
    let o = argus(&piped, dir.path());
    assert!(!stderr(&o).contains(bar), "piped: {}", stderr(&o));
    let Some(tty) = on_a_terminal(args) else {
        println!("skipped the terminal half: util-linux `script` is not installed");
        return;
    };
    assert!(tty.contains(bar), "{args}: {tty}");
    let quiet = on_a_terminal(&format!("{args} {quiet_flag}")).unwrap();
    assert!(!quiet.contains(bar), "{args} {quiet_flag}: {quiet}");
}

fn library(name: &str) -> String {
    format!(
        "{}/scenarios/library/{name}/scenario.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn runs_reports_coverage_and_rendering_show_bars_only_on_a_terminal() {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("report");
    let scenario = library("camera_fails");
    bar_only_on_a_terminal(
        &format!(
            "run {scenario} --duration 0.3 --report {}",
            report.display()
        ),
        "--quiet",
        "/10 frame sets",
    );
    bar_only_on_a_terminal(
        &format!(
            "run {scenario} --duration 0.3 --report {}",
            report.display()
        ),
        "-q",
        "snapshots",
    );
    bar_only_on_a_terminal(&format!("coverage {scenario}"), "--quiet", "voxel tests");
    bar_only_on_a_terminal(
        &format!(
            "render {scenario} --out {}",
            tmp.path().join("frames").display()
        ),
        "-q",
        "/8 frames",
    );
}
