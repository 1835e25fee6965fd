//! The film: per-pixel sample statistics of radiance estimates, and tiles of it.
//!
//! Units and conventions (the invariants of every [`Film`]):
//! - every sample is a radiance estimate in linear RGB (the renderer's working space), one
//!   path's contribution to one pixel, already weighted by its filter (filter importance
//!   sampling, see [`crate::pixel_filter`]: every sample has weight 1);
//! - pixel (0, 0) is the top-left pixel; pixels are stored row-major, `index = y · width + x`;
//! - per pixel the film keeps the f64 sum Σx and the f64 sum of squares Σx² of the accepted
//!   samples, per channel, and their count n. The pixel estimate is the mean Σx / n; its
//!   uncertainty is the unbiased sample variance divided by n (see [`Film::variance_of_mean`]);
//! - a sample with any NaN or infinite channel is *rejected*: it is counted in
//!   [`Film::total_rejected`] and never added to any sum or to n, so the mean is over the finite
//!   samples only. A correct integrator rejects none; the count is reported, never hidden;
//! - sample counts are `u32` per pixel: at most 2³² − 1 samples per pixel (beyond any render).
//!
//! # Tiles and determinism
//! A render is split into fixed tiles ([`tile_grid`], row-major order). Each worker fills a
//! [`FilmTile`] (a small [`Film`] with an offset) and the caller merges the tiles into the full
//! film with [`Film::merge_tile`] **in tile order**. For disjoint tiles every pixel receives
//! exactly one addition `0 + tile value`, so the result is bit-identical whatever the order or
//! thread count. Merging overlapping contributions (several passes, a resumed render) adds f64
//! sums, which is deterministic given a fixed merge order (f64 addition is commutative but not
//! associative: merge passes in a fixed order, e.g. by pass index).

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

