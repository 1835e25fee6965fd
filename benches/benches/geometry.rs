//! The `geometry` bench: Radiant's traversal against obvhs's stock CWBVH traversal on the same
//! rays in the same run, at 1 thread and on all rayon threads, plus build time per preset.
//! `radiant_cwbvh` traces obvhs's own CWBVH tree shape with Radiant's kernel ([`WideCollapse`]),
//! `radiant_scalar` the default tree with the portable kernel.
//!
//! With `--features embree`, Intel Embree 3 (`rtcIntersect1` / `rtcOccluded1`) runs on the same
//! rays too. Throughput is in rays (criterion's "elem/s" is rays/s). See docs/benchmarks.md.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::{Ray as ObRay, RayHit};
use obvhs::triangle::Triangle;
use radiant_benches::geometry_scenes::{
    RAYS, Scene, cornell, displaced_sphere, incoherent_rays, primary_rays, shadow_rays, terrain,
};
use radiant_geometry::{BuildPreset, Bvh, HitBatch, Kernel, RayBatch, WideCollapse};
use rayon::prelude::*;

#[cfg(feature = "embree")]
use radiant_benches::embree::EmbreeScene;

/// obvhs's CWBVH with its triangles reordered into leaf order, as its cornell example does, so
/// its closure has no index indirection either.
struct Obvhs {
    bvh: CwBvh,
    tris: Vec<Triangle>,
}

