//! Throughput of every warp, of alias-table sampling and of the path-guiding quadtree.
//!
//! `cargo bench -p radiant-benches --bench sampling`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use radiant_sampling::discrete::DiscreteDistribution;
use radiant_sampling::guiding::{FluxSum, Quadtree, RefineParams};
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_sampling::warp;
use std::hint::black_box;

/// Samples per benchmark iteration.
const BATCH: usize = 4096;

fn unit_square_batch() -> Vec<Vec2> {
    let mut sampler = IndependentSampler::new(0, 0, 1);
    (0..BATCH).map(|_| sampler.next_2d()).collect()
}

/// Time `warp` over the batch, folding results so the work is not optimised away.
fn bench_warp(c: &mut Criterion, name: &str, warp: impl Fn(Vec2) -> (Vec3, f32)) {
    let us = unit_square_batch();
    let mut group = c.benchmark_group("warp");
    group.throughput(Throughput::Elements(BATCH as u64));
    group.bench_function(name, |b| {
        b.iter(|| {
            us.iter().fold(Vec3::ZERO, |acc, &u| {
                let (p, pdf) = warp(black_box(u));
                acc + p * pdf
            })
        })
    });
    group.finish();
}

fn warps(c: &mut Criterion) {
    bench_warp(c, "uniform_hemisphere", |u| {
        let w = warp::sample_uniform_hemisphere(u);
        (w, warp::uniform_hemisphere_pdf(w))
    });
    bench_warp(c, "cosine_hemisphere", |u| {
        let w = warp::sample_cosine_hemisphere(u);
        (w, warp::cosine_hemisphere_pdf(w))
    });
    bench_warp(c, "uniform_sphere", |u| {
        let w = warp::sample_uniform_sphere(u);
        (w, warp::uniform_sphere_pdf(w))
    });
    bench_warp(c, "concentric_disk", |u| {
        let p = warp::sample_concentric_disk(u);
        (p.extend(0.0), warp::concentric_disk_pdf(p))
    });
    let (p0, p1, p2) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    bench_warp(c, "uniform_triangle", |u| {
        (
            warp::sample_triangle_point(u, p0, p1, p2),
            warp::uniform_triangle_pdf(p0, p1, p2),
        )
    });
    bench_warp(c, "uniform_cone", |u| {
        let w = warp::sample_uniform_cone(u, 0.9);
        (w, warp::uniform_cone_pdf(w, 0.9))
    });
}

fn alias_table(c: &mut Criterion) {
    let mut group = c.benchmark_group("alias_sample");
    group.throughput(Throughput::Elements(BATCH as u64));
    let mut sampler = IndependentSampler::new(0, 0, 2);
    let us: Vec<f64> = (0..BATCH).map(|_| sampler.next_f64()).collect();
    for n in [10usize, 1_000, 1_000_000] {
        let weights: Vec<f64> = (0..n).map(|_| sampler.next_f64() + 1e-3).collect();
        let table = DiscreteDistribution::new(&weights).expect("positive weights");
        group.bench_with_input(BenchmarkId::from_parameter(n), &table, |b, table| {
            b.iter(|| {
                us.iter()
                    .map(|&u| table.sample(black_box(u)).0)
                    .sum::<usize>()
            })
        });
    }
    group.finish();
}

/// A quadtree trained for four rounds on flux from a narrow lobe plus a uniform background,
/// refined with the paper's ρ = 0.01 and depth limit 20.
fn trained_quadtree() -> Quadtree {
    let mut sampler = IndependentSampler::new(0, 0, 3);
    let axis = Vec3::new(0.3, -0.4, 0.8).normalize();
    let mut tree = Quadtree::uniform();
    for _ in 0..4 {
        let structure = tree
            .refined(RefineParams::default())
            .expect("within the cap");
        let mut sums = vec![FluxSum::ZERO; structure.node_count()];
        for _ in 0..100_000 {
            let w = warp::sample_uniform_sphere(sampler.next_2d());
            let lobe = (axis + 0.1 * w).normalize();
            structure.record(&mut sums, lobe, 1.0);
            structure.record(&mut sums, w, 0.2);
        }
        tree = structure.trained(&sums).expect("sums of this structure");
    }
    tree
}

fn guiding_quadtree(c: &mut Criterion) {
    let tree = trained_quadtree();
    let us = unit_square_batch();
    let ws: Vec<Vec3> = us.iter().map(|&u| tree.sample(u).wi).collect();
    let mut group = c.benchmark_group("guiding_quadtree");
    group.throughput(Throughput::Elements(BATCH as u64));
    let name = format!("sample/{}_nodes_depth_{}", tree.node_count(), tree.depth());
    group.bench_function(name, |b| {
        b.iter(|| {
            us.iter().fold(Vec3::ZERO, |acc, &u| {
                let s = tree.sample(black_box(u));
                acc + s.wi * s.pdf
            })
        })
    });
    group.bench_function("pdf", |b| {
        b.iter(|| ws.iter().map(|&w| tree.pdf(black_box(w))).sum::<f32>())
    });
    group.finish();
}

criterion_group!(benches, warps, alias_table, guiding_quadtree);
criterion_main!(benches);
