//! The light table: one entry per emissive shape or delta light, with power for selection and
//! area for choosing triangles inside a shape.

use crate::delta_light::DeltaLight;
use crate::environment::EnvironmentMap;
use crate::mesh::{TriangleMesh, triangle_normal};
use crate::render_defaults::LightSelection;
use core::f32::consts::PI;
use glam::{Vec2, Vec3};
use radiant_geometry::Sphere;
use radiant_sampling::discrete::DiscreteDistribution;
use radiant_sampling::warp::sample_triangle_point;

/// The lights, one row each: diffuse area lights (an emissive triangle shape, or an analytic
/// sphere), delta lights ([`DeltaLight`]: point, spot, directional) and at most one
/// environment map ([`EnvironmentMap`]).
///
/// Invariants: every column has one entry per light; `delta[l]` is `Some` for a delta light,
/// whose row has no shape (`shape` = [`NO_SHAPE`]), zero `radiance`, `area` 0, no `sphere`
/// and power Φ by [`DeltaLight::power`] (a directional light's from the scene's bounding
/// sphere, set by [`LightTable::finish`]). For an area light `radiance` Le is RGB radiance
/// (W·sr⁻¹·m⁻²), finite, non-negative and not all zero; `area` (world units²) is positive;
/// `power` Φ = π·A·mean(Le), doubled when two-sided (W; A = 4πr² for a sphere);
/// `triangles[l]` is a distribution over the shape's triangles (offsets from its first
/// triangle) proportional to area (a single entry for a sphere); `sphere[l]` is the sphere of a
/// sphere light (its row in [`crate::SphereShapes`] in `sphere_row[l]`), `None` for triangles.
/// The environment map's row (`environment_row`, read only when `environment` is `Some`) is like a delta
/// light's (no shape, zero `radiance` and `area`, `delta` `None`) with power
/// π·r²·∫mean(L)dω (pbrt-v4 `ImageInfiniteLight::Phi`, r the scene's bounding-sphere radius,
/// set by [`LightTable::finish`]). `special` is whether any row is a delta light or the
/// environment map.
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
    /// The sphere of a sphere light (sampled by [`crate::sphere_light`]), else `None`.
    pub sphere: Vec<Option<Sphere>>,
    /// The sphere light's row in the scene's [`crate::SphereShapes`] (0 for triangle lights).
    pub sphere_row: Vec<u32>,
    /// The delta light of the row, `None` for an area light.
    pub delta: Vec<Option<DeltaLight>>,
    /// Centre of the scene's bounding sphere (world), set by [`LightTable::finish`].
    pub scene_center: Vec3,
    /// Radius of the scene's bounding sphere (world units), set by [`LightTable::finish`].
    pub scene_radius: f32,
    /// The environment map, whose light is row `environment_row`.
    pub environment: Option<EnvironmentMap>,
    /// The environment map's row (0 without one: read only when `environment` is `Some`).
    pub environment_row: u32,
    /// Whether any row is a delta light.
    has_delta: bool,
    /// Whether any row is a delta light or the environment map.
    special: bool,
    triangles: Vec<DiscreteDistribution>,
    by_power: Option<DiscreteDistribution>,
}

/// The `shape` of a light that has none (a delta light).
pub const NO_SHAPE: u32 = u32::MAX;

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
    /// A second environment map (a scene has at most one, as in Mitsuba).
    SecondEnvironment,
    /// A delta light's intensity or irradiance is not finite and ≥ 0, or all zero.
    BadEmission,
}

impl LightError {
    /// What is wrong with the shape, as the rest of a sentence that names it.
    pub fn reason(&self) -> &'static str {
        match self {
            Self::ZeroArea => "has zero area",
            Self::NonFinite => "has an area or power that is not finite (or a power of 0)",
            Self::BadEmission => {
                "has an intensity or irradiance that is not finite and ≥ 0, or is all zero"
            }
            Self::SecondEnvironment => {
                "is a second environment map (a scene has at most one, as in Mitsuba)"
            }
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
        self.sphere.push(None);
        self.sphere_row.push(0);
        self.delta.push(None);
        self.triangles.push(triangles);
        self.by_power = None;
        Ok((self.shape.len() - 1) as u32)
    }

