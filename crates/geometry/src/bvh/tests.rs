//! The BVH against the brute-force reference, and the kernels against each other.

use glam::{Vec3, vec3};
use proptest::prelude::*;

use crate::testing::{Mesh, Rng, brute_force, brute_force_one, random_mesh};
use crate::{
    BuildPreset, Bvh, Hit, HitBatch, Kernel, Ray, RayBatch, SPHERE_ID, Sphere, WideCollapse,
};

/// Rays of every kind the acceptance criteria name: random, starting on triangles, aimed at
/// vertices (where triangles share edges and corners), and bounded segments.
fn test_rays(rng: &mut Rng, mesh: &Mesh, scale: f32, center: Vec3, n: usize) -> Vec<Ray> {
    (0..n)
        .map(|k| {
            let tri = mesh.triangle(rng.below(mesh.indices.len()));
            let origin = match k % 3 {
                0 => center + 2.0 * scale * rng.vec3(-1.0, 1.0),
                1 => rng.on_triangle(tri),
                _ => center + 0.5 * scale * rng.vec3(-1.0, 1.0),
            };
            let direction = match k % 4 {
                0 | 1 => rng.direction(),
                2 => mesh.positions[rng.below(mesh.positions.len())] - origin,
                _ => rng.on_triangle(tri) - origin,
            };
            let tmax = if k % 5 == 0 {
                rng.range(0.0, 1.5)
            } else {
                f32::INFINITY
            };
            // Mostly `tmin = 0`; some rays also accept hits behind the origin (the box test
            // then widens with the general form, see `NodeTest::hits`) or start ahead of it.
            let tmin = match k % 7 {
                0 => -rng.range(0.0, 1.5),
                1 => rng.range(0.0, 0.5).min(tmax),
                _ => 0.0,
            };
            Ray::with_interval(origin, direction, tmin, tmax)
        })
        .collect()
}

/// Checks one ray: closest t within 1e-5 relative, the same triangle unless the reference hits
/// the reported triangle within that tolerance too (a tie), and occlusion agreeing.
fn check_ray(bvh: &Bvh, mesh: &Mesh, ray: &Ray) -> Result<(), TestCaseError> {
    let want = brute_force(mesh, ray);
    let got = bvh.intersect(ray);
    match (want, got) {
        (None, None) => {}
        (Some(w), Some(g)) => {
            let tol = 1e-5 * w.t.abs().max(f32::MIN_POSITIVE);
            prop_assert!(
                (g.t - w.t).abs() <= tol,
                "t {} vs reference {} for {ray:?}",
                g.t,
                w.t
            );
            if g.triangle != w.triangle {
                let own = brute_force_one(mesh, ray, g.triangle);
                prop_assert!(
                    own.is_some_and(|t| (t - w.t).abs() <= tol),
                    "triangle {} vs reference {} (t {}) for {ray:?}",
                    g.triangle,
                    w.triangle,
                    w.t
                );
            }
        }
        (w, g) => prop_assert!(false, "reference {w:?} but BVH {g:?} for {ray:?}"),
    }
    prop_assert_eq!(bvh.occluded(ray), want.is_some(), "occlusion of {:?}", ray);
    Ok(())
}

fn same_hit(a: Option<Hit>, b: Option<Hit>) -> bool {
    let bits =
        |h: Option<Hit>| h.map(|h| (h.t.to_bits(), h.triangle, h.u.to_bits(), h.v.to_bits()));
    bits(a) == bits(b)
}

fn preset() -> impl Strategy<Value = BuildPreset> {
    prop::sample::select(BuildPreset::ALL.to_vec())
}

