//! The quadtree's sampler against its own pdf (χ² with negative controls), its normalisation,
//! the structure refinement builds, and the order independence of training.

use super::*;
use crate::testing::{ChiSquareOutcome, ChiSquareTest, SphereDomain, chi_square_counts};
use crate::warp::sample_uniform_sphere;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn params(max_depth: u32) -> RefineParams {
    RefineParams {
        max_depth,
        ..RefineParams::default()
    }
}

fn unit(rng: &mut Xoshiro256PlusPlus) -> f32 {
    (rng.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

fn unit2(rng: &mut Xoshiro256PlusPlus) -> Vec2 {
    Vec2::new(unit(rng), unit(rng))
}

/// Record `records` (direction, flux) into `structure` and train it.
fn train(structure: &Quadtree, records: &[(Vec3, f32)]) -> Quadtree {
    let mut sums = vec![FluxSum::ZERO; structure.node_count()];
    for &(w, flux) in records {
        assert!(structure.record(&mut sums, w, flux));
    }
    structure.trained(&sums).unwrap()
}

/// `iterations` rounds of refine → record → train from the untrained tree, each round drawing
/// its records from `draw`.
fn trained_tree(
    iterations: usize,
    max_depth: u32,
    mut draw: impl FnMut(&mut Xoshiro256PlusPlus) -> (Vec3, f32),
    count: usize,
    seed: u64,
) -> Quadtree {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut tree = Quadtree::uniform();
    for _ in 0..iterations {
        let structure = tree.refined(params(max_depth)).unwrap();
        let records: Vec<_> = (0..count).map(|_| draw(&mut rng)).collect();
        tree = train(&structure, &records);
    }
    tree
}

/// Half the flux in one direction, half spread uniformly: the spike's path is refined to the
/// depth limit.
/// Each round refines the spike's path about three levels deeper (a fraction ½ splits while
/// ½·4⁻ʲ > ρ), from depth 4 untrained: seven rounds reach the paper's limit of 20.
fn spike_tree(max_depth: u32) -> (Quadtree, Vec3) {
    let spike = Vec3::new(0.3, -0.5, 0.2).normalize();
    let tree = trained_tree(
        7,
        max_depth,
        |rng| {
            if rng.next_u64() & 1 == 0 {
                (spike, 1.0)
            } else {
                (sample_uniform_sphere(unit2(rng)), 1.0)
            }
        },
        20_000,
        7,
    );
    (tree, spike)
}

/// Flux from a few random lobes of random width and weight, plus a faint background.
fn random_tree(seed: u64, max_depth: u32) -> Quadtree {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0xA5A5);
    let lobes: Vec<(Vec3, f32, f32)> = (0..1 + seed as usize % 4)
        .map(|_| {
            let axis = sample_uniform_sphere(unit2(&mut rng));
            (axis, 0.02 + 0.3 * unit(&mut rng), 0.1 + unit(&mut rng))
        })
        .collect();
    trained_tree(
        4,
        max_depth,
        move |rng| {
            let i = (rng.next_u64() % (lobes.len() as u64 + 1)) as usize;
            let w = sample_uniform_sphere(unit2(rng));
            match lobes.get(i) {
                // A crude lobe: a uniform direction pulled towards the axis.
                Some(&(axis, width, weight)) => ((axis + w * width).normalize(), weight),
                None => (w, 0.3 * unit(rng)),
            }
        },
        30_000,
        seed,
    )
}

/// χ² of `sample` against `pdf` over the sphere on a 64 × 64 grid. The quadrature's initial
/// sub-cells span two leaves of depth `max_depth` and it evaluates five points along each side
/// of them, so no leaf (however narrow its spike) lies between evaluation points.
fn chi2(tree: &Quadtree, max_depth: u32, pdf: impl Fn(&Quadtree, Vec3) -> f32) -> ChiSquareOutcome {
    let splits = 1u32 << max_depth.saturating_sub(7);
    ChiSquareTest::new(SphereDomain)
        .with_resolution([64, 64])
        .with_quadrature_splits(splits)
        .with_quadrature_tolerance(1e-6)
        .run(|u| Some(tree.sample(u).wi), |w| pdf(tree, w) as f64)
}

/// ∫ pdf over the square by the exact rule for a piecewise-constant density: each leaf's
/// density at its centre times its area.
fn square_integral(tree: &Quadtree) -> f64 {
    tree.leaves()
        .iter()
        .map(|&(_, origin, side)| {
            let centre = origin + Vec2::splat(0.5 * side);
            tree.pdf_square(centre) as f64 * (side as f64 * side as f64)
        })
        .sum()
}

/// The negative control for the area factor: the product of the children's flux fractions
/// without the 4 that turns a probability into a density per unit area of the parent.
fn pdf_without_area_factor(tree: &Quadtree, w: Vec3) -> f32 {
    let (mut n, mut p, mut pdf) = (0, direction_to_square(w), 1.0);
    while let Some(first) = tree.first_child(n) {
        let ix = usize::from(p.x >= 0.5);
        let iy = usize::from(p.y >= 0.5);
        p = 2.0 * p - Vec2::new(ix as f32, iy as f32);
        let f: Vec<f32> = (0..4).map(|q| tree.flux(first + q)).collect();
        let total: f32 = f.iter().sum();
        pdf *= if total > 0.0 {
            f[ix + 2 * iy] / total
        } else {
            0.25
        };
        n = first + ix + 2 * iy;
    }
    pdf / CYLINDRICAL_JACOBIAN
}

/// The negative control for the quadrant order: the density per unit square area with the
/// children's roles in x and y swapped (normalised, but the density of another tree).
fn square_pdf_with_transposed_quadrants(tree: &Quadtree, p: Vec2) -> f32 {
    let (mut n, mut p, mut pdf) = (0, p, 1.0);
    while let Some(first) = tree.first_child(n) {
        let ix = usize::from(p.x >= 0.5);
        let iy = usize::from(p.y >= 0.5);
        p = 2.0 * p - Vec2::new(ix as f32, iy as f32);
        let f: Vec<f32> = (0..4).map(|q| tree.flux(first + q)).collect();
        let total: f32 = f.iter().sum();
        pdf *= if total > 0.0 {
            4.0 * f[iy + 2 * ix] / total
        } else {
            1.0
        };
        n = first + ix + 2 * iy;
    }
    pdf
}

fn pdf_with_transposed_quadrants(tree: &Quadtree, w: Vec3) -> f32 {
    square_pdf_with_transposed_quadrants(tree, direction_to_square(w)) / CYLINDRICAL_JACOBIAN
}

fn true_pdf(tree: &Quadtree, w: Vec3) -> f32 {
    tree.pdf(w)
}

#[test]
fn uniform_trees_match_their_pdf() {
    let untrained_refined = Quadtree::uniform().refined(params(8)).unwrap();
    for tree in [Quadtree::uniform(), untrained_refined] {
        let outcome = chi2(&tree, 6, true_pdf);
        assert!(outcome.passes(0.01, 2), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-4, "{outcome}");
        assert!((square_integral(&tree) - 1.0).abs() < 1e-6);
        let w = Vec3::new(0.6, 0.0, 0.8);
        assert!((tree.pdf(w) - 0.25 / core::f32::consts::PI).abs() < 1e-7);
    }
}

#[test]
fn deep_spike_matches_its_pdf_and_omitted_factors_are_rejected() {
    const DEPTH: u32 = 10;
    let (tree, spike) = spike_tree(DEPTH);
    assert_eq!(
        tree.depth(),
        DEPTH,
        "the spike's path reaches the depth limit"
    );
    let leaf = tree.leaf_of(spike);
    let side = tree.leaves().iter().find(|l| l.0 == leaf).unwrap().2;
    assert_eq!(
        side,
        0.5f32.powi(DEPTH as i32),
        "the spike sits in a deepest leaf"
    );
    assert!((square_integral(&tree) - 1.0).abs() < 1e-5);

    let outcome = chi2(&tree, DEPTH, true_pdf);
    assert!(outcome.passes(0.01, 1), "{outcome}");
    assert!((outcome.pdf_integral - 1.0).abs() < 2e-3, "{outcome}");

    let no_jacobian = chi2(&tree, DEPTH, |t, w| t.pdf(w) * CYLINDRICAL_JACOBIAN);
    assert!(
        !no_jacobian.passes(0.01, 1),
        "omitting 1/(4π): {no_jacobian}"
    );
    let no_area = chi2(&tree, DEPTH, pdf_without_area_factor);
    assert!(
        !no_area.passes(0.01, 1),
        "omitting the child's area factor: {no_area}"
    );
}

/// χ² over the leaves of `tree` of its square sampler against `square_pdf`, integrated
/// exactly per leaf (a piecewise-constant density: its value at the leaf's centre times the
/// leaf's area).
fn chi2_over_leaves(tree: &Quadtree, square_pdf: impl Fn(Vec2) -> f32) -> ChiSquareOutcome {
    let leaves = tree.leaves();
    let mut slot = vec![usize::MAX; tree.node_count()];
    for (i, &(node, _, _)) in leaves.iter().enumerate() {
        slot[node] = i;
    }
    let n = 1_000_000;
    let mut observed = vec![0.0; leaves.len()];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    for _ in 0..n {
        let (p, _) = tree.sample_square(unit2(&mut rng));
        observed[slot[tree.leaf_at(p)]] += 1.0;
    }
    let expected: Vec<f64> = leaves
        .iter()
        .map(|&(_, origin, side)| {
            let centre = origin + Vec2::splat(0.5 * side);
            n as f64 * square_pdf(centre) as f64 * (side as f64).powi(2)
        })
        .collect();
    chi_square_counts(&observed, &expected)
}

/// At the paper's depth limit the spike's leaf (side 2⁻²⁰) is far below what quadrature over
/// the sphere resolves: the χ² runs over the tree's own leaves in the square, where each
/// level's choice has consumed about one bit of each f32 uniform.
#[test]
fn spike_at_the_depth_limit_matches_its_square_pdf() {
    let (tree, spike) = spike_tree(DEFAULT_MAX_DEPTH);
    assert_eq!(tree.depth(), DEFAULT_MAX_DEPTH);
    let side = tree
        .leaves()
        .iter()
        .find(|l| l.0 == tree.leaf_of(spike))
        .unwrap()
        .2;
    assert_eq!(side, 0.5f32.powi(DEFAULT_MAX_DEPTH as i32));
    assert!((square_integral(&tree) - 1.0).abs() < 1e-5);
    let outcome = chi2_over_leaves(&tree, |p| tree.pdf_square(p));
    assert!(outcome.passes(0.01, 1), "{outcome}");
    assert!((outcome.pdf_integral - 1.0).abs() < 1e-5, "{outcome}");
    let control = chi2_over_leaves(&tree, |p| square_pdf_with_transposed_quadrants(&tree, p));
    assert!(!control.passes(0.01, 1), "transposed quadrants: {control}");
}

#[test]
fn random_trees_match_their_pdf() {
    const DEPTH: u32 = 8;
    const CASES: u64 = 4;
    for seed in 0..CASES {
        let tree = random_tree(seed, DEPTH);
        assert!(
            tree.node_count() > 100,
            "seed {seed}: {} nodes",
            tree.node_count()
        );
        assert!((square_integral(&tree) - 1.0).abs() < 1e-5, "seed {seed}");
        let outcome = chi2(&tree, DEPTH, true_pdf);
        assert!(
            outcome.passes(0.01, CASES as usize),
            "seed {seed}: {outcome}"
        );
        assert!(
            (outcome.pdf_integral - 1.0).abs() < 1e-3,
            "seed {seed}: {outcome}"
        );
        let control = chi2(&tree, DEPTH, pdf_without_area_factor);
        assert!(!control.passes(0.01, 1), "seed {seed}: control {control}");
        let transposed = chi2(&tree, DEPTH, pdf_with_transposed_quadrants);
        assert!(
            !transposed.passes(0.01, 1),
            "seed {seed}: transposed {transposed}"
        );
        assert!(
            (transposed.pdf_integral - 1.0).abs() < 1e-3,
            "a normalised control"
        );
    }
}

/// The pdf a sample reports is the pdf of its direction, except where rounding of the
/// direction crosses a leaf edge.
#[test]
fn sample_pdf_agrees_with_pdf() {
    let tree = random_tree(3, 12);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let n = 100_000;
    let mut disagree = 0;
    for _ in 0..n {
        let s = tree.sample(unit2(&mut rng));
        assert!(s.wi.is_finite() && (s.wi.length() - 1.0).abs() < 1e-5);
        assert!(s.pdf > 0.0 && s.pdf.is_finite());
        let p = tree.pdf(s.wi);
        if (p - s.pdf).abs() > 1e-5 * s.pdf {
            disagree += 1;
        }
    }
    assert!(disagree * 1000 < n, "{disagree} of {n} disagree");
}

/// The flux of `tree` in the dyadic square (origin, side): the node's if `tree` has that node,
/// else the area share of the leaf containing it.
fn flux_in_square(tree: &Quadtree, origin: Vec2, side: f32) -> f32 {
    let (mut n, mut node_origin, mut node_side) = (0, Vec2::ZERO, 1.0f32);
    while node_side > side {
        let Some(first) = tree.first_child(n) else {
            return tree.flux(n) * (side / node_side).powi(2);
        };
        node_side *= 0.5;
        let ix = usize::from(origin.x >= node_origin.x + node_side);
        let iy = usize::from(origin.y >= node_origin.y + node_side);
        node_origin += node_side * Vec2::new(ix as f32, iy as f32);
        n = first + ix + 2 * iy;
    }
    tree.flux(n)
}

/// Every node of a refined tree is subdivided exactly when it is above the depth limit and its
/// share of the trained tree's flux exceeds ρ.
#[test]
fn refinement_splits_exactly_where_flux_exceeds_rho() {
    for seed in 0..4 {
        let trained = random_tree(seed, 9);
        let total = trained.total_flux();
        for max_depth in [3, 9, 12] {
            let refined = trained.refined(params(max_depth)).unwrap();
            let mut squares = vec![(Vec2::ZERO, 1.0f32, 0u32); refined.node_count()];
            for n in 0..refined.node_count() {
                let (origin, side, depth) = squares[n];
                let fraction = flux_in_square(&trained, origin, side) / total;
                let should_split = depth < max_depth && fraction > DEFAULT_RHO;
                assert_eq!(!refined.is_leaf(n), should_split, "node {n} {fraction}");
                assert_eq!(refined.flux(n), 0.0, "a refined structure carries no flux");
                if let Some(c) = refined.first_child(n) {
                    for q in 0..4 {
                        let o = Vec2::new((q & 1) as f32, (q >> 1) as f32) * (0.5 * side);
                        squares[c + q] = (origin + o, 0.5 * side, depth + 1);
                    }
                }
            }
        }
    }
}

#[test]
fn refinement_follows_a_point_source_down_its_path() {
    // Untrained: uniform flux, fraction 4^-d > 0.01 down to depth 3, so a full tree of depth 4
    // within the limit (1 + 4 + 16 + 64 + 256 nodes), or to the limit 3.
    let full = Quadtree::uniform().refined(params(20)).unwrap();
    assert_eq!(
        (full.node_count(), full.leaf_count(), full.depth()),
        (341, 256, 4)
    );
    let s1 = Quadtree::uniform().refined(params(3)).unwrap();
    assert_eq!((s1.node_count(), s1.depth()), (85, 3));

    // All flux from one direction: only the path to its depth-3 leaf keeps flux, and that
    // leaf's quarters (1/4, 1/16, then 1/64 < ρ at depth 6) split two more levels.
    let w = Vec3::new(-0.2, 0.7, -0.4).normalize();
    let t1 = train(&s1, &[(w, 2.5)]);
    let s2 = t1.refined(params(6)).unwrap();
    assert_eq!(s2.node_count(), 1 + 4 + 4 + 4 + 4 + 16 + 64);
    assert_eq!(s2.depth(), 6);
    let off_path = Vec3::new(0.2, -0.7, 0.4).normalize();
    assert_eq!(
        s2.leaves()
            .iter()
            .find(|l| l.0 == s2.leaf_of(off_path))
            .unwrap()
            .2,
        0.5
    );

    // Two sibling quadrants holding 1.1 % and 0.9 % of the flux: only the first splits.
    let root = Quadtree::uniform().refined(params(1)).unwrap();
    let in_quadrant = |q: usize| {
        square_to_direction(Vec2::new(
            0.25 + 0.5 * (q & 1) as f32,
            0.25 + 0.5 * (q >> 1) as f32,
        ))
    };
    let records = [
        (in_quadrant(0), 0.011),
        (in_quadrant(1), 0.009),
        (in_quadrant(2), 0.5),
        (in_quadrant(3), 0.48),
    ];
    let t = train(&root, &records);
    let r = t.refined(params(2)).unwrap();
    let first = r.first_child(0).unwrap();
    assert!(!r.is_leaf(first) && r.is_leaf(first + 1));
    assert!(!r.is_leaf(first + 2) && !r.is_leaf(first + 3));
}

/// Training is exact: the same records in another order, or summed in chunks that are then
/// merged in any order, give a bit-identical tree.
#[test]
fn training_is_independent_of_record_order_and_chunking() {
    let structure = random_tree(2, 10).refined(params(10)).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(99);
    let records: Vec<(Vec3, f32)> = (0..50_000)
        .map(|_| {
            (
                sample_uniform_sphere(unit2(&mut rng)),
                1e3 * unit(&mut rng).powi(8),
            )
        })
        .collect();
    let forward = train(&structure, &records);
    let reversed: Vec<_> = records.iter().rev().copied().collect();
    let backward = train(&structure, &reversed);

    let mut chunks: Vec<Vec<FluxSum>> = records
        .chunks(7_919)
        .map(|chunk| {
            let mut sums = vec![FluxSum::ZERO; structure.node_count()];
            for &(w, flux) in chunk {
                structure.record(&mut sums, w, flux);
            }
            sums
        })
        .collect();
    chunks.reverse();
    let mut merged = vec![FluxSum::ZERO; structure.node_count()];
    for chunk in &chunks {
        for (m, &s) in merged.iter_mut().zip(chunk) {
            *m += s;
        }
    }
    let chunked = structure.trained(&merged).unwrap();
    let bits = |t: &Quadtree| {
        (0..t.node_count())
            .map(|n| t.flux(n).to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&forward), bits(&backward));
    assert_eq!(bits(&forward), bits(&chunked));
    assert_eq!(forward, chunked);
    assert!(forward.total_flux() > 0.0);
}

#[test]
fn bad_input_is_refused() {
    let tree = Quadtree::uniform().refined(params(4)).unwrap();
    let mut sums = vec![FluxSum::ZERO; tree.node_count()];
    assert!(!tree.record(&mut sums, Vec3::Z, f32::NAN));
    assert!(!tree.record(&mut sums, Vec3::Z, -1.0));
    assert!(!tree.record(&mut sums, Vec3::NAN, 1.0));
    assert!(sums.iter().all(|s| s.is_zero()));
    assert_eq!(
        tree.trained(&sums[1..]),
        Err(QuadtreeError::SumsLength {
            expected: tree.node_count(),
            got: tree.node_count() - 1
        })
    );
    for bad in [0.0, -0.1, 1.5, f32::NAN] {
        let p = RefineParams {
            rho: bad,
            ..params(4)
        };
        assert!(
            matches!(tree.refined(p), Err(QuadtreeError::BadParams(_))),
            "{bad}"
        );
    }
    let deep = RefineParams {
        max_depth: 23,
        ..params(4)
    };
    assert!(matches!(
        tree.refined(deep),
        Err(QuadtreeError::BadParams(_))
    ));
    let capped = RefineParams {
        max_nodes: 340,
        ..params(20)
    };
    assert_eq!(
        Quadtree::uniform().refined(capped),
        Err(QuadtreeError::NodeCap { max_nodes: 340 })
    );
    let fits = RefineParams {
        max_nodes: 341,
        ..params(20)
    };
    assert_eq!(Quadtree::uniform().refined(fits).unwrap().node_count(), 341);
    assert_eq!(tree.pdf(Vec3::NAN), 0.0);
}
