//! The light table: one entry per emissive shape, with power for selection and area for
//! choosing triangles inside it.

use crate::mesh::TriangleMesh;
use crate::render_defaults::LightSelection;
use core::f32::consts::PI;
use glam::{Vec2, Vec3};
use radiant_sampling::discrete::DiscreteDistribution;
use radiant_sampling::warp::sample_triangle_point;

/// Diffuse area lights, one row per emissive shape.
///
/// Invariants: every column has one entry per light; `radiance` Le is RGB radiance
/// (W·sr⁻¹·m⁻²), finite, non-negative and not all zero; `area` (world units²) is positive;
/// `power` Φ = π·A·mean(Le), doubled when two-sided (W); `triangles[l]` is a distribution over
/// the shape's triangles (offsets from its first triangle) proportional to area.
#[derive(Clone, Debug, Default)]
pub struct LightTable {
    /// The emissive shape.
    pub shape: Vec<u32>,
    /// First triangle of the shape in the scene mesh.
    pub first_triangle: Vec<u32>,
    /// Emitted radiance Le.
    pub radiance: Vec<Vec3>,
    /// Whether the light emits from both faces (else only the counter-clockwise front).
    pub two_sided: Vec<bool>,
    /// Total area of the shape.
    pub area: Vec<f32>,
    /// Emitted power Φ.
    pub power: Vec<f32>,
    triangles: Vec<DiscreteDistribution>,
    by_power: Option<DiscreteDistribution>,
}

/// A point sampled on a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightPoint {
    /// Position (world).
    pub p: Vec3,
    /// Unit geometric normal of the sampled triangle (its front side).
    pub n: Vec3,
    /// The triangle, in the scene mesh.
    pub triangle: u32,
    /// Density of the point per unit area over the light's whole surface: 1/A (it does not
    /// include the light's selection probability).
    pub pdf_area: f32,
}

/// Why a light cannot be added.
#[derive(Clone, Debug, PartialEq)]
pub enum LightError {
    /// The emissive shape has zero total area.
    ZeroArea,
    /// The area or power is not finite.
    NonFinite,
}

impl LightError {
    /// What is wrong with the shape, as the rest of a sentence that names it.
    pub fn reason(&self) -> &'static str {
        match self {
            Self::ZeroArea => "has zero area",
            Self::NonFinite => "has an area or power that is not finite",
        }
    }
}

impl LightTable {
    /// Add emissive `shape`, whose triangles are `first .. first + count` of `mesh`.
    pub fn push(
        &mut self,
        mesh: &TriangleMesh,
        shape: u32,
        (first, count): (u32, u32),
        radiance: Vec3,
        two_sided: bool,
    ) -> Result<u32, LightError> {
        let areas: Vec<f64> = (first..first + count)
            .map(|t| mesh.area(t as usize) as f64)
            .collect();
        let area: f64 = areas.iter().sum();
        if !area.is_finite() {
            return Err(LightError::NonFinite);
        }
        let triangles = DiscreteDistribution::new(&areas).map_err(|_| LightError::ZeroArea)?;
        let sides = if two_sided { 2.0 } else { 1.0 };
        let power = sides * PI * area as f32 * radiance.element_sum() / 3.0;
        if !power.is_finite() {
            return Err(LightError::NonFinite);
        }
        self.shape.push(shape);
        self.first_triangle.push(first);
        self.radiance.push(radiance);
        self.two_sided.push(two_sided);
        self.area.push(area as f32);
        self.power.push(power);
        self.triangles.push(triangles);
        self.by_power = None;
        Ok((self.shape.len() - 1) as u32)
    }

    /// Build the selection-by-power table once every light is in; until then power selection
    /// finds nothing.
    pub fn finish(&mut self) {
        let weights: Vec<f64> = self.power.iter().map(|&p| p as f64).collect();
        self.by_power = DiscreteDistribution::new(&weights).ok();
    }

    /// Number of lights.
    #[inline]
    pub fn len(&self) -> usize {
        self.shape.len()
    }

    /// Whether the scene has no lights.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.shape.is_empty()
    }

    /// A light and its selection probability (discrete measure) under `mode`, from one uniform
    /// `u`. `All` has no single pick: it returns `None`, and the caller loops over every light.
    #[inline]
    pub fn select(&self, mode: LightSelection, u: f64) -> Option<(u32, f64)> {
        self.select_inlined(mode, u)
    }

    /// [`Self::select`], always inlined: for the wavefront's light lanes, whose large shading
    /// function LLVM otherwise called it from (1.7 M instructions more on the Cornell box at
    /// 48 × 48 × 8 spp).
    #[inline(always)]
    pub fn select_inlined(&self, mode: LightSelection, u: f64) -> Option<(u32, f64)> {
        let n = self.len();
        if n == 0 {
            return None;
        }
        match mode {
            LightSelection::Uniform => {
                let i = ((u.clamp(0.0, 1.0) * n as f64) as usize).min(n - 1);
                Some((i as u32, 1.0 / n as f64))
            }
            LightSelection::Power => {
                let (i, pmf) = self.by_power.as_ref()?.sample(u);
                Some((i as u32, pmf))
            }
            LightSelection::All => None,
        }
    }

    /// The probability that `select(mode, ·)` picks `light` (1 for `All`, which takes every
    /// light).
    #[inline]
    pub fn selection_pmf(&self, mode: LightSelection, light: u32) -> f64 {
        match mode {
            LightSelection::Uniform => 1.0 / self.len().max(1) as f64,
            LightSelection::Power => self
                .by_power
                .as_ref()
                .map_or(0.0, |d| d.pmf(light as usize)),
            LightSelection::All => 1.0,
        }
    }

    /// A point uniformly distributed by area on `light`: a triangle chosen by area with `u_tri`,
    /// then a point on it with `u`.
    #[inline]
    pub fn sample_point(&self, mesh: &TriangleMesh, light: u32, u_tri: f64, u: Vec2) -> LightPoint {
        let triangle = self.sample_triangle(light, u_tri);
        let [p0, p1, p2] = mesh.corners(triangle as usize);
        LightPoint {
            p: sample_triangle_point(u, p0, p1, p2),
            n: mesh.geometric_normal(triangle as usize),
            triangle,
            pdf_area: 1.0 / self.area[light as usize],
        }
    }

    /// The triangle (in the scene mesh) of `light` that `u_tri` picks by area: the first step of
    /// [`Self::sample_point`].
    #[inline(always)]
    pub fn sample_triangle(&self, light: u32, u_tri: f64) -> u32 {
        let l = light as usize;
        let (offset, _) = self.triangles[l].sample(u_tri);
        self.first_triangle[l] + offset as u32
    }

    /// Radiance leaving `light` towards unit direction `w` from a point with front normal `n`:
    /// Le on the emitting side(s), 0 on the back of a one-sided light.
    #[inline]
    pub fn emitted(&self, light: u32, n: Vec3, w: Vec3) -> Vec3 {
        let l = light as usize;
        if self.two_sided[l] || n.dot(w) > 0.0 {
            self.radiance[l]
        } else {
            Vec3::ZERO
        }
    }
}
