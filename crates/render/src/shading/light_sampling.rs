//! Next-event estimation: sampling points on lights, and the MIS weights that combine it with
//! direction sampling (Veach 1997, ch. 9; pbrt-v4 §13.4).
//!
//! The light technique's density in solid angle at the shading point is, for a point on triangle
//! t of a triangle light of area A (t picked within the light with probability A_t/A):
//! `p_light(ωi) = P(pick light) · (A_t/A) · (1/A_t) · dist² / |cos θ_light|
//!              = P(pick light) · (1/A) · dist² / |cos θ_light|` when the point is sampled by
//! area, and `P(pick light) · (A_t/A) / Ω_t` when it is sampled uniformly in the solid angle
//! Ω_t that t subtends (Arvo 1995; [`LightMeasure::SolidAngle`], where pbrt-v4's rule says it
//! pays, [`triangle_solid_angle`]). The light's triangles are disjoint, so a point's density
//! is that of the triangle it lies on (the mixture over triangles has one term per point).
//! For a sphere light seen from outside it is `P(pick light) / (2π(1 − cosθmax))` (the cone it
//! subtends, `radiant_scene::sphere_light`). The pick probability is part of the light pdf, in
//! the NEE weight and in the weight of direction-sampled emitter hits alike. With
//! `LightSelection::All` every light is sampled once, so its pick probability is 1.
//!
//! A delta light (point, spot, directional: `radiant_scene::DeltaLight`) illuminates a point
//! from one position or direction: its sample has a discrete density, the pick probability
//! alone, and the estimate f·|cosθi|·I/d²/pick (point; a spot times its falloff) or
//! f·|cosθi|·E/pick (directional) with MIS weight 1 (pbrt-v4 §12.1, §12.4: no direction-sampled
//! ray can hit a delta light, so that technique's weight is 0; no emitter hit ever asks
//! [`emission_weight`] about one).
//!
//! The environment map (`radiant_scene::EnvironmentMap`) is sampled by its own distribution,
//! density `P(pick) · p_env(ωi)` per steradian (p_env = p_uv / (2π² sin θ)), its shadow ray
//! ending past the scene's bounds as a directional light's; a direction-sampled ray that
//! leaves the scene finds its radiance with the MIS weight against that density
//! ([`escaped_radiance`], [`environment_weight`]), as an emitter hit does with
//! [`emission_weight`].

use super::bsdf_dispatch;
use super::guided;
use super::surface::SurfaceHit;
use crate::strategy::{DirectLighting, LightMeasure, LightSelection, Strategy};
use glam::{Vec2, Vec3};
use radiant_geometry::{
    Ray, Sphere, assumed_error, offset_ray_origin_with_error, shadow_ray_with_error,
};
use radiant_sampling::guiding::Quadtree;
use radiant_sampling::measure::area_to_solid_angle;
use radiant_sampling::mis::{Heuristic, weight2};
use radiant_sampling::sampler::Sampler;
use radiant_sampling::warp::{
    prefers_solid_angle, sample_spherical_triangle, sample_triangle_point,
    spherical_triangle_barycentrics, spherical_triangle_solid_angle,
};
use radiant_scene::mesh::triangle_normal;
use radiant_scene::sphere_light::{sample_sphere_light, sphere_light_pdf};
use radiant_scene::{DeltaLight, EnvironmentMap, Scene, spot_falloff};

/// The uniform numbers one light sample uses.
#[derive(Clone, Copy, Debug)]
pub struct LightSampleUniforms {
    /// Picks the light.
    pub select: f64,
    /// Picks the triangle inside it.
    pub triangle: f64,
    /// Picks the point on the triangle.
    pub point: Vec2,
}

impl LightSampleUniforms {
    /// Draw them from `sampler`: the light and triangle picks as one 2D draw, the point as
    /// another.
    #[inline]
    pub fn draw(sampler: &mut impl Sampler) -> Self {
        let (select, triangle) = sampler.next_2d_f64();
        Self {
            select,
            triangle,
            point: sampler.next_2d(),
        }
    }
}

