//! Where a camera sample lands inside its pixel: the pixel reconstruction filter, by filter
//! importance sampling (Ernst et al. 2006; pbrt-v4's `FilterSampler`).
//!
//! Each sample of pixel (px, py) is drawn from the filter's density about the pixel centre
//! (px + ½, py + ½) and adds to that pixel alone with weight 1. The pixel's expected value is
//! then the filter-weighted integral of the image, with no ratio estimator and no splatting
//! between pixels, so tiles stay independent. Film coordinates are in pixels with (0, 0) the
//! top-left corner of the top-left pixel, x to the right and y down.

use glam::Vec2;

/// The pixel reconstruction filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum PixelFilter {
    /// Uniform over the pixel square (the lecture's choice): density 1 on [−½, ½)² about the
    /// centre.
    #[default]
    Box,
    /// The separable tent of radius 1 pixel, as Mitsuba's `tent` filter with its default
    /// radius: density (1 − |dx|)(1 − |dy|) on [−1, 1]² about the centre.
    Tent,
}

impl PixelFilter {
    /// The name used in scene files and on the command line: `box` or `tent`.
    pub fn name(self) -> &'static str {
        match self {
            PixelFilter::Box => "box",
            PixelFilter::Tent => "tent",
        }
    }

    /// The filter of a name given by [`PixelFilter::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "box" => Some(PixelFilter::Box),
            "tent" => Some(PixelFilter::Tent),
            _ => None,
        }
    }

    /// The filter's support radius in pixels (half the side of its square support).
    pub fn radius(self) -> f32 {
        match self {
            PixelFilter::Box => 0.5,
            PixelFilter::Tent => 1.0,
        }
    }

    /// The sampling density per unit film area (pixels²) of an offset from the pixel centre;
    /// it integrates to 1.
    pub fn density(self, offset: Vec2) -> f32 {
        match self {
            PixelFilter::Box => box_density_1d(offset.x) * box_density_1d(offset.y),
            PixelFilter::Tent => tent_density_1d(offset.x) * tent_density_1d(offset.y),
        }
    }
}

/// The film position (in pixels) of a camera sample of pixel (`pixel_x`, `pixel_y`) driven by
/// the uniform `u` ∈ [0, 1)²: the pixel centre plus an offset drawn from `filter`'s density.
/// For [`PixelFilter::Box`] that is `pixel + u`, kept inside [pixel, pixel + 1); for [`PixelFilter::Tent`] each axis is
/// warped independently by the tent's inverse CDF ([`sample_tent`]).
#[inline]
pub fn sample_film_position(filter: PixelFilter, pixel_x: u32, pixel_y: u32, u: Vec2) -> Vec2 {
    let pixel = Vec2::new(pixel_x as f32, pixel_y as f32);
    match filter {
        // pixel + u can round up to pixel + 1 in f32 for u within 2^-24 of 1 (pixel ≥ 1): keep
        // the sample inside its half-open pixel [pixel, pixel + 1).
        PixelFilter::Box => (pixel + u).min((pixel + Vec2::ONE).map(f32::next_down)),
        PixelFilter::Tent => {
            pixel + Vec2::splat(0.5) + Vec2::new(sample_tent(u.x), sample_tent(u.y))
        }
    }
}

/// Inverse-CDF sampling of the unit tent p(t) = 1 − |t| on [−1, 1]. Its CDF is (1 + t)²/2 for
/// t ≤ 0 and 1 − (1 − t)²/2 for t ≥ 0, so t = √(2u) − 1 for u < ½ and 1 − √(2 − 2u) otherwise
/// (pbrt-v4's `SampleTent`, Mitsuba's tent filter). Monotone in u, and u = 0 gives −1.
#[inline]
pub fn sample_tent(u: f32) -> f32 {
    if u < 0.5 {
        (2.0 * u).sqrt() - 1.0
    } else {
        1.0 - (2.0 - 2.0 * u).sqrt()
    }
}

/// The unit tent density 1 − |t| on [−1, 1], 0 outside.
#[inline]
pub fn tent_density_1d(t: f32) -> f32 {
    (1.0 - t.abs()).max(0.0)
}

