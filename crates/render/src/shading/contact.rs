//! Coplanar contacts between a dielectric and another surface ([`radiant_scene::Contacts`]),
//! resolved as the limit of a gap of the outside medium shrinking to zero: along the
//! dielectric's outward (front) normal n the order is its inside, its boundary, the gap, the
//! other surface, that surface's far side.
//!
//! - [`resolve_hit`]: a ray arriving at a contact point reports the surface that comes first
//!   on its side in that order (the dielectric's boundary when it travels along n, the other
//!   surface when it travels against n), not whichever of the two coincident triangles the
//!   rounding of the two intersection tests put nearer.
//! - [`through_contact`]: a direction leaving the dielectric's boundary into the gap meets the
//!   other surface at distance 0, which an offset ray origin would skip (the offset clears the
//!   rounding error of the point, 10⁻⁵–10⁻⁴ of a large floor triangle, and the other surface
//!   lies inside it). The gap's bounces are taken in place: the other surface's BSDF, then the
//!   dielectric's from outside, and so on, until a direction leaves the gap into the dielectric
//!   or through the other surface. Each of them is a path vertex (it counts towards the
//!   maximum depth as the vertices of a lifted block do); their next-event estimates are zero
//!   (a light sample from inside the gap is occluded by the dielectric around it), so none is
//!   taken, and the final direction carries MIS weight 1 as a delta continuation.

use super::bsdf_dispatch;
use super::continuation::exit_side;
use super::direction::sample_direction;
use super::surface::{SurfaceHit, surface_hit};
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::{Hit, Ray};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use radiant_scene::bsdf::BsdfSample;

/// Barycentric slack of [`inside`]: a point this far outside a partner (relative to its size)
/// still counts as in contact with it.
const SLACK: f32 = 1e-5;

/// The barycentrics (u, v) (weights 1 − u − v, u, v on the corners) of the projection of `p`
/// onto the plane of the triangle `corners`, if it lies inside the triangle (to `SLACK`).
#[inline]
pub fn inside(corners: [Vec3; 3], p: Vec3) -> Option<(f32, f32)> {
    let [a, b, c] = corners;
    let (e1, e2, q) = (b - a, c - a, p - a);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (q1, q2) = (q.dot(e1), q.dot(e2));
    let det = d11 * d22 - d12 * d12;
    if !(det > 0.0) {
        return None;
    }
    let u = (d22 * q1 - d12 * q2) / det;
    let v = (d11 * q2 - d12 * q1) / det;
    (u >= -SLACK && v >= -SLACK && u + v <= 1.0 + SLACK).then_some((u, v))
}

/// The hit `hit` of `ray` as the contact order has it: unchanged unless its triangle is in a
/// contact ([`radiant_scene::Contacts`]) whose partner covers the hit point, and the partner
/// comes first along the ray (see the module documentation); then the partner's hit at the
/// same distance. The loop and the wavefront integrators call it on every closest hit.
#[inline]
pub fn resolve_hit(scene: &Scene, ray: &Ray, hit: Hit) -> Hit {
    let contacts = scene.contacts();
    if contacts.is_empty()
        || hit.sphere().is_some()
        || hit.instance != radiant_geometry::NO_INSTANCE
    {
        return hit;
    }
    let partners = contacts.partners(hit.triangle);
    if partners.is_empty() {
        return hit;
    }
    let p = ray.at(hit.t);
    let hit_is_dielectric = contacts.is_dielectric(hit.triangle);
    for &o in partners {
        let Some((u, v)) = inside(scene.mesh.corners(o as usize), p) else {
            continue;
        };
        let g = if hit_is_dielectric { hit.triangle } else { o };
        let along_n = ray.direction.dot(scene.mesh.geometric_normal(g as usize)) > 0.0;
        // Travelling along the outward normal the ray leaves the dielectric: its boundary
        // first; against it, the other surface first.
        if along_n == hit_is_dielectric {
            return hit;
        }
        return Hit {
            t: hit.t,
            triangle: o,
            u,
            v,
            instance: hit.instance,
        };
    }
    hit
}

