//! The renderer: synthetic camera frames of a 3-D scene, the same camera model as the checker.

mod tessellate;
mod zbuffer;

pub use tessellate::tessellate;
pub use zbuffer::{Canvas, Lens, RenderObject, add_noise, render_view};

#[cfg(test)]
mod tests;
