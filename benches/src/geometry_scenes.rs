//! Meshes and fixed-seed ray sets for the `geometry` bench, generated in code.
//!
//! - [`cornell`]: a Cornell-like room of 32 triangles;
//! - [`displaced_sphere`]: a cube-sphere of 99 372 triangles with a sinusoidal displacement;
//! - [`terrain`]: a 1 002 528-triangle height field.
//!
//! Ray sets (2^20 rays each): [`primary_rays`] from a pinhole camera at 1024 × 1024,
//! [`incoherent_rays`] leaving surface points (chosen by area) in cosine-distributed directions,
//! and [`shadow_rays`] between pairs of surface points.

use std::f32::consts::TAU;

use glam::{Vec3, vec3};
use radiant_geometry::{Ray, RayBatch, offset_ray_origin, shadow_ray};

/// Number of rays in every set.
pub const RAYS: usize = 1 << 20;

/// An indexed triangle mesh with a camera to look at it.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Short name used in bench ids.
    pub name: &'static str,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles; the counter-clockwise side is the front.
    pub indices: Vec<[u32; 3]>,
    /// Camera position.
    pub eye: Vec3,
    /// Camera target.
    pub look_at: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y: f32,
}

impl Scene {
    /// Vertices of triangle `i`.
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        self.indices[i].map(|v| self.positions[v as usize])
    }
}

/// SplitMix64: a small deterministic generator for fixed-seed ray sets.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn push_quad(s: &mut Scene, a: Vec3, b: Vec3, c: Vec3, d: Vec3) {
    let first = s.positions.len() as u32;
    s.positions.extend([a, b, c, d]);
    s.indices
        .extend([[first, first + 1, first + 2], [first, first + 2, first + 3]]);
}

/// An axis-aligned box as five quads (no bottom), faces pointing outward.
fn push_block(s: &mut Scene, lo: Vec3, hi: Vec3) {
    let p = |x: f32, y: f32, z: f32| vec3(x, y, z);
    let (a, b) = (lo, hi);
    push_quad(
        s,
        p(a.x, b.y, a.z),
        p(a.x, b.y, b.z),
        p(b.x, b.y, b.z),
        p(b.x, b.y, a.z),
    );
    push_quad(
        s,
        p(a.x, a.y, b.z),
        p(b.x, a.y, b.z),
        p(b.x, b.y, b.z),
        p(a.x, b.y, b.z),
    );
    push_quad(
        s,
        p(b.x, a.y, a.z),
        p(a.x, a.y, a.z),
        p(a.x, b.y, a.z),
        p(b.x, b.y, a.z),
    );
    push_quad(
        s,
        p(b.x, a.y, b.z),
        p(b.x, a.y, a.z),
        p(b.x, b.y, a.z),
        p(b.x, b.y, b.z),
    );
    push_quad(
        s,
        p(a.x, a.y, a.z),
        p(a.x, a.y, b.z),
        p(a.x, b.y, b.z),
        p(a.x, b.y, a.z),
    );
}

/// A Cornell-like room (floor, ceiling, three walls, a ceiling light, two blocks): 32 triangles.
pub fn cornell() -> Scene {
    let mut s = Scene {
        name: "cornell",
        positions: Vec::new(),
        indices: Vec::new(),
        eye: vec3(0.5, 0.5, 1.9),
        look_at: vec3(0.5, 0.5, 0.0),
        fov_y: 40.0,
    };
    let p = |x: f32, y: f32, z: f32| vec3(x, y, z);
    // Room faces point inward.
    push_quad(
        &mut s,
        p(0.0, 0.0, 0.0),
        p(0.0, 0.0, 1.0),
        p(1.0, 0.0, 1.0),
        p(1.0, 0.0, 0.0),
    );
    push_quad(
        &mut s,
        p(0.0, 1.0, 0.0),
        p(1.0, 1.0, 0.0),
        p(1.0, 1.0, 1.0),
        p(0.0, 1.0, 1.0),
    );
    push_quad(
        &mut s,
        p(0.0, 0.0, 0.0),
        p(1.0, 0.0, 0.0),
        p(1.0, 1.0, 0.0),
        p(0.0, 1.0, 0.0),
    );
    push_quad(
        &mut s,
        p(0.0, 0.0, 0.0),
        p(0.0, 1.0, 0.0),
        p(0.0, 1.0, 1.0),
        p(0.0, 0.0, 1.0),
    );
    push_quad(
        &mut s,
        p(1.0, 0.0, 0.0),
        p(1.0, 0.0, 1.0),
        p(1.0, 1.0, 1.0),
        p(1.0, 1.0, 0.0),
    );
    push_quad(
        &mut s,
        p(0.4, 0.999, 0.4),
        p(0.6, 0.999, 0.4),
        p(0.6, 0.999, 0.6),
        p(0.4, 0.999, 0.6),
    );
    push_block(&mut s, vec3(0.55, 0.0, 0.55), vec3(0.85, 0.3, 0.85));
    push_block(&mut s, vec3(0.15, 0.0, 0.2), vec3(0.45, 0.6, 0.5));
    s
}

