//! The film: per-pixel weighted sample statistics of radiance estimates.
//!
//! Units and conventions (the invariants of every [`Film`]):
//! - every sample is a radiance estimate L in linear RGB (the renderer's working space), one
//!   path's contribution, added to a pixel with a filter weight w ≥ 0 (see
//!   [`crate::pixel_filter`]: w = 1 to the sample's own pixel for the box filter and for filter
//!   importance sampling; the filter's value at the offset from the pixel centre when splatting);
//! - pixel (0, 0) is the top-left pixel; pixels are stored row-major, `index = y · width + x`;
//! - per pixel the film keeps, in f64, over the accepted contributions: Σw, Σw², and per
//!   channel Σw·L, Σ(w·L)² and Σw²·L; and n, the accepted samples *taken in* the pixel (its
//!   spp, whatever pixels they were splatted into). The pixel estimate is the ratio
//!   R = Σw·L / Σw; its uncertainty is the delta-method variance of that ratio (see
//!   [`Film::variance_of_mean`]). With every w = 1 these are the plain mean Σx / n and the
//!   unbiased sample variance over n;
//! - a sample with any NaN or infinite channel is *rejected*: it is counted once in
//!   [`Film::total_rejected`] and never added to any sum or to n. A correct integrator rejects
//!   none; the count is reported, never hidden;
//! - sample counts are `u32` per pixel: at most 2³² − 1 samples per pixel (beyond any render).
//!
//! # Order and determinism
//! f64 addition is not associative, so the bits depend on the order of additions. Every pixel
//! adds its contributions in one fixed order: by sample index, then by the source pixel the
//! sample was taken in, row-major ([`crate::splat`]). That order depends neither on the thread
//! count nor on how the samples are split into passes, so a render in passes, or resumed from
//! its exact moments, equals a straight render bit for bit. Merging films ([`Film::merge`]) adds
//! the sums in the order the films are given.

use crate::output::RgbImage;
use glam::{DVec3, Vec3};

/// Why a film operation was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FilmError {
    /// Two films of different resolutions were merged.
    #[error("film sizes differ: {left_width}×{left_height} and {right_width}×{right_height}")]
    SizeMismatch {
        /// Width of the receiving film.
        left_width: u32,
        /// Height of the receiving film.
        left_height: u32,
        /// Width of the other film.
        right_width: u32,
        /// Height of the other film.
        right_height: u32,
    },
    /// A tile rectangle does not lie inside the film.
    #[error(
        "tile at ({x}, {y}) of size {width}×{height} lies outside the {film_width}×{film_height} film"
    )]
    TileOutOfBounds {
        /// Left column of the tile.
        x: u32,
        /// Top row of the tile.
        y: u32,
        /// Tile width in pixels.
        width: u32,
        /// Tile height in pixels.
        height: u32,
        /// Film width in pixels.
        film_width: u32,
        /// Film height in pixels.
        film_height: u32,
    },
    /// Per-pixel columns given to [`Film::from_pixel_statistics`] have the wrong length.
    #[error("pixel statistics of length {got} given for a film of {expected} pixels")]
    ColumnLength {
        /// width · height.
        expected: usize,
        /// The length received.
        got: usize,
    },
}

/// A rectangle of pixels: columns `x .. x + width`, rows `y .. y + height`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TileBounds {
    /// Left column (inclusive).
    pub x: u32,
    /// Top row (inclusive).
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl TileBounds {
    /// Number of pixels in the rectangle.
    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Whether pixel (x, y) lies inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x
            && y >= self.y
            && u64::from(x) < u64::from(self.x) + u64::from(self.width)
            && u64::from(y) < u64::from(self.y) + u64::from(self.height)
    }
}

/// The fixed split of a `width × height` film into tiles of at most `tile_size × tile_size`
/// pixels, in row-major tile order (left to right, then top to bottom). Edge tiles are cut to
/// the film. The split depends only on its arguments, never on the thread count, which is what
/// makes renders reproducible. `tile_size` 0 is treated as 1.
pub fn tile_grid(width: u32, height: u32, tile_size: u32) -> Vec<TileBounds> {
    let size = tile_size.max(1);
    let mut tiles = Vec::new();
    for y in (0..height).step_by(size as usize) {
        for x in (0..width).step_by(size as usize) {
            tiles.push(TileBounds {
                x,
                y,
                width: size.min(width - x),
                height: size.min(height - y),
            });
        }
    }
    tiles
}