/// A light sample towards the shading point, before its visibility is tested.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// The point on the light (a directional light's: past the scene's bounds).
    pub p: Vec3,
    /// Its geometric normal (zero for a delta light, which has none).
    pub n: Vec3,
    /// f · cos θi · Le · w / p_light: the contribution if the segment is unoccluded.
    pub contribution: Vec3,
    /// p_light: the density of the sample's direction per steradian at the offset origin,
    /// pick probabilities included (what [`emission_weight`] takes for the same direction);
    /// for a delta light the discrete pick probability.
    pub pdf: f32,
}

/// Whether next-event estimation runs at `s` under `strategy`.
#[inline]
pub fn uses_light_sampling(scene: &Scene, strategy: &Strategy, s: &SurfaceHit) -> bool {
    strategy.direct != DirectLighting::None
        && !scene.lights.is_empty()
        && s.reflects
        && !bsdf_dispatch::is_delta(s.material)
}

/// The MIS heuristic of `direct`, if it combines techniques.
#[inline]
pub fn heuristic(direct: DirectLighting) -> Option<Heuristic> {
    match direct {
        DirectLighting::MisBalance => Some(Heuristic::Balance),
        DirectLighting::MisPower => Some(Heuristic::Power),
        DirectLighting::None | DirectLighting::Light => None,
    }
}

/// One light sample for `light`, picked with probability `pick_pmf`; `None` when it carries no
/// estimate (back of the light, below the surface, zero or infinite density, black BSDF).
pub fn sample_light(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    light: u32,
    pick_pmf: f64,
    u: &LightSampleUniforms,
) -> Option<LightSample> {
    sample_light_guided(scene, strategy, s, None, light, pick_pmf, u)
}

/// [`sample_light`] at a vertex guided by `guide` (`None`: unguided): the BSDF-side density of
/// its MIS weight is then the guide mixture's ([`guided::bsdf_side_pdf`]).
#[inline(always)]
fn sample_light_guided(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    light: u32,
    pick_pmf: f64,
    u: &LightSampleUniforms,
) -> Option<LightSample> {
    if let Some(sphere) = scene.lights.sphere[light as usize] {
        return sample_sphere_light_at(scene, strategy, s, guide, light, &sphere, pick_pmf, u);
    }
    // The table's flag first: scenes without delta lights or an environment map read no row of
    // the column.
    if scene.lights.has_special() {
        if let Some(delta) = &scene.lights.delta[light as usize] {
            return sample_delta_light_at(scene, strategy, s, delta, pick_pmf);
        }
        if let Some(map) = &scene.lights.environment
            && light == scene.lights.environment_row
        {
            return sample_environment_at(scene, strategy, s, guide, map, pick_pmf, u);
        }
    }
    // Measured from the origin o that the vertex's rays leave from (the hit point moved off its
    // surface by its error bound, as the continuation ray's): the light technique then
    // estimates the same integral as the direction technique, whose rays start at o, and their
    // MIS weights, both taken at o, sum to 1. (From the hit point itself the two differed by
    // O(offset / distance) for nearby light points: −0.7%, 2.9σ, in the furnace at 1e5.)
    let o = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    let pick = crate::fault::nee_pick_pmf(strategy, pick_pmf);
    let (triangle, tri_pmf) = scene.lights.sample_triangle_with_pmf(light, u.triangle);
    let corners = scene.mesh.corners(triangle as usize);
    let (p, n, given_pdf) =
        match sample_triangle_light(strategy, corners, o, pick, tri_pmf, u.point) {
            TriangleLightSample::SolidAngle(Some(g)) => (g.p, g.n, Some(g.pdf)),
            TriangleLightSample::SolidAngle(None) => return None,
            TriangleLightSample::Area => (
                sample_triangle_point(u.point, corners[0], corners[1], corners[2]),
                triangle_normal(corners),
                None,
            ),
        };
    let (wi, dist_sq) = direction_to(o, p);
    if !(wi.dot(s.ng) > 0.0) {
        return None;
    }
    let le = scene.lights.emitted(light, n, -wi);
    // By area: pick·(A_t/A)·(1/A_t) = pick·(1/A) per unit area, converted at the point.
    let pdf_light = given_pdf.unwrap_or_else(|| {
        area_to_solid_angle(
            pick * (1.0 / scene.lights.area[light as usize]),
            dist_sq,
            n.dot(wi),
        )
    });
    if le == Vec3::ZERO || !usable_pdf(pdf_light) {
        return None;
    }
    value_light_sample(scene, strategy, s, guide, wi, le, pdf_light, p, n, true)
}

