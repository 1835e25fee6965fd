//! The two-level tree against the flattened mesh (every instance's triangles transformed into
//! world space and tested one by one), watertightness far from the origin, and the errors.

use glam::{Affine3A, Quat, Vec3, vec3};
use proptest::prelude::*;
use rayon::prelude::*;

use crate::testing::{Mesh, Rng, brute_force, icosphere, random_mesh};
use crate::triangle::{WatertightRay, intersect, is_degenerate};
use crate::{BuildPreset, Bvh, InstanceError, Instances, Ray, transform_point_with_error};

/// A random affine map: rotation, per-axis scale in [0.25, 4) (a mirror now and then) and a
/// translation within `reach`.
fn random_affine(rng: &mut Rng, reach: f32) -> Affine3A {
    let axis = rng.direction();
    let angle = rng.range(0.0, std::f32::consts::TAU);
    let mut scale = vec3(
        2f32.powf(rng.range(-2.0, 2.0)),
        2f32.powf(rng.range(-2.0, 2.0)),
        2f32.powf(rng.range(-2.0, 2.0)),
    );
    if rng.below(4) == 0 {
        scale.x = -scale.x;
    }
    Affine3A::from_scale_rotation_translation(
        scale,
        Quat::from_axis_angle(axis, angle),
        rng.vec3(-reach, reach),
    )
}

/// The flattened scene: each instance's prototype triangles transformed into world space, in
/// instance order; `ids[k]` = (instance, prototype triangle) of flattened triangle `k`.
fn flatten(protos: &[Mesh], to_world: &[Affine3A], which: &[u32]) -> (Mesh, Vec<(u32, u32)>) {
    let mut flat = Mesh::default();
    let mut ids = Vec::new();
    for (i, (m, &p)) in to_world.iter().zip(which).enumerate() {
        let mesh = &protos[p as usize];
        let base = flat.positions.len() as u32;
        flat.positions
            .extend(mesh.positions.iter().map(|&q| m.transform_point3(q)));
        // A triangle degenerate in object space is never hit there; rounding may unflatten
        // its world copy, so the reference drops it too.
        flat.indices.extend(mesh.indices.iter().map(|t| {
            let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
            if is_degenerate(a, b, c) {
                [base; 3]
            } else {
                t.map(|v| v + base)
            }
        }));
        ids.extend((0..mesh.indices.len() as u32).map(|t| (i as u32, t)));
    }
    (flat, ids)
}

/// How far the hit at barycentrics (`u`, `v`) of flattened triangle `k` is from the
/// triangle's nearest edge, measured across the ray (times the cosine to the plane: a grazing
/// ray crosses the triangle for a tiny turn), relative to the point's magnitude.
fn edge_room(flat: &Mesh, ray: &Ray, k: usize, u: f32, v: f32) -> f32 {
    let [a, b, c] = flat.triangle(k);
    let p = (1.0 - u - v) * a + u * b + v * c;
    let to_line = |x: Vec3, y: Vec3| {
        let e = (y - x).normalize_or_zero();
        let w = p - x;
        (w - e * w.dot(e)).length()
    };
    let cos = (b - a)
        .cross(c - a)
        .normalize_or_zero()
        .dot(ray.direction.normalize())
        .abs();
    to_line(a, b).min(to_line(b, c)).min(to_line(c, a)) * cos / p.length().max(1.0)
}

/// Whether the flattened mesh's answer for triangle `k` is within rounding of flipping: the
/// ray misses it or hits it within [`ROOM`] of an edge.
fn flips(flat: &Mesh, ray: &Ray, k: usize) -> bool {
    let [a, b, c] = flat.triangle(k);
    let w = WatertightRay::new(ray.origin, ray.direction);
    intersect(&w, a, b, c, ray.tmin, f32::INFINITY)
        .is_none_or(|h| edge_room(flat, ray, k, h.u, h.v) < ROOM)
}

/// Whether distances `a` and `b` along `ray` to flattened triangle `k` agree within rounding:
/// their points' gap across the triangle's plane (the distance along the ray times the cosine
/// to the plane, since a grazing ray's distance is ill-conditioned) within [`ROOM`].
fn same_distance(flat: &Mesh, ray: &Ray, k: usize, a: f32, b: f32) -> bool {
    let [p, q, r] = flat.triangle(k);
    let cos = (q - p)
        .cross(r - p)
        .normalize_or_zero()
        .dot(ray.direction.normalize())
        .abs();
    let gap = (a - b).abs() * ray.direction.length() * cos;
    gap <= ROOM * ray.at(a).length().max(1.0) || (a - b).abs() <= REL * a.abs().max(1e-3)
}

