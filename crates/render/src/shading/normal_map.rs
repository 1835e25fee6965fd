//! Mitsuba 3.9.1's `normalmap`: the shading frame perturbed by a tangent-space normal map, and
//! the shadowing term that goes with it.
//!
//! At a hit of a normal-mapped material the texel c ∈ [0, 1]³ gives the perturbed normal
//! 2c − 1 in the *base* frame: Mitsuba's shading frame of a mesh, s = dp/du made orthogonal to
//! the interpolated normal n (Gram–Schmidt), t = n × s. The nested BSDF is evaluated in the
//! perturbed frame; its values (and sample weights) are multiplied by the shadowing function of
//! Estévez et al. ("A Microfacet-Based Shadowing Function to Solve the Bump Terminator
//! Problem", Ray Tracing Gems 2019) and are zero for a direction on different sides of the base
//! and the perturbed normal, as in Mitsuba's `PerturbedBSDF`. Its densities are the nested
//! BSDF's in the perturbed frame.

use super::surface::SurfaceHit;
use glam::{Vec2, Vec3};
use radiant_geometry::Hit;
use radiant_sampling::frame::Frame;
use radiant_scene::Scene;

/// Mitsuba's dp/du of a triangle with `corners` and corner texture coordinates `uvs`: the
/// derivative of position along u of the affine map uv ↦ p, (Δv₂·e₁ − Δv₁·e₂)/det with
/// e₁ = p₁ − p₀, e₂ = p₂ − p₀, Δuv₁ = uv₁ − uv₀, Δuv₂ = uv₂ − uv₀, det = Δu₁Δv₂ − Δv₁Δu₂;
/// e₁ where det = 0 (as Mitsuba's `Mesh::compute_surface_interaction`).
#[inline]
pub fn dp_du(corners: [Vec3; 3], uvs: [Vec2; 3]) -> Vec3 {
    let [p0, p1, p2] = corners;
    let (e1, e2) = (p1 - p0, p2 - p0);
    let (d1, d2) = (uvs[1] - uvs[0], uvs[2] - uvs[0]);
    let det = d1.x * d2.y - d1.y * d2.x;
    if det == 0.0 {
        return e1;
    }
    (d2.y * e1 - d1.y * e2) / det
}

/// Mitsuba's shading frame about the unit shading normal `n` (on the viewer's side) with
/// tangent `dpdu`: s = normalize(dpdu − n(n·dpdu)), n and t = n_front × s, n_front being the
/// normal on the mesh's front (`n` when `front`, else −n). Seen from the back, the frame is the
/// front frame with n mirrored (s, t, −n_front), which is what Mitsuba's `twosided` does to the
/// local directions. A `dpdu` along n (or zero or not finite) falls back to
/// [`Frame::from_normal`]'s tangents.
#[inline]
pub fn base_frame(n: Vec3, front: bool, dpdu: Vec3) -> Frame {
    let s = (dpdu - n * n.dot(dpdu)).normalize_or_zero();
    if s == Vec3::ZERO {
        return Frame::from_normal(n);
    }
    let n_front = if front { n } else { -n };
    Frame {
        s,
        t: n_front.cross(s),
        n,
    }
}

/// The perturbed normal in the base frame, from the texel `c` and the viewer `wo` in the base
/// frame (wo.z > 0): 2c − 1, its x and y negated when the viewer is not above it (Mitsuba's
/// `flip_invalid_normals`, after Schüssler et al. 2017), normalised; +z when its length is 0 or
/// not finite.
#[inline]
pub fn perturbed_normal(c: Vec3, wo: Vec3) -> Vec3 {
    let mut n = 2.0 * c - Vec3::ONE;
    if wo.z * wo.dot(n) <= 0.0 {
        n = Vec3::new(-n.x, -n.y, n.z);
    }
    let inv = n.length_squared().sqrt().recip();
    if inv > 0.0 && inv.is_finite() {
        n * inv
    } else {
        Vec3::Z
    }
}

/// The frame of the perturbed normal `n_local` (unit, in the `base` frame's coordinates), in
/// world coordinates: Mitsuba's Gram–Schmidt of the base x axis, s = normalize(x − n·nₓ)
/// (+y if that is 0), t = n × s, each mapped through `base`. The unperturbed `n_local` = +z
/// gives `base` itself.
#[inline]
pub fn perturbed_frame(base: &Frame, n_local: Vec3) -> Frame {
    let s = Vec3::X - n_local * n_local.x;
    let inv = s.length_squared().sqrt().recip();
    let s = if inv.is_finite() { s * inv } else { Vec3::Y };
    let t = n_local.cross(s);
    Frame {
        s: base.to_world(s),
        t: base.to_world(t),
        n: base.to_world(n_local),
    }
}

