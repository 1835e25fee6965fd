//! A driver for callgrind: builds one of the `geometry` bench's scenes and ray sets, keeps every
//! `STRIDE`-th ray, and traces them with Radiant (`radiant_batch`) or Embree (`embree_batch`,
//! feature `embree`). Count instructions per ray with
//!
//! ```sh
//! valgrind --tool=callgrind --toggle-collect='*radiant_batch*' --branch-sim=yes \
//!   target/release/examples/geometry_profile sphere primary radiant
//! ```
//!
//! Arguments: mesh (`sphere`, `terrain`), ray set (`primary`, `incoherent`, `shadow`), engine
//! (`radiant`, `embree`), and optionally the stride (default 52).
//!
//! With engine `ab` (feature `embree`) it times instead: all rays of the set in chunks of 16 384,
//! each chunk traced by Radiant and then by Embree, for `passes` passes (the fourth argument,
//! default 3), and prints both engines' Mrays/s and their ratio. Interleaving the engines chunk
//! by chunk gives both the same share of a shared machine's load. With `FTZ` set in the
//! environment the timing runs with subnormals flushed to zero.

use radiant_benches::geometry_scenes::{
    displaced_sphere, incoherent_rays, primary_rays, shadow_rays, terrain,
};
use radiant_geometry::{BuildPreset, Bvh, HitBatch, RayBatch};

#[inline(never)]
fn radiant_batch(bvh: &Bvh, rays: &RayBatch, shadow: bool) -> usize {
    if shadow {
        let mut mask = vec![0u64; rays.len().div_ceil(64)];
        bvh.occluded_batch(rays, &mut mask);
        mask.iter().map(|w| w.count_ones() as usize).sum()
    } else {
        let mut hits = HitBatch::default();
        bvh.intersect_batch(rays, &mut hits);
        hits.triangle
            .iter()
            .filter(|&&t| t != HitBatch::MISS)
            .count()
    }
}

#[cfg(feature = "embree")]
#[inline(never)]
fn embree_batch(e: &radiant_benches::embree::EmbreeScene, rays: &RayBatch, shadow: bool) -> usize {
    (0..rays.len())
        .filter(|&i| {
            let r = rays.get(i);
            if shadow {
                e.occluded(&r)
            } else {
                e.intersect(&r).is_some()
            }
        })
        .count()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = match args[1].as_str() {
        "sphere" => displaced_sphere(),
        _ => terrain(),
    };
    let all = match args[2].as_str() {
        "primary" => primary_rays(&scene),
        "incoherent" => incoherent_rays(&scene),
        _ => shadow_rays(&scene),
    };
    let shadow = args[2] == "shadow";
    #[cfg(feature = "embree")]
    if args[3] == "ab" {
        let passes: usize = args.get(4).map_or(3, |s| s.parse().unwrap());
        return interleaved(&scene, &all, shadow, passes);
    }
    let stride: usize = args.get(4).map_or(52, |s| s.parse().unwrap());
    let rays: RayBatch = (0..all.len()).step_by(stride).map(|i| all.get(i)).collect();
    let n = rays.len();
    let hits = match args[3].as_str() {
        #[cfg(feature = "embree")]
        "embree" => {
            let e = radiant_benches::embree::EmbreeScene::new(&scene.positions, &scene.indices);
            embree_batch(&e, &rays, shadow)
        }
        _ => {
            let bvh = Bvh::build(&scene.positions, &scene.indices, BuildPreset::Medium).unwrap();
            radiant_batch(&bvh, &rays, shadow)
        }
    };
    println!("{n} rays, {hits} hits");
}

#[cfg(feature = "embree")]
fn interleaved(
    scene: &radiant_benches::geometry_scenes::Scene,
    all: &RayBatch,
    shadow: bool,
    passes: usize,
) {
    use std::time::Instant;
    const CHUNK: usize = 16_384;
    let bvh = Bvh::build(&scene.positions, &scene.indices, BuildPreset::Medium).unwrap();
    let e = radiant_benches::embree::EmbreeScene::new(&scene.positions, &scene.indices);
    let chunks: Vec<RayBatch> = (0..all.len())
        .step_by(CHUNK)
        .map(|s| {
            (s..(s + CHUNK).min(all.len()))
                .map(|i| all.get(i))
                .collect()
        })
        .collect();
    #[cfg(target_arch = "x86_64")]
    if std::env::var_os("FTZ").is_some() {
        // With `FTZ` set in the environment, subnormals are flushed to zero (MXCSR FTZ | DAZ)
        // for the timing loop: a quick test of whether subnormal arithmetic slows a set down.
        #[allow(deprecated)]
        // SAFETY: sets MXCSR bits on x86-64; no memory is touched.
        unsafe {
            use std::arch::x86_64::{_mm_getcsr, _mm_setcsr};
            _mm_setcsr(_mm_getcsr() | 0x8040);
        }
    }
    let (mut tr, mut te) = (0f64, 0f64);
    let (mut hr, mut he) = (0usize, 0usize);
    for _ in 0..passes {
        for c in &chunks {
            let t0 = Instant::now();
            hr += std::hint::black_box(radiant_batch(&bvh, c, shadow));
            let t1 = Instant::now();
            he += std::hint::black_box(embree_batch(&e, c, shadow));
            let t2 = Instant::now();
            tr += (t1 - t0).as_secs_f64();
            te += (t2 - t1).as_secs_f64();
        }
    }
    let n = (passes * all.len()) as f64;
    println!(
        "radiant {:.3} Mrays/s, embree {:.3} Mrays/s, radiant/embree {:.3} (hits {hr} / {he})",
        n / tr / 1e6,
        n / te / 1e6,
        te / tr
    );
}
