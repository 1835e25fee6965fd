//! The SD-tree: spatial splits by record count, lookup and clamping, training independent of
//! thread count and merge order, the node cap, and stale records.

use super::*;
use radiant_sampling::guiding::DEFAULT_RHO;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const MIN: Vec3 = Vec3::new(-1.0, 0.0, 2.0);
const MAX: Vec3 = Vec3::new(3.0, 1.0, 2.5);

fn unit(rng: &mut Xoshiro256PlusPlus) -> f32 {
    (rng.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

fn config(spatial_threshold: f64) -> GuidingConfig {
    GuidingConfig {
        spatial_threshold,
        ..GuidingConfig::default()
    }
}

/// A point uniform in the cube of `tree`.
fn point_in(tree: &SdTree, rng: &mut Xoshiro256PlusPlus) -> Vec3 {
    let (lo, hi) = tree.bounds();
    lo + (hi - lo) * Vec3::new(unit(rng), unit(rng), unit(rng))
}

/// Random records: points uniform in the cube, directions mostly towards a "light" above.
fn random_records(tree: &SdTree, n: usize, seed: u64) -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let p = point_in(tree, &mut rng);
            let u = Vec2::new(unit(&mut rng), unit(&mut rng));
            let w = radiant_sampling::warp::sample_uniform_sphere(u);
            let flux = if w.z > 0.9 {
                50.0 * unit(&mut rng)
            } else {
                0.1 * unit(&mut rng)
            };
            (p, w, flux)
        })
        .collect()
}

fn record_all(tree: &SdTree, records: &[(Vec3, Vec3, f32)]) -> GuideRecords {
    let mut r = tree.new_records();
    for &(p, w, flux) in records {
        tree.record(&mut r, p, w, flux).unwrap();
    }
    r
}

#[test]
fn bounds_grow_to_a_cube_and_bad_input_is_refused() {
    let tree = SdTree::new(MIN, MAX, GuidingConfig::default()).unwrap();
    assert_eq!(tree.bounds(), (MIN, MIN + Vec3::splat(4.0)));
    assert_eq!((tree.leaf_count(), tree.spatial_node_count()), (1, 1));
    // One spatial node, the uniform sampling leaf and its 341-node building structure.
    assert_eq!(tree.node_count(), 1 + 1 + 341);
    for (lo, hi) in [
        (MAX, MIN),
        (Vec3::ONE, Vec3::ONE),
        (Vec3::ZERO, Vec3::new(1.0, f32::NAN, 1.0)),
        (Vec3::ZERO, Vec3::splat(f32::INFINITY)),
    ] {
        assert!(matches!(
            SdTree::new(lo, hi, GuidingConfig::default()),
            Err(GuidingError::BadBounds { .. })
        ));
    }
    for bad in [
        GuidingConfig {
            rho: 0.0,
            ..GuidingConfig::default()
        },
        GuidingConfig {
            rho: f32::NAN,
            ..GuidingConfig::default()
        },
        config(-1.0),
        config(f64::INFINITY),
        GuidingConfig {
            max_quadtree_depth: 30,
            ..GuidingConfig::default()
        },
        GuidingConfig {
            max_nodes: 100,
            ..GuidingConfig::default()
        },
    ] {
        assert!(
            matches!(SdTree::new(MIN, MAX, bad), Err(GuidingError::BadConfig(_))),
            "{bad:?}"
        );
    }
}

/// A leaf splits exactly when its count exceeds c·√(2ᵏ), recursively with half the count per
/// child, along x, y, z in turn.
#[test]
fn leaves_split_by_record_count() {
    let tree0 = SdTree::new(MIN, MAX, config(100.0)).unwrap();
    // 1000 records: 1000, 500, 250, 125 > 100 split; 62.5 does not: four levels, 16 leaves.
    let mut tree = tree0.clone();
    let report = tree
        .finish_iteration(&[record_all(&tree0, &random_records(&tree0, 1000, 1))])
        .unwrap();
    assert_eq!(
        (report.iteration, report.records, report.split_threshold),
        (0, 1000, 100)
    );
    assert_eq!(tree.leaf_count(), 16);
    assert_eq!(tree.spatial_node_count(), 31);
    let side = 4.0;
    for leaf in 0..tree.leaf_count() {
        let (lo, hi) = tree.leaf_bounds(leaf);
        // Axes x, y, z, x: x halved twice, y and z once.
        assert_eq!(
            hi - lo,
            Vec3::new(side / 4.0, side / 2.0, side / 2.0),
            "leaf {leaf}"
        );
    }

    // Exactly at the threshold: no split; one more record: one split.
    for (n, leaves) in [(100, 1), (101, 2)] {
        let mut t = tree0.clone();
        t.finish_iteration(&[record_all(&tree0, &random_records(&tree0, n, 2))])
            .unwrap();
        assert_eq!(t.leaf_count(), leaves, "{n} records");
    }

    // Iteration 1's threshold is c·√2 = 141.4: 141 records do not split a leaf, 142 do.
    for (n, leaves) in [(141, 1), (142, 2)] {
        let mut t = tree0.clone();
        t.finish_iteration(&[]).unwrap();
        let r = record_all(&t, &random_records(&t, n, 3));
        let report = t.finish_iteration(&[r]).unwrap();
        assert_eq!((report.iteration, report.split_threshold), (1, 141));
        assert_eq!(t.leaf_count(), leaves, "{n} records");
    }

    // The paper's c = 12000: 12 001 records split the root once.
    let mut t = SdTree::new(MIN, MAX, GuidingConfig::default()).unwrap();
    let r = record_all(&t, &random_records(&t, 12_001, 4));
    t.finish_iteration(&[r]).unwrap();
    assert_eq!(t.leaf_count(), 2);
}

