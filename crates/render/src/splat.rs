//! Adding a batch of camera samples to the film: each sample's radiance, taken in its source
//! pixel, is splatted with the film filter's weight into every pixel under the filter's support
//! (for the box filter and filter importance sampling: weight 1 into its own pixel).
//!
//! A batch is samples `first_sample .. first_sample + spp` of every pixel, rendered tile by tile
//! into [`FilmTile`]s (radiance only, in slot order: rows, pixels in a row, samples) and then
//! added by [`Splatter::splat_tiles`]. Every destination pixel receives its contributions in one fixed
//! order: by sample index, then by source pixel row-major. That order does not depend on the
//! tiles, the threads (the film is cut into bands of rows, each band adding the contributions
//! that land in it, in that order) or the batches (a batch continues where the last one ended),
//! so renders in passes, resumed renders and straight renders give the same bits.
//!
//! The film position of a sample is recomputed here from its stream, key (pixel, sample, seed),
//! with the same [`sample_film_position`] the camera used: no position is stored.

use crate::film::{Film, FilmBand, TileBounds};
use crate::pixel_filter::{PixelFilter, Placement, WithFilter1d, sample_film_position};
use glam::{Vec2, Vec3};
use radiant_sampling::sampler::{PathSampler, Sampler};
use rayon::prelude::*;

/// The radiance of every sample of one tile for one batch of sample indices. Filled by an
/// integrator with [`FilmTile::add_sample`] in slot order: slot `p · spp + k` is sample
/// `first_sample + k` of the tile's pixel `p` (row-major in the tile).
///
/// Stored sample-major (`radiance[k · pixels + p]`), the order the splatter reads it in (one
/// sample index over every source pixel, then the next), so that a band's sweep for one sample
/// index reads contiguous runs instead of one cache line per pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmTile {
    bounds: TileBounds,
    first_sample: u32,
    spp: u32,
    /// Slots filled so far (slot order).
    filled: usize,
    radiance: Vec<Vec3>,
}

impl FilmTile {
    /// An empty tile for samples `first_sample .. first_sample + spp` of the pixels of `bounds`.
    pub fn new(bounds: TileBounds, first_sample: u32, spp: u32) -> Self {
        Self {
            bounds,
            first_sample,
            spp,
            filled: 0,
            radiance: vec![Vec3::ZERO; bounds.pixel_count() * spp as usize],
        }
    }

    /// The rectangle of the film whose pixels the samples were taken in.
    pub fn bounds(&self) -> TileBounds {
        self.bounds
    }

    /// The radiance of the next slot, sample of pixel (x, y) in **full-film** coordinates (the
    /// pixel is checked against the slot in debug builds, and against the tile always).
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) {
        assert!(
            self.bounds.contains(x, y),
            "pixel ({x}, {y}) outside the tile {:?}",
            self.bounds
        );
        // Slot order: sample k of tile pixel p is slot p·spp + k, so k follows from the count
        // (no division per sample).
        let p = ((y - self.bounds.y) * self.bounds.width + (x - self.bounds.x)) as usize;
        let k = self.filled.wrapping_sub(p * self.spp as usize);
        debug_assert!(k < self.spp as usize, "samples added out of slot order");
        self.radiance[k * self.bounds.pixel_count() + p] = radiance;
        self.filled += 1;
    }

    /// Whether every slot holds a sample.
    pub fn is_complete(&self) -> bool {
        self.filled == self.radiance.len()
    }

    /// The radiance of sample `first_sample + k` of the film pixel (x, y) of this tile.
    #[inline(always)]
    fn radiance(&self, x: u32, y: u32, k: u32) -> Vec3 {
        let p = (y - self.bounds.y) as usize * self.bounds.width as usize
            + (x - self.bounds.x) as usize;
        self.radiance[k as usize * self.bounds.pixel_count() + p]
    }
}

/// How samples are added to the film: the film filter (the box under filter importance
/// sampling) and the streams' seed, from which film positions are recomputed.
#[derive(Debug, Clone, Copy)]
pub struct Splatter {
    /// The filter weighting the contributions.
    pub filter: PixelFilter,
    /// The seed of every sample's stream.
    pub seed: u64,
    /// Whether the streams are Sobol ([`crate::strategy::Strategy::path_sampler`]).
    pub sobol: bool,
}