/// The unit box density: 1 on [−½, ½), 0 outside.
#[inline]
fn box_density_1d(t: f32) -> f32 {
    if (-0.5..0.5).contains(&t) { 1.0 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_sampling::sampler::{IndependentSampler, Sampler};
    use radiant_sampling::testing::chi_square_counts;

    /// ∫ from −1 to t of the unit tent (its CDF).
    fn tent_cdf(t: f64) -> f64 {
        let t = t.clamp(-1.0, 1.0);
        if t <= 0.0 {
            0.5 * (1.0 + t).powi(2)
        } else {
            1.0 - 0.5 * (1.0 - t).powi(2)
        }
    }

    /// Expected counts of `n` samples in `bins` equal bins over [−1, 1] under the tent.
    fn tent_expected(bins: usize, n: usize) -> Vec<f64> {
        (0..bins)
            .map(|i| {
                let a = -1.0 + 2.0 * i as f64 / bins as f64;
                let b = -1.0 + 2.0 * (i + 1) as f64 / bins as f64;
                n as f64 * (tent_cdf(b) - tent_cdf(a))
            })
            .collect()
    }

    /// Observed offsets from the centre of pixel (5, 9), x and y, binned over [−1, 1].
    fn binned_offsets(
        sample: impl Fn(Vec2) -> Vec2,
        bins: usize,
        n: usize,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut rng = IndependentSampler::new(17, 0, 2024);
        let (mut xs, mut ys, mut joint) =
            (vec![0.0; bins], vec![0.0; bins], vec![0.0; bins * bins]);
        let bin = |t: f32| (((t + 1.0) * 0.5 * bins as f32) as usize).min(bins - 1);
        for _ in 0..n {
            let offset = sample(rng.next_2d()) - Vec2::new(5.5, 9.5);
            assert!(offset.abs().max_element() <= 1.0, "{offset}");
            let (bx, by) = (bin(offset.x), bin(offset.y));
            xs[bx] += 1.0;
            ys[by] += 1.0;
            joint[by * bins + bx] += 1.0;
        }
        (xs, ys, joint)
    }

    #[test]
    fn tent_marginals_and_joint_pass_chi_square() {
        let (bins, n) = (40, 400_000);
        let (xs, ys, _) = binned_offsets(
            |u| sample_film_position(PixelFilter::Tent, 5, 9, u),
            bins,
            n,
        );
        let expected = tent_expected(bins, n);
        for (axis, observed) in [("x", &xs), ("y", &ys)] {
            let outcome = chi_square_counts(observed, &expected);
            assert!(outcome.passes(0.01, 3), "tent {axis}: {outcome:?}");
        }
        // Separability: the joint histogram against the product of the marginals.
        let bins2 = 16;
        let (_, _, joint) = binned_offsets(
            |u| sample_film_position(PixelFilter::Tent, 5, 9, u),
            bins2,
            n,
        );
        let marginal = tent_expected(bins2, 1);
        let expected_joint: Vec<f64> = (0..bins2 * bins2)
            .map(|i| n as f64 * marginal[i / bins2] * marginal[i % bins2])
            .collect();
        let outcome = chi_square_counts(&joint, &expected_joint);
        assert!(outcome.passes(0.01, 3), "tent joint: {outcome:?}");
    }

    #[test]
    fn box_sampler_fails_the_tent_test_negative_control() {
        let (bins, n) = (40, 400_000);
        let (xs, _, _) =
            binned_offsets(|u| sample_film_position(PixelFilter::Box, 5, 9, u), bins, n);
        let outcome = chi_square_counts(&xs, &tent_expected(bins, n));
        assert!(
            !outcome.passes(0.01, 1),
            "box accepted as tent: {outcome:?}"
        );
        // A subtler bug: a tent of radius 0.9 (scaled warp) must also be caught.
        let (xs, _, _) = binned_offsets(
            |u| Vec2::new(5.5 + 0.9 * sample_tent(u.x), 9.5 + 0.9 * sample_tent(u.y)),
            bins,
            n,
        );
        let outcome = chi_square_counts(&xs, &tent_expected(bins, n));
        assert!(
            !outcome.passes(0.01, 1),
            "narrow tent accepted: {outcome:?}"
        );
    }

    #[test]
    fn box_is_uniform_in_the_pixel() {
        assert_eq!(
            sample_film_position(PixelFilter::Box, 3, 4, Vec2::ZERO),
            Vec2::new(3.0, 4.0)
        );
        let p = sample_film_position(PixelFilter::Box, 3, 4, Vec2::new(0.25, 0.75));
        assert_eq!(p, Vec2::new(3.25, 4.75));
        // The largest u below 1 would round 5 + u up to 6 in f32: it must stay in pixel 5.
        let last = 1.0 - f32::EPSILON / 2.0;
        let p = sample_film_position(PixelFilter::Box, 5, 5, Vec2::splat(last));
        assert!(p.x < 6.0 && p.y < 6.0 && p.x > 5.99, "{p}");
        let (bins, n) = (20, 100_000);
        let (xs, _, _) =
            binned_offsets(|u| sample_film_position(PixelFilter::Box, 5, 9, u), bins, n);
        // Over [−1, 1] in 20 bins, the box fills the middle 10 uniformly.
        let expected: Vec<f64> = (0..bins)
            .map(|i| {
                if (5..15).contains(&i) {
                    n as f64 / 10.0
                } else {
                    0.0
                }
            })
            .collect();
        let outcome = chi_square_counts(&xs, &expected);
        assert!(outcome.passes(0.01, 1), "{outcome:?} {xs:?}");
    }

    #[test]
    fn tent_warp_endpoints_and_monotonicity() {
        assert_eq!(sample_tent(0.0), -1.0);
        assert_eq!(sample_tent(0.5), 0.0);
        assert!(sample_tent(1.0 - f32::EPSILON / 2.0) < 1.0);
        let values: Vec<f32> = (0..=1000).map(|i| sample_tent(i as f32 / 1001.0)).collect();
        assert!(values.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(
            sample_film_position(PixelFilter::Tent, 2, 7, Vec2::splat(0.5)),
            Vec2::new(2.5, 7.5)
        );
    }

    #[test]
    fn densities_integrate_to_one_and_names_round_trip() {
        for filter in [PixelFilter::Box, PixelFilter::Tent] {
            let steps = 400;
            let h = 2.0 / steps as f32;
            let mut total = 0.0f64;
            for i in 0..steps {
                for j in 0..steps {
                    let p = Vec2::new(-1.0 + (i as f32 + 0.5) * h, -1.0 + (j as f32 + 0.5) * h);
                    total += f64::from(filter.density(p) * h * h);
                }
            }
            assert!((total - 1.0).abs() < 1e-3, "{filter:?}: {total}");
            assert_eq!(PixelFilter::from_name(filter.name()), Some(filter));
            assert_eq!(filter.density(Vec2::splat(filter.radius() + 0.01)), 0.0);
        }
        assert_eq!(PixelFilter::from_name("gaussian"), None);
        assert_eq!(PixelFilter::default(), PixelFilter::Box);
    }
}