/// How a triangle light's point is sampled on its picked triangle ([`sample_triangle_light`]).
#[derive(Clone, Copy, Debug)]
pub enum TriangleLightSample {
    /// By area: the caller places the point at `sample_triangle_point(u, corners)`, density
    /// pick·(1/A) per unit area.
    Area,
    /// By solid angle: the point and its density, or `None` when the sampler found no
    /// direction (the sample carries no estimate).
    SolidAngle(Option<SolidAngleSample>),
}

/// A point on a triangle light sampled uniformly in the solid angle its triangle subtends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidAngleSample {
    /// The point (world): the barycentrics of the sampled direction applied to the world-space
    /// corners, so that it lies on the stored triangle.
    pub p: Vec3,
    /// The triangle's unit front normal ([`triangle_normal`]).
    pub n: Vec3,
    /// Density of the direction per steradian at the origin: pick·(A_t/A)/Ω
    /// (`solid_angle_pdf`).
    pub pdf: f32,
}

/// The solid angle Ω (sr) that the triangle `corners` subtends at `o`, if `strategy` samples it
/// by solid angle there: [`LightMeasure::SolidAngle`] and Ω within pbrt-v4's bounds
/// ([`prefers_solid_angle`]). The one place of the rule, for the light sample and the MIS
/// weight of a direction-sampled hit alike.
#[inline(always)]
pub fn triangle_solid_angle(strategy: &Strategy, corners: [Vec3; 3], o: Vec3) -> Option<f32> {
    if strategy.light_measure == LightMeasure::Area {
        return None;
    }
    let [a, b, c] = corners.map(|q| q - o);
    let omega = spherical_triangle_solid_angle(a, b, c);
    prefers_solid_angle(omega).then_some(omega)
}

/// The light density per steradian of a point sampled by solid angle on a triangle:
/// `pick`·(A_t/A)·(1/Ω), from the light's pick probability, the triangle's pick probability
/// `tri_pmf` = A_t/A and the spherical triangle's density `per_sr` = 1/Ω. One expression for
/// [`sample_light`] and [`emission_weight`], so that they agree bit for bit.
#[inline(always)]
fn solid_angle_pdf(strategy: &Strategy, pick: f32, tri_pmf: f64, per_sr: f32) -> f32 {
    pick * (crate::fault::triangle_pick_pmf(strategy, tri_pmf) * per_sr)
}

/// The point on the triangle `corners` (picked with probability `tri_pmf` within a light picked
/// with probability `pick`) that next-event estimation from origin `o` samples with the uniform
/// pair `u`: by solid angle if [`triangle_solid_angle`] says so (Arvo 1995,
/// `radiant_sampling::warp::sample_spherical_triangle`), else by area (left to the caller).
/// Shared by [`sample_light`] and the wavefront's light lanes.
#[inline(always)]
pub fn sample_triangle_light(
    strategy: &Strategy,
    corners: [Vec3; 3],
    o: Vec3,
    pick: f32,
    tri_pmf: f64,
    u: Vec2,
) -> TriangleLightSample {
    if triangle_solid_angle(strategy, corners, o).is_none() {
        return TriangleLightSample::Area;
    }
    TriangleLightSample::SolidAngle(solid_angle_point(strategy, corners, o, pick, tri_pmf, u))
}