/// Where a walk through a contact's gap leaves it: the surface it leaves from, the world
/// direction and the normal of the side it leaves through, the product of the walk's sample
/// weights, and how many vertices the walk added (the other surface and the dielectric seen
/// from the gap, each counted once per visit).
#[derive(Clone, Copy, Debug)]
pub struct GapExit {
    /// The surface the walk leaves from.
    pub surface: SurfaceHit,
    /// The world direction (unit) it leaves along.
    pub wi: Vec3,
    /// The geometric normal of the side it leaves through (for the ray's offset).
    pub n: Vec3,
    /// The product of the sample weights f·cos/pdf, the entering sample's included.
    pub weight: Vec3,
    /// Vertices added to the path.
    pub vertices: u32,
}

/// The contact partner of dielectric vertex `s` that a direction `wi` (world) enters, with the
/// partner's and the dielectric's barycentrics of the point: `Some` when `s` is on a dielectric
/// triangle of a contact, `wi` leaves through its front (into the gap), and a partner covers
/// the point.
#[inline]
pub fn gap_entered(scene: &Scene, s: &SurfaceHit, wi: Vec3) -> Option<(u32, (f32, f32))> {
    let contacts = scene.contacts();
    if contacts.is_empty() || s.triangle >= radiant_geometry::SPHERE_ID {
        return None;
    }
    let partners = contacts.partners(s.triangle);
    if partners.is_empty() || !contacts.is_dielectric(s.triangle) {
        return None;
    }
    if !(wi.dot(scene.mesh.geometric_normal(s.triangle as usize)) > 0.0) {
        return None;
    }
    partners
        .iter()
        .find_map(|&o| inside(scene.mesh.corners(o as usize), s.p).map(|uv| (o, uv)))
}

/// The bounces in the gap of the contact between dielectric vertex `s` (segment `depth` just
/// traced) and partner triangle `f` at barycentrics `f_uv`, entered along world direction `wi`
/// with sample weight `weight` (see the module documentation). Each bounce draws two uniforms
/// (and a lobe uniform where its kind uses one). `None` when the path ends in the gap: a
/// bounce at the maximum depth, no sample, a zero weight, or a direction on the wrong side of
/// the geometric surface.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn through_contact(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    depth: u32,
    (f, f_uv): (u32, (f32, f32)),
    mut wi: Vec3,
    mut weight: Vec3,
    sampler: &mut impl Sampler,
) -> Option<GapExit> {
    let g = s.triangle;
    let n_out = scene.mesh.geometric_normal(g as usize);
    let g_uv = inside(scene.mesh.corners(g as usize), s.p).unwrap_or((0.0, 0.0));
    let mut vertex = depth;
    let at = |triangle: u32, (u, v): (f32, f32)| Hit {
        t: 0.0,
        triangle,
        u,
        v,
        instance: radiant_geometry::NO_INSTANCE,
    };
    loop {
        // The other surface, then the dielectric from the gap; a vertex at the maximum depth
        // only adds its emission (neither emits) and ends the path.
        for (triangle, uv) in [(f, f_uv), (g, g_uv)] {
            vertex += 1;
            if vertex >= strategy.max_depth {
                return None;
            }
            let surface = surface_hit(scene, wi, &at(triangle, uv));
            if !surface.reflects {
                return None;
            }
            let u = sampler.next_2d();
            let u_lobe = bsdf_dispatch::lobe_uniform(surface.material, sampler);
            let bs: BsdfSample = sample_direction(
                strategy.direction,
                &scene.materials,
                surface.material,
                surface.wo_local,
                u,
                u_lobe,
            )?;
            let (next, n) = exit_side(&surface, bs.wi)?;
            if bs.weight == Vec3::ZERO {
                return None;
            }
            weight *= bs.weight;
            // Out of the gap: through the other surface (along n) or into the dielectric
            // (against n).
            let leaves = if triangle == f {
                next.dot(n_out) > 0.0
            } else {
                next.dot(n_out) < 0.0
            };
            if leaves {
                return Some(GapExit {
                    surface,
                    wi: next,
                    n,
                    weight,
                    vertices: vertex - depth,
                });
            }
            wi = next;
        }
    }
}
