//! Top and side views of a [`Coverage`]: one square per voxel column, coloured by the fewest
//! cameras that see a voxel of that column (solid voxels left out), and hatched red where the
//! guarantee fails somewhere in the column (fewer than C − θ cameras).
//!
//! Colours: a failing column is red with light red diagonals, darker the fewer cameras see it
//! (0 cameras darkest); a covered column goes from yellow (exactly C − θ cameras: the robot
//! may hide nothing more) to green (all C cameras); a column of solid voxels only is grey.
//! The columns that meet a static object are outlined light blue.
//! Axes are in metres.

use argus_checker::Coverage;
use image::{Rgb, RgbImage};

use crate::draw::{INK, PAPER, rect};
use crate::font::{draw_text, text_width};

/// Which view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Looking down: x to the right, y up; columns along z.
    Top,
    /// Looking along +y: x to the right, z up; columns along y.
    Side,
}

/// Failing column seen by no camera, base colour (columns seen by some cameras, but fewer
/// than C − θ, are lighter: [`fail_color`]).
pub const FAIL: [u8; 3] = [110, 10, 10];
/// Failing column, hatching.
pub const FAIL_HATCH: [u8; 3] = [255, 90, 90];
/// A column of solid voxels only.
pub const SOLID: [u8; 3] = [110, 110, 110];
/// The outline of the columns that meet a static object.
pub const STATIC_EDGE: [u8; 3] = [120, 220, 255];

/// Where the cells of a view are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ViewLayout {
    /// Left edge of the grid, pixels.
    pub x0: u32,
    /// Top edge of the grid, pixels.
    pub y0: u32,
    /// Cell side, pixels.
    pub cell: u32,
    /// Cells to the right (voxels along x).
    pub na: usize,
    /// Cells upwards (voxels along y or z).
    pub nb: usize,
}

impl ViewLayout {
    /// The top-left pixel of cell `(a, b)` (`b` counts upwards).
    pub fn cell_origin(&self, a: usize, b: usize) -> (u32, u32) {
        (
            self.x0 + a as u32 * self.cell,
            self.y0 + (self.nb - 1 - b) as u32 * self.cell,
        )
    }
}

/// The colour of a covered column seen by `count` cameras, `needed ≤ count ≤ cameras`.
pub fn covered_color(count: usize, needed: usize, cameras: usize) -> [u8; 3] {
    let t = if cameras > needed {
        (count.saturating_sub(needed)) as f32 / (cameras - needed) as f32
    } else {
        1.0
    };
    let (a, b) = ([235u8, 205, 40], [40u8, 180, 70]);
    std::array::from_fn(|c| (a[c] as f32 * (1.0 - t) + b[c] as f32 * t).round() as u8)
}

/// The base colour of a failing column seen by `count < needed` cameras: from [`FAIL`] (none)
/// towards a lighter red (`needed − 1`).
pub fn fail_color(count: usize, needed: usize) -> [u8; 3] {
    let t = if needed > 1 {
        count.min(needed - 1) as f32 / (needed - 1) as f32
    } else {
        0.0
    };
    let b = [200u8, 60, 40];
    std::array::from_fn(|c| (FAIL[c] as f32 * (1.0 - t) + b[c] as f32 * t).round() as u8)
}

/// Per cell of the view: the fewest cameras over the column's non-solid voxels (`None` when
/// all are solid).
pub fn column_minimum(cov: &Coverage, view: View, a: usize, b: usize) -> Option<usize> {
    let n = match view {
        View::Top => cov.dims[2],
        View::Side => cov.dims[1],
    };
    (0..n)
        .map(|c| match view {
            View::Top => cov.index(a, b, c),
            View::Side => cov.index(a, c, b),
        })
        .filter(|&idx| !cov.is_solid(idx))
        .map(|idx| cov.count(idx))
        .min()
}

/// Per cell of the view: whether a voxel of the column may meet a static object.
pub fn column_meets_static(cov: &Coverage, view: View, a: usize, b: usize) -> bool {
    let n = match view {
        View::Top => cov.dims[2],
        View::Side => cov.dims[1],
    };
    (0..n).any(|c| {
        cov.meets_static(match view {
            View::Top => cov.index(a, b, c),
            View::Side => cov.index(a, c, b),
        })
    })
}

/// Outlines, two pixels wide inside the cells, where a column meeting a static object borders
/// one that does not (or the grid's edge).
fn outline_statics(img: &mut RgbImage, cov: &Coverage, view: View, layout: &ViewLayout) {
    let (na, nb) = (layout.na, layout.nb);
    let inside = |a: isize, b: isize| {
        a >= 0
            && b >= 0
            && (a as usize) < na
            && (b as usize) < nb
            && column_meets_static(cov, view, a as usize, b as usize)
    };
    let t = 2.min(layout.cell);
    let c = layout.cell;
    for a in 0..na {
        for b in 0..nb {
            let (ai, bi) = (a as isize, b as isize);
            if !inside(ai, bi) {
                continue;
            }
            let (x, y) = layout.cell_origin(a, b);
            if !inside(ai - 1, bi) {
                rect(img, x, y, t, c, STATIC_EDGE);
            }
            if !inside(ai + 1, bi) {
                rect(img, x + c - t, y, t, c, STATIC_EDGE);
            }
            if !inside(ai, bi + 1) {
                rect(img, x, y, c, t, STATIC_EDGE);
            }
            if !inside(ai, bi - 1) {
                rect(img, x, y + c - t, c, t, STATIC_EDGE);
            }
        }
    }
}

