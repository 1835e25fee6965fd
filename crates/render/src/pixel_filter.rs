//! The pixel reconstruction filter, and where a camera sample lands inside its pixel.
//!
//! Two reconstructions of the same filter f (separable, f(dx, dy) = f₁(dx)·f₁(dy)):
//! - **splatting** ([`Reconstruction::Splat`], the default; Mitsuba 3's film): a sample of pixel
//!   p is placed uniformly in p (film position p + u) and added to *every* pixel j whose filter
//!   support covers it with weight w = f(x − c_j), c_j the centre of j; each pixel's value is
//!   Σ w·L / Σ w (a ratio estimator, see [`crate::film`]);
//! - **filter importance sampling** ([`Reconstruction::Importance`]; Ernst et al. 2006,
//!   pbrt-v4's `FilterSampler`): a sample of pixel p is drawn from f's density about p's centre
//!   and adds to p alone with weight 1.
//!
//! Both estimate the filter-weighted integral of the image about each pixel centre. The box
//! filter is the same under both (weight 1 to its own pixel). Film coordinates are in pixels
//! with (0, 0) the top-left corner of the top-left pixel, x to the right and y down; pixel
//! (i, j) has its centre at (i + ½, j + ½).

use glam::Vec2;

/// The widest filter support radius accepted, in pixels: each sample is splatted into up to
/// (2·radius + 1)² pixels, so a wider filter would cost more than it could be worth.
pub const MAX_FILTER_RADIUS: f32 = 16.0;

/// The pixel reconstruction filter (Mitsuba 3's `box`, `tent`, `gaussian`, `mitchell`,
/// `catmullrom` and `lanczos`). Equality and hashing compare the parameters' bits. The last
/// three have negative lobes: they are always splatted (a pixel's weight sum can then be small
/// or negative with few samples, as in Mitsuba).
#[derive(Debug, Clone, Copy, Default)]
pub enum PixelFilter {
    /// 1 on [−½, ½)² about the centre: each sample counts for its own pixel only.
    #[default]
    Box,
    /// The separable tent f₁(t) = max(0, 1 − |t|/radius) (Mitsuba's `tent`, radius default 1).
    Tent {
        /// Support radius in pixels, in (0, [`MAX_FILTER_RADIUS`]].
        radius: f32,
    },
    /// Mitsuba's windowed Gaussian f₁(t) = max(0, exp(−t²/(2σ²)) − exp(−(4σ)²/(2σ²))): cut off
    /// at 4σ and shifted down so it reaches 0 there (Mitsuba 3 `src/rfilters/gaussian.cpp`).
    Gaussian {
        /// σ in pixels (Mitsuba's default 0.5), with 4σ in (0, [`MAX_FILTER_RADIUS`]].
        stddev: f32,
    },
    /// The Mitchell–Netravali cubic of radius 2 (`mitchell_netravali_1d`; Mitsuba's
    /// `mitchell`, B = C = ⅓ by default).
    Mitchell {
        /// B, finite.
        b: f32,
        /// C, finite.
        c: f32,
    },
    /// The Catmull–Rom spline: the Mitchell–Netravali cubic with B = 0, C = ½ (Mitsuba's
    /// `catmullrom`).
    CatmullRom,
    /// The Lanczos-windowed sinc (`lanczos_1d`; Mitsuba's `lanczos`) of support radius
    /// `lobes` pixels.
    Lanczos {
        /// Lobes, 1..=[`MAX_FILTER_RADIUS`] (Mitsuba's default 3).
        lobes: u32,
    },
}

impl PixelFilter {
    /// Mitsuba's `tent` with its default radius of 1 pixel.
    pub const TENT: PixelFilter = PixelFilter::Tent { radius: 1.0 };
    /// Mitsuba's `gaussian` with its default σ of 0.5 pixel.
    pub const GAUSSIAN: PixelFilter = PixelFilter::Gaussian { stddev: 0.5 };
    /// Mitsuba's `mitchell` with its default B = C = ⅓.
    pub const MITCHELL: PixelFilter = PixelFilter::Mitchell {
        b: 1.0 / 3.0,
        c: 1.0 / 3.0,
    };
    /// Mitsuba's `lanczos` with its default 3 lobes.
    pub const LANCZOS: PixelFilter = PixelFilter::Lanczos { lobes: 3 };

