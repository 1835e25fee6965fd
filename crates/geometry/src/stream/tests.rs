use glam::Vec3;

use crate::testing::{Mesh, Rng, icosphere, random_mesh};
use crate::{BuildPreset, Bvh, Kernel, Ray};

/// Packets of every size 1..=8, from `rays` in order, must answer exactly as the single-ray
/// queries do; returns how many rays hit (so callers can check the set is not trivial).
fn check(bvh: &Bvh, rays: &[Ray]) -> usize {
    let mut hits = 0;
    let mut start = 0;
    let mut size = 1;
    while start < rays.len() {
        let end = (start + size).min(rays.len());
        let packet = &rays[start..end];
        let mut got = [None; 8];
        bvh.intersect_packet(packet, &mut got);
        let blocked = bvh.occluded_packet(packet);
        for (i, ray) in packet.iter().enumerate() {
            let want = bvh.intersect(ray);
            assert_eq!(got[i], want, "ray {} {ray:?}", start + i);
            assert_eq!(
                blocked >> i & 1 == 1,
                bvh.occluded(ray),
                "ray {} {ray:?}",
                start + i
            );
            hits += want.is_some() as usize;
        }
        assert_eq!(u32::from(blocked) >> packet.len(), 0);
        start = end;
        size = size % 8 + 1;
    }
    hits
}

fn bvh_of(mesh: &Mesh) -> Bvh {
    Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap()
}

#[test]
fn incoherent_rays_match_single_rays() {
    let mut rng = Rng::new(3);
    let bvh = bvh_of(&random_mesh(&mut rng, 4000, 1.0, Vec3::ZERO));
    let rays: Vec<Ray> = (0..6000)
        .map(|_| {
            let o = 2.0 * rng.vec3(-1.0, 1.0);
            Ray::with_interval(o, rng.direction(), rng.range(0.0, 0.2), rng.range(0.0, 4.0))
        })
        .collect();
    let hits = check(&bvh, &rays);
    assert!(hits > 1000 && hits < 5000, "{hits} hits: a poor test set");
}

#[test]
fn coherent_rays_through_shared_edges_and_vertices_match() {
    // Rays from one point aimed at the sphere's vertices and edge midpoints: the watertight
    // test's f64 fallback (an edge function exactly zero) and ties between triangles.
    let mesh = icosphere(3).transformed(1.5, Vec3::new(0.1, -0.2, 0.3));
    let bvh = bvh_of(&mesh);
    let origin = Vec3::new(0.3, 0.1, -4.0);
    let mut rays = Vec::new();
    for [a, b] in mesh.edges().into_iter().take(3000) {
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        for target in [pa, 0.5 * (pa + pb)] {
            rays.push(Ray::new(origin, target - origin));
        }
    }
    let hits = check(&bvh, &rays);
    assert!(hits > rays.len() / 2, "{hits} of {} hit", rays.len());
}

#[test]
fn invalid_rays_scaled_meshes_and_both_kernels() {
    let mut rng = Rng::new(11);
    for (scale, offset) in [
        (1.0, Vec3::ZERO),
        (1e-20, Vec3::splat(1e-19)),
        (1e6, Vec3::splat(3e6)),
    ] {
        let mesh = random_mesh(&mut rng, 500, 1.0, Vec3::ZERO).transformed(scale, offset);
        let mut bvh = bvh_of(&mesh);
        let mut rays: Vec<Ray> = (0..800)
            .map(|_| {
                let o = offset + 2.0 * scale * rng.vec3(-1.0, 1.0);
                Ray::new(o, rng.direction())
            })
            .collect();
        rays[3] = Ray::new(Vec3::NAN, Vec3::X);
        rays[10] = Ray::new(Vec3::ZERO, Vec3::ZERO);
        rays[17] = Ray::with_interval(Vec3::ZERO, Vec3::X, 2.0, 1.0);
        rays[20] = Ray::new(Vec3::ZERO, Vec3::new(0.0, -0.0, 1.0));
        check(&bvh, &rays);
        assert!(bvh.set_kernel(Kernel::Scalar));
        check(&bvh, &rays);
    }
}

#[test]
fn empty_packets_and_a_failing_comparison() {
    let mut rng = Rng::new(5);
    let bvh = bvh_of(&random_mesh(&mut rng, 200, 1.0, Vec3::ZERO));
    assert_eq!(bvh.occluded_packet(&[]), 0);
    // Negative control: the check sees a wrong answer (a ray swapped between lanes).
    let a = Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z);
    let b = Ray::new(Vec3::new(5.0, 5.0, -3.0), Vec3::X);
    let mut got = [None; 8];
    bvh.intersect_packet(&[b, a], &mut got);
    assert!(bvh.intersect(&a).is_some());
    assert_ne!(got[0], bvh.intersect(&a));
}
