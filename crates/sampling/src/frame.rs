//! An orthonormal basis about a unit normal.

use glam::Vec3;

/// A right-handed orthonormal basis (s, t, n) with n the local +z axis.
///
/// Invariant: `s`, `t`, `n` are unit length, mutually orthogonal, and `s × t = n` (to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent (local +x).
    pub s: Vec3,
    /// Second tangent (local +y).
    pub t: Vec3,
    /// The normal (local +z).
    pub n: Vec3,
}

impl Frame {
    /// The basis about the unit normal `n`, without branches on the normal's direction
    /// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited", listing 3).
    #[inline]
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { s, t, n }
    }

    /// World-space `v` in this frame's coordinates: (v·s, v·t, v·n).
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// Local `v` back in world space: v.x·s + v.y·t + v.z·n.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::sample_uniform_sphere;
    use glam::Vec2;
    use proptest::prelude::*;

    fn assert_orthonormal(f: &Frame) {
        for (a, b) in [(f.s, f.t), (f.t, f.n), (f.n, f.s)] {
            assert!(a.dot(b).abs() < 1e-5, "{f:?}");
        }
        for v in [f.s, f.t, f.n] {
            assert!((v.length() - 1.0).abs() < 1e-5, "{f:?}");
        }
        assert!((f.s.cross(f.t) - f.n).length() < 1e-5, "{f:?}");
    }

    proptest! {
        #[test]
        fn is_orthonormal_and_right_handed(u in proptest::array::uniform2(0.0f32..1.0)) {
            let n = sample_uniform_sphere(Vec2::from(u)).normalize();
            let f = Frame::from_normal(n);
            assert_orthonormal(&f);
            let v = Vec3::new(0.3, -0.2, 0.9);
            prop_assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
        }
    }

    #[test]
    fn poles_and_signed_zeros_are_handled() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(1.0, 0.0, -0.0),
            Vec3::X,
            -Vec3::Y,
        ] {
            assert_orthonormal(&Frame::from_normal(n));
        }
        // A normal just below the equator on the negative side, where a naive basis loses
        // precision (Duff et al. 2017 discuss this case).
        assert_orthonormal(&Frame::from_normal(
            Vec3::new(0.0, 0.99999994, -0.000345).normalize(),
        ));
    }
}
