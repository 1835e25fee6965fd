//! What a surface hit needs of its triangle that does not depend on where the triangle is hit:
//! the geometric normal, the watertight test's error term, whether the corners carry shading
//! normals, and the shape's material and light. [`TriangleFacts::of`] derives them from the
//! scene each time; a [`TriangleTable`](super::triangle_table::TriangleTable) memoises them
//! per triangle, so a wave that hits the
//! same few triangles thousands of times reads them instead of recomputing them (a cross
//! product, a normalisation, four square roots and a division per hit, and a second
//! normalisation where a flat triangle's shading normal falls back to the geometric one).

use glam::Vec3;
use radiant_geometry::{gamma, triangle_test_error};
use radiant_scene::{MaterialKind, MaterialRef, Scene};

/// The hit-independent facts of one triangle.
///
/// Invariants: `ng_front` is `mesh.geometric_normal(t)` (unit, on the counter-clockwise side;
/// zero if degenerate) and `test_error` is `triangle_test_error(mesh.corners(t))` (world
/// units), bit for bit; `flat` set means a corner has no shading normal, so the shading normal
/// is `ng_front` (unset: ask the mesh); `material`, `one_sided` and `light` are the triangle's
/// shape's.
#[derive(Clone, Copy, Debug)]
pub struct TriangleFacts {
    /// Unit geometric normal on the front (counter-clockwise) side.
    pub ng_front: Vec3,
    /// The watertight triangle test's error term, added to every coordinate of a hit point's
    /// error bound ([`radiant_geometry::barycentric_point`]).
    pub test_error: f32,
    /// Whether the shading normal is known to be `ng_front` (a corner lacks a shading normal).
    pub flat: bool,
    /// The shape's material.
    pub material: MaterialRef,
    /// Whether that material is black from the back.
    pub one_sided: bool,
    /// The shape's light, if it emits.
    pub light: Option<u32>,
    /// The material's global id if hits on it need more than the material (a normal map or a
    /// mask: [`radiant_scene::MaterialTable::is_adapted`]), else [`NOT_ADAPTED`].
    pub adapted: u32,
}

/// [`TriangleFacts::adapted`] of a material with neither a normal map nor a mask.
pub const NOT_ADAPTED: u32 = u32::MAX;

/// [`TriangleFacts::adapted`] of the material with global id `material_id`.
#[inline]
pub fn adapted_id(scene: &Scene, material_id: usize) -> u32 {
    if scene.materials.is_adapted(material_id as u32) {
        material_id as u32
    } else {
        NOT_ADAPTED
    }
}

impl TriangleFacts {
    /// Facts of no triangle, for rows not yet filled.
    pub const PLACEHOLDER: Self = Self {
        ng_front: Vec3::Z,
        test_error: 0.0,
        flat: true,
        material: MaterialRef {
            kind: MaterialKind::Diffuse,
            index: 0,
        },
        one_sided: false,
        light: None,
        adapted: NOT_ADAPTED,
    };

    /// The facts of triangle `t`, derived from the scene, with `flat` unset (the shading normal
    /// is left to the mesh: the cheapest form for one hit).
    #[inline]
    pub fn of(scene: &Scene, t: usize) -> Self {
        let mesh = &scene.mesh;
        let shape = mesh.shape[t] as usize;
        let material_id = scene.shapes.material[shape] as usize;
        Self {
            ng_front: mesh.geometric_normal(t),
            test_error: triangle_test_error(mesh.corners(t)),
            flat: false,
            material: scene.shapes.material_ref[shape],
            one_sided: scene.materials.one_sided[material_id],
            light: scene.shapes.light[shape],
            adapted: adapted_id(scene, material_id),
        }
    }

    /// [`TriangleFacts::of`] with `flat` set when a corner lacks a shading normal (the form
    /// worth storing: a flat triangle then never recomputes its normal).
    pub fn of_with_flat(scene: &Scene, t: usize) -> Self {
        let mesh = &scene.mesh;
        Self {
            flat: mesh.indices[t]
                .iter()
                .any(|&v| mesh.normals[v as usize] == Vec3::ZERO),
            ..Self::of(scene, t)
        }
    }
}

/// [`radiant_geometry::barycentric_point`] with the triangle's `test_error`
/// ([`triangle_test_error`]) given: the point b0·p0 + u·p1 + v·p2 (b0 = 1 − u − v) and its
/// per-coordinate error bound γ(7)·(|b0·p0| + |u·p1| + |v·p2|) + test_error (pbrt-v4 §6.8.5),
/// with the same operations in the same order, so the same bits.
#[inline]
pub fn barycentric_point_with(corners: [Vec3; 3], u: f32, v: f32, test_error: f32) -> (Vec3, Vec3) {
    let [p0, p1, p2] = corners;
    let b0 = 1.0 - u - v;
    let p = b0 * p0 + u * p1 + v * p2;
    let magnitude = (b0 * p0).abs() + (u * p1).abs() + (v * p2).abs();
    (p, gamma(7) * magnitude + Vec3::splat(test_error))
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_geometry::barycentric_point;

    /// A small deterministic generator of awkward floats (no external RNG needed).
    fn values(mut state: u64) -> impl FnMut() -> f32 {
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (state >> 40) as f32 / (1u64 << 24) as f32;
            let scale = [1e-3, 1.0, 1e3, 1e5][(state >> 20 & 3) as usize];
            (unit - 0.5) * scale
        }
    }

    #[test]
    fn barycentric_point_with_the_stored_error_is_the_geometry_crates_bit_for_bit() {
        let mut next = values(7);
        for _ in 0..10_000 {
            let corners = [0, 1, 2].map(|_| Vec3::new(next(), next(), next()));
            let (u, v) = (next().abs().fract(), next().abs().fract() * 0.5);
            let expected = barycentric_point(corners, u, v);
            let got = barycentric_point_with(corners, u, v, triangle_test_error(corners));
            assert_eq!(
                [expected.0.to_array(), expected.1.to_array()].map(|a| a.map(f32::to_bits)),
                [got.0.to_array(), got.1.to_array()].map(|a| a.map(f32::to_bits)),
                "{corners:?} {u} {v}"
            );
        }
        // The control: a different error term changes the bound.
        let corners = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let got = barycentric_point_with(corners, 0.25, 0.25, 0.0);
        assert_ne!(got.1, barycentric_point(corners, 0.25, 0.25).1);
    }
}
