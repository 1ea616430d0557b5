//! # argus-viz
//!
//! Pictures of what the argus checker sees, for people setting up and debugging a cell:
//!
//! * [`overlay`]: per camera, in the style of the paper's Figure 3 — the current frame
//!   dimmed, obstacle pixels blue, pseudo-obstacle pixels orange, the current robot image
//!   outlined, and generated robot images of queried configurations (or of samples along a
//!   planned path) outlined with their intersections red;
//! * [`montage`]: every camera in one picture under a header written with the built-in
//!   bitmap [`font`] (no system fonts);
//! * [`coverage_view`]: top and side views of a camera [`Coverage`](argus_checker::Coverage);
//! * [`plot`]: joint positions and velocities of a trajectory (SVG, plotters);
//! * [`run_plot`]: a run's timeline, latency histogram and ground-truth distance (SVG);
//! * [`report`]: the self-checking HTML page of a run report;
//! * [`output`]: output folders that appear whole or not at all.
//!
//! The masks come from the checker; nothing here changes a verdict.
//!
//! ```
//! use argus_viz::{draw, font, montage};
//! let tile = image::RgbImage::from_pixel(64, 48, image::Rgb(draw::OBSTACLE));
//! let header = vec![montage::line("FREE, CASE A", draw::FREE)];
//! let tiles = vec![("CAM0".to_string(), tile.clone()), ("CAM1".to_string(), tile)];
//! let m = montage::montage(&header, &tiles);
//! assert_eq!(m.dimensions(), montage::montage_size(&header, &tiles));
//! assert_eq!(font::text_width("CASE A", 1), 35);
//! ```
#![warn(missing_docs)]

pub mod coverage_view;
pub mod draw;
mod error;
pub mod font;
pub mod montage;
pub mod output;
pub mod overlay;
pub mod plot;
pub mod report;
pub mod run_plot;

pub use error::{Result, VizError};
pub use output::StagedDir;
