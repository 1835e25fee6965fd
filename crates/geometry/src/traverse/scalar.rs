//! The portable node test: the eight children one after another.

use obvhs::cwbvh::node::CwBvhNode;

use super::frame::{max_ps, min_ps, planes};
use super::{NodeFrame, NodeRay, NodeTest};

/// The portable kernel; available everywhere.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar;

impl NodeTest for Scalar {
    /// Slab test per child: entry `max(tx, ty, tz, tmin)` against exit `min(tx, ty, tz, tmax)`,
    /// evaluated as `q * scale + offset` (a multiply, then an add: no fused multiply-add, to match
    /// the AVX2 kernel bit for bit).
    #[inline(always)]
    fn hit8(self, node: &CwBvhNode, f: &NodeFrame, ray: &NodeRay, tmax: f32) -> u32 {
        let (near, far) = planes(node, ray);
        let mut mask = 0;
        for i in 0..8 {
            let t =
                |q: &[&[u8; 8]; 3], off: &[f32; 3], k: usize| q[k][i] as f32 * f.scale[k] + off[k];
            let entry = max_ps(
                max_ps(
                    max_ps(t(&near, &f.near, 0), t(&near, &f.near, 1)),
                    t(&near, &f.near, 2),
                ),
                ray.tmin,
            );
            let exit = min_ps(
                min_ps(
                    min_ps(t(&far, &f.far, 0), t(&far, &f.far, 1)),
                    t(&far, &f.far, 2),
                ),
                tmax,
            );
            mask |= ((entry <= exit) as u32) << i;
        }
        mask
    }
}
