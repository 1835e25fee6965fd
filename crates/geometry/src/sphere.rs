//! Analytic spheres: the ray–sphere quadratic and the error-bounded hit point (pbrt-v4 §6.2.2
//! "Sphere intersection" and §6.8.5 "Bounding intersection point error").
//!
//! The quadratic is solved in f64 from the f32 inputs (exactly representable), with the two
//! classic guards against cancellation: the discriminant in the form of Haines et al. 2019
//! ("Precision improvements for ray/sphere intersection", Ray Tracing Gems ch. 7; pbrt-v4
//! §6.8.4 uses it too), b'² − a·c = a·(r² − |f − (b'/a)·d|²) with f = o − c and b' = f·d, and
//! the root pair q = −(b' + sign(b')·√Δ), t0 = q/a, t1 = c/q (Press et al., Numerical Recipes
//! §5.6). In f64 the roots' error is ~10⁻¹⁶ of the scene's scale, far below the f32 offsets
//! ([`crate::offset_ray_origin_with_error`]) rays leave a sphere with, so an offset ray never
//! sees its own sphere again (tested at 10⁵ from the origin below).
//!
//! The hit point is re-projected onto the sphere (pbrt-v4 §6.8.5: `pHit *= radius /
//! Distance(pHit, 0)`), in f64, then rounded once to f32: its error bound is the rounding,
//! γ(2)·|p| per coordinate, plus ε²·(|c|∞ + r) for the f64 evaluation (ε = 2⁻²³), a bound far
//! above its ~10⁻¹⁶ relative error.

use glam::{DVec3, Vec3};

use crate::{Ray, gamma};

/// Hit ids with this bit set name spheres (defined beside [`Hit`](crate::Hit), which carries it).
pub use crate::ray::SPHERE_ID;

/// A sphere: `|p − center| = radius`, its outward normal pointing away from `center`.
///
/// Invariant (checked by [`Bvh::with_spheres`](crate::Bvh::with_spheres)): `center` is finite,
/// `radius` is finite and positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre (world units).
    pub center: Vec3,
    /// Radius (world units), positive.
    pub radius: f32,
}

impl Sphere {
    /// The nearest root of |o + t·d − c|² = r² in `[lo, hi]` (inclusive, in units of the
    /// direction's length): `(true, t)`, or `(false, _)` when the ray misses the sphere (the
    /// discriminant is negative or not a number) or neither root lies in the interval. Solved
    /// in f64 from the f32 inputs, as the module docs say.
    ///
    /// Branch-free (every case a select on values computed regardless; a negative discriminant
    /// gives a NaN root that the mask discards) and always inlined: the tile loops of
    /// [`columns`] call it per lane and vectorise, with the single-ray query's bits.
    #[inline(always)]
    pub(crate) fn nearest_root(&self, o: Vec3, d: Vec3, lo: f32, hi: f32) -> (bool, f32) {
        let c = self.center.as_dvec3();
        let r = self.radius as f64;
        let f = o.as_dvec3() - c;
        let d = d.as_dvec3();
        let a = d.dot(d);
        let b = f.dot(d);
        // Haines et al. 2019, eq. 10: the discriminant without b'² − a·c's cancellation.
        let l = f - (b / a) * d;
        let discriminant = a * (r * r - l.dot(l));
        let real = discriminant >= 0.0;
        let q = -(b + discriminant.sqrt().copysign(b));
        // q = 0: b' = 0 and Δ = 0, the origin is on the sphere's tangent point: both roots 0.
        let tangent = q == 0.0;
        let t0 = if tangent { 0.0 } else { q / a };
        let t1 = if tangent { 0.0 } else { (f.dot(f) - r * r) / q };
        let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        // Rounding to the nearest f32 is monotone and `lo`, `hi` are f32: in range stays in range.
        let (lo, hi) = (lo as f64, hi as f64);
        let near_in = near >= lo && near <= hi;
        let far_in = far >= lo && far <= hi;
        let t = if near_in { near } else { far };
        (real & (near_in | far_in), t as f32)
    }

