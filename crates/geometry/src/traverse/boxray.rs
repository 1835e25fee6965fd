//! [`BoxRay`]: the per-ray constants of the child box test, shared by every kernel so that all
//! kernels compute bit-identical plane distances.

use glam::Vec3A;

use super::ray_columns::{RayColumns, TILE, filled_slots};
use crate::Ray;

/// After the direction is scaled so its largest component is in `[1, 2)`, components smaller
/// than this are replaced by it (keeping the sign) before taking the reciprocal, as Embree does:
/// the box test then never sees an infinity, and `0 * inf = NaN` cannot occur. The ray so tilted
/// differs from the true one by less than `1e-18` per unit of distance travelled.
const MIN_DIRECTION: f32 = 1e-18;

/// Relative widening of every box interval: the entry distance `e` becomes `e - |e| * SLACK`
/// and the exit distance `x` becomes `x + |x| * SLACK`. It bounds, with margin, the relative
/// rounding of each plane distance (the reciprocal direction and the fused multiply-add: about
/// 1 ulp; the origin term's rounding is absorbed by the per-ray shifts, see [`BoxRay`]) and of
/// the distances the watertight triangle test reports (a few ulp), so a box is never missed by
/// a ray that hits a triangle inside it. This is the conservative traversal that watertightness
/// needs (Woop et al. 2013, section 5; Ize 2013, "Robust BVH Ray Traversal").
pub(crate) const SLACK: f32 = 16.0 * f32::EPSILON;

/// The ray as the box test needs it.
///
/// The box test works on the ray `origin + t' * direction * s` with `s` a power of two that
/// brings the largest direction component into `[1, 2)`, so `t' = t / s = t * t_scale`: tiny and
/// huge directions are exact multiples of a well-scaled one.
///
/// A plane at coordinate `b` on axis `k` is crossed at `t = (b - o) * inv`; the kernels compute
/// it with one fused multiply-add, `b * inv + shift`, where the per-ray `shift` stands for
/// `-o * inv`. Rounding `o * inv` makes an absolute error of up to half an ulp of `o * inv`,
/// which can be large next to `t` when the origin is far from the planes, so the near-plane
/// shift is moved down and the far-plane shift up by `2 * EPSILON * |o * inv|` (four times that
/// rounding bound): every computed near distance is then at most, and every far distance at
/// least, the distance for the exact `o * inv`, up to the relative error [`SLACK`] covers.
///
/// Invariants: `inv` is finite with no zero component; `inv[k]` is the reciprocal of the
/// scaled direction component, clamped to `|d| >= MIN_DIRECTION`; `near_shift` and `far_shift`
/// are finite (when `o * inv` overflows they are `-f32::MAX` and `f32::MAX`: that axis then never
/// culls); `sign` is the scaled direction's sign mask (bit `k` for axis `k`, so below 8), whose
/// [`BoxRay::offsets`] are the byte offsets in `Node8` of the `Node8::bounds` rows of the near
/// planes (x, y, z) then the far planes, `32 * row` with each row below 6 (see
/// [`BoxRay::rows`]); `tmin` is already multiplied by `t_scale`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxRay {
    pub inv: [f32; 3],
    pub near_shift: [f32; 3],
    pub far_shift: [f32; 3],
    pub sign: usize,
    pub tmin: f32,
    pub t_scale: f32,
}