/// Tolerances for the transform's rounding: a hit within `ROOM` (relative) of an edge may be
/// lost or gained, and distances agree to `REL`.
const ROOM: f32 = 1e-4;
const REL: f32 = 1e-3;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random instances of random triangle soups: the same closest hit (instance, triangle)
    /// and occlusion as the flattened mesh tested brute force, up to hits within rounding of
    /// an edge or of a tie.
    #[test]
    fn matches_the_flattened_mesh(seed in any::<u64>(), n_proto in 1usize..4, n_inst in 1usize..40) {
        let mut rng = Rng::new(seed);
        let protos: Vec<Mesh> = (0..n_proto)
            .map(|_| {
                let n = 1 + rng.below(200);
                random_mesh(&mut rng, n, 1.0, Vec3::ZERO)
            })
            .collect();
        let bvhs = protos
            .iter()
            .map(|m| Bvh::build(&m.positions, &m.indices, BuildPreset::Medium).unwrap())
            .collect();
        let to_world: Vec<Affine3A> = (0..n_inst).map(|_| random_affine(&mut rng, 8.0)).collect();
        let which: Vec<u32> = (0..n_inst).map(|_| rng.below(n_proto) as u32).collect();
        let inst = Instances::build(bvhs, &to_world, &which).unwrap();
        let (flat, ids) = flatten(&protos, &to_world, &which);
        let mut hits = 0;
        for _ in 0..200 {
            let origin = rng.vec3(-12.0, 12.0);
            // Half the rays aim at a flattened triangle, so most hit something.
            let direction = if rng.below(2) == 0 && !flat.indices.is_empty() {
                let k = rng.below(flat.indices.len());
                rng.on_triangle(flat.triangle(k)) - origin
            } else {
                rng.direction()
            };
            let tmax = if rng.below(3) == 0 { rng.range(0.0, 2.0) } else { f32::INFINITY };
            let ray = Ray::with_interval(origin, direction, 0.0, tmax);
            let got = inst.intersect(&ray);
            let want = brute_force(&flat, &ray);
            match (got, want) {
                (None, None) => {}
                (Some(g), Some(w)) => {
                    hits += 1;
                    let k = ids.iter().position(|&x| x == (g.instance, g.hit.triangle)).unwrap();
                    if k == w.triangle as usize {
                        prop_assert!(same_distance(&flat, &ray, k, g.hit.t, w.t), "{g:?} vs {w:?}");
                    } else {
                        // A different triangle: a near-tie, or one of the two hits grazes an edge.
                        let tie = same_distance(&flat, &ray, k, g.hit.t, w.t)
                            || same_distance(&flat, &ray, w.triangle as usize, g.hit.t, w.t);
                        let grazing = edge_room(&flat, &ray, k, g.hit.u, g.hit.v) < ROOM
                            || flips(&flat, &ray, w.triangle as usize);
                        prop_assert!(tie || grazing, "{g:?} vs {w:?}");
                    }
                }
                (Some(g), None) => {
                    let k = ids.iter().position(|&x| x == (g.instance, g.hit.triangle)).unwrap();
                    // Only a grazing hit (near an edge, or at the end of the interval) may
                    // appear that the flattened test misses.
                    prop_assert!(
                        edge_room(&flat, &ray, k, g.hit.u, g.hit.v) < ROOM
                            || (g.hit.t - tmax).abs() <= REL * tmax,
                        "{g:?} missing from the flattened mesh"
                    );
                }
                (None, Some(w)) => {
                    prop_assert!(
                        flips(&flat, &ray, w.triangle as usize) || (w.t - tmax).abs() <= REL * tmax,
                        "{w:?} missed by the instances"
                    );
                }
            }
            // Occlusion agrees with the closest hit, away from the interval's end.
            let occluded = inst.occluded(&ray);
            prop_assert_eq!(occluded, got.is_some(), "{:?}", ray);
        }
        // Not vacuous: rays aimed at triangles hit.
        let live = (0..flat.indices.len())
            .filter(|&k| {
                let [a, b, c] = flat.triangle(k);
                !is_degenerate(a, b, c)
            })
            .count();
        prop_assert!(hits > 0 || live < 20, "{hits} hits on {live} triangles");
    }
}

/// A closed icosphere instanced at `to_world`: rays from random points well inside it (in
/// object space) aimed at its world-space vertices and edge midpoints; returns the misses.
fn leaks(mesh: &Mesh, to_world: Affine3A, rays: usize) -> usize {
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let inst = Instances::build(vec![bvh], &[to_world], &[0]).unwrap();
    let mut targets = mesh.positions.clone();
    targets.extend(
        mesh.edges()
            .iter()
            .map(|e| 0.5 * (mesh.positions[e[0] as usize] + mesh.positions[e[1] as usize])),
    );
    let targets: Vec<Vec3> = targets
        .iter()
        .map(|&p| to_world.transform_point3(p))
        .collect();
    (0..rays)
        .into_par_iter()
        .chunks(4096)
        .map(|chunk| {
            let mut rng = Rng::new(chunk[0] as u64);
            chunk
                .iter()
                .filter(|&&i| {
                    let origin = to_world.transform_point3(0.5 * rng.vec3(-1.0, 1.0));
                    let ray = Ray::new(origin, targets[i % targets.len()] - origin);
                    inst.intersect(&ray).is_none() || !inst.occluded(&ray)
                })
                .count()
        })
        .sum()
}