/// [`sample_triangle_light`]'s solid-angle branch, out of line (its f64 trigonometry is large
/// and the area branch is the common one of many scenes).
#[inline(never)]
fn solid_angle_point(
    strategy: &Strategy,
    corners: [Vec3; 3],
    o: Vec3,
    pick: f32,
    tri_pmf: f64,
    u: Vec2,
) -> Option<SolidAngleSample> {
    let [a, b, c] = corners.map(|q| q - o);
    let (wi, per_sr) = sample_spherical_triangle(a, b, c, u)?;
    let bary = spherical_triangle_barycentrics(a, b, c, wi)?;
    let [q0, q1, q2] = corners;
    Some(SolidAngleSample {
        p: bary.x * q0 + bary.y * q1 + bary.z * q2,
        n: triangle_normal(corners),
        pdf: solid_angle_pdf(strategy, pick, tri_pmf, per_sr),
    })
}

/// [`sample_light`] for a sphere light: a point uniform over the cone the sphere subtends at
/// `s.p` (by area from inside), its solid-angle density times the pick probability.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn sample_sphere_light_at(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    light: u32,
    sphere: &Sphere,
    pick_pmf: f64,
    u: &LightSampleUniforms,
) -> Option<LightSample> {
    // From the offset origin, as for a triangle light (see `sample_light`).
    let o = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    let sp = sample_sphere_light(sphere, o, u.point)?;
    let (wi, _) = direction_to(o, sp.p);
    if !(wi.dot(s.ng) > 0.0) {
        return None;
    }
    let row = scene.lights.sphere_row[light as usize] as usize;
    let n = scene.spheres.front_normal(row, sp.n);
    let le = scene.lights.emitted(light, n, -wi);
    let pick = crate::fault::nee_pick_pmf(strategy, pick_pmf);
    let pdf_light = pick * sp.pdf;
    if le == Vec3::ZERO || !usable_pdf(pdf_light) {
        return None;
    }
    value_light_sample(scene, strategy, s, guide, wi, le, pdf_light, sp.p, n, true)
}

/// How far past the scene's bounding sphere a directional light's shadow ray ends, in radii:
/// its target is then outside the scene (and so beyond every occluder) from any origin inside.
const DIRECTIONAL_REACH: f32 = 2.0;

/// The length of a shadow ray from `o` towards a light at infinity (directional, environment):
/// past the scene's bounding sphere by [`DIRECTIONAL_REACH`] radii, at least 1.
#[inline]
fn reach_beyond_scene(scene: &Scene, o: Vec3) -> f32 {
    let lights = &scene.lights;
    ((o - lights.scene_center).length() + DIRECTIONAL_REACH * lights.scene_radius).max(1.0)
}

/// [`sample_light`] for the environment map `map` (picked with probability `pick_pmf`): a
/// direction from its distribution with `u.point`, density pick·p_env per steradian, valued
/// with the MIS weight against the BSDF side as an area light's sample is (from the offset
/// origin, as there); the shadow ray ends past the scene ([`reach_beyond_scene`]).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn sample_environment_at(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    map: &EnvironmentMap,
    pick_pmf: f64,
    u: &LightSampleUniforms,
) -> Option<LightSample> {
    let o = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    let es = map.sample(u.point)?;
    let wi = es.wi;
    if !(wi.dot(s.ng) > 0.0) {
        return None;
    }
    let pick = crate::fault::nee_pick_pmf(strategy, pick_pmf);
    let pdf_light = pick * crate::fault::environment_pdf(strategy, map, wi, es.pdf);
    if es.radiance == Vec3::ZERO || !usable_pdf(pdf_light) {
        return None;
    }
    let p = o + wi * reach_beyond_scene(scene, o);
    value_light_sample(
        scene,
        strategy,
        s,
        guide,
        wi,
        es.radiance,
        pdf_light,
        p,
        Vec3::ZERO,
        true,
    )
}

