//! Mitsuba's built-in shapes as triangles in their own coordinates: `rectangle` ([−1, 1]² at
//! z = 0, front +z), `cube` ([−1, 1]³, fronts outwards) and `sphere` (unit, tessellated),
//! with Mitsuba's texture coordinates (probed from Mitsuba 3.9.1's own intersections).

use glam::{Vec2, Vec3};

/// Triangles in a shape's own coordinates.
///
/// Invariant: `normals` is empty or has one unit normal per position; `uvs` is empty or has
/// the corner texture coordinates of every triangle (in the order of its indices); every
/// triangle is counter-clockwise seen from its front (outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LocalMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals, or empty (flat shading).
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
    /// Per-corner texture coordinates, or empty.
    pub uvs: Vec<[Vec2; 3]>,
}

impl LocalMesh {
    /// Per-corner uvs from one uv per vertex.
    pub fn corner_uvs(&self, per_vertex: &[Vec2]) -> Vec<[Vec2; 3]> {
        self.indices
            .iter()
            .map(|t| t.map(|i| per_vertex[i as usize]))
            .collect()
    }
}

/// Longitude segments of the tessellated sphere (see docs/mitsuba-import.md).
pub const SPHERE_SEGMENTS: u32 = 256;
/// Latitude rings of the tessellated sphere.
pub const SPHERE_RINGS: u32 = 128;

/// Mitsuba's `rectangle`: two triangles spanning [−1, 1]² in z = 0, facing +z, with
/// uv = ((x + 1)/2, (y + 1)/2).
pub fn rectangle() -> LocalMesh {
    let mut mesh = LocalMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: Vec::new(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        uvs: Vec::new(),
    };
    let per_vertex: Vec<Vec2> = mesh
        .positions
        .iter()
        .map(|p| (p.truncate() + 1.0) * 0.5)
        .collect();
    mesh.uvs = mesh.corner_uvs(&per_vertex);
    mesh
}

/// Mitsuba's uv on the cube face with outward normal `sign`·axis `a`, at corner `p`: each face
/// maps [−1, 1]² onto [0, 1]² with its own orientation (as Mitsuba 3.9.1 reports).
fn cube_uv(a: usize, sign: f32, p: Vec3) -> Vec2 {
    let half = |t: f32| (t + 1.0) * 0.5;
    let flip = |t: f32| (1.0 - t) * 0.5;
    match (a, sign > 0.0) {
        (0, true) => Vec2::new(half(p.y), flip(p.z)),
        (0, false) => Vec2::new(half(p.y), half(p.z)),
        (1, true) => Vec2::new(flip(p.x), flip(p.z)),
        (1, false) => Vec2::new(half(p.z), half(p.x)),
        (_, true) => Vec2::new(half(p.y), half(p.x)),
        (_, false) => Vec2::new(flip(p.y), half(p.x)),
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
            let corners = [n - u - v, n + u - v, n + u + v, n - u + v];
            let uv = corners.map(|p| cube_uv(a, sign, p));
            mesh.positions.extend(corners);
            mesh.indices
                .extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
            mesh.uvs
                .extend([[uv[0], uv[1], uv[2]], [uv[0], uv[2], uv[3]]]);
        }
    }
    mesh
}