impl BoxRay {
    /// Precomputes the box-test constants of a valid ray.
    ///
    /// Computed three lanes at a time (glam's `Vec3A`, SSE on x86-64): every operation is a
    /// lane-wise IEEE operation, so the values are those of the same expressions per axis.
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        let direction = Vec3A::from(ray.direction);
        // s = 2^(127 - biased exponent of the largest component), kept within 2^±126 so that it
        // and its reciprocal are normal floats (exact powers of two, no rounding).
        let largest = direction.abs().max_element();
        let exponent = ((largest.to_bits() >> 23) as i32).clamp(1, 253);
        let s = f32::from_bits(((254 - exponent) as u32) << 23);
        // 1 / s = 2^(exponent - 127), also normal: exact, without a division.
        let t_scale = f32::from_bits((exponent as u32) << 23);
        let d = direction * s;
        let min = Vec3A::splat(MIN_DIRECTION);
        let inv = Vec3A::ONE / Vec3A::select(d.abs().cmplt(min), min.copysign(d), d);
        let oinv = Vec3A::from(ray.origin) * inv;
        let margin = (2.0 * f32::EPSILON) * oinv.abs();
        let (near, far) = (-(oinv + margin), -(oinv - margin));
        let finite = near.is_finite_mask() & far.is_finite_mask();
        let near_shift = Vec3A::select(finite, near, Vec3A::splat(-f32::MAX));
        let far_shift = Vec3A::select(finite, far, Vec3A::splat(f32::MAX));
        // The sign bit, not `< 0`: a -0 component is clamped to -MIN_DIRECTION above, and the
        // plane order must agree with that sign.
        let negative = d.is_negative_bitmask() as usize & 7;
        Self {
            inv: inv.to_array(),
            near_shift: near_shift.to_array(),
            far_shift: far_shift.to_array(),
            sign: negative,
            tmin: ray.tmin * t_scale,
            t_scale,
        }
    }

    /// [`BoxRay::sign`]'s row of [`OFFSETS`]: the byte offsets in `Node8` of the near-plane
    /// rows (x, y, z) then the far-plane rows. Read from the static table rather than copied
    /// into every ray's constants (a tile's rays are set up from columns, and the copy of six
    /// words per ray is work the table avoids).
    #[inline(always)]
    pub fn offsets(&self) -> &'static [usize; 6] {
        &OFFSETS[self.sign & 7]
    }

    /// The `Node8::bounds` rows of the near planes (x, y, z) then the far planes: with `n` the
    /// sign bit (0 or 1) of the scaled direction's component `k`, the near plane is row
    /// `2k + n` and the far plane `2k + 1 - n`.
    #[inline(always)]
    pub fn rows(&self) -> [usize; 6] {
        self.offsets().map(|o| o / ROW_BYTES)
    }
}

/// The size of one `Node8::bounds` row: eight f32s.
const ROW_BYTES: usize = 32;

/// [`BoxRay::offsets`] for each direction sign mask (bit `k` set when component `k` is
/// negative), tabulated once instead of derived bit by bit for every ray, and in bytes so that
/// the vector kernel adds them to the node's address as they are.
const OFFSETS: [[usize; 6]; 8] = {
    let mut table = [[0; 6]; 8];
    let mut m = 0;
    while m < 8 {
        let mut k = 0;
        while k < 3 {
            let n = (m >> k) & 1;
            table[m][k] = (2 * k + n) * ROW_BYTES;
            table[m][3 + k] = (2 * k + 1 - n) * ROW_BYTES;
            k += 1;
        }
        m += 1;
    }
    table
};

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

/// [`BoxRay`]s of a whole tile of rays as columns: the same expressions as [`BoxRay::new`], lane
/// by lane, computed for all [`TILE`] rays in one loop that the compiler vectorises (eight rays
/// per AVX2 operation instead of three lanes of one ray), so that each ray's walk starts with
/// loads only. Every operation is a lane-wise IEEE operation or a bit operation, in the order
/// of [`BoxRay::new`], so [`BoxColumns::get`] returns exactly `BoxRay::new`'s bits for every
/// valid ray (tested). Entries of invalid rays, and of slots past the tile's length, hold
/// unspecified values.
pub(crate) struct BoxColumns {
    inv: [[f32; TILE]; 3],
    near: [[f32; TILE]; 3],
    far: [[f32; TILE]; 3],
    tmin: [f32; TILE],
    t_scale: [f32; TILE],
    /// The direction's sign mask (bit `k` for axis `k`), the index into [`OFFSETS`].
    sign: [u32; TILE],
    /// 1 when the ray is valid ([`Ray::is_valid`]), else 0.
    valid: [u32; TILE],
}

impl BoxColumns {
    /// Zeroed columns, to be [`BoxColumns::fill`]ed (a buffer reused from tile to tile, so
    /// its 3 KiB are zeroed once, not per tile).
    pub fn new() -> Self {
        Self {
            inv: [[0.0; TILE]; 3],
            near: [[0.0; TILE]; 3],
            far: [[0.0; TILE]; 3],
            tmin: [0.0; TILE],
            t_scale: [0.0; TILE],
            sign: [0; TILE],
            valid: [0; TILE],
        }
    }

