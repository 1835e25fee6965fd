//! An environment map: radiance arriving from infinitely far away, from a latitude-longitude
//! (equirectangular) image, as Mitsuba 3's `envmap` emitter defines it (src/emitters/envmap.cpp
//! in Mitsuba 3.9.1), importance-sampled by a piecewise-constant distribution over the image
//! with the sin θ Jacobian (pbrt-v3 §14.2.4 `InfiniteAreaLight`, pbrt-v4 §12.5.2).
//!
//! Mitsuba's conventions, in the map's local frame (`to_world` turns it into the world):
//! - texture coordinates (u, v) ∈ [0, 1)² give φ = 2πu, θ = πv and the direction
//!   (sin φ sin θ, cos θ, −cos φ sin θ) ([`uv_to_direction`]): +y is up (v = 0, the image's
//!   top row), u = 0 looks along −z and u grows towards +x;
//! - the radiance is the bilinear interpolation of texels placed at u = (x + ½)/W,
//!   v = y/(H − 1) (so the first and last rows lie on the poles), wrapping in u
//!   ([`EnvironmentMap::radiance_at_uv`]).
//!
//! The sampling distribution has one cell per bilinear patch: cell (i, j) spans
//! s = u − ½/W ∈ [i/W, (i+1)/W) (mod 1) and v ∈ [j/(H−1), (j+1)/(H−1)), with weight the
//! luminance of the patch's mean (its four corner texels' mean, which is the patch's integral
//! over uv per unit area) times sin θ at the cell's centre. A cell weighs zero only where the
//! whole patch is black, so every direction with radiance has a positive density. The density
//! per steradian of a direction at (u, v) is p_uv / (2π² sin θ) (the equirectangular map's
//! Jacobian: dω = 2π² sin θ du dv).

use core::f32::consts::PI;
use glam::{Mat3, Vec2, Vec3};
use radiant_sampling::piecewise::PiecewiseConstant2D;

/// Why an image cannot be an environment map.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvironmentError {
    /// Narrower than 2 or lower than 3 texels (Mitsuba's limit), or with a pixel count that
    /// does not match.
    TooSmall {
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
    },
    /// A texel is not finite and ≥ 0 per channel (after scaling).
    BadTexel {
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// Its value.
        value: Vec3,
    },
    /// Every texel is black.
    Black,
    /// `scale` is not finite and > 0.
    BadScale(f32),
}

impl core::fmt::Display for EnvironmentError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::TooSmall { width, height } => write!(
                f,
                "the environment map is {width} × {height} pixels; it must be at least 2 × 3"
            ),
            Self::BadTexel { x, y, value } => write!(
                f,
                "pixel ({x}, {y}) is {value}; environment map radiance must be finite and ≥ 0"
            ),
            Self::Black => write!(f, "the environment map is black everywhere"),
            Self::BadScale(s) => write!(f, "`scale` must be finite and > 0, got {s}"),
        }
    }
}

/// An environment map.
///
/// Invariants: `texels` holds `width` × `height` RGB radiances (W·sr⁻¹·m⁻², the file's values
/// times `scale`), row-major from the top row (v = 0, the +y pole of the local frame), each
/// finite and ≥ 0, not all zero; width ≥ 2, height ≥ 3; `to_world` is orthogonal (a rotation,
/// possibly with a mirror) and `to_local` its inverse (transpose); `distribution` has
/// `width` × (`height` − 1) cells as the module describes, densities per unit uv area.
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    /// Texels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Radiance per texel (row-major).
    pub texels: Vec<Vec3>,
    /// Local-to-world rotation.
    pub to_world: Mat3,
    /// World-to-local rotation.
    pub to_local: Mat3,
    distribution: PiecewiseConstant2D,
}

/// A direction sampled from an environment map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentSample {
    /// Unit direction towards the environment (world).
    pub wi: Vec3,
    /// Radiance arriving from `wi` (W·sr⁻¹·m⁻²).
    pub radiance: Vec3,
    /// Density of `wi` per steradian.
    pub pdf: f32,
}

/// Mitsuba's luminance of linear sRGB (Rec. 709 Y), the weight of the sampling distribution.
#[inline(always)]
pub fn luminance(c: Vec3) -> f32 {
    0.212_671 * c.x + 0.715_160 * c.y + 0.072_169 * c.z
}

