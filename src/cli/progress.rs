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
    // Drawn once before the work starts, so that a stage faster than a thread's start still
    // shows on a terminal.
    pb.set_message(format!("{label}: {}", status()));
    pb.tick();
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

/// A bar `label [====] done/total unit` on stderr when progress is [`enabled`], else `None`.
/// Feed it with [`Bar::update`]; it is cleared when dropped.
pub fn bar(quiet: bool, label: &str, unit: &str) -> Bar {
    Bar(enabled(quiet).then(|| {
        // Nothing is drawn before the first update (which brings the length).
        ProgressBar::new(0)
            .with_style(
                ProgressStyle::with_template(&format!(
                    "{{msg}} [{{bar:40}}] {{pos}}/{{len}} {unit}"
                ))
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            )
            .with_message(label.to_string())
    }))
}

/// A progress bar that may be switched off (see [`bar`]).
pub struct Bar(Option<ProgressBar>);

impl Bar {
    /// Shows `done` of `total`.
    pub fn update(&self, done: usize, total: usize) {
        if let Some(pb) = &self.0 {
            pb.set_length(total as u64);
            pb.set_position(done as u64);
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        if let Some(pb) = &self.0 {
            pb.finish_and_clear();
        }
    }
}