    /// Whether the line through `o` along `d` may pass within `radius` of the centre, in f32:
    /// `false` only where [`Self::nearest_root`]'s discriminant is negative (a miss), so the
    /// f64 solve may be skipped without changing any answer. The line's distance from the
    /// centre, |l| with l = f − (f·d / d·d)·d and f = o − c (Haines et al. 2019, eq. 10's l),
    /// is computed in f32 with an error below about 60·u·|f|∞ (u = 2⁻²⁴: f's rounding, γ₃ of
    /// each dot product and the division, the product and difference); the test allows
    /// 256·u·(|f|∞ + r) on top of r. Outside the range where that bound holds (|f|∞ ≥ 10¹⁵,
    /// d·d outside [10⁻³⁰, 10³⁰], NaN anywhere) the answer is `true`.
    #[inline(always)]
    pub(crate) fn may_hit(&self, o: Vec3, d: Vec3) -> bool {
        let f = o - self.center;
        let a = d.dot(d);
        let l = f - (f.dot(d) / a) * d;
        let f_max = f.abs().max_element();
        let reach = self.radius + 256.0 * (0.5 * f32::EPSILON) * (f_max + self.radius);
        let in_range = (f_max < 1e15) & (1e-30..=1e30).contains(&a);
        !(in_range & (l.dot(l) > reach * reach))
    }

    /// The nearest intersection distance in `[ray.tmin, tmax]` (inclusive, in units of the
    /// direction's length), or `None`. The caller has checked that the ray is valid.
    #[inline]
    pub fn intersect(&self, ray: &Ray, tmax: f32) -> Option<f32> {
        let (hit, t) = self.nearest_root(ray.origin, ray.direction, ray.tmin, tmax);
        hit.then_some(t)
    }

    /// The point where the ray `origin + t·direction` meets the sphere, re-projected onto it,
    /// with its absolute error bound per coordinate and the unit outward normal there.
    #[inline]
    pub fn hit_point(&self, origin: Vec3, direction: Vec3, t: f32) -> SpherePoint {
        let c = self.center.as_dvec3();
        let local = (origin.as_dvec3() - c) + t as f64 * direction.as_dvec3();
        let length = local.length();
        let n = if length > 0.0 {
            local / length
        } else {
            DVec3::Z
        };
        let p = (c + n * self.radius as f64).as_vec3();
        let f64_error =
            f32::EPSILON * f32::EPSILON * (self.center.abs().max_element() + self.radius);
        SpherePoint {
            p,
            p_error: gamma(2) * p.abs() + Vec3::splat(f64_error),
            n: n.as_vec3().normalize(),
        }
    }

    /// Whether the sphere's centre and radius satisfy the type's invariant, and its bounding box
    /// is finite.
    pub fn is_valid(&self) -> bool {
        self.center.is_finite()
            && self.radius.is_finite()
            && self.radius > 0.0
            && (self.center.abs() + Vec3::splat(self.radius)).is_finite()
    }
}

/// A point on a sphere, from [`Sphere::hit_point`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpherePoint {
    /// The point (world), on the sphere up to `p_error`.
    pub p: Vec3,
    /// Absolute error bound of `p` per coordinate, which spawned rays must clear.
    pub p_error: Vec3,
    /// Unit outward normal.
    pub n: Vec3,
}

/// The closest hit of `ray` (valid) among `spheres` in `[ray.tmin, tmax]`: its distance and
/// index. Ties go to the smallest index. A flat loop: scenes hold a few analytic spheres (lights,
/// mostly); see [`Bvh::with_spheres`](crate::Bvh::with_spheres).
#[inline]
pub(crate) fn closest_sphere(spheres: &[Sphere], ray: &Ray, tmax: f32) -> Option<(f32, u32)> {
    let mut best: Option<(f32, u32)> = None;
    let mut limit = tmax;
    for (k, s) in spheres.iter().enumerate() {
        if !s.may_hit(ray.origin, ray.direction) {
            continue;
        }
        if let Some(t) = s.intersect(ray, limit)
            && best.is_none_or(|(b, _)| t < b)
        {
            best = Some((t, k as u32));
            limit = t;
        }
    }
    best
}

/// Whether `ray` (valid) hits any of `spheres` in `[ray.tmin, ray.tmax]`.
#[inline]
pub(crate) fn any_sphere(spheres: &[Sphere], ray: &Ray) -> bool {
    spheres
        .iter()
        .any(|s| s.may_hit(ray.origin, ray.direction) && s.intersect(ray, ray.tmax).is_some())
}

pub(crate) mod columns;

#[cfg(test)]
mod tests;
