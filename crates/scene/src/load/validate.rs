//! Value checks shared by the loaders; each returns the reason for a person to read.

use glam::Vec3;

/// Radiance must be finite and non-negative in every channel.
pub fn check_radiance(le: Vec3) -> Result<(), String> {
    if le.is_finite() && le.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(format!(
            "radiance must be finite and ≥ 0 in every channel, got {le}"
        ))
    }
}

/// A reflectance must lie in [0, 1] in every channel (more would create energy).
pub fn check_reflectance(rho: Vec3) -> Result<(), String> {
    if rho.is_finite() && rho.min_element() >= 0.0 && rho.max_element() <= 1.0 {
        Ok(())
    } else {
        Err(format!(
            "reflectance must lie in [0, 1] in every channel, got {rho}"
        ))
    }
}
