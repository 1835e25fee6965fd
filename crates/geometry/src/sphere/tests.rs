//! Tests of the analytic sphere: intersection, hit point bounds, offsets far from the origin.

use glam::vec3;
use rayon::prelude::*;

use super::*;
use crate::testing::Rng;
use crate::{BuildPreset, Bvh, offset_ray_origin_with_error};

/// Spheres up to 1e5 from the origin, radii from 1e-4 to 1e-1 of their distance (or 1e-3 to
/// 1 near the origin).
fn scattered_spheres(rng: &mut Rng, n: usize) -> Vec<Sphere> {
    (0..n)
        .map(|k| {
            let far = 10f32.powi(rng.below(6) as i32);
            let center = if k == 0 {
                Vec3::splat(1e5)
            } else {
                rng.vec3(-1.0, 1.0) * far
            };
            let scale = center.abs().max_element().max(10.0);
            Sphere {
                center,
                radius: scale * 10f32.powf(rng.range(-4.0, -1.0)),
            }
        })
        .collect()
}

/// One surface point as a renderer gets it: a ray from outside towards sphere `s`, its hit
/// point (re-projected, with its bound) and outward normal. `None` if the ray missed.
fn surface_point(rng: &mut Rng, s: &Sphere) -> Option<SpherePoint> {
    let from = s.center + 3.0 * s.radius * rng.direction();
    let towards = s.center + 0.9 * s.radius * rng.vec3(-1.0, 1.0);
    let ray = Ray::new(from, towards - from);
    let t = s.intersect(&ray, f32::INFINITY)?;
    Some(s.hit_point(ray.origin, ray.direction, t))
}

/// Counts, over `cases` spawned rays (half uniform, half grazing within 1e-3 of the tangent
/// plane), the rays that see their own sphere again where they must not: a ray leaving
/// outwards that hits it at all, or a ray leaving inwards whose origin is not strictly
/// inside (exactly, in f64) or that misses the far side. `offset` says whether the origin
/// is moved off the surface by its error bound.
fn self_hits(spheres: &[Sphere], bvh: &Bvh, cases: usize, offset: bool) -> usize {
    (0..cases)
        .into_par_iter()
        .chunks(8192)
        .map(|chunk| {
            let mut rng = Rng::new(chunk[0] as u64 ^ 0x5eed);
            chunk
                .iter()
                .filter(|&&case| {
                    let k = rng.below(spheres.len());
                    let s = &spheres[k];
                    let Some(sp) = surface_point(&mut rng, s) else {
                        return false;
                    };
                    let n = sp.n;
                    let mut d = rng.direction();
                    if case % 2 == 0 {
                        d = (d - d.dot(n) * n).normalize() + 1e-3 * rng.range(-1.0, 1.0) * n;
                    }
                    let outwards = d.dot(n) > 0.0;
                    let side = if outwards { n } else { -n };
                    let origin = if offset {
                        offset_ray_origin_with_error(sp.p, sp.p_error, side)
                    } else {
                        sp.p
                    };
                    let ray = Ray::new(origin, d);
                    let own = s.intersect(&ray, f32::INFINITY);
                    let via_bvh = || {
                        bvh.intersect(&ray)
                            .is_some_and(|h| h.triangle == SPHERE_ID | k as u32)
                    };
                    if outwards {
                        own.is_some() || (case % 16 == 1 && via_bvh())
                    } else {
                        let f = origin.as_dvec3() - s.center.as_dvec3();
                        let r = s.radius as f64;
                        !(f.dot(f) < r * r) || own.is_none()
                    }
                })
                .count()
        })
        .sum()
}

#[test]
fn offset_rays_never_rehit_their_own_sphere() {
    let mut rng = Rng::new(17);
    let spheres = scattered_spheres(&mut rng, 64);
    let bvh = Bvh::build(&[], &[], BuildPreset::Fast)
        .unwrap()
        .with_spheres(&spheres)
        .unwrap();
    let failures = self_hits(&spheres, &bvh, 400_000, true);
    assert_eq!(failures, 0, "offset rays re-hit their own sphere");
}

#[test]
fn unoffset_rays_do_rehit_their_sphere_sometimes() {
    // Negative control for the test above: the same rays from the un-offset points.
    let mut rng = Rng::new(17);
    let spheres = scattered_spheres(&mut rng, 64);
    let bvh = Bvh::build(&[], &[], BuildPreset::Fast)
        .unwrap()
        .with_spheres(&spheres)
        .unwrap();
    let failures = self_hits(&spheres, &bvh, 100_000, false);
    eprintln!("{failures} of 100000 un-offset rays re-hit their sphere");
    assert!(failures > 1000, "only {failures} self-hits without offset");
}

