//! Uniform sampling of the solid angle a triangle subtends: the spherical triangle its vertices
//! project to on the unit sphere about the shading point.
//!
//! Vertices are given relative to the shading point (vertex − shading point), at any length.
//! Every computation runs in f64 on the exact f64 images of the f32 inputs: products of three
//! lengths then neither overflow nor underflow for any finite f32 vertex, and the nearly parallel
//! vectors of small or distant triangles keep ~8 more digits than in f32.

use glam::{DVec3, Vec2, Vec3};

/// Solid angles below this (steradians) are better served by area sampling (pbrt-v4's
/// `MinSphericalSampleArea`).
pub const MIN_SPHERICAL_SAMPLE_AREA: f32 = 3e-4;

/// Solid angles above this (steradians; 2π ≈ 6.283 is a full hemisphere) are better served by
/// area sampling (pbrt-v4's `MaxSphericalSampleArea`).
pub const MAX_SPHERICAL_SAMPLE_AREA: f32 = 6.22;

/// The solid angle Ω (steradians) subtended at the origin by the triangle (a, b, c), by Van
/// Oosterom & Strackee 1983, "The Solid Angle of a Plane Triangle" (pbrt-v4
/// `SphericalTriangleArea`): tan(Ω/2) = |a·(b×c)| / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
///
/// Ω lies in [0, 2π); it is 0 for a degenerate triangle (zero area, or its plane through the
/// origin) and for non-finite input.
#[inline]
pub fn spherical_triangle_solid_angle(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    solid_angle(a.as_dvec3(), b.as_dvec3(), c.as_dvec3()) as f32
}

/// [`spherical_triangle_solid_angle`] in f64. The triple product is formed from the edges,
/// a·((b − a)×(c − a)), which equals a·(b×c) but does not cancel when b and c are nearly parallel
/// (a small or distant triangle).
fn solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let triple = a.dot((b - a).cross(c - a)).abs();
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    let omega = 2.0 * triple.atan2(den);
    if triple > 0.0 && omega.is_finite() {
        omega
    } else {
        0.0
    }
}

/// Density of [`sample_spherical_triangle`] per steradian (solid-angle measure): 1/Ω for
/// directions inside the spherical triangle (a, b, c), Ω from [`spherical_triangle_solid_angle`].
///
/// A degenerate triangle (Ω = 0, or 1/Ω not finite) has no solid-angle density: 0 is returned,
/// and the caller treats the sample as one that carries no estimate.
#[inline]
pub fn spherical_triangle_pdf(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    pdf_of(spherical_triangle_solid_angle(a, b, c))
}

/// 1/Ω, or 0 when Ω is not positive or 1/Ω overflows.
#[inline]
fn pdf_of(omega: f32) -> f32 {
    let pdf = 1.0 / omega;
    if omega > 0.0 && pdf.is_finite() {
        pdf
    } else {
        0.0
    }
}

/// Whether solid-angle sampling of a triangle of solid angle `omega` (steradians) pays over area
/// sampling, by pbrt-v4's rule (`Triangle::Sample`): Ω in
/// [[`MIN_SPHERICAL_SAMPLE_AREA`], [`MAX_SPHERICAL_SAMPLE_AREA`]].
///
/// Below 3e-4 sr the triangle is small against its distance, so cos θ_light / r² barely varies
/// over it and area sampling is already nearly uniform in solid angle, at a fraction of the cost;
/// pbrt-v4's f32 sampler also cancels there (α + β + γ − π, and cos b′ ≈ 1 before a square
/// root). Above 6.22 sr the triangle nearly fills the hemisphere: all three angles approach π,
/// the denominator (v′s + u′t) sin α of Arvo's cos b′ vanishes, and pbrt-v4's sampler breaks
/// down. [`sample_spherical_triangle`] stays accurate past both bounds (its tests measure C′
/// against bisection down to Ω = 3.5e-15 sr and up to 2π − 4.8e-6 sr), so the lower bound is
/// now a matter of cost alone, and the upper one could be lifted (area sampling matches a
/// near-hemisphere triangle poorly); both are kept at pbrt-v4's values until measured.
#[inline]
pub fn prefers_solid_angle(omega: f32) -> bool {
    (MIN_SPHERICAL_SAMPLE_AREA..=MAX_SPHERICAL_SAMPLE_AREA).contains(&omega)
}