    /// Add emissive `shape`, the analytic `sphere` (row `row` of the scene's spheres), with
    /// area A = 4πr² and power Φ = π·A·mean(Le) (×2 two-sided).
    pub fn push_sphere(
        &mut self,
        shape: u32,
        row: u32,
        sphere: Sphere,
        radiance: Vec3,
        two_sided: bool,
    ) -> Result<u32, LightError> {
        let area = 4.0 * PI * sphere.radius * sphere.radius;
        if !(area > 0.0) {
            return Err(LightError::ZeroArea);
        }
        let sides = if two_sided { 2.0 } else { 1.0 };
        let power = sides * PI * area * radiance.element_sum() / 3.0;
        if !area.is_finite() || !power.is_finite() {
            return Err(LightError::NonFinite);
        }
        let one = DiscreteDistribution::new(&[1.0]).map_err(|_| LightError::ZeroArea)?;
        self.shape.push(shape);
        self.first_triangle.push(0);
        self.radiance.push(radiance);
        self.two_sided.push(two_sided);
        self.area.push(area);
        self.power.push(power);
        self.sphere.push(Some(sphere));
        self.sphere_row.push(row);
        self.delta.push(None);
        self.triangles.push(one);
        self.by_power = None;
        Ok((self.shape.len() - 1) as u32)
    }

    /// Add the delta light `light` (its emission checked: finite, ≥ 0 and not all zero). Its
    /// power is set by [`Self::finish`], which knows the scene's bounds.
    pub fn push_delta(&mut self, light: DeltaLight) -> Result<u32, LightError> {
        let emission = match light {
            DeltaLight::Point { intensity, .. } | DeltaLight::Spot { intensity, .. } => intensity,
            DeltaLight::Directional { irradiance, .. } => irradiance,
        };
        if !(emission.is_finite() && emission.min_element() >= 0.0 && emission.max_element() > 0.0)
        {
            return Err(LightError::BadEmission);
        }
        // A point or spot light's Φ does not depend on the scene; one that rounds to 0 (a spot
        // of a vanishing cone) could never be picked by power, and its light would be lost.
        let directional = matches!(light, DeltaLight::Directional { .. });
        let power = light.power(1.0);
        if !(power.is_finite() && (power > 0.0 || directional)) {
            return Err(LightError::NonFinite);
        }
        let one = DiscreteDistribution::new(&[1.0]).map_err(|_| LightError::ZeroArea)?;
        self.shape.push(NO_SHAPE);
        self.first_triangle.push(0);
        self.radiance.push(Vec3::ZERO);
        self.two_sided.push(false);
        self.area.push(0.0);
        self.power.push(light.power(self.scene_radius));
        self.sphere.push(None);
        self.sphere_row.push(0);
        self.delta.push(Some(light));
        self.triangles.push(one);
        self.has_delta = true;
        self.special = true;
        self.by_power = None;
        Ok((self.shape.len() - 1) as u32)
    }

    /// Add the environment map `map` (at most one); its power is set by [`Self::finish`].
    pub fn push_environment(&mut self, map: EnvironmentMap) -> Result<u32, LightError> {
        if self.environment.is_some() {
            return Err(LightError::SecondEnvironment);
        }
        let integral = map.mean_radiance_integral();
        if !(integral.is_finite() && integral > 0.0) {
            return Err(LightError::NonFinite);
        }
        let one = DiscreteDistribution::new(&[1.0]).map_err(|_| LightError::ZeroArea)?;
        let row = self.shape.len() as u32;
        self.shape.push(NO_SHAPE);
        self.first_triangle.push(0);
        self.radiance.push(Vec3::ZERO);
        self.two_sided.push(false);
        self.area.push(0.0);
        self.power.push(0.0);
        self.sphere.push(None);
        self.sphere_row.push(0);
        self.delta.push(None);
        self.triangles.push(one);
        self.environment = Some(map);
        self.environment_row = row;
        self.special = true;
        self.by_power = None;
        Ok(row)
    }

    /// Build the selection-by-power table once every light is in, for a scene whose bounding
    /// sphere has centre `center` and radius `radius` (the delta lights' powers are set from
    /// it, as is the environment map's); until then power selection finds nothing.
    pub fn finish(&mut self, center: Vec3, radius: f32) {
        self.scene_center = center;
        self.scene_radius = radius;
        for (power, delta) in self.power.iter_mut().zip(&self.delta) {
            if let Some(light) = delta {
                *power = light.power(radius);
            }
        }
        if let Some(map) = &self.environment {
            self.power[self.environment_row as usize] =
                environment_power(map.mean_radiance_integral(), radius);
        }
        let weights: Vec<f64> = self.power.iter().map(|&p| p as f64).collect();
        self.by_power = DiscreteDistribution::new(&weights).ok();
    }

