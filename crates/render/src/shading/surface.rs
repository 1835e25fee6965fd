//! What a path knows at a surface hit.

use super::hit_material::HitMaterial;
use super::mask;
use super::normal_map;
use super::triangle_facts::{NOT_ADAPTED, TriangleFacts, barycentric_point_with};
use glam::Vec3;
use radiant_geometry::Hit;
use radiant_sampling::frame::Frame;
use radiant_scene::Scene;
use radiant_scene::material::{NO_NORMAL_MAP, Opacity};

/// A surface point seen from a ray.
///
/// Invariants: `ng` and `frame.n` lie on the side of the incoming viewer (`wo`), and
/// `wo_local = frame.to_local(wo)` has z ≥ 0; `front` says whether that side is the triangle's
/// counter-clockwise front. Since the frame is on wo's side, a BSDF that tells its sides apart
/// (a dielectric's inside from its outside) is told by `material`: the row for the side seen
/// ([`radiant_scene::MaterialRef::seen_from`]).
#[derive(Clone, Copy, Debug)]
pub struct SurfaceHit {
    /// Position (world), interpolated from the triangle's corners (or on the sphere).
    pub p: Vec3,
    /// Absolute error bound of `p` per coordinate, which spawned rays must clear
    /// ([`radiant_geometry::barycentric_point`], pbrt-v4 §6.8.5).
    pub p_error: Vec3,
    /// Unit geometric normal, flipped to the viewer's side (for offsets and visibility).
    pub ng: Vec3,
    /// Shading frame about the (interpolated, viewer-side) shading normal.
    pub frame: Frame,
    /// Direction to the viewer, in the shading frame.
    pub wo_local: Vec3,
    /// Direction to the viewer (world, unit).
    pub wo: Vec3,
    /// The material's kind and row, for the side the viewer is on, with its texel at the hit
    /// if it is textured.
    pub material: HitMaterial,
    /// Whether the BSDF reflects on this side: false for the back of a one-sided material and
    /// for a viewer below the shading normal's horizon.
    pub reflects: bool,
    /// The shape's light, if the shape emits.
    pub light: Option<u32>,
    /// Whether the viewer is on the triangle's front (counter-clockwise) side.
    pub front: bool,
    /// The triangle hit, or the sphere's tagged id (`radiant_geometry::SPHERE_ID | k`).
    pub triangle: u32,
    /// Whether `frame` is a normal map's perturbation of the base shading frame
    /// ([`super::normal_map`]); then BSDF values towards wi carry
    /// [`SurfaceHit::perturbed_value`].
    pub perturbed: bool,
    /// The base (unperturbed) shading normal in `frame`'s coordinates (+z unless `perturbed`).
    pub base_n: Vec3,
    /// The opacity of the material's `mask` at the hit, in [0, 1]: 1 without a mask. Below 1,
    /// a path passes through the surface with probability 1 − opacity ([`super::mask`]).
    pub opacity: f32,
}

impl SurfaceHit {
    /// The BSDF's value (or sample weight) `f` towards `wi_local` (in `frame`) as this hit
    /// sees it: `f` unless `perturbed`, else times the normal map's side test and shadowing
    /// ([`super::normal_map::perturbed_factor`]).
    #[inline(always)]
    pub fn perturbed_value(&self, f: Vec3, wi_local: Vec3) -> Vec3 {
        if self.perturbed {
            f * super::normal_map::perturbed_factor(self.base_n, wi_local)
        } else {
            f
        }
    }
}

/// The surface hit of a ray along unit direction `d` that hit `hit`.
#[inline]
pub fn surface_hit(scene: &Scene, d: Vec3, hit: &Hit) -> SurfaceHit {
    let facts = TriangleFacts::of(scene, hit.triangle as usize);
    if hit.instance != radiant_geometry::NO_INSTANCE {
        return super::instance_surface::instance_surface_hit(scene, d, hit, &facts);
    }
    surface_hit_on(scene, d, hit, &facts)
}

/// [`surface_hit`] with the hit triangle's `facts` given (from a [`super::triangle_table::
/// TriangleTable`]); the same result bit for bit.
#[inline]
pub fn surface_hit_on(scene: &Scene, d: Vec3, hit: &Hit, facts: &TriangleFacts) -> SurfaceHit {
    let t = hit.triangle as usize;
    let ns = if facts.flat {
        facts.ng_front
    } else {
        scene.mesh.shading_normal(t, hit.u, hit.v)
    };
    let corners = scene.mesh.corners(t);
    let g = hit_geometry(
        corners,
        hit.u,
        hit.v,
        facts.test_error,
        d,
        facts.ng_front,
        ns,
    );
    surface_from(scene, &g, hit, facts)
}

/// The geometry of a hit: what [`SurfaceHit`] holds of the point and its frames.
#[derive(Clone, Copy, Debug)]
pub struct HitGeometry {
    /// [`SurfaceHit::p`].
    pub p: Vec3,
    /// [`SurfaceHit::p_error`].
    pub p_error: Vec3,
    /// [`SurfaceHit::ng`].
    pub ng: Vec3,
    /// [`SurfaceHit::frame`].
    pub frame: Frame,
    /// [`SurfaceHit::wo_local`].
    pub wo_local: Vec3,
    /// [`SurfaceHit::wo`].
    pub wo: Vec3,
    /// [`SurfaceHit::front`].
    pub front: bool,
    /// Whether the viewer is above the shading normal's horizon.
    pub above: bool,
}

