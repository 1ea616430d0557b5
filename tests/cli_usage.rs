//! The command line as a whole: usage errors are bad input like any other (one `error:` line,
//! exit 1), `--help` and `--version` succeed, a closed pipe ends `argus` quietly, and time
//! limits too large for a duration mean "no limit" instead of a panic.

mod common;

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

use common::*;

fn one_error_line(o: &std::process::Output) -> String {
    assert_eq!(o.status.code(), Some(1), "{}\n{}", stdout(o), stderr(o));
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

#[test]
fn usage_errors_are_one_line_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let line = one_error_line(&argus(&["--bogus"], dir.path()));
    assert!(line.contains("'--bogus'"), "{line}");
    let line = one_error_line(&argus(&["plan", "--seed", "abc"], dir.path()));
    assert!(line.contains("'abc'") && line.contains("--seed"), "{line}");
    let line = one_error_line(&argus(&[], dir.path()));
    assert!(line.contains("command is required"), "{line}");
    let line = one_error_line(&argus(&["render"], dir.path()));
    assert!(line.contains("SCENARIO"), "{line}");
    for ok in [&["--help"][..], &["--version"], &["plan", "--help"]] {
        let o = argus(ok, dir.path());
        assert_eq!(o.status.code(), Some(0), "{ok:?}: {}", stderr(&o));
        assert!(!stdout(&o).is_empty());
    }
}

#[test]
fn a_huge_time_limit_means_no_limit() {
    let dir = tempfile::tempdir().unwrap();
    let o = argus(&["plan", "--time-limit", "1e20"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn a_run_of_too_many_frame_sets_is_refused_before_it_starts() {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let walk = lib.join("person_walks_in/scenario.toml");
    let dir = tempfile::tempdir().unwrap();
    let o = argus(
        &["run", walk.to_str().unwrap(), "--duration", "1e300", "-q"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("--duration 1e300") && e.contains("200000 frame sets"),
        "{e}"
    );
    // The same from the file: a frame rate no camera has.
    let cell = dir.path().join("cell");
    std::fs::create_dir_all(cell.join("walk")).unwrap();
    let text = std::fs::read_to_string(&walk)
        .unwrap()
        .replace(
            "\"../robots",
            &format!("\"{}", lib.join("robots").display()),
        )
        .replace("frame_rate = 30.0", "frame_rate = 1e12");
    assert!(text.contains("frame_rate = 1e12"));
    let file = cell.join("walk/scenario.toml");
    std::fs::write(&file, text).unwrap();
    let o = argus(&["run", file.to_str().unwrap(), "-q"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("run.duration, run.frame_rate") && e.contains("1e12 Hz"),
        "{e}"
    );
}

#[test]
fn a_closed_pipe_ends_argus_quietly() {
    let (dir, path) = write_scenario(FIGURE5);
    let configs = dir.path().join("many.txt");
    let lines: String = (0..20000)
        .map(|k| format!("{}, 0.0, 0.0\n", -1.0 + 2.0 * k as f64 / 20000.0))
        .collect();
    std::fs::write(&configs, lines).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_argus"))
        .args([
            "check",
            path.to_str().unwrap(),
            "--configs",
            configs.to_str().unwrap(),
        ])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 64];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // The read end is closed here (dropped); the next writes fail.
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
    assert_ne!(o.status.code(), Some(101), "{err}");
}

/// Without a scenario, `check`, `coverage`, `run` and `plan` work on the embedded default cell
/// from any folder (as an installed binary would), and leave nothing in the temporary folder.
#[test]
fn commands_without_a_scenario_use_the_embedded_cell_and_clean_up() {
    let cwd = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    for args in [
        &["check"][..],
        &["coverage", "--voxel", "0.2"],
        &["run", "--duration", "0.1"],
        &["plan"],
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(args)
            .current_dir(cwd.path())
            .env("TMPDIR", tmp.path())
            .output()
            .unwrap();
        // `run` exits 2 when the robot did not arrive within its 0.1 s.
        assert!(
            matches!(o.status.code(), Some(0 | 2)),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("default_cell") || args[0] != "coverage",
            "{args:?}"
        );
        let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    assert_eq!(std::fs::read_dir(cwd.path()).unwrap().count(), 0);
}
