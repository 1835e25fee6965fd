//! Surface hits on analytic spheres: the re-projected point and its error bound
//! ([`radiant_geometry::Sphere::hit_point`]), the front normal (outwards unless the shape flips
//! it), the shading frame about it, and the texture coordinates of Mitsuba's `sphere`.

use super::hit_material::HitMaterial;
use super::mask;
use super::surface::{SurfaceHit, hit_geometry_at, surface_with};
use super::triangle_facts::{NOT_ADAPTED, TriangleFacts, adapted_id};
use glam::Vec3;
use radiant_geometry::Hit;
use radiant_scene::Scene;
use radiant_scene::spheres::sphere_uv;

/// What a hit on sphere `k` needs of its shape, in the form the triangle code keeps
/// ([`TriangleFacts`]; the normal and test-error fields are unused for spheres).
#[inline]
pub fn sphere_facts(scene: &Scene, k: usize) -> TriangleFacts {
    let shape = scene.spheres.shape[k] as usize;
    let material_id = scene.shapes.material[shape] as usize;
    TriangleFacts {
        material: scene.shapes.material_ref[shape],
        one_sided: scene.materials.one_sided[material_id],
        light: scene.shapes.light[shape],
        adapted: adapted_id(scene, material_id),
        ..TriangleFacts::PLACEHOLDER
    }
}

/// The surface hit of the ray from `origin` along unit direction `d` that hit sphere `k`
/// (`hit`, from the BVH): the same viewer-side conventions as a triangle's
/// ([`super::surface::hit_geometry`]), the shading normal being the geometric one.
#[inline(never)]
pub fn sphere_surface_hit(scene: &Scene, origin: Vec3, d: Vec3, k: u32, hit: &Hit) -> SurfaceHit {
    let k = k as usize;
    let sp = scene.spheres.geometry[k].hit_point(origin, d, hit.t);
    let ng_front = scene.spheres.front_normal(k, sp.n);
    let g = hit_geometry_at(sp.p, sp.p_error, d, ng_front, ng_front);
    let facts = sphere_facts(scene, k);
    let uv = sphere_uv(sp.n);
    let material = HitMaterial::at_uv(scene, facts.material.seen_from(g.front), uv);
    let mut s = surface_with(&g, hit, &facts, material);
    // Spheres take masks only (the loader refuses a normal map on an analytic sphere).
    if facts.adapted != NOT_ADAPTED {
        let opacity = scene.materials.opacity[facts.adapted as usize];
        s.opacity = mask::opacity(scene, opacity, || uv);
    }
    s
}
