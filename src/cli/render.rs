//! `argus render`: a scenario's reference and current frames as PNG files.
//!
//! Frames are written into a temporary folder beside the output folder and moved into place
//! only when all of them are written, so a failed run leaves nothing half-written behind; an
//! output folder that cannot be created or written is one error line naming it.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, anyhow};

/// Arguments of `argus render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Output folder (created); files `NAME_reference.png` and `NAME_current.png` per camera.
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar (it is drawn on stderr only when that is a terminal).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let loaded = argus_scenarios::load(&args.scenario)?;
    let out = &args.out;
    let folder_err = |what: &str, e: &dyn std::fmt::Display| {
        anyhow!("output folder {}: {what}: {e}", out.display())
    };
    if out.exists() && !out.is_dir() {
        return Err(anyhow!(
            "output folder {}: exists and is not a folder",
            out.display()
        ));
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if let Some(file) = parent
        .ancestors()
        .find(|a| a.exists())
        .filter(|a| !a.is_dir())
    {
        return Err(anyhow!(
            "output folder {}: cannot be created: {} is a file, not a folder",
            out.display(),
            file.display()
        ));
    }
    std::fs::create_dir_all(&parent).map_err(|e| folder_err("cannot be created", &e))?;
    let base = out
        .file_name()
        .map_or_else(|| "frames".into(), |n| n.to_string_lossy().into_owned());
    let tmp = parent.join(format!(".{base}.partial-{}", std::process::id()));
    std::fs::create_dir(&tmp).map_err(|e| folder_err("cannot be created", &e))?;
    super::interrupt::register(&tmp);
    let bar = super::progress::bar(args.quiet, "render", "frames");
    let result = write_frames(&loaded, &tmp, &mut |d, n| bar.update(d, n))
        .map_err(|e| folder_err("cannot be written", &e))
        .and_then(|names| move_into_place(&tmp, out, &names).map(|()| names));
    drop(bar);
    match result {
        Ok(names) => {
            for n in names {
                println!("{}", out.join(n).display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(e)
        }
    }
}

/// Renders every camera's frames into `dir`; returns the file names. `progress(done, total)`
/// is called after every frame written.
fn write_frames(
    loaded: &argus_scenarios::LoadedScenario,
    dir: &Path,
    progress: &mut dyn FnMut(usize, usize),
) -> std::result::Result<Vec<String>, image::ImageError> {
    let mut names = Vec::new();
    let total = 2 * loaded.checker.cameras().len();
    progress(0, total);
    for (k, cam) in loaded.checker.cameras().iter().enumerate() {
        let (reference, current) = argus_scenarios::load::render_frames(
            &loaded.scenario,
            &loaded.world,
            &loaded.checker,
            k,
        );
        for (img, kind) in [(reference, "reference"), (current, "current")] {
            let name = format!("{}_{kind}.png", cam.name());
            img.save_with_format(dir.join(&name), image::ImageFormat::Png)?;
            names.push(name);
            progress(names.len(), total);
        }
    }
    Ok(names)
}

/// Moves the finished frames from `tmp` to `out`: the whole folder when `out` does not exist
/// yet, else file by file (renames within one file system), then removes `tmp`.
fn move_into_place(tmp: &Path, out: &Path, names: &[String]) -> Result<()> {
    let err =
        |e: std::io::Error| anyhow!("output folder {}: cannot be written: {e}", out.display());
    if !out.exists() {
        return std::fs::rename(tmp, out).map_err(err);
    }
    for n in names {
        std::fs::rename(tmp.join(n), out.join(n)).map_err(err)?;
    }
    std::fs::remove_dir(tmp).map_err(err)
}