/// tan²θ of the unit vector whose cosine to the normal is `cos`: (1 − cos²)/cos², as
/// Mitsuba's `Frame::tan_theta_2` (max(0, ·); +∞ at cos = 0).
#[inline]
fn tan2(cos: f32) -> f32 {
    (1.0 - cos * cos).max(0.0) / (cos * cos)
}

/// Estévez et al.'s shadowing of a shading normal tilted by θₙ from the base normal (`cos_n`
/// = cos θₙ), for a direction at θ to the base normal (`cos` = cos θ):
/// G = 2 / (1 + √(1 + α² tan²θ)), α² = min(tan²θₙ / 8, 1). G = 1 for the unperturbed normal,
/// falls to 0 at grazing θ.
#[inline]
pub fn shadow_terminator(cos_n: f32, cos: f32) -> f32 {
    let alpha2 = (0.125 * tan2(cos_n)).min(1.0);
    2.0 / (1.0 + (1.0 + alpha2 * tan2(cos)).sqrt())
}

/// What multiplies the nested BSDF's value towards the unit direction `wi` (in the perturbed
/// frame) at a hit whose base normal is `base_n` (in the same frame): 0 unless wi is on the
/// same side of both normals, else the shadowing term.
#[inline]
pub fn perturbed_factor(base_n: Vec3, wi: Vec3) -> f32 {
    let cos_base = wi.dot(base_n);
    if !(cos_base * wi.z > 0.0) {
        return 0.0;
    }
    shadow_terminator(base_n.z, cos_base)
}