/// Most pixels a sample's splat spans along one axis (2·16 + 1, plus a guard).
const MAX_SPAN: usize = 2 * crate::pixel_filter::MAX_FILTER_RADIUS as usize + 2;

impl Splatter {
    /// Rows (or columns) of distance within which a sample taken in a pixel can reach another
    /// pixel: 0 for the box, else the largest d < radius + ½ (a sample in [q, q + 1) is at least
    /// d − ½ from the centre of pixel q ± d, where f₁ is 0 from the radius on).
    fn reach(&self) -> u32 {
        match self.filter {
            PixelFilter::Box => 0,
            f => ((f.radius() + 0.5).ceil() - 1.0) as u32,
        }
    }

    /// Adds every sample of `tiles` (one batch: the tiles of [`crate::film::tile_grid`] of
    /// `film` with `tile_size`, in its order, all complete, same `first_sample` and `spp`) to
    /// `film` in the order of the module docs. Bands of `tile_size` rows run in parallel on the
    /// current rayon pool.
    pub fn splat_tiles(&self, film: &mut Film, tiles: &[FilmTile], tile_size: u32) {
        let Some(first) = tiles.first() else {
            return;
        };
        let size = tile_size.max(1);
        let (width, height) = (film.width(), film.height());
        assert!(
            tiles.iter().all(|t| t.is_complete()
                && t.first_sample == first.first_sample
                && t.spp == first.spp
                && t.bounds.x % size == 0
                && t.bounds.y % size == 0),
            "tiles of one batch, complete, from the film's grid"
        );
        assert_eq!(
            tiles.len() as u32,
            width.div_ceil(size) * height.div_ceil(size)
        );
        let rejected = self.filter.with_1d(Bands {
            splatter: self,
            film: &mut *film,
            tiles,
            size,
        });
        film.add_rejected(rejected);
    }

    /// Adds sample `s` of source pixel (`qx`, `qy`) with `radiance` to the pixels of `band`
    /// (rows `y0 .. y1`) under its splat, weighted by f₁ (`f1`, of support `radius`) along each
    /// axis; counts it (accepted or rejected) if the source pixel lies in the band.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn splat_one(
        &self,
        band: &mut FilmBand<'_>,
        (y0, y1): (u32, u32),
        (qx, qy): (u32, u32),
        s: u32,
        radiance: Vec3,
        radius: f32,
        f1: impl Fn(f32) -> f32 + Copy,
    ) {
        let own = (y0..y1).contains(&qy);
        if !radiance.is_finite() {
            band.rejected += u64::from(own);
            return;
        }
        if own {
            band.count(qx, qy);
        }
        let value = radiance.as_dvec3();
        if self.filter == PixelFilter::Box {
            if own {
                band.add(qx, qy, 1.0, value);
            }
            return;
        }
        let width = band.width();
        let pixel = u64::from(qy) * u64::from(width) + u64::from(qx);
        let u = PathSampler::new(self.sobol, pixel, u64::from(s), self.seed).next_2d();
        let p: Vec2 = sample_film_position(Placement::Uniform, qx, qy, u);
        let mut wx = [0.0f32; MAX_SPAN];
        let (x_first, nx) = axis_weights(p.x, (0, width), radius, f1, &mut wx);
        let (y_first, ny) = axis_span(p.y, (y0, y1), radius);
        for y in y_first..y_first + ny as u32 {
            let fy = f1(y as f32 + 0.5 - p.y);
            if fy == 0.0 {
                continue;
            }
            for (i, &fx) in wx[..nx].iter().enumerate() {
                let w = fx * fy;
                if w != 0.0 {
                    band.add(x_first + i as u32, y, f64::from(w), value);
                }
            }
        }
    }
}

/// The splat of one batch into every band of the film, with f₁ of one filter kind
/// ([`PixelFilter::with_1d`]); returns the number of rejected (non-finite) samples.
struct Bands<'a> {
    splatter: &'a Splatter,
    film: &'a mut Film,
    tiles: &'a [FilmTile],
    size: u32,
}

