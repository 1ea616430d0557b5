//! The subcommands.

pub mod check;
pub mod configs;
pub mod coverage;
pub mod plan;
pub mod progress;
pub mod reference;
pub mod render;
pub mod report;
pub mod run;
pub mod scenarios;
pub mod viz;

/// Writes `text` to `file` under a temporary name, then renames it into place, so a failure
/// never leaves a half-written file pretending to be complete.
pub fn write_atomically(file: &std::path::Path, text: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    let tmp = file.with_extension("partial");
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", file.display()))?;
    std::fs::rename(&tmp, file).with_context(|| format!("cannot write {}", file.display()))
}

/// The load's warnings, one line each (cameras that see only part of the box, links whose
/// other kind of geometry reaches outside the selected one), and one line per scenario field
/// whose joint names include some that are no joint of the robot (they were ignored).
pub fn warn_loaded(loaded: &argus_scenarios::LoadedScenario) {
    for w in &loaded.warnings {
        eprintln!("warning: {}: {w}", loaded.path.display());
    }
    for (field, names) in &loaded.ignored_joints {
        eprintln!(
            "warning: {}: {field}: not joints of the robot, ignored: {}",
            loaded.path.display(),
            names.join(", ")
        );
    }
}
