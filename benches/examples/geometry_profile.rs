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