    /// The kind and the parameter's bits, what equality and hashing compare.
    fn key(self) -> (u8, u64) {
        match self {
            PixelFilter::Box => (0, 0),
            PixelFilter::Tent { radius } => (1, radius.to_bits().into()),
            PixelFilter::Gaussian { stddev } => (2, stddev.to_bits().into()),
            PixelFilter::Mitchell { b, c } => {
                (3, (u64::from(b.to_bits()) << 32) | u64::from(c.to_bits()))
            }
            PixelFilter::CatmullRom => (4, 0),
            PixelFilter::Lanczos { lobes } => (5, lobes.into()),
        }
    }

    /// The name used in scene files: `box`, `tent`, `gaussian`, `mitchell`, `catmullrom` or
    /// `lanczos`.
    pub fn name(self) -> &'static str {
        match self {
            PixelFilter::Box => "box",
            PixelFilter::Tent { .. } => "tent",
            PixelFilter::Gaussian { .. } => "gaussian",
            PixelFilter::Mitchell { .. } => "mitchell",
            PixelFilter::CatmullRom => "catmullrom",
            PixelFilter::Lanczos { .. } => "lanczos",
        }
    }

    /// The filter of a name given by [`PixelFilter::name`], with Mitsuba's default parameters.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "box" => Some(PixelFilter::Box),
            "tent" => Some(PixelFilter::TENT),
            "gaussian" => Some(PixelFilter::GAUSSIAN),
            "mitchell" => Some(PixelFilter::MITCHELL),
            "catmullrom" => Some(PixelFilter::CatmullRom),
            "lanczos" => Some(PixelFilter::LANCZOS),
            _ => None,
        }
    }

    /// The filter's support radius in pixels (half the side of its square support): ½ for the
    /// box, `radius` for the tent, 4σ for the Gaussian.
    pub fn radius(self) -> f32 {
        match self {
            PixelFilter::Box => 0.5,
            PixelFilter::Tent { radius } => radius,
            PixelFilter::Gaussian { stddev } => 4.0 * stddev,
            PixelFilter::Mitchell { .. } | PixelFilter::CatmullRom => 2.0,
            PixelFilter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// Whether the parameters are finite, the support positive and at most
    /// [`MAX_FILTER_RADIUS`].
    pub fn is_valid(self) -> bool {
        let r = self.radius();
        let finite = match self {
            PixelFilter::Mitchell { b, c } => b.is_finite() && c.is_finite(),
            _ => true,
        };
        finite && r.is_finite() && r > 0.0 && r <= MAX_FILTER_RADIUS
    }

    /// Whether the filter is negative somewhere (Mitchell with most B and C, Catmull–Rom,
    /// Lanczos): it cannot be a sampling density, so it is always splatted.
    pub fn has_negative_lobes(self) -> bool {
        matches!(
            self,
            PixelFilter::Mitchell { .. } | PixelFilter::CatmullRom | PixelFilter::Lanczos { .. }
        )
    }

    /// The 1D filter value f₁(t) at offset `t` (pixels) from a pixel centre; not normalised
    /// (a splatted pixel divides by its weight sum). 0 outside the support.
    #[inline(always)]
    pub fn eval_1d(self, t: f32) -> f32 {
        /// f₁ at one offset.
        struct At(f32);
        impl WithFilter1d for At {
            type Output = f32;
            #[inline(always)]
            fn run(self, f1: impl Fn(f32) -> f32 + Copy + Send + Sync) -> f32 {
                f1(self.0)
            }
        }
        self.with_1d(At(t))
    }

    /// Runs `user` with this filter's f₁ as a closure of its kind alone: the match on the kind
    /// is taken once here, so a loop inside `user` evaluates f₁ without it (and without the
    /// other kinds' constants). The one definition of f₁ ([`PixelFilter::eval_1d`] calls it).
    #[inline(always)]
    pub fn with_1d<U: WithFilter1d>(self, user: U) -> U::Output {
        match self {
            PixelFilter::Box => user.run(box_density_1d),
            PixelFilter::Tent { radius } => user.run(move |t| tent_density_1d(t / radius)),
            PixelFilter::Gaussian { stddev } => user.run(move |t| gaussian_1d(t, stddev)),
            PixelFilter::Mitchell { b, c } => {
                user.run(move |t| mitsuba_table_1d(t, 2.0, |x| mitchell_netravali_1d(x, b, c)))
            }
            PixelFilter::CatmullRom => {
                user.run(|t| mitsuba_table_1d(t, 2.0, |x| mitchell_netravali_1d(x, 0.0, 0.5)))
            }
            PixelFilter::Lanczos { lobes } => {
                let r = lobes as f32;
                user.run(move |t| mitsuba_table_1d(t, r, |x| lanczos_1d(x, r)))
            }
        }
    }

    /// The splatting weight f(offset) = f₁(dx)·f₁(dy) of a sample at `offset` from a pixel
    /// centre.
    #[inline]
    pub fn weight(self, offset: Vec2) -> f32 {
        self.eval_1d(offset.x) * self.eval_1d(offset.y)
    }

    /// ∫ f₁ over the real line (the normaliser of f₁ as a density): 1 for the box, `radius` for
    /// the tent, σ√(2π)·erf(2√2) − 8σ·e⁻⁸ for the Gaussian, and Simpson's rule for the tabled
    /// filters with negative lobes (never sampled; for tests).
    pub fn integral_1d(self) -> f64 {
        match self {
            PixelFilter::Box => 1.0,
            PixelFilter::Tent { radius } => f64::from(radius),
            PixelFilter::Gaussian { stddev } => {
                let s = f64::from(stddev);
                // erf(2√2), to f64 precision.
                let erf = 0.999_936_657_516_334_3;
                s * (2.0 * std::f64::consts::PI).sqrt() * erf - 8.0 * s * (-8.0f64).exp()
            }
            PixelFilter::Mitchell { .. }
            | PixelFilter::CatmullRom
            | PixelFilter::Lanczos { .. } => simpson_1d(self),
        }
    }

    /// The sampling density per unit film area (pixels²) of an offset from the pixel centre
    /// under filter importance sampling: f / ∫f, which integrates to 1.
    pub fn density(self, offset: Vec2) -> f32 {
        (f64::from(self.weight(offset)) / self.integral_1d().powi(2)) as f32
    }
}

impl PartialEq for PixelFilter {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl Eq for PixelFilter {}

impl std::hash::Hash for PixelFilter {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.key().hash(state);
    }
}

/// How the film reconstructs pixels from samples (see the module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Reconstruction {
    /// Samples uniform in their pixel, splatted with the filter weight into every pixel under
    /// the filter's support (Mitsuba 3's film).
    #[default]
    Splat,
    /// Samples drawn from the filter's density about their pixel's centre, weight 1 to that
    /// pixel alone. Supports the box and the tent.
    Importance,
}

