//! Labels in embedded-graphics' 6×10 monospace font (printable ASCII with lower case, no
//! system fonts), each font pixel drawn as a `scale`×`scale` square; other characters are
//! drawn as `?`.

use std::convert::Infallible;

use embedded_graphics::mono_font::MonoTextStyle;
use embedded_graphics::mono_font::ascii::FONT_6X10;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::text::{Baseline, Text};
use image::{Rgb, RgbImage};

/// Horizontal advance per character in font pixels (the glyph cell, spacing included).
pub const ADVANCE: u32 = 6;
/// Line height in font pixels.
pub const LINE: u32 = 10;

/// Width in image pixels of `text` drawn at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * ADVANCE * scale.max(1)
}

/// Height in image pixels of one line at `scale`.
pub fn text_height(scale: u32) -> u32 {
    LINE * scale.max(1)
}

/// An image as a drawing target whose pixels are `scale`×`scale` squares at an offset;
/// pixels outside the image are skipped.
struct Scaled<'a> {
    img: &'a mut RgbImage,
    x: i64,
    y: i64,
    scale: i64,
}

impl OriginDimensions for Scaled<'_> {
    fn size(&self) -> Size {
        Size::new(self.img.width(), self.img.height())
    }
}

impl DrawTarget for Scaled<'_> {
    type Color = Rgb888;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Infallible>
    where
        I: IntoIterator<Item = Pixel<Rgb888>>,
    {
        let (w, h) = (i64::from(self.img.width()), i64::from(self.img.height()));
        for Pixel(p, c) in pixels {
            for dy in 0..self.scale {
                for dx in 0..self.scale {
                    let px = self.x + i64::from(p.x) * self.scale + dx;
                    let py = self.y + i64::from(p.y) * self.scale + dy;
                    if (0..w).contains(&px) && (0..h).contains(&py) {
                        self.img
                            .put_pixel(px as u32, py as u32, Rgb([c.r(), c.g(), c.b()]));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Draws `text` with its top-left corner at `(x, y)`, each font pixel a `scale`×`scale`
/// square; pixels outside the image are skipped.
pub fn draw_text(img: &mut RgbImage, x: i64, y: i64, text: &str, scale: u32, color: [u8; 3]) {
    let shown: String = text
        .chars()
        .map(|c| {
            if c.is_ascii() && !c.is_ascii_control() {
                c
            } else {
                '?'
            }
        })
        .collect();
    let style = MonoTextStyle::new(&FONT_6X10, Rgb888::new(color[0], color[1], color[2]));
    let mut target = Scaled {
        img,
        x,
        y,
        scale: i64::from(scale.max(1)),
    };
    // Drawing into an image cannot fail (the error type is Infallible).
    let _ = Text::with_baseline(&shown, Point::zero(), style, Baseline::Top).draw(&mut target);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lit(img: &RgbImage, color: [u8; 3]) -> Vec<(u32, u32)> {
        img.enumerate_pixels()
            .filter(|(_, _, p)| p.0 == color)
            .map(|(x, y, _)| (x, y))
            .collect()
    }

    #[test]
    fn lower_case_is_its_own_and_names_keep_their_case() {
        let draw = |t: &str| {
            let mut img = RgbImage::new(40, 12);
            draw_text(&mut img, 0, 0, t, 1, [255, 255, 255]);
            lit(&img, [255, 255, 255])
        };
        assert_ne!(draw("cam0"), draw("CAM0"));
        assert_ne!(draw("a"), draw("A"));
        assert_eq!(draw("é"), draw("?"));
        assert!(!draw("x").is_empty());
    }

    #[test]
    fn text_lands_where_measured() {
        let mut img = RgbImage::new(60, 30);
        draw_text(&mut img, 2, 3, "Ig", 2, [255, 0, 0]);
        assert_eq!(text_width("Ig", 2), 24);
        assert_eq!(text_height(2), 20);
        let px = lit(&img, [255, 0, 0]);
        let (x0, x1) = (
            px.iter().map(|p| p.0).min().unwrap(),
            px.iter().map(|p| p.0).max().unwrap(),
        );
        let (y0, y1) = (
            px.iter().map(|p| p.1).min().unwrap(),
            px.iter().map(|p| p.1).max().unwrap(),
        );
        // Inside the measured box, and filling most of it.
        assert!(
            x0 >= 2 && x1 < 2 + 24 && y0 >= 3 && y1 < 3 + 20,
            "{x0} {x1} {y0} {y1}"
        );
        assert!(x1 - x0 >= 14 && y1 - y0 >= 14, "{x0} {x1} {y0} {y1}");
        // Every lit square is a whole 2×2 block.
        assert_eq!(px.len() % 4, 0);
    }
}
