//! `argus reference`: a robot-free reference frame for one camera, from frames taken with the
//! robot at known, different joint states.

use std::path::PathBuf;
use std::process::ExitCode;

use super::out_file::OutFile;
use anyhow::{Context, Result, bail};
use image::{GrayImage, Luma};

use super::configs::parse_q;

/// Arguments of `argus reference`.
#[derive(clap::Args, Debug)]
pub struct ReferenceArgs {
    /// The scenario file (robot, cameras, parameters).
    pub scenario: PathBuf,
    /// The camera, by name.
    #[arg(long)]
    pub camera: String,
    /// CSV: one line per frame, `frame.png,q1,q2,...` (paths relative to the CSV file).
    #[arg(long)]
    pub frames: PathBuf,
    /// Where to write the reference PNG.
    #[arg(long)]
    pub out: PathBuf,
    /// Where to write a mask PNG of the pixels no frame saw free of the robot (optional).
    #[arg(long)]
    pub never_free: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: ReferenceArgs) -> Result<ExitCode> {
    // Output paths that cannot be written fail before any work.
    let out_file = OutFile::create(&args.out)?;
    let never_free_file = args
        .never_free
        .as_deref()
        .map(OutFile::create)
        .transpose()?;
    let loaded = argus_scenarios::load(&args.scenario)?;
    let checker = &loaded.checker;
    let Some(cam) = checker
        .cameras()
        .iter()
        .position(|c| c.name() == args.camera)
    else {
        let names: Vec<&str> = checker.cameras().iter().map(|c| c.name()).collect();
        bail!(
            "no camera '{}' in {} (cameras: {})",
            args.camera,
            args.scenario.display(),
            names.join(", ")
        );
    };
    let text = std::fs::read_to_string(&args.frames)
        .with_context(|| format!("cannot read {}", args.frames.display()))?;
    let base = args.frames.parent().map(PathBuf::from).unwrap_or_default();
    let mut frames = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = format!("{}:{}", args.frames.display(), n + 1);
        let (file, q) = line
            .split_once(',')
            .with_context(|| format!("{at}: expected 'frame.png,q1,q2,...'"))?;
        let q = parse_q(q, &at)?;
        checker
            .robot()
            .validate_config(&q)
            .with_context(|| at.clone())?;
        let path = base.join(file.trim());
        let img = image::open(&path)
            .with_context(|| format!("{at}: cannot read {}", path.display()))?
            .to_rgb8();
        frames.push((img, q));
    }
    let built = checker.build_reference(cam, &frames)?;
    out_file.commit(&png(&built.image, &args.out)?)?;
    let unseen = built.never_free.count();
    if let Some(file) = never_free_file {
        let (w, h) = (built.never_free.width(), built.never_free.height());
        let m = GrayImage::from_fn(w, h, |x, y| {
            Luma([if built.never_free.get(x, y) { 255 } else { 0 }])
        });
        let bytes = png(&m, file.path())?;
        file.commit(&bytes)?;
    }
    println!(
        "{}: reference from {} frames written",
        args.out.display(),
        frames.len()
    );
    if unseen > 0 {
        eprintln!(
            "warning: {unseen} pixels were hidden by the robot in every frame; add frames with the robot elsewhere"
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `img` encoded as PNG (`path` names errors).
fn png<P, C>(img: &image::ImageBuffer<P, C>, path: &std::path::Path) -> Result<Vec<u8>>
where
    P: image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
    C: std::ops::Deref<Target = [P::Subpixel]>,
{
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(bytes.into_inner())
}
