//! Per-ray and per-node constants of the child box test, shared by every kernel so that all
//! kernels compute bit-identical plane distances.

use std::mem::offset_of;

use obvhs::cwbvh::node::CwBvhNode;

use crate::Ray;

/// After the direction is scaled so its largest component is in `[1, 2)`, components smaller
/// than this are replaced by it (keeping the sign) before taking the reciprocal, as Embree does:
/// the box test then never sees an infinity, and `0 * inf = NaN` cannot occur. The ray so tilted
/// differs from the true one by less than `1e-18` per unit of distance travelled.
const MIN_DIRECTION: f32 = 1e-18;

/// Relative widening of every slab interval. It bounds, with margin, the rounding of the node
/// frame (about 3 ulp), of obvhs's f32 quantisation (1 ulp of the node extent) and of the sheared
/// vertex positions in the watertight triangle test (a few ulp), so a box is never missed by a
/// ray that hits a triangle inside it. This is the conservative traversal that watertightness
/// needs (Woop et al. 2013, section 5; Ize 2013, "Robust BVH Ray Traversal").
pub(crate) const SLACK: f32 = 16.0 * f32::EPSILON;

/// The ray as the box test needs it.
///
/// The box test works on the ray `origin + t' * direction * s` with `s` a power of two that
/// brings the largest direction component into `[1, 2)`, so `t' = t / s = t * t_scale`: tiny and
/// huge directions are exact multiples of a well-scaled one.
///
/// Invariants: all fields are finite except `t_scale * tmax` may be infinite; `inv[k]` is the
/// reciprocal of the scaled direction component, clamped to `|d| >= MIN_DIRECTION`; `tmin` is
/// already multiplied by `t_scale`; `negative[k]` is the sign bit of `direction[k]`; `oct_inv` is the CWBVH octant code
/// (bit 2 for +x, bit 1 for +y, bit 0 for +z).
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeRay {
    /// The origin; lane 3 is zero (for 4-wide loads).
    pub origin: [f32; 4],
    /// Reciprocal scaled direction; lane 3 is zero.
    pub inv: [f32; 4],
    pub negative: [bool; 3],
    /// Byte offsets in a [`CwBvhNode`] of the entry-plane arrays (x, y, z) then the exit-plane
    /// arrays, picked by ray sign: each is the offset of one of the six `child_min_*` /
    /// `child_max_*` fields.
    pub plane_offsets: [usize; 6],
    pub oct_inv: u32,
    pub tmin: f32,
    pub t_scale: f32,
}

impl NodeRay {
    /// Precomputes the box-test constants of a valid ray.
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        // s = 2^(127 - biased exponent of the largest component), kept within 2^±126 so that it
        // and its reciprocal are normal floats (exact powers of two, no rounding).
        let largest = ray.direction.abs().max_element();
        let exponent = ((largest.to_bits() >> 23) as i32).clamp(1, 253);
        let s = f32::from_bits(((254 - exponent) as u32) << 23);
        let d = (ray.direction * s).to_array();
        let inv = d.map(|c| {
            1.0 / if c.abs() < MIN_DIRECTION {
                MIN_DIRECTION.copysign(c)
            } else {
                c
            }
        });
        // The sign bit, not `< 0`: a -0 component is clamped to -MIN_DIRECTION above, and the plane
        // order must agree with that sign.
        let negative = d.map(f32::is_sign_negative);
        let oct_inv = (!negative[0] as u32) << 2 | (!negative[1] as u32) << 1 | !negative[2] as u32;
        let lo = [
            offset_of!(CwBvhNode, child_min_x),
            offset_of!(CwBvhNode, child_min_y),
            offset_of!(CwBvhNode, child_min_z),
        ];
        let hi = [
            offset_of!(CwBvhNode, child_max_x),
            offset_of!(CwBvhNode, child_max_y),
            offset_of!(CwBvhNode, child_max_z),
        ];
        let pick = |k: usize, entry: bool| if negative[k] == entry { hi[k] } else { lo[k] };
        let plane_offsets = [
            pick(0, true),
            pick(1, true),
            pick(2, true),
            pick(0, false),
            pick(1, false),
            pick(2, false),
        ];
        Self {
            plane_offsets,
            origin: ray.origin.extend(0.0).to_array(),
            inv: [inv[0], inv[1], inv[2], 0.0],
            negative,
            oct_inv,
            tmin: ray.tmin / s,
            t_scale: 1.0 / s,
        }
    }
}

/// One node's grid expressed in ray distance: the plane at grid coordinate `q` on axis `k` is
/// crossed at `t = q * scale[k] + near[k]` (for entry planes) or `q * scale[k] + far[k]` (for
/// exit planes), where `near` and `far` are the exact offset moved outward by [`SLACK`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeFrame {
    pub scale: [f32; 3],
    pub near: [f32; 3],
    pub far: [f32; 3],
}

impl NodeFrame {
    /// `scale = 2^e * inv`, `offset = (p - origin) * inv` (Ylitie et al. 2017, section 3.2).
    #[inline(always)]
    pub fn new(node: &CwBvhNode, ray: &NodeRay) -> Self {
        let mut frame = Self {
            scale: [0.0; 3],
            near: [0.0; 3],
            far: [0.0; 3],
        };
        for k in 0..3 {
            let extent = f32::from_bits((node.e[k] as u32) << 23);
            let scale = extent * ray.inv[k];
            let offset = (node.p[k] - ray.origin[k]) * ray.inv[k];
            let slack = (offset.abs() + 255.0 * scale.abs()) * SLACK;
            frame.scale[k] = scale;
            frame.near[k] = offset - slack;
            frame.far[k] = offset + slack;
        }
        frame
    }
}

/// The entry and exit plane bytes of the eight children on each axis, picked by ray sign.
#[inline(always)]
pub(crate) fn planes<'a>(
    node: &'a CwBvhNode,
    ray: &NodeRay,
) -> ([&'a [u8; 8]; 3], [&'a [u8; 8]; 3]) {
    let pick = |lo: &'a [u8; 8], hi: &'a [u8; 8], neg: bool| if neg { (hi, lo) } else { (lo, hi) };
    let (nx, fx) = pick(&node.child_min_x, &node.child_max_x, ray.negative[0]);
    let (ny, fy) = pick(&node.child_min_y, &node.child_max_y, ray.negative[1]);
    let (nz, fz) = pick(&node.child_min_z, &node.child_max_z, ray.negative[2]);
    ([nx, ny, nz], [fx, fy, fz])
}

/// `max` with the semantics of x86 `maxps`: `a` if `a > b`, else `b` (also when either is NaN).
#[inline(always)]
pub(crate) fn max_ps(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// `min` with the semantics of x86 `minps`: `a` if `a < b`, else `b`.
#[inline(always)]
pub(crate) fn min_ps(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}
