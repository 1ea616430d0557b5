//! Reconstruction of objects the robot may hide: pseudo-obstacle pixels from epipolar regions.

mod depth;
mod fast;
pub(crate) mod oracle;
mod region;

pub use depth::DepthMap;
pub use fast::Reconstructor;
pub use region::{
    COARSE, RegionScratch, RegionSource, coarse_mask, frustum_points, region_hits, region_hits_with,
};