/// The unit sphere as a latitude–longitude mesh of [`SPHERE_SEGMENTS`] × [`SPHERE_RINGS`] with
/// its exact normals at the vertices, and Mitsuba's uv = (φ/2π, θ/π) at each corner (u = 1 on
/// the far side of the seam; a pole corner takes the u of its triangle's middle).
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
    let uv = |i: u32, j: u32| Vec2::new(j as f32 / segments as f32, i as f32 / rings as f32);
    let pole =
        |i: u32, j: u32| Vec2::new((j as f32 + 0.5) / segments as f32, i as f32 / rings as f32);
    let mut indices = Vec::new();
    let mut uvs = Vec::new();
    for j in 0..segments {
        indices.push([0, ring(1, j), ring(1, j + 1)]);
        uvs.push([pole(0, j), uv(1, j), uv(1, j + 1)]);
        for i in 1..rings - 1 {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            indices.push([a, c, d]);
            uvs.push([uv(i, j), uv(i + 1, j), uv(i + 1, j + 1)]);
            indices.push([a, d, b]);
            uvs.push([uv(i, j), uv(i + 1, j + 1), uv(i, j + 1)]);
        }
        indices.push([ring(rings - 1, j), bottom, ring(rings - 1, j + 1)]);
        uvs.push([uv(rings - 1, j), pole(rings, j), uv(rings - 1, j + 1)]);
    }
    LocalMesh {
        normals: positions.clone(),
        positions,
        indices,
        uvs,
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

    /// The uv at the centroid of the triangle of `mesh` that a ray from the origin through
    /// the direction `d` crosses (the triangles are convex around the origin).
    fn uv_towards(mesh: &LocalMesh, d: Vec3) -> Vec2 {
        for (t, &[a, b, c]) in mesh.indices.iter().enumerate() {
            let [p0, p1, p2] = [a, b, c].map(|i| mesh.positions[i as usize]);
            // Solve o + s·d = p0 + u(p1 − p0) + v(p2 − p0) (Möller–Trumbore).
            let (e1, e2) = (p1 - p0, p2 - p0);
            let pv = d.cross(e2);
            let det = e1.dot(pv);
            if det.abs() < 1e-12 {
                continue;
            }
            let tv = -p0;
            let u = tv.dot(pv) / det;
            let qv = tv.cross(e1);
            let v = d.dot(qv) / det;
            let s = e2.dot(qv) / det;
            if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && s > 0.0 {
                let [ua, ub, uc] = mesh.uvs[t];
                return (1.0 - u - v) * ua + u * ub + v * uc;
            }
        }
        panic!("no triangle towards {d}");
    }

    fn near(a: Vec2, b: [f32; 2], tol: f32) -> bool {
        (a - Vec2::from(b)).abs().max_element() < tol
    }

    /// Values Mitsuba 3.9.1 reported for rays hitting its own shapes at these points (printed to
    /// four places, so some look like 1/π and 2/π: θ = 1 and 2 give v = θ/π).
    #[test]
    #[allow(clippy::approx_constant)]
    fn uvs_match_mitsubas_shapes() {
        // The rectangle's uv is affine in the position, so its corners settle it: Mitsuba
        // gives (0.05, 0.05) at (−0.9, −0.9) and (0.75, 0.5) at (0.5, 0).
        let r = rectangle();
        for (t, corners) in r.indices.iter().zip(&r.uvs) {
            for (&i, &uv) in t.iter().zip(corners) {
                let p = r.positions[i as usize];
                assert!(
                    near(uv, [(p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0], 1e-7),
                    "{p}: {uv}"
                );
            }
        }
        let c = cube();
        // (face axis, sign, the two other coordinates in axis order a+1, a+2) → Mitsuba's uv.
        let cases = [
            (0, 1.0, [0.9, -0.9], [0.95, 0.95]),
            (0, -1.0, [0.9, -0.9], [0.95, 0.05]),
            (1, 1.0, [0.9, -0.9], [0.95, 0.05]),
            (1, -1.0, [0.9, -0.9], [0.95, 0.05]),
            (2, 1.0, [0.9, -0.9], [0.05, 0.95]),
            (2, -1.0, [0.9, -0.9], [0.95, 0.95]),
            (2, -1.0, [-0.9, 0.9], [0.05, 0.05]),
            (1, 1.0, [0.9, 0.9], [0.05, 0.05]),
        ];
        for (a, sign, [p, q], want) in cases {
            let mut d = Vec3::ZERO;
            d[a] = sign;
            d[(a + 1) % 3] = p;
            d[(a + 2) % 3] = q;
            let got = uv_towards(&c, d);
            assert!(
                near(got, want, 1e-5),
                "cube face {a} {sign} at {p} {q}: {got}"
            );
        }
        let s = sphere();
        // (θ, φ) → Mitsuba's uv (φ/2π wrapped to [0, 1), θ/π).
        for (theta, phi, want) in [
            (1.0f32, 0.5f32, [0.0796, 0.3183]),
            (2.0, 2.0, [0.3183, 0.6366]),
            (1.5, 4.0, [0.6366, 0.4775]),
            (1.5, -0.5, [0.9204, 0.4775]),
        ] {
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let got = uv_towards(&s, d);
            assert!(near(got, want, 2e-4), "sphere θ {theta} φ {phi}: {got}");
        }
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
