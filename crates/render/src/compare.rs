//! Image comparison: error metrics against a reference, and a per-pixel z-test of a film.
//!
//! Metrics (all over pixels × the three channels, accumulated in f64 in pixel order):
//! - RMSE = sqrt(mean((a − b)²));
//! - relMSE = mean((a − b)² / (b² + ε)) with ε = [`REL_MSE_EPSILON`] = 10⁻², the design's
//!   definition (b is the reference; ε keeps black pixels from dominating);
//! - mean absolute error = mean(|a − b|);
//! - the image means per channel of both images.
//!
//! Non-finite pixel values propagate into the metrics (a NaN in gives a NaN out), so a broken
//! image cannot look good.
//!
//! The z-test ([`z_test_against_reference`], [`z_test_films`]) checks agreement per
//! pixel-channel: z = (mean − reference) / sqrt(variance of the mean [+ the reference's]). Under
//! the null hypothesis (both estimate the same value, normal errors) |z| exceeds the Šidák
//! threshold Φ⁻¹(1 − α'/2), α' = 1 − (1 − α)^(1/m) over all m pixel-channels, in any of them
//! with probability α. The variance is itself estimated, so z is Student-t with n − 1 degrees of
//! freedom rather than normal: use enough samples per pixel (tens or more) for the threshold to
//! hold.

use crate::film::{Film, TileBounds};
use crate::output::RgbImage;
use glam::{DVec3, Vec3};

/// The ε of relMSE = mean((a − b)² / (b² + ε)).
pub const REL_MSE_EPSILON: f64 = 1e-2;

/// Why two images could not be compared.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompareError {
    /// The images differ in size.
    #[error(
        "images differ in size: {test_width}×{test_height} against {reference_width}×{reference_height}"
    )]
    SizeMismatch {
        /// Width of the image under test.
        test_width: u32,
        /// Height of the image under test.
        test_height: u32,
        /// Width of the reference.
        reference_width: u32,
        /// Height of the reference.
        reference_height: u32,
    },
    /// There is nothing to compare (no pixels, or an empty region).
    #[error("no pixels to compare")]
    Empty,
    /// A region reaches outside the images.
    #[error("region {region:?} lies outside the {width}×{height} images")]
    RegionOutOfBounds {
        /// The region asked for.
        region: TileBounds,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// An image's pixel list does not match its width · height.
    #[error("an image holds {pixels} pixels but claims {width}×{height}")]
    Inconsistent {
        /// Claimed width.
        width: u32,
        /// Claimed height.
        height: u32,
        /// Actual pixel count.
        pixels: usize,
    },
}

/// Error metrics of an image against a reference (see the module docs for definitions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageComparison {
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative mean squared error, mean((a − b)² / (b² + 10⁻²)).
    pub rel_mse: f64,
    /// Mean absolute error.
    pub mean_absolute_error: f64,
    /// Mean per channel of the image under test (over the compared pixels).
    pub test_mean: DVec3,
    /// Mean per channel of the reference (over the compared pixels).
    pub reference_mean: DVec3,
}

/// The mean per channel of an image (f64 accumulation in pixel order); zero if empty.
pub fn image_mean(image: &RgbImage) -> DVec3 {
    if image.pixels.is_empty() {
        return DVec3::ZERO;
    }
    image.pixels.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / image.pixels.len() as f64
}

/// Compares `test` against `reference` over the whole image.
pub fn compare_images(
    test: &RgbImage,
    reference: &RgbImage,
) -> Result<ImageComparison, CompareError> {
    check_same_size(test, reference)?;
    metrics(test.pixels.iter().zip(&reference.pixels))
}

/// Compares `test` against `reference` over one rectangle (e.g. the regions of the Veach
/// scene); means are over the rectangle.
pub fn compare_region(
    test: &RgbImage,
    reference: &RgbImage,
    region: TileBounds,
) -> Result<ImageComparison, CompareError> {
    check_same_size(test, reference)?;
    let inside = u64::from(region.x) + u64::from(region.width) <= u64::from(test.width)
        && u64::from(region.y) + u64::from(region.height) <= u64::from(test.height);
    if !inside {
        return Err(CompareError::RegionOutOfBounds {
            region,
            width: test.width,
            height: test.height,
        });
    }
    let width = test.width as usize;
    let pairs = (region.y..region.y + region.height).flat_map(|y| {
        let start = y as usize * width + region.x as usize;
        let end = start + region.width as usize;
        test.pixels[start..end]
            .iter()
            .zip(&reference.pixels[start..end])
    });
    metrics(pairs)
}