/// [`sample_light`] for a delta light: the one point (point, spot) or direction (directional)
/// it illuminates the vertex from, density `pick` (discrete), value f·cosθi·Li/pick with MIS
/// weight 1, Li = I/d² (× [`spot_falloff`] for a spot) or E. The shadow ray of a directional
/// light ends past the scene's bounding sphere ([`DIRECTIONAL_REACH`]).
#[inline(never)]
fn sample_delta_light_at(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    light: &DeltaLight,
    pick_pmf: f64,
) -> Option<LightSample> {
    // From the hit point itself, as pbrt-v4 and Mitsuba measure it: unlike the area lights
    // (see `sample_light`) there is no direction-sampled technique whose weight must sum to 1
    // with this one, and the offset origin would bend the inverse-square law (on a plane of
    // half-width 50, whose hit points' error bound is ~1e-3, the pixel under a point light at
    // height 1 came out 0.45% bright, 24σ at 16384 spp).
    let o = s.p;
    let (p, wi, li) = match *light {
        DeltaLight::Point {
            position,
            intensity,
        } => {
            let (wi, dist_sq) = direction_to(o, position);
            (position, wi, intensity / dist_sq)
        }
        DeltaLight::Spot {
            position,
            to_local,
            intensity,
            cutoff,
            beam,
            cos_cutoff,
            cos_beam,
        } => {
            let (wi, dist_sq) = direction_to(o, position);
            let falloff = spot_falloff(to_local * -wi, cutoff, beam, cos_cutoff, cos_beam);
            (position, wi, intensity * (falloff / dist_sq))
        }
        DeltaLight::Directional {
            direction,
            irradiance,
        } => {
            let wi = -direction;
            (o + wi * reach_beyond_scene(scene, o), wi, irradiance)
        }
    };
    if !(wi.dot(s.ng) > 0.0) {
        return None;
    }
    let pick = crate::fault::nee_pick_pmf(strategy, pick_pmf);
    if li == Vec3::ZERO || !li.is_finite() || !usable_pdf(pick) {
        return None;
    }
    value_light_sample(scene, strategy, s, None, wi, li, pick, p, Vec3::ZERO, false)
}

/// The value of a light sample in unit direction `wi` from `s` towards the light point `p`
/// (normal `n`), emitting `le` towards `s`, with density `pdf_light` per sr (pick included):
/// f·cosθi·Le·w / p_light, `None` below the shading horizon or for a black BSDF. At a vertex
/// guided by `guide` the MIS weight's BSDF-side density is the guide mixture's. Without `mis`
/// (a delta light: `pdf_light` is then the discrete pick probability and `le` the irradiance
/// Li arriving) the weight is 1.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn value_light_sample(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    wi: Vec3,
    le: Vec3,
    pdf_light: f32,
    p: Vec3,
    n: Vec3,
    mis: bool,
) -> Option<LightSample> {
    let wi_local = s.frame.to_local(wi);
    let cos = wi_local.z;
    // A mask's α scales the value and the BSDF-side density (Mitsuba's `MaskBSDF::eval_pdf`,
    // `shading::mask`); 1 elsewhere, which leaves both bit for bit.
    let f = s.opacity
        * s.perturbed_value(
            bsdf_dispatch::eval(&scene.materials, s.material, s.wo_local, wi_local),
            wi_local,
        );
    if !(cos > 0.0) || f == Vec3::ZERO {
        return None;
    }
    let h = if mis {
        heuristic(strategy.direct)
    } else {
        None
    };
    let w = match h {
        Some(_) => {
            let pdf_dir = guided::bsdf_side_pdf(
                strategy,
                &scene.materials,
                s.material,
                s.wo_local,
                wi_local,
                wi,
                guide,
            );
            nee_weight(h, pdf_light, s.opacity * pdf_dir)
        }
        None => 1.0,
    };
    let contribution = light_contribution(f, le, cos, w, pdf_light);
    contribution.is_finite().then_some(LightSample {
        p,
        n,
        contribution,
        pdf: pdf_light,
    })
}

/// The unit direction from `o` to `l` and their squared distance: d = l − o, ωi = d/|d|.
/// Always inlined (the light-sample kernel calls it per lane).
#[inline(always)]
pub fn direction_to(o: Vec3, l: Vec3) -> (Vec3, f32) {
    let d = l - o;
    let dist_sq = d.length_squared();
    (d / dist_sq.sqrt(), dist_sq)
}

/// Whether a light sample's density per sr can carry an estimate: positive and finite (0 and
/// +inf, the edge cases of [`area_to_solid_angle`], cannot).
#[inline(always)]
pub fn usable_pdf(pdf_light: f32) -> bool {
    pdf_light > 0.0 && pdf_light.is_finite()
}

