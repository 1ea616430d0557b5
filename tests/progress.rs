//! Progress on stderr: a spinner with the planner's live check counts on a terminal, nothing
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
    assert!(!stderr(&o).contains("planning ("), "piped: {}", stderr(&o));
    let Some(tty) = on_a_terminal("plan --seed 3 --time-limit 60") else {
        println!("skipped the terminal half: util-linux `script` is not installed");
        return;
    };
    assert!(
        tty.contains("planning (rrt-connect):") && tty.contains("motion checks"),
        "{tty}"
    );
    assert!(tty.contains("status: found"), "{tty}");
    let quiet = on_a_terminal("plan --seed 3 --time-limit 60 --quiet").unwrap();
    assert!(quiet.contains("status: found"), "{quiet}");
    assert!(!quiet.contains("planning ("), "{quiet}");
}
