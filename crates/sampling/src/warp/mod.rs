//! Warps from the unit square [0,1)² to sampling domains, each with its density and, where one
//! exists, its inverse.
//!
//! Conventions shared by every warp:
//! - `u` lies in [0,1)²; values at 0 and at 1 − ε still give finite results.
//! - Directions are unit vectors in the local frame, with +z the pole (the normal).
//! - Every pdf names its measure: per steradian (solid angle), per unit area, or discrete.
//! - An inverse maps a point of the domain back to the `u` that produces it.

mod concentric_disk;
mod cosine_hemisphere;
mod quarter_sin_cos;
mod spherical;
mod spherical_triangle;
mod uniform_cone;
mod uniform_hemisphere;
mod uniform_sphere;
mod uniform_triangle;

pub use concentric_disk::{concentric_disk_pdf, invert_concentric_disk, sample_concentric_disk};
pub use cosine_hemisphere::{
    cosine_hemisphere_pdf, invert_cosine_hemisphere, sample_cosine_hemisphere,
};
pub use quarter_sin_cos::quarter_sin_cos;
pub use spherical::{phi_to_unit, spherical_direction};
pub use spherical_triangle::{
    MAX_SPHERICAL_SAMPLE_AREA, MIN_SPHERICAL_SAMPLE_AREA, prefers_solid_angle,
    sample_spherical_triangle, spherical_triangle_barycentrics, spherical_triangle_pdf,
    spherical_triangle_solid_angle,
};
pub use uniform_cone::{invert_uniform_cone, sample_uniform_cone, uniform_cone_pdf};
pub use uniform_hemisphere::{
    invert_uniform_hemisphere, sample_uniform_hemisphere, uniform_hemisphere_pdf,
};
pub use uniform_sphere::{invert_uniform_sphere, sample_uniform_sphere, uniform_sphere_pdf};
pub use uniform_triangle::{
    invert_uniform_triangle, sample_triangle_point, sample_uniform_triangle, uniform_triangle_pdf,
};

#[cfg(test)]
mod tests;
