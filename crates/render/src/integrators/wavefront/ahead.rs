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
use std::ops::Range;

/// Requests drawn ahead per path: a diffuse vertex's light pick, light point, direction and
/// roulette number.
pub const AHEAD: usize = 4;

/// The draws ahead of the wave's rows, as columns (row `j` in entry `j` of each).
///
/// Invariant: entries `x[k][j]`, `y[k][j]` and `hash[k][j]` hold the draw of request
/// `first[j] + k` of the Sobol stream at sample `index_rev[j]` keyed `key[j]`, for every k
/// below `count[j]` ([`sobol_draw`]). [`AheadStream`] takes one only when its stream is at
/// that very position, so stale rows (other paths, or streams moved on) are never misread.
#[derive(Clone)]
pub struct DrawsAhead {
    index_rev: [u32; COL],
    key: [u64; COL],
    first: [u32; COL],
    count: [u32; COL],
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
            count: [0; COL],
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
    /// Draws the next `count` (at most [`AHEAD`]) requests of each stream of `samplers[rows]`
    /// (rows below [`COL`]) into its row, if the streams are Sobol (a wave's are all of one
    /// kind); independent streams have no draws ahead.
    pub fn fill(&mut self, samplers: &[PathSampler], rows: Range<usize>, count: usize) {
        let rows = rows.start..rows.end.min(samplers.len()).min(COL);
        let count = count.min(AHEAD);
        if rows.is_empty() || !matches!(samplers[rows.start], PathSampler::Sobol(_)) {
            return;
        }
        for j in rows.clone() {
            if let PathSampler::Sobol(s) = &samplers[j] {
                (self.index_rev[j], self.key[j], self.first[j]) = s.position();
                self.count[j] = count as u32;
            }
        }
        self.draw_on(LaneIsa::best(), rows, count);
    }

    /// The kernel compiled for `isa`, over `rows` (and the stale rows up to the vector step
    /// past them) and requests `0..count`.
    fn draw_on(&mut self, isa: LaneIsa, rows: Range<usize>, count: usize) {
        run_on(
            isa,
            #[inline(always)]
            |step| {
                let end = (rows.start + rows.len().next_multiple_of(step)).min(COL);
                self.draw_rows(rows.start..end, count)
            },
        );
    }

    /// For each row of `rows` and each k < `count`: [`sobol_draw`] of request `first + k` into
    /// the columns (integer and float lane operations only, no branch: the loop vectorises;
    /// stale rows are computed too and never read).
    #[inline(always)]
    fn draw_rows(&mut self, rows: Range<usize>, count: usize) {
        for k in 0..count.min(AHEAD) {
            for j in rows.clone() {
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
        let (a, row) = (self.ahead, self.row);
        let (index_rev, key, request) = s.position();
        let k = request.wrapping_sub(a.first[row]);
        let drawn = (k < a.count[row]) & (key == a.key[row]) & (index_rev == a.index_rev[row]);
        drawn.then(|| s.take(a.get(k as usize, row)))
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
        ahead.fill(&samplers, 0..100, AHEAD);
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
        // Controls: a stream takes its row's draws ahead (a marked entry comes out), and
        // only at its own position (a stream of another seed, or one moved on, does not).
        let mut fresh = rows(100);
        ahead.fill(&fresh, 0..100, AHEAD);
        ahead.x[0][3] = 0.125;
        let mut other = PathSampler::new(true, 9, 3, 12);
        for _ in 0..3 {
            other.next_1d();
        }
        let mut moved = fresh[3].clone();
        moved.next_1d();
        let draw = |s: &mut PathSampler| {
            AheadStream {
                inner: s,
                ahead: &ahead,
                row: 3,
            }
            .next_1d()
        };
        assert_eq!(draw(&mut fresh[3]), 0.125);
        assert_ne!(draw(&mut other), 0.125);
        assert_ne!(draw(&mut moved), 0.125);
    }

    #[test]
    fn the_avx2_and_avx512_builds_draw_the_baselines_bits() {
        let samplers = rows(COL);
        for isa in [LaneIsa::Avx2, LaneIsa::Avx512] {
            if !isa_testable(isa) {
                continue;
            }
            let (mut a, mut b) = (DrawsAhead::default(), DrawsAhead::default());
            a.fill(&samplers, 0..COL, AHEAD);
            b.fill(&samplers, 0..COL, AHEAD);
            a.draw_on(isa, 0..COL, AHEAD);
            b.draw_rows(0..COL, AHEAD);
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
