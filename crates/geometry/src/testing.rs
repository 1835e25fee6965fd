//! Test helpers: a tiny RNG, meshes and the brute-force reference.

use std::collections::HashMap;

use glam::{Vec3, vec3};

use crate::triangle::{WatertightRay, intersect, is_degenerate};
use crate::{Hit, Ray};

/// SplitMix64 (Steele, Lea and Flood 2014): deterministic, seedable, good enough for tests.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn vec3(&mut self, lo: f32, hi: f32) -> Vec3 {
        vec3(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// Uniform on the unit sphere.
    pub fn direction(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f32::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        vec3(r * phi.cos(), r * phi.sin(), z)
    }

    /// A point on triangle `p` with barycentrics (1-u-v, u, v).
    pub fn on_triangle(&mut self, p: [Vec3; 3]) -> Vec3 {
        let (mut u, mut v) = (self.f32(), self.f32());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        (1.0 - u - v) * p[0] + u * p[1] + v * p[2]
    }
}

/// An indexed mesh.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub indices: Vec<[u32; 3]>,
}

impl Mesh {
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        self.indices[i].map(|v| self.positions[v as usize])
    }

    pub fn transformed(&self, scale: f32, translate: Vec3) -> Self {
        Self {
            positions: self
                .positions
                .iter()
                .map(|&p| p * scale + translate)
                .collect(),
            indices: self.indices.clone(),
        }
    }

    /// Every edge once, as vertex pairs.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        let mut edges: Vec<[u32; 2]> = self
            .indices
            .iter()
            .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
            .map(|[a, b]| [a.min(b), a.max(b)])
            .collect();
        edges.sort_unstable();
        edges.dedup();
        edges
    }
}

/// A closed unit icosphere: the icosahedron with every triangle split in four `subdivisions`
/// times, new vertices shared between neighbours and pushed onto the sphere.
pub fn icosphere(subdivisions: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut positions: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .map(|p| Vec3::from(p).normalize())
    .to_vec();
    let mut indices: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut mid = |a: u32, b: u32, positions: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let p = (positions[a as usize] + positions[b as usize]).normalize();
                positions.push(p);
                positions.len() as u32 - 1
            })
        };
        let mut next = Vec::with_capacity(indices.len() * 4);
        for [a, b, c] in indices {
            let ab = mid(a, b, &mut positions);
            let bc = mid(b, c, &mut positions);
            let ca = mid(c, a, &mut positions);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        indices = next;
    }
    Mesh { positions, indices }
}

/// A random soup of `n` triangles at scale `scale` around `center`: vertices come from a shared
/// pool (so triangles share edges and vertices), and some triangles are degenerate on purpose
/// (a repeated vertex, or three exactly collinear vertices).
pub fn random_mesh(rng: &mut Rng, n: usize, scale: f32, center: Vec3) -> Mesh {
    let pool = (n / 2).max(3);
    let mut positions: Vec<Vec3> = (0..pool)
        .map(|_| center + scale * rng.vec3(-1.0, 1.0))
        .collect();
    let mut indices = Vec::with_capacity(n);
    for _ in 0..n {
        let pick = |rng: &mut Rng| rng.below(pool) as u32;
        match rng.below(20) {
            0 => {
                let a = pick(rng);
                indices.push([a, a, pick(rng)]);
            }
            1 => {
                // p, p + d, p + 2d with d a small power-of-two multiple: exactly collinear.
                let p = positions[pick(rng) as usize];
                let d = vec3(1.0, 2.0, -1.0) * (scale / 64.0);
                let first = positions.len() as u32;
                positions.extend([p, p + d, p + 2.0 * d]);
                indices.push([first, first + 1, first + 2]);
            }
            2..=9 => {
                // Small triangles near a pool vertex, for a mix of sizes.
                let p = positions[pick(rng) as usize];
                let first = positions.len() as u32;
                let s = scale * 0.05;
                positions.extend([p, p + s * rng.vec3(-1.0, 1.0), p + s * rng.vec3(-1.0, 1.0)]);
                let shared = pick(rng);
                indices.push([
                    first,
                    first + 1,
                    if rng.below(2) == 0 { shared } else { first + 2 },
                ]);
            }
            _ => indices.push([pick(rng), pick(rng), pick(rng)]),
        }
    }
    Mesh { positions, indices }
}

/// The reference: every non-degenerate triangle tested, the nearest kept, ties to the smallest id.
pub fn brute_force(mesh: &Mesh, ray: &Ray) -> Option<Hit> {
    if !ray.is_valid() {
        return None;
    }
    let wray = WatertightRay::new(ray.origin, ray.direction);
    let mut best: Option<Hit> = None;
    for i in 0..mesh.indices.len() {
        let [a, b, c] = mesh.triangle(i);
        if is_degenerate(a, b, c) {
            continue;
        }
        if let Some(h) = intersect(&wray, a, b, c, ray.tmin, ray.tmax)
            && best.is_none_or(|b| h.t < b.t)
        {
            best = Some(Hit {
                t: h.t,
                triangle: i as u32,
                u: h.u,
                v: h.v,
                instance: crate::NO_INSTANCE,
            });
        }
    }
    best
}

/// The reference's answer for one given triangle.
pub fn brute_force_one(mesh: &Mesh, ray: &Ray, i: u32) -> Option<f32> {
    let [a, b, c] = mesh.triangle(i as usize);
    let wray = WatertightRay::new(ray.origin, ray.direction);
    (!is_degenerate(a, b, c))
        .then(|| intersect(&wray, a, b, c, ray.tmin, ray.tmax))
        .flatten()
        .map(|h| h.t)
}