/// The exact per-pixel moments of a film, row-major columns (see the module docs): what an EXR
/// stores for a lossless resume or merge.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FilmMoments {
    /// Σw.
    pub weight: Vec<f64>,
    /// Σw².
    pub weight_sq: Vec<f64>,
    /// Σw·L per channel.
    pub sum: Vec<DVec3>,
    /// Σ(w·L)² per channel.
    pub sum_of_squares: Vec<DVec3>,
    /// Σw²·L per channel.
    pub weight_sq_sum: Vec<DVec3>,
    /// n: accepted samples taken in the pixel.
    pub sample_count: Vec<u32>,
}

impl FilmMoments {
    /// Zero moments for `pixels` pixels.
    fn zeros(pixels: usize) -> Self {
        Self {
            weight: vec![0.0; pixels],
            weight_sq: vec![0.0; pixels],
            sum: vec![DVec3::ZERO; pixels],
            sum_of_squares: vec![DVec3::ZERO; pixels],
            weight_sq_sum: vec![DVec3::ZERO; pixels],
            sample_count: vec![0; pixels],
        }
    }

    /// The moments of unit-weight samples given Σx, Σx² and n (w = 1: Σw = Σw² = n and
    /// Σw²L = Σx), as a film of the box filter or filter importance sampling holds them.
    pub fn unit_weight(
        sum: Vec<DVec3>,
        sum_of_squares: Vec<DVec3>,
        sample_count: Vec<u32>,
    ) -> Self {
        let weight: Vec<f64> = sample_count.iter().map(|&n| f64::from(n)).collect();
        Self {
            weight_sq: weight.clone(),
            weight,
            weight_sq_sum: sum.clone(),
            sum,
            sum_of_squares,
            sample_count,
        }
    }

    fn lengths(&self) -> [usize; 6] {
        [
            self.weight.len(),
            self.weight_sq.len(),
            self.sum.len(),
            self.sum_of_squares.len(),
            self.weight_sq_sum.len(),
            self.sample_count.len(),
        ]
    }

    /// Adds contribution w·`value` to pixel `i`.
    #[inline(always)]
    pub(crate) fn add(&mut self, i: usize, w: f64, value: DVec3) {
        accumulate(
            [&mut self.weight[i], &mut self.weight_sq[i]],
            [
                &mut self.sum[i],
                &mut self.sum_of_squares[i],
                &mut self.weight_sq_sum[i],
            ],
            w,
            value,
        );
    }

    /// The moments of pixel `i`.
    #[inline]
    fn pixel(&self, i: usize) -> PixelMoments {
        PixelMoments {
            weight: self.weight[i],
            weight_sq: self.weight_sq[i],
            sum: self.sum[i],
            sum_of_squares: self.sum_of_squares[i],
            weight_sq_sum: self.weight_sq_sum[i],
        }
    }
}

/// Adds contribution w·`value` to one pixel's moments: Σw, Σw² and Σw·L, Σ(w·L)², Σw²·L.
#[inline(always)]
fn accumulate(
    [weight, weight_sq]: [&mut f64; 2],
    [sum, squares, weight_sq_sum]: [&mut DVec3; 3],
    w: f64,
    value: DVec3,
) {
    let wl = w * value;
    *weight += w;
    *weight_sq += w * w;
    *sum += wl;
    *squares += wl * wl;
    *weight_sq_sum += w * wl;
}

/// One pixel's weighted moments (see [`FilmMoments`]).
#[derive(Debug, Clone, Copy)]
struct PixelMoments {
    weight: f64,
    weight_sq: f64,
    sum: DVec3,
    sum_of_squares: DVec3,
    weight_sq_sum: DVec3,
}

impl PixelMoments {
    /// R = Σw·L / Σw, or 0 for Σw = 0.
    #[inline]
    fn mean(&self) -> DVec3 {
        if self.weight == 0.0 {
            DVec3::ZERO
        } else {
            self.sum / self.weight
        }
    }

