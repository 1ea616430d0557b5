//! One picture of every camera: a text header (the built-in font) above a grid of captioned
//! tiles.
//!
//! Layout, in pixels: margin [`MARGIN`]; header lines of [`LINE`] each at font scale
//! [`SCALE`]; then a margin; then the grid, `cols = ⌈√n⌉` columns, each cell a caption line and
//! a tile of the largest tile size, cells separated by the margin. Width is the larger of the
//! grid (`MARGIN + cols · (tile_w + MARGIN)`) and the widest header line plus two margins;
//! height is `2 · MARGIN + lines · LINE + rows · (LINE + tile_h + MARGIN)`.

use image::RgbImage;

use crate::draw::{INK, PAPER, blit, rect};
use crate::font::{draw_text, text_width};

/// Margin around and between everything.
pub const MARGIN: u32 = 8;
/// Font scale of the header and captions.
pub const SCALE: u32 = 2;
/// Height of one text line (the font's 10 rows at [`SCALE`], and 4 px of leading).
pub const LINE: u32 = crate::font::LINE * SCALE + 4;

/// A line of text in coloured pieces.
pub type Line = Vec<(String, [u8; 3])>;

/// A line in one colour.
pub fn line(text: impl Into<String>, color: [u8; 3]) -> Line {
    vec![(text.into(), color)]
}

fn line_width(l: &Line) -> u32 {
    let s: String = l.iter().map(|(t, _)| t.as_str()).collect();
    text_width(&s, SCALE)
}

/// The grid's columns and rows for `n` tiles.
pub fn grid(n: usize) -> (u32, u32) {
    let cols = (n as f64).sqrt().ceil().max(1.0) as u32;
    (cols, (n as u32).div_ceil(cols))
}

/// The montage's size for these header lines and tiles.
pub fn montage_size(header: &[Line], tiles: &[(String, RgbImage)]) -> (u32, u32) {
    let (cols, rows) = grid(tiles.len());
    let tw = tiles.iter().map(|t| t.1.width()).max().unwrap_or(0);
    let th = tiles.iter().map(|t| t.1.height()).max().unwrap_or(0);
    let text = header.iter().map(line_width).max().unwrap_or(0) + 2 * MARGIN;
    let w = (MARGIN + cols * (tw + MARGIN)).max(text);
    let h = 2 * MARGIN + header.len() as u32 * LINE + rows * (LINE + th + MARGIN);
    (w, h)
}

/// Where tile `k`'s image starts (its caption is the line above).
pub fn tile_origin(header: &[Line], tiles: &[(String, RgbImage)], k: usize) -> (u32, u32) {
    let (cols, _) = grid(tiles.len());
    let tw = tiles.iter().map(|t| t.1.width()).max().unwrap_or(0);
    let th = tiles.iter().map(|t| t.1.height()).max().unwrap_or(0);
    let (c, r) = (k as u32 % cols, k as u32 / cols);
    let y0 = 2 * MARGIN + header.len() as u32 * LINE;
    (
        MARGIN + c * (tw + MARGIN),
        y0 + r * (LINE + th + MARGIN) + LINE,
    )
}

/// Draws the montage of `tiles` (caption, picture) under `header`.
pub fn montage(header: &[Line], tiles: &[(String, RgbImage)]) -> RgbImage {
    let (w, h) = montage_size(header, tiles);
    let mut img = RgbImage::from_pixel(w, h, image::Rgb(PAPER));
    for (n, l) in header.iter().enumerate() {
        let mut x = MARGIN as i64;
        let y = (MARGIN + n as u32 * LINE) as i64 + 2;
        for (text, color) in l {
            draw_text(&mut img, x, y, text, SCALE, *color);
            x += (text.chars().count() as u32 * crate::font::ADVANCE * SCALE) as i64;
        }
    }
    for (k, (caption, tile)) in tiles.iter().enumerate() {
        let (x, y) = tile_origin(header, tiles, k);
        rect(&mut img, x, y, tile.width(), tile.height(), [0, 0, 0]);
        blit(&mut img, tile, x, y);
        draw_text(
            &mut img,
            x as i64,
            (y - LINE) as i64 + 2,
            caption,
            SCALE,
            INK,
        );
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_and_placement() {
        let tiles: Vec<(String, RgbImage)> = (0..3)
            .map(|k| {
                (
                    format!("cam{k}"),
                    RgbImage::from_pixel(30, 20, image::Rgb([k as u8 * 50 + 10, 0, 0])),
                )
            })
            .collect();
        let header = vec![line("VERDICT", INK)];
        assert_eq!(grid(3), (2, 2));
        assert_eq!(grid(4), (2, 2));
        assert_eq!(grid(5), (3, 2));
        // Width: the header line (7 chars: 42 · 2 = 84 px + 16) beats the grid (8 + 2 · 38).
        assert_eq!(
            montage_size(&header, &tiles),
            (100, 16 + 24 + 2 * (24 + 20 + 8))
        );
        let m = montage(&header, &tiles);
        assert_eq!(m.dimensions(), (100, 144));
        for k in 0..3 {
            let (x, y) = tile_origin(&header, &tiles, k);
            assert_eq!(m.get_pixel(x + 5, y + 5).0, [k as u8 * 50 + 10, 0, 0]);
        }
        assert_eq!(tile_origin(&header, &tiles, 1), (8 + 38, 16 + 24 + 24));
    }
}