impl WithFilter1d for Bands<'_> {
    type Output = u64;

    fn run(self, f1: impl Fn(f32) -> f32 + Copy + Send + Sync) -> u64 {
        let Bands {
            splatter,
            film,
            tiles,
            size,
        } = self;
        let (first_sample, spp) = (tiles[0].first_sample, tiles[0].spp);
        let (width, height) = (film.width(), film.height());
        let tiles_x = width.div_ceil(size);
        let tile_of = |x: u32, y: u32| &tiles[((y / size) * tiles_x + x / size) as usize];
        let (reach, radius) = (splatter.reach(), splatter.filter.radius());
        let mut bands = film.bands_mut(size);
        bands
            .par_iter_mut()
            .map(|band| {
                let (y0, y1) = (band.y0, band.y0 + band.rows());
                let (src0, src1) = (y0.saturating_sub(reach), (y1 + reach).min(height));
                for k in 0..spp {
                    let s = first_sample + k;
                    for qy in src0..src1 {
                        for qx in 0..width {
                            let radiance = tile_of(qx, qy).radiance(qx, qy, k);
                            splatter.splat_one(band, (y0, y1), (qx, qy), s, radiance, radius, f1);
                        }
                    }
                }
                band.rejected
            })
            .sum()
    }
}

/// The pixels `first .. first + count` along one axis, clipped to `lo .. hi`, whose centres
/// i + ½ lie within `radius` of film coordinate `p`.
#[inline(always)]
fn axis_span(p: f32, (lo, hi): (u32, u32), radius: f32) -> (u32, usize) {
    let first = ceil_to_i64(p - 0.5 - radius).max(i64::from(lo));
    let last = floor_to_i64(p - 0.5 + radius).min(i64::from(hi) - 1);
    (
        first as u32,
        (last - first + 1).clamp(0, MAX_SPAN as i64) as usize,
    )
}

/// [`axis_span`], with the weights f₁(i + ½ − p) of its pixels in `weights`.
#[inline(always)]
fn axis_weights(
    p: f32,
    range: (u32, u32),
    radius: f32,
    f1: impl Fn(f32) -> f32,
    weights: &mut [f32; MAX_SPAN],
) -> (u32, usize) {
    let (first, count) = axis_span(p, range, radius);
    for (i, w) in weights[..count].iter_mut().enumerate() {
        *w = f1((first + i as u32) as f32 + 0.5 - p);
    }
    (first, count)
}

/// ⌈x⌉ for |x| < 2²³ (film coordinates), without a libm call on targets lacking SSE4.1's round.
#[inline(always)]
fn ceil_to_i64(x: f32) -> i64 {
    let t = x as i64;
    t + i64::from((t as f32) < x)
}