#[test]
fn instanced_icosphere_far_from_the_origin_does_not_leak() {
    let mesh = icosphere(5);
    let rotation = Quat::from_axis_angle(vec3(1.0, 2.0, 3.0).normalize(), 0.7);
    for (scale, far) in [(1.0, 1e5), (1e3, 1e5), (1.0, 0.0)] {
        let m = Affine3A::from_scale_rotation_translation(
            vec3(scale, 0.5 * scale, 2.0 * scale),
            rotation,
            Vec3::splat(far),
        );
        assert_eq!(
            leaks(&mesh, m, 400_000),
            0,
            "scale {scale}, translated by {far}"
        );
    }
}

#[test]
fn leak_counter_detects_a_hole_in_an_instance() {
    // Negative control: one triangle removed, rays aimed at its centre escape.
    let mut mesh = icosphere(2);
    let hole = mesh.triangle(0);
    mesh.indices.remove(0);
    let m = Affine3A::from_translation(Vec3::splat(1e5));
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let inst = Instances::build(vec![bvh], &[m], &[0]).unwrap();
    let centre = m.transform_point3((hole[0] + hole[1] + hole[2]) / 3.0);
    let mut rng = Rng::new(1);
    let missed = (0..1000)
        .filter(|_| {
            let origin = m.transform_point3(0.3 * rng.vec3(-1.0, 1.0));
            inst.intersect(&Ray::new(origin, centre - origin)).is_none()
        })
        .count();
    assert!(missed > 990, "only {missed} of 1000 rays escaped");
}

#[test]
fn an_identity_instance_gives_the_prototypes_hits_bit_for_bit() {
    let mut rng = Rng::new(7);
    let mesh = random_mesh(&mut rng, 500, 1.0, Vec3::ZERO);
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let inst = Instances::build(vec![bvh.clone()], &[Affine3A::IDENTITY], &[0]).unwrap();
    let mut hits = 0;
    for _ in 0..2000 {
        let o = rng.vec3(-2.0, 2.0);
        let ray = Ray::new(o, rng.vec3(-1.0, 1.0) - o);
        let want = bvh.intersect(&ray);
        hits += want.is_some() as usize;
        assert_eq!(
            inst.intersect(&ray).map(|h| crate::Hit {
                instance: crate::NO_INSTANCE,
                ..h.hit
            }),
            want
        );
        assert_eq!(inst.occluded(&ray), bvh.occluded(&ray));
    }
    assert!(hits > 500, "{hits}");
}

#[test]
fn instances_share_one_prototype_in_memory() {
    let mesh = icosphere(4);
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let one = bvh.memory_bytes();
    let placed: Vec<Affine3A> = (0..1000)
        .map(|i| Affine3A::from_translation(vec3(3.0 * i as f32, 0.0, 0.0)))
        .collect();
    let inst = Instances::build(vec![bvh], &placed, &vec![0; 1000]).unwrap();
    assert!(
        inst.memory_bytes() < one + 1000 * 300,
        "{} vs {one}",
        inst.memory_bytes()
    );
    // And every copy is there: a ray down onto each hits that instance.
    for i in 0..1000u32 {
        let ray = Ray::new(vec3(3.0 * i as f32, 5.0, 0.0), vec3(0.0, -1.0, 0.0));
        assert_eq!(inst.intersect(&ray).unwrap().instance, i);
    }
}

#[test]
fn bad_instances_are_rejected_by_index() {
    let mesh = icosphere(1);
    let bvh = || Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Fast).unwrap();
    let err = Instances::build(vec![bvh()], &[Affine3A::IDENTITY; 2], &[0, 1]).unwrap_err();
    assert_eq!(
        err,
        InstanceError::NoSuchPrototype {
            instance: 1,
            prototype: 1,
            count: 1
        }
    );
    assert!(err.to_string().contains("instance 1"), "{err}");
    let flat = Affine3A::from_scale(vec3(1.0, 0.0, 1.0));
    let err = Instances::build(vec![bvh()], &[Affine3A::IDENTITY, flat], &[0, 0]).unwrap_err();
    assert_eq!(err, InstanceError::SingularTransform { instance: 1 });
    let empty = Instances::build(vec![bvh()], &[], &[]).unwrap();
    assert!(empty.intersect(&Ray::new(Vec3::ZERO, Vec3::X)).is_none());
}

#[test]
fn transformed_points_lie_within_their_error_bound() {
    let mut rng = Rng::new(3);
    let mut widest = 0f64;
    for _ in 0..20_000 {
        let m = random_affine(&mut rng, 1e4);
        let p = rng.vec3(-1e3, 1e3);
        let e = rng.vec3(0.0, 1e-2);
        // The true image of some point within the error box, in f64.
        let q = p + e * rng.vec3(-1.0, 1.0);
        let (image, err) = transform_point_with_error(&m, p, e);
        let m64 = glam::DAffine3::from_cols_array(&m.to_cols_array().map(f64::from));
        let exact = m64.transform_point3(q.as_dvec3());
        let off = (exact - image.as_dvec3()).abs();
        assert!(off.cmple(err.as_dvec3()).all(), "{off:?} outside {err:?}");
        widest = widest.max((off / err.as_dvec3()).max_element());
    }
    // Negative control: the bound is not vacuous (some points come within a tenth of it).
    assert!(widest > 0.1, "{widest}");
}
