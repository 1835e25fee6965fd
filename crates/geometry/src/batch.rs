//! Ray streams in SoA form, and the batch queries, sequential and over rayon.

use glam::Vec3;
use rayon::prelude::*;

use std::cell::RefCell;

use crate::ray::NO_INSTANCE;
use crate::sphere::columns::SphereRays;
use crate::traverse::{RayTile, TILE};
use crate::{Bvh, Hit, Ray};

thread_local! {
    /// Each thread's tile buffer, reused by every batch call on that thread (the calls are not
    /// reentrant, so the borrow never fails). A fresh tile per call would zero its ~8 KB of
    /// columns each time, a cost that small batches (the wavefront's) do not amortise.
    static TILE_BUFFER: RefCell<RayTile> = RefCell::new(RayTile::new());
}

/// Rays as separate f32 columns.
///
/// Invariant: all eight columns have the same length.
#[derive(Clone, Debug, Default)]
pub struct RayBatch {
    /// Origin x of each ray.
    pub ox: Vec<f32>,
    /// Origin y.
    pub oy: Vec<f32>,
    /// Origin z.
    pub oz: Vec<f32>,
    /// Direction x.
    pub dx: Vec<f32>,
    /// Direction y.
    pub dy: Vec<f32>,
    /// Direction z.
    pub dz: Vec<f32>,
    /// Smallest accepted distance.
    pub tmin: Vec<f32>,
    /// Largest accepted distance.
    pub tmax: Vec<f32>,
}

impl RayBatch {
    /// An empty batch with room for `n` rays.
    pub fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            ox: v(),
            oy: v(),
            oz: v(),
            dx: v(),
            dy: v(),
            dz: v(),
            tmin: v(),
            tmax: v(),
        }
    }

    /// Number of rays.
    pub fn len(&self) -> usize {
        self.ox.len()
    }

    /// Whether there are no rays.
    pub fn is_empty(&self) -> bool {
        self.ox.is_empty()
    }

    /// Keeps the first `n` rays (all of them if there are fewer).
    pub fn truncate(&mut self, n: usize) {
        for column in [
            &mut self.ox,
            &mut self.oy,
            &mut self.oz,
            &mut self.dx,
            &mut self.dy,
            &mut self.dz,
            &mut self.tmin,
            &mut self.tmax,
        ] {
            column.truncate(n);
        }
    }

    /// Appends a ray (always inlined: the wavefront integrator writes every camera, bounce and
    /// shadow ray through it).
    #[inline(always)]
    pub fn push(&mut self, ray: &Ray) {
        self.ox.push(ray.origin.x);
        self.oy.push(ray.origin.y);
        self.oz.push(ray.origin.z);
        self.dx.push(ray.direction.x);
        self.dy.push(ray.direction.y);
        self.dz.push(ray.direction.z);
        self.tmin.push(ray.tmin);
        self.tmax.push(ray.tmax);
    }

    /// Ray `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Ray {
        Ray {
            origin: Vec3::new(self.ox[i], self.oy[i], self.oz[i]),
            direction: Vec3::new(self.dx[i], self.dy[i], self.dz[i]),
            tmin: self.tmin[i],
            tmax: self.tmax[i],
        }
    }
}

impl FromIterator<Ray> for RayBatch {
    fn from_iter<I: IntoIterator<Item = Ray>>(iter: I) -> Self {
        let mut batch = Self::default();
        for ray in iter {
            batch.push(&ray);
        }
        batch
    }
}

/// Closest hits as separate columns; a miss has `triangle == HitBatch::MISS`, `t == inf` and
/// zero barycentrics.
///
/// Invariant: all four columns have the same length.
#[derive(Clone, Debug, Default)]
pub struct HitBatch {
    /// Hit distance.
    pub t: Vec<f32>,
    /// Caller triangle id, or [`HitBatch::MISS`].
    pub triangle: Vec<u32>,
    /// Barycentric weight of the second vertex.
    pub u: Vec<f32>,
    /// Barycentric weight of the third vertex.
    pub v: Vec<f32>,
    /// The instance of each hit ([`Hit::instance`]), filled only by callers that trace
    /// [`Instances`](crate::Instances) (then one per entry); empty means [`NO_INSTANCE`] for
    /// every entry, so single-level batches never write it.
    pub instance: Vec<u32>,
}

impl HitBatch {
    /// The triangle id that marks a miss.
    pub const MISS: u32 = crate::ray::MISS;

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no entries.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Entry `i` as an `Option<Hit>`.
    pub fn get(&self, i: usize) -> Option<Hit> {
        (self.triangle[i] != Self::MISS).then(|| Hit {
            t: self.t[i],
            triangle: self.triangle[i],
            u: self.u[i],
            v: self.v[i],
            instance: self.instance.get(i).copied().unwrap_or(NO_INSTANCE),
        })
    }

