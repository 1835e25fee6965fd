//! Mitsuba's built-in shapes as triangles in their own coordinates: `rectangle` ([−1, 1]² at
//! z = 0, front +z), `cube` ([−1, 1]³, fronts outwards) and `sphere` (unit, tessellated).

use glam::Vec3;

/// Triangles in a shape's own coordinates.
///
/// Invariant: `normals` is empty or has one unit normal per position; every triangle is
/// counter-clockwise seen from its front (outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LocalMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals, or empty (flat shading).
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
}

/// Longitude segments of the tessellated sphere (see docs/mitsuba-import.md).
pub const SPHERE_SEGMENTS: u32 = 256;
/// Latitude rings of the tessellated sphere.
pub const SPHERE_RINGS: u32 = 128;

/// Mitsuba's `rectangle`: two triangles spanning [−1, 1]² in z = 0, facing +z.
pub fn rectangle() -> LocalMesh {
    LocalMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: Vec::new(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// Mitsuba's `cube`: [−1, 1]³, four vertices and two triangles per face, flat, outward.
pub fn cube() -> LocalMesh {
    let mut mesh = LocalMesh::default();
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for a in 0..3 {
        for sign in [1.0f32, -1.0] {
            let n = sign * axes[a];
            // u × v = n, so (−u−v, u−v, u+v, −u+v) runs counter-clockwise seen from outside.
            let (u, v) = if sign > 0.0 {
                (axes[(a + 1) % 3], axes[(a + 2) % 3])
            } else {
                (axes[(a + 2) % 3], axes[(a + 1) % 3])
            };
            let base = mesh.positions.len() as u32;
            mesh.positions
                .extend([n - u - v, n + u - v, n + u + v, n - u + v]);
            mesh.indices
                .extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
        }
    }
    mesh
}

/// The unit sphere as a latitude–longitude mesh of [`SPHERE_SEGMENTS`] × [`SPHERE_RINGS`] with
/// its exact normals at the vertices.
///
/// Fineness: a facet spans at most Δ = π/128 in latitude and in longitude, so its flat centre
/// lies within r(1 − cos²(Δ/2)) ≈ rΔ²/4 ≈ 1.5·10⁻⁴ r of the true sphere, so a sphere that fills a 1024-pixel image (r ≈ 512
/// pixels) moves its silhouette by under 0.08 pixel, and its area (hence an emitting sphere's
/// power) is low by 1.3·10⁻⁴; the interpolated normals shade it smoothly.
pub fn sphere() -> LocalMesh {
    let (segments, rings) = (SPHERE_SEGMENTS, SPHERE_RINGS);
    let mut positions = vec![Vec3::Z];
    for i in 1..rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            positions.push(Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ));
        }
    }
    positions.push(-Vec3::Z);
    let bottom = positions.len() as u32 - 1;
    let ring = |i: u32, j: u32| 1 + (i - 1) * segments + j % segments;
    let mut indices = Vec::new();
    for j in 0..segments {
        indices.push([0, ring(1, j), ring(1, j + 1)]);
        for i in 1..rings - 1 {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            indices.push([a, c, d]);
            indices.push([a, d, b]);
        }
        indices.push([ring(rings - 1, j), bottom, ring(rings - 1, j + 1)]);
    }
    LocalMesh {
        normals: positions.clone(),
        positions,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle must face away from the shape's centre (the origin).
    fn assert_outward(mesh: &LocalMesh) {
        for (t, &[a, b, c]) in mesh.indices.iter().enumerate() {
            let [p0, p1, p2] = [a, b, c].map(|i| mesh.positions[i as usize]);
            let n = (p1 - p0).cross(p2 - p0);
            assert!(n.length() > 0.0, "triangle {t} is degenerate");
            assert!(n.dot(p0 + p1 + p2) > 0.0, "triangle {t} faces inwards");
        }
    }

    fn area(mesh: &LocalMesh) -> f64 {
        mesh.indices
            .iter()
            .map(|&[a, b, c]| {
                let [p0, p1, p2] = [a, b, c].map(|i| mesh.positions[i as usize].as_dvec3());
                0.5 * (p1 - p0).cross(p2 - p0).length()
            })
            .sum()
    }

    #[test]
    fn cube_faces_point_outwards_and_cover_the_surface() {
        let cube = cube();
        assert_eq!(cube.indices.len(), 12);
        assert_outward(&cube);
        assert!((area(&cube) - 24.0).abs() < 1e-9);
    }

    #[test]
    fn rectangle_faces_plus_z() {
        let r = rectangle();
        let [p0, p1, p2] = r.indices[0].map(|i| r.positions[i as usize]);
        assert_eq!((p1 - p0).cross(p2 - p0).normalize(), Vec3::Z);
        assert!((area(&r) - 4.0).abs() < 1e-9);
    }

    #[test]
    fn sphere_is_closed_outward_and_close_to_the_true_area() {
        let s = sphere();
        assert_outward(&s);
        let rel = area(&s) / (4.0 * std::f64::consts::PI) - 1.0;
        assert!((-1.5e-4..0.0).contains(&rel), "relative area error {rel:e}");
        // Closed: every edge is shared by exactly two triangles, in opposite directions.
        let mut edges = std::collections::HashMap::new();
        for &[a, b, c] in &s.indices {
            for e in [(a, b), (b, c), (c, a)] {
                *edges.entry(e).or_insert(0) += 1;
            }
        }
        assert!(
            edges
                .iter()
                .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
        );
    }
}