/// A split leaf's halves inherit its trained quadtree: guiding at a point follows the flux
/// recorded around it.
#[test]
fn leaves_inherit_the_trained_quadtree() {
    let mut tree = SdTree::new(MIN, MAX, config(100.0)).unwrap();
    let light = Vec3::new(0.0, 0.6, 0.8);
    let records: Vec<_> = random_records(&tree, 2000, 5)
        .into_iter()
        .map(|(p, w, _)| {
            if p.x < 1.0 {
                (p, light, 1.0)
            } else {
                (p, w, 1.0)
            }
        })
        .collect();
    let r = record_all(&tree, &records);
    tree.finish_iteration(&[r]).unwrap();
    assert!(tree.leaf_count() > 1);
    // Every leaf's sampling tree is the root's trained tree (one quadtree before the split),
    // where the light holds over half the flux.
    let first = tree.leaf_sampling(0).clone();
    for leaf in 0..tree.leaf_count() {
        assert_eq!(tree.leaf_sampling(leaf), &first);
    }
    let uniform = 0.25 / core::f32::consts::PI;
    assert!(tree.pdf(Vec3::ZERO, light) > 20.0 * uniform);
    let guided = tree.sample(Vec3::ZERO, Vec2::new(0.3, 0.7));
    assert!(guided.pdf > 0.0 && (guided.wi.length() - 1.0).abs() < 1e-5);

    // The next iteration trains each leaf on its own records: where no light was recorded,
    // the density towards it falls back below the uniform one.
    let r = record_all(&tree, &records);
    tree.finish_iteration(&[r]).unwrap();
    let near = tree.pdf(Vec3::new(-0.5, 0.5, 2.2), light);
    let far = tree.pdf(Vec3::new(2.9, 0.5, 2.2), light);
    assert!(near > 100.0 * uniform && far < uniform, "{near} {far}");
}

#[test]
fn lookup_returns_the_leaf_containing_the_point_and_clamps_outside_points() {
    let mut tree = SdTree::new(MIN, MAX, config(50.0)).unwrap();
    // Records crowded in a corner: an uneven tree.
    let records: Vec<_> = random_records(&tree, 20_000, 6)
        .into_iter()
        .map(|(p, w, f)| (MIN + (p - MIN) * (p - MIN) / 4.0, w, f))
        .collect();
    let r = record_all(&tree, &records);
    tree.finish_iteration(&[r]).unwrap();
    assert!(tree.leaf_count() > 50, "{}", tree.leaf_count());
    let (lo, hi) = tree.bounds();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for _ in 0..20_000 {
        // Points in a box twice the cube's size about it: a quarter of them outside.
        let q = lo
            + (hi - lo) * (2.0 * Vec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng)) - 0.5);
        let leaf = tree.leaf_at(q);
        let (cell_lo, cell_hi) = tree.leaf_bounds(leaf);
        let clamped = q.clamp(lo, hi);
        assert!(
            clamped.cmpge(cell_lo).all() && (clamped.cmplt(cell_hi) | clamped.cmpeq(hi)).all(),
            "{q} -> leaf {leaf} [{cell_lo}, {cell_hi}]"
        );
        assert_eq!(tree.leaf_at(clamped), leaf);
    }
    assert_eq!(tree.leaf_at(Vec3::NAN), tree.leaf_at(lo));
    assert_eq!(tree.leaf_at(Vec3::splat(f32::INFINITY)), tree.leaf_at(hi));
    // The leaves tile the cube.
    let volume: f32 = (0..tree.leaf_count())
        .map(|l| {
            let (a, b) = tree.leaf_bounds(l);
            (b - a).element_product()
        })
        .sum();
    assert!(
        (volume - (hi - lo).element_product()).abs() < 1e-3,
        "{volume}"
    );
}