impl Obvhs {
    fn build(s: &Scene) -> Self {
        let tris: Vec<Triangle> = (0..s.indices.len())
            .map(|i| {
                let [v0, v1, v2] = s.triangle(i).map(Into::into);
                Triangle { v0, v1, v2 }
            })
            .collect();
        let bvh = build_cwbvh_from_tris(
            &tris,
            BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        let tris = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        Self { bvh, tris }
    }

    fn closest(&self, ray: &ObRay) -> f32 {
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(*ray, &mut hit, |r, id| self.tris[id].intersect(r));
        hit.t
    }

    /// Occlusion for shadow rays, else whether the closest-hit query found anything.
    fn hits(&self, ray: &ObRay, shadow: bool) -> bool {
        if shadow {
            self.occluded(ray)
        } else {
            self.closest(ray) < f32::INFINITY
        }
    }

    fn occluded(&self, ray: &ObRay) -> bool {
        !self
            .bvh
            .ray_traverse_miss(*ray, |r, id| self.tris[id].intersect(r))
    }
}

fn obvhs_rays(rays: &RayBatch) -> Vec<ObRay> {
    (0..rays.len())
        .map(|i| {
            let r = rays.get(i);
            ObRay::new(r.origin.into(), r.direction.into(), r.tmin, r.tmax)
        })
        .collect()
}

fn trace(c: &mut Criterion, scene: &Scene) {
    let bvh = Bvh::build(&scene.positions, &scene.indices, BuildPreset::Medium).unwrap();
    // The same tree shape as obvhs's own CWBVH (its collapse), traced by Radiant's kernel.
    let cwbvh = Bvh::build_with(
        &scene.positions,
        &scene.indices,
        BuildPreset::Medium,
        WideCollapse::ObvhsCwbvh,
    )
    .unwrap();
    let ob = Obvhs::build(scene);
    #[cfg(feature = "embree")]
    let embree = EmbreeScene::new(&scene.positions, &scene.indices);
    let sets = [
        ("primary", primary_rays(scene), false),
        ("incoherent", incoherent_rays(scene), false),
        ("shadow", shadow_rays(scene), true),
    ];
    for (set, rays, shadow) in &sets {
        let orays = obvhs_rays(rays);
        let mut group = c.benchmark_group(format!("geometry/{}/{set}", scene.name));
        group.throughput(Throughput::Elements(RAYS as u64));
        group.sample_size(10);
        group.warm_up_time(Duration::from_millis(500));
        group.measurement_time(Duration::from_secs(3));
        let mut hits = HitBatch::default();
        let mut mask = vec![0u64; RAYS.div_ceil(64)];
        let mut scalar = bvh.clone();
        scalar.set_kernel(Kernel::Scalar);
        let engines = [
            ("radiant", &bvh),
            ("radiant_scalar", &scalar),
            ("radiant_cwbvh", &cwbvh),
        ];
        for (name, engine) in engines {
            group.bench_function(BenchmarkId::new(name, "1t"), |b| {
                b.iter(|| {
                    if *shadow {
                        engine.occluded_batch(rays, &mut mask);
                    } else {
                        engine.intersect_batch(rays, &mut hits);
                    }
                    black_box((&hits, &mask));
                })
            });
        }
        group.bench_function(BenchmarkId::new("obvhs", "1t"), |b| {
            b.iter(|| {
                let mut n = 0u32;
                for r in &orays {
                    n += ob.hits(r, *shadow) as u32;
                }
                black_box(n)
            })
        });
        #[cfg(feature = "embree")]
        group.bench_function(BenchmarkId::new("embree", "1t"), |b| {
            b.iter(|| {
                let n: u32 = (0..rays.len())
                    .map(|i| embree_hits(&embree, &rays.get(i), *shadow) as u32)
                    .sum();
                black_box(n)
            })
        });
        let threads = format!("{}t", rayon::current_num_threads());
        group.bench_function(BenchmarkId::new("radiant", &threads), |b| {
            b.iter(|| {
                if *shadow {
                    bvh.par_occluded_batch(rays, &mut mask);
                } else {
                    bvh.par_intersect_batch(rays, &mut hits);
                }
                black_box((&hits, &mask));
            })
        });
        group.bench_function(BenchmarkId::new("obvhs", &threads), |b| {
            b.iter(|| {
                let n: u32 = orays
                    .par_chunks(4096)
                    .map(|chunk| {
                        chunk
                            .iter()
                            .map(|r| ob.hits(r, *shadow) as u32)
                            .sum::<u32>()
                    })
                    .sum();
                black_box(n)
            })
        });
        #[cfg(feature = "embree")]
        group.bench_function(BenchmarkId::new("embree", &threads), |b| {
            b.iter(|| {
                let n: u32 = (0..rays.len())
                    .into_par_iter()
                    .with_min_len(4096)
                    .map(|i| embree_hits(&embree, &rays.get(i), *shadow) as u32)
                    .sum();
                black_box(n)
            })
        });
        group.finish();
    }
}

/// Occlusion for shadow rays, else whether `rtcIntersect1` found anything.
#[cfg(feature = "embree")]
fn embree_hits(e: &EmbreeScene, ray: &radiant_geometry::Ray, shadow: bool) -> bool {
    if shadow {
        e.occluded(ray)
    } else {
        e.intersect(ray).is_some()
    }
}

fn build(c: &mut Criterion, scene: &Scene, presets: &[BuildPreset]) {
    let mut group = c.benchmark_group(format!("geometry/build/{}", scene.name));
    group.throughput(Throughput::Elements(scene.indices.len() as u64));
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(200));
    group.measurement_time(Duration::from_secs(2));
    for &preset in presets {
        group.bench_function(preset.name(), |b| {
            b.iter(|| Bvh::build(&scene.positions, &scene.indices, preset).unwrap())
        });
    }
    #[cfg(feature = "embree")]
    group.bench_function("embree_medium", |b| {
        b.iter(|| EmbreeScene::new(&scene.positions, &scene.indices))
    });
    group.bench_function("obvhs_medium", |b| b.iter(|| Obvhs::build(scene)));
    group.bench_function("medium_cwbvh", |b| {
        b.iter(|| {
            Bvh::build_with(
                &scene.positions,
                &scene.indices,
                BuildPreset::Medium,
                WideCollapse::ObvhsCwbvh,
            )
            .unwrap()
        })
    });
    group.finish();
    for collapse in WideCollapse::ALL {
        let bvh = Bvh::build_with(
            &scene.positions,
            &scene.indices,
            BuildPreset::Medium,
            collapse,
        )
        .unwrap();
        println!(
            "geometry/memory/{}: {} triangles, {} nodes, {:.1} bytes/triangle (medium, {})",
            scene.name,
            scene.indices.len(),
            bvh.node_count(),
            bvh.memory_bytes() as f64 / scene.indices.len() as f64,
            collapse.name()
        );
    }
}

fn geometry(c: &mut Criterion) {
    let (room, sphere, land) = (cornell(), displaced_sphere(), terrain());
    build(c, &sphere, &BuildPreset::ALL);
    build(c, &land, &[BuildPreset::Fastest, BuildPreset::Medium]);
    for scene in [&room, &sphere, &land] {
        trace(c, scene);
    }
}

criterion_group!(benches, geometry);
criterion_main!(benches);
