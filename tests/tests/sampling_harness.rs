//! The χ² harness as other crates use it (feature `testing`): warps composed with a `Frame`
//! about an arbitrary normal, checked in world space, with a negative control.

use glam::{Vec2, Vec3};
use radiant_sampling::frame::Frame;
use radiant_sampling::testing::{ChiSquareTest, SphereDomain};
use radiant_sampling::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};

fn normal() -> Vec3 {
    Vec3::new(0.3, -0.8, 0.52).normalize()
}

#[test]
fn cosine_lobe_about_a_tilted_normal_matches_its_pdf() {
    let frame = Frame::from_normal(normal());
    let outcome = ChiSquareTest::new(SphereDomain).run(
        |u: Vec2| Some(frame.to_world(sample_cosine_hemisphere(u))),
        |w| cosine_hemisphere_pdf(frame.to_local(w)) as f64,
    );
    assert!(outcome.passes(0.01, 1), "{outcome}");
    assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
}

/// Negative control: directions built with the inverse rotation do not follow the pdf.
#[test]
fn a_wrongly_rotated_lobe_is_rejected() {
    let frame = Frame::from_normal(normal());
    let outcome = ChiSquareTest::new(SphereDomain).run(
        |u: Vec2| Some(frame.to_local(sample_cosine_hemisphere(u))),
        |w| cosine_hemisphere_pdf(frame.to_local(w)) as f64,
    );
    assert!(!outcome.passes(0.01, 1), "{outcome}");
}