impl Reconstruction {
    /// The name used in scene files and on the command line: `splat` or `importance`.
    pub fn name(self) -> &'static str {
        match self {
            Reconstruction::Splat => "splat",
            Reconstruction::Importance => "importance",
        }
    }
}

/// A computation over a filter's f₁, handed f₁ by [`PixelFilter::with_1d`] as a closure of
/// one filter kind (a generic closure, which Rust's closures cannot be).
pub trait WithFilter1d {
    /// What the computation returns.
    type Output;
    /// The computation, with `f1` = f₁ of the filter (offset in pixels → unnormalised weight).
    fn run(self, f1: impl Fn(f32) -> f32 + Copy + Send + Sync) -> Self::Output;
}

/// Where a camera sample is placed about its pixel: what the camera and the film's splatting
/// both compute from the sample's first two numbers, through [`sample_film_position`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// Uniform in the pixel: `pixel + u` (the box, and every splatted filter).
    Uniform,
    /// The tent of this radius about the pixel centre (filter importance sampling).
    Tent(f32),
}

/// The film position (in pixels) of a camera sample of pixel (`pixel_x`, `pixel_y`) driven by
/// the uniform `u` ∈ [0, 1)². For [`Placement::Uniform`] that is `pixel + u`, kept inside
/// [pixel, pixel + 1); for [`Placement::Tent`] the pixel centre plus each axis warped
/// independently by the tent's inverse CDF ([`sample_tent`]) scaled by the radius.
#[inline]
pub fn sample_film_position(placement: Placement, pixel_x: u32, pixel_y: u32, u: Vec2) -> Vec2 {
    let pixel = Vec2::new(pixel_x as f32, pixel_y as f32);
    match placement {
        // pixel + u can round up to pixel + 1 in f32 for u within 2^-24 of 1 (pixel ≥ 1): keep
        // the sample inside its half-open pixel [pixel, pixel + 1).
        Placement::Uniform => (pixel + u).min((pixel + Vec2::ONE).map(f32::next_down)),
        Placement::Tent(radius) => {
            pixel + Vec2::splat(0.5) + radius * Vec2::new(sample_tent(u.x), sample_tent(u.y))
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

/// Mitsuba 3's windowed Gaussian max(0, exp(α t²) − exp(α (4σ)²)), α = −1/(2σ²).
#[inline]
fn gaussian_1d(t: f32, stddev: f32) -> f32 {
    let alpha = -1.0 / (2.0 * stddev * stddev);
    let radius = 4.0 * stddev;
    let bias = (alpha * radius * radius).exp();
    ((alpha * t * t).exp() - bias).max(0.0)
}

/// Bins of `mitsuba_table_1d` over a filter's radius (Mitsuba 3's `MI_FILTER_RESOLUTION`).
pub const MITSUBA_FILTER_BINS: f32 = 31.0;

/// `f` as Mitsuba 3's film evaluates a filter (`ReconstructionFilter::eval_discretized`): a
/// table of [`MITSUBA_FILTER_BINS`] values over [0, `radius`), each `f` at its bin's start, so
/// f₁(t) = f(⌊|t|·n/r⌋·r/n) and 0 from `radius` on. Used for the filters with negative lobes,
/// whose Mitsuba images it reproduces (tests/tests/mitsuba_xml.rs: exact evaluation left
/// |z| = 77 at the silhouettes, where the table's larger near-centre weights matter).
#[inline]
fn mitsuba_table_1d(t: f32, radius: f32, f: impl Fn(f32) -> f32) -> f32 {
    let bin = (t.abs() * (MITSUBA_FILTER_BINS / radius)).floor();
    if bin < MITSUBA_FILTER_BINS {
        f(bin * (radius / MITSUBA_FILTER_BINS))
    } else {
        0.0
    }
}

/// ∫ f₁ over its support by Simpson's rule on 4096 intervals.
fn simpson_1d(filter: PixelFilter) -> f64 {
    let r = f64::from(filter.radius());
    let n = 4096;
    let h = 2.0 * r / n as f64;
    let f = |i: usize| f64::from(filter.eval_1d((-r + i as f64 * h) as f32));
    let inner: f64 = (1..n)
        .map(|i| f(i) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(0) + inner + f(n)) * h / 3.0
}

/// The Mitchell–Netravali cubic of radius 2 (Mitchell and Netravali 1988, "Reconstruction
/// Filters in Computer Graphics", eq. 8; as Mitsuba 3's `mitchell`): with x = |t|,
/// ((12 − 9B − 6C)x³ + (−18 + 12B + 6C)x² + (6 − 2B)) / 6 for x < 1,
/// ((−B − 6C)x³ + (6B + 30C)x² + (−12B − 48C)x + (8B + 24C)) / 6 for 1 ≤ x < 2, 0 beyond.
#[inline]
fn mitchell_netravali_1d(t: f32, b: f32, c: f32) -> f32 {
    let x = t.abs();
    let near =
        ((12.0 - 9.0 * b - 6.0 * c) * x + (-18.0 + 12.0 * b + 6.0 * c)) * x * x + (6.0 - 2.0 * b);
    let far = (((-b - 6.0 * c) * x + (6.0 * b + 30.0 * c)) * x + (-12.0 * b - 48.0 * c)) * x
        + (8.0 * b + 24.0 * c);
    let v = if x < 1.0 {
        near
    } else if x < 2.0 {
        far
    } else {
        0.0
    };
    v * (1.0 / 6.0)
}

/// The Lanczos-windowed sinc of `lobes` lobes (Duchon 1979; as Mitsuba 3's `lanczos`):
/// sinc(πt)·sinc(πt/lobes) = lobes·sin(πt)·sin(πt/lobes) / (π²t²) for |t| ≤ lobes, 1 at 0,
/// 0 beyond.
#[inline]
fn lanczos_1d(t: f32, lobes: f32) -> f32 {
    let x = t.abs();
    if x < 1e-5 {
        return 1.0;
    }
    if x > lobes {
        return 0.0;
    }
    let a = core::f32::consts::PI * x;
    let b = a / lobes;
    a.sin() * b.sin() / (a * b)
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
            |u| sample_film_position(Placement::Tent(1.0), 5, 9, u),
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
            |u| sample_film_position(Placement::Tent(1.0), 5, 9, u),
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
        let (xs, _, _) = binned_offsets(
            |u| sample_film_position(Placement::Uniform, 5, 9, u),
            bins,
            n,
        );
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
            sample_film_position(Placement::Uniform, 3, 4, Vec2::ZERO),
            Vec2::new(3.0, 4.0)
        );
        let p = sample_film_position(Placement::Uniform, 3, 4, Vec2::new(0.25, 0.75));
        assert_eq!(p, Vec2::new(3.25, 4.75));
        // The largest u below 1 would round 5 + u up to 6 in f32: it must stay in pixel 5.
        let last = 1.0 - f32::EPSILON / 2.0;
        let p = sample_film_position(Placement::Uniform, 5, 5, Vec2::splat(last));
        assert!(p.x < 6.0 && p.y < 6.0 && p.x > 5.99, "{p}");
        let (bins, n) = (20, 100_000);
        let (xs, _, _) = binned_offsets(
            |u| sample_film_position(Placement::Uniform, 5, 9, u),
            bins,
            n,
        );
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
            sample_film_position(Placement::Tent(1.0), 2, 7, Vec2::splat(0.5)),
            Vec2::new(2.5, 7.5)
        );
    }

    #[test]
    fn densities_integrate_to_one_and_names_round_trip() {
        let filters = [
            PixelFilter::Box,
            PixelFilter::TENT,
            PixelFilter::Tent { radius: 1.5 },
            PixelFilter::GAUSSIAN,
            PixelFilter::Gaussian { stddev: 0.3 },
        ];
        for filter in filters {
            let r = filter.radius();
            let steps = 600;
            let h = 2.0 * r / steps as f32;
            let mut total = 0.0f64;
            for i in 0..steps {
                for j in 0..steps {
                    let p = Vec2::new(-r + (i as f32 + 0.5) * h, -r + (j as f32 + 0.5) * h);
                    total += f64::from(filter.density(p) * h * h);
                }
            }
            assert!((total - 1.0).abs() < 1e-3, "{filter:?}: {total}");
            assert_eq!(
                PixelFilter::from_name(filter.name()).map(|f| f.name()),
                Some(filter.name())
            );
            assert!(filter.is_valid());
        }
        assert_eq!(PixelFilter::from_name("sinc"), None);
        assert_eq!(PixelFilter::default(), PixelFilter::Box);
        assert_ne!(PixelFilter::TENT, PixelFilter::Tent { radius: 1.5 });
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, 16.5] {
            assert!(!PixelFilter::Tent { radius: bad }.is_valid(), "{bad}");
            assert!(
                !PixelFilter::Gaussian { stddev: bad / 4.0 }.is_valid(),
                "{bad}"
            );
        }
    }

    /// ∫ f₁ by the midpoint rule over [−2r, 2r] in f64 steps of f32 evaluations.
    fn numeric_integral(filter: PixelFilter) -> f64 {
        let r = f64::from(filter.radius());
        let steps = 200_000;
        let h = 4.0 * r / steps as f64;
        (0..steps)
            .map(|i| f64::from(filter.eval_1d((-2.0 * r + (i as f64 + 0.5) * h) as f32)) * h)
            .sum()
    }

    #[test]
    fn filter_weights_integrate_to_their_normalisers_with_the_stated_support() {
        for filter in [
            PixelFilter::Box,
            PixelFilter::TENT,
            PixelFilter::Tent { radius: 2.5 },
            PixelFilter::GAUSSIAN,
            PixelFilter::Gaussian { stddev: 1.25 },
        ] {
            let numeric = numeric_integral(filter);
            let exact = filter.integral_1d();
            assert!(
                (numeric - exact).abs() < 2e-5 * exact,
                "{filter:?}: {numeric} vs {exact}"
            );
            // Support: zero at and beyond the radius, positive just inside.
            let r = filter.radius();
            for t in [r, r * 1.001, r + 3.0] {
                assert_eq!(filter.eval_1d(t), 0.0, "{filter:?} at {t}");
                assert_eq!(filter.eval_1d(-t - 1e-6), 0.0, "{filter:?} at -{t}");
            }
            assert!(filter.eval_1d(r * 0.95) > 0.0 && filter.eval_1d(-r * 0.95) > 0.0);
            assert_eq!(filter.weight(Vec2::new(0.1, r + 0.1)), 0.0);
        }
        // Mitsuba's gaussian (σ = 0.5): exp(−2t²) − exp(−8), e.g. at t = 0.5.
        let g = PixelFilter::GAUSSIAN.eval_1d(0.5);
        let expected = (-0.5f64).exp() - (-8.0f64).exp();
        assert!((f64::from(g) - expected).abs() < 1e-6, "{g}");
        assert_eq!(PixelFilter::GAUSSIAN.radius(), 2.0);
        // Tent of radius 2: 1 − |t|/2.
        assert_eq!(PixelFilter::Tent { radius: 2.0 }.eval_1d(0.5), 0.75);
        // Negative control: the unshifted Gaussian's integral is not the shifted one's.
        let unshifted = 0.5 * (2.0 * std::f64::consts::PI).sqrt();
        let shifted = PixelFilter::GAUSSIAN.integral_1d();
        assert!(
            (numeric_integral(PixelFilter::GAUSSIAN) - unshifted).abs() > 10.0 * 2e-5 * shifted
        );
    }

    #[test]
    fn tent_importance_sampling_scales_with_the_radius() {
        let (bins, n) = (40, 200_000);
        let (xs, _, _) = binned_offsets(
            |u| {
                let p = sample_film_position(Placement::Tent(2.0), 5, 9, u);
                Vec2::new(5.5, 9.5) + (p - Vec2::new(5.5, 9.5)) / 2.0
            },
            bins,
            n,
        );
        let outcome = chi_square_counts(&xs, &tent_expected(bins, n));
        assert!(outcome.passes(0.01, 3), "{outcome:?}");
    }

    /// Mitsuba 3.9.1's `eval_discretized` of its `mitchell`, `catmullrom` and `lanczos` at
    /// 0, 0.25, 0.5, 1 and 1.5 pixels (read from the Python bindings), which its film splats with.
    #[test]
    fn negative_lobed_filters_are_mitsubas_tables() {
        let mitsuba = [
            (
                PixelFilter::MITCHELL,
                [0.888_889, 0.822_426, 0.588_440, 0.073_206, -0.035_328],
            ),
            (
                PixelFilter::CatmullRom,
                [1.0, 0.917_223, 0.628_277, 0.018_160, -0.064_449],
            ),
            (
                PixelFilter::LANCZOS,
                [1.0, 0.933_089, 0.629_241, 0.027_866, -0.142_405],
            ),
        ];
        for (filter, values) in mitsuba {
            for (t, want) in [0.0, 0.25, 0.5, 1.0, 1.5].into_iter().zip(values) {
                for t in [t, -t] {
                    let got = filter.eval_1d(t);
                    assert!(
                        (got - want).abs() < 2e-6,
                        "{filter:?} at {t}: {got} vs {want}"
                    );
                }
            }
            assert_eq!(filter.eval_1d(filter.radius()), 0.0);
            assert!(filter.has_negative_lobes() && filter.is_valid());
            assert_eq!(PixelFilter::from_name(filter.name()), Some(filter));
        }
        assert!(
            !PixelFilter::Mitchell {
                b: f32::NAN,
                c: 0.0
            }
            .is_valid()
        );
        assert!(!PixelFilter::Lanczos { lobes: 0 }.is_valid());
        assert!(!PixelFilter::Lanczos { lobes: 17 }.is_valid());
        assert!(!PixelFilter::TENT.has_negative_lobes());
    }
}
