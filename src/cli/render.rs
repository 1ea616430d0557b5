//! `argus render`: a scenario's reference and current frames as PNG files.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

/// Arguments of `argus render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Output folder (created); files `NAME_reference.png` and `NAME_current.png` per camera.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the command. Frames are written under temporary names and renamed at the end, so an
/// interrupted run leaves nothing that looks complete.
pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let loaded = argus_scenarios::load(&args.scenario)?;
    let scenario = &loaded.scenario;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output folder {}", args.out.display()))?;
    let mut written = Vec::new();
    for (k, cam) in loaded.checker.cameras().iter().enumerate() {
        let (reference, current) =
            argus_scenarios::load::render_frames(scenario, &loaded.checker, k);
        for (img, kind) in [(reference, "reference"), (current, "current")] {
            let name = format!("{}_{kind}.png", cam.name());
            let tmp = args.out.join(format!(".{name}.partial"));
            img.save_with_format(&tmp, image::ImageFormat::Png)
                .with_context(|| format!("cannot write {}", tmp.display()))?;
            written.push((tmp, args.out.join(name)));
        }
    }
    for (tmp, fin) in &written {
        std::fs::rename(tmp, fin).with_context(|| format!("cannot write {}", fin.display()))?;
        println!("{}", fin.display());
    }
    Ok(ExitCode::SUCCESS)
}