/// A unit direction `wi` uniformly distributed over the solid angle of the triangle (a, b, c)
/// (vertices relative to the shading point), and its density 1/Ω per steradian
/// ([`spherical_triangle_pdf`]), by Arvo 1995, "Stratified Sampling of Spherical Triangles"
/// (pbrt-v4 §6.5.4, `SampleSphericalTriangle`): `u.x` picks the sub-triangle (A, B, C′) of area
/// u.x·Ω, `u.y` the point on its arc from B to C′.
///
/// `None` for a degenerate triangle (Ω = 0 or not finite). The light point is
/// [`spherical_triangle_barycentrics`]`(a, b, c, wi)`.
#[inline]
pub fn sample_spherical_triangle(a: Vec3, b: Vec3, c: Vec3, u: Vec2) -> Option<(Vec3, f32)> {
    let tri = SphericalTriangle::new(a, b, c)?;
    // The same bits as spherical_triangle_pdf(a, b, c), without evaluating Ω twice.
    let pdf = pdf_of(tri.omega as f32);
    if pdf == 0.0 {
        return None;
    }
    let c_prime = tri.c_prime(u.x as f64);
    let wi = arc_point(tri.b, c_prime, u.y as f64);
    finite_unit(wi).map(|wi| (wi, pdf))
}

/// `w` rounded to f32 and renormalised, if it is finite and not zero.
fn finite_unit(w: DVec3) -> Option<Vec3> {
    let w = w.normalize_or_zero().as_vec3();
    (w.is_finite() && w != Vec3::ZERO).then(|| w.normalize())
}

/// The spherical triangle (A, B, C) with what Arvo's sampler needs: the angle α at A, the side
/// c = arc AB (as 1 − cos c, half the squared chord), the unit tangent C⊥ at A towards C, and
/// the area Ω (steradians).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SphericalTriangle {
    pub(crate) a: DVec3,
    pub(crate) b: DVec3,
    alpha: f64,
    sin_alpha: f64,
    one_minus_cos_c: f64,
    c_perp: DVec3,
    omega: f64,
}

impl SphericalTriangle {
    /// The projection of the triangle (a, b, c) onto the unit sphere, or `None` when two vertices
    /// coincide in direction or the area is 0.
    pub(crate) fn new(a: Vec3, b: Vec3, c: Vec3) -> Option<Self> {
        let (pa, pb, pc) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
        let omega = solid_angle(pa, pb, pc);
        let (a, b, c) = (
            pa.try_normalize()?,
            pb.try_normalize()?,
            pc.try_normalize()?,
        );
        let n_ab = a.cross(b).try_normalize()?;
        let n_ac = a.cross(c).try_normalize()?;
        let c_perp = (c - a * c.dot(a)).try_normalize()?;
        // The angle at A between the planes (A, B) and (A, C), from its sine and cosine: atan2
        // keeps it accurate near 0 and π, and sin α is needed anyway.
        let sin_alpha = n_ab.cross(n_ac).length();
        (omega > 0.0).then_some(Self {
            a,
            b,
            alpha: sin_alpha.atan2(n_ab.dot(n_ac)),
            sin_alpha,
            one_minus_cos_c: 0.5 * (b - a).length_squared(),
            c_perp,
            omega,
        })
    }

