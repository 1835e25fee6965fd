//! Ray origins that do not re-hit their own surface, from a conservative bound on the hit
//! point's rounding error: pbrt-v4 (Pharr, Jakob, Humphreys), §6.8.5 "Bounding intersection
//! point error" and §6.8.6 "Robust spawned ray origins".
//!
//! A surface point reconstructed from barycentrics, p = b0·p0 + b1·p1 + b2·p2, lies within
//! `p_error` (per coordinate, absolute) of the triangle's plane, with
//! p_error = γ(7) · (|b0·p0| + |b1·p1| + |b2·p2|) (pbrt-v4 eq. 6.20; γn = nε / (1 − nε) with
//! ε = 2⁻²⁴, Higham 2002). Moving p along the unit geometric normal n by
//! d = |n|·p_error, then one more float away from the surface in each coordinate, puts the new
//! origin strictly on n's side of the plane, so the ray cannot re-hit its own triangle. The
//! offset scales with the point's actual error: ~4·10⁻⁷ of the coordinates' magnitude (a few
//! ulps), where a fixed 256-ulp offset (Wächter and Binder 2019) moves a point at 10⁵ by 2 units.

use glam::Vec3;

use crate::Ray;

/// How far short of its target a [`shadow_ray`] stops, relative to the segment length.
pub const SHADOW_EPSILON: f32 = 1e-5;

/// γn = nε / (1 − nε) with ε = 2⁻²⁴ (half an f32 ulp at 1): the relative error bound of n
/// chained f32 roundings (Higham 2002, Lemma 3.1; pbrt-v4 §6.8.1).
pub const fn gamma(n: u32) -> f32 {
    let n_epsilon = n as f32 * (f32::EPSILON * 0.5);
    n_epsilon / (1.0 - n_epsilon)
}

/// The point at barycentrics (u, v) of the triangle `corners` (weights 1 − u − v, u, v) and the
/// error bound a ray spawned there must clear, per coordinate (absolute, world units):
/// - γ(7) · Σ|bi·pi|, the reconstruction's rounding error (pbrt-v4 §6.8.5, eq. 6.20), plus
/// - the watertight triangle test's own error in t, which Radiant's test does not reject the way
///   pbrt-v4's does (pbrt-v4 §6.8.4 requires t > δt). Bounding pbrt's δt for a ray that starts
///   on the triangle (every corner within the longest edge L of the origin, and a reported hit
///   inside the triangle, so each edge function is at most the determinant
///   det ≥ 2A·|n·d|) gives δt·|n·d| ≤ ε·(18·L + 66·L³ / A): a point nearer the plane than that
///   can see its own triangle again. The term is added to every coordinate (so |n|·bound grows
///   by at least it). For an equilateral triangle it is about 10⁻⁵·L; it grows for slivers.
///
/// Degenerate triangles (A = 0) are never hit, so no ray spawns from them; their second term is
/// 0 rather than infinite.
#[inline]
pub fn barycentric_point(corners: [Vec3; 3], u: f32, v: f32) -> (Vec3, Vec3) {
    let [p0, p1, p2] = corners;
    let b0 = 1.0 - u - v;
    let p = b0 * p0 + u * p1 + v * p2;
    let magnitude = (b0 * p0).abs() + (u * p1).abs() + (v * p2).abs();
    let reconstruction = gamma(7) * magnitude;
    (
        p,
        reconstruction + Vec3::splat(triangle_test_error(corners)),
    )
}

/// ε · (18·L + 66·L³ / A), the bound on how near its own plane a ray origin on the triangle
/// still lets the watertight test report the triangle (see [`barycentric_point`]); L is the
/// longest edge and A the area, in f32 (their own rounding is far inside the factors). Zero for
/// a degenerate triangle.
#[inline]
pub fn triangle_test_error(corners: [Vec3; 3]) -> f32 {
    let [p0, p1, p2] = corners;
    let (e0, e1, e2) = (p1 - p0, p2 - p1, p0 - p2);
    let longest = e0.length().max(e1.length()).max(e2.length());
    let area = 0.5 * e0.cross(-e2).length();
    if !(area > 0.0) {
        return 0.0;
    }
    let epsilon = 0.5 * f32::EPSILON;
    epsilon * (18.0 * longest + 66.0 * longest * (longest / area) * longest)
}

/// The error bound assumed for a point given without one: γ(7) · |p| per coordinate. It equals
/// [`barycentric_point`]'s bound whenever the three corners share the sign of each coordinate
/// (then Σ|bi·pi| = |Σ bi·pi|), and underestimates it for a large triangle whose coordinate
/// changes sign near p; use [`offset_ray_origin_with_error`] where the bound is known.
#[inline(always)]
pub fn assumed_error(p: Vec3) -> Vec3 {
    gamma(7) * p.abs()
}