/// The hit geometry at barycentrics (u, v) of the triangle with `corners`, seen along unit
/// direction `d`, from the triangle's `test_error`, front normal `ng_front` and the shading
/// normal `ns` (interpolated, or `ng_front` for a flat triangle) at the hit. Arithmetic only
/// (no table reads), so the wavefront runs it as a column kernel with these operations.
#[inline(always)]
pub fn hit_geometry(
    corners: [Vec3; 3],
    u: f32,
    v: f32,
    test_error: f32,
    d: Vec3,
    ng_front: Vec3,
    ns: Vec3,
) -> HitGeometry {
    let (p, p_error) = barycentric_point_with(corners, u, v, test_error);
    hit_geometry_at(p, p_error, d, ng_front, ns)
}

/// The hit geometry at the point `p` (error bound `p_error`) of a surface with front normal
/// `ng_front` and shading normal `ns`, seen along unit direction `d`: [`hit_geometry`]'s second
/// half, shared with sphere hits.
#[inline(always)]
pub fn hit_geometry_at(p: Vec3, p_error: Vec3, d: Vec3, ng_front: Vec3, ns: Vec3) -> HitGeometry {
    let wo = -d;
    let front = ng_front.dot(wo) >= 0.0;
    let ng = if front { ng_front } else { -ng_front };
    // Selects, not branches, so the column kernel vectorises.
    let ns = if ns.dot(ng) < 0.0 { -ns } else { ns };
    // A viewer below the shading normal's horizon sees a black surface, as in Mitsuba 3 and
    // pbrt-v4 (their BSDFs are 0 when cosθo ≤ 0 in the shading frame); the frame falls back to
    // the geometric normal only to keep `wo_local.z ≥ 0`.
    let above = ns.dot(wo) > 0.0;
    let ns = if above { ns } else { ng };
    let frame = Frame::from_normal(ns);
    HitGeometry {
        p,
        p_error,
        ng,
        frame,
        wo_local: frame.to_local(wo),
        wo,
        front,
        above,
    }
}

/// The surface hit with geometry `g` of `hit`, on the triangle with `facts`: the material for
/// the side seen (with its texel), whether it reflects there, and its light; its frame
/// perturbed by the material's normal map if it has one ([`normal_map::perturb`], one
/// compare for every other material), and its mask's opacity. The loop and the wavefront both
/// build their hits here.
#[inline]
pub fn surface_from(
    scene: &Scene,
    g: &HitGeometry,
    hit: &Hit,
    facts: &TriangleFacts,
) -> SurfaceHit {
    let t = hit.triangle as usize;
    let material = HitMaterial::at(scene, facts.material.seen_from(g.front), t, hit.u, hit.v);
    let mut s = surface_with(g, hit, facts, material);
    // In place (not by value through the call): moving the hit through a function made every
    // hit, perturbed or not, copy it with a memcpy.
    if facts.adapted != NOT_ADAPTED {
        adapt(scene, &mut s, hit, facts.adapted);
    }
    s
}

/// What the adapters of material `id` (a normal map, a mask) make of the surface hit `s` of
/// `hit` on a triangle: the perturbed frame ([`normal_map::perturb`]) and the mask's opacity at
/// the hit's uv ([`mask::opacity`]). Out of line: the one compare before it is all that other
/// materials pay.
#[inline(never)]
fn adapt(scene: &Scene, s: &mut SurfaceHit, hit: &Hit, id: u32) {
    let table = &scene.materials;
    let texture = table.normal_map[id as usize];
    if texture != NO_NORMAL_MAP {
        normal_map::perturb(scene, s, hit, texture);
    }
    let opacity = table.opacity[id as usize];
    if opacity != Opacity::Opaque {
        let t = hit.triangle as usize;
        s.opacity = mask::opacity(scene, opacity, || scene.mesh.uv(t, hit.u, hit.v));
    }
}

/// The surface hit with geometry `g` of `hit` on a primitive (triangle or sphere) with `facts`,
/// `material` being its material for the side seen: whether it reflects there, and its light.
/// The one assembly of a [`SurfaceHit`], for every primitive kind.
#[inline(always)]
pub fn surface_with(
    g: &HitGeometry,
    hit: &Hit,
    facts: &TriangleFacts,
    material: HitMaterial,
) -> SurfaceHit {
    SurfaceHit {
        p: g.p,
        p_error: g.p_error,
        ng: g.ng,
        frame: g.frame,
        wo_local: g.wo_local,
        wo: g.wo,
        material,
        reflects: g.above && (g.front || !facts.one_sided),
        light: facts.light,
        front: g.front,
        triangle: hit.triangle,
        perturbed: false,
        base_n: Vec3::Z,
        opacity: 1.0,
    }
}

/// Radiance the hit surface emits towards its viewer: Le on an emitting side, else 0.
#[inline]
pub fn emitted(scene: &Scene, s: &SurfaceHit) -> Vec3 {
    match s.light {
        Some(l) if s.front || scene.lights.two_sided[l as usize] => {
            scene.lights.radiance[l as usize]
        }
        _ => Vec3::ZERO,
    }
}
