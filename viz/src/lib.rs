//! # argus-viz
//!
//! Pictures of what the argus checker sees, for people setting up and debugging a cell:
//!
//! * [`overlay`]: per camera, in the style of the paper's Figure 3 — the current frame
//!   dimmed, obstacle pixels blue, pseudo-obstacle pixels orange, the current robot image
//!   outlined, and generated robot images of queried configurations (or of samples along a
//!   planned path) outlined with their intersections red;
//! * [`legend`]: the overlays' colour legend, saying when a live scene's layers are grown;
//! * [`montage`]: every camera in one picture under a header written with the built-in
//!   [`font`] (embedded-graphics' 6×10 monospace, no system fonts);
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
//! let header = vec![montage::line("free, case a", draw::FREE)];
//! let tiles = vec![("cam0".to_string(), tile.clone()), ("cam1".to_string(), tile)];
//! let m = montage::montage(&header, &tiles);
//! assert_eq!(m.dimensions(), montage::montage_size(&header, &tiles));
//! assert_eq!(font::text_width("case a", 1), 36);
//! ```
#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod coverage_view;
pub mod draw;
mod error;
pub mod font;
pub mod legend;
pub mod montage;
pub mod output;
pub mod overlay;
pub mod plot;
pub mod report;
pub mod run_plot;

pub use error::{Result, VizError};
pub use output::StagedDir;
