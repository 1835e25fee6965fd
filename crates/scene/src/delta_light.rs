//! Delta lights: the point, spot and directional emitters of Mitsuba 3 (and pbrt-v4's
//! `PointLight`, `SpotLight`, `DistantLight`). They have no area, so no ray can hit one: they
//! are reached only by next-event estimation, which finds the one point or direction each
//! illuminates a shading point from (a discrete measure: pdf = the light's pick probability).
//!
//! Units: a point or spot light's `intensity` I is radiant intensity (W/sr, RGB); a
//! directional light's `irradiance` E is the irradiance (W/m², RGB) on a surface facing it.

use core::f32::consts::PI;
use glam::{Mat3, Vec3};

/// One delta light.
///
/// Invariants: `intensity` / `irradiance` finite, ≥ 0 per channel and not all zero; `direction`
/// of a directional light is a unit vector (the way its light travels); a spot's `to_local`
/// is invertible and maps world vectors into the spot's frame, whose +z is the beam axis;
/// 0 ≤ `beam` ≤ `cutoff`, 0 < `cutoff` ≤ π/2 (radians), `cos_cutoff` = cos(`cutoff`),
/// `cos_beam` = cos(`beam`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DeltaLight {
    /// Emits `intensity` (W/sr) uniformly in all directions from `position` (world).
    Point {
        /// Position (world).
        position: Vec3,
        /// Radiant intensity I (W/sr, RGB).
        intensity: Vec3,
    },
    /// Emits `intensity` (W/sr) times [`spot_falloff`] from `position` around its +z axis.
    Spot {
        /// Position (world).
        position: Vec3,
        /// World-to-light linear map (the inverse of `to_world`'s 3×3 part).
        to_local: Mat3,
        /// Radiant intensity I on the axis (W/sr, RGB).
        intensity: Vec3,
        /// Cutoff angle (radians): black beyond it.
        cutoff: f32,
        /// Beam width (radians): full intensity within it.
        beam: f32,
        /// cos(`cutoff`).
        cos_cutoff: f32,
        /// cos(`beam`).
        cos_beam: f32,
    },
    /// Light arriving from infinitely far along `direction`, irradiance `irradiance` (W/m²)
    /// on a surface perpendicular to it.
    Directional {
        /// Unit direction the light travels in (world).
        direction: Vec3,
        /// Irradiance E (W/m², RGB).
        irradiance: Vec3,
    },
}

impl DeltaLight {
    /// A spot light at `position` with world-to-light map `to_local`, axis intensity
    /// `intensity`, cutoff and beam angles in radians (0 ≤ beam ≤ cutoff, 0 < cutoff ≤ π/2,
    /// checked by the loader).
    pub fn spot(position: Vec3, to_local: Mat3, intensity: Vec3, cutoff: f32, beam: f32) -> Self {
        Self::Spot {
            position,
            to_local,
            intensity,
            cutoff,
            beam,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam.cos(),
        }
    }

    /// Emitted power Φ (W) of the mean of the RGB channels (the channel rule of the area
    /// lights' Φ = π·A·mean(Le)), for the pick-by-power table:
    /// - point: 4π·mean(I) (pbrt-v4 `PointLight::Phi`);
    /// - spot: 2π·mean(I)·(1 − cos((cutoff + beam)/2)) (pbrt-v4 `SpotLight::Phi`: the cone to
    ///   the middle of the falloff);
    /// - directional: π·r²·mean(E) with r = `scene_radius`, the radius of the scene's bounding
    ///   sphere (pbrt-v4 `DistantLight::Phi`: what crosses the scene's disc).
    pub fn power(&self, scene_radius: f32) -> f32 {
        match *self {
            Self::Point { intensity, .. } => 4.0 * PI * mean(intensity),
            Self::Spot {
                intensity,
                cutoff,
                beam,
                ..
            } => {
                // 1 − cos x as 2·sin²(x/2): no cancellation for narrow cones.
                let half = 0.25 * (cutoff + beam);
                2.0 * PI * mean(intensity) * (2.0 * half.sin() * half.sin())
            }
            Self::Directional { irradiance, .. } => {
                PI * scene_radius * scene_radius * mean(irradiance)
            }
        }
    }
}

/// The mean of the three channels.
#[inline(always)]
fn mean(c: Vec3) -> f32 {
    c.element_sum() / 3.0
}

/// The spot light's falloff towards `local` (a vector in the spot's frame, any length), in
/// [0, 1]: 1 within the beam (cosθ ≥ cos(beam)), 0 beyond the cutoff (cosθ ≤ cos(cutoff)),
/// and between them the linear ramp in angle (cutoff − θ)/(cutoff − beam) of Mitsuba 3's
/// `SpotLight::falloff_curve` (src/emitters/spot.cpp), θ the angle to the +z axis.
#[inline]
pub fn spot_falloff(local: Vec3, cutoff: f32, beam: f32, cos_cutoff: f32, cos_beam: f32) -> f32 {
    let cos_theta = local.normalize_or_zero().z;
    if !(cos_theta > cos_cutoff) {
        0.0
    } else if cos_theta >= cos_beam {
        1.0
    } else {
        ((cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (cutoff - beam)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot(cutoff_deg: f32, beam_deg: f32) -> DeltaLight {
        DeltaLight::spot(
            Vec3::ZERO,
            Mat3::IDENTITY,
            Vec3::new(1.0, 2.0, 3.0),
            cutoff_deg.to_radians(),
            beam_deg.to_radians(),
        )
    }

    #[test]
    fn falloff_is_one_in_the_beam_zero_past_the_cutoff_and_linear_in_angle_between() {
        let DeltaLight::Spot {
            cutoff,
            beam,
            cos_cutoff,
            cos_beam,
            ..
        } = spot(20.0, 15.0)
        else {
            unreachable!()
        };
        let at = |deg: f32| {
            let t = deg.to_radians();
            spot_falloff(
                Vec3::new(t.sin(), 0.0, t.cos()) * 3.0,
                cutoff,
                beam,
                cos_cutoff,
                cos_beam,
            )
        };
        assert_eq!(at(0.0), 1.0);
        assert_eq!(at(14.9), 1.0);
        assert_eq!(at(20.1), 0.0);
        assert_eq!(at(120.0), 0.0);
        // Halfway through the ramp: one half (a smoothstep would give the same here, so also
        // a quarter of the way: linear 3/4, smoothstep 27/32).
        assert!((at(17.5) - 0.5).abs() < 1e-4, "{}", at(17.5));
        assert!((at(16.25) - 0.75).abs() < 1e-4, "{}", at(16.25));
        assert_eq!(
            spot_falloff(Vec3::ZERO, cutoff, beam, cos_cutoff, cos_beam),
            0.0
        );
    }

    #[test]
    fn power_is_pbrts() {
        let pi = core::f32::consts::PI;
        let point = DeltaLight::Point {
            position: Vec3::ZERO,
            intensity: Vec3::new(1.0, 2.0, 3.0),
        };
        assert!((point.power(5.0) - 8.0 * pi).abs() < 1e-5);
        let s = spot(20.0, 10.0);
        let want = 2.0 * pi * 2.0 * (1.0 - 15f32.to_radians().cos());
        assert!((s.power(5.0) - want).abs() < 1e-6 * want.max(1.0));
        let d = DeltaLight::Directional {
            direction: -Vec3::Y,
            irradiance: Vec3::splat(2.0),
        };
        assert!((d.power(3.0) - pi * 9.0 * 2.0).abs() < 1e-4);
    }
}
