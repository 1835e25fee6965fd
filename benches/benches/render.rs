//! Paths per second of the `loop` and `wavefront` integrators with the same (the scene's
//! default) strategy, side by side in one run, on `scenes/cornell-box` and `scenes/veach-mis`,
//! at one thread and at all threads, with the default Sobol sampler and (the scene name suffixed
//! `-independent`) with independent numbers. Criterion's throughput is in paths (camera
//! samples).
//!
//! `cargo bench -p radiant-benches --bench render`; results in `docs/benchmarks.md`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use radiant_render::strategy::SamplerKind;
use radiant_render::{IntegratorKind, RenderSettings, Strategy, render};
use radiant_scene::{Scene, load_scene};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// Samples per pixel of every run: a tile's budget is 16 × 16 × 16 = 4096 paths, traced
/// `WAVE_SIZE` (128) at a time by the wavefront.
const SPP: u32 = 16;

/// A scene from `scenes/` at a small resolution (so an iteration takes tens of milliseconds).
fn scene(name: &str, resolution: [u32; 2]) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}/scene.toml"));
    let mut scene = load_scene(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    scene.camera = scene
        .camera
        .with_resolution(resolution)
        .expect("a valid bench resolution");
    scene
}

fn integrators(c: &mut Criterion) {
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cases = [("cornell-box", [64, 64]), ("veach-mis", [96, 54])]
        .into_iter()
        .flat_map(|case| {
            [
                (case, SamplerKind::Sobol, ""),
                (case, SamplerKind::Independent, "-independent"),
            ]
        });
    for ((name, resolution), sampler, suffix) in cases {
        let scene = scene(name, resolution);
        let paths = u64::from(resolution[0] * resolution[1] * SPP);
        for threads in [1, all] {
            let mut group = c.benchmark_group(format!("render/{name}{suffix}/{threads}-thread"));
            group.throughput(Throughput::Elements(paths));
            group.sample_size(10);
            group.warm_up_time(Duration::from_secs(1));
            group.measurement_time(Duration::from_secs(4));
            for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
                let settings = RenderSettings {
                    strategy: Strategy {
                        sampler,
                        ..Strategy::from_scene(&scene.render)
                    },
                    integrator,
                    spp: SPP,
                    seed: 1,
                    threads,
                    ..RenderSettings::default()
                };
                group.bench_function(BenchmarkId::from_parameter(integrator.name()), |b| {
                    b.iter(|| render(black_box(&scene), &settings).expect("thread pool"))
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, integrators);
criterion_main!(benches);