/// Draws a view and returns it with its layout.
pub fn coverage_view(cov: &Coverage, view: View) -> (RgbImage, ViewLayout) {
    let (na, nb) = match view {
        View::Top => (cov.dims[0], cov.dims[1]),
        View::Side => (cov.dims[0], cov.dims[2]),
    };
    let cell = (480 / na.max(nb).max(1) as u32).clamp(3, 24);
    let (x0, y0) = (40u32, 34u32);
    let legend_h = 72;
    let title = match view {
        View::Top => "top view: x right, y up; fewest cameras over z",
        View::Side => "side view: x right, z up; fewest cameras over y",
    };
    let grid_w = na as u32 * cell;
    let w = (x0 + grid_w + 16).max(text_width(title, 2) + 16).max(420);
    let h = y0 + nb as u32 * cell + legend_h;
    let mut img = RgbImage::from_pixel(w, h, Rgb(PAPER));
    draw_text(&mut img, 8, 8, title, 2, INK);
    let layout = ViewLayout {
        x0,
        y0,
        cell,
        na,
        nb,
    };
    let (needed, cams) = (cov.needed(), cov.cameras.len());
    for a in 0..na {
        for b in 0..nb {
            let (x, y) = layout.cell_origin(a, b);
            match column_minimum(cov, view, a, b) {
                None => rect(&mut img, x, y, cell, cell, SOLID),
                Some(c) if c >= needed => {
                    rect(&mut img, x, y, cell, cell, covered_color(c, needed, cams))
                }
                Some(c) => {
                    rect(&mut img, x, y, cell, cell, fail_color(c, needed));
                    for d in 0..cell {
                        // Two diagonals, so even a small cell shows the mark.
                        for (dx, dy) in [(d, d), (cell - 1 - d, d)] {
                            img.put_pixel(x + dx, y + dy, Rgb(FAIL_HATCH));
                        }
                    }
                }
            }
        }
    }
    outline_statics(&mut img, cov, view, &layout);
    let lo = cov.origin;
    let hi: [f64; 3] = std::array::from_fn(|k| lo[k] + cov.dims[k] as f64 * cov.cell[k]);
    let (b_lo, b_hi, b_name) = match view {
        View::Top => (lo.y, hi[1], "y"),
        View::Side => (lo.z, hi[2], "z"),
    };
    let gy1 = y0 + nb as u32 * cell;
    draw_text(&mut img, 2, y0 as i64, &format!("{b_hi:.1}"), 1, INK);
    draw_text(&mut img, 2, gy1 as i64 - 10, &format!("{b_lo:.1}"), 1, INK);
    draw_text(&mut img, 2, (y0 + gy1) as i64 / 2 - 10, b_name, 2, INK);
    draw_text(&mut img, 2, (y0 + gy1) as i64 / 2 + 12, "(m)", 1, INK);
    draw_text(
        &mut img,
        x0 as i64,
        gy1 as i64 + 4,
        &format!("{:.1}", lo.x),
        1,
        INK,
    );
    let xr = format!("{:.1}", hi[0]);
    draw_text(
        &mut img,
        (x0 + grid_w) as i64 - text_width(&xr, 1) as i64,
        gy1 as i64 + 4,
        &xr,
        1,
        INK,
    );
    draw_text(
        &mut img,
        (x0 + grid_w / 2) as i64 - 20,
        gy1 as i64 + 4,
        "x (m)",
        2,
        INK,
    );
    // Legend: one swatch per camera count, then the failure mark.
    let ly = gy1 + 24;
    let mut x = 8u32;
    draw_text(&mut img, x as i64, ly as i64, "cameras:", 2, INK);
    x += text_width("cameras:", 2) + 8;
    for c in 0..=cams {
        let color = if c >= needed {
            covered_color(c, needed, cams)
        } else {
            fail_color(c, needed)
        };
        rect(&mut img, x, ly, 18, 18, color);
        let s = c.to_string();
        draw_text(&mut img, (x + 22) as i64, ly as i64, &s, 2, INK);
        x += 30 + text_width(&s, 2);
    }
    draw_text(
        &mut img,
        8,
        ly as i64 + 24,
        &format!(
            "red, crossed: the guarantee fails (fewer than C - theta = {needed} cameras); grey: solid"
        ),
        1,
        FAIL_HATCH,
    );
    draw_text(
        &mut img,
        8,
        ly as i64 + 36,
        "light blue outline: static objects",
        1,
        STATIC_EDGE,
    );
    (img, layout)
}