/// The local direction of texture coordinates `uv` (Mitsuba 3 `EnvironmentMapEmitter::
/// uv_to_direction`): φ = 2πu, θ = πv, (sin φ sin θ, cos θ, −cos φ sin θ), and sin θ.
#[inline]
pub fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
    let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
    let (sin_phi, cos_phi) = (2.0 * PI * uv.x).sin_cos();
    (
        Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta),
        sin_theta,
    )
}

/// The texture coordinates of local unit direction `d` (the inverse of [`uv_to_direction`],
/// Mitsuba's `direction_to_uv`): u = atan2(x, −z)/2π wrapped into [0, 1), v = acos(y)/π.
#[inline]
pub fn direction_to_uv(d: Vec3) -> Vec2 {
    let u = d.x.atan2(-d.z) * (0.5 / PI);
    Vec2::new(u - u.floor(), d.y.clamp(-1.0, 1.0).acos() * (1.0 / PI))
}

/// The density per steradian of a direction whose uv density is `pdf_uv` at polar angle θ
/// with sine `sin_theta`: p_uv / (2π² sin θ) (dω = 2π² sin θ du dv); 0 at the poles.
#[inline]
pub fn uv_pdf_to_solid_angle(pdf_uv: f32, sin_theta: f32) -> f32 {
    if sin_theta > 0.0 {
        pdf_uv / (2.0 * PI * PI * sin_theta)
    } else {
        0.0
    }
}

impl EnvironmentMap {
    /// The map of `pixels` (`width` × `height`, row-major from the top), each times `scale`,
    /// turned into the world by the orthogonal `to_world`.
    pub fn new(
        width: usize,
        height: usize,
        pixels: &[Vec3],
        scale: f32,
        to_world: Mat3,
    ) -> Result<Self, EnvironmentError> {
        if width < 2 || height < 3 || pixels.len() != width * height {
            return Err(EnvironmentError::TooSmall { width, height });
        }
        if !(scale.is_finite() && scale > 0.0) {
            return Err(EnvironmentError::BadScale(scale));
        }
        let mut texels = Vec::with_capacity(pixels.len());
        for (i, &p) in pixels.iter().enumerate() {
            let value = p * scale;
            if !(value.is_finite() && value.min_element() >= 0.0) {
                return Err(EnvironmentError::BadTexel {
                    x: i % width,
                    y: i / width,
                    value: p,
                });
            }
            texels.push(value);
        }
        let rows = height - 1;
        let mut weights = Vec::with_capacity(width * rows);
        for j in 0..rows {
            let sin_theta = (PI * (j as f32 + 0.5) / rows as f32).sin();
            for i in 0..width {
                weights.push(luminance(patch_mean(&texels, width, i, j)) * sin_theta);
            }
        }
        let distribution =
            PiecewiseConstant2D::new(&weights, width).map_err(|_| EnvironmentError::Black)?;
        Ok(Self {
            width,
            height,
            texels,
            to_world,
            to_local: to_world.transpose(),
            distribution,
        })
    }

