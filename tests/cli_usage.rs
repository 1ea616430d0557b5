//! The command line as a whole: usage errors are bad input like any other (one `error:` line,
//! exit 1), `--help` and `--version` succeed, a closed pipe ends `argus` quietly, and time
//! limits too large for a duration mean "no limit" instead of a panic.

mod common;

use std::io::Read;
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
    let line = one_error_line(&argus(&["check"], dir.path()));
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