    /// The delta-method variance of the ratio R = Σw·L / Σw (Cochran 1977, *Sampling
    /// Techniques* §6.3, with Kish's effective sample size n_eff = (Σw)²/Σw² for n):
    /// V = n_eff/(n_eff − 1) · Σw²(L − R)² / (Σw)² = (Σw²L² − 2R·Σw²L + R²·Σw²) / ((Σw)² − Σw²).
    /// With every w = 1 it is (Σx² − (Σx)²/n) / (n(n − 1)), the unbiased sample variance over n.
    /// `None` where (Σw)² ≤ Σw² (one contribution or none: undefined). Rounding below 0 is
    /// clamped to 0; the one-pass form loses about log10(mean² / s²) digits to cancellation
    /// (Chan, Golub & LeVeque 1983), harmless for radiance.
    #[inline]
    fn variance_of_mean(&self) -> Option<DVec3> {
        let denominator = self.weight * self.weight - self.weight_sq;
        if !(denominator > 0.0) {
            return None;
        }
        let r = self.mean();
        let spread = self.sum_of_squares - 2.0 * r * self.weight_sq_sum + r * r * self.weight_sq;
        Some(spread.max(DVec3::ZERO) / denominator)
    }
}

/// Per-pixel sample statistics of a `width × height` image (see the module docs for units and
/// invariants).
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    moments: FilmMoments,
    /// Samples rejected for a NaN or infinite channel, over the whole film.
    rejected: u64,
}

impl Film {
    /// An empty film: every sum and count zero.
    pub fn new(width: u32, height: u32) -> Self {
        let pixels = width as usize * height as usize;
        Self {
            width,
            height,
            moments: FilmMoments::zeros(pixels),
            rejected: 0,
        }
    }

    /// A film rebuilt from stored per-pixel statistics (a Radiant EXR without exact moments):
    /// the mean, the variance of the mean and the sample count of each pixel, and the film's
    /// rejected total. Each pixel is taken as n unit-weight samples with that mean and variance:
    /// Σx = n·mean and Σx² = s²·(n − 1) + (Σx)²/n with s² = n · variance_of_mean (the inverse of
    /// [`Film::variance_of_mean`] for w = 1); for n ≤ 1 the variance is ignored. A merge of such
    /// films weights pixels by n rather than by Σw. Non-finite variances are taken as 0.
    pub fn from_pixel_statistics(
        width: u32,
        height: u32,
        mean: &[Vec3],
        variance_of_mean: &[Vec3],
        sample_count: &[u32],
        rejected: u64,
    ) -> Result<Self, FilmError> {
        let expected = width as usize * height as usize;
        for got in [mean.len(), variance_of_mean.len(), sample_count.len()] {
            if got != expected {
                return Err(FilmError::ColumnLength { expected, got });
            }
        }
        let mut sums = Vec::with_capacity(expected);
        let mut squares = Vec::with_capacity(expected);
        for ((&m, &v), &n) in mean.iter().zip(variance_of_mean).zip(sample_count) {
            let count = f64::from(n);
            let sum = m.as_dvec3() * count;
            let square_of_sum_over_n = if n == 0 {
                DVec3::ZERO
            } else {
                sum * sum / count
            };
            let spread = if n >= 2 {
                let variance = v.as_dvec3();
                let finite = DVec3::select(variance.is_finite_mask(), variance, DVec3::ZERO);
                finite.max(DVec3::ZERO) * count * (count - 1.0)
            } else {
                DVec3::ZERO
            };
            sums.push(sum);
            squares.push(spread + square_of_sum_over_n);
        }
        Self::from_moments(
            width,
            height,
            FilmMoments::unit_weight(sums, squares, sample_count.to_vec()),
            rejected,
        )
    }

    /// A film from its exact per-pixel moments (as [`Film::moments`] gives them) and its
    /// rejected total: the lossless inverse, for a resume that continues bit for bit.
    pub fn from_moments(
        width: u32,
        height: u32,
        moments: FilmMoments,
        rejected: u64,
    ) -> Result<Self, FilmError> {
        let expected = width as usize * height as usize;
        for got in moments.lengths() {
            if got != expected {
                return Err(FilmError::ColumnLength { expected, got });
            }
        }
        Ok(Self {
            width,
            height,
            moments,
            rejected,
        })
    }

    /// The exact per-pixel moments.
    pub fn moments(&self) -> &FilmMoments {
        &self.moments
    }