/// Perturb the surface hit `s` (of `hit` on a triangle) by the normal map `texture` (an index
/// into the scene's textures) at the hit's uv: the base frame from the triangle's dp/du
/// ([`dp_du`], [`base_frame`]) and the viewer-side shading normal, the texel's normal in it
/// ([`perturbed_normal`], [`perturbed_frame`]). Hits that do not reflect are left as they are
/// (they are black); a viewer below the perturbed normal sees a black surface, as Mitsuba's
/// reflecting BSDFs give 0 there.
#[inline(never)]
pub fn perturb(scene: &Scene, s: &mut SurfaceHit, hit: &Hit, texture: u32) {
    if !s.reflects {
        return;
    }
    let t = hit.triangle as usize;
    let mesh = &scene.mesh;
    let uvs = mesh
        .uvs
        .get(t)
        .copied()
        .unwrap_or(radiant_scene::mesh::BARYCENTRIC_UVS);
    let base = base_frame(s.frame.n, s.front, dp_du(mesh.corners(t), uvs));
    let c = scene.materials.textures[texture as usize].eval(mesh.uv(t, hit.u, hit.v));
    let n_local = perturbed_normal(c, base.to_local(s.wo));
    let frame = perturbed_frame(&base, n_local);
    let wo_local = frame.to_local(s.wo);
    if !(wo_local.z > 0.0) {
        s.reflects = false;
        return;
    }
    s.frame = frame;
    s.wo_local = wo_local;
    s.perturbed = true;
    s.base_n = frame.to_local(base.n);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orthonormal(f: &Frame) -> bool {
        let unit = |v: Vec3| (v.length() - 1.0).abs() < 1e-5;
        unit(f.s)
            && unit(f.t)
            && unit(f.n)
            && f.s.dot(f.t).abs() < 1e-5
            && f.t.dot(f.n).abs() < 1e-5
            && f.n.dot(f.s).abs() < 1e-5
    }

    /// A triangle whose uvs run along its edges: dp/du is its first edge over its u extent.
    #[test]
    fn dp_du_is_the_derivative_of_position_along_u() {
        let corners = [
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 1.0),
        ];
        let uvs = [Vec2::ZERO, Vec2::new(0.5, 0.0), Vec2::new(0.0, 1.0)];
        assert!((dp_du(corners, uvs) - Vec3::new(4.0, 0.0, 0.0)).length() < 1e-6);
        // Swapping corners (and their uvs) keeps it: it is the map's, not the order's.
        let swapped = dp_du(
            [corners[0], corners[2], corners[1]],
            [uvs[0], uvs[2], uvs[1]],
        );
        assert!((swapped - Vec3::new(4.0, 0.0, 0.0)).length() < 1e-6);
        // Degenerate uvs: the first edge.
        assert_eq!(dp_du(corners, [Vec2::ZERO; 3]), corners[1]);
    }

    /// The frame is orthonormal, the unperturbed texel (0.5, 0.5, 1) gives the base frame, and
    /// the texel (1, 0.5, 0.5) tilts the normal onto +s (dp/du's side), (0.5, 1, 0.5) onto +t.
    /// The control: the same check rejects a frame built with s and t swapped.
    #[test]
    fn the_perturbed_frame_follows_the_texel_along_the_base_axes() {
        let n = Vec3::new(0.2, 0.9, -0.3).normalize();
        let dpdu = Vec3::new(1.0, 0.1, 0.5);
        for front in [true, false] {
            let base = base_frame(n, front, dpdu);
            assert!(orthonormal(&base), "{base:?}");
            assert!(base.s.dot(dpdu) > 0.0 && base.n == n);
            let wo = Vec3::new(0.1, 0.2, 0.97).normalize();
            let flat = perturbed_frame(&base, perturbed_normal(Vec3::new(0.5, 0.5, 1.0), wo));
            for (a, b) in [(flat.s, base.s), (flat.t, base.t), (flat.n, base.n)] {
                assert!((a - b).length() < 1e-6, "{a} {b}");
            }
            // A viewer above the tilted normals, so that they are not flipped.
            let above = Vec3::new(0.3, 0.3, 1.0).normalize();
            let towards = |c: Vec3, axis: Vec3| {
                let f = perturbed_frame(&base, perturbed_normal(c, above));
                orthonormal(&f) && (f.n - axis).length() < 1e-5
            };
            assert!(towards(Vec3::new(1.0, 0.5, 0.5), base.s));
            assert!(towards(Vec3::new(0.5, 1.0, 0.5), base.t));
            // The control: with s and t swapped, the first texel's normal is not on +s.
            let wrong = Frame {
                s: base.t,
                t: base.s,
                n: base.n,
            };
            let f = perturbed_frame(&wrong, perturbed_normal(Vec3::new(1.0, 0.5, 0.5), above));
            assert!((f.n - base.s).length() > 0.5, "the swapped axes passed");
        }
    }

    /// A normal tilted away from the viewer is flipped towards it; a zero one becomes +z.
    #[test]
    fn invalid_normals_are_flipped_towards_the_viewer() {
        let wo = Vec3::new(0.8, 0.0, 0.6);
        let n = perturbed_normal(Vec3::new(0.0, 0.5, 0.55), wo);
        assert!(n.x > 0.0 && wo.dot(n) > 0.0, "{n}");
        assert_eq!(perturbed_normal(Vec3::splat(0.5), wo), Vec3::Z);
    }

    /// G = 1 for the unperturbed normal and at normal incidence, falls towards 0 at grazing
    /// angles, and the factor is 0 for a direction between the two normals' horizons.
    #[test]
    fn the_shadowing_term_is_one_unperturbed_and_vanishes_at_grazing_angles() {
        assert_eq!(shadow_terminator(1.0, 0.3), 1.0);
        assert_eq!(shadow_terminator(0.5, 1.0), 1.0);
        let g = [0.9, 0.5, 0.1, 0.01].map(|c| shadow_terminator(0.5, c));
        assert!(g.windows(2).all(|w| w[1] < w[0]) && g[3] < 0.1, "{g:?}");
        // Mitsuba 3.9.1's value (probed: normalmap around white diffuse, texel (0.8, 0.3, 0.7),
        // ωo at cosθ = 0.879725 in the base frame: eval / (cos θ' / π) = 0.97197).
        let n = Vec3::new(0.6, -0.4, 0.4).normalize();
        let g = shadow_terminator(n.z, 0.879725);
        assert!((g - 0.97197).abs() < 2e-4, "{g}");
        let base_n = Vec3::new(0.6, 0.0, 0.8);
        assert_eq!(
            perturbed_factor(base_n, Vec3::new(-0.9, 0.0, 0.1).normalize()),
            0.0
        );
        assert!(perturbed_factor(base_n, Vec3::Z) > 0.0);
    }
}
