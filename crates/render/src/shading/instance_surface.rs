//! The surface hit on an instance of a shape group: the hit rebuilt in object space from the
//! group triangle's facts (as a world triangle's is), then carried to world space by the
//! instance's transform: the point with a conservative error bound (pbrt-v4
//! `Transform::operator()(Point3fi)`, §6.8.4), normals by the inverse transpose (pbrt-v4 §3.10.3;
//! Mitsuba 3's `Instance::compute_surface_interaction`, which keeps a mirrored instance's
//! normals pointing where the group's point, so its front stays its front).

use super::hit_material::HitMaterial;
use super::surface::{SurfaceHit, hit_geometry_at, surface_with};
use super::triangle_facts::{TriangleFacts, barycentric_point_with};
use glam::{Mat3, Vec3};
use radiant_geometry::{Hit, transform_point_with_error};
use radiant_scene::Scene;

/// The surface hit of a ray along unit direction `d` that hit `hit` on an instance
/// (`hit.instance` set, `hit.triangle` the group triangle's scene id), whose triangle has
/// `facts` (object space). Groups hold no emitters and no normal maps (the loader refuses
/// them), so the light is the facts' (none) and the frame is not perturbed.
#[inline(never)]
pub fn instance_surface_hit(
    scene: &Scene,
    d: Vec3,
    hit: &Hit,
    facts: &TriangleFacts,
) -> SurfaceHit {
    let instances = &scene
        .instances
        .as_ref()
        .expect("an instance hit comes from a scene with instances")
        .tree;
    let t = hit.triangle as usize;
    let ns = if facts.flat {
        facts.ng_front
    } else {
        scene.mesh.shading_normal(t, hit.u, hit.v)
    };
    let (p, p_error) =
        barycentric_point_with(scene.mesh.corners(t), hit.u, hit.v, facts.test_error);
    let (p, p_error) = transform_point_with_error(instances.to_world(hit.instance), p, p_error);
    // Normals transform by the inverse transpose of the linear part.
    let normal: Mat3 = Mat3::from(instances.to_object(hit.instance).matrix3).transpose();
    let ng_front = (normal * facts.ng_front).normalize();
    let ns = (normal * ns).normalize();
    let g = hit_geometry_at(p, p_error, d, ng_front, ns);
    let material = HitMaterial::at(scene, facts.material.seen_from(g.front), t, hit.u, hit.v);
    surface_with(&g, hit, facts, material)
}