    /// Whether any light is a delta light (point, spot or directional).
    #[inline]
    pub fn has_delta(&self) -> bool {
        self.has_delta
    }

    /// Whether the scene has an environment map.
    #[inline]
    pub fn has_environment(&self) -> bool {
        self.environment.is_some()
    }

    /// Whether any light is a delta light or the environment map: the rows that
    /// [`Self::environment`] and [`Self::delta`] describe are sampled by their own code.
    #[inline(always)]
    pub fn has_special(&self) -> bool {
        self.special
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
    /// function LLVM otherwise called it from out of line, at a cost per light sample.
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
        let corners = mesh.corners(triangle as usize);
        let (p, n, pdf_area) = point_on_triangle(corners, u, self.area[light as usize]);
        LightPoint {
            p,
            n,
            triangle,
            pdf_area,
        }
    }

    /// The triangle (in the scene mesh) of `light` that `u_tri` picks by area: the first step of
    /// [`Self::sample_point`].
    #[inline(always)]
    pub fn sample_triangle(&self, light: u32, u_tri: f64) -> u32 {
        self.sample_triangle_with_pmf(light, u_tri).0
    }

    /// [`Self::sample_triangle`] with the probability of the pick, A_t/A (exactly
    /// [`Self::triangle_pmf`] of the triangle returned).
    #[inline(always)]
    pub fn sample_triangle_with_pmf(&self, light: u32, u_tri: f64) -> (u32, f64) {
        let l = light as usize;
        let (offset, pmf) = self.triangles[l].sample(u_tri);
        (self.first_triangle[l] + offset as u32, pmf)
    }

    /// The probability A_t/A with which [`Self::sample_triangle`] picks `triangle` (in the scene
    /// mesh) within `light`; 0 for a triangle that is not the light's.
    #[inline]
    pub fn triangle_pmf(&self, light: u32, triangle: u32) -> f64 {
        let l = light as usize;
        match triangle.checked_sub(self.first_triangle[l]) {
            Some(offset) => self.triangles[l].pmf(offset as usize),
            None => 0.0,
        }
    }

    /// Radiance leaving `light` towards unit direction `w` from a point with front normal `n`:
    /// Le on the emitting side(s), 0 on the back of a one-sided light.
    #[inline]
    pub fn emitted(&self, light: u32, n: Vec3, w: Vec3) -> Vec3 {
        let l = light as usize;
        emitted_towards(self.radiance[l], self.two_sided[l], n, w)
    }
}

/// The power Φ = π·r²·∫mean(L)dω (W) of an environment map whose mean radiance integrates to
/// `integral` over the sphere, for a scene of bounding radius `radius` (pbrt-v4
/// `ImageInfiniteLight::Phi`: the light crossing the scene's disc); r at least 10⁻³, so that a
/// scene of one point still picks the map.
fn environment_power(integral: f64, radius: f32) -> f32 {
    let r = (radius as f64).max(1e-3);
    (PI as f64 * r * r * integral) as f32
}

/// The second half of [`LightTable::sample_point`] once the triangle is picked: the point at `u`
/// on the triangle with `corners` ([`sample_triangle_point`]), its unit front normal
/// ([`triangle_normal`]: the corners' winding) and the density 1/A per unit area of a light of
/// total area `area`. Always inlined, no branches: the wavefront's light-sample kernel calls it
/// per lane.
#[inline(always)]
pub fn point_on_triangle(corners: [Vec3; 3], u: Vec2, area: f32) -> (Vec3, Vec3, f32) {
    let [p0, p1, p2] = corners;
    (
        sample_triangle_point(u, p0, p1, p2),
        triangle_normal(corners),
        1.0 / area,
    )
}