    fn resize(&mut self, n: usize) {
        self.t.resize(n, f32::INFINITY);
        self.triangle.resize(n, Self::MISS);
        self.u.resize(n, 0.0);
        self.v.resize(n, 0.0);
        // Entries are single-level until an instanced caller fills the column.
        self.instance.clear();
    }
}

/// Writes one result into the four columns of a hit slice.
fn store(hit: Option<Hit>, t: &mut f32, id: &mut u32, u: &mut f32, v: &mut f32) {
    let h = hit.unwrap_or(Hit {
        t: f32::INFINITY,
        triangle: HitBatch::MISS,
        u: 0.0,
        v: 0.0,
        instance: NO_INSTANCE,
    });
    (*t, *id, *u, *v) = (h.t, h.triangle, h.u, h.v);
}

/// Rays per rayon task: large enough to amortise scheduling, a multiple of 64 so occlusion
/// bitmask words are never shared between tasks.
const CHUNK: usize = 4096;

impl Bvh {
    /// Closest hit of every ray; `hits` is resized to the batch length.
    pub fn intersect_batch(&self, rays: &RayBatch, hits: &mut HitBatch) {
        hits.resize(rays.len());
        self.intersect_range(
            rays,
            0,
            &mut hits.t,
            &mut hits.triangle,
            &mut hits.u,
            &mut hits.v,
        );
    }

    /// Closest hits of rays `first..first + t.len()` into the four column slices.
    fn intersect_range(
        &self,
        rays: &RayBatch,
        first: usize,
        t: &mut [f32],
        id: &mut [u32],
        u: &mut [f32],
        v: &mut [f32],
    ) {
        let n = t.len();
        let (id, u, v) = (&mut id[..n], &mut u[..n], &mut v[..n]);
        let scale = self.scale;
        let mut found: [Option<Hit>; TILE] = [None; TILE];
        let mut on_sphere = [false; TILE];
        let (mut sphere_t, mut sphere_id) = ([0.0f32; TILE], [0u32; TILE]);
        TILE_BUFFER.with_borrow_mut(|tile| {
            for start in (0..n).step_by(TILE) {
                let k = TILE.min(n - start);
                self.load_tile(rays, first + start, k, tile);
                if !self.spheres.is_empty() {
                    // As `Bvh::intersect`: spheres first, then the walk up to the nearest.
                    let columns = SphereRays::new(rays, first + start, k);
                    self.dispatch.closest_spheres(
                        &self.spheres,
                        &columns,
                        &mut on_sphere,
                        &mut sphere_t,
                        &mut sphere_id,
                    );
                    for j in (0..k).filter(|&j| on_sphere[j]) {
                        tile.rays.tmax[j] = sphere_t[j] * scale;
                    }
                }
                self.dispatch
                    .closest_tile(&self.nodes, &self.triangles, tile, &mut found);
                for (j, hit) in found[..k].iter().enumerate() {
                    let hit = hit.map(|h| Hit {
                        t: h.t / scale,
                        ..h
                    });
                    let sphere = on_sphere[j].then(|| Hit::on_sphere(sphere_t[j], sphere_id[j]));
                    let hit = hit.or(sphere);
                    let i = start + j;
                    store(hit, &mut t[i], &mut id[i], &mut u[i], &mut v[i]);
                }
            }
        });
    }

