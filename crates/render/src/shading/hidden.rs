//! `hide_emitters`: camera rays that do not see emitting shapes.
//!
//! Mitsuba 3.9.1's path integrator with `hide_emitters` lets a camera ray pass through emitting
//! shapes to what lies behind them (its render of `tests/scenes/mitsuba-xml/hide_emitters.xml`
//! shows the floor where the glowing ball is) and hides the background a camera ray misses
//! into ([`Strategy::sees_emission`]); every later ray, and the light the emitters cast, is
//! unchanged. Both integrators call [`past_hidden_emitters`] on the camera ray's hit.

use super::sphere_surface::sphere_surface_hit;
use super::surface::SurfaceHit;
use super::triangle_table::TriangleTable;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::{Ray, offset_ray_origin_with_error};
use radiant_scene::Scene;

/// The most emitting surfaces one camera ray passes through; a ray that would cross more ends
/// there (a guard against an offset that fails to leave its surface, which would otherwise
/// find the same hit forever).
pub const MAX_HIDDEN_CROSSINGS: u32 = 64;

/// Whether the hit `s` of a ray at `depth` (1 for the camera ray) is passed through: an
/// emitting shape seen by a camera ray under `hide_emitters`.
#[inline(always)]
pub fn is_hidden(strategy: &Strategy, depth: u32, s: &SurfaceHit) -> bool {
    strategy.hide_emitters && depth == 1 && s.light.is_some()
}

/// The first surface camera ray direction `direction` sees past the hidden emitting surface
/// `s` ([`is_hidden`]): rays go on in the same direction from each hidden hit point, offset past
/// its error bound to the far side, until they hit a shape that does not emit. `None` when a
/// ray leaves the scene (the background it sees is hidden too) or after
/// [`MAX_HIDDEN_CROSSINGS`]. Surfaces are built through `triangles`, as the loop integrator
/// builds them (the same bits as the wavefront's surface kernel).
pub fn past_hidden_emitters(
    scene: &Scene,
    triangles: &mut TriangleTable,
    direction: Vec3,
    s: &SurfaceHit,
) -> Option<SurfaceHit> {
    let mut s = *s;
    for _ in 0..MAX_HIDDEN_CROSSINGS {
        // `s.ng` faces the viewer: the far side is −ng.
        let ray = Ray::new(
            offset_ray_origin_with_error(s.p, s.p_error, -s.ng),
            direction,
        );
        crate::control::count_rays(1);
        let hit = scene.intersect(&ray)?;
        s = match hit.sphere() {
            None => triangles.surface_hit(scene, ray.direction, &hit),
            Some(k) => sphere_surface_hit(scene, ray.origin, ray.direction, k, &hit),
        };
        if s.light.is_none() {
            return Some(s);
        }
    }
    None
}
