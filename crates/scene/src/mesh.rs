//! The scene's triangles as SoA columns, in world space.

use glam::{Vec2, Vec3};

/// All triangles of a scene, in world space.
///
/// Invariants:
/// - `indices[t]` index `positions` and `normals`, which have equal length;
/// - `normals[v]` is a unit shading normal, or `Vec3::ZERO` where the file gave none (then the
///   geometric normal shades);
/// - `shape[t]` is the shape that owns triangle t; a shape's triangles are contiguous;
/// - the front face of a triangle is counter-clockwise: its geometric normal is
///   (p1 − p0) × (p2 − p0), and a one-sided emitter emits on that side;
/// - `uvs` is empty unless some shape has a textured material (then nothing else pays for it);
///   otherwise it has one entry per triangle, the corners' texture coordinates in the order of
///   `indices[t]`, and triangles whose file gave none hold [`BARYCENTRIC_UVS`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (world units).
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals (unit, or zero for none).
    pub normals: Vec<Vec3>,
    /// Vertex indices per triangle.
    pub indices: Vec<[u32; 3]>,
    /// Owning shape per triangle.
    pub shape: Vec<u32>,
    /// Texture coordinates per triangle corner (u along an image row, v down its rows), or
    /// empty.
    pub uvs: Vec<[Vec2; 3]>,
}

/// The corner uvs of a triangle without texture coordinates: (0, 0), (1, 0), (0, 1), so that
/// its uv at barycentrics (u, v) is (u, v), as in Mitsuba's meshes.
pub const BARYCENTRIC_UVS: [Vec2; 3] = [Vec2::ZERO, Vec2::X, Vec2::Y];

impl TriangleMesh {
    /// Number of triangles.
    #[inline]
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three corners of triangle `t`.
    #[inline]
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        // Indexed one by one: `array::map` was sometimes left out of line (a call per use).
        let [a, b, c] = self.indices[t];
        let p = &self.positions;
        [p[a as usize], p[b as usize], p[c as usize]]
    }

    /// Area of triangle `t` (world units²).
    #[inline]
    pub fn area(&self, t: usize) -> f32 {
        let [p0, p1, p2] = self.corners(t);
        0.5 * (p1 - p0).cross(p2 - p0).length()
    }

    /// Unit geometric normal of triangle `t` (front = counter-clockwise side); zero if degenerate.
    #[inline]
    pub fn geometric_normal(&self, t: usize) -> Vec3 {
        triangle_normal(self.corners(t))
    }

    /// The shading normal at barycentrics (u, v) of triangle `t` (weights 1−u−v, u, v on its
    /// corners), falling back to the geometric normal where vertex normals are missing.
    #[inline]
    pub fn shading_normal(&self, t: usize, u: f32, v: f32) -> Vec3 {
        let [a, b, c] = self.indices[t].map(|i| self.normals[i as usize]);
        if a == Vec3::ZERO || b == Vec3::ZERO || c == Vec3::ZERO {
            return self.geometric_normal(t);
        }
        let n = (1.0 - u - v) * a + u * b + v * c;
        let n = n.normalize_or_zero();
        if n == Vec3::ZERO {
            self.geometric_normal(t)
        } else {
            n
        }
    }

    /// Texture coordinates at barycentrics (u, v) of triangle `t` (weights 1−u−v, u, v on its
    /// corners); (u, v) itself where the mesh stores none.
    #[inline]
    pub fn uv(&self, t: usize, u: f32, v: f32) -> Vec2 {
        match self.uvs.get(t) {
            Some([a, b, c]) => (1.0 - u - v) * *a + u * *b + v * *c,
            None => Vec2::new(u, v),
        }
    }
}

/// Unit normal of the triangle with corners `[p0, p1, p2]` on its counter-clockwise (front)
/// side, (p1 − p0) × (p2 − p0) normalised; zero if the triangle is degenerate.
#[inline]
pub fn triangle_normal([p0, p1, p2]: [Vec3; 3]) -> Vec3 {
    (p1 - p0).cross(p2 - p0).normalize_or_zero()
}
