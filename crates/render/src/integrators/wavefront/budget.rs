//! A tile's sample budget: every (pixel, sample) pair of the tile, numbered by a slot in the
//! order the loop integrator takes them (rows, then pixels in a row, then samples).

use crate::film::TileBounds;

/// The samples of one tile.
///
/// Slot `j` is sample `first_sample + j % spp` of the tile's pixel `j / spp`, pixels numbered row
/// by row from the tile's top-left corner. Adding results to the film in slot order therefore
/// adds them in exactly the loop integrator's order, so the f64 sums are bit-identical.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// The tile.
    pub bounds: TileBounds,
    /// Samples per pixel.
    pub spp: u32,
    /// Index of the first sample of every pixel.
    pub first_sample: u32,
    /// Width of the whole image (for linear pixel indices).
    pub image_width: u32,
}

impl Budget {
    /// Number of slots.
    #[inline]
    pub fn len(&self) -> usize {
        self.bounds.pixel_count() * self.spp as usize
    }

    /// Whether the tile has no samples.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The full-image pixel (x, y) of slot `slot`.
    #[inline]
    pub fn pixel(&self, slot: u32) -> (u32, u32) {
        let p = slot / self.spp;
        (
            self.bounds.x + p % self.bounds.width,
            self.bounds.y + p / self.bounds.width,
        )
    }

    /// The sample index of slot `slot` within its pixel's stream numbering.
    #[inline]
    pub fn sample(&self, slot: u32) -> u32 {
        self.first_sample + slot % self.spp
    }

    /// The linear image pixel index of (x, y), the key of its random streams.
    #[inline]
    pub fn pixel_index(&self, x: u32, y: u32) -> u64 {
        y as u64 * self.image_width as u64 + x as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_enumerate_rows_then_pixels_then_samples() {
        let budget = Budget {
            bounds: TileBounds {
                x: 16,
                y: 32,
                width: 3,
                height: 2,
            },
            spp: 4,
            first_sample: 10,
            image_width: 100,
        };
        assert_eq!(budget.len(), 24);
        let mut expected = Vec::new();
        for y in 32..34 {
            for x in 16..19 {
                for s in 10..14 {
                    expected.push((x, y, s));
                }
            }
        }
        let got: Vec<_> = (0..24)
            .map(|j| {
                let (x, y) = budget.pixel(j);
                (x, y, budget.sample(j))
            })
            .collect();
        assert_eq!(got, expected);
        assert_eq!(budget.pixel_index(17, 33), 3317);
    }
}
