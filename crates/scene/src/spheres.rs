//! Analytic spheres: the scene's sphere shapes, as columns beside the triangle mesh.

use core::f32::consts::{PI, TAU};
use glam::{Vec2, Vec3};
use radiant_geometry::Sphere;

/// The scene's analytic spheres, one row per sphere; row `k` is the BVH's sphere `k`
/// ([`radiant_geometry::Hit::sphere`]).
///
/// Invariants: all columns have one entry per sphere; `geometry[k]` satisfies [`Sphere`]'s
/// invariant (finite centre, finite radius > 0, world units); `shape[k]` is its entry in
/// [`Shapes`](crate::Shapes) (which gives it no triangles); `inward[k]` says the front (the
/// emitting side of a one-sided light, the outside of a one-sided material) faces the centre
/// (Mitsuba's `flip_normals`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphereShapes {
    /// Centre and radius.
    pub geometry: Vec<Sphere>,
    /// The owning shape.
    pub shape: Vec<u32>,
    /// Whether the front faces inwards.
    pub inward: Vec<bool>,
}

impl SphereShapes {
    /// Number of spheres.
    #[inline]
    pub fn len(&self) -> usize {
        self.geometry.len()
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.geometry.is_empty()
    }

    /// The front normal of sphere `k` at a point with unit outward normal `outward`.
    #[inline]
    pub fn front_normal(&self, k: usize, outward: Vec3) -> Vec3 {
        if self.inward[k] { -outward } else { outward }
    }
}

/// Texture coordinates at the point with unit outward normal `n` (world axes), as Mitsuba's
/// `sphere`: u = φ/2π with φ = atan2(y, x) in [0, 2π), v = θ/π with θ the angle from +z.
#[inline]
pub fn sphere_uv(n: Vec3) -> Vec2 {
    let mut phi = n.y.atan2(n.x);
    if phi < 0.0 {
        phi += TAU;
    }
    let theta = n.z.clamp(-1.0, 1.0).acos();
    Vec2::new(phi / TAU, theta / PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_follows_mitsubas_sphere() {
        let near = |a: Vec2, b: Vec2| (a - b).length() < 1e-6;
        assert!(near(sphere_uv(Vec3::Z), Vec2::new(0.0, 0.0)));
        assert!(near(
            sphere_uv(Vec3::new(0.0, 0.0, -1.0)),
            Vec2::new(0.0, 1.0)
        ));
        assert!(near(sphere_uv(Vec3::X), Vec2::new(0.0, 0.5)));
        assert!(near(sphere_uv(Vec3::Y), Vec2::new(0.25, 0.5)));
        assert!(near(sphere_uv(-Vec3::Y), Vec2::new(0.75, 0.5)));
    }
}