/// Per-pixel sample statistics of a `width × height` image (see the module docs for units and
/// invariants). Columns are row-major, one entry per pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    /// Σx per pixel and channel, over accepted samples (radiance, linear RGB).
    sum: Vec<DVec3>,
    /// Σx² per pixel and channel, over accepted samples.
    sum_of_squares: Vec<DVec3>,
    /// n: accepted samples per pixel.
    sample_count: Vec<u32>,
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
            sum: vec![DVec3::ZERO; pixels],
            sum_of_squares: vec![DVec3::ZERO; pixels],
            sample_count: vec![0; pixels],
            rejected: 0,
        }
    }

    /// A film rebuilt from stored per-pixel statistics (a Radiant EXR, for resume and merge):
    /// the mean, the variance of the mean and the sample count of each pixel, and the film's
    /// rejected total. The moments are recovered as Σx = n·mean and
    /// Σx² = s²·(n − 1) + (Σx)²/n with s² = n · variance_of_mean (the inverse of
    /// [`Film::variance_of_mean`]); for n ≤ 1 the variance is ignored (Σx² = (Σx)²/n exactly).
    /// Non-finite variances of pixels with n ≥ 2 are taken as 0.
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
        let mut film = Self::new(width, height);
        film.rejected = rejected;
        for (i, ((&m, &v), &n)) in mean
            .iter()
            .zip(variance_of_mean)
            .zip(sample_count)
            .enumerate()
        {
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
            film.sum[i] = sum;
            film.sum_of_squares[i] = spread + square_of_sum_over_n;
            film.sample_count[i] = n;
        }
        Ok(film)
    }

    /// A film from its exact per-pixel moments (Σx, Σx², n, as [`Film::sums`],
    /// [`Film::sums_of_squares`] and [`Film::sample_counts`] give them) and its rejected total:
    /// the lossless inverse of those accessors, for a resume that continues bit for bit.
    pub fn from_moments(
        width: u32,
        height: u32,
        sum: Vec<DVec3>,
        sum_of_squares: Vec<DVec3>,
        sample_count: Vec<u32>,
        rejected: u64,
    ) -> Result<Self, FilmError> {
        let expected = width as usize * height as usize;
        for got in [sum.len(), sum_of_squares.len(), sample_count.len()] {
            if got != expected {
                return Err(FilmError::ColumnLength { expected, got });
            }
        }
        Ok(Self {
            width,
            height,
            sum,
            sum_of_squares,
            sample_count,
            rejected,
        })
    }

    /// Σx per pixel (row-major, accepted samples only).
    pub fn sums(&self) -> &[DVec3] {
        &self.sum
    }

    /// Σx² per pixel (row-major, accepted samples only).
    pub fn sums_of_squares(&self) -> &[DVec3] {
        &self.sum_of_squares
    }

    /// A tile covering `bounds` that starts from this film's statistics there (its rejected
    /// count starts at 0: rejections are counted per film, not per pixel). Adding samples to it
    /// and merging it into an empty film continues this film's sums exactly.
    pub fn tile_of(&self, bounds: TileBounds) -> Result<FilmTile, FilmError> {
        let mut tile = self.new_tile(bounds)?;
        for row in 0..bounds.height {
            let src = self.index(bounds.x, bounds.y + row);
            let dst = row as usize * bounds.width as usize;
            let n = bounds.width as usize;
            tile.film.sum[dst..dst + n].copy_from_slice(&self.sum[src..src + n]);
            tile.film.sum_of_squares[dst..dst + n]
                .copy_from_slice(&self.sum_of_squares[src..src + n]);
            tile.film.sample_count[dst..dst + n].copy_from_slice(&self.sample_count[src..src + n]);
        }
        Ok(tile)
    }

    /// Adds `count` to the rejected total (for a film rebuilt from tiles that started from a
    /// film with rejections, see [`Film::tile_of`]).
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
        self.sample_count.len()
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

    /// Adds one radiance sample (linear RGB) to pixel (x, y). A sample with a NaN or infinite
    /// channel is rejected: counted, not added. Returns whether the sample was accepted.
    /// Panics if (x, y) lies outside the film (an integrator bug, not a data error).
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) -> bool {
        let i = self.index(x, y);
        if !radiance.is_finite() {
            self.rejected += 1;
            return false;
        }
        let value = radiance.as_dvec3();
        self.sum[i] += value;
        self.sum_of_squares[i] += value * value;
        self.sample_count[i] += 1;
        true
    }

    /// Adds every statistic of `other` (same size) pixel by pixel: sums, sums of squares,
    /// counts and the rejected total. See the module docs on merge order.
    pub fn merge(&mut self, other: &Film) -> Result<(), FilmError> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(FilmError::SizeMismatch {
                left_width: self.width,
                left_height: self.height,
                right_width: other.width,
                right_height: other.height,
            });
        }
        for (a, b) in self.sum.iter_mut().zip(&other.sum) {
            *a += *b;
        }
        for (a, b) in self.sum_of_squares.iter_mut().zip(&other.sum_of_squares) {
            *a += *b;
        }
        for (a, b) in self.sample_count.iter_mut().zip(&other.sample_count) {
            *a += *b;
        }
        self.rejected += other.rejected;
        Ok(())
    }

    /// An empty tile covering `bounds` of this film (the film itself is not changed).
    pub fn new_tile(&self, bounds: TileBounds) -> Result<FilmTile, FilmError> {
        self.check_bounds(bounds)?;
        Ok(FilmTile {
            bounds,
            film: Film::new(bounds.width, bounds.height),
        })
    }

    /// Adds a tile's statistics into this film at the tile's offset. Merge the tiles of one
    /// pass in tile order ([`tile_grid`] order) for bit-identical results across thread counts.
    pub fn merge_tile(&mut self, tile: &FilmTile) -> Result<(), FilmError> {
        let bounds = tile.bounds;
        self.check_bounds(bounds)?;
        for row in 0..bounds.height {
            let src = row as usize * bounds.width as usize;
            let dst = self.index(bounds.x, bounds.y + row);
            let n = bounds.width as usize;
            for (a, b) in self.sum[dst..dst + n]
                .iter_mut()
                .zip(&tile.film.sum[src..src + n])
            {
                *a += *b;
            }
            for (a, b) in self.sum_of_squares[dst..dst + n]
                .iter_mut()
                .zip(&tile.film.sum_of_squares[src..src + n])
            {
                *a += *b;
            }
            for (a, b) in self.sample_count[dst..dst + n]
                .iter_mut()
                .zip(&tile.film.sample_count[src..src + n])
            {
                *a += *b;
            }
        }
        self.rejected += tile.film.rejected;
        Ok(())
    }

    fn check_bounds(&self, bounds: TileBounds) -> Result<(), FilmError> {
        let inside = u64::from(bounds.x) + u64::from(bounds.width) <= u64::from(self.width)
            && u64::from(bounds.y) + u64::from(bounds.height) <= u64::from(self.height);
        if inside {
            Ok(())
        } else {
            Err(FilmError::TileOutOfBounds {
                x: bounds.x,
                y: bounds.y,
                width: bounds.width,
                height: bounds.height,
                film_width: self.width,
                film_height: self.height,
            })
        }
    }

    /// Accepted samples at pixel (x, y).
    pub fn sample_count(&self, x: u32, y: u32) -> u32 {
        self.sample_count[self.index(x, y)]
    }

    /// The per-pixel accepted sample counts, row-major.
    pub fn sample_counts(&self) -> &[u32] {
        &self.sample_count
    }

    /// Accepted samples over the whole film.
    pub fn total_samples(&self) -> u64 {
        self.sample_count.iter().map(|&n| u64::from(n)).sum()
    }

    /// The fewest accepted samples of any pixel (the spp every pixel has reached; 0 for an
    /// empty film).
    pub fn min_samples_per_pixel(&self) -> u32 {
        self.sample_count.iter().copied().min().unwrap_or(0)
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

    /// The pixel estimate Σx / n (radiance, linear RGB); 0 for a pixel without samples.
    pub fn mean(&self, x: u32, y: u32) -> DVec3 {
        pixel_mean(
            self.sum[self.index(x, y)],
            self.sample_count[self.index(x, y)],
        )
    }

    /// The variance of the pixel estimate: the unbiased sample variance
    /// s² = (Σx² − (Σx)²/n) / (n − 1) divided by n, per channel; `None` for n < 2, where it is
    /// undefined. The one-pass formula from sums loses about log10(mean² / s²) of f64's 16
    /// digits to cancellation (Chan, Golub & LeVeque 1983), harmless for radiance; rounding
    /// below 0 is clamped to 0.
    pub fn variance_of_mean(&self, x: u32, y: u32) -> Option<DVec3> {
        let i = self.index(x, y);
        pixel_variance_of_mean(self.sum[i], self.sum_of_squares[i], self.sample_count[i])
    }

    /// The image of pixel means in f32 (see [`Film::mean`]).
    pub fn mean_image(&self) -> RgbImage {
        let pixels = self
            .sum
            .iter()
            .zip(&self.sample_count)
            .map(|(&sum, &n)| pixel_mean(sum, n).as_vec3())
            .collect();
        RgbImage {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    /// The per-pixel variance of the mean in f32, row-major; `f32::INFINITY` in every channel of
    /// pixels with fewer than 2 samples (their estimate is of unknown, unbounded uncertainty).
    pub fn variance_of_mean_image(&self) -> Vec<Vec3> {
        self.sum
            .iter()
            .zip(&self.sum_of_squares)
            .zip(&self.sample_count)
            .map(|((&sum, &squares), &n)| {
                pixel_variance_of_mean(sum, squares, n).map_or(Vec3::INFINITY, |v| v.as_vec3())
            })
            .collect()
    }

    /// The image mean per channel: the average over pixels of the pixel means (pixels without
    /// samples count as 0); zero for a film without pixels.
    pub fn image_mean(&self) -> DVec3 {
        if self.pixel_count() == 0 {
            return DVec3::ZERO;
        }
        let total: DVec3 = self
            .sum
            .iter()
            .zip(&self.sample_count)
            .map(|(&sum, &n)| pixel_mean(sum, n))
            .sum();
        total / self.pixel_count() as f64
    }

    /// The standard error of [`Film::image_mean`] per channel, treating pixels as independent:
    /// sqrt(Σ variance_of_mean) / pixel count. `None` if any pixel has fewer than 2 samples.
    pub fn image_mean_standard_error(&self) -> Option<DVec3> {
        let mut total = DVec3::ZERO;
        for ((&sum, &squares), &n) in self
            .sum
            .iter()
            .zip(&self.sum_of_squares)
            .zip(&self.sample_count)
        {
            total += pixel_variance_of_mean(sum, squares, n)?;
        }
        if self.pixel_count() == 0 {
            return None;
        }
        Some(DVec3::new(total.x.sqrt(), total.y.sqrt(), total.z.sqrt()) / self.pixel_count() as f64)
    }
}

/// Σx / n, or 0 for n = 0.
fn pixel_mean(sum: DVec3, n: u32) -> DVec3 {
    if n == 0 {
        DVec3::ZERO
    } else {
        sum / f64::from(n)
    }
}

/// (Σx² − (Σx)²/n) / (n − 1) / n, clamped at 0; `None` for n < 2.
fn pixel_variance_of_mean(sum: DVec3, sum_of_squares: DVec3, n: u32) -> Option<DVec3> {
    if n < 2 {
        return None;
    }
    let count = f64::from(n);
    let sample_variance = (sum_of_squares - sum * sum / count) / (count - 1.0);
    Some(sample_variance.max(DVec3::ZERO) / count)
}

/// A rectangle of a film with its own small [`Film`], filled by one worker and merged into the
/// full film with [`Film::merge_tile`]. Its pixel coordinates are the *full film's*.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmTile {
    bounds: TileBounds,
    film: Film,
}

impl FilmTile {
    /// The rectangle of the full film this tile covers.
    pub fn bounds(&self) -> TileBounds {
        self.bounds
    }

    /// The tile's statistics, in tile-local pixel coordinates ((0, 0) = the tile's corner).
    pub fn film(&self) -> &Film {
        &self.film
    }

    /// Adds one radiance sample to pixel (x, y) given in **full-film** coordinates (see
    /// [`Film::add_sample`]). Panics if the pixel lies outside the tile.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) -> bool {
        assert!(
            self.bounds.contains(x, y),
            "pixel ({x}, {y}) outside the tile {:?}",
            self.bounds
        );
        self.film
            .add_sample(x - self.bounds.x, y - self.bounds.y, radiance)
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
    fn merged_tiles_equal_one_film_fed_the_same_samples_bit_for_bit() {
        let (width, height) = (37, 23);
        let stream = samples(width, height, 20_000);
        let mut direct = Film::new(width, height);
        for &(x, y, rgb) in &stream {
            direct.add_sample(x, y, rgb);
        }
        direct.add_sample(3, 4, Vec3::NAN);

        let grid = tile_grid(width, height, 8);
        assert_eq!(grid.len(), 5 * 3);
        assert_eq!(
            grid.iter().map(TileBounds::pixel_count).sum::<usize>(),
            (width * height) as usize
        );
        let merged_in = |order: &[usize]| {
            let mut full = Film::new(width, height);
            let mut tiles: Vec<FilmTile> =
                grid.iter().map(|&b| full.new_tile(b).unwrap()).collect();
            for &(x, y, rgb) in &stream {
                let tile = tiles
                    .iter_mut()
                    .find(|t| t.bounds().contains(x, y))
                    .unwrap();
                tile.add_sample(x, y, rgb);
            }
            tiles
                .iter_mut()
                .find(|t| t.bounds().contains(3, 4))
                .unwrap()
                .add_sample(3, 4, Vec3::NAN);
            for &i in order {
                full.merge_tile(&tiles[i]).unwrap();
            }
            full
        };
        let in_order: Vec<usize> = (0..grid.len()).collect();
        let reversed: Vec<usize> = in_order.iter().rev().copied().collect();
        let a = merged_in(&in_order);
        assert_eq!(a, direct);
        assert_eq!(merged_in(&reversed), direct);
        assert_eq!(a.total_rejected(), 1);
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
    fn tiles_outside_the_film_are_refused() {
        let film = Film::new(8, 8);
        let bad = TileBounds {
            x: 4,
            y: 0,
            width: 5,
            height: 2,
        };
        assert!(matches!(
            film.new_tile(bad),
            Err(FilmError::TileOutOfBounds { .. })
        ));
        let mut full = Film::new(8, 8);
        let tile = Film::new(16, 16)
            .new_tile(TileBounds {
                x: 8,
                y: 8,
                width: 8,
                height: 8,
            })
            .unwrap();
        assert!(full.merge_tile(&tile).is_err());
        assert_eq!(full, Film::new(8, 8));
    }

    #[test]
    #[should_panic(expected = "outside the tile")]
    fn tile_rejects_pixels_outside_it() {
        let film = Film::new(8, 8);
        let mut tile = film
            .new_tile(TileBounds {
                x: 0,
                y: 0,
                width: 4,
                height: 4,
            })
            .unwrap();
        tile.add_sample(4, 0, Vec3::ONE);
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
    fn tiles_of_a_film_continue_its_sums_exactly() {
        let (width, height) = (9, 7);
        let stream = samples(width, height, 3000);
        let (first, second) = stream.split_at(1200);
        let mut straight = Film::new(width, height);
        for &(x, y, rgb) in &stream {
            straight.add_sample(x, y, rgb);
        }
        let mut half = Film::new(width, height);
        for &(x, y, rgb) in first {
            half.add_sample(x, y, rgb);
        }
        half.add_sample(0, 0, Vec3::NAN);
        let half = Film::from_moments(
            width,
            height,
            half.sums().to_vec(),
            half.sums_of_squares().to_vec(),
            half.sample_counts().to_vec(),
            half.total_rejected(),
        )
        .unwrap();
        let mut tiles: Vec<FilmTile> = tile_grid(width, height, 4)
            .into_iter()
            .map(|b| half.tile_of(b).unwrap())
            .collect();
        for &(x, y, rgb) in second {
            let tile = tiles
                .iter_mut()
                .find(|t| t.bounds().contains(x, y))
                .unwrap();
            tile.add_sample(x, y, rgb);
        }
        let mut resumed = Film::new(width, height);
        for tile in &tiles {
            resumed.merge_tile(tile).unwrap();
        }
        assert_eq!(resumed.total_rejected(), 0);
        resumed.add_rejected(half.total_rejected());
        straight.add_sample(0, 0, Vec3::NAN);
        assert_eq!(resumed, straight);
        // The lossy route through means and variances is not bit-exact: the control.
        let lossy = Film::from_pixel_statistics(
            width,
            height,
            &half.mean_image().pixels,
            &half.variance_of_mean_image(),
            half.sample_counts(),
            0,
        )
        .unwrap();
        assert_ne!(lossy.sums(), half.sums());
        assert!(matches!(
            Film::from_moments(2, 2, vec![DVec3::ZERO; 3], vec![], vec![], 0),
            Err(FilmError::ColumnLength { .. })
        ));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

        /// Any film size and tile size: the tiles partition the film, and merging them (in
        /// reverse order, even) reproduces the direct film bit for bit.
        #[test]
        fn tiles_partition_and_merge_exactly(
            width in 1u32..40,
            height in 1u32..40,
            tile_size in 0u32..17,
            count in 0usize..2000,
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

            let stream = samples(width, height, count);
            let mut direct = Film::new(width, height);
            let mut full = Film::new(width, height);
            let mut tiles: Vec<FilmTile> = grid.iter().map(|&b| full.new_tile(b).unwrap()).collect();
            for &(x, y, rgb) in &stream {
                direct.add_sample(x, y, rgb);
                tiles.iter_mut().find(|t| t.bounds().contains(x, y)).unwrap().add_sample(x, y, rgb);
            }
            for tile in tiles.iter().rev() {
                full.merge_tile(tile).unwrap();
            }
            proptest::prop_assert_eq!(full, direct);
        }
    }
}
