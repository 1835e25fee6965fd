//! Memory and build time of a two-level BVH ([`Instances`]) against the same scene flattened
//! into one [`Bvh`]: `copies` instances (default 1000) of one OBJ mesh (default the Stanford
//! dragon, `/work/shared/data/dragon/dragon_vrip.obj`, 871 414 triangles) on a grid with
//! random rotations, and the first `flat` of them (default 16: 1000 full dragons, 871 M
//! triangles, need far more memory than a 24 GB machine has) transformed into world space and
//! built as one mesh. Memory is the BVH's `memory_bytes` (nodes plus triangle columns, which
//! hold the triangles) plus the caller's positions and indices; the flattened figure is also
//! extrapolated linearly to all copies.
//!
//! ```sh
//! cargo run --release -p radiant-benches --example instances_memory -- [obj] [copies] [flat]
//! ```

use glam::{Affine3A, Quat, Vec3, vec3};
use radiant_geometry::{BuildPreset, Bvh, Instances, Ray};
use std::time::Instant;

/// Positions and triangles of an OBJ file (every object's, tobj's triangulated single-index
/// form).
fn read_obj(path: &str) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (mut positions, mut indices) = (Vec::new(), Vec::new());
    for m in &models {
        let base = positions.len() as u32;
        positions.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| vec3(p[0], p[1], p[2])),
        );
        indices.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
    (positions, indices)
}

/// Instance `i`'s placement: a cell of a cubic grid (spacing three mesh extents), turned about
/// a fixed-seed axis.
fn placement(i: usize, side: usize, extent: f32) -> Affine3A {
    let cell = vec3(
        (i % side) as f32,
        ((i / side) % side) as f32,
        (i / (side * side)) as f32,
    );
    let h = (i as u32).wrapping_mul(0x9e37_79b9);
    let angle = (h >> 8) as f32 / (1u32 << 24) as f32 * std::f32::consts::TAU;
    Affine3A::from_rotation_translation(Quat::from_rotation_y(angle), cell * 3.0 * extent)
}

fn mib(bytes: usize) -> f64 {
    bytes as f64 / (1024.0 * 1024.0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("/work/shared/data/dragon/dragon_vrip.obj", |s| s.as_str());
    let copies: usize = args.get(2).map_or(1000, |s| s.parse().unwrap());
    let flat: usize = args.get(3).map_or(16, |s| s.parse().unwrap());
    let (positions, indices) = read_obj(path);
    let input_bytes = |p: usize, t: usize| p * 12 + t * 12;
    let lo = positions.iter().fold(Vec3::INFINITY, |m, &p| m.min(p));
    let hi = positions.iter().fold(Vec3::NEG_INFINITY, |m, &p| m.max(p));
    let extent = (hi - lo).max_element();
    let side = (copies as f64).cbrt().ceil() as usize;
    let placed: Vec<Affine3A> = (0..copies).map(|i| placement(i, side, extent)).collect();
    println!(
        "mesh {path}: {} triangles, {copies} instances",
        indices.len()
    );

    let start = Instant::now();
    let proto = Bvh::build(&positions, &indices, BuildPreset::Medium).unwrap();
    let proto_time = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let inst = Instances::build(vec![proto], &placed, &vec![0; copies]).unwrap();
    let top_time = start.elapsed().as_secs_f64();
    let two_level = inst.memory_bytes() + input_bytes(positions.len(), indices.len());
    println!(
        "two-level: {:.1} MiB (BVH {:.1} MiB + mesh {:.1} MiB), build {:.3} s (prototype {:.3} s + top {:.4} s)",
        mib(two_level),
        mib(inst.memory_bytes()),
        mib(input_bytes(positions.len(), indices.len())),
        proto_time + top_time,
        proto_time,
        top_time
    );

    let flat = flat.min(copies);
    let mut world = Vec::with_capacity(positions.len() * flat);
    let mut world_indices = Vec::with_capacity(indices.len() * flat);
    for m in &placed[..flat] {
        let base = world.len() as u32;
        world.extend(positions.iter().map(|&p| m.transform_point3(p)));
        world_indices.extend(indices.iter().map(|t| t.map(|v| v + base)));
    }
    let start = Instant::now();
    let bvh = Bvh::build(&world, &world_indices, BuildPreset::Medium).unwrap();
    let flat_time = start.elapsed().as_secs_f64();
    let flat_bytes = bvh.memory_bytes() + input_bytes(world.len(), world_indices.len());
    let scale = copies as f64 / flat as f64;
    println!(
        "flattened {flat} copies ({} triangles): {:.1} MiB (BVH {:.1} MiB), build {:.3} s; \
         extrapolated to {copies}: {:.0} MiB, {:.0} s",
        world_indices.len(),
        mib(flat_bytes),
        mib(bvh.memory_bytes()),
        flat_time,
        mib(flat_bytes) * scale,
        flat_time * scale
    );
    // The same hits on the copies both hold: a ray down onto each flattened instance.
    let mut agree = 0;
    for m in &placed[..flat] {
        let c = m.transform_point3(0.5 * (lo + hi));
        let ray = Ray::new(c + vec3(0.0, 2.0 * extent, 0.0), vec3(0.0, -1.0, 0.0));
        let (a, b) = (
            inst.intersect(&ray).map(|h| h.hit.t),
            bvh.intersect(&ray).map(|h| h.t),
        );
        agree += (a.is_some() == b.is_some()
            && a.zip(b).is_none_or(|(a, b)| (a - b).abs() <= 1e-3 * extent))
            as usize;
    }
    println!("hits agree on {agree} of {flat} probe rays");
}
