//! Stage 3a: the next requests of every path's Sobol stream, drawn ahead by a column kernel.
//!
//! A Sobol request's draw is a pure function of the stream's position ([`sobol_draw`]), so the
//! first [`AHEAD`] requests a vertex's shading will make (light pick, light point, direction,
//! roulette) can be drawn for all the wave's paths at once, lane-parallel, before any row is
//! shaded. Shading then reads them through [`AheadStream`], which hands out a drawn request when
//! the stream reaches it and draws as usual past them, so every path takes exactly the numbers
//! the loop integrator takes, in the same order: the films stay the loop's bit for bit.

use super::lane_columns::{COL, LaneIsa, run_on};
use glam::Vec2;
use radiant_sampling::sampler::{PathSampler, Sampler, SobolDraw, sobol_draw};

/// Requests drawn ahead per path: a diffuse vertex's light pick, light point, direction and
/// roulette number.
pub const AHEAD: usize = 4;

/// The draws ahead of the wave's rows, as columns (row `j` in entry `j` of each).
///
/// Invariant: after [`Self::fill`] for a wave of `n` rows, for each row `j < n` whose stream
/// is Sobol, `x[k][j]`, `y[k][j]` and `hash[k][j]` are request `first[j] + k`'s draw of its
/// stream, `first[j]` being the stream's next request at the fill. Rows past `n` (and rows with
/// independent streams) hold stale values that [`AheadStream`] never reads.
#[derive(Clone)]
pub struct DrawsAhead {
    index_rev: [u32; COL],
    key: [u64; COL],
    first: [u32; COL],
    x: [[f32; COL]; AHEAD],
    y: [[f32; COL]; AHEAD],
    hash: [[u64; COL]; AHEAD],
}

impl Default for DrawsAhead {
    fn default() -> Self {
        Self {
            index_rev: [0; COL],
            key: [0; COL],
            first: [0; COL],
            x: [[0.0; COL]; AHEAD],
            y: [[0.0; COL]; AHEAD],
            hash: [[0; COL]; AHEAD],
        }
    }
}

impl std::fmt::Debug for DrawsAhead {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("DrawsAhead { .. }")
    }
}

impl DrawsAhead {
    /// Draws the next [`AHEAD`] requests of each of `samplers` (the wave's rows, at most
    /// [`COL`]), if the streams are Sobol (the wave's are all of one kind); independent streams
    /// have no draws ahead.
    pub fn fill(&mut self, samplers: &[PathSampler]) {
        let n = samplers.len().min(COL);
        if !matches!(samplers.first(), Some(PathSampler::Sobol(_))) {
            return;
        }
        for (j, s) in samplers[..n].iter().enumerate() {
            if let PathSampler::Sobol(s) = s {
                (self.index_rev[j], self.key[j], self.first[j]) = s.position();
            }
        }
        self.draw_on(LaneIsa::best(), n);
    }

    /// The kernel compiled for `isa`, over rows `0..n`.
    fn draw_on(&mut self, isa: LaneIsa, n: usize) {
        run_on(
            isa,
            #[inline(always)]
            |step| self.draw_rows(n.next_multiple_of(step).min(COL)),
        );
    }

    /// For each row below `n` and each k < [`AHEAD`]: [`sobol_draw`] of request `first + k`
    /// into the columns (integer and float lane operations only, no branch: the loop
    /// vectorises; rows past the wave's are computed from stale positions and never read).
    #[inline(always)]
    fn draw_rows(&mut self, n: usize) {
        for k in 0..AHEAD {
            for j in 0..n {
                let request = self.first[j].wrapping_add(k as u32);
                let d = sobol_draw(self.index_rev[j], self.key[j], request);
                self.x[k][j] = d.point.x;
                self.y[k][j] = d.point.y;
                self.hash[k][j] = d.hash;
            }
        }
    }

    /// Request `first[row] + k`'s draw.
    #[inline(always)]
    fn get(&self, k: usize, row: usize) -> SobolDraw {
        SobolDraw {
            point: Vec2::new(self.x[k][row], self.y[k][row]),
            hash: self.hash[k][row],
        }
    }
}

/// Row `row`'s stream with its draws ahead: a [`Sampler`] that takes the drawn request when its
/// stream is at one, and draws from the stream itself otherwise (the same numbers either way).
pub struct AheadStream<'a> {
    /// The row's stream.
    pub inner: &'a mut PathSampler,
    /// The wave's draws ahead, filled this bounce.
    pub ahead: &'a DrawsAhead,
    /// The row.
    pub row: usize,
}