    /// Copies rays `first..first + k` (`k <= TILE`) of `rays` into `tile` in the tree's
    /// normalised coordinates ([`Bvh::to_internal`], column by column).
    #[inline(always)]
    fn load_tile(&self, rays: &RayBatch, first: usize, k: usize, tile: &mut RayTile) {
        let scale = self.scale;
        let r = first..first + k;
        let scaled = |dst: &mut [f32; TILE], src: &[f32], by: f32| {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = s * by;
            }
        };
        scaled(&mut tile.rays.origin[0], &rays.ox[r.clone()], scale);
        scaled(&mut tile.rays.origin[1], &rays.oy[r.clone()], scale);
        scaled(&mut tile.rays.origin[2], &rays.oz[r.clone()], scale);
        tile.rays.direction[0][..k].copy_from_slice(&rays.dx[r.clone()]);
        tile.rays.direction[1][..k].copy_from_slice(&rays.dy[r.clone()]);
        tile.rays.direction[2][..k].copy_from_slice(&rays.dz[r.clone()]);
        scaled(&mut tile.rays.tmin, &rays.tmin[r.clone()], scale);
        scaled(&mut tile.rays.tmax, &rays.tmax[r], scale);
        tile.len = k;
    }

    /// Occlusion of every ray as a bitmask: bit `i % 64` of `mask[i / 64]` is set when ray `i`
    /// hits anything. `mask` must hold at least `rays.len().div_ceil(64)` words; bits past the
    /// last ray are cleared.
    pub fn occluded_batch(&self, rays: &RayBatch, mask: &mut [u64]) {
        assert!(
            mask.len() >= rays.len().div_ceil(64),
            "occlusion mask too short"
        );
        self.occluded_range(rays, 0, mask);
    }

    /// [`Bvh::intersect_batch`] spread over the rayon thread pool.
    pub fn par_intersect_batch(&self, rays: &RayBatch, hits: &mut HitBatch) {
        hits.resize(rays.len());
        hits.t
            .par_chunks_mut(CHUNK)
            .zip(hits.triangle.par_chunks_mut(CHUNK))
            .zip(hits.u.par_chunks_mut(CHUNK))
            .zip(hits.v.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (((t, id), u), v))| self.intersect_range(rays, c * CHUNK, t, id, u, v));
    }

    /// [`Bvh::occluded_batch`] spread over the rayon thread pool.
    pub fn par_occluded_batch(&self, rays: &RayBatch, mask: &mut [u64]) {
        assert!(
            mask.len() >= rays.len().div_ceil(64),
            "occlusion mask too short"
        );
        mask.par_chunks_mut(CHUNK / 64)
            .enumerate()
            .for_each(|(c, words)| self.occluded_range(rays, c * CHUNK, words));
    }

    /// Occlusion of rays `first..` into `words` (bit 0 of `words[0]` is ray `first`); words past
    /// the last ray are cleared.
    fn occluded_range(&self, rays: &RayBatch, first: usize, words: &mut [u64]) {
        TILE_BUFFER.with_borrow_mut(|tile| {
            for (w, word) in words.iter_mut().enumerate() {
                let start = (first + TILE * w).min(rays.len());
                let k = rays.len().min(start + TILE) - start;
                self.load_tile(rays, start, k, tile);
                *word = self
                    .dispatch
                    .occluded_tile(&self.nodes, &self.triangles, tile);
                if !self.spheres.is_empty() {
                    let columns = SphereRays::new(rays, start, k);
                    *word |= self.dispatch.spheres_occlude(&self.spheres, &columns);
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::BuildPreset;
    use crate::sphere::Sphere;
    use crate::testing::{Rng, random_mesh};

    #[test]
    fn truncate_keeps_the_first_rays_in_every_column() {
        let ray = |k: f32| Ray::with_interval(Vec3::splat(k), Vec3::new(k, 1.0, 2.0), k, 10.0 + k);
        let mut rays: RayBatch = (0..3).map(|k| ray(k as f32)).collect();
        rays.truncate(5);
        assert_eq!(rays.len(), 3, "truncating past the end keeps every ray");
        rays.truncate(2);
        assert_eq!(rays.len(), 2);
        for column in [
            &rays.oy, &rays.oz, &rays.dx, &rays.dy, &rays.dz, &rays.tmin, &rays.tmax,
        ] {
            assert_eq!(column.len(), 2, "every column is cut");
        }
        for k in 0..2 {
            assert_eq!(rays.get(k), ray(k as f32));
        }
    }

    #[test]
    fn batches_match_single_rays_sequential_and_parallel() {
        let mut rng = Rng::new(9);
        let mesh = random_mesh(&mut rng, 3000, 1.0, Vec3::ZERO);
        let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
        // Not a multiple of 64 or of the chunk size, so the tail words are exercised.
        let rays: RayBatch = (0..10_001)
            .map(|_| {
                let o = 2.0 * rng.vec3(-1.0, 1.0);
                Ray::with_interval(o, rng.direction(), 0.0, rng.range(0.0, 3.0))
            })
            .collect();
        let (mut seq, mut par) = (HitBatch::default(), HitBatch::default());
        bvh.intersect_batch(&rays, &mut seq);
        bvh.par_intersect_batch(&rays, &mut par);
        let words = rays.len().div_ceil(64) + 2;
        let (mut mask_seq, mut mask_par) = (vec![u64::MAX; words], vec![u64::MAX; words]);
        bvh.occluded_batch(&rays, &mut mask_seq);
        bvh.par_occluded_batch(&rays, &mut mask_par);
        let mut hits = 0;
        for i in 0..rays.len() {
            let single = bvh.intersect(&rays.get(i));
            assert_eq!(seq.get(i), single, "ray {i}");
            assert_eq!(par.get(i), single, "ray {i}");
            let bit = mask_seq[i / 64] >> (i % 64) & 1 == 1;
            assert_eq!(bit, bvh.occluded(&rays.get(i)), "ray {i}");
            hits += single.is_some() as usize;
        }
        assert_eq!(mask_seq, mask_par);
        assert!(
            hits > 1000 && hits < rays.len() - 1000,
            "{hits} hits: a poor test set"
        );
        let tail = rays.len() % 64;
        assert_eq!(
            mask_seq[rays.len() / 64] >> tail,
            0,
            "bits past the last ray are cleared"
        );
        assert_eq!(mask_seq[words - 1], 0);
    }

    /// The batch loops of every kernel build give the same bits: the portable kernel, the AVX2
    /// build and (where the CPU has AVX-512) the AVX-512 build of the same AVX2 code.
    #[test]
    fn batch_kernels_agree_exactly() {
        use crate::traverse::Dispatch;
        let mut rng = Rng::new(21);
        let mesh = random_mesh(&mut rng, 2000, 1.0, Vec3::ZERO);
        // With spheres too, so that the sphere column loops of each build are compared.
        let spheres: Vec<Sphere> = (0..5)
            .map(|_| Sphere {
                center: rng.vec3(-1.0, 1.0),
                radius: rng.range(0.05, 0.4),
            })
            .collect();
        let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium)
            .unwrap()
            .with_spheres(&spheres)
            .unwrap();
        let rays: RayBatch = (0..5000)
            .map(|k| {
                let s = spheres[k % spheres.len()];
                let o = match k % 5 {
                    // From inside a sphere, and from its surface.
                    3 => s.center + 0.5 * s.radius * rng.direction(),
                    4 => s.center + s.radius * rng.direction(),
                    _ => 2.0 * rng.vec3(-1.0, 1.0),
                };
                let tmin = if k % 3 == 0 {
                    -rng.range(0.0, 1.0)
                } else {
                    0.0
                };
                let d = match k % 97 {
                    // Invalid rays: a zero or NaN direction, hitting nothing.
                    0 => Vec3::ZERO,
                    1 => Vec3::new(f32::NAN, 1.0, 0.0),
                    _ => rng.direction(),
                };
                Ray::with_interval(o, d, tmin, rng.range(0.5, 4.0))
            })
            .collect();
        let mut builds = vec![bvh.clone()];
        let mut scalar = bvh.clone();
        assert!(scalar.set_kernel(crate::Kernel::Scalar));
        builds.push(scalar);
        let mut ran = vec![format!("default {:?}", bvh.dispatch), "Scalar".to_string()];
        #[cfg(target_arch = "x86_64")]
        if let Dispatch::Avx2(k) = bvh.dispatch {
            if k.has_avx512() {
                let mut plain = bvh.clone();
                plain.dispatch = Dispatch::Avx2(k.without_avx512());
                builds.push(plain);
                ran.push("the AVX2-only build".to_string());
            } else {
                println!("the AVX-512 build: SKIPPED, this CPU lacks AVX-512F/VL");
            }
        } else {
            println!("the AVX2 builds: SKIPPED, this CPU lacks AVX2");
        }
        println!("batch kernels compared: {}", ran.join(", "));
        let bits = |b: &Bvh| {
            let mut hits = HitBatch::default();
            b.intersect_batch(&rays, &mut hits);
            let mut mask = vec![0u64; rays.len().div_ceil(64)];
            b.occluded_batch(&rays, &mut mask);
            let t: Vec<u32> = hits.t.iter().map(|x| x.to_bits()).collect();
            let u: Vec<u32> = hits.u.iter().map(|x| x.to_bits()).collect();
            let v: Vec<u32> = hits.v.iter().map(|x| x.to_bits()).collect();
            (t, hits.triangle, u, v, mask)
        };
        let want = bits(&builds[0]);
        assert!(want.1.iter().filter(|&&id| id != HitBatch::MISS).count() > 500);
        let on_spheres = want.1.iter().filter(|&&id| crate::sphere_of(id).is_some());
        assert!(on_spheres.count() > 500, "too few sphere hits to compare");
        // And the batch answers are the single-ray queries' (per-ray sphere code), bit for bit.
        for i in 0..rays.len() {
            let ray = rays.get(i);
            let single = bvh.intersect(&ray).map(|h| (h.t.to_bits(), h.triangle));
            let batch = (want.1[i] != HitBatch::MISS).then(|| (want.0[i], want.1[i]));
            assert_eq!(single, batch, "ray {i}: {ray:?}");
            assert_eq!(
                bvh.occluded(&ray),
                want.4[i / 64] >> (i % 64) & 1 == 1,
                "ray {i}"
            );
        }
        for b in &builds[1..] {
            assert!(bits(b) == want, "{:?}", b.kernel());
        }
    }
}