fn check_consistent(image: &RgbImage) -> Result<(), CompareError> {
    if image.is_consistent() {
        Ok(())
    } else {
        Err(CompareError::Inconsistent {
            width: image.width,
            height: image.height,
            pixels: image.pixels.len(),
        })
    }
}

fn check_same_size(test: &RgbImage, reference: &RgbImage) -> Result<(), CompareError> {
    check_consistent(test)?;
    check_consistent(reference)?;
    if (test.width, test.height) != (reference.width, reference.height) {
        return Err(CompareError::SizeMismatch {
            test_width: test.width,
            test_height: test.height,
            reference_width: reference.width,
            reference_height: reference.height,
        });
    }
    Ok(())
}

fn metrics<'a>(
    pairs: impl Iterator<Item = (&'a Vec3, &'a Vec3)>,
) -> Result<ImageComparison, CompareError> {
    let (mut squared, mut relative, mut absolute) = (0.0f64, 0.0f64, 0.0f64);
    let (mut test_sum, mut reference_sum) = (DVec3::ZERO, DVec3::ZERO);
    let mut pixels = 0usize;
    for (a, b) in pairs {
        let (a, b) = (a.as_dvec3(), b.as_dvec3());
        let difference = a - b;
        let d2 = difference * difference;
        squared += d2.element_sum();
        relative += (d2 / (b * b + DVec3::splat(REL_MSE_EPSILON))).element_sum();
        absolute += difference.abs().element_sum();
        test_sum += a;
        reference_sum += b;
        pixels += 1;
    }
    if pixels == 0 {
        return Err(CompareError::Empty);
    }
    let values = 3.0 * pixels as f64;
    Ok(ImageComparison {
        rmse: (squared / values).sqrt(),
        rel_mse: relative / values,
        mean_absolute_error: absolute / values,
        test_mean: test_sum / pixels as f64,
        reference_mean: reference_sum / pixels as f64,
    })
}

// ---------------------------------------------------------------------------------------------
// The per-pixel z-test

/// The result of a per-pixel-channel z-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZTestOutcome {
    /// Pixel-channels tested: 3 · pixels.
    pub pixel_channels: usize,
    /// Pixel-channels with |z| at or below the threshold.
    pub passed: usize,
    /// Pixel-channels that could not be tested (fewer than 2 samples, or a non-finite value);
    /// they count as not passed.
    pub undetermined: usize,
    /// The two-sided Šidák-corrected threshold on |z|.
    pub z_threshold: f64,
    /// The largest finite |z| seen (0 if none).
    pub max_abs_z: f64,
}

impl ZTestOutcome {
    /// passed / pixel_channels (0 for an empty test).
    pub fn pass_fraction(&self) -> f64 {
        if self.pixel_channels == 0 {
            0.0
        } else {
            self.passed as f64 / self.pixel_channels as f64
        }
    }
}

/// z-tests a film's pixel means against an exact reference image: z = (mean − ref) /
/// sqrt(variance of the mean), family-wise level `alpha` (e.g. 0.01) over all pixel-channels.
pub fn z_test_against_reference(
    film: &Film,
    reference: &RgbImage,
    alpha: f64,
) -> Result<ZTestOutcome, CompareError> {
    check_same_size(&film_shape(film), reference)?;
    let (mean, variance) = film_columns(film);
    let reference_mean: Vec<DVec3> = reference.pixels.iter().map(|p| p.as_dvec3()).collect();
    let exact = vec![Some(DVec3::ZERO); reference.pixels.len()];
    Ok(z_test_columns(
        &mean,
        &variance,
        &reference_mean,
        &exact,
        alpha,
    ))
}

