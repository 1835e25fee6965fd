//! The dielectric coating of Mitsuba 3's `plastic` and `roughplastic`: the unpolarised Fresnel
//! reflectance of a dielectric interface, its cosine-weighted hemispherical average (the
//! "diffuse Fresnel reflectance" F_dr), and, for rough coatings, the tabulated transmittance
//! and internal reflectance of the microfacet interface.

mod fresnel;
mod gauss_legendre;
mod rough_table;

#[cfg(test)]
mod tests;

pub use fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
pub use rough_table::{ROUGH_TABLE_RES, RoughCoatingTable};

/// The smallest relative IOR η = int_ior/ext_ior a plastic accepts (exclusive): the coating
/// must be optically denser than the outside.
pub const MIN_PLASTIC_ETA: f32 = 1.0;
/// The largest relative IOR a plastic accepts (diamond, 2.419, is the densest named IOR; past
/// 10 the coating's internal reflectance is within 1% of 1 and the diffuse lobe's scale
/// 1/(1 − F_int) ill-conditioned).
pub const MAX_PLASTIC_ETA: f32 = 10.0;

/// Checks a plastic's relative IOR η = int_ior/ext_ior from a scene file.
pub fn validate_plastic_eta(eta: f32) -> Result<f32, String> {
    if eta > MIN_PLASTIC_ETA && eta <= MAX_PLASTIC_ETA {
        Ok(eta)
    } else {
        Err(format!(
            "the relative index of refraction int_ior/ext_ior must lie in ({MIN_PLASTIC_ETA}, \
             {MAX_PLASTIC_ETA}], got {eta}"
        ))
    }
}
