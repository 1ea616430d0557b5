//! Progress on stderr for long work: a spinner with a live status line, drawn only when stderr
//! is a terminal and `--quiet` is not given (pipes, files and CI see nothing).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// Whether progress is drawn at all.
pub fn enabled(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// Runs `work` on this thread while a spinner shows `label: status()` and the elapsed time,
/// refreshed ten times a second from a helper thread; the spinner is cleared afterwards.
pub fn spinner<T>(
    quiet: bool,
    label: &str,
    status: impl Fn() -> String + Sync,
    work: impl FnOnce() -> T,
) -> T {
    if !enabled(quiet) {
        return work();
    }
    let pb = ProgressBar::new_spinner();
    pb.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    let done = AtomicBool::new(false);
    let out = std::thread::scope(|s| {
        s.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                pb.set_message(format!("{label}: {}", status()));
                pb.tick();
                std::thread::sleep(Duration::from_millis(100));
            }
        });
        let out = work();
        done.store(true, Ordering::Relaxed);
        out
    });
    pb.finish_and_clear();
    out
}