/// Moves the surface point `p`, within `p_error` (absolute, per coordinate) of its surface, off
/// that surface along the unit geometric normal `n`: by d = |n|·p_error along n, then to the
/// next float away from the surface in each coordinate n has a component in (pbrt-v4 §6.8.6,
/// `OffsetRayOrigin`; rounding by n's sign rather than the offset's also moves a point whose
/// bound is 0, so the origin is never exactly on the plane, where the t ≥ 0 test would accept
/// t = 0).
///
/// `n` is the unit geometric normal on the side the new ray leaves through (flip it for rays
/// going below the surface). `p`, `p_error` and `n` must be finite.
///
/// Selects, no branches, and always inlined: the wavefront integrator's lane kernels call it
/// inside loops the compiler vectorises.
#[inline(always)]
pub fn offset_ray_origin_with_error(p: Vec3, p_error: Vec3, n: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let offset = d * n;
    let moved = p + offset;
    let away = |q: f32, direction: f32| {
        if direction > 0.0 {
            next_float_up(q)
        } else if direction < 0.0 {
            next_float_down(q)
        } else {
            q
        }
    };
    Vec3::new(away(moved.x, n.x), away(moved.y, n.y), away(moved.z, n.z))
}

/// The next float towards +∞: [`f32::next_up`] (IEEE 754 `nextUp`) on the bits, with selects
/// instead of branches so that a loop calling it vectorises. NaN and +∞ are kept, ±0 steps to
/// the smallest positive subnormal, −(smallest subnormal) to −0, f32::MAX to +∞.
#[inline(always)]
pub fn next_float_up(x: f32) -> f32 {
    let bits = x.to_bits();
    let abs = bits & 0x7fff_ffff;
    let stepped = if abs == 0 {
        1
    } else if bits == abs {
        bits.wrapping_add(1)
    } else {
        bits.wrapping_sub(1)
    };
    let keep = x.is_nan() | (bits == f32::INFINITY.to_bits());
    f32::from_bits(if keep { bits } else { stepped })
}

/// The next float towards −∞: [`f32::next_down`] (IEEE 754 `nextDown`), branch-free as
/// [`next_float_up`]. NaN and −∞ are kept, ±0 steps to minus the smallest subnormal.
#[inline(always)]
pub fn next_float_down(x: f32) -> f32 {
    let bits = x.to_bits();
    let abs = bits & 0x7fff_ffff;
    let stepped = if abs == 0 {
        0x8000_0001
    } else if bits == abs {
        bits.wrapping_sub(1)
    } else {
        bits.wrapping_add(1)
    };
    let keep = x.is_nan() | (bits == f32::NEG_INFINITY.to_bits());
    f32::from_bits(if keep { bits } else { stepped })
}

/// `n`, or `−n` when it faces away from `towards` (n·towards < 0; a zero or NaN dot product
/// keeps `n`): a normal turned to the side a ray towards `towards` leaves through. A select,
/// always inlined (the lane kernels call it).
#[inline(always)]
pub fn facing(n: Vec3, towards: Vec3) -> Vec3 {
    let away = n.dot(towards) < 0.0;
    Vec3::new(
        if away { -n.x } else { n.x },
        if away { -n.y } else { n.y },
        if away { -n.z } else { n.z },
    )
}

/// [`offset_ray_origin_with_error`] with the error bound [`assumed_error`] of `p`, for points
/// whose bound is not known.
#[inline]
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    offset_ray_origin_with_error(p, assumed_error(p), n)
}

/// The ray that tests visibility between the surface points `from` (geometric normal `n_from`)
/// and `to` (geometric normal `n_to`), each with the error bound [`assumed_error`]; see
/// [`shadow_ray_with_error`].
pub fn shadow_ray(from: Vec3, n_from: Vec3, to: Vec3, n_to: Vec3) -> Ray {
    shadow_ray_with_error(
        from,
        assumed_error(from),
        n_from,
        to,
        assumed_error(to),
        n_to,
    )
}

/// The ray that tests visibility between the surface points `from` (error bound `from_error`,
/// geometric normal `n_from`) and `to` (`to_error`, `n_to`).
///
/// Both end points are moved off their surfaces with [`offset_ray_origin_with_error`], each
/// normal flipped to face the other end (the target's towards the already offset origin); the
/// ray's direction is the unnormalised segment and it stops at `t = 1 - SHADOW_EPSILON`, just
/// short of the target. Normals need not be oriented.
///
/// Branch-free and always inlined: the wavefront's light-sample kernel calls it per lane.
#[inline(always)]
pub fn shadow_ray_with_error(
    from: Vec3,
    from_error: Vec3,
    n_from: Vec3,
    to: Vec3,
    to_error: Vec3,
    n_to: Vec3,
) -> Ray {
    let d = to - from;
    let origin = offset_ray_origin_with_error(from, from_error, facing(n_from, d));
    // The side is taken towards the *offset* origin: when both points lie in one plane, `d . n`
    // is only rounding noise and the offset decides, so both ends move to the same side.
    let target = offset_ray_origin_with_error(to, to_error, facing(n_to, origin - to));
    Ray::with_interval(origin, target - origin, 0.0, 1.0 - SHADOW_EPSILON)
}

#[cfg(test)]
mod tests;
