//! Drawing masks into images: dimming, solid and blended fills, outlines, rectangles, and the
//! palette every picture uses.

use argus_checker::mask::Mask;
use image::{Rgb, RgbImage};

/// Obstacle pixels O (blue, as in the paper's Figure 3).
pub const OBSTACLE: [u8; 3] = [40, 110, 255];
/// Pseudo-obstacle pixels P (orange, as in the paper's Figure 3).
pub const PSEUDO: [u8; 3] = [255, 150, 0];
/// Intersections of a generated robot image with O ∪ P (or with what a camera cannot vouch
/// for).
pub const INTERSECTION: [u8; 3] = [230, 20, 20];
/// Outline of the current robot image R.
pub const CURRENT_ROBOT: [u8; 3] = [255, 255, 255];
/// Outline of a generated robot image of a configuration reported free.
pub const FREE: [u8; 3] = [60, 230, 90];
/// Outline of a generated robot image of a configuration in collision.
pub const COLLISION: [u8; 3] = [255, 60, 220];
/// The image of the θ-hull: what argus believes may be occupied (teal).
pub const HULL: [u8; 3] = [0, 170, 160];
/// Pixels a camera cannot vouch for (no source after rectification, noise-suppressed).
pub const UNSEEN: [u8; 3] = [70, 0, 70];
/// The unseen colour for text and legend marks on the dark paper (lighter than [`UNSEEN`],
/// which is a tint on dimmed frames).
pub const UNSEEN_TEXT: [u8; 3] = [200, 120, 200];
/// Background of montages and views.
pub const PAPER: [u8; 3] = [24, 24, 28];
/// Text on montages and views.
pub const INK: [u8; 3] = [235, 235, 235];

/// How much of the frame's brightness a dimmed frame keeps.
pub const DIM: f32 = 0.4;

/// The frame at [`DIM`] of its brightness.
pub fn dim(frame: &RgbImage) -> RgbImage {
    let mut out = frame.clone();
    for p in out.pixels_mut() {
        for c in p.0.iter_mut() {
            *c = (*c as f32 * DIM).round() as u8;
        }
    }
    out
}

/// Sets every pixel of `mask` to `color` (mask and image of the same size; extra pixels of
/// either are ignored).
pub fn fill(img: &mut RgbImage, mask: &Mask, color: [u8; 3]) {
    for (x, y) in mask.iter_ones() {
        if x < img.width() && y < img.height() {
            img.put_pixel(x, y, Rgb(color));
        }
    }
}

/// Blends `color` over every pixel of `mask` with opacity `alpha` in `[0, 1]`.
pub fn blend(img: &mut RgbImage, mask: &Mask, color: [u8; 3], alpha: f32) {
    let a = alpha.clamp(0.0, 1.0);
    for (x, y) in mask.iter_ones() {
        if x < img.width() && y < img.height() {
            let p = img.get_pixel_mut(x, y);
            for (c, t) in p.0.iter_mut().zip(color) {
                *c = (*c as f32 * (1.0 - a) + t as f32 * a).round() as u8;
            }
        }
    }
}

/// The outline of `mask`: its pixels with an 8-neighbour outside it (or on the image border).
pub fn outline(mask: &Mask) -> Mask {
    let mut o = mask.clone();
    o.and_not_assign(&mask.erode_square(1));
    o
}

/// Fills the rectangle `[x, x + w) × [y, y + h)`, clipped to the image.
pub fn rect(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32, color: [u8; 3]) {
    for yy in y..(y + h).min(img.height()) {
        for xx in x..(x + w).min(img.width()) {
            img.put_pixel(xx, yy, Rgb(color));
        }
    }
}

/// Copies `src` into `dst` with its top-left corner at `(x, y)`, clipped.
pub fn blit(dst: &mut RgbImage, src: &RgbImage, x: u32, y: u32) {
    for (sx, sy, p) in src.enumerate_pixels() {
        let (dx, dy) = (x + sx, y + sy);
        if dx < dst.width() && dy < dst.height() {
            dst.put_pixel(dx, dy, *p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outline_is_the_border_of_a_block() {
        let mut m = Mask::new(10, 10);
        for y in 2..7 {
            m.set_span(y, 3, 7);
        }
        m.update_bbox();
        let o = outline(&m);
        assert_eq!(o.count(), 25 - 9);
        assert!(o.get(3, 2) && o.get(7, 6) && !o.get(5, 4));
        // On the image border the mask's own edge is outline.
        assert_eq!(outline(&Mask::full(4, 4)).count(), 12);
    }

    #[test]
    fn fills_blends_and_dims() {
        let mut img = RgbImage::from_pixel(4, 4, Rgb([200, 100, 0]));
        let d = dim(&img);
        assert_eq!(d.get_pixel(0, 0).0, [80, 40, 0]);
        let mut m = Mask::new(4, 4);
        m.set(1, 1, true);
        m.set(2, 2, true);
        m.update_bbox();
        fill(&mut img, &m, OBSTACLE);
        assert_eq!(img.get_pixel(1, 1).0, OBSTACLE);
        assert_eq!(img.get_pixel(0, 0).0, [200, 100, 0]);
        blend(&mut img, &m, [0, 0, 0], 0.5);
        assert_eq!(img.get_pixel(2, 2).0, [20, 55, 128]);
    }
}
