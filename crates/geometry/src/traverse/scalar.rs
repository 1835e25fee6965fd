//! The portable node test: the eight children one after another.

use obvhs::cwbvh::node::CwBvhNode;

use super::frame::{max_ps, min_ps, planes};
use super::{NodeFrame, NodeRay, NodeTest, expand_hits};

/// The portable kernel; available everywhere.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar;

impl NodeTest for Scalar {
    #[inline(always)]
    fn hits(self, node: &CwBvhNode, ray: &NodeRay, tmax: f32) -> u32 {
        let frame = NodeFrame::new(node, ray);
        expand_hits(node, hit8(node, &frame, ray, tmax), ray.oct_inv)
    }
}

/// Bit `i` is set when child slot `i`'s box overlaps `[tmin, tmax]` (empty slots may be set;
/// [`expand_hits`] drops them). Slab test per child: entry `max(tx, ty, tz, tmin)` against exit `min(tx, ty, tz, tmax)`,
/// evaluated as `q * scale + offset` (a multiply, then an add: no fused multiply-add, to match
/// the AVX2 kernel bit for bit).
#[inline(always)]
fn hit8(node: &CwBvhNode, f: &NodeFrame, ray: &NodeRay, tmax: f32) -> u32 {
    let (near, far) = planes(node, ray);
    let mut mask = 0;
    for i in 0..8 {
        let t = |q: &[&[u8; 8]; 3], off: &[f32; 3], k: usize| q[k][i] as f32 * f.scale[k] + off[k];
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
