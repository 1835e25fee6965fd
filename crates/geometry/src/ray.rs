//! Rays and hits, the single-ray query types.

use glam::Vec3;

/// A ray `origin + t * direction` for `t` in `[tmin, tmax]`.
///
/// The direction need not be normalised; `t` is measured in units of its length. A ray whose
/// origin or direction has a NaN or infinite component, whose direction is zero, whose `tmin` or
/// `tmax` is NaN, or whose `tmin > tmax` is *invalid*: every query answers "no hit" for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Where it goes (any non-zero length).
    pub direction: Vec3,
    /// Smallest accepted hit distance (inclusive).
    pub tmin: f32,
    /// Largest accepted hit distance (inclusive); `f32::INFINITY` for an unbounded ray.
    pub tmax: f32,
}

impl Ray {
    /// A ray from `origin` along `direction` with `t` in `[0, ∞]`.
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            direction,
            tmin: 0.0,
            tmax: f32::INFINITY,
        }
    }

    /// A ray with an explicit `[tmin, tmax]` interval.
    #[inline(always)]
    pub fn with_interval(origin: Vec3, direction: Vec3, tmin: f32, tmax: f32) -> Self {
        Self {
            origin,
            direction,
            tmin,
            tmax,
        }
    }

    /// Whether queries will consider this ray at all (see the type's documentation).
    #[inline]
    pub fn is_valid(&self) -> bool {
        Self::is_valid_parts(self.origin, self.direction, self.tmin, self.tmax)
    }

    /// [`Ray::is_valid`] of the ray (`origin`, `direction`, `tmin`, `tmax`): scalar tests
    /// combined with `&` and `|`, no branch, so column loops calling it vectorise.
    #[inline(always)]
    pub(crate) fn is_valid_parts(origin: Vec3, direction: Vec3, tmin: f32, tmax: f32) -> bool {
        let (o, d) = (origin, direction);
        let finite = o.x.is_finite() & o.y.is_finite() & o.z.is_finite();
        let finite = finite & d.x.is_finite() & d.y.is_finite() & d.z.is_finite();
        finite & ((d.x != 0.0) | (d.y != 0.0) | (d.z != 0.0)) & (tmin <= tmax)
    }

    /// The point at distance `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// The triangle id that marks a miss: [`HitBatch::MISS`](crate::HitBatch::MISS), defined here,
/// beside [`Hit`], so the traversal's leaf code and the batches both read it from below.
pub(crate) const MISS: u32 = u32::MAX;

/// Hit ids with this bit set name spheres: `SPHERE_ID | k` is sphere `k` in the order given to
/// [`Bvh::with_spheres`](crate::Bvh::with_spheres); ids below it are triangles (see
/// [`Hit::sphere`](crate::Hit::sphere)).
pub const SPHERE_ID: u32 = 1 << 31;

/// The closest intersection of a ray with the mesh or a sphere.
///
/// For a triangle (`triangle < SPHERE_ID`), the hit point is `(1 - u - v) * p0 + u * p1 + v * p2`
/// for its vertices `p0, p1, p2` in the caller's index order. For sphere `k` the id is
/// `SPHERE_ID | k` ([`Hit::sphere`]), `u = v = 0`, and the point is
/// [`Sphere::hit_point`](crate::Sphere::hit_point) of the ray at `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray, in units of the direction's length.
    pub t: f32,
    /// The triangle's index in the caller's `indices` slice, or `SPHERE_ID | k` for sphere `k`.
    pub triangle: u32,
    /// Barycentric weight of the triangle's second vertex.
    pub u: f32,
    /// Barycentric weight of the triangle's third vertex.
    pub v: f32,
    /// The instance hit ([`Instances`](crate::Instances)), or [`NO_INSTANCE`] for the
    /// single-level tree's own triangles and spheres.
    pub instance: u32,
}

/// [`Hit::instance`] of a hit on no instance.
pub const NO_INSTANCE: u32 = u32::MAX;

impl Hit {
    /// A hit at distance `t` on sphere `k` (id `SPHERE_ID | k`; no barycentrics).
    #[inline(always)]
    pub(crate) fn on_sphere(t: f32, k: u32) -> Self {
        Self {
            t,
            triangle: SPHERE_ID | k,
            u: 0.0,
            v: 0.0,
            instance: NO_INSTANCE,
        }
    }

    /// The sphere hit (its index in the slice given to
    /// [`Bvh::with_spheres`](crate::Bvh::with_spheres)), or `None` for a triangle.
    #[inline(always)]
    pub fn sphere(&self) -> Option<u32> {
        sphere_of(self.triangle)
    }
}

/// The sphere a hit id names (`SPHERE_ID | k` gives `k`), `None` for a triangle id (and for
/// [`HitBatch::MISS`](crate::HitBatch::MISS), whose bit pattern is not a sphere's either:
/// sphere indices stay below `SPHERE_ID − 1`).
#[inline(always)]
pub fn sphere_of(id: u32) -> Option<u32> {
    (id & SPHERE_ID != 0 && id != u32::MAX).then_some(id & !SPHERE_ID)
}
