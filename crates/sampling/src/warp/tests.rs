//! Invariants every warp shares: inverses undo the warp, and the corners of the unit square give
//! finite points with finite, non-negative densities.

use super::*;
use glam::{Vec2, Vec3};
use proptest::prelude::*;

/// The largest f32 below 1.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON;
const CONE_COS_MAX: f32 = 0.3;
const TRIANGLE: [Vec3; 3] = [
    Vec3::ZERO,
    Vec3::new(2.0, 0.0, 0.0),
    Vec3::new(0.5, 1.5, 0.25),
];

/// Distance between two points of the unit square, with the azimuth coordinate (y) on a circle.
fn torus_distance(a: Vec2, b: Vec2) -> f32 {
    let dy = (a.y - b.y).abs();
    Vec2::new(a.x - b.x, dy.min(1.0 - dy)).length()
}

fn unit_square() -> impl Strategy<Value = Vec2> {
    proptest::array::uniform2(0.0f32..1.0).prop_map(Vec2::from)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn uniform_hemisphere_inverts(u in unit_square()) {
        let back = invert_uniform_hemisphere(sample_uniform_hemisphere(u));
        prop_assert!(torus_distance(u, back) < 1e-4, "{u} -> {back}");
    }

    #[test]
    fn cosine_hemisphere_inverts(u in unit_square()) {
        let back = invert_cosine_hemisphere(sample_cosine_hemisphere(u));
        prop_assert!((u - back).length() < 1e-4, "{u} -> {back}");
    }

    #[test]
    fn uniform_sphere_inverts(u in unit_square()) {
        let back = invert_uniform_sphere(sample_uniform_sphere(u));
        prop_assert!(torus_distance(u, back) < 1e-4, "{u} -> {back}");
    }

    #[test]
    fn concentric_disk_inverts(u in unit_square()) {
        let back = invert_concentric_disk(sample_concentric_disk(u));
        prop_assert!((u - back).length() < 1e-4, "{u} -> {back}");
    }

    #[test]
    fn uniform_cone_inverts(u in unit_square()) {
        let back = invert_uniform_cone(sample_uniform_cone(u, CONE_COS_MAX), CONE_COS_MAX);
        prop_assert!(torus_distance(u, back) < 1e-4, "{u} -> {back}");
    }

    #[test]
    fn uniform_triangle_inverts(u in unit_square()) {
        let back = invert_uniform_triangle(sample_uniform_triangle(u));
        prop_assert!((u - back).length() < 1e-4, "{u} -> {back}");
    }
}

fn corners() -> Vec<Vec2> {
    let values = [0.0, 0.5, ONE_MINUS_EPS];
    values
        .iter()
        .flat_map(|&x| values.iter().map(move |&y| Vec2::new(x, y)))
        .collect()
}

fn assert_unit(w: Vec3, pdf: f32, name: &str, u: Vec2) {
    assert!(
        w.is_finite() && (w.length() - 1.0).abs() < 1e-5,
        "{name}({u}) = {w}"
    );
    assert!(pdf.is_finite() && pdf >= 0.0, "{name}({u}) pdf = {pdf}");
}

#[test]
fn corners_give_finite_unit_directions_and_densities() {
    for u in corners() {
        let w = sample_uniform_hemisphere(u);
        assert_unit(w, uniform_hemisphere_pdf(w), "uniform_hemisphere", u);
        let w = sample_cosine_hemisphere(u);
        assert_unit(w, cosine_hemisphere_pdf(w), "cosine_hemisphere", u);
        let w = sample_uniform_sphere(u);
        assert_unit(w, uniform_sphere_pdf(w), "uniform_sphere", u);
        for cos_max in [-1.0, 0.0, CONE_COS_MAX, ONE_MINUS_EPS] {
            let w = sample_uniform_cone(u, cos_max);
            assert_unit(w, uniform_cone_pdf(w, cos_max), "uniform_cone", u);
        }
    }
}

#[test]
fn corners_give_finite_points_and_densities() {
    let [p0, p1, p2] = TRIANGLE;
    for u in corners() {
        let d = sample_concentric_disk(u);
        let pdf = concentric_disk_pdf(d);
        assert!(d.is_finite() && d.length() <= 1.0 + 1e-6, "disk({u}) = {d}");
        assert!(pdf.is_finite() && pdf > 0.0, "disk({u}) pdf = {pdf}");
        let b = sample_uniform_triangle(u);
        assert!(
            b.is_finite() && b.min_element() >= 0.0,
            "triangle({u}) = {b}"
        );
        assert!((b.element_sum() - 1.0).abs() < 1e-6, "triangle({u}) = {b}");
        let p = sample_triangle_point(u, p0, p1, p2);
        let pdf = uniform_triangle_pdf(p0, p1, p2);
        assert!(
            p.is_finite() && pdf.is_finite() && pdf > 0.0,
            "triangle({u}) = {p}, {pdf}"
        );
    }
}

#[test]
fn densities_vanish_outside_their_support() {
    assert_eq!(uniform_hemisphere_pdf(-Vec3::Z), 0.0);
    assert_eq!(cosine_hemisphere_pdf(-Vec3::Z), 0.0);
    assert_eq!(uniform_cone_pdf(Vec3::X, CONE_COS_MAX), 0.0);
    assert_eq!(concentric_disk_pdf(Vec2::new(1.0, 0.5)), 0.0);
}
