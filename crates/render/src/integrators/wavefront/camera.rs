//! Stage 5b: refill the wave with camera paths, in slot order, until the budget is spent.

use super::budget::{Budget, SlotCursor};
use super::lane_columns::WAVE_SIZE;
use super::paths::{CameraOrigins, PathColumns};
use crate::pixel_filter::sample_film_position;
use crate::strategy::Strategy;
use glam::Vec2;
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use radiant_scene::camera::Projection;
use std::ops::Range;

/// Appends camera paths for the slots of `pending`, first to last, until `paths` holds
/// `capacity` paths (at most [`WAVE_SIZE`]) or `pending` is empty, advancing `pending.start`.
/// Each path's stream is `strategy.path_sampler(pixel, sample, seed)` and its first two
/// numbers place the sample in the pixel, as in the loop integrator.
/// With `max_depth == 0` no segment is traced: the slots are skipped (their radiance is 0).
///
/// Column by column: the streams, their first draws (the column kernel of [`super::ahead`]) and
/// the film positions first, then the camera directions
/// as one loop over the new rows (the same `Camera::direction` per row, so the same bits), then
/// the constant columns, each appended in one piece.
pub fn refill(
    scene: &Scene,
    strategy: &Strategy,
    seed: u64,
    budget: &Budget,
    pending: &mut Range<u32>,
    capacity: usize,
    paths: &mut PathColumns,
) {
    if strategy.max_depth == 0 {
        pending.start = pending.end;
        return;
    }
    let room = capacity.min(WAVE_SIZE).saturating_sub(paths.len());
    let n = room.min(pending.len());
    if n == 0 {
        return;
    }
    let camera = &scene.camera;
    if camera.projection == Projection::Pinhole {
        // The streams, then their first requests drawn ahead by the column kernel, then the
        // film positions from them.
        let mut pixels = [(0u32, 0u32); WAVE_SIZE];
        let mut cursor = SlotCursor::at(budget, pending.start);
        paths.sampler.extend(pixels[..n].iter_mut().map(|p| {
            *p = cursor.pixel;
            let (x, y) = cursor.pixel;
            let sampler =
                strategy.path_sampler(budget.pixel_index(x, y), cursor.sample as u64, seed);
            cursor.advance(budget);
            sampler
        }));
        let first = paths.len();
        paths.ahead.fill(&paths.sampler, first..first + n, 1);
        let mut film = [Vec2::ZERO; WAVE_SIZE];
        for (k, (f, &(x, y))) in film[..n].iter_mut().zip(&pixels[..n]).enumerate() {
            let u = paths.stream(first + k).next_2d();
            *f = sample_film_position(strategy.placement(), x, y, u);
        }
        let mut d = [[0.0f32; WAVE_SIZE]; 3];
        for (k, &f) in film[..n].iter().enumerate() {
            let v = camera.direction(f);
            (d[0][k], d[1][k], d[2][k]) = (v.x, v.y, v.z);
        }
        let directions = [&d[0][..n], &d[1][..n], &d[2][..n]];
        paths.extend_camera(
            pending.start,
            CameraOrigins::Shared(camera.position),
            directions,
        );
        pending.start = cursor.slot;
        return;
    }
    // A lens or an orthographic camera: each ray its own origin, as the loop draws it.
    let (mut o, mut d) = ([[0.0f32; WAVE_SIZE]; 3], [[0.0f32; WAVE_SIZE]; 3]);
    let mut cursor = SlotCursor::at(budget, pending.start);
    let mut k = 0;
    paths.sampler.extend(std::iter::from_fn(|| {
        if k == n {
            return None;
        }
        let (x, y) = cursor.pixel;
        let mut sampler =
            strategy.path_sampler(budget.pixel_index(x, y), cursor.sample as u64, seed);
        let f = sample_film_position(strategy.placement(), x, y, sampler.next_2d());
        let (origin, direction) = camera.sample_ray(f, &mut sampler);
        (o[0][k], o[1][k], o[2][k]) = (origin.x, origin.y, origin.z);
        (d[0][k], d[1][k], d[2][k]) = (direction.x, direction.y, direction.z);
        cursor.advance(budget);
        k += 1;
        Some(sampler)
    }));
    let origins = [&o[0][..n], &o[1][..n], &o[2][..n]];
    let directions = [&d[0][..n], &d[1][..n], &d[2][..n]];
    paths.extend_camera(pending.start, CameraOrigins::PerPath(origins), directions);
    pending.start = cursor.slot;
}