/// z-tests two films against each other: z = (mean_a − mean_b) / sqrt(var_a + var_b), with each
/// film's variance of the mean, family-wise level `alpha` over all pixel-channels.
pub fn z_test_films(a: &Film, b: &Film, alpha: f64) -> Result<ZTestOutcome, CompareError> {
    check_same_size(&film_shape(a), &film_shape(b))?;
    let (mean_a, var_a) = film_columns(a);
    let (mean_b, var_b) = film_columns(b);
    Ok(z_test_columns(&mean_a, &var_a, &mean_b, &var_b, alpha))
}

/// A black image of the film's size, for the size checks.
fn film_shape(film: &Film) -> RgbImage {
    RgbImage::new(film.width(), film.height())
}

/// A film's per-pixel f64 mean and variance of the mean (None for n < 2), row-major.
fn film_columns(film: &Film) -> (Vec<DVec3>, Vec<Option<DVec3>>) {
    let mut means = Vec::with_capacity(film.pixel_count());
    let mut variances = Vec::with_capacity(film.pixel_count());
    for y in 0..film.height() {
        for x in 0..film.width() {
            means.push(film.mean(x, y));
            variances.push(film.variance_of_mean(x, y));
        }
    }
    (means, variances)
}

fn z_test_columns(
    mean_a: &[DVec3],
    variance_a: &[Option<DVec3>],
    mean_b: &[DVec3],
    variance_b: &[Option<DVec3>],
    alpha: f64,
) -> ZTestOutcome {
    let pixel_channels = 3 * mean_a.len();
    let z_threshold = sidak_two_sided_z_threshold(alpha, pixel_channels);
    let (mut passed, mut undetermined, mut max_abs_z) = (0, 0, 0.0f64);
    for i in 0..mean_a.len() {
        let (Some(va), Some(vb)) = (variance_a[i], variance_b[i]) else {
            undetermined += 3;
            continue;
        };
        for channel in 0..3 {
            let difference = mean_a[i][channel] - mean_b[i][channel];
            let variance = va[channel] + vb[channel];
            if !difference.is_finite() || !variance.is_finite() {
                undetermined += 1;
                continue;
            }
            let abs_z = if variance > 0.0 {
                difference.abs() / variance.sqrt()
            } else if difference == 0.0 {
                0.0
            } else {
                f64::INFINITY
            };
            if abs_z.is_finite() {
                max_abs_z = max_abs_z.max(abs_z);
            }
            if abs_z <= z_threshold {
                passed += 1;
            }
        }
    }
    ZTestOutcome {
        pixel_channels,
        passed,
        undetermined,
        z_threshold,
        max_abs_z,
    }
}

/// The per-test level that keeps the family-wise level at `alpha` over `tests` independent
/// tests (Šidák): 1 − (1 − α)^(1/tests), computed as −expm1(ln1p(−α) / tests) to keep its
/// digits when it is tiny.
pub fn sidak_level(alpha: f64, tests: usize) -> f64 {
    -((-alpha).ln_1p() / tests.max(1) as f64).exp_m1()
}

/// The two-sided |z| threshold at family-wise level `alpha` over `tests` tests:
/// Φ⁻¹(1 − α'/2) with α' = [`sidak_level`], computed as −Φ⁻¹(α'/2) (no cancellation in 1 − p).
pub fn sidak_two_sided_z_threshold(alpha: f64, tests: usize) -> f64 {
    -normal_quantile(0.5 * sidak_level(alpha, tests))
}

