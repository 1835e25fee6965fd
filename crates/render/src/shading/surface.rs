//! What a path knows at a surface hit.

use super::hit_material::HitMaterial;
use glam::Vec3;
use radiant_geometry::{Hit, barycentric_point};
use radiant_sampling::frame::Frame;
use radiant_scene::Scene;

/// A surface point seen from a ray.
///
/// Invariants: `ng` and `frame.n` lie on the side of the incoming viewer (`wo`), and
/// `wo_local = frame.to_local(wo)` has z ≥ 0; `front` says whether that side is the triangle's
/// counter-clockwise front. Since the frame is on wo's side, a BSDF that tells its sides apart
/// (a dielectric's inside from its outside) is told by `material`: the row for the side seen
/// ([`radiant_scene::MaterialRef::seen_from`]).
#[derive(Clone, Copy, Debug)]
pub struct SurfaceHit {
    /// Position (world), interpolated from the triangle's corners.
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
    /// The triangle hit.
    pub triangle: u32,
}

/// The surface hit of a ray along unit direction `d` that hit `hit`.
#[inline]
pub fn surface_hit(scene: &Scene, d: Vec3, hit: &Hit) -> SurfaceHit {
    let t = hit.triangle as usize;
    let (p, p_error) = barycentric_point(scene.mesh.corners(t), hit.u, hit.v);
    let wo = -d;
    let ng_front = scene.mesh.geometric_normal(t);
    let front = ng_front.dot(wo) >= 0.0;
    let ng = if front { ng_front } else { -ng_front };
    let mut ns = scene.mesh.shading_normal(t, hit.u, hit.v);
    if ns.dot(ng) < 0.0 {
        ns = -ns;
    }
    // A viewer below the shading normal's horizon sees a black surface, as in Mitsuba 3 and
    // pbrt-v4 (their BSDFs are 0 when cosθo ≤ 0 in the shading frame); the frame falls back to
    // the geometric normal only to keep `wo_local.z ≥ 0`.
    let above_shading_horizon = ns.dot(wo) > 0.0;
    if !above_shading_horizon {
        ns = ng;
    }
    let frame = Frame::from_normal(ns);
    let shape = scene.mesh.shape[t] as usize;
    let material_id = scene.shapes.material[shape] as usize;
    SurfaceHit {
        p,
        p_error,
        ng,
        frame,
        wo_local: frame.to_local(wo),
        wo,
        material: HitMaterial::at(
            scene,
            scene.shapes.material_ref[shape].seen_from(front),
            t,
            hit.u,
            hit.v,
        ),
        reflects: above_shading_horizon && (front || !scene.materials.one_sided[material_id]),
        light: scene.shapes.light[shape],
        front,
        triangle: hit.triangle,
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
