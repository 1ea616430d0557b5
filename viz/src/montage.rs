//! One picture of every camera: a text header (the built-in font) above a grid of captioned
//! tiles.
//!
//! Layout, in pixels: margin [`MARGIN`]; header lines of [`LINE`] each at font scale
//! [`SCALE`]; then a margin; then the grid, each cell a caption line and a tile of the largest
//! tile size, cells separated by the margin. The number of columns is the one from `⌈√n⌉` up
//! that gives the smallest picture (ties: fewer columns), with the header wrapped between words
//! to the width of the grid (never narrower than [`MIN_TEXT_WIDTH`]), so that a long legend
//! above small tiles does not leave most of the picture empty. Width is the larger of the grid
//! (`MARGIN + cols · (tile_w + MARGIN)`) and the widest wrapped header line plus two margins;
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
/// The header is wrapped to the grid's width, but never to less than this many pixels.
pub const MIN_TEXT_WIDTH: u32 = 640;

/// A line of text in coloured pieces.
pub type Line = Vec<(String, [u8; 3])>;

/// A line in one colour.
pub fn line(text: impl Into<String>, color: [u8; 3]) -> Line {
    vec![(text.into(), color)]
}

fn piece_width(text: &str) -> u32 {
    text_width(text, SCALE)
}

fn line_width(l: &Line) -> u32 {
    l.iter().map(|(t, _)| piece_width(t)).sum()
}

/// The words of `text`, each with the blanks that follow it ("a  b" → "a  ", "b").
fn words(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = text;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let word_end = rest.find(' ').unwrap_or(rest.len());
        let end = rest[word_end..]
            .find(|c| c != ' ')
            .map_or(rest.len(), |k| word_end + k);
        let (w, r) = rest.split_at(end);
        rest = r;
        Some(w)
    })
}

/// `header` with every line broken so that each fits `width` pixels where it can: between
/// its coloured pieces, and inside a piece between words only when the piece alone is wider
/// than `width` (a single word wider than that stays whole on its own line; the blanks that end
/// a line do not count). Colours stay with their words.
pub fn wrap(header: &[Line], width: u32) -> Vec<Line> {
    let mut out = Vec::new();
    for l in header {
        let mut cur: Line = Vec::new();
        let mut w = 0;
        let mut push = |cur: &mut Line, w: &mut u32, text: &str, color: [u8; 3]| {
            if !cur.is_empty() && *w + piece_width(text.trim_end()) > width {
                out.push(std::mem::take(cur));
                *w = 0;
            }
            match cur.last_mut() {
                Some((t, c)) if *c == color => t.push_str(text),
                _ => cur.push((text.to_string(), color)),
            }
            *w += piece_width(text);
        };
        for (text, color) in l {
            if piece_width(text.trim_end()) <= width {
                push(&mut cur, &mut w, text, *color);
            } else {
                for word in words(text) {
                    push(&mut cur, &mut w, word, *color);
                }
            }
        }
        out.push(cur);
    }
    out
}

/// Where everything of a montage goes.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Grid columns.
    pub cols: u32,
    /// Grid rows.
    pub rows: u32,
    /// The header, wrapped.
    pub header: Vec<Line>,
    /// Largest tile width and height.
    pub tile: (u32, u32),
    /// Picture width and height.
    pub size: (u32, u32),
}

impl Layout {
    /// The layout for `header` above `tiles` (see the module docs).
    pub fn new(header: &[Line], tiles: &[(String, RgbImage)]) -> Layout {
        let n = tiles.len().max(1) as u32;
        let tw = tiles.iter().map(|t| t.1.width()).max().unwrap_or(0);
        let th = tiles.iter().map(|t| t.1.height()).max().unwrap_or(0);
        let widest = header.iter().map(line_width).max().unwrap_or(0);
        let mut best: Option<(u64, Layout)> = None;
        // Never fewer columns than the square grid's: more only when the header is wide.
        let square = f64::from(n).sqrt().ceil() as u32;
        for cols in square..=n {
            let rows = n.div_ceil(cols);
            if cols > 1 && (cols - 1) * rows >= n {
                continue; // a column would stay empty
            }
            let grid_w = MARGIN + cols * (tw + MARGIN);
            let text_w = grid_w.saturating_sub(2 * MARGIN).max(MIN_TEXT_WIDTH);
            let lines = if widest > text_w {
                wrap(header, text_w)
            } else {
                header.to_vec()
            };
            let text = lines.iter().map(line_width).max().unwrap_or(0) + 2 * MARGIN;
            let w = grid_w.max(text);
            let h = 2 * MARGIN + lines.len() as u32 * LINE + rows * (LINE + th + MARGIN);
            let area = u64::from(w) * u64::from(h);
            if best.as_ref().is_none_or(|(a, _)| area < *a) {
                let layout = Layout {
                    cols,
                    rows,
                    header: lines,
                    tile: (tw, th),
                    size: (w, h),
                };
                best = Some((area, layout));
            }
        }
        best.map(|(_, l)| l).unwrap_or_else(|| Layout {
            cols: 1,
            rows: 1,
            header: header.to_vec(),
            tile: (tw, th),
            size: (2 * MARGIN, 2 * MARGIN),
        })
    }

    /// Where tile `k`'s image starts (its caption is the line above).
    pub fn tile_origin(&self, k: usize) -> (u32, u32) {
        let (c, r) = (k as u32 % self.cols, k as u32 / self.cols);
        let y0 = 2 * MARGIN + self.header.len() as u32 * LINE;
        (
            MARGIN + c * (self.tile.0 + MARGIN),
            y0 + r * (LINE + self.tile.1 + MARGIN) + LINE,
        )
    }
}