/// The MIS weight of a light sample of density `pdf_light` against the direction technique's
/// `pdf_dir` (both per sr) under `heuristic`; 1 without one (light sampling alone). Always
/// inlined: a lane kernel with a constant heuristic keeps one case.
#[inline(always)]
pub fn nee_weight(heuristic: Option<Heuristic>, pdf_light: f32, pdf_dir: f32) -> f32 {
    match heuristic {
        Some(h) => weight2(h, pdf_light, pdf_dir),
        None => 1.0,
    }
}

/// A light sample's contribution f·cosθi·Le·w / p_light (Veach 1997, eq. 9.13, one sample of
/// the light technique): `f` the BSDF per sr, `cos` = cosθi at the shading normal, `le` the
/// radiance arriving from the light point, `w` its MIS weight and `pdf_light` its density per
/// sr. Always inlined (the light-sample kernel calls it per lane).
#[inline(always)]
pub fn light_contribution(f: Vec3, le: Vec3, cos: f32, w: f32, pdf_light: f32) -> Vec3 {
    f * le * (cos * w / pdf_light)
}

/// The light(s) NEE samples at a vertex: one picked light with its pmf, or every light.
#[inline]
pub fn lights_to_sample(scene: &Scene, strategy: &Strategy, u_select: f64) -> LightPicks {
    picks(scene, strategy, |mode| scene.lights.select(mode, u_select))
}

/// [`lights_to_sample`] with the pick of one light by `select(mode)`.
#[inline(always)]
fn picks(
    scene: &Scene,
    strategy: &Strategy,
    select: impl FnOnce(LightSelection) -> Option<(u32, f64)>,
) -> LightPicks {
    match strategy.light_select {
        LightSelection::All => LightPicks::All(scene.lights.len() as u32),
        mode => match select(mode) {
            Some((l, pmf)) => LightPicks::One(l, pmf),
            None => LightPicks::All(0),
        },
    }
}

/// Which lights a vertex samples.
#[derive(Clone, Copy, Debug)]
pub enum LightPicks {
    /// One light with its pick probability.
    One(u32, f64),
    /// Lights 0..n, each with probability 1.
    All(u32),
}

/// The light samples of next-event estimation at `s`, before visibility: `emit` receives each
/// sample that carries an estimate, lights in increasing order for `LightSelection::All`. Draws
/// its uniforms from `sampler` (one [`LightSampleUniforms`] per sampled light), nothing when NEE
/// does not run at `s` ([`uses_light_sampling`]).
#[inline]
pub fn sample_lights(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    sampler: &mut impl Sampler,
    emit: impl FnMut(LightSample),
) {
    sample_lights_guided(scene, strategy, s, None, sampler, emit)
}

/// [`sample_lights`] at a vertex guided by `guide` (`None`: unguided).
#[inline(always)]
fn sample_lights_guided(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    sampler: &mut impl Sampler,
    mut emit: impl FnMut(LightSample),
) {
    if !uses_light_sampling(scene, strategy, s) {
        return;
    }
    let mut one = |light: u32, pmf: f64, u: &LightSampleUniforms| {
        if let Some(ls) = sample_light_guided(scene, strategy, s, guide, light, pmf, u) {
            emit(ls);
        }
    };
    let first = LightSampleUniforms::draw(sampler);
    match lights_to_sample(scene, strategy, first.select) {
        LightPicks::One(l, pmf) => one(l, pmf, &first),
        LightPicks::All(n) => {
            for l in 0..n {
                let u = if l == 0 {
                    first
                } else {
                    LightSampleUniforms::draw(sampler)
                };
                one(l, 1.0, &u);
            }
        }
    }
}