    /// The radiance at texture coordinates `uv`: the bilinear interpolation of the texels
    /// (Mitsuba's `eval_spectrum`: u shifted by half a texel and wrapped, v scaled by H − 1).
    #[inline]
    pub fn radiance_at_uv(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width, self.height);
        let s = uv.x - 0.5 / w as f32;
        let fx = (s - s.floor()) * w as f32;
        let fy = uv.y.clamp(0.0, 1.0) * (h - 1) as f32;
        let x0 = (fx as usize).min(w - 1);
        let y0 = (fy as usize).min(h - 2);
        let (wx, wy) = (fx - x0 as f32, fy - y0 as f32);
        let x1 = if x0 + 1 == w { 0 } else { x0 + 1 };
        let t = |x: usize, y: usize| self.texels[y * w + x];
        let top = t(x0, y0) * (1.0 - wx) + t(x1, y0) * wx;
        let bottom = t(x0, y0 + 1) * (1.0 - wx) + t(x1, y0 + 1) * wx;
        top * (1.0 - wy) + bottom * wy
    }

    /// The radiance arriving from unit world direction `w` (from the point towards the
    /// environment).
    #[inline]
    pub fn radiance(&self, w: Vec3) -> Vec3 {
        self.radiance_at_uv(direction_to_uv(self.to_local * w))
    }

    /// A direction from uniform `u`: a cell by the distribution, a point uniform in it, its
    /// direction and density per steradian p_uv / (2π² sin θ); `None` at a pole (sin θ = 0).
    #[inline]
    pub fn sample(&self, u: Vec2) -> Option<EnvironmentSample> {
        let (s, pdf_uv) = self.distribution.sample(u);
        let uv = Vec2::new(s.x + 0.5 / self.width as f32, s.y);
        let (local, sin_theta) = uv_to_direction(uv);
        let pdf = uv_pdf_to_solid_angle(pdf_uv, sin_theta);
        (pdf > 0.0 && pdf.is_finite()).then(|| EnvironmentSample {
            wi: self.to_world * local,
            radiance: self.radiance_at_uv(uv),
            pdf,
        })
    }

    /// The density per steradian with which [`Self::sample`] returns unit world direction `w`.
    #[inline]
    pub fn pdf(&self, w: Vec3) -> f32 {
        let local = self.to_local * w;
        let uv = direction_to_uv(local);
        let s = uv.x - 0.5 / self.width as f32;
        let sin_theta = (local.x * local.x + local.z * local.z).sqrt();
        let pdf_uv = self.distribution.pdf(Vec2::new(s - s.floor(), uv.y));
        uv_pdf_to_solid_angle(pdf_uv, sin_theta)
    }

    /// ∫ mean(L) dω over the sphere (W·m⁻²·sr⁻¹·sr, the channel mean of the area lights' power
    /// rule), by the cells: each patch's mean times the cell's solid angle
    /// (2π/W)·(cos θ₀ − cos θ₁). The light table's power is π r² times this (pbrt-v4
    /// `ImageInfiniteLight::Phi`: what crosses the scene's disc of radius r).
    pub fn mean_radiance_integral(&self) -> f64 {
        let rows = self.height - 1;
        let mut total = 0.0f64;
        for j in 0..rows {
            let t0 = core::f64::consts::PI * j as f64 / rows as f64;
            let t1 = core::f64::consts::PI * (j + 1) as f64 / rows as f64;
            let omega = core::f64::consts::TAU / self.width as f64 * (t0.cos() - t1.cos());
            for i in 0..self.width {
                let m = patch_mean(&self.texels, self.width, i, j);
                total += (m.element_sum() / 3.0) as f64 * omega;
            }
        }
        total
    }
}

