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

/// Segments around the tessellated `disk` and `cylinder`.
pub const ROUND_SEGMENTS: u32 = 256;

/// The radius of a regular polygon of `n` sides whose area is that of the unit disk:
/// (n/2)·R²·sin(2π/n) = π (an emitting disk keeps its power; its rim lies within
/// ~(π/n)²/2 ≈ 7.5·10⁻⁵ of the circle).
fn equal_area_radius(n: u32) -> f32 {
    let n = n as f64;
    (2.0 * std::f64::consts::PI / (n * (std::f64::consts::TAU / n).sin())).sqrt() as f32
}

/// The radius of a regular `n`-gon whose perimeter is the unit circle's: 2nR·sin(π/n) = 2π (a
/// cylinder's side keeps its area, so an emitting tube its power).
fn equal_perimeter_radius(n: u32) -> f32 {
    let n = n as f64;
    (std::f64::consts::PI / (n * (std::f64::consts::PI / n).sin())) as f32
}

/// The point at angle 2πj/n on the circle of radius `r` in z = `z`.
fn on_circle(j: u32, n: u32, r: f32, z: f32) -> Vec3 {
    let phi = std::f32::consts::TAU * (j % n) as f32 / n as f32;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Mitsuba's `disk`: the unit disk in z = 0, front +z, as a fan of [`ROUND_SEGMENTS`]
/// triangles of the unit disk's area ([`equal_area_radius`]), flat, with Mitsuba's
/// uv = (r, φ/2π) (v = 1 on the far side of the seam; the centre corner takes its triangle's
/// middle v).
pub fn disk() -> LocalMesh {
    let n = ROUND_SEGMENTS;
    let radius = equal_area_radius(n);
    let mut positions = vec![Vec3::ZERO];
    positions.extend((0..n).map(|j| on_circle(j, n, radius, 0.0)));
    let rim = |j: u32| 1 + j % n;
    let v = |j: u32| j as f32 / n as f32;
    let indices = (0..n).map(|j| [0, rim(j), rim(j + 1)]).collect();
    let uvs = (0..n)
        .map(|j| {
            let centre = Vec2::new(0.0, (j as f32 + 0.5) / n as f32);
            [centre, Vec2::new(1.0, v(j)), Vec2::new(1.0, v(j + 1))]
        })
        .collect();
    LocalMesh {
        positions,
        normals: Vec::new(),
        indices,
        uvs,
    }
}

/// Mitsuba's `cylinder` before its `p0`, `p1` and `radius`: the open unit tube about the z
/// axis from z = 0 to z = 1, fronts outwards, as [`ROUND_SEGMENTS`] quads of the tube's side
/// area ([`equal_perimeter_radius`]) with the exact radial normals at the vertices and
/// Mitsuba's uv = (φ/2π, z) (u = 1 on the far side of the seam).
pub fn cylinder() -> LocalMesh {
    let n = ROUND_SEGMENTS;
    let radius = equal_perimeter_radius(n);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for j in 0..n {
        for z in [0.0, 1.0] {
            positions.push(on_circle(j, n, radius, z));
            normals.push(on_circle(j, n, 1.0, 0.0));
        }
    }
    let at = |j: u32, top: u32| 2 * (j % n) + top;
    let uv = |j: u32, top: u32| Vec2::new(j as f32 / n as f32, top as f32);
    let mut indices = Vec::new();
    let mut uvs = Vec::new();
    for j in 0..n {
        indices.push([at(j, 0), at(j + 1, 0), at(j + 1, 1)]);
        uvs.push([uv(j, 0), uv(j + 1, 0), uv(j + 1, 1)]);
        indices.push([at(j, 0), at(j + 1, 1), at(j, 1)]);
        uvs.push([uv(j, 0), uv(j + 1, 1), uv(j, 1)]);
    }
    LocalMesh {
        positions,
        normals,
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

    /// The uv at the centroid of the triangle of `mesh` whose xy-projection contains `q` (for
    /// the disk, flat in z = 0).
    fn uv_in_plane(mesh: &LocalMesh, q: Vec2) -> Vec2 {
        for (t, &[a, b, c]) in mesh.indices.iter().enumerate() {
            let [p0, p1, p2] = [a, b, c].map(|i| mesh.positions[i as usize].truncate());
            let cross = |u: Vec2, v: Vec2| u.x * v.y - u.y * v.x;
            let inside = [(p0, p1), (p1, p2), (p2, p0)]
                .iter()
                .all(|&(u, v)| cross(v - u, q - u) >= 0.0);
            if inside {
                let [u0, u1, u2] = mesh.uvs[t];
                return (u0 + u1 + u2) / 3.0;
            }
        }
        panic!("no triangle under {q}")
    }

    #[test]
    fn disk_faces_plus_z_with_the_unit_disks_area_and_mitsubas_uv() {
        let d = disk();
        for &[a, b, c] in &d.indices {
            let [p0, p1, p2] = [a, b, c].map(|i| d.positions[i as usize]);
            assert!((p1 - p0).cross(p2 - p0).z > 0.0, "a triangle faces -z");
        }
        let rel = area(&d) / std::f64::consts::PI - 1.0;
        assert!(rel.abs() < 1e-6, "relative area error {rel:e}");
        // Mitsuba 3.9.1's uv = (r, φ/2π): (0.5, 0.25) at (0, 0.5), (0.3, 0.75) at (0, −0.3);
        // at a triangle's centroid r is 2/3 of the rim's and v the triangle's middle.
        for (q, v) in [(Vec2::new(0.0, 0.5), 0.25), (Vec2::new(0.0, -0.3), 0.75)] {
            let got = uv_in_plane(&d, q);
            assert!(near(got, [2.0 / 3.0, v], 2.0 / 256.0), "disk at {q}: {got}");
        }
    }

    #[test]
    fn cylinder_faces_outward_with_the_tubes_area_and_mitsubas_uv() {
        let c = cylinder();
        for &[a, b, t] in &c.indices {
            let [p0, p1, p2] = [a, b, t].map(|i| c.positions[i as usize]);
            let n = (p1 - p0).cross(p2 - p0);
            let radial = (p0 + p1 + p2).truncate().extend(0.0);
            assert!(n.dot(radial) > 0.0, "a triangle faces inwards");
        }
        let rel = area(&c) / std::f64::consts::TAU - 1.0;
        assert!(rel.abs() < 1e-6, "relative area error {rel:e}");
        // Mitsuba 3.9.1's uv = (φ/2π, z): (0.25, 0.5) at +y, z = 0.5; (0.75, 0.1) at −y.
        for (d, want) in [
            (Vec3::new(0.0, 1.0, 0.5), [0.25, 0.5]),
            (Vec3::new(0.0, -1.0, 0.1), [0.75, 0.1]),
            (Vec3::new(-1.0, 0.0, 0.75), [0.5, 0.75]),
        ] {
            // The quad column straddling direction d: the centroid uv of the triangles there.
            let phi = d.y.atan2(d.x).rem_euclid(std::f32::consts::TAU);
            let j = (phi / std::f32::consts::TAU * ROUND_SEGMENTS as f32) as usize;
            let [u0, u1, u2] = c.uvs[2 * j];
            let centroid = (u0 + u1 + u2) / 3.0;
            assert!(
                (centroid.x - want[0]).abs() < 2.0 / 256.0,
                "cylinder at {d}: {centroid}"
            );
            // The normals are the exact radial ones.
            let n = c.normals[c.indices[2 * j][0] as usize];
            assert!((n.length() - 1.0).abs() < 1e-6 && n.z == 0.0);
        }
    }
}
