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

/// A position in a budget's slot order that steps to the next slot without dividing: the
/// slot, its full-image pixel and its sample index, as [`Budget::pixel`] and [`Budget::sample`]
/// give them (two integer divisions and a remainder per slot, which the loop integrator's
/// nested loops never pay).
///
/// Invariant: `pixel == budget.pixel(slot)` and `sample == budget.sample(slot)` for every
/// `slot < budget.len()`.
#[derive(Clone, Copy, Debug)]
pub struct SlotCursor {
    /// The slot.
    pub slot: u32,
    /// Its pixel (x, y).
    pub pixel: (u32, u32),
    /// Its sample index.
    pub sample: u32,
}

impl SlotCursor {
    /// The cursor at `slot` (one division, once).
    pub fn at(budget: &Budget, slot: u32) -> Self {
        Self {
            slot,
            pixel: budget.pixel(slot),
            sample: budget.sample(slot),
        }
    }

    /// Steps to the next slot.
    #[inline]
    pub fn advance(&mut self, budget: &Budget) {
        self.slot += 1;
        self.sample += 1;
        if self.sample == budget.first_sample + budget.spp {
            self.sample = budget.first_sample;
            self.pixel.0 += 1;
            if self.pixel.0 == budget.bounds.x + budget.bounds.width {
                self.pixel.0 = budget.bounds.x;
                self.pixel.1 += 1;
            }
        }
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

    #[test]
    fn the_cursor_steps_through_the_slots_as_pixel_and_sample_number_them() {
        for (width, spp, first) in [(3, 4, 10), (1, 1, 0), (5, 1, 2), (1, 3, 0)] {
            let budget = Budget {
                bounds: TileBounds {
                    x: 16,
                    y: 32,
                    width,
                    height: 2,
                },
                spp,
                first_sample: first,
                image_width: 100,
            };
            for start in 0..budget.len() as u32 {
                let mut cursor = SlotCursor::at(&budget, start);
                for slot in start..budget.len() as u32 {
                    assert_eq!(cursor.slot, slot);
                    assert_eq!(cursor.pixel, budget.pixel(slot), "slot {slot}");
                    assert_eq!(cursor.sample, budget.sample(slot), "slot {slot}");
                    cursor.advance(&budget);
                }
            }
        }
    }
}