/// The mean of the four texels at the corners of bilinear patch (i, j): texels (i, j),
/// (i+1, j), (i, j+1), (i+1, j+1), the column wrapping.
fn patch_mean(texels: &[Vec3], width: usize, i: usize, j: usize) -> Vec3 {
    let i1 = (i + 1) % width;
    let t = |x: usize, y: usize| texels[y * width + x];
    0.25 * (t(i, j) + t(i1, j) + t(i, j + 1) + t(i1, j + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_sampling::testing::{ChiSquareTest, SphereDomain};

    /// A 16 × 9 map with a dim gradient and a bright 2 × 2 spot, turned by a rotation.
    fn spot_map() -> EnvironmentMap {
        let (w, h) = (16, 9);
        let mut pixels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let base = Vec3::new(0.2 + 0.1 * y as f32, 0.3, 0.1 + 0.05 * x as f32);
                let spot = (3..5).contains(&y) && (10..12).contains(&x);
                pixels.push(if spot { Vec3::splat(50.0) } else { base });
            }
        }
        let rotation = Mat3::from_rotation_y(0.7) * Mat3::from_rotation_x(0.3);
        EnvironmentMap::new(w, h, &pixels, 1.0, rotation).unwrap()
    }

    #[test]
    fn uv_and_direction_are_mitsubas_and_invert_each_other() {
        // u = 0: −z; u = 1/4: +x; v = 0: +y.
        let (d, _) = uv_to_direction(Vec2::new(0.0, 0.5));
        assert!((d - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6, "{d}");
        let (d, _) = uv_to_direction(Vec2::new(0.25, 0.5));
        assert!((d - Vec3::X).length() < 1e-6, "{d}");
        let (d, _) = uv_to_direction(Vec2::new(0.3, 0.0));
        assert!((d - Vec3::Y).length() < 1e-6, "{d}");
        for uv in [
            Vec2::new(0.1, 0.2),
            Vec2::new(0.7, 0.9),
            Vec2::new(0.55, 0.5),
        ] {
            let back = direction_to_uv(uv_to_direction(uv).0);
            assert!((back - uv).length() < 1e-5, "{uv} → {back}");
        }
    }

    #[test]
    fn lookup_hits_texels_at_their_centres_and_wraps() {
        let pixels: Vec<Vec3> = (0..12).map(|i| Vec3::splat(i as f32)).collect();
        let m = EnvironmentMap::new(4, 3, &pixels, 2.0, Mat3::IDENTITY).unwrap();
        // Texel (1, 1) sits at u = 1.5/4, v = 1/2.
        assert_eq!(
            m.radiance_at_uv(Vec2::new(1.5 / 4.0, 0.5)),
            Vec3::splat(10.0)
        );
        // Halfway between the last column and the first (wrapping): (3 + 0)/2 in row 0.
        let wrap = m.radiance_at_uv(Vec2::new(0.0, 0.0));
        assert!((wrap - Vec3::splat(3.0)).length() < 1e-5, "{wrap}");
    }

    #[test]
    fn bad_maps_are_refused() {
        let ok = vec![Vec3::ONE; 6];
        assert!(matches!(
            EnvironmentMap::new(2, 2, &ok[..4], 1.0, Mat3::IDENTITY),
            Err(EnvironmentError::TooSmall { .. })
        ));
        let mut bad = ok.clone();
        bad[4] = Vec3::new(1.0, f32::NAN, 0.0);
        assert!(matches!(
            EnvironmentMap::new(2, 3, &bad, 1.0, Mat3::IDENTITY),
            Err(EnvironmentError::BadTexel { x: 0, y: 2, .. })
        ));
        bad[4] = Vec3::new(1.0, -1.0, 0.0);
        assert!(EnvironmentMap::new(2, 3, &bad, 1.0, Mat3::IDENTITY).is_err());
        bad[4] = Vec3::new(f32::INFINITY, 1.0, 0.0);
        assert!(EnvironmentMap::new(2, 3, &bad, 1.0, Mat3::IDENTITY).is_err());
        assert_eq!(
            EnvironmentMap::new(2, 3, &[Vec3::ZERO; 6], 1.0, Mat3::IDENTITY).unwrap_err(),
            EnvironmentError::Black
        );
        assert!(EnvironmentMap::new(2, 3, &ok, f32::NAN, Mat3::IDENTITY).is_err());
    }

    #[test]
    fn sampled_radiance_and_density_are_the_lookups() {
        let m = spot_map();
        for k in 0..200 {
            let u = Vec2::new((k as f32 * 0.618_034) % 1.0, (k as f32 + 0.5) / 200.0);
            let Some(s) = m.sample(u) else { continue };
            assert!((s.wi.length() - 1.0).abs() < 1e-5);
            let pdf = m.pdf(s.wi);
            assert!((pdf - s.pdf).abs() <= 1e-3 * s.pdf, "{pdf} vs {}", s.pdf);
            let l = m.radiance(s.wi);
            assert!(
                (l - s.radiance).length() <= 1e-3 * (1.0 + l.length()),
                "{l} {s:?}"
            );
        }
    }

    /// The directions' frequencies against `pdf` (χ² over the sphere), and against the pdf
    /// without its 1/sin θ Jacobian (renormalised numerically by the test): rejected.
    #[test]
    fn sampled_directions_follow_the_density_chi2() {
        let m = spot_map();
        let test = ChiSquareTest::new(SphereDomain)
            .with_resolution([48, 24])
            .with_samples(1_000_000)
            .with_quadrature_splits(4)
            .with_quadrature_tolerance(1e-4);
        let sample = |u: Vec2| m.sample(u).map(|s| s.wi);
        let ok = test.run(sample, |w| m.pdf(w) as f64);
        assert!(ok.passes(0.01, 2), "{ok}");
        assert!((ok.pdf_integral - 1.0).abs() < 2e-3, "{ok}");
        // Without the Jacobian: p_uv / 2π², renormalised over the sphere so that only its shape
        // is wrong.
        let no_jacobian = |w: Vec3| {
            let local = m.to_local * w;
            let sin_theta = (local.x * local.x + local.z * local.z).sqrt();
            m.pdf(w) as f64 * sin_theta as f64
        };
        let norm = test.run(sample, no_jacobian).pdf_integral;
        let bad = test.run(sample, |w| no_jacobian(w) / norm);
        assert!(!bad.passes(0.01, 2), "{bad}");
    }

    #[test]
    fn mean_radiance_integral_of_a_constant_map_is_4_pi_l() {
        let m = EnvironmentMap::new(8, 5, &[Vec3::new(1.0, 2.0, 3.0); 40], 0.5, Mat3::IDENTITY)
            .unwrap();
        let want = 4.0 * core::f64::consts::PI * 1.0;
        assert!(
            (m.mean_radiance_integral() - want).abs() < 1e-5,
            "{}",
            m.mean_radiance_integral()
        );
    }
}