/// The montage's size for these header lines and tiles.
pub fn montage_size(header: &[Line], tiles: &[(String, RgbImage)]) -> (u32, u32) {
    Layout::new(header, tiles).size
}

/// Where tile `k`'s image starts (its caption is the line above).
pub fn tile_origin(header: &[Line], tiles: &[(String, RgbImage)], k: usize) -> (u32, u32) {
    Layout::new(header, tiles).tile_origin(k)
}

/// Draws the montage of `tiles` (caption, picture) under `header`.
pub fn montage(header: &[Line], tiles: &[(String, RgbImage)]) -> RgbImage {
    let layout = Layout::new(header, tiles);
    let (w, h) = layout.size;
    let mut img = RgbImage::from_pixel(w, h, image::Rgb(PAPER));
    for (n, l) in layout.header.iter().enumerate() {
        let mut x = MARGIN as i64;
        let y = (MARGIN + n as u32 * LINE) as i64 + 2;
        for (text, color) in l {
            draw_text(&mut img, x, y, text, SCALE, *color);
            x += (text.chars().count() as u32 * crate::font::ADVANCE * SCALE) as i64;
        }
    }
    for (k, (caption, tile)) in tiles.iter().enumerate() {
        let (x, y) = layout.tile_origin(k);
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

    fn tiles(n: usize, w: u32, h: u32) -> Vec<(String, RgbImage)> {
        (0..n)
            .map(|k| {
                (
                    format!("cam{k}"),
                    RgbImage::from_pixel(w, h, image::Rgb([k as u8 * 50 + 10, 0, 0])),
                )
            })
            .collect()
    }

    #[test]
    fn layout_and_placement() {
        let tiles = tiles(3, 30, 20);
        let header = vec![line("VERDICT", INK)];
        // One row of three (8 + 3 · 38 = 122 wide, 16 + 24 + 52 high) is the smallest picture:
        // two columns would be 100 × 144, one 100 × 196.
        let l = Layout::new(&header, &tiles);
        assert_eq!((l.cols, l.rows), (3, 1));
        assert_eq!(montage_size(&header, &tiles), (122, 16 + 24 + 24 + 20 + 8));
        let m = montage(&header, &tiles);
        assert_eq!(m.dimensions(), (122, 92));
        for k in 0..3 {
            let (x, y) = tile_origin(&header, &tiles, k);
            assert_eq!(m.get_pixel(x + 5, y + 5).0, [k as u8 * 50 + 10, 0, 0]);
        }
        assert_eq!(tile_origin(&header, &tiles, 1), (8 + 38, 16 + 24 + 24));
        // Large tiles go in a square-ish grid.
        let big = self::tiles(4, 640, 480);
        let l = Layout::new(&header, &big);
        assert_eq!((l.cols, l.rows), (2, 2));
    }

    #[test]
    fn words_keep_their_blanks_and_colours() {
        assert_eq!(words("a  bc d").collect::<Vec<_>>(), ["a  ", "bc ", "d"]);
        assert_eq!(words("").count(), 0);
        let header = vec![vec![
            ("blue obstacle O  ".to_string(), [0, 0, 255]),
            ("white robot".to_string(), INK),
        ]];
        // 6 · 2 = 12 px per character; 13 fit.
        let w = wrap(&header, 12 * 13);
        let text: Vec<String> = w
            .iter()
            .map(|l| l.iter().map(|(t, _)| t.as_str()).collect())
            .collect();
        // The first piece is wider than a line: broken between words; the second fits a
        // line, so it goes whole onto the next.
        assert_eq!(text, ["blue obstacle ", "O  ", "white robot"]);
        assert_eq!(w[1], vec![("O  ".to_string(), [0, 0, 255])]);
        // A piece that fits a line moves to the next line whole.
        let w = wrap(&header, 12 * 17);
        assert_eq!(w.len(), 2);
        assert_eq!(w[1], vec![("white robot".to_string(), INK)]);
        // Nothing is lost or reordered.
        let joined: String = text.concat();
        assert_eq!(joined, "blue obstacle O  white robot");
    }

    /// A legend wider than a 2 × 2 grid of 320 × 240 tiles left about 45 % of the picture
    /// empty (63 % used by this measure); the layout keeps more than 70 % for tiles and text.
    #[test]
    fn small_tiles_under_a_long_legend_fill_the_picture() {
        // 96 characters, as wide as `argus plan`'s first header line.
        let long = "argus plan: person_walks_in   C = 4, theta = 1, theta-hull: O in 3, O/R/unseen in all, per point";
        let header: Vec<Line> = (0..6).map(|_| line(long, INK)).collect();
        for n in [2, 3, 4, 6, 8] {
            let t = tiles(n, 320, 240);
            let l = Layout::new(&header, &t);
            let used: u64 = n as u64 * 320 * (240 + u64::from(LINE))
                + l.header
                    .iter()
                    .map(|h| u64::from(line_width(h)) * u64::from(LINE))
                    .sum::<u64>();
            let area = u64::from(l.size.0) * u64::from(l.size.1);
            assert!(
                used as f64 / area as f64 > 0.7,
                "{n} tiles: {used} of {area} px used ({l:?})"
            );
            let m = montage(&header, &t);
            assert_eq!(m.dimensions(), l.size);
            // Every wrapped line fits the picture.
            for h in &l.header {
                assert!(line_width(h) + 2 * MARGIN <= l.size.0);
            }
        }
    }
}
