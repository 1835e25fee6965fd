//! Stage 5b: refill the wave with camera paths, in slot order, until the budget is spent.

use super::budget::{Budget, SlotCursor};
use super::paths::PathColumns;
use crate::pixel_filter::sample_film_position;
use crate::strategy::Strategy;
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_scene::Scene;
use std::ops::Range;

/// Appends camera paths for the slots of `pending`, first to last, until `paths` holds
/// `capacity` paths or `pending` is empty, advancing `pending.start`. Each path's stream is `IndependentSampler::new(pixel, sample,
/// seed)` and its first two numbers place the sample in the pixel, as in the loop integrator.
/// With `max_depth == 0` no segment is traced: the slots are skipped (their radiance is 0).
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
    let camera = &scene.camera;
    if paths.len() >= capacity || pending.start >= pending.end {
        return;
    }
    let mut cursor = SlotCursor::at(budget, pending.start);
    while paths.len() < capacity && cursor.slot < pending.end {
        let (x, y) = cursor.pixel;
        let mut sampler =
            IndependentSampler::new(budget.pixel_index(x, y), cursor.sample as u64, seed);
        let film = sample_film_position(strategy.pixel_filter, x, y, sampler.next_2d());
        paths.push_camera(
            cursor.slot,
            camera.position,
            camera.direction(film),
            sampler,
        );
        cursor.advance(budget);
    }
    pending.start = cursor.slot;
}