fn collapse() -> impl Strategy<Value = WideCollapse> {
    prop::sample::select(WideCollapse::ALL.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn matches_brute_force(
        seed in any::<u64>(),
        n in 1usize..2000,
        scale_exp in -6i32..7,
        far in any::<bool>(),
        preset in preset(),
        collapse in collapse(),
    ) {
        let mut rng = Rng::new(seed);
        let scale = 10f32.powi(scale_exp);
        let center = if far { rng.vec3(-1.0, 1.0) * 1e3 * scale.max(1.0) } else { Vec3::ZERO };
        let mesh = random_mesh(&mut rng, n, scale, center);
        let bvh = Bvh::build_with(&mesh.positions, &mesh.indices, preset, collapse).unwrap();
        for ray in test_rays(&mut rng, &mesh, scale, center, 150) {
            check_ray(&bvh, &mesh, &ray)?;
        }
    }

    /// Run by [`kernels_agree_exactly`] only where the CPU has AVX2.
    fn scalar_and_avx2_agree(seed in any::<u64>(), n in 1usize..2000, scale_exp in -6i32..7) {
        let mut rng = Rng::new(seed);
        let scale = 10f32.powi(scale_exp);
        let mesh = random_mesh(&mut rng, n, scale, Vec3::ZERO);
        let mut scalar = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
        let mut avx2 = scalar.clone();
        prop_assert!(scalar.set_kernel(Kernel::Scalar));
        prop_assert!(avx2.set_kernel(Kernel::Avx2));
        for ray in test_rays(&mut rng, &mesh, scale, Vec3::ZERO, 300) {
            prop_assert!(same_hit(scalar.intersect(&ray), avx2.intersect(&ray)), "{:?}", ray);
            prop_assert_eq!(scalar.occluded(&ray), avx2.occluded(&ray), "{:?}", ray);
        }
    }
}

/// The single-ray scalar and AVX2 kernels give the same hits. The single-ray AVX2 kernel has
/// no AVX-512 build (only the tile loops do; `batch::tests::batch_kernels_agree_exactly`
/// compares those), so this compares two kernels where the CPU has AVX2 and says it skipped
/// where it has not.
#[test]
fn kernels_agree_exactly() {
    if !Kernel::Avx2.is_supported() {
        println!("kernels_agree_exactly: SKIPPED, this CPU lacks AVX2; only Scalar exists here");
        return;
    }
    println!("kernels_agree_exactly: comparing the single-ray Scalar and Avx2 kernels");
    scalar_and_avx2_agree();
}

fn unit_quad() -> Mesh {
    Mesh {
        positions: vec![
            vec3(0.0, 0.0, 0.0),
            vec3(1.0, 0.0, 0.0),
            vec3(1.0, 1.0, 0.0),
            vec3(0.0, 1.0, 0.0),
        ],
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

#[test]
fn invalid_rays_never_hit_and_never_panic() {
    let mesh = unit_quad();
    let mut bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let good = Ray::new(vec3(0.5, 0.25, 1.0), vec3(0.0, 0.0, -1.0));
    for kernel in [Kernel::Scalar, Kernel::Avx2] {
        if !bvh.set_kernel(kernel) {
            println!("{kernel:?}: SKIPPED, this CPU lacks it");
            continue;
        }
        assert!(
            bvh.intersect(&good).is_some(),
            "{kernel:?}: the control ray must hit"
        );
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            for k in 0..3 {
                let mut o = good;
                o.origin[k] = bad;
                let mut d = good;
                d.direction[k] = bad;
                for ray in [o, d] {
                    assert!(bvh.intersect(&ray).is_none(), "{kernel:?}: {ray:?}");
                    assert!(!bvh.occluded(&ray), "{kernel:?}: {ray:?}");
                }
            }
        }
        let zero_dir = Ray::new(good.origin, Vec3::ZERO);
        let nan_tmax = Ray::with_interval(good.origin, good.direction, 0.0, f32::NAN);
        let nan_tmin = Ray::with_interval(good.origin, good.direction, f32::NAN, 1.0);
        let empty = Ray::with_interval(good.origin, good.direction, 2.0, 1.0);
        for ray in [zero_dir, nan_tmax, nan_tmin, empty] {
            assert!(bvh.intersect(&ray).is_none(), "{kernel:?}: {ray:?}");
            assert!(!bvh.occluded(&ray), "{kernel:?}: {ray:?}");
        }
    }
}

#[test]
fn axis_aligned_and_tiny_direction_components_still_hit() {
    let mesh = unit_quad();
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    for d in [
        vec3(0.0, 0.0, -1.0),
        vec3(1e-30, 0.0, -1.0),
        vec3(-1e-20, 1e-38, -3.0),
        vec3(0.0, -0.0, -1e-30),
    ] {
        let ray = Ray::new(vec3(0.3, 0.6, 2.0), d);
        let hit = bvh.intersect(&ray).unwrap_or_else(|| panic!("{d} missed"));
        assert_eq!(hit.triangle, 1, "{d}");
        assert!(
            (ray.at(hit.t).z).abs() < 1e-6,
            "{d}: hit at {}",
            ray.at(hit.t)
        );
    }
}

#[test]
fn degenerate_triangles_are_never_hit() {
    let a = vec3(0.0, 0.0, 0.0);
    let b = vec3(1.0, 1.0, 0.0);
    let positions = vec![a, b, 2.0 * b, vec3(0.0, 1.0, 0.0)];
    // Collinear, repeated-vertex and single-point triangles, then one real triangle (id 3).
    let indices = vec![[0, 1, 2], [0, 0, 3], [3, 3, 3], [0, 1, 3]];
    let bvh = Bvh::build(&positions, &indices, BuildPreset::Medium).unwrap();
    let mut rng = Rng::new(7);
    let mut hits = 0;
    for _ in 0..20_000 {
        let target = vec3(rng.range(-0.5, 2.5), rng.range(-0.5, 2.5), 0.0);
        let origin = target + rng.direction();
        let ray = Ray::new(origin, target - origin);
        if let Some(h) = bvh.intersect(&ray) {
            assert_eq!(h.triangle, 3, "{ray:?} hit a degenerate triangle");
            hits += 1;
        }
    }
    assert!(
        hits > 1000,
        "the real triangle must be hit sometimes, got {hits}"
    );
}

#[test]
fn single_triangle_and_empty_meshes() {
    let positions = [
        vec3(0.0, 0.0, 0.0),
        vec3(1.0, 0.0, 0.0),
        vec3(0.0, 1.0, 0.0),
    ];
    let one = Bvh::build(&positions, &[[0, 1, 2]], BuildPreset::Fastest).unwrap();
    let ray = Ray::new(vec3(0.25, 0.25, -1.0), vec3(0.0, 0.0, 1.0));
    let hit = one.intersect(&ray).expect("single triangle hit");
    assert_eq!(hit.triangle, 0);
    assert!(
        (hit.u - 0.25).abs() < 1e-6 && (hit.v - 0.25).abs() < 1e-6,
        "{hit:?}"
    );
    let empty = Bvh::build(&positions, &[], BuildPreset::Medium).unwrap();
    assert!(empty.intersect(&ray).is_none() && !empty.occluded(&ray));
    assert_eq!(empty.node_count(), 0);
}

#[test]
fn exact_ties_go_to_the_smallest_id() {
    // The same triangle three times: every hit is a tie, and id 0 must win for every preset.
    let positions = [
        vec3(0.0, 0.0, 0.0),
        vec3(1.0, 0.0, 0.0),
        vec3(0.0, 1.0, 0.0),
    ];
    let indices = [[0, 1, 2], [2, 0, 1], [0, 1, 2]];
    for preset in BuildPreset::ALL {
        let bvh = Bvh::build(&positions, &indices, preset).unwrap();
        let ray = Ray::new(vec3(0.2, 0.2, 1.0), vec3(0.0, 0.0, -1.0));
        assert_eq!(
            bvh.intersect(&ray).map(|h| h.triangle),
            Some(0),
            "{preset:?}"
        );
    }
}

#[test]
fn memory_grows_with_the_mesh() {
    let mut rng = Rng::new(3);
    let small = random_mesh(&mut rng, 100, 1.0, Vec3::ZERO);
    let large = random_mesh(&mut rng, 10_000, 1.0, Vec3::ZERO);
    let bytes = |m: &Mesh| {
        Bvh::build(&m.positions, &m.indices, BuildPreset::Medium)
            .unwrap()
            .memory_bytes()
    };
    let (s, l) = (bytes(&small), bytes(&large));
    // At least the 40 bytes of columns per stored triangle; nodes come on top.
    assert!(s >= 40 * 80 && l >= 40 * 8000, "{s} {l}");
    assert!(l > 50 * s, "{s} {l}");
}

/// `mesh` with every vertex multiplied by `2^k` (exact for these k).
fn scaled(mesh: &Mesh, k: i32) -> Mesh {
    mesh.transformed(2f32.powi(k), Vec3::ZERO)
}

#[test]
fn results_scale_exactly_with_the_mesh() {
    // The build normalises coordinates by a power of two, so a mesh and its copy scaled by
    // 2^k must give the same triangles and t scaled by exactly 2^k, even where f32 arithmetic
    // at the raw scale would underflow (2^-70 puts products of three coordinates far below
    // f32's range) or overflow the builder (2^64). The k are chosen so that no coordinate of
    // the test mesh becomes subnormal, where scaling would stop being exact.
    let mut rng = Rng::new(21);
    let unit = random_mesh(&mut rng, 500, 1.0, Vec3::ZERO);
    let bvh = Bvh::build(&unit.positions, &unit.indices, BuildPreset::Medium).unwrap();
    let rays = test_rays(&mut rng, &unit, 1.0, Vec3::ZERO, 400);
    let mut hits = 0;
    for k in [-100, -70, -20, 30, 64, 100, 120] {
        let big = scaled(&unit, k);
        let other = Bvh::build(&big.positions, &big.indices, BuildPreset::Medium).unwrap();
        let s = 2f32.powi(k);
        for ray in &rays {
            let r = Ray::with_interval(ray.origin * s, ray.direction, ray.tmin * s, ray.tmax * s);
            let (a, b) = (bvh.intersect(ray), other.intersect(&r));
            assert_eq!(
                a.map(|h| h.triangle),
                b.map(|h| h.triangle),
                "k = {k}: {ray:?}"
            );
            if let (Some(a), Some(b)) = (a, b) {
                assert_eq!((a.t * s).to_bits(), b.t.to_bits(), "k = {k}: {ray:?}");
                assert_eq!((a.u, a.v), (b.u, b.v), "k = {k}: {ray:?}");
                hits += 1;
            }
            assert_eq!(bvh.occluded(ray), other.occluded(&r), "k = {k}: {ray:?}");
        }
    }
    assert!(hits > 200, "only {hits} hits: a poor test set");
}

#[test]
fn coordinates_up_to_f32_max_build_and_trace() {
    // Raw f32 arithmetic overflows here (so the brute-force reference is meaningless); the
    // normalised build must still work: rays aimed at triangle centroids from a distance hit.
    let mut rng = Rng::new(22);
    for scale in [1e20f32, 1e30, 1.5e38] {
        let mesh = random_mesh(&mut rng, 200, scale, Vec3::ZERO);
        let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium)
            .unwrap_or_else(|e| panic!("scale {scale:e}: {e}"));
        let mut hits = 0;
        for i in 0..mesh.indices.len() {
            let [a, b, c] = mesh.triangle(i);
            if crate::triangle::is_degenerate(a, b, c) {
                continue;
            }
            let target = a / 3.0 + b / 3.0 + c / 3.0;
            let origin = target * 0.5;
            let hit = bvh.intersect(&Ray::new(origin, target - origin));
            assert!(
                hit.is_some_and(|h| h.t.is_finite() && h.t <= 1.0 + 1e-5),
                "scale {scale:e}: {i}"
            );
            hits += 1;
        }
        assert!(hits > 100, "scale {scale:e}: {hits}");
    }
}

#[test]
fn far_origins_with_tiny_direction_components_agree_and_terminate() {
    // An origin coordinate of 1e30 on an axis the direction barely moves along makes
    // `origin * inv` overflow in the box test (the clamped reciprocal is 1e18): that axis then
    // must stop culling without poisoning the others. Rays that can reach the mesh must still
    // hit what the brute-force reference hits.
    let mut rng = Rng::new(31);
    let mesh = random_mesh(&mut rng, 500, 1.0, Vec3::ZERO);
    let mut scalar = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let mut avx2 = scalar.clone();
    assert!(scalar.set_kernel(Kernel::Scalar));
    let have_avx2 = avx2.set_kernel(Kernel::Avx2);
    let mut hits = 0;
    for i in 0..2000 {
        let tri = mesh.triangle(rng.below(mesh.indices.len()));
        let target = rng.on_triangle(tri);
        let k = i % 3;
        let ray = if i % 2 == 0 {
            // Parallel to the mesh far away on axis k: can never hit.
            let mut origin = target;
            origin[k] = 1e30;
            let mut d = rng.direction();
            d[k] = 1e-30;
            Ray::new(origin, d)
        } else {
            // Aimed at the mesh from far along axis k, tiny components on the others.
            let mut origin = target;
            origin[k] += 1e6;
            Ray::new(origin, target - origin)
        };
        let want = brute_force(&mesh, &ray);
        let got = scalar.intersect(&ray);
        assert_eq!(got.map(|h| h.triangle).is_some(), want.is_some(), "{ray:?}");
        if have_avx2 {
            assert!(same_hit(got, avx2.intersect(&ray)), "{ray:?}");
            assert_eq!(scalar.occluded(&ray), avx2.occluded(&ray), "{ray:?}");
        }
        assert_eq!(scalar.occluded(&ray), want.is_some(), "{ray:?}");
        hits += got.is_some() as usize;
    }
    assert!(hits > 500, "only {hits} hits: the aimed rays must hit");
}

/// Random spheres around `center`, radii from 1e-3 to 0.5 of `scale` but at least 1e-4 of
/// the distance from the origin (many ulps across: smaller ones are not spheres in f32).
fn random_spheres(rng: &mut Rng, n: usize, scale: f32, center: Vec3) -> Vec<Sphere> {
    let least = 1e-4 * center.abs().max_element();
    (0..n)
        .map(|_| Sphere {
            center: center + scale * rng.vec3(-1.0, 1.0),
            radius: (scale * 10f32.powf(rng.range(-3.0, -0.3))).max(least),
        })
        .collect()
}

/// The reference with spheres: the brute-force triangle hit, then every sphere in order, a
/// sphere kept only when strictly nearer (so triangles win ties, then smaller sphere indices).
fn brute_force_with_spheres(mesh: &Mesh, spheres: &[Sphere], ray: &Ray) -> Option<Hit> {
    if !ray.is_valid() {
        return None;
    }
    let mut best = brute_force(mesh, ray);
    for (k, s) in spheres.iter().enumerate() {
        if let Some(t) = s.intersect(ray, ray.tmax)
            && best.is_none_or(|b| t < b.t)
        {
            best = Some(Hit {
                t,
                triangle: SPHERE_ID | k as u32,
                u: 0.0,
                v: 0.0,
                instance: crate::NO_INSTANCE,
            });
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Triangles and spheres in one scene: the single-ray queries and both batch queries
    /// against the brute-force reference; sphere hits must be reported with their tagged id.
    #[test]
    fn matches_brute_force_with_spheres(
        seed in any::<u64>(),
        n in 1usize..600,
        spheres in 1usize..12,
        scale_exp in -4i32..5,
        far in any::<bool>(),
    ) {
        let mut rng = Rng::new(seed);
        let scale = 10f32.powi(scale_exp);
        let center = if far { rng.vec3(-1.0, 1.0) * 1e3 * scale.max(1.0) } else { Vec3::ZERO };
        let mesh = random_mesh(&mut rng, n, scale, center);
        let spheres = random_spheres(&mut rng, spheres, scale, center);
        let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium)
            .unwrap()
            .with_spheres(&spheres)
            .unwrap();
        let mut rays = test_rays(&mut rng, &mesh, scale, center, 150);
        // Rays aimed at the spheres too, from afar and from just outside them.
        for k in 0..50 {
            let s = spheres[k % spheres.len()];
            let origin = if k % 2 == 0 {
                center + 2.0 * scale * rng.vec3(-1.0, 1.0)
            } else {
                s.center + 1.5 * s.radius * rng.direction()
            };
            let target = s.center + s.radius * rng.vec3(-1.0, 1.0);
            rays.push(Ray::new(origin, target - origin));
        }
        let batch: RayBatch = rays.iter().copied().collect();
        let mut hits = HitBatch::default();
        bvh.intersect_batch(&batch, &mut hits);
        let mut mask = vec![0u64; rays.len().div_ceil(64)];
        bvh.occluded_batch(&batch, &mut mask);
        let mut sphere_hits = 0;
        for (i, ray) in rays.iter().enumerate() {
            let want = brute_force_with_spheres(&mesh, &spheres, ray);
            let got = bvh.intersect(ray);
            match (want, got) {
                (None, None) => {}
                (Some(w), Some(g)) => {
                    let tol = 1e-5 * w.t.abs().max(f32::MIN_POSITIVE);
                    prop_assert!((g.t - w.t).abs() <= tol, "t {} vs {} for {ray:?}", g.t, w.t);
                    // A different primitive only in a tie of a triangle with another one.
                    if g.triangle != w.triangle {
                        prop_assert!(g.sphere().is_none() && w.sphere().is_none(),
                            "{g:?} vs reference {w:?} for {ray:?}");
                    }
                }
                (w, g) => prop_assert!(false, "reference {w:?} but BVH {g:?} for {ray:?}"),
            }
            sphere_hits += got.is_some_and(|h| h.sphere().is_some()) as usize;
            prop_assert!(same_hit(hits.get(i), got), "batch {:?} vs {got:?}", hits.get(i));
            let bit = mask[i / 64] >> (i % 64) & 1 == 1;
            prop_assert_eq!(bvh.occluded(ray), want.is_some(), "occlusion of {:?}", ray);
            prop_assert_eq!(bit, want.is_some(), "batch occlusion of {:?}", ray);
        }
        prop_assert!(sphere_hits > 0, "no sphere was hit");
    }

    /// The f64 quadratic against a textbook f64 solution on well-conditioned cases (the origin
    /// well outside, the ray well inside the silhouette or well outside it).
    #[test]
    fn sphere_test_matches_the_textbook_quadratic(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        for _ in 0..200 {
            let s = Sphere { center: rng.vec3(-10.0, 10.0), radius: rng.range(0.1, 3.0) };
            let origin = rng.vec3(-30.0, 30.0);
            let direction = rng.direction() * rng.range(0.5, 2.0);
            let ray = Ray::new(origin, direction);
            let (o, d, c, r) = (origin.as_dvec3(), direction.as_dvec3(),
                s.center.as_dvec3(), s.radius as f64);
            let f = o - c;
            let (a, b, cc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - r * r);
            let disc = b * b - 4.0 * a * cc;
            if disc.abs() < 1e-3 * b * b || cc.abs() < 1e-2 {
                continue; // Grazing or starting on the surface: ill-conditioned for the textbook.
            }
            let want = (disc >= 0.0).then(|| {
                let (t0, t1) = ((-b - disc.sqrt()) / (2.0 * a), (-b + disc.sqrt()) / (2.0 * a));
                if t0 >= 0.0 { Some(t0) } else if t1 >= 0.0 { Some(t1) } else { None }
            }).flatten();
            let got = s.intersect(&ray, f32::INFINITY);
            match (want, got) {
                (None, None) => {}
                (Some(w), Some(g)) => prop_assert!((g as f64 - w).abs() <= 1e-6 * w.max(1.0),
                    "{g} vs {w}"),
                _ => prop_assert!(false, "{want:?} vs {got:?} for {s:?}, {ray:?}"),
            }
        }
    }
}

#[test]
fn non_finite_or_non_positive_spheres_are_rejected_by_index() {
    let bvh = Bvh::build(&[], &[], BuildPreset::Fast).unwrap();
    let good = Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    for bad in [
        Sphere {
            center: vec3(0.0, f32::NAN, 0.0),
            radius: 1.0,
        },
        Sphere {
            center: vec3(f32::INFINITY, 0.0, 0.0),
            radius: 1.0,
        },
        Sphere {
            center: Vec3::ZERO,
            radius: f32::NAN,
        },
        Sphere {
            center: Vec3::ZERO,
            radius: 0.0,
        },
        Sphere {
            center: Vec3::ZERO,
            radius: -2.0,
        },
    ] {
        let err = bvh.clone().with_spheres(&[good, bad]).unwrap_err();
        assert!(
            matches!(err, crate::BuildError::InvalidSphere { sphere: 1, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("sphere 1"), "{err}");
    }
    let only = bvh.with_spheres(&[good]).unwrap();
    let hit = only
        .intersect(&Ray::new(vec3(0.0, 0.0, -5.0), Vec3::Z))
        .unwrap();
    assert_eq!((hit.t, hit.sphere()), (4.0, Some(0)));
    assert!(only.occluded(&Ray::new(vec3(0.0, 0.0, -5.0), Vec3::Z)));
    let nan = Ray::new(vec3(f32::NAN, 0.0, -5.0), Vec3::Z);
    assert!(only.intersect(&nan).is_none() && !only.occluded(&nan));
}

#[test]
fn a_triangle_in_front_of_a_sphere_hides_it_and_one_behind_does_not() {
    let sphere = Sphere {
        center: vec3(0.0, 0.0, 5.0),
        radius: 1.0,
    };
    let quad = |z: f32| [vec3(-2.0, -2.0, z), vec3(2.0, -2.0, z), vec3(0.0, 2.0, z)];
    let ray = Ray::new(vec3(0.0, 0.0, 0.0), Vec3::Z);
    let front = Bvh::build(&quad(2.0), &[[0, 1, 2]], BuildPreset::Fast)
        .unwrap()
        .with_spheres(&[sphere])
        .unwrap();
    assert_eq!(front.intersect(&ray).unwrap().triangle, 0);
    let behind = Bvh::build(&quad(8.0), &[[0, 1, 2]], BuildPreset::Fast)
        .unwrap()
        .with_spheres(&[sphere])
        .unwrap();
    let hit = behind.intersect(&ray).unwrap();
    assert_eq!((hit.t, hit.sphere()), (4.0, Some(0)));
}