/// Φ⁻¹(p), the standard normal quantile, by Acklam's rational approximation (P. J. Acklam,
/// "An algorithm for computing the inverse normal cumulative distribution function", 2003):
/// a central rational function for 0.02425 ≤ p ≤ 0.97575 and a tail one in q = sqrt(−2 ln p)
/// outside. Relative error below 1.15·10⁻⁹ over (0, 1), ample for a test threshold. Returns
/// ∓∞ at 0 and 1 and NaN outside [0, 1].
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::distribution::{ContinuousCDF, Normal};

    fn image(width: u32, height: u32, values: &[[f32; 3]]) -> RgbImage {
        RgbImage {
            width,
            height,
            pixels: values.iter().map(|&v| Vec3::from_array(v)).collect(),
        }
    }

    #[test]
    fn metrics_match_hand_computation() {
        let a = image(2, 1, &[[1.0, 2.0, 0.0], [0.5, 0.0, 3.0]]);
        let b = image(2, 1, &[[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let c = compare_images(&a, &b).unwrap();
        // Differences: 0, 1, 0, 0.5, 0, 2 → squares 0, 1, 0, 0.25, 0, 4 (sum 5.25, 6 values).
        assert!((c.rmse - (5.25f64 / 6.0).sqrt()).abs() < 1e-15);
        assert!((c.mean_absolute_error - 3.5 / 6.0).abs() < 1e-15);
        // Relative: 1/(1 + 0.01) + 0.25/(0 + 0.01) + 4/(1 + 0.01), over 6.
        let rel = (1.0 / 1.01 + 0.25 / 0.01 + 4.0 / 1.01) / 6.0;
        assert!((c.rel_mse - rel).abs() < 1e-12, "{} vs {rel}", c.rel_mse);
        assert_eq!(c.test_mean, DVec3::new(0.75, 1.0, 1.5));
        assert_eq!(c.reference_mean, DVec3::new(0.5, 0.5, 0.5));
        assert_eq!(image_mean(&a), DVec3::new(0.75, 1.0, 1.5));

        let same = compare_images(&a, &a).unwrap();
        assert_eq!(
            (same.rmse, same.rel_mse, same.mean_absolute_error),
            (0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn region_metrics_cover_only_the_region() {
        let a = image(2, 2, &[[1.0; 3], [5.0; 3], [1.0; 3], [5.0; 3]]);
        let b = image(2, 2, &[[1.0; 3], [1.0; 3], [1.0; 3], [1.0; 3]]);
        let left = TileBounds {
            x: 0,
            y: 0,
            width: 1,
            height: 2,
        };
        let right = TileBounds {
            x: 1,
            y: 0,
            width: 1,
            height: 2,
        };
        assert_eq!(compare_region(&a, &b, left).unwrap().rmse, 0.0);
        assert_eq!(compare_region(&a, &b, right).unwrap().rmse, 4.0);
        assert_eq!(
            compare_region(&a, &b, right).unwrap().test_mean,
            DVec3::splat(5.0)
        );
        let outside = TileBounds {
            x: 1,
            y: 1,
            width: 2,
            height: 1,
        };
        assert!(matches!(
            compare_region(&a, &b, outside),
            Err(CompareError::RegionOutOfBounds { .. })
        ));
        let empty = TileBounds {
            x: 0,
            y: 0,
            width: 0,
            height: 0,
        };
        assert_eq!(compare_region(&a, &b, empty), Err(CompareError::Empty));
    }

    #[test]
    fn mismatched_or_empty_images_are_errors() {
        let a = RgbImage::new(4, 3);
        let b = RgbImage::new(3, 4);
        let err = compare_images(&a, &b).unwrap_err();
        assert!(matches!(err, CompareError::SizeMismatch { .. }));
        assert_eq!(err.to_string(), "images differ in size: 4×3 against 3×4");
        assert_eq!(
            compare_images(&RgbImage::new(0, 0), &RgbImage::new(0, 0)),
            Err(CompareError::Empty)
        );
        let broken = RgbImage {
            width: 2,
            height: 2,
            pixels: vec![Vec3::ZERO],
        };
        assert!(matches!(
            compare_images(&broken, &RgbImage::new(2, 2)),
            Err(CompareError::Inconsistent { .. })
        ));
        let nan = image(1, 1, &[[f32::NAN, 0.0, 0.0]]);
        assert!(
            compare_images(&nan, &RgbImage::new(1, 1))
                .unwrap()
                .rmse
                .is_nan()
        );
    }

    #[test]
    fn acklam_quantile_matches_statrs() {
        let normal = Normal::standard();
        for &p in &[
            1e-300, 1e-12, 1e-6, 0.001, 0.02, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.97575, 0.99, 0.999_999,
        ] {
            let ours = normal_quantile(p);
            let reference = normal.inverse_cdf(p);
            assert!(
                (ours - reference).abs() <= 2e-9 * reference.abs().max(1.0),
                "p = {p}: {ours} vs {reference}"
            );
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
        assert!(normal_quantile(1.5).is_nan());
        // Two-sided 5% at one test: 1.95996.
        assert!((sidak_two_sided_z_threshold(0.05, 1) - 1.959_963_985).abs() < 1e-8);
        // Šidák over 10⁶ tests at 1%: α' ≈ 1.005e-8, threshold ≈ 5.73.
        let t = sidak_two_sided_z_threshold(0.01, 1_000_000);
        let expected = -normal.inverse_cdf(0.5 * (1.0 - 0.99f64.powf(1e-6)));
        assert!((t - expected).abs() < 1e-6, "{t} vs {expected}");
    }

    /// A film of `n` samples per pixel: value + a deterministic, zero-mean ±spread noise.
    fn noisy_film(
        width: u32,
        height: u32,
        n: u32,
        value: impl Fn(u32, u32) -> f32,
        seed: u64,
    ) -> Film {
        use radiant_sampling::sampler::{IndependentSampler, Sampler};
        let mut film = Film::new(width, height);
        for y in 0..height {
            for x in 0..width {
                let mut rng = IndependentSampler::new(u64::from(y * width + x), 0, seed);
                for _ in 0..n {
                    let noise =
                        Vec3::new(rng.next_1d(), rng.next_1d(), rng.next_1d()) - Vec3::splat(0.5);
                    film.add_sample(x, y, Vec3::splat(value(x, y)) + noise);
                }
            }
        }
        film
    }

    #[test]
    fn z_test_accepts_agreement_and_rejects_a_bias() {
        let (w, h, n) = (32, 32, 64);
        let truth = |x: u32, y: u32| 1.0 + 0.01 * (x + y) as f32;
        let reference = RgbImage {
            width: w,
            height: h,
            pixels: (0..h)
                .flat_map(|y| (0..w).map(move |x| Vec3::splat(truth(x, y))))
                .collect(),
        };
        let film = noisy_film(w, h, n, truth, 1);
        let outcome = z_test_against_reference(&film, &reference, 0.01).unwrap();
        assert_eq!(outcome.pixel_channels, 3 * 32 * 32);
        assert_eq!(outcome.undetermined, 0);
        assert!(outcome.pass_fraction() >= 0.99, "{outcome:?}");

        let other = noisy_film(w, h, n, truth, 2);
        assert!(z_test_films(&film, &other, 0.01).unwrap().pass_fraction() >= 0.99);

        // Negative control: a 20% bias, 0.2 to 0.32 here, against a standard error of
        // (1/√12)/√64 ≈ 0.036: z ≈ 5.5 to 9, above the threshold ≈ 4.65.
        let biased = noisy_film(w, h, n, |x, y| truth(x, y) * 1.2, 3);
        let outcome = z_test_against_reference(&biased, &reference, 0.01).unwrap();
        assert!(outcome.pass_fraction() < 0.5, "{outcome:?}");
        assert!(z_test_films(&biased, &other, 0.01).unwrap().pass_fraction() < 0.5);

        let err = z_test_against_reference(&film, &RgbImage::new(3, 3), 0.01).unwrap_err();
        assert!(matches!(err, CompareError::SizeMismatch { .. }));
    }

    #[test]
    fn z_test_edge_cases() {
        let mut film = Film::new(2, 1);
        film.add_sample(0, 0, Vec3::ONE); // one sample: undetermined
        for _ in 0..4 {
            film.add_sample(1, 0, Vec3::splat(2.0)); // zero variance
        }
        let reference = image(2, 1, &[[1.0; 3], [2.0, 2.0, 3.0]]);
        let outcome = z_test_against_reference(&film, &reference, 0.01).unwrap();
        assert_eq!(outcome.undetermined, 3);
        assert_eq!(outcome.passed, 2); // equal with zero variance passes, the unequal one fails
        assert_eq!(outcome.max_abs_z, 0.0);
    }
}