impl AheadStream<'_> {
    /// The next request's draw if it was drawn ahead (the stream then moves past it).
    #[inline(always)]
    fn take(&mut self) -> Option<SobolDraw> {
        let PathSampler::Sobol(s) = &mut *self.inner else {
            return None;
        };
        let k = s.position().2.wrapping_sub(self.ahead.first[self.row]) as usize;
        (k < AHEAD).then(|| s.take(self.ahead.get(k, self.row)))
    }
}

impl Sampler for AheadStream<'_> {
    #[inline]
    fn next_1d(&mut self) -> f32 {
        match self.take() {
            Some(d) => d.d1(),
            None => self.inner.next_1d(),
        }
    }

    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        match self.take() {
            Some(d) => d.d2(),
            None => self.inner.next_2d(),
        }
    }

    #[inline]
    fn next_f64(&mut self) -> f64 {
        match self.take() {
            Some(d) => d.f64(),
            None => self.inner.next_f64(),
        }
    }

    #[inline]
    fn next_2d_f64(&mut self) -> (f64, f64) {
        match self.take() {
            Some(d) => d.d2_f64(),
            None => self.inner.next_2d_f64(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::wavefront::lane_columns::isa_testable;

    /// Rows of Sobol streams at different positions: the first `skip[j]` requests of row j
    /// already drawn.
    fn rows(n: usize) -> Vec<PathSampler> {
        (0..n)
            .map(|j| {
                let mut s = PathSampler::new(true, 3 * j as u64, j as u64 % 7, 11);
                for _ in 0..j % 5 {
                    s.next_1d();
                }
                s
            })
            .collect()
    }

    /// Every kind of draw through the stream with draws ahead, past them too, against the
    /// stream alone.
    #[test]
    fn a_stream_with_draws_ahead_draws_what_the_stream_draws() {
        let mut samplers = rows(100);
        let mut ahead = DrawsAhead::default();
        ahead.fill(&samplers);
        let mut plain = samplers.clone();
        for (row, (s, p)) in samplers.iter_mut().zip(&mut plain).enumerate() {
            let mut a = AheadStream {
                inner: s,
                ahead: &ahead,
                row,
            };
            assert_eq!(a.next_2d_f64(), p.next_2d_f64(), "row {row}");
            assert_eq!(a.next_2d(), p.next_2d());
            assert_eq!(a.next_f64(), p.next_f64());
            assert_eq!(a.next_1d(), p.next_1d());
            // Past the draws ahead.
            assert_eq!(a.next_2d(), p.next_2d());
        }
        // Negative control: draws ahead of other streams at the same positions (another
        // seed) are what a stream takes, so the numbers differ: the stream reads its draws
        // ahead rather than drawing everything itself.
        let others: Vec<PathSampler> = (0..100)
            .map(|j| {
                let mut s = PathSampler::new(true, 3 * j as u64, j as u64 % 7, 12);
                for _ in 0..j % 5 {
                    s.next_1d();
                }
                s
            })
            .collect();
        ahead.fill(&others);
        let mut s = rows(100)[3].clone();
        let mut a = AheadStream {
            inner: &mut s,
            ahead: &ahead,
            row: 3,
        };
        assert_ne!(a.next_2d(), rows(100)[3].next_2d());
    }

    #[test]
    fn the_avx2_and_avx512_builds_draw_the_baselines_bits() {
        let samplers = rows(COL);
        for isa in [LaneIsa::Avx2, LaneIsa::Avx512] {
            if !isa_testable(isa) {
                continue;
            }
            let (mut a, mut b) = (DrawsAhead::default(), DrawsAhead::default());
            a.fill(&samplers);
            b.fill(&samplers);
            a.draw_on(isa, COL);
            b.draw_rows(COL);
            for k in 0..AHEAD {
                assert_eq!(a.hash[k], b.hash[k]);
                for j in 0..COL {
                    assert_eq!(a.x[k][j].to_bits(), b.x[k][j].to_bits(), "{isa:?}");
                    assert_eq!(a.y[k][j].to_bits(), b.y[k][j].to_bits(), "{isa:?}");
                }
            }
        }
    }
}