/// A cube-sphere (`91 × 91` quads per face) of radius about 1 with a sinusoidal displacement:
/// 99 372 triangles.
pub fn displaced_sphere() -> Scene {
    const N: u32 = 91;
    let mut s = Scene {
        name: "sphere100k",
        positions: Vec::new(),
        indices: Vec::new(),
        eye: vec3(0.0, 0.3, 3.2),
        look_at: Vec3::ZERO,
        fov_y: 45.0,
    };
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for face in 0..6 {
        let (n, u, v) = (axes[face % 3], axes[(face + 1) % 3], axes[(face + 2) % 3]);
        let (n, u) = if face >= 3 { (-n, -u) } else { (n, u) };
        let first = s.positions.len() as u32;
        for j in 0..=N {
            for i in 0..=N {
                let a = 2.0 * i as f32 / N as f32 - 1.0;
                let b = 2.0 * j as f32 / N as f32 - 1.0;
                let d = (n + a * u + b * v).normalize();
                let r = 1.0 + 0.08 * (9.0 * d.x).sin() * (7.0 * d.y).sin() * (8.0 * d.z).sin();
                s.positions.push(r * d);
            }
        }
        for j in 0..N {
            for i in 0..N {
                let k = first + j * (N + 1) + i;
                s.indices.push([k, k + 1, k + N + 2]);
                s.indices.push([k, k + N + 2, k + N + 1]);
            }
        }
    }
    s
}

/// A `709 × 709`-vertex height field over `[-1, 1]^2`: 1 002 528 triangles.
pub fn terrain() -> Scene {
    const N: u32 = 708;
    let mut s = Scene {
        name: "terrain1m",
        positions: Vec::with_capacity(((N + 1) * (N + 1)) as usize),
        indices: Vec::with_capacity((2 * N * N) as usize),
        eye: vec3(0.0, 0.9, 1.6),
        look_at: vec3(0.0, 0.0, -0.2),
        fov_y: 50.0,
    };
    for j in 0..=N {
        for i in 0..=N {
            let x = 2.0 * i as f32 / N as f32 - 1.0;
            let z = 2.0 * j as f32 / N as f32 - 1.0;
            let mut h = 0.0;
            let mut f = 3.0;
            let mut amp = 0.12;
            for _ in 0..5 {
                h += amp * (f * x + 1.3 * f * z).sin() * (0.7 * f * x - f * z).cos();
                f *= 2.1;
                amp *= 0.5;
            }
            s.positions.push(vec3(x, h, z));
        }
    }
    for j in 0..N {
        for i in 0..N {
            let k = j * (N + 1) + i;
            s.indices.push([k, k + N + 1, k + 1]);
            s.indices.push([k + 1, k + N + 1, k + N + 2]);
        }
    }
    s
}

/// 1024 × 1024 pinhole camera rays, one per pixel, jittered within the pixel.
pub fn primary_rays(s: &Scene) -> RayBatch {
    let mut rng = Rng(1);
    let forward = (s.look_at - s.eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let half = (s.fov_y.to_radians() / 2.0).tan();
    let mut rays = RayBatch::with_capacity(RAYS);
    for y in 0..1024 {
        for x in 0..1024 {
            let px = (2.0 * (x as f32 + rng.next()) / 1024.0 - 1.0) * half;
            let py = (1.0 - 2.0 * (y as f32 + rng.next()) / 1024.0) * half;
            rays.push(&Ray::new(
                s.eye,
                (forward + px * right + py * up).normalize(),
            ));
        }
    }
    rays
}

/// Picks triangles by area: returns `(point, unit geometric normal)` samples.
struct SurfaceSampler<'a> {
    scene: &'a Scene,
    cdf: Vec<f64>,
}

impl<'a> SurfaceSampler<'a> {
    fn new(scene: &'a Scene) -> Self {
        let mut total = 0.0;
        let cdf = (0..scene.indices.len())
            .map(|i| {
                let [a, b, c] = scene.triangle(i);
                total += 0.5 * (b - a).cross(c - a).length() as f64;
                total
            })
            .collect();
        Self { scene, cdf }
    }

    fn sample(&self, rng: &mut Rng) -> (Vec3, Vec3) {
        let target = rng.next() as f64 * self.cdf.last().copied().unwrap_or(0.0);
        let i = self
            .cdf
            .partition_point(|&c| c < target)
            .min(self.cdf.len() - 1);
        let [a, b, c] = self.scene.triangle(i);
        let (mut u, mut v) = (rng.next(), rng.next());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let p = (1.0 - u - v) * a + u * b + v * c;
        (p, (b - a).cross(c - a).normalize())
    }
}

/// Rays leaving surface points chosen by area, in cosine-distributed directions about the
/// geometric normal, with origins offset by [`offset_ray_origin`].
pub fn incoherent_rays(s: &Scene) -> RayBatch {
    let mut rng = Rng(2);
    let sampler = SurfaceSampler::new(s);
    let mut rays = RayBatch::with_capacity(RAYS);
    for _ in 0..RAYS {
        let (p, n) = sampler.sample(&mut rng);
        // Duff et al. 2017 orthonormal basis.
        let sign = 1f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let t = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let bt = vec3(b, sign + n.y * n.y * a, -n.y);
        let (r, phi) = (rng.next().sqrt(), TAU * rng.next());
        let z = (1.0 - r * r).max(0.0).sqrt();
        let d = r * phi.cos() * t + r * phi.sin() * bt + z * n;
        rays.push(&Ray::new(offset_ray_origin(p, n), d));
    }
    rays
}

/// Shadow segments between pairs of surface points chosen by area ([`shadow_ray`]).
pub fn shadow_rays(s: &Scene) -> RayBatch {
    let mut rng = Rng(3);
    let sampler = SurfaceSampler::new(s);
    let mut rays = RayBatch::with_capacity(RAYS);
    for _ in 0..RAYS {
        let (a, na) = sampler.sample(&mut rng);
        let (b, nb) = sampler.sample(&mut rng);
        rays.push(&shadow_ray(a, na, b, nb));
    }
    rays
}