    /// The columns of the first [`filled_slots`]`(len)` slots of the rays `origin`,
    /// `direction`, `tmin`, `tmax` (the slots from `len` up to a whole vector hold unspecified
    /// values: harmless, plain float arithmetic).
    #[inline(always)]
    pub fn fill(&mut self, rays: &RayColumns, len: usize) {
        let c = self;
        let (o, d) = (&rays.origin, &rays.direction);
        let tile = rays;
        for j in (0..filled_slots(len)).map(|j| j % TILE) {
            let (dx, dy, dz) = (d[0][j], d[1][j], d[2][j]);
            // The same largest component as `max_element` for a valid ray (non-negative
            // finite values: the maximum does not depend on the order).
            let largest = max_ps(max_ps(dx.abs(), dy.abs()), dz.abs());
            let exponent = (largest.to_bits() >> 23).clamp(1, 253);
            let s = f32::from_bits((254 - exponent) << 23);
            let t_scale = f32::from_bits(exponent << 23);
            let mut sign = 0;
            for k in 0..3 {
                let dk = d[k][j] * s;
                let clamped = if dk.abs() < MIN_DIRECTION {
                    MIN_DIRECTION.copysign(dk)
                } else {
                    dk
                };
                let inv = 1.0 / clamped;
                let oinv = o[k][j] * inv;
                let margin = (2.0 * f32::EPSILON) * oinv.abs();
                let (near, far) = (-(oinv + margin), -(oinv - margin));
                let finite = near.is_finite() & far.is_finite();
                c.inv[k][j] = inv;
                c.near[k][j] = if finite { near } else { -f32::MAX };
                c.far[k][j] = if finite { far } else { f32::MAX };
                sign |= (dk.to_bits() >> 31) << k;
            }
            c.sign[j] = sign;
            c.t_scale[j] = t_scale;
            c.tmin[j] = tile.tmin[j] * t_scale;
            let finite = o[0][j].is_finite()
                & o[1][j].is_finite()
                & o[2][j].is_finite()
                & dx.is_finite()
                & dy.is_finite()
                & dz.is_finite();
            let nonzero = (dx != 0.0) | (dy != 0.0) | (dz != 0.0);
            c.valid[j] = (finite & nonzero & (tile.tmin[j] <= tile.tmax[j])) as u32;
        }
    }

    /// Whether ray `j` is valid ([`Ray::is_valid`]).
    #[inline(always)]
    pub fn valid(&self, j: usize) -> bool {
        self.valid[j] != 0
    }

    /// Ray `j`'s [`BoxRay`]: `BoxRay::new`'s bits if the ray is valid.
    #[inline(always)]
    pub fn get(&self, j: usize) -> BoxRay {
        let col = |c: &[[f32; TILE]; 3]| [c[0][j], c[1][j], c[2][j]];
        BoxRay {
            inv: col(&self.inv),
            near_shift: col(&self.near),
            far_shift: col(&self.far),
            sign: self.sign[j] as usize & 7,
            tmin: self.tmin[j],
            t_scale: self.t_scale[j],
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::testing::Rng;

    fn bits(b: &BoxRay) -> Vec<u32> {
        let f = b.inv.iter().chain(&b.near_shift).chain(&b.far_shift);
        let mut v: Vec<u32> = f.map(|x| x.to_bits()).collect();
        v.extend(b.offsets().iter().map(|&o| o as u32));
        v.extend([b.tmin.to_bits(), b.t_scale.to_bits()]);
        v
    }

    /// The columns give `BoxRay::new`'s bits for valid rays, and the same validity as
    /// `Ray::is_valid`, over random rays and the edge cases of the scaling and clamping
    /// (tiny, huge, zero and negative-zero components, overflowing origin terms, NaN, inf).
    #[test]
    fn columns_match_box_ray_new() {
        let mut rng = Rng::new(5);
        let special = [
            0.0,
            -0.0,
            1e-30,
            -1e-30,
            1e-45,
            3e38,
            -3e38,
            1.0,
            -2.0,
            f32::NAN,
            f32::INFINITY,
        ];
        let pick = |rng: &mut Rng| {
            if rng.range(0.0, 1.0) < 0.3 {
                special[(rng.range(0.0, special.len() as f32) as usize).min(special.len() - 1)]
            } else {
                rng.range(-1.0, 1.0) * 10f32.powf(rng.range(-20.0, 20.0))
            }
        };
        let (mut valid, mut invalid) = (0, 0);
        for _ in 0..200 {
            let mut tile = RayColumns::new();
            let rays: Vec<Ray> = (0..TILE)
                .map(|_| {
                    let o = Vec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng));
                    let d = Vec3::new(pick(&mut rng), pick(&mut rng), pick(&mut rng));
                    Ray::with_interval(o, d, rng.range(-1.0, 1.0), rng.range(-0.5, 5.0))
                })
                .collect();
            for (j, r) in rays.iter().enumerate() {
                tile.set(j, r);
            }
            let mut c = BoxColumns::new();
            c.fill(&tile, TILE);
            for (j, r) in rays.iter().enumerate() {
                assert_eq!(c.valid(j), r.is_valid(), "{r:?}");
                if r.is_valid() {
                    valid += 1;
                    assert_eq!(bits(&c.get(j)), bits(&BoxRay::new(r)), "{r:?}");
                } else {
                    invalid += 1;
                }
            }
        }
        assert!(
            valid > 2000 && invalid > 2000,
            "{valid} valid, {invalid} invalid"
        );
    }
}