/// ⌊x⌋ for |x| < 2²³ (film coordinates), as [`ceil_to_i64`].
#[inline(always)]
fn floor_to_i64(x: f32) -> i64 {
    let t = x as i64;
    t - i64::from((t as f32) > x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::tile_grid;
    use glam::DVec3;
    use radiant_sampling::sampler::IndependentSampler;

    /// A smooth test image (radiance at film position p), positive, with curvature in x and y.
    fn smooth(p: Vec2) -> Vec3 {
        let (x, y) = (p.x * 0.45, p.y * 0.3);
        Vec3::new(
            2.0 + x.sin() * y.cos(),
            1.0 + 0.5 * (x + y).sin(),
            3.0 + (0.7 * x).cos(),
        )
    }

    /// Tiles of samples `first .. first + spp` of a `width × height` film whose radiance is
    /// `image` at each sample's uniform film position (what the camera would see).
    fn tiles(
        width: u32,
        height: u32,
        first: u32,
        spp: u32,
        seed: u64,
        image: impl Fn(Vec2) -> Vec3,
    ) -> Vec<FilmTile> {
        tile_grid(width, height, 16)
            .into_iter()
            .map(|bounds| {
                let mut tile = FilmTile::new(bounds, first, spp);
                for y in bounds.y..bounds.y + bounds.height {
                    for x in bounds.x..bounds.x + bounds.width {
                        for s in first..first + spp {
                            let pixel = u64::from(y) * u64::from(width) + u64::from(x);
                            let u = IndependentSampler::new(pixel, u64::from(s), seed).next_2d();
                            let p = sample_film_position(Placement::Uniform, x, y, u);
                            // A non-finite sample now and then: rejected, counted once.
                            let rgb = if (x + 3 * y + s) % 97 == 0 {
                                Vec3::NAN
                            } else {
                                image(p)
                            };
                            tile.add_sample(x, y, rgb);
                        }
                    }
                }
                tile
            })
            .collect()
    }

    fn splatted(
        filter: PixelFilter,
        (width, height): (u32, u32),
        batches: &[(u32, u32)],
        seed: u64,
        threads: usize,
    ) -> Film {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut film = Film::new(width, height);
        let splatter = Splatter {
            filter,
            seed,
            sobol: false,
        };
        for &(first, spp) in batches {
            let t = tiles(width, height, first, spp, seed, smooth);
            pool.install(|| splatter.splat_tiles(&mut film, &t, 16));
        }
        film
    }

    #[test]
    fn splatting_is_the_same_for_any_threads_and_batches_bit_for_bit() {
        let size = (37, 35);
        for filter in [PixelFilter::Box, PixelFilter::TENT, PixelFilter::GAUSSIAN] {
            let straight = splatted(filter, size, &[(0, 7)], 5, 1);
            assert_eq!(
                splatted(filter, size, &[(0, 7)], 5, 3),
                straight,
                "{filter:?}"
            );
            assert_eq!(
                splatted(filter, size, &[(0, 1), (1, 2), (3, 4)], 5, 2),
                straight,
                "{filter:?}"
            );
            assert!(straight.total_rejected() > 0);
            assert_eq!(
                straight.total_samples() + straight.total_rejected(),
                37 * 35 * 7
            );
            // Control: another seed is another film.
            assert_ne!(splatted(filter, size, &[(0, 7)], 6, 1), straight);
        }
        // The box adds each sample to its own pixel with weight 1: the plain film.
        let boxed = splatted(PixelFilter::Box, size, &[(0, 3)], 5, 2);
        let mut plain = Film::new(37, 35);
        for tile in tiles(37, 35, 0, 3, 5, smooth) {
            let b = tile.bounds();
            for y in b.y..b.y + b.height {
                for x in b.x..b.x + b.width {
                    for k in 0..3 {
                        plain.add_sample(x, y, tile.radiance(x, y, k));
                    }
                }
            }
        }
        assert_eq!(boxed, plain);
    }

    /// Filter importance sampling of the tent of `radius` about each pixel centre: the
    /// reference estimator, one pixel per sample, weight 1.
    fn importance_sampled(radius: f32, (width, height): (u32, u32), spp: u32, seed: u64) -> Film {
        let mut film = Film::new(width, height);
        for y in 0..height {
            for x in 0..width {
                for s in 0..spp {
                    let pixel = u64::from(y) * u64::from(width) + u64::from(x);
                    let u = IndependentSampler::new(pixel, u64::from(s), seed).next_2d();
                    film.add_sample(
                        x,
                        y,
                        smooth(sample_film_position(Placement::Tent(radius), x, y, u)),
                    );
                }
            }
        }
        film
    }

    /// The largest |z| over interior pixel-channels (at least `margin` from the edge, where the
    /// splat's truncated support makes it estimate another value) between two films, and the
    /// Šidák threshold at α = 0.01 over them.
    fn worst_z(a: &Film, b: &Film, margin: u32) -> (f64, f64) {
        let mut worst = 0.0f64;
        let mut count = 0usize;
        for y in margin..a.height() - margin {
            for x in margin..a.width() - margin {
                let d = a.mean(x, y) - b.mean(x, y);
                let v = a.variance_of_mean(x, y).unwrap() + b.variance_of_mean(x, y).unwrap();
                for c in 0..3 {
                    worst = worst.max(d[c].abs() / v[c].sqrt());
                    count += 1;
                }
            }
        }
        (
            worst,
            crate::compare::sidak_two_sided_z_threshold(0.01, count),
        )
    }

    #[test]
    fn splatting_agrees_with_filter_importance_sampling_on_a_smooth_image() {
        let size = (24, 20);
        let spp = 256;
        let splat = splatted(PixelFilter::Tent { radius: 1.5 }, size, &[(0, spp)], 11, 2);
        let fis = importance_sampled(1.5, size, spp, 12);
        let (z, threshold) = worst_z(&splat, &fis, 2);
        eprintln!("splat vs FIS: max |z| {z:.3}, threshold {threshold:.3}");
        assert!(z < threshold, "splat vs FIS: max |z| {z} ≥ {threshold}");
        // Negative control: a splat with the wrong filter (radius 1 against FIS radius 1.5)
        // estimates another blur of the image, and the same test rejects it.
        let wrong = splatted(PixelFilter::TENT, size, &[(0, spp)], 11, 2);
        let (z, threshold) = worst_z(&wrong, &fis, 2);
        eprintln!("wrong filter vs FIS: max |z| {z:.3}, threshold {threshold:.3}");
        assert!(
            z > threshold,
            "wrong filter accepted: max |z| {z} < {threshold}"
        );
    }

    #[test]
    fn splatted_variance_matches_the_spread_between_seeds() {
        // The stored variance against the observed variance of (a − b)/√2 over 2 × 12 seeds:
        // per pixel the ratio averages to 1 over the interior when the variance is right.
        let size = (20, 18);
        let spp = 16;
        let noisy = |p: Vec2| {
            let h = ((p.x * 91.7 + p.y * 13.1).sin() * 43758.5).fract().abs();
            smooth(p) * (0.5 + 2.0 * h)
        };
        let filter = PixelFilter::GAUSSIAN;
        let mut observed = 0.0;
        let mut estimated = 0.0;
        let mut naive = 0.0;
        let (mut mean_observed, mut mean_estimated, mut mean_independent) = (0.0, 0.0, 0.0);
        for pair in 0..12u64 {
            let films: Vec<Film> = [2 * pair, 2 * pair + 1]
                .iter()
                .map(|&seed| {
                    let mut film = Film::new(size.0, size.1);
                    let t = tiles(size.0, size.1, 0, spp, 100 + seed, noisy);
                    Splatter {
                        filter,
                        seed: 100 + seed,
                        sobol: false,
                    }
                    .splat_tiles(&mut film, &t, 16);
                    film
                })
                .collect();
            // The image mean's standard error, with the splat's correlation put back, against
            // the spread of the image means; treating pixels as independent (the control)
            // understates it.
            let d = films[0].image_mean() - films[1].image_mean();
            mean_observed += (d * d / 2.0).element_sum();
            mean_estimated += films[0]
                .image_mean_standard_error()
                .unwrap()
                .powf(2.0)
                .element_sum();
            let independent: DVec3 = (0..size.1)
                .flat_map(|y| (0..size.0).map(move |x| (x, y)))
                .map(|(x, y)| films[0].variance_of_mean(x, y).unwrap())
                .sum::<DVec3>()
                / f64::from(size.0 * size.1).powi(2);
            mean_independent += independent.element_sum();
            for y in 3..size.1 - 3 {
                for x in 3..size.0 - 3 {
                    let d: DVec3 = films[0].mean(x, y) - films[1].mean(x, y);
                    observed += (d * d / 2.0).element_sum();
                    estimated += films[0].variance_of_mean(x, y).unwrap().element_sum();
                    // Negative control: the delta method without the ratio's centring
                    // (−2R·Σw²L + R²·Σw²), as if the weight sum were fixed and the values
                    // zero-mean.
                    let m = films[0].moments();
                    let i = (y * size.0 + x) as usize;
                    let denominator = m.weight[i] * m.weight[i] - m.weight_sq[i];
                    naive += (m.sum_of_squares[i] / denominator).element_sum();
                }
            }
        }
        let mean_ratio = mean_estimated / mean_observed;
        let independent_ratio = mean_independent / mean_observed;
        eprintln!(
            "image mean: estimated / observed variance {mean_ratio:.3}; independent pixels {independent_ratio:.3}"
        );
        // 12 pairs × 3 channels: a χ² of 36 degrees of freedom, ±60% at 3σ.
        assert!(
            (0.45..2.2).contains(&mean_ratio),
            "image mean: {mean_ratio}"
        );
        assert!(
            independent_ratio < 0.45 * mean_ratio,
            "independent: {independent_ratio}"
        );
        let ratio = estimated / observed;
        let naive_ratio = naive / observed;
        eprintln!("estimated / observed variance {ratio:.4}; naive {naive_ratio:.4}");
        assert!(
            (0.85..1.15).contains(&ratio),
            "estimated / observed = {ratio}"
        );
        assert!(
            !(0.85..1.15).contains(&naive_ratio),
            "the naive variance passed: {naive_ratio}"
        );
    }
}