    /// Σw·L per pixel (row-major, accepted samples only; Σx for unit weights).
    pub fn sums(&self) -> &[DVec3] {
        &self.moments.sum
    }

    /// Σ(w·L)² per pixel (row-major, accepted samples only).
    pub fn sums_of_squares(&self) -> &[DVec3] {
        &self.moments.sum_of_squares
    }

    /// Σw per pixel (row-major): n for unit weights.
    pub fn weight_sums(&self) -> &[f64] {
        &self.moments.weight
    }

    /// Adds `count` to the rejected total.
    pub fn add_rejected(&mut self, count: u64) {
        self.rejected += count;
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of pixels, width · height.
    pub fn pixel_count(&self) -> usize {
        self.moments.sample_count.len()
    }

    /// The row-major index of pixel (x, y). Panics if it lies outside the film.
    #[inline]
    fn index(&self, x: u32, y: u32) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the {}×{} film",
            self.width,
            self.height
        );
        y as usize * self.width as usize + x as usize
    }

    /// Adds one radiance sample (linear RGB) taken in pixel (x, y) to that pixel alone with
    /// weight 1 (the box filter). A sample with a NaN or infinite channel is rejected: counted,
    /// not added. Returns whether the sample was accepted. Panics if (x, y) lies outside the
    /// film (an integrator bug, not a data error).
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) -> bool {
        let i = self.index(x, y);
        if !radiance.is_finite() {
            self.rejected += 1;
            return false;
        }
        self.moments.add(i, 1.0, radiance.as_dvec3());
        self.moments.sample_count[i] += 1;
        true
    }

    /// The film's rows split into bands of `rows` rows (the last may be shorter), top to
    /// bottom, each mutably borrowable on its own thread ([`crate::splat`]).
    pub(crate) fn bands_mut(&mut self, rows: u32) -> Vec<FilmBand<'_>> {
        let width = self.width as usize;
        let chunk = (rows.max(1) as usize * width).max(1);
        let m = &mut self.moments;
        m.weight
            .chunks_mut(chunk)
            .zip(m.weight_sq.chunks_mut(chunk))
            .zip(m.sum.chunks_mut(chunk))
            .zip(m.sum_of_squares.chunks_mut(chunk))
            .zip(m.weight_sq_sum.chunks_mut(chunk))
            .zip(m.sample_count.chunks_mut(chunk))
            .enumerate()
            .map(|(k, (((((w, w2), s), s2), t), n))| FilmBand {
                y0: (k * rows.max(1) as usize) as u32,
                width: self.width,
                weight: w,
                weight_sq: w2,
                sum: s,
                sum_of_squares: s2,
                weight_sq_sum: t,
                sample_count: n,
                rejected: 0,
            })
            .collect()
    }

    /// Adds every statistic of `other` (same size) pixel by pixel: all moments, counts and the
    /// rejected total. See the module docs on merge order.
    pub fn merge(&mut self, other: &Film) -> Result<(), FilmError> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(FilmError::SizeMismatch {
                left_width: self.width,
                left_height: self.height,
                right_width: other.width,
                right_height: other.height,
            });
        }
        let (a, b) = (&mut self.moments, &other.moments);
        for (x, y) in a.weight.iter_mut().zip(&b.weight) {
            *x += *y;
        }
        for (x, y) in a.weight_sq.iter_mut().zip(&b.weight_sq) {
            *x += *y;
        }
        for (x, y) in a.sum.iter_mut().zip(&b.sum) {
            *x += *y;
        }
        for (x, y) in a.sum_of_squares.iter_mut().zip(&b.sum_of_squares) {
            *x += *y;
        }
        for (x, y) in a.weight_sq_sum.iter_mut().zip(&b.weight_sq_sum) {
            *x += *y;
        }
        for (x, y) in a.sample_count.iter_mut().zip(&b.sample_count) {
            *x += *y;
        }
        self.rejected += other.rejected;
        Ok(())
    }

    /// Accepted samples taken in pixel (x, y).
    pub fn sample_count(&self, x: u32, y: u32) -> u32 {
        self.moments.sample_count[self.index(x, y)]
    }

    /// The per-pixel accepted sample counts, row-major.
    pub fn sample_counts(&self) -> &[u32] {
        &self.moments.sample_count
    }

    /// Accepted samples over the whole film.
    pub fn total_samples(&self) -> u64 {
        self.moments
            .sample_count
            .iter()
            .map(|&n| u64::from(n))
            .sum()
    }

    /// The fewest accepted samples of any pixel (the spp every pixel has reached; 0 for an
    /// empty film).
    pub fn min_samples_per_pixel(&self) -> u32 {
        self.moments.sample_count.iter().copied().min().unwrap_or(0)
    }

    /// Accepted samples per pixel averaged over the film (0 for a film without pixels).
    pub fn mean_samples_per_pixel(&self) -> f64 {
        if self.pixel_count() == 0 {
            0.0
        } else {
            self.total_samples() as f64 / self.pixel_count() as f64
        }
    }

    /// Samples rejected for a NaN or infinite channel, over the whole film.
    pub fn total_rejected(&self) -> u64 {
        self.rejected
    }

    /// The pixel estimate R = Σw·L / Σw (radiance, linear RGB; Σx / n for unit weights); 0 for
    /// a pixel without contributions.
    pub fn mean(&self, x: u32, y: u32) -> DVec3 {
        self.moments.pixel(self.index(x, y)).mean()
    }

    /// The variance of the pixel estimate: the delta-method variance of the ratio
    /// Σw·L / Σw, V = (Σw²L² − 2R·Σw²L + R²·Σw²) / ((Σw)² − Σw²) (Cochran 1977 §6.3 with
    /// Kish's n_eff = (Σw)²/Σw² for n), which for unit weights is the
    /// unbiased sample variance s² = (Σx² − (Σx)²/n) / (n − 1) divided by n, per channel;
    /// `None` where it is undefined (fewer than 2 samples for unit weights).
    pub fn variance_of_mean(&self, x: u32, y: u32) -> Option<DVec3> {
        self.moments.pixel(self.index(x, y)).variance_of_mean()
    }

    /// The image of pixel means in f32 (see [`Film::mean`]).
    pub fn mean_image(&self) -> RgbImage {
        let pixels = (0..self.pixel_count())
            .map(|i| self.moments.pixel(i).mean().as_vec3())
            .collect();
        RgbImage {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    /// The per-pixel variance of the mean in f32, row-major; `f32::INFINITY` in every channel of
    /// pixels where it is undefined (their estimate is of unknown, unbounded uncertainty).
    pub fn variance_of_mean_image(&self) -> Vec<Vec3> {
        (0..self.pixel_count())
            .map(|i| {
                self.moments
                    .pixel(i)
                    .variance_of_mean()
                    .map_or(Vec3::INFINITY, |v| v.as_vec3())
            })
            .collect()
    }

    /// The image mean per channel: the average over pixels of the pixel means (pixels without
    /// samples count as 0); zero for a film without pixels.
    pub fn image_mean(&self) -> DVec3 {
        if self.pixel_count() == 0 {
            return DVec3::ZERO;
        }
        let total: DVec3 = (0..self.pixel_count())
            .map(|i| self.moments.pixel(i).mean())
            .sum();
        total / self.pixel_count() as f64
    }

    /// The standard error of [`Film::image_mean`] per channel:
    /// sqrt(Σ_j variance_of_mean_j · n_eff_j / n_j) / pixel count, with n_eff_j = (Σw)²/Σw²
    /// and n_j the samples taken in pixel j. For unit weights n_eff = n and this treats pixels
    /// as independent. A splatted sample adds to several pixels, so their errors are positively
    /// correlated; to first order the image mean is then the plain mean of all P·n samples,
    /// whose variance is (1/P²) Σ_j σ_j²/n_j with σ_j² ≈ variance_of_mean_j · n_eff_j: the
    /// factor n_eff/n ((∫f₁)⁴/(∫f₁²)² in the interior: 2.25 for the unit tent, 3.1 for
    /// Mitsuba's Gaussian) puts that correlation back. `None` if any pixel's variance is
    /// undefined or it has no samples.
    pub fn image_mean_standard_error(&self) -> Option<DVec3> {
        let mut total = DVec3::ZERO;
        for i in 0..self.pixel_count() {
            let p = self.moments.pixel(i);
            let n = self.moments.sample_count[i];
            if n == 0 {
                return None;
            }
            let n_eff = p.weight * p.weight / p.weight_sq;
            total += p.variance_of_mean()? * (n_eff / f64::from(n));
        }
        if self.pixel_count() == 0 {
            return None;
        }
        Some(DVec3::new(total.x.sqrt(), total.y.sqrt(), total.z.sqrt()) / self.pixel_count() as f64)
    }
}

/// A band of consecutive rows of a [`Film`], borrowed mutably (see [`Film::bands_mut`]): the
/// splatter adds contributions to it from one thread.
pub(crate) struct FilmBand<'a> {
    /// First row of the band.
    pub y0: u32,
    width: u32,
    weight: &'a mut [f64],
    weight_sq: &'a mut [f64],
    sum: &'a mut [DVec3],
    sum_of_squares: &'a mut [DVec3],
    weight_sq_sum: &'a mut [DVec3],
    sample_count: &'a mut [u32],
    /// Rejected samples counted in this band.
    pub rejected: u64,
}