/// Radiance `radiance` of a light (emitting on both sides if `two_sided`) leaving a point with
/// front normal `n` towards unit direction `w`: Le on an emitting side, 0 on the back of a
/// one-sided light. A select ([`LightTable::emitted`]; the light-sample kernel calls it per lane).
#[inline(always)]
pub fn emitted_towards(radiance: Vec3, two_sided: bool, n: Vec3, w: Vec3) -> Vec3 {
    if two_sided | (n.dot(w) > 0.0) {
        radiance
    } else {
        Vec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_sampling::sampler::{IndependentSampler, Sampler};
    use radiant_sampling::testing::chi_square_counts;

    /// The tests' χ² family (pick by power, pick by area, and their two controls) at 1%
    /// Šidák-corrected: each passes at p ≥ 1 − 0.99^(1/4) ≈ 2.5e-3.
    const FAMILY: usize = 4;
    const DRAWS: usize = 400_000;

    /// Right triangles with legs (a, b) in the z = 0 plane at x offset `x`: area a·b/2.
    fn right_triangle(mesh: &mut TriangleMesh, shape: u32, x: f32, (a, b): (f32, f32)) {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend([
            Vec3::new(x, 0.0, 0.0),
            Vec3::new(x + a, 0.0, 0.0),
            Vec3::new(x, b, 0.0),
        ]);
        mesh.normals.extend([Vec3::ZERO; 3]);
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.shape.push(shape);
    }

    /// Three lights: shape 0 of three triangles with areas 1, 2 and 3 (legs chosen so), Le
    /// (1, 2, 3), one-sided; shape 1, one triangle of area 2, Le (0.5, 0.5, 0.5), two-sided;
    /// shape 2, area 0.5, Le (0, 0, 6), one-sided. Returned with each light's Φ and its
    /// triangles' areas computed here, by hand: Φ = π·A·mean(Le) × (2 if two-sided).
    fn table() -> (TriangleMesh, LightTable, Vec<f64>, Vec<f64>) {
        let mut mesh = TriangleMesh::default();
        let legs = [(1.0, 2.0), (2.0, 2.0), (2.0, 3.0), (4.0, 1.0), (1.0, 1.0)];
        let shapes = [0, 0, 0, 1, 2];
        for (i, (&leg, &shape)) in legs.iter().zip(&shapes).enumerate() {
            right_triangle(&mut mesh, shape, 10.0 * i as f32, leg);
        }
        let mut lights = LightTable::default();
        let rows = [
            ((0, 3), Vec3::new(1.0, 2.0, 3.0), false),
            ((3, 1), Vec3::splat(0.5), true),
            ((4, 1), Vec3::new(0.0, 0.0, 6.0), false),
        ];
        for (shape, &(range, le, two_sided)) in rows.iter().enumerate() {
            assert_eq!(
                lights.push(&mesh, shape as u32, range, le, two_sided),
                Ok(shape as u32)
            );
        }
        lights.finish(Vec3::ZERO, 1.0);
        let pi = core::f64::consts::PI;
        // Areas 1 + 2 + 3 = 6, 2 and 0.5; mean(Le) 2, 0.5 and 2.
        let power = vec![pi * 6.0 * 2.0, 2.0 * pi * 2.0 * 0.5, pi * 0.5 * 2.0];
        let areas_of_shape_0 = vec![1.0, 2.0, 3.0];
        (mesh, lights, power, areas_of_shape_0)
    }

    fn counts(n: usize, mut draw: impl FnMut(f64) -> usize) -> Vec<f64> {
        let mut sampler = IndependentSampler::new(0, 0, 0x4C_4947_4854);
        let mut observed = vec![0.0; n];
        for _ in 0..DRAWS {
            observed[draw(sampler.next_f64())] += 1.0;
        }
        observed
    }

    fn expected(weights: &[f64]) -> Vec<f64> {
        let total: f64 = weights.iter().sum();
        weights.iter().map(|w| w / total * DRAWS as f64).collect()
    }

    #[test]
    fn power_area_and_radiance_are_the_hand_computed_values() {
        let (_, lights, power, _) = table();
        for (l, &phi) in power.iter().enumerate() {
            let rel = (lights.power[l] as f64 - phi).abs() / phi;
            assert!(rel < 1e-6, "light {l}: Φ = {} vs {phi}", lights.power[l]);
        }
        assert_eq!(lights.area, [6.0, 2.0, 0.5]);
        assert_eq!(lights.first_triangle, [0, 3, 4]);
        assert_eq!(lights.two_sided, [false, true, false]);
    }

    #[test]
    fn power_pick_pmf_is_proportional_to_power() {
        let (_, lights, power, _) = table();
        let total: f64 = power.iter().sum();
        for (l, &phi) in power.iter().enumerate() {
            let pmf = lights.selection_pmf(LightSelection::Power, l as u32);
            assert!((pmf - phi / total).abs() < 1e-6, "light {l}: {pmf}");
            assert_eq!(
                lights.selection_pmf(LightSelection::Uniform, l as u32),
                1.0 / 3.0
            );
            assert_eq!(lights.selection_pmf(LightSelection::All, l as u32), 1.0);
        }
        assert_eq!(lights.select(LightSelection::All, 0.5), None);
        let observed = counts(3, |u| {
            let (l, pmf) = lights.select(LightSelection::Power, u).unwrap();
            assert_eq!(pmf, lights.selection_pmf(LightSelection::Power, l));
            l as usize
        });
        let outcome = chi_square_counts(&observed, &expected(&power));
        assert!(outcome.passes(0.01, FAMILY), "{outcome} {observed:?}");
        // Negative control: the same picks tested against picking by area (6 : 2 : 0.5), the
        // pmf a table that forgot Le (or the two-sided factor) would have.
        let control = chi_square_counts(&observed, &expected(&[6.0, 2.0, 0.5]));
        println!("power: {outcome}; control by area: {control}");
        assert!(!control.passes(0.01, FAMILY), "{control}");
    }

    #[test]
    fn triangles_are_picked_by_area_and_points_lie_on_them() {
        let (mesh, lights, _, areas) = table();
        let observed = counts(3, |u| lights.sample_triangle(0, u) as usize);
        let outcome = chi_square_counts(&observed, &expected(&areas));
        assert!(outcome.passes(0.01, FAMILY), "{outcome} {observed:?}");
        // Negative control: the same picks against one-in-three (triangles picked uniformly).
        let control = chi_square_counts(&observed, &expected(&[1.0; 3]));
        println!("by area: {outcome}; control uniform: {control}");
        assert!(!control.passes(0.01, FAMILY), "{control}");
        // The pick's pmf is the triangle's share of the light's area, the same from both ends.
        for u in [0.0, 0.2, 0.5, 0.9, 0.999] {
            let (t, pmf) = lights.sample_triangle_with_pmf(0, u);
            assert_eq!(t, lights.sample_triangle(0, u));
            assert_eq!(pmf, lights.triangle_pmf(0, t));
            assert!((pmf - areas[t as usize] / 6.0).abs() < 1e-12, "{t}: {pmf}");
        }
        assert_eq!(lights.triangle_pmf(1, 0), 0.0);
        assert_eq!(lights.triangle_pmf(1, 3), 1.0);
        // Points: on the picked triangle (z = 0, inside its x range), its normal +z, 1/A.
        for (light, triangle) in [(0, 2), (1, 3), (2, 4)] {
            let point = lights.sample_point(&mesh, light, 0.999, Vec2::new(0.3, 0.6));
            assert_eq!(point.triangle, triangle);
            assert_eq!(point.pdf_area, 1.0 / lights.area[light as usize]);
            assert_eq!(point.n, Vec3::Z);
            let x0 = 10.0 * triangle as f32;
            assert!(point.p.z == 0.0 && point.p.x >= x0 && point.p.x <= x0 + 4.0);
        }
    }

    #[test]
    fn one_sided_lights_are_dark_behind() {
        let (_, lights, _, _) = table();
        assert_eq!(
            lights.emitted(0, Vec3::Z, Vec3::Z),
            Vec3::new(1.0, 2.0, 3.0)
        );
        assert_eq!(lights.emitted(0, Vec3::Z, -Vec3::Z), Vec3::ZERO);
        assert_eq!(lights.emitted(1, Vec3::Z, -Vec3::Z), Vec3::splat(0.5));
    }

    #[test]
    fn zero_area_and_non_finite_power_are_refused() {
        let mut mesh = TriangleMesh::default();
        right_triangle(&mut mesh, 0, 0.0, (0.0, 1.0));
        right_triangle(&mut mesh, 1, 0.0, (1.0, 1.0));
        let mut lights = LightTable::default();
        assert_eq!(
            lights.push(&mesh, 0, (0, 1), Vec3::ONE, false),
            Err(LightError::ZeroArea)
        );
        assert_eq!(
            lights.push(&mesh, 1, (1, 1), Vec3::splat(f32::MAX), true),
            Err(LightError::NonFinite)
        );
        assert!(lights.is_empty());
    }
}