/// The lights one NEE vertex samples and their uniforms, drawn as [`sample_lights`] draws them
/// (the same control flow, kept separate because routing `sample_lights` through it made the
/// loop integrator slower):
/// `each(light, pick_pmf, uniforms)` is called per sampled light, lights in increasing order for
/// `LightSelection::All` (the caller has checked [`uses_light_sampling`]).
#[inline]
pub fn pick_lights(
    scene: &Scene,
    strategy: &Strategy,
    sampler: &mut impl Sampler,
    mut each: impl FnMut(u32, f64, &LightSampleUniforms),
) {
    let first = LightSampleUniforms::draw(sampler);
    let u = first.select;
    match picks(scene, strategy, |mode| scene.lights.select_inlined(mode, u)) {
        LightPicks::One(l, pmf) => each(l, pmf, &first),
        LightPicks::All(n) => {
            for l in 0..n {
                let u = if l == 0 {
                    first
                } else {
                    LightSampleUniforms::draw(sampler)
                };
                each(l, 1.0, &u);
            }
        }
    }
}

/// Full next-event estimation at `s`: the sum over sampled lights ([`sample_lights`]) of their
/// unoccluded contributions (one shadow ray each), in light order.
pub fn estimate_direct(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    sampler: &mut impl Sampler,
) -> Vec3 {
    estimate_direct_guided(scene, strategy, s, None, sampler)
}

/// [`estimate_direct`] at a vertex guided by `guide` (`None`: unguided, the same bits as
/// [`estimate_direct`]): each light sample's MIS weight takes the guide mixture as the
/// BSDF-side density ([`guided::bsdf_side_pdf`]).
#[inline]
pub fn estimate_direct_guided(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    guide: Option<&Quadtree>,
    sampler: &mut impl Sampler,
) -> Vec3 {
    let mut total = Vec3::ZERO;
    sample_lights_guided(scene, strategy, s, guide, sampler, |ls| {
        crate::control::count_rays(1);
        if !scene.occluded(&light_shadow_ray(s, &ls)) {
            total += ls.contribution;
        }
    });
    total
}

/// The MIS weight of emission found by a direction-sampled ray: the previous vertex, at
/// `prev_p`, chose the direction with solid-angle density `prev_pdf` (at a guided vertex the
/// guide mixture's, [`guided::mixture_pdf`]; `prev_delta` if by a
/// delta BSDF or from the camera), and the ray hit `light` at `s`. The light technique's
/// density is [`triangle_light_pdf`] for a triangle light, the cone's (or the converted area
/// density from inside) for a sphere light, times the pick probability.
#[inline]
pub fn emission_weight(
    scene: &Scene,
    strategy: &Strategy,
    light: u32,
    prev_pdf: f32,
    prev_delta: bool,
    prev_p: Vec3,
    s: &SurfaceHit,
) -> f32 {
    direction_technique_weight(strategy, prev_pdf, prev_delta, || {
        let l = light as usize;
        let pick = crate::fault::emission_pick_pmf(&scene.lights, strategy, light);
        match scene.lights.sphere[l] {
            Some(sphere) => {
                // The outward normal: `s.ng` is on the viewer's side, which is the front
                // (outwards unless the shape flips it) when `s.front`.
                let n_front = if s.front { s.ng } else { -s.ng };
                let row = scene.lights.sphere_row[l] as usize;
                let n = scene.spheres.front_normal(row, n_front);
                pick as f32 * sphere_light_pdf(&sphere, prev_p, n)
            }
            None => triangle_light_pdf(scene, strategy, light, pick as f32, prev_p, s),
        }
    })
}

/// The MIS weight of emission that a direction-sampled ray found, the one rule of
/// [`emission_weight`] and [`environment_weight`]: 1 after a delta choice (`prev_delta`) or
/// without light sampling, 0 with light sampling alone, else the strategy's heuristic of the
/// direction's density `prev_pdf` against the light technique's, `pdf_light()` (per sr,
/// evaluated only then).
#[inline(always)]
fn direction_technique_weight(
    strategy: &Strategy,
    prev_pdf: f32,
    prev_delta: bool,
    pdf_light: impl FnOnce() -> f32,
) -> f32 {
    if prev_delta {
        return 1.0;
    }
    match strategy.direct {
        DirectLighting::None => 1.0,
        DirectLighting::Light => 0.0,
        direct => {
            let h = heuristic(direct).unwrap_or(Heuristic::Balance);
            weight2(h, prev_pdf, pdf_light())
        }
    }
}