impl FilmBand<'_> {
    /// Width of the film in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Rows in the band.
    pub fn rows(&self) -> u32 {
        (self.sample_count.len() / self.width.max(1) as usize) as u32
    }

    /// Adds contribution w·`value` to pixel (x, y) (film coordinates, y inside the band): the
    /// same additions as [`FilmMoments`]'s.
    #[inline(always)]
    pub fn add(&mut self, x: u32, y: u32, w: f64, value: DVec3) {
        let i = (y - self.y0) as usize * self.width as usize + x as usize;
        accumulate(
            [&mut self.weight[i], &mut self.weight_sq[i]],
            [
                &mut self.sum[i],
                &mut self.sum_of_squares[i],
                &mut self.weight_sq_sum[i],
            ],
            w,
            value,
        );
    }

    /// Counts an accepted sample taken in pixel (x, y).
    #[inline(always)]
    pub fn count(&mut self, x: u32, y: u32) {
        self.sample_count[(y - self.y0) as usize * self.width as usize + x as usize] += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic stream of samples: (x, y, rgb), some with large spread.
    fn samples(width: u32, height: u32, count: usize) -> Vec<(u32, u32, Vec3)> {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..count)
            .map(|_| {
                let x = (next() * width as f32) as u32 % width;
                let y = (next() * height as f32) as u32 % height;
                let rgb = Vec3::new(next() * 10.0, next(), next() * next() * 100.0);
                (x, y, rgb)
            })
            .collect()
    }

    #[test]
    fn rejects_non_finite_samples_and_counts_them() {
        let mut film = Film::new(2, 1);
        assert!(film.add_sample(0, 0, Vec3::new(1.0, 2.0, 3.0)));
        assert!(!film.add_sample(0, 0, Vec3::new(f32::NAN, 0.0, 0.0)));
        assert!(!film.add_sample(0, 0, Vec3::new(0.0, f32::INFINITY, 0.0)));
        assert!(!film.add_sample(1, 0, Vec3::new(0.0, 0.0, f32::NEG_INFINITY)));
        assert!(film.add_sample(0, 0, Vec3::new(3.0, 2.0, 1.0)));
        assert_eq!(film.total_rejected(), 3);
        assert_eq!(film.sample_count(0, 0), 2);
        assert_eq!(film.sample_count(1, 0), 0);
        assert_eq!(film.mean(0, 0), DVec3::splat(2.0));
        assert_eq!(film.mean(1, 0), DVec3::ZERO);
        assert!(film.mean_image().pixels.iter().all(|p| p.is_finite()));
    }

    #[test]
    fn mean_and_variance_match_a_direct_two_pass_computation() {
        let values = [0.5f32, 2.0, 7.25, 0.0, 3.5, 1.0, 10.0];
        let mut film = Film::new(1, 1);
        for &v in &values {
            film.add_sample(0, 0, Vec3::new(v, 2.0 * v, 1.0 + v * v));
        }
        for (channel, f) in [
            (0usize, (|v: f64| v) as fn(f64) -> f64),
            (1, |v| 2.0 * v),
            (2, |v| 1.0 + v * v),
        ] {
            let xs: Vec<f64> = values.iter().map(|&v| f(f64::from(v))).collect();
            let n = xs.len() as f64;
            let mean = xs.iter().sum::<f64>() / n;
            let variance = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            let film_mean = film.mean(0, 0).to_array()[channel];
            let film_var = film.variance_of_mean(0, 0).unwrap().to_array()[channel];
            assert!((film_mean - mean).abs() <= 1e-12 * mean.abs().max(1.0));
            assert!(
                (film_var - variance / n).abs() <= 1e-10 * (variance / n),
                "channel {channel}: {film_var} vs {}",
                variance / n
            );
        }
        let mut single = Film::new(1, 1);
        single.add_sample(0, 0, Vec3::ONE);
        assert_eq!(single.variance_of_mean(0, 0), None);
        assert_eq!(single.variance_of_mean_image()[0], Vec3::INFINITY);
    }

    #[test]
    fn constant_samples_have_zero_variance_not_negative() {
        let mut film = Film::new(1, 1);
        for _ in 0..1000 {
            film.add_sample(0, 0, Vec3::splat(0.1));
        }
        let v = film.variance_of_mean(0, 0).unwrap();
        assert!(v.min_element() >= 0.0 && v.max_element() < 1e-15, "{v}");
    }

    #[test]
    fn merge_of_two_passes_adds_the_statistics() {
        let (width, height) = (5, 4);
        let stream = samples(width, height, 3000);
        let (first, second) = stream.split_at(1000);
        let mut all = Film::new(width, height);
        let mut a = Film::new(width, height);
        let mut b = Film::new(width, height);
        for &(x, y, rgb) in first {
            a.add_sample(x, y, rgb);
        }
        for &(x, y, rgb) in second {
            b.add_sample(x, y, rgb);
        }
        for &(x, y, rgb) in &stream {
            all.add_sample(x, y, rgb);
        }
        a.merge(&b).unwrap();
        assert_eq!(a.sample_counts(), all.sample_counts());
        assert_eq!(a.total_samples(), 3000);
        for y in 0..height {
            for x in 0..width {
                let (m, n) = (a.mean(x, y), all.mean(x, y));
                assert!((m - n).abs().max_element() <= 1e-12 * n.abs().max_element().max(1.0));
                let (v, w) = (
                    a.variance_of_mean(x, y).unwrap(),
                    all.variance_of_mean(x, y).unwrap(),
                );
                assert!((v - w).abs().max_element() <= 1e-9 * w.max_element().max(1e-12));
            }
        }
        assert!(matches!(
            a.merge(&Film::new(4, 5)),
            Err(FilmError::SizeMismatch { .. })
        ));
    }

    #[test]
    fn summaries_and_sample_counts() {
        let mut film = Film::new(2, 2);
        for (x, y, v) in [
            (0, 0, 1.0),
            (1, 0, 2.0),
            (0, 1, 3.0),
            (1, 1, 6.0),
            (1, 1, 2.0),
        ] {
            film.add_sample(x, y, Vec3::new(v, 0.0, -v));
        }
        assert_eq!(film.image_mean(), DVec3::new(2.5, 0.0, -2.5));
        assert_eq!(film.min_samples_per_pixel(), 1);
        assert_eq!(film.total_samples(), 5);
        assert_eq!(film.mean_samples_per_pixel(), 1.25);
        assert_eq!(film.image_mean_standard_error(), None);
        assert_eq!(Film::new(0, 0).image_mean(), DVec3::ZERO);
        assert_eq!(Film::new(0, 0).min_samples_per_pixel(), 0);
    }

    #[test]
    fn statistics_rebuild_the_moments() {
        let (width, height) = (6, 5);
        let mut film = Film::new(width, height);
        for &(x, y, rgb) in &samples(width, height, 400) {
            film.add_sample(x, y, rgb);
        }
        film.add_sample(0, 0, Vec3::NAN);
        let mean: Vec<Vec3> = film.mean_image().pixels;
        let variance = film.variance_of_mean_image();
        let rebuilt = Film::from_pixel_statistics(
            width,
            height,
            &mean,
            &variance,
            film.sample_counts(),
            film.total_rejected(),
        )
        .unwrap();
        assert_eq!(rebuilt.sample_counts(), film.sample_counts());
        assert_eq!(rebuilt.total_rejected(), 1);
        for y in 0..height {
            for x in 0..width {
                let (a, b) = (rebuilt.mean(x, y), film.mean(x, y));
                assert!((a - b).abs().max_element() <= 1e-6 * b.abs().max_element().max(1e-3));
                match (rebuilt.variance_of_mean(x, y), film.variance_of_mean(x, y)) {
                    (Some(a), Some(b)) => {
                        assert!((a - b).abs().max_element() <= 1e-4 * b.max_element().max(1e-6))
                    }
                    (None, None) => {}
                    other => panic!("{other:?}"),
                }
            }
        }
        assert!(matches!(
            Film::from_pixel_statistics(2, 2, &mean[..3], &variance[..4], &[0; 4], 0),
            Err(FilmError::ColumnLength {
                expected: 4,
                got: 3
            })
        ));
    }

    #[test]
    fn moments_round_trip_and_unit_weights_match_plain_sums() {
        let (width, height) = (6, 5);
        let mut film = Film::new(width, height);
        for &(x, y, rgb) in &samples(width, height, 400) {
            film.add_sample(x, y, rgb);
        }
        film.add_sample(0, 0, Vec3::NAN);
        let back = Film::from_moments(width, height, film.moments().clone(), 1).unwrap();
        assert_eq!(back, film);
        // Unit weights: Σw = Σw² = n and Σw²L = ΣwL, bit for bit.
        let m = film.moments();
        let counts: Vec<f64> = m.sample_count.iter().map(|&n| f64::from(n)).collect();
        assert_eq!(m.weight, counts);
        assert_eq!(m.weight_sq, counts);
        assert_eq!(m.weight_sq_sum, m.sum);
        let unit = FilmMoments::unit_weight(
            m.sum.clone(),
            m.sum_of_squares.clone(),
            m.sample_count.clone(),
        );
        assert_eq!(&unit, m);
        assert!(matches!(
            Film::from_moments(2, 2, FilmMoments::zeros(3), 0),
            Err(FilmError::ColumnLength { .. })
        ));
    }

    #[test]
    fn weighted_variance_is_the_delta_method_of_the_ratio() {
        // Weighted samples (w, L) of one pixel: the film's ratio and variance against a direct
        // two-pass computation of Σw²(L − R)² · n_eff/(n_eff − 1) / (Σw)².
        let data = [
            (0.2, 1.0),
            (0.9, 3.0),
            (0.5, -2.0),
            (1.0, 0.5),
            (0.05, 40.0),
        ];
        let mut m = FilmMoments::zeros(1);
        for &(w, l) in &data {
            m.add(0, w, DVec3::splat(l));
        }
        let film = Film::from_moments(1, 1, m, 0).unwrap();
        let sw: f64 = data.iter().map(|d| d.0).sum();
        let sw2: f64 = data.iter().map(|d| d.0 * d.0).sum();
        let r = data.iter().map(|d| d.0 * d.1).sum::<f64>() / sw;
        let spread: f64 = data.iter().map(|d| (d.0 * (d.1 - r)).powi(2)).sum();
        let n_eff = sw * sw / sw2;
        let expected = spread * n_eff / (n_eff - 1.0) / (sw * sw);
        assert!((film.mean(0, 0).x - r).abs() < 1e-12);
        let v = film.variance_of_mean(0, 0).unwrap().x;
        assert!((v - expected).abs() < 1e-12 * expected, "{v} vs {expected}");
        // One contribution: undefined.
        let mut one = FilmMoments::zeros(1);
        one.add(0, 0.3, DVec3::ONE);
        assert_eq!(
            Film::from_moments(1, 1, one, 0)
                .unwrap()
                .variance_of_mean(0, 0),
            None
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

        /// Any film size and tile size: the tiles partition the film.
        #[test]
        fn tiles_partition_the_film(
            width in 1u32..40,
            height in 1u32..40,
            tile_size in 0u32..17,
        ) {
            let grid = tile_grid(width, height, tile_size);
            let mut covered = vec![0u8; (width * height) as usize];
            for bounds in &grid {
                for y in bounds.y..bounds.y + bounds.height {
                    for x in bounds.x..bounds.x + bounds.width {
                        covered[(y * width + x) as usize] += 1;
                    }
                }
            }
            proptest::prop_assert!(covered.iter().all(|&c| c == 1));
        }
    }
}
