//! Stage 1: the closest hit of every path's ray, as one stream: sorted into coherent order and
//! traced in packets of eight.

use super::order::{Bounds, sort_by_key};
use super::paths::PathColumns;
use radiant_geometry::{HitBatch, PACKET, Ray};
use radiant_scene::Scene;

/// Reused buffers of the ray ordering.
#[derive(Clone, Debug, Default)]
pub struct TraceScratch {
    pub(super) keys: Vec<u32>,
    pub(super) order: Vec<u32>,
    pub(super) scratch: Vec<u32>,
}

/// Fills `hits` with the closest hit of each path's ray `[0, ∞)` (row for row), tracing the rays
/// sorted by [`Bounds::key`], eight at a time ([`radiant_geometry::Bvh::intersect_packet`]).
pub fn trace_closest(
    scene: &Scene,
    bounds: &Bounds,
    paths: &PathColumns,
    hits: &mut HitBatch,
    buffers: &mut TraceScratch,
) {
    let n = paths.len();
    crate::control::count_rays(n as u64);
    buffers.keys.clear();
    buffers.keys.extend(
        paths
            .origin
            .iter()
            .zip(&paths.direction)
            .map(|(&o, &d)| bounds.key(o, d)),
    );
    sort_by_key(&buffers.keys, &mut buffers.order, &mut buffers.scratch);
    hits.t.resize(n, 0.0);
    hits.triangle.resize(n, 0);
    hits.u.resize(n, 0.0);
    hits.v.resize(n, 0.0);
    let mut rays = [Ray::new(glam::Vec3::ZERO, glam::Vec3::Z); PACKET];
    let mut found = [None; PACKET];
    for packet in buffers.order.chunks(PACKET) {
        for (ray, &row) in rays.iter_mut().zip(packet) {
            let i = row as usize;
            *ray = Ray::new(paths.origin[i], paths.direction[i]);
        }
        scene
            .bvh
            .intersect_packet(&rays[..packet.len()], &mut found);
        for (hit, &row) in found.iter().zip(packet) {
            let i = row as usize;
            let (t, id, u, v) = match hit {
                Some(h) => (h.t, h.triangle, h.u, h.v),
                None => (f32::INFINITY, HitBatch::MISS, 0.0, 0.0),
            };
            hits.t[i] = t;
            hits.triangle[i] = id;
            hits.u[i] = u;
            hits.v[i] = v;
        }
    }
}