/// Whether a ray that leaves the scene can find anything: a background or an environment map
/// (else [`escaped_radiance`] is always `None`).
#[inline(always)]
pub fn something_escapes(scene: &Scene) -> bool {
    scene.background.is_some() || scene.lights.has_environment()
}

/// The radiance a path at `depth` (segments traced) finds when its ray, unit direction `w`,
/// leaves the scene: the constant background plus the environment map's L(w) times its MIS
/// weight ([`environment_weight`]; `prev_pdf`, `prev_delta` as for [`emission_weight`]);
/// `None` when there is neither or the strategy hides them from this ray
/// ([`Strategy::sees_emission`]). The one place of a miss, for the loop, the wavefront and the
/// recursive estimator.
#[inline]
pub fn escaped_radiance(
    scene: &Scene,
    strategy: &Strategy,
    depth: u32,
    w: Vec3,
    prev_pdf: f32,
    prev_delta: bool,
) -> Option<Vec3> {
    if !strategy.sees_emission(depth) {
        return None;
    }
    let Some(map) = &scene.lights.environment else {
        return scene.background;
    };
    let le = map.radiance(w) * environment_weight(scene, strategy, map, w, prev_pdf, prev_delta);
    Some(scene.background.map_or(le, |b| b + le))
}

/// The MIS weight of the environment map's radiance found by a direction-sampled ray leaving
/// the scene along `w` (the previous vertex chose it with density `prev_pdf` per sr, or by a
/// delta BSDF or the camera if `prev_delta`): 1 after a delta choice or without light
/// sampling, 0 with light sampling alone, else the heuristic's weight against the light
/// technique's density pick·p_env(w) (the density [`sample_light`] gives the same direction).
#[inline]
pub fn environment_weight(
    scene: &Scene,
    strategy: &Strategy,
    map: &EnvironmentMap,
    w: Vec3,
    prev_pdf: f32,
    prev_delta: bool,
) -> f32 {
    direction_technique_weight(strategy, prev_pdf, prev_delta, || {
        let row = scene.lights.environment_row;
        let pick = crate::fault::emission_pick_pmf(&scene.lights, strategy, row);
        pick as f32 * crate::fault::environment_pdf(strategy, map, w, map.pdf(w))
    })
}

/// The density per steradian at `prev_p` with which [`sample_light`] from there samples the
/// point `s` on triangle `s.triangle` of triangle light `light` (picked with probability
/// `pick`): pick·(A_t/A)/Ω_t where the triangle is sampled by solid angle from `prev_p`
/// ([`triangle_solid_angle`], the same rule on the same numbers when `prev_p` is the origin the
/// light sample was measured from), else the area density pick·(1/A) converted to solid angle.
#[inline]
pub fn triangle_light_pdf(
    scene: &Scene,
    strategy: &Strategy,
    light: u32,
    pick: f32,
    prev_p: Vec3,
    s: &SurfaceHit,
) -> f32 {
    let corners = scene.mesh.corners(s.triangle as usize);
    if let Some(omega) = triangle_solid_angle(strategy, corners, prev_p) {
        // 1/Ω: the bits of `spherical_triangle_pdf` (and of the sampler's density), Ω being
        // within the rule's bounds, where 1/Ω is finite.
        let tri_pmf = scene.lights.triangle_pmf(light, s.triangle);
        return solid_angle_pdf(strategy, pick, tri_pmf, 1.0 / omega);
    }
    let cos_light = s.ng.dot(s.wo);
    let distance = (s.p - prev_p).length();
    let pdf_area = pick / scene.lights.area[light as usize];
    area_to_solid_angle(pdf_area, distance * distance, cos_light)
}

/// The shadow ray of light sample `ls` at `s`: from `s` offset by its hit point's error bound to
/// the light point (whose bound is assumed from its magnitude).
#[inline]
pub fn light_shadow_ray(s: &SurfaceHit, ls: &LightSample) -> Ray {
    shadow_ray_with_error(s.p, s.p_error, s.ng, ls.p, assumed_error(ls.p), ls.n)
}