/// Three iterations of training, the records of each split among `threads` threads by
/// interleaving (each thread's own [`GuideRecords`]), merged in `reverse` order or not.
fn train_with_threads(threads: usize, reverse: bool) -> SdTree {
    let mut tree = SdTree::new(MIN, MAX, config(500.0)).unwrap();
    for iteration in 0..3 {
        let records = random_records(&tree, 6_000 << iteration, 10 + iteration as u64);
        let tree_ref = &tree;
        let mut per_thread: Vec<GuideRecords> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|t| {
                    let records = &records;
                    scope.spawn(move || {
                        let mut r = tree_ref.new_records();
                        for &(p, w, f) in records.iter().skip(t).step_by(threads) {
                            tree_ref.record(&mut r, p, w, f).unwrap();
                        }
                        r
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        if reverse {
            per_thread.reverse();
        }
        tree.finish_iteration(&per_thread).unwrap();
    }
    tree
}

#[test]
fn training_is_identical_for_any_thread_count() {
    let one = train_with_threads(1, false);
    assert!(one.leaf_count() > 8 && one.iteration() == 3);
    assert_eq!(one, train_with_threads(3, false));
    assert_eq!(one, train_with_threads(4, true));
    // Merging into one record set first is the same again.
    let mut tree = SdTree::new(MIN, MAX, config(500.0)).unwrap();
    for iteration in 0..3 {
        let records = random_records(&tree, 6_000 << iteration, 10 + iteration as u64);
        let mut all = tree.new_records();
        for chunk in records.chunks(1_001).rev() {
            all.merge(&record_all(&tree, chunk)).unwrap();
        }
        tree.finish_iteration(&[all]).unwrap();
    }
    assert_eq!(one, tree);
}

#[test]
fn the_node_cap_refuses_training_and_keeps_the_tree() {
    let cap = 3_000;
    let mut tree = SdTree::new(
        MIN,
        MAX,
        GuidingConfig {
            max_nodes: cap,
            ..config(100.0)
        },
    )
    .unwrap();
    let before = tree.clone();
    let r = record_all(&tree, &random_records(&tree, 5_000, 12));
    assert_eq!(
        tree.finish_iteration(std::slice::from_ref(&r)),
        Err(GuidingError::NodeCap { max_nodes: cap })
    );
    assert_eq!(tree, before, "a refused step leaves the tree as it was");
    // The records are still valid for the unchanged tree, and a larger cap accepts them.
    let mut roomy = SdTree::new(
        MIN,
        MAX,
        GuidingConfig {
            max_nodes: 1 << 20,
            ..config(100.0)
        },
    )
    .unwrap();
    let report = roomy.finish_iteration(&[r]).unwrap();
    assert!(
        report.nodes > cap && report.nodes == roomy.node_count(),
        "{report:?}"
    );
    assert_eq!(report.leaves, roomy.leaf_count());
}

#[test]
fn stale_and_bad_records_are_refused() {
    let mut tree = SdTree::new(MIN, MAX, config(100.0)).unwrap();
    let mut old = tree.new_records();
    tree.record(&mut old, Vec3::ZERO, Vec3::Z, 1.0).unwrap();
    tree.record(&mut old, Vec3::ZERO, Vec3::Z, f32::NAN)
        .unwrap();
    tree.record(&mut old, Vec3::ZERO, Vec3::Z, -2.0).unwrap();
    tree.record(&mut old, Vec3::ZERO, Vec3::NAN, 1.0).unwrap();
    assert_eq!((old.accepted(), old.rejected()), (1, 3));
    let report = tree.finish_iteration(std::slice::from_ref(&old)).unwrap();
    assert_eq!((report.records, report.rejected), (1, 3));
    let stale = Err(GuidingError::StaleRecords {
        records: 0,
        tree: 1,
    });
    assert_eq!(tree.record(&mut old, Vec3::ZERO, Vec3::Z, 1.0), stale);
    assert_eq!(
        tree.finish_iteration(std::slice::from_ref(&old))
            .map(|_| ()),
        stale
    );
    let mut fresh = tree.new_records();
    assert_eq!(fresh.merge(&old), stale);
    assert_eq!(DEFAULT_RHO, tree.config().rho);
}