    /// The point C′ on arc AC such that the sub-triangle (A, B, C′) has area Â = `u`·Ω (Arvo
    /// 1995, §2): with s = sin(Â − α), t = cos(Â − α), u′ = t − cos α, v′ = s + sin α cos c,
    /// cos b′ = N/D for N = (v′t − u′s) cos α − v′ and D = (v′s + u′t) sin α, and
    /// C′ = cos b′·A + sin b′·C⊥.
    ///
    /// Arvo's quotient is evaluated through D − N = v′(1 − cos Â) + u′ sin Â and
    /// D + N = u′ sin(2α − Â) − v′(1 − cos(Â − 2α)) (the angle-sum identities), each written with
    /// half-angle sines, so that sin b′ = √((D − N)(D + N))/|D| does not lose half its digits
    /// to a square root of 1 − cos² b′ where C′ is near A (Â → 0, slivers seen edge-on).
    pub(crate) fn c_prime(&self, u: f64) -> DVec3 {
        let area = u * self.omega;
        let (sin_h, cos_h) = (0.5 * area).sin_cos();
        let (sin_d, cos_d) = (0.5 * area - self.alpha).sin_cos();
        // u′ and v′ as products that vanish with Â and with c, instead of differences of terms
        // near cos α and sin α: u′ = −2 sin(Â/2) sin(Â/2 − α),
        // v′ = 2 sin(Â/2) cos(Â/2 − α) − sin α (1 − cos c).
        let u_ = -2.0 * sin_h * sin_d;
        let v_ = 2.0 * sin_h * cos_d - self.sin_alpha * self.one_minus_cos_c;
        // 1 − cos Â = 2 sin²(Â/2), sin Â = 2 sin(Â/2) cos(Â/2), 1 − cos(Â − 2α) = 2 sin²(Â/2 − α),
        // sin(2α − Â) = −2 sin(Â/2 − α) cos(Â/2 − α).
        let minus = 2.0 * sin_h * (v_ * sin_h + u_ * cos_h);
        let plus = -2.0 * sin_d * (u_ * cos_d + v_ * sin_d);
        let cos_b = 0.5 * (plus - minus) * (plus + minus).signum();
        let sin_b = (plus * minus).max(0.0).sqrt();
        (cos_b * self.a + sin_b * self.c_perp)
            .try_normalize()
            .unwrap_or(self.a)
    }
}

/// The point of arc B C′ reached by a uniform `u` in solid angle over the sub-triangle (Arvo
/// 1995, §2): 1 − cos θ = u·(1 − B·C′) about B. 1 − B·C′ is half the squared chord |C′ − B|²,
/// which does not cancel for short arcs.
pub(crate) fn arc_point(b: DVec3, c_prime: DVec3, u: f64) -> DVec3 {
    let one_minus_cos = u * 0.5 * (c_prime - b).length_squared();
    let cos_theta = 1.0 - one_minus_cos;
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let tangent = (c_prime - b * c_prime.dot(b)).normalize_or_zero();
    cos_theta * b + sin_theta * tangent
}

/// Barycentrics (b0, b1, b2) of the point where the line from the origin along `wi` meets the
/// plane of the triangle (a, b, c), by Möller & Trumbore 1997 in f64, clamped onto the triangle
/// (b ≥ 0, Σ b = 1) so that b0·a + b1·b + b2·c always lies on it; the light point of a
/// [`sample_spherical_triangle`] sample (whose `wi` meets the plane in front of the origin; the
/// sign of the distance along `wi` is not checked).
///
/// Interpolate world-space vertices with these, not the relative ones: the point then lies on
/// the stored triangle, and its f32 rounding is that of the vertices.
///
/// `None` when `wi` is parallel to the plane or the triangle is degenerate.
#[inline]
pub fn spherical_triangle_barycentrics(a: Vec3, b: Vec3, c: Vec3, wi: Vec3) -> Option<Vec3> {
    let raw = ray_barycentrics(a, b, c, wi)?.max(DVec3::ZERO);
    let sum = raw.element_sum();
    (sum > 0.0).then(|| (raw / sum).as_vec3())
}

/// The unclamped barycentrics of [`spherical_triangle_barycentrics`] (negative off the triangle).
pub(crate) fn ray_barycentrics(a: Vec3, b: Vec3, c: Vec3, wi: Vec3) -> Option<DVec3> {
    let (a, w) = (a.as_dvec3(), wi.as_dvec3());
    let (e1, e2) = (b.as_dvec3() - a, c.as_dvec3() - a);
    let s1 = w.cross(e2);
    let det = s1.dot(e1);
    let (s, inv) = (-a, 1.0 / det);
    let b1 = s.dot(s1) * inv;
    let b2 = w.dot(s.cross(e1)) * inv;
    let bary = DVec3::new(1.0 - b1 - b2, b1, b2);
    (det != 0.0 && bary.is_finite()).then_some(bary)
}

#[cfg(test)]
mod tests;
