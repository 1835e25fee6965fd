//! Ray-origin offsets for SIMD lanes: [`radiant_geometry::offset_ray_origin_with_error`] and
//! the float steps it rounds with, written without branches so that the lane kernels
//! ([`super::light_lanes`], [`super::continue_lanes`]) vectorize; bit for bit the scalar results.

/// `n`, or `−n` when it faces away from `towards` (n·towards < 0).
#[inline(always)]
pub fn facing_lane(n: [f32; 3], towards: [f32; 3]) -> [f32; 3] {
    let away = n[0] * towards[0] + n[1] * towards[1] + n[2] * towards[2] < 0.0;
    n.map(|c| if away { -c } else { c })
}

/// [`radiant_geometry::offset_ray_origin_with_error`] without branches: p moved by
/// |n|·p_error along the unit normal n, then one float further in each coordinate n points in.
#[inline(always)]
pub fn offset_lane(p: [f32; 3], p_error: [f32; 3], n: [f32; 3]) -> [f32; 3] {
    let d = n[0].abs() * p_error[0] + n[1].abs() * p_error[1] + n[2].abs() * p_error[2];
    let mut out = [0.0; 3];
    for k in 0..3 {
        let moved = p[k] + d * n[k];
        out[k] = if n[k] > 0.0 {
            next_up_lane(moved)
        } else if n[k] < 0.0 {
            next_down_lane(moved)
        } else {
            moved
        };
    }
    out
}

/// [`f32::next_up`] on the bits, without branches: the next float towards +∞ (NaN and +∞ are
/// kept, ±0 steps to the smallest subnormal).
#[inline(always)]
pub fn next_up_lane(x: f32) -> f32 {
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

/// [`f32::next_down`] on the bits, without branches: the next float towards −∞.
#[inline(always)]
pub fn next_down_lane(x: f32) -> f32 {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_float_steps_are_the_standard_ones_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            f32::from_bits(1),
            -f32::from_bits(1),
            f32::MIN_POSITIVE,
            1.0,
            -1.0,
            3.5e7,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for x in values {
            assert_eq!(next_up_lane(x).to_bits(), x.next_up().to_bits(), "{x}");
            assert_eq!(next_down_lane(x).to_bits(), x.next_down().to_bits(), "{x}");
        }
        // Negative control: a step up is not a step down.
        assert_ne!(next_up_lane(1.0), 1.0f32.next_down());
    }

    #[test]
    fn the_lane_shadow_ray_is_shadow_ray_with_error_bit_for_bit() {
        use glam::Vec3;
        use radiant_geometry::{assumed_error, shadow_ray_with_error};
        let points = [
            (
                Vec3::new(0.3, -2.0, 5.0),
                Vec3::new(1e-6, 2e-6, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ),
            (
                Vec3::new(-1e5, 3.0, 0.5),
                Vec3::new(0.02, 0.0, 1e-7),
                Vec3::new(0.6, 0.0, -0.8),
            ),
            (Vec3::ZERO, Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)),
        ];
        for &(p, e, g) in &points {
            for &(l, _, m) in &points {
                let expected = shadow_ray_with_error(p, e, g, l, assumed_error(l), m);
                let origin = offset_lane(p.into(), e.into(), facing_lane(g.into(), (l - p).into()));
                let le = assumed_error(l);
                let back = Vec3::from(origin) - l;
                let target = offset_lane(l.into(), le.into(), facing_lane(m.into(), back.into()));
                let direction = Vec3::from(target) - Vec3::from(origin);
                assert_eq!(Vec3::from(origin), expected.origin, "{p} {l}");
                assert_eq!(direction, expected.direction, "{p} {l}");
            }
        }
    }
}
