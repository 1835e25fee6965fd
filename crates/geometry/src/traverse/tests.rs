//! Watertightness of the whole engine (conservative box test plus watertight triangle test):
//! rays from inside a closed icosphere aimed exactly at its vertices and edge midpoints, where
//! neighbouring triangles meet, must all hit.

use glam::Vec3;
use rayon::prelude::*;

use crate::testing::{Rng, icosphere};
use crate::{BuildPreset, Bvh, Ray};

/// Shoots `rays` rays from random points well inside the sphere at vertices and edge midpoints
/// of the mesh `scale * sphere + translate`, and returns how many missed.
fn leaks(scale: f32, translate: Vec3, rays: usize) -> usize {
    let mesh = icosphere(5).transformed(scale, translate);
    assert!(mesh.indices.len() >= 20 * 4usize.pow(5));
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let mut targets = mesh.positions.clone();
    targets.extend(
        mesh.edges()
            .iter()
            .map(|e| 0.5 * (mesh.positions[e[0] as usize] + mesh.positions[e[1] as usize])),
    );
    (0..rays)
        .into_par_iter()
        .chunks(4096)
        .map(|chunk| {
            let mut rng = Rng::new(chunk[0] as u64);
            chunk
                .iter()
                .filter(|&&i| {
                    // |origin - centre| <= 0.5 * sqrt(3) < 0.98, the smallest face distance of the sphere.
                    let origin = translate + scale * 0.5 * rng.vec3(-1.0, 1.0);
                    let ray = Ray::new(origin, targets[i % targets.len()] - origin);
                    bvh.intersect(&ray).is_none()
                })
                .count()
        })
        .sum()
}

#[test]
fn closed_icosphere_does_not_leak() {
    assert_eq!(leaks(1.0, Vec3::ZERO, 1_000_000), 0);
}

#[test]
fn closed_icosphere_far_from_the_origin_does_not_leak() {
    let far = Vec3::splat(1e5);
    assert_eq!(leaks(1.0, far, 1_000_000), 0, "translated by 1e5");
    assert_eq!(
        leaks(1e3, far, 1_000_000),
        0,
        "scaled by 1e3, translated by 1e5"
    );
}

#[test]
fn tiny_closed_icosphere_does_not_leak() {
    // At 1e-3 scale a 1e5 translation would leave less than one ulp per triangle edge, so the
    // small sphere is tested near (1, 1, 1) where f32 still resolves it.
    assert_eq!(leaks(1e-3, Vec3::ZERO, 1_000_000), 0, "scaled by 1e-3");
    assert_eq!(
        leaks(1e-3, Vec3::ONE, 1_000_000),
        0,
        "scaled by 1e-3, translated by 1"
    );
}

#[test]
fn leak_counter_detects_a_hole() {
    // Negative control: remove one triangle and aim at its centre; nearly every ray must leak.
    let mut mesh = icosphere(2);
    let hole = mesh.triangle(0);
    mesh.indices.remove(0);
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let centre = (hole[0] + hole[1] + hole[2]) / 3.0;
    let mut rng = Rng::new(1);
    let missed = (0..1000)
        .filter(|_| {
            let origin = 0.3 * rng.vec3(-1.0, 1.0);
            bvh.intersect(&Ray::new(origin, centre - origin)).is_none()
        })
        .count();
    assert!(
        missed > 990,
        "only {missed} of 1000 rays escaped through the hole"
    );
}