#[test]
fn a_ray_through_the_centre_hits_both_sides() {
    let s = Sphere {
        center: vec3(0.0, 0.0, 5.0),
        radius: 2.0,
    };
    let ray = Ray::new(Vec3::ZERO, Vec3::Z);
    assert_eq!(s.intersect(&ray, f32::INFINITY), Some(3.0));
    let inside = Ray::new(vec3(0.0, 0.0, 5.0), Vec3::Z);
    assert_eq!(s.intersect(&inside, f32::INFINITY), Some(2.0));
    assert_eq!(s.intersect(&ray, 2.9), None, "tmax is respected");
    let behind = Ray::new(Vec3::ZERO, -Vec3::Z);
    assert_eq!(s.intersect(&behind, f32::INFINITY), None);
    let hp = s.hit_point(ray.origin, ray.direction, 3.0);
    assert_eq!(hp.p, vec3(0.0, 0.0, 3.0));
    assert_eq!(hp.n, -Vec3::Z);
}

#[test]
fn a_far_tiny_sphere_is_hit_where_the_naive_discriminant_cancels() {
    // b'² ≈ 10¹⁰·|d|⁴ and a·c differ by a·r² = 10⁻⁶: in f64 the naive b'² − a·c has an error
    // of about 10⁻⁶ itself, Haines et al.'s form none to speak of.
    let s = Sphere {
        center: vec3(1e5, 0.0, 0.0),
        radius: 1e-3,
    };
    let ray = Ray::new(Vec3::ZERO, vec3(1.0, 0.9e-8, 0.0));
    let t = s.intersect(&ray, f32::INFINITY).expect("hit");
    assert!((t - (1e5 - 1e-3)).abs() < 0.02, "{t}");
    let miss = Ray::new(Vec3::ZERO, vec3(1.0, 1.1e-8, 0.0));
    assert_eq!(s.intersect(&miss, f32::INFINITY), None);
}

#[test]
fn validity_rejects_non_finite_and_non_positive_input() {
    let ok = Sphere {
        center: Vec3::ONE,
        radius: 1.0,
    };
    assert!(ok.is_valid());
    for bad in [
        Sphere { radius: 0.0, ..ok },
        Sphere { radius: -1.0, ..ok },
        Sphere {
            radius: f32::NAN,
            ..ok
        },
        Sphere {
            radius: f32::INFINITY,
            ..ok
        },
        Sphere {
            center: vec3(f32::NAN, 0.0, 0.0),
            ..ok
        },
        Sphere {
            center: vec3(f32::MAX, 0.0, 0.0),
            radius: f32::MAX,
        },
    ] {
        assert!(!bad.is_valid(), "{bad:?}");
    }
}

/// Over `cases` rays per sphere of [`scattered_spheres`], aimed at points `gap` radii from the
/// centre across the line of sight (grazing for `gap` near 1), from 1.5 to 10⁴ radii away,
/// with direction lengths from 10⁻³ to 10³: the rays `filter` rejects that the f64 solve
/// ([`Sphere::nearest_root`] over all t ≥ 0) hits, and the rays it rejects in all.
fn filter_outcome(
    filter: impl Fn(&Sphere, Vec3, Vec3) -> bool,
    gap: f32,
    cases: usize,
) -> (usize, usize) {
    let mut rng = Rng::new(0x5eed_f117);
    let spheres = scattered_spheres(&mut rng, 64);
    let (mut wrong, mut rejected) = (0, 0);
    for s in &spheres {
        for _ in 0..cases {
            let axis = rng.direction();
            let distance = s.radius * 10f32.powf(rng.range(0.18, 4.0));
            let from = s.center + distance * axis;
            let side = axis.cross(rng.direction()).normalize();
            let jitter = 1.0 + rng.range(-1e-5, 1e-5);
            let aim = s.center + gap * jitter * s.radius * side;
            let d = (aim - from) * 10f32.powf(rng.range(-3.0, 3.0));
            let hit = s.nearest_root(from, d, 0.0, f32::INFINITY).0;
            let kept = filter(s, from, d);
            wrong += usize::from(hit & !kept);
            rejected += usize::from(!kept);
        }
    }
    (wrong, rejected)
}

/// The f32 prefilter never rejects a ray the f64 solve hits: grazing rays within 10⁻⁵ of the
/// silhouette, spheres up to 10⁵ from the origin, rays from 1.5 to 10⁴ radii away. And it
/// does filter: it rejects nearly every ray aimed 1.5 radii off the centre. The control: the
/// same test finds the rays a filter with a reach 10⁻⁴ short of the radius wrongly rejects.
#[test]
fn the_f32_prefilter_never_rejects_a_hit() {
    let filter = |s: &Sphere, o: Vec3, d: Vec3| s.may_hit(o, d);
    for gap in [0.999, 1.0, 1.00001] {
        let (wrong, _) = filter_outcome(filter, gap, 4000);
        assert_eq!(wrong, 0, "gap {gap}: {wrong} hits rejected");
    }
    let (_, rejected) = filter_outcome(filter, 1.5, 1000);
    assert!(
        rejected > 63_000,
        "only {rejected} of 64000 misses rejected"
    );
    let short = |s: &Sphere, o: Vec3, d: Vec3| {
        let f = o - s.center;
        let l = f - (f.dot(d) / d.dot(d)) * d;
        let reach = s.radius * (1.0 - 1e-4);
        !(l.dot(l) > reach * reach)
    };
    let (wrong, _) = filter_outcome(short, 0.99995, 4000);
    assert!(wrong > 0, "the short filter's wrong rejections went unseen");
}
