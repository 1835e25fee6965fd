//! The portable node test: the eight children one after another.

use super::boxray::{SLACK, max_ps, min_ps};
use super::{BoxRay, NodeTest};
use crate::node::Node8;

/// The portable kernel; available everywhere.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar;

impl NodeTest for Scalar {
    /// Slab test per child: plane distances `b * inv + shift` (one fused multiply-add, see
    /// [`BoxRay`]), entry `max(max(tx, ty), max(tz, tmin))` and exit `min(min(tx, ty),
    /// min(tz, tmax))` over the near and far planes, both widened by [`SLACK`] with a fused
    /// multiply-add (or, with `NONNEG`, the single multiply that gives the same bits). `mul_add`
    /// rounds once, like the AVX2 kernel's FMA instructions, so the results are bit-identical
    /// (without hardware FMA it is computed in software, slowly).
    #[inline(always)]
    fn hits<const NONNEG: bool>(
        self,
        node: &Node8,
        ray: &BoxRay,
        tmax: f32,
        dist: &mut [f32; 8],
    ) -> u32 {
        let rows = ray.rows();
        let mut mask = 0;
        for (i, d) in dist.iter_mut().enumerate() {
            let near = |k: usize| node.bounds[rows[k]][i].mul_add(ray.inv[k], ray.near_shift[k]);
            let far = |k: usize| node.bounds[rows[3 + k]][i].mul_add(ray.inv[k], ray.far_shift[k]);
            let entry = max_ps(max_ps(near(0), near(1)), max_ps(near(2), ray.tmin));
            let exit = min_ps(min_ps(far(0), far(1)), min_ps(far(2), tmax));
            let (entry, exit) = if NONNEG {
                // `tmin >= 0`: the same bits with one multiply each (see `NodeTest::hits`).
                (entry * (1.0 - SLACK), exit * (1.0 + SLACK))
            } else {
                (
                    (-entry.abs()).mul_add(SLACK, entry),
                    exit.abs().mul_add(SLACK, exit),
                )
            };
            *d = entry;
            mask |= ((entry <= exit) as u32) << i;
        }
        mask
    }
}
