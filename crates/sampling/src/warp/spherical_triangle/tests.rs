//! Tests of the spherical-triangle sampler: χ² against its own pdf, Ω against independent values,
//! and invariants over random (and degenerate) triangles.

use super::*;
use crate::testing::{ChiSquareOutcome, ChiSquareTest, SphereDomain, TriangleDomain};
use crate::warp::sample_uniform_sphere;
use core::f64::consts::FRAC_PI_2;
use proptest::prelude::*;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The χ² tests below form one family (five triangles binned by the barycentrics of their light
/// point, and the octant binned on the sphere), Šidák-corrected to 1%: each must reach
/// p ≥ 1 − 0.99^(1/6) ≈ 1.67e-3.
const FAMILY: usize = 6;

/// A triangle as (shading point, vertices), all f32 as a renderer stores them.
type Setup = (Vec3, [Vec3; 3]);

/// Small (Ω ≈ 3e-5 sr, under pbrt-v4's 3e-4 threshold), large (Ω ≈ 5 sr), near-grazing (the
/// origin 1e-3 off the plane of a triangle 0.5 to 3 away), far (triangle and point both 1e5 from
/// the world origin, so that their f32 coordinates carry 8e-3 of rounding), near-hemisphere
/// (Ω ≈ 6.2 sr, just under pbrt-v4's 6.22).
fn setups() -> [Setup; 5] {
    let far = Vec3::new(1.0e5, -1.0e5, 1.0e5);
    [
        (
            Vec3::ZERO,
            [
                Vec3::new(0.3, 0.2, 1.0),
                Vec3::new(0.31, 0.2, 1.0),
                Vec3::new(0.3, 0.208, 1.004),
            ],
        ),
        (
            Vec3::ZERO,
            [
                Vec3::new(-2.0, -1.5, 0.6),
                Vec3::new(2.5, -1.0, 0.5),
                Vec3::new(0.0, 3.0, 0.7),
            ],
        ),
        (
            Vec3::ZERO,
            [
                Vec3::new(0.5, -1.0, -1e-3),
                Vec3::new(3.0, 0.0, -1e-3),
                Vec3::new(0.5, 1.0, -1e-3),
            ],
        ),
        (
            far,
            [
                far + Vec3::new(0.3, 0.2, 1.0),
                far + Vec3::new(-0.7, 0.45, 0.9),
                far + Vec3::new(0.1, -0.6, 1.3),
            ],
        ),
        (
            Vec3::ZERO,
            [
                Vec3::new(-40.0, -30.0, 0.5),
                Vec3::new(50.0, -30.0, 0.5),
                Vec3::new(0.0, 60.0, 0.5),
            ],
        ),
    ]
}

/// The vertices relative to the shading point, as the renderer forms them (f32 subtraction).
fn relative((p, tri): Setup) -> [Vec3; 3] {
    tri.map(|v| v - p)
}

/// The point at barycentrics `bary` of the triangle, in f64.
fn point_at([a, b, c]: [Vec3; 3], bary: Vec3) -> DVec3 {
    let bary = bary.as_dvec3();
    bary.x * a.as_dvec3() + bary.y * b.as_dvec3() + bary.z * c.as_dvec3()
}

/// Twice the area and the unit normal of the triangle, in f64.
fn area_normal([a, b, c]: [Vec3; 3]) -> (f64, DVec3) {
    let n = (b - a).as_dvec3().cross((c - a).as_dvec3());
    (0.5 * n.length(), n.normalize())
}

/// A solid-angle density `pdf_w` converted to area on the triangle at barycentrics `bary`:
/// p_A = pdf_ω·|cos θ_light|/r² = pdf_ω·h/r³, h the distance from the origin to the plane
/// (Veach 1997, eq. 8.10), in f64.
fn area_density(tri: [Vec3; 3], pdf_w: f64, bary: Vec3) -> f64 {
    let (_, n) = area_normal(tri);
    let x = point_at(tri, bary);
    pdf_w * n.dot(x).abs() / x.length().powi(3)
}

/// χ² of the light points of `sample` on `tri`, binned by their barycentrics, against the
/// area density `pdf_area`, from the u stream `seed`.
fn point_test(
    tri: [Vec3; 3],
    seed: u64,
    sample: impl Fn(Vec2) -> Option<Vec3>,
    pdf_area: impl Fn(Vec3) -> f64,
) -> ChiSquareOutcome {
    let [a, b, c] = tri;
    let (area, _) = area_normal(tri);
    let mut test = ChiSquareTest::new(TriangleDomain { area });
    test.seed = seed;
    test.run(
        |u| sample(u).and_then(|wi| spherical_triangle_barycentrics(a, b, c, wi)),
        pdf_area,
    )
}

/// The sampler's own pdf, converted to area on the triangle.
fn own_area_pdf(tri: [Vec3; 3]) -> impl Fn(Vec3) -> f64 {
    let [a, b, c] = tri;
    let pdf_w = spherical_triangle_pdf(a, b, c) as f64;
    move |bary| area_density(tri, pdf_w, bary)
}

/// [`sample_spherical_triangle`] on the five triangles: the light points follow the sampler's
/// pdf 1/Ω (in area: h/(Ω r³)), and that area density integrates to 1 by quadrature, an
/// independent check of Ω to the quadrature's 1e-7.
#[test]
fn light_points_match_the_pdf() {
    for (seed, setup) in (1..).zip(setups()) {
        let tri @ [a, b, c] = relative(setup);
        let outcome = point_test(
            tri,
            seed,
            |u| sample_spherical_triangle(a, b, c, u).map(|(wi, _)| wi),
            own_area_pdf(tri),
        );
        let omega = spherical_triangle_solid_angle(a, b, c);
        println!("Ω = {omega:.6e}: {outcome}");
        assert!(outcome.passes(0.01, FAMILY), "Ω = {omega}: {outcome}");
        assert!(outcome.declined_samples == 0, "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-5, "{outcome}");
    }
}

/// The octant (1,0,0), (0,1,0), (0,0,1) binned as directions on the sphere: its edges lie on
/// the φ = 0, φ = π/2 and cos θ = 0 cell boundaries. The quadrature evaluates the pdf on those
/// boundaries, where the f32 points round to ±1e-17 of the edge: the pdf counts them outside
/// (coordinates ≤ 1e-12), so that no cell outside the octant expects samples; the cells inside
/// lose their boundary values (∫pdf falls short by ~1e-4).
#[test]
fn octant_directions_match_the_pdf() {
    let (a, b, c) = (Vec3::X, Vec3::Y, Vec3::Z);
    let mut test = ChiSquareTest::new(SphereDomain);
    test.seed = 6;
    let outcome = test.run(
        |u| sample_spherical_triangle(a, b, c, u).map(|(wi, _)| wi),
        |w| {
            let inside = w.min_element() > 1e-12;
            if inside {
                spherical_triangle_pdf(a, b, c) as f64
            } else {
                0.0
            }
        },
    );
    println!("octant: {outcome}");
    assert!(outcome.passes(0.01, FAMILY), "{outcome}");
    assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
}

/// Negative control: the planar-area density 1/A (what area sampling would claim) against the
/// solid-angle sampler on the large triangle; the same test rejects it.
#[test]
fn control_area_density_is_rejected() {
    let tri @ [a, b, c] = relative(setups()[1]);
    let (area, _) = area_normal(tri);
    let outcome = point_test(
        tri,
        2,
        |u| sample_spherical_triangle(a, b, c, u).map(|(wi, _)| wi),
        |_| 1.0 / area,
    );
    println!("control, area density: {outcome}");
    assert!(!outcome.passes(0.01, FAMILY), "{outcome}");
}

/// Negative control: Arvo's second step perturbed (the angle from B, not 1 − cos θ, uniform in
/// u.y) on the small and the large triangle; the same test rejects both.
#[test]
fn control_perturbed_arc_step_is_rejected() {
    for (seed, setup) in [(1, setups()[0]), (2, setups()[1])] {
        let tri @ [a, b, c] = relative(setup);
        let outcome = point_test(
            tri,
            seed,
            |u| {
                let t = SphericalTriangle::new(a, b, c)?;
                let c_prime = t.c_prime(u.x as f64);
                let theta = u.y as f64 * t.b.angle_between(c_prime);
                let tangent = (c_prime - t.b * c_prime.dot(t.b)).normalize_or_zero();
                Some((theta.cos() * t.b + theta.sin() * tangent).as_vec3())
            },
            own_area_pdf(tri),
        );
        println!("control, arc step: {outcome}");
        assert!(!outcome.passes(0.01, FAMILY), "{outcome}");
    }
}

/// Whether unit `w` lies inside the spherical triangle (a, b, c): on the inner side of its three
/// great-circle planes, within `tol` (the sine of the angle past an edge), in f64.
fn inside_margin([a, b, c]: [Vec3; 3], w: Vec3) -> f64 {
    let [a, b, c] = [a, b, c].map(|v| v.as_dvec3().normalize());
    let w = w.as_dvec3();
    let sign = a.dot(b.cross(c)).signum();
    [a.cross(b), b.cross(c), c.cross(a)]
        .iter()
        .map(|n| sign * w.dot(n.normalize()))
        .fold(f64::INFINITY, f64::min)
}

/// Ω by Monte Carlo: the fraction of `n` uniform sphere directions inside the triangle (the
/// great-circle test, independent of Van Oosterom's formula and of the sampler) times 4π, and
/// its binomial standard deviation.
fn monte_carlo_solid_angle(tri: [Vec3; 3], n: usize, seed: u64) -> (f64, f64) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut unit = || (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
    let hits = (0..n)
        .filter(|_| inside_margin(tri, sample_uniform_sphere(Vec2::new(unit(), unit()))) > 0.0)
        .count();
    let p = hits as f64 / n as f64;
    let four_pi = 4.0 * core::f64::consts::PI;
    (four_pi * p, four_pi * (p * (1.0 - p) / n as f64).sqrt())
}

/// Ω against Monte Carlo on the four triangles big enough for it (the small one would get ~8
/// hits), each within 4 standard deviations (two-sided 6e-5 each). Negative control: the planar
/// approximation Ω ≈ A·cos θ/r² at the centroid misses the large triangle by far more.
#[test]
fn solid_angle_matches_monte_carlo() {
    const N: usize = 2_000_000;
    for (seed, setup) in (10..).zip(setups().into_iter().skip(1)) {
        let tri @ [a, b, c] = relative(setup);
        let omega = spherical_triangle_solid_angle(a, b, c) as f64;
        let (mc, sigma) = monte_carlo_solid_angle(tri, N, seed);
        let z = (omega - mc) / sigma;
        println!("Ω = {omega:.6}, MC = {mc:.6} ± {sigma:.1e}, z = {z:.2}");
        assert!(z.abs() < 4.0, "Ω = {omega}, MC = {mc} ± {sigma}");
    }
    let tri = relative(setups()[1]);
    let (area, n) = area_normal(tri);
    let centroid = point_at(tri, Vec3::splat(1.0 / 3.0));
    let planar = area * n.dot(centroid).abs() / centroid.length().powi(3);
    let (mc, sigma) = monte_carlo_solid_angle(tri, N, 11);
    let z = (planar - mc) / sigma;
    println!("control, planar Ω = {planar:.6}, z = {z:.1}");
    assert!(z.abs() >= 4.0, "planar {planar} vs MC {mc} ± {sigma}");
}

/// The octant subtends exactly π/2; f32 rounding of Ω allows one ulp.
#[test]
fn octant_solid_angle_is_exact() {
    let omega = spherical_triangle_solid_angle(Vec3::X, Vec3::Y, Vec3::Z);
    assert!(
        (omega as f64 - FRAC_PI_2).abs() <= f32::EPSILON as f64,
        "{omega}"
    );
    assert_eq!(
        spherical_triangle_pdf(Vec3::X, Vec3::Y, Vec3::Z),
        1.0 / omega
    );
}

/// The shape of the far triangle shrunk about its centroid by `scale`: Ω ∝ scale².
fn shrunk(scale: f32) -> [Vec3; 3] {
    let tri = relative(setups()[3]).map(|v| v.as_dvec3());
    let centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
    tri.map(|v| (centroid + (v - centroid) * scale as f64).as_vec3())
}

/// The point of arc AC whose sub-triangle (A, B, P) has area `u`·Ω, by bisection on the arc's
/// angle with Van Oosterom's formula in f64 (the area grows monotonically along the arc).
fn c_prime_by_bisection(t: &SphericalTriangle, c: DVec3, u: f64) -> DVec3 {
    let at = |angle: f64| angle.cos() * t.a + angle.sin() * t.c_perp;
    let (mut lo, mut hi) = (0.0, t.a.angle_between(c));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if solid_angle(t.a, t.b, at(mid)) < u * t.omega {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(0.5 * (lo + hi))
}

/// The largest angle (radians) between Arvo's C′(u) and the bisection's over a grid of u.
fn c_prime_error(tri: [Vec3; 3]) -> f64 {
    let t = SphericalTriangle::new(tri[0], tri[1], tri[2]).expect("non-degenerate");
    let c = tri[2].as_dvec3().normalize();
    (0..=64)
        .map(|i| {
            let u = i as f64 / 64.0;
            let exact = c_prime_by_bisection(&t, c, u);
            (t.c_prime(u) - exact).length()
        })
        .fold(0.0, f64::max)
}

/// Arvo's first step against bisection, on the five triangles and on the far one's shape shrunk
/// by 10^0 … 10^-7 (Ω from 0.34 down to 3.5e-15 sr): C′ is within 1e-10 rad of the point whose
/// sub-triangle has area u·Ω, for u on a grid of 65 values including 0 and 1.
#[test]
fn c_prime_matches_bisection() {
    let shrunk_ones = (0..8).map(|k| shrunk(10f32.powi(-k)));
    for tri in shrunk_ones.chain(setups().map(relative)) {
        let [a, b, c] = tri;
        let error = c_prime_error(tri);
        let omega = spherical_triangle_solid_angle(a, b, c);
        println!("Ω = {omega:.3e}: |C′ − C′*| ≤ {error:.2e} rad");
        assert!(error < 1e-10, "Ω = {omega}: {error}");
    }
}

/// The same past pbrt-v4's 6.22 sr, where all three angles approach π: a triangle 10^6 wide
/// 0.5 above the origin's plane (2π − Ω ≈ 4.8e-6 sr) keeps C′ within 1e-9 rad (the bound of the
/// other triangles, 1e-10, is 3× below what this one measures: D ± N are formed from angles near
/// π).
#[test]
fn c_prime_is_accurate_near_the_hemisphere() {
    let l = 1e6f32;
    let tri @ [a, b, c] = [
        Vec3::new(-0.8 * l, -0.6 * l, 0.5),
        Vec3::new(l, -0.6 * l, 0.5),
        Vec3::new(0.0, 1.2 * l, 0.5),
    ];
    let omega = spherical_triangle_solid_angle(a, b, c);
    let error = c_prime_error(tri);
    println!(
        "2π − Ω = {:.2e}: |C′ − C′*| ≤ {error:.2e} rad",
        core::f32::consts::TAU - omega
    );
    assert!(
        omega > MAX_SPHERICAL_SAMPLE_AREA && error < 1e-9,
        "Ω = {omega}: {error}"
    );
}

/// The direction tolerance of the proptests: f32 rounding of a unit `wi` moves it by at most
/// √3·2⁻²⁴ ≈ 1.03e-7 rad; twice that leaves room for the f64 steps.
const DIRECTION_TOL: f64 = 2.1e-7;

/// How far (in barycentrics) a direction error of [`DIRECTION_TOL`] moves the point where the
/// ray meets the plane: the point moves by ≤ δ·r/cos θ = δ·r²/h (r the distance to it, h the
/// distance of the plane), and a barycentric by that over the smallest altitude.
fn barycentric_tol(tri: [Vec3; 3]) -> f64 {
    let [a, b, c] = tri.map(|v| v.as_dvec3());
    let (area, n) = area_normal(tri);
    let longest = [(b - a), (c - b), (a - c)]
        .map(|e| e.length())
        .into_iter()
        .fold(0.0, f64::max);
    let r = [a, b, c]
        .map(|v| v.length())
        .into_iter()
        .fold(0.0, f64::max);
    let h = n.dot(a).abs();
    DIRECTION_TOL * r * r / (h * (2.0 * area / longest)) + 1e-9
}

/// Triangles at all scales: vertices in [−1, 1]³ moved by an offset of length up to 0, 4 or 100
/// (so that the origin sees them small, large or far) and scaled by 2^k, k ∈ [−40, 40).
fn triangle() -> impl Strategy<Value = [Vec3; 3]> {
    let coords = proptest::array::uniform3(proptest::array::uniform3(-1.0f32..1.0));
    let offset = proptest::array::uniform3(-1.0f32..1.0);
    (
        coords,
        offset,
        prop_oneof![Just(0.0f32), Just(4.0), Just(100.0)],
        -40i32..40,
    )
        .prop_map(|(v, offset, reach, k)| {
            let offset = Vec3::from(offset) * reach;
            v.map(|p| (Vec3::from(p) + offset) * 2f32.powi(k))
        })
}

fn unit_square() -> impl Strategy<Value = Vec2> {
    proptest::array::uniform2(0.0f32..1.0).prop_map(Vec2::from)
}

/// Any finite f32, uniform over bit patterns (so huge, tiny and subnormal values are common).
fn any_finite() -> impl Strategy<Value = f32> {
    any::<u32>()
        .prop_map(f32::from_bits)
        .prop_filter("finite", |x| x.is_finite())
}

/// Finite triangles built to be awkward: arbitrary, with two vertices equal, collinear, all at
/// one point, or with one vertex at the origin.
fn awkward_triangle() -> impl Strategy<Value = [Vec3; 3]> {
    let vertex = || proptest::array::uniform3(any_finite()).prop_map(Vec3::from);
    (vertex(), vertex(), vertex(), 0u8..5, 0.0f32..1.0).prop_map(|(a, b, c, mode, t)| match mode {
        0 => [a, b, c],
        1 => [a, b, a],
        2 => [a, b, a + t * (b - a)],
        3 => [a, a, a],
        _ => [Vec3::ZERO, b, c],
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// Every sample lies inside the spherical triangle (on the inner side of its three
    /// great-circle planes, within [`DIRECTION_TOL`] as the sine of the angle past an edge), its
    /// light point on the triangle (unclamped barycentrics ≥ −[`barycentric_tol`]), and a triangle
    /// of Ω ≥ [`MIN_SPHERICAL_SAMPLE_AREA`] always gives a sample with a finite, positive pdf.
    #[test]
    fn samples_lie_inside_the_triangle(tri in triangle(), u in unit_square()) {
        let [a, b, c] = tri;
        let omega = spherical_triangle_solid_angle(a, b, c);
        let sample = sample_spherical_triangle(a, b, c, u);
        if omega >= MIN_SPHERICAL_SAMPLE_AREA {
            prop_assert!(sample.is_some(), "Ω = {omega}: no sample");
        }
        if let Some((wi, pdf)) = sample {
            prop_assert!(pdf.is_finite() && pdf > 0.0 && pdf == 1.0 / omega, "{pdf}, Ω = {omega}");
            let margin = inside_margin(tri, wi);
            prop_assert!(margin >= -DIRECTION_TOL, "Ω = {omega}: {wi} is {margin} outside");
            let bary = ray_barycentrics(a, b, c, wi);
            let tol = barycentric_tol(tri);
            prop_assert!(
                bary.is_some_and(|b| b.min_element() >= -tol),
                "Ω = {omega}: barycentrics {bary:?}, tolerance {tol}"
            );
        }
    }

    /// No NaN for any finite input: Ω in [0, 2π], the pdf finite and ≥ 0, a sample either absent
    /// or a finite unit direction with a finite positive pdf, barycentrics absent or on the
    /// triangle.
    #[test]
    fn finite_input_gives_finite_output(tri in awkward_triangle(), u in unit_square()) {
        let [a, b, c] = tri;
        let omega = spherical_triangle_solid_angle(a, b, c);
        prop_assert!((0.0..=core::f32::consts::TAU).contains(&omega), "Ω = {omega}");
        let pdf = spherical_triangle_pdf(a, b, c);
        prop_assert!(pdf.is_finite() && pdf >= 0.0, "pdf = {pdf}");
        if let Some((wi, pdf)) = sample_spherical_triangle(a, b, c, u) {
            prop_assert!(wi.is_finite() && (wi.length() - 1.0).abs() < 1e-6, "{wi}");
            prop_assert!(pdf.is_finite() && pdf > 0.0, "{pdf}");
            if let Some(bary) = spherical_triangle_barycentrics(a, b, c, wi) {
                prop_assert!(bary.is_finite() && bary.min_element() >= 0.0, "{bary}");
                prop_assert!((bary.element_sum() - 1.0).abs() < 1e-6, "{bary}");
            }
        }
    }
}

/// Ω does not depend on the triangle's scale: the f64 evaluation neither overflows nor
/// underflows for any normal f32 vertex (in f32, |a||b||c| overflows beyond |a| ≈ 7e12); scaling
/// by a power of two is exact, so Ω is bit-identical.
#[test]
fn solid_angle_is_scale_free() {
    let tri = relative(setups()[1]);
    let omega = spherical_triangle_solid_angle(tri[0], tri[1], tri[2]);
    for k in [-120, -60, 60, 120] {
        let [a, b, c] = tri.map(|v| v * 2f32.powi(k));
        assert_eq!(spherical_triangle_solid_angle(a, b, c), omega, "2^{k}");
    }
}

/// pbrt-v4's thresholds, inclusive.
#[test]
fn solid_angle_sampling_pays_between_the_thresholds() {
    assert!(!prefers_solid_angle(1e-4));
    assert!(prefers_solid_angle(MIN_SPHERICAL_SAMPLE_AREA));
    assert!(prefers_solid_angle(1.0));
    assert!(prefers_solid_angle(MAX_SPHERICAL_SAMPLE_AREA));
    assert!(!prefers_solid_angle(6.25));
    assert!(!prefers_solid_angle(f32::NAN));
}

#[test]
fn degenerate_triangles_have_no_density_and_no_sample() {
    let (p, q) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.5, 2.0));
    let u = Vec2::splat(0.5);
    for [a, b, c] in [
        [p, p, q],
        [p, q, 2.0 * q - p],
        [p, 2.0 * p, q],
        [Vec3::ZERO, p, q],
    ] {
        assert_eq!(spherical_triangle_solid_angle(a, b, c), 0.0, "{a} {b} {c}");
        assert_eq!(spherical_triangle_pdf(a, b, c), 0.0);
        assert!(sample_spherical_triangle(a, b, c, u).is_none());
    }
}
